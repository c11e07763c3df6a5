//! The face as a VRM 1.0 avatar (`export --format vrm`): the glb of
//! [`super::gltf`] with both target sets (the muscles' and ARKit's 52),
//! a humanoid skeleton, and the `VRMC_vrm` extension that binds VRM's
//! expressions to those targets (VRM Consortium, *VRMC_vrm 1.0*:
//! `humanoid`, `lookAt`, `expressions`).
//!
//! - **Skeleton.** VRM requires a whole humanoid (hips, spine, head, both
//!   arms and legs). The face is a bust, so the bones below and beside it
//!   ([`SKELETON`]) carry no vertices: they hold the head where a VRM
//!   runtime expects it, feet on the ground (`y = 0`) and the face at
//!   [`LIFT_M`] plus its own height, facing `+z`, in a T-pose. The face's
//!   own joints become `chest` (the glb's `body`), `head`, `jaw`,
//!   `leftEye` and `rightEye`.
//! - **Look-at** is of type `bone`: a runtime turns the eye bones, with
//!   range maps that pass angles through unchanged up to the rig's largest
//!   gaze ([`face::MAX_GAZE_YAW`], [`face::MAX_GAZE_PITCH`]).
//! - **Preset expressions** are fuzzyface's faces at full intensity, as
//!   weights of the muscle targets (the jaw in `jawOpen`): `happy`,
//!   `angry`, `sad`, `surprised` are those emotions at 1.0, `relaxed` is
//!   happiness at [`RELAXED`]; the vowels `aa`, `ih`, `ou`, `ee`, `oh` are
//!   the visemes `aa`, `ih`, `ou`, `E`, `oh`; `blink*` close the lids;
//!   `lookUp` and `lookDown` are the lids' follow of the gaze (the eye
//!   bones turn the eyes); `lookLeft`, `lookRight` and `neutral` move
//!   nothing. VRM mixes expressions linearly, so a preset at weight 0.5 is
//!   half of the full face, not fuzzyface's face at intensity 0.5.
//! - **Custom expressions:** each of the 52 ARKit names on its own target
//!   (the "perfect sync" names face trackers send), each muscle target by
//!   its glb name (`zygomatic_major_left`, ...: what
//!   `--format vrma --expressions muscles` drives), the lid follow
//!   (`lids_look_up`, `lids_look_down`), and `fear` and `disgust`, the two
//!   basic emotions VRM has no preset for.

use std::collections::BTreeMap;

use expression::{Emotion, Esv, Performer, System, Viseme};
use face::{Face, Pose};
use glam::Vec3;

use crate::wire::gltf::{wide, Document, Node};
use crate::wire::vrm::{
    Expression, Expressions, Extensions, Humanoid, LookAt, Meta, MorphTargetBind, NodeRef,
    RangeMap, Vrm,
};

use super::gltf::{Targets, METRES_PER_CM};

/// How far the skeleton is lifted, in metres, so that its ankles are 7 cm
/// above `y = 0` (the face's own origin is then at this height).
pub const LIFT_M: f32 = 1.52;

/// The intensity of happiness the `relaxed` preset shows.
pub const RELAXED: f64 = 0.4;

/// A bone of the skeleton the face does not have: its VRM name, its
/// parent (a VRM name), and where it is, in cm from the neck pivot.
pub struct Bone {
    pub name: &'static str,
    pub parent: &'static str,
    pub at: [f32; 3],
}

/// The bones added to the face's joints, parents first. `chest` is the
/// glb's `body` joint (15 cm below the neck pivot); `hips` is the root.
pub const SKELETON: [Bone; 14] = [
    Bone {
        name: "hips",
        parent: "",
        at: [0.0, -46.0, 0.0],
    },
    Bone {
        name: "spine",
        parent: "hips",
        at: [0.0, -31.0, 0.0],
    },
    Bone {
        name: "leftUpperLeg",
        parent: "hips",
        at: [9.0, -51.0, 0.0],
    },
    Bone {
        name: "leftLowerLeg",
        parent: "leftUpperLeg",
        at: [9.0, -93.0, 0.0],
    },
    Bone {
        name: "leftFoot",
        parent: "leftLowerLeg",
        at: [9.0, -136.0, 0.0],
    },
    Bone {
        name: "rightUpperLeg",
        parent: "hips",
        at: [-9.0, -51.0, 0.0],
    },
    Bone {
        name: "rightLowerLeg",
        parent: "rightUpperLeg",
        at: [-9.0, -93.0, 0.0],
    },
    Bone {
        name: "rightFoot",
        parent: "rightLowerLeg",
        at: [-9.0, -136.0, 0.0],
    },
    Bone {
        name: "leftUpperArm",
        parent: "chest",
        at: [20.0, -5.0, 0.0],
    },
    Bone {
        name: "leftLowerArm",
        parent: "leftUpperArm",
        at: [48.0, -5.0, 0.0],
    },
    Bone {
        name: "leftHand",
        parent: "leftLowerArm",
        at: [74.0, -5.0, 0.0],
    },
    Bone {
        name: "rightUpperArm",
        parent: "chest",
        at: [-20.0, -5.0, 0.0],
    },
    Bone {
        name: "rightLowerArm",
        parent: "rightUpperArm",
        at: [-48.0, -5.0, 0.0],
    },
    Bone {
        name: "rightHand",
        parent: "rightLowerArm",
        at: [-74.0, -5.0, 0.0],
    },
];

