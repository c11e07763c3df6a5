//! FLL import.

use super::*;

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
