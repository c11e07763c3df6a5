//! The rule base as data: `sets.txt` and 21 tables laid out like the
//! paper's Tables 2 and 3.
//!
//! A table file is a header row and then one row per intensity term (a
//! single table) or per pair of terms (a blend table, 25 rows). The header
//! names the emotion(s), then the muscle columns (`m1`..`m17`, `jaw`, or
//! muscle ids); each cell is a contraction term or `-`, which stands for
//! the `none` set of `sets.txt` (an explicit zero contraction). `#` starts
//! a comment. Parsing collects every problem, each at `file:line:column`.

use std::fmt;
use std::path::Path;

use fuzzy::Term;

use model::{Emotion, Muscle};

/// One problem in a rule file.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl fmt::Display for RuleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.column, self.message
            )
        }
    }
}

/// Every problem found in a rule directory.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct RuleErrors(pub Vec<RuleError>);

impl fmt::Display for RuleErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

/// A universe: range and terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Universe {
    pub min: f64,
    pub max: f64,
    pub terms: Vec<Term>,
}

impl Universe {
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }
    fn names(&self) -> String {
        self.terms
            .iter()
            .map(|t| t.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The membership functions of both universes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sets {
    pub intensity: Universe,
    pub contraction: Universe,
}

/// The name of the contraction term that `-` stands for.
pub const NONE_TERM: &str = "none";

/// Which rule collection a table is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TableKind {
    Single(Emotion),
    /// `(a, b)` in the paper's emotion order.
    Blend(Emotion, Emotion),
}

impl TableKind {
    /// The file stem, also the exported engine name: `single-sadness`,
    /// `blend-sadness-fear`.
    pub fn stem(self) -> String {
        match self {
            TableKind::Single(e) => format!("single-{e}"),
            TableKind::Blend(a, b) => format!("blend-{a}-{b}"),
        }
    }

    pub fn emotions(self) -> Vec<Emotion> {
        match self {
            TableKind::Single(e) => vec![e],
            TableKind::Blend(a, b) => vec![a, b],
        }
    }

    /// All 21 collections: 6 singles, then the 15 pairs.
    pub fn all() -> Vec<TableKind> {
        Emotion::ALL
            .into_iter()
            .map(TableKind::Single)
            .chain(Emotion::pairs().map(|(a, b)| TableKind::Blend(a, b)))
            .collect()
    }
}

/// One row: intensity term per emotion, contraction term per column.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub line: usize,
    pub intensity: Vec<usize>,
    pub cells: Vec<usize>,
}

/// A parsed rule table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub kind: TableKind,
    pub columns: Vec<Muscle>,
    /// In file order.
    pub rows: Vec<Row>,
}

/// The whole rule base: sets and the 21 tables (in [`TableKind::all`] order).
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBase {
    pub sets: Sets,
    pub tables: Vec<Table>,
}

macro_rules! embedded {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_str!(concat!("../rules/", $name)))),*]
    };
}

/// The default rule files, embedded in the binary.
pub const EMBEDDED: &[(&str, &str)] = embedded![
    "sets.txt",
    "single-sadness.table",
    "single-happiness.table",
    "single-anger.table",
    "single-fear.table",
    "single-disgust.table",
    "single-surprise.table",
    "blend-sadness-happiness.table",
    "blend-sadness-anger.table",
    "blend-sadness-fear.table",
    "blend-sadness-disgust.table",
    "blend-sadness-surprise.table",
    "blend-happiness-anger.table",
    "blend-happiness-fear.table",
    "blend-happiness-disgust.table",
    "blend-happiness-surprise.table",
    "blend-anger-fear.table",
    "blend-anger-disgust.table",
    "blend-anger-surprise.table",
    "blend-fear-disgust.table",
    "blend-fear-surprise.table",
    "blend-disgust-surprise.table",
];

impl RuleBase {
    /// The rule base shipped in the binary.
    pub fn embedded() -> RuleBase {
        let files: Vec<(String, String)> = EMBEDDED
            .iter()
            .map(|(n, t)| (n.to_string(), t.to_string()))
            .collect();
        RuleBase::from_files("rules", &files).expect("the embedded rule base is valid")
    }

