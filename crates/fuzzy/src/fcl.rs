//! Fuzzy Control Language (IEC 61131-7) export.
//!
//! Piecewise-linear terms are written as the standard's point lists
//! `(x, y) ...`; a gaussian has no standard form and is written in
//! jFuzzyLogic's `gauss mean sd`. The centroid is `METHOD : COG` (in the
//! standard, `COA` is the bisector); max aggregation is `ACCU : MAX`.

use std::fmt::Write as _;

use crate::rule::{Expr, SNorm, TNorm};
use crate::term::{Shape, Term};
use crate::{Defuzzifier, Engine};

pub fn to_fcl(engine: &Engine) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "FUNCTION_BLOCK {}", engine.name());
    if !engine.description().is_empty() {
        let _ = writeln!(s, "(* {} *)", engine.description().replace("*)", "* )"));
    }
    let _ = writeln!(s, "\nVAR_INPUT");
    for v in engine.inputs() {
        let _ = writeln!(s, "    {} : REAL;", v.name);
    }
    let _ = writeln!(s, "END_VAR\n\nVAR_OUTPUT");
    for v in engine.outputs() {
        let _ = writeln!(s, "    {} : REAL;", v.name);
    }
    let _ = writeln!(s, "END_VAR");
    for v in engine.inputs() {
        let _ = writeln!(s, "\nFUZZIFY {}", v.name);
        let _ = writeln!(s, "    RANGE := ({:?} .. {:?});", v.min, v.max);
        for t in &v.terms {
            let _ = writeln!(s, "    TERM {} := {};", t.name, points(t, v.min, v.max));
        }
        let _ = writeln!(s, "END_FUZZIFY");
    }
    for v in engine.outputs() {
        let _ = writeln!(s, "\nDEFUZZIFY {}", v.name);
        let _ = writeln!(s, "    RANGE := ({:?} .. {:?});", v.min, v.max);
        for t in &v.terms {
            let _ = writeln!(s, "    TERM {} := {};", t.name, points(t, v.min, v.max));
        }
        let method = match v.defuzzifier {
            Defuzzifier::Centroid(_) => "COG",
            Defuzzifier::Bisector(_) => "COA",
            Defuzzifier::MeanOfMaximum(_) => "MM",
            Defuzzifier::SmallestOfMaximum(_) => "LM",
            Defuzzifier::LargestOfMaximum(_) => "RM",
        };
        let _ = writeln!(s, "    METHOD : {method};");
        let _ = writeln!(s, "    ACCU : MAX;");
        if v.default.is_nan() {
            let _ = writeln!(s, "    DEFAULT := NC;");
        } else {
            let _ = writeln!(s, "    DEFAULT := {:?};", v.default);
        }
        let _ = writeln!(s, "END_DEFUZZIFY");
    }
    let ops = engine.operators();
    let _ = writeln!(s, "\nRULEBLOCK rules");
    let _ = writeln!(
        s,
        "    AND : {};",
        match ops.conjunction {
            TNorm::Minimum => "MIN",
            TNorm::AlgebraicProduct => "PROD",
        }
    );
    let _ = writeln!(
        s,
        "    OR : {};",
        match ops.disjunction {
            SNorm::Maximum => "MAX",
            SNorm::AlgebraicSum => "ASUM",
        }
    );
    let _ = writeln!(
        s,
        "    ACT : {};",
        match ops.implication {
            TNorm::Minimum => "MIN",
            TNorm::AlgebraicProduct => "PROD",
        }
    );
    for (i, r) in engine.rules().iter().enumerate() {
        let mut line = format!(
            "    RULE {} : IF {} THEN ",
            i + 1,
            condition(engine, &r.antecedent, true)
        );
        let cons: Vec<String> = r
            .consequents
            .iter()
            .map(|&(o, t)| {
                let v = &engine.outputs()[o];
                format!("{} IS {}", v.name, v.terms[t].name)
            })
            .collect();
        line.push_str(&cons.join(", "));
        if r.weight != 1.0 {
            let _ = write!(line, " WITH {:?}", r.weight);
        }
        let _ = writeln!(s, "{line};");
    }
    let _ = writeln!(s, "END_RULEBLOCK\n\nEND_FUNCTION_BLOCK");
    s
}

fn condition(engine: &Engine, e: &Expr, top: bool) -> String {
    match e {
        Expr::Is {
            input,
            term,
            negated,
        } => {
            let v = &engine.inputs()[*input];
            let not = if *negated { "NOT " } else { "" };
            format!("{} IS {not}{}", v.name, v.terms[*term].name)
        }
        Expr::And(a, b) | Expr::Or(a, b) => {
            let op = if matches!(e, Expr::And(..)) {
                "AND"
            } else {
                "OR"
            };
            let inner = format!(
                "{} {op} {}",
                condition(engine, a, false),
                condition(engine, b, false)
            );
            if top {
                inner
            } else {
                format!("({inner})")
            }
        }
    }
}

fn points(t: &Term, lo: f64, hi: f64) -> String {
    if let Shape::Gaussian { mean, sd } = t.shape {
        return format!("gauss {mean:?} {sd:?}");
    }
    let poly = t.polyline(lo, hi).unwrap_or_default();
    poly.iter()
        .map(|(x, y)| format!("({x:?}, {y:?})"))
        .collect::<Vec<_>>()
        .join(" ")
}
