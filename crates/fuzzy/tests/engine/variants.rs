//! The parts of the FLL language fuzzylite's examples leave out, checked
//! against pyfuzzylite 8.0.6 on one engine in many variants: every t-norm
//! as conjunction and implication, every s-norm as disjunction and
//! aggregation (of a Mamdani and a Takagi-Sugeno output), every activation
//! method, every integral defuzzifier, both weighted ones, every hedge in
//! antecedents and consequents, `any`, locks, a disabled block, chaining
//! through an output, and Constant, Linear and Function terms.

use std::io::Write;
use std::process::{Command, Stdio};

use fuzzy::from_fll;

const TEMPLATE: &str = "Engine: variant
InputVariable: a
  enabled: true
  range: 0.0 1.0
  lock-range: {LOCK_IN}
  term: lo Triangle -0.5 0.0 0.6
  term: mid Gaussian 0.5 0.2
  term: hi Ramp 0.4 1.0
InputVariable: b
  enabled: true
  range: 0.0 1.0
  lock-range: false
  term: lo ZShape 0.0 0.7
  term: hi SShape 0.3 1.0
OutputVariable: y
  enabled: true
  range: 0.0 1.0
  lock-range: {LOCK_OUT}
  aggregation: {AGG}
  defuzzifier: {DEFUZZ}
  default: nan
  lock-previous: {LOCK_PREV}
  term: small Triangle 0.0 0.25 0.5
  term: medium Bell 0.5 0.15 2.0
  term: large Trapezoid 0.5 0.75 1.0 1.0
OutputVariable: z
  enabled: true
  range: 0.0 10.0
  lock-range: false
  aggregation: {ZAGG}
  defuzzifier: {ZDEFUZZ}
  default: nan
  lock-previous: false
  term: low Constant 1.0
  term: lin Linear 2.0 3.0 0.5
  term: f Function a * b + 1
RuleBlock: first
  enabled: true
  conjunction: {CONJ}
  disjunction: {DISJ}
  implication: {IMP}
  activation: {ACT}
  rule: if a is {H1}lo and b is hi then y is small
  rule: if a is mid or b is lo then y is {H2}medium
  rule: if a is hi then y is large and z is lin
  rule: if a is not lo and b is somewhat hi then z is low with 0.7
  rule: if (a is lo or a is hi) and b is any then z is f
RuleBlock: second
  enabled: {BLOCK2}
  conjunction: {CONJ}
  disjunction: {DISJ}
  implication: {IMP}
  activation: General
  rule: if y is large and a is seldom mid then z is low
";

const BASE: [(&str, &str); 15] = [
    ("LOCK_IN", "false"),
    ("LOCK_OUT", "false"),
    ("LOCK_PREV", "false"),
    ("AGG", "Maximum"),
    ("DEFUZZ", "Centroid 500"),
    ("ZAGG", "none"),
    ("ZDEFUZZ", "WeightedAverage"),
    ("CONJ", "Minimum"),
    ("DISJ", "Maximum"),
    ("IMP", "Minimum"),
    ("ACT", "General"),
    ("H1", ""),
    ("H2", ""),
    ("BLOCK2", "true"),
    ("", ""),
];

fn variants() -> Vec<(String, String)> {
    let mut changes: Vec<(&str, &str)> = vec![("", "")];
    let tnorms = [
        "Minimum",
        "AlgebraicProduct",
        "BoundedDifference",
        "DrasticProduct",
        "EinsteinProduct",
        "HamacherProduct",
        "NilpotentMinimum",
    ];
    let snorms = [
        "Maximum",
        "AlgebraicSum",
        "BoundedSum",
        "DrasticSum",
        "EinsteinSum",
        "HamacherSum",
        "NilpotentMaximum",
        "NormalizedSum",
        "UnboundedSum",
    ];
    for t in tnorms {
        changes.push(("CONJ", t));
        changes.push(("IMP", t));
    }
    for s in snorms {
        changes.push(("DISJ", s));
        changes.push(("AGG", s));
        changes.push(("ZAGG", s));
    }
    for a in [
        "First 2 0.1",
        "Last 2 0.0",
        "Highest 2",
        "Lowest 2",
        "Proportional",
        "Threshold >= 0.3",
        "Threshold < 0.5",
        "Threshold != 0.0",
    ] {
        changes.push(("ACT", a));
    }
    for d in [
        "Bisector 300",
        "MeanOfMaximum 300",
        "SmallestOfMaximum 300",
        "LargestOfMaximum 300",
        "Centroid 77",
    ] {
        changes.push(("DEFUZZ", d));
    }
    for d in [
        "WeightedSum",
        "WeightedAverage TakagiSugeno",
        "WeightedSum TakagiSugeno",
    ] {
        changes.push(("ZDEFUZZ", d));
    }
    for h in ["very ", "extremely ", "seldom ", "somewhat ", "not very "] {
        changes.push(("H1", h));
    }
    for h in ["very ", "not ", "extremely seldom "] {
        changes.push(("H2", h));
    }
    changes.extend([
        ("LOCK_PREV", "true"),
        ("LOCK_IN", "true"),
        ("LOCK_OUT", "true"),
        ("BLOCK2", "false"),
    ]);
    changes
        .into_iter()
        .map(|(key, value)| {
            let mut text = TEMPLATE.to_string();
            for (k, v) in BASE.iter().filter(|b| !b.0.is_empty()) {
                let v = if *k == key { value } else { v };
                text = text.replace(&format!("{{{k}}}"), v);
            }
            let label = if key.is_empty() {
                "base".to_string()
            } else {
                format!("{key}={value}")
            };
            (label, text)
        })
        .collect()
}

