//! VRM: the face as a VRM 1.0 avatar and timelines as VRM Animations,
//! loaded and played by three-vrm and three-vrm-animation in Chromium.

use super::exports::{glb_parts, validate_gltf};
use super::{example, read_jsonl, run, run_ok, stderr, stdout, workspace, Command, Value};

/// The living example spoken, as `animate` and `export` take it.
const SPOKEN: [&str; 5] = [
    "--say",
    "Thank you, that is good news.",
    "--say-at",
    "5",
    "--fps",
];

pub(crate) fn json_of(path: &std::path::Path) -> Value {
    let bytes = std::fs::read(path).unwrap();
    glb_parts(&bytes).0
}

/// `export --format vrm` and `--format vrma`: the files validate (0 errors,
/// 0 warnings), carry what VRM 1.0 requires (the humanoid's required bones,
/// the 18 presets, the 52 ARKit names and the muscles as custom
/// expressions), and in three-vrm, without a warning: each preset set on
/// the avatar is fuzzyface's face at that intensity, a `muscles` animation
/// played at four moments (a nod, a glance, two spoken frames) is
/// fuzzyface's frame then, and the `presets` and `arkit` animations hold
/// the weights fuzzyface gives (`tests/e2e/three-vrm.mjs`).
#[test]
pub(crate) fn three_vrm_plays_the_vrm_and_its_animations_as_fuzzyface_renders_them() {
    let root = workspace();
    assert!(
        root.join("node_modules/@pixiv/three-vrm-animation")
            .is_dir(),
        "three-vrm is missing: run `npm ci` in {} (scripts/test does)",
        root.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let s = |name: &str| p(name).to_str().unwrap().to_string();
    let vrm = p("face.vrm");
    run_ok(&["export", "--format", "vrm", "-o", &s("face.vrm")]);
    let living = example("living.toml");
    let living = living.as_str();
    let fps = "5";
    let mut vrmas = Vec::new();
    for kind in ["presets", "muscles", "arkit"] {
        let out = s(&format!("{kind}.vrma"));
        run_ok(
            &[
                &["export", "--format", "vrma", "--timeline", living][..],
                &SPOKEN,
                &[fps, "--expressions", kind, "-o", &out],
            ]
            .concat(),
        );
        vrmas.push((kind, p(&format!("{kind}.vrma"))));
    }
    let files: Vec<&std::path::Path> = std::iter::once(vrm.as_path())
        .chain(vrmas.iter().map(|(_, f)| f.as_path()))
        .collect();
    validate_gltf(&files);

    // What the files say.
    let j = json_of(&vrm);
    assert_eq!(j["extensionsUsed"], serde_json::json!(["VRMC_vrm"]));
    let ext = &j["extensions"]["VRMC_vrm"];
    assert_eq!(ext["specVersion"], "1.0");
    for bone in [
        "hips",
        "spine",
        "head",
        "leftUpperLeg",
        "leftLowerLeg",
        "leftFoot",
        "rightUpperLeg",
        "rightLowerLeg",
        "rightFoot",
        "leftUpperArm",
        "leftLowerArm",
        "leftHand",
        "rightUpperArm",
        "rightLowerArm",
        "rightHand",
        "jaw",
        "leftEye",
        "rightEye",
    ] {
        let node = ext["humanoid"]["humanBones"][bone]["node"].as_u64();
        assert!(node.is_some(), "no humanoid bone {bone}");
    }
    assert_eq!(
        j["nodes"][ext["humanoid"]["humanBones"]["jaw"]["node"]
            .as_u64()
            .unwrap() as usize]["name"],
        "jaw"
    );
    let presets = ext["expressions"]["preset"].as_object().unwrap();
    assert_eq!(presets.len(), 18, "{:?}", presets.keys());
    let custom = ext["expressions"]["custom"].as_object().unwrap();
    let names = j["meshes"][0]["extras"]["targetNames"].as_array().unwrap();
    for name in expression::ARKIT
        .iter()
        .copied()
        .chain(["zygomatic_major_left", "fear"])
    {
        let binds = custom[name]["morphTargetBinds"].as_array().unwrap();
        assert!(!binds.is_empty(), "custom {name} moves nothing");
        if expression::ARKIT.contains(&name) {
            let i = binds[0]["index"].as_u64().unwrap() as usize;
            assert_eq!((binds.len(), names[i].as_str().unwrap()), (1, name));
        }
    }
    // The happy preset: the smile muscle, as the face shows happiness at 1.
    let smile = names
        .iter()
        .position(|n| n == "zygomatic_major_left")
        .unwrap();
    let happy = presets["happy"]["morphTargetBinds"].as_array().unwrap();
    let w = happy
        .iter()
        .find(|b| b["index"] == smile)
        .map(|b| b["weight"].as_f64().unwrap());
    let shown = super::json(&["fmcv", "--json", "--happiness", "1"]);
    let want = shown["fmcv"]["zygomatic_major"].as_f64().unwrap();
    assert!((w.unwrap() - want).abs() < 1e-6, "{w:?} against {want}");
    let a = json_of(&vrmas[1].1);
    assert_eq!(a["extensions"]["VRMC_vrm_animation"]["specVersion"], "1.0");
    assert!(a["extensions"]["VRMC_vrm_animation"]["humanoid"]["humanBones"]["head"].is_object());

    // fuzzyface's own frames and weights.
    let frames = p("frames");
    run_ok(
        &[
            &["animate", living][..],
            &SPOKEN,
            &[
                fps,
                "--size",
                "384",
                "--supersample",
                "1",
                "--output",
                "all",
                "--fmcv-out",
                &s("frames.jsonl"),
                "-o",
                &format!("{}/", frames.display()),
            ],
        ]
        .concat(),
    );
    let lines = read_jsonl(&p("frames.jsonl"));
    let num = |v: &Value| v.as_f64().unwrap();
    // A nod, a glance aside with open eyes, and two spoken frames.
    let glance = lines
        .iter()
        .position(|l| num(&l["gaze"]["yaw"]).abs() > 10.0 && num(&l["blink"]) == 0.0)
        .expect("a glance with open eyes");
    let spoken: Vec<usize> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| num(&l["speech"]) == 1.0 && num(&l["fmcv"]["jaw"]) > 0.2)
        .map(|(k, _)| k)
        .take(2)
        .collect();
    assert_eq!(spoken.len(), 2);
    let shot = |name: &str| root.join(format!("target/e2e/three-vrm-{name}.png"));
    std::fs::create_dir_all(root.join("target/e2e")).unwrap();
    let mut cases = Vec::new();
    for (name, k) in [
        ("nod", 13),
        ("glance", glance),
        ("spoken-1", spoken[0]),
        ("spoken-2", spoken[1]),
    ] {
        cases.push(serde_json::json!({
            "name": name, "vrma": "muscles", "time": num(&lines[k]["time"]),
            "png": frames.join(format!("frame-{k:05}.png")), "shot": shot(name),
        }));
    }
    // The presets at full intensity (relaxed: happiness at 0.4), a blink.
    for (preset, flags) in [
        ("happy", vec!["--happiness", "1"]),
        ("angry", vec!["--anger", "1"]),
        ("sad", vec!["--sadness", "1"]),
        ("surprised", vec!["--surprise", "1"]),
        ("relaxed", vec!["--happiness", "0.4"]),
        ("fear", vec!["--fear", "1"]),
        ("blink", vec!["--blink", "1"]),
    ] {
        let png = p(&format!("{preset}.png"));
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
                &flags,
            ]
            .concat(),
        );
        cases.push(serde_json::json!({
            "name": preset, "set": {preset: 1.0}, "png": png, "shot": shot(preset),
        }));
    }
    // The presets and ARKit animations' weights at the glance.
    let g = &lines[glance];
    let happiness = num(&g["displayed"]["happiness"]);
    assert!(happiness > 0.3);
    cases.push(serde_json::json!({
        "name": "presets-weights", "vrma": "presets", "time": num(&g["time"]),
        "values": {"happy": happiness, "blink": 0.0, "sad": 0.0},
    }));
    let s0 = &lines[spoken[0]];
    let arkit = &s0["arkit"];
    let mut values = serde_json::Map::new();
    for name in [
        "jawOpen",
        "mouthSmileLeft",
        "eyeLookOutLeft",
        "eyeLookInLeft",
        "mouthFunnel",
    ] {
        values.insert(name.into(), arkit[name].clone());
    }
    assert!(num(&arkit["jawOpen"]) > 0.1, "{arkit}");
    cases.push(serde_json::json!({
        "name": "arkit-weights", "vrma": "arkit", "time": num(&s0["time"]), "values": values,
    }));
    let spec = serde_json::json!({
        "vrm": vrm,
        "vrma": vrmas.iter().map(|(k, f)| (k.to_string(), Value::from(f.to_str().unwrap()))).collect::<serde_json::Map<_, _>>(),
        "cases": cases,
    });
    let out = three_vrm(&spec, dir.path());
    assert!(
        out.contains(&format!("three-vrm e2e: ok ({} cases)", cases.len())),
        "{out}"
    );
    eprintln!("{out}");
}

