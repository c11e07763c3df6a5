//! `bml schedule --json`: a block's solved sync points.

use serde::Serialize;

use super::Entries;

#[derive(Serialize)]
pub struct ScheduleJson<'a> {
    pub block: &'a str,
    pub composition: &'static str,
    /// The latest end, seconds.
    pub end: f64,
    pub behaviours: Vec<BehaviourJson<'a>>,
    /// `FILE:LINE:COLUMN: message` of each skipped element.
    pub warnings: &'a [String],
}

#[derive(Serialize)]
pub struct BehaviourJson<'a> {
    pub id: &'a str,
    pub element: &'a str,
    /// Sync point -> seconds, in the behaviour's order.
    pub sync: Entries<&'a str, f64>,
}

impl<'a> ScheduleJson<'a> {
    pub fn of(
        s: &'a expression::bml::Schedule,
        composition: &'static str,
        warnings: &'a [String],
    ) -> ScheduleJson<'a> {
        ScheduleJson {
            block: &s.block,
            composition,
            end: s.end,
            behaviours: s
                .behaviours
                .iter()
                .map(|b| BehaviourJson {
                    id: &b.id,
                    element: &b.element,
                    sync: Entries(b.points.iter().map(|(p, t)| (p.as_str(), *t)).collect()),
                })
                .collect(),
            warnings,
        }
    }
}

/// `/api/bml`: the realized frames (as `/api/timeline`'s), the schedule
/// and the BML feedback.
#[derive(Serialize)]
pub struct RealizedJson<'a> {
    pub duration: f64,
    pub fps: u32,
    pub frames: Vec<super::SampledFrame>,
    pub schedule: ScheduleJson<'a>,
    pub feedback: Vec<FeedbackJson>,
}

/// `POST /api/bml?shared=true`: when the block starts on the shared face
/// (seconds since the server started).
#[derive(Serialize)]
pub struct SharedStartJson {
    pub start: f64,
}

/// One BML feedback message and when it is due (seconds from the block's
/// start).
#[derive(Serialize)]
pub struct FeedbackJson {
    pub time: f64,
    pub xml: String,
}
