//! The glb's skeleton for the living face: a still `body` (the bust),
//! the `head` turning about the neck pivot, and under it the `jaw` and the
//! two eyes (`eye_left`, `eye_right`, each about its centre).
//!
//! Vertex weights: the bust is all `body`; a neck vertex is `(1 - s, s)`
//! on (`body`, `head`) with `s` its share of the head's turn
//! ([`face::Face::head_shares`]); above the neck a vertex is `(1 - w, w)`
//! on (`head`, `jaw`) with `w` its jaw weight; an eyeball is all its eye.
//! Linear blend skinning mixes the neck's end points where our rig turns
//! each ring by its share, so the glb's neck differs from ours by at most
//! [`NECK_TOLERANCE_CM`] at the rig's largest turns (tested).

use face::{Face, Pose, Side, MAX_JAW_DEGREES};
use glam::{Quat, Vec3};

/// The joints, in skin order.
pub const JOINTS: [&str; 5] = ["body", "head", "jaw", "eye_left", "eye_right"];
/// The index of the `head` joint in [`JOINTS`].
pub const HEAD: usize = 1;
/// Each joint's parent in [`JOINTS`] (the body is the root).
pub const PARENT: [Option<usize>; 5] = [None, Some(0), Some(1), Some(1), Some(1)];

/// Largest distance between the glb's skinned neck and our own, in cm, at
/// head turns up to 30 degrees of yaw, 20 of pitch and 15 of roll
/// (tested).
pub const NECK_TOLERANCE_CM: f32 = 0.5;

/// Largest distance between the glb's lids and our own at a vertical gaze
/// (the follow targets are linear where our rig turns the lids about the
/// eye), in cm (tested).
pub const LID_TOLERANCE_CM: f32 = 0.05;

/// Each vertex's joints (VEC4 of u8) and weights (VEC4 of f32).
pub fn skinning(face: &Face) -> (Vec<u8>, Vec<f32>) {
    let n = face.mesh().positions.len();
    let mut jaw = vec![0.0f32; n];
    let (jv, jw) = face.jaw_weights();
    for (&v, &w) in jv.iter().zip(jw) {
        jaw[v as usize] = w.clamp(0.0, 1.0);
    }
    let mut eye = vec![None; n];
    for (k, side) in Side::BOTH.iter().enumerate() {
        for &v in face.eye(*side).0 {
            eye[v as usize] = Some(3 + k as u8);
        }
    }
    let shares = face.head_shares();
    let (mut joints, mut weights) = (Vec::with_capacity(4 * n), Vec::with_capacity(4 * n));
    for v in 0..n {
        // A joint that carries no weight is listed as joint 0, as glTF asks.
        let (j, w): ([u8; 2], [f32; 2]) = if let Some(e) = eye[v] {
            ([e, 0], [1.0, 0.0])
        } else if shares[v] < 1.0 {
            match shares[v] {
                0.0 => ([0, 0], [1.0, 0.0]),
                s => ([0, 1], [1.0 - s, s]),
            }
        } else {
            match jaw[v] {
                0.0 => ([1, 0], [1.0, 0.0]),
                1.0 => ([2, 0], [1.0, 0.0]),
                w => ([1, 2], [1.0 - w, w]),
            }
        };
        joints.extend([j[0], j[1], 0, 0]);
        weights.extend([w[0], w[1], 0.0, 0.0]);
    }
    (joints, weights)
}

/// How far the still `body` joint is below the neck pivot, in cm (it
/// never turns; a VRM names it the chest).
pub const BODY_BELOW_NECK_CM: f32 = 15.0;

/// Each joint's pivot in the rest pose (cm).
pub fn pivots(face: &Face) -> [Vec3; 5] {
    [
        face.neck_pivot() - Vec3::new(0.0, BODY_BELOW_NECK_CM, 0.0),
        face.neck_pivot(),
        face.jaw_pivot(),
        face.eye(Side::Left).1,
        face.eye(Side::Right).1,
    ]
}

/// Each joint's local rotation for pose `a` (clamped): the head's turn,
/// the jaw's opening (when `jaw` is true; an ARKit rig opens it with
/// `jawOpen`), the gaze on both eyes.
pub fn rotations(a: &Pose, jaw: bool) -> [Quat; 5] {
    let a = a.clamped();
    let head = face::head_rotation(a.head.yaw, a.head.pitch, a.head.roll);
    let gaze = Quat::from_rotation_y(a.gaze.yaw.to_radians())
        * Quat::from_rotation_x(-a.gaze.pitch.to_radians());
    let jaw = jaw_rotation(if jaw { a.jaw } else { 0.0 });
    [Quat::IDENTITY, head, jaw, gaze, gaze]
}

/// The head's move forward for pose `a` (clamped), cm: the `head` joint's
/// translation beyond its rest offset (the neck's skinning gives each ring
/// its share, as our rig does).
pub fn head_shift(a: &Pose) -> Vec3 {
    Vec3::Z * a.clamped().head.forward
}

/// The jaw joint's rotation for a jaw value.
pub fn jaw_rotation(jaw: f32) -> Quat {
    Quat::from_rotation_x(jaw.clamp(0.0, 1.0) * MAX_JAW_DEGREES.to_radians())
}
