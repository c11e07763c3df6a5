//! `fuzzyface study serve`: the questionnaire's pages and its HTTP API.
//!
//! - `GET /`: the participant's page; `GET /results`: the live confusion
//!   matrix for whoever runs the study.
//! - `GET /api/study`: the study's texts and settings.
//! - `POST /api/study/sessions` starts a participant's session:
//!   `{"session": ID, "items": [{"id", "image", "options", "question"}], ...}`
//!   in that participant's item order. `GET /api/study/sessions/ID`
//!   returns the same with the answers given so far (a reloaded page
//!   continues).
//! - `POST /api/study/answers` `{"session", "item", "answer", "rating"?,
//!   "comment"?, "shown_ms"?}`: 200 once the answer is committed to the
//!   database; the same answer again is 200 and changes nothing; an unknown
//!   session, item or option is a 400 naming the field; a different answer
//!   to an item already answered is a 409 unless the study allows changes.
//! - `GET /api/study/results` (`?format=csv`: one row per answer): with
//!   `Authorization: Bearer T` when the server has an admin token, else
//!   only from this machine (loopback). Participants never see others'
//!   answers.
//! - `GET /api/study/images/ID.png`: an item's face.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};

use crate::wire::study::{GivenAnswer, SessionItem, SessionJson, StoredJson, StudyInfo};
use crate::wire::Entries;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Path as UrlPath, Query, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Extension, Router};

use crate::http::guard::{check_request, Access, Guard, Limits};
use crate::http::{
    body, html, method_not_allowed, not_found, query, run_until_ctrl_c, ApiError, Peer,
};
use crate::study::store::{now_ms, Answer, Session, Store, Stored};
use crate::study::{order_for, random_id, Study};

/// Largest answer body (a comment of a few thousand characters fits).
const ANSWER_LIMIT: usize = 16 * 1024;

/// Sessions a study takes in all; past that, new ones are refused.
pub const MAX_SESSIONS: usize = 100_000;
/// Addresses the session budget remembers; past that the full ones are
/// forgotten.
const BUDGET_PEERS: usize = 10_000;

/// Per address, the sessions it may still start now: a token bucket of
/// `per_minute` (a lab of that many behind one NAT address can start
/// together), refilled at `per_minute` a minute.
pub struct SessionBudget {
    per_minute: u32,
    peers: Mutex<HashMap<std::net::IpAddr, (f64, std::time::Instant)>>,
}

impl SessionBudget {
    /// `per_minute` sessions per address and minute; 0 for no limit.
    pub fn new(per_minute: u32) -> SessionBudget {
        SessionBudget {
            per_minute,
            peers: Mutex::new(HashMap::new()),
        }
    }

    /// Takes one session from `ip`'s budget; `Err(seconds)` to wait when
    /// it has none left.
    fn take(&self, ip: std::net::IpAddr) -> Result<(), u32> {
        if self.per_minute == 0 {
            return Ok(());
        }
        let (burst, rate) = (
            f64::from(self.per_minute),
            f64::from(self.per_minute) / 60.0,
        );
        let now = std::time::Instant::now();
        let mut peers = self.peers.lock().unwrap_or_else(|p| p.into_inner());
        if peers.len() >= BUDGET_PEERS && !peers.contains_key(&ip) {
            // Addresses that have refilled are the same as new ones.
            peers.retain(|_, (left, at)| {
                *left + now.duration_since(*at).as_secs_f64() * rate < burst
            });
        }
        let (left, at) = peers.entry(ip).or_insert((burst, now));
        *left = (*left + now.duration_since(*at).as_secs_f64() * rate).min(burst);
        *at = now;
        if *left < 1.0 {
            return Err(((1.0 - *left) / rate).ceil() as u32);
        }
        *left -= 1.0;
        Ok(())
    }
}

const PAGE: &str = include_str!("study.html");
const RESULTS_PAGE: &str = include_str!("study-results.html");

pub struct StudyState {
    pub study: Study,
    /// Per item id, its PNG.
    pub images: HashMap<String, Bytes>,
    pub store: Mutex<Store>,
    pub admin_token: Option<String>,
    /// Pages (and host names) besides this machine's and addresses that
    /// may call the API (`--allow-origin`).
    pub allow_origins: Vec<String>,
    /// New sessions per address.
    pub budget: SessionBudget,
}

fn conflict(message: String, field: &str) -> ApiError {
    ApiError::new(StatusCode::CONFLICT, message, Some(field))
}

fn storage(e: anyhow::Error) -> ApiError {
    crate::http::internal("storing", format!("{e:#}"))
}

