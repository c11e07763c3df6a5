//! Animation.

use super::{
    json, load, no_panic, run, run_ok, run_stdin, stderr, stdout, workspace, Path, PathBuf, Value,
};

pub(crate) fn example(name: &str) -> String {
    workspace()
        .join("examples")
        .join(name)
        .display()
        .to_string()
}

/// One JSON value per line of a file.
pub(crate) fn read_jsonl(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

pub(crate) fn short_timeline(dir: &Path) -> PathBuf {
    let p = dir.join("short.toml");
    std::fs::write(
        &p,
        "[[key]]\ntime = 0.0\nsurprise = 0.0\n[[key]]\ntime = 1.0\nsurprise = 1.0\n",
    )
    .unwrap();
    p
}

#[test]
pub(crate) fn animate_writes_a_gif_with_the_right_frames_and_delays() {
    let dir = tempfile::tempdir().unwrap();
    let tl = short_timeline(dir.path());
    let out = dir.path().join("a.gif");
    let track = dir.path().join("track.jsonl");
    let o = run_ok(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "20",
        "--size",
        "64",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    // Not a terminal: no progress bar on stderr.
    assert_eq!(stderr(&o), "");
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(&out).unwrap()).unwrap();
    assert_eq!((dec.width(), dec.height()), (64, 64));
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame().unwrap() {
        assert_eq!(f.delay, 5, "1/20 s in hundredths");
        frames.push(f.buffer.to_vec());
    }
    assert_eq!(frames.len(), 21, "0 to 1 s at 20 fps, both ends");
    assert_ne!(frames[0], frames[20], "the face changes");
    let lines = read_jsonl(&track);
    assert_eq!(lines.len(), 21);
    assert_eq!(lines[10]["time"], 0.5);
    assert_eq!(lines[10]["felt"]["surprise"], 0.5);
    assert_eq!(lines[10]["displayed"]["surprise"], 0.5);
    assert_eq!(lines[20]["mode"], "single");
    assert_eq!(lines[20]["fmcv"].as_object().unwrap().len(), 18);
}

#[test]
pub(crate) fn animate_writes_an_apng_and_a_png_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let tl = short_timeline(dir.path());
    let apng = dir.path().join("a.png");
    run_ok(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "10",
        "--size",
        "48",
        "-o",
        apng.to_str().unwrap(),
    ]);
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&apng).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let actl = reader.info().animation_control.expect("an APNG");
    assert_eq!(actl.num_frames, 11);
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let mut n = 0;
    while reader.next_frame(&mut buf).is_ok() {
        let fc = reader.info().frame_control.expect("frame control");
        assert_eq!((fc.delay_num, fc.delay_den), (1, 10));
        n += 1;
    }
    assert_eq!(n, 11);
    let seq = dir.path().join("seq");
    run_ok(&[
        "animate",
        tl.to_str().unwrap(),
        "--fps",
        "4",
        "--size",
        "32",
        "-o",
        &format!("{}/", seq.display()),
    ]);
    for k in 0..5 {
        assert!(seq.join(format!("frame-{k:05}.png")).is_file());
    }
    assert!(!seq.join("frame-00005.png").exists());
}

#[test]
pub(crate) fn animate_with_display_rules_and_speech() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.gif");
    let track = dir.path().join("t.jsonl");
    run_ok(&[
        "animate",
        &example("timeline.toml"),
        "--display-rules",
        &example("display-rules.toml"),
        "--visemes",
        &example("visemes.txt"),
        "--fps",
        "10",
        "--size",
        "32",
        "--supersample",
        "1",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let lines = read_jsonl(&track);
    assert_eq!(lines.len(), 101);
    // At 8 s the agent feels sadness above 0.5 and shows a smile instead.
    let l = &lines[80];
    assert!(l["felt"]["sadness"].as_f64().unwrap() > 0.6, "{l}");
    assert_eq!(l["displayed"]["sadness"], 0.0);
    assert_eq!(l["displayed"]["happiness"], 0.4);
    // Felt anger 0.7 at 8 s is shown at half.
    let (fa, da) = (
        l["felt"]["anger"].as_f64().unwrap(),
        l["displayed"]["anger"].as_f64().unwrap(),
    );
    assert!((da - fa / 2.0).abs() < 1e-9);
    // Speech from 1 s to 2.95 s.
    assert_eq!(lines[5]["speech"], 0.0);
    assert_eq!(lines[20]["speech"], 1.0);
}

#[test]
pub(crate) fn animate_errors_name_the_file_line_and_flag() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[[key]]\ntime = 1.0\n[[key]]\ntime = 0.5\n").unwrap();
    let out = dir.path().join("x.gif");
    let out = out.to_str().unwrap();
    let o = run(&["animate", bad.to_str().unwrap(), "-o", out]);
    no_panic(&o);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("bad.toml:4:8: key[1].time: time goes backwards"),
        "{}",
        stderr(&o)
    );
    let long = dir.path().join("long.toml");
    std::fs::write(&long, "duration = 100000.0\n[[key]]\ntime = 0.0\n").unwrap();
    let o = run(&["animate", long.to_str().unwrap(), "-o", out]);
    no_panic(&o);
    assert!(
        stderr(&o).contains("2500001 frames, more than 90000"),
        "{}",
        stderr(&o)
    );
    let tl = example("timeline.toml");
    let badv = dir.path().join("v.txt");
    std::fs::write(&badv, "0.0 sil\n0.1 zz\n").unwrap();
    for (args, want) in [
        (
            vec![tl.as_str(), "-o", "x.mp4"],
            "expected an animated .gif",
        ),
        (vec![tl.as_str(), "--fps", "0", "-o", out], "--fps"),
        (
            vec![tl.as_str(), "--visemes", badv.to_str().unwrap(), "-o", out],
            "--visemes: ",
        ),
        (
            vec!["/nonexistent/t.toml", "-o", out],
            "/nonexistent/t.toml",
        ),
        (
            vec![
                tl.as_str(),
                "--display-rules",
                "/nonexistent/r.toml",
                "-o",
                out,
            ],
            "--display-rules: /nonexistent/r.toml",
        ),
    ] {
        let mut a = vec!["animate"];
        a.extend(args.iter());
        let o = run(&a);
        no_panic(&o);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
    let e = stderr(&run(&[
        "animate",
        &tl,
        "--visemes",
        badv.to_str().unwrap(),
        "-o",
        out,
    ]));
    assert!(e.contains("v.txt:2:5: unknown viseme `zz`"), "{e}");
}

