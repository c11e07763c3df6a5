//! Mode selection as the paper's footnote gives it: thresholds, ties, seeds.

use super::esv;
use expression::{select_mode, Config, Emotion, Mode, RuleBase, System};
use Emotion::{Anger, Disgust, Fear, Happiness, Sadness, Surprise};

// ---- mode selection -------------------------------------------------------------

#[test]
pub(crate) fn mode_selection_follows_the_footnote() {
    let t = 0.1;
    let m = |p: &[(Emotion, f64)]| select_mode(&esv(p), t, 1);
    assert_eq!(m(&[]), Mode::Neutral);
    assert_eq!(
        m(&[(Anger, 0.1), (Fear, 0.05)]),
        Mode::Neutral,
        "0.1 is not above 0.1"
    );
    assert_eq!(m(&[(Anger, 0.6)]), Mode::Single(Anger));
    assert_eq!(
        m(&[(Anger, 0.6), (Fear, 0.09), (Sadness, 0.1)]),
        Mode::Single(Anger),
        "others close to zero"
    );
    assert_eq!(
        m(&[(Fear, 0.3), (Sadness, 0.7)]),
        Mode::Blend(Sadness, Fear),
        "paper order"
    );
    assert_eq!(
        m(&[
            (Fear, 0.3),
            (Sadness, 0.7),
            (Surprise, 0.5),
            (Happiness, 0.2)
        ]),
        Mode::Blend(Sadness, Surprise),
        "the two strongest"
    );
    assert_eq!(
        m(&[(Fear, 0.11), (Disgust, 0.11)]),
        Mode::Blend(Fear, Disgust)
    );
}

#[test]
pub(crate) fn ties_are_random_but_deterministic_for_a_seed() {
    let tie = esv(&[(Sadness, 0.5), (Anger, 0.5), (Fear, 0.5), (Happiness, 0.2)]);
    let picks: std::collections::HashSet<Mode> =
        (0..64).map(|seed| select_mode(&tie, 0.1, seed)).collect();
    assert!(
        picks.len() >= 2,
        "different seeds choose different pairs: {picks:?}"
    );
    for p in &picks {
        let Mode::Blend(a, b) = *p else {
            panic!("{p:?}")
        };
        assert!([Sadness, Anger, Fear].contains(&a) && [Sadness, Anger, Fear].contains(&b));
    }
    for seed in 0..64 {
        assert_eq!(select_mode(&tie, 0.1, seed), select_mode(&tie, 0.1, seed));
    }
    // A tie for second place only: the first is always kept.
    let second = esv(&[(Happiness, 0.9), (Anger, 0.4), (Disgust, 0.4)]);
    for seed in 0..32 {
        let Mode::Blend(a, b) = select_mode(&second, 0.1, seed) else {
            panic!()
        };
        assert!(a == Happiness || b == Happiness);
    }
    // The default seed is fixed.
    let s = System::default();
    assert_eq!(s.config().seed, expression::DEFAULT_SEED);
    assert_eq!(
        s.select_mode(&tie),
        select_mode(&tie, 0.1, expression::DEFAULT_SEED)
    );
}

#[test]
pub(crate) fn threshold_is_configurable() {
    let rb = RuleBase::embedded();
    let s = System::new(
        &rb,
        Config {
            threshold: 0.3,
            ..Config::default()
        },
    );
    assert_eq!(s.select_mode(&esv(&[(Anger, 0.25)])), Mode::Neutral);
    assert_eq!(
        s.select_mode(&esv(&[(Anger, 0.35), (Fear, 0.25)])),
        Mode::Single(Anger)
    );
}
