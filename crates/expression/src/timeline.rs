//! Emotions over time: ESV keyframes with an interpolation per segment,
//! and emotion episodes in the attack / sustain / decay form; and the
//! living face's events (gaze, head, blinks, conversational state: see
//! `timeline/live.rs`).
//!
//! A timeline is a TOML file:
//!
//! ```toml
//! duration = 6.0              # optional; default: the last key or episode end
//!
//! [[key]]
//! time = 0.0
//! happiness = 0.0
//! interp = "ease-in-out"      # to the next key of each emotion: linear (default), ease-in-out, hold
//!
//! [[key]]
//! time = 2.0
//! happiness = 0.8
//!
//! [[episode]]
//! emotion = "surprise"
//! onset = 3.0                 # starts rising
//! apex = 3.3                  # reaches `peak`
//! offset = 4.0                # starts decaying
//! end = 5.0                   # back to 0 (optional; default offset + (apex - onset))
//! peak = 0.9
//! ```
//!
//! Each emotion's keyframe curve uses only the keys that name it: before
//! the first it holds the first value, after the last the last; an emotion
//! no key names is 0. An `interp` on a key shapes the segment from it to
//! the next key naming that emotion. An episode rises with ease-in-out from
//! 0 at `onset` to `peak` at `apex`, stays until `offset` and falls back to
//! 0 at `end`; where an episode and the keyframes both give a value, the
//! larger counts.
//!
//! Keys and episodes may also name a declared emotion beyond the six
//! (`pain = 0.6`, `emotion = "contempt"`: see [`crate::EmotionSet`]) when
//! the timeline is read with that set's names ([`Timeline::parse_with`]);
//! its curve follows the same rules, and [`Timeline::sample_declared`]
//! gives it.

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::behaviour::Script;
use crate::source::FileError;
use model::{Emotion, Esv};

mod live;
pub use live::GAZE_TARGETS;

/// How a segment between two keys is shaped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Interp {
    #[default]
    Linear,
    /// Smoothstep: slow out of the first key, slow into the second.
    EaseInOut,
    /// The first key's value until the next key.
    Hold,
}

impl Interp {
    fn shape(self, u: f64) -> f64 {
        match self {
            Interp::Linear => u,
            Interp::EaseInOut => u * u * (3.0 - 2.0 * u),
            Interp::Hold => 0.0,
        }
    }
}

/// One keyframe: a time and the emotions it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyframe {
    pub time: f64,
    pub values: [Option<f64>; 6],
    pub interp: Interp,
    /// Declared emotions it sets: (index in [`Timeline::declared`], value).
    pub extra: Vec<(usize, f64)>,
}

/// An emotion episode: attack from `onset` to `apex`, sustain to
/// `offset`, decay to `end`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    pub emotion: Emotion,
    pub onset: f64,
    pub apex: f64,
    pub offset: f64,
    pub end: f64,
    pub peak: f64,
}

impl Episode {
    pub fn value(&self, t: f64) -> f64 {
        let ease = |u: f64| {
            let u = u.clamp(0.0, 1.0);
            u * u * (3.0 - 2.0 * u)
        };
        if t <= self.onset || t >= self.end {
            0.0
        } else if t < self.apex {
            self.peak * ease((t - self.onset) / (self.apex - self.onset))
        } else if t <= self.offset {
            self.peak
        } else {
            self.peak * (1.0 - ease((t - self.offset) / (self.end - self.offset)))
        }
    }
}

/// An episode of a declared emotion: `episode`'s times and peak (its
/// `emotion` field is unused) for [`Timeline::declared`]`[emotion]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeclaredEpisode {
    pub emotion: usize,
    pub episode: Episode,
}

/// A parsed timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    pub keys: Vec<Keyframe>,
    pub episodes: Vec<Episode>,
    /// Seconds; 0 for a still (keys at time 0 only: one frame).
    pub duration: f64,
    /// The living face's events (`[[gaze]]`, `[[head]]`, `[[blink]]`,
    /// `[[state]]`; see `timeline/live.rs`).
    pub script: Script,
    /// The declared emotions beyond the six that keys or episodes name, in
    /// the order they first appear.
    pub declared: Vec<String>,
    pub declared_episodes: Vec<DeclaredEpisode>,
}

