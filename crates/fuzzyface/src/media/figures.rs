//! `fuzzyface render` and `fuzzyface figures`: faces as PNG files and the
//! paper's Figures 5, 6 and 7.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use expression::{Emotion, Esv, Expression, Fmcv, Mode, Muscle, System};
use face::Pose;
use rayon::iter::{IntoParallelRefIterator, ParallelIterator};
use render::Image;
use serde::Serialize;

use crate::wire::{EsvJson, FmcvJson};

use crate::scene::draw::{options, FaceRenderer, View};

/// One face of a figure: from an ESV through the rules, or (the muscle
/// sheet) from an FMCV set directly.
struct Panel {
    file: String,
    label: String,
    esv: Esv,
    fmcv: Option<Fmcv>,
}

#[derive(Serialize)]
struct FigureEntry {
    file: String,
    figure: String,
    label: String,
    view: &'static str,
    esv: EsvJson,
    mode: String,
    fmcv: FmcvJson,
}

#[derive(Serialize)]
struct Animation {
    file: String,
    figure: String,
    description: String,
    fps: u32,
    frames: usize,
}

#[derive(Serialize)]
struct Manifest {
    description: &'static str,
    size: u32,
    images: Vec<FigureEntry>,
    sheets: Vec<String>,
    animations: Vec<Animation>,
}

/// Figure 6 as an animation: surprise rising linearly from 0 to 1 over two
/// seconds, held for half a second.
fn rising_surprise() -> expression::Timeline {
    use expression::{Interp, Keyframe, Timeline};
    let key = |time: f64, x: f64| {
        let mut values = [None; 6];
        values[Emotion::Surprise.index()] = Some(x);
        Keyframe {
            time,
            values,
            interp: Interp::Linear,
            extra: Vec::new(),
        }
    };
    Timeline {
        keys: vec![key(0.0, 0.0), key(2.0, 1.0)],
        episodes: vec![],
        duration: 2.5,
        script: Default::default(),
        declared: Vec::new(),
        declared_episodes: Vec::new(),
    }
}

