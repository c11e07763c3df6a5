//! The FuzzyLite Language (FLL) of fuzzylite 7 and pyfuzzylite 8: the
//! whole language, import and export.
//!
//! Export writes every number in Rust's shortest round-trip form, so an
//! engine loaded in fuzzylite has bit-identical parameters, and import
//! followed by export reproduces the engine.

use std::fmt::Write as _;

use crate::formula::Formula;
use crate::rule::{Rule, SNorm, TNorm};
use crate::term::{Shape, Term};
use crate::text::{number, number_at, words};
use crate::variable::{InputVariable, OutputVariable};
use crate::{Defuzzifier, Engine, Integration, ParseError};

mod import;
mod rules;
pub use import::from_fll;
pub use rules::parse_rule;

/// A comment line that marks `Centroid 1000` as standing for the exact
/// centroid. fuzzylite ignores it (it reads `Centroid 1000`); [`from_fll`]
/// reads every output whose defuzzifier is still `Centroid 1000` as exact,
/// so an exported engine imports as itself.
pub const EXACT_MARKER: &str = "# fuzzyface: `Centroid 1000` below stands for the exact centroid";

/// Writes `engine` as FLL.
pub fn to_fll(engine: &Engine) -> String {
    let mut s = String::new();
    if engine
        .outputs()
        .iter()
        .any(|o| o.defuzzifier == Defuzzifier::Centroid(Integration::Exact))
    {
        let _ = writeln!(s, "{EXACT_MARKER}");
    }
    let _ = writeln!(s, "Engine: {}", engine.name());
    if !engine.description().is_empty() {
        let _ = writeln!(s, "description: {}", one_line(engine.description()));
    }
    for v in engine.inputs() {
        let _ = writeln!(s, "InputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: {}", v.enabled);
        let _ = writeln!(s, "  range: {} {}", number(v.min), number(v.max));
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        for t in &v.terms {
            let _ = writeln!(s, "  term: {}", term_text(t));
        }
    }
    for v in engine.outputs() {
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: {}", v.enabled);
        let _ = writeln!(s, "  range: {:?} {:?}", v.min, v.max);
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        let _ = writeln!(s, "  aggregation: {}", snorm(v.aggregation));
        let _ = writeln!(s, "  defuzzifier: {}", defuzzifier_text(v.defuzzifier));
        let _ = writeln!(s, "  default: {}", number(v.default));
        let _ = writeln!(s, "  lock-previous: {}", v.lock_previous);
        for t in &v.terms {
            let _ = writeln!(s, "  term: {}", term_text(t));
        }
    }
    for b in engine.blocks() {
        if b.name.is_empty() {
            let _ = writeln!(s, "RuleBlock:");
        } else {
            let _ = writeln!(s, "RuleBlock: {}", b.name);
        }
        let _ = writeln!(s, "  enabled: {}", b.enabled);
        let _ = writeln!(s, "  conjunction: {}", tnorm(b.conjunction));
        let _ = writeln!(s, "  disjunction: {}", snorm(b.disjunction));
        let _ = writeln!(s, "  implication: {}", tnorm(b.implication));
        let _ = writeln!(s, "  activation: {}", b.activation);
        for r in &b.rules {
            write_rule(&mut s, engine, r);
        }
    }
    s
}

fn write_rule(s: &mut String, engine: &Engine, r: &Rule) {
    // FLL has no disabled rules; one is kept as a comment.
    let prefix = if r.enabled { "" } else { "# disabled: " };
    let _ = writeln!(s, "  {prefix}rule: {}", engine.rule_text(r));
}

fn tnorm(t: Option<TNorm>) -> &'static str {
    t.map_or("none", TNorm::fll_name)
}

fn snorm(t: Option<SNorm>) -> &'static str {
    t.map_or("none", SNorm::fll_name)
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn term_text(t: &Term) -> String {
    if t.height == 1.0 {
        format!("{} {}", t.name, t.shape)
    } else {
        format!("{} {} {:?}", t.name, t.shape, t.height)
    }
}

/// The FLL name of a defuzzifier. The exact centroid has no fuzzylite
/// counterpart and is written as fuzzylite's default `Centroid 1000`
/// (with [`EXACT_MARKER`] at the top of the file).
pub fn defuzzifier_text(d: Defuzzifier) -> String {
    let weighted = |name: &str, w: crate::Weighted| match w {
        crate::Weighted::Automatic => name.to_string(),
        w => format!("{name} {}", w.fll_name()),
    };
    match d {
        Defuzzifier::Centroid(Integration::Exact) => {
            format!("Centroid {}", crate::DEFAULT_RESOLUTION)
        }
        Defuzzifier::Centroid(Integration::Sampled(n)) => format!("Centroid {n}"),
        Defuzzifier::Bisector(n) => format!("Bisector {n}"),
        Defuzzifier::MeanOfMaximum(n) => format!("MeanOfMaximum {n}"),
        Defuzzifier::SmallestOfMaximum(n) => format!("SmallestOfMaximum {n}"),
        Defuzzifier::LargestOfMaximum(n) => format!("LargestOfMaximum {n}"),
        Defuzzifier::WeightedAverage(w) => weighted("WeightedAverage", w),
        Defuzzifier::WeightedSum(w) => weighted("WeightedSum", w),
    }
}