/// Runs `tests/e2e/three-vrm.mjs` on `spec` (written into `dir`); its
/// output, after it succeeded.
pub(crate) fn three_vrm(spec: &Value, dir: &std::path::Path) -> String {
    let spec_file = dir.join("cases.json");
    std::fs::write(&spec_file, serde_json::to_string(spec).unwrap()).unwrap();
    let o = Command::new("node")
        .current_dir(workspace())
        .arg("tests/e2e/three-vrm.mjs")
        .arg(&spec_file)
        .env(
            "FUZZYFACE_VIEW",
            serde_json::to_string(&fuzzyface::scene::draw::viewer_settings()).unwrap(),
        )
        .output()
        .expect("run node");
    let out = stdout(&o);
    assert!(
        o.status.success(),
        "three-vrm e2e failed:\n{out}\n{}",
        stderr(&o)
    );
    out
}

/// What `--format vrm|vrma` cannot honour is an error that says what to do.
#[test]
pub(crate) fn vrm_exports_refuse_what_they_cannot_honour() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let living = example("living.toml");
    let living = living.as_str();
    for (args, says) in [
        (
            vec![
                "export",
                "--format",
                "vrm",
                "--happiness",
                "0.5",
                "-o",
                &out("a.vrm"),
            ],
            "--format vrm writes the avatar",
        ),
        (
            vec![
                "export",
                "--format",
                "vrm",
                "--timeline",
                living,
                "-o",
                &out("a.vrm"),
            ],
            "--format vrma",
        ),
        (
            vec!["export", "--format", "vrma", "-o", &out("a.vrma")],
            "add --timeline FILE",
        ),
        (
            vec![
                "export",
                "--format",
                "vrma",
                "--timeline",
                living,
                "-o",
                &out("a.glb"),
            ],
            "writes a .vrma file",
        ),
        (
            vec![
                "export",
                "--format",
                "glb",
                "--expressions",
                "arkit",
                "-o",
                &out("a.glb"),
            ],
            "use it with --format vrma",
        ),
        (
            vec![
                "export",
                "--format",
                "vrm",
                "--targets",
                "arkit",
                "-o",
                &out("a.vrm"),
            ],
            "a VRM has both sets",
        ),
        (
            vec!["export", "--format", "vrml", "-o", &out("a.vrm")],
            "expected glb, obj, vrm or vrma",
        ),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(!dir.path().join("a.vrm").exists() && !dir.path().join("a.vrma").exists());
    }
}

