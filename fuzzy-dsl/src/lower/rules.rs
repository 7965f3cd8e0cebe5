//! Rule blocks and tables: names of variables and terms resolved, hedges and
//! comparisons read, one rule per table cell.

use std::collections::HashMap;

use fuzzy_core::{Activation, Consequent, Hedge, InputId, OutputId, RuleBlock, SystemType, TermId};

use crate::ast::{self, Ident, Span, VarBlock};
use crate::diagnostics::did_you_mean;
use crate::formats::common::lookup;

use super::names::HEDGES;
use super::settings::SystemSettings;
use super::{plural, Lowerer};

impl Lowerer<'_> {
    pub(super) fn rules(
        &mut self,
        rules: &ast::RulesBlock,
        inputs: &[&VarBlock],
        outputs: &[&VarBlock],
        settings: &SystemSettings,
    ) -> Option<RuleBlock> {
        let mut block = RuleBlock::default();
        if let Some(name) = &rules.name {
            block.name.clone_from(&name.value);
        }
        if let Some(and) = settings.and {
            block.and = and;
        }
        if let Some(or) = settings.or {
            block.or = or;
        }
        if let Some(implication) = settings.implication {
            block.implication = implication;
        }
        if let Some((activation, span)) = settings.activation {
            let kind = settings.kind.map(|(kind, _)| kind);
            if activation == Activation::Proportional && kind == Some(SystemType::Interval2) {
                self.error(
                    span,
                    "proportional activation is defined for type-1 systems only",
                );
            }
            block.activation = activation;
        }
        let resolver = Resolver { inputs, outputs };
        let mut ok = true;
        for entry in &rules.entries {
            match entry {
                ast::RuleEntry::Rule(rule) => match self.rule(rule, &resolver) {
                    Some(rule) => block.rules.push(rule),
                    None => ok = false,
                },
                ast::RuleEntry::Table(table) => match self.table(table, &resolver) {
                    Some(rules) => block.rules.extend(rules),
                    None => ok = false,
                },
            }
        }
        ok.then_some(block)
    }

    fn rule(&mut self, rule: &ast::Rule, resolver: &Resolver<'_>) -> Option<fuzzy_core::Rule> {
        let antecedent = self.antecedent(&rule.antecedent, resolver);
        let mut consequents = Vec::new();
        let mut ok = true;
        for proposition in &rule.consequents {
            match self.consequent(proposition, resolver) {
                Some(consequent) => consequents.push(consequent),
                None => ok = false,
            }
        }
        let weight = match &rule.weight {
            Some(expr) => self.in_range(expr, "weight", 0.0, 1.0, false),
            None => Some(1.0),
        };
        let (antecedent, weight) = (antecedent?, weight?);
        ok.then(|| fuzzy_core::Rule::new(antecedent, consequents).with_weight(weight))
    }

    fn antecedent(
        &mut self,
        antecedent: &ast::Antecedent,
        resolver: &Resolver<'_>,
    ) -> Option<fuzzy_core::Antecedent> {
        match antecedent {
            ast::Antecedent::Is(proposition) => {
                let hedges = self.hedges(&proposition.hedges);
                let input = resolver.input(self, &proposition.var);
                let (input, term) = input.and_then(|input| {
                    let term = resolver.input_term(self, input, &proposition.term)?;
                    Some((input, term))
                })?;
                Some(fuzzy_core::Antecedent::is_hedged(input, term, hedges?))
            }
            ast::Antecedent::And(lhs, rhs, _) => {
                let (lhs, rhs) = (
                    self.antecedent(lhs, resolver),
                    self.antecedent(rhs, resolver),
                );
                Some(lhs?.and(rhs?))
            }
            ast::Antecedent::Or(lhs, rhs, _) => {
                let (lhs, rhs) = (
                    self.antecedent(lhs, resolver),
                    self.antecedent(rhs, resolver),
                );
                Some(lhs?.or(rhs?))
            }
            ast::Antecedent::Not(inner, _) => self
                .antecedent(inner, resolver)
                .map(fuzzy_core::Antecedent::not),
        }
    }

    fn consequent(
        &mut self,
        proposition: &ast::Proposition,
        resolver: &Resolver<'_>,
    ) -> Option<Consequent> {
        let hedges = self.hedges(&proposition.hedges);
        let output = resolver.output(self, &proposition.var)?;
        let term = resolver.output_term(self, output, &proposition.term)?;
        Some(Consequent {
            output,
            term,
            hedges: hedges?,
        })
    }

    fn hedges(&mut self, hedges: &[Ident]) -> Option<Vec<Hedge>> {
        let mut out = Vec::with_capacity(hedges.len());
        for hedge in hedges {
            match lookup(HEDGES, &hedge.name) {
                Some(found) => out.push(found),
                None => {
                    self.error(hedge.span, format!("unknown hedge '{}'", hedge.name));
                    return None;
                }
            }
        }
        Some(out)
    }

    /// One rule per non-empty cell: `if ROW is row and COLUMN is column then OUT is cell`.
    fn table(
        &mut self,
        table: &ast::Table,
        resolver: &Resolver<'_>,
    ) -> Option<Vec<fuzzy_core::Rule>> {
        let output = resolver.output(self, &table.output);
        let row_var = resolver.input(self, &table.row_var);
        let column_var = resolver.input(self, &table.column_var);
        let (output, row_var, column_var) = (output?, row_var?, column_var?);
        if row_var == column_var {
            let diagnostic = self
                .diag(
                    table.column_var.span,
                    format!(
                        "the rows and the columns are both '{}'",
                        table.column_var.name
                    ),
                )
                .with_label(table.row_var.span, "rows");
            self.push(diagnostic);
            return None;
        }
        let mut ok = true;
        if table.columns.is_empty() {
            self.push(
                self.diag(table.span, "a table needs a header line of column labels")
                    .with_hint(format!(
                        "the first line names the terms of '{}' for the columns",
                        table.column_var.name
                    )),
            );
            return None;
        }
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut columns = Vec::with_capacity(table.columns.len());
        for column in &table.columns {
            if let Some(first) = seen.insert(&column.name, column.span) {
                let diagnostic = self
                    .diag(
                        column.span,
                        format!("column '{}' appears twice", column.name),
                    )
                    .with_label(first, "first here");
                self.push(diagnostic);
                ok = false;
            }
            columns.push(resolver.input_term(self, column_var, column));
        }
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut rules = Vec::new();
        for row in &table.rows {
            if let Some(first) = seen.insert(&row.label.name, row.label.span) {
                let diagnostic = self
                    .diag(
                        row.label.span,
                        format!("row '{}' appears twice", row.label.name),
                    )
                    .with_label(first, "first here");
                self.push(diagnostic);
                ok = false;
            }
            let row_term = resolver.input_term(self, row_var, &row.label);
            if row.cells.len() != table.columns.len() {
                let n = table.columns.len();
                let diagnostic = self
                    .diag(
                        row.span,
                        format!(
                            "row '{}' has {} cell{} for {n} column{}",
                            row.label.name,
                            row.cells.len(),
                            plural(row.cells.len()),
                            plural(n)
                        ),
                    )
                    .with_label(
                        table.columns[0].span.to(table.columns[n - 1].span),
                        "the columns",
                    )
                    .with_hint("write `-` for a cell without a rule");
                self.push(diagnostic);
                ok = false;
                continue;
            }
            for (cell, column_term) in row.cells.iter().zip(&columns) {
                let Some(term) = &cell.term else { continue };
                let output_term = resolver.output_term(self, output, term);
                if let (Some(row_term), Some(column_term), Some(output_term)) =
                    (row_term, *column_term, output_term)
                {
                    let antecedent = fuzzy_core::Antecedent::is(row_var, row_term)
                        .and(fuzzy_core::Antecedent::is(column_var, column_term));
                    rules.push(fuzzy_core::Rule::new(
                        antecedent,
                        vec![Consequent::new(output, output_term)],
                    ));
                } else {
                    ok = false;
                }
            }
            ok &= row_term.is_some();
        }
        ok &= columns.iter().all(Option::is_some);
        ok.then_some(rules)
    }
}

