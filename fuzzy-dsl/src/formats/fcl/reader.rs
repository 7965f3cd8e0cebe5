//! Reading `.fcl` text: comments blanked, statements split, blocks opened and closed;
//! the definitions it fills are built by the `.fll` reader.

use fuzzy_core::{SNorm, System};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::{lines, Line};
use crate::formats::fll::{BlockDef, InputDef, OutputDef, Reader, TermDef};

pub(super) fn read_diagnosed(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), Diagnostic> {
    let cleaned = blank_comments(source).map_err(|span| {
        Diagnostic::new(source, file_name, span, "unterminated comment '(*'")
            .with_hint("close it with '*)'")
    })?;
    let reader = Reader::new(source, file_name, true);
    let mut parser = Parser {
        reader: &reader,
        name: "",
        inputs: Vec::new(),
        outputs: Vec::new(),
        blocks: Vec::new(),
        input_blocks: Vec::new(),
        output_blocks: Vec::new(),
        accu_set: Vec::new(),
        block_accu: Vec::new(),
        warnings: Vec::new(),
    };
    parser.parse(&cleaned)?;
    parser.apply_block_accu()?;
    parser.derive_ranges();
    let Parser {
        name,
        inputs,
        outputs,
        blocks,
        mut warnings,
        ..
    } = parser;
    let system = reader.build(name, &inputs, &outputs, &blocks)?;
    warnings.extend(reader.into_warnings());
    Ok((system, warnings))
}

/// Replaces comments by spaces, keeping every byte offset and line break, so that spans in
/// the cleaned text are spans in the source.
///
/// # Errors
/// The span of an unterminated `(*`.
fn blank_comments(source: &str) -> Result<String, Span> {
    let bytes = source.as_bytes();
    let mut out = bytes.to_vec();
    let mut i = 0;
    let mut line_start = true;
    while i < bytes.len() {
        let rest = &bytes[i..];
        let blank_to = |out: &mut Vec<u8>, end: usize| {
            for b in &mut out[i..end] {
                if *b != b'\n' {
                    *b = b' ';
                }
            }
        };
        if rest.starts_with(b"(*") {
            let Some(close) = source[i + 2..].find("*)") else {
                return Err(Span::new(i, i + 2));
            };
            let end = i + 2 + close + 2;
            blank_to(&mut out, end);
            i = end;
            continue;
        }
        let line_comment =
            rest.starts_with(b"//") || rest[0] == b'#' || (line_start && rest[0] == b'%');
        if line_comment {
            let end = source[i..].find('\n').map_or(bytes.len(), |n| i + n);
            blank_to(&mut out, end);
            i = end;
            continue;
        }
        if bytes[i] == b'\n' {
            line_start = true;
        } else if !bytes[i].is_ascii_whitespace() {
            line_start = false;
        }
        i += 1;
    }
    // Only whole characters were replaced by ASCII spaces, so the text stays UTF-8.
    Ok(String::from_utf8(out).unwrap_or_default())
}

/// One statement: text up to `;` or the end of the line, trimmed, with its line.
#[derive(Clone, Copy)]
pub(super) struct Stmt<'a> {
    pub(super) line: Line<'a>,
    pub(super) text: &'a str,
}

impl<'a> Stmt<'a> {
    pub(super) fn span(&self) -> Span {
        self.line.span_of(self.text)
    }

    /// The leading keyword (letters, digits and `_`), upper-cased, and the text after it.
    fn keyword(&self) -> (String, &'a str) {
        let end = self
            .text
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(self.text.len());
        (
            self.text[..end].to_ascii_uppercase(),
            self.text[end..].trim(),
        )
    }
}

fn statements(cleaned: &str) -> Vec<Stmt<'_>> {
    let mut out = Vec::new();
    for line in lines(cleaned) {
        for part in line.text.split(';') {
            let text = part.trim();
            if !text.is_empty() {
                out.push(Stmt { line, text });
            }
        }
    }
    out
}

