//! Defuzzification.
//!
//! # Exact centroid
//!
//! With min or product implication and max aggregation, every activated
//! term of a piecewise-linear set is piecewise linear, and so is their
//! upper envelope. Its centroid `∫x μ(x) dx / ∫μ(x) dx` is then a finite
//! sum. We take as breakpoints every knot of every activated term (a clip
//! at level α adds a knot where the term crosses α), and within each
//! interval between neighbouring breakpoints, where every activated term
//! is a line, the crossings of those lines that change which one is on
//! top. The envelope is linear between the resulting points, and a piece
//! from `(x0, y0)` to `(x1, y1)` of width `w` adds `w (y0 + y1) / 2` to the
//! area and `w/6 (x0 (2 y0 + y1) + x1 (y0 + 2 y1))` to the moment.
//!
//! # Sampled defuzzifiers
//!
//! `Sampled(N)` centroid, bisector and the maxima sample the envelope at
//! the midpoints `min + (i + 0.5) (max - min) / N`, `i = 0..N`, exactly as
//! fuzzylite 7 and pyfuzzylite 8 do, so that an exported engine gives the
//! same numbers there.

mod area;
mod clip;
mod midpoint;
mod overlap;
mod table;

use midpoint::{sample_on_knot, MidpointSums};

pub(crate) use overlap::Overlaps;
pub(crate) use table::{from_samples, samples_read, SampleTable};

use crate::rule::TNorm;
use crate::term::Term;

/// How the centroid's integral is computed.
///
/// **Exact**: with min or product implication and max aggregation, every
/// activated piecewise-linear term is piecewise linear, and so is their
/// upper envelope; its centroid is a finite sum. Breakpoints are every
/// knot of every activated term (a clip at level α adds a knot where the
/// term crosses α) and, between neighbouring breakpoints, the crossings of
/// the activated terms' lines that change which one is on top. A piece
/// from `(x0, y0)` to `(x1, y1)` of width `w` adds `w (y0 + y1) / 2` to the
/// area and `w/6 (x0 (2 y0 + y1) + x1 (y0 + 2 y1))` to the moment.
///
/// **Sampled(N)**: the midpoint rule at `min + (i + 0.5) (max - min) / N`,
/// as fuzzylite's `Centroid N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integration {
    /// Exact for piecewise-linear terms under maximum aggregation and
    /// minimum or product implication. Anything else (a gaussian, a
    /// bell, another aggregation) is sampled at
    /// [`EXACT_FALLBACK_RESOLUTION`] midpoints, and
    /// [`crate::Engine::integration_notes`] says which outputs are.
    Exact,
    /// The midpoint rule with this many samples (fuzzylite's `Centroid N`).
    Sampled(u32),
}

/// Samples used by the exact centroid for sets that are not piecewise linear.
pub const EXACT_FALLBACK_RESOLUTION: u32 = 10_000;

/// fuzzylite's default resolution.
pub const DEFAULT_RESOLUTION: u32 = 1000;

/// The largest resolution accepted (10^6 samples): finer sampling changes
/// no printed digit, and more only costs time (`Centroid 4294967295`
/// would take minutes per evaluation).
pub const MAX_RESOLUTION: u32 = 1_000_000;

/// A defuzzifier. The sampled ones carry their resolution.
///
/// The weighted ones (Takagi-Sugeno and Tsukamoto outputs) do not sample:
/// each activated term, its repeats summed (or combined with the output's
/// aggregation), gives a weight `w` and a value `z` (its membership at `w`
/// for Takagi-Sugeno terms, the `x` where a monotonic term reaches `w` for
/// Tsukamoto's), and the output is `Σ w z / Σ w` (average) or that times
/// `Σ w` (sum).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defuzzifier {
    Centroid(Integration),
    Bisector(u32),
    MeanOfMaximum(u32),
    SmallestOfMaximum(u32),
    LargestOfMaximum(u32),
    WeightedAverage(Weighted),
    WeightedSum(Weighted),
}

/// How a weighted defuzzifier reads a term's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Weighted {
    /// Tsukamoto when every concluded term is monotonic, Takagi-Sugeno when
    /// every one is Constant, Linear or Function, else the membership.
    #[default]
    Automatic,
    TakagiSugeno,
    Tsukamoto,
}

