//! The fast path of `fmcv --jsonl`: a reader for the common ESV line (a
//! flat object of emotion names and plain numbers), without allocation;
//! its writer is [`crate::wire::jsonl::FmcvWriter`].
//!
//! Both are shortcuts, not a second format. The reader accepts only what
//! the full reader ([`super::lines::parse_line`]) accepts with the same
//! ESV, and gives up (`None`) on anything else (escapes, other keys,
//! values out of range, any doubt), which the full reader then reports.
//! The writer writes byte for byte what [`crate::wire::json_line`] writes
//! for `--output fmcv`. The tests here hold both to that over many lines.

use expression::Esv;

/// The ESV of the line that starts `text` and ends at its first `\n`,
/// when that line is a flat object of distinct-or-repeated emotion keys
/// with JSON numbers in `[0, 1]`, and the line's length with its `\n`;
/// `None` otherwise, or when no `\n` ends the line in `text`. One pass:
/// the line's end is found by reading it.
pub fn esv_line(text: &[u8]) -> Option<(Esv, usize)> {
    let mut p = Cursor { b: text, i: 0 };
    let esv = object(&mut p)?;
    (p.peek() == Some(b'\n')).then_some((esv, p.i + 1))
}

/// The object from the cursor on, and the blanks after it (`\n` is not
/// one: it ends the line).
fn object(p: &mut Cursor) -> Option<Esv> {
    p.ws();
    p.eat(b'{')?;
    let mut values = [0.0f64; 6];
    p.ws();
    if p.peek() == Some(b'}') {
        p.i += 1;
    } else {
        loop {
            p.ws();
            let key = p.string()?;
            let e = emotion(key)?;
            p.ws();
            p.eat(b':')?;
            p.ws();
            let x = p.number()?;
            if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
                return None;
            }
            // -0 is 0, as the full reader reads it.
            values[e] = x + 0.0;
            p.ws();
            match p.peek()? {
                b',' => p.i += 1,
                b'}' => {
                    p.i += 1;
                    break;
                }
                _ => return None,
            }
        }
    }
    p.ws();
    Esv::new(values).ok()
}

/// The index of the emotion named `key` (in `Emotion::ALL`'s order, which
/// a test checks): a match on the bytes, compiled to a few integer
/// comparisons.
#[inline]
fn emotion(key: &[u8]) -> Option<usize> {
    Some(match key {
        b"sadness" => 0,
        b"happiness" => 1,
        b"anger" => 2,
        b"fear" => 3,
        b"disgust" => 4,
        b"surprise" => 5,
        _ => return None,
    })
}

struct Cursor<'a> {
    b: &'a [u8],
    i: usize,
}

impl Cursor<'_> {
    fn peek(&self) -> Option<u8> {
        self.b.get(self.i).copied()
    }
    fn eat(&mut self, c: u8) -> Option<()> {
        (self.peek()? == c).then(|| self.i += 1)
    }
    /// Blanks within a line (the line's `\n` is not one).
    fn ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\r')) {
            self.i += 1;
        }
    }
    /// A string without escapes; its bytes.
    fn string(&mut self) -> Option<&[u8]> {
        self.eat(b'"')?;
        let start = self.i;
        while let Some(c) = self.peek() {
            match c {
                b'"' => {
                    self.i += 1;
                    return Some(&self.b[start..self.i - 1]);
                }
                b'\\' | 0..0x20 | 0x80.. => return None,
                _ => self.i += 1,
            }
        }
        None
    }
    /// The digits from here, appended to `m` (wrapping: only read when
    /// there are 15 or fewer); how many.
    #[inline]
    fn digits(&mut self, m: &mut u64) -> usize {
        let s = self.i;
        while let Some(c @ b'0'..=b'9') = self.peek() {
            *m = m.wrapping_mul(10).wrapping_add(u64::from(c - b'0'));
            self.i += 1;
        }
        self.i - s
    }

    /// A number in JSON's grammar, parsed exactly.
    ///
    /// `d.ddd` with at most 15 digits in all is read as it is scanned: the
    /// digits as an integer below 2^53 and a power of ten up to 10^15 are
    /// both exact, so their quotient is the correctly rounded value, as
    /// `str::parse` gives (Clinger's fast path). Anything else (a sign,
    /// an exponent, more digits) goes to `str::parse`.
    fn number(&mut self) -> Option<f64> {
        const POW10: [f64; 16] = [
            1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
        ];
        let start = self.i;
        let mut m = 0u64;
        let negative = self.peek() == Some(b'-');
        if negative {
            self.i += 1;
        }
        let mut n = match self.peek()? {
            b'0' => {
                self.i += 1;
                1
            }
            b'1'..=b'9' => self.digits(&mut m),
            _ => return None,
        };
        let mut fraction = 0;
        if self.peek() == Some(b'.') {
            self.i += 1;
            fraction = self.digits(&mut m);
            if fraction == 0 {
                return None;
            }
            n += fraction;
        }
        let mut exponent = false;
        if matches!(self.peek(), Some(b'e' | b'E')) {
            exponent = true;
            self.i += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.i += 1;
            }
            if self.digits(&mut 0) == 0 {
                return None;
            }
        }
        if !negative && !exponent && n <= 15 {
            return Some(m as f64 / POW10[fraction]);
        }
        std::str::from_utf8(&self.b[start..self.i])
            .ok()?
            .parse()
            .ok()
    }
}

