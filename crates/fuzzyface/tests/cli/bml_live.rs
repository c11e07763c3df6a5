//! BML over WebSockets: `/ws/bml`'s feedback and live face per socket,
//! and the server's shared face (`?shared=true`, `POST /api/bml?shared=true`).

/// `/ws/bml`: blocks over a WebSocket get their feedback as they play
/// (start at once, sync points when due, end last); APPEND waits for what
/// plays, REPLACE cuts it (its end at once, no more of its points), and a
/// bad block gets a PARSING_FAILED warning and changes nothing.
#[test]
pub(crate) fn the_websocket_realizer_sends_feedback_as_blocks_play() {
    use std::time::{Duration, Instant};
    use tungstenite::Message;
    let s = super::Server::start(&[]);
    let url = s.url.replace("http://", "ws://") + "/ws/bml";
    let (mut ws, _) = tungstenite::connect(url).expect("connect");
    let read = |ws: &mut tungstenite::WebSocket<_>| -> (f64, String) {
        let t0 = Instant::now();
        loop {
            if let Message::Text(t) = ws.read().expect("a message") {
                return (t0.elapsed().as_secs_f64(), t.to_string());
            }
        }
    };
    let ns = r#"xmlns="http://www.bml-initiative.org/bml/bml-1.0""#;
    let block = |id: &str, comp: &str, end: f64| {
        format!(
            r#"<bml {ns} id="{id}" composition="{comp}"><gaze id="g" target="left" start="0" end="{end}"/></bml>"#
        )
    };
    // A bad block first: a warning, nothing else.
    ws.send(Message::text("<bml id=\"x\"><gaze id=\"g\"/></bml>"))
        .unwrap();
    let (_, m) = read(&mut ws);
    assert!(
        m.starts_with("<warningFeedback")
            && m.contains("PARSING_FAILED")
            && m.contains("block.xml:1:13"),
        "{m}"
    );
    // a plays 0.6 s; b is appended after it.
    let start = Instant::now();
    ws.send(Message::text(block("a", "MERGE", 0.6))).unwrap();
    ws.send(Message::text(block("b", "APPEND", 0.6))).unwrap();
    let mut got = Vec::new();
    while got.len() < 12 {
        let (_, m) = read(&mut ws);
        got.push((start.elapsed().as_secs_f64(), m));
    }
    let at = |id: &str| {
        got.iter()
            .find(|(_, m)| m.contains(&format!("id=\"{id}\"")))
            .unwrap_or_else(|| panic!("no feedback {id}: {got:?}"))
            .0
    };
    assert!(at("a:start") < 0.3, "{got:?}");
    assert!(at("a:end") >= 0.55, "{got:?}");
    assert!(
        at("b:start") >= at("a:end") - 0.02,
        "b started before a ended: {got:?}"
    );
    // (ready is 0.6 x 0.25 / 2 s in; the end 0.6 s after the start.)
    assert!(at("b:g:ready") > at("b:start") + 0.05, "{got:?}");
    assert!(at("b:end") >= at("b:start") + 0.55, "{got:?}");
    // c (long) is cut by d (REPLACE): c's end comes at once, none of its
    // later points.
    ws.send(Message::text(block("c", "MERGE", 30.0))).unwrap();
    let (_, m) = read(&mut ws);
    assert!(m.contains("id=\"c:start\""), "{m}");
    std::thread::sleep(Duration::from_millis(400));
    ws.send(Message::text(block("d", "REPLACE", 0.5))).unwrap();
    let mut after = Vec::new();
    while !after.iter().any(|m: &String| m.contains("id=\"d:end\"")) {
        after.push(read(&mut ws).1);
    }
    let pos = |id: &str| {
        after
            .iter()
            .position(|m| m.contains(&format!("id=\"{id}\"")))
    };
    assert!(pos("c:end").unwrap() < pos("d:start").unwrap(), "{after:?}");
    for late in ["c:g:ready", "c:g:relax", "c:g:end"] {
        assert!(pos(late).is_none(), "{late} after the REPLACE: {after:?}");
    }
    assert!(
        after.iter().any(|m| m.contains("id=\"d:g:ready\"")),
        "{after:?}"
    );
}

