//! The ESV line reader that `fmcv --jsonl` and `stream --jsonl` share:
//! lines capped at [`MAX_LINE`] bytes ([`crate::io::lines`]), a byte-order
//! mark allowed before the first, blank lines skipped, and each line
//! checked as the HTTP API checks a request body.

use expression::{Conversation, Esv};

pub use crate::io::lines::{read_line_capped, Line, MAX_LINE};

/// One line of `--jsonl`: an ESV object, checked as the HTTP API checks
/// a request body ([`crate::params::input`]).
pub fn parse_line(line: &str, n: usize) -> Result<Esv, String> {
    let v = crate::params::json_line(line.as_bytes(), n).map_err(|e| e.to_string())?;
    crate::params::esv(&v).map_err(|e| e.to_string())
}

/// One line of `stream --jsonl`: an ESV object that may also say the
/// conversation's state (`"state": "idle"`, `"listening"` or
/// `"speaking"`), which the living face follows from that line on.
pub fn parse_stream_line(line: &str, n: usize) -> Result<(Esv, Option<Conversation>), String> {
    let mut v = crate::params::json_line(line.as_bytes(), n).map_err(|e| e.to_string())?;
    let state = state_member(v.as_object_mut().and_then(|m| m.remove("state")))?;
    Ok((crate::params::esv(&v).map_err(|e| e.to_string())?, state))
}

/// A line's `state` member, if it has one.
fn state_member(v: Option<serde_json::Value>) -> Result<Option<Conversation>, String> {
    match v {
        None => Ok(None),
        Some(serde_json::Value::String(s)) => {
            Conversation::parse(s.trim()).map(Some).ok_or_else(|| {
                format!(
                    "field `state`: unknown state `{}`; expected idle, listening or speaking",
                    crate::params::cut(&s)
                )
            })
        }
        Some(other) => Err(format!(
            "field `state`: expected \"idle\", \"listening\" or \"speaking\", found {}",
            crate::params::cut(&other.to_string())
        )),
    }
}

/// A line of `fmcv --jsonl` with a moment: `"time"` (seconds) and
/// optionally `"state"`, at which the living face is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moment {
    pub time: f64,
    pub state: Conversation,
}

/// One line of `fmcv --jsonl`: an ESV object that may carry a `"time"` in
/// seconds (and then a `"state"`), for the living face's motion.
pub fn parse_timed_line(line: &str, n: usize) -> Result<(Esv, Option<Moment>), String> {
    let mut v = crate::params::json_line(line.as_bytes(), n).map_err(|e| e.to_string())?;
    let map = v.as_object_mut();
    let (time, state) = match map {
        Some(m) => (m.remove("time"), m.remove("state")),
        None => (None, None),
    };
    let moment = match time {
        None if state.is_some() => {
            return Err("field `state`: a state needs a `time` (seconds) on its line".into())
        }
        None => None,
        Some(serde_json::Value::Number(t))
            if t.as_f64().is_some_and(|t| (0.0..=1e7).contains(&t)) =>
        {
            let state = state_member(state)?.unwrap_or_default();
            Some(Moment {
                time: t.as_f64().unwrap_or(0.0),
                state,
            })
        }
        Some(other) => {
            return Err(format!(
                "field `time`: expected seconds in [0, 10000000], found {}",
                crate::params::cut(&other.to_string())
            ))
        }
    };
    Ok((crate::params::esv(&v).map_err(|e| e.to_string())?, moment))
}

/// [`esv_line`] for `fmcv --jsonl`, whose lines may carry a moment
/// ([`parse_timed_line`]).
pub fn timed_line(
    read: Line,
    line: &[u8],
    n: usize,
) -> Option<Result<(Esv, Option<Moment>), String>> {
    checked_text(read, line, n).map(|t| t.and_then(|text| parse_timed_line(text, n)))
}

/// [`esv_line`] for `stream --jsonl`, whose lines may carry a `state`
/// ([`parse_stream_line`]).
pub fn stream_line(
    read: Line,
    line: &[u8],
    n: usize,
) -> Option<Result<(Esv, Option<Conversation>), String>> {
    checked_text(read, line, n).map(|t| t.and_then(|text| parse_stream_line(text, n)))
}

/// Line `n` of an ESV stream as [`read_line_capped`] read it: the ESV, the
/// error to report, or `None` for a blank line (a UTF-8 byte-order mark
/// before the first line is allowed).
pub fn esv_line(read: Line, line: &[u8], n: usize) -> Option<Result<Esv, String>> {
    checked_text(read, line, n).map(|t| t.and_then(|text| parse_line(text, n)))
}

/// The text of line `n`, trimmed; an error for a line too long or not
/// UTF-8; `None` for a blank line.
fn checked_text(read: Line, line: &[u8], n: usize) -> Option<Result<&str, String>> {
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
        (Line::Whole, Ok(text)) => Ok(text.trim()),
    })
}
