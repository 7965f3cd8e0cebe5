//! MATLAB Fuzzy Logic Toolbox files (`.fis`): import into a [`System`] and export.
//!
//! Supported: `[System]` with `Type` `mamdani`, `sugeno`, fuzzylite's `hybrid` and
//! `tsukamoto`, and MATLAB's `mamdanitype2`/`sugenotype2`; `AndMethod`, `OrMethod`,
//! `ImpMethod`, `AggMethod` (MATLAB's `min`/`prod`/`max`/`probor`/`sum` and fuzzylite's
//! other norm names), `DefuzzMethod` (`centroid`, `bisector`, `mom`, `som`, `lom`, `wtaver`,
//! `wtsum`), `TypeReductionMethod`; `[InputN]`/`[OutputN]` with `Range`, `NumMFs` and every
//! MATLAB membership function (`trimf`, `trapmf`, `gaussmf`, `gauss2mf`, `gbellmf`, `sigmf`,
//! `dsigmf`, `psigmf`, `smf`, `zmf`, `pimf`, `linsmf`, `linzmf`, `constant`, `linear`) plus
//! fuzzylite's (`rampmf`, `rectmf`, `cosinemf`, `concavemf`, `spikemf`, `binarymf`,
//! `discretemf`, `trianglemf`...); `[Rules]` lines `1 -2, 3 (0.5) : 1` with negative indices
//! for NOT, 0 for don't care, weights, connection 1 = AND / 2 = OR, several outputs, and
//! fuzzylite's hedge decimals (`.1` somewhat, `.2` very, `.3` extremely, `.4` very very,
//! `0.99` any).
//!
//! Semantics are MATLAB's evalfis: Mamdani outputs are sampled at 101 points including
//! both ends, an output whose rules do not fire is the middle of its range, Sugeno rules
//! are each weighted separately (no aggregation). Sugeno ignores `ImpMethod` and
//! `AggMethod`, as MATLAB does. A rule without any antecedent is always fired with AND
//! (MATLAB's don't-care grade is 1) and never with OR (0).
//!
//! Type-2 (`mamdanitype2`, `sugenotype2`), as far as MATLAB's documentation establishes
//! it: a `fismftype2` has an upper MF (the usual type and parameters), a `LowerScale` in
//! `(0, 1]` and a `LowerLag` (scalar or `[left right]`, in `[0, 1)`), and the FIS has a
//! `TypeReductionMethod` (`karnikmendel`, `ekm`, `iasc`, `eiasc`). Verified from the
//! documentation: these properties and their ranges (the mamfistype2, sugfistype2 and
//! fismftype2 pages). Not verified (no MATLAB-written type-2 file was available): the
//! textual layout of an MF line, read here as `MF1='name':'trimf',[a b c],SCALE,[LAG]`
//! with scale and lag optional (defaults 1 and 0.2, MATLAB's defaults), and the key names
//! `TypeReductionMethod`. Lower functions are built with [`IntervalMf::scaled`].

// A `Diagnostic` is large, but errors are the cold path: boxing it would only complicate
// every caller.
#![allow(clippy::result_large_err)]

mod ini;
mod names;
mod reader;
mod rule_index;
mod rules;
mod writer;

#[cfg(test)]
mod tests;

use fuzzy_core::System;

use crate::diagnostics::Diagnostic;
use crate::formats::common::{exactly, read_with};
use crate::formats::ExportError;

use reader::read_diagnosed;
use writer::write_system;

pub use ini::MAX_COUNT;

// What `.t2fis`, which shares the layout and MATLAB's names, uses.
pub(crate) use ini::{Entry, Ini, MfSpec, Section};
pub(crate) use names::{
    matlab_mf, reducer_name, reducer_of, shape_to_matlab, snorm_name, snorm_of, tnorm_name,
    tnorm_of, MF_NAMES,
};
pub(crate) use rule_index::{check_term, connection, decode_index, term_indices};

/// MATLAB's number of output sample points in evalfis.
pub const MATLAB_RESOLUTION: usize = 101;

/// MATLAB's default `LowerLag` of a type-2 membership function.
pub const MATLAB_DEFAULT_LAG: f64 = 0.2;

/// Reads a `.fis` text into a validated [`System`] with MATLAB's evaluation semantics.
///
/// # Errors
/// [`crate::Error::Invalid`] with a diagnostic at the offending line and column.
pub fn read(source: &str, file_name: &str) -> Result<System, crate::Error> {
    read_with_warnings(source, file_name).map(|(system, _)| system)
}

/// [`read`], with warnings about what was read otherwise than written: duplicate term
/// names of a variable, renamed `NAME_2`, `NAME_3`, ... (rules refer to terms by index,
/// so each keeps its own term).
///
/// # Errors
/// As [`read`].
pub fn read_with_warnings(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), crate::Error> {
    read_with(source, file_name, read_diagnosed)
}

/// Writes a system as `.fis`.
///
/// # Errors
/// What a `.fis` file cannot express: several rule blocks with different operators,
/// activation methods other than General, nested conditions, an input used twice in a
/// rule, hedges other than fuzzylite's encodable ones, outputs that do not follow
/// MATLAB's evaluation (other than 101 sampled points with both ends, or a no-fire value
/// other than the middle of the range), Mamdani outputs with different defuzzifiers or
/// aggregations, explicit lower functions of interval sets (MATLAB builds them from scale
/// and lag), interval constants, and shapes MATLAB and fuzzylite lack.
pub fn write(system: &System) -> Result<String, ExportError> {
    exactly("fis", write_closest(system)?)
}

/// Writes a system as `.fis`, in the closest form where MATLAB cannot state a setting,
/// with a note naming each difference: a no-fire policy other than the middle of the
/// range, an integration other than 101 points with both ends, an input or output clamped
/// to its range, and fuzzylite's `General` activation ([`crate::fll::GENERAL`], which
/// ignores rules below 1e-6; MATLAB fires every rule).
///
/// # Errors
/// As [`write`], but for the settings written in their closest form.
pub fn write_closest(system: &System) -> Result<(String, Vec<String>), ExportError> {
    let mut notes = Vec::new();
    let text = write_system(system, &mut notes)?;
    Ok((text, notes))
}
