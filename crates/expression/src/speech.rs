//! Speech on the emotional face: visemes, a viseme track with
//! co-articulation, and the rule that combines speech with the emotion's
//! FMCV.
//!
//! The visemes are the 15 of the MPEG-4 / Oculus lip-sync set, each a
//! preset of the mouth muscles and the jaw. A track is a text file of
//! `time viseme` lines (seconds, increasing; `#` starts a comment):
//!
//! ```text
//! 0.00 sil
//! 0.20 PP
//! 0.30 aa
//! 0.52 sil
//! ```
//!
//! Each viseme holds from its time to the next line's (the last for
//! [`LAST_VISEME_SECONDS`]). Co-articulation follows Cohen and Massaro's
//! dominance idea: at time `t` the mouth is the average of the presets
//! weighted by `exp(-((t - c_k) / (h_k + 0.05))^2)`, with `c_k` the middle
//! and `h_k` half the length of viseme `k`, so neighbouring visemes shade
//! into each other instead of switching. Speech fades in over
//! [`SPEECH_FADE_SECONDS`] before the first viseme and out after the last.
//!
//! Without a track, [`VisemeTrack::from_text`] reads English text into one
//! by spelling rules at a steady rate (see `speech/text.rs`).
//!
//! [`combine`] then gives, per muscle, with `w` the speech weight:
//!
//! | muscles | rule |
//! |---|---|
//! | brows and lids: m8, m9, m12-m17 | the emotion's value, exactly |
//! | articulators: m4 risorius, m5 depressor labii, m6 mentalis, m7 orbicularis oris, m11 levator labii superioris, jaw | `(1 - w) emotion + w viseme`: speech owns them |
//! | expressive mouth: m1 zygomatic major, m2 zygomatic minor, m3 triangularis, m10 levator labii nasi | `(1 - w) emotion + w max(emotion, viseme)`: a smile or a frown stays while talking |

use std::path::Path;

mod text;

use crate::source::FileError;
use model::{Fmcv, Muscle};

/// How long the last viseme of a track lasts.
pub const LAST_VISEME_SECONDS: f64 = 0.15;
/// Fade of the speech weight before the first and after the last viseme.
pub const SPEECH_FADE_SECONDS: f64 = 0.1;

macro_rules! visemes {
    ($($v:ident = $id:literal, $example:literal, [$($m:ident = $x:expr),*];)*) => {
        /// A mouth shape of speech.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Viseme { $($v),* }

        impl Viseme {
            pub const ALL: [Viseme; 15] = [$(Viseme::$v),*];

            /// The name used in track files.
            pub fn id(self) -> &'static str {
                match self { $(Viseme::$v => $id),* }
            }

            /// Sounds the viseme stands for.
            pub fn example(self) -> &'static str {
                match self { $(Viseme::$v => $example),* }
            }

            /// Mouth-muscle and jaw values; every other muscle is 0.
            pub fn preset(self) -> Fmcv {
                let mut v = [0.0; 18];
                match self {
                    $(Viseme::$v => { $(v[Muscle::$m.index()] = $x;)* })*
                }
                Fmcv::new(v).expect("presets are in [0, 1]")
            }
        }
    };
}

