//! Fuzzy Control Language (IEC 61131-7) export.
//!
//! Piecewise-linear terms are written as the standard's point lists
//! `(x, y) ...`, Constant terms as singletons; a gaussian has no standard
//! form and is written in jFuzzyLogic's `gauss mean sd`. The centroid is
//! `METHOD : COG` (in the standard, `COA` is the bisector), a weighted
//! average of singletons `COGS`; aggregation is `ACCU : MAX`, `BSUM` or
//! `NSUM`.
//!
//! FCL has no Linear or Function terms, other curves, hedges but NOT,
//! outputs in conditions, activation methods, disabled parts, locks, or
//! the weighted sum; [`to_fcl`] refuses an engine that uses any of them
//! and says which.

use std::fmt::Write as _;

use crate::rule::{Activation, Expr, Hedge, SNorm, TNorm, Var};
use crate::term::{Shape, Term};
use crate::{Defuzzifier, Engine, EngineError, Weighted};

/// Writes `engine` as FCL, or says what in it FCL cannot express.
pub fn to_fcl(engine: &Engine) -> Result<String, EngineError> {
    expressible(engine).map_err(|m| EngineError(format!("FCL cannot express this engine: {m}")))?;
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
            Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_) => "COGS",
        };
        let _ = writeln!(s, "    METHOD : {method};");
        if let Some(accu) = v.aggregation {
            let _ = writeln!(s, "    ACCU : {};", accu_name(accu).unwrap_or("MAX"));
        }
        if v.default.is_nan() {
            let _ = writeln!(s, "    DEFAULT := NC;");
        } else {
            let _ = writeln!(s, "    DEFAULT := {:?};", v.default);
        }
        let _ = writeln!(s, "END_DEFUZZIFY");
    }
    for (bi, b) in engine.blocks().iter().enumerate() {
        let name = if b.name.is_empty() {
            format!("block{}", bi + 1)
        } else {
            b.name.clone()
        };
        if bi > 0 {
            let _ = writeln!(s, "END_RULEBLOCK");
        }
        let _ = writeln!(s, "\nRULEBLOCK {name}");
        if let Some(c) = b.conjunction {
            let _ = writeln!(s, "    AND : {};", and_name(c).unwrap_or("MIN"));
        }
        if let Some(d) = b.disjunction {
            let _ = writeln!(s, "    OR : {};", or_name(d).unwrap_or("MAX"));
        }
        if let Some(i) = b.implication {
            let _ = writeln!(s, "    ACT : {};", act_name(i).unwrap_or("MIN"));
        }
        for (i, r) in b.rules.iter().enumerate() {
            let mut line = format!(
                "    RULE {} : IF {} THEN ",
                i + 1,
                condition(engine, &r.antecedent, true)
            );
            let cons: Vec<String> = r
                .consequents
                .iter()
                .map(|c| {
                    let v = &engine.outputs()[c.output];
                    format!("{} IS {}", v.name, v.terms[c.term].name)
                })
                .collect();
            line.push_str(&cons.join(", "));
            if r.weight != 1.0 {
                let _ = write!(line, " WITH {:?}", r.weight);
            }
            let _ = writeln!(s, "{line};");
        }
    }
    let _ = writeln!(s, "END_RULEBLOCK\n\nEND_FUNCTION_BLOCK");
    Ok(s)
}

fn and_name(t: TNorm) -> Option<&'static str> {
    match t {
        TNorm::Minimum => Some("MIN"),
        TNorm::AlgebraicProduct => Some("PROD"),
        TNorm::BoundedDifference => Some("BDIF"),
        _ => None,
    }
}

fn act_name(t: TNorm) -> Option<&'static str> {
    match t {
        TNorm::Minimum => Some("MIN"),
        TNorm::AlgebraicProduct => Some("PROD"),
        _ => None,
    }
}

fn or_name(t: SNorm) -> Option<&'static str> {
    match t {
        SNorm::Maximum => Some("MAX"),
        SNorm::AlgebraicSum => Some("ASUM"),
        SNorm::BoundedSum => Some("BSUM"),
        _ => None,
    }
}

fn accu_name(t: SNorm) -> Option<&'static str> {
    match t {
        SNorm::Maximum => Some("MAX"),
        SNorm::BoundedSum => Some("BSUM"),
        SNorm::NormalizedSum => Some("NSUM"),
        _ => None,
    }
}

