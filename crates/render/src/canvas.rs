//! A 2D canvas for plots: anti-aliased polygons and strokes, and the
//! bitmap font's labels, blended over an opaque image.
//!
//! Polygons are filled by the even-odd rule with exact horizontal
//! coverage on [`SUBROWS`] sub-scanlines per pixel row (the scanline
//! method with a coverage accumulation buffer; see Foley et al., *Computer
//! Graphics*, section 3.6). A stroke is one quad per segment.

use crate::font::{draw_text, text_width, GLYPH_HEIGHT};
use crate::image::Image;

/// Sub-scanlines per pixel row.
pub const SUBROWS: usize = 4;

/// Where a label's anchor point is along its width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// An opaque RGBA image drawn on in pixel coordinates (origin top-left).
#[derive(Debug, Clone)]
pub struct Canvas {
    image: Image,
    /// Per-pixel coverage of the polygon being filled, one row at a time.
    coverage: Vec<f32>,
}

impl Canvas {
    /// A canvas of `width` x `height` pixels of `background`.
    pub fn new(width: u32, height: u32, background: [u8; 3]) -> Canvas {
        Canvas {
            image: Image::filled(width, height, background),
            coverage: vec![0.0; width as usize + 2],
        }
    }

    pub fn into_image(self) -> Image {
        self.image
    }

    /// Fills the polygon `points` (closed implicitly; even-odd) with `rgb`
    /// at `opacity`, anti-aliased. Non-finite points are skipped.
    pub fn fill(&mut self, points: &[(f32, f32)], rgb: [u8; 3], opacity: f32) {
        let pts: Vec<(f32, f32)> = points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if pts.len() < 3 || opacity <= 0.0 {
            return;
        }
        let (w, h) = (self.image.width as usize, self.image.height as usize);
        let top = pts.iter().map(|p| p.1).fold(f32::INFINITY, f32::min);
        let bottom = pts.iter().map(|p| p.1).fold(f32::NEG_INFINITY, f32::max);
        let y0 = top.floor().max(0.0) as usize;
        let y1 = (bottom.ceil().max(0.0) as usize).min(h);
        let mut crossings = Vec::new();
        for y in y0..y1 {
            self.coverage.iter_mut().for_each(|c| *c = 0.0);
            let (mut lo, mut hi) = (w, 0);
            for sub in 0..SUBROWS {
                let sy = y as f32 + (sub as f32 + 0.5) / SUBROWS as f32;
                crossings.clear();
                for k in 0..pts.len() {
                    let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
                    if (a.1 <= sy) != (b.1 <= sy) {
                        crossings.push(a.0 + (sy - a.1) / (b.1 - a.1) * (b.0 - a.0));
                    }
                }
                crossings.sort_by(f32::total_cmp);
                for span in crossings.chunks_exact(2) {
                    let (l, r) = (span[0].clamp(0.0, w as f32), span[1].clamp(0.0, w as f32));
                    if r <= l {
                        continue;
                    }
                    let (li, ri) = (l.floor() as usize, (r.ceil() as usize).min(w));
                    lo = lo.min(li);
                    hi = hi.max(ri);
                    for x in li..ri {
                        let cover = (r.min(x as f32 + 1.0) - l.max(x as f32)).max(0.0);
                        self.coverage[x] += cover / SUBROWS as f32;
                    }
                }
            }
            for x in lo..hi {
                let a = (self.coverage[x] * opacity).min(1.0);
                if a > 0.0 {
                    self.blend(x, y, rgb, a);
                }
            }
        }
    }

