//! The timing of a block: every behaviour's sync points as seconds from
//! the block's start.
//!
//! Each behaviour's points form a chain in the standard's order, with a
//! default gap between neighbours (seconds):
//!
//! | behaviour | points | default gaps |
//! |---|---|---|
//! | `faceLexeme`, `faceFacs`, `ff:emotion` | start, attackPeak, relax, end | 0.3, 1.0, 0.3 |
//! | `gaze` | start, ready, relax, end | 0.25, 1.5, 0.25 |
//! | `head` | start, ready, strokeStart, stroke, strokeEnd, relax, end | 0.1, 0, then `0.6 × repetition − 0.2` split at the stroke, 0, 0.1 |
//! | `speech` | start, its `<sync>` markers, end | the time the text takes to say up to each marker, and all of it (fixed) |
//! | `faceShift`, `gazeShift`, `headDirectionShift` | start, end | 0.3 |
//! | `wait` | start, end | its `duration` (else 0) |
//!
//! The points a behaviour's attributes give are fixed (a time, or another
//! behaviour's point plus an offset, solved first); the others follow
//! from the nearest fixed ones by the default gaps, stretched
//! proportionally between two fixed points. Speech keeps its gaps: two of
//! its points given must be as far apart as the text takes. A behaviour
//! with no point given starts with the block. Errors (nothing is played):
//! a reference to a missing behaviour or sync point, a cycle of
//! references, points out of order (a negative duration), a point before
//! the block's start, or a reference to another block.
//!
//! `<before>` and `<after>` in a `<constraint>` are orders, met after the
//! rest: a behaviour that breaks one, and that no attribute of its own
//! places, is moved so that its point falls on the other (the least
//! move); an order between points that attributes fix is an error.

use super::{At, Behaviour, Block, Kind, Order, SyncRef};
use crate::source::FileError;
use crate::VisemeTrack;

/// One behaviour's solved sync points, in chain order.
#[derive(Debug, Clone, PartialEq)]
pub struct Scheduled {
    pub id: String,
    pub element: String,
    pub points: Vec<(String, f64)>,
}

impl Scheduled {
    /// The time of a sync point.
    pub fn at(&self, sync: &str) -> Option<f64> {
        self.points.iter().find(|p| p.0 == sync).map(|p| p.1)
    }
}

/// A block's solved timing.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    pub block: String,
    pub behaviours: Vec<Scheduled>,
    /// The latest `end`.
    pub end: f64,
}

impl Schedule {
    pub fn behaviour(&self, id: &str) -> Option<&Scheduled> {
        self.behaviours.iter().find(|b| b.id == id)
    }
}

/// The time the text takes to say (the spelling rules' timing,
/// [`VisemeTrack::from_text`]); 0 for text without letters.
fn spoken(text: &str) -> f64 {
    VisemeTrack::from_text(text, 0.0).map_or(0.0, |t| t.spoken_until())
}

/// A behaviour's chain: point names and the default gaps between them;
/// `true` when the gaps are fixed (speech).
fn chain(b: &Behaviour) -> (Vec<String>, Vec<f64>, bool) {
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    match &b.kind {
        Kind::FaceLexeme { .. } | Kind::FaceFacs { .. } | Kind::Emotion { .. } => (
            names(&["start", "attackPeak", "relax", "end"]),
            vec![0.3, 1.0, 0.3],
            false,
        ),
        Kind::Gaze { .. } => (
            names(&["start", "ready", "relax", "end"]),
            vec![0.25, 1.5, 0.25],
            false,
        ),
        Kind::Head { repetition, .. } => {
            let half = (0.6 * f64::from(*repetition) - 0.2).max(0.1) / 2.0;
            (
                names(&super::SYNC_POINTS),
                vec![0.1, 0.0, half, half, 0.0, 0.1],
                false,
            )
        }
        Kind::Speech { text, markers } => {
            let mut n = vec!["start".to_string()];
            let mut at = vec![0.0];
            for (id, before) in markers {
                n.push(id.clone());
                at.push(spoken(before));
            }
            n.push("end".into());
            // The end: where the track's speech weight starts to fade.
            let end = VisemeTrack::from_text(text, 0.0).map_or(0.0, |t| t.extent().1);
            at.push(end.max(*at.last().unwrap_or(&0.0)));
            let gaps = at.windows(2).map(|w| w[1] - w[0]).collect();
            (n, gaps, true)
        }
        Kind::Wait { duration } => (
            names(&["start", "end"]),
            vec![duration.unwrap_or(0.0)],
            false,
        ),
        Kind::FaceShift { .. } | Kind::GazeShift { .. } | Kind::HeadDirectionShift { .. } => {
            (names(&["start", "end"]), vec![0.3], false)
        }
    }
}

