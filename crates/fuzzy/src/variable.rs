//! Linguistic variables.

use crate::norm::SNorm;
use crate::term::Term;
use crate::Defuzzifier;

/// An input: a name, a range and its terms. Values outside the range are
/// still fuzzified, as in fuzzylite, unless `lock_range` clamps them to
/// it. A disabled input makes every proposition about it 0.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    pub name: String,
    pub min: f64,
    pub max: f64,
    pub terms: Vec<Term>,
    pub enabled: bool,
    pub lock_range: bool,
}

impl InputVariable {
    pub fn new(name: impl Into<String>, min: f64, max: f64, terms: Vec<Term>) -> Self {
        InputVariable {
            name: name.into(),
            min,
            max,
            terms,
            enabled: true,
            lock_range: false,
        }
    }

    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().rposition(|t| t.name == name)
    }
}

/// An output: range of integration, terms, aggregation, defuzzifier, the
/// value taken when no rule fires (`default`), whether the result is
/// clamped to the range (`lock_range`) and whether an output that no rule
/// fires keeps its previous value (`lock_previous`, which then comes
/// before `default`).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputVariable {
    pub name: String,
    pub min: f64,
    pub max: f64,
    pub terms: Vec<Term>,
    pub defuzzifier: Defuzzifier,
    pub default: f64,
    pub lock_range: bool,
    pub lock_previous: bool,
    /// How the activated terms combine; `None` (fuzzylite's `none`) suits
    /// the weighted defuzzifiers, which read each term's degree and sum
    /// repeated ones.
    pub aggregation: Option<SNorm>,
    /// A disabled output is not concluded or defuzzified; it keeps its
    /// last value.
    pub enabled: bool,
}

impl OutputVariable {
    /// An output with the exact centroid, maximum aggregation, default 0
    /// and no locks.
    pub fn new(name: impl Into<String>, min: f64, max: f64, terms: Vec<Term>) -> Self {
        OutputVariable {
            name: name.into(),
            min,
            max,
            terms,
            defuzzifier: Defuzzifier::default(),
            default: 0.0,
            lock_range: false,
            lock_previous: false,
            aggregation: Some(SNorm::Maximum),
            enabled: true,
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

    pub fn with_aggregation(mut self, aggregation: Option<SNorm>) -> Self {
        self.aggregation = aggregation;
        self
    }

    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().rposition(|t| t.name == name)
    }
}
