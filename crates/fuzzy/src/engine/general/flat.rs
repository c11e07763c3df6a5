//! The general path for weighted engines (Takagi-Sugeno and Tsukamoto)
//! whose rules fold cached input propositions with one connective.
//!
//! When every output is enabled and weighted, every enabled block
//! activates by `General`, every rule's antecedent is a chain such as
//! `a and b and c` over propositions on inputs (see [`super::program`]),
//! and no conclusion has a hedge, an evaluation is three flat loops: the
//! propositions, the rules (each one's degree grouped into its
//! conclusions' terms), and one weighted average per output. When no
//! term is concluded twice (the usual Takagi-Sugeno table), each
//! conclusion has a fixed place that its rule overwrites every time, so
//! nothing is grouped or cleared, and `Constant` and `Linear` values are
//! read inline. The steps and their order are those of
//! [`Plan::evaluate`](super::Plan), so the results are the same to the
//! bit.

use super::groups::Groups;
use super::{average, clean, program::Programs, set_inputs, settle, OutPlan, State};
use crate::engine::Engine;
use crate::rule::{Activation, SNorm, TNorm};
use crate::term::Shape;

#[derive(Debug, Clone)]
pub(super) struct Flat {
    /// Per output: (tsukamoto, sum, aggregation).
    outputs: Vec<(bool, bool, SNorm)>,
    /// When no term is concluded twice: a fixed place per conclusion.
    unique: Option<Unique>,
    /// The enabled blocks: conjunction, disjunction, and their enabled
    /// rules `rules[start..end]`.
    blocks: Vec<(TNorm, SNorm, u32, u32)>,
    rules: Vec<Rule>,
    /// The rules' propositions (slots in `State::props`), one run each.
    slots: Vec<u32>,
    /// The rules' conclusions, one run each: (output, term, group slot).
    conclusions: Vec<(u32, u32, u32)>,
    /// Per slot (every output's terms in turn), how its value is read.
    values: Vec<Value>,
    /// The coefficients of the `Linear` values, one run each.
    coefficients: Vec<f64>,
}

/// The places of an engine whose terms are each concluded once at most.
#[derive(Debug, Clone)]
struct Unique {
    /// Per output, its places `start..end`: its conclusions in rule order,
    /// which is the order their terms are first activated in.
    outputs: Vec<(u32, u32)>,
    /// Per place, its term and the term's slot.
    terms: Vec<(u32, u32)>,
    /// Per conclusion, its place.
    place_of: Vec<u32>,
}

/// How a term's value is read (at a degree, for a weighted average):
/// `Constant` and `Linear` inline, in the same operations as
/// `Term::membership_in`, any other through the term.
#[derive(Debug, Clone, Copy)]
enum Value {
    /// The term's height times its value.
    Constant {
        value: f64,
        height: f64,
    },
    /// The term's height times `coefficients[start..start + n]` by the
    /// first `n` inputs, plus `constant`.
    Linear {
        start: u32,
        n: u32,
        constant: f64,
        height: f64,
    },
    Term,
}

/// The flat path's share of a [`State`]: per place of [`Unique`], the
/// degree and whether its rule triggered.
#[derive(Debug, Clone, Default)]
pub(super) struct Places {
    degree: Vec<f64>,
    on: Vec<bool>,
}

#[derive(Debug, Clone, Copy)]
struct Rule {
    weight: f64,
    and: bool,
    slots: (u32, u32),
    conclusions: (u32, u32),
}

