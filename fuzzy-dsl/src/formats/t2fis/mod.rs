//! The open IT2-FLS toolbox of Taskin & Kumbasar (`.t2fis`): import into an interval
//! type-2 [`System`] and export.
//!
//! The format is MATLAB's `.fis` (see [`crate::fis`]) with each input membership function
//! given twice, `MFkU` (upper) then `MFkL` (lower), each with a trailing height parameter
//! (`'trimf',[a b c h]`); Sugeno outputs are `'constant',[lower upper]` intervals and
//! `'linear'` pairs of linear functions; `TypeRedMethod` names the reducer
//! (`Karnik-Mendel`/`KM`, `EKM`, `IASC`, `EIASC`, `EODS`, `WM`, `NT`, `BMM(m,n)`); an
//! output may carry `CrispInterval='crisp'|'interval'` before its range (kept by the
//! toolbox for display only, ignored here).
//!
//! Semantics, read from the toolbox's `readt2fis.m` and `evalt2.m` (commit 9d95883): the
//! upper grade is `h * mf(x)` with the last parameter as `h`, likewise the lower one; the
//! output is `(y_l + y_r) / 2` of the reducer applied to one point per rule (no
//! aggregation); when no rule fires the result is NaN (0 / 0 in the toolbox). Deviations:
//! - `evalt2` always multiplies the grades (whatever `AndMethod` says) and ignores rule
//!   weights and the connection; here the file's operators, weights and connection are
//!   used (every toolbox example says `prod` and weight 1).
//! - `evalt2` computes a negated condition as `1 / grade`, which is not a fuzzy negation;
//!   here negative indices are NOT (`1 - grade`, ends swapped).
//! - `evalt2` calls `t2f_TR_BMM(F, C)` without the file's `BMM(m,n)` weights, so the
//!   toolbox evaluates every BMM system with m = n = 0.5; here the file's weights are used.
//! - A lower function above the upper one somewhere (toolbox examples have a lower
//!   triangle starting left of its upper trapezoid, and lower Gaussians whose tails
//!   exceed an upper trapezoid that is already 0) is replaced by the pointwise minimum of
//!   both ([`IntervalMf::clamped`], exact); the toolbox itself evaluates such a pair as
//!   given, with lower > upper there. Writing such a set back gives the file's lower
//!   function, which reads back to the same set.
//!
//! - A `linear` output term `[a_1 .. a_n a_0 b_1 .. b_n b_0]` (n inputs) is two linear
//!   functions one after the other; `evalt2` takes `a . x + a_0` as the rule's left
//!   consequent end and `b . x + b_0` as its right end, as written, and so does the
//!   importer ([`OutputSet::IntervalLinear`]; equal halves give a crisp
//!   [`OutputSet::Linear`]). Where the two functions cross (`a . x + a_0 > b . x + b_0`,
//!   which `ExampleFiles_test5` does everywhere and `ExampleFiles_WuTest2` at some
//!   points), the toolbox keeps a left end above the right one and its reducers sort each
//!   end on its own; here the ends are swapped, so the consequent is the interval between
//!   the two values. Reducers that use only midpoints (Nie-Tan) give the same result
//!   either way; Karnik-Mendel and the others differ where the functions cross. Neither
//!   the toolbox nor the importer takes per-coefficient intervals `[a_i, b_i]` (which
//!   would swap ends with the sign of each input).
//! - A single function `[a_1 .. a_n a_0]` is read as a crisp linear consequent.
//!
//! Not supported (a diagnostic at the term): interval constants written high end first.

// A `Diagnostic` is large, but errors are the cold path: boxing it would only complicate
// every caller.
#![allow(clippy::result_large_err)]

mod reader;
mod writer;

#[cfg(test)]
mod tests;

use fuzzy_core::System;

use crate::diagnostics::Diagnostic;
use crate::formats::common::read_with;
use crate::formats::ExportError;

use reader::read_diagnosed;
use writer::write_system;

/// Reads a `.t2fis` text into a validated interval type-2 [`System`].
///
/// # Errors
/// [`crate::Error::Invalid`] with a diagnostic at the offending line and column.
pub fn read(source: &str, file_name: &str) -> Result<System, crate::Error> {
    read_with_warnings(source, file_name).map(|(system, _)| system)
}

/// [`read`], with what was read otherwise than written: a lower function that rises above
/// its upper one is clipped to it (three of the toolbox's own examples have one), and
/// each such term is a warning at its `MFkL` line.
///
/// # Errors
/// As [`read`].
pub fn read_with_warnings(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), crate::Error> {
    read_with(source, file_name, read_diagnosed)
}

/// Writes an interval type-2 Sugeno or Mamdani system as `.t2fis`.
///
/// # Errors
/// Type-1 systems, several rule blocks or activation methods, nested conditions, hedges,
/// lower functions that are not explicit or scaled-without-lag, formula consequents, and
/// shapes MATLAB lacks. Linear consequents are written as the toolbox's pairs (a crisp one
/// as two equal halves; an interval one as its lower then its upper function).
pub fn write(system: &System) -> Result<String, ExportError> {
    write_system(system)
}
