//! The FuzzyLite Language (FLL) of fuzzylite 7 and pyfuzzylite 8.
//!
//! Export writes every number in Rust's shortest round-trip form, so an
//! engine loaded in fuzzylite has bit-identical parameters. Import reads
//! the subset this engine evaluates (one rule block, Maximum aggregation,
//! General activation, the `not` hedge) and says so when a file goes
//! beyond it.

use std::fmt::Write as _;

use crate::rule::{Expr, Rule, SNorm, TNorm};
use crate::term::{Shape, Term};
use crate::variable::{InputVariable, OutputVariable};
use crate::{Defuzzifier, Engine, Integration, Operators, ParseError};

mod rules;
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
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {:?} {:?}", v.min, v.max);
        let _ = writeln!(s, "  lock-range: false");
        for t in &v.terms {
            let _ = writeln!(s, "  term: {}", term_text(t));
        }
    }
    for v in engine.outputs() {
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {:?} {:?}", v.min, v.max);
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        let _ = writeln!(s, "  aggregation: Maximum");
        let _ = writeln!(s, "  defuzzifier: {}", defuzzifier_text(v.defuzzifier));
        let _ = writeln!(s, "  default: {}", number(v.default));
        let _ = writeln!(s, "  lock-previous: false");
        for t in &v.terms {
            let _ = writeln!(s, "  term: {}", term_text(t));
        }
    }
    let ops = engine.operators();
    let _ = writeln!(s, "RuleBlock: rules");
    let _ = writeln!(s, "  enabled: true");
    let _ = writeln!(s, "  conjunction: {}", ops.conjunction.fll_name());
    let _ = writeln!(s, "  disjunction: {}", ops.disjunction.fll_name());
    let _ = writeln!(s, "  implication: {}", ops.implication.fll_name());
    let _ = writeln!(s, "  activation: General");
    for r in engine.rules() {
        let _ = writeln!(s, "  rule: {}", engine.rule_text(r));
    }
    s
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else {
        format!("{x:?}")
    }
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
    match d {
        Defuzzifier::Centroid(Integration::Exact) => {
            format!("Centroid {}", crate::DEFAULT_RESOLUTION)
        }
        Defuzzifier::Centroid(Integration::Sampled(n)) => format!("Centroid {n}"),
        Defuzzifier::Bisector(n) => format!("Bisector {n}"),
        Defuzzifier::MeanOfMaximum(n) => format!("MeanOfMaximum {n}"),
        Defuzzifier::SmallestOfMaximum(n) => format!("SmallestOfMaximum {n}"),
        Defuzzifier::LargestOfMaximum(n) => format!("LargestOfMaximum {n}"),
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Engine,
    Input,
    Output,
    Rules,
}

