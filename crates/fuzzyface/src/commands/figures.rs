//! `fuzzyface figures` (the default command): the paper's Figures 5-7,
//! and the sheet of the emotions beyond the six.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::params::flags::{system, SystemArgs};

#[derive(Args)]
pub struct FiguresArgs {
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR", default_value = "fuzzyface-out")]
    pub out: PathBuf,
    /// Size of each face in pixels.
    #[arg(long, default_value_t = 320, value_parser = crate::params::size, allow_negative_numbers = true)]
    pub size: u32,
    /// Anti-aliasing: samples per pixel along each axis (1-4).
    #[arg(long, default_value_t = 3, value_parser = crate::params::supersample, allow_negative_numbers = true)]
    pub supersample: u32,
    #[command(flatten)]
    pub system: SystemArgs,
}

pub fn figures(args: &FiguresArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let paths =
        crate::media::figures::write_figures(&system, &args.out, args.size, args.supersample)?;
    for p in paths {
        crate::outln!("{}", p.display())?;
    }
    // The emotions beyond the six, on their own sheet.
    let extended = args.out.join("emotions-extended.png");
    crate::media::emotions::extended_sheet(
        &system,
        &expression::EmotionSet::built_in(),
        args.size,
        args.supersample,
        &extended,
    )?;
    crate::outln!("{}", extended.display())?;
    Ok(ExitCode::SUCCESS)
}
