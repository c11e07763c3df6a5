//! Animated PNG (APNG).

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::{Context, Result};

use super::cannot_write;
use crate::animate::Frames;

pub fn write_apng(
    path: &Path,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<()> {
    let size = frames.options.width;
    let file = File::create(path).with_context(cannot_write(path))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), size, size);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_animated(frames.len() as u32, 0)?;
    enc.set_frame_delay(1, fps as u16)?;
    let mut w = enc.write_header().with_context(cannot_write(path))?;
    for k in 0..frames.len() {
        w.write_image_data(&frames.render(k).rgba)
            .with_context(cannot_write(path))?;
        bar.inc(1);
    }
    w.finish().with_context(cannot_write(path))?;
    Ok(())
}
