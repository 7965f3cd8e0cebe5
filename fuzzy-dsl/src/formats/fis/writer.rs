//! Writing a system as `.fis`, exactly or in the closest form MATLAB can state.

use std::fmt::Write as _;

use fuzzy_core::it2::Lower;
use fuzzy_core::{
    Activation, Antecedent, Consequent, Defuzzifier, Hedge, Integration, IntervalMf, NoFire,
    Output, OutputMethod, OutputSet, Rule, SNorm, SamplePoints, System, SystemType, TypeReducer,
};

use crate::formats::common::number;
use crate::formats::ExportError;
use crate::formula::Flavor;

use super::names::{reducer_name, shape_to_matlab, snorm_name, tnorm_name};
use super::rule_index::encode_index;
use super::MATLAB_RESOLUTION;

fn fail(message: impl Into<String>) -> ExportError {
    ExportError::new("fis", message)
}

pub(super) fn quoted(kind: &str, name: &str) -> Result<String, ExportError> {
    if name.contains('\'') || name.contains('\n') {
        return Err(fail(format!(
            "{kind} name '{name}' has a quote or a line break"
        )));
    }
    Ok(format!("'{name}'"))
}

pub(super) fn write_system(
    system: &System,
    notes: &mut Vec<String>,
) -> Result<String, ExportError> {
    let type2 = system.kind() == SystemType::Interval2;
    let blocks = system.blocks();
    let first = blocks.first().cloned().unwrap_or_default();
    for block in blocks {
        if block.and != first.and || block.or != first.or || block.implication != first.implication
        {
            return Err(fail(
                "the rule blocks have different operators; a .fis file has one set",
            ));
        }
        match block.activation {
            Activation::General => {}
            crate::formats::fll::GENERAL => notes.push(format!(
                "rule block '{}': MATLAB fires every rule; this block (fuzzylite's General activation) ignores rules below an activation degree of 1e-6",
                block.name
            )),
            _ => {
                return Err(fail(format!(
                    "rule block '{}': .fis files have no activation methods",
                    block.name
                )))
            }
        }
    }
    let mut methods = Vec::new();
    for output in system.outputs() {
        methods.push(output.method().map_err(|e| fail(e.to_string()))?);
        let name = output.name();
        match output.integration {
            Integration::Sampled { resolution: MATLAB_RESOLUTION, points: SamplePoints::Endpoints } => {}
            _ if output.method() != Ok(OutputMethod::Mamdani) => {}
            _ => notes.push(format!(
                "output '{name}': MATLAB samples 101 points including both ends; this output integrates otherwise"
            )),
        }
        if output.no_fire != NoFire::MidRange {
            let (min, max) = output.range();
            notes.push(format!(
                "output '{name}': MATLAB gives the middle of the range ({}) when no rule fires; this output gives {}",
                number(0.5 * (min + max)),
                no_fire_text(output.no_fire)
            ));
        }
        if output.lock_range {
            notes.push(format!(
                "output '{name}': written unclamped (.fis files cannot clamp outputs to their range)"
            ));
        }
    }
    for input in system.inputs() {
        match input.out_of_range() {
            fuzzy_core::OutOfRange::AsIs => {}
            fuzzy_core::OutOfRange::Clamp => notes.push(format!(
                "input '{}': written unclamped (.fis files cannot clamp inputs to their range)",
                input.name()
            )),
            _ => {
                return Err(fail(format!(
                    "input '{}': .fis files cannot refuse out-of-range values",
                    input.name()
                )))
            }
        }
    }
    if system.nan_input != fuzzy_core::NanInput::Propagate {
        return Err(fail(".fis files have no policy refusing NaN inputs"));
    }
    let mamdani: Vec<&Output> = system
        .outputs()
        .iter()
        .zip(&methods)
        .filter(|(_, m)| **m != OutputMethod::Sugeno)
        .map(|(o, _)| o)
        .collect();
    let n_sugeno = methods
        .iter()
        .filter(|m| **m == OutputMethod::Sugeno)
        .count();
    for pair in mamdani.windows(2) {
        if pair[0].defuzzifier != pair[1].defuzzifier || pair[0].aggregation != pair[1].aggregation
        {
            return Err(fail("the Mamdani outputs have different defuzzifiers or aggregations; a .fis file has one"));
        }
    }
    let sugeno_outputs: Vec<&Output> = system
        .outputs()
        .iter()
        .zip(&methods)
        .filter(|(_, m)| **m == OutputMethod::Sugeno)
        .map(|(o, _)| o)
        .collect();
    for output in &sugeno_outputs {
        if output.aggregation.is_some() {
            return Err(fail(format!(
                "output '{}': MATLAB weighs every Sugeno rule separately; this output groups rules by term",
                output.name()
            )));
        }
    }
    let reducers: Vec<TypeReducer> = system.outputs().iter().map(|o| o.reducer).collect();
    if type2 && reducers.windows(2).any(|w| w[0] != w[1]) {
        return Err(fail(
            "the outputs have different type reducers; a .fis file has one",
        ));
    }
    let kind = if mamdani.is_empty() {
        "sugeno"
    } else if n_sugeno == 0 {
        if mamdani.iter().any(|o| o.defuzzifier.is_weighted()) {
            "tsukamoto"
        } else {
            "mamdani"
        }
    } else {
        "hybrid"
    };
    if type2 && (kind == "hybrid" || kind == "tsukamoto") {
        return Err(fail(
            "MATLAB type-2 systems are Mamdani or Sugeno, not mixed",
        ));
    }
    let kind = if type2 {
        format!("{kind}type2")
    } else {
        kind.to_owned()
    };
    let defuzz = mamdani
        .first()
        .map(|o| o.defuzzifier)
        .or_else(|| sugeno_outputs.first().map(|o| o.defuzzifier))
        .unwrap_or(Defuzzifier::WeightedAverage);
    let aggregation = mamdani
        .first()
        .and_then(|o| o.aggregation)
        .unwrap_or(SNorm::Maximum);
    let n_rules: usize = blocks.iter().map(|b| b.rules.len()).sum();

    let mut out = String::new();
    // Writing to a `String` cannot fail.
    let _ = writeln!(out, "[System]");
    let _ = writeln!(out, "Name={}", quoted("system", system.name())?);
    let _ = writeln!(out, "Type='{kind}'");
    let _ = writeln!(out, "Version={}", if type2 { "3.0" } else { "2.0" });
    let _ = writeln!(out, "NumInputs={}", system.inputs().len());
    let _ = writeln!(out, "NumOutputs={}", system.outputs().len());
    let _ = writeln!(out, "NumRules={n_rules}");
    let _ = writeln!(out, "AndMethod='{}'", tnorm_name(first.and));
    let _ = writeln!(out, "OrMethod='{}'", snorm_name(first.or));
    let _ = writeln!(out, "ImpMethod='{}'", tnorm_name(first.implication));
    let _ = writeln!(out, "AggMethod='{}'", snorm_name(aggregation));
    let _ = writeln!(out, "DefuzzMethod='{}'", defuzz.name());
    if type2 {
        let reducer = reducers
            .first()
            .copied()
            .unwrap_or(TypeReducer::KarnikMendel);
        let name = reducer_name(reducer).ok_or_else(|| fail("unknown type reducer"))?;
        let _ = writeln!(out, "TypeReductionMethod='{name}'");
    }
    for (idx, input) in system.inputs().iter().enumerate() {
        let _ = writeln!(out, "\n[Input{}]", idx + 1);
        let _ = writeln!(out, "Name={}", quoted("input", input.name())?);
        let (min, max) = input.range();
        let _ = writeln!(out, "Range=[{} {}]", number(min), number(max));
        let _ = writeln!(out, "NumMFs={}", input.terms().len());
        for (k, term) in input.terms().iter().enumerate() {
            let _ = writeln!(
                out,
                "MF{}={}:{}",
                k + 1,
                quoted("term", &term.name)?,
                mf_text(&term.name, &term.mf, type2)?
            );
        }
    }
    for (idx, output) in system.outputs().iter().enumerate() {
        let _ = writeln!(out, "\n[Output{}]", idx + 1);
        let _ = writeln!(out, "Name={}", quoted("output", output.name())?);
        let (min, max) = output.range();
        let _ = writeln!(out, "Range=[{} {}]", number(min), number(max));
        let _ = writeln!(out, "NumMFs={}", output.terms().len());
        for (k, term) in output.terms().iter().enumerate() {
            let text = match &term.set {
                OutputSet::Set(mf) => mf_text(&term.name, mf, type2)?,
                OutputSet::Constant(c) => {
                    if c.lower != c.upper {
                        return Err(fail(format!(
                            "term '{}' is an interval constant (use .t2fis)",
                            term.name
                        )));
                    }
                    format!("'constant',[{}]", number(c.lower))
                }
                OutputSet::IntervalLinear(_) => {
                    return Err(fail(format!(
                        "term '{}' is an interval linear consequent (use .t2fis)",
                        term.name
                    )))
                }
                OutputSet::Linear(linear) => {
                    let params: Vec<String> = linear
                        .coefficients
                        .iter()
                        .chain([&linear.constant])
                        .map(|&c| number(c))
                        .collect();
                    format!("'linear',[{}]", params.join(" "))
                }
                // fuzzylite's extension, as its `FisExporter` writes it.
                OutputSet::Formula(formula) => {
                    let text =
                        crate::formats::fll::formula_text(system, formula, Flavor::Fuzzylite)
                            .map_err(|e| fail(format!("term '{}': {e}", term.name)))?;
                    if text.contains([']', '\'', '\n']) {
                        return Err(fail(format!(
                            "term '{}': the formula cannot be quoted",
                            term.name
                        )));
                    }
                    format!("'function',[{text}]")
                }
            };
            let _ = writeln!(out, "MF{}={}:{}", k + 1, quoted("term", &term.name)?, text);
        }
    }
    let _ = writeln!(out, "\n[Rules]");
    for block in blocks {
        for (rule_idx, rule) in block.rules.iter().enumerate() {
            let line =
                rule_text(system, rule).map_err(|m| fail(format!("rule {}: {m}", rule_idx + 1)))?;
            let _ = writeln!(out, "{line}");
        }
    }
    Ok(out)
}

