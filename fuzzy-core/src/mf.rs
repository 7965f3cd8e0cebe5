//! Type-1 membership functions: every shape of MATLAB's Fuzzy Logic Toolbox and of
//! fuzzylite, as one enum evaluated with `match`.
//!
//! CONTRACT (written by the lead; the MF engineer fills in formulas, validation and tests
//! without changing these signatures).

use crate::error::{BuildError, Result};
use crate::math;
use alloc::vec::Vec;

/// The shape of a type-1 membership function, with its parameters.
///
/// Parameter names follow the field's usage; MATLAB's and fuzzylite's names are given.
/// Formulas are for height 1 (an [`Mf`] multiplies by its height). Every shape gives NaN
/// for a NaN input and a grade in `[0, 1]` otherwise; ±inf inputs give the limit.
/// Parameters are checked by [`Mf::new`]: finite unless an infinite value is documented,
/// in the stated order, widths and sigmas `> 0`, and positions less than `f64::MAX` apart
/// (so that no difference in a formula overflows).
///
/// Sources: MATLAB Fuzzy Logic Toolbox reference pages (smf, zmf, pimf, sigmf, dsigmf,
/// psigmf, linsmf read for this code; trimf, trapmf, gaussmf, gauss2mf, gbellmf are the
/// textbook formulas the toolbox documents) and the pyfuzzylite 8 term sources
/// (`fuzzylite/term.py`), with fuzzylite 6 (C++) for `tsukamoto`.
///
/// See also [`Mf`] and its constructors ([`Mf::triangle`], [`Mf::gaussian`], ...).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Shape {
    /// `trimf [a b c]`, fuzzylite `Triangle`: 0 at a, 1 at b, 0 at c.
    ///
    /// (x - a) / (b - a) on `[a, b)`, 1 at b, (c - x) / (c - b) on `(b, c]`, 0 outside
    /// `[a, c]`. Needs `a <= b <= c`, b finite. Edge cases: `a == b` is a left shoulder
    /// (1 at x = a, falling to c), `b == c` a right shoulder, `a == b == c` a spike (1 only
    /// at a). `a = -inf` (or `c = +inf`) is an infinite shoulder: 1 for all x < b (x > b).
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// `trapmf [a b c d]`, fuzzylite `Trapezoid`.
    ///
    /// (x - a) / (b - a) on `[a, b)`, 1 on `[b, c]`, (d - x) / (d - c) on `(c, d]`, 0
    /// outside `[a, d]`. Needs `a <= b <= c <= d`, b and c finite. `a == b` (or `c == d`)
    /// is a vertical edge, 1 at x = a (x = d); `a = -inf` / `d = +inf` are infinite
    /// shoulders, 1 for all x < b / x > c.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// `gaussmf [sigma c]`, fuzzylite `Gaussian`: exp(-(x - mean)^2 / (2 sigma^2)).
    /// Needs `sigma > 0`. Never exactly 0 in theory (support is the whole line).
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation.
        sigma: f64,
    },
    /// `gauss2mf [s1 c1 s2 c2]`, fuzzylite `GaussianProduct`: f1(x) f2(x) with
    /// f1 = exp(-(x - mean1)^2 / (2 sigma1^2)) for x < mean1 and 1 otherwise,
    /// f2 = exp(-(x - mean2)^2 / (2 sigma2^2)) for x > mean2 and 1 otherwise.
    ///
    /// 1 on `[mean1, mean2]` when `mean1 <= mean2`; with `mean1 > mean2` (allowed, as in
    /// MATLAB) the maximum is below 1. Needs both sigmas `> 0`.
    Gaussian2 {
        /// Left centre.
        mean1: f64,
        /// Left sigma.
        sigma1: f64,
        /// Right centre.
        mean2: f64,
        /// Right sigma.
        sigma2: f64,
    },
    /// `gbellmf [a b c]`, fuzzylite `Bell`: 1 / (1 + |(x - center) / width|^(2 slope)).
    /// Needs `width > 0` and `slope > 0` (importers take |a| for MATLAB's negative widths).
    Bell {
        /// Centre (MATLAB c).
        center: f64,
        /// Width (MATLAB a).
        width: f64,
        /// Slope (MATLAB b).
        slope: f64,
    },
    /// `sigmf [a c]`, fuzzylite `Sigmoid`: 1 / (1 + exp(-slope (x - inflection))).
    /// Increasing for `slope > 0`, decreasing for `slope < 0`; `slope == 0` (a constant
    /// 1/2) is rejected.
    Sigmoid {
        /// Inflection point (MATLAB c).
        inflection: f64,
        /// Slope (MATLAB a).
        slope: f64,
    },
    /// `dsigmf [a1 c1 a2 c2]`, fuzzylite `SigmoidDifference`: |sig1(x) - sig2(x)| with
    /// sig_k(x) = 1 / (1 + exp(-slope_k (x - inflection_k))).
    ///
    /// MATLAB's dsigmf has no absolute value; for its recommended parameters (same signs,
    /// c1 < c2) the difference is non-negative and both agree. Slopes must be nonzero.
    DiffSigmoid {
        /// First slope.
        slope1: f64,
        /// First inflection.
        inflection1: f64,
        /// Second slope.
        slope2: f64,
        /// Second inflection.
        inflection2: f64,
    },
    /// `psigmf [a1 c1 a2 c2]`, fuzzylite `SigmoidProduct`: sig1(x) sig2(x) (see
    /// [`Shape::DiffSigmoid`]). Slopes must be nonzero.
    ProdSigmoid {
        /// First slope.
        slope1: f64,
        /// First inflection.
        inflection1: f64,
        /// Second slope.
        slope2: f64,
        /// Second inflection.
        inflection2: f64,
    },
    /// `smf [a b]`, fuzzylite `SShape`: spline-based S curve from 0 at `start` to 1 at `end`.
    ///
    /// With t = (x - start) / (end - start): 0 for x <= start, 2 t^2 up to the midpoint,
    /// 1 - 2 (1 - t)^2 up to end, 1 from end. Needs `start <= end`; `start == end` is a
    /// crisp step, 1 for x >= start (as MATLAB documents for `linsmf` with a == b; fuzzylite
    /// gives 0 at x = start there).
    SShape {
        /// Where it leaves 0.
        start: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// `zmf [a b]`, fuzzylite `ZShape`: mirror of `SShape`, 1 at `start` to 0 at `end`.
    ///
    /// 1 for x <= start, 1 - 2 t^2 up to the midpoint, 2 (1 - t)^2 up to end, 0 from end.
    /// Needs `start <= end`; `start == end` is a crisp step, 1 for x <= start.
    ZShape {
        /// Where it leaves 1.
        start: f64,
        /// Where it reaches 0.
        end: f64,
    },
    /// `pimf [a b c d]`, fuzzylite `PiShape`: smf(x; a, b) zmf(x; c, d), i.e. S from a
    /// to b, 1 from b to c, Z from c to d. Needs `a <= b <= c <= d` (equal pairs are steps
    /// as in [`Shape::SShape`]).
    PiShape {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// fuzzylite `Ramp`, MATLAB `linsmf`/`linzmf`: linear from 0 at `start` to 1 at `end`
    /// (decreasing when `end < start`), constant beyond.
    ///
    /// `start == end` is MATLAB's crisp `linsmf` with a == b: 0 for x < start, 1 from
    /// start. (fuzzylite returns NaN there; a crisp step down is `Binary` with a negative
    /// direction or `ZShape` with start == end.)
    Ramp {
        /// Where it is 0.
        start: f64,
        /// Where it is 1.
        end: f64,
    },
    /// fuzzylite `Rectangle`: 1 on `[start, end]`, 0 elsewhere. Needs `start <= end`
    /// (fuzzylite swaps reversed ends; importers should too).
    Rectangle {
        /// Left edge.
        start: f64,
        /// Right edge.
        end: f64,
    },
    /// fuzzylite `Cosine`: 0.5 (1 + cos(2 pi (x - center) / width)) on
    /// `[center - width/2, center + width/2]`, 0 outside. Needs `width > 0`.
    Cosine {
        /// Centre.
        center: f64,
        /// Full width of the support.
        width: f64,
    },
    /// fuzzylite `Concave`: (end - inflection) / (2 end - inflection - x) for x < end when
    /// inflection <= end (increasing), (inflection - end) / (inflection - 2 end + x) for
    /// x > end when inflection > end (decreasing), 1 otherwise.
    ///
    /// The grade is 1/2 at x = inflection and 1 at and beyond end; it approaches 0 only
    /// at infinity. `inflection == end` is a crisp step up at end.
    Concave {
        /// Where it is 0.5.
        inflection: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// fuzzylite `Spike`: exp(-|10 (x - center) / width|). Needs `width > 0`.
    Spike {
        /// Centre.
        center: f64,
        /// Width.
        width: f64,
    },
    /// fuzzylite `Binary`: 1 for x >= start when direction > 0 (x <= start when < 0),
    /// 0 otherwise. `direction` may be ±inf but not 0 or NaN.
    ///
    /// fuzzylite compares `direction` with `start` (right when direction > start); for its
    /// usual ±inf directions that is the same as the sign. Importers pass
    /// `direction - start`.
    Binary {
        /// Threshold.
        start: f64,
        /// Sign gives the direction.
        direction: f64,
    },
    /// A constant grade (fuzzylite `Constant` used as an input term; MATLAB `constant`).
    /// Needs `value` in `[0, 1]`. NaN in still gives NaN out.
    Constant {
        /// The grade.
        value: f64,
    },
    /// fuzzylite `Discrete`: linear interpolation between points sorted by x, constant
    /// beyond the ends (numpy's `interp`). Needs at least one point, finite x strictly
    /// ascending, y in `[0, 1]`.
    Discrete {
        /// `(x, y)` pairs, x strictly ascending, y in [0, 1].
        points: Vec<(f64, f64)>,
    },
}

/// A type-1 membership function: a [`Shape`] scaled to a height in `[0, 1]` (height 0, the
/// empty set, is allowed: it arises from scaled lower functions).
///
/// Height is kept outside the shape because it applies alike to every shape (fuzzylite's
/// term heights, the IT2 toolbox's `[a b c h]`, MATLAB's `LowerScale`).
///
/// Build one with [`Mf::new`] or a shorthand ([`Mf::triangle`], [`Mf::gaussian`], ...),
/// all validated. See also [`Shape`] for the formulas and [`crate::IntervalMf`] for
/// interval type-2 sets built from these.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Mf {
    shape: Shape,
    height: f64,
}

impl Mf {
    /// A membership function of height 1, validated.
    ///
    /// # Errors
    /// [`BuildError::InvalidParameter`] when a parameter is not finite or out of order.
    pub fn new(shape: Shape) -> Result<Self> {
        validate(&shape)?;
        Ok(Mf { shape, height: 1.0 })
    }

    /// The same function scaled to `height` in `[0, 1]`.
    ///
    /// # Errors
    /// [`BuildError::InvalidParameter`] when `height` is outside `[0, 1]` or not finite.
    pub fn with_height(self, height: f64) -> Result<Self> {
        if !(0.0..=1.0).contains(&height) {
            return Err(BuildError::InvalidParameter {
                what: "height",
                detail: alloc::format!("height {height} outside [0, 1]"),
            });
        }
        Ok(Mf { height, ..self })
    }

    /// Checks the shape's parameters and the height again, as [`Mf::new`] and
    /// [`Mf::with_height`] do: for functions that were deserialized rather than built.
    ///
    /// # Errors
    /// As [`Mf::new`] and [`Mf::with_height`].
    pub fn validate(&self) -> Result<()> {
        Mf::new(self.shape.clone())?.with_height(self.height)?;
        Ok(())
    }

    /// Shorthand for `Mf::new(Shape::Triangle { a, b, c })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn triangle(a: f64, b: f64, c: f64) -> Result<Self> {
        Mf::new(Shape::Triangle { a, b, c })
    }

    /// The shape.
    #[must_use]
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The height (the maximum grade).
    #[must_use]
    pub fn height(&self) -> f64 {
        self.height
    }

    /// The membership grade of `x`, in `[0, height]`. NaN in gives NaN out.
    ///
    /// See [`Shape`] for each formula.
    #[inline]
    #[must_use]
    pub fn eval(&self, x: f64) -> f64 {
        self.height * eval_shape(&self.shape, x)
    }

    /// The grade of the shape alone, as if the height were 1 (what MATLAB's lower-MF lag is
    /// measured against).
    #[inline]
    #[must_use]
    pub(crate) fn eval_unit(&self, x: f64) -> f64 {
        eval_shape(&self.shape, x)
    }

    /// The closed interval outside which the grade is exactly 0 (ends may be infinite).
    /// Used for sparse rule activation.
    ///
    /// Exact, not numerical: `[a, c]` for a triangle, `[a, d]` for trapezoids and pi
    /// shapes, `[start, +inf)` for increasing edges (s-shape, ramp, binary), the whole line
    /// for Gaussians, bells, sigmoids, spikes and non-degenerate concaves (their grades only
    /// approach 0), `[center - width/2, center + width/2]` for a cosine; a discrete shape
    /// reaches from the last zero point before its first positive point to the first zero
    /// point after its last one. The grade at an end may be 0 (a triangle's feet).
    ///
    /// A function that is 0 everywhere (height 0, constant 0, discrete with all y = 0) has
    /// the empty support `(+inf, -inf)`: `lo <= x && x <= hi` holds for no x.
    ///
    /// See also [`Mf::vertices`], [`Mf::peak`].
    #[must_use]
    pub fn support(&self) -> (f64, f64) {
        if self.height == 0.0 {
            return EMPTY_SUPPORT;
        }
        shape_support(&self.shape)
    }

    /// Shorthand for `Mf::new(Shape::Trapezoid { a, b, c, d })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn trapezoid(a: f64, b: f64, c: f64, d: f64) -> Result<Self> {
        Mf::new(Shape::Trapezoid { a, b, c, d })
    }

    /// Shorthand for `Mf::new(Shape::Gaussian { mean, sigma })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn gaussian(mean: f64, sigma: f64) -> Result<Self> {
        Mf::new(Shape::Gaussian { mean, sigma })
    }

    /// Shorthand for `Mf::new(Shape::Gaussian2 { mean1, sigma1, mean2, sigma2 })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn gaussian2(mean1: f64, sigma1: f64, mean2: f64, sigma2: f64) -> Result<Self> {
        Mf::new(Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        })
    }

    /// Shorthand for `Mf::new(Shape::Bell { center, width, slope })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn bell(center: f64, width: f64, slope: f64) -> Result<Self> {
        Mf::new(Shape::Bell {
            center,
            width,
            slope,
        })
    }

    /// Shorthand for `Mf::new(Shape::Sigmoid { inflection, slope })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn sigmoid(inflection: f64, slope: f64) -> Result<Self> {
        Mf::new(Shape::Sigmoid { inflection, slope })
    }

    /// Shorthand for `Mf::new(Shape::DiffSigmoid { .. })`, parameters in MATLAB's order
    /// `[a1 c1 a2 c2]`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn diff_sigmoid(
        slope1: f64,
        inflection1: f64,
        slope2: f64,
        inflection2: f64,
    ) -> Result<Self> {
        Mf::new(Shape::DiffSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        })
    }

    /// Shorthand for `Mf::new(Shape::ProdSigmoid { .. })`, parameters in MATLAB's order
    /// `[a1 c1 a2 c2]`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn prod_sigmoid(
        slope1: f64,
        inflection1: f64,
        slope2: f64,
        inflection2: f64,
    ) -> Result<Self> {
        Mf::new(Shape::ProdSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        })
    }

    /// Shorthand for `Mf::new(Shape::SShape { start, end })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn s_shape(start: f64, end: f64) -> Result<Self> {
        Mf::new(Shape::SShape { start, end })
    }

    /// Shorthand for `Mf::new(Shape::ZShape { start, end })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn z_shape(start: f64, end: f64) -> Result<Self> {
        Mf::new(Shape::ZShape { start, end })
    }

    /// Shorthand for `Mf::new(Shape::PiShape { a, b, c, d })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn pi_shape(a: f64, b: f64, c: f64, d: f64) -> Result<Self> {
        Mf::new(Shape::PiShape { a, b, c, d })
    }

    /// Shorthand for `Mf::new(Shape::Ramp { start, end })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn ramp(start: f64, end: f64) -> Result<Self> {
        Mf::new(Shape::Ramp { start, end })
    }

    /// Shorthand for `Mf::new(Shape::Rectangle { start, end })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn rectangle(start: f64, end: f64) -> Result<Self> {
        Mf::new(Shape::Rectangle { start, end })
    }

    /// Shorthand for `Mf::new(Shape::Cosine { center, width })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn cosine(center: f64, width: f64) -> Result<Self> {
        Mf::new(Shape::Cosine { center, width })
    }

    /// Shorthand for `Mf::new(Shape::Concave { inflection, end })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn concave(inflection: f64, end: f64) -> Result<Self> {
        Mf::new(Shape::Concave { inflection, end })
    }

    /// Shorthand for `Mf::new(Shape::Spike { center, width })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn spike(center: f64, width: f64) -> Result<Self> {
        Mf::new(Shape::Spike { center, width })
    }

    /// Shorthand for `Mf::new(Shape::Binary { start, direction })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn binary(start: f64, direction: f64) -> Result<Self> {
        Mf::new(Shape::Binary { start, direction })
    }

    /// Shorthand for `Mf::new(Shape::Constant { value })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn constant(value: f64) -> Result<Self> {
        Mf::new(Shape::Constant { value })
    }

    /// Shorthand for `Mf::new(Shape::Discrete { points })`.
    ///
    /// # Errors
    /// As [`Mf::new`].
    pub fn discrete(points: Vec<(f64, f64)>) -> Result<Self> {
        Mf::new(Shape::Discrete { points })
    }

    /// The canonical short name of the shape: MATLAB's function name without `mf` where
    /// MATLAB has the shape (`"tri"`, `"trap"`, `"gauss"`, `"gauss2"`, `"gbell"`, `"sig"`,
    /// `"dsig"`, `"psig"`, `"s"`, `"z"`, `"pi"`), fuzzylite's name in lower case otherwise
    /// (`"ramp"`, `"rect"`, `"cosine"`, `"concave"`, `"spike"`, `"binary"`, `"constant"`,
    /// `"discrete"`).
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.shape.name()
    }

    /// True for the shapes that are monotonic by construction and so have a
    /// [`tsukamoto`](Mf::tsukamoto) inverse: `Ramp`, `Sigmoid`, `SShape`, `ZShape`, `Concave`
    /// (fuzzylite's monotonic terms).
    ///
    /// Other shapes may happen to be monotonic (a trapezoid with `d = +inf`, a `Binary`), but
    /// they are not invertible, as fuzzylite also treats them.
    #[must_use]
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self.shape,
            Shape::Ramp { .. }
                | Shape::Sigmoid { .. }
                | Shape::SShape { .. }
                | Shape::ZShape { .. }
                | Shape::Concave { .. }
        )
    }

    /// The x at which a monotonic function takes the grade `grade` (Tsukamoto inference).
    ///
    /// `grade` is first clamped to `[0, height]` and normalised by the height w = grade / height.
    /// The inverses (fuzzylite's `tsukamoto()` per term, fuzzylite 8 and pyfuzzylite 8):
    /// - `Ramp`: start + (end - start) w;
    /// - `Sigmoid`: inflection + ln(1 / w - 1) / -slope;
    /// - `SShape`: start + (end - start) sqrt(w / 2) for w <= 1/2, else
    ///   end - (end - start) sqrt((1 - w) / 2); `ZShape` mirrored;
    /// - `Concave`: (inflection - end) / w + 2 end - inflection.
    ///
    /// The inverses are returned as computed, even outside the output range and where they
    /// are infinite: a sigmoid at w = 1 gives +inf (positive slope) or -inf (negative
    /// slope), at w = 0 the opposite infinity, a concave at w = 0 an infinity (NaN when
    /// inflection = end). That is fuzzylite 8's `Sigmoid::tsukamoto(y) = i + log(h / y - 1)
    /// / -s` with no special case, and what its recorded outputs show (`tsukamoto.fld`:
    /// +-inf where a rule fires with degree exactly 1). fuzzylite 6 returned the range ends
    /// there instead; this crate did so before too. Callers skip unfired rules (w = 0).
    ///
    /// Deviations from fuzzylite 6 (C++), whose `SShape::tsukamoto` takes
    /// `end + sqrt(..)` (beyond the curve) and whose `Concave::tsukamoto` divides by
    /// `membership(activationDegree)`: both are bugs, fixed in fuzzylite 8 and pyfuzzylite;
    /// we use the exact inverses.
    ///
    /// Returns NaN for a NaN grade, a height-0 function, or a shape that is not
    /// [monotonic](Mf::is_monotonic).
    #[must_use]
    pub fn tsukamoto(&self, grade: f64) -> f64 {
        if grade.is_nan() || self.height == 0.0 {
            return f64::NAN;
        }
        let w = (grade / self.height).clamp(0.0, 1.0);
        match self.shape {
            Shape::Ramp { start, end } => start + (end - start) * w,
            Shape::Sigmoid { inflection, slope } => inflection + math::ln(1.0 / w - 1.0) / -slope,
            Shape::SShape { start, end } => {
                if w <= 0.5 {
                    start + (end - start) * math::sqrt(0.5 * w)
                } else {
                    end - (end - start) * math::sqrt(0.5 * (1.0 - w))
                }
            }
            Shape::ZShape { start, end } => {
                if w <= 0.5 {
                    end - (end - start) * math::sqrt(0.5 * w)
                } else {
                    start + (end - start) * math::sqrt(0.5 * (1.0 - w))
                }
            }
            Shape::Concave { inflection, end } => (inflection - end) / w + 2.0 * end - inflection,
            _ => f64::NAN,
        }
    }

    /// The graph of a piecewise-linear function as vertices `(x, grade)`, or `None` for
    /// curved shapes.
    ///
    /// Covers `Triangle`, `Trapezoid`, `Ramp`, `Rectangle`, `Discrete`, and the piecewise
    /// constant `Binary` and `Constant`. The function is linear between consecutive vertices
    /// and constant beyond the first and the last (so infinite feet simply drop their
    /// vertex). x is non-decreasing; two vertices with the same x mark a jump (a vertical
    /// edge, e.g. the shoulder of `tri(a, a, c)` or the edges of a rectangle), where the
    /// function takes the closed value of [`Mf::eval`]. Grades include the height.
    ///
    /// This is what closed-form centroids and the exact lower <= upper check of
    /// [`crate::IntervalMf::new`] use.
    #[must_use]
    pub fn vertices(&self) -> Option<Vec<(f64, f64)>> {
        let h = self.height;
        let mut v = Vec::new();
        match self.shape {
            Shape::Triangle { a, b, c } => {
                if a.is_finite() {
                    v.push((a, 0.0));
                }
                v.push((b, h));
                if c.is_finite() {
                    v.push((c, 0.0));
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if a.is_finite() {
                    v.push((a, 0.0));
                }
                v.push((b, h));
                v.push((c, h));
                if d.is_finite() {
                    v.push((d, 0.0));
                }
            }
            Shape::Ramp { start, end } => {
                if start <= end {
                    v.extend([(start, 0.0), (end, h)]);
                } else {
                    v.extend([(end, h), (start, 0.0)]);
                }
            }
            Shape::Rectangle { start, end } => {
                v.extend([(start, 0.0), (start, h), (end, h), (end, 0.0)]);
            }
            Shape::Binary { start, direction } => {
                if direction > 0.0 {
                    v.extend([(start, 0.0), (start, h)]);
                } else {
                    v.extend([(start, h), (start, 0.0)]);
                }
            }
            Shape::Constant { value } => v.push((0.0, h * value)),
            Shape::Discrete { ref points } => v.extend(points.iter().map(|&(x, y)| (x, h * y))),
            _ => return None,
        }
        Some(v)
    }

    /// An x where the grade is maximal, for labels in plots and for splitting a shape into
    /// its rising and falling sides.
    ///
    /// The left end of the plateau for plateau shapes (trapezoid b, rectangle start, pi b,
    /// s-shape end, z-shape start, ramp end, concave end, binary start; the left mean of a
    /// `Gaussian2` with mean1 <= mean2), the centre of symmetric ones. A `Gaussian2` with
    /// mean1 > mean2 peaks at (mean1 sigma2^2 + mean2 sigma1^2) / (sigma1^2 + sigma2^2),
    /// where the log of the product of its tails is maximal. A sigmoid never reaches its
    /// supremum: its peak is the x where the grade is 0.99. Sigmoid differences and products
    /// are maximised numerically (a grid, then golden-section search), the first point of
    /// maximal y for a discrete shape, and 0 for a constant.
    #[must_use]
    pub fn peak(&self) -> f64 {
        shape_peak(&self.shape)
    }
}