/// Runs `f` on the store, off the async threads (SQLite syncs to disk).
async fn with_store<T: Send + 'static>(
    state: &Arc<StudyState>,
    f: impl FnOnce(&mut Store) -> anyhow::Result<T> + Send + 'static,
) -> Result<T, ApiError> {
    let state = state.clone();
    tokio::task::spawn_blocking(move || {
        let mut store = state.store.lock().unwrap_or_else(|p| p.into_inner());
        f(&mut store)
    })
    .await
    .map_err(|e| crate::http::internal("storing", e))?
    .map_err(storage)
}

async fn info(State(state): State<Arc<StudyState>>) -> Response {
    let s = &state.study;
    axum::Json(StudyInfo {
        title: &s.title,
        instructions: &s.instructions,
        consent: &s.consent,
        thanks: &s.thanks,
        items: s.items.len(),
        allow_changes: s.allow_changes,
        rating: s.rating,
        comment: s.comment,
    })
    .into_response()
}

fn session_json<'a>(
    state: &'a StudyState,
    session: &'a Session,
    answers: &'a [Answer],
) -> SessionJson<'a> {
    let items = session
        .order
        .iter()
        .filter_map(|id| state.study.items.iter().find(|i| &i.id == id))
        .map(|i| SessionItem {
            id: &i.id,
            image: format!("/api/study/images/{}.png", i.id),
            question: &i.question,
            options: &i.options,
        })
        .collect();
    // One entry per item: a later answer to an item replaces the earlier.
    let mut given: Vec<(&str, GivenAnswer)> = Vec::new();
    for a in answers {
        let g = GivenAnswer {
            answer: &a.answer,
            rating: a.rating,
            comment: a.comment.as_deref(),
        };
        match given.iter_mut().find(|(k, _)| *k == a.item) {
            Some(e) => e.1 = g,
            None => given.push((&a.item, g)),
        }
    }
    SessionJson {
        session: &session.id,
        number: session.number,
        items,
        answers: Entries(given),
        allow_changes: state.study.allow_changes,
        rating: state.study.rating,
        comment: state.study.comment,
    }
}

async fn new_session(
    State(state): State<Arc<StudyState>>,
    peer: Option<Extension<Peer>>,
) -> Result<Response, ApiError> {
    if let Some(Extension(Peer(addr))) = peer {
        state.budget.take(addr.ip()).map_err(|wait| {
            ApiError::new(
                StatusCode::TOO_MANY_REQUESTS,
                format!(
                    "this address has started {} sessions within a minute (the server's --session-rate); start another in {wait} s",
                    state.budget.per_minute
                ),
                None,
            )
            .retry_after(wait)
        })?;
    }
    let study_seed = state.study.seed;
    let randomize = state.study.randomize;
    let ids: Vec<String> = state.study.items.iter().map(|i| i.id.clone()).collect();
    let id = random_id().map_err(|e| crate::http::internal("making a session id", e))?;
    let session = with_store(&state, move |store| {
        if store.session_count()? >= MAX_SESSIONS {
            return Ok(None);
        }
        store
            .new_session(&id, |number| order_for(&ids, study_seed, number, randomize))
            .map(Some)
    })
    .await?
    .ok_or_else(|| {
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            format!("this study has its {MAX_SESSIONS} sessions; it takes no more participants"),
            None,
        )
    })?;
    Ok((
        StatusCode::OK,
        axum::Json(session_json(&state, &session, &[])),
    )
        .into_response())
}

async fn get_session(
    State(state): State<Arc<StudyState>>,
    UrlPath(id): UrlPath<String>,
) -> Result<Response, ApiError> {
    let lookup = id.clone();
    let found = with_store(&state, move |store| {
        Ok(match store.session(&lookup)? {
            Some(s) => Some((store.answers_of(&s.id)?, s)),
            None => None,
        })
    })
    .await?;
    match found {
        Some((answers, s)) => Ok(axum::Json(session_json(&state, &s, &answers)).into_response()),
        None => Err(ApiError::new(
            StatusCode::NOT_FOUND,
            format!("no session `{id}`; start one with POST /api/study/sessions"),
            Some("session"),
        )),
    }
}

/// A required string field.
async fn answer(
    State(state): State<Arc<StudyState>>,
    b: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let b = body(b, ANSWER_LIMIT)?;
    let given = super::answer::parse(&b)?;
    let a = super::answer::check(given, &state.study, now_ms())?;
    let (session, item) = (a.session.clone(), a.item.clone());
    let allow = state.study.allow_changes;
    let outcome = with_store(&state, move |store| {
        if store.session(&a.session)?.is_none() {
            return Ok(None);
        }
        store.answer(&a, allow).map(Some)
    })
    .await?;
    match outcome {
        None => Err(ApiError::bad(
            format!("no session `{session}`; start one with POST /api/study/sessions"),
            Some("session"),
        )),
        Some(Stored::Locked) => Err(conflict(
            format!(
                "item `{item}` already has another answer from this session, and this study does not allow changes"
            ),
            "answer",
        )),
        Some(s) => Ok(axum::Json(StoredJson {
            stored: match s {
                Stored::New => "new",
                Stored::Same => "unchanged",
                _ => "changed",
            },
        })
        .into_response()),
    }
}

