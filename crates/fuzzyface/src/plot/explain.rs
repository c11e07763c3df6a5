//! The drawing of an explanation (`explain --plot`).

use expression::Muscle;

use super::Panel;

/// The panels of `explain --plot`: each collection's inputs on their
/// intensity sets, and per muscle the activated and aggregated sets.
pub fn panels(
    system: &expression::System,
    x: &expression::Explained,
    muscles: &[Muscle],
) -> Vec<Panel> {
    let mut panels = Vec::new();
    for p in &x.parts {
        let engine = system.engine(p.kind);
        for (v, &input) in engine.inputs().iter().zip(&p.inputs) {
            panels.push(Panel {
                title: format!("{}: {} = {input:.3}", p.kind.stem(), v.name),
                min: v.min,
                max: v.max,
                terms: v.terms.clone(),
                fills: Vec::new(),
                markers: vec![(format!("{input:.3}"), input)],
            });
        }
    }
    for &m in muscles {
        let k = m.index();
        for p in &x.parts {
            let engine = system.engine(p.kind);
            let var = &engine.outputs()[k];
            let out = &p.engine.outputs[k];
            let clip = |t: &fuzzy::Term, a: f64| -> Vec<(f64, f64)> {
                (0..=400)
                    .map(|i| var.min + (var.max - var.min) * i as f64 / 400.0)
                    .map(|v| (v, t.membership(v).min(a)))
                    .collect()
            };
            let mut fills: Vec<(String, Vec<(f64, f64)>)> = var
                .terms
                .iter()
                .zip(&out.term_activations)
                .filter(|(_, &a)| a > 0.0)
                .map(|(t, &a)| (format!("{} at {a:.3}", t.name), clip(t, a)))
                .collect();
            if let Some(agg) = out.aggregated.as_ref().filter(|a| !a.is_empty()) {
                fills.push(("aggregated".into(), agg.clone()));
            }
            let value = p.value(k);
            panels.push(Panel {
                title: format!(
                    "{} {}: {:.3} x {} centroid {value:.4}",
                    m.column(),
                    m.id(),
                    p.weight,
                    p.kind.stem()
                ),
                min: var.min,
                max: var.max,
                terms: var.terms.clone(),
                markers: if fills.is_empty() {
                    Vec::new()
                } else {
                    vec![(format!("centroid {value:.4}"), value)]
                },
                fills,
            });
        }
    }
    panels
}