/// The support of a function that is 0 everywhere: `lo > hi`, so that `lo <= x && x <= hi`
/// holds for no x.
const EMPTY_SUPPORT: (f64, f64) = (f64::INFINITY, f64::NEG_INFINITY);

/// Evaluates a shape of height 1.
///
/// Assumes the shape passed [`validate`] (parameters in order, widths positive); NaN in
/// gives NaN out for every shape, checked once here so that no branch below has to.
#[inline]
fn eval_shape(shape: &Shape, x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    match *shape {
        Shape::Triangle { a, b, c } => {
            if x < a || x > c {
                0.0
            } else if x == b {
                // Also the value of the shoulders tri(a, a, c) and tri(a, b, b) at their
                // vertical edge, and of the spike tri(a, a, a).
                1.0
            } else if x < b {
                // a < x < b here, so b - a > 0 unless a = -inf (an infinite shoulder).
                if a == f64::NEG_INFINITY {
                    1.0
                } else {
                    (x - a) / (b - a)
                }
            } else if c == f64::INFINITY {
                1.0
            } else {
                (c - x) / (c - b)
            }
        }
        Shape::Trapezoid { a, b, c, d } => {
            if x < a || x > d {
                0.0
            } else if x < b {
                if a == f64::NEG_INFINITY {
                    1.0
                } else {
                    (x - a) / (b - a)
                }
            } else if x <= c || d == f64::INFINITY {
                // The plateau, or an infinite right shoulder.
                1.0
            } else {
                (d - x) / (d - c)
            }
        }
        Shape::Gaussian { mean, sigma } => gaussian(x, mean, sigma),
        Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => {
            // MATLAB gauss2mf: each side is 1 on the inner side of its own mean, so with
            // mean1 > mean2 the maximum is below 1 (the product of both tails).
            let left = if x < mean1 {
                gaussian(x, mean1, sigma1)
            } else {
                1.0
            };
            let right = if x > mean2 {
                gaussian(x, mean2, sigma2)
            } else {
                1.0
            };
            left * right
        }
        Shape::Bell {
            center,
            width,
            slope,
        } => bell(x, center, width, 2.0 * slope),
        Shape::Sigmoid { inflection, slope } => sigmoid(x, inflection, slope),
        Shape::DiffSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => {
            // fuzzylite takes the absolute value; MATLAB's dsigmf does not, but for the
            // parameters MATLAB recommends (same signs, c1 < c2) the difference is >= 0
            // anyway. The absolute value keeps every grade in [0, 1].
            (sigmoid(x, inflection1, slope1) - sigmoid(x, inflection2, slope2)).abs()
        }
        Shape::ProdSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => sigmoid(x, inflection1, slope1) * sigmoid(x, inflection2, slope2),
        Shape::SShape { start, end } => s_curve(x, start, end),
        Shape::ZShape { start, end } => z_curve(x, start, end),
        Shape::PiShape { a, b, c, d } => s_curve(x, a, b) * z_curve(x, c, d),
        Shape::Ramp { start, end } => ramp(x, start, end),
        Shape::Rectangle { start, end } => {
            if start <= x && x <= end {
                1.0
            } else {
                0.0
            }
        }
        Shape::Cosine { center, width } => {
            let half = 0.5 * width;
            if x < center - half || x > center + half {
                0.0
            } else {
                0.5 * (1.0 + math::cos(2.0 * core::f64::consts::PI * (x - center) / width))
            }
        }
        Shape::Concave { inflection, end } => {
            if inflection <= end {
                if x < end {
                    // 2 end - inflection - x > end - inflection >= 0 here, so the
                    // quotient lies in [0, 1).
                    (end - inflection) / (2.0 * end - inflection - x)
                } else {
                    1.0
                }
            } else if x > end {
                (inflection - end) / (inflection - 2.0 * end + x)
            } else {
                1.0
            }
        }
        Shape::Spike { center, width } => math::exp(-(10.0 * (x - center) / width).abs()),
        Shape::Binary { start, direction } => {
            let on = if direction > 0.0 {
                x >= start
            } else {
                x <= start
            };
            if on {
                1.0
            } else {
                0.0
            }
        }
        Shape::Constant { value } => value,
        Shape::Discrete { ref points } => discrete(points, x),
    }
}

