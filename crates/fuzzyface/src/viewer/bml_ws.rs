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

use std::sync::Arc;
use std::time::Duration;

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Query, State};
use axum::response::Response;
use expression::bml::live::Live;
use serde::Deserialize;
use tokio::time::Instant;

use super::api::{liveliness, sampled_frame};
use super::ws::WS_MESSAGE_LIMIT;
use super::{query, query_param, AppState};
use crate::http::ApiError;
use crate::params;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BmlWsQuery {
    fps: Option<String>,
    still: Option<String>,
}

pub(super) async fn ws_bml(
    State(state): State<Arc<AppState>>,
    q: Result<Query<BmlWsQuery>, axum::extract::rejection::QueryRejection>,
    upgrade: WebSocketUpgrade,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let fps = query_param(q.fps.as_deref(), "fps", params::fps)?;
    let live = liveliness(q.still.as_deref())?;
    let slot = super::ws::slot(&state)?;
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
        .with_liveliness(live, state.system.config().seed);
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
                let text = match msg {
                    Some(Ok(Message::Text(t))) => t.to_string(),
                    Some(Ok(Message::Close(_))) | None | Some(Err(_)) => return,
                    Some(Ok(_)) => continue,
                };
                let now = clock(Instant::now());
                if let Err(refused) = realizer.submit(&text, "block.xml", now, &performer) {
                    if socket.send(Message::Text(refused.feedback.into())).await.is_err() {
                        return;
                    }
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
