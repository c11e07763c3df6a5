//! Operators, antecedent expressions and rules.

use std::fmt;

/// A t-norm: conjunction and implication.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TNorm {
    #[default]
    Minimum,
    AlgebraicProduct,
}

impl TNorm {
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
        }
    }

    /// The fuzzylite class name.
    pub fn fll_name(self) -> &'static str {
        match self {
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
        }
    }

    pub fn from_fll_name(s: &str) -> Option<Self> {
        match s {
            "Minimum" => Some(TNorm::Minimum),
            "AlgebraicProduct" => Some(TNorm::AlgebraicProduct),
            _ => None,
        }
    }
}

/// An s-norm: disjunction (and aggregation, which is always Maximum here).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SNorm {
    #[default]
    Maximum,
    AlgebraicSum,
}

impl SNorm {
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
        }
    }

    pub fn fll_name(self) -> &'static str {
        match self {
            SNorm::Maximum => "Maximum",
            SNorm::AlgebraicSum => "AlgebraicSum",
        }
    }

    pub fn from_fll_name(s: &str) -> Option<Self> {
        match s {
            "Maximum" => Some(SNorm::Maximum),
            "AlgebraicSum" => Some(SNorm::AlgebraicSum),
            _ => None,
        }
    }
}

/// An antecedent: propositions `input is [not] term` joined by AND / OR.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Is {
        input: usize,
        term: usize,
        negated: bool,
    },
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
}

impl Expr {
    pub fn is(input: usize, term: usize) -> Expr {
        Expr::Is {
            input,
            term,
            negated: false,
        }
    }

    pub fn is_not(input: usize, term: usize) -> Expr {
        Expr::Is {
            input,
            term,
            negated: true,
        }
    }

    pub fn and(self, other: Expr) -> Expr {
        Expr::And(Box::new(self), Box::new(other))
    }

    pub fn or(self, other: Expr) -> Expr {
        Expr::Or(Box::new(self), Box::new(other))
    }

    pub(crate) fn visit(&self, f: &mut impl FnMut(usize, usize)) {
        match self {
            Expr::Is { input, term, .. } => f(*input, *term),
            Expr::And(a, b) | Expr::Or(a, b) => {
                a.visit(f);
                b.visit(f);
            }
        }
    }
}

/// `if antecedent then output_1 is term_1 and ... [with weight]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub antecedent: Expr,
    /// `(output index, term index)` pairs.
    pub consequents: Vec<(usize, usize)>,
    /// In `[0, 1]`; multiplies the activation degree.
    pub weight: f64,
}

impl Rule {
    pub fn new(antecedent: Expr, consequents: Vec<(usize, usize)>) -> Self {
        Rule {
            antecedent,
            consequents,
            weight: 1.0,
        }
    }

    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }
}

/// Formats an expression with the variable and term names of an engine.
pub(crate) struct ExprDisplay<'a> {
    pub expr: &'a Expr,
    pub engine: &'a crate::Engine,
    pub top: bool,
}

impl fmt::Display for ExprDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sub = |e| ExprDisplay {
            expr: e,
            engine: self.engine,
            top: false,
        };
        match self.expr {
            Expr::Is {
                input,
                term,
                negated,
            } => {
                let v = &self.engine.inputs()[*input];
                let not = if *negated { "not " } else { "" };
                write!(f, "{} is {}{}", v.name, not, v.terms[*term].name)
            }
            Expr::And(a, b) | Expr::Or(a, b) => {
                let op = if matches!(self.expr, Expr::And(..)) {
                    "and"
                } else {
                    "or"
                };
                if !self.top {
                    write!(f, "(")?;
                }
                write!(f, "{} {op} {}", sub(a), sub(b))?;
                if !self.top {
                    write!(f, ")")?;
                }
                Ok(())
            }
        }
    }
}
