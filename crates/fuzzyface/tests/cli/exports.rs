//! Exports.

use super::{
    example, json, no_panic, python, read_jsonl, run, run_ok, stderr, stdout, workspace,
    ws_connect, Command, Path, Server, Value, EMOTIONS,
};

pub(crate) fn validate_gltf(files: &[&Path]) {
    let root = workspace();
    assert!(
        root.join("node_modules/gltf-validator").is_dir(),
        "gltf-validator is missing: run `npm ci` in {} (scripts/test does)",
        root.display()
    );
    let o = Command::new("node")
        .current_dir(&root)
        .arg("tests/gltf/validate.mjs")
        .args(files)
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "glTF validator:\n{}{}",
        stdout(&o),
        stderr(&o)
    );
    for f in files {
        assert!(
            stdout(&o).contains(&format!("{}: 0 errors, 0 warnings", f.display())),
            "{}",
            stdout(&o)
        );
    }
}

/// The posed mesh a glTF viewer computes: morph targets with the mesh's
/// weights, then linear blend skinning with the nodes' transforms.
pub(crate) fn gltf_pose(path: &Path) -> Vec<[f32; 3]> {
    use glam::{Mat4, Quat, Vec3};
    let bytes = std::fs::read(path).unwrap();
    let g = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = g.blob.clone().unwrap();
    let mesh = g.meshes().next().unwrap();
    let weights = mesh.weights().unwrap().to_vec();
    let prim = mesh.primitives().next().unwrap();
    let reader = prim.reader(|_| Some(&blob));
    let mut pos: Vec<Vec3> = reader.read_positions().unwrap().map(Vec3::from).collect();
    for (t, (p, _, _)) in reader.read_morph_targets().enumerate() {
        for (v, d) in pos.iter_mut().zip(p.unwrap()) {
            *v += Vec3::from(d) * weights[t];
        }
    }
    let world = |i: usize| {
        let n = g.nodes().nth(i).unwrap();
        let (t, r, s) = n.transform().decomposed();
        Mat4::from_scale_rotation_translation(Vec3::from(s), Quat::from_array(r), Vec3::from(t))
    };
    let skin = g.skins().next().unwrap();
    let sr = skin.reader(|_| Some(&blob));
    let ibm: Vec<Mat4> = sr
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    // Joint 1 (the jaw) is a child of joint 0 (the head).
    let jm = [
        world(joints[0]) * ibm[0],
        world(joints[0]) * world(joints[1]) * ibm[1],
    ];
    let js: Vec<[u16; 4]> = reader.read_joints(0).unwrap().into_u16().collect();
    let ws: Vec<[f32; 4]> = reader.read_weights(0).unwrap().into_f32().collect();
    pos.iter()
        .zip(js.iter().zip(&ws))
        .map(|(p, (j, w))| {
            let mut out = Vec3::ZERO;
            for k in 0..4 {
                if w[k] > 0.0 {
                    out += jm[j[k] as usize].transform_point3(*p) * w[k];
                }
            }
            out.to_array()
        })
        .collect()
}

