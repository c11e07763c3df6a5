//! T-norms, s-norms and hedges: every one fuzzylite 8 names, with its
//! formula (Klement, Mesiar and Pap, *Triangular Norms*, 2000, for the
//! norms; Zadeh's concentration and dilation for `very` and `somewhat`).
//!
//! The formulas are written as fuzzylite writes them, so that a value on
//! a boundary (a drastic product at exactly 1, a Hamacher sum at `a b = 1`)
//! gives the same result in both.

/// A t-norm: conjunction and implication.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum TNorm {
    /// `min(a, b)`.
    #[default]
    Minimum,
    /// `a b`.
    AlgebraicProduct,
    /// `max(0, a + b - 1)` (Łukasiewicz).
    BoundedDifference,
    /// `min(a, b)` when `max(a, b) = 1`, else 0.
    DrasticProduct,
    /// `a b / (2 - (a + b - a b))`.
    EinsteinProduct,
    /// `a b / (a + b - a b)`, 0 when `a + b = 0`.
    HamacherProduct,
    /// `min(a, b)` when `a + b > 1`, else 0.
    NilpotentMinimum,
}

/// An s-norm: disjunction and aggregation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum SNorm {
    /// `max(a, b)`.
    #[default]
    Maximum,
    /// `a + b - a b` (probabilistic sum).
    AlgebraicSum,
    /// `min(1, a + b)`.
    BoundedSum,
    /// `max(a, b)` when `min(a, b) = 0`, else 1.
    DrasticSum,
    /// `(a + b) / (1 + a b)`.
    EinsteinSum,
    /// `(a + b - 2 a b) / (1 - a b)`, 1 when `a b = 1`.
    HamacherSum,
    /// `max(a, b)` when `a + b < 1`, else 1.
    NilpotentMaximum,
    /// `(a + b) / max(1, a + b)`.
    NormalizedSum,
    /// `a + b` (not bounded by 1).
    UnboundedSum,
}

const TNORMS: [(TNorm, &str); 7] = [
    (TNorm::Minimum, "Minimum"),
    (TNorm::AlgebraicProduct, "AlgebraicProduct"),
    (TNorm::BoundedDifference, "BoundedDifference"),
    (TNorm::DrasticProduct, "DrasticProduct"),
    (TNorm::EinsteinProduct, "EinsteinProduct"),
    (TNorm::HamacherProduct, "HamacherProduct"),
    (TNorm::NilpotentMinimum, "NilpotentMinimum"),
];

const SNORMS: [(SNorm, &str); 9] = [
    (SNorm::Maximum, "Maximum"),
    (SNorm::AlgebraicSum, "AlgebraicSum"),
    (SNorm::BoundedSum, "BoundedSum"),
    (SNorm::DrasticSum, "DrasticSum"),
    (SNorm::EinsteinSum, "EinsteinSum"),
    (SNorm::HamacherSum, "HamacherSum"),
    (SNorm::NilpotentMaximum, "NilpotentMaximum"),
    (SNorm::NormalizedSum, "NormalizedSum"),
    (SNorm::UnboundedSum, "UnboundedSum"),
];

/// The names [`TNorm::from_fll_name`] accepts, for error messages.
pub fn tnorm_names() -> String {
    TNORMS.map(|t| t.1).join(", ")
}

/// The names [`SNorm::from_fll_name`] accepts, for error messages.
pub fn snorm_names() -> String {
    SNORMS.map(|t| t.1).join(", ")
}

impl TNorm {
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::DrasticProduct => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => a * b / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b != 0.0 {
                    a * b / (a + b - a * b)
                } else {
                    0.0
                }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }

    /// The fuzzylite class name.
    pub fn fll_name(self) -> &'static str {
        TNORMS.iter().find(|t| t.0 == self).map_or("", |t| t.1)
    }

    pub fn from_fll_name(s: &str) -> Option<Self> {
        TNORMS.iter().find(|t| t.1 == s).map(|t| t.0)
    }
}

impl SNorm {
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b != 1.0 {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                } else {
                    1.0
                }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / (a + b).max(1.0),
            SNorm::UnboundedSum => a + b,
        }
    }

    pub fn fll_name(self) -> &'static str {
        SNORMS.iter().find(|t| t.0 == self).map_or("", |t| t.1)
    }

    pub fn from_fll_name(s: &str) -> Option<Self> {
        SNORMS.iter().find(|t| t.1 == s).map(|t| t.0)
    }
}

/// A hedge: a function of a membership degree, written between `is` and
/// the term (`x is very hot`). Several apply right to left, the one next
/// to the term first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hedge {
    /// `1 - μ`.
    Not,
    /// `√(μ/2)` below ½, `1 - √((1 - μ)/2)` above.
    Seldom,
    /// `√μ`.
    Somewhat,
    /// `μ²`.
    Very,
    /// `2μ²` below ½, `1 - 2(1 - μ)²` above.
    Extremely,
    /// 1, whatever the term: `x is any` takes no term.
    Any,
}

const HEDGES: [(Hedge, &str); 6] = [
    (Hedge::Not, "not"),
    (Hedge::Seldom, "seldom"),
    (Hedge::Somewhat, "somewhat"),
    (Hedge::Very, "very"),
    (Hedge::Extremely, "extremely"),
    (Hedge::Any, "any"),
];

impl Hedge {
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - x,
            Hedge::Seldom => {
                if x <= 0.5 {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Hedge::Somewhat => x.sqrt(),
            Hedge::Very => x * x,
            Hedge::Extremely => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    1.0 - 2.0 * (1.0 - x) * (1.0 - x)
                }
            }
            Hedge::Any => 1.0,
        }
    }

    /// The word in a rule.
    pub fn name(self) -> &'static str {
        HEDGES.iter().find(|h| h.0 == self).map_or("", |h| h.1)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        HEDGES.iter().find(|h| h.1 == s).map(|h| h.0)
    }

    /// Applies `hedges` as fuzzylite does: the last (next to the term) first.
    #[inline]
    pub fn apply_all(hedges: &[Hedge], mut x: f64) -> f64 {
        for h in hedges.iter().rev() {
            x = h.apply(x);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::{Hedge, SNorm, TNorm, SNORMS, TNORMS};

    #[test]
    fn norms_have_their_identities() {
        for &(t, name) in &TNORMS {
            assert_eq!(TNorm::from_fll_name(name), Some(t));
            for x in [0.0, 0.3, 0.5, 0.9, 1.0] {
                assert!((t.apply(x, 1.0) - x).abs() < 1e-12, "{name}({x}, 1)");
                assert_eq!(t.apply(x, 0.0), 0.0, "{name}({x}, 0)");
            }
        }
        for &(s, name) in &SNORMS {
            assert_eq!(SNorm::from_fll_name(name), Some(s));
            for x in [0.0, 0.3, 0.5, 0.9, 1.0] {
                assert!((s.apply(x, 0.0) - x).abs() < 1e-12, "{name}({x}, 0)");
            }
        }
    }

    #[test]
    fn hedges_follow_their_formulas() {
        assert_eq!(Hedge::Very.apply(0.5), 0.25);
        assert_eq!(Hedge::Somewhat.apply(0.25), 0.5);
        assert_eq!(Hedge::Extremely.apply(0.25), 0.125);
        assert_eq!(Hedge::Extremely.apply(0.75), 0.875);
        assert_eq!(Hedge::Seldom.apply(0.5), 0.5);
        assert_eq!(Hedge::Any.apply(0.1), 1.0);
        // not very: very first, then not.
        assert_eq!(Hedge::apply_all(&[Hedge::Not, Hedge::Very], 0.5), 0.75);
    }
}
