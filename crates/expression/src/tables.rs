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

mod parse;
pub(crate) use parse::parse_rows;
use parse::{parse_sets, parse_table};

/// One problem in a rule file: the same as every other file error
/// (`file:line:column: message`).
pub type RuleError = crate::FileError;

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
    min: f64,
    max: f64,
    terms: Vec<Term>,
}

impl Universe {
    /// The lower end of the universe.
    pub fn min(&self) -> f64 {
        self.min
    }
    /// The upper end of the universe.
    pub fn max(&self) -> f64 {
        self.max
    }
    /// The terms, in file order.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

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
    intensity: Universe,
    contraction: Universe,
}

impl Sets {
    /// The intensity universe [0, 1] of every emotion input.
    pub fn intensity(&self) -> &Universe {
        &self.intensity
    }
    /// The contraction universe of every muscle output.
    pub fn contraction(&self) -> &Universe {
        &self.contraction
    }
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
    line: usize,
    intensity: Vec<usize>,
    cells: Vec<usize>,
}

impl Row {
    /// The 1-based line of the row in its file.
    pub fn line(&self) -> usize {
        self.line
    }
    /// One intensity term index per emotion of the table.
    pub fn intensity(&self) -> &[usize] {
        &self.intensity
    }
    /// One contraction term index per column.
    pub fn cells(&self) -> &[usize] {
        &self.cells
    }
}

/// A parsed rule table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    kind: TableKind,
    columns: Vec<Muscle>,
    /// In file order.
    rows: Vec<Row>,
}

impl Table {
    /// Which rule collection this is.
    pub fn kind(&self) -> TableKind {
        self.kind
    }
    /// The muscle columns, in file order.
    pub fn columns(&self) -> &[Muscle] {
        &self.columns
    }
    /// The rows, in file order.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }
}

/// The whole rule base: sets and the 21 tables (in [`TableKind::all`] order).
///
/// It is only made by parsing ([`RuleBase::embedded`], [`RuleBase::from_dir`],
/// [`RuleBase::from_files`]), which checks every table against the sets, and
/// is read-only afterwards, so [`crate::System::new`] can build its engines
/// without checking again.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBase {
    sets: Sets,
    tables: Vec<Table>,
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
    /// The membership functions of both universes.
    pub fn sets(&self) -> &Sets {
        &self.sets
    }
    /// The 21 tables, in [`TableKind::all`] order.
    pub fn tables(&self) -> &[Table] {
        &self.tables
    }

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
            RuleErrors(vec![RuleError::new(
                shown.clone(),
                0,
                0,
                format!("cannot read the rule directory: {e}"),
            )])
        })?;
        let mut files = Vec::new();
        let mut errors = Vec::new();
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().to_string();
            if name == "sets.txt" || name.ends_with(".table") {
                match crate::source::read_text(&entry.path()) {
                    Ok(t) => files.push((name, t)),
                    Err(e) => errors.push(RuleError::new(format!("{shown}/{name}"), 0, 0, e)),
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
                errors.push(RuleError::new(
                    path("sets.txt"),
                    0,
                    0,
                    "missing: the membership functions of the intensity and contraction universes",
                ));
                None
            }
        };
        let kinds = TableKind::all();
        for (n, _) in files {
            if n != "sets.txt" && !kinds.iter().any(|k| format!("{}.table", k.stem()) == *n) {
                errors.push(RuleError::new(
                    path(n),
                    0,
                    0,
                    "unexpected table; tables are named single-<emotion>.table or blend-<a>-<b>.table with a before b in the order sadness, happiness, anger, fear, disgust, surprise",
                ));
            }
        }
        let mut tables = Vec::new();
        for kind in kinds {
            let name = format!("{}.table", kind.stem());
            match files.iter().find(|(n, _)| *n == name) {
                None => errors.push(RuleError::new(
                    path(&name),
                    0,
                    0,
                    format!(
                        "missing: the rule table for {}",
                        match kind {
                            TableKind::Single(e) => format!("{e} alone"),
                            TableKind::Blend(a, b) => format!("the blend of {a} and {b}"),
                        }
                    ),
                )),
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
