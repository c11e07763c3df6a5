//! Engine validation: every error names the variable, term, block or rule
//! at fault and says what would be valid.

use super::{bad_reference, Engine};
use crate::defuzz::Weighted;
use crate::rule::{Activation, Hedge};
use crate::term::Shape;
use crate::{Defuzzifier, EngineError, Integration};

impl Engine {
    pub(super) fn validate(&self) -> Result<(), EngineError> {
        let err = |m: String| Err(EngineError(m));
        if !crate::term::is_identifier(&self.name) {
            return err(format!("engine name `{}` is not an identifier", self.name));
        }
        let mut names = std::collections::HashSet::new();
        for (kind, name, min, max, terms) in self
            .inputs
            .iter()
            .map(|v| ("input", &v.name, v.min, v.max, &v.terms))
            .chain(self.outputs.iter().map(|v| {
                // A weighted output's range only bounds `lock-range`.
                let kind = if v.defuzzifier.is_integral() {
                    "output"
                } else {
                    "weighted output"
                };
                (kind, &v.name, v.min, v.max, &v.terms)
            }))
        {
            if !crate::term::is_identifier(name) {
                return err(format!(
                    "{kind} variable name `{name}` is not an identifier"
                ));
            }
            if !names.insert(name.as_str()) {
                return err(format!("variable `{name}` is defined twice"));
            }
            // An input's range only bounds `lock-range`, so it may be
            // infinite (fuzzylite's default), as may a weighted output's;
            // an integrated output's must be finite.
            let kind = if kind == "weighted output" {
                if min.is_nan() || max.is_nan() || min > max {
                    return err(format!(
                        "output `{name}`: range {min} {max} needs min <= max"
                    ));
                }
                "output"
            } else if kind == "input" {
                if min.is_nan() || max.is_nan() || min >= max {
                    return err(format!("input `{name}`: range {min} {max} needs min < max"));
                }
                kind
            } else {
                if !(min.is_finite() && max.is_finite() && min < max) {
                    return err(format!(
                        "{kind} `{name}`: range {min} {max} must be finite with min < max"
                    ));
                }
                kind
            };
            // Term names may repeat, as in fuzzylite (MATLAB exports do);
            // a rule's text names the last term of that name.
            for t in terms.iter() {
                t.validate()
                    .or_else(|m| err(format!("{kind} `{name}`: {m}")))?;
                if let Shape::Linear { coefficients } = &t.shape {
                    let n = self.inputs.len();
                    if coefficients.len() != n && coefficients.len() != n + 1 {
                        return err(format!(
                            "{kind} `{name}`: Linear term `{}` has {} coefficients; it needs one per input variable ({n}), plus an optional constant",
                            t.name,
                            coefficients.len()
                        ));
                    }
                }
            }
        }
        for o in &self.outputs {
            self.validate_output(o)?;
        }
        for (bi, b) in self.blocks.iter().enumerate() {
            let block = if b.name.is_empty() {
                format!("rule block {}", bi + 1)
            } else {
                format!("rule block `{}`", b.name)
            };
            match b.activation {
                Activation::First { threshold, .. } | Activation::Last { threshold, .. }
                    if !threshold.is_finite() =>
                {
                    return err(format!("{block}: activation threshold must be a number"));
                }
                Activation::Threshold { threshold, .. } if !threshold.is_finite() => {
                    return err(format!("{block}: activation threshold must be a number"));
                }
                _ => {}
            }
            for (i, r) in b.rules.iter().enumerate() {
                let at = format!("{block}, rule {}", i + 1);
                if let Some(m) = bad_reference(self, &r.antecedent) {
                    return err(format!("{at}: {m}"));
                }
                let (and, or) = r.antecedent.uses();
                if and && b.conjunction.is_none() {
                    return err(format!(
                        "{at} uses `and`, but the block's conjunction is none; give it one (such as Minimum)"
                    ));
                }
                if or && b.disjunction.is_none() {
                    return err(format!(
                        "{at} uses `or`, but the block's disjunction is none; give it one (such as Maximum)"
                    ));
                }
                if r.consequents.is_empty() {
                    return err(format!("{at}: no consequent"));
                }
                for c in &r.consequents {
                    let Some(o) = self.outputs.get(c.output) else {
                        return err(format!(
                            "{at}: consequent refers to output {}, which does not exist",
                            c.output
                        ));
                    };
                    if c.term >= o.terms.len() {
                        return err(format!(
                            "{at}: consequent refers to output `{}` term {}, which does not exist",
                            o.name, c.term
                        ));
                    }
                    if c.hedges.contains(&Hedge::Any) {
                        return err(format!("{at}: the hedge `any` cannot conclude a rule"));
                    }
                    if o.defuzzifier.is_integral() && b.implication.is_none() {
                        return err(format!(
                            "{at} concludes `{}`, whose {} needs an implication, but the block's implication is none",
                            o.name,
                            defuzzifier_name(o.defuzzifier)
                        ));
                    }
                }
                if !(0.0..=1.0).contains(&r.weight) {
                    return err(format!("{at}: weight {} must be in [0, 1]", r.weight));
                }
            }
        }
        Ok(())
    }

