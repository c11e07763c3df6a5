//! `fuzzyface`: the command-line front end.

mod animate;
mod cli;
mod draw;
mod export;
mod figures;
mod serve;

fn main() -> std::process::ExitCode {
    cli::run()
}
