//! Every evaluation path gives the same numbers: each engine of
//! fuzzylite's example suite (and, for the integral defuzzifiers, the same
//! engine with the exact centroid) is evaluated with every combination of
//! [`fuzzy::Paths`] (the fast Mamdani path or the general one, the flat
//! loop of weighted engines, the exact centroid's pairwise overlaps or its
//! envelope, sampled centroids in closed form or point by point, the terms
//! tabulated or evaluated) on the `.fld` reference rows, and every output
//! must equal the unrestricted engine's to rounding.

use fuzzy::{from_fll, Defuzzifier, Engine, Integration, Paths};

use super::suite::{examples_dir, fll_files, read_fld};

/// Every combination of the five switches.
fn combinations() -> Vec<Paths> {
    (0u32..32)
        .map(|bits| Paths {
            fast: bits & 1 != 0,
            flat: bits & 2 != 0,
            overlaps: bits & 4 != 0,
            closed_form: bits & 8 != 0,
            tables: bits & 16 != 0,
        })
        .collect()
}

/// The outputs of `engine` on `rows`, in order, with one scratch (so
/// `lock-previous` and the previous values functions read carry over).
fn outputs(engine: &Engine, rows: &[Vec<f64>]) -> Vec<f64> {
    let mut scratch = engine.scratch();
    let mut out = vec![0.0; engine.outputs().len()];
    let mut all = Vec::new();
    for row in rows {
        engine.evaluate(row, &mut out, &mut scratch).unwrap();
        all.extend_from_slice(&out);
    }
    all
}

fn same(a: f64, b: f64, range: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= 1e-9 * range.max(1.0)
}

#[test]
fn every_path_gives_the_same_numbers() {
    let mut files = Vec::new();
    fll_files(&examples_dir(), &mut files);
    assert!(files.len() > 50, "{} example engines", files.len());
    let (mut engines, mut compared, mut fast) = (0, 0usize, 0);
    for path in &files {
        let fld = path.with_extension("fld");
        if !fld.exists() {
            continue;
        }
        let base = from_fll(&std::fs::read_to_string(path).unwrap()).unwrap();
        let (header, rows) = read_fld(&fld);
        let ni = base.inputs().len();
        assert!(header.len() >= ni, "{}", path.display());
        let rows: Vec<Vec<f64>> = rows.iter().take(48).map(|r| r[..ni].to_vec()).collect();
        let mut variants = vec![("as written", base.clone())];
        if base.outputs().iter().all(|o| o.defuzzifier.is_integral()) {
            let exact = Defuzzifier::Centroid(Integration::Exact);
            if let Ok(e) = base.with_defuzzifier(exact) {
                variants.push(("exact centroid", e));
            }
        }
        for (what, engine) in variants {
            engines += 1;
            // The restriction takes effect: a fast engine leaves the fast path.
            if engine.is_fast() {
                fast += 1;
                assert!(!engine.with_paths(Paths::NONE).is_fast());
            }
            let want = outputs(&engine, &rows);
            for paths in combinations() {
                let got = outputs(&engine.with_paths(paths), &rows);
                for (k, (a, b)) in want.iter().zip(&got).enumerate() {
                    let o = &engine.outputs()[k % engine.outputs().len()];
                    assert!(
                        same(*a, *b, o.max - o.min),
                        "{} ({what}), {paths:?}, row {}, output `{}`: {b} where every path on gives {a}",
                        path.display(),
                        k / engine.outputs().len() + 1,
                        o.name
                    );
                    compared += 1;
                }
            }
        }
    }
    assert!(engines > 50, "{engines} engines compared");
    assert!(fast > 10, "{fast} of the engines take the fast path");
    eprintln!("{engines} engines ({fast} fast) x 32 path sets: {compared} outputs equal");
}

/// [`Engine::rows_are_independent`] holds what it says: each example
/// engine it calls independent gives, on its `.fld` rows, the same bits
/// whether the rows run in order through one scratch, or each through a
/// fresh scratch in reverse order (as threads splitting the rows would).
/// The engines with `lock-previous` outputs are not called independent.
#[test]
fn independent_rows_give_the_same_bits_in_any_order() {
    let mut files = Vec::new();
    fll_files(&examples_dir(), &mut files);
    let (mut independent, mut dependent) = (0, Vec::new());
    for path in &files {
        let fld = path.with_extension("fld");
        if !fld.exists() {
            continue;
        }
        let engine = from_fll(&std::fs::read_to_string(path).unwrap()).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !engine.rows_are_independent() {
            assert!(
                engine.outputs().iter().any(|v| v.lock_previous)
                    || std::fs::read_to_string(path)
                        .unwrap()
                        .contains(" Function "),
                "{name}: called dependent without lock-previous or a function"
            );
            dependent.push(name);
            continue;
        }
        independent += 1;
        let (_, rows) = read_fld(&fld);
        let ni = engine.inputs().len();
        let rows: Vec<Vec<f64>> = rows.iter().take(200).map(|r| r[..ni].to_vec()).collect();
        let in_order = outputs(&engine, &rows);
        let no = engine.outputs().len();
        for (r, row) in rows.iter().enumerate().rev() {
            let mut out = vec![0.0; no];
            engine
                .evaluate(row, &mut out, &mut engine.scratch())
                .unwrap();
            let want = &in_order[r * no..(r + 1) * no];
            assert!(
                out.iter()
                    .zip(want)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{name} row {r}: {out:?} alone, {want:?} in order"
            );
        }
    }
    assert!(independent > 40, "{independent} independent engines");
    assert!(
        dependent.iter().any(|n| n == "approximation.fll"),
        "lock-previous engines must run in order: {dependent:?}"
    );
}
