//! `fuzzyface`: the command-line front end.

fn main() -> std::process::ExitCode {
    fuzzyface::cli::run()
}
