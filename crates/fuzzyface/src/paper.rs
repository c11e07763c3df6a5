//! The paper's examples: the ESVs of Figures 5, 6 and 7.

use expression::{Emotion, Esv};

/// The ESVs of the paper's Figures 5-7.
pub fn paper_examples() -> Vec<(String, Esv)> {
    let one = |e: Emotion, v: f64| Esv::single(e, v).expect("valid");
    let mut v = vec![("fig5 neutral".to_string(), Esv::NEUTRAL)];
    for e in Emotion::ALL {
        v.push((format!("fig5 {e}"), one(e, 0.9)));
    }
    for x in [0.2, 0.4, 0.6, 0.8, 1.0] {
        v.push((format!("fig6 surprise {x:.1}"), one(Emotion::Surprise, x)));
    }
    let two = |a: Emotion, b: Emotion| {
        Esv::NEUTRAL
            .with(a, 0.8)
            .and_then(|e| e.with(b, 0.8))
            .expect("valid")
    };
    v.push((
        "fig7 anger+disgust".into(),
        two(Emotion::Anger, Emotion::Disgust),
    ));
    v.push((
        "fig7 happiness+surprise".into(),
        two(Emotion::Happiness, Emotion::Surprise),
    ));
    v
}
