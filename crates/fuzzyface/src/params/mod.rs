//! Values that the command line and the HTTP API both accept, parsed and
//! checked in one place, so that a bad value gets the same message from
//! both front ends. A message carries the offending input and says what
//! would be valid; the CLI wraps it in clap's `invalid value 'X' for
//! '--flag'`, the server in ``query `name`: `` or ``field `name`: ``.
//!
//! Numbers in messages are printed from the parsed value (`1.5`,
//! `1000000000`), so `--anger 1.5` and `{"anger": 1.5}` read the same.

use std::fmt;
use std::ops::RangeInclusive;

use expression::{Emotion, Esv, Fmcv, Muscle};
use face::{Pose, Side};
use serde_json::Value;

use fuzzy::{Defuzzifier, Integration};

use crate::scene::draw::View;

pub mod flags;

pub use crate::wire::{cut, ECHO};
pub mod examples;
mod json;
pub mod live;
mod net;

pub use json::{json, json_line, json_object};
pub use net::{origin, osc_target, token};

use std::path::PathBuf;

/// A value that is not valid, with the message saying why.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError(pub String);

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ParamError {}

fn bad(message: String) -> ParamError {
    ParamError(message)
}

/// Image width and height in pixels.
pub const SIZE: RangeInclusive<u32> = 16..=4096;
/// Samples per pixel along each axis.
pub const SUPERSAMPLE: RangeInclusive<u32> = 1..=4;
/// Frames per second of an animation or a sampled timeline.
pub const FPS: RangeInclusive<u32> = 1..=100;
/// Anti-aliasing of a single rendered face, on the CLI and over HTTP.
pub const RENDER_SUPERSAMPLE: u32 = 3;

/// A whole number in `range`, or the message `expected <what>, found `s``
/// (`what` names the range's ends with `{lo}` and `{hi}`).
fn whole_in(s: &str, range: &RangeInclusive<u32>, what: &str) -> Result<u32, ParamError> {
    match s.trim().parse::<u32>() {
        Ok(n) if range.contains(&n) => Ok(n),
        _ => {
            let what = what
                .replace("{lo}", &range.start().to_string())
                .replace("{hi}", &range.end().to_string());
            Err(bad(format!("expected {what}, found `{s}`")))
        }
    }
}

/// `--size`, `?size=`.
pub fn size(s: &str) -> Result<u32, ParamError> {
    whole_in(s, &SIZE, "a pixel size from {lo} to {hi}")
}

/// `--supersample`, `?supersample=`.
pub fn supersample(s: &str) -> Result<u32, ParamError> {
    whole_in(
        s,
        &SUPERSAMPLE,
        "{lo} (no anti-aliasing) to {hi} samples per axis",
    )
}

/// `--fps`, `?fps=`.
pub fn fps(s: &str) -> Result<u32, ParamError> {
    whole_in(
        s,
        &FPS,
        "a whole number of frames per second from {lo} to {hi}",
    )
}

/// `--view`, `?view=`.
pub fn view(s: &str) -> Result<View, ParamError> {
    match s.trim() {
        "front" => Ok(View::Front),
        "three-quarter" => Ok(View::ThreeQuarter),
        _ => Err(bad(format!(
            "unknown view `{s}`; expected front or three-quarter"
        ))),
    }
}

/// A file format of `export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaceFormat {
    /// Binary glTF 2.0.
    Glb,
    /// Wavefront OBJ with vertex colours.
    Obj,
    /// A VRM 1.0 avatar (binary glTF with `VRMC_vrm`).
    Vrm,
    /// A VRM Animation (binary glTF with `VRMC_vrm_animation`).
    Vrma,
}

impl FaceFormat {
    /// The format's name and file extension.
    pub fn id(self) -> &'static str {
        match self {
            FaceFormat::Glb => "glb",
            FaceFormat::Obj => "obj",
            FaceFormat::Vrm => "vrm",
            FaceFormat::Vrma => "vrma",
        }
    }
}

/// `--format`, `?format=`.
pub fn export_format(s: &str) -> Result<FaceFormat, ParamError> {
    match s.trim() {
        "glb" => Ok(FaceFormat::Glb),
        "obj" => Ok(FaceFormat::Obj),
        "vrm" => Ok(FaceFormat::Vrm),
        "vrma" => Ok(FaceFormat::Vrma),
        _ => Err(bad(format!(
            "unknown format `{}`; expected glb, obj, vrm or vrma",
            crate::wire::cut(s)
        ))),
    }
}

