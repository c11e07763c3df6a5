//! Fuzzing on stable Rust: every parser of user input (FLL, rule tables,
//! `sets.txt`, timelines, display rules, viseme tracks, ESV JSON lines,
//! BML blocks)
//! gets arbitrary bytes and grammar-aware mutations of the shipped files
//! and of the crash corpus (`tests/fuzz-corpus`, one file per input that
//! once crashed something). A parser must return, Ok or an error with a
//! message; a panic or a stack overflow fails the test.
//!
//! `FUZZ_CASES` sets the cases per target (default 256, what `scripts/test`
//! runs); `scripts/fuzz` runs many more.

use proptest::prelude::{any, prop, prop_assert, prop_oneof, Strategy};
use proptest::test_runner::{Config, TestRunner};

use super::{example, Path};

/// One parser under test: its name, seed texts and the call.
struct Target {
    name: &'static str,
    seeds: Vec<String>,
    parse: fn(&str) -> Result<(), String>,
}

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

fn corpus(prefix: &str) -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-corpus");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (
                p.display().to_string(),
                String::from_utf8_lossy(&bytes).into_owned(),
            )
        })
        .collect();
    out.sort();
    out.into_iter().map(|(_, t)| t).collect()
}

fn rules_file(name: &str) -> String {
    expression::EMBEDDED
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| t.to_string())
        .unwrap()
}

/// A parse result with its value dropped and its error as text.
fn done<T, E: std::fmt::Display>(r: Result<T, E>) -> Result<(), String> {
    r.map(|_| ()).map_err(|e| e.to_string())
}

/// The embedded rule base with the files `names` replaced by `text`.
fn rule_base_with(names: &[&str], text: &str) -> Result<(), String> {
    let files: Vec<(String, String)> = expression::EMBEDDED
        .iter()
        .map(|(n, x)| {
            let x = if names.contains(n) { text } else { x };
            (n.to_string(), x.to_string())
        })
        .collect();
    done(expression::RuleBase::from_files("rules", &files))
}

