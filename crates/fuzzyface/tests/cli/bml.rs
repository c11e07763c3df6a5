//! BML blocks on the command line: `bml schedule` and `animate BLOCK.xml`.

use super::{example, json, read_jsonl, run, run_ok, stderr, stdout};

/// `bml schedule`: the table and the JSON give the same times, skipped
/// elements are warnings on stderr at their line and column, and a bad
/// block is a located error with status 2.
#[test]
pub(crate) fn bml_schedule_prints_every_sync_point() {
    let block = example("greeting.xml");
    let o = run_ok(&["bml", "schedule", &block]);
    let table = stdout(&o);
    assert!(
        table.starts_with("block greeting (MERGE): 5 behaviour(s)"),
        "{table}"
    );
    assert!(
        stderr(&o).contains("greeting.xml:15:3: <gesture> skipped"),
        "{}",
        stderr(&o)
    );
    let j = json(&["bml", "schedule", &block, "--json"]);
    let s1 = &j["behaviours"][0];
    assert_eq!(
        (s1["id"].as_str(), s1["element"].as_str()),
        (Some("s1"), Some("speech"))
    );
    let tm1 = s1["sync"]["tm1"].as_f64().unwrap();
    // The nod's stroke and the smile's peak are on the marker.
    let of = |id: &str| {
        j["behaviours"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["id"] == id)
            .unwrap()["sync"]
            .clone()
    };
    assert_eq!(of("nod")["stroke"].as_f64(), Some(tm1));
    assert_eq!(of("joy")["attackPeak"].as_f64(), Some(tm1));
    assert!(table.contains(&format!("tm1 {tm1:.3}")), "{table}");
    assert_eq!(j["warnings"].as_array().unwrap().len(), 1);
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.xml");
    std::fs::write(
        &bad,
        "<bml id=\"b\">\n  <head id=\"h\" lexeme=\"NOD\" start=\"s1:tm1\"/>\n</bml>\n",
    )
    .unwrap();
    let o = run(&["bml", "schedule", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bad.xml:2:29: h.start: refers to `s1`, which is no behaviour"),
        "{}",
        stderr(&o)
    );
}

/// `animate BLOCK.xml`: the frames run to the block's end, the emotion and
/// speech come when the schedule says, a bad block writes nothing, and
/// speech flags are refused (the block speaks for itself).
#[test]
pub(crate) fn animate_realizes_a_block() {
    let dir = tempfile::tempdir().unwrap();
    let block = example("greeting.xml");
    let track = dir.path().join("f.jsonl");
    let gif = dir.path().join("g.gif");
    run_ok(&[
        "animate",
        &block,
        "--fps",
        "10",
        "--size",
        "32",
        "--still",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        gif.to_str().unwrap(),
    ]);
    let j = json(&["bml", "schedule", &block, "--json"]);
    let end = j["end"].as_f64().unwrap();
    let lines = read_jsonl(&track);
    let last = lines.last().unwrap()["time"].as_f64().unwrap();
    assert!(
        last <= end && last + 0.1 > end,
        "frames to {last} s; the block ends at {end}"
    );
    let num = |l: &serde_json::Value, k: &str, f: &str| l[k][f].as_f64().unwrap();
    let at = |t: f64| {
        lines
            .iter()
            .min_by(|a, b| {
                let d = |l: &serde_json::Value| (l["time"].as_f64().unwrap() - t).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    };
    assert_eq!(num(at(0.0), "displayed", "happiness"), 0.0);
    assert!((num(at(2.0), "displayed", "happiness") - 0.7).abs() < 1e-9);
    assert!(at(1.5)["speech"].as_f64().unwrap() > 0.99);
    assert_eq!(at(0.0)["speech"].as_f64().unwrap(), 0.0);
    // The head nods inside the nod only (--still: no idle motion).
    let nod = &j["behaviours"][2]["sync"];
    let (a, b) = (nod["start"].as_f64().unwrap(), nod["end"].as_f64().unwrap());
    for l in &lines {
        let t = l["time"].as_f64().unwrap();
        if t < a || t > b {
            assert_eq!(num(l, "head", "pitch"), 0.0, "{t}");
        }
    }
    let bad = dir.path().join("bad.xml");
    std::fs::write(
        &bad,
        "<bml id=\"b\"><faceLexeme id=\"f\" lexeme=\"WIGGLE\"/></bml>",
    )
    .unwrap();
    let out = dir.path().join("bad.gif");
    let o = run(&[
        "animate",
        bad.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bad.xml:1:13: f.lexeme: `WIGGLE` is not one of BML's face lexemes"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = run(&[
        "animate",
        &block,
        "--say",
        "hi",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("speaks in its own <speech>"),
        "{}",
        stderr(&o)
    );
}

/// `export --format vrma --timeline BLOCK.xml`: the block's own speech
/// drives the vowel presets (the text's `ee` and `ih` show), and the file
/// validates.
#[test]
pub(crate) fn a_block_exports_as_a_vrm_animation_with_its_speech() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.vrma");
    run_ok(&[
        "export",
        "--format",
        "vrma",
        "--timeline",
        &example("greeting.xml"),
        "-o",
        out.to_str().unwrap(),
    ]);
    super::exports::validate_gltf(&[&out]);
    let bytes = std::fs::read(&out).unwrap();
    let (j, bin) = super::exports::glb_parts(&bytes);
    let largest = |preset: &str| -> f32 {
        let node = &j["extensions"]["VRMC_vrm_animation"]["expressions"]["preset"][preset]["node"];
        let anim = &j["animations"][0];
        let channel = anim["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| &c["target"]["node"] == node)
            .unwrap();
        let acc = &j["accessors"][anim["samplers"][channel["sampler"].as_u64().unwrap() as usize]
            ["output"]
            .as_u64()
            .unwrap() as usize];
        let view = &j["bufferViews"][acc["bufferView"].as_u64().unwrap() as usize];
        let at = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        (0..acc["count"].as_u64().unwrap() as usize)
            .map(|k| f32::from_le_bytes(bin[at + 12 * k..at + 12 * k + 4].try_into().unwrap()))
            .fold(0.0, f32::max)
    };
    assert!(
        largest("ee") > 0.3 && largest("ih") > 0.3,
        "ee {} ih {}",
        largest("ee"),
        largest("ih")
    );
    assert!(largest("happy") > 0.69 && largest("sad") == 0.0);
}

/// `POST /api/bml`: the frames a block plays as (what `animate` gives for
/// the same block), its schedule as `bml schedule --json` prints it, and
/// the BML feedback in time order, from the block's start to its end; a
/// bad block is a 400 naming the place.
#[test]
pub(crate) fn the_api_realizes_a_block_with_its_feedback() {
    let block = std::fs::read_to_string(example("greeting.xml")).unwrap();
    let s = super::Server::start(&[]);
    let req = ureq::post(&format!("{}/api/bml?fps=10&still=true", s.url))
        .set("Content-Type", "application/xml");
    let (status, _, body) = s.request(req, &block);
    let j: serde_json::Value = serde_json::from_slice(&body)
        .unwrap_or_else(|_| panic!("{status}: {}", String::from_utf8_lossy(&body)));
    assert_eq!(status, 200, "{j}");
    let cli = json(&["bml", "schedule", &example("greeting.xml"), "--json"]);
    assert_eq!(j["schedule"]["behaviours"], cli["behaviours"]);
    // The frames are animate's.
    let dir = tempfile::tempdir().unwrap();
    let track = dir.path().join("f.jsonl");
    run_ok(&[
        "animate",
        &example("greeting.xml"),
        "--fps",
        "10",
        "--size",
        "16",
        "--still",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        dir.path().join("g.gif").to_str().unwrap(),
    ]);
    let lines = read_jsonl(&track);
    let frames = j["frames"].as_array().unwrap();
    assert_eq!(frames.len(), lines.len());
    for (f, l) in frames.iter().zip(&lines) {
        assert_eq!(f["fmcv"], l["fmcv"], "at {}", l["time"]);
    }
    let feedback = j["feedback"].as_array().unwrap();
    let first = feedback[0]["xml"].as_str().unwrap();
    let last = feedback.last().unwrap()["xml"].as_str().unwrap();
    assert!(
        first.starts_with("<blockProgress")
            && first.contains("id=\"greeting:start\"")
            && first.contains("characterId=\"tutor\""),
        "{first}"
    );
    assert!(
        last.contains("id=\"greeting:end\"")
            && last.contains(&format!("globalTime=\"{}\"", cli["end"])),
        "{last}"
    );
    assert!(feedback.iter().any(
        |f| f["xml"].as_str().unwrap().starts_with("<warningFeedback")
            && f["xml"].as_str().unwrap().contains("line 15, column 3")
    ));
    let tm1 = cli["behaviours"][0]["sync"]["tm1"].as_f64().unwrap();
    assert!(feedback.iter().any(|f| f["time"].as_f64() == Some(tm1)
        && f["xml"]
            .as_str()
            .unwrap()
            .contains("id=\"greeting:nod:stroke\"")));
    let times: Vec<f64> = feedback
        .iter()
        .map(|f| f["time"].as_f64().unwrap())
        .collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]));
    let req = ureq::post(&format!("{}/api/bml", s.url)).set("Content-Type", "application/xml");
    let (status, _, body) = s.request(
        req,
        "<bml id=\"b\">\n<gaze id=\"g\" target=\"left\" start=\"x:end\"/></bml>",
    );
    let body = String::from_utf8_lossy(&body);
    assert_eq!(status, 400, "{body}");
    assert!(
        body.contains("block.xml:2:28: g.start: refers to `x`"),
        "{body}"
    );
}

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

/// A viseme track beside a block times its speech's mouth: its times count
/// from the speech's start, the jaw opens on its `aa` and not where the
/// spelling rules would put the text's vowels; `--say` is refused.
#[test]
pub(crate) fn a_viseme_track_times_a_block_s_speech() {
    let dir = tempfile::tempdir().unwrap();
    let block = dir.path().join("b.xml");
    std::fs::write(
        &block,
        r#"<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b"><speech id="s" start="1"><text>Mmm mmm.</text></speech><wait id="w" start="0" duration="3"/></bml>"#,
    )
    .unwrap();
    let track = dir.path().join("t.txt");
    std::fs::write(&track, "0.0 sil\n0.6 aa\n1.2 sil\n").unwrap();
    let frames = |extra: &[&str]| {
        let out = dir.path().join("f.jsonl");
        let gif = dir.path().join("g.gif");
        let mut args = vec![
            "animate",
            block.to_str().unwrap(),
            "--fps",
            "10",
            "--size",
            "32",
            "--still",
            "--fmcv-out",
            out.to_str().unwrap(),
            "-o",
            gif.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run_ok(&args);
        read_jsonl(&out)
    };
    let jaw = |lines: &[serde_json::Value], t: f64| {
        let l = lines
            .iter()
            .find(|l| (l["time"].as_f64().unwrap() - t).abs() < 1e-6)
            .unwrap();
        l["fmcv"]["jaw"].as_f64().unwrap()
    };
    let spelled = frames(&[]);
    let timed = frames(&["--visemes", track.to_str().unwrap()]);
    // "Mmm mmm." keeps the lips closed; the track opens the jaw at 1.6..2.2 s.
    assert!(jaw(&timed, 1.9) > 0.3, "{}", jaw(&timed, 1.9));
    assert!(jaw(&spelled, 1.9) < 0.05, "{}", jaw(&spelled, 1.9));
    assert!(jaw(&timed, 1.2) < 0.05);
    let o = run(&[
        "animate",
        block.to_str().unwrap(),
        "--say",
        "hi",
        "-o",
        dir.path().join("x.gif").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--say: a BML block speaks in its own <speech>"),
        "{}",
        stderr(&o)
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
