//! Other rigs and clients: three.js drawing the glb, the ARKit basis and
//! its glb, and a timeline retargeted onto someone else's avatar.

use super::exports::{arkit_track, glb_parts, gltf_pose, timeline_glb, validate_gltf};
use super::{
    example, json, no_panic, python, run, run_ok, stderr, stdout, workspace, Command, Value,
};

/// three.js (in Chromium) loads the glb of every basic emotion, two
/// blends, a spoken frame and a sad look down with a turned head, and
/// draws each with fuzzyface's lighting on its own morphing and skinning:
/// every frame matches fuzzyface's render, and without the NORMAL targets
/// the first ones clearly do not (`tests/e2e/three.mjs`).
#[test]
pub(crate) fn three_js_draws_the_glb_as_fuzzyface_renders_it() {
    let root = workspace();
    assert!(
        root.join("node_modules/three").is_dir(),
        "three.js is missing: run `npm ci` in {} (scripts/test does)",
        root.display()
    );
    // A frame of the example timeline's speech, its FMCV as --fmcv.
    let spoken = {
        use expression::{Esv, Performer, System, VisemeTrack};
        let system = System::new(
            &expression::RuleBase::embedded(),
            expression::Config::default(),
        );
        let text = std::fs::read_to_string(example("visemes.txt")).unwrap();
        let track = VisemeTrack::parse(&text, "visemes.txt").unwrap();
        let felt = Esv::NEUTRAL
            .with(expression::Emotion::Happiness, 0.5)
            .unwrap();
        let p = Performer::new(&system).with_visemes(Some(&track));
        let done = p.perform(&felt, 1.16, &mut system.scratch());
        assert!(done.speech > 0.5 && done.fmcv.get(expression::Muscle::Jaw) > 0.2);
        let list: Vec<String> = done
            .fmcv
            .iter()
            .map(|(m, v)| format!("{}={v}", m.id()))
            .collect();
        list.join(",")
    };
    // Every emotion; anger and the rest washed the skin out in three.js
    // while their targets carried no COLOR_0. Without the normal targets
    // the smile and anger are clearly worse; the turned head's shading is
    // mostly the skin's joints'.
    let mut cases: Vec<(String, Vec<String>, bool)> = expression::Emotion::ALL
        .iter()
        .map(|e| {
            let flag = format!("--{}", e.id());
            let worse = matches!(e.id(), "happiness" | "anger");
            (e.id().to_string(), vec![flag, "0.9".to_string()], worse)
        })
        .collect();
    let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    cases.push((
        "happiness+surprise".into(),
        owned(&["--happiness", "0.7", "--surprise", "0.6"]),
        false,
    ));
    cases.push((
        "sadness+anger".into(),
        owned(&["--sadness", "0.6", "--anger", "0.6"]),
        false,
    ));
    cases.push(("spoken".into(), vec!["--fmcv".into(), spoken], false));
    cases.push((
        "sad-look-down".into(),
        owned(&["--sadness", "0.6", "--gaze=-10,-22", "--head=8,-6,0"]),
        false,
    ));
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(root.join("target/e2e")).unwrap();
    let mut list = Vec::new();
    for (name, args, flat_worse) in &cases {
        let glb = dir.path().join(format!("{name}.glb"));
        let png = dir.path().join(format!("{name}.png"));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        run_ok(
            &[
                &["export", "--format", "glb", "-o", glb.to_str().unwrap()][..],
                &args,
            ]
            .concat(),
        );
        run_ok(
            &[
                &[
                    "render",
                    "--size",
                    "384",
                    "--supersample",
                    "1",
                    "-o",
                    png.to_str().unwrap(),
                ][..],
                &args,
            ]
            .concat(),
        );
        let shot = root.join(format!("target/e2e/three-{name}.png"));
        list.push(serde_json::json!({
            "name": name, "glb": glb, "png": png, "shot": shot, "flat_worse": flat_worse,
        }));
    }
    let cases_file = dir.path().join("cases.json");
    std::fs::write(&cases_file, serde_json::to_string(&list).unwrap()).unwrap();
    let o = Command::new("node")
        .current_dir(&root)
        .arg("tests/e2e/three.mjs")
        .arg(&cases_file)
        .env(
            "FUZZYFACE_VIEW",
            serde_json::to_string(&fuzzyface::scene::draw::viewer_settings()).unwrap(),
        )
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "three.js e2e failed:\n{}\n{}",
        stdout(&o),
        stderr(&o)
    );
    let out = stdout(&o);
    assert!(
        out.contains(&format!("three.js e2e: ok ({} poses)", cases.len())),
        "{out}"
    );
    eprintln!("{out}");
}

