//! The paper's Tables 2 and 3 stand verbatim, and a row firing alone gives its terms' centroids.

use super::system;
use expression::{Emotion, Muscle, RuleBase, TableKind};
use fuzzy::Shape;
use Emotion::{Fear, Sadness};

// ---- the paper's tables -------------------------------------------------------

pub(crate) fn cells(rb: &RuleBase, kind: TableKind) -> (Vec<String>, Vec<Vec<String>>) {
    let t = rb.table(kind);
    let header = t.columns().iter().map(|m| m.column()).collect();
    let rows = t
        .rows()
        .iter()
        .map(|r| {
            r.intensity()
                .iter()
                .map(|&i| rb.sets().intensity().terms()[i].name.clone())
                .chain(r.cells().iter().map(|&c| {
                    let n = &rb.sets().contraction().terms()[c].name;
                    if n == "none" {
                        "-".to_string()
                    } else {
                        n.clone()
                    }
                }))
                .collect()
        })
        .collect();
    (header, rows)
}

pub(crate) fn split(s: &str) -> Vec<String> {
    s.split_whitespace().map(str::to_string).collect()
}

/// Paper Table 2 (sadness), as printed (its legend's typos aside: the
/// contraction terms are vs, s, m, b, vb).
const TABLE_2: &str = "\
vl vs vs vs vs vs - -
l  s  s  s  s  s  vs -
m  m  m  m  m  m  s  -
h  b  b  b  b  b  m  m
vh vb vb vb vb vb m  b";

/// The printed rows of paper Table 3 (sadness + fear).
const TABLE_3: &str = "\
vl vl vs vs vs vs vs - vs vs vs
vl l  vs vs vs vs vs - s  s  s
m  l  m  m  m  m  s  vs s  s  s";

#[test]
pub(crate) fn table_2_stands_verbatim() {
    let rb = RuleBase::embedded();
    let (header, rows) = cells(&rb, TableKind::Single(Sadness));
    assert_eq!(header, split("m8 m12 m13 m14 m17 m16 m3"));
    let want: Vec<Vec<String>> = TABLE_2.lines().map(split).collect();
    assert_eq!(rows, want);
}

#[test]
pub(crate) fn table_3_printed_rows_stand_verbatim() {
    let rb = RuleBase::embedded();
    let (header, rows) = cells(&rb, TableKind::Blend(Sadness, Fear));
    let paper_cols = split("m8 m12 m13 m14 m17 m16 m3 m4 m5");
    assert_eq!(
        header[..9],
        paper_cols[..],
        "the paper's columns come first, in its order"
    );
    for want in TABLE_3.lines().map(split) {
        let row = rows
            .iter()
            .find(|r| r[..2] == want[..2])
            .expect("row present");
        assert_eq!(row[..11], want[..], "row {:?}", &want[..2]);
    }
}

/// The centroid of a whole symmetric or asymmetric triangle is (a+b+c)/3.
pub(crate) fn term_centroid(rb: &RuleBase, name: &str) -> f64 {
    let t = &rb.sets().contraction().terms()[rb.sets().contraction().term_index(name).unwrap()];
    match t.shape {
        Shape::Triangle { a, b, c } => (a + b + c) / 3.0,
        ref s => panic!("test expects triangles, found {s:?}"),
    }
}

/// The peak of an intensity term: where only its row fires.
pub(crate) fn peak(rb: &RuleBase, name: &str) -> f64 {
    match rb.sets().intensity().terms()[rb.sets().intensity().term_index(name).unwrap()].shape {
        Shape::Triangle { b, .. } => b,
        ref s => panic!("test expects triangles, found {s:?}"),
    }
}

pub(crate) fn check_row_fires_alone(kind: TableKind, want: &str) {
    let rb = RuleBase::embedded();
    let s = system();
    let engine = s.engine(kind);
    let k = kind.emotions().len();
    let (header, _) = cells(&rb, kind);
    for row in want.lines().map(split) {
        let inputs: Vec<f64> = row[..k].iter().map(|t| peak(&rb, t)).collect();
        // Only this row fires at these inputs.
        for (i, &x) in inputs.iter().enumerate() {
            let fired = rb
                .sets()
                .intensity()
                .terms()
                .iter()
                .filter(|t| t.membership(x) > 0.0)
                .count();
            assert_eq!(fired, 1, "input {i} = {x} fires one term");
        }
        let out = engine.evaluate_vec(&inputs).unwrap();
        for (col, cell) in header.iter().zip(&row[k..]) {
            let m = Muscle::parse(col).unwrap();
            let want = if cell == "-" {
                0.0
            } else {
                term_centroid(&rb, cell)
            };
            let got = out[m.index()].clamp(0.0, 1.0);
            assert!(
                (got - want).abs() < 1e-12,
                "{kind:?} row {:?} {col}: {got} != centroid of {cell} = {want}",
                &row[..k]
            );
        }
    }
}

#[test]
pub(crate) fn a_row_firing_alone_gives_the_centroids_of_its_terms() {
    check_row_fires_alone(TableKind::Single(Sadness), TABLE_2);
    check_row_fires_alone(TableKind::Blend(Sadness, Fear), TABLE_3);
}
