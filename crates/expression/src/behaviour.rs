//! The living face's behaviour: blinks, gaze, head motion and breathing
//! that follow the emotions and the conversation, beside the FMCV.
//!
//! A [`Behaviour`] is stepped through time ([`Behaviour::at`], times not
//! decreasing) and gives a [`Motion`] per moment. It is seeded and
//! deterministic: the same seed, [`Liveliness`], [`Script`] and sequence
//! of times and [`Context`]s give the same motion. Events are drawn in
//! continuous time (a blink's start does not depend on the frame rate);
//! only the context an event is drawn with is read at the sampled times.
//!
//! The figures (the literature they come from is cited in
//! `docs/src/living.md`):
//!
//! - **Blinks** (`blink`): spontaneous blinks at a mean rate that
//!   depends on the state (about 17 a minute idle, 16 listening, 26
//!   speaking), higher with fear, lower with concentration; intervals
//!   are skewed (a gamma of shape 2 after a 0.25 s refractory gap). A
//!   blink closes in 0.1 s, stays shut 0.03 s and opens in 0.2 s. Large
//!   gaze shifts come with a blink, more often the larger they are.
//! - **Gaze** (`gaze`): fixations and saccades. A saccade of `A`
//!   degrees takes `21 + 2.2 A` ms (the main sequence) along a
//!   minimum-jerk path; small re-fixations are the most common. The agent
//!   looks at its interlocutor in spells that are longer while listening
//!   (about three quarters of the time) than while speaking (under half),
//!   and looks away when a turn starts. Sadness lowers the gaze, fear
//!   scans (short spells, wide shifts), anger holds a fixed stare.
//! - **Head** ([`head`]): a posture per emotion, weighted as the face
//!   weighs the emotions ([`emotion_weights`]), reached with a lag; a slow
//!   small drift, larger while speaking; the head follows part of a large
//!   gaze shift; emphasis nods on stressed syllables of speech; scripted
//!   gestures (nod, shake, tilt) and postures.
//! - **Breath**: 14 breaths a minute at rest, 16 speaking, up to 20 with
//!   fear or anger; the inhalation takes 40 % of a cycle.

mod blink;
mod gaze;
pub mod head;
mod script;

use model::{Emotion, Esv, Motion};

use crate::system::Parts;

pub use script::{GazeEvent, Gesture, GestureKind, HeadEvent, HeadPosture, Script, StateChange};

/// The conversational state the behaviour follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Conversation {
    /// No one to talk to.
    #[default]
    Idle,
    /// The interlocutor speaks.
    Listening,
    /// The agent speaks.
    Speaking,
}

impl Conversation {
    pub const ALL: [Conversation; 3] = [
        Conversation::Idle,
        Conversation::Listening,
        Conversation::Speaking,
    ];

    pub fn id(self) -> &'static str {
        match self {
            Conversation::Idle => "idle",
            Conversation::Listening => "listening",
            Conversation::Speaking => "speaking",
        }
    }

    pub fn parse(s: &str) -> Option<Conversation> {
        Conversation::ALL.into_iter().find(|c| c.id() == s)
    }
}

/// What the behaviour reads at a moment: the conversation and the shown
/// emotions, each weighted as the face shows it ([`emotion_weights`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Context {
    pub state: Conversation,
    /// Per emotion (ESV order), how much of it the face shows, in `[0, 1]`.
    pub emotions: [f64; 6],
}

impl Context {
    /// The context of a face that shows `shown` by `system`'s mode
    /// selection, in the conversation's `state`.
    pub fn shown(system: &crate::System, state: Conversation, shown: &Esv) -> Context {
        Context {
            state,
            emotions: emotion_weights(&system.parts(shown), shown),
        }
    }

    pub fn emotion(&self, e: Emotion) -> f64 {
        self.emotions[e.index()]
    }
}

/// How much of each emotion the face shows: its intensity times the total
/// weight of the rule collections that take it (so an emotion the mode
/// selection leaves out, or fades out, moves the head as little as it
/// moves the face).
pub fn emotion_weights(parts: &Parts, esv: &Esv) -> [f64; 6] {
    let mut w = [0.0f64; 6];
    for (kind, weight) in parts.iter() {
        for e in kind.emotions() {
            w[e.index()] += weight;
        }
    }
    std::array::from_fn(|i| (w[i].min(1.0) * esv.values()[i]).clamp(0.0, 1.0))
}

/// Which parts of the behaviour run, and their knobs. The default is the
/// whole behaviour with the literature's figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Liveliness {
    pub blinks: bool,
    pub gaze: bool,
    pub head: bool,
    pub breath: bool,
    /// Fix the gaze on this (yaw, pitch) in degrees instead of the model's.
    pub fixed_gaze: Option<(f64, f64)>,
    /// Scales the spontaneous blink rate (1 = the literature's).
    pub blink_rate: f64,
    /// Scales the amplitudes of gaze shifts away and of head motion.
    pub amplitude: f64,
    /// Concentration in `[0, 1]`: lowers the blink rate toward a reader's
    /// (about a quarter of the idle rate at 1).
    pub concentration: f64,
}

