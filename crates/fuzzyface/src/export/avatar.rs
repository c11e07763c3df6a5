//! Retargeting onto the user's own avatar: `export --avatar THEIR.glb
//! --timeline T.toml`. Any glTF (a `.glb`, or a `.gltf` with its buffer in
//! a data URI or a `.bin` file) whose meshes have ARKit-named morph targets
//! gets an animation of the timeline's ARKit weights on them; everything
//! else in the file is left as it was, byte for byte: the new buffer views,
//! accessors and the animation are spliced into the JSON text (no
//! re-serialising), buffer 0's `byteLength` (and a `.gltf`'s `uri`) are the
//! values rewritten, and the new data is appended after the buffer's bytes.
//!
//! Target names come from `mesh.extras.targetNames` (the convention
//! three.js, Blender and most exporters follow) or, failing that, the
//! first primitive's `extras.targetNames`. A name matches an ARKit
//! blendshape case-insensitively, ignoring `_`, `-`, `.` and spaces, after
//! dropping a prefix up to the last `.` or `:` (`blendShape1.jawOpen`,
//! `ARKit:jawOpen`) and a numbered duplicate's suffix (Blender's
//! `jawOpen.001`), with `_L`/`_R`/`.L`/`.R`/`Left`/`Right` as the side;
//! `--names MAP.toml` (`their_name = "arkitName"`) says the rest.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};
use serde_json::Value;

use crate::wire::gltf::{
    f32_number, AddedAccessor, Animation, BufferView, Channel, ChannelTarget, Sampler,
};
use crate::wire::text;

/// Largest avatar file (and `.gltf` buffer file) read: avatars are tens
/// of MiB; `/dev/zero` must not fill the memory.
pub const MAX_AVATAR_BYTES: u64 = 1 << 30;

/// Most weights one animation holds (targets times frames): 64 MiB of
/// floats, which 52 targets take for 80 minutes at 60 fps (100,000 targets
/// over an hour tried 3.3 GB at once).
pub const MAX_WEIGHTS: usize = 16 << 20;

/// Largest `--names` file.
const MAX_NAMES_BYTES: u64 = 16 << 20;

/// Where an avatar's buffer 0 lives.
#[derive(Debug, Clone, PartialEq)]
enum Source {
    /// The binary chunk of a `.glb`.
    Glb,
    /// A `.gltf`'s `data:` URI, with its media type.
    DataUri(String),
    /// A `.gltf`'s file next to it.
    File,
}

/// A parsed avatar: its JSON text (kept) and value, and buffer 0's bytes.
pub struct Avatar {
    text: String,
    json: Value,
    bin: Vec<u8>,
    source: Source,
}

/// An avatar with the animation added, ready to write.
pub struct Animated {
    text: String,
    bin: Vec<u8>,
    source: Source,
}

impl Animated {
    /// Writes the avatar to `out` (`.glb` for a `.glb`, `.gltf` for a
    /// `.gltf`; an external buffer goes to `OUT.bin` beside it), each file
    /// whole or not at all. Returns the files written.
    pub fn write(&self, out: &Path) -> Result<Vec<std::path::PathBuf>> {
        let ext = out
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let want = if self.source == Source::Glb {
            "glb"
        } else {
            "gltf"
        };
        if ext != want {
            bail!(
                "-o {}: the avatar is a .{want}, so the output is one too (e.g. -o animated.{want})",
                out.display()
            );
        }
        match &self.source {
            Source::Glb => {
                crate::io::write_bytes(out, &container(&self.text, &self.bin))?;
                Ok(vec![out.to_path_buf()])
            }
            Source::DataUri(mime) => {
                use base64::Engine;
                let data = base64::engine::general_purpose::STANDARD.encode(&self.bin);
                let uri = text(&format!("data:{mime};base64,{data}"));
                let text = splice::set_buffer0(&self.text, "uri", &uri)?;
                crate::io::write_bytes(out, text.as_bytes())?;
                Ok(vec![out.to_path_buf()])
            }
            Source::File => {
                let bin = out.with_extension("bin");
                let name = bin
                    .file_name()
                    .and_then(|n| n.to_str())
                    .context("the output's name is not UTF-8")?;
                let text = splice::set_buffer0(&self.text, "uri", &text(&name))?;
                crate::io::write_bytes(&bin, &self.bin)?;
                crate::io::write_bytes(out, text.as_bytes())?;
                Ok(vec![out.to_path_buf(), bin])
            }
        }
    }
}

/// One mesh's targets and the ARKit blendshape each drives.
pub struct Matched {
    /// The mesh's index in `meshes`.
    pub mesh: usize,
    /// Nodes that use the mesh (the animation's channels).
    pub nodes: Vec<usize>,
    /// Per target: its name and its ARKit index, if any.
    pub targets: Vec<(String, Option<usize>)>,
}

