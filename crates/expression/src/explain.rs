//! Why the system gives an FMCV: the mode selection (which emotions are
//! above the threshold, which collections are mixed and with what weight)
//! and, per collection, the fuzzy engine's own explanation (every rule's
//! activation, every muscle's activated terms, aggregated set and
//! centroid). The FMCV is the weighted sum of the collections' values,
//! clamped to [0, 1], exactly as [`System::evaluate`] computes it.

use fuzzy::Explanation as EngineExplanation;
use model::{Emotion, Esv, Fmcv};

use crate::system::{at_rest_if_nan, inputs_of, Mode, System};
use crate::tables::TableKind;

/// One rule collection in an explanation.
#[derive(Debug, Clone, PartialEq)]
pub struct ExplainedPart {
    pub kind: TableKind,
    /// Its share of the FMCV (1 under the paper's selection).
    pub weight: f64,
    /// Its inputs: the intensities of its emotions.
    pub inputs: Vec<f64>,
    /// The engine's explanation at those inputs.
    pub engine: EngineExplanation,
}

/// The explanation of one ESV.
#[derive(Debug, Clone, PartialEq)]
pub struct Explained {
    /// The emotions strictly above the threshold, in the paper's order.
    pub above: Vec<Emotion>,
    pub mode: Mode,
    /// The collections mixed, singles first in the paper's order.
    pub parts: Vec<ExplainedPart>,
    /// What [`System::evaluate`] gives.
    pub fmcv: Fmcv,
    /// With a style: the ESV the rules saw (after its input shaping) and
    /// the rules' FMCV before its output shaping.
    pub styled: Option<(Esv, Fmcv)>,
}

impl ExplainedPart {
    /// This collection's value for muscle output `m` (NaN read as 0, the
    /// muscle at rest), before weighting.
    pub fn value(&self, m: usize) -> f64 {
        at_rest_if_nan(self.engine.outputs[m].value)
    }
}

impl System {
    /// Explains the FMCV of `esv` (see [`Explained`]).
    pub fn explain(&self, felt: &Esv) -> Explained {
        let seen = self.styled(felt);
        let esv = &seen;
        let parts = self.parts(esv);
        let x = self.mix(esv, &parts, &mut self.scratch());
        let threshold = self.config().threshold;
        let above = Emotion::ALL
            .into_iter()
            .filter(|e| esv.get(*e) > threshold)
            .collect();
        let parts = parts
            .iter()
            .map(|(kind, weight)| {
                let (inputs, n) = inputs_of(kind, esv);
                let engine = self
                    .engine(kind)
                    .explain(&inputs[..n])
                    .expect("inputs from a validated ESV fit the checked engines");
                ExplainedPart {
                    kind,
                    weight,
                    inputs: inputs[..n].to_vec(),
                    engine,
                }
            })
            .collect();
        let (fmcv, styled) = match self.style() {
            None => (x.fmcv, None),
            Some(s) => (s.post(&x.fmcv), Some((seen, x.fmcv))),
        };
        Explained {
            above,
            mode: x.mode,
            parts,
            fmcv,
            styled,
        }
    }
}
