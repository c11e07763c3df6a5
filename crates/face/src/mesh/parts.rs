//! The separate parts of the head: eyeballs, teeth, tongue and mouth
//! cavity, ears and neck with the bust.

use crate::shape::{eye_centre, EYE_RADIUS};
use glam::Vec3;

use super::{
    front_surface, mix, smoothstep, Builder, Tag, CAVITY, GUM, IRIS, IRIS_RIM, MOUTH_Y, PUPIL,
    SCLERA, SHIRT, SKIN, TONGUE, TOOTH,
};

/// A UV sphere around `c` with radii `r`, poles along `+z`; `color(n)`
/// colours by the unit direction.
#[allow(clippy::too_many_arguments)]
fn ellipsoid(
    b: &mut Builder,
    c: Vec3,
    r: Vec3,
    rings: usize,
    segs: usize,
    tag: Tag,
    inside_out: bool,
    color: impl Fn(Vec3) -> Vec3,
) -> Vec<Vec<u32>> {
    let mut idx = Vec::with_capacity(rings + 1);
    for j in 0..=rings {
        let beta = std::f32::consts::PI * j as f32 / rings as f32;
        let mut row = Vec::with_capacity(segs);
        for i in 0..segs {
            let alpha = std::f32::consts::TAU * i as f32 / segs as f32;
            let n = Vec3::new(
                beta.sin() * alpha.cos(),
                beta.sin() * alpha.sin(),
                beta.cos(),
            );
            row.push(b.push(c + n * r, color(n), tag));
        }
        idx.push(row);
    }
    // Rows go from the +z pole backward; with alpha counter-clockwise seen
    // from +z this winding faces outward.
    let rows = idx.len();
    for j in 0..rows - 1 {
        for i in 0..segs {
            let i1 = (i + 1) % segs;
            let (a, bb, cc, d) = (idx[j][i], idx[j][i1], idx[j + 1][i], idx[j + 1][i1]);
            if inside_out {
                b.tri(a, bb, d);
                b.tri(a, d, cc);
            } else {
                b.tri(a, d, bb);
                b.tri(a, cc, d);
            }
        }
    }
    idx
}

pub(super) fn eyes(b: &mut Builder) {
    for side in [1.0f32, -1.0] {
        let c = eye_centre(side);
        ellipsoid(
            b,
            c,
            Vec3::splat(EYE_RADIUS),
            60,
            72,
            Tag::Eyeball,
            false,
            |n| {
                let angle = n.z.clamp(-1.0, 1.0).acos();
                // A catchlight of the key light, up and to the viewer's left.
                let glint = (n - Vec3::new(-0.28, 0.32, 0.905).normalize()).length();
                if glint < 0.1 {
                    return mix(Vec3::splat(1.0), IRIS, smoothstep(0.05, 0.1, glint));
                }
                if angle < 0.2 {
                    PUPIL
                } else if angle < 0.54 {
                    // Radial streaks of the iris, darker at its rim.
                    let streak = 0.5 + 0.5 * (n.y.atan2(n.x) * 23.0).sin();
                    let base = mix(
                        IRIS * 1.25,
                        IRIS * 0.8,
                        streak * smoothstep(0.2, 0.5, angle),
                    );
                    mix(base, IRIS_RIM, smoothstep(0.44, 0.54, angle))
                } else {
                    // The sclera darkens a little toward the corners.
                    mix(SCLERA, SCLERA * 0.85, smoothstep(0.8, 1.4, angle))
                }
            },
        );
    }
}

