use glam::Vec3;

use crate::mesh::{Layout, Mesh, Side, Tag};
use crate::shape::EYE_X;

/// Named points on the face, each a vertex of the mesh, readable before and
/// after deformation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Landmark {
    InnerBrow(Side),
    OuterBrow(Side),
    /// Centre of the upper lid margin.
    UpperLid(Side),
    /// Centre of the lower lid margin.
    LowerLid(Side),
    LipCorner(Side),
    /// Centre of the upper lip margin.
    UpperLip,
    /// Centre of the lower lip margin.
    LowerLip,
    NoseTip,
    NostrilWing(Side),
    Cheek(Side),
    Chin,
}

impl Landmark {
    /// Every landmark, paired ones left then right.
    pub fn all() -> Vec<Landmark> {
        let mut v = Vec::new();
        for side in Side::BOTH {
            v.extend([
                Landmark::InnerBrow(side),
                Landmark::OuterBrow(side),
                Landmark::UpperLid(side),
                Landmark::LowerLid(side),
                Landmark::LipCorner(side),
                Landmark::NostrilWing(side),
                Landmark::Cheek(side),
            ]);
        }
        v.extend([
            Landmark::UpperLip,
            Landmark::LowerLip,
            Landmark::NoseTip,
            Landmark::Chin,
        ]);
        v
    }

    /// A snake_case name such as `lip_corner_left`.
    pub fn id(self) -> String {
        let (base, side) = match self {
            Landmark::InnerBrow(s) => ("inner_brow", Some(s)),
            Landmark::OuterBrow(s) => ("outer_brow", Some(s)),
            Landmark::UpperLid(s) => ("upper_lid", Some(s)),
            Landmark::LowerLid(s) => ("lower_lid", Some(s)),
            Landmark::LipCorner(s) => ("lip_corner", Some(s)),
            Landmark::NostrilWing(s) => ("nostril_wing", Some(s)),
            Landmark::Cheek(s) => ("cheek", Some(s)),
            Landmark::UpperLip => ("upper_lip", None),
            Landmark::LowerLip => ("lower_lip", None),
            Landmark::NoseTip => ("nose_tip", None),
            Landmark::Chin => ("chin", None),
        };
        match side {
            Some(s) => format!("{base}_{}", s.id()),
            None => base.to_string(),
        }
    }
}

fn nearest(mesh: &Mesh, layout: &Layout, x: f32, y: f32, ok: impl Fn(Tag) -> bool) -> u32 {
    let mut best = (f32::MAX, 0u32);
    for v in 0..layout.skin_count {
        let p = mesh.positions[v];
        if p.z <= 0.0 || !ok(mesh.tags[v]) {
            continue;
        }
        let d = (p.x - x).powi(2) + (p.y - y).powi(2);
        if d < best.0 {
            best = (d, v as u32);
        }
    }
    best.1
}

pub(crate) fn find_landmarks(mesh: &Mesh, layout: &Layout) -> Vec<(Landmark, u32)> {
    let skin = |t: Tag| matches!(t, Tag::Skin);
    Landmark::all()
        .into_iter()
        .map(|l| {
            let v = match l {
                Landmark::InnerBrow(s) => nearest(mesh, layout, s.sign() * 1.6, 2.05, skin),
                Landmark::OuterBrow(s) => nearest(mesh, layout, s.sign() * 4.7, 1.78, skin),
                Landmark::UpperLid(s) | Landmark::LowerLid(s) => {
                    let rim = &layout.eye_rims[s.index()];
                    let target = s.sign() * EYE_X;
                    let &(u, lo) = rim
                        .iter()
                        .min_by(|a, b| {
                            let da = (mesh.positions[a.0 as usize].x - target).abs();
                            let db = (mesh.positions[b.0 as usize].x - target).abs();
                            da.total_cmp(&db)
                        })
                        .expect("eye rim is not empty");
                    if matches!(l, Landmark::UpperLid(_)) {
                        u
                    } else {
                        lo
                    }
                }
                Landmark::LipCorner(s) => layout.mouth_corners[if s == Side::Left { 1 } else { 0 }],
                Landmark::UpperLip | Landmark::LowerLip => {
                    let &(u, lo) = layout
                        .mouth_rim
                        .iter()
                        .min_by(|a, b| {
                            let da = mesh.positions[a.0 as usize].x.abs();
                            let db = mesh.positions[b.0 as usize].x.abs();
                            da.total_cmp(&db)
                        })
                        .expect("mouth rim is not empty");
                    if l == Landmark::UpperLip {
                        u
                    } else {
                        lo
                    }
                }
                Landmark::NoseTip => {
                    let mut best = (f32::MIN, 0u32);
                    for v in 0..layout.skin_count {
                        let p: Vec3 = mesh.positions[v];
                        if p.x.abs() < 0.3 && p.y < -1.0 && p.y > -4.5 && p.z > best.0 {
                            best = (p.z, v as u32);
                        }
                    }
                    best.1
                }
                Landmark::NostrilWing(s) => nearest(mesh, layout, s.sign() * 1.5, -3.6, skin),
                Landmark::Cheek(s) => nearest(mesh, layout, s.sign() * 3.6, -2.4, skin),
                Landmark::Chin => nearest(mesh, layout, 0.0, -9.6, |t| t == Tag::Chin),
            };
            (l, v)
        })
        .collect()
}
