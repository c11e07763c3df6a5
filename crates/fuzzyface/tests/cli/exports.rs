//! Exports.

use super::{
    example, no_panic, read_jsonl, run, run_ok, stderr, stdout, workspace, ws_connect, Command,
    Path, Server, Value, EMOTIONS,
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
    let local = |i: usize| {
        let n = g.nodes().nth(i).unwrap();
        let (t, r, s) = n.transform().decomposed();
        Mat4::from_scale_rotation_translation(Vec3::from(s), Quat::from_array(r), Vec3::from(t))
    };
    // Each node's world transform, from its chain of parents.
    let mut parent = vec![None; g.nodes().count()];
    for n in g.nodes() {
        for c in n.children() {
            parent[c.index()] = Some(n.index());
        }
    }
    let world = |mut i: usize| {
        let mut m = local(i);
        while let Some(p) = parent[i] {
            m = local(p) * m;
            i = p;
        }
        m
    };
    let skin = g.skins().next().unwrap();
    let sr = skin.reader(|_| Some(&blob));
    let ibm: Vec<Mat4> = sr
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let jm: Vec<Mat4> = skin
        .joints()
        .zip(&ibm)
        .map(|(j, ibm)| world(j.index()) * *ibm)
        .collect();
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
pub(crate) fn timeline_glb(out: &Path, extra: &[&str]) -> gltf::Gltf {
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
    let mut args = vec!["--output", "arkit"];
    args.extend_from_slice(extra);
    motion_track(timeline, fps, dir, &args)
        .into_iter()
        .map(|l| l["arkit"].clone())
        .collect()
}

/// Every frame line of `animate --fmcv-out` for `timeline` at `fps` (the
/// living face's members included).
pub(crate) fn motion_track(timeline: &str, fps: &str, dir: &Path, extra: &[&str]) -> Vec<Value> {
    let track = dir.join("motion.jsonl");
    let gif = dir.join("m.gif");
    let mut args = vec![
        "animate",
        timeline,
        "--fps",
        fps,
        "--size",
        "16",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        gif.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run_ok(&args);
    read_jsonl(&track)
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
        // Every target carries COLOR_0 (three.js fills a missing one with
        // the base colour and adds it: the skin washes out).
        let acc = target
            .get("COLOR_0")
            .unwrap_or_else(|| panic!("target {t} has no COLOR_0"));
        let delta = glb_vec3(&json, bin, acc.as_u64().unwrap() as usize);
        let name = name.as_str().unwrap();
        // A blink darkens nothing; a muscle as fuzzyface shades it alone.
        let (a, wrinkles) = match name.strip_prefix("blink_") {
            Some(_) => (Pose::NEUTRAL, false),
            None => {
                let (m, side) = target_muscle(name);
                let mut a = Pose::NEUTRAL;
                a.set(m, Some(side), 1.0);
                (a, !face.wrinkle(m, side).0.is_empty())
            }
        };
        with_colour += usize::from(wrinkles);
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
        if wrinkles {
            assert!(darker > 10, "{name} darkens only {darker} vertices");
        } else {
            assert_eq!(darker, 0, "{name} has no wrinkles but darkens");
        }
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
    assert_eq!(
        names,
        [
            "fuzzyface_head",
            "body",
            "head",
            "jaw",
            "eye_left",
            "eye_right",
            "fuzzyface_rig"
        ]
    );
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
        let delta = glb_vec3(
            &json,
            bin,
            prim["targets"][t]["NORMAL"].as_u64().unwrap() as usize,
        );
        // A blink target: the lids of one side closed from rest.
        let (a, posed) = if let Some(side) = name.strip_prefix("blink_") {
            let side = if side == "left" {
                face::Side::Left
            } else {
                face::Side::Right
            };
            let f = face.blink_field(side);
            let mut posed = face.mesh().positions.clone();
            for (&v, d) in f.vertices.iter().zip(&f.displacements) {
                posed[v as usize] += *d;
            }
            let a = Pose {
                blink: 1.0,
                ..Pose::NEUTRAL
            };
            (a, posed)
        } else {
            let (m, side) = target_muscle(name);
            if m.is_brow_lowerer() {
                continue; // their weight 1 is not contraction 1 (the gain)
            }
            let mut a = Pose::NEUTRAL;
            a.set(m, Some(side), 1.0);
            (a, face.deform(&a))
        };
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
    // The weights (34 muscle targets and the two blinks), and the
    // rotations of the head, the jaw and the eyes.
    assert_eq!(ch.len(), 5);
    assert_eq!(ch[0].sampler().input().count(), 101);
    assert_eq!(ch[0].sampler().output().count(), 101 * 36);
    let rotated: Vec<&str> = ch[1..]
        .iter()
        .map(|c| {
            assert_eq!(c.target().property(), gltf::animation::Property::Rotation);
            c.target().node().name().unwrap()
        })
        .collect();
    assert_eq!(rotated, ["head", "jaw", "eye_left", "eye_right"]);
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
