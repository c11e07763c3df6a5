//! `fuzzyface serve`: the live viewer page and the HTTP + WebSocket API.
//! This module holds the state, the router and the request helpers;
//! `api` the endpoints, `ws` the WebSocket, [`rig`] the glb the page
//! draws. The limits, guards and accept loop are [`crate::http`]'s.

use std::sync::Arc;

use anyhow::Result;
use axum::body::Bytes;
use axum::extract::DefaultBodyLimit;
use axum::http::StatusCode;
use axum::routing::{get, post};
use axum::Router;
use expression::{DisplayRules, Esv, System};
use face::Face;

use crate::http::guard::{check_request, Access, Guard, Heavy, Limits};
use crate::http::{body, html, method_not_allowed, not_found, query, run_until_ctrl_c, ApiError};
use crate::params::{self, Input};

/// Largest JSON body accepted.
pub const JSON_LIMIT: usize = 64 * 1024;
/// Largest timeline accepted.
pub const TIMELINE_LIMIT: usize = 1024 * 1024;

mod api;
mod bml;
mod bml_ws;
mod export;
pub mod rig;
mod stage;
mod ws;

use api::{
    api_explain, api_fmcv, api_mesh, api_muscles, api_render, api_rig, api_timeline,
    example_timeline, mesh_json, muscles_json, page, presets,
};
use export::api_export;
use ws::ws;

pub(crate) const PAGE: &str = include_str!("page/viewer.html");
/// The page's ES modules (`page/*.js`), served at `/viewer/NAME`.
const SCRIPTS: [(&str, &str); 8] = [
    ("main.js", include_str!("page/main.js")),
    ("state.js", include_str!("page/state.js")),
    ("api.js", include_str!("page/api.js")),
    ("shader.js", include_str!("page/shader.js")),
    ("rig.js", include_str!("page/rig.js")),
    ("controls.js", include_str!("page/controls.js")),
    ("explain.js", include_str!("page/explain.js")),
    ("timeline.js", include_str!("page/timeline.js")),
];

/// One of the page's modules, never cached (a new binary serves new ones).
async fn script(
    axum::extract::Path(name): axum::extract::Path<String>,
    uri: axum::http::Uri,
) -> axum::response::Response {
    use axum::response::IntoResponse;
    match SCRIPTS.iter().find(|(n, _)| *n == name) {
        Some((_, text)) => crate::http::built_in("text/javascript; charset=utf-8", text),
        None => not_found(uri).await.into_response(),
    }
}
pub(crate) const EXAMPLE_TIMELINE: &str = crate::data::TIMELINE;

pub struct AppState {
    pub system: Arc<System>,
    /// The built-in styles over the same rules, for a body's `style`.
    styles: Vec<(&'static str, System)>,
    /// The declared emotions beyond the six (the built-in set).
    pub emotions: expression::EmotionSet,
    pub face: Arc<Face>,
    pub display: Option<Arc<DisplayRules>>,
    pub limits: Limits,
    pub access: Access,
    heavy: Heavy,
    websockets: Arc<tokio::sync::Semaphore>,
    /// The shared live face of `/ws/bml?shared=true`.
    stage: stage::Stage,
    /// Built once; cloning `Bytes` shares the buffer.
    mesh_json: Bytes,
    muscles_json: Bytes,
    rig: Bytes,
}

impl AppState {
    pub fn new(system: System, display: Option<DisplayRules>) -> AppState {
        AppState::with(system, display, Limits::default(), Access::default())
    }

    pub fn with(
        system: System,
        display: Option<DisplayRules>,
        limits: Limits,
        access: Access,
    ) -> AppState {
        let face = Arc::new(crate::scene::cache::face());
        let mesh_json = Bytes::from(mesh_json(&face));
        let muscles_json = Bytes::from(muscles_json());
        let rig = Bytes::from(rig::rig_bytes(&face));
        let styles = expression::BUILT_IN_STYLES
            .iter()
            .map(|&n| {
                let style = expression::Style::built_in(n).expect("a built-in");
                (n, system.without_style().with_style(style))
            })
            .collect();
        AppState {
            system: Arc::new(system),
            styles,
            emotions: expression::EmotionSet::built_in(),
            face,
            display: display.map(Arc::new),
            heavy: Heavy::new(limits.workers, limits.queue),
            websockets: Arc::new(tokio::sync::Semaphore::new(limits.websockets)),
            stage: stage::Stage::default(),
            limits,
            access,
            mesh_json,
            muscles_json,
            rig,
        }
    }
}

impl AppState {
    /// The system a request's `style` asks for: the server's own without
    /// one, else that built-in style over the server's rules.
    pub fn system_for(&self, style: Option<&str>) -> Result<&System, ApiError> {
        let Some(name) = style else {
            return Ok(&self.system);
        };
        self.styles
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| s)
            .ok_or_else(|| {
                ApiError::bad(
                    format!(
                        "field `style`: `{}` is no built-in style; expected one of {} (a server takes a style file as `serve --style FILE`)",
                        params::cut(name),
                        expression::BUILT_IN_STYLES.join(", ")
                    ),
                    Some("style"),
                )
            })
    }
}

