//! `fmcv --jsonl`: one ESV JSON object per line in, one FMCV JSON object
//! per line out, in blocks of 64 KiB, and whenever no more input is
//! waiting (an agent writing a line at a time gets each answer at once).
//! A bad line is answered by a `{"line": N, "error": ...}` object and the
//! stream goes on. A line with a `"time"` (seconds, not decreasing) and
//! optionally a `"state"` also steps the living face (seeded by `--seed`),
//! and its answer gains `state`, `gaze`, `blink`, `head` and `breath`.

use std::io::{BufRead, Write};
use std::process::ExitCode;

use anyhow::{Context, Result};
use expression::{DisplayRules, System};

use super::lines::{read_line_capped, timed_line, MAX_LINE};
use crate::wire::{Line, Outputs};

pub fn run(
    system: &System,
    rules: Option<&DisplayRules>,
    output: Outputs,
    set: &expression::EmotionSet,
) -> Result<ExitCode> {
    let stdin = std::io::stdin();
    let mut input = std::io::BufReader::with_capacity(1 << 16, stdin.lock());
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut scratch = system.scratch();
    let performer = expression::Performer::new(system).with_display(rules);
    let mut line = Vec::new();
    let mut buf = String::new();
    let mut bytes = Vec::with_capacity(1 << 17);
    let mut failed = 0usize;
    let mut n = 0usize;
    // The living face, made by the first line with a time.
    let mut behaviour: Option<(expression::Behaviour, f64)> = None;
    // Without display rules and for the FMCV alone, the common line takes
    // the allocation-free reader (stream::jsonl) and writer (wire::jsonl).
    let fast = rules.is_none() && output == Outputs::Fmcv;
    let mut writer = crate::wire::jsonl::FmcvWriter::default();
    crate::io::lines::hint_if_terminal("fmcv --jsonl", "ESV JSON objects");
    loop {
        if input.buffer().is_empty() {
            // Reading on would wait: what is answered goes out first.
            out.write_all(&bytes).map_err(crate::io::stdout::error)?;
            bytes.clear();
            out.flush().map_err(crate::io::stdout::error)?;
        }
        // The fast path reads a whole line in the input buffer in place.
        if fast && n > 0 {
            let chunk = input.fill_buf().context("reading stdin")?;
            if let Some((felt, len)) = crate::stream::jsonl::esv_line(chunk) {
                input.consume(len);
                n += 1;
                let x = system.evaluate_with(&felt, &mut scratch);
                writer.line(&mut bytes, &x);
                bytes.push(b'\n');
                // Lines gather in `bytes`, written in blocks of 64 KiB.
                if bytes.len() >= 1 << 16 {
                    out.write_all(&bytes).map_err(crate::io::stdout::error)?;
                    bytes.clear();
                }
                continue;
            }
        }
        let Some(read) =
            read_line_capped(&mut input, &mut line, MAX_LINE).context("reading stdin")?
        else {
            break;
        };
        n += 1;
        if !bytes.is_empty() {
            out.write_all(&bytes).map_err(crate::io::stdout::error)?;
            bytes.clear();
        }
        let Some(parsed) = timed_line(read, &line, n) else {
            continue;
        };
        buf.clear();
        let parsed = parsed.and_then(|(felt, moment)| match (moment, &behaviour) {
            (Some(m), Some((_, last))) if m.time < *last => Err(format!(
                "field `time`: time goes backwards ({} after {last}); lines must not go back in time",
                m.time
            )),
            _ => Ok((felt, moment)),
        });
        match parsed {
            Ok((felt, moment)) => {
                let p = performer.perform(&felt, 0.0, &mut scratch);
                let shown = rules.map(|_| (&felt, &p.displayed));
                let mut l = Line::of(&p.expression, shown, output);
                let motion = moment.map(|m| {
                    let (b, last) = behaviour.get_or_insert_with(|| {
                        let live = expression::Liveliness::default();
                        (
                            expression::Behaviour::new(
                                live,
                                Default::default(),
                                system.config().seed,
                            ),
                            0.0,
                        )
                    });
                    *last = m.time;
                    let ctx = expression::behaviour::Context::shown(system, m.state, &p.displayed);
                    (b.at(m.time, &ctx), m.state)
                });
                l.motion = motion.as_ref().map(|(m, s)| (m, *s));
                buf.push_str(&l.text());
            }
            Err(e) => match declared_line(set, system, rules, &line, output) {
                Some(Ok(text)) => buf.push_str(&text),
                other => {
                    failed += 1;
                    // A line of declared names that fails says why in the
                    // set's terms; any other keeps its own error.
                    let e = match other {
                        Some(Err(d)) => d,
                        _ => e,
                    };
                    let bad = crate::wire::BadLine { line: n, error: &e };
                    buf.push_str(&serde_json::to_string(&bad).expect("the line serializes"));
                }
            },
        }
        buf.push('\n');
        out.write_all(buf.as_bytes())
            .map_err(crate::io::stdout::error)?;
    }
    out.write_all(&bytes).map_err(crate::io::stdout::error)?;
    out.flush().map_err(crate::io::stdout::error)?;
    if failed > 0 {
        crate::errln!(
            "error: {failed} of {n} line(s) failed; see the {{\"line\":N,\"error\":...}} objects"
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// A line naming emotions beyond the six (`{"pain": 0.7, "anger": 0.2}`),
/// shown by the emotion set ([`expression::EmotionSet::show`]): `None` when
/// the line names none (its own error stands), else its answer or why not.
fn declared_line(
    set: &expression::EmotionSet,
    system: &System,
    rules: Option<&DisplayRules>,
    line: &[u8],
    output: Outputs,
) -> Option<Result<String, String>> {
    let v: serde_json::Value = serde_json::from_slice(line).ok()?;
    Some(crate::params::examples::declared(set, &v)?.map(|mut felt| {
        if let Some(d) = rules {
            felt.esv = d.apply(&felt.esv);
        }
        let shown = set.show(system, &felt);
        crate::wire::text(&crate::wire::emotions::ShownJson {
            shown: &shown,
            sel: output,
        })
    }))
}
