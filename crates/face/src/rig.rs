mod baked;
mod bytes;
mod fields;
mod live;
mod normals;

use glam::Vec3;

use crate::buffer::Buffer;
use model::{Fmcv, Muscle};

use fields::{
    carry_upper_lip, jaw_weights, limit_lid_closure, mirror_map, mirrored, muscle_field, seal_lips,
    skin_neighbours, smooth_field, tangent_on_lids, SMOOTHING_PASSES,
};
pub use live::head_rotation;
use live::Live;
pub use normals::vertex_normals;
use normals::PoseNormals;

use crate::pose::{sanitize, Gaze, Pose, MAX_GAZE_PITCH};

use crate::landmarks::{find_landmarks, Landmark};
use crate::mesh::{build, Layout, Mesh, Side};
use crate::wrinkles::{darkening, MAX_DARKENING};

pub use crate::pose::MUSCLES;

/// Identifies the code that builds the face: a face stored by
/// [`Face::to_bytes`] is this build's face only under the same id.
pub const BUILD_ID: &str = env!("FACE_BUILD_ID");

/// No vertex moves farther than this from rest, in cm, for any pose
/// in `[0, 1]`. [`Face::displacement_bound`] computes the bound from the
/// fields and the jaw (about 6.6 cm, mostly the chin at full jaw opening);
/// the tests check it and sample random FMCVs against it.
pub const MAX_DISPLACEMENT: f32 = 7.0;

/// Largest jaw rotation (jaw value 1), in degrees.
pub const MAX_JAW_DEGREES: f32 = 14.0;

/// A precomputed displacement field: sparse vertex indices and their
/// displacement at contraction 1.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Field {
    pub vertices: Buffer<u32>,
    pub displacements: Buffer<Vec3>,
}

/// The muscle-driven face: the rest mesh, one field per muscle and side,
/// the jaw weights and the landmarks. Immutable after construction; posing
/// is a pure function of the pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    mesh: Mesh,
    layout: Layout,
    /// Index `muscle * 2 + side` (side 0 left, 1 right).
    fields: Vec<Field>,
    jaw_vertices: Vec<u32>,
    jaw_weights: Vec<f32>,
    jaw_pivot: Vec3,
    landmarks: Vec<(Landmark, u32)>,
    /// Index `muscle * 2 + side`: wrinkle darkening at contraction 1.
    wrinkles: Vec<(Vec<u32>, Vec<f32>)>,
    normals: PoseNormals,
    /// Eyes, lids, head and breath (derived from the mesh and layout),
    /// worked out when a pose first needs them: a still of the muscles
    /// alone never does.
    live: LazyLive,
}

/// [`Live`], built on first use. Derived from the mesh and layout, so
/// two faces compare by those alone.
#[derive(Debug, Clone, Default)]
struct LazyLive(std::sync::OnceLock<Live>);

impl PartialEq for LazyLive {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Face {
    /// The living channels' rig (eyes, lids, head, breath).
    fn live(&self) -> &Live {
        self.live
            .0
            .get_or_init(|| Live::new(&self.mesh, &self.layout))
    }
}

impl Default for Face {
    fn default() -> Self {
        Face::new()
    }
}

impl Face {
    /// Builds the procedural face and its muscles (deterministic).
    pub fn new() -> Face {
        let (mesh, layout) = build();
        let mut dense: Vec<Vec<Vec3>> = Vec::new();
        let neighbours = skin_neighbours(&mesh, layout.skin_count);
        // The right side's field is the left's mirror image, so the face
        // stays exactly symmetric (the triangulation is not, and the
        // smoothing follows it).
        let mirror = mirror_map(&mesh);
        for m in Muscle::FACIAL.iter() {
            let mut f = muscle_field(*m, Side::Left, &mesh, &layout);
            // The lip presser's sheet is smooth by construction and is
            // zero on the lip line; averaging would carry each lip's
            // squeeze onto the line, where the lips meet.
            if *m != Muscle::OrbicularisOris {
                smooth_field(&mut f, &neighbours, SMOOTHING_PASSES);
            }
            tangent_on_lids(&mut f, &mesh, &layout);
            let right = mirrored(&f, &mirror);
            dense.push(f);
            dense.push(right);
        }
        seal_lips(&mut dense, &layout, &neighbours, &mirror);
        carry_upper_lip(&mut dense, &mesh, &layout);
        limit_lid_closure(&mut dense, &mesh, &layout);
        let fields: Vec<Field> = dense
            .into_iter()
            .map(|d| {
                let mut f = Field::default();
                for (v, x) in d.into_iter().enumerate() {
                    if x != Vec3::ZERO {
                        f.vertices.make_mut().push(v as u32);
                        f.displacements.make_mut().push(x);
                    }
                }
                f
            })
            .collect();
        let (jaw_vertices, jaw_weights) = jaw_weights(&mesh, &layout);
        let landmarks = find_landmarks(&mesh, &layout);
        let mut wrinkles = Vec::new();
        for m in Muscle::FACIAL.iter() {
            for side in Side::BOTH {
                let (mut vs, mut ds) = (Vec::new(), Vec::new());
                for v in 0..layout.skin_count {
                    let d = darkening(*m, side.sign(), mesh.positions[v]);
                    if d > 1e-3 {
                        vs.push(v as u32);
                        ds.push(d);
                    }
                }
                wrinkles.push((vs, ds));
            }
        }
        let normals = PoseNormals::new(&mesh, &fields, &jaw_vertices);
        let live = LazyLive::default();
        Face {
            live,
            wrinkles,
            mesh,
            layout,
            fields,
            jaw_vertices,
            jaw_weights,
            jaw_pivot: Vec3::new(0.0, -1.0, -3.8),
            landmarks,
            normals,
        }
    }

