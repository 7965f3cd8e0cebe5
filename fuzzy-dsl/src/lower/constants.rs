//! `let` constants, constant expressions, and numbers checked to be finite, in a range or
//! whole.

use crate::ast::{self, BinOp, Expr, File, Item, Span};
use crate::diagnostics::did_you_mean;

use super::Lowerer;

impl Lowerer<'_> {
    pub(super) fn constants_of(&mut self, file: &File, overrides: &[(&str, f64)]) {
        let lets: Vec<&ast::Let> = file
            .items
            .iter()
            .filter_map(|item| match item {
                Item::Let(binding) => Some(binding),
                _ => None,
            })
            .collect();
        for (idx, binding) in lets.iter().enumerate() {
            let name = &binding.name.name;
            if let Some((_, first)) = self.constants.get(name) {
                let diagnostic = self
                    .diag(
                        binding.name.span,
                        format!("constant '{name}' is defined twice"),
                    )
                    .with_label(*first, "first defined here");
                self.push(diagnostic);
                continue;
            }
            let value = match overrides.iter().find(|(key, _)| key == name) {
                Some((_, value)) => Some(*value),
                None => self.constant_expr(&binding.value, Some(&lets[idx + 1..])),
            };
            // A constant whose value failed is still defined, so its uses are not
            // reported a second time as unknown.
            self.constants
                .insert(name.clone(), (value.unwrap_or(f64::NAN), binding.name.span));
        }
        for (key, _) in overrides {
            if !self.constants.contains_key(*key) {
                let hint = did_you_mean(key, self.constants.keys().map(String::as_str));
                let diagnostic = self
                    .diag(Span::new(0, 0), format!("no constant '{key}' to override"))
                    .with_hint_opt(hint.or_else(|| {
                        Some(String::from(
                            "overrides replace `let` constants of the file",
                        ))
                    }));
                self.push(diagnostic);
            }
        }
    }

    /// Evaluates a constant expression. `later` are the `let`s after the one being
    /// defined, to explain a use before definition.
    fn constant_expr(&mut self, expr: &Expr, later: Option<&[&ast::Let]>) -> Option<f64> {
        match expr {
            Expr::Number(number) => Some(number.value),
            Expr::Name(ident) => {
                if let Some((value, _)) = self.constants.get(&ident.name) {
                    return Some(*value);
                }
                if let Some(binding) = later
                    .and_then(|later| later.iter().find(|binding| binding.name.name == ident.name))
                {
                    let diagnostic = self
                        .diag(
                            ident.span,
                            format!("constant '{}' is used before it is defined", ident.name),
                        )
                        .with_label(binding.name.span, "defined here");
                    self.push(diagnostic);
                    return None;
                }
                let mut candidates: Vec<&str> = self.constants.keys().map(String::as_str).collect();
                candidates.sort_unstable();
                let hint = did_you_mean(&ident.name, candidates.iter().copied());
                let message = if self.input_names.contains(&ident.name) {
                    format!(
                        "input '{}' cannot be used here: a constant is needed",
                        ident.name
                    )
                } else {
                    format!("unknown constant '{}'", ident.name)
                };
                let diagnostic = self.diag(ident.span, message).with_hint_opt(hint);
                self.push(diagnostic);
                None
            }
            Expr::Neg { operand, .. } => self.constant_expr(operand, later).map(|value| -value),
            Expr::Binary { op, lhs, rhs, span } => {
                let lhs = self.constant_expr(lhs, later);
                let rhs = self.constant_expr(rhs, later);
                let (lhs, rhs) = (lhs?, rhs?);
                if *op == BinOp::Div && rhs == 0.0 {
                    self.error(*span, "division by zero");
                    return None;
                }
                Some(match op {
                    BinOp::Add => lhs + rhs,
                    BinOp::Sub => lhs - rhs,
                    BinOp::Mul => lhs * rhs,
                    BinOp::Div => lhs / rhs,
                })
            }
        }
    }

    pub(super) fn number(&mut self, expr: &Expr) -> Option<f64> {
        self.constant_expr(expr, None)
    }

    /// A finite number.
    pub(super) fn finite(&mut self, expr: &Expr, what: &str) -> Option<f64> {
        let value = self.number(expr)?;
        if value.is_finite() {
            Some(value)
        } else {
            self.error(expr.span(), format!("{what} must be finite, got {value}"));
            None
        }
    }

    /// A number in `[lo, hi]` (or `[lo, hi)` when `open_hi`).
    pub(super) fn in_range(
        &mut self,
        expr: &Expr,
        what: &str,
        lo: f64,
        hi: f64,
        open_hi: bool,
    ) -> Option<f64> {
        let value = self.number(expr)?;
        let inside = value >= lo && if open_hi { value < hi } else { value <= hi };
        if inside {
            Some(value)
        } else {
            let close = if open_hi { ")" } else { "]" };
            self.error(
                expr.span(),
                format!("{what} {value} outside [{lo}, {hi}{close}"),
            );
            None
        }
    }

    /// A whole number in `[lo, hi]`.
    pub(super) fn count(&mut self, expr: &Expr, what: &str, lo: usize, hi: usize) -> Option<usize> {
        let value = self.number(expr)?;
        #[allow(clippy::cast_precision_loss)]
        let fits = value.fract() == 0.0 && value >= lo as f64 && value <= hi as f64;
        if fits {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            Some(value as usize)
        } else {
            self.error(
                expr.span(),
                format!("{what} must be a whole number in [{lo}, {hi}], got {value}"),
            );
            None
        }
    }
}