/// What a number in `[0, 1]` stands for, in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Intensity,
    Contraction,
}

impl Unit {
    fn what(self) -> &'static str {
        match self {
            Unit::Intensity => "an intensity",
            Unit::Contraction => "a contraction",
        }
    }
}

fn in_unit(x: f64, unit: Unit) -> Result<f64, ParamError> {
    if x.is_finite() && (0.0..=1.0).contains(&x) {
        // -0 is 0 (it was echoed as -0.0 in `felt`).
        Ok(x + 0.0)
    } else {
        Err(bad(format!(
            "{} is out of range; {} is a number in [0, 1]",
            number(x),
            unit.what()
        )))
    }
}

/// `x` as a message shows it: as written for ordinary sizes (`1.5`,
/// `1000000000`), in scientific notation for huge and tiny ones (`1e308`
/// was echoed as 309 digits).
pub fn number(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn not_a_number(found: &str) -> ParamError {
    bad(format!(
        "expected a number in [0, 1], found `{}`",
        cut(found)
    ))
}

/// A number in `[0, 1]` from text (`--anger 0.8`, `m1=0.8`).
pub fn unit_text(s: &str, unit: Unit) -> Result<f64, ParamError> {
    let x: f64 = s.trim().parse().map_err(|_| not_a_number(s.trim()))?;
    in_unit(x, unit)
}

/// A number in `[0, 1]` from JSON (`{"anger": 0.8}`).
pub fn unit_json(v: &Value, unit: Unit) -> Result<f64, ParamError> {
    match v {
        Value::Number(n) => in_unit(n.as_f64().unwrap_or(f64::NAN), unit),
        // A number in quotes: say so (other text gets the message the
        // command line gives for it).
        Value::String(s) if s.trim().parse::<f64>().is_ok() => Err(bad(format!(
            "expected a number in [0, 1], found the string \"{}\"; send the number without quotes",
            cut(s)
        ))),
        Value::String(s) => Err(not_a_number(s)),
        other => Err(not_a_number(&other.to_string())),
    }
}

/// What to report (`?output=` of `/api/fmcv`, as `--output`).
pub fn outputs(s: &str) -> Result<crate::wire::Outputs, ParamError> {
    use crate::wire::Outputs;
    match s.trim() {
        "fmcv" => Ok(Outputs::Fmcv),
        "au" => Ok(Outputs::Au),
        "arkit" => Ok(Outputs::Arkit),
        "all" => Ok(Outputs::All),
        other => Err(bad(format!(
            "expected fmcv, au, arkit or all, found `{other}`"
        ))),
    }
}

/// An emotion intensity flag (`--anger 0.8`).
pub fn intensity(s: &str) -> Result<f64, ParamError> {
    unit_text(s, Unit::Intensity)
}

/// A muscle by id (`zygomatic_major`), table column (`m1`) or `jaw`.
pub fn muscle(s: &str) -> Result<Muscle, ParamError> {
    s.trim().parse::<Muscle>().map_err(|e| bad(e.to_string()))
}

/// One `muscle[:side]=value` of a muscle list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleSetting {
    pub muscle: Muscle,
    /// `None`: both sides.
    pub side: Option<Side>,
    pub value: f64,
}

/// A parsed muscle list (`--fmcv`).
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleSettings(pub Vec<MuscleSetting>);

impl MuscleSettings {
    /// The pose these settings give, in order (a later setting of the same
    /// muscle and side wins); unset muscles are 0.
    pub fn pose(&self) -> Pose {
        let mut pose = Pose::NEUTRAL;
        for s in &self.0 {
            pose.set(s.muscle, s.side, s.value as f32);
        }
        pose
    }

    /// Each muscle's `(left, right)` contraction (the jaw's twice), in
    /// Table 1 order.
    pub fn sides(&self) -> [(f64, f64); 18] {
        let mut out = [(0.0, 0.0); 18];
        for s in &self.0 {
            let v = &mut out[s.muscle.index()];
            match s.side {
                Some(Side::Left) => v.0 = s.value,
                Some(Side::Right) => v.1 = s.value,
                None => *v = (s.value, s.value),
            }
        }
        out
    }

