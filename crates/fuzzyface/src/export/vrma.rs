//! A timeline as a VRM Animation (`export --format vrma`): a glb with the
//! `VRMC_vrm_animation` 1.0 extension (VRM Consortium) that any VRM 1.0
//! runtime plays on any avatar.
//!
//! The file has the humanoid bones fuzzyface moves (`hips`, `spine`,
//! `chest`, `head`, and `jaw` with `--expressions muscles`) at the rest
//! places of fuzzyface's own VRM ([`super::vrm`]), a look-at node and one
//! node per expression, and one animation: the head's turn and the gaze
//! (the look-at node's rotation: yaw about `+y`, then pitch, as VRM reads
//! it) at every frame, and each expression's weight as its node's
//! `translation.x`, as the extension specifies. Which expressions it
//! drives, by [`Expressions`]:
//!
//! - `presets` (the default, for any avatar): `happy`, `angry`, `sad` and
//!   `surprised` at the shown intensity of their emotion (after the display
//!   rules), and the custom `fear` and `disgust` that fuzzyface's VRM has;
//!   the vowels `aa`, `ih`, `ou`, `ee`, `oh` from the speech
//!   ([`expression::VisemeTrack::vowels`]); `blink`; the gaze on the
//!   look-at. VRM mixes these linearly, so on fuzzyface's own VRM this is
//!   an approximation of fuzzyface's frames.
//! - `muscles` (fuzzyface's own VRM, exactly): each muscle target by its
//!   glb name, the lid follow, `blink`, the jaw bone and the look-at: the
//!   same weights and joints as the glb's animation.
//! - `arkit` (avatars with the 52 ARKit names as custom expressions, the
//!   "perfect sync" convention): fuzzyface's ARKit weights, which carry
//!   the gaze and blinks in `eyeLook*` and `eyeBlink*`, so there is no
//!   look-at track.

use std::collections::BTreeMap;

use expression::{Emotion, Performed, VisemeTrack};
use face::{Face, Pose};

use crate::wire::gltf::{
    wide, Animation, Asset, Buffer, Channel, ChannelTarget, Document, DocumentExtras, Node,
    Sampler, SceneJson,
};
use crate::wire::vrm::{AnimationExpressions, Extensions, Humanoid, NodeRef, VrmAnimation};

use super::gltf::Bin;
use super::gltf_rig::rotations;
use super::vrm::{bone_position, LIFT_M};

/// Which expressions a VRM Animation drives (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Expressions {
    /// VRM's presets (emotions, vowels, blink) and the look-at: any avatar.
    #[default]
    Presets,
    /// fuzzyface's muscle targets, the jaw bone and the look-at:
    /// fuzzyface's own VRM, exactly.
    Muscles,
    /// The 52 ARKit names: avatars with perfect-sync expressions.
    Arkit,
}

/// The emotion presets a `presets` animation drives, and the custom
/// expressions for the emotions VRM has no preset for.
const EMOTIONS: [(&str, Emotion, bool); 6] = [
    ("happy", Emotion::Happiness, true),
    ("angry", Emotion::Anger, true),
    ("sad", Emotion::Sadness, true),
    ("surprised", Emotion::Surprise, true),
    ("fear", Emotion::Fear, false),
    ("disgust", Emotion::Disgust, false),
];

const VOWELS: [&str; 5] = ["aa", "ih", "ou", "ee", "oh"];

/// One expression track: its name, whether it is a VRM preset, a weight
/// per frame.
pub struct Track {
    pub name: String,
    pub preset: bool,
    pub weights: Vec<f32>,
}

/// What an animation drives: its expression tracks, whether the jaw bone
/// turns (fuzzyface's muscles; elsewhere `jawOpen` or the vowels open the
/// mouth) and whether the gaze goes on the look-at (where no `eyeLook*`
/// shapes carry it). The head always turns.
pub struct Drive {
    pub tracks: Vec<Track>,
    pub jaw: bool,
    pub look_at: bool,
}

/// The pose a frame shows.
fn pose_of(s: &Performed) -> Pose {
    crate::scene::pose_of(s).with_motion(&s.motion)
}

