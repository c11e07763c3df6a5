//! Regression tests of the hardening pass (issue 12): each input here once
//! crashed, froze or corrupted something. The manual's robustness page (docs/src/robustness.md)
//! lists them.

use super::{
    bin, example, load, no_panic, run, run_bytes, run_ok, stderr, stdout, Command, Output, Path,
    Server, Stdio, Value,
};
use std::io::Write;

/// M1: a duration or an episode end too large for a frame count is refused
/// with the limit named, by `animate`, `export --timeline` and the API.
#[test]
fn huge_durations_are_refused_not_overflowed() {
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.toml");
    std::fs::write(&huge, "duration = 1e20\n").unwrap();
    let huge = huge.to_str().unwrap();
    let gif = dir.path().join("x.gif");
    let glb = dir.path().join("x.glb");
    for args in [
        vec!["animate", huge, "-o", gif.to_str().unwrap()],
        vec![
            "export",
            "--format",
            "glb",
            "--timeline",
            huge,
            "-o",
            glb.to_str().unwrap(),
        ],
    ] {
        let o = run(&args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("frames, more than 90000"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
    assert!(!gif.exists() && !glb.exists());
    // An episode whose end overflows to infinity.
    let ep = dir.path().join("ep.toml");
    std::fs::write(
        &ep,
        "[[episode]]\nemotion = \"anger\"\nonset = 0.0\napex = 1.7e308\noffset = 1.7e308\npeak = 0.5\n",
    )
    .unwrap();
    let o = run(&["animate", ep.to_str().unwrap(), "-o", gif.to_str().unwrap()]);
    no_panic(&o);
    assert!(
        stderr(&o).contains("ep.toml:5:10: episode[0].end: the episode's end"),
        "{}",
        stderr(&o)
    );
    let server = Server::start(&[]);
    let (status, _, body) = server.post("/api/timeline?fps=100", "duration = 1e20\n");
    assert_eq!(status, 400, "{}", String::from_utf8_lossy(&body));
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["field"], "duration");
    assert!(
        v["error"].as_str().unwrap().contains("more than 90000"),
        "{v}"
    );
}

/// Runs fuzzyface under a file-size limit of `kib` KiB (writes past it fail
/// with EFBIG, as on a full disk; SIGXFSZ is ignored so the write returns
/// the error instead of killing the process).
fn run_limited(kib: u32, args: &[&str]) -> Output {
    Command::new("bash")
        .arg("-c")
        .arg(format!("trap '' XFSZ; ulimit -f {kib}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_fuzzyface"))
        .args(args)
        .output()
        .expect("run bash")
}

/// H3/M6: when writing fails part way, the old file stays as it was, no
/// temporary file is left, and the error names the path.
#[test]
fn a_failed_write_leaves_the_old_file_whole() {
    let dir = tempfile::tempdir().unwrap();
    let tl = example("timeline.toml");
    let at = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (png, gif, apng, glb, jsonl) = (
        at("face.png"),
        at("clip.gif"),
        at("clip.png"),
        at("face.glb"),
        at("track.jsonl"),
    );
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["render", "--size", "512", "-o", &png], &png),
        (
            vec!["animate", &tl, "--size", "96", "--fps", "5", "-o", &gif],
            &gif,
        ),
        (
            vec!["animate", &tl, "--size", "96", "--fps", "5", "-o", &apng],
            &apng,
        ),
        (
            vec!["export", "--format", "glb", "--anger", "0.7", "-o", &glb],
            &glb,
        ),
        (
            vec![
                "animate",
                &tl,
                "--fps",
                "5",
                "--fmcv-out",
                &jsonl,
                "-o",
                &gif,
            ],
            &jsonl,
        ),
    ];
    for (args, target) in cases {
        std::fs::write(target, "the old file\n").unwrap();
        let o = run_limited(8, &args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("cannot write {target}")),
            "{args:?}: {}",
            stderr(&o)
        );
        for entry in std::fs::read_dir(dir.path()).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".tmp"), "{args:?} left {name}");
            let text = std::fs::read(dir.path().join(&name)).unwrap();
            assert_eq!(text, b"the old file\n", "{args:?} changed {name}");
        }
    }
    // Without the limit each writes a whole file (a PNG that decodes).
    run_ok(&["render", "--size", "64", "-o", &png]);
    assert_eq!(load(Path::new(&png)).width, 64);
}

