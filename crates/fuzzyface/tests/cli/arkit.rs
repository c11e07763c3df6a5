//! The sculpted ARKit shapes of `export --targets arkit`
//! (`fuzzyface::export::arkit_basis`): one-sided where ARKit is, moving
//! their own region, folding nothing alone or mixed, and driven by
//! fuzzyface's own ARKit output without tearing.

use expression::{Emotion, Esv, Performer, System, VisemeTrack};
use face::Face;
use glam::Vec3;

/// The most a skin edge may grow under any mix of the shapes, as a
/// multiple of the most fuzzyface's own rig grows one (docs/src/rigs.md).
const STRETCH_OVER_RIG: f32 = 2.0;

/// The most fuzzyface's own rig grows an edge, in cm: each muscle at 1 on
/// one side and on both, the jaw fully open, and 200 random poses (every
/// muscle and side and the jaw in [0, 1]).
fn rig_stretch(face: &Face) -> f32 {
    let mut poses = vec![face::Pose {
        jaw: 1.0,
        ..face::Pose::NEUTRAL
    }];
    for m in face::Muscle::FACIAL {
        for side in [Some(face::Side::Left), Some(face::Side::Right), None] {
            let mut a = face::Pose::NEUTRAL;
            a.set(m, side, 1.0);
            poses.push(a);
        }
    }
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for _ in 0..200 {
        let mut a = face::Pose::NEUTRAL;
        for m in face::Muscle::FACIAL {
            for side in face::Side::BOTH {
                a.set(m, Some(side), uniform(&mut state));
            }
        }
        a.jaw = uniform(&mut state);
        poses.push(a);
    }
    poses
        .iter()
        .map(|a| stretch(face, &face.deform(a)))
        .fold(0.0, f32::max)
}

type Shapes = Vec<(&'static str, Vec<u32>, Vec<Vec3>)>;

fn mix(face: &Face, shapes: &Shapes, weights: &[f32]) -> Vec<Vec3> {
    let mut p = face.mesh().positions.to_vec();
    for ((_, vs, ds), w) in shapes.iter().zip(weights) {
        for (&v, d) in vs.iter().zip(ds) {
            p[v as usize] += *d * *w;
        }
    }
    p
}

/// How much longer than at rest the longest-grown edge of the skin and
/// eyeballs is, in cm (how far the skin is stretched; a tear shows as an
/// edge centimetres long).
fn stretch(face: &Face, posed: &[Vec3]) -> f32 {
    let rest = &face.mesh().positions;
    let mut worst = 0.0f32;
    for t in &face.mesh().triangles[..face.mesh().one_sided] {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            let (r, p) = ((rest[a] - rest[b]).length(), (posed[a] - posed[b]).length());
            if r > 1e-4 {
                let q = p - r;
                worst = worst.max(q);
            }
        }
    }
    worst
}

/// `export --targets arkit` with `flags` (the neutral face for none) into
/// `dir/NAME.glb`.
fn arkit_glb(dir: &std::path::Path, name: &str, flags: &[&str]) -> std::path::PathBuf {
    let glb = dir.join(format!("{name}.glb"));
    let out = glb.to_str().unwrap();
    let base = ["export", "--format", "glb", "--targets", "arkit", "-o", out];
    super::run_ok(&[&base[..], flags].concat());
    glb
}

/// A small deterministic generator for the random mixes.
fn uniform(state: &mut u64) -> f32 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 40) as f32 / (1u64 << 24) as f32
}