/// Each frame's vowel shares ([`VisemeTrack::vowels`]), zero without speech.
fn vowels(states: &[Performed], speech: Option<&VisemeTrack>) -> Vec<[f64; 5]> {
    states
        .iter()
        .map(|s| speech.map_or([0.0; 5], |v| v.vowels(s.time)))
        .collect()
}

fn tracks(states: &[Performed], speech: Option<&VisemeTrack>, kind: Expressions) -> Vec<Track> {
    let mut out = Vec::new();
    // One track from a per-frame value (each frame's values computed once,
    // before).
    let mut push = |name: &str, preset: bool, weights: Vec<f32>| {
        out.push(Track {
            name: name.to_string(),
            preset,
            weights,
        });
    };
    match kind {
        Expressions::Presets => {
            for (name, e, preset) in EMOTIONS {
                push(
                    name,
                    preset,
                    states.iter().map(|s| s.displayed.get(e) as f32).collect(),
                );
            }
            let shares = vowels(states, speech);
            for (k, name) in VOWELS.iter().enumerate() {
                push(name, true, shares.iter().map(|v| v[k] as f32).collect());
            }
            push(
                "blink",
                true,
                states.iter().map(|s| s.motion.blink as f32).collect(),
            );
        }
        Expressions::Muscles => {
            let poses: Vec<Pose> = states.iter().map(pose_of).collect();
            let weights: Vec<Vec<f32>> = poses.iter().map(super::gltf::weights).collect();
            let lids: Vec<[f32; 4]> = poses.iter().map(super::gltf::lid_weights).collect();
            for (k, name) in super::gltf::target_names().iter().enumerate() {
                push(name, false, weights.iter().map(|w| w[k]).collect());
            }
            push("blink", true, lids.iter().map(|l| l[0]).collect());
            for (k, name) in super::gltf::LID_FOLLOW.iter().enumerate() {
                push(name, false, lids.iter().map(|l| l[2 + k]).collect());
            }
        }
        Expressions::Arkit => {
            let arkit: Vec<[(&str, f64); 52]> = states.iter().map(Performed::arkit).collect();
            for (k, name) in expression::ARKIT.iter().enumerate() {
                push(name, false, arkit.iter().map(|a| a[k].1 as f32).collect());
            }
        }
    }
    out
}

/// The bones of the animation: VRM name, parent (an index into this list).
const BONES: [(&str, Option<usize>); 5] = [
    ("hips", None),
    ("spine", Some(0)),
    ("chest", Some(1)),
    ("head", Some(2)),
    ("jaw", Some(3)),
];

/// A VRM Animation of `states` (one per frame, in time order) driving
/// the expressions `kind` picks.
pub fn vrma(
    face: &Face,
    states: &[Performed],
    speech: Option<&VisemeTrack>,
    kind: Expressions,
) -> Vec<u8> {
    let drive = Drive {
        tracks: tracks(states, speech, kind),
        jaw: kind == Expressions::Muscles,
        look_at: kind != Expressions::Arkit,
    };
    vrma_of(face, states, drive)
}

