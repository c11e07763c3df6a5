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
