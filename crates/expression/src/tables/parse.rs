//! Parsing `sets.txt` and the table files, collecting every problem at
//! `file:line:column`.

use model::Muscle;

use super::{Row, RuleError, Sets, Table, TableKind, Universe, NONE_TERM};

/// Words of a line (comment stripped) with 1-based columns.
fn words(line: &str) -> Vec<(usize, &str)> {
    let content = line.split('#').next().unwrap_or("");
    content
        .split_whitespace()
        .map(|w| (w.as_ptr() as usize - line.as_ptr() as usize + 1, w))
        .collect()
}

/// Problems reported per file; past this many they are counted, not kept.
pub const MAX_ERRORS_PER_FILE: usize = 50;

/// Most terms in one universe of `sets.txt` (a blend table has a row per
/// pair of intensity terms).
pub const MAX_TERMS_PER_UNIVERSE: usize = 64;

/// Pushes a problem of `file` unless it already has
/// [`MAX_ERRORS_PER_FILE`] (counted in `dropped` then).
fn push_capped(
    errors: &mut Vec<RuleError>,
    start: usize,
    dropped: &std::cell::Cell<usize>,
    error: RuleError,
) {
    if errors.len() - start < MAX_ERRORS_PER_FILE {
        errors.push(error);
    } else {
        dropped.set(dropped.get() + 1);
    }
}

/// The line that stands for the problems not kept.
fn report_dropped(errors: &mut Vec<RuleError>, file: &str, dropped: usize) {
    if dropped > 0 {
        errors.push(RuleError::new(
            file,
            0,
            0,
            format!("... and {dropped} more problem(s) in this file; only the first {MAX_ERRORS_PER_FILE} are shown"),
        ));
    }
}

pub(super) fn parse_sets(file: &str, text: &str, errors: &mut Vec<RuleError>) -> Option<Sets> {
    let start = errors.len();
    let dropped = std::cell::Cell::new(0);
    let err = |errors: &mut Vec<RuleError>, line, column, message: String| {
        push_capped(
            errors,
            start,
            &dropped,
            RuleError::new(file, line, column, message),
        )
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
                Ok(_) if u.1.terms.len() == MAX_TERMS_PER_UNIVERSE => err(
                    errors,
                    line,
                    col0,
                    format!(
                        "more than {MAX_TERMS_PER_UNIVERSE} terms in universe `{}`",
                        u.0
                    ),
                ),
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
    report_dropped(errors, file, dropped.get());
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

pub(super) fn parse_table(
    file: &str,
    kind: TableKind,
    text: &str,
    sets: &Sets,
    errors: &mut Vec<RuleError>,
) -> Option<Table> {
    let emotions: Vec<&str> = kind.emotions().iter().map(|e| e.id()).collect();
    let what = format!(
        "this file holds the rules for {}, with the emotions in the paper's order",
        kind.stem()
    );
    let (columns, rows) = parse_rows(file, &emotions, &what, text, sets, errors)?;
    Some(Table {
        kind,
        columns,
        rows,
    })
}

/// A table's muscle columns and rows, its header naming the input
/// emotions `emotions` (`what` says why, in errors): the rule tables' own
/// format, for the paper's collections and for declared emotions.
pub(crate) fn parse_rows(
    file: &str,
    emotions: &[&str],
    what: &str,
    text: &str,
    sets: &Sets,
    errors: &mut Vec<RuleError>,
) -> Option<(Vec<Muscle>, Vec<Row>)> {
    let start = errors.len();
    let dropped = std::cell::Cell::new(0);
    let mut err = |line, column, message: String| {
        push_capped(
            errors,
            start,
            &dropped,
            RuleError::new(file, line, column, message),
        )
    };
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
                emotions.join(" ")
            ),
        );
        return None;
    };
    let mut columns = Vec::new();
    for (i, &(col, w)) in header.iter().enumerate() {
        if i < k {
            if w != emotions[i] {
                err(
                    header_line,
                    col,
                    format!("expected `{}` here: {what}", emotions[i]),
                );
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
    report_dropped(errors, file, dropped.get());
    if errors.len() > start {
        return None;
    }
    let columns = columns
        .into_iter()
        .map(|c| c.expect("no error, so every column is known"))
        .collect();
    Some((columns, rows))
}
