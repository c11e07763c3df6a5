//! `fuzzyface fmcv`: the FMCV of one ESV (a table or JSON), or of a
//! stream of ESVs, one JSON object per line (`--jsonl`).

use std::fmt::Write as _;
use std::io::{BufRead, Write};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Args;
use expression::{DisplayRules, Emotion, Esv, Expression, System};

use crate::commands::*;

#[derive(Args)]
pub struct FmcvArgs {
    #[command(flatten)]
    pub emotions: EmotionFlags,
    #[command(flatten)]
    pub system: SystemArgs,
    #[command(flatten)]
    pub display: DisplayArgs,
    /// What to report: the FMCV, FACS action units, ARKit blendshapes, or all.
    #[arg(long, value_enum, default_value = "fmcv")]
    pub output: Outputs,
    /// Print one JSON object instead of a table.
    #[arg(long, conflicts_with = "jsonl")]
    pub json: bool,
    /// Read one ESV JSON object per line from stdin, write one JSON result per line.
    #[arg(long)]
    pub jsonl: bool,
}

pub fn table(esv: &Esv, x: &Expression, sel: Outputs) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "mode      {}", x.mode.name());
    let emotions: Vec<String> = x
        .mode
        .emotions()
        .iter()
        .map(|e| format!("{e} {:.3}", esv.get(*e)))
        .collect();
    let _ = writeln!(
        s,
        "emotions  {}",
        if emotions.is_empty() {
            "(none above the threshold)".into()
        } else {
            emotions.join(", ")
        }
    );
    let bar = |v: f64| "#".repeat((v * 20.0).round() as usize);
    if sel.fmcv() {
        let _ = writeln!(s, "\n{:<4} {:<30} {:<8} value", "no.", "muscle", "FACS");
        for (m, v) in x.fmcv.iter() {
            let _ = writeln!(
                s,
                "{:<4} {:<30} {:<8} {v:.4}  {}",
                m.column(),
                m.id(),
                m.action_units(),
                bar(v)
            );
        }
    }
    if sel.au() {
        let _ = writeln!(s, "\n{:<6} value", "AU");
        for (a, v) in expression::action_units(&x.fmcv) {
            let _ = writeln!(s, "{a:<6} {v:.4}  {}", bar(v));
        }
    }
    if sel.arkit() {
        let _ = writeln!(
            s,
            "\n{:<20} value   (the other ARKit shapes are 0)",
            "ARKit"
        );
        for (a, v) in expression::arkit(&x.fmcv) {
            if v > 0.0 {
                let _ = writeln!(s, "{a:<20} {v:.4}  {}", bar(v));
            }
        }
    }
    s
}

