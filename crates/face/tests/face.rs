//! The face: rest mesh, each muscle's effect on the landmarks, and
//! invariants over random poses. (The paper's emotions through the
//! rules are tested with the app, in `crates/fuzzyface/tests/cli/expressions.rs`.)

use face::{Face, Landmark, Pose, Side, Tag};
use face::{Fmcv, Muscle};
use glam::Vec3;
use std::sync::OnceLock;

pub(crate) fn face() -> &'static Face {
    static FACE: OnceLock<Face> = OnceLock::new();
    FACE.get_or_init(Face::new)
}

/// Landmark positions at rest and after `a`.
struct Moved {
    rest: Vec<Vec3>,
    posed: Vec<Vec3>,
}

impl Moved {
    fn of(a: &Pose) -> Moved {
        Moved {
            rest: face().mesh().positions.to_vec(),
            posed: face().deform(a),
        }
    }
    fn muscle(m: Muscle) -> Moved {
        let mut a = Pose::NEUTRAL;
        a.set(m, None, 1.0);
        Moved::of(&a)
    }
    fn d(&self, l: Landmark) -> Vec3 {
        let v = face().landmark(l) as usize;
        self.posed[v] - self.rest[v]
    }
    fn at(&self, l: Landmark) -> Vec3 {
        self.posed[face().landmark(l) as usize]
    }
    fn rest_at(&self, l: Landmark) -> Vec3 {
        self.rest[face().landmark(l) as usize]
    }
    /// Vertical opening of the eye on `side` at its centre.
    fn opening(&self, side: Side) -> (f32, f32) {
        let (u, l) = (Landmark::UpperLid(side), Landmark::LowerLid(side));
        (
            self.rest_at(u).y - self.rest_at(l).y,
            self.at(u).y - self.at(l).y,
        )
    }
    /// Mouth width corner to corner.
    fn width(&self) -> (f32, f32) {
        let (l, r) = (
            Landmark::LipCorner(Side::Left),
            Landmark::LipCorner(Side::Right),
        );
        (
            self.rest_at(l).x - self.rest_at(r).x,
            self.at(l).x - self.at(r).x,
        )
    }
}

const MM: f32 = 0.1;

// ---- the rest mesh --------------------------------------------------------

#[test]
pub(crate) fn mesh_is_big_enough_symmetric_and_deterministic() {
    let m = face().mesh();
    assert!(m.positions.len() >= 4000, "{} vertices", m.positions.len());
    assert_eq!(m.positions.len(), m.colors.len());
    assert_eq!(m.positions.len(), m.tags.len());
    for t in &m.triangles {
        for &i in t {
            assert!((i as usize) < m.positions.len());
        }
    }
    // Every vertex has a mirror image with the same tag and colour.
    let keys: Vec<(i64, i64, i64)> = m
        .positions
        .iter()
        .map(|p| {
            (
                (p.x * 1e3).round() as i64,
                (p.y * 1e3).round() as i64,
                (p.z * 1e3).round() as i64,
            )
        })
        .collect();
    let set: std::collections::HashSet<_> = keys.iter().copied().collect();
    let missing = keys
        .iter()
        .filter(|k| !set.contains(&(-k.0, k.1, k.2)))
        .count();
    assert_eq!(missing, 0, "{missing} vertices without a mirror");
    let again = Face::new();
    assert_eq!(again.mesh().positions, m.positions);
    assert_eq!(again.mesh().triangles, m.triangles);
}

#[test]
pub(crate) fn the_light_level_of_detail_covers_the_skin_with_half_the_triangles() {
    let m = face().mesh();
    let (full, light) = (m.triangles.len(), m.light_triangles.len());
    assert!(
        light * 10 < full * 6,
        "{light} light triangles for {full} full ones"
    );
    // The same parts after the skin, in the same order.
    let rest = full - m.one_sided;
    assert_eq!(
        m.light_triangles[light - rest..],
        m.triangles[m.one_sided..]
    );
    // Every light skin triangle faces the way its corners' rest normals do
    // (none is folded or inside out), and the slits stay open: no light
    // triangle joins an eye's or the mouth's upper and lower rim.
    let mut normals = Vec::new();
    face::vertex_normals(&m.positions, &m.triangles, &mut normals);
    let p = &m.positions;
    let mut rims = std::collections::HashMap::new();
    for side in Side::BOTH {
        for &(u, l) in face().eye_rim(side) {
            rims.insert(u, (0, (side == Side::Left) as usize));
            rims.insert(l, (1, (side == Side::Left) as usize));
        }
    }
    for &(u, l) in face().mouth_rim() {
        rims.insert(u, (0, 2));
        rims.insert(l, (1, 2));
    }
    let mut inverted = 0;
    for t in &m.light_triangles[..m.light_one_sided] {
        let [a, b, c] = t.map(|i| i as usize);
        let n = (p[b] - p[a]).cross(p[c] - p[a]);
        if n.length() > 1e-9 && n.dot(normals[a] + normals[b] + normals[c]) <= 0.0 {
            inverted += 1;
        }
        let sides: Vec<_> = t.iter().filter_map(|v| rims.get(v)).collect();
        for x in &sides {
            for y in &sides {
                assert!(
                    !(x.1 == y.1 && x.0 != y.0),
                    "light triangle {t:?} closes a slit"
                );
            }
        }
    }
    assert_eq!(inverted, 0, "{inverted} light triangles face inward");
}

