//! FLD rows, as fuzzylite's importer and exporter keep them: a first
//! line of variable names (optional on input: without it the columns are
//! the inputs in order), then whitespace-separated numbers, `#` starting
//! a comment. Numbers are written in Rust's shortest round-trip form
//! (`nan` for NaN), as FLL writes them.

use crate::text::write_number;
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
        let words = || words(body);
        let Some((_, first)) = words().next() else {
            return Ok(false);
        };
        if self.columns.is_empty() && first.parse::<f64>().is_err() {
            // A header of names, each once.
            let mut seen: Vec<&str> = Vec::new();
            for (col, w) in words() {
                if engine.input_index(w).is_none() && engine.output_index(w).is_none() {
                    self.columns.clear();
                    return Err((col, format!("`{w}` is not a variable of the engine; the header names its inputs (and outputs)")));
                }
                if seen.contains(&w) {
                    self.columns.clear();
                    return Err((
                        col,
                        format!("`{w}` is named twice in the header; each column is one variable"),
                    ));
                }
                seen.push(w);
                self.columns.push(engine.input_index(w));
            }
            if let Some(v) = engine
                .inputs()
                .iter()
                .find(|v| !self.columns.contains(&engine.input_index(&v.name)))
            {
                self.columns.clear();
                return Err((start, format!("the header lacks the input `{}`", v.name)));
            }
            return Ok(false);
        }
        if self.columns.is_empty() {
            self.columns = (0..engine.inputs().len()).map(Some).collect();
        }
        // One pass: parse into the row, count, and keep the first bad
        // word; a wrong count is the error to report before a bad word.
        let wanted = self.columns.len();
        let mut found = 0usize;
        let mut first_bad: Option<(usize, String)> = None;
        for (col, w) in words() {
            found += 1;
            if first_bad.is_some() {
                continue;
            }
            let Some(slot) = self.columns.get(found - 1) else {
                continue;
            };
            match w.parse::<f64>() {
                Err(_) => first_bad = Some((col, format!("expected a number, found `{w}`"))),
                Ok(x) => {
                    if let Some(i) = slot {
                        if x.is_nan() {
                            first_bad =
                                Some((col, format!("input `{}` is nan", engine.inputs()[*i].name)));
                        } else {
                            row[*i] = x;
                        }
                    }
                }
            }
        }
        if found != wanted {
            let plural = if wanted == 1 { "" } else { "s" };
            return Err((
                start,
                format!(
                    "expected {wanted} number{plural} ({}), found {found}",
                    self.column_names(engine),
                ),
            ));
        }
        match first_bad {
            Some(bad) => Err(bad),
            None => Ok(true),
        }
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

/// The whitespace-separated words of `body` with their byte offsets, as
/// `split_whitespace` finds them; by bytes when the line is ASCII (the
/// usual row, and several times faster).
fn words(body: &str) -> impl Iterator<Item = (usize, &str)> {
    let ascii = body.is_ascii();
    let mut unicode = (!ascii).then(|| {
        body.split_whitespace()
            .map(|w| (w.as_ptr() as usize - body.as_ptr() as usize, w))
    });
    let b = body.as_bytes();
    let mut at = 0usize;
    // The ASCII characters with Unicode's White_Space property.
    let space = |c: u8| matches!(c, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r');
    std::iter::from_fn(move || {
        if let Some(u) = unicode.as_mut() {
            return u.next();
        }
        while at < b.len() && space(b[at]) {
            at += 1;
        }
        if at == b.len() {
            return None;
        }
        let start = at;
        while at < b.len() && !space(b[at]) {
            at += 1;
        }
        Some((start, &body[start..at]))
    })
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
    let mut out = String::new();
    write_fld_row(&mut out, values);
    out
}

/// [`fld_row`] appended to `out`, without a string per number (what a
/// stream of rows writes).
pub fn write_fld_row(out: &mut String, values: impl Iterator<Item = f64>) {
    for (k, x) in values.enumerate() {
        if k > 0 {
            out.push(' ');
        }
        if x.is_nan() {
            out.push_str("nan");
        } else {
            write_number(out, x);
        }
    }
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
        // A name twice dropped a column; refused, and the reader has not
        // learned a layout from the bad header.
        let mut twice = FldReader::default();
        let (col, message) = twice.read(&e, "a b a y", 0, &mut row).unwrap_err();
        assert_eq!(col, 4, "{message}");
        assert!(message.contains("`a` is named twice"), "{message}");
        assert_eq!(twice.read(&e, "0.1 0.2", 0, &mut row), Ok(true));
        assert_eq!(fld_row([0.5, f64::NAN, 1e-9].into_iter()), "0.5 nan 1e-9");
        // The count is checked before the numbers.
        let (_, message) = by_position.read(&e, "x 0.2 0.3", 0, &mut row).unwrap_err();
        assert!(message.starts_with("expected 2 numbers"), "{message}");
    }

    #[test]
    fn words_split_as_split_whitespace_does() {
        for line in [
            "",
            " ",
            "a",
            " a  b\t c\x0bd\x0ce\r",
            "\u{a0}x\u{2003}y z",
            "é f",
            "1 2 3 ",
        ] {
            let want: Vec<(usize, &str)> = line
                .split_whitespace()
                .map(|w| (w.as_ptr() as usize - line.as_ptr() as usize, w))
                .collect();
            assert_eq!(super::words(line).collect::<Vec<_>>(), want, "{line:?}");
        }
    }
}
