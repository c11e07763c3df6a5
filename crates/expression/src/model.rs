//! Emotions, muscles, and the two vectors of the paper.

use std::fmt;
use std::str::FromStr;

/// The six basic emotions, in the paper's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Emotion {
    Sadness,
    Happiness,
    Anger,
    Fear,
    Disgust,
    Surprise,
}

impl Emotion {
    pub const ALL: [Emotion; 6] = [
        Emotion::Sadness,
        Emotion::Happiness,
        Emotion::Anger,
        Emotion::Fear,
        Emotion::Disgust,
        Emotion::Surprise,
    ];

    /// Position in the paper's order (the ESV index).
    pub fn index(self) -> usize {
        self as usize
    }

    pub fn id(self) -> &'static str {
        match self {
            Emotion::Sadness => "sadness",
            Emotion::Happiness => "happiness",
            Emotion::Anger => "anger",
            Emotion::Fear => "fear",
            Emotion::Disgust => "disgust",
            Emotion::Surprise => "surprise",
        }
    }

    /// The 15 unordered pairs, each `(a, b)` with `a` before `b` in the
    /// paper's order.
    pub fn pairs() -> impl Iterator<Item = (Emotion, Emotion)> {
        (0..6).flat_map(|i| (i + 1..6).map(move |j| (Emotion::ALL[i], Emotion::ALL[j])))
    }

    /// Index of a pair (in either order) in [`Emotion::pairs`].
    pub fn pair_index(a: Emotion, b: Emotion) -> usize {
        let (i, j) = if a < b {
            (a.index(), b.index())
        } else {
            (b.index(), a.index())
        };
        // Pairs before row i: sum_{k<i} (5 - k).
        i * (11 - i) / 2 + (j - i - 1)
    }
}

impl fmt::Display for Emotion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// An emotion name that is not one of the six.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "unknown emotion `{0}`; expected one of: sadness, happiness, anger, fear, disgust, surprise"
)]
pub struct UnknownEmotion(pub String);

impl FromStr for Emotion {
    type Err = UnknownEmotion;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Emotion::ALL
            .into_iter()
            .find(|e| e.id() == s)
            .ok_or_else(|| UnknownEmotion(s.to_string()))
    }
}

/// Facial region of a muscle: where a blend shows which emotion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// Brows and forehead.
    Brows,
    /// Eyes and lids.
    Eyes,
    /// Mouth, nose, chin and jaw.
    Mouth,
}

macro_rules! muscles {
    ($($variant:ident = $id:literal, $number:expr, $region:ident, $au:literal;)*) => {
        /// The 17 muscles of the paper's Table 1, in its numbering, and the
        /// jaw angle.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Muscle { $($variant),* }

        impl Muscle {
            pub const ALL: [Muscle; 18] = [$(Muscle::$variant),*];

            /// The snake_case id used in files, flags and JSON.
            pub fn id(self) -> &'static str {
                match self { $(Muscle::$variant => $id),* }
            }

            /// The number in the paper's Table 1 (`None` for the jaw).
            pub fn paper_number(self) -> Option<u8> {
                match self { $(Muscle::$variant => $number),* }
            }

            pub fn region(self) -> Region {
                match self { $(Muscle::$variant => Region::$region),* }
            }

            /// The FACS action unit(s) the muscle produces.
            pub fn action_units(self) -> &'static str {
                match self { $(Muscle::$variant => $au),* }
            }
        }
    };
}

muscles! {
    ZygomaticMajor = "zygomatic_major", Some(1), Mouth, "AU12";
    ZygomaticMinor = "zygomatic_minor", Some(2), Mouth, "AU11";
    Triangularis = "triangularis", Some(3), Mouth, "AU15";
    Risorius = "risorius", Some(4), Mouth, "AU20";
    DepressorLabii = "depressor_labii", Some(5), Mouth, "AU16";
    Mentalis = "mentalis", Some(6), Mouth, "AU17";
    OrbicularisOris = "orbicularis_oris", Some(7), Mouth, "AU23/24";
    FrontalisMedialis = "frontalis_medialis", Some(8), Brows, "AU1";
    FrontalisLateralis = "frontalis_lateralis", Some(9), Brows, "AU2";
    LevatorLabiiNasi = "levator_labii_nasi", Some(10), Mouth, "AU9";
    LevatorLabiiSuperioris = "levator_labii_superioris", Some(11), Mouth, "AU10";
    DepressorSupercilii = "depressor_supercilii", Some(12), Brows, "AU4";
    CorrugatorSupercilii = "corrugator_supercilii", Some(13), Brows, "AU4";
    DepressorGlabellae = "depressor_glabellae", Some(14), Brows, "AU4";
    LevatorPalpebraeSuperioris = "levator_palpebrae_superioris", Some(15), Eyes, "AU5";
    OrbicularisOculiPalpebralis = "orbicularis_oculi_palpebralis", Some(16), Eyes, "AU7";
    OrbicularisOculiOrbitalis = "orbicularis_oculi_orbitalis", Some(17), Eyes, "AU6";
    Jaw = "jaw", None, Mouth, "AU26/27";
}

impl Muscle {
    pub fn index(self) -> usize {
        self as usize
    }