#[test]
pub(crate) fn every_part_is_present_with_its_colour() {
    let m = face().mesh();
    for tag in Tag::ALL {
        assert!(m.tags.contains(&tag), "no {tag:?} vertices");
    }
    // The eyeballs hold dark pupils, coloured irises and a light sclera.
    let eye: Vec<Vec3> = m
        .colors
        .iter()
        .zip(&m.tags)
        .filter(|(_, t)| **t == Tag::Eyeball)
        .map(|(c, _)| *c)
        .collect();
    assert!(eye.iter().any(|c| c.max_element() < 0.1));
    assert!(eye.iter().any(|c| c.min_element() > 0.85));
}

#[test]
pub(crate) fn neutral_leaves_the_rest_mesh_exactly_unchanged() {
    let rest = &face().mesh().positions;
    assert_eq!(&face().deform(&Pose::NEUTRAL), rest);
    assert_eq!(&face().pose(&Fmcv::NEUTRAL), rest);
}

#[test]
pub(crate) fn lips_touch_and_eyes_are_open_at_rest() {
    let m = Moved::of(&Pose::NEUTRAL);
    assert_eq!(m.at(Landmark::UpperLip), m.at(Landmark::LowerLip));
    for side in Side::BOTH {
        let (open, _) = m.opening(side);
        assert!((0.7..1.2).contains(&open), "eye opening {open} cm");
    }
}

// ---- one muscle at a time ------------------------------------------------

pub(crate) fn both_sides(check: impl Fn(Side, f32)) {
    for side in Side::BOTH {
        check(side, side.sign());
    }
}

#[test]
pub(crate) fn zygomatic_major_lifts_the_lip_corner_up_and_out() {
    let m = Moved::muscle(Muscle::ZygomaticMajor);
    both_sides(|s, sign| {
        let d = m.d(Landmark::LipCorner(s));
        assert!(d.y > 3.0 * MM && d.x * sign > 1.0 * MM, "{s:?} {d}");
    });
}

#[test]
pub(crate) fn zygomatic_minor_lifts_the_upper_lip_beside_the_centre() {
    let m = Moved::muscle(Muscle::ZygomaticMinor);
    let rim = face().mouth_rim();
    let rest = &m.rest;
    let lift: Vec<f32> = rim
        .iter()
        .filter(|(u, _)| (1.0..2.0).contains(&rest[*u as usize].x.abs()))
        .map(|(u, _)| m.posed[*u as usize].y - rest[*u as usize].y)
        .collect();
    assert!(!lift.is_empty());
    assert!(lift.iter().all(|&d| d > 0.5 * MM), "{lift:?}");
    assert!(m.d(Landmark::LowerLip).y.abs() < 0.5 * MM);
}

#[test]
pub(crate) fn triangularis_pulls_the_lip_corner_down() {
    let m = Moved::muscle(Muscle::Triangularis);
    both_sides(|s, _| {
        let d = m.d(Landmark::LipCorner(s));
        assert!(d.y < -3.0 * MM, "{s:?} {d}");
    });
}

#[test]
pub(crate) fn risorius_moves_the_lip_corner_outward() {
    let m = Moved::muscle(Muscle::Risorius);
    both_sides(|s, sign| {
        let d = m.d(Landmark::LipCorner(s));
        assert!(d.x * sign > 2.0 * MM && d.x.abs() > d.y.abs(), "{s:?} {d}");
    });
    let (rest, posed) = m.width();
    assert!(posed > rest + 4.0 * MM);
}

