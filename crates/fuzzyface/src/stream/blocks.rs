//! `stream --bml -`: BML blocks from stdin, played live as they arrive
//! (the composition of [`expression::bml::live`]), for a planner that
//! pipes its blocks. Each block is one message: it ends at the line that
//! closes its root element (`</bml>`, or `</fml-apml>` around one), or at
//! a root that closes itself. The blocks' BML feedback goes to stdout, one
//! message a line, as it falls due (`globalTime` in seconds since the
//! stream started); a bad block is reported on stderr with its place in
//! the input, gets its `PARSING_FAILED` feedback, and the stream goes on.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::Result;
use expression::bml::live::Live;
use expression::bml::MAX_BLOCK_BYTES;

use crate::io::lines::read_line_capped;

/// One block read from stdin: its text, its number (from 1) and the line
/// of stdin it starts on.
struct Message {
    text: String,
    number: usize,
    line: usize,
}

/// The root element's name, once the text has one (after any XML
/// declaration, comments and whitespace).
fn root_name(text: &str) -> Option<&str> {
    let mut rest = text.trim_start();
    loop {
        if let Some(r) = rest.strip_prefix("<?") {
            rest = r.split_once("?>")?.1.trim_start();
        } else if let Some(r) = rest.strip_prefix("<!--") {
            rest = r.split_once("-->")?.1.trim_start();
        } else {
            break;
        }
    }
    let name = rest.strip_prefix('<')?;
    let end = name.find(|c: char| c.is_whitespace() || c == '>' || c == '/')?;
    Some(&name[..end])
}

/// Whether `text` holds a whole message: its root element closed.
fn complete(text: &str) -> bool {
    let Some(name) = root_name(text) else {
        return false;
    };
    let open = text.find(&format!("<{name}")).expect("the root was found");
    let after = &text[open..];
    // A root that closes itself.
    if after.find('>').is_some_and(|k| after[..k].ends_with('/')) {
        return true;
    }
    after.contains(&format!("</{name}>"))
}

/// Reads stdin into messages; a line cut at the block limit, or a message
/// past it, is reported and dropped.
fn read(to: mpsc::Sender<Message>) -> Result<usize> {
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    let (mut line, mut n, mut bad) = (Vec::new(), 0usize, 0usize);
    let (mut text, mut first, mut number) = (String::new(), 0usize, 0usize);
    while let Some(read) = read_line_capped(&mut input, &mut line, MAX_BLOCK_BYTES)? {
        n += 1;
        let part = match (read, std::str::from_utf8(&line)) {
            (crate::io::lines::Line::Whole, Ok(s)) => s,
            (crate::io::lines::Line::Whole, Err(_)) => {
                bad += 1;
                crate::errln!("stdin line {n}: not UTF-8 text; the block it is in is skipped");
                text.clear();
                continue;
            }
            _ => {
                bad += 1;
                crate::errln!("stdin line {n}: longer than {MAX_BLOCK_BYTES} bytes, the most a block may be; skipped");
                text.clear();
                continue;
            }
        };
        if text.trim().is_empty() {
            text.clear();
            first = n;
        }
        text.push_str(part);
        text.push('\n');
        if text.len() > MAX_BLOCK_BYTES {
            bad += 1;
            crate::errln!("stdin lines {first}-{n}: a block of more than {MAX_BLOCK_BYTES} bytes, the most a block may be; skipped");
            text.clear();
            continue;
        }
        if complete(&text) {
            number += 1;
            let m = Message {
                text: std::mem::take(&mut text),
                number,
                line: first,
            };
            if to.send(m).is_err() {
                break;
            }
        }
    }
    // A last, unfinished block: its error says what is missing.
    if !text.trim().is_empty() {
        let _ = to.send(Message {
            text,
            number: number + 1,
            line: first,
        });
    }
    Ok(bad)
}

/// Sends one frame: its 52 ARKit weights and the head and eyes.
pub type Send<'a> = dyn FnMut(&[(&'static str, f64); 52], &expression::Motion) -> Result<()> + 'a;

/// Plays the blocks on stdin at `rate` frames a second, `performer` making
/// the faces; `send` sends one frame. Returns the frames sent and the
/// blocks (and lines) refused.
pub fn play(
    performer: &expression::Performer,
    rate: u32,
    send: &mut Send<'_>,
) -> Result<(usize, usize)> {
    let (tx, rx) = mpsc::channel();
    let reader = std::thread::spawn(move || read(tx));
    let system = performer.system;
    let mut live = Live::new();
    let mut idle = performer.behaviour(&Default::default());
    let mut scratch = system.scratch();
    let period = Duration::from_secs_f64(1.0 / f64::from(rate));
    let (start, mut k, mut frames, mut refused) = (Instant::now(), 0u32, 0usize, 0usize);
    let mut ended = false;
    loop {
        let t = f64::from(k) / f64::from(rate);
        loop {
            match rx.try_recv() {
                Ok(m) => {
                    let file = format!("stdin block {}", m.number);
                    if let Err(e) = live.submit(&m.text, &file, t, performer) {
                        refused += 1;
                        crate::errln!("{} (from stdin line {}): {}", file, m.line, e.message);
                        crate::outln!("{}", e.feedback)?;
                    }
                }
                Err(mpsc::TryRecvError::Empty) => break,
                Err(mpsc::TryRecvError::Disconnected) => {
                    ended = true;
                    break;
                }
            }
        }
        for xml in live.due(t) {
            crate::outln!("{xml}")?;
        }
        let p = live.frame(t, performer, &mut scratch).unwrap_or_else(|| {
            performer.perform_live(&expression::Esv::NEUTRAL, t, &mut idle, &mut scratch)
        });
        send(&p.arkit(), &p.motion)?;
        frames += 1;
        if ended && !live.busy(t) {
            break;
        }
        k += 1;
        let due = start + period * k;
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
    }
    let bad = reader
        .join()
        .map_err(|_| anyhow::anyhow!("the stdin reader panicked"))??;
    Ok((frames, refused + bad))
}

#[cfg(test)]
mod tests {
    use super::complete;

    #[test]
    fn a_message_ends_where_its_root_closes() {
        assert!(!complete(""));
        assert!(!complete(
            "<?xml version=\"1.0\"?>\n<!-- a -->\n<bml id=\"a\">\n"
        ));
        assert!(complete(
            "<?xml version=\"1.0\"?>\n<!-- a -->\n<bml id=\"a\">\n</bml>\n"
        ));
        assert!(complete("<bml id=\"a\"/>\n"));
        // The <bml> inside an FML-APML document does not end it.
        assert!(!complete("<fml-apml>\n<bml id=\"a\">\n</bml>\n"));
        assert!(complete(
            "<fml-apml>\n<bml id=\"a\">\n</bml>\n<fml/></fml-apml>\n"
        ));
    }
}
