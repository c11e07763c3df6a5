//! A face of the declared emotions ([`expression::Shown`]) as JSON:
//! `{"mode": "blend", "emotions": ["contempt", "happiness"], "fmcv": {...},
//! "sides": {...}}`, with `au` and `arkit` as `--output` selects.

use serde::ser::{Serialize, SerializeMap, Serializer};

use super::{Outputs, Retargeted, Sides};

pub struct ShownJson<'a> {
    pub shown: &'a expression::Shown,
    pub sel: Outputs,
}

impl Serialize for ShownJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("mode", self.shown.mode)?;
        map.serialize_entry("emotions", &self.shown.emotions)?;
        Retargeted {
            fmcv: &self.shown.fmcv,
            sel: self.sel,
            arkit: None,
        }
        .entries(&mut map)?;
        if let Some(sides) = &self.shown.sides {
            map.serialize_entry("sides", &Sides(sides))?;
        }
        map.end()
    }
}

/// `fuzzyface emotions list --json`: each emotion's name, whether it is
/// one of the paper's six, and the regions it holds in a blend.
#[derive(serde::Serialize)]
pub struct DeclaredJson<'a> {
    pub name: &'a str,
    pub basic: bool,
    pub holds: Vec<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side: Option<&'static str>,
}
