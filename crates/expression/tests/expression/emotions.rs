//! Emotions beyond the six: the built-in set, the paper's faces kept
//! exactly, and the blend rule by region.

use expression::{Emotion, EmotionSet, Esv, Muscle, RuleBase, System};

fn felt(set: &EmotionSet, pairs: &[(&str, f64)]) -> expression::Felt {
    let pairs: Vec<(String, f64)> = pairs.iter().map(|(n, x)| (n.to_string(), *x)).collect();
    set.felt(&pairs).unwrap()
}

/// With no declared emotion above the threshold the face is the system's
/// own, bit for bit; the built-in set declares five.
#[test]
pub(crate) fn the_six_alone_are_the_paper_s_faces() {
    let system = System::new(&RuleBase::embedded(), expression::Config::default());
    let set = EmotionSet::built_in();
    assert_eq!(
        set.names()[6..],
        ["pain", "contempt", "embarrassment", "pride", "amusement"]
    );
    for (e, x) in [
        (Emotion::Anger, 0.7),
        (Emotion::Happiness, 0.4),
        (Emotion::Surprise, 1.0),
    ] {
        let f = felt(&set, &[(e.id(), x), ("pain", 0.05)]);
        let shown = set.show(&system, &f);
        let esv = Esv::NEUTRAL.with(e, x).unwrap();
        assert_eq!(shown.fmcv, system.evaluate(&esv).fmcv);
        assert!(shown.sides.is_none());
    }
}

/// Two emotions: each region from the one that holds it, else the
/// stronger's; the declared emotions move the head, the lids, one side.
#[test]
pub(crate) fn blends_take_each_region_from_its_holder() {
    let system = System::default();
    let set = EmotionSet::built_in();
    // Pain holds the brows and eyes, surprise the brows and the mouth:
    // the brows are the stronger's (pain), the eyes pain's, the mouth
    // surprise's.
    let both = set.show(&system, &felt(&set, &[("pain", 0.8), ("surprise", 0.6)]));
    let pain = set.show(&system, &felt(&set, &[("pain", 0.8)]));
    let surprise = system.single(Emotion::Surprise, 0.6);
    assert_eq!(both.emotions, ["pain", "surprise"]);
    for m in Muscle::ALL {
        let want = match m.region() {
            expression::Region::Mouth => surprise[m.index()],
            _ => pain.fmcv.get(m),
        };
        assert!(
            (both.fmcv.get(m) - want).abs() < 1e-12,
            "{m:?}: {} vs {want}",
            both.fmcv.get(m)
        );
    }
    assert!(pain.motion.blink > 0.2);
    let shy = set.show(&system, &felt(&set, &[("embarrassment", 1.0)]));
    assert!(shy.motion.head_pitch < -10.0 && shy.motion.gaze_pitch < -10.0);
    let c = set.show(&system, &felt(&set, &[("contempt", 1.0)]));
    let (l, r) = c.sides.unwrap()[Muscle::ZygomaticMajor.index()];
    assert!(l > 0.5 && r == 0.0 && (c.fmcv.get(Muscle::ZygomaticMajor) - l / 2.0).abs() < 1e-12);
}