#[test]
pub(crate) fn arkit_shapes_are_sided_and_fold_nothing_alone_or_mixed() {
    let face = Face::new();
    let shapes = fuzzyface::export::arkit_basis::shapes(&face);
    assert_eq!(shapes.len(), 52);
    let limit = STRETCH_OVER_RIG * rig_stretch(&face);
    let rest = &face.mesh().positions;
    let largest = |vs: &[u32], ds: &[Vec3]| -> (f32, Vec3) {
        vs.iter()
            .zip(ds)
            .map(|(&v, d)| (d.length(), rest[v as usize]))
            .fold((0.0, Vec3::ZERO), |a, b| if b.0 > a.0 { b } else { a })
    };
    for (k, (name, vs, ds)) in shapes.iter().enumerate() {
        // Each moves something, at least half a millimetre.
        let (most, at) = largest(vs, ds);
        assert!(most > 0.05, "{name} moves at most {most} cm");
        let mut w = vec![0.0; 52];
        w[k] = 1.0;
        let posed = mix(&face, &shapes, &w);
        let folds = face.folded_triangles(&posed);
        assert!(
            folds.is_empty(),
            "{name} at 1 folds {} triangles",
            folds.len()
        );
        let s = stretch(&face, &posed);
        assert!(
            s <= limit,
            "{name} at 1 stretches an edge by {s} cm (limit {limit})"
        );
        // A sided shape moves its own side: its largest move is there, and
        // the other side moves at most a tenth of it (the midline's skin).
        let sign = if name.ends_with("Left") {
            1.0
        } else if name.ends_with("Right") {
            -1.0
        } else {
            continue;
        };
        if ["mouthLeft", "mouthRight", "jawLeft", "jawRight"].contains(name) {
            // The whole mouth or jaw moves toward that side.
            let sideways: f32 = ds.iter().map(|d| d.x).sum();
            assert!(sideways * sign > 0.0, "{name} moves the other way");
            continue;
        }
        assert!(
            at.x * sign > 0.0,
            "{name}'s largest move is at x = {}",
            at.x
        );
        let other = vs
            .iter()
            .zip(ds)
            .filter(|(&v, _)| rest[v as usize].x * sign < -0.3)
            .map(|(_, d)| d.length())
            .fold(0.0, f32::max);
        assert!(
            other <= 0.1 * most,
            "{name} moves the other side {other} cm (its own {most})"
        );
    }
    // Left and right twins move alike, mirrored.
    for (k, (name, vs, ds)) in shapes.iter().enumerate() {
        if let Some(stem) = name.strip_suffix("Left") {
            let (_, vr, dr) = &shapes[shapes
                .iter()
                .position(|s| s.0 == format!("{stem}Right"))
                .unwrap()];
            let sum = |ds: &[Vec3]| ds.iter().map(|d| d.length()).sum::<f32>();
            let (l, r) = (sum(ds), sum(dr));
            assert!(
                (l - r).abs() <= 0.02 * l.max(r),
                "{name} {l} against its twin {r}"
            );
            assert!(
                (vs.len() as f32 - vr.len() as f32).abs() <= 0.02 * vs.len() as f32,
                "{k}"
            );
        }
    }
    // 1,000 random mixes of weights in [0, 1].
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut worst = 0.0f32;
    for i in 0..1000 {
        let w: Vec<f32> = (0..52).map(|_| uniform(&mut state)).collect();
        let posed = mix(&face, &shapes, &w);
        let folds = face.folded_triangles(&posed);
        assert!(
            folds.is_empty(),
            "mix {i} folds {} triangles: {w:?}",
            folds.len()
        );
        worst = worst.max(stretch(&face, &posed));
    }
    assert!(
        worst <= limit,
        "a random mix stretches an edge by {worst} cm (limit {limit})"
    );
    println!(
        "1,000 random mixes: 0 folded triangles, edges grown at most {:.1} mm (the rig's own most: {:.1} mm)",
        worst * 10.0,
        limit / STRETCH_OVER_RIG * 10.0
    );
}

/// fuzzyface's own ARKit output (the six emotions at 0.9, the 15 blends at
/// 0.8/0.8, every frame of the example timeline spoken) on the sculpted
/// shapes: no fold, no edge grown past [`STRETCH_OVER_RIG`] times the
/// rig's own most, and every vertex within 15 mm of fuzzyface's own face.
#[test]
pub(crate) fn fuzzyfaces_own_arkit_output_drives_the_shapes_without_tearing() {
    let face = Face::new();
    let shapes = fuzzyface::export::arkit_basis::shapes(&face);
    let limit = STRETCH_OVER_RIG * rig_stretch(&face);
    let system = System::new(
        &expression::RuleBase::embedded(),
        expression::Config::default(),
    );
    let mut faces: Vec<(String, expression::Fmcv, Vec<f32>)> = Vec::new();
    let mut push = |name: String, fmcv: expression::Fmcv, w: Vec<f32>| faces.push((name, fmcv, w));
    let weights = |a: [(&str, f64); 52]| a.iter().map(|(_, w)| *w as f32).collect::<Vec<_>>();
    for (i, &e) in Emotion::ALL.iter().enumerate() {
        let esv = Esv::NEUTRAL.with(e, 0.9).unwrap();
        let f = system.evaluate(&esv).fmcv;
        push(e.id().into(), f, weights(expression::arkit(&f)));
        for &g in &Emotion::ALL[i + 1..] {
            let esv = Esv::NEUTRAL.with(e, 0.8).unwrap().with(g, 0.8).unwrap();
            let f = system.evaluate(&esv).fmcv;
            push(
                format!("{}+{}", e.id(), g.id()),
                f,
                weights(expression::arkit(&f)),
            );
        }
    }
    // Speech: the spoken frames' ARKit weights as animate reports them.
    let text = std::fs::read_to_string(super::example("visemes.txt")).unwrap();
    let track = VisemeTrack::parse(&text, "visemes.txt").unwrap();
    let performer = Performer::new(&system).with_visemes(Some(&track));
    let felt = Esv::NEUTRAL.with(Emotion::Happiness, 0.5).unwrap();
    let mut scratch = system.scratch();
    for k in 0..100 {
        let t = k as f64 * 0.05;
        let p = performer.perform(&felt, t, &mut scratch);
        push(format!("speech at {t:.2} s"), p.fmcv, weights(p.arkit()));
    }
    let mut worst: (f32, String) = (0.0, String::new());
    for (name, fmcv, w) in &faces {
        let posed = mix(&face, &shapes, w);
        let folds = face.folded_triangles(&posed);
        assert!(folds.is_empty(), "{name} folds {} triangles", folds.len());
        let s = stretch(&face, &posed);
        assert!(
            s <= limit,
            "{name} stretches an edge by {s} cm (limit {limit})"
        );
        let ours = face.pose(fmcv);
        let off = ours
            .iter()
            .zip(&posed)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f32::max);
        if off > worst.0 {
            worst = (off, name.clone());
        }
    }
    println!(
        "fuzzyface's own ARKit output: 0 folds; farthest from fuzzyface's face {:.1} mm ({})",
        worst.0 * 10.0,
        worst.1
    );
    // The ARKit weights are what the tracker reads, not an inverse of the
    // rig: the shapes come close, never centimetres off as a tear would.
    assert!(
        worst.0 < 1.5,
        "{} is {} cm off fuzzyface's face",
        worst.1,
        worst.0
    );
}