/// A VRM Animation of `states` as `drive` says.
pub fn vrma_of(face: &Face, states: &[Performed], drive: Drive) -> Vec<u8> {
    let mut bin = Bin::default();
    let times: Vec<f32> = states.iter().map(|s| s.time as f32).collect();
    let input = bin.floats(&times, "SCALAR", true);
    let lift = glam::Vec3::new(0.0, LIFT_M, 0.0);
    let mut nodes: Vec<Node> = Vec::new();
    let bones = if drive.jaw { 5 } else { 4 };
    for (k, (name, parent)) in BONES.iter().take(bones).enumerate() {
        let at = bone_position(face, name) + lift;
        let offset = parent.map_or(at, |p| at - (bone_position(face, BONES[p].0) + lift));
        let child = (k + 1 < bones).then(|| vec![k + 1]);
        nodes.push(Node {
            name,
            children: child,
            translation: Some(wide(offset.to_array())),
            ..Node::default()
        });
    }
    let mut human_bones = BTreeMap::new();
    for (k, (name, _)) in BONES.iter().take(bones).enumerate() {
        human_bones.insert(*name, NodeRef { node: k });
    }
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut animate =
        |bin: &mut Bin, node: usize, path: &'static str, kind: &'static str, v: Vec<f32>| {
            let output = bin.floats(&v, kind, false);
            samplers.push(Sampler {
                input,
                output,
                interpolation: "LINEAR",
            });
            channels.push(Channel {
                sampler: samplers.len() - 1,
                target: ChannelTarget { node, path },
            });
        };
    let poses: Vec<Pose> = states.iter().map(pose_of).collect();
    let rotation = |j: usize| -> Vec<f32> {
        poses
            .iter()
            .flat_map(|p| rotations(p, true)[j].to_array())
            .collect()
    };
    // The head (joint 1 of the rig) and, driving the muscles, the jaw (2).
    animate(&mut bin, 3, "rotation", "VEC4", rotation(1));
    if drive.jaw {
        animate(&mut bin, 4, "rotation", "VEC4", rotation(2));
    }
    let mut look_at = None;
    if drive.look_at {
        // Under the head, between the eyes; turned as the eyes are.
        let eyes = 0.5 * (bone_position(face, "leftEye") + bone_position(face, "rightEye"));
        nodes.push(Node {
            name: "lookAt",
            translation: Some(wide((eyes - bone_position(face, "head")).to_array())),
            ..Node::default()
        });
        let k = nodes.len() - 1;
        let head = &mut nodes[3];
        head.children.get_or_insert_with(Vec::new).push(k);
        look_at = Some(NodeRef { node: k });
        animate(&mut bin, k, "rotation", "VEC4", rotation(3));
    }
    let mut preset = BTreeMap::new();
    let mut custom = BTreeMap::new();
    let mut roots = vec![0];
    for t in drive.tracks {
        let k = nodes.len();
        nodes.push(Node {
            name: "expression",
            ..Node::default()
        });
        roots.push(k);
        let v: Vec<f32> = t.weights.iter().flat_map(|&w| [w, 0.0, 0.0]).collect();
        animate(&mut bin, k, "translation", "VEC3", v);
        if t.preset {
            let name = super::vrm::PRESETS
                .iter()
                .find(|p| **p == t.name)
                .expect("a preset name");
            preset.insert(*name, NodeRef { node: k });
        } else {
            custom.insert(t.name, NodeRef { node: k });
        }
    }
    while !bin.data.len().is_multiple_of(4) {
        bin.data.push(0);
    }
    let doc = Document {
        extensions_used: vec!["VRMC_vrm_animation"],
        extensions: Some(Extensions {
            vrm: None,
            animation: Some(VrmAnimation {
                spec_version: "1.0",
                humanoid: Humanoid { human_bones },
                expressions: AnimationExpressions { preset, custom },
                look_at,
            }),
        }),
        asset: Asset {
            version: "2.0",
            generator: concat!("fuzzyface ", env!("CARGO_PKG_VERSION")),
        },
        scene: 0,
        scenes: vec![SceneJson {
            name: "fuzzyface",
            nodes: roots,
        }],
        nodes,
        skins: Vec::new(),
        materials: Vec::new(),
        meshes: Vec::new(),
        extras: DocumentExtras {
            units: "metres",
            axes: "+x subject's left, +y up, +z out of the face",
            jaw: String::from("the jaw bone turns about +x"),
        },
        animations: vec![Animation {
            name: "fuzzyface".into(),
            samplers,
            channels,
        }],
        buffers: vec![Buffer {
            byte_length: bin.data.len(),
        }],
        buffer_views: bin.views,
        accessors: bin.accessors,
    };
    super::avatar::container(&doc.text(), &bin.data)
}

/// The ARKit shapes of the eyes' closing and of the gaze, and the one that
/// opens the mouth for speech (see [`avatar_drive`]).
const BLINKS: [&str; 2] = ["eyeBlinkLeft", "eyeBlinkRight"];
const LOOKS: [&str; 8] = [
    "eyeLookDownLeft",
    "eyeLookInLeft",
    "eyeLookOutLeft",
    "eyeLookUpLeft",
    "eyeLookDownRight",
    "eyeLookInRight",
    "eyeLookOutRight",
    "eyeLookUpRight",
];

