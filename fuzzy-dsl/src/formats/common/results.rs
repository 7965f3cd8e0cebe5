//! Readers' and writers' results as every format's public functions give them: a
//! reader's diagnostic becomes an [`Error`], and a closest-form writer's first note becomes
//! the refusal of the exact writer.

use fuzzy_core::System;

use crate::diagnostics::Diagnostic;
use crate::formats::ExportError;
use crate::Error;

/// Runs an importer's `read`, its diagnostic turned into an [`Error`] that renders it in
/// `source`.
pub(crate) fn read_with(
    source: &str,
    file_name: &str,
    read: impl FnOnce(&str, &str) -> Result<(System, Vec<Diagnostic>), Diagnostic>,
) -> Result<(System, Vec<Diagnostic>), Error> {
    read(source, file_name).map_err(|d| Error::invalid(vec![d], source, file_name))
}

/// The text a closest-form writer wrote, when it states the system exactly (no notes);
/// otherwise its first note, as an export error of `format`.
pub(crate) fn exactly(
    format: &'static str,
    (text, notes): (String, Vec<String>),
) -> Result<String, ExportError> {
    match notes.into_iter().next() {
        Some(note) => Err(ExportError::new(format, note)),
        None => Ok(text),
    }
}