/// The block's schedule with its `<before>` and `<after>` met: solved,
/// then each broken order's `later` behaviour (when no attribute of its
/// own places it) put onto its `earlier` point and solved again, until
/// none is broken. An order that cannot be met is an error at its line.
pub(super) fn solve(block: &Block) -> Result<Schedule, FileError> {
    if block.orders.is_empty() {
        return solve_once(block);
    }
    let err = |o: &Order, message: String| FileError {
        file: block.file.clone(),
        line: o.line,
        column: o.column,
        field: "ref".into(),
        message,
    };
    let time = |s: &Schedule, r: &SyncRef, o: &Order| {
        let b = s
            .behaviour(&r.behaviour)
            .expect("the reader checked the id");
        b.at(&r.sync).map(|t| t + r.offset).ok_or_else(|| {
            let known: Vec<&str> = b.points.iter().map(|p| p.0.as_str()).collect();
            err(
                o,
                format!(
                    "`{}` has no sync point `{}` (it has {})",
                    r.behaviour,
                    r.sync,
                    known.join(", ")
                ),
            )
        })
    };
    let mut b = block.clone();
    // Behaviours an order has placed: their one sync, replaced as orders
    // move them later.
    let mut placed: Vec<usize> = Vec::new();
    // Each round moves one behaviour later onto a point of the last
    // round's schedule; more rounds than orders times behaviours is a
    // chase with no end.
    for _ in 0..=block.orders.len() * block.behaviours.len() {
        let s = solve_once(&b)?;
        let mut broken = None;
        for o in &block.orders {
            let (e, l) = (time(&s, &o.earlier, o)?, time(&s, &o.later, o)?);
            if l < e - 1e-6 {
                broken = Some((o, e, l));
                break;
            }
        }
        let Some((o, e, l)) = broken else {
            return Ok(s);
        };
        let k = b
            .behaviours
            .iter()
            .position(|x| x.id == o.later.behaviour)
            .expect("checked");
        let ours = placed.contains(&k);
        if !b.behaviours[k].syncs.is_empty() && !ours {
            return Err(err(o, format!(
                "cannot be met: `{}:{}` is at {l:.3} s, before `{}:{}` at {e:.3} s, and its own attributes (or a <synchronize>) place `{}`",
                o.later.behaviour, o.later.sync, o.earlier.behaviour, o.earlier.sync, o.later.behaviour
            )));
        }
        let at = At::Ref {
            block: None,
            behaviour: o.earlier.behaviour.clone(),
            sync: o.earlier.sync.clone(),
            offset: o.earlier.offset - o.later.offset,
        };
        let moved = &mut b.behaviours[k];
        moved.syncs.clear();
        moved
            .syncs
            .push((o.later.sync.clone(), at, (o.line, o.column)));
        if !ours {
            placed.push(k);
        }
    }
    Err(err(&block.orders[0], "the <before> and <after> constraints cannot all be met: moving one behaviour breaks another".into()))
}

