//! What an avatar file must be before it is edited: a whole glb container
//! (header, JSON chunk, binary chunk) and top-level members of the types
//! glTF gives them. Each refusal names the chunk or the member, so that a
//! damaged file is an error and never an output whose accessors read the
//! wrong bytes.

use anyhow::{bail, Context, Result};
use serde_json::Value;

/// The JSON text and buffer 0's bytes of a glb.
pub(super) fn glb(bytes: &[u8]) -> Result<(String, Vec<u8>)> {
    if bytes.len() < 20 || &bytes[..4] != b"glTF" {
        bail!("not a binary glTF (.glb) file");
    }
    let word = |at: usize| -> Result<usize> {
        Ok(u32::from_le_bytes(
            bytes
                .get(at..at + 4)
                .context("the file ends inside a chunk header")?
                .try_into()?,
        ) as usize)
    };
    if word(4)? != 2 {
        bail!("glTF version {} (expected 2)", word(4)?);
    }
    if word(8)? != bytes.len() {
        bail!(
            "the header gives the file {} bytes, but it has {}: the file is cut short or has bytes after its end",
            word(8)?,
            bytes.len()
        );
    }
    let json_len = word(12)?;
    if &bytes[16..20] != b"JSON" || bytes.len() < 20 + json_len {
        bail!("the first chunk is not a whole JSON chunk");
    }
    let text = std::str::from_utf8(&bytes[20..20 + json_len])
        .context("the JSON chunk is not UTF-8")?
        .to_string();
    let at = 20 + json_len;
    let bin = if at == bytes.len() {
        Vec::new()
    } else {
        let Some(header) = bytes.get(at..at + 8) else {
            bail!(
                "the file ends inside the binary chunk's header ({} of its 8 bytes)",
                bytes.len() - at
            );
        };
        if &header[4..8] != b"BIN\0" {
            bail!(
                "the second chunk is tagged `{}`, not `BIN\\0`",
                String::from_utf8_lossy(&header[4..8]).escape_debug()
            );
        }
        let n = word(at)?;
        let Some(data) = bytes.get(at + 8..at + 8 + n) else {
            bail!(
                "the binary chunk says {n} bytes, but {} follow its header",
                bytes.len() - at - 8
            );
        };
        data.to_vec()
    };
    Ok((text, bin))
}

/// The top-level members an avatar's edit reads or extends: each, when
/// present, an array of objects.
const ARRAYS: [&str; 6] = [
    "buffers",
    "bufferViews",
    "accessors",
    "animations",
    "meshes",
    "nodes",
];

/// Checks the members of `json` and buffer 0 against `bin` (its bytes:
/// the binary chunk, data URI or file).
pub(super) fn members(json: &Value, bin: &[u8], glb: bool) -> Result<()> {
    let Some(top) = json.as_object() else {
        bail!("the glTF JSON is not an object");
    };
    for key in ARRAYS {
        let Some(v) = top.get(key) else { continue };
        let Some(list) = v.as_array() else {
            bail!(
                "the top-level `{key}` is {}, not an array; glTF's `{key}` is a list of objects",
                kind(v)
            );
        };
        if let Some((k, item)) = list.iter().enumerate().find(|(_, i)| !i.is_object()) {
            bail!("`{key}[{k}]` is {}, not an object", kind(item));
        }
    }
    let buffer0 = &json["buffers"][0];
    if buffer0.is_null() {
        if !bin.is_empty() {
            bail!("the file has a binary chunk but no `buffers`");
        }
        return Ok(());
    }
    let Some(length) = buffer0["byteLength"].as_u64() else {
        bail!(
            "`buffers[0].byteLength` is {}, not a byte count",
            kind(&buffer0["byteLength"])
        );
    };
    if (bin.len() as u64) < length {
        let whose = if glb {
            "the binary chunk"
        } else {
            "buffer 0's data"
        };
        bail!(
            "`buffers[0].byteLength` is {length}, but {whose} has {} bytes",
            bin.len()
        );
    }
    Ok(())
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "missing or null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