/// The term types with a fixed number of parameters (before the optional
/// height), in fuzzylite's names.
const ARITIES: [(&str, usize); 19] = [
    ("Triangle", 3),
    ("Trapezoid", 4),
    ("Rectangle", 2),
    ("Ramp", 2),
    ("Gaussian", 2),
    ("Arc", 2),
    ("Bell", 3),
    ("Binary", 2),
    ("Concave", 2),
    ("Cosine", 2),
    ("GaussianProduct", 4),
    ("PiShape", 4),
    ("SemiEllipse", 2),
    ("Sigmoid", 2),
    ("SigmoidDifference", 4),
    ("SigmoidProduct", 4),
    ("Spike", 2),
    ("SShape", 2),
    ("ZShape", 2),
];

fn shape_of(kind: &str, p: &[f64]) -> Shape {
    match kind {
        "Triangle" => Shape::Triangle {
            a: p[0],
            b: p[1],
            c: p[2],
        },
        "Trapezoid" => Shape::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        "Rectangle" => Shape::Rectangle {
            start: p[0],
            end: p[1],
        },
        "Ramp" => Shape::Ramp {
            start: p[0],
            end: p[1],
        },
        "Gaussian" => Shape::Gaussian {
            mean: p[0],
            sd: p[1],
        },
        "Arc" => Shape::Arc {
            start: p[0],
            end: p[1],
        },
        "Bell" => Shape::Bell {
            center: p[0],
            width: p[1],
            slope: p[2],
        },
        "Binary" => Shape::Binary {
            start: p[0],
            direction: p[1],
        },
        "Concave" => Shape::Concave {
            inflection: p[0],
            end: p[1],
        },
        "Cosine" => Shape::Cosine {
            center: p[0],
            width: p[1],
        },
        "GaussianProduct" => Shape::GaussianProduct {
            mean_a: p[0],
            sd_a: p[1],
            mean_b: p[2],
            sd_b: p[3],
        },
        "PiShape" => Shape::PiShape {
            bottom_left: p[0],
            top_left: p[1],
            top_right: p[2],
            bottom_right: p[3],
        },
        "SemiEllipse" => Shape::SemiEllipse {
            start: p[0],
            end: p[1],
        },
        "Sigmoid" => Shape::Sigmoid {
            inflection: p[0],
            slope: p[1],
        },
        "SigmoidDifference" => Shape::SigmoidDifference {
            left: p[0],
            rising: p[1],
            falling: p[2],
            right: p[3],
        },
        "SigmoidProduct" => Shape::SigmoidProduct {
            left: p[0],
            rising: p[1],
            falling: p[2],
            right: p[3],
        },
        "Spike" => Shape::Spike {
            center: p[0],
            width: p[1],
        },
        "SShape" => Shape::SShape {
            start: p[0],
            end: p[1],
        },
        _ => Shape::ZShape {
            start: p[0],
            end: p[1],
        },
    }
}

