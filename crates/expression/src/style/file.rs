//! The style file (TOML): reading it, every error at its line and column
//! with the field and what would be valid, and writing a style back out.
//!
//! ```toml
//! name = "expressive"
//! threshold = 0.08            # mode selection's; default: the command's
//! selection = "smooth"        # smooth | top-two | single
//!
//! [emotion.happiness]         # the rules see min(1, gain min(1, x + mood))^gamma
//! gain = 1.3
//! gamma = 0.8
//! mood = 0.0
//! breakpoints = [0.0, 0.2, 0.45, 0.7, 1.0]   # optional: its five intensity sets' peaks
//!
//! [muscle.zygomatic_major]    # min(ceiling, gain c); asymmetry: left over right
//! gain = 1.2
//! ceiling = 1.0
//! asymmetry = 0.0
//!
//! [timing]                    # seconds the shown emotions take to rise and fall
//! rise = 0.2
//! fall = 0.6
//!
//! [liveliness]                # scales of the living face's own motion
//! blink_rate = 1.2
//! amplitude = 1.3
//! ```

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Deserialize;
use toml::Spanned;

use super::{Policy, Style};
use crate::source::FileError;
use model::{Emotion, Muscle};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStyle {
    name: Option<Spanned<String>>,
    threshold: Option<Spanned<f64>>,
    selection: Option<Spanned<String>>,
    #[serde(default)]
    emotion: BTreeMap<String, Spanned<RawEmotion>>,
    #[serde(default)]
    muscle: BTreeMap<String, Spanned<RawMuscle>>,
    timing: Option<RawTiming>,
    liveliness: Option<RawLiveliness>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEmotion {
    gain: Option<Spanned<f64>>,
    gamma: Option<Spanned<f64>>,
    mood: Option<Spanned<f64>>,
    breakpoints: Option<Spanned<Vec<f64>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMuscle {
    gain: Option<Spanned<f64>>,
    ceiling: Option<Spanned<f64>>,
    asymmetry: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTiming {
    rise: Option<Spanned<f64>>,
    fall: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLiveliness {
    blink_rate: Option<Spanned<f64>>,
    amplitude: Option<Spanned<f64>>,
}

/// Each number's range, and what it is for the message.
const GAIN: (f64, f64, &str) = (0.0, 10.0, "a gain from 0 to 10");
const GAMMA: (f64, f64, &str) = (0.1, 10.0, "a gamma from 0.1 to 10");
const MOOD: (f64, f64, &str) = (0.0, 1.0, "a mood intensity from 0 to 1");
const CEILING: (f64, f64, &str) = (0.0, 1.0, "a ceiling from 0 to 1");
const ASYMMETRY: (f64, f64, &str) = (
    -1.0,
    1.0,
    "an asymmetry from -1 (right only) to 1 (left only)",
);
const THRESHOLD: (f64, f64, &str) = (0.0, 0.99, "a threshold from 0 to 0.99");
const LAG: (f64, f64, &str) = (0.0, 60.0, "seconds from 0 to 60");
const SCALE: (f64, f64, &str) = (0.0, 5.0, "a scale from 0 to 5");

pub(crate) fn parse(text: &str, file: &str) -> Result<Style, FileError> {
    let err = |span: std::ops::Range<usize>, field: &str, message: String| {
        FileError::at(file, text, span.start, field.to_string(), message)
    };
    let raw: RawStyle = toml::from_str(text)
        .map_err(|e| err(e.span().unwrap_or(0..0), "", e.message().trim().to_string()))?;
    let number = |v: &Option<Spanned<f64>>, field: &str, range: (f64, f64, &str), default: f64| {
        let Some(v) = v else { return Ok(default) };
        let x = *v.get_ref();
        if x.is_finite() && x >= range.0 && x <= range.1 {
            Ok(x)
        } else {
            Err(err(
                v.span(),
                field,
                format!("{x} is out of range; expected {}", range.2),
            ))
        }
    };
    let mut s = Style::paper();
    s.name = raw
        .name
        .as_ref()
        .map_or(String::new(), |n| n.get_ref().clone());
    s.threshold = match &raw.threshold {
        None => None,
        t => Some(number(t, "threshold", THRESHOLD, 0.0)?),
    };
    if let Some(p) = &raw.selection {
        s.policy = Some(
            Policy::NAMES
                .iter()
                .zip([Policy::Smooth, Policy::TopTwo, Policy::Single])
                .find(|(n, _)| **n == p.get_ref().as_str())
                .map(|(_, p)| p)
                .ok_or_else(|| {
                    err(
                        p.span(),
                        "selection",
                        format!(
                            "`{}` is no blend policy; expected one of {}",
                            crate::source::cut(p.get_ref()),
                            Policy::NAMES.join(", ")
                        ),
                    )
                })?,
        );
    }
    for (name, e) in &raw.emotion {
        let field = |k: &str| format!("emotion.{}.{k}", crate::source::cut(name));
        let em: Emotion = name.parse().map_err(|_| {
            let all: Vec<&str> = Emotion::ALL.iter().map(|e| e.id()).collect();
            err(
                e.span(),
                &format!("emotion.{}", crate::source::cut(name)),
                format!("unknown emotion; expected one of {}", all.join(", ")),
            )
        })?;
        let r = e.get_ref();
        let st = &mut s.emotions[em.index()];
        st.gain = number(&r.gain, &field("gain"), GAIN, 1.0)?;
        st.gamma = number(&r.gamma, &field("gamma"), GAMMA, 1.0)?;
        st.mood = number(&r.mood, &field("mood"), MOOD, 0.0)?;
        if let Some(b) = &r.breakpoints {
            let v = b.get_ref();
            let ok = v.len() == 5
                && v.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x))
                && v.windows(2).all(|w| w[0] < w[1]);
            if !ok {
                return Err(err(
                    b.span(),
                    &field("breakpoints"),
                    format!(
                        "{v:?} are no breakpoints; expected the five intensity sets' peaks, strictly increasing in [0, 1], such as [0.0, 0.25, 0.5, 0.75, 1.0]"
                    ),
                ));
            }
            st.breakpoints = Some([v[0], v[1], v[2], v[3], v[4]]);
        }
    }
    for (name, m) in &raw.muscle {
        let field = |k: &str| format!("muscle.{}.{k}", crate::source::cut(name));
        let mu: Muscle = name.parse().map_err(|_| {
            let all: Vec<&str> = Muscle::ALL.iter().map(|m| m.id()).collect();
            err(
                m.span(),
                &format!("muscle.{}", crate::source::cut(name)),
                format!("unknown muscle; expected one of {}", all.join(", ")),
            )
        })?;
        let r = m.get_ref();
        let st = &mut s.muscles[mu.index()];
        st.gain = number(&r.gain, &field("gain"), GAIN, 1.0)?;
        st.ceiling = number(&r.ceiling, &field("ceiling"), CEILING, 1.0)?;
        st.asymmetry = number(&r.asymmetry, &field("asymmetry"), ASYMMETRY, 0.0)?;
        if st.asymmetry != 0.0 && !mu.is_paired() {
            let a = r.asymmetry.as_ref().expect("set");
            return Err(err(
                a.span(),
                &field("asymmetry"),
                format!(
                    "{} has no left and right; only paired muscles take an asymmetry",
                    mu.id()
                ),
            ));
        }
    }
    if let Some(t) = &raw.timing {
        s.rise = number(&t.rise, "timing.rise", LAG, 0.0)?;
        s.fall = number(&t.fall, "timing.fall", LAG, 0.0)?;
    }
    if let Some(l) = &raw.liveliness {
        s.blink_rate = number(&l.blink_rate, "liveliness.blink_rate", SCALE, 1.0)?;
        s.amplitude = number(&l.amplitude, "liveliness.amplitude", SCALE, 1.0)?;
    }
    Ok(s)
}

/// Writes `s` with every parameter, neutral ones included.
pub(crate) fn write(s: &Style) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# fuzzyface agent style `{}`: the neutral values (gain 1, gamma 1,",
        s.name
    );
    let _ = writeln!(
        o,
        "# mood 0, ceiling 1, asymmetry 0, lag 0, scales 1) change nothing."
    );
    let _ = writeln!(
        o,
        "name = \"{}\"",
        s.name.replace('\\', "\\\\").replace('"', "\\\"")
    );
    match s.threshold {
        Some(t) => {
            let _ = writeln!(o, "threshold = {t:?}");
        }
        None => {
            let _ = writeln!(o, "# threshold = 0.1    (unset: the command's --threshold)");
        }
    }
    match s.policy {
        Some(p) => {
            let _ = writeln!(o, "selection = \"{}\"", p.id());
        }
        None => {
            let _ = writeln!(
                o,
                "# selection = \"smooth\"    (smooth | top-two | single; unset: the command's)"
            );
        }
    }
    let _ = writeln!(
        o,
        "\n# Before the rules: they see min(1, gain * min(1, x + mood))^gamma."
    );
    for e in Emotion::ALL {
        let st = s.emotions[e.index()];
        let _ = writeln!(
            o,
            "[emotion.{}]\ngain = {:?}\ngamma = {:?}\nmood = {:?}",
            e.id(),
            st.gain,
            st.gamma,
            st.mood
        );
        match st.breakpoints {
            Some(b) => {
                let _ = writeln!(o, "breakpoints = {b:?}\n");
            }
            None => {
                let _ = writeln!(
                    o,
                    "# breakpoints = [0.0, 0.25, 0.5, 0.75, 1.0]    (the intensity sets' peaks; unset: the rules')\n"
                );
            }
        }
    }
    let _ = writeln!(
        o,
        "# After the rules: min(ceiling, gain * c); asymmetry (paired muscles) is"
    );
    let _ = writeln!(o, "# left over right: left c (1 + a), right c (1 - a).");
    for m in Muscle::ALL {
        let st = s.muscles[m.index()];
        let _ = write!(
            o,
            "[muscle.{}]\ngain = {:?}\nceiling = {:?}\n",
            m.id(),
            st.gain,
            st.ceiling
        );
        if m.is_paired() {
            let _ = writeln!(o, "asymmetry = {:?}", st.asymmetry);
        }
        o.push('\n');
    }
    let _ = writeln!(
        o,
        "# Seconds the shown emotions take to rise and fall in timelines (0: at once)."
    );
    let _ = writeln!(o, "[timing]\nrise = {:?}\nfall = {:?}\n", s.rise, s.fall);
    let _ = writeln!(
        o,
        "# Scales of the living face's blink rate and gaze and head amplitudes."
    );
    let _ = write!(
        o,
        "[liveliness]\nblink_rate = {:?}\namplitude = {:?}\n",
        s.blink_rate, s.amplitude
    );
    o
}
