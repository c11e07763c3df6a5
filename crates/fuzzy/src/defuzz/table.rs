//! Tabulated memberships for the sampled defuzzifiers.
//!
//! A sampled defuzzifier reads the aggregated set at the same midpoints
//! `min + (i + 0.5) (max - min) / N` on every evaluation, and the terms of
//! an output do not change between evaluations. So a term whose membership
//! depends on `x` alone (everything but `Linear` and a `Function` that
//! reads variables) is evaluated at those midpoints once, when the engine
//! is built, and each evaluation only combines the tabulated columns with
//! its activation degrees: a minimum or a product and a maximum per sample
//! and activated term, where the untabulated path computes an `exp`, a
//! `pow` or a formula.
//!
//! The numbers are those of sampling point by point, bit for bit: each
//! sample sees the same operations on the same values in the same order
//! (only the loops are nested the other way), and the midpoints are
//! computed by the same expression.

use super::{
    bisector_of, midpoint, of_maximum_of, DefuzzScratch, Defuzzifier, Integration, Maxima, Range,
    EXACT_FALLBACK_RESOLUTION,
};
use crate::rule::{SNorm, TNorm};
use crate::term::Term;

/// The largest table built per output, in samples (terms x resolution):
/// 8 MiB of `f64`. Finer or larger sets are sampled point by point.
const MAX_ENTRIES: usize = 1 << 20;

/// One output's terms at the midpoints of one resolution.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SampleTable {
    n: u32,
    /// The midpoints.
    xs: Vec<f64>,
    /// Term `t`'s membership at midpoint `i` is `mu[t * n + i]`.
    mu: Vec<f64>,
}

impl SampleTable {
    /// The table of `terms` on `[min, max]` at `n` midpoints, or `None`
    /// when a term reads the engine's variables or the table would be
    /// larger than [`MAX_ENTRIES`].
    pub fn new(terms: &[Term], min: f64, max: f64, n: u32) -> Option<SampleTable> {
        let entries = terms.len().checked_mul(n as usize)?;
        if n == 0
            || entries > MAX_ENTRIES
            || !(min.is_finite() && max.is_finite())
            || terms.iter().any(|t| t.shape.reads_variables())
        {
            return None;
        }
        let dx = (max - min) / n as f64;
        let xs: Vec<f64> = (0..n).map(|i| midpoint(min, i, dx)).collect();
        let mut mu = Vec::with_capacity(entries);
        for t in terms {
            mu.extend(xs.iter().map(|&x| t.membership(x)));
        }
        Some(SampleTable { n, xs, mu })
    }

    pub fn resolution(&self) -> u32 {
        self.n
    }

    pub fn xs(&self) -> &[f64] {
        &self.xs
    }

    /// Term `t` at every midpoint.
    #[inline]
    pub fn column(&self, t: usize) -> &[f64] {
        let n = self.n as usize;
        &self.mu[t * n..(t + 1) * n]
    }

    /// Fills `out` with `max_t imp(mu_t(x_i), alpha_t)` over the terms with
    /// `alpha_t > 0` (0 where none is), as the point-by-point envelope.
    pub fn envelope(&self, alpha: &[f64], imp: TNorm, out: &mut Vec<f64>) {
        out.clear();
        out.resize(self.n as usize, 0.0);
        for (t, &a) in alpha.iter().enumerate() {
            if a > 0.0 {
                let col = self.column(t);
                match imp {
                    TNorm::Minimum => {
                        for (y, &m) in out.iter_mut().zip(col) {
                            *y = y.max(m.min(a));
                        }
                    }
                    TNorm::AlgebraicProduct => {
                        for (y, &m) in out.iter_mut().zip(col) {
                            *y = y.max(m * a);
                        }
                    }
                    _ => {
                        for (y, &m) in out.iter_mut().zip(col) {
                            *y = y.max(imp.apply(m, a));
                        }
                    }
                }
            }
        }
    }
}

impl SampleTable {
    /// `ys[i] = agg(ys[i], imp(degree, mu_t(x_i)))` at every midpoint, as
    /// the general path aggregates one activation point by point.
    pub fn accumulate(&self, t: usize, degree: f64, imp: TNorm, agg: SNorm, ys: &mut [f64]) {
        let col = self.column(t);
        // The operators are matched once, not per sample, for the common
        // ones; the expressions are those of `TNorm::apply` and
        // `SNorm::apply`.
        #[inline(always)]
        fn each(ys: &mut [f64], col: &[f64], degree: f64, imp: TNorm, g: impl Fn(f64, f64) -> f64) {
            match imp {
                TNorm::Minimum => {
                    for (y, &m) in ys.iter_mut().zip(col) {
                        *y = g(*y, degree.min(m));
                    }
                }
                TNorm::AlgebraicProduct => {
                    for (y, &m) in ys.iter_mut().zip(col) {
                        *y = g(*y, degree * m);
                    }
                }
                TNorm::EinsteinProduct => {
                    for (y, &m) in ys.iter_mut().zip(col) {
                        *y = g(*y, degree * m / (2.0 - (degree + m - degree * m)));
                    }
                }
                _ => {
                    for (y, &m) in ys.iter_mut().zip(col) {
                        *y = g(*y, imp.apply(degree, m));
                    }
                }
            }
        }
        match agg {
            SNorm::Maximum => each(ys, col, degree, imp, |a, b| a.max(b)),
            SNorm::AlgebraicSum => each(ys, col, degree, imp, |a, b| a + b - a * b),
            SNorm::BoundedSum => each(ys, col, degree, imp, |a, b| (a + b).min(1.0)),
            SNorm::EinsteinSum => each(ys, col, degree, imp, |a, b| (a + b) / (1.0 + a * b)),
            _ => each(ys, col, degree, imp, |a, b| agg.apply(a, b)),
        }
    }
}

