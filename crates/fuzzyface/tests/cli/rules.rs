//! Rules.

use super::{json, no_panic, run, run_ok, stderr, stdout};

#[test]
pub(crate) fn rules_export_writes_every_collection() {
    let dir = tempfile::tempdir().unwrap();
    for fmt in ["fll", "fcl"] {
        let out = dir.path().join(fmt);
        run_ok(&[
            "rules",
            "export",
            "--format",
            fmt,
            "--out",
            out.to_str().unwrap(),
        ]);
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
pub(crate) fn rules_init_check_and_use_an_edited_copy() {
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
pub(crate) fn rules_check_reports_every_problem_with_position() {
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
pub(crate) fn missing_rule_directory_is_an_error() {
    let o = run(&["fmcv", "--rules", "/nonexistent/rules"]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("/nonexistent/rules"), "{}", stderr(&o));
}

#[test]
pub(crate) fn demo_prints_the_paper_examples() {
    let o = run(&["demo"]);
    assert!(o.status.success());
    let s = stdout(&o);
    assert!(
        s.contains("fig5 neutral") && s.contains("fig7 happiness+surprise"),
        "{s}"
    );
}
