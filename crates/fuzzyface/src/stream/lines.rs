//! The ESV line reader that `fmcv --jsonl` and `stream --jsonl` share:
//! lines capped at [`MAX_LINE`] bytes, a byte-order mark allowed before the
//! first, blank lines skipped, and each line checked as the HTTP API
//! checks a request body.

use std::io::BufRead;

use expression::Esv;

/// One line of `--jsonl`: an ESV object, checked as the HTTP API checks
/// a request body ([`crate::params::input`]).
pub fn parse_line(line: &str) -> Result<Esv, String> {
    let v = crate::params::json(line.as_bytes()).map_err(|e| e.to_string())?;
    crate::params::esv(&v).map_err(|e| e.to_string())
}

/// The longest `--jsonl` line read (1 MiB); a longer one is reported as a
/// bad line and skipped.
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

/// Line `n` of an ESV stream as [`read_line_capped`] read it: the ESV, the
/// error to report, or `None` for a blank line (a UTF-8 byte-order mark
/// before the first line is allowed).
pub fn esv_line(read: Line, line: &[u8], n: usize) -> Option<Result<Esv, String>> {
    let bytes = if n == 1 {
        line.strip_prefix(b"\xef\xbb\xbf").unwrap_or(line)
    } else {
        line
    };
    Some(match (read, std::str::from_utf8(bytes)) {
        (Line::TooLong(len), _) => Err(format!(
            "the line is {len} bytes, longer than {MAX_LINE}; an ESV line is a small JSON object"
        )),
        (Line::Whole, Err(e)) => Err(format!(
            "not UTF-8 (byte {} of the line); lines are UTF-8 JSON",
            e.valid_up_to() + 1
        )),
        (Line::Whole, Ok(text)) if text.trim().is_empty() => return None,
        (Line::Whole, Ok(text)) => parse_line(text.trim()),
    })
}
