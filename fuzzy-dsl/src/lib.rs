//! fuzzy-dsl: the rule-file language of fuzzy-toolkit (`.fz` files), its diagnostics,
//! and the MATLAB `.fis` / `.t2fis` and fuzzylite `.fll` importers and exporters
//! ([`fis`], [`t2fis`], [`fll`], by file extension in [`formats`]).
//!
//! Reach for [`load_file`] (any format, by extension) or [`load_str`] (rule-file text)
//! first: they give a validated [`fuzzy_core::System`], or an [`Error`] whose `Display`
//! is the diagnostics rendered like rustc (file, line, column, the source line and a
//! caret). Every operation of the crate returns that one [`Error`]. The steps are also available apart: [`parse`] gives the spanned syntax tree
//! ([`ast::File`]), [`print()`] formats one canonically, [`lower()`] builds the system,
//! and [`raise`] (with [`write`]) turns a system back into a tree (a rule file).
//!
//! ```
//! let source = r#"
//! let width = 0.5
//!
//! input E in [-1, 1] {
//!   N = tri(-1 - width, -1, 0)
//!   P = tri(0, 1, 1 + width)
//! }
//!
//! output U in [-1, 1] {
//!   N = -1
//!   P = 1
//! }
//!
//! rules {
//!   if E is N then U is N
//!   if E is P then U is P
//! }
//! "#;
//! let system = fuzzy_dsl::load_str(source, "example.fz", &[("width", 0.25)])?;
//! assert_eq!(system.inputs()[0].terms().len(), 2);
//!
//! let broken = "input E in [-1, 1] { N = tri(-1, -1, 0) }\noutput U in [0, 1] { Z = 0 }\nrules { if E is M then U is Z }";
//! let error = fuzzy_dsl::load_str(broken, "broken.fz", &[]).unwrap_err();
//! let shown = error.to_string();
//! assert!(shown.starts_with("error: unknown term 'M' of input 'E'\n --> broken.fz:3:17"));
//! assert!(shown.contains("3 | rules { if E is M then U is Z }\n  |                 ^"));
//! # Ok::<(), fuzzy_dsl::Error>(())
//! ```
//!
//! The language is described in the crate README.

pub mod ast;
pub mod codegen;
pub mod conformance;
pub mod diagnostics;
mod error;
pub mod files;
pub mod formats;
pub mod formula;
mod lower;
mod parse;
mod print;
mod raise;

use std::path::Path;

pub use diagnostics::{render, Diagnostic, Label};
pub use error::Error;
pub use formats::{fcl, fis, fll, t2fis};
pub use parse::{MAX_CONDITION_DEPTH, MAX_DEPTH, MAX_NESTING, MAX_SOURCE_LEN};
pub use print::print;
pub use raise::{raise, RaiseError};

/// Parses a rule file into its spanned syntax tree.
///
/// # Errors
///
/// [`Error::Invalid`] with the syntax error.
pub fn parse(source: &str, file_name: &str) -> Result<ast::File, Error> {
    parse::parse(source, file_name).map_err(|d| Error::invalid(d, source, file_name))
}

/// Writes a system as a rule file: [`raise`] then [`print()`]. Loading the text gives
/// the same system back.
///
/// # Errors
///
/// [`Error::Raise`] for what the language cannot say (see [`raise`]).
pub fn write(system: &fuzzy_core::System) -> Result<String, Error> {
    raise(system).map(|file| print(&file)).map_err(Error::Raise)
}

/// Builds the system described by a parsed file.
///
/// `source` and `file_name` must be those the file was parsed from (they locate the
/// diagnostics). `overrides` replace `let` constants by name.
///
/// # Errors
///
/// [`Error::Invalid`] with every problem found: unknown or duplicate names, bad
/// parameters, settings or tables.
pub fn lower(
    file: &ast::File,
    source: &str,
    file_name: &str,
    overrides: &[(&str, f64)],
) -> Result<fuzzy_core::System, Error> {
    lower::lower(file, source, file_name, overrides)
        .map_err(|d| Error::invalid(d, source, file_name))
}

/// Parses and lowers a rule file: text to a validated system.
///
/// `overrides` replace the values of `let` constants, as in
/// `load_str(source, "pd.fz", &[("alpha", 0.5)])`; a name that is no constant of the
/// file is an error.
///
/// # Errors
///
/// [`Error::Invalid`] with the syntax error or every problem found while lowering; its
/// `Display` shows them with their lines and carets.
pub fn load_str(
    source: &str,
    file_name: &str,
    overrides: &[(&str, f64)],
) -> Result<fuzzy_core::System, Error> {
    let file = parse(source, file_name)?;
    lower(&file, source, file_name, overrides)
}

/// Reads and loads a file in any format the toolkit reads, chosen by its extension
/// (`.fz`, `.fis`, `.fll`, `.t2fis`, `.json`; see [`formats::load_path`] for the source
/// text and format too). `overrides` replace `let` constants of `.fz` files.
///
/// # Errors
///
/// [`Error::Read`] when the file cannot be read (or is not UTF-8),
/// [`Error::UnknownFormat`] for another extension, [`Error::OverridesUnsupported`] for
/// overrides on another format, [`Error::Invalid`] with the diagnostics otherwise.
pub fn load_file(
    path: impl AsRef<Path>,
    overrides: &[(&str, f64)],
) -> Result<fuzzy_core::System, Error> {
    // Diagnostics locate the file by the path given, as compilers do.
    let path = path.as_ref();
    formats::load_named(path, &path.display().to_string(), overrides).map(|loaded| loaded.system)
}
