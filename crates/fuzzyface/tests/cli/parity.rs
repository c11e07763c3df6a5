//! The command line and the HTTP API check the same values with the same
//! code (`crates/fuzzyface/src/params/`): for each bad value, the message
//! after the front end's own prefix (clap's `invalid value 'X' for
//! '--flag'`, the API's ``query `name`: `` or ``field `name`: ``) is the
//! same.

use super::{no_panic, run, stderr, workspace, Server};

/// The message of a failed CLI run, without clap's prefix and a muscle
/// list's `entry N (...)`.
fn cli_message(args: &[&str]) -> String {
    let o = run(args);
    no_panic(&o);
    assert!(!o.status.success(), "{args:?} should fail");
    let err = stderr(&o);
    let line = err
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap_or_else(|| panic!("{args:?}: no error line in {err}"));
    let msg = match line.split_once("': ") {
        Some((_, m)) => m,
        None => line.trim_start_matches("error: "),
    };
    strip_entry(msg).to_string()
}

fn strip_entry(msg: &str) -> &str {
    if msg.starts_with("entry ") {
        if let Some((_, rest)) = msg.split_once("`): ") {
            return rest;
        }
    }
    msg
}

/// The message of a failed API call, without ``query `x`: `` or
/// ``field `x`: ``.
fn api_message(server: &Server, path: &str, body: &str) -> String {
    let (status, _, bytes) = server.post(path, body);
    assert_eq!(
        status,
        400,
        "{path} {body}: {}",
        String::from_utf8_lossy(&bytes)
    );
    let v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    let msg = v["error"].as_str().expect("an error message").to_string();
    for prefix in ["query `", "field `"] {
        if let Some(rest) = msg.strip_prefix(prefix) {
            if let Some((_, m)) = rest.split_once("`: ") {
                return m.to_string();
            }
        }
    }
    msg
}

#[test]
fn the_cli_and_the_api_give_the_same_message_for_the_same_bad_value() {
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    let png = png.to_str().unwrap();
    let gif = dir.path().join("x.gif");
    let gif = gif.to_str().unwrap();
    let timeline = workspace().join("examples/timeline.toml");
    let timeline_text = std::fs::read_to_string(&timeline).unwrap();
    let timeline = timeline.to_str().unwrap();
    // (CLI arguments, API path, API body, what the message must name)
    let esv = |flag: &'static str, v: &'static str| -> (Vec<String>, String, String, String) {
        let json = if v.parse::<f64>().is_ok() {
            v.to_string()
        } else {
            format!("\"{v}\"")
        };
        (
            vec!["fmcv".into(), format!("--{flag}"), v.into()],
            "/api/fmcv".into(),
            format!("{{\"{flag}\": {json}}}"),
            v.to_string(),
        )
    };
    let muscle = |name: &'static str, v: &'static str| -> (Vec<String>, String, String, String) {
        let json = if v.parse::<f64>().is_ok() {
            v.to_string()
        } else {
            format!("\"{v}\"")
        };
        (
            vec![
                "render".into(),
                "--fmcv".into(),
                format!("{name}={v}"),
                "-o".into(),
                png.into(),
            ],
            "/api/render".into(),
            format!("{{\"fmcv\": {{\"{name}\": {json}}}}}"),
            String::new(),
        )
    };
    let query = |cmd: &[&str], flag: &str, v: &str, path: &str, body: &str| {
        let mut args: Vec<String> = cmd.iter().map(|s| s.to_string()).collect();
        args.extend([format!("--{flag}"), v.to_string()]);
        (
            args,
            format!("{path}?{flag}={v}"),
            body.to_string(),
            v.to_string(),
        )
    };
    let render = ["render", "--anger", "0.5", "-o", png];
    let animate = ["animate", timeline, "-o", gif];
    let export = ["export", "--anger", "0.5", "-o", png];
    let cases = vec![
        esv("anger", "1.5"),
        esv("happiness", "-0.1"),
        esv("fear", "2"),
        esv("sadness", "1000000000"),
        esv("surprise", "high"),
        esv("disgust", "0,5"),
        muscle("m99", "0.5"),
        muscle("zygomatic", "1"),
        muscle("m1", "2"),
        muscle("jaw", "-1"),
        muscle("m17", "lots"),
        muscle("m1:up", "0.5"),
        muscle("jaw:left", "0.5"),
        muscle("m99:right", "0.5"),
        query(&render, "size", "5", "/api/render", r#"{"anger": 0.5}"#),
        query(&render, "size", "99999", "/api/render", r#"{"anger": 0.5}"#),
        query(&render, "size", "big", "/api/render", r#"{"anger": 0.5}"#),
        query(
            &render,
            "supersample",
            "0",
            "/api/render",
            r#"{"anger": 0.5}"#,
        ),
        query(
            &render,
            "supersample",
            "9",
            "/api/render",
            r#"{"anger": 0.5}"#,
        ),
        query(&render, "view", "side", "/api/render", r#"{"anger": 0.5}"#),
        query(&animate, "fps", "0", "/api/timeline", &timeline_text),
        query(&animate, "fps", "1000", "/api/timeline", &timeline_text),
        query(&animate, "fps", "ten", "/api/timeline", &timeline_text),
        query(&export, "format", "stl", "/api/export", r#"{"anger": 0.5}"#),
    ];
    assert!(cases.len() >= 20);
    for (args, path, body, names) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let cli = cli_message(&args);
        let api = api_message(&server, path, body);
        assert_eq!(cli, api, "{args:?} against {path} {body}");
        assert!(!cli.is_empty());
        assert!(cli.contains(names.as_str()), "{args:?}: {cli}");
    }
}
