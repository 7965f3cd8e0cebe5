//! Reading `.fll` text into definitions of variables, terms and rule blocks (`.fcl` fills
//! the same definitions from its own syntax).

use std::cell::RefCell;

use fuzzy_core::rule::Comparison;
use fuzzy_core::{Activation, Defuzzifier, SNorm, System, TNorm};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::{canonical, diag, lines, lookup, parse_number, words, Line, Names};

use super::names::{comparison_of, DEFUZZIFIER_NAMES, SNORM_NAMES, TNORM_NAMES};
use super::MAX_RESOLUTION;

pub(super) fn read_diagnosed(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), Diagnostic> {
    let reader = Reader::new(source, file_name, false);
    let system = reader.read()?;
    Ok((system, reader.into_warnings()))
}

/// The reader; [`crate::fcl`] fills the same definitions from FCL text and builds them
/// here, so both formats share one validation.
pub(crate) struct Reader<'a> {
    source: &'a str,
    file_name: &'a str,
    /// Warnings so far (renamed duplicate terms).
    pub(super) warnings: RefCell<Vec<Diagnostic>>,
    /// FCL rule text: keywords in any case, `,` between conclusions.
    pub(super) fcl: bool,
}

/// A parsed term, before the system exists.
pub(crate) struct TermDef<'a> {
    pub(crate) name: &'a str,
    pub(crate) kind: &'a str,
    pub(crate) params: Vec<(f64, Span)>,
    /// The formula of a `Function` term, with its span.
    pub(crate) formula: Option<(&'a str, Span)>,
    /// The term's text after `term:`.
    pub(crate) span: Span,
    pub(crate) kind_span: Span,
}

pub(crate) struct InputDef<'a> {
    pub(crate) name: &'a str,
    pub(crate) line: Line<'a>,
    pub(crate) range: Option<(f64, f64)>,
    pub(crate) lock_range: bool,
    pub(crate) terms: Vec<TermDef<'a>>,
}

pub(crate) struct OutputDef<'a> {
    pub(crate) name: &'a str,
    pub(crate) line: Line<'a>,
    pub(crate) range: Option<(f64, f64)>,
    pub(crate) lock_range: bool,
    pub(crate) aggregation: Option<SNorm>,
    pub(crate) defuzzifier: Option<(Defuzzifier, Option<usize>)>,
    pub(crate) default: f64,
    pub(crate) lock_previous: bool,
    pub(crate) terms: Vec<TermDef<'a>>,
}

pub(crate) struct BlockDef<'a> {
    pub(crate) name: &'a str,
    pub(crate) enabled: bool,
    pub(crate) conjunction: Option<TNorm>,
    pub(crate) disjunction: Option<SNorm>,
    pub(crate) implication: Option<TNorm>,
    pub(crate) activation: Activation,
    pub(crate) rules: Vec<(Line<'a>, &'a str)>,
}

impl<'a> InputDef<'a> {
    /// An input named on `line`, before its properties.
    pub(crate) fn new(name: &'a str, line: Line<'a>) -> Self {
        InputDef {
            name,
            line,
            range: None,
            lock_range: false,
            terms: Vec::new(),
        }
    }
}

impl<'a> OutputDef<'a> {
    /// An output named on `line`, before its properties: no default (NaN), as fuzzylite.
    pub(crate) fn new(name: &'a str, line: Line<'a>) -> Self {
        OutputDef {
            name,
            line,
            range: None,
            lock_range: false,
            aggregation: None,
            defuzzifier: None,
            default: f64::NAN,
            lock_previous: false,
            terms: Vec::new(),
        }
    }
}

impl<'a> BlockDef<'a> {
    /// A rule block, before its properties: enabled, fuzzylite's `General` activation.
    pub(crate) fn new(name: &'a str) -> Self {
        BlockDef {
            name,
            enabled: true,
            conjunction: None,
            disjunction: None,
            implication: None,
            activation: Activation::General,
            rules: Vec::new(),
        }
    }
}