/// What drives someone else's VRM avatar, and how (for the report).
pub struct AvatarDrive {
    pub drive: Drive,
    /// The avatar's custom expressions matched to ARKit, and the rest.
    pub matched: Vec<String>,
    pub unmatched: Vec<String>,
    /// The presets driven in place of missing ARKit names.
    pub presets: Vec<String>,
}

/// The drive of a VRM avatar whose expressions are `names`: every custom
/// expression named as an ARKit blendshape (matched as morph target names
/// are, [`super::avatar::arkit_index`], or by `map`) gets fuzzyface's
/// ARKit weight; where the avatar lacks ARKit names, its presets stand in:
///
/// - no `eyeBlinkLeft` and `eyeBlinkRight`: `blinkLeft` and `blinkRight`,
///   else `blink`;
/// - not all eight `eyeLook*`: the look-at;
/// - no `jawOpen`: the vowels `aa`, `ih`, `ou`, `ee`, `oh` from the speech;
/// - no ARKit shape of the brows, cheeks, nose or mouth: `happy`, `angry`,
///   `sad`, `surprised` at the shown intensity of their emotion, and
///   custom expressions named `fear` and `disgust`.
///
/// The head always turns; the jaw bone does not (the avatar's own
/// expressions open its mouth).
pub fn avatar_drive(
    names: &super::avatar::VrmExpressions,
    map: &BTreeMap<String, String>,
    states: &[Performed],
    speech: Option<&VisemeTrack>,
) -> AvatarDrive {
    let arkit: Vec<[(&str, f64); 52]> = states.iter().map(Performed::arkit).collect();
    let index = |name: &str| match map.get(name) {
        Some(a) => expression::ARKIT.iter().position(|n| n == a),
        None => super::avatar::arkit_index(name),
    };
    let mut tracks = Vec::new();
    let (mut matched, mut unmatched, mut found) = (Vec::new(), Vec::new(), Vec::new());
    for name in &names.custom {
        match index(name) {
            Some(i) => {
                tracks.push(Track {
                    name: name.clone(),
                    preset: false,
                    weights: arkit.iter().map(|a| a[i].1 as f32).collect(),
                });
                matched.push(name.clone());
                found.push(expression::ARKIT[i]);
            }
            None => unmatched.push(name.clone()),
        }
    }
    let has = |n: &str| found.contains(&n);
    let preset = |n: &str| names.presets.iter().any(|p| p == n);
    let mut presets = Vec::new();
    let mut stand_in = |name: &'static str, preset: bool, weights: Vec<f32>| {
        tracks.push(Track {
            name: name.to_string(),
            preset,
            weights,
        });
        presets.push(name.to_string());
    };
    if !BLINKS.iter().all(|n| has(n)) {
        if preset("blinkLeft") && preset("blinkRight") {
            stand_in(
                "blinkLeft",
                true,
                states.iter().map(|s| s.motion.blink as f32).collect(),
            );
            stand_in(
                "blinkRight",
                true,
                states.iter().map(|s| s.motion.blink as f32).collect(),
            );
        } else if preset("blink") {
            stand_in(
                "blink",
                true,
                states.iter().map(|s| s.motion.blink as f32).collect(),
            );
        }
    }
    if !has("jawOpen") {
        let shares = vowels(states, speech);
        for (k, name) in VOWELS.iter().enumerate() {
            if preset(name) {
                stand_in(name, true, shares.iter().map(|v| v[k] as f32).collect());
            }
        }
    }
    let face_shapes = found
        .iter()
        .any(|n| !BLINKS.contains(n) && !LOOKS.contains(n) && *n != "jawOpen");
    if !face_shapes {
        for (name, e, is_preset) in EMOTIONS {
            let there = if is_preset {
                preset(name)
            } else {
                names.custom.iter().any(|c| c == name)
            };
            if there {
                stand_in(
                    name,
                    is_preset,
                    states.iter().map(|s| s.displayed.get(e) as f32).collect(),
                );
            }
        }
    }
    let look_at = !LOOKS.iter().all(|n| has(n));
    AvatarDrive {
        drive: Drive {
            tracks,
            jaw: false,
            look_at,
        },
        matched,
        unmatched,
        presets,
    }
}
