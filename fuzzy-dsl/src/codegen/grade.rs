//! Grades of membership functions (`Mf::eval`, `IntervalMf::eval`) as expressions and
//! helper functions written once.

use super::*;

impl<'a> Gen<'a> {
    // ---- grades ----

    /// Declares the grade of one term at `x`: `mu_SUFFIX` (type-1) or `lo_SUFFIX`,
    /// `hi_SUFFIX` (IT2), as `IntervalMf::eval` (or `Mf::eval` of the upper function).
    pub(super) fn grade(
        &mut self,
        mf: &IntervalMf,
        x: &str,
        suffix: &str,
    ) -> Result<(), CodegenError> {
        let upper = self.at_height(mf.upper().shape(), x, mf.upper().height())?;
        if !self.two() {
            self.body.let_(&format!("mu_{suffix}"), &upper);
            return Ok(());
        }
        let (hi, lo) = (format!("hi_{suffix}"), format!("lo_{suffix}"));
        match mf.lower() {
            Lower::Same => {
                self.body.let_(&hi, &upper);
                self.body.let_(&lo, &hi);
            }
            Lower::Explicit(lower) => {
                self.body.let_(&hi, &upper);
                let l = self.mf(lower, x)?;
                let min = self.fmin(&l, &hi);
                self.body.let_(&lo, &min);
            }
            Lower::Scaled { height, lag, split } if lag == &[0.0, 0.0] && is_plain(mf.upper()) => {
                // No lag: `(unit - 0) / (1 - 0)` is `unit` exactly, whichever side, and a
                // plain grade is never below 0: the lower grade is the shape at its height,
                // capped by the upper one (neither is NaN: min_num is the plain select).
                self.body.let_(&hi, &upper);
                let scaled = format!("scaled_{suffix}");
                let l = self.at_height(mf.upper().shape(), x, *height)?;
                self.body.let_(&scaled, &l);
                let min = self
                    .syntax
                    .select(&format!("{scaled} < {hi}"), &scaled, &hi);
                self.body.let_(&lo, &min);
            }
            Lower::Scaled { height, lag, split } => {
                let unit = format!("unit_{suffix}");
                let upper_unit = self.shape(mf.upper().shape(), x)?;
                self.body.let_(&unit, &upper_unit);
                let up = self.scaled(mf.upper().height(), &unit);
                self.body.let_(&hi, &up);
                let l = if lag[0] == 0.0 && lag[1] == 0.0 {
                    // No lag: `(unit - 0) / (1 - 0)` is `unit` exactly, whichever side.
                    let zero = self.num(0.0);
                    self.syntax.select(
                        &format!("{unit} < {zero}"),
                        &zero,
                        &format!("{} * {unit}", self.num(*height)),
                    )
                } else {
                    self.lagged_helper();
                    format!(
                        "lagged({unit}, {x}, {}, {}, {}, {})",
                        self.num(*height),
                        self.num(lag[0]),
                        self.num(lag[1]),
                        self.num(*split)
                    )
                };
                let min = self.fmin(&l, &hi);
                self.body.let_(&lo, &min);
            }
            Lower::Min(a, b) => {
                self.body.let_(&hi, &upper);
                let (ea, eb) = (self.mf(a, x)?, self.mf(b, x)?);
                let inner = self.fmin(&ea, &eb);
                let min = self.fmin(&inner, &hi);
                self.body.let_(&lo, &min);
            }
            other => {
                return Err(unsupported(format!(
                    "the lower membership function {other:?}"
                )))
            }
        }
        Ok(())
    }

    /// `f64::min` (the number when the other is NaN).
    pub(super) fn fmin(&mut self, a: &str, b: &str) -> String {
        let t = self.syntax.float_type(self.float);
        let _ = t;
        self.helper("min_num", |e| {
            let open = e.syntax.helper_open(
                "min_num",
                &[Param::Scalar("a"), Param::Scalar("b")],
                false,
                e.float,
            );
            e.open(&open);
            e.comment("f64::min: the number when one is NaN.");
            e.if_("a != a");
            e.ret("b");
            e.close();
            e.if_("b != b");
            e.ret("a");
            e.close();
            let sel = e.select("a < b", "a", "b");
            e.ret(&sel);
            e.close();
        });
        format!("min_num({a}, {b})")
    }

