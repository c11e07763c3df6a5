//! Learning a style from examples: ESVs with what an agent (or a person)
//! showed for them, as FMCVs, FACS action units or ARKit weights.
//!
//! The fit minimises the mean absolute error, in the examples' own terms,
//! of `post(fmcv(pre(esv)))` over the style's shaping parameters: each
//! emotion's gain and gamma, each muscle's gain and ceiling (the mood,
//! asymmetry, selection, timing and liveliness are kept from the starting
//! style). The method is coordinate descent: in each round, every
//! parameter in turn is searched on a grid over its bounds and around its
//! current value, then refined by golden-section search in the bracket
//! of the grid's best point; a value is taken only when it lowers the
//! error. The muscles' parameters act after the rules, so their search
//! reuses the rules' outputs. Rounds stop when one gains less than
//! [`FitOptions::tolerance`] or after [`FitOptions::rounds`]. Everything
//! is deterministic: the hold-out split is a seeded shuffle, and the
//! search has no randomness. Examples of a style's own outputs therefore
//! come back to that style (examples of `paper` to the identity: nothing
//! lowers a zero error).

use model::{Emotion, Esv, Fmcv, Muscle};

use super::Style;
use crate::{System, SystemScratch};

/// What an example says was shown.
#[derive(Debug, Clone, PartialEq)]
pub enum Shown {
    /// Muscle contractions, by muscle (those given).
    Fmcv(Vec<(Muscle, f64)>),
    /// FACS action-unit intensities ([`crate::ACTION_UNITS`] names).
    Au(Vec<(usize, f64)>),
    /// ARKit blendshape weights ([`crate::ARKIT`] names).
    Arkit(Vec<(usize, f64)>),
}

/// One example: an ESV and what was shown for it.
#[derive(Debug, Clone, PartialEq)]
pub struct Example {
    pub esv: Esv,
    pub shown: Shown,
}

impl Example {
    /// The absolute errors' sum and count of `fmcv` against this example.
    fn error(&self, fmcv: &Fmcv) -> (f64, usize) {
        match &self.shown {
            Shown::Fmcv(v) => (
                v.iter().map(|(m, y)| (fmcv.get(*m) - y).abs()).sum(),
                v.len(),
            ),
            Shown::Au(v) => {
                let au = crate::action_units(fmcv);
                (v.iter().map(|(i, y)| (au[*i].1 - y).abs()).sum(), v.len())
            }
            Shown::Arkit(v) => {
                let a = crate::arkit(fmcv);
                (v.iter().map(|(i, y)| (a[*i].1 - y).abs()).sum(), v.len())
            }
        }
    }
}

/// How the fit runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// The share of examples held out (not fitted), in `[0, 0.9]`.
    pub holdout: f64,
    pub seed: u64,
    pub rounds: usize,
    /// A round that lowers the training error by less than this ends it.
    pub tolerance: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            holdout: 0.2,
            seed: 1,
            rounds: 12,
            tolerance: 1e-6,
        }
    }
}

/// A fitted style and how well it fits.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    pub style: Style,
    /// Mean absolute error per value shown, before (the starting style) and
    /// after, on the fitted and the held-out examples (`None` with none
    /// held out).
    pub train_before: f64,
    pub train: f64,
    pub holdout_before: Option<f64>,
    pub holdout: Option<f64>,
    pub rounds: usize,
    pub train_count: usize,
    pub holdout_count: usize,
}

/// The parameters searched, with their bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Param {
    EmotionGain(usize),
    EmotionGamma(usize),
    MuscleGain(usize),
    MuscleCeiling(usize),
}

impl Param {
    fn bounds(self) -> (f64, f64) {
        match self {
            Param::EmotionGain(_) | Param::MuscleGain(_) => (0.2, 3.0),
            Param::EmotionGamma(_) => (0.3, 3.0),
            Param::MuscleCeiling(_) => (0.05, 1.0),
        }
    }

    fn get(self, s: &Style) -> f64 {
        match self {
            Param::EmotionGain(i) => s.emotions[i].gain,
            Param::EmotionGamma(i) => s.emotions[i].gamma,
            Param::MuscleGain(k) => s.muscles[k].gain,
            Param::MuscleCeiling(k) => s.muscles[k].ceiling,
        }
    }

