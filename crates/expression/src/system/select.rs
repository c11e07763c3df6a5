//! Expression Mode Selection (paper, footnote 1): which rule collection an
//! ESV takes under the paper's hard switch.

use super::Mode;
use model::{Emotion, Esv};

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