fn targets() -> Vec<Target> {
    let system = expression::System::default();
    let fll: Vec<String> = [
        expression::TableKind::Single(expression::Emotion::Anger),
        expression::TableKind::Blend(expression::Emotion::Anger, expression::Emotion::Disgust),
    ]
    .into_iter()
    .map(|k| fuzzy::to_fll(system.engine(k)))
    .chain(corpus("fll-"))
    .collect();
    let read = |name: &str| std::fs::read_to_string(example(name)).unwrap();
    vec![
        Target {
            name: "FLL",
            seeds: fll,
            parse: |t| {
                let engine = fuzzy::from_fll(t).map_err(|e| e.to_string())?;
                // What parses must evaluate without a panic too.
                let inputs = vec![0.5; engine.inputs().len()];
                engine
                    .evaluate_vec(&inputs)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Target {
            name: "rule table",
            seeds: vec![
                rules_file("single-anger.table"),
                rules_file("blend-anger-disgust.table"),
            ],
            parse: |t| rule_base_with(&["single-anger.table", "blend-anger-disgust.table"], t),
        },
        Target {
            name: "sets.txt",
            seeds: std::iter::once(rules_file("sets.txt"))
                .chain(corpus("sets-"))
                .collect(),
            parse: |t| rule_base_with(&["sets.txt"], t),
        },
        Target {
            name: "timeline",
            seeds: std::iter::once(read("timeline.toml"))
                .chain(corpus("timeline-"))
                .collect(),
            parse: |t| {
                let tl = expression::Timeline::parse(t, "t.toml").map_err(|e| e.to_string())?;
                // Within the frame limit, sampling must work too.
                if tl.frame_count(2.0) <= 1000.0 {
                    for time in tl.frame_times(2.0) {
                        let _ = tl.sample(time);
                    }
                }
                Ok(())
            },
        },
        Target {
            name: "display rules",
            seeds: vec![read("display-rules.toml")],
            parse: |t| done(expression::DisplayRules::parse(t, "r.toml")),
        },
        Target {
            name: "visemes",
            seeds: vec![read("visemes.txt")],
            parse: |t| done(expression::VisemeTrack::parse(t, "v.txt")),
        },
        Target {
            name: "ESV line",
            seeds: std::iter::once(
                r#"{"sadness": 0.2, "happiness": 0.8, "fmcv": {"m1:left": 0.5}}"#.to_string(),
            )
            .chain(
                corpus("esv-")
                    .iter()
                    .flat_map(|t| t.lines().map(str::to_string).collect::<Vec<_>>()),
            )
            .collect(),
            parse: |t| {
                fuzzyface::stream::lines::parse_line(t, 1)?;
                let v = fuzzyface::params::json(t.as_bytes()).map_err(|e| e.to_string())?;
                fuzzyface::params::input(&v)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Target {
            name: "style file",
            seeds: ["expressive", "reserved", "wry"]
                .iter()
                .map(|n| expression::Style::built_in(n).unwrap().to_toml())
                .chain(corpus("style-"))
                .collect(),
            parse: |t| {
                // What parses must shape faces and write back as itself.
                let s = expression::Style::parse(t, "s.toml").map_err(|e| e.to_string())?;
                let system = expression::System::default().with_style(s.clone());
                let e = expression::Esv::new([0.3, 0.9, 0.2, 0.0, 0.5, 0.1]).unwrap();
                let _ = expression::Performer::new(&system).show(&e);
                assert_eq!(
                    expression::Style::parse(&s.to_toml(), "w.toml").as_ref(),
                    Ok(&s)
                );
                Ok(())
            },
        },
        Target {
            name: "emotion set",
            seeds: std::iter::once(
                std::fs::read_to_string(
                    super::workspace().join("crates/expression/src/emotions/extended.toml"),
                )
                .unwrap(),
            )
            .chain(corpus("emotions-"))
            .collect(),
            parse: |t| {
                let set = expression::EmotionSet::parse(t, "e.toml").map_err(|e| e.to_string())?;
                let system = expression::System::default();
                for d in &set.declared {
                    let felt = set
                        .felt(&[(d.name.clone(), 0.9), ("anger".into(), 0.5)])
                        .unwrap();
                    let _ = set.show(&system, &felt);
                }
                Ok(())
            },
        },
        Target {
            name: "style example",
            seeds: read("agent-examples.jsonl")
                .lines()
                .take(8)
                .map(str::to_string)
                .collect(),
            parse: |t| {
                fuzzyface::params::examples::example(t.as_bytes())
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Target {
            name: "BML block",
            seeds: std::iter::once(read("greeting.xml"))
                .chain(corpus("bml-"))
                .collect(),
            parse: |t| {
                // Read, scheduled and realized (what parses must play).
                let b = expression::bml::Block::parse(t, "b.xml").map_err(|e| e.to_string())?;
                let s = b.schedule().map_err(|e| e.to_string())?;
                let r = b.realize(&s).map_err(|e| e.to_string())?;
                if r.timeline.frame_count(2.0) <= 1000.0 {
                    let system = expression::System::default();
                    let p = expression::Performer::new(&system);
                    let _ = r.frames(&p, 2.0);
                }
                Ok(())
            },
        },
    ]
}

/// Words the grammars are made of, for mutations that stay near-valid.
const TOKENS: &[&str] = &[
    "<",
    "/>",
    ":",
    "+",
    "(",
    ")",
    "[",
    "]",
    "[[key]]",
    "[[episode]]",
    "[[rule]]",
    "=",
    "\"",
    "\n",
    " ",
    "#",
    "-",
    "and",
    "or",
    "not",
    "is",
    "if",
    "then",
    "with",
    "very",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1.7e308",
    "0",
    "-0.0",
    "1",
    "0.5",
    "4294967295",
    "18446744073709551616",
    "Triangle",
    "Trapezoid",
    "Gaussian",
    "Discrete",
    "Ramp",
    "Rectangle",
    "Centroid",
    "term:",
    "rule:",
    "range:",
    "default:",
    "InputVariable:",
    "OutputVariable:",
    "RuleBlock:",
    "Engine:",
    "vl",
    "vh",
    "vb",
    "none",
    "m1",
    "jaw",
    "time",
    "duration",
    "emotion",
    "onset",
    "apex",
    "offset",
    "end",
    "peak",
    "interp",
    "kind",
    "mask",
    "above",
    "factor",
    "{",
    "}",
    ":",
    ",",
    "null",
    "true",
    "\u{feff}",
    "\u{0}",
    "é",
    "\u{10ffff}",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, usize),
    InsertRandom(usize, String),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    Repeat(usize, usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 0usize..40).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(a, t)| Edit::Insert(a, t)),
        (any::<usize>(), "\\PC{0,12}").prop_map(|(a, s)| Edit::InsertRandom(a, s)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (any::<usize>(), 1usize..8, 1usize..200).prop_map(|(a, n, k)| Edit::Repeat(a, n, k)),
    ]
}

/// The nearest char boundary at or below `i % (len + 1)`.
fn at(s: &str, i: usize) -> usize {
    let mut i = i % (s.len() + 1);
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(mut s: String, edits: &[Edit]) -> String {
    for e in edits {
        match e {
            Edit::Delete(a, n) => {
                let a = at(&s, *a);
                let b = at(&s, a + n);
                if b >= a {
                    s.replace_range(a..b, "");
                }
            }
            Edit::Insert(a, t) => s.insert_str(at(&s, *a), TOKENS[*t]),
            Edit::InsertRandom(a, r) => s.insert_str(at(&s, *a), r),
            Edit::DuplicateLine(k) | Edit::SwapLines(k, _) if s.lines().count() == 0 => {
                let _ = k;
            }
            Edit::DuplicateLine(k) => {
                let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
                let k = k % lines.len();
                lines.insert(k, lines[k].clone());
                s = lines.join("\n");
            }
            Edit::SwapLines(a, b) => {
                let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
                let n = lines.len();
                lines.swap(a % n, b % n);
                s = lines.join("\n");
            }
            Edit::Repeat(a, n, k) => {
                let a = at(&s, *a);
                let b = at(&s, a + n);
                if b > a && s.len() < 1 << 20 {
                    let piece = s[a..b].repeat(*k);
                    s.insert_str(a, &piece);
                }
            }
        }
    }
    s
}

/// Runs `cases` inputs through `target`: arbitrary text and mutated seeds.
fn fuzz(target: &Target, cases: u32) {
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let seeds = target.seeds.clone();
    let strategy = prop_oneof![
        1 => "(\\PC|\\n){0,300}".prop_map(|s| s),
        4 => (0..seeds.len(), prop::collection::vec(edit(), 1..6))
            .prop_map(move |(k, edits)| apply(seeds[k].clone(), &edits)),
    ];
    let result = runner.run(&strategy, |text| {
        if let Err(message) = (target.parse)(&text) {
            prop_assert!(!message.is_empty(), "an empty error for {text:?}");
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{}: {e}", target.name);
    }
}

#[test]
fn parsers_survive_arbitrary_and_mutated_input() {
    let cases = cases();
    // Deep recursion would overflow a small stack first: run where the
    // server's worker threads run (2 MiB).
    let handle = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            for target in targets() {
                // The seeds themselves, the crash corpus among them.
                for seed in &target.seeds {
                    let _ = (target.parse)(seed);
                }
                fuzz(&target, cases);
            }
        })
        .unwrap();
    handle
        .join()
        .expect("a parser panicked or overflowed its stack");
    println!(
        "fuzz: {} cases for each of {} parsers without a crash",
        cases,
        targets().len()
    );
}
