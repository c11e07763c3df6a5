//! Animated GIF: one palette for the whole animation.

use std::path::Path;

use anyhow::{bail, Result};

use crate::io::write_atomic;
use crate::scene::frames::Frames;

/// One palette for the whole animation, from pixels of frames spread over
/// it, so colours do not flicker between frames; a 32 x 32 x 32 lookup
/// table maps pixels to it.
struct Palette {
    rgb: Vec<u8>,
    lut: Vec<u8>,
}

impl Palette {
    /// From up to 9 frames spread evenly over the animation.
    fn new(frames: &Frames) -> Palette {
        let n = frames.len();
        let picks: Vec<usize> = if n <= 9 {
            (0..n).collect()
        } else {
            (0..9).map(|i| i * (n - 1) / 8).collect()
        };
        let mut sample = Vec::new();
        for img in frames.render_set(&picks) {
            for px in img.rgba.chunks_exact(4).step_by(3) {
                sample.extend_from_slice(&[px[0], px[1], px[2], 255]);
            }
        }
        let nq = color_quant::NeuQuant::new(10, 256, &sample);
        let rgb = nq.color_map_rgb();
        let mut lut = vec![0u8; 32 * 32 * 32];
        for (i, slot) in lut.iter_mut().enumerate() {
            let (r, g, b) = ((i >> 10) & 31, (i >> 5) & 31, i & 31);
            let c = |x: usize| (x * 8 + 4) as u8;
            *slot = nq.index_of(&[c(r), c(g), c(b), 255]) as u8;
        }
        Palette { rgb, lut }
    }

    fn index(&self, px: &[u8]) -> u8 {
        let i =
            ((px[0] as usize >> 3) << 10) | ((px[1] as usize >> 3) << 5) | (px[2] as usize >> 3);
        self.lut[i]
    }
}

/// GIF delays are in hundredths of a second.
pub fn gif_delay(fps: u32) -> u16 {
    ((100.0 / fps as f64).round() as u16).max(1)
}

pub fn write_gif(
    path: &Path,
    frames: &mut Frames,
    fps: u32,
    bar: &indicatif::ProgressBar,
) -> Result<()> {
    if frames.is_empty() {
        bail!("no frames to write");
    }
    let size = frames.options.width;
    let palette = Palette::new(frames);
    write_atomic(path, |file| {
        let mut enc = gif::Encoder::new(file, size as u16, size as u16, &palette.rgb)?;
        enc.set_repeat(gif::Repeat::Infinite)?;
        let delay = gif_delay(fps);
        let mut indices = vec![0u8; size as usize * size as usize];
        for k in 0..frames.len() {
            let img = frames.render(k);
            for (d, px) in indices.iter_mut().zip(img.rgba.chunks_exact(4)) {
                *d = palette.index(px);
            }
            let frame = gif::Frame {
                width: size as u16,
                height: size as u16,
                delay,
                buffer: std::borrow::Cow::Borrowed(&indices),
                ..gif::Frame::default()
            };
            enc.write_frame(&frame)?;
            bar.inc(1);
        }
        // Writes the trailer, which dropping the encoder would do without
        // reporting an error.
        enc.into_inner()?;
        Ok(())
    })
}
