//! Antecedent expressions, rules, rule blocks and activation methods.

use std::fmt;

pub use crate::norm::{Hedge, SNorm, TNorm};

/// A variable of an engine: an input or an output (outputs may appear in
/// antecedents, which chains rules: see [`crate::Engine`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Var {
    Input(usize),
    Output(usize),
}

/// An antecedent: propositions `variable is [hedges] term` joined by AND
/// and OR.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// `variable is hedges... term`; `term` is `None` only when the last
    /// hedge is `any` (`x is any`).
    Is {
        var: Var,
        term: Option<usize>,
        hedges: Vec<Hedge>,
    },
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
}

impl Expr {
    /// `input is term`.
    pub fn is(input: usize, term: usize) -> Expr {
        Expr::Is {
            var: Var::Input(input),
            term: Some(term),
            hedges: Vec::new(),
        }
    }

    /// `input is not term`.
    pub fn is_not(input: usize, term: usize) -> Expr {
        Expr::Is {
            var: Var::Input(input),
            term: Some(term),
            hedges: vec![Hedge::Not],
        }
    }

    pub fn and(self, other: Expr) -> Expr {
        Expr::And(Box::new(self), Box::new(other))
    }

    pub fn or(self, other: Expr) -> Expr {
        Expr::Or(Box::new(self), Box::new(other))
    }

    /// Calls `f` on every proposition, in reading order.
    pub fn visit<'a>(&'a self, f: &mut impl FnMut(Var, Option<usize>, &'a [Hedge])) {
        match self {
            Expr::Is { var, term, hedges } => f(*var, *term, hedges),
            Expr::And(a, b) | Expr::Or(a, b) => {
                a.visit(f);
                b.visit(f);
            }
        }
    }

    pub(crate) fn uses(&self) -> (bool, bool) {
        match self {
            Expr::Is { .. } => (false, false),
            Expr::And(a, b) | Expr::Or(a, b) => {
                let (a1, o1) = a.uses();
                let (a2, o2) = b.uses();
                let and = matches!(self, Expr::And(..));
                (a1 || a2 || and, o1 || o2 || !and)
            }
        }
    }
}

/// One `output is [hedges] term` of a consequent.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    pub output: usize,
    pub term: usize,
    /// Applied to the rule's activation before it shapes the term. As in
    /// fuzzylite, the hedges of one conclusion carry over to those after it
    /// in the same rule.
    pub hedges: Vec<Hedge>,
}

/// `if antecedent then output_1 is term_1 and ... [with weight]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub antecedent: Expr,
    pub consequents: Vec<Conclusion>,
    /// In `[0, 1]`; multiplies the activation degree.
    pub weight: f64,
    /// A disabled rule is activated (its degree is computed) but never
    /// triggered, as in fuzzylite.
    pub enabled: bool,
}

impl Rule {
    /// A rule concluding `(output index, term index)` pairs, weight 1.
    pub fn new(antecedent: Expr, consequents: Vec<(usize, usize)>) -> Self {
        Rule {
            antecedent,
            consequents: consequents
                .into_iter()
                .map(|(output, term)| Conclusion {
                    output,
                    term,
                    hedges: Vec::new(),
                })
                .collect(),
            weight: 1.0,
            enabled: true,
        }
    }

    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }
}

/// How a threshold activation compares a rule's degree with its threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparator {
    LessThan,
    LessThanOrEqualTo,
    EqualTo,
    NotEqualTo,
    GreaterThanOrEqualTo,
    GreaterThan,
}

const COMPARATORS: [(Comparator, &str); 6] = [
    (Comparator::LessThan, "<"),
    (Comparator::LessThanOrEqualTo, "<="),
    (Comparator::EqualTo, "=="),
    (Comparator::NotEqualTo, "!="),
    (Comparator::GreaterThanOrEqualTo, ">="),
    (Comparator::GreaterThan, ">"),
];

