//! `fuzzyface study report`: the answers as the paper's Table 4.
//!
//! Items that share one list of options form a confusion matrix: one
//! column per item (headed by its intended answer), one row per option,
//! each cell the percentage of that item's answers, as Table 4 lays it out
//! ("intended" across, "recognised as" down). Beside each cell stands the
//! paper's value when the study is the paper's (the seven labels of
//! Table 4); an item alone with its options (the Figure 7 blend) gets its
//! answer counts, with the paper's counts for the anger + disgust blend.
//!
//! Statistics:
//! - **agreement** per item: the share of answers equal to the intended
//!   one;
//! - **Cohen's kappa** per matrix, treating the intended answer and the
//!   participant's as two raters over the matrix's answers:
//!   `k = (p_o - p_e) / (1 - p_e)`, with `p_o` the observed agreement and
//!   `p_e = sum_c p_intended(c) p_answered(c)`;
//! - a **95% Wilson score interval** for every cell's proportion `k / n`:
//!   `(p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`, `z = 1.96`.

use std::fmt::Write as _;

use super::store::{Answer, Session, StoredItem};
use crate::paper::{FIGURE7_ANSWERS, TABLE4, TABLE4_LABELS};

/// z for a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// One confusion matrix: the items sharing `options`.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    pub options: Vec<String>,
    /// Column headers: each item's intended answer (its id where two
    /// items intend the same answer).
    pub columns: Vec<String>,
    pub items: Vec<StoredItem>,
    /// `counts[row][column]`: answers `options[row]` to `items[column]`.
    pub counts: Vec<Vec<u32>>,
    /// Answers per item.
    pub totals: Vec<u32>,
    /// The paper's percentages for these cells, when the matrix is Table 4's.
    pub paper: Option<Vec<Vec<u32>>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub title: String,
    /// Sessions with at least one answer.
    pub participants: usize,
    /// Sessions started without an answer.
    pub unanswered: usize,
    pub complete: usize,
    pub answers: usize,
    pub matrices: Vec<Matrix>,
}

/// The Wilson score interval for `k` of `n`, as fractions.
pub fn wilson(k: u32, n: u32) -> (f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let centre = p + z2 / (2.0 * n);
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    let d = 1.0 + z2 / n;
    (
        ((centre - half) / d).max(0.0),
        ((centre + half) / d).min(1.0),
    )
}

impl Matrix {
    /// Cohen's kappa of intended against answered labels over this
    /// matrix's answers (NaN without answers or when chance agreement is 1).
    pub fn kappa(&self) -> f64 {
        let n: u32 = self.totals.iter().sum();
        if n == 0 {
            return f64::NAN;
        }
        let n = n as f64;
        let mut agree = 0.0;
        let mut chance = 0.0;
        for (r, option) in self.options.iter().enumerate() {
            let answered: u32 = self.counts[r].iter().sum();
            let intended: u32 = self
                .items
                .iter()
                .zip(&self.totals)
                .filter(|(i, _)| &i.intended == option)
                .map(|(_, &t)| t)
                .sum();
            chance += (answered as f64 / n) * (intended as f64 / n);
            for (c, item) in self.items.iter().enumerate() {
                if &item.intended == option {
                    agree += self.counts[r][c] as f64;
                }
            }
        }
        (agree / n - chance) / (1.0 - chance)
    }

    /// The share of item `c`'s answers that are its intended one.
    pub fn agreement(&self, c: usize) -> (u32, u32) {
        let row = self
            .options
            .iter()
            .position(|o| *o == self.items[c].intended);
        (row.map_or(0, |r| self.counts[r][c]), self.totals[c])
    }
}

