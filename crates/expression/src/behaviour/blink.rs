//! Blinks: spontaneous ones at a state-dependent rate, ones that come
//! with large gaze shifts, and scripted ones; each with a fast closing
//! and a slower opening.

use model::Emotion;

use super::{Context, Conversation, Liveliness, Rng, Script};

/// Seconds a blink takes to close, stays closed, and takes to open.
pub const CLOSING: f64 = 0.1;
pub const CLOSED: f64 = 0.03;
pub const OPENING: f64 = 0.2;
/// No spontaneous blink follows another sooner than this.
const REFRACTORY: f64 = 0.25;

/// Spontaneous blinks a minute in each state (before emotion and
/// concentration).
pub fn base_rate(state: Conversation) -> f64 {
    match state {
        Conversation::Idle => 17.0,
        Conversation::Listening => 16.0,
        Conversation::Speaking => 26.0,
    }
}

/// Spontaneous blinks a minute in `ctx`: fear raises the rate by up to
/// half, concentration lowers it to a quarter.
pub fn rate(ctx: &Context, live: &Liveliness) -> f64 {
    let fear = ctx.emotion(Emotion::Fear);
    let focus = live.concentration.clamp(0.0, 1.0);
    (base_rate(ctx.state) * (1.0 + 0.5 * fear) * (1.0 - 0.75 * focus) * live.blink_rate).max(0.5)
}

/// The chance that a gaze shift of `amplitude` degrees comes with a blink:
/// none below 10 degrees, most above 30.
pub fn gaze_blink_chance(amplitude: f64) -> f64 {
    let t = ((amplitude - 10.0) / 20.0).clamp(0.0, 1.0);
    0.9 * t * t * (3.0 - 2.0 * t)
}

/// Lid closure `s` seconds after a blink starts.
pub fn profile(s: f64) -> f64 {
    if !(0.0..CLOSING + CLOSED + OPENING).contains(&s) {
        0.0
    } else if s < CLOSING {
        let x = s / CLOSING;
        x * x * (3.0 - 2.0 * x)
    } else if s < CLOSING + CLOSED {
        1.0
    } else {
        let x = (s - CLOSING - CLOSED) / OPENING;
        1.0 - x * x * (3.0 - 2.0 * x)
    }
}

#[derive(Debug, Clone)]
pub(super) struct Blinks {
    rng: Rng,
    /// Start of the next spontaneous blink (drawn on the first call).
    next: Option<f64>,
    /// Starts of the blinks that may still be under way.
    recent: Vec<f64>,
}

impl Blinks {
    pub fn new(seed: u64, _script: &Script) -> Blinks {
        Blinks {
            rng: Rng::new(seed, 1),
            next: None,
            recent: Vec::new(),
        }
    }

    fn interval(&mut self, ctx: &Context, live: &Liveliness) -> f64 {
        let mean = 60.0 / rate(ctx, live);
        // A gamma of shape 2 (the sum of two exponentials): skewed, with
        // few very short intervals.
        let g = self.rng.exp(0.5) + self.rng.exp(0.5);
        REFRACTORY + (mean - REFRACTORY).max(0.0) * g
    }

    /// A gaze shift of `amplitude` degrees started at `start`.
    pub fn gaze_shift(&mut self, start: f64, amplitude: f64, live: &Liveliness) {
        if live.blinks && self.rng.unit() < gaze_blink_chance(amplitude) {
            self.recent.push(start);
        }
    }

    /// Lid closure at `t`.
    pub fn at(&mut self, t: f64, ctx: &Context, live: &Liveliness, script: &Script) -> f64 {
        if live.blinks {
            let mut next = match self.next {
                Some(n) => n,
                None => t + self.rng.unit() * self.interval(ctx, live),
            };
            while next <= t {
                self.recent.push(next);
                next += self.interval(ctx, live);
            }
            self.next = Some(next);
        }
        let span = CLOSING + CLOSED + OPENING;
        self.recent.retain(|&s| t - s < span);
        let scripted = script
            .blinks
            .iter()
            .filter(|&&s| s <= t && t - s < span)
            .map(|&s| profile(t - s));
        self.recent
            .iter()
            .map(|&s| profile(t - s))
            .chain(scripted)
            .fold(0.0, f64::max)
    }
}
