//! File formats by extension: loading and saving a [`System`] as `.fz`, MATLAB `.fis`,
//! fuzzylite `.fll`, IEC 61131-7 `.fcl`, IT2-FLS toolbox `.t2fis` or JSON; one module per
//! format, and what the importers share in `common`.
//!
//! Reach for [`load_path`] and [`save_path`] (every error is a [`crate::Error`]); the
//! per-format modules ([`crate::fis`], [`crate::fll`], [`crate::fcl`], [`crate::t2fis`],
//! [`json`]) work on strings.

// A `Diagnostic` is large, but errors are the cold path: boxing it would only complicate
// every caller.
#![allow(clippy::result_large_err)]

pub mod fcl;
pub mod fis;
pub mod fll;
pub mod json;
pub mod t2fis;

pub(crate) mod common;

use std::fmt;
use std::path::Path;

use fuzzy_core::System;

use crate::Error;

pub use common::{number, write_number};

/// A file format the toolkit reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// The toolkit's own rule language (`.fz`).
    Fz,
    /// MATLAB Fuzzy Logic Toolbox (`.fis`), type-1 and type-2.
    Fis,
    /// The FuzzyLite Language (`.fll`).
    Fll,
    /// IEC 61131-7 Fuzzy Control Language (`.fcl`).
    Fcl,
    /// The open IT2-FLS toolbox of Taskin & Kumbasar (`.t2fis`).
    T2fis,
    /// `serde_json` of [`System`] (`.json`).
    Json,
}

impl Format {
    /// The format named by a path's extension (case-insensitive), if it is one of ours.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Format::from_extension(&ext)
    }

    /// The format of an extension without the dot (`"fis"`), case-insensitive.
    #[must_use]
    pub fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "fz" => Some(Format::Fz),
            "fis" => Some(Format::Fis),
            "fll" => Some(Format::Fll),
            "fcl" => Some(Format::Fcl),
            "t2fis" => Some(Format::T2fis),
            "json" => Some(Format::Json),
            _ => None,
        }
    }

    /// The usual extension, without the dot.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Format::Fz => "fz",
            Format::Fis => "fis",
            Format::Fll => "fll",
            Format::Fcl => "fcl",
            Format::T2fis => "t2fis",
            Format::Json => "json",
        }
    }

    /// Reads `source` in this format (`.fz` through [`crate::load_str`]); `overrides`
    /// replace `.fz` constants and must be empty for the other formats, which have none.
    ///
    /// # Errors
    /// [`Error::OverridesUnsupported`], or [`Error::Invalid`] with the diagnostics (every
    /// one of a `.fz` file, the first of the other formats).
    pub fn read(
        self,
        source: &str,
        file_name: &str,
        overrides: &[(&str, f64)],
    ) -> Result<System, Error> {
        if self != Format::Fz && !overrides.is_empty() {
            return Err(Error::OverridesUnsupported { format: self });
        }
        match self {
            Format::Fis => crate::fis::read(source, file_name),
            Format::Fll => crate::fll::read(source, file_name),
            Format::Fcl => crate::fcl::read(source, file_name),
            Format::T2fis => crate::t2fis::read(source, file_name),
            Format::Json => json::read(source, file_name),
            Format::Fz => crate::load_str(source, file_name, overrides),
        }
    }

    /// Writes `system` in this format (`.fz` through [`crate::write`]), exactly or not at
    /// all.
    ///
    /// # Errors
    /// [`Error::Export`] naming what the format cannot express ([`Error::Raise`] for
    /// `.fz`), including what [`Format::write_closest`] would write only in a closest form.
    pub fn write(self, system: &System) -> Result<String, Error> {
        Ok(match self {
            Format::Fis => crate::fis::write(system)?,
            Format::Fll => crate::fll::write(system)?,
            Format::Fcl => crate::fcl::write(system)?,
            Format::T2fis => crate::t2fis::write(system)?,
            Format::Json => json::write(system)?,
            Format::Fz => crate::write(system)?,
        })
    }

    /// Writes `system` in this format, stating in its closest form what the format cannot
    /// state exactly, with a note naming each difference: in `.fis` a no-fire policy other
    /// than MATLAB's middle of the range, an input or output clamped to its range, an
    /// integration other than MATLAB's 101 points and fuzzylite's `General` activation; in
    /// `.fll` and `.fcl` the engine's `General` activation without fuzzylite's 1e-6
    /// threshold; in `.fcl` a resolution other than fuzzylite's 100 midpoint slices and an
    /// input clamped to its range. The other formats state every setting.
    ///
    /// # Errors
    /// [`Error::Export`] naming what the format cannot express even approximately.
    pub fn write_closest(self, system: &System) -> Result<Written, Error> {
        let (text, notes) = match self {
            Format::Fis => crate::fis::write_closest(system)?,
            Format::Fll => crate::fll::write_closest(system)?,
            Format::Fcl => crate::fcl::write_closest(system)?,
            exact => (exact.write(system)?, Vec::new()),
        };
        Ok(Written { text, notes })
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.extension())
    }
}

