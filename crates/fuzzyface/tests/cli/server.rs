//! The server.

use super::{
    bin, example, json, load, no_panic, run, run_ok, stderr, Command, Output, Stdio, Value,
};

pub(crate) struct Server {
    pub(crate) child: std::process::Child,
    pub(crate) url: String,
}

impl Server {
    pub(crate) fn start(extra: &[&str]) -> Server {
        use std::io::BufRead;
        let mut child = bin()
            .args(["serve", "--port", "0"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start the server");
        let mut line = String::new();
        std::io::BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert!(line.contains("bound to 127.0.0.1"), "{line}");
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .expect("the address")
            .trim_end_matches('/')
            .to_string();
        Server { child, url }
    }

    /// POSTs `body` as the viewer does: JSON, or TOML to `/api/timeline`.
    pub(crate) fn post(&self, path: &str, body: &str) -> (u16, String, Vec<u8>) {
        let ctype = if path.starts_with("/api/timeline") || path.contains("format=vrma") {
            "application/toml"
        } else {
            "application/json"
        };
        self.request(
            ureq::post(&format!("{}{path}", self.url)).set("Content-Type", ctype),
            body,
        )
    }

    /// Sends `req` with `body`; any status comes back, with its content
    /// type and body.
    pub(crate) fn request(&self, req: ureq::Request, body: &str) -> (u16, String, Vec<u8>) {
        let r = req.send_string(body);
        let resp = match r {
            Ok(r) => r,
            Err(ureq::Error::Status(_, r)) => r,
            Err(e) => panic!("{e}"),
        };
        let status = resp.status();
        let ctype = resp.content_type().to_string();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut resp.into_reader(), &mut bytes).unwrap();
        (status, ctype, bytes)
    }

    /// Ctrl-C: the server must stop cleanly.
    pub(crate) fn interrupt(mut self) -> Output {
        let pid = self.child.id().to_string();
        let ok = Command::new("kill").args(["-INT", &pid]).status().unwrap();
        assert!(ok.success());
        self.child.wait_with_output_taken()
    }
}

trait WaitTaken {
    fn wait_with_output_taken(&mut self) -> Output;
}

impl WaitTaken for std::process::Child {
    fn wait_with_output_taken(&mut self) -> Output {
        let status = self.wait().unwrap();
        let mut stdout = Vec::new();
        let mut stderr = Vec::new();
        if let Some(mut s) = self.stdout.take() {
            std::io::Read::read_to_end(&mut s, &mut stdout).ok();
        }
        if let Some(mut s) = self.stderr.take() {
            std::io::Read::read_to_end(&mut s, &mut stderr).ok();
        }
        Output {
            status,
            stdout,
            stderr,
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.child.kill().ok();
    }
}

pub(crate) fn json_of(bytes: &[u8]) -> Value {
    serde_json::from_slice(bytes)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(bytes)))
}

