//! What the importers and exporters share, written once: lines and spans of a source,
//! numbers read and written the same way, tables of names, unique term names, and the
//! shape of their public functions.

mod names;
mod numbers;
mod results;
mod text;
mod unique;

pub(crate) use names::{all_names, canonical, lookup, lookup_ignore_case, name_of, Names};
pub(crate) use numbers::parse_number;
pub use numbers::{number, write_number};
pub(crate) use results::{exactly, read_with};
pub(crate) use text::{diag, lines, words, Line};
pub(crate) use unique::unique_names;
