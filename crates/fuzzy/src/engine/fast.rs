//! The fast path for classic Mamdani engines (see the module docs of
//! [`super`]): with maximum aggregation, several rules concluding one term
//! are one rule with the largest activation, so the engine keeps one
//! activation per (output, term) and defuzzifies the envelope of the
//! activated terms.

use super::{Engine, Scratch};
use crate::defuzz::{defuzzify, samples_read, DefuzzScratch, Fuzzy, Overlaps, SampleTable};
use crate::rule::{Expr, Hedge, TNorm, Var};
use crate::variable::OutputVariable;

#[derive(Debug, Clone, Default)]
pub(super) struct Compiled {
    /// Offset of each output's terms in the activation buffer.
    pub term_offset: Vec<usize>,
    /// Offset of each input's terms in the membership buffer.
    pub input_offset: Vec<usize>,
    pub input_terms: usize,
    pub total_terms: usize,
    /// Per output, per term: polyline on the output range.
    pub polylines: Vec<Vec<Vec<(f64, f64)>>>,
    pub piecewise_linear: Vec<bool>,
    /// Per output, its term set's entry in `overlap_tables` (piecewise
    /// linear sets only).
    pub overlaps: Vec<Option<usize>>,
    pub overlap_tables: Vec<Overlaps>,
    /// Per output, its terms at the midpoints its defuzzifier samples, when
    /// it samples and the terms depend on `x` alone.
    pub tables: Vec<Option<SampleTable>>,
    /// Outputs whose conclusions and definitions are identical share a
    /// result: `leader[o]` is the output computed for `o`.
    pub leader: Vec<usize>,
    /// Per rule, its consequents restricted to leaders, as activation slots.
    pub slots: Vec<Vec<usize>>,
    /// Per rule whose antecedent is a left-to-right chain of `and`s (or
    /// one proposition): its propositions as (membership index, negated),
    /// folded in the same order as the tree.
    pub chains: Vec<Option<Vec<(usize, bool)>>>,
    max_points: usize,
    max_samples: usize,
}

impl Compiled {
    pub fn new(engine: &Engine) -> Compiled {
        let n_out = engine.outputs.len();
        let mut c = Compiled::default();
        for v in &engine.inputs {
            c.input_offset.push(c.input_terms);
            c.input_terms += v.terms.len();
        }
        let mut offset = 0;
        for o in &engine.outputs {
            c.term_offset.push(offset);
            offset += o.terms.len();
            let polys: Option<Vec<_>> = o
                .terms
                .iter()
                .map(|t| t.polyline(o.min, o.max).map(trim_zeros))
                .collect();
            c.piecewise_linear.push(polys.is_some());
            let polys = polys.unwrap_or_default();
            let shared = (0..c.polylines.len()).find(|&p| {
                let q = &engine.outputs[p];
                c.overlaps[p].is_some() && q.min == o.min && q.max == o.max && q.terms == o.terms
            });
            let table = match shared {
                Some(p) => c.overlaps[p],
                None if engine.paths.overlaps && c.piecewise_linear[c.polylines.len()] => {
                    Overlaps::new(&polys).map(|t| {
                        c.overlap_tables.push(t);
                        c.overlap_tables.len() - 1
                    })
                }
                None => None,
            };
            c.overlaps.push(table);
            let points: usize = polys.iter().map(|p| 2 * p.len()).sum();
            c.max_points = c.max_points.max(points);
            c.max_samples = c.max_samples.max(o.defuzzifier.resolution() as usize);
            c.polylines.push(polys);
        }
        c.total_terms = offset;
        c.tables = (0..n_out)
            .map(|o| {
                let v = &engine.outputs[o];
                (engine.paths.tables && engine.samples(o, c.piecewise_linear[o]))
                    .then(|| SampleTable::new(&v.terms, v.min, v.max, samples_read(v.defuzzifier)))
                    .flatten()
            })
            .collect();
        if engine.general.is_some() {
            c.max_samples = c.max_samples.max(crate::EXACT_FALLBACK_RESOLUTION as usize);
            c.leader = (0..n_out).collect();
            return c;
        }
        let rules = engine.rules();
        // Conclusion signature of each output: the term each rule gives it.
        let signature = |o: usize| -> Vec<Vec<usize>> {
            rules
                .iter()
                .map(|r| {
                    r.consequents
                        .iter()
                        .filter(|c| c.output == o)
                        .map(|c| c.term)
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
                        && same_definition(&engine.outputs[p], &engine.outputs[o])
                })
                .unwrap_or(o);
            c.leader.push(leader);
        }
        c.chains = rules
            .iter()
            .map(|r| {
                let mut chain = Vec::new();
                left_chain(&r.antecedent, &c.input_offset, &mut chain).then_some(chain)
            })
            .collect();
        c.slots = rules
            .iter()
            .map(|r| {
                r.consequents
                    .iter()
                    .filter(|k| c.leader[k.output] == k.output)
                    .map(|k| c.term_offset[k.output] + k.term)
                    .collect()
            })
            .collect();
        c
    }

    pub fn defuzz_scratch(&self, engine: &Engine) -> DefuzzScratch {
        let mut d = DefuzzScratch::default();
        self.reserve_defuzz(engine, &mut d);
        d
    }

