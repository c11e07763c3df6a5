//! Expression Mode Selection: which rule collections an ESV goes to. The
//! paper's hard switch (footnote 1: [`select_mode`]) picks one; the smooth
//! selection ([`smooth_parts`], the default) cross-fades the collections
//! the paper would pick near the ESV, so that no muscle jumps when an
//! emotion crosses the threshold or the ranking changes.

use model::{Emotion, Esv};

use crate::tables::TableKind;

/// Which rule collection an ESV goes to, and with which emotions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// No emotion above the threshold: every muscle at rest.
    Neutral,
    /// Exactly one emotion above the threshold.
    Single(Emotion),
    /// The two strongest emotions, in the paper's order.
    Blend(Emotion, Emotion),
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Neutral => "neutral",
            Mode::Single(_) => "single",
            Mode::Blend(..) => "blend",
        }
    }

    /// The emotions fed to the rules, in the paper's order.
    /// The emotions shown, by their names.
    pub fn emotion_names(self) -> Vec<String> {
        self.emotions().iter().map(|e| e.id().to_string()).collect()
    }

    pub fn emotions(self) -> Vec<Emotion> {
        match self {
            Mode::Neutral => vec![],
            Mode::Single(e) => vec![e],
            Mode::Blend(a, b) => vec![a, b],
        }
    }

    pub fn table(self) -> Option<TableKind> {
        match self {
            Mode::Neutral => None,
            Mode::Single(e) => Some(TableKind::Single(e)),
            Mode::Blend(a, b) => Some(TableKind::Blend(a, b)),
        }
    }
}

/// Width of the intensity band above the threshold over which a mode
/// fades in (smooth selection).
pub const DEFAULT_RAMP: f64 = 0.2;

/// Intensity gap over which two candidates for a place in the ranking
/// share it (smooth selection).
pub const DEFAULT_GAP: f64 = 0.25;

/// How the mode is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selection {
    /// The paper's hard switch ([`select_mode`]): one rule collection per
    /// ESV; a muscle can jump when an emotion crosses the threshold or the
    /// ranking changes.
    StrictPaper,
    /// A continuous mixture of the collections the paper would choose
    /// near this ESV ([`crate::System::evaluate_with`] explains the weights).
    Smooth { ramp: f64, gap: f64 },
    /// The strongest emotion above the threshold alone (the first in the
    /// paper's order among equals), never a blend: a style's `single`
    /// policy.
    Single,
}

impl Selection {
    pub const SMOOTH: Selection = Selection::Smooth {
        ramp: DEFAULT_RAMP,
        gap: DEFAULT_GAP,
    };
}

/// `clamp(x, 0, 1)`.
pub(crate) fn unit(x: f64) -> f64 {
    x.clamp(0.0, 1.0)
}

/// Soft "`a` ranks above `b`": 1 when `a` leads by `gap` or more, 0 when it
/// trails by as much, linear between (0.5 for a tie).
pub(crate) fn ahead(a: f64, b: f64, gap: f64) -> f64 {
    unit(0.5 + 0.5 * (a - b) / gap)
}

/// The rule collections one evaluation mixes, with their weights, and the
/// mode reported (see [`crate::System::parts`]). At most the 21 collections; no
/// allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parts {
    pub mode: Mode,
    len: usize,
    kinds: [TableKind; 21],
    weights: [f64; 21],
}

impl Parts {
    fn empty(mode: Mode) -> Parts {
        Parts {
            mode,
            len: 0,
            kinds: [TableKind::Single(Emotion::Sadness); 21],
            weights: [0.0; 21],
        }
    }

    fn push(&mut self, kind: TableKind, weight: f64) {
        self.kinds[self.len] = kind;
        self.weights[self.len] = weight;
        self.len += 1;
    }