/// `/api/export?format=vrm|vrma` answers with the bytes `export` writes (a
/// timeline body as `/api/timeline` takes it), and refuses what does not
/// fit the format with a 400 that names the parameter.
#[test]
pub(crate) fn the_api_exports_vrm_and_vrma_as_the_cli_does() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let timeline = std::fs::read_to_string(example("timeline.toml")).unwrap();
    std::fs::write(file("t.toml"), &timeline).unwrap();
    run_ok(&["export", "--format", "vrm", "-o", &file("cli.vrm")]);
    run_ok(&[
        "export",
        "--format",
        "vrma",
        "--timeline",
        &file("t.toml"),
        "--fps",
        "10",
        "--expressions",
        "muscles",
        "--still",
        "-o",
        &file("cli.vrma"),
    ]);
    let s = super::Server::start(&[]);
    let (status, ctype, vrm) = s.post("/api/export?format=vrm", "");
    assert_eq!((status, ctype.as_str()), (200, "model/gltf-binary"));
    assert!(
        vrm == std::fs::read(file("cli.vrm")).unwrap(),
        "the API's VRM is not the CLI's"
    );
    let (status, _, vrma) = s.post(
        "/api/export?format=vrma&fps=10&expressions=muscles&still=true",
        &timeline,
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&vrma));
    assert!(
        vrma == std::fs::read(file("cli.vrma")).unwrap(),
        "the API's VRMA is not the CLI's"
    );
    for (path, body, field, want) in [
        (
            "/api/export?format=vrm",
            "{\"happiness\": 0.5}",
            "",
            "send an empty body",
        ),
        (
            "/api/export?format=vrm&targets=arkit",
            "",
            "targets",
            "a VRM has both sets",
        ),
        (
            "/api/export?format=glb&expressions=arkit",
            "{}",
            "expressions",
            "only format=vrma takes it",
        ),
        (
            "/api/export?format=vrma&expressions=faces",
            timeline.as_str(),
            "expressions",
            "expected presets, muscles or arkit",
        ),
        ("/api/export?format=vrma", "duration = -1", "", "duration"),
        (
            "/api/export?format=vrml",
            "",
            "format",
            "expected glb, obj, vrm or vrma",
        ),
    ] {
        let (status, _, answer) = s.post(path, body);
        let answer = String::from_utf8_lossy(&answer);
        assert_eq!(status, 400, "{path}: {answer}");
        assert!(
            answer.contains(want) && answer.contains(field),
            "{path}: {answer}"
        );
    }
}
