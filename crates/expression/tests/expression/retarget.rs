//! Action units, ARKit weights, explanations, no panics, and a performance end to end.

use super::time::examples;
use super::{edge_or_any, esv, system};
use expression::{DisplayRules, Timeline, VisemeTrack};
use expression::{Emotion, Esv, Fmcv, Muscle, System};
use proptest::prelude::{any, prop, prop_assert, prop_assert_eq, proptest, ProptestConfig};
use Emotion::{Anger, Disgust, Fear, Happiness, Sadness, Surprise};

// ---- retargeting to action units and ARKit ---------------------------------

use expression::{action_unit, action_units, arkit, ARKIT};

#[test]
pub(crate) fn each_basic_emotion_shows_its_emfacs_action_units_strongest() {
    // EMFACS prototypes (docs/src/reference/emotions.md). Sadness also has AU6: the
    // paper's Table 2 drives orbicularis oculi orbitalis as strongly as the
    // brows. Fear leaves out AU7, as some sources do. AU23 and AU24 come
    // from one muscle and count as one.
    let cases: [(Emotion, &[&str]); 6] = [
        (Happiness, &["AU6", "AU12"]),
        (Sadness, &["AU1", "AU4", "AU6", "AU15"]),
        (Surprise, &["AU1", "AU2", "AU5", "AU26"]),
        (Fear, &["AU1", "AU2", "AU4", "AU5", "AU20", "AU26"]),
        (Anger, &["AU4", "AU5", "AU7", "AU23", "AU24"]),
        (Disgust, &["AU9", "AU10", "AU15", "AU16", "AU17"]),
    ];
    let s = system();
    for (e, proto) in cases {
        let f = s.evaluate(&esv(&[(e, 0.9)])).fmcv;
        let mut aus = action_units(&f).to_vec();
        aus.sort_by(|a, b| b.1.total_cmp(&a.1));
        let k = proto.len().min(4);
        for (name, v) in &aus[..k] {
            assert!(
                proto.contains(name),
                "{e}: {name} = {v} ranks in the top {k}: {aus:?}"
            );
        }
        for name in proto {
            assert!(
                action_unit(&f, name).unwrap() > 0.2,
                "{e}: {name} is weak: {aus:?}"
            );
        }
    }
}

#[test]
pub(crate) fn arkit_weights_say_what_the_face_shows() {
    let s = system();
    let w = |e: Emotion, name: &str| {
        let f = s.evaluate(&esv(&[(e, 0.9)])).fmcv;
        arkit(&f).into_iter().find(|(n, _)| *n == name).unwrap().1
    };
    assert_eq!(ARKIT.len(), 52);
    let unique: std::collections::HashSet<_> = ARKIT.iter().collect();
    assert_eq!(unique.len(), 52);
    // The shapes the tracker reads strongly on each emotion's face.
    assert!(w(Happiness, "mouthSmileLeft") > 0.6 && w(Happiness, "mouthSmileRight") > 0.6);
    assert!(w(Sadness, "browInnerUp") > 0.4);
    assert!(w(Sadness, "mouthFrownLeft") > 0.1);
    assert!(w(Surprise, "jawOpen") > 0.3 && w(Surprise, "eyeWideLeft") > 0.05);
    // The face is symmetric, so are the weights.
    for e in Emotion::ALL {
        for name in ARKIT.iter().filter(|n| n.ends_with("Left")) {
            let right = name.replace("Left", "Right");
            assert!((w(e, name) - w(e, &right)).abs() < 1e-9, "{name}");
        }
    }
    // Happiness's cheek raise narrows the eyes (AU6, the Duchenne smile).
    assert!(w(Happiness, "eyeSquintLeft") > 0.2);
    // Shapes the tracker does not read or no muscle makes, and neutral,
    // stay 0.
    assert_eq!(w(Disgust, "noseSneerLeft"), 0.0);
    assert_eq!(w(Happiness, "cheekSquintLeft"), 0.0);
    assert_eq!(w(Surprise, "tongueOut"), 0.0);
    assert_eq!(w(Happiness, "jawLeft"), 0.0);
    assert!(arkit(&Fmcv::NEUTRAL).iter().all(|(_, v)| *v == 0.0));
    assert!(action_units(&Fmcv::NEUTRAL).iter().all(|(_, v)| *v == 0.0));
}