/// Who may read the results: the admin token's holder, or (without a
/// token) this machine.
fn may_read_results(
    state: &StudyState,
    headers: &HeaderMap,
    peer: Option<Peer>,
) -> Result<(), ApiError> {
    match &state.admin_token {
        Some(token) => {
            let given = crate::http::guard::token_of(headers, None);
            if given.is_some_and(|g| crate::http::guard::same_secret(g, token)) {
                Ok(())
            } else {
                Err(ApiError::new(
                    StatusCode::UNAUTHORIZED,
                    "the results need `Authorization: Bearer TOKEN` with the server's --admin-token".into(),
                    None,
                ))
            }
        }
        // From this machine, and addressed to it by a loopback name: a page
        // elsewhere that rebinds its own name to 127.0.0.1 sends its name.
        None if peer.is_some_and(|p| p.0.ip().is_loopback()) && loopback_host(headers) => Ok(()),
        None => Err(ApiError::new(
            StatusCode::FORBIDDEN,
            "the results are open only to this machine; start the server with --admin-token to read them from elsewhere".into(),
            None,
        )),
    }
}

/// Whether the request's one `Host` is `localhost` or a loopback address
/// ([`check_request`] has refused a missing, repeated or non-UTF-8 one).
fn loopback_host(headers: &HeaderMap) -> bool {
    headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .is_some_and(|host| crate::http::host::is_loopback(crate::http::host::strip_port(host)))
}

#[derive(serde::Deserialize)]
struct ResultsQuery {
    format: Option<String>,
}

async fn results(
    State(state): State<Arc<StudyState>>,
    peer: Option<Extension<Peer>>,
    headers: HeaderMap,
    q: Result<Query<ResultsQuery>, axum::extract::rejection::QueryRejection>,
) -> Result<Response, ApiError> {
    may_read_results(&state, &headers, peer.map(|p| p.0))?;
    let q = query(q)?;
    let csv = match q.format.as_deref() {
        None | Some("json") => false,
        Some("csv") => true,
        Some(other) => {
            return Err(ApiError::bad(
                format!("query `format`: expected json or csv, found `{other}`"),
                Some("format"),
            ))
        }
    };
    let (sessions, answers) =
        with_store(&state, |store| Ok((store.sessions()?, store.answers()?))).await?;
    if csv {
        let mut r = (
            [(header::CONTENT_TYPE, "text/csv; charset=utf-8")],
            crate::study::csv(&answers),
        )
            .into_response();
        r.headers_mut()
            .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
        return Ok(r);
    }
    Ok(axum::Json(crate::study::results_json(
        &state.study,
        &sessions,
        &answers,
    ))
    .into_response())
}

async fn image(
    State(state): State<Arc<StudyState>>,
    UrlPath(file): UrlPath<String>,
) -> Result<Response, ApiError> {
    let id = file.strip_suffix(".png").unwrap_or(&file);
    match state.images.get(id) {
        Some(png) => Ok(([(header::CONTENT_TYPE, "image/png")], png.clone()).into_response()),
        None => Err(ApiError::new(
            StatusCode::NOT_FOUND,
            format!("no image `{file}`; the images are /api/study/images/ITEM.png"),
            None,
        )),
    }
}

pub fn router(state: Arc<StudyState>, limits: &Limits) -> Router {
    let guard = Guard {
        access: Access {
            allow_origins: state.allow_origins.clone(),
            // The results check the admin token themselves; participants
            // need none.
            token: None,
        },
        body_timeout: limits.body_timeout,
        json_limit: ANSWER_LIMIT,
        toml_path: None,
        guarded: &[],
    };
    Router::new()
        .route("/", get(|| async { html(PAGE) }))
        .route("/results", get(|| async { html(RESULTS_PAGE) }))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/study", get(info))
        .route("/api/study/sessions", post(new_session))
        .route("/api/study/sessions/{id}", get(get_session))
        .route("/api/study/answers", post(answer))
        .route("/api/study/results", get(results))
        .route("/api/study/images/{file}", get(image))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(ANSWER_LIMIT))
        .layer(axum::middleware::from_fn_with_state(
            Arc::new(guard),
            check_request,
        ))
        .with_state(state)
}

/// Serves a study until Ctrl-C; `on_listen` gets the bound address.
pub fn serve(
    host: &str,
    port: u16,
    state: StudyState,
    on_listen: impl FnOnce(SocketAddr) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let limits = Limits::default();
    let app = router(Arc::new(state), &limits);
    run_until_ctrl_c(host, port, app, &limits, on_listen)
}