    /// Each collection and its weight, singles first, in the paper's order.
    pub fn iter(&self) -> impl Iterator<Item = (TableKind, f64)> + '_ {
        self.kinds[..self.len]
            .iter()
            .copied()
            .zip(self.weights[..self.len].iter().copied())
    }
}

/// SplitMix64's finaliser: a well-mixed 64-bit hash.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Expression Mode Selection (paper, footnote 1).
///
/// - **neutral** when no emotion is above `threshold`;
/// - **single** when exactly one is: its input is that emotion;
/// - **blend** otherwise, of the two strongest.
///
/// "Above" is strictly greater. Where emotions tie for a place that
/// decides the pair, the choice among them is random: each emotion draws
/// a key from a generator seeded with `seed` and the ESV's bits, and the
/// lower key wins. The choice is therefore a pure function of
/// `(esv, seed)`: the same ESV with the same seed always gives the same
/// pair, and another seed may pick another one.
pub fn select_mode(esv: &Esv, threshold: f64, seed: u64) -> Mode {
    let v = esv.values();
    let above = v.iter().filter(|&&x| x > threshold).count();
    match above {
        0 => Mode::Neutral,
        1 => {
            let i = v.iter().position(|&x| x > threshold).expect("one above");
            Mode::Single(Emotion::ALL[i])
        }
        _ => {
            let (a, b) = clear_top_two(v).unwrap_or_else(|| keyed_top_two(v, seed));
            Mode::Blend(Emotion::ALL[a], Emotion::ALL[b])
        }
    }
}

/// The first two in the order "higher intensity, then lower key": the two
/// strongest, ties broken by the keys. In index order.
fn keyed_top_two(v: &[f64; 6], seed: u64) -> (usize, usize) {
    let mut h = mix(seed);
    for x in v {
        h = mix(h ^ x.to_bits());
    }
    let key: [u64; 6] = std::array::from_fn(|i| mix(h ^ (i as u64 + 1)));
    let ahead = |i: usize, j: usize| {
        v[i].total_cmp(&v[j])
            .then_with(|| key[j].cmp(&key[i]))
            .is_gt()
    };
    let first = (1..6).fold(0, |best, i| if ahead(i, best) { i } else { best });
    let start = if first == 0 { 1 } else { 0 };
    let second = (0..6)
        .filter(|&i| i != first)
        .fold(start, |best, i| if ahead(i, best) { i } else { best });
    (first.min(second), first.max(second))
}

/// The two strongest emotions (in index order) when no tie decides
/// them: the second strongest is above every other. The keys of
/// [`keyed_top_two`] only break ties, so they would choose the same pair;
/// this skips computing them.
fn clear_top_two(v: &[f64; 6]) -> Option<(usize, usize)> {
    let (mut first, mut second) = (0, 1);
    if v[1].total_cmp(&v[0]).is_gt() {
        (first, second) = (1, 0);
    }
    for i in 2..6 {
        if v[i].total_cmp(&v[first]).is_gt() {
            (first, second) = (i, first);
        } else if v[i].total_cmp(&v[second]).is_gt() {
            second = i;
        }
    }
    let clear = (0..6)
        .filter(|&i| i != first && i != second)
        .all(|i| v[second].total_cmp(&v[i]).is_gt());
    clear.then(|| (first.min(second), first.max(second)))
}