/// What an output gives when no rule fires, for the notes.
fn no_fire_text(no_fire: NoFire) -> String {
    match no_fire {
        NoFire::Nan => "NaN".to_owned(),
        NoFire::MidRange => "the middle of the range".to_owned(),
        NoFire::Value(v) => number(v),
        NoFire::Previous => "the previous value".to_owned(),
        NoFire::Error => "an error".to_owned(),
    }
}

fn mf_text(name: &str, mf: &IntervalMf, type2: bool) -> Result<String, ExportError> {
    let upper = mf.upper();
    let (kind, params) = shape_to_matlab(upper.shape()).ok_or_else(|| {
        fail(format!(
            "term '{name}': no .fis name for the {} shape",
            upper.name()
        ))
    })?;
    if upper.height() != 1.0 {
        return Err(fail(format!(
            "term '{name}': .fis membership functions have height 1"
        )));
    }
    let params: Vec<String> = params.iter().map(|&p| number(p)).collect();
    let mut text = format!("'{kind}',[{}]", params.join(" "));
    if type2 {
        let (scale, lag) = match mf.lower() {
            Lower::Same => (1.0, [0.0, 0.0]),
            Lower::Scaled { height, lag, .. } => (*height, *lag),
            _ => {
                return Err(fail(format!(
                    "term '{name}': MATLAB builds lower functions from a scale and a lag; this one is given otherwise (use .t2fis)"
                )))
            }
        };
        let _ = write!(
            text,
            ",{},[{} {}]",
            number(scale),
            number(lag[0]),
            number(lag[1])
        );
    } else if !mf.is_type1() {
        return Err(fail(format!(
            "term '{name}' is interval type-2 in a type-1 system"
        )));
    }
    Ok(text)
}