/// `/ws/bml?fps=N` plays the live face on the socket: JSON frames at N a
/// second between the feedback, the idle face before a block, the block's
/// face (here a nod and raised brows) while it plays; a bad `fps` is a 400.
#[test]
pub(crate) fn the_websocket_realizer_plays_the_live_face() {
    use std::time::{Duration, Instant};
    use tungstenite::Message;
    let s = super::Server::start(&[]);
    let base = s.url.replace("http://", "ws://") + "/ws/bml";
    match tungstenite::connect(format!("{base}?fps=0")) {
        Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 400),
        other => panic!("fps=0: {:?}", other.map(|_| ())),
    }
    let (mut ws, _) = tungstenite::connect(format!("{base}?fps=25&still=true")).expect("connect");
    let ns = r#"xmlns="http://www.bml-initiative.org/bml/bml-1.0""#;
    let (mut frames, mut feedback) = (Vec::new(), Vec::new());
    let start = Instant::now();
    let mut sent = false;
    while start.elapsed() < Duration::from_millis(2600) {
        if !sent && start.elapsed() > Duration::from_millis(400) {
            ws.send(Message::text(format!(
                r#"<bml {ns} id="n"><head id="h" lexeme="NOD" repetition="2" start="0" end="1.2"/><faceLexeme id="f" lexeme="RAISE_BROWS" amount="0.8" start="0" end="1.2"/></bml>"#
            )))
            .unwrap();
            sent = true;
        }
        match ws.read().expect("a message") {
            Message::Text(t) if t.starts_with('{') => {
                let v: serde_json::Value = serde_json::from_str(&t).unwrap();
                frames.push(v);
            }
            Message::Text(t) => feedback.push((frames.len(), t.to_string())),
            _ => {}
        }
    }
    // About 25 a second, in time order.
    assert!((50..=75).contains(&frames.len()), "{} frames", frames.len());
    let time = |v: &serde_json::Value| v["time"].as_f64().unwrap();
    assert!(frames.windows(2).all(|w| time(&w[1]) > time(&w[0])));
    let started = feedback
        .iter()
        .find(|(_, m)| m.contains("id=\"n:start\""))
        .expect("the block's start")
        .0;
    let pitch = |v: &serde_json::Value| v["motion"][4].as_f64().unwrap().abs();
    let brows = |v: &serde_json::Value| v["fmcv"]["frontalis_medialis"].as_f64().unwrap_or(0.0);
    let before = &frames[..started.saturating_sub(1)];
    assert!(before.len() > 5);
    assert!(before.iter().all(|f| pitch(f) < 1e-6 && brows(f) < 1e-6));
    let during = &frames[started..(started + 25).min(frames.len())];
    let most = during.iter().map(pitch).fold(0.0, f64::max);
    assert!(most > 2.0, "the nod reached {most} degrees");
    assert!(during.iter().any(|f| brows(f) > 0.7), "{during:?}");
    assert!(
        feedback.iter().any(|(_, m)| m.contains("id=\"n:end\"")),
        "{feedback:?}"
    );
}

