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
    // The weights (34 muscle targets, the two blinks and the two lid
    // follows), and the
    // rotations of the head, the jaw and the eyes.
    assert_eq!(ch.len(), 5);
    assert_eq!(ch[0].sampler().input().count(), 101);
    assert_eq!(ch[0].sampler().output().count(), 101 * 38);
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
            "unknown format `stl`; expected glb, obj, vrm or vrma",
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
