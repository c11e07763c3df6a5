//! `fuzzyface rules`: export the rule base (FLL, FCL, tables), check a
//! rule directory, or copy the embedded one.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Subcommand, ValueEnum};
use expression::{Config, RuleBase};
use fuzzy::Defuzzifier;

use crate::params::flags::{system_from, EXACT};

#[derive(Subcommand)]
pub enum RulesCommand {
    /// Write every rule collection as fuzzylite FLL or IEC 61131-7 FCL.
    Export {
        #[arg(long, value_enum)]
        format: RulesFormat,
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Rule directory (`.table` or `.fll` files) instead of the embedded one.
        #[arg(long, value_name = "DIR")]
        rules: Option<PathBuf>,
        /// Default: exact, or what the FLL files say.
        #[arg(long, value_parser = crate::params::defuzz)]
        defuzz: Option<Defuzzifier>,
    },
    /// Validate a rule directory; report every problem as file:line:column.
    Check {
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
    /// Draw the membership functions of the rule base: one file per
    /// distinct variable (with the embedded tables, intensity.svg and
    /// contraction.svg).
    Plot {
        /// Output directory (created if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// File format.
        #[arg(long, value_enum, default_value = "svg")]
        format: crate::plot::Format,
        /// Rule directory (`.table` or `.fll` files) instead of the embedded one.
        #[arg(long, value_name = "DIR")]
        rules: Option<PathBuf>,
    },
    /// Copy the embedded rule tables into DIR, to edit and use with --rules.
    Init {
        #[arg(value_name = "DIR")]
        dir: PathBuf,
        /// Overwrite files that exist.
        #[arg(long)]
        force: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
pub enum RulesFormat {
    Fll,
    Fcl,
}

pub fn rules(cmd: RulesCommand) -> Result<ExitCode> {
    match cmd {
        RulesCommand::Export {
            format,
            out,
            rules,
            defuzz,
        } => {
            let system = system_from(
                rules.as_deref(),
                defuzz,
                Config {
                    defuzzifier: defuzz.unwrap_or(EXACT),
                    ..Config::default()
                },
            )?;
            std::fs::create_dir_all(&out)
                .with_context(|| format!("cannot create the directory {}", out.display()))?;
            // Every file first, then the list: a closed stdout cannot cut
            // the export short.
            let mut written = String::new();
            for kind in expression::TableKind::all() {
                let engine = system.engine(kind);
                let (ext, text) = match format {
                    RulesFormat::Fll => ("fll", fuzzy::to_fll(engine)),
                    RulesFormat::Fcl => ("fcl", fuzzy::to_fcl(engine)?),
                };
                let path = out.join(format!("{}.{ext}", kind.stem()));
                crate::io::write_bytes(&path, text.as_bytes())?;
                written.push_str(&format!("{}\n", path.display()));
            }
            crate::io::stdout::print(&written)?;
            Ok(ExitCode::SUCCESS)
        }
        RulesCommand::Check { dir } => {
            // A directory that is not there is a bad argument (status 2),
            // not a rule base with problems (1).
            if !dir.is_dir() {
                anyhow::bail!(
                    "{}: no such directory; `rules check` takes a rule directory (`fuzzyface rules init DIR` writes one)",
                    dir.display()
                );
            }
            let checked = if expression::is_fll_dir(&dir) {
                expression::load_fll_dir(&dir).map(|e| {
                    for w in expression::nan_defaults(&e) {
                        crate::errln!("warning: {}/{w}", dir.display());
                    }
                    format!("{} FLL collections", e.len())
                })
            } else {
                RuleBase::from_dir(&dir)
                    .map(|rb| format!("sets.txt and {} tables", rb.tables().len()))
            };
            match checked {
                Ok(what) => {
                    crate::outln!("{}: ok ({what})", dir.display())?;
                    Ok(ExitCode::SUCCESS)
                }
                Err(errors) => {
                    for e in &errors.0 {
                        crate::outln!("{e}")?;
                    }
                    crate::errln!("error: {} problem(s) in {}", errors.0.len(), dir.display());
                    Ok(ExitCode::FAILURE)
                }
            }
        }
        RulesCommand::Plot { out, rules, format } => {
            let system = system_from(rules.as_deref(), None, Config::default())?;
            let files = crate::plot::sets::set_plots(&system)
                .into_iter()
                .map(|(name, panel)| {
                    let bytes = format.encode(&[panel])?;
                    Ok((format!("{name}.{}", format.extension()), bytes))
                })
                .collect::<Result<Vec<_>>>()?;
            let written = crate::io::write_files(
                &out,
                &files
                    .iter()
                    .map(|(n, b)| (n.as_str(), b.as_slice()))
                    .collect::<Vec<_>>(),
                true,
            )?;
            crate::io::stdout::print(&written)?;
            Ok(ExitCode::SUCCESS)
        }
        RulesCommand::Init { dir, force } => {
            crate::io::write_files(&dir, expression::EMBEDDED, force)?;
            crate::outln!(
                "wrote sets.txt and {} tables to {}",
                expression::EMBEDDED.len() - 1,
                dir.display()
            )?;
            Ok(ExitCode::SUCCESS)
        }
    }
}
