//! The formulas of `Function` terms: arithmetic over the engine's
//! variables and `x`, with fuzzylite's operators and built-in functions.
//!
//! Grammar, loosest first (precedence as in fuzzylite 8):
//!
//! ```text
//! or  >  and  >  + -  >  * / %  >  unary - + .- .+  >  ^ ** (right)  >  ! ~
//! ```
//!
//! `!` is logical not, `~` and `.-` negate; `and`/`or` are logical (1 or
//! 0, anything non-zero is true). Functions: `gt ge eq neq le lt min max
//! pow atan2 fmod` (two arguments), `abs fabs acos asin atan acosh asinh
//! atanh ceil floor cos cosh sin sinh tan tanh exp log log10 log1p round
//! sqrt` (one) and the constant `pi`. Nothing else is evaluated: the text
//! is parsed into a tree once, and a name that is neither a function nor a
//! variable of the engine is an error when the engine is built.

use std::fmt;

mod lex;

use lex::{tokens, Tok};

/// Most nested levels in one formula, so that neither parsing nor
/// evaluation (both recursive) can exhaust the stack.
pub const MAX_DEPTH: usize = 64;

/// Most tokens (numbers, names, operators, parentheses) in one formula. A
/// chain such as `x + x + ...` is a tree as deep as it is long, and
/// evaluating, resolving and dropping it recurse along that depth: at this
/// length the deepest tree takes a few hundred KiB of stack, under a
/// thread's 2 MiB (60,000 terms overflowed it).
pub const MAX_TOKENS: usize = 4096;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Op1 {
    Not,
    Neg,
    Plus,
    Abs,
    Acos,
    Asin,
    Atan,
    Acosh,
    Asinh,
    Atanh,
    Ceil,
    Floor,
    Cos,
    Cosh,
    Sin,
    Sinh,
    Tan,
    Tanh,
    Exp,
    Log,
    Log10,
    Log1p,
    Round,
    Sqrt,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Op2 {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
    Pow,
    And,
    Or,
    Gt,
    Ge,
    Eq,
    Neq,
    Le,
    Lt,
    Min,
    Max,
    Atan2,
    Fmod,
}

/// A parsed formula. Variables are names until [`Formula::resolve`]
/// binds them to positions in the engine's value vector.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Const(f64),
    Name(String),
    /// The position in the values given to [`Formula::eval`].
    Var(usize),
    X,
    Unary(Op1, Box<Node>),
    Binary(Op2, Box<Node>, Box<Node>),
}

/// A formula with its source text (kept for export).
#[derive(Debug, Clone, PartialEq)]
pub struct Formula {
    text: String,
    root: Node,
}

const FUNCTIONS1: [(&str, Op1); 22] = [
    ("abs", Op1::Abs),
    ("fabs", Op1::Abs),
    ("acos", Op1::Acos),
    ("asin", Op1::Asin),
    ("atan", Op1::Atan),
    ("acosh", Op1::Acosh),
    ("asinh", Op1::Asinh),
    ("atanh", Op1::Atanh),
    ("ceil", Op1::Ceil),
    ("floor", Op1::Floor),
    ("cos", Op1::Cos),
    ("cosh", Op1::Cosh),
    ("sin", Op1::Sin),
    ("sinh", Op1::Sinh),
    ("tan", Op1::Tan),
    ("tanh", Op1::Tanh),
    ("exp", Op1::Exp),
    ("log", Op1::Log),
    ("log10", Op1::Log10),
    ("log1p", Op1::Log1p),
    ("round", Op1::Round),
    ("sqrt", Op1::Sqrt),
];

const FUNCTIONS2: [(&str, Op2); 11] = [
    ("gt", Op2::Gt),
    ("ge", Op2::Ge),
    ("eq", Op2::Eq),
    ("neq", Op2::Neq),
    ("le", Op2::Le),
    ("lt", Op2::Lt),
    ("min", Op2::Min),
    ("max", Op2::Max),
    ("pow", Op2::Pow),
    ("atan2", Op2::Atan2),
    ("fmod", Op2::Fmod),
];