impl Weighted {
    pub fn fll_name(self) -> &'static str {
        match self {
            Weighted::Automatic => "Automatic",
            Weighted::TakagiSugeno => "TakagiSugeno",
            Weighted::Tsukamoto => "Tsukamoto",
        }
    }
}

impl Default for Defuzzifier {
    fn default() -> Self {
        Defuzzifier::Centroid(Integration::Exact)
    }
}

impl Defuzzifier {
    /// The samples this defuzzifier needs in a scratch buffer.
    pub(crate) fn resolution(&self) -> u32 {
        match *self {
            Defuzzifier::Centroid(Integration::Exact) => 0,
            Defuzzifier::Centroid(Integration::Sampled(n))
            | Defuzzifier::Bisector(n)
            | Defuzzifier::MeanOfMaximum(n)
            | Defuzzifier::SmallestOfMaximum(n)
            | Defuzzifier::LargestOfMaximum(n) => n,
            Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => 0,
        }
    }

    /// Whether this defuzzifier integrates an aggregated set (all but the
    /// weighted ones).
    pub fn is_integral(&self) -> bool {
        !matches!(
            self,
            Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_)
        )
    }
}

/// Reusable buffers, sized once so evaluation does not allocate.
#[derive(Debug, Clone, Default)]
pub(crate) struct DefuzzScratch {
    pub points: Vec<(f64, f64)>,
    pub ranges: Vec<(usize, usize)>,
    pub cursors: Vec<usize>,
    pub xs: Vec<f64>,
    pub lines: Vec<(f64, f64)>,
    pub samples: Vec<f64>,
}

/// The activated terms of one output.
pub(crate) struct Fuzzy<'a> {
    pub terms: &'a [Term],
    /// Per term, the polyline on `[min, max]` (when piecewise linear),
    /// trimmed to its support: 0 outside its first and last knots.
    pub polylines: &'a [Vec<(f64, f64)>],
    pub piecewise_linear: bool,
    pub alpha: &'a [f64],
    pub implication: TNorm,
    pub min: f64,
    pub max: f64,
    /// The term set's pairwise minima, for the inclusion–exclusion
    /// shortcut of the exact centroid (see [`overlap`]).
    pub overlaps: Option<&'a Overlaps>,
    /// The terms at the sampled defuzzifier's midpoints, when they depend
    /// on `x` alone (see [`table`]).
    pub table: Option<&'a SampleTable>,
    /// Whether a sampled centroid of piecewise-linear terms may be summed
    /// in closed form (see [`crate::Paths`]).
    pub closed_form: bool,
}

impl Fuzzy<'_> {
    /// Whether clipping or scaling keeps the terms piecewise linear.
    pub fn exact_implication(&self) -> bool {
        matches!(self.implication, TNorm::Minimum | TNorm::AlgebraicProduct)
    }

    #[inline]
    fn membership(&self, x: f64) -> f64 {
        let mut y = 0.0f64;
        for (t, &a) in self.terms.iter().zip(self.alpha) {
            if a > 0.0 {
                y = y.max(self.implication.apply(t.membership(x), a));
            }
        }
        y
    }
}

/// Defuzzifies; `NaN` when the set is empty (no rule fired).
pub(crate) fn defuzzify(d: Defuzzifier, f: &Fuzzy, s: &mut DefuzzScratch) -> f64 {
    match d {
        Defuzzifier::Centroid(Integration::Exact)
            if f.piecewise_linear && f.exact_implication() =>
        {
            exact_centroid(f, s)
        }
        // A piecewise-linear set is linear between the envelope's
        // breakpoints, so its midpoint sums are arithmetic series, summed
        // per piece in closed form; where a sample falls exactly on a knot
        // (the set may jump there) it is sampled point by point instead.
        Defuzzifier::Centroid(Integration::Sampled(n))
            if f.closed_form
                && f.piecewise_linear
                && f.exact_implication()
                && !sample_on_knot(f, n) =>
        {
            let dx = (f.max - f.min) / n as f64;
            let mut sums = MidpointSums::new(f.min, dx, n);
            exact_envelope(f, s, &mut sums);
            sums.moment / sums.area
        }
        _ => match f.table {
            Some(t) if t.resolution() == samples_read(d) => {
                t.envelope(f.alpha, f.implication, &mut s.samples);
                from_samples(d, t, f.min, f.max, s)
            }
            _ => sampled(d, &|x| f.membership(x), f.min, f.max, s),
        },
    }
}

