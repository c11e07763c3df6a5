//! The paper's system (Bui, Heylen, Poel & Nijholt, 2001, sections 3-4):
//! an Emotion State Vector goes through Expression Mode Selection to the
//! single- or blend-expression fuzzy rule system, which gives a Facial
//! Muscle Contraction Vector.
//!
//! # Conventions
//!
//! - Emotions are in the paper's order: sadness, happiness, anger, fear,
//!   disgust, surprise. Muscles are numbered as in the paper's Table 1
//!   (`m1` zygomatic major .. `m17` orbicularis oculi orbitalis), then the
//!   jaw.
//! - Every ESV and FMCV value is finite and in `[0, 1]`; constructors check.
//! - The rule base is data ([`RuleBase`]): the default is embedded, a
//!   directory can replace it. The tables' `-` is an explicit zero
//!   contraction set, symmetric about 0 on a universe wider than `[0, 1]`,
//!   so it defuzzifies to exactly 0; outputs are clamped to `[0, 1]`.
//! - All functions are pure: no global state; the tie-breaking "random"
//!   choice is a function of the ESV and the seed.

pub mod behaviour;
pub mod bml;
mod display;
pub mod emotions;
mod explain;
mod fll_dir;
mod performance;
mod readback;
mod retarget;
mod source;
mod speech;
pub mod style;
mod system;
mod tables;
mod timeline;

pub use behaviour::{Behaviour, Conversation, Liveliness};
pub use display::{DisplayKind, DisplayRule, DisplayRuleError, DisplayRules, GATE_HALF_WIDTH};
pub use emotions::{
    DeclaredCollection, DeclaredContribution, DeclaredPart, DeclaredSource, EmotionSet,
    ExplainedDeclared, Felt, Shown,
};
pub use explain::{Explained, ExplainedPart};
pub use fll_dir::{is_fll_dir, load_fll_dir, nan_defaults};
pub use model::{
    brow_lowerer_gain, Emotion, Esv, Fmcv, Motion, Muscle, OutOfRange, Region, UnknownEmotion,
    UnknownMuscle, BROW_ANTAGONISM, BROW_SHARING, FACIAL_MUSCLES,
};
pub use performance::{Performed, PerformedDeclared, Performer};
pub use retarget::{
    action_unit, action_units, arkit, arkit_sided, arkit_spoken, arkit_with_motion, ACTION_UNITS,
    ARKIT, EYE_LOOK_PITCH, EYE_LOOK_YAW, JAW_DROP,
};
pub use source::{FileError, MAX_FILE_BYTES};
pub use speech::{
    combination, combine, Combination, Viseme, VisemeError, VisemeTrack, LAST_VISEME_SECONDS,
    SPEECH_ARKIT, SPEECH_FADE_SECONDS,
};
pub use style::{EmotionStyle, MuscleStyle, Policy, Style, BUILT_IN_STYLES};
pub use system::{
    engine_for, inputs_of, select_mode, Config, EngineMismatch, Expression, Mode, Parts, Selection,
    System, SystemScratch, DEFAULT_GAP, DEFAULT_RAMP, DEFAULT_SEED, DEFAULT_THRESHOLD,
};
pub use tables::{
    Row, RuleBase, RuleError, RuleErrors, Sets, Table, TableKind, Universe, EMBEDDED, NONE_TERM,
};
pub use timeline::{
    DeclaredEpisode, Episode, Interp, Keyframe, Timeline, TimelineError, GAZE_TARGETS,
};
