//! A live realizer: blocks arrive one by one while others play, on one
//! clock (seconds, from whatever origin the caller keeps, not decreasing).
//!
//! Composition (BML 1.0, section "Composition"):
//! - a MERGE block starts at once, beside what is playing;
//! - an APPEND block starts when everything before it has ended;
//! - a REPLACE block stops what is playing (no more of its feedback is
//!   sent; its `blockProgress` end is sent at once) and starts at once.
//!
//! A bad block is refused with a `warningFeedback` of type
//! `PARSING_FAILED` carrying the located error, and changes nothing that
//! plays. [`Live::due`] hands out the feedback in time order as it falls
//! due; [`Live::frame`] samples the face at a time: the newest playing
//! block's frame, with the muscles of the other playing blocks on top (the
//! largest contraction of each muscle, the most closed lids).

use model::Fmcv;

use super::schedule::{block_progress, warning_feedback};
use super::{Block, Composition, Realization};
use crate::behaviour::Behaviour;
use crate::{Performed, Performer, SystemScratch};

/// Most feedback messages waiting at once: a client sending blocks faster
/// than they play is told so, and its block is refused.
pub const MAX_PENDING: usize = 100_000;

/// A block that has been started and not yet ended.
struct Started {
    number: usize,
    id: String,
    character: Option<String>,
    start: f64,
    end: f64,
    realization: Realization,
    /// The block's living face (blinks, gaze, head), stepped as it plays.
    behaviour: Behaviour,
}

/// A feedback message due at `at`, of block number `block`.
struct Due {
    at: f64,
    block: usize,
    xml: String,
}

/// A refused block: the `warningFeedback` to send back and the error
/// alone.
#[derive(Debug, Clone, PartialEq)]
pub struct Refused {
    pub feedback: String,
    pub message: String,
}

/// The live realizer's state (see the module's docs).
#[derive(Default)]
pub struct Live {
    playing: Vec<Started>,
    pending: Vec<Due>,
    count: usize,
}

impl Live {
    pub fn new() -> Live {
        Live::default()
    }

    /// Reads, schedules and realizes `text` (named `file` in errors) and
    /// starts it by its composition at `now`; `performer` makes its
    /// living face. Returns the time it starts.
    pub fn submit(
        &mut self,
        text: &str,
        file: &str,
        now: f64,
        performer: &Performer,
    ) -> Result<f64, Refused> {
        let refuse = |id: &str, message: String| Refused {
            feedback: warning_feedback(id, "PARSING_FAILED", None, &message),
            message,
        };
        let block = Block::parse(text, file).map_err(|e| refuse("", e.to_string()))?;
        let schedule = block
            .schedule()
            .map_err(|e| refuse(&block.id, e.to_string()))?;
        let names = performer.emotions.map(|s| s.names()).unwrap_or_default();
        let realization = block
            .realize_with(&schedule, &names)
            .map_err(|e| refuse(&block.id, e.to_string()))?;
        self.playing.retain(|p| p.end > now);
        let count = block.warnings.len()
            + 2
            + schedule
                .behaviours
                .iter()
                .map(|b| b.points.len())
                .sum::<usize>();
        if self.pending.len() + count > MAX_PENDING {
            return Err(refuse(
                &block.id,
                format!(
                    "{} feedback messages are waiting, the most kept; send blocks as they end",
                    self.pending.len()
                ),
            ));
        }
        let start = match block.composition {
            Composition::Merge => now,
            Composition::Append => self.playing.iter().map(|p| p.end).fold(now, f64::max),
            Composition::Replace => {
                let stopped: Vec<usize> = self.playing.iter().map(|p| p.number).collect();
                self.pending.retain(|d| !stopped.contains(&d.block));
                for p in self.playing.drain(..) {
                    self.pending.push(Due {
                        at: now,
                        block: p.number,
                        xml: block_progress(&p.id, true, p.character.as_deref(), now),
                    });
                }
                now
            }
        };
        let number = self.count;
        self.count += 1;
        for (t, xml) in schedule.feedback(&block, start) {
            self.pending.push(Due {
                at: start + t,
                block: number,
                xml,
            });
        }
        let p = Performer {
            visemes: realization.speech.as_ref(),
            ..*performer
        };
        let behaviour = p.behaviour(&realization.timeline.script);
        self.playing.push(Started {
            number,
            id: block.id,
            character: block.character_id,
            start,
            end: start + schedule.end,
            realization,
            behaviour,
        });
        Ok(start)
    }

    /// When the next feedback falls due, if any waits.
    pub fn next_due(&self) -> Option<f64> {
        self.pending.iter().map(|d| d.at).min_by(f64::total_cmp)
    }

    /// The feedback due by `now`, in time order (taken).
    pub fn due(&mut self, now: f64) -> Vec<String> {
        self.pending.sort_by(|a, b| a.at.total_cmp(&b.at));
        let k = self.pending.partition_point(|d| d.at <= now);
        self.pending.drain(..k).map(|d| d.xml).collect()
    }

    /// Whether a block is playing or waiting to (an APPEND) at `now`, or
    /// feedback is still due.
    pub fn busy(&self, now: f64) -> bool {
        !self.pending.is_empty() || self.playing.iter().any(|p| p.end > now)
    }

    /// The face at `now` (see the module's docs), `None` when no block
    /// plays then. Calls must not go back in time: each block's living
    /// face steps forward.
    pub fn frame(
        &mut self,
        now: f64,
        performer: &Performer,
        scratch: &mut SystemScratch,
    ) -> Option<Performed> {
        let mut frames: Vec<Performed> = Vec::new();
        for b in self
            .playing
            .iter_mut()
            .filter(|b| (b.start..=b.end).contains(&now))
        {
            let t = now - b.start;
            let r = &b.realization;
            let p = Performer {
                visemes: r.speech.as_ref(),
                ..*performer
            };
            let mut f = p.perform_timeline_at(
                &r.timeline,
                &r.timeline.sample(t),
                t,
                &mut b.behaviour,
                scratch,
            );
            r.overlay(&mut f);
            frames.push(f);
        }
        let mut newest = frames.pop()?;
        if !frames.is_empty() {
            let mut v = *newest.fmcv.values();
            for f in &frames {
                for (k, (a, b)) in v.iter_mut().zip(f.fmcv.values()).enumerate() {
                    *a = a.max(*b);
                    if let Some(sides) = &mut newest.sides {
                        let (l, r) = &mut sides[k];
                        (*l, *r) = (l.max(*b), r.max(*b));
                    }
                }
                newest.motion.blink = newest.motion.blink.max(f.motion.blink);
            }
            newest.fmcv = Fmcv::new(v).unwrap_or(newest.fmcv);
        }
        newest.time = now;
        Some(newest)
    }
}
