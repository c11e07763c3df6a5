//! Edits of JSON text that keep every other byte: find a top-level
//! member's value by scanning (strings and nesting respected), then replace
//! or extend just that span.

use anyhow::{bail, Result};

/// The end (exclusive) of the JSON value starting at `at`.
fn value_end(t: &[u8], mut at: usize) -> Result<usize> {
    let mut depth = 0usize;
    let mut in_string = false;
    while at < t.len() {
        let c = t[at];
        if in_string {
            if c == b'\\' {
                at += 1;
            } else if c == b'"' {
                in_string = false;
                if depth == 0 {
                    return Ok(at + 1);
                }
            }
        } else {
            match c {
                b'"' => in_string = true,
                b'{' | b'[' => depth += 1,
                b'}' | b']' => {
                    if depth == 0 {
                        return Ok(at);
                    }
                    depth -= 1;
                    if depth == 0 {
                        return Ok(at + 1);
                    }
                }
                b',' if depth == 0 => return Ok(at),
                _ => {}
            }
        }
        at += 1;
    }
    bail!("the JSON text ends inside a value")
}

fn skip_ws(t: &[u8], mut at: usize) -> usize {
    while at < t.len() && t[at].is_ascii_whitespace() {
        at += 1;
    }
    at
}

/// The members of the object starting at `open` (`{`): (key, value
/// start, value end).
fn members(text: &str, open: usize) -> Result<Vec<(String, usize, usize)>> {
    let t = text.as_bytes();
    let mut out = Vec::new();
    let mut at = skip_ws(t, open + 1);
    while at < t.len() && t[at] != b'}' {
        let key_end = value_end(t, at)?;
        let key: String = serde_json::from_str(&text[at..key_end])?;
        at = skip_ws(t, key_end);
        if t.get(at) != Some(&b':') {
            bail!("expected `:` after {key:?}");
        }
        let start = skip_ws(t, at + 1);
        let end = value_end(t, start)?;
        out.push((key, start, end));
        at = skip_ws(t, end);
        if t.get(at) == Some(&b',') {
            at = skip_ws(t, at + 1);
        }
    }
    Ok(out)
}

/// `items` appended to the top-level array `key` (created if missing).
pub fn append(text: &str, key: &str, items: &str) -> Result<String> {
    let t = text.as_bytes();
    let open = skip_ws(t, 0);
    let Some((_, start, end)) = members(text, open)?.into_iter().find(|m| m.0 == key) else {
        // A new member before the closing brace.
        let close = text
            .rfind('}')
            .ok_or_else(|| anyhow::anyhow!("no closing brace"))?;
        return Ok(format!(
            "{},\"{key}\":[{items}]{}",
            &text[..close],
            &text[close..]
        ));
    };
    if t.get(start) != Some(&b'[') || t.get(end - 1) != Some(&b']') {
        bail!(
            "the top-level `{key}` is {}, not an array; glTF's `{key}` is a list",
            kind_of(t.get(start).copied())
        );
    }
    let inner = text[start + 1..end - 1].trim();
    let close = end - 1;
    let sep = if inner.is_empty() { "" } else { "," };
    Ok(format!("{}{sep}{items}{}", &text[..close], &text[close..]))
}

/// What kind of JSON value starts with `first`, for messages.
fn kind_of(first: Option<u8>) -> &'static str {
    match first {
        Some(b'{') => "an object",
        Some(b'"') => "a string",
        Some(b't' | b'f') => "a boolean",
        Some(b'n') => "null",
        Some(_) => "a number",
        None => "empty",
    }
}

/// `buffers[0].<key>`'s value replaced by the JSON text `value`.
pub fn set_buffer0(text: &str, key: &str, value: &str) -> Result<String> {
    let t = text.as_bytes();
    let open = skip_ws(t, 0);
    let Some((_, start, _)) = members(text, open)?.into_iter().find(|m| m.0 == "buffers") else {
        bail!("no buffers");
    };
    let first = skip_ws(t, start + 1);
    let Some((_, vs, ve)) = members(text, first)?.into_iter().find(|m| m.0 == key) else {
        bail!("buffer 0 has no {key}");
    };
    Ok(format!("{}{value}{}", &text[..vs], &text[ve..]))
}

/// The elements of the array starting at `open` (`[`): (start, end).
fn elements(text: &str, open: usize) -> Result<Vec<(usize, usize)>> {
    let t = text.as_bytes();
    let mut out = Vec::new();
    let mut at = skip_ws(t, open + 1);
    while at < t.len() && t[at] != b']' {
        let end = value_end(t, at)?;
        out.push((at, end));
        at = skip_ws(t, end);
        if t.get(at) == Some(&b',') {
            at = skip_ws(t, at + 1);
        }
    }
    Ok(out)
}

