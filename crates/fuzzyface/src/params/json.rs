//! JSON text as the API and the streams read it: syntax errors located by
//! line and column (a stream's own line number for a stream), and objects
//! whose keys must be unique.

use serde_json::Value;

use super::{whole, FieldError};

/// A syntax error at `line` (serde's own, or the stream's) and the
/// column serde found.
fn malformed(e: &serde_json::Error, line: usize) -> FieldError {
    let msg = e.to_string();
    let msg = msg
        .rsplit_once(" at line ")
        .map_or(msg.as_str(), |(m, _)| m);
    whole(format!(
        "malformed JSON at line {line} column {}: {msg}",
        e.column()
    ))
}

/// Parses line `n` of a stream as JSON, locating a syntax error by that
/// line and the column in it.
pub fn json_line(text: &[u8], n: usize) -> Result<Value, FieldError> {
    serde_json::from_slice(text).map_err(|e| malformed(&e, n))
}

/// Parses JSON text, locating a syntax error by line and column.
pub fn json(text: &[u8]) -> Result<Value, FieldError> {
    serde_json::from_slice(text).map_err(|e| malformed(&e, e.line()))
}

/// Parses a JSON object whose keys must each be given once; `expected`
/// says what object, for a body that is valid JSON but no object.
pub fn json_object(
    text: &[u8],
    expected: &str,
) -> Result<serde_json::Map<String, Value>, FieldError> {
    // Syntax first, located as `json` locates it; then the object's keys.
    if !json(text)?.is_object() {
        return Err(whole(format!("expected {expected}")));
    }
    let unique: crate::wire::UniqueObject = serde_json::from_slice(text).map_err(|e| {
        let msg = e.to_string();
        whole(
            msg.rsplit_once(" at line ")
                .map_or(msg.clone(), |(m, _)| m.to_string()),
        )
    })?;
    Ok(unique.0)
}
