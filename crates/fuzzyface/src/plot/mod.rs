//! Plots of fuzzy sets, drawn by hand: one panel per variable, each term
//! a polyline over the variable's range, with optional markers (an input
//! value, a centroid) and filled areas (activated and aggregated sets).
//! The panels are laid out once as shapes, then written as SVG text or
//! drawn as a PNG on [`render::Canvas`] (at twice the size, in its bitmap
//! font).

pub mod explain;
pub mod sets;

use std::fmt::Write as _;

use fuzzy::Term;
use render::{Anchor, Canvas, Image};

/// Samples per term curve (enough for triangles' corners at any zoom the
/// plot allows; piecewise-linear sets are also drawn through their knots).
const SAMPLES: usize = 400;

/// One panel: a variable's terms over `[min, max]`.
pub struct Panel {
    pub title: String,
    pub min: f64,
    pub max: f64,
    pub terms: Vec<Term>,
    /// Filled sets drawn under the terms: `(label, polyline)`.
    pub fills: Vec<(String, Vec<(f64, f64)>)>,
    /// Vertical markers: `(label, x)`.
    pub markers: Vec<(String, f64)>,
}

pub use crate::params::PlotFormat as Format;

impl Format {
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }

    /// The panels in this format's bytes.
    pub fn encode(self, panels: &[Panel]) -> anyhow::Result<Vec<u8>> {
        Ok(match self {
            Format::Svg => svg(panels).into_bytes(),
            Format::Png => png(panels).encode_png()?,
        })
    }
}

const W: f64 = 640.0;
const H: f64 = 170.0;
const LEFT: f64 = 44.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 34.0;
const BOTTOM: f64 = 30.0;
const COLOURS: [[u8; 3]; 6] = [
    [0x4b, 0x7b, 0xc0],
    [0xc0, 0x57, 0x4b],
    [0x5a, 0xa0, 0x6b],
    [0xb0, 0x7a, 0x2a],
    [0x7a, 0x55, 0xb0],
    [0x3a, 0x9a, 0xa8],
];
const AXIS: [u8; 3] = [0x88, 0x88, 0x88];
const LABEL: [u8; 3] = [0x55, 0x55, 0x55];
const INK: [u8; 3] = [0x22, 0x22, 0x22];
const FILL: [u8; 3] = [0xc0, 0x57, 0x4b];

/// What a plot is made of, in SVG user units (pixels of a 640-wide plot).
enum Shape {
    Text {
        at: (f64, f64),
        anchor: Anchor,
        rgb: [u8; 3],
        bold: bool,
        text: String,
    },
    Line {
        points: Vec<(f64, f64)>,
        rgb: [u8; 3],
        width: f64,
        dashed: bool,
    },
    Area {
        points: Vec<(f64, f64)>,
        opacity: f64,
        stroke: f64,
        title: String,
    },
}

fn layout(panels: &[Panel]) -> Vec<Shape> {
    let mut shapes = Vec::new();
    for (k, p) in panels.iter().enumerate() {
        panel(&mut shapes, p, k as f64 * H);
    }
    shapes
}

fn height(panels: &[Panel]) -> f64 {
    H * panels.len().max(1) as f64
}

fn panel(out: &mut Vec<Shape>, p: &Panel, y0: f64) {
    let span = (p.max - p.min).max(f64::MIN_POSITIVE);
    let x = |v: f64| LEFT + (v - p.min) / span * (W - LEFT - RIGHT);
    let y = |m: f64| y0 + TOP + (1.0 - m.clamp(0.0, 1.0)) * (H - TOP - BOTTOM);
    let text = |at, anchor, rgb, text: String| Shape::Text {
        at,
        anchor,
        rgb,
        bold: false,
        text,
    };
    out.push(Shape::Text {
        at: (LEFT, y0 + 15.0),
        anchor: Anchor::Start,
        rgb: INK,
        bold: true,
        text: p.title.clone(),
    });
    // Axes, with ticks at the ends and the middle of the range.
    out.push(Shape::Line {
        points: vec![(x(p.min), y(1.0)), (x(p.min), y(0.0)), (x(p.max), y(0.0))],
        rgb: AXIS,
        width: 1.0,
        dashed: false,
    });
    for v in [p.min, (p.min + p.max) / 2.0, p.max] {
        out.push(text(
            (x(v), y(0.0) + 14.0),
            Anchor::Middle,
            LABEL,
            fmt_num(v),
        ));
    }
    for m in [0.0, 1.0] {
        out.push(text(
            (x(p.min) - 4.0, y(m) + 4.0),
            Anchor::End,
            LABEL,
            format!("{m}"),
        ));
    }
    for (k, (label, poly)) in p.fills.iter().enumerate() {
        if poly.is_empty() {
            continue;
        }
        let last = k == p.fills.len() - 1;
        let mut closed = vec![(poly[0].0, 0.0)];
        closed.extend_from_slice(poly);
        closed.push((poly[poly.len() - 1].0, 0.0));
        out.push(Shape::Area {
            points: closed.iter().map(|&(a, b)| (x(a), y(b))).collect(),
            opacity: if last { 0.35 } else { 0.18 },
            stroke: if last { 1.5 } else { 0.5 },
            title: label.clone(),
        });
    }
    for (k, t) in p.terms.iter().enumerate() {
        let rgb = COLOURS[k % COLOURS.len()];
        let curve: Vec<(f64, f64)> = (0..=SAMPLES)
            .map(|i| p.min + span * i as f64 / SAMPLES as f64)
            .map(|v| (v, t.membership(v)))
            .collect();
        // The name above the term's peak.
        if let Some(&(px, py)) = curve.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
            out.push(text(
                (x(px), y(py) - 4.0),
                Anchor::Middle,
                rgb,
                t.name.clone(),
            ));
        }
        out.push(Shape::Line {
            points: curve.iter().map(|&(a, b)| (x(a), y(b))).collect(),
            rgb,
            width: 1.4,
            dashed: false,
        });
    }
    for (label, v) in &p.markers {
        out.push(Shape::Line {
            points: vec![(x(*v), y(1.0)), (x(*v), y(0.0))],
            rgb: INK,
            width: 1.0,
            dashed: true,
        });
        out.push(text(
            (x(*v) + 4.0, y(0.92)),
            Anchor::Start,
            INK,
            label.clone(),
        ));
    }
}

