//! `/ws/bml`: a BML realizer for live agents. Each text message is a
//! block; the server schedules it and sends its BML feedback over the same
//! socket as the block plays (`blockProgress` at its start and end,
//! `syncPointProgress` at every sync point, `warningFeedback` for what it
//! skips), with `globalTime` in seconds since the socket opened.
//!
//! Composition and refusals are [`expression::bml::live`]'s: a MERGE block
//! starts at once beside what is playing; an APPEND block starts when
//! everything before it has ended; a REPLACE block stops what is playing
//! (no more of its feedback comes; an interrupted block's end is sent at
//! once) and starts at once. A bad block gets a `warningFeedback` of type
//! `PARSING_FAILED` with the located error, and changes nothing that is
//! playing.
//!
//! `?fps=N` (1 to 240) also plays the live face on the socket: N text
//! frames a second, each the JSON object `/api/bml` gives per frame
//! (`time` since the socket opened, `esv`, `mode`, `fmcv`, `weights`,
//! `wrinkles`, `state`, `motion`), the blocks' faces while they play and
//! the idle living face between them (`still=true`: no idle motion).
//! Feedback messages start with `<`, frames with `{`.
//!
//! `?shared=true` plays the blocks on the server's one shared face instead
//! of the socket's own ([`super::stage`]): every shared socket drives it
//! and gets all its feedback, `globalTime` and the frames' `time` count
//! from the server's start, and with `?fps=N` (1 to 25) the socket also
//! watches it. The viewer page follows it this way, so a page shows what
//! an agent on another socket sends. `still` does not apply to it.

use std::sync::Arc;
use std::time::Duration;

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Query, State};
use axum::response::Response;
use expression::bml::live::Live;
use serde::Deserialize;
use tokio::time::Instant;

use super::api::{liveliness, sampled_frame};
use super::stage::{Stage, STAGE_FPS};
use super::ws::WS_MESSAGE_LIMIT;
use super::{query, query_param, AppState};
use crate::http::ApiError;
use crate::params;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BmlWsQuery {
    fps: Option<String>,
    still: Option<String>,
    shared: Option<String>,
}

/// `?shared=`: the shared face, or the socket's (the request's) own.
pub(super) fn shared(v: Option<&str>) -> Result<bool, ApiError> {
    match v {
        None | Some("false") => Ok(false),
        Some("true") => Ok(true),
        Some(other) => Err(ApiError::bad(
            format!(
                "query `shared`: expected true or false, found `{}`",
                params::cut(other)
            ),
            Some("shared"),
        )),
    }
}

pub(super) async fn ws_bml(
    State(state): State<Arc<AppState>>,
    q: Result<Query<BmlWsQuery>, axum::extract::rejection::QueryRejection>,
    upgrade: WebSocketUpgrade,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let fps = query_param(q.fps.as_deref(), "fps", params::fps)?;
    let live = liveliness(q.still.as_deref())?;
    let shared = shared(q.shared.as_deref())?;
    if shared {
        if q.still.is_some() {
            return Err(ApiError::bad(
                "query `still`: the shared face is the server's living face; `still` applies only to a socket's own face (leave out `shared`)",
                Some("still"),
            ));
        }
        if let Some(f) = fps.filter(|&f| f > STAGE_FPS) {
            return Err(ApiError::bad(
                format!("query `fps`: the shared face plays {STAGE_FPS} frames a second; expected 1 to {STAGE_FPS}, found {f}"),
                Some("fps"),
            ));
        }
    }
    let slot = super::ws::slot(&state)?;
    if shared {
        return Ok(upgrade
            .max_message_size(WS_MESSAGE_LIMIT)
            .max_frame_size(WS_MESSAGE_LIMIT)
            .on_upgrade(move |socket| async move {
                shared_session(state, socket, fps).await;
                drop(slot);
            }));
    }
    Ok(upgrade
        .max_message_size(WS_MESSAGE_LIMIT)
        .max_frame_size(WS_MESSAGE_LIMIT)
        .on_upgrade(move |socket| async move {
            session(state, socket, fps, live).await;
            drop(slot);
        }))
}

