//! Lines of a source with their byte offsets, and the spans of their parts, so that every
//! importer's diagnostics point at the line and column they are about.

use crate::ast::Span;
use crate::diagnostics::Diagnostic;

/// A line of a source with its byte offset.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Line<'a> {
    /// The text, without the line break.
    pub text: &'a str,
    /// Byte offset of `text` in the source.
    pub start: usize,
}

impl Line<'_> {
    /// The span of `part`, a subslice of `self.text`.
    pub fn span_of(&self, part: &str) -> Span {
        let offset = part.as_ptr() as usize - self.text.as_ptr() as usize;
        debug_assert!(
            offset <= self.text.len(),
            "part must be a subslice of the line"
        );
        Span::new(self.start + offset, self.start + offset + part.len())
    }

    /// The span of the trimmed line.
    pub fn span(&self) -> Span {
        self.span_of(self.text.trim())
    }
}

/// The lines of `source`, each without its `\n` or `\r\n`.
pub(crate) fn lines(source: &str) -> Vec<Line<'_>> {
    let mut out = Vec::new();
    let mut start = 0;
    for raw in source.split_inclusive('\n') {
        let text = raw.strip_suffix('\n').unwrap_or(raw);
        let text = text.strip_suffix('\r').unwrap_or(text);
        out.push(Line { text, start });
        start += raw.len();
    }
    out
}

/// Whitespace-separated words of a subslice of a line, with their spans.
pub(crate) fn words<'a>(line: &Line<'a>, part: &'a str) -> Vec<(&'a str, Span)> {
    part.split_whitespace()
        .map(|w| (w, line.span_of(w)))
        .collect()
}

/// Shorthand for a diagnostic.
pub(crate) fn diag(
    source: &str,
    file_name: &str,
    span: Span,
    message: impl Into<String>,
) -> Diagnostic {
    Diagnostic::new(source, file_name, span, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_keep_offsets() {
        let source = "ab\r\ncd\n\nef";
        let ls = lines(source);
        assert_eq!(ls.len(), 4);
        assert_eq!(ls[1].text, "cd");
        assert_eq!(ls[1].start, 4);
        assert_eq!(&source[ls[3].start..], "ef");
        let w = words(&ls[1], ls[1].text);
        assert_eq!(w[0].1, Span::new(4, 6));
        assert!(w[0].1.same_range(&Span::new(4, 6)));
    }
}
