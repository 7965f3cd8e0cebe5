//! IEC 61131-7 Fuzzy Control Language (`.fcl`), as the standard and fuzzylite 6 write it:
//! import into a [`System`] and export.
//!
//! ```text
//! FUNCTION_BLOCK tipper
//! VAR_INPUT  service : REAL; END_VAR
//! VAR_OUTPUT tip : REAL;     END_VAR
//! FUZZIFY service
//!   RANGE := (0 .. 10);
//!   TERM poor := (0, 1) (4, 0);            (* points *)
//!   TERM good := Gaussian 5 1.5;           // a fuzzylite shape
//! END_FUZZIFY
//! DEFUZZIFY tip
//!   RANGE := (0 .. 30);
//!   TERM cheap := Triangle 0 5 10;
//!   TERM generous := (20, 0) (25, 1) (30, 0);
//!   METHOD : COG;  ACCU : MAX;  DEFAULT := NC;  LOCK : RANGE;
//! END_DEFUZZIFY
//! RULEBLOCK first
//!   AND : MIN;  ACT : MIN;
//!   RULE 1 : IF service IS poor THEN tip IS cheap;
//!   RULE 2 : IF service IS NOT poor THEN tip IS generous WITH 0.5;
//! END_RULEBLOCK
//! END_FUNCTION_BLOCK
//! ```
//!
//! Keywords are read in any case (IEC 61131-3 keywords are case-insensitive); names are
//! case-sensitive. Comments are `(* ... *)`, `//` and `#` to the end of the line, and lines
//! starting with `%` (fuzzylite). Statements end at `;` or at the end of the line, as
//! fuzzylite reads them.
//!
//! Terms are points `(x, y) ...` (fuzzylite's `Discrete`: linear between the points), a
//! number (a singleton: fuzzylite's `Constant`), or any fuzzylite term with its
//! parameters as in `.fll` (`Triangle 0 5 10`, `Linear 1 2 0`, `Function a + 2*b`).
//! `METHOD` is `COG`, `COA`, `MM` (or `MOM`), `LM`, `RM`, `COGS` (weighted average) or
//! `COGSS` (weighted sum); norms are `MIN`, `PROD`, `BDIF`, `DPROD`, `EPROD`, `HPROD`,
//! `NMIN` and `MAX`, `ASUM`, `BSUM`, `NSUM`, `DSUM`, `ESUM`, `HSUM`, `NMAX`, or
//! fuzzylite's class names. `ACT` is the implication. When a rule block states only one of
//! `AND` and `OR`, the other is its dual (`MIN`/`MAX`, `PROD`/`ASUM`, `BDIF`/`BSUM`, ...),
//! as IEC 61131-7 pairs them. `ACCU` may stand in a `DEFUZZIFY` block (fuzzylite) or in a
//! `RULEBLOCK` (the standard), where it applies to the outputs without one of their own.
//! Rules are those of [`crate::fll`] (hedges, parentheses, `with`, fuzzylite chaining on
//! outputs), with `,` also separating conclusions.
//!
//! Semantics follow fuzzylite 6 reading FCL: integral defuzzifiers integrate 100 slices at
//! their midpoints (FCL has no resolution); rules fire as fuzzylite's `General` activation
//! does, only above an activation degree of 1e-6 ([`crate::fll::GENERAL`]); `DEFAULT := NC`
//! (or `nan | NC`, or `LOCK : PREVIOUS`) keeps the previous value when no rule fires.
//! Everything read is built and validated by the `.fll` reader's builder, so both formats
//! give the same diagnostics for the same mistakes.
//!
//! Not supported, each with a diagnostic: more than one `FUNCTION_BLOCK`, variable types
//! other than `REAL`, disabled variables, singletons or points named by variables, and a
//! `DEFAULT` value together with `NC` (the engine's previous value is NaN before the
//! first). `OPTION` blocks are skipped with a warning.
//!
//! Export writes what fuzzylite 6 reads back. FCL cannot state a resolution other than
//! fuzzylite's 100 midpoint slices, an input clamped to its range, or the engine's
//! `General` activation without the 1e-6 threshold: [`write_closest`] writes the closest
//! form with a note for each, [`write`] refuses.

// A `Diagnostic` is large, but errors are the cold path and the brief asks for one per
// import error; boxing it would only complicate every caller.
#![allow(clippy::result_large_err)]

mod names;
mod properties;
mod reader;
mod writer;

#[cfg(test)]
mod tests;

use fuzzy_core::System;

use crate::diagnostics::Diagnostic;
use crate::formats::common::{exactly, read_with};
use crate::formats::ExportError;

use reader::read_diagnosed;

/// Reads a `.fcl` text into a validated [`System`].
///
/// # Errors
/// [`crate::Error::Invalid`] with the diagnostic at the offending line and column: syntax,
/// unknown names, invalid parameters, and the unsupported features listed in the module
/// docs.
pub fn read(source: &str, file_name: &str) -> Result<System, crate::Error> {
    read_with_warnings(source, file_name).map(|(system, _)| system)
}

/// [`read`], with warnings about what was read otherwise than written: skipped `OPTION`
/// blocks and renamed duplicate term names (as [`crate::fll::read_with_warnings`]).
///
/// # Errors
/// As [`read`].
pub fn read_with_warnings(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), crate::Error> {
    read_with(source, file_name, read_diagnosed)
}

/// Writes a system as `.fcl`, as fuzzylite 6 reads it back.
///
/// # Errors
/// What FCL cannot express: interval type-2 systems, activation methods other than
/// fuzzylite's `General`, policies refusing NaN or out-of-range inputs, no-fire errors,
/// names that are not identifiers, rules fuzzylite cannot say (see [`crate::fll::write`]),
/// and everything [`write_closest`] writes only in a closest form.
pub fn write(system: &System) -> Result<String, ExportError> {
    exactly("fcl", write_closest(system)?)
}

/// Writes a system as `.fcl`, in the closest form where FCL cannot state a setting, with a
/// note naming each difference: a resolution or integration other than fuzzylite's 100
/// midpoint slices, an input clamped to its range (written unclamped), and the engine's
/// `General` activation (written as fuzzylite's, with the 1e-6 threshold).
///
/// # Errors
/// As [`write`], but for the settings written in their closest form.
pub fn write_closest(system: &System) -> Result<(String, Vec<String>), ExportError> {
    writer::write_system(system)
}