fn title(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

/// A panel's caption from its ESV: `Neutral`, `Sadness 0.9`,
/// `Anger + Disgust 0.8`.
fn caption_of(esv: &Esv) -> String {
    let shown: Vec<Emotion> = Emotion::ALL
        .into_iter()
        .filter(|e| esv.get(*e) > 0.0)
        .collect();
    match shown.iter().map(|e| esv.get(*e)).reduce(f64::max) {
        None => "Neutral".into(),
        Some(v) => {
            let names: Vec<String> = shown.iter().map(|e| title(e.id())).collect();
            format!("{} {v:.1}", names.join(" + "))
        }
    }
}

/// The paper's figures: (name, caption, panels), from
/// [`crate::paper::paper_examples`] (a panel's file is the example's id,
/// `fig5-sadness.png`).
fn figures() -> Vec<(String, &'static str, Vec<Panel>)> {
    let mut figs: Vec<(String, &'static str, Vec<Panel>)> = crate::paper::FIGURES
        .iter()
        .map(|&(n, caption)| (format!("fig{n}"), caption, Vec::new()))
        .collect();
    for example in crate::paper::paper_examples() {
        let fig = figs
            .iter_mut()
            .find(|f| f.0 == format!("fig{}", example.figure))
            .expect("every example belongs to a figure");
        fig.2.push(Panel {
            file: format!("{}.png", example.id()),
            label: caption_of(&example.esv),
            esv: example.esv,
            fmcv: None,
        });
    }
    // Each muscle alone at full contraction (both sides), labelled with
    // its action unit.
    let muscles = Muscle::ALL
        .into_iter()
        .map(|m| Panel {
            file: format!("muscle-{}.png", m.column()),
            label: format!("{} AU{}", m.column(), &m.action_units()[2..]),
            esv: Esv::NEUTRAL,
            fmcv: Some(Fmcv::NEUTRAL.with(m, 1.0).expect("1.0 is a contraction")),
        })
        .collect();
    figs.push((
        "muscles".into(),
        "Each muscle alone at 1.0 (both sides), with its FACS action unit",
        muscles,
    ));
    figs
}

/// Panels per row of a figure's contact sheet.
fn columns(name: &str) -> usize {
    if name == "muscles" {
        6
    } else {
        usize::MAX
    }
}

fn mode_name(mode: &Mode) -> String {
    let es: Vec<&str> = mode.emotions().iter().map(|e| e.id()).collect();
    if es.is_empty() {
        mode.name().to_string()
    } else {
        format!("{} ({})", mode.name(), es.join("+"))
    }
}

/// Writes every figure image, the contact sheets and `figures.json` into
/// `out`; returns the paths written.
pub fn write_figures(
    system: &System,
    out: &Path,
    size: u32,
    supersample: u32,
) -> Result<Vec<PathBuf>> {
    crate::io::atomic::out_dir(out)?;
    let opts = options(size, supersample, false)
        .map_err(|e| anyhow::anyhow!("--size/--supersample: {e}"))?;
    let mut written = Vec::new();
    let mut entries = Vec::new();
    let mut sheets = Vec::new();
    // Every panel is rendered in parallel (one renderer per worker), then
    // the files are written in order.
    let face = std::sync::Arc::new(crate::scene::cache::face());
    let figures = figures();
    let panels: Vec<(usize, &Panel, Expression)> = figures
        .iter()
        .enumerate()
        .flat_map(|(f, (_, _, panels))| panels.iter().map(move |p| (f, p)))
        .map(|(f, p)| {
            let x = match &p.fmcv {
                Some(fmcv) => Expression {
                    mode: Mode::Neutral,
                    fmcv: *fmcv,
                },
                None => system.evaluate(&p.esv),
            };
            (f, p, x)
        })
        .collect();
    let images: Vec<Image> = panels
        .par_iter()
        .map_init(
            || FaceRenderer::new(face.clone()),
            |r, (_, _, x)| r.render(&Pose::from_fmcv(&x.fmcv), View::Front, &opts),
        )
        .collect();
    let mut rows: Vec<Vec<(Image, String)>> = vec![Vec::new(); figures.len()];
    for ((f, p, Expression { mode, fmcv }), img) in panels.iter().zip(images) {
        let path = out.join(&p.file);
        crate::media::save_png(&img, &path)?;
        written.push(path);
        entries.push(FigureEntry {
            file: p.file.clone(),
            figure: figures[*f].0.to_string(),
            label: p.label.clone(),
            view: View::Front.id(),
            esv: EsvJson(p.esv),
            mode: if p.fmcv.is_some() {
                "muscles set directly".into()
            } else {
                mode_name(mode)
            },
            fmcv: FmcvJson(*fmcv),
        });
        rows[*f].push((img, p.label.clone()));
    }
    for ((name, caption, _), row) in figures.iter().zip(&rows) {
        let file = format!("{name}.png");
        let path = out.join(&file);
        crate::media::save_png(
            &crate::media::sheet::sheet(row, caption, columns(name)),
            &path,
        )?;
        written.push(path);
        sheets.push(file);
    }
    // Figure 6 in motion.
    let fps = 25;
    let timeline = rising_surprise();
    let script = crate::scene::frames::Script {
        system,
        timeline: &timeline,
        display: None,
        visemes: None,
        // The paper's figures: no blinks, gaze or head motion.
        live: expression::Liveliness::STILL,
        seed: expression::DEFAULT_SEED,
        emotions: None,
    };
    let states = script.states(fps);
    let bar = crate::scene::frames::progress(states.len(), "fig6.gif");
    let mut anim_opts = opts;
    anim_opts.supersample = supersample.min(2);
    let mut frames =
        crate::scene::frames::Frames::with_face(&states, View::Front, &anim_opts, face);
    let gif = out.join("fig6.gif");
    crate::media::write_gif(&gif, &mut frames, fps, &bar)?;
    bar.finish_and_clear();
    written.push(gif);
    let animations = vec![Animation {
        file: "fig6.gif".into(),
        figure: "fig6".into(),
        description: "surprise rising linearly from 0 to 1 over 2 s, then held for 0.5 s".into(),
        fps,
        frames: states.len(),
    }];
    let manifest = Manifest {
        description: "Faces of the paper's Figures 5-7 (Bui et al., 2001) and each muscle alone at 1.0 (muscles.png): each image with the ESV, the expression mode and the FMCV that made it. Files are relative to this file.",
        size,
        images: entries,
        sheets,
        animations,
    };
    let path = out.join("figures.json");
    let text = serde_json::to_string_pretty(&manifest).expect("manifest serializes");
    crate::io::write_bytes(&path, (text + "\n").as_bytes())?;
    written.push(path);
    Ok(written)
}

pub fn ensure_png_path(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(()),
        _ => bail!(
            "-o {}: the output must be a .png file, e.g. -o face.png",
            path.display()
        ),
    }
}
