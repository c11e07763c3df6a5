//! Contact sheets: faces side by side with their captions, as the
//! paper's figures.

use render::{draw_text, text_width, Image};

/// A contact sheet: the images in rows of up to `columns`, labels under
/// them and a caption above.
pub fn sheet(images: &[(Image, String)], caption: &str, columns: usize) -> Image {
    let pad = 16u32;
    let scale = 2u32;
    let cell = images.first().map(|(i, _)| i.width).unwrap_or(256);
    let label_h = 7 * scale + 14;
    let caption_h = 7 * scale + 20;
    let cols = images.len().clamp(1, columns.max(1)) as u32;
    let rows = (images.len() as u32).div_ceil(cols).max(1);
    let row_h = cell + label_h + pad;
    let w = pad + cols * (cell + pad);
    let w = w.max(text_width(caption, scale) + 2 * pad);
    let h = caption_h + rows * row_h;
    let mut out = Image::filled(w, h, [255, 255, 255]);
    draw_text(&mut out, pad, 12, scale, caption, [30, 30, 30]);
    for (k, (img, label)) in images.iter().enumerate() {
        let (col, row) = (k as u32 % cols, k as u32 / cols);
        let x = pad + col * (cell + pad);
        let y = caption_h + row * row_h;
        out.draw(img, x as i64, y as i64);
        let tw = text_width(label, scale);
        let lx = x + cell.saturating_sub(tw) / 2;
        draw_text(&mut out, lx, y + cell + 8, scale, label, [40, 40, 40]);
    }
    out
}
