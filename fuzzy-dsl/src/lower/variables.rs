//! Input and output blocks: unique names, ranges, their settings and terms.

use std::collections::HashMap;

use fuzzy_core::{Input, Interval, Output, OutputSet, SystemType};

use crate::ast::{Span, TermBody, VarBlock};

use super::names::{shape_names, BOOLS, OUT_OF_RANGE};
use super::settings::{SystemSettings, INPUT_KEYS, OUTPUT_KEYS};
use super::Lowerer;

impl Lowerer<'_> {
    pub(super) fn check_unique_variables(&mut self, inputs: &[&VarBlock], outputs: &[&VarBlock]) {
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for block in inputs.iter().chain(outputs) {
            if let Some(first) = seen.get(block.name.name.as_str()) {
                let diagnostic = self
                    .diag(
                        block.name.span,
                        format!("variable '{}' is defined twice", block.name.name),
                    )
                    .with_label(*first, "first defined here");
                self.push(diagnostic);
            } else {
                seen.insert(&block.name.name, block.name.span);
            }
        }
    }

    /// The range `[lo, hi]` of a variable, which must be given, finite and increasing; an
    /// output's may be a point (`[0, 0]`), which the engine accepts for Sugeno outputs
    /// (they never sample their range) and refuses, naming the output, for the others, as
    /// it does for every importer.
    fn universe(&mut self, block: &VarBlock, what: &str) -> Option<(f64, f64)> {
        let Some(range) = &block.range else {
            let diagnostic = self
                .diag(
                    block.name.span,
                    format!("{what} '{}' needs a range", block.name.name),
                )
                .with_hint(format!(
                    "write `{what} {} in [lo, hi] {{ ... }}`",
                    block.name.name
                ));
            self.push(diagnostic);
            return None;
        };
        let lo = self.finite(&range.lo, "the lower end of the range");
        let hi = self.finite(&range.hi, "the upper end of the range");
        let (lo, hi) = (lo?, hi?);
        if lo < hi || (lo == hi && what == "output") {
            Some((lo, hi))
        } else {
            self.error(
                range.span,
                format!("empty range [{lo}, {hi}]: the lower end must be below the upper end"),
            );
            None
        }
    }

    /// Checks that no term name repeats in a block.
    fn check_unique_terms(&mut self, block: &VarBlock, what: &str) {
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for term in &block.terms {
            if let Some(first) = seen.get(term.name.name.as_str()) {
                let diagnostic = self
                    .diag(
                        term.name.span,
                        format!(
                            "term '{}' of {what} '{}' is defined twice",
                            term.name.name, block.name.name
                        ),
                    )
                    .with_label(*first, "first defined here");
                self.push(diagnostic);
            } else {
                seen.insert(&term.name.name, term.name.span);
            }
        }
    }

    pub(super) fn input(
        &mut self,
        block: &VarBlock,
        kind: SystemType,
        system: &SystemSettings,
    ) -> Option<Input> {
        let range = self.universe(block, "input");
        let mut out_of_range = system.out_of_range;
        for setting in self.unique_keys(&block.settings) {
            match setting.key.name.as_str() {
                "out_of_range" => {
                    out_of_range = self.word(&setting.value, "out_of_range", OUT_OF_RANGE)
                }
                "on_nan" => {
                    let diagnostic = self
                        .diag(
                            setting.key.span,
                            "'on_nan' is a setting of the system block",
                        )
                        .with_hint("NaN inputs are handled alike for every input");
                    self.push(diagnostic);
                }
                _ => self.unknown_setting(&setting.key, "an input", INPUT_KEYS),
            }
        }
        self.check_unique_terms(block, "input");
        let owner = format!("input '{}'", block.name.name);
        let mut terms = Vec::new();
        for term in &block.terms {
            match &term.body {
                TermBody::Mf(mf) => terms.push(
                    self.mf_term(mf, kind, &owner)
                        .map(|mf| (term.name.name.clone(), mf)),
                ),
                TermBody::Expr(expr) => {
                    let diagnostic = self
                        .diag(expr.span(), "a term of an input needs a membership function, such as `tri(a, b, c)`")
                        .with_hint(format!("membership functions: {}", shape_names().join(", ")));
                    self.push(diagnostic);
                    terms.push(None);
                }
                TermBody::Interval { span, .. } => {
                    self.error(
                        *span,
                        "a term of an input needs a membership function, not an interval",
                    );
                    terms.push(None);
                }
                TermBody::Formula { span, .. } => {
                    self.error(
                        *span,
                        "a term of an input needs a membership function: formulas are TSK consequents",
                    );
                    terms.push(None);
                }
            }
        }
        let (lo, hi) = range?;
        let mut input = Input::new(block.name.name.clone(), lo, hi)
            .with_out_of_range(out_of_range.unwrap_or_default());
        for term in terms {
            let (name, mf) = term?;
            input = input.with_term(name, mf);
        }
        Some(input)
    }

    pub(super) fn output(
        &mut self,
        block: &VarBlock,
        kind: SystemType,
        system: &SystemSettings,
    ) -> Option<Output> {
        let range = self.universe(block, "output");
        self.check_unique_terms(block, "output");
        let owner = format!("output '{}'", block.name.name);
        // Every term must be of one kind: sets (Mamdani), or constants and linear
        // functions (TSK).
        let first_set = block
            .terms
            .iter()
            .find(|term| matches!(term.body, TermBody::Mf(_)));
        let first_crisp = block
            .terms
            .iter()
            .find(|term| !matches!(term.body, TermBody::Mf(_)));
        if let (Some(set), Some(crisp)) = (first_set, first_crisp) {
            let (later, earlier) = if set.span.start > crisp.span.start {
                (set, crisp)
            } else {
                (crisp, set)
            };
            let diagnostic = self
                .diag(later.name.span, format!("{owner} mixes membership functions with constants or linear functions"))
                .with_label(earlier.name.span, "this term is of the other kind")
                .with_hint("an output is either Mamdani (membership functions) or TSK (constants, linear functions)");
            self.push(diagnostic);
        }
        let is_mamdani = first_set.is_some();
        let mut terms = Vec::new();
        for term in &block.terms {
            let set = match &term.body {
                TermBody::Mf(mf) => self.mf_term(mf, kind, &owner).map(OutputSet::Set),
                TermBody::Expr(expr) => self.linear(expr).map(|(linear, uses_input)| {
                    if uses_input {
                        OutputSet::Linear(linear)
                    } else {
                        OutputSet::Constant(Interval::point(linear.constant))
                    }
                }),
                TermBody::Formula { text, span } => self.formula(text, *span, kind),
                TermBody::Interval { lo, hi, span }
                    if self.reads_input(lo) || self.reads_input(hi) =>
                {
                    self.interval_linear(lo, hi, *span, kind)
                }
                TermBody::Interval { lo, hi, span } => {
                    let lo = self.finite(lo, "the lower end");
                    let hi = self.finite(hi, "the upper end");
                    match (lo, hi) {
                        (Some(lo), Some(hi)) if lo > hi => {
                            self.error(*span, format!("reversed interval [{lo}, {hi}]"));
                            None
                        }
                        (Some(_), Some(_)) if kind == SystemType::Type1 => {
                            let diagnostic = self
                                .diag(
                                    *span,
                                    "an interval constant needs an interval type-2 system",
                                )
                                .with_hint("set `type = interval2` in the system block");
                            self.push(diagnostic);
                            None
                        }
                        (Some(lo), Some(hi)) => Some(OutputSet::Constant(Interval::new(lo, hi))),
                        _ => None,
                    }
                }
            };
            if let Some(OutputSet::Constant(constant)) = &set {
                if !(constant.lower.is_finite() && constant.upper.is_finite()) {
                    self.error(
                        term.span,
                        format!("the constant of term '{}' must be finite", term.name.name),
                    );
                    terms.push(None);
                    continue;
                }
            }
            terms.push(set.map(|set| (term.name.name.clone(), set)));
        }
        let mut defuzzify = system.defuzzify;
        let mut no_fire = system.no_fire;
        let mut lock_range = system.lock_range;
        let mut reduction = system.reduction;
        // A system-wide aggregation applies to Mamdani outputs; TSK outputs keep every
        // rule separate unless their own block says otherwise.
        let mut aggregation = if is_mamdani { system.aggregation } else { None };
        let mut defuzzify_span = None;
        for setting in self.unique_keys(&block.settings) {
            let value = &setting.value;
            match setting.key.name.as_str() {
                "defuzzify" => {
                    defuzzify = self.defuzzify(value);
                    defuzzify_span = Some(value.span());
                }
                "default" => no_fire = self.no_fire(value),
                "lock_range" => lock_range = self.word(value, "lock_range", BOOLS),
                "reduction" => reduction = self.reduction(value),
                "aggregation" => aggregation = self.aggregation(value),
                "out_of_range" | "on_nan" => {
                    let diagnostic = self
                        .diag(
                            setting.key.span,
                            format!("'{}' is not a setting of an output", setting.key.name),
                        )
                        .with_hint(format!("output settings: {}", OUTPUT_KEYS.join(", ")));
                    self.push(diagnostic);
                }
                _ => self.unknown_setting(&setting.key, "an output", OUTPUT_KEYS),
            }
        }
        let (lo, hi) = range?;
        let mut output = if is_mamdani {
            Output::new(block.name.name.clone(), lo, hi)
        } else {
            Output::sugeno(block.name.name.clone(), lo, hi)
        };
        if let Some((defuzzifier, integration)) = defuzzify {
            if defuzzifier.is_weighted() == is_mamdani && !block.terms.is_empty() {
                // Tsukamoto (monotonic sets, weighted) is checked by the engine; a
                // non-weighted defuzzifier on crisp terms is always wrong.
                if !is_mamdani {
                    let span = defuzzify_span.unwrap_or(block.name.span);
                    let diagnostic = self
                        .diag(
                            span,
                            format!(
                                "'{}' needs membership functions; {owner} has constants",
                                defuzzifier.name()
                            ),
                        )
                        .with_hint("TSK outputs use `wtaver` or `wtsum`");
                    self.push(diagnostic);
                    return None;
                }
            }
            output.defuzzifier = defuzzifier;
            if let Some(integration) = integration {
                output.integration = integration;
            }
        }
        if let Some(no_fire) = no_fire {
            output.no_fire = no_fire;
        }
        if let Some(lock_range) = lock_range {
            output.lock_range = lock_range;
        }
        if let Some(reduction) = reduction {
            output.reducer = reduction;
        }
        if let Some(aggregation) = aggregation {
            output.aggregation = aggregation;
        }
        for term in terms {
            let (name, set) = term?;
            output = output.with_term(name, set);
        }
        Some(output)
    }
}
