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