// ---- explanations -------------------------------------------------------------

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The explanation reproduces the FMCV: the weighted sum of its
    /// collections' centroids, clamped, is the FMCV to 1e-12, in every mode
    /// and under both selections; every rule it lists as fired concludes
    /// with a term whose activation is at least the rule's.
    #[test]
    fn an_explanation_reproduces_the_fmcv(
        v in proptest::array::uniform6(edge_or_any()),
        strict in any::<bool>(),
    ) {
        let s = if strict { system() } else { System::default() };
        let esv = Esv::new(v).unwrap();
        let x = s.explain(&esv);
        prop_assert_eq!(x.fmcv, s.evaluate(&esv).fmcv);
        prop_assert_eq!(x.mode, s.evaluate(&esv).mode);
        for (k, m) in Muscle::ALL.iter().enumerate() {
            let mut acc = 0.0;
            for p in &x.parts {
                acc += p.weight * p.value(k);
            }
            let want = x.fmcv.get(*m);
            prop_assert!((acc.clamp(0.0, 1.0) - want).abs() <= 1e-12, "{m}: {acc} vs {want}");
        }
        for p in &x.parts {
            let engine = s.engine(p.kind);
            for (r, fired) in engine.rules().iter().zip(&p.engine.rules) {
                if fired.activation > 0.0 {
                    for c in &r.consequents {
                        prop_assert!(p.engine.outputs[c.output].term_activations[c.term] >= fired.activation);
                    }
                }
            }
        }
        let weights: f64 = x.parts.iter().map(|p| p.weight).sum();
        prop_assert!(weights <= 1.0 + 1e-12);
        if x.above.is_empty() {
            prop_assert!(x.parts.is_empty());
        }
    }
}

// ---- no panics on any input -------------------------------------------------

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn parsers_never_panic_on_arbitrary_text(text in "(\\PC|\\n){0,200}") {
        let _ = Timeline::parse(&text, "t.toml");
        let _ = DisplayRules::parse(&text, "r.toml");
        let _ = VisemeTrack::parse(&text, "v.txt");
    }

    #[test]
    fn parsers_never_panic_on_near_valid_files(
        time in prop::num::f64::ANY,
        value in prop::num::f64::ANY,
        name in "[a-z]{0,9}",
        kind in "(linear|ease-in-out|hold|cubic)",
    ) {
        let t = format!("[[key]]\ntime = {time:?}\n{name} = {value:?}\ninterp = \"{kind}\"\n[[episode]]\nemotion = \"{name}\"\nonset = {time:?}\napex = {value:?}\noffset = 1.0\npeak = {value:?}\n");
        let _ = Timeline::parse(&t, "t.toml");
        let r = format!("[[rule]]\nemotion = \"{name}\"\nkind = \"mask\"\nwith = \"fear\"\nintensity = {value:?}\nabove = {time:?}\n");
        let _ = DisplayRules::parse(&r, "r.toml");
        let v = format!("{time:?} {name}\n{value:?} aa\n");
        let _ = VisemeTrack::parse(&v, "v.txt");
    }
}

