//! Why a felt state with a declared emotion shows as it does
//! ([`EmotionSet::explain`]): the parts mixed (`mix.rs`), each emotion's
//! engine explained at its intensity, and what gives each muscle.

use super::{EmotionSet, Felt, Shown};
use crate::bml::Side;
use crate::{Muscle, Region, System};

/// One emotion shown in [`ExplainedDeclared`].
#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredPart {
    pub name: String,
    pub intensity: f64,
    /// The regions it holds in a blend.
    pub holds: Vec<Region>,
    /// The one side it moves, if one-sided: a paired muscle it gives is
    /// the mean of its value on that side and the other emotion's (or
    /// rest) on the other.
    pub side: Option<Side>,
    /// Its one-emotion engine's explanation at its intensity.
    pub engine: fuzzy::Explanation,
}

/// Why a felt state with a declared emotion shows as it does
/// ([`EmotionSet::explain`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ExplainedDeclared {
    /// Every emotion a part shows by its own rules, strongest first.
    pub parts: Vec<DeclaredPart>,
    /// The six's blend tables that parts show, by stem, explained.
    pub blends: Vec<(String, fuzzy::Explanation)>,
    /// The parts mixed: an emotion (`pain`), two by regions
    /// (`pain+contempt`) or a blend table of two of the six.
    pub collections: Vec<DeclaredCollection>,
    /// Per muscle (18), what gives its value: the weighted sum of these.
    pub contributions: Vec<Vec<DeclaredContribution>>,
    /// `smooth` (the cross-fade) or `regions` (the two strongest only).
    pub selection: &'static str,
    /// The face (a style's output shaping and one-sided means included).
    pub shown: Shown,
}

/// One part of the mixture [`ExplainedDeclared`] explains.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredCollection {
    pub name: String,
    pub weight: f64,
    /// Its emotions and their intensities, strongest first.
    pub inputs: Vec<(String, f64)>,
}

/// Where a muscle's share comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeclaredSource {
    /// An emotion's own rules: index in [`ExplainedDeclared::parts`].
    Emotion(usize),
    /// A blend table: index in [`ExplainedDeclared::blends`].
    Blend(usize),
}

/// A share of one muscle's value: `weight` times the source's centroid,
/// in collection `collection`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeclaredContribution {
    pub collection: usize,
    pub source: DeclaredSource,
    pub weight: f64,
}

impl EmotionSet {
    /// Why `felt` shows as it does, when a declared emotion is above the
    /// threshold (`None` otherwise: the face is then the system's, and
    /// [`System::explain`] tells why): the parts mixed and their weights,
    /// each emotion's engine explained at its intensity, and what gives
    /// each muscle.
    pub fn explain(&self, system: &System, felt: &Felt) -> Option<ExplainedDeclared> {
        let t = system.config().threshold;
        if felt.extra.iter().all(|&x| x <= t) {
            return None;
        }
        let (mixed, shown) = self.mixed(system, felt);
        let names = self.names();
        let mut parts: Vec<DeclaredPart> = Vec::new();
        let mut blends: Vec<(String, fuzzy::Explanation)> = Vec::new();
        let mut collections = Vec::new();
        let mut contributions: Vec<Vec<DeclaredContribution>> = vec![Vec::new(); 18];
        for (c, (p, face)) in mixed.iter().enumerate() {
            let mut part_of = |i: usize, x: f64| -> usize {
                if let Some(k) = parts.iter().position(|q| q.name == names[i]) {
                    return k;
                }
                parts.push(DeclaredPart {
                    name: names[i].to_string(),
                    intensity: x,
                    holds: self.holds(i).to_vec(),
                    side: (i >= 6).then(|| self.declared[i - 6].side).flatten(),
                    engine: self
                        .engine_of(system, i)
                        .explain(&[x.clamp(0.0, 1.0)])
                        .expect("one intensity fits a checked one-input engine"),
                });
                parts.len() - 1
            };
            let inputs: Vec<(String, f64)> = p
                .emotions
                .iter()
                .map(|&(i, x)| (names[i].to_string(), x))
                .collect();
            let name = match face.blend {
                Some((kind, ins)) => {
                    // Its emotions are listed among the parts too (their
                    // memberships), though the table gives the values.
                    for &(i, x) in &p.emotions {
                        part_of(i, x);
                    }
                    let ex = system
                        .engine(kind)
                        .explain(&ins)
                        .expect("two intensities fit a checked blend engine");
                    blends.push((kind.stem(), ex));
                    for list in &mut contributions {
                        list.push(DeclaredContribution {
                            collection: c,
                            source: DeclaredSource::Blend(blends.len() - 1),
                            weight: p.weight,
                        });
                    }
                    kind.stem()
                }
                None => {
                    let ids: Vec<usize> = p.emotions.iter().map(|&(i, x)| part_of(i, x)).collect();
                    for (k, m) in Muscle::ALL.iter().enumerate() {
                        let h = face.from[k];
                        let sided = m.is_paired() && parts[ids[h]].side.is_some();
                        let share = if sided { 0.5 } else { 1.0 };
                        contributions[k].push(DeclaredContribution {
                            collection: c,
                            source: DeclaredSource::Emotion(ids[h]),
                            weight: p.weight * share,
                        });
                        // A one-sided emotion's paired muscle: the mean of
                        // its side and the other emotion's (or rest).
                        if let (true, Some(&o)) = (sided, ids.get(1 - h)) {
                            contributions[k].push(DeclaredContribution {
                                collection: c,
                                source: DeclaredSource::Emotion(o),
                                weight: p.weight * 0.5,
                            });
                        }
                    }
                    inputs
                        .iter()
                        .map(|(n, _)| n.as_str())
                        .collect::<Vec<_>>()
                        .join("+")
                }
            };
            collections.push(DeclaredCollection {
                name,
                weight: p.weight,
                inputs,
            });
        }
        Some(ExplainedDeclared {
            parts,
            blends,
            collections,
            contributions,
            selection: match system.config().selection {
                crate::Selection::Smooth { .. } => "smooth",
                _ => "regions",
            },
            shown,
        })
    }
}
