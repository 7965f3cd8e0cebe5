//! Writing a system as `.fcl`, exactly or in the closest form FCL can state.

use std::fmt::Write as _;

use fuzzy_core::{
    Activation, Integration, Mf, NoFire, OutOfRange, Output, OutputSet, SNorm, SamplePoints, Shape,
    System, SystemType, TNorm,
};

use crate::formats::common::{name_of, number};
use crate::formats::fll::{self, DEFAULT_RESOLUTION, GENERAL, RULE_KEYWORDS};
use crate::formats::ExportError;
use crate::formula::Flavor;

use super::names::{BLOCK_KEYWORDS, FCL_DEFUZZIFIERS, FCL_SNORMS, FCL_TNORMS};

fn fail(message: impl Into<String>) -> ExportError {
    ExportError::new("fcl", message)
}

/// The text of `system` and the notes of what it states only in a closest form.
pub(super) fn write_system(system: &System) -> Result<(String, Vec<String>), ExportError> {
    if system.kind() != SystemType::Type1 {
        return Err(fail("FCL has no interval type-2 systems"));
    }
    if system.nan_input != fuzzy_core::NanInput::Propagate {
        return Err(fail("FCL has no policy refusing NaN inputs"));
    }
    let mut notes = Vec::new();
    let mut out = String::new();
    let name = system.name();
    if !plain_text(name) {
        return Err(fail(format!(
            "system name '{name}' has a line break, ';', a comment marker or spaces at an end"
        )));
    }
    // Writing to a `String` cannot fail.
    let _ = writeln!(out, "{}", format!("FUNCTION_BLOCK {name}").trim_end());
    let _ = writeln!(out, "\nVAR_INPUT");
    for input in system.inputs() {
        check_name("input", input.name())?;
        let _ = writeln!(out, "  {}: REAL;", input.name());
    }
    let _ = writeln!(out, "END_VAR\n\nVAR_OUTPUT");
    for output in system.outputs() {
        check_name("output", output.name())?;
        let _ = writeln!(out, "  {}: REAL;", output.name());
    }
    let _ = writeln!(out, "END_VAR");
    for input in system.inputs() {
        let (min, max) = input.range();
        let _ = writeln!(out, "\nFUZZIFY {}", input.name());
        let _ = writeln!(out, "  RANGE := ({} .. {});", number(min), number(max));
        match input.out_of_range() {
            OutOfRange::AsIs => {}
            OutOfRange::Clamp => notes.push(format!(
                "input '{}': written without clamping to its range (FCL, as fuzzylite reads it, cannot clamp inputs)",
                input.name()
            )),
            OutOfRange::Error => {
                return Err(fail(format!(
                    "input '{}': FCL cannot refuse out-of-range values",
                    input.name()
                )))
            }
        }
        for term in input.terms() {
            check_name("term", &term.name)?;
            if !term.mf.is_type1() {
                return Err(fail(format!("term '{}' is interval type-2", term.name)));
            }
            let body = mf_text(&term.name, term.mf.upper())?;
            let _ = writeln!(out, "  TERM {} := {body};", term.name);
        }
        let _ = writeln!(out, "END_FUZZIFY");
    }
    for output in system.outputs() {
        write_output(system, output, &mut out, &mut notes)?;
    }
    for block in system.blocks() {
        if !plain_text(&block.name) {
            return Err(fail(format!(
                "rule block name '{}' has a line break, ';', a comment marker or spaces at an end",
                block.name
            )));
        }
        let _ = writeln!(
            out,
            "\n{}",
            format!("RULEBLOCK {}", block.name.trim()).trim_end()
        );
        let _ = writeln!(out, "  AND : {};", tnorm_text(block.and));
        let _ = writeln!(out, "  OR : {};", snorm_text(block.or));
        let _ = writeln!(out, "  ACT : {};", tnorm_text(block.implication));
        match block.activation {
            GENERAL => {}
            Activation::General => notes.push(fll::general_note(&block.name)),
            other => {
                return Err(fail(format!(
                    "rule block '{}': FCL has no activation method {other:?} (fuzzylite reads every FCL rule block as General)",
                    block.name
                )))
            }
        }
        for (idx, rule) in block.rules.iter().enumerate() {
            let text = fll::rule_text(system, rule)
                .map_err(|e| fail(format!("rule {} of block '{}': {e}", idx + 1, block.name)))?;
            let _ = writeln!(out, "  RULE {} : {text};", idx + 1);
        }
        let _ = writeln!(out, "END_RULEBLOCK");
    }
    let _ = writeln!(out, "\nEND_FUNCTION_BLOCK");
    Ok((out, notes))
}

/// Text that reads back as itself after a keyword: no statement end, comment or line
/// break, and no spaces at the ends (the reader trims them).
fn plain_text(text: &str) -> bool {
    !(text.contains([';', '\n', '\r', '#', '%'])
        || text.contains("//")
        || text.contains("(*")
        || text.trim() != text)
}

