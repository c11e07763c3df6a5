//! Faces as images: the paper's figures ([`figures`]), contact sheets
//! ([`sheet`]), PNG files, and a timeline's frames as an animated GIF, an
//! APNG or a PNG sequence ([`write()`]).

pub mod apng;
pub mod emotions;
pub mod figures;
pub mod gif;
pub mod sheet;
pub mod styles;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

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
    save_png_cleaning(image, path, true)
}

/// [`save_png`], looking for stale temporaries of `path` only when
/// `clean` (a sequence of frames looks once, not per frame).
fn save_png_cleaning(image: &render::Image, path: &Path, clean: bool) -> Result<()> {
    let bytes = image
        .encode_png()
        .with_context(|| format!("cannot encode {}", path.display()))?;
    crate::io::atomic::write_atomic_with(path, clean, |w| Ok(std::io::Write::write_all(w, &bytes)?))
}

pub fn write_sequence(
    dir: &Path,
    frames: &mut Frames,
    bar: &indicatif::ProgressBar,
) -> Result<usize> {
    crate::io::atomic::out_dir(dir)?;
    // A longer run before left frames past this one's end, and an
    // interrupted one its temporaries: both go, so the directory holds
    // this run's frames alone.
    let frame_index = |f: &str| -> Option<usize> {
        let digits = f.strip_prefix("frame-")?.strip_suffix(".png")?;
        (digits.len() >= 5 && digits.bytes().all(|b| b.is_ascii_digit()))
            .then(|| digits.parse().ok())
            .flatten()
    };
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            if entry
                .file_name()
                .to_str()
                .and_then(frame_index)
                .is_some_and(|k| k >= frames.len())
            {
                std::fs::remove_file(entry.path()).with_context(|| {
                    format!("cannot remove the earlier frame {}", entry.path().display())
                })?;
            }
        }
    }
    crate::io::atomic::remove_stale_temporaries(dir, |f| {
        f.strip_prefix('.')
            .and_then(|f| f.split_once(".png."))
            .is_some_and(|(frame, _)| {
                let name = format!("{frame}.png");
                frame_index(&name).is_some() && crate::io::atomic::is_temporary_of(f, &name)
            })
    });
    for k in 0..frames.len() {
        let path = dir.join(format!("frame-{k:05}.png"));
        save_png_cleaning(&frames.render(k), &path, false)?;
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
