//! One performance, the chain every front end runs: what the agent feels
//! (an ESV, or a timeline of them) -> what it shows (display rules, if any)
//! -> the rule system (mode selection and the fuzzy rules) -> the FMCV,
//! with speech (visemes, if any) on top. Kept in one place so the command
//! line, the animation, the exports and the server cannot drift apart.

use model::{Esv, Fmcv};

use crate::{DisplayRules, Expression, System, SystemScratch, Timeline, VisemeTrack};

/// The parts of a performance: the rule system, and optionally display
/// rules and a viseme track.
#[derive(Debug, Clone, Copy)]
pub struct Performer<'a> {
    pub system: &'a System,
    pub display: Option<&'a DisplayRules>,
    pub visemes: Option<&'a VisemeTrack>,
}

/// One moment of a performance.
#[derive(Debug, Clone)]
pub struct Performed {
    /// Seconds from the start (0 for a single ESV).
    pub time: f64,
    /// What the agent feels.
    pub felt: Esv,
    /// What it shows: `felt` after the display rules.
    pub displayed: Esv,
    /// The rule system's answer for `displayed`.
    pub expression: Expression,
    /// How much speech overrides the mouth at `time` (0 without visemes).
    pub speech: f64,
    /// The FMCV to show: the expression's, with speech on top.
    pub fmcv: Fmcv,
    /// The visemes' ARKit mouth shapes at `time` (see
    /// [`VisemeTrack::arkit_mouth`]), when speaking.
    pub speech_arkit: Option<[f64; 52]>,
}

impl Performed {
    /// ARKit weights of what is shown: with speech, the speech-owned mouth
    /// shapes mixed as [`crate::arkit_spoken`] says.
    pub fn arkit(&self) -> [(&'static str, f64); 52] {
        match &self.speech_arkit {
            Some(mouth) if self.speech > 0.0 => {
                crate::arkit_spoken(&self.expression.fmcv, &self.fmcv, mouth, self.speech)
            }
            _ => crate::arkit(&self.fmcv),
        }
    }
}

impl<'a> Performer<'a> {
    /// The rule system alone.
    pub fn new(system: &'a System) -> Performer<'a> {
        Performer {
            system,
            display: None,
            visemes: None,
        }
    }

    pub fn with_display(self, display: Option<&'a DisplayRules>) -> Performer<'a> {
        Performer { display, ..self }
    }

    pub fn with_visemes(self, visemes: Option<&'a VisemeTrack>) -> Performer<'a> {
        Performer { visemes, ..self }
    }

    /// What is shown for `felt` at `time`.
    pub fn perform(&self, felt: &Esv, time: f64, scratch: &mut SystemScratch) -> Performed {
        let displayed = self.display.map_or(*felt, |d| d.apply(felt));
        let expression = self.system.evaluate_with(&displayed, scratch);
        let (speech, fmcv, speech_arkit) = match self.visemes {
            Some(v) => {
                let w = v.weight(time);
                let mouth = (w > 0.0).then(|| v.arkit_mouth(time));
                (w, v.apply(&expression.fmcv, time), mouth)
            }
            None => (0.0, expression.fmcv, None),
        };
        Performed {
            time,
            felt: *felt,
            displayed,
            expression,
            speech,
            fmcv,
            speech_arkit,
        }
    }

    /// What is shown for `felt` (no time: speech, if any, at 0 s).
    pub fn show(&self, felt: &Esv) -> Performed {
        self.perform(felt, 0.0, &mut self.system.scratch())
    }

    /// Every frame of `timeline` at `fps` frames per second.
    pub fn timeline(&self, timeline: &Timeline, fps: f64) -> Vec<Performed> {
        let mut scratch = self.system.scratch();
        timeline
            .frame_times(fps)
            .into_iter()
            .map(|t| self.perform(&timeline.sample(t), t, &mut scratch))
            .collect()
    }
}
