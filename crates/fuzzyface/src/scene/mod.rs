//! The face as pictures: the built face kept between runs ([`cache`]),
//! camera presets and a reusable face renderer ([`draw`]), and a
//! timeline's frames ([`frames`]).

pub mod cache;
pub mod draw;
pub mod frames;

/// The face's pose for a performed moment: both sides from its FMCV, or
/// each side's own value where the style is asymmetric
/// ([`expression::Performed::sides`]; left is the face's own left); the
/// living face's channels at rest (add them with `with_motion`).
pub fn pose_of(p: &expression::Performed) -> face::Pose {
    sided(face::Pose::from_fmcv(&p.fmcv), p.sides.as_ref())
}

/// The face's pose for an FMCV the system gave: both sides alike, or each
/// side's own value where the system's style is asymmetric.
pub fn pose_for(system: &expression::System, fmcv: &expression::Fmcv) -> face::Pose {
    let sides = system
        .style()
        .filter(|s| s.is_asymmetric())
        .map(|s| s.sides(fmcv));
    sided(face::Pose::from_fmcv(fmcv), sides.as_ref())
}

/// `pose` with each paired muscle set per side from `sides`.
fn sided(mut pose: face::Pose, sides: Option<&[(f64, f64); 18]>) -> face::Pose {
    if let Some(sides) = sides {
        for m in expression::Muscle::ALL
            .into_iter()
            .filter(|m| m.is_paired())
        {
            let (l, r) = sides[m.index()];
            pose.set(m, Some(face::Side::Left), l as f32);
            pose.set(m, Some(face::Side::Right), r as f32);
        }
    }
    pose
}

/// The face's pose for declared emotions ([`expression::Shown`]): the
/// muscles, their sides where one-sided, and the lids, head and gaze they
/// move.
pub fn pose_of_shown(s: &expression::Shown) -> face::Pose {
    sided(face::Pose::from_fmcv(&s.fmcv), s.sides.as_ref()).with_motion(&s.motion)
}
