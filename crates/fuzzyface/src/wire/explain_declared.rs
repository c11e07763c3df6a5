//! `explain` with a declared emotion beyond the six above the threshold:
//! the one or two emotions shown, each one's own rules, and per muscle the
//! emotion whose region it is ([`expression::EmotionSet::explain`]).

use expression::{EmotionSet, ExplainedDeclared, Muscle, System};

use super::explain::{contribution, CollectionJson, ExplanationJson, MuscleExplanationJson};
use super::FmcvJson;

impl ExplanationJson {
    /// The explanation of `x` for `muscles`; with `all`, the rules that did
    /// not fire too. Each shown emotion is a collection of weight 1 (its
    /// one-emotion rules); a muscle's contribution is the emotion that
    /// gives it, at weight 1, or, where a one-sided emotion gives a paired
    /// muscle, it and the other emotion at 0.5 each (the sides' mean).
    pub fn declared(
        system: &System,
        set: &EmotionSet,
        x: &ExplainedDeclared,
        muscles: &[Muscle],
        all: bool,
    ) -> ExplanationJson {
        let engine = |name: &str| {
            set.engine_named(system, name)
                .expect("a shown emotion is declared")
        };
        let muscle_json = |m: Muscle| {
            let k = m.index();
            let holder = x.from[k];
            let sided = m.is_paired() && x.parts[holder].side.is_some();
            let mut shares = vec![(holder, if sided { 0.5 } else { 1.0 })];
            if sided {
                if let Some(other) = (0..x.parts.len()).find(|&i| i != holder) {
                    shares.push((other, 0.5));
                }
            }
            let contributions = shares
                .into_iter()
                .map(|(i, weight)| {
                    let p = &x.parts[i];
                    contribution(engine(&p.name), &p.engine, k, p.name.clone(), weight, all)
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
            selection: "regions",
            threshold: system.config().threshold,
            above: x
                .parts
                .iter()
                .map(|p| (p.name.clone(), p.intensity))
                .collect(),
            collections: x
                .parts
                .iter()
                .map(|p| CollectionJson {
                    collection: p.name.clone(),
                    weight: 1.0,
                    inputs: vec![(p.name.clone(), p.intensity)],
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
