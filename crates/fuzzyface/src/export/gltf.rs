//! The face as glTF 2.0 (binary .glb, for `fuzzyface export` and
//! `/api/export`): one morph target per muscle and side, the jaw as a
//! skinned joint, the pose as default weights and optionally a timeline as
//! an animation.
//!
//! Units are metres, as glTF asks ([`METRES_PER_CM`] is baked into the
//! positions, displacements and the jaw's pivot, not put on a node). Each
//! target carries POSITION, NORMAL and (where the muscle wrinkles the skin)
//! COLOR_0 deltas: the normal delta is the normal of the rest mesh with
//! that field at full contraction minus the rest normal, so real-time
//! viewers shade moved skin (they blend normals linearly, then normalise).
//!
//! glTF layout: node 0 `fuzzyface_head` (the mesh `fuzzyface_head_mesh`,
//! skinned; a scene root, as a skinned mesh should be), nodes 1-5 the
//! joints of [`super::gltf_rig`] (`body`, its child `head` at the neck
//! pivot, and the head's children `jaw` at the temporomandibular pivot,
//! rotated about `+x`, `eye_left` and `eye_right` at the eye centres), and
//! node 6 `fuzzyface_rig` holding the joints (what an importer makes an
//! armature of). The skin is `fuzzyface_rig` too. After the muscles'
//! targets come `blink_left` and `blink_right` (the lids closed from rest),
//! then `lids_look_up` and `lids_look_down` (the lids' follow of a full
//! vertical gaze; weighted by the gaze's pitch times `1 - blink`).
//! Morph targets are applied before skinning, as our deformation applies
//! the muscles before the jaw, so the muscles are exact; the jaw differs
//! from our rotation by angle `w · θ` only where `0 < w < 1` (linear blend
//! skinning mixes the end points instead), by at most [`JAW_TOLERANCE_CM`];
//! the neck likewise by at most [`super::gltf_rig::NECK_TOLERANCE_CM`].
//! A timeline's animation has the weights and the rotations of the head,
//! the jaw and the eyes, and the head's translation when it moves
//! forward or back (`gltf_clip`).

use crate::wire::gltf::{
    wide, Accessor, Animation, Asset, Attributes, Buffer, BufferView, Channel, ChannelTarget,
    Document, DocumentExtras, Material, Mesh, MeshExtras, MorphTarget, Node, Pbr, Primitive,
    SceneJson, Skin, Sparse, SparseIndices, SparseValues,
};
use face::{vertex_normals, Face, Pose, Side, MAX_DARKENING, MAX_JAW_DEGREES, MUSCLES};
use glam::{Mat4, Quat, Vec3};

/// The lid-follow targets' names, looking up and looking down (after the
/// blinks; `/api/rig` names its fields so too).
pub const LID_FOLLOW: [&str; 2] = ["lids_look_up", "lids_look_down"];

/// glTF 2.0 accessor component types (the OpenGL enums the spec uses).
const UNSIGNED_BYTE: u32 = 5121;
const UNSIGNED_INT: u32 = 5125;
const FLOAT: u32 = 5126;
/// glTF 2.0 buffer view targets.
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// Largest distance between the skinned jaw of the glTF and our own jaw
/// rotation, in cm, over the whole jaw range (tested).
pub const JAW_TOLERANCE_CM: f32 = 0.1;

/// glTF is in metres; the face is in centimetres.
pub const METRES_PER_CM: f32 = 0.01;

/// Normal deltas shorter than this are left out of a target.
const NORMAL_EPSILON: f32 = 1e-5;

/// Names of the morph targets, in order: each of the 17 muscles, left then
/// right.
pub fn target_names() -> Vec<String> {
    let mut v = Vec::new();
    for m in expression::Muscle::FACIAL.iter() {
        for s in Side::BOTH {
            v.push(format!("{}_{}", m.id(), s.id()));
        }
    }
    v
}

/// Morph weights of an pose, in [`target_names`] order: its
/// effective contractions ([`Pose::effective`]: the brow lowerers
/// carry their gain), so the rig shows what fuzzyface's face shows.
pub fn weights(a: &Pose) -> Vec<f32> {
    let a = a.effective();
    let mut v = Vec::with_capacity(2 * MUSCLES);
    for i in 0..MUSCLES {
        v.push(a.left[i]);
        v.push(a.right[i]);
    }
    v
}