/// `export --format glb --timeline examples/timeline.toml --fps 10` with
/// `extra` flags, written to `out` and read back.
fn timeline_glb(out: &Path, extra: &[&str]) -> gltf::Gltf {
    let timeline = example("timeline.toml");
    let mut args = vec![
        "export",
        "--format",
        "glb",
        "--timeline",
        &timeline,
        "--fps",
        "10",
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run_ok(&args);
    gltf::Gltf::from_slice(&std::fs::read(out).unwrap()).unwrap()
}

/// The `arkit` member of each frame of `animate TIMELINE --fps FPS
/// --output arkit --fmcv-out` (written in `dir`).
pub(crate) fn arkit_track(timeline: &str, fps: &str, dir: &Path, extra: &[&str]) -> Vec<Value> {
    let track = dir.join("track.jsonl");
    let gif = dir.join("a.gif");
    let mut args = vec![
        "animate",
        timeline,
        "--fps",
        fps,
        "--size",
        "16",
        "--output",
        "arkit",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        gif.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run_ok(&args);
    read_jsonl(&track)
        .into_iter()
        .map(|l| l["arkit"].clone())
        .collect()
}

/// The muscle and side of a muscle target's name (`zygomatic_major_left`).
fn target_muscle(name: &str) -> (expression::Muscle, face::Side) {
    let (id, side) = name.rsplit_once('_').unwrap();
    let side = if side == "left" {
        face::Side::Left
    } else {
        face::Side::Right
    };
    (expression::Muscle::parse(id).unwrap(), side)
}

/// A GLB's JSON and binary chunks.
pub(crate) fn glb_parts(bytes: &[u8]) -> (Value, &[u8]) {
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let json: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    (json, &bytes[20 + json_len + 8..])
}

/// A float accessor of a GLB as dense VEC3 values (sparse ones expanded
/// over zeros), read straight from the JSON and the binary chunk.
pub(crate) fn glb_vec3(json: &Value, bin: &[u8], accessor: usize) -> Vec<[f32; 3]> {
    let acc = &json["accessors"][accessor];
    let count = acc["count"].as_u64().unwrap() as usize;
    let view = |v: &Value| {
        let bv = &json["bufferViews"][v["bufferView"].as_u64().unwrap() as usize];
        let start = bv["byteOffset"].as_u64().unwrap_or(0) as usize
            + v["byteOffset"].as_u64().unwrap_or(0) as usize;
        &bin[start..start + bv["byteLength"].as_u64().unwrap() as usize]
    };
    let f = |b: &[u8], i: usize| f32::from_le_bytes(b[4 * i..4 * i + 4].try_into().unwrap());
    let mut out = vec![[0.0f32; 3]; count];
    if acc.get("bufferView").is_some() {
        let b = view(acc);
        for (i, o) in out.iter_mut().enumerate() {
            *o = [f(b, 3 * i), f(b, 3 * i + 1), f(b, 3 * i + 2)];
        }
    }
    if let Some(sp) = acc.get("sparse") {
        let (idx, val) = (view(&sp["indices"]), view(&sp["values"]));
        for k in 0..sp["count"].as_u64().unwrap() as usize {
            let i = u32::from_le_bytes(idx[4 * k..4 * k + 4].try_into().unwrap()) as usize;
            out[i] = [f(val, 3 * k), f(val, 3 * k + 1), f(val, 3 * k + 2)];
        }
    }
    out
}

/// The wrinkles travel as COLOR_0 morph targets: the rest colour plus one
/// muscle's target at weight 1 is what fuzzyface's own shading gives for
/// that muscle alone (in linear light, as glTF stores colours).
#[test]
pub(crate) fn glb_colour_targets_carry_the_wrinkles() {
    use face::{Face, Pose};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rest.glb");
    run_ok(&["export", "--format", "glb", "-o", out.to_str().unwrap()]);
    let bytes = std::fs::read(&out).unwrap();
    let (json, bin) = glb_parts(&bytes);
    let prim = &json["meshes"][0]["primitives"][0];
    let base = glb_vec3(
        &json,
        bin,
        prim["attributes"]["COLOR_0"].as_u64().unwrap() as usize,
    );
    let names = json["meshes"][0]["extras"]["targetNames"]
        .as_array()
        .unwrap();
    let face = Face::new();
    let linear = |c: f32| c.clamp(0.0, 1.0).powf(2.2);
    let mut with_colour = 0;
    for (t, name) in names.iter().enumerate() {
        let target = &prim["targets"][t];
        let Some(acc) = target.get("COLOR_0") else {
            continue;
        };
        with_colour += 1;
        let delta = glb_vec3(&json, bin, acc.as_u64().unwrap() as usize);
        let name = name.as_str().unwrap();
        let (m, side) = target_muscle(name);
        let mut a = Pose::NEUTRAL;
        a.set(m, Some(side), 1.0);
        let ours = face.shade(&a);
        let mut darker = 0;
        for (v, c) in ours.iter().enumerate() {
            for k in 0..3 {
                let theirs = base[v][k] + delta[v][k];
                assert!(
                    (theirs - linear(c[k])).abs() < 1e-4,
                    "{name}: vertex {v} channel {k}: {theirs} vs {}",
                    linear(c[k])
                );
                assert!(delta[v][k] <= 1e-7, "{name} lightens vertex {v}");
            }
            darker += (delta[v][0] < -1e-4) as usize;
        }
        assert!(darker > 10, "{name} darkens only {darker} vertices");
    }
    // Every muscle with a wrinkle pattern, both sides: forehead, brows,
    // nose, eyes, nasolabial fold, chin.
    assert!(with_colour >= 20, "{with_colour} colour targets");
    validate_gltf(&[&out]);
}

/// The glb is in metres (the head and bust, 40.8 cm, span 0.408), with distinct names,
/// and each target's NORMAL delta turns the rest normals into the normals
/// of that muscle alone at full contraction.
#[test]
pub(crate) fn glb_is_in_metres_with_normal_targets_and_names() {
    use face::{Face, Pose};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rest.glb");
    run_ok(&["export", "--format", "glb", "-o", out.to_str().unwrap()]);
    let bytes = std::fs::read(&out).unwrap();
    let (json, bin) = glb_parts(&bytes);
    let prim = &json["meshes"][0]["primitives"][0];
    let pos = &json["accessors"][prim["attributes"]["POSITION"].as_u64().unwrap() as usize];
    let height = pos["max"][1].as_f64().unwrap() - pos["min"][1].as_f64().unwrap();
    assert!((0.2..0.5).contains(&height), "the mesh is {height} high");
    assert_eq!(json["extras"]["units"], "metres");
    let names: Vec<&str> = json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["fuzzyface_head", "head", "jaw", "fuzzyface_rig"]);
    assert_eq!(json["meshes"][0]["name"], "fuzzyface_head_mesh");
    assert_eq!(json["skins"][0]["name"], "fuzzyface_rig");
    let base = glb_vec3(
        &json,
        bin,
        prim["attributes"]["NORMAL"].as_u64().unwrap() as usize,
    );
    let face = Face::new();
    let targets = json["meshes"][0]["extras"]["targetNames"]
        .as_array()
        .unwrap();
    for (t, name) in targets.iter().enumerate() {
        let name = name.as_str().unwrap();
        let (m, side) = target_muscle(name);
        if m.is_brow_lowerer() {
            continue; // their weight 1 is not contraction 1 (the gain)
        }
        let delta = glb_vec3(
            &json,
            bin,
            prim["targets"][t]["NORMAL"].as_u64().unwrap() as usize,
        );
        let mut a = Pose::NEUTRAL;
        a.set(m, Some(side), 1.0);
        let posed = face.deform(&a);
        let mut ours = Vec::new();
        face.normals_into(&a, &posed, &mut ours);
        let mut turned = 0;
        for (v, n) in ours.iter().enumerate() {
            if *n == glam::Vec3::ZERO {
                continue;
            }
            let theirs = glam::Vec3::from(base[v]) + glam::Vec3::from(delta[v]);
            assert!(
                (theirs - *n).length() < 2e-5,
                "{name}: vertex {v}: {theirs} vs {n}"
            );
            turned += (glam::Vec3::from(delta[v]).length() > 1e-3) as usize;
        }
        assert!(turned > 20, "{name} turns only {turned} normals");
    }
    validate_gltf(&[&out]);
}

#[test]
pub(crate) fn glb_morph_targets_and_jaw_reproduce_our_pose_and_validate() {
    use face::{Face, Pose, Side};
    let face = Face::new();
    let (jv, jw) = face.jaw_weights();
    let mut jaw_w = vec![0.0f32; face.mesh().positions.len()];
    for (&v, &w) in jv.iter().zip(jw) {
        jaw_w[v as usize] = w;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) % 1000) as f32 / 1000.0
    };
    let mut files = Vec::new();
    let (mut worst_linear, mut worst_jaw) = (0.0f32, 0.0f32);
    for case in 0..4 {
        let mut a = Pose::NEUTRAL;
        let mut list = Vec::new();
        for m in expression::Muscle::ALL {
            if m == expression::Muscle::Jaw {
                let x = if case == 3 { 1.0 } else { rnd() };
                a.set(m, None, x);
                list.push(format!("jaw={x}"));
            } else {
                for s in Side::BOTH {
                    let x = rnd();
                    a.set(m, Some(s), x);
                    list.push(format!("{}:{}={x}", m.id(), s.id()));
                }
            }
        }
        let out = dir.path().join(format!("pose{case}.glb"));
        run_ok(&[
            "export",
            "--format",
            "glb",
            "--fmcv",
            &list.join(","),
            "-o",
            out.to_str().unwrap(),
        ]);
        let ours = face.deform(&a);
        // glTF is in metres.
        let theirs: Vec<[f32; 3]> = gltf_pose(&out)
            .into_iter()
            .map(|p| p.map(|c| c * 100.0))
            .collect();
        assert_eq!(ours.len(), theirs.len());
        for (v, (p, q)) in ours.iter().zip(&theirs).enumerate() {
            let d = (*p - glam::Vec3::from(*q)).length();
            if jaw_w[v] == 0.0 || jaw_w[v] == 1.0 {
                worst_linear = worst_linear.max(d);
            } else {
                worst_jaw = worst_jaw.max(d);
            }
        }
        files.push(out);
    }
    assert!(
        worst_linear <= 1e-5,
        "muscles and rigid jaw differ by {worst_linear} cm"
    );
    assert!(
        worst_jaw <= 0.1 && worst_jaw > 0.0,
        "the blended jaw differs by {worst_jaw} cm (documented: at most 0.1)"
    );
    // An animation from the example timeline.
    let anim = dir.path().join("anim.glb");
    let g = timeline_glb(&anim, &[]);
    let a = g.animations().next().expect("an animation");
    let ch: Vec<_> = a.channels().collect();
    assert_eq!(ch.len(), 2);
    assert_eq!(ch[0].sampler().input().count(), 101);
    assert_eq!(ch[0].sampler().output().count(), 101 * 34);
    let names = g
        .meshes()
        .next()
        .unwrap()
        .extras()
        .as_ref()
        .unwrap()
        .get()
        .to_string();
    assert!(
        names.contains("zygomatic_major_left") && names.contains("orbicularis_oris_right"),
        "{names}"
    );
    files.push(anim);
    validate_gltf(&files.iter().map(|p| p.as_path()).collect::<Vec<_>>());
}

