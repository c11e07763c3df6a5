//! Load test of a running `fuzzyface serve` on loopback:
//!
//! ```text
//! cargo run --release -p fuzzyface --example load -- http://127.0.0.1:PORT [SECONDS] [CONNECTIONS]
//! ```
//!
//! `POST /api/fmcv` from CONNECTIONS keep-alive connections (one thread
//! each) for SECONDS, then WebSocket round trips (ESV -> deformed
//! vertices) from 1 and from 4 clients, then `/api/fmcv` again while two
//! clients flood `/api/render` and two flood the WebSocket. Prints
//! throughput, latency percentiles and errors (a 503 to a render flood is
//! the server's answer, not an error). `scripts/bench-serve` starts the
//! server and runs this.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

fn http_worker(addr: String, until: Instant, seed: u64) -> (Vec<Duration>, usize) {
    let mut lat = Vec::new();
    let mut errors = 0;
    let stream = TcpStream::connect(&addr).expect("connect");
    stream.set_nodelay(true).ok();
    let mut reader = BufReader::new(stream.try_clone().expect("clone"));
    let mut writer = stream;
    let mut k = seed;
    let mut line = String::new();
    while Instant::now() < until {
        k = k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let a = (k >> 33) % 1000;
        let b = (k >> 13) % 1000;
        let body = format!("{{\"happiness\":0.{a:03},\"surprise\":0.{b:03}}}");
        let req = format!(
            "POST /api/fmcv HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        );
        let t0 = Instant::now();
        if writer.write_all(req.as_bytes()).is_err() {
            errors += 1;
            break;
        }
        line.clear();
        if reader.read_line(&mut line).is_err() || !line.starts_with("HTTP/1.1 200") {
            errors += 1;
        }
        let mut len = 0usize;
        loop {
            line.clear();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                break;
            }
            let l = line.trim_end();
            if l.is_empty() {
                break;
            }
            if let Some(v) = l.to_ascii_lowercase().strip_prefix("content-length:") {
                len = v.trim().parse().unwrap_or(0);
            }
        }
        let mut buf = vec![0; len];
        if reader.read_exact(&mut buf).is_err() || !buf.starts_with(b"{\"mode\"") {
            errors += 1;
        }
        lat.push(t0.elapsed());
    }
    (lat, errors)
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    sorted[((sorted.len() as f64 - 1.0) * p).round() as usize]
}

/// The size of the last WebSocket frame received.
static FRAME_BYTES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn ws_clients(url: &str, clients: usize, seconds: f64) -> (f64, usize) {
    let ws_url = url.replace("http://", "ws://") + "/ws";
    let until = Instant::now() + Duration::from_secs_f64(seconds);
    let handles: Vec<_> = (0..clients)
        .map(|c| {
            let ws_url = ws_url.clone();
            std::thread::spawn(move || {
                let (mut ws, _) = tungstenite::connect(ws_url).expect("connect");
                let mut n = 0usize;
                let mut errors = 0usize;
                while Instant::now() < until {
                    let x = (n % 100) as f64 / 100.0;
                    let msg = format!("{{\"anger\":{x},\"disgust\":{}}}", 0.5 + 0.001 * c as f64);
                    ws.send(tungstenite::Message::Text(msg.into()))
                        .expect("send");
                    match ws.read() {
                        Ok(tungstenite::Message::Binary(b)) if b.len() > 1000 => {
                            n += 1;
                            FRAME_BYTES.store(b.len(), std::sync::atomic::Ordering::Relaxed);
                        }
                        _ => errors += 1,
                    }
                }
                ws.close(None).ok();
                (n, errors)
            })
        })
        .collect();
    let mut total = 0;
    let mut errors = 0;
    for h in handles {
        let (n, e) = h.join().expect("client");
        total += n;
        errors += e;
    }
    (total as f64 / seconds / clients as f64, errors)
}

/// POSTs 512 px renders back to back until `until`: (200s, 503s, others).
fn render_flood(url: &str, until: Instant) -> (usize, usize, usize) {
    let (mut ok, mut busy, mut errors) = (0, 0, 0);
    while Instant::now() < until {
        match ureq::post(&format!("{url}/api/render?size=512"))
            .set("Content-Type", "application/json")
            .send_string(r#"{"anger": 0.7}"#)
        {
            Ok(r) => {
                let mut b = Vec::new();
                r.into_reader().read_to_end(&mut b).ok();
                ok += 1;
            }
            Err(ureq::Error::Status(503, _)) => {
                busy += 1;
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(_) => errors += 1,
        }
    }
    (ok, busy, errors)
}

/// `/api/fmcv` from `connections` connections for `seconds`: latencies
/// sorted, and errors.
fn fmcv_load(addr: &str, seconds: f64, connections: usize) -> (Vec<Duration>, usize) {
    let until = Instant::now() + Duration::from_secs_f64(seconds);
    let handles: Vec<_> = (0..connections)
        .map(|c| {
            let addr = addr.to_string();
            std::thread::spawn(move || http_worker(addr, until, c as u64 + 1))
        })
        .collect();
    let mut lat = Vec::new();
    let mut errors = 0;
    for h in handles {
        let (l, e) = h.join().expect("worker");
        lat.extend(l);
        errors += e;
    }
    lat.sort();
    (lat, errors)
}

fn report(what: &str, lat: &[Duration], errors: usize, seconds: f64, connections: usize) {
    println!(
        "{what}: {} requests in {seconds:.0} s over {connections} connections = {:.0} requests/s, {errors} errors; latency p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        lat.len(),
        lat.len() as f64 / seconds,
        percentile(lat, 0.5).as_secs_f64() * 1e3,
        percentile(lat, 0.99).as_secs_f64() * 1e3,
        lat.last().copied().unwrap_or_default().as_secs_f64() * 1e3,
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let url = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "http://127.0.0.1:8080".into())
        .trim_end_matches('/')
        .to_string();
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let connections: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(16);
    let addr = url.trim_start_matches("http://").to_string();
    let (lat, errors) = fmcv_load(&addr, seconds, connections);
    report("POST /api/fmcv", &lat, errors, seconds, connections);
    for clients in [1, 4] {
        let (rate, errors) = ws_clients(&url, clients, seconds.min(3.0));
        println!(
            "WebSocket ESV -> deformed vertices: {clients} client(s), {rate:.0} round trips/s per client, {errors} errors; frames of {} bytes",
            FRAME_BYTES.load(std::sync::atomic::Ordering::Relaxed)
        );
    }
    // Abuse: two render flooders and two WebSocket flooders.
    let until = Instant::now() + Duration::from_secs_f64(seconds + 0.5);
    let renders: Vec<_> = (0..2)
        .map(|_| {
            let url = url.clone();
            std::thread::spawn(move || render_flood(&url, until))
        })
        .collect();
    let ws_flood = {
        let url = url.clone();
        std::thread::spawn(move || ws_clients(&url, 2, seconds + 0.5))
    };
    let (lat, errors) = fmcv_load(&addr, seconds, connections);
    report(
        "POST /api/fmcv during a render and a WebSocket flood",
        &lat,
        errors,
        seconds,
        connections,
    );
    let (mut ok, mut busy, mut failed) = (0, 0, 0);
    for r in renders {
        let (o, b, f) = r.join().expect("flooder");
        ok += o;
        busy += b;
        failed += f;
    }
    let (rate, ws_errors) = ws_flood.join().expect("WebSocket flooder");
    println!(
        "  render flood: {ok} rendered, {busy} answered 503 (busy), {failed} errors; WebSocket flood: {rate:.0} round trips/s per client, {ws_errors} errors"
    );
}
