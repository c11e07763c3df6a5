//! `fuzzyface serve`: the live viewer page and the HTTP + WebSocket API.
//! This module holds the state, the router, the errors and the request
//! helpers; [`api`] the endpoints, [`ws`] the WebSocket, [`guard`] the
//! limits and checks that keep clients apart, [`listen`] the accept loop.

use std::net::SocketAddr;
use std::sync::Arc;

use anyhow::{Context, Result};
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Query};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use expression::{DisplayRules, Esv, System};
use face::Face;
use serde_json::{Map, Value};

use crate::params::{self, FieldError, Input};
use guard::{Access, Heavy, Limits};

/// Largest JSON body accepted.
pub const JSON_LIMIT: usize = 64 * 1024;
/// Largest timeline accepted.
pub const TIMELINE_LIMIT: usize = 1024 * 1024;

mod api;
pub mod guard;
mod listen;
pub mod rig;
pub mod study;
mod ws;

use api::*;
use ws::ws;

const PAGE: &str = include_str!("viewer.html");
const EXAMPLE_TIMELINE: &str = crate::data::TIMELINE;

pub struct AppState {
    pub system: Arc<System>,
    pub face: Arc<Face>,
    pub display: Option<Arc<DisplayRules>>,
    pub limits: Limits,
    pub access: Access,
    heavy: Heavy,
    websockets: Arc<tokio::sync::Semaphore>,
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
        let face = Arc::new(Face::new());
        let mesh_json = Bytes::from(mesh_json(&face));
        let muscles_json = Bytes::from(muscles_json());
        let rig = Bytes::from(rig::rig_bytes(&face));
        AppState {
            system: Arc::new(system),
            face,
            display: display.map(Arc::new),
            heavy: Heavy::new(limits.workers, limits.queue),
            websockets: Arc::new(tokio::sync::Semaphore::new(limits.websockets)),
            limits,
            access,
            mesh_json,
            muscles_json,
            rig,
        }
    }
}

/// An API error: status and a JSON body naming the field.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    message: String,
    field: Option<String>,
    /// Seconds for a `Retry-After` header (503s).
    retry_after: Option<u32>,
}

impl ApiError {
    fn new(status: StatusCode, message: String, field: Option<&str>) -> ApiError {
        ApiError {
            status,
            message,
            field: field.map(str::to_string),
            retry_after: None,
        }
    }

    fn bad(message: impl Into<String>, field: Option<&str>) -> ApiError {
        ApiError::new(StatusCode::BAD_REQUEST, message.into(), field)
    }

    /// 503: every worker is busy and the queue is full.
    fn busy() -> ApiError {
        ApiError {
            retry_after: Some(1),
            ..ApiError::new(
                StatusCode::SERVICE_UNAVAILABLE,
                "the server is busy with other renders, exports and timelines; retry in a second"
                    .into(),
                None,
            )
        }
    }

    fn json(&self) -> String {
        let mut m = Map::new();
        m.insert("error".into(), Value::String(self.message.clone()));
        if let Some(f) = &self.field {
            m.insert("field".into(), Value::String(f.clone()));
        }
        Value::Object(m).to_string()
    }
}

impl From<FieldError> for ApiError {
    fn from(e: FieldError) -> ApiError {
        ApiError::bad(e.to_string(), e.field.as_deref())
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

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = self.json();
        let mut r = (
            self.status,
            [(header::CONTENT_TYPE, "application/json")],
            body,
        )
            .into_response();
        if let Some(s) = self.retry_after {
            r.headers_mut().insert(header::RETRY_AFTER, s.into());
        }
        r
    }
}

/// 413 for a body over `limit` bytes.
fn too_large(limit: usize) -> ApiError {
    ApiError::new(
        StatusCode::PAYLOAD_TOO_LARGE,
        format!("the body is larger than the limit of {limit} bytes"),
        None,
    )
}

