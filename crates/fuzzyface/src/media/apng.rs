//! Animated PNG (APNG).

use std::path::Path;

use anyhow::Result;

use crate::io::write_atomic;
use crate::scene::frames::Frames;

pub fn write_apng(
    path: &Path,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<()> {
    let size = frames.options.width;
    write_atomic(path, |file| {
        let mut enc = png::Encoder::new(file, size, size);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_animated(frames.len() as u32, 0)?;
        enc.set_frame_delay(1, fps as u16)?;
        let mut w = enc.write_header()?;
        for k in 0..frames.len() {
            w.write_image_data(&frames.render(k).rgba)?;
            bar.inc(1);
        }
        w.finish()?;
        Ok(())
    })
}
