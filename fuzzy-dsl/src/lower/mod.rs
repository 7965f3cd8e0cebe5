//! AST to `fuzzy_core::System`: names resolved, `let` constants evaluated, tables
//! expanded, every problem reported as a spanned diagnostic.
//!
//! Lowering goes on after an error wherever the rest still makes sense, so one run
//! reports as many problems as it can. Items may come in any order: constants first (in
//! source order, each seeing the earlier ones), then the system settings, the inputs,
//! the outputs and the rules. The engine validates again when the parts are added; its
//! errors are mapped to the span of the part that caused them.

use std::collections::HashMap;

use fuzzy_core::{BuildError, System, SystemType};

use crate::ast::{self, ArgValue, File, Item, Span, TermBody, VarBlock};
use crate::diagnostics::Diagnostic;

use settings::SystemSettings;

mod consequents;
mod constants;
mod names;
mod rules;
mod settings;
mod terms;
mod variables;

#[cfg(test)]
mod tests;

/// Lowers a parsed file to a validated system.
///
/// `overrides` replace the values of `let` constants of the same name (later constants
/// see the replaced value).
///
/// # Errors
///
/// Every problem found, each with its span.
pub fn lower(
    file: &File,
    source: &str,
    file_name: &str,
    overrides: &[(&str, f64)],
) -> Result<System, Vec<Diagnostic>> {
    let mut lowerer = Lowerer {
        source,
        file_name,
        errors: Vec::new(),
        constants: HashMap::new(),
        input_names: Vec::new(),
        output_names: Vec::new(),
    };
    let system = lowerer.file(file, overrides);
    if lowerer.errors.is_empty() {
        // `file` returns a system whenever no error was recorded.
        system.ok_or_else(|| vec![lowerer.diag(file.span, "internal error: no system built")])
    } else {
        lowerer
            .errors
            .sort_by_key(|diagnostic| diagnostic.span.start);
        Err(lowerer.errors)
    }
}

/// A value with the span it came from.
type Spanned<T> = (T, Span);

struct Lowerer<'a> {
    source: &'a str,
    file_name: &'a str,
    errors: Vec<Diagnostic>,
    /// The `let` constants defined so far, with their definitions.
    constants: HashMap<String, Spanned<f64>>,
    /// Input names by `InputId`, for linear consequents.
    input_names: Vec<String>,
    /// Output names by `OutputId`, for formulas.
    output_names: Vec<String>,
}

impl Lowerer<'_> {
    fn diag(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(self.source, self.file_name, span, message)
    }

    fn error(&mut self, span: Span, message: impl Into<String>) {
        let diagnostic = self.diag(span, message);
        self.errors.push(diagnostic);
    }

    fn push(&mut self, diagnostic: Diagnostic) {
        self.errors.push(diagnostic);
    }

    fn file(&mut self, file: &File, overrides: &[(&str, f64)]) -> Option<System> {
        self.constants_of(file, overrides);
        let systems: Vec<&ast::SystemBlock> = file
            .items
            .iter()
            .filter_map(|item| match item {
                Item::System(block) => Some(block),
                _ => None,
            })
            .collect();
        if let [first, rest @ ..] = systems.as_slice() {
            for block in rest {
                let diagnostic = self
                    .diag(block.span, "more than one system block")
                    .with_label(first.span, "the first one is here")
                    .with_hint("merge the settings into one block");
                self.push(diagnostic);
            }
        }
        let settings = systems
            .first()
            .map_or_else(SystemSettings::default, |block| self.system_settings(block));
        let inputs: Vec<&VarBlock> = file
            .items
            .iter()
            .filter_map(|item| match item {
                Item::Input(block) => Some(block),
                _ => None,
            })
            .collect();
        let outputs: Vec<&VarBlock> = file
            .items
            .iter()
            .filter_map(|item| match item {
                Item::Output(block) => Some(block),
                _ => None,
            })
            .collect();
        let kind = settings
            .kind
            .map_or_else(|| infer_kind(&inputs, &outputs), |(kind, _)| kind);
        let name = systems
            .first()
            .and_then(|block| block.name.as_ref())
            .map_or_else(
                || {
                    std::path::Path::new(self.file_name)
                        .file_stem()
                        .map_or_else(String::new, |stem| stem.to_string_lossy().into_owned())
                },
                |name| name.value.clone(),
            );
        let mut system = System::new(name, kind);
        if let Some(nan_input) = settings.nan_input {
            system.nan_input = nan_input;
        }
        self.check_unique_variables(&inputs, &outputs);
        self.input_names = inputs.iter().map(|block| block.name.name.clone()).collect();
        self.output_names = outputs
            .iter()
            .map(|block| block.name.name.clone())
            .collect();
        let n_errors = self.errors.len();
        // A variable with a reported problem is not added: the engine would only report
        // it again, less precisely.
        for block in &inputs {
            let before = self.errors.len();
            if let Some(input) = self.input(block, kind, &settings) {
                if self.errors.len() == before {
                    if let Err(error) = system.add_input(input) {
                        self.engine_error(block.name.span, &error);
                    }
                }
            }
        }
        for block in &outputs {
            let before = self.errors.len();
            if let Some(output) = self.output(block, kind, &settings) {
                if self.errors.len() == before {
                    if let Err(error) = system.add_output(output) {
                        self.engine_error(block.name.span, &error);
                    }
                }
            }
        }
        let variables_ok = self.errors.len() == n_errors;
        for item in &file.items {
            if let Item::Rules(rules) = item {
                let block = self.rules(rules, &inputs, &outputs, &settings);
                if let (Some(block), true) = (block, variables_ok) {
                    if let Err(error) = system.add_block(block) {
                        self.engine_error(rules.span, &error);
                    }
                }
            }
        }
        self.errors.is_empty().then_some(system)
    }

    /// An engine error at the span of the part that caused it.
    fn engine_error(&mut self, span: Span, error: &BuildError) {
        self.error(span, error.to_string());
    }
}

/// Interval type-2 if any term has a lower function, an uncertain parameter or an
/// interval constant; type-1 otherwise.
fn infer_kind(inputs: &[&VarBlock], outputs: &[&VarBlock]) -> SystemType {
    let is_it2 = inputs
        .iter()
        .chain(outputs)
        .flat_map(|block| &block.terms)
        .any(|term| match &term.body {
            TermBody::Mf(mf) => {
                mf.lower.is_some()
                    || mf
                        .shape
                        .args
                        .iter()
                        .any(|arg| matches!(arg.value, ArgValue::Range(..)))
            }
            TermBody::Interval { .. } => true,
            TermBody::Expr(_) | TermBody::Formula { .. } => false,
        });
    if is_it2 {
        SystemType::Interval2
    } else {
        SystemType::Type1
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