/// A sampled defuzzifier over the membership function `mu` on
/// `[min, max]` (the exact centroid samples [`EXACT_FALLBACK_RESOLUTION`]
/// midpoints; weighted defuzzifiers give NaN: they do not sample).
pub(crate) fn sampled(
    d: Defuzzifier,
    mu: &impl Fn(f64) -> f64,
    min: f64,
    max: f64,
    s: &mut DefuzzScratch,
) -> f64 {
    let r = Range { min, max };
    match d {
        Defuzzifier::Centroid(_) => sampled_centroid(mu, r, samples_read(d)),
        Defuzzifier::Bisector(n) => bisector(mu, r, n, s),
        Defuzzifier::MeanOfMaximum(n) => of_maximum(mu, r, n, s, Maxima::Mean),
        Defuzzifier::SmallestOfMaximum(n) => of_maximum(mu, r, n, s, Maxima::Smallest),
        Defuzzifier::LargestOfMaximum(n) => of_maximum(mu, r, n, s, Maxima::Largest),
        Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => f64::NAN,
    }
}

#[derive(Clone, Copy)]
struct Range {
    min: f64,
    max: f64,
}

#[inline]
fn midpoint(min: f64, i: u32, dx: f64) -> f64 {
    min + (i as f64 + 0.5) * dx
}

fn sampled_centroid(mu: &impl Fn(f64) -> f64, r: Range, n: u32) -> f64 {
    let dx = (r.max - r.min) / n as f64;
    let (mut area, mut moment) = (0.0, 0.0);
    for i in 0..n {
        let x = midpoint(r.min, i, dx);
        let y = mu(x);
        area += y;
        moment += x * y;
    }
    moment / area
}

fn fill_samples(mu: &impl Fn(f64) -> f64, r: Range, n: u32, s: &mut DefuzzScratch) {
    let dx = (r.max - r.min) / n as f64;
    s.samples.clear();
    s.samples.extend((0..n).map(|i| mu(midpoint(r.min, i, dx))));
}

fn bisector(mu: &impl Fn(f64) -> f64, r: Range, n: u32, s: &mut DefuzzScratch) -> f64 {
    fill_samples(mu, r, n, s);
    bisector_of(&s.samples, r, n)
}

fn bisector_of(samples: &[f64], r: Range, n: u32) -> f64 {
    let total: f64 = samples.iter().filter(|y| !y.is_nan()).sum();
    if total <= 0.0 {
        return f64::NAN;
    }
    let dx = (r.max - r.min) / n as f64;
    // fuzzylite: the mean of the x where |cumsum/total - 1/2| is smallest.
    let mut best = f64::INFINITY;
    let (mut sum_x, mut count) = (0.0, 0u32);
    let mut cum = 0.0;
    for (i, y) in samples.iter().enumerate() {
        if !y.is_nan() {
            cum += y;
        }
        let d = (cum / total - 0.5).abs();
        let x = midpoint(r.min, i as u32, dx);
        if d < best {
            best = d;
            sum_x = x;
            count = 1;
        } else if d == best {
            sum_x += x;
            count += 1;
        }
    }
    sum_x / count as f64
}

#[derive(Clone, Copy)]
enum Maxima {
    Mean,
    Smallest,
    Largest,
}

fn of_maximum(
    mu: &impl Fn(f64) -> f64,
    r: Range,
    n: u32,
    s: &mut DefuzzScratch,
    which: Maxima,
) -> f64 {
    fill_samples(mu, r, n, s);
    of_maximum_of(&s.samples, r, n, which)
}

