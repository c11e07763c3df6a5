//! Agent styles: each agent its own manner of expression, without touching
//! the rule tables (the paper's section 6: the membership functions'
//! effect on the *manner*, and agents with "slightly different ways of
//! expressing an emotion state").
//!
//! A style acts around the rules:
//!
//! - **before** them, per emotion `e` with mood `m_e`, gain `g_e` and gamma
//!   `γ_e`, the rules see `min(1, g_e · min(1, x + m_e))^γ_e`: the gain
//!   and gamma move where "low", "medium" and "high" begin; the mood is a
//!   slow baseline under every state (a timeline's emotions decay toward
//!   it, not to 0);
//! - **in** mode selection: its threshold, and its blend policy (`smooth`,
//!   the default cross-fade; `top-two`, the paper's hard switch; `single`,
//!   the strongest emotion alone);
//! - **after** them, per muscle `k` with gain `G_k` and ceiling `C_k`:
//!   `min(C_k, G_k · c)`; and for paired muscles an asymmetry `a_k` in
//!   `[-1, 1]`: the left side `min(1, c (1 + a_k))`, the right
//!   `min(1, c (1 - a_k))` (the FMCV itself stays the two sides' mean
//!   before clamping);
//! - **in time:** in timelines the shown emotions follow the timeline's
//!   through a lag, rising with time constant `rise` and falling with
//!   `fall` seconds (0: at once);
//! - **in the living face:** scales of the blink rate and of the gaze and
//!   head amplitudes.
//!
//! The neutral values (gain 1, gamma 1, mood 0, ceiling 1, asymmetry 0,
//! lag 0, scales 1, the caller's threshold and policy) make the `paper`
//! style, which changes nothing: a system with it is the system without.

use std::path::Path;

mod file;
pub mod fit;

use crate::source::FileError;
use crate::Selection;
use model::{Esv, Fmcv};

/// An emotion's input shaping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmotionStyle {
    pub gain: f64,
    pub gamma: f64,
    /// A baseline added before the gain.
    pub mood: f64,
    /// The peaks of its five intensity sets (very low .. very high), in
    /// place of the rule base's: strictly increasing in [0, 1]. The sets
    /// are a partition (their degrees sum to 1): triangles between
    /// neighbouring peaks, very low 1 below the first, very high 1 above
    /// the last. `None`: the rule base's sets.
    pub breakpoints: Option<[f64; 5]>,
}

impl EmotionStyle {
    /// The five intensity sets of `breakpoints`, named as `names` (a
    /// rule base's five).
    pub fn sets(breakpoints: &[f64; 5], names: &[&str; 5]) -> Vec<fuzzy::Term> {
        let p = breakpoints;
        vec![
            fuzzy::Term::trapezoid(names[0], -2.0, -1.0, p[0], p[1]),
            fuzzy::Term::triangle(names[1], p[0], p[1], p[2]),
            fuzzy::Term::triangle(names[2], p[1], p[2], p[3]),
            fuzzy::Term::triangle(names[3], p[2], p[3], p[4]),
            fuzzy::Term::trapezoid(names[4], p[3], p[4], 2.0, 3.0),
        ]
    }
}

/// A muscle's output shaping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleStyle {
    pub gain: f64,
    pub ceiling: f64,
    /// Left over right, in `[-1, 1]` (paired muscles only).
    pub asymmetry: f64,
}

/// How mode selection combines emotions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Policy {
    /// The smooth cross-fade ([`Selection::SMOOTH`]).
    Smooth,
    /// The paper's top two, hard switched ([`Selection::StrictPaper`]).
    TopTwo,
    /// The strongest emotion alone ([`Selection::Single`]).
    Single,
}

impl Policy {
    pub const NAMES: [&'static str; 3] = ["smooth", "top-two", "single"];

    pub fn id(self) -> &'static str {
        match self {
            Policy::Smooth => "smooth",
            Policy::TopTwo => "top-two",
            Policy::Single => "single",
        }
    }

    pub fn selection(self) -> Selection {
        match self {
            Policy::Smooth => Selection::SMOOTH,
            Policy::TopTwo => Selection::StrictPaper,
            Policy::Single => Selection::Single,
        }
    }
}

/// An agent's style (see the module's docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    pub name: String,
    pub emotions: [EmotionStyle; 6],
    pub muscles: [MuscleStyle; 18],
    /// Mode selection's threshold, when the style sets it.
    pub threshold: Option<f64>,
    /// The blend policy, when the style sets it.
    pub policy: Option<Policy>,
    /// Time constants (seconds) of the shown emotions' rise and fall in
    /// timelines.
    pub rise: f64,
    pub fall: f64,
    /// Scales of the living face's blink rate and of its gaze and head
    /// amplitudes.
    pub blink_rate: f64,
    pub amplitude: f64,
}

const NEUTRAL_EMOTION: EmotionStyle = EmotionStyle {
    gain: 1.0,
    gamma: 1.0,
    mood: 0.0,
    breakpoints: None,
};
const NEUTRAL_MUSCLE: MuscleStyle = MuscleStyle {
    gain: 1.0,
    ceiling: 1.0,
    asymmetry: 0.0,
};

