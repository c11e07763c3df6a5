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
            arkit: self.shown.sides.is_some().then(|| self.shown.arkit()),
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

/// Every emotion of `set`: the six, then the declared.
pub fn declared_list(set: &expression::EmotionSet) -> Vec<DeclaredJson<'_>> {
    let mut rows: Vec<DeclaredJson> = expression::Emotion::ALL
        .iter()
        .enumerate()
        .map(|(i, e)| DeclaredJson {
            name: e.id(),
            basic: true,
            holds: expression::emotions::BASIC_HOLDS[i]
                .iter()
                .map(|r| r.id())
                .collect(),
            side: None,
        })
        .collect();
    for d in &set.declared {
        rows.push(DeclaredJson {
            name: &d.name,
            basic: false,
            holds: d.holds.iter().map(|r| r.id()).collect(),
            side: d.side.map(|s| match s {
                expression::bml::Side::Left => "left",
                expression::bml::Side::Right => "right",
            }),
        });
    }
    rows
}
