//! `fuzzyface explain`: why an ESV gives its FMCV, rule by rule.

use std::fmt::Write as _;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use expression::{Explained, Fmcv, Muscle, Selection, System};

use crate::commands::*;
use crate::wire::{
    CollectionJson, ContributionJson, ExplanationJson, FiredRuleJson, FmcvJson,
    MuscleExplanationJson,
};

#[derive(Args)]
pub struct ExplainArgs {
    #[command(flatten)]
    pub emotions: EmotionFlags,
    #[command(flatten)]
    pub system: SystemArgs,
    /// Explain this muscle (id, table column or jaw); repeatable. Default:
    /// every muscle that is not at rest.
    #[arg(long, value_name = "ID", value_parser = crate::params::muscle)]
    pub muscle: Vec<Muscle>,
    /// List also the rules that did not fire.
    #[arg(long)]
    pub all: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The explanation of `x` for `muscles` as JSON.
pub fn explanation_json(
    system: &System,
    x: &Explained,
    esv: &expression::Esv,
    muscles: &[Muscle],
    all: bool,
) -> ExplanationJson {
    let config = system.config();
    let muscle_json = |m: Muscle| {
        let k = m.index();
        let contributions = x
            .parts
            .iter()
            .map(|p| {
                let engine = system.engine(p.kind);
                let out = &p.engine.outputs[k];
                let terms = &engine.outputs()[k].terms;
                let rules = engine
                    .rules()
                    .iter()
                    .zip(&p.engine.rules)
                    .enumerate()
                    .filter_map(|(r, (rule, fired))| {
                        let &(_, t) = rule.consequents.iter().find(|c| c.0 == k)?;
                        (all || fired.activation > 0.0).then(|| FiredRuleJson {
                            rule: r + 1,
                            text: engine.rule_text(rule),
                            when: fired
                                .propositions
                                .iter()
                                .map(|q| {
                                    let v = &engine.inputs()[q.input];
                                    let not = if q.negated { "not " } else { "" };
                                    (
                                        v.name.clone(),
                                        format!("{not}{}", v.terms[q.term].name),
                                        q.degree,
                                    )
                                })
                                .collect(),
                            activation: fired.activation,
                            then: terms[t].name.clone(),
                        })
                    })
                    .collect();
                ContributionJson {
                    collection: p.kind.stem(),
                    weight: p.weight,
                    rules,
                    activated: terms
                        .iter()
                        .zip(&out.term_activations)
                        .filter(|(_, &a)| a > 0.0)
                        .map(|(t, &a)| (t.name.clone(), a))
                        .collect(),
                    aggregated: out.aggregated.clone().unwrap_or_default(),
                    centroid: p.value(k),
                }
            })
            .collect();
        MuscleExplanationJson {
            muscle: m.id(),
            column: m.column(),
            value: x.fmcv.get(m),
            contributions,
        }
    };
    ExplanationJson {
        mode: x.mode.name(),
        emotions: x.mode.emotions().iter().map(|e| e.id()).collect(),
        selection: match config.selection {
            Selection::StrictPaper => "strict-paper",
            Selection::Smooth { .. } => "smooth",
        },
        threshold: config.threshold,
        above: x.above.iter().map(|e| (e.id(), esv.get(*e))).collect(),
        collections: x
            .parts
            .iter()
            .map(|p| CollectionJson {
                collection: p.kind.stem(),
                weight: p.weight,
                inputs: p
                    .kind
                    .emotions()
                    .iter()
                    .zip(&p.inputs)
                    .map(|(e, &v)| (e.id(), v))
                    .collect(),
            })
            .collect(),
        fmcv: FmcvJson(x.fmcv),
        muscles: muscles.iter().map(|&m| muscle_json(m)).collect(),
    }
}

/// The muscles to explain: those asked for, or every one not at rest.
fn chosen(asked: &[Muscle], fmcv: &Fmcv) -> Vec<Muscle> {
    if asked.is_empty() {
        fmcv.iter()
            .filter(|(_, v)| *v != 0.0)
            .map(|(m, _)| m)
            .collect()
    } else {
        asked.to_vec()
    }
}

/// The table a person reads: the selection, then per muscle its value, the
/// collections behind it and each one's fired rules and centroid.
pub fn explanation_text(j: &ExplanationJson) -> String {
    let mut s = String::new();
    let list = |v: &[(&str, f64)]| {
        v.iter()
            .map(|(e, x)| format!("{e} {x:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(s, "mode      {} ({} selection)", j.mode, j.selection);
    let _ = writeln!(
        s,
        "above     {} (threshold {})",
        if j.above.is_empty() {
            "nothing".to_string()
        } else {
            list(&j.above)
        },
        j.threshold
    );
    for c in &j.collections {
        let _ = writeln!(
            s,
            "mixes     {:.3} x {} ({})",
            c.weight,
            c.collection,
            list(&c.inputs)
        );
    }
    if j.muscles.is_empty() {
        let _ = writeln!(s, "\nevery muscle is at rest");
    }
    for m in &j.muscles {
        let _ = writeln!(s, "\n{} {} = {:.4}", m.column, m.muscle, m.value);
        for c in &m.contributions {
            let _ = writeln!(
                s,
                "  {:.3} x {} centroid {:.4}",
                c.weight, c.collection, c.centroid
            );
            for r in &c.rules {
                let when: Vec<String> = r
                    .when
                    .iter()
                    .map(|(v, t, d)| format!("{v} is {t} ({d:.3})"))
                    .collect();
                let _ = writeln!(
                    s,
                    "    rule {:>2}: {} -> {:.3} {}",
                    r.rule,
                    when.join(" and "),
                    r.activation,
                    r.then
                );
            }
            let activated: Vec<String> = c
                .activated
                .iter()
                .map(|(t, a)| format!("{t} {a:.3}"))
                .collect();
            if activated.is_empty() {
                let _ = writeln!(s, "    no rule fired: at rest");
            } else {
                let _ = writeln!(
                    s,
                    "    aggregated: {} ({} breakpoints)",
                    activated.join(", "),
                    c.aggregated.len()
                );
            }
        }
    }
    s
}

pub fn explain(args: &ExplainArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let esv = args.emotions.esv()?;
    let x = system.explain(&esv);
    let muscles = chosen(&args.muscle, &x.fmcv);
    let j = explanation_json(&system, &x, &esv, &muscles, args.all);
    if args.json {
        crate::outln!(
            "{}",
            serde_json::to_string(&j).expect("the explanation serializes")
        )?;
    } else {
        crate::stdout::print(&explanation_text(&j))?;
    }
    Ok(ExitCode::SUCCESS)
}
