//! Render and figures.

use super::{bin, no_panic, run, run_ok, stderr, stdout, Path, Value, EMOTIONS};

pub(crate) fn load(path: &Path) -> render::Image {
    render::Image::load_png(path).unwrap_or_else(|e| panic!("{e}"))
}

/// Adaptive supersampling (all 3 x 3 samples only on edges between
/// surfaces) against the real thing: the face rendered at three times the
/// size with one sample per pixel, box-filtered down in linear light.
#[test]
pub(crate) fn adaptive_supersampling_matches_full_supersampling() {
    let dir = tempfile::tempdir().unwrap();
    let (big, small) = (dir.path().join("big.png"), dir.path().join("small.png"));
    for (path, size, ss) in [(&big, "1536", "1"), (&small, "512", "3")] {
        run_ok(&[
            "render",
            "--happiness",
            "0.9",
            "--size",
            size,
            "--supersample",
            ss,
            "-o",
            path.to_str().unwrap(),
        ]);
    }
    let (big, small) = (load(&big), load(&small));
    let lin = |c: u8| (c as f64 / 255.0).powf(2.2);
    let (mut sum, mut far) = (0.0, 0);
    for y in 0..512usize {
        for x in 0..512usize {
            for k in 0..3 {
                let mut acc = 0.0;
                for dy in 0..3 {
                    for dx in 0..3 {
                        acc += lin(big.pixel((3 * x + dx) as u32, (3 * y + dy) as u32)[k]);
                    }
                }
                let want = (acc / 9.0).powf(1.0 / 2.2) * 255.0;
                let d = (want - small.pixel(x as u32, y as u32)[k] as f64).abs();
                sum += d;
                far += (d > 16.0) as usize;
            }
        }
    }
    let mean = sum / (512.0 * 512.0 * 3.0);
    // Measured: mean 0.08 of 255, 54 channel values off by more than 16.
    assert!(mean < 0.3, "mean difference {mean}");
    assert!(far < 200, "{far} channel values off by more than 16");
}

#[test]
pub(crate) fn render_writes_a_png_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("face.png");
    let o = run_ok(&[
        "render",
        "--happiness",
        "0.8",
        "--size",
        "96",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(stdout(&o).trim(), out.display().to_string());
    let img = load(&out);
    assert_eq!((img.width, img.height), (96, 96));
    // A face in the middle, background in the corner.
    assert_ne!(img.pixel(48, 40), img.pixel(1, 1));
    // The three-quarter view and a transparent background differ.
    let side = dir.path().join("side.png");
    run_ok(&[
        "render",
        "--size",
        "96",
        "--view",
        "three-quarter",
        "--transparent",
        "-o",
        side.to_str().unwrap(),
    ]);
    let img = load(&side);
    assert_eq!(img.pixel(1, 1)[3], 0);
    assert_eq!(img.pixel(48, 40)[3], 255);
}

#[test]
pub(crate) fn render_with_muscles_differs_from_neutral_and_one_side_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    for (name, list) in [
        ("neutral.png", "m1=0"),
        ("smile.png", "zygomatic_major=1,m17=0.6"),
        ("half.png", "m1:left=1"),
    ] {
        let o = run(&["render", "--fmcv", list, "--size", "128", "-o", &path(name)]);
        no_panic(&o);
        assert!(o.status.success(), "{list}: {}", stderr(&o));
    }
    let n = load(Path::new(&path("neutral.png")));
    let s = load(Path::new(&path("smile.png")));
    let h = load(Path::new(&path("half.png")));
    assert_ne!(n.rgba, s.rgba);
    assert_ne!(n.rgba, h.rgba);
    assert_ne!(s.rgba, h.rgba);
}