/// A problem in a timeline file, with its place.
pub type TimelineError = FileError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTimeline {
    duration: Option<Spanned<f64>>,
    #[serde(default)]
    key: Vec<Spanned<RawKey>>,
    #[serde(default)]
    episode: Vec<Spanned<RawEpisode>>,
    #[serde(default)]
    gaze: Vec<Spanned<live::RawGaze>>,
    #[serde(default)]
    head: Vec<Spanned<live::RawHead>>,
    #[serde(default)]
    blink: Vec<Spanned<live::RawBlink>>,
    #[serde(default)]
    state: Vec<Spanned<live::RawState>>,
}

#[derive(Deserialize)]
struct RawKey {
    time: Spanned<f64>,
    #[serde(default)]
    interp: Interp,
    sadness: Option<Spanned<f64>>,
    happiness: Option<Spanned<f64>>,
    anger: Option<Spanned<f64>>,
    fear: Option<Spanned<f64>>,
    disgust: Option<Spanned<f64>>,
    surprise: Option<Spanned<f64>>,
    /// Any other field: a declared emotion, else an error.
    #[serde(flatten)]
    other: std::collections::BTreeMap<String, toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEpisode {
    emotion: Spanned<String>,
    onset: Spanned<f64>,
    apex: Spanned<f64>,
    offset: Spanned<f64>,
    end: Option<Spanned<f64>>,
    peak: Spanned<f64>,
}

struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, span: Range<usize>, field: String, message: impl Into<String>) -> TimelineError {
        FileError::at(self.file, self.text, span.start, field, message)
    }

    fn intensity(&self, v: &Spanned<f64>, field: String) -> Result<f64, TimelineError> {
        let x = *v.get_ref();
        if x.is_finite() && (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                field,
                format!("{x} is out of range; an intensity is in [0, 1]"),
            ))
        }
    }

    fn time(&self, v: &Spanned<f64>, field: String) -> Result<f64, TimelineError> {
        let x = *v.get_ref();
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                field,
                format!("{x} is not a time; expected seconds >= 0"),
            ))
        }
    }
}

impl Timeline {
    /// Reads a timeline file.
    pub fn load(path: &Path) -> Result<Timeline, TimelineError> {
        let (file, text) = FileError::read(path)?;
        Timeline::parse(&text, &file)
    }

    /// Parses timeline text; `file` names it in errors. Keys and episodes
    /// name the six only ([`Timeline::parse_with`] takes more).
    pub fn parse(text: &str, file: &str) -> Result<Timeline, TimelineError> {
        Timeline::parse_with(text, file, &[])
    }

    /// Reads a timeline file whose keys and episodes may also name the
    /// emotions `declared` (beyond the six; see [`crate::EmotionSet::names`]).
    pub fn load_with(path: &Path, declared: &[&str]) -> Result<Timeline, TimelineError> {
        let (file, text) = FileError::read(path)?;
        Timeline::parse_with(&text, &file, declared)
    }

