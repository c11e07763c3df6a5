//! Membership functions.
//!
//! The formulas follow the usual definitions (and fuzzylite's, so that an
//! exported engine evaluates the same in both): a term is 0 outside its
//! support, linear on its slopes and `height` on its top.

use std::fmt;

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
    /// `exp(-(x - mean)^2 / (2 sd^2))`: not piecewise linear, so an exact
    /// centroid falls back to sampling (see [`crate::Defuzzifier`]).
    Gaussian { mean: f64, sd: f64 },
    /// Linear interpolation between `(x, y)` points sorted by `x`, constant
    /// beyond the first and last point.
    Discrete { points: Vec<(f64, f64)> },
}

/// A named membership function with a height (scale) in `(0, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub name: String,
    pub shape: Shape,
    pub height: f64,
}

impl Term {
    pub fn new(name: impl Into<String>, shape: Shape) -> Self {
        Term {
            name: name.into(),
            shape,
            height: 1.0,
        }
    }

    pub fn triangle(name: impl Into<String>, a: f64, b: f64, c: f64) -> Self {
        Term::new(name, Shape::Triangle { a, b, c })
    }

    pub fn trapezoid(name: impl Into<String>, a: f64, b: f64, c: f64, d: f64) -> Self {
        Term::new(name, Shape::Trapezoid { a, b, c, d })
    }

    pub fn rectangle(name: impl Into<String>, start: f64, end: f64) -> Self {
        Term::new(name, Shape::Rectangle { start, end })
    }

    pub fn ramp(name: impl Into<String>, start: f64, end: f64) -> Self {
        Term::new(name, Shape::Ramp { start, end })
    }

    pub fn gaussian(name: impl Into<String>, mean: f64, sd: f64) -> Self {
        Term::new(name, Shape::Gaussian { mean, sd })
    }

    pub fn with_height(mut self, height: f64) -> Self {
        self.height = height;
        self
    }

    /// The membership degree of `x`.
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        self.height * self.shape.membership(x)
    }

    /// Checks the parameters; the message says what would be valid.
    pub fn validate(&self) -> Result<(), String> {
        if !is_identifier(&self.name) {
            return Err(format!(
                "term name `{}` is not an identifier (letters, digits, `_`, not starting with a digit)",
                self.name
            ));
        }
        if !(self.height.is_finite() && self.height > 0.0 && self.height <= 1.0) {
            return Err(format!(
                "term `{}`: height {} must be in (0, 1]",
                self.name, self.height
            ));
        }
        let nan = |v: &[f64]| v.iter().any(|x| x.is_nan());
        let ordered = |v: &[f64]| v.windows(2).all(|w| w[0] <= w[1]);
        let problem = match &self.shape {
            Shape::Triangle { a, b, c } => {
                let v = [*a, *b, *c];
                if nan(&v) || !ordered(&v) || a == c {
                    Some("triangle needs a <= b <= c with a < c")
                } else {
                    None
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                let v = [*a, *b, *c, *d];
                if nan(&v) || !ordered(&v) || a == d {
                    Some("trapezoid needs a <= b <= c <= d with a < d")
                } else {
                    None
                }
            }
            Shape::Rectangle { start, end } => {
                if !(start.is_finite() && end.is_finite() && start < end) {
                    Some("rectangle needs finite start < end")
                } else {
                    None
                }
            }
            Shape::Ramp { start, end } => {
                if !(start.is_finite() && end.is_finite() && start != end) {
                    Some("ramp needs finite start != end")
                } else {
                    None
                }
            }
            Shape::Gaussian { mean, sd } => {
                if !(mean.is_finite() && sd.is_finite() && *sd > 0.0) {
                    Some("gaussian needs a finite mean and sd > 0")
                } else {
                    None
                }
            }
            Shape::Discrete { points } => {
                let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
                if points.is_empty()
                    || points
                        .iter()
                        .any(|p| !p.0.is_finite() || !(0.0..=1.0).contains(&p.1))
                    || !ordered(&xs)
                {
                    Some("discrete needs at least one point, finite x in increasing order, y in [0, 1]")
                } else {
                    None
                }
            }
        };
        match problem {
            Some(p) => Err(format!("term `{}`: {p}", self.name)),
            None => Ok(()),
        }
    }

    /// The knots of the membership function as a polyline clipped to
    /// `[lo, hi]`, or `None` when the shape is not piecewise linear.
    ///
    /// The polyline starts at `lo`, ends at `hi` and is linear between
    /// knots; a jump is two knots with the same `x` (left value first).
    pub fn polyline(&self, lo: f64, hi: f64) -> Option<Vec<(f64, f64)>> {
        let h = self.height;
        let knots: Vec<(f64, f64)> = match &self.shape {
            Shape::Triangle { a, b, c } => vec![(*a, 0.0), (*b, h), (*c, 0.0)],
            Shape::Trapezoid { a, b, c, d } => vec![(*a, 0.0), (*b, h), (*c, h), (*d, 0.0)],
            Shape::Rectangle { start, end } => {
                vec![(*start, 0.0), (*start, h), (*end, h), (*end, 0.0)]
            }
            Shape::Ramp { start, end } if start < end => vec![(*start, 0.0), (*end, h)],
            Shape::Ramp { start, end } => vec![(*end, h), (*start, 0.0)],
            Shape::Gaussian { .. } => return None,
            Shape::Discrete { points } => points.iter().map(|&(x, y)| (x, h * y)).collect(),
        };
        // Infinite knots (shoulders) stand for a constant extension.
        let knots: Vec<(f64, f64)> = knots.into_iter().filter(|k| k.0.is_finite()).collect();
        let mut out = Vec::with_capacity(knots.len() + 2);
        out.push((lo, polyline_value(&knots, lo, Side::Right)));
        out.extend(knots.iter().copied().filter(|k| k.0 > lo && k.0 < hi));
        out.push((hi, polyline_value(&knots, hi, Side::Left)));
        Some(out)
    }

    /// Whether this term is piecewise linear (and so has an exact centroid).
    pub fn is_piecewise_linear(&self) -> bool {
        !matches!(self.shape, Shape::Gaussian { .. })
    }
}

