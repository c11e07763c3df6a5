//! Text to a viseme track, for speech without a phoneme aligner: English
//! spelling read by letter rules (digraphs first, a silent final `e`), at
//! a steady speaking rate.
//!
//! It is a rough reading, enough to move the mouth in time with a line of
//! dialogue; a track from a real aligner (Rhubarb, Montreal Forced
//! Aligner, a TTS engine's viseme events) is better wherever one exists.

use super::{Viseme, VisemeTrack};

/// Seconds a vowel viseme lasts.
pub const VOWEL_SECONDS: f64 = 0.13;
/// Seconds a consonant viseme lasts.
pub const CONSONANT_SECONDS: f64 = 0.075;
/// Pause at a comma, full stop or other punctuation, in seconds.
pub const PAUSE_SECONDS: f64 = 0.25;
/// Most characters of text one track is made from.
pub const MAX_TEXT: usize = 10_000;

/// Letters and letter pairs, longest first, and their visemes.
const RULES: &[(&str, &[Viseme])] = {
    use Viseme::{Aa, Ch, Dd, Ff, Ih, Kk, Nn, Oh, Ou, Pp, Rr, Ss, Th, E};
    &[
        ("tch", &[Ch]),
        ("igh", &[Aa, Ih]),
        ("th", &[Th]),
        ("ch", &[Ch]),
        ("sh", &[Ch]),
        ("ph", &[Ff]),
        ("ng", &[Nn]),
        ("ck", &[Kk]),
        ("qu", &[Kk, Ou]),
        ("wh", &[Ou]),
        ("oo", &[Ou]),
        ("ee", &[Ih]),
        ("ea", &[Ih]),
        ("ie", &[Ih]),
        ("ai", &[E]),
        ("ay", &[E]),
        ("ey", &[E]),
        ("oa", &[Oh]),
        ("au", &[Oh]),
        ("aw", &[Oh]),
        ("ow", &[Aa, Ou]),
        ("ou", &[Aa, Ou]),
        ("oi", &[Oh, Ih]),
        ("oy", &[Oh, Ih]),
        ("a", &[Aa]),
        ("e", &[E]),
        ("i", &[Ih]),
        ("o", &[Oh]),
        ("u", &[Ou]),
        ("y", &[Ih]),
        ("b", &[Pp]),
        ("m", &[Pp]),
        ("p", &[Pp]),
        ("f", &[Ff]),
        ("v", &[Ff]),
        ("d", &[Dd]),
        ("t", &[Dd]),
        ("c", &[Kk]),
        ("g", &[Kk]),
        ("k", &[Kk]),
        ("q", &[Kk]),
        ("x", &[Kk, Ss]),
        ("s", &[Ss]),
        ("z", &[Ss]),
        ("j", &[Ch]),
        ("l", &[Nn]),
        ("n", &[Nn]),
        ("r", &[Rr]),
        ("w", &[Ou]),
        // `h` only breathes: the next sound's mouth.
        ("h", &[]),
    ]
};

fn is_vowel(v: Viseme) -> bool {
    matches!(
        v,
        Viseme::Aa | Viseme::E | Viseme::Ih | Viseme::Oh | Viseme::Ou
    )
}

/// The visemes of one word (lower-case ASCII letters).
fn word(w: &str) -> Vec<Viseme> {
    // A final `e` after a consonant is silent ("make", "are") when a
    // vowel comes before it ("the" and "be" keep theirs).
    const VOWELS: [char; 6] = ['a', 'e', 'i', 'o', 'u', 'y'];
    let w = match w.strip_suffix('e') {
        Some(stem) if stem.contains(VOWELS) && !stem.ends_with(VOWELS) => stem,
        _ => w,
    };
    let mut out = Vec::new();
    let mut rest = w;
    while !rest.is_empty() {
        match RULES.iter().find(|(letters, _)| rest.starts_with(letters)) {
            Some((letters, visemes)) => {
                out.extend_from_slice(visemes);
                rest = &rest[letters.len()..];
            }
            None => rest = &rest[rest.chars().next().map_or(1, char::len_utf8)..],
        }
    }
    out
}

