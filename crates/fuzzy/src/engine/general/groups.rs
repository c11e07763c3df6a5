//! The activations of weighted outputs, grouped by term as the rules
//! trigger.
//!
//! fuzzylite's weighted defuzzifiers read each activated term once, with
//! the degrees of the rules that concluded it combined by the output's
//! aggregation, in the order the terms were first activated. Each output
//! owns a fixed stretch of slots, one per term, so grouping is a lookup
//! and a store, and clearing visits only the terms that were activated.

use crate::rule::SNorm;

#[derive(Debug, Clone, Default)]
pub(in crate::engine) struct Groups {
    /// Per output, its first slot; then the number of slots.
    first: Vec<usize>,
    /// Per slot (output `o`'s term `t` is slot `first[o] + t`): the
    /// term's place in its output's group, or `u32::MAX`.
    place: Vec<u32>,
    /// Per output, its group at `first[o]..first[o] + len[o]`: the term
    /// and its combined degree, in order of first activation.
    terms: Vec<u32>,
    degrees: Vec<f64>,
    len: Vec<u32>,
}

impl Groups {
    /// Groups for outputs whose first slots are `first` (then the number
    /// of slots).
    pub fn new(first: &[usize]) -> Groups {
        let slots = first[first.len() - 1];
        Groups {
            len: vec![0; first.len() - 1],
            first: first.to_vec(),
            place: vec![u32::MAX; slots],
            terms: vec![0; slots],
            degrees: vec![0.0; slots],
        }
    }

    /// Whether these groups were made for outputs whose first slots are
    /// `first` (then the number of slots).
    pub fn fits(&self, first: &[usize]) -> bool {
        self.first == first && self.place.len() == first[first.len() - 1]
    }

    /// Forgets every activation.
    #[inline]
    pub fn clear(&mut self) {
        for (o, len) in self.len.iter_mut().enumerate() {
            let base = self.first[o];
            for &t in &self.terms[base..base + *len as usize] {
                self.place[base + t as usize] = u32::MAX;
            }
            *len = 0;
        }
    }

    /// Adds degree `d` to output `o`'s term `t`, whose slot is `slot`,
    /// combining it with earlier ones by `agg`.
    #[inline(always)]
    pub fn add(&mut self, o: usize, t: usize, slot: usize, d: f64, agg: SNorm) {
        let base = self.first[o];
        match self.place[slot] {
            u32::MAX => {
                let k = self.len[o];
                self.place[slot] = k;
                self.terms[base + k as usize] = t as u32;
                self.degrees[base + k as usize] = d;
                self.len[o] = k + 1;
            }
            k => {
                let g = &mut self.degrees[base + k as usize];
                *g = agg.apply(*g, d);
            }
        }
    }

    /// Output `o`'s first slot.
    #[inline]
    pub fn first(&self, o: usize) -> usize {
        self.first[o]
    }

    /// Whether output `o` has an activated term.
    #[inline]
    pub fn is_empty(&self, o: usize) -> bool {
        self.len[o] == 0
    }

    /// Output `o`'s activated terms and their degrees, in order of first
    /// activation.
    #[inline]
    pub fn of(&self, o: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (base, len) = (self.first[o], self.len[o] as usize);
        self.terms[base..base + len]
            .iter()
            .zip(&self.degrees[base..base + len])
            .map(|(&t, &d)| (t as usize, d))
    }

    /// The combined degree of output `o`'s term `t` (0 if not activated).
    pub fn degree(&self, o: usize, t: usize) -> f64 {
        let base = self.first[o];
        match self.place[base + t] {
            u32::MAX => 0.0,
            k => self.degrees[base + k as usize],
        }
    }
}
