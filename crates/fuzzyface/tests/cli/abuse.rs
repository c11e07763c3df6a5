//! Regression tests of the server's hardening (issue 12): each client here
//! once froze the server, exhausted its memory or got through a check it
//! should not have. The manual's robustness page (docs/src/robustness.md) lists them.

use std::io::{Read, Write as _};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use super::{no_panic, run, stderr, ws_connect, ws_frame, Server, Value};

/// `host:port` of a server's URL.
fn addr(s: &Server) -> String {
    s.url.trim_start_matches("http://").to_string()
}

/// Sends raw bytes on a new connection and reads what comes back until the
/// server closes it or `wait` passes.
fn raw(s: &Server, request: &[u8], wait: Duration) -> (String, Duration) {
    let start = Instant::now();
    let mut c = TcpStream::connect(addr(s)).unwrap();
    c.set_read_timeout(Some(wait)).unwrap();
    c.write_all(request).unwrap();
    let mut out = Vec::new();
    let _ = c.read_to_end(&mut out);
    (String::from_utf8_lossy(&out).into_owned(), start.elapsed())
}

/// H1: a timeline whose sampling would cost minutes is refused at once; a
/// flood of heavy renders gets 503s with `Retry-After` while cheap calls
/// keep being answered. H2: the API renders up to 2048 px.
#[test]
fn heavy_work_is_bounded_and_queued() {
    let s = Server::start(&[]);
    let mut tl = String::from("duration = 899.99\n");
    for k in 0..10_000 {
        tl.push_str(&format!(
            "[[key]]\ntime = {}\nanger = 0.5\n",
            k as f64 * 0.05
        ));
    }
    let (status, _, body) = s.post("/api/timeline?fps=100", &tl);
    assert_eq!(status, 400, "{}", String::from_utf8_lossy(&body));
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert!(
        v["error"]
            .as_str()
            .unwrap()
            .contains("more than the 2000000 one request may take"),
        "{v}"
    );
    let (status, _, body) = s.post("/api/render?size=4096&supersample=1", "{}");
    assert_eq!(status, 400);
    assert!(String::from_utf8_lossy(&body).contains("more than the API renders (2048)"));
    // 16 large renders at once: a few run, a few wait, the rest are told
    // to come back; /api/fmcv answers all along.
    let url = s.url.clone();
    let flood: Vec<_> = (0..16)
        .map(|_| {
            let url = url.clone();
            std::thread::spawn(move || {
                match ureq::post(&format!("{url}/api/render?size=2048&supersample=2"))
                    .set("Content-Type", "application/json")
                    .send_string(r#"{"anger": 0.8}"#)
                {
                    Ok(r) => (r.status(), None),
                    Err(ureq::Error::Status(code, r)) => {
                        (code, r.header("Retry-After").map(str::to_string))
                    }
                    Err(e) => panic!("{e}"),
                }
            })
        })
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    for _ in 0..20 {
        let (status, _, _) = s.post("/api/fmcv", r#"{"happiness": 0.5}"#);
        assert_eq!(status, 200);
    }
    let answers: Vec<(u16, Option<String>)> =
        flood.into_iter().map(|t| t.join().unwrap()).collect();
    let busy = answers.iter().filter(|a| a.0 == 503).count();
    let ok = answers.iter().filter(|a| a.0 == 200).count();
    assert_eq!(busy + ok, 16, "{answers:?}");
    assert!(busy >= 1 && ok >= 1, "{answers:?}");
    assert!(answers
        .iter()
        .filter(|a| a.0 == 503)
        .all(|a| a.1.as_deref() == Some("1")));
}

/// M2: a connection that sends nothing, or half a request, is closed after
/// the header timeout; Ctrl-C ends the server while one is open.
#[test]
fn half_open_connections_are_closed_and_do_not_hold_shutdown() {
    let s = Server::start(&[]);
    // Both at once: each waits out the same 10 s header timeout.
    let (idle, half) = std::thread::scope(|scope| {
        let idle = scope.spawn(|| raw(&s, b"", Duration::from_secs(30)).1);
        let half = scope.spawn(|| {
            raw(
                &s,
                b"POST /api/fmcv HTTP/1.1\r\nHost: localhost\r\n",
                Duration::from_secs(30),
            )
            .1
        });
        (idle.join().unwrap(), half.join().unwrap())
    });
    assert!(
        idle < Duration::from_secs(20),
        "an idle connection stayed open {idle:?}"
    );
    assert!(
        half < Duration::from_secs(20),
        "half a request stayed open {half:?}"
    );
    let mut hold = TcpStream::connect(addr(&s)).unwrap();
    hold.write_all(b"GET /api/muscles HTTP/1.1\r\nHost: localhost\r\n")
        .unwrap();
    let start = Instant::now();
    let o = s.interrupt();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        start.elapsed() < Duration::from_secs(15),
        "{:?}",
        start.elapsed()
    );
}

/// M2 (round two): one client holding 600 half-open connections (more
/// than the 512 slots) does not delay another client (1,000 made it wait
/// 9.8-17 s): past 128 from one address they are closed at once.
#[test]
fn one_address_with_600_half_open_connections_delays_no_one() {
    let s = Server::start(&[]);
    let to: std::net::SocketAddr = addr(&s).parse().unwrap();
    let held: Vec<TcpStream> = (0..600)
        .map(|_| {
            let mut c = super::connect_from(to, [127, 0, 0, 1]);
            let _ = c.write_all(b"GET /api/muscles HTTP/1.1\r\nHost: localhost\r\n");
            c
        })
        .collect();
    let start = Instant::now();
    let mut c = super::connect_from(to, [127, 0, 0, 2]);
    c.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    c.write_all(b"GET /api/muscles HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n")
        .unwrap();
    let mut out = Vec::new();
    let _ = c.read_to_end(&mut out);
    let took = start.elapsed();
    assert!(
        out.starts_with(b"HTTP/1.1 200"),
        "{}",
        String::from_utf8_lossy(&out)
    );
    assert!(took < Duration::from_secs(2), "{took:?}");
    drop(held);
}

/// M8 (round two): a `muscle=` list repeating a muscle 6,000 times gave a
/// 1 MB answer; each muscle is explained once, in the order asked.
#[test]
fn a_repeated_muscle_is_explained_once() {
    let s = Server::start(&[]);
    let list = vec!["m1,m17"; 3000].join(",");
    let r = ureq::get(&format!("{}/api/explain?anger=0.8&muscle={list}", s.url))
        .call()
        .unwrap();
    let text = r.into_string().unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let ids: Vec<&str> = v["muscles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["column"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["m1", "m17"]);
    assert!(text.len() < 50_000, "{} bytes", text.len());
}

/// M3: foreign Origins and Hosts are refused (CSRF, DNS rebinding), on the
/// API and the WebSocket; an oversized WebSocket message is answered with
/// the error and the connection stays open; past 64 WebSockets, 503.
#[test]
fn origins_hosts_and_websockets_are_checked() {
    let s = Server::start(&["--allow-origin", "http://studio.example:8080"]);
    let post = |headers: &[(&str, &str)]| {
        let mut req =
            ureq::post(&format!("{}/api/fmcv", s.url)).set("Content-Type", "application/json");
        for (k, v) in headers {
            req = req.set(k, v);
        }
        let (status, _, body) = s.request(req, r#"{"anger": 0.5}"#);
        (status, String::from_utf8_lossy(&body).into_owned())
    };
    assert_eq!(post(&[("Origin", "http://localhost:3000")]).0, 200);
    assert_eq!(post(&[("Origin", "http://studio.example:8080")]).0, 200);
    let (status, body) = post(&[("Origin", "http://evil.example")]);
    assert_eq!(status, 403);
    assert!(
        body.contains("--allow-origin http://evil.example"),
        "{body}"
    );
    let (status, body) = post(&[("Host", "evil.example:8080")]);
    assert_eq!(status, 403, "{body}");
    assert!(body.contains("Host `evil.example:8080`"), "{body}");
    // The WebSocket handshake is checked the same way.
    let mut req = tungstenite::client::IntoClientRequest::into_client_request(
        s.url.replace("http://", "ws://") + "/ws",
    )
    .unwrap();
    req.headers_mut()
        .insert("Origin", "http://evil.example".parse().unwrap());
    match tungstenite::connect(req) {
        Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 403),
        other => panic!("expected 403, got {:?}", other.map(|x| x.1.status())),
    }
    // An oversized message: the error, then the connection still works.
    let mut ws = ws_connect(&s.url);
    let big = format!("{{\"anger\": 0.5, \"pad\": \"{}\"}}", "x".repeat(100_000));
    ws.send(tungstenite::Message::Text(big.into())).unwrap();
    let tungstenite::Message::Text(t) = ws.read().unwrap() else {
        panic!("expected a text error")
    };
    assert!(t.contains("larger than the limit of 65536 bytes"), "{t}");
    ws.send(tungstenite::Message::Text(r#"{"anger": 0.5}"#.into()))
        .unwrap();
    assert_eq!(ws_frame(ws.read().unwrap()).0["mode"], "single");
    // 64 WebSockets at most (this one included).
    let mut open: Vec<_> = (0..63).map(|_| ws_connect(&s.url)).collect();
    match tungstenite::connect(s.url.replace("http://", "ws://") + "/ws") {
        Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 503),
        other => panic!("expected 503, got {:?}", other.map(|x| x.1.status())),
    }
    open.pop().unwrap().close(None).unwrap();
    drop(open);
    ws.close(None).ok();
}

/// L6: bodies must be JSON (TOML for timelines) so no page can post them
/// without a preflight; a non-loopback bind needs --token or
/// --allow-origin, and the token is then required.
#[test]
fn content_types_and_tokens() {
    let s = Server::start(&["--token", "s3cret-token"]);
    let send = |path: &str, ctype: Option<&str>, auth: Option<&str>| {
        let mut req = ureq::post(&format!("{}{path}", s.url));
        if let Some(c) = ctype {
            req = req.set("Content-Type", c);
        }
        if let Some(a) = auth {
            req = req.set("Authorization", a);
        }
        s.request(req, r#"{"anger": 0.5}"#).0
    };
    let bearer = Some("Bearer s3cret-token");
    assert_eq!(send("/api/fmcv", Some("application/json"), None), 401);
    assert_eq!(
        send("/api/fmcv", Some("application/json"), Some("Bearer nope")),
        401
    );
    assert_eq!(send("/api/fmcv", Some("application/json"), bearer), 200);
    assert_eq!(
        send(
            "/api/fmcv?token=s3cret-token",
            Some("application/json; charset=utf-8"),
            None
        ),
        200
    );
    for ctype in [
        None,
        Some("text/plain"),
        Some("application/xml"),
        Some("application/x-www-form-urlencoded"),
    ] {
        assert_eq!(send("/api/fmcv", ctype, bearer), 415, "{ctype:?}");
    }
    assert_eq!(send("/api/timeline", Some("text/plain"), bearer), 415);
    // JSON is the spoken form, `{"timeline": ..., "say": ...}`: this body
    // is not one.
    assert_eq!(send("/api/timeline", Some("application/json"), bearer), 400);
    // The BML endpoints need it too: /api/bml, and /ws/bml's upgrade.
    assert_eq!(send("/api/bml", Some("application/xml"), None), 401);
    let ws = s.url.replace("http://", "ws://") + "/ws/bml";
    match tungstenite::connect(&ws) {
        Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 401),
        other => panic!("/ws/bml without the token: {:?}", other.map(|_| ())),
    }
    assert!(tungstenite::connect(format!("{ws}?token=s3cret-token")).is_ok());
    // The page itself needs no token; it passes on its own ?token=.
    let page = ureq::get(&format!("{}/", s.url)).call().unwrap();
    assert_eq!(page.status(), 200);
    drop(s);
    let o = run(&["serve", "--host", "0.0.0.0", "--port", "0"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pass --token TOKEN"), "{}", stderr(&o));
}

/// L7: unknown paths and methods get JSON errors; a body declared too
/// large is refused before a `100 Continue` invites it.
#[test]
fn errors_are_json_and_no_continue_before_413() {
    let s = Server::start(&[]);
    let r = ureq::get(&format!("{}/api/nope", s.url)).call();
    let Err(ureq::Error::Status(404, r)) = r else {
        panic!("expected 404")
    };
    let v: Value = r.into_json().unwrap();
    assert!(v["error"]
        .as_str()
        .unwrap()
        .contains("no such endpoint `/api/nope`"));
    let r = ureq::get(&format!("{}/api/fmcv", s.url)).call();
    let Err(ureq::Error::Status(405, r)) = r else {
        panic!("expected 405")
    };
    let v: Value = r.into_json().unwrap();
    assert!(
        v["error"].as_str().unwrap().contains("does not take GET"),
        "{v}"
    );
    let (reply, _) = raw(
        &s,
        b"POST /api/fmcv HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: 10000000\r\nExpect: 100-continue\r\n\r\n",
        Duration::from_secs(5),
    );
    assert!(reply.starts_with("HTTP/1.1 413"), "{reply}");
    assert!(!reply.contains("100 Continue"), "{reply}");
}
