//! The HTTP endpoints: evaluation, render, export, mesh, muscles, timeline,
//! presets and the page.

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use expression::{Emotion, Esv, Expression, Muscle, System, Timeline, VisemeTrack};
use face::{vertex_normals, Face, Pose};
use glam::Vec3;
use serde::Deserialize;

use super::{
    body, body_pose_input, query, query_param, AppState, EXAMPLE_TIMELINE, JSON_LIMIT, PAGE,
    TIMELINE_LIMIT,
};
use crate::http::{internal, ApiError};
use crate::params::{self, Input};
use crate::scene::draw::{FaceRenderer, View};
use crate::wire::viewer::{MeshJson, MuscleJson};
use crate::wire::{EsvJson, Line, PresetJson, Sampled, SampledFrame};

/// The displayed ESV and the expression for `felt` (see
/// [`expression::Performer`]).
pub(super) fn evaluate(state: &AppState, felt: &Esv) -> (Esv, Expression) {
    evaluate_in(state, &state.system, felt)
}

/// [`evaluate`] on `system` (the server's, or a request's style).
pub(super) fn evaluate_in(state: &AppState, system: &System, felt: &Esv) -> (Esv, Expression) {
    let p = expression::Performer::new(system)
        .with_display(state.display.as_deref())
        .show(felt);
    (p.displayed, p.expression)
}

/// The line of an evaluation, with the felt and displayed ESVs when the
/// server has display rules.
pub(super) fn expression_line<'a>(
    state: &AppState,
    felt: &'a Esv,
    shown: &'a Esv,
    x: &'a Expression,
    output: crate::wire::Outputs,
) -> Line<'a> {
    Line::of(x, state.display.as_ref().map(|_| (felt, shown)), output)
}

/// A JSON body (text, or prepared bytes such as the mesh) with its type.
pub(super) fn json_response(body: impl Into<axum::body::Body>) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], body.into()).into_response()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ExplainQuery {
    /// Comma-separated muscles (ids, columns or jaw).
    muscle: Option<String>,
    all: Option<String>,
    sadness: Option<String>,
    happiness: Option<String>,
    anger: Option<String>,
    fear: Option<String>,
    disgust: Option<String>,
    surprise: Option<String>,
    style: Option<String>,
}