fn hex(rgb: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", rgb[0], rgb[1], rgb[2])
}

fn points(poly: &[(f64, f64)]) -> String {
    poly.iter()
        .map(|&(a, b)| format!("{a:.2},{b:.2}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The panels stacked into one SVG document.
pub fn svg(panels: &[Panel]) -> String {
    let height = height(panels);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" viewBox="0 0 {W} {height}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{height}" fill="white"/>"#);
    for shape in layout(panels) {
        let _ = match shape {
            Shape::Text {
                at,
                anchor,
                rgb,
                bold,
                text,
            } => {
                let anchor = match anchor {
                    Anchor::Start => "",
                    Anchor::Middle => r#" text-anchor="middle""#,
                    Anchor::End => r#" text-anchor="end""#,
                };
                let weight = if bold { r#" font-weight="bold""# } else { "" };
                writeln!(
                    s,
                    r#"<text x="{:.1}" y="{:.1}"{anchor}{weight} fill="{}">{}</text>"#,
                    at.0,
                    at.1,
                    hex(rgb),
                    crate::io::xml::escape(&text)
                )
            }
            Shape::Line {
                points: p,
                rgb,
                width,
                dashed,
            } => {
                let dash = if dashed {
                    r#" stroke-dasharray="4 3""#
                } else {
                    ""
                };
                writeln!(
                    s,
                    r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width}"{dash}/>"#,
                    points(&p),
                    hex(rgb)
                )
            }
            Shape::Area {
                points: p,
                opacity,
                stroke,
                title,
            } => writeln!(
                s,
                r#"<polygon points="{}" fill="{c}" fill-opacity="{opacity}" stroke="{c}" stroke-width="{stroke}"><title>{}</title></polygon>"#,
                points(&p),
                crate::io::xml::escape(&title),
                c = hex(FILL)
            ),
        };
    }
    s.push_str("</svg>\n");
    s
}

/// Pixels per SVG unit in the PNG.
const PNG_SCALE: f64 = 2.0;

/// The panels as an image, twice the SVG's size.
pub fn png(panels: &[Panel]) -> Image {
    let k = PNG_SCALE;
    let mut c = Canvas::new((W * k) as u32, (height(panels) * k) as u32, [255, 255, 255]);
    let px = |p: &[(f64, f64)]| -> Vec<(f32, f32)> {
        p.iter()
            .map(|&(a, b)| ((a * k) as f32, (b * k) as f32))
            .collect()
    };
    for shape in layout(panels) {
        match shape {
            Shape::Text {
                at,
                anchor,
                rgb,
                bold,
                text,
            } => {
                // The bitmap font has capitals only; bold draws it twice.
                let (x, y) = ((at.0 * k) as f32, (at.1 * k) as f32);
                c.text(x, y, anchor, 2, &text, rgb);
                if bold {
                    c.text(x + 1.0, y, anchor, 2, &text, rgb);
                }
            }
            Shape::Line {
                points: p,
                rgb,
                width,
                dashed,
            } => {
                let dash = dashed.then_some((4.0 * k as f32, 3.0 * k as f32));
                c.stroke(&px(&p), (width * k) as f32, rgb, dash);
            }
            Shape::Area {
                points: p,
                opacity,
                stroke,
                ..
            } => {
                let mut p = px(&p);
                c.fill(&p, FILL, opacity as f32);
                p.push(p[0]);
                c.stroke(&p, (stroke * k) as f32, FILL, None);
            }
        }
    }
    c.into_image()
}

fn fmt_num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    format!("{r}")
}
