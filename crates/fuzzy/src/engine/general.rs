//! The general path: fuzzylite's processing order, step by step (see the
//! module docs of [`super`]), for engines the fast path does not cover.

mod flat;
mod groups;
mod program;

use groups::Groups;

use super::{validate, Engine, Scratch};
use crate::defuzz::{defuzzify, from_samples, sampled, samples_read, Fuzzy, Weighted};
use crate::rule::{Activation, Hedge, RuleBlock, SNorm, TNorm, Var};
use crate::term::Term;
use crate::Defuzzifier;

/// How each output is defuzzified.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    outputs: Vec<OutPlan>,
    /// The engine's flat form, if it has one (see [`flat`]).
    flat: Option<flat::Flat>,
    programs: program::Programs,
    /// The engine's inputs and outputs, and each output's terms: the
    /// sizes of a [`State`] for it.
    values: usize,
    /// Each output's first term's slot in [`Groups`], then the number of
    /// slots.
    slots: Vec<usize>,
}

#[derive(Debug, Clone, Copy)]
enum OutPlan {
    /// Maximum aggregation with one minimum or product implication: the
    /// largest degree per term says it all, as on the fast path.
    Alpha(TNorm),
    /// Any other integral case: the aggregated set, sampled.
    Sampled,
    /// A weighted defuzzifier; `tsukamoto` reads each term's inverse.
    Weighted { tsukamoto: bool, sum: bool },
}

/// One activated term of an output.
#[derive(Debug, Clone, Copy)]
struct Activated {
    term: usize,
    degree: f64,
    implication: Option<TNorm>,
}

/// The general path's share of a [`Scratch`].
#[derive(Debug, Clone, Default)]
pub(super) struct State {
    /// Inputs, then outputs (their last values).
    values: Vec<f64>,
    /// Per output, its activated terms in trigger order.
    activated: Vec<Vec<Activated>>,
    degrees: Vec<f64>,
    order: Vec<(f64, usize)>,
    /// Per weighted output, its activated terms grouped as they trigger.
    /// Weighted outputs keep nothing in `activated`.
    groups: Groups,
    /// The flat path's places (see [`flat`]).
    places: flat::Places,
    /// The cached input propositions (see [`program`]).
    props: Vec<f64>,
    stack: Vec<f64>,
}

impl Plan {
    pub fn new(engine: &Engine) -> Plan {
        let outputs: Vec<OutPlan> = engine
            .outputs
            .iter()
            .enumerate()
            .map(|(o, v)| match v.defuzzifier {
                Defuzzifier::WeightedAverage(w) | Defuzzifier::WeightedSum(w) => {
                    let tsukamoto = match w {
                        Weighted::Tsukamoto => true,
                        Weighted::TakagiSugeno => false,
                        Weighted::Automatic => validate::concluded_terms(engine, o)
                            .first()
                            .is_some_and(|&t| {
                                validate::weighted_kind(&v.terms[t].shape) == "Tsukamoto"
                            }),
                    };
                    let sum = matches!(v.defuzzifier, Defuzzifier::WeightedSum(_));
                    OutPlan::Weighted { tsukamoto, sum }
                }
                _ => {
                    let mut imps = engine.implications_of(o);
                    let first = imps.next().flatten();
                    let single = imps.all(|i| i == first);
                    let context_free = v.terms.iter().all(|t| !t.shape.reads_variables());
                    match first {
                        Some(imp @ (TNorm::Minimum | TNorm::AlgebraicProduct))
                            if single && context_free && v.aggregation == Some(SNorm::Maximum) =>
                        {
                            OutPlan::Alpha(imp)
                        }
                        _ => OutPlan::Sampled,
                    }
                }
            })
            .collect();
        let weighted: Vec<bool> = outputs
            .iter()
            .map(|p| matches!(p, OutPlan::Weighted { .. }))
            .collect();
        let slots: Vec<usize> = std::iter::once(0)
            .chain(engine.outputs.iter().scan(0, |n, v| {
                *n += v.terms.len();
                Some(*n)
            }))
            .collect();
        let programs = program::Programs::new(engine, &weighted, &slots);
        Plan {
            flat: engine
                .paths
                .flat
                .then(|| flat::Flat::new(engine, &outputs, &programs))
                .flatten(),
            programs,
            outputs,
            values: engine.inputs.len() + engine.outputs.len(),
            slots,
        }
    }

    /// Whether output `o` is defuzzified by sampling its aggregated set.
    pub fn samples(&self, engine: &Engine, o: usize, piecewise_linear: bool) -> bool {
        match self.outputs[o] {
            OutPlan::Alpha(_) => samples(engine.outputs[o].defuzzifier, piecewise_linear),
            OutPlan::Sampled => true,
            OutPlan::Weighted { .. } => false,
        }
    }