/// A body's `style` member, taken out: the name of a built-in style.
fn take_style(v: &mut serde_json::Value) -> Result<Option<String>, ApiError> {
    let Some(map) = v.as_object_mut() else {
        return Ok(None);
    };
    match map.remove("style") {
        None => Ok(None),
        Some(serde_json::Value::String(s)) => Ok(Some(s)),
        Some(other) => Err(ApiError::bad(
            format!(
                "field `style`: expected a style's name such as \"reserved\", found {}",
                params::cut(&other.to_string())
            ),
            Some("style"),
        )),
    }
}

/// An optional query parameter through its [`crate::params`] parser; a bad
/// value is ``query `name`: `` and the parser's message.
fn query_param<T>(
    value: Option<&str>,
    name: &str,
    parse: impl Fn(&str) -> Result<T, params::ParamError>,
) -> Result<Option<T>, ApiError> {
    value
        .map(|v| parse(v).map_err(|e| ApiError::bad(format!("query `{name}`: {e}"), Some(name))))
        .transpose()
}

/// Parses a request body: an ESV object or a muscle object (see
/// [`crate::params::input`]).
pub fn parse_input(text: &[u8]) -> Result<Input, ApiError> {
    params::json(text)
        .and_then(|v| params::input(&v))
        .map_err(ApiError::from)
}

/// [`parse_input`] with the body's `style` member (a built-in's name).
pub fn parse_styled_input(text: &[u8]) -> Result<(Input, Option<String>), ApiError> {
    let mut v = params::json(text).map_err(ApiError::from)?;
    let style = take_style(&mut v)?;
    Ok((params::input(&v).map_err(ApiError::from)?, style))
}

/// An ESV or FMCV body with the still pose's `gaze`, `head` and `blink`
/// members (see [`params::live::take_look`]); an empty body is the
/// neutral face.
fn body_pose_input(b: &[u8]) -> Result<(Input, params::live::LookArgs, Option<String>), ApiError> {
    if b.iter().all(u8::is_ascii_whitespace) {
        return Ok((Input::Esv(Esv::NEUTRAL), Default::default(), None));
    }
    let mut v = params::json(b).map_err(ApiError::from)?;
    let style = take_style(&mut v)?;
    let look = match &mut v {
        serde_json::Value::Object(map) => params::live::take_look(map).map_err(ApiError::from)?,
        _ => Default::default(),
    };
    Ok((params::input(&v).map_err(ApiError::from)?, look, style))
}

pub fn router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(page))
        .route("/viewer/{name}", get(script))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/fmcv", post(api_fmcv))
        .route("/api/explain", get(api_explain).post(api_explain))
        .route("/api/render", post(api_render))
        .route(
            "/api/export",
            post(api_export).layer(DefaultBodyLimit::max(TIMELINE_LIMIT)),
        )
        .route(
            "/api/bml",
            post(bml::api_bml).layer(DefaultBodyLimit::max(TIMELINE_LIMIT)),
        )
        .route("/api/mesh", get(api_mesh))
        .route("/api/rig", get(api_rig))
        .route("/api/muscles", get(api_muscles))
        .route("/api/presets", get(presets))
        .route("/api/emotions", get(api::emotions))
        .route("/api/examples/timeline", get(example_timeline))
        .route(
            "/api/timeline",
            post(api_timeline).layer(DefaultBodyLimit::max(TIMELINE_LIMIT)),
        )
        .route("/ws", get(ws))
        .route("/ws/bml", get(bml_ws::ws_bml))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(JSON_LIMIT))
        .layer(axum::middleware::from_fn_with_state(
            Arc::new(Guard {
                access: state.access.clone(),
                body_timeout: state.limits.body_timeout,
                json_limit: JSON_LIMIT,
                toml_path: Some((
                    &["/api/timeline", "/api/export", "/api/bml"],
                    TIMELINE_LIMIT,
                )),
                guarded: &["/api/", "/ws", "/ws/bml"],
            }),
            check_request,
        ))
        .with_state(state)
}

/// Runs the server until Ctrl-C.
pub fn serve(host: &str, port: u16, state: AppState) -> Result<()> {
    let limits = state.limits.clone();
    run_until_ctrl_c(host, port, router(Arc::new(state)), &limits, |addr| {
        let note = if addr.ip().is_loopback() {
            "only this machine can connect"
        } else {
            "other machines can connect"
        };
        crate::outln!(
            "fuzzyface viewer at http://{addr}/ (bound to {}, {note}; Ctrl-C stops)",
            addr.ip()
        )
    })
}

/// Landmark id -> vertex, in [`face::Landmark::all`]'s order.
pub(crate) fn landmarks(face: &Face) -> crate::wire::Entries<String, u32> {
    crate::wire::Entries(
        face::Landmark::all()
            .iter()
            .map(|l| (l.id().to_string(), face.landmark(*l)))
            .collect(),
    )
}
