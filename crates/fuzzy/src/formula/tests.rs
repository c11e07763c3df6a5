//! Unit tests of the formula parser and evaluator.
use super::Formula;

fn at(text: &str, x: f64) -> f64 {
    Formula::parse(text).unwrap().eval(x, &[])
}

#[test]
fn precedence_and_functions() {
    assert_eq!(at("1 + 2 * 3", 0.0), 7.0);
    assert_eq!(at("2 ^ 3 ^ 2", 0.0), 512.0);
    assert_eq!(at(".-x ^ 2", 3.0), -9.0);
    assert_eq!(at("-x + 1", 3.0), -2.0);
    assert_eq!(at("~x ^ 2", 3.0), 9.0);
    assert_eq!(at("(1 + 2) * 3", 0.0), 9.0);
    assert_eq!(at("-7 % 3", 0.0), 2.0);
    assert_eq!(at("fmod(-7, 3)", 0.0), -1.0);
    assert_eq!(at("lt(x, 0.5) + ge(x, 0.5) * 2", 0.25), 1.0);
    assert_eq!(at("max(1, 2) + min(1, 2) + pi - pi()", 0.0), 3.0);
    assert_eq!(at("1 and 0 or 1", 0.0), 1.0);
    assert_eq!(at("round(2.5) + round(3.5)", 0.0), 6.0);
    assert!((at("sin(x) / x", 1.0) - 1f64.sin()).abs() < 1e-15);
    assert_eq!(at("1e-3 * 1000", 0.0), 1.0);
}

#[test]
fn variables_resolve_by_name() {
    let mut f = Formula::parse("a * x + b").unwrap();
    assert_eq!(f.names(), ["a", "b"]);
    assert!(f.resolve(&["b", "c"]).unwrap_err().contains("`a`"));
    let mut f = Formula::parse("a * x + b").unwrap();
    f.resolve(&["a", "b"]).unwrap();
    assert_eq!(f.eval(2.0, &[3.0, 1.0]), 7.0);
}

#[test]
fn errors_point_at_the_problem() {
    assert_eq!(Formula::parse("1 +").unwrap_err().0, 3);
    assert!(Formula::parse("foo(1)")
        .unwrap_err()
        .1
        .contains("unknown function"));
    assert!(Formula::parse("1 $ 2").unwrap_err().1.contains("`$`"));
    assert!(Formula::parse("max(1)")
        .unwrap_err()
        .1
        .contains("two arguments"));
    let deep = "(".repeat(100) + "1" + &")".repeat(100);
    assert!(Formula::parse(&deep).unwrap_err().1.contains("nests"));
}

/// A chain as long as a formula may be parses, evaluates and drops on a
/// 2 MiB thread (the test harness's); one token more is an error at that
/// token (60,000 terms overflowed the stack).
#[test]
fn long_chains_are_bounded_and_evaluate() {
    let terms = super::MAX_TOKENS.div_ceil(2);
    let longest = vec!["x"; terms].join(" + ");
    let f = Formula::parse(&longest).unwrap();
    assert_eq!(f.eval(1.0, &[]), terms as f64);
    let mut named = Formula::parse(&vec!["a"; terms].join(" - ")).unwrap();
    named.resolve(&["a"]).unwrap();
    assert_eq!(named.eval(0.0, &[1.0]), 2.0 - terms as f64);
    drop((f, named));
    let over = longest.clone() + " + x";
    let (at, message) = Formula::parse(&over).unwrap_err();
    assert_eq!(at, longest.len() + 3, "{message}");
    assert!(message.contains("more than 4096"), "{message}");
    let (_, message) = Formula::parse(&vec!["x"; 60_000].join(" + ")).unwrap_err();
    assert!(message.contains("more than 4096"), "{message}");
}
