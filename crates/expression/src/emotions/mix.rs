//! Which emotions a felt state with a declared emotion shows, and with
//! what weights ([`parts`]), and the face of each part
//! ([`EmotionSet::part_face`]).
//!
//! Under the smooth selection (the default) this is the paper's system's
//! cross-fade ([`crate::Selection::Smooth`]) over all the emotions, the
//! declared ones among them: the singles share `a1 - a2` and the pairs
//! `a2`, where `a1` and `a2` are the two largest "owns" `clamp((x - t) /
//! ramp, 0, 1)`; a single's share goes by its own and by how far it leads
//! each other emotion (`clamp(0.5 + 0.5 (x - y) / gap, 0, 1)`), a pair's
//! by both owns and how far its weaker leads the rest. A declared emotion
//! counts in those leads only as far as it is above the threshold (a
//! lead over it is `1 - own (1 - lead)`), so that the mixture is the
//! six's own where every declared emotion is at the threshold, and the
//! face does not jump when one crosses it. Under the paper's hard switch
//! (and a style's single policy) the part is the two strongest above the
//! threshold, or the one.

use super::EmotionSet;
use crate::system::selection::{ahead, unit};
use crate::tables::TableKind;
use crate::{Muscle, Selection, System};
use model::Emotion;

/// One part of the mixture: one or two emotions (index among
/// [`EmotionSet::names`], intensity), strongest first, and its weight.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Part {
    pub emotions: Vec<(usize, f64)>,
    pub weight: f64,
}

/// The face of one part.
pub(super) struct PartFace {
    pub values: [f64; 18],
    /// Each muscle's left and right, where a one-sided emotion is in it.
    pub sides: Option<[(f64, f64); 18]>,
    /// Per muscle, which of the part's emotions gives it (index in
    /// `Part::emotions`).
    pub from: [usize; 18],
    /// The six's blend table and its inputs (in its order), for a pair of
    /// the six.
    pub blend: Option<(TableKind, [f64; 2])>,
}

/// How far an emotion at `x` is in: 0 at the threshold `t`, 1 from
/// `t + ramp` up (the smooth selection's "own").
pub(super) fn own(x: f64, t: f64, ramp: f64) -> f64 {
    unit((x - t) / ramp)
}

/// The parts `values` (the six, then the declared, as
/// [`EmotionSet::names`]) show with threshold `t` under `selection`.
pub(super) fn parts(values: &[f64], t: f64, selection: Selection) -> Vec<Part> {
    match selection {
        Selection::Smooth { ramp, gap } => smooth(values, t, ramp, gap),
        Selection::StrictPaper | Selection::Single => {
            let mut above: Vec<(usize, f64)> = values
                .iter()
                .copied()
                .enumerate()
                .filter(|&(_, x)| x > t)
                .collect();
            above.sort_by(|a, b| b.1.total_cmp(&a.1));
            let n = if selection == Selection::Single { 1 } else { 2 };
            above.truncate(n);
            if above.is_empty() {
                return Vec::new();
            }
            vec![Part {
                emotions: above,
                weight: 1.0,
            }]
        }
    }
}

fn smooth(v: &[f64], t: f64, ramp: f64, gap: f64) -> Vec<Part> {
    let owns: Vec<f64> = v.iter().map(|&x| own(x, t, ramp)).collect();
    let mut sorted = owns.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let a1 = sorted.first().copied().unwrap_or(0.0);
    let a2 = sorted.get(1).copied().unwrap_or(0.0);
    let mut parts = Vec::new();
    if a1 == 0.0 {
        return parts;
    }
    // How far `a` leads emotion `k`: a declared emotion only as far as it
    // is above the threshold.
    let beat = |a: f64, k: usize| {
        let lead = ahead(a, v[k], gap);
        if k < 6 {
            lead
        } else {
            1.0 - owns[k] * (1.0 - lead)
        }
    };
    let n = v.len();
    if a1 - a2 > 0.0 {
        let rho: Vec<f64> = (0..n)
            .map(|i| {
                if owns[i] == 0.0 {
                    return 0.0;
                }
                owns[i]
                    * (0..n)
                        .filter(|&k| k != i)
                        .map(|k| beat(v[i], k))
                        .product::<f64>()
            })
            .collect();
        let total: f64 = rho.iter().sum();
        for (i, &r) in rho.iter().enumerate().filter(|(_, r)| **r > 0.0) {
            parts.push(Part {
                emotions: vec![(i, v[i])],
                weight: (a1 - a2) * r / total,
            });
        }
    }
    if a2 > 0.0 {
        let mut pairs = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                if owns[i] == 0.0 || owns[j] == 0.0 {
                    continue;
                }
                let low = v[i].min(v[j]);
                let pi = owns[i]
                    * owns[j]
                    * (0..n)
                        .filter(|&k| k != i && k != j)
                        .map(|k| beat(low, k))
                        .product::<f64>();
                if pi > 0.0 {
                    // Strongest first; the first declared among equals.
                    let pair = if v[j] > v[i] {
                        vec![(j, v[j]), (i, v[i])]
                    } else {
                        vec![(i, v[i]), (j, v[j])]
                    };
                    pairs.push((pair, pi));
                }
            }
        }
        let total: f64 = pairs.iter().map(|p| p.1).sum();
        for (emotions, pi) in pairs {
            parts.push(Part {
                emotions,
                weight: a2 * pi / total,
            });
        }
    }
    parts
}