    /// The rest mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Wrinkle darkening of `muscle` on `side` at full contraction: skin
    /// vertices and the fraction each darkens by (see [`Face::shade_into`];
    /// empty for the jaw).
    pub fn wrinkle(&self, muscle: Muscle, side: Side) -> (&[u32], &[f32]) {
        if muscle.is_jaw() {
            return (&[], &[]);
        }
        let (vs, ds) = &self.wrinkles[muscle.index() * 2 + side.index()];
        (vs, ds)
    }

    /// Displacement field of `muscle` on `side` at full contraction (empty
    /// for the jaw, which rotates).
    pub fn field(&self, muscle: Muscle, side: Side) -> &Field {
        static EMPTY: Field = Field {
            vertices: Buffer::new(),
            displacements: Buffer::new(),
        };
        if muscle.is_jaw() {
            return &EMPTY;
        }
        &self.fields[muscle.index() * 2 + side.index()]
    }

    /// Jaw weights: vertices the jaw moves and how much of its rotation
    /// each follows.
    pub fn jaw_weights(&self) -> (&[u32], &[f32]) {
        (&self.jaw_vertices, &self.jaw_weights)
    }

    /// The temporomandibular axis: a line along `x` through this point.
    pub fn jaw_pivot(&self) -> Vec3 {
        self.jaw_pivot
    }

    /// Vertex index of a landmark.
    pub fn landmark(&self, landmark: Landmark) -> u32 {
        self.landmarks
            .iter()
            .find(|(l, _)| *l == landmark)
            .map(|(_, v)| *v)
            .expect("every landmark is placed at construction")
    }

    /// All landmarks and their vertices.
    pub fn landmarks(&self) -> &[(Landmark, u32)] {
        &self.landmarks
    }

    /// Upper and lower copy of each vertex along the mouth slit, right
    /// corner to left.
    pub fn mouth_rim(&self) -> &[(u32, u32)] {
        &self.layout.mouth_rim
    }

    /// Upper and lower lid margin pairs of the eye on `side`, medial to
    /// lateral.
    pub fn eye_rim(&self, side: Side) -> &[(u32, u32)] {
        &self.layout.eye_rims[side.index()]
    }

    /// Poses the face: rest + sum of contraction x field, then the jaw
    /// rotation; then the living channels: the lids follow the gaze and
    /// blink, the eyes turn, the chest breathes and the head turns about
    /// the neck. Writes every vertex position into `out`.
    pub fn deform_into(&self, a: &Pose, out: &mut Vec<Vec3>) {
        out.clear();
        out.extend_from_slice(&self.mesh.positions);
        // Clamped, with the brow lowerers' gain.
        let a = a.effective();
        for m in 0..MUSCLES {
            for (s, c) in [(0, a.left[m]), (1, a.right[m])] {
                if c == 0.0 {
                    continue;
                }
                let f = &self.fields[m * 2 + s];
                for (&v, &d) in f.vertices.iter().zip(&f.displacements) {
                    out[v as usize] += d * c;
                }
            }
        }
        let jaw = a.jaw;
        if jaw > 0.0 {
            let angle = jaw * MAX_JAW_DEGREES.to_radians();
            let pivot = self.jaw_pivot;
            for (&v, &w) in self.jaw_vertices.iter().zip(&self.jaw_weights) {
                let (s, c) = (angle * w).sin_cos();
                let q = out[v as usize] - pivot;
                out[v as usize] = pivot + Vec3::new(q.x, q.y * c - q.z * s, q.y * s + q.z * c);
            }
        }
        if a.is_live() {
            self.live().apply(&a, out);
        }
    }