/// What [`Format::write_closest`] wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Written {
    /// The file's text.
    pub text: String,
    /// Each setting the format could not state exactly, naming the variable or block and
    /// the difference; empty when the text states the system exactly.
    pub notes: Vec<String>,
}

/// A system loaded from a file, with what it was loaded from.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The system, validated.
    pub system: System,
    /// The text of the file (diagnostics and `explain` point into it).
    pub source: String,
    /// The format it was read as.
    pub format: Format,
}

/// Why a system could not be written in a format.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportError {
    /// The format's extension.
    pub format: &'static str,
    /// What it cannot express, naming the variable, term or rule.
    pub message: String,
}

impl ExportError {
    /// An export error for `format`.
    #[must_use]
    pub fn new(format: &'static str, message: impl Into<String>) -> Self {
        ExportError {
            format,
            message: message.into(),
        }
    }
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write .{}: {}", self.format, self.message)
    }
}

impl std::error::Error for ExportError {}

/// The extensions [`Format::from_path`] knows, in words.
pub const EXTENSIONS: &str = ".fz, .fis, .fll, .fcl, .t2fis or .json";

/// Loads a system from `path`, choosing the format by extension, with the text it was
/// read from and its format ([`crate::load_file`] gives the system alone).
///
/// `overrides` replace named constants of `.fz` files; other formats have none and refuse
/// a non-empty list.
///
/// # Errors
/// [`Error`]: unreadable file, unknown extension, overrides for a format without
/// constants, or the diagnostics of invalid text.
pub fn load_path(path: &Path, overrides: &[(&str, f64)]) -> Result<Loaded, Error> {
    let display = path.display().to_string();
    let file_name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or(&display);
    load_named(path, file_name, overrides)
}

/// [`load_path`], the diagnostics locating the file as `file_name`.
pub(crate) fn load_named(
    path: &Path,
    file_name: &str,
    overrides: &[(&str, f64)],
) -> Result<Loaded, Error> {
    let format = Format::from_path(path).ok_or_else(|| Error::UnknownFormat {
        path: path.to_path_buf(),
    })?;
    let source = crate::files::read_source(path).map_err(|error| Error::Read {
        path: path.to_path_buf(),
        error,
    })?;
    if format != Format::Fz && !overrides.is_empty() {
        return Err(Error::OverridesUnsupported { format });
    }
    let system = format.read(&source, file_name, overrides)?;
    Ok(Loaded {
        system,
        source,
        format,
    })
}

/// Saves `system` to `path` in the format named by its extension, whole or not at all.
///
/// # Errors
/// [`Error`]: unknown extension, a system the format cannot express, or an I/O error.
pub fn save_path(system: &System, path: &Path) -> Result<(), Error> {
    let format = Format::from_path(path).ok_or_else(|| Error::UnknownFormat {
        path: path.to_path_buf(),
    })?;
    let text = format.write(system)?;
    crate::files::write(path, text.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_from_extensions() {
        assert_eq!(Format::from_path(Path::new("a/b.FIS")), Some(Format::Fis));
        assert_eq!(Format::from_path(Path::new("x.t2fis")), Some(Format::T2fis));
        assert_eq!(Format::from_path(Path::new("x.fll")), Some(Format::Fll));
        assert_eq!(Format::from_path(Path::new("x.FCL")), Some(Format::Fcl));
        assert_eq!(Format::from_path(Path::new("x.json")), Some(Format::Json));
        assert_eq!(Format::from_path(Path::new("x.fz")), Some(Format::Fz));
        assert_eq!(Format::from_path(Path::new("x.txt")), None);
        assert_eq!(Format::from_path(Path::new("noext")), None);
    }
}