    pub fn state(&self, engine: &Engine) -> State {
        let conclusions = |o: usize| {
            engine
                .blocks
                .iter()
                .flat_map(|b| &b.rules)
                .flat_map(|r| &r.consequents)
                .filter(|c| c.output == o)
                .count()
        };
        let most_rules = engine.blocks.iter().map(|b| b.rules.len()).max();
        State {
            values: vec![f64::NAN; engine.inputs.len() + engine.outputs.len()],
            activated: (0..engine.outputs.len())
                .map(|o| Vec::with_capacity(conclusions(o)))
                .collect(),
            degrees: Vec::with_capacity(most_rules.unwrap_or(0)),
            order: Vec::with_capacity(most_rules.unwrap_or(0)),
            groups: Groups::new(&self.slots),
            places: self
                .flat
                .as_ref()
                .map(flat::Flat::places)
                .unwrap_or_default(),
            props: vec![0.0; self.programs.props()],
            stack: Vec::with_capacity(self.programs.depth),
        }
    }

    /// Whether `s` was made for this plan's engine (a scratch from another
    /// engine is replaced, not indexed out of bounds).
    pub fn fits(&self, s: &State) -> bool {
        s.activated.len() == self.outputs.len()
            && s.values.len() == self.values
            && s.props.len() == self.programs.props()
            && s.groups.fits(&self.slots)
            && self.flat.as_ref().is_none_or(|f| f.fits(&s.places))
    }

    pub fn evaluate(&self, engine: &Engine, inputs: &[f64], outputs: &mut [f64], s: &mut Scratch) {
        if let Some(flat) = &self.flat {
            return flat.evaluate(engine, &self.programs, inputs, outputs, &mut s.general);
        }
        let ni = engine.inputs.len();
        {
            let st = &mut s.general;
            set_inputs(engine, inputs, &mut st.values);
            for a in &mut st.activated {
                a.clear();
            }
            st.groups.clear();
            self.programs.fill(engine, &st.values, &mut st.props);
            for (b, block) in engine.blocks.iter().enumerate().filter(|(_, b)| b.enabled) {
                engine.run_block(self, b, block, st);
            }
        }
        for (o, var) in engine.outputs.iter().enumerate() {
            if !var.enabled {
                outputs[o] = s.general.values[ni + o];
                continue;
            }
            let value = self.defuzzify(engine, o, s);
            outputs[o] = settle(var, value, &mut s.general.values[ni + o]);
        }
    }

    fn defuzzify(&self, engine: &Engine, o: usize, s: &mut Scratch) -> f64 {
        let var = &engine.outputs[o];
        let ni = engine.inputs.len();
        let st = &mut s.general;
        let acts = &st.activated[o];
        match self.outputs[o] {
            OutPlan::Alpha(implication) => {
                let off = engine.compiled.term_offset[o];
                let alpha = &mut s.alpha[off..off + var.terms.len()];
                alpha.fill(0.0);
                for a in acts {
                    alpha[a.term] = alpha[a.term].max(a.degree);
                }
                if alpha.iter().all(|&a| a <= 0.0) {
                    return f64::NAN;
                }
                let fuzzy = Fuzzy {
                    terms: &var.terms,
                    polylines: &engine.compiled.polylines[o],
                    piecewise_linear: engine.compiled.piecewise_linear[o],
                    alpha,
                    implication,
                    min: var.min,
                    max: var.max,
                    overlaps: engine.compiled.overlaps[o]
                        .map(|t| &engine.compiled.overlap_tables[t]),
                    table: engine.compiled.tables[o].as_ref(),
                    closed_form: engine.paths.closed_form,
                };
                defuzzify(var.defuzzifier, &fuzzy, &mut s.defuzz)
            }
            OutPlan::Sampled => {
                let (values, terms) = (&st.values, &var.terms);
                let agg = var.aggregation.unwrap_or(SNorm::Maximum);
                let table = engine.compiled.tables[o].as_ref();
                if let Some(t) = table.filter(|t| t.resolution() == samples_read(var.defuzzifier)) {
                    let ys = &mut s.defuzz.samples;
                    ys.clear();
                    ys.resize(t.resolution() as usize, 0.0);
                    for a in acts {
                        let imp = a.implication.unwrap_or_default();
                        t.accumulate(a.term, a.degree, imp, agg, ys);
                    }
                    return from_samples(var.defuzzifier, t, var.min, var.max, &s.defuzz);
                }
                let mu = |x: f64| {
                    let mut y = 0.0;
                    for a in acts {
                        let m = terms[a.term].membership_in(x, &values[..ni], values);
                        let imp = a.implication.unwrap_or_default();
                        y = agg.apply(y, imp.apply(a.degree, m));
                    }
                    y
                };
                sampled(var.defuzzifier, &mu, var.min, var.max, &mut s.defuzz)
            }
            OutPlan::Weighted { tsukamoto, sum } => weighted(engine, o, tsukamoto, sum, st),
        }
    }
}