/// `export --targets arkit|both`: 52 targets named as Apple's blendshapes
/// (after the 34 muscles' with `both`), the weights `fmcv --output arkit`
/// gives, the sculpted shapes at those weights exactly, an animation on
/// either set; every file validates.
#[test]
pub(crate) fn glb_with_arkit_targets() {
    use face::Face;
    let dir = tempfile::tempdir().unwrap();
    let face = Face::new();
    let esv = ["--happiness", "0.8", "--surprise", "0.5"];
    let arkit_json = json(&[&["fmcv", "--json", "--output", "arkit"][..], &esv].concat());
    let mut files = Vec::new();
    for kind in ["arkit", "both"] {
        let out = dir.path().join(format!("{kind}.glb"));
        run_ok(
            &[
                &[
                    "export",
                    "--format",
                    "glb",
                    "--targets",
                    kind,
                    "-o",
                    out.to_str().unwrap(),
                ][..],
                &esv,
            ]
            .concat(),
        );
        let bytes = std::fs::read(&out).unwrap();
        let (j, _) = glb_parts(&bytes);
        let names: Vec<&str> = j["meshes"][0]["extras"]["targetNames"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        // With muscles too: 34 muscle targets, the two blinks and the two lid
        // follows first.
        let skip = if kind == "both" { 38 } else { 0 };
        assert_eq!(names.len(), skip + 52);
        assert_eq!(&names[skip..], &expression::ARKIT[..]);
        let weights = j["meshes"][0]["weights"].as_array().unwrap();
        if kind == "arkit" {
            for (name, w) in names.iter().zip(weights) {
                let want = arkit_json["arkit"][name].as_f64().unwrap() as f32;
                assert!((w.as_f64().unwrap() as f32 - want).abs() < 1e-6, "{name}");
            }
            // The pose the glb shows is the sculpted shapes at those
            // weights, exactly, and folds nothing.
            let shapes = fuzzyface::export::arkit_basis::shapes(&face);
            let mut ours = face.mesh().positions.to_vec();
            for ((name, vs, ds), w) in shapes.iter().zip(weights) {
                let w = w.as_f64().unwrap() as f32;
                assert!((w - arkit_json["arkit"][name].as_f64().unwrap() as f32).abs() < 1e-6);
                for (&v, d) in vs.iter().zip(ds) {
                    ours[v as usize] += *d * w;
                }
            }
            let theirs = gltf_pose(&out);
            let worst = ours
                .iter()
                .zip(&theirs)
                .map(|(o, t)| (*o - glam::Vec3::from(*t) * 100.0).length())
                .fold(0.0, f32::max);
            assert!(
                worst < 1e-3,
                "the glb differs from the shapes by {worst} cm"
            );
            assert!(face.folded_triangles(&ours).is_empty());
        } else {
            assert!(weights[34..].iter().all(|w| w.as_f64() == Some(0.0)));
        }
        files.push(out);
    }
    let anim = dir.path().join("arkit-anim.glb");
    let say = ["--say", "Who knew? Oh, you knew!", "--say-at", "1"];
    let g = timeline_glb(&anim, &[&["--targets", "arkit"][..], &say].concat());
    let a = g.animations().next().expect("an animation");
    // Spoken frames carry the visemes' ARKit weights, as animate reports.
    let want = arkit_track(&example("timeline.toml"), "10", dir.path(), &say);
    let blob = g.blob.clone().unwrap();
    let reader = a.channels().next().unwrap().reader(|_| Some(&blob));
    let gltf::animation::util::ReadOutputs::MorphTargetWeights(w) = reader.read_outputs().unwrap()
    else {
        panic!("morph weights")
    };
    let w: Vec<f32> = w.into_f32().collect();
    let pucker = expression::ARKIT
        .iter()
        .position(|n| *n == "mouthPucker")
        .unwrap();
    let mut rounded = 0.0f32;
    for (k, frame) in want.iter().enumerate() {
        let v = frame["mouthPucker"].as_f64().unwrap() as f32;
        assert!((w[52 * k + pucker] - v).abs() < 1e-6, "frame {k}");
        rounded = rounded.max(v);
    }
    assert!(rounded > 0.3, "mouthPucker peaks at {rounded}");
    let ch: Vec<_> = a.channels().collect();
    assert_eq!(ch[0].sampler().output().count(), 101 * 52);
    files.push(anim);
    let o = run(&[
        "export",
        "--format",
        "obj",
        "--targets",
        "arkit",
        "-o",
        dir.path().join("x.obj").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--targets picks a glb's morph targets"),
        "{}",
        stderr(&o)
    );
    validate_gltf(&files.iter().map(|p| p.as_path()).collect::<Vec<_>>());
}

/// `export --avatar`: a third-party-style avatar (written by pygltflib,
/// `scripts/oracle/make_avatar.py`) with oddly spelled ARKit targets gets
/// the timeline's ARKit weights as an animation; the rest of the file is
/// unchanged (its binary chunk a prefix of the new one, every JSON member
/// as it was but the appended arrays and buffer 0's length); blendshapes
/// the avatar lacks are a warning; the file validates.
#[test]
pub(crate) fn export_retargets_a_timeline_onto_an_avatar() {
    let dir = tempfile::tempdir().unwrap();
    let avatar = dir.path().join("avatar.glb");
    let o = Command::new(python())
        .arg(workspace().join("scripts/oracle/make_avatar.py"))
        .arg(&avatar)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let names = dir.path().join("names.toml");
    std::fs::write(&names, "Custom_Frown = \"mouthFrownLeft\"\n").unwrap();
    let out = dir.path().join("out.glb");
    let timeline = example("timeline.toml");
    let o = run_ok(&[
        "export",
        "--format",
        "glb",
        "--avatar",
        avatar.to_str().unwrap(),
        "--names",
        names.to_str().unwrap(),
        "--timeline",
        &timeline,
        "--fps",
        "10",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        stdout(&o).contains("(5 of the avatar's targets animated over 101 frames)"),
        "{}",
        stdout(&o)
    );
    assert!(
        stderr(&o).contains("no morph target for") && stderr(&o).contains("browInnerUp"),
        "{}",
        stderr(&o)
    );
    // Unchanged but for the additions.
    let (before, after) = (
        std::fs::read(&avatar).unwrap(),
        std::fs::read(&out).unwrap(),
    );
    let ((j0, b0), (j1, b1)) = (glb_parts(&before), glb_parts(&after));
    assert_eq!(&b1[..b0.len()], b0);
    for (k, v) in j0.as_object().unwrap() {
        match k.as_str() {
            "bufferViews" | "accessors" => {
                let n = v.as_array().unwrap().len();
                assert_eq!(&j1[k].as_array().unwrap()[..n], &v.as_array().unwrap()[..]);
            }
            "buffers" => {
                let mut b = j1[k].clone();
                b[0]["byteLength"] = v[0]["byteLength"].clone();
                assert_eq!(&b, v);
                assert_eq!(j1[k][0]["byteLength"].as_u64().unwrap() as usize, b1.len());
            }
            _ => assert_eq!(&j1[k], v, "{k}"),
        }
    }
    // The weights: jawOpen (target 0) and the frown by the names map
    // (target 3) follow `animate --fmcv-out --output arkit`.
    let want = arkit_track(&timeline, "10", dir.path(), &[]);
    let g = gltf::Gltf::from_slice(&after).unwrap();
    let a = g.animations().next().expect("the animation");
    let ch = a.channels().next().unwrap();
    assert_eq!(ch.target().node().name(), Some("Head"));
    let blob = g.blob.clone().unwrap();
    let reader = ch.reader(|_| Some(&blob));
    let gltf::animation::util::ReadOutputs::MorphTargetWeights(w) = reader.read_outputs().unwrap()
    else {
        panic!("morph weights")
    };
    let w: Vec<f32> = w.into_f32().collect();
    assert_eq!(w.len(), 101 * 5);
    let mut opened = 0.0f32;
    for k in 0..101 {
        let jaw = want[k]["jawOpen"].as_f64().unwrap() as f32;
        let frown = want[k]["mouthFrownLeft"].as_f64().unwrap() as f32;
        assert!(
            (w[5 * k] - jaw).abs() < 1e-6 && (w[5 * k + 3] - frown).abs() < 1e-6,
            "frame {k}"
        );
        opened = opened.max(w[5 * k]);
    }
    assert!(opened > 0.2, "jawOpen peaks at {opened}");
    validate_gltf(&[&out]);
    // three.js plays it: its influences at each frame time are ours.
    let times: Vec<f64> = (0..101).map(|k| k as f64 / 10.0).collect();
    let values: Vec<f64> = (0..101)
        .map(|k| want[k]["jawOpen"].as_f64().unwrap() as f32 as f64)
        .collect();
    let expected = dir.path().join("expected.json");
    let body =
        serde_json::json!({"target": "blendShape1.jawOpen", "times": times, "values": values});
    std::fs::write(&expected, body.to_string()).unwrap();
    let shot = workspace().join("target/e2e/three-avatar.png");
    std::fs::create_dir_all(shot.parent().unwrap()).unwrap();
    let o = Command::new("node")
        .current_dir(workspace())
        .arg("tests/e2e/three-avatar.mjs")
        .args([&out, &expected, &shot])
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "three.js avatar e2e:\n{}\n{}",
        stdout(&o),
        stderr(&o)
    );
    assert!(
        stdout(&o).contains("three.js avatar e2e: ok"),
        "{}",
        stdout(&o)
    );
    // The same avatar as .gltf, its buffer in a data URI and in a .bin file:
    // written back as .gltf, the buffer's old bytes a prefix of the new.
    let o = Command::new(python())
        .arg(workspace().join("scripts/oracle/make_avatar.py"))
        .args([avatar.as_os_str(), "--gltf".as_ref()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for (input, output, bin) in [
        ("avatar.gltf", "out.gltf", None),
        (
            "avatar-bin.gltf",
            "out-bin.gltf",
            Some(("0.bin", "out-bin.bin")),
        ),
    ] {
        let (input, output) = (dir.path().join(input), dir.path().join(output));
        let o = run_ok(&[
            "export",
            "--format",
            "glb",
            "--avatar",
            input.to_str().unwrap(),
            "--timeline",
            &timeline,
            "--fps",
            "10",
            "-o",
            output.to_str().unwrap(),
        ]);
        assert!(
            stdout(&o).contains("(4 of the avatar's targets animated over 101 frames)"),
            "{}",
            stdout(&o)
        );
        let j0: Value = serde_json::from_slice(&std::fs::read(&input).unwrap()).unwrap();
        let j1: Value = serde_json::from_slice(&std::fs::read(&output).unwrap()).unwrap();
        for (k, v) in j0.as_object().unwrap() {
            if !["bufferViews", "accessors", "buffers"].contains(&k.as_str()) {
                assert_eq!(&j1[k], v, "{k}");
            }
        }
        if let Some((old, new)) = bin {
            let a = std::fs::read(dir.path().join(old)).unwrap();
            let b = std::fs::read(dir.path().join(new)).unwrap();
            assert_eq!(&b[..a.len()], &a[..]);
            assert_eq!(j1["buffers"][0]["uri"], new);
        } else {
            use base64::Engine;
            let decode = |j: &Value| {
                let uri = j["buffers"][0]["uri"].as_str().unwrap();
                let (_, data) = uri.split_once(";base64,").unwrap();
                base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .unwrap()
            };
            let (a, b) = (decode(&j0), decode(&j1));
            assert_eq!(&b[..a.len()], &a[..]);
        }
        validate_gltf(&[&output]);
    }
    let o = run(&[
        "export",
        "--format",
        "glb",
        "--avatar",
        dir.path().join("avatar.gltf").to_str().unwrap(),
        "--timeline",
        &timeline,
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("the avatar is a .gltf, so the output is one too"),
        "{}",
        stderr(&o)
    );
    // Errors name the file.
    std::fs::write(
        dir.path().join("bad.toml"),
        "Custom_Frown = \"frownLeft\"\n",
    )
    .unwrap();
    for (args, message) in [
        (
            vec!["--avatar", "/nonexistent.glb"],
            "cannot read /nonexistent.glb",
        ),
        (
            vec!["--avatar", timeline.as_str()],
            "not a binary glTF (.glb) file, and not glTF JSON (.gltf) text",
        ),
        (
            vec![
                "--avatar",
                avatar.to_str().unwrap(),
                "--names",
                dir.path().join("bad.toml").to_str().unwrap(),
            ],
            "bad.toml:1: `Custom_Frown` maps to `frownLeft`",
        ),
    ] {
        let mut a = vec![
            "export",
            "--format",
            "glb",
            "--timeline",
            &timeline,
            "-o",
            out.to_str().unwrap(),
        ];
        a.extend(args.iter().copied());
        let o = run(&a);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
}
