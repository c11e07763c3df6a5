//! Display rules (Ekman and Friesen): what an agent shows is its felt ESV
//! after intensifying, de-intensifying, neutralizing or masking some
//! emotions. A profile is a TOML file of rules applied in order:
//!
//! ```toml
//! # This agent plays anger down by half ...
//! [[rule]]
//! emotion = "anger"
//! kind = "deintensify"
//! factor = 0.5
//!
//! # ... and masks sadness above 0.5 with a smile at 0.4.
//! [[rule]]
//! emotion = "sadness"
//! kind = "mask"
//! above = 0.5
//! with = "happiness"
//! intensity = 0.4
//! ```
//!
//! For felt intensity `e` of the rule's emotion and the gate `g` (1
//! without `above`; with it, 0 below `above - 0.05`, 1 above
//! `above + 0.05`, linear between, so a rule does not switch on with a
//! jump):
//!
//! - `intensify` (factor >= 1): `e + g (min(1, factor e) - e)`
//! - `deintensify` (factor in [0, 1]): `e + g (factor e - e)`
//! - `neutralize`: `(1 - g) e`
//! - `mask`: `(1 - g) e`, and the `with` emotion becomes at least
//!   `g · intensity`.

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::source::FileError;
use model::{Emotion, Esv};

/// Half the width of the soft gate around `above`.
pub const GATE_HALF_WIDTH: f64 = 0.05;

/// What a rule does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DisplayKind {
    Intensify { factor: f64 },
    Deintensify { factor: f64 },
    Neutralize,
    Mask { with: Emotion, intensity: f64 },
}

/// One display rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayRule {
    pub emotion: Emotion,
    pub kind: DisplayKind,
    /// The rule acts on felt intensities above this (soft gate).
    pub above: Option<f64>,
}

/// An agent's display rules, in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisplayRules {
    pub rules: Vec<DisplayRule>,
}

/// A problem in a display-rule file, with its place.
pub type DisplayRuleError = FileError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRules {
    #[serde(default)]
    rule: Vec<Spanned<RawRule>>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "lowercase")]
enum RawKind {
    Intensify,
    Deintensify,
    Neutralize,
    Mask,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRule {
    emotion: Spanned<String>,
    kind: Spanned<RawKind>,
    factor: Option<Spanned<f64>>,
    above: Option<Spanned<f64>>,
    with: Option<Spanned<String>>,
    intensity: Option<Spanned<f64>>,
}

impl DisplayRules {
    pub fn load(path: &Path) -> Result<DisplayRules, DisplayRuleError> {
        let (file, text) = FileError::read(path)?;
        DisplayRules::parse(&text, &file)
    }

