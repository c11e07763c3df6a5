//! `explain` with a declared emotion beyond the six above the threshold:
//! the parts mixed, each emotion's own rules (or a blend table of two of
//! the six), and per muscle what gives it
//! ([`expression::EmotionSet::explain`]).

use expression::{DeclaredSource, EmotionSet, ExplainedDeclared, Muscle, System};

use super::explain::{contribution, CollectionJson, ExplanationJson, MuscleExplanationJson};
use super::FmcvJson;

impl ExplanationJson {
    /// The explanation of `x` for `muscles`; with `all`, the rules that did
    /// not fire too. Each part of the mixture is a collection with its
    /// weight; a muscle's contributions are, per part, the emotion that
    /// gives it (or the blend table) at the part's weight, or, where a
    /// one-sided emotion gives a paired muscle, it and the other emotion
    /// at half of it each (the sides' mean).
    pub fn declared(
        system: &System,
        set: &EmotionSet,
        x: &ExplainedDeclared,
        muscles: &[Muscle],
        all: bool,
    ) -> ExplanationJson {
        let engine = |name: &str| {
            set.engine_named(system, name)
                .expect("a shown emotion or blend is declared")
        };
        let muscle_json = |m: Muscle| {
            let k = m.index();
            let contributions = x.contributions[k]
                .iter()
                .map(|c| {
                    let (name, ex) = match c.source {
                        DeclaredSource::Emotion(i) => (&x.parts[i].name, &x.parts[i].engine),
                        DeclaredSource::Blend(b) => (&x.blends[b].0, &x.blends[b].1),
                    };
                    // Named by the rules that give it: the emotion (within
                    // a part by regions) or the blend table.
                    contribution(engine(name), ex, k, name.clone(), c.weight, all)
                })
                .collect();
            MuscleExplanationJson {
                muscle: m.id(),
                column: m.column(),
                value: x.shown.fmcv.get(m),
                contributions,
            }
        };
        let pre: Vec<f64> = Muscle::ALL
            .iter()
            .map(|&m| {
                let j = muscle_json(m);
                j.contributions
                    .iter()
                    .map(|c| c.weight * c.centroid)
                    .sum::<f64>()
                    .clamp(0.0, 1.0)
            })
            .collect();
        ExplanationJson {
            felt: None,
            displayed: None,
            mode: x.shown.mode,
            emotions: x.shown.emotions.clone(),
            selection: x.selection,
            threshold: system.config().threshold,
            above: x
                .parts
                .iter()
                .map(|p| (p.name.clone(), p.intensity))
                .collect(),
            collections: x
                .collections
                .iter()
                .map(|c| CollectionJson {
                    collection: c.name.clone(),
                    weight: c.weight,
                    inputs: c.inputs.clone(),
                })
                .collect(),
            fmcv: FmcvJson(x.shown.fmcv),
            muscles: muscles.iter().map(|&m| muscle_json(m)).collect(),
            memberships: x
                .parts
                .iter()
                .map(|p| {
                    let v = &engine(&p.name).inputs()[0];
                    let degrees = v
                        .terms
                        .iter()
                        .map(|t| (t.name.clone(), t.membership(p.intensity)))
                        .collect();
                    (p.name.clone(), degrees)
                })
                .collect(),
            style: system.style().map(|s| super::explain::StyleChangesJson {
                name: s.name.clone(),
                emotions: Vec::new(),
                muscles: Muscle::ALL
                    .iter()
                    .filter(|&&m| (pre[m.index()] - x.shown.fmcv.get(m)).abs() > 1e-12)
                    .map(|&m| (m.id(), pre[m.index()], x.shown.fmcv.get(m)))
                    .collect(),
            }),
        }
    }
}
