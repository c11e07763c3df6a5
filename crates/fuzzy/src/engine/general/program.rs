//! The general path's antecedents, compiled once per engine.
//!
//! A proposition on an input (`service is very good`) has a degree that
//! depends on that input alone, unless its term reads the engine's
//! variables (`Linear`, a `Function` naming one). fuzzylite computes it
//! each time a rule meets it; here each distinct one is computed once per
//! evaluation, before any block runs, and every rule reads it from a slot.
//! The antecedent trees become postfix programs over those slots, folded
//! in the trees' order, so the degrees are the same to the bit.
//! Propositions on outputs (chaining) and on terms that read variables are
//! computed when met, as before.

use super::State;
use crate::engine::Engine;
use crate::rule::{Expr, Hedge, RuleBlock, Var};
use crate::term::Term;

#[derive(Debug, Clone, Copy)]
enum Op {
    /// Push the cached proposition `k`.
    Prop(u32),
    /// Push the degree of `Programs::others[k]`, computed now.
    Other(u32),
    And,
    Or,
}

/// How a rule's degree is read.
#[derive(Debug, Clone, Copy)]
enum Form {
    /// One cached proposition, `props[k]`.
    Single(u32),
    /// `((p1 and p2) and p3) ...` (or all `or`) over cached propositions:
    /// `chains[start..end]`, folded left to right.
    Chain { and: bool, start: u32, end: u32 },
    /// Anything else: `ops[start..end]`.
    Program { start: u32, end: u32 },
}

/// One conclusion of a rule, on an enabled output.
#[derive(Debug, Clone)]
pub(super) struct Conseq {
    pub output: usize,
    pub term: usize,
    /// The term's index among all the outputs' terms (its slot in
    /// `Groups`).
    pub slot: usize,
    /// Whether the output is weighted (its activations are grouped as
    /// they trigger).
    pub weighted: bool,
    pub hedges: Vec<Hedge>,
}

/// A rule, compiled.
#[derive(Debug, Clone)]
pub(super) struct RuleCode {
    form: Form,
    pub weight: f64,
    pub enabled: bool,
    /// Its conclusions on enabled outputs: `conseqs[start..end]`.
    conseqs: (u32, u32),
}

/// A cached proposition on an input.
#[derive(Debug, Clone, PartialEq)]
struct Prop {
    input: usize,
    term: Option<usize>,
    hedges: Vec<Hedge>,
    /// The term itself when the input is enabled and no hedge applies:
    /// the degree is its membership, read without the general checks.
    plain: Option<Term>,
}

#[derive(Debug, Clone)]
pub(super) struct Programs {
    props: Vec<Prop>,
    /// The propositions computed when met: (variable, term, hedges).
    others: Vec<(Var, Option<usize>, Vec<Hedge>)>,
    ops: Vec<Op>,
    /// Every block's rules in order: how each one's degree is read, and
    /// what it concludes.
    rules: Vec<RuleCode>,
    /// Per block, its rules: `rules[start..end]`.
    blocks: Vec<(u32, u32)>,
    conseqs: Vec<Conseq>,
    /// The slots of the `Form::Chain` rules.
    chains: Vec<u32>,
    /// The deepest stack a program needs.
    pub depth: usize,
}

impl Programs {
    /// `weighted[o]`: whether output `o` has a weighted defuzzifier;
    /// `slots[o]`: the slot of its first term (see `Groups`).
    pub fn new(engine: &Engine, weighted: &[bool], slots: &[usize]) -> Programs {
        let mut p = Programs {
            props: Vec::new(),
            others: Vec::new(),
            ops: Vec::new(),
            rules: Vec::new(),
            blocks: Vec::new(),
            conseqs: Vec::new(),
            chains: Vec::new(),
            depth: 0,
        };
        for block in &engine.blocks {
            let first_rule = p.rules.len() as u32;
            for r in &block.rules {
                let start = p.ops.len() as u32;
                let depth = p.compile(engine, &r.antecedent);
                p.depth = p.depth.max(depth);
                let end = p.ops.len() as u32;
                let form = p.chain(start, end).unwrap_or(Form::Program { start, end });
                let first = p.conseqs.len() as u32;
                // A disabled output takes no conclusion, and its hedges do
                // not carry over to the next (fuzzylite skips it).
                for c in r
                    .consequents
                    .iter()
                    .filter(|c| engine.outputs[c.output].enabled)
                {
                    p.conseqs.push(Conseq {
                        output: c.output,
                        term: c.term,
                        slot: slots[c.output] + c.term,
                        weighted: weighted[c.output],
                        hedges: c.hedges.clone(),
                    });
                }
                p.rules.push(RuleCode {
                    form,
                    weight: r.weight,
                    enabled: r.enabled,
                    conseqs: (first, p.conseqs.len() as u32),
                });
            }
            p.blocks.push((first_rule, p.rules.len() as u32));
        }
        p
    }

    /// Block `b`'s rules, compiled, in order.
    #[inline(always)]
    pub fn block(&self, b: usize) -> &[RuleCode] {
        let (start, end) = self.blocks[b];
        &self.rules[start as usize..end as usize]
    }

    #[inline(always)]
    pub fn conseqs(&self, code: &RuleCode) -> &[Conseq] {
        &self.conseqs[code.conseqs.0 as usize..code.conseqs.1 as usize]
    }