impl Flat {
    /// The flat form of an engine, if it has one.
    pub fn new(engine: &Engine, outputs: &[OutPlan], programs: &Programs) -> Option<Flat> {
        if !engine.outputs.iter().all(|v| v.enabled) {
            return None;
        }
        let mut flat = Flat {
            outputs: Vec::new(),
            unique: None,
            blocks: Vec::new(),
            rules: Vec::new(),
            slots: Vec::new(),
            conclusions: Vec::new(),
            values: Vec::new(),
            coefficients: Vec::new(),
        };
        for (v, p) in engine.outputs.iter().zip(outputs) {
            let OutPlan::Weighted { tsukamoto, sum } = *p else {
                return None;
            };
            let agg = v.aggregation.unwrap_or(SNorm::UnboundedSum);
            flat.outputs.push((tsukamoto, sum, agg));
            for term in &v.terms {
                let value = match &term.shape {
                    _ if tsukamoto => Value::Term,
                    &Shape::Constant { value } => Value::Constant {
                        value,
                        height: term.height,
                    },
                    Shape::Linear { coefficients } => {
                        let ni = engine.inputs.len();
                        let n = ni.min(coefficients.len());
                        let start = flat.coefficients.len() as u32;
                        flat.coefficients.extend_from_slice(&coefficients[..n]);
                        Value::Linear {
                            start,
                            n: n as u32,
                            constant: if coefficients.len() > ni {
                                coefficients[coefficients.len() - 1]
                            } else {
                                0.0
                            },
                            height: term.height,
                        }
                    }
                    _ => Value::Term,
                };
                flat.values.push(value);
            }
        }
        for (b, block) in engine.blocks.iter().enumerate() {
            if !block.enabled {
                continue;
            }
            if !matches!(block.activation, Activation::General) {
                return None;
            }
            let first = flat.rules.len() as u32;
            for code in programs.block(b).iter().filter(|c| c.enabled) {
                let (and, slots) = programs.chain_of(code)?;
                let start = flat.slots.len() as u32;
                flat.slots.extend_from_slice(slots);
                let from = flat.conclusions.len() as u32;
                for c in programs.conseqs(code) {
                    if !c.hedges.is_empty() {
                        return None;
                    }
                    flat.conclusions
                        .push((c.output as u32, c.term as u32, c.slot as u32));
                }
                flat.rules.push(Rule {
                    weight: code.weight,
                    and,
                    slots: (start, flat.slots.len() as u32),
                    conclusions: (from, flat.conclusions.len() as u32),
                });
            }
            flat.blocks.push((
                block.conjunction.unwrap_or_default(),
                block.disjunction.unwrap_or_default(),
                first,
                flat.rules.len() as u32,
            ));
        }
        flat.unique = flat.unique();
        Some(flat)
    }

    /// The places of the conclusions, if no term is concluded twice.
    fn unique(&self) -> Option<Unique> {
        let mut seen = std::collections::HashSet::new();
        if !self
            .conclusions
            .iter()
            .all(|&(_, _, slot)| seen.insert(slot))
        {
            return None;
        }
        let mut u = Unique {
            outputs: Vec::new(),
            terms: Vec::new(),
            place_of: vec![0; self.conclusions.len()],
        };
        for o in 0..self.outputs.len() as u32 {
            let start = u.terms.len() as u32;
            for (k, &(of, t, slot)) in self.conclusions.iter().enumerate() {
                if of == o {
                    u.place_of[k] = u.terms.len() as u32;
                    u.terms.push((t, slot));
                }
            }
            u.outputs.push((start, u.terms.len() as u32));
        }
        Some(u)
    }

    /// A fresh share of a [`State`] for this engine.
    pub fn places(&self) -> Places {
        let n = self.unique.as_ref().map_or(0, |u| u.terms.len());
        Places {
            degree: vec![0.0; n],
            on: vec![false; n],
        }
    }

    /// Whether `p` was made by [`Flat::places`] for this engine.
    pub fn fits(&self, p: &Places) -> bool {
        let n = self.unique.as_ref().map_or(0, |u| u.terms.len());
        p.degree.len() == n && p.on.len() == n
    }

