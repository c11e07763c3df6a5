//! Every file reader against hostile files (issue 27, round two): formulas
//! too long to evaluate, quadratic terms, unbounded reads, and input that
//! was silently accepted. The manual's robustness page lists them.

use super::hardening::{check_fails_with, fll_dir_with};
use super::{no_panic, run_stdin, stderr};

fn corpus(name: &str) -> String {
    format!("{}/tests/fuzz-corpus/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Item 3: a `Function` of 60,000 terms overflowed the stack (exit 134)
/// in `fll eval`, `rules check` and everything that loads rules; it is
/// an error at its line and column, and 2,048 terms still evaluate.
#[test]
fn a_long_function_chain_is_an_error_not_a_stack_overflow() {
    let o = run_stdin(
        &["fll", "eval", &corpus("fll-long-function.fll")],
        "a\n0.5\n",
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("fll-long-function.fll:17:8215: formula has more than 4096"),
        "{}",
        &err[..err.len().min(500)]
    );
    let chain = |n: usize| vec!["x"; n].join(" + ");
    let dir = fll_dir_with(|t| {
        t.replacen(
            "  term: vl Triangle",
            &format!(
                "  term: long Function {}\n  term: vl Triangle",
                chain(60_000)
            ),
            1,
        )
    });
    check_fails_with(dir.path(), "formula has more than 4096");
    let engine = std::fs::read_to_string(corpus("fll-long-function.fll"))
        .unwrap()
        .replace(&chain(60_000), &chain(2048));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("e.fll");
    std::fs::write(&path, engine).unwrap();
    let o = run_stdin(&["fll", "eval", path.to_str().unwrap()], "a\n0.5\n");
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Item 20: an agent writing one line at a time gets each answer before
/// it writes the next (both commands held every answer until the input
/// ended).
#[test]
fn pipes_answer_each_line_as_it_comes() {
    use std::io::{BufRead, BufReader, Write};
    let dir = tempfile::tempdir().unwrap();
    super::run_ok(&["examples", "--out", dir.path().to_str().unwrap()]);
    let heater = dir.path().join("heater.fll");
    let cases: [(Vec<&str>, &str); 3] = [
        (vec!["fmcv", "--jsonl"], "{\"happiness\": 0.8}\n"),
        (
            vec!["fmcv", "--jsonl", "--output", "arkit"],
            "{\"anger\": 0.5}\n",
        ),
        (
            vec!["fll", "eval", heater.to_str().unwrap()],
            "{\"temp\": 12}\n",
        ),
    ];
    for (args, line) in cases {
        let mut child = super::bin()
            .args(&args)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for l in BufReader::new(stdout).lines() {
                if tx.send(l.unwrap()).is_err() {
                    break;
                }
            }
        });
        for k in 0..3 {
            stdin.write_all(line.as_bytes()).unwrap();
            stdin.flush().unwrap();
            let answer = rx.recv_timeout(std::time::Duration::from_secs(10));
            assert!(
                answer.is_ok(),
                "{args:?}: no answer to line {} while the input stays open",
                k + 1
            );
            assert!(answer.unwrap().starts_with('{'), "{args:?}");
        }
        drop(stdin);
        assert!(child.wait().unwrap().success(), "{args:?}");
    }
}

/// Items 13 and 16 for `fll eval`: a 2 MiB line is reported and skipped
/// (a 1 GB one came out as `inf`), a header naming a variable twice is an
/// error at the second (it dropped a column), and the rows after both are
/// evaluated.
#[test]
fn fll_eval_skips_huge_lines_and_refuses_a_repeated_header_name() {
    let dir = tempfile::tempdir().unwrap();
    super::run_ok(&["examples", "--out", dir.path().to_str().unwrap()]);
    let heater = dir.path().join("heater.fll");
    let huge = "1".repeat(2 << 20);
    let o = run_stdin(
        &["fll", "eval", heater.to_str().unwrap()],
        &format!("{huge}\n12\n"),
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("stdin:1: the line is 2097152 bytes, longer than 1048576"),
        "{err}"
    );
    let out = super::stdout(&o);
    assert_eq!(out.lines().count(), 2, "{out}");
    assert!(!out.contains("inf"), "{out}");
    let o = run_stdin(
        &["fll", "eval", heater.to_str().unwrap()],
        "temp temp\ntemp\n12\n",
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stdin:1:6: `temp` is named twice in the header"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        super::stdout(&o).lines().count(),
        2,
        "{}",
        super::stdout(&o)
    );
}

/// Items 11 and 16: a `Discrete` of 100,000 points took 15 s to compile
/// (quadratic) and `Discrete 0 1 0.5` was taken silently as one point of
/// height 0.5; both are errors at the term, and 4,096 points load.
#[test]
fn discrete_terms_need_two_points_and_at_most_4096() {
    let engine = |points: &str| {
        format!(
            "Engine: d\nInputVariable: a\n  range: 0 1\n  term: t Discrete {points}\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: s Triangle 0 0.5 1\nRuleBlock: r\n  implication: Minimum\n  rule: if a is t then y is s\n"
        )
    };
    let dir = tempfile::tempdir().unwrap();
    let eval = |points: &str| {
        let path = dir.path().join("d.fll");
        std::fs::write(&path, engine(points)).unwrap();
        let o = run_stdin(&["fll", "eval", path.to_str().unwrap()], "0.5\n");
        no_panic(&o);
        o
    };
    let o = eval("0 1 0.5");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("d.fll:4:11: Discrete takes `x y` pairs, at least 2, and an optional height; found 1 pair(s) (an odd last number is the height, here 0.5)"),
        "{}",
        stderr(&o)
    );
    let points = |n: usize| {
        (0..n)
            .map(|k| format!("{} {}", k as f64 / n as f64, (k % 7) as f64 / 7.0))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let o = eval(&points(100_000));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Discrete has 100000 points, more than the 4096"),
        "{}",
        stderr(&o)
    );
    let o = eval(&points(4096));
    assert!(o.status.success(), "{}", stderr(&o));
    let o = eval("0 0 1 1 0.5");
    assert!(o.status.success(), "{}", stderr(&o));
}