visemes! {
    Sil = "sil", "silence", [];
    Pp = "PP", "p, b, m", [OrbicularisOris = 0.55, Mentalis = 0.25];
    Ff = "FF", "f, v", [Mentalis = 0.45, LevatorLabiiSuperioris = 0.35, Jaw = 0.08];
    Th = "TH", "th", [Jaw = 0.2, LevatorLabiiSuperioris = 0.2, Risorius = 0.1];
    Dd = "DD", "t, d", [Jaw = 0.22, Risorius = 0.15, LevatorLabiiSuperioris = 0.1];
    Kk = "kk", "k, g", [Jaw = 0.3, Risorius = 0.12];
    Ch = "CH", "ch, j, sh", [OrbicularisOris = 0.5, LevatorLabiiSuperioris = 0.3, Jaw = 0.18];
    Ss = "SS", "s, z", [Jaw = 0.08, Risorius = 0.35, LevatorLabiiSuperioris = 0.15, DepressorLabii = 0.15];
    Nn = "nn", "n, l", [Jaw = 0.2, Risorius = 0.1];
    Rr = "RR", "r", [OrbicularisOris = 0.4, Jaw = 0.15];
    Aa = "aa", "a (father)", [Jaw = 0.75, DepressorLabii = 0.25];
    E = "E", "e (bed)", [Jaw = 0.45, Risorius = 0.45, DepressorLabii = 0.2];
    Ih = "ih", "i (sit, see)", [Jaw = 0.28, Risorius = 0.55, LevatorLabiiSuperioris = 0.1];
    Oh = "oh", "o (dog)", [Jaw = 0.55, OrbicularisOris = 0.55];
    Ou = "ou", "u (too)", [Jaw = 0.25, OrbicularisOris = 0.85];
}

/// The ARKit shapes speech owns while talking: lip rounding, closure and
/// pressing, lip rolls, the tongue. The others come from the spoken FMCV
/// through the emotion's map (`jawOpen` from the jaw, smiles and frowns).
pub const SPEECH_ARKIT: [&str; 8] = [
    "mouthClose",
    "mouthFunnel",
    "mouthPucker",
    "mouthPressLeft",
    "mouthPressRight",
    "mouthRollLower",
    "mouthRollUpper",
    "tongueOut",
];

impl Viseme {
    /// The viseme's values of the [`SPEECH_ARKIT`] shapes (unlisted: 0):
    /// rounded vowels and `RR` funnel and pucker the lips, `CH` funnels
    /// them, bilabials close and press them, `FF` rolls the lower lip under
    /// the teeth, `TH` shows the tongue.
    pub fn arkit(self) -> &'static [(&'static str, f64)] {
        match self {
            Viseme::Pp => &[
                ("mouthClose", 0.4),
                ("mouthPressLeft", 0.5),
                ("mouthPressRight", 0.5),
                ("mouthRollLower", 0.15),
                ("mouthRollUpper", 0.15),
            ],
            Viseme::Ff => &[("mouthRollLower", 0.6)],
            Viseme::Th => &[("tongueOut", 0.3)],
            Viseme::Ch => &[("mouthFunnel", 0.6), ("mouthPucker", 0.3)],
            Viseme::Rr => &[("mouthFunnel", 0.3), ("mouthPucker", 0.4)],
            Viseme::Oh => &[("mouthFunnel", 0.7), ("mouthPucker", 0.3)],
            Viseme::Ou => &[("mouthFunnel", 0.4), ("mouthPucker", 0.9)],
            _ => &[],
        }
    }

    pub fn parse(s: &str) -> Option<Viseme> {
        Viseme::ALL.into_iter().find(|v| v.id() == s)
    }
}

/// How a muscle combines speech with emotion (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combination {
    /// Brows and lids: the emotion only.
    Emotion,
    /// Speech owns the muscle while talking.
    Speech,
    /// The larger of the two while talking.
    Max,
}

pub fn combination(m: Muscle) -> Combination {
    use Muscle::{
        DepressorLabii, Jaw, LevatorLabiiNasi, LevatorLabiiSuperioris, Mentalis, OrbicularisOris,
        Risorius, Triangularis, ZygomaticMajor, ZygomaticMinor,
    };
    match m {
        Risorius | DepressorLabii | Mentalis | OrbicularisOris | LevatorLabiiSuperioris | Jaw => {
            Combination::Speech
        }
        ZygomaticMajor | ZygomaticMinor | Triangularis | LevatorLabiiNasi => Combination::Max,
        _ => Combination::Emotion,
    }
}

