//! One performance, the chain every front end runs: what the agent feels
//! (an ESV, or a timeline of them) -> what it shows (display rules, if any)
//! -> the rule system (mode selection and the fuzzy rules) -> the FMCV,
//! with speech (visemes, if any) on top, and the living face's motion
//! (gaze, blinks, head, breath: [`crate::behaviour`]) beside it. Kept in
//! one place so the command line, the animation, the exports and the
//! server cannot drift apart.

use model::{Esv, Fmcv, Motion};

use crate::behaviour::{Behaviour, Context, Conversation, Liveliness, Script};
use crate::{
    DisplayRules, EmotionSet, Expression, Felt, Shown, System, SystemScratch, Timeline, VisemeTrack,
};

/// The parts of a performance: the rule system, and optionally display
/// rules and a viseme track.
#[derive(Debug, Clone, Copy)]
pub struct Performer<'a> {
    pub system: &'a System,
    pub display: Option<&'a DisplayRules>,
    pub visemes: Option<&'a VisemeTrack>,
    /// The living face's behaviour over a timeline and its seed
    /// ([`Liveliness::STILL`] by default: only scripted events move).
    pub live: Liveliness,
    pub seed: u64,
    /// The declared emotions beyond the six a timeline may name (see
    /// [`crate::EmotionSet`]); `None`: the six only.
    pub emotions: Option<&'a EmotionSet>,
}

/// What the declared emotions of a moment add to a [`Performed`].
#[derive(Debug, Clone, PartialEq)]
pub struct PerformedDeclared {
    /// Each declared emotion the timeline names, and its intensity.
    pub felt: Vec<(String, f64)>,
    /// The face [`EmotionSet::show`] gives for them with the displayed
    /// six: its mode and emotions are the moment's.
    pub shown: Shown,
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
    /// The conversational state at `time`.
    pub state: Conversation,
    /// Gaze, blink, head and breath at `time` ([`Motion::REST`] for a
    /// still).
    pub motion: Motion,
    /// Each muscle's left and right value, where the system's style is
    /// asymmetric ([`crate::Style::sides`] of `fmcv`); `None`: both sides
    /// are `fmcv`'s.
    pub sides: Option<[(f64, f64); 18]>,
    /// The declared emotions beyond the six, when the timeline names any.
    pub declared: Option<PerformedDeclared>,
}

