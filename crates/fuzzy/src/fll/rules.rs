//! FLL rule lines: `if <antecedent> then <consequents> [with <weight>]`,
//! tokenized and parsed by recursive descent. Mixing `and` and `or`
//! without parentheses is refused rather than given a precedence.
//!
//! An antecedent has at most [`MAX_NESTING`] levels of parentheses and
//! [`MAX_TERMS`] propositions, so that neither the parser nor the
//! evaluation of the rule's expression tree (both recursive) can run out
//! of stack, whatever the file says.

/// Most levels of parentheses in one antecedent.
pub const MAX_NESTING: usize = 64;

/// Most `variable is term` propositions in one antecedent.
pub const MAX_TERMS: usize = 1024;

use super::*;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Word(&'a str),
    Open,
    Close,
}

fn tokens(s: &str) -> Vec<(usize, Tok<'_>)> {
    let mut out = Vec::new();
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'(' => {
                out.push((i, Tok::Open));
                i += 1;
            }
            b')' => {
                out.push((i, Tok::Close));
                i += 1;
            }
            c if c.is_ascii_whitespace() => i += 1,
            _ => {
                let start = i;
                while i < b.len() && !b[i].is_ascii_whitespace() && b[i] != b'(' && b[i] != b')' {
                    i += 1;
                }
                out.push((start, Tok::Word(&s[start..i])));
            }
        }
    }
    out
}

type RuleError = (usize, String);

struct RuleParser<'a, 'b> {
    toks: Vec<(usize, Tok<'a>)>,
    pos: usize,
    end: usize,
    inputs: &'b [InputVariable],
    /// Open parentheses around the current position.
    nesting: usize,
    /// Propositions read so far.
    terms: usize,
}

impl<'a> RuleParser<'a, '_> {
    fn col(&self) -> usize {
        self.toks.get(self.pos).map_or(self.end, |t| t.0)
    }
    fn peek(&self) -> Option<Tok<'a>> {
        self.toks.get(self.pos).map(|t| t.1)
    }
    fn word(&mut self, what: &str) -> Result<(usize, &'a str), RuleError> {
        match self.toks.get(self.pos) {
            Some(&(c, Tok::Word(w))) => {
                self.pos += 1;
                Ok((c, w))
            }
            _ => Err((self.col(), format!("expected {what}"))),
        }
    }
    fn keyword(&mut self, kw: &str) -> Result<(), RuleError> {
        let col = self.col();
        match self.word(&format!("`{kw}`"))? {
            (_, w) if w == kw => Ok(()),
            (_, w) => Err((col, format!("expected `{kw}`, found `{w}`"))),
        }
    }

    fn expr(&mut self) -> Result<Expr, RuleError> {
        let mut left = self.atom()?;
        let mut op: Option<&str> = None;
        while let Some(Tok::Word(w @ ("and" | "or"))) = self.peek() {
            if op.is_some_and(|o| o != w) {
                return Err((
                    self.col(),
                    "mixing `and` and `or` needs parentheses to say which comes first".into(),
                ));
            }
            op = Some(w);
            self.pos += 1;
            let right = self.atom()?;
            left = if w == "and" {
                left.and(right)
            } else {
                left.or(right)
            };
        }
        Ok(left)
    }

    fn atom(&mut self) -> Result<Expr, RuleError> {
        if self.peek() == Some(Tok::Open) {
            if self.nesting == MAX_NESTING {
                return Err((
                    self.col(),
                    format!("more than {MAX_NESTING} levels of parentheses in one rule"),
                ));
            }
            self.nesting += 1;
            self.pos += 1;
            let e = self.expr()?;
            self.nesting -= 1;
            if self.peek() != Some(Tok::Close) {
                return Err((self.col(), "expected `)`".into()));
            }
            self.pos += 1;
            return Ok(e);
        }
        if self.terms == MAX_TERMS {
            return Err((
                self.col(),
                format!(
                    "more than {MAX_TERMS} propositions in one rule; split it into several rules"
                ),
            ));
        }
        self.terms += 1;
        let (vc, var) = self.word("an input variable")?;
        let input = self
            .inputs
            .iter()
            .position(|v| v.name == var)
            .ok_or_else(|| {
                (
                    vc,
                    format!(
                        "unknown input variable `{var}`; expected one of: {}",
                        names(self.inputs.iter().map(|v| v.name.as_str()))
                    ),
                )
            })?;
        self.keyword("is")?;
        let (mut tc, mut term) = self.word("a term")?;
        let mut negated = false;
        if term == "not" {
            negated = true;
            (tc, term) = self.word("a term")?;
        }
        if ["very", "somewhat", "seldom", "extremely", "any"].contains(&term) {
            return Err((
                tc,
                format!("hedge `{term}` is not supported; only `not` is"),
            ));
        }
        let v = &self.inputs[input];
        let t = v.term_index(term).ok_or_else(|| {
            (
                tc,
                format!(
                    "`{term}` is not a term of `{var}`; expected one of: {}",
                    names(v.terms.iter().map(|t| t.name.as_str()))
                ),
            )
        })?;
        Ok(Expr::Is {
            input,
            term: t,
            negated,
        })
    }
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    it.collect::<Vec<_>>().join(", ")
}

/// Parses `if ... then ... [with w]` against the given variables. The
/// error's column is a byte offset into `text`.
pub fn parse_rule(
    text: &str,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
) -> Result<Rule, RuleError> {
    let mut p = RuleParser {
        toks: tokens(text),
        pos: 0,
        end: text.len(),
        inputs,
        nesting: 0,
        terms: 0,
    };
    p.keyword("if")?;
    let antecedent = p.expr()?;
    p.keyword("then")?;
    let mut consequents = Vec::new();
    loop {
        let (vc, var) = p.word("an output variable")?;
        let o = outputs.iter().position(|v| v.name == var).ok_or_else(|| {
            (
                vc,
                format!(
                    "unknown output variable `{var}`; expected one of: {}",
                    names(outputs.iter().map(|v| v.name.as_str()))
                ),
            )
        })?;
        p.keyword("is")?;
        let (tc, term) = p.word("a term")?;
        let t = outputs[o].term_index(term).ok_or_else(|| {
            (
                tc,
                format!(
                    "`{term}` is not a term of `{var}`; expected one of: {}",
                    names(outputs[o].terms.iter().map(|t| t.name.as_str()))
                ),
            )
        })?;
        consequents.push((o, t));
        match p.peek() {
            Some(Tok::Word("and")) => p.pos += 1,
            _ => break,
        }
    }
    let mut weight = 1.0;
    if let Some(Tok::Word("with")) = p.peek() {
        p.pos += 1;
        let (wc, w) = p.word("a weight")?;
        weight = w
            .parse::<f64>()
            .ok()
            .filter(|w| (0.0..=1.0).contains(w))
            .ok_or_else(|| (wc, format!("expected a weight in [0, 1], found `{w}`")))?;
    }
    if p.pos < p.toks.len() {
        return Err((p.col(), "unexpected text after the rule".into()));
    }
    Ok(Rule {
        antecedent,
        consequents,
        weight,
    })
}