pub(crate) fn smooth_parts(esv: &Esv, t: f64, ramp: f64, gap: f64) -> Parts {
    let v = esv.values();
    let mut sorted = *v;
    sorted.sort_unstable_by(|a, b| b.total_cmp(a));
    let own = |x: f64| unit((x - t) / ramp);
    let a1 = own(sorted[0]);
    let a2 = own(sorted[1]);
    let owns: [f64; 6] = std::array::from_fn(|i| own(v[i]));
    let mut parts = Parts::empty(Mode::Neutral);
    if a1 == 0.0 {
        return parts;
    }
    // The reported mode: the heaviest part other than neutral.
    let mut best = 0.0;
    let single_weight = a1 - a2;
    if single_weight > 0.0 {
        // Emotions at or below the threshold have own 0 and so rho 0:
        // only those above need the product (skipping exact zeros
        // changes no sum).
        let mut rho = [0.0f64; 6];
        for i in (0..6).filter(|&i| owns[i] > 0.0) {
            rho[i] = owns[i]
                * (0..6)
                    .filter(|&k| k != i)
                    .map(|k| ahead(v[i], v[k], gap))
                    .product::<f64>();
        }
        let total: f64 = rho.iter().sum();
        for (i, &r) in rho.iter().enumerate() {
            if r <= 0.0 {
                continue;
            }
            let w = single_weight * r / total;
            let e = Emotion::ALL[i];
            parts.push(TableKind::Single(e), w);
            if w > best {
                (best, parts.mode) = (w, Mode::Single(e));
            }
        }
    }
    if a2 > 0.0 {
        let mut pi = [0.0f64; 15];
        for (p, (a, b)) in Emotion::pairs().enumerate() {
            let (i, j) = (a.index(), b.index());
            if owns[i] == 0.0 || owns[j] == 0.0 {
                continue;
            }
            let low = v[i].min(v[j]);
            pi[p] = owns[i]
                * owns[j]
                * (0..6)
                    .filter(|&k| k != i && k != j)
                    .map(|k| ahead(low, v[k], gap))
                    .product::<f64>();
        }
        let total: f64 = pi.iter().sum();
        for (p, (a, b)) in Emotion::pairs().enumerate() {
            if pi[p] <= 0.0 {
                continue;
            }
            let w = a2 * pi[p] / total;
            parts.push(TableKind::Blend(a, b), w);
            if w > best {
                (best, parts.mode) = (w, Mode::Blend(a, b));
            }
        }
    }
    parts
}

/// The strongest emotion above `threshold` alone, with weight 1 (the first
/// in the paper's order among equals); none for the neutral face.
pub(crate) fn single_parts(esv: &Esv, threshold: f64) -> Parts {
    let v = esv.values();
    let best = (1..6).fold(0, |b, i| if v[i] > v[b] { i } else { b });
    if v[best] <= threshold {
        return Parts::empty(Mode::Neutral);
    }
    let e = Emotion::ALL[best];
    let mut parts = Parts::empty(Mode::Single(e));
    parts.push(TableKind::Single(e), 1.0);
    parts
}

/// The one collection the paper's hard switch picks, with weight 1; none
/// for the neutral face.
pub(crate) fn strict_parts(esv: &Esv, threshold: f64, seed: u64) -> Parts {
    let mode = select_mode(esv, threshold, seed);
    let mut parts = Parts::empty(mode);
    if let Some(kind) = mode.table() {
        parts.push(kind, 1.0);
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::{clear_top_two, keyed_top_two};

    /// Wherever the shortcut answers, it answers what the keys would, and
    /// it leaves every tie for second place to them.
    #[test]
    fn the_clear_top_two_are_the_keyed_top_two() {
        let levels = [0.0, -0.0, 0.2, 0.5, 0.5000000000000001, 0.9, 1.0];
        let mut state = 3u64;
        let (mut clear, mut tied) = (0, 0);
        for _ in 0..20_000 {
            let v: [f64; 6] = std::array::from_fn(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                levels[(state >> 33) as usize % levels.len()]
            });
            let seed = state >> 7;
            match clear_top_two(&v) {
                Some(pair) => {
                    clear += 1;
                    assert_eq!(pair, keyed_top_two(&v, seed), "{v:?}");
                }
                None => {
                    tied += 1;
                    let mut sorted = v;
                    sorted.sort_by(|a, b| b.total_cmp(a));
                    assert_eq!(sorted[1].to_bits(), sorted[2].to_bits(), "{v:?}");
                }
            }
        }
        assert!(clear > 1000 && tied > 1000, "{clear} clear, {tied} tied");
    }
}
