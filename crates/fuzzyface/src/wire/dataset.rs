//! `fuzzyface dataset`: each sample's label and each shard's manifest.

use serde::Serialize;

use super::{Entries, EsvJson, FmcvJson};

#[derive(Serialize)]
struct LabelJson<'a> {
    index: u64,
    esv: EsvJson,
    style: &'a str,
    mode: &'static str,
    emotions: Vec<String>,
    fmcv: FmcvJson,
    au: Entries<&'static str, f64>,
    arkit: Entries<&'static str, f64>,
    pose: PoseJson,
    camera: CameraJson,
    light: LightJson,
    background: [u8; 3],
}

#[derive(Serialize)]
struct PoseJson {
    gaze: Entries<&'static str, f32>,
    head: Entries<&'static str, f32>,
    blink: f32,
}

#[derive(Serialize)]
struct CameraJson {
    yaw: f32,
    pitch: f32,
    distance: f32,
}

#[derive(Serialize)]
struct LightJson {
    direction: [f32; 3],
    gain: f32,
}

/// What makes a sample (`fuzzyface dataset`): its ESV and style, the
/// living face's gaze, head and blink (degrees), the camera's orbit yaw,
/// pitch (degrees) and distance (cm), the key light's direction and
/// brightness, and the background.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    pub index: u64,
    pub esv: expression::Esv,
    /// A built-in style's name, or `None` for the paper's.
    pub style: Option<&'static str>,
    pub gaze: (f32, f32),
    pub head: (f32, f32, f32),
    pub blink: f32,
    pub camera: (f32, f32, f32),
    pub light: ([f32; 3], f32),
    pub background: [u8; 3],
}

/// A sample's label: its recipe, and what the face `p` shows (`arkit`,
/// its ARKit weights).
pub fn label(s: &Recipe, p: &expression::Performed, arkit: &[(&'static str, f64); 52]) -> String {
    super::text(&LabelJson {
        index: s.index,
        esv: EsvJson(s.esv),
        style: s.style.unwrap_or("paper"),
        mode: p.expression.mode.name(),
        emotions: p.expression.mode.emotion_names(),
        fmcv: FmcvJson(p.fmcv),
        au: Entries(expression::action_units(&p.fmcv).to_vec()),
        arkit: Entries(arkit.to_vec()),
        pose: PoseJson {
            gaze: Entries(vec![("yaw", s.gaze.0), ("pitch", s.gaze.1)]),
            head: Entries(vec![
                ("yaw", s.head.0),
                ("pitch", s.head.1),
                ("roll", s.head.2),
            ]),
            blink: s.blink,
        },
        camera: CameraJson {
            yaw: s.camera.0,
            pitch: s.camera.1,
            distance: s.camera.2,
        },
        light: LightJson {
            direction: s.light.0,
            gain: s.light.1,
        },
        background: s.background,
    })
}

#[derive(Serialize)]
struct ManifestJson {
    format: &'static str,
    seed: u64,
    count: u64,
    shard: [u64; 2],
    first: u64,
    end: u64,
    size: u32,
    tar: String,
    files: [&'static str; 2],
}

/// A shard's manifest: which samples of which data set it holds.
pub fn manifest(
    seed: u64,
    count: u64,
    shard: (u64, u64),
    range: std::ops::Range<u64>,
    size: u32,
    stem: &str,
) -> String {
    super::text(&ManifestJson {
        format: "webdataset",
        seed,
        count,
        shard: [shard.0, shard.1],
        first: range.start,
        end: range.end,
        size,
        tar: format!("{stem}.tar"),
        files: ["NNNNNNNN.json", "NNNNNNNN.png"],
    })
}
