//! `/ws/bml`: a BML realizer for live agents. Each text message is a
//! block; the server schedules it and sends its BML feedback over the same
//! socket as the block plays (`blockProgress` at its start and end,
//! `syncPointProgress` at every sync point, `warningFeedback` for what it
//! skips), with `globalTime` in seconds since the socket opened.
//!
//! Composition (BML 1.0): a MERGE block starts at once beside what is
//! playing; an APPEND block starts when everything before it has ended; a
//! REPLACE block stops what is playing (no more of its feedback comes; an
//! interrupted block's end is sent at once) and starts at once. A bad
//! block gets a `warningFeedback` of type `PARSING_FAILED` with the
//! located error, and changes nothing that is playing.
//!
//! The socket plays the feedback; the faces drawn from a block come from
//! `POST /api/bml` (the same schedule), not from this socket.

use std::sync::Arc;
use std::time::Duration;

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::response::Response;
use tokio::time::Instant;

use super::ws::WS_MESSAGE_LIMIT;
use super::AppState;
use crate::http::ApiError;

/// Most feedback messages waiting on one socket (a client sending
/// blocks faster than they play is told so, and its block is refused).
const MAX_PENDING: usize = 100_000;

pub(super) async fn ws_bml(
    State(state): State<Arc<AppState>>,
    upgrade: WebSocketUpgrade,
) -> Result<Response, ApiError> {
    let slot = super::ws::slot(&state)?;
    Ok(upgrade
        .max_message_size(WS_MESSAGE_LIMIT)
        .max_frame_size(WS_MESSAGE_LIMIT)
        .on_upgrade(move |socket| async move {
            session(socket).await;
            drop(slot);
        }))
}

/// One feedback message due at `at`, of block number `block`.
struct Due {
    at: Instant,
    block: usize,
    xml: String,
}

/// A block that has been started and not yet ended.
struct Playing {
    number: usize,
    id: String,
    character: Option<String>,
    ends: Instant,
}

async fn session(mut socket: WebSocket) {
    let opened = Instant::now();
    let mut pending: Vec<Due> = Vec::new();
    let mut playing: Vec<Playing> = Vec::new();
    let mut count = 0usize;
    loop {
        let next = pending.iter().map(|d| d.at).min();
        let wake = next.unwrap_or_else(|| Instant::now() + Duration::from_secs(3600));
        tokio::select! {
            msg = socket.recv() => {
                let text = match msg {
                    Some(Ok(Message::Text(t))) => t.to_string(),
                    Some(Ok(Message::Close(_))) | None | Some(Err(_)) => return,
                    Some(Ok(_)) => continue,
                };
                let now = Instant::now();
                playing.retain(|p| p.ends > now);
                match accept(&text, now, opened, &mut playing, &mut pending, count) {
                    Ok(()) => count += 1,
                    Err(xml) => {
                        if socket.send(Message::Text(xml.into())).await.is_err() {
                            return;
                        }
                    }
                }
            }
            _ = tokio::time::sleep_until(wake), if next.is_some() => {
                let now = Instant::now();
                // Everything due, in order.
                pending.sort_by_key(|d| d.at);
                let due: Vec<Due> = {
                    let k = pending.partition_point(|d| d.at <= now);
                    pending.drain(..k).collect()
                };
                for d in due {
                    if socket.send(Message::Text(d.xml.into())).await.is_err() {
                        return;
                    }
                }
            }
        }
    }
}

/// Schedules a block's feedback by its composition; the error feedback of
/// a bad block.
fn accept(
    text: &str,
    now: Instant,
    opened: Instant,
    playing: &mut Vec<Playing>,
    pending: &mut Vec<Due>,
    number: usize,
) -> Result<(), String> {
    use expression::bml::{block_progress, warning_feedback, Block, Composition};
    let failed = |id: &str, m: &str| warning_feedback(id, "PARSING_FAILED", None, m);
    let block = Block::parse(text, "block.xml").map_err(|e| failed("", &e.to_string()))?;
    let schedule = block
        .schedule()
        .map_err(|e| failed(&block.id, &e.to_string()))?;
    block
        .realize(&schedule)
        .map_err(|e| failed(&block.id, &e.to_string()))?;
    let count = block.warnings.len()
        + 2
        + schedule
            .behaviours
            .iter()
            .map(|b| b.points.len())
            .sum::<usize>();
    if pending.len() + count > MAX_PENDING {
        return Err(failed(&block.id, &format!("{} feedback messages are waiting on this socket, the most it keeps; send blocks as they end", pending.len())));
    }
    let start = match block.composition {
        Composition::Merge => now,
        Composition::Append => playing.iter().map(|p| p.ends).max().unwrap_or(now).max(now),
        Composition::Replace => {
            // What is playing stops: its feedback is dropped, its end sent now.
            let stopped: Vec<usize> = playing.iter().map(|p| p.number).collect();
            pending.retain(|d| !stopped.contains(&d.block));
            let t = (now - opened).as_secs_f64();
            for p in playing.drain(..) {
                pending.push(Due {
                    at: now,
                    block: p.number,
                    xml: block_progress(&p.id, true, p.character.as_deref(), t),
                });
            }
            now
        }
    };
    // globalTime: seconds since the socket opened.
    for (t, xml) in schedule.feedback(&block, (start - opened).as_secs_f64()) {
        pending.push(Due {
            at: start + Duration::from_secs_f64(t),
            block: number,
            xml,
        });
    }
    playing.push(Playing {
        number,
        id: block.id.clone(),
        character: block.character_id.clone(),
        ends: start + Duration::from_secs_f64(schedule.end),
    });
    Ok(())
}
