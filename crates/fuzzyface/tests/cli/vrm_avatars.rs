//! Someone else's VRM avatar (`--format vrma --avatar THEIR.vrm`): an
//! animation of its own expressions, played by three-vrm.

use super::exports::validate_gltf;
use super::vrm::{json_of, three_vrm};
use super::{example, read_jsonl, run, run_ok, stderr, stdout, Value};

/// `--format vrma --avatar THEIR.vrm`: a VRM Animation of the avatar's own
/// expressions, for a VRM 1.0 and a VRM 0.x avatar written by pygltflib
/// (`scripts/oracle/make_avatar.py --vrm`): custom expressions named as
/// ARKit shapes (`MouthSmile_L`) get fuzzyface's ARKit weights, presets
/// stand in where ARKit names are missing (`blink`, `aa` from the speech,
/// `happy` on the avatar without ARKit shapes), and three-vrm, playing it
/// on the avatar, holds those weights; a still is one frame.
#[test]
pub(crate) fn a_vrm_avatar_gets_an_animation_of_its_own_expressions() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let s = |name: &str| p(name).to_str().unwrap().to_string();
    super::avatar::make_avatar(&p("v1.vrm"), &["--vrm", "1.0"]);
    super::avatar::make_avatar(&p("v0.vrm"), &["--vrm", "0.x"]);
    super::avatar::make_avatar(&p("plain.glb"), &[]);
    let timeline = example("timeline.toml");
    let say = [
        "--say",
        "a father and a calm cat",
        "--say-at",
        "1",
        "--fps",
        "10",
    ];
    let mut reports = Vec::new();
    for v in ["v1", "v0"] {
        let o = run_ok(
            &[
                &[
                    "export",
                    "--format",
                    "vrma",
                    "--avatar",
                    &s(&format!("{v}.vrm")),
                    "--timeline",
                    &timeline,
                ][..],
                &say,
                &["-o", &s(&format!("{v}.vrma"))],
            ]
            .concat(),
        );
        reports.push(stdout(&o));
    }
    assert!(
        reports[0].contains("2 by ARKit name; presets blink, aa; gaze on the look-at"),
        "{}",
        reports[0]
    );
    assert!(
        reports[1].contains("0 by ARKit name; presets blink, aa, happy"),
        "{}",
        reports[1]
    );
    let o = run_ok(&[
        "export",
        "--format",
        "vrma",
        "--avatar",
        &s("v0.vrm"),
        "--happiness",
        "0.8",
        "--blink",
        "1",
        "--head",
        "10,0,0",
        "-o",
        &s("still.vrma"),
    ]);
    assert!(stdout(&o).contains("over 1 frame"), "{}", stdout(&o));
    let names = |file: &str, kind: &str| -> Vec<String> {
        json_of(&p(file))["extensions"]["VRMC_vrm_animation"]["expressions"][kind]
            .as_object()
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default()
    };
    assert_eq!(
        names("v1.vrma", "custom"),
        ["MouthSmile_L", "mouthSmileRight"]
    );
    assert_eq!(names("v1.vrma", "preset"), ["aa", "blink"]);
    assert_eq!(names("v0.vrma", "preset"), ["aa", "blink", "happy"]);
    assert!(names("v0.vrma", "custom").is_empty());
    validate_gltf(&[&p("v1.vrma"), &p("v0.vrma"), &p("still.vrma")]);

    // fuzzyface's own weights at the frame where `aa` shows most.
    run_ok(
        &[
            &["animate", &timeline][..],
            &say,
            &[
                "--size",
                "16",
                "--output",
                "all",
                "--fmcv-out",
                &s("f.jsonl"),
                "-o",
                &s("f.gif"),
            ],
        ]
        .concat(),
    );
    let lines = read_jsonl(&p("f.jsonl"));
    let track = expression::VisemeTrack::from_text("a father and a calm cat", 1.0).unwrap();
    let num = |v: &Value| v.as_f64().unwrap();
    let (k, aa) = lines
        .iter()
        .map(|l| track.vowels(num(&l["time"]))[0])
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(aa > 0.3, "aa shows at most {aa}");
    let l = &lines[k];
    let t = num(&l["time"]);
    let case = |name: &str, vrm: &str, vrma: &str, time: f64, values: Value| serde_json::json!({"name": name, "vrm": s(vrm), "vrma": vrma, "time": time, "values": values});
    let cases = vec![
        case(
            "vrm-1.0",
            "v1.vrm",
            "v1",
            t,
            serde_json::json!({
                "MouthSmile_L": l["arkit"]["mouthSmileLeft"], "mouthSmileRight": l["arkit"]["mouthSmileRight"],
                "aa": aa, "blink": l["blink"], "happy": 0.0,
            }),
        ),
        case(
            "vrm-0.x",
            "v0.vrm",
            "v0",
            t,
            serde_json::json!({
                "happy": l["displayed"]["happiness"], "aa": aa, "blink": l["blink"],
            }),
        ),
        case(
            "vrm-0.x-still",
            "v0.vrm",
            "still",
            0.0,
            serde_json::json!({"happy": 0.8, "blink": 1.0}),
        ),
    ];
    assert!(
        num(&l["displayed"]["happiness"]) > 0.1 && num(&l["arkit"]["mouthSmileLeft"]) > 0.1,
        "{l}"
    );
    let spec = serde_json::json!({
        "vrm": s("v1.vrm"),
        "vrma": {"v1": s("v1.vrma"), "v0": s("v0.vrma"), "still": s("still.vrma")},
        "cases": cases,
    });
    let out = three_vrm(&spec, dir.path());
    assert!(out.contains("three-vrm e2e: ok (3 cases)"), "{out}");
    eprintln!("{out}");

    // What cannot be honoured.
    for (args, says) in [
        (
            vec![
                "--avatar",
                &s("plain.glb"),
                "--happiness",
                "0.5",
                "-o",
                &s("x.vrma"),
            ],
            "no VRM expressions in it",
        ),
        (
            vec![
                "--avatar",
                &s("v1.vrm"),
                "--happiness",
                "0.5",
                "-o",
                &s("x.glb"),
            ],
            "writes a .vrma file",
        ),
        (
            vec![
                "--avatar",
                &s("v1.vrm"),
                "--fmcv",
                "jaw=0.5",
                "-o",
                &s("x.vrma"),
            ],
            "have names, not muscles",
        ),
    ] {
        let o = run(&[&["export", "--format", "vrma"][..], &args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(!p("x.vrma").exists() && !p("x.glb").exists());
    }
}
