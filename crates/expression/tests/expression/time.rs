//! Timelines, display rules and speech.

use super::esv;
use super::smooth::smooth;
use expression::{Emotion, Fmcv, Mode, Muscle, Region};
use Emotion::{Anger, Fear, Happiness, Sadness, Surprise};

// ---- timelines ------------------------------------------------------------

use expression::{combination, Combination, DisplayRules, Interp, Timeline, Viseme, VisemeTrack};

pub(crate) fn examples() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
pub(crate) fn timeline_keyframes_interpolate_per_segment() {
    let t = Timeline::parse(
        r#"
[[key]]
time = 0.0
anger = 0.0
[[key]]
time = 1.0
anger = 1.0
interp = "hold"
[[key]]
time = 2.0
anger = 0.0
interp = "ease-in-out"
[[key]]
time = 4.0
anger = 1.0
fear = 0.5
"#,
        "t.toml",
    )
    .unwrap();
    assert_eq!(t.duration, 4.0);
    assert_eq!(t.keys[2].interp, Interp::EaseInOut);
    let a = |x: f64| t.sample(x).get(Anger);
    assert!((a(0.25) - 0.25).abs() < 1e-12, "linear");
    assert_eq!(a(1.5), 1.0, "hold keeps the first value");
    assert_eq!(a(2.0), 0.0);
    assert!((a(2.5) - 0.15625).abs() < 1e-12, "ease-in-out at a quarter");
    assert!((a(3.0) - 0.5).abs() < 1e-12);
    assert_eq!(a(9.0), 1.0, "after the last key");
    // fear is named only at 4 s: held before it.
    assert_eq!(t.sample(0.0).get(Fear), 0.5);
    assert_eq!(t.sample(1.0).get(Sadness), 0.0);
    assert_eq!(t.frame_times(25.0).len(), 101);
}

#[test]
pub(crate) fn timeline_episodes_attack_sustain_decay() {
    let t = Timeline::parse(
        "[[episode]]\nemotion = \"fear\"\nonset = 1.0\napex = 2.0\noffset = 3.0\npeak = 0.8\n",
        "e.toml",
    )
    .unwrap();
    assert_eq!(t.duration, 4.0, "end defaults to offset + attack");
    let f = |x: f64| t.sample(x).get(Fear);
    assert_eq!(f(0.5), 0.0);
    assert!((f(1.5) - 0.4).abs() < 1e-12);
    assert_eq!(f(2.5), 0.8);
    assert!((f(3.5) - 0.4).abs() < 1e-12);
    assert_eq!(f(4.5), 0.0);
}

#[test]
pub(crate) fn the_example_timeline_parses_and_stays_in_range() {
    let t = Timeline::load(&examples().join("timeline.toml")).unwrap();
    assert_eq!(t.duration, 10.0);
    assert_eq!(t.episodes.len(), 2);
    let frames = t.frame_times(25.0);
    assert_eq!(frames.len(), 251);
    for x in frames {
        let e = t.sample(x);
        assert!(e.values().iter().all(|v| (0.0..=1.0).contains(v)));
    }
    assert!(t.sample(3.0).get(Surprise) > 0.8);
}

