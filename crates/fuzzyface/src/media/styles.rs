//! The styles sheet: agents' styles side by side, one row per style, one
//! column per basic emotion, each face as the style shows it.

use std::path::Path;

use anyhow::Result;
use expression::{Emotion, Esv, Performer, Style, System};
use rayon::iter::{IntoParallelRefIterator, ParallelIterator};
use render::Image;

use crate::scene::draw::{FaceRenderer, View};

/// Draws `styles` on `system` at `intensity`, each face `size` pixels, and
/// saves the sheet as a PNG at `out`.
pub fn styles_sheet(
    system: &System,
    styles: &[Style],
    intensity: f64,
    size: u32,
    out: &Path,
) -> Result<()> {
    let opts =
        crate::scene::draw::options(size, 3, false).map_err(|e| anyhow::anyhow!("--size: {e}"))?;
    let cells: Vec<(usize, Emotion)> = (0..styles.len())
        .flat_map(|s| Emotion::ALL.into_iter().map(move |e| (s, e)))
        .collect();
    let systems: Vec<System> = styles
        .iter()
        .map(|s| system.without_style().with_style(s.clone()))
        .collect();
    let face = std::sync::Arc::new(crate::scene::cache::face());
    let images: Vec<(Image, String)> = cells
        .par_iter()
        .map_init(
            || FaceRenderer::new(face.clone()),
            |r, &(s, e)| {
                let esv = Esv::NEUTRAL
                    .with(e, intensity)
                    .expect("an intensity in [0, 1]");
                let p = Performer::new(&systems[s]).show(&esv);
                let img = r.render(&crate::scene::pose_of(&p), View::Front, &opts);
                (img, format!("{} {}", styles[s].name, e.id()))
            },
        )
        .collect();
    let names: Vec<&str> = styles.iter().map(|s| s.name.as_str()).collect();
    let caption = format!(
        "Agent styles at intensity {intensity}: {}",
        names.join(", ")
    );
    let sheet = crate::media::sheet::sheet(&images, &caption, 6);
    crate::media::save_png(&sheet, out)
}
