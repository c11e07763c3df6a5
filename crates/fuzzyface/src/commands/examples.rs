//! `fuzzyface examples`: writes the example files the help texts and the
//! manual use (a timeline, display rules, a viseme track, an FLL engine), so an installed
//! binary has them too.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::data::EXAMPLES;

#[derive(Args)]
pub struct ExamplesArgs {
    /// Directory to write them into (created if missing).
    #[arg(long, default_value = "examples")]
    pub out: PathBuf,
    /// Overwrite files that exist.
    #[arg(long)]
    pub force: bool,
}

pub fn examples(args: &ExamplesArgs) -> Result<ExitCode> {
    let written = crate::io::write_files(&args.out, &EXAMPLES, args.force)?;
    crate::io::stdout::print(&written)?;
    Ok(ExitCode::SUCCESS)
}
