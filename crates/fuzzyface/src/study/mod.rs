//! The paper's recognition study as a tool (`fuzzyface study`): a study
//! file ([`file`](mod@file)) becomes a questionnaire served to browsers (by the
//! server module's `study` routes), whose answers are kept in SQLite
//! ([`store`]) and summarised as the paper's Table 4 ([`report`], drawn
//! by [`plot`]).

pub mod answer;
pub mod file;
pub mod plot;
pub mod report;
pub mod server;
pub mod stimuli;
pub mod store;

use std::collections::HashMap;
use std::fmt::Write as _;

use crate::wire::study::{ItemResults, ResultsJson};
use crate::wire::Entries;

pub use file::{Item, Stimulus, Study, PAPER_STUDY};
use store::{Answer, Session};

/// SplitMix64: the item-order shuffles' generator.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Participant `number`'s item order: `ids` shuffled (Fisher-Yates) with a
/// seed drawn from the study's seed and the number, or as given when the
/// study does not randomise. Returns the seed (recorded with the session,
/// so the order can be re-derived) and the order.
pub fn order_for(
    ids: &[String],
    study_seed: u64,
    number: i64,
    randomize: bool,
) -> (u64, Vec<String>) {
    let mut s = study_seed ^ (number as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    let seed = splitmix(&mut s);
    let mut order = ids.to_vec();
    if randomize {
        let mut state = seed;
        for i in (1..order.len()).rev() {
            let j = (splitmix(&mut state) % (i as u64 + 1)) as usize;
            order.swap(i, j);
        }
    }
    (seed, order)
}

/// A session id: 128 random bits from the operating system, in hex.
pub fn random_id() -> std::io::Result<String> {
    use std::io::Read;
    let mut bytes = [0u8; 16];
    std::fs::File::open("/dev/urandom")?.read_exact(&mut bytes)?;
    Ok(bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    }))
}

/// An RFC 3339 UTC time of Unix milliseconds (`2026-12-15T07:30:00.123Z`).
pub fn utc(ms: i64) -> String {
    let secs = ms.div_euclid(1000);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Days to a civil date (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}.{:03}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60,
        ms.rem_euclid(1000)
    )
}

/// A CSV field, quoted where it must be. A field that a spreadsheet would
/// read as a formula (starting with `=`, `+`, `-`, `@`, a tab or a carriage
/// return: a participant's comment can) gets a leading `'` and quotes, as
/// OWASP advises against CSV injection.
fn csv_field(s: &str) -> String {
    let formula = s.starts_with(['=', '+', '-', '@', '\t', '\r']);
    if formula {
        format!("\"'{}\"", s.replace('"', "\"\""))
    } else if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One row per answer: session, item, answer, rating, comment, when the
/// face was shown and when the answer arrived (UTC).
pub fn csv(answers: &[Answer]) -> String {
    let mut s = String::from("session,item,answer,rating,comment,shown,answered\n");
    for a in answers {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            a.session,
            csv_field(&a.item),
            csv_field(&a.answer),
            a.rating.map_or(String::new(), |r| r.to_string()),
            csv_field(a.comment.as_deref().unwrap_or("")),
            a.shown_ms.map_or(String::new(), utc),
            utc(a.answered_ms)
        );
    }
    s
}

/// Participants: the sessions with at least one answer (a page opened
/// and left counts for nothing).
pub fn participants(answers: &[Answer]) -> usize {
    answers
        .iter()
        .map(|a| a.session.as_str())
        .collect::<std::collections::HashSet<&str>>()
        .len()
}

/// How many sessions answered every one of `items` items. The database
/// keeps one answer per session and item, so that is a count per session.
pub fn complete_sessions(items: usize, answers: &[Answer]) -> usize {
    let mut per_session: HashMap<&str, usize> = HashMap::new();
    for a in answers {
        *per_session.entry(&a.session).or_default() += 1;
    }
    per_session.values().filter(|&&n| n == items).count()
}

/// `{"participants", "sessions", "complete", "answers", "items": {ID: {"intended",
/// "options", "answers": {OPTION: COUNT}}}}`.
pub fn results_json<'a>(
    study: &'a Study,
    sessions: &[Session],
    answers: &[Answer],
) -> ResultsJson<'a> {
    let mut counted: HashMap<(&str, &str), usize> = HashMap::new();
    for a in answers {
        *counted.entry((&a.item, &a.answer)).or_default() += 1;
    }
    let items = study
        .items
        .iter()
        .map(|item| {
            let counts = item
                .options
                .iter()
                .map(|o| {
                    let n = counted
                        .get(&(item.id.as_str(), o.as_str()))
                        .copied()
                        .unwrap_or(0);
                    (o.as_str(), n)
                })
                .collect();
            let results = ItemResults {
                intended: &item.intended,
                options: &item.options,
                answers: Entries(counts),
            };
            (item.id.as_str(), results)
        })
        .collect();
    ResultsJson {
        participants: participants(answers),
        sessions: sessions.len(),
        complete: complete_sessions(study.items.len(), answers),
        answers: answers.len(),
        items: Entries(items),
    }
}

#[cfg(test)]
mod tests {
    use super::{csv_field, order_for, utc};

    #[test]
    fn orders_are_seeded_permutations() {
        let ids: Vec<String> = (0..8).map(|i| format!("i{i}")).collect();
        let (s1, a) = order_for(&ids, 2001, 1, true);
        let (s2, b) = order_for(&ids, 2001, 2, true);
        assert_ne!(s1, s2);
        assert_ne!(a, b, "two participants, one order");
        assert_eq!(order_for(&ids, 2001, 1, true), (s1, a.clone()));
        let mut sorted = a.clone();
        sorted.sort();
        assert_eq!(sorted, ids);
        assert_eq!(order_for(&ids, 2001, 1, false).1, ids);
    }

    #[test]
    fn utc_times() {
        assert_eq!(utc(0), "1970-01-01T00:00:00.000Z");
        assert_eq!(utc(1_797_320_400_123), "2026-12-15T07:40:00.123Z");
        assert_eq!(utc(951_782_400_000), "2000-02-29T00:00:00.000Z");
    }

    #[test]
    fn csv_quotes_what_needs_it() {
        assert_eq!(csv_field("anger and disgust"), "anger and disgust");
        assert_eq!(csv_field("a, \"b\""), "\"a, \"\"b\"\"\"");
    }

    /// A comment a spreadsheet would run as a formula is written as text
    /// (OWASP's CSV injection advice): a leading `'`, quoted.
    #[test]
    fn csv_formulas_are_written_as_text() {
        for (comment, want) in [
            (
                "=HYPERLINK(\"http://x\")",
                "\"'=HYPERLINK(\"\"http://x\"\")\"",
            ),
            ("+1", "\"'+1\""),
            ("-2+3", "\"'-2+3\""),
            ("@SUM(A1)", "\"'@SUM(A1)\""),
            ("\tx", "\"'\tx\""),
        ] {
            assert_eq!(csv_field(comment), want, "{comment}");
        }
        assert_eq!(csv_field("fine = good"), "fine = good");
    }
}
