use glam::{Vec3, Vec3A};
use model::{brow_lowerer_gain, Fmcv, Muscle};

use crate::landmarks::{find_landmarks, Landmark};
use crate::mesh::{build, Layout, Mesh, Side, Tag};
use crate::muscles::{brow_sheet, lip_press_sheet, mask_weight, orbit_sheet, parts, Mask};
use crate::shape::*;
use crate::wrinkles::{darkening, MAX_DARKENING};

/// The 17 muscles of Table 1 (the jaw is separate).
pub const MUSCLES: usize = model::FACIAL_MUSCLES;

/// No vertex moves farther than this from rest, in cm, for any activation
/// in `[0, 1]`. [`Face::displacement_bound`] computes the bound from the
/// fields and the jaw (about 6.6 cm, mostly the chin at full jaw opening);
/// the tests check it and sample random FMCVs against it.
pub const MAX_DISPLACEMENT: f32 = 7.0;

/// Largest jaw rotation (jaw value 1), in degrees.
pub const MAX_JAW_DEGREES: f32 = 14.0;

/// Contractions driving the face: one value per muscle and side, and the
/// jaw. Values are clamped to `[0, 1]` when applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Activation {
    pub left: [f32; MUSCLES],
    pub right: [f32; MUSCLES],
    pub jaw: f32,
}

impl Activation {
    pub const NEUTRAL: Activation = Activation {
        left: [0.0; MUSCLES],
        right: [0.0; MUSCLES],
        jaw: 0.0,
    };

    /// Both sides from one FMCV, as in the paper.
    pub fn from_fmcv(fmcv: &Fmcv) -> Activation {
        let mut a = Activation::NEUTRAL;
        for (m, v) in fmcv.iter() {
            a.set(m, None, v as f32);
        }
        a
    }

    /// Sets `muscle` on one side, or on both with `None`. The jaw ignores
    /// the side.
    pub fn set(&mut self, muscle: Muscle, side: Option<Side>, value: f32) {
        if muscle.is_jaw() {
            self.jaw = value;
            return;
        }
        let i = muscle.index();
        match side {
            Some(Side::Left) => self.left[i] = value,
            Some(Side::Right) => self.right[i] = value,
            None => {
                self.left[i] = value;
                self.right[i] = value;
            }
        }
    }

    /// The contractions the fields are scaled by: the brow lowerers carry
    /// [`model::brow_lowerer_gain`] of their side (frontalis medialis
    /// overrides them; together they share one brow); every other value
    /// is as given, clamped to `[0, 1]` (NaN as 0). A glTF rig reproduces
    /// the pose with these as its morph weights.
    pub fn effective(&self) -> Activation {
        let mut out = Activation {
            left: self.left.map(sanitize),
            right: self.right.map(sanitize),
            jaw: sanitize(self.jaw),
        };
        let lowerers = [
            Muscle::DepressorSupercilii.index(),
            Muscle::CorrugatorSupercilii.index(),
            Muscle::DepressorGlabellae.index(),
        ];
        debug_assert!(lowerers.iter().all(|&i| Muscle::ALL[i].is_brow_lowerer()));
        let m8 = Muscle::FrontalisMedialis.index();
        for side in [&mut out.left, &mut out.right] {
            let sum: f32 = lowerers.iter().map(|&i| side[i]).sum();
            let gain = brow_lowerer_gain(side[m8] as f64, sum as f64) as f32;
            for &i in &lowerers {
                side[i] *= gain;
            }
        }
        out
    }

    pub fn get(&self, muscle: Muscle, side: Side) -> f32 {
        if muscle.is_jaw() {
            return self.jaw;
        }
        match side {
            Side::Left => self.left[muscle.index()],
            Side::Right => self.right[muscle.index()],
        }
    }
}

/// A precomputed displacement field: sparse vertex indices and their
/// displacement at contraction 1.
#[derive(Debug, Clone, Default)]
pub struct Field {
    pub vertices: Vec<u32>,
    pub displacements: Vec<Vec3>,
}

/// The muscle-driven face: the rest mesh, one field per muscle and side,
/// the jaw weights and the landmarks. Immutable after construction; posing
/// is a pure function of the activation.
#[derive(Debug, Clone)]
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
}