impl Comparator {
    pub fn symbol(self) -> &'static str {
        COMPARATORS.iter().find(|c| c.0 == self).map_or("", |c| c.1)
    }
    pub fn from_symbol(s: &str) -> Option<Self> {
        COMPARATORS.iter().find(|c| c.1 == s).map(|c| c.0)
    }
    #[inline]
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparator::LessThan => a < b,
            Comparator::LessThanOrEqualTo => a <= b,
            Comparator::EqualTo => a == b,
            Comparator::NotEqualTo => a != b,
            Comparator::GreaterThanOrEqualTo => a >= b,
            Comparator::GreaterThan => a > b,
        }
    }
}

/// Which rules of a block are triggered, as in fuzzylite 8.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Activation {
    /// Every rule, in order.
    #[default]
    General,
    /// The first `rules` rules (in order) whose degree is above 0 and at
    /// least `threshold`.
    First { rules: usize, threshold: f64 },
    /// The same, from the last rule backwards.
    Last { rules: usize, threshold: f64 },
    /// The `rules` rules of highest degree above 0 (ties: the earlier).
    Highest { rules: usize },
    /// The `rules` rules of lowest degree above 0 (ties: the earlier).
    Lowest { rules: usize },
    /// Every rule above 0, its degree divided by the sum of them all.
    Proportional,
    /// Every rule whose degree compares true with `threshold`.
    Threshold {
        comparator: Comparator,
        threshold: f64,
    },
}

impl Activation {
    pub fn fll_name(&self) -> &'static str {
        match self {
            Activation::General => "General",
            Activation::First { .. } => "First",
            Activation::Last { .. } => "Last",
            Activation::Highest { .. } => "Highest",
            Activation::Lowest { .. } => "Lowest",
            Activation::Proportional => "Proportional",
            Activation::Threshold { .. } => "Threshold",
        }
    }
}

impl fmt::Display for Activation {
    /// The FLL form: `General`, `First 2 0.5`, `Threshold > 0.1`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = crate::text::number;
        match *self {
            Activation::First { rules, threshold } | Activation::Last { rules, threshold } => {
                write!(f, "{} {rules} {}", self.fll_name(), n(threshold))
            }
            Activation::Highest { rules } | Activation::Lowest { rules } => {
                write!(f, "{} {rules}", self.fll_name())
            }
            Activation::Threshold {
                comparator,
                threshold,
            } => write!(f, "Threshold {} {}", comparator.symbol(), n(threshold)),
            _ => f.write_str(self.fll_name()),
        }
    }
}

/// A block of rules with its operators. `None` is fuzzylite's `none`: a
/// block may leave out an operator its rules do not use.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    pub name: String,
    pub enabled: bool,
    pub conjunction: Option<TNorm>,
    pub disjunction: Option<SNorm>,
    pub implication: Option<TNorm>,
    pub activation: Activation,
    pub rules: Vec<Rule>,
}

impl RuleBlock {
    /// An enabled block with General activation.
    pub fn new(name: impl Into<String>, operators: crate::Operators, rules: Vec<Rule>) -> Self {
        RuleBlock {
            name: name.into(),
            enabled: true,
            conjunction: Some(operators.conjunction),
            disjunction: Some(operators.disjunction),
            implication: Some(operators.implication),
            activation: Activation::General,
            rules,
        }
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
            Expr::Is { var, term, hedges } => {
                let (name, terms) = match *var {
                    Var::Input(i) => {
                        let v = &self.engine.inputs()[i];
                        (&v.name, &v.terms)
                    }
                    Var::Output(o) => {
                        let v = &self.engine.outputs()[o];
                        (&v.name, &v.terms)
                    }
                };
                write!(f, "{name} is")?;
                for h in hedges {
                    write!(f, " {}", h.name())?;
                }
                if let Some(t) = term {
                    write!(f, " {}", terms[*t].name)?;
                }
                Ok(())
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
