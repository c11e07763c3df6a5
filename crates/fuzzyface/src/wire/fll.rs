//! `fll eval`'s JSON rows: one object per row, the inputs then the
//! outputs by name, each number as Rust's `{:?}` prints an `f64` (the
//! shortest digits that read back to it), a non-finite one as `null`.

use serde_json::value::RawValue;

use super::Entries;

/// A row, keyed by variable name.
pub type RowJson<'a> = Entries<&'a str, Option<Box<RawValue>>>;

/// The row of `names` and `values`, as one line of JSON (no newline).
pub fn row<'a>(names: impl Iterator<Item = &'a str>, values: impl Iterator<Item = f64>) -> String {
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