#[test]
pub(crate) fn render_errors_name_the_flag_and_what_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    for (args, expect) in [
        (vec!["--fmcv", "m99=0.5"], "unknown muscle `m99`"),
        (
            vec!["--fmcv", "m1=0.5,m2=2"],
            "entry 2 (`m2=2`): 2 is out of range",
        ),
        (vec!["--fmcv", "m1"], "expected muscle=value"),
        (vec!["--fmcv", "m1:middle=1"], "unknown side `middle`"),
        (vec!["--fmcv", "jaw:left=1"], "the jaw has no sides"),
        (
            vec!["--fmcv", "m1=0.5", "--anger", "0.3"],
            "cannot be used with",
        ),
        (vec!["--size", "5"], "from 16 to 4096"),
        (vec!["--supersample", "9"], "1 (no anti-aliasing) to 4"),
        (vec!["--size", "4096", "--supersample", "2"], "--size/--supersample: size 4096 x supersample 2 = 8192 samples per side is more than 4096"),
        (vec!["--anger", "1.5"], "--anger"),
        (vec!["--view", "side"], "expected front or three-quarter"),
    ] {
        let mut a = vec!["render"];
        a.extend(args.iter());
        a.extend(["-o", out]);
        let o = run(&a);
        no_panic(&o);
        assert!(!o.status.success(), "{args:?} should fail");
        assert!(stderr(&o).contains(expect), "{args:?}: {}", stderr(&o));
    }
    let o = run(&["render", "--anger", "0.5", "-o", "face.jpg"]);
    assert!(stderr(&o).contains("must be a .png file"), "{}", stderr(&o));
    let o = run(&["render", "-o", "/nonexistent/dir/face.png"]);
    no_panic(&o);
    assert!(
        stderr(&o).contains("/nonexistent/dir/face.png"),
        "{}",
        stderr(&o)
    );
}

#[test]
pub(crate) fn figures_writes_every_image_sheet_and_manifest() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figs");
    let o = run_ok(&[
        "figures",
        "--out",
        out.to_str().unwrap(),
        "--size",
        "96",
        "--supersample",
        "1",
    ]);
    let mut expected: Vec<String> = std::iter::once("neutral")
        .chain(EMOTIONS)
        .map(|e| format!("fig5-{e}.png"))
        .collect();
    for x in ["0.2", "0.4", "0.6", "0.8", "1.0"] {
        expected.push(format!("fig6-surprise-{x}.png"));
    }
    expected.push("fig7-anger+disgust.png".into());
    expected.push("fig7-happiness+surprise.png".into());
    for m in expression::Muscle::ALL {
        expected.push(format!("muscle-{}.png", m.column()));
    }
    for f in expected.iter().chain(&[
        "fig5.png".to_string(),
        "fig6.png".into(),
        "fig7.png".into(),
        "muscles.png".into(),
        "figures.json".into(),
    ]) {
        assert!(out.join(f).is_file(), "missing {f}");
        assert!(stdout(&o).contains(f.as_str()), "not printed: {f}");
    }
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figures.json")).unwrap()).unwrap();
    let images = manifest["images"].as_array().unwrap();
    assert_eq!(images.len(), expected.len());
    for img in images {
        let file = img["file"].as_str().unwrap();
        assert!(out.join(file).is_file(), "{file}");
        assert_eq!(img["esv"].as_object().unwrap().len(), 6);
        assert_eq!(img["fmcv"].as_object().unwrap().len(), 18);
        let mode = img["mode"].as_str().unwrap();
        if let Some(column) = file
            .strip_prefix("muscle-")
            .and_then(|f| f.strip_suffix(".png"))
        {
            // The muscle sheet: that muscle alone at 1.0.
            assert_eq!(mode, "muscles set directly");
            for (id, v) in img["fmcv"].as_object().unwrap() {
                let m = expression::Muscle::parse(id).unwrap();
                let want = if m.column() == column { 1.0 } else { 0.0 };
                assert_eq!(v.as_f64().unwrap(), want, "{file}: {id}");
            }
        } else if file.starts_with("fig7") {
            assert!(mode.starts_with("blend"), "{file}: {mode}");
        } else if file == "fig5-neutral.png" {
            assert_eq!(mode, "neutral");
        } else {
            assert!(mode.starts_with("single"), "{file}: {mode}");
        }
    }
    let anim = &manifest["animations"][0];
    assert_eq!(anim["file"], "fig6.gif");
    let dec = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(out.join("fig6.gif")).unwrap())
        .unwrap();
    let mut dec = dec;
    let mut n = 0;
    while dec.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(anim["frames"], n);
    assert_eq!(n, 63, "2.5 s at 25 fps");
    for sheet in manifest["sheets"].as_array().unwrap() {
        let img = load(&out.join(sheet.as_str().unwrap()));
        assert!(img.width > 2 * 96);
    }
    // Surprise rises across Figure 6: each face differs from the one before.
    let faces: Vec<_> = ["0.2", "0.4", "0.6", "0.8", "1.0"]
        .iter()
        .map(|x| load(&out.join(format!("fig6-surprise-{x}.png"))).rgba)
        .collect();
    for w in faces.windows(2) {
        assert_ne!(w[0], w[1]);
    }
}

