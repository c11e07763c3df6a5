//! The engine: validation at construction, allocation-free evaluation.
//!
//! # Evaluation order
//!
//! As fuzzylite 8 processes an engine: the inputs take their values
//! (clamped to their range under `lock-range`); every output's fuzzy set is
//! cleared; each enabled rule block, in order, activates its rules (each
//! rule's degree is its weight times its antecedent's) and triggers them
//! by its activation method, adding `(term, degree)` to the concluded
//! outputs; then every enabled output is defuzzified in order, with
//! `lock-previous`, `default` and `lock-range` applied in that order. An
//! output in an antecedent reads the degree its term has reached so far
//! (repeats combined with the output's aggregation, or summed), so rules
//! chain in block and rule order.
//!
//! # Two paths
//!
//! Engines of the classic Mamdani form (one block, General activation,
//! inputs only in antecedents, `not` the only hedge, maximum aggregation,
//! minimum or product implication, integral defuzzifiers, no locks, terms
//! that need no engine values) take a fast path: one activation per
//! output term, outputs with identical conclusions computed once, the
//! exact centroid on precomputed polylines. Every other engine takes the
//! general path above. On it, weighted engines (Takagi-Sugeno,
//! Tsukamoto) whose blocks activate by General and whose rules fold input
//! propositions with one connective take a flat loop over the rules, and,
//! when no term is concluded twice, give each conclusion a fixed place
//! instead of grouping at run time. All give fuzzylite's numbers.

mod explain;
mod fast;
mod general;
mod scratch;
mod validate;

pub use scratch::Scratch;

pub use explain::{Explanation, OutputExplanation, Proposition, RuleActivation};

use crate::rule::{Activation, Expr, ExprDisplay, Hedge, Rule, RuleBlock, SNorm, TNorm, Var};
use crate::term::Shape;
use crate::variable::{InputVariable, OutputVariable};
use crate::{Defuzzifier, EngineError, Integration};

/// A fuzzy engine: inputs, outputs, and blocks of rules.
///
/// Built once with [`Engine::new`] or [`Engine::with_blocks`], which
/// validate everything; evaluated any number of times through `&self` (one
/// engine can serve many threads, each with its own [`Scratch`]).
#[derive(Debug, Clone)]
pub struct Engine {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    blocks: Vec<RuleBlock>,
    tolerance: f64,
    compiled: fast::Compiled,
    general: Option<general::Plan>,
    paths: Paths,
}

/// Which of its evaluation paths an engine may take (see the module
/// docs); by default all, each where it applies. Every combination gives
/// the same numbers, to rounding: the test `every_path_gives_the_same_numbers`
/// holds them to that on every FLL the suite reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Paths {
    /// The fast Mamdani path, for the engines of its form.
    pub fast: bool,
    /// The flat loop of weighted engines.
    pub flat: bool,
    /// The exact centroid's precomputed pairwise overlaps.
    pub overlaps: bool,
    /// Sampled centroids of piecewise-linear sets summed in closed form.
    pub closed_form: bool,
    /// The terms tabulated at the sampled defuzzifiers' points.
    pub tables: bool,
}

impl Paths {
    /// Every path where it applies (the default).
    pub const ALL: Paths = Paths {
        fast: true,
        flat: true,
        overlaps: true,
        closed_form: true,
        tables: true,
    };
    /// The general path alone: no shortcut at all.
    pub const NONE: Paths = Paths {
        fast: false,
        flat: false,
        overlaps: false,
        closed_form: false,
        tables: false,
    };
}

impl Default for Paths {
    fn default() -> Paths {
        Paths::ALL
    }
}

/// The operators of a rule block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Operators {
    pub conjunction: TNorm,
    pub disjunction: SNorm,
    pub implication: TNorm,
}

impl Engine {
    /// One block of `rules`, enabled, with General activation.
    pub fn new(
        name: impl Into<String>,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        operators: Operators,
        rules: Vec<Rule>,
    ) -> Result<Engine, EngineError> {
        Engine::with_blocks(
            name,
            inputs,
            outputs,
            vec![RuleBlock::new("rules", operators, rules)],
        )
    }