/// The performance chain is felt -> display rules -> rules -> speech, the
/// same values as running the steps by hand, frame by frame.
#[test]
pub(crate) fn a_performance_is_display_rules_then_the_rules_then_speech() {
    use expression::{DisplayRules, Performer, Timeline, VisemeTrack};
    let system = System::default();
    let display = DisplayRules::load(&examples().join("display-rules.toml")).unwrap();
    let track = VisemeTrack::load(&examples().join("visemes.txt")).unwrap();
    let timeline = Timeline::load(&examples().join("timeline.toml")).unwrap();
    let performer = Performer::new(&system)
        .with_display(Some(&display))
        .with_visemes(Some(&track));
    let frames = performer.timeline(&timeline, 10.0);
    assert_eq!(frames.len(), timeline.frame_times(10.0).len());
    let mut spoke = false;
    for p in &frames {
        let felt = timeline.sample(p.time);
        let displayed = display.apply(&felt);
        let x = system.evaluate(&displayed);
        assert_eq!(p.felt, felt);
        assert_eq!(p.displayed, displayed);
        assert_eq!(p.expression.fmcv, x.fmcv);
        assert_eq!(p.fmcv, track.apply(&x.fmcv, p.time));
        assert_eq!(p.speech, track.weight(p.time));
        spoke |= p.speech > 0.0 && p.fmcv != x.fmcv;
    }
    assert!(spoke, "the viseme track changes some frame's mouth");
    // Without display rules or speech, a performance is the rule system.
    let plain = Performer::new(&system).show(&timeline.sample(2.0));
    assert_eq!(plain.fmcv, system.evaluate(&timeline.sample(2.0)).fmcv);
    assert_eq!(plain.speech, 0.0);
}

/// Speech in ARKit: rounded vowels pucker and funnel the lips (not press
/// them), bilabials close and press them, the jaw follows the spoken jaw;
/// before and after speech the weights are the emotion's.
#[test]
pub(crate) fn arkit_speech_rounds_closes_and_presses_the_lips() {
    use expression::{Performer, SPEECH_ARKIT};
    let s = system();
    let track = VisemeTrack::parse("1.0 sil\n1.1 ou\n1.5 sil\n1.7 PP\n2.0 sil\n", "t").unwrap();
    let p = Performer::new(&s).with_visemes(Some(&track));
    let felt = esv(&[(Happiness, 0.6)]);
    let at = |t: f64| {
        let f = p.perform(&felt, t, &mut s.scratch());
        let w = f.arkit();
        let get = |name: &str| w.iter().find(|(n, _)| *n == name).unwrap().1;
        (
            get("mouthPucker"),
            get("mouthFunnel"),
            get("mouthClose"),
            get("mouthPressLeft"),
            get("jawOpen"),
            get("mouthSmileLeft"),
            f,
        )
    };
    let (pucker, funnel, _, press, _, smile, f) = at(1.3);
    assert!(
        f.speech == 1.0 && pucker > 0.6 && funnel > 0.25,
        "ou: pucker {pucker}, funnel {funnel}"
    );
    assert!(press < 0.1, "ou presses the lips: {press}");
    assert!(smile > 0.2, "the smile stays while talking: {smile}");
    let (_, _, close, press, _, _, _) = at(1.85);
    assert!(
        close > 0.25 && press > 0.3,
        "PP: close {close}, press {press}"
    );
    // Silence far from speech: the emotion's weights, exactly.
    let (.., f) = at(5.0);
    assert_eq!(f.speech, 0.0);
    assert_eq!(f.arkit(), arkit(&s.evaluate(&felt).fmcv));
    // Only the speech-owned shapes differ from arkit(spoken FMCV).
    let (.., f) = at(1.3);
    for ((name, a), (_, b)) in f.arkit().iter().zip(arkit(&f.fmcv)) {
        if !SPEECH_ARKIT.contains(name) {
            assert_eq!(*a, b, "{name}");
        }
    }
}

/// `jawOpen` and AU26 share one calibration: for the jaw alone they are
/// equal, full at `JAW_DROP`, and AU27 takes over beyond it.
#[test]
pub(crate) fn jaw_open_and_au26_agree() {
    use expression::JAW_DROP;
    for jaw in [0.0, 0.1, 0.35, JAW_DROP, 0.85, 1.0] {
        let f = Fmcv::NEUTRAL.with(Muscle::Jaw, jaw).unwrap();
        let open = arkit(&f)
            .into_iter()
            .find(|(n, _)| *n == "jawOpen")
            .unwrap()
            .1;
        let au26 = action_unit(&f, "AU26").unwrap();
        assert!(
            (open - au26).abs() < 1e-12,
            "jaw {jaw}: jawOpen {open}, AU26 {au26}"
        );
        assert!((au26 - (jaw / JAW_DROP).min(1.0)).abs() < 1e-12);
        assert_eq!(action_unit(&f, "AU27").unwrap() > 0.0, jaw > JAW_DROP);
    }
}

