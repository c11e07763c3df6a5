//! Emotions beyond the six, as data (the paper's section 6: "other
//! emotions besides the universal ones will have to be dealt with").
//!
//! An **emotion set** declares emotions by name. Each has its rules in the
//! rule tables' own format (intensity sets by rows, the muscles' terms by
//! columns, as the paper's Table 2), the face regions it *holds* in a
//! blend, and optionally one side of the face (contempt), the lids' closing
//! and the head's and gaze's turn at full intensity. [`EmotionSet::built_in`]
//! adds pain, contempt, embarrassment, pride and amusement.
//!
//! **Evaluation.** While no declared emotion is above the threshold, the
//! face is the paper's system's, exactly. Otherwise it mixes parts of one
//! or two emotions (`emotions/mix.rs`): the system's own mode selection
//! over all of them (the smooth cross-fade by default, in which a declared
//! emotion fades in over the threshold; the two strongest under the hard
//! switch). One emotion shows by its single-emotion rules; two of the six
//! by their blend table; two with a declared one by the rule that
//! generalises the paper's blends (anger and disgust: anger's brows and
//! eyes, disgust's mouth): **per region, the emotion that holds it**;
//! where both or neither hold a region, the stronger's. The six hold
//! ([`BASIC_HOLDS`]): sadness the brows; happiness the mouth and eyes;
//! anger the brows and eyes; fear the brows and eyes; disgust the mouth;
//! surprise the brows and mouth. A one-sided emotion's muscles move its
//! side only (the FMCV carries the sides' mean); the lids, head and gaze
//! follow the shown declared emotions, scaled by their intensity.

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::bml::Side;

mod explain;
mod mix;

use crate::source::FileError;
use crate::{Motion, Muscle, Region, RuleBase, System};
pub use explain::{
    DeclaredCollection, DeclaredContribution, DeclaredPart, DeclaredSource, ExplainedDeclared,
};
use fuzzy::Engine;
use model::{Emotion, Esv, Fmcv};

/// The regions each of the six holds in a blend, in the paper's order.
pub const BASIC_HOLDS: [&[Region]; 6] = [
    &[Region::Brows],
    &[Region::Mouth, Region::Eyes],
    &[Region::Brows, Region::Eyes],
    &[Region::Brows, Region::Eyes],
    &[Region::Mouth],
    &[Region::Brows, Region::Mouth],
];

/// A declared emotion.
#[derive(Debug, Clone)]
pub struct Declared {
    pub name: String,
    pub holds: Vec<Region>,
    pub side: Option<Side>,
    /// How far the lids close at full intensity (0 to 1).
    pub blink: f64,
    /// The head's yaw, pitch and roll at full intensity, degrees.
    pub head: (f64, f64, f64),
    /// The gaze's yaw and pitch at full intensity, degrees.
    pub gaze: Option<(f64, f64)>,
    engine: Engine,
}

/// The six and the declared emotions.
#[derive(Debug, Clone, Default)]
pub struct EmotionSet {
    pub declared: Vec<Declared>,
}

/// What is felt: the six as an ESV, and each declared emotion's intensity
/// (in [`EmotionSet::declared`] order).
#[derive(Debug, Clone, PartialEq)]
pub struct Felt {
    pub esv: Esv,
    pub extra: Vec<f64>,
}

/// What the face shows for a [`Felt`].
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// `neutral`, `single` or `blend`.
    pub mode: &'static str,
    /// The emotions shown, strongest first.
    pub emotions: Vec<String>,
    pub fmcv: Fmcv,
    /// Each muscle's left and right, where a one-sided emotion is shown.
    pub sides: Option<[(f64, f64); 18]>,
    /// The lids, head and gaze the declared emotions move.
    pub motion: Motion,
}

impl Shown {
    /// `living`, the living face's motion, with the declared emotions'
    /// on it: the lids as closed as either closes them, the head's and the
    /// gaze's turns added.
    pub fn on(&self, living: Motion) -> Motion {
        let m = &self.motion;
        Motion {
            blink: living.blink.max(m.blink),
            head_yaw: living.head_yaw + m.head_yaw,
            head_pitch: living.head_pitch + m.head_pitch,
            head_roll: living.head_roll + m.head_roll,
            gaze_yaw: living.gaze_yaw + m.gaze_yaw,
            gaze_pitch: living.gaze_pitch + m.gaze_pitch,
            ..living
        }
    }