pub(super) fn mouth_parts(b: &mut Builder) {
    let rim_z = front_surface(0.0, MOUTH_Y).expect("mouth is on the front");
    // Cavity: an inside-out ellipsoid behind the lips, tongue on its floor.
    let cy = MOUTH_Y - 0.25;
    let cz = rim_z - 3.6;
    ellipsoid(
        b,
        Vec3::new(0.0, cy, cz),
        Vec3::new(3.3, 1.6, 2.3),
        18,
        36,
        Tag::Mouth,
        true,
        // The tongue on the floor, shading into the dark roof and walls.
        |n| {
            mix(
                CAVITY,
                TONGUE,
                smoothstep(-0.15, -0.6, n.y) * smoothstep(-0.9, -0.2, n.z),
            )
        },
    );
    // Teeth: ribbons along the dental arch, front face and biting edge,
    // shaped tooth by tooth: each crown bulges forward, its biting corners
    // are rounded, the gum dips between crowns and a dark line separates
    // them, so the rows read as teeth, not a band.
    let arch = |x: f32, front: f32| front - 0.2 * x * x;
    // Where each crown starts and its width, from the midline out:
    // incisors, laterals, canines (upper wider than lower).
    let crown = |x: f32, upper: bool| -> f32 {
        let edges: &[f32] = if upper {
            &[0.0, 0.85, 1.5, 2.2]
        } else {
            &[0.0, 0.55, 1.1, 1.7]
        };
        let ax = x.abs();
        for w in edges.windows(2) {
            if ax < w[1] {
                return (ax - w[0]) / (w[1] - w[0]);
            }
        }
        1.0
    };
    let teeth = |b: &mut Builder, top: f32, bottom: f32, front: f32, tag: Tag, gum_at_top: bool| {
        let n = 71;
        let rows = 5;
        let mut idx = Vec::new();
        for r in 0..rows {
            let v = r as f32 / (rows - 1) as f32;
            let mut row = Vec::new();
            for i in 0..n {
                let x = -1.75 + 3.5 * i as f32 / (n - 1) as f32;
                let u = crown(x, gum_at_top);
                let mid = (std::f32::consts::PI * u).sin();
                // 0 at the gum, 1 at the biting edge.
                let toward_edge = if gum_at_top { v } else { 1.0 - v };
                let mut y = top + (bottom - top) * v;
                // Rounded biting corners.
                if toward_edge > 0.99 {
                    let lift = 0.1 * (1.0 - mid).powi(2);
                    y += if gum_at_top { lift } else { -lift };
                }
                let gap = 1.0 - smoothstep(0.0, 0.1, u.min(1.0 - u));
                let c = if toward_edge < 0.01 {
                    GUM
                } else if toward_edge < 0.3 {
                    // The gum reaches down between the crowns.
                    mix(TOOTH, GUM, gap)
                } else {
                    mix(TOOTH, TOOTH * 0.45, gap * 0.8)
                };
                // The teeth further back sit in the mouth's shadow.
                let c = c * (1.0 - 0.6 * smoothstep(1.25, 1.75, x.abs()));
                let z = arch(x, front) + 0.06 * mid;
                row.push(b.push(Vec3::new(x, y, z), c, tag));
            }
            idx.push(row);
        }
        // The biting edge folds back 0.5 cm.
        let mut back = Vec::new();
        let edge_row = if gum_at_top { rows - 1 } else { 0 };
        for (i, &v) in idx[edge_row].iter().enumerate() {
            let x = -1.75 + 3.5 * i as f32 / (n - 1) as f32;
            let edge = b.mesh.positions[v as usize];
            back.push(b.push(Vec3::new(x, edge.y, arch(x, front) - 0.5), TOOTH * 0.9, tag));
        }
        if gum_at_top {
            idx.push(back);
        } else {
            idx.insert(0, back);
        }
        // Rows go downward; reverse so the grid winds toward +z.
        idx.reverse();
        b.grid(&idx, false);
    };
    teeth(
        b,
        MOUTH_Y + 0.7,
        MOUTH_Y - 0.3,
        rim_z - 0.75,
        Tag::UpperTeeth,
        true,
    );
    teeth(
        b,
        MOUTH_Y - 0.12,
        MOUTH_Y - 0.7,
        rim_z - 1.25,
        Tag::LowerTeeth,
        false,
    );
}