    /// Per vertex, the share of the head's rotation it takes (see
    /// [`crate::Head`]): 1 above the neck, rising from 0 to 1 up the neck,
    /// 0 on the bust.
    pub fn head_shares(&self) -> Vec<f32> {
        self.live().shares()
    }

    /// The eyeball vertices of `side` and the centre they turn about.
    pub fn eye(&self, side: Side) -> (&[u32], Vec3) {
        self.live().eye(side.index())
    }

    /// What a full blink moves on `side` from rest, as a field (cm): the
    /// lids' displacement at blink 1 with every muscle at rest, for rigs
    /// that blink with a morph target.
    pub fn blink_field(&self, side: Side) -> Field {
        let closed = self.deform(&Pose {
            blink: 1.0,
            ..Pose::NEUTRAL
        });
        let rest = &self.mesh.positions;
        self.moved(&closed, |v| rest[v].x.signum() == side.sign())
    }

    /// The field of what `posed` moves from rest, at the vertices `keep`
    /// takes.
    fn moved(&self, posed: &[Vec3], keep: impl Fn(usize) -> bool) -> Field {
        let mut f = Field::default();
        for (v, (p, r)) in posed.iter().zip(&self.mesh.positions).enumerate() {
            if *p != *r && keep(v) {
                f.vertices.make_mut().push(v as u32);
                f.displacements.make_mut().push(*p - *r);
            }
        }
        f
    }

    /// What the lids' follow of a full vertical gaze moves, as a field
    /// (cm): the lids at gaze pitch `+MAX_GAZE_PITCH` (`up`) or
    /// `-MAX_GAZE_PITCH` with every muscle at rest, without the eyeballs
    /// (an eye joint turns those), for rigs that turn the eyes with joints.
    pub fn lid_follow_field(&self, up: bool) -> Field {
        let pitch = if up { MAX_GAZE_PITCH } else { -MAX_GAZE_PITCH };
        let looked = self.deform(&Pose {
            gaze: Gaze { yaw: 0.0, pitch },
            ..Pose::NEUTRAL
        });
        let mut eyeball = vec![false; looked.len()];
        for side in Side::BOTH {
            for &v in self.eye(side).0 {
                eyeball[v as usize] = true;
            }
        }
        self.moved(&looked, |v| !eyeball[v])
    }

    /// The tongue: each mouth vertex with how much of it is tongue (its
    /// colour between the cavity's and the tongue's, 0 to 1), where above
    /// 0, for rigs that move it.
    pub fn tongue(&self) -> Vec<(u32, f32)> {
        use crate::mesh::{CAVITY, TONGUE};
        let axis = TONGUE - CAVITY;
        (0..self.mesh.positions.len())
            .filter(|&v| self.mesh.tags[v] == crate::Tag::Mouth)
            .filter_map(|v| {
                let t = ((self.mesh.colors[v] - CAVITY).dot(axis) / axis.length_squared())
                    .clamp(0.0, 1.0);
                (t > 0.0).then_some((v as u32, t))
            })
            .collect()
    }

    /// `side`'s lids turned about the eye's horizontal axis, the upper by
    /// `upper` and the lower by `lower` degrees (positive up), as a field
    /// (cm), every muscle at rest: for rigs that move the lids apart from
    /// the rig's own coupling to the gaze.
    pub fn lids_turned(&self, side: Side, upper: f32, lower: f32) -> Field {
        let mut out = self.mesh.positions.to_vec();
        self.live().turn_lids(
            side.index(),
            upper.to_radians(),
            lower.to_radians(),
            &mut out,
        );
        self.moved(&out, |_| true)
    }

    /// The point the head turns about (see [`crate::Head`]).
    pub fn neck_pivot(&self) -> Vec3 {
        live::NECK_PIVOT
    }

