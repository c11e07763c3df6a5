//! The area and first moment of a polyline clipped at a level: the
//! closed-form integrals (trapezoids, and the crossing points of the
//! level) that the exact centroid's precomputed tables ([`super::clip`])
//! and its pairwise overlaps ([`super::overlap`]) are built from.

#[inline]
fn piece(acc: &mut (f64, f64), x0: f64, y0: f64, x1: f64, y1: f64) {
    let w = x1 - x0;
    acc.0 += w * (y0 + y1) * 0.5;
    acc.1 += w / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
}

/// Area and first moment of `min(alpha, P(x))` over a polyline `P` that
/// is 0 outside its knots.
#[inline]
pub(crate) fn clipped(poly: &[(f64, f64)], alpha: f64) -> (f64, f64) {
    let mut acc = (0.0, 0.0);
    for w in poly.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x1 <= x0 {
            continue;
        }
        let (c0, c1) = (y0.min(alpha), y1.min(alpha));
        let crosses = (y0 < alpha && y1 > alpha) || (y0 > alpha && y1 < alpha);
        if crosses {
            let xc = (x0 + (alpha - y0) / (y1 - y0) * (x1 - x0)).clamp(x0, x1);
            piece(&mut acc, x0, c0, xc, alpha);
            piece(&mut acc, xc, alpha, x1, c1);
        } else {
            piece(&mut acc, x0, c0, x1, c1);
        }
    }
    acc
}