/// Evaluates every engine on `rows` with pyfuzzylite, in one process.
fn pyfuzzylite(engines: &[String], rows: &[[f64; 2]]) -> Vec<Vec<Vec<f64>>> {
    let script = r#"
import sys, json, fuzzylite as fl, numpy as np
job = json.load(sys.stdin)
out = []
for text in job["engines"]:
    e = fl.FllImporter().from_string(text)
    res = []
    for row in job["rows"]:
        for v, x in zip(e.input_variables, row): v.value = x
        e.process()
        res.append([repr(float(np.atleast_1d(v.value)[0])) for v in e.output_variables])
    out.append(res)
json.dump(out, sys.stdout)
"#;
    let job = format!(
        "{{\"engines\": [{}], \"rows\": [{}]}}",
        engines
            .iter()
            .map(|e| format!("{:?}", e))
            .collect::<Vec<_>>()
            .join(","),
        rows.iter()
            .map(|r| format!("[{:?}, {:?}]", r[0], r[1]))
            .collect::<Vec<_>>()
            .join(",")
    );
    let mut child = Command::new(super::suite::python())
        .args(["-W", "ignore", "-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the pyfuzzylite oracle runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(job.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "pyfuzzylite failed");
    let text = String::from_utf8(out.stdout).unwrap();
    // [[["0.5", "nan"], ...], ...]: numbers as Python reprs in strings.
    let parsed: Vec<Vec<Vec<String>>> = parse_nested(&text);
    parsed
        .into_iter()
        .map(|e| {
            e.into_iter()
                .map(|r| r.iter().map(|s| s.parse::<f64>().unwrap()).collect())
                .collect()
        })
        .collect()
}

/// A minimal reader for a JSON array of arrays of arrays of strings.
fn parse_nested(text: &str) -> Vec<Vec<Vec<String>>> {
    let mut out: Vec<Vec<Vec<String>>> = Vec::new();
    let mut depth = 0;
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        match c {
            '[' => {
                depth += 1;
                match depth {
                    2 => out.push(Vec::new()),
                    3 => out.last_mut().unwrap().push(Vec::new()),
                    _ => {}
                }
            }
            ']' => depth -= 1,
            '"' => {
                let s: String = chars.by_ref().take_while(|&c| c != '"').collect();
                out.last_mut().unwrap().last_mut().unwrap().push(s);
            }
            _ => {}
        }
    }
    out
}

#[test]
fn language_variants_match_pyfuzzylite() {
    let variants = variants();
    let grid: Vec<f64> = (0..8).map(|k| -0.2 + 0.2 * k as f64).collect();
    let rows: Vec<[f64; 2]> = grid
        .iter()
        .flat_map(|&a| grid.iter().map(move |&b| [a, b]))
        .collect();
    let texts: Vec<String> = variants.iter().map(|v| v.1.clone()).collect();
    let reference = pyfuzzylite(&texts, &rows);
    let mut failures = Vec::new();
    for ((label, text), want) in variants.iter().zip(&reference) {
        let engine = from_fll(text).unwrap_or_else(|e| panic!("{label}: {e}"));
        let mut scratch = engine.scratch();
        let mut got = [0.0; 2];
        let mut worst = 0.0f64;
        for (row, w) in rows.iter().zip(want) {
            engine.evaluate(row, &mut got, &mut scratch).unwrap();
            for (&g, &w) in got.iter().zip(w) {
                let d = if g == w || (g.is_nan() && w.is_nan()) {
                    0.0
                } else {
                    (g - w).abs()
                };
                worst = worst.max(if d.is_nan() { f64::INFINITY } else { d });
                if (d.is_nan() || d > 1e-9) && failures.len() < 20 {
                    failures.push(format!("{label}: inputs {row:?}: got {got:?}, want {w:?}"));
                }
            }
        }
        println!("{label:<40} max error {worst:.2e}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
