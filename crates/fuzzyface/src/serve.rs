//! `fuzzyface serve`: the live viewer page and the HTTP + WebSocket API.

use crate::params::{self, FieldError, Input};
use std::fmt::Write as _;
use std::net::SocketAddr;
use std::sync::Arc;

use anyhow::{Context, Result};
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{DefaultBodyLimit, Query, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use expression::{DisplayRules, Esv, Expression, Fmcv, Muscle, System, Timeline};
use face::{vertex_normals, Activation, Face, Landmark};
use glam::Vec3;
use serde::Deserialize;
use serde_json::{Map, Value};

use crate::draw::{FaceRenderer, View};

/// Largest JSON body accepted.
pub const JSON_LIMIT: usize = 64 * 1024;
/// Largest timeline accepted.
pub const TIMELINE_LIMIT: usize = 1024 * 1024;

const PAGE: &str = include_str!("viewer.html");
const EXAMPLE_TIMELINE: &str = include_str!("../data/timeline.toml");

pub struct AppState {
    pub system: System,
    pub face: Arc<Face>,
    pub display: Option<DisplayRules>,
    /// Built once; cloning `Bytes` shares the buffer.
    mesh_json: Bytes,
    muscles_json: Bytes,
}

impl AppState {
    pub fn new(system: System, display: Option<DisplayRules>) -> AppState {
        let face = Arc::new(Face::new());
        let mesh_json = Bytes::from(mesh_json(&face));
        let muscles_json = Bytes::from(muscles_json());
        AppState {
            system,
            face,
            display,
            mesh_json,
            muscles_json,
        }
    }
}

/// An API error: status and a JSON body naming the field.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    message: String,
    field: Option<String>,
}

impl ApiError {
    fn bad(message: impl Into<String>, field: Option<&str>) -> ApiError {
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: message.into(),
            field: field.map(str::to_string),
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
        (
            self.status,
            [(header::CONTENT_TYPE, "application/json")],
            body,
        )
            .into_response()
    }
}

fn body(b: Result<Bytes, BytesRejection>, limit: usize) -> Result<Bytes, ApiError> {
    match b {
        Ok(b) => Ok(b),
        Err(e) if e.status() == StatusCode::PAYLOAD_TOO_LARGE => Err(ApiError {
            status: StatusCode::PAYLOAD_TOO_LARGE,
            message: format!("the body is larger than the limit of {limit} bytes"),
            field: None,
        }),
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

/// The displayed ESV and the expression for `felt` (see
/// [`expression::Performer`]).
fn evaluate(state: &AppState, felt: &Esv) -> (Esv, Expression) {
    let p = expression::Performer::new(&state.system)
        .with_display(state.display.as_ref())
        .show(felt);
    (p.displayed, p.expression)
}

/// The CLI's JSON for an evaluation.
fn expression_json(state: &AppState, felt: &Esv, shown: &Esv, x: &Expression) -> String {
    let mut s = String::new();
    crate::wire::json_line(
        &mut s,
        x,
        state.display.as_ref().map(|_| (felt, shown)),
        crate::wire::Outputs::Fmcv,
    );
    s
}

fn muscles_only_json(fmcv: &Fmcv) -> String {
    let mut s = String::from("{\"mode\":\"muscles\",\"emotions\":[]");
    crate::wire::rig_objects(&mut s, fmcv, crate::wire::Outputs::Fmcv);
    s.push('}');
    s
}

fn json_response(text: String) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], text).into_response()
}

