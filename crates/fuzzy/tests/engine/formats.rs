//! FLL import (fuzzylite text, errors by line and column) and FCL export.

use super::SAMPLE_FLL;
use fuzzy::{from_fll, to_fcl, to_fll, Defuzzifier, Expr, Integration};

#[test]
pub(crate) fn fll_import_reads_fuzzylite_text() {
    let e = from_fll(SAMPLE_FLL).unwrap();
    assert_eq!(e.inputs()[0].terms.len(), 2);
    assert_eq!(
        e.outputs()[0].defuzzifier,
        Defuzzifier::Centroid(Integration::Sampled(200))
    );
    assert!(e.outputs()[0].default.is_nan());
    assert_eq!(e.outputs()[0].terms[1].height, 0.9);
    assert_eq!(e.rules()[1].weight, 0.5);
    assert_eq!(e.rules()[1].antecedent, Expr::is_not(0, 0));
    assert_eq!(
        from_fll(&to_fll(&e)).unwrap().evaluate_vec(&[0.3]).unwrap(),
        e.evaluate_vec(&[0.3]).unwrap()
    );
}

#[test]
pub(crate) fn fll_import_errors_name_line_and_column() {
    let cases = [
        (
            "  term: small Triangle 0 0.25 0.5",
            "  term: small Triangle 0 x 0.5",
            "16:26",
            "expected a number",
        ),
        (
            "  term: small Triangle 0 0.25 0.5",
            "  term: small Blob 0 0.25 0.5",
            "16:15",
            "unknown term type `Blob`",
        ),
        (
            "if a is lo then y is small",
            "if a is lo then y is huge",
            "24:30",
            "`huge` is not a term of `y`",
        ),
        (
            "if a is lo then y is small",
            "if b is lo then y is small",
            "",
            "unknown variable `b`",
        ),
        (
            "if a is lo then y is small",
            "if a is very lo then y is any",
            "",
            "the hedge `any` cannot conclude a rule",
        ),
        (
            "if a is lo then y is small",
            "if a is lo and a is hi or then y is small",
            "",
            "unknown variable `then`",
        ),
        (
            "aggregation: Maximum",
            "aggregation: Blend",
            "",
            "unknown s-norm `Blend`; expected none or one of: Maximum, AlgebraicSum",
        ),
        (
            "defuzzifier: Centroid 200",
            "defuzzifier: Centroid -3",
            "",
            "an integer from 1 to 1000000",
        ),
        (
            "defuzzifier: Centroid 200",
            "defuzzifier: Centroid 1000001",
            "",
            "an integer from 1 to 1000000, found `1000001`",
        ),
    ];
    // Bounded depth: neither the parser nor the evaluation can overflow
    // the stack.
    let nested = |levels: usize| {
        format!(
            "rule: if {}a is lo{} then y is small",
            "(".repeat(levels),
            ")".repeat(levels)
        )
    };
    let chain = |terms: usize| {
        format!(
            "rule: if {} then y is small",
            vec!["a is lo"; terms].join(" and ")
        )
    };
    let (ok_nested, ok_chain, nested, chain) = (nested(64), chain(1024), nested(65), chain(1025));
    for ok in [&ok_nested, &ok_chain] {
        let text = SAMPLE_FLL.replace("rule: if a is lo then y is small", ok);
        let engine = from_fll(&text).unwrap_or_else(|e| panic!("{}: {e}", &ok[..40]));
        let inputs = vec![0.1; engine.inputs().len()];
        assert!(engine.evaluate_vec(&inputs).is_ok());
    }
    let cases: Vec<(&str, &str, &str, &str)> = cases
        .into_iter()
        .chain([
            (
                "rule: if a is lo then y is small",
                nested.as_str(),
                "",
                "more than 64 levels of parentheses in one rule",
            ),
            (
                "rule: if a is lo then y is small",
                chain.as_str(),
                "",
                "more than 1024 propositions in one rule",
            ),
        ])
        .collect();
    for (from, to, at, msg) in cases {
        let text = SAMPLE_FLL.replace(from, to);
        assert_ne!(text, SAMPLE_FLL, "case {to}");
        let err = from_fll(&text).unwrap_err();
        let s = err.to_string();
        assert!(s.contains(msg), "{to}: {s}");
        assert!(err.line > 0, "{to}: no line in {s}");
        if !at.is_empty() {
            assert!(s.contains(at), "{to}: expected position {at} in {s}");
        }
    }
}

#[test]
pub(crate) fn fcl_export_uses_cog_for_the_centroid() {
    let e = from_fll(SAMPLE_FLL).unwrap();
    let fcl = to_fcl(&e).unwrap();
    assert!(fcl.contains("METHOD : COG;"), "{fcl}");
    assert!(fcl.contains("FUNCTION_BLOCK sample"));
    assert!(
        fcl.contains("TERM small := (0.0, 0.0) (0.25, 1.0) (0.5, 0.0) (1.0, 0.0);"),
        "{fcl}"
    );
    assert!(
        fcl.contains("RULE 2 : IF a IS NOT lo THEN y IS big WITH 0.5;"),
        "{fcl}"
    );
    assert!(fcl.contains("DEFAULT := NC;"));
    assert!(fcl.trim_end().ends_with("END_FUNCTION_BLOCK"));
}

/// A byte-order mark before the first line is no error (it failed on an
/// invisible character), and a file with no output is refused, not taken
/// as an engine that computes nothing.
#[test]
pub(crate) fn fll_import_skips_a_bom_and_refuses_an_engine_without_outputs() {
    let with_bom = format!("\u{feff}{SAMPLE_FLL}");
    let e = from_fll(&with_bom).unwrap();
    assert_eq!(
        e.inputs().len(),
        from_fll(SAMPLE_FLL).unwrap().inputs().len()
    );
    for empty in ["", "\u{feff}", "# only a comment\n", "Engine: nothing\n"] {
        let err = from_fll(empty).unwrap_err();
        assert!(
            err.message.contains("no `OutputVariable:`"),
            "{empty:?}: {}",
            err.message
        );
    }
}

/// An input's terms can be swapped for as many others: the engine then
/// evaluates as one read with them; a wrong count or input is an error.
#[test]
pub(crate) fn input_terms_can_be_replaced() {
    let e = from_fll(SAMPLE_FLL).unwrap();
    let swapped = SAMPLE_FLL
        .replace("term: lo Ramp 1 0", "term: lo Ramp 0.8 0.2")
        .replace("term: hi Ramp 0 1", "term: hi Triangle 0 1 2");
    let terms = from_fll(&swapped).unwrap().inputs()[0].terms.clone();
    let replaced = e.with_input_terms(0, terms.clone()).unwrap();
    for x in [0.1, 0.3, 0.5, 0.9] {
        assert_eq!(
            replaced.evaluate_vec(&[x]).unwrap(),
            from_fll(&swapped).unwrap().evaluate_vec(&[x]).unwrap()
        );
    }
    assert_ne!(
        replaced.evaluate_vec(&[0.3]).unwrap(),
        e.evaluate_vec(&[0.3]).unwrap()
    );
    let err = e.with_input_terms(0, terms[..1].to_vec()).unwrap_err();
    assert_eq!(err.to_string(), "input 0 has 2 terms; 1 given");
    let err = e.with_input_terms(3, terms).unwrap_err();
    assert_eq!(err.to_string(), "input 3 does not exist");
}
