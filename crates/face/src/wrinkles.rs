//! Wrinkles and folds as shading: the appearance cues by which FACS
//! recognises many action units (Ekman & Friesen's descriptions, in
//! `docs/src/reference/face.md`). Each muscle has a precomputed darkening per skin
//! vertex at full contraction; a pose's colours are the rest colours times
//! `1 - min(MAX_DARKENING, sum of contraction x darkening)`. The lines
//! are drawn at rest positions, so they travel with the skin.
//!
//! | muscle | cue |
//! |---|---|
//! | m8, m9 frontalis | horizontal forehead lines (medial, lateral) |
//! | m12, m13, m14 brow lowerers | vertical glabella lines, a shadow under the lowered brow, a line across the nose root (m14) |
//! | m10 levator labii nasi | wrinkles across the root and sides of the nose |
//! | m17 orbicularis oculi orbitalis | crow's feet, the fold under the lower lid |
//! | m1, m2, m11 | a deeper nasolabial fold |
//! | m6 mentalis | dimpling of the chin |

use glam::Vec3;
use model::Muscle;

use crate::shape::{eye_centre, smoothstep, MOUTH_Y};

/// Darkening never exceeds this, however many muscles add up.
pub const MAX_DARKENING: f32 = 0.55;

fn gauss(u: f32) -> f32 {
    (-(u * u)).exp()
}

/// Lines across `t` with period `period`, each a thin dark band.
fn lines(t: f32, period: f32, width: f32) -> f32 {
    let phase = (t / period).rem_euclid(1.0) - 0.5;
    gauss(phase * period / width)
}

/// Darkening of muscle `m` on `side` (+1 left, -1 right) at full
/// contraction at rest point `p`; 0 on the other half of the face.
pub(crate) fn darkening(m: Muscle, side: f32, p: Vec3) -> f32 {
    if p.z < 0.0 || p.x * side < -0.05 {
        return 0.0;
    }
    let ax = p.x.abs();
    // Lines on the midline belong half to each side.
    let half = if ax < 0.05 { 0.5 } else { 1.0 };
    let e = eye_centre(side);
    let (ex, ey) = ((p.x - e.x) * side, p.y - e.y);
    use Muscle::{
        CorrugatorSupercilii, DepressorGlabellae, DepressorSupercilii, FrontalisLateralis,
        FrontalisMedialis, LevatorLabiiNasi, LevatorLabiiSuperioris, Mentalis,
        OrbicularisOculiOrbitalis, ZygomaticMajor, ZygomaticMinor,
    };
    let d = match m {
        FrontalisMedialis | FrontalisLateralis => {
            let band = smoothstep(2.5, 2.9, p.y) * (1.0 - smoothstep(5.2, 5.9, p.y));
            let across = if m == FrontalisMedialis {
                1.0 - smoothstep(1.6, 3.0, ax)
            } else {
                smoothstep(1.4, 2.6, ax) * (1.0 - smoothstep(4.6, 5.6, ax))
            };
            // The lines bow up a little toward the temples.
            0.3 * band * across * lines(p.y - 0.05 * ax * ax, 0.8, 0.14)
        }
        DepressorSupercilii | CorrugatorSupercilii | DepressorGlabellae => {
            let furrow = gauss((ax - 0.42) / 0.07)
                * smoothstep(0.9, 1.3, p.y)
                * (1.0 - smoothstep(2.2, 2.8, p.y));
            let shadow = gauss((ey - 0.95) / 0.3) * gauss((ex + 0.3) / 1.3);
            let root = if m == DepressorGlabellae {
                gauss((p.y - 0.75) / 0.06) * (1.0 - smoothstep(0.35, 0.7, ax))
            } else {
                0.0
            };
            let k = if m == CorrugatorSupercilii { 0.45 } else { 0.3 };
            k * furrow + 0.22 * shadow + 0.35 * root
        }
        LevatorLabiiNasi => {
            let region = (1.0 - smoothstep(0.7, 1.1, ax))
                * smoothstep(-0.6, 0.0, p.y)
                * (1.0 - smoothstep(1.0, 1.5, p.y));
            0.4 * region * lines(p.y + 0.3 * ax, 0.36, 0.055)
        }
        OrbicularisOculiOrbitalis => {
            // Crow's feet fan out from beside the outer corner.
            let (fx, fy) = (ex - 1.3, ey);
            let r = (fx * fx + fy * fy).sqrt();
            let fan = smoothstep(0.2, 0.45, fx) * gauss((r - 0.8) / 0.45);
            let angle = fy.atan2(fx.max(1e-3));
            let feet = 0.38 * fan * lines(angle, 0.34, 0.05);
            let under = gauss((ey + 0.78 + 0.05 * ex * ex) / 0.07) * gauss(ex / 1.2);
            feet + 0.3 * under
        }
        ZygomaticMajor | ZygomaticMinor | LevatorLabiiSuperioris => {
            // The fold runs from the nose wing down past the mouth corner.
            let t = ((-3.6 - p.y) / 3.0).clamp(0.0, 1.0);
            let x_fold = 1.35 + 1.3 * t + 0.25 * t * t;
            let along = smoothstep(-3.2, -3.7, p.y) * (1.0 - smoothstep(-6.6, -7.2, p.y));
            // A soft shadow in the fold, not a drawn line.
            let k = match m {
                ZygomaticMajor => 0.2,
                ZygomaticMinor => 0.15,
                _ => 0.18,
            };
            k * along * gauss((ax - x_fold) / 0.3)
        }
        Mentalis => {
            let chin = gauss(p.x / 1.1) * gauss((p.y - (MOUTH_Y - 2.6)) / 0.7);
            let dimples = (p.x * 9.0).sin() * (p.y * 8.0).cos();
            0.28 * chin * dimples.max(0.0)
        }
        _ => 0.0,
    };
    d * half
}