struct Parser<'a> {
    toks: Vec<(usize, Tok<'a>)>,
    pos: usize,
    end: usize,
    depth: usize,
}

type ParseResult = Result<Node, (usize, String)>;

impl<'a> Parser<'a> {
    fn col(&self) -> usize {
        self.toks.get(self.pos).map_or(self.end, |t| t.0)
    }
    fn peek(&self) -> Option<&Tok<'a>> {
        self.toks.get(self.pos).map(|t| &t.1)
    }
    fn eat_sym(&mut self, sym: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Sym(s)) if *s == sym) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn eat_word(&mut self, w: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Ident(s)) if *s == w) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn deeper(&mut self) -> Result<(), (usize, String)> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            Err((
                self.col(),
                format!("formula nests more than {MAX_DEPTH} levels"),
            ))
        } else {
            Ok(())
        }
    }

    fn or(&mut self) -> ParseResult {
        self.deeper()?;
        let mut left = self.and()?;
        while self.eat_word("or") {
            left = Node::Binary(Op2::Or, Box::new(left), Box::new(self.and()?));
        }
        self.depth -= 1;
        Ok(left)
    }
    fn and(&mut self) -> ParseResult {
        let mut left = self.sum()?;
        while self.eat_word("and") {
            left = Node::Binary(Op2::And, Box::new(left), Box::new(self.sum()?));
        }
        Ok(left)
    }
    fn sum(&mut self) -> ParseResult {
        let mut left = self.product()?;
        loop {
            let op = if self.eat_sym("+") {
                Op2::Add
            } else if self.eat_sym("-") {
                Op2::Sub
            } else {
                return Ok(left);
            };
            left = Node::Binary(op, Box::new(left), Box::new(self.product()?));
        }
    }
    fn product(&mut self) -> ParseResult {
        let mut left = self.signed()?;
        loop {
            let op = if self.eat_sym("*") {
                Op2::Mul
            } else if self.eat_sym("/") {
                Op2::Div
            } else if self.eat_sym("%") {
                Op2::Rem
            } else {
                return Ok(left);
            };
            left = Node::Binary(op, Box::new(left), Box::new(self.signed()?));
        }
    }
    fn signed(&mut self) -> ParseResult {
        for (sym, op) in [
            (".-", Op1::Neg),
            ("-", Op1::Neg),
            (".+", Op1::Plus),
            ("+", Op1::Plus),
        ] {
            if self.eat_sym(sym) {
                self.deeper()?;
                let inner = self.signed()?;
                self.depth -= 1;
                return Ok(Node::Unary(op, Box::new(inner)));
            }
        }
        self.power()
    }
    fn power(&mut self) -> ParseResult {
        let base = self.prefix()?;
        if self.eat_sym("^") || self.eat_sym("**") {
            self.deeper()?;
            let exponent = self.signed()?;
            self.depth -= 1;
            return Ok(Node::Binary(Op2::Pow, Box::new(base), Box::new(exponent)));
        }
        Ok(base)
    }
    fn prefix(&mut self) -> ParseResult {
        for (sym, op) in [("!", Op1::Not), ("~", Op1::Neg)] {
            if self.eat_sym(sym) {
                self.deeper()?;
                let inner = self.prefix()?;
                self.depth -= 1;
                return Ok(Node::Unary(op, Box::new(inner)));
            }
        }
        self.primary()
    }
    fn primary(&mut self) -> ParseResult {
        let col = self.col();
        match self.toks.get(self.pos).map(|t| t.1.clone()) {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok(Node::Const(v))
            }
            Some(Tok::Sym("(")) => {
                self.pos += 1;
                let e = self.or()?;
                if !self.eat_sym(")") {
                    return Err((self.col(), "expected `)`".into()));
                }
                Ok(e)
            }
            Some(Tok::Ident(name)) => {
                self.pos += 1;
                self.call_or_name(col, name)
            }
            Some(Tok::Sym(s)) => Err((col, format!("expected a number, name or `(`, found `{s}`"))),
            None => Err((col, "the formula ends where a value was expected".into())),
        }
    }
    fn call_or_name(&mut self, col: usize, name: &str) -> ParseResult {
        let called = self.eat_sym("(");
        if name == "pi" {
            if called && !self.eat_sym(")") {
                return Err((self.col(), "`pi` takes no arguments".into()));
            }
            return Ok(Node::Const(std::f64::consts::PI));
        }
        let f1 = FUNCTIONS1.iter().find(|f| f.0 == name).map(|f| f.1);
        let f2 = FUNCTIONS2.iter().find(|f| f.0 == name).map(|f| f.1);
        if !called {
            if f1.is_some() || f2.is_some() {
                return Err((
                    col,
                    format!("function `{name}` needs its arguments in `( )`"),
                ));
            }
            return Ok(if name == "x" {
                Node::X
            } else {
                Node::Name(name.to_string())
            });
        }
        if f1.is_none() && f2.is_none() {
            return Err((
                col,
                format!("unknown function `{name}`; {}", function_list()),
            ));
        }
        let first = self.or()?;
        let node = if let Some(op) = f1 {
            Node::Unary(op, Box::new(first))
        } else {
            if !self.eat_sym(",") {
                return Err((
                    self.col(),
                    format!("`{name}` takes two arguments: expected `,`"),
                ));
            }
            let second = self.or()?;
            Node::Binary(
                f2.expect("two-argument function"),
                Box::new(first),
                Box::new(second),
            )
        };
        if !self.eat_sym(")") {
            return Err((self.col(), format!("expected `)` to close `{name}(`")));
        }
        Ok(node)
    }
}

