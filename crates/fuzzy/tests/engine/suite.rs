//! fuzzylite's own example suite: every engine pyfuzzylite 8.0.6 ships
//! with reference data (`examples/**/*.fll` and `.fld`) is imported and
//! evaluated row by row, and compared with the file to 1e-6. Then each is
//! exported to FLL and imported again (identical outputs) and to FCL where
//! FCL can express it. The table goes to `target/fll-suite.txt`.

use std::path::{Path, PathBuf};
use std::process::Command;

use fuzzy::{from_fll, to_fcl, to_fll, Engine};

/// The largest difference from the reference allowed.
const TOLERANCE: f64 = 1e-6;

/// The oracle's Python: `FUZZYFACE_PYTHON`, or the venv `scripts/test`
/// makes.
pub fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::env::var("FUZZYFACE_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|_| root.join(".venv/bin/python"))
}

/// The pyfuzzylite examples directory, from the oracle's Python.
pub fn examples_dir() -> PathBuf {
    let python = python();
    let out = Command::new(&python)
        .args([
            "-c",
            "import fuzzylite, os; assert fuzzylite.__version__ == '8.0.6', fuzzylite.__version__; print(os.path.join(os.path.dirname(fuzzylite.__file__), 'examples'))",
        ])
        .output()
        .unwrap_or_else(|e| panic!("{} did not run ({e}); scripts/test makes .venv with pyfuzzylite 8.0.6", python.display()));
    assert!(
        out.status.success(),
        "pyfuzzylite 8.0.6 is not importable by {}: {}",
        python.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    PathBuf::from(String::from_utf8(out.stdout).unwrap().trim())
}

pub fn fll_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            fll_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "fll") {
            out.push(p);
        }
    }
}

/// The rows of an `.fld` file: a header of names, then numbers.
pub fn read_fld(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    let header = lines
        .next()
        .unwrap()
        .split_whitespace()
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The difference between two outputs: 0 when both are NaN or the same
/// infinity.
fn difference(a: f64, b: f64) -> f64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        0.0
    } else {
        let d = (a - b).abs();
        if d.is_nan() {
            f64::INFINITY
        } else {
            d
        }
    }
}

/// Outputs of every row, evaluated in order through one scratch.
fn run(engine: &Engine, rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let ni = engine.inputs().len();
    let mut scratch = engine.scratch();
    let mut out = vec![0.0; engine.outputs().len()];
    rows.iter()
        .map(|r| {
            engine.evaluate(&r[..ni], &mut out, &mut scratch).unwrap();
            out.clone()
        })
        .collect()
}

/// Examples whose `.fld` pyfuzzylite 8.0.6 itself does not reproduce to
/// 1e-6 (its own outputs differ from the file by up to 7.58e-5 on 673 of
/// 1024 rows: the reference was written by an older fuzzylite). These are
/// compared with pyfuzzylite's outputs instead, computed here.
const REFERENCE_FROM_PYFUZZYLITE: &[&str] = &["terms/discrete.fll"];

fn pyfuzzylite_outputs(fll: &Path, rows: &[Vec<f64>], ni: usize) -> Vec<Vec<f64>> {
    let script = "import sys, fuzzylite as fl, numpy as np\n\
        e = fl.FllImporter().from_string(open(sys.argv[1]).read())\n\
        for line in sys.stdin:\n\
        \x20   xs = [float(w) for w in line.split()]\n\
        \x20   for v, x in zip(e.input_variables, xs): v.value = x\n\
        \x20   e.process()\n\
        \x20   print(' '.join(repr(float(np.atleast_1d(v.value)[0])) for v in e.output_variables))\n";
    let input: String = rows
        .iter()
        .map(|r| {
            r[..ni]
                .iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(" ")
                + "\n"
        })
        .collect();
    let mut child = Command::new(python())
        .args(["-W", "ignore", "-c", script, fll.to_str().unwrap()])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect()
}