    /// A rule's antecedent as a fold of cached propositions: whether by
    /// `and` (else `or`), and their slots; `None` for a program.
    pub fn chain_of<'a>(&'a self, code: &'a RuleCode) -> Option<(bool, &'a [u32])> {
        match code.form {
            Form::Single(ref k) => Some((true, std::slice::from_ref(k))),
            Form::Chain { and, start, end } => {
                Some((and, &self.chains[start as usize..end as usize]))
            }
            Form::Program { .. } => None,
        }
    }

    /// `ops[start..end]` as a chain, if it is `Prop Prop op Prop op ...`
    /// with one connective (or a single `Prop`).
    fn chain(&mut self, start: u32, end: u32) -> Option<Form> {
        let ops = &self.ops[start as usize..end as usize];
        let and = !matches!(ops.get(2), Some(Op::Or));
        let mut slots = Vec::new();
        for (i, op) in ops.iter().enumerate() {
            match (i, *op) {
                (0, Op::Prop(k)) => slots.push(k),
                (i, Op::Prop(k)) if i % 2 == 1 => slots.push(k),
                (i, Op::And) if i % 2 == 0 && and => {}
                (i, Op::Or) if i % 2 == 0 && !and => {}
                _ => return None,
            }
        }
        if ops.len().is_multiple_of(2) {
            return None;
        }
        if let [k] = slots[..] {
            return Some(Form::Single(k));
        }
        let start = self.chains.len() as u32;
        self.chains.extend(slots);
        Some(Form::Chain {
            and,
            start,
            end: self.chains.len() as u32,
        })
    }

    /// Appends `e`'s program; returns the stack depth it needs.
    fn compile(&mut self, engine: &Engine, e: &Expr) -> usize {
        match e {
            Expr::Is { var, term, hedges } => {
                let cacheable = match *var {
                    Var::Input(i) => {
                        !engine.inputs[i].enabled
                            || hedges.last() == Some(&Hedge::Any)
                            || term
                                .is_some_and(|t| !engine.inputs[i].terms[t].shape.reads_variables())
                    }
                    Var::Output(_) => false,
                };
                let op = match *var {
                    Var::Input(i) if cacheable => {
                        let v = &engine.inputs[i];
                        let key = Prop {
                            input: i,
                            term: *term,
                            hedges: hedges.clone(),
                            plain: term
                                .filter(|_| v.enabled && hedges.is_empty())
                                .map(|t| v.terms[t].clone()),
                        };
                        let k = match self.props.iter().position(|p| *p == key) {
                            Some(k) => k,
                            None => {
                                self.props.push(key);
                                self.props.len() - 1
                            }
                        };
                        Op::Prop(k as u32)
                    }
                    _ => {
                        self.others.push((*var, *term, hedges.clone()));
                        Op::Other((self.others.len() - 1) as u32)
                    }
                };
                self.ops.push(op);
                1
            }
            Expr::And(a, b) | Expr::Or(a, b) => {
                let da = self.compile(engine, a);
                let db = self.compile(engine, b);
                self.ops.push(if matches!(e, Expr::And(..)) {
                    Op::And
                } else {
                    Op::Or
                });
                da.max(db + 1)
            }
        }
    }

    pub fn props(&self) -> usize {
        self.props.len()
    }

    /// Computes every cached proposition from the input values.
    pub fn fill(&self, engine: &Engine, values: &[f64], out: &mut [f64]) {
        for (p, slot) in self.props.iter().zip(out) {
            *slot = match &p.plain {
                Some(term) => term.membership(values[p.input]),
                None => engine.input_degree(p.input, p.term, &p.hedges, values),
            };
        }
    }

    /// The degree of a rule's antecedent (before its weight).
    #[inline(always)]
    pub fn degree(
        &self,
        engine: &Engine,
        code: &RuleCode,
        block: &RuleBlock,
        st: &mut State,
    ) -> f64 {
        let conj = block.conjunction.unwrap_or_default();
        let disj = block.disjunction.unwrap_or_default();
        let (start, end) = match code.form {
            Form::Single(k) => return st.props[k as usize],
            Form::Chain { and, start, end } => {
                let slots = &self.chains[start as usize..end as usize];
                let props = &st.props;
                let mut d = props[slots[0] as usize];
                for &k in &slots[1..] {
                    let y = props[k as usize];
                    d = if and {
                        conj.apply(d, y)
                    } else {
                        disj.apply(d, y)
                    };
                }
                return d;
            }
            Form::Program { start, end } => (start, end),
        };
        let ops = &self.ops[start as usize..end as usize];
        let stack = &mut st.stack;
        stack.clear();
        for op in ops {
            match *op {
                Op::Prop(k) => stack.push(st.props[k as usize]),
                Op::Other(k) => {
                    let (var, term, hedges) = &self.others[k as usize];
                    stack.push(engine.is_degree(
                        *var,
                        *term,
                        hedges,
                        &st.values,
                        &st.activated,
                        &st.groups,
                    ));
                }
                Op::And | Op::Or => {
                    // Two operands are on the stack by construction.
                    let y = stack.pop().unwrap_or(f64::NAN);
                    let x = stack.pop().unwrap_or(f64::NAN);
                    stack.push(if matches!(op, Op::And) {
                        conj.apply(x, y)
                    } else {
                        disj.apply(x, y)
                    });
                }
            }
        }
        stack.pop().unwrap_or(f64::NAN)
    }
}
