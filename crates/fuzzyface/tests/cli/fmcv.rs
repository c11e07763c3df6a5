//! Fmcv.

use super::{no_panic, run, run_ok, run_stdin, stderr, stdout, Value};

pub(crate) fn json(args: &[&str]) -> Value {
    let o = run(args);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

#[test]
pub(crate) fn fmcv_json_has_mode_emotions_and_all_18_muscles() {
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
pub(crate) fn fmcv_table_is_readable() {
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
pub(crate) fn threshold_and_seed_flags() {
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
pub(crate) fn bad_flag_values_are_clear_errors() {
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
pub(crate) fn jsonl_stream_reports_bad_lines_and_goes_on() {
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

/// `explain --json` reproduces `fmcv --json`: per muscle, the weighted sum
/// of its contributions' centroids is the FMCV value, in both selections,
/// near the threshold and in blends; `--muscle` picks muscles, `--all`
/// adds the rules that did not fire.
#[test]
pub(crate) fn explain_reproduces_fmcv_rule_by_rule() {
    for flags in [
        vec!["--anger", "0.8", "--disgust", "0.8"],
        vec!["--sadness", "0.7", "--fear", "0.3"],
        vec!["--happiness", "0.2"],
        vec!["--sadness", "0.5", "--fear", "0.5", "--anger", "0.45"],
        vec!["--surprise", "0.9", "--strict-paper"],
        vec![],
    ] {
        let mut args = vec!["explain", "--json"];
        args.extend(&flags);
        let x = json(&args);
        let mut args = vec!["fmcv", "--json"];
        args.extend(&flags);
        let f = json(&args);
        assert_eq!(x["fmcv"], f["fmcv"], "{flags:?}");
        assert_eq!(x["mode"], f["mode"], "{flags:?}");
        let muscles = x["muscles"].as_array().unwrap();
        let nonzero = f["fmcv"]
            .as_object()
            .unwrap()
            .values()
            .filter(|v| v.as_f64() != Some(0.0))
            .count();
        assert_eq!(muscles.len(), nonzero, "{flags:?}");
        for m in muscles {
            let sum = contributions_sum(m);
            let want = f["fmcv"][m["muscle"].as_str().unwrap()].as_f64().unwrap();
            assert!(
                (sum.clamp(0.0, 1.0) - want).abs() < 1e-12,
                "{flags:?} {}: {sum} vs {want}",
                m["muscle"]
            );
            for c in m["contributions"].as_array().unwrap() {
                for r in c["rules"].as_array().unwrap() {
                    assert!(r["activation"].as_f64().unwrap() > 0.0);
                }
            }
        }
    }
    let one = json(&["explain", "--json", "--anger", "0.8", "--muscle", "m13"]);
    assert_eq!(one["muscles"].as_array().unwrap().len(), 1);
    assert_eq!(one["muscles"][0]["muscle"], "corrugator_supercilii");
    let fired = one["muscles"][0]["contributions"][0]["rules"]
        .as_array()
        .unwrap()
        .len();
    let all = json(&[
        "explain", "--json", "--anger", "0.8", "--muscle", "m13", "--all",
    ]);
    let listed = all["muscles"][0]["contributions"][0]["rules"]
        .as_array()
        .unwrap()
        .len();
    assert!(fired >= 1 && listed == 5, "fired {fired}, listed {listed}");
    let o = run(&["explain", "--anger", "0.8"]);
    assert!(o.status.success());
    assert!(
        stdout(&o).contains("m13 corrugator_supercilii = "),
        "{}",
        stdout(&o)
    );
    let o = run(&["explain", "--muscle", "m99"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("unknown muscle `m99`"),
        "{}",
        stderr(&o)
    );
}

/// `explain --plot` and `rules plot` draw the sets as SVG or PNG (the same
/// two files from the embedded tables and from their FLL export).
#[test]
pub(crate) fn explain_and_rules_plot_write_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let plot = |path: &std::path::Path| {
        run_ok(&[
            "explain",
            "--anger",
            "0.8",
            "--disgust",
            "0.2",
            "--muscle",
            "m10",
            "--plot",
            path.to_str().unwrap(),
        ])
    };
    let svg = dir.path().join("x.svg");
    plot(&svg);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert_eq!(
        text.matches("centroid 0.2517").count(),
        2,
        "title and marker of the blend's panel"
    );
    assert!(text.contains("blend-anger-disgust: disgust = 0.200"));
    // The same plot as PNG, twice the size: the blend's centroid (0.2517
    // on -0.2..1.2) is a dashed dark line in the last panel.
    let png = dir.path().join("x.png");
    plot(&png);
    let img = render::Image::load_png(&png).unwrap();
    let panels = text.matches(r#"font-weight="bold""#).count() as u32;
    assert_eq!((img.width, img.height), (1280, 340 * panels));
    let x = (2.0 * (44.0 + (0.2517 + 0.2) / 1.4 * 580.0)) as u32;
    let top = 340 * (panels - 1);
    let dark = (top + 68..top + 280)
        .filter(|&y| (x - 2..=x + 2).any(|x| img.pixel(x, y)[0] < 0x50))
        .count();
    assert!(
        (60..200).contains(&dark),
        "{dark} dark rows on the centroid's column"
    );
    let o = run(&[
        "explain",
        "--anger",
        "0.8",
        "--plot",
        dir.path().join("x.jpg").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("expected a file name ending in .svg or .png, found `"),
        "{}",
        stderr(&o)
    );
    let fll = dir.path().join("fll");
    run_ok(&[
        "rules",
        "export",
        "--format",
        "fll",
        "--out",
        fll.to_str().unwrap(),
    ]);
    for (name, rules) in [("embedded", None), ("fll", Some(fll.to_str().unwrap()))] {
        let out = dir.path().join(format!("plots-{name}"));
        let mut args = vec!["rules", "plot", "--out", out.to_str().unwrap()];
        if let Some(r) = rules {
            args.extend(["--rules", r]);
        }
        run_ok(&args);
        let mut files: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        assert_eq!(files, ["contraction.svg", "intensity.svg"], "{name}");
        let intensity = std::fs::read_to_string(out.join("intensity.svg")).unwrap();
        for term in [">vl<", ">l<", ">m<", ">h<", ">vh<"] {
            assert!(intensity.contains(term), "{name}: {term}");
        }
    }
    let out = dir.path().join("plots-png");
    run_ok(&[
        "rules",
        "plot",
        "--format",
        "png",
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in ["contraction.png", "intensity.png"] {
        let img = render::Image::load_png(&out.join(f)).unwrap();
        assert_eq!((img.width, img.height), (1280, 340), "{f}");
    }
}

/// An explained muscle's `weight x centroid` summed over its contributions.
pub(crate) fn contributions_sum(m: &serde_json::Value) -> f64 {
    m["contributions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["weight"].as_f64().unwrap() * c["centroid"].as_f64().unwrap())
        .sum()
}
