//! Any fuzzylite engine (`fuzzyface fll eval|bench FILE.fll`), evaluated
//! row by row from stdin, or timed.
//!
//! Input rows are either whitespace-separated numbers in the input
//! variables' order (fuzzylite's `.fld` style: `#` comments; a first line
//! of names maps the columns by name, so a `.fld` file can be piped in as
//! it is) or JSON objects keyed by input name, one per line. The output
//! has the same form, inputs then outputs: an `.fld` file, or JSON lines.
//! A bad line is reported as `stdin:LINE:COLUMN` and skipped; the status is
//! then 1.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::Result;
use fuzzy::{Defuzzifier, Engine};

/// Loads the engine and applies the flags; notes about inexact
/// integration go to stderr.
pub fn load(file: &Path, defuzz: Option<Defuzzifier>, tolerance: f64) -> Result<Engine> {
    let text = crate::io::read::read_text_capped(file, expression::MAX_FILE_BYTES, "an FLL file")?;
    let mut engine = fuzzy::from_fll(&text).map_err(|e| located(file, &e))?;
    if let Some(d) = defuzz {
        engine = engine
            .with_defuzzifier(d)
            .map_err(|e| anyhow::anyhow!("--defuzz: {e}"))?;
    }
    engine = engine
        .with_activation_tolerance(tolerance)
        .map_err(|e| anyhow::anyhow!("--tolerance: {e}"))?;
    for note in engine.integration_notes() {
        crate::errln!("note: {note}");
    }
    Ok(engine)
}

