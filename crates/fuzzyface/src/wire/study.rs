//! The study's JSON: what `study serve` answers (`/api/study`, a
//! session, a stored answer, the results), what it reads (an answer), and
//! what `study export --format json` writes.

use serde::Serialize;

use super::Entries;

/// `GET /api/study`: the texts and settings of the questionnaire.
#[derive(Serialize)]
pub struct StudyInfo<'a> {
    pub title: &'a str,
    pub instructions: &'a str,
    pub consent: &'a str,
    pub thanks: &'a str,
    pub items: usize,
    pub allow_changes: bool,
    pub rating: bool,
    pub comment: bool,
}

/// One item of a session, in the participant's order.
#[derive(Serialize)]
pub struct SessionItem<'a> {
    pub id: &'a str,
    pub image: String,
    pub question: &'a str,
    pub options: &'a [String],
}

/// An answer already given, as a reloaded page gets it back.
#[derive(Serialize)]
pub struct GivenAnswer<'a> {
    pub answer: &'a str,
    pub rating: Option<u8>,
    pub comment: Option<&'a str>,
}

/// A participant's session.
#[derive(Serialize)]
pub struct SessionJson<'a> {
    pub session: &'a str,
    pub number: i64,
    pub items: Vec<SessionItem<'a>>,
    /// Item id -> the answer given.
    pub answers: Entries<&'a str, GivenAnswer<'a>>,
    pub allow_changes: bool,
    pub rating: bool,
    pub comment: bool,
}

/// `POST /api/study/answers`: how the answer was stored.
#[derive(Serialize)]
pub struct StoredJson {
    /// `new`, `unchanged` or `changed`.
    pub stored: &'static str,
}

/// One item's counts in the results.
#[derive(Serialize)]
pub struct ItemResults<'a> {
    pub intended: &'a str,
    pub options: &'a [String],
    /// Option -> how many chose it.
    pub answers: Entries<&'a str, usize>,
}

/// `GET /api/study/results`.
#[derive(Serialize)]
pub struct ResultsJson<'a> {
    /// Sessions with at least one answer.
    pub participants: usize,
    /// Sessions started, answered or not.
    pub sessions: usize,
    pub complete: usize,
    pub answers: usize,
    /// Item id -> its counts.
    pub items: Entries<&'a str, ItemResults<'a>>,
}

/// `study export --format json`: everything the database holds.
#[derive(Serialize)]
pub struct ExportJson<I: Serialize, S: Serialize, A: Serialize> {
    pub title: String,
    pub schema_version: i64,
    pub items: I,
    pub sessions: S,
    pub answers: A,
}

/// The body of `POST /api/study/answers`, each field of its type (null
/// is absent), read by [`crate::study::answer::parse`] and held against
/// the study by [`crate::study::answer::check`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerBody {
    pub session: String,
    pub item: String,
    pub answer: String,
    /// 1 to 7.
    pub rating: Option<u8>,
    pub comment: Option<String>,
    /// How long the face was shown, in ms (0 to a day).
    pub shown_ms: Option<f64>,
}

/// The fields an answer may have.
pub const ANSWER_FIELDS: [&str; 6] = ["session", "item", "answer", "rating", "comment", "shown_ms"];

/// `study table4 --json`: the paper's own results, the one source the
/// scripts and the browser test read them from.
#[derive(Serialize)]
pub struct PaperResults {
    /// The seven expressions, in the table's order.
    pub labels: [&'static str; 7],
    /// Percent, `table4[recognised][intended]` (5% is one of 20 people).
    pub table4: [[u32; 7]; 7],
    /// The anger + disgust blend's answers and how many chose each.
    pub figure7: [(&'static str, u32); 7],
}

impl PaperResults {
    pub fn new() -> PaperResults {
        PaperResults {
            labels: crate::paper::TABLE4_LABELS,
            table4: crate::paper::TABLE4,
            figure7: crate::paper::FIGURE7_ANSWERS,
        }
    }
}

impl Default for PaperResults {
    fn default() -> Self {
        PaperResults::new()
    }
}