#[test]
pub(crate) fn no_command_writes_the_figures_into_fuzzyface_out() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin().current_dir(dir.path()).output().unwrap();
    no_panic(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("fuzzyface-out/fig5.png").is_file());
    assert!(dir.path().join("fuzzyface-out/figures.json").is_file());
    assert!(stdout(&o).contains("fuzzyface-out/fig7.png"));
}

/// Golden images: renders compared byte for byte with PNGs kept in
/// `crates/fuzzyface/tests/golden`. Set `FUZZYFACE_BLESS=1` to rewrite them
/// on purpose, then look at them before committing.
#[test]
pub(crate) fn golden_images() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let bless = std::env::var_os("FUZZYFACE_BLESS").is_some();
    let dir = tempfile::tempdir().unwrap();
    // Both mode selections, where they differ: a tie for second place,
    // which the smooth default shares and the paper's strict selection
    // breaks by the seed.
    let cases: [(&str, &[&str]); 6] = [
        (
            "sadness-tie-front.png",
            &["--sadness", "0.8", "--fear", "0.7", "--anger", "0.7"],
        ),
        (
            "sadness-tie-strict-paper-front.png",
            &[
                "--sadness",
                "0.8",
                "--fear",
                "0.7",
                "--anger",
                "0.7",
                "--strict-paper",
            ],
        ),
        ("neutral-front.png", &["--fmcv", "jaw=0"]),
        (
            "surprise-three-quarter.png",
            &["--surprise", "1", "--view", "three-quarter"],
        ),
        (
            "anger-disgust-front.png",
            &["--anger", "0.8", "--disgust", "0.8"],
        ),
        ("happiness-front.png", &["--happiness", "0.9"]),
    ];
    let mut failures = Vec::new();
    for (name, args) in cases {
        let out = dir.path().join(name);
        let mut a = vec!["render", "--size", "160"];
        a.extend(args.iter());
        a.extend(["-o", out.to_str().unwrap()]);
        let o = run(&a);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let want = golden.join(name);
        if bless {
            std::fs::create_dir_all(&golden).unwrap();
            std::fs::copy(&out, &want).unwrap();
            continue;
        }
        let got = load(&out);
        let exp = load(&want);
        if got != exp {
            let diff = got
                .rgba
                .iter()
                .zip(&exp.rgba)
                .filter(|(a, b)| a != b)
                .count();
            failures.push(format!(
                "{name}: {diff} bytes differ (new render at {})",
                out.display()
            ));
        }
    }
    if !failures.is_empty() {
        let keep = dir.keep();
        panic!(
            "golden images changed (renders kept in {}):\n{}\nIf the change is intended, run FUZZYFACE_BLESS=1 cargo test --release -p fuzzyface golden and look at the new PNGs.",
            keep.display(),
            failures.join("\n")
        );
    }
}
