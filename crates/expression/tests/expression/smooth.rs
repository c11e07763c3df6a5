//! The smooth selection: no jumps across mode changes, the paper's choice where it is clear.

use super::{esv, system};
use expression::{Config, Emotion, Esv, Fmcv, Muscle, RuleBase, System};
use Emotion::{Anger, Disgust, Fear, Happiness, Sadness, Surprise};

// ---- smooth mode changes ------------------------------------------------

pub(crate) fn smooth() -> System {
    System::default()
}

/// Largest change of any muscle between consecutive ESVs of `track`.
pub(crate) fn largest_step(s: &System, track: &[Esv]) -> (f64, usize, Muscle) {
    let mut scratch = s.scratch();
    let mut prev = s.evaluate_with(&track[0], &mut scratch).fmcv;
    let mut worst = (0.0, 0, Muscle::Jaw);
    for (k, e) in track.iter().enumerate().skip(1) {
        let f = s.evaluate_with(e, &mut scratch).fmcv;
        for ((m, a), (_, b)) in f.iter().zip(prev.iter()) {
            let d = (a - b).abs();
            if d > worst.0 {
                worst = (d, k, m);
            }
        }
        prev = f;
    }
    worst
}

/// Tracks whose every emotion moves by at most 0.01 per frame: crossing
/// the threshold, overtaking in the ranking, passing through ties.
pub(crate) fn hard_tracks() -> Vec<(String, Vec<Esv>)> {
    let steps = |n: usize| (0..=n).map(move |k| k as f64 / n as f64);
    let mut out = Vec::new();
    for e in Emotion::ALL {
        out.push((
            format!("{e} rising through the threshold"),
            steps(100).map(|x| Esv::single(e, x).unwrap()).collect(),
        ));
    }
    for (a, b) in Emotion::pairs() {
        // a at 0.8, b rising through the threshold and past a.
        out.push((
            format!("{b} rising past {a}"),
            steps(100).map(|x| esv(&[(a, 0.8), (b, x)])).collect(),
        ));
        // a and b swap the lead through a tie, both well above it.
        out.push((
            format!("{a} and {b} swap"),
            steps(50)
                .map(|x| esv(&[(a, 0.4 + 0.5 * x), (b, 0.9 - 0.5 * x)]))
                .collect(),
        ));
        for c in Emotion::ALL {
            if c != a && c != b {
                // A third emotion overtakes the second.
                out.push((
                    format!("{c} overtakes {b} beside {a}"),
                    steps(50)
                        .map(|x| esv(&[(a, 0.9), (b, 0.6 - 0.25 * x), (c, 0.35 + 0.5 * x)]))
                        .collect(),
                ));
            }
        }
    }
    out
}

#[test]
pub(crate) fn smooth_selection_never_jumps_more_than_0_05_per_frame() {
    let s = smooth();
    for (name, track) in hard_tracks() {
        for w in track.windows(2) {
            for e in Emotion::ALL {
                assert!((w[1].get(e) - w[0].get(e)).abs() <= 0.01 + 1e-12, "{name}");
            }
        }
        let (d, k, m) = largest_step(&s, &track);
        assert!(d <= 0.05, "{name}: {m} moved {d:.3} at frame {k}");
    }
}

#[test]
pub(crate) fn the_strict_paper_selection_jumps_on_the_same_tracks() {
    let s = system();
    let tracks = hard_tracks();
    let jumping = tracks
        .iter()
        .filter(|(_, t)| largest_step(&s, t).0 > 0.05)
        .count();
    // Every threshold crossing and every overtaking jumps in the paper.
    assert!(
        jumping * 2 > tracks.len(),
        "{jumping} of {} tracks jump",
        tracks.len()
    );
    let (d, _, _) = largest_step(&s, &tracks[0].1);
    assert!(d > 0.1, "sadness crossing the threshold jumps by {d}");
}

#[test]
pub(crate) fn smooth_equals_the_paper_where_the_choice_is_clear() {
    let strict = system();
    let smooth = smooth();
    let cases = [
        esv(&[(Happiness, 0.8)]),
        esv(&[(Sadness, 0.9), (Fear, 0.02)]),
        esv(&[(Anger, 0.8), (Disgust, 0.8)]),
        esv(&[(Surprise, 0.9), (Happiness, 0.5), (Fear, 0.05)]),
        Esv::NEUTRAL,
        esv(&[(Fear, 0.1)]),
    ];
    for e in cases {
        let a = strict.evaluate(&e);
        let b = smooth.evaluate(&e);
        assert_eq!(a.fmcv, b.fmcv, "{e:?}");
        assert_eq!(a.mode, b.mode, "{e:?}");
    }
}

#[test]
pub(crate) fn smooth_ties_share_and_do_not_depend_on_the_seed() {
    let tie = esv(&[(Anger, 0.7), (Fear, 0.7), (Sadness, 0.7)]);
    let rb = RuleBase::embedded();
    let outs: Vec<Fmcv> = [1u64, 2, 3, 2001]
        .iter()
        .map(|&seed| {
            System::new(
                &rb,
                Config {
                    seed,
                    ..Config::default()
                },
            )
            .evaluate(&tie)
            .fmcv
        })
        .collect();
    assert!(outs.windows(2).all(|w| w[0] == w[1]));
    // The shared result is the mean of the three pairs' blends.
    let strict = system();
    let mut mean = [0.0; 18];
    for (a, b) in [(Sadness, Anger), (Sadness, Fear), (Anger, Fear)] {
        let out = strict.evaluate(&esv(&[(a, 0.7), (b, 0.7)])).fmcv;
        for (m, v) in mean.iter_mut().zip(out.values()) {
            *m += v / 3.0;
        }
    }
    for (x, y) in outs[0].values().iter().zip(&mean) {
        assert!((x - y).abs() < 1e-9, "{x} vs {y}");
    }
}