fn body(b: Result<Bytes, BytesRejection>, limit: usize) -> Result<Bytes, ApiError> {
    match b {
        Ok(b) => Ok(b),
        Err(e) if e.status() == StatusCode::PAYLOAD_TOO_LARGE => Err(too_large(limit)),
        Err(e) => Err(ApiError::bad(format!("cannot read the body: {e}"), None)),
    }
}

/// Parses a request body: an ESV object or a muscle object (see
/// [`crate::params::input`]).
pub fn parse_input(text: &[u8]) -> Result<Input, ApiError> {
    params::json(text)
        .and_then(|v| params::input(&v))
        .map_err(ApiError::from)
}

fn query<T>(q: Result<Query<T>, axum::extract::rejection::QueryRejection>) -> Result<T, ApiError> {
    q.map(|Query(q)| q)
        .map_err(|e| ApiError::bad(format!("bad query: {}", e.body_text()), None))
}

/// An ESV or FMCV body; an empty body is the neutral face.
fn body_input(b: Result<Bytes, BytesRejection>) -> Result<Input, ApiError> {
    let b = body(b, JSON_LIMIT)?;
    if b.iter().all(u8::is_ascii_whitespace) {
        Ok(Input::Esv(Esv::NEUTRAL))
    } else {
        parse_input(&b)
    }
}

fn internal(what: &str, e: impl std::fmt::Display) -> ApiError {
    ApiError::new(
        StatusCode::INTERNAL_SERVER_ERROR,
        format!("{what} failed: {e}"),
        None,
    )
}

async fn not_found(uri: axum::http::Uri) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        format!(
            "no such endpoint `{}`; the endpoints are listed in the README's API section",
            uri.path()
        ),
        None,
    )
}

async fn method_not_allowed(method: axum::http::Method, uri: axum::http::Uri) -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        format!("`{}` does not take {method}", uri.path()),
        None,
    )
}

pub fn router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(page))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/fmcv", post(api_fmcv))
        .route("/api/explain", get(api_explain).post(api_explain))
        .route("/api/render", post(api_render))
        .route("/api/export", post(api_export))
        .route("/api/mesh", get(api_mesh))
        .route("/api/rig", get(api_rig))
        .route("/api/muscles", get(api_muscles))
        .route("/api/presets", get(presets))
        .route("/api/examples/timeline", get(example_timeline))
        .route(
            "/api/timeline",
            post(api_timeline).layer(DefaultBodyLimit::max(TIMELINE_LIMIT)),
        )
        .route("/ws", get(ws))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(JSON_LIMIT))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            guard::check_request,
        ))
        .with_state(state)
}

/// An HTML page, never cached (a new binary serves a new page).
fn html(page: &'static str) -> Response {
    let mut r = ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], page).into_response();
    r.headers_mut().insert(
        header::CACHE_CONTROL,
        axum::http::HeaderValue::from_static("no-store"),
    );
    r
}

/// Binds `host:port`, tells `on_listen` the address, and serves `app`
/// with `limits` until Ctrl-C.
fn run_until_ctrl_c(
    host: &str,
    port: u16,
    app: Router,
    limits: &Limits,
    on_listen: impl FnOnce(SocketAddr) -> Result<()>,
) -> Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    let result = rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind((host, port))
            .await
            .with_context(|| format!("cannot listen on {host}:{port}"))?;
        on_listen(listener.local_addr()?)?;
        listen::run(listener, app, limits, async {
            tokio::signal::ctrl_c().await.ok();
            crate::outln!("shutting down").ok();
        })
        .await
    });
    // A WebSocket still open does not hold the process.
    rt.shutdown_timeout(std::time::Duration::from_millis(200));
    result
}

/// Serves a study until Ctrl-C; `on_listen` gets the bound address.
pub fn serve_study(
    host: &str,
    port: u16,
    state: study::StudyState,
    on_listen: impl FnOnce(SocketAddr) -> Result<()>,
) -> Result<()> {
    let app = study::router(Arc::new(state));
    run_until_ctrl_c(host, port, app, &Limits::default(), on_listen)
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
