//! fuzzylite rules: words split from a rule line, parsed into antecedents and
//! consequents, with propositions on outputs inlined.

use std::collections::HashMap;

use fuzzy_core::{
    Activation, Antecedent, Consequent, Hedge, OutputId, OutputMethod, Rule, RuleBlock, SNorm,
    System, TNorm, TermId,
};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::{parse_number, words, Line};

use super::names::hedge_of;
use super::reader::{BlockDef, OutputDef, Reader};
use super::GENERAL;

struct BlockState {
    conjunction: Option<TNorm>,
    disjunction: Option<SNorm>,
    /// Antecedents of the rules so far, by (output index, term index) concluded.
    concluded: HashMap<(usize, usize), Vec<Contribution>>,
}

struct Contribution {
    antecedent: Antecedent,
    /// Weight 1 and no conclusion hedges: the rule's degree is its antecedent's.
    exact: bool,
}

impl<'a> Reader<'a> {
    pub(super) fn block(
        &self,
        system: &System,
        block: &BlockDef<'a>,
        outputs: &[OutputDef<'a>],
    ) -> Result<RuleBlock, Diagnostic> {
        let mut state = BlockState {
            conjunction: block.conjunction,
            disjunction: block.disjunction,
            concluded: HashMap::new(),
        };
        let mut rules = Vec::new();
        for &(line, text) in &block.rules {
            let rule = self.rule(system, block, &mut state, line, text, outputs)?;
            rules.push(rule);
        }
        Ok(RuleBlock {
            name: block.name.to_owned(),
            and: state.conjunction.unwrap_or(TNorm::Minimum),
            or: state.disjunction.unwrap_or(SNorm::Maximum),
            implication: block.implication.unwrap_or(TNorm::Minimum),
            activation: match block.activation {
                Activation::General => GENERAL,
                other => other,
            },
            rules,
        })
    }

    fn rule(
        &self,
        system: &System,
        block: &BlockDef<'a>,
        state: &mut BlockState,
        line: Line<'a>,
        text: &'a str,
        outputs: &[OutputDef<'a>],
    ) -> Result<Rule, Diagnostic> {
        let tokens = tokenize(&line, text, self.fcl);
        let mut parser = RuleParser {
            reader: self,
            system,
            block,
            state,
            tokens,
            pos: 0,
            line,
            outputs,
            depth: 0,
        };
        let rule = parser.rule()?;
        // Remember what this rule concludes, for later propositions on output variables.
        for consequent in &rule.consequents {
            let entry = parser
                .state
                .concluded
                .entry((consequent.output.0, consequent.term.0))
                .or_default();
            entry.push(Contribution {
                antecedent: rule.antecedent.clone(),
                exact: rule.weight == 1.0 && consequent.hedges.is_empty(),
            });
        }
        Ok(rule)
    }
}

/// Rule keywords and hedges, which FCL writes in any case (IEC 61131-3 keywords are
/// case-insensitive), and which the writers refuse as names.
pub(crate) const RULE_KEYWORDS: [&str; 12] = [
    "if",
    "then",
    "is",
    "and",
    "or",
    "with",
    "not",
    "very",
    "somewhat",
    "extremely",
    "seldom",
    "any",
];

/// Splits a rule into words, with parentheses (and, in FCL, commas between conclusions) as
/// words of their own; FCL keywords are read in lower case.
fn tokenize<'a>(line: &Line<'a>, text: &'a str, fcl: bool) -> Vec<(&'a str, Span)> {
    let separators: &[char] = if fcl { &['(', ')', ','] } else { &['(', ')'] };
    let mut out = Vec::new();
    for (word, _) in words(line, text) {
        let mut rest = word;
        while !rest.is_empty() {
            let cut = rest.find(separators).unwrap_or(rest.len());
            let len = if cut == 0 { 1 } else { cut };
            let token = &rest[..len];
            let span = line.span_of(token);
            let keyword = RULE_KEYWORDS
                .iter()
                .find(|k| fcl && token.eq_ignore_ascii_case(k));
            out.push((keyword.map_or(token, |k| *k), span));
            rest = &rest[len..];
        }
    }
    out
}

/// Deepest parenthesis nesting accepted in a rule.
const MAX_RULE_NESTING: usize = 32;

struct RuleParser<'r, 'a> {
    reader: &'r Reader<'a>,
    system: &'r System,
    block: &'r BlockDef<'a>,
    state: &'r mut BlockState,
    tokens: Vec<(&'a str, Span)>,
    pos: usize,
    line: Line<'a>,
    outputs: &'r [OutputDef<'a>],
    depth: usize,
}

impl<'a> RuleParser<'_, 'a> {
    pub(super) fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.reader.err(span, message)
    }

    pub(super) fn peek(&self) -> Option<&'a str> {
        self.tokens.get(self.pos).map(|t| t.0)
    }

    /// The span of the current token, or the end of the rule.
    fn here(&self) -> Span {
        self.tokens.get(self.pos).map_or_else(
            || {
                let end = self.line.span().end;
                Span::new(end, end)
            },
            |t| t.1,
        )
    }

    pub(super) fn expect(&mut self, word: &str) -> Result<Span, Diagnostic> {
        match self.tokens.get(self.pos) {
            Some(&(w, span)) if w == word => {
                self.pos += 1;
                Ok(span)
            }
            Some(&(w, span)) => Err(self.err(span, format!("expected '{word}', found '{w}'"))),
            None => Err(self.err(
                self.here(),
                format!("expected '{word}' before the end of the rule"),
            )),
        }
    }

    pub(super) fn rule(&mut self) -> Result<Rule, Diagnostic> {
        self.expect("if")?;
        let antecedent = self.or_expr()?;
        self.expect("then")?;
        let consequents = self.consequents()?;
        let mut weight = 1.0;
        if self.peek() == Some("with") {
            self.pos += 1;
            let Some(&(w, span)) = self.tokens.get(self.pos) else {
                return Err(self.err(self.here(), "expected a weight after 'with'"));
            };
            weight = parse_number(w)
                .ok_or_else(|| self.err(span, format!("expected a weight, found '{w}'")))?;
            if !(0.0..=1.0).contains(&weight) {
                return Err(self.err(span, format!("weight {w} outside [0, 1]")));
            }
            self.pos += 1;
        }
        if let Some(&(w, span)) = self.tokens.get(self.pos) {
            return Err(self.err(span, format!("unexpected '{w}' after the rule")));
        }
        Ok(Rule {
            antecedent,
            consequents,
            weight,
        })
    }

    fn or_expr(&mut self) -> Result<Antecedent, Diagnostic> {
        let mut left = self.and_expr()?;
        while self.peek() == Some("or") {
            let span = self.here();
            self.pos += 1;
            let right = self.and_expr()?;
            if self.state.disjunction.is_none() {
                return Err(self.err(span, "'or' in a rule block whose disjunction is none"));
            }
            left = left.or(right);
        }
        Ok(left)
    }

    fn and_expr(&mut self) -> Result<Antecedent, Diagnostic> {
        let mut left = self.atom()?;
        while self.peek() == Some("and") {
            let span = self.here();
            self.pos += 1;
            let right = self.atom()?;
            if self.state.conjunction.is_none() {
                return Err(self.err(span, "'and' in a rule block whose conjunction is none"));
            }
            left = left.and(right);
        }
        Ok(left)
    }

    pub(super) fn atom(&mut self) -> Result<Antecedent, Diagnostic> {
        // IEC 61131-7's `NOT (condition)`.
        if self.reader.fcl
            && self.peek() == Some("not")
            && self.tokens.get(self.pos + 1).map(|t| t.0) == Some("(")
        {
            self.pos += 1;
            return Ok(self.atom()?.not());
        }
        if self.peek() == Some("(") {
            let open = self.here();
            self.depth += 1;
            if self.depth > MAX_RULE_NESTING {
                return Err(self.err(
                    open,
                    format!("parentheses nested deeper than {MAX_RULE_NESTING}"),
                ));
            }
            self.pos += 1;
            let inner = self.or_expr()?;
            if self.peek() != Some(")") {
                return Err(self
                    .err(self.here(), "expected ')'")
                    .with_label(open, "to close this"));
            }
            self.pos += 1;
            self.depth -= 1;
            return Ok(inner);
        }
        let Some(&(name, name_span)) = self.tokens.get(self.pos) else {
            return Err(self.err(self.here(), "expected a proposition 'VARIABLE is TERM'"));
        };
        self.pos += 1;
        self.expect("is")?;
        let hedges = self.hedges()?;
        if hedges.last() == Some(&Hedge::Any) {
            // `VARIABLE is any` names no term: any term gives 1, so take the first.
            let any_span = self.tokens[self.pos - 1].1;
            let input = self.system.input_id(name).ok_or_else(|| {
                self.err(
                    name_span,
                    format!("'is any' needs an input, '{name}' is not one"),
                )
            })?;
            if self.system.inputs()[input.0].terms().is_empty() {
                return Err(self.err(any_span, format!("input '{name}' has no terms")));
            }
            return Ok(Antecedent::is_hedged(input, TermId(0), hedges));
        }
        let Some(&(term, term_span)) = self.tokens.get(self.pos) else {
            return Err(self.err(self.here(), "expected a term"));
        };
        self.pos += 1;
        if let Some(input) = self.system.input_id(name) {
            let variable = &self.system.inputs()[input.0];
            let term_id = variable.term_id(term).ok_or_else(|| {
                self.err(
                    term_span,
                    format!("unknown term '{term}' of input '{name}'"),
                )
                .with_hint_opt(did_you_mean(
                    term,
                    variable.terms().iter().map(|t| t.name.as_str()),
                ))
            })?;
            return Ok(Antecedent::is_hedged(input, term_id, hedges));
        }
        if let Some(output) = self.system.output_id(name) {
            return self.inline_output(output, name, term, term_span, &hedges);
        }
        let names = self
            .system
            .inputs()
            .iter()
            .map(|v| v.name())
            .chain(self.system.outputs().iter().map(|v| v.name()));
        Err(self
            .err(name_span, format!("unknown variable '{name}'"))
            .with_hint_opt(did_you_mean(name, names)))
    }

    /// Replaces `OUTPUT is TERM` by the disjunction of the earlier rules concluding it.
    fn inline_output(
        &mut self,
        output: OutputId,
        name: &str,
        term: &str,
        term_span: Span,
        hedges: &[Hedge],
    ) -> Result<Antecedent, Diagnostic> {
        let variable = &self.system.outputs()[output.0];
        let term_id = variable.term_id(term).ok_or_else(|| {
            self.err(
                term_span,
                format!("unknown term '{term}' of output '{name}'"),
            )
            .with_hint_opt(did_you_mean(
                term,
                variable.terms().iter().map(|t| t.name.as_str()),
            ))
        })?;
        let reader = self.reader;
        let refuse = |why: &str| {
            reader.err(
                term_span,
                format!(
                    "cannot inline the proposition on output '{name}' (fuzzylite chaining): {why}"
                ),
            )
        };
        if self.block.activation != Activation::General {
            return Err(refuse("the block's activation is not General"));
        }
        let aggregation = self.outputs[output.0].aggregation;
        let Some(aggregation) = aggregation else {
            return Err(refuse("the output has no aggregation"));
        };
        let Some(contributions) = self.state.concluded.get(&(output.0, term_id.0)) else {
            return Err(refuse("no earlier rule of this block concludes it"));
        };
        if contributions.iter().any(|c| !c.exact) {
            return Err(refuse(
                "a rule concluding it has a weight other than 1 or a hedge",
            ));
        }
        let mut inlined: Option<Antecedent> = None;
        for c in contributions {
            inlined = Some(match inlined {
                None => c.antecedent.clone(),
                Some(acc) => acc.or(c.antecedent.clone()),
            });
        }
        let mut inlined =
            inlined.ok_or_else(|| refuse("no earlier rule of this block concludes it"))?;
        if contributions.len() > 1 {
            match self.state.disjunction {
                None => self.state.disjunction = Some(aggregation),
                Some(s) if s == aggregation => {}
                Some(_) => {
                    return Err(refuse(
                        "the block's disjunction differs from the output's aggregation",
                    ))
                }
            }
        }
        for hedge in hedges.iter().rev() {
            match hedge {
                Hedge::Not => inlined = inlined.not(),
                _ => return Err(refuse("only 'not' can be applied to it")),
            }
        }
        Ok(inlined)
    }

    fn hedges(&mut self) -> Result<Vec<Hedge>, Diagnostic> {
        let mut hedges = Vec::new();
        while let Some(word) = self.peek() {
            let Some(hedge) = hedge_of(word) else { break };
            // A hedge name followed by a connective or the end is the term itself.
            let next = self.tokens.get(self.pos + 1).map(|t| t.0);
            if hedge != Hedge::Any
                && matches!(
                    next,
                    None | Some("and" | "or" | "then" | ")" | "with" | ",")
                )
            {
                break;
            }
            hedges.push(hedge);
            self.pos += 1;
            if hedge == Hedge::Any {
                break;
            }
        }
        Ok(hedges)
    }

    fn consequents(&mut self) -> Result<Vec<Consequent>, Diagnostic> {
        let mut out = Vec::new();
        let mut carried: Vec<Hedge> = Vec::new();
        loop {
            let Some(&(name, name_span)) = self.tokens.get(self.pos) else {
                return Err(self.err(self.here(), "expected a conclusion 'OUTPUT is TERM'"));
            };
            self.pos += 1;
            self.expect("is")?;
            let hedge_start = self.here();
            let own = self.hedges()?;
            // fuzzylite's `Consequent::modify` hedges the activation degree in place, so
            // the hedges of a conclusion also apply to every later one of the rule: the
            // degree of conclusion k is own_k(... own_1(w)), written own_k ++ ... ++ own_1.
            let mut hedges = own.clone();
            hedges.extend_from_slice(&carried);
            carried.clone_from(&hedges);
            let Some(&(term, term_span)) = self.tokens.get(self.pos) else {
                return Err(self.err(self.here(), "expected a term"));
            };
            self.pos += 1;
            let output = self.system.output_id(name).ok_or_else(|| {
                let message = if self.system.input_id(name).is_some() {
                    format!("'{name}' is an input: conclusions need an output")
                } else {
                    format!("unknown output '{name}'")
                };
                self.err(name_span, message).with_hint_opt(did_you_mean(
                    name,
                    self.system.outputs().iter().map(|v| v.name()),
                ))
            })?;
            let variable = &self.system.outputs()[output.0];
            let term_id = variable.term_id(term).ok_or_else(|| {
                self.err(
                    term_span,
                    format!("unknown term '{term}' of output '{name}'"),
                )
                .with_hint_opt(did_you_mean(
                    term,
                    variable.terms().iter().map(|t| t.name.as_str()),
                ))
            })?;
            if !hedges.is_empty() && variable.method() == Ok(OutputMethod::Mamdani) {
                let why = if own.is_empty() {
                    "a hedge of an earlier conclusion of this rule carries over to this one in fuzzylite"
                } else {
                    "hedges on conclusions of Mamdani outputs are not supported"
                };
                return Err(self.err(
                    if own.is_empty() { name_span } else { hedge_start },
                    format!("{why}: fuzzylite applies them to the activation degree, the engine to the output set"),
                ));
            }
            out.push(Consequent {
                output,
                term: term_id,
                hedges,
            });
            // FCL separates conclusions with commas as well.
            if matches!(self.peek(), Some("and" | ",")) {
                self.pos += 1;
                continue;
            }
            return Ok(out);
        }
    }
}
