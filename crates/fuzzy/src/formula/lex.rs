//! The formula's tokens: numbers, names and fuzzylite's operator symbols,
//! each with its byte offset, at most [`MAX_TOKENS`] of them.

use super::MAX_TOKENS;

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok<'a> {
    Num(f64),
    Ident(&'a str),
    Sym(&'static str),
}

const SYMBOLS: [&str; 14] = [
    "**", ".-", ".+", "^", "*", "/", "%", "+", "-", "!", "~", "(", ")", ",",
];

/// Appends a token; an error at its offset past [`MAX_TOKENS`].
fn push<'a>(
    out: &mut Vec<(usize, Tok<'a>)>,
    at: usize,
    tok: Tok<'a>,
) -> Result<(), (usize, String)> {
    if out.len() >= MAX_TOKENS {
        return Err((
            at,
            format!(
                "formula has more than {MAX_TOKENS} numbers, names and operators; split it, or compute the value elsewhere"
            ),
        ));
    }
    out.push((at, tok));
    Ok(())
}

pub(super) fn tokens(s: &str) -> Result<Vec<(usize, Tok<'_>)>, (usize, String)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == b'.' && b.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text = &s[start..i];
            let v = text
                .parse::<f64>()
                .map_err(|_| (start, format!("`{text}` is not a number")))?;
            push(&mut out, start, Tok::Num(v))?;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            push(&mut out, start, Tok::Ident(&s[start..i]))?;
        } else if let Some(sym) = SYMBOLS.iter().find(|sym| s[i..].starts_with(**sym)) {
            push(&mut out, i, Tok::Sym(sym))?;
            i += sym.len();
        } else {
            let ch = s[i..].chars().next().unwrap_or('?');
            return Err((i, format!("unexpected character `{ch}` in formula")));
        }
    }
    Ok(out)
}
