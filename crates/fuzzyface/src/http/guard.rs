//! What keeps one client from hurting the others or the machine.
//!
//! - [`Heavy`]: renders, exports, timelines and WebSocket frames run on the
//!   blocking pool, at most [`Limits::workers`] at once, so the async
//!   workers (and a core) stay free for cheap calls; at most
//!   [`Limits::queue`] more requests wait, and beyond that a request is
//!   answered 503 with `Retry-After` (a WebSocket frame waits instead).
//! - [`check_request`]: before a handler runs, refuse cross-site and
//!   rebinding requests (`Origin` and `Host` checks, the `--token`), POST
//!   bodies that are not `application/json` (or TOML for timelines), and
//!   bodies whose declared length is over the limit when the client waits
//!   for `100 Continue` (413 instead of the invitation); and give the
//!   handler a deadline for reading its body.

use std::sync::Arc;
use std::time::Duration;

use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use tokio::sync::Semaphore;

use super::host::{is_address, is_loopback, origin_host, strip_port};
use super::ApiError;

/// What [`check_request`] checks a server's requests against.
#[derive(Debug, Clone)]
pub struct Guard {
    pub access: Access,
    /// The deadline for a request's body to arrive and be answered.
    pub body_timeout: Duration,
    /// Largest JSON body, in bytes.
    pub json_limit: usize,
    /// The paths that also take text bodies (a TOML timeline, a BML
    /// block's XML), and their larger limit.
    pub toml_path: Option<(&'static [&'static str], usize)>,
    /// Where a token is needed (when the server has one): the paths under
    /// each entry that ends in `/`, and each other entry itself.
    pub guarded: &'static [&'static str],
}

/// The server's limits (see the manual's robustness page, docs/src/robustness.md).
#[derive(Debug, Clone)]
pub struct Limits {
    /// Heavy requests running at once (renders, exports, timelines, frames).
    pub workers: usize,
    /// Heavy requests waiting for a worker before 503s.
    pub queue: usize,
    /// Open HTTP connections; more wait in the listen backlog.
    pub connections: usize,
    /// Open HTTP connections from one address; more are closed at once.
    pub per_peer: usize,
    /// Open WebSockets; more are answered 503.
    pub websockets: usize,
    /// Time for a client to send a request's headers (also how long an
    /// idle keep-alive connection stays open).
    pub header_timeout: Duration,
    /// Time for a handler to read its request body.
    pub body_timeout: Duration,
    /// Time for a WebSocket client to take a frame before it is dropped.
    pub send_timeout: Duration,
    /// After Ctrl-C, how long open requests may take to finish.
    pub shutdown_grace: Duration,
}

impl Default for Limits {
    fn default() -> Limits {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Limits {
            // One core stays free for the cheap calls.
            workers: cores.saturating_sub(1).max(1),
            queue: 8,
            connections: 512,
            // A lab behind one NAT address still fits (a browser opens
            // six), and one client leaves three quarters to the others.
            per_peer: 128,
            websockets: 64,
            header_timeout: Duration::from_secs(10),
            body_timeout: Duration::from_secs(30),
            send_timeout: Duration::from_secs(10),
            shutdown_grace: Duration::from_secs(5),
        }
    }
}

/// Who may call the server besides pages on this machine.
#[derive(Debug, Clone, Default)]
pub struct Access {
    /// Origins (`http://host:port`) whose pages may call the API.
    pub allow_origins: Vec<String>,
    /// When set, every `/api` and `/ws` request needs it, as
    /// `Authorization: Bearer T` or `?token=T`.
    pub token: Option<String>,
}

/// The pool for heavy work.
#[derive(Debug)]
pub struct Heavy {
    run: Arc<Semaphore>,
    admit: Arc<Semaphore>,
}

impl Heavy {
    /// `workers` at once, `queue` more waiting in [`Heavy::run`].
    pub fn new(workers: usize, queue: usize) -> Heavy {
        Heavy {
            run: Arc::new(Semaphore::new(workers)),
            admit: Arc::new(Semaphore::new(workers + queue)),
        }
    }