/// Why FCL cannot express `engine`, if it cannot.
fn expressible(engine: &Engine) -> Result<(), String> {
    let term_ok = |t: &Term| {
        t.is_piecewise_linear() && !matches!(t.shape, Shape::Constant { .. })
            || matches!(t.shape, Shape::Gaussian { .. })
    };
    for v in engine.inputs() {
        if !v.enabled || v.lock_range {
            return Err(format!("input `{}` is disabled or range-locked", v.name));
        }
        if let Some(t) = v.terms.iter().find(|t| !term_ok(t)) {
            return Err(format!(
                "input `{}`: term `{}` is a {}",
                v.name,
                t.name,
                t.shape.kind()
            ));
        }
    }
    for v in engine.outputs() {
        if !v.enabled || v.lock_previous {
            return Err(format!(
                "output `{}` is disabled or locks its previous value",
                v.name
            ));
        }
        let weighted = !v.defuzzifier.is_integral();
        if weighted {
            if v.defuzzifier != Defuzzifier::WeightedAverage(Weighted::Automatic)
                && v.defuzzifier != Defuzzifier::WeightedAverage(Weighted::TakagiSugeno)
            {
                return Err(format!(
                    "output `{}`: only a weighted average of constants (COGS) is FCL",
                    v.name
                ));
            }
            if let Some(t) = v
                .terms
                .iter()
                .find(|t| !matches!(t.shape, Shape::Constant { .. }))
            {
                return Err(format!(
                    "output `{}`: COGS needs Constant terms, but `{}` is a {}",
                    v.name,
                    t.name,
                    t.shape.kind()
                ));
            }
        } else if let Some(t) = v.terms.iter().find(|t| !term_ok(t)) {
            return Err(format!(
                "output `{}`: term `{}` is a {}",
                v.name,
                t.name,
                t.shape.kind()
            ));
        }
        match v.aggregation {
            None if !weighted => return Err(format!("output `{}` has no aggregation", v.name)),
            Some(a) if accu_name(a).is_none() => {
                return Err(format!(
                    "output `{}`: aggregation {} has no FCL name",
                    v.name,
                    a.fll_name()
                ))
            }
            _ => {}
        }
    }
    for b in engine.blocks() {
        if !b.enabled || b.activation != Activation::General {
            return Err(format!(
                "rule block `{}` is disabled or uses {} activation",
                b.name,
                b.activation.fll_name()
            ));
        }
        if let Some(c) = b.conjunction.filter(|&c| and_name(c).is_none()) {
            return Err(format!("conjunction {} has no FCL name", c.fll_name()));
        }
        if let Some(d) = b.disjunction.filter(|&d| or_name(d).is_none()) {
            return Err(format!("disjunction {} has no FCL name", d.fll_name()));
        }
        if let Some(i) = b.implication.filter(|&i| act_name(i).is_none()) {
            return Err(format!("implication {} has no FCL name", i.fll_name()));
        }
        for r in &b.rules {
            let mut bad = None;
            r.antecedent.visit(&mut |var, _, hedges| {
                if matches!(var, Var::Output(_)) {
                    bad = Some("an output in a condition".to_string());
                } else if !matches!(hedges, [] | [Hedge::Not]) {
                    bad = Some("a hedge other than NOT".to_string());
                }
            });
            if !r.enabled {
                bad = Some("a disabled rule".into());
            }
            if r.consequents.iter().any(|c| !c.hedges.is_empty()) {
                bad = Some("a hedge in a conclusion".into());
            }
            if let Some(m) = bad {
                return Err(format!("`{}` has {m}", engine.rule_text(r)));
            }
        }
    }
    Ok(())
}

fn condition(engine: &Engine, e: &Expr, top: bool) -> String {
    match e {
        Expr::Is { var, term, hedges } => {
            let v = match var {
                Var::Input(i) => &engine.inputs()[*i],
                Var::Output(_) => unreachable!("checked by expressible"),
            };
            let not = if hedges.is_empty() { "" } else { "NOT " };
            let t = term.map_or("", |t| v.terms[t].name.as_str());
            format!("{} IS {not}{t}", v.name)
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
    if let Shape::Constant { value } = t.shape {
        return format!("{value:?}");
    }
    let poly = t.polyline(lo, hi).unwrap_or_default();
    poly.iter()
        .map(|(x, y)| format!("({x:?}, {y:?})"))
        .collect::<Vec<_>>()
        .join(" ")
}
