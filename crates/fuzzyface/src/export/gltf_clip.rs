//! A timeline as the glb's animation tracks: per frame the morph weights,
//! the rotations of the head, jaw and eye joints, and the head joint's
//! translation when the head moves forward or back (see [`super::gltf`],
//! which writes them).

use face::Pose;
use glam::Vec3;

/// One animation track: `values` of accessor type `kind` per frame, for
/// joint `joint` of [`super::gltf_rig::JOINTS`] (`None`: the mesh's
/// weights) and its `path`.
pub(super) struct Track {
    pub values: Vec<f32>,
    pub kind: &'static str,
    pub joint: Option<usize>,
    pub path: &'static str,
}

/// The tracks of `poses`, after the mesh's `weights` (flattened per
/// frame); `pivots` are the joints' rest pivots in metres.
pub(super) fn tracks(
    poses: &[Pose],
    weights: Vec<f32>,
    jaw_on: bool,
    pivots: &[Vec3; 5],
    metres_per_cm: f32,
) -> Vec<Track> {
    let mut out = vec![Track {
        values: weights,
        kind: "SCALAR",
        joint: None,
        path: "weights",
    }];
    for j in 1..super::gltf_rig::JOINTS.len() {
        out.push(Track {
            values: poses
                .iter()
                .flat_map(|p| super::gltf_rig::rotations(p, jaw_on)[j].to_array())
                .collect(),
            kind: "VEC4",
            joint: Some(j),
            path: "rotation",
        });
    }
    // The head's move forward, when the clip has one (the head joint's
    // translation: its rest offset plus the move).
    use super::gltf_rig::HEAD;
    if poses
        .iter()
        .any(|p| super::gltf_rig::head_shift(p) != Vec3::ZERO)
    {
        let offset = pivots[HEAD] - pivots[0];
        out.push(Track {
            values: poses
                .iter()
                .flat_map(|p| (offset + super::gltf_rig::head_shift(p) * metres_per_cm).to_array())
                .collect(),
            kind: "VEC3",
            joint: Some(HEAD),
            path: "translation",
        });
    }
    out
}
