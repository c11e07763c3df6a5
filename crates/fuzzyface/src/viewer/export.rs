//! `POST /api/export`: the face as a file, as `fuzzyface export` writes it.
//!
//! - `format=glb` (the default): the posed face (the body is a pose, as
//!   `/api/render` takes it) with the morph targets `targets=muscles|arkit|both`
//!   picks;
//! - `format=obj`: the posed face as one mesh;
//! - `format=vrm`: the VRM 1.0 avatar (an empty body: an app sets its
//!   expressions);
//! - `format=vrma`: a timeline as a VRM Animation (the body is a timeline
//!   as `/api/timeline` takes it, with `fps`, `still` and
//!   `expressions=presets|muscles|arkit`).

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Query, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::Deserialize;

use super::api::{is_json, liveliness, pose, timeline_states};
use super::{body, body_pose_input, query, query_param, AppState, TIMELINE_LIMIT};
use crate::export::gltf::Targets;
use crate::export::vrma::Expressions;
use crate::http::ApiError;
use crate::params::{self, FaceFormat};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ExportQuery {
    format: Option<String>,
    targets: Option<String>,
    expressions: Option<String>,
    fps: Option<String>,
    still: Option<String>,
}

/// `?targets=`: a glb's morph targets, as `export --targets` takes them.
fn targets(s: &str) -> Result<Targets, params::ParamError> {
    match s.trim() {
        "muscles" => Ok(Targets::Muscles),
        "arkit" => Ok(Targets::Arkit),
        "both" => Ok(Targets::Both),
        _ => Err(params::ParamError(format!(
            "unknown targets `{}`; expected muscles, arkit or both",
            crate::wire::cut(s)
        ))),
    }
}

/// `?expressions=`: what a VRM Animation drives, as `export --expressions`.
fn expressions(s: &str) -> Result<Expressions, params::ParamError> {
    match s.trim() {
        "presets" => Ok(Expressions::Presets),
        "muscles" => Ok(Expressions::Muscles),
        "arkit" => Ok(Expressions::Arkit),
        _ => Err(params::ParamError(format!(
            "unknown expressions `{}`; expected presets, muscles or arkit",
            crate::wire::cut(s)
        ))),
    }
}

/// A query parameter that only some formats take, refused for the rest.
fn only_for(given: bool, name: &str, which: &str) -> Result<(), ApiError> {
    if given {
        return Err(ApiError::bad(
            format!("query `{name}`: only format={which} takes it"),
            Some(name),
        ));
    }
    Ok(())
}

/// The face as a file (see the module docs).
pub(super) async fn api_export(
    State(state): State<Arc<AppState>>,
    q: Result<Query<ExportQuery>, axum::extract::rejection::QueryRejection>,
    headers: axum::http::HeaderMap,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let format = query_param(q.format.as_deref(), "format", params::export_format)?
        .unwrap_or(FaceFormat::Glb);
    let kind = query_param(q.targets.as_deref(), "targets", targets)?;
    let flavour = query_param(q.expressions.as_deref(), "expressions", expressions)?;
    if format != FaceFormat::Glb && kind.is_some_and(|k| k != Targets::Muscles) {
        return Err(ApiError::bad(
            match format {
                FaceFormat::Obj => "query `targets`: picks a glb's morph targets; an OBJ is one posed mesh (use format=glb)",
                FaceFormat::Vrm => "query `targets`: a VRM has both sets (the muscles' and ARKit's 52)",
                _ => "query `targets`: a VRM Animation drives expressions (see `expressions`)",
            },
            Some("targets"),
        ));
    }
    if format != FaceFormat::Vrma {
        only_for(flavour.is_some(), "expressions", "vrma")?;
        only_for(q.fps.is_some(), "fps", "vrma")?;
        only_for(q.still.is_some(), "still", "vrma")?;
    }
    let face = state.face.clone();
    let worker = state.clone();
    let bytes = match format {
        FaceFormat::Vrm => {
            let b = body(b, TIMELINE_LIMIT)?;
            if !b.iter().all(u8::is_ascii_whitespace) {
                return Err(ApiError::bad(
                    "format=vrm is the avatar, whose expressions an app sets: send an empty body (a timeline goes to format=vrma)",
                    None,
                ));
            }
            state
                .heavy
                .run(move || crate::export::vrm::vrm(&face, &worker.system))
                .await?
        }
        FaceFormat::Vrma => {
            let b = body(b, TIMELINE_LIMIT)?;
            let fps = query_param(q.fps.as_deref(), "fps", params::fps)?.unwrap_or(25);
            let live = liveliness(q.still.as_deref())?;
            let json = is_json(&headers);
            let flavour = flavour.unwrap_or_default();
            state
                .heavy
                .run(move || {
                    let (states, speech, _) = timeline_states(&worker, &b, json, fps, live)?;
                    Ok::<_, ApiError>(crate::export::vrma::vrma(
                        &face,
                        &states,
                        speech.as_ref(),
                        flavour,
                    ))
                })
                .await??
        }
        FaceFormat::Glb | FaceFormat::Obj => {
            let (input, look, style) = body_pose_input(&super::body(b, super::JSON_LIMIT)?)?;
            state.system_for(style.as_deref())?;
            let kind = kind.unwrap_or_default();
            state
                .heavy
                .run(move || {
                    let system = worker.system_for(style.as_deref()).expect("checked above");
                    let a = look.apply(pose(&worker, system, &input));
                    if format == FaceFormat::Glb {
                        crate::export::gltf::glb(&face, &a, None, kind)
                    } else {
                        crate::export::obj::obj(&face, &a).into_bytes()
                    }
                })
                .await?
        }
    };
    let ctype = match format {
        FaceFormat::Obj => "model/obj",
        _ => "model/gltf-binary",
    };
    let name = format!("attachment; filename=\"fuzzyface.{}\"", format.id());
    Ok((
        [
            (header::CONTENT_TYPE, ctype.to_string()),
            (header::CONTENT_DISPOSITION, name),
        ],
        bytes,
    )
        .into_response())
}
