//! The glb's morph targets: each carries the colour (the wrinkles) and
//! the normals fuzzyface's own shading gives for it alone, in metres,
//! with distinct names.

use super::exports::{glb_parts, glb_vec3, validate_gltf};
use super::run_ok;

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
        // A blink and the lids' follow darken nothing; a muscle as
        // fuzzyface shades it alone.
        let (a, wrinkles) = match name.starts_with("blink_") || name.starts_with("lids_") {
            true => (Pose::NEUTRAL, false),
            false => {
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
        // A blink target: the lids of one side closed from rest; a lid
        // follow: the lids at a full vertical gaze, the eyeballs left.
        let lids = match name {
            "blink_left" | "blink_right" => {
                let side = if name == "blink_left" {
                    face::Side::Left
                } else {
                    face::Side::Right
                };
                let a = Pose {
                    blink: 1.0,
                    ..Pose::NEUTRAL
                };
                Some((a, face.blink_field(side)))
            }
            "lids_look_up" | "lids_look_down" => {
                let up = name == "lids_look_up";
                let a = Pose {
                    gaze: face::Gaze {
                        yaw: 0.0,
                        pitch: if up { 25.0 } else { -25.0 },
                    },
                    ..Pose::NEUTRAL
                };
                Some((a, face.lid_follow_field(up)))
            }
            _ => None,
        };
        let (a, posed) = if let Some((a, f)) = lids {
            let mut posed = face.mesh().positions.to_vec();
            for (&v, d) in f.vertices.iter().zip(&f.displacements) {
                posed[v as usize] += *d;
            }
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
