//! The extended emotions' sheet (`emotions-extended.png` of `figures`):
//! each declared emotion beyond the six at 0.8, and two blends with the
//! six, as [`expression::EmotionSet::show`] shows them.

use std::path::Path;

use anyhow::Result;
use expression::{EmotionSet, System};
use rayon::iter::{IntoParallelRefIterator, ParallelIterator};
use render::Image;

use crate::scene::draw::{FaceRenderer, View};

/// The faces of the sheet: a label and the `(name, intensity)` felt.
pub fn panels(set: &EmotionSet) -> Vec<(String, Vec<(String, f64)>)> {
    let mut out: Vec<(String, Vec<(String, f64)>)> = set
        .declared
        .iter()
        .map(|d| (format!("{} 0.8", d.name), vec![(d.name.clone(), 0.8)]))
        .collect();
    for (a, b) in [("contempt", "happiness"), ("pain", "surprise")] {
        if set.declared.iter().any(|d| d.name == a) {
            out.push((
                format!("{a}+{b}"),
                vec![(a.to_string(), 0.8), (b.to_string(), 0.6)],
            ));
        }
    }
    out
}

/// Draws the sheet of `set` on `system` to the PNG `path`.
pub fn extended_sheet(
    system: &System,
    set: &EmotionSet,
    size: u32,
    supersample: u32,
    path: &Path,
) -> Result<()> {
    let opts = crate::scene::draw::options(size, supersample, false)
        .map_err(|e| anyhow::anyhow!("--size/--supersample: {e}"))?;
    let panels = panels(set);
    let face = std::sync::Arc::new(crate::scene::cache::face());
    let images: Vec<(Image, String)> = panels
        .par_iter()
        .map_init(
            || FaceRenderer::new(face.clone()),
            |r, (label, pairs)| {
                let felt = set.felt(pairs).expect("declared names");
                let pose = crate::scene::pose_of_shown(&set.show(system, &felt));
                (r.render(&pose, View::Front, &opts), label.clone())
            },
        )
        .collect();
    let sheet = crate::media::sheet::sheet(
        &images,
        "Emotions beyond the six (pain, contempt, embarrassment, pride, amusement)",
        4,
    );
    crate::media::save_png(&sheet, path)
}
