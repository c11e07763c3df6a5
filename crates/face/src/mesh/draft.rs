//! The mesh while it is built: growable vectors, turned into a
//! [`Mesh`]'s buffers when done.

use glam::Vec3;

use super::{Mesh, Tag};

/// A [`Mesh`] under construction: the same fields, as vectors.
pub(super) struct Draft {
    pub positions: Vec<Vec3>,
    pub colors: Vec<Vec3>,
    pub tags: Vec<Tag>,
    pub triangles: Vec<[u32; 3]>,
    pub one_sided: usize,
    pub light_triangles: Vec<[u32; 3]>,
    pub light_one_sided: usize,
}

impl Draft {
    pub fn finish(self) -> Mesh {
        Mesh {
            positions: self.positions.into(),
            colors: self.colors.into(),
            tags: self.tags,
            triangles: self.triangles.into(),
            one_sided: self.one_sided,
            light_triangles: self.light_triangles.into(),
            light_one_sided: self.light_one_sided,
        }
    }
}

/// The mesh and its per-vertex construction facts, as they grow.
pub(super) struct Builder {
    pub mesh: Draft,
    pub lower_lip_side: Vec<bool>,
    pub lower_lid_side: Vec<bool>,
    pub column: Vec<u32>,
}

impl Builder {
    pub fn push(&mut self, p: Vec3, c: Vec3, tag: Tag) -> u32 {
        let i = self.mesh.positions.len() as u32;
        self.mesh.positions.push(p);
        self.mesh.colors.push(c);
        self.mesh.tags.push(tag);
        self.lower_lip_side.push(false);
        self.lower_lid_side.push(false);
        self.column.push(u32::MAX);
        i
    }

    pub fn tri(&mut self, a: u32, b: u32, c: u32) {
        if a != b && b != c && a != c {
            self.mesh.triangles.push([a, b, c]);
        }
    }

    /// A grid patch `rows x cols` of given vertex indices; `wrap` joins the
    /// last column to the first.
    pub fn grid(&mut self, idx: &[Vec<u32>], wrap: bool) {
        let rows = idx.len();
        let cols = idx[0].len();
        let span = if wrap { cols } else { cols - 1 };
        for j in 0..rows - 1 {
            for i in 0..span {
                let i1 = (i + 1) % cols;
                let (a, b, c, d) = (idx[j][i], idx[j][i1], idx[j + 1][i], idx[j + 1][i1]);
                self.tri(a, b, d);
                self.tri(a, d, c);
            }
        }
    }
}
