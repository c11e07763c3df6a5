//! The fast writer of `fmcv --jsonl`'s common line: byte for byte what
//! [`super::json_line`] writes for `--output fmcv` (serde_json's shortest
//! float digits, from the same `ryu`), without allocation. The tests of
//! [`crate::stream::jsonl`] hold the two equal over many lines.

use expression::{Emotion, Expression, Mode, Muscle};

/// Writes `{"mode":...,"emotions":[...],"fmcv":{...}}` lines, as
/// [`crate::wire::json_line`] does with `--output fmcv`.
///
/// Most muscles of a face are at rest, so the writer keeps the text of a
/// face at rest (`"zygomatic_major":0.0,"zygomatic_minor":0.0,...`) and
/// copies each run of resting muscles from it in one piece; only the
/// contracted ones are formatted. The `{"mode":...,"fmcv":{` head of each
/// of the 37 modes is made once.
pub struct FmcvWriter {
    /// Per mode (neutral, the 6 singles, the 36 ordered pairs of a blend),
    /// the line's text up to the first muscle.
    heads: Vec<Vec<u8>>,
    /// Every muscle as `,"id":0.0` (no comma before the first), in order.
    zeros: Vec<u8>,
    /// Where muscle `k`'s piece starts in `zeros`; `starts[18]` is its end.
    starts: [usize; 19],
    /// The length of muscle `k`'s `,"id":`.
    key_len: [usize; 18],
    digits: ryu::Buffer,
    /// The digits of the values written last: muscles with the same table
    /// column share a value, so a line repeats some (compared by bits).
    recent: [(u64, [u8; 24], usize); 4],
    next: usize,
}

fn head(emotions: &[Emotion]) -> Vec<u8> {
    let mode = match emotions.len() {
        0 => "neutral",
        1 => "single",
        _ => "blend",
    };
    let names: Vec<String> = emotions.iter().map(|e| format!("\"{}\"", e.id())).collect();
    format!(
        "{{\"mode\":\"{mode}\",\"emotions\":[{}],\"fmcv\":{{",
        names.join(",")
    )
    .into_bytes()
}

impl Default for FmcvWriter {
    fn default() -> Self {
        let mut heads = vec![head(&[])];
        heads.extend(Emotion::ALL.iter().map(|&e| head(&[e])));
        for a in Emotion::ALL {
            heads.extend(Emotion::ALL.iter().map(|&b| head(&[a, b])));
        }
        let (mut zeros, mut starts, mut key_len) = (Vec::new(), [0; 19], [0; 18]);
        for (k, m) in Muscle::ALL.iter().enumerate() {
            starts[k] = zeros.len();
            let key = format!("{}\"{}\":", if k > 0 { "," } else { "" }, m.id());
            key_len[k] = key.len();
            zeros.extend_from_slice(key.as_bytes());
            zeros.extend_from_slice(b"0.0");
        }
        starts[18] = zeros.len();
        FmcvWriter {
            heads,
            zeros,
            starts,
            key_len,
            digits: ryu::Buffer::new(),
            recent: [(0, [0; 24], 0); 4],
            next: 0,
        }
    }
}

impl FmcvWriter {
    /// Appends the line of `x` (without its newline). Values must be
    /// finite (an FMCV is).
    pub fn line(&mut self, out: &mut Vec<u8>, x: &Expression) {
        let h = match x.mode {
            Mode::Neutral => 0,
            Mode::Single(e) => 1 + e.index(),
            Mode::Blend(a, b) => 7 + 6 * a.index() + b.index(),
        };
        out.extend_from_slice(&self.heads[h]);
        // The resting muscles since `run` are copied with the next
        // contracted one's key.
        let mut run = 0;
        for (k, v) in x.fmcv.values().iter().enumerate() {
            // ryu writes +0 as "0.0", as the resting text has it.
            if v.to_bits() == 0 {
                continue;
            }
            out.extend_from_slice(&self.zeros[self.starts[run]..self.starts[k] + self.key_len[k]]);
            run = k + 1;
            if !v.is_finite() {
                out.extend_from_slice(b"null");
                continue;
            }
            let bits = v.to_bits();
            let slot = match self.recent.iter().position(|r| r.0 == bits) {
                Some(i) => i,
                None => {
                    // ryu writes at most 24 bytes.
                    let text = self.digits.format_finite(*v).as_bytes();
                    let i = self.next;
                    let slot = &mut self.recent[i];
                    slot.0 = bits;
                    slot.1[..text.len()].copy_from_slice(text);
                    slot.2 = text.len();
                    self.next = (i + 1) % self.recent.len();
                    i
                }
            };
            // All 24 bytes, then the surplus cut: a copy of a fixed size
            // is a few moves, where one of the text's length is a call.
            let (_, text, len) = &self.recent[slot];
            out.extend_from_slice(text);
            out.truncate(out.len() - (text.len() - len));
        }
        out.extend_from_slice(&self.zeros[self.starts[run]..]);
        out.extend_from_slice(b"}}");
    }
}
