//! Agent styles: the identity, the built-ins, the file's errors, and the
//! fit that learns a style back from its own examples.

use expression::style::fit::{fit, Example, FitOptions, Shown};
use expression::{Emotion, Esv, Muscle, RuleBase, Style, System, BUILT_IN_STYLES};

fn smooth() -> System {
    System::new(&RuleBase::embedded(), expression::Config::default())
}

/// Seeded ESVs: one or two emotions at random intensities (half of them
/// blends), for examples.
fn esvs(n: usize, seed: u64) -> Vec<Esv> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let a = (next() * 6.0) as usize % 6;
            let mut e = Esv::NEUTRAL
                .with(Emotion::ALL[a], 0.15 + 0.85 * next())
                .unwrap();
            if k % 2 == 1 {
                let b = (a + 1 + (next() * 5.0) as usize % 5) % 6;
                e = e.with(Emotion::ALL[b], 0.15 + 0.8 * next()).unwrap();
            }
            e
        })
        .collect()
}

/// What `system` shows for each ESV, as FMCV examples.
fn examples(system: &System, esvs: &[Esv]) -> Vec<Example> {
    esvs.iter()
        .map(|e| Example {
            esv: *e,
            shown: Shown::Fmcv(system.evaluate(e).fmcv.iter().collect()),
        })
        .collect()
}

/// The paper style is the identity, exactly: the same FMCVs bit for bit.
#[test]
pub(crate) fn the_paper_style_changes_nothing() {
    let plain = smooth();
    let styled = smooth().with_style(Style::built_in("paper").unwrap());
    assert!(styled.style().is_none());
    for e in esvs(200, 3) {
        assert_eq!(plain.evaluate(&e), styled.evaluate(&e));
    }
}

/// The built-ins parse, say what they are, and change the face as their
/// names say: expressive contracts more, reserved less and never past its
/// ceiling, wry moves the left mouth corner more than the right.
#[test]
pub(crate) fn the_built_in_styles_do_what_they_say() {
    let e = Esv::NEUTRAL.with(Emotion::Happiness, 0.5).unwrap();
    let base = smooth().evaluate(&e).fmcv.get(Muscle::ZygomaticMajor);
    let of = |name: &str| {
        let s = Style::built_in(name).unwrap();
        assert_eq!(s.name, name);
        smooth().with_style(s)
    };
    assert!(
        of("expressive")
            .evaluate(&e)
            .fmcv
            .get(Muscle::ZygomaticMajor)
            > base + 0.1
    );
    let reserved = of("reserved").evaluate(&Esv::NEUTRAL.with(Emotion::Happiness, 1.0).unwrap());
    assert!(
        reserved.fmcv.values().iter().all(|&v| v <= 0.6 + 1e-12),
        "{reserved:?}"
    );
    let wry = of("wry");
    let p = expression::Performer::new(&wry).show(&e);
    let (l, r) = p.sides.expect("wry is asymmetric")[Muscle::ZygomaticMajor.index()];
    assert!(l > r + 0.2, "left {l}, right {r}");
    for name in BUILT_IN_STYLES {
        let s = Style::built_in(name).unwrap();
        // What `style show` writes reads back as the same style.
        assert_eq!(
            Style::parse(&s.to_toml(), "shown.toml").unwrap(),
            s,
            "{name}"
        );
    }
}

