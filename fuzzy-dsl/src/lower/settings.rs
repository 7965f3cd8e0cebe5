//! The settings of the `system`, input and output blocks: keys checked, words looked up,
//! and the calls of activation, type reduction, defuzzification and the no-fire policy.

use std::collections::HashMap;

use fuzzy_core::{
    Activation, Comparison, Defuzzifier, Integration, NanInput, NoFire, OutOfRange, SNorm,
    SamplePoints, SystemType, TNorm, TypeReducer,
};

use crate::ast::{self, ArgValue, Expr, Ident, Setting, Span, Value};
use crate::diagnostics::did_you_mean;
use crate::formats::common::{all_names, lookup, Names};

use super::names::{
    comparison, listed, BOOLS, DEFUZZIFIERS, NAN_INPUT, OUT_OF_RANGE, REDUCERS, SNORMS, TNORMS,
    TYPES,
};
use super::{plural, Lowerer, Spanned};

/// The settings of the `system` block, each with the span of its value.
#[derive(Default)]
pub(super) struct SystemSettings {
    pub(super) kind: Option<Spanned<SystemType>>,
    pub(super) and: Option<TNorm>,
    pub(super) or: Option<SNorm>,
    pub(super) implication: Option<TNorm>,
    pub(super) aggregation: Option<Option<SNorm>>,
    pub(super) activation: Option<Spanned<Activation>>,
    pub(super) reduction: Option<TypeReducer>,
    pub(super) defuzzify: Option<(Defuzzifier, Option<Integration>)>,
    pub(super) no_fire: Option<NoFire>,
    pub(super) lock_range: Option<bool>,
    pub(super) out_of_range: Option<OutOfRange>,
    pub(super) nan_input: Option<NanInput>,
}

const SYSTEM_KEYS: &[&str] = &[
    "type",
    "and",
    "or",
    "implication",
    "aggregation",
    "activation",
    "reduction",
    "defuzzify",
    "default",
    "lock_range",
    "out_of_range",
    "on_nan",
];
pub(super) const INPUT_KEYS: &[&str] = &["out_of_range"];
pub(super) const OUTPUT_KEYS: &[&str] = &[
    "defuzzify",
    "default",
    "lock_range",
    "reduction",
    "aggregation",
];

