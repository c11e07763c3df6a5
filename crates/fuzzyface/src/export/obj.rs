//! Wavefront OBJ: one posed face with vertex colours.

use std::fmt::Write as _;

use face::{Face, Pose};

use super::gltf::unit_normals;

/// A posed face as Wavefront OBJ, vertex colours as `v x y z r g b`
/// (sRGB in [0, 1]), with normals.
pub fn obj(face: &Face, pose: &Pose) -> String {
    let positions = face.deform(pose);
    let normals = unit_normals(&positions, &face.mesh().triangles);
    let mut s = String::with_capacity(positions.len() * 80);
    let _ = writeln!(
        s,
        "# fuzzyface {}: a posed face, {} vertices, {} triangles; centimetres, +y up, +z out of the face",
        env!("CARGO_PKG_VERSION"),
        positions.len(),
        face.mesh().triangles.len()
    );
    let _ = writeln!(s, "o fuzzyface");
    for (p, c) in positions.iter().zip(&face.mesh().colors) {
        let _ = writeln!(s, "v {} {} {} {} {} {}", p.x, p.y, p.z, c.x, c.y, c.z);
    }
    for n in &normals {
        let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
    }
    for t in &face.mesh().triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    s
}
