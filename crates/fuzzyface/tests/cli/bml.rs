//! BML blocks on the command line: `bml schedule` and `animate BLOCK.xml`.

use super::{example, json, read_jsonl, run, run_ok, stderr, stdout};

/// `bml schedule`: the table and the JSON give the same times, skipped
/// elements are warnings on stderr at their line and column, and a bad
/// block is a located error with status 2.
#[test]
pub(crate) fn bml_schedule_prints_every_sync_point() {
    let block = example("greeting.xml");
    let o = run_ok(&["bml", "schedule", &block]);
    let table = stdout(&o);
    assert!(
        table.starts_with("block greeting (MERGE): 5 behaviour(s)"),
        "{table}"
    );
    assert!(
        stderr(&o).contains("greeting.xml:15:3: <gesture> skipped"),
        "{}",
        stderr(&o)
    );
    let j = json(&["bml", "schedule", &block, "--json"]);
    let s1 = &j["behaviours"][0];
    assert_eq!(
        (s1["id"].as_str(), s1["element"].as_str()),
        (Some("s1"), Some("speech"))
    );
    let tm1 = s1["sync"]["tm1"].as_f64().unwrap();
    // The nod's stroke and the smile's peak are on the marker.
    let of = |id: &str| {
        j["behaviours"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["id"] == id)
            .unwrap()["sync"]
            .clone()
    };
    assert_eq!(of("nod")["stroke"].as_f64(), Some(tm1));
    assert_eq!(of("joy")["attackPeak"].as_f64(), Some(tm1));
    assert!(table.contains(&format!("tm1 {tm1:.3}")), "{table}");
    assert_eq!(j["warnings"].as_array().unwrap().len(), 1);
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.xml");
    std::fs::write(
        &bad,
        "<bml id=\"b\">\n  <head id=\"h\" lexeme=\"NOD\" start=\"s1:tm1\"/>\n</bml>\n",
    )
    .unwrap();
    let o = run(&["bml", "schedule", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bad.xml:2:29: h.start: refers to `s1`, which is no behaviour"),
        "{}",
        stderr(&o)
    );
}

/// `animate BLOCK.xml`: the frames run to the block's end, the emotion and
/// speech come when the schedule says, a bad block writes nothing, and
/// speech flags are refused (the block speaks for itself).
#[test]
pub(crate) fn animate_realizes_a_block() {
    let dir = tempfile::tempdir().unwrap();
    let block = example("greeting.xml");
    let track = dir.path().join("f.jsonl");
    let gif = dir.path().join("g.gif");
    run_ok(&[
        "animate",
        &block,
        "--fps",
        "10",
        "--size",
        "32",
        "--still",
        "--fmcv-out",
        track.to_str().unwrap(),
        "-o",
        gif.to_str().unwrap(),
    ]);
    let j = json(&["bml", "schedule", &block, "--json"]);
    let end = j["end"].as_f64().unwrap();
    let lines = read_jsonl(&track);
    let last = lines.last().unwrap()["time"].as_f64().unwrap();
    assert!(
        last <= end && last + 0.1 > end,
        "frames to {last} s; the block ends at {end}"
    );
    let num = |l: &serde_json::Value, k: &str, f: &str| l[k][f].as_f64().unwrap();
    let at = |t: f64| {
        lines
            .iter()
            .min_by(|a, b| {
                let d = |l: &serde_json::Value| (l["time"].as_f64().unwrap() - t).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    };
    assert_eq!(num(at(0.0), "displayed", "happiness"), 0.0);
    assert!((num(at(2.0), "displayed", "happiness") - 0.7).abs() < 1e-9);
    assert!(at(1.5)["speech"].as_f64().unwrap() > 0.99);
    assert_eq!(at(0.0)["speech"].as_f64().unwrap(), 0.0);
    // The head nods inside the nod only (--still: no idle motion).
    let nod = &j["behaviours"][2]["sync"];
    let (a, b) = (nod["start"].as_f64().unwrap(), nod["end"].as_f64().unwrap());
    for l in &lines {
        let t = l["time"].as_f64().unwrap();
        if t < a || t > b {
            assert_eq!(num(l, "head", "pitch"), 0.0, "{t}");
        }
    }
    let bad = dir.path().join("bad.xml");
    std::fs::write(
        &bad,
        "<bml id=\"b\"><faceLexeme id=\"f\" lexeme=\"WIGGLE\"/></bml>",
    )
    .unwrap();
    let out = dir.path().join("bad.gif");
    let o = run(&[
        "animate",
        bad.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("bad.xml:1:13: f.lexeme: `WIGGLE` is not one of BML's face lexemes"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = run(&[
        "animate",
        &block,
        "--say",
        "hi",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("speaks in its own <speech>"),
        "{}",
        stderr(&o)
    );
}

/// `export --format vrma --timeline BLOCK.xml`: the block's own speech
/// drives the vowel presets (the text's `ee` and `ih` show), and the file
/// validates.
#[test]
pub(crate) fn a_block_exports_as_a_vrm_animation_with_its_speech() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.vrma");
    run_ok(&[
        "export",
        "--format",
        "vrma",
        "--timeline",
        &example("greeting.xml"),
        "-o",
        out.to_str().unwrap(),
    ]);
    super::exports::validate_gltf(&[&out]);
    let bytes = std::fs::read(&out).unwrap();
    let (j, bin) = super::exports::glb_parts(&bytes);
    let largest = |preset: &str| -> f32 {
        let node = &j["extensions"]["VRMC_vrm_animation"]["expressions"]["preset"][preset]["node"];
        let anim = &j["animations"][0];
        let channel = anim["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| &c["target"]["node"] == node)
            .unwrap();
        let acc = &j["accessors"][anim["samplers"][channel["sampler"].as_u64().unwrap() as usize]
            ["output"]
            .as_u64()
            .unwrap() as usize];
        let view = &j["bufferViews"][acc["bufferView"].as_u64().unwrap() as usize];
        let at = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        (0..acc["count"].as_u64().unwrap() as usize)
            .map(|k| f32::from_le_bytes(bin[at + 12 * k..at + 12 * k + 4].try_into().unwrap()))
            .fold(0.0, f32::max)
    };
    assert!(
        largest("ee") > 0.3 && largest("ih") > 0.3,
        "ee {} ih {}",
        largest("ee"),
        largest("ih")
    );
    assert!(largest("happy") > 0.69 && largest("sad") == 0.0);
}
