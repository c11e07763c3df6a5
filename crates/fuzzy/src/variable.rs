//! Linguistic variables.

use crate::term::Term;
use crate::Defuzzifier;

/// An input: a name, a range (informative; values outside it are still
/// fuzzified, as in fuzzylite) and its terms.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    pub name: String,
    pub min: f64,
    pub max: f64,
    pub terms: Vec<Term>,
}

impl InputVariable {
    pub fn new(name: impl Into<String>, min: f64, max: f64, terms: Vec<Term>) -> Self {
        InputVariable {
            name: name.into(),
            min,
            max,
            terms,
        }
    }

    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }
}

/// An output: range of integration, terms, defuzzifier, the value taken
/// when no rule fires (`default`), and whether the result is clamped to
/// the range (`lock_range`).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputVariable {
    pub name: String,
    pub min: f64,
    pub max: f64,
    pub terms: Vec<Term>,
    pub defuzzifier: Defuzzifier,
    pub default: f64,
    pub lock_range: bool,
}

impl OutputVariable {
    /// An output with the exact centroid, default 0 and no range lock.
    pub fn new(name: impl Into<String>, min: f64, max: f64, terms: Vec<Term>) -> Self {
        OutputVariable {
            name: name.into(),
            min,
            max,
            terms,
            defuzzifier: Defuzzifier::default(),
            default: 0.0,
            lock_range: false,
        }
    }

    pub fn with_defuzzifier(mut self, d: Defuzzifier) -> Self {
        self.defuzzifier = d;
        self
    }

    pub fn with_default(mut self, default: f64) -> Self {
        self.default = default;
        self
    }

    pub fn with_lock_range(mut self, lock: bool) -> Self {
        self.lock_range = lock;
        self
    }

    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }
}