/// What [`Face::normals_into`] recomputes, with the jaw open and closed,
/// and the rest normals for everything else.
#[derive(Debug, Clone)]
struct PoseNormals {
    with_jaw: Region,
    without_jaw: Region,
    rest: Vec<Vec3>,
}

/// The vertices on a triangle that can move, and the triangles around
/// them in index order (so each sum adds in the same order as
/// [`vertex_normals`]).
#[derive(Debug, Clone)]
struct Region {
    vertices: Vec<u32>,
    triangles: Vec<u32>,
}

impl Region {
    fn new(mesh: &Mesh, movable: &[bool]) -> Region {
        // Vertices of moving triangles change normal, and every triangle
        // around them contributes.
        let mut dirty = vec![false; movable.len()];
        for t in &mesh.triangles {
            if t.iter().any(|&v| movable[v as usize]) {
                for &v in t {
                    dirty[v as usize] = true;
                }
            }
        }
        Region {
            vertices: (0..movable.len() as u32)
                .filter(|&v| dirty[v as usize])
                .collect(),
            triangles: (0..mesh.triangles.len() as u32)
                .filter(|&t| {
                    mesh.triangles[t as usize]
                        .iter()
                        .any(|&v| dirty[v as usize])
                })
                .collect(),
        }
    }
}

impl PoseNormals {
    fn new(mesh: &Mesh, fields: &[Field], jaw: &[u32]) -> PoseNormals {
        let mut movable = vec![false; mesh.positions.len()];
        for f in fields {
            for (&v, d) in f.vertices.iter().zip(&f.displacements) {
                movable[v as usize] |= *d != Vec3::ZERO;
            }
        }
        let without_jaw = Region::new(mesh, &movable);
        for &v in jaw {
            movable[v as usize] = true;
        }
        let mut rest = Vec::new();
        vertex_normals(&mesh.positions, &mesh.triangles, &mut rest);
        PoseNormals {
            with_jaw: Region::new(mesh, &movable),
            without_jaw,
            rest,
        }
    }
}