/// `<list>[index].<key>` set to the JSON text `value` (added when the
/// object has no such member), e.g. a mesh's default `weights`.
pub fn set_in_item(text: &str, list: &str, index: usize, key: &str, value: &str) -> Result<String> {
    let t = text.as_bytes();
    let open = skip_ws(t, 0);
    let Some((_, start, _)) = members(text, open)?.into_iter().find(|m| m.0 == list) else {
        bail!("no `{list}`");
    };
    let Some(&(item, end)) = elements(text, start)?.get(index) else {
        bail!("no `{list}[{index}]`");
    };
    if t.get(item) != Some(&b'{') {
        bail!(
            "`{list}[{index}]` is {}, not an object",
            kind_of(t.get(item).copied())
        );
    }
    if let Some((_, vs, ve)) = members(text, item)?.into_iter().find(|m| m.0 == key) {
        return Ok(format!("{}{value}{}", &text[..vs], &text[ve..]));
    }
    // A new member before the object's closing brace.
    let close = end - 1;
    let sep = if text[item + 1..close].trim().is_empty() {
        ""
    } else {
        ","
    };
    Ok(format!(
        "{}{sep}\"{key}\":{value}{}",
        &text[..close],
        &text[close..]
    ))
}

/// A buffer of `len` bytes, as JSON.
fn buffer(len: usize) -> String {
    crate::wire::text(&crate::wire::gltf::Buffer { byte_length: len })
}

/// `buffers[0].byteLength` set to `len`.
pub fn buffer_length(text: &str, len: usize) -> Result<String> {
    let t = text.as_bytes();
    let open = skip_ws(t, 0);
    let Some((_, start, _)) = members(text, open)?.into_iter().find(|m| m.0 == "buffers") else {
        // No buffers: add one.
        return append(text, "buffers", &buffer(len));
    };
    let first = skip_ws(t, start + 1);
    if t.get(first) != Some(&b'{') {
        return Ok(format!(
            "{}{}{}",
            &text[..first],
            buffer(len),
            &text[first..]
        ));
    }
    let Some((_, vs, ve)) = members(text, first)?
        .into_iter()
        .find(|m| m.0 == "byteLength")
    else {
        bail!("buffer 0 has no byteLength");
    };
    Ok(format!("{}{len}{}", &text[..vs], &text[ve..]))
}

#[cfg(test)]
mod tests {
    use super::{append, buffer_length};

    #[test]
    fn appends_and_rewrites_only_what_it_must() {
        let t = r#"{ "asset" : {"version":"2.0"}, "accessors": [ {"count": 1} ],
  "buffers":[{"byteLength": 12, "name": "a,]}"}], "x": "}" }"#;
        let a = append(t, "accessors", r#"{"count":2}"#).unwrap();
        assert_eq!(
            a,
            t.replace(r#"{"count": 1} ]"#, r#"{"count": 1} ,{"count":2}]"#)
        );
        let b = append(&a, "animations", "{}").unwrap();
        assert!(b.ends_with(r#""x": "}" ,"animations":[{}]}"#), "{b}");
        let c = buffer_length(&b, 99).unwrap();
        assert_eq!(c, b.replace(r#""byteLength": 12"#, r#""byteLength": 99"#));
        let v: serde_json::Value = serde_json::from_str(&c).unwrap();
        assert_eq!(v["buffers"][0]["name"], "a,]}");
        let e = append(r#"{"accessors":[]}"#, "accessors", "1").unwrap();
        assert_eq!(e, r#"{"accessors":[1]}"#);
    }

    #[test]
    fn sets_a_member_of_one_list_item_only() {
        use super::set_in_item;
        let t = r#"{"meshes": [ {"name": "a]"}, {"weights": [0, 0], "x": {}} , {} ]}"#;
        let a = set_in_item(t, "meshes", 1, "weights", "[0.5,1]").unwrap();
        assert_eq!(a, t.replace("[0, 0]", "[0.5,1]"));
        let b = set_in_item(t, "meshes", 0, "weights", "[1]").unwrap();
        assert_eq!(b, t.replace(r#""a]"}"#, r#""a]","weights":[1]}"#));
        let c = set_in_item(t, "meshes", 2, "weights", "[1]").unwrap();
        assert_eq!(c, t.replace("{} ]", r#"{"weights":[1]} ]"#));
        assert!(set_in_item(t, "meshes", 3, "weights", "[1]").is_err());
        assert!(set_in_item(r#"{"meshes": [1]}"#, "meshes", 0, "weights", "[1]").is_err());
    }
}