    /// Strokes the polyline `points` `width` pixels wide; with `dash =
    /// Some((on, off))`, dashed.
    pub fn stroke(
        &mut self,
        points: &[(f32, f32)],
        width: f32,
        rgb: [u8; 3],
        dash: Option<(f32, f32)>,
    ) {
        let half = width / 2.0;
        let mut phase = 0.0f32;
        for seg in points.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            // Zero length or NaN: nothing to draw.
            if len.is_nan() || len <= 0.0 {
                continue;
            }
            let pieces: Vec<(f32, f32)> = match dash {
                None => vec![(0.0, len)],
                Some((on, off)) => {
                    let period = (on + off).max(1e-3);
                    let mut v = Vec::new();
                    let mut t = -(phase % period);
                    while t < len {
                        let (s, e) = (t.max(0.0), (t + on).min(len));
                        if e > s {
                            v.push((s, e));
                        }
                        t += period;
                    }
                    phase += len;
                    v
                }
            };
            let (ux, uy) = ((b.0 - a.0) / len, (b.1 - a.1) / len);
            let (nx, ny) = (-uy * half, ux * half);
            for (s, e) in pieces {
                // Extended by half the width so consecutive segments join.
                let s = if dash.is_none() {
                    s - half.min(len) * 0.5
                } else {
                    s
                };
                let e = if dash.is_none() {
                    e + half.min(len) * 0.5
                } else {
                    e
                };
                let p = (a.0 + ux * s, a.1 + uy * s);
                let q = (a.0 + ux * e, a.1 + uy * e);
                self.fill(
                    &[
                        (p.0 + nx, p.1 + ny),
                        (q.0 + nx, q.1 + ny),
                        (q.0 - nx, q.1 - ny),
                        (p.0 - nx, p.1 - ny),
                    ],
                    rgb,
                    1.0,
                );
            }
        }
    }

    /// A label in the bitmap font at `scale`, its baseline at `y` and its
    /// `anchor` at `x`; clipped to the canvas.
    pub fn text(&mut self, x: f32, y: f32, anchor: Anchor, scale: u32, text: &str, rgb: [u8; 3]) {
        let w = text_width(text, scale) as f32;
        let left = match anchor {
            Anchor::Start => x,
            Anchor::Middle => x - w / 2.0,
            Anchor::End => x - w,
        };
        let top = y - (GLYPH_HEIGHT * scale) as f32;
        // Whole glyphs only: drop the characters that would leave the canvas.
        let advance = text_width("aa", scale) as f32 - text_width("a", scale) as f32;
        let (mut left, mut chars) = (left.round(), text.chars().collect::<Vec<_>>());
        while left < 0.0 && !chars.is_empty() {
            chars.remove(0);
            left += advance;
        }
        let s: String = chars.into_iter().collect();
        let width = self.image.width as f32;
        let mut s = s;
        while !s.is_empty() && left + text_width(&s, scale) as f32 > width {
            s.pop();
        }
        if top < 0.0 || top + (GLYPH_HEIGHT * scale) as f32 > self.image.height as f32 {
            return;
        }
        draw_text(
            &mut self.image,
            left as u32,
            top.round() as u32,
            scale,
            &s,
            rgb,
        );
    }

    fn blend(&mut self, x: usize, y: usize, rgb: [u8; 3], a: f32) {
        let o = (y * self.image.width as usize + x) * 4;
        for (d, &c) in self.image.rgba[o..o + 3].iter_mut().zip(&rgb) {
            *d = (*d as f32 + (c as f32 - *d as f32) * a).round() as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Anchor, Canvas};

    #[test]
    fn a_square_is_filled_with_exact_edges() {
        let mut c = Canvas::new(10, 10, [255, 255, 255]);
        c.fill(
            &[(2.0, 2.0), (6.5, 2.0), (6.5, 6.0), (2.0, 6.0)],
            [0, 0, 0],
            1.0,
        );
        let img = c.into_image();
        assert_eq!(img.pixel(3, 3), [0, 0, 0, 255]);
        assert_eq!(img.pixel(1, 3), [255, 255, 255, 255]);
        // Half a pixel covered at x = 6.
        assert_eq!(img.pixel(6, 3)[0], 128);
        assert_eq!(img.pixel(3, 7), [255, 255, 255, 255]);
    }

    #[test]
    fn strokes_dashes_and_labels_stay_on_the_canvas() {
        let mut c = Canvas::new(40, 20, [255, 255, 255]);
        c.stroke(
            &[(-5.0, 10.0), (50.0, 10.0)],
            2.0,
            [0, 0, 0],
            Some((4.0, 4.0)),
        );
        c.text(-10.0, 8.0, Anchor::Start, 1, "ABCDEFGHIJ", [0, 0, 0]);
        c.text(35.0, 30.0, Anchor::End, 1, "X", [0, 0, 0]);
        let img = c.into_image();
        let dark = |x: u32| img.pixel(x, 10)[0] < 128;
        // Dashes from x = -5: on to -1, off to 3, on to 7, off to 11, on.
        assert!(!dark(1) && dark(4) && !dark(8) && dark(12));
    }
}