async fn session(
    state: Arc<AppState>,
    mut socket: WebSocket,
    fps: Option<u32>,
    live: expression::Liveliness,
) {
    let opened = Instant::now();
    let clock = |at: Instant| (at - opened).as_secs_f64();
    let performer = expression::Performer::new(&state.system)
        .with_display(state.display.as_deref())
        .with_liveliness(live, state.system.config().seed)
        .with_emotions(Some(&state.emotions));
    let mut realizer = Live::new();
    // The idle face between blocks.
    let mut idle = performer.behaviour(&Default::default());
    let mut scratch = state.system.scratch();
    let period = fps.map(|f| Duration::from_secs_f64(1.0 / f64::from(f)));
    let mut next_frame = opened;
    loop {
        let feedback = realizer
            .next_due()
            .map(|t| opened + Duration::from_secs_f64(t.max(0.0)));
        let wake = match (feedback, period) {
            (Some(f), Some(_)) => Some(f.min(next_frame)),
            (f, None) => f,
            (None, Some(_)) => Some(next_frame),
        };
        tokio::select! {
            msg = socket.recv() => {
                let submit = |t: &str| realizer.submit(t, "block.xml", clock(Instant::now()), &performer).map(|_| ());
                if !on_message(&mut socket, msg, submit).await {
                    return;
                }
            }
            _ = tokio::time::sleep_until(wake.unwrap_or(opened)), if wake.is_some() => {
                let now = Instant::now();
                for xml in realizer.due(clock(now)) {
                    if socket.send(Message::Text(xml.into())).await.is_err() {
                        return;
                    }
                }
                if let Some(p) = period.filter(|_| now >= next_frame) {
                    let t = clock(next_frame);
                    let f = realizer.frame(t, &performer, &mut scratch).unwrap_or_else(|| {
                        performer.perform_live(&expression::Esv::NEUTRAL, t, &mut idle, &mut scratch)
                    });
                    let json = crate::wire::text(&sampled_frame(&f));
                    let sent = tokio::time::timeout(state.limits.send_timeout, socket.send(Message::Text(json.into()))).await;
                    if !matches!(sent, Ok(Ok(()))) {
                        return;
                    }
                    // A slow reader skips frames rather than queueing them.
                    next_frame += p;
                    let late = Instant::now();
                    while next_frame < late {
                        next_frame += p;
                    }
                }
            }
        }
    }
}

/// A socket on the shared face: its blocks go to the stage; it gets all the
/// stage's feedback, its own refusals, and with `fps` the frames (a slow
/// reader skips frames; one that falls [`super::stage`]'s feedback backlog
/// behind is closed).
async fn shared_session(state: Arc<AppState>, mut socket: WebSocket, fps: Option<u32>) {
    use tokio::sync::broadcast::error::RecvError;
    let mut watch = Stage::watch(&state);
    let every = fps.map(|f| 1.0 / f64::from(f));
    let mut next = f64::NEG_INFINITY;
    loop {
        tokio::select! {
            msg = socket.recv() => {
                if !on_message(&mut socket, msg, |t| Stage::submit(&state, t).map(|_| ())).await {
                    return;
                }
            }
            fb = watch.feedback.recv() => match fb {
                Ok(xml) => {
                    if socket.send(Message::Text(xml.as_ref().into())).await.is_err() {
                        return;
                    }
                }
                Err(RecvError::Lagged(n)) => {
                    let reason = format!("{n} feedback messages behind; read faster");
                    let _ = socket.send(Message::Close(Some(axum::extract::ws::CloseFrame {
                        code: 1008,
                        reason: reason.into(),
                    }))).await;
                    return;
                }
                Err(RecvError::Closed) => return,
            },
            fr = watch.frames.recv(), if every.is_some() => match fr {
                Ok((t, json)) => {
                    if t + 1e-6 < next {
                        continue;
                    }
                    next = t + every.unwrap_or(0.0);
                    let sent = tokio::time::timeout(state.limits.send_timeout, socket.send(Message::Text(json.as_ref().into()))).await;
                    if !matches!(sent, Ok(Ok(()))) {
                        return;
                    }
                }
                Err(RecvError::Lagged(_)) => continue,
                Err(RecvError::Closed) => return,
            },
        }
    }
}

/// One received message: a text message is a block for `submit`, whose
/// refusal goes back to the sender. `false` when the socket is done (a
/// close, an error, a failed send).
async fn on_message(
    socket: &mut WebSocket,
    msg: Option<Result<Message, axum::Error>>,
    submit: impl FnOnce(&str) -> Result<(), expression::bml::live::Refused>,
) -> bool {
    match msg {
        Some(Ok(Message::Text(t))) => match submit(&t) {
            Ok(()) => true,
            Err(refused) => socket
                .send(Message::Text(refused.feedback.into()))
                .await
                .is_ok(),
        },
        Some(Ok(Message::Close(_))) | None | Some(Err(_)) => false,
        Some(Ok(_)) => true,
    }
}