thread_local! {
    /// Normal sums, reused between calls on one thread.
    static NORMAL_SUMS: std::cell::RefCell<Vec<Vec3A>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Adds triangle `t`'s area-weighted normal to its three vertices' sums.
#[inline]
fn add_face_normal(positions: &[Vec3], t: [u32; 3], sums: &mut [Vec3A]) {
    let [a, b, c] = t.map(|i| i as usize);
    let pa = Vec3A::from(positions[a]);
    let n = (Vec3A::from(positions[b]) - pa).cross(Vec3A::from(positions[c]) - pa);
    sums[a] += n;
    sums[b] += n;
    sums[c] += n;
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
                        f.vertices.push(v as u32);
                        f.displacements.push(x);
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
        Face {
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

    /// Per-vertex normals of the pose of this face at `a` (`posed` from
    /// [`Face::deform_into`] with the same activation): the same values as
    /// [`vertex_normals`], recomputed only where the muscles or, when it
    /// is open, the jaw can move the skin, and copied from the rest pose
    /// elsewhere (the back of the head, the hair, the bust).
    pub fn normals_into(&self, a: &Activation, posed: &[Vec3], out: &mut Vec<Vec3>) {
        let n = &self.normals;
        if posed.len() != n.rest.len() {
            // Not a pose of this face: every normal from scratch.
            return vertex_normals(posed, &self.mesh.triangles, out);
        }
        out.clear();
        out.extend_from_slice(&n.rest);
        NORMAL_SUMS.with_borrow_mut(|sums| {
            sums.resize(posed.len(), Vec3A::ZERO);
            let region = if a.effective().jaw > 0.0 {
                &n.with_jaw
            } else {
                &n.without_jaw
            };
            for &v in &region.vertices {
                sums[v as usize] = Vec3A::ZERO;
            }
            for &t in &region.triangles {
                add_face_normal(posed, self.mesh.triangles[t as usize], sums);
            }
            for &v in &region.vertices {
                out[v as usize] = Vec3::from(sums[v as usize].normalize_or_zero());
            }
        });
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
            vertices: Vec::new(),
            displacements: Vec::new(),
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
    /// rotation. Writes every vertex position into `out`.
    pub fn deform_into(&self, a: &Activation, out: &mut Vec<Vec3>) {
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
    }

    /// Vertex colours of the pose: the rest colours darkened along the
    /// wrinkles and folds of the contracted muscles (see
    /// [`crate::wrinkles`]).
    pub fn shade_into(&self, a: &Activation, out: &mut Vec<Vec3>) {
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
    pub fn shade(&self, a: &Activation) -> Vec<Vec3> {
        let mut out = Vec::new();
        self.shade_into(a, &mut out);
        out
    }

    /// An upper bound on how far any vertex can move over all activations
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

    /// One-sided triangles (the skin; the eyeballs never move) that `posed`
    /// folds over: their normal turns by more
    /// than 90 degrees from the rest normal, so the surface has inverted
    /// there. Returns triangle indices (into the mesh's triangles).
    pub fn folded_triangles(&self, posed: &[Vec3]) -> Vec<u32> {
        let rest = &self.mesh.positions;
        self.mesh.triangles[..self.mesh.one_sided]
            .iter()
            .enumerate()
            .filter(|(_, t)| {
                let [a, b, c] = t.map(|i| i as usize);
                let n0 = (rest[b] - rest[a]).cross(rest[c] - rest[a]);
                let n1 = (posed[b] - posed[a]).cross(posed[c] - posed[a]);
                n0.dot(n1) <= 0.0 && n0.length_squared() > 0.0
            })
            .map(|(i, _)| i as u32)
            .collect()
    }

    /// Convenience: a new vector with the posed positions.
    pub fn deform(&self, a: &Activation) -> Vec<Vec3> {
        let mut out = Vec::with_capacity(self.mesh.positions.len());
        self.deform_into(a, &mut out);
        out
    }

    /// Posed positions for an FMCV (both sides alike).
    pub fn pose(&self, fmcv: &Fmcv) -> Vec<Vec3> {
        self.deform(&Activation::from_fmcv(fmcv))
    }
}

fn sanitize(c: f32) -> f32 {
    if c.is_nan() {
        0.0
    } else {
        c.clamp(0.0, 1.0)
    }
}

/// Dense field of one muscle: the sum of its linear parts, masked, with
/// displacements on the lids reduced to their part tangent to the sphere
/// round the eyeball.
fn muscle_field(muscle: Muscle, side: Side, mesh: &Mesh, layout: &Layout) -> Vec<Vec3> {
    let n = mesh.positions.len();
    let mut out = vec![Vec3::ZERO; n];
    let s = side.sign();
    if muscle == Muscle::OrbicularisOris {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            if matches!(
                mesh.tags[v],
                Tag::UpperLip | Tag::LowerLip | Tag::Skin | Tag::Chin
            ) {
                *slot = lip_press_sheet(s, mesh.positions[v]);
            }
        }
    }
    if matches!(
        muscle,
        Muscle::DepressorSupercilii | Muscle::CorrugatorSupercilii | Muscle::DepressorGlabellae
    ) {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            let d = brow_sheet(muscle, s, mesh.positions[v]);
            if d != Vec3::ZERO {
                *slot = d * mask_weight(Mask::BrowAndLid, s, mesh, layout, v);
            }
        }
    }
    if muscle == Muscle::OrbicularisOculiOrbitalis {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            let d = orbit_sheet(s, mesh.positions[v]);
            if d != Vec3::ZERO {
                *slot = d * mask_weight(Mask::Orbit, s, mesh, layout, v);
            }
        }
    }
    for part in parts(muscle, side) {
        for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
            let p = mesh.positions[v];
            let d = part.displacement(p);
            if d == Vec3::ZERO {
                continue;
            }
            let w = mask_weight(part.mask, s, mesh, layout, v);
            *slot += d * w;
        }
    }
    out
}

/// Passes of neighbour averaging applied to every muscle field. Waters'
/// zones end in creases (the angular and radial factors and the masks
/// have corners); averaging over the mesh smooths those out, so the skin
/// stretches gently and no pose folds it (the fold test checks).
const SMOOTHING_PASSES: usize = 24;