/// exp(-(x - mean)^2 / (2 sigma^2)).
#[inline]
pub(crate) fn gaussian(x: f64, mean: f64, sigma: f64) -> f64 {
    let t = (x - mean) / sigma;
    math::exp(-0.5 * t * t)
}

/// 1 / (1 + |(x - center) / width|^power), the generalized bell of slope `power / 2`.
#[inline]
pub(crate) fn bell(x: f64, center: f64, width: f64, power: f64) -> f64 {
    let t = ((x - center) / width).abs();
    1.0 / (1.0 + math::powf(t, power))
}

/// 0 to 1 linearly from `start` to `end` (falling where `end < start`).
#[inline]
pub(crate) fn ramp(x: f64, start: f64, end: f64) -> f64 {
    if start < end {
        if x <= start {
            0.0
        } else if x >= end {
            1.0
        } else {
            (x - start) / (end - start)
        }
    } else if start > end {
        if x >= start {
            0.0
        } else if x <= end {
            1.0
        } else {
            (start - x) / (start - end)
        }
    } else if x >= start {
        // start == end: MATLAB's linsmf with a == b, a crisp step up.
        1.0
    } else {
        0.0
    }
}

/// 1 / (1 + exp(-slope (x - inflection))). Overflow of the exponential gives 0, as it should.
#[inline]
pub(crate) fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + math::exp(-slope * (x - inflection)))
}

