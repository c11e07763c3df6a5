//! `A(α) = ∫ min(α, P(x)) dx` and `M(α) = ∫ x min(α, P(x)) dx` of a
//! polyline `P` (0 outside its knots) as piecewise polynomials in `α`,
//! precomputed once, so that a clipped integral costs a comparison or two
//! and a Horner evaluation.
//!
//! Between consecutive distinct knot heights every segment is either
//! wholly below `α` (a constant contribution), wholly above it (the
//! rectangle `α w`, moment `α (x1² - x0²)/2`), or crossed by it. A rising
//! segment from `(x0, y0)` to `(x1, y1)` of width `w`, with `s = w / (y1 -
//! y0)` and `u = α - y0`, adds
//!
//! ```text
//! A = w y0 + w u - s u²/2,    M = y0 K + K u - x0 s u²/2 - s² u³/6,
//! ```
//!
//! `K = (x1² - x0²)/2`; a falling one the mirror image (`u = α - y1`,
//! `s = w / (y0 - y1)`): `A = w y1 + w u - s u²/2`, `M = y1 K + K u - x1 s
//! u²/2 + s² u³/6`. Summed per interval and expanded in `α`, the area is a
//! quadratic and the moment a cubic. The same integral as the piecewise
//! sum of [`super::area`], to rounding.

/// Coefficients of `A` (degree 2) and `M` (degree 3) in `α` on one
/// interval of levels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Poly {
    a: [f64; 3],
    m: [f64; 4],
}

/// A polyline's clipped integrals as functions of the level.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Clip {
    /// Distinct knot heights above 0, increasing: interval `k` is
    /// `(levels[k-1], levels[k]]` (`levels[-1]` = 0).
    levels: Vec<f64>,
    polys: Vec<Poly>,
    /// At or above the top level: the whole polyline.
    full: (f64, f64),
}

/// `Σ c_n (α - y)^n` as coefficients in `α`, added into `out`.
fn shifted(c: &[f64], y: f64, out: &mut [f64]) {
    // Binomial expansion; degrees up to 3.
    let binom = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0],
        [1.0, 3.0, 3.0, 1.0],
    ];
    for (n, &cn) in c.iter().enumerate() {
        for k in 0..=n {
            // (α - y)^n = Σ_k C(n,k) α^k (-y)^(n-k)
            out[k] += cn * binom[n][k] * (-y).powi((n - k) as i32);
        }
    }
}

impl Clip {
    pub fn new(p: &[(f64, f64)]) -> Clip {
        let mut levels: Vec<f64> = p.iter().map(|k| k.1).filter(|&y| y > 0.0).collect();
        levels.sort_unstable_by(f64::total_cmp);
        levels.dedup();
        let mut polys = Vec::with_capacity(levels.len());
        let mut below = 0.0;
        for &top in &levels {
            let mut poly = Poly::default();
            for w in p.windows(2) {
                let ((x0, y0), (x1, y1)) = (w[0], w[1]);
                let width = x1 - x0;
                if width <= 0.0 {
                    continue;
                }
                let k = (x1 * x1 - x0 * x0) * 0.5;
                if y0.max(y1) <= below {
                    poly.a[0] += width * (y0 + y1) * 0.5;
                    poly.m[0] += width / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
                } else if y0.min(y1) >= top {
                    poly.a[1] += width;
                    poly.m[1] += k;
                } else if y0 < y1 {
                    let s = width / (y1 - y0);
                    shifted(&[width * y0, width, -s / 2.0], y0, &mut poly.a);
                    shifted(&[y0 * k, k, -x0 * s / 2.0, -s * s / 6.0], y0, &mut poly.m);
                } else {
                    let s = width / (y0 - y1);
                    shifted(&[width * y1, width, -s / 2.0], y1, &mut poly.a);
                    shifted(&[y1 * k, k, -x1 * s / 2.0, s * s / 6.0], y1, &mut poly.m);
                }
            }
            polys.push(poly);
            below = top;
        }
        Clip {
            levels,
            polys,
            full: super::area::clipped(p, f64::INFINITY),
        }
    }

    /// Area and moment of `min(alpha, P)`, `alpha > 0`.
    #[inline]
    pub fn at(&self, alpha: f64) -> (f64, f64) {
        let Some(k) = self.levels.iter().position(|&l| alpha <= l) else {
            return self.full;
        };
        let Poly { a, m } = &self.polys[k];
        (
            a[0] + alpha * (a[1] + alpha * a[2]),
            m[0] + alpha * (m[1] + alpha * (m[2] + alpha * m[3])),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::area::clipped;
    use super::Clip;

    #[test]
    fn the_polynomials_give_the_piecewise_integrals() {
        let polys: Vec<Vec<(f64, f64)>> = vec![
            vec![(0.0, 0.0), (0.25, 1.0), (0.5, 0.0)],
            vec![(-0.2, 0.0), (0.0, 0.7), (0.3, 0.7), (0.9, 0.0)],
            vec![(0.1, 0.0), (0.2, 0.5), (0.3, 0.0)],
            // A jump, a plateau, a shoulder at the end of the range.
            vec![
                (0.0, 0.0),
                (0.0, 0.4),
                (0.5, 0.4),
                (0.5, 0.9),
                (1.0, 0.2),
                (1.0, 0.0),
            ],
            vec![(-1.0, 1.0), (0.5, 1.0), (2.0, 0.0)],
            vec![
                (0.3, 0.0),
                (0.35, 0.2),
                (0.4, 0.6),
                (0.45, 0.1),
                (0.6, 0.8),
                (0.7, 0.0),
            ],
        ];
        for p in &polys {
            let c = Clip::new(p);
            for k in 1..=400 {
                let alpha = k as f64 / 400.0 * 1.1;
                let (a, m) = c.at(alpha);
                let (a0, m0) = clipped(p, alpha);
                assert!(
                    (a - a0).abs() < 1e-13 && (m - m0).abs() < 1e-13,
                    "{p:?} at {alpha}: {a} {m} vs {a0} {m0}"
                );
            }
        }
    }
}