/// `/ws/bml?shared=true`: one socket's block plays on the server's shared
/// face, which another socket watches (its frames raise the brows while
/// the block plays, and it gets the block's feedback too); the sender alone
/// gets its refusal; `still` and an fps above 25 are 400s there.
#[test]
pub(crate) fn the_shared_face_plays_one_client_s_blocks_to_another() {
    use std::time::{Duration, Instant};
    use tungstenite::Message;
    let s = super::Server::start(&[]);
    let base = s.url.replace("http://", "ws://") + "/ws/bml";
    for bad in [
        "?shared=true&still=true",
        "?shared=true&fps=60",
        "?shared=yes",
    ] {
        match tungstenite::connect(format!("{base}{bad}")) {
            Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 400, "{bad}"),
            other => panic!("{bad}: {:?}", other.map(|_| ())),
        }
    }
    let (mut watcher, _) =
        tungstenite::connect(format!("{base}?shared=true&fps=10")).expect("connect");
    let (mut agent, _) = tungstenite::connect(format!("{base}?shared=true")).expect("connect");
    if let tungstenite::stream::MaybeTlsStream::Plain(t) = agent.get_ref() {
        t.set_read_timeout(Some(Duration::from_millis(300)))
            .unwrap();
    }
    agent
        .send(Message::text("<bml id=\"x\"><gaze id=\"g\"/></bml>"))
        .unwrap();
    match agent.read().expect("the refusal") {
        Message::Text(t) => assert!(
            t.contains("PARSING_FAILED") && t.contains("block.xml:1:13"),
            "{t}"
        ),
        other => panic!("{other:?}"),
    }
    let ns = r#"xmlns="http://www.bml-initiative.org/bml/bml-1.0""#;
    let (mut frames, mut feedback, mut heard) = (Vec::new(), Vec::new(), Vec::new());
    let start = Instant::now();
    let mut sent = false;
    while start.elapsed() < Duration::from_millis(2500) {
        if !sent && start.elapsed() > Duration::from_millis(500) {
            agent
                .send(Message::text(format!(
                    r#"<bml {ns} id="shared"><faceLexeme id="f" lexeme="RAISE_BROWS" amount="0.9" start="0" end="1"/></bml>"#
                )))
                .unwrap();
            sent = true;
        }
        match watcher.read().expect("a message") {
            Message::Text(t) if t.starts_with('{') => {
                frames.push(serde_json::from_str::<serde_json::Value>(&t).unwrap())
            }
            Message::Text(t) => {
                feedback.push((frames.len(), t.to_string()));
                heard.push((start.elapsed().as_secs_f64(), t.to_string()));
            }
            _ => {}
        }
    }
    // The block's end comes about 1 s after its start.
    let heard_at = |id: &str| {
        heard
            .iter()
            .find(|(_, m)| m.contains(&format!("id=\"{id}\"")))
            .unwrap_or_else(|| panic!("no {id}: {heard:?}"))
            .0
    };
    let took = heard_at("shared:end") - heard_at("shared:start");
    assert!(
        (0.9..1.3).contains(&took),
        "the 1 s block ended after {took} s: {heard:?}"
    );
    // 10 a second of the stage's 25, in time order.
    assert!((18..=30).contains(&frames.len()), "{} frames", frames.len());
    let time = |v: &serde_json::Value| v["time"].as_f64().unwrap();
    assert!(frames.windows(2).all(|w| time(&w[1]) >= time(&w[0]) + 0.09));
    let brows = |v: &serde_json::Value| v["fmcv"]["frontalis_medialis"].as_f64().unwrap_or(0.0);
    let started = feedback
        .iter()
        .find(|(_, m)| m.contains("id=\"shared:start\""))
        .unwrap_or_else(|| panic!("the watcher got no start: {feedback:?}"))
        .0;
    assert!(frames[..started.saturating_sub(1)]
        .iter()
        .all(|f| brows(f) < 1e-6));
    assert!(
        frames[started..].iter().any(|f| brows(f) > 0.8),
        "{frames:?}"
    );
    assert!(
        feedback
            .iter()
            .any(|(_, m)| m.contains("id=\"shared:end\"")),
        "{feedback:?}"
    );
    assert!(
        feedback.iter().all(|(_, m)| !m.contains("PARSING_FAILED")),
        "{feedback:?}"
    );
    // The agent got the block's feedback as well.
    let mut got = String::new();
    while let Ok(Message::Text(t)) = agent.read() {
        got.push_str(&t);
    }
    assert!(
        got.contains("id=\"shared:start\"") && got.contains("id=\"shared:end\""),
        "{got}"
    );
    // POST /api/bml?shared=true plays a block there too: 202 with its
    // start, and the watcher hears it; a bad one is a located 400.
    let post = |body: &str| {
        let req = ureq::post(&format!("{}/api/bml?shared=true", s.url))
            .set("Content-Type", "application/xml");
        let (status, _, body) = s.request(req, body);
        (status, String::from_utf8(body).unwrap())
    };
    let (status, body) = post("<bml id=\"p\"><gaze id=\"g\" target=\"nowhere\"/></bml>");
    assert_eq!(status, 400, "{body}");
    assert!(body.contains("block.xml:1:13"), "{body}");
    let (status, body) = post(&format!(
        r#"<bml {ns} id="posted"><faceLexeme id="f" lexeme="RAISE_BROWS" start="0" end="0.3"/></bml>"#
    ));
    assert_eq!(status, 202, "{body}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert!(v["start"].as_f64().unwrap() > 2.0, "{body}");
    let t0 = Instant::now();
    let mut posted = String::new();
    while !posted.contains("id=\"posted:end\"") && t0.elapsed() < Duration::from_secs(5) {
        if let Message::Text(t) = watcher.read().expect("a message") {
            posted.push_str(&t);
        }
    }
    assert!(
        posted.contains("id=\"posted:start\"") && posted.contains("id=\"posted:end\""),
        "{posted}"
    );
}
