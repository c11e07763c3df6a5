//! The paper's Table 1: the 17 facial muscles, and the jaw.

use std::fmt;
use std::str::FromStr;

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

impl Region {
    /// `brows`, `eyes` or `mouth`: the region's name in files and JSON.
    pub fn id(self) -> &'static str {
        match self {
            Region::Brows => "brows",
            Region::Eyes => "eyes",
            Region::Mouth => "mouth",
        }
    }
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

/// How many of the [`Muscle`]s are facial muscles (all but the jaw).
pub const FACIAL_MUSCLES: usize = 17;

impl Muscle {
    /// The 17 facial muscles of Table 1, without the jaw.
    pub const FACIAL: [Muscle; FACIAL_MUSCLES] = {
        let mut out = [Muscle::ZygomaticMajor; FACIAL_MUSCLES];
        let mut i = 0;
        while i < FACIAL_MUSCLES {
            out[i] = Muscle::ALL[i];
            i += 1;
        }
        out
    };

    /// The position in [`Muscle::ALL`] and in an FMCV.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The jaw angle, the 18th value of an FMCV: one for the whole face.
    pub fn is_jaw(self) -> bool {
        self == Muscle::Jaw
    }

    /// Whether the muscle comes as a left and a right one that can
    /// contract apart: every facial muscle but orbicularis oris, which
    /// rings the mouth (and not the jaw).
    pub fn is_paired(self) -> bool {
        !matches!(self, Muscle::OrbicularisOris | Muscle::Jaw)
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
/// inner brow rises (Ekman & Friesen's FACS; `docs/src/reference/face.md`): the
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
#[derive(Debug, Clone, PartialEq)]
pub struct UnknownMuscle(pub String);

impl fmt::Display for UnknownMuscle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown muscle `{}`; expected an id such as zygomatic_major, a table column m1..m17, or jaw",
            self.0
        )
    }
}

impl std::error::Error for UnknownMuscle {}

impl FromStr for Muscle {
    type Err = UnknownMuscle;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Muscle::parse(s).ok_or_else(|| UnknownMuscle(s.to_string()))
    }
}