fn of_maximum_of(samples: &[f64], r: Range, n: u32, which: Maxima) -> f64 {
    let top = samples.iter().copied().fold(0.0f64, f64::max);
    if top <= 0.0 {
        return f64::NAN;
    }
    let dx = (r.max - r.min) / n as f64;
    let at_top = samples
        .iter()
        .enumerate()
        .filter(|(_, &y)| y == top)
        .map(|(i, _)| midpoint(r.min, i as u32, dx));
    match which {
        Maxima::Smallest => at_top.fold(f64::INFINITY, f64::min),
        Maxima::Largest => at_top.fold(f64::NEG_INFINITY, f64::max),
        Maxima::Mean => {
            let (sum, count) = at_top.fold((0.0, 0u32), |(s, c), x| (s + x, c + 1));
            sum / count as f64
        }
    }
}

/// Appends the polyline of `imp(alpha, poly(x))` to `out`.
fn modify(poly: &[(f64, f64)], alpha: f64, imp: TNorm, out: &mut Vec<(f64, f64)>) {
    match imp {
        TNorm::Minimum => {
            for (i, &(x0, y0)) in poly.iter().enumerate() {
                out.push((x0, y0.min(alpha)));
                if let Some(&(x1, y1)) = poly.get(i + 1) {
                    let crosses = (y0 < alpha && y1 > alpha) || (y0 > alpha && y1 < alpha);
                    if crosses && x1 > x0 {
                        let x = x0 + (alpha - y0) / (y1 - y0) * (x1 - x0);
                        out.push((x.clamp(x0, x1), alpha));
                    }
                }
            }
        }
        // Product; callers check `exact_implication` first.
        _ => out.extend(poly.iter().map(|&(x, y)| (x, alpha * y))),
    }
}

/// Where the linear pieces of an envelope go: summed into an area and a
/// first moment for the centroid, or kept as points for an explanation.
pub(crate) trait Pieces {
    fn piece(&mut self, x0: f64, y0: f64, x1: f64, y1: f64);
}

/// Area and first moment.
#[derive(Default)]
struct AreaMoment(f64, f64);

impl Pieces for AreaMoment {
    #[inline]
    fn piece(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        let w = x1 - x0;
        self.0 += w * (y0 + y1) * 0.5;
        self.1 += w / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
    }
}

/// The envelope's polyline, zero across the gaps between pieces. (A
/// piece's end `xa + w t` can round an ulp past the next piece's start;
/// the polyline keeps its x non-decreasing.)
impl Pieces for Vec<(f64, f64)> {
    fn piece(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) {
        let last_x = self.last().map_or(f64::NEG_INFINITY, |p| p.0);
        let x0 = x0.max(last_x);
        let x1 = x1.max(x0);
        if let Some(&(lx, ly)) = self.last() {
            if lx < x0 {
                if ly != 0.0 {
                    self.push((lx, 0.0));
                }
                self.push((x0, 0.0));
            }
        }
        if self.last() != Some(&(x0, y0)) {
            self.push((x0, y0));
        }
        self.push((x1, y1));
    }
}

fn integrate(poly: &[(f64, f64)], acc: &mut impl Pieces) {
    for w in poly.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x1 > x0 {
            acc.piece(x0, y0, x1, y1);
        }
    }
}

/// Feeds the envelope of the activated terms to `acc`.
fn exact_envelope(f: &Fuzzy, s: &mut DefuzzScratch, acc: &mut impl Pieces) {
    s.points.clear();
    s.ranges.clear();
    for (t, &a) in f.alpha.iter().enumerate() {
        if a > 0.0 {
            let start = s.points.len();
            modify(&f.polylines[t], a, f.implication, &mut s.points);
            s.ranges.push((start, s.points.len()));
        }
    }
    match s.ranges.len() {
        0 => {}
        1 => integrate(&s.points, acc),
        _ => envelope(s, acc),
    }
}

/// Area and first moment of the envelope of the activated terms.
pub(crate) fn exact_area_moment(f: &Fuzzy, s: &mut DefuzzScratch) -> (f64, f64) {
    if let (Some(o), TNorm::Minimum) = (f.overlaps, f.implication) {
        s.cursors.clear();
        s.cursors.extend(
            f.alpha
                .iter()
                .enumerate()
                .filter(|a| *a.1 > 0.0)
                .map(|a| a.0),
        );
        if let Some(am) = o.area_moment(&s.cursors, f.alpha) {
            return am;
        }
    }
    let mut acc = AreaMoment::default();
    exact_envelope(f, s, &mut acc);
    (acc.0, acc.1)
}