/// M8: a closed stdout (`| head`) ends the command quietly with status 0,
/// and files it writes are all written; a full stdout is an error.
#[test]
fn a_closed_stdout_is_quiet_and_a_full_one_an_error() {
    let closed = |args: &[&str], stdin: &str| {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let mut child = bin()
            .args(args)
            .stdin(Stdio::piped())
            .stdout(writer)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(stdin.as_bytes())
            // A command that does not read stdin may be gone already.
            .ok();
        child.wait_with_output().unwrap()
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fll");
    let out = out.to_str().unwrap();
    let tables = dir.path().join("tables");
    let tables = tables.to_str().unwrap();
    run_ok(&["rules", "init", tables]);
    for args in [
        vec!["demo"],
        vec!["fmcv", "--anger", "0.5"],
        vec!["fmcv", "--anger", "0.5", "--json"],
        vec!["fmcv", "--jsonl"],
        vec!["rules", "export", "--format", "fcl", "--out", out],
        vec!["rules", "export", "--format", "fll", "--out", out],
        vec!["rules", "check", tables],
    ] {
        let o = closed(&args, "{\"anger\": 0.5}\n");
        no_panic(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
    let fll = std::fs::read_dir(out)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().unwrap() == "fll")
        .count();
    assert_eq!(fll, 21);
    for args in [vec!["fmcv", "--anger", "0.5"], vec!["fmcv", "--jsonl"]] {
        let o = bin()
            .args(&args)
            .stdin(Stdio::piped())
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .stderr(Stdio::piped())
            .spawn()
            .and_then(|mut c| {
                // A command that does not read stdin may be gone already.
                c.stdin
                    .take()
                    .unwrap()
                    .write_all(b"{\"anger\": 0.5}\n")
                    .ok();
                c.wait_with_output()
            })
            .unwrap();
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            stderr(&o).contains("cannot write to stdout: No space left on device"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

/// `rules init` refuses before writing anything when a file exists.
#[test]
fn rules_init_writes_nothing_when_a_file_exists() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("single-fear.table"), "mine\n").unwrap();
    let o = run(&["rules", "init", dir.path().to_str().unwrap()]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("single-fear.table"), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    run_ok(&["rules", "init", dir.path().to_str().unwrap(), "--force"]);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 22);
}

/// M7, L1 and a BOM: a line that is not UTF-8 or longer than 1 MiB is a
/// bad line like any other, and the stream goes on; a BOM before line 1
/// is skipped.
#[test]
fn jsonl_reports_bad_bytes_and_huge_lines_and_goes_on() {
    let mut input = b"\xef\xbb\xbf{\"anger\": 0.5}\n{\"fear\": 0.\xff}\n{\"anger\": 0.5".to_vec();
    input.extend(std::iter::repeat_n(b' ', 2 << 20));
    input.extend(b"}\n{\"fear\": 0.5}\n[1]\n{\"anger\": null}");
    let o = run_bytes(&["fmcv", "--jsonl"], input);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let lines: Vec<Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 6);
    assert_eq!(lines[0]["mode"], "single");
    assert_eq!(lines[1]["line"], 2);
    assert!(lines[1]["error"]
        .as_str()
        .unwrap()
        .contains("not UTF-8 (byte 12"));
    assert_eq!(lines[2]["line"], 3);
    assert!(lines[2]["error"]
        .as_str()
        .unwrap()
        .contains("longer than 1048576"));
    assert_eq!(lines[3]["emotions"], serde_json::json!(["fear"]));
    assert!(lines[4]["error"]
        .as_str()
        .unwrap()
        .contains("expected a JSON object"));
    assert_eq!(
        lines[5]["error"],
        "field `anger`: expected a number in [0, 1], found `null`"
    );
    assert!(
        stderr(&o).contains("4 of 6 line(s) failed"),
        "{}",
        stderr(&o)
    );
}

/// M4: fuzzylite's usual `default: nan` loads with a warning and is 0
/// where no rule fires: no NaN in the JSON, the same glb as `default: 0`.
#[test]
fn a_nan_default_is_a_warning_and_zero_never_nan() {
    let dir = tempfile::tempdir().unwrap();
    let (zero, nan) = (dir.path().join("zero"), dir.path().join("nan"));
    for d in [&zero, &nan] {
        export_fll(d);
    }
    for entry in std::fs::read_dir(&nan).unwrap() {
        let p = entry.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains("default: 0.0\n"));
        std::fs::write(&p, text.replace("default: 0.0\n", "default: nan\n")).unwrap();
    }
    let (zero, nan) = (zero.to_str().unwrap(), nan.to_str().unwrap());
    let o = run_ok(&["rules", "check", nan]);
    assert!(
        stderr(&o).contains(
            "single-anger.fll: all 18 outputs have `default: nan`; where no rule fires they are 0"
        ),
        "{}",
        stderr(&o)
    );
    let tl = example("timeline.toml");
    let out = |rules: &str, name: &str| {
        let json = run_ok(&["fmcv", "--rules", rules, "--anger", "0.5", "--json"]);
        let v: Value = serde_json::from_slice(&json.stdout).unwrap();
        let glb = dir.path().join(name);
        run_ok(&[
            "export",
            "--format",
            "glb",
            "--rules",
            rules,
            "--timeline",
            &tl,
            "-o",
            glb.to_str().unwrap(),
        ]);
        (v, std::fs::read(glb).unwrap())
    };
    let (a, glb_a) = out(zero, "zero.glb");
    let (b, glb_b) = out(nan, "nan.glb");
    assert_eq!(a, b);
    assert!(glb_a == glb_b, "the glb differs with default: nan");
}

/// `rules export --format fll --out dir`.
pub(crate) fn export_fll(dir: &Path) {
    let out = dir.to_str().unwrap();
    run_ok(&["rules", "export", "--format", "fll", "--out", out]);
}

/// The FLL export of the embedded rules in a temporary directory, with
/// `edit` applied to `single-anger.fll`.
pub(crate) fn fll_dir_with(edit: impl Fn(&str) -> String) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    export_fll(dir.path());
    let p = dir.path().join("single-anger.fll");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, edit(&text)).unwrap();
    dir
}