#[test]
pub(crate) fn obj_export_is_the_posed_face_with_colours() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.obj");
    run_ok(&[
        "export",
        "--format",
        "obj",
        "--surprise",
        "0.9",
        "-o",
        out.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&out).unwrap();
    let face = face::Face::new();
    let system = expression::System::default();
    let fmcv = system
        .evaluate(&expression::Esv::single(expression::Emotion::Surprise, 0.9).unwrap())
        .fmcv;
    let posed = face.pose(&fmcv);
    let vs: Vec<Vec<f32>> = text
        .lines()
        .filter(|l| l.starts_with("v "))
        .map(|l| l[2..].split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(vs.len(), posed.len());
    for (v, p) in vs.iter().zip(&posed) {
        assert_eq!(v.len(), 6, "v x y z r g b");
        assert!(
            (v[0] - p.x).abs() < 1e-5 && (v[1] - p.y).abs() < 1e-5 && (v[2] - p.z).abs() < 1e-5
        );
        assert!(v[3..].iter().all(|c| (0.0..=1.0).contains(c)));
    }
    let faces = text.lines().filter(|l| l.starts_with("f ")).count();
    assert_eq!(faces, face.mesh().triangles.len());
    assert_eq!(
        text.lines().filter(|l| l.starts_with("vn ")).count(),
        posed.len()
    );
    for (args, want) in [
        (
            vec!["export", "--format", "obj", "-o", "x.glb"],
            "--format obj writes a .obj file",
        ),
        (
            vec![
                "export",
                "--format",
                "obj",
                "--timeline",
                "t.toml",
                "-o",
                "x.obj",
            ],
            "OBJ holds one posed face",
        ),
        (
            vec!["export", "--format", "stl", "-o", "x.stl"],
            "unknown format `stl`; expected glb or obj",
        ),
    ] {
        let o = run(&args);
        no_panic(&o);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
}

#[test]
pub(crate) fn random_bodies_get_200_or_400_never_500_and_the_websocket_stays_up() {
    let s = Server::start(&[]);
    let mut ws = ws_connect(&s.url);
    let mut seed = 11u64;
    let mut next = move |n: u64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) % n
    };
    let keys: Vec<&str> = EMOTIONS
        .into_iter()
        .chain(["fmcv", "joy", "", "m1"])
        .collect();
    let values = [
        "0.5",
        "1",
        "0",
        "-1",
        "2",
        "1e308",
        "-0.0",
        "\"x\"",
        "null",
        "true",
        "[]",
        "{}",
        "{\"m1\":0.5}",
        "{\"jaw\":2}",
        "{\"zz\":0}",
        "0.99999",
    ];
    for _ in 0..300 {
        let body = match next(4) {
            0 => {
                let n = next(4);
                let fields: Vec<String> = (0..n)
                    .map(|_| {
                        format!(
                            "\"{}\":{}",
                            keys[next(keys.len() as u64) as usize],
                            values[next(values.len() as u64) as usize]
                        )
                    })
                    .collect();
                format!("{{{}}}", fields.join(","))
            }
            1 => values[next(values.len() as u64) as usize].to_string(),
            2 => {
                let junk = ["{", "}", "\"", ":", ",", "0.", "NaN", "[", "happiness"];
                (0..next(8))
                    .map(|_| junk[next(junk.len() as u64) as usize])
                    .collect()
            }
            _ => String::new(),
        };
        for path in ["/api/fmcv", "/api/render?size=16&supersample=1"] {
            let (status, _, _) = s.post(path, &body);
            assert!(matches!(status, 200 | 400), "{path} {body:?}: {status}");
        }
        ws.send(tungstenite::Message::Text(body.clone().into()))
            .unwrap();
        match ws.read().unwrap() {
            tungstenite::Message::Text(t) => assert!(t.contains("\"error\""), "{body:?}: {t}"),
            tungstenite::Message::Binary(b) => assert!(b.len() > 1000),
            m => panic!("{body:?}: unexpected {m:?}"),
        }
    }
}