/// three.js (in Chromium, its stock material) loads the ARKit glb and draws
/// each of the 52 targets at weight 1 (`tests/e2e/three-arkit.mjs`, which
/// also makes the docs' sheet): the targets come in Apple's order, and
/// each visibly changes the face (at least 30 pixels of 384 x 384 more
/// than 24 levels from rest).
#[test]
pub(crate) fn three_js_draws_every_arkit_target() {
    let root = super::workspace();
    let dir = tempfile::tempdir().unwrap();
    let glb = arkit_glb(dir.path(), "arkit", &[]);
    let sheet = root.join("target/e2e/arkit-sheet.png");
    std::fs::create_dir_all(sheet.parent().unwrap()).unwrap();
    let o = super::Command::new("node")
        .current_dir(&root)
        .arg("tests/e2e/three-arkit.mjs")
        .args([glb.as_os_str(), sheet.as_os_str(), "--changed".as_ref()])
        .output()
        .expect("run node");
    assert!(
        o.status.success(),
        "{}\n{}",
        super::stdout(&o),
        super::stderr(&o)
    );
    let out = super::stdout(&o);
    let listed = format!(
        "three.js drew 52 ARKit targets: {}",
        expression::ARKIT.join(", ")
    );
    assert!(out.contains(&listed), "{out}");
    // The page's count, per shape, of the pixels that differ from rest by
    // more than 24 in a channel.
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix("changed: "))
        .unwrap_or_else(|| panic!("no counts in {out}"));
    let counts: serde_json::Map<String, serde_json::Value> = serde_json::from_str(line).unwrap();
    let mut weakest = (u64::MAX, "");
    for name in expression::ARKIT {
        let changed = counts[name].as_u64().unwrap();
        assert!(changed >= 30, "{name} changes {changed} pixels in three.js");
        weakest = weakest.min((changed, name));
    }
    println!(
        "three.js: every ARKit target changes the face; the least, {}, {} pixels",
        weakest.1, weakest.0
    );
}

/// docs/src/rigs.md lists every recipe as the code has it, and the recipes
/// cover every ARKit name.
#[test]
pub(crate) fn arkit_recipes_are_documented() {
    use fuzzyface::export::arkit_basis::RECIPES;
    let page = std::fs::read_to_string(super::workspace().join("docs/src/rigs.md")).unwrap();
    for (stem, recipe) in RECIPES {
        let row = format!("| `{stem}` | {recipe} |");
        assert!(page.contains(&row), "docs/src/rigs.md lacks the row {row}");
    }
    for name in expression::ARKIT {
        let stem = name
            .strip_suffix("Left")
            .or_else(|| name.strip_suffix("Right"))
            .unwrap_or(name);
        assert!(
            RECIPES.iter().any(|(s, _)| *s == stem || *s == name),
            "{name} has no recipe"
        );
    }
}

