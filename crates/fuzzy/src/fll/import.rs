//! FLL import. Keys are read as fuzzylite 8 reads them; where fuzzylite
//! would fail at run time (an operator a rule needs is `none`) the import
//! fails at once, with the line. Defaults for keys a file leaves out, as in
//! fuzzylite: inputs range over all reals, outputs have no aggregation and
//! a NaN default, operators are `none`; unlike fuzzylite, a missing
//! `activation` is General and a missing `defuzzifier` is `Centroid 1000`.

use super::{new_input, new_output, parse_defuzzifier, parse_term, EXACT_MARKER};
use crate::rule::{Activation, Comparator, RuleBlock, SNorm, TNorm};
use crate::text::{number_at, numbers};
use crate::variable::{InputVariable, OutputVariable};
use crate::{Defuzzifier, Engine, Integration, ParseError};

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Engine,
    Input,
    Output,
    Rules,
}

struct Block<'a> {
    block: RuleBlock,
    rules: Vec<(usize, usize, &'a str)>,
}

/// Reads an engine from FLL text. Errors carry the line and column.
pub fn from_fll(text: &str) -> Result<Engine, ParseError> {
    // A UTF-8 byte-order mark (as some editors write) is no part of the text.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut name = String::from("engine");
    let mut description = String::new();
    let mut inputs: Vec<InputVariable> = Vec::new();
    let mut outputs: Vec<(OutputVariable, usize, bool)> = Vec::new();
    let mut blocks: Vec<Block> = Vec::new();
    let mut section = Section::None;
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
        let boolean = || match value {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(at(format!("expected `true` or `false`, found `{value}`"))),
        };
        let misplaced = |what: &str| at(format!("`{key}` belongs to {what}"));
        match key {
            "Engine" => {
                section = Section::Engine;
                if !value.is_empty() {
                    name = value.to_string();
                }
            }
            "InputVariable" => {
                section = Section::Input;
                inputs.push(new_input(value));
            }
            "OutputVariable" => {
                section = Section::Output;
                outputs.push((new_output(value), line_no, false));
            }
            "RuleBlock" => {
                section = Section::Rules;
                let mut block = RuleBlock::new(value, Default::default(), Vec::new());
                (block.conjunction, block.disjunction, block.implication) = (None, None, None);
                blocks.push(Block {
                    block,
                    rules: Vec::new(),
                });
            }
            "description" => {
                // Variables and blocks may carry one too; fuzzyface keeps
                // the engine's only.
                if section == Section::Engine {
                    description = value.to_string();
                }
            }
            "enabled" => {
                let b = boolean()?;
                match section {
                    Section::Input => inputs.last_mut().expect("input").enabled = b,
                    Section::Output => outputs.last_mut().expect("output").0.enabled = b,
                    Section::Rules => blocks.last_mut().expect("block").block.enabled = b,
                    _ => return Err(misplaced("a variable or a rule block")),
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
                        (v.0.min, v.0.max) = (nums[0], nums[1]);
                        v.2 = true;
                    }
                    _ => return Err(misplaced("a variable")),
                }
            }
            "lock-range" => {
                let b = boolean()?;
                match section {
                    Section::Output => outputs.last_mut().expect("output").0.lock_range = b,
                    Section::Input => inputs.last_mut().expect("input").lock_range = b,
                    _ => return Err(misplaced("a variable")),
                }
            }
            "lock-previous" => {
                let b = boolean()?;
                match section {
                    Section::Output => outputs.last_mut().expect("output").0.lock_previous = b,
                    _ => return Err(misplaced("an output variable")),
                }
            }
            "default" => {
                let v = number_at(value, vcol, line_no)?;
                match section {
                    Section::Output => outputs.last_mut().expect("output").0.default = v,
                    _ => return Err(misplaced("an output variable")),
                }
            }
            "defuzzifier" => {
                let d = if value == "none" || value.is_empty() {
                    return Err(at(
                        "an output needs a defuzzifier (such as Centroid or WeightedAverage)"
                            .into(),
                    ));
                } else {
                    parse_defuzzifier(value).map_err(at)?
                };
                match section {
                    Section::Output => outputs.last_mut().expect("output").0.defuzzifier = d,
                    _ => return Err(misplaced("an output variable")),
                }
            }
            "aggregation" => {
                let a = snorm(value).map_err(at)?;
                match section {
                    Section::Output => outputs.last_mut().expect("output").0.aggregation = a,
                    _ => return Err(misplaced("an output variable")),
                }
            }
            "term" => {
                let t = parse_term(value, vcol, line_no)?;
                match section {
                    Section::Input => inputs.last_mut().expect("input").terms.push(t),
                    Section::Output => outputs.last_mut().expect("output").0.terms.push(t),
                    _ => return Err(misplaced("a variable")),
                }
            }
            "conjunction" | "disjunction" | "implication" | "activation" => {
                if section != Section::Rules {
                    return Err(misplaced("a RuleBlock"));
                }
                let b = &mut blocks.last_mut().expect("block").block;
                match key {
                    "conjunction" => b.conjunction = tnorm(key, value).map_err(at)?,
                    "implication" => b.implication = tnorm(key, value).map_err(at)?,
                    "disjunction" => b.disjunction = snorm(value).map_err(at)?,
                    _ => b.activation = activation(value).map_err(at)?,
                }
            }
            "rule" => {
                if section != Section::Rules {
                    return Err(misplaced("a RuleBlock"));
                }
                blocks
                    .last_mut()
                    .expect("block")
                    .rules
                    .push((line_no, vcol, value));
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
    if let Some((o, line, _)) = outputs.iter().find(|o| !o.2) {
        return Err(ParseError::new(
            *line,
            1,
            format!("output `{}` has no `range: min max`", o.name),
        ));
    }
    if outputs.is_empty() {
        return Err(ParseError::new(
            0,
            0,
            "no `OutputVariable:`; an FLL engine has at least one output (is this an FLL file?)"
                .into(),
        ));
    }
    let mut outputs: Vec<OutputVariable> = outputs.into_iter().map(|o| o.0).collect();
    if text.lines().any(|l| l.trim() == EXACT_MARKER) {
        let sampled = Defuzzifier::Centroid(Integration::Sampled(crate::DEFAULT_RESOLUTION));
        for o in &mut outputs {
            if o.defuzzifier == sampled {
                o.defuzzifier = Defuzzifier::Centroid(Integration::Exact);
            }
        }
    }
    let mut rule_blocks = Vec::with_capacity(blocks.len());
    for Block { mut block, rules } in blocks {
        for (line_no, col, text) in rules {
            let r = super::parse_rule(text, &inputs, &outputs)
                .map_err(|(c, m)| ParseError::new(line_no, col + c, m))?;
            block.rules.push(r);
        }
        rule_blocks.push(block);
    }
    let engine = Engine::with_blocks(name, inputs, outputs, rule_blocks)
        .map_err(|e| ParseError::new(0, 0, e.0))?;
    Ok(engine.with_description(description))
}

fn tnorm(key: &str, value: &str) -> Result<Option<TNorm>, String> {
    if value == "none" || value.is_empty() {
        return Ok(None);
    }
    TNorm::from_fll_name(value).map(Some).ok_or_else(|| {
        format!(
            "unknown {key} `{value}`; expected none or one of: {}",
            crate::tnorm_names()
        )
    })
}

fn snorm(value: &str) -> Result<Option<SNorm>, String> {
    if value == "none" || value.is_empty() {
        return Ok(None);
    }
    SNorm::from_fll_name(value).map(Some).ok_or_else(|| {
        format!(
            "unknown s-norm `{value}`; expected none or one of: {}",
            crate::snorm_names()
        )
    })
}

fn activation(value: &str) -> Result<Activation, String> {
    let w: Vec<&str> = value.split_whitespace().collect();
    let count = |s: &str| {
        s.parse::<usize>()
            .map_err(|_| format!("expected a number of rules, found `{s}`"))
    };
    let threshold = |s: &str| {
        s.parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .ok_or_else(|| format!("expected a threshold, found `{s}`"))
    };
    let a = match w.as_slice() {
        [] | ["none"] | ["General"] => Activation::General,
        ["Proportional"] => Activation::Proportional,
        [kind @ ("First" | "Last"), rest @ ..] if rest.len() <= 2 => {
            let rules = rest.first().map_or(Ok(1), |s| count(s))?;
            let threshold = rest.get(1).map_or(Ok(0.0), |s| threshold(s))?;
            if *kind == "First" {
                Activation::First { rules, threshold }
            } else {
                Activation::Last { rules, threshold }
            }
        }
        [kind @ ("Highest" | "Lowest"), rest @ ..] if rest.len() <= 1 => {
            let rules = rest.first().map_or(Ok(1), |s| count(s))?;
            if *kind == "Highest" {
                Activation::Highest { rules }
            } else {
                Activation::Lowest { rules }
            }
        }
        ["Threshold"] => Activation::Threshold {
            comparator: Comparator::GreaterThan,
            threshold: 0.0,
        },
        ["Threshold", c, t] => Activation::Threshold {
            comparator: Comparator::from_symbol(c).ok_or_else(|| {
                format!("unknown comparator `{c}`; expected <, <=, ==, !=, >= or >")
            })?,
            threshold: threshold(t)?,
        },
        _ => {
            return Err(format!(
                "unknown activation `{value}`; expected General, First [rules threshold], Last [rules threshold], Highest [rules], Lowest [rules], Proportional or Threshold [comparator threshold]"
            ))
        }
    };
    Ok(a)
}