/// For each vertex, the vertex at its mirror image through `x = 0` (the
/// mesh is built symmetric; a vertex without one maps to itself).
fn mirror_map(mesh: &Mesh) -> Vec<u32> {
    let key = |p: Vec3| {
        (
            (p.x * 1e4).round() as i64,
            (p.y * 1e4).round() as i64,
            (p.z * 1e4).round() as i64,
        )
    };
    let mut at = std::collections::HashMap::new();
    for (v, p) in mesh.positions.iter().enumerate() {
        at.entry((key(*p), mesh.tags[v])).or_insert(v as u32);
    }
    mesh.positions
        .iter()
        .enumerate()
        .map(|(v, p)| {
            let q = Vec3::new(-p.x, p.y, p.z);
            *at.get(&(key(q), mesh.tags[v])).unwrap_or(&(v as u32))
        })
        .collect()
}

/// Skin vertex neighbours over the one-sided (skin) triangles. The slits
/// are not bridged: their two rows share no triangle.
fn skin_neighbours(mesh: &Mesh, skin_count: usize) -> Vec<Vec<u32>> {
    let mut n: Vec<Vec<u32>> = vec![Vec::new(); skin_count];
    for t in &mesh.triangles[..mesh.one_sided] {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3]);
            if a < skin_count && (b as usize) < skin_count {
                if !n[a].contains(&b) {
                    n[a].push(b);
                }
                if !n[b as usize].contains(&(a as u32)) {
                    n[b as usize].push(a as u32);
                }
            }
        }
    }
    n
}

/// Jacobi passes of `d <- (d + mean of neighbours) / 2`.
fn smooth_field(field: &mut [Vec3], neighbours: &[Vec<u32>], passes: usize) {
    let mut next = field.to_vec();
    for _ in 0..passes {
        for (v, nb) in neighbours.iter().enumerate() {
            if nb.is_empty() {
                continue;
            }
            let mean = nb.iter().map(|&u| field[u as usize]).sum::<Vec3>() / nb.len() as f32;
            next[v] = (field[v] + mean) * 0.5;
        }
        field[..neighbours.len()].copy_from_slice(&next[..neighbours.len()]);
    }
}

/// On and around the lids, keeps only the part of each displacement
/// tangent to the sphere round the eyeball.
fn tangent_on_lids(out: &mut [Vec3], mesh: &Mesh, layout: &Layout) {
    for (v, slot) in out.iter_mut().enumerate().take(layout.skin_count) {
        if *slot == Vec3::ZERO {
            continue;
        }
        let p = mesh.positions[v];
        for eye in [1.0f32, -1.0] {
            let rho = eye_rho(eye, p.x, p.y);
            if rho < 1.6 && p.z > 0.0 {
                // Keep only the part tangent to the sphere round the eye:
                // any sum of tangent moves leaves the vertex at least as
                // far from the eye centre as at rest. Fully on the lids,
                // fading out over the skin around them so the field has
                // no seam.
                let keep = 1.0 - smoothstep(0.95, 1.6, rho);
                let n = (p - eye_centre(eye)).normalize();
                *slot -= n * (slot.dot(n) * keep);
            }
        }
    }
}

/// Muscles at the mouth corners (zygomatic major, triangularis, risorius,
/// the corner parts of orbicularis oris) move the two lip margins alike,
/// so they keep the lips sealed; only the jaw and the muscles of one lip
/// part them.
fn seal_lips(fields: &mut [Vec<Vec3>], layout: &Layout, neighbours: &[Vec<u32>], mirror: &[u32]) {
    // Across the sealed slit the two copies of a rim vertex are one point
    // of the skin: joined, a few passes of averaging spread the corner
    // muscles' pull on the rim into both lips, so the rows next to the
    // rim do not lag behind it (they would fold with the jaw).
    let mut joined = neighbours.to_vec();
    for &(u, l) in &layout.mouth_rim {
        let (u, l) = (u as usize, l as usize);
        let (nu, nl) = (neighbours[u].clone(), neighbours[l].clone());
        joined[u].extend(nl);
        joined[l].extend(nu);
    }
    let corner_muscles = [
        Muscle::ZygomaticMajor,
        Muscle::Triangularis,
        Muscle::Risorius,
        Muscle::OrbicularisOris,
    ];
    // Both copies of each rim vertex take their mean: the lips move alike.
    let seal = |f: &mut [Vec3], press: bool| {
        for &(u, l) in &layout.mouth_rim {
            let (u, l) = (u as usize, l as usize);
            let mut mean = (f[u] + f[l]) * 0.5;
            if press {
                // The press closes both lips onto the lip line, which
                // stays where it is.
                mean.y = 0.0;
            }
            f[u] = mean;
            f[l] = mean;
        }
    };
    for m in corner_muscles {
        if m == Muscle::OrbicularisOris {
            for s in 0..2 {
                seal(&mut fields[m.index() * 2 + s], true);
            }
            continue;
        }
        // Sealed, smoothed across the slit and sealed again on the left,
        // then mirrored to the right, so the face stays symmetric.
        let f = &mut fields[m.index() * 2];
        seal(f, false);
        smooth_field(f, &joined, SEAL_PASSES);
        seal(f, false);
        fields[m.index() * 2 + 1] = mirrored(&fields[m.index() * 2], mirror);
    }
}