pub fn fmcv(args: &FmcvArgs) -> Result<ExitCode> {
    let system = system(&args.system)?;
    let rules = args.display.load()?;
    if args.jsonl {
        if args.emotions.any() {
            bail!("--jsonl reads the ESVs from stdin; drop the emotion flags");
        }
        return stream(&system, rules.as_ref(), args.output);
    }
    let felt = args.emotions.esv()?;
    let p = expression::Performer::new(&system)
        .with_display(rules.as_ref())
        .show(&felt);
    let (esv, x) = (p.displayed, p.expression);
    let shown = rules.as_ref().map(|_| (&felt, &esv));
    if args.json {
        let mut s = String::new();
        json_line(&mut s, &x, shown, args.output);
        crate::outln!("{s}")?;
    } else {
        if rules.is_some() {
            let fmt = |e: &Esv| {
                Emotion::ALL
                    .iter()
                    .filter(|m| e.get(**m) > 0.0)
                    .map(|m| format!("{m} {:.3}", e.get(*m)))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            crate::outln!("felt      {}", fmt(&felt))?;
            crate::outln!("displayed {}", fmt(&esv))?;
        }
        crate::stdout::print(&table(&esv, &x, args.output))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// One line of `--jsonl`: an ESV object, checked as the HTTP API checks
/// a request body ([`crate::params::input`]).
pub fn parse_line(line: &str) -> Result<Esv, String> {
    let v = crate::params::json(line.as_bytes()).map_err(|e| e.to_string())?;
    crate::params::esv(&v).map_err(|e| e.to_string())
}

/// The longest `--jsonl` line read (1 MiB); a longer one is reported as a
/// bad line and skipped.
pub const MAX_LINE: usize = 1 << 20;

/// How [`read_line_capped`] found a line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Line {
    /// In `buf`, without its newline.
    Whole,
    /// Longer than the cap, with this many bytes: skipped to its end, `buf`
    /// holds only the start.
    TooLong(usize),
}

/// Reads one line of bytes into `buf` (cleared first), keeping at most
/// `cap` bytes; `None` at the end of the input.
pub fn read_line_capped(
    input: &mut impl BufRead,
    buf: &mut Vec<u8>,
    cap: usize,
) -> std::io::Result<Option<Line>> {
    buf.clear();
    let mut len = 0usize;
    loop {
        let chunk = input.fill_buf()?;
        if chunk.is_empty() {
            return Ok((len > 0).then_some(if len > cap {
                Line::TooLong(len)
            } else {
                Line::Whole
            }));
        }
        let (part, end) = match chunk.iter().position(|&b| b == b'\n') {
            Some(i) => (&chunk[..i], Some(i + 1)),
            None => (chunk, None),
        };
        len += part.len();
        let room = cap.saturating_sub(buf.len());
        buf.extend_from_slice(&part[..part.len().min(room)]);
        let used = end.unwrap_or(chunk.len());
        input.consume(used);
        if end.is_some() {
            return Ok(Some(if len > cap {
                Line::TooLong(len)
            } else {
                Line::Whole
            }));
        }
    }
}

/// Line `n` of an ESV stream as [`read_line_capped`] read it: the ESV, the
/// error to report, or `None` for a blank line (a UTF-8 byte-order mark
/// before the first line is allowed).
pub fn esv_line(read: Line, line: &[u8], n: usize) -> Option<Result<Esv, String>> {
    let bytes = if n == 1 {
        line.strip_prefix(b"\xef\xbb\xbf").unwrap_or(line)
    } else {
        line
    };
    Some(match (read, std::str::from_utf8(bytes)) {
        (Line::TooLong(len), _) => Err(format!(
            "the line is {len} bytes, longer than {MAX_LINE}; an ESV line is a small JSON object"
        )),
        (Line::Whole, Err(e)) => Err(format!(
            "not UTF-8 (byte {} of the line); lines are UTF-8 JSON",
            e.valid_up_to() + 1
        )),
        (Line::Whole, Ok(text)) if text.trim().is_empty() => return None,
        (Line::Whole, Ok(text)) => parse_line(text.trim()),
    })
}

pub fn stream(system: &System, rules: Option<&DisplayRules>, output: Outputs) -> Result<ExitCode> {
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
    // Without display rules and for the FMCV alone, the common line takes
    // the allocation-free reader and writer (commands::jsonl).
    let fast = rules.is_none() && output == Outputs::Fmcv;
    let mut writer = crate::commands::jsonl::FmcvWriter::default();
    loop {
        // The fast path reads a whole line in the input buffer in place.
        if fast && n > 0 {
            let chunk = input.fill_buf().context("reading stdin")?;
            if let Some((felt, len)) = crate::commands::jsonl::esv_line(chunk) {
                input.consume(len);
                n += 1;
                let x = system.evaluate_with(&felt, &mut scratch);
                writer.line(&mut bytes, &x);
                bytes.push(b'\n');
                // Lines gather in `bytes`, written in blocks of 64 KiB.
                if bytes.len() >= 1 << 16 {
                    out.write_all(&bytes).map_err(crate::stdout::error)?;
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
            out.write_all(&bytes).map_err(crate::stdout::error)?;
            bytes.clear();
        }
        let Some(parsed) = esv_line(read, &line, n) else {
            continue;
        };
        buf.clear();
        match parsed {
            Ok(felt) => {
                let p = performer.perform(&felt, 0.0, &mut scratch);
                let shown = rules.map(|_| (&felt, &p.displayed));
                json_line(&mut buf, &p.expression, shown, output);
            }
            Err(e) => {
                failed += 1;
                let bad = crate::wire::BadLine { line: n, error: &e };
                buf.push_str(&serde_json::to_string(&bad).expect("the line serializes"));
            }
        }
        buf.push('\n');
        out.write_all(buf.as_bytes())
            .map_err(crate::stdout::error)?;
    }
    out.write_all(&bytes).map_err(crate::stdout::error)?;
    out.flush().map_err(crate::stdout::error)?;
    if failed > 0 {
        eprintln!(
            "error: {failed} of {n} line(s) failed; see the {{\"line\":N,\"error\":...}} objects"
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
