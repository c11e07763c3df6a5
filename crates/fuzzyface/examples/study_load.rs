//! Load test of a running `fuzzyface study serve`:
//!
//! ```text
//! cargo run --release -p fuzzyface --example study_load -- http://127.0.0.1:PORT [SECONDS] [PARTICIPANTS]
//! ```
//!
//! PARTICIPANTS (default 50) threads, each one participant after another
//! for SECONDS (default 10): start a session, then answer every item as
//! fast as the server acknowledges, over one keep-alive connection. Every
//! answer is committed to SQLite (synced) before its 200. Prints the
//! sessions and answers, answers per second, the answer latency
//! percentiles and the errors (any status but 200, or a failed request).
//! `scripts/bench-study` starts the server and runs this.

use std::time::{Duration, Instant};

fn participant(url: String, until: Instant, seed: u64) -> (Vec<Duration>, usize, usize) {
    let agent = ureq::AgentBuilder::new()
        .timeout(Duration::from_secs(30))
        .build();
    let (mut lat, mut errors, mut sessions) = (Vec::new(), 0, 0);
    let mut k = seed;
    while Instant::now() < until {
        let v: serde_json::Value = match agent
            .post(&format!("{url}/api/study/sessions"))
            .set("Content-Type", "application/json")
            .send_string("{}")
            .map_err(|e| e.to_string())
            .and_then(|r| r.into_json().map_err(|e| e.to_string()))
        {
            Ok(v) => v,
            Err(_) => {
                errors += 1;
                continue;
            }
        };
        sessions += 1;
        let session = v["session"].as_str().unwrap_or_default().to_string();
        for item in v["items"].as_array().into_iter().flatten() {
            let options = item["options"].as_array().map_or(0, Vec::len).max(1);
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let answer = &item["options"][(k >> 33) as usize % options];
            let body =
                serde_json::json!({"session": session, "item": item["id"], "answer": answer});
            let t0 = Instant::now();
            match agent
                .post(&format!("{url}/api/study/answers"))
                .set("Content-Type", "application/json")
                .send_string(&body.to_string())
            {
                Ok(r) if r.status() == 200 => lat.push(t0.elapsed()),
                _ => errors += 1,
            }
        }
    }
    (lat, errors, sessions)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let url = args
        .get(1)
        .expect("usage: study_load URL [SECONDS] [PARTICIPANTS]")
        .trim_end_matches('/')
        .to_string();
    let seconds: f64 = args.get(2).map_or(10.0, |s| s.parse().expect("SECONDS"));
    let n: usize = args.get(3).map_or(50, |s| s.parse().expect("PARTICIPANTS"));
    let start = Instant::now();
    let until = start + Duration::from_secs_f64(seconds);
    let threads: Vec<_> = (0..n)
        .map(|i| {
            let url = url.clone();
            std::thread::spawn(move || participant(url, until, i as u64 + 1))
        })
        .collect();
    let (mut lat, mut errors, mut sessions) = (Vec::new(), 0, 0);
    for t in threads {
        let (l, e, s) = t.join().expect("a participant thread");
        lat.extend(l);
        errors += e;
        sessions += s;
    }
    let wall = start.elapsed().as_secs_f64();
    lat.sort();
    let pct = |p: f64| {
        lat.get(((lat.len() as f64 * p) as usize).min(lat.len().saturating_sub(1)))
            .map_or(f64::NAN, |d| d.as_secs_f64() * 1e3)
    };
    println!(
        "{n} participants for {wall:.1} s: {sessions} sessions, {} answers ({:.0}/s), latency p50 {:.1} ms, p99 {:.1} ms, max {:.1} ms; {errors} errors",
        lat.len(),
        lat.len() as f64 / wall,
        pct(0.5),
        pct(0.99),
        lat.last().map_or(f64::NAN, |d| d.as_secs_f64() * 1e3),
    );
}
