//! Standard output for the commands: a closed pipe (`fuzzyface demo | head
//! -1`) ends the command quietly with status 0 and the work already done
//! kept, as grep and ripgrep do; any other write error (a full disk) is an
//! error with a message. Commands print through [`outln!`](crate::outln)
//! and [`print()`] instead of `println!`, which panics on a closed pipe;
//! messages go to standard error through [`errln!`](crate::errln), which
//! never panics.

use std::io::Write;

/// The reader of stdout went away: not a failure of the command.
#[derive(Debug, thiserror::Error)]
#[error("stdout was closed by its reader")]
pub struct Closed;

/// An error writing stdout: [`Closed`] for a broken pipe.
pub fn error(e: std::io::Error) -> anyhow::Error {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Closed.into()
    } else {
        anyhow::Error::new(e).context("cannot write to stdout")
    }
}

/// Writes `text` to stdout and flushes it.
pub fn print(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(error)
}

/// `println!` that returns an error instead of panicking (see
/// [`crate::io::stdout`]).
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::io::stdout::print(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that never panics: a message to standard error, dropped
/// when standard error is closed or full (a command's outcome is its exit
/// status and its standard output; a message that cannot be shown must not
/// stop it, nor panic a thread another waits for).
#[macro_export]
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}