/// The ARKit glb's NORMAL deltas are the normals of the mesh moved by each
/// shape minus the rest normals, at every vertex: the eyeballs of a look
/// and the tongue too, not only the skin the muscles move.
#[test]
pub(crate) fn arkit_targets_carry_their_normals_everywhere() {
    use super::exports::{glb_parts, glb_vec3};
    let face = Face::new();
    let dir = tempfile::tempdir().unwrap();
    let out = arkit_glb(dir.path(), "arkit", &[]);
    let bytes = std::fs::read(&out).unwrap();
    let (json, bin) = glb_parts(&bytes);
    let prim = &json["meshes"][0]["primitives"][0];
    let base = glb_vec3(
        &json,
        bin,
        prim["attributes"]["NORMAL"].as_u64().unwrap() as usize,
    );
    let shapes = fuzzyface::export::arkit_basis::shapes(&face);
    let rest = &face.mesh().positions;
    let mut normals = Vec::new();
    for (k, (name, vs, ds)) in shapes.iter().enumerate() {
        let mut posed = rest.to_vec();
        for (&v, d) in vs.iter().zip(ds) {
            posed[v as usize] += *d;
        }
        face::vertex_normals(&posed, &face.mesh().triangles, &mut normals);
        let delta = glb_vec3(
            &json,
            bin,
            prim["targets"][k]["NORMAL"].as_u64().unwrap() as usize,
        );
        let mut worst = 0.0f32;
        for (v, n) in normals.iter().enumerate() {
            let theirs = Vec3::from(base[v]) + Vec3::from(delta[v]);
            worst = worst.max((theirs - *n).length());
        }
        assert!(worst < 2e-5, "{name}: a normal is {worst} off");
    }
    // A look turns the eyeball's normals with it.
    let k = expression::ARKIT
        .iter()
        .position(|n| *n == "eyeLookOutLeft")
        .unwrap();
    let delta = glb_vec3(
        &json,
        bin,
        prim["targets"][k]["NORMAL"].as_u64().unwrap() as usize,
    );
    let (eye, _) = face.eye(face::Side::Left);
    let turned = eye
        .iter()
        .filter(|&&v| Vec3::from(delta[v as usize]).length() > 0.1)
        .count();
    assert!(
        turned > eye.len() / 4,
        "{turned} of {} eyeball normals turn",
        eye.len()
    );
}

/// three.js draws the ARKit glb posed by fuzzyface's ARKit weights as
/// fuzzyface's renderer draws the same shapes at those weights (its
/// lighting on three.js's morphing, `tests/e2e/three.mjs`): the normal
/// targets carry the shading, so no part of the face is smudged.
#[test]
pub(crate) fn three_js_draws_the_arkit_glb_as_fuzzyface_renders_its_shapes() {
    use fuzzyface::scene::draw::{options, FaceRenderer, View};
    let root = super::workspace();
    let face = std::sync::Arc::new(Face::new());
    let shapes = fuzzyface::export::arkit_basis::shapes(&face);
    let dir = tempfile::tempdir().unwrap();
    let mut cases = Vec::new();
    for (name, flags) in [
        ("arkit-happiness", ["--happiness", "0.9"]),
        ("arkit-surprise", ["--surprise", "0.9"]),
        ("arkit-fear", ["--fear", "0.9"]),
    ] {
        let glb = arkit_glb(dir.path(), name, &flags);
        let png = dir.path().join(format!("{name}.png"));
        let weights = super::json(&[&["fmcv", "--output", "arkit", "--json"][..], &flags].concat());
        let w: Vec<f32> = expression::ARKIT
            .iter()
            .map(|n| weights["arkit"][n].as_f64().unwrap() as f32)
            .collect();
        let posed = mix(&face, &shapes, &w);
        let mut r = FaceRenderer::new(face.clone());
        r.show_positions(&posed);
        let mut img = render::Image::new(384, 384);
        r.draw_into(
            &View::Front.camera(),
            &options(384, 1, false).unwrap(),
            &mut img,
        );
        img.save_png(&png).unwrap();
        let shot = root.join(format!("target/e2e/three-{name}.png"));
        cases.push(serde_json::json!({
            "name": name, "glb": glb, "png": png, "shot": shot, "flat_worse": true, "targets": 52,
        }));
    }
    let list = dir.path().join("cases.json");
    std::fs::write(&list, serde_json::to_string(&cases).unwrap()).unwrap();
    std::fs::create_dir_all(root.join("target/e2e")).unwrap();
    let o = super::Command::new("node")
        .current_dir(&root)
        .arg("tests/e2e/three.mjs")
        .arg(&list)
        .env(
            "FUZZYFACE_VIEW",
            serde_json::to_string(&fuzzyface::scene::draw::viewer_settings()).unwrap(),
        )
        .output()
        .expect("run node");
    println!("{}", super::stdout(&o));
    assert!(
        o.status.success(),
        "{}\n{}",
        super::stdout(&o),
        super::stderr(&o)
    );
}
