//! `fuzzyface fmcv`: the FMCV of one ESV (a table or JSON), or of a
//! stream of ESVs, one JSON object per line (`--jsonl`).

use std::fmt::Write as _;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::Args;
use expression::{Emotion, Esv, Expression};

use crate::params::flags::{system, DisplayArgs, EmotionFlags, SystemArgs};
use crate::wire::Outputs;

#[derive(Args)]
pub struct FmcvArgs {
    #[command(flatten)]
    pub emotions: EmotionFlags,
    #[command(flatten)]
    pub system: SystemArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
    /// What to report: the FMCV, FACS action units, ARKit blendshapes, or all.
    #[arg(long, value_enum, default_value = "fmcv")]
    pub output: Outputs,
    /// Print one JSON object instead of a table.
    #[arg(long, conflicts_with = "jsonl")]
    pub json: bool,
    /// Read one ESV JSON object per line from stdin, write one JSON result per line.
    #[arg(long)]
    pub jsonl: bool,
}

pub fn table(esv: &Esv, x: &Expression, sel: Outputs) -> String {
    let emotions: Vec<String> = x
        .mode
        .emotions()
        .iter()
        .map(|e| format!("{e} {:.3}", esv.get(*e)))
        .collect();
    table_of(x.mode.name(), &emotions, &x.fmcv, sel)
}

/// The table of a face: its mode, its emotions (with their intensities)
/// and the FMCV, AUs and ARKit weights `sel` asks for.
pub fn table_of(mode: &str, emotions: &[String], fmcv: &expression::Fmcv, sel: Outputs) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "mode      {mode}");
    let _ = writeln!(
        s,
        "emotions  {}",
        if emotions.is_empty() {
            "(none above the threshold)".to_string()
        } else {
            emotions.join(", ")
        }
    );
    let bar = |v: f64| "#".repeat((v * 20.0).round() as usize);
    if sel.fmcv() {
        let _ = writeln!(s, "\n{:<4} {:<30} {:<8} value", "no.", "muscle", "FACS");
        for (m, v) in fmcv.iter() {
            let _ = writeln!(
                s,
                "{:<4} {:<30} {:<8} {v:.4}  {}",
                m.column(),
                m.id(),
                m.action_units(),
                bar(v)
            );
        }
    }
    if sel.au() {
        let _ = writeln!(s, "\n{:<6} value", "AU");
        for (a, v) in expression::action_units(fmcv) {
            let _ = writeln!(s, "{a:<6} {v:.4}  {}", bar(v));
        }
    }
    if sel.arkit() {
        let _ = writeln!(
            s,
            "\n{:<20} value   (the other ARKit shapes are 0)",
            "ARKit"
        );
        for (a, v) in expression::arkit(fmcv) {
            if v > 0.0 {
                let _ = writeln!(s, "{a:<20} {v:.4}  {}", bar(v));
            }
        }
    }
    s
}

pub fn fmcv(args: &FmcvArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let rules = args.display.load()?;
    if args.jsonl {
        if args.emotions.any() {
            bail!("--jsonl reads the ESVs from stdin; drop the emotion flags");
        }
        return crate::stream::pipe::run(
            &system,
            rules.as_ref(),
            args.output,
            &args.emotions.set()?,
        );
    }
    if let Some((set, mut felt)) = args.emotions.declared_felt()? {
        if let Some(d) = &rules {
            felt.esv = d.apply(&felt.esv);
        }
        let shown = set.show(&system, &felt);
        if args.json {
            let j = crate::wire::emotions::ShownJson {
                shown: &shown,
                sel: args.output,
            };
            crate::outln!("{}", crate::wire::text(&j))?;
        } else {
            let names = set.names();
            let value = |n: &str| {
                let k = names.iter().position(|m| *m == n).expect("a declared name");
                if k < 6 {
                    felt.esv.values()[k]
                } else {
                    felt.extra[k - 6]
                }
            };
            let emotions: Vec<String> = shown
                .emotions
                .iter()
                .map(|n| format!("{n} {:.3}", value(n)))
                .collect();
            crate::io::stdout::print(&table_of(shown.mode, &emotions, &shown.fmcv, args.output))?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let felt = args.emotions.esv()?;
    let p = expression::Performer::new(&system)
        .with_display(rules.as_ref())
        .show(&felt);
    let (esv, x) = (p.displayed, p.expression);
    let shown = rules.as_ref().map(|_| (&felt, &esv));
    if args.json {
        let mut s = String::new();
        // An asymmetric style's two sides, and the ARKit shapes of each.
        let sided = p.sides.map(|sd| expression::arkit_sided(&p.fmcv, &sd));
        let mut l = crate::wire::Line::of(&x, shown, args.output);
        l.sides = p.sides.as_ref();
        l.retargeted.arkit = sided;
        s.push_str(&l.text());
        crate::outln!("{s}")?;
    } else {
        if rules.is_some() {
            let fmt = |e: &Esv| {
                Emotion::ALL
                    .iter()
                    .filter(|m| e.get(**m) > 0.0)
                    .map(|m| format!("{m} {:.3}", e.get(*m)))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            crate::outln!("felt      {}", fmt(&felt))?;
            crate::outln!("displayed {}", fmt(&esv))?;
        }
        crate::io::stdout::print(&table(&esv, &x, args.output))?;
    }
    Ok(ExitCode::SUCCESS)
}