    pub(super) fn scaled(&self, height: f64, unit: &str) -> String {
        if height == 1.0 {
            // 1 * g is g, bit for bit.
            unit.to_string()
        } else {
            format!("{} * {unit}", self.num(height))
        }
    }

    /// `Mf::eval` at `x` as an expression.
    pub(super) fn mf(&mut self, mf: &Mf, x: &str) -> Result<String, CodegenError> {
        self.at_height(mf.shape(), x, mf.height())
    }

    /// `height * eval_shape(shape, x)` as an expression.
    pub(super) fn at_height(
        &mut self,
        shape: &Shape,
        x: &str,
        height: f64,
    ) -> Result<String, CodegenError> {
        if let Some(call) = self.lines(shape, x, height) {
            return Ok(call);
        }
        let unit = self.shape(shape, x)?;
        Ok(self.scaled(height, &unit))
    }

    pub(super) fn lagged_helper(&mut self) {
        self.helper("lagged", |e| {
            let open = e.syntax.helper_open(
                "lagged",
                &[
                    Param::Scalar("unit"),
                    Param::Scalar("x"),
                    Param::Scalar("height"),
                    Param::Scalar("lag0"),
                    Param::Scalar("lag1"),
                    Param::Scalar("split"),
                ],
                false,
                e.float,
            );
            e.open(&open);
            e.comment("MATLAB's LowerScale and LowerLag (it2.rs `lagged`).");
            let l = e.select("x < split", "lag0", "lag1");
            e.let_("l", &l);
            let one = e.num(1.0);
            e.let_("t", &format!("(unit - l) / ({one} - l)"));
            let zero = e.num(0.0);
            let sel = e.select(&format!("t < {zero}"), &zero, "height * t");
            e.ret(&sel);
            e.close();
        });
    }

    /// `height * eval_shape(shape, x)` for the triangles and trapezoids of finite, increasing
    /// parameters, written as lines without a branch: the lower of the rising and the
    /// falling line (and 1, for a trapezoid), at least 0, is eval_shape's value bit for bit
    /// (left of the peak the rising line rounds to at most 1 and the falling one to at least
    /// 1, and the other way round). The height multiplies each line before the minimum: the
    /// same value for a positive height, since multiplying by it keeps the order, rounding
    /// too; and no product after a select, which a compiler would move into its arms.
    fn lines(&mut self, shape: &Shape, x: &str, height: f64) -> Option<String> {
        if !(has_lines(shape) && height > 0.0 && height.is_finite()) {
            return None;
        }
        let (name, params, lines): (_, &[f64], _) = match shape {
            Shape::Triangle { a, b, c } => (
                "mf_triangle_lines",
                &[*a, *b, *c][..],
                ("(x - p0) / (p1 - p0)", "(p2 - x) / (p2 - p1)"),
            ),
            Shape::Trapezoid { a, b, c, d } => (
                "mf_trapezoid_lines",
                &[*a, *b, *c, *d][..],
                ("(x - p0) / (p1 - p0)", "(p3 - x) / (p3 - p2)"),
            ),
            _ => return None,
        };
        let trapezoid = params.len() == 4;
        self.helper(name, |e| {
            let mut list = vec![Param::Scalar("x")];
            let names = ["p0", "p1", "p2", "p3"];
            list.extend(names[..params.len()].iter().map(|p| Param::Scalar(p)));
            list.push(Param::Scalar("height"));
            let open = e.syntax.helper_open(name, &list, false, e.float);
            e.open(&open);
            let zero = e.num(0.0);
            e.let_("rise", &format!("height * ({})", lines.0));
            e.let_("fall", &format!("height * ({})", lines.1));
            let mut m = e.select("rise < fall", "rise", "fall");
            if trapezoid {
                e.let_("m", &m);
                m = e.select("m < height", "m", "height");
            }
            e.let_("top", &m);
            let sel = e.select(&format!("{zero} > top"), &zero, "top");
            e.ret(&sel);
            e.close();
        });
        let args: Vec<String> = params.iter().map(|&v| self.num(v)).collect();
        Some(format!(
            "{name}({x}, {}, {})",
            args.join(", "),
            self.num(height)
        ))
    }

