//! What a run leaves behind (issue 27, items 15 and 17): stale frames of
//! a longer run, temporaries of an interrupted one, the lock and database
//! files of a server that did not start.

use super::study::small_study;
use super::{no_panic, run, run_ok, stderr};

/// Touches `path` back two hours (an interrupted run long ago).
fn age(path: &std::path::Path) {
    let o = std::process::Command::new("touch")
        .args(["-d", "2 hours ago"])
        .arg(path)
        .output()
        .unwrap();
    assert!(o.status.success());
}

#[test]
fn a_rerun_leaves_only_its_own_frames_and_no_stale_temporaries() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let timeline = dir.path().join("t.toml");
    let animate = |duration: &str| {
        std::fs::write(
            &timeline,
            format!("duration = {duration}\n[[key]]\ntime = 0\nhappiness = 0.8\n"),
        )
        .unwrap();
        run_ok(&[
            "animate",
            timeline.to_str().unwrap(),
            "--fps",
            "10",
            "--size",
            "16",
            "--supersample",
            "1",
            "-o",
            &format!("{}/", frames.display()),
        ]);
    };
    animate("4");
    let stale = frames.join(".frame-00003.png.a1B2c3.tmp");
    std::fs::write(&stale, b"half a frame").unwrap();
    age(&stale);
    let fresh = frames.join(".frame-00003.png.z9Y8x7.tmp");
    std::fs::write(&fresh, b"another run, writing now").unwrap();
    let unrelated = frames.join("notes.txt");
    std::fs::write(&unrelated, b"mine").unwrap();
    animate("1");
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let pngs = names.iter().filter(|n| n.ends_with(".png")).count();
    assert_eq!(pngs, 11, "{names:?}");
    assert!(
        !stale.exists() && fresh.exists() && unrelated.exists(),
        "{names:?}"
    );
    // A single file's stale temporary goes when the file is written again.
    let out = dir.path().join("face.png");
    let tmp = dir.path().join(".face.png.Q1w2E3.tmp");
    std::fs::write(&tmp, b"x").unwrap();
    age(&tmp);
    run_ok(&[
        "render",
        "--size",
        "16",
        "--supersample",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!tmp.exists() && out.exists());
}

#[test]
fn an_output_directory_that_is_a_file_is_named_as_such() {
    let o = run(&["figures", "--out", "/dev/full"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--out /dev/full: exists and is not a directory"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_study_server_that_does_not_start_leaves_no_files() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_study(dir.path(), 1, "");
    let db_dir = dir.path().join("answers");
    std::fs::create_dir(&db_dir).unwrap();
    let o = run(&[
        "study",
        "serve",
        study.to_str().unwrap(),
        "--db",
        db_dir.to_str().unwrap(),
        "--port",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("a directory; give a file name such as"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("answers.lock").exists());
    let garbage = dir.path().join("garbage.sqlite");
    std::fs::write(&garbage, vec![7u8; 4096]).unwrap();
    let o = run(&[
        "study",
        "serve",
        study.to_str().unwrap(),
        "--db",
        garbage.to_str().unwrap(),
        "--port",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("garbage.sqlite"), "{}", stderr(&o));
    assert!(!dir.path().join("garbage.sqlite.lock").exists());
    assert!(garbage.exists(), "the file that was there stays");
    let size = dir.path().join("big.toml");
    std::fs::write(
        &size,
        std::fs::read_to_string(&study)
            .unwrap()
            .replacen("options", "size = 4096\noptions", 1),
    )
    .unwrap();
    let o = run(&[
        "study",
        "serve",
        size.to_str().unwrap(),
        "--db",
        dir.path().join("b.sqlite").to_str().unwrap(),
        "--port",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .contains("big.toml:2:8: size: expected a pixel size from 16 to 1365, found 4096"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("b.sqlite").exists() && !dir.path().join("b.sqlite.lock").exists());
}

/// Item 21: the built face is kept in `$FUZZYFACE_CACHE` (one file, this
/// build's); a render from it is byte-identical to one that builds the
/// face, and a damaged or foreign cache file is rebuilt, never trusted.
#[test]
fn the_cached_face_draws_the_same_face_and_a_damaged_one_is_rebuilt() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    // Where the face would go without FUZZYFACE_CACHE.
    let xdg = dir.path().join("xdg");
    let render = |cache_var: &str, out: &str| {
        let path = dir.path().join(out);
        let o = super::bin()
            .env("FUZZYFACE_CACHE", cache_var)
            .env("XDG_CACHE_HOME", &xdg)
            .current_dir(dir.path())
            .args([
                "render",
                "--size",
                "48",
                "--supersample",
                "1",
                "--anger",
                "0.7",
                "-o",
            ])
            .arg(&path)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(path).unwrap()
    };
    let built = render("off", "built.png");
    let written = [&xdg, &cache, &dir.path().join("off")];
    assert!(
        written.iter().all(|p| !p.exists()),
        "FUZZYFACE_CACHE=off wrote a cache"
    );
    let first = render(cache.to_str().unwrap(), "first.png");
    let files: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let kept = files[0].clone();
    assert!(kept
        .file_name()
        .unwrap()
        .to_string_lossy()
        .starts_with("face-"));
    let second = render(cache.to_str().unwrap(), "second.png");
    assert!(
        built == first && first == second,
        "the cached face draws another picture"
    );
    // Damaged: cut in half; and a foreign build's file beside it.
    let bytes = std::fs::read(&kept).unwrap();
    std::fs::write(&kept, &bytes[..bytes.len() / 2]).unwrap();
    let foreign = cache.join("face-0000000000000000.bin");
    std::fs::write(&foreign, b"another build").unwrap();
    let third = render(cache.to_str().unwrap(), "third.png");
    assert!(third == built);
    assert_eq!(
        std::fs::read(&kept).unwrap(),
        bytes,
        "the damaged file was not rebuilt"
    );
    assert!(!foreign.exists(), "another build's face was kept");
}