impl Lowerer<'_> {
    /// The word of a setting such as `and = prod`, checked against `table`.
    pub(super) fn word<T: Copy>(
        &mut self,
        value: &Value,
        key: &str,
        table: &Names<T>,
    ) -> Option<T> {
        self.word_or(value, key, table, &[])
    }

    /// As [`Self::word`]; `others` are further accepted forms (handled by the caller),
    /// listed in messages.
    fn word_or<T: Copy>(
        &mut self,
        value: &Value,
        key: &str,
        table: &Names<T>,
        others: &[&str],
    ) -> Option<T> {
        let mut expected = listed(table);
        for other in others {
            expected.push_str(", ");
            expected.push_str(other);
        }
        let (word, span) = match value {
            Value::Expr(Expr::Name(ident)) => (ident.name.as_str(), ident.span),
            Value::Call(call) => {
                let diagnostic = self
                    .diag(
                        call.span,
                        format!("'{}' takes no arguments here", call.name.name),
                    )
                    .with_hint(format!("expected one of {expected}"));
                self.push(diagnostic);
                return None;
            }
            Value::Expr(expr) => {
                let diagnostic = self
                    .diag(
                        expr.span(),
                        format!("expected a word for '{key}', found a number"),
                    )
                    .with_hint(format!("expected one of {expected}"));
                self.push(diagnostic);
                return None;
            }
        };
        if let Some(value) = lookup(table, word) {
            return Some(value);
        }
        let hint = did_you_mean(word, all_names(table));
        let diagnostic = self
            .diag(
                span,
                format!("unknown value '{word}' for '{key}': expected one of {expected}"),
            )
            .with_hint_opt(hint);
        self.push(diagnostic);
        None
    }

    /// Checks that no key repeats, reporting the repeats.
    pub(super) fn unique_keys<'s>(&mut self, settings: &'s [Setting]) -> Vec<&'s Setting> {
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut unique = Vec::new();
        for setting in settings {
            if let Some(first) = seen.get(setting.key.name.as_str()) {
                let diagnostic = self
                    .diag(
                        setting.key.span,
                        format!("setting '{}' is given twice", setting.key.name),
                    )
                    .with_label(*first, "first given here");
                self.push(diagnostic);
            } else {
                seen.insert(&setting.key.name, setting.key.span);
                unique.push(setting);
            }
        }
        unique
    }

    pub(super) fn unknown_setting(&mut self, key: &Ident, block: &str, allowed: &[&str]) {
        let hint = did_you_mean(&key.name, allowed.iter().copied());
        let diagnostic = self
            .diag(
                key.span,
                format!(
                    "unknown setting '{}' of {block}: expected one of {}",
                    key.name,
                    allowed.join(", ")
                ),
            )
            .with_hint_opt(hint);
        self.push(diagnostic);
    }

    pub(super) fn system_settings(&mut self, block: &ast::SystemBlock) -> SystemSettings {
        let mut settings = SystemSettings::default();
        for setting in self.unique_keys(&block.settings) {
            let value = &setting.value;
            let key = setting.key.name.as_str();
            match key {
                "type" => {
                    settings.kind = self
                        .word(value, key, TYPES)
                        .map(|kind| (kind, value.span()))
                }
                "and" => settings.and = self.word(value, key, TNORMS),
                "or" => settings.or = self.word(value, key, SNORMS),
                "implication" => settings.implication = self.word(value, key, TNORMS),
                "aggregation" => settings.aggregation = self.aggregation(value),
                "activation" => {
                    settings.activation = self
                        .activation(value)
                        .map(|activation| (activation, value.span()))
                }
                "reduction" => settings.reduction = self.reduction(value),
                "defuzzify" => settings.defuzzify = self.defuzzify(value),
                "default" => settings.no_fire = self.no_fire(value),
                "lock_range" => settings.lock_range = self.word(value, key, BOOLS),
                "out_of_range" => settings.out_of_range = self.word(value, key, OUT_OF_RANGE),
                "on_nan" => settings.nan_input = self.word(value, key, NAN_INPUT),
                _ => self.unknown_setting(&setting.key, "the system", SYSTEM_KEYS),
            }
        }
        settings
    }

    pub(super) fn aggregation(&mut self, value: &Value) -> Option<Option<SNorm>> {
        if let Value::Expr(Expr::Name(ident)) = value {
            if ident.name == "none" {
                return Some(None);
            }
        }
        let mut table: Vec<(&[&str], Option<SNorm>)> = SNORMS
            .iter()
            .map(|(names, norm)| (*names, Some(*norm)))
            .collect();
        table.push((&["none"], None));
        self.word(value, "aggregation", &table)
    }

    /// `general`, `proportional`, `threshold(>= 0.1)`, `first(n, threshold)`,
    /// `last(n, threshold)`, `highest(n)`, `lowest(n)`.
    fn activation(&mut self, value: &Value) -> Option<Activation> {
        const NAMES: &Names<()> = &[
            (&["general"], ()),
            (&["proportional"], ()),
            (&["threshold"], ()),
            (&["first"], ()),
            (&["last"], ()),
            (&["highest"], ()),
            (&["lowest"], ()),
        ];
        let (name, args, span) = match value {
            Value::Expr(Expr::Name(ident)) => (ident.name.as_str(), &[][..], ident.span),
            Value::Call(call) => (
                call.name.name.as_str(),
                call.args.as_slice(),
                call.name.span,
            ),
            Value::Expr(expr) => {
                self.error(
                    expr.span(),
                    format!("expected an activation method: one of {}", listed(NAMES)),
                );
                return None;
            }
        };
        let span_all = value.span();
        match name {
            "general" | "proportional" => {
                self.args(span_all, name, args, &[])?;
                Some(if name == "general" {
                    Activation::General
                } else {
                    Activation::Proportional
                })
            }
            "threshold" => {
                // `threshold(>= 0.1)`, or `threshold(0.1)` meaning `>=`.
                let [arg] = args else {
                    self.error(
                        span_all,
                        "threshold takes one argument, such as `threshold(>= 0.1)`",
                    );
                    return None;
                };
                let (comparison, bound) = match &arg.value {
                    ArgValue::Compare(op, bound) => (comparison(*op), bound),
                    ArgValue::Expr(bound) => (Comparison::GreaterOrEqual, bound),
                    _ => {
                        self.error(arg.span, "expected a comparison such as `>= 0.1`");
                        return None;
                    }
                };
                let threshold = self.finite(bound, "the threshold")?;
                Some(Activation::Threshold {
                    comparison,
                    threshold,
                })
            }
            "first" | "last" => {
                let values = self.args(
                    span_all,
                    name,
                    args,
                    &[("count", Some(1.0)), ("threshold", Some(0.0))],
                )?;
                let count = self.count_value(values[0], "the count")?;
                let threshold = values[1].0;
                if !threshold.is_finite() {
                    self.error(values[1].1, "the threshold must be finite");
                    return None;
                }
                Some(if name == "first" {
                    Activation::First { count, threshold }
                } else {
                    Activation::Last { count, threshold }
                })
            }
            "highest" | "lowest" => {
                let values = self.args(span_all, name, args, &[("count", Some(1.0))])?;
                let count = self.count_value(values[0], "the count")?;
                Some(if name == "highest" {
                    Activation::Highest { count }
                } else {
                    Activation::Lowest { count }
                })
            }
            _ => {
                let hint = did_you_mean(name, all_names(NAMES));
                let diagnostic = self
                    .diag(
                        span,
                        format!(
                            "unknown activation '{name}': expected one of {}",
                            listed(NAMES)
                        ),
                    )
                    .with_hint_opt(hint);
                self.push(diagnostic);
                None
            }
        }
    }

    fn count_value(&mut self, (value, span): Spanned<f64>, what: &str) -> Option<usize> {
        if value.fract() == 0.0 && (1.0..=1e9).contains(&value) {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            Some(value as usize)
        } else {
            self.error(
                span,
                format!("{what} must be a whole number of at least 1, got {value}"),
            );
            None
        }
    }

    /// Binds the arguments of a setting call to `params` (name, default), positional or
    /// named, each a constant number.
    fn args(
        &mut self,
        span: Span,
        function: &str,
        args: &[ast::Arg],
        params: &[(&str, Option<f64>)],
    ) -> Option<Vec<Spanned<f64>>> {
        let mut bound: Vec<Option<Spanned<f64>>> = vec![None; params.len()];
        let mut ok = true;
        let names: Vec<&str> = params.iter().map(|(name, _)| *name).collect();
        for (position, arg) in args.iter().enumerate() {
            let slot = match &arg.name {
                Some(name) => match names.iter().position(|param| *param == name.name) {
                    Some(slot) => slot,
                    None => {
                        let hint = did_you_mean(&name.name, names.iter().copied());
                        let listed = if names.is_empty() {
                            String::from("none")
                        } else {
                            names.join(", ")
                        };
                        let diagnostic = self
                            .diag(name.span, format!("'{function}' has no parameter '{}': its parameters are {listed}", name.name))
                            .with_hint_opt(hint);
                        self.push(diagnostic);
                        ok = false;
                        continue;
                    }
                },
                None if position < params.len() => position,
                None => {
                    self.error(
                        arg.span,
                        format!(
                            "'{function}' takes at most {} argument{}",
                            params.len(),
                            plural(params.len())
                        ),
                    );
                    ok = false;
                    continue;
                }
            };
            if bound[slot].is_some() {
                self.error(
                    arg.span,
                    format!("parameter '{}' of '{function}' is given twice", names[slot]),
                );
                ok = false;
                continue;
            }
            let ArgValue::Expr(expr) = &arg.value else {
                self.error(
                    arg.span,
                    format!(
                        "parameter '{}' of '{function}' must be a number",
                        names[slot]
                    ),
                );
                ok = false;
                continue;
            };
            match self.number(expr) {
                Some(value) => bound[slot] = Some((value, expr.span())),
                None => ok = false,
            }
        }
        let mut values = Vec::with_capacity(params.len());
        for (slot, (name, default)) in params.iter().enumerate() {
            match (bound[slot], default) {
                (Some(value), _) => values.push(value),
                (None, Some(default)) => values.push((*default, span)),
                (None, None) => {
                    if ok {
                        self.error(span, format!("'{function}' needs the parameter '{name}'"));
                    }
                    ok = false;
                }
            }
        }
        ok.then_some(values)
    }

    /// `km`, `ekm`, ..., `bmm(beta)`, `bmm(m, n)`, `bmm(m = .., n = ..)`, and `lbmm(...)`
    /// with the same arguments.
    pub(super) fn reduction(&mut self, value: &Value) -> Option<TypeReducer> {
        match value {
            Value::Call(call) if call.name.name == "bmm" || call.name.name == "lbmm" => {
                let lbmm = call.name.name == "lbmm";
                let make = |m: f64, n: f64| {
                    if lbmm {
                        TypeReducer::Lbmm { m, n }
                    } else {
                        TypeReducer::Bmm { m, n }
                    }
                };
                let has_named = call.args.iter().any(|arg| arg.name.is_some());
                if call.args.len() == 1 && !has_named {
                    // The paper's BMM(beta): beta weighs the lower firing grades.
                    let ArgValue::Expr(expr) = &call.args[0].value else {
                        self.error(call.args[0].span, "bmm's beta must be a number");
                        return None;
                    };
                    let beta = self.finite(expr, "beta")?;
                    return Some(make(beta, 1.0 - beta));
                }
                if call.args.len() == 1
                    && call.args[0]
                        .name
                        .as_ref()
                        .is_some_and(|name| name.name == "beta")
                {
                    let ArgValue::Expr(expr) = &call.args[0].value else {
                        self.error(call.args[0].span, "bmm's beta must be a number");
                        return None;
                    };
                    let beta = self.finite(expr, "beta")?;
                    return Some(make(beta, 1.0 - beta));
                }
                let values =
                    self.args(call.span, "bmm", &call.args, &[("m", None), ("n", None)])?;
                for (value, span) in &values {
                    if !value.is_finite() {
                        self.error(*span, "bmm weights must be finite");
                        return None;
                    }
                }
                Some(make(values[0].0, values[1].0))
            }
            Value::Expr(Expr::Name(ident)) if ident.name == "bmm" || ident.name == "lbmm" => {
                let name = &ident.name;
                self.push(
                    self.diag(ident.span, format!("{name} needs its weights"))
                        .with_hint(format!("write `{name}(beta)` or `{name}(m, n)`")),
                );
                None
            }
            _ => self.word_or(
                value,
                "reduction",
                REDUCERS,
                &["bmm(beta)", "bmm(m, n)", "lbmm(beta)", "lbmm(m, n)"],
            ),
        }
    }

    /// `centroid`, `centroid(resolution = 1001, points = midpoints)`,
    /// `centroid(exact, resolution = 1001)`, `bisector(...)`, `mom`, ..., `wtaver`.
    pub(super) fn defuzzify(
        &mut self,
        value: &Value,
    ) -> Option<(Defuzzifier, Option<Integration>)> {
        let (name, call) = match value {
            Value::Expr(Expr::Name(ident)) => (ident, None),
            Value::Call(call) => (&call.name, Some(call)),
            Value::Expr(expr) => {
                self.error(
                    expr.span(),
                    format!("expected a defuzzifier: one of {}", listed(DEFUZZIFIERS)),
                );
                return None;
            }
        };
        let defuzzifier = self.word(
            &Value::Expr(Expr::Name(name.clone())),
            "defuzzify",
            DEFUZZIFIERS,
        )?;
        let Some(call) = call else {
            return Some((defuzzifier, None));
        };
        // Weighted defuzzifiers integrate nothing, but take the arguments too, so that
        // any system (an imported one keeps its file's resolution) can be written.
        let mut resolution = None;
        let mut points = SamplePoints::Endpoints;
        let mut exact = false;
        let mut ok = true;
        for arg in &call.args {
            match (&arg.name, &arg.value) {
                (None, ArgValue::Expr(Expr::Name(word))) if word.name == "exact" => exact = true,
                (Some(key), ArgValue::Expr(expr)) if key.name == "resolution" => {
                    resolution = self.count(
                        expr,
                        "the resolution",
                        2,
                        fuzzy_core::defuzz::MAX_RESOLUTION,
                    );
                    ok &= resolution.is_some();
                }
                (None, ArgValue::Expr(expr)) if !matches!(expr, Expr::Name(_)) => {
                    resolution = self.count(
                        expr,
                        "the resolution",
                        2,
                        fuzzy_core::defuzz::MAX_RESOLUTION,
                    );
                    ok &= resolution.is_some();
                }
                (Some(key), ArgValue::Expr(expr)) if key.name == "points" => {
                    let table: &[(&[&str], SamplePoints)] = &[
                        (&["endpoints"], SamplePoints::Endpoints),
                        (&["midpoints"], SamplePoints::Midpoints),
                    ];
                    match self.word(&Value::Expr(expr.clone()), "points", table) {
                        Some(found) => points = found,
                        None => ok = false,
                    }
                }
                _ => {
                    let diagnostic = self
                        .diag(arg.span, format!("unknown argument of '{}'", name.name))
                        .with_hint("expected `resolution = N`, `points = endpoints` or `midpoints`, or `exact`");
                    self.push(diagnostic);
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        let resolution = resolution.unwrap_or_else(|| Integration::default().resolution());
        let integration = if exact {
            Integration::Exact {
                fallback: resolution,
            }
        } else {
            Integration::Sampled { resolution, points }
        };
        Some((defuzzifier, Some(integration)))
    }

    /// `nan`, `mid`, `previous`, `error` or a number.
    pub(super) fn no_fire(&mut self, value: &Value) -> Option<NoFire> {
        const WORDS: &[(&[&str], NoFire)] = &[
            (&["mid", "midrange"], NoFire::MidRange),
            (&["previous"], NoFire::Previous),
            (&["error"], NoFire::Error),
        ];
        match value {
            Value::Expr(Expr::Number(number)) if number.value.is_nan() => Some(NoFire::Nan),
            Value::Expr(Expr::Name(ident)) if !self.constants.contains_key(&ident.name) => {
                self.word_or(value, "default", WORDS, &["nan", "a number"])
            }
            Value::Expr(expr) => {
                let value = self.finite(expr, "the default")?;
                Some(NoFire::Value(value))
            }
            Value::Call(call) => {
                self.error(call.span, "expected nan, mid, previous, error or a number");
                None
            }
        }
    }
}
