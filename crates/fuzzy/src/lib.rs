//! A generic fuzzy inference engine, compatible with fuzzylite 8.
//!
//! It knows nothing of faces. It reads and writes the whole FuzzyLite
//! Language ([`from_fll`], [`to_fll`]) and evaluates what fuzzylite 8
//! (pyfuzzylite 8.0.6) evaluates, to its numbers:
//!
//! - **terms** ([`Shape`]): Arc, Bell, Binary, Concave, Constant, Cosine,
//!   Discrete, Gaussian, GaussianProduct, Linear, PiShape, Ramp,
//!   Rectangle, SemiEllipse, Sigmoid, SigmoidDifference, SigmoidProduct,
//!   Spike, SShape, Trapezoid, Triangle, ZShape, and Function (a
//!   [`Formula`] over the engine's variables, parsed once, never `eval`ed);
//! - **hedges** ([`Hedge`]): not, seldom, somewhat, very, extremely, any;
//! - **norms** ([`TNorm`], [`SNorm`]): all seven t-norms and nine
//!   s-norms, or `none`, for conjunction, disjunction, implication and
//!   aggregation;
//! - **activation** ([`Activation`]): General, First, Last, Highest,
//!   Lowest, Proportional, Threshold;
//! - several rule blocks, **chaining** (outputs in antecedents, read in
//!   fuzzylite's order), `enabled`, `lock-range`, `lock-previous`,
//!   `default`, rule weights;
//! - **defuzzifiers** ([`Defuzzifier`]): Centroid, Bisector, the three
//!   maxima (sampled at midpoints as fuzzylite samples), and the weighted
//!   average and sum of Takagi-Sugeno and Tsukamoto engines;
//! - fuzzylite's **activation tolerance**
//!   ([`Engine::with_activation_tolerance`]): 0, as in pyfuzzylite 8, by
//!   default.
//!
//! On top of fuzzylite it has the **exact centroid** (the default for
//! engines built in code; [`Integration::Exact`]): for piecewise-linear
//! sets under maximum aggregation and minimum or product implication, the
//! integral in closed form; anything else is sampled, and
//! [`Engine::integration_notes`] says which outputs are. Engines are also
//! exported to FCL (IEC 61131-7) where FCL can express them ([`to_fcl`]).
//!
//! Classic Mamdani engines (the form of fuzzyface's own rule tables) take
//! a fast path; every other engine the general one (see [`Engine`]).
//!
//! # Conventions
//!
//! - Evaluation takes `&self` and a caller-owned [`Scratch`]; it does not
//!   allocate, so one engine serves many threads, one scratch each.
//! - Degrees are in `[0, 1]`; a rule's activation is its weight times the
//!   degree of its antecedent; hedges apply right to left (`not very a`
//!   is `1 - μ²`).
//! - Term names may repeat within a variable, as in fuzzylite; a rule's
//!   text names the last term of that name.
//! - A [`Scratch`] also carries what fuzzylite keeps between evaluations
//!   (each output's last value, for `lock-previous` and Function terms).
//!
//! ```
//! use fuzzy::{Engine, Expr, InputVariable, OutputVariable, Operators, Rule, Term};
//!
//! let temp = InputVariable::new("temp", 0.0, 40.0, vec![
//!     Term::ramp("cold", 20.0, 0.0),
//!     Term::ramp("hot", 20.0, 40.0),
//! ]);
//! let fan = OutputVariable::new("fan", 0.0, 1.0, vec![
//!     Term::triangle("slow", 0.0, 0.25, 0.5),
//!     Term::triangle("fast", 0.5, 0.75, 1.0),
//! ]);
//! // if temp is cold then fan is slow; if temp is hot then fan is fast
//! let rules = vec![
//!     Rule::new(Expr::is(0, 0), vec![(0, 0)]),
//!     Rule::new(Expr::is(0, 1), vec![(0, 1)]),
//! ];
//! let engine = Engine::new("fan", vec![temp], vec![fan], Operators::default(), rules)?;
//! assert_eq!(engine.rule_text(&engine.rules()[1]), "if temp is hot then fan is fast");
//! let mut scratch = engine.scratch();
//! let mut out = [0.0];
//! engine.evaluate(&[40.0], &mut out, &mut scratch)?;
//! assert!((out[0] - 0.75).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod defuzz;
mod engine;
mod fcl;
mod fld;
mod fll;
mod formula;
mod norm;
mod rule;
mod term;
mod text;
mod variable;

pub use defuzz::{
    Defuzzifier, Integration, Weighted, DEFAULT_RESOLUTION, EXACT_FALLBACK_RESOLUTION,
    MAX_RESOLUTION,
};
pub use engine::{
    Engine, Explanation, Operators, OutputExplanation, Paths, Proposition, RuleActivation, Scratch,
};
pub use fcl::to_fcl;
pub use fld::{fld_header, fld_row, write_fld_row, FldReader};
pub use fll::{
    defuzzifier_text, from_fll, parse_defuzzifier, parse_rule, parse_term, to_fll, EXACT_MARKER,
};
pub use formula::Formula;
pub use norm::{snorm_names, tnorm_names};
pub use rule::{
    Activation, Comparator, Conclusion, Expr, Hedge, Rule, RuleBlock, SNorm, TNorm, Var,
};
pub use term::{is_identifier, Shape, Term};
pub use text::write_number;
pub use variable::{InputVariable, OutputVariable};

/// An engine definition that does not hold together.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct EngineError(pub String);

/// A bad call to [`Engine::evaluate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvalError {
    #[error("expected {expected_inputs} inputs and {expected_outputs} outputs, got {inputs} and {outputs}")]
    Arity {
        inputs: usize,
        outputs: usize,
        expected_inputs: usize,
        expected_outputs: usize,
    },
    #[error("input `{input}` is NaN")]
    NotANumber { input: String },
    #[error("explanations cover single-block Mamdani engines whose antecedents read inputs, with `not` as the only hedge")]
    NotExplained,
}

/// A parse error at a 1-based line and column (0 when it concerns the
/// whole text, such as a rule naming a missing variable).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct ParseError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl ParseError {
    pub fn new(line: usize, column: usize, message: String) -> Self {
        ParseError {
            line,
            column,
            message,
        }
    }

    fn render(&self) -> String {
        if self.line == 0 {
            self.message.clone()
        } else {
            format!("{}:{}: {}", self.line, self.column, self.message)
        }
    }
}
