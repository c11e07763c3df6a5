//! Vertex normals of a pose: from scratch ([`vertex_normals`]) or only
//! where the skin can move ([`Face::normals_into`]).

use glam::{Vec3, Vec3A};

use super::{Face, Field};
use crate::buffer::Buffer;
use crate::mesh::Mesh;
use crate::pose::Pose;

impl Face {
    /// Per-vertex normals of the pose of this face at `a` (`posed` from
    /// [`Face::deform_into`] with the same pose): the same values as
    /// [`vertex_normals`], recomputed only where the muscles or, when it
    /// is open, the jaw can move the skin, and copied from the rest pose
    /// elsewhere (the back of the head, the hair, the bust).
    pub fn normals_into(&self, a: &Pose, posed: &[Vec3], out: &mut Vec<Vec3>) {
        let n = &self.normals;
        if posed.len() != n.rest.len() || a.is_live() {
            // Not a pose of this face, or one whose eyes, lids, head or
            // chest moved: every normal from scratch.
            return vertex_normals(posed, &self.mesh.triangles, out);
        }
        out.clear();
        out.extend_from_slice(&n.rest);
        NORMAL_SUMS.with_borrow_mut(|sums| {
            // Every sum read is zeroed below first; a fresh buffer is not
            // written at all (its pages stay untouched where no region is).
            grow_zeroed(sums, posed.len());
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
}

/// What [`Face::normals_into`] recomputes, with the jaw open and closed,
/// and the rest normals for everything else.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct PoseNormals {
    with_jaw: Region,
    without_jaw: Region,
    rest: Buffer<Vec3>,
}

impl PoseNormals {
    pub(super) fn write(&self, w: &mut super::bytes::Writer) {
        for r in [&self.with_jaw, &self.without_jaw] {
            w.u32s(&r.vertices);
            w.u32s(&r.triangles);
        }
        w.vec3s(&self.rest);
    }

    /// Whether the indices fit a mesh of `vertices` and `triangles`.
    pub(super) fn fits(&self, vertices: usize, triangles: usize) -> bool {
        self.rest.len() == vertices
            && [&self.with_jaw, &self.without_jaw]
                .iter()
                .all(|r| below(&r.vertices, vertices) && below(&r.triangles, triangles))
    }

    pub(super) fn read(r: &mut super::bytes::Reader<'_>) -> Option<PoseNormals> {
        let mut region = || {
            Some(Region {
                vertices: r.u32s()?,
                triangles: r.u32s()?,
            })
        };
        let with_jaw = region()?;
        let without_jaw = region()?;
        Some(PoseNormals {
            with_jaw,
            without_jaw,
            rest: r.vec3s()?,
        })
    }
}

/// Whether every index in `xs` is below `n`: a branch-free maximum,
/// which vectorises.
pub(super) fn below(xs: &[u32], n: usize) -> bool {
    xs.is_empty() || (xs.iter().fold(0, |m, &i| m.max(i)) as usize) < n
}

/// The vertices on a triangle that can move, and the triangles around
/// them in index order (so each sum adds in the same order as
/// [`vertex_normals`]).
#[derive(Debug, Clone, PartialEq)]
struct Region {
    vertices: Buffer<u32>,
    triangles: Buffer<u32>,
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
    pub(super) fn new(mesh: &Mesh, fields: &[Field], jaw: &[u32]) -> PoseNormals {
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
            rest: rest.into(),
        }
    }
}

thread_local! {
    /// Normal sums, reused between calls on one thread.
    static NORMAL_SUMS: std::cell::RefCell<Vec<Vec3A>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// `sums.resize(n, Vec3A::ZERO)`; an empty buffer without room is
/// allocated zeroed instead, which the system does without touching the
/// pages (a page costs a fault when first written, not before).
fn grow_zeroed(sums: &mut Vec<Vec3A>, n: usize) {
    if sums.capacity() >= n || n == 0 || !sums.is_empty() {
        sums.resize(n, Vec3A::ZERO);
        return;
    }
    let Ok(layout) = std::alloc::Layout::array::<Vec3A>(n) else {
        sums.resize(n, Vec3A::ZERO);
        return;
    };
    // SAFETY: the layout has a non-zero size (n > 0); all-zero bytes are
    // `Vec3A::ZERO` (four zero floats); and a block from the global
    // allocator with `Layout::array::<Vec3A>(n)` is what
    // `Vec::from_raw_parts` takes for capacity `n` (it is freed with the
    // same layout).
    *sums = unsafe {
        let p = std::alloc::alloc_zeroed(layout).cast::<Vec3A>();
        if p.is_null() {
            std::alloc::handle_alloc_error(layout);
        }
        Vec::from_raw_parts(p, n, n)
    };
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

/// Per-vertex normals of `positions` over `triangles`, area-weighted.
///
/// The sums are kept in SIMD vectors (`Vec3A`, one reused buffer per
/// thread): adding a face normal to a vertex is then one load, add and
/// store instead of three of each.
pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]], out: &mut Vec<Vec3>) {
    NORMAL_SUMS.with_borrow_mut(|sums| {
        sums.clear();
        grow_zeroed(sums, positions.len());
        for &t in triangles {
            add_face_normal(positions, t, sums);
        }
        out.clear();
        out.extend(sums.iter().map(|n| Vec3::from(n.normalize_or_zero())));
    });
}
