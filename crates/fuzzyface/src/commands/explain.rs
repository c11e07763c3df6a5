//! `fuzzyface explain`: why an ESV gives its FMCV, rule by rule.

use std::fmt::Write as _;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use expression::Muscle;

use crate::params::flags::{system, DisplayArgs, EmotionFlags, SystemArgs};
use crate::wire::{explained_muscles, ExplanationJson};

#[derive(Args)]
pub struct ExplainArgs {
    #[command(flatten)]
    pub emotions: EmotionFlags,
    #[command(flatten)]
    pub system: SystemArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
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
    /// Also draw the explanation (SVG or PNG, by the extension): each collection's intensity sets
    /// with the inputs marked, and per muscle the activated and aggregated
    /// contraction sets with the centroid marked.
    #[arg(long, value_name = "FILE.svg|FILE.png", value_parser = crate::params::plot_file)]
    pub plot: Option<crate::params::PlotFile>,
}

/// The table a person reads: the selection, then per muscle its value, the
/// collections behind it and each one's fired rules and centroid.
pub fn explanation_text(j: &ExplanationJson) -> String {
    let mut s = String::new();
    fn list<S: AsRef<str>>(v: &[(S, f64)]) -> String {
        v.iter()
            .map(|(e, x)| format!("{} {x:.3}", e.as_ref()))
            .collect::<Vec<_>>()
            .join(", ")
    }
    if let (Some(felt), Some(displayed)) = (&j.felt, &j.displayed) {
        let present = |e: &expression::Esv| {
            expression::Emotion::ALL
                .iter()
                .filter(|m| e.get(**m) > 0.0)
                .map(|m| (m.id(), e.get(*m)))
                .collect::<Vec<_>>()
        };
        let _ = writeln!(s, "felt      {}", list(&present(&felt.0)));
        let _ = writeln!(
            s,
            "displayed {} (explained below)",
            list(&present(&displayed.0))
        );
    }
    if let Some(st) = &j.style {
        let changes = |v: &[(&str, f64, f64)]| {
            if v.is_empty() {
                return "none".to_string();
            }
            v.iter()
                .map(|(n, a, b)| format!("{n} {a:.3} -> {b:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(s, "style     {}", st.name);
        let _ = writeln!(s, "  before the rules: {}", changes(&st.emotions));
        let _ = writeln!(s, "  after the rules:  {}", changes(&st.muscles));
    }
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
    let rules = args.display.load()?;
    let declared = args.emotions.declared_felt()?;
    let felt = match &declared {
        Some((_, f)) => f.esv,
        None => args.emotions.esv()?,
    };
    // With display rules, what is explained is the displayed ESV.
    let esv = rules.as_ref().map_or(felt, |r| r.apply(&felt));
    if let Some((set, mut declared)) = declared {
        declared.esv = esv;
        if let Some(dx) = set.explain(&system, &declared) {
            if args.plot.is_some() {
                anyhow::bail!("--plot draws the six emotions' rule collections; with a declared emotion ({}) shown, leave it out", dx.shown.emotions.join(", "));
            }
            let muscles = explained_muscles(&args.muscle, &dx.shown.fmcv);
            let mut j = ExplanationJson::declared(&system, &set, &dx, &muscles, args.all);
            if rules.is_some() {
                j.felt = Some(crate::wire::EsvJson(felt));
                j.displayed = Some(crate::wire::EsvJson(esv));
            }
            return print(&j, args.json);
        }
    }
    let x = system.explain(&esv);
    let muscles = explained_muscles(&args.muscle, &x.fmcv);
    let mut j = ExplanationJson::new(&system, &x, &esv, &muscles, args.all);
    if rules.is_some() {
        j.felt = Some(crate::wire::EsvJson(felt));
        j.displayed = Some(crate::wire::EsvJson(esv));
    }
    if let Some(plot) = &args.plot {
        let bytes = plot
            .format
            .encode(&crate::plot::explain::panels(&system, &x, &muscles))?;
        crate::io::write_bytes(&plot.path, &bytes)?;
    }
    print(&j, args.json)
}

fn print(j: &ExplanationJson, json: bool) -> Result<ExitCode> {
    if json {
        crate::outln!("{}", crate::wire::text(j))?;
    } else {
        crate::io::stdout::print(&explanation_text(j))?;
    }
    Ok(ExitCode::SUCCESS)
}