#[test]
pub(crate) fn depressor_labii_pulls_the_lower_lip_down() {
    let m = Moved::muscle(Muscle::DepressorLabii);
    assert!(m.d(Landmark::LowerLip).y < -2.0 * MM);
    assert!(m.d(Landmark::UpperLip).y.abs() < 0.5 * MM);
}

#[test]
pub(crate) fn mentalis_raises_the_chin_and_pushes_the_lower_lip_up() {
    let m = Moved::muscle(Muscle::Mentalis);
    assert!(m.d(Landmark::Chin).y > 1.0 * MM, "{}", m.d(Landmark::Chin));
    assert!(m.d(Landmark::LowerLip).y > 0.5 * MM);
    assert!(m.at(Landmark::UpperLip).y >= m.at(Landmark::LowerLip).y);
}

#[test]
pub(crate) fn orbicularis_oris_presses_the_lips_thin_without_narrowing_the_mouth() {
    let m = Moved::muscle(Muscle::OrbicularisOris);
    let (rest, posed) = m.width();
    assert!((posed - rest).abs() < 1.0 * MM, "width {rest} -> {posed}");
    // The red of the upper lip comes down toward the lip line.
    let top = face()
        .mesh()
        .positions
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            p.x.abs() < 0.2 && p.z > 0.0 && (0.3..0.6).contains(&(p.y - face::shape::MOUTH_Y))
        })
        .map(|(v, _)| v)
        .next()
        .expect("a vertex on the upper red lip");
    assert!(m.posed[top].y < m.rest[top].y - 1.0 * MM);
}

// ---- folds ----------------------------------------------------------------

/// No pose folds the skin: each muscle alone at 1.0, every muscle at once
/// (with and without the jaw), 300 seeded random FMCVs and 300 random
/// poses with each side drawn on its own. (The emotions and blends
/// through the paper's rules: `crates/fuzzyface/tests/cli/expressions.rs`.)
#[test]
pub(crate) fn no_pose_folds_the_skin() {
    let mut poses: Vec<(String, Pose)> = Vec::new();
    for m in Muscle::ALL {
        let mut a = Pose::NEUTRAL;
        a.set(m, None, 1.0);
        poses.push((format!("{} at 1.0", m.id()), a));
    }
    for jaw in [0.0, 1.0] {
        let all = Pose {
            left: [1.0; 17],
            right: [1.0; 17],
            jaw,
            ..Pose::NEUTRAL
        };
        poses.push((format!("every muscle at 1.0, jaw {jaw}"), all));
    }
    let mut seed = 0x5eed_f00d_u64;
    let mut next = || {
        // SplitMix64.
        seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    };
    for i in 0..300 {
        let fmcv = Fmcv::new(std::array::from_fn(|_| next() as f64)).unwrap();
        poses.push((format!("random FMCV {i}"), Pose::from_fmcv(&fmcv)));
    }
    for i in 0..300 {
        let left = std::array::from_fn(|_| next());
        let right = std::array::from_fn(|_| next());
        let jaw = next();
        poses.push((
            format!("random sides {i}"),
            Pose {
                left,
                right,
                jaw,
                ..Pose::NEUTRAL
            },
        ));
    }
    let folding: Vec<String> = poses
        .iter()
        .filter_map(|(name, a)| {
            let n = face().folded_triangles(&face().deform(a)).len();
            (n > 0).then(|| format!("{name}: {n} triangles"))
        })
        .collect();
    assert!(folding.is_empty(), "poses that fold the skin: {folding:#?}");
}

#[test]
pub(crate) fn frontalis_medialis_lifts_the_inner_brow() {
    let m = Moved::muscle(Muscle::FrontalisMedialis);
    both_sides(|s, _| {
        let inner = m.d(Landmark::InnerBrow(s)).y;
        let outer = m.d(Landmark::OuterBrow(s)).y;
        assert!(inner > 4.0 * MM && inner > 2.0 * outer, "{inner} {outer}");
    });
}

#[test]
pub(crate) fn frontalis_lateralis_lifts_the_outer_brow() {
    let m = Moved::muscle(Muscle::FrontalisLateralis);
    both_sides(|s, _| {
        let inner = m.d(Landmark::InnerBrow(s)).y;
        let outer = m.d(Landmark::OuterBrow(s)).y;
        assert!(outer > 4.0 * MM && outer > 2.0 * inner, "{inner} {outer}");
    });
}

