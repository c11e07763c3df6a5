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

/// Appends `x` as `format!("{x:?}")` writes it (`NaN`, `inf` and `-inf`
/// included), from ryu's shortest round-trip digits: several times
/// faster than the formatter, for streams of rows.
///
/// Rust's `{:?}` of an `f64` is the shortest digits that read back to
/// it, in decimal with at least one fractional digit (`1.0`, `0.001`)
/// when `1e-4 <= |x| < 1e16` or `x` is 0, else in scientific notation
/// with a lowercase `e` and no `+` (`1e16`, `1.5e-7`). ryu writes the
/// same digits the same way except (a) in decimal down to `1e-5` and (b)
/// where two shortest candidates are equally near, when it takes the even
/// one and Rust the upper: those two cases go to Rust's formatter.
pub fn write_number(out: &mut String, x: f64) {
    use std::fmt::Write;
    let mut buffer = ryu::Buffer::new();
    let text = if x.is_finite() {
        buffer.format_finite(x)
    } else {
        ""
    };
    // A tie needs 15 or more digits (16 characters with the point), and
    // an x whose exact decimal expansion is that short.
    let tie = text.len() >= 16 && short_expansion(x);
    if text.is_empty() || tie || (1e-5..1e-4).contains(&x.abs()) {
        // Writing to a String cannot fail.
        let _ = write!(out, "{x:?}");
    } else {
        out.push_str(text);
    }
}

/// Whether `x`'s exact decimal expansion may have 18 or fewer
/// significant digits (as a value halfway between two 17-digit decimals
/// has); `false` rules it out.
fn short_expansion(x: f64) -> bool {
    const LOG2_5: f64 = 2.321928094887362;
    let bits = x.to_bits();
    let (raw_e, raw_m) = (((bits >> 52) & 0x7ff) as i32, bits & ((1 << 52) - 1));
    let (m, e) = if raw_e == 0 {
        (raw_m, -1074)
    } else {
        (raw_m | (1 << 52), raw_e - 1075)
    };
    if m == 0 {
        return false;
    }
    // x = m * 2^e with m odd; for e < 0 its digits are those of
    // m * 5^-e, more than 18 once that passes 2^60.
    let tz = m.trailing_zeros();
    let (m, e) = (m >> tz, e + tz as i32);
    e >= 0 || f64::from(64 - m.leading_zeros()) + f64::from(-e) * LOG2_5 <= 60.0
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

#[cfg(test)]
mod tests {
    use proptest::prelude::{any, proptest};

    fn written(x: f64) -> String {
        let mut s = String::new();
        super::write_number(&mut s, x);
        s
    }

    #[test]
    fn numbers_are_written_as_debug_writes_them() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.5,
            0.1 + 0.2,
            1e-4,
            9.999e-5,
            1e-5,
            1.5e-7,
            1e15,
            9999999999999998.0,
            1e16,
            1.2345e16,
            1e21,
            1e308,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            123456.789,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            // Halfway between two 17-digit candidates: Rust takes the
            // upper (ryu the even, lower one).
            f64::from_bits(4834086676483784181),
        ] {
            assert_eq!(written(x), format!("{x:?}"));
        }
    }

    proptest! {
        #[test]
        fn any_bits_are_written_as_debug_writes_them(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            proptest::prop_assert_eq!(written(x), format!("{x:?}"));
        }

        /// Values with few fraction bits, where ties are common.
        #[test]
        fn near_ties_too(m in (1u64 << 52)..(1u64 << 53), e in -12i32..12) {
            let x = m as f64 * 2f64.powi(e);
            proptest::prop_assert_eq!(written(x), format!("{x:?}"));
        }

        #[test]
        fn ordinary_values_too(x in -1e6f64..1e6) {
            proptest::prop_assert_eq!(written(x), format!("{x:?}"));
        }
    }
}