/// three.js (in Chromium) loads the glb of a smile and draws it with
/// fuzzyface's lighting on its own morphing and skinning: the frame matches
/// fuzzyface's render, and without the NORMAL targets it clearly does not
/// (`tests/e2e/three.mjs`).
#[test]
pub(crate) fn three_js_draws_the_glb_as_fuzzyface_renders_it() {
    let root = workspace();
    assert!(
        root.join("node_modules/three").is_dir(),
        "three.js is missing: run `npm ci` in {} (scripts/test does)",
        root.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let (glb, png) = (dir.path().join("smile.glb"), dir.path().join("smile.png"));
    let esv = ["--happiness", "0.9"];
    run_ok(
        &[
            &["export", "--format", "glb", "-o", glb.to_str().unwrap()][..],
            &esv,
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
            &esv,
        ]
        .concat(),
    );
    let shot = root.join("target/e2e/three.png");
    std::fs::create_dir_all(shot.parent().unwrap()).unwrap();
    let o = Command::new("node")
        .current_dir(&root)
        .arg("tests/e2e/three.mjs")
        .args([&glb, &png, &shot])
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
    assert!(stdout(&o).contains("three.js e2e: ok"), "{}", stdout(&o));
}

/// The ARKit basis (`export --targets arkit`): the weights
/// `fmcv --output arkit` gives, on the baked ARKit shapes, against
/// fuzzyface's own deformation, for the six emotions at 0.9 and the 15
/// blends at 0.8/0.8. Prints the errors the README quotes.
#[test]
pub(crate) fn arkit_basis_reproduces_the_faces() {
    use expression::{Emotion, Esv, System};
    use face::Face;
    let face = Face::new();
    let shapes = fuzzyface::export::arkit_basis::shapes(&face);
    let system = System::new(
        &expression::RuleBase::embedded(),
        expression::Config::default(),
    );
    let rest = &face.mesh().positions;
    let mut faces: Vec<(String, Esv)> = Emotion::ALL
        .iter()
        .map(|&e| (e.id().to_string(), Esv::NEUTRAL.with(e, 0.9).unwrap()))
        .collect();
    for (i, &a) in Emotion::ALL.iter().enumerate() {
        for &b in &Emotion::ALL[i + 1..] {
            let esv = Esv::NEUTRAL.with(a, 0.8).unwrap().with(b, 0.8).unwrap();
            faces.push((format!("{}+{}", a.id(), b.id()), esv));
        }
    }
    let mut worst_mean = 0.0f32;
    for (name, esv) in &faces {
        let fmcv = system.evaluate(esv).fmcv;
        let ours = face.pose(&fmcv);
        let mut theirs = rest.clone();
        for ((_, w), (_, vs, ds)) in expression::arkit(&fmcv).iter().zip(&shapes) {
            for (&v, d) in vs.iter().zip(ds) {
                theirs[v as usize] += *d * *w as f32;
            }
        }
        let moved: Vec<f32> = ours
            .iter()
            .zip(&theirs)
            .zip(rest)
            .filter(|((o, _), r)| (**o - **r).length() > 1e-4)
            .map(|((o, t), _)| (*o - *t).length())
            .collect();
        let max = moved.iter().copied().fold(0.0, f32::max);
        let mean = moved.iter().sum::<f32>() / moved.len().max(1) as f32;
        println!(
            "{name}: max {:.2} mm, mean {:.3} mm over {} moved vertices",
            max * 10.0,
            mean * 10.0,
            moved.len()
        );
        worst_mean = worst_mean.max(mean);
    }
    assert!(worst_mean < 0.3, "mean error up to {worst_mean} cm");
}

/// `export --targets arkit|both`: 52 targets named as Apple's blendshapes
/// (after the 34 muscles' with `both`), the weights `fmcv --output arkit`
/// gives, a pose within the basis's error of fuzzyface's own, an animation
/// on either set; every file validates.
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
        let skip = if kind == "both" { 34 } else { 0 };
        assert_eq!(names.len(), skip + 52);
        assert_eq!(&names[skip..], &expression::ARKIT[..]);
        let weights = j["meshes"][0]["weights"].as_array().unwrap();
        if kind == "arkit" {
            for (name, w) in names.iter().zip(weights) {
                let want = arkit_json["arkit"][name].as_f64().unwrap() as f32;
                assert!((w.as_f64().unwrap() as f32 - want).abs() < 1e-6, "{name}");
            }
            // The pose the rig shows is fuzzyface's, within the basis's error.
            let fmcv = expression::System::new(
                &expression::RuleBase::embedded(),
                expression::Config::default(),
            )
            .evaluate(
                &expression::Esv::NEUTRAL
                    .with(expression::Emotion::Happiness, 0.8)
                    .unwrap()
                    .with(expression::Emotion::Surprise, 0.5)
                    .unwrap(),
            )
            .fmcv;
            let ours = face.pose(&fmcv);
            let theirs = gltf_pose(&out);
            let mean = ours
                .iter()
                .zip(&theirs)
                .map(|(o, t)| (*o - glam::Vec3::from(*t) * 100.0).length())
                .sum::<f32>()
                / ours.len() as f32;
            assert!(mean < 0.05, "mean error {mean} cm");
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