#[cfg(test)]
mod tests {
    use super::{emotion, esv_line, Cursor, Esv};
    use crate::wire::jsonl::FmcvWriter;
    use expression::Emotion;

    #[test]
    fn emotion_names_are_the_emotions_ids() {
        for (i, e) in Emotion::ALL.iter().enumerate() {
            assert_eq!(emotion(e.id().as_bytes()), Some(i));
            assert_eq!(emotion(&e.id().as_bytes()[1..]), None);
        }
        assert_eq!(emotion(b"joy"), None);
    }
    use crate::stream::lines::parse_line;
    use crate::wire::{json_line, Outputs};

    /// Lines of many shapes: valid ESVs in varied spellings, and near
    /// misses the fast reader must leave to the full one.
    fn lines() -> Vec<String> {
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize
        };
        let numbers = [
            "0",
            "1",
            "0.5",
            "0.25e0",
            "1e-3",
            "2.5E-1",
            "-0",
            "0.999999999999999999",
            "1.0000000000000002",
            "1.5",
            "-0.1",
            "01",
            ".5",
            "1.",
            "1e",
            "\"0.5\"",
            "null",
            "true",
            "0.30000000000000004",
            "1e-400",
        ];
        let keys = [
            "\"sadness\"",
            "\"happiness\"",
            "\"anger\"",
            "\"fear\"",
            "\"disgust\"",
            "\"surprise\"",
            "\"joy\"",
            "\"ang\\u0065r\"",
            "anger",
            "\"Anger\"",
        ];
        let spaces = ["", " ", "\t", "  "];
        let mut out = vec![
            "{}".to_string(),
            " { } ".into(),
            "{\"anger\":0.5,}".into(),
            "{\"anger\":0.5".into(),
            "[0.5]".into(),
            "{\"anger\":0.5}x".into(),
            "{\"anger\":0.5,\"anger\":0.7}".into(),
        ];
        for _ in 0..4000 {
            let k = next() % 4;
            let mut s = String::from(spaces[next() % 4]);
            s.push('{');
            for i in 0..k {
                if i > 0 {
                    s.push(',');
                }
                s.push_str(spaces[next() % 4]);
                // Mostly good keys and numbers.
                let key = if next() % 10 == 0 {
                    keys[6 + next() % 4]
                } else {
                    keys[next() % 6]
                };
                let num = if next() % 8 == 0 {
                    numbers[9 + next() % 11]
                } else {
                    numbers[next() % 9]
                };
                s.push_str(key);
                s.push_str(spaces[next() % 4]);
                s.push(':');
                s.push_str(spaces[next() % 4]);
                s.push_str(num);
            }
            s.push_str(spaces[next() % 4]);
            s.push('}');
            out.push(s);
        }
        out
    }

    /// The number that is all of `text`, as the reader reads it.
    fn number(text: &str) -> Option<f64> {
        let mut p = Cursor {
            b: text.as_bytes(),
            i: 0,
        };
        p.number().filter(|_| p.i == text.len())
    }

    /// Decimals of up to 18 digits (the fast path takes those of up to
    /// 15), with signs and exponents (which `str::parse` reads), come out
    /// as `str::parse` gives them, to the bit.
    #[test]
    fn numbers_parse_exactly() {
        let mut state = 1u64;
        for _ in 0..100_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let digits = 1 + (state >> 59) as usize % 18;
            let point = (state >> 40) as usize % (digits + 1);
            let mut text: String = (0..digits)
                .map(|k| char::from(b'0' + ((state >> (k * 4 % 60)) % 10) as u8))
                .collect();
            if point < digits {
                text.insert(point, '.');
            }
            if text.starts_with('.') || text.ends_with('.') {
                continue;
            }
            // JSON has no leading zeros.
            if text.starts_with('0') && !text[1..].starts_with('.') && text.len() > 1 {
                text.replace_range(0..1, "1");
            }
            match (state >> 20) % 4 {
                0 => text.insert(0, '-'),
                1 => text.push_str(&format!("e-{}", (state >> 8) % 30)),
                _ => {}
            }
            let want: f64 = text.parse().unwrap();
            assert_eq!(
                number(&text).map(f64::to_bits),
                Some(want.to_bits()),
                "{text}"
            );
        }
        assert_eq!(number("0.1"), Some(0.1));
        assert_eq!(number("-0"), Some(-0.0));
        assert_eq!(
            number("0.123456789012345678"),
            "0.123456789012345678".parse().ok()
        );
        for bad in ["01", ".5", "1.", "1e", "-", "+1", "0x1"] {
            assert_eq!(number(bad), None, "{bad}");
        }
    }

    /// The fast reader's ESV of `line` alone, read to its end.
    fn esv(line: &str) -> Option<Esv> {
        let text = format!("{line}\n");
        esv_line(text.as_bytes())
            .filter(|&(_, len)| len == text.len())
            .map(|(esv, _)| esv)
    }

    #[test]
    fn the_fast_reader_agrees_with_the_full_one() {
        let (mut fast, mut total) = (0, 0);
        for line in lines() {
            let full = parse_line(line.trim(), 1);
            if let Some(esv) = esv(&line) {
                fast += 1;
                let full = full.unwrap_or_else(|e| panic!("{line}: fast read it, full says {e}"));
                assert_eq!(
                    esv.values().map(f64::to_bits),
                    full.values().map(f64::to_bits),
                    "{line}"
                );
            }
            total += 1;
        }
        // Most lines are common ones the fast path takes.
        assert!(fast > total / 3, "{fast} of {total}");
    }

    /// A line read from the input buffer with more lines after it is the
    /// line read alone: the reader stops at its `\n`.
    #[test]
    fn a_line_in_the_buffer_is_the_line_alone() {
        let bits = |e: Esv| e.values().map(f64::to_bits);
        for line in lines().iter().filter(|l| !l.contains('\n')) {
            let alone = esv(line).map(bits);
            let text = format!("{line}\n{{\"anger\": 0.5}}\n");
            let in_buffer = esv_line(text.as_bytes()).map(|(e, len)| (bits(e), len));
            assert_eq!(in_buffer, alone.map(|b| (b, line.len() + 1)), "{line}");
            assert!(esv_line(line.as_bytes()).is_none(), "{line}: no newline");
        }
        assert!(esv_line(b"{\"anger\":\n0.5}\n").is_none());
    }

    #[test]
    fn the_fast_writer_writes_what_the_full_one_does() {
        let system = expression::System::default();
        let strict = expression::System::new(
            &expression::RuleBase::embedded(),
            expression::Config::strict_paper(),
        );
        let mut scratch = system.scratch();
        for line in lines() {
            let Some(esv) = esv(&line) else {
                continue;
            };
            for s in [&system, &strict] {
                let x = s.evaluate_with(&esv, &mut scratch);
                let mut fast = Vec::new();
                FmcvWriter::default().line(&mut fast, &x);
                let mut full = String::new();
                json_line(&mut full, &x, None, Outputs::Fmcv);
                assert_eq!(String::from_utf8(fast).unwrap(), full, "{line}");
            }
        }
    }
}
