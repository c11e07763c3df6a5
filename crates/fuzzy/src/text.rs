//! Numbers and words as the FLL, FCL and FLD formats write and read them:
//! the bottom of the crate, which the format modules and the terms and
//! rules (for their `Display`) share.

use crate::ParseError;

/// A number as FLL writes it: shortest round trip, `nan`, `inf`, `-inf`.
pub(crate) fn number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else {
        format!("{x:?}")
    }
}

pub(crate) fn number_at(s: &str, col: usize, line: usize) -> Result<f64, ParseError> {
    s.parse::<f64>()
        .map_err(|_| ParseError::new(line, col, format!("expected a number, found `{s}`")))
}

pub(crate) fn numbers(s: &str, col: usize, line: usize) -> Result<Vec<f64>, ParseError> {
    words(s)
        .map(|(off, w)| number_at(w, col + off, line))
        .collect()
}

/// Whitespace-separated words with their byte offsets.
pub(crate) fn words(s: &str) -> impl Iterator<Item = (usize, &str)> {
    s.split_whitespace()
        .map(move |w| (w.as_ptr() as usize - s.as_ptr() as usize, w))
}