/// MATLAB's smf: 0 up to `start`, 2 t^2 to the midpoint, 1 - 2 (1 - t)^2 to `end`, then 1,
/// with t = (x - start) / (end - start). `start == end` is MATLAB's crisp step, 1 at x = start.
#[inline]
pub(crate) fn s_curve(x: f64, start: f64, end: f64) -> f64 {
    if x >= end {
        1.0
    } else if x <= start {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    }
}

/// MATLAB's zmf, the mirror of [`s_curve`]: 1 up to `start`, 0 from `end`.
/// `start == end` is a crisp step down, 1 at x = start.
#[inline]
pub(crate) fn z_curve(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        1.0
    } else if x >= end {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        1.0 - 2.0 * t * t
    } else {
        let t = (x - end) / (end - start);
        2.0 * t * t
    }
}

/// Linear interpolation in points sorted by strictly ascending x, constant beyond the ends
/// (numpy's `interp`, as fuzzylite's Discrete).
#[inline]
fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    debug_assert!(!points.is_empty(), "validated: at least one point");
    let (first, last) = (points[0], points[points.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // First index whose x exceeds the input: 1 <= upper <= len - 1 by the checks above.
    let upper = points.partition_point(|&(px, _)| px <= x);
    let (x0, y0) = points[upper - 1];
    let (x1, y1) = points[upper];
    let t = (x - x0) / (x1 - x0);
    // The interpolation can leave [min(y0, y1), max(y0, y1)] by an ulp; clamp to [0, 1].
    (y0 + (y1 - y0) * t).clamp(0.0, 1.0)
}

/// The closed support of a shape of height 1 (see [`Mf::support`]).
fn shape_support(shape: &Shape) -> (f64, f64) {
    const ALL: (f64, f64) = (f64::NEG_INFINITY, f64::INFINITY);
    match *shape {
        Shape::Triangle { a, c, .. } => (a, c),
        Shape::Trapezoid { a, d, .. } | Shape::PiShape { a, d, .. } => (a, d),
        Shape::Gaussian { .. }
        | Shape::Gaussian2 { .. }
        | Shape::Bell { .. }
        | Shape::Sigmoid { .. }
        | Shape::DiffSigmoid { .. }
        | Shape::ProdSigmoid { .. }
        | Shape::Spike { .. } => ALL,
        Shape::SShape { start, .. } => (start, f64::INFINITY),
        Shape::ZShape { end, .. } => (f64::NEG_INFINITY, end),
        Shape::Ramp { start, end } => {
            if start <= end {
                (start, f64::INFINITY)
            } else {
                (f64::NEG_INFINITY, start)
            }
        }
        Shape::Rectangle { start, end } => (start, end),
        Shape::Cosine { center, width } => (center - 0.5 * width, center + 0.5 * width),
        Shape::Concave { inflection, end } => {
            if inflection == end {
                // The degenerate concave is a step up at `end`.
                (end, f64::INFINITY)
            } else {
                // Never exactly 0 on the open side: (e - i) / (2e - i - x) > 0.
                ALL
            }
        }
        Shape::Binary { start, direction } => {
            if direction > 0.0 {
                (start, f64::INFINITY)
            } else {
                (f64::NEG_INFINITY, start)
            }
        }
        Shape::Constant { value } => {
            if value == 0.0 {
                EMPTY_SUPPORT
            } else {
                ALL
            }
        }
        Shape::Discrete { ref points } => discrete_support(points),
    }
}

/// Support of a discrete shape: from the last zero before the first positive point to the
/// first zero after the last positive one, infinite where an end point is positive.
fn discrete_support(points: &[(f64, f64)]) -> (f64, f64) {
    let Some(first_pos) = points.iter().position(|&(_, y)| y > 0.0) else {
        return EMPTY_SUPPORT;
    };
    let last_pos = points
        .iter()
        .rposition(|&(_, y)| y > 0.0)
        .expect("a positive point exists");
    let lo = if first_pos == 0 {
        f64::NEG_INFINITY
    } else {
        points[first_pos - 1].0
    };
    let hi = if last_pos == points.len() - 1 {
        f64::INFINITY
    } else {
        points[last_pos + 1].0
    };
    (lo, hi)
}

/// Checks the parameters of a shape; see each [`Shape`] variant for its ranges.
fn validate(shape: &Shape) -> Result<()> {
    match *shape {
        Shape::Triangle { a, b, c } => {
            let what = "triangle";
            finite(what, "b", b)?;
            lower_foot(what, "a", a)?;
            upper_foot(what, "c", c)?;
            if !(a <= b && b <= c) {
                return invalid(
                    what,
                    alloc::format!("need a <= b <= c, got a = {a}, b = {b}, c = {c}"),
                );
            }
            span(what, &[a, b, c])?;
        }
        Shape::Trapezoid { a, b, c, d } => {
            let what = "trapezoid";
            finite(what, "b", b)?;
            finite(what, "c", c)?;
            lower_foot(what, "a", a)?;
            upper_foot(what, "d", d)?;
            if !(a <= b && b <= c && c <= d) {
                return invalid(
                    what,
                    alloc::format!("need a <= b <= c <= d, got a = {a}, b = {b}, c = {c}, d = {d}"),
                );
            }
            span(what, &[a, b, c, d])?;
        }
        Shape::Gaussian { mean, sigma } => {
            finite("gaussian", "mean", mean)?;
            positive("gaussian", "sigma", sigma)?;
        }
        Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => {
            let what = "gaussian2";
            finite(what, "mean1", mean1)?;
            positive(what, "sigma1", sigma1)?;
            finite(what, "mean2", mean2)?;
            positive(what, "sigma2", sigma2)?;
        }
        Shape::Bell {
            center,
            width,
            slope,
        } => {
            finite("bell", "center", center)?;
            positive("bell", "width", width)?;
            positive("bell", "slope", slope)?;
        }
        Shape::Sigmoid { inflection, slope } => {
            finite("sigmoid", "inflection", inflection)?;
            nonzero("sigmoid", "slope", slope)?;
        }
        Shape::DiffSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => {
            let what = "difference of sigmoids";
            nonzero(what, "slope1", slope1)?;
            finite(what, "inflection1", inflection1)?;
            nonzero(what, "slope2", slope2)?;
            finite(what, "inflection2", inflection2)?;
        }
        Shape::ProdSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => {
            let what = "product of sigmoids";
            nonzero(what, "slope1", slope1)?;
            finite(what, "inflection1", inflection1)?;
            nonzero(what, "slope2", slope2)?;
            finite(what, "inflection2", inflection2)?;
        }
        Shape::SShape { start, end } => ordered_pair("s-shape", start, end)?,
        Shape::ZShape { start, end } => ordered_pair("z-shape", start, end)?,
        Shape::PiShape { a, b, c, d } => {
            let what = "pi-shape";
            for (name, v) in [("a", a), ("b", b), ("c", c), ("d", d)] {
                finite(what, name, v)?;
            }
            if !(a <= b && b <= c && c <= d) {
                return invalid(
                    what,
                    alloc::format!("need a <= b <= c <= d, got a = {a}, b = {b}, c = {c}, d = {d}"),
                );
            }
            span(what, &[a, b, c, d])?;
        }
        Shape::Ramp { start, end } => {
            finite("ramp", "start", start)?;
            finite("ramp", "end", end)?;
            span("ramp", &[start, end])?;
        }
        Shape::Rectangle { start, end } => ordered_pair("rectangle", start, end)?,
        Shape::Cosine { center, width } => {
            finite("cosine", "center", center)?;
            positive("cosine", "width", width)?;
        }
        Shape::Concave { inflection, end } => {
            finite("concave", "inflection", inflection)?;
            finite("concave", "end", end)?;
            // The formula uses 2 end - inflection.
            span("concave", &[inflection, end, 2.0 * end - inflection])?;
        }
        Shape::Spike { center, width } => {
            finite("spike", "center", center)?;
            positive("spike", "width", width)?;
        }
        Shape::Binary { start, direction } => {
            finite("binary", "start", start)?;
            if direction.is_nan() || direction == 0.0 {
                return invalid(
                    "binary",
                    alloc::format!("direction must be positive or negative (may be infinite), got direction = {direction}"),
                );
            }
        }
        Shape::Constant { value } => {
            if !(0.0..=1.0).contains(&value) {
                return invalid(
                    "constant",
                    alloc::format!("value must be in [0, 1], got value = {value}"),
                );
            }
        }
        Shape::Discrete { ref points } => {
            let what = "discrete";
            if points.is_empty() {
                return invalid(what, "need at least one point, got none".into());
            }
            for (idx, &(x, y)) in points.iter().enumerate() {
                if !x.is_finite() {
                    return invalid(
                        what,
                        alloc::format!("x of point {idx} must be finite, got x = {x}"),
                    );
                }
                if !(0.0..=1.0).contains(&y) {
                    return invalid(
                        what,
                        alloc::format!("y of point {idx} must be in [0, 1], got y = {y}"),
                    );
                }
            }
            span(what, &[points[0].0, points[points.len() - 1].0])?;
            if let Some(idx) = points.windows(2).position(|w| w[0].0 >= w[1].0) {
                let (x0, x1) = (points[idx].0, points[idx + 1].0);
                return invalid(
                    what,
                    alloc::format!(
                        "x must be strictly ascending, got x = {x0} at point {idx} and x = {x1} at point {}",
                        idx + 1
                    ),
                );
            }
        }
    }
    Ok(())
}

fn invalid(what: &'static str, detail: alloc::string::String) -> Result<()> {
    Err(BuildError::InvalidParameter { what, detail })
}

fn finite(what: &'static str, name: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        invalid(
            what,
            alloc::format!("{name} must be finite, got {name} = {v}"),
        )
    }
}

