//! `POST /api/bml`: a BML block (the body, XML) scheduled and realized on
//! the server's face: the frames as `/api/timeline` sends them, the
//! schedule as `bml schedule --json` prints it, and the BML feedback a
//! realizer sends while playing it, each with the time it is due.
//!
//! `?shared=true` plays the block on the server's shared face instead
//! ([`super::stage`], as `/ws/bml?shared=true` does) and answers 202 with
//! when it starts there; its feedback goes to the shared sockets.

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Query, State};
use axum::response::Response;
use serde::Deserialize;

use super::api::{json_response, liveliness, sampled_frame, MAX_TIMELINE_WORK};
use super::{body, query, query_param, AppState, TIMELINE_LIMIT};
use crate::http::{internal, ApiError};
use crate::params;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BmlQuery {
    fps: Option<String>,
    still: Option<String>,
    shared: Option<String>,
}

pub(super) async fn api_bml(
    State(state): State<Arc<AppState>>,
    q: Result<Query<BmlQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let b = body(b, TIMELINE_LIMIT)?;
    let fps = query_param(q.fps.as_deref(), "fps", params::fps)?.unwrap_or(25);
    let live = liveliness(q.still.as_deref())?;
    if super::bml_ws::shared(q.shared.as_deref())? {
        if q.fps.is_some() || q.still.is_some() {
            return Err(ApiError::bad(
                "query `shared`: a block for the shared face takes no `fps` or `still`; its frames go to the shared sockets (/ws/bml?shared=true&fps=N)",
                Some("shared"),
            ));
        }
        let text = std::str::from_utf8(&b)
            .map_err(|_| ApiError::bad("the block is not UTF-8 text", None))?;
        let start = super::stage::Stage::submit(&state, text)
            .map_err(|r| ApiError::bad(r.message, None))?;
        let json = crate::wire::text(&crate::wire::bml::SharedStartJson { start });
        let mut r = json_response(json);
        *r.status_mut() = axum::http::StatusCode::ACCEPTED;
        return Ok(r);
    }
    let worker = state.clone();
    let json = state
        .heavy
        .run(move || realize(&worker, &b, fps, live))
        .await??;
    Ok(json_response(json))
}

fn realize(
    state: &AppState,
    b: &[u8],
    fps: u32,
    live: expression::Liveliness,
) -> Result<String, ApiError> {
    let text =
        std::str::from_utf8(b).map_err(|_| ApiError::bad("the block is not UTF-8 text", None))?;
    let located = |e: expression::FileError| {
        ApiError::bad(
            e.to_string(),
            (!e.field.is_empty()).then_some(e.field.as_str()),
        )
    };
    let block = expression::bml::Block::parse(text, "block.xml").map_err(located)?;
    let schedule = block.schedule().map_err(located)?;
    let r = block
        .realize_with(&schedule, &state.emotions.names())
        .map_err(located)?;
    crate::scene::frames::check_length(&r.timeline, fps)
        .map_err(|e| ApiError::bad(e, Some("fps")))?;
    let parts = block.behaviours.len().max(1) as f64;
    let work = r.timeline.frame_count(f64::from(fps)) * parts;
    if work > MAX_TIMELINE_WORK {
        return Err(ApiError::bad(
            format!("{work} frame-behaviours, more than the {MAX_TIMELINE_WORK} one request may take; lower fps or split the block"),
            Some("fps"),
        ));
    }
    let performer = expression::Performer::new(&state.system)
        .with_display(state.display.as_deref())
        .with_liveliness(live, state.system.config().seed)
        .with_emotions(Some(&state.emotions));
    let frames = r.frames(&performer, f64::from(fps));
    let warnings: Vec<String> = block
        .warnings
        .iter()
        .map(|w| format!("block.xml:{}:{}: {}", w.line, w.column, w.message))
        .collect();
    let composition = block.composition.id();
    let body = crate::wire::bml::RealizedJson {
        duration: r.timeline.duration,
        fps,
        frames: frames.iter().map(sampled_frame).collect(),
        schedule: crate::wire::bml::ScheduleJson::of(&schedule, composition, &warnings),
        feedback: schedule
            .feedback(&block, 0.0)
            .into_iter()
            .map(|(time, xml)| crate::wire::bml::FeedbackJson { time, xml })
            .collect(),
    };
    serde_json::to_string(&body).map_err(|e| internal("BML JSON", e))
}