    pub fn parse(text: &str, file: &str) -> Result<DisplayRules, DisplayRuleError> {
        let err = |span: std::ops::Range<usize>, field: String, message: String| {
            FileError::at(file, text, span.start, field, message)
        };
        let raw: RawRules = toml::from_str(text).map_err(|e| {
            err(
                e.span().unwrap_or(0..0),
                String::new(),
                e.message().trim().to_string(),
            )
        })?;
        let emotion = |s: &Spanned<String>, field: String| -> Result<Emotion, DisplayRuleError> {
            s.get_ref().parse().map_err(|_| {
                err(
                    s.span(),
                    field,
                    format!(
                        "unknown emotion `{}`; expected one of sadness, happiness, anger, fear, disgust, surprise",
                        s.get_ref()
                    ),
                )
            })
        };
        let number = |v: &Spanned<f64>, field: String, lo: f64, hi: f64, what: &str| {
            let x = *v.get_ref();
            if x.is_finite() && x >= lo && x <= hi {
                Ok(x)
            } else {
                Err(err(v.span(), field, format!("{x} is out of range; {what}")))
            }
        };
        let mut rules = Vec::new();
        for (k, r) in raw.rule.iter().enumerate() {
            let span = r.span();
            let r = r.get_ref();
            let f = |name: &str| format!("rule[{k}].{name}");
            let e = emotion(&r.emotion, f("emotion"))?;
            let kind_name = match r.kind.get_ref() {
                RawKind::Intensify => "intensify",
                RawKind::Deintensify => "deintensify",
                RawKind::Neutralize => "neutralize",
                RawKind::Mask => "mask",
            };
            let missing = |name: &str| {
                err(
                    span.clone(),
                    f(name),
                    format!("a `{kind_name}` rule needs `{name}`"),
                )
            };
            let unused = |name: &str, s: std::ops::Range<usize>| {
                err(
                    s,
                    f(name),
                    format!("a `{kind_name}` rule takes no `{name}`"),
                )
            };
            let kind = match r.kind.get_ref() {
                RawKind::Intensify | RawKind::Deintensify => {
                    let v = r.factor.as_ref().ok_or_else(|| missing("factor"))?;
                    if let Some(w) = &r.with {
                        return Err(unused("with", w.span()));
                    }
                    if *r.kind.get_ref() == RawKind::Intensify {
                        DisplayKind::Intensify {
                            factor: number(
                                v,
                                f("factor"),
                                1.0,
                                100.0,
                                "intensify takes a factor >= 1",
                            )?,
                        }
                    } else {
                        DisplayKind::Deintensify {
                            factor: number(
                                v,
                                f("factor"),
                                0.0,
                                1.0,
                                "deintensify takes a factor in [0, 1]",
                            )?,
                        }
                    }
                }
                RawKind::Neutralize => {
                    if let Some(v) = &r.factor {
                        return Err(unused("factor", v.span()));
                    }
                    if let Some(w) = &r.with {
                        return Err(unused("with", w.span()));
                    }
                    DisplayKind::Neutralize
                }
                RawKind::Mask => {
                    let w = r.with.as_ref().ok_or_else(|| missing("with"))?;
                    let i = r.intensity.as_ref().ok_or_else(|| missing("intensity"))?;
                    if let Some(v) = &r.factor {
                        return Err(unused("factor", v.span()));
                    }
                    let with = emotion(w, f("with"))?;
                    if with == e {
                        return Err(err(
                            w.span(),
                            f("with"),
                            format!("`{e}` cannot mask itself"),
                        ));
                    }
                    DisplayKind::Mask {
                        with,
                        intensity: number(
                            i,
                            f("intensity"),
                            0.0,
                            1.0,
                            "an intensity is in [0, 1]",
                        )?,
                    }
                }
            };
            if !matches!(r.kind.get_ref(), RawKind::Mask) {
                if let Some(i) = &r.intensity {
                    return Err(unused("intensity", i.span()));
                }
            }
            let above = match &r.above {
                Some(a) => Some(number(
                    a,
                    f("above"),
                    0.0,
                    1.0,
                    "`above` is an intensity in [0, 1]",
                )?),
                None => None,
            };
            rules.push(DisplayRule {
                emotion: e,
                kind,
                above,
            });
        }
        Ok(DisplayRules { rules })
    }

    /// The displayed ESV for a felt one.
    pub fn apply(&self, felt: &Esv) -> Esv {
        let mut v = *felt.values();
        for r in &self.rules {
            let i = r.emotion.index();
            let e = v[i];
            let g = match r.above {
                None => 1.0,
                Some(a) => ((e - a) / (2.0 * GATE_HALF_WIDTH) + 0.5).clamp(0.0, 1.0),
            };
            match r.kind {
                DisplayKind::Intensify { factor } | DisplayKind::Deintensify { factor } => {
                    v[i] = e + g * ((factor * e).min(1.0) - e);
                }
                DisplayKind::Neutralize => v[i] = (1.0 - g) * e,
                DisplayKind::Mask { with, intensity } => {
                    v[i] = (1.0 - g) * e;
                    let j = with.index();
                    v[j] = v[j].max(g * intensity);
                }
            }
        }
        for x in &mut v {
            *x = x.clamp(0.0, 1.0);
        }
        Esv::new(v).expect("display rules keep intensities in [0, 1]")
    }
}