#[test]
pub(crate) fn levator_labii_nasi_lifts_the_nostril_wing() {
    let m = Moved::muscle(Muscle::LevatorLabiiNasi);
    both_sides(|s, _| {
        let d = m.d(Landmark::NostrilWing(s));
        assert!(d.y > 1.5 * MM, "{s:?} {d}");
    });
}

#[test]
pub(crate) fn levator_labii_superioris_lifts_the_upper_lip() {
    let m = Moved::muscle(Muscle::LevatorLabiiSuperioris);
    assert!(
        m.d(Landmark::UpperLip).y > 1.5 * MM,
        "{}",
        m.d(Landmark::UpperLip)
    );
    assert!(m.d(Landmark::LowerLip).y.abs() < 0.5 * MM);
}

#[test]
pub(crate) fn depressor_supercilii_lowers_the_brow() {
    let m = Moved::muscle(Muscle::DepressorSupercilii);
    both_sides(|s, _| assert!(m.d(Landmark::InnerBrow(s)).y < -1.5 * MM));
}

#[test]
pub(crate) fn corrugator_draws_the_inner_brows_together_and_down() {
    let m = Moved::muscle(Muscle::CorrugatorSupercilii);
    both_sides(|s, sign| {
        let d = m.d(Landmark::InnerBrow(s));
        assert!(d.x * sign < -MM && d.y < -0.5 * MM, "{s:?} {d}");
    });
}

#[test]
pub(crate) fn depressor_glabellae_lowers_the_brow_centre() {
    let m = Moved::muscle(Muscle::DepressorGlabellae);
    both_sides(|s, _| {
        let d = m.d(Landmark::InnerBrow(s));
        assert!(d.y < -0.5 * MM, "{s:?} {d}");
        assert!(m.d(Landmark::OuterBrow(s)).y.abs() < 0.5 * MM);
    });
}

#[test]
pub(crate) fn levator_palpebrae_lifts_the_upper_lid() {
    let m = Moved::muscle(Muscle::LevatorPalpebraeSuperioris);
    both_sides(|s, _| {
        assert!(m.d(Landmark::UpperLid(s)).y > 1.5 * MM);
        let (rest, posed) = m.opening(s);
        assert!(posed > rest * 1.15, "{rest} -> {posed}");
    });
}

#[test]
pub(crate) fn orbicularis_oculi_palpebralis_narrows_the_eye() {
    let m = Moved::muscle(Muscle::OrbicularisOculiPalpebralis);
    both_sides(|s, _| {
        let (rest, posed) = m.opening(s);
        assert!(posed < rest * 0.75 && posed > 0.0, "{rest} -> {posed}");
    });
}

#[test]
pub(crate) fn orbicularis_oculi_orbitalis_lifts_the_cheek_and_lower_lid() {
    let m = Moved::muscle(Muscle::OrbicularisOculiOrbitalis);
    both_sides(|s, _| {
        assert!(
            m.d(Landmark::Cheek(s)).y > 1.0 * MM,
            "{}",
            m.d(Landmark::Cheek(s))
        );
        assert!(m.d(Landmark::LowerLid(s)).y > 0.5 * MM);
    });
}

#[test]
pub(crate) fn jaw_drops_the_chin_and_lower_lip_only() {
    let m = Moved::muscle(Muscle::Jaw);
    assert!(m.d(Landmark::Chin).y < -1.5, "{}", m.d(Landmark::Chin));
    assert!(m.d(Landmark::LowerLip).y < -1.0);
    assert_eq!(m.d(Landmark::UpperLip), Vec3::ZERO);
    assert_eq!(m.d(Landmark::NoseTip), Vec3::ZERO);
    // The lower teeth come down with it.
    let mesh = face().mesh();
    let v = mesh
        .tags
        .iter()
        .position(|t| *t == Tag::LowerTeeth)
        .unwrap();
    assert!(m.posed[v].y < m.rest[v].y - 1.0);
}

#[test]
pub(crate) fn one_side_moves_only_its_own_half() {
    let mut a = Pose::NEUTRAL;
    a.set(Muscle::ZygomaticMajor, Some(Side::Left), 1.0);
    let m = Moved::of(&a);
    assert!(m.d(Landmark::LipCorner(Side::Left)).y > 3.0 * MM);
    assert!(m.d(Landmark::LipCorner(Side::Right)).length() < 0.3 * MM);
}

#[path = "face/baked.rs"]
mod baked;
#[path = "face/invariants.rs"]
mod invariants;
#[path = "face/live.rs"]
mod live;