    /// The FMCV these settings stand for: each muscle the mean of its two
    /// sides (its value, when both sides are set alike).
    pub fn fmcv(&self) -> Fmcv {
        let sides = self.sides();
        Fmcv::new(std::array::from_fn(|i| {
            let (l, r) = sides[i];
            if l == r {
                l
            } else {
                (l + r) / 2.0
            }
        }))
        .expect("contractions in [0, 1]")
    }
}

/// A muscle with an optional side: `m1`, `zygomatic_major:left`,
/// `m3:right`, `jaw` (which has no sides).
pub fn muscle_side(name: &str) -> Result<(Muscle, Option<Side>), ParamError> {
    let (name, side) = match name.trim().split_once(':') {
        Some((n, "left")) => (n, Some(Side::Left)),
        Some((n, "right")) => (n, Some(Side::Right)),
        Some((_, s)) => {
            return Err(bad(format!(
                "unknown side `{s}`; expected `left` or `right`"
            )))
        }
        None => (name.trim(), None),
    };
    let muscle = muscle(name)?;
    if muscle.is_jaw() && side.is_some() {
        return Err(bad("the jaw has no sides; write jaw=VALUE".into()));
    }
    Ok((muscle, side))
}

/// `--fmcv` text: comma-separated `muscle=value` pairs, a muscle named by
/// id (`zygomatic_major`), table column (`m1`) or `jaw`, with an optional
/// `:left` or `:right`.
pub fn muscle_list(text: &str) -> Result<MuscleSettings, ParamError> {
    let mut out = Vec::new();
    for (k, item) in text.split(',').enumerate() {
        let item = item.trim();
        if item.is_empty() {
            continue;
        }
        let at = format!("entry {} (`{item}`)", k + 1);
        let (name, value) = item.split_once('=').ok_or_else(|| {
            bad(format!(
                "{at}: expected muscle=value, e.g. m1=0.8 or jaw=0.3"
            ))
        })?;
        let (muscle, side) = muscle_side(name).map_err(|e| bad(format!("{at}: {e}")))?;
        let value = unit_text(value, Unit::Contraction).map_err(|e| bad(format!("{at}: {e}")))?;
        out.push(MuscleSetting {
            muscle,
            side,
            value,
        });
    }
    if out.is_empty() {
        return Err(bad(
            "no muscles given; expected e.g. --fmcv m1=0.8,m17=0.5,jaw=0.2".into(),
        ));
    }
    Ok(MuscleSettings(out))
}

