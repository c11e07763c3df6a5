//! FLD rows, as fuzzylite's importer and exporter keep them: a first
//! line of variable names (optional on input: without it the columns are
//! the inputs in order), then whitespace-separated numbers, `#` starting
//! a comment. Numbers are written in Rust's shortest round-trip form
//! (`nan` for NaN), as FLL writes them.

use crate::text::number;
use crate::Engine;

/// Reads FLD rows for an engine, learning the column layout from the
/// first row (a header of names, or numbers in input order).
#[derive(Debug, Clone, Default)]
pub struct FldReader {
    /// `columns[k]`: the input column `k` fills, or None (an output column).
    columns: Vec<Option<usize>>,
}

impl FldReader {
    /// Reads the row `body` (a line without its comment, starting at byte
    /// `start` of the line) into `row`: `Ok(false)` for the header,
    /// `Ok(true)` for a row of data, or the byte column and message of
    /// what is wrong.
    pub fn read(
        &mut self,
        engine: &Engine,
        body: &str,
        start: usize,
        row: &mut [f64],
    ) -> Result<bool, (usize, String)> {
        let words: Vec<(usize, &str)> = body
            .split_whitespace()
            .map(|w| (w.as_ptr() as usize - body.as_ptr() as usize, w))
            .collect();
        if self.columns.is_empty() && words[0].1.parse::<f64>().is_err() {
            // A header of names.
            for &(col, w) in &words {
                self.columns.push(engine.input_index(w));
                if engine.input_index(w).is_none() && engine.output_index(w).is_none() {
                    return Err((col, format!("`{w}` is not a variable of the engine; the header names its inputs (and outputs)")));
                }
            }
            if let Some(v) = engine
                .inputs()
                .iter()
                .find(|v| !self.columns.contains(&engine.input_index(&v.name)))
            {
                return Err((start, format!("the header lacks the input `{}`", v.name)));
            }
            return Ok(false);
        }
        if self.columns.is_empty() {
            self.columns = (0..engine.inputs().len()).map(Some).collect();
        }
        let wanted = self.columns.len();
        if words.len() != wanted {
            let plural = if wanted == 1 { "" } else { "s" };
            return Err((
                start,
                format!(
                    "expected {wanted} number{plural} ({}), found {}",
                    self.column_names(engine),
                    words.len()
                ),
            ));
        }
        for (&(col, w), slot) in words.iter().zip(&self.columns) {
            let x = w
                .parse::<f64>()
                .map_err(|_| (col, format!("expected a number, found `{w}`")))?;
            if let Some(i) = slot {
                if x.is_nan() {
                    return Err((col, format!("input `{}` is nan", engine.inputs()[*i].name)));
                }
                row[*i] = x;
            }
        }
        Ok(true)
    }

    fn column_names(&self, engine: &Engine) -> String {
        let names: Vec<&str> = self
            .columns
            .iter()
            .map(|c| c.map_or("an output", |i| engine.inputs()[i].name.as_str()))
            .collect();
        names.join(", ")
    }
}

/// The header line of an engine's rows: its inputs' then its outputs'
/// names.
pub fn fld_header(engine: &Engine) -> String {
    let names: Vec<&str> = engine
        .inputs()
        .iter()
        .map(|v| v.name.as_str())
        .chain(engine.outputs().iter().map(|v| v.name.as_str()))
        .collect();
    names.join(" ")
}

/// One row of values, space-separated.
pub fn fld_row(values: impl Iterator<Item = f64>) -> String {
    values.map(number).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::{fld_header, fld_row, FldReader};

    #[test]
    fn rows_by_header_or_by_position() {
        let e = crate::from_fll(
            "Engine: t\nInputVariable: a\n  range: 0 1\n  term: x Triangle 0 0.5 1\nInputVariable: b\n  range: 0 1\n  term: x Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  term: x Triangle 0 0.5 1\nRuleBlock: r\n  implication: Minimum\n  rule: if a is x then y is x\n",
        )
        .unwrap();
        assert_eq!(fld_header(&e), "a b y");
        let mut row = [0.0; 2];
        let mut by_name = FldReader::default();
        assert_eq!(by_name.read(&e, "b y a", 0, &mut row), Ok(false));
        assert_eq!(by_name.read(&e, "0.25 9 0.75", 0, &mut row), Ok(true));
        assert_eq!(row, [0.75, 0.25]);
        let mut by_position = FldReader::default();
        assert_eq!(by_position.read(&e, "0.1 0.2", 0, &mut row), Ok(true));
        assert_eq!(row, [0.1, 0.2]);
        assert_eq!(
            by_position.read(&e, "0.1 x", 0, &mut row),
            Err((4, "expected a number, found `x`".into()))
        );
        assert!(FldReader::default().read(&e, "a c", 0, &mut row).is_err());
        assert_eq!(fld_row([0.5, f64::NAN, 1e-9].into_iter()), "0.5 nan 1e-9");
    }
}
