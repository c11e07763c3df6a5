//! Emotions beyond the six on the command line: `--emotion NAME=X`,
//! `--emotions FILE`, `emotions list`, and their errors.

use super::{no_panic, run, run_ok, stderr, stdout, Value};

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&stdout(&run_ok(args))).unwrap()
}

/// The declared emotions show by their own rules; a one-sided one moves
/// its side; a blend takes each region from the emotion that holds it;
/// `--emotion` naming one of the six is that emotion's flag exactly.
#[test]
pub(crate) fn declared_emotions_show_by_their_rules() {
    let pain = json(&["fmcv", "--emotion", "pain=0.8", "--json"]);
    assert_eq!(
        (pain["mode"].as_str(), pain["emotions"][0].as_str()),
        (Some("single"), Some("pain"))
    );
    let f = |v: &Value, m: &str| v["fmcv"][m].as_f64().unwrap();
    assert!(
        f(&pain, "depressor_supercilii") > 0.5 && f(&pain, "orbicularis_oculi_palpebralis") > 0.5
    );
    assert_eq!(f(&pain, "zygomatic_major"), 0.0);
    let contempt = json(&["fmcv", "--emotion", "contempt=0.8", "--json"]);
    let sides = &contempt["sides"]["zygomatic_major"];
    assert!(
        sides["left"].as_f64().unwrap() > 0.3 && sides["right"].as_f64().unwrap() == 0.0,
        "{contempt}"
    );
    // Contempt holds the mouth, happiness the mouth and eyes: the mouth is
    // the stronger's (contempt), the eyes happiness's.
    let blend = json(&[
        "fmcv",
        "--emotion",
        "contempt=0.8",
        "--happiness",
        "0.6",
        "--json",
    ]);
    assert_eq!(
        blend["emotions"],
        serde_json::json!(["contempt", "happiness"])
    );
    assert!(f(&blend, "orbicularis_oculi_orbitalis") > 0.1);
    assert_eq!(f(&blend, "risorius"), f(&contempt, "risorius"));
    let a = run_ok(&["fmcv", "--emotion", "happiness=0.6", "--json"]);
    let b = run_ok(&["fmcv", "--happiness", "0.6", "--json"]);
    assert_eq!(a.stdout, b.stdout);
    // The sheet of `figures`.
    let dir = tempfile::tempdir().unwrap();
    let o = run_ok(&[
        "figures",
        "--out",
        dir.path().to_str().unwrap(),
        "--size",
        "64",
        "--supersample",
        "1",
    ]);
    assert!(stdout(&o).trim_end().ends_with("emotions-extended.png"));
    assert!(dir.path().join("emotions-extended.png").is_file());
}

/// `emotions list`: the six, then the declared, with what each holds.
#[test]
pub(crate) fn emotions_list_names_them_all() {
    let text = stdout(&run_ok(&["emotions", "list"]));
    assert!(
        text.contains("contempt        declared  mouth (left side only)"),
        "{text}"
    );
    let v = json(&["emotions", "list", "--json"]);
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "sadness",
            "happiness",
            "anger",
            "fear",
            "disgust",
            "surprise",
            "pain",
            "contempt",
            "embarrassment",
            "pride",
            "amusement"
        ]
    );
}