#[test]
pub(crate) fn bad_timelines_name_file_line_and_field() {
    for (text, want) in [
        (
            "[[key]]\ntime = 0.0\njoy = 0.5\n",
            "t.toml:3:1: key[0].joy: unknown field `joy`; a key takes time, interp and emotions: sadness, happiness, anger, fear, disgust, surprise",
        ),
        (
            "[[key]]\ntime = 1.0\n[[key]]\ntime = 0.5\n",
            "t.toml:4:8: key[1].time: time goes backwards",
        ),
        (
            "[[key]]\ntime = 0.0\nanger = 1.5\n",
            "t.toml:3:9: key[0].anger: 1.5 is out of range",
        ),
        ("[[key]\ntime = 0.0\n", "t.toml:1:"),
        (
            "[[episode]]\nemotion = \"joy\"\nonset = 0.0\napex = 1.0\noffset = 2.0\npeak = 0.5\n",
            "t.toml:2:11: episode[0].emotion: unknown emotion `joy`",
        ),
        (
            "[[episode]]\nemotion = \"fear\"\nonset = 2.0\napex = 1.0\noffset = 3.0\npeak = 0.5\n",
            "episode[0].apex: time goes backwards",
        ),
        (
            "[[key]]\ntime = 0.0\ninterp = \"cubic\"\n",
            "t.toml:3:10: unknown variant `cubic`, expected one of `linear`, `ease-in-out`, `hold`",
        ),
        ("", "the timeline is empty"),
    ] {
        let e = Timeline::parse(text, "t.toml").unwrap_err().to_string();
        assert!(e.contains(want), "{text:?}: {e}");
    }
    // A key at 0 alone is a still pose: one frame.
    let still = Timeline::parse("[[key]]\ntime = 0.0\nhappiness = 0.8\n", "t.toml").unwrap();
    assert_eq!(still.duration, 0.0);
    assert_eq!(still.frame_times(25.0), [0.0]);
    let e = Timeline::load(std::path::Path::new("/nonexistent/t.toml")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/t.toml"));
}

// ---- display rules ----------------------------------------------------------

pub(crate) fn rules(text: &str) -> DisplayRules {
    DisplayRules::parse(text, "r.toml").unwrap()
}

#[test]
pub(crate) fn each_display_rule_changes_the_displayed_esv_as_documented() {
    let felt = esv(&[(Anger, 0.6), (Fear, 0.3), (Sadness, 0.7)]);
    let shown =
        rules("[[rule]]\nemotion = \"fear\"\nkind = \"intensify\"\nfactor = 2.0\n").apply(&felt);
    assert!((shown.get(Fear) - 0.6).abs() < 1e-12);
    let capped =
        rules("[[rule]]\nemotion = \"anger\"\nkind = \"intensify\"\nfactor = 3.0\n").apply(&felt);
    assert_eq!(capped.get(Anger), 1.0);
    let down =
        rules("[[rule]]\nemotion = \"anger\"\nkind = \"deintensify\"\nfactor = 0.5\n").apply(&felt);
    assert!((down.get(Anger) - 0.3).abs() < 1e-12);
    assert_eq!(down.get(Sadness), 0.7, "other emotions untouched");
    let none = rules("[[rule]]\nemotion = \"anger\"\nkind = \"neutralize\"\n").apply(&felt);
    assert_eq!(none.get(Anger), 0.0);
    let masked = rules(
        "[[rule]]\nemotion = \"sadness\"\nkind = \"mask\"\nwith = \"happiness\"\nintensity = 0.4\n",
    )
    .apply(&felt);
    assert_eq!(masked.get(Sadness), 0.0);
    assert!((masked.get(Happiness) - 0.4).abs() < 1e-12);
    assert_eq!(felt.get(Sadness), 0.7, "the felt ESV is unchanged");
}

#[test]
pub(crate) fn the_example_profile_masks_sadness_with_a_smile_in_the_mouth() {
    let r = DisplayRules::load(&examples().join("display-rules.toml")).unwrap();
    assert_eq!(r.rules.len(), 2);
    let felt = esv(&[(Sadness, 0.8)]);
    let shown = r.apply(&felt);
    assert_eq!(shown.get(Sadness), 0.0);
    assert!((shown.get(Happiness) - 0.4).abs() < 1e-12);
    let s = smooth();
    let out = s.evaluate(&shown);
    assert_eq!(out.mode, Mode::Single(Happiness));
    assert!(out.fmcv.get(Muscle::ZygomaticMajor) > 0.3, "a smile");
    assert_eq!(out.fmcv.get(Muscle::FrontalisMedialis), 0.0, "no sad brows");
    // Below `above` the sadness shows; the soft gate is continuous.
    let low = r.apply(&esv(&[(Sadness, 0.3)]));
    assert_eq!(low.get(Sadness), 0.3);
    assert_eq!(low.get(Happiness), 0.0);
    let mid = r.apply(&esv(&[(Sadness, 0.5)]));
    assert!((mid.get(Sadness) - 0.25).abs() < 1e-12 && (mid.get(Happiness) - 0.2).abs() < 1e-12);
}

#[test]
pub(crate) fn bad_display_rules_name_file_line_and_field() {
    for (text, want) in [
        (
            "[[rule]]\nemotion = \"joy\"\nkind = \"neutralize\"\n",
            "r.toml:2:11: rule[0].emotion: unknown emotion `joy`",
        ),
        (
            "[[rule]]\nemotion = \"anger\"\nkind = \"hide\"\n",
            "r.toml:3:8: unknown variant `hide`",
        ),
        (
            "[[rule]]\nemotion = \"anger\"\nkind = \"deintensify\"\n",
            "rule[0].factor: a `deintensify` rule needs `factor`",
        ),
        (
            "[[rule]]\nemotion = \"anger\"\nkind = \"deintensify\"\nfactor = 2.0\n",
            "r.toml:4:10: rule[0].factor: 2 is out of range",
        ),
        (
            "[[rule]]\nemotion = \"anger\"\nkind = \"mask\"\nwith = \"anger\"\nintensity = 0.5\n",
            "cannot mask itself",
        ),
        (
            "[[rule]]\nemotion = \"anger\"\nkind = \"neutralize\"\nfactor = 0.5\n",
            "takes no `factor`",
        ),
    ] {
        let e = DisplayRules::parse(text, "r.toml").unwrap_err().to_string();
        assert!(e.contains(want), "{text:?}: {e}");
    }
}

// ---- speech -------------------------------------------------------------------

#[test]
pub(crate) fn visemes_are_mouth_presets() {
    assert_eq!(Viseme::ALL.len(), 15);
    for v in Viseme::ALL {
        for (m, x) in v.preset().iter() {
            if x != 0.0 {
                assert_eq!(m.region(), Region::Mouth, "{} sets {m}", v.id());
            }
        }
        assert_eq!(Viseme::parse(v.id()), Some(v));
    }
    assert!(Viseme::Aa.preset().get(Muscle::Jaw) > Viseme::Ih.preset().get(Muscle::Jaw));
    assert!(Viseme::Ou.preset().get(Muscle::OrbicularisOris) > 0.5);
}

/// `VisemeTrack::vowels`: a held `aa` is all `aa`; the vowels never sum
/// past the speech weight, consonants count for none of them, and nothing
/// shows far from the speech.
#[test]
pub(crate) fn vowels_are_each_vowels_share_of_the_mouth() {
    let held = VisemeTrack::parse("0.0 aa\n1.0 sil\n", "t").unwrap();
    let v = held.vowels(0.5);
    assert!(
        (v[0] - 1.0).abs() < 1e-9 && v[1..].iter().all(|&x| x == 0.0),
        "{v:?}"
    );
    let track = VisemeTrack::parse(
        "0.0 PP\n0.2 E\n0.4 ou\n0.6 SS\n0.8 oh\n1.0 ih\n1.2 sil\n",
        "t",
    )
    .unwrap();
    let mut seen = [0.0f64; 5];
    for k in 0..=140 {
        let t = k as f64 / 100.0;
        let v = track.vowels(t);
        let sum: f64 = v.iter().sum();
        assert!(sum <= track.weight(t) + 1e-9, "{t}: {v:?}");
        for (s, x) in seen.iter_mut().zip(v) {
            *s = s.max(x);
        }
    }
    // Every vowel but `aa` (absent) shows; E is `ee`, the fourth.
    assert!(
        seen[0] == 0.0 && seen[1..].iter().all(|&x| x > 0.3),
        "{seen:?}"
    );
    assert!(track.vowels(0.05)[3] < track.vowels(0.3)[3]);
    assert_eq!(track.vowels(5.0), [0.0; 5]);
}

#[test]
pub(crate) fn speech_moves_only_the_mouth_and_keeps_the_emotion_elsewhere() {
    let track = VisemeTrack::load(&examples().join("visemes.txt")).unwrap();
    let timeline = Timeline::load(&examples().join("timeline.toml")).unwrap();
    let s = smooth();
    let mut moved = 0;
    for t in timeline.frame_times(50.0) {
        let emotion = s.evaluate(&timeline.sample(t)).fmcv;
        let spoken = track.apply(&emotion, t);
        for (m, e) in emotion.iter() {
            let v = spoken.get(m);
            if m.region() != Region::Mouth {
                assert_eq!(v, e, "{m} at {t}");
            } else if v != e {
                moved += 1;
                assert_ne!(combination(m), Combination::Emotion);
            }
        }
        if !(0.85..=3.1).contains(&t) {
            assert_eq!(spoken, emotion, "no speech at {t}");
        }
    }
    assert!(moved > 50, "speech moved the mouth {moved} times");
    // A smile stays while talking: zygomatic major is combined by max.
    let smile = s.evaluate(&esv(&[(Happiness, 0.8)])).fmcv;
    let talking = track.apply(&smile, 1.8);
    assert!(talking.get(Muscle::ZygomaticMajor) >= smile.get(Muscle::ZygomaticMajor));
    assert!(
        talking.get(Muscle::Jaw) > smile.get(Muscle::Jaw),
        "aa opens the jaw"
    );
}

#[test]
pub(crate) fn coarticulation_is_smooth() {
    let track = VisemeTrack::load(&examples().join("visemes.txt")).unwrap();
    let mut prev = track.apply(&Fmcv::NEUTRAL, 0.8);
    let mut t = 0.8;
    while t < 3.2 {
        t += 0.01;
        let f = track.apply(&Fmcv::NEUTRAL, t);
        for ((m, a), (_, b)) in f.iter().zip(prev.iter()) {
            assert!((a - b).abs() < 0.12, "{m} jumps {a} -> {b} at {t}");
        }
        prev = f;
    }
}

#[test]
pub(crate) fn bad_viseme_tracks_name_file_line_and_column() {
    for (text, want) in [
        (
            "0.0 sil\n0.2 xx\n",
            "v.txt:2:5: unknown viseme `xx`; expected one of sil, PP",
        ),
        ("0.5 sil\n0.2 aa\n", "v.txt:2:1: time goes backwards"),
        ("  abc aa\n", "v.txt:1:3: `abc` is not a time"),
        ("0.1 aa extra\n", "v.txt:1:1: expected `TIME VISEME`"),
        ("# nothing\n", "no visemes"),
    ] {
        let e = VisemeTrack::parse(text, "v.txt").unwrap_err().to_string();
        assert!(e.contains(want), "{text:?}: {e}");
    }
}

/// Keys and episodes may name declared emotions when read with their
/// names: each curve follows the six's rules (hold before the first key,
/// interpolate, the larger of keys and episodes); without the names they
/// are unknown fields.
#[test]
pub(crate) fn timelines_take_declared_emotions() {
    let text = "[[key]]\ntime = 1.0\npain = 0.2\n[[key]]\ntime = 3.0\npain = 0.6\nhappiness = 0.5\n\
                [[episode]]\nemotion = \"contempt\"\nonset = 1.0\napex = 2.0\noffset = 3.0\nend = 4.0\npeak = 0.8\n\
                [[episode]]\nemotion = \"pain\"\nonset = 3.5\napex = 4.0\noffset = 5.0\nend = 6.0\npeak = 0.9\n";
    let names = ["pain", "contempt", "anger"];
    let t = Timeline::parse_with(text, "t.toml", &names).unwrap();
    assert_eq!(t.declared, ["pain", "contempt"]);
    assert_eq!(t.duration, 6.0);
    let at = |x: f64| t.sample_declared(x);
    assert_eq!(
        at(0.0),
        [("pain".to_string(), 0.2), ("contempt".to_string(), 0.0)]
    );
    assert!((at(2.0)[0].1 - 0.4).abs() < 1e-12);
    assert_eq!(at(2.5)[1].1, 0.8);
    assert_eq!(at(4.5)[0].1, 0.9);
    assert_eq!(at(10.0)[0].1, 0.6);
    assert_eq!(t.sample(3.0).get(Happiness), 0.5);
    let e = Timeline::parse(text, "t.toml").unwrap_err().to_string();
    assert!(
        e.starts_with("t.toml:3:1: key[0].pain: unknown field `pain`"),
        "{e}"
    );
    // A declared name is no field for the six, nor is `anger` a declared one.
    let t = Timeline::parse_with("[[key]]\ntime = 0.0\nanger = 0.5\n", "t.toml", &names).unwrap();
    assert!(t.declared.is_empty() && t.sample(0.0).get(Anger) == 0.5);
}
