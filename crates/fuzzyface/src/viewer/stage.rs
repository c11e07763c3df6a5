//! The server's one shared live face, for `/ws/bml?shared=true`: an agent
//! drives it with BML blocks, and any page or client watches it.
//!
//! Every shared socket's blocks go to one [`Live`] realizer on one clock
//! (seconds since the server started), with BML's composition rules across
//! all of them: a REPLACE from one client cuts what another started. All
//! the feedback goes to every shared socket, as a BML realizer's feedback
//! goes to every listener; a refused block's `warningFeedback` goes only to
//! its sender.
//!
//! A ticker task plays the face at [`STAGE_FPS`] frames a second while any
//! shared socket is open (the idle living face between blocks) and
//! publishes each frame's JSON once for all watchers. It starts with the
//! first shared socket and stops when the last closes.

use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use expression::bml::live::{Live, Refused};
use tokio::sync::broadcast;
use tokio::time::Instant;

use super::api::sampled_frame;
use super::AppState;

/// Frames a second of the shared face.
pub const STAGE_FPS: u32 = 25;
/// Feedback messages a shared socket may fall behind before it is closed.
const FEEDBACK_BACKLOG: usize = 4096;
/// Frames a watcher may fall behind; older ones are skipped.
const FRAME_BACKLOG: usize = 8;

struct Inner {
    live: Live,
    /// The idle living face between blocks.
    idle: Option<expression::Behaviour>,
    scratch: Option<expression::SystemScratch>,
    running: bool,
}

pub struct Stage {
    opened: Instant,
    inner: Mutex<Inner>,
    feedback: broadcast::Sender<Arc<str>>,
    frames: broadcast::Sender<(f64, Arc<str>)>,
    wake: tokio::sync::Notify,
}

/// One shared socket's view: all feedback, and the frames.
pub struct Watch {
    pub feedback: broadcast::Receiver<Arc<str>>,
    /// Each frame's time and JSON.
    pub frames: broadcast::Receiver<(f64, Arc<str>)>,
}

impl Default for Stage {
    fn default() -> Stage {
        Stage {
            opened: Instant::now(),
            inner: Mutex::new(Inner {
                live: Live::new(),
                idle: None,
                scratch: None,
                running: false,
            }),
            feedback: broadcast::channel(FEEDBACK_BACKLOG).0,
            frames: broadcast::channel(FRAME_BACKLOG).0,
            wake: tokio::sync::Notify::new(),
        }
    }
}

impl Stage {
    fn lock(&self) -> MutexGuard<'_, Inner> {
        // A panic while held cannot leave the realizer half-updated in a
        // way that matters more than stopping the face: go on with it.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Seconds since the stage opened.
    fn clock(&self, at: Instant) -> f64 {
        (at - self.opened).as_secs_f64()
    }

    /// Joins the stage (starting its ticker if it is not running).
    pub fn watch(state: &Arc<AppState>) -> Watch {
        let stage = &state.stage;
        let mut inner = stage.lock();
        let w = Watch {
            feedback: stage.feedback.subscribe(),
            frames: stage.frames.subscribe(),
        };
        if !inner.running {
            inner.running = true;
            tokio::spawn(run(state.clone()));
        }
        w
    }

    /// Plays `text` on the shared face now, by its composition; returns
    /// when it starts. With no shared socket open, nobody hears the
    /// feedback that fell due before now: it is dropped.
    pub fn submit(state: &AppState, text: &str) -> Result<f64, Refused> {
        let stage = &state.stage;
        let now = stage.clock(Instant::now());
        let performer = performer(state);
        let mut inner = stage.lock();
        if !inner.running {
            inner.live.due(now);
        }
        let start = inner.live.submit(text, "block.xml", now, &performer)?;
        drop(inner);
        stage.wake.notify_one();
        Ok(start)
    }
}

fn performer(state: &AppState) -> expression::Performer<'_> {
    expression::Performer::new(&state.system)
        .with_display(state.display.as_deref())
        .with_liveliness(
            expression::Liveliness::default(),
            state.system.config().seed,
        )
        .with_emotions(Some(&state.emotions))
}

/// The ticker: feedback as it falls due, a frame every 1/[`STAGE_FPS`] s,
/// until no shared socket is left.
async fn run(state: Arc<AppState>) {
    let stage = &state.stage;
    let period = Duration::from_secs_f64(1.0 / f64::from(STAGE_FPS));
    let performer = performer(&state);
    let mut next_frame = Instant::now();
    loop {
        let wake = {
            let mut inner = stage.lock();
            if stage.feedback.receiver_count() == 0 {
                inner.running = false;
                return;
            }
            let now = Instant::now();
            for xml in inner.live.due(stage.clock(now)) {
                let _ = stage.feedback.send(xml.into());
            }
            let frame = (now >= next_frame).then(|| {
                let t = stage.clock(next_frame);
                let Inner {
                    live,
                    idle,
                    scratch,
                    ..
                } = &mut *inner;
                let scratch = scratch.get_or_insert_with(|| state.system.scratch());
                live.frame(t, &performer, scratch).unwrap_or_else(|| {
                    let idle = idle.get_or_insert_with(|| performer.behaviour(&Default::default()));
                    performer.perform_live(&expression::Esv::NEUTRAL, t, idle, scratch)
                })
            });
            if let Some(f) = frame {
                let _ = stage
                    .frames
                    .send((f.time, crate::wire::text(&sampled_frame(&f)).into()));
                next_frame += period;
                while next_frame < now {
                    next_frame += period;
                }
            }
            let feedback = inner
                .live
                .next_due()
                .map(|t| stage.opened + Duration::from_secs_f64(t.max(0.0)));
            feedback.map_or(next_frame, |f| f.min(next_frame))
        };
        tokio::select! {
            _ = tokio::time::sleep_until(wake) => {}
            _ = stage.wake.notified() => {}
        }
    }
}
