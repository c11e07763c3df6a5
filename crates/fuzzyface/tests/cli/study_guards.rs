//! The study server's guards (issue 27: items 1, 6, 7 and 19): the same
//! deadlines, caps and Origin/Host/Content-Type checks as `serve`, and a
//! budget of new sessions per address. Each client here once froze the
//! server, flooded its database or got through.

use std::io::{Read, Write as _};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use super::study::{answer, small_study, StudyServer};
use super::Value;

fn addr(s: &StudyServer) -> SocketAddr {
    s.url.trim_start_matches("http://").parse().unwrap()
}

/// A connection to `s` from loopback address `from`.
fn connect_from(s: &StudyServer, from: [u8; 4]) -> TcpStream {
    super::connect_from(addr(s), from)
}

/// Sends `request` and reads what comes back until the server closes the
/// connection or `wait` passes.
fn exchange(mut c: TcpStream, request: &[u8], wait: Duration) -> String {
    c.set_read_timeout(Some(wait)).unwrap();
    c.write_all(request).unwrap();
    let mut out = Vec::new();
    let _ = c.read_to_end(&mut out);
    String::from_utf8_lossy(&out).into_owned()
}

fn status_of(response: &str) -> u16 {
    response
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

const SLOW_HEAD: &[u8] = b"POST /api/study/answers HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 16000\r\n\r\n{";

/// Item 1: one address holding slow bodies gets 128 connections, the
/// rest are closed at once; another address is answered meanwhile; and
/// every slow body is cut at the body deadline with a 408.
#[test]
fn slow_bodies_are_cut_and_one_address_cannot_take_every_connection() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 2, "");
    let s = StudyServer::start(&study, &dir.path().join("g.sqlite"), &[]);
    let start = Instant::now();
    let held: Vec<TcpStream> = (0..140)
        .map(|_| {
            let mut c = connect_from(&s, [127, 0, 0, 1]);
            c.write_all(SLOW_HEAD).unwrap();
            c
        })
        .collect();
    // The server closes the ones past its per-address cap unanswered.
    std::thread::sleep(Duration::from_millis(500));
    let mut closed = 0;
    let mut open = Vec::new();
    for mut c in held {
        c.set_read_timeout(Some(Duration::from_millis(20))).unwrap();
        let mut b = [0u8; 64];
        match c.read(&mut b) {
            Ok(0) => closed += 1,
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => closed += 1,
            _ => open.push(c),
        }
    }
    assert_eq!((closed, open.len()), (12, 128));
    // Another address is answered at once.
    let t = Instant::now();
    let r = exchange(
        connect_from(&s, [127, 0, 0, 2]),
        b"GET /api/study HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n",
        Duration::from_secs(10),
    );
    assert_eq!(status_of(&r), 200, "{r}");
    assert!(t.elapsed() < Duration::from_secs(2), "{:?}", t.elapsed());
    // A byte every 3 s does not keep a body alive past the deadline.
    let mut answers = Vec::new();
    for mut c in open {
        c.set_read_timeout(Some(Duration::from_secs(1))).unwrap();
        let mut got = Vec::new();
        while start.elapsed() < Duration::from_secs(60) {
            let _ = c.write_all(b" ");
            let mut b = [0u8; 512];
            match c.read(&mut b) {
                Ok(0) => break,
                Ok(n) => got.extend_from_slice(&b[..n]),
                Err(_) => std::thread::sleep(Duration::from_millis(10)),
            }
            if got.windows(4).any(|w| w == b"\r\n\r\n") {
                break;
            }
        }
        answers.push(status_of(&String::from_utf8_lossy(&got)));
    }
    assert!(answers.iter().all(|&a| a == 408), "{answers:?}");
    assert!(
        start.elapsed() < Duration::from_secs(45),
        "{:?}",
        start.elapsed()
    );
}

