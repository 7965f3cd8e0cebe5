//! The FuzzyLite Language (`.fll`, fuzzylite 6): import into a [`System`] and export.
//!
//! Supported: `Engine`, `InputVariable` (`enabled`, `range`, `lock-range` →
//! [`OutOfRange::Clamp`], terms), `OutputVariable` (`aggregation` including `none`,
//! `defuzzifier` with resolution → midpoint sampling as fuzzylite integrates,
//! `WeightedAverage`/`WeightedSum` with `TakagiSugeno`/`Tsukamoto`/`Automatic`, `default`,
//! `lock-previous`, `lock-range`), every fuzzylite term with an optional trailing height
//! (`Function` excepted, see below), `RuleBlock` (`conjunction`/`disjunction`/
//! `implication` as `none` or a norm, every activation method with its parameters) and
//! rules `if ... then ... with w` with hedges and parentheses (`and` binds tighter than
//! `or`, as in fuzzylite's function precedence).
//!
//! Semantics follow fuzzylite 6: when an output's rules do not fire, the previous value is
//! used if `lock-previous` is on and there is one ([`NoFire::Previous`], which gives NaN
//! before the first value, so a non-NaN `default` together with `lock-previous` is
//! refused), else `default`. One difference remains: fuzzylite keeps the last *finite*
//! value as the previous one, the engine the last value (NaN after a NaN input). Rules
//! whose activation degree is below fuzzylite's tolerance of 1e-6 are not triggered by
//! fuzzylite; `General` is therefore read as [`GENERAL`], a threshold activation, and
//! written back as `General` (the engine's own `General` is refused on export).
//!
//! Propositions on output variables (fuzzylite's chaining, `if Power is LOW then ...`)
//! read the output's aggregated activation degree of that term so far. The engine has no
//! such proposition, so they are inlined: the proposition is replaced by the disjunction
//! of the antecedents of the earlier rules of the same block that conclude that term.
//! That is exact when those rules have weight 1 and no conclusion hedges, the block's
//! activation is `General`, and the block's disjunction is the output's aggregation (a
//! `disjunction: none` block takes it); other cases are refused with a diagnostic.
//!
//! `Function` terms of output variables become linear terms when the formula is linear in
//! the inputs, else [`OutputSet::Formula`] terms (see [`crate::formula`] for the syntax and
//! [`fuzzy_core::formula`] for the semantics): `x` is the firing degree, as fuzzylite's
//! `Function::membership(x)` receives it from `WeightedAverage`; input and output names
//! read those variables (outputs as fuzzylite's `getValue`: this evaluation's value for
//! outputs defined earlier, the previous one for the others).
//!
//! Hedges in conclusions of Sugeno and Tsukamoto outputs hedge the activation degree, as
//! fuzzylite's `Consequent::modify` does, including its carrying of the hedges of a
//! conclusion over to the later conclusions of the same rule (`then A is very a and B is
//! b` hedges B's degree too; the importer writes that out in each consequent's hedges and
//! the exporter folds it back).
//!
//! Duplicate term names in a variable (fuzzylite accepts them; MATLAB's `juggler` example
//! has nine output terms called `out1mf`) are read with later duplicates renamed `NAME_2`,
//! `NAME_3`, ..., each with a warning ([`read_with_warnings`]); rules naming `NAME` use the
//! first term with it, as fuzzylite's `Variable::getTerm` does.
//!
//! Not supported, each with a diagnostic at the line: `Function` terms of input variables
//! and of Mamdani outputs (membership functions of x; the engine's formulas are Sugeno
//! consequents only), hedges in conclusions of Mamdani outputs (fuzzylite applies them to
//! the activation degree, the engine to the output set, so either choice would give other
//! numbers than fuzzylite), disabled variables, and hedges other than `not` on inlined
//! propositions.

// A `Diagnostic` is large, but errors are the cold path: boxing it would only complicate
// every caller.
#![allow(clippy::result_large_err)]

mod build;
mod linear;
mod names;
mod reader;
mod rules;
mod writer;

#[cfg(test)]
mod tests;

use fuzzy_core::rule::Comparison;
use fuzzy_core::{Activation, System};

use crate::diagnostics::Diagnostic;
use crate::formats::common::{exactly, read_with};
use crate::formats::ExportError;

use reader::read_diagnosed;
use writer::Writer;

// What `.fcl` (which shares the definitions, the reader's checks and the rule syntax) and
// `.fis` use.
pub(crate) use names::{shape_to_fll, snorm_name, tnorm_name, SNORM_NAMES, TNORM_NAMES};
pub(crate) use reader::{BlockDef, InputDef, OutputDef, Reader, TermDef};
pub(crate) use rules::RULE_KEYWORDS;
pub(crate) use writer::{formula_text, general_note, rule_text};

/// fuzzylite's tolerance in comparisons (`fuzzylite::macheps`).
pub const MACHEPS: f64 = 1e-6;

/// fuzzylite's `General` activation: every rule, but a rule whose activation degree is
/// below [`MACHEPS`] is not triggered (`Rule::trigger` tests `Op::isGt(degree, 0)`,
/// which compares with that tolerance), so it is a threshold activation here.
pub const GENERAL: Activation = Activation::Threshold {
    comparison: Comparison::GreaterOrEqual,
    threshold: MACHEPS,
};

/// Largest resolution an imported file may ask for (a guard against absurd grids in
/// broken files; fuzzylite's examples use at most 500).
pub const MAX_RESOLUTION: usize = 1_000_000;

/// fuzzylite's default resolution of integral defuzzifiers.
pub const DEFAULT_RESOLUTION: usize = 100;

/// Reads a `.fll` text into a validated [`System`].
///
/// # Errors
/// [`crate::Error::Invalid`] with a diagnostic at the offending line and column: syntax, unknown names, invalid
/// parameters, and the unsupported features listed in the module docs.
pub fn read(source: &str, file_name: &str) -> Result<System, crate::Error> {
    read_with_warnings(source, file_name).map(|(system, _)| system)
}

/// [`read`], with warnings about what was read otherwise than written: duplicate term
/// names of a variable, renamed (see the module docs).
///
/// # Errors
/// As [`read`].
pub fn read_with_warnings(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), crate::Error> {
    read_with(source, file_name, read_diagnosed)
}

/// Writes a system as `.fll`.
///
/// # Errors
/// What fuzzylite cannot express: interval type-2 systems, endpoint or exact integration
/// (fuzzylite integrates at midpoints), [`NoFire::Error`] and other error policies,
/// negations of compound conditions, hedges on conclusions, names with spaces, and
/// shapes fuzzylite lacks.
pub fn write(system: &System) -> Result<String, ExportError> {
    exactly("fll", write_closest(system)?)
}

/// Writes a system as `.fll`, in the closest form where fuzzylite cannot state a setting
/// exactly, with a note naming each difference: the engine's `General` activation (every
/// rule) is written as fuzzylite's `General`, which ignores rules below an activation
/// degree of 1e-6 ([`GENERAL`]).
///
/// # Errors
/// What fuzzylite cannot express at all, as [`write`] lists.
pub fn write_closest(system: &System) -> Result<(String, Vec<String>), ExportError> {
    let mut writer = Writer::default();
    writer.write(system)?;
    Ok((writer.out, writer.notes))
}
