//! What each emotion and blend shows, and outputs continuous within a mode.

use super::{esv, system};
use expression::{Emotion, Esv, Fmcv, Mode, Muscle, Region, RuleBase, System, TableKind};
use Emotion::{Anger, Disgust, Fear, Happiness, Sadness, Surprise};

// ---- content ------------------------------------------------------------------

#[test]
pub(crate) fn each_emotion_uses_the_muscles_facs_gives_it() {
    use Muscle::{
        CorrugatorSupercilii, DepressorGlabellae, DepressorLabii, DepressorSupercilii,
        FrontalisLateralis, FrontalisMedialis, Jaw, LevatorLabiiNasi, LevatorLabiiSuperioris,
        LevatorPalpebraeSuperioris, Mentalis, OrbicularisOculiOrbitalis,
        OrbicularisOculiPalpebralis, OrbicularisOris, Risorius, Triangularis, ZygomaticMajor,
    };
    let rb = RuleBase::embedded();
    // docs/src/reference/emotions.md, main muscles (the paper's choice for sadness).
    let main: [(Emotion, &[Muscle]); 6] = [
        (
            Sadness,
            &[
                FrontalisMedialis,
                DepressorSupercilii,
                CorrugatorSupercilii,
                DepressorGlabellae,
                Triangularis,
            ],
        ),
        (Happiness, &[ZygomaticMajor, OrbicularisOculiOrbitalis]),
        (
            Anger,
            &[
                DepressorSupercilii,
                CorrugatorSupercilii,
                DepressorGlabellae,
                LevatorPalpebraeSuperioris,
                OrbicularisOculiPalpebralis,
                OrbicularisOris,
            ],
        ),
        (
            Fear,
            &[
                FrontalisMedialis,
                FrontalisLateralis,
                CorrugatorSupercilii,
                LevatorPalpebraeSuperioris,
                Risorius,
                Jaw,
            ],
        ),
        (
            Disgust,
            &[
                LevatorLabiiNasi,
                LevatorLabiiSuperioris,
                Triangularis,
                DepressorLabii,
                Mentalis,
            ],
        ),
        (
            Surprise,
            &[
                FrontalisMedialis,
                FrontalisLateralis,
                LevatorPalpebraeSuperioris,
                Jaw,
            ],
        ),
    ];
    let s = system();
    for (e, muscles) in main {
        let cols = &rb.table(TableKind::Single(e)).columns();
        let x = s.evaluate(&Esv::single(e, 0.9).unwrap());
        for m in muscles {
            assert!(cols.contains(m), "{e} lacks {m}");
            assert!(
                x.fmcv.get(*m) > 0.2,
                "{e} at 0.9 barely moves {m}: {}",
                x.fmcv.get(*m)
            );
        }
    }
}

#[test]
pub(crate) fn each_blend_splits_the_face_by_region() {
    let rb = RuleBase::embedded();
    for (a, b) in Emotion::pairs() {
        let t = rb.table(TableKind::Blend(a, b));
        assert_eq!(t.rows().len(), 25);
        // Each column's term depends on exactly one of the two emotions.
        let mut owner = Vec::new();
        for (c, m) in t.columns().iter().enumerate() {
            let cell = |i: usize, j: usize| {
                t.rows()
                    .iter()
                    .find(|r| r.intensity() == [i, j])
                    .unwrap()
                    .cells()[c]
            };
            let on_a = (0..5).all(|i| (0..5).all(|j| cell(i, j) == cell(i, 0)));
            let on_b = (0..5).all(|i| (0..5).all(|j| cell(i, j) == cell(0, j)));
            assert!(
                on_a ^ on_b,
                "blend {a}+{b}: column {m} must follow exactly one emotion"
            );
            owner.push((*m, if on_a { a } else { b }));
        }
        // The brows go to one emotion and the mouth to the other.
        let of = |r: Region| -> Vec<Emotion> {
            let mut v: Vec<Emotion> = owner
                .iter()
                .filter(|(m, _)| m.region() == r)
                .map(|&(_, e)| e)
                .collect();
            v.dedup();
            v
        };
        let mouth = of(Region::Mouth);
        let upper: Vec<Emotion> = of(Region::Brows)
            .into_iter()
            .chain(of(Region::Eyes))
            .collect();
        assert!(
            !upper.is_empty() && !mouth.is_empty(),
            "blend {a}+{b} uses both regions"
        );
        assert!(
            upper.iter().all(|e| *e == upper[0]),
            "blend {a}+{b}: brows and eyes follow one emotion"
        );
        let lower_owner = mouth.iter().find(|e| **e != upper[0]);
        assert!(
            lower_owner.is_some(),
            "blend {a}+{b}: the mouth shows the other emotion"
        );
    }
    // The three blends the paper describes.
    let upper_of = |a: Emotion, b: Emotion| {
        let s = system();
        let x = s.evaluate(&esv(&[(a, 0.8), (b, 0.8)]));
        (
            x.fmcv.get(Muscle::CorrugatorSupercilii),
            x.fmcv.get(Muscle::FrontalisLateralis),
            x.fmcv.get(Muscle::ZygomaticMajor),
            x.fmcv.get(Muscle::LevatorLabiiNasi),
        )
    };
    let (corr, _, _, nose) = upper_of(Anger, Disgust);
    assert!(corr > 0.5 && nose > 0.5, "anger brows, disgust nose");
    let (_, outer, smile, _) = upper_of(Happiness, Surprise);
    assert!(outer > 0.5 && smile > 0.5, "surprise brows, happy mouth");
}

// ---- continuity -----------------------------------------------------------------

pub(crate) fn max_step(
    s: &System,
    make: impl Fn(f64) -> Esv,
    from: f64,
    to: f64,
    mode: Mode,
) -> f64 {
    let mut scratch = s.scratch();
    let steps = ((to - from) / 1e-4).round() as usize;
    let mut prev: Option<Fmcv> = None;
    let mut worst = 0.0f64;
    for i in 0..=steps {
        let x = from + (to - from) * i as f64 / steps as f64;
        let out = s.evaluate_with(&make(x), &mut scratch);
        assert_eq!(out.mode, mode, "mode changed at {x}");
        if let Some(p) = prev {
            for (m, v) in out.fmcv.iter() {
                worst = worst.max((v - p.get(m)).abs());
            }
        }
        prev = Some(out.fmcv);
    }
    worst
}

#[test]
pub(crate) fn outputs_are_continuous_within_a_mode() {
    let s = system();
    for e in Emotion::ALL {
        let w = max_step(
            &s,
            |x| Esv::single(e, x).unwrap(),
            0.1 + 1e-4,
            1.0,
            Mode::Single(e),
        );
        assert!(w <= 0.01, "{e}: step {w}");
    }
    for (a, b) in Emotion::pairs() {
        for other in [0.15, 0.3, 0.5, 0.75, 1.0] {
            let wa = max_step(
                &s,
                |x| esv(&[(a, x), (b, other)]),
                0.1 + 1e-4,
                1.0,
                Mode::Blend(a, b),
            );
            let wb = max_step(
                &s,
                |x| esv(&[(a, other), (b, x)]),
                0.1 + 1e-4,
                1.0,
                Mode::Blend(a, b),
            );
            assert!(
                wa <= 0.01 && wb <= 0.01,
                "{a}+{b} at {other}: steps {wa} {wb}"
            );
        }
    }
}
