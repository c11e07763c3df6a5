//! The two vectors of the paper: the Emotion State Vector and the Facial
//! Muscle Contraction Vector.

use std::fmt;

use crate::{Emotion, Muscle};

/// A value outside `[0, 1]` or not finite.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfRange {
    pub name: &'static str,
    pub value: f64,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} = {}: must be a finite number in [0, 1]",
            self.name, self.value
        )
    }
}

impl std::error::Error for OutOfRange {}

fn check(name: &'static str, value: f64) -> Result<f64, OutOfRange> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(OutOfRange { name, value })
    }
}

/// Emotion State Vector: six intensities in `[0, 1]`, in the paper's order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Esv([f64; 6]);

impl Esv {
    /// All zero: no emotion.
    pub const NEUTRAL: Esv = Esv([0.0; 6]);

    pub fn new(values: [f64; 6]) -> Result<Esv, OutOfRange> {
        for (e, v) in Emotion::ALL.iter().zip(values) {
            check(e.id(), v)?;
        }
        Ok(Esv(values))
    }

    /// One emotion at `value`, the others 0.
    pub fn single(e: Emotion, value: f64) -> Result<Esv, OutOfRange> {
        Esv::NEUTRAL.with(e, value)
    }

    /// A copy with `e` set to `value`.
    pub fn with(mut self, e: Emotion, value: f64) -> Result<Esv, OutOfRange> {
        self.0[e.index()] = check(e.id(), value)?;
        Ok(self)
    }

    pub fn get(&self, e: Emotion) -> f64 {
        self.0[e.index()]
    }

    pub fn values(&self) -> &[f64; 6] {
        &self.0
    }
}

/// Facial Muscle Contraction Vector: 17 muscles and the jaw, in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fmcv([f64; 18]);

impl Fmcv {
    /// No contraction: the neutral face.
    pub const NEUTRAL: Fmcv = Fmcv([0.0; 18]);

    pub fn new(values: [f64; 18]) -> Result<Fmcv, OutOfRange> {
        for (m, v) in Muscle::ALL.iter().zip(values) {
            check(m.id(), v)?;
        }
        Ok(Fmcv(values))
    }

    pub fn with(mut self, m: Muscle, value: f64) -> Result<Fmcv, OutOfRange> {
        self.0[m.index()] = check(m.id(), value)?;
        Ok(self)
    }

    pub fn get(&self, m: Muscle) -> f64 {
        self.0[m.index()]
    }

    pub fn values(&self) -> &[f64; 18] {
        &self.0
    }

    pub fn iter(&self) -> impl Iterator<Item = (Muscle, f64)> + '_ {
        Muscle::ALL.into_iter().zip(self.0)
    }

    /// Values clamped into `[0, 1]` (a value that is not a number becomes
    /// 0), e.g. straight from a fuzzy engine.
    pub fn clamped(values: [f64; 18]) -> Fmcv {
        Fmcv(values.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) }))
    }
}
