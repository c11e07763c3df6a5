//! `fuzzyface emotions`: the declared emotions (the six and an emotion
//! set's; see `expression::emotions`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Subcommand;

#[derive(Subcommand)]
pub enum EmotionsCommand {
    /// List every declared emotion: the six, then the set's, with the face
    /// regions each holds in a blend.
    List {
        /// An emotion set file (TOML); default: the built-in one.
        #[arg(long = "emotions", value_name = "FILE")]
        emotion_set: Option<PathBuf>,
        /// One JSON array instead of a table.
        #[arg(long)]
        json: bool,
    },
}

pub fn emotions(cmd: EmotionsCommand) -> Result<ExitCode> {
    let EmotionsCommand::List { emotion_set, json } = cmd;
    let set = crate::params::flags::emotion_set(emotion_set.as_deref())?;
    let rows = crate::wire::emotions::declared_list(&set);
    if json {
        crate::outln!("{}", crate::wire::text(&rows))?;
        return Ok(ExitCode::SUCCESS);
    }
    crate::outln!("{:<15} {:<9} holds in a blend", "emotion", "kind")?;
    for r in rows {
        let kind = if r.basic { "basic" } else { "declared" };
        let side = r
            .side
            .map_or(String::new(), |s| format!(" ({s} side only)"));
        crate::outln!("{:<15} {:<9} {}{side}", r.name, kind, r.holds.join(", "))?;
    }
    Ok(ExitCode::SUCCESS)
}
