//! The living face's members of a frame line: `state`, `gaze`, `blink`,
//! `head` and `breath`.

use expression::{Conversation, Motion};
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

#[derive(Serialize)]
struct Gaze {
    yaw: f64,
    pitch: f64,
}

#[derive(Serialize)]
struct Head {
    yaw: f64,
    pitch: f64,
    roll: f64,
}

/// Adds the members for `m` in `state` to `map`: angles in degrees
/// (positive yaw toward the subject's left, positive pitch up, positive
/// roll tilting the top of the head toward the subject's left), blink and
/// breath in `[0, 1]`.
pub(super) fn entries<S: Serializer>(
    map: &mut S::SerializeMap,
    m: &Motion,
    state: Conversation,
) -> Result<(), S::Error> {
    map.serialize_entry("state", state.id())?;
    map.serialize_entry(
        "gaze",
        &Gaze {
            yaw: m.gaze_yaw,
            pitch: m.gaze_pitch,
        },
    )?;
    map.serialize_entry("blink", &m.blink)?;
    map.serialize_entry(
        "head",
        &Head {
            yaw: m.head_yaw,
            pitch: m.head_pitch,
            roll: m.head_roll,
        },
    )?;
    map.serialize_entry("breath", &m.breath)
}
