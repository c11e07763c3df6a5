//! `fuzzyface bml`: Behavior Markup Language blocks (BML 1.0).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand};
use expression::bml::Block;

#[derive(Subcommand)]
pub enum BmlCommand {
    /// Print every behaviour's sync points as solved: seconds from the
    /// block's start (a table, or JSON with --json); skipped elements are
    /// warnings on stderr.
    Schedule(ScheduleArgs),
}

#[derive(Args)]
pub struct ScheduleArgs {
    /// The BML block (XML).
    #[arg(value_name = "FILE.xml")]
    pub file: PathBuf,
    /// One JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn bml(cmd: &BmlCommand) -> Result<ExitCode> {
    match cmd {
        BmlCommand::Schedule(args) => schedule(args),
    }
}

fn schedule(args: &ScheduleArgs) -> Result<ExitCode> {
    let text = crate::io::read::read_text_capped(
        &args.file,
        expression::bml::MAX_BLOCK_BYTES as u64,
        "a BML block",
    )?;
    let name = args.file.display().to_string();
    let block = Block::parse(&text, &name).map_err(|e| anyhow::anyhow!("{e}"))?;
    let s = block.schedule().map_err(|e| anyhow::anyhow!("{e}"))?;
    let warnings: Vec<String> = block
        .warnings
        .iter()
        .map(|w| format!("{name}:{}:{}: {}", w.line, w.column, w.message))
        .collect();
    for w in &warnings {
        crate::errln!("warning: {w}");
    }
    if args.json {
        let body = crate::wire::bml::ScheduleJson::of(&s, block.composition.id(), &warnings);
        crate::outln!("{}", crate::wire::text(&body))?;
        return Ok(ExitCode::SUCCESS);
    }
    let mut out = format!(
        "block {} ({}): {} behaviour(s), ends at {:.3} s\n",
        s.block,
        block.composition.id(),
        s.behaviours.len(),
        s.end
    );
    let width = s.behaviours.iter().map(|b| b.id.len()).max().unwrap_or(0);
    let kind = s
        .behaviours
        .iter()
        .map(|b| b.element.len())
        .max()
        .unwrap_or(0);
    for b in &s.behaviours {
        let points: Vec<String> = b
            .points
            .iter()
            .map(|(p, t)| format!("{p} {t:.3}"))
            .collect();
        out.push_str(&format!(
            "  {:width$}  {:kind$}  {}\n",
            b.id,
            b.element,
            points.join("  ")
        ));
    }
    crate::io::stdout::print(&out)?;
    Ok(ExitCode::SUCCESS)
}