    /// Validates and prepares an engine. Errors name the variable, term,
    /// block or rule at fault.
    pub fn with_blocks(
        name: impl Into<String>,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        blocks: Vec<RuleBlock>,
    ) -> Result<Engine, EngineError> {
        let mut engine = Engine {
            name: name.into(),
            description: String::new(),
            inputs,
            outputs,
            blocks,
            tolerance: 0.0,
            compiled: fast::Compiled::default(),
            general: None,
            paths: Paths::ALL,
        };
        engine.resolve_functions()?;
        engine.validate()?;
        engine.compile();
        Ok(engine)
    }

    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// A copy that ignores rule activations below `tolerance` (they are not
    /// triggered). fuzzylite 8 (pyfuzzylite) triggers every rule, which is
    /// tolerance 0, the default; fuzzylite 6 and 7 (C++) ignore degrees
    /// below 1e-6.
    pub fn with_activation_tolerance(&self, tolerance: f64) -> Result<Engine, EngineError> {
        if !(0.0..1.0).contains(&tolerance) {
            return Err(EngineError(format!(
                "activation tolerance {tolerance} must be in [0, 1)"
            )));
        }
        let mut e = self.clone();
        e.tolerance = tolerance;
        Ok(e)
    }

    /// A copy with input `input`'s terms replaced by `terms` (the rules
    /// name terms by index, so there must be as many), validated and
    /// compiled again.
    pub fn with_input_terms(
        &self,
        input: usize,
        terms: Vec<crate::Term>,
    ) -> Result<Engine, EngineError> {
        let fits = self.inputs.get(input).map(|v| v.terms.len());
        if fits != Some(terms.len()) {
            let n = terms.len();
            return Err(EngineError(match fits {
                None => format!("input {input} does not exist"),
                Some(k) => format!("input {input} has {k} terms; {n} given"),
            }));
        }
        let mut e = self.clone();
        e.inputs[input].terms = terms;
        e.validate()?;
        e.compile();
        Ok(e)
    }

