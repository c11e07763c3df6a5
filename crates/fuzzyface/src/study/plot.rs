//! The report's matrices as a heat map: one cell per (recognised,
//! intended) pair, shaded from white (0%) to dark blue (100%), with the
//! percentage written in it; laid out once as shapes, then written as SVG
//! text or drawn as a PNG on [`render::Canvas`] in its bitmap font.

use std::fmt::Write as _;

use super::report::{percent, Report};

impl Report {
    /// The matrices as a heat map, SVG text.
    pub fn svg(&self) -> String {
        let layout = self.layout();
        let mut s = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#,
            w = layout.width,
            h = layout.height
        );
        s.push_str(r#"<rect width="100%" height="100%" fill="white"/>"#);
        for shape in &layout.shapes {
            match shape {
                Shape::Cell { x, y, w, h, shade } => {
                    let [r, g, b] = heat(*shade);
                    let _ = write!(
                        s,
                        r#"<rect x="{x}" y="{y}" width="{w}" height="{h}" fill="rgb({r},{g},{b})" stroke="white"/>"#
                    );
                }
                Shape::Text {
                    x,
                    y,
                    text,
                    anchor,
                    light,
                } => {
                    let anchor = match anchor {
                        render::Anchor::Start => "start",
                        render::Anchor::Middle => "middle",
                        render::Anchor::End => "end",
                    };
                    let fill = if *light { "white" } else { "black" };
                    let _ = write!(
                        s,
                        r#"<text x="{x}" y="{y}" text-anchor="{anchor}" fill="{fill}">{}</text>"#,
                        crate::io::xml::escape(text)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// The matrices as a heat map, drawn in the bitmap font.
    pub fn png(&self) -> anyhow::Result<Vec<u8>> {
        let layout = self.layout();
        let mut c = render::Canvas::new(layout.width, layout.height, [255, 255, 255]);
        for shape in &layout.shapes {
            match shape {
                Shape::Cell { x, y, w, h, shade } => {
                    let (x, y, w, h) = (
                        *x as f32 + 1.0,
                        *y as f32 + 1.0,
                        *w as f32 - 2.0,
                        *h as f32 - 2.0,
                    );
                    c.fill(
                        &[(x, y), (x + w, y), (x + w, y + h), (x, y + h)],
                        heat(*shade),
                        1.0,
                    );
                }
                Shape::Text {
                    x,
                    y,
                    text,
                    anchor,
                    light,
                } => {
                    let rgb = if *light { [255, 255, 255] } else { [0, 0, 0] };
                    c.text(*x as f32, *y as f32, *anchor, 1, text, rgb);
                }
            }
        }
        Ok(c.into_image().encode_png()?)
    }

    fn layout(&self) -> Layout {
        const CELL_W: u32 = 78;
        const CELL_H: u32 = 26;
        const LABEL_W: u32 = 150;
        let mut shapes = Vec::new();
        let mut y = 10;
        let mut width = 0;
        shapes.push(Shape::Text {
            x: 10,
            y: y + 14,
            text: format!("{}: {} participants", self.title, self.participants),
            anchor: render::Anchor::Start,
            light: false,
        });
        y += 30;
        for m in &self.matrices {
            shapes.push(Shape::Text {
                x: LABEL_W,
                y: y + 12,
                text: "intended (across), recognised as (down), % of answers".into(),
                anchor: render::Anchor::Start,
                light: false,
            });
            y += 22;
            for (c, col) in m.columns.iter().enumerate() {
                shapes.push(Shape::Text {
                    x: LABEL_W + c as u32 * CELL_W + CELL_W / 2,
                    y: y + 12,
                    text: col.clone(),
                    anchor: render::Anchor::Middle,
                    light: false,
                });
            }
            y += 20;
            for (r, option) in m.options.iter().enumerate() {
                shapes.push(Shape::Text {
                    x: LABEL_W - 8,
                    y: y + 17,
                    text: option.clone(),
                    anchor: render::Anchor::End,
                    light: false,
                });
                for c in 0..m.columns.len() {
                    let n = m.totals[c];
                    let share = if n == 0 {
                        0.0
                    } else {
                        m.counts[r][c] as f64 / n as f64
                    };
                    let x = LABEL_W + c as u32 * CELL_W;
                    shapes.push(Shape::Cell {
                        x,
                        y,
                        w: CELL_W,
                        h: CELL_H,
                        shade: share,
                    });
                    shapes.push(Shape::Text {
                        x: x + CELL_W / 2,
                        y: y + 17,
                        text: percent(m.counts[r][c], n),
                        anchor: render::Anchor::Middle,
                        light: share > 0.55,
                    });
                }
                y += CELL_H;
            }
            width = width.max(LABEL_W + m.columns.len() as u32 * CELL_W + 20);
            y += 24;
        }
        Layout {
            width: width.max(420),
            height: y,
            shapes,
        }
    }
}

enum Shape {
    Cell {
        x: u32,
        y: u32,
        w: u32,
        h: u32,
        shade: f64,
    },
    Text {
        x: u32,
        y: u32,
        text: String,
        anchor: render::Anchor,
        light: bool,
    },
}

struct Layout {
    width: u32,
    height: u32,
    shapes: Vec<Shape>,
}

/// White to dark blue.
fn heat(share: f64) -> [u8; 3] {
    let t = share.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    [mix(247.0, 8.0), mix(251.0, 48.0), mix(255.0, 107.0)]
}
