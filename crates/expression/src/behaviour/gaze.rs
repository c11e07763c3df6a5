//! Gaze: spells of looking at the interlocutor and away, with small
//! re-fixations inside each spell; saccades along the main sequence.

use model::Emotion;

use super::{Context, Conversation, Liveliness, Rng, Script};

/// How long a saccade of `amplitude` degrees takes, in seconds: the main
/// sequence, 21 ms + 2.2 ms per degree.
pub fn saccade_seconds(amplitude: f64) -> f64 {
    (21.0 + 2.2 * amplitude.abs()) / 1000.0
}

/// Mean spells (seconds) of looking at the interlocutor and away, per
/// state, before emotion.
pub fn spells(state: Conversation) -> (f64, f64) {
    match state {
        // About three quarters of the time on the speaker.
        Conversation::Listening => (4.0, 1.3),
        // Under half the time on the listener.
        Conversation::Speaking => (1.8, 2.4),
        Conversation::Idle => (2.5, 2.5),
    }
}

/// Where the eyes are and what started this step (for blinks and the
/// head).
pub(super) struct Look {
    pub yaw: f64,
    pub pitch: f64,
    /// Where the current fixation is (the head follows part of it).
    pub target_yaw: f64,
    pub target_pitch: f64,
    /// Saccades started since the last call: (start, amplitude).
    pub shifts: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Spell {
    At,
    Away,
}

#[derive(Debug, Clone)]
pub(super) struct Gaze {
    rng: Rng,
    spell: Spell,
    spell_end: Option<f64>,
    next_fixation: f64,
    /// The fixation spell's centre (away spells pick one).
    centre: (f64, f64),
    from: (f64, f64),
    to: (f64, f64),
    start: f64,
    duration: f64,
}

/// Minimum-jerk progress along a saccade, `x` in `[0, 1]`.
fn min_jerk(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

impl Gaze {
    pub fn new(seed: u64) -> Gaze {
        Gaze {
            rng: Rng::new(seed, 2),
            spell: Spell::At,
            spell_end: None,
            next_fixation: 0.0,
            centre: (0.0, 0.0),
            from: (0.0, 0.0),
            to: (0.0, 0.0),
            start: 0.0,
            duration: 0.0,
        }
    }

    fn position(&self, t: f64) -> (f64, f64) {
        let k = if self.duration > 0.0 {
            min_jerk((t - self.start) / self.duration)
        } else {
            1.0
        };
        (
            self.from.0 + k * (self.to.0 - self.from.0),
            self.from.1 + k * (self.to.1 - self.from.1),
        )
    }

    /// Starts a saccade to `to` at `t`; returns its amplitude.
    fn saccade(&mut self, t: f64, to: (f64, f64)) -> f64 {
        let from = self.position(t);
        let amplitude = (to.0 - from.0).hypot(to.1 - from.1);
        self.from = from;
        self.to = (to.0.clamp(-35.0, 35.0), to.1.clamp(-25.0, 25.0));
        self.start = t;
        self.duration = saccade_seconds(amplitude);
        amplitude
    }

    /// Mean spells in `ctx`: anger lengthens looking at (a stare) and
    /// shortens looking away; fear shortens both (scanning).
    fn spell_means(ctx: &Context) -> (f64, f64) {
        let (at, away) = spells(ctx.state);
        let anger = ctx.emotion(Emotion::Anger);
        let fear = ctx.emotion(Emotion::Fear);
        (
            at * (1.0 + 3.0 * anger) / (1.0 + 2.0 * fear),
            away / (1.0 + 2.0 * anger) / (1.0 + 1.5 * fear),
        )
    }

    /// A centre for a spell away: mostly sideways and down, farther with
    /// fear, lower with sadness.
    fn away_centre(&mut self, ctx: &Context, live: &Liveliness) -> (f64, f64) {
        let fear = ctx.emotion(Emotion::Fear);
        let amplitude = (4.0 + self.rng.exp(8.0 + 10.0 * fear)).min(30.0) * live.amplitude;
        // Sideways most often, down more than up: an elevation between
        // 52 degrees down and 29 up.
        let side = if self.rng.unit() < 0.5 { -1.0 } else { 1.0 };
        let (s, c) = self.rng.range(-0.9, 0.5).sin_cos();
        (side * amplitude * c, amplitude * s)
    }

    /// The downward bias of sadness, in degrees of pitch.
    fn bias(ctx: &Context) -> (f64, f64) {
        (0.0, -15.0 * ctx.emotion(Emotion::Sadness))
    }

    pub fn at(
        &mut self,
        t: f64,
        ctx: &Context,
        live: &Liveliness,
        script: &Script,
        turn_start: bool,
        turn_end: bool,
    ) -> Look {
        let mut shifts = Vec::new();
        if let Some(g) = script.gaze_at(t) {
            let to = (g.yaw, g.pitch);
            if self.to != to {
                let start = g.time.max(self.start);
                shifts.push((start, self.saccade(start, to)));
            }
            self.spell_end = Some(g.time + g.duration);
            self.next_fixation = g.time + g.duration;
            return self.look(t, shifts);
        }
        // Without the model's gaze, the eyes go to the fixed target (or
        // ahead) as soon as a scripted look ends.
        let fixed = live.fixed_gaze.or((!live.gaze).then_some((0.0, 0.0)));
        if let Some(to) = fixed {
            if self.to != to {
                let start = self.next_fixation.clamp(self.start, t);
                shifts.push((start, self.saccade(start, to)));
            }
            return self.look(t, shifts);
        }
        let (mean_at, mean_away) = Gaze::spell_means(ctx);
        let bias = Gaze::bias(ctx);
        // A turn starts: look away; it ends: look back.
        if turn_start {
            self.spell = Spell::Away;
            self.spell_end = Some(t + self.rng.exp(mean_away).max(0.5));
            self.centre = self.away_centre(ctx, live);
            self.next_fixation = t;
        } else if turn_end {
            self.spell = Spell::At;
            self.spell_end = Some(t + self.rng.exp(mean_at).max(0.5));
            self.centre = (0.0, 0.0);
            self.next_fixation = t;
        }
        let mut end = *self
            .spell_end
            .get_or_insert_with(|| t + self.rng.exp(mean_at) * self.rng.unit());
        while end <= t {
            self.spell = match self.spell {
                Spell::At => Spell::Away,
                Spell::Away => Spell::At,
            };
            let (mean, centre) = match self.spell {
                Spell::At => (mean_at, (0.0, 0.0)),
                Spell::Away => (mean_away, self.away_centre(ctx, live)),
            };
            self.centre = centre;
            self.next_fixation = end;
            end += self.rng.exp(mean).max(0.3);
        }
        self.spell_end = Some(end);
        while self.next_fixation <= t {
            let at = self.next_fixation;
            // Re-fixations inside a spell: small shifts round its centre
            // (between the partner's eyes and mouth when looking at them),
            // fewer in an angry stare.
            let spread = match self.spell {
                Spell::At => 1.5 * (1.0 - 0.7 * ctx.emotion(Emotion::Anger)),
                Spell::Away => 3.0,
            } * live.amplitude;
            let to = (
                self.centre.0 + bias.0 + self.rng.range(-spread, spread),
                self.centre.1 + bias.1 + self.rng.range(-spread, spread) * 0.6,
            );
            shifts.push((at, self.saccade(at, to)));
            let dwell = match self.spell {
                Spell::At => 0.9 * (1.0 + 2.0 * ctx.emotion(Emotion::Anger)),
                Spell::Away => 0.6,
            };
            self.next_fixation = (at + self.rng.exp(dwell).max(0.15)).min(end);
            if self.next_fixation <= at {
                self.next_fixation = at + 0.15;
            }
        }
        self.look(t, shifts)
    }

    fn look(&self, t: f64, shifts: Vec<(f64, f64)>) -> Look {
        let (yaw, pitch) = self.position(t);
        Look {
            yaw,
            pitch,
            target_yaw: self.to.0,
            target_pitch: self.to.1,
            shifts,
        }
    }
}