/// Style files: every mistake a located error naming the field and what
/// would be valid.
#[test]
pub(crate) fn bad_style_files_are_located_errors() {
    for (text, at, says) in [
        (
            "[emotion.joy]\ngain = 2",
            "s.toml:1:1",
            "unknown emotion; expected one of sadness",
        ),
        (
            "[emotion.anger]\ngain = -1",
            "s.toml:2:8: emotion.anger.gain",
            "expected a gain from 0 to 10",
        ),
        (
            "[muscle.zygomatic_major]\nceiling = 2",
            "s.toml:2:11: muscle.zygomatic_major.ceiling",
            "a ceiling from 0 to 1",
        ),
        (
            "[muscle.jaw]\nasymmetry = 0.5",
            "s.toml:2:13: muscle.jaw.asymmetry",
            "only paired muscles",
        ),
        (
            "[muscle.nose]\ngain = 1",
            "s.toml:1:1",
            "unknown muscle; expected one of zygomatic_major",
        ),
        (
            "selection = \"mixed\"",
            "s.toml:1:13: selection",
            "expected one of smooth, top-two, single",
        ),
        (
            "[timing]\nrise = 100",
            "s.toml:2:8: timing.rise",
            "seconds from 0 to 60",
        ),
        ("colour = 3", "s.toml:1:1", "unknown field `colour`"),
        (
            "[emotion.anger]\nbreakpoints = [0.0, 0.5, 0.4, 0.8, 1.0]",
            "s.toml:2:15: emotion.anger.breakpoints",
            "strictly increasing in [0, 1]",
        ),
        (
            "[emotion.anger]\nbreakpoints = [0.0, 0.5, 1.0]",
            "s.toml:2:15: emotion.anger.breakpoints",
            "the five intensity sets' peaks",
        ),
        (
            "[emotion.fear]\ngain = \"big\"",
            "s.toml:2:8",
            "invalid type",
        ),
    ] {
        let e = Style::parse(text, "s.toml").unwrap_err().to_string();
        assert!(e.starts_with(at) && e.contains(says), "{text}: {e}");
    }
    let e = Style::load("shy").unwrap_err().to_string();
    assert!(
        e.contains("no such style") && e.contains("paper, expressive, reserved, wry"),
        "{e}"
    );
}

/// A hidden style's own examples are fitted back: 200 examples, a fifth
/// held out, to a hold-out MAE of at most 0.01 per muscle.
#[test]
pub(crate) fn a_style_is_fitted_back_from_its_examples() {
    let mut hidden = Style::paper();
    hidden.name = "hidden".into();
    for (i, (g, gm)) in [
        (1.3, 0.8),
        (0.8, 1.4),
        (1.5, 1.0),
        (1.0, 0.7),
        (0.7, 1.2),
        (1.2, 1.1),
    ]
    .into_iter()
    .enumerate()
    {
        (hidden.emotions[i].gain, hidden.emotions[i].gamma) = (g, gm);
    }
    for (k, m) in hidden.muscles.iter_mut().enumerate() {
        m.gain = 0.7 + 0.05 * (k % 9) as f64;
        m.ceiling = if k % 4 == 0 { 0.7 } else { 1.0 };
    }
    let shown = smooth().with_style(hidden.clone());
    let ex = examples(&shown, &esvs(200, 11));
    let f = fit(&smooth(), &Style::paper(), &ex, FitOptions::default());
    let held = f.holdout.unwrap();
    assert_eq!((f.train_count, f.holdout_count), (160, 40));
    assert!(
        held <= 0.01,
        "hold-out MAE {held} (train {}, before {:?})",
        f.train,
        f.holdout_before
    );
    assert!(f.holdout_before.unwrap() > 0.05, "{:?}", f.holdout_before);
}

/// Examples from `paper` give back the identity, exactly.
#[test]
pub(crate) fn paper_examples_fit_to_the_identity() {
    let ex = examples(&smooth(), &esvs(120, 5));
    let f = fit(&smooth(), &Style::paper(), &ex, FitOptions::default());
    assert_eq!(f.train, 0.0);
    assert!(f.style.is_identity(), "{:?}", f.style);
}

