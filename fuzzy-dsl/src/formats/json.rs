//! JSON: `serde_json` of [`System`], both ways.

use fuzzy_core::System;

use crate::ast::Span;
use crate::diagnostics::Diagnostic;
use crate::Error;

use super::ExportError;

/// Reads a system from JSON and validates it ([`System::validate`]).
///
/// # Errors
/// [`Error::Invalid`] with a diagnostic at serde's line and column, or at the start
/// for a system that does not validate.
pub fn read(source: &str, file_name: &str) -> Result<System, Error> {
    read_diagnosed(source, file_name).map_err(|d| Error::invalid(vec![d], source, file_name))
}

fn read_diagnosed(source: &str, file_name: &str) -> Result<System, Diagnostic> {
    let system: System = serde_json::from_str(source).map_err(|error| {
        let offset = offset_of(source, error.line(), error.column());
        let message = error.to_string();
        // serde_json appends " at line L column C"; the diagnostic says where already.
        let message = message
            .split(" at line ")
            .next()
            .unwrap_or(&message)
            .to_owned();
        Diagnostic::new(
            source,
            file_name,
            Span::new(offset, offset),
            format!("invalid system json: {message}"),
        )
    })?;
    system.validate().map_err(|error| {
        Diagnostic::new(
            source,
            file_name,
            Span::new(0, 0),
            format!("invalid system: {error}"),
        )
    })?;
    Ok(system)
}

/// Writes a system as pretty-printed JSON.
///
/// # Errors
/// Non-finite numbers (JSON has no infinities; serde_json writes them as `null`, which
/// does not read back), for instance an infinite trapezoid shoulder.
pub fn write(system: &System) -> Result<String, ExportError> {
    let text = serde_json::to_string_pretty(system)
        .map_err(|e| ExportError::new("json", e.to_string()))?;
    // serde_json writes non-finite numbers as `null`, which does not read back.
    match serde_json::from_str::<System>(&text) {
        Ok(back) if back == *system => Ok(text),
        _ => Err(ExportError::new(
            "json",
            "the system holds a non-finite number (such as an infinite shoulder), which json cannot express",
        )),
    }
}

/// Byte offset of serde's 1-based line and column (column 0 means the line start).
fn offset_of(source: &str, line: usize, column: usize) -> usize {
    let mut offset = 0;
    for (idx, text) in source.split_inclusive('\n').enumerate() {
        if idx + 1 == line {
            return offset + column.saturating_sub(1).min(text.len());
        }
        offset += text.len();
    }
    source.len()
}