/// A sampled defuzzifier over the aggregated set tabulated in
/// `s.samples` at the midpoints `t.xs()` of `[min, max]`; the same numbers
/// as [`sampled`] over the same set.
pub(crate) fn from_samples(
    d: Defuzzifier,
    t: &SampleTable,
    min: f64,
    max: f64,
    s: &DefuzzScratch,
) -> f64 {
    let r = Range { min, max };
    let n = t.resolution();
    match d {
        Defuzzifier::Centroid(_) => centroid(t.xs(), &s.samples),
        Defuzzifier::Bisector(_) => bisector_of(&s.samples, r, n),
        Defuzzifier::MeanOfMaximum(_) => of_maximum_of(&s.samples, r, n, Maxima::Mean),
        Defuzzifier::SmallestOfMaximum(_) => of_maximum_of(&s.samples, r, n, Maxima::Smallest),
        Defuzzifier::LargestOfMaximum(_) => of_maximum_of(&s.samples, r, n, Maxima::Largest),
        Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => f64::NAN,
    }
}

/// The midpoints `d` reads when it samples (0 for the weighted ones); the
/// exact centroid samples only where it cannot integrate.
pub(crate) fn samples_read(d: Defuzzifier) -> u32 {
    match d {
        Defuzzifier::Centroid(Integration::Exact) => EXACT_FALLBACK_RESOLUTION,
        _ => d.resolution(),
    }
}

/// The midpoint-rule centroid of the samples `ys` at the midpoints `xs`.
pub(crate) fn centroid(xs: &[f64], ys: &[f64]) -> f64 {
    let (mut area, mut moment) = (0.0, 0.0);
    for (&x, &y) in xs.iter().zip(ys) {
        area += y;
        moment += x * y;
    }
    moment / area
}

#[cfg(test)]
mod tests {
    use super::{midpoint, SNorm, SampleTable, TNorm, Term};
    use crate::norm::{snorm_names, tnorm_names};

    fn terms() -> Vec<Term> {
        vec![
            Term::gaussian("a", 0.3, 0.1),
            Term::new(
                "b",
                crate::Shape::Bell {
                    center: 0.6,
                    width: 0.2,
                    slope: 2.5,
                },
            ),
            Term::triangle("c", 0.1, 0.5, 0.9).with_height(0.7),
        ]
    }

    /// Each specialised loop gives what `TNorm::apply` and `SNorm::apply`
    /// give point by point, to the bit, for every pair of operators.
    #[test]
    fn accumulate_is_apply_point_by_point() {
        let t = SampleTable::new(&terms(), 0.0, 1.0, 257).unwrap();
        for imp in tnorm_names()
            .split(", ")
            .map(|n| TNorm::from_fll_name(n).unwrap())
        {
            for agg in snorm_names()
                .split(", ")
                .map(|n| SNorm::from_fll_name(n).unwrap())
            {
                let mut ys = vec![0.0; 257];
                let mut want = vec![0.0; 257];
                for (term, degree) in [(0, 0.8), (1, 0.35), (2, 1.0), (0, 0.1)] {
                    t.accumulate(term, degree, imp, agg, &mut ys);
                    for (i, w) in want.iter_mut().enumerate() {
                        let x = t.xs()[i];
                        *w = agg.apply(*w, imp.apply(degree, terms()[term].membership(x)));
                    }
                }
                let same = ys
                    .iter()
                    .zip(&want)
                    .all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(same, "{imp:?} / {agg:?}");
            }
        }
    }

    #[test]
    fn envelope_is_the_pointwise_maximum() {
        let ts = terms();
        let t = SampleTable::new(&ts, -0.5, 1.5, 1000).unwrap();
        let alpha = [0.4, 0.0, 0.9];
        for imp in [
            TNorm::Minimum,
            TNorm::AlgebraicProduct,
            TNorm::HamacherProduct,
        ] {
            let mut ys = Vec::new();
            t.envelope(&alpha, imp, &mut ys);
            for (i, &y) in ys.iter().enumerate() {
                let x = midpoint(-0.5, i as u32, 2.0 / 1000.0);
                let mut want = 0.0f64;
                for (term, &a) in ts.iter().zip(&alpha) {
                    if a > 0.0 {
                        want = want.max(imp.apply(term.membership(x), a));
                    }
                }
                assert_eq!(y.to_bits(), want.to_bits(), "{imp:?} at {x}");
            }
        }
    }

    #[test]
    fn no_table_for_terms_that_read_variables_or_too_many_samples() {
        let linear = Term::new(
            "l",
            crate::Shape::Linear {
                coefficients: vec![1.0, 0.0],
            },
        );
        assert!(SampleTable::new(&[linear], 0.0, 1.0, 100).is_none());
        assert!(SampleTable::new(&terms(), 0.0, 1.0, 1_000_000).is_none());
        assert!(SampleTable::new(&terms(), 0.0, f64::INFINITY, 100).is_none());
        assert!(SampleTable::new(&terms(), 0.0, 1.0, 100).is_some());
    }
}
