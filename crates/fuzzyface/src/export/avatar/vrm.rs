//! A VRM avatar's expression names (VRM Consortium: `VRMC_vrm` 1.0's
//! `expressions`, VRM 0.x's `blendShapeMaster.blendShapeGroups`), which a
//! VRM Animation drives instead of the meshes' morph targets.

use serde_json::Value;

use super::Avatar;

/// A VRM avatar's expressions, by the names a VRM Animation gives them:
/// VRM 1.0's preset names (a VRM 0.x `presetName` mapped as runtimes map
/// it: `joy` is `happy`, `a` is `aa`, ...) and the custom names.
#[derive(Debug, Clone, PartialEq)]
pub struct VrmExpressions {
    /// `"1.0"` (`VRMC_vrm`) or `"0.x"` (`VRM`).
    pub version: &'static str,
    pub presets: Vec<String>,
    pub custom: Vec<String>,
}

/// VRM 0.x preset names and their VRM 1.0 names.
const V0_PRESETS: [(&str, &str); 17] = [
    ("a", "aa"),
    ("i", "ih"),
    ("u", "ou"),
    ("e", "ee"),
    ("o", "oh"),
    ("blink", "blink"),
    ("joy", "happy"),
    ("angry", "angry"),
    ("sorrow", "sad"),
    ("fun", "relaxed"),
    ("lookup", "lookUp"),
    ("lookdown", "lookDown"),
    ("lookleft", "lookLeft"),
    ("lookright", "lookRight"),
    ("blink_l", "blinkLeft"),
    ("blink_r", "blinkRight"),
    ("neutral", "neutral"),
];

impl Avatar {
    /// The expressions, when the file is a VRM avatar (`VRMC_vrm`, or a
    /// VRM 0.x `blendShapeMaster`).
    pub fn vrm_expressions(&self) -> Option<VrmExpressions> {
        let ext = &self.json["extensions"];
        let keys = |v: &Value| -> Vec<String> {
            v.as_object()
                .map(|m| m.keys().cloned().collect())
                .unwrap_or_default()
        };
        if ext["VRMC_vrm"].is_object() {
            let e = &ext["VRMC_vrm"]["expressions"];
            return Some(VrmExpressions {
                version: "1.0",
                presets: keys(&e["preset"]),
                custom: keys(&e["custom"]),
            });
        }
        let groups = ext["VRM"]["blendShapeMaster"]["blendShapeGroups"].as_array()?;
        let (mut presets, mut custom) = (Vec::new(), Vec::new());
        for g in groups {
            let preset = g["presetName"].as_str().and_then(|p| {
                V0_PRESETS
                    .iter()
                    .find(|(v0, _)| v0.eq_ignore_ascii_case(p))
                    .map(|(_, v1)| v1.to_string())
            });
            match (preset, g["name"].as_str()) {
                (Some(p), _) => presets.push(p),
                (None, Some(n)) => custom.push(n.to_string()),
                (None, None) => {}
            }
        }
        Some(VrmExpressions {
            version: "0.x",
            presets,
            custom,
        })
    }
}
