//! JSON text as the API and the streams read it: syntax errors located by
//! line and column (a stream's own line number for a stream), and objects
//! whose keys must be unique.

use std::fmt;

use serde_json::Value;

use super::{cut, whole, FieldError};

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

/// A JSON object whose keys are each given once (`{"answer": "fear",
/// "answer": "anger"}` kept the last, silently).
pub struct UniqueObject(pub serde_json::Map<String, Value>);

impl<'de> serde::Deserialize<'de> for UniqueObject {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<UniqueObject, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = UniqueObject;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<UniqueObject, A::Error> {
                let mut map = serde_json::Map::new();
                while let Some(key) = a.next_key::<String>()? {
                    if map.contains_key(&key) {
                        return Err(serde::de::Error::custom(format!(
                            "field `{}` is given twice; give each field once",
                            cut(&key)
                        )));
                    }
                    let value: Value = a.next_value()?;
                    map.insert(key, value);
                }
                Ok(UniqueObject(map))
            }
        }
        d.deserialize_map(Visit)
    }
}

/// Parses a JSON object whose keys must be unique.
pub fn json_object(text: &[u8]) -> Result<serde_json::Map<String, Value>, FieldError> {
    let parsed: Result<UniqueObject, _> = serde_json::from_slice(text);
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