    fn set(self, s: &mut Style, v: f64) {
        match self {
            Param::EmotionGain(i) => s.emotions[i].gain = v,
            Param::EmotionGamma(i) => s.emotions[i].gamma = v,
            Param::MuscleGain(k) => s.muscles[k].gain = v,
            Param::MuscleCeiling(k) => s.muscles[k].ceiling = v,
        }
    }
}

/// SplitMix64, for the seeded shuffle.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The examples' indices split into (fitted, held out) by a seeded shuffle.
pub fn split(n: usize, holdout: f64, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let mut order: Vec<usize> = (0..n).collect();
    let mut state = seed;
    for i in (1..n).rev() {
        let j = (next(&mut state) % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    let held = ((n as f64) * holdout.clamp(0.0, 0.9)).round() as usize;
    let held = held.min(n.saturating_sub(1));
    let fitted = order.split_off(held);
    (fitted, order)
}

/// What one evaluation needs.
struct Problem<'a> {
    system: &'a System,
    examples: Vec<&'a Example>,
}

impl Problem<'_> {
    /// The rules' FMCVs of every example under `style`'s input shaping.
    fn rules(&self, style: &Style, scratch: &mut SystemScratch) -> Vec<Fmcv> {
        self.examples
            .iter()
            .map(|e| self.system.evaluate_with(&style.pre(&e.esv), scratch).fmcv)
            .collect()
    }

    /// The mean absolute error of `style` given the rules' FMCVs.
    fn error_after(&self, style: &Style, rules: &[Fmcv]) -> f64 {
        let (mut sum, mut n) = (0.0, 0usize);
        for (e, r) in self.examples.iter().zip(rules) {
            let (s, k) = e.error(&style.post(r));
            sum += s;
            n += k;
        }
        if n == 0 {
            0.0
        } else {
            sum / n as f64
        }
    }

    fn error(&self, style: &Style, scratch: &mut SystemScratch) -> f64 {
        let rules = self.rules(style, scratch);
        self.error_after(style, &rules)
    }
}

/// A 1-D search of `f` on `[lo, hi]` from `current` (with error `at`):
/// a grid, then golden-section refinement around the grid's best. Returns
/// the best value and its error; `current` unless another is lower.
fn search(lo: f64, hi: f64, current: f64, at: f64, f: &mut dyn FnMut(f64) -> f64) -> (f64, f64) {
    const GRID: usize = 16;
    let mut best = (current, at);
    let points: Vec<f64> = (0..=GRID)
        .map(|i| lo + (hi - lo) * i as f64 / GRID as f64)
        .chain(
            [current * 0.9, current * 0.97, current * 1.03, current * 1.1].map(|x| x.clamp(lo, hi)),
        )
        .collect();
    for &x in &points {
        let e = f(x);
        if e < best.1 - 1e-12 {
            best = (x, e);
        }
    }
    // Golden section in the bracket around the best grid point.
    let step = (hi - lo) / GRID as f64;
    let (mut a, mut b) = ((best.0 - step).max(lo), (best.0 + step).min(hi));
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..30 {
        if fc < fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    for (x, e) in [(c, fc), (d, fd)] {
        if e < best.1 - 1e-12 {
            best = (x, e);
        }
    }
    best
}

/// Fits a style to `examples`, starting from `from`, on `system` (whose
/// own style, if any, is ignored: the fit's takes its place).
pub fn fit(system: &System, from: &Style, examples: &[Example], options: FitOptions) -> Fitted {
    // The selection the starting style sets, with no shaping of its own:
    // each trial shapes around it.
    let unshaped = system.without_style().with_style(Style {
        emotions: [super::NEUTRAL_EMOTION; 6],
        muscles: [super::NEUTRAL_MUSCLE; 18],
        ..from.clone()
    });
    let (fit_ix, held_ix) = split(examples.len(), options.holdout, options.seed);
    let train = Problem {
        system: &unshaped,
        examples: fit_ix.iter().map(|&i| &examples[i]).collect(),
    };
    let held = Problem {
        system: &unshaped,
        examples: held_ix.iter().map(|&i| &examples[i]).collect(),
    };
    // The mood stays: it is part of the input shaping the rules see.
    let mut style = from.clone();
    let mut scratch = unshaped.scratch();
    let train_before = train.error(&style, &mut scratch);
    let holdout_before = (!held.examples.is_empty()).then(|| held.error(&style, &mut scratch));
    let mut err = train_before;
    let mut rounds = 0;
    for _ in 0..options.rounds {
        rounds += 1;
        let start = err;
        // The emotions' input shaping, through the rules; only emotions
        // present in some example matter.
        for i in 0..6 {
            if !train.examples.iter().any(|e| e.esv.values()[i] > 0.0) {
                continue;
            }
            for p in [Param::EmotionGain(i), Param::EmotionGamma(i)] {
                let (lo, hi) = p.bounds();
                let mut trial = style.clone();
                let (x, e) = search(lo, hi, p.get(&style), err, &mut |x| {
                    p.set(&mut trial, x);
                    train.error(&trial, &mut scratch)
                });
                p.set(&mut style, x);
                err = e;
            }
        }
        // The muscles' output shaping, after the rules.
        let rules = train.rules(&style, &mut scratch);
        for k in 0..Muscle::ALL.len() {
            for p in [Param::MuscleGain(k), Param::MuscleCeiling(k)] {
                let (lo, hi) = p.bounds();
                let mut trial = style.clone();
                let (x, e) = search(lo, hi, p.get(&style), err, &mut |x| {
                    p.set(&mut trial, x);
                    train.error_after(&trial, &rules)
                });
                p.set(&mut style, x);
                err = e;
            }
        }
        if start - err < options.tolerance {
            break;
        }
    }
    let holdout = (!held.examples.is_empty()).then(|| held.error(&style, &mut scratch));
    Fitted {
        style,
        train_before,
        train: err,
        holdout_before,
        holdout,
        rounds,
        train_count: train.examples.len(),
        holdout_count: held.examples.len(),
    }
}

/// The parameters of `fitted` that differ from `from`, as `name value`
/// pairs in file order (`emotion.happiness.gain`, ...).
pub fn changes(from: &Style, fitted: &Style) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for e in Emotion::ALL {
        let (a, b) = (from.emotions[e.index()], fitted.emotions[e.index()]);
        if a.gain != b.gain {
            out.push((format!("emotion.{}.gain", e.id()), b.gain));
        }
        if a.gamma != b.gamma {
            out.push((format!("emotion.{}.gamma", e.id()), b.gamma));
        }
    }
    for m in Muscle::ALL {
        let (a, b) = (from.muscles[m.index()], fitted.muscles[m.index()]);
        if a.gain != b.gain {
            out.push((format!("muscle.{}.gain", m.id()), b.gain));
        }
        if a.ceiling != b.ceiling {
            out.push((format!("muscle.{}.ceiling", m.id()), b.ceiling));
        }
    }
    out
}

