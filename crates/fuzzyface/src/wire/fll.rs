//! `fll eval`'s JSON rows: one object per row, the inputs then the
//! outputs by name, each number as Rust's `{:?}` prints an `f64` (the
//! shortest digits that read back to it), a non-finite one as `null`.
//!
//! [`RowWriter`] writes them for a stream of rows: the keys are escaped by
//! serde once, and each row is appended without an allocation. The tests
//! compare it with the same rows serialized by serde.

/// Writes rows of fixed names as serde would serialize them (the tests'
/// `row`).
pub struct RowWriter {
    /// Per column, `"name":` (with `{` or `,` before it).
    keys: Vec<String>,
}

impl RowWriter {
    pub fn new<'a>(names: impl Iterator<Item = &'a str>) -> RowWriter {
        let keys = names
            .enumerate()
            .map(|(k, name)| {
                let quoted = serde_json::to_string(name).expect("a name serializes");
                format!("{}{quoted}:", if k == 0 { '{' } else { ',' })
            })
            .collect();
        RowWriter { keys }
    }

    /// Appends the row of `values` (one per name) to `out`, no newline.
    pub fn write(&self, out: &mut String, values: impl Iterator<Item = f64>) {
        for (key, x) in self.keys.iter().zip(values) {
            out.push_str(key);
            if x.is_finite() {
                fuzzy::write_number(out, x);
            } else {
                out.push_str("null");
            }
        }
        out.push_str(if self.keys.is_empty() { "{}" } else { "}" });
    }
}

#[cfg(test)]
mod tests {
    use serde_json::value::RawValue;

    use super::super::Entries;
    use super::RowWriter;

    /// A row, keyed by variable name.
    type RowJson<'a> = Entries<&'a str, Option<Box<RawValue>>>;

    /// The row of `names` and `values`, as one line of JSON (no newline).
    fn row<'a>(names: impl Iterator<Item = &'a str>, values: impl Iterator<Item = f64>) -> String {
        let row: RowJson = Entries(
            names
                .zip(values)
                .map(|(name, x)| {
                    let number = x.is_finite().then(|| {
                        RawValue::from_string(format!("{x:?}")).expect("a float is a JSON number")
                    });
                    (name, number)
                })
                .collect(),
        );
        serde_json::to_string(&row).expect("the row serializes")
    }

    #[test]
    fn the_writer_writes_what_serde_writes() {
        let names = ["a", "b \"q\"", "ünï", "tab\t"];
        let w = RowWriter::new(names.iter().copied());
        for values in [
            [0.5, f64::NAN, 1e-9, -0.0],
            [1e308, f64::INFINITY, 3.0, 0.1 + 0.2],
        ] {
            let mut out = String::from("x");
            w.write(&mut out, values.iter().copied());
            assert_eq!(out[1..], row(names.iter().copied(), values.iter().copied()));
        }
        let mut out = String::new();
        RowWriter::new(std::iter::empty()).write(&mut out, std::iter::empty());
        assert_eq!(out, row(std::iter::empty(), std::iter::empty()));
    }
}