/// A bad field of a JSON request: which one (`anger`, `fmcv.m1`; none for
/// the whole body) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: Option<String>,
    pub message: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.field {
            Some(field) => write!(f, "field `{field}`: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

fn field_error(field: &str, e: ParamError) -> FieldError {
    FieldError {
        field: Some(cut(field).into_owned()),
        message: e.0,
    }
}

fn whole(message: String) -> FieldError {
    FieldError {
        field: None,
        message,
    }
}

/// What a request asks for: emotions through the rules, or muscles set
/// directly (each on both sides or on one).
#[derive(Debug, Clone)]
pub enum Input {
    Esv(Esv),
    Muscles(MuscleSettings),
}

/// An ESV object (`{"happiness": 0.8}`, missing emotions 0).
pub fn esv(v: &Value) -> Result<Esv, FieldError> {
    esv_fields(object(v)?, "")
}

/// An ESV object, or a muscle object (`{"fmcv": {"m1": 0.8, "m3:left": 0.5,
/// "jaw": 0.2}}`: the names of a `--fmcv` list, in the same order rules).
pub fn input(v: &Value) -> Result<Input, FieldError> {
    let map = object(v)?;
    let Some(m) = map.get("fmcv") else {
        return esv_fields(map, " or fmcv").map(Input::Esv);
    };
    if let Some(other) = map.keys().find(|k| *k != "fmcv") {
        return Err(field_error(
            other,
            bad("give either emotions or `fmcv`, not both".into()),
        ));
    }
    let Value::Object(values) = m else {
        return Err(field_error(
            "fmcv",
            bad(format!(
                "expected an object of muscle values, found {}",
                cut(&m.to_string())
            )),
        ));
    };
    let mut settings = Vec::new();
    for (k, x) in values {
        let field = format!("fmcv.{k}");
        let (muscle, side) = muscle_side(k).map_err(|e| field_error(&field, e))?;
        let value = unit_json(x, Unit::Contraction).map_err(|e| field_error(&field, e))?;
        settings.push(MuscleSetting {
            muscle,
            side,
            value,
        });
    }
    Ok(Input::Muscles(MuscleSettings(settings)))
}

fn object(v: &Value) -> Result<&serde_json::Map<String, Value>, FieldError> {
    match v {
        Value::Object(map) => Ok(map),
        _ => Err(whole(format!(
            "expected a JSON object such as {{\"happiness\": 0.8}}, found {}",
            cut(&v.to_string())
        ))),
    }
}

fn esv_fields(map: &serde_json::Map<String, Value>, also: &str) -> Result<Esv, FieldError> {
    let mut esv = Esv::NEUTRAL;
    for (k, x) in map {
        let e: Emotion = k.parse().map_err(|_| {
            field_error(
                k,
                bad(format!(
                    "unknown field; expected sadness, happiness, anger, fear, disgust, surprise{also}"
                )),
            )
        })?;
        let x = unit_json(x, Unit::Intensity).map_err(|e| field_error(k, e))?;
        esv = esv.with(e, x).expect("checked range");
    }
    Ok(esv)
}

/// `--defuzz`: `exact` or `sampled:N`.
pub fn defuzz(s: &str) -> Result<Defuzzifier, ParamError> {
    if s == "exact" {
        return Ok(Defuzzifier::Centroid(Integration::Exact));
    }
    if let Some(n) = s.strip_prefix("sampled:") {
        return match n.parse::<u32>() {
            Ok(n) if (1..=fuzzy::MAX_RESOLUTION).contains(&n) => {
                Ok(Defuzzifier::Centroid(Integration::Sampled(n)))
            }
            _ => Err(bad(format!(
                "`{n}` is not a positive sample count up to {}; expected e.g. sampled:1000",
                fuzzy::MAX_RESOLUTION
            ))),
        };
    }
    Err(bad(format!(
        "expected `exact` or `sampled:N` (e.g. sampled:1000), found `{s}`"
    )))
}

/// `--seed`.
pub fn seed(s: &str) -> Result<u64, ParamError> {
    s.trim().parse::<u64>().map_err(|_| {
        bad(format!(
            "expected a whole number from 0 to {}, found `{s}`",
            u64::MAX
        ))
    })
}

/// `--tolerance` of `fll`.
pub fn tolerance(s: &str) -> Result<f64, ParamError> {
    match s.parse::<f64>() {
        Ok(t) if (0.0..1.0).contains(&t) => Ok(t),
        _ => Err(bad(format!(
            "expected an activation tolerance in [0, 1) such as 0 or 1e-6, found `{s}`"
        ))),
    }
}

/// `--seconds` of `fll bench`.
pub fn seconds(s: &str) -> Result<f64, ParamError> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 && t <= 3600.0 => Ok(t),
        _ => Err(bad(format!("expected seconds in (0, 3600], found `{s}`"))),
    }
}

/// `--threshold`.
pub fn threshold(s: &str) -> Result<f64, ParamError> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && (0.0..1.0).contains(&t) => Ok(t),
        _ => Err(bad(format!("expected a number in [0, 1), found `{s}`"))),
    }
}

/// `--defuzz` of `fll`: a defuzzifier in FLL words, or `exact`.
pub fn fll_defuzz(s: &str) -> Result<Defuzzifier, ParamError> {
    if s == "exact" {
        return Ok(Defuzzifier::Centroid(Integration::Exact));
    }
    fuzzy::parse_defuzzifier(s).map_err(bad)
}

/// A plot's file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlotFormat {
    Svg,
    Png,
}

/// A file to draw a plot into, and its format by the extension.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotFile {
    pub path: PathBuf,
    pub format: PlotFormat,
}

/// `--plot FILE.svg|FILE.png` (the extension in any case).
pub fn plot_file(s: &str) -> Result<PlotFile, ParamError> {
    let path = PathBuf::from(s);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match ext.as_deref() {
        Some("svg") => PlotFormat::Svg,
        Some("png") => PlotFormat::Png,
        _ => {
            return Err(bad(format!(
                "expected a file name ending in .svg or .png, found `{s}`"
            )))
        }
    };
    Ok(PlotFile { path, format })
}