    fn validate_output(&self, o: &crate::OutputVariable) -> Result<(), EngineError> {
        let err = |m: String| Err(EngineError(m));
        if o.default.is_infinite() {
            return err(format!(
                "output `{}`: default must be finite or nan",
                o.name
            ));
        }
        // Only the exact centroid and the weighted ones have no resolution.
        if o.defuzzifier.resolution() == 0
            && o.defuzzifier.is_integral()
            && o.defuzzifier != Defuzzifier::Centroid(Integration::Exact)
        {
            return err(format!(
                "output `{}`: resolution must be at least 1",
                o.name
            ));
        }
        let index = self.output_index(&o.name).unwrap_or(usize::MAX);
        let concluded: Vec<&crate::Term> = concluded_terms(self, index)
            .into_iter()
            .map(|t| &o.terms[t])
            .collect();
        if o.defuzzifier.is_integral() && o.aggregation.is_none() && !concluded.is_empty() {
            return err(format!(
                "output `{}`: {} needs an aggregation to combine the activated terms, but it is none; give it one (such as Maximum)",
                o.name,
                defuzzifier_name(o.defuzzifier)
            ));
        }
        if let Defuzzifier::WeightedAverage(w) | Defuzzifier::WeightedSum(w) = o.defuzzifier {
            if w == Weighted::Tsukamoto {
                if let Some(t) = concluded.iter().find(|t| !t.shape.is_monotonic()) {
                    return err(format!(
                        "output `{}`: Tsukamoto needs monotonic terms (Arc, Concave, Ramp, Sigmoid, SShape, ZShape), but `{}` is a {}",
                        o.name,
                        t.name,
                        t.shape.kind()
                    ));
                }
            }
            if w == Weighted::Automatic {
                let kinds: std::collections::BTreeSet<&str> =
                    concluded.iter().map(|t| weighted_kind(&t.shape)).collect();
                if kinds.len() > 1 {
                    return err(format!(
                        "output `{}`: cannot infer the weighted defuzzifier's type from terms that mix {}; name it (TakagiSugeno or Tsukamoto)",
                        o.name,
                        kinds.into_iter().collect::<Vec<_>>().join(" and ")
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The indices of output `o`'s terms that some rule concludes.
pub(super) fn concluded_terms(engine: &Engine, o: usize) -> Vec<usize> {
    let mut out: Vec<usize> = engine
        .blocks
        .iter()
        .flat_map(|b| &b.rules)
        .flat_map(|r| &r.consequents)
        .filter(|c| c.output == o)
        .map(|c| c.term)
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// How an automatic weighted defuzzifier reads a term.
pub(super) fn weighted_kind(s: &Shape) -> &'static str {
    match s {
        Shape::Constant { .. } | Shape::Linear { .. } | Shape::Function(_) => "TakagiSugeno",
        s if s.is_monotonic() => "Tsukamoto",
        _ => "Automatic",
    }
}

fn defuzzifier_name(d: Defuzzifier) -> &'static str {
    match d {
        Defuzzifier::Centroid(_) => "Centroid",
        Defuzzifier::Bisector(_) => "Bisector",
        Defuzzifier::MeanOfMaximum(_) => "MeanOfMaximum",
        Defuzzifier::SmallestOfMaximum(_) => "SmallestOfMaximum",
        Defuzzifier::LargestOfMaximum(_) => "LargestOfMaximum",
        Defuzzifier::WeightedAverage(_) => "WeightedAverage",
        Defuzzifier::WeightedSum(_) => "WeightedSum",
    }
}
