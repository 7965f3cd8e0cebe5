//! Consequents that are functions: `formula(...)` sets and consequents linear in the
//! inputs, type-1 and interval.

use fuzzy_core::formula::Var;
use fuzzy_core::{Formula, IntervalLinear, Linear, OutputSet, SystemType};

use crate::ast::{BinOp, Expr, Span};
use crate::diagnostics::did_you_mean;

use super::Lowerer;

impl Lowerer<'_> {
    /// A `formula(...)` consequent: names are inputs, then outputs, then `x` (the firing
    /// degree) when no variable is called `x`; then the constants `pi` and `e`.
    pub(super) fn formula(
        &mut self,
        text: &str,
        span: Span,
        kind: SystemType,
    ) -> Option<OutputSet> {
        let mut vars: Vec<(&str, Var)> = Vec::new();
        vars.extend(
            self.input_names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.as_str(), Var::Input(i))),
        );
        vars.extend(
            self.output_names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.as_str(), Var::Output(i))),
        );
        vars.push(("x", Var::Degree));
        let expr = match crate::formula::parse_formula(text, &vars) {
            Ok(expr) => expr,
            Err(e) => {
                let at = Span::new(span.start + e.range.start, span.start + e.range.end);
                let mut diagnostic = self.diag(at, e.message);
                if let Some(hint) = e.hint {
                    diagnostic = diagnostic.with_hint(hint);
                }
                self.push(diagnostic);
                return None;
            }
        };
        let mut reads_degree = false;
        expr.for_each_var(&mut |v| reads_degree |= v == Var::Degree);
        if reads_degree && kind == SystemType::Interval2 {
            self.error(
                span,
                "a formula of an interval type-2 system cannot read the firing degree 'x', an interval there",
            );
            return None;
        }
        match Formula::new(expr) {
            Ok(formula) => Some(OutputSet::Formula(formula)),
            Err(e) => {
                self.error(span, e.to_string());
                None
            }
        }
    }

    /// True when `expr` names an input (it is then a linear function, not a number).
    pub(super) fn reads_input(&self, expr: &Expr) -> bool {
        match expr {
            Expr::Number(_) => false,
            Expr::Name(ident) => self.input_names.contains(&ident.name),
            Expr::Neg { operand, .. } => self.reads_input(operand),
            Expr::Binary { lhs, rhs, .. } => self.reads_input(lhs) || self.reads_input(rhs),
        }
    }

    /// `[lower, upper]` with ends linear in the inputs: an IT2 interval linear consequent.
    pub(super) fn interval_linear(
        &mut self,
        lo: &Expr,
        hi: &Expr,
        span: Span,
        kind: SystemType,
    ) -> Option<OutputSet> {
        let lower = self.linear(lo);
        let upper = self.linear(hi);
        let ((lower, _), (upper, _)) = (lower?, upper?);
        for (end, linear) in [(lo, &lower), (hi, &upper)] {
            if !(linear.constant.is_finite() && linear.coefficients.iter().all(|c| c.is_finite())) {
                self.error(
                    end.span(),
                    "the coefficients of a linear end must be finite",
                );
                return None;
            }
        }
        if kind == SystemType::Type1 {
            let diagnostic = self
                .diag(
                    span,
                    "an interval linear consequent needs an interval type-2 system",
                )
                .with_hint("set `type = interval2` in the system block");
            self.push(diagnostic);
            return None;
        }
        Some(OutputSet::IntervalLinear(IntervalLinear { lower, upper }))
    }

    /// A linear function of the inputs, with whether it reads any input (a number reads
    /// none).
    pub(super) fn linear(&mut self, expr: &Expr) -> Option<(Linear, bool)> {
        let n_inputs = self.input_names.len();
        let mut uses_input = false;
        let (coefficients, constant) = self.linear_at(expr, &mut uses_input)?;
        debug_assert_eq!(coefficients.len(), n_inputs);
        Some((
            Linear {
                coefficients,
                constant,
            },
            uses_input,
        ))
    }

    fn linear_at(&mut self, expr: &Expr, uses_input: &mut bool) -> Option<(Vec<f64>, f64)> {
        let n_inputs = self.input_names.len();
        match expr {
            Expr::Number(number) => Some((vec![0.0; n_inputs], number.value)),
            Expr::Name(ident) => {
                if let Some(idx) = self.input_names.iter().position(|name| *name == ident.name) {
                    if self.constants.contains_key(&ident.name) {
                        self.error(
                            ident.span,
                            format!("'{}' is both an input and a constant", ident.name),
                        );
                        return None;
                    }
                    *uses_input = true;
                    let mut coefficients = vec![0.0; n_inputs];
                    coefficients[idx] = 1.0;
                    return Some((coefficients, 0.0));
                }
                if let Some((value, _)) = self.constants.get(&ident.name) {
                    return Some((vec![0.0; n_inputs], *value));
                }
                let mut candidates: Vec<&str> = self
                    .constants
                    .keys()
                    .map(String::as_str)
                    .chain(self.input_names.iter().map(String::as_str))
                    .collect();
                candidates.sort_unstable();
                let hint = did_you_mean(&ident.name, candidates.iter().copied());
                let diagnostic = self
                    .diag(
                        ident.span,
                        format!("unknown name '{}': not an input or a constant", ident.name),
                    )
                    .with_hint_opt(hint);
                self.push(diagnostic);
                None
            }
            Expr::Neg { operand, .. } => {
                let (coefficients, constant) = self.linear_at(operand, uses_input)?;
                Some((coefficients.into_iter().map(|c| -c).collect(), -constant))
            }
            Expr::Binary { op, lhs, rhs, span } => {
                let left = self.linear_at(lhs, uses_input);
                let right = self.linear_at(rhs, uses_input);
                let ((lc, lk), (rc, rk)) = (left?, right?);
                let is_const = |c: &[f64]| c.iter().all(|c| *c == 0.0);
                match op {
                    BinOp::Add | BinOp::Sub => {
                        let sign = if *op == BinOp::Add { 1.0 } else { -1.0 };
                        let coefficients = lc.iter().zip(&rc).map(|(l, r)| l + sign * r).collect();
                        Some((coefficients, lk + sign * rk))
                    }
                    BinOp::Mul if is_const(&lc) => {
                        Some((rc.iter().map(|c| c * lk).collect(), lk * rk))
                    }
                    BinOp::Mul if is_const(&rc) => {
                        Some((lc.iter().map(|c| c * rk).collect(), lk * rk))
                    }
                    BinOp::Div if is_const(&rc) => {
                        if rk == 0.0 {
                            self.error(*span, "division by zero");
                            return None;
                        }
                        Some((lc.iter().map(|c| c / rk).collect(), lk / rk))
                    }
                    _ => {
                        let diagnostic = self.diag(*span, "not linear in the inputs").with_hint(
                            "a consequent may multiply or divide inputs by constants only",
                        );
                        self.push(diagnostic);
                        None
                    }
                }
            }
        }
    }
}
