//! FMCV to other rigs: FACS action units and ARKit's 52 blendshapes.
//!
//! Action units follow the muscles that produce them (knowledge.md
//! section 2), one AU per muscle except where several muscles share one:
//!
//! | AU | name | from |
//! |---|---|---|
//! | AU1 | inner brow raiser | m8 frontalis medialis |
//! | AU2 | outer brow raiser | m9 frontalis lateralis |
//! | AU4 | brow lowerer | max(m12 depressor supercilii, m13 corrugator, m14 depressor glabellae) |
//! | AU5 | upper lid raiser | m15 levator palpebrae superioris |
//! | AU6 | cheek raiser | m17 orbicularis oculi orbitalis |
//! | AU7 | lid tightener | m16 orbicularis oculi palpebralis |
//! | AU9 | nose wrinkler | m10 levator labii nasi |
//! | AU10 | upper lip raiser | m11 levator labii superioris |
//! | AU11 | nasolabial deepener | m2 zygomatic minor |
//! | AU12 | lip corner puller | m1 zygomatic major |
//! | AU15 | lip corner depressor | m3 triangularis |
//! | AU16 | lower lip depressor | m5 depressor labii |
//! | AU17 | chin raiser | m6 mentalis |
//! | AU20 | lip stretcher | m4 risorius |
//! | AU23 | lip tightener | m7 orbicularis oris |
//! | AU24 | lip presser | m7 orbicularis oris |
//! | AU26 | jaw drop | min(1, jaw / 0.7) |
//! | AU27 | mouth stretch | max(0, (jaw - 0.7) / 0.3) |
//!
//! ARKit weights come from the AUs; each paired AU drives both the `Left`
//! and the `Right` shape. Choices where published maps disagree:
//! `mouthPressLeft/Right` take AU24 (orbicularis oris presses in our
//! rules; nothing here funnels or puckers, so `mouthFunnel` and
//! `mouthPucker` stay 0); `mouthShrugLower` takes AU17 and
//! `mouthShrugUpper` stays 0; `jawOpen` is the jaw value itself (AU26 and
//! AU27 together); AU11 has no ARKit shape. Shapes no muscle produces
//! (blinks, gaze, jaw sideways, cheek puff, tongue, ...) are 0.

use crate::model::{Fmcv, Muscle};

/// The action units reported, in order.
pub const ACTION_UNITS: [&str; 18] = [
    "AU1", "AU2", "AU4", "AU5", "AU6", "AU7", "AU9", "AU10", "AU11", "AU12", "AU15", "AU16",
    "AU17", "AU20", "AU23", "AU24", "AU26", "AU27",
];

/// ARKit's 52 blendshape names, in Apple's order.
pub const ARKIT: [&str; 52] = [
    "eyeBlinkLeft",
    "eyeLookDownLeft",
    "eyeLookInLeft",
    "eyeLookOutLeft",
    "eyeLookUpLeft",
    "eyeSquintLeft",
    "eyeWideLeft",
    "eyeBlinkRight",
    "eyeLookDownRight",
    "eyeLookInRight",
    "eyeLookOutRight",
    "eyeLookUpRight",
    "eyeSquintRight",
    "eyeWideRight",
    "jawForward",
    "jawLeft",
    "jawRight",
    "jawOpen",
    "mouthClose",
    "mouthFunnel",
    "mouthPucker",
    "mouthLeft",
    "mouthRight",
    "mouthSmileLeft",
    "mouthSmileRight",
    "mouthFrownLeft",
    "mouthFrownRight",
    "mouthDimpleLeft",
    "mouthDimpleRight",
    "mouthStretchLeft",
    "mouthStretchRight",
    "mouthRollLower",
    "mouthRollUpper",
    "mouthShrugLower",
    "mouthShrugUpper",
    "mouthPressLeft",
    "mouthPressRight",
    "mouthLowerDownLeft",
    "mouthLowerDownRight",
    "mouthUpperUpLeft",
    "mouthUpperUpRight",
    "browDownLeft",
    "browDownRight",
    "browInnerUp",
    "browOuterUpLeft",
    "browOuterUpRight",
    "cheekPuff",
    "cheekSquintLeft",
    "cheekSquintRight",
    "noseSneerLeft",
    "noseSneerRight",
    "tongueOut",
];

/// AU intensities in [0, 1], in [`ACTION_UNITS`] order.
pub fn action_units(f: &Fmcv) -> [(&'static str, f64); 18] {
    use Muscle::*;
    let m = |x: Muscle| f.get(x);
    let jaw = m(Jaw);
    let values = [
        m(FrontalisMedialis),
        m(FrontalisLateralis),
        m(DepressorSupercilii)
            .max(m(CorrugatorSupercilii))
            .max(m(DepressorGlabellae)),
        m(LevatorPalpebraeSuperioris),
        m(OrbicularisOculiOrbitalis),
        m(OrbicularisOculiPalpebralis),
        m(LevatorLabiiNasi),
        m(LevatorLabiiSuperioris),
        m(ZygomaticMinor),
        m(ZygomaticMajor),
        m(Triangularis),
        m(DepressorLabii),
        m(Mentalis),
        m(Risorius),
        m(OrbicularisOris),
        m(OrbicularisOris),
        (jaw / 0.7).min(1.0),
        ((jaw - 0.7) / 0.3).clamp(0.0, 1.0),
    ];
    std::array::from_fn(|i| (ACTION_UNITS[i], values[i].clamp(0.0, 1.0)))
}

/// The value of one AU (by name, e.g. `"AU12"`), or `None` if not reported.
pub fn action_unit(f: &Fmcv, name: &str) -> Option<f64> {
    action_units(f)
        .into_iter()
        .find(|(n, _)| *n == name)
        .map(|(_, v)| v)
}

/// ARKit blendshape weights in [0, 1], in [`ARKIT`] order.
pub fn arkit(f: &Fmcv) -> [(&'static str, f64); 52] {
    let aus = action_units(f);
    let au = |name: &str| {
        aus.iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .expect("a reported AU")
    };
    let jaw = f.get(Muscle::Jaw);
    std::array::from_fn(|i| {
        let name = ARKIT[i];
        let base = name.trim_end_matches("Left").trim_end_matches("Right");
        let v = match base {
            "eyeSquint" => au("AU7"),
            "eyeWide" => au("AU5"),
            "jawOpen" => jaw,
            "mouthSmile" => au("AU12"),
            "mouthFrown" => au("AU15"),
            "mouthStretch" => au("AU20"),
            "mouthShrugLower" => au("AU17"),
            "mouthPress" => au("AU24"),
            "mouthLowerDown" => au("AU16"),
            "mouthUpperUp" => au("AU10"),
            "browDown" => au("AU4"),
            "browInnerUp" => au("AU1"),
            "browOuterUp" => au("AU2"),
            "cheekSquint" => au("AU6"),
            "noseSneer" => au("AU9"),
            _ => 0.0,
        };
        (name, v)
    })
}
