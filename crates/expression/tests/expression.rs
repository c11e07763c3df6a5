//! Tests of the paper's system on the embedded rule base (one test binary).

use expression::{
    select_mode, Config, Emotion, Esv, Fmcv, Mode, Muscle, Region, RuleBase, System, TableKind,
};
use fuzzy::Shape;
use proptest::prelude::{
    any, prop, prop_assert, prop_assert_eq, prop_oneof, proptest, Just, ProptestConfig, Strategy,
};

/// The paper's system: hard mode switch. (The smooth default is tested
/// at the end of this file.)
fn system() -> System {
    System::new(&RuleBase::embedded(), Config::strict_paper())
}

fn esv(pairs: &[(Emotion, f64)]) -> Esv {
    pairs
        .iter()
        .fold(Esv::NEUTRAL, |e, &(k, v)| e.with(k, v).unwrap())
}

use Emotion::{Anger, Disgust, Fear, Happiness, Sadness, Surprise};

#[test]
fn zero_esv_gives_zero_fmcv_exactly() {
    let x = system().evaluate(&Esv::NEUTRAL);
    assert_eq!(x.mode, Mode::Neutral);
    assert_eq!(x.fmcv, Fmcv::NEUTRAL);
    assert!(x.fmcv.values().iter().all(|&v| v == 0.0));
}

fn edge_or_any() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(1.0), Just(0.1), 0.0f64..=1.0, 0.0f64..0.2]
}

proptest! {
    #[test]
    fn every_output_is_finite_and_in_unit_range(v in proptest::array::uniform6(edge_or_any())) {
        let s = system();
        let x = s.evaluate(&Esv::new(v).unwrap());
        for (m, y) in x.fmcv.iter() {
            prop_assert!(y.is_finite() && (0.0..=1.0).contains(&y), "{m} = {y} for {v:?}");
        }
    }

    #[test]
    fn muscles_outside_the_active_table_stay_at_rest(v in proptest::array::uniform6(0.0f64..=1.0)) {
        let s = system();
        let x = s.evaluate(&Esv::new(v).unwrap());
        if let Some(kind) = x.mode.table() {
            let rb = RuleBase::embedded();
            let cols = &rb.table(kind).columns();
            for (m, y) in x.fmcv.iter() {
                if !cols.contains(&m) {
                    prop_assert_eq!(y, 0.0, "{} moved in {:?}", m, kind);
                }
            }
        }
    }
}

// ---- the paper's tables -------------------------------------------------------

fn cells(rb: &RuleBase, kind: TableKind) -> (Vec<String>, Vec<Vec<String>>) {
    let t = rb.table(kind);
    let header = t.columns().iter().map(|m| m.column()).collect();
    let rows = t
        .rows()
        .iter()
        .map(|r| {
            r.intensity()
                .iter()
                .map(|&i| rb.sets().intensity().terms()[i].name.clone())
                .chain(r.cells().iter().map(|&c| {
                    let n = &rb.sets().contraction().terms()[c].name;
                    if n == "none" {
                        "-".to_string()
                    } else {
                        n.clone()
                    }
                }))
                .collect()
        })
        .collect();
    (header, rows)
}

fn split(s: &str) -> Vec<String> {
    s.split_whitespace().map(str::to_string).collect()
}

/// Paper Table 2 (sadness), as printed (its legend's typos aside: the
/// contraction terms are vs, s, m, b, vb).
const TABLE_2: &str = "\
vl vs vs vs vs vs - -
l  s  s  s  s  s  vs -
m  m  m  m  m  m  s  -
h  b  b  b  b  b  m  m
vh vb vb vb vb vb m  b";

/// The printed rows of paper Table 3 (sadness + fear).
const TABLE_3: &str = "\
vl vl vs vs vs vs vs - vs vs vs
vl l  vs vs vs vs vs - s  s  s
m  l  m  m  m  m  s  vs s  s  s";

#[test]
fn table_2_stands_verbatim() {
    let rb = RuleBase::embedded();
    let (header, rows) = cells(&rb, TableKind::Single(Sadness));
    assert_eq!(header, split("m8 m12 m13 m14 m17 m16 m3"));
    let want: Vec<Vec<String>> = TABLE_2.lines().map(split).collect();
    assert_eq!(rows, want);
}

#[test]
fn table_3_printed_rows_stand_verbatim() {
    let rb = RuleBase::embedded();
    let (header, rows) = cells(&rb, TableKind::Blend(Sadness, Fear));
    let paper_cols = split("m8 m12 m13 m14 m17 m16 m3 m4 m5");
    assert_eq!(
        header[..9],
        paper_cols[..],
        "the paper's columns come first, in its order"
    );
    for want in TABLE_3.lines().map(split) {
        let row = rows
            .iter()
            .find(|r| r[..2] == want[..2])
            .expect("row present");
        assert_eq!(row[..11], want[..], "row {:?}", &want[..2]);
    }
}

/// The centroid of a whole symmetric or asymmetric triangle is (a+b+c)/3.
fn term_centroid(rb: &RuleBase, name: &str) -> f64 {
    let t = &rb.sets().contraction().terms()[rb.sets().contraction().term_index(name).unwrap()];
    match t.shape {
        Shape::Triangle { a, b, c } => (a + b + c) / 3.0,
        ref s => panic!("test expects triangles, found {s:?}"),
    }
}

/// The peak of an intensity term: where only its row fires.
fn peak(rb: &RuleBase, name: &str) -> f64 {
    match rb.sets().intensity().terms()[rb.sets().intensity().term_index(name).unwrap()].shape {
        Shape::Triangle { b, .. } => b,
        ref s => panic!("test expects triangles, found {s:?}"),
    }
}