/// A face tracker's scale per ARKit shape on fuzzyface's own face: how
/// much of shape `k` the tracker reads per unit of fuzzyface's ARKit
/// output for it (`None`: not read, or too little to say).
pub type Calibration = [Option<f64>; 52];

/// The calibration from `readings`: ARKit examples of the tracker reading
/// fuzzyface's renders under `system` (no style), each shape's
/// least-squares scale `Σ r m / Σ m²` of the readings `r` on fuzzyface's
/// own weights `m`. A shape fuzzyface hardly moves (`Σ m² < 0.01`) or the
/// tracker hardly reads (scale under 0.05) has none.
pub fn calibrate(system: &System, readings: &[Example]) -> Calibration {
    let plain = system.without_style();
    let (mut num, mut den) = ([0.0f64; 52], [0.0f64; 52]);
    for e in readings {
        let Shown::Arkit(values) = &e.shown else {
            continue;
        };
        let ours = crate::arkit(&plain.evaluate(&e.esv).fmcv);
        for &(k, r) in values {
            num[k] += r * ours[k].1;
            den[k] += ours[k].1 * ours[k].1;
        }
    }
    std::array::from_fn(|k| {
        let s = num[k] / den[k];
        (den[k] >= 0.01 && s >= 0.05).then_some(s)
    })
}

/// `examples` with their ARKit values divided by the tracker's scales
/// (clamped to [0, 1]) and the uncalibrated shapes left out: what the
/// tracker read, in fuzzyface's own terms. FMCV and AU examples are kept.
pub fn calibrated(examples: &[Example], scale: &Calibration) -> Vec<Example> {
    examples
        .iter()
        .map(|e| match &e.shown {
            Shown::Arkit(v) => Example {
                esv: e.esv,
                shown: Shown::Arkit(
                    v.iter()
                        .filter_map(|&(k, r)| scale[k].map(|s| (k, (r / s).clamp(0.0, 1.0))))
                        .collect(),
                ),
            },
            _ => e.clone(),
        })
        .collect()
}
