//! Retargeting onto the user's own avatar: `export --avatar THEIR.glb
//! --timeline T.toml`. Any glb whose meshes have ARKit-named morph targets
//! gets an animation of the timeline's ARKit weights on them; everything
//! else in the file is left as it was, byte for byte: the new buffer views,
//! accessors and the animation are spliced into the JSON text (no
//! re-serialising), `buffers[0].byteLength` is the one value rewritten, and
//! the new data is appended after the binary chunk's bytes.
//!
//! Target names come from `mesh.extras.targetNames` (the convention
//! three.js, Blender and most exporters follow) or, failing that, the
//! first primitive's `extras.targetNames`. A name matches an ARKit
//! blendshape case-insensitively, ignoring `_`, `-`, `.` and spaces, after
//! dropping a prefix up to the last `.` or `:` (`blendShape1.jawOpen`,
//! `ARKit:jawOpen`), with `_L`/`_R`/`.L`/`.R`/`Left`/`Right` as the
//! side; `--names MAP.toml` (`their_name = "arkitName"`) says the rest.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};
use serde_json::Value;

/// A parsed glb: its JSON text (kept) and value, and its binary chunk.
pub struct Avatar {
    text: String,
    json: Value,
    bin: Vec<u8>,
}

/// One mesh's targets and the ARKit blendshape each drives.
pub struct Matched {
    pub mesh: usize,
    /// Nodes that use the mesh (the animation's channels).
    pub nodes: Vec<usize>,
    /// Per target: its name and its ARKit index, if any.
    pub targets: Vec<(String, Option<usize>)>,
}

impl Avatar {
    /// Reads a binary glTF file; errors name the file and what is wrong.
    pub fn load(path: &Path) -> Result<Avatar> {
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        Avatar::parse(&bytes).with_context(|| format!("--avatar {}", path.display()))
    }

