//! Membership functions.
//!
//! The formulas follow the usual definitions (and fuzzylite's, so that an
//! exported engine evaluates the same in both): a term is 0 outside its
//! support, linear on its slopes and `height` on its top.

mod shape;

pub use shape::Shape;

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

    /// The membership degree of `x` (for `Linear` and `Function`, as if
    /// the engine had no variables: see [`Term::membership_in`]).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        self.height * self.shape.membership(x)
    }

    /// The membership degree of `x` given the engine's input values and
    /// all its variable values (inputs, then outputs), which `Linear` and
    /// `Function` terms read.
    #[inline]
    pub fn membership_in(&self, x: f64, inputs: &[f64], values: &[f64]) -> f64 {
        self.height * self.shape.membership_in(x, inputs, values)
    }

    /// Checks the parameters; the message says what would be valid.
    pub fn validate(&self) -> Result<(), String> {
        if !is_identifier(&self.name) {
            return Err(format!(
                "term name `{}` is not an identifier (letters, digits, `_`, not starting with a digit)",
                self.name
            ));
        }
        if self.shape.has_height() {
            if !(self.height.is_finite() && self.height > 0.0 && self.height <= 1.0) {
                return Err(format!(
                    "term `{}`: height {} must be in (0, 1]",
                    self.name, self.height
                ));
            }
        } else if self.height != 1.0 {
            return Err(format!(
                "term `{}`: a {} term takes no height",
                self.name,
                self.shape.kind()
            ));
        }
        match self.shape_problem() {
            Some(p) => Err(format!("term `{}`: {p}", self.name)),
            None => Ok(()),
        }
    }

    fn shape_problem(&self) -> Option<&'static str> {
        let nan = |v: &[f64]| v.iter().any(|x| x.is_nan());
        let ordered = |v: &[f64]| v.windows(2).all(|w| w[0] <= w[1]);
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let p = self.shape.parameters();
        let bad = |cond: bool, msg: &'static str| cond.then_some(msg);
        match &self.shape {
            Shape::Triangle { a, c, .. } => bad(
                nan(&p) || !ordered(&p) || a == c,
                "triangle needs a <= b <= c with a < c",
            ),
            Shape::Trapezoid { a, d, .. } => bad(
                nan(&p) || !ordered(&p) || a == d,
                "trapezoid needs a <= b <= c <= d with a < d",
            ),
            Shape::Rectangle { start, end } => bad(
                !(finite(&p) && start < end),
                "rectangle needs finite start < end",
            ),
            Shape::Ramp { start, end } => bad(
                !(finite(&p) && start != end),
                "ramp needs finite start != end",
            ),
            Shape::Gaussian { sd, .. } => bad(
                !(finite(&p) && *sd > 0.0),
                "gaussian needs a finite mean and sd > 0",
            ),
            Shape::Discrete { points } => {
                let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
                bad(
                    points.is_empty()
                        || points
                            .iter()
                            .any(|p| !p.0.is_finite() || !(0.0..=1.0).contains(&p.1))
                        || !ordered(&xs),
                    "discrete needs at least one point, finite x in increasing order, y in [0, 1]",
                )
            }
            Shape::Arc { start, end } | Shape::SemiEllipse { start, end } => {
                bad(!(finite(&p) && start != end), "needs finite start != end")
            }
            Shape::SShape { start, end } | Shape::ZShape { start, end } => {
                bad(!(finite(&p) && start < end), "needs finite start < end")
            }
            Shape::Bell { width, .. } => bad(
                !finite(&p) || *width == 0.0,
                "bell needs finite parameters and width != 0",
            ),
            Shape::Binary { start, direction } => bad(
                !start.is_finite() || direction.is_nan() || start == direction,
                "binary needs a finite start and a direction (a number or ±inf) other than start",
            ),
            Shape::Concave { inflection, end } => bad(
                !finite(&p) || inflection == end,
                "concave needs finite inflection != end",
            ),
            Shape::Constant { .. } | Shape::Linear { .. } => {
                bad(nan(&p), "parameters must be numbers, not nan")
            }
            Shape::Cosine { width, .. } | Shape::Spike { width, .. } => bad(
                !finite(&p) || *width <= 0.0,
                "needs a finite center and width > 0",
            ),
            Shape::GaussianProduct { sd_a, sd_b, .. } => bad(
                !finite(&p) || *sd_a <= 0.0 || *sd_b <= 0.0,
                "gaussian product needs finite means and both sd > 0",
            ),
            Shape::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => bad(
                !finite(&p) || bottom_left >= top_left || top_right >= bottom_right,
                "pi shape needs finite bottom_left < top_left and top_right < bottom_right",
            ),
            Shape::Sigmoid { .. }
            | Shape::SigmoidDifference { .. }
            | Shape::SigmoidProduct { .. } => bad(!finite(&p), "parameters must be finite"),
            Shape::Function(_) => None,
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
            Shape::Binary { start, direction } if direction > start => {
                vec![(*start, 0.0), (*start, h)]
            }
            Shape::Binary { start, .. } => vec![(*start, h), (*start, 0.0)],
            Shape::Constant { value } => vec![(lo, *value), (hi, *value)],
            Shape::Discrete { points } => points.iter().map(|&(x, y)| (x, h * y)).collect(),
            _ => return None,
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
        matches!(
            self.shape,
            Shape::Triangle { .. }
                | Shape::Trapezoid { .. }
                | Shape::Rectangle { .. }
                | Shape::Ramp { .. }
                | Shape::Binary { .. }
                | Shape::Constant { .. }
                | Shape::Discrete { .. }
        )
    }
}

/// Which one-sided limit a polyline takes where it jumps.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Side {
    Left,
    Right,
}

/// The value of a polyline (constant beyond its ends) at `x`, taking the
/// limit from the given side where the polyline jumps.
pub(crate) fn polyline_value(knots: &[(f64, f64)], x: f64, side: Side) -> f64 {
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

/// Whether `s` is a valid variable or term name: `[A-Za-z_][A-Za-z0-9_]*`.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