    /// Reads a rule directory: `sets.txt`, `single-<emotion>.table` for
    /// the six emotions and `blend-<a>-<b>.table` for the 15 pairs.
    pub fn from_dir(dir: &Path) -> Result<RuleBase, RuleErrors> {
        let shown = dir.display().to_string();
        let entries = std::fs::read_dir(dir).map_err(|e| {
            RuleErrors(vec![RuleError {
                file: shown.clone(),
                line: 0,
                column: 0,
                message: format!("cannot read the rule directory: {e}"),
            }])
        })?;
        let mut files = Vec::new();
        let mut errors = Vec::new();
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().to_string();
            if name == "sets.txt" || name.ends_with(".table") {
                match std::fs::read_to_string(entry.path()) {
                    Ok(t) => files.push((name, t)),
                    Err(e) => errors.push(RuleError {
                        file: format!("{shown}/{name}"),
                        line: 0,
                        column: 0,
                        message: format!("cannot read: {e}"),
                    }),
                }
            }
        }
        files.sort();
        match RuleBase::from_files(&shown, &files) {
            Ok(rb) if errors.is_empty() => Ok(rb),
            Ok(_) => Err(RuleErrors(errors)),
            Err(RuleErrors(more)) => {
                errors.extend(more);
                Err(RuleErrors(errors))
            }
        }
    }

    /// Parses named file contents; `dir` prefixes file names in errors.
    pub fn from_files(dir: &str, files: &[(String, String)]) -> Result<RuleBase, RuleErrors> {
        let path = |n: &str| format!("{dir}/{n}");
        let mut errors = Vec::new();
        let sets = match files.iter().find(|(n, _)| n == "sets.txt") {
            Some((n, text)) => parse_sets(&path(n), text, &mut errors),
            None => {
                errors.push(RuleError {
                    file: path("sets.txt"),
                    line: 0,
                    column: 0,
                    message: "missing: the membership functions of the intensity and contraction universes".into(),
                });
                None
            }
        };
        let kinds = TableKind::all();
        for (n, _) in files {
            if n != "sets.txt" && !kinds.iter().any(|k| format!("{}.table", k.stem()) == *n) {
                errors.push(RuleError {
                    file: path(n),
                    line: 0,
                    column: 0,
                    message: "unexpected table; tables are named single-<emotion>.table or blend-<a>-<b>.table with a before b in the order sadness, happiness, anger, fear, disgust, surprise".into(),
                });
            }
        }
        let mut tables = Vec::new();
        for kind in kinds {
            let name = format!("{}.table", kind.stem());
            match files.iter().find(|(n, _)| *n == name) {
                None => errors.push(RuleError {
                    file: path(&name),
                    line: 0,
                    column: 0,
                    message: format!(
                        "missing: the rule table for {}",
                        match kind {
                            TableKind::Single(e) => format!("{e} alone"),
                            TableKind::Blend(a, b) => format!("the blend of {a} and {b}"),
                        }
                    ),
                }),
                Some((_, text)) => {
                    if let Some(sets) = &sets {
                        if let Some(t) = parse_table(&path(&name), kind, text, sets, &mut errors) {
                            tables.push(t);
                        }
                    }
                }
            }
        }
        if errors.is_empty() {
            Ok(RuleBase {
                sets: sets.expect("sets parsed"),
                tables,
            })
        } else {
            Err(RuleErrors(errors))
        }
    }

    pub fn table(&self, kind: TableKind) -> &Table {
        self.tables
            .iter()
            .find(|t| t.kind == kind)
            .expect("a rule base has every table")
    }
}

/// Words of a line (comment stripped) with 1-based columns.
fn words(line: &str) -> Vec<(usize, &str)> {
    let content = line.split('#').next().unwrap_or("");
    content
        .split_whitespace()
        .map(|w| (w.as_ptr() as usize - line.as_ptr() as usize + 1, w))
        .collect()
}