/// Output `o`'s weighted average (or sum) of its grouped terms: each
/// term's value (Takagi-Sugeno) or its inverse at the degree (Tsukamoto).
#[inline]
fn weighted(engine: &Engine, o: usize, tsukamoto: bool, sum: bool, st: &State) -> f64 {
    let (terms, ni) = (&engine.outputs[o].terms, engine.inputs.len());
    let pairs = st.groups.of(o).map(|(t, d)| {
        let term: &Term = &terms[t];
        let z = if tsukamoto {
            term.shape.tsukamoto(d, term.height)
        } else {
            term.membership_in(d, &st.values[..ni], &st.values)
        };
        (d, z)
    });
    average(pairs, sum)
}

/// The input values of an evaluation, clamped to their ranges under
/// `lock-range`, into the first slots of `values`.
#[inline]
fn set_inputs(engine: &Engine, inputs: &[f64], values: &mut [f64]) {
    for ((slot, &x), v) in values.iter_mut().zip(inputs).zip(&engine.inputs) {
        *slot = if v.lock_range {
            x.clamp(v.min, v.max)
        } else {
            x
        };
    }
}

/// The weighted average of `(degree, value)` pairs, or with `sum` the
/// weighted sum (fuzzylite's `ws / w * w`); NaN without any.
#[inline(always)]
fn average(pairs: impl Iterator<Item = (f64, f64)>, sum: bool) -> f64 {
    let (mut ws, mut w, mut any) = (0.0, 0.0, false);
    for (d, z) in pairs {
        ws += d * z;
        w += d;
        any = true;
    }
    match (any, sum) {
        (false, _) => f64::NAN,
        (true, true) => ws / w * w,
        (true, false) => ws / w,
    }
}

/// An output's value after `lock-previous`, `default` and `lock-range`;
/// `last` holds its previous value and receives this one.
#[inline]
fn settle(var: &crate::variable::OutputVariable, value: f64, last: &mut f64) -> f64 {
    let mut value = value;
    if var.lock_previous && value.is_nan() {
        value = *last;
    }
    if value.is_nan() && !var.default.is_nan() {
        value = var.default;
    }
    if var.lock_range {
        value = value.clamp(var.min, var.max);
    }
    *last = value;
    value
}

/// Whether `d` samples a set of terms integrated under maximum aggregation
/// and minimum or product implication (the exact centroid and the
/// `Centroid N` of piecewise-linear terms are summed in closed form).
pub(super) fn samples(d: Defuzzifier, piecewise_linear: bool) -> bool {
    d.is_integral() && !(piecewise_linear && matches!(d, Defuzzifier::Centroid(_)))
}

/// fuzzylite's clean-up of a degree: NaN and -inf are 0, +inf is 1.
fn clean(d: f64) -> f64 {
    if d.is_nan() || d == f64::NEG_INFINITY {
        0.0
    } else if d == f64::INFINITY {
        1.0
    } else {
        d
    }
}