/// The right side's field from the left's: vertex `v` takes the
/// displacement of its mirror image, mirrored through `x = 0`.
fn mirrored(field: &[Vec3], mirror: &[u32]) -> Vec<Vec3> {
    (0..field.len())
        .map(|v| {
            let d = field[mirror[v] as usize];
            Vec3::new(-d.x, d.y, d.z)
        })
        .collect()
}

/// Passes of averaging across the sealed mouth slit (see `seal_lips`).
const SEAL_PASSES: usize = 6;

/// The lips touch at rest: a muscle that moves the lower lip's margin up
/// carries the upper margin with it, so no contraction makes the lower lip
/// pass above the upper.
/// The lift spreads up the upper lip's column, fading over
/// `CARRY_REACH` cm, so the lip is pushed up rather than creased.
fn carry_upper_lip(fields: &mut [Vec<Vec3>], mesh: &Mesh, layout: &Layout) {
    const CARRY_REACH: f32 = 1.2;
    let mut lift = vec![0.0f32; COLUMN_LIMIT];
    for f in fields.iter_mut() {
        lift.iter_mut().for_each(|x| *x = 0.0);
        let mut any = false;
        for &(u, l) in &layout.mouth_rim {
            let (u, l) = (u as usize, l as usize);
            if f[l].y > f[u].y {
                lift[layout.column[u] as usize] = f[l].y - f[u].y;
                any = true;
            }
        }
        if !any {
            continue;
        }
        for (v, d) in f.iter_mut().enumerate().take(layout.skin_count) {
            let col = layout.column[v] as usize;
            if col >= lift.len() || lift[col] == 0.0 || layout.lower_lip_side[v] {
                continue;
            }
            let h = mesh.positions[v].y - MOUTH_Y;
            if (-0.05..CARRY_REACH).contains(&h) {
                d.y += lift[col] * (1.0 - smoothstep(0.0, CARRY_REACH, h));
            }
        }
    }
}

/// More than the skin grid's column count.
const COLUMN_LIMIT: usize = 1024;

/// The eyelid margins may close the eye to at most 90 % of its opening
/// when every closing muscle is fully contracted, so the lids never cross.
/// A closing field is scaled down column by column where needed: fully on
/// the rims and lids, fading out over the skin beyond them, so the lids and
/// the skin round them move without a step (which would fold the skin).
fn limit_lid_closure(fields: &mut [Vec<Vec3>], mesh: &Mesh, layout: &Layout) {
    for rim in &layout.eye_rims {
        for &(u, l) in rim {
            let (u, l) = (u as usize, l as usize);
            let gap = mesh.positions[u].y - mesh.positions[l].y;
            let closure: f32 = fields
                .iter()
                .map(|f| (-f[u].y).max(0.0) + f[l].y.max(0.0))
                .sum();
            if closure <= 0.9 * gap {
                continue;
            }
            let scale = 0.9 * gap / closure;
            let col = layout.column[u];
            let (upper_y, lower_y) = (mesh.positions[u].y, mesh.positions[l].y);
            for f in fields.iter_mut() {
                if (-f[u].y).max(0.0) + f[l].y.max(0.0) <= 0.0 {
                    continue;
                }
                for (v, d) in f.iter_mut().enumerate().take(layout.skin_count) {
                    if layout.column[v] != col || mesh.positions[v].z < 0.0 {
                        continue;
                    }
                    // Fully on the rims and the lids, fading out over the
                    // skin beyond, so lid and skin move without a step.
                    let y = mesh.positions[v].y;
                    let from_rim = if layout.lower_lid_side[v] {
                        lower_y - y
                    } else {
                        y - upper_y
                    };
                    let far = smoothstep(0.45, 1.2, from_rim);
                    *d *= scale + (1.0 - scale) * far;
                }
            }
        }
    }
}

