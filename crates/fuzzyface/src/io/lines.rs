//! Lines of input: read with a cap on their length (a 1 GB line is
//! skipped, not held), and a hint when a command that reads rows from
//! stdin is started at a terminal.

use std::io::{BufRead, IsTerminal};

/// The longest line read (1 MiB); a longer one is reported as a bad line
/// and skipped.
pub const MAX_LINE: usize = 1 << 20;

/// How [`read_line_capped`] found a line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Line {
    /// In `buf`, without its newline.
    Whole,
    /// Longer than the cap, with this many bytes: skipped to its end, `buf`
    /// holds only the start.
    TooLong(usize),
}

/// Reads one line of bytes into `buf` (cleared first), keeping at most
/// `cap` bytes; `None` at the end of the input.
pub fn read_line_capped(
    input: &mut impl BufRead,
    buf: &mut Vec<u8>,
    cap: usize,
) -> std::io::Result<Option<Line>> {
    buf.clear();
    let mut len = 0usize;
    loop {
        let chunk = input.fill_buf()?;
        if chunk.is_empty() {
            return Ok((len > 0).then_some(if len > cap {
                Line::TooLong(len)
            } else {
                Line::Whole
            }));
        }
        let (part, end) = match chunk.iter().position(|&b| b == b'\n') {
            Some(i) => (&chunk[..i], Some(i + 1)),
            None => (chunk, None),
        };
        len += part.len();
        let room = cap.saturating_sub(buf.len());
        buf.extend_from_slice(&part[..part.len().min(room)]);
        let used = end.unwrap_or(chunk.len());
        input.consume(used);
        if end.is_some() {
            return Ok(Some(if len > cap {
                Line::TooLong(len)
            } else {
                Line::Whole
            }));
        }
    }
}

/// When stdin is a terminal, a one-line hint on stderr: `command` reads
/// `what` from stdin, one per line, until Ctrl-D.
pub fn hint_if_terminal(command: &str, what: &str) {
    if std::io::stdin().is_terminal() {
        crate::errln!(
            "{command}: reading {what} from stdin, one per line; Ctrl-D ends (pipe a file in instead)"
        );
    }
}