/// A style's time and manner: shown emotions follow a step through the
/// rise and fall lag; a mood shows at rest; a blink rate of 0 stops the
/// spontaneous blinks.
#[test]
pub(crate) fn timing_mood_and_liveliness() {
    use expression::{Liveliness, Performer, Timeline};
    let t = Timeline::parse(
        "[[key]]\ntime = 0.0\nhappiness = 0.0\n[[key]]\ntime = 0.98\nhappiness = 0.0\n[[key]]\ntime = 1.0\nhappiness = 1.0\n[[key]]\ntime = 4.0\nhappiness = 1.0\n[[key]]\ntime = 4.02\nhappiness = 0.0\n[[key]]\ntime = 8.0\nhappiness = 0.0\n",
        "t.toml",
    )
    .unwrap();
    let mut slow = Style::paper();
    (slow.rise, slow.fall) = (0.5, 2.0);
    let sys = smooth().with_style(slow);
    let frames = Performer::new(&sys).timeline(&t, 50.0);
    let at = |time: f64| {
        frames
            .iter()
            .find(|f| (f.time - time).abs() < 1e-9)
            .unwrap()
            .felt
            .get(Emotion::Happiness)
    };
    // One time constant after the rise: 1 - 1/e of the way.
    let k = 1.0 - (-1.0f64).exp();
    assert!((at(1.5) - k).abs() < 0.03, "{}", at(1.5));
    assert!(at(3.9) > 0.98);
    // The fall is four times slower.
    assert!(
        (at(6.0) - at(4.0) * (-1.0f64).exp()).abs() < 0.03,
        "{} {}",
        at(4.0),
        at(6.0)
    );
    // Without the lag the step is at once.
    let plain = Performer::new(&smooth()).timeline(&t, 50.0);
    assert_eq!(
        plain
            .iter()
            .find(|f| (f.time - 1.5).abs() < 1e-9)
            .unwrap()
            .felt
            .get(Emotion::Happiness),
        1.0
    );

    let mut glad = Style::paper();
    glad.emotions[Emotion::Happiness.index()].mood = 0.3;
    let rest = smooth().with_style(glad).evaluate(&Esv::NEUTRAL);
    assert!(rest.fmcv.get(Muscle::ZygomaticMajor) > 0.05, "{rest:?}");

    let mut still = Style::paper();
    still.blink_rate = 0.0;
    let long = Timeline::parse("[[key]]\ntime = 0.0\n[[key]]\ntime = 30.0\n", "t.toml").unwrap();
    let blinks = |s: &System| {
        Performer::new(s)
            .with_liveliness(Liveliness::default(), 1)
            .timeline(&long, 25.0)
            .iter()
            .filter(|f| f.motion.blink > 0.9)
            .count()
    };
    // (Blinks that go with gaze shifts stay: the rate scales the
    // spontaneous ones.)
    let (base, slowed) = (blinks(&smooth()), blinks(&smooth().with_style(still)));
    assert!(
        base > 10 && 4 * slowed < base,
        "{base} blink frames, {slowed} with blink_rate 0"
    );
}

/// A style's breakpoints move the intensity sets: with "medium" peaking
/// at 0.4, anger at 0.4 fires what 0.5 fires in the paper (medium at
/// degree 1 alone), so the face is the same; the rule base's own peaks as
/// breakpoints change nothing; and `style show` writes them back.
#[test]
pub(crate) fn breakpoints_move_the_intensity_sets() {
    let styled = |text: &str| smooth().with_style(Style::parse(text, "s.toml").unwrap());
    let early = styled("[emotion.anger]\nbreakpoints = [0.0, 0.2, 0.4, 0.7, 1.0]");
    let at = |system: &System, x: f64| {
        system
            .evaluate(&Esv::NEUTRAL.with(Emotion::Anger, x).unwrap())
            .fmcv
    };
    assert_eq!(at(&early, 0.4), at(&smooth(), 0.5));
    assert_ne!(at(&early, 0.5), at(&smooth(), 0.5));
    // Happiness has the rule base's sets: unchanged.
    let h = Esv::NEUTRAL.with(Emotion::Happiness, 0.6).unwrap();
    assert_eq!(early.evaluate(&h).fmcv, smooth().evaluate(&h).fmcv);
    let same = styled("[emotion.anger]\nbreakpoints = [0.0, 0.25, 0.5, 0.75, 1.0]");
    for e in esvs(300, 7) {
        let (a, b) = (same.evaluate(&e).fmcv, smooth().evaluate(&e).fmcv);
        for (x, y) in a.values().iter().zip(b.values()) {
            assert!((x - y).abs() < 1e-12, "{e:?}: {a:?} {b:?}");
        }
    }
    let style = Style::parse(
        "[emotion.anger]\nbreakpoints = [0.0, 0.2, 0.4, 0.7, 1.0]",
        "s.toml",
    )
    .unwrap();
    let back = Style::parse(&style.to_toml(), "again.toml").unwrap();
    assert_eq!(back.emotions, style.emotions);
}
