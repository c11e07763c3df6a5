//! What both servers share: the accept loop ([`listen`]), the guards
//! that keep clients apart and refuse cross-site calls ([`guard`]), the
//! JSON error every endpoint answers with ([`ApiError`]), and starting a
//! server until Ctrl-C ([`run_until_ctrl_c`]).

pub mod guard;
pub mod host;
pub mod listen;

use std::net::SocketAddr;

use anyhow::{Context, Result};
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::Query;
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Router;

use crate::params::FieldError;
use guard::Limits;

/// The peer of a connection, put in each request by the accept loop.
#[derive(Debug, Clone, Copy)]
pub struct Peer(pub SocketAddr);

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
    pub fn new(status: StatusCode, message: String, field: Option<&str>) -> ApiError {
        ApiError {
            status,
            message,
            field: field.map(str::to_string),
            retry_after: None,
        }
    }

    pub fn bad(message: impl Into<String>, field: Option<&str>) -> ApiError {
        ApiError::new(StatusCode::BAD_REQUEST, message.into(), field)
    }

    /// The same error with a `Retry-After: seconds` header.
    pub fn retry_after(self, seconds: u32) -> ApiError {
        ApiError {
            retry_after: Some(seconds),
            ..self
        }
    }

    /// 503: every worker is busy and the queue is full.
    pub fn busy() -> ApiError {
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

    pub fn json(&self) -> String {
        let body = crate::wire::ErrorJson {
            error: &self.message,
            field: self.field.as_deref(),
        };
        serde_json::to_string(&body).expect("the error serializes")
    }
}

impl From<FieldError> for ApiError {
    fn from(e: FieldError) -> ApiError {
        ApiError::bad(e.to_string(), e.field.as_deref())
    }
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
pub fn too_large(limit: usize) -> ApiError {
    ApiError::new(
        StatusCode::PAYLOAD_TOO_LARGE,
        format!("the body is larger than the limit of {limit} bytes"),
        None,
    )
}

pub fn body(b: Result<Bytes, BytesRejection>, limit: usize) -> Result<Bytes, ApiError> {
    match b {
        Ok(b) => Ok(b),
        Err(e) if e.status() == StatusCode::PAYLOAD_TOO_LARGE => Err(too_large(limit)),
        Err(e) => Err(ApiError::bad(format!("cannot read the body: {e}"), None)),
    }
}

/// A query string through serde; a bad one is a 400.
pub fn query<T>(
    q: Result<Query<T>, axum::extract::rejection::QueryRejection>,
) -> Result<T, ApiError> {
    q.map(|Query(q)| q)
        .map_err(|e| ApiError::bad(format!("bad query: {}", e.body_text()), None))
}

pub fn internal(what: &str, e: impl std::fmt::Display) -> ApiError {
    ApiError::new(
        StatusCode::INTERNAL_SERVER_ERROR,
        format!("{what} failed: {e}"),
        None,
    )
}

pub async fn not_found(uri: axum::http::Uri) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        format!(
            "no such endpoint `{}`; the endpoints are listed in the manual's API page (docs/src/viewer.md)",
            uri.path()
        ),
        None,
    )
}

pub async fn method_not_allowed(method: axum::http::Method, uri: axum::http::Uri) -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        format!("`{}` does not take {method}", uri.path()),
        None,
    )
}

/// An HTML page, never cached (a new binary serves a new page).
pub fn html(page: &'static str) -> Response {
    built_in("text/html; charset=utf-8", page)
}

/// A text built into the binary, of `content_type`, never cached (a new
/// binary serves new ones).
pub fn built_in(content_type: &'static str, text: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-store"),
        ],
        text,
    )
        .into_response()
}

/// Binds `host:port`, tells `on_listen` the address, and serves `app`
/// with `limits` until Ctrl-C.
pub fn run_until_ctrl_c(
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
