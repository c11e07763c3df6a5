//! The engine: validation at construction, allocation-free evaluation.

mod explain;

pub use explain::{Explanation, OutputExplanation, Proposition, RuleActivation};

use crate::defuzz::{defuzzify, DefuzzScratch, Fuzzy};
use crate::rule::{Expr, ExprDisplay, Rule, SNorm, TNorm};
use crate::variable::{InputVariable, OutputVariable};
use crate::EngineError;

/// A Mamdani engine: inputs, outputs, and one block of rules.
///
/// Built once with [`Engine::new`], which validates everything; evaluated
/// any number of times through `&self` (one engine can serve many
/// threads, each with its own [`Scratch`]).
#[derive(Debug, Clone)]
pub struct Engine {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    conjunction: TNorm,
    disjunction: SNorm,
    implication: TNorm,
    rules: Vec<Rule>,
    compiled: Compiled,
}

/// The operators of a rule block. Aggregation is always Maximum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Operators {
    pub conjunction: TNorm,
    pub disjunction: SNorm,
    pub implication: TNorm,
}

#[derive(Debug, Clone, Default)]
struct Compiled {
    /// Offset of each output's terms in the activation buffer.
    term_offset: Vec<usize>,
    /// Offset of each input's terms in the membership buffer.
    input_offset: Vec<usize>,
    input_terms: usize,
    total_terms: usize,
    /// Per output, per term: polyline on the output range.
    polylines: Vec<Vec<Vec<(f64, f64)>>>,
    piecewise_linear: Vec<bool>,
    /// Outputs whose conclusions and definitions are identical share a
    /// result: `leader[o]` is the output computed for `o`.
    leader: Vec<usize>,
    /// Per rule, its consequents restricted to leaders, as activation slots.
    slots: Vec<Vec<usize>>,
    max_points: usize,
    max_samples: usize,
}

/// Per-thread buffers for [`Engine::evaluate`]; make one with
/// [`Engine::scratch`] and reuse it.
#[derive(Debug, Clone)]
pub struct Scratch {
    alpha: Vec<f64>,
    /// Membership of each input in each of its terms, computed once.
    mu: Vec<f64>,
    defuzz: DefuzzScratch,
}