fn parse_sets(file: &str, text: &str, errors: &mut Vec<RuleError>) -> Option<Sets> {
    let start = errors.len();
    let err = |errors: &mut Vec<RuleError>, line, column, message: String| {
        errors.push(RuleError {
            file: file.to_string(),
            line,
            column,
            message,
        })
    };
    let mut universes: Vec<(String, Universe, usize)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let w = words(raw);
        if w.is_empty() {
            continue;
        }
        let indented = raw.starts_with([' ', '\t']);
        if !indented {
            if w.len() != 3 {
                err(
                    errors,
                    line,
                    w[0].0,
                    "expected a universe line `name min max`".into(),
                );
                continue;
            }
            let name = w[0].1;
            if name != "intensity" && name != "contraction" {
                err(
                    errors,
                    line,
                    w[0].0,
                    format!("unknown universe `{name}`; expected `intensity` or `contraction`"),
                );
                continue;
            }
            if universes.iter().any(|u| u.0 == name) {
                err(
                    errors,
                    line,
                    w[0].0,
                    format!("universe `{name}` is defined twice"),
                );
                continue;
            }
            let mut nums = [0.0; 2];
            let mut ok = true;
            for (k, &(col, s)) in w[1..].iter().enumerate() {
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => nums[k] = v,
                    _ => {
                        err(errors, line, col, format!("expected a number, found `{s}`"));
                        ok = false;
                    }
                }
            }
            if ok && nums[0] >= nums[1] {
                err(
                    errors,
                    line,
                    w[1].0,
                    format!("range {} {} must have min < max", nums[0], nums[1]),
                );
            }
            universes.push((
                name.to_string(),
                Universe {
                    min: nums[0],
                    max: nums[1],
                    terms: Vec::new(),
                },
                line,
            ));
        } else {
            let Some(u) = universes.last_mut() else {
                err(
                    errors,
                    line,
                    w[0].0,
                    "a term line needs a universe line (`intensity 0 1`) above it".into(),
                );
                continue;
            };
            let content = raw.split('#').next().unwrap_or("");
            let col0 = w[0].0;
            match fuzzy::parse_term(content.trim(), col0, line) {
                Ok(t) => {
                    if u.1.term_index(&t.name).is_some() {
                        err(
                            errors,
                            line,
                            col0,
                            format!("term `{}` is defined twice", t.name),
                        );
                    } else {
                        u.1.terms.push(t);
                    }
                }
                Err(e) => err(errors, e.line, e.column, e.message),
            }
        }
    }
    let mut take = |name: &str, errors: &mut Vec<RuleError>| -> Option<Universe> {
        match universes.iter().position(|u| u.0 == name) {
            Some(i) => {
                let (_, u, line) = universes.swap_remove(i);
                if u.terms.is_empty() {
                    err(errors, line, 1, format!("universe `{name}` has no terms"));
                }
                Some(u)
            }
            None => {
                err(errors, 0, 0, format!("missing the `{name}` universe (a line `{name} min max` followed by indented terms)"));
                None
            }
        }
    };
    let intensity = take("intensity", errors);
    let contraction = take("contraction", errors);
    if errors.len() > start {
        return None;
    }
    Some(Sets {
        intensity: intensity?,
        contraction: contraction?,
    })
}

/// `vl, l`: the intensity term names of a row.
fn row_names(sets: &Sets, terms: &[usize]) -> String {
    let names: Vec<&str> = terms
        .iter()
        .map(|&t| sets.intensity.terms[t].name.as_str())
        .collect();
    names.join(", ")
}