impl Engine {
    /// Activates and triggers one block's rules by its activation method.
    fn run_block(&self, plan: &Plan, b: usize, block: &RuleBlock, st: &mut State) {
        let rules = &block.rules;
        match block.activation {
            Activation::General => {
                for code in plan.programs.block(b) {
                    let d = code.weight * plan.programs.degree(self, code, block, st);
                    self.trigger(plan, code, d, block.implication, st);
                }
            }
            Activation::First {
                rules: n,
                threshold,
            }
            | Activation::Last {
                rules: n,
                threshold,
            } => {
                let backwards = matches!(block.activation, Activation::Last { .. });
                let mut count = 0;
                for k in 0..rules.len() {
                    let i = if backwards { rules.len() - 1 - k } else { k };
                    let d = self.rule_degree(plan, b, i, block, st);
                    if count < n && d > 0.0 && d >= threshold {
                        self.trigger(plan, &plan.programs.block(b)[i], d, block.implication, st);
                        count += 1;
                    }
                }
            }
            Activation::Highest { rules: n } | Activation::Lowest { rules: n } => {
                st.order.clear();
                for i in 0..rules.len() {
                    let d = self.rule_degree(plan, b, i, block, st);
                    if d > 0.0 {
                        st.order.push((d, i));
                    }
                }
                let highest = matches!(block.activation, Activation::Highest { .. });
                st.order.sort_unstable_by(|a, b| {
                    let by = if highest {
                        b.0.total_cmp(&a.0)
                    } else {
                        a.0.total_cmp(&b.0)
                    };
                    by.then(a.1.cmp(&b.1))
                });
                for k in 0..n.min(st.order.len()) {
                    let (d, i) = st.order[k];
                    self.trigger(plan, &plan.programs.block(b)[i], d, block.implication, st);
                }
            }
            Activation::Proportional => {
                st.degrees.clear();
                let mut total = 0.0;
                for i in 0..rules.len() {
                    let d = self.rule_degree(plan, b, i, block, st);
                    st.degrees.push(d);
                    if d > 0.0 {
                        total += d;
                    }
                }
                for i in 0..rules.len() {
                    let d = st.degrees[i];
                    if d > 0.0 {
                        self.trigger(
                            plan,
                            &plan.programs.block(b)[i],
                            d / total,
                            block.implication,
                            st,
                        );
                    }
                }
            }
            Activation::Threshold {
                comparator,
                threshold,
            } => {
                for i in 0..rules.len() {
                    let d = self.rule_degree(plan, b, i, block, st);
                    if comparator.holds(d, threshold) {
                        self.trigger(plan, &plan.programs.block(b)[i], d, block.implication, st);
                    }
                }
            }
        }
    }

    #[inline(always)]
    fn rule_degree(
        &self,
        plan: &Plan,
        b: usize,
        i: usize,
        block: &RuleBlock,
        st: &mut State,
    ) -> f64 {
        let code = &plan.programs.block(b)[i];
        code.weight * plan.programs.degree(self, code, block, st)
    }

    /// The degree of a proposition on input `i` whose term (if any) reads
    /// `x` alone.
    fn input_degree(&self, i: usize, term: Option<usize>, hedges: &[Hedge], values: &[f64]) -> f64 {
        if !self.inputs[i].enabled {
            return 0.0;
        }
        if hedges.last() == Some(&Hedge::Any) {
            return Hedge::apply_all(hedges, f64::NAN);
        }
        let mu = self.inputs[i].terms[term.unwrap_or(0)].membership(values[i]);
        Hedge::apply_all(hedges, mu)
    }

    /// The degree of `var is hedges term` now.
    fn is_degree(
        &self,
        var: Var,
        term: Option<usize>,
        hedges: &[Hedge],
        values: &[f64],
        activated: &[Vec<Activated>],
        groups: &Groups,
    ) -> f64 {
        let enabled = match var {
            Var::Input(i) => self.inputs[i].enabled,
            Var::Output(o) => self.outputs[o].enabled,
        };
        if !enabled {
            return 0.0;
        }
        if hedges.last() == Some(&Hedge::Any) {
            return Hedge::apply_all(hedges, f64::NAN);
        }
        let t = term.unwrap_or(0);
        let mu = match var {
            Var::Input(i) => {
                let ni = self.inputs.len();
                self.inputs[i].terms[t].membership_in(values[i], &values[..ni], values)
            }
            // A weighted output's terms are in `groups`, already combined
            // by its aggregation; any other's in `activated`.
            Var::Output(o) if groups.is_empty(o) => {
                let agg = self.outputs[o].aggregation.unwrap_or(SNorm::UnboundedSum);
                let mut degree: Option<f64> = None;
                for a in activated[o].iter().filter(|a| a.term == t) {
                    degree = Some(degree.map_or(a.degree, |d| agg.apply(d, a.degree)));
                }
                degree.unwrap_or(0.0)
            }
            Var::Output(o) => groups.degree(o, t),
        };
        Hedge::apply_all(hedges, mu)
    }

    /// Adds a rule's conclusions to their outputs' activated terms.
    #[inline(always)]
    fn trigger(
        &self,
        plan: &Plan,
        code: &program::RuleCode,
        degree: f64,
        implication: Option<TNorm>,
        st: &mut State,
    ) {
        if !code.enabled || degree < self.tolerance {
            return;
        }
        let mut degree = degree;
        for c in plan.programs.conseqs(code) {
            let o = c.output;
            if !c.hedges.is_empty() {
                degree = Hedge::apply_all(&c.hedges, degree);
            }
            let d = clean(degree);
            if c.weighted {
                // Grouped now, as the weighted defuzzifiers read them.
                let agg = self.outputs[o].aggregation.unwrap_or(SNorm::UnboundedSum);
                st.groups.add(o, c.term, c.slot, d, agg);
            } else {
                st.activated[o].push(Activated {
                    term: c.term,
                    degree: d,
                    implication,
                });
            }
        }
    }
}