/// The face's joints (see [`super::gltf_rig::JOINTS`]) by their VRM
/// names, with their glb node.
pub const FACE_BONES: [(&str, usize); 5] = [
    ("chest", 1),
    ("head", 2),
    ("jaw", 3),
    ("leftEye", 4),
    ("rightEye", 5),
];

/// Where a bone of [`SKELETON`] or [`FACE_BONES`] is in the rest pose, in
/// metres, before the lift.
pub fn bone_position(face: &Face, name: &str) -> Vec3 {
    let pivots = super::gltf_rig::pivots(face);
    let neck = face.neck_pivot();
    let cm = match FACE_BONES.iter().position(|(n, _)| *n == name) {
        Some(j) => pivots[j],
        None => {
            let b = SKELETON
                .iter()
                .find(|b| b.name == name)
                .expect("a bone of the skeleton");
            neck + Vec3::from(b.at)
        }
    };
    cm * METRES_PER_CM
}

/// VRM's preset expressions, in the specification's order.
pub const PRESETS: [&str; 18] = [
    "happy",
    "angry",
    "sad",
    "relaxed",
    "surprised",
    "aa",
    "ih",
    "ou",
    "ee",
    "oh",
    "blink",
    "blinkLeft",
    "blinkRight",
    "lookUp",
    "lookDown",
    "lookLeft",
    "lookRight",
    "neutral",
];

/// The emotion (and intensity) each emotion preset shows.
pub const EMOTION_PRESETS: [(&str, Emotion, f64); 5] = [
    ("happy", Emotion::Happiness, 1.0),
    ("angry", Emotion::Anger, 1.0),
    ("sad", Emotion::Sadness, 1.0),
    ("relaxed", Emotion::Happiness, RELAXED),
    ("surprised", Emotion::Surprise, 1.0),
];

/// The viseme each vowel preset shows.
pub const VOWEL_PRESETS: [(&str, Viseme); 5] = [
    ("aa", Viseme::Aa),
    ("ih", Viseme::Ih),
    ("ou", Viseme::Ou),
    ("ee", Viseme::E),
    ("oh", Viseme::Oh),
];

/// The face as a VRM 1.0 file.
pub fn vrm(face: &Face, system: &System) -> Vec<u8> {
    let (mut doc, bin) = super::gltf::document(face, &Pose::NEUTRAL, None, Targets::Both);
    let names = doc.meshes[0].extras.target_names.clone();
    let index = |name: &str| names.iter().position(|n| n == name);
    let jaw_open = index("jawOpen").expect("the ARKit targets are there");
    // A pose as binds of the muscle targets, the jaw in jawOpen.
    let binds = |pose: &Pose| -> Vec<MorphTargetBind> {
        let mut w = super::gltf::weights(pose);
        w.resize(names.len(), 0.0);
        w[jaw_open] = pose.clamped().jaw;
        bind_all(&w)
    };
    let shown = |e: Emotion, x: f64| -> Pose {
        let esv = Esv::single(e, x).expect("intensities in [0, 1]");
        Pose::from_fmcv(&Performer::new(system).show(&esv).fmcv)
    };
    let target = |name: &str| -> Vec<MorphTargetBind> {
        index(name).map_or_else(Vec::new, |i| vec![bind(i, 1.0)])
    };
    let mut preset = BTreeMap::new();
    for (name, e, x) in EMOTION_PRESETS {
        preset.insert(name, expression(binds(&shown(e, x))));
    }
    for (name, v) in VOWEL_PRESETS {
        preset.insert(name, expression(binds(&Pose::from_fmcv(&v.preset()))));
    }
    let both = [target("blink_left"), target("blink_right")].concat();
    preset.insert("blink", expression(both));
    preset.insert("blinkLeft", expression(target("blink_left")));
    preset.insert("blinkRight", expression(target("blink_right")));
    preset.insert("lookUp", expression(target("lids_look_up")));
    preset.insert("lookDown", expression(target("lids_look_down")));
    for name in ["lookLeft", "lookRight", "neutral"] {
        preset.insert(name, expression(Vec::new()));
    }
    let mut custom = BTreeMap::new();
    for name in expression::ARKIT
        .iter()
        .map(|n| n.to_string())
        .chain(super::gltf::target_names())
        .chain(super::gltf::LID_FOLLOW.iter().map(|n| n.to_string()))
    {
        let binds = target(&name);
        custom.insert(name, expression(binds));
    }
    for (name, e) in [("fear", Emotion::Fear), ("disgust", Emotion::Disgust)] {
        custom.insert(name.to_string(), expression(binds(&shown(e, 1.0))));
    }

    let human_bones = skeleton(face, &mut doc);
    let head = bone_position(face, "head");
    let eyes = 0.5 * (bone_position(face, "leftEye") + bone_position(face, "rightEye"));
    let horizontal = RangeMap {
        input_max_value: face::MAX_GAZE_YAW.into(),
        output_scale: face::MAX_GAZE_YAW.into(),
    };
    let vertical = RangeMap {
        input_max_value: face::MAX_GAZE_PITCH.into(),
        output_scale: face::MAX_GAZE_PITCH.into(),
    };
    doc.extensions_used.push("VRMC_vrm");
    doc.extensions = Some(Extensions {
        vrm: Some(Vrm {
            spec_version: "1.0",
            meta: Meta {
                name: "fuzzyface",
                version: env!("CARGO_PKG_VERSION"),
                authors: vec!["fuzzyface"],
                license_url: "https://vrm.dev/licenses/1.0/",
                avatar_permission: "everyone",
                commercial_usage: "corporation",
                credit_notation: "unnecessary",
                allow_redistribution: true,
                modification: "allowModificationRedistribution",
            },
            humanoid: Humanoid { human_bones },
            look_at: LookAt {
                offset_from_head_bone: wide((eyes - head).to_array()),
                kind: "bone",
                horizontal_inner: horizontal,
                horizontal_outer: horizontal,
                vertical_down: vertical,
                vertical_up: vertical,
            },
            expressions: Expressions { preset, custom },
        }),
        animation: None,
    });
    super::avatar::container(&doc.text(), &bin)
}

