//! The exact centroid by inclusion–exclusion, for the common case where
//! few activated terms overlap.
//!
//! Pointwise, `max(a, b) = a + b - min(a, b)`; when at most two of
//! `a_1 ... a_n` are non-zero at any `x`, `max_i a_i = Σ a_i - Σ_{i<j}
//! min(a_i, a_j)`. With minimum implication the activated terms are
//! `f_i = min(α_i, T_i)` and `min(f_i, f_j) = min(min(α_i, α_j), T_i ∧
//! T_j)`: the clip of a polyline fixed by the term set. So the area and
//! first moment of the aggregated set are sums of clipped-polyline
//! integrals, each a closed form per piece, with the pairwise minima
//! `T_i ∧ T_j` computed once per term set. Whether three terms overlap
//! anywhere is also computed once; an evaluation whose activated terms
//! include such a triple takes the general envelope instead. The result is
//! the same integral as the envelope's, to rounding.

use super::clip::Clip;
use crate::term::{polyline_value, Side};

/// Area and first moment of the linear piece from `(x0, y0)` to `(x1, y1)`.
/// The value of a polyline that is 0 outside its knots, as the limit from
/// `side` where it jumps.
fn value(p: &[(f64, f64)], x: f64, side: Side) -> f64 {
    let (Some(first), Some(last)) = (p.first(), p.last()) else {
        return 0.0;
    };
    let outside = x < first.0 || x > last.0;
    if outside || (x == first.0 && side == Side::Left) || (x == last.0 && side == Side::Right) {
        return 0.0;
    }
    polyline_value(p, x, side)
}

/// The pointwise minimum of two polylines (0 outside their knots), or an
/// empty polyline where it is 0 everywhere.
pub(crate) fn lower_envelope(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let (Some(a0), Some(b0)) = (a.first(), b.first()) else {
        return Vec::new();
    };
    let start = a0.0.max(b0.0);
    let end = a[a.len() - 1].0.min(b[b.len() - 1].0);
    if start >= end {
        return Vec::new();
    }
    let mut xs: Vec<f64> = a
        .iter()
        .chain(b)
        .map(|k| k.0)
        .filter(|&x| x >= start && x <= end)
        .collect();
    xs.sort_unstable_by(f64::total_cmp);
    xs.dedup();
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut push = |p: (f64, f64)| {
        if out.last() != Some(&p) {
            out.push(p);
        }
    };
    for w in xs.windows(2) {
        let (xa, xb) = (w[0], w[1]);
        let (pa, qa) = (value(a, xa, Side::Right), value(b, xa, Side::Right));
        let (pb, qb) = (value(a, xb, Side::Left), value(b, xb, Side::Left));
        push((xa, pa.min(qa)));
        let (da, db) = (pa - qa, pb - qb);
        if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
            let t = da / (da - db);
            push((xa + t * (xb - xa), pa + t * (pb - pa)));
        }
        push((xb, pb.min(qb)));
    }
    if out.iter().all(|p| p.1 <= 0.0) {
        out.clear();
    }
    out
}

/// The pairwise minima and triple overlaps of one term set.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Overlaps {
    n: usize,
    /// `pairs[i * n + j]`, `i < j`: `T_i ∧ T_j`, empty when it is 0.
    pairs: Vec<Vec<(f64, f64)>>,
    /// `triples[(i * n + j) * n + k]`, `i < j < k`: whether `T_i ∧ T_j ∧
    /// T_k` is non-zero somewhere.
    triples: Vec<bool>,
    /// Per term, then per pair: the clipped integrals as polynomials of
    /// the level.
    term_clip: Vec<Clip>,
    pair_clip: Vec<Clip>,
}

/// Term sets larger than this use the general envelope only (the tables
/// grow as the cube of the count).
pub(crate) const MAX_TERMS: usize = 24;

impl Overlaps {
    /// For the trimmed polylines of one output's terms.
    pub fn new(polys: &[Vec<(f64, f64)>]) -> Option<Overlaps> {
        let n = polys.len();
        if n > MAX_TERMS {
            return None;
        }
        let mut pairs = vec![Vec::new(); n * n];
        let mut triples = vec![false; n * n * n];
        for i in 0..n {
            for j in i + 1..n {
                pairs[i * n + j] = lower_envelope(&polys[i], &polys[j]);
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                let ij = &pairs[i * n + j];
                if ij.is_empty() {
                    continue;
                }
                for k in j + 1..n {
                    triples[(i * n + j) * n + k] = !lower_envelope(ij, &polys[k]).is_empty();
                }
            }
        }
        let term_clip = polys.iter().map(|p| Clip::new(p)).collect();
        let pair_clip = pairs.iter().map(|p| Clip::new(p)).collect();
        Some(Overlaps {
            n,
            pairs,
            triples,
            term_clip,
            pair_clip,
        })
    }

    /// Area and moment of the envelope of `min(α_i, T_i)` over the active
    /// terms (indices in increasing order, α > 0), or `None` when three of
    /// them overlap.
    #[inline]
    pub fn area_moment(&self, active: &[usize], alpha: &[f64]) -> Option<(f64, f64)> {
        let n = self.n;
        for (x, &i) in active.iter().enumerate() {
            for (y, &j) in active.iter().enumerate().skip(x + 1) {
                if self.pairs[i * n + j].is_empty() {
                    continue;
                }
                if active[y + 1..]
                    .iter()
                    .any(|&k| self.triples[(i * n + j) * n + k])
                {
                    return None;
                }
            }
        }
        let (mut area, mut moment) = (0.0, 0.0);
        for (x, &i) in active.iter().enumerate() {
            let (a, m) = self.term_clip[i].at(alpha[i]);
            area += a;
            moment += m;
            for &j in &active[x + 1..] {
                let p = &self.pairs[i * n + j];
                if !p.is_empty() {
                    let (a, m) = self.pair_clip[i * n + j].at(alpha[i].min(alpha[j]));
                    area -= a;
                    moment -= m;
                }
            }
        }
        Some((area, moment))
    }
}