    /// Vertex colours of the pose: the rest colours darkened along the
    /// wrinkles and folds of the contracted muscles, by at most
    /// [`crate::MAX_DARKENING`].
    pub fn shade_into(&self, a: &Pose, out: &mut Vec<Vec3>) {
        out.clear();
        out.extend_from_slice(&self.mesh.colors);
        let mut total: Vec<f32> = Vec::new();
        for m in 0..MUSCLES {
            for (s, c) in [(0, a.left[m]), (1, a.right[m])] {
                let c = sanitize(c);
                if c == 0.0 {
                    continue;
                }
                if total.is_empty() {
                    total.resize(out.len(), 0.0);
                }
                let (vs, ds) = &self.wrinkles[m * 2 + s];
                for (&v, &d) in vs.iter().zip(ds) {
                    total[v as usize] += d * c;
                }
            }
        }
        for (c, t) in out.iter_mut().zip(total) {
            if t > 0.0 {
                *c *= 1.0 - t.min(MAX_DARKENING);
            }
        }
    }

    /// Posed colours, as a new vector.
    pub fn shade(&self, a: &Pose) -> Vec<Vec3> {
        let mut out = Vec::new();
        self.shade_into(a, &mut out);
        out
    }

    /// An upper bound on how far any vertex can move over all poses
    /// in `[0, 1]`: per vertex, the sum of its field lengths plus the
    /// chord of the full jaw rotation (rotating a displaced point moves it
    /// at most that much more).
    pub fn displacement_bound(&self) -> f32 {
        let mut sum = vec![0.0f32; self.mesh.positions.len()];
        for f in &self.fields {
            for (&v, d) in f.vertices.iter().zip(&f.displacements) {
                sum[v as usize] += d.length();
            }
        }
        for (&v, &w) in self.jaw_vertices.iter().zip(&self.jaw_weights) {
            let chord = 2.0 * (w.min(1.0) * MAX_JAW_DEGREES.to_radians() / 2.0).sin();
            let r = (self.mesh.positions[v as usize] - self.jaw_pivot).length() + sum[v as usize];
            sum[v as usize] += r * chord;
        }
        sum.into_iter().fold(0.0, f32::max)
    }

    /// One-sided triangles (the skin and the eyeballs) that `posed` folds
    /// over: their normal turns by more than 90 degrees from the rest
    /// normal, so the surface has inverted there. Triangles without area at
    /// rest (the slivers at the eyeballs' back poles, under 1e-6 cm²) have
    /// no direction to keep and are not counted. Returns triangle indices
    /// (into the mesh's triangles).
    pub fn folded_triangles(&self, posed: &[Vec3]) -> Vec<u32> {
        self.folded_from(posed, |_| glam::Quat::IDENTITY)
    }

    /// [`Face::folded_triangles`] for a pose that may turn the head:
    /// each triangle's rest normal is first turned as the head's rotation
    /// carries its first vertex (fully above the neck, by its share on the
    /// neck), so a triangle counts only where the skin itself inverted.
    pub fn folds(&self, a: &Pose, posed: &[Vec3]) -> Vec<u32> {
        let rotations = self.live().rotations(a.clamped().head);
        self.folded_from(posed, |v| rotations[v])
    }

    /// The one-sided triangles whose posed normal turns by more than 90
    /// degrees from their rest normal turned by `turn` of their first
    /// vertex.
    fn folded_from(&self, posed: &[Vec3], turn: impl Fn(usize) -> glam::Quat) -> Vec<u32> {
        let rest = &self.mesh.positions;
        self.mesh.triangles[..self.mesh.one_sided]
            .iter()
            .enumerate()
            .filter(|(_, t)| {
                let [a, b, c] = t.map(|i| i as usize);
                let n0 = turn(a) * (rest[b] - rest[a]).cross(rest[c] - rest[a]);
                let n1 = (posed[b] - posed[a]).cross(posed[c] - posed[a]);
                // |n0| is twice the area: 2e-6 is an area of 1e-6 cm².
                n0.dot(n1) <= 0.0 && n0.length_squared() > 4e-12
            })
            .map(|(i, _)| i as u32)
            .collect()
    }

    /// Convenience: a new vector with the posed positions.
    pub fn deform(&self, a: &Pose) -> Vec<Vec3> {
        let mut out = Vec::with_capacity(self.mesh.positions.len());
        self.deform_into(a, &mut out);
        out
    }

    /// Posed positions for an FMCV (both sides alike).
    pub fn pose(&self, fmcv: &Fmcv) -> Vec<Vec3> {
        self.deform(&Pose::from_fmcv(fmcv))
    }
}
