//! Every file reader against hostile files (issue 27, round two): formulas
//! too long to evaluate, quadratic terms, unbounded reads, and input that
//! was silently accepted. The manual's robustness page lists them.

use super::hardening::{check_fails_with, fll_dir_with};
use super::{no_panic, run_stdin, stderr};

fn corpus(name: &str) -> String {
    format!("{}/tests/fuzz-corpus/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Item 3: a `Function` of 60,000 terms overflowed the stack (exit 134)
/// in `fll eval`, `rules check` and everything that loads rules; it is
/// an error at its line and column, and 2,048 terms still evaluate.
#[test]
fn a_long_function_chain_is_an_error_not_a_stack_overflow() {
    let o = run_stdin(
        &["fll", "eval", &corpus("fll-long-function.fll")],
        "a\n0.5\n",
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("fll-long-function.fll:17:8215: formula has more than 4096"),
        "{}",
        &err[..err.len().min(500)]
    );
    let chain = |n: usize| vec!["x"; n].join(" + ");
    let dir = fll_dir_with(|t| {
        t.replacen(
            "  term: vl Triangle",
            &format!(
                "  term: long Function {}\n  term: vl Triangle",
                chain(60_000)
            ),
            1,
        )
    });
    check_fails_with(dir.path(), "formula has more than 4096");
    let engine = std::fs::read_to_string(corpus("fll-long-function.fll"))
        .unwrap()
        .replace(&chain(60_000), &chain(2048));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("e.fll");
    std::fs::write(&path, engine).unwrap();
    let o = run_stdin(&["fll", "eval", path.to_str().unwrap()], "a\n0.5\n");
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Item 20: an agent writing one line at a time gets each answer before
/// it writes the next (both commands held every answer until the input
/// ended).
#[test]
fn pipes_answer_each_line_as_it_comes() {
    use std::io::{BufRead, BufReader, Write};
    let dir = tempfile::tempdir().unwrap();
    super::run_ok(&["examples", "--out", dir.path().to_str().unwrap()]);
    let heater = dir.path().join("heater.fll");
    let cases: [(Vec<&str>, &str); 3] = [
        (vec!["fmcv", "--jsonl"], "{\"happiness\": 0.8}\n"),
        (
            vec!["fmcv", "--jsonl", "--output", "arkit"],
            "{\"anger\": 0.5}\n",
        ),
        (
            vec!["fll", "eval", heater.to_str().unwrap()],
            "{\"temp\": 12}\n",
        ),
    ];
    for (args, line) in cases {
        let mut child = super::bin()
            .args(&args)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for l in BufReader::new(stdout).lines() {
                if tx.send(l.unwrap()).is_err() {
                    break;
                }
            }
        });
        for k in 0..3 {
            stdin.write_all(line.as_bytes()).unwrap();
            stdin.flush().unwrap();
            let answer = rx.recv_timeout(std::time::Duration::from_secs(10));
            assert!(
                answer.is_ok(),
                "{args:?}: no answer to line {} while the input stays open",
                k + 1
            );
            assert!(answer.unwrap().starts_with('{'), "{args:?}");
        }
        drop(stdin);
        assert!(child.wait().unwrap().success(), "{args:?}");
    }
}

/// Items 13 and 16 for `fll eval`: a 2 MiB line is reported and skipped
/// (a 1 GB one came out as `inf`), a header naming a variable twice is an
/// error at the second (it dropped a column), and the rows after both are
/// evaluated.
#[test]
fn fll_eval_skips_huge_lines_and_refuses_a_repeated_header_name() {
    let dir = tempfile::tempdir().unwrap();
    super::run_ok(&["examples", "--out", dir.path().to_str().unwrap()]);
    let heater = dir.path().join("heater.fll");
    let huge = "1".repeat(2 << 20);
    let o = run_stdin(
        &["fll", "eval", heater.to_str().unwrap()],
        &format!("{huge}\n12\n"),
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("stdin:1: the line is 2097152 bytes, longer than 1048576"),
        "{err}"
    );
    let out = super::stdout(&o);
    assert_eq!(out.lines().count(), 2, "{out}");
    assert!(!out.contains("inf"), "{out}");
    let o = run_stdin(
        &["fll", "eval", heater.to_str().unwrap()],
        "temp temp\ntemp\n12\n",
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("stdin:1:6: `temp` is named twice in the header"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        super::stdout(&o).lines().count(),
        2,
        "{}",
        super::stdout(&o)
    );
}

/// Items 11 and 16: a `Discrete` of 100,000 points took 15 s to compile
/// (quadratic) and `Discrete 0 1 0.5` was taken silently as one point of
/// height 0.5; both are errors at the term, and 4,096 points load.
#[test]
fn discrete_terms_need_two_points_and_at_most_4096() {
    let engine = |points: &str| {
        format!(
            "Engine: d\nInputVariable: a\n  range: 0 1\n  term: t Discrete {points}\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: s Triangle 0 0.5 1\nRuleBlock: r\n  implication: Minimum\n  rule: if a is t then y is s\n"
        )
    };
    let dir = tempfile::tempdir().unwrap();
    let eval = |points: &str| {
        let path = dir.path().join("d.fll");
        std::fs::write(&path, engine(points)).unwrap();
        let o = run_stdin(&["fll", "eval", path.to_str().unwrap()], "0.5\n");
        no_panic(&o);
        o
    };
    let o = eval("0 1 0.5");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("d.fll:4:11: Discrete takes `x y` pairs, at least 2, and an optional height; found 1 pair(s) (an odd last number is the height, here 0.5)"),
        "{}",
        stderr(&o)
    );
    let points = |n: usize| {
        (0..n)
            .map(|k| format!("{} {}", k as f64 / n as f64, (k % 7) as f64 / 7.0))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let o = eval(&points(100_000));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Discrete has 100000 points, more than the 4096"),
        "{}",
        stderr(&o)
    );
    let o = eval(&points(4096));
    assert!(o.status.success(), "{}", stderr(&o));
    let o = eval("0 0 1 1 0.5");
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The avatar maker's glb (scripts/oracle/make_avatar.py) as its JSON and
/// the bytes after the JSON chunk.
pub(crate) fn avatar_parts(dir: &std::path::Path) -> (serde_json::Value, Vec<u8>, Vec<u8>) {
    let avatar = dir.join("avatar.glb");
    let o = std::process::Command::new(super::python())
        .arg(super::workspace().join("scripts/oracle/make_avatar.py"))
        .arg(&avatar)
        .output()
        .expect("run the avatar maker");
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&avatar).unwrap();
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let json = serde_json::from_slice(&bytes[20..20 + len]).unwrap();
    (json, bytes[..12].to_vec(), bytes[20 + len..].to_vec())
}

/// A glb of `json` and `rest` (the bytes after the JSON chunk), its
/// header's length right unless `total` says otherwise.
pub(crate) fn glb_of(json: &serde_json::Value, rest: &[u8], total: Option<u32>) -> Vec<u8> {
    let mut text = serde_json::to_vec(json).unwrap();
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let mut glb = b"glTF\x02\0\0\0\0\0\0\0".to_vec();
    glb.extend_from_slice(&(text.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&text);
    glb.extend_from_slice(rest);
    let n = total.unwrap_or(glb.len() as u32);
    glb[8..12].copy_from_slice(&n.to_le_bytes());
    glb
}

/// `export --avatar AVATAR --timeline TIMELINE -o OUT EXTRA...`.
pub(crate) fn export_to(
    avatar: &std::path::Path,
    timeline: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) -> std::process::Output {
    let mut args = vec![
        "export",
        "--format",
        "glb",
        "--avatar",
        avatar.to_str().unwrap(),
        "--timeline",
        timeline.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = super::run(&args);
    no_panic(&o);
    o
}

/// `export --avatar FILE` of the example timeline: its output.
fn export_avatar(
    avatar: &std::path::Path,
    extra: &[&str],
) -> (std::process::Output, std::path::PathBuf) {
    let out = avatar.with_extension("out.glb");
    let timeline = super::workspace().join("examples/timeline.toml");
    (export_to(avatar, &timeline, &out, extra), out)
}

/// Items 9 and 13: a damaged binary chunk (cut inside its header, tagged
/// `BIN!`, of length 0, or shorter than buffer 0), `"buffers": [5]`, a
/// device as the avatar or the names, and a `.gltf` buffer that is a
/// symbolic link each exited 0 with corrupt or foreign output; each is now
/// refused with the file and the chunk or member named, and nothing is
/// written.
#[test]
fn damaged_avatars_are_refused_with_the_part_named() {
    let dir = tempfile::tempdir().unwrap();
    let (json, _, rest) = avatar_parts(dir.path());
    let chunk_len = u32::from_le_bytes(rest[..4].try_into().unwrap()) as usize;
    let mut mistagged = rest.clone();
    mistagged[4..8].copy_from_slice(b"BIN!");
    let mut empty = rest[..8].to_vec();
    empty[..4].copy_from_slice(&0u32.to_le_bytes());
    let mut short = rest.clone();
    short[..4].copy_from_slice(&((chunk_len - 8) as u32).to_le_bytes());
    short.truncate(8 + chunk_len - 8);
    let mut five = json.clone();
    five["buffers"] = serde_json::json!([5]);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "cut",
            glb_of(&json, &rest[..4], None),
            "the file ends inside the binary chunk's header (4 of its 8 bytes)",
        ),
        (
            "tag",
            glb_of(&json, &mistagged, None),
            "the second chunk is tagged `BIN!`, not `BIN\\0`",
        ),
        (
            "empty",
            glb_of(&json, &empty, None),
            "but the binary chunk has 0 bytes",
        ),
        (
            "short",
            glb_of(&json, &short, None),
            "but the binary chunk has",
        ),
        (
            "total",
            glb_of(&json, &rest, Some(12)),
            "the header gives the file 12 bytes",
        ),
        (
            "five",
            glb_of(&five, &rest, None),
            "`buffers[0]` is a number, not an object",
        ),
    ];
    for (name, bytes, want) in cases {
        let path = dir.path().join(format!("{name}.glb"));
        std::fs::write(&path, bytes).unwrap();
        let (o, out) = export_avatar(&path, &[]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(&format!("{name}.glb")) && e.contains(want),
            "{name}: {e}"
        );
        assert!(!out.exists(), "{name}: an output was written");
    }
    let (o, _) = export_avatar(std::path::Path::new("/dev/zero"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/dev/zero is a device, not a file"),
        "{}",
        stderr(&o)
    );
    let good = dir.path().join("good.glb");
    std::fs::write(&good, glb_of(&json, &rest, None)).unwrap();
    let (o, _) = export_avatar(&good, &["--names", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/dev/zero is a device"),
        "{}",
        stderr(&o)
    );
    let (o, out) = export_avatar(&good, &[]);
    assert!(o.status.success() && out.exists(), "{}", stderr(&o));
    // A .gltf whose buffer file is a link to another file.
    let mut gltf = json.clone();
    gltf["buffers"][0]["uri"] = serde_json::json!("linked.bin");
    std::fs::write(dir.path().join("target.bin"), &rest[8..8 + chunk_len]).unwrap();
    std::os::unix::fs::symlink(dir.path().join("target.bin"), dir.path().join("linked.bin"))
        .unwrap();
    let path = dir.path().join("linked.gltf");
    std::fs::write(&path, serde_json::to_vec(&gltf).unwrap()).unwrap();
    let out = dir.path().join("linked.out.gltf");
    let timeline = super::workspace().join("examples/timeline.toml");
    let o = export_to(&path, &timeline, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a symbolic link"), "{}", stderr(&o));
}

/// Item 10: the weights of an animation are bounded (100,000 targets over
/// an hour tried 3.3 GB at once): 400 ARKit-named targets over 90,000
/// frames is refused with the counts, before anything is allocated.
#[test]
fn an_avatar_animation_too_large_to_hold_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (mut json, _, rest) = avatar_parts(dir.path());
    let mesh = json["meshes"][0].clone();
    let mut many = mesh.clone();
    let target = mesh["primitives"][0]["targets"][0].clone();
    many["primitives"][0]["targets"] = serde_json::Value::Array(vec![target; 400]);
    many["extras"]["targetNames"] =
        serde_json::Value::Array(vec![serde_json::json!("jawOpen"); 400]);
    json["meshes"][0] = many;
    let path = dir.path().join("many.glb");
    std::fs::write(&path, glb_of(&json, &rest, None)).unwrap();
    let timeline = dir.path().join("hour.toml");
    std::fs::write(
        &timeline,
        "duration = 3599.96\n[[key]]\ntime = 0\nhappiness = 0.5\n",
    )
    .unwrap();
    let out = dir.path().join("many.out.glb");
    let o = export_to(&path, &timeline, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("would hold 36000000 weights (90000 frames"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}
