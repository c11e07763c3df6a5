//! The oracle.

use super::{
    run_ok, run_stdin, stderr, stdout, workspace, BTreeMap, Command, Output, PathBuf, Value,
    EMOTIONS,
};

/// SplitMix64, enough for reproducible test data.
pub(crate) struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// In (lo, hi], with the upper edge itself now and then.
    fn above(&mut self, lo: f64, hi: f64) -> f64 {
        if self.next() < 0.05 {
            return hi;
        }
        let v = lo + (hi - lo) * self.next();
        if v <= lo {
            hi
        } else {
            v
        }
    }
}

/// ESVs spread over every collection: per single emotion and per pair, with
/// the other emotions at or below the threshold, or (blends) strong third
/// emotions that stay below the pair.
pub(crate) fn oracle_esvs(per_collection: usize) -> Vec<[f64; 6]> {
    let mut rng = Rng(20011);
    let mut out = Vec::new();
    for e in 0..6 {
        for _ in 0..per_collection {
            let mut v = [0.0; 6];
            for (i, x) in v.iter_mut().enumerate() {
                *x = if i == e {
                    rng.above(0.1, 1.0)
                } else if rng.next() < 0.3 {
                    0.0
                } else {
                    0.1 * rng.next()
                };
            }
            out.push(v);
        }
    }
    for a in 0..6 {
        for b in a + 1..6 {
            for _ in 0..per_collection {
                let mut v = [0.0; 6];
                v[a] = rng.above(0.1, 1.0);
                v[b] = rng.above(0.1, 1.0);
                let floor = v[a].min(v[b]);
                for (i, x) in v.iter_mut().enumerate() {
                    if i != a && i != b {
                        *x = if rng.next() < 0.5 {
                            0.0
                        } else {
                            floor * 0.99 * rng.next()
                        };
                    }
                }
                out.push(v);
            }
        }
    }
    out
}

pub(crate) fn esv_line(v: &[f64; 6]) -> String {
    let fields: Vec<String> = EMOTIONS
        .iter()
        .zip(v)
        .filter(|(_, x)| **x != 0.0)
        .map(|(e, x)| format!("\"{e}\":{x:?}"))
        .collect();
    format!("{{{}}}\n", fields.join(","))
}

pub(crate) fn python() -> PathBuf {
    let p = std::env::var_os("FUZZYFACE_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join(".venv/bin/python"));
    assert!(
        p.exists(),
        "the pyfuzzylite oracle needs a Python with pyfuzzylite==8.0.6 at {} (scripts/test creates .venv; or set FUZZYFACE_PYTHON)",
        p.display()
    );
    p
}

#[test]
pub(crate) fn pyfuzzylite_oracle_agrees_on_every_collection() {
    let dir = tempfile::tempdir().unwrap();
    let fll = dir.path().join("fll");
    run_ok(&[
        "rules",
        "export",
        "--format",
        "fll",
        "--defuzz",
        "sampled:1000",
        "--out",
        fll.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_dir(&fll).unwrap().count(), 21);

    let esvs = oracle_esvs(500);
    assert!(esvs.len() >= 10_000);
    let input: String = esvs.iter().map(esv_line).collect();
    let parse = |o: Output| -> Vec<Value> {
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    // The oracle checks the rule collections, so each ESV goes to exactly
    // one: the paper's hard mode switch.
    let sampled = parse(run_stdin(
        &[
            "fmcv",
            "--jsonl",
            "--strict-paper",
            "--defuzz",
            "sampled:1000",
        ],
        &input,
    ));
    let exact = parse(run_stdin(&["fmcv", "--jsonl", "--strict-paper"], &input));
    assert_eq!(sampled.len(), esvs.len());

    // Group the rule inputs by the collection the mode selection chose.
    let mut job: BTreeMap<String, Vec<Vec<f64>>> = BTreeMap::new();
    let mut index: Vec<(String, usize)> = Vec::new();
    for (v, r) in esvs.iter().zip(&sampled) {
        let emotions: Vec<&str> = r["emotions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e.as_str().unwrap())
            .collect();
        let stem = match r["mode"].as_str().unwrap() {
            "single" => format!("single-{}", emotions[0]),
            "blend" => format!("blend-{}-{}", emotions[0], emotions[1]),
            m => panic!("unexpected mode {m} for {v:?}"),
        };
        let inputs: Vec<f64> = emotions
            .iter()
            .map(|e| v[EMOTIONS.iter().position(|x| x == e).unwrap()])
            .collect();
        let rows = job.entry(stem.clone()).or_default();
        index.push((stem, rows.len()));
        rows.push(inputs);
    }
    assert_eq!(
        job.len(),
        21,
        "every collection is exercised: {:?}",
        job.keys().collect::<Vec<_>>()
    );

    let job_path = dir.path().join("job.json");
    let out_path = dir.path().join("out.json");
    std::fs::write(&job_path, serde_json::to_string(&job).unwrap()).unwrap();
    let script = workspace().join("scripts/oracle/pyfuzzylite_eval.py");
    let o = Command::new(python())
        .arg(&script)
        .arg(&fll)
        .arg(&job_path)
        .arg(&out_path)
        .output()
        .unwrap();
    assert!(o.status.success(), "pyfuzzylite failed: {}", stderr(&o));
    let reference: BTreeMap<String, Vec<Vec<f64>>> =
        serde_json::from_str(&std::fs::read_to_string(&out_path).unwrap()).unwrap();

    let muscles: Vec<String> = sampled[0]["fmcv"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    assert_eq!(muscles.len(), 18);
    let (mut worst_sampled, mut worst_exact) = (0.0f64, 0.0f64);
    for (i, (stem, row)) in index.iter().enumerate() {
        let want = &reference[stem][*row];
        for (m, muscle) in muscles.iter().enumerate() {
            // fuzzyface clamps the defuzzified value to [0, 1] (the
            // engine's universe is wider); apply the same to the oracle.
            let w = want[m].clamp(0.0, 1.0);
            let s = sampled[i]["fmcv"][muscle].as_f64().unwrap();
            let x = exact[i]["fmcv"][muscle].as_f64().unwrap();
            assert!(
                (s - w).abs() <= 1e-9,
                "{stem} {:?} {muscle}: sampled {s} vs pyfuzzylite {w}",
                esvs[i]
            );
            assert!(
                (x - w).abs() <= 2e-5,
                "{stem} {:?} {muscle}: exact {x} vs pyfuzzylite {w}",
                esvs[i]
            );
            worst_sampled = worst_sampled.max((s - w).abs());
            worst_exact = worst_exact.max((x - w).abs());
        }
    }
    eprintln!("{} ESVs: max |sampled - pyfuzzylite| = {worst_sampled:e}, max |exact - pyfuzzylite| = {worst_exact:e}", esvs.len());
}