/// `rules check` of `dir`: fails (status 1, no crash) and prints `want`.
pub(crate) fn check_fails_with(dir: &Path, want: &str) -> String {
    let o = run(&["rules", "check", dir.to_str().unwrap()]);
    no_panic(&o);
    assert!(o.status.code() == Some(1), "{want}: status {:?}", o.status);
    let out = stdout(&o);
    assert!(
        out.contains(want),
        "{want}: {}",
        &out[..out.len().min(2000)]
    );
    out
}

/// M5: a rule of 20,000 nested parentheses or 100,000 propositions is an
/// error at its line and column, not a stack overflow.
#[test]
fn deep_rules_are_errors_not_stack_overflows() {
    let first_antecedent = |text: &str| -> (usize, usize, String) {
        let start = text.find("rule: if ").unwrap() + "rule: if ".len();
        let end = start + text[start..].find(" then").unwrap();
        (start, end, text[start..end].to_string())
    };
    let nested = fll_dir_with(|t| {
        let (s, e, a) = first_antecedent(t);
        format!(
            "{}{}{a}{}{}",
            &t[..s],
            "(".repeat(20_000),
            ")".repeat(20_000),
            &t[e..]
        )
    });
    check_fails_with(
        nested.path(),
        "more than 64 levels of parentheses in one rule",
    );
    let chain = fll_dir_with(|t| {
        let (s, e, a) = first_antecedent(t);
        format!("{}{}{}", &t[..s], vec![a; 100_000].join(" and "), &t[e..])
    });
    check_fails_with(chain.path(), "more than 1024 propositions in one rule");
}

/// L2: resolutions beyond 10^6 are refused, on the command line and in FLL.
#[test]
fn huge_resolutions_are_refused() {
    let o = run(&["fmcv", "--anger", "0.5", "--defuzz", "sampled:4294967295"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("up to 1000000"), "{}", stderr(&o));
    let dir = fll_dir_with(|t| {
        t.replacen(
            "defuzzifier: Centroid 1000",
            "defuzzifier: Centroid 4294967295",
            1,
        )
    });
    check_fails_with(
        dir.path(),
        "expected a resolution, an integer from 1 to 1000000, found `4294967295`",
    );
}

/// L3 and L4: problems are capped per file, universes at 64 terms, and a
/// file that never ends is refused at 16 MiB.
#[test]
fn rule_problems_and_files_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run_ok(&["rules", "init", d.to_str().unwrap()]);
    let sets_with = |terms: usize| {
        let mut sets = String::from("intensity 0 1\n");
        for k in 0..terms {
            sets.push_str(&format!("  t{k} Triangle 0 0.5 1\n"));
        }
        sets.push_str("contraction 0 1\n  none Triangle -0.1 0 0.1\n");
        std::fs::write(d.join("sets.txt"), sets).unwrap();
    };
    // 5,000 intensity terms: 64 kept, the rest one problem each, capped.
    sets_with(5000);
    let out = check_fails_with(d, "more than 64 terms in universe `intensity`");
    assert!(
        out.contains("... and 4886 more problem(s) in this file; only the first 50 are shown"),
        "{out}"
    );
    assert!(out.lines().count() < 60, "{} lines", out.lines().count());
    // 64 terms: every table misses thousands of rows, 50 shown per file.
    sets_with(64);
    let out = check_fails_with(d, "more problem(s) in this file");
    assert!(
        out.lines().count() <= 21 * 51,
        "{} lines",
        out.lines().count()
    );
    // A table that is an endless device.
    run_ok(&["rules", "init", "--force", d.to_str().unwrap()]);
    let table = d.join("single-fear.table");
    std::fs::remove_file(&table).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &table).unwrap();
    check_fails_with(d, "single-fear.table: larger than 16 MiB");
}