/// Flattens a conjunction (or disjunction) of leaves; `None` if the tree is mixed.
fn flatten<'s>(a: &'s Antecedent, or: bool, out: &mut Vec<&'s Antecedent>) -> bool {
    match a {
        Antecedent::And(x, y) if !or => flatten(x, or, out) && flatten(y, or, out),
        Antecedent::Or(x, y) if or => flatten(x, or, out) && flatten(y, or, out),
        Antecedent::And(..) | Antecedent::Or(..) => false,
        leaf => {
            out.push(leaf);
            true
        }
    }
}

fn rule_text(system: &System, rule: &Rule) -> Result<String, String> {
    let or = matches!(rule.antecedent, Antecedent::Or(..));
    let mut leaves = Vec::new();
    if !flatten(&rule.antecedent, or, &mut leaves) {
        return Err("a .fis rule is one conjunction or one disjunction of conditions".to_owned());
    }
    let mut codes = vec!["0".to_owned(); system.inputs().len()];
    let mut used = vec![false; system.inputs().len()];
    for leaf in leaves {
        let (input, term, hedges) = match leaf {
            Antecedent::Is {
                input,
                term,
                hedges,
            } => (*input, *term, hedges.clone()),
            Antecedent::Not(inner) => match inner.as_ref() {
                Antecedent::Is {
                    input,
                    term,
                    hedges,
                } => {
                    let mut h = vec![Hedge::Not];
                    h.extend(hedges);
                    (*input, *term, h)
                }
                _ => return Err("a .fis rule cannot negate a compound condition".to_owned()),
            },
            _ => unreachable!("flatten returns leaves"),
        };
        if used[input.0] {
            return Err(format!(
                "input '{}' appears twice",
                system.inputs()[input.0].name()
            ));
        }
        used[input.0] = true;
        codes[input.0] = encode_index(term.0 + 1, &hedges)
            .ok_or_else(|| "hedges a .fis index cannot encode".to_owned())?;
    }
    let mut outputs = vec!["0".to_owned(); system.outputs().len()];
    // The reader carries the hedges of each conclusion over to the later non-Mamdani ones
    // (fuzzylite's `Consequent::modify`), in output order: fold that back.
    let mut in_order: Vec<&Consequent> = rule.consequents.iter().collect();
    in_order.sort_by_key(|c| c.output.0);
    let mut carried: Vec<Hedge> = Vec::new();
    for c in in_order {
        if outputs[c.output.0] != "0" {
            return Err(format!(
                "output '{}' concluded twice",
                system.outputs()[c.output.0].name()
            ));
        }
        let mamdani = system.outputs()[c.output.0].method() == Ok(OutputMethod::Mamdani);
        let own = if mamdani {
            &c.hedges[..]
        } else {
            c.hedges.strip_suffix(&carried[..]).ok_or_else(|| {
                "conclusion hedges that do not follow fuzzylite's carrying over to later conclusions".to_owned()
            })?
        };
        outputs[c.output.0] = encode_index(c.term.0 + 1, own)
            .ok_or_else(|| "hedges a .fis index cannot encode".to_owned())?;
        carried.splice(0..0, own.iter().copied());
    }
    Ok(format!(
        "{}, {} ({}) : {}",
        codes.join(" "),
        outputs.join(" "),
        number(rule.weight),
        if or { 2 } else { 1 }
    ))
}
