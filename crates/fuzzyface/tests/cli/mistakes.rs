//! Mistakes a new user makes, and what fuzzyface says (issue 27, items 18
//! and 23): each message names what would be valid.

use super::{no_panic, run, run_stdin, stderr, stdout, workspace};

fn fails_with(args: &[&str], code: i32, want: &str) {
    let o = run(args);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
}

#[test]
fn emotions_written_another_way_get_a_tip() {
    fails_with(
        &["render", "--joy", "0.5", "-o", "x.png"],
        2,
        "tip: the emotions are --sadness, --happiness, --anger, --fear, --disgust and --surprise",
    );
    fails_with(
        &["render", "happiness", "-o", "x.png"],
        2,
        "tip: an emotion is a flag with its intensity: --happiness X",
    );
    // clap's own suggestion is not doubled.
    let o = run(&["render", "--happines", "0.5", "-o", "x.png"]);
    assert!(stderr(&o).contains("a similar argument exists: '--happiness'"));
    assert!(!stderr(&o).contains("the emotions are"), "{}", stderr(&o));
    // A command without emotion flags gets no emotion tip.
    let o = run(&["demo", "--joy", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!stderr(&o).contains("tip: the emotions"), "{}", stderr(&o));
}

#[test]
fn json_mistakes_say_what_and_where() {
    let o = run_stdin(
        &["fmcv", "--jsonl"],
        "{\"happiness\": 0.5}\n{\"happiness\": \"0.5\"}\n{\"happiness\": 0.5,}\n",
    );
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[1].contains("found the string \\\"0.5\\\"; send the number without quotes"),
        "{out}"
    );
    assert!(
        lines[2].contains("malformed JSON at line 3 column 19"),
        "{out}"
    );
    // A 50 MB key came back in full; the echo is cut at 200 characters.
    let key = "k".repeat(100_000);
    let o = run_stdin(&["fmcv", "--jsonl"], &format!("{{\"{key}\": 0.5}}\n"));
    let out = stdout(&o);
    assert!(out.len() < 1_000, "{} bytes", out.len());
    assert!(out.contains("... (100000 bytes in all)"), "{out}");
}

#[test]
fn rules_check_of_a_missing_directory_is_a_usage_error() {
    fails_with(
        &["rules", "check", "/nonexistent/rules"],
        2,
        "/nonexistent/rules: no such directory",
    );
}

/// `explain` takes `--display-rules` as `fmcv` does, and explains the
/// displayed ESV.
#[test]
fn explain_takes_display_rules() {
    let rules = workspace().join("examples/display-rules.toml");
    let args = |json: bool| {
        let mut a = vec![
            "explain".to_string(),
            "--anger".into(),
            "0.9".into(),
            "--display-rules".into(),
            rules.to_str().unwrap().into(),
        ];
        if json {
            a.push("--json".into());
        }
        a
    };
    let text = run(&args(false).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(text.status.success(), "{}", stderr(&text));
    let out = stdout(&text);
    assert!(
        out.starts_with("felt      anger 0.900\ndisplayed "),
        "{out}"
    );
    let json = run(&args(true).iter().map(String::as_str).collect::<Vec<_>>());
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["felt"]["anger"], 0.9);
    let shown = run(&[
        "fmcv",
        "--anger",
        "0.9",
        "--display-rules",
        rules.to_str().unwrap(),
        "--json",
    ]);
    let f: serde_json::Value = serde_json::from_slice(&shown.stdout).unwrap();
    assert_eq!(v["displayed"], f["displayed"], "{v} {f}");
    assert_eq!(v["fmcv"], f["fmcv"]);
}