    /// Grows `d` to at least this engine's needs.
    pub fn reserve_defuzz(&self, engine: &Engine, d: &mut DefuzzScratch) {
        d.points.reserve(self.max_points);
        d.xs.reserve(self.max_points);
        let max_terms = engine
            .outputs
            .iter()
            .map(|o| o.terms.len())
            .max()
            .unwrap_or(0);
        d.ranges.reserve(max_terms);
        d.cursors.reserve(max_terms);
        d.lines.reserve(max_terms);
        d.samples.reserve(self.max_samples);
    }
}

impl Engine {
    pub(super) fn evaluate_fast(&self, inputs: &[f64], outputs: &mut [f64], scratch: &mut Scratch) {
        self.activate(inputs, scratch);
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
            outputs[o] = finish(var, value);
        }
    }

    /// Fills `scratch.mu` (each input term's membership) and
    /// `scratch.alpha` (each output term's activation: the largest
    /// activation of the rules concluding it).
    pub(super) fn activate(&self, inputs: &[f64], scratch: &mut Scratch) {
        let c = &self.compiled;
        scratch.alpha[..c.total_terms].fill(0.0);
        for ((v, &x), &off) in self.inputs.iter().zip(inputs).zip(&c.input_offset) {
            for (t, mu) in v.terms.iter().zip(&mut scratch.mu[off..]) {
                *mu = t.membership(x);
            }
        }
        let tol = self.tolerance;
        let conjunction = self.blocks[0].conjunction.unwrap_or_default();
        for ((rule, slots), chain) in self.rules().iter().zip(&c.slots).zip(&c.chains) {
            let degree = match chain {
                Some(chain) => {
                    let mu = |&(i, negated): &(usize, bool)| {
                        let m = scratch.mu[i];
                        if negated {
                            1.0 - m
                        } else {
                            m
                        }
                    };
                    let mut d = mu(&chain[0]);
                    // Every t-norm is 0 when one side is.
                    for p in &chain[1..] {
                        if d == 0.0 {
                            break;
                        }
                        d = conjunction.apply(d, mu(p));
                    }
                    d
                }
                None => self.degree(&rule.antecedent, &scratch.mu),
            };
            let degree = rule.weight * degree;
            if degree > 0.0 && degree >= tol {
                // No activation is NaN (`degree > 0` holds, and the slots
                // start at 0), so this is `max`, without its NaN check.
                for &s in slots {
                    let a = &mut scratch.alpha[s];
                    if degree > *a {
                        *a = degree;
                    }
                }
            }
        }
    }

    /// The activated terms of output `o`.
    pub(super) fn fuzzy<'a>(&'a self, o: usize, alpha: &'a [f64]) -> Fuzzy<'a> {
        let var = &self.outputs[o];
        let c = &self.compiled;
        Fuzzy {
            terms: &var.terms,
            polylines: &c.polylines[o],
            piecewise_linear: c.piecewise_linear[o],
            alpha,
            implication: self.blocks[0].implication.unwrap_or(TNorm::Minimum),
            min: var.min,
            max: var.max,
            overlaps: c.overlaps[o].map(|t| &c.overlap_tables[t]),
            table: c.tables[o].as_ref(),
            closed_form: self.paths.closed_form,
        }
    }

    /// The degree of an antecedent of the fast path, from the memberships
    /// `mu`.
    pub(super) fn degree(&self, e: &Expr, mu_all: &[f64]) -> f64 {
        let block = &self.blocks[0];
        match e {
            Expr::Is {
                var: Var::Input(input),
                term: Some(term),
                hedges,
            } => {
                let mu = mu_all[self.compiled.input_offset[*input] + term];
                if hedges.first() == Some(&Hedge::Not) {
                    1.0 - mu
                } else {
                    mu
                }
            }
            Expr::Is { .. } => 0.0,
            Expr::And(a, b) => block
                .conjunction
                .unwrap_or_default()
                .apply(self.degree(a, mu_all), self.degree(b, mu_all)),
            Expr::Or(a, b) => block
                .disjunction
                .unwrap_or_default()
                .apply(self.degree(a, mu_all), self.degree(b, mu_all)),
        }
    }
}

/// Whether `e` is `((p1 and p2) and p3) ...` over inputs with at most
/// `not`; if so its propositions are appended to `out`.
fn left_chain(e: &Expr, input_offset: &[usize], out: &mut Vec<(usize, bool)>) -> bool {
    match e {
        Expr::Is {
            var: Var::Input(i),
            term: Some(t),
            hedges,
        } if matches!(hedges.as_slice(), [] | [Hedge::Not]) => {
            out.push((input_offset[*i] + t, !hedges.is_empty()));
            true
        }
        Expr::And(a, b) if matches!(**b, Expr::Is { .. }) => {
            left_chain(a, input_offset, out) && left_chain(b, input_offset, out)
        }
        _ => false,
    }
}

/// The default for an output no rule fired, then the range lock.
pub(super) fn finish(var: &OutputVariable, value: f64) -> f64 {
    let value = if value.is_nan() { var.default } else { value };
    if var.lock_range && !value.is_nan() {
        value.clamp(var.min, var.max)
    } else {
        value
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
