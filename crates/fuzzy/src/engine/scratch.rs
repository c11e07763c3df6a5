//! An engine's reusable buffers ([`Scratch`]): sized by
//! [`Engine::scratch`], grown by [`Engine::reserve`] or on first use.

use super::{general, Engine};
use crate::defuzz::DefuzzScratch;

/// Per-thread buffers and state for [`Engine::evaluate`]; make one with
/// [`Engine::scratch`] and reuse it.
///
/// It also holds what fuzzylite keeps between evaluations: each output's
/// last value, which `lock-previous` outputs fall back on and `Function`
/// terms read. A fresh scratch starts with every output at NaN.
#[derive(Debug, Clone)]
pub struct Scratch {
    pub(super) alpha: Vec<f64>,
    /// Membership of each input in each of its terms, computed once.
    pub(super) mu: Vec<f64>,
    pub(super) defuzz: DefuzzScratch,
    pub(super) general: general::State,
}

/// A scratch that fits no engine yet: [`Engine::evaluate`] grows it to
/// fit each engine it runs (allocating only then), as
/// [`Engine::reserve`] would.
impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            alpha: Vec::new(),
            mu: Vec::new(),
            defuzz: DefuzzScratch::default(),
            general: general::State::default(),
        }
    }
}

impl Engine {
    /// Buffers sized for this engine.
    pub fn scratch(&self) -> Scratch {
        Scratch {
            alpha: vec![0.0; self.compiled.total_terms],
            mu: vec![0.0; self.compiled.input_terms],
            defuzz: self.compiled.defuzz_scratch(self),
            general: self
                .general
                .as_ref()
                .map(|p| p.state(self))
                .unwrap_or_default(),
        }
    }

    /// Makes `scratch` (from another engine) large enough for this one too,
    /// so that one scratch serves several engines without reallocating.
    pub fn reserve(&self, scratch: &mut Scratch) {
        let c = &self.compiled;
        if scratch.alpha.len() < c.total_terms {
            scratch.alpha.resize(c.total_terms, 0.0);
        }
        if scratch.mu.len() < c.input_terms {
            scratch.mu.resize(c.input_terms, 0.0);
        }
        c.reserve_defuzz(self, &mut scratch.defuzz);
    }

    pub(super) fn scratch_fits(&self, s: &Scratch) -> bool {
        s.alpha.len() >= self.compiled.total_terms
            && s.mu.len() >= self.compiled.input_terms
            && self.general.as_ref().is_none_or(|p| p.fits(&s.general))
    }
}