enum Section<'a> {
    None,
    Input(InputDef<'a>),
    Output(OutputDef<'a>),
    Block(BlockDef<'a>),
}

impl<'a> Reader<'a> {
    pub(crate) fn new(source: &'a str, file_name: &'a str, fcl: bool) -> Self {
        Reader {
            source,
            file_name,
            warnings: RefCell::new(Vec::new()),
            fcl,
        }
    }

    pub(crate) fn source_len(&self) -> usize {
        self.source.len()
    }

    pub(crate) fn into_warnings(self) -> Vec<Diagnostic> {
        self.warnings.into_inner()
    }

    pub(crate) fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        diag(self.source, self.file_name, span, message)
    }

    fn read(&self) -> Result<System, Diagnostic> {
        let mut name = "";
        let mut inputs: Vec<InputDef<'a>> = Vec::new();
        let mut outputs: Vec<OutputDef<'a>> = Vec::new();
        let mut blocks: Vec<BlockDef<'a>> = Vec::new();
        let mut section = Section::None;
        let mut seen_engine = false;
        for line in lines(self.source) {
            // fuzzylite strips comments from '#' to the end of the line.
            let text = line.text.split('#').next().unwrap_or("");
            if text.trim().is_empty() {
                continue;
            }
            let Some(colon) = text.find(':') else {
                return Err(self.err(line.span_of(text.trim()), "expected 'key: value'"));
            };
            let key = text[..colon].trim();
            let value = text[colon + 1..].trim();
            let value_span = line.span_of(value);
            let key_span = line.span_of(key);
            match key {
                "Engine" => {
                    if seen_engine {
                        return Err(self.err(key_span, "a second 'Engine' (one engine per file)"));
                    }
                    seen_engine = true;
                    name = value;
                    flush(&mut section, &mut inputs, &mut outputs, &mut blocks);
                }
                "InputVariable" | "OutputVariable" => {
                    flush(&mut section, &mut inputs, &mut outputs, &mut blocks);
                    if value.is_empty() || value.contains(char::is_whitespace) {
                        return Err(self.err(value_span, "expected a variable name without spaces"));
                    }
                    section = if key == "InputVariable" {
                        Section::Input(InputDef::new(value, line))
                    } else {
                        Section::Output(OutputDef::new(value, line))
                    };
                }
                "RuleBlock" => {
                    flush(&mut section, &mut inputs, &mut outputs, &mut blocks);
                    section = Section::Block(BlockDef::new(value));
                }
                _ => self.property(&mut section, line, key, key_span, value, value_span)?,
            }
        }
        flush(&mut section, &mut inputs, &mut outputs, &mut blocks);
        self.build(name, &inputs, &outputs, &blocks)
    }

    fn property(
        &self,
        section: &mut Section<'a>,
        line: Line<'a>,
        key: &str,
        key_span: Span,
        value: &'a str,
        value_span: Span,
    ) -> Result<(), Diagnostic> {
        match (section, key) {
            (_, "description") => Ok(()),
            (Section::Input(_) | Section::Output(_), "enabled") => {
                if self.boolean(value, value_span)? {
                    Ok(())
                } else {
                    Err(self.err(value_span, "disabled variables are not supported"))
                }
            }
            (Section::Block(block), "enabled") => {
                block.enabled = self.boolean(value, value_span)?;
                Ok(())
            }
            (Section::Input(input), "range") => {
                input.range = Some(self.range(&line, value, value_span)?);
                Ok(())
            }
            (Section::Output(output), "range") => {
                output.range = Some(self.range(&line, value, value_span)?);
                Ok(())
            }
            (Section::Input(input), "lock-range") => {
                input.lock_range = self.boolean(value, value_span)?;
                Ok(())
            }
            (Section::Output(output), "lock-range") => {
                output.lock_range = self.boolean(value, value_span)?;
                Ok(())
            }
            (Section::Input(input), "term") => {
                input.terms.push(self.term(line, value, value_span)?);
                Ok(())
            }
            (Section::Output(output), "term") => {
                output.terms.push(self.term(line, value, value_span)?);
                Ok(())
            }
            (Section::Output(output), "aggregation") => {
                output.aggregation = self.snorm(value, value_span)?;
                Ok(())
            }
            (Section::Output(output), "defuzzifier") => {
                output.defuzzifier = self.defuzzifier(&line, value, value_span)?;
                Ok(())
            }
            (Section::Output(output), "default") => {
                output.default =
                    parse_number(value).ok_or_else(|| self.err(value_span, "expected a number"))?;
                Ok(())
            }
            (Section::Output(output), "lock-previous" | "lock-valid") => {
                output.lock_previous = self.boolean(value, value_span)?;
                Ok(())
            }
            (Section::Block(block), "conjunction") => {
                block.conjunction = self.tnorm(value, value_span)?;
                Ok(())
            }
            (Section::Block(block), "disjunction") => {
                block.disjunction = self.snorm(value, value_span)?;
                Ok(())
            }
            (Section::Block(block), "implication") => {
                block.implication = self.tnorm(value, value_span)?;
                Ok(())
            }
            (Section::Block(block), "activation") => {
                block.activation = self.activation(&line, value, value_span)?;
                Ok(())
            }
            (Section::Block(block), "rule") => {
                block.rules.push((line, value));
                Ok(())
            }
            (Section::None, _) => Err(self.err(
                key_span,
                format!("'{key}' outside of a variable or rule block"),
            )),
            (_, _) => {
                let known = [
                    "enabled",
                    "range",
                    "lock-range",
                    "term",
                    "aggregation",
                    "defuzzifier",
                    "default",
                    "lock-previous",
                    "conjunction",
                    "disjunction",
                    "implication",
                    "activation",
                    "rule",
                    "description",
                ];
                Err(self
                    .err(key_span, format!("unknown or misplaced property '{key}'"))
                    .with_hint_opt(did_you_mean(key, known)))
            }
        }
    }

    fn boolean(&self, value: &str, span: Span) -> Result<bool, Diagnostic> {
        match value {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(self.err(span, "expected 'true' or 'false'")),
        }
    }

    pub(super) fn range(
        &self,
        line: &Line<'a>,
        value: &'a str,
        span: Span,
    ) -> Result<(f64, f64), Diagnostic> {
        let parts = words(line, value);
        if parts.len() != 2 {
            return Err(self.err(span, "expected 'range: MIN MAX'"));
        }
        let min =
            parse_number(parts[0].0).ok_or_else(|| self.err(parts[0].1, "expected a number"))?;
        let max =
            parse_number(parts[1].0).ok_or_else(|| self.err(parts[1].1, "expected a number"))?;
        Ok((min, max))
    }

    fn term(&self, line: Line<'a>, value: &'a str, span: Span) -> Result<TermDef<'a>, Diagnostic> {
        let parts = words(&line, value);
        if parts.len() < 2 {
            return Err(self.err(span, "expected 'term: NAME TYPE PARAMETERS...'"));
        }
        let (kind, kind_span) = parts[1];
        if kind == "Function" {
            // The formula is the rest of the line, spaces included.
            let kind_end = kind_span.end - line.start;
            let formula = line.text[kind_end..].trim();
            if formula.is_empty() {
                return Err(self.err(
                    kind_span,
                    format!("term '{}': a Function term needs a formula", parts[0].0),
                ));
            }
            return Ok(TermDef {
                name: parts[0].0,
                kind,
                params: Vec::new(),
                formula: Some((formula, line.span_of(formula))),
                span,
                kind_span,
            });
        }
        let mut params = Vec::new();
        for &(word, word_span) in &parts[2..] {
            let v = parse_number(word)
                .ok_or_else(|| self.err(word_span, format!("expected a number, found '{word}'")))?;
            params.push((v, word_span));
        }
        Ok(TermDef {
            name: parts[0].0,
            kind,
            params,
            formula: None,
            span,
            kind_span,
        })
    }

    fn tnorm(&self, value: &str, span: Span) -> Result<Option<TNorm>, Diagnostic> {
        self.norm(value, span, TNORM_NAMES, "t-norm")
    }

    fn snorm(&self, value: &str, span: Span) -> Result<Option<SNorm>, Diagnostic> {
        self.norm(value, span, SNORM_NAMES, "s-norm")
    }

    /// A norm by name, `none` (or nothing) for none.
    fn norm<T: Copy>(
        &self,
        value: &str,
        span: Span,
        names: &Names<T>,
        what: &str,
    ) -> Result<Option<T>, Diagnostic> {
        if value == "none" || value.is_empty() {
            return Ok(None);
        }
        lookup(names, value).map(Some).ok_or_else(|| {
            self.err(span, format!("unknown {what} '{value}'"))
                .with_hint_opt(did_you_mean(value, canonical(names)))
        })
    }

    fn defuzzifier(
        &self,
        line: &Line<'a>,
        value: &'a str,
        span: Span,
    ) -> Result<Option<(Defuzzifier, Option<usize>)>, Diagnostic> {
        let parts = words(line, value);
        let Some(&(name, name_span)) = parts.first() else {
            return Ok(None);
        };
        if name == "none" {
            return Ok(None);
        }
        let Some(defuzzifier) = lookup(DEFUZZIFIER_NAMES, name) else {
            return Err(self
                .err(name_span, format!("unknown defuzzifier '{name}'"))
                .with_hint_opt(did_you_mean(name, canonical(DEFUZZIFIER_NAMES))));
        };
        if parts.len() > 2 {
            return Err(self.err(span, "expected 'defuzzifier: NAME [RESOLUTION or TYPE]'"));
        }
        let mut resolution = None;
        if let Some(&(arg, arg_span)) = parts.get(1) {
            if defuzzifier.is_weighted() {
                if !matches!(arg, "TakagiSugeno" | "Tsukamoto" | "Automatic") {
                    return Err(self.err(
                        arg_span,
                        format!("unknown weighted defuzzifier type '{arg}' (expected TakagiSugeno, Tsukamoto or Automatic)"),
                    ));
                }
            } else {
                let r: usize = arg.parse().map_err(|_| {
                    self.err(
                        arg_span,
                        format!("expected a resolution (a whole number), found '{arg}'"),
                    )
                })?;
                if r > MAX_RESOLUTION {
                    return Err(
                        self.err(arg_span, format!("resolution {r} above {MAX_RESOLUTION}"))
                    );
                }
                resolution = Some(r);
            }
        }
        Ok(Some((defuzzifier, resolution)))
    }

    fn activation(
        &self,
        line: &Line<'a>,
        value: &'a str,
        span: Span,
    ) -> Result<Activation, Diagnostic> {
        let parts = words(line, value);
        let Some(&(name, name_span)) = parts.first() else {
            return Ok(Activation::General);
        };
        let count = |idx: usize, default: usize| -> Result<usize, Diagnostic> {
            match parts.get(idx) {
                None => Ok(default),
                Some(&(w, s)) => w
                    .parse()
                    .map_err(|_| self.err(s, format!("expected a rule count, found '{w}'"))),
            }
        };
        let threshold = |idx: usize| -> Result<f64, Diagnostic> {
            match parts.get(idx) {
                None => Ok(0.0),
                Some(&(w, s)) => parse_number(w)
                    .ok_or_else(|| self.err(s, format!("expected a threshold, found '{w}'"))),
            }
        };
        let max_args = match name {
            "General" | "Proportional" => 0,
            "Highest" | "Lowest" => 1,
            _ => 2,
        };
        if parts.len() > max_args + 1 {
            return Err(self.err(span, format!("too many parameters for activation '{name}'")));
        }
        Ok(match name {
            "General" => Activation::General,
            "Proportional" => Activation::Proportional,
            "First" => Activation::First {
                count: count(1, 1)?,
                threshold: threshold(2)?,
            },
            "Last" => Activation::Last {
                count: count(1, 1)?,
                threshold: threshold(2)?,
            },
            "Highest" => Activation::Highest {
                count: count(1, 1)?,
            },
            "Lowest" => Activation::Lowest {
                count: count(1, 1)?,
            },
            "Threshold" => {
                let (comparison, threshold_idx) = match parts.get(1) {
                    None => (Comparison::GreaterOrEqual, 2),
                    Some(&(op, op_span)) => match comparison_of(op) {
                        Some(c) => (c, 2),
                        None if parse_number(op).is_some() && parts.len() == 2 => {
                            (Comparison::GreaterOrEqual, 1)
                        }
                        None => return Err(self.err(op_span, format!("unknown comparison '{op}'"))),
                    },
                };
                Activation::Threshold {
                    comparison,
                    threshold: threshold(threshold_idx)?,
                }
            }
            _ => {
                let known = [
                    "General",
                    "Proportional",
                    "Threshold",
                    "First",
                    "Last",
                    "Highest",
                    "Lowest",
                ];
                return Err(self
                    .err(name_span, format!("unknown activation '{name}'"))
                    .with_hint_opt(did_you_mean(name, known)));
            }
        })
    }
}

fn flush<'a>(
    section: &mut Section<'a>,
    inputs: &mut Vec<InputDef<'a>>,
    outputs: &mut Vec<OutputDef<'a>>,
    blocks: &mut Vec<BlockDef<'a>>,
) {
    match std::mem::replace(section, Section::None) {
        Section::None => {}
        Section::Input(def) => inputs.push(def),
        Section::Output(def) => outputs.push(def),
        Section::Block(def) => blocks.push(def),
    }
}
