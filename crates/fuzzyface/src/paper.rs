//! The paper's examples: the ESVs of Figures 5, 6 and 7.

use expression::{Emotion, Esv};

/// The paper's figures of faces: number and caption.
pub const FIGURES: [(u8, &str); 3] = [
    (
        5,
        "Fig. 5  Basic emotions at 0.9: neutral, sadness, happiness, anger, fear, disgust, surprise",
    ),
    (6, "Fig. 6  Increasing surprise"),
    (
        7,
        "Fig. 7  Blends: anger + disgust (left), happiness + surprise (right)",
    ),
];

/// One face of the paper's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Example {
    /// 5, 6 or 7.
    pub figure: u8,
    /// What the face shows: `neutral`, `happiness`, `surprise 0.4`,
    /// `anger+disgust`.
    pub name: String,
    pub esv: Esv,
}

impl Example {
    /// `fig5 happiness`: the figure and the name.
    pub fn label(&self) -> String {
        format!("fig{} {}", self.figure, self.name)
    }

    /// `fig5-happiness`: the label without spaces, also the stem of the
    /// panel's file written by `fuzzyface figures`.
    pub fn id(&self) -> String {
        self.label().replace(' ', "-")
    }

    /// The caption of the example's figure.
    pub fn caption(&self) -> &'static str {
        FIGURES
            .iter()
            .find(|f| f.0 == self.figure)
            .map_or("", |f| f.1)
    }
}

/// The ESVs of the paper's Figures 5-7, in figure order.
pub fn paper_examples() -> Vec<Example> {
    let one = |e: Emotion, v: f64| Esv::single(e, v).expect("valid");
    let example = |figure: u8, name: String, esv: Esv| Example { figure, name, esv };
    let mut v = vec![example(5, "neutral".into(), Esv::NEUTRAL)];
    for e in Emotion::ALL {
        v.push(example(5, e.to_string(), one(e, 0.9)));
    }
    for x in [0.2, 0.4, 0.6, 0.8, 1.0] {
        v.push(example(
            6,
            format!("surprise {x:.1}"),
            one(Emotion::Surprise, x),
        ));
    }
    let two = |a: Emotion, b: Emotion| {
        let esv = Esv::NEUTRAL
            .with(a, 0.8)
            .and_then(|e| e.with(b, 0.8))
            .expect("valid");
        example(7, format!("{a}+{b}"), esv)
    };
    v.push(two(Emotion::Anger, Emotion::Disgust));
    v.push(two(Emotion::Happiness, Emotion::Surprise));
    v
}

/// The expressions of the paper's Table 4, in its order.
pub const TABLE4_LABELS: [&str; 7] = [
    "neutral",
    "sadness",
    "happiness",
    "anger",
    "fear",
    "disgust",
    "surprise",
];

/// The paper's Table 4: how 20 people named the seven faces of Figure 5,
/// in percent. `TABLE4[recognised][intended]`, both in
/// [`TABLE4_LABELS`] order; each column sums to 100 (5% is one person).
pub const TABLE4: [[u32; 7]; 7] = [
    [95, 0, 0, 0, 0, 0, 5],
    [0, 75, 0, 15, 5, 5, 0],
    [0, 0, 100, 0, 0, 0, 0],
    [5, 5, 0, 70, 10, 10, 0],
    [0, 15, 0, 0, 80, 0, 5],
    [0, 5, 0, 10, 5, 75, 5],
    [0, 0, 0, 5, 0, 10, 85],
];

/// The paper's seven answers for the anger + disgust blend of Figure 7, in
/// the order it lists them, with how many of its 20 people chose each.
pub const FIGURE7_ANSWERS: [(&str, u32); 7] = [
    ("sadness and disgust", 0),
    ("anger and disgust", 11),
    ("fear and anger", 0),
    ("fear and sadness", 0),
    ("sadness only", 3),
    ("disgust only", 1),
    ("anger only", 5),
];

#[cfg(test)]
mod tests {
    use super::{FIGURE7_ANSWERS, TABLE4};

    #[test]
    fn table4_columns_are_20_people() {
        for c in 0..7 {
            assert_eq!(TABLE4.iter().map(|r| r[c]).sum::<u32>(), 100, "column {c}");
        }
        assert_eq!(FIGURE7_ANSWERS.iter().map(|a| a.1).sum::<u32>(), 20);
    }
}