    pub fn evaluate(
        &self,
        engine: &Engine,
        programs: &Programs,
        inputs: &[f64],
        outputs: &mut [f64],
        st: &mut State,
    ) {
        let ni = inputs.len();
        set_inputs(engine, inputs, &mut st.values);
        programs.fill(engine, &st.values, &mut st.props);
        if let Some(u) = &self.unique {
            self.run_unique(u, engine.tolerance, &st.props, &mut st.places);
            let values = &mut st.values;
            let (degree, on) = (&st.places.degree, &st.places.on);
            for (o, (var, &(tsukamoto, sum, _))) in
                engine.outputs.iter().zip(&self.outputs).enumerate()
            {
                let terms = &var.terms;
                let (start, end) = (u.outputs[o].0 as usize, u.outputs[o].1 as usize);
                let pairs = u.terms[start..end]
                    .iter()
                    .zip(&degree[start..end])
                    .zip(&on[start..end])
                    .filter(|(_, &on)| on)
                    .map(|((&(t, slot), &d), _)| {
                        let z =
                            self.value(slot as usize, terms, t as usize, d, tsukamoto, ni, values);
                        (d, z)
                    });
                let value = average(pairs, sum);
                outputs[o] = settle(var, value, &mut values[ni + o]);
            }
            return;
        }
        self.run(engine.tolerance, &st.props, &mut st.groups);
        let (values, groups) = (&mut st.values, &st.groups);
        for (o, (var, &(tsukamoto, sum, _))) in engine.outputs.iter().zip(&self.outputs).enumerate()
        {
            // As `super::weighted`, with the values read inline.
            let first = groups.first(o);
            let pairs = groups.of(o).map(|(t, d)| {
                (
                    d,
                    self.value(first + t, &var.terms, t, d, tsukamoto, ni, values),
                )
            });
            let value = average(pairs, sum);
            outputs[o] = settle(var, value, &mut values[ni + o]);
        }
    }