/// Smaller items: a negative number is a bad value of its flag (not an
/// unknown argument `-0`), and an output in a missing directory names the
/// target and the directory, not a temporary file.
#[test]
fn negative_numbers_and_missing_directories_get_clear_errors() {
    for (args, want) in [
        (
            vec!["fmcv", "--threshold", "-0.1"],
            "invalid value '-0.1' for '--threshold <THRESHOLD>': expected a number in [0, 1)",
        ),
        (
            vec!["fmcv", "--seed", "-1"],
            "invalid value '-1' for '--seed <SEED>': expected a whole number from 0",
        ),
        (
            vec!["render", "--size", "-5"],
            "invalid value '-5' for '--size <SIZE>': expected a pixel size from 16 to 4096",
        ),
        (
            vec!["animate", "x.toml", "--fps", "-1", "-o", "x.gif"],
            "invalid value '-1' for '--fps <FPS>'",
        ),
        (
            vec!["render", "-o", "/nonexistent-dir/x.png"],
            "cannot write /nonexistent-dir/x.png: the directory /nonexistent-dir does not exist",
        ),
    ] {
        let o = run(&args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains(".tmp"), "{}", stderr(&o));
    }
}

/// `serve --token` takes what `study serve --admin-token` takes: an empty
/// or short token would let `?token=` open every API and WebSocket call.
#[test]
fn serve_refuses_an_empty_or_short_token() {
    for bad in ["", "a", "short77", "has space!"] {
        let o = run(&["serve", "--port", "0", "--token", bad]);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "--token {bad:?}");
        assert!(
            stderr(&o).contains("--token <TOKEN>")
                && stderr(&o).contains("at least 8 printable ASCII characters"),
            "--token {bad:?}: {}",
            stderr(&o)
        );
    }
}

/// A full or closed standard error stops no command and panics none: the
/// messages are dropped, the exit status still says what happened, and
/// `stream --jsonl` (whose reader thread reports bad lines) still ends.
#[test]
fn a_full_or_closed_stderr_panics_nothing() {
    let bin = env!("CARGO_BIN_EXE_fuzzyface");
    let heater = super::workspace().join("examples/heater.fll");
    let cases = [
        format!("printf '{{\"x\":1}}\\n' | timeout 60 {bin} stream --osc 127.0.0.1:29541 --jsonl"),
        format!("printf '{{\"x\":1}}\\n' | timeout 60 {bin} fmcv --jsonl"),
        format!(
            "printf 'x\\n' | timeout 60 {bin} fll eval {}",
            heater.display()
        ),
        format!("timeout 60 {bin} render --anger 0.5 -o /nonexistent/x.png"),
        format!("timeout 60 {bin} render --nope"),
    ];
    for case in &cases {
        for redirect in ["2>/dev/full", "2>&-"] {
            let o = Command::new("bash")
                .arg("-c")
                .arg(format!("{case} {redirect}"))
                .output()
                .expect("run bash");
            let code = o.status.code();
            assert!(
                matches!(code, Some(1) | Some(2)),
                "`{case} {redirect}`: status {code:?} (124 is a hang, 101 a panic, 134 an abort)"
            );
        }
    }
}

/// An avatar whose top-level `animations`, `bufferViews` or `accessors` is
/// not an array is refused, naming the file and the member (it panicked).
#[test]
fn an_avatar_with_a_non_array_member_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (mut json, _, rest) = super::readers::avatar_parts(dir.path());
    let timeline = super::workspace().join("examples/timeline.toml");
    for (key, value, kind) in [
        ("animations", serde_json::json!({}), "an object"),
        ("bufferViews", serde_json::json!(5), "a number"),
        ("accessors", serde_json::json!("x"), "a string"),
    ] {
        let saved = json[key].clone();
        json[key] = value;
        let glb = super::readers::glb_of(&json, &rest, None);
        json[key] = saved;
        let bad = dir.path().join(format!("bad-{key}.glb"));
        std::fs::write(&bad, &glb).unwrap();
        let out = dir.path().join(format!("out-{key}.glb"));
        let o = super::readers::export_to(&bad, &timeline, &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{key}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(&format!("bad-{key}.glb"))
                && e.contains(&format!("the top-level `{key}` is {kind}, not an array")),
            "{key}: {e}"
        );
        assert!(!out.exists(), "{key}: an output was written");
    }
}