/// A left foot may be -inf (an infinite left shoulder), never NaN or +inf.
fn lower_foot(what: &'static str, name: &str, v: f64) -> Result<()> {
    if v.is_nan() || v == f64::INFINITY {
        invalid(
            what,
            alloc::format!("{name} must be finite or -inf, got {name} = {v}"),
        )
    } else {
        Ok(())
    }
}

/// A right foot may be +inf (an infinite right shoulder), never NaN or -inf.
fn upper_foot(what: &'static str, name: &str, v: f64) -> Result<()> {
    if v.is_nan() || v == f64::NEG_INFINITY {
        invalid(
            what,
            alloc::format!("{name} must be finite or +inf, got {name} = {v}"),
        )
    } else {
        Ok(())
    }
}

fn positive(what: &'static str, name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        invalid(
            what,
            alloc::format!("{name} must be finite and > 0, got {name} = {v}"),
        )
    }
}

fn nonzero(what: &'static str, name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v != 0.0 {
        Ok(())
    } else {
        invalid(
            what,
            alloc::format!("{name} must be finite and nonzero, got {name} = {v}"),
        )
    }
}

/// The finite positions among `values` must be less than the largest float apart, so that
/// the differences the formulas divide by do not overflow to inf (which would give NaN).
fn span(what: &'static str, values: &[f64]) -> Result<()> {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    if lo > hi || (hi - lo).is_finite() {
        Ok(())
    } else {
        invalid(
            what,
            alloc::format!(
                "parameters must be less than {} apart, got {lo} and {hi}",
                f64::MAX
            ),
        )
    }
}

fn ordered_pair(what: &'static str, start: f64, end: f64) -> Result<()> {
    finite(what, "start", start)?;
    finite(what, "end", end)?;
    span(what, &[start, end])?;
    if start <= end {
        Ok(())
    } else {
        invalid(
            what,
            alloc::format!("need start <= end, got start = {start}, end = {end}"),
        )
    }
}

impl Shape {
    /// The canonical short name; see [`Mf::name`].
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "tri",
            Shape::Trapezoid { .. } => "trap",
            Shape::Gaussian { .. } => "gauss",
            Shape::Gaussian2 { .. } => "gauss2",
            Shape::Bell { .. } => "gbell",
            Shape::Sigmoid { .. } => "sig",
            Shape::DiffSigmoid { .. } => "dsig",
            Shape::ProdSigmoid { .. } => "psig",
            Shape::SShape { .. } => "s",
            Shape::ZShape { .. } => "z",
            Shape::PiShape { .. } => "pi",
            Shape::Ramp { .. } => "ramp",
            Shape::Rectangle { .. } => "rect",
            Shape::Cosine { .. } => "cosine",
            Shape::Concave { .. } => "concave",
            Shape::Spike { .. } => "spike",
            Shape::Binary { .. } => "binary",
            Shape::Constant { .. } => "constant",
            Shape::Discrete { .. } => "discrete",
        }
    }
}