fn write_output(
    system: &System,
    output: &Output,
    out: &mut String,
    notes: &mut Vec<String>,
) -> Result<(), ExportError> {
    let name = output.name();
    let (min, max) = output.range();
    let _ = writeln!(out, "\nDEFUZZIFY {name}");
    let _ = writeln!(out, "  RANGE := ({} .. {});", number(min), number(max));
    for term in output.terms() {
        check_name("term", &term.name)?;
        let body = match &term.set {
            OutputSet::Set(mf) => {
                if !mf.is_type1() {
                    return Err(fail(format!("term '{}' is interval type-2", term.name)));
                }
                mf_text(&term.name, mf.upper())?
            }
            OutputSet::Constant(c) => {
                if c.lower != c.upper {
                    return Err(fail(format!(
                        "term '{}' is an interval constant",
                        term.name
                    )));
                }
                number(c.lower)
            }
            OutputSet::IntervalLinear(_) => {
                return Err(fail(format!(
                    "term '{}' is an interval linear consequent",
                    term.name
                )))
            }
            OutputSet::Linear(linear) => {
                let mut text = String::from("Linear");
                for &c in linear.coefficients.iter().chain([&linear.constant]) {
                    text.push(' ');
                    text.push_str(&number(c));
                }
                text
            }
            OutputSet::Formula(formula) => {
                let text = fll::formula_text(system, formula, Flavor::Fuzzylite)
                    .map_err(|e| fail(format!("term '{}': {e}", term.name)))?;
                if text.contains([';', '#', '\n']) || text.contains("//") || text.contains("(*") {
                    return Err(fail(format!(
                        "term '{}': the formula holds ';' or a comment marker",
                        term.name
                    )));
                }
                format!("Function {text}")
            }
        };
        let _ = writeln!(out, "  TERM {} := {body};", term.name);
    }
    let method = FCL_DEFUZZIFIERS
        .iter()
        .find(|(n, _, d)| *d == output.defuzzifier && *n != "MOM")
        .map_or("COG", |(n, _, _)| n);
    let _ = writeln!(out, "  METHOD : {method};");
    if !output.defuzzifier.is_weighted() {
        let exact = Integration::Sampled {
            resolution: DEFAULT_RESOLUTION,
            points: SamplePoints::Midpoints,
        };
        if output.integration != exact {
            let what = match output.integration {
                Integration::Sampled {
                    resolution,
                    points: SamplePoints::Midpoints,
                } => format!("{resolution} midpoint slices"),
                Integration::Sampled { resolution, .. } => {
                    format!("{resolution} points including both ends")
                }
                Integration::Exact { .. } => "exact integration".to_owned(),
            };
            notes.push(format!(
                "output '{name}': FCL states no resolution, and fuzzylite integrates {DEFAULT_RESOLUTION} midpoint slices where this output uses {what}"
            ));
        }
    }
    if let Some(s) = output.aggregation {
        let _ = writeln!(out, "  ACCU : {};", snorm_text(s));
    }
    let default = match output.no_fire {
        NoFire::Nan => "nan".to_owned(),
        NoFire::MidRange => number(0.5 * (min + max)),
        NoFire::Value(v) => number(v),
        NoFire::Previous => "nan | NC".to_owned(),
        NoFire::Error => {
            return Err(fail(format!(
                "output '{name}': FCL cannot refuse when no rule fires"
            )))
        }
    };
    let _ = writeln!(out, "  DEFAULT := {default};");
    if output.lock_range {
        let _ = writeln!(out, "  LOCK : RANGE;");
    }
    let _ = writeln!(out, "END_DEFUZZIFY");
    Ok(())
}

/// A membership function as FCL writes it: points for a discrete function of height 1, a
/// number for a constant of height 1, else fuzzylite's class and parameters.
fn mf_text(name: &str, mf: &Mf) -> Result<String, ExportError> {
    if mf.height() == 1.0 {
        match mf.shape() {
            Shape::Discrete { points } => {
                let text: Vec<String> = points
                    .iter()
                    .map(|&(x, y)| format!("({}, {})", number(x), number(y)))
                    .collect();
                return Ok(text.join(" "));
            }
            Shape::Constant { value } => return Ok(number(*value)),
            _ => {}
        }
    }
    let (kind, params) = fll::shape_to_fll(mf.shape())
        .ok_or_else(|| fail(format!("term '{name}': FCL has no {} shape", mf.name())))?;
    let mut text = kind.to_owned();
    for p in params {
        text.push(' ');
        text.push_str(&number(p));
    }
    if mf.height() != 1.0 {
        text.push(' ');
        text.push_str(&number(mf.height()));
    }
    Ok(text)
}

fn tnorm_text(t: TNorm) -> &'static str {
    name_of(FCL_TNORMS, t).unwrap_or_else(|| fll::tnorm_name(t))
}

fn snorm_text(s: SNorm) -> &'static str {
    name_of(FCL_SNORMS, s).unwrap_or_else(|| fll::snorm_name(s))
}

/// Names must be identifiers that fuzzylite keeps as they are (its `Op::validName` drops
/// other characters) and no keyword of the rules.
fn check_name(kind: &str, name: &str) -> Result<(), ExportError> {
    if name.is_empty()
        || name.starts_with(|c: char| c.is_ascii_digit())
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
    {
        return Err(fail(format!(
            "{kind} name '{name}' is not an identifier (letters, digits, '_' and '.', not starting with a digit)"
        )));
    }
    if RULE_KEYWORDS.iter().any(|r| r.eq_ignore_ascii_case(name)) {
        return Err(fail(format!(
            "{kind} name '{name}' is a keyword of the rules"
        )));
    }
    // A declaration starting with a block keyword would end or open a block.
    if kind != "term" && BLOCK_KEYWORDS.iter().any(|k| k.eq_ignore_ascii_case(name)) {
        return Err(fail(format!("{kind} name '{name}' is a keyword of FCL")));
    }
    Ok(())
}