async fn api_fmcv(
    State(state): State<Arc<AppState>>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let b = body(b, JSON_LIMIT)?;
    match parse_input(&b)? {
        Input::Esv(felt) => {
            let (shown, x) = evaluate(&state, &felt);
            Ok(json_response(expression_json(&state, &felt, &shown, &x)))
        }
        Input::Muscles(..) => Err(ApiError::bad(
            "field `fmcv`: /api/fmcv computes the FMCV from emotions; send an ESV such as {\"happiness\": 0.8}",
            Some("fmcv"),
        )),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderQuery {
    size: Option<String>,
    view: Option<String>,
    supersample: Option<String>,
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
    ApiError {
        status: StatusCode::INTERNAL_SERVER_ERROR,
        message: format!("{what} failed: {e}"),
        field: None,
    }
}

fn activation(state: &AppState, input: &Input) -> Activation {
    match input {
        Input::Esv(felt) => Activation::from_fmcv(&evaluate(state, felt).1.fmcv),
        Input::Muscles(f) => Activation::from_fmcv(f),
    }
}

async fn api_render(
    State(state): State<Arc<AppState>>,
    q: Result<Query<RenderQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let input = body_input(b)?;
    let size = query_param(q.size.as_deref(), "size", params::size)?.unwrap_or(512);
    let supersample = query_param(q.supersample.as_deref(), "supersample", params::supersample)?
        .unwrap_or(params::RENDER_SUPERSAMPLE);
    let view = query_param(q.view.as_deref(), "view", params::view)?.unwrap_or(View::Front);
    let options = crate::figures::options(size, supersample, false)
        .map_err(|e| ApiError::bad(format!("query `supersample`: {e}"), Some("supersample")))?;
    let a = activation(&state, &input);
    let face = state.face.clone();
    let png = tokio::task::spawn_blocking(move || {
        let mut r = FaceRenderer::new(face);
        r.render(&a, view, &options).encode_png()
    })
    .await
    .map_err(|e| internal("render", e))?
    .map_err(|e| internal("PNG encoding", e))?;
    Ok(([(header::CONTENT_TYPE, "image/png")], png).into_response())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExportQuery {
    format: Option<String>,
}

/// The posed face as a file: `.glb` (morph targets, jaw joint, this pose
/// as the default weights) or `.obj`.
async fn api_export(
    State(state): State<Arc<AppState>>,
    q: Result<Query<ExportQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let input = body_input(b)?;
    let glb = query_param(q.format.as_deref(), "format", params::export_format)?
        .unwrap_or(params::ExportFormat::Glb)
        == params::ExportFormat::Glb;
    let a = activation(&state, &input);
    let face = state.face.clone();
    let bytes = tokio::task::spawn_blocking(move || {
        if glb {
            crate::export::glb(&face, &a, None)
        } else {
            crate::export::obj(&face, &a).into_bytes()
        }
    })
    .await
    .map_err(|e| internal("export", e))?;
    let (ctype, name) = if glb {
        (
            "model/gltf-binary",
            "attachment; filename=\"fuzzyface.glb\"",
        )
    } else {
        ("model/obj", "attachment; filename=\"fuzzyface.obj\"")
    };
    Ok((
        [
            (header::CONTENT_TYPE, ctype),
            (header::CONTENT_DISPOSITION, name),
        ],
        bytes,
    )
        .into_response())
}

fn mesh_json(face: &Face) -> String {
    let mesh = face.mesh();
    let mut normals = Vec::new();
    vertex_normals(&mesh.positions, &mesh.triangles, &mut normals);
    let flat = |v: &[Vec3], out: &mut String| {
        out.push('[');
        for (i, p) in v.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{},{},{}", p.x, p.y, p.z);
        }
        out.push(']');
    };
    let mut s = String::from("{\"units\":\"cm\",\"axes\":\"+x subject's left, +y up, +z toward the viewer\",\"vertices\":");
    let _ = write!(s, "{},\"positions\":", mesh.positions.len());
    flat(&mesh.positions, &mut s);
    s.push_str(",\"normals\":");
    flat(&normals, &mut s);
    s.push_str(",\"colors\":");
    flat(&mesh.colors, &mut s);
    s.push_str(",\"indices\":[");
    for (i, t) in mesh.triangles.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{},{},{}", t[0], t[1], t[2]);
    }
    let _ = write!(s, "],\"one_sided\":{},\"landmarks\":{{", mesh.one_sided);
    for (i, l) in Landmark::all().iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "\"{}\":{}", l.id(), face.landmark(*l));
    }
    s.push_str("}}");
    s
}

fn muscles_json() -> String {
    let list: Vec<Value> = Muscle::ALL
        .iter()
        .map(|m| {
            serde_json::json!({
                "id": m.id(),
                "column": m.column(),
                "number": m.paper_number(),
                "region": format!("{:?}", m.region()).to_lowercase(),
                "action_units": m.action_units(),
                "paired": m.is_paired(),
            })
        })
        .collect();
    Value::Array(list).to_string()
}

async fn api_mesh(State(state): State<Arc<AppState>>) -> Response {
    json_bytes(state.mesh_json.clone())
}

async fn api_muscles(State(state): State<Arc<AppState>>) -> Response {
    json_bytes(state.muscles_json.clone())
}

fn json_bytes(b: Bytes) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], b).into_response()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TimelineQuery {
    fps: Option<String>,
}

/// Samples an uploaded timeline: `{"duration","fps","frames":[{"time","esv"}]}`.
async fn api_timeline(
    q: Result<Query<TimelineQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let b = body(b, TIMELINE_LIMIT)?;
    let fps = query_param(q.fps.as_deref(), "fps", params::fps)?.unwrap_or(25);
    let text = std::str::from_utf8(&b)
        .map_err(|_| ApiError::bad("the timeline is not UTF-8 text", None))?;
    let t = Timeline::parse(text, "timeline.toml").map_err(|e| ApiError {
        status: StatusCode::BAD_REQUEST,
        field: (!e.field.is_empty()).then(|| e.field.clone()),
        message: e.to_string(),
    })?;
    crate::animate::check_length(&t, fps).map_err(|e| ApiError::bad(e, Some("duration")))?;
    let mut s = String::new();
    let _ = write!(
        s,
        "{{\"duration\":{:?},\"fps\":{fps},\"frames\":[",
        t.duration
    );
    for (i, time) in t.frame_times(fps as f64).into_iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{{\"time\":{time:?},\"esv\":");
        crate::wire::esv_object(&mut s, &t.sample(time));
        s.push('}');
    }
    s.push_str("]}");
    Ok(json_response(s))
}

