//! The contractions that drive the face, one value per muscle and side.

use model::{brow_lowerer_gain, Fmcv, Muscle};

use crate::mesh::Side;

/// The 17 muscles of Table 1 (the jaw is separate).
pub const MUSCLES: usize = model::FACIAL_MUSCLES;

/// A pose of the face: the contraction of each muscle on each side, and
/// the jaw. Values are clamped to `[0, 1]` when applied. (A pose, not an
/// "activation": in this workspace that word is the fuzzy engine's, the
/// degree to which a rule fires.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub left: [f32; MUSCLES],
    pub right: [f32; MUSCLES],
    pub jaw: f32,
}

impl Pose {
    pub const NEUTRAL: Pose = Pose {
        left: [0.0; MUSCLES],
        right: [0.0; MUSCLES],
        jaw: 0.0,
    };

    /// Both sides from one FMCV, as in the paper.
    pub fn from_fmcv(fmcv: &Fmcv) -> Pose {
        let mut a = Pose::NEUTRAL;
        for (m, v) in fmcv.iter() {
            a.set(m, None, v as f32);
        }
        a
    }

    /// Sets `muscle` on one side, or on both with `None`. The jaw ignores
    /// the side.
    pub fn set(&mut self, muscle: Muscle, side: Option<Side>, value: f32) {
        if muscle.is_jaw() {
            self.jaw = value;
            return;
        }
        let i = muscle.index();
        match side {
            Some(Side::Left) => self.left[i] = value,
            Some(Side::Right) => self.right[i] = value,
            None => {
                self.left[i] = value;
                self.right[i] = value;
            }
        }
    }

    /// The contractions the fields are scaled by: the brow lowerers carry
    /// [`model::brow_lowerer_gain`] of their side (frontalis medialis
    /// overrides them; together they share one brow); every other value
    /// is as given, clamped to `[0, 1]` (NaN as 0). A glTF rig reproduces
    /// the pose with these as its morph weights.
    pub fn effective(&self) -> Pose {
        let mut out = self.clamped();
        let lowerers = [
            Muscle::DepressorSupercilii.index(),
            Muscle::CorrugatorSupercilii.index(),
            Muscle::DepressorGlabellae.index(),
        ];
        debug_assert!(lowerers.iter().all(|&i| Muscle::ALL[i].is_brow_lowerer()));
        let m8 = Muscle::FrontalisMedialis.index();
        for side in [&mut out.left, &mut out.right] {
            let sum: f32 = lowerers.iter().map(|&i| side[i]).sum();
            let gain = brow_lowerer_gain(side[m8] as f64, sum as f64) as f32;
            for &i in &lowerers {
                side[i] *= gain;
            }
        }
        out
    }

    /// Every value clamped to `[0, 1]`, NaN as 0: the contractions the
    /// wrinkles are shaded with ([`crate::Face::shade_into`]).
    pub fn clamped(&self) -> Pose {
        Pose {
            left: self.left.map(sanitize),
            right: self.right.map(sanitize),
            jaw: sanitize(self.jaw),
        }
    }

    pub fn get(&self, muscle: Muscle, side: Side) -> f32 {
        if muscle.is_jaw() {
            return self.jaw;
        }
        match side {
            Side::Left => self.left[muscle.index()],
            Side::Right => self.right[muscle.index()],
        }
    }
}

/// A contraction clamped to `[0, 1]`; NaN counts as 0.
pub(crate) fn sanitize(c: f32) -> f32 {
    if c.is_nan() {
        0.0
    } else {
        c.clamp(0.0, 1.0)
    }
}