/// Which block the parser is in.
enum Open<'a> {
    Top,
    Var { output: bool, at: Stmt<'a> },
    Fuzzify { input: usize, at: Stmt<'a> },
    Defuzzify { output: usize, at: Stmt<'a> },
    Rules { at: Stmt<'a> },
    Option { at: Stmt<'a> },
}

pub(super) struct Parser<'r, 'a> {
    pub(super) reader: &'r Reader<'a>,
    name: &'a str,
    pub(super) inputs: Vec<InputDef<'a>>,
    pub(super) outputs: Vec<OutputDef<'a>>,
    pub(super) blocks: Vec<BlockDef<'a>>,
    /// The FUZZIFY statement of each input, once seen.
    input_blocks: Vec<Option<Stmt<'a>>>,
    /// The DEFUZZIFY statement of each output, once seen.
    output_blocks: Vec<Option<Stmt<'a>>>,
    /// Whether each output's DEFUZZIFY states ACCU.
    pub(super) accu_set: Vec<bool>,
    /// ACCU stated in a RULEBLOCK (the standard's place), with where.
    pub(super) block_accu: Vec<(Option<SNorm>, Span)>,
    warnings: Vec<Diagnostic>,
}

impl<'a> Parser<'_, 'a> {
    pub(super) fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.reader.err(span, message)
    }

    fn parse(&mut self, cleaned: &'a str) -> Result<(), Diagnostic> {
        let mut open = Open::Top;
        let mut function_block: Option<Stmt<'a>> = None;
        let mut ended = false;
        for stmt in statements(cleaned) {
            let (keyword, rest) = stmt.keyword();
            if ended {
                return Err(self
                    .err(stmt.span(), "text after END_FUNCTION_BLOCK")
                    .with_hint("a file holds one function block"));
            }
            open = match open {
                Open::Top => match keyword.as_str() {
                    "FUNCTION_BLOCK" => {
                        if function_block.is_some() {
                            return Err(self.err(
                                stmt.span(),
                                "a second FUNCTION_BLOCK (one function block per file)",
                            ));
                        }
                        function_block = Some(stmt);
                        self.name = rest;
                        Open::Top
                    }
                    "END_FUNCTION_BLOCK" => {
                        ended = true;
                        Open::Top
                    }
                    "VAR_INPUT" | "VAR_OUTPUT" => {
                        let output = keyword == "VAR_OUTPUT";
                        // `VAR_INPUT x : REAL;` on one line: the first declaration.
                        if !rest.is_empty() {
                            self.declare(
                                &Stmt {
                                    line: stmt.line,
                                    text: rest,
                                },
                                output,
                            )?;
                        }
                        Open::Var { output, at: stmt }
                    }
                    "FUZZIFY" => {
                        let (name, tail) = split_name(rest);
                        let input = self.fuzzify(&stmt, name)?;
                        // `FUZZIFY x TERM ...` on one line: the first statement of the block.
                        if !tail.is_empty() {
                            let inner = Stmt {
                                line: stmt.line,
                                text: tail,
                            };
                            let (keyword, rest) = inner.keyword();
                            self.input_property(input, &inner, &keyword, rest)?;
                        }
                        Open::Fuzzify { input, at: stmt }
                    }
                    "DEFUZZIFY" => {
                        let (name, tail) = split_name(rest);
                        let output = self.defuzzify(&stmt, name)?;
                        if !tail.is_empty() {
                            let inner = Stmt {
                                line: stmt.line,
                                text: tail,
                            };
                            let (keyword, rest) = inner.keyword();
                            self.output_property(output, &inner, &keyword, rest)?;
                        }
                        Open::Defuzzify { output, at: stmt }
                    }
                    "RULEBLOCK" => {
                        self.blocks.push(BlockDef::new(rest));
                        Open::Rules { at: stmt }
                    }
                    "OPTION" => Open::Option { at: stmt },
                    _ => {
                        let known = [
                            "FUNCTION_BLOCK",
                            "VAR_INPUT",
                            "VAR_OUTPUT",
                            "FUZZIFY",
                            "DEFUZZIFY",
                            "RULEBLOCK",
                            "OPTION",
                            "END_FUNCTION_BLOCK",
                        ];
                        return Err(self
                            .err(
                                stmt.span(),
                                format!(
                                    "expected a block (VAR_INPUT, FUZZIFY, ...), found '{}'",
                                    stmt.text
                                ),
                            )
                            .with_hint_opt(did_you_mean(&keyword, known)));
                    }
                },
                Open::Var { output, at } => {
                    if keyword == "END_VAR" {
                        self.no_rest(&stmt, &keyword, rest)?;
                        Open::Top
                    } else {
                        self.closed_or_nested(&stmt, &keyword, "END_VAR", at)?;
                        self.declare(&stmt, output)?;
                        Open::Var { output, at }
                    }
                }
                Open::Fuzzify { input, at } => {
                    if keyword == "END_FUZZIFY" {
                        Open::Top
                    } else {
                        self.closed_or_nested(&stmt, &keyword, "END_FUZZIFY", at)?;
                        self.input_property(input, &stmt, &keyword, rest)?;
                        Open::Fuzzify { input, at }
                    }
                }
                Open::Defuzzify { output, at } => {
                    if keyword == "END_DEFUZZIFY" {
                        Open::Top
                    } else {
                        self.closed_or_nested(&stmt, &keyword, "END_DEFUZZIFY", at)?;
                        self.output_property(output, &stmt, &keyword, rest)?;
                        Open::Defuzzify { output, at }
                    }
                }
                Open::Rules { at } => {
                    if keyword == "END_RULEBLOCK" {
                        Open::Top
                    } else {
                        self.closed_or_nested(&stmt, &keyword, "END_RULEBLOCK", at)?;
                        self.block_property(&stmt, &keyword, rest)?;
                        Open::Rules { at }
                    }
                }
                Open::Option { at } => {
                    if keyword == "END_OPTION" {
                        self.warnings.push(self.err(
                            at.span(),
                            "OPTION block skipped (vendor-specific parameters)",
                        ));
                        Open::Top
                    } else {
                        Open::Option { at }
                    }
                }
            };
        }
        let unclosed = match open {
            Open::Top => None,
            Open::Var { at, .. } => Some(("END_VAR", at)),
            Open::Fuzzify { at, .. } => Some(("END_FUZZIFY", at)),
            Open::Defuzzify { at, .. } => Some(("END_DEFUZZIFY", at)),
            Open::Rules { at } => Some(("END_RULEBLOCK", at)),
            Open::Option { at } => Some(("END_OPTION", at)),
        };
        let end = Span::new(self.reader.source_len(), self.reader.source_len());
        if let Some((closing, at)) = unclosed {
            return Err(self
                .err(
                    end,
                    format!("expected {closing} before the end of the file"),
                )
                .with_label(at.span(), "this block is not closed"));
        }
        if let (Some(at), false) = (function_block, ended) {
            return Err(self
                .err(
                    end,
                    "expected END_FUNCTION_BLOCK before the end of the file",
                )
                .with_label(at.span(), "the function block opened here"));
        }
        for (idx, def) in self.inputs.iter().enumerate() {
            if self.input_blocks[idx].is_none() {
                return Err(self.err(
                    def.line.span(),
                    format!("input '{}' has no FUZZIFY block", def.name),
                ));
            }
        }
        for (idx, def) in self.outputs.iter().enumerate() {
            if self.output_blocks[idx].is_none() {
                return Err(self.err(
                    def.line.span(),
                    format!("output '{}' has no DEFUZZIFY block", def.name),
                ));
            }
        }
        Ok(())
    }

    fn no_rest(&self, stmt: &Stmt<'a>, keyword: &str, rest: &'a str) -> Result<(), Diagnostic> {
        if rest.is_empty() {
            Ok(())
        } else {
            Err(self.err(
                stmt.line.span_of(rest),
                format!("unexpected '{rest}' after {keyword}"),
            ))
        }
    }

    /// Refuses a block opening inside another block (a missing `END_...`).
    fn closed_or_nested(
        &self,
        stmt: &Stmt<'a>,
        keyword: &str,
        closing: &str,
        at: Stmt<'a>,
    ) -> Result<(), Diagnostic> {
        let opens = [
            "FUNCTION_BLOCK",
            "END_FUNCTION_BLOCK",
            "VAR_INPUT",
            "VAR_OUTPUT",
            "FUZZIFY",
            "DEFUZZIFY",
            "RULEBLOCK",
            "OPTION",
        ];
        if opens.contains(&keyword) {
            return Err(self
                .err(stmt.span(), format!("expected {closing} before {keyword}"))
                .with_label(at.span(), "the block opened here"));
        }
        Ok(())
    }

    /// `NAME : REAL` in VAR_INPUT or VAR_OUTPUT.
    fn declare(&mut self, stmt: &Stmt<'a>, output: bool) -> Result<(), Diagnostic> {
        let Some(colon) = stmt.text.find(':') else {
            return Err(self
                .err(stmt.span(), "expected a declaration 'NAME : REAL'")
                .with_hint_opt(missing_end(&stmt.keyword().0, "END_VAR")));
        };
        let name = stmt.text[..colon].trim();
        let kind = stmt.text[colon + 1..].trim();
        if name.is_empty() || !is_identifier(name) {
            return Err(self.err(
                stmt.line
                    .span_of(if name.is_empty() { stmt.text } else { name }),
                "expected a variable name (letters, digits and '_')",
            ));
        }
        if !kind.eq_ignore_ascii_case("REAL") {
            let span = stmt
                .line
                .span_of(if kind.is_empty() { stmt.text } else { kind });
            return Err(self.err(
                span,
                format!("variable '{name}': expected type REAL, found '{kind}' (fuzzy variables are REAL)"),
            ));
        }
        if self.inputs.iter().any(|d| d.name == name) || self.outputs.iter().any(|d| d.name == name)
        {
            return Err(self.err(
                stmt.line.span_of(name),
                format!("variable '{name}' is declared twice"),
            ));
        }
        if output {
            self.outputs.push(OutputDef::new(name, stmt.line));
            self.output_blocks.push(None);
            self.accu_set.push(false);
        } else {
            self.inputs.push(InputDef::new(name, stmt.line));
            self.input_blocks.push(None);
        }
        Ok(())
    }

    fn fuzzify(&mut self, stmt: &Stmt<'a>, name: &'a str) -> Result<usize, Diagnostic> {
        let Some(idx) = self.inputs.iter().position(|d| d.name == name) else {
            let message = if name.is_empty() {
                "expected the name of an input after FUZZIFY".to_owned()
            } else if self.outputs.iter().any(|d| d.name == name) {
                format!("'{name}' is an output: it is defuzzified (DEFUZZIFY), not fuzzified")
            } else {
                format!("FUZZIFY '{name}': no VAR_INPUT declares it")
            };
            return Err(self
                .err(stmt.span(), message)
                .with_hint_opt(did_you_mean(name, self.inputs.iter().map(|d| d.name))));
        };
        if let Some(first) = self.input_blocks[idx] {
            return Err(self
                .err(stmt.span(), format!("a second FUZZIFY block for '{name}'"))
                .with_label(first.span(), "the first"));
        }
        self.input_blocks[idx] = Some(*stmt);
        // Errors about the variable as a whole point at its FUZZIFY line.
        self.inputs[idx].line = stmt.line;
        Ok(idx)
    }

    fn defuzzify(&mut self, stmt: &Stmt<'a>, name: &'a str) -> Result<usize, Diagnostic> {
        let Some(idx) = self.outputs.iter().position(|d| d.name == name) else {
            let message = if name.is_empty() {
                "expected the name of an output after DEFUZZIFY".to_owned()
            } else if self.inputs.iter().any(|d| d.name == name) {
                format!("'{name}' is an input: it is fuzzified (FUZZIFY), not defuzzified")
            } else {
                format!("DEFUZZIFY '{name}': no VAR_OUTPUT declares it")
            };
            return Err(self
                .err(stmt.span(), message)
                .with_hint_opt(did_you_mean(name, self.outputs.iter().map(|d| d.name))));
        };
        if let Some(first) = self.output_blocks[idx] {
            return Err(self
                .err(
                    stmt.span(),
                    format!("a second DEFUZZIFY block for '{name}'"),
                )
                .with_label(first.span(), "the first"));
        }
        self.output_blocks[idx] = Some(*stmt);
        self.outputs[idx].line = stmt.line;
        Ok(idx)
    }
}

impl Parser<'_, '_> {
    /// ACCU stated in rule blocks (the standard's place) applies to the outputs whose
    /// DEFUZZIFY states none; the engine aggregates per output, so the blocks must agree.
    fn apply_block_accu(&mut self) -> Result<(), Diagnostic> {
        let Some(&(first, first_span)) = self.block_accu.first() else {
            return Ok(());
        };
        if let Some(&(_, span)) = self.block_accu.iter().find(|(s, _)| *s != first) {
            return Err(self
                .err(
                    span,
                    "rule blocks state different ACCU methods; the engine aggregates per output",
                )
                .with_label(first_span, "the first")
                .with_hint("state ACCU in each DEFUZZIFY block instead"));
        }
        for (output, set) in self.outputs.iter_mut().zip(&self.accu_set) {
            if !set {
                output.aggregation = first;
            }
        }
        Ok(())
    }

    /// An input or output without RANGE spans its terms' points and singletons (as
    /// jFuzzyLogic takes the universe from the terms).
    fn derive_ranges(&mut self) {
        fn span_of_terms(terms: &[TermDef<'_>]) -> Option<(f64, f64)> {
            let mut range: Option<(f64, f64)> = None;
            let mut widen = |x: f64| {
                if x.is_finite() {
                    range = Some(range.map_or((x, x), |(a, b)| (a.min(x), b.max(x))));
                }
            };
            for term in terms {
                match term.kind {
                    "Discrete" => term.params.iter().step_by(2).for_each(|p| widen(p.0)),
                    "Constant" => term.params.iter().for_each(|p| widen(p.0)),
                    _ => return None,
                }
            }
            range
        }
        for input in &mut self.inputs {
            if input.range.is_none() {
                // Input singletons are constant membership degrees (fuzzylite), not points.
                if input.terms.iter().all(|t| t.kind == "Discrete") {
                    input.range = span_of_terms(&input.terms);
                }
            }
        }
        for output in &mut self.outputs {
            if output.range.is_none() {
                output.range = span_of_terms(&output.terms);
            }
        }
    }
}

/// The first word of `text` and the trimmed rest.
fn split_name(text: &str) -> (&str, &str) {
    match text.split_once(char::is_whitespace) {
        Some((name, rest)) => (name, rest.trim()),
        None => (text, ""),
    }
}

/// A hint for a statement that opens the next block where the current one should have
/// been closed.
pub(super) fn missing_end(keyword: &str, closing: &str) -> Option<String> {
    keyword
        .starts_with("END_")
        .then(|| format!("this block ends with {closing}"))
}

fn is_identifier(name: &str) -> bool {
    name.chars()
        .all(|c| c.is_alphanumeric() || c == '_' || c == '.')
        && !name.starts_with(|c: char| c.is_ascii_digit())
}
