//! The membership functions of a rule system, one panel per distinct
//! variable (`rules plot`).

use super::Panel;

/// One panel per distinct variable of the system's engines (same range
/// and terms), and its file stem: `intensity` for the one shared by every
/// input, `contraction` for the one shared by every output, else
/// `input-NAME` / `output-NAME` after its first variable.
pub fn set_plots(system: &expression::System) -> Vec<(String, Panel)> {
    type Group = (f64, f64, Vec<fuzzy::Term>, Vec<String>);
    let mut inputs: Vec<Group> = Vec::new();
    let mut outputs: Vec<Group> = Vec::new();
    let add = |groups: &mut Vec<Group>, name: &str, min: f64, max: f64, terms: &[fuzzy::Term]| {
        match groups
            .iter_mut()
            .find(|g| g.0 == min && g.1 == max && g.2 == terms)
        {
            Some(g) if !g.3.iter().any(|n| n == name) => g.3.push(name.to_string()),
            Some(_) => {}
            None => groups.push((min, max, terms.to_vec(), vec![name.to_string()])),
        }
    };
    for e in system.engines() {
        for v in e.inputs() {
            add(&mut inputs, &v.name, v.min, v.max, &v.terms);
        }
        for v in e.outputs() {
            add(&mut outputs, &v.name, v.min, v.max, &v.terms);
        }
    }
    let mut files = Vec::new();
    for (kind, shared, groups) in [
        ("input", "intensity", inputs),
        ("output", "contraction", outputs),
    ] {
        let one = groups.len() == 1;
        for (min, max, terms, names) in groups {
            let file = if one {
                shared.to_string()
            } else {
                format!("{kind}-{}", names[0])
            };
            let title = if one {
                format!("{shared}: every {kind} ({})", names.join(", "))
            } else {
                format!("{kind}s {}", names.join(", "))
            };
            let panel = Panel {
                title,
                min,
                max,
                terms,
                fills: Vec::new(),
                markers: Vec::new(),
            };
            files.push((file, panel));
        }
    }
    files
}