/// Builds the report from what the database holds.
pub fn build(
    title: String,
    items: &[StoredItem],
    sessions: &[Session],
    answers: &[Answer],
) -> Report {
    let mut matrices: Vec<Matrix> = Vec::new();
    for item in items {
        let m = match matrices.iter_mut().find(|m| m.options == item.options) {
            Some(m) => m,
            None => {
                matrices.push(Matrix {
                    options: item.options.clone(),
                    columns: Vec::new(),
                    items: Vec::new(),
                    counts: vec![Vec::new(); item.options.len()],
                    totals: Vec::new(),
                    paper: None,
                });
                matrices.last_mut().expect("just pushed")
            }
        };
        m.items.push(item.clone());
        for row in &mut m.counts {
            row.push(0);
        }
        m.totals.push(0);
    }
    for a in answers {
        for m in &mut matrices {
            if let Some(c) = m.items.iter().position(|i| i.id == a.item) {
                if let Some(r) = m.options.iter().position(|o| *o == a.answer) {
                    m.counts[r][c] += 1;
                    m.totals[c] += 1;
                }
            }
        }
    }
    for m in &mut matrices {
        m.columns = m
            .items
            .iter()
            .map(|i| {
                let twice = m.items.iter().filter(|j| j.intended == i.intended).count() > 1;
                if twice {
                    i.id.clone()
                } else {
                    i.intended.clone()
                }
            })
            .collect();
        let labels: Vec<String> = TABLE4_LABELS.iter().map(|s| s.to_string()).collect();
        if m.options == labels && m.columns.iter().all(|c| labels.contains(c)) {
            m.paper = Some(
                labels
                    .iter()
                    .map(|row| {
                        let r = TABLE4_LABELS.iter().position(|l| l == row).unwrap_or(0);
                        m.columns
                            .iter()
                            .map(|col| {
                                TABLE4[r][TABLE4_LABELS.iter().position(|l| l == col).unwrap_or(0)]
                            })
                            .collect()
                    })
                    .collect(),
            );
        }
    }
    let participants = super::participants(answers);
    Report {
        title,
        participants,
        unanswered: sessions.len().saturating_sub(participants),
        complete: super::complete_sessions(items.len(), answers),
        answers: answers.len(),
        matrices,
    }
}

pub(super) fn percent(k: u32, n: u32) -> String {
    if n == 0 {
        "n/a".into()
    } else if k == 0 {
        "-".into()
    } else {
        format!("{:.0}%", 100.0 * k as f64 / n as f64)
    }
}

fn interval(k: u32, n: u32) -> String {
    let (lo, hi) = wilson(k, n);
    if lo.is_nan() {
        "n/a".into()
    } else {
        format!("{:.0}-{:.0}%", 100.0 * lo, 100.0 * hi)
    }
}

/// Figure 7's answers for the anger + disgust blend, when `m` is that item.
fn figure7(m: &Matrix) -> Option<Vec<u32>> {
    let options: Vec<&str> = FIGURE7_ANSWERS.iter().map(|a| a.0).collect();
    let same = m.items.len() == 1
        && m.items[0].intended == "anger and disgust"
        && m.options.iter().map(String::as_str).collect::<Vec<_>>() == options;
    same.then(|| FIGURE7_ANSWERS.iter().map(|a| a.1).collect())
}

