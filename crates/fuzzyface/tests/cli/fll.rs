//! FLL import.

use super::{
    esv_line, json, no_panic, oracle_esvs, read_jsonl, run, run_ok, run_stdin, short_timeline,
    stderr, stdout, BTreeMap, Path, PathBuf, Value,
};

pub(crate) fn esv_lines() -> String {
    oracle_esvs(40).iter().map(esv_line).collect()
}

pub(crate) fn export_fll(dir: &Path, rules: Option<&Path>) {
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
    run_ok(&a);
}

pub(crate) fn read_dir_texts(dir: &Path) -> BTreeMap<String, String> {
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
pub(crate) fn fll_export_import_export_is_stable_and_gives_the_same_fmcv() {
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
pub(crate) fn a_hand_edited_fll_copy_is_used_and_round_trips() {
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
pub(crate) fn bad_fll_directories_are_reported_with_file_line_and_column() {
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
    // Valid fuzzylite, but not an engine fuzzyface can explain rule by rule.
    let h = a.join("single-sadness.fll");
    let text = std::fs::read_to_string(&h).unwrap();
    std::fs::write(
        &h,
        text.replacen("aggregation: Maximum", "aggregation: AlgebraicSum", 1),
    )
    .unwrap();
    let o = run(&["rules", "check", a.to_str().unwrap()]);
    assert!(!o.status.success());
    let out = stdout(&o);
    assert!(out.contains("blend-fear-disgust.fll: cannot read"), "{out}");
    assert!(
        out.contains("single-sadness.fll: is not a classic Mamdani engine"),
        "{out}"
    );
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
pub(crate) fn fmcv_output_au_arkit_all() {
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
    run_ok(&[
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
    let last = read_jsonl(&track).pop().unwrap();
    assert!(last["arkit"]["jawOpen"].as_f64().unwrap() > 0.3 && last.get("fmcv").is_none());
}

/// The example engine `fuzzyface examples` writes: chained Mamdani and
/// Takagi-Sugeno blocks.
const GENERIC_FLL: &str = include_str!("../../data/heater.fll");

fn generic_fll() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("heater.fll");
    std::fs::write(&path, GENERIC_FLL).unwrap();
    (dir, path)
}

#[test]
fn fll_eval_reads_columns_and_json_lines_and_matches_the_engine() {
    let (_dir, path) = generic_fll();
    let file = path.to_str().unwrap();
    let engine = fuzzy::from_fll(GENERIC_FLL).unwrap();
    let mut scratch = engine.scratch();
    let temps = [-5.0, 0.0, 12.5, 20.0, 33.0, 45.0];
    let want: Vec<Vec<f64>> = temps
        .iter()
        .map(|&t| {
            let mut out = [0.0; 2];
            engine.evaluate(&[t], &mut out, &mut scratch).unwrap();
            out.to_vec()
        })
        .collect();
    // fld style, with a header and a comment: an .fld file back.
    let input = format!(
        "temp\n# a comment\n{}\n",
        temps.map(|t| t.to_string()).join("\n")
    );
    let o = run_stdin(&["fll", "eval", file], &input);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("temp power fan"));
    for (line, w) in lines.zip(&want) {
        let got: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(got.len(), 3, "{line}");
        for (g, w) in got[1..].iter().zip(w) {
            assert!(g == w || (g.is_nan() && w.is_nan()), "{line}: want {w:?}");
        }
    }
    // JSON lines keyed by name.
    let input: String = temps
        .iter()
        .map(|t| format!("{{\"temp\": {t}}}\n"))
        .collect();
    let o = run_stdin(&["fll", "eval", file], &input);
    assert!(o.status.success(), "{}", stderr(&o));
    for (line, w) in stdout(&o).lines().zip(&want) {
        let v: Value = serde_json::from_str(line).unwrap();
        assert_eq!(
            v["power"].as_f64(),
            Some(w[0]).filter(|x| x.is_finite()),
            "{line}"
        );
        assert_eq!(
            v["fan"].as_f64(),
            Some(w[1]).filter(|x| x.is_finite()),
            "{line}"
        );
    }
    // The chained fan output follows power: 100 power when power is low.
    assert!(want.iter().any(|w| w[1] > 0.0));
}

#[test]
fn fll_eval_reports_bad_lines_and_goes_on() {
    let (_dir, path) = generic_fll();
    let file = path.to_str().unwrap();
    let o = run_stdin(&["fll", "eval", file], "10\nten\n10 20\nnan\n30\n");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stdout(&o).lines().count(), 3, "{}", stdout(&o));
    let e = stderr(&o);
    assert!(
        e.contains("stdin:2:1: expected a number, found `ten`"),
        "{e}"
    );
    assert!(
        e.contains("stdin:3:1: expected 1 number (temp), found 2"),
        "{e}"
    );
    assert!(e.contains("stdin:4:1: input `temp` is nan"), "{e}");
    assert!(e.contains("3 bad line(s) skipped"), "{e}");
    let o = run_stdin(
        &["fll", "eval", file],
        "{\"temp\": 1}\n{\"tmp\": 1}\n{\"temp\": \"x\"}\n",
    );
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("stdin:2:1: `tmp` is not an input; expected: temp"),
        "{e}"
    );
    assert!(
        e.contains("stdin:3:1: field `temp`: expected a number"),
        "{e}"
    );
}

#[test]
fn fll_errors_name_the_file_line_and_flag() {
    let (dir, path) = generic_fll();
    let bad = dir.path().join("bad.fll");
    std::fs::write(
        &bad,
        GENERIC_FLL.replace("Ramp 20.0 40.0", "Ramp 20.0 forty"),
    )
    .unwrap();
    let o = run_stdin(&["fll", "eval", bad.to_str().unwrap()], "");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    let (line, text) = GENERIC_FLL
        .lines()
        .enumerate()
        .find(|l| l.1.contains("Ramp 20.0 40.0"))
        .unwrap();
    let column = text.find("40.0").unwrap() + 1;
    assert!(
        stderr(&o).contains(&format!(
            "{}:{}:{column}: expected a number, found `forty`",
            bad.display(),
            line + 1
        )),
        "{}",
        stderr(&o)
    );
    let file = path.to_str().unwrap();
    let o = run_stdin(&["fll", "eval", file, "--tolerance", "2"], "");
    assert!(
        stderr(&o).contains("expected an activation tolerance in [0, 1)"),
        "{}",
        stderr(&o)
    );
    let o = run_stdin(&["fll", "eval", file, "--defuzz", "Middle"], "");
    assert!(
        stderr(&o).contains("unknown defuzzifier `Middle`"),
        "{}",
        stderr(&o)
    );
    // A weighted defuzzifier on the Mamdani output's triangles: Tsukamoto
    // needs monotonic terms, and says so.
    let o = run_stdin(
        &["fll", "eval", file, "--defuzz", "WeightedAverage Tsukamoto"],
        "",
    );
    assert!(
        stderr(&o).contains("--defuzz: output `power`: Tsukamoto needs monotonic terms"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn fll_eval_overrides_and_bench() {
    let (_dir, path) = generic_fll();
    let file = path.to_str().unwrap();
    let engine = fuzzy::from_fll(GENERIC_FLL).unwrap();
    let exact = engine
        .with_defuzzifier(fuzzy::Defuzzifier::Centroid(fuzzy::Integration::Exact))
        .unwrap_err();
    // A centroid for every output fails on the Takagi-Sugeno one, whose
    // aggregation is none: the error names it.
    assert!(exact.to_string().contains("output `fan`"), "{exact}");
    let o = run_stdin(&["fll", "eval", file, "--tolerance", "1e-6"], "13\n");
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["fll", "bench", file, "--rows", "50", "--seconds", "0.2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("per second (general path)"),
        "{}",
        stdout(&o)
    );
}

/// A rule directory with a curved set: the exact centroid samples there,
/// and says so.
#[test]
fn inexact_centroids_are_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    export_fll(&a, None);
    for e in std::fs::read_dir(&a).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        std::fs::write(
            &p,
            text.replace(
                "term: vs Triangle -0.1 0.1 0.3",
                "term: vs Gaussian 0.1 0.1",
            ),
        )
        .unwrap();
    }
    let o = run(&["fmcv", "--anger", "0.5", "--rules", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("its terms `vs` (Gaussian) are not piecewise linear, so the exact centroid samples 10000 midpoints"),
        "{e}"
    );
    assert!(e.contains("and 377 more output(s)"), "{e}");
}