fn check_row_fires_alone(kind: TableKind, want: &str) {
    let rb = RuleBase::embedded();
    let s = system();
    let engine = s.engine(kind);
    let k = kind.emotions().len();
    let (header, _) = cells(&rb, kind);
    for row in want.lines().map(split) {
        let inputs: Vec<f64> = row[..k].iter().map(|t| peak(&rb, t)).collect();
        // Only this row fires at these inputs.
        for (i, &x) in inputs.iter().enumerate() {
            let fired = rb
                .sets()
                .intensity()
                .terms()
                .iter()
                .filter(|t| t.membership(x) > 0.0)
                .count();
            assert_eq!(fired, 1, "input {i} = {x} fires one term");
        }
        let out = engine.evaluate_vec(&inputs).unwrap();
        for (col, cell) in header.iter().zip(&row[k..]) {
            let m = Muscle::parse(col).unwrap();
            let want = if cell == "-" {
                0.0
            } else {
                term_centroid(&rb, cell)
            };
            let got = out[m.index()].clamp(0.0, 1.0);
            assert!(
                (got - want).abs() < 1e-12,
                "{kind:?} row {:?} {col}: {got} != centroid of {cell} = {want}",
                &row[..k]
            );
        }
    }
}

#[test]
fn a_row_firing_alone_gives_the_centroids_of_its_terms() {
    check_row_fires_alone(TableKind::Single(Sadness), TABLE_2);
    check_row_fires_alone(TableKind::Blend(Sadness, Fear), TABLE_3);
}

// ---- content ------------------------------------------------------------------

#[test]
fn each_emotion_uses_the_muscles_facs_gives_it() {
    use Muscle::{
        CorrugatorSupercilii, DepressorGlabellae, DepressorLabii, DepressorSupercilii,
        FrontalisLateralis, FrontalisMedialis, Jaw, LevatorLabiiNasi, LevatorLabiiSuperioris,
        LevatorPalpebraeSuperioris, Mentalis, OrbicularisOculiOrbitalis,
        OrbicularisOculiPalpebralis, OrbicularisOris, Risorius, Triangularis, ZygomaticMajor,
    };
    let rb = RuleBase::embedded();
    // docs/emotions.md, main muscles (the paper's choice for sadness).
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
fn each_blend_splits_the_face_by_region() {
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

fn max_step(s: &System, make: impl Fn(f64) -> Esv, from: f64, to: f64, mode: Mode) -> f64 {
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
fn outputs_are_continuous_within_a_mode() {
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

// ---- mode selection -------------------------------------------------------------

#[test]
fn mode_selection_follows_the_footnote() {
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
fn ties_are_random_but_deterministic_for_a_seed() {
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
fn threshold_is_configurable() {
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

// ---- bad input ------------------------------------------------------------------

#[test]
fn esv_and_fmcv_reject_bad_values() {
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
fn malformed_rule_files_are_reported_not_panicked() {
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

#[test]
fn engines_that_do_not_fit_the_collections_are_refused() {
    let s = system();
    let mut engines = s.engines().to_vec();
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
    assert!(System::from_engines(s.engines().to_vec(), Config::default()).is_ok());
}

#[test]
fn rising_surprise_raises_brows_and_opens_the_jaw() {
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

// ---- smooth mode changes ------------------------------------------------

fn smooth() -> System {
    System::default()
}

/// Largest change of any muscle between consecutive ESVs of `track`.
fn largest_step(s: &System, track: &[Esv]) -> (f64, usize, Muscle) {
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
fn hard_tracks() -> Vec<(String, Vec<Esv>)> {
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
fn smooth_selection_never_jumps_more_than_0_05_per_frame() {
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
fn the_strict_paper_selection_jumps_on_the_same_tracks() {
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
fn smooth_equals_the_paper_where_the_choice_is_clear() {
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
fn smooth_ties_share_and_do_not_depend_on_the_seed() {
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

// ---- timelines ------------------------------------------------------------

use expression::{combination, Combination, DisplayRules, Interp, Timeline, Viseme, VisemeTrack};

fn examples() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn timeline_keyframes_interpolate_per_segment() {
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
fn timeline_episodes_attack_sustain_decay() {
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
fn the_example_timeline_parses_and_stays_in_range() {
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
fn bad_timelines_name_file_line_and_field() {
    for (text, want) in [
        (
            "[[key]]\ntime = 0.0\njoy = 0.5\n",
            "t.toml:3:1: unknown field `joy`",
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
    let e = Timeline::load(std::path::Path::new("/nonexistent/t.toml")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/t.toml"));
}

// ---- display rules ----------------------------------------------------------

fn rules(text: &str) -> DisplayRules {
    DisplayRules::parse(text, "r.toml").unwrap()
}

#[test]
fn each_display_rule_changes_the_displayed_esv_as_documented() {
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
fn the_example_profile_masks_sadness_with_a_smile_in_the_mouth() {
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
fn bad_display_rules_name_file_line_and_field() {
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
fn visemes_are_mouth_presets() {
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

#[test]
fn speech_moves_only_the_mouth_and_keeps_the_emotion_elsewhere() {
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
fn coarticulation_is_smooth() {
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
fn bad_viseme_tracks_name_file_line_and_column() {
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

// ---- retargeting to action units and ARKit ---------------------------------

use expression::{action_unit, action_units, arkit, ARKIT};

#[test]
fn each_basic_emotion_shows_its_emfacs_action_units_strongest() {
    // EMFACS prototypes (docs/emotions.md). Sadness also has AU6: the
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
fn arkit_weights_say_what_the_face_shows() {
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
fn a_performance_is_display_rules_then_the_rules_then_speech() {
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
fn arkit_speech_rounds_closes_and_presses_the_lips() {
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
fn jaw_open_and_au26_agree() {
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