/// The aggregated set of a piecewise-linear output as a polyline: the
/// upper envelope of the activated (clipped or scaled) terms, the very
/// pieces the exact centroid integrates.
pub(crate) fn aggregated_polyline(f: &Fuzzy, s: &mut DefuzzScratch) -> Vec<(f64, f64)> {
    let mut points = Vec::new();
    exact_envelope(f, s, &mut points);
    points
}

fn exact_centroid(f: &Fuzzy, s: &mut DefuzzScratch) -> f64 {
    let (area, moment) = exact_area_moment(f, s);
    if area > 0.0 {
        moment / area
    } else {
        f64::NAN
    }
}

/// Feeds the upper envelope of the polylines in `s.points`/`s.ranges` to
/// `acc`, piece by piece.
fn envelope(s: &mut DefuzzScratch, acc: &mut impl Pieces) {
    s.xs.clear();
    s.xs.extend(s.points.iter().map(|p| p.0));
    s.xs.sort_unstable_by(f64::total_cmp);
    s.xs.dedup();
    s.cursors.clear();
    s.cursors.extend(s.ranges.iter().map(|r| r.0));
    for i in 0..s.xs.len().saturating_sub(1) {
        let (xa, xb) = (s.xs[i], s.xs[i + 1]);
        s.lines.clear();
        let mut any = false;
        for (k, &(start, end)) in s.ranges.iter().enumerate() {
            // Outside its knots a polyline is 0 and cannot raise the max.
            if xb <= s.points[start].0 || xa >= s.points[end - 1].0 {
                continue;
            }
            let mut c = s.cursors[k];
            while c + 1 < end && s.points[c + 1].0 <= xa {
                c += 1;
            }
            s.cursors[k] = c;
            let (x0, y0) = s.points[c];
            let (ya, yb) = match s.points.get(c + 1).filter(|_| c + 1 < end) {
                Some(&(x1, y1)) if x1 > x0 => {
                    let at = |x: f64| y0 + (y1 - y0) * ((x - x0) / (x1 - x0));
                    let ya = if xa == x0 { y0 } else { at(xa) };
                    let yb = if xb == x1 { y1 } else { at(xb) };
                    (ya, yb)
                }
                _ => (y0, y0),
            };
            any |= ya > 0.0 || yb > 0.0;
            s.lines.push((ya, yb));
        }
        if any && !s.lines.is_empty() {
            envelope_interval(&s.lines, xa, xb, acc);
        }
    }
}

/// The max of lines `l_k + (r_k - l_k) t`, `t` in `[0, 1]`, over `[xa, xb]`.
fn envelope_interval(lines: &[(f64, f64)], xa: f64, xb: f64, acc: &mut impl Pieces) {
    let value = |k: usize, t: f64| lines[k].0 + (lines[k].1 - lines[k].0) * t;
    let slope = |k: usize| lines[k].1 - lines[k].0;
    let mut cur = 0;
    for k in 1..lines.len() {
        let (l, c) = (lines[k].0, lines[cur].0);
        if l > c || (l == c && slope(k) > slope(cur)) {
            cur = k;
        }
    }
    let w = xb - xa;
    let mut t0 = 0.0;
    let mut y0 = lines[cur].0;
    loop {
        // The earliest later crossing by a steeper line.
        let mut next: Option<(f64, usize)> = None;
        for k in 0..lines.len() {
            let ds = slope(k) - slope(cur);
            if k == cur || ds <= 0.0 {
                continue;
            }
            let t = (lines[cur].0 - lines[k].0) / ds;
            if t > t0 && t < 1.0 {
                let better = match next {
                    None => true,
                    Some((tn, kn)) => t < tn || (t == tn && slope(k) > slope(kn)),
                };
                if better {
                    next = Some((t, k));
                }
            }
        }
        let (t1, k) = match next {
            Some(n) => n,
            None => (1.0, cur),
        };
        let y1 = if t1 == 1.0 {
            lines[cur].1
        } else {
            value(cur, t1)
        };
        acc.piece(xa + w * t0, y0, xa + w * t1, y1);
        if next.is_none() {
            break;
        }
        cur = k;
        t0 = t1;
        y0 = y1;
    }
}