/// Bad names, values and files are errors that say what is valid.
#[test]
pub(crate) fn emotion_mistakes_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("set.toml");
    std::fs::write(
        &bad,
        "[[emotion]]\nname = \"awe\"\nholds = [\"nose\"]\ntable = \"\"\"\nawe m8\nvl vs\n\"\"\"\n",
    )
    .unwrap();
    let (out, plot) = (dir.path().join("x.glb"), dir.path().join("p.svg"));
    let table = dir.path().join("table.toml");
    std::fs::write(&table, "[[emotion]]\nname = \"awe\"\nholds = [\"brows\"]\ntable = \"\"\"\nawe m8\nvl vs\nl  s\nm  m\nh  b\nvh huge\n\"\"\"\n").unwrap();
    for (args, says) in [
        (vec!["fmcv", "--emotion", "joy=0.5"], "unknown emotion `joy`; the declared emotions are sadness, happiness, anger, fear, disgust, surprise, pain, contempt"),
        (vec!["fmcv", "--emotion", "pain=2"], "--emotion pain=2: 2 is out of range"),
        (vec!["fmcv", "--emotion", "pain"], "--emotion pain: expected NAME=X"),
        (vec!["fmcv", "--happiness", "0.5", "--emotion", "happiness=0.3"], "happiness is given twice"),
        (vec!["export", "--format", "glb", "--out", out.to_str().unwrap(), "--emotion", "joy=0.5"], "unknown emotion `joy`"),
        (vec!["explain", "--emotion", "pain=0.5", "--plot", plot.to_str().unwrap()], "--plot draws the six emotions' rule collections"),
        (vec!["fmcv", "--emotion", "awe=0.5", "--emotions", bad.to_str().unwrap()], "set.toml:3:9: emotion[0].holds: `nose` is no face region; expected brows, eyes or mouth"),
        (vec!["fmcv", "--emotion", "awe=0.5", "--emotions", table.to_str().unwrap()], "table.toml:10:4: emotion[0].table: unknown contraction term `huge`"),
    ] {
        let o = run(&args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
    assert!(!out.exists() && !plot.exists());
}

/// Pain with anger and disgust close behind: the mixture has a part of
/// the six's blend table beside parts by regions.
const THREE: [&str; 6] = [
    "--emotion",
    "pain=0.5",
    "--anger",
    "0.45",
    "--disgust",
    "0.4",
];

/// `explain` with a declared emotion: every explained muscle's value is
/// its contributions' weighted sum and what `fmcv` shows; pain's brows
/// come from pain's rules; contempt's one-sided smile counts it and
/// happiness half each.
#[test]
pub(crate) fn explain_tells_why_a_declared_emotion_shows() {
    for flags in [
        vec!["--emotion", "pain=0.8"],
        vec!["--emotion", "contempt=0.7", "--happiness", "0.5"],
        vec!["--emotion", "embarrassment=0.6", "--emotion", "anger=0.4"],
        // Cross-fades: pain half in over the ramp, and a blend table of
        // two of the six among the parts.
        vec!["--emotion", "pain=0.2", "--happiness", "0.6"],
        THREE.to_vec(),
    ] {
        let x = json(&[&["explain", "--json"][..], &flags].concat());
        let f = json(&[&["fmcv", "--json"][..], &flags].concat());
        assert_eq!(x["mode"], f["mode"], "{flags:?}");
        assert_eq!(x["emotions"], f["emotions"], "{flags:?}");
        assert_eq!(x["selection"], "smooth");
        let muscles = x["muscles"].as_array().unwrap();
        assert!(!muscles.is_empty(), "{flags:?}");
        for m in muscles {
            let id = m["muscle"].as_str().unwrap();
            let sum = super::fmcv::contributions_sum(m);
            let shown = f["fmcv"][id].as_f64().unwrap();
            assert!(
                (sum.clamp(0.0, 1.0) - shown).abs() < 1e-9,
                "{flags:?} {id}: {sum} vs {shown}"
            );
            assert_eq!(m["value"].as_f64().unwrap(), shown, "{flags:?} {id}");
        }
    }
    let pain = json(&[
        "explain",
        "--json",
        "--emotion",
        "pain=0.8",
        "--muscle",
        "m12",
    ]);
    let c = &pain["muscles"][0]["contributions"];
    assert_eq!(
        (c.as_array().unwrap().len(), c[0]["collection"].as_str()),
        (1, Some("pain"))
    );
    assert!(c[0]["rules"]
        .as_array()
        .unwrap()
        .iter()
        .any(|r| r["when"][0][0] == "pain"));
    assert_eq!(pain["memberships"][0][0], "pain");
    let smile = json(&[
        "explain",
        "--json",
        "--emotion",
        "contempt=0.7",
        "--happiness",
        "0.5",
        "--muscle",
        "m1",
    ]);
    let c = smile["muscles"][0]["contributions"].as_array().unwrap();
    let shares: Vec<(&str, f64)> = c
        .iter()
        .map(|c| {
            (
                c["collection"].as_str().unwrap(),
                c["weight"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(shares, [("contempt", 0.5), ("happiness", 0.5)]);
    // The text says the same.
    let text = stdout(&run_ok(&["explain", "--emotion", "pain=0.8"]));
    assert!(
        text.contains("mode      single (smooth selection)")
            && text.contains("1.000 x pain centroid"),
        "{text}"
    );
    let text = stdout(&run_ok(&[
        "explain",
        "--strict-paper",
        "--emotion",
        "pain=0.8",
    ]));
    assert!(
        text.contains("mode      single (regions selection)"),
        "{text}"
    );
    let x = json(&[&["explain", "--json"][..], &THREE].concat());
    let names: Vec<&str> = x["collections"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["collection"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"blend-anger-disgust") && names.contains(&"pain+anger"),
        "{names:?}"
    );
}

/// Under the smooth selection a declared emotion fades in as it crosses
/// the threshold: no muscle jumps between just below and just above it,
/// and halfway up the ramp the face is between the two ends.
#[test]
pub(crate) fn declared_emotions_fade_in_over_the_threshold() {
    let at = |pain: &str| -> Vec<f64> {
        let v = json(&[
            "fmcv",
            "--json",
            "--happiness",
            "0.6",
            "--emotion",
            &format!("pain={pain}"),
        ]);
        v["fmcv"]
            .as_object()
            .unwrap()
            .values()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (below, above) = (at("0.1"), at("0.1000001"));
    for (a, b) in below.iter().zip(&above) {
        assert!((a - b).abs() < 1e-4, "{below:?} {above:?}");
    }
    let (mid, full) = (at("0.2"), at("0.3"));
    let between = (0..18)
        .filter(|&k| (below[k] - full[k]).abs() > 0.01)
        .all(|k| mid[k] >= below[k].min(full[k]) && mid[k] <= below[k].max(full[k]));
    assert!(between, "{below:?} {mid:?} {full:?}");
    // The hard switch steps instead: contempt takes the mouth from anger
    // as soon as it is above the threshold, where the cross-fade does not.
    let mouth = |strict: bool, contempt: &str| -> f64 {
        let mut args = vec!["fmcv", "--json", "--anger", "0.6"];
        if strict {
            args.push("--strict-paper");
        }
        let c = format!("contempt={contempt}");
        args.extend(["--emotion", &c]);
        json(&args)["fmcv"]["orbicularis_oris"].as_f64().unwrap()
    };
    assert!((mouth(true, "0.1") - mouth(true, "0.1000001")).abs() > 0.1);
    assert!((mouth(false, "0.1") - mouth(false, "0.1000001")).abs() < 1e-4);
}

/// `fmcv --jsonl` takes declared names too: such a line is answered as
/// `fmcv --emotion` answers it, a line of the six as before, and a bad
/// declared line is a located error that lists the declared emotions.
#[test]
pub(crate) fn jsonl_lines_take_declared_names() {
    let o = super::run_stdin(
        &["fmcv", "--jsonl"],
        "{\"happiness\": 0.5}\n{\"pain\": 0.7, \"anger\": 0.3}\n{\"pain\": 0.5, \"joy\": 1}\n",
    );
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    let six = stdout(&super::run_stdin(
        &["fmcv", "--jsonl"],
        "{\"happiness\": 0.5}\n",
    ));
    assert_eq!(lines[0], six.trim_end());
    let cli = stdout(&run_ok(&[
        "fmcv",
        "--emotion",
        "pain=0.7",
        "--anger",
        "0.3",
        "--json",
    ]));
    assert_eq!(lines[1], cli.trim_end());
    assert!(
        lines[2].starts_with(
            "{\"line\":3,\"error\":\"unknown emotion `joy`; the declared emotions are sadness"
        ),
        "{}",
        lines[2]
    );
}

/// The server knows the declared emotions: `/api/emotions` lists them as
/// `emotions list --json` does, `/api/fmcv` answers a body naming one as
/// `fmcv --emotion` does, `/api/render` draws it, and a bad one is a 400.
#[test]
pub(crate) fn the_api_takes_declared_emotions() {
    let s = super::Server::start(&[]);
    let (status, _, list) = s.request(ureq::get(&format!("{}/api/emotions", s.url)), "");
    assert_eq!(status, 200);
    let cli = stdout(&run_ok(&["emotions", "list", "--json"]));
    assert_eq!(String::from_utf8_lossy(&list).trim_end(), cli.trim_end());
    // /api/fmcv and /api/explain answer what `fmcv --json` and `explain
    // --json` print.
    for command in ["fmcv", "explain"] {
        let (status, _, body) =
            s.post(&format!("/api/{command}"), r#"{"pain": 0.7, "anger": 0.3}"#);
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
        let want = stdout(&run_ok(&[
            command,
            "--emotion",
            "pain=0.7",
            "--anger",
            "0.3",
            "--json",
        ]));
        assert_eq!(String::from_utf8_lossy(&body).trim_end(), want.trim_end());
    }
    let (status, _, png) = s.post("/api/render?size=64", r#"{"contempt": 0.9}"#);
    let (_, _, rest) = s.post("/api/render?size=64", "{}");
    assert!(status == 200 && png.starts_with(b"\x89PNG") && png != rest);
    let (status, _, bad) = s.post("/api/fmcv", r#"{"pain": 0.7, "joy": 1}"#);
    assert!(
        status == 400 && String::from_utf8_lossy(&bad).contains("the declared emotions are"),
        "{status}"
    );
    let (status, _, bad) = s.post("/api/explain", r#"{"pain": 2}"#);
    assert!(
        status == 400 && String::from_utf8_lossy(&bad).contains("pain: 2 is out of range"),
        "{status}"
    );
}

/// An emotion set file in `dir` declaring `awe` (the brows), as
/// `awe.toml`.
pub(crate) fn awe_set(dir: &std::path::Path) -> std::path::PathBuf {
    let set = dir.join("awe.toml");
    std::fs::write(
        &set,
        "[[emotion]]\nname = \"awe\"\nholds = [\"brows\"]\ntable = \"\"\"\nawe m8 m9\nvl vs vs\nl s s\nm m m\nh b b\nvh vb vb\n\"\"\"\n",
    )
    .unwrap();
    set
}

/// `serve --emotions FILE` declares the server's set: its emotion is
/// listed and shown; a bad file stops the server with the file's place.
#[test]
pub(crate) fn serve_takes_an_emotion_set() {
    let dir = tempfile::tempdir().unwrap();
    let set = awe_set(dir.path());
    let s = super::Server::start(&["--emotions", set.to_str().unwrap()]);
    let (_, _, list) = s.request(ureq::get(&format!("{}/api/emotions", s.url)), "");
    let v: Value = serde_json::from_slice(&list).unwrap();
    assert_eq!(v.as_array().unwrap().last().unwrap()["name"], "awe");
    let (status, _, body) = s.post("/api/fmcv", r#"{"awe": 0.8}"#);
    let j: Value = serde_json::from_slice(&body).unwrap();
    assert!(
        status == 200 && j["fmcv"]["frontalis_medialis"].as_f64().unwrap() > 0.5,
        "{j}"
    );
    std::fs::write(&set, "[[emotion]]\nname = \"Awe!\"\n").unwrap();
    let o = run(&["serve", "--port", "0", "--emotions", set.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--emotions: ") && stderr(&o).contains("awe.toml:"),
        "{}",
        stderr(&o)
    );
}