fn solve_once(block: &Block) -> Result<Schedule, FileError> {
    let err = |pos: (usize, usize), field: &str, message: String| FileError {
        file: block.file.clone(),
        line: pos.0,
        column: pos.1,
        field: field.to_string(),
        message,
    };
    let n = block.behaviours.len();
    let mut solved: Vec<Option<Scheduled>> = vec![None; n];
    let mut left = n;
    while left > 0 {
        let mut progress = false;
        for (k, b) in block.behaviours.iter().enumerate() {
            if solved[k].is_some() {
                continue;
            }
            // Ready when every reference's behaviour is solved.
            let mut ready = true;
            for (attr, at, pos) in &b.syncs {
                if let At::Ref {
                    block: other,
                    behaviour,
                    ..
                } = at
                {
                    if let Some(o) = other.as_deref().filter(|o| *o != block.id) {
                        return Err(err(*pos, &format!("{}.{attr}", b.id), format!("refers to the block `{o}`; a block's schedule is solved on its own, so refer to this block's behaviours (or `{}:...`)", block.id)));
                    }
                    match block.behaviours.iter().position(|x| &x.id == behaviour) {
                        None => {
                            let known: Vec<&str> =
                                block.behaviours.iter().map(|x| x.id.as_str()).collect();
                            return Err(err(*pos, &format!("{}.{attr}", b.id), format!("refers to `{behaviour}`, which is no behaviour of this block (they are {})", known.join(", "))));
                        }
                        Some(j) if solved[j].is_none() => ready = false,
                        Some(_) => {}
                    }
                }
            }
            if !ready {
                continue;
            }
            solved[k] = Some(place(b, &solved, block, &err)?);
            left -= 1;
            progress = true;
        }
        if !progress {
            let (_, b) = block
                .behaviours
                .iter()
                .enumerate()
                .find(|(k, _)| solved[*k].is_none())
                .expect("one is left");
            let (attr, _, pos) = b
                .syncs
                .iter()
                .find(|s| matches!(s.1, At::Ref { .. }))
                .expect("an unsolved behaviour waits on a reference");
            return Err(err(
                *pos,
                &format!("{}.{attr}", b.id),
                "is part of a cycle of references: no behaviour of it can start first".into(),
            ));
        }
    }
    let behaviours: Vec<Scheduled> = solved.into_iter().map(|s| s.expect("solved")).collect();
    let end = behaviours
        .iter()
        .filter_map(|b| b.at("end"))
        .fold(0.0, f64::max);
    Ok(Schedule {
        block: block.id.clone(),
        behaviours,
        end,
    })
}

/// An error at a line and column, for a field.
type ErrorAt<'a> = dyn Fn((usize, usize), &str, String) -> FileError + 'a;

/// One behaviour's points, its references' behaviours solved.
fn place(
    b: &Behaviour,
    solved: &[Option<Scheduled>],
    block: &Block,
    err: &ErrorAt<'_>,
) -> Result<Scheduled, FileError> {
    let (names, gaps, rigid) = chain(b);
    let mut fixed: Vec<(usize, f64, (usize, usize), &str)> = Vec::new();
    for (attr, at, pos) in &b.syncs {
        let field = format!("{}.{attr}", b.id);
        let i = names
            .iter()
            .position(|n| n == attr)
            .expect("the reader checked the name");
        let t = match at {
            At::Time(t) => *t,
            At::Ref {
                behaviour,
                sync,
                offset,
                ..
            } => {
                let j = block
                    .behaviours
                    .iter()
                    .position(|x| &x.id == behaviour)
                    .expect("checked");
                let other = solved[j].as_ref().expect("solved first");
                match other.at(sync) {
                    Some(t) => t + offset,
                    None => {
                        let known: Vec<&str> = other.points.iter().map(|p| p.0.as_str()).collect();
                        return Err(err(
                            *pos,
                            &field,
                            format!(
                                "`{behaviour}` has no sync point `{sync}` (it has {})",
                                known.join(", ")
                            ),
                        ));
                    }
                }
            }
        };
        fixed.push((i, t, *pos, attr.as_str()));
    }
    fixed.sort_by_key(|f| f.0);
    if fixed.is_empty() {
        fixed.push((0, 0.0, (b.line, b.column), "start"));
    }
    for w in fixed.windows(2) {
        if w[1].1 < w[0].1 {
            return Err(err(
                w[1].2,
                &format!("{}.{}", b.id, w[1].3),
                format!(
                    "is at {:.3} s, before its `{}` at {:.3} s: a negative duration",
                    w[1].1, w[0].3, w[0].1
                ),
            ));
        }
    }
    let mut t = vec![f64::NAN; names.len()];
    let (first, last) = (fixed[0], fixed[fixed.len() - 1]);
    if rigid {
        let offset = |i: usize| gaps[..i].iter().sum::<f64>();
        let start = first.1 - offset(first.0);
        for f in &fixed[1..] {
            let want = start + offset(f.0);
            if (f.1 - want).abs() > 1e-3 {
                return Err(err(f.2, &format!("{}.{}", b.id, f.3), format!("is at {:.3} s, but the speech reaches it at {want:.3} s: speech keeps its own pace", f.1)));
            }
        }
        for (i, x) in t.iter_mut().enumerate() {
            *x = start + offset(i);
        }
    } else {
        for f in &fixed {
            t[f.0] = f.1;
        }
        for i in (0..first.0).rev() {
            t[i] = t[i + 1] - gaps[i];
        }
        for i in last.0 + 1..names.len() {
            t[i] = t[i - 1] + gaps[i - 1];
        }
        for w in fixed.windows(2) {
            let (a, b_) = (w[0].0, w[1].0);
            let span: f64 = gaps[a..b_].iter().sum();
            let mut acc = 0.0;
            for i in a + 1..b_ {
                acc += gaps[i - 1];
                let share = if span > 0.0 {
                    acc / span
                } else {
                    (i - a) as f64 / (b_ - a) as f64
                };
                t[i] = w[0].1 + share * (w[1].1 - w[0].1);
            }
        }
    }
    if let Some(i) = t.iter().position(|&x| x < -1e-9) {
        return Err(err(
            (b.line, b.column),
            &format!("{}.{}", b.id, names[i]),
            format!("would be at {:.3} s, before the block starts", t[i]),
        ));
    }
    Ok(Scheduled {
        id: b.id.clone(),
        element: b.element.clone(),
        // To the microsecond: sums of the default gaps print cleanly.
        points: names
            .into_iter()
            .zip(t.into_iter().map(|x| (x.max(0.0) * 1e6).round() / 1e6))
            .collect(),
    })
}