/// The emotion's FMCV with speech mixed in at weight `weight` in [0, 1].
pub fn combine(emotion: &Fmcv, speech: &Fmcv, weight: f64) -> Fmcv {
    let w = weight.clamp(0.0, 1.0);
    let mut v = *emotion.values();
    for (m, e) in emotion.iter() {
        let s = speech.get(m);
        v[m.index()] = match combination(m) {
            Combination::Emotion => e,
            Combination::Speech => e + w * (s - e),
            Combination::Max => e + w * (e.max(s) - e),
        };
    }
    Fmcv::new(v).expect("a mix of values in [0, 1] is in [0, 1]")
}

/// A problem in a viseme track file (its `field` is always empty).
pub type VisemeError = FileError;

/// Visemes over time.
#[derive(Debug, Clone, PartialEq)]
pub struct VisemeTrack {
    /// (start time, viseme), increasing in time.
    pub entries: Vec<(f64, Viseme)>,
}

impl VisemeTrack {
    pub fn load(path: &Path) -> Result<VisemeTrack, VisemeError> {
        let (file, text) = FileError::read(path)?;
        VisemeTrack::parse(&text, &file)
    }

    pub fn parse(text: &str, file: &str) -> Result<VisemeTrack, VisemeError> {
        let mut entries: Vec<(f64, Viseme)> = Vec::new();
        for (n, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("");
            let err = |col: usize, message: String| VisemeError {
                file: file.to_string(),
                line: n + 1,
                column: col + 1,
                field: String::new(),
                message,
            };
            let mut words = Vec::new();
            let mut i = 0;
            for w in line.split_whitespace() {
                let at = line[i..].find(w).expect("word is in the line") + i;
                words.push((at, w));
                i = at + w.len();
            }
            if words.is_empty() {
                continue;
            }
            if words.len() != 2 {
                return Err(err(
                    words[0].0,
                    format!(
                        "expected `TIME VISEME`, e.g. `0.25 aa`; found {} field(s)",
                        words.len()
                    ),
                ));
            }
            let (tc, tw) = words[0];
            let time: f64 = tw
                .parse()
                .ok()
                .filter(|t: &f64| t.is_finite() && *t >= 0.0)
                .ok_or_else(|| err(tc, format!("`{tw}` is not a time; expected seconds >= 0")))?;
            if let Some(&(prev, _)) = entries.last() {
                if time <= prev {
                    return Err(err(
                        tc,
                        format!("time goes backwards: {time} after {prev}; lines must be in increasing time"),
                    ));
                }
            }
            let (vc, vw) = words[1];
            let v = Viseme::parse(vw).ok_or_else(|| {
                let names: Vec<&str> = Viseme::ALL.iter().map(|v| v.id()).collect();
                err(
                    vc,
                    format!(
                        "unknown viseme `{vw}`; expected one of {}",
                        names.join(", ")
                    ),
                )
            })?;
            entries.push((time, v));
        }
        if entries.is_empty() {
            return Err(VisemeError {
                file: file.to_string(),
                line: 1,
                column: 1,
                field: String::new(),
                message: "the track has no visemes; expected lines like `0.25 aa`".into(),
            });
        }
        Ok(VisemeTrack { entries })
    }

    fn span(&self, k: usize) -> (f64, f64) {
        let start = self.entries[k].0;
        let end = self
            .entries
            .get(k + 1)
            .map_or(start + LAST_VISEME_SECONDS, |e| e.0);
        (start, end)
    }

    /// Where stressed syllables may fall: the start of each vowel viseme
    /// that follows a consonant or silence (seconds, increasing).
    pub fn stresses(&self) -> Vec<f64> {
        let vowel = |v: Viseme| {
            matches!(
                v,
                Viseme::Aa | Viseme::E | Viseme::Ih | Viseme::Oh | Viseme::Ou
            )
        };
        let mut out = Vec::new();
        let mut previous = None;
        for &(t, v) in &self.entries {
            if vowel(v) && !previous.is_some_and(vowel) {
                out.push(t);
            }
            previous = Some(v);
        }
        out
    }