/// Jaw weights: 1 on the chin, lower lip and lower teeth; falling smoothly
/// to 0 toward the cheeks and nothing above the lip line.
fn jaw_weights(mesh: &Mesh, layout: &Layout) -> (Vec<u32>, Vec<f32>) {
    let mut vs = Vec::new();
    let mut ws = Vec::new();
    for (v, (&p, &tag)) in mesh.positions.iter().zip(&mesh.tags).enumerate() {
        let w = match tag {
            Tag::LowerTeeth => 1.0,
            Tag::Mouth => smoothstep(MOUTH_Y - 0.1, MOUTH_Y - 1.2, p.y),
            Tag::Skin | Tag::LowerLip | Tag::UpperLip | Tag::Chin | Tag::Scalp => {
                let ax = p.x.abs();
                let lateral = 1.0 - smoothstep(4.5, 7.0, ax);
                let back = smoothstep(-6.0, -2.0, p.z);
                // The upper lip near the corners follows a little, so
                // the opening is an oval rather than a grin.
                let corner = smoothstep(0.45 * MOUTH_HALF_WIDTH, MOUTH_HALF_WIDTH, ax)
                    * (1.0 - smoothstep(MOUTH_HALF_WIDTH, 1.6 * MOUTH_HALF_WIDTH, ax));
                let near = 1.0 - smoothstep(0.0, 0.9, p.y - MOUTH_Y);
                let upper = 0.4 * corner * near * back;
                let d = MOUTH_Y - p.y;
                // Along the lower lip the weight falls from 1 at the
                // middle to about a half at the corners: the corners
                // come down with the jaw, less than the middle.
                let k = 1.0 - smoothstep(0.0, 1.5 * MOUTH_HALF_WIDTH, ax);
                let rim = 0.45 + 0.55 * k;
                let vertical = rim + (1.0 - rim) * smoothstep(0.0, 2.8, d);
                let fade = 1.0 - smoothstep(1.0 * MOUTH_HALF_WIDTH, 2.2 * MOUTH_HALF_WIDTH, ax);
                let lower = vertical * fade.max(smoothstep(0.5, 3.5, d)) * lateral * back;
                // The slit separates the lips; beyond the corners the skin
                // is whole, so the two sides blend across the lip line over
                // a band that widens away from the corner.
                // At the corner itself both sides meet halfway.
                let hard = if layout.lower_lip_side[v] { 1.0 } else { 0.0 };
                let beyond = ax - MOUTH_HALF_WIDTH;
                let meet = 1.0 - smoothstep(0.0, 0.6, (p.y - MOUTH_Y).abs());
                let t = if beyond <= 0.0 {
                    hard + (0.5 - hard) * meet * smoothstep(-0.5, 0.0, beyond)
                } else {
                    let band = 0.15 + 0.6 * beyond;
                    let soft = smoothstep(band, -band, p.y - MOUTH_Y);
                    soft + (0.5 - soft) * meet * (1.0 - smoothstep(0.0, 0.4, beyond))
                };
                if tag == Tag::Scalp {
                    0.0
                } else {
                    upper + (lower - upper) * t
                }
            }
            _ => 0.0,
        };
        if w > 0.0 {
            vs.push(v as u32);
            ws.push(w);
        }
    }
    (vs, ws)
}

/// Per-vertex normals of `positions` over `triangles`, area-weighted.
///
/// The sums are kept in SIMD vectors (`Vec3A`, one reused buffer per
/// thread): adding a face normal to a vertex is then one load, add and
/// store instead of three of each.
pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]], out: &mut Vec<Vec3>) {
    NORMAL_SUMS.with_borrow_mut(|sums| {
        sums.clear();
        sums.resize(positions.len(), Vec3A::ZERO);
        for &t in triangles {
            add_face_normal(positions, t, sums);
        }
        out.clear();
        out.extend(sums.iter().map(|n| Vec3::from(n.normalize_or_zero())));
    });
}
