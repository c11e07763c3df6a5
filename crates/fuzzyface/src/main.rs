//! `fuzzyface`: the command-line front end.

mod animate;
mod cli;
mod draw;
mod figures;

fn main() -> std::process::ExitCode {
    cli::run()
}
