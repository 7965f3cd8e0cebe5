//! The INI-like layout of `.fis` and `.t2fis` files: `[Section]` headers, `Key=Value`
//! entries and the values they hold (strings, counts, ranges, arrays, MF lines).

use crate::ast::Span;
use crate::diagnostics::Diagnostic;
use crate::formats::common::{diag, lines, parse_number, Line};

/// A `Key=Value` line.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Entry<'a> {
    pub key: &'a str,
    pub value: &'a str,
    pub line: Line<'a>,
}

impl Entry<'_> {
    pub fn value_span(&self) -> Span {
        self.line.span_of(self.value)
    }
}

/// A `[Name]` section.
#[derive(Debug)]
pub(crate) struct Section<'a> {
    pub name: &'a str,
    pub header: Line<'a>,
    pub entries: Vec<Entry<'a>>,
    /// The non-empty, non-comment lines (the rules of `[Rules]`).
    pub raw: Vec<Line<'a>>,
}

impl<'a> Section<'a> {
    pub fn get(&self, key: &str) -> Option<&Entry<'a>> {
        self.entries.iter().find(|e| e.key == key)
    }
}

/// A parsed file: its sections in order.
pub(crate) struct Ini<'a> {
    pub sections: Vec<Section<'a>>,
    pub source: &'a str,
    pub file_name: &'a str,
}

/// Largest number of membership functions, inputs, outputs or rules accepted (a guard
/// against absurd counts in broken files).
pub const MAX_COUNT: usize = 100_000;

impl<'a> Ini<'a> {
    pub fn parse(source: &'a str, file_name: &'a str) -> Result<Self, Diagnostic> {
        let mut sections: Vec<Section<'a>> = Vec::new();
        for line in lines(source) {
            let text = line.text.trim();
            if text.is_empty() || text.starts_with('%') || text.starts_with('#') {
                continue;
            }
            if let Some(rest) = text.strip_prefix('[') {
                if let Some(name) = rest.strip_suffix(']') {
                    sections.push(Section {
                        name: name.trim(),
                        header: line,
                        entries: Vec::new(),
                        raw: Vec::new(),
                    });
                    continue;
                }
                if sections.last().is_none_or(|s| s.name != "Rules") {
                    return Err(diag(
                        source,
                        file_name,
                        line.span_of(text),
                        "expected ']' to close the section name",
                    ));
                }
            }
            let Some(section) = sections.last_mut() else {
                return Err(diag(
                    source,
                    file_name,
                    line.span_of(text),
                    "expected a section such as '[System]'",
                ));
            };
            section.raw.push(line);
            if section.name == "Rules" {
                continue;
            }
            let Some(eq) = text.find('=') else {
                return Err(diag(
                    source,
                    file_name,
                    line.span_of(text),
                    "expected 'Key=Value'",
                ));
            };
            let key = text[..eq].trim();
            let value = text[eq + 1..].trim();
            section.entries.push(Entry { key, value, line });
        }
        Ok(Ini {
            sections,
            source,
            file_name,
        })
    }