impl VisemeTrack {
    /// A track that says `text` from `start` seconds on (see the module
    /// docs). Letters outside a-z (digits, accents) are passed over;
    /// punctuation pauses. Errors name what is wrong with the text.
    pub fn from_text(text: &str, start: f64) -> Result<VisemeTrack, String> {
        if !(start.is_finite() && start >= 0.0) {
            return Err(format!("the start time {start} is not seconds >= 0"));
        }
        if text.chars().count() > MAX_TEXT {
            return Err(format!(
                "the text has {} characters, more than {MAX_TEXT}",
                text.chars().count()
            ));
        }
        let mut entries: Vec<(f64, Viseme)> = vec![(start, Viseme::Sil)];
        let mut t = start + CONSONANT_SECONDS;
        let mut push = |entries: &mut Vec<(f64, Viseme)>, v: Viseme, seconds: f64| {
            if entries.last().map(|e| e.1) != Some(v) {
                entries.push((t, v));
            }
            t += seconds;
        };
        let lower = text.to_ascii_lowercase();
        let mut spoken = false;
        for token in lower.split_inclusive(|c: char| !c.is_ascii_alphabetic()) {
            let (letters, end) = token.split_at(
                token
                    .find(|c: char| !c.is_ascii_alphabetic())
                    .unwrap_or(token.len()),
            );
            for v in word(letters) {
                spoken = true;
                let seconds = if is_vowel(v) {
                    VOWEL_SECONDS
                } else {
                    CONSONANT_SECONDS
                };
                push(&mut entries, v, seconds);
            }
            if end.contains(|c: char| c.is_ascii_punctuation()) && spoken {
                push(&mut entries, Viseme::Sil, PAUSE_SECONDS);
            }
        }
        if !spoken {
            return Err(format!(
                "`{}` has no letters to say",
                text.chars().take(40).collect::<String>()
            ));
        }
        push(&mut entries, Viseme::Sil, 0.0);
        Ok(VisemeTrack { entries })
    }

    /// The track's lines, `TIME VISEME` as in a track file.
    pub fn to_text(&self) -> String {
        self.entries
            .iter()
            .map(|(t, v)| format!("{t:.3} {}\n", v.id()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::{word, Viseme, VisemeTrack, MAX_TEXT};

    #[test]
    fn hello_opens_then_closes_the_mouth() {
        let t = VisemeTrack::from_text("Hello, how are you?", 1.0).unwrap();
        let ids: Vec<&str> = t.entries.iter().map(|e| e.1.id()).collect();
        assert_eq!(ids[0], "sil");
        assert_eq!(*ids.last().unwrap(), "sil");
        assert!(ids.contains(&"E") && ids.contains(&"nn") && ids.contains(&"oh"));
        // The comma pauses: a silence between the two phrases.
        assert!(ids[1..ids.len() - 1].contains(&"sil"), "{ids:?}");
        // Increasing times from the start, about a second for 5 words.
        assert!(t.entries.windows(2).all(|w| w[0].0 < w[1].0));
        let (a, b) = t.extent();
        assert_eq!(a, 1.0);
        assert!(b - a > 0.8 && b - a < 2.5, "{a}..{b}");
        // Parses back from its own text.
        let again = VisemeTrack::parse(&t.to_text(), "t").unwrap();
        assert_eq!(again.entries.len(), t.entries.len());
    }

    #[test]
    fn digraphs_and_silent_e() {
        assert_eq!(word("the"), vec![Viseme::Th, Viseme::E]);
        assert_eq!(word("make"), vec![Viseme::Pp, Viseme::Aa, Viseme::Kk]);
        assert_eq!(word("shoe"), vec![Viseme::Ch, Viseme::Oh, Viseme::E]);
        assert_eq!(word("moon"), vec![Viseme::Pp, Viseme::Ou, Viseme::Nn]);
    }

    #[test]
    fn bad_text_is_an_error() {
        assert!(VisemeTrack::from_text("", 0.0)
            .unwrap_err()
            .contains("no letters"));
        assert!(VisemeTrack::from_text("123 ...", 0.0).is_err());
        assert!(VisemeTrack::from_text("hi", -1.0)
            .unwrap_err()
            .contains("start"));
        assert!(VisemeTrack::from_text("hi", f64::NAN).is_err());
        let long = "a".repeat(MAX_TEXT + 1);
        assert!(VisemeTrack::from_text(&long, 0.0)
            .unwrap_err()
            .contains("more than"));
    }
}