fn located(file: &Path, e: &fuzzy::ParseError) -> anyhow::Error {
    if e.line == 0 {
        anyhow::anyhow!("{}: {}", file.display(), e.message)
    } else {
        anyhow::anyhow!("{}:{}:{}: {}", file.display(), e.line, e.column, e.message)
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Form {
    Columns,
    Json,
}

/// The form of the rows (from the first), and how an FLD row's columns
/// map to the inputs.
struct Reader {
    form: Option<Form>,
    fld: fuzzy::FldReader,
}

impl Reader {
    /// Reads one line into `row`; `Ok(false)` for a line with no data (a
    /// comment, blank, or the header).
    fn read(
        &mut self,
        engine: &Engine,
        line: &str,
        row: &mut [f64],
    ) -> Result<bool, (usize, String)> {
        let body = line.split('#').next().unwrap_or("");
        let start = body.len() - body.trim_start().len();
        if body.trim().is_empty() {
            return Ok(false);
        }
        let form = *self
            .form
            .get_or_insert(if body.trim_start().starts_with('{') {
                Form::Json
            } else {
                Form::Columns
            });
        match form {
            Form::Json => self.json(engine, line, row),
            Form::Columns => self.fld.read(engine, body, start, row),
        }
    }

    fn json(&self, engine: &Engine, line: &str, row: &mut [f64]) -> Result<bool, (usize, String)> {
        let value: serde_json::Value = serde_json::from_str(line)
            .map_err(|e| (e.column().saturating_sub(1), format!("not JSON: {e}")))?;
        let Some(obj) = value.as_object() else {
            return Err((0, "expected a JSON object keyed by input name".into()));
        };
        for (k, v) in obj {
            let Some(i) = engine.input_index(k) else {
                let names: Vec<&str> = engine.inputs().iter().map(|v| v.name.as_str()).collect();
                return Err((
                    0,
                    format!("`{k}` is not an input; expected: {}", names.join(", ")),
                ));
            };
            row[i] = v
                .as_f64()
                .ok_or_else(|| (0, format!("field `{k}`: expected a number, found {v}")))?;
        }
        if let Some(v) = engine.inputs().iter().find(|v| !obj.contains_key(&v.name)) {
            return Err((0, format!("missing field `{}`", v.name)));
        }
        Ok(true)
    }
}

/// Appends the row of `inputs` then `outputs`, and a newline.
fn write_row(
    out: &mut String,
    json: &crate::wire::fll::RowWriter,
    form: Form,
    inputs: &[f64],
    outputs: &[f64],
) {
    let values = inputs.iter().chain(outputs).copied();
    match form {
        Form::Columns => fuzzy::write_fld_row(out, values),
        Form::Json => json.write(out, values),
    }
    out.push('\n');
}

/// Evaluates `engine` on the rows of stdin (see the module docs). Output
/// is flushed whenever no more input is waiting, so an agent writing a
/// row at a time gets each answer at once, and a file in bulk is written
/// in large blocks.
pub fn eval(engine: &Engine) -> Result<ExitCode> {
    use crate::io::lines::{read_line_capped, Line, MAX_LINE};
    let mut reader = Reader {
        form: None,
        fld: fuzzy::FldReader::default(),
    };
    let json = crate::wire::fll::RowWriter::new(
        engine
            .inputs()
            .iter()
            .map(|v| v.name.as_str())
            .chain(engine.outputs().iter().map(|v| v.name.as_str())),
    );
    let mut scratch = engine.scratch();
    let mut row = vec![0.0; engine.inputs().len()];
    let mut outputs = vec![0.0; engine.outputs().len()];
    let mut stdout = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let mut input = std::io::BufReader::with_capacity(1 << 16, std::io::stdin().lock());
    crate::io::lines::hint_if_terminal("fll eval", "rows of numbers (or JSON objects)");
    let mut text = String::new();
    let mut bad = 0usize;
    let mut header_written = false;
    let mut bytes = Vec::new();
    for n in 1.. {
        if input.buffer().is_empty() {
            // Nothing more is waiting: what is written goes out now.
            stdout.flush().map_err(crate::io::stdout::error)?;
        }
        let read = match read_line_capped(&mut input, &mut bytes, MAX_LINE) {
            Ok(None) => break,
            Ok(Some(read)) => read,
            Err(e) => {
                crate::errln!("stdin:{n}: cannot read the line: {e}");
                bad += 1;
                continue;
            }
        };
        let content = match (read, std::str::from_utf8(&bytes)) {
            (Line::TooLong(len), _) => {
                crate::errln!("stdin:{n}: the line is {len} bytes, longer than {MAX_LINE}; a row is a line of numbers");
                bad += 1;
                continue;
            }
            (Line::Whole, Err(e)) => {
                crate::errln!(
                    "stdin:{n}:{}: the line is not UTF-8 text",
                    e.valid_up_to() + 1
                );
                bad += 1;
                continue;
            }
            (Line::Whole, Ok(line)) => line.trim_end_matches('\r'),
        };
        text.clear();
        match reader.read(engine, content, &mut row) {
            Ok(false) => continue,
            Ok(true) => {}
            Err((col, m)) => {
                crate::errln!("stdin:{n}:{}: {m}", col + 1);
                bad += 1;
                continue;
            }
        }
        let form = reader.form.unwrap_or(Form::Columns);
        if form == Form::Columns && !header_written {
            text.push_str(&fuzzy::fld_header(engine));
            text.push('\n');
        }
        header_written = true;
        engine
            .evaluate(&row, &mut outputs, &mut scratch)
            .map_err(|e| anyhow::anyhow!("stdin:{n}: {e}"))?;
        write_row(&mut text, &json, form, &row, &outputs);
        stdout
            .write_all(text.as_bytes())
            .map_err(crate::io::stdout::error)?;
    }
    stdout.flush().map_err(crate::io::stdout::error)?;
    if bad > 0 {
        crate::errln!("{bad} bad line(s) skipped");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// A small seeded generator (splitmix64), so a bench is repeatable.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Times `engine` (read from `file`) on `rows` seeded random input rows
/// for at least `seconds`.
pub fn bench(engine: &Engine, file: &Path, count: u32, seconds: f64) -> Result<ExitCode> {
    let ni = engine.inputs().len();
    let mut state = 2001u64;
    let rows: Vec<f64> = (0..count as usize * ni)
        .map(|k| {
            let v = &engine.inputs()[k % ni];
            let (lo, hi) = if v.min.is_finite() && v.max.is_finite() {
                (v.min, v.max)
            } else {
                (-1.0, 1.0)
            };
            lo + (hi - lo) * splitmix(&mut state)
        })
        .collect();
    let mut scratch = engine.scratch();
    let mut out = vec![0.0; engine.outputs().len() * count as usize];
    let mut evaluations = 0u64;
    let start = Instant::now();
    let budget = Duration::from_secs_f64(seconds);
    // Batches of up to 1,000 rows between looks at the clock.
    let batch = (count as usize).min(1000);
    let no = engine.outputs().len();
    let mut next = 0;
    while start.elapsed() < budget || evaluations == 0 {
        let rows_left = count as usize - next;
        let n = batch.min(rows_left);
        engine
            .evaluate_many(
                &rows[next * ni..(next + n) * ni],
                &mut out[next * no..(next + n) * no],
                &mut scratch,
            )
            .map_err(|(r, e)| anyhow::anyhow!("row {}: {e}", next + r + 1))?;
        evaluations += n as u64;
        next = (next + n) % count as usize;
    }
    let secs = start.elapsed().as_secs_f64();
    crate::outln!(
        "{}: {} evaluations in {secs:.3} s on one thread: {:.0} per second ({} path)",
        file.display(),
        evaluations,
        evaluations as f64 / secs,
        if engine.is_fast() { "fast" } else { "general" }
    )?;
    Ok(ExitCode::SUCCESS)
}