impl Performed {
    /// ARKit weights of what is shown: with speech, the speech-owned mouth
    /// shapes mixed as [`crate::arkit_spoken`] says.
    /// With the motion, `eyeBlink*` and `eyeLook*` follow the blink and
    /// the gaze ([`crate::arkit_with_motion`]).
    pub fn arkit(&self) -> [(&'static str, f64); 52] {
        let weights = match &self.speech_arkit {
            Some(mouth) if self.speech > 0.0 => {
                crate::arkit_spoken(&self.expression.fmcv, &self.fmcv, mouth, self.speech)
            }
            _ => match &self.sides {
                // One side differs (an asymmetric style, a sided lexeme).
                Some(sides) => crate::arkit_sided(&self.fmcv, sides),
                None => crate::arkit(&self.fmcv),
            },
        };
        if self.motion == Motion::REST {
            weights
        } else {
            crate::arkit_with_motion(weights, &self.motion)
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
            live: Liveliness::STILL,
            seed: crate::DEFAULT_SEED,
            emotions: None,
        }
    }

    /// With the declared emotions of `emotions` in timelines that name
    /// them.
    pub fn with_emotions(self, emotions: Option<&'a EmotionSet>) -> Performer<'a> {
        Performer { emotions, ..self }
    }

    /// With the living face's behaviour (`live`, seeded by `seed`) over
    /// timelines.
    pub fn with_liveliness(self, live: Liveliness, seed: u64) -> Performer<'a> {
        Performer { live, seed, ..self }
    }

    /// A behaviour for `timeline`: its script, and the stressed syllables
    /// of the speech for emphasis nods.
    pub fn behaviour(&self, script: &Script) -> Behaviour {
        let mut script = script.clone();
        if let Some(v) = self.visemes {
            script.stresses = v.stresses();
        }
        // The style's manner of moving: its blink rate and amplitudes.
        let mut live = self.live;
        if let Some(s) = self.system.style() {
            live.blink_rate *= s.blink_rate;
            live.amplitude *= s.amplitude;
        }
        Behaviour::new(live, script.sorted(), self.seed)
    }

    /// The conversational state at `t`: speaking while the visemes sound,
    /// else the script's, else idle.
    pub fn state_at(&self, behaviour: &Behaviour, t: f64) -> Conversation {
        match self.visemes {
            Some(v) if v.weight(t) > 0.0 => Conversation::Speaking,
            _ => behaviour.state_at(t, Conversation::Idle),
        }
    }

    /// [`Performer::perform`], with the behaviour stepped to `time`.
    pub fn perform_live(
        &self,
        felt: &Esv,
        time: f64,
        behaviour: &mut Behaviour,
        scratch: &mut SystemScratch,
    ) -> Performed {
        self.perform_live_declared(felt, &[], time, behaviour, scratch)
    }

    /// [`Performer::perform_live`] at `time` of `timeline`, whose six are
    /// `felt` there (sampled, and perhaps lagged by a style), with the
    /// declared emotions it names.
    pub fn perform_timeline_at(
        &self,
        timeline: &Timeline,
        felt: &Esv,
        time: f64,
        behaviour: &mut Behaviour,
        scratch: &mut SystemScratch,
    ) -> Performed {
        let declared = if timeline.declared.is_empty() {
            Vec::new()
        } else {
            timeline.sample_declared(time)
        };
        self.perform_live_declared(felt, &declared, time, behaviour, scratch)
    }

    /// [`Performer::perform_live`] with declared emotions beside the six.
    pub fn perform_live_declared(
        &self,
        felt: &Esv,
        declared: &[(String, f64)],
        time: f64,
        behaviour: &mut Behaviour,
        scratch: &mut SystemScratch,
    ) -> Performed {
        let mut p = self.perform_declared(felt, declared, time, scratch);
        let ctx = Context::shown(self.system, self.state_at(behaviour, time), &p.displayed);
        p.state = ctx.state;
        p.motion = behaviour.at(time, &ctx);
        if let Some(d) = &p.declared {
            p.motion = d.shown.on(p.motion);
        }
        p
    }

    pub fn with_display(self, display: Option<&'a DisplayRules>) -> Performer<'a> {
        Performer { display, ..self }
    }

    pub fn with_visemes(self, visemes: Option<&'a VisemeTrack>) -> Performer<'a> {
        Performer { visemes, ..self }
    }

    /// What is shown for `felt` at `time`.
    pub fn perform(&self, felt: &Esv, time: f64, scratch: &mut SystemScratch) -> Performed {
        self.perform_declared(felt, &[], time, scratch)
    }

    /// [`Performer::perform`] with declared emotions beside the six (by
    /// name; names the performer's set does not declare count 0). The
    /// display rules change the six only.
    pub fn perform_declared(
        &self,
        felt: &Esv,
        declared: &[(String, f64)],
        time: f64,
        scratch: &mut SystemScratch,
    ) -> Performed {
        let displayed = self.display.map_or(*felt, |d| d.apply(felt));
        // With declared emotions the set shows the face (the system's own
        // while none is above the threshold), and selection alone gives
        // the six's mode: the rules run once.
        let (expression, declared) = match self.emotions {
            Some(set) if !declared.is_empty() => {
                let extra = set
                    .declared
                    .iter()
                    .map(|d| {
                        declared
                            .iter()
                            .find(|(n, _)| *n == d.name)
                            .map_or(0.0, |p| p.1)
                    })
                    .collect();
                let shown = set.show(
                    self.system,
                    &Felt {
                        esv: displayed,
                        extra,
                    },
                );
                let expression = Expression {
                    mode: self.system.parts(&self.system.styled(&displayed)).mode,
                    fmcv: shown.fmcv,
                };
                let declared = PerformedDeclared {
                    felt: declared.to_vec(),
                    shown,
                };
                (expression, Some(declared))
            }
            _ => (self.system.evaluate_with(&displayed, scratch), None),
        };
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
            state: Conversation::Idle,
            sides: declared.as_ref().and_then(|d| d.shown.sides).or_else(|| {
                self.system
                    .style()
                    .filter(|s| s.is_asymmetric())
                    .map(|s| s.sides(&fmcv))
            }),
            motion: declared
                .as_ref()
                .map_or(Motion::REST, |d| d.shown.on(Motion::REST)),
            declared,
        }
    }

    /// What is shown for `felt` (no time: speech, if any, at 0 s).
    pub fn show(&self, felt: &Esv) -> Performed {
        self.perform(felt, 0.0, &mut self.system.scratch())
    }

    /// Every frame of `timeline` at `fps` frames per second, with the
    /// behaviour ([`Performer::with_liveliness`]) and the timeline's
    /// scripted events.
    pub fn timeline(&self, timeline: &Timeline, fps: f64) -> Vec<Performed> {
        let mut scratch = self.system.scratch();
        let mut behaviour = self.behaviour(&timeline.script);
        // A style's timing: the emotions shown follow the timeline's
        // through its rise and fall lag.
        let mut shown: Option<(f64, Esv)> = None;
        timeline
            .frame_times(fps)
            .into_iter()
            .map(|t| {
                let mut felt = timeline.sample(t);
                if let (Some(s), Some((t0, prev))) = (self.system.style(), shown) {
                    felt = s.lag(&prev, &felt, t - t0);
                }
                shown = Some((t, felt));
                self.perform_timeline_at(timeline, &felt, t, &mut behaviour, &mut scratch)
            })
            .collect()
    }
}