    /// Runs `f` on the blocking pool when a worker is free; a 503 when the
    /// queue is full.
    pub async fn run<T: Send + 'static>(
        &self,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, ApiError> {
        let admitted = self
            .admit
            .clone()
            .try_acquire_owned()
            .map_err(|_| ApiError::busy())?;
        let out = self.run_waiting(f).await;
        drop(admitted);
        out
    }

    /// Runs `f` on the blocking pool when a worker is free, however long
    /// that takes (a WebSocket client waits for its own frames).
    pub async fn run_waiting<T: Send + 'static>(
        &self,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Result<T, ApiError> {
        let permit = self
            .run
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| super::internal("the worker pool", e))?;
        tokio::task::spawn_blocking(move || {
            let _permit = permit;
            f()
        })
        .await
        .map_err(|e| super::internal("the work", e))
    }
}

/// Whether `host` (a `Host` header or an origin's host, port removed) names
/// this machine or an address: what a DNS-rebinding page cannot forge is a
/// name resolving to us, so names other than `localhost` are refused unless
/// allowed.
fn host_is_safe(host: &str, access: &Access) -> bool {
    let name = strip_port(host);
    name.eq_ignore_ascii_case("localhost")
        || is_address(name)
        || access
            .allow_origins
            .iter()
            .any(|o| strip_port(origin_host(o)).eq_ignore_ascii_case(name))
}

/// Whether a page at `origin` may call: this machine's own pages (a
/// loopback name or address, any port) or an allowed origin.
fn origin_is_allowed(origin: &str, access: &Access) -> bool {
    is_loopback(strip_port(origin_host(origin)))
        || access
            .allow_origins
            .iter()
            .any(|o| o.trim_end_matches('/').eq_ignore_ascii_case(origin))
}

/// The token of a request: `Authorization: Bearer T`, else `?token=T`.
pub fn token_of<'a>(headers: &'a HeaderMap, query: Option<&'a str>) -> Option<&'a str> {
    let bearer = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "));
    bearer.or_else(|| query?.split('&').find_map(|kv| kv.strip_prefix("token=")))
}

/// `uri` without its `token=` query parameters; `None` when it has none.
fn without_token(uri: &axum::http::Uri) -> Option<axum::http::Uri> {
    let query = uri.query()?;
    if !query.split('&').any(|kv| kv.starts_with("token=")) {
        return None;
    }
    let kept: Vec<&str> = query
        .split('&')
        .filter(|kv| !kv.starts_with("token="))
        .collect();
    let path = if kept.is_empty() {
        uri.path().to_string()
    } else {
        format!("{}?{}", uri.path(), kept.join("&"))
    };
    let mut parts = uri.clone().into_parts();
    parts.path_and_query = path.parse().ok();
    axum::http::Uri::from_parts(parts).ok()
}

fn bad_host(message: String) -> Response {
    ApiError::new(
        StatusCode::BAD_REQUEST,
        format!("{message}; send one `Host: NAME[:PORT]`"),
        None,
    )
    .into_response()
}

fn forbidden(message: String) -> Response {
    ApiError::new(StatusCode::FORBIDDEN, message, None).into_response()
}