    pub fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        diag(self.source, self.file_name, span, message)
    }

    pub fn section(&self, name: &str) -> Option<&Section<'a>> {
        self.sections.iter().find(|s| s.name == name)
    }

    /// The section of input or output `idx` (1-based), `kind` being `Input` or `Output`.
    pub fn variable_section(&self, kind: &str, idx: usize) -> Result<&Section<'a>, Diagnostic> {
        let name = format!("{kind}{idx}");
        self.section(&name).ok_or_else(|| {
            self.err(
                self.end(),
                format!("missing section [{name}] (Num{kind}s says there are at least {idx})"),
            )
        })
    }

    /// The end of the file, for "missing" errors.
    pub fn end(&self) -> Span {
        Span::new(self.source.len(), self.source.len())
    }

    /// A required entry.
    pub fn require<'s>(
        &self,
        section: &'s Section<'a>,
        key: &str,
    ) -> Result<&'s Entry<'a>, Diagnostic> {
        section.get(key).ok_or_else(|| {
            self.err(
                section.header.span(),
                format!("section [{}] has no '{key}'", section.name),
            )
        })
    }

    /// A quoted string value `'text'`.
    pub fn string(&self, entry: &Entry<'a>) -> Result<&'a str, Diagnostic> {
        unquote(entry.value).ok_or_else(|| {
            self.err(
                entry.value_span(),
                "expected a quoted string such as 'name'",
            )
        })
    }

    /// A whole-number value.
    pub fn count(&self, entry: &Entry<'a>) -> Result<usize, Diagnostic> {
        let v = parse_number(entry.value)
            .ok_or_else(|| self.err(entry.value_span(), "expected a number"))?;
        if v < 0.0 || v.fract() != 0.0 || v > MAX_COUNT as f64 {
            return Err(self.err(
                entry.value_span(),
                format!("expected a whole number up to {MAX_COUNT}"),
            ));
        }
        Ok(v as usize)
    }

    /// A `[a b]` range.
    pub fn range(&self, entry: &Entry<'a>) -> Result<(f64, f64), Diagnostic> {
        let (values, span) = self.array(&entry.line, entry.value)?;
        match values[..] {
            [min, max] => Ok((min, max)),
            _ => Err(self.err(span, "expected a range '[MIN MAX]'")),
        }
    }

    /// A `[a b c]` array of numbers (commas or spaces between them).
    pub fn array(&self, line: &Line<'a>, text: &'a str) -> Result<(Vec<f64>, Span), Diagnostic> {
        let span = line.span_of(text);
        let inner = text
            .strip_prefix('[')
            .and_then(|t| t.strip_suffix(']'))
            .ok_or_else(|| self.err(span, "expected numbers in brackets such as '[0 1]'"))?;
        let mut values = Vec::new();
        for word in inner
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|w| !w.is_empty())
        {
            let v = parse_number(word).ok_or_else(|| {
                self.err(
                    line.span_of(word),
                    format!("expected a number, found '{word}'"),
                )
            })?;
            values.push(v);
        }
        Ok((values, span))
    }

    /// An MF line value `'name':'type',[params]` with what follows the parameters.
    pub fn mf(&self, entry: &Entry<'a>) -> Result<MfSpec<'a>, Diagnostic> {
        let value = entry.value;
        let bad = || self.err(entry.value_span(), "expected 'NAME':'TYPE',[PARAMETERS]");
        let colon = find_outside_quotes(value, ':').ok_or_else(bad)?;
        let name_text = value[..colon].trim();
        let name = unquote(name_text).ok_or_else(bad)?;
        let rest = &value[colon + 1..];
        let comma = find_outside_quotes(rest, ',').ok_or_else(bad)?;
        let kind_text = rest[..comma].trim();
        let kind = unquote(kind_text).ok_or_else(bad)?;
        let after = rest[comma + 1..].trim_start();
        if !after.starts_with('[') {
            return Err(self.err(
                entry.line.span_of(after),
                "expected parameters in brackets such as '[0 1 2]'",
            ));
        }
        let close = after
            .find(']')
            .ok_or_else(|| self.err(entry.line.span_of(after), "expected ']'"))?;
        let params_text = &after[..=close];
        let tail = after[close + 1..].trim();
        Ok(MfSpec {
            name,
            name_span: entry.line.span_of(name_text),
            kind,
            kind_span: entry.line.span_of(kind_text),
            params_text,
            params_span: entry.line.span_of(params_text),
            tail,
            line: entry.line,
        })
    }
}

/// The parts of an MF line.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MfSpec<'a> {
    pub name: &'a str,
    pub name_span: Span,
    pub kind: &'a str,
    pub kind_span: Span,
    pub params_text: &'a str,
    pub params_span: Span,
    /// What follows `]` (type-2 scale and lag), trimmed, without its leading comma.
    pub tail: &'a str,
    pub line: Line<'a>,
}

fn unquote(text: &str) -> Option<&str> {
    text.strip_prefix('\'')?.strip_suffix('\'')
}

fn find_outside_quotes(text: &str, needle: char) -> Option<usize> {
    let mut quoted = false;
    for (idx, c) in text.char_indices() {
        if c == '\'' {
            quoted = !quoted;
        } else if c == needle && !quoted {
            return Some(idx);
        }
    }
    None
}