#[test]
pub(crate) fn fmcv_json_shows_felt_and_displayed_with_display_rules() {
    let v = json(&[
        "fmcv",
        "--sadness",
        "0.8",
        "--display-rules",
        &example("display-rules.toml"),
        "--json",
    ]);
    assert_eq!(v["felt"]["sadness"], 0.8);
    assert_eq!(v["displayed"]["sadness"], 0.0);
    assert_eq!(v["displayed"]["happiness"], 0.4);
    assert_eq!(v["emotions"], serde_json::json!(["happiness"]));
    assert!(v["fmcv"]["zygomatic_major"].as_f64().unwrap() > 0.3);
    // Without rules there is no felt/displayed pair.
    let plain = json(&["fmcv", "--sadness", "0.8", "--json"]);
    assert!(plain.get("felt").is_none());
    // The stream applies them too.
    let o = run_stdin(
        &[
            "fmcv",
            "--jsonl",
            "--display-rules",
            &example("display-rules.toml"),
        ],
        "{\"anger\":0.6}\n",
    );
    let line: Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(line["displayed"]["anger"], 0.3);
    // And render accepts them.
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let b = dir.path().join("b.png");
    for (p, rules) in [(&a, true), (&b, false)] {
        let mut args = vec![
            "render",
            "--sadness",
            "0.8",
            "--size",
            "64",
            "-o",
            p.to_str().unwrap(),
        ];
        let r = example("display-rules.toml");
        if rules {
            args.extend(["--display-rules", &r]);
            run_ok(&args);
        } else {
            run_ok(&args);
        }
    }
    assert_ne!(load(&a).rgba, load(&b).rgba);
}

/// `fuzzyface examples` writes the files the help texts point at, the same
/// as the repository's `examples/`, and refuses to overwrite them.
#[test]
pub(crate) fn examples_writes_the_example_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ex");
    let out_s = out.to_str().unwrap();
    run_ok(&["examples", "--out", out_s]);
    for name in [
        "timeline.toml",
        "display-rules.toml",
        "visemes.txt",
        "heater.fll",
    ] {
        let want = std::fs::read(example(name)).unwrap();
        assert_eq!(std::fs::read(out.join(name)).unwrap(), want, "{name}");
    }
    let o = run(&["examples", "--out", out_s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    // The written timeline animates.
    let gif = dir.path().join("t.gif");
    run_ok(&[
        "animate",
        out.join("timeline.toml").to_str().unwrap(),
        "--fps",
        "2",
        "--size",
        "32",
        "--visemes",
        out.join("visemes.txt").to_str().unwrap(),
        "--display-rules",
        out.join("display-rules.toml").to_str().unwrap(),
        "-o",
        gif.to_str().unwrap(),
    ]);
}

/// `animate --say` reads text into visemes: the mouth moves where it
/// speaks; bad text, --say-at alone and --say with --visemes are errors
/// that name the flag.
#[test]
pub(crate) fn animate_says_text() {
    let dir = tempfile::tempdir().unwrap();
    let track = dir.path().join("t.jsonl");
    let gif = dir.path().join("t.gif");
    let timeline = example("timeline.toml");
    let base = |extra: &[&str]| {
        let mut a = vec![
            "animate",
            timeline.as_str(),
            "--fps",
            "10",
            "--size",
            "16",
            "-o",
            gif.to_str().unwrap(),
        ];
        a.extend_from_slice(extra);
        run(&a)
    };
    let o = base(&[
        "--say",
        "Open wide: aah!",
        "--say-at",
        "6",
        "--fmcv-out",
        track.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let frames = read_jsonl(&track);
    let speaking = |f: &Value| f["speech"].as_f64().unwrap() > 0.0;
    let first = frames.iter().position(speaking).unwrap();
    assert!((5.8..=6.0).contains(&frames[first]["time"].as_f64().unwrap()));
    let jaw = frames
        .iter()
        .filter(|f| speaking(f))
        .map(|f| f["fmcv"]["jaw"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(jaw > 0.4, "the jaw opens to {jaw} on `aah`");
    for (extra, message) in [
        (
            &["--say", "123"][..],
            "--say/--say-at: `123` has no letters to say",
        ),
        (&["--say-at", "1"][..], "--say"),
        (
            &["--say", "hi", "--visemes", "v.txt"][..],
            "cannot be used with",
        ),
    ] {
        let o = base(extra);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(stderr(&o).contains(message), "{extra:?}: {}", stderr(&o));
    }
}
