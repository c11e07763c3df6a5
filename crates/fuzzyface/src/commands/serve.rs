//! `fuzzyface serve`: the live viewer and the HTTP + WebSocket API.

use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::params::flags::{system, DisplayArgs, SystemArgs};

#[derive(Args)]
pub struct ServeArgs {
    /// Address to bind; the default lets only this machine connect.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Port (0 picks a free one; the address is printed on start).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Also accept requests from pages at this origin (e.g.
    /// http://studio.local:8080), and its host name; repeatable. Pages on
    /// this machine (localhost, 127.0.0.1) are always accepted.
    #[arg(long, value_name = "ORIGIN", value_parser = crate::params::origin)]
    pub allow_origin: Vec<String>,
    /// Require this token on every /api and /ws request
    /// (`Authorization: Bearer TOKEN` or `?token=TOKEN`; the viewer passes
    /// on the `?token=` of its own address).
    #[arg(long, value_name = "TOKEN", value_parser = crate::params::token)]
    pub token: Option<String>,
    #[command(flatten)]
    pub system: SystemArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
    /// An emotion set file (TOML) declaring the emotions beyond the six
    /// that bodies, WebSocket messages and the viewer's sliders may name;
    /// default: the built-in one.
    #[arg(long = "emotions", value_name = "FILE")]
    pub emotion_set: Option<std::path::PathBuf>,
}

pub fn serve(args: &ServeArgs) -> Result<ExitCode> {
    if !crate::http::host::is_loopback(&args.host) {
        if args.allow_origin.is_empty() && args.token.is_none() {
            anyhow::bail!(
                "--host {}: other machines could reach the server, and with it any web page they open; pass --token TOKEN (and open http://HOST:PORT/?token=TOKEN) or --allow-origin http://HOST:PORT for the pages that may call it",
                args.host
            );
        }
        crate::errln!(
            "warning: --host {} lets other machines connect{}",
            args.host,
            if args.token.is_some() {
                "; they need the token"
            } else {
                "; anyone on the network can use the API (pass --token to require one)"
            }
        );
    }
    let system = system(&args.system)?;
    let display = args.display.load()?;
    let access = crate::http::guard::Access {
        allow_origins: args.allow_origin.clone(),
        token: args.token.clone(),
    };
    let emotions = crate::params::flags::emotion_set(args.emotion_set.as_deref())?;
    let mut state = crate::viewer::AppState::with(
        system,
        display,
        crate::http::guard::Limits::default(),
        access,
    );
    state.emotions = emotions;
    crate::viewer::serve(&args.host, args.port, state)?;
    Ok(ExitCode::SUCCESS)
}