    pub fn parse(bytes: &[u8]) -> Result<Avatar> {
        if bytes.len() < 20 || &bytes[..4] != b"glTF" {
            bail!("not a binary glTF (.glb) file; convert a .gltf with its buffers into one .glb first");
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
        let json_len = word(12)?;
        if &bytes[16..20] != b"JSON" || bytes.len() < 20 + json_len {
            bail!("the first chunk is not a whole JSON chunk");
        }
        let text = std::str::from_utf8(&bytes[20..20 + json_len])
            .context("the JSON chunk is not UTF-8")?
            .to_string();
        let json: Value = serde_json::from_str(text.trim_end_matches([' ', '\0']))
            .context("the JSON chunk does not parse")?;
        let at = 20 + json_len;
        let bin = if bytes.len() >= at + 8 && &bytes[at + 4..at + 8] == b"BIN\0" {
            let n = word(at)?;
            bytes
                .get(at + 8..at + 8 + n)
                .context("the binary chunk is cut short")?
                .to_vec()
        } else {
            Vec::new()
        };
        if json["buffers"].as_array().is_none_or(|b| b.is_empty()) && !bin.is_empty() {
            bail!("the file has a binary chunk but no buffers");
        }
        if json["buffers"][0].get("uri").is_some() {
            bail!("buffer 0 is an external file; pack it into the .glb first");
        }
        Ok(Avatar { text, json, bin })
    }

    /// The meshes with morph targets, each target matched to ARKit.
    pub fn matched(&self, names: &BTreeMap<String, String>) -> Result<Vec<Matched>> {
        let mut out = Vec::new();
        let meshes = self.json["meshes"].as_array().cloned().unwrap_or_default();
        for (i, mesh) in meshes.iter().enumerate() {
            let count = mesh["primitives"][0]["targets"]
                .as_array()
                .map_or(0, Vec::len);
            if count == 0 {
                continue;
            }
            let list = mesh["extras"]["targetNames"]
                .as_array()
                .or_else(|| mesh["primitives"][0]["extras"]["targetNames"].as_array());
            let targets = (0..count)
                .map(|k| {
                    let name = list
                        .and_then(|l| l.get(k))
                        .and_then(Value::as_str)
                        .unwrap_or("")
                        .to_string();
                    let index = match names.get(&name) {
                        Some(a) => expression::ARKIT.iter().position(|n| n == a),
                        None => arkit_index(&name),
                    };
                    (name, index)
                })
                .collect();
            let nodes = self.json["nodes"]
                .as_array()
                .map(|ns| {
                    ns.iter()
                        .enumerate()
                        .filter(|(_, n)| n["mesh"].as_u64() == Some(i as u64))
                        .map(|(k, _)| k)
                        .collect()
                })
                .unwrap_or_default();
            out.push(Matched {
                mesh: i,
                nodes,
                targets,
            });
        }
        Ok(out)
    }

    /// The file with an animation named `name`: at `times`, each matched
    /// target's weight is its blendshape's in `frames` (others 0).
    pub fn with_animation(
        &self,
        name: &str,
        matched: &[Matched],
        times: &[f32],
        frames: &[[f64; 52]],
    ) -> Result<Vec<u8>> {
        let views0 = self.json["bufferViews"].as_array().map_or(0, Vec::len);
        let accessors0 = self.json["accessors"].as_array().map_or(0, Vec::len);
        let mut data = self.bin.clone();
        let (mut views, mut accessors, mut samplers, mut channels) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut push =
            |data: &mut Vec<u8>, floats: &[f32], kind: &str, count: usize, bounds: bool| -> usize {
                while !data.len().is_multiple_of(4) {
                    data.push(0);
                }
                views.push(format!(
                    r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#,
                    data.len(),
                    floats.len() * 4
                ));
                for f in floats {
                    data.extend_from_slice(&f.to_le_bytes());
                }
                let mut a = format!(
                    r#"{{"bufferView":{},"componentType":5126,"count":{count},"type":"{kind}""#,
                    views0 + views.len() - 1
                );
                if bounds {
                    let lo = floats.iter().copied().fold(f32::INFINITY, f32::min);
                    let hi = floats.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                    a.push_str(&format!(r#","min":[{lo}],"max":[{hi}]"#));
                }
                a.push('}');
                accessors.push(a);
                accessors0 + accessors.len() - 1
            };
        let input = push(&mut data, times, "SCALAR", times.len(), true);
        for m in matched {
            if m.targets.iter().all(|t| t.1.is_none()) {
                continue;
            }
            let w: Vec<f32> = frames
                .iter()
                .flat_map(|f| {
                    m.targets
                        .iter()
                        .map(|(_, a)| a.map_or(0.0, |a| f[a] as f32))
                })
                .collect();
            let output = push(&mut data, &w, "SCALAR", w.len(), false);
            for &node in &m.nodes {
                samplers.push(format!(
                    r#"{{"input":{input},"output":{output},"interpolation":"LINEAR"}}"#
                ));
                channels.push(format!(
                    r#"{{"sampler":{},"target":{{"node":{node},"path":"weights"}}}}"#,
                    samplers.len() - 1
                ));
            }
        }
        if channels.is_empty() {
            bail!("no mesh of the avatar has an ARKit-named morph target (see --names)");
        }
        while !data.len().is_multiple_of(4) {
            data.push(0);
        }
        let animation = format!(
            r#"{{"name":{},"samplers":[{}],"channels":[{}]}}"#,
            Value::from(name),
            samplers.join(","),
            channels.join(",")
        );
        let mut text = self.text.trim_end_matches([' ', '\0']).to_string();
        text = splice::append(&text, "bufferViews", &views.join(","))?;
        text = splice::append(&text, "accessors", &accessors.join(","))?;
        text = splice::append(&text, "animations", &animation)?;
        text = splice::buffer_length(&text, data.len())?;
        Ok(container(&text, &data))
    }

    pub fn json(&self) -> &Value {
        &self.json
    }

    pub fn bin(&self) -> &[u8] {
        &self.bin
    }
}

/// The ARKit index of a third-party target name (see the module docs).
pub fn arkit_index(name: &str) -> Option<usize> {
    let base = name.rsplit(['.', ':']).next().unwrap_or(name);
    // A `.L`/`.R` side suffix is not a prefix's end: keep the whole name.
    let base = if base.len() == 1 { name } else { base };
    let mut key: String = base
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '.' || *c == '-' || *c == ' ')
        .collect::<String>()
        .to_ascii_lowercase();
    for (suffix, side) in [
        ("_l", "left"),
        ("_r", "right"),
        (".l", "left"),
        (".r", "right"),
        ("-l", "left"),
        ("-r", "right"),
    ] {
        if let Some(stem) = key.strip_suffix(suffix) {
            key = format!("{stem}{side}");
            break;
        }
    }
    let key: String = key.chars().filter(|c| c.is_ascii_alphanumeric()).collect();
    expression::ARKIT
        .iter()
        .position(|n| n.to_ascii_lowercase() == key)
}

/// Reads `--names MAP.toml`: `their_name = "arkitName"` lines.
pub fn load_names(path: &Path) -> Result<BTreeMap<String, String>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let map: BTreeMap<String, String> =
        toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    for (theirs, ours) in &map {
        if !expression::ARKIT.contains(&ours.as_str()) {
            let line = text
                .lines()
                .position(|l| l.contains(theirs.as_str()))
                .map_or(1, |l| l + 1);
            bail!(
                "{}:{line}: `{theirs}` maps to `{ours}`, which is not one of ARKit's 52 blendshape names (such as jawOpen, mouthSmileLeft)",
                path.display()
            );
        }
    }
    Ok(map)
}

/// A glb of the JSON `text` (padded with spaces) and `bin` (no binary
/// chunk when empty).
pub(super) fn container(text: &str, bin: &[u8]) -> Vec<u8> {
    let mut t = text.as_bytes().to_vec();
    while !t.len().is_multiple_of(4) {
        t.push(b' ');
    }
    let total = 12 + 8 + t.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(t.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&t);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(bin);
    }
    out
}

