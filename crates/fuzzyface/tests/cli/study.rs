//! `fuzzyface study`: the study file, the questionnaire's API, the SQLite
//! store (a kill -9 in the middle of concurrent answers), the report, and
//! the paper's study taken by 20 participants in Chromium.

use super::{bin, no_panic, run, run_ok, stderr, stdout, Output, Path, PathBuf, Stdio, Value};

/// A running `study serve`.
pub(crate) struct StudyServer {
    pub(crate) child: std::process::Child,
    pub(crate) url: String,
}

impl StudyServer {
    pub(crate) fn start(study: &Path, db: &Path, extra: &[&str]) -> StudyServer {
        use std::io::BufRead;
        let mut child = bin()
            .arg("study")
            .arg("serve")
            .arg(study)
            .arg("--db")
            .arg(db)
            .args(["--port", "0", "--host", "127.0.0.1"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start the study server");
        let mut line = String::new();
        std::io::BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert!(line.starts_with("study at http://127.0.0.1:"), "{line}");
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .unwrap()
            .trim_end_matches('/')
            .to_string();
        StudyServer { child, url }
    }

    pub(crate) fn call(&self, req: ureq::Request, body: Option<&str>) -> (u16, Value) {
        let r = match body {
            Some(b) => req.set("Content-Type", "application/json").send_string(b),
            None => req.call(),
        };
        let resp = match r {
            Ok(r) => r,
            Err(ureq::Error::Status(_, r)) => r,
            Err(e) => panic!("{e}"),
        };
        let status = resp.status();
        let text = resp.into_string().unwrap();
        let v = serde_json::from_str(&text).unwrap_or(Value::String(text));
        (status, v)
    }

    pub(crate) fn post(&self, path: &str, body: &str) -> (u16, Value) {
        self.call(ureq::post(&format!("{}{path}", self.url)), Some(body))
    }

    pub(crate) fn get(&self, path: &str) -> (u16, Value) {
        self.call(ureq::get(&format!("{}{path}", self.url)), None)
    }

    pub(crate) fn session(&self) -> Value {
        let (status, v) = self.post("/api/study/sessions", "{}");
        assert_eq!(status, 200, "{v}");
        v
    }

    pub(crate) fn kill(mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

impl Drop for StudyServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A study of `n` items showing one small rendered face (as an image
/// file, so the server starts at once), with `settings` at the top.
pub(crate) fn small_study(dir: &Path, n: usize, settings: &str) -> PathBuf {
    let face = dir.join("face.png");
    if !face.exists() {
        run_ok(&[
            "render",
            "--size",
            "32",
            "--supersample",
            "1",
            "-o",
            face.to_str().unwrap(),
        ]);
    }
    let mut text = format!("{settings}\noptions = [\"a\", \"b\", \"c\"]\n");
    for k in 0..n {
        text.push_str(&format!(
            "[[item]]\nid = \"i{k}\"\nintended = \"a\"\nimage = \"face.png\"\n"
        ));
    }
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `study serve STUDY --db DB EXTRA...` that is expected to stop (on an
/// error), with its output.
fn serve_once(study: &Path, db: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "study",
        "serve",
        study.to_str().unwrap(),
        "--db",
        db.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

pub(crate) fn answer(s: &StudyServer, session: &str, item: &str, answer: &str) -> (u16, Value) {
    s.post(
        "/api/study/answers",
        &serde_json::json!({"session": session, "item": item, "answer": answer}).to_string(),
    )
}

#[test]
fn init_writes_the_papers_study_and_keeps_an_existing_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("s");
    let o = run_ok(&["study", "init", d.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("next: fuzzyface study serve"),
        "{}",
        stdout(&o)
    );
    let text = std::fs::read_to_string(d.join("study.toml")).unwrap();
    assert_eq!(text.matches("[[item]]").count(), 8);
    let o = run(&["study", "init", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("exists; give --force"),
        "{}",
        stderr(&o)
    );
    run_ok(&["study", "init", d.to_str().unwrap(), "--force"]);
}

#[test]
fn a_bad_study_file_is_named_by_line_column_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 2, "");
    let good = std::fs::read_to_string(&study).unwrap();
    let text = good.replacen("intended = \"a\"", "intended = \"z\"", 1);
    std::fs::write(&study, &text).unwrap();
    let db = dir.path().join("x.sqlite");
    let o = serve_once(&study, &db, &[]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    let line = text.lines().position(|l| l.contains("\"z\"")).unwrap() + 1;
    let want = format!(
        "study.toml:{line}:12: item[0].intended: `z` is not one of the item's options: a, b, c"
    );
    assert!(stderr(&o).contains(&want), "{}", stderr(&o));
    assert!(!db.exists(), "a bad study must not create the database");
    for (bad, message) in [
        (
            "view = \"side\"",
            "view: unknown view `side`; expected front or three-quarter",
        ),
        ("seed = -1", "seed: expected a whole number >= 0"),
        ("colour = 1", "unknown field `colour`"),
    ] {
        std::fs::write(&study, format!("{bad}\n{text}")).unwrap();
        let o = serve_once(&study, &db, &[]);
        assert!(
            stderr(&o).contains("study.toml:1:"),
            "{bad}: {}",
            stderr(&o)
        );
        assert!(stderr(&o).contains(message), "{bad}: {}", stderr(&o));
    }
    std::fs::write(&study, good.replace("face.png", "missing.png")).unwrap();
    let o = serve_once(&study, &db, &[]);
    assert!(
        stderr(&o).contains("item[0].image: cannot read"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn answers_are_checked_field_by_field() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 3, "seed = 7");
    let s = StudyServer::start(&study, &dir.path().join("a.sqlite"), &[]);
    let v = s.session();
    let id = v["session"].as_str().unwrap().to_string();
    assert_eq!(v["items"].as_array().unwrap().len(), 3);
    assert_eq!(v["items"][0]["options"], serde_json::json!(["a", "b", "c"]));
    let image = v["items"][0]["image"].as_str().unwrap();
    let png = ureq::get(&format!("{}{image}", s.url)).call().unwrap();
    assert_eq!(png.content_type(), "image/png");

    assert_eq!(
        answer(&s, &id, "i0", "a"),
        (200, serde_json::json!({"stored": "new"}))
    );
    // The same answer again changes nothing; another is refused.
    assert_eq!(
        answer(&s, &id, "i0", "a"),
        (200, serde_json::json!({"stored": "unchanged"}))
    );
    let (status, v) = answer(&s, &id, "i0", "b");
    assert_eq!(status, 409, "{v}");
    assert_eq!(v["field"], "answer");
    let bad = |body: &str, field: Option<&str>, message: &str| {
        let (status, v) = s.post("/api/study/answers", body);
        assert_eq!(status, 400, "{body}: {v}");
        assert_eq!(v["field"].as_str(), field, "{body}: {v}");
        assert!(
            v["error"].as_str().unwrap().contains(message),
            "{body}: {v}"
        );
    };
    bad(
        &format!(r#"{{"session": "{id}", "item": "i9", "answer": "a"}}"#),
        Some("item"),
        "no item `i9`",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": "i1", "answer": "d"}}"#),
        Some("answer"),
        "expected one of: a, b, c",
    );
    bad(
        r#"{"session": "0000", "item": "i1", "answer": "a"}"#,
        Some("session"),
        "no session `0000`",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": "i1"}}"#),
        Some("answer"),
        "missing",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": 1, "answer": "a"}}"#),
        Some("item"),
        "expected a string",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": "i1", "answer": "a", "rating": 3}}"#),
        Some("rating"),
        "does not ask for a rating",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": "i1", "answer": "a", "comment": "x"}}"#),
        Some("comment"),
        "does not take comments",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": "i1", "answer": "a", "shown_ms": -5}}"#),
        Some("shown_ms"),
        "0 to 86400000",
    );
    bad(
        &format!(r#"{{"session": "{id}", "item": "i1", "answer": "a", "who": 1}}"#),
        Some("who"),
        "unknown field `who`",
    );
    bad("{\"session\": ", None, "malformed JSON at line 1");
    bad("[]", None, "expected a JSON object");
    let (status, _) = s.post(
        "/api/study/answers",
        &format!(
            r#"{{"session": "{id}", "item": "i1", "answer": "{}"}}"#,
            "x".repeat(20_000)
        ),
    );
    assert_eq!(status, 413);

    // A session continues after a reload, with its answers.
    let (status, again) = s.get(&format!("/api/study/sessions/{id}"));
    assert_eq!(status, 200);
    assert_eq!(again["answers"]["i0"]["answer"], "a");
    let (status, v) = s.get("/api/study/sessions/nope");
    assert_eq!((status, v["field"].as_str()), (404, Some("session")));
    let (status, _) = s.get("/api/study/images/i9.png");
    assert_eq!(status, 404);
    let (status, v) = s.get("/api/study/results?format=xml");
    assert_eq!((status, v["field"].as_str()), (400, Some("format")));
    let (status, _) = s.get("/api/nothing");
    assert_eq!(status, 404);
    let (status, _) = s.get("/api/study/answers");
    assert_eq!(status, 405);

    // From this machine but under another name (DNS rebinding): refused.
    let rebound = ureq::get(&format!("{}/api/study/results", s.url)).set("Host", "evil.example:80");
    assert_eq!(s.call(rebound, None).0, 403);
    let (status, r) = s.get("/api/study/results");
    assert_eq!(status, 200, "{r}");
    assert_eq!(r["participants"], 1);
    assert_eq!(r["complete"], 0);
    assert_eq!(r["items"]["i0"]["answers"]["a"], 1);
    assert_eq!(r["items"]["i0"]["intended"], "a");
    let csv = ureq::get(&format!("{}/api/study/results?format=csv", s.url))
        .call()
        .unwrap()
        .into_string()
        .unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "session,item,answer,rating,comment,shown,answered");
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(rows[1].starts_with(&format!("{id},i0,a,,,")), "{csv}");
}

#[test]
fn changes_ratings_and_comments_when_the_study_asks() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(
        dir.path(),
        2,
        "allow_changes = true\nrating = true\ncomment = true\nrandomize = false",
    );
    let s = StudyServer::start(&study, &dir.path().join("c.sqlite"), &[]);
    let v = s.session();
    let ids: Vec<&str> = v["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["id"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids,
        ["i0", "i1"],
        "randomize = false keeps the file's order"
    );
    let id = v["session"].as_str().unwrap();
    let send = |answer: &str, rating: Value| {
        s.post(
            "/api/study/answers",
            &serde_json::json!({"session": id, "item": "i0", "answer": answer, "rating": rating, "comment": "looks, \"odd\"", "shown_ms": 1500}).to_string(),
        )
    };
    let (status, v) = send("a", Value::Null);
    assert_eq!((status, v["field"].as_str()), (400, Some("rating")), "{v}");
    let (status, v) = send("a", serde_json::json!(8));
    assert_eq!((status, v["field"].as_str()), (400, Some("rating")), "{v}");
    assert_eq!(send("a", serde_json::json!(5)).1["stored"], "new");
    assert_eq!(send("b", serde_json::json!(5)).1["stored"], "changed");
    let csv = ureq::get(&format!("{}/api/study/results?format=csv", s.url))
        .call()
        .unwrap()
        .into_string()
        .unwrap();
    let row = csv.lines().nth(1).unwrap();
    assert!(
        row.starts_with(&format!("{id},i0,b,5,\"looks, \"\"odd\"\"\",")),
        "{row}"
    );
}

#[test]
fn results_need_the_admin_token_when_one_is_set() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 1, "");
    let s = StudyServer::start(
        &study,
        &dir.path().join("t.sqlite"),
        &["--admin-token", "s3cret-token"],
    );
    let (status, _) = s.get("/api/study/results");
    assert_eq!(status, 401);
    let wrong = ureq::get(&format!("{}/api/study/results", s.url))
        .set("Authorization", "Bearer s3cret-tokeN");
    assert_eq!(s.call(wrong, None).0, 401);
    let right = ureq::get(&format!("{}/api/study/results", s.url))
        .set("Authorization", "Bearer s3cret-token");
    let (status, v) = s.call(right, None);
    assert_eq!((status, v["participants"].as_u64()), (200, Some(0)), "{v}");
    // Participants' own calls need no token.
    assert_eq!(s.post("/api/study/sessions", "").0, 200);
    let o = serve_once(&study, Path::new("x.sqlite"), &["--admin-token", "short"]);
    assert!(
        stderr(&o).contains("at least 8 printable"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_second_server_on_the_same_file_is_refused_and_another_study_too() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 2, "");
    let db = dir.path().join("one.sqlite");
    let s = StudyServer::start(&study, &db, &[]);
    let o = serve_once(&study, &db, &["--port", "0"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is in use by another `fuzzyface study serve`"),
        "{}",
        stderr(&o)
    );
    // Reading works while it serves.
    run_ok(&["study", "export", "--db", db.to_str().unwrap()]);
    s.kill();
    // Another study's items on the same file: refused, nothing changed.
    let other = dir.path().join("other");
    std::fs::create_dir_all(&other).unwrap();
    let study2 = small_study(&other, 3, "");
    let o = serve_once(&study2, &db, &["--port", "0"]);
    assert!(
        stderr(&o).contains("holds another study's answers"),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "study",
        "report",
        "--db",
        dir.path().join("none.sqlite").to_str().unwrap(),
    ]);
    assert!(
        stderr(&o).contains("no such study database"),
        "{}",
        stderr(&o)
    );
    std::fs::write(
        dir.path().join("junk.sqlite"),
        "not a database at all, just text",
    )
    .unwrap();
    let o = run(&[
        "study",
        "report",
        "--db",
        dir.path().join("junk.sqlite").to_str().unwrap(),
    ]);
    no_panic(&o);
    assert!(stderr(&o).contains("junk.sqlite"), "{}", stderr(&o));
}