    /// `eval_shape(shape, x)` as an expression (a call of a helper written once).
    pub(super) fn shape(&mut self, shape: &Shape, x: &str) -> Result<String, CodegenError> {
        if let Some(call) = self.lines(shape, x, 1.0) {
            return Ok(call);
        }
        let n = |g: &Gen<'_>, v: f64| g.num(v);
        Ok(match *shape {
            Shape::Triangle { a, b, c } => {
                self.shape_helper("mf_triangle", &["a", "b", "c"], |e| {
                    let (zero, one) = (e.num(0.0), e.num(1.0));
                    let inf = e.num(f64::INFINITY);
                    let ninf = e.num(f64::NEG_INFINITY);
                    e.if_("x < a || x > c");
                    e.ret(&zero);
                    e.close();
                    e.if_("x == b");
                    e.ret(&one);
                    e.close();
                    e.if_("x < b");
                    let sel = e.select(&format!("a == {ninf}"), &one, "(x - a) / (b - a)");
                    e.ret(&sel);
                    e.close();
                    let sel = e.select(&format!("c == {inf}"), &one, "(c - x) / (c - b)");
                    e.ret(&sel);
                });
                format!(
                    "mf_triangle({x}, {}, {}, {})",
                    n(self, a),
                    n(self, b),
                    n(self, c)
                )
            }
            Shape::Trapezoid { a, b, c, d } => {
                self.shape_helper("mf_trapezoid", &["a", "b", "c", "d"], |e| {
                    let (zero, one) = (e.num(0.0), e.num(1.0));
                    let inf = e.num(f64::INFINITY);
                    let ninf = e.num(f64::NEG_INFINITY);
                    e.if_("x < a || x > d");
                    e.ret(&zero);
                    e.close();
                    e.if_("x < b");
                    let sel = e.select(&format!("a == {ninf}"), &one, "(x - a) / (b - a)");
                    e.ret(&sel);
                    e.close();
                    e.if_(&format!("x <= c || d == {inf}"));
                    e.ret(&one);
                    e.close();
                    e.ret("(d - x) / (d - c)");
                });
                format!(
                    "mf_trapezoid({x}, {}, {}, {}, {})",
                    n(self, a),
                    n(self, b),
                    n(self, c),
                    n(self, d)
                )
            }
            Shape::Gaussian { mean, sigma } => {
                self.gaussian_helper();
                format!("mf_gaussian({x}, {}, {})", n(self, mean), n(self, sigma))
            }
            Shape::Gaussian2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => {
                self.gaussian_helper();
                self.shape_helper("mf_gaussian2", &["m1", "s1", "m2", "s2"], |e| {
                    let one = e.num(1.0);
                    let l = e.select("x < m1", "mf_gaussian(x, m1, s1)", &one);
                    e.let_("left", &l);
                    let r = e.select("x > m2", "mf_gaussian(x, m2, s2)", &one);
                    e.let_("right", &r);
                    e.ret("left * right");
                });
                format!(
                    "mf_gaussian2({x}, {}, {}, {}, {})",
                    n(self, mean1),
                    n(self, sigma1),
                    n(self, mean2),
                    n(self, sigma2)
                )
            }
            Shape::Bell {
                center,
                width,
                slope,
            } => {
                let abs = self.math("fabs", &["(x - center) / width"]);
                let pow = self.math("pow", &["t", "two_slope"]);
                self.shape_helper("mf_bell", &["center", "width", "two_slope"], |e| {
                    let one = e.num(1.0);
                    e.let_("t", &abs);
                    e.ret(&format!("{one} / ({one} + {pow})"));
                });
                format!(
                    "mf_bell({x}, {}, {}, {})",
                    n(self, center),
                    n(self, width),
                    n(self, 2.0 * slope)
                )
            }
            Shape::Sigmoid { inflection, slope } => {
                self.sigmoid_helper();
                format!(
                    "mf_sigmoid({x}, {}, {})",
                    n(self, inflection),
                    n(self, -slope)
                )
            }
            Shape::DiffSigmoid {
                slope1,
                inflection1,
                slope2,
                inflection2,
            } => {
                self.sigmoid_helper();
                let abs = self.math("fabs", &["mf_sigmoid(x, i1, ns1) - mf_sigmoid(x, i2, ns2)"]);
                self.shape_helper("mf_diff_sigmoid", &["i1", "ns1", "i2", "ns2"], |e| {
                    e.ret(&abs);
                });
                format!(
                    "mf_diff_sigmoid({x}, {}, {}, {}, {})",
                    n(self, inflection1),
                    n(self, -slope1),
                    n(self, inflection2),
                    n(self, -slope2)
                )
            }
            Shape::ProdSigmoid {
                slope1,
                inflection1,
                slope2,
                inflection2,
            } => {
                self.sigmoid_helper();
                self.shape_helper("mf_prod_sigmoid", &["i1", "ns1", "i2", "ns2"], |e| {
                    e.ret("mf_sigmoid(x, i1, ns1) * mf_sigmoid(x, i2, ns2)");
                });
                format!(
                    "mf_prod_sigmoid({x}, {}, {}, {}, {})",
                    n(self, inflection1),
                    n(self, -slope1),
                    n(self, inflection2),
                    n(self, -slope2)
                )
            }
            Shape::SShape { start, end } => {
                self.curve_helpers();
                format!("s_curve({x}, {}, {})", n(self, start), n(self, end))
            }
            Shape::ZShape { start, end } => {
                self.curve_helpers();
                format!("z_curve({x}, {}, {})", n(self, start), n(self, end))
            }
            Shape::PiShape { a, b, c, d } => {
                self.curve_helpers();
                format!(
                    "(s_curve({x}, {}, {}) * z_curve({x}, {}, {}))",
                    n(self, a),
                    n(self, b),
                    n(self, c),
                    n(self, d)
                )
            }
            Shape::Ramp { start, end } => {
                self.shape_helper("mf_ramp", &["start", "end"], |e| {
                    let (zero, one) = (e.num(0.0), e.num(1.0));
                    e.if_("start < end");
                    e.if_("x <= start");
                    e.ret(&zero);
                    e.close();
                    e.if_("x >= end");
                    e.ret(&one);
                    e.close();
                    e.ret("(x - start) / (end - start)");
                    e.close();
                    e.if_("start > end");
                    e.if_("x >= start");
                    e.ret(&zero);
                    e.close();
                    e.if_("x <= end");
                    e.ret(&one);
                    e.close();
                    e.ret("(start - x) / (start - end)");
                    e.close();
                    let sel = e.select("x >= start", &one, &zero);
                    e.ret(&sel);
                });
                format!("mf_ramp({x}, {}, {})", n(self, start), n(self, end))
            }
            Shape::Rectangle { start, end } => {
                self.shape_helper("mf_rectangle", &["start", "end"], |e| {
                    let (zero, one) = (e.num(0.0), e.num(1.0));
                    let sel = e.select("start <= x && x <= end", &one, &zero);
                    e.ret(&sel);
                });
                format!("mf_rectangle({x}, {}, {})", n(self, start), n(self, end))
            }
            Shape::Cosine { center, width } => {
                let cos = self.math("cos", &["two_pi * (x - center) / width"]);
                self.shape_helper("mf_cosine", &["center", "width", "two_pi"], |e| {
                    let (zero, one, half) = (e.num(0.0), e.num(1.0), e.num(0.5));
                    e.let_("half", &format!("{half} * width"));
                    e.if_("x < center - half || x > center + half");
                    e.ret(&zero);
                    e.close();
                    e.ret(&format!("{half} * ({one} + {cos})"));
                });
                format!(
                    "mf_cosine({x}, {}, {}, {})",
                    n(self, center),
                    n(self, width),
                    n(self, 2.0 * core::f64::consts::PI)
                )
            }
            Shape::Concave { inflection, end } => {
                self.shape_helper("mf_concave", &["inflection", "end"], |e| {
                    let (one, two) = (e.num(1.0), e.num(2.0));
                    e.if_("inflection <= end");
                    let sel = e.select(
                        "x < end",
                        &format!("(end - inflection) / ({two} * end - inflection - x)"),
                        &one,
                    );
                    e.ret(&sel);
                    e.close();
                    let sel = e.select(
                        "x > end",
                        &format!("(inflection - end) / (inflection - {two} * end + x)"),
                        &one,
                    );
                    e.ret(&sel);
                });
                format!("mf_concave({x}, {}, {})", n(self, inflection), n(self, end))
            }
            Shape::Spike { center, width } => {
                let ten = self.num(10.0);
                let abs = self.math("fabs", &[&format!("{ten} * (x - center) / width")]);
                let exp = self.math("exp", &[&format!("-{abs}")]);
                self.shape_helper("mf_spike", &["center", "width"], |e| {
                    e.ret(&exp);
                });
                format!("mf_spike({x}, {}, {})", n(self, center), n(self, width))
            }
            Shape::Binary { start, direction } => {
                self.shape_helper("mf_binary", &["start", "right"], |e| {
                    let (zero, one) = (e.num(0.0), e.num(1.0));
                    let on = e.select(&format!("right > {zero}"), "x >= start", "x <= start");
                    let sel = e.select(&on, &one, &zero);
                    e.ret(&sel);
                });
                let right = if direction > 0.0 { 1.0 } else { -1.0 };
                format!("mf_binary({x}, {}, {})", n(self, start), n(self, right))
            }
            Shape::Constant { value } => {
                self.shape_helper("mf_constant", &["value"], |e| {
                    e.ret("value");
                });
                format!("mf_constant({x}, {})", n(self, value))
            }
            Shape::Discrete { ref points } => {
                let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
                let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
                let (tx, ty) = (self.table("discrete_x", &xs), self.table("discrete_y", &ys));
                self.helper("mf_discrete", |e| {
                    let open = e.syntax.helper_open(
                        "mf_discrete",
                        &[
                            Param::Scalar("x"),
                            Param::Slice("px"),
                            Param::Slice("py"),
                            Param::Count("n"),
                        ],
                        false,
                        e.float,
                    );
                    e.open(&open);
                    e.comment("numpy's interp, clamped to [0, 1] (mf.rs `discrete`).");
                    let nan = e.nan();
                    e.if_("x != x");
                    e.ret(&nan);
                    e.close();
                    e.if_("x <= px[0]");
                    e.ret("py[0]");
                    e.close();
                    e.if_("x >= px[n - 1]");
                    e.ret("py[n - 1]");
                    e.close();
                    e.comment("The first point beyond x: the partition point of `px <= x`.");
                    e.count("upper", "1", true);
                    e.while_("px[upper] <= x");
                    e.set("upper", "upper + 1");
                    e.close();
                    e.let_("t", "(x - px[upper - 1]) / (px[upper] - px[upper - 1])");
                    e.let_("v", "py[upper - 1] + (py[upper] - py[upper - 1]) * t");
                    let (zero, one) = (e.num(0.0), e.num(1.0));
                    let sel = e.select(
                        &format!("v < {zero}"),
                        &zero,
                        &e.select(&format!("v > {one}"), &one, "v"),
                    );
                    e.ret(&sel);
                    e.close();
                });
                format!(
                    "mf_discrete({x}, {}, {}, {})",
                    self.syntax.slice_arg(&tx),
                    self.syntax.slice_arg(&ty),
                    points.len()
                )
            }
            ref other => return Err(unsupported(format!("the membership function {other:?}"))),
        })
    }