#[derive(Clone, Copy)]
enum Side {
    Left,
    Right,
}

/// The value of a polyline (constant beyond its ends) at `x`, taking the
/// limit from the given side where the polyline jumps.
fn polyline_value(knots: &[(f64, f64)], x: f64, side: Side) -> f64 {
    let (Some(first), Some(last)) = (knots.first(), knots.last()) else {
        return 0.0;
    };
    if x < first.0 {
        return first.1;
    }
    if x > last.0 {
        return last.1;
    }
    // Knots at exactly x: the first is the left limit, the last the right.
    let lo = knots.partition_point(|k| k.0 < x);
    let hi = knots.partition_point(|k| k.0 <= x);
    if hi > lo {
        return match side {
            Side::Left => knots[lo].1,
            Side::Right => knots[hi - 1].1,
        };
    }
    let (x0, y0) = knots[lo - 1];
    let (x1, y1) = knots[lo];
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

impl Shape {
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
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
            Shape::Rectangle { start, end } => {
                if start <= x && x <= end {
                    1.0
                } else {
                    0.0
                }
            }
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
            Shape::Gaussian { mean, sd } => (-(x - mean) * (x - mean) / (2.0 * sd * sd)).exp(),
            Shape::Discrete { ref points } => discrete(points, x),
        }
    }
}

fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let first = points[0];
    let last = points[points.len() - 1];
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

/// Whether `s` is a valid variable or term name: `[A-Za-z_][A-Za-z0-9_]*`.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl fmt::Display for Shape {
    /// The FLL form: `Triangle a b c`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Shape::Triangle { a, b, c } => write!(f, "Triangle {a:?} {b:?} {c:?}"),
            Shape::Trapezoid { a, b, c, d } => write!(f, "Trapezoid {a:?} {b:?} {c:?} {d:?}"),
            Shape::Rectangle { start, end } => write!(f, "Rectangle {start:?} {end:?}"),
            Shape::Ramp { start, end } => write!(f, "Ramp {start:?} {end:?}"),
            Shape::Gaussian { mean, sd } => write!(f, "Gaussian {mean:?} {sd:?}"),
            Shape::Discrete { points } => {
                write!(f, "Discrete")?;
                for (x, y) in points {
                    write!(f, " {x:?} {y:?}")?;
                }
                Ok(())
            }
        }
    }
}
