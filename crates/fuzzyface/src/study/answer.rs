//! An answer to an item, as `POST /api/study/answers` receives it: read
//! into its typed body ([`parse`]), then held against the study
//! ([`check`]). Every error is a 400 naming the field.

use serde_json::{Map, Value};

use super::store::Answer;
use super::Study;
use crate::http::ApiError;
use crate::wire::study::{AnswerBody, ANSWER_FIELDS};

/// Longest free-text comment, in characters.
pub const MAX_COMMENT: usize = 2000;

fn bad(message: impl Into<String>, field: &str) -> ApiError {
    ApiError::bad(message, Some(field))
}

fn text(m: &Map<String, Value>, name: &str) -> Result<String, ApiError> {
    match m.get(name) {
        Some(Value::String(s)) => Ok(s.clone()),
        Some(other) => Err(bad(
            format!("field `{name}`: expected a string, found {other}"),
            name,
        )),
        None => Err(bad(format!("field `{name}` is missing"), name)),
    }
}

/// A field that may be absent or null.
fn given<'a>(m: &'a Map<String, Value>, name: &str) -> Option<&'a Value> {
    m.get(name).filter(|v| !v.is_null())
}

/// The body's JSON, each field of its type.
pub fn parse(body: &[u8]) -> Result<AnswerBody, ApiError> {
    let m = crate::params::json_object(body, "a JSON object {\"session\", \"item\", \"answer\"}")?;
    if let Some(k) = m.keys().find(|k| !ANSWER_FIELDS.contains(&k.as_str())) {
        return Err(bad(
            format!("unknown field `{k}`; expected {}", ANSWER_FIELDS.join(", ")),
            k,
        ));
    }
    let rating = match given(&m, "rating") {
        None => None,
        Some(v) => match v.as_u64() {
            Some(r @ 1..=7) => Some(r as u8),
            _ => {
                return Err(bad(
                    format!("field `rating`: expected a whole number from 1 to 7, found {v}"),
                    "rating",
                ))
            }
        },
    };
    let comment = match given(&m, "comment") {
        None => None,
        Some(Value::String(s)) if s.chars().count() <= MAX_COMMENT => Some(s.clone()),
        Some(Value::String(_)) => {
            return Err(bad(
                format!("field `comment`: longer than {MAX_COMMENT} characters"),
                "comment",
            ))
        }
        Some(other) => {
            return Err(bad(
                format!("field `comment`: expected a string, found {other}"),
                "comment",
            ))
        }
    };
    let shown_ms = match given(&m, "shown_ms") {
        None => None,
        Some(v) => match v.as_f64() {
            Some(ms) if ms.is_finite() && (0.0..=86_400_000.0).contains(&ms) => Some(ms),
            _ => {
                return Err(bad(
                    format!(
                        "field `shown_ms`: expected the milliseconds the face was shown, 0 to 86400000, found {v}"
                    ),
                    "shown_ms",
                ))
            }
        },
    };
    Ok(AnswerBody {
        session: text(&m, "session")?,
        item: text(&m, "item")?,
        answer: text(&m, "answer")?,
        rating,
        comment,
        shown_ms,
    })
}

/// The answer to store, arriving at `answered_ms`: its item is one of
/// the study's, its answer one of the item's options, and it carries a
/// rating and a comment exactly where the study asks for them.
pub fn check(body: AnswerBody, study: &Study, answered_ms: i64) -> Result<Answer, ApiError> {
    let Some(item) = study.items.iter().find(|i| i.id == body.item) else {
        return Err(bad(
            format!("no item `{}` in this study", body.item),
            "item",
        ));
    };
    if !item.options.contains(&body.answer) {
        return Err(bad(
            format!(
                "`{}` is not an option of item `{}`; expected one of: {}",
                body.answer,
                item.id,
                item.options.join(", ")
            ),
            "answer",
        ));
    }
    match (body.rating, study.rating) {
        (Some(_), false) => {
            return Err(bad(
                "field `rating`: this study does not ask for a rating",
                "rating",
            ))
        }
        (None, true) => {
            return Err(bad(
                "field `rating` is missing: this study asks for an intensity rating from 1 to 7",
                "rating",
            ))
        }
        _ => {}
    }
    if body.comment.is_some() && !study.comment {
        return Err(bad(
            "field `comment`: this study does not take comments",
            "comment",
        ));
    }
    Ok(Answer {
        session: body.session,
        item: item.id.clone(),
        answer: body.answer,
        rating: body.rating,
        comment: body
            .comment
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty()),
        shown_ms: body.shown_ms.map(|d| answered_ms - d as i64),
        answered_ms,
    })
}