impl Default for Liveliness {
    fn default() -> Self {
        Liveliness {
            blinks: true,
            gaze: true,
            head: true,
            breath: true,
            fixed_gaze: None,
            blink_rate: 1.0,
            amplitude: 1.0,
            concentration: 0.0,
        }
    }
}

impl Liveliness {
    /// Nothing moves: [`Behaviour::at`] gives [`Motion::REST`] plus the
    /// script's events.
    pub const STILL: Liveliness = Liveliness {
        blinks: false,
        gaze: false,
        head: false,
        breath: false,
        fixed_gaze: None,
        blink_rate: 1.0,
        amplitude: 1.0,
        concentration: 0.0,
    };
}

/// SplitMix64: a small, well-mixed generator; one stream per part of the
/// behaviour, so turning one part off does not change the others.
#[derive(Debug, Clone)]
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64, stream: u64) -> Rng {
        let mut r = Rng(seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
        r.next_u64();
        r
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Exponential with mean `mean`.
    pub(crate) fn exp(&mut self, mean: f64) -> f64 {
        -mean * (1.0 - self.unit()).ln()
    }

    /// Uniform in `[a, b)`.
    pub(crate) fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// The behaviour, stepped through time.
#[derive(Debug, Clone)]
pub struct Behaviour {
    live: Liveliness,
    script: Script,
    blinks: blink::Blinks,
    gaze: gaze::Gaze,
    head: head::Head,
    breath_phase: f64,
    last: Option<f64>,
    state: Conversation,
}

impl Behaviour {
    pub fn new(live: Liveliness, script: Script, seed: u64) -> Behaviour {
        Behaviour {
            blinks: blink::Blinks::new(seed, &script),
            gaze: gaze::Gaze::new(seed),
            head: head::Head::new(seed),
            breath_phase: Rng::new(seed, 4).unit(),
            live,
            script,
            last: None,
            state: Conversation::Idle,
        }
    }

    /// The conversational state at `t`: the script's last `[[state]]` at
    /// or before `t`, else `fallback`.
    pub fn state_at(&self, t: f64, fallback: Conversation) -> Conversation {
        self.script.state_at(t).unwrap_or(fallback)
    }

    /// From `t` on, the conversation is in `state` (as a `[[state]]`
    /// section says it; for live input such as `stream --jsonl`).
    pub fn change_state(&mut self, t: f64, state: Conversation) {
        self.script
            .states
            .push(script::StateChange { time: t, state });
        self.script.states.sort_by(|a, b| a.time.total_cmp(&b.time));
    }

    /// The motion at `t` (seconds; not before the previous call's).
    pub fn at(&mut self, t: f64, ctx: &Context) -> Motion {
        let dt = match self.last {
            Some(l) if t > l => t - l,
            _ => 0.0,
        };
        let t = self.last.map_or(t, |l| t.max(l));
        self.last = Some(t);
        let turn_start =
            ctx.state == Conversation::Speaking && self.state != Conversation::Speaking;
        let turn_end = self.state == Conversation::Speaking && ctx.state != Conversation::Speaking;
        self.state = ctx.state;
        let live = &self.live;
        let mut m = Motion::REST;
        // Gaze first: its large shifts bring blinks and head motion.
        let g = self
            .gaze
            .at(t, ctx, live, &self.script, turn_start, turn_end);
        m.gaze_yaw = g.yaw;
        m.gaze_pitch = g.pitch;
        for &(start, amplitude) in &g.shifts {
            self.blinks.gaze_shift(start, amplitude, live);
        }
        m.blink = self.blinks.at(t, ctx, live, &self.script);
        let h = self.head.at(
            t,
            dt,
            ctx,
            live,
            &self.script,
            (g.target_yaw, g.target_pitch),
        );
        (m.head_yaw, m.head_pitch, m.head_roll, m.head_forward) = h;
        if live.breath {
            let rate = breaths_per_minute(ctx);
            self.breath_phase = (self.breath_phase + dt * rate / 60.0).fract();
            m.breath = breath_at(self.breath_phase);
        }
        m
    }
}

/// Breaths a minute: 14 at rest, 16 speaking, up to 6 more with fear or
/// anger (arousal).
pub fn breaths_per_minute(ctx: &Context) -> f64 {
    let base = if ctx.state == Conversation::Speaking {
        16.0
    } else {
        14.0
    };
    let arousal = ctx.emotion(Emotion::Fear).max(ctx.emotion(Emotion::Anger));
    base + 6.0 * arousal
}

/// How far a breath is in at `phase` (0..1 of a cycle): in over the first
/// 40 %, out over the rest.
fn breath_at(phase: f64) -> f64 {
    const INHALE: f64 = 0.4;
    let pi = std::f64::consts::PI;
    if phase < INHALE {
        0.5 - 0.5 * (pi * phase / INHALE).cos()
    } else {
        0.5 + 0.5 * (pi * (phase - INHALE) / (1.0 - INHALE)).cos()
    }
}

#[cfg(test)]
mod tests;
