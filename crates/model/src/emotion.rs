//! The six basic emotions.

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
#[derive(Debug, Clone, PartialEq)]
pub struct UnknownEmotion(pub String);

impl fmt::Display for UnknownEmotion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown emotion `{}`; expected one of: sadness, happiness, anger, fear, disgust, surprise",
            self.0
        )
    }
}

impl std::error::Error for UnknownEmotion {}

impl FromStr for Emotion {
    type Err = UnknownEmotion;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Emotion::ALL
            .into_iter()
            .find(|e| e.id() == s)
            .ok_or_else(|| UnknownEmotion(s.to_string()))
    }
}
