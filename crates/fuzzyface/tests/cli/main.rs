//! End-to-end tests of the `fuzzyface` binary (one test binary for the crate).

mod expressions;
mod parity;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::Value;

const EMOTIONS: [&str; 6] = [
    "sadness",
    "happiness",
    "anger",
    "fear",
    "disgust",
    "surprise",
];

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fuzzyface"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run fuzzyface")
}

fn run_stdin(args: &[&str], stdin: &str) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn fuzzyface");
    let mut pipe = child.stdin.take().unwrap();
    let text = stdin.to_string();
    let writer = std::thread::spawn(move || {
        pipe.write_all(text.as_bytes()).unwrap();
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn no_panic(o: &Output) {
    let e = stderr(o);
    assert!(!e.contains("panicked"), "panic: {e}");
    assert_ne!(o.status.code(), Some(101), "panic exit: {e}");
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

// ---- the oracle -------------------------------------------------------------

/// SplitMix64, enough for reproducible test data.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// In (lo, hi], with the upper edge itself now and then.
    fn above(&mut self, lo: f64, hi: f64) -> f64 {
        if self.next() < 0.05 {
            return hi;
        }
        let v = lo + (hi - lo) * self.next();
        if v <= lo {
            hi
        } else {
            v
        }
    }
}

/// ESVs spread over every collection: per single emotion and per pair, with
/// the other emotions at or below the threshold, or (blends) strong third
/// emotions that stay below the pair.
fn oracle_esvs(per_collection: usize) -> Vec<[f64; 6]> {
    let mut rng = Rng(20011);
    let mut out = Vec::new();
    for e in 0..6 {
        for _ in 0..per_collection {
            let mut v = [0.0; 6];
            for (i, x) in v.iter_mut().enumerate() {
                *x = if i == e {
                    rng.above(0.1, 1.0)
                } else if rng.next() < 0.3 {
                    0.0
                } else {
                    0.1 * rng.next()
                };
            }
            out.push(v);
        }
    }
    for a in 0..6 {
        for b in a + 1..6 {
            for _ in 0..per_collection {
                let mut v = [0.0; 6];
                v[a] = rng.above(0.1, 1.0);
                v[b] = rng.above(0.1, 1.0);
                let floor = v[a].min(v[b]);
                for (i, x) in v.iter_mut().enumerate() {
                    if i != a && i != b {
                        *x = if rng.next() < 0.5 {
                            0.0
                        } else {
                            floor * 0.99 * rng.next()
                        };
                    }
                }
                out.push(v);
            }
        }
    }
    out
}

fn esv_line(v: &[f64; 6]) -> String {
    let fields: Vec<String> = EMOTIONS
        .iter()
        .zip(v)
        .filter(|(_, x)| **x != 0.0)
        .map(|(e, x)| format!("\"{e}\":{x:?}"))
        .collect();
    format!("{{{}}}\n", fields.join(","))
}

fn python() -> PathBuf {
    let p = std::env::var_os("FUZZYFACE_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join(".venv/bin/python"));
    assert!(
        p.exists(),
        "the pyfuzzylite oracle needs a Python with pyfuzzylite==8.0.6 at {} (scripts/test creates .venv; or set FUZZYFACE_PYTHON)",
        p.display()
    );
    p
}

#[test]
fn pyfuzzylite_oracle_agrees_on_every_collection() {
    let dir = tempfile::tempdir().unwrap();
    let fll = dir.path().join("fll");
    let o = run(&[
        "rules",
        "export",
        "--format",
        "fll",
        "--defuzz",
        "sampled:1000",
        "--out",
        fll.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&fll).unwrap().count(), 21);

    let esvs = oracle_esvs(500);
    assert!(esvs.len() >= 10_000);
    let input: String = esvs.iter().map(esv_line).collect();
    let parse = |o: Output| -> Vec<Value> {
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    // The oracle checks the rule collections, so each ESV goes to exactly
    // one: the paper's hard mode switch.
    let sampled = parse(run_stdin(
        &[
            "fmcv",
            "--jsonl",
            "--strict-paper",
            "--defuzz",
            "sampled:1000",
        ],
        &input,
    ));
    let exact = parse(run_stdin(&["fmcv", "--jsonl", "--strict-paper"], &input));
    assert_eq!(sampled.len(), esvs.len());

    // Group the rule inputs by the collection the mode selection chose.
    let mut job: BTreeMap<String, Vec<Vec<f64>>> = BTreeMap::new();
    let mut index: Vec<(String, usize)> = Vec::new();
    for (v, r) in esvs.iter().zip(&sampled) {
        let emotions: Vec<&str> = r["emotions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e.as_str().unwrap())
            .collect();
        let stem = match r["mode"].as_str().unwrap() {
            "single" => format!("single-{}", emotions[0]),
            "blend" => format!("blend-{}-{}", emotions[0], emotions[1]),
            m => panic!("unexpected mode {m} for {v:?}"),
        };
        let inputs: Vec<f64> = emotions
            .iter()
            .map(|e| v[EMOTIONS.iter().position(|x| x == e).unwrap()])
            .collect();
        let rows = job.entry(stem.clone()).or_default();
        index.push((stem, rows.len()));
        rows.push(inputs);
    }
    assert_eq!(
        job.len(),
        21,
        "every collection is exercised: {:?}",
        job.keys().collect::<Vec<_>>()
    );

    let job_path = dir.path().join("job.json");
    let out_path = dir.path().join("out.json");
    std::fs::write(&job_path, serde_json::to_string(&job).unwrap()).unwrap();
    let script = workspace().join("scripts/oracle/pyfuzzylite_eval.py");
    let o = Command::new(python())
        .arg(&script)
        .arg(&fll)
        .arg(&job_path)
        .arg(&out_path)
        .output()
        .unwrap();
    assert!(o.status.success(), "pyfuzzylite failed: {}", stderr(&o));
    let reference: BTreeMap<String, Vec<Vec<f64>>> =
        serde_json::from_str(&std::fs::read_to_string(&out_path).unwrap()).unwrap();

    let muscles: Vec<String> = sampled[0]["fmcv"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert_eq!(muscles.len(), 18);
    let (mut worst_sampled, mut worst_exact) = (0.0f64, 0.0f64);
    for (i, (stem, row)) in index.iter().enumerate() {
        let want = &reference[stem][*row];
        for (m, muscle) in muscles.iter().enumerate() {
            // fuzzyface clamps the defuzzified value to [0, 1] (the
            // engine's universe is wider); apply the same to the oracle.
            let w = want[m].clamp(0.0, 1.0);
            let s = sampled[i]["fmcv"][muscle].as_f64().unwrap();
            let x = exact[i]["fmcv"][muscle].as_f64().unwrap();
            assert!(
                (s - w).abs() <= 1e-9,
                "{stem} {:?} {muscle}: sampled {s} vs pyfuzzylite {w}",
                esvs[i]
            );
            assert!(
                (x - w).abs() <= 2e-5,
                "{stem} {:?} {muscle}: exact {x} vs pyfuzzylite {w}",
                esvs[i]
            );
            worst_sampled = worst_sampled.max((s - w).abs());
            worst_exact = worst_exact.max((x - w).abs());
        }
    }
    eprintln!("{} ESVs: max |sampled - pyfuzzylite| = {worst_sampled:e}, max |exact - pyfuzzylite| = {worst_exact:e}", esvs.len());
}

// ---- fmcv -----------------------------------------------------------------

fn json(args: &[&str]) -> Value {
    let o = run(args);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

#[test]
fn fmcv_json_has_mode_emotions_and_all_18_muscles() {
    let v = json(&["fmcv", "--sadness", "0.7", "--fear", "0.3", "--json"]);
    assert_eq!(v["mode"], "blend");
    assert_eq!(v["emotions"], serde_json::json!(["sadness", "fear"]));
    let f = v["fmcv"].as_object().unwrap();
    assert_eq!(f.len(), 18);
    assert_eq!(f.keys().next().unwrap(), "zygomatic_major");
    assert!(f.contains_key("jaw"));
    assert!(f["frontalis_medialis"].as_f64().unwrap() > 0.5);
    assert_eq!(f["zygomatic_major"].as_f64().unwrap(), 0.0);

    let n = json(&["fmcv", "--json"]);
    assert_eq!(n["mode"], "neutral");
    assert!(n["fmcv"]
        .as_object()
        .unwrap()
        .values()
        .all(|x| x.as_f64() == Some(0.0)));
}

#[test]
fn fmcv_table_is_readable() {
    let o = run(&["fmcv", "--happiness", "0.8"]);
    assert!(o.status.success());
    let s = stdout(&o);
    assert!(s.contains("mode      single"), "{s}");
    assert!(s.contains("emotions  happiness 0.800"), "{s}");
    assert!(
        s.lines().any(|l| l.starts_with("m1   zygomatic_major")),
        "{s}"
    );
    assert_eq!(s.lines().filter(|l| l.contains(" AU")).count(), 18, "{s}");
}

#[test]
fn threshold_and_seed_flags() {
    // 0.15 is above the default threshold 0.1 but not above 0.2.
    let strict = |args: &[&str]| {
        let mut a = vec!["fmcv", "--strict-paper", "--json"];
        a.extend(args);
        json(&a)
    };
    assert_eq!(strict(&["--anger", "0.15"])["mode"], "single");
    assert_eq!(
        strict(&["--anger", "0.15", "--threshold", "0.2"])["mode"],
        "neutral"
    );
    // Smooth (default): with the threshold at 0.1, 0.15 is a quarter into
    // the band 0.1..0.3, so anger shows at a quarter of its single-mode
    // strength; with the threshold at 0.2 it does not show.
    let full = strict(&["--anger", "0.15"]);
    let faded = json(&["fmcv", "--anger", "0.15", "--json"]);
    assert_eq!(faded["mode"], "single");
    assert_eq!(
        json(&["fmcv", "--anger", "0.15", "--threshold", "0.2", "--json"])["mode"],
        "neutral"
    );
    let (f, s) = (
        full["fmcv"]["corrugator_supercilii"].as_f64().unwrap(),
        faded["fmcv"]["corrugator_supercilii"].as_f64().unwrap(),
    );
    assert!(f > 0.0 && (s - 0.25 * f).abs() < 1e-9, "{f} {s}");
    // A three-way tie: the seed decides, reproducibly.
    let pick = |seed: &str| {
        json(&[
            "fmcv",
            "--sadness",
            "0.5",
            "--anger",
            "0.5",
            "--fear",
            "0.5",
            "--seed",
            seed,
            "--strict-paper",
            "--json",
        ])["emotions"]
            .clone()
    };
    let picks: std::collections::BTreeSet<String> =
        (0..20).map(|s| pick(&s.to_string()).to_string()).collect();
    assert!(
        picks.len() > 1,
        "different seeds pick different pairs: {picks:?}"
    );
    assert_eq!(pick("7"), pick("7"));
}

#[test]
fn bad_flag_values_are_clear_errors() {
    for (args, want) in [
        (vec!["fmcv", "--sadness", "NaN"], "--sadness"),
        (vec!["fmcv", "--fear", "-0.2"], "--fear"),
        (vec!["fmcv", "--anger", "1.5"], "[0, 1]"),
        (vec!["fmcv", "--joy", "0.5"], "--joy"),
        (vec!["fmcv", "--defuzz", "sampled:0"], "positive"),
        (vec!["fmcv", "--defuzz", "cog"], "exact"),
        (vec!["fmcv", "--threshold", "2"], "[0, 1)"),
    ] {
        let o = run(&args);
        no_panic(&o);
        assert!(!o.status.success(), "{args:?} should fail");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn jsonl_stream_reports_bad_lines_and_goes_on() {
    let input = "{\"sadness\":0.7,\"fear\":0.3}\n\
                 not json\n\
                 {\"joy\":0.5}\n\
                 {\"anger\":1.5}\n\
                 {\"anger\":-0.1}\n\
                 {\"anger\":\"high\"}\n\
                 \n\
                 {\"happiness\":0.9}\n";
    let o = run_stdin(&["fmcv", "--jsonl"], input);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("5 of 8 line(s) failed"),
        "{}",
        stderr(&o)
    );
    let lines: Vec<Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(
        lines.len(),
        7,
        "blank lines are skipped, every other line answered"
    );
    assert_eq!(lines[0]["mode"], "blend");
    assert_eq!(lines[1]["line"], 2);
    assert_eq!(lines[2]["line"], 3);
    assert!(
        lines[2]["error"]
            .as_str()
            .unwrap()
            .contains("field `joy`: unknown field"),
        "{}",
        lines[2]
    );
    assert!(
        lines[3]["error"]
            .as_str()
            .unwrap()
            .contains("field `anger`: 1.5"),
        "{}",
        lines[3]
    );
    assert!(lines[4]["error"]
        .as_str()
        .unwrap()
        .contains("field `anger`: -0.1"));
    assert!(
        lines[5]["error"]
            .as_str()
            .unwrap()
            .contains("expected a number in [0, 1], found `high`"),
        "{}",
        lines[5]
    );
    assert_eq!(lines[6]["mode"], "single");
    assert_eq!(lines[6]["emotions"][0], "happiness");

    let ok = run_stdin(&["fmcv", "--jsonl"], "{\"surprise\":0.6}\n{}\n");
    assert!(ok.status.success());
    assert_eq!(stdout(&ok).lines().count(), 2);
}

// ---- rules ----------------------------------------------------------------

#[test]
fn rules_export_writes_every_collection() {
    let dir = tempfile::tempdir().unwrap();
    for fmt in ["fll", "fcl"] {
        let out = dir.path().join(fmt);
        let o = run(&[
            "rules",
            "export",
            "--format",
            fmt,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let mut names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names.len(), 21);
        assert!(names.contains(&format!("single-sadness.{fmt}")));
        assert!(names.contains(&format!("blend-sadness-fear.{fmt}")));
        assert!(names.contains(&format!("blend-disgust-surprise.{fmt}")));
        let text = std::fs::read_to_string(out.join(format!("blend-sadness-fear.{fmt}"))).unwrap();
        if fmt == "fll" {
            assert_eq!(text.matches("OutputVariable:").count(), 18);
            assert!(
                text.contains("InputVariable: sadness") && text.contains("InputVariable: fear")
            );
            assert!(
                text.contains("rule: if sadness is m and fear is l then frontalis_medialis is m"),
                "{text}"
            );
            // It parses back with our importer too.
            fuzzy::from_fll(&text).unwrap();
        } else {
            assert!(text.contains("METHOD : COG;"));
            assert_eq!(text.matches("DEFUZZIFY ").count(), 18);
        }
    }
}

#[test]
fn rules_init_check_and_use_an_edited_copy() {
    let dir = tempfile::tempdir().unwrap();
    let rules = dir.path().join("rules");
    let r = rules.to_str().unwrap();
    assert!(run(&["rules", "init", r]).status.success());
    let o = run(&["rules", "check", r]);
    assert!(o.status.success(), "{}", stdout(&o));
    assert!(stdout(&o).contains("ok (sets.txt and 21 tables)"));
    // init refuses to overwrite.
    let again = run(&["rules", "init", r]);
    assert!(!again.status.success() && stderr(&again).contains("--force"));

    // Edit: happiness at vh now also fully drops the jaw.
    let path = rules.join("single-happiness.table");
    let text = std::fs::read_to_string(&path).unwrap();
    let edited: String = text
        .lines()
        .map(|l| {
            if l.starts_with("vh ") {
                format!("{} vb", l.trim_end().rsplit_once(' ').unwrap().0)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&path, edited).unwrap();
    let before = json(&["fmcv", "--happiness", "1", "--json"])["fmcv"]["jaw"]
        .as_f64()
        .unwrap();
    let after = json(&["fmcv", "--happiness", "1", "--rules", r, "--json"])["fmcv"]["jaw"]
        .as_f64()
        .unwrap();
    assert!(before < 0.5 && after > 0.99, "jaw {before} -> {after}");
}

#[test]
fn rules_check_reports_every_problem_with_position() {
    let dir = tempfile::tempdir().unwrap();
    let rules = dir.path().join("rules");
    let r = rules.to_str().unwrap();
    assert!(run(&["rules", "init", r]).status.success());
    let edit = |name: &str, from: &str, to: &str| {
        let p = rules.join(name);
        let t = std::fs::read_to_string(&p).unwrap();
        assert!(t.contains(from), "{name} lacks {from:?}");
        std::fs::write(&p, t.replacen(from, to, 1)).unwrap();
    };
    edit("single-sadness.table", "vl       vs  vs", "vl       vs  xx");
    edit("single-anger.table", "anger  m12", "anger  m99");
    edit("single-fear.table", "\nvh ", "\nh ");
    edit(
        "blend-sadness-fear.table",
        "vl       vl    vs",
        "vl       vl    vs  vs",
    );
    edit(
        "sets.txt",
        "vs    Triangle -0.10 0.10 0.30",
        "vs    Triangle -0.10 abc 0.30",
    );
    std::fs::remove_file(rules.join("blend-fear-surprise.table")).unwrap();
    std::fs::write(rules.join("blend-joy-fear.table"), "joy fear m1\n").unwrap();

    let o = run(&["rules", "check", r]);
    no_panic(&o);
    assert!(!o.status.success());
    let out = stdout(&o);
    let has = |file: &str, msg: &str| {
        assert!(
            out.lines()
                .any(|l| l.starts_with(&format!("{r}/{file}")) && l.contains(msg)),
            "no `{file}` line with `{msg}` in:\n{out}"
        );
    };
    // With a broken sets.txt the tables cannot be checked against it, so
    // check sets.txt first, then the tables with sets.txt repaired.
    has("sets.txt:", "expected a number, found `abc`");
    assert!(out.contains(&format!("{r}/sets.txt:")) && out.lines().next().unwrap().contains(':'));
    has("blend-fear-surprise.table", "missing");
    has("blend-joy-fear.table", "unexpected table");
    edit("sets.txt", "abc", "0.10");
    let o = run(&["rules", "check", r]);
    let out = stdout(&o);
    let has = |file: &str, pos: &str, msg: &str| {
        let prefix = format!("{r}/{file}:{pos}");
        assert!(
            out.lines()
                .any(|l| l.starts_with(&prefix) && l.contains(msg)),
            "no `{prefix}` `{msg}` in:\n{out}"
        );
    };
    has("single-sadness.table", "", "unknown contraction term `xx`");
    has("single-anger.table", "", "unknown muscle `m99`");
    has("single-fear.table", "", "duplicate row for (h)");
    has("single-fear.table", "", "missing the row for (vh)");
    has("blend-sadness-fear.table", "", "expected 12 cells");
    // Positions are line:column.
    let line = out.lines().find(|l| l.contains("`xx`")).unwrap();
    let pos: Vec<&str> = line.split(':').collect();
    assert!(
        pos[1].parse::<usize>().unwrap() > 10 && pos[2].parse::<usize>().unwrap() > 1,
        "{line}"
    );
    assert!(out.lines().count() >= 7, "{out}");

    // Using the broken directory is an error, not a panic.
    let o = run(&["fmcv", "--sadness", "0.5", "--rules", r]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("unknown contraction term `xx`"));
}

#[test]
fn missing_rule_directory_is_an_error() {
    let o = run(&["fmcv", "--rules", "/nonexistent/rules"]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("/nonexistent/rules"), "{}", stderr(&o));
}

#[test]
fn demo_prints_the_paper_examples() {
    let o = run(&["demo"]);
    assert!(o.status.success());
    let s = stdout(&o);
    assert!(
        s.contains("fig5 neutral") && s.contains("fig7 happiness+surprise"),
        "{s}"
    );
}

// ---- render and figures ---------------------------------------------------

fn load(path: &Path) -> render::Image {
    render::Image::load_png(path).unwrap_or_else(|e| panic!("{e}"))
}

/// Adaptive supersampling (all 3 x 3 samples only on edges between
/// surfaces) against the real thing: the face rendered at three times the
/// size with one sample per pixel, box-filtered down in linear light.
#[test]
fn adaptive_supersampling_matches_full_supersampling() {
    let dir = tempfile::tempdir().unwrap();
    let (big, small) = (dir.path().join("big.png"), dir.path().join("small.png"));
    for (path, size, ss) in [(&big, "1536", "1"), (&small, "512", "3")] {
        let o = run(&[
            "render",
            "--happiness",
            "0.9",
            "--size",
            size,
            "--supersample",
            ss,
            "-o",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (big, small) = (load(&big), load(&small));
    let lin = |c: u8| (c as f64 / 255.0).powf(2.2);
    let (mut sum, mut far) = (0.0, 0);
    for y in 0..512usize {
        for x in 0..512usize {
            for k in 0..3 {
                let mut acc = 0.0;
                for dy in 0..3 {
                    for dx in 0..3 {
                        acc += lin(big.pixel((3 * x + dx) as u32, (3 * y + dy) as u32)[k]);
                    }
                }
                let want = (acc / 9.0).powf(1.0 / 2.2) * 255.0;
                let d = (want - small.pixel(x as u32, y as u32)[k] as f64).abs();
                sum += d;
                far += (d > 16.0) as usize;
            }
        }
    }
    let mean = sum / (512.0 * 512.0 * 3.0);
    // Measured: mean 0.08 of 255, 54 channel values off by more than 16.
    assert!(mean < 0.3, "mean difference {mean}");
    assert!(far < 200, "{far} channel values off by more than 16");
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("face.png");
    let o = run(&[
        "render",
        "--happiness",
        "0.8",
        "--size",
        "96",
        "-o",
        out.to_str().unwrap(),
    ]);
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).trim(), out.display().to_string());
    let img = load(&out);
    assert_eq!((img.width, img.height), (96, 96));
    // A face in the middle, background in the corner.
    assert_ne!(img.pixel(48, 40), img.pixel(1, 1));
    // The three-quarter view and a transparent background differ.
    let side = dir.path().join("side.png");
    let o = run(&[
        "render",
        "--size",
        "96",
        "--view",
        "three-quarter",
        "--transparent",
        "-o",
        side.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = load(&side);
    assert_eq!(img.pixel(1, 1)[3], 0);
    assert_eq!(img.pixel(48, 40)[3], 255);
}

#[test]
fn render_with_muscles_differs_from_neutral_and_one_side_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    for (name, list) in [
        ("neutral.png", "m1=0"),
        ("smile.png", "zygomatic_major=1,m17=0.6"),
        ("half.png", "m1:left=1"),
    ] {
        let o = run(&["render", "--fmcv", list, "--size", "128", "-o", &path(name)]);
        no_panic(&o);
        assert!(o.status.success(), "{list}: {}", stderr(&o));
    }
    let n = load(Path::new(&path("neutral.png")));
    let s = load(Path::new(&path("smile.png")));
    let h = load(Path::new(&path("half.png")));
    assert_ne!(n.rgba, s.rgba);
    assert_ne!(n.rgba, h.rgba);
    assert_ne!(s.rgba, h.rgba);
}

#[test]
fn render_errors_name_the_flag_and_what_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    for (args, expect) in [
        (vec!["--fmcv", "m99=0.5"], "unknown muscle `m99`"),
        (
            vec!["--fmcv", "m1=0.5,m2=2"],
            "entry 2 (`m2=2`): 2 is out of range",
        ),
        (vec!["--fmcv", "m1"], "expected muscle=value"),
        (vec!["--fmcv", "m1:middle=1"], "unknown side `middle`"),
        (vec!["--fmcv", "jaw:left=1"], "the jaw has no sides"),
        (
            vec!["--fmcv", "m1=0.5", "--anger", "0.3"],
            "cannot be used with",
        ),
        (vec!["--size", "5"], "from 16 to 4096"),
        (vec!["--supersample", "9"], "1 (no anti-aliasing) to 4"),
        (vec!["--size", "4096", "--supersample", "2"], "--size/--supersample: size 4096 x supersample 2 = 8192 samples per side is more than 4096"),
        (vec!["--anger", "1.5"], "--anger"),
        (vec!["--view", "side"], "expected front or three-quarter"),
    ] {
        let mut a = vec!["render"];
        a.extend(args.iter());
        a.extend(["-o", out]);
        let o = run(&a);
        no_panic(&o);
        assert!(!o.status.success(), "{args:?} should fail");
        assert!(stderr(&o).contains(expect), "{args:?}: {}", stderr(&o));
    }
    let o = run(&["render", "--anger", "0.5", "-o", "face.jpg"]);
    assert!(stderr(&o).contains("must be a .png file"), "{}", stderr(&o));
    let o = run(&["render", "-o", "/nonexistent/dir/face.png"]);
    no_panic(&o);
    assert!(
        stderr(&o).contains("/nonexistent/dir/face.png"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn figures_writes_every_image_sheet_and_manifest() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figs");
    let o = run(&[
        "figures",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "96",
        "--supersample",
        "1",
    ]);
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut expected: Vec<String> = [
        "neutral",
        "sadness",
        "happiness",
        "anger",
        "fear",
        "disgust",
        "surprise",
    ]
    .iter()
    .map(|e| format!("fig5-{e}.png"))
    .collect();
    for x in ["0.2", "0.4", "0.6", "0.8", "1.0"] {
        expected.push(format!("fig6-surprise-{x}.png"));
    }
    expected.push("fig7-anger+disgust.png".into());
    expected.push("fig7-happiness+surprise.png".into());
    for m in expression::Muscle::ALL {
        expected.push(format!("muscle-{}.png", m.column()));
    }
    for f in expected.iter().chain(&[
        "fig5.png".to_string(),
        "fig6.png".into(),
        "fig7.png".into(),
        "muscles.png".into(),
        "figures.json".into(),
    ]) {
        assert!(out.join(f).is_file(), "missing {f}");
        assert!(stdout(&o).contains(f.as_str()), "not printed: {f}");
    }
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figures.json")).unwrap()).unwrap();
    let images = manifest["images"].as_array().unwrap();
    assert_eq!(images.len(), expected.len());
    for img in images {
        let file = img["file"].as_str().unwrap();
        assert!(out.join(file).is_file(), "{file}");
        assert_eq!(img["esv"].as_object().unwrap().len(), 6);
        assert_eq!(img["fmcv"].as_object().unwrap().len(), 18);
        let mode = img["mode"].as_str().unwrap();
        if let Some(column) = file
            .strip_prefix("muscle-")
            .and_then(|f| f.strip_suffix(".png"))
        {
            // The muscle sheet: that muscle alone at 1.0.
            assert_eq!(mode, "muscles set directly");
            for (id, v) in img["fmcv"].as_object().unwrap() {
                let m = expression::Muscle::parse(id).unwrap();
                let want = if m.column() == column { 1.0 } else { 0.0 };
                assert_eq!(v.as_f64().unwrap(), want, "{file}: {id}");
            }
        } else if file.starts_with("fig7") {
            assert!(mode.starts_with("blend"), "{file}: {mode}");
        } else if file == "fig5-neutral.png" {
            assert_eq!(mode, "neutral");
        } else {
            assert!(mode.starts_with("single"), "{file}: {mode}");
        }
    }
    let anim = &manifest["animations"][0];
    assert_eq!(anim["file"], "fig6.gif");
    let dec = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(out.join("fig6.gif")).unwrap())
        .unwrap();
    let mut dec = dec;
    let mut n = 0;
    while dec.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(anim["frames"], n);
    assert_eq!(n, 63, "2.5 s at 25 fps");
    for sheet in manifest["sheets"].as_array().unwrap() {
        let img = load(&out.join(sheet.as_str().unwrap()));
        assert!(img.width > 2 * 96);
    }
    // Surprise rises across Figure 6: each face differs from the one before.
    let faces: Vec<_> = ["0.2", "0.4", "0.6", "0.8", "1.0"]
        .iter()
        .map(|x| load(&out.join(format!("fig6-surprise-{x}.png"))).rgba)
        .collect();
    for w in faces.windows(2) {
        assert_ne!(w[0], w[1]);
    }
}

#[test]
fn no_command_writes_the_figures_into_fuzzyface_out() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin().current_dir(dir.path()).output().unwrap();
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("fuzzyface-out/fig5.png").is_file());
    assert!(dir.path().join("fuzzyface-out/figures.json").is_file());
    assert!(stdout(&o).contains("fuzzyface-out/fig7.png"));
}

/// Golden images: renders compared byte for byte with PNGs kept in
/// `crates/fuzzyface/tests/golden`. Set `FUZZYFACE_BLESS=1` to rewrite them
/// on purpose, then look at them before committing.
#[test]
fn golden_images() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let bless = std::env::var_os("FUZZYFACE_BLESS").is_some();
    let dir = tempfile::tempdir().unwrap();
    // Both mode selections, where they differ: a tie for second place,
    // which the smooth default shares and the paper's strict selection
    // breaks by the seed.
    let cases: [(&str, &[&str]); 6] = [
        (
            "sadness-tie-front.png",
            &["--sadness", "0.8", "--fear", "0.7", "--anger", "0.7"],
        ),
        (
            "sadness-tie-strict-paper-front.png",
            &[
                "--sadness",
                "0.8",
                "--fear",
                "0.7",
                "--anger",
                "0.7",
                "--strict-paper",
            ],
        ),
        ("neutral-front.png", &["--fmcv", "jaw=0"]),
        (
            "surprise-three-quarter.png",
            &["--surprise", "1", "--view", "three-quarter"],
        ),
        (
            "anger-disgust-front.png",
            &["--anger", "0.8", "--disgust", "0.8"],
        ),
        ("happiness-front.png", &["--happiness", "0.9"]),
    ];
    let mut failures = Vec::new();
    for (name, args) in cases {
        let out = dir.path().join(name);
        let mut a = vec!["render", "--size", "160"];
        a.extend(args.iter());
        a.extend(["-o", out.to_str().unwrap()]);
        let o = run(&a);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let want = golden.join(name);
        if bless {
            std::fs::create_dir_all(&golden).unwrap();
            std::fs::copy(&out, &want).unwrap();
            continue;
        }
        let got = load(&out);
        let exp = load(&want);
        if got != exp {
            let diff = got
                .rgba
                .iter()
                .zip(&exp.rgba)
                .filter(|(a, b)| a != b)
                .count();
            failures.push(format!(
                "{name}: {diff} bytes differ (new render at {})",
                out.display()
            ));
        }
    }
    if !failures.is_empty() {
        let keep = dir.keep();
        panic!(
            "golden images changed (renders kept in {}):\n{}\nIf the change is intended, run FUZZYFACE_BLESS=1 cargo test --release -p fuzzyface golden and look at the new PNGs.",
            keep.display(),
            failures.join("\n")
        );
    }
}

// ---- animation --------------------------------------------------------------

fn example(name: &str) -> String {
    workspace()
        .join("examples")
        .join(name)
        .display()
        .to_string()
}

/// One JSON value per line of a file.
fn read_jsonl(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn short_timeline(dir: &Path) -> PathBuf {
    let p = dir.join("short.toml");
    std::fs::write(
        &p,
        "[[key]]\ntime = 0.0\nsurprise = 0.0\n[[key]]\ntime = 1.0\nsurprise = 1.0\n",
    )
    .unwrap();
    p
}

#[test]
fn animate_writes_a_gif_with_the_right_frames_and_delays() {
    let dir = tempfile::tempdir().unwrap();
    let tl = short_timeline(dir.path());
    let out = dir.path().join("a.gif");
    let track = dir.path().join("track.jsonl");
    let o = run(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "20",
        "--size",
        "64",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    // Not a terminal: no progress bar on stderr.
    assert_eq!(stderr(&o), "");
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(&out).unwrap()).unwrap();
    assert_eq!((dec.width(), dec.height()), (64, 64));
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame().unwrap() {
        assert_eq!(f.delay, 5, "1/20 s in hundredths");
        frames.push(f.buffer.to_vec());
    }
    assert_eq!(frames.len(), 21, "0 to 1 s at 20 fps, both ends");
    assert_ne!(frames[0], frames[20], "the face changes");
    let lines = read_jsonl(&track);
    assert_eq!(lines.len(), 21);
    assert_eq!(lines[10]["time"], 0.5);
    assert_eq!(lines[10]["felt"]["surprise"], 0.5);
    assert_eq!(lines[10]["displayed"]["surprise"], 0.5);
    assert_eq!(lines[20]["mode"], "single");
    assert_eq!(lines[20]["fmcv"].as_object().unwrap().len(), 18);
}

#[test]
fn animate_writes_an_apng_and_a_png_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let tl = short_timeline(dir.path());
    let apng = dir.path().join("a.png");
    let o = run(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "10",
        "--size",
        "48",
        "-o",
        apng.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&apng).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let actl = reader.info().animation_control.expect("an APNG");
    assert_eq!(actl.num_frames, 11);
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let mut n = 0;
    while reader.next_frame(&mut buf).is_ok() {
        let fc = reader.info().frame_control.expect("frame control");
        assert_eq!((fc.delay_num, fc.delay_den), (1, 10));
        n += 1;
    }
    assert_eq!(n, 11);
    let seq = dir.path().join("seq");
    let o = run(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "4",
        "--size",
        "32",
        "-o",
        &format!("{}/", seq.display()),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for k in 0..5 {
        assert!(seq.join(format!("frame-{k:05}.png")).is_file());
    }
    assert!(!seq.join("frame-00005.png").exists());
}

#[test]
fn animate_with_display_rules_and_speech() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.gif");
    let track = dir.path().join("t.jsonl");
    let o = run(&[
        "animate",
        &example("timeline.toml"),
        "--display-rules",
        &example("display-rules.toml"),
        "--visemes",
        &example("visemes.txt"),
        "--fps",
        "10",
        "--size",
        "32",
        "--supersample",
        "1",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines = read_jsonl(&track);
    assert_eq!(lines.len(), 101);
    // At 8 s the agent feels sadness above 0.5 and shows a smile instead.
    let l = &lines[80];
    assert!(l["felt"]["sadness"].as_f64().unwrap() > 0.6, "{l}");
    assert_eq!(l["displayed"]["sadness"], 0.0);
    assert_eq!(l["displayed"]["happiness"], 0.4);
    // Felt anger 0.7 at 8 s is shown at half.
    let (fa, da) = (
        l["felt"]["anger"].as_f64().unwrap(),
        l["displayed"]["anger"].as_f64().unwrap(),
    );
    assert!((da - fa / 2.0).abs() < 1e-9);
    // Speech from 1 s to 2.95 s.
    assert_eq!(lines[5]["speech"], 0.0);
    assert_eq!(lines[20]["speech"], 1.0);
}

#[test]
fn animate_errors_name_the_file_line_and_flag() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[[key]]\ntime = 1.0\n[[key]]\ntime = 0.5\n").unwrap();
    let out = dir.path().join("x.gif");
    let out = out.to_str().unwrap();
    let o = run(&["animate", bad.to_str().unwrap(), "-o", out]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("bad.toml:4:8: key[1].time: time goes backwards"),
        "{}",
        stderr(&o)
    );
    let long = dir.path().join("long.toml");
    std::fs::write(&long, "duration = 100000.0\n[[key]]\ntime = 0.0\n").unwrap();
    let o = run(&["animate", long.to_str().unwrap(), "-o", out]);
    no_panic(&o);
    assert!(
        stderr(&o).contains("2500001 frames, more than 90000"),
        "{}",
        stderr(&o)
    );
    let tl = example("timeline.toml");
    let badv = dir.path().join("v.txt");
    std::fs::write(&badv, "0.0 sil\n0.1 zz\n").unwrap();
    for (args, want) in [
        (
            vec![tl.as_str(), "-o", "x.mp4"],
            "expected an animated .gif",
        ),
        (vec![tl.as_str(), "--fps", "0", "-o", out], "--fps"),
        (
            vec![tl.as_str(), "--visemes", badv.to_str().unwrap(), "-o", out],
            "--visemes: ",
        ),
        (
            vec!["/nonexistent/t.toml", "-o", out],
            "/nonexistent/t.toml",
        ),
        (
            vec![
                tl.as_str(),
                "--display-rules",
                "/nonexistent/r.toml",
                "-o",
                out,
            ],
            "--display-rules: /nonexistent/r.toml",
        ),
    ] {
        let mut a = vec!["animate"];
        a.extend(args.iter());
        let o = run(&a);
        no_panic(&o);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
    let e = stderr(&run(&[
        "animate",
        &tl,
        "--visemes",
        badv.to_str().unwrap(),
        "-o",
        out,
    ]));
    assert!(e.contains("v.txt:2:5: unknown viseme `zz`"), "{e}");
}

#[test]
fn fmcv_json_shows_felt_and_displayed_with_display_rules() {
    let v = json(&[
        "fmcv",
        "--sadness",
        "0.8",
        "--display-rules",
        &example("display-rules.toml"),
        "--json",
    ]);
    assert_eq!(v["felt"]["sadness"], 0.8);
    assert_eq!(v["displayed"]["sadness"], 0.0);
    assert_eq!(v["displayed"]["happiness"], 0.4);
    assert_eq!(v["emotions"], serde_json::json!(["happiness"]));
    assert!(v["fmcv"]["zygomatic_major"].as_f64().unwrap() > 0.3);
    // Without rules there is no felt/displayed pair.
    let plain = json(&["fmcv", "--sadness", "0.8", "--json"]);
    assert!(plain.get("felt").is_none());
    // The stream applies them too.
    let o = run_stdin(
        &[
            "fmcv",
            "--jsonl",
            "--display-rules",
            &example("display-rules.toml"),
        ],
        "{\"anger\":0.6}\n",
    );
    let line: Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(line["displayed"]["anger"], 0.3);
    // And render accepts them.
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let b = dir.path().join("b.png");
    for (p, rules) in [(&a, true), (&b, false)] {
        let mut args = vec![
            "render",
            "--sadness",
            "0.8",
            "--size",
            "64",
            "-o",
            p.to_str().unwrap(),
        ];
        let r = example("display-rules.toml");
        if rules {
            args.extend(["--display-rules", &r]);
            let o = run(&args);
            assert!(o.status.success(), "{}", stderr(&o));
        } else {
            let o = run(&args);
            assert!(o.status.success(), "{}", stderr(&o));
        }
    }
    assert_ne!(load(&a).rgba, load(&b).rgba);
}

// ---- the server -------------------------------------------------------------

struct Server {
    child: std::process::Child,
    url: String,
}

impl Server {
    fn start(extra: &[&str]) -> Server {
        use std::io::BufRead;
        let mut child = bin()
            .args(["serve", "--port", "0"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start the server");
        let mut line = String::new();
        std::io::BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert!(line.contains("bound to 127.0.0.1"), "{line}");
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .expect("the address")
            .trim_end_matches('/')
            .to_string();
        Server { child, url }
    }

    fn post(&self, path: &str, body: &str) -> (u16, String, Vec<u8>) {
        let r = ureq::post(&format!("{}{path}", self.url)).send_string(body);
        let resp = match r {
            Ok(r) => r,
            Err(ureq::Error::Status(_, r)) => r,
            Err(e) => panic!("{e}"),
        };
        let status = resp.status();
        let ctype = resp.content_type().to_string();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut resp.into_reader(), &mut bytes).unwrap();
        (status, ctype, bytes)
    }

    /// Ctrl-C: the server must stop cleanly.
    fn interrupt(mut self) -> Output {
        let pid = self.child.id().to_string();
        let ok = Command::new("kill").args(["-INT", &pid]).status().unwrap();
        assert!(ok.success());
        self.child.wait_with_output_taken()
    }
}

trait WaitTaken {
    fn wait_with_output_taken(&mut self) -> Output;
}

impl WaitTaken for std::process::Child {
    fn wait_with_output_taken(&mut self) -> Output {
        let status = self.wait().unwrap();
        let mut stdout = Vec::new();
        let mut stderr = Vec::new();
        if let Some(mut s) = self.stdout.take() {
            std::io::Read::read_to_end(&mut s, &mut stdout).ok();
        }
        if let Some(mut s) = self.stderr.take() {
            std::io::Read::read_to_end(&mut s, &mut stderr).ok();
        }
        Output {
            status,
            stdout,
            stderr,
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.child.kill().ok();
    }
}

fn json_of(bytes: &[u8]) -> Value {
    serde_json::from_slice(bytes)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(bytes)))
}

#[test]
fn api_endpoints_answer_like_the_cli() {
    let s = Server::start(&[]);
    let (status, ctype, body) = s.post("/api/fmcv", r#"{"happiness": 0.8}"#);
    assert_eq!((status, ctype.as_str()), (200, "application/json"));
    let cli = json(&["fmcv", "--happiness", "0.8", "--json"]);
    assert_eq!(json_of(&body), cli);

    let (status, ctype, png) = s.post(
        "/api/render?size=96&view=three-quarter",
        r#"{"surprise": 0.9}"#,
    );
    assert_eq!((status, ctype.as_str()), (200, "image/png"));
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.png");
    std::fs::write(&p, &png).unwrap();
    let img = load(&p);
    assert_eq!((img.width, img.height), (96, 96));
    let (status, _, png2) = s.post("/api/render?size=96", r#"{"fmcv": {"m1": 1, "jaw": 0.3}}"#);
    assert_eq!(status, 200);
    assert_ne!(png, png2);

    let mesh: Value = ureq::get(&format!("{}/api/mesh", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    let n = mesh["vertices"].as_u64().unwrap() as usize;
    assert!(n >= 4000);
    assert_eq!(mesh["positions"].as_array().unwrap().len(), 3 * n);
    assert_eq!(mesh["normals"].as_array().unwrap().len(), 3 * n);
    assert_eq!(mesh["colors"].as_array().unwrap().len(), 3 * n);
    let idx = mesh["indices"].as_array().unwrap();
    assert_eq!(idx.len() % 3, 0);
    assert!(idx.iter().all(|i| (i.as_u64().unwrap() as usize) < n));
    assert!(mesh["landmarks"]["lip_corner_left"].is_u64());

    let muscles: Value = ureq::get(&format!("{}/api/muscles", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    let list = muscles.as_array().unwrap();
    assert_eq!(list.len(), 18);
    assert_eq!(list[0]["id"], "zygomatic_major");
    assert_eq!(list[0]["action_units"], "AU12");
    assert_eq!(list[17]["id"], "jaw");

    let page = ureq::get(&format!("{}/", s.url))
        .call()
        .unwrap()
        .into_string()
        .unwrap();
    assert!(page.contains("<canvas id=\"face\">"));
    let presets: Value = ureq::get(&format!("{}/api/presets", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    assert_eq!(
        presets.as_array().unwrap().len(),
        14,
        "neutral, 6 emotions, 5 surprises, 2 blends"
    );
    let example = ureq::get(&format!("{}/api/examples/timeline", s.url))
        .call()
        .unwrap()
        .into_string()
        .unwrap();
    let (status, _, frames) = s.post("/api/timeline?fps=5", &example);
    assert_eq!(status, 200);
    let frames = json_of(&frames);
    assert_eq!(frames["frames"].as_array().unwrap().len(), 51);

    let (status, ctype, glb) = s.post("/api/export?format=glb", r#"{"happiness": 0.8}"#);
    assert_eq!((status, ctype.as_str()), (200, "model/gltf-binary"));
    assert_eq!(&glb[..4], b"glTF");
    let (status, ctype, obj) = s.post("/api/export?format=obj", r#"{"fmcv": {"jaw": 0.5}}"#);
    assert_eq!((status, ctype.as_str()), (200, "model/obj"));
    assert!(obj.starts_with(b"# fuzzyface"));
    let (status, _, _) = s.post("/api/export?format=fbx", "{}");
    assert_eq!(status, 400);

    let out = s.interrupt();
    assert!(out.status.success(), "{:?}", out.status);
    assert!(String::from_utf8_lossy(&out.stdout).contains("shutting down"));
}

#[test]
fn api_bad_requests_get_400_or_413_naming_the_field() {
    let s = Server::start(&[]);
    let big = format!("{{\"anger\": 0.{}}}", "0".repeat(70_000));
    for (path, body, code, want, field) in [
        (
            "/api/fmcv",
            "{\"happiness\": 0.8",
            400,
            "malformed JSON at line 1 column 17",
            None,
        ),
        ("/api/fmcv", "[0.5]", 400, "expected a JSON object", None),
        (
            "/api/fmcv",
            r#"{"happiness": "high"}"#,
            400,
            "expected a number",
            Some("happiness"),
        ),
        (
            "/api/fmcv",
            r#"{"anger": 1.5}"#,
            400,
            "1.5 is out of range",
            Some("anger"),
        ),
        (
            "/api/fmcv",
            r#"{"anger": -0.1}"#,
            400,
            "out of range",
            Some("anger"),
        ),
        (
            "/api/fmcv",
            r#"{"anger": NaN}"#,
            400,
            "malformed JSON",
            None,
        ),
        (
            "/api/fmcv",
            r#"{"joy": 0.5}"#,
            400,
            "unknown field",
            Some("joy"),
        ),
        (
            "/api/fmcv",
            &big,
            413,
            "larger than the limit of 65536 bytes",
            None,
        ),
        (
            "/api/render",
            r#"{"fmcv": {"m99": 0.5}}"#,
            400,
            "unknown muscle",
            Some("fmcv.m99"),
        ),
        (
            "/api/render",
            r#"{"fmcv": {"m1": 2}}"#,
            400,
            "out of range",
            Some("fmcv.m1"),
        ),
        (
            "/api/render?size=5",
            "{}",
            400,
            "from 16 to 4096",
            Some("size"),
        ),
        (
            "/api/render?view=side",
            "{}",
            400,
            "unknown view `side`",
            Some("view"),
        ),
        ("/api/render?colour=red", "{}", 400, "bad query", None),
        (
            "/api/timeline",
            "[[key]]\ntime = 1.0\n[[key]]\ntime = 0.5\n",
            400,
            "timeline.toml:4:8",
            Some("key[1].time"),
        ),
        (
            "/api/timeline?fps=0",
            "[[key]]\ntime = 1.0\n",
            400,
            "1 to 100",
            Some("fps"),
        ),
    ] {
        let (status, ctype, bytes) = s.post(path, body);
        assert_eq!(
            status,
            code,
            "{path} {body:.60}: {}",
            String::from_utf8_lossy(&bytes)
        );
        assert_eq!(ctype, "application/json");
        let v = json_of(&bytes);
        let e = v["error"].as_str().unwrap();
        assert!(e.contains(want), "{path} {body:.60}: {e}");
        match field {
            Some(f) => assert_eq!(v["field"], f, "{e}"),
            None => assert!(v.get("field").is_none(), "{v}"),
        }
    }
}

fn ws_connect(
    url: &str,
) -> tungstenite::WebSocket<tungstenite::stream::MaybeTlsStream<std::net::TcpStream>> {
    let ws_url = url.replace("http://", "ws://") + "/ws";
    tungstenite::connect(ws_url).expect("connect").0
}

fn ws_frame(msg: tungstenite::Message) -> (Value, Vec<f32>) {
    let tungstenite::Message::Binary(b) = msg else {
        panic!("expected a binary frame, got {msg:?}")
    };
    let len = u32::from_le_bytes(b[0..4].try_into().unwrap()) as usize;
    let header: Value = serde_json::from_slice(&b[4..4 + len]).unwrap();
    let start = (4 + len).div_ceil(4) * 4;
    let floats = b[start..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (header, floats)
}

#[test]
fn websocket_answers_with_mode_fmcv_and_vertices_and_survives_bad_messages() {
    use tungstenite::Message;
    let s = Server::start(&[]);
    let mut ws = ws_connect(&s.url);
    ws.send(Message::Text(r#"{"happiness": 0.8}"#.into()))
        .unwrap();
    let (h, floats) = ws_frame(ws.read().unwrap());
    assert_eq!(h["mode"], "single");
    assert_eq!(h["emotions"], serde_json::json!(["happiness"]));
    let n = h["vertices"].as_u64().unwrap() as usize;
    assert_eq!(floats.len(), 9 * n, "positions, normals, colours");
    assert!(floats.iter().all(|x| x.is_finite()));
    let cli = json(&["fmcv", "--happiness", "0.8", "--json"]);
    assert_eq!(h["fmcv"], cli["fmcv"]);
    // A bad message: an error back, the connection stays open.
    for bad in [r#"{"happiness": 2}"#, "not json", r#"{"joy": 1}"#] {
        ws.send(Message::Text(bad.into())).unwrap();
        let Message::Text(t) = ws.read().unwrap() else {
            panic!("expected a text error")
        };
        let v: Value = serde_json::from_str(&t).unwrap();
        assert!(v["error"].is_string(), "{v}");
    }
    ws.send(Message::Binary(vec![1, 2, 3].into())).unwrap();
    assert!(matches!(ws.read().unwrap(), Message::Text(_)));
    // Muscles directly; the neutral face equals the rest mesh.
    ws.send(Message::Text(r#"{"fmcv": {"jaw": 1}}"#.into()))
        .unwrap();
    let (h, open) = ws_frame(ws.read().unwrap());
    assert_eq!(h["mode"], "muscles");
    ws.send(Message::Text("{}".into())).unwrap();
    let (h, rest) = ws_frame(ws.read().unwrap());
    assert_eq!(h["mode"], "neutral");
    let mesh: Value = ureq::get(&format!("{}/api/mesh", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    let p = mesh["positions"].as_array().unwrap();
    for (a, b) in rest.iter().zip(p) {
        assert!((*a as f64 - b.as_f64().unwrap()).abs() < 1e-4);
    }
    assert_ne!(open[..3 * n], rest[..3 * n], "the jaw moved vertices");
    // Colours: at rest the mesh's own; with the brows drawn down, the
    // glabella lines darken the skin and nothing gets lighter.
    let colors = mesh["colors"].as_array().unwrap();
    for (a, b) in rest[6 * n..].iter().zip(colors) {
        assert!((*a as f64 - b.as_f64().unwrap()).abs() < 1e-4);
    }
    ws.send(Message::Text(r#"{"fmcv": {"m13": 1}}"#.into()))
        .unwrap();
    let (_, frown) = ws_frame(ws.read().unwrap());
    let darker = frown[6 * n..]
        .iter()
        .zip(&rest[6 * n..])
        .filter(|(f, r)| **f < **r - 0.01)
        .count();
    assert!(darker > 20, "{darker} colour channels darkened");
    assert!(frown[6 * n..]
        .iter()
        .zip(&rest[6 * n..])
        .all(|(f, r)| *f <= *r + 1e-6));
    ws.close(None).ok();
}

#[test]
fn server_with_display_rules_reports_felt_and_displayed() {
    let s = Server::start(&["--display-rules", &example("display-rules.toml")]);
    let (status, _, body) = s.post("/api/fmcv", r#"{"sadness": 0.8}"#);
    assert_eq!(status, 200);
    let v = json_of(&body);
    assert_eq!(v["felt"]["sadness"], 0.8);
    assert_eq!(v["displayed"]["happiness"], 0.4);
    // A bad option fails before binding.
    let o = run(&[
        "serve",
        "--port",
        "0",
        "--display-rules",
        "/nonexistent/r.toml",
    ]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("/nonexistent/r.toml"));
}

/// The viewer in a real headless Chromium (Playwright from npm, Debian's
/// chromium): `.ci/run` installs both, `scripts/test` runs `npm ci`.
#[test]
fn viewer_page_in_headless_chromium() {
    let root = workspace();
    assert!(
        root.join("node_modules/playwright-core").is_dir(),
        "playwright-core is missing: run `npm ci` in {} (scripts/test does)",
        root.display()
    );
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    assert!(
        Path::new(&chromium).exists(),
        "{chromium} is missing: install Debian's chromium (`apt-get install chromium`; .ci/run does)"
    );
    let shot = root.join("target/e2e/viewer.png");
    std::fs::create_dir_all(shot.parent().unwrap()).unwrap();
    let o = Command::new("node")
        .current_dir(&root)
        .arg("tests/e2e/viewer.mjs")
        .arg(env!("CARGO_BIN_EXE_fuzzyface"))
        .arg(&shot)
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "viewer e2e failed:\n{}\n{}",
        stdout(&o),
        stderr(&o)
    );
    assert!(stdout(&o).contains("viewer e2e: ok"));
    let img = load(&shot);
    assert!(img.width >= 800);
}

// ---- FLL import ---------------------------------------------------------------

fn esv_lines() -> String {
    oracle_esvs(40).iter().map(esv_line).collect()
}

fn export_fll(dir: &Path, rules: Option<&Path>) {
    let mut a = vec![
        "rules",
        "export",
        "--format",
        "fll",
        "--out",
        dir.to_str().unwrap(),
    ];
    if let Some(r) = rules {
        a.extend(["--rules", r.to_str().unwrap()]);
    }
    let o = run(&a);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn read_dir_texts(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().to_string(),
                std::fs::read_to_string(e.path()).unwrap(),
            )
        })
        .collect()
}

#[test]
fn fll_export_import_export_is_stable_and_gives_the_same_fmcv() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    export_fll(&a, None);
    export_fll(&b, Some(&a));
    let (ta, tb) = (read_dir_texts(&a), read_dir_texts(&b));
    assert_eq!(ta.len(), 21);
    assert_eq!(ta, tb, "export -> import -> export changed the files");
    let input = esv_lines();
    let original = run_stdin(&["fmcv", "--jsonl"], &input);
    let imported = run_stdin(&["fmcv", "--jsonl", "--rules", a.to_str().unwrap()], &input);
    assert!(imported.status.success(), "{}", stderr(&imported));
    assert_eq!(
        stdout(&original),
        stdout(&imported),
        "the imported base answers differently"
    );
    let o = run(&["rules", "check", a.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("ok (21 FLL collections)"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn a_hand_edited_fll_copy_is_used_and_round_trips() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("c"),
    );
    export_fll(&a, None);
    // Edit as one would in fuzzylite's tools: at very high happiness the
    // smile is only small, and the defuzzifier is fuzzylite's own.
    let f = a.join("single-happiness.fll");
    let text = std::fs::read_to_string(&f).unwrap();
    let edited = text
        .replace(
            "if happiness is vh then zygomatic_major is vb",
            "if happiness is vh then zygomatic_major is s",
        )
        .replace(
            "OutputVariable: zygomatic_major\n  enabled: true\n  range: -0.2 1.2\n  lock-range: true\n  aggregation: Maximum\n  defuzzifier: Centroid 1000",
            "OutputVariable: zygomatic_major\n  enabled: true\n  range: -0.2 1.2\n  lock-range: true\n  aggregation: Maximum\n  defuzzifier: Centroid 200",
        );
    assert_ne!(edited, text);
    assert!(edited.contains("Centroid 200"));
    std::fs::write(&f, &edited).unwrap();
    let smile = |dir: &Path| {
        json(&[
            "fmcv",
            "--happiness",
            "1",
            "--rules",
            dir.to_str().unwrap(),
            "--json",
        ])["fmcv"]["zygomatic_major"]
            .as_f64()
            .unwrap()
    };
    let original = json(&["fmcv", "--happiness", "1", "--json"])["fmcv"]["zygomatic_major"]
        .as_f64()
        .unwrap();
    let mine = smile(&a);
    assert!(
        original > 0.9 && (mine - 0.3).abs() < 0.01,
        "{original} -> {mine}"
    );
    // Round trip of the edited base.
    export_fll(&b, Some(&a));
    export_fll(&c, Some(&b));
    assert_eq!(read_dir_texts(&b), read_dir_texts(&c));
    assert!(read_dir_texts(&b)["single-happiness.fll"].contains("defuzzifier: Centroid 200"));
    assert_eq!(smile(&b), mine);
    let input = esv_lines();
    let x = run_stdin(&["fmcv", "--jsonl", "--rules", a.to_str().unwrap()], &input);
    let y = run_stdin(&["fmcv", "--jsonl", "--rules", b.to_str().unwrap()], &input);
    assert_eq!(stdout(&x), stdout(&y));
}

#[test]
fn bad_fll_directories_are_reported_with_file_line_and_column() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    export_fll(&a, None);
    std::fs::remove_file(a.join("blend-fear-disgust.fll")).unwrap();
    let f = a.join("single-anger.fll");
    let text = std::fs::read_to_string(&f).unwrap();
    std::fs::write(
        &f,
        text.replace(" and corrugator_supercilii is ", " and corrugator is "),
    )
    .unwrap();
    let g = a.join("single-fear.fll");
    let text = std::fs::read_to_string(&g).unwrap();
    std::fs::write(
        &g,
        text.replace("OutputVariable: jaw", "OutputVariable: jaw_angle")
            .replace(" jaw is ", " jaw_angle is "),
    )
    .unwrap();
    let o = run(&["rules", "check", a.to_str().unwrap()]);
    assert!(!o.status.success());
    let out = stdout(&o);
    assert!(out.contains("blend-fear-disgust.fll: cannot read"), "{out}");
    assert!(
        out.contains("single-anger.fll:") && out.contains("corrugator"),
        "{out}"
    );
    assert!(
        out.contains("single-fear.fll: output variables are [") && out.contains("jaw_angle"),
        "{out}"
    );
    let o = run(&["fmcv", "--anger", "0.5", "--rules", a.to_str().unwrap()]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("the FLL rule directory has problems"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn fmcv_output_au_arkit_all() {
    let v = json(&["fmcv", "--happiness", "0.9", "--output", "all", "--json"]);
    assert_eq!(v["fmcv"].as_object().unwrap().len(), 18);
    assert_eq!(v["au"].as_object().unwrap().len(), 18);
    assert_eq!(v["arkit"].as_object().unwrap().len(), 52);
    assert_eq!(v["au"]["AU12"], v["fmcv"]["zygomatic_major"]);
    assert!(v["arkit"]["mouthSmileLeft"].as_f64().unwrap() > 0.5);
    let au = json(&["fmcv", "--happiness", "0.9", "--output", "au", "--json"]);
    assert!(au.get("fmcv").is_none() && au["au"].is_object() && au["mode"] == "single");
    let t = stdout(&run(&["fmcv", "--happiness", "0.9", "--output", "arkit"]));
    assert!(
        t.contains("mouthSmileLeft") && !t.contains("zygomatic_major"),
        "{t}"
    );
    // --fmcv-out follows --output.
    let dir = tempfile::tempdir().unwrap();
    let tl = short_timeline(dir.path());
    let track = dir.path().join("t.jsonl");
    let o = run(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "2",
        "--size",
        "32",
        "--output",
        "arkit",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        dir.path().join("a.gif").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let last = read_jsonl(&track).pop().unwrap();
    assert!(last["arkit"]["jawOpen"].as_f64().unwrap() > 0.3 && last.get("fmcv").is_none());
}

// ---- exports ------------------------------------------------------------------

fn validate_gltf(files: &[&Path]) {
    let root = workspace();
    assert!(
        root.join("node_modules/gltf-validator").is_dir(),
        "gltf-validator is missing: run `npm ci` in {} (scripts/test does)",
        root.display()
    );
    let o = Command::new("node")
        .current_dir(&root)
        .arg("tests/gltf/validate.mjs")
        .args(files)
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "glTF validator:\n{}{}",
        stdout(&o),
        stderr(&o)
    );
    for f in files {
        assert!(
            stdout(&o).contains(&format!("{}: 0 errors, 0 warnings", f.display())),
            "{}",
            stdout(&o)
        );
    }
}

/// The posed mesh a glTF viewer computes: morph targets with the mesh's
/// weights, then linear blend skinning with the nodes' transforms.
fn gltf_pose(path: &Path) -> Vec<[f32; 3]> {
    use glam::{Mat4, Quat, Vec3};
    let bytes = std::fs::read(path).unwrap();
    let g = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = g.blob.clone().unwrap();
    let mesh = g.meshes().next().unwrap();
    let weights = mesh.weights().unwrap().to_vec();
    let prim = mesh.primitives().next().unwrap();
    let reader = prim.reader(|_| Some(&blob));
    let mut pos: Vec<Vec3> = reader.read_positions().unwrap().map(Vec3::from).collect();
    for (t, (p, _, _)) in reader.read_morph_targets().enumerate() {
        for (v, d) in pos.iter_mut().zip(p.unwrap()) {
            *v += Vec3::from(d) * weights[t];
        }
    }
    let world = |i: usize| {
        let n = g.nodes().nth(i).unwrap();
        let (t, r, s) = n.transform().decomposed();
        Mat4::from_scale_rotation_translation(Vec3::from(s), Quat::from_array(r), Vec3::from(t))
    };
    let skin = g.skins().next().unwrap();
    let sr = skin.reader(|_| Some(&blob));
    let ibm: Vec<Mat4> = sr
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    // Joint 1 (the jaw) is a child of joint 0 (the head).
    let jm = [
        world(joints[0]) * ibm[0],
        world(joints[0]) * world(joints[1]) * ibm[1],
    ];
    let js: Vec<[u16; 4]> = reader.read_joints(0).unwrap().into_u16().collect();
    let ws: Vec<[f32; 4]> = reader.read_weights(0).unwrap().into_f32().collect();
    pos.iter()
        .zip(js.iter().zip(&ws))
        .map(|(p, (j, w))| {
            let mut out = Vec3::ZERO;
            for k in 0..4 {
                if w[k] > 0.0 {
                    out += jm[j[k] as usize].transform_point3(*p) * w[k];
                }
            }
            out.to_array()
        })
        .collect()
}

/// A float accessor of a GLB as dense VEC3 values (sparse ones expanded
/// over zeros), read straight from the JSON and the binary chunk.
fn glb_vec3(json: &Value, bin: &[u8], accessor: usize) -> Vec<[f32; 3]> {
    let acc = &json["accessors"][accessor];
    let count = acc["count"].as_u64().unwrap() as usize;
    let view = |v: &Value| {
        let bv = &json["bufferViews"][v["bufferView"].as_u64().unwrap() as usize];
        let start = bv["byteOffset"].as_u64().unwrap_or(0) as usize
            + v["byteOffset"].as_u64().unwrap_or(0) as usize;
        &bin[start..start + bv["byteLength"].as_u64().unwrap() as usize]
    };
    let f = |b: &[u8], i: usize| f32::from_le_bytes(b[4 * i..4 * i + 4].try_into().unwrap());
    let mut out = vec![[0.0f32; 3]; count];
    if acc.get("bufferView").is_some() {
        let b = view(acc);
        for (i, o) in out.iter_mut().enumerate() {
            *o = [f(b, 3 * i), f(b, 3 * i + 1), f(b, 3 * i + 2)];
        }
    }
    if let Some(sp) = acc.get("sparse") {
        let (idx, val) = (view(&sp["indices"]), view(&sp["values"]));
        for k in 0..sp["count"].as_u64().unwrap() as usize {
            let i = u32::from_le_bytes(idx[4 * k..4 * k + 4].try_into().unwrap()) as usize;
            out[i] = [f(val, 3 * k), f(val, 3 * k + 1), f(val, 3 * k + 2)];
        }
    }
    out
}

/// The wrinkles travel as COLOR_0 morph targets: the rest colour plus one
/// muscle's target at weight 1 is what fuzzyface's own shading gives for
/// that muscle alone (in linear light, as glTF stores colours).
#[test]
fn glb_colour_targets_carry_the_wrinkles() {
    use face::{Activation, Face, Side};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rest.glb");
    let o = run(&["export", "--format", "glb", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&out).unwrap();
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let json: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin = &bytes[20 + json_len + 8..];
    let prim = &json["meshes"][0]["primitives"][0];
    let base = glb_vec3(
        &json,
        bin,
        prim["attributes"]["COLOR_0"].as_u64().unwrap() as usize,
    );
    let names = json["meshes"][0]["extras"]["targetNames"]
        .as_array()
        .unwrap();
    let face = Face::new();
    let linear = |c: f32| c.clamp(0.0, 1.0).powf(2.2);
    let mut with_colour = 0;
    for (t, name) in names.iter().enumerate() {
        let target = &prim["targets"][t];
        let Some(acc) = target.get("COLOR_0") else {
            continue;
        };
        with_colour += 1;
        let delta = glb_vec3(&json, bin, acc.as_u64().unwrap() as usize);
        let name = name.as_str().unwrap();
        let (id, side) = name.rsplit_once('_').unwrap();
        let m = expression::Muscle::parse(id).unwrap();
        let side = if side == "left" {
            Side::Left
        } else {
            Side::Right
        };
        let mut a = Activation::NEUTRAL;
        a.set(m, Some(side), 1.0);
        let ours = face.shade(&a);
        let mut darker = 0;
        for (v, c) in ours.iter().enumerate() {
            for k in 0..3 {
                let theirs = base[v][k] + delta[v][k];
                assert!(
                    (theirs - linear(c[k])).abs() < 1e-4,
                    "{name}: vertex {v} channel {k}: {theirs} vs {}",
                    linear(c[k])
                );
                assert!(delta[v][k] <= 1e-7, "{name} lightens vertex {v}");
            }
            darker += (delta[v][0] < -1e-4) as usize;
        }
        assert!(darker > 10, "{name} darkens only {darker} vertices");
    }
    // Every muscle with a wrinkle pattern, both sides: forehead, brows,
    // nose, eyes, nasolabial fold, chin.
    assert!(with_colour >= 20, "{with_colour} colour targets");
    validate_gltf(&[&out]);
}

#[test]
fn glb_morph_targets_and_jaw_reproduce_our_pose_and_validate() {
    use face::{Activation, Face, Side};
    let face = Face::new();
    let (jv, jw) = face.jaw_weights();
    let mut jaw_w = vec![0.0f32; face.mesh().positions.len()];
    for (&v, &w) in jv.iter().zip(jw) {
        jaw_w[v as usize] = w;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) % 1000) as f32 / 1000.0
    };
    let mut files = Vec::new();
    let (mut worst_linear, mut worst_jaw) = (0.0f32, 0.0f32);
    for case in 0..4 {
        let mut a = Activation::NEUTRAL;
        let mut list = Vec::new();
        for m in expression::Muscle::ALL {
            if m == expression::Muscle::Jaw {
                let x = if case == 3 { 1.0 } else { rnd() };
                a.set(m, None, x);
                list.push(format!("jaw={x}"));
            } else {
                for s in Side::BOTH {
                    let x = rnd();
                    a.set(m, Some(s), x);
                    list.push(format!("{}:{}={x}", m.id(), s.id()));
                }
            }
        }
        let out = dir.path().join(format!("pose{case}.glb"));
        let o = run(&[
            "export",
            "--format",
            "glb",
            "--fmcv",
            &list.join(","),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let ours = face.deform(&a);
        let theirs = gltf_pose(&out);
        assert_eq!(ours.len(), theirs.len());
        for (v, (p, q)) in ours.iter().zip(&theirs).enumerate() {
            let d = (*p - glam::Vec3::from(*q)).length();
            if jaw_w[v] == 0.0 || jaw_w[v] == 1.0 {
                worst_linear = worst_linear.max(d);
            } else {
                worst_jaw = worst_jaw.max(d);
            }
        }
        files.push(out);
    }
    assert!(
        worst_linear <= 1e-5,
        "muscles and rigid jaw differ by {worst_linear} cm"
    );
    assert!(
        worst_jaw <= 0.1 && worst_jaw > 0.0,
        "the blended jaw differs by {worst_jaw} cm (documented: at most 0.1)"
    );
    // An animation from the example timeline.
    let anim = dir.path().join("anim.glb");
    let o = run(&[
        "export",
        "--format",
        "glb",
        "--timeline",
        &example("timeline.toml"),
        "--fps",
        "10",
        "-o",
        anim.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let g = gltf::Gltf::from_slice(&std::fs::read(&anim).unwrap()).unwrap();
    let a = g.animations().next().expect("an animation");
    let ch: Vec<_> = a.channels().collect();
    assert_eq!(ch.len(), 2);
    assert_eq!(ch[0].sampler().input().count(), 101);
    assert_eq!(ch[0].sampler().output().count(), 101 * 34);
    let names = g
        .meshes()
        .next()
        .unwrap()
        .extras()
        .as_ref()
        .unwrap()
        .get()
        .to_string();
    assert!(
        names.contains("zygomatic_major_left") && names.contains("orbicularis_oris_right"),
        "{names}"
    );
    files.push(anim);
    validate_gltf(&files.iter().map(|p| p.as_path()).collect::<Vec<_>>());
}

#[test]
fn obj_export_is_the_posed_face_with_colours() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.obj");
    let o = run(&[
        "export",
        "--format",
        "obj",
        "--surprise",
        "0.9",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let face = face::Face::new();
    let system = expression::System::default();
    let fmcv = system
        .evaluate(&expression::Esv::single(expression::Emotion::Surprise, 0.9).unwrap())
        .fmcv;
    let posed = face.pose(&fmcv);
    let vs: Vec<Vec<f32>> = text
        .lines()
        .filter(|l| l.starts_with("v "))
        .map(|l| l[2..].split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(vs.len(), posed.len());
    for (v, p) in vs.iter().zip(&posed) {
        assert_eq!(v.len(), 6, "v x y z r g b");
        assert!(
            (v[0] - p.x).abs() < 1e-5 && (v[1] - p.y).abs() < 1e-5 && (v[2] - p.z).abs() < 1e-5
        );
        assert!(v[3..].iter().all(|c| (0.0..=1.0).contains(c)));
    }
    let faces = text.lines().filter(|l| l.starts_with("f ")).count();
    assert_eq!(faces, face.mesh().triangles.len());
    assert_eq!(
        text.lines().filter(|l| l.starts_with("vn ")).count(),
        posed.len()
    );
    for (args, want) in [
        (
            vec!["export", "--format", "obj", "-o", "x.glb"],
            "--format obj writes a .obj file",
        ),
        (
            vec![
                "export",
                "--format",
                "obj",
                "--timeline",
                "t.toml",
                "-o",
                "x.obj",
            ],
            "OBJ holds one posed face",
        ),
        (
            vec!["export", "--format", "stl", "-o", "x.stl"],
            "unknown format `stl`; expected glb or obj",
        ),
    ] {
        let o = run(&args);
        no_panic(&o);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn random_bodies_get_200_or_400_never_500_and_the_websocket_stays_up() {
    let s = Server::start(&[]);
    let mut ws = ws_connect(&s.url);
    let mut seed = 11u64;
    let mut next = move |n: u64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) % n
    };
    let keys = [
        "sadness",
        "happiness",
        "anger",
        "fear",
        "disgust",
        "surprise",
        "fmcv",
        "joy",
        "",
        "m1",
    ];
    let values = [
        "0.5",
        "1",
        "0",
        "-1",
        "2",
        "1e308",
        "-0.0",
        "\"x\"",
        "null",
        "true",
        "[]",
        "{}",
        "{\"m1\":0.5}",
        "{\"jaw\":2}",
        "{\"zz\":0}",
        "0.99999",
    ];
    for _ in 0..300 {
        let body = match next(4) {
            0 => {
                let n = next(4);
                let fields: Vec<String> = (0..n)
                    .map(|_| {
                        format!(
                            "\"{}\":{}",
                            keys[next(keys.len() as u64) as usize],
                            values[next(values.len() as u64) as usize]
                        )
                    })
                    .collect();
                format!("{{{}}}", fields.join(","))
            }
            1 => values[next(values.len() as u64) as usize].to_string(),
            2 => {
                let junk = ["{", "}", "\"", ":", ",", "0.", "NaN", "[", "happiness"];
                (0..next(8))
                    .map(|_| junk[next(junk.len() as u64) as usize])
                    .collect()
            }
            _ => String::new(),
        };
        for path in ["/api/fmcv", "/api/render?size=16&supersample=1"] {
            let (status, _, _) = s.post(path, &body);
            assert!(matches!(status, 200 | 400), "{path} {body:?}: {status}");
        }
        ws.send(tungstenite::Message::Text(body.clone().into()))
            .unwrap();
        match ws.read().unwrap() {
            tungstenite::Message::Text(t) => assert!(t.contains("\"error\""), "{body:?}: {t}"),
            tungstenite::Message::Binary(b) => assert!(b.len() > 1000),
            m => panic!("{body:?}: unexpected {m:?}"),
        }
    }
}