/// Rings of the neck's cylinder, collar to jaw, less one.
const NECK_RINGS: usize = 32;
/// Vertices round each ring of the neck.
const NECK_SEGMENTS: usize = 64;

pub(super) fn ears_and_neck(b: &mut Builder) {
    for side in [1.0f32, -1.0] {
        let c = Vec3::new(side * 6.9, -0.6, -2.2);
        ellipsoid(
            b,
            c,
            Vec3::new(1.8, 2.9, 0.75),
            10,
            20,
            Tag::Ear,
            false,
            |n| mix(SKIN, Vec3::new(0.85, 0.55, 0.48), 0.5 * (1.0 - n.z.abs())),
        );
    }
    // The ears were built facing +z; turn them to face sideways.
    let count = b.mesh.positions.len();
    let ear_start = count - 2 * 11 * 20;
    for v in ear_start..count {
        let p = b.mesh.positions[v];
        let side = p.x.signum();
        let c = Vec3::new(side * 6.9, -0.6, -2.2);
        let q = p - c;
        // Rotate about y so the disc's normal points out to the side, with a
        // backward tilt.
        let a = side * 1.2;
        let r = Vec3::new(
            q.x * a.cos() + q.z * a.sin(),
            q.y,
            -q.x * a.sin() + q.z * a.cos(),
        );
        b.mesh.positions[v] = c + r;
    }
    // Neck: an open cylinder up into the head, from the top of the bust.
    let mut idx = Vec::new();
    // Fine rings, so that the neck bends smoothly when the head turns.
    for j in 0..=NECK_RINGS {
        let y = -15.5 + 8.5 * j as f32 / NECK_RINGS as f32;
        let mut row = Vec::new();
        for i in 0..NECK_SEGMENTS {
            let a = std::f32::consts::TAU * i as f32 / NECK_SEGMENTS as f32;
            let p = Vec3::new(5.0 * a.sin(), y, -3.0 + 5.0 * a.cos());
            row.push(b.push(p, SKIN * 0.93, Tag::Neck));
        }
        idx.push(row);
    }
    b.grid(&idx, true);
    // Bust: from the base of the neck out over the shoulders and down the
    // chest, in a shirt with a round collar, so the figure ends in a body
    // and not a stump wherever a camera looks.
    let mut idx = Vec::new();
    let rows = 40;
    for j in 0..=rows {
        let y = -15.5 - 15.0 * j as f32 / rows as f32;
        // Neck to shoulders over 6 cm of height, then the chest.
        let spread = smoothstep(-15.5, -21.5, y);
        let (rx, rz) = (5.0 + 13.0 * spread, 5.0 + 4.0 * spread);
        let cz = -3.0 - 0.5 * spread;
        let mut row = Vec::new();
        for i in 0..64 {
            // Column 64 - i is column i mirrored, computed from the same
            // angle so the two sides are exact mirror images.
            let (m, mirrored) = if i > 32 { (64 - i, true) } else { (i, false) };
            let a = std::f32::consts::TAU * m as f32 / 64.0;
            // A squarer section across the shoulders.
            let (sa, ca) = a.sin_cos();
            let sa = if mirrored { -sa } else { sa };
            let k = 0.35 * spread;
            let (sx, cz2) = (
                sa.signum() * sa.abs().powf(1.0 - k),
                ca.signum() * ca.abs().powf(1.0 - k),
            );
            let p = Vec3::new(rx * sx, y, cz + rz * cz2);
            let collar = -17.6 - 1.2 * ca.max(0.0) + 0.8 * sa.abs();
            let c = mix(
                SKIN * 0.93,
                SHIRT,
                smoothstep(collar + 0.8, collar - 0.8, y),
            );
            row.push(b.push(p, c, Tag::Neck));
        }
        idx.push(row);
    }
    // Upward, as the neck's rows, so both wind the same way.
    idx.reverse();
    b.grid(&idx, true);
}
