//! FLL rule lines: `if <antecedent> then <consequents> [with <weight>]`,
//! tokenized and parsed by recursive descent. As in fuzzylite, `and`
//! binds tighter than `or` (`a or b and c` is `a or (b and c)`), both
//! group from the left, and hedges stand between `is` and the term.
//!
//! An antecedent has at most [`MAX_NESTING`] levels of parentheses and
//! [`MAX_TERMS`] propositions, so that neither the parser nor the
//! evaluation of the rule's expression tree (both recursive) can run out
//! of stack, whatever the file says.

/// Most levels of parentheses in one antecedent.
pub const MAX_NESTING: usize = 64;

/// Most `variable is term` propositions in one antecedent.
pub const MAX_TERMS: usize = 1024;

use super::{InputVariable, OutputVariable, Rule, Term};
use crate::rule::{Conclusion, Expr, Hedge, Var};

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
    outputs: &'b [OutputVariable],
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
        let mut left = self.conjunction()?;
        while let Some(Tok::Word("or")) = self.peek() {
            self.pos += 1;
            left = left.or(self.conjunction()?);
        }
        Ok(left)
    }

    fn conjunction(&mut self) -> Result<Expr, RuleError> {
        let mut left = self.atom()?;
        while let Some(Tok::Word("and")) = self.peek() {
            self.pos += 1;
            left = left.and(self.atom()?);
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
        let (vc, name) = self.word("a variable")?;
        let (var, terms) = if let Some(i) = self.inputs.iter().position(|v| v.name == name) {
            (Var::Input(i), &self.inputs[i].terms)
        } else if let Some(o) = self.outputs.iter().position(|v| v.name == name) {
            (Var::Output(o), &self.outputs[o].terms)
        } else {
            return Err((
                vc,
                format!(
                    "unknown variable `{name}`; expected one of: {}",
                    names(
                        self.inputs
                            .iter()
                            .map(|v| v.name.as_str())
                            .chain(self.outputs.iter().map(|v| v.name.as_str()))
                    )
                ),
            ));
        };
        self.keyword("is")?;
        let (hedges, term) = self.hedged_term(name, terms, true)?;
        Ok(Expr::Is { var, term, hedges })
    }

    /// `hedge* term`, or (when `any` is allowed) `hedge* any`.
    fn hedged_term(
        &mut self,
        var: &str,
        terms: &[Term],
        any: bool,
    ) -> Result<(Vec<Hedge>, Option<usize>), RuleError> {
        let mut hedges = Vec::new();
        loop {
            let (tc, word) = self.word("a hedge or a term")?;
            if let Some(h) = Hedge::from_name(word) {
                if h == Hedge::Any {
                    if !any {
                        return Err((tc, "the hedge `any` cannot conclude a rule".into()));
                    }
                    hedges.push(h);
                    return Ok((hedges, None));
                }
                hedges.push(h);
                continue;
            }
            let t = terms.iter().rposition(|t| t.name == word).ok_or_else(|| {
                (
                    tc,
                    format!(
                        "`{word}` is not a term of `{var}`; expected one of: {} (or a hedge: not, seldom, somewhat, very, extremely{})",
                        names(terms.iter().map(|t| t.name.as_str())),
                        if any { ", any" } else { "" }
                    ),
                )
            })?;
            return Ok((hedges, Some(t)));
        }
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
        outputs,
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
        let (hedges, term) = p.hedged_term(var, &outputs[o].terms, false)?;
        consequents.push(Conclusion {
            output: o,
            term: term.expect("a conclusion has a term"),
            hedges,
        });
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
        enabled: true,
    })
}