impl Engine {
    /// Validates and prepares an engine. Errors name the variable, term or
    /// rule at fault.
    pub fn new(
        name: impl Into<String>,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        operators: Operators,
        rules: Vec<Rule>,
    ) -> Result<Engine, EngineError> {
        let mut engine = Engine {
            name: name.into(),
            description: String::new(),
            inputs,
            outputs,
            conjunction: operators.conjunction,
            disjunction: operators.disjunction,
            implication: operators.implication,
            rules,
            compiled: Compiled::default(),
        };
        engine.validate()?;
        engine.compile();
        Ok(engine)
    }

    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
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
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }
    pub fn operators(&self) -> Operators {
        Operators {
            conjunction: self.conjunction,
            disjunction: self.disjunction,
            implication: self.implication,
        }
    }

    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }

    /// A copy whose outputs all use `d`.
    pub fn with_defuzzifier(&self, d: crate::Defuzzifier) -> Engine {
        let mut e = self.clone();
        for o in &mut e.outputs {
            o.defuzzifier = d;
        }
        e.compile();
        e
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
        for (i, &(o, t)) in rule.consequents.iter().enumerate() {
            if i > 0 {
                s.push_str(" and ");
            }
            let v = &self.outputs[o];
            s.push_str(&format!("{} is {}", v.name, v.terms[t].name));
        }
        if rule.weight != 1.0 {
            s.push_str(&format!(" with {:?}", rule.weight));
        }
        s
    }

    fn validate(&self) -> Result<(), EngineError> {
        let err = |m: String| Err(EngineError(m));
        if !crate::term::is_identifier(&self.name) {
            return err(format!("engine name `{}` is not an identifier", self.name));
        }
        let mut names = std::collections::HashSet::new();
        for (kind, name, min, max, terms) in self
            .inputs
            .iter()
            .map(|v| ("input", &v.name, v.min, v.max, &v.terms))
            .chain(
                self.outputs
                    .iter()
                    .map(|v| ("output", &v.name, v.min, v.max, &v.terms)),
            )
        {
            if !crate::term::is_identifier(name) {
                return err(format!(
                    "{kind} variable name `{name}` is not an identifier"
                ));
            }
            if !names.insert(name.as_str()) {
                return err(format!("variable `{name}` is defined twice"));
            }
            if !(min.is_finite() && max.is_finite() && min < max) {
                return err(format!(
                    "{kind} `{name}`: range {min} {max} must be finite with min < max"
                ));
            }
            let mut tn = std::collections::HashSet::new();
            for t in terms.iter() {
                t.validate()
                    .or_else(|m| err(format!("{kind} `{name}`: {m}")))?;
                if !tn.insert(t.name.as_str()) {
                    return err(format!(
                        "{kind} `{name}`: term `{}` is defined twice",
                        t.name
                    ));
                }
            }
        }
        for o in &self.outputs {
            if o.default.is_infinite() {
                return err(format!(
                    "output `{}`: default must be finite or nan",
                    o.name
                ));
            }
            // Only the exact centroid has no resolution.
            if o.defuzzifier.resolution() == 0
                && o.defuzzifier != crate::Defuzzifier::Centroid(crate::Integration::Exact)
            {
                return err(format!(
                    "output `{}`: resolution must be at least 1",
                    o.name
                ));
            }
        }
        for (i, r) in self.rules.iter().enumerate() {
            let mut bad = None;
            r.antecedent.visit(&mut |v, t| {
                if v >= self.inputs.len() || t >= self.inputs[v].terms.len() {
                    bad = Some(format!(
                        "rule {}: antecedent refers to input {v} term {t}, which does not exist",
                        i + 1
                    ));
                }
            });
            if let Some(m) = bad {
                return err(m);
            }
            for &(o, t) in &r.consequents {
                if o >= self.outputs.len() || t >= self.outputs[o].terms.len() {
                    return err(format!(
                        "rule {}: consequent refers to output {o} term {t}, which does not exist",
                        i + 1
                    ));
                }
            }
            if r.consequents.is_empty() {
                return err(format!("rule {}: no consequent", i + 1));
            }
            if !(0.0..=1.0).contains(&r.weight) {
                return err(format!(
                    "rule {}: weight {} must be in [0, 1]",
                    i + 1,
                    r.weight
                ));
            }
        }
        Ok(())
    }

    fn compile(&mut self) {
        let n_out = self.outputs.len();
        let mut c = Compiled::default();
        for v in &self.inputs {
            c.input_offset.push(c.input_terms);
            c.input_terms += v.terms.len();
        }
        let mut offset = 0;
        for o in &self.outputs {
            c.term_offset.push(offset);
            offset += o.terms.len();
            let polys: Option<Vec<_>> = o
                .terms
                .iter()
                .map(|t| t.polyline(o.min, o.max).map(trim_zeros))
                .collect();
            c.piecewise_linear.push(polys.is_some());
            let polys = polys.unwrap_or_default();
            let points: usize = polys.iter().map(|p| 2 * p.len()).sum();
            c.max_points = c.max_points.max(points);
            c.max_samples = c.max_samples.max(o.defuzzifier.resolution() as usize);
            c.polylines.push(polys);
        }
        c.total_terms = offset;
        // Conclusion signature of each output: the term each rule gives it.
        let signature = |o: usize| -> Vec<Vec<usize>> {
            self.rules
                .iter()
                .map(|r| {
                    r.consequents
                        .iter()
                        .filter(|&&(oo, _)| oo == o)
                        .map(|&(_, t)| t)
                        .collect()
                })
                .collect()
        };
        let sigs: Vec<_> = (0..n_out).map(signature).collect();
        for o in 0..n_out {
            let leader = (0..o)
                .find(|&p| {
                    c.leader[p] == p
                        && sigs[p] == sigs[o]
                        && same_definition(&self.outputs[p], &self.outputs[o])
                })
                .unwrap_or(o);
            c.leader.push(leader);
        }
        c.slots = self
            .rules
            .iter()
            .map(|r| {
                r.consequents
                    .iter()
                    .filter(|&&(o, _)| c.leader[o] == o)
                    .map(|&(o, t)| c.term_offset[o] + t)
                    .collect()
            })
            .collect();
        self.compiled = c;
    }

    /// Buffers sized for this engine.
    pub fn scratch(&self) -> Scratch {
        let c = &self.compiled;
        let mut d = DefuzzScratch::default();
        d.points.reserve(c.max_points);
        d.xs.reserve(c.max_points);
        let max_terms = self
            .outputs
            .iter()
            .map(|o| o.terms.len())
            .max()
            .unwrap_or(0);
        d.ranges.reserve(max_terms);
        d.cursors.reserve(max_terms);
        d.lines.reserve(max_terms);
        d.samples.reserve(c.max_samples);
        Scratch {
            alpha: vec![0.0; c.total_terms],
            mu: vec![0.0; c.input_terms],
            defuzz: d,
        }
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
        if outputs.len() != self.outputs.len() {
            return Err(self.arity(inputs.len(), outputs.len()));
        }
        self.activate(inputs, scratch)?;
        let c = &self.compiled;
        for (o, var) in self.outputs.iter().enumerate() {
            let leader = c.leader[o];
            if leader != o {
                outputs[o] = outputs[leader];
                continue;
            }
            let off = c.term_offset[o];
            let alpha = &scratch.alpha[off..off + var.terms.len()];
            let value = if alpha.iter().all(|&a| a <= 0.0) {
                f64::NAN
            } else {
                defuzzify(var.defuzzifier, &self.fuzzy(o, alpha), &mut scratch.defuzz)
            };
            let value = if value.is_nan() { var.default } else { value };
            outputs[o] = if var.lock_range && !value.is_nan() {
                value.clamp(var.min, var.max)
            } else {
                value
            };
        }
        Ok(())
    }

    fn arity(&self, inputs: usize, outputs: usize) -> crate::EvalError {
        crate::EvalError::Arity {
            inputs,
            outputs,
            expected_inputs: self.inputs.len(),
            expected_outputs: self.outputs.len(),
        }
    }

    /// Checks `inputs`, then fills `scratch.mu` (each input term's
    /// membership) and `scratch.alpha` (each output term's activation: the
    /// largest activation of the rules concluding it).
    fn activate(&self, inputs: &[f64], scratch: &mut Scratch) -> Result<(), crate::EvalError> {
        if inputs.len() != self.inputs.len() {
            return Err(self.arity(inputs.len(), self.outputs.len()));
        }
        if let Some(i) = inputs.iter().position(|x| x.is_nan()) {
            return Err(crate::EvalError::NotANumber {
                input: self.inputs[i].name.clone(),
            });
        }
        let c = &self.compiled;
        if scratch.alpha.len() != c.total_terms || scratch.mu.len() != c.input_terms {
            *scratch = self.scratch();
        }
        scratch.alpha.fill(0.0);
        for ((v, &x), &off) in self.inputs.iter().zip(inputs).zip(&c.input_offset) {
            for (t, mu) in v.terms.iter().zip(&mut scratch.mu[off..]) {
                *mu = t.membership(x);
            }
        }
        for (rule, slots) in self.rules.iter().zip(&c.slots) {
            let degree = rule.weight * self.degree(&rule.antecedent, &scratch.mu);
            if degree > 0.0 {
                for &s in slots {
                    let a = &mut scratch.alpha[s];
                    *a = a.max(degree);
                }
            }
        }
        Ok(())
    }

    /// The activated terms of output `o`.
    fn fuzzy<'a>(&'a self, o: usize, alpha: &'a [f64]) -> Fuzzy<'a> {
        let var = &self.outputs[o];
        let c = &self.compiled;
        Fuzzy {
            terms: &var.terms,
            polylines: &c.polylines[o],
            piecewise_linear: c.piecewise_linear[o],
            alpha,
            implication: self.implication,
            min: var.min,
            max: var.max,
        }
    }

    /// Allocating convenience around [`Engine::evaluate`].
    pub fn evaluate_vec(&self, inputs: &[f64]) -> Result<Vec<f64>, crate::EvalError> {
        let mut out = vec![0.0; self.outputs.len()];
        self.evaluate(inputs, &mut out, &mut self.scratch())?;
        Ok(out)
    }

    /// The degree of an antecedent, from the memberships `mu`.
    fn degree(&self, e: &Expr, mu_all: &[f64]) -> f64 {
        match *e {
            Expr::Is {
                input,
                term,
                negated,
            } => {
                let mu = mu_all[self.compiled.input_offset[input] + term];
                if negated {
                    1.0 - mu
                } else {
                    mu
                }
            }
            Expr::And(ref a, ref b) => self
                .conjunction
                .apply(self.degree(a, mu_all), self.degree(b, mu_all)),
            Expr::Or(ref a, ref b) => self
                .disjunction
                .apply(self.degree(a, mu_all), self.degree(b, mu_all)),
        }
    }
}

/// Drops the zero stretches at both ends of a polyline (keeping the knot
/// where it leaves zero): outside its knots a trimmed polyline counts as 0.
fn trim_zeros(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    while p.len() > 2 && p[p.len() - 1].1 == 0.0 && p[p.len() - 2].1 == 0.0 {
        p.pop();
    }
    let lead = p.iter().take_while(|k| k.1 == 0.0).count();
    if lead > 1 && lead < p.len() {
        p.drain(..lead - 1);
    }
    p
}

fn same_definition(a: &OutputVariable, b: &OutputVariable) -> bool {
    a.min == b.min
        && a.max == b.max
        && a.terms == b.terms
        && a.defuzzifier == b.defuzzifier
        && (a.default == b.default || (a.default.is_nan() && b.default.is_nan()))
        && a.lock_range == b.lock_range
}