/// See [`Mf::peak`].
fn shape_peak(shape: &Shape) -> f64 {
    match *shape {
        Shape::Triangle { b, .. } | Shape::Trapezoid { b, .. } | Shape::PiShape { b, .. } => b,
        Shape::Gaussian { mean, .. } => mean,
        Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => {
            if mean1 <= mean2 {
                mean1
            } else {
                let (v1, v2) = (sigma1 * sigma1, sigma2 * sigma2);
                (mean1 * v2 + mean2 * v1) / (v1 + v2)
            }
        }
        Shape::Bell { center, .. } | Shape::Cosine { center, .. } | Shape::Spike { center, .. } => {
            center
        }
        // 1 / (1 + exp(-a (x - c))) = 0.99  <=>  x = c + ln(99) / a.
        Shape::Sigmoid { inflection, slope } => inflection + math::ln(99.0) / slope,
        Shape::DiffSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        }
        | Shape::ProdSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => {
            // Both sigmoids are within 1e-12 of 0 or 1 beyond ln(1e12) / |a| ~ 28 / |a| of
            // their inflections, so the maximum (if any) lies in this bracket.
            let reach = 30.0 / slope1.abs().min(slope2.abs());
            let lo = inflection1.min(inflection2) - reach;
            let hi = inflection1.max(inflection2) + reach;
            argmax(|x| eval_shape(shape, x), lo, hi)
        }
        Shape::SShape { end, .. } | Shape::Ramp { end, .. } | Shape::Concave { end, .. } => end,
        Shape::ZShape { start, .. }
        | Shape::Rectangle { start, .. }
        | Shape::Binary { start, .. } => start,
        Shape::Constant { .. } => 0.0,
        Shape::Discrete { ref points } => {
            let mut best = points[0];
            for &p in &points[1..] {
                if p.1 > best.1 {
                    best = p;
                }
            }
            best.0
        }
    }
}