impl EmotionSet {
    /// The muscle values of emotion `i` alone at `x` (its single-emotion
    /// rules), NaN read as 0.
    fn alone(&self, system: &System, i: usize, x: f64) -> [f64; 18] {
        if i < 6 {
            system.single(Emotion::ALL[i], x)
        } else {
            let mut out = [0.0; 18];
            let e = &self.declared[i - 6].engine;
            let _ = e.evaluate(&[x.clamp(0.0, 1.0)], &mut out, &mut e.scratch());
            out.map(|v| if v.is_nan() { 0.0 } else { v })
        }
    }

    /// The face of one part: an emotion alone by its rules; two of the six
    /// by their blend table; two with a declared one by regions (each
    /// muscle from the emotion holding its region).
    pub(super) fn part_face(&self, system: &System, part: &[(usize, f64)]) -> PartFace {
        let side = |i: usize| (i >= 6).then(|| self.declared[i - 6].side).flatten();
        let (a, xa) = part[0];
        if let Some(&(b, xb)) = part.get(1).filter(|&&(b, _)| a < 6 && b < 6) {
            let (lo, hi) = if a < b {
                ((a, xa), (b, xb))
            } else {
                ((b, xb), (a, xa))
            };
            let kind = TableKind::Blend(Emotion::ALL[lo.0], Emotion::ALL[hi.0]);
            let inputs = [lo.1.clamp(0.0, 1.0), hi.1.clamp(0.0, 1.0)];
            let mut out = [0.0; 18];
            let e = system.engine(kind);
            let _ = e.evaluate(&inputs, &mut out, &mut e.scratch());
            return PartFace {
                values: out.map(|v| if v.is_nan() { 0.0 } else { v }),
                sides: None,
                from: [0; 18],
                blend: Some((kind, inputs)),
            };
        }
        let va = self.alone(system, a, xa);
        let mut v = va;
        let indices: Vec<(usize, f64)> = part.to_vec();
        let holders = self.holders(&indices);
        let from = holders.map(|h| usize::from(h != a));
        let mut other = [0.0f64; 18];
        if let Some(&(b, xb)) = part.get(1) {
            let vb = self.alone(system, b, xb);
            for k in 0..18 {
                if holders[k] == b {
                    (v[k], other[k]) = (vb[k], va[k]);
                } else {
                    other[k] = vb[k];
                }
            }
        }
        let mut sides = None;
        if part.iter().any(|&(i, _)| side(i).is_some()) {
            let mut s = [(0.0, 0.0); 18];
            for (k, m) in Muscle::ALL.iter().enumerate() {
                s[k] = match side(holders[k]) {
                    Some(crate::bml::Side::Left) if m.is_paired() => (v[k], other[k]),
                    Some(crate::bml::Side::Right) if m.is_paired() => (other[k], v[k]),
                    _ => (v[k], v[k]),
                };
                v[k] = (s[k].0 + s[k].1) / 2.0;
            }
            sides = Some(s);
        }
        PartFace {
            values: v,
            sides,
            from,
            blend: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::smooth;

    /// With every declared emotion at the threshold the mixture is the
    /// six's: the parts and weights of the paper's system's cross-fade.
    #[test]
    fn at_the_threshold_the_mixture_is_the_six_s() {
        let six = [0.2, 0.7, 0.55, 0.0, 0.31, 0.1];
        let mut with = six.to_vec();
        with.extend([0.1, 0.05]);
        let a = smooth(&six, 0.1, 0.2, 0.25);
        let b = smooth(&with, 0.1, 0.2, 0.25);
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(p.emotions, q.emotions);
            assert!((p.weight - q.weight).abs() < 1e-12, "{p:?} {q:?}");
        }
        let total: f64 = b.iter().map(|p| p.weight).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
}