    /// The face's ARKit weights: each side's own where one-sided
    /// ([`crate::arkit_sided`]).
    pub fn arkit(&self) -> [(&'static str, f64); 52] {
        match &self.sides {
            Some(sides) => crate::arkit_sided(&self.fmcv, sides),
            None => crate::arkit(&self.fmcv),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSet {
    #[serde(default)]
    emotion: Vec<Spanned<RawEmotion>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEmotion {
    name: Spanned<String>,
    holds: Spanned<Vec<String>>,
    side: Option<Spanned<String>>,
    blink: Option<Spanned<f64>>,
    head: Option<Spanned<[f64; 3]>>,
    gaze: Option<Spanned<[f64; 2]>>,
    table: Spanned<String>,
}

impl EmotionSet {
    /// pain, contempt, embarrassment, pride and amusement.
    pub fn built_in() -> EmotionSet {
        EmotionSet::parse(include_str!("emotions/extended.toml"), "extended.toml")
            .expect("the built-in emotion set parses")
    }

    /// Reads an emotion set file.
    pub fn load(path: &Path) -> Result<EmotionSet, FileError> {
        let (file, text) = FileError::read(path)?;
        EmotionSet::parse(&text, &file)
    }

    /// Every emotion's name: the six, then the declared.
    pub fn names(&self) -> Vec<&str> {
        Emotion::ALL
            .iter()
            .map(|e| e.id())
            .chain(self.declared.iter().map(|d| d.name.as_str()))
            .collect()
    }

    /// The felt state of `pairs` (any declared name, the six included); an
    /// unknown name is an error that lists the declared ones.
    pub fn felt(&self, pairs: &[(String, f64)]) -> Result<Felt, String> {
        let mut esv = Esv::NEUTRAL;
        let mut extra = vec![0.0; self.declared.len()];
        for (name, x) in pairs {
            if !(x.is_finite() && (0.0..=1.0).contains(x)) {
                return Err(format!(
                    "{name}: {x} is out of range; an intensity is a number in [0, 1]"
                ));
            }
            if let Ok(e) = name.parse::<Emotion>() {
                esv = esv.with(e, *x).map_err(|e| e.to_string())?;
            } else if let Some(k) = self.declared.iter().position(|d| d.name == *name) {
                extra[k] = *x;
            } else {
                return Err(format!(
                    "unknown emotion `{}`; the declared emotions are {}",
                    crate::source::cut(name),
                    self.names().join(", ")
                ));
            }
        }
        Ok(Felt { esv, extra })
    }

    /// The face for `felt` on `system` (see the module's docs).
    pub fn show(&self, system: &System, felt: &Felt) -> Shown {
        let t = system.config().threshold;
        if felt.extra.iter().all(|&x| x <= t) {
            let x = system.evaluate(&felt.esv);
            return Shown {
                mode: x.mode.name(),
                emotions: x.mode.emotion_names(),
                fmcv: x.fmcv,
                sides: None,
                motion: Motion::REST,
            };
        }
        self.mixed(system, felt).1
    }

    /// The parts `felt` mixes, each part's face, and the face.
    fn mixed(&self, system: &System, felt: &Felt) -> (Vec<(mix::Part, mix::PartFace)>, Shown) {
        let config = system.config();
        // The six as a style's input shaping gives them to the rules (and to
        // mode selection), as the system's own path does.
        let seen = system.styled(&felt.esv);
        let values: Vec<f64> = seen.values().iter().chain(&felt.extra).copied().collect();
        let parts: Vec<(mix::Part, mix::PartFace)> =
            mix::parts(&values, config.threshold, config.selection)
                .into_iter()
                .map(|p| {
                    let face = self.part_face(system, &p.emotions);
                    (p, face)
                })
                .collect();
        let mut v = [0.0f64; 18];
        let mut s = [(0.0f64, 0.0f64); 18];
        for (p, f) in &parts {
            for k in 0..18 {
                v[k] += p.weight * f.values[k];
                let (l, r) = f.sides.map_or((f.values[k], f.values[k]), |s| s[k]);
                s[k].0 += p.weight * l;
                s[k].1 += p.weight * r;
            }
        }
        let sides = parts.iter().any(|(_, f)| f.sides.is_some()).then_some(s);
        let mut fmcv = Fmcv::clamped(v);
        if let Some(style) = system.style() {
            fmcv = style.post(&fmcv);
        }
        // The lids, head and gaze follow each declared emotion by its
        // intensity, fading in over the smooth selection's ramp.
        let own = |x: f64| match config.selection {
            crate::Selection::Smooth { ramp, .. } => mix::own(x, config.threshold, ramp),
            _ => f64::from(u8::from(x > config.threshold)),
        };
        let mut motion = Motion::REST;
        let shown_at_all = |i: usize| {
            parts
                .iter()
                .any(|(p, _)| p.emotions.iter().any(|e| e.0 == i))
        };
        for (k, d) in self.declared.iter().enumerate() {
            let x = felt.extra[k];
            if !shown_at_all(6 + k) {
                continue;
            }
            let w = x * own(x);
            motion.blink = (motion.blink + d.blink * w).min(1.0);
            motion.head_yaw += d.head.0 * w;
            motion.head_pitch += d.head.1 * w;
            motion.head_roll += d.head.2 * w;
            if let Some((yaw, pitch)) = d.gaze {
                motion.gaze_yaw += yaw * w;
                motion.gaze_pitch += pitch * w;
            }
        }
        let names = self.names();
        let heaviest =
            parts
                .iter()
                .map(|(p, _)| p)
                .fold(None::<&mix::Part>, |best, p| match best {
                    Some(b) if b.weight >= p.weight => Some(b),
                    _ => Some(p),
                });
        let shown = Shown {
            mode: match heaviest.map(|p| p.emotions.len()) {
                None => "neutral",
                Some(1) => "single",
                Some(_) => "blend",
            },
            emotions: heaviest.map_or(Vec::new(), |p| {
                p.emotions
                    .iter()
                    .map(|&(i, _)| names[i].to_string())
                    .collect()
            }),
            fmcv,
            sides,
            motion,
        };
        (parts, shown)
    }

    /// The regions emotion `i` (among [`EmotionSet::names`]) holds.
    fn holds(&self, i: usize) -> &[Region] {
        if i < 6 {
            BASIC_HOLDS[i]
        } else {
            &self.declared[i - 6].holds
        }
    }

    /// Per muscle, which of the shown emotions (`above`, strongest first,
    /// as (index among the names, intensity)) gives its value: the one
    /// that holds its region, else the stronger.
    fn holders(&self, above: &[(usize, f64)]) -> [usize; 18] {
        let a = above[0].0;
        let mut from = [a; 18];
        if let Some(&(b, _)) = above.get(1) {
            for (k, m) in Muscle::ALL.iter().enumerate() {
                let r = m.region();
                if self.holds(b).contains(&r) && !self.holds(a).contains(&r) {
                    from[k] = b;
                }
            }
        }
        from
    }

    /// The one-emotion engine of emotion `i` among [`EmotionSet::names`]:
    /// the system's single-emotion rules for the six, the set's own for a
    /// declared one.
    fn engine_of<'a>(&'a self, system: &'a System, i: usize) -> &'a Engine {
        if i < 6 {
            system.engine(crate::tables::TableKind::Single(Emotion::ALL[i]))
        } else {
            &self.declared[i - 6].engine
        }
    }

    /// The engine of a shown emotion by name, or of one of the six's blend
    /// tables by its stem (`blend-anger-disgust`; see
    /// [`EmotionSet::explain`]).
    pub fn engine_named<'a>(&'a self, system: &'a System, name: &str) -> Option<&'a Engine> {
        if let Some(kind) = crate::tables::TableKind::all()
            .into_iter()
            .find(|k| k.stem() == name)
        {
            return Some(system.engine(kind));
        }
        let i = self.names().iter().position(|n| *n == name)?;
        Some(self.engine_of(system, i))
    }

    /// Parses an emotion set file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<EmotionSet, FileError> {
        let err = |span: std::ops::Range<usize>, field: String, message: String| {
            FileError::at(file, text, span.start, field, message)
        };
        let raw: RawSet = toml::from_str(text).map_err(|e| {
            err(
                e.span().unwrap_or(0..0),
                String::new(),
                e.message().trim().to_string(),
            )
        })?;
        let rules = RuleBase::embedded();
        let mut set = EmotionSet::default();
        for (n, e) in raw.emotion.iter().enumerate() {
            let e = e.get_ref();
            let f = |k: &str| format!("emotion[{n}].{k}");
            let name = e.name.get_ref().trim().to_string();
            let valid = !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
            if !valid {
                return Err(err(
                    e.name.span(),
                    f("name"),
                    format!(
                        "`{}` is no emotion name; use lowercase letters, digits and _",
                        crate::source::cut(&name)
                    ),
                ));
            }
            if name.parse::<Emotion>().is_ok()
                || set.declared.iter().any(|d| d.name == name)
                || Muscle::parse(&name).is_some()
            {
                return Err(err(
                    e.name.span(),
                    f("name"),
                    format!("`{name}` is declared already (the six are built in)"),
                ));
            }
            let mut holds = Vec::new();
            for h in e.holds.get_ref() {
                let r = [Region::Brows, Region::Eyes, Region::Mouth]
                    .into_iter()
                    .find(|r| r.id() == h)
                    .ok_or_else(|| {
                        err(
                            e.holds.span(),
                            f("holds"),
                            format!(
                                "`{}` is no face region; expected brows, eyes or mouth",
                                crate::source::cut(h)
                            ),
                        )
                    })?;
                holds.push(r);
            }
            let side = match &e.side {
                None => None,
                Some(s) => Some(match s.get_ref().as_str() {
                    "left" => Side::Left,
                    "right" => Side::Right,
                    other => {
                        return Err(err(
                            s.span(),
                            f("side"),
                            format!(
                                "`{}` is no side; expected left or right",
                                crate::source::cut(other)
                            ),
                        ))
                    }
                }),
            };
            let blink = match &e.blink {
                None => 0.0,
                Some(b) if (0.0..=1.0).contains(b.get_ref()) => *b.get_ref(),
                Some(b) => {
                    return Err(err(
                        b.span(),
                        f("blink"),
                        format!(
                            "{} is out of range; the lids' closing is from 0 to 1",
                            b.get_ref()
                        ),
                    ))
                }
            };
            let within = |v: &[f64], lim: f64| v.iter().all(|x| x.is_finite() && x.abs() <= lim);
            let head = match &e.head {
                None => (0.0, 0.0, 0.0),
                Some(h) if within(h.get_ref(), 45.0) => {
                    (h.get_ref()[0], h.get_ref()[1], h.get_ref()[2])
                }
                Some(h) => {
                    return Err(err(
                        h.span(),
                        f("head"),
                        "expected [yaw, pitch, roll] in degrees, each within 45".into(),
                    ))
                }
            };
            let gaze = match &e.gaze {
                None => None,
                Some(g) if within(g.get_ref(), 40.0) => Some((g.get_ref()[0], g.get_ref()[1])),
                Some(g) => {
                    return Err(err(
                        g.span(),
                        f("gaze"),
                        "expected [yaw, pitch] in degrees, each within 40".into(),
                    ))
                }
            };
            // The table's lines: numbered in the file (a `"""` string
            // starts on the line after its quotes).
            let span = e.table.span();
            let quote_line = text[..span.start].matches('\n').count();
            let skip = usize::from(
                text[span.start..].starts_with("\"\"\"\n")
                    || text[span.start..].starts_with("'''\n"),
            );
            let mut errors = Vec::new();
            let what = format!("this table holds the rules for {name}");
            let parsed = crate::tables::parse_rows(
                file,
                &[name.as_str()],
                &what,
                e.table.get_ref(),
                rules.sets(),
                &mut errors,
            );
            if let Some(first) = errors.into_iter().next() {
                let line = if first.line > 0 {
                    first.line + quote_line + skip
                } else {
                    0
                };
                return Err(FileError {
                    line,
                    field: f("table"),
                    ..first
                });
            }
            let (columns, rows) = parsed.expect("no errors, so parsed");
            let engine = crate::system::engine_of(
                rules.sets(),
                &[name.as_str()],
                &columns,
                &rows,
                &name,
                &format!("fuzzyface declared emotion {name}"),
                system_defuzzifier(),
            );
            set.declared.push(Declared {
                name,
                holds,
                side,
                blink,
                head,
                gaze,
                engine,
            });
        }
        Ok(set)
    }
}

/// The declared emotions' defuzzifier: the exact centroid, as the six's
/// default.
fn system_defuzzifier() -> fuzzy::Defuzzifier {
    crate::Config::default().defuzzifier
}