async fn example_timeline() -> Response {
    (
        [(header::CONTENT_TYPE, "text/plain; charset=utf-8")],
        EXAMPLE_TIMELINE,
    )
        .into_response()
}

async fn presets() -> Response {
    let list: Vec<Value> = crate::paper::paper_examples()
        .into_iter()
        .map(|(label, esv)| {
            serde_json::json!({"label": label, "esv": crate::figures::esv_json(&esv)})
        })
        .collect();
    json_response(Value::Array(list).to_string())
}

async fn page() -> Response {
    let mut r = ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], PAGE).into_response();
    r.headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    r
}

async fn ws(State(state): State<Arc<AppState>>, upgrade: WebSocketUpgrade) -> Response {
    upgrade
        .max_message_size(JSON_LIMIT)
        .on_upgrade(move |socket| session(state, socket))
}

/// One WebSocket client: each text message (an ESV or `{"fmcv": ...}`) is
/// answered by a binary frame; a bad message by a text error message.
///
/// Binary frame: `u32` little-endian length `L` of a JSON header, the
/// header (`mode`, `emotions`, `fmcv`, and with display rules `felt` and
/// `displayed`; plus `vertices`), zero padding to a multiple of 4 bytes,
/// then `vertices x 3` `f32` positions, as many `f32` normals and as many
/// `f32` sRGB colours (the rest colours shaded with the pose's wrinkles),
/// little endian.
async fn session(state: Arc<AppState>, mut socket: WebSocket) {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut colors = Vec::new();
    while let Some(Ok(msg)) = socket.recv().await {
        let text = match msg {
            Message::Text(t) => t,
            Message::Binary(_) => {
                let e = ApiError::bad("send ESVs as JSON text messages, not binary", None);
                if socket.send(Message::Text(e.json().into())).await.is_err() {
                    return;
                }
                continue;
            }
            Message::Close(_) => return,
            _ => continue,
        };
        let reply = match parse_input(text.as_bytes()) {
            Err(e) => Message::Text(e.json().into()),
            Ok(input) => {
                let (header, a) = match &input {
                    Input::Esv(felt) => {
                        let (shown, x) = evaluate(&state, felt);
                        (
                            expression_json(&state, felt, &shown, &x),
                            Activation::from_fmcv(&x.fmcv),
                        )
                    }
                    Input::Muscles(f) => (muscles_only_json(f), Activation::from_fmcv(f)),
                };
                state.face.deform_into(&a, &mut positions);
                state.face.normals_into(&a, &positions, &mut normals);
                state.face.shade_into(&a, &mut colors);
                Message::Binary(frame(&header, &positions, &normals, &colors).into())
            }
        };
        if socket.send(reply).await.is_err() {
            return;
        }
    }
}

fn frame(header: &str, positions: &[Vec3], normals: &[Vec3], colors: &[Vec3]) -> Vec<u8> {
    let mut h = header
        .strip_suffix('}')
        .expect("the header is a JSON object")
        .to_string();
    let _ = write!(h, ",\"vertices\":{}}}", positions.len());
    let mut out = Vec::with_capacity(8 + h.len() + positions.len() * 36);
    out.extend_from_slice(&(h.len() as u32).to_le_bytes());
    out.extend_from_slice(h.as_bytes());
    while out.len() % 4 != 0 {
        out.push(0);
    }
    for v in positions.iter().chain(normals).chain(colors) {
        for c in v.to_array() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    out
}

pub fn router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(page))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/fmcv", post(api_fmcv))
        .route("/api/render", post(api_render))
        .route("/api/export", post(api_export))
        .route("/api/mesh", get(api_mesh))
        .route("/api/muscles", get(api_muscles))
        .route("/api/presets", get(presets))
        .route("/api/examples/timeline", get(example_timeline))
        .route(
            "/api/timeline",
            post(api_timeline).layer(DefaultBodyLimit::max(TIMELINE_LIMIT)),
        )
        .route("/ws", get(ws))
        .layer(DefaultBodyLimit::max(JSON_LIMIT))
        .with_state(state)
}

/// Runs the server until Ctrl-C.
pub fn serve(host: &str, port: u16, state: AppState) -> Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind((host, port))
            .await
            .with_context(|| format!("cannot listen on {host}:{port}"))?;
        let addr: SocketAddr = listener.local_addr()?;
        let note = if addr.ip().is_loopback() {
            "only this machine can connect"
        } else {
            "other machines can connect"
        };
        println!(
            "fuzzyface viewer at http://{addr}/ (bound to {}, {note}; Ctrl-C stops)",
            addr.ip()
        );
        use std::io::Write as _;
        std::io::stdout().flush().ok();
        axum::serve(listener, router(Arc::new(state)))
            .with_graceful_shutdown(async {
                tokio::signal::ctrl_c().await.ok();
                println!("shutting down");
            })
            .await
            .context("server error")
    })
}