/// Edits of JSON text that keep every other byte.
mod splice {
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
        let inner = text[start + 1..end - 1].trim();
        let close = end - 1;
        let sep = if inner.is_empty() { "" } else { "," };
        Ok(format!("{}{sep}{items}{}", &text[..close], &text[close..]))
    }

    /// `buffers[0].byteLength` set to `len`.
    pub fn buffer_length(text: &str, len: usize) -> Result<String> {
        let t = text.as_bytes();
        let open = skip_ws(t, 0);
        let Some((_, start, _)) = members(text, open)?.into_iter().find(|m| m.0 == "buffers")
        else {
            // No buffers: add one.
            return append(text, "buffers", &format!(r#"{{"byteLength":{len}}}"#));
        };
        let first = skip_ws(t, start + 1);
        if t.get(first) != Some(&b'{') {
            return Ok(format!(
                "{}{{\"byteLength\":{len}}}{}",
                &text[..first],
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
        use super::*;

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
    }
}

#[cfg(test)]
mod tests {
    use super::arkit_index;

    #[test]
    fn third_party_names_find_their_blendshape() {
        let idx = |n: &str| arkit_index(n).map(|i| expression::ARKIT[i]);
        assert_eq!(idx("jawOpen"), Some("jawOpen"));
        assert_eq!(idx("JawOpen"), Some("jawOpen"));
        assert_eq!(idx("blendShape1.jawOpen"), Some("jawOpen"));
        assert_eq!(idx("ARKit:mouthSmileLeft"), Some("mouthSmileLeft"));
        assert_eq!(idx("MouthSmile_L"), Some("mouthSmileLeft"));
        assert_eq!(idx("mouth_smile_R"), Some("mouthSmileRight"));
        assert_eq!(idx("eye_blink_left"), Some("eyeBlinkLeft"));
        assert_eq!(idx("Fcl_MTH_A"), None);
    }
}