fn function_list() -> String {
    let mut names: Vec<&str> = FUNCTIONS1.iter().map(|f| f.0).collect();
    names.extend(FUNCTIONS2.iter().map(|f| f.0));
    names.push("pi");
    format!("expected one of: {}", names.join(", "))
}

impl Formula {
    /// Parses `text`; an error carries the byte offset of the problem.
    pub fn parse(text: &str) -> Result<Formula, (usize, String)> {
        let mut p = Parser {
            toks: tokens(text)?,
            pos: 0,
            end: text.len(),
            depth: 0,
        };
        if p.toks.is_empty() {
            return Err((0, "empty formula".into()));
        }
        let root = p.or()?;
        if p.pos < p.toks.len() {
            return Err((p.col(), "unexpected text after the formula".into()));
        }
        Ok(Formula {
            text: text.trim().to_string(),
            root,
        })
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// Whether the formula reads a variable (bound or not), not `x` alone.
    pub fn reads_variables(&self) -> bool {
        fn walk(n: &Node) -> bool {
            match n {
                Node::Name(_) | Node::Var(_) => true,
                Node::Unary(_, a) => walk(a),
                Node::Binary(_, a, b) => walk(a) || walk(b),
                Node::Const(_) | Node::X => false,
            }
        }
        walk(&self.root)
    }

    /// Whether the formula reads a variable bound at position `first` or
    /// later of [`Formula::resolve`]'s list, or a name not bound yet.
    pub fn reads_from(&self, first: usize) -> bool {
        fn walk(n: &Node, first: usize) -> bool {
            match n {
                Node::Name(_) => true,
                Node::Var(i) => *i >= first,
                Node::Unary(_, a) => walk(a, first),
                Node::Binary(_, a, b) => walk(a, first) || walk(b, first),
                Node::Const(_) | Node::X => false,
            }
        }
        walk(&self.root, first)
    }

    /// The variable names the formula reads (not `x`).
    pub fn names(&self) -> Vec<String> {
        fn walk(n: &Node, out: &mut Vec<String>) {
            match n {
                Node::Name(s) if !out.contains(s) => out.push(s.clone()),
                Node::Unary(_, a) => walk(a, out),
                Node::Binary(_, a, b) => {
                    walk(a, out);
                    walk(b, out);
                }
                _ => {}
            }
        }
        let mut out = Vec::new();
        walk(&self.root, &mut out);
        out
    }

    /// Binds every name to its position in `names`; the error names the
    /// first unknown one.
    pub fn resolve(&mut self, names: &[&str]) -> Result<(), String> {
        fn walk(n: &mut Node, names: &[&str]) -> Result<(), String> {
            match n {
                Node::Name(s) => {
                    let i = names.iter().position(|v| v == s).ok_or_else(|| {
                        format!(
                            "unknown variable `{s}` in formula; expected `x` or one of: {}",
                            names.join(", ")
                        )
                    })?;
                    *n = Node::Var(i);
                    Ok(())
                }
                Node::Unary(_, a) => walk(a, names),
                Node::Binary(_, a, b) => {
                    walk(a, names)?;
                    walk(b, names)
                }
                _ => Ok(()),
            }
        }
        walk(&mut self.root, names)
    }

    /// The value at `x`, with `values[i]` for the variable bound to `i`
    /// (NaN for a name left unbound).
    #[inline]
    pub fn eval(&self, x: f64, values: &[f64]) -> f64 {
        eval(&self.root, x, values)
    }
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn eval(n: &Node, x: f64, v: &[f64]) -> f64 {
    match n {
        Node::Const(c) => *c,
        Node::X => x,
        Node::Var(i) => v.get(*i).copied().unwrap_or(f64::NAN),
        Node::Name(_) => f64::NAN,
        Node::Unary(op, a) => {
            let a = eval(a, x, v);
            match op {
                Op1::Not => truth(a == 0.0),
                Op1::Neg => -a,
                Op1::Plus => a,
                Op1::Abs => a.abs(),
                Op1::Acos => a.acos(),
                Op1::Asin => a.asin(),
                Op1::Atan => a.atan(),
                Op1::Acosh => a.acosh(),
                Op1::Asinh => a.asinh(),
                Op1::Atanh => a.atanh(),
                Op1::Ceil => a.ceil(),
                Op1::Floor => a.floor(),
                Op1::Cos => a.cos(),
                Op1::Cosh => a.cosh(),
                Op1::Sin => a.sin(),
                Op1::Sinh => a.sinh(),
                Op1::Tan => a.tan(),
                Op1::Tanh => a.tanh(),
                Op1::Exp => a.exp(),
                Op1::Log => a.ln(),
                Op1::Log10 => a.log10(),
                Op1::Log1p => a.ln_1p(),
                Op1::Round => a.round_ties_even(),
                Op1::Sqrt => a.sqrt(),
            }
        }
        Node::Binary(op, a, b) => {
            let (a, b) = (eval(a, x, v), eval(b, x, v));
            let both_nan = a.is_nan() && b.is_nan();
            match op {
                Op2::Add => a + b,
                Op2::Sub => a - b,
                Op2::Mul => a * b,
                Op2::Div => a / b,
                // The remainder takes the divisor's sign (floored division).
                Op2::Rem => {
                    let r = a % b;
                    if r != 0.0 && (r < 0.0) != (b < 0.0) {
                        r + b
                    } else {
                        r
                    }
                }
                Op2::Pow => a.powf(b),
                Op2::And => truth(a != 0.0 && b != 0.0),
                Op2::Or => truth(a != 0.0 || b != 0.0),
                Op2::Gt => truth(a > b),
                Op2::Ge => truth(a >= b || both_nan),
                Op2::Eq => truth(a == b || both_nan),
                Op2::Neq => truth(!(a == b || both_nan)),
                Op2::Le => truth(a <= b || both_nan),
                Op2::Lt => truth(a < b),
                // As a left-to-right scan: the first unless the second is
                // strictly smaller (larger).
                Op2::Min => {
                    if b < a {
                        b
                    } else {
                        a
                    }
                }
                Op2::Max => {
                    if b > a {
                        b
                    } else {
                        a
                    }
                }
                Op2::Atan2 => a.atan2(b),
                Op2::Fmod => a % b,
            }
        }
    }
}

impl fmt::Display for Formula {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

#[cfg(test)]
mod tests;