/// `name Type p1 p2 ... [height]`, as in FLL and in fuzzyface's sets file.
/// `Function` takes a formula, `Linear` its coefficients, `Discrete` x y
/// pairs, `Constant` one value (the last three take no height).
pub fn parse_term(value: &str, col: usize, line: usize) -> Result<Term, ParseError> {
    let w: Vec<(usize, &str)> = words(value).collect();
    if w.len() < 2 {
        return Err(ParseError::new(
            line,
            col,
            format!("expected `name Type parameters...`, found `{value}`"),
        ));
    }
    let (name_off, name) = w[0];
    if !crate::term::is_identifier(name) {
        return Err(ParseError::new(
            line,
            col + name_off,
            format!("term name `{name}` is not an identifier"),
        ));
    }
    let (kind_off, kind) = w[1];
    let kcol = col + kind_off;
    if kind == "Function" {
        let start = w.get(2).map_or(value.len(), |x| x.0);
        let formula = Formula::parse(&value[start..])
            .map_err(|(c, m)| ParseError::new(line, col + start + c, m))?;
        return Ok(Term::new(name, Shape::Function(Box::new(formula))));
    }
    let mut p = Vec::new();
    for &(off, s) in &w[2..] {
        p.push(number_at(s, col + off, line)?);
    }
    let (shape, height) = match kind {
        "Discrete" => {
            // fuzzylite's reading: x y pairs, an odd last number the height.
            let h = if p.len() % 2 == 1 { p.pop() } else { None };
            let pairs = p.len() / 2;
            if pairs < 2 {
                let height = h.map_or(String::new(), |h| {
                    format!(" (an odd last number is the height, here {h})")
                });
                return Err(ParseError::new(
                    line,
                    kcol,
                    format!("Discrete takes `x y` pairs, at least 2, and an optional height; found {pairs} pair(s){height}"),
                ));
            }
            if pairs > MAX_DISCRETE_POINTS {
                return Err(ParseError::new(
                    line,
                    kcol,
                    format!("Discrete has {pairs} points, more than the {MAX_DISCRETE_POINTS} a term may have (compiling its clipped areas takes time quadratic in them)"),
                ));
            }
            let points = p.chunks(2).map(|c| (c[0], c[1])).collect();
            (Shape::Discrete { points }, h)
        }
        "Linear" => (Shape::Linear { coefficients: p }, None),
        "Constant" => {
            if p.len() != 1 {
                return Err(ParseError::new(
                    line,
                    kcol,
                    format!(
                        "Constant takes 1 parameter (and no height), found {}",
                        p.len()
                    ),
                ));
            }
            (Shape::Constant { value: p[0] }, None)
        }
        _ => {
            let Some(&(_, n)) = ARITIES.iter().find(|a| a.0 == kind) else {
                let mut known: Vec<&str> = ARITIES.iter().map(|a| a.0).collect();
                known.extend(["Constant", "Discrete", "Function", "Linear"]);
                known.sort_unstable();
                return Err(ParseError::new(
                    line,
                    kcol,
                    format!(
                        "unknown term type `{kind}`; expected one of: {}",
                        known.join(", ")
                    ),
                ));
            };
            let h = match p.len() {
                k if k == n => None,
                k if k == n + 1 => Some(p[n]),
                k => {
                    return Err(ParseError::new(
                        line,
                        kcol,
                        format!("{kind} takes {n} parameters (and an optional height), found {k}"),
                    ))
                }
            };
            (shape_of(kind, &p), h)
        }
    };
    let term = Term {
        name: name.to_string(),
        shape,
        height: height.unwrap_or(1.0),
    };
    term.validate()
        .map_err(|m| ParseError::new(line, kcol, m))?;
    Ok(term)
}

/// Most points of a `Discrete` term: its clipped areas are compiled per
/// distinct height, in time quadratic in the points (100,000 took 15 s;
/// 4,096 take milliseconds, and fuzzylite's examples have at most 102).
pub const MAX_DISCRETE_POINTS: usize = 4096;

/// Parses a defuzzifier's FLL text (`Centroid 200`, `WeightedAverage
/// TakagiSugeno`); the error says what would be valid.
pub fn parse_defuzzifier(value: &str) -> Result<Defuzzifier, String> {
    let mut it = value.split_whitespace();
    let kind = it.next().unwrap_or("");
    let param = it.next();
    if let Some(extra) = it.next() {
        return Err(format!("unexpected `{extra}` after the defuzzifier"));
    }
    if let "WeightedAverage" | "WeightedSum" = kind {
        let w = match param {
            None | Some("Automatic") => crate::Weighted::Automatic,
            Some("TakagiSugeno") => crate::Weighted::TakagiSugeno,
            Some("Tsukamoto") => crate::Weighted::Tsukamoto,
            Some(other) => {
                return Err(format!(
                    "unknown {kind} type `{other}`; expected Automatic, TakagiSugeno or Tsukamoto"
                ))
            }
        };
        return Ok(if kind == "WeightedAverage" {
            Defuzzifier::WeightedAverage(w)
        } else {
            Defuzzifier::WeightedSum(w)
        });
    }
    let n = match param {
        None => crate::DEFAULT_RESOLUTION,
        Some(w) => w
            .parse::<u32>()
            .ok()
            .filter(|&n| (1..=crate::MAX_RESOLUTION).contains(&n))
            .ok_or_else(|| {
                format!(
                    "expected a resolution, an integer from 1 to {}, found `{w}`",
                    crate::MAX_RESOLUTION
                )
            })?,
    };
    Ok(match kind {
        "Centroid" => Defuzzifier::Centroid(Integration::Sampled(n)),
        "Bisector" => Defuzzifier::Bisector(n),
        "MeanOfMaximum" => Defuzzifier::MeanOfMaximum(n),
        "SmallestOfMaximum" => Defuzzifier::SmallestOfMaximum(n),
        "LargestOfMaximum" => Defuzzifier::LargestOfMaximum(n),
        other => {
            return Err(format!(
            "unknown defuzzifier `{other}`; expected Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum, WeightedAverage or WeightedSum"
        ))
        }
    })
}

pub(crate) fn new_input(name: &str) -> InputVariable {
    InputVariable::new(name, f64::NEG_INFINITY, f64::INFINITY, Vec::new())
}

pub(crate) fn new_output(name: &str) -> OutputVariable {
    let mut o = OutputVariable::new(name, f64::NAN, f64::NAN, Vec::new())
        .with_defuzzifier(Defuzzifier::Centroid(Integration::Sampled(
            crate::DEFAULT_RESOLUTION,
        )))
        .with_default(f64::NAN);
    o.aggregation = None;
    o
}
