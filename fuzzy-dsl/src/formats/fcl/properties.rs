//! The statements inside FCL blocks: ranges, terms, norms, defuzzifiers, defaults and the
//! other properties of variables and rule blocks.

use fuzzy_core::{Defuzzifier, SNorm, TNorm};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::{canonical, lookup, lookup_ignore_case, parse_number, Names};
use crate::formats::fll::{TermDef, SNORM_NAMES, TNORM_NAMES};

use super::names::{
    dual_of_snorm, dual_of_tnorm, fll_name, FCL_DEFUZZIFIERS, FCL_SNORMS, FCL_TNORMS,
};
use super::reader::{missing_end, Parser, Stmt};

impl<'a> Parser<'_, 'a> {
    /// The value after `KEY :` or `KEY :=` (either is accepted wherever one is written).
    fn value(&self, stmt: &Stmt<'a>, keyword: &str, rest: &'a str) -> Result<&'a str, Diagnostic> {
        let value = rest
            .strip_prefix(":=")
            .or_else(|| rest.strip_prefix(':'))
            .ok_or_else(|| {
                let at = if rest.is_empty() {
                    stmt.span()
                } else {
                    stmt.line.span_of(rest)
                };
                self.err(at, format!("expected ':' or ':=' after {keyword}"))
            })?
            .trim();
        if value.is_empty() {
            return Err(self.err(stmt.span(), format!("expected a value after {keyword}")));
        }
        Ok(value)
    }

    pub(super) fn input_property(
        &mut self,
        input: usize,
        stmt: &Stmt<'a>,
        keyword: &str,
        rest: &'a str,
    ) -> Result<(), Diagnostic> {
        match keyword {
            "RANGE" => {
                let range = self.range(stmt, rest)?;
                self.inputs[input].range = Some(range);
            }
            "TERM" => {
                let term = self.term(stmt, rest)?;
                self.inputs[input].terms.push(term);
            }
            "ENABLED" => self.enabled_variable(stmt, keyword, rest)?,
            _ => {
                return Err(self
                    .err(
                        stmt.span(),
                        format!("unknown or misplaced statement '{}' in FUZZIFY", stmt.text),
                    )
                    .with_hint_opt(
                        did_you_mean(keyword, ["RANGE", "TERM", "ENABLED"])
                            .or_else(|| missing_end(keyword, "END_FUZZIFY")),
                    ))
            }
        }
        Ok(())
    }

    pub(super) fn output_property(
        &mut self,
        output: usize,
        stmt: &Stmt<'a>,
        keyword: &str,
        rest: &'a str,
    ) -> Result<(), Diagnostic> {
        match keyword {
            "RANGE" => {
                let range = self.range(stmt, rest)?;
                self.outputs[output].range = Some(range);
            }
            "TERM" => {
                let term = self.term(stmt, rest)?;
                self.outputs[output].terms.push(term);
            }
            "METHOD" => {
                let value = self.value(stmt, keyword, rest)?;
                self.outputs[output].defuzzifier = self.defuzzifier(stmt, value)?;
            }
            "ACCU" => {
                let value = self.value(stmt, keyword, rest)?;
                self.outputs[output].aggregation = self.snorm(stmt, value)?;
                self.accu_set[output] = true;
            }
            "DEFAULT" => {
                let value = self.value(stmt, keyword, rest)?;
                self.default(output, stmt, value)?;
            }
            "LOCK" => {
                let value = self.value(stmt, keyword, rest)?;
                for flag in value.split(['|', ',']).map(str::trim) {
                    if flag.eq_ignore_ascii_case("PREVIOUS") {
                        self.outputs[output].lock_previous = true;
                    } else if flag.eq_ignore_ascii_case("RANGE") {
                        self.outputs[output].lock_range = true;
                    } else {
                        let at = if flag.is_empty() {
                            stmt.span()
                        } else {
                            stmt.line.span_of(flag)
                        };
                        return Err(
                            self.err(at, format!("expected PREVIOUS or RANGE, found '{flag}'"))
                        );
                    }
                }
                self.check_default(output, stmt)?;
            }
            "ENABLED" => self.enabled_variable(stmt, keyword, rest)?,
            _ => {
                let known = [
                    "RANGE", "TERM", "METHOD", "ACCU", "DEFAULT", "LOCK", "ENABLED",
                ];
                return Err(self
                    .err(
                        stmt.span(),
                        format!(
                            "unknown or misplaced statement '{}' in DEFUZZIFY",
                            stmt.text
                        ),
                    )
                    .with_hint_opt(
                        did_you_mean(keyword, known)
                            .or_else(|| missing_end(keyword, "END_DEFUZZIFY")),
                    ));
            }
        }
        Ok(())
    }

    pub(super) fn block_property(
        &mut self,
        stmt: &Stmt<'a>,
        keyword: &str,
        rest: &'a str,
    ) -> Result<(), Diagnostic> {
        let block_idx = self.blocks.len() - 1;
        match keyword {
            "AND" => {
                let value = self.value(stmt, keyword, rest)?;
                let t = self.tnorm(stmt, value)?;
                let block = &mut self.blocks[block_idx];
                block.conjunction = t;
            }
            "OR" => {
                let value = self.value(stmt, keyword, rest)?;
                let s = self.snorm(stmt, value)?;
                self.blocks[block_idx].disjunction = s;
            }
            "ACT" => {
                let value = self.value(stmt, keyword, rest)?;
                let t = self.tnorm(stmt, value)?;
                self.blocks[block_idx].implication = t;
            }
            "ACCU" => {
                let value = self.value(stmt, keyword, rest)?;
                let s = self.snorm(stmt, value)?;
                self.block_accu.push((s, stmt.span()));
            }
            "ENABLED" => {
                let value = self.value(stmt, keyword, rest)?;
                self.blocks[block_idx].enabled = self.boolean(stmt, value)?;
            }
            "RULE" => {
                // `RULE n : text`; the number is a label (fuzzylite ignores it too).
                let Some(colon) = rest.find(':') else {
                    return Err(self.err(stmt.span(), "expected 'RULE n : IF ... THEN ...'"));
                };
                let label = rest[..colon].trim();
                if label.is_empty() || label.contains(char::is_whitespace) {
                    let at = if label.is_empty() {
                        stmt.span()
                    } else {
                        stmt.line.span_of(label)
                    };
                    return Err(self.err(at, "expected a rule number before ':'"));
                }
                let text = rest[colon + 1..].trim();
                if text.is_empty() {
                    return Err(self.err(stmt.span(), "expected the rule after 'RULE n :'"));
                }
                self.blocks[block_idx].rules.push((stmt.line, text));
            }
            _ => {
                let known = ["AND", "OR", "ACT", "ACCU", "ENABLED", "RULE"];
                return Err(self
                    .err(
                        stmt.span(),
                        format!(
                            "unknown or misplaced statement '{}' in RULEBLOCK",
                            stmt.text
                        ),
                    )
                    .with_hint_opt(
                        did_you_mean(keyword, known)
                            .or_else(|| missing_end(keyword, "END_RULEBLOCK")),
                    ));
            }
        }
        // IEC 61131-7 pairs AND and OR by De Morgan's laws; state the dual of the one given.
        let block = &mut self.blocks[block_idx];
        if matches!(keyword, "AND" | "OR") {
            match (block.conjunction, block.disjunction) {
                (Some(t), None) => block.disjunction = dual_of_tnorm(t),
                (None, Some(s)) => block.conjunction = dual_of_snorm(s),
                _ => {}
            }
        }
        Ok(())
    }

    fn enabled_variable(
        &self,
        stmt: &Stmt<'a>,
        keyword: &str,
        rest: &'a str,
    ) -> Result<(), Diagnostic> {
        let value = self.value(stmt, keyword, rest)?;
        if self.boolean(stmt, value)? {
            Ok(())
        } else {
            Err(self.err(stmt.span(), "disabled variables are not supported"))
        }
    }

    fn boolean(&self, stmt: &Stmt<'a>, value: &'a str) -> Result<bool, Diagnostic> {
        if value.eq_ignore_ascii_case("TRUE") {
            Ok(true)
        } else if value.eq_ignore_ascii_case("FALSE") {
            Ok(false)
        } else {
            Err(self.err(stmt.line.span_of(value), "expected TRUE or FALSE"))
        }
    }

    /// `RANGE := (MIN .. MAX)`.
    pub(super) fn range(&self, stmt: &Stmt<'a>, rest: &'a str) -> Result<(f64, f64), Diagnostic> {
        let value = self.value(stmt, "RANGE", rest)?;
        let shape = || self.err(stmt.line.span_of(value), "expected '(MIN .. MAX)'");
        let inner = value
            .strip_prefix('(')
            .and_then(|v| v.strip_suffix(')'))
            .ok_or_else(shape)?;
        let (min, max) = inner.split_once("..").ok_or_else(shape)?;
        let number = |text: &'a str| {
            let text = text.trim();
            parse_number(text).ok_or_else(|| {
                let at = if text.is_empty() {
                    stmt.line.span_of(value)
                } else {
                    stmt.line.span_of(text)
                };
                self.err(at, format!("expected a number, found '{text}'"))
            })
        };
        Ok((number(min)?, number(max)?))
    }

    /// `TERM NAME := points | number | CLASS PARAMETERS...`.
    fn term(&self, stmt: &Stmt<'a>, rest: &'a str) -> Result<TermDef<'a>, Diagnostic> {
        let Some((name, body)) = rest.split_once(":=") else {
            return Err(self.err(stmt.span(), "expected 'TERM NAME := ...'"));
        };
        let name = name.trim();
        let body = body.trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            let at = if name.is_empty() {
                stmt.span()
            } else {
                stmt.line.span_of(name)
            };
            return Err(self.err(at, "expected a term name without spaces"));
        }
        let span = stmt.span();
        if body.is_empty() {
            return Err(self.err(
                span,
                format!("term '{name}': expected a membership function"),
            ));
        }
        let body_span = stmt.line.span_of(body);
        if body.starts_with('(') {
            let params = self.points(stmt, name, body)?;
            return Ok(TermDef {
                name,
                kind: "Discrete",
                params,
                formula: None,
                span,
                kind_span: body_span,
            });
        }
        let mut words = body.split_whitespace();
        let first = words.next().unwrap_or(body);
        let first_span = stmt.line.span_of(first);
        if let Some(value) = parse_number(first) {
            if let Some(extra) = words.next() {
                return Err(self.err(
                    stmt.line.span_of(extra),
                    format!("term '{name}': a singleton is one number, found '{extra}' after it"),
                ));
            }
            return Ok(TermDef {
                name,
                kind: "Constant",
                params: vec![(value, first_span)],
                formula: None,
                span,
                kind_span: first_span,
            });
        }
        if first == "Function" {
            let formula = body[first.len()..].trim();
            if formula.is_empty() {
                return Err(self.err(
                    first_span,
                    format!("term '{name}': a Function term needs a formula"),
                ));
            }
            return Ok(TermDef {
                name,
                kind: first,
                params: Vec::new(),
                formula: Some((formula, stmt.line.span_of(formula))),
                span,
                kind_span: first_span,
            });
        }
        if !first.starts_with(|c: char| c.is_ascii_alphabetic()) {
            return Err(self.err(
                first_span,
                format!("term '{name}': expected points '(x, y) ...', a number or a term type, found '{first}'"),
            ));
        }
        let mut params = Vec::new();
        for word in words {
            let v = parse_number(word).ok_or_else(|| {
                self.err(
                    stmt.line.span_of(word),
                    format!("expected a number, found '{word}'"),
                )
            })?;
            params.push((v, stmt.line.span_of(word)));
        }
        Ok(TermDef {
            name,
            kind: first,
            params,
            formula: None,
            span,
            kind_span: first_span,
        })
    }

    /// `(x, y) (x, y) ...`, flattened to x, y, x, y, ...
    fn points(
        &self,
        stmt: &Stmt<'a>,
        name: &str,
        body: &'a str,
    ) -> Result<Vec<(f64, Span)>, Diagnostic> {
        let mut params = Vec::new();
        let mut rest = body.trim_start();
        while !rest.is_empty() {
            let Some(inner_start) = rest.strip_prefix('(') else {
                let word = rest.split_whitespace().next().unwrap_or(rest);
                return Err(self.err(
                    stmt.line.span_of(word),
                    format!("term '{name}': expected '(' to start a point, found '{word}'"),
                ));
            };
            let Some(close) = inner_start.find(')') else {
                return Err(self.err(
                    stmt.line.span_of(rest),
                    format!("term '{name}': expected ')' to close the point"),
                ));
            };
            let inner = &inner_start[..close];
            let Some((x, y)) = inner.split_once(',') else {
                return Err(self.err(
                    stmt.line.span_of(&rest[..close + 2]),
                    format!("term '{name}': expected a point '(x, y)'"),
                ));
            };
            for part in [x, y] {
                let part = part.trim();
                let at = if part.is_empty() {
                    stmt.line.span_of(&rest[..close + 2])
                } else {
                    stmt.line.span_of(part)
                };
                let v = parse_number(part).ok_or_else(|| {
                    self.err(
                        at,
                        format!("term '{name}': expected a number, found '{part}' (points named by variables are not supported)"),
                    )
                })?;
                params.push((v, at));
            }
            rest = inner_start[close + 1..].trim_start();
        }
        Ok(params)
    }

    fn tnorm(&self, stmt: &Stmt<'a>, value: &'a str) -> Result<Option<TNorm>, Diagnostic> {
        self.norm(stmt, value, FCL_TNORMS, TNORM_NAMES, "t-norm")
    }

    fn snorm(&self, stmt: &Stmt<'a>, value: &'a str) -> Result<Option<SNorm>, Diagnostic> {
        self.norm(stmt, value, FCL_SNORMS, SNORM_NAMES, "s-norm")
    }

    /// A norm by its FCL name (any case) or fuzzylite's, `NONE` for none.
    fn norm<T: Copy>(
        &self,
        stmt: &Stmt<'a>,
        value: &'a str,
        fcl_names: &Names<T>,
        fll_names: &Names<T>,
        what: &str,
    ) -> Result<Option<T>, Diagnostic> {
        if value.eq_ignore_ascii_case("NONE") {
            return Ok(None);
        }
        if let Some(norm) =
            lookup_ignore_case(fcl_names, value).or_else(|| lookup(fll_names, value))
        {
            return Ok(Some(norm));
        }
        let names = canonical(fcl_names).chain(canonical(fll_names));
        Err(self
            .err(
                stmt.line.span_of(value),
                format!("unknown {what} '{value}'"),
            )
            .with_hint_opt(did_you_mean(&value.to_ascii_uppercase(), names)))
    }

    fn defuzzifier(
        &self,
        stmt: &Stmt<'a>,
        value: &'a str,
    ) -> Result<Option<(Defuzzifier, Option<usize>)>, Diagnostic> {
        if value.eq_ignore_ascii_case("NONE") {
            return Ok(None);
        }
        let found = FCL_DEFUZZIFIERS
            .iter()
            .find(|(n, _, _)| n.eq_ignore_ascii_case(value) || value == fll_name(n))
            .map(|(_, _, d)| *d);
        match found {
            Some(d) => Ok(Some((d, None))),
            None => {
                let mut hint = did_you_mean(
                    &value.to_ascii_uppercase(),
                    FCL_DEFUZZIFIERS.iter().map(|(n, _, _)| *n),
                );
                if value.contains(char::is_whitespace) {
                    hint = Some("FCL states no resolution: fuzzylite integrates 100 slices".into());
                }
                Err(self
                    .err(
                        stmt.line.span_of(value),
                        format!("unknown defuzzification method '{value}'"),
                    )
                    .with_hint_opt(hint))
            }
        }
    }

    /// `DEFAULT := VALUE [| NC]` or `DEFAULT := NC`.
    fn default(
        &mut self,
        output: usize,
        stmt: &Stmt<'a>,
        value: &'a str,
    ) -> Result<(), Diagnostic> {
        let mut parts = value.split('|').map(str::trim);
        let first = parts.next().unwrap_or(value);
        let second = parts.next();
        if let Some(extra) = parts.next() {
            return Err(self.err(stmt.line.span_of(value), format!("unexpected '| {extra}'")));
        }
        let def = &mut self.outputs[output];
        if first.eq_ignore_ascii_case("NC") && second.is_none() {
            def.lock_previous = true;
            def.default = f64::NAN;
        } else {
            def.default = parse_number(first).ok_or_else(|| {
                self.reader.err(
                    stmt.line.span_of(first),
                    format!("expected a number or NC, found '{first}'"),
                )
            })?;
            match second {
                None => {}
                Some(nc) if nc.eq_ignore_ascii_case("NC") => def.lock_previous = true,
                Some(other) => {
                    let at = if other.is_empty() {
                        stmt.line.span_of(value)
                    } else {
                        stmt.line.span_of(other)
                    };
                    return Err(self.err(at, format!("expected NC after '|', found '{other}'")));
                }
            }
        }
        self.check_default(output, stmt)
    }

    fn check_default(&self, output: usize, stmt: &Stmt<'a>) -> Result<(), Diagnostic> {
        let def = &self.outputs[output];
        if def.lock_previous && !def.default.is_nan() {
            return Err(self.err(
                stmt.span(),
                format!(
                    "output '{}': a DEFAULT value together with NC (or LOCK : PREVIOUS) is not supported (the engine's previous value is NaN before the first)",
                    def.name
                ),
            ).with_hint("write DEFAULT := NC, or drop NC"));
        }
        Ok(())
    }
}