    /// Number of visemes in the track (never 0).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Always false: a track has at least one viseme.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// When the last viseme begins (from text: when the text has been
    /// said, the closing silence).
    pub fn spoken_until(&self) -> f64 {
        self.entries.last().map_or(0.0, |e| e.0)
    }

    /// When speech starts and ends.
    pub fn extent(&self) -> (f64, f64) {
        (self.entries[0].0, self.span(self.entries.len() - 1).1)
    }

    /// Speech weight at `t`: 1 while the track runs, fading over
    /// [`SPEECH_FADE_SECONDS`] before and after.
    pub fn weight(&self, t: f64) -> f64 {
        let (a, b) = self.extent();
        let f = SPEECH_FADE_SECONDS;
        if t < a {
            (1.0 - (a - t) / f).clamp(0.0, 1.0)
        } else if t > b {
            (1.0 - (t - b) / f).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }

    /// The co-articulated mix at `t` of a per-viseme value `of` (the
    /// dominance weights of the module docs, normalised).
    fn blend<const N: usize>(&self, t: f64, of: impl Fn(Viseme) -> [f64; N]) -> [f64; N] {
        let mut acc = [0.0; N];
        let mut total = 0.0;
        for k in 0..self.entries.len() {
            let (s, e) = self.span(k);
            let c = 0.5 * (s + e);
            let h = 0.5 * (e - s) + 0.05;
            let z = (t - c) / h;
            if z.abs() > 6.0 {
                continue;
            }
            let d = (-z * z).exp();
            total += d;
            for (a, v) in acc.iter_mut().zip(of(self.entries[k].1)) {
                *a += d * v;
            }
        }
        if total <= 0.0 {
            // Far from every viseme: the nearest one.
            let k = self.entries.iter().rposition(|e| e.0 <= t).unwrap_or(0);
            return of(self.entries[k].1);
        }
        acc.map(|a| (a / total).clamp(0.0, 1.0))
    }

    /// The co-articulated mouth at `t`.
    pub fn mouth(&self, t: f64) -> Fmcv {
        Fmcv::new(self.blend(t, |v| *v.preset().values()))
            .expect("an average of presets is in [0, 1]")
    }

    /// The co-articulated ARKit mouth shapes at `t`, in
    /// [`ARKIT`](crate::ARKIT) order ([`Viseme::arkit`]; 0 for the shapes
    /// speech does not own).
    pub fn arkit_mouth(&self, t: f64) -> [f64; 52] {
        self.blend(t, |v| {
            let mut out = [0.0; 52];
            for &(name, x) in v.arkit() {
                if let Some(i) = crate::ARKIT.iter().position(|n| *n == name) {
                    out[i] = x;
                }
            }
            out
        })
    }

    /// How much each of the vowels `aa`, `ih`, `ou`, `E` and `oh` shows at
    /// `t`: each viseme's share of the co-articulated mix, times the speech
    /// [`weight`](Self::weight) (what a rig with only vowel shapes, such as
    /// a VRM avatar's `aa`, `ih`, `ou`, `ee` and `oh`, can show of speech).
    pub fn vowels(&self, t: f64) -> [f64; 5] {
        const VOWELS: [Viseme; 5] = [Viseme::Aa, Viseme::Ih, Viseme::Ou, Viseme::E, Viseme::Oh];
        let w = self.weight(t);
        self.blend(t, |v| VOWELS.map(|x| if x == v { 1.0 } else { 0.0 }))
            .map(|x| x * w)
    }

    /// The emotion's FMCV with this track's speech at `t`.
    pub fn apply(&self, emotion: &Fmcv, t: f64) -> Fmcv {
        let w = self.weight(t);
        if w == 0.0 {
            return *emotion;
        }
        combine(emotion, &self.mouth(t), w)
    }
}