    /// The short column name of the rule tables: `m1`..`m17`, `jaw`.
    pub fn column(self) -> String {
        match self.paper_number() {
            Some(n) => format!("m{n}"),
            None => "jaw".into(),
        }
    }

    /// The brow lowerers of AU4: m12, m13 and m14.
    pub fn is_brow_lowerer(self) -> bool {
        matches!(
            self,
            Muscle::DepressorSupercilii | Muscle::CorrugatorSupercilii | Muscle::DepressorGlabellae
        )
    }

    /// Accepts the id (`zygomatic_major`) or the table column (`m1`, `jaw`).
    pub fn parse(s: &str) -> Option<Muscle> {
        Muscle::ALL
            .into_iter()
            .find(|m| m.id() == s || m.column() == s)
    }
}

/// How far frontalis medialis (m8, AU1) overrides the brow lowerers
/// (m12-m14, AU4). In AU1+4, the oblique brows of sadness and fear, the
/// inner brow rises (Ekman & Friesen's FACS; `docs/face.md`): the
/// lowerers give way to the frontalis.
pub const BROW_ANTAGONISM: f64 = 0.7;

/// How much a second and third brow lowerer add: the three pull one brow,
/// which comes down no further than about one and a half of them can pull
/// it. Beyond a summed contraction of 1, each further unit counts this
/// much.
pub const BROW_SHARING: f64 = 0.25;

/// The gain on each brow lowerer's contraction on one side of the face,
/// given that side's frontalis medialis `m8` and the sum of its three
/// lowerers' contractions: `(1 - BROW_ANTAGONISM * m8)` times the share
/// `min(1, (1 + BROW_SHARING * (sum - 1)) / sum)`. The face scales the
/// lowerers' fields by it, the ARKit map their contributions, and the
/// glTF export their morph weights, so all three agree.
pub fn brow_lowerer_gain(m8: f64, lowerers: f64) -> f64 {
    let antagonism = 1.0 - BROW_ANTAGONISM * m8.clamp(0.0, 1.0);
    let share = if lowerers > 1.0 {
        (1.0 + BROW_SHARING * (lowerers - 1.0)) / lowerers
    } else {
        1.0
    };
    antagonism * share
}

impl fmt::Display for Muscle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// A muscle name that is not one of the 18.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "unknown muscle `{0}`; expected an id such as zygomatic_major, a table column m1..m17, or jaw"
)]
pub struct UnknownMuscle(pub String);

impl FromStr for Muscle {
    type Err = UnknownMuscle;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Muscle::parse(s).ok_or_else(|| UnknownMuscle(s.to_string()))
    }
}

/// A value outside `[0, 1]` or not finite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value}: must be a finite number in [0, 1]")]
pub struct OutOfRange {
    pub name: &'static str,
    pub value: f64,
}

fn check(name: &'static str, value: f64) -> Result<f64, OutOfRange> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(OutOfRange { name, value })
    }
}

/// Emotion State Vector: six intensities in `[0, 1]`, in the paper's order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Esv([f64; 6]);

impl Esv {
    /// All zero: no emotion.
    pub const NEUTRAL: Esv = Esv([0.0; 6]);

    pub fn new(values: [f64; 6]) -> Result<Esv, OutOfRange> {
        for (e, v) in Emotion::ALL.iter().zip(values) {
            check(e.id(), v)?;
        }
        Ok(Esv(values))
    }

    /// One emotion at `value`, the others 0.
    pub fn single(e: Emotion, value: f64) -> Result<Esv, OutOfRange> {
        Esv::NEUTRAL.with(e, value)
    }

    /// A copy with `e` set to `value`.
    pub fn with(mut self, e: Emotion, value: f64) -> Result<Esv, OutOfRange> {
        self.0[e.index()] = check(e.id(), value)?;
        Ok(self)
    }

    pub fn get(&self, e: Emotion) -> f64 {
        self.0[e.index()]
    }

    pub fn values(&self) -> &[f64; 6] {
        &self.0
    }
}

/// Facial Muscle Contraction Vector: 17 muscles and the jaw, in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fmcv([f64; 18]);

impl Fmcv {
    /// No contraction: the neutral face.
    pub const NEUTRAL: Fmcv = Fmcv([0.0; 18]);

    pub fn new(values: [f64; 18]) -> Result<Fmcv, OutOfRange> {
        for (m, v) in Muscle::ALL.iter().zip(values) {
            check(m.id(), v)?;
        }
        Ok(Fmcv(values))
    }

    pub fn with(mut self, m: Muscle, value: f64) -> Result<Fmcv, OutOfRange> {
        self.0[m.index()] = check(m.id(), value)?;
        Ok(self)
    }

    pub fn get(&self, m: Muscle) -> f64 {
        self.0[m.index()]
    }

    pub fn values(&self) -> &[f64; 18] {
        &self.0
    }

    pub fn iter(&self) -> impl Iterator<Item = (Muscle, f64)> + '_ {
        Muscle::ALL.into_iter().zip(self.0)
    }

    /// Values straight from the engine, clamped into `[0, 1]`.
    pub(crate) fn from_clamped(values: [f64; 18]) -> Fmcv {
        Fmcv(values.map(|v| v.clamp(0.0, 1.0)))
    }
}