/// The maximiser of `f` on `[lo, hi]`: the best of a 257-point grid, refined by
/// golden-section search between its neighbours (exact for unimodal `f`).
fn argmax(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    const N: usize = 256;
    let step = (hi - lo) / N as f64;
    let mut best_idx = 0;
    let mut best = f64::NEG_INFINITY;
    for idx in 0..=N {
        let y = f(lo + step * idx as f64);
        if y > best {
            best = y;
            best_idx = idx;
        }
    }
    let mut a = lo + step * best_idx.saturating_sub(1) as f64;
    let mut b = lo + step * (best_idx + 1).min(N) as f64;
    let inv_phi = 0.5 * (math::sqrt(5.0) - 1.0);
    for _ in 0..100 {
        let c = b - inv_phi * (b - a);
        let d = a + inv_phi * (b - a);
        if f(c) >= f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let x = 0.5 * (a + b);
    if f(x) >= best {
        x
    } else {
        lo + step * best_idx as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    const INF: f64 = f64::INFINITY;

    fn close(got: f64, want: f64) {
        assert!(
            (got - want).abs() <= 1e-12,
            "got {got}, want {want}, difference {}",
            got - want
        );
    }

    #[test]
    fn triangle_hand_points() {
        let t = Mf::triangle(0.0, 2.0, 6.0).unwrap();
        close(t.eval(-1.0), 0.0);
        close(t.eval(0.0), 0.0);
        close(t.eval(1.0), 0.5); // (1 - 0) / (2 - 0)
        close(t.eval(2.0), 1.0);
        close(t.eval(3.0), 0.75); // (6 - 3) / (6 - 2)
        close(t.eval(6.0), 0.0);
        close(t.eval(7.0), 0.0);
        close(t.eval(-INF), 0.0);
        close(t.eval(INF), 0.0);
    }

    #[test]
    fn triangle_degenerate_shoulders_and_spike() {
        // Left shoulder tri(1, 1, 3): 1 at the vertical edge, (3 - 2) / 2 = 0.5 at 2.
        let left = Mf::triangle(1.0, 1.0, 3.0).unwrap();
        close(left.eval(1.0), 1.0);
        close(left.eval(0.999), 0.0);
        close(left.eval(2.0), 0.5);
        // Right shoulder tri(1, 3, 3).
        let right = Mf::triangle(1.0, 3.0, 3.0).unwrap();
        close(right.eval(3.0), 1.0);
        close(right.eval(3.001), 0.0);
        close(right.eval(2.0), 0.5);
        // Spike tri(2, 2, 2): 1 only at 2.
        let spike = Mf::triangle(2.0, 2.0, 2.0).unwrap();
        close(spike.eval(2.0), 1.0);
        close(spike.eval(2.0 + 1e-12), 0.0);
        close(spike.eval(2.0 - 1e-12), 0.0);
        assert_eq!(spike.support(), (2.0, 2.0));
    }

    #[test]
    fn triangle_infinite_feet() {
        let t = Mf::triangle(-INF, 0.0, 4.0).unwrap();
        close(t.eval(-1e300), 1.0);
        close(t.eval(-INF), 1.0);
        close(t.eval(1.0), 0.75);
        assert_eq!(t.support(), (-INF, 4.0));
        let t = Mf::triangle(0.0, 4.0, INF).unwrap();
        close(t.eval(1e300), 1.0);
        close(t.eval(1.0), 0.25);
    }

    #[test]
    fn trapezoid_hand_points_and_edges() {
        let t = Mf::trapezoid(0.0, 2.0, 3.0, 7.0).unwrap();
        close(t.eval(1.0), 0.5); // (1 - 0) / 2
        close(t.eval(2.0), 1.0);
        close(t.eval(2.5), 1.0);
        close(t.eval(3.0), 1.0);
        close(t.eval(6.0), 0.25); // (7 - 6) / (7 - 3)
        close(t.eval(7.5), 0.0);
        // a == b and c == d: a rectangle with closed edges.
        let r = Mf::trapezoid(1.0, 1.0, 2.0, 2.0).unwrap();
        close(r.eval(1.0), 1.0);
        close(r.eval(2.0), 1.0);
        close(r.eval(0.5), 0.0);
        close(r.eval(2.5), 0.0);
        // Infinite shoulders on both sides: 1 everywhere between and beyond.
        let all = Mf::trapezoid(-INF, 0.0, 1.0, INF).unwrap();
        for x in [-INF, -1e308, 0.0, 0.5, 1.0, 1e308, INF] {
            close(all.eval(x), 1.0);
        }
        assert_eq!(all.support(), (-INF, INF));
    }

    #[test]
    fn gaussian_and_gaussian2_hand_points() {
        let g = Mf::gaussian(1.0, 2.0).unwrap();
        close(g.eval(1.0), 1.0);
        close(g.eval(3.0), (-0.5f64).exp()); // (3 - 1)^2 / (2 * 4) = 0.5
        close(g.eval(-3.0), (-2.0f64).exp()); // 16 / 8 = 2
        close(g.eval(INF), 0.0);
        let g2 = Mf::gaussian2(0.0, 1.0, 2.0, 0.5).unwrap();
        close(g2.eval(1.0), 1.0); // between the means
        close(g2.eval(-1.0), (-0.5f64).exp()); // left: 1 / 2
        close(g2.eval(2.5), (-0.5f64).exp()); // right: 0.25 / (2 * 0.25)
                                              // Reversed means: both tails apply between them, max < 1.
        let rev = Mf::gaussian2(2.0, 1.0, 0.0, 1.0).unwrap();
        close(rev.eval(1.0), (-1.0f64).exp()); // exp(-1/2) * exp(-1/2)
        close(rev.peak(), 1.0); // (2 * 1 + 0 * 1) / 2
    }

    #[test]
    fn bell_and_sigmoids_hand_points() {
        let b = Mf::bell(5.0, 2.0, 4.0).unwrap();
        close(b.eval(5.0), 1.0);
        close(b.eval(7.0), 0.5); // |2 / 2|^8 = 1
        close(b.eval(9.0), 1.0 / 257.0); // 2^8 = 256
        let s = Mf::sigmoid(4.0, 2.0).unwrap();
        close(s.eval(4.0), 0.5);
        close(s.eval(5.0), 1.0 / (1.0 + (-2.0f64).exp()));
        close(s.eval(INF), 1.0);
        close(s.eval(-INF), 0.0);
        close(s.eval(-1e6), 0.0); // exp overflows to inf: 1 / inf = 0
        let d = Mf::diff_sigmoid(5.0, 2.0, 5.0, 7.0).unwrap();
        // At 2: sig1 = 1/2, sig2 = 1 / (1 + e^25).
        close(d.eval(2.0), 0.5 - 1.0 / (1.0 + 25.0f64.exp()));
        close(d.peak(), 4.5); // symmetric: the midpoint of the inflections
        let p = Mf::prod_sigmoid(2.0, 3.0, -5.0, 8.0).unwrap();
        // At 3: 1/2 * 1 / (1 + e^-25).
        close(p.eval(3.0), 0.5 / (1.0 + (-25.0f64).exp()));
        assert_eq!(p.support(), (-INF, INF));
    }

    #[test]
    fn s_z_pi_hand_points_and_steps() {
        let s = Mf::s_shape(1.0, 5.0).unwrap();
        close(s.eval(1.0), 0.0);
        close(s.eval(2.0), 0.125); // 2 (1/4)^2
        close(s.eval(3.0), 0.5);
        close(s.eval(4.0), 0.875); // 1 - 2 (1/4)^2
        close(s.eval(5.0), 1.0);
        let z = Mf::z_shape(1.0, 5.0).unwrap();
        close(z.eval(2.0), 0.875);
        close(z.eval(4.0), 0.125);
        close(z.eval(6.0), 0.0);
        // MATLAB's steps: smf(a, a) is 1 from a, zmf(a, a) is 1 up to a.
        let s_step = Mf::s_shape(2.0, 2.0).unwrap();
        close(s_step.eval(2.0), 1.0);
        close(s_step.eval(1.999), 0.0);
        let z_step = Mf::z_shape(2.0, 2.0).unwrap();
        close(z_step.eval(2.0), 1.0);
        close(z_step.eval(2.001), 0.0);
        let pi = Mf::pi_shape(1.0, 4.0, 5.0, 10.0).unwrap();
        close(pi.eval(4.5), 1.0);
        close(pi.eval(2.5), 0.5); // midpoint of the S side
        close(pi.eval(7.5), 0.5); // midpoint of the Z side
        close(pi.eval(0.0), 0.0);
        assert_eq!(pi.support(), (1.0, 10.0));
    }

    #[test]
    fn ramp_rectangle_binary_constant() {
        let up = Mf::ramp(1.0, 3.0).unwrap();
        close(up.eval(0.0), 0.0);
        close(up.eval(2.5), 0.75);
        close(up.eval(4.0), 1.0);
        let down = Mf::ramp(3.0, 1.0).unwrap();
        close(down.eval(2.5), 0.25); // (3 - 2.5) / 2
        close(down.eval(0.0), 1.0);
        close(down.eval(4.0), 0.0);
        assert_eq!(down.support(), (-INF, 3.0));
        let step = Mf::ramp(2.0, 2.0).unwrap();
        close(step.eval(2.0), 1.0);
        close(step.eval(1.999), 0.0);
        let r = Mf::rectangle(1.0, 2.0).unwrap();
        close(r.eval(1.0), 1.0);
        close(r.eval(2.0), 1.0);
        close(r.eval(2.1), 0.0);
        let b = Mf::binary(1.0, INF).unwrap();
        close(b.eval(1.0), 1.0);
        close(b.eval(0.9), 0.0);
        let b = Mf::binary(1.0, -1.0).unwrap();
        close(b.eval(1.0), 1.0);
        close(b.eval(1.1), 0.0);
        assert_eq!(b.support(), (-INF, 1.0));
        let c = Mf::constant(0.3).unwrap();
        close(c.eval(-5.0), 0.3);
        assert!(c.eval(f64::NAN).is_nan());
        assert_eq!(Mf::constant(0.0).unwrap().support(), EMPTY_SUPPORT);
    }

    #[test]
    fn cosine_concave_spike() {
        let c = Mf::cosine(1.0, 4.0).unwrap();
        close(c.eval(1.0), 1.0);
        close(c.eval(2.0), 0.5); // 0.5 (1 + cos(pi / 2))
        close(c.eval(3.0), 0.0); // 0.5 (1 + cos(pi))
        close(c.eval(3.1), 0.0);
        assert_eq!(c.support(), (-1.0, 3.0));
        let inc = Mf::concave(2.0, 4.0).unwrap();
        close(inc.eval(2.0), 0.5); // 2 / (8 - 2 - 2)
        close(inc.eval(0.0), 2.0 / 6.0);
        close(inc.eval(4.0), 1.0);
        close(inc.eval(9.0), 1.0);
        let dec = Mf::concave(6.0, 4.0).unwrap();
        close(dec.eval(6.0), 0.5); // 2 / (6 - 8 + 6)
        close(dec.eval(8.0), 2.0 / 6.0);
        close(dec.eval(3.0), 1.0);
        let step = Mf::concave(4.0, 4.0).unwrap();
        close(step.eval(3.0), 0.0);
        close(step.eval(4.0), 1.0);
        assert_eq!(step.support(), (4.0, INF));
        let s = Mf::spike(0.0, 10.0).unwrap();
        close(s.eval(0.0), 1.0);
        close(s.eval(1.0), (-1.0f64).exp()); // |10 * 1 / 10| = 1
        close(s.eval(-2.0), (-2.0f64).exp());
    }

    #[test]
    fn discrete_interpolates_and_is_constant_beyond() {
        let d = Mf::discrete(vec![(0.0, 0.0), (1.0, 1.0), (3.0, 0.5), (4.0, 0.0)]).unwrap();
        close(d.eval(-1.0), 0.0);
        close(d.eval(0.5), 0.5);
        close(d.eval(1.0), 1.0);
        close(d.eval(2.0), 0.75); // halfway from 1 to 0.5
        close(d.eval(5.0), 0.0);
        assert_eq!(d.support(), (0.0, 4.0));
        let single = Mf::discrete(vec![(2.0, 0.4)]).unwrap();
        close(single.eval(-100.0), 0.4);
        close(single.eval(100.0), 0.4);
        assert_eq!(single.support(), (-INF, INF));
        let zeros = Mf::discrete(vec![(0.0, 0.0), (1.0, 0.0)]).unwrap();
        assert_eq!(zeros.support(), EMPTY_SUPPORT);
        let open = Mf::discrete(vec![(0.0, 0.0), (1.0, 0.0), (2.0, 1.0)]).unwrap();
        assert_eq!(open.support(), (1.0, INF));
    }

    fn one_of_each() -> Vec<Mf> {
        vec![
            Mf::triangle(0.0, 1.0, 2.0).unwrap(),
            Mf::trapezoid(0.0, 1.0, 2.0, 3.0).unwrap(),
            Mf::gaussian(0.0, 1.0).unwrap(),
            Mf::gaussian2(0.0, 1.0, 1.0, 2.0).unwrap(),
            Mf::bell(0.0, 1.0, 2.0).unwrap(),
            Mf::sigmoid(0.0, 1.0).unwrap(),
            Mf::diff_sigmoid(2.0, 0.0, 2.0, 3.0).unwrap(),
            Mf::prod_sigmoid(2.0, 0.0, -2.0, 3.0).unwrap(),
            Mf::s_shape(0.0, 1.0).unwrap(),
            Mf::z_shape(0.0, 1.0).unwrap(),
            Mf::pi_shape(0.0, 1.0, 2.0, 3.0).unwrap(),
            Mf::ramp(0.0, 1.0).unwrap(),
            Mf::rectangle(0.0, 1.0).unwrap(),
            Mf::cosine(0.0, 1.0).unwrap(),
            Mf::concave(0.0, 1.0).unwrap(),
            Mf::spike(0.0, 1.0).unwrap(),
            Mf::binary(0.0, 1.0).unwrap(),
            Mf::constant(0.5).unwrap(),
            Mf::discrete(vec![(0.0, 0.0), (1.0, 1.0)]).unwrap(),
        ]
    }

    #[test]
    fn nan_in_gives_nan_out_for_every_shape() {
        for m in one_of_each() {
            assert!(m.eval(f64::NAN).is_nan(), "{}", m.name());
        }
    }

    #[test]
    fn names_are_distinct() {
        let names: Vec<_> = one_of_each().iter().map(Mf::name).collect();
        for (idx, name) in names.iter().enumerate() {
            assert!(!names[idx + 1..].contains(name), "duplicate name {name}");
        }
        assert_eq!(names[0], "tri");
        assert_eq!(names[2], "gauss");
    }

    #[test]
    fn height_scales_and_is_checked() {
        let t = Mf::triangle(0.0, 1.0, 2.0)
            .unwrap()
            .with_height(0.5)
            .unwrap();
        close(t.eval(0.5), 0.25);
        assert!(Mf::triangle(0.0, 1.0, 2.0)
            .unwrap()
            .with_height(1.5)
            .is_err());
        assert!(Mf::triangle(0.0, 1.0, 2.0)
            .unwrap()
            .with_height(f64::NAN)
            .is_err());
        let zero = Mf::triangle(0.0, 1.0, 2.0)
            .unwrap()
            .with_height(0.0)
            .unwrap();
        assert_eq!(zero.support(), EMPTY_SUPPORT);
    }

    #[test]
    fn validation_messages_name_the_parameter() {
        let err = Mf::triangle(1.0, 0.0, 2.0).unwrap_err();
        assert_eq!(
            err,
            BuildError::InvalidParameter {
                what: "triangle",
                detail: "need a <= b <= c, got a = 1, b = 0, c = 2".into()
            }
        );
        assert_eq!(
            alloc::string::ToString::to_string(&err),
            "invalid triangle: need a <= b <= c, got a = 1, b = 0, c = 2"
        );
        let err = Mf::gaussian(0.0, 0.0).unwrap_err();
        assert_eq!(
            err,
            BuildError::InvalidParameter {
                what: "gaussian",
                detail: "sigma must be finite and > 0, got sigma = 0".into()
            }
        );
        let cases: Vec<Result<Mf>> = vec![
            Mf::triangle(f64::NAN, 0.0, 1.0),
            Mf::triangle(INF, INF, INF),
            Mf::triangle(0.0, 1.0, -INF),
            Mf::trapezoid(0.0, 2.0, 1.0, 3.0),
            Mf::trapezoid(-INF, -INF, 1.0, 2.0),
            Mf::gaussian(INF, 1.0),
            Mf::gaussian2(0.0, -1.0, 1.0, 1.0),
            Mf::bell(0.0, 0.0, 1.0),
            Mf::bell(0.0, 1.0, 0.0),
            Mf::sigmoid(0.0, 0.0),
            Mf::diff_sigmoid(1.0, 0.0, 0.0, 1.0),
            Mf::prod_sigmoid(1.0, f64::NAN, 1.0, 1.0),
            Mf::s_shape(2.0, 1.0),
            Mf::z_shape(0.0, INF),
            Mf::pi_shape(0.0, 2.0, 1.0, 3.0),
            Mf::ramp(f64::NAN, 1.0),
            Mf::rectangle(1.0, 0.0),
            Mf::cosine(0.0, -1.0),
            Mf::concave(INF, 0.0),
            Mf::spike(0.0, 0.0),
            Mf::binary(0.0, 0.0),
            Mf::binary(0.0, f64::NAN),
            Mf::constant(1.5),
            Mf::constant(f64::NAN),
            Mf::discrete(vec![]),
            Mf::discrete(vec![(0.0, 0.0), (0.0, 1.0)]),
            Mf::discrete(vec![(1.0, 0.0), (0.0, 1.0)]),
            Mf::discrete(vec![(0.0, 1.1)]),
            Mf::discrete(vec![(INF, 1.0)]),
            Mf::triangle(-1.7e308, 0.0, 1.7e308),
            Mf::trapezoid(-INF, -1.7e308, 0.0, 1.7e308),
            Mf::s_shape(-1.7e308, 1.7e308),
            Mf::ramp(1.7e308, -1.7e308),
            Mf::concave(-1e308, 1e308),
            Mf::discrete(vec![(-1.7e308, 0.0), (1.7e308, 1.0)]),
        ];
        for (idx, case) in cases.into_iter().enumerate() {
            assert!(
                matches!(case, Err(BuildError::InvalidParameter { .. })),
                "case {idx}: {case:?}"
            );
        }
        let err = Mf::discrete(vec![(0.0, 0.0), (2.0, 1.0), (1.0, 0.5)]).unwrap_err();
        assert_eq!(
            err,
            BuildError::InvalidParameter {
                what: "discrete",
                detail: "x must be strictly ascending, got x = 2 at point 1 and x = 1 at point 2"
                    .into()
            }
        );
    }

    #[test]
    fn tsukamoto_hand_points() {
        let r = Mf::ramp(2.0, 6.0).unwrap();
        close(r.tsukamoto(0.25), 3.0);
        let r_down = Mf::ramp(6.0, 2.0).unwrap().with_height(0.5).unwrap();
        close(r_down.tsukamoto(0.25), 4.0); // w = 1/2
        let s = Mf::sigmoid(1.0, 2.0).unwrap();
        close(s.tsukamoto(0.5), 1.0);
        // fuzzylite 8: the asymptotes are infinite, not the range ends.
        assert_eq!(s.tsukamoto(0.0), f64::NEG_INFINITY);
        assert_eq!(s.tsukamoto(1.0), f64::INFINITY);
        let s_down = Mf::sigmoid(1.0, -2.0).unwrap();
        assert_eq!(s_down.tsukamoto(1.0), f64::NEG_INFINITY);
        assert_eq!(s_down.tsukamoto(0.0), f64::INFINITY);
        let sh = Mf::s_shape(1.0, 5.0).unwrap();
        close(sh.tsukamoto(0.125), 2.0);
        close(sh.tsukamoto(0.875), 4.0);
        let z = Mf::z_shape(1.0, 5.0).unwrap();
        close(z.tsukamoto(0.875), 2.0);
        close(z.tsukamoto(0.125), 4.0);
        let c = Mf::concave(2.0, 4.0).unwrap();
        close(c.tsukamoto(0.5), 2.0);
        close(c.tsukamoto(1.0), 4.0);
        assert_eq!(c.tsukamoto(0.0), f64::NEG_INFINITY);
        assert!(Mf::triangle(0.0, 1.0, 2.0).unwrap().tsukamoto(0.5).is_nan());
        assert!(s.tsukamoto(f64::NAN).is_nan());
        assert!(s.is_monotonic());
        assert!(!Mf::gaussian(0.0, 1.0).unwrap().is_monotonic());
    }

    #[test]
    fn vertices_of_piecewise_linear_shapes() {
        let t = Mf::triangle(0.0, 1.0, 3.0)
            .unwrap()
            .with_height(0.5)
            .unwrap();
        assert_eq!(t.vertices(), Some(vec![(0.0, 0.0), (1.0, 0.5), (3.0, 0.0)]));
        let shoulder = Mf::trapezoid(-INF, -INF, 1.0, 2.0);
        assert!(shoulder.is_err(), "b must be finite");
        let shoulder = Mf::trapezoid(-INF, 0.0, 1.0, 2.0).unwrap();
        assert_eq!(
            shoulder.vertices(),
            Some(vec![(0.0, 1.0), (1.0, 1.0), (2.0, 0.0)])
        );
        let down = Mf::ramp(3.0, 1.0).unwrap();
        assert_eq!(down.vertices(), Some(vec![(1.0, 1.0), (3.0, 0.0)]));
        let rect = Mf::rectangle(1.0, 2.0).unwrap();
        assert_eq!(
            rect.vertices(),
            Some(vec![(1.0, 0.0), (1.0, 1.0), (2.0, 1.0), (2.0, 0.0)])
        );
        assert_eq!(Mf::gaussian(0.0, 1.0).unwrap().vertices(), None);
    }

    /// Evaluates a vertex list the documented way: linear between, constant beyond.
    fn eval_vertices(v: &[(f64, f64)], x: f64) -> f64 {
        if x <= v[0].0 {
            return v[0].1;
        }
        if x >= v[v.len() - 1].0 {
            return v[v.len() - 1].1;
        }
        let idx = v.iter().rposition(|p| p.0 <= x).unwrap();
        let (p, q) = (v[idx], v[idx + 1]);
        p.1 + (q.1 - p.1) * (x - p.0) / (q.0 - p.0)
    }

    #[test]
    fn vertices_reproduce_eval_away_from_jumps() {
        for m in one_of_each() {
            let Some(v) = m.vertices() else { continue };
            for idx in 0..=400 {
                let x = -1.5 + idx as f64 * 0.01 + 0.001; // avoid the jump points exactly
                close(eval_vertices(&v, x), m.eval(x));
            }
        }
    }

    #[test]
    fn peaks_reach_the_maximum() {
        for m in one_of_each() {
            let peak = m.peak();
            let at_peak = m.eval(peak);
            for idx in 0..=600 {
                let x = -3.0 + idx as f64 * 0.01;
                assert!(
                    m.eval(x) <= at_peak + 1e-9 || m.name() == "sig",
                    "{} at {x}",
                    m.name()
                );
            }
        }
        close(
            Mf::sigmoid(0.0, 1.0)
                .unwrap()
                .eval(Mf::sigmoid(0.0, 1.0).unwrap().peak()),
            0.99,
        );
    }
}
