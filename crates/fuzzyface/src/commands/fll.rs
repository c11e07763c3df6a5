//! `fuzzyface fll eval|bench FILE.fll`: the flags; the work is
//! [`crate::fll`]'s.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand};
use fuzzy::Defuzzifier;

use crate::params::{fll_defuzz, seconds, tolerance};

#[derive(Subcommand)]
pub enum FllCommand {
    /// Evaluate an FLL engine on the input rows read from stdin.
    Eval(FllEvalArgs),
    /// Time an FLL engine on random inputs within its input ranges.
    Bench(FllBenchArgs),
}

#[derive(Args)]
pub struct EngineArgs {
    /// The fuzzylite engine (FLL).
    #[arg(value_name = "FILE.fll")]
    pub file: PathBuf,
    /// Defuzzifier for every output, in FLL words (`Centroid 200`,
    /// `Bisector`, `WeightedAverage TakagiSugeno`) or `exact` (the exact
    /// centroid).
    #[arg(long, value_name = "DEFUZZIFIER", value_parser = fll_defuzz)]
    pub defuzz: Option<Defuzzifier>,
    /// Rule activations below this are not triggered: 0 (fuzzylite 8, the
    /// default) or e.g. 1e-6 (fuzzylite 6 and 7).
    #[arg(long, value_name = "T", default_value_t = 0.0, value_parser = tolerance)]
    pub tolerance: f64,
}

#[derive(Args)]
pub struct FllEvalArgs {
    #[command(flatten)]
    pub engine: EngineArgs,
}

#[derive(Args)]
pub struct FllBenchArgs {
    #[command(flatten)]
    pub engine: EngineArgs,
    /// Distinct random input rows (seeded), evaluated in turn.
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub rows: u32,
    /// Run for at least this long.
    #[arg(long, default_value_t = 1.0, value_parser = seconds)]
    pub seconds: f64,
}

pub fn fll(cmd: &FllCommand) -> Result<ExitCode> {
    match cmd {
        FllCommand::Eval(args) => {
            let e = &args.engine;
            crate::fll::eval(&crate::fll::load(&e.file, e.defuzz, e.tolerance)?)
        }
        FllCommand::Bench(args) => {
            let e = &args.engine;
            let engine = crate::fll::load(&e.file, e.defuzz, e.tolerance)?;
            crate::fll::bench(&engine, &e.file, args.rows, args.seconds)
        }
    }
}
