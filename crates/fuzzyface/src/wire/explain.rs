//! `fuzzyface explain --json` and `/api/explain`: why an ESV gives its
//! FMCV, as JSON.

use expression::{Explained, Muscle, Selection, System};
use serde::Serialize;

use super::{EsvJson, FmcvJson};

/// `fuzzyface explain --json` (and, later, `/api/explain`): the mode
/// selection, the collections mixed and, per muscle, every contribution
/// with its fired rules, activated terms, aggregated set and centroid.
#[derive(Serialize)]
pub struct ExplanationJson {
    /// With display rules: the felt ESV (the rest explains the displayed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub felt: Option<EsvJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub displayed: Option<EsvJson>,
    pub mode: &'static str,
    pub emotions: Vec<String>,
    pub selection: &'static str,
    pub threshold: f64,
    /// The emotions strictly above the threshold, with their intensities
    /// (with a declared emotion beyond the six: the one or two shown).
    pub above: Vec<(String, f64)>,
    /// Each collection mixed and its weight.
    pub collections: Vec<CollectionJson>,
    pub fmcv: FmcvJson,
    pub muscles: Vec<MuscleExplanationJson>,
    /// Each emotion's membership in each of its intensity sets, `[emotion,
    /// [[term, degree], ...]]` (from the first collection that reads the
    /// emotion).
    pub memberships: Vec<(String, Vec<(String, f64)>)>,
    /// With a style: where it changed a value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub style: Option<StyleChangesJson>,
}