    /// [`Timeline::parse`], where keys and episodes may also name the
    /// emotions `declared` (the six among them are ignored).
    pub fn parse_with(
        text: &str,
        file: &str,
        declared: &[&str],
    ) -> Result<Timeline, TimelineError> {
        let cx = Ctx { file, text };
        let known = |name: &str| -> Option<&str> {
            declared
                .iter()
                .copied()
                .find(|d| *d == name && name.parse::<Emotion>().is_err())
        };
        let expected = || {
            let mut names: Vec<&str> = Emotion::ALL.iter().map(|e| e.id()).collect();
            names.extend(declared.iter().filter(|d| d.parse::<Emotion>().is_err()));
            names.join(", ")
        };
        let mut used: Vec<String> = Vec::new();
        let mut index_of = |name: &str| match used.iter().position(|u| u == name) {
            Some(i) => i,
            None => {
                used.push(name.to_string());
                used.len() - 1
            }
        };
        let raw: RawTimeline = toml::from_str(text).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            cx.err(span, String::new(), e.message().trim().to_string())
        })?;
        let mut keys = Vec::new();
        let mut last: Option<f64> = None;
        for (k, key) in raw.key.iter().enumerate() {
            let key = key.get_ref();
            let time = cx.time(&key.time, format!("key[{k}].time"))?;
            if let Some(prev) = last {
                if time <= prev {
                    return Err(cx.err(
                        key.time.span(),
                        format!("key[{k}].time"),
                        format!("time goes backwards: {time} after {prev}; keys must be in increasing time"),
                    ));
                }
            }
            last = Some(time);
            let fields = [
                &key.sadness,
                &key.happiness,
                &key.anger,
                &key.fear,
                &key.disgust,
                &key.surprise,
            ];
            let mut values = [None; 6];
            for (i, f) in fields.iter().enumerate() {
                if let Some(v) = f {
                    values[i] = Some(cx.intensity(v, format!("key[{k}].{}", Emotion::ALL[i]))?);
                }
            }
            let mut extra = Vec::new();
            for (name, value) in &key.other {
                let span = raw.key[k].span();
                let at = field_at(text, span.clone(), name);
                if known(name).is_none() {
                    return Err(cx.err(
                        at..at,
                        format!("key[{k}].{}", crate::source::cut(name)),
                        format!(
                            "unknown field `{}`; a key takes time, interp and emotions: {}",
                            crate::source::cut(name),
                            expected()
                        ),
                    ));
                }
                let x = value
                    .as_float()
                    .or_else(|| value.as_integer().map(|i| i as f64));
                let x = match x {
                    Some(x) if x.is_finite() && (0.0..=1.0).contains(&x) => x,
                    _ => {
                        return Err(cx.err(
                            at..at,
                            format!("key[{k}].{name}"),
                            format!("{value} is no intensity; an intensity is a number in [0, 1]"),
                        ))
                    }
                };
                extra.push((index_of(name), x));
            }
            keys.push(Keyframe {
                time,
                values,
                interp: key.interp,
                extra,
            });
        }
        let mut episodes = Vec::new();
        let mut declared_episodes = Vec::new();
        for (k, ep) in raw.episode.iter().enumerate() {
            let ep = ep.get_ref();
            let name = ep.emotion.get_ref();
            let (emotion, extra) = match name.parse::<Emotion>() {
                Ok(e) => (e, None),
                Err(_) if known(name).is_some() => (Emotion::Sadness, Some(index_of(name))),
                Err(_) => {
                    return Err(cx.err(
                        ep.emotion.span(),
                        format!("episode[{k}].emotion"),
                        format!(
                            "unknown emotion `{}`; expected one of {}",
                            crate::source::cut(name),
                            expected()
                        ),
                    ))
                }
            };
            let onset = cx.time(&ep.onset, format!("episode[{k}].onset"))?;
            let apex = cx.time(&ep.apex, format!("episode[{k}].apex"))?;
            let offset = cx.time(&ep.offset, format!("episode[{k}].offset"))?;
            let end = match &ep.end {
                Some(e) => cx.time(e, format!("episode[{k}].end"))?,
                None => offset + (apex - onset),
            };
            if !end.is_finite() {
                return Err(cx.err(
                    ep.offset.span(),
                    format!("episode[{k}].end"),
                    format!("the episode's end, offset + (apex - onset) = {offset} + ({apex} - {onset}), is too large to represent; give smaller times or an explicit end"),
                ));
            }
            let order = |v: &Spanned<f64>, name: &str, x: f64, before: &str, y: f64| {
                if x < y {
                    Err(cx.err(
                        v.span(),
                        format!("episode[{k}].{name}"),
                        format!("time goes backwards: {name} {x} is before {before} {y}; expected onset <= apex <= offset <= end"),
                    ))
                } else {
                    Ok(())
                }
            };
            order(&ep.apex, "apex", apex, "onset", onset)?;
            order(&ep.offset, "offset", offset, "apex", apex)?;
            if let Some(e) = &ep.end {
                order(e, "end", end, "offset", offset)?;
            }
            let peak = cx.intensity(&ep.peak, format!("episode[{k}].peak"))?;
            let episode = Episode {
                emotion,
                onset,
                apex,
                offset,
                end,
                peak,
            };
            match extra {
                None => episodes.push(episode),
                Some(emotion) => declared_episodes.push(DeclaredEpisode { emotion, episode }),
            }
        }
        let script = live::script(&cx, &raw.gaze, &raw.head, &raw.blink, &raw.state)?;
        let natural = keys
            .last()
            .map(|k| k.time)
            .into_iter()
            .chain(episodes.iter().map(|e| e.end))
            .chain(declared_episodes.iter().map(|e| e.episode.end))
            .chain([live::end(&script)])
            .fold(0.0, f64::max);
        let duration = match &raw.duration {
            Some(d) => {
                let x = *d.get_ref();
                if !(x.is_finite() && x > 0.0) {
                    return Err(cx.err(
                        d.span(),
                        "duration".into(),
                        format!("{x} is not a duration; expected seconds > 0"),
                    ));
                }
                x
            }
            None => natural,
        };
        // A timeline of keys at 0 only is a still pose: one frame.
        if duration <= 0.0 && keys.is_empty() {
            return Err(cx.err(
                0..0,
                String::new(),
                "the timeline is empty: add [[key]], [[episode]], [[gaze]], [[head]], [[blink]] or [[state]] tables, or a duration",
            ));
        }
        Ok(Timeline {
            keys,
            episodes,
            duration,
            script,
            declared: used,
            declared_episodes,
        })
    }

    /// The keyframe curve at `t` of the emotion whose value in a key
    /// `value` reads: over the keys that name it, the first value before
    /// them, the last after, interpolated between; 0 if none names it.
    fn curve(&self, t: f64, value: impl Fn(&Keyframe) -> Option<f64>) -> f64 {
        let mut prev: Option<(&Keyframe, f64)> = None;
        for k in &self.keys {
            let Some(v) = value(k) else { continue };
            if k.time >= t {
                return match prev {
                    None => v,
                    Some(_) if k.time == t => v,
                    Some((p, a)) => {
                        let u = (t - p.time) / (k.time - p.time);
                        a + (v - a) * p.interp.shape(u)
                    }
                };
            }
            prev = Some((k, v));
        }
        prev.map_or(0.0, |p| p.1)
    }

    /// The keyframe value of emotion `i` at `t`.
    fn key_value(&self, i: usize, t: f64) -> f64 {
        self.curve(t, |k| k.values[i])
    }

    /// The value of declared emotion `d` (in [`Timeline::declared`]) at
    /// `t`, by the same rules as the six's.
    fn declared_value(&self, d: usize, t: f64) -> f64 {
        let mut x = self.curve(t, |k| k.extra.iter().find(|e| e.0 == d).map(|e| e.1));
        for ep in self.declared_episodes.iter().filter(|e| e.emotion == d) {
            x = x.max(ep.episode.value(t));
        }
        x.clamp(0.0, 1.0)
    }

    /// Each declared emotion's intensity at `t` seconds, in
    /// [`Timeline::declared`] order.
    pub fn sample_declared(&self, t: f64) -> Vec<(String, f64)> {
        (0..self.declared.len())
            .map(|d| (self.declared[d].clone(), self.declared_value(d, t)))
            .collect()
    }

    /// The ESV at time `t` seconds.
    pub fn sample(&self, t: f64) -> Esv {
        let mut v = [0.0; 6];
        for (i, slot) in v.iter_mut().enumerate() {
            let mut x = self.key_value(i, t);
            for ep in &self.episodes {
                if ep.emotion.index() == i {
                    x = x.max(ep.value(t));
                }
            }
            *slot = x.clamp(0.0, 1.0);
        }
        Esv::new(v).expect("timeline values are validated intensities")
    }

    /// How many frames [`Timeline::frame_times`] gives at `fps`, as a
    /// float so that no duration can overflow it (check it against a
    /// limit before sampling).
    pub fn frame_count(&self, fps: f64) -> f64 {
        (self.duration * fps + 1e-9).floor() + 1.0
    }

    /// Frame times `k / fps` from 0 up to the duration (included when it
    /// falls on a frame). At most `limit` of them: a caller checks
    /// [`Timeline::frame_count`] first; this only keeps an unchecked call
    /// from allocating without bound.
    pub fn frame_times_up_to(&self, fps: f64, limit: usize) -> Vec<f64> {
        let n = self.frame_count(fps).min(limit as f64) as usize;
        (0..n).map(|k| k as f64 / fps).collect()
    }

    /// [`Timeline::frame_times_up_to`] with no limit beyond memory: for
    /// timelines whose length is known to be small.
    pub fn frame_times(&self, fps: f64) -> Vec<f64> {
        self.frame_times_up_to(fps, usize::MAX)
    }
}

/// Where field `name` of the table at `span` begins in `text` (the
/// table's start when it cannot be told): the line in the span that
/// starts with the name and an `=`.
fn field_at(text: &str, span: Range<usize>, name: &str) -> usize {
    // The span may end at the table's header: read on to the next one.
    let start = span.start.min(text.len());
    let Some(body) = text.get(start..) else {
        return start;
    };
    let mut offset = start;
    for (n, line) in body.split_inclusive('\n').enumerate() {
        let trimmed = line.trim_start();
        let lead = line.len() - trimmed.len();
        if n > 0 && offset >= span.end && trimmed.starts_with('[') {
            break;
        }
        let key = trimmed.trim_start_matches('"');
        if let Some(rest) = key.strip_prefix(name) {
            if rest.trim_start_matches('"').trim_start().starts_with('=') {
                return offset + lead;
            }
        }
        offset += line.len();
    }
    start
}
