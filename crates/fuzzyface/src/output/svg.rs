//! Plots of fuzzy sets as SVG, written by hand: one panel per variable,
//! each term a polyline over the variable's range, with optional markers
//! (an input value, a centroid) and filled areas (activated and
//! aggregated sets).

use std::fmt::Write as _;

use fuzzy::Term;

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

const W: f64 = 640.0;
const H: f64 = 170.0;
const LEFT: f64 = 44.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 34.0;
const BOTTOM: f64 = 30.0;
const COLOURS: [&str; 6] = [
    "#4b7bc0", "#c0574b", "#5aa06b", "#b07a2a", "#7a55b0", "#3a9aa8",
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The panels stacked into one SVG document.
pub fn plot(panels: &[Panel]) -> String {
    let height = H * panels.len().max(1) as f64;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" viewBox="0 0 {W} {height}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{height}" fill="white"/>"#);
    for (k, p) in panels.iter().enumerate() {
        panel(&mut s, p, k as f64 * H);
    }
    s.push_str("</svg>\n");
    s
}

fn panel(s: &mut String, p: &Panel, y0: f64) {
    let span = (p.max - p.min).max(f64::MIN_POSITIVE);
    let x = |v: f64| LEFT + (v - p.min) / span * (W - LEFT - RIGHT);
    let y = |m: f64| y0 + TOP + (1.0 - m.clamp(0.0, 1.0)) * (H - TOP - BOTTOM);
    let points = |poly: &[(f64, f64)]| {
        poly.iter()
            .map(|&(a, b)| format!("{:.2},{:.2}", x(a), y(b)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(
        s,
        r#"<text x="{LEFT}" y="{:.1}" font-weight="bold">{}</text>"#,
        y0 + 15.0,
        esc(&p.title)
    );
    // Axes, with ticks at the ends and the middle of the range.
    let _ = writeln!(
        s,
        r##"<polyline points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="none" stroke="#888"/>"##,
        x(p.min),
        y(1.0),
        x(p.min),
        y(0.0),
        x(p.max),
        y(0.0)
    );
    for v in [p.min, (p.min + p.max) / 2.0, p.max] {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#555">{}</text>"##,
            x(v),
            y(0.0) + 14.0,
            fmt_num(v)
        );
    }
    for m in [0.0, 1.0] {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end" fill="#555">{m}</text>"##,
            x(p.min) - 4.0,
            y(m) + 4.0
        );
    }
    for (k, (label, poly)) in p.fills.iter().enumerate() {
        if poly.is_empty() {
            continue;
        }
        let mut closed = vec![(poly[0].0, 0.0)];
        closed.extend_from_slice(poly);
        closed.push((poly[poly.len() - 1].0, 0.0));
        let opacity = if k == p.fills.len() - 1 { 0.35 } else { 0.18 };
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="#c0574b" fill-opacity="{opacity}" stroke="#c0574b" stroke-width="{}"><title>{}</title></polygon>"##,
            points(&closed),
            if k == p.fills.len() - 1 { 1.5 } else { 0.5 },
            esc(label)
        );
    }
    for (k, t) in p.terms.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let curve: Vec<(f64, f64)> = (0..=SAMPLES)
            .map(|i| p.min + span * i as f64 / SAMPLES as f64)
            .map(|v| (v, t.membership(v)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.4"/>"#,
            points(&curve)
        );
        // The name above the term's peak.
        if let Some(&(px, py)) = curve.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="{colour}">{}</text>"#,
                x(px),
                y(py) - 4.0,
                esc(&t.name)
            );
        }
    }
    for (label, v) in &p.markers {
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" x2="{0:.1}" y1="{1:.1}" y2="{2:.1}" stroke="#222" stroke-dasharray="4 3"/><text x="{3:.1}" y="{4:.1}" fill="#222">{5}</text>"##,
            x(*v),
            y(1.0),
            y(0.0),
            x(*v) + 4.0,
            y(0.92),
            esc(label)
        );
    }
}

fn fmt_num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    format!("{r}")
}