/// Name resolution for rules, by the order of the variable blocks (which is the order
/// of the ids once the variables are added).
struct Resolver<'a> {
    inputs: &'a [&'a VarBlock],
    outputs: &'a [&'a VarBlock],
}

impl Resolver<'_> {
    fn input(&self, lowerer: &mut Lowerer<'_>, name: &Ident) -> Option<InputId> {
        variable_of(lowerer, name, self.inputs, self.outputs, "input", "output").map(InputId)
    }

    fn output(&self, lowerer: &mut Lowerer<'_>, name: &Ident) -> Option<OutputId> {
        variable_of(lowerer, name, self.outputs, self.inputs, "output", "input").map(OutputId)
    }

    fn input_term(
        &self,
        lowerer: &mut Lowerer<'_>,
        input: InputId,
        name: &Ident,
    ) -> Option<TermId> {
        term_of(lowerer, self.inputs[input.0], "input", name)
    }

    fn output_term(
        &self,
        lowerer: &mut Lowerer<'_>,
        output: OutputId,
        name: &Ident,
    ) -> Option<TermId> {
        term_of(lowerer, self.outputs[output.0], "output", name)
    }
}

/// The index of the `kind` variable `name` among `blocks`; else a diagnostic, naming the
/// variable of the `other_kind` (`others`) if it is one.
fn variable_of(
    lowerer: &mut Lowerer<'_>,
    name: &Ident,
    blocks: &[&VarBlock],
    others: &[&VarBlock],
    kind: &str,
    other_kind: &str,
) -> Option<usize> {
    if let Some(idx) = blocks.iter().position(|block| block.name.name == name.name) {
        return Some(idx);
    }
    if let Some(block) = others.iter().find(|block| block.name.name == name.name) {
        let diagnostic = lowerer
            .diag(
                name.span,
                format!("'{}' is an {other_kind}, not an {kind}", name.name),
            )
            .with_label(block.name.span, "defined here")
            .with_hint("conditions test inputs; conclusions set outputs");
        lowerer.push(diagnostic);
        return None;
    }
    let hint = did_you_mean(
        &name.name,
        blocks.iter().map(|block| block.name.name.as_str()),
    );
    let diagnostic = lowerer
        .diag(name.span, format!("unknown {kind} '{}'", name.name))
        .with_hint_opt(hint);
    lowerer.push(diagnostic);
    None
}

fn term_of(
    lowerer: &mut Lowerer<'_>,
    block: &VarBlock,
    what: &str,
    name: &Ident,
) -> Option<TermId> {
    if let Some(idx) = block
        .terms
        .iter()
        .position(|term| term.name.name == name.name)
    {
        return Some(TermId(idx));
    }
    let hint = did_you_mean(
        &name.name,
        block.terms.iter().map(|term| term.name.name.as_str()),
    );
    let terms: Vec<&str> = block
        .terms
        .iter()
        .map(|term| term.name.name.as_str())
        .collect();
    let hint = hint.or_else(|| {
        (!terms.is_empty()).then(|| {
            format!(
                "the terms of '{}' are {}",
                block.name.name,
                terms.join(", ")
            )
        })
    });
    let diagnostic = lowerer
        .diag(
            name.span,
            format!(
                "unknown term '{}' of {what} '{}'",
                name.name, block.name.name
            ),
        )
        .with_hint_opt(hint);
    lowerer.push(diagnostic);
    None
}