/// `s` with `&`, `<`, `>` and `"` escaped for XML text and attributes.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// ` characterId="..."` of a block's character, or nothing.
fn character_attr(character: Option<&str>) -> String {
    character.map_or(String::new(), |c| format!(" characterId=\"{}\"", escape(c)))
}

/// BML 1.0's `blockProgress` for `block`'s `end` (`start` with `end` false)
/// at `global_time` seconds.
pub fn block_progress(block: &str, end: bool, character: Option<&str>, global_time: f64) -> String {
    format!(
        "<blockProgress xmlns=\"{}\" id=\"{}:{}\" globalTime=\"{global_time}\"{}/>",
        super::BML_NAMESPACE,
        escape(block),
        if end { "end" } else { "start" },
        character_attr(character)
    )
}

/// BML 1.0's `warningFeedback` about `block` (empty: not known) of `kind`.
pub fn warning_feedback(block: &str, kind: &str, character: Option<&str>, message: &str) -> String {
    format!(
        "<warningFeedback xmlns=\"{}\" id=\"{}\" type=\"{}\"{}>{}</warningFeedback>",
        super::BML_NAMESPACE,
        escape(block),
        escape(kind),
        character_attr(character),
        escape(message)
    )
}

impl Schedule {
    /// BML 1.0's feedback for playing `block` as scheduled from `start`
    /// seconds of the realizer's clock (`globalTime` is `start` plus the
    /// block's time), with the time each is due from the block's start, in
    /// time order: the block's start, a `warningFeedback` for each warning
    /// (at 0), every behaviour's sync points (`syncPointProgress`), the
    /// block's end.
    pub fn feedback(&self, block: &Block, start: f64) -> Vec<(f64, String)> {
        let character = block.character_id.as_deref();
        let attr = character_attr(character);
        let ns = super::BML_NAMESPACE;
        let id = escape(&self.block);
        let mut out = vec![(0.0, block_progress(&self.block, false, character, start))];
        for w in &block.warnings {
            let message = format!("line {}, column {}: {}", w.line, w.column, w.message);
            out.push((
                0.0,
                warning_feedback(&self.block, "UNSUPPORTED", character, &message),
            ));
        }
        for b in &self.behaviours {
            for (p, t) in &b.points {
                out.push((
                    *t,
                    format!(
                        "<syncPointProgress xmlns=\"{ns}\" id=\"{id}:{}:{}\" time=\"{t}\" globalTime=\"{}\"{attr}/>",
                        escape(&b.id),
                        escape(p),
                        start + t
                    ),
                ));
            }
        }
        out.push((
            self.end,
            block_progress(&self.block, true, character, start + self.end),
        ));
        // Stable: the start first, then by time.
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }
}