/// Reads an engine from FLL text. Errors carry the line and column.
pub fn from_fll(text: &str) -> Result<Engine, ParseError> {
    let mut name = String::from("engine");
    let mut description = String::new();
    let mut inputs: Vec<InputVariable> = Vec::new();
    let mut outputs: Vec<OutputVariable> = Vec::new();
    let mut ops = Operators::default();
    let mut rule_lines: Vec<(usize, usize, &str)> = Vec::new();
    let mut section = Section::None;
    let mut blocks = 0;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let content = raw.split('#').next().unwrap_or("");
        if content.trim().is_empty() {
            continue;
        }
        let indent = content.len() - content.trim_start().len();
        let Some(colon) = content.find(':') else {
            return Err(ParseError::new(
                line_no,
                indent + 1,
                format!("expected `key: value`, found `{}`", content.trim()),
            ));
        };
        let key = content[..colon].trim();
        let value_start =
            colon + 1 + (content[colon + 1..].len() - content[colon + 1..].trim_start().len());
        let value = content[colon + 1..].trim();
        let vcol = value_start + 1;
        let at = |msg: String| ParseError::new(line_no, vcol, msg);
        match key {
            "Engine" => {
                section = Section::Engine;
                name = value.to_string();
            }
            "InputVariable" => {
                section = Section::Input;
                inputs.push(InputVariable::new(value, 0.0, 1.0, Vec::new()));
            }
            "OutputVariable" => {
                section = Section::Output;
                outputs.push(
                    OutputVariable::new(value, 0.0, 1.0, Vec::new()).with_defuzzifier(
                        Defuzzifier::Centroid(Integration::Sampled(crate::DEFAULT_RESOLUTION)),
                    ),
                );
            }
            "RuleBlock" => {
                blocks += 1;
                if blocks > 1 {
                    return Err(ParseError::new(
                        line_no,
                        indent + 1,
                        "only one RuleBlock is supported; merge the rules into one block".into(),
                    ));
                }
                section = Section::Rules;
            }
            "description" => {
                if section == Section::Engine {
                    description = value.to_string();
                }
            }
            "enabled" => {
                if value != "true" {
                    return Err(at(format!(
                        "only `enabled: true` is supported, found `{value}`"
                    )));
                }
            }
            "lock-previous" => {
                if value != "false" {
                    return Err(at(format!(
                        "only `lock-previous: false` is supported, found `{value}`"
                    )));
                }
            }
            "aggregation" => {
                if value != "Maximum" {
                    return Err(at(format!(
                        "only `aggregation: Maximum` is supported, found `{value}`"
                    )));
                }
            }
            "activation" => {
                if !(value == "General" || value.is_empty() || value == "none") {
                    return Err(at(format!(
                        "only `activation: General` is supported, found `{value}`"
                    )));
                }
            }
            "range" => {
                let nums = numbers(value, vcol, line_no)?;
                if nums.len() != 2 {
                    return Err(at(format!("expected `range: min max`, found `{value}`")));
                }
                match section {
                    Section::Input => {
                        let v = inputs.last_mut().expect("input section");
                        (v.min, v.max) = (nums[0], nums[1]);
                    }
                    Section::Output => {
                        let v = outputs.last_mut().expect("output section");
                        (v.min, v.max) = (nums[0], nums[1]);
                    }
                    _ => return Err(at("`range` belongs to a variable".into())),
                }
            }
            "lock-range" => {
                let b = match value {
                    "true" => true,
                    "false" => false,
                    _ => return Err(at(format!("expected `true` or `false`, found `{value}`"))),
                };
                match section {
                    Section::Output => outputs.last_mut().expect("output").lock_range = b,
                    Section::Input if !b => {}
                    Section::Input => {
                        return Err(at("`lock-range: true` on an input is not supported".into()))
                    }
                    _ => return Err(at("`lock-range` belongs to a variable".into())),
                }
            }
            "default" => {
                let v = number_at(value, vcol, line_no)?;
                match section {
                    Section::Output => outputs.last_mut().expect("output").default = v,
                    _ => return Err(at("`default` belongs to an output variable".into())),
                }
            }
            "defuzzifier" => {
                let d = parse_defuzzifier(value).map_err(at)?;
                match section {
                    Section::Output => outputs.last_mut().expect("output").defuzzifier = d,
                    _ => return Err(at("`defuzzifier` belongs to an output variable".into())),
                }
            }
            "term" => {
                let t = parse_term(value, vcol, line_no)?;
                match section {
                    Section::Input => inputs.last_mut().expect("input").terms.push(t),
                    Section::Output => outputs.last_mut().expect("output").terms.push(t),
                    _ => return Err(at("`term` belongs to a variable".into())),
                }
            }
            "conjunction" | "implication" => {
                let n = TNorm::from_fll_name(value).ok_or_else(|| {
                    at(format!(
                        "unknown {key} `{value}`; expected Minimum or AlgebraicProduct"
                    ))
                })?;
                if key == "conjunction" {
                    ops.conjunction = n;
                } else {
                    ops.implication = n;
                }
            }
            "disjunction" => {
                ops.disjunction = SNorm::from_fll_name(value).ok_or_else(|| {
                    at(format!(
                        "unknown disjunction `{value}`; expected Maximum or AlgebraicSum"
                    ))
                })?;
            }
            "rule" => {
                if section != Section::Rules {
                    return Err(at("`rule` belongs to a RuleBlock".into()));
                }
                rule_lines.push((line_no, vcol, value));
            }
            other => {
                return Err(ParseError::new(
                    line_no,
                    indent + 1,
                    format!("unknown key `{other}`"),
                ))
            }
        }
    }
    if text.lines().any(|l| l.trim() == EXACT_MARKER) {
        let sampled = Defuzzifier::Centroid(Integration::Sampled(crate::DEFAULT_RESOLUTION));
        for o in &mut outputs {
            if o.defuzzifier == sampled {
                o.defuzzifier = Defuzzifier::Centroid(Integration::Exact);
            }
        }
    }
    let mut rules = Vec::with_capacity(rule_lines.len());
    for (line_no, col, text) in rule_lines {
        let r = parse_rule(text, &inputs, &outputs)
            .map_err(|(c, m)| ParseError::new(line_no, col + c, m))?;
        rules.push(r);
    }
    let engine =
        Engine::new(name, inputs, outputs, ops, rules).map_err(|e| ParseError::new(0, 0, e.0))?;
    Ok(engine.with_description(description))
}