#[test]
pub(crate) fn arkit_with_motion_sets_the_lids_and_eyes_and_keeps_the_squint() {
    use expression::arkit_with_motion;
    use model::Motion;
    let s = system();
    let f = s.evaluate(&esv(&[(Happiness, 0.9)])).fmcv;
    let base = arkit(&f);
    let get = |ws: &[(&str, f64); 52], name: &str| ws.iter().find(|(n, _)| *n == name).unwrap().1;
    let squint = get(&base, "eyeSquintLeft");
    assert!(squint > 0.2, "the smile's squint: {squint}");
    // A blink closes the upper lids; the smile's lid tightening stays
    // (ARKit's eyeSquint is the lower lid and cheek, not the blink).
    let shut = arkit_with_motion(
        base,
        &Motion {
            blink: 1.0,
            ..Motion::REST
        },
    );
    for side in ["Left", "Right"] {
        assert_eq!(get(&shut, &format!("eyeBlink{side}")), 1.0);
        assert_eq!(
            get(&shut, &format!("eyeSquint{side}")),
            get(&base, &format!("eyeSquint{side}"))
        );
    }
    // A slight blink never opens lids the muscles close more.
    let lid = get(&base, "eyeBlinkLeft");
    assert!(lid > 0.01, "the smile's lid: {lid}");
    let slight = arkit_with_motion(
        base,
        &Motion {
            blink: lid / 2.0,
            ..Motion::REST
        },
    );
    assert_eq!(get(&slight, "eyeBlinkLeft"), lid);
    let more = arkit_with_motion(
        base,
        &Motion {
            blink: 0.5 + lid / 2.0,
            ..Motion::REST
        },
    );
    assert_eq!(get(&more, "eyeBlinkLeft"), 0.5 + lid / 2.0);
    // Gaze up and to the agent's left, at the rig's largest angles and at
    // half of them: eyeLook* carry the lids' follow of the gaze (Apple's
    // definition), so the squint is untouched.
    for k in [0.5, 1.0] {
        let m = Motion {
            gaze_yaw: 35.0 * k,
            gaze_pitch: 25.0 * k,
            ..Motion::REST
        };
        let look = arkit_with_motion(base, &m);
        for (name, want) in [
            ("eyeLookOutLeft", k),
            ("eyeLookInRight", k),
            ("eyeLookInLeft", 0.0),
            ("eyeLookOutRight", 0.0),
            ("eyeLookUpLeft", k),
            ("eyeLookUpRight", k),
            ("eyeLookDownLeft", 0.0),
            ("eyeLookDownRight", 0.0),
        ] {
            assert!(
                (get(&look, name) - want).abs() < 1e-12,
                "{name} at {k}: {}",
                get(&look, name)
            );
        }
        assert_eq!(get(&look, "eyeSquintLeft"), squint);
        let down = arkit_with_motion(
            base,
            &Motion {
                gaze_yaw: -35.0 * k,
                gaze_pitch: -25.0 * k,
                ..Motion::REST
            },
        );
        assert!(
            (get(&down, "eyeLookDownLeft") - k).abs() < 1e-12
                && (get(&down, "eyeLookInLeft") - k).abs() < 1e-12
        );
    }
    // Beyond the rig's range the shapes stop at 1.
    let far = arkit_with_motion(
        base,
        &Motion {
            gaze_pitch: -90.0,
            blink: 3.0,
            ..Motion::REST
        },
    );
    assert_eq!(get(&far, "eyeLookDownLeft"), 1.0);
    assert_eq!(get(&far, "eyeBlinkRight"), 1.0);
}