/// `GET /api/explain?anger=0.8&muscle=m13` or `POST /api/explain` with an
/// ESV body: the JSON of `fuzzyface explain --json` (for the felt ESV
/// after the server's display rules, as `/api/fmcv`).
pub(super) async fn api_explain(
    State(state): State<Arc<AppState>>,
    method: axum::http::Method,
    q: Result<Query<ExplainQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let from_query = [
        &q.sadness,
        &q.happiness,
        &q.anger,
        &q.fear,
        &q.disgust,
        &q.surprise,
    ];
    let style: Option<String>;
    // A body naming a declared emotion beyond the six.
    let mut declared: Option<expression::Felt> = None;
    let felt = if method == axum::http::Method::POST {
        if let Some(k) = from_query.iter().position(|v| v.is_some()) {
            return Err(ApiError::bad(
                format!(
                    "query `{}`: send the emotions in the body of a POST",
                    Emotion::ALL[k]
                ),
                Some(Emotion::ALL[k].id()),
            ));
        }
        if q.style.is_some() {
            return Err(ApiError::bad(
                "query `style`: send the style in the body of a POST",
                Some("style"),
            ));
        }
        let b = body(b, JSON_LIMIT)?;
        let mut v = params::json(&b)?;
        style = super::take_style(&mut v)?;
        match params::examples::declared(&state.emotions, &v) {
            Some(felt) => {
                let felt = felt.map_err(|e| ApiError::bad(e, None))?;
                declared = Some(felt.clone());
                felt.esv
            }
            None => params::esv(&v)?,
        }
    } else {
        style = q.style.clone();
        let mut esv = Esv::NEUTRAL;
        for (e, v) in Emotion::ALL.into_iter().zip(from_query) {
            if let Some(v) = query_param(v.as_deref(), e.id(), params::intensity)? {
                esv = esv.with(e, v).expect("checked range");
            }
        }
        esv
    };
    let asked = match &q.muscle {
        None => Vec::new(),
        Some(list) => list
            .split(',')
            .map(|m| {
                params::muscle(m)
                    .map_err(|e| ApiError::bad(format!("query `muscle`: {e}"), Some("muscle")))
            })
            .collect::<Result<_, _>>()?,
    };
    let all = match q.all.as_deref() {
        None | Some("false") => false,
        Some("true") | Some("") => true,
        Some(v) => {
            return Err(ApiError::bad(
                format!("query `all`: expected true or false, found `{v}`"),
                Some("all"),
            ))
        }
    };
    // Explaining evaluates every collection and serializes every set: on
    // the heavy pool, as renders are, so a flood of them leaves the async
    // workers to the cheap calls.
    state.system_for(style.as_deref())?;
    let worker = state.clone();
    let text = state
        .heavy
        .run(move || {
            let system = worker.system_for(style.as_deref()).expect("checked above");
            if let Some(mut d) = declared {
                if let Some(r) = &worker.display {
                    d.esv = r.apply(&d.esv);
                }
                if let Some(dx) = worker.emotions.explain(system, &d) {
                    let muscles = crate::wire::explained_muscles(&asked, &dx.shown.fmcv);
                    let j = crate::wire::ExplanationJson::declared(
                        system,
                        &worker.emotions,
                        &dx,
                        &muscles,
                        all,
                    );
                    return serde_json::to_string(&j);
                }
            }
            let (shown, _) = evaluate_in(&worker, system, &felt);
            let x = system.explain(&shown);
            let muscles = crate::wire::explained_muscles(&asked, &x.fmcv);
            let j = crate::wire::ExplanationJson::new(system, &x, &shown, &muscles, all);
            serde_json::to_string(&j)
        })
        .await?
        .map_err(|e| internal("the explanation", e))?;
    Ok(json_response(text))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FmcvQuery {
    output: Option<String>,
}

pub(super) async fn api_fmcv(
    State(state): State<Arc<AppState>>,
    q: Result<Query<FmcvQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let output = query_param(q.output.as_deref(), "output", params::outputs)?.unwrap_or_default();
    let b = body(b, JSON_LIMIT)?;
    if let Some(shown) = declared_shown(&state, &state.system, &b) {
        let j = crate::wire::emotions::ShownJson {
            shown: &shown?,
            sel: output,
        };
        return Ok(json_response(crate::wire::text(&j)));
    }
    let (input, style) = super::parse_styled_input(&b)?;
    let system = state.system_for(style.as_deref())?;
    match input {
        Input::Esv(felt) => {
            let (shown, x) = evaluate_in(&state, system, &felt);
            Ok(json_response(
                expression_line(&state, &felt, &shown, &x, output).text(),
            ))
        }
        Input::Muscles(..) => Err(ApiError::bad(
            "field `fmcv`: /api/fmcv computes the FMCV from emotions; send an ESV such as {\"happiness\": 0.8}",
            Some("fmcv"),
        )),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RenderQuery {
    size: Option<String>,
    view: Option<String>,
    supersample: Option<String>,
}

pub(super) fn pose(state: &AppState, system: &System, input: &Input) -> Pose {
    match input {
        Input::Esv(felt) => {
            crate::scene::pose_for(system, &evaluate_in(state, system, felt).1.fmcv)
        }
        Input::Muscles(settings) => settings.pose(),
    }
}

/// The largest `size` of `/api/render` (the CLI's is 4096): with
/// [`super::guard::Limits::workers`] renders at once, this bounds the
/// server's render memory.
pub const MAX_API_SIZE: u32 = 2048;

/// The most timeline samples one `/api/timeline` request may cost: frames
/// times keys and episodes (each frame looks at each of them).
pub const MAX_TIMELINE_WORK: f64 = 2_000_000.0;

pub(super) async fn api_render(
    State(state): State<Arc<AppState>>,
    q: Result<Query<RenderQuery>, axum::extract::rejection::QueryRejection>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let b = body(b, JSON_LIMIT)?;
    let declared = declared_shown(&state, &state.system, &b).transpose()?;
    let (input, look, style) = if declared.is_some() {
        (Input::Esv(Esv::NEUTRAL), Default::default(), None)
    } else {
        body_pose_input(&b)?
    };
    state.system_for(style.as_deref())?;
    let size = query_param(q.size.as_deref(), "size", params::size)?.unwrap_or(512);
    let supersample = query_param(q.supersample.as_deref(), "supersample", params::supersample)?
        .unwrap_or(params::RENDER_SUPERSAMPLE);
    let view = query_param(q.view.as_deref(), "view", params::view)?.unwrap_or(View::Front);
    if size > MAX_API_SIZE {
        return Err(ApiError::bad(
            format!("query `size`: {size} is more than the API renders ({MAX_API_SIZE}); `fuzzyface render` goes up to 4096"),
            Some("size"),
        ));
    }
    let options = crate::scene::draw::options(size, supersample, false)
        .map_err(|e| ApiError::bad(format!("query `supersample`: {e}"), Some("supersample")))?;
    let face = state.face.clone();
    let worker = state.clone();
    let png = state
        .heavy
        .run(move || {
            let system = worker.system_for(style.as_deref()).expect("checked above");
            let a = match &declared {
                Some(shown) => crate::scene::pose_of_shown(shown),
                None => look.apply(pose(&worker, system, &input)),
            };
            let mut r = FaceRenderer::new(face);
            r.render(&a, view, &options).encode_png()
        })
        .await?
        .map_err(|e| internal("PNG encoding", e))?;
    Ok(([(header::CONTENT_TYPE, "image/png")], png).into_response())
}

/// `GET /api/mesh`: the rest mesh, flat arrays, and the camera and lights
/// the renders use, for the viewer.
pub(super) fn mesh_json(face: &Face) -> String {
    let mesh = face.mesh();
    let mut normals = Vec::new();
    vertex_normals(&mesh.positions, &mesh.triangles, &mut normals);
    let flat = |v: &[Vec3]| -> Vec<f32> { v.iter().flat_map(|p| p.to_array()).collect() };
    let settings = crate::scene::draw::viewer_settings();
    let json = MeshJson {
        units: "cm",
        axes: "+x subject's left, +y up, +z toward the viewer",
        vertices: mesh.positions.len(),
        positions: flat(&mesh.positions),
        normals: flat(&normals),
        colors: flat(&mesh.colors),
        indices: mesh.triangles.iter().flatten().copied().collect(),
        one_sided: mesh.one_sided,
        landmarks: super::landmarks(face),
        camera: &settings.camera,
        lighting: &settings.lighting,
    };
    serde_json::to_string(&json).expect("the mesh serializes")
}

pub(super) fn muscles_json() -> String {
    let list: Vec<MuscleJson> = Muscle::ALL
        .iter()
        .map(|m| MuscleJson {
            id: m.id(),
            column: m.column(),
            number: m.paper_number(),
            region: m.region().id(),
            action_units: m.action_units(),
            paired: m.is_paired(),
        })
        .collect();
    serde_json::to_string(&list).expect("the muscles serialize")
}

pub(super) async fn api_mesh(State(state): State<Arc<AppState>>) -> Response {
    json_response(state.mesh_json.clone())
}

pub(super) async fn api_rig(State(state): State<Arc<AppState>>) -> Response {
    (
        [(header::CONTENT_TYPE, "application/octet-stream")],
        state.rig.clone(),
    )
        .into_response()
}

pub(super) async fn api_muscles(State(state): State<Arc<AppState>>) -> Response {
    json_response(state.muscles_json.clone())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TimelineQuery {
    fps: Option<String>,
    still: Option<String>,
}

/// Samples an uploaded timeline: `{"duration","fps","frames":[...]}` (see
/// [`SampledFrame`]), with the living face's behaviour unless
/// `?still=true`. The body is the timeline's TOML, or JSON
/// `{"timeline": TOML, "visemes": TRACK}` or `{"timeline": TOML, "say":
/// TEXT, "say_at": SECONDS}` to speak it.
pub(super) async fn api_timeline(
    State(state): State<Arc<AppState>>,
    q: Result<Query<TimelineQuery>, axum::extract::rejection::QueryRejection>,
    headers: axum::http::HeaderMap,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let q = query(q)?;
    let b = body(b, TIMELINE_LIMIT)?;
    let fps = query_param(q.fps.as_deref(), "fps", params::fps)?.unwrap_or(25);
    let live = liveliness(q.still.as_deref())?;
    let json = is_json(&headers);
    let worker = state.clone();
    let json = state
        .heavy
        .run(move || sample_timeline(&worker, &b, json, fps, live))
        .await??;
    Ok(json_response(json))
}

/// The JSON form of a timeline request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpokenTimeline {
    timeline: String,
    visemes: Option<String>,
    say: Option<String>,
    say_at: Option<f64>,
}

/// The timeline text and its speech, from a TOML or JSON body.
fn timeline_request(b: &[u8], json: bool) -> Result<(String, Option<VisemeTrack>), ApiError> {
    if !json {
        let text = std::str::from_utf8(b)
            .map_err(|_| ApiError::bad("the timeline is not UTF-8 text", None))?;
        return Ok((text.to_string(), None));
    }
    let r: SpokenTimeline = serde_json::from_slice(b).map_err(|e| {
        // serde names the field first: "unknown field `x`", "missing field `timeline`".
        let msg = e.to_string();
        let named = msg.starts_with("unknown field") || msg.starts_with("missing field");
        let field = named
            .then(|| msg.split('`').nth(1))
            .flatten()
            .map(str::to_string);
        ApiError::bad(format!("bad timeline request: {msg}"), field.as_deref())
    })?;
    let track = match (&r.visemes, &r.say) {
        (Some(_), Some(_)) => {
            return Err(ApiError::bad(
                "give `visemes` or `say`, not both",
                Some("say"),
            ))
        }
        (Some(v), None) => Some(
            VisemeTrack::parse(v, "visemes")
                .map_err(|e| ApiError::bad(e.to_string(), Some("visemes")))?,
        ),
        (None, Some(text)) => Some(
            VisemeTrack::from_text(text, r.say_at.unwrap_or(0.0))
                .map_err(|e| ApiError::bad(format!("`say`: {e}"), Some("say")))?,
        ),
        (None, None) if r.say_at.is_some() => {
            return Err(ApiError::bad("`say_at` needs `say`", Some("say_at")))
        }
        (None, None) => None,
    };
    Ok((r.timeline, track))
}

/// The frames of a timeline request (see [`api_timeline`]) at `fps`: its
/// states, its speech and its duration; bounded by
/// [`MAX_TIMELINE_WORK`].
pub(super) fn timeline_states(
    state: &AppState,
    b: &[u8],
    json: bool,
    fps: u32,
    live: expression::Liveliness,
) -> Result<(Vec<expression::Performed>, Option<VisemeTrack>, f64), ApiError> {
    let (text, visemes) = timeline_request(b, json)?;
    let t = Timeline::parse_with(&text, "timeline.toml", &state.emotions.names()).map_err(|e| {
        ApiError::new(
            StatusCode::BAD_REQUEST,
            e.to_string(),
            (!e.field.is_empty()).then_some(e.field.as_str()),
        )
    })?;
    crate::scene::frames::check_length(&t, fps).map_err(|e| ApiError::bad(e, Some("duration")))?;
    let parts = (t.keys.len() + t.episodes.len() + t.declared_episodes.len()).max(1)
        + visemes.as_ref().map_or(0, |v| v.len());
    let work = t.frame_count(fps as f64) * parts as f64;
    if work > MAX_TIMELINE_WORK {
        return Err(ApiError::bad(
            format!(
                "{} frames x {parts} keys, episodes and visemes = {work} samples, more than the {MAX_TIMELINE_WORK} one request may take; lower fps, use fewer keys, or sample with `fuzzyface animate --fmcv-out`",
                t.frame_count(fps as f64)
            ),
            Some("fps"),
        ));
    }
    let states = crate::scene::frames::Script {
        system: &state.system,
        timeline: &t,
        display: state.display.as_deref(),
        visemes: visemes.as_ref(),
        live,
        seed: state.system.config().seed,
        emotions: Some(&state.emotions),
    }
    .states(fps);
    Ok((states, visemes, t.duration))
}

/// `?still=`: the living face's own motion, or none.
pub(super) fn liveliness(still: Option<&str>) -> Result<expression::Liveliness, ApiError> {
    match still {
        None | Some("false") => Ok(expression::Liveliness::default()),
        Some("true") => Ok(expression::Liveliness::STILL),
        Some(other) => Err(ApiError::bad(
            format!(
                "query `still`: expected true or false, found `{}`",
                params::cut(other)
            ),
            Some("still"),
        )),
    }
}

/// Whether a request says its body is JSON.
pub(super) fn is_json(headers: &axum::http::HeaderMap) -> bool {
    headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|c| c.trim_start().starts_with("application/json"))
}

/// The JSON of `/api/timeline` for the request body `b` at `fps`.
fn sample_timeline(
    state: &AppState,
    b: &[u8],
    json: bool,
    fps: u32,
    live: expression::Liveliness,
) -> Result<String, ApiError> {
    let (states, _, duration) = timeline_states(state, b, json, fps, live)?;
    let sampled = Sampled {
        duration,
        fps,
        frames: states.iter().map(sampled_frame).collect(),
    };
    serde_json::to_string(&sampled).map_err(|e| internal("timeline JSON", e))
}

/// One frame as `/api/timeline` (and `/api/bml`) send it.
pub(super) fn sampled_frame(s: &expression::Performed) -> SampledFrame {
    let (w, k) = super::rig::pose_weights(&crate::scene::pose_of(s));
    SampledFrame {
        time: s.time,
        esv: EsvJson(s.felt),
        mode: s.expression.mode.name(),
        emotions: s
            .expression
            .mode
            .emotions()
            .iter()
            .map(|e| e.id())
            .collect(),
        speech: s.speech,
        fmcv: crate::wire::FmcvJson(s.fmcv),
        weights: w.to_vec(),
        wrinkles: k.to_vec(),
        state: s.state.id(),
        motion: s.motion.values().map(|x| x as f32),
    }
}

pub(super) async fn example_timeline() -> Response {
    (
        [(header::CONTENT_TYPE, "text/plain; charset=utf-8")],
        EXAMPLE_TIMELINE,
    )
        .into_response()
}

/// `GET /api/emotions`: every emotion, the six then the declared, as
/// `fuzzyface emotions list --json` prints them.
pub(super) async fn emotions(State(state): State<Arc<AppState>>) -> Response {
    json_response(crate::wire::text(&crate::wire::emotions::declared_list(
        &state.emotions,
    )))
}

/// A body that names a declared emotion beyond the six, shown by the
/// server's emotion set; `None` for any other body.
pub(super) fn declared_shown(
    state: &AppState,
    system: &System,
    b: &[u8],
) -> Option<Result<expression::Shown, ApiError>> {
    let v = params::json(b).ok()?;
    let felt = params::examples::declared(&state.emotions, &v)?;
    Some(
        felt.map(|mut felt| {
            if let Some(d) = &state.display {
                felt.esv = d.apply(&felt.esv);
            }
            state.emotions.show(system, &felt)
        })
        .map_err(|e| ApiError::bad(e, None)),
    )
}

pub(super) async fn presets() -> Response {
    let examples = crate::paper::paper_examples();
    let list: Vec<PresetJson> = examples.iter().map(PresetJson::from).collect();
    json_response(serde_json::to_string(&list).expect("presets serialize"))
}

pub(super) async fn page() -> Response {
    super::html(PAGE)
}