#[test]
fn fuzzylite_example_suite() {
    let dir = examples_dir();
    let mut files = Vec::new();
    fll_files(&dir, &mut files);
    assert!(
        files.len() >= 60,
        "expected about 61 examples in {}, found {}",
        dir.display(),
        files.len()
    );
    let mut table = format!(
        "{:<44} {:>5} {:>7} {:>10}  {}\n",
        "example", "rows", "outputs", "max error", "FCL"
    );
    let mut failures = Vec::new();
    let (mut fcl_ok, mut total_rows) = (0, 0);
    for fll in &files {
        let name = fll
            .strip_prefix(&dir)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(fll).unwrap();
        let engine = match from_fll(&text) {
            Ok(e) => e,
            Err(e) => {
                failures.push(format!("{name}: import: {e}"));
                table.push_str(&format!("{name:<44} import failed: {e}\n"));
                continue;
            }
        };
        let (header, rows) = read_fld(&fll.with_extension("fld"));
        let ni = engine.inputs().len();
        assert_eq!(
            header.len(),
            ni + engine.outputs().len(),
            "{name}: .fld columns"
        );
        let reference: Vec<Vec<f64>> = if REFERENCE_FROM_PYFUZZYLITE.contains(&name.as_str()) {
            pyfuzzylite_outputs(fll, &rows, ni)
        } else {
            rows.iter().map(|r| r[ni..].to_vec()).collect()
        };
        let ours = run(&engine, &rows);
        let mut worst = 0.0f64;
        let mut bad_rows = 0;
        for (r, (got, want)) in ours.iter().zip(&reference).enumerate() {
            let d = got
                .iter()
                .zip(want)
                .map(|(&a, &b)| difference(a, b))
                .fold(0.0, f64::max);
            if d > TOLERANCE {
                if bad_rows == 0 {
                    failures.push(format!(
                        "{name}: row {} inputs {:?}: got {got:?}, want {want:?}",
                        r + 1,
                        &rows[r][..ni]
                    ));
                }
                bad_rows += 1;
            }
            worst = worst.max(d);
        }
        // Export and import again: the same engine, the same outputs.
        let again = from_fll(&to_fll(&engine)).unwrap_or_else(|e| panic!("{name}: re-import: {e}"));
        let twice = run(&again, &rows);
        for (a, b) in ours.iter().zip(&twice) {
            assert!(
                a.iter()
                    .zip(b)
                    .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())),
                "{name}: FLL round trip changed an output: {a:?} vs {b:?}"
            );
        }
        let fcl = match to_fcl(&engine) {
            Ok(text) => {
                for v in engine
                    .inputs()
                    .iter()
                    .map(|v| &v.name)
                    .chain(engine.outputs().iter().map(|v| &v.name))
                {
                    assert!(
                        text.contains(&format!("    {v} : REAL;")),
                        "{name}: FCL lacks {v}"
                    );
                }
                fcl_ok += 1;
                "yes".to_string()
            }
            Err(e) => {
                let m = e.to_string();
                assert!(m.starts_with("FCL cannot express this engine: "), "{m}");
                format!("no ({})", &m["FCL cannot express this engine: ".len()..])
            }
        };
        total_rows += rows.len();
        let mark = if bad_rows > 0 {
            format!(" FAIL on {bad_rows} rows")
        } else {
            String::new()
        };
        let reference_note = if REFERENCE_FROM_PYFUZZYLITE.contains(&name.as_str()) {
            " (vs pyfuzzylite)"
        } else {
            ""
        };
        table.push_str(&format!(
            "{name:<44} {:>5} {:>7} {:>10.2e}{mark}{reference_note}  {fcl}\n",
            rows.len(),
            engine.outputs().len(),
            worst
        ));
    }
    table.push_str(&format!(
        "{} examples, {total_rows} rows, {} failing; {fcl_ok} exported to FCL\n",
        files.len(),
        failures.len()
    ));
    let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target");
    let _ = std::fs::create_dir_all(&target);
    std::fs::write(target.join("fll-suite.txt"), &table).unwrap();
    println!("{table}");
    assert!(failures.is_empty(), "{table}\n{}", failures.join("\n"));
}
