//! The built face as bytes and back ([`Face::to_bytes`],
//! [`Face::from_shared`]): building the rig takes a tenth of a second or
//! more, reading it back a millisecond or two, so a program that draws
//! one face can keep the build (the app caches it on disk, keyed by
//! [`super::BUILD_ID`], and maps the file). The read face equals the
//! built one to the bit, and borrows its large arrays from the bytes
//! ([`crate::Buffer`]).

use std::sync::Arc;

use super::bytes::{Reader, Writer};
use super::normals::PoseNormals;
use super::{Face, Field};
use crate::buffer::SharedBytes;
use crate::landmarks::Landmark;
use crate::mesh::{Layout, Mesh, Tag};

/// The first bytes of an encoded face, with the format's version.
const MAGIC: &[u8; 8] = b"ffface\x02\n";

impl Face {
    /// The face as bytes, for [`Face::from_bytes`].
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.0.extend_from_slice(MAGIC);
        let m = &self.mesh;
        w.vec3s(&m.positions);
        w.vec3s(&m.colors);
        w.byte_array(
            m.tags
                .iter()
                .map(|t| Tag::ALL.iter().position(|x| x == t).unwrap_or(0) as u8),
        );
        w.triangles(&m.triangles);
        w.len(m.one_sided);
        w.triangles(&m.light_triangles);
        w.len(m.light_one_sided);
        let l = &self.layout;
        w.bools(&l.lower_lip_side);
        w.bools(&l.lower_lid_side);
        w.u32s(&l.column);
        w.pairs(&l.eye_rims[0]);
        w.pairs(&l.eye_rims[1]);
        w.pairs(&l.mouth_rim);
        w.u32(l.mouth_corners[0]);
        w.u32(l.mouth_corners[1]);
        w.len(l.skin_count);
        w.len(self.fields.len());
        for f in &self.fields {
            w.u32s(&f.vertices);
            w.vec3s(&f.displacements);
        }
        w.u32s(&self.jaw_vertices);
        w.f32s(&self.jaw_weights);
        w.vec3(self.jaw_pivot);
        let all = Landmark::all();
        w.len(self.landmarks.len());
        for (l, v) in &self.landmarks {
            w.u32(all.iter().position(|x| x == l).unwrap_or(0) as u32);
            w.u32(*v);
        }
        w.len(self.wrinkles.len());
        for (vs, ds) in &self.wrinkles {
            w.u32s(vs);
            w.f32s(ds);
        }
        self.normals.write(&mut w);
        w.0
    }

    /// The face [`Face::to_bytes`] wrote; `None` for anything else (another
    /// format, a damaged or cut file), never a panic. Its arrays are
    /// borrowed from a copy of `bytes`.
    pub fn from_bytes(bytes: &[u8]) -> Option<Face> {
        Face::from_shared(Arc::new(bytes.to_vec()))
    }

    /// [`Face::from_bytes`] of shared bytes (a mapped file, say), whose
    /// large arrays the face borrows in place instead of copying them;
    /// the bytes live as long as the face or a clone of it.
    pub fn from_shared(bytes: SharedBytes) -> Option<Face> {
        if bytes.bytes().get(..MAGIC.len())? != MAGIC {
            return None;
        }
        let mut r = Reader::new(&bytes, MAGIC.len());
        let positions = r.vec3s()?;
        let colors = r.vec3s()?;
        let tags = r
            .byte_array()?
            .iter()
            .map(|&t| Tag::ALL.get(usize::from(t)).copied())
            .collect::<Option<Vec<Tag>>>()?;
        let triangles = r.triangles()?;
        let one_sided = r.len(0)?;
        let light_triangles = r.triangles()?;
        let light_one_sided = r.len(0)?;
        let mesh = Mesh {
            positions,
            colors,
            tags,
            triangles,
            one_sided,
            light_triangles,
            light_one_sided,
        };
        let layout = Layout {
            lower_lip_side: r.bools()?,
            lower_lid_side: r.bools()?,
            column: r.u32s()?.to_vec(),
            eye_rims: [r.pairs()?, r.pairs()?],
            mouth_rim: r.pairs()?,
            mouth_corners: [r.u32()?, r.u32()?],
            skin_count: r.len(0)?,
        };
        let count = r.len(16)?;
        let fields = (0..count)
            .map(|_| {
                Some(Field {
                    vertices: r.u32s()?,
                    displacements: r.vec3s()?,
                })
            })
            .collect::<Option<Vec<Field>>>()?;
        let jaw_vertices = r.u32s()?.to_vec();
        let jaw_weights = r.f32s()?.to_vec();
        let jaw_pivot = r.vec3()?;
        let all = Landmark::all();
        let count = r.len(8)?;
        let landmarks = (0..count)
            .map(|_| Some((*all.get(r.u32()? as usize)?, r.u32()?)))
            .collect::<Option<Vec<_>>>()?;
        let count = r.len(16)?;
        let wrinkles = (0..count)
            .map(|_| Some((r.u32s()?.to_vec(), r.f32s()?.to_vec())))
            .collect::<Option<Vec<_>>>()?;
        let normals = PoseNormals::read(&mut r)?;
        if !r.is_done() {
            return None;
        }
        let live = super::LazyLive::default();
        let face = Face {
            live,
            mesh,
            layout,
            fields,
            jaw_vertices,
            jaw_weights,
            jaw_pivot,
            landmarks,
            wrinkles,
            normals,
        };
        face.indices_fit().then_some(face)
    }

    /// Whether every vertex and triangle index of the face is in range (a
    /// decoded file could say otherwise, and posing would panic).
    fn indices_fit(&self) -> bool {
        let n = self.mesh.positions.len();
        let v = |i: u32| (i as usize) < n;
        // Whole arrays at once (they are megabytes, read on every load).
        let all = |xs: &[u32]| super::normals::below(xs, n);
        let m = &self.mesh;
        let l = &self.layout;
        m.colors.len() == n
            && m.tags.len() == n
            && all(m.triangles.as_flattened())
            && all(m.light_triangles.as_flattened())
            && m.one_sided <= m.triangles.len()
            && m.light_one_sided <= m.light_triangles.len()
            && l.lower_lip_side.len() == n
            && l.lower_lid_side.len() == n
            && l.column.len() == n
            && l.skin_count <= n
            && l.eye_rims
                .iter()
                .chain([&l.mouth_rim])
                .all(|r| r.iter().all(|&(a, b)| v(a) && v(b)))
            && l.mouth_corners.iter().all(|&i| v(i))
            && self.fields.len() == super::MUSCLES * 2
            && self
                .fields
                .iter()
                .all(|f| f.vertices.len() == f.displacements.len() && all(&f.vertices))
            && self.jaw_vertices.len() == self.jaw_weights.len()
            && all(&self.jaw_vertices)
            && self.landmarks.iter().all(|&(_, i)| v(i))
            && self
                .wrinkles
                .iter()
                .all(|(vs, ds)| vs.len() == ds.len() && vs.iter().all(|&i| v(i)))
            && self.normals.fits(n, m.triangles.len())
    }
}