#[test]
pub(crate) fn api_endpoints_answer_like_the_cli() {
    let s = Server::start(&[]);
    let (status, ctype, body) = s.post("/api/fmcv", r#"{"happiness": 0.8}"#);
    assert_eq!((status, ctype.as_str()), (200, "application/json"));
    let cli = json(&["fmcv", "--happiness", "0.8", "--json"]);
    assert_eq!(json_of(&body), cli);

    let (status, ctype, png) = s.post(
        "/api/render?size=96&view=three-quarter",
        r#"{"surprise": 0.9}"#,
    );
    assert_eq!((status, ctype.as_str()), (200, "image/png"));
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.png");
    std::fs::write(&p, &png).unwrap();
    let img = load(&p);
    assert_eq!((img.width, img.height), (96, 96));
    let (status, _, png2) = s.post("/api/render?size=96", r#"{"fmcv": {"m1": 1, "jaw": 0.3}}"#);
    assert_eq!(status, 200);
    assert_ne!(png, png2);
    // One side of a muscle: the same picture as the CLI's `m1:left=1`.
    let (status, _, left) = s.post("/api/render?size=96", r#"{"fmcv": {"m1:left": 1}}"#);
    assert_eq!(status, 200);
    let cli = dir.path().join("left.png");
    run_ok(&[
        "render",
        "--fmcv",
        "m1:left=1",
        "--size",
        "96",
        "-o",
        cli.to_str().unwrap(),
    ]);
    assert_eq!(
        left,
        std::fs::read(&cli).unwrap(),
        "API and CLI one-sided smile"
    );
    let (_, _, both) = s.post("/api/render?size=96", r#"{"fmcv": {"m1": 1}}"#);
    assert_ne!(left, both);

    let mesh: Value = ureq::get(&format!("{}/api/mesh", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    let n = mesh["vertices"].as_u64().unwrap() as usize;
    assert!(n >= 4000);
    assert_eq!(mesh["positions"].as_array().unwrap().len(), 3 * n);
    assert_eq!(mesh["normals"].as_array().unwrap().len(), 3 * n);
    assert_eq!(mesh["colors"].as_array().unwrap().len(), 3 * n);
    let idx = mesh["indices"].as_array().unwrap();
    assert_eq!(idx.len() % 3, 0);
    assert!(idx.iter().all(|i| (i.as_u64().unwrap() as usize) < n));
    assert!(mesh["landmarks"]["lip_corner_left"].is_u64());

    let muscles: Value = ureq::get(&format!("{}/api/muscles", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    let list = muscles.as_array().unwrap();
    assert_eq!(list.len(), 18);
    assert_eq!(list[0]["id"], "zygomatic_major");
    assert_eq!(list[0]["action_units"], "AU12");
    assert_eq!(list[17]["id"], "jaw");

    let page = ureq::get(&format!("{}/", s.url))
        .call()
        .unwrap()
        .into_string()
        .unwrap();
    assert!(page.contains("<canvas id=\"face\">"));
    let presets: Value = ureq::get(&format!("{}/api/presets", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    assert_eq!(
        presets.as_array().unwrap().len(),
        14,
        "neutral, 6 emotions, 5 surprises, 2 blends"
    );
    // Typed, not a label to take apart: the blend of Figure 7.
    let blend = &presets[12];
    assert_eq!(blend["id"], "fig7-anger+disgust");
    assert_eq!(
        (blend["figure"].as_u64(), blend["name"].as_str()),
        (Some(7), Some("anger+disgust"))
    );
    assert!(blend["caption"].as_str().unwrap().starts_with("Fig. 7"));
    assert_eq!(blend["esv"]["anger"], 0.8);
    assert_eq!(blend["esv"]["disgust"], 0.8);
    assert_eq!(blend["esv"]["fear"], 0.0);
    let example = ureq::get(&format!("{}/api/examples/timeline", s.url))
        .call()
        .unwrap()
        .into_string()
        .unwrap();
    let (status, _, frames) = s.post("/api/timeline?fps=5", &example);
    assert_eq!(status, 200);
    let frames = json_of(&frames);
    assert_eq!(frames["frames"].as_array().unwrap().len(), 51);

    let (status, ctype, glb) = s.post("/api/export?format=glb", r#"{"happiness": 0.8}"#);
    assert_eq!((status, ctype.as_str()), (200, "model/gltf-binary"));
    assert_eq!(&glb[..4], b"glTF");
    let (status, ctype, obj) = s.post("/api/export?format=obj", r#"{"fmcv": {"jaw": 0.5}}"#);
    assert_eq!((status, ctype.as_str()), (200, "model/obj"));
    assert!(obj.starts_with(b"# fuzzyface"));
    let (status, _, _) = s.post("/api/export?format=fbx", "{}");
    assert_eq!(status, 400);
    // ?targets= as `export --targets`: the same bytes as the CLI's file.
    let dir = tempfile::tempdir().unwrap();
    for kind in ["arkit", "both", "muscles"] {
        let (status, _, glb) = s.post(
            &format!("/api/export?format=glb&targets={kind}"),
            r#"{"happiness": 0.8}"#,
        );
        assert_eq!(status, 200, "{kind}");
        let file = dir.path().join(format!("{kind}.glb"));
        run_ok(&[
            "export",
            "--format",
            "glb",
            "--targets",
            kind,
            "--happiness",
            "0.8",
            "-o",
            file.to_str().unwrap(),
        ]);
        assert!(
            std::fs::read(&file).unwrap() == glb,
            "targets={kind}: the API's glb is not the CLI's"
        );
    }
    for (path, want) in [
        (
            "/api/export?format=glb&targets=blendshapes",
            "unknown targets `blendshapes`; expected muscles, arkit or both",
        ),
        (
            "/api/export?format=obj&targets=arkit",
            "an OBJ is one posed mesh",
        ),
    ] {
        let (status, _, body) = s.post(path, "{}");
        assert_eq!(status, 400, "{path}");
        let body = String::from_utf8_lossy(&body);
        assert!(
            body.contains(want) && body.contains("targets"),
            "{path}: {body}"
        );
    }

    let out = s.interrupt();
    assert!(out.status.success(), "{:?}", out.status);
    assert!(String::from_utf8_lossy(&out.stdout).contains("shutting down"));
}

#[test]
pub(crate) fn api_bad_requests_get_400_or_413_naming_the_field() {
    let s = Server::start(&[]);
    let big = format!("{{\"anger\": 0.{}}}", "0".repeat(70_000));
    for (path, body, code, want, field) in [
        (
            "/api/fmcv",
            "{\"happiness\": 0.8",
            400,
            "malformed JSON at line 1 column 17",
            None,
        ),
        ("/api/fmcv", "[0.5]", 400, "expected a JSON object", None),
        (
            "/api/fmcv",
            r#"{"happiness": "high"}"#,
            400,
            "expected a number",
            Some("happiness"),
        ),
        (
            "/api/fmcv",
            r#"{"anger": 1.5}"#,
            400,
            "1.5 is out of range",
            Some("anger"),
        ),
        (
            "/api/fmcv",
            r#"{"anger": -0.1}"#,
            400,
            "out of range",
            Some("anger"),
        ),
        (
            "/api/fmcv",
            r#"{"anger": NaN}"#,
            400,
            "malformed JSON",
            None,
        ),
        (
            "/api/fmcv",
            r#"{"joy": 0.5}"#,
            400,
            "unknown field",
            Some("joy"),
        ),
        (
            "/api/fmcv",
            &big,
            413,
            "larger than the limit of 65536 bytes",
            None,
        ),
        (
            "/api/render",
            r#"{"fmcv": {"m99": 0.5}}"#,
            400,
            "unknown muscle",
            Some("fmcv.m99"),
        ),
        (
            "/api/render",
            r#"{"fmcv": {"m1": 2}}"#,
            400,
            "out of range",
            Some("fmcv.m1"),
        ),
        (
            "/api/render?size=5",
            "{}",
            400,
            "from 16 to 4096",
            Some("size"),
        ),
        (
            "/api/render?view=side",
            "{}",
            400,
            "unknown view `side`",
            Some("view"),
        ),
        ("/api/render?colour=red", "{}", 400, "bad query", None),
        (
            "/api/timeline",
            "[[key]]\ntime = 1.0\n[[key]]\ntime = 0.5\n",
            400,
            "timeline.toml:4:8",
            Some("key[1].time"),
        ),
        (
            "/api/timeline?fps=0",
            "[[key]]\ntime = 1.0\n",
            400,
            "1 to 100",
            Some("fps"),
        ),
    ] {
        let (status, ctype, bytes) = s.post(path, body);
        assert_eq!(
            status,
            code,
            "{path} {body:.60}: {}",
            String::from_utf8_lossy(&bytes)
        );
        assert_eq!(ctype, "application/json");
        let v = json_of(&bytes);
        let e = v["error"].as_str().unwrap();
        assert!(e.contains(want), "{path} {body:.60}: {e}");
        match field {
            Some(f) => assert_eq!(v["field"], f, "{e}"),
            None => assert!(v.get("field").is_none(), "{v}"),
        }
    }
}

pub(crate) fn ws_connect(
    url: &str,
) -> tungstenite::WebSocket<tungstenite::stream::MaybeTlsStream<std::net::TcpStream>> {
    let ws_url = url.replace("http://", "ws://") + "/ws";
    tungstenite::connect(ws_url).expect("connect").0
}

pub(crate) fn ws_frame(msg: tungstenite::Message) -> (Value, Vec<f32>) {
    let tungstenite::Message::Binary(b) = msg else {
        panic!("expected a binary frame, got {msg:?}")
    };
    let len = u32::from_le_bytes(b[0..4].try_into().unwrap()) as usize;
    let header: Value = serde_json::from_slice(&b[4..4 + len]).unwrap();
    let start = (4 + len).div_ceil(4) * 4;
    let floats = b[start..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (header, floats)
}

#[test]
pub(crate) fn websocket_answers_with_mode_fmcv_and_vertices_and_survives_bad_messages() {
    use tungstenite::Message;
    let s = Server::start(&[]);
    let mut ws = ws_connect(&s.url);
    ws.send(Message::Text(r#"{"happiness": 0.8}"#.into()))
        .unwrap();
    let (h, floats) = ws_frame(ws.read().unwrap());
    assert_eq!(h["mode"], "single");
    assert_eq!(h["emotions"], serde_json::json!(["happiness"]));
    let n = h["vertices"].as_u64().unwrap() as usize;
    assert_eq!(floats.len(), 9 * n, "positions, normals, colours");
    assert!(floats.iter().all(|x| x.is_finite()));
    let cli = json(&["fmcv", "--happiness", "0.8", "--json"]);
    assert_eq!(h["fmcv"], cli["fmcv"]);
    // A bad message: an error back, the connection stays open.
    for bad in [r#"{"happiness": 2}"#, "not json", r#"{"joy": 1}"#] {
        ws.send(Message::Text(bad.into())).unwrap();
        let Message::Text(t) = ws.read().unwrap() else {
            panic!("expected a text error")
        };
        let v: Value = serde_json::from_str(&t).unwrap();
        assert!(v["error"].is_string(), "{v}");
    }
    ws.send(Message::Binary(vec![1, 2, 3].into())).unwrap();
    assert!(matches!(ws.read().unwrap(), Message::Text(_)));
    // Muscles directly; the neutral face equals the rest mesh.
    ws.send(Message::Text(r#"{"fmcv": {"jaw": 1}}"#.into()))
        .unwrap();
    let (h, open) = ws_frame(ws.read().unwrap());
    assert_eq!(h["mode"], "muscles");
    assert!(
        h.get("sides").is_some_and(|x| x == &serde_json::json!({})),
        "{h}"
    );
    // One side: the header gives both sides and their mean; the face moves
    // on the subject's left (+x) only.
    ws.send(Message::Text(
        r#"{"fmcv": {"m1:left": 1, "m3": 0.4, "m3:right": 0.2}}"#.into(),
    ))
    .unwrap();
    let (h, one) = ws_frame(ws.read().unwrap());
    assert_eq!(
        h["sides"],
        serde_json::json!({
            "zygomatic_major": {"left": 1.0, "right": 0.0},
            "triangularis": {"left": 0.4, "right": 0.2}
        })
    );
    assert_eq!(h["fmcv"]["zygomatic_major"], 0.5);
    assert!((h["fmcv"]["triangularis"].as_f64().unwrap() - 0.3).abs() < 1e-12);
    ws.send(Message::Text("{}".into())).unwrap();
    let (h, rest) = ws_frame(ws.read().unwrap());
    assert_eq!(h["mode"], "neutral");
    let mesh: Value = ureq::get(&format!("{}/api/mesh", s.url))
        .call()
        .unwrap()
        .into_json()
        .unwrap();
    let p = mesh["positions"].as_array().unwrap();
    for (a, b) in rest.iter().zip(p) {
        assert!((*a as f64 - b.as_f64().unwrap()).abs() < 1e-4);
    }
    assert_ne!(open[..3 * n], rest[..3 * n], "the jaw moved vertices");
    // The one-sided frame moved skin on both sides (m3 is on both), but
    // the lip corner that moves most is on the left (+x): m1 at 1 there.
    let far = (0..n)
        .max_by(|&i, &j| {
            let d = |k: usize| {
                (0..3)
                    .map(|c| (one[3 * k + c] - rest[3 * k + c]).powi(2))
                    .sum::<f32>()
            };
            d(i).total_cmp(&d(j))
        })
        .unwrap();
    assert!(
        one[3 * far] > 1.0,
        "the largest move is at x = {}",
        one[3 * far]
    );
    // Colours: at rest the mesh's own; with the brows drawn down, the
    // glabella lines darken the skin and nothing gets lighter.
    let colors = mesh["colors"].as_array().unwrap();
    for (a, b) in rest[6 * n..].iter().zip(colors) {
        assert!((*a as f64 - b.as_f64().unwrap()).abs() < 1e-4);
    }
    ws.send(Message::Text(r#"{"fmcv": {"m13": 1}}"#.into()))
        .unwrap();
    let (_, frown) = ws_frame(ws.read().unwrap());
    let darker = frown[6 * n..]
        .iter()
        .zip(&rest[6 * n..])
        .filter(|(f, r)| **f < **r - 0.01)
        .count();
    assert!(darker > 20, "{darker} colour channels darkened");
    assert!(frown[6 * n..]
        .iter()
        .zip(&rest[6 * n..])
        .all(|(f, r)| *f <= *r + 1e-6));
    ws.close(None).ok();
}

#[test]
pub(crate) fn server_with_display_rules_reports_felt_and_displayed() {
    let s = Server::start(&["--display-rules", &example("display-rules.toml")]);
    let (status, _, body) = s.post("/api/fmcv", r#"{"sadness": 0.8}"#);
    assert_eq!(status, 200);
    let v = json_of(&body);
    assert_eq!(v["felt"]["sadness"], 0.8);
    assert_eq!(v["displayed"]["happiness"], 0.4);
    // A bad option fails before binding.
    let o = run(&[
        "serve",
        "--port",
        "0",
        "--display-rules",
        "/nonexistent/r.toml",
    ]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("/nonexistent/r.toml"));
}
