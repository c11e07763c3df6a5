//! Why an engine gives its outputs: the membership of every input term,
//! the activation of every rule, and per output the activation of each
//! term, the aggregated set and the value. The value is computed by
//! [`Engine::evaluate`] itself, so an explanation cannot disagree with it.

use super::Engine;
use crate::defuzz::aggregated_polyline;
use crate::rule::{Expr, Hedge, Var};

/// The explanation of one evaluation (see [`Engine::explain`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// Per input variable, the membership degree of each of its terms.
    pub memberships: Vec<Vec<f64>>,
    /// Per rule, in the engine's order.
    pub rules: Vec<RuleActivation>,
    /// Per output variable.
    pub outputs: Vec<OutputExplanation>,
}

/// How strongly one rule fired.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleActivation {
    /// The rule's weight times its antecedent's degree (conjunction and
    /// disjunction applied); 0 when it did not fire.
    pub activation: f64,
    /// Each `input is [not] term` of the antecedent, in reading order.
    pub propositions: Vec<Proposition>,
}

/// One `input is [not] term` of an antecedent and its degree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proposition {
    pub input: usize,
    pub term: usize,
    pub negated: bool,
    /// The term's membership at the input (`1 - membership` when negated).
    pub degree: f64,
}

/// One output's fuzzy result.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputExplanation {
    /// Per term of the output, its activation: the largest activation of
    /// the rules that conclude it (0: not activated).
    pub term_activations: Vec<f64>,
    /// The aggregated set, the upper envelope of the activated terms, as
    /// `(x, membership)` breakpoints; `None` for sets that are not piecewise
    /// linear; empty when no rule fired.
    pub aggregated: Option<Vec<(f64, f64)>>,
    /// The value, as [`Engine::evaluate`] gives it (the default when no
    /// rule fired).
    pub value: f64,
}

fn propositions(engine: &Engine, e: &Expr, mu: &[f64], out: &mut Vec<Proposition>) {
    match *e {
        Expr::Is {
            var: Var::Input(input),
            term: Some(term),
            ref hedges,
        } => out.push(Proposition {
            input,
            term,
            negated: hedges.first() == Some(&Hedge::Not),
            degree: engine.degree(e, mu),
        }),
        Expr::Is { .. } => {}
        Expr::And(ref a, ref b) | Expr::Or(ref a, ref b) => {
            propositions(engine, a, mu, out);
            propositions(engine, b, mu, out);
        }
    }
}

impl Engine {
    /// Explains the evaluation of `inputs` (see [`Explanation`]).
    ///
    /// Explanations cover engines of the fast path ([`Engine::is_fast`]);
    /// others give [`crate::EvalError::NotExplained`].
    pub fn explain(&self, inputs: &[f64]) -> Result<Explanation, crate::EvalError> {
        if !self.is_fast() {
            return Err(crate::EvalError::NotExplained);
        }
        let mut scratch = self.scratch();
        let mut values = vec![0.0; self.outputs.len()];
        // Leaves the memberships and term activations in `scratch`.
        self.evaluate(inputs, &mut values, &mut scratch)?;
        let c = &self.compiled;
        let memberships = self
            .inputs
            .iter()
            .zip(&c.input_offset)
            .map(|(v, &off)| scratch.mu[off..off + v.terms.len()].to_vec())
            .collect();
        let rules = self
            .rules()
            .iter()
            .map(|rule| {
                let mut props = Vec::new();
                propositions(self, &rule.antecedent, &scratch.mu, &mut props);
                RuleActivation {
                    activation: rule.weight * self.degree(&rule.antecedent, &scratch.mu),
                    propositions: props,
                }
            })
            .collect();
        let outputs = self
            .outputs
            .iter()
            .enumerate()
            .map(|(o, var)| {
                // An output computed with another's (same definition, same
                // rules) has that one's activations.
                let off = c.term_offset[c.leader[o]];
                let alpha = scratch.alpha[off..off + var.terms.len()].to_vec();
                let aggregated = c.piecewise_linear[o]
                    .then(|| aggregated_polyline(&self.fuzzy(o, &alpha), &mut scratch.defuzz));
                OutputExplanation {
                    term_activations: alpha,
                    aggregated,
                    value: values[o],
                }
            })
            .collect();
        Ok(Explanation {
            memberships,
            rules,
            outputs,
        })
    }
}
