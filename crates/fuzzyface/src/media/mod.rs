//! Faces as images: the paper's figures ([`figures`]), contact sheets
//! ([`sheet`]), PNG files, and a timeline's frames as an animated GIF, an
//! APNG or a PNG sequence ([`write`]).

pub mod apng;
pub mod figures;
pub mod gif;
pub mod sheet;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::io::write_bytes;
use crate::scene::frames::Frames;

pub use apng::write_apng;
pub use gif::{gif_delay, write_gif};

/// Where the frames go, chosen by the `-o` path.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    Gif(PathBuf),
    Apng(PathBuf),
    /// A directory of `frame-00000.png`, ...
    Frames(PathBuf),
}

impl Output {
    pub fn from_path(path: &Path) -> Result<Output> {
        let text = path.to_string_lossy();
        if text.ends_with('/') || path.is_dir() {
            return Ok(Output::Frames(path.to_path_buf()));
        }
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase) {
            Some(e) if e == "gif" => Ok(Output::Gif(path.to_path_buf())),
            Some(e) if e == "png" => Ok(Output::Apng(path.to_path_buf())),
            _ => bail!(
                "-o {}: expected an animated .gif, an animated .png (APNG), or a directory ending in / for a PNG sequence",
                path.display()
            ),
        }
    }
}

/// Writes `--fmcv-out`: one JSON line per frame, atomically.
pub fn write_track(
    path: &Path,
    states: &[crate::scene::frames::FrameState],
    sel: crate::wire::Outputs,
) -> Result<()> {
    use std::io::Write;
    crate::io::write_atomic(path, |w| {
        for (k, s) in states.iter().enumerate() {
            writeln!(w, "{}", crate::scene::frames::state_line(k, s, sel))?;
        }
        Ok(())
    })
}

/// Writes an image as a PNG file, atomically.
pub fn save_png(image: &render::Image, path: &Path) -> Result<()> {
    let bytes = image
        .encode_png()
        .with_context(|| format!("cannot encode {}", path.display()))?;
    write_bytes(path, &bytes)
}

pub fn write_sequence(
    dir: &Path,
    frames: &mut Frames,
    bar: &indicatif::ProgressBar,
) -> Result<usize> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
    for k in 0..frames.len() {
        save_png(&frames.render(k), &dir.join(format!("frame-{k:05}.png")))?;
        bar.inc(1);
    }
    Ok(frames.len())
}

/// Renders and writes the frames where `output` says; returns what to
/// print.
pub fn write(
    output: &Output,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<String> {
    match output {
        Output::Gif(p) => {
            write_gif(p, frames, fps, bar)?;
            Ok(p.display().to_string())
        }
        Output::Apng(p) => {
            write_apng(p, frames, fps, bar)?;
            Ok(p.display().to_string())
        }
        Output::Frames(d) => {
            let n = write_sequence(d, frames, bar)?;
            Ok(format!(
                "{} ({n} frames, frame-00000.png .. frame-{:05}.png)",
                d.display(),
                n.saturating_sub(1)
            ))
        }
    }
}