fn number_at(s: &str, col: usize, line: usize) -> Result<f64, ParseError> {
    s.parse::<f64>()
        .map_err(|_| ParseError::new(line, col, format!("expected a number, found `{s}`")))
}

fn numbers(s: &str, col: usize, line: usize) -> Result<Vec<f64>, ParseError> {
    words(s)
        .map(|(off, w)| number_at(w, col + off, line))
        .collect()
}

/// Whitespace-separated words with their byte offsets.
pub(crate) fn words(s: &str) -> impl Iterator<Item = (usize, &str)> {
    s.split_whitespace()
        .map(move |w| (w.as_ptr() as usize - s.as_ptr() as usize, w))
}

fn parse_defuzzifier(value: &str) -> Result<Defuzzifier, String> {
    let mut it = value.split_whitespace();
    let kind = it.next().unwrap_or("");
    let n = match it.next() {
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
            "unsupported defuzzifier `{other}`; expected Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum or LargestOfMaximum"
        ))
        }
    })
}

/// `name Type p1 p2 ... [height]`, as in FLL and in fuzzyface's sets file.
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
    let mut p = Vec::new();
    for &(off, s) in &w[2..] {
        p.push(number_at(s, col + off, line)?);
    }
    let arity = |n: usize| -> Result<Option<f64>, ParseError> {
        match p.len() {
            k if k == n => Ok(None),
            k if k == n + 1 => Ok(Some(p[n])),
            k => Err(ParseError::new(
                line,
                col + kind_off,
                format!("{kind} takes {n} parameters (and an optional height), found {k}"),
            )),
        }
    };
    let (shape, height) = match kind {
        "Triangle" => (
            Shape::Triangle {
                a: p.first().copied().unwrap_or(0.0),
                b: p.get(1).copied().unwrap_or(0.0),
                c: p.get(2).copied().unwrap_or(0.0),
            },
            arity(3)?,
        ),
        "Trapezoid" => (
            Shape::Trapezoid {
                a: p.first().copied().unwrap_or(0.0),
                b: p.get(1).copied().unwrap_or(0.0),
                c: p.get(2).copied().unwrap_or(0.0),
                d: p.get(3).copied().unwrap_or(0.0),
            },
            arity(4)?,
        ),
        "Rectangle" | "Ramp" | "Gaussian" => {
            let h = arity(2)?;
            let (a, b) = (p[0], p[1]);
            let shape = match kind {
                "Rectangle" => Shape::Rectangle { start: a, end: b },
                "Ramp" => Shape::Ramp { start: a, end: b },
                _ => Shape::Gaussian { mean: a, sd: b },
            };
            (shape, h)
        }
        "Discrete" => {
            let h = if p.len() % 2 == 1 { p.pop() } else { None };
            let points = p.chunks(2).map(|c| (c[0], c[1])).collect();
            (Shape::Discrete { points }, h)
        }
        other => {
            return Err(ParseError::new(
                line,
                col + kind_off,
                format!(
                    "unsupported term type `{other}`; expected Triangle, Trapezoid, Rectangle, Ramp, Gaussian or Discrete"
                ),
            ))
        }
    };
    let term = Term {
        name: name.to_string(),
        shape,
        height: height.unwrap_or(1.0),
    };
    term.validate()
        .map_err(|m| ParseError::new(line, col + kind_off, m))?;
    Ok(term)
}
