//! `fmcv --jsonl`: one ESV JSON object per line in, one FMCV JSON object
//! per line out, in blocks of 64 KiB, and whenever no more input is
//! waiting (an agent writing a line at a time gets each answer at once).
//! A bad line is answered by a `{"line": N, "error": ...}` object and the
//! stream goes on.

use std::io::{BufRead, Write};
use std::process::ExitCode;

use anyhow::{Context, Result};
use expression::{DisplayRules, System};

use super::lines::{esv_line, read_line_capped, MAX_LINE};
use crate::wire::{json_line, Outputs};

pub fn run(system: &System, rules: Option<&DisplayRules>, output: Outputs) -> Result<ExitCode> {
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