fn parse_table(
    file: &str,
    kind: TableKind,
    text: &str,
    sets: &Sets,
    errors: &mut Vec<RuleError>,
) -> Option<Table> {
    let start = errors.len();
    let mut err = |line, column, message: String| {
        errors.push(RuleError {
            file: file.to_string(),
            line,
            column,
            message,
        })
    };
    let emotions = kind.emotions();
    let k = emotions.len();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, words(l)))
        .filter(|(_, w)| !w.is_empty());
    let Some((header_line, header)) = lines.next() else {
        err(
            0,
            0,
            format!(
                "empty table; expected a header row `{} m1 m2 ...`",
                kind.emotions()
                    .iter()
                    .map(|e| e.id())
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
        );
        return None;
    };
    let mut columns = Vec::new();
    for (i, &(col, w)) in header.iter().enumerate() {
        if i < k {
            if w != emotions[i].id() {
                err(header_line, col, format!("expected `{}` here: this file holds the rules for {}, with the emotions in the paper's order", emotions[i], kind.stem()));
            }
            continue;
        }
        // An unknown or repeated column still takes its place, so the
        // rows below are checked cell by cell rather than by count.
        match Muscle::parse(w) {
            None => {
                err(header_line, col, format!("unknown muscle `{w}`; expected m1..m17, jaw, or a muscle id such as zygomatic_major"));
                columns.push(None);
            }
            Some(m) if columns.contains(&Some(m)) => {
                err(
                    header_line,
                    col,
                    format!("muscle `{w}` ({}) has two columns", m.id()),
                );
                columns.push(None);
            }
            Some(m) => columns.push(Some(m)),
        }
    }
    if header.len() <= k {
        err(header_line, 1, "the header names no muscle column".into());
    }
    let mut rows: Vec<Row> = Vec::new();
    // Intensity combinations seen, with their line, even on rows with bad cells.
    let mut seen: Vec<(Vec<usize>, usize)> = Vec::new();
    for (line, w) in lines {
        let want = k + columns.len();
        if w.len() != want {
            err(line, w[0].0, format!("expected {want} cells ({k} intensity term(s), then one per muscle column), found {}", w.len()));
            continue;
        }
        let mut intensity = Vec::new();
        let mut ok = true;
        for &(col, s) in &w[..k] {
            match sets.intensity.term_index(s) {
                Some(t) => intensity.push(t),
                None => {
                    err(
                        line,
                        col,
                        format!(
                            "unknown intensity term `{s}`; expected one of: {}",
                            sets.intensity.names()
                        ),
                    );
                    ok = false;
                }
            }
        }
        if ok {
            if let Some((_, first)) = seen.iter().find(|(c, _)| *c == intensity) {
                err(
                    line,
                    w[0].0,
                    format!(
                        "duplicate row for ({}); the first is at line {first}",
                        row_names(sets, &intensity)
                    ),
                );
                continue;
            }
            seen.push((intensity.clone(), line));
        }
        let mut cells = Vec::new();
        for &(col, s) in &w[k..] {
            let name = if s == "-" { NONE_TERM } else { s };
            match sets.contraction.term_index(name) {
                Some(t) => cells.push(t),
                None if s == "-" => {
                    err(line, col, format!("`-` stands for the contraction term `{NONE_TERM}`, which sets.txt does not define"));
                    ok = false;
                }
                None => {
                    err(
                        line,
                        col,
                        format!(
                            "unknown contraction term `{s}`; expected `-` or one of: {}",
                            sets.contraction.names()
                        ),
                    );
                    ok = false;
                }
            }
        }
        if !ok {
            continue;
        }
        rows.push(Row {
            line,
            intensity,
            cells,
        });
    }
    // Every combination of intensity terms needs its row.
    let n = sets.intensity.terms.len();
    let combos: Vec<Vec<usize>> = if k == 1 {
        (0..n).map(|i| vec![i]).collect()
    } else {
        (0..n)
            .flat_map(|i| (0..n).map(move |j| vec![i, j]))
            .collect()
    };
    for c in combos {
        if !seen.iter().any(|(r, _)| *r == c) {
            err(
                header_line,
                1,
                format!("missing the row for ({})", row_names(sets, &c)),
            );
        }
    }
    if errors.len() > start {
        return None;
    }
    let columns = columns
        .into_iter()
        .map(|c| c.expect("no error, so every column is known"))
        .collect();
    Some(Table {
        kind,
        columns,
        rows,
    })
}