/// The built-in styles' names, `paper` first.
pub const BUILT_IN_STYLES: [&str; 4] = ["paper", "expressive", "reserved", "wry"];

impl Style {
    /// The identity: today's output exactly.
    pub fn paper() -> Style {
        Style {
            name: "paper".into(),
            emotions: [NEUTRAL_EMOTION; 6],
            muscles: [NEUTRAL_MUSCLE; 18],
            threshold: None,
            policy: None,
            rise: 0.0,
            fall: 0.0,
            blink_rate: 1.0,
            amplitude: 1.0,
        }
    }

    /// A built-in style by name ([`BUILT_IN_STYLES`]).
    pub fn built_in(name: &str) -> Option<Style> {
        let text = match name {
            "paper" => return Some(Style::paper()),
            "expressive" => include_str!("style/expressive.toml"),
            "reserved" => include_str!("style/reserved.toml"),
            "wry" => include_str!("style/wry.toml"),
            _ => return None,
        };
        Some(Style::parse(text, name).expect("the built-in styles parse"))
    }

    /// Whether this style changes nothing.
    pub fn is_identity(&self) -> bool {
        let paper = Style::paper();
        Style {
            name: paper.name.clone(),
            ..self.clone()
        } == paper
    }

    /// Whether it changes anything before or after the rules (not only
    /// selection, time or the living face).
    fn shapes(&self) -> bool {
        self.emotions.iter().any(|e| *e != NEUTRAL_EMOTION)
            || self.muscles.iter().any(|m| *m != NEUTRAL_MUSCLE)
    }

    /// The ESV the rules see.
    pub fn pre(&self, esv: &Esv) -> Esv {
        if !self.shapes() {
            return *esv;
        }
        let v = esv.values();
        let out: [f64; 6] = std::array::from_fn(|i| {
            let s = self.emotions[i];
            let x = (v[i] + s.mood).min(1.0);
            (s.gain * x).min(1.0).powf(s.gamma).clamp(0.0, 1.0)
        });
        Esv::new(out).unwrap_or(*esv)
    }

    /// Both sides (left, right) of each muscle of `shown`, an FMCV after
    /// the style ([`Style::post`]): the asymmetry moves each paired
    /// muscle's sides apart; unpaired ones and the jaw keep one value.
    pub fn sides(&self, shown: &Fmcv) -> [(f64, f64); 18] {
        let v = shown.values();
        std::array::from_fn(|k| {
            let (c, a) = (v[k], self.muscles[k].asymmetry);
            (
                (c * (1.0 + a)).clamp(0.0, 1.0),
                (c * (1.0 - a)).clamp(0.0, 1.0),
            )
        })
    }

    /// The FMCV after the style: each muscle's gain and ceiling (the
    /// asymmetry moves the sides, [`Style::sides`], not their mean).
    pub fn post(&self, fmcv: &Fmcv) -> Fmcv {
        if !self.shapes() {
            return *fmcv;
        }
        let v = fmcv.values();
        let out: [f64; 18] = std::array::from_fn(|k| {
            let s = self.muscles[k];
            (s.gain * v[k]).min(s.ceiling).clamp(0.0, 1.0)
        });
        Fmcv::new(out).unwrap_or(*fmcv)
    }

    /// Whether any paired muscle is asymmetric.
    pub fn is_asymmetric(&self) -> bool {
        self.muscles.iter().any(|m| m.asymmetry != 0.0)
    }

    /// One step of the shown emotions' lag: from `shown` toward `target`
    /// over `dt` seconds.
    pub fn lag(&self, shown: &Esv, target: &Esv, dt: f64) -> Esv {
        if self.rise == 0.0 && self.fall == 0.0 {
            return *target;
        }
        let (s, t) = (shown.values(), target.values());
        let out: [f64; 6] = std::array::from_fn(|i| {
            let tau = if t[i] > s[i] { self.rise } else { self.fall };
            if tau <= 0.0 || dt <= 0.0 {
                t[i]
            } else {
                s[i] + (t[i] - s[i]) * (1.0 - (-dt / tau).exp())
            }
        });
        Esv::new(out.map(|x| x.clamp(0.0, 1.0))).unwrap_or(*target)
    }

    /// Reads a style file, or a built-in by name.
    pub fn load(name_or_path: &str) -> Result<Style, FileError> {
        if let Some(s) = Style::built_in(name_or_path) {
            return Ok(s);
        }
        let path = Path::new(name_or_path);
        if !path.exists() && !name_or_path.contains(['/', '.']) {
            return Err(FileError::new(
                name_or_path,
                0,
                0,
                format!(
                    "no such style: give a style file (TOML) or a built-in name ({})",
                    BUILT_IN_STYLES.join(", ")
                ),
            ));
        }
        let (file, text) = FileError::read(path)?;
        let stem = path
            .file_stem()
            .map_or("style".into(), |s| s.to_string_lossy().to_string());
        let mut s = Style::parse(&text, &file)?;
        if s.name.is_empty() {
            s.name = stem;
        }
        Ok(s)
    }

    /// Parses a style file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Style, FileError> {
        file::parse(text, file)
    }

    /// The style as a file to start from: every parameter, the neutral
    /// ones included, with what each does.
    pub fn to_toml(&self) -> String {
        file::write(self)
    }
}