impl Avatar {
    /// Reads a `.glb` or `.gltf` file (and a `.gltf`'s buffer file);
    /// errors name the file and what is wrong.
    pub fn load(path: &Path) -> Result<Avatar> {
        let bytes = crate::io::read::read_capped(path, MAX_AVATAR_BYTES, "an avatar")?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let parsed = if bytes.starts_with(b"glTF") {
            Avatar::parse(&bytes)
        } else {
            Avatar::parse_gltf(&bytes, dir)
        };
        parsed.with_context(|| format!("--avatar {}", path.display()))
    }

    /// A `.gltf`: JSON text, buffer 0 in a data URI or a file in `dir`.
    fn parse_gltf(bytes: &[u8], dir: &Path) -> Result<Avatar> {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| {
                anyhow::anyhow!("neither a binary glTF (.glb) nor glTF JSON (.gltf) text")
            })?
            .to_string();
        let json: Value = serde_json::from_str(&text)
            .context("not a binary glTF (.glb) file, and not glTF JSON (.gltf) text")?;
        if json["asset"]["version"].as_str() != Some("2.0") {
            bail!(
                "not glTF 2.0 (asset.version is {})",
                json["asset"]["version"]
            );
        }
        let Some(uri) = json["buffers"][0]["uri"].as_str() else {
            bail!("buffer 0 has no uri: a .gltf keeps its data in a data URI or a .bin file");
        };
        let (bin, source) = if let Some(rest) = uri.strip_prefix("data:") {
            use base64::Engine;
            let (head, data) = rest
                .split_once(',')
                .context("buffer 0's data URI has no `,`")?;
            let mime = head
                .strip_suffix(";base64")
                .context("buffer 0's data URI is not base64")?;
            let bin = base64::engine::general_purpose::STANDARD
                .decode(data)
                .context("buffer 0's data URI does not decode")?;
            (bin, Source::DataUri(mime.to_string()))
        } else {
            if uri.contains("..") || uri.starts_with('/') || uri.contains(':') || uri.contains('%')
            {
                bail!("buffer 0's uri `{uri}` is not a plain file name beside the .gltf");
            }
            let file = dir.join(uri);
            // A link could point anywhere (/etc/passwd), and its bytes
            // would be copied into the output.
            if std::fs::symlink_metadata(&file).is_ok_and(|m| m.file_type().is_symlink()) {
                bail!(
                    "buffer 0's file {} is a symbolic link; copy the file itself beside the .gltf",
                    file.display()
                );
            }
            let bin = crate::io::read::read_capped(&file, MAX_AVATAR_BYTES, "a buffer")
                .context("buffer 0")?;
            (bin, Source::File)
        };
        check::members(&json, &bin, false)?;
        Ok(Avatar {
            text,
            json,
            bin,
            source,
        })
    }

    pub fn parse(bytes: &[u8]) -> Result<Avatar> {
        let (text, bin) = check::glb(bytes)?;
        let json: Value = serde_json::from_str(text.trim_end_matches([' ', '\0']))
            .context("the JSON chunk does not parse")?;
        if json["buffers"][0].get("uri").is_some() {
            bail!("buffer 0 is an external file; pack it into the .glb first");
        }
        check::members(&json, &bin, true)?;
        Ok(Avatar {
            text,
            json,
            bin,
            source: Source::Glb,
        })
    }

    /// The meshes with morph targets, each target matched to ARKit.
    pub fn matched(&self, names: &BTreeMap<String, String>) -> Vec<Matched> {
        let mut out = Vec::new();
        let meshes = self.json["meshes"].as_array().cloned().unwrap_or_default();
        // Mesh -> the nodes that use it, in one pass over the nodes.
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); meshes.len()];
        for (k, node) in self.json["nodes"]
            .as_array()
            .into_iter()
            .flatten()
            .enumerate()
        {
            if let Some(m) = node["mesh"]
                .as_u64()
                .and_then(|m| users.get_mut(m as usize))
            {
                m.push(k);
            }
        }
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
            let nodes = std::mem::take(&mut users[i]);
            out.push(Matched {
                mesh: i,
                nodes,
                targets,
            });
        }
        out
    }

    /// The file posed by one ARKit frame: each matched mesh's default
    /// `weights` (and those of any node using it that overrides them)
    /// are its blendshapes' in `frame`; a target that matches no ARKit
    /// name keeps its default (0 when there is none).
    pub fn with_weights(&self, matched: &[Matched], frame: &[f64; 52]) -> Result<Animated> {
        let mut out = self.text.trim_end_matches([' ', '\0']).to_string();
        let mut posed = 0;
        for m in matched {
            if m.targets.iter().all(|t| t.1.is_none()) {
                continue;
            }
            let old = &self.json["meshes"][m.mesh]["weights"];
            let w: Vec<f32> = m
                .targets
                .iter()
                .enumerate()
                .map(|(k, (_, a))| match a {
                    Some(a) => frame[*a] as f32,
                    None => old[k].as_f64().unwrap_or(0.0) as f32,
                })
                .collect();
            out = splice::set_in_item(&out, "meshes", m.mesh, "weights", &text(&w))?;
            for &node in &m.nodes {
                if self.json["nodes"][node].get("weights").is_some() {
                    out = splice::set_in_item(&out, "nodes", node, "weights", &text(&w))?;
                }
            }
            posed += 1;
        }
        if posed == 0 {
            bail!("no mesh of the avatar has an ARKit-named morph target (see --names)");
        }
        Ok(Animated {
            text: out,
            bin: self.bin.clone(),
            source: self.source.clone(),
        })
    }

    /// The file with an animation named `name`: at `times`, each matched
    /// target's weight is its blendshape's in `frames` (others 0).
    pub fn with_animation(
        &self,
        name: &str,
        matched: &[Matched],
        times: &[f32],
        frames: &[[f64; 52]],
    ) -> Result<Animated> {
        let weights: usize = matched
            .iter()
            .filter(|m| m.targets.iter().any(|t| t.1.is_some()))
            .map(|m| m.targets.len())
            .sum::<usize>()
            .saturating_mul(frames.len());
        if weights > MAX_WEIGHTS {
            bail!(
                "the animation would hold {weights} weights ({} frames of the matched meshes' targets), more than the {MAX_WEIGHTS} an export writes; lower --fps, shorten the timeline, or give fewer meshes ARKit names",
                frames.len()
            );
        }
        let views0 = self.json["bufferViews"].as_array().map_or(0, Vec::len);
        let accessors0 = self.json["accessors"].as_array().map_or(0, Vec::len);
        let mut data = self.bin.clone();
        let (mut views, mut accessors, mut samplers, mut channels) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut push = |data: &mut Vec<u8>,
                        floats: &[f32],
                        kind: &'static str,
                        count: usize,
                        bounds: bool|
         -> usize {
            while !data.len().is_multiple_of(4) {
                data.push(0);
            }
            views.push(text(&BufferView {
                buffer: 0,
                byte_offset: data.len(),
                byte_length: floats.len() * 4,
                target: None,
            }));
            for f in floats {
                data.extend_from_slice(&f.to_le_bytes());
            }
            let mut a = AddedAccessor {
                buffer_view: views0 + views.len() - 1,
                component_type: 5126,
                count,
                kind,
                min: None,
                max: None,
            };
            if bounds {
                let lo = floats.iter().copied().fold(f32::INFINITY, f32::min);
                let hi = floats.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                a.min = Some([f32_number(lo)]);
                a.max = Some([f32_number(hi)]);
            }
            accessors.push(text(&a));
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
                samplers.push(Sampler {
                    input,
                    output,
                    interpolation: "LINEAR",
                });
                channels.push(Channel {
                    sampler: samplers.len() - 1,
                    target: ChannelTarget {
                        node,
                        path: "weights",
                    },
                });
            }
        }
        if channels.is_empty() {
            bail!("no mesh of the avatar has an ARKit-named morph target (see --names)");
        }
        while !data.len().is_multiple_of(4) {
            data.push(0);
        }
        let animation = text(&Animation {
            name: name.to_string(),
            samplers,
            channels,
        });
        let mut text = self.text.trim_end_matches([' ', '\0']).to_string();
        text = splice::append(&text, "bufferViews", &views.join(","))?;
        text = splice::append(&text, "accessors", &accessors.join(","))?;
        text = splice::append(&text, "animations", &animation)?;
        text = splice::buffer_length(&text, data.len())?;
        Ok(Animated {
            text,
            bin: data,
            source: self.source.clone(),
        })
    }
}

/// The ARKit index of a third-party target name (see the module docs).
pub fn arkit_index(name: &str) -> Option<usize> {
    // Blender's duplicate suffix (`jawOpen.001`) is no part of the name.
    let name = match name.rsplit_once('.') {
        Some((stem, n)) if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) => stem,
        _ => name,
    };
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
    let text = crate::io::read::read_text_capped(path, MAX_NAMES_BYTES, "a --names file")?;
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
mod check;
mod splice;
mod vrm;

pub use vrm::VrmExpressions;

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
        // Blender's numbered duplicates.
        assert_eq!(idx("jawOpen.001"), Some("jawOpen"));
        assert_eq!(idx("MouthSmile_L.002"), Some("mouthSmileLeft"));
        assert_eq!(idx("blendShape1.jawOpen.001"), Some("jawOpen"));
        assert_eq!(idx("eyeBlink.L.001"), Some("eyeBlinkLeft"));
        assert_eq!(idx("jawOpen.x01"), None);
    }
}
