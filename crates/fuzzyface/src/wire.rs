//! The JSON written by the CLI (one object per line with `--jsonl`) and
//! reused by the server: the ESV, the mode, and the FMCV with its FACS AUs
//! and ARKit weights as `--output` selects.

use std::fmt::Write as _;

use clap::ValueEnum;
use expression::{Emotion, Esv, Expression};

/// `{"sadness":...,"surprise":...}`: all six emotions in the paper's order.
pub fn esv_object(out: &mut String, esv: &Esv) {
    out.push('{');
    for (i, e) in Emotion::ALL.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "\"{e}\":{:?}", esv.get(*e));
    }
    out.push('}');
}

/// Which values `--output` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Outputs {
    /// The 17 muscles and the jaw.
    #[default]
    Fmcv,
    /// FACS action units.
    Au,
    /// ARKit's 52 blendshapes.
    Arkit,
    /// All three.
    All,
}

impl Outputs {
    pub fn fmcv(self) -> bool {
        matches!(self, Outputs::Fmcv | Outputs::All)
    }
    pub fn au(self) -> bool {
        matches!(self, Outputs::Au | Outputs::All)
    }
    pub fn arkit(self) -> bool {
        matches!(self, Outputs::Arkit | Outputs::All)
    }
}

/// `,"fmcv":{...}`, `,"au":{...}`, `,"arkit":{...}` as `sel` asks.
pub fn rig_objects(out: &mut String, fmcv: &expression::Fmcv, sel: Outputs) {
    let object = |out: &mut String, name: &str, pairs: &mut dyn Iterator<Item = (&str, f64)>| {
        let _ = write!(out, ",\"{name}\":{{");
        for (i, (k, v)) in pairs.enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "\"{k}\":{v:?}");
        }
        out.push('}');
    };
    if sel.fmcv() {
        object(out, "fmcv", &mut fmcv.iter().map(|(m, v)| (m.id(), v)));
    }
    if sel.au() {
        object(out, "au", &mut expression::action_units(fmcv).into_iter());
    }
    if sel.arkit() {
        object(out, "arkit", &mut expression::arkit(fmcv).into_iter());
    }
}

/// `{"mode":...,"emotions":[...],"fmcv":{...}}` on one line (with
/// `shown`, the felt and displayed ESVs as well).
pub fn json_line(out: &mut String, x: &Expression, shown: Option<(&Esv, &Esv)>, sel: Outputs) {
    out.push('{');
    json_fields(out, x, shown, sel);
    out.push('}');
}

/// The members of [`json_line`]'s object without its braces, for a
/// writer that adds members of its own (the WebSocket frame header).
pub fn json_fields(out: &mut String, x: &Expression, shown: Option<(&Esv, &Esv)>, sel: Outputs) {
    let _ = write!(out, "\"mode\":\"{}\",\"emotions\":[", x.mode.name());
    for (i, e) in x.mode.emotions().iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "\"{e}\"");
    }
    out.push(']');
    if let Some((felt, displayed)) = shown {
        for (name, esv) in [("felt", felt), ("displayed", displayed)] {
            let _ = write!(out, ",\"{name}\":");
            esv_object(out, esv);
        }
    }
    rig_objects(out, &x.fmcv, sel);
}