/// The checks before every handler (see the module docs).
pub async fn check_request(
    State(guard): State<Arc<Guard>>,
    mut req: Request,
    next: Next,
) -> Response {
    let access = &guard.access;
    let headers = req.headers();
    let mut hosts = headers.get_all(header::HOST).iter();
    let host = match (hosts.next(), hosts.next()) {
        (Some(one), None) => match one.to_str() {
            Ok(host) => host,
            Err(_) => return bad_host("the `Host` header is not UTF-8 text".into()),
        },
        (None, _) => return bad_host("the request has no `Host` header".into()),
        (Some(_), Some(_)) => {
            return bad_host("the request has more than one `Host` header".into())
        }
    };
    if !host_is_safe(host, access) {
        return forbidden(format!(
            "Host `{host}` is not this server's name; use an address or localhost, or start the server with --allow-origin http://{host}"
        ));
    }
    if let Some(origin) = headers.get(header::ORIGIN) {
        let origin = origin.to_str().unwrap_or("");
        if !origin_is_allowed(origin, access) {
            return forbidden(format!(
                "requests from pages at `{origin}` are refused; start the server with --allow-origin {origin} to allow them"
            ));
        }
    }
    let path = req.uri().path().to_string();
    let guarded = guard.guarded.iter().any(|p| {
        if p.ends_with('/') {
            path.starts_with(p)
        } else {
            path == *p
        }
    });
    if let (Some(token), true) = (&access.token, guarded) {
        if !token_of(headers, req.uri().query()).is_some_and(|t| same_secret(t, token)) {
            return ApiError::new(
                StatusCode::UNAUTHORIZED,
                "this server needs its token: `Authorization: Bearer TOKEN` or `?token=TOKEN`"
                    .into(),
                None,
            )
            .into_response();
        }
    }
    // The endpoints check their query parameters; `token` was ours.
    if let Some(uri) = without_token(req.uri()) {
        *req.uri_mut() = uri;
    }
    let headers = req.headers();
    if req.method() == Method::POST {
        let timeline = guard
            .toml_path
            .is_some_and(|(p, _)| p.contains(&path.as_str()));
        let ctype = headers
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("");
        let mime = ctype
            .split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase();
        let text = ["application/toml", "application/xml", "text/xml"];
        let ok = mime == "application/json" || (timeline && text.contains(&mime.as_str()));
        if !ok {
            let want = if timeline {
                "application/toml`, `application/xml` or `application/json"
            } else {
                "application/json"
            };
            let found = if ctype.is_empty() { "none" } else { ctype };
            return ApiError::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                format!("send the body as `Content-Type: {want}` (found {found})"),
                None,
            )
            .into_response();
        }
        let limit = match guard.toml_path {
            Some((_, limit)) if timeline => limit,
            _ => guard.json_limit,
        };
        let declared = headers
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<u64>().ok());
        // A client that waits for `100 Continue` before sending a body the
        // server would refuse gets the 413 at once. (Without the `Expect`
        // the body is already on its way: the handler reads up to the limit
        // and answers 413 then, so the client sees the answer and not a
        // reset connection.)
        let expects = headers
            .get(header::EXPECT)
            .is_some_and(|v| v.as_bytes().eq_ignore_ascii_case(b"100-continue"));
        if expects && declared.is_some_and(|n| n > limit as u64) {
            return super::too_large(limit).into_response();
        }
    }
    match tokio::time::timeout(guard.body_timeout, next.run(req)).await {
        Ok(response) => response,
        Err(_) => ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            format!(
                "the request took longer than {} s to arrive and be answered",
                guard.body_timeout.as_secs()
            ),
            None,
        )
        .into_response(),
    }
}

/// Whether `given` is `secret`, comparing every byte (no early exit on
/// the first difference, so timing does not reveal a prefix).
pub fn same_secret(given: &str, secret: &str) -> bool {
    let (a, b) = (given.as_bytes(), secret.as_bytes());
    let mut diff = a.len() ^ b.len();
    for (i, &y) in b.iter().enumerate() {
        diff |= (a.get(i).copied().unwrap_or(0) ^ y) as usize;
    }
    diff == 0
}

#[cfg(test)]
mod tests {
    use super::{host_is_safe, origin_is_allowed, Access};

    #[test]
    fn hosts_and_origins() {
        let none = Access::default();
        for ok in [
            "localhost:8080",
            "127.0.0.1:9",
            "[::1]:80",
            "192.168.1.5",
            "LOCALHOST",
        ] {
            assert!(host_is_safe(ok, &none), "{ok}");
        }
        for bad in [
            "evil.example",
            "evil.example:8080",
            "localhost.evil.example",
            "",
        ] {
            assert!(!host_is_safe(bad, &none), "{bad}");
        }
        let lan = Access {
            allow_origins: vec!["http://studio.local:8080".into()],
            token: None,
        };
        assert!(host_is_safe("studio.local:8080", &lan));
        assert!(origin_is_allowed("http://localhost:3000", &none));
        assert!(origin_is_allowed("http://127.0.0.1:8080", &none));
        assert!(!origin_is_allowed("http://evil.example", &none));
        assert!(!origin_is_allowed("null", &none));
        assert!(origin_is_allowed("http://studio.local:8080", &lan));
        assert!(!origin_is_allowed("http://studio.local:9999", &lan));
    }
}