/// Where a style changed the values: each emotion whose input the rules
/// saw changed `[emotion, given, seen]`, each muscle whose value it changed
/// after the rules `[muscle, rules, shown]`.
#[derive(Serialize)]
pub struct StyleChangesJson {
    pub name: String,
    pub emotions: Vec<(&'static str, f64, f64)>,
    pub muscles: Vec<(&'static str, f64, f64)>,
}

#[derive(Serialize)]
pub struct CollectionJson {
    pub collection: String,
    pub weight: f64,
    pub inputs: Vec<(String, f64)>,
}

#[derive(Serialize)]
pub struct MuscleExplanationJson {
    pub muscle: &'static str,
    pub column: String,
    pub value: f64,
    pub contributions: Vec<ContributionJson>,
}

/// One collection's part in one muscle: `weight x centroid`.
#[derive(Serialize)]
pub struct ContributionJson {
    pub collection: String,
    pub weight: f64,
    pub rules: Vec<FiredRuleJson>,
    /// Each activated contraction term and its activation.
    pub activated: Vec<(String, f64)>,
    /// The aggregated set's breakpoints `[x, membership]`.
    pub aggregated: Vec<(f64, f64)>,
    pub centroid: f64,
}

#[derive(Serialize)]
pub struct FiredRuleJson {
    /// 1-based, in the collection's order (the table's row order).
    pub rule: usize,
    pub text: String,
    /// `[emotion, term, degree]` per proposition.
    pub when: Vec<(String, String, f64)>,
    pub activation: f64,
    /// The contraction term it concludes for this muscle.
    pub then: String,
}

impl ExplanationJson {
    /// The explanation of `x` for `muscles`; with `all`, the rules that did
    /// not fire too.
    pub fn new(
        system: &System,
        x: &Explained,
        esv: &expression::Esv,
        muscles: &[Muscle],
        all: bool,
    ) -> ExplanationJson {
        let config = system.config();
        // What the rules saw: the style's input shaping of `esv`.
        let given = *esv;
        let esv = &x.styled.map_or(given, |s| s.0);
        let muscle_json = |m: Muscle| {
            let k = m.index();
            let contributions = x
                .parts
                .iter()
                .map(|p| {
                    contribution(
                        system.engine(p.kind),
                        &p.engine,
                        k,
                        p.kind.stem(),
                        p.weight,
                        all,
                    )
                })
                .collect();
            MuscleExplanationJson {
                muscle: m.id(),
                column: m.column(),
                value: x.fmcv.get(m),
                contributions,
            }
        };
        ExplanationJson {
            felt: None,
            displayed: None,
            mode: x.mode.name(),
            emotions: x.mode.emotion_names(),
            selection: match config.selection {
                Selection::StrictPaper => "strict-paper",
                Selection::Smooth { .. } => "smooth",
                Selection::Single => "single",
            },
            threshold: config.threshold,
            above: x
                .above
                .iter()
                .map(|e| (e.id().to_string(), esv.get(*e)))
                .collect(),
            collections: x
                .parts
                .iter()
                .map(|p| CollectionJson {
                    collection: p.kind.stem(),
                    weight: p.weight,
                    inputs: p
                        .kind
                        .emotions()
                        .iter()
                        .zip(&p.inputs)
                        .map(|(e, &v)| (e.id().to_string(), v))
                        .collect(),
                })
                .collect(),
            fmcv: FmcvJson(x.fmcv),
            muscles: muscles.iter().map(|&m| muscle_json(m)).collect(),
            memberships: expression::Emotion::ALL
                .iter()
                .filter_map(|&e| {
                    let v = system
                        .engines()
                        .flat_map(|g| g.inputs())
                        .find(|v| v.name == e.id())?;
                    let x = esv.get(e);
                    let degrees = v
                        .terms
                        .iter()
                        .map(|t| (t.name.clone(), t.membership(x)))
                        .collect();
                    Some((e.id().to_string(), degrees))
                })
                .collect(),
            style: x.styled.map(|(seen, rules)| StyleChangesJson {
                name: system.style().map_or(String::new(), |s| s.name.clone()),
                emotions: expression::Emotion::ALL
                    .iter()
                    .filter(|&&e| given.get(e) != seen.get(e))
                    .map(|&e| (e.id(), given.get(e), seen.get(e)))
                    .collect(),
                muscles: Muscle::ALL
                    .iter()
                    .filter(|&&m| rules.get(m) != x.fmcv.get(m))
                    .map(|&m| (m.id(), rules.get(m), x.fmcv.get(m)))
                    .collect(),
            }),
        }
    }
}

/// One engine's part in muscle output `k`: its fired rules (all of them
/// with `all`), activated terms, aggregated set and centroid, as
/// `collection` with `weight`.
pub(super) fn contribution(
    engine: &fuzzy::Engine,
    ex: &fuzzy::Explanation,
    k: usize,
    collection: String,
    weight: f64,
    all: bool,
) -> ContributionJson {
    let out = &ex.outputs[k];
    let terms = &engine.outputs()[k].terms;
    let rules = engine
        .rules()
        .iter()
        .zip(&ex.rules)
        .enumerate()
        .filter_map(|(r, (rule, fired))| {
            let t = rule.consequents.iter().find(|c| c.output == k)?.term;
            (all || fired.activation > 0.0).then(|| FiredRuleJson {
                rule: r + 1,
                text: engine.rule_text(rule),
                when: fired
                    .propositions
                    .iter()
                    .map(|q| {
                        let v = &engine.inputs()[q.input];
                        let not = if q.negated { "not " } else { "" };
                        (
                            v.name.clone(),
                            format!("{not}{}", v.terms[q.term].name),
                            q.degree,
                        )
                    })
                    .collect(),
                activation: fired.activation,
                then: terms[t].name.clone(),
            })
        })
        .collect();
    let centroid = if out.value.is_nan() { 0.0 } else { out.value };
    ContributionJson {
        collection,
        weight,
        rules,
        activated: terms
            .iter()
            .zip(&out.term_activations)
            .filter(|(_, &a)| a > 0.0)
            .map(|(t, &a)| (t.name.clone(), a))
            .collect(),
        aggregated: out.aggregated.clone().unwrap_or_default(),
        centroid,
    }
}