/// Items 6 and 19: a foreign Origin, a name Host, a missing, repeated or
/// non-UTF-8 Host and a body that is not JSON are refused on the
/// participants' endpoints, as `serve` refuses them.
#[test]
fn participants_endpoints_check_origin_host_and_content_type() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 2, "");
    let s = StudyServer::start(&study, &dir.path().join("o.sqlite"), &[]);
    let post = |headers: &str, body: &str| {
        let req = format!(
            "POST /api/study/sessions HTTP/1.1\r\n{headers}Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        );
        let r = exchange(
            connect_from(&s, [127, 0, 0, 1]),
            req.as_bytes(),
            Duration::from_secs(10),
        );
        (status_of(&r), r)
    };
    let json = "Content-Type: application/json\r\n";
    let (status, r) = post(&format!("Host: 127.0.0.1\r\n{json}"), "{}");
    assert_eq!(status, 200, "{r}");
    let (status, r) = post(
        &format!("Host: 127.0.0.1\r\nOrigin: http://evil.example\r\n{json}"),
        "{}",
    );
    assert_eq!(status, 403, "{r}");
    assert!(r.contains("--allow-origin http://evil.example"), "{r}");
    let (status, r) = post(&format!("Host: evil.example\r\n{json}"), "{}");
    assert_eq!(status, 403, "{r}");
    let (status, r) = post("Host: 127.0.0.1\r\nContent-Type: text/plain\r\n", "{}");
    assert_eq!(status, 415, "{r}");
    assert!(r.contains("application/json"), "{r}");
    // The results, which need no token from this machine, need one Host
    // that names it.
    let get = |headers: &[u8]| {
        let mut req = b"GET /api/study/results HTTP/1.1\r\n".to_vec();
        req.extend_from_slice(headers);
        req.extend_from_slice(b"Connection: close\r\n\r\n");
        let r = exchange(
            connect_from(&s, [127, 0, 0, 1]),
            &req,
            Duration::from_secs(10),
        );
        (status_of(&r), r)
    };
    assert_eq!(get(b"Host: 127.0.0.1\r\n").0, 200);
    let (status, r) = get(b"Host: \xff\xfe\r\n");
    assert_eq!(status, 400, "{r}");
    assert!(r.contains("not UTF-8"), "{r}");
    let (status, r) = get(b"Host: 127.0.0.1\r\nHost: evil.example\r\n");
    assert_eq!(status, 400, "{r}");
    assert!(r.contains("more than one `Host`"), "{r}");
    let (status, r) = get(b"");
    assert_eq!(status, 400, "{r}");
    // A page at an allowed origin may call.
    let s = StudyServer::start(
        &study,
        &dir.path().join("o2.sqlite"),
        &["--allow-origin", "http://study.lab.example:8090"],
    );
    let (status, _) = s.call(
        ureq::post(&format!("{}/api/study/sessions", s.url))
            .set("Origin", "http://study.lab.example:8090"),
        Some("{}"),
    );
    assert_eq!(status, 200);
}

/// Item 7: one address gets `--session-rate` new sessions, then 429 with
/// `Retry-After`; another address is not held up; and only sessions that
/// answered count as participants.
#[test]
fn sessions_are_budgeted_per_address_and_participants_are_who_answered() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 2, "");
    let s = StudyServer::start(
        &study,
        &dir.path().join("f.sqlite"),
        &["--session-rate", "5"],
    );
    let first = s.session();
    for _ in 0..4 {
        s.session();
    }
    let refused = ureq::post(&format!("{}/api/study/sessions", s.url))
        .set("Content-Type", "application/json")
        .send_string("{}");
    match refused {
        Err(ureq::Error::Status(429, r)) => {
            let wait: u32 = r.header("Retry-After").unwrap().parse().unwrap();
            assert!((1..=12).contains(&wait), "{wait}");
            let v: Value = r.into_json().unwrap();
            assert!(
                v["error"].as_str().unwrap().contains("--session-rate"),
                "{v}"
            );
        }
        other => panic!("{other:?}"),
    }
    let r = exchange(
        connect_from(&s, [127, 0, 0, 3]),
        b"POST /api/study/sessions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}",
        Duration::from_secs(10),
    );
    assert_eq!(status_of(&r), 200, "{r}");
    let id = first["session"].as_str().unwrap();
    let item = first["items"][0]["id"].as_str().unwrap();
    assert_eq!(answer(&s, id, item, "a").0, 200);
    let (status, v) = s.get("/api/study/results");
    assert_eq!(status, 200);
    assert_eq!(
        (v["participants"].as_u64(), v["sessions"].as_u64()),
        (Some(1), Some(6)),
        "{v}"
    );
}

/// Item 16: an answer naming a field twice was taken with the last value;
/// it is a 400 naming the field, and nothing is stored.
#[test]
fn an_answer_with_a_field_given_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 2, "");
    let s = StudyServer::start(&study, &dir.path().join("d.sqlite"), &[]);
    let v = s.session();
    let id = v["session"].as_str().unwrap();
    let item = v["items"][0]["id"].as_str().unwrap();
    let (status, e) = s.post(
        "/api/study/answers",
        &format!(r#"{{"session": "{id}", "item": "{item}", "answer": "a", "answer": "b"}}"#),
    );
    assert_eq!(status, 400, "{e}");
    assert!(
        e["error"]
            .as_str()
            .unwrap()
            .contains("field `answer` is given twice"),
        "{e}"
    );
    let (_, r) = s.get("/api/study/results");
    assert_eq!(r["answers"], 0, "{r}");
    // The same body without the repetition is stored.
    assert_eq!(answer(&s, id, item, "b").0, 200);
}