fn bind(index: usize, weight: f32) -> MorphTargetBind {
    MorphTargetBind {
        node: 0,
        index,
        weight: weight.into(),
    }
}

/// Binds for every nonzero weight.
fn bind_all(w: &[f32]) -> Vec<MorphTargetBind> {
    w.iter()
        .enumerate()
        .filter(|(_, &x)| x > 0.0)
        .map(|(i, &x)| bind(i, x))
        .collect()
}

fn expression(morph_target_binds: Vec<MorphTargetBind>) -> Expression {
    Expression {
        morph_target_binds,
        is_binary: false,
    }
}

/// Adds [`SKELETON`]'s nodes to the glb's, hangs the face's joints from
/// them and lifts the whole onto the ground; the humanoid's bones.
fn skeleton(face: &Face, doc: &mut Document) -> BTreeMap<&'static str, NodeRef> {
    const RIG: usize = 6;
    let first = doc.nodes.len();
    let node_of = |name: &str| -> usize {
        FACE_BONES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, i)| *i)
            .or_else(|| {
                SKELETON
                    .iter()
                    .position(|b| b.name == name)
                    .map(|k| first + k)
            })
            .expect("a bone")
    };
    let mut human_bones = BTreeMap::new();
    for (name, node) in FACE_BONES {
        human_bones.insert(name, NodeRef { node });
    }
    for b in &SKELETON {
        human_bones.insert(
            b.name,
            NodeRef {
                node: node_of(b.name),
            },
        );
        doc.nodes.push(Node {
            name: b.name,
            ..Node::default()
        });
    }
    // Parents: the skeleton's own, the chest on the spine.
    let parent_of = |name: &str| -> Option<&'static str> {
        match name {
            "chest" => Some("spine"),
            _ => SKELETON
                .iter()
                .find(|b| b.name == name)
                .and_then(|b| (!b.parent.is_empty()).then_some(b.parent)),
        }
    };
    let all: Vec<&str> = SKELETON.iter().map(|b| b.name).chain(["chest"]).collect();
    for &name in &all {
        let children: Vec<usize> = all
            .iter()
            .filter(|c| parent_of(c) == Some(name))
            .map(|c| node_of(c))
            .collect();
        let at = bone_position(face, name);
        let offset = parent_of(name).map_or(at, |p| at - bone_position(face, p));
        let node = &mut doc.nodes[node_of(name)];
        node.translation = Some(wide(offset.to_array()));
        if !children.is_empty() {
            let mut c = node.children.take().unwrap_or_default();
            c.extend(children);
            node.children = Some(c);
        }
    }
    let rig = &mut doc.nodes[RIG];
    rig.children = Some(vec![node_of("hips")]);
    rig.translation = Some(wide([0.0, LIFT_M, 0.0]));
    human_bones
}
