//! The command line's own outputs: shell completions, manual pages, help
//! that names everything a command writes, and the paper's Table 4 for
//! the scripts.

use super::{json, no_panic, run, run_ok, stderr, stdout, Command};

/// Every command, as clap names it.
const COMMANDS: [&str; 15] = [
    "figures",
    "render",
    "animate",
    "serve",
    "export",
    "fmcv",
    "stream",
    "explain",
    "demo",
    "rules",
    "examples",
    "fll",
    "study",
    "completions",
    "man",
];

#[test]
fn completions_load_in_bash_and_name_every_command() {
    let script = stdout(&run_ok(&["completions", "bash"]));
    for c in COMMANDS {
        assert!(script.contains(c), "bash completions lack `{c}`");
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzzyface.bash");
    std::fs::write(&path, &script).unwrap();
    let o = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "source {} && complete -p fuzzyface",
            path.display()
        ))
        .output()
        .expect("run bash");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("fuzzyface"), "{}", stdout(&o));
    for shell in ["zsh", "fish", "powershell"] {
        let s = stdout(&run_ok(&["completions", shell]));
        assert!(s.contains("fuzzyface") && s.contains("explain"), "{shell}");
    }
    let o = run(&["completions", "tcsh"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bash") && stderr(&o).contains("powershell"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn man_writes_a_page_per_command() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("man");
    let listed = stdout(&run_ok(&["man", "--out", out.to_str().unwrap()]));
    let mut names = vec!["fuzzyface.1".to_string()];
    names.extend(COMMANDS.iter().map(|c| format!("fuzzyface-{c}.1")));
    names.extend([
        "fuzzyface-study-table4.1".into(),
        "fuzzyface-rules-plot.1".into(),
    ]);
    for n in &names {
        let page = std::fs::read_to_string(out.join(n)).unwrap_or_else(|e| panic!("{n}: {e}"));
        assert!(
            page.starts_with(".ie") || page.contains(".TH"),
            "{n}: {page:.80}"
        );
        assert!(listed.contains(n.as_str()), "{n} not listed");
    }
    assert!(!out.join("fuzzyface-help.1").exists());
    // An output that cannot be made is an error naming it.
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "x").unwrap();
    let o = run(&["man", "--out", blocker.join("sub").to_str().unwrap()]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("sub"), "{}", stderr(&o));
}

#[test]
fn help_names_everything_a_command_writes() {
    let top = stdout(&run_ok(&["--help"]));
    assert!(top.contains("heater.fll"), "{top}");
    assert!(top.contains("plot"), "{top}");
    let rules = stdout(&run_ok(&["rules", "--help"]));
    for sub in ["export", "check", "plot", "init"] {
        assert!(rules.contains(sub), "{rules}");
    }
    let study = stdout(&run_ok(&["study", "--help"]));
    assert!(study.contains("table4"), "{study}");
    // What `examples` writes is what its help says.
    let dir = tempfile::tempdir().unwrap();
    let written = stdout(&run_ok(&[
        "examples",
        "--out",
        dir.path().to_str().unwrap(),
    ]));
    for file in [
        "timeline.toml",
        "display-rules.toml",
        "visemes.txt",
        "heater.fll",
    ] {
        assert!(written.contains(file), "{written}");
    }
}

#[test]
fn table4_for_the_scripts_is_the_papers() {
    let v = json(&["study", "table4", "--json"]);
    let labels: Vec<&str> = v["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    assert_eq!(labels, fuzzyface::paper::TABLE4_LABELS);
    let table = v["table4"].as_array().unwrap();
    for (r, row) in table.iter().enumerate() {
        for (c, x) in row.as_array().unwrap().iter().enumerate() {
            assert_eq!(x.as_u64(), Some(fuzzyface::paper::TABLE4[r][c] as u64));
        }
    }
    // Each intended expression's column is 20 people.
    for c in 0..7 {
        let sum: u64 = table.iter().map(|row| row[c].as_u64().unwrap()).sum();
        assert_eq!(sum, 100);
    }
    let people: u64 = v["figure7"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a[1].as_u64().unwrap())
        .sum();
    assert_eq!(people, 20);
    let text = stdout(&run_ok(&["study", "table4"]));
    assert!(text.contains("  11  anger and disgust"), "{text}");
}
