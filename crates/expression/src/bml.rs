//! BML 1.0, the Behavior Markup Language of the SAIBA framework (the BML
//! Initiative's standard, bml-initiative.org): a `<bml>` block says what an
//! embodied agent should do (speech with sync points, face lexemes and
//! FACS units, gaze, head gestures) and how the behaviours line up in time.
//!
//! This module reads a block ([`Block::parse`]; every error and warning
//! names its line and column) and solves its timing ([`Block::schedule`]):
//! each behaviour's sync points (`start`, `ready`, `strokeStart`, `stroke`,
//! `strokeEnd`, `relax`, `end`; face behaviours name `ready` `attackPeak`)
//! become times in seconds from the block's start, from the times and
//! references its attributes give (`1.5`, `id:sync`, `id:sync+1.5`,
//! `id:sync-0.3`, `block:id:sync`) and each behaviour's default durations
//! ([`schedule`]). Emotions come in as the extension element
//! `<ff:emotion name intensity start attackPeak relax end/>` of the
//! namespace [`FF_NAMESPACE`], and Greta's FML-APML `<emotion type
//! intensity start end>` (in the block, or in the `<fml>` part of an
//! `<fml-apml>` document around it). Elements a face cannot do (gesture,
//! posture, locomotion, pointing) are skipped with a warning, as the
//! standard asks of a realizer.

mod constraint;
pub mod live;
mod read;
pub mod realize;
pub mod schedule;
mod xml;

pub use read::{BML_NAMESPACE, FF_NAMESPACE, MAX_BLOCK_BYTES};
pub use realize::{Overlay, Realization, Side, LEXEMES};
pub use schedule::{block_progress, warning_feedback, Schedule, Scheduled};

use crate::source::FileError;

/// How a block combines with the blocks before it (BML 1.0,
/// `composition`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Composition {
    /// Played alongside what is playing.
    #[default]
    Merge,
    /// Started when what is playing has ended.
    Append,
    /// Everything playing stops; this block starts.
    Replace,
}

impl Composition {
    /// Its name in BML (`MERGE`, `APPEND`, `REPLACE`).
    pub fn id(self) -> &'static str {
        match self {
            Composition::Merge => "MERGE",
            Composition::Append => "APPEND",
            Composition::Replace => "REPLACE",
        }
    }
}

/// A sync point's name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sync {
    /// One of the standard's points, by name.
    Standard(&'static str),
    /// A `<sync id>` marker inside a speech's text.
    Marker(String),
}

/// The standard's sync points in order; face behaviours say `attackPeak`
/// for `ready`.
pub const SYNC_POINTS: [&str; 7] = [
    "start",
    "ready",
    "strokeStart",
    "stroke",
    "strokeEnd",
    "relax",
    "end",
];

/// Where a sync point is: a time from the block's start, or another
/// behaviour's sync point plus an offset.
#[derive(Debug, Clone, PartialEq)]
pub enum At {
    Time(f64),
    Ref {
        /// Another block's id (`block:id:sync`), `None` for this block.
        block: Option<String>,
        behaviour: String,
        sync: String,
        offset: f64,
    },
}

/// A sync point of this block named in a constraint, plus an offset.
#[derive(Debug, Clone, PartialEq)]
pub struct SyncRef {
    pub behaviour: String,
    pub sync: String,
    pub offset: f64,
}

/// A `<before>` or `<after>` of a `<constraint>`: `earlier` comes no later
/// than `later`. Where the solved times break it, the scheduler moves
/// `later`'s behaviour, when no attribute places it, onto `earlier`; else
/// the block is an error at `line:column`.
#[derive(Debug, Clone, PartialEq)]
pub struct Order {
    pub earlier: SyncRef,
    pub later: SyncRef,
    pub line: usize,
    pub column: usize,
}

/// What a behaviour does.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    FaceLexeme {
        lexeme: String,
        amount: f64,
    },
    FaceFacs {
        au: u32,
        side: String,
        amount: f64,
    },
    FaceShift {
        lexeme: String,
        amount: f64,
    },
    Gaze {
        target: String,
        influence: String,
    },
    GazeShift {
        target: String,
        influence: String,
    },
    Head {
        lexeme: String,
        repetition: u32,
        amount: f64,
    },
    HeadDirectionShift {
        lexeme: String,
    },
    /// The text (markers removed) and each marker's id with the text
    /// before it.
    Speech {
        text: String,
        markers: Vec<(String, String)>,
    },
    Wait {
        duration: Option<f64>,
    },
    Emotion {
        name: String,
        intensity: f64,
    },
}

/// One behaviour of a block.
#[derive(Debug, Clone, PartialEq)]
pub struct Behaviour {
    pub id: String,
    /// The element's name as written (`faceLexeme`, `ff:emotion`, ...).
    pub element: String,
    pub kind: Kind,
    /// The sync points its attributes place, with the attribute's line
    /// and column.
    pub syncs: Vec<(String, At, (usize, usize))>,
    pub line: usize,
    pub column: usize,
}

/// What the reader skipped, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

/// A `<bml>` block.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    pub id: String,
    pub character_id: Option<String>,
    pub composition: Composition,
    pub behaviours: Vec<Behaviour>,
    /// The `<before>` and `<after>` constraints, solved after the
    /// behaviours' own points.
    pub orders: Vec<Order>,
    /// Gaze and head targets the block declares (`<ff:target id yaw
    /// pitch/>`): name, yaw and pitch in degrees.
    pub targets: Vec<(String, f64, f64)>,
    pub warnings: Vec<Warning>,
    /// The file name errors are reported under.
    pub file: String,
}

impl Block {
    /// Reads a block from XML text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Block, FileError> {
        read::parse(text, file)
    }

    /// Solves the block's timing (see [`schedule`]).
    pub fn schedule(&self) -> Result<Schedule, FileError> {
        schedule::solve(self)
    }

    /// The behaviour with this id.
    pub fn behaviour(&self, id: &str) -> Option<&Behaviour> {
        self.behaviours.iter().find(|b| b.id == id)
    }
}
