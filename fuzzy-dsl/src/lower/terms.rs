//! Membership functions of terms: shape calls with positional or named arguments,
//! heights, lower functions of IT2 sets, uncertain parameters and discrete points.

use std::collections::HashMap;

use fuzzy_core::mf::Shape;
use fuzzy_core::{IntervalMf, Mf, SystemType};

use crate::ast::{ArgValue, Call, Expr, LowerModifier, MfTerm, Span};
use crate::diagnostics::did_you_mean;

use super::names::{shape_names, ShapeSpec, SHAPES};
use super::{plural, Lowerer};

/// A parsed membership function: the type-1 function, or for uncertain parameters
/// (`sigma = 0.2 .. 0.3`) the interval set they describe.
enum Shaped {
    Type1(Mf),
    Uncertain(IntervalMf),
}

impl Lowerer<'_> {
    /// A term's membership function with its height and lower function.
    pub(super) fn mf_term(
        &mut self,
        mf: &MfTerm,
        kind: SystemType,
        owner: &str,
    ) -> Option<IntervalMf> {
        let shaped = self.shape(&mf.shape, kind, true);
        let height = match &mf.height {
            Some(expr) => Some((self.in_range(expr, "height", 0.0, 1.0, false)?, expr.span())),
            None => None,
        };
        let upper = match shaped? {
            Shaped::Type1(upper) => upper,
            Shaped::Uncertain(set) => {
                let extra = mf
                    .height
                    .as_ref()
                    .map(Expr::span)
                    .or(mf.lower.as_ref().map(|lower| lower.span));
                if let Some(span) = extra {
                    let diagnostic = self
                        .diag(span, "uncertain parameters already give the lower function")
                        .with_hint("drop the `height` or `lower` part, or give both functions without ranges");
                    self.push(diagnostic);
                    return None;
                }
                return Some(set);
            }
        };
        let upper = match height {
            Some((height, span)) => self.with_height(upper, height, span)?,
            None => upper,
        };
        let Some(clause) = &mf.lower else {
            return Some(IntervalMf::from_type1(upper));
        };
        if kind == SystemType::Type1 {
            let diagnostic = self
                .diag(
                    clause.span,
                    format!("a lower membership function in a type-1 system ({owner})"),
                )
                .with_hint("set `type = interval2` in the system block");
            self.push(diagnostic);
            return None;
        }
        if clause.shape.is_none() && clause.modifiers.is_empty() {
            let diagnostic = self
                .diag(
                    clause.span,
                    "'lower' needs a membership function or a modifier",
                )
                .with_hint(
                    "write `lower tri(...)`, `lower height H`, `lower blur F` or `lower lag L`",
                );
            self.push(diagnostic);
            return None;
        }
        // The modifiers, each at most once; their order in the source does not matter.
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut lower_height = None;
        let mut blur = None;
        let mut lag = None;
        let mut ok = true;
        for modifier in &clause.modifiers {
            let key = match modifier {
                LowerModifier::Height(..) => "height",
                LowerModifier::Blur(..) => "blur",
                LowerModifier::Lag(..) => "lag",
            };
            if let Some(first) = seen.get(key) {
                let diagnostic = self
                    .diag(modifier.span(), format!("'{key}' is given twice"))
                    .with_label(*first, "first given here");
                self.push(diagnostic);
                ok = false;
                continue;
            }
            seen.insert(key, modifier.span());
            if key != "height" && clause.shape.is_some() {
                self.error(
                    modifier.span(),
                    format!("'{key}' derives the lower function from the upper one, but an explicit one is given"),
                );
                ok = false;
                continue;
            }
            match modifier {
                LowerModifier::Height(expr, _) => {
                    match self.in_range(expr, "lower height", 0.0, 1.0, false) {
                        Some(height) => lower_height = Some((height, expr.span())),
                        None => ok = false,
                    }
                }
                LowerModifier::Blur(expr, span) => {
                    match self.in_range(expr, "blur", 0.0, 1.0, true) {
                        Some(fraction) => blur = Some((fraction, *span)),
                        None => ok = false,
                    }
                }
                LowerModifier::Lag(left, right, span) => {
                    let left_lag = self.in_range(left, "lag", 0.0, 1.0, true);
                    let right_lag = match right {
                        Some(right) => self.in_range(right, "lag", 0.0, 1.0, true),
                        None => left_lag,
                    };
                    match (left_lag, right_lag) {
                        (Some(left_lag), Some(right_lag)) => {
                            lag = Some(([left_lag, right_lag], *span))
                        }
                        _ => ok = false,
                    }
                }
            }
        }
        if let (Some(_), Some((_, span))) = (blur, lag) {
            let diagnostic = self
                .diag(
                    span,
                    "'blur' and 'lag' both derive the lower function: use one",
                )
                .with_label(seen["blur"], "blur given here");
            self.push(diagnostic);
            ok = false;
        }
        if !ok {
            return None;
        }
        if let Some((height, span)) = lower_height {
            if height > upper.height() {
                let diagnostic = self
                    .diag(
                        span,
                        format!(
                            "lower height {height} above the upper height {}",
                            upper.height()
                        ),
                    )
                    .with_hint("the lower membership function must lie below the upper one");
                self.push(diagnostic);
                return None;
            }
        }
        let height = lower_height.map_or(upper.height(), |(height, _)| height);
        if let Some(shape) = &clause.shape {
            let Shaped::Type1(lower) = self.shape(shape, SystemType::Type1, false)? else {
                unreachable!("uncertain parameters are refused in an explicit lower function")
            };
            let lower = match lower_height {
                Some((height, span)) => self.with_height(lower, height, span)?,
                None => lower,
            };
            return self.interval_mf(upper, lower, clause.span);
        }
        let built = match blur {
            // The engine's blurred sets: tri, trap and gauss.
            Some((fraction, _))
                if matches!(
                    upper.shape(),
                    Shape::Triangle { .. } | Shape::Trapezoid { .. } | Shape::Gaussian { .. }
                ) =>
            {
                IntervalMf::blurred(upper, fraction, height)
            }
            // An extension for the other shapes with a width.
            Some((fraction, span)) => {
                let Some(shape) = narrowed(upper.shape(), fraction, fraction) else {
                    let diagnostic = self
                        .diag(span, format!("blur is not defined for '{}'", upper.name()))
                        .with_hint(
                            "blur narrows tri, trap, pimf, gauss, gauss2, gbell, cos and spike",
                        );
                    self.push(diagnostic);
                    return None;
                };
                let lower = self.mf(shape, span)?;
                let lower = self.with_height(lower, height, span)?;
                return self.interval_mf(upper, lower, clause.span);
            }
            // MATLAB's LowerScale and LowerLag.
            None => IntervalMf::scaled(upper, height, lag.map_or([0.0, 0.0], |(lag, _)| lag)),
        };
        match built {
            Ok(set) => Some(set),
            Err(error) => {
                self.engine_error(clause.span, &error);
                None
            }
        }
    }

    fn interval_mf(&mut self, upper: Mf, lower: Mf, span: Span) -> Option<IntervalMf> {
        match IntervalMf::new(upper, lower) {
            Ok(mf) => Some(mf),
            Err(error) => {
                self.engine_error(span, &error);
                None
            }
        }
    }

    fn mf(&mut self, shape: Shape, span: Span) -> Option<Mf> {
        match Mf::new(shape) {
            Ok(mf) => Some(mf),
            Err(error) => {
                self.engine_error(span, &error);
                None
            }
        }
    }

    fn with_height(&mut self, mf: Mf, height: f64, span: Span) -> Option<Mf> {
        match mf.with_height(height) {
            Ok(mf) => Some(mf),
            Err(error) => {
                self.engine_error(span, &error);
                None
            }
        }
    }

    /// A membership function from a call such as `tri(-1, 0, 1)` or
    /// `gauss(mean = 0, sigma = 0.2 .. 0.3)`. `allow_uncertain` permits ranges (IT2
    /// upper functions only).
    fn shape(&mut self, call: &Call, kind: SystemType, allow_uncertain: bool) -> Option<Shaped> {
        let name = call.name.name.as_str();
        if name == "discrete" {
            return self.discrete(call).map(Shaped::Type1);
        }
        let Some(spec) = SHAPES.iter().find(|spec| spec.names.contains(&name)) else {
            let names = SHAPES
                .iter()
                .flat_map(|spec| spec.names.iter().copied())
                .chain(["discrete"]);
            let hint = did_you_mean(name, names);
            let diagnostic = self
                .diag(
                    call.name.span,
                    format!("unknown membership function '{name}'"),
                )
                .with_hint(hint.unwrap_or_else(|| {
                    format!("membership functions: {}", shape_names().join(", "))
                }));
            self.push(diagnostic);
            return None;
        };
        // Each parameter: (lo, hi, span); lo == hi unless written `lo .. hi`.
        let mut bound: Vec<Option<(f64, f64, Span)>> = vec![None; spec.params.len()];
        let mut ok = true;
        let mut uncertain: Vec<usize> = Vec::new();
        for (position, arg) in call.args.iter().enumerate() {
            let slot = match &arg.name {
                Some(param) => match spec.params.iter().position(|p| *p == param.name) {
                    Some(slot) => slot,
                    None => {
                        let hint = did_you_mean(&param.name, spec.params.iter().copied());
                        let diagnostic = self
                            .diag(
                                param.span,
                                format!(
                                    "'{name}' has no parameter '{}': its parameters are {}",
                                    param.name,
                                    spec.params.join(", ")
                                ),
                            )
                            .with_hint_opt(hint);
                        self.push(diagnostic);
                        ok = false;
                        continue;
                    }
                },
                None if position < spec.params.len() => position,
                None => {
                    let n = spec.params.len();
                    let diagnostic = self
                        .diag(
                            arg.span,
                            format!(
                                "'{name}' takes {n} parameter{}, got {}",
                                plural(n),
                                call.args.len()
                            ),
                        )
                        .with_hint(format!("{name}({})", spec.params.join(", ")));
                    self.push(diagnostic);
                    ok = false;
                    break;
                }
            };
            if bound[slot].is_some() {
                self.error(
                    arg.span,
                    format!(
                        "parameter '{}' of '{name}' is given twice",
                        spec.params[slot]
                    ),
                );
                ok = false;
                continue;
            }
            let value = match &arg.value {
                ArgValue::Expr(expr) => self.number(expr).map(|v| (v, v)),
                ArgValue::Range(lo, hi) => {
                    let (lo, hi) = (self.number(lo), self.number(hi));
                    let range = lo.zip(hi);
                    if let Some((lo, hi)) = range {
                        if !allow_uncertain || kind == SystemType::Type1 {
                            let hint = if kind == SystemType::Type1 {
                                "set `type = interval2` in the system block"
                            } else {
                                "an explicit lower membership function has no uncertain parameters"
                            };
                            self.push(self.diag(arg.span, "an uncertain parameter needs an interval type-2 upper membership function").with_hint(hint));
                            ok = false;
                            continue;
                        }
                        if lo > hi {
                            self.error(arg.span, format!("reversed range {lo} .. {hi}"));
                            ok = false;
                            continue;
                        }
                        uncertain.push(slot);
                    }
                    range
                }
                ArgValue::Compare(..) | ArgValue::Point(..) => {
                    self.error(
                        arg.span,
                        format!(
                            "parameter '{}' of '{name}' must be a number",
                            spec.params[slot]
                        ),
                    );
                    ok = false;
                    continue;
                }
            };
            match value {
                Some((lo, hi)) => bound[slot] = Some((lo, hi, arg.span)),
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let missing: Vec<&str> = spec
            .params
            .iter()
            .zip(&bound)
            .filter(|(_, value)| value.is_none())
            .map(|(param, _)| *param)
            .collect();
        if !missing.is_empty() {
            let n = spec.params.len();
            let diagnostic = self
                .diag(
                    call.span,
                    format!(
                        "'{name}' takes {n} parameter{}, missing {}",
                        plural(n),
                        missing.join(", ")
                    ),
                )
                .with_hint(format!("{name}({})", spec.params.join(", ")));
            self.push(diagnostic);
            return None;
        }
        let lows: Vec<f64> = bound.iter().flatten().map(|(lo, _, _)| *lo).collect();
        let highs: Vec<f64> = bound.iter().flatten().map(|(_, hi, _)| *hi).collect();
        if uncertain.is_empty() {
            return self.mf((spec.build)(&lows), call.span).map(Shaped::Type1);
        }
        self.uncertain(spec, call, &bound, &uncertain, &lows, &highs)
    }

    /// The interval set of a shape with uncertain parameters: Mendel's Gaussians with
    /// uncertain mean or sigma (the engine's constructors), and a bell with uncertain
    /// width (the wider bell above the narrower).
    fn uncertain(
        &mut self,
        spec: &ShapeSpec,
        call: &Call,
        bound: &[Option<(f64, f64, Span)>],
        uncertain: &[usize],
        lows: &[f64],
        highs: &[f64],
    ) -> Option<Shaped> {
        let uncertain_names: Vec<&str> = uncertain.iter().map(|slot| spec.params[*slot]).collect();
        let (low, high) = ((spec.build)(lows), (spec.build)(highs));
        let built = match (&low, &high, uncertain_names.as_slice()) {
            (
                Shape::Gaussian {
                    mean,
                    sigma: sigma1,
                },
                Shape::Gaussian { sigma: sigma2, .. },
                ["sigma"],
            ) => IntervalMf::gauss_uncertain_sigma(*mean, *sigma1, *sigma2),
            (
                Shape::Gaussian { mean: mean1, sigma },
                Shape::Gaussian { mean: mean2, .. },
                ["mean"],
            ) => IntervalMf::gauss_uncertain_mean(*mean1, *mean2, *sigma),
            (Shape::Bell { .. }, Shape::Bell { .. }, ["width"]) => {
                let narrow = self.mf(low, call.span)?;
                let wide = self.mf(high, call.span)?;
                IntervalMf::new(wide, narrow)
            }
            _ => {
                let slot = uncertain[uncertain.len() - 1];
                let span = bound[slot].map_or(call.span, |(_, _, span)| span);
                let message = if uncertain.len() > 1 {
                    format!(
                        "only one parameter of '{}' may be uncertain",
                        call.name.name
                    )
                } else {
                    format!(
                        "parameter '{}' of '{}' cannot be uncertain",
                        spec.params[slot], call.name.name
                    )
                };
                let diagnostic = self.diag(span, message).with_hint(
                    "uncertain parameters: the mean or the sigma of gauss, the width of gbell",
                );
                self.push(diagnostic);
                return None;
            }
        };
        match built {
            Ok(set) => Some(Shaped::Uncertain(set)),
            Err(error) => {
                self.engine_error(call.span, &error);
                None
            }
        }
    }

    /// `discrete((x, y), ...)`.
    fn discrete(&mut self, call: &Call) -> Option<Mf> {
        let mut points = Vec::with_capacity(call.args.len());
        let mut ok = true;
        for arg in &call.args {
            match (&arg.name, &arg.value) {
                (None, ArgValue::Point(x, y)) => {
                    let (x, y) = (self.finite(x, "x"), self.finite(y, "y"));
                    match (x, y) {
                        (Some(x), Some(y)) => points.push((x, y)),
                        _ => ok = false,
                    }
                }
                _ => {
                    self.push(
                        self.diag(arg.span, "expected a point `(x, y)`")
                            .with_hint("discrete((0, 0), (0.5, 1), (1, 0))"),
                    );
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        self.mf(Shape::Discrete { points }, call.span)
    }
}

/// The shape narrowed by the fractions `left` and `right` of its sides, same peak: the
/// feet of tri, trap and pimf move inward; widths and sigmas shrink (by the mean of the
/// two fractions for symmetric shapes). `None` for shapes without a width.
fn narrowed(shape: &Shape, left: f64, right: f64) -> Option<Shape> {
    let inward = |foot: f64, peak: f64, fraction: f64| {
        if foot.is_finite() {
            foot + fraction * (peak - foot)
        } else {
            foot
        }
    };
    let mean = 0.5 * (left + right);
    Some(match *shape {
        Shape::Triangle { a, b, c } => Shape::Triangle {
            a: inward(a, b, left),
            b,
            c: inward(c, b, right),
        },
        Shape::Trapezoid { a, b, c, d } => Shape::Trapezoid {
            a: inward(a, b, left),
            b,
            c,
            d: inward(d, c, right),
        },
        Shape::PiShape { a, b, c, d } => Shape::PiShape {
            a: inward(a, b, left),
            b,
            c,
            d: inward(d, c, right),
        },
        Shape::Gaussian {
            mean: centre,
            sigma,
        } => Shape::Gaussian {
            mean: centre,
            sigma: sigma * (1.0 - mean),
        },
        Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => Shape::Gaussian2 {
            mean1,
            sigma1: sigma1 * (1.0 - left),
            mean2,
            sigma2: sigma2 * (1.0 - right),
        },
        Shape::Bell {
            center,
            width,
            slope,
        } => Shape::Bell {
            center,
            width: width * (1.0 - mean),
            slope,
        },
        Shape::Cosine { center, width } => Shape::Cosine {
            center,
            width: width * (1.0 - mean),
        },
        Shape::Spike { center, width } => Shape::Spike {
            center,
            width: width * (1.0 - mean),
        },
        _ => return None,
    })
}
