//! The study under stress and in a browser: a kill -9 in the middle of
//! concurrent answers, and the paper's study taken by 20 participants in
//! Chromium.

use super::study::{answer, small_study, StudyServer};
use super::{load, run, run_ok, stderr, stdout, workspace, Command, Path, Value};

/// 50 sessions of 10 items from 10 threads; the server is killed with
/// SIGKILL halfway. Every answer it acknowledged is in the file after a
/// restart, and a session continues where it stopped.
#[test]
fn a_kill_9_loses_no_acknowledged_answer() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 10, "");
    let db = dir.path().join("crash.sqlite");
    // 50 sessions from one address at once: no per-address budget.
    let s = StudyServer::start(&study, &db, &["--session-rate", "0"]);
    let sessions: Vec<(String, Vec<String>)> = (0..50)
        .map(|_| {
            let v = s.session();
            let items = v["items"]
                .as_array()
                .unwrap()
                .iter()
                .map(|i| i["id"].as_str().unwrap().to_string())
                .collect();
            (v["session"].as_str().unwrap().to_string(), items)
        })
        .collect();
    let acked = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let sent = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let url = s.url.clone();
    let threads: Vec<_> = (0..10)
        .map(|t| {
            let mine: Vec<(String, Vec<String>)> = sessions.iter().skip(t).step_by(10).cloned().collect();
            let (acked, sent, url) = (acked.clone(), sent.clone(), url.clone());
            std::thread::spawn(move || {
                let agent = ureq::AgentBuilder::new().timeout(std::time::Duration::from_secs(5)).build();
                for k in 0..10 {
                    for (session, items) in &mine {
                        let body = serde_json::json!({"session": session, "item": items[k], "answer": "b"}).to_string();
                        sent.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                        match agent.post(&format!("{url}/api/study/answers")).set("Content-Type", "application/json").send_string(&body) {
                            Ok(r) if r.status() == 200 => acked.lock().unwrap().push((session.clone(), items[k].clone())),
                            Ok(r) => panic!("status {}", r.status()),
                            // The server is gone: stop this client.
                            Err(_) => return,
                        }
                    }
                }
            })
        })
        .collect();
    while sent.load(std::sync::atomic::Ordering::SeqCst) < 250 {
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    s.kill();
    for t in threads {
        t.join().unwrap();
    }
    let acked = acked.lock().unwrap().clone();
    assert!(
        acked.len() >= 200 && acked.len() < 500,
        "{} acknowledged",
        acked.len()
    );
    let o = run_ok(&[
        "study",
        "export",
        "--db",
        db.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let stored: std::collections::HashSet<(String, String)> = v["answers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            (
                a["session"].as_str().unwrap().to_string(),
                a["item"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let lost: Vec<_> = acked.iter().filter(|a| !stored.contains(a)).collect();
    assert!(
        lost.is_empty(),
        "{} acknowledged answers lost, e.g. {:?}",
        lost.len(),
        lost.first()
    );
    assert_eq!(v["sessions"].as_array().unwrap().len(), 50);
    // Restarted on the same file, it resumes: a session stopped by the
    // kill (fewer than 500 answers are stored, so one is) continues.
    let s = StudyServer::start(&study, &db, &[]);
    let (session, item, given) = sessions
        .iter()
        .find_map(|(session, items)| {
            let (status, v) = s.get(&format!("/api/study/sessions/{session}"));
            assert_eq!(status, 200);
            let given = v["answers"].as_object().unwrap().clone();
            let open = items.iter().find(|i| !given.contains_key(*i))?;
            Some((session, open, given.len()))
        })
        .expect("a session the kill stopped");
    assert_eq!(answer(&s, session, item, "c").0, 200);
    let (_, v) = s.get(&format!("/api/study/sessions/{session}"));
    assert_eq!(v["answers"].as_object().unwrap().len(), given + 1);
}

/// The paper's study in Chromium: 20 participants (half on a phone-sized
/// page, half with the keyboard only) whose answers reproduce Table 4 and
/// Figure 7's counts; `study report` must print exactly the paper's
/// percentages (tests/e2e/study.mjs).
#[test]
fn twenty_participants_in_chromium_reproduce_table_4() {
    let root = workspace();
    assert!(
        root.join("node_modules/playwright-core").exists(),
        "node_modules/playwright-core is missing: run `npm ci` (scripts/test does)"
    );
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    assert!(
        Path::new(&chromium).exists(),
        "{chromium} is missing: apt-get install chromium (.ci/run does)"
    );
    let dir = tempfile::tempdir().unwrap();
    let shots = root.join("target/e2e");
    std::fs::create_dir_all(&shots).unwrap();
    let o = Command::new("node")
        .current_dir(&root)
        .arg("tests/e2e/study.mjs")
        .arg(env!("CARGO_BIN_EXE_fuzzyface"))
        .arg(dir.path())
        .arg(&shots)
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "study e2e failed:\n{}\n{}",
        stdout(&o),
        stderr(&o)
    );
    assert!(stdout(&o).contains("study e2e: ok"), "{}", stdout(&o));
    let db = dir.path().join("study.sqlite");
    let report = stdout(&run_ok(&["study", "report", "--db", db.to_str().unwrap()]));
    assert!(
        report.contains("20 participant(s), 20 complete, 160 answer(s)"),
        "{report}"
    );
    // Every cell of the matrix is the paper's: `ours (paper)`.
    let labels = fuzzyface::paper::TABLE4_LABELS;
    let mut cells = 0;
    for line in report
        .lines()
        .skip_while(|l| !l.starts_with("Recognised as"))
        .skip(2)
        .take(7)
    {
        let label = line.split_whitespace().next().unwrap();
        assert!(labels.contains(&label), "{line}");
        let rest = &line[label.len()..];
        for cell in rest.split(')').filter(|c| !c.trim().is_empty()) {
            let (ours, paper) = cell.trim().split_once(" (").unwrap();
            assert_eq!(ours, paper, "{label}: {line}");
            cells += 1;
        }
    }
    assert_eq!(cells, 49, "{report}");
    for (answer, n) in [
        ("anger and disgust", 11),
        ("sadness only", 3),
        ("disgust only", 1),
        ("anger only", 5),
        ("fear and anger", 0),
    ] {
        let line = report
            .lines()
            .find(|l| l.trim_start_matches([' ', '*']).starts_with(answer))
            .unwrap();
        let words: Vec<&str> = line.split_whitespace().collect();
        let k = words.iter().position(|w| *w == "paper").unwrap();
        assert_eq!(words[k + 1], n.to_string(), "{line}");
        assert!(line.contains(&format!(" {n} ")), "{line}");
    }
    // The heat map.
    let plot = dir.path().join("table4.png");
    run_ok(&[
        "study",
        "report",
        "--db",
        db.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let img = load(&plot);
    assert!(
        img.width > 600 && img.height > 400,
        "{}x{}",
        img.width,
        img.height
    );
    let svg = dir.path().join("table4.svg");
    run_ok(&[
        "study",
        "report",
        "--db",
        db.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains(">95%</text>"));
    let o = run(&[
        "study",
        "report",
        "--db",
        db.to_str().unwrap(),
        "--plot",
        "x.gif",
    ]);
    assert!(
        stderr(&o).contains("--plot <FILE>")
            && stderr(&o).contains("expected a file name ending in .svg or .png, found `x.gif`"),
        "{}",
        stderr(&o)
    );
}