    pub fn activation_tolerance(&self) -> f64 {
        self.tolerance
    }

    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn description(&self) -> &str {
        &self.description
    }
    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }
    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }
    pub fn blocks(&self) -> &[RuleBlock] {
        &self.blocks
    }
    /// The rules of the first block (the only one of engines made with
    /// [`Engine::new`]).
    pub fn rules(&self) -> &[Rule] {
        self.blocks.first().map_or(&[], |b| &b.rules)
    }
    /// The operators of the first block (defaults where it has `none`).
    pub fn operators(&self) -> Operators {
        let d = Operators::default();
        self.blocks.first().map_or(d, |b| Operators {
            conjunction: b.conjunction.unwrap_or(d.conjunction),
            disjunction: b.disjunction.unwrap_or(d.disjunction),
            implication: b.implication.unwrap_or(d.implication),
        })
    }

    /// The same engine restricted to `paths` (for tests and benches that
    /// compare the paths).
    pub fn with_paths(&self, paths: Paths) -> Engine {
        let mut e = self.clone();
        e.paths = paths;
        e.compile();
        e
    }

    /// The paths the engine may take.
    pub fn paths(&self) -> Paths {
        self.paths
    }

    /// Whether the engine takes the fast Mamdani path (see the module docs).
    pub fn is_fast(&self) -> bool {
        self.general.is_none()
    }

    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }

    /// A copy whose outputs all use `d`.
    pub fn with_defuzzifier(&self, d: Defuzzifier) -> Result<Engine, EngineError> {
        let mut e = self.clone();
        for o in &mut e.outputs {
            o.defuzzifier = d;
        }
        e.validate()?;
        e.compile();
        Ok(e)
    }

    /// Where the exact centroid cannot be exact, one line per output saying
    /// why and what it does instead (samples
    /// [`crate::EXACT_FALLBACK_RESOLUTION`] midpoints). Empty when every
    /// exact centroid is exact.
    pub fn integration_notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        for (o, v) in self.outputs.iter().enumerate() {
            if v.defuzzifier != Defuzzifier::Centroid(Integration::Exact) {
                continue;
            }
            let curved: Vec<String> = v
                .terms
                .iter()
                .filter(|t| !t.is_piecewise_linear())
                .map(|t| format!("`{}` ({})", t.name, t.shape.kind()))
                .collect();
            let why = if !curved.is_empty() {
                format!("its terms {} are not piecewise linear", curved.join(", "))
            } else if v.aggregation != Some(SNorm::Maximum) {
                format!(
                    "its aggregation is {}, not Maximum",
                    v.aggregation.map_or("none", |a| a.fll_name())
                )
            } else if let Some(i) = self
                .implications_of(o)
                .find(|i| !matches!(i, Some(TNorm::Minimum) | Some(TNorm::AlgebraicProduct)))
            {
                format!(
                    "its rules' implication is {}, not Minimum or AlgebraicProduct",
                    i.map_or("none", |i| i.fll_name())
                )
            } else {
                continue;
            };
            notes.push(format!(
                "output `{}`: {why}, so the exact centroid samples {} midpoints",
                v.name,
                crate::EXACT_FALLBACK_RESOLUTION
            ));
        }
        notes
    }

    /// The implications of the enabled blocks that conclude output `o`.
    fn implications_of(&self, o: usize) -> impl Iterator<Item = Option<TNorm>> + '_ {
        self.blocks
            .iter()
            .filter(move |b| {
                b.rules
                    .iter()
                    .any(|r| r.consequents.iter().any(|c| c.output == o))
            })
            .map(|b| b.implication)
    }

    /// The rule in fuzzylite's text form.
    pub fn rule_text(&self, rule: &Rule) -> String {
        let mut s = format!(
            "if {} then ",
            ExprDisplay {
                expr: &rule.antecedent,
                engine: self,
                top: true
            }
        );
        for (i, c) in rule.consequents.iter().enumerate() {
            if i > 0 {
                s.push_str(" and ");
            }
            let v = &self.outputs[c.output];
            s.push_str(&v.name);
            s.push_str(" is ");
            for h in &c.hedges {
                s.push_str(h.name());
                s.push(' ');
            }
            s.push_str(&v.terms[c.term].name);
        }
        if rule.weight != 1.0 {
            s.push_str(&format!(" with {:?}", rule.weight));
        }
        s
    }

    /// Binds the names in `Function` terms to the engine's variables.
    fn resolve_functions(&mut self) -> Result<(), EngineError> {
        let names: Vec<String> = self
            .inputs
            .iter()
            .map(|v| v.name.clone())
            .chain(self.outputs.iter().map(|v| v.name.clone()))
            .collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let vars = self
            .inputs
            .iter_mut()
            .map(|v| (&v.name, &mut v.terms))
            .chain(self.outputs.iter_mut().map(|v| (&v.name, &mut v.terms)));
        for (var, terms) in vars {
            for t in terms.iter_mut() {
                if let Shape::Function(f) = &mut t.shape {
                    f.resolve(&names).map_err(|m| {
                        EngineError(format!("variable `{var}`: term `{}`: {m}", t.name))
                    })?;
                }
            }
        }
        Ok(())
    }

    fn compile(&mut self) {
        self.general =
            (!self.paths.fast || !self.fast_eligible()).then(|| general::Plan::new(self));
        self.compiled = fast::Compiled::new(self);
    }

    /// Whether output `o` is defuzzified by sampling its aggregated set
    /// (`piecewise_linear`: whether its terms are).
    fn samples(&self, o: usize, piecewise_linear: bool) -> bool {
        match &self.general {
            Some(plan) => plan.samples(self, o, piecewise_linear),
            None => {
                let imp = self.blocks[0].implication.unwrap_or(TNorm::Minimum);
                let exact = matches!(imp, TNorm::Minimum | TNorm::AlgebraicProduct);
                general::samples(self.outputs[o].defuzzifier, piecewise_linear && exact)
            }
        }
    }

    /// Whether the engine has the classic form the fast path evaluates.
    fn fast_eligible(&self) -> bool {
        let [block] = self.blocks.as_slice() else {
            return false;
        };
        let context_free = |terms: &[crate::Term]| terms.iter().all(|t| !t.shape.reads_variables());
        let mut antecedents_ok = true;
        for r in &block.rules {
            r.antecedent.visit(&mut |var, term, hedges| {
                antecedents_ok &= matches!(var, Var::Input(_))
                    && term.is_some()
                    && matches!(hedges, [] | [Hedge::Not]);
            });
        }
        block.enabled
            && block.activation == Activation::General
            && matches!(
                block.implication,
                Some(TNorm::Minimum) | Some(TNorm::AlgebraicProduct)
            )
            && antecedents_ok
            && block
                .rules
                .iter()
                .all(|r| r.enabled && r.consequents.iter().all(|c| c.hedges.is_empty()))
            && self
                .inputs
                .iter()
                .all(|v| v.enabled && !v.lock_range && context_free(&v.terms))
            && self.outputs.iter().all(|v| {
                v.enabled
                    && !v.lock_previous
                    && v.aggregation == Some(SNorm::Maximum)
                    && v.defuzzifier.is_integral()
                    && context_free(&v.terms)
            })
    }

    /// Evaluates the rules for `inputs` (one value per input variable, in
    /// order) and writes one value per output variable to `outputs`.
    ///
    /// Does not allocate once `scratch` comes from [`Engine::scratch`].
    pub fn evaluate(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        scratch: &mut Scratch,
    ) -> Result<(), crate::EvalError> {
        if inputs.len() != self.inputs.len() || outputs.len() != self.outputs.len() {
            return Err(self.arity(inputs.len(), outputs.len()));
        }
        self.check_numbers(inputs)?;
        if !self.scratch_fits(scratch) {
            if self
                .general
                .as_ref()
                .is_none_or(|p| p.fits(&scratch.general))
            {
                // Grown, not replaced, so that one scratch serves engines
                // of different sizes without reallocating each time.
                self.reserve(scratch);
            } else {
                *scratch = self.scratch();
            }
        }
        self.run(inputs, outputs, scratch);
        Ok(())
    }

    /// An error for the first input that is not a number.
    #[inline]
    fn check_numbers(&self, inputs: &[f64]) -> Result<(), crate::EvalError> {
        match inputs.iter().position(|x| x.is_nan()) {
            None => Ok(()),
            Some(i) => Err(crate::EvalError::NotANumber {
                input: self.inputs[i].name.clone(),
            }),
        }
    }

    /// Evaluates one row of checked inputs with a scratch that fits.
    #[inline]
    fn run(&self, inputs: &[f64], outputs: &mut [f64], scratch: &mut Scratch) {
        match &self.general {
            None => self.evaluate_fast(inputs, outputs, scratch),
            Some(plan) => plan.evaluate(self, inputs, outputs, scratch),
        }
    }

    fn arity(&self, inputs: usize, outputs: usize) -> crate::EvalError {
        crate::EvalError::Arity {
            inputs,
            outputs,
            expected_inputs: self.inputs.len(),
            expected_outputs: self.outputs.len(),
        }
    }

    /// Allocating convenience around [`Engine::evaluate`].
    pub fn evaluate_vec(&self, inputs: &[f64]) -> Result<Vec<f64>, crate::EvalError> {
        let mut out = vec![0.0; self.outputs.len()];
        self.evaluate(inputs, &mut out, &mut self.scratch())?;
        Ok(out)
    }

    /// Whether each row's outputs depend on that row's inputs alone: no
    /// output is `lock-previous` and no `Function` term reads an output
    /// (an output's value is what the scratch holds, which may be the row
    /// before's; inputs, which `Linear` terms and functions may read, are
    /// the row's own). The rows of such an engine may be evaluated in any
    /// order or split across threads, each part through its own
    /// [`Scratch`], with the same results as [`Engine::evaluate_many`].
    pub fn rows_are_independent(&self) -> bool {
        let ni = self.inputs.len();
        let reads_an_output = |terms: &[crate::Term]| {
            terms
                .iter()
                .any(|t| matches!(&t.shape, Shape::Function(f) if f.reads_from(ni)))
        };
        self.inputs.iter().all(|v| !reads_an_output(&v.terms))
            && self
                .outputs
                .iter()
                .all(|v| !v.lock_previous && !reads_an_output(&v.terms))
    }

    /// Evaluates many input rows: `inputs` holds one row of
    /// `inputs().len()` values after another, `outputs` receives one row
    /// of `outputs().len()` values per input row. Rows run in order
    /// through one scratch (so `lock-previous` sees the row before). Stops
    /// at the first bad row and says which.
    pub fn evaluate_many(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        scratch: &mut Scratch,
    ) -> Result<(), (usize, crate::EvalError)> {
        let (ni, no) = (self.inputs.len(), self.outputs.len());
        let rows = inputs.len().checked_div(ni).unwrap_or(0);
        if ni == 0 || rows * ni != inputs.len() || outputs.len() != rows * no {
            return Err((0, self.arity(inputs.len(), outputs.len())));
        }
        if !self.scratch_fits(scratch) {
            *scratch = self.scratch();
        }
        for r in 0..rows {
            let row = &inputs[r * ni..(r + 1) * ni];
            self.check_numbers(row).map_err(|e| (r, e))?;
            self.run(row, &mut outputs[r * no..(r + 1) * no], scratch);
        }
        Ok(())
    }
}

/// Whether an antecedent refers to a missing variable or term; the message
/// says which.
fn bad_reference(engine: &Engine, e: &Expr) -> Option<String> {
    let mut bad = None;
    e.visit(&mut |var, term, hedges| {
        let (kind, i, terms) = match var {
            Var::Input(i) => ("input", i, engine.inputs.get(i).map(|v| v.terms.len())),
            Var::Output(o) => ("output", o, engine.outputs.get(o).map(|v| v.terms.len())),
        };
        let Some(n) = terms else {
            bad = Some(format!(
                "antecedent refers to {kind} {i}, which does not exist"
            ));
            return;
        };
        match term {
            Some(t) if t >= n => {
                bad = Some(format!(
                    "antecedent refers to {kind} {i} term {t}, which does not exist"
                ))
            }
            None if hedges.last() != Some(&Hedge::Any) => {
                bad = Some("a proposition without a term needs the hedge `any`".into())
            }
            _ => {}
        }
    });
    bad
}