    /// The value of `terms[t]`, whose slot is `slot`, at degree `d` for
    /// a weighted average: as `Term::membership_in` (the height times the
    /// shape's value), or its inverse for Tsukamoto.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn value(
        &self,
        slot: usize,
        terms: &[crate::term::Term],
        t: usize,
        d: f64,
        tsukamoto: bool,
        ni: usize,
        values: &[f64],
    ) -> f64 {
        match self.values[slot] {
            Value::Constant { value, height } => height * value,
            Value::Linear {
                start,
                n,
                constant,
                height,
            } => {
                let c = &self.coefficients[start as usize..(start + n) as usize];
                let mut y = 0.0;
                for (c, x) in c.iter().zip(&values[..ni]) {
                    y += c * x;
                }
                height * (y + constant)
            }
            Value::Term if tsukamoto => terms[t].shape.tsukamoto(d, terms[t].height),
            Value::Term => terms[t].membership_in(d, &values[..ni], values),
        }
    }

    /// The degree of a rule's antecedent (before its weight).
    #[inline(always)]
    fn degree(&self, rule: &Rule, conj: TNorm, disj: SNorm, props: &[f64]) -> f64 {
        let slots = &self.slots[rule.slots.0 as usize..rule.slots.1 as usize];
        let Some((&first, rest)) = slots.split_first() else {
            return f64::NAN;
        };
        let mut d = props[first as usize];
        for &k in rest {
            let y = props[k as usize];
            d = if rule.and {
                conj.apply(d, y)
            } else {
                disj.apply(d, y)
            };
        }
        d
    }

    /// Sets every conclusion's place: its rule's degree, and whether the
    /// rule triggered. Each place belongs to one conclusion, so every
    /// place is written (no clearing), and no aggregation applies.
    #[inline]
    fn run_unique(&self, u: &Unique, tolerance: f64, props: &[f64], places: &mut Places) {
        for &(conj, disj, start, end) in &self.blocks {
            for rule in &self.rules[start as usize..end as usize] {
                let d = rule.weight * self.degree(rule, conj, disj, props);
                // Triggered unless below the tolerance (NaN is triggered, as 0).
                let on = d >= tolerance || d.is_nan();
                let d = clean(d);
                let (from, to) = rule.conclusions;
                for &p in &u.place_of[from as usize..to as usize] {
                    places.degree[p as usize] = d;
                    places.on[p as usize] = on;
                }
            }
        }
    }

    /// Groups every triggered rule's degree into its conclusions.
    #[inline]
    fn run(&self, tolerance: f64, props: &[f64], groups: &mut Groups) {
        groups.clear();
        for &(conj, disj, start, end) in &self.blocks {
            for rule in &self.rules[start as usize..end as usize] {
                let d = rule.weight * self.degree(rule, conj, disj, props);
                if d < tolerance {
                    continue;
                }
                let d = clean(d);
                let (from, to) = rule.conclusions;
                for &(o, t, slot) in &self.conclusions[from as usize..to as usize] {
                    let agg = self.outputs[o as usize].2;
                    groups.add(o as usize, t as usize, slot as usize, d, agg);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::engine::Engine;

    /// Takagi-Sugeno and Tsukamoto engines the flat path takes: terms
    /// concluded once (places) and twice (groups), `and`/`or` chains,
    /// weights, a weighted sum, input range locks, and an output default.
    const ENGINES: [&str; 3] = [
        "Engine: unique
InputVariable: a
  range: 0.000 1.000
  lock-range: true
  term: low Triangle -0.500 0.000 0.600
  term: high Gaussian 1.000 0.300
InputVariable: b
  range: -1.000 1.000
  term: neg Ramp 0.500 -1.000
  term: pos PiShape -0.200 0.300 0.400 1.000
OutputVariable: y
  range: -5.000 5.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: 0.250
  term: l1 Linear 2.000 -1.000 0.500
  term: c1 Constant 0.300
  term: l2 Linear -1.000 3.000
OutputVariable: z
  range: -5.000 5.000
  defuzzifier: WeightedSum
  term: c2 Constant -1.500
  term: c3 Constant 2.500
RuleBlock:
  conjunction: AlgebraicProduct
  disjunction: Maximum
  activation: General
  rule: if a is low and b is neg then y is l1 and z is c2
  rule: if a is high or b is pos then y is c1 with 0.7
  rule: if a is high and b is neg and a is low then y is l2 and z is c3
",
        "Engine: grouped
InputVariable: a
  range: 0.000 1.000
  term: low Triangle 0.000 0.000 0.600
  term: high Triangle 0.400 1.000 1.000
OutputVariable: y
  range: 0.000 1.000
  aggregation: AlgebraicSum
  defuzzifier: WeightedAverage TakagiSugeno
  term: c1 Constant 0.200
  term: c2 Constant 0.800
RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  activation: General
  rule: if a is low then y is c1
  rule: if a is high then y is c2
  rule: if a is low or a is high then y is c1 with 0.5
",
        "Engine: tsukamoto
InputVariable: a
  range: 0.000 1.000
  term: low Ramp 1.000 0.000
  term: high Ramp 0.000 1.000
OutputVariable: y
  range: 0.000 10.000
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  term: small Ramp 10.000 0.000
  term: large SShape 0.000 10.000
RuleBlock:
  activation: General
  rule: if a is low then y is small
  rule: if a is high then y is large
",
    ];

    fn engines() -> Vec<Engine> {
        ENGINES
            .iter()
            .map(|text| crate::fll::from_fll(text).expect("a valid engine"))
            .collect()
    }

    /// The flat path gives the general path's results to the bit, at
    /// tolerance 0 and above it.
    #[test]
    fn the_flat_path_is_the_general_path() {
        for engine in engines() {
            for tolerance in [0.0, 1e-6, 0.3] {
                let engine = engine.with_activation_tolerance(tolerance).unwrap();
                let plan = engine.general.as_ref().expect("a general plan");
                assert!(plan.flat.is_some(), "{} takes the flat path", engine.name);
                let mut general = plan.clone();
                general.flat = None;
                let (mut a, mut b) = (engine.scratch(), engine.scratch());
                let n = engine.outputs.len();
                let (mut ya, mut yb) = (vec![0.0; n], vec![0.0; n]);
                let mut state = 7u64;
                for _ in 0..2000 {
                    let x: Vec<f64> = engine
                        .inputs
                        .iter()
                        .map(|v| {
                            state = state
                                .wrapping_mul(6364136223846793005)
                                .wrapping_add(1442695040888963407);
                            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                            v.min - 0.2 + (v.max - v.min + 0.4) * u
                        })
                        .collect();
                    plan.evaluate(&engine, &x, &mut ya, &mut a);
                    general.evaluate(&engine, &x, &mut yb, &mut b);
                    for (p, q) in ya.iter().zip(&yb) {
                        assert_eq!(p.to_bits(), q.to_bits(), "{}: {x:?}", engine.name);
                    }
                }
            }
        }
    }

    /// Which engines take which form.
    #[test]
    fn places_only_when_no_term_is_concluded_twice() {
        let e = engines();
        let unique = |e: &Engine| {
            let flat = e.general.as_ref().unwrap().flat.as_ref().unwrap();
            flat.unique.is_some()
        };
        assert!(unique(&e[0]));
        assert!(!unique(&e[1]));
        assert!(unique(&e[2]));
    }
}