/// A glb's binary buffer with its views and accessors, as they are made.
#[derive(Default)]
pub(super) struct Bin {
    pub data: Vec<u8>,
    pub views: Vec<BufferView>,
    pub accessors: Vec<Accessor>,
}

impl Bin {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.data.len().is_multiple_of(4) {
            self.data.push(0);
        }
        let v = BufferView {
            buffer: 0,
            byte_offset: self.data.len(),
            byte_length: bytes.len(),
            target,
        };
        self.data.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    fn accessor(&mut self, a: Accessor) -> usize {
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// A sparse VEC3 float accessor of `count` elements: `values` at
    /// `indices`, zero elsewhere (with none, one explicit zero at vertex 0:
    /// a sparse accessor needs an entry, and some readers want data behind
    /// every morph target). Its bounds count the zeros too.
    fn sparse_vec3(&mut self, count: usize, indices: &[u32], values: &[Vec3]) -> usize {
        if indices.is_empty() {
            return self.sparse_vec3(count, &[0], &[Vec3::ZERO]);
        }
        let ib: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let iv = self.view(&ib, None);
        let vv = self.view(&vec3_bytes(values), None);
        let (mut lo, mut hi) = min_max(values);
        if indices.len() < count {
            for k in 0..3 {
                lo[k] = lo[k].min(0.0);
                hi[k] = hi[k].max(0.0);
            }
        }
        self.accessor(Accessor {
            buffer_view: None,
            component_type: FLOAT,
            count,
            kind: "VEC3",
            min: Some(wide(lo).to_vec()),
            max: Some(wide(hi).to_vec()),
            sparse: Some(Sparse {
                count: indices.len(),
                indices: SparseIndices {
                    buffer_view: iv,
                    component_type: UNSIGNED_INT,
                },
                values: SparseValues { buffer_view: vv },
            }),
        })
    }

    fn vec3(&mut self, v: &[Vec3], target: Option<u32>, bounds: bool) -> usize {
        let view = self.view(&vec3_bytes(v), target);
        let mut a = dense(view, FLOAT, v.len(), "VEC3");
        if bounds {
            let (lo, hi) = min_max(v);
            a.min = Some(wide(lo).to_vec());
            a.max = Some(wide(hi).to_vec());
        }
        self.accessor(a)
    }

    /// A dense float accessor of `kind` (SCALAR, VEC3, VEC4 or MAT4);
    /// with `bounds`, its min and max (a SCALAR's).
    pub(super) fn floats(&mut self, v: &[f32], kind: &'static str, bounds: bool) -> usize {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, None);
        let width = match kind {
            "SCALAR" => 1,
            "VEC4" => 4,
            "MAT4" => 16,
            _ => 3,
        };
        let mut a = dense(view, FLOAT, v.len() / width, kind);
        if bounds {
            let lo = v.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = v.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            a.min = Some(vec![f64::from(lo)]);
            a.max = Some(vec![f64::from(hi)]);
        }
        self.accessor(a)
    }
}

/// A dense accessor without bounds.
fn dense(view: usize, component_type: u32, count: usize, kind: &'static str) -> Accessor {
    Accessor {
        buffer_view: Some(view),
        component_type,
        count,
        kind,
        min: None,
        max: None,
        sparse: None,
    }
}

fn min_max(v: &[Vec3]) -> ([f32; 3], [f32; 3]) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for p in v {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if v.is_empty() {
        (lo, hi) = (Vec3::ZERO, Vec3::ZERO);
    }
    (lo.to_array(), hi.to_array())
}

/// Vertex normals, with +z for a vertex no triangle gives a direction
/// (file formats want unit normals everywhere).
pub(super) fn unit_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut normals = Vec::new();
    vertex_normals(positions, triangles, &mut normals);
    for n in &mut normals {
        if *n == Vec3::ZERO {
            *n = Vec3::Z;
        }
    }
    normals
}

fn srgb_to_linear(c: f32) -> f32 {
    c.clamp(0.0, 1.0).powf(2.2)
}

/// Little-endian `f32` triples.
fn vec3_bytes(v: &[Vec3]) -> Vec<u8> {
    v.iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect()
}

/// An sRGB colour in linear light (glTF's `COLOR_0`).
pub(super) fn linear(c: Vec3) -> Vec3 {
    Vec3::new(
        srgb_to_linear(c.x),
        srgb_to_linear(c.y),
        srgb_to_linear(c.z),
    )
}

