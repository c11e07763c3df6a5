//! JSON text as the API and the streams read it: syntax errors located by
//! line and column (a stream's own line number for a stream), and objects
//! whose keys must be unique.

use serde_json::Value;

use super::{whole, FieldError};

/// Parses line `n` of a stream as JSON, locating a syntax error by that
/// line and the column in it.
pub fn json_line(text: &[u8], n: usize) -> Result<Value, FieldError> {
    serde_json::from_slice(text).map_err(|e| {
        let msg = e.to_string();
        let msg = msg
            .rsplit_once(" at line ")
            .map_or(msg.as_str(), |(m, _)| m);
        whole(format!(
            "malformed JSON at line {n} column {}: {msg}",
            e.column()
        ))
    })
}

/// Parses a JSON object whose keys must be unique.
pub fn json_object(text: &[u8]) -> Result<serde_json::Map<String, Value>, FieldError> {
    let parsed: Result<crate::wire::UniqueObject, _> = serde_json::from_slice(text);
    match parsed {
        Ok(o) => Ok(o.0),
        Err(e) if e.is_data() => {
            // Valid JSON: a repeated key, or not an object at all.
            json(text)?;
            let msg = e.to_string();
            match msg.rsplit_once(" at line ") {
                Some((m, _)) if m.contains("given twice") => Err(whole(m.to_string())),
                _ => Err(whole("expected a JSON object".into())),
            }
        }
        Err(_) => json(text).and(Err(whole("expected a JSON object".into()))),
    }
}

/// Parses JSON text, locating a syntax error by line and column.
pub fn json(text: &[u8]) -> Result<Value, FieldError> {
    serde_json::from_slice(text).map_err(|e| {
        let msg = e.to_string();
        let msg = msg
            .rsplit_once(" at line ")
            .map_or(msg.as_str(), |(m, _)| m);
        whole(format!(
            "malformed JSON at line {} column {}: {msg}",
            e.line(),
            e.column()
        ))
    })
}
