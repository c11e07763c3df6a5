//! Bad values, malformed rule files and misfit engines are refused; rising surprise raises the brows.

use super::system;
use expression::{Config, Emotion, Esv, Fmcv, Muscle, RuleBase, System};
use Emotion::{Fear, Surprise};

// ---- bad input ------------------------------------------------------------------

#[test]
pub(crate) fn esv_and_fmcv_reject_bad_values() {
    for v in [f64::NAN, -0.01, 1.01, f64::INFINITY] {
        let e = Esv::single(Fear, v).unwrap_err();
        assert!(e.to_string().starts_with("fear = "), "{e}");
        assert!(Fmcv::NEUTRAL
            .with(Muscle::Jaw, v)
            .unwrap_err()
            .to_string()
            .contains("jaw"));
    }
    assert!("joy"
        .parse::<Emotion>()
        .unwrap_err()
        .to_string()
        .contains("expected one of"));
    assert!("m99".parse::<Muscle>().is_err());
    assert_eq!(
        "m13".parse::<Muscle>().unwrap(),
        Muscle::CorrugatorSupercilii
    );
    assert_eq!("jaw".parse::<Muscle>().unwrap(), Muscle::Jaw);
}

#[test]
pub(crate) fn malformed_rule_files_are_reported_not_panicked() {
    let mut files: Vec<(String, String)> = expression::EMBEDDED
        .iter()
        .map(|(n, t)| (n.to_string(), t.to_string()))
        .collect();
    let set = |files: &mut Vec<(String, String)>, name: &str, text: &str| {
        files.iter_mut().find(|f| f.0 == name).unwrap().1 = text.to_string();
    };
    set(
        &mut files,
        "single-anger.table",
        "anger m12\nvl vs\nl s\nm m\nh b\nvh vb\nvh vb\n",
    );
    set(&mut files, "single-fear.table", "");
    set(
        &mut files,
        "single-disgust.table",
        "disgust m10\nvl vs\nl s\nm q\nh b\nvh vb\n",
    );
    let err = RuleBase::from_files("rules", &files).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains(
            "rules/single-anger.table:7:1: duplicate row for (vh); the first is at line 6"
        ),
        "{text}"
    );
    assert!(
        text.contains("rules/single-fear.table: empty table"),
        "{text}"
    );
    assert!(
        text.contains("rules/single-disgust.table:4:3: unknown contraction term `q`"),
        "{text}"
    );
    assert_eq!(err.0.len(), 3, "{text}");
}

/// The app prints no integration note for the embedded tables without
/// asking their engines (it would build all 21 to ask): this is why.
#[test]
pub(crate) fn the_embedded_tables_integrate_exactly() {
    let s = System::default();
    assert_eq!(s.engines().len(), 21);
    for e in s.engines() {
        assert_eq!(e.integration_notes(), Vec::<String>::new(), "{}", e.name());
    }
}

/// Engines are built when first used, and a lazily built system gives
/// the same expressions as one whose engines were all built up front.
#[test]
pub(crate) fn lazily_built_engines_give_the_same_expressions() {
    let lazy = System::default();
    let built = System::from_engines(lazy.engines().cloned().collect(), Config::default()).unwrap();
    let fresh = System::default();
    for (i, e) in Emotion::ALL.iter().enumerate() {
        for x in [0.05, 0.3, 0.6, 1.0] {
            let mut v = [0.0; 6];
            v[i] = x;
            v[(i + 1) % 6] = x * 0.9;
            let esv = Esv::new(v).unwrap();
            assert_eq!(fresh.evaluate(&esv), built.evaluate(&esv), "{e} {x}");
            assert_eq!(fresh.single(*e, x), built.single(*e, x), "{e} {x}");
        }
    }
}

#[test]
pub(crate) fn engines_that_do_not_fit_the_collections_are_refused() {
    let s = system();
    let mut engines: Vec<_> = s.engines().cloned().collect();
    // Swap two singles: each now has the other emotion as its input.
    engines.swap(0, 1);
    let err = System::from_engines(engines.clone(), Config::default()).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("single-sadness: input variables are [happiness]; expected [sadness]"),
        "{text}"
    );
    assert_eq!(err.0.len(), 2, "{text}");
    engines.truncate(20);
    let err = System::from_engines(engines, Config::default()).unwrap_err();
    assert!(
        err.to_string().contains("20 engines given; expected 21"),
        "{err}"
    );
    // The system's own engines fit.
    assert!(System::from_engines(s.engines().cloned().collect(), Config::default()).is_ok());
}

#[test]
pub(crate) fn rising_surprise_raises_brows_and_opens_the_jaw() {
    // Figure 6: surprise rising raises the brows and opens the mouth monotonically.
    let s = system();
    let mut prev = (0.0, 0.0);
    for i in 2..=10 {
        let x = s.evaluate(&Esv::single(Surprise, i as f64 / 10.0).unwrap());
        let now = (
            x.fmcv.get(Muscle::FrontalisLateralis),
            x.fmcv.get(Muscle::Jaw),
        );
        assert!(
            now.0 > prev.0 && now.1 > prev.1,
            "at {i}: {now:?} after {prev:?}"
        );
        prev = now;
    }
}
