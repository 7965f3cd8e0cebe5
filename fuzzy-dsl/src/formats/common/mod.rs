//! What the importers and exporters share, written once: lines and spans of a source,
//! and numbers read and written the same way.

mod numbers;
mod text;

pub(crate) use numbers::parse_number;
pub use numbers::{number, write_number};
pub(crate) use text::{diag, lines, words, Line};
