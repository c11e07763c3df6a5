//! Invariants over random poses: finite, bounded, symmetric where the pose is, clamped.

use super::face;
use face::{Fmcv, Muscle};
use face::{Pose, Side, Tag, MAX_DISPLACEMENT};
use glam::Vec3;
use proptest::prelude::{
    any, prop, prop_assert, prop_assert_eq, proptest, ProptestConfig, Strategy,
};

// ---- invariants -----------------------------------------------------------

pub(crate) fn pose() -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform17(0.0f32..=1.0),
        prop::array::uniform17(0.0f32..=1.0),
        0.0f32..=1.0,
    )
        .prop_map(|(left, right, jaw)| Pose {
            left,
            right,
            jaw,
            ..Pose::NEUTRAL
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_activations_keep_the_face_sound(mut a in pose(), closed in any::<bool>()) {
        if closed {
            a.jaw = 0.0;
        }
        let posed = face().deform(&a);
        let rest = &face().mesh().positions;
        for (p, r) in posed.iter().zip(rest) {
            prop_assert!(p.is_finite());
            prop_assert!((*p - *r).length() <= MAX_DISPLACEMENT, "moved {}", (*p - *r).length());
        }
        if closed {
            for &(u, l) in face().mouth_rim() {
                prop_assert!(posed[u as usize].y >= posed[l as usize].y - 1e-5);
            }
        }
        for side in Side::BOTH {
            for &(u, l) in face().eye_rim(side) {
                prop_assert!(posed[u as usize].y > posed[l as usize].y);
            }
            // No vertex of the lids gets inside the eyeball.
            let c = face::shape::eye_centre(side.sign());
            for (v, t) in face().mesh().tags.iter().enumerate() {
                if matches!(t, Tag::UpperLid | Tag::LowerLid) {
                    prop_assert!((posed[v] - c).length() > face::shape::EYE_RADIUS);
                }
            }
        }
    }

    /// The pose normals recomputed only where the skin can move are the
    /// normals computed everywhere, bit for bit.
    #[test]
    fn pose_normals_equal_normals_from_scratch(mut a in pose(), closed in any::<bool>()) {
        if closed {
            a.jaw = 0.0;
        }
        let posed = face().deform(&a);
        let (mut fast, mut full) = (Vec::new(), Vec::new());
        face().normals_into(&a, &posed, &mut fast);
        face::vertex_normals(&posed, &face().mesh().triangles, &mut full);
        prop_assert!(fast == full, "{} normals differ", fast.iter().zip(&full).filter(|(a, b)| a != b).count());
    }

    /// Apart from the jaw the pose is a plain sum of fields (what glTF
    /// morph targets reproduce): the two sides moved together move each
    /// vertex by the sum of each side moved alone.
    #[test]
    fn without_the_jaw_the_pose_is_a_sum_of_the_sides(values in prop::array::uniform17(0.0f32..=1.0)) {
        let both = Pose { left: values, right: values, ..Pose::NEUTRAL };
        let left = Pose { right: [0.0; 17], ..both };
        let right = Pose { left: [0.0; 17], ..both };
        let rest = &face().mesh().positions;
        let (b, l, r) = (face().deform(&both), face().deform(&left), face().deform(&right));
        for (v, p) in rest.iter().enumerate() {
            let sum = l[v] + r[v] - *p;
            prop_assert!((b[v] - sum).length() < 1e-4, "vertex {} off by {}", v, (b[v] - sum).length());
        }
        let fmcv = Fmcv::new(std::array::from_fn(|i| if i < 17 { values[i] as f64 } else { 0.0 })).unwrap();
        prop_assert_eq!(Pose::from_fmcv(&fmcv).left, values);
    }
}

/// Pairs each vertex with its mirror image through the plane x = 0.
pub(crate) fn mirror_pairs() -> Vec<(usize, usize)> {
    let m = face().mesh();
    let key = |p: Vec3| {
        (
            (p.x * 1e3).round() as i64,
            (p.y * 1e3).round() as i64,
            (p.z * 1e3).round() as i64,
        )
    };
    let mut map = std::collections::HashMap::new();
    for (i, p) in m.positions.iter().enumerate() {
        map.entry(key(*p)).or_insert_with(Vec::new).push(i);
    }
    let mut out = Vec::new();
    for (i, p) in m.positions.iter().enumerate() {
        if let Some(js) = map.get(&key(Vec3::new(-p.x, p.y, p.z))) {
            // Slit copies share a position: pair copies with equal tags.
            if let Some(&j) = js.iter().find(|&&j| m.tags[j] == m.tags[i]) {
                out.push((i, j));
            }
        }
    }
    out
}

#[test]
pub(crate) fn a_symmetric_pose_gives_a_symmetric_face() {
    let pairs = mirror_pairs();
    let mut seed = 0x5eed_u64;
    for i in 0..20 {
        let fmcv = Fmcv::new(std::array::from_fn(|_| {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }))
        .unwrap();
        let posed = face().pose(&fmcv);
        let worst = pairs
            .iter()
            .map(|&(i, j)| {
                let (a, b) = (posed[i], posed[j]);
                (a - Vec3::new(-b.x, b.y, b.z)).length()
            })
            .fold(0.0f32, f32::max);
        assert!(worst < 1e-3, "FMCV {i}: mirror images differ by {worst} cm");
    }
}

#[test]
pub(crate) fn the_stated_displacement_bound_holds() {
    let bound = face().displacement_bound();
    assert!(bound <= MAX_DISPLACEMENT, "computed bound {bound} cm");
    assert!(
        bound > 0.5 * MAX_DISPLACEMENT,
        "the stated bound is loose: {bound} cm"
    );
}

#[test]
pub(crate) fn out_of_range_and_nan_contractions_are_clamped() {
    let mut a = Pose::NEUTRAL;
    a.set(Muscle::ZygomaticMajor, None, f32::NAN);
    a.set(Muscle::Jaw, None, -3.0);
    assert_eq!(&face().deform(&a), &face().mesh().positions);
    let mut big = Pose::NEUTRAL;
    big.set(Muscle::Risorius, None, 7.0);
    let mut one = Pose::NEUTRAL;
    one.set(Muscle::Risorius, None, 1.0);
    assert_eq!(face().deform(&big), face().deform(&one));
}
