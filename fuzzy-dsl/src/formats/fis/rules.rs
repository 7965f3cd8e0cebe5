//! The `[Rules]` section of a `.fis` file: each line's term indices, weight and
//! connection read into a rule.

use fuzzy_core::{
    Activation, Antecedent, Consequent, Hedge, InputId, OutputId, OutputMethod, Rule, RuleBlock,
    System, TermId,
};

use crate::diagnostics::Diagnostic;
use crate::formats::common::{parse_number, Line};

use super::reader::{Reader, Settings};
use super::rule_index::{check_term, connection, decode_index, term_indices};

impl<'a> Reader<'_, 'a> {
    pub(super) fn rules(
        &self,
        system: &System,
        settings: &Settings,
    ) -> Result<RuleBlock, Diagnostic> {
        let mut block = RuleBlock {
            name: String::new(),
            and: settings.and,
            or: settings.or,
            implication: settings.implication,
            activation: Activation::General,
            rules: Vec::new(),
        };
        let Some(section) = self.ini.section("Rules") else {
            return Ok(block);
        };
        let n_inputs = system.inputs().len();
        let n_outputs = system.outputs().len();
        for line in &section.raw {
            let text = line.text.trim();
            let Some(rule) = self.rule(system, line, text, n_inputs, n_outputs)? else {
                continue;
            };
            block.rules.push(rule);
        }
        Ok(block)
    }

    /// One rule line; `None` for a rule that concludes nothing.
    fn rule(
        &self,
        system: &System,
        line: &Line<'_>,
        text: &str,
        n_inputs: usize,
        n_outputs: usize,
    ) -> Result<Option<Rule>, Diagnostic> {
        let expected = "expected a rule 'INPUTS, OUTPUTS (WEIGHT) : CONNECTION'";
        let open = text
            .find('(')
            .ok_or_else(|| self.err(line.span_of(text), expected))?;
        let close = text[open..].find(')').map(|c| open + c).ok_or_else(|| {
            self.err(line.span_of(&text[open..]), "expected ')' after the weight")
        })?;
        let colon = text[close..].find(':').map(|c| close + c).ok_or_else(|| {
            self.err(
                line.span_of(&text[close..]),
                "expected ': CONNECTION' after the weight",
            )
        })?;
        let indices = &text[..open];
        let (antecedent_text, consequent_text) = match indices.find(',') {
            Some(comma) => (&indices[..comma], &indices[comma + 1..]),
            None => {
                // MATLAB also accepts the indices without a comma.
                let mut split = 0;
                let mut count = 0;
                for (idx, c) in indices.char_indices() {
                    if !c.is_whitespace()
                        && (idx == 0 || indices[..idx].ends_with(char::is_whitespace))
                    {
                        if count == n_inputs {
                            split = idx;
                            break;
                        }
                        count += 1;
                    }
                }
                if split == 0 {
                    return Err(self.err(line.span_of(indices.trim()), expected));
                }
                (&indices[..split], &indices[split..])
            }
        };
        let antecedents = term_indices(line, antecedent_text, |span, m| self.err(span, m))?;
        let consequents = term_indices(line, consequent_text, |span, m| self.err(span, m))?;
        if antecedents.len() != n_inputs {
            let span = if antecedent_text.trim().is_empty() {
                line.span()
            } else {
                line.span_of(antecedent_text.trim())
            };
            return Err(self.err(
                span,
                format!(
                    "expected {n_inputs} input indices, found {}",
                    antecedents.len()
                ),
            ));
        }
        if consequents.len() != n_outputs {
            let span = if consequent_text.trim().is_empty() {
                line.span()
            } else {
                line.span_of(consequent_text.trim())
            };
            return Err(self.err(
                span,
                format!(
                    "expected {n_outputs} output indices, found {}",
                    consequents.len()
                ),
            ));
        }
        let weight_text = text[open + 1..close].trim();
        let weight = parse_number(weight_text).ok_or_else(|| {
            self.err(
                line.span_of(&text[open..=close]),
                "expected a weight in parentheses",
            )
        })?;
        if !(0.0..=1.0).contains(&weight) {
            return Err(self.err(
                line.span_of(weight_text),
                format!("weight {weight} outside [0, 1]"),
            ));
        }
        let connection_text = text[colon + 1..].trim();
        let connection_span = if connection_text.is_empty() {
            line.span_of(&text[colon..=colon])
        } else {
            line.span_of(connection_text)
        };
        let is_or = connection(connection_text).map_err(|m| self.err(connection_span, m))?;
        let mut leaves = Vec::new();
        for (input_idx, &(code, span)) in antecedents.iter().enumerate() {
            let (term, hedges) = decode_index(code).map_err(|m| self.err(span, m))?;
            if term == 0 && !hedges.contains(&Hedge::Any) {
                if !hedges.is_empty() {
                    return Err(self.err(span, "a hedge needs a term (index 0 means don't care)"));
                }
                continue;
            }
            let variable = &system.inputs()[input_idx];
            let term = if hedges.contains(&Hedge::Any) {
                term.max(1)
            } else {
                term
            };
            check_term("input", variable.name(), variable.terms().len(), term)
                .map_err(|m| self.err(span, m))?;
            leaves.push(Antecedent::is_hedged(
                InputId(input_idx),
                TermId(term - 1),
                hedges,
            ));
        }
        let antecedent = match leaves
            .into_iter()
            .reduce(|a, b| if is_or { a.or(b) } else { a.and(b) })
        {
            Some(a) => a,
            None => {
                // No antecedent: MATLAB fires such a rule fully with AND and not at all with OR.
                if system.inputs().is_empty() || system.inputs()[0].terms().is_empty() {
                    return Err(self.err(
                        line.span(),
                        "a rule without conditions needs an input with a term",
                    ));
                }
                let hedges = if is_or {
                    vec![Hedge::Not, Hedge::Any]
                } else {
                    vec![Hedge::Any]
                };
                Antecedent::is_hedged(InputId(0), TermId(0), hedges)
            }
        };
        let mut conclusions = Vec::new();
        let mut carried: Vec<Hedge> = Vec::new();
        for (output_idx, &(code, span)) in consequents.iter().enumerate() {
            let (term, hedges) = decode_index(code).map_err(|m| self.err(span, m))?;
            if term == 0 {
                continue;
            }
            let variable = &system.outputs()[output_idx];
            check_term("output", variable.name(), variable.terms().len(), term)
                .map_err(|m| self.err(span, m))?;
            // fuzzylite's encoded hedges (`1.2` is `very`): on a Mamdani output they hedge
            // the set (MATLAB's negative index is `not`); on the others the activation
            // degree, carried over to the later conclusions as fuzzylite's
            // `Consequent::modify` does (see the `.fll` reader).
            let mut hedges = hedges;
            let own = hedges.clone();
            if variable.method() != Ok(OutputMethod::Mamdani) {
                hedges.extend_from_slice(&carried);
            }
            carried.splice(0..0, own);
            conclusions.push(Consequent {
                output: OutputId(output_idx),
                term: TermId(term - 1),
                hedges,
            });
        }
        if conclusions.is_empty() {
            return Ok(None);
        }
        Ok(Some(Rule {
            antecedent,
            consequents: conclusions,
            weight,
        }))
    }
}