impl Report {
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} participant(s), {} complete, {} answer(s){}",
            self.title,
            self.participants,
            self.complete,
            self.answers,
            if self.unanswered > 0 {
                format!(
                    " ({} more session(s) started without an answer)",
                    self.unanswered
                )
            } else {
                String::new()
            }
        );
        for m in &self.matrices {
            let _ = writeln!(s);
            if m.items.len() == 1 {
                self.single(&mut s, m);
            } else {
                self.matrix(&mut s, m);
            }
        }
        s
    }

    fn matrix(&self, s: &mut String, m: &Matrix) {
        let paper = m.paper.as_ref();
        let _ = writeln!(
            s,
            "Recognised as (down), by the face's intended expression (across){}:",
            if paper.is_some() {
                "; the paper's Table 4 in brackets"
            } else {
                ""
            }
        );
        let label_w = m
            .options
            .iter()
            .map(|o| o.chars().count())
            .max()
            .unwrap_or(0)
            .max(12)
            + 2;
        let cell_w = m
            .columns
            .iter()
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(0)
            .max(if paper.is_some() { 10 } else { 5 })
            + 2;
        let _ = write!(s, "{:label_w$}", "");
        for c in &m.columns {
            let _ = write!(s, "{c:>cell_w$}");
        }
        let _ = writeln!(s);
        for (r, option) in m.options.iter().enumerate() {
            let _ = write!(s, "{option:label_w$}");
            for c in 0..m.columns.len() {
                let mut cell = percent(m.counts[r][c], m.totals[c]);
                if let Some(p) = paper {
                    let pv = p[r][c];
                    let _ = write!(
                        cell,
                        " ({})",
                        if pv == 0 {
                            "-".to_string()
                        } else {
                            format!("{pv}%")
                        }
                    );
                }
                let _ = write!(s, "{cell:>cell_w$}");
            }
            let _ = writeln!(s);
        }
        let _ = write!(s, "{:label_w$}", "answers");
        for t in &m.totals {
            let _ = write!(s, "{t:>cell_w$}");
        }
        let _ = writeln!(s);
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "Agreement with the intended answer (95% Wilson interval){}:",
            if paper.is_some() {
                ", and the paper's"
            } else {
                ""
            }
        );
        for (c, col) in m.columns.iter().enumerate() {
            let (k, n) = m.agreement(c);
            let _ = write!(
                s,
                "  {col:label_w$}{k:>4} of {n:<4} {:>5}  [{}]",
                percent(k, n).replace('-', "0%"),
                interval(k, n)
            );
            if let Some(p) = paper {
                let r = m
                    .options
                    .iter()
                    .position(|o| *o == m.items[c].intended)
                    .unwrap_or(0);
                let _ = write!(s, "  paper {}%", p[r][c]);
            }
            let _ = writeln!(s);
        }
        let k = m.kappa();
        let n: u32 = m.totals.iter().sum();
        if k.is_nan() {
            let _ = writeln!(
                s,
                "Cohen's kappa, answers against intended expressions: n/a ({n} answers)"
            );
        } else {
            let _ = writeln!(
                s,
                "Cohen's kappa, answers against intended expressions: {k:.3} ({n} answers)"
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "95% Wilson interval of each cell:");
        let wide = cell_w.max(10);
        let _ = write!(s, "{:label_w$}", "");
        for c in &m.columns {
            let _ = write!(s, "{c:>wide$}");
        }
        let _ = writeln!(s);
        for (r, option) in m.options.iter().enumerate() {
            let _ = write!(s, "{option:label_w$}");
            for c in 0..m.columns.len() {
                let _ = write!(s, "{:>wide$}", interval(m.counts[r][c], m.totals[c]));
            }
            let _ = writeln!(s);
        }
    }

    fn single(&self, s: &mut String, m: &Matrix) {
        let item = &m.items[0];
        let paper = figure7(m);
        let n = m.totals[0];
        let _ = writeln!(
            s,
            "{} (intended: {}), {n} answer(s){}:",
            item.id,
            item.intended,
            if paper.is_some() {
                "; the paper's Figure 7 counts of 20 beside"
            } else {
                ""
            }
        );
        let w = m
            .options
            .iter()
            .map(|o| o.chars().count())
            .max()
            .unwrap_or(0)
            + 2;
        for (r, option) in m.options.iter().enumerate() {
            let k = m.counts[r][0];
            let mark = if *option == item.intended { "*" } else { " " };
            let _ = write!(
                s,
                " {mark}{option:w$}{k:>4} {:>5}  [{}]",
                percent(k, n).replace('-', "0%"),
                interval(k, n)
            );
            if let Some(p) = &paper {
                let _ = write!(s, "  paper {:>2}", p[r]);
            }
            let _ = writeln!(s);
        }
        let (k, n) = m.agreement(0);
        let _ = writeln!(
            s,
            "Agreement with the intended answer (*): {k} of {n} ({})",
            percent(k, n).replace('-', "0%")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::{wilson, Matrix, StoredItem};

    #[test]
    fn wilson_matches_known_values() {
        // 19 of 20: 0.7639 to 0.9911 (Wilson 1927; e.g. Newcombe 1998).
        let (lo, hi) = wilson(19, 20);
        assert!(
            (lo - 0.7639).abs() < 1e-4 && (hi - 0.9911).abs() < 1e-4,
            "{lo} {hi}"
        );
        let (lo, hi) = wilson(0, 20);
        assert!(lo == 0.0 && (hi - 0.1611).abs() < 1e-4, "{lo} {hi}");
    }

    #[test]
    fn kappa_of_a_perfect_and_a_chance_matrix() {
        let item = |id: &str| StoredItem {
            id: id.into(),
            position: 0,
            intended: id.into(),
            options: vec!["a".into(), "b".into()],
        };
        let mut m = Matrix {
            options: vec!["a".into(), "b".into()],
            columns: vec!["a".into(), "b".into()],
            items: vec![item("a"), item("b")],
            counts: vec![vec![10, 0], vec![0, 10]],
            totals: vec![10, 10],
            paper: None,
        };
        assert_eq!(m.kappa(), 1.0);
        m.counts = vec![vec![5, 5], vec![5, 5]];
        assert_eq!(m.kappa(), 0.0);
    }
}