/// An animation: frame times in seconds and the pose at each.
pub struct Clip<'a> {
    pub times: &'a [f32],
    pub poses: &'a [Pose],
    /// Each frame's ARKit weights for ARKit targets (a spoken frame's are
    /// not its FMCV's: see `expression::Performed::arkit`); `None`: from
    /// the poses.
    pub arkit: Option<&'a [[f32; 52]]>,
}

/// Which morph targets a glb carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Targets {
    /// One per muscle and side (34), and the jaw as a joint.
    #[default]
    Muscles,
    /// The 52 ARKit blendshapes, the face's own shape for each; the jaw in
    /// `jawOpen`.
    Arkit,
    /// Both sets: the muscles' 34, then ARKit's 52 (weights 0).
    Both,
}

/// The ARKit weights `expression::arkit` gives for a pose's FMCV.
pub fn arkit_weights(a: &Pose) -> Vec<f32> {
    expression::arkit(&super::arkit_basis::fmcv_of(a))
        .iter()
        .map(|(_, w)| *w as f32)
        .collect()
}

/// The weights of `blink_left`, `blink_right`, `lids_look_up` and
/// `lids_look_down` for a pose: the lids follow the gaze, less as a blink
/// closes them (the blink targets close them from rest).
pub fn lid_weights(a: &Pose) -> [f32; 4] {
    let c = a.clamped();
    let look = c.gaze.pitch / face::MAX_GAZE_PITCH * (1.0 - c.blink);
    [c.blink, c.blink, look.max(0.0), (-look).max(0.0)]
}

/// The face as a binary glTF 2.0 file.
pub fn glb(face: &Face, pose: &Pose, clip: Option<Clip>, kind: Targets) -> Vec<u8> {
    let (doc, bin) = document(face, pose, clip, kind);
    super::avatar::container(&doc.text(), &bin)
}

