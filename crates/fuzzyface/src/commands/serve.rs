//! `fuzzyface serve`: the live viewer and the HTTP + WebSocket API.

use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::commands::*;

#[derive(Args)]
pub struct ServeArgs {
    /// Address to bind; the default lets only this machine connect.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Port (0 picks a free one; the address is printed on start).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    #[command(flatten)]
    pub system: SystemArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
}

pub fn serve(args: &ServeArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let display = args.display.load()?;
    crate::server::serve(
        &args.host,
        args.port,
        crate::server::AppState::new(system, display),
    )?;
    Ok(ExitCode::SUCCESS)
}
