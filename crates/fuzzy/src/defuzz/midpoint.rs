//! The midpoint rule in closed form for piecewise-linear sets: between
//! the aggregated set's breakpoints it is linear, so the samples `x_i =
//! min + (i + ½) dx` in one piece and their values are arithmetic series,
//! summed per piece: the sums of fuzzylite's `Centroid N`, without `N`
//! evaluations per term.

use super::{midpoint, Fuzzy, Pieces};

/// Whether a midpoint sample of resolution `n` falls exactly on a knot of
/// an activated term.
pub(super) fn sample_on_knot(f: &Fuzzy, n: u32) -> bool {
    let dx = (f.max - f.min) / n as f64;
    f.polylines
        .iter()
        .zip(f.alpha)
        .filter(|t| *t.1 > 0.0)
        .flat_map(|t| t.0.iter())
        .any(|&(x, _)| {
            let i = ((x - f.min) / dx - 0.5).round();
            [i - 1.0, i, i + 1.0]
                .iter()
                .any(|&j| j >= 0.0 && j < n as f64 && midpoint(f.min, j as u32, dx) == x)
        })
}

/// The midpoint-rule sums (`Σ μ(x_i)`, `Σ x_i μ(x_i)`) of a piecewise-linear
/// set, piece by piece: the samples `x_i = min + (i + ½) dx` in a piece
/// `[x0, x1)` are an arithmetic series, and so are its values.
pub(super) struct MidpointSums {
    pub min: f64,
    pub dx: f64,
    pub n: u32,
    /// The first sample not yet counted (pieces come in increasing x).
    pub next: u32,
    pub area: f64,
    pub moment: f64,
    /// The end of the last piece and its first sample at or after it
    /// (pieces usually join, so the next piece starts there).
    last: (f64, u32),
}

impl MidpointSums {
    /// Sums over the `n` midpoints of `[min, min + n dx]`, nothing counted.
    pub fn new(min: f64, dx: f64, n: u32) -> MidpointSums {
        MidpointSums {
            min,
            dx,
            n,
            next: 0,
            area: 0.0,
            moment: 0.0,
            last: (f64::NAN, 0),
        }
    }

    /// The first sample at or after `x`. (The guess only starts the
    /// search: the loops settle it against the very midpoints sampled.)
    fn first_at(&self, x: f64) -> u32 {
        if x == self.last.0 {
            return self.last.1;
        }
        let guess = ((x - self.min) / self.dx - 0.5)
            .ceil()
            .clamp(0.0, self.n as f64) as u32;
        let mut i = guess;
        while i > 0 && midpoint(self.min, i - 1, self.dx) >= x {
            i -= 1;
        }
        while i < self.n && midpoint(self.min, i, self.dx) < x {
            i += 1;
        }
        i
    }
}

impl Pieces for MidpointSums {
    fn piece(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        if x1 <= x0 {
            return;
        }
        if y0 == 0.0 && y1 == 0.0 {
            // Nothing under the piece: the terms below would all be zeros,
            // and adding a zero changes neither sum (they start at +0 and
            // so are never -0, in round-to-nearest).
            return;
        }
        let i0 = self.first_at(x0).max(self.next);
        let i1 = self.first_at(x1);
        self.last = (x1, i1);
        if i1 <= i0 {
            return;
        }
        self.next = i1;
        let (k, dx) = ((i1 - i0) as f64, self.dx);
        let slope = (y1 - y0) / (x1 - x0);
        // u = x - x0 at the samples: u0, u0 + dx, ...
        let u0 = midpoint(self.min, i0, dx) - x0;
        let pairs = k * (k - 1.0) / 2.0;
        let su = k * u0 + dx * pairs;
        let su2 =
            k * u0 * u0 + 2.0 * u0 * dx * pairs + dx * dx * (k - 1.0) * k * (2.0 * k - 1.0) / 6.0;
        let sy = k * y0 + slope * su;
        self.area += sy;
        self.moment += y0 * su + slope * su2 + x0 * sy;
    }
}