/// The face's glTF document and its binary buffer (see [`glb`]).
pub fn document(
    face: &Face,
    pose: &Pose,
    clip: Option<Clip>,
    kind: Targets,
) -> (Document, Vec<u8>) {
    let mesh = face.mesh();
    let n = mesh.positions.len();
    let mut bin = Bin::default();
    let normals = unit_normals(&mesh.positions, &mesh.triangles);
    let colors: Vec<Vec3> = mesh.colors.iter().map(|c| linear(*c)).collect();
    let metres: Vec<Vec3> = mesh.positions.iter().map(|p| *p * METRES_PER_CM).collect();
    let position = bin.vec3(&metres, Some(ARRAY_BUFFER), true);
    let normal = bin.vec3(&normals, Some(ARRAY_BUFFER), false);
    let color = bin.vec3(&colors, Some(ARRAY_BUFFER), false);
    // Skinning: the body, the head, the jaw and the eyes.
    let (joints, wts) = super::gltf_rig::skinning(face);
    let view = bin.view(&joints, Some(ARRAY_BUFFER));
    let joints = bin.accessor(dense(view, UNSIGNED_BYTE, n, "VEC4"));
    let weights_acc = bin.floats(&wts, "VEC4", false);
    let last = bin.views.len() - 1;
    bin.views[last].target = Some(ARRAY_BUFFER);
    let idx: Vec<u8> = mesh
        .triangles
        .iter()
        .flat_map(|t| t.iter().flat_map(|i| i.to_le_bytes()))
        .collect();
    let view = bin.view(&idx, Some(ELEMENT_ARRAY_BUFFER));
    let indices = bin.accessor(dense(
        view,
        UNSIGNED_INT,
        mesh.triangles.len() * 3,
        "SCALAR",
    ));
    // One sparse morph target per muscle and side.
    let mut targets = Vec::new();
    let mut names = if kind == Targets::Arkit {
        Vec::new()
    } else {
        target_names()
    };
    let (mut posed, mut posed_normals) = (Vec::new(), Vec::new());
    // A target's POSITION and NORMAL deltas for displacements in cm: the
    // normals of the rest mesh so displaced, minus the rest normals.
    // `everywhere`: the normals of every vertex, for shapes that move more
    // than the muscles and the jaw can (the ARKit shapes' eyes and tongue).
    let mut target = |bin: &mut Bin, vertices: &[u32], cm: &[Vec3], everywhere: bool| {
        let d: Vec<Vec3> = cm.iter().map(|d| *d * METRES_PER_CM).collect();
        let position = bin.sparse_vec3(n, vertices, &d);
        posed.clear();
        posed.extend_from_slice(&mesh.positions);
        for (&v, d) in vertices.iter().zip(cm) {
            posed[v as usize] += *d;
        }
        if everywhere {
            vertex_normals(&posed, &mesh.triangles, &mut posed_normals);
        } else {
            // (A pose with the jaw open: every vertex the muscles and the
            // jaw can move.)
            let region = Pose {
                jaw: 1.0,
                ..Pose::NEUTRAL
            };
            face.normals_into(&region, &posed, &mut posed_normals);
        }
        let (nv, nd): (Vec<u32>, Vec<Vec3>) = posed_normals
            .iter()
            .zip(&normals)
            .enumerate()
            .filter_map(|(v, (p, r))| {
                let d = if *p == Vec3::ZERO {
                    Vec3::ZERO
                } else {
                    *p - *r
                };
                (d.length() > NORMAL_EPSILON).then_some((v as u32, d))
            })
            .unzip();
        MorphTarget {
            position,
            normal: bin.sparse_vec3(n, &nv, &nd),
            color: None,
        }
    };
    for m in expression::Muscle::FACIAL
        .iter()
        .filter(|_| kind != Targets::Arkit)
    {
        for s in Side::BOTH {
            let f = face.field(*m, s);
            let mut target = target(&mut bin, &f.vertices, &f.displacements, false);
            // The wrinkles as a colour target: each darkened vertex's
            // linear colour at full contraction minus its rest colour.
            let (wv, wd) = face.wrinkle(*m, s);
            if !wv.is_empty() {
                let deltas: Vec<Vec3> = wv
                    .iter()
                    .zip(wd)
                    .map(|(&v, &d)| {
                        let c = mesh.colors[v as usize] * (1.0 - d.min(MAX_DARKENING));
                        linear(c) - colors[v as usize]
                    })
                    .collect();
                target.color = Some(bin.sparse_vec3(n, wv, &deltas));
            }
            targets.push(target);
        }
    }
    if kind != Targets::Arkit {
        // A blink per eye: the lids closed from rest.
        for side in Side::BOTH {
            let f = face.blink_field(side);
            targets.push(target(&mut bin, &f.vertices, &f.displacements, false));
            names.push(format!("blink_{}", side.id()));
        }
        // The lids' follow of the gaze, up and down (the eye joints turn
        // the eyeballs).
        for (up, name) in [true, false].into_iter().zip(LID_FOLLOW) {
            let f = face.lid_follow_field(up);
            targets.push(target(&mut bin, &f.vertices, &f.displacements, false));
            names.push(name.into());
        }
    }
    if kind != Targets::Muscles {
        // The face's own ARKit shapes (see [`super::arkit_basis`]); the jaw
        // is in `jawOpen`.
        for (name, vs, ds) in super::arkit_basis::shapes(face) {
            targets.push(target(&mut bin, &vs, &ds, true));
            names.push(name.to_string());
        }
    }
    // Every target carries COLOR_0 once one does (the ARKit
    // shapes of `both` too): a reader (three.js's
    // GLTFLoader) fills a target's missing colour with the base colour and
    // adds it, which washes the skin out wherever such a target is on.
    if targets.iter().any(|t| t.color.is_some()) {
        for t in targets.iter_mut().filter(|t| t.color.is_none()) {
            t.color = Some(bin.sparse_vec3(n, &[], &[]));
        }
    }
    // The default weights: the muscles', or the ARKit ones alone.
    let pose_weights = |a: &Pose| -> Vec<f32> {
        let lids = lid_weights(a);
        match kind {
            Targets::Muscles => [weights(a), lids.to_vec()].concat(),
            Targets::Arkit => arkit_weights(a),
            Targets::Both => {
                let mut w = weights(a);
                w.extend(lids);
                w.extend(std::iter::repeat_n(0.0, 52));
                w
            }
        }
    };
    // Without muscle targets the jaw joint stays closed: jawOpen opens it.
    let jaw_on = kind != Targets::Arkit;
    let pivots = super::gltf_rig::pivots(face).map(|p| p * METRES_PER_CM);
    let ibm: Vec<f32> = pivots
        .iter()
        .flat_map(|p| Mat4::from_translation(-*p).to_cols_array())
        .collect();
    let ibm = bin.floats(&ibm, "MAT4", false);
    let rest = super::gltf_rig::rotations(pose, jaw_on);
    // Nodes 1-5 are the joints; the body stays still.
    const FIRST_JOINT: usize = 1;
    let mut animations = Vec::new();
    if let Some(clip) = clip {
        let input = bin.floats(clip.times, "SCALAR", true);
        let w: Vec<f32> = match (kind, clip.arkit) {
            (Targets::Arkit, Some(frames)) => frames.iter().flatten().copied().collect(),
            _ => clip.poses.iter().flat_map(pose_weights).collect(),
        };
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        for t in super::gltf_clip::tracks(clip.poses, w, jaw_on, &pivots, METRES_PER_CM) {
            samplers.push(crate::wire::gltf::Sampler {
                input,
                output: bin.floats(&t.values, t.kind, false),
                interpolation: "LINEAR",
            });
            channels.push(Channel {
                sampler: samplers.len() - 1,
                target: ChannelTarget {
                    node: t.joint.map_or(0, |j| FIRST_JOINT + j),
                    path: t.path,
                },
            });
        }
        animations.push(Animation {
            name: "timeline".into(),
            samplers,
            channels,
        });
    }
    while !bin.data.len().is_multiple_of(4) {
        bin.data.push(0);
    }
    let named = |name| Node {
        name,
        ..Node::default()
    };
    let root = Document {
        extensions_used: Vec::new(),
        extensions: None,
        asset: Asset {
            version: "2.0",
            generator: concat!("fuzzyface ", env!("CARGO_PKG_VERSION")),
        },
        scene: 0,
        scenes: vec![SceneJson {
            name: "fuzzyface",
            nodes: vec![0, 1 + super::gltf_rig::JOINTS.len()],
        }],
        nodes: {
            let mut nodes = vec![Node {
                mesh: Some(0),
                skin: Some(0),
                ..named("fuzzyface_head")
            }];
            for (j, name) in super::gltf_rig::JOINTS.iter().enumerate() {
                let parent = super::gltf_rig::PARENT[j];
                let children: Vec<usize> = (0..super::gltf_rig::JOINTS.len())
                    .filter(|&k| super::gltf_rig::PARENT[k] == Some(j))
                    .map(|k| FIRST_JOINT + k)
                    .collect();
                let mut offset = pivots[j] - parent.map_or(Vec3::ZERO, |p| pivots[p]);
                if j == super::gltf_rig::HEAD {
                    // The still pose's move of the head.
                    offset += super::gltf_rig::head_shift(pose) * METRES_PER_CM;
                }
                nodes.push(Node {
                    children: (!children.is_empty()).then_some(children),
                    translation: (offset != Vec3::ZERO).then(|| wide(offset.to_array())),
                    rotation: (rest[j] != Quat::IDENTITY).then(|| wide(rest[j].to_array())),
                    ..named(name)
                });
            }
            nodes.push(Node {
                children: Some(vec![FIRST_JOINT]),
                ..named("fuzzyface_rig")
            });
            nodes
        },
        skins: vec![Skin {
            name: "fuzzyface_rig",
            joints: (0..super::gltf_rig::JOINTS.len())
                .map(|j| FIRST_JOINT + j)
                .collect(),
            skeleton: FIRST_JOINT,
            inverse_bind_matrices: ibm,
        }],
        materials: vec![Material {
            name: "vertex colours",
            pbr: Pbr {
                base_color_factor: [1.0, 1.0, 1.0, 1.0],
                metallic_factor: 0.0,
                roughness_factor: 0.65,
            },
            double_sided: true,
        }],
        meshes: vec![Mesh {
            name: "fuzzyface_head_mesh",
            primitives: vec![Primitive {
                attributes: Attributes {
                    position,
                    normal,
                    color,
                    joints,
                    weights: weights_acc,
                },
                indices,
                material: 0,
                targets,
            }],
            weights: pose_weights(pose).into_iter().map(f64::from).collect(),
            extras: MeshExtras {
                target_names: names,
            },
        }],
        extras: DocumentExtras {
            units: "metres",
            axes: "+x subject's left, +y up, +z out of the face",
            jaw: format!("node `jaw` rotates about +x by jaw x {MAX_JAW_DEGREES} degrees; skinning matches fuzzyface's jaw to {JAW_TOLERANCE_CM} cm"),
        },
        animations,
        buffers: vec![Buffer {
            byte_length: bin.data.len(),
        }],
        buffer_views: bin.views,
        accessors: bin.accessors,
    };
    (root, bin.data)
}
