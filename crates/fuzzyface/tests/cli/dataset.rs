//! `fuzzyface dataset`: labelled faces as WebDataset shards, the same
//! samples however the work is split, and clear errors.

use super::{no_panic, run, run_ok, stderr};

/// The files of a tar, by name, in order (ustar, as `dataset` writes it).
fn entries(tar: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let bytes = std::fs::read(tar).unwrap();
    let mut out = Vec::new();
    let mut at = 0;
    while at + 512 <= bytes.len() && bytes[at] != 0 {
        let h = &bytes[at..at + 512];
        let name =
            String::from_utf8(h[..100].iter().take_while(|&&b| b != 0).copied().collect()).unwrap();
        let size = usize::from_str_radix(
            std::str::from_utf8(&h[124..135])
                .unwrap()
                .trim_matches(|c| c == '\0' || c == ' '),
            8,
        )
        .unwrap();
        assert_eq!(&h[257..262], b"ustar", "{name}: a ustar header");
        at += 512;
        out.push((name, bytes[at..at + size].to_vec()));
        at += size.div_ceil(512) * 512;
    }
    out
}

#[test]
pub(crate) fn a_dataset_is_the_same_however_it_is_split() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, parts) = (dir.path().join("whole"), dir.path().join("parts"));
    let args = |out: &std::path::Path, shard: &str| {
        run_ok(&[
            "dataset",
            "--count",
            "10",
            "--seed",
            "42",
            "--size",
            "48",
            "--shard",
            shard,
            "--out",
            out.to_str().unwrap(),
        ]);
    };
    args(&whole, "0/1");
    args(&parts, "0/3");
    args(&parts, "1/3");
    args(&parts, "2/3");
    let all = entries(&whole.join("shard-00000-of-00001.tar"));
    assert_eq!(all.len(), 20);
    let mut split = Vec::new();
    for i in 0..3 {
        split.extend(entries(&parts.join(format!("shard-{i:05}-of-00003.tar"))));
    }
    assert_eq!(split, all, "the samples differ between one shard and three");
    // Twice the same bytes.
    let again = dir.path().join("again");
    args(&again, "0/1");
    assert_eq!(
        std::fs::read(again.join("shard-00000-of-00001.tar")).unwrap(),
        std::fs::read(whole.join("shard-00000-of-00001.tar")).unwrap()
    );
    // Each sample: a PNG of the size asked and a label that says what made it.
    let (name, label) = &all[0];
    assert_eq!(name, "00000000.json");
    let label: serde_json::Value = serde_json::from_slice(label).unwrap();
    for key in [
        "index",
        "esv",
        "style",
        "mode",
        "fmcv",
        "au",
        "arkit",
        "pose",
        "camera",
        "light",
        "background",
    ] {
        assert!(label.get(key).is_some(), "{key} missing: {label}");
    }
    assert_eq!(label["fmcv"].as_object().unwrap().len(), 18);
    assert_eq!(label["arkit"].as_object().unwrap().len(), 52);
    let (name, png) = &all[1];
    assert_eq!(name, "00000000.png");
    let file = dir.path().join("one.png");
    std::fs::write(&file, png).unwrap();
    let img = render::Image::load_png(&file).unwrap();
    assert_eq!((img.width, img.height), (48, 48));
    // The samples vary: modes, styles, backgrounds.
    let labels: Vec<serde_json::Value> = all
        .iter()
        .step_by(2)
        .map(|(_, b)| serde_json::from_slice(b).unwrap())
        .collect();
    let distinct = |k: &str| {
        labels
            .iter()
            .map(|l| l[k].to_string())
            .collect::<std::collections::BTreeSet<_>>()
            .len()
    };
    assert!(
        distinct("mode") >= 2 && distinct("background") >= 8 && distinct("camera") >= 8,
        "{labels:?}"
    );
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(parts.join("shard-00001-of-00003.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        (
            manifest["first"].as_u64(),
            manifest["end"].as_u64(),
            manifest["seed"].as_u64()
        ),
        (Some(3), Some(6), Some(42))
    );
}

#[test]
pub(crate) fn dataset_mistakes_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    for (args, says) in [
        (vec!["--count", "0", "--seed", "1"], "--count"),
        (
            vec!["--count", "10", "--seed", "1", "--shard", "3/3"],
            "expected I/K, shard I of K counted from 0",
        ),
        (
            vec!["--count", "10", "--seed", "1", "--shard", "x"],
            "expected I/K",
        ),
        (
            vec!["--count", "10", "--seed", "1", "--size", "2"],
            "--size",
        ),
    ] {
        let mut a = vec!["dataset"];
        a.extend(&args);
        a.extend(["--out", out.to_str().unwrap()]);
        let o = run(&a);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
    assert!(!out.exists());
    // A file where the directory should be.
    let file = dir.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let o = run(&[
        "dataset",
        "--count",
        "2",
        "--seed",
        "1",
        "--out",
        file.to_str().unwrap(),
    ]);
    no_panic(&o);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("file"), "{}", stderr(&o));
}