    /// A shape helper `name(x, params...)` whose body `build` writes after the NaN check.
    pub(super) fn shape_helper(
        &mut self,
        name: &str,
        params: &[&str],
        build: impl FnOnce(&mut Emitter<'_>),
    ) {
        self.helper(name, |e| {
            let mut list = vec![Param::Scalar("x")];
            list.extend(params.iter().map(|p| Param::Scalar(p)));
            let open = e.syntax.helper_open(name, &list, false, e.float);
            e.open(&open);
            let nan = e.nan();
            e.if_("x != x");
            e.ret(&nan);
            e.close();
            build(e);
            e.close();
        });
    }

    pub(super) fn gaussian_helper(&mut self) {
        let exp = self.math("exp", &[&format!("{} * t * t", self.num(-0.5))]);
        self.shape_helper("mf_gaussian", &["mean", "sigma"], |e| {
            e.let_("t", "(x - mean) / sigma");
            e.ret(&exp);
        });
    }

    /// `sigmoid(x, inflection, slope)` taking `-slope`, as `-slope * (x - inflection)`.
    pub(super) fn sigmoid_helper(&mut self) {
        let exp = self.math("exp", &["neg_slope * (x - inflection)"]);
        self.shape_helper("mf_sigmoid", &["inflection", "neg_slope"], |e| {
            let one = e.num(1.0);
            e.ret(&format!("{one} / ({one} + {exp})"));
        });
    }

    pub(super) fn curve_helpers(&mut self) {
        for (name, s) in [("s_curve", true), ("z_curve", false)] {
            self.helper(name, |e| {
                let open = e.syntax.helper_open(
                    name,
                    &[
                        Param::Scalar("x"),
                        Param::Scalar("start"),
                        Param::Scalar("end"),
                    ],
                    false,
                    e.float,
                );
                e.open(&open);
                let (zero, one, two, half) = (e.num(0.0), e.num(1.0), e.num(2.0), e.num(0.5));
                // mf.rs's s_curve / z_curve (NaN fails every comparison and ends in the last
                // branch, as there).
                let (first, first_v, second_v) = if s {
                    ("x >= end", one.clone(), zero.clone())
                } else {
                    ("x <= start", one.clone(), zero.clone())
                };
                let second = if s { "x <= start" } else { "x >= end" };
                e.if_(first);
                e.ret(&first_v);
                e.close();
                e.if_(second);
                e.ret(&second_v);
                e.close();
                e.if_(&format!("x <= {half} * (start + end)"));
                e.let_("t", "(x - start) / (end - start)");
                if s {
                    e.ret(&format!("{two} * t * t"));
                } else {
                    e.ret(&format!("{one} - {two} * t * t"));
                }
                e.close();
                e.let_("t", "(x - end) / (end - start)");
                if s {
                    e.ret(&format!("{one} - {two} * t * t"));
                } else {
                    e.ret(&format!("{two} * t * t"));
                }
                e.close();
            });
        }
    }
}

/// Strictly increasing finite values.
pub(super) fn is_finite_increasing(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite()) && values.windows(2).all(|w| w[0] < w[1])
}

/// True for the shapes `Gen::lines` writes: triangles and trapezoids of finite, increasing
/// parameters.
fn has_lines(shape: &Shape) -> bool {
    match *shape {
        Shape::Triangle { a, b, c } => is_finite_increasing(&[a, b, c]),
        Shape::Trapezoid { a, b, c, d } => is_finite_increasing(&[a, b, d]) && b <= c && c < d,
        _ => false,
    }
}

/// True when a function's grade is never NaN at a number (infinities included) and lies in
/// [0, 1]: the shapes written as lines, and Gaussians of finite, non-zero width.
pub(super) fn is_plain(mf: &Mf) -> bool {
    let shape = match *mf.shape() {
        Shape::Gaussian { mean, sigma } => mean.is_finite() && sigma.is_finite() && sigma != 0.0,
        ref other => has_lines(other),
    };
    shape && (0.0..=1.0).contains(&mf.height())
}
