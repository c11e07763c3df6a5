//! The membership functions of fuzzylite 8, one variant each, with the
//! formulas written as fuzzylite writes them (so that an exported engine
//! evaluates the same there, boundaries included).

use std::fmt;

use crate::formula::Formula;

/// The shape of a membership function.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Rises linearly from `a` to a peak at `b`, falls linearly to `c`.
    Triangle { a: f64, b: f64, c: f64 },
    /// Rises from `a` to `b`, flat to `c`, falls to `d`.
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    /// 1 on `[start, end]`, 0 elsewhere.
    Rectangle { start: f64, end: f64 },
    /// 0 at `start`, 1 at `end`, linear between and constant beyond
    /// (rising when `start < end`, falling when `start > end`).
    Ramp { start: f64, end: f64 },
    /// `exp(-(x - mean)^2 / (2 sd^2))`.
    Gaussian { mean: f64, sd: f64 },
    /// Linear interpolation between `(x, y)` points sorted by `x`, constant
    /// beyond the first and last point.
    Discrete { points: Vec<(f64, f64)> },
    /// A quarter circle from 0 at `start` to 1 at `end`, 1 beyond `end`.
    Arc { start: f64, end: f64 },
    /// `1 / (1 + |(x - center) / width|^(2 slope))`.
    Bell { center: f64, width: f64, slope: f64 },
    /// 1 from `start` on towards `direction` (`±inf` or any number past
    /// `start`), 0 on the other side.
    Binary { start: f64, direction: f64 },
    /// `(end - inflection) / (2 end - inflection - x)` up to `end`, then 1
    /// (mirrored when `inflection > end`).
    Concave { inflection: f64, end: f64 },
    /// `value` everywhere (a Takagi-Sugeno output); has no height.
    Constant { value: f64 },
    /// `(1 + cos(2π (x - center) / width)) / 2` within `width/2` of the
    /// center, 0 beyond.
    Cosine { center: f64, width: f64 },
    /// A gaussian rising to 1 at `mean_a`, 1 up to `mean_b`, falling after.
    GaussianProduct {
        mean_a: f64,
        sd_a: f64,
        mean_b: f64,
        sd_b: f64,
    },
    /// `c_1 in_1 + ... + c_n in_n [+ k]` over the engine's input values (a
    /// Takagi-Sugeno output); has no height.
    Linear { coefficients: Vec<f64> },
    /// An S-shape up from `bottom_left` to `top_left` times a Z-shape down
    /// from `top_right` to `bottom_right`.
    PiShape {
        bottom_left: f64,
        top_left: f64,
        top_right: f64,
        bottom_right: f64,
    },
    /// The upper half of an ellipse over `[start, end]`, 1 at its middle.
    SemiEllipse { start: f64, end: f64 },
    /// `1 / (1 + exp(-slope (x - inflection)))`.
    Sigmoid { inflection: f64, slope: f64 },
    /// `|sigmoid(left, rising) - sigmoid(right, falling)|`.
    SigmoidDifference {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    /// `sigmoid(left, rising) · sigmoid(right, falling)`.
    SigmoidProduct {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    /// `exp(-|10 (x - center) / width|)`.
    Spike { center: f64, width: f64 },
    /// A smooth step from 0 at `start` to 1 at `end` (two parabolas).
    SShape { start: f64, end: f64 },
    /// A smooth step from 1 at `start` to 0 at `end`.
    ZShape { start: f64, end: f64 },
    /// A formula in `x` and the engine's variables; has no height.
    Function(Box<Formula>),
}

fn nan_or(x: f64, y: f64) -> f64 {
    if x.is_nan() {
        f64::NAN
    } else {
        y
    }
}

fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

fn s_shape(x: f64, s: f64, e: f64) -> f64 {
    if x <= s {
        0.0
    } else if x <= 0.5 * (s + e) {
        let t = (x - s) / (e - s);
        2.0 * t * t
    } else if x < e {
        let t = (x - e) / (e - s);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

fn z_shape(x: f64, s: f64, e: f64) -> f64 {
    if x <= s {
        1.0
    } else if x < 0.5 * (s + e) {
        let t = (x - s) / (e - s);
        1.0 - 2.0 * t * t
    } else if x < e {
        let t = (x - e) / (e - s);
        2.0 * t * t
    } else {
        0.0
    }
}

fn gaussian(x: f64, mean: f64, sd: f64) -> f64 {
    (-(x - mean) * (x - mean) / (2.0 * sd * sd)).exp()
}

impl Shape {
    /// The membership of `x`, before the height. `Linear` and `Function`
    /// need the engine's values: here they see none (see
    /// [`crate::Term::membership_in`]).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        self.membership_in(x, &[], &[])
    }

    /// The membership of `x`, with the engine's input values (for `Linear`)
    /// and all variable values, inputs then outputs (for `Function`).
    #[inline]
    pub fn membership_in(&self, x: f64, inputs: &[f64], values: &[f64]) -> f64 {
        match *self {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b
                    || (a == f64::NEG_INFINITY && x < b)
                    || (c == f64::INFINITY && x > b)
                {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if (b <= x && x <= c)
                    || (a == f64::NEG_INFINITY && x < b)
                    || (d == f64::INFINITY && x > c)
                {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else {
                    (d - x) / (d - c)
                }
            }
            Shape::Rectangle { start, end } => nan_or(x, f64::from(start <= x && x <= end)),
            Shape::Ramp { start, end } => {
                if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
            Shape::Gaussian { mean, sd } => gaussian(x, mean, sd),
            Shape::Discrete { ref points } => discrete(points, x),
            Shape::Arc { start, end } => {
                let r = end - start;
                let c = start + r;
                let (left, right) = (start > end, start < end);
                let y = if (left && c <= x && x <= start) || (right && start <= x && x <= c) {
                    (r * r - (x - c) * (x - c)).sqrt() / r.abs()
                } else {
                    f64::from((left && x < end) || (right && x > end))
                };
                nan_or(x, y)
            }
            Shape::Bell {
                center,
                width,
                slope,
            } => nan_or(
                x,
                1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope)),
            ),
            Shape::Binary { start, direction } => {
                let on = (direction > start && x >= start) || (direction < start && x <= start);
                nan_or(x, f64::from(on))
            }
            Shape::Concave {
                inflection: i,
                end: e,
            } => {
                let y = if i <= e && x < e {
                    (e - i) / (2.0 * e - i - x)
                } else if i >= e && x > e {
                    (i - e) / (i - 2.0 * e + x)
                } else {
                    1.0
                };
                nan_or(x, y)
            }
            Shape::Constant { value } => value,
            Shape::Cosine { center, width } => {
                let within = x >= center - 0.5 * width && x <= center + 0.5 * width;
                let y = if x.is_finite() && within {
                    0.5 * (1.0 + (2.0 / width * std::f64::consts::PI * (x - center)).cos())
                } else {
                    0.0
                };
                nan_or(x, y)
            }
            Shape::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                let a = if x < mean_a {
                    gaussian(x, mean_a, sd_a)
                } else {
                    1.0
                };
                let b = if x > mean_b {
                    gaussian(x, mean_b, sd_b)
                } else {
                    1.0
                };
                nan_or(x, a * b)
            }
            Shape::Linear { ref coefficients } => {
                let n = inputs.len().min(coefficients.len());
                let mut y = 0.0;
                for (c, v) in coefficients[..n].iter().zip(inputs) {
                    y += c * v;
                }
                y + if coefficients.len() > inputs.len() {
                    coefficients[coefficients.len() - 1]
                } else {
                    0.0
                }
            }
            Shape::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => nan_or(
                x,
                s_shape(x, bottom_left, top_left) * z_shape(x, top_right, bottom_right),
            ),
            Shape::SemiEllipse { start, end } => {
                let (s, e) = (start.min(end), start.max(end));
                let r = (e - s) / 2.0;
                let c = s + r;
                let y = if x >= s && x <= e {
                    (r * r - (x - c) * (x - c)).sqrt() / r
                } else {
                    0.0
                };
                nan_or(x, y)
            }
            Shape::Sigmoid { inflection, slope } => sigmoid(x, inflection, slope),
            Shape::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => nan_or(
                x,
                (sigmoid(x, left, rising) - sigmoid(x, right, falling)).abs(),
            ),
            Shape::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => nan_or(x, sigmoid(x, left, rising) * sigmoid(x, right, falling)),
            Shape::Spike { center, width } => {
                nan_or(x, (-(10.0 / width * (x - center)).abs()).exp())
            }
            Shape::SShape { start, end } => nan_or(x, s_shape(x, start, end)),
            Shape::ZShape { start, end } => nan_or(x, z_shape(x, start, end)),
            Shape::Function(ref f) => f.eval(x, values),
        }
    }

    /// Whether the shape is monotonic and so has an inverse for Tsukamoto's
    /// method ([`Shape::tsukamoto`]).
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            Shape::Arc { .. }
                | Shape::Concave { .. }
                | Shape::Ramp { .. }
                | Shape::Sigmoid { .. }
                | Shape::SShape { .. }
                | Shape::ZShape { .. }
        )
    }

    /// The `x` at which a monotonic shape of height `h` reaches `y`
    /// (NaN for other shapes).
    pub fn tsukamoto(&self, y: f64, h: f64) -> f64 {
        match *self {
            Shape::Arc { start: s, end: e } => {
                let r = e - s;
                let c = s + r;
                let sign = if s < e { -1.0 } else { 1.0 };
                let t = y * r / h;
                c + sign * (r * r - t * t).sqrt()
            }
            Shape::Concave {
                inflection: i,
                end: e,
            } => h * (i - e) / y + 2.0 * e - i,
            Shape::Ramp { start: s, end: e } => s + (e - s) * y / h,
            Shape::Sigmoid { inflection, slope } => inflection + (h / y - 1.0).ln() / -slope,
            Shape::SShape { start: s, end: e } => {
                if y <= h / 2.0 {
                    s + (e - s) * (y / (2.0 * h)).sqrt()
                } else {
                    e - (e - s) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            Shape::ZShape { start: s, end: e } => {
                if y <= h / 2.0 {
                    e - (e - s) * (y / (2.0 * h)).sqrt()
                } else {
                    s + (e - s) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            _ => f64::NAN,
        }
    }

    /// Whether the membership reads the engine's variables, not `x` alone
    /// (`Linear`, and a `Function` that names a variable).
    pub fn reads_variables(&self) -> bool {
        match self {
            Shape::Linear { .. } => true,
            Shape::Function(f) => f.reads_variables(),
            _ => false,
        }
    }

    /// Whether the shape takes a height (all but Constant, Linear and
    /// Function, whose values are not degrees).
    pub fn has_height(&self) -> bool {
        !matches!(
            self,
            Shape::Constant { .. } | Shape::Linear { .. } | Shape::Function(_)
        )
    }

    /// The fuzzylite class name.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "Triangle",
            Shape::Trapezoid { .. } => "Trapezoid",
            Shape::Rectangle { .. } => "Rectangle",
            Shape::Ramp { .. } => "Ramp",
            Shape::Gaussian { .. } => "Gaussian",
            Shape::Discrete { .. } => "Discrete",
            Shape::Arc { .. } => "Arc",
            Shape::Bell { .. } => "Bell",
            Shape::Binary { .. } => "Binary",
            Shape::Concave { .. } => "Concave",
            Shape::Constant { .. } => "Constant",
            Shape::Cosine { .. } => "Cosine",
            Shape::GaussianProduct { .. } => "GaussianProduct",
            Shape::Linear { .. } => "Linear",
            Shape::PiShape { .. } => "PiShape",
            Shape::SemiEllipse { .. } => "SemiEllipse",
            Shape::Sigmoid { .. } => "Sigmoid",
            Shape::SigmoidDifference { .. } => "SigmoidDifference",
            Shape::SigmoidProduct { .. } => "SigmoidProduct",
            Shape::Spike { .. } => "Spike",
            Shape::SShape { .. } => "SShape",
            Shape::ZShape { .. } => "ZShape",
            Shape::Function(_) => "Function",
        }
    }

    /// The numeric parameters, in FLL order (none for `Function`).
    pub fn parameters(&self) -> Vec<f64> {
        match self {
            Shape::Triangle { a, b, c } => vec![*a, *b, *c],
            Shape::Trapezoid { a, b, c, d } => vec![*a, *b, *c, *d],
            Shape::Rectangle { start, end }
            | Shape::Ramp { start, end }
            | Shape::Arc { start, end }
            | Shape::SemiEllipse { start, end }
            | Shape::SShape { start, end }
            | Shape::ZShape { start, end } => vec![*start, *end],
            Shape::Gaussian { mean, sd } => vec![*mean, *sd],
            Shape::Discrete { points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            Shape::Bell {
                center,
                width,
                slope,
            } => vec![*center, *width, *slope],
            Shape::Binary { start, direction } => vec![*start, *direction],
            Shape::Concave { inflection, end } => vec![*inflection, *end],
            Shape::Constant { value } => vec![*value],
            Shape::Cosine { center, width } | Shape::Spike { center, width } => {
                vec![*center, *width]
            }
            Shape::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => vec![*mean_a, *sd_a, *mean_b, *sd_b],
            Shape::Linear { coefficients } => coefficients.clone(),
            Shape::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => vec![*bottom_left, *top_left, *top_right, *bottom_right],
            Shape::Sigmoid { inflection, slope } => vec![*inflection, *slope],
            Shape::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | Shape::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => vec![*left, *rising, *falling, *right],
            Shape::Function(_) => Vec::new(),
        }
    }
}

pub(crate) fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let first = points[0];
    let last = points[points.len() - 1];
    if x.is_nan() {
        return f64::NAN;
    }
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let i = points.partition_point(|p| p.0 <= x);
    let (x0, y0) = points[i - 1];
    let (x1, y1) = points[i];
    if x1 == x0 {
        y1
    } else {
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }
}

impl fmt::Display for Shape {
    /// The FLL form: `Triangle a b c`, `Function formula`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.kind())?;
        if let Shape::Function(formula) = self {
            return write!(f, " {formula}");
        }
        for p in self.parameters() {
            write!(f, " {}", crate::text::number(p))?;
        }
        Ok(())
    }
}
