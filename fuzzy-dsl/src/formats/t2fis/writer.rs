//! Writing an interval type-2 system as `.t2fis`.

use std::fmt::Write as _;

use fuzzy_core::it2::Lower;
use fuzzy_core::{
    Activation, Antecedent, IntervalMf, Linear, OutputSet, System, SystemType, TypeReducer,
};

use crate::formats::common::number;
use crate::formats::fis::{reducer_name, shape_to_matlab, snorm_name, tnorm_name};
use crate::formats::ExportError;

fn fail(message: impl Into<String>) -> ExportError {
    ExportError::new("t2fis", message)
}

pub(super) fn write_system(system: &System) -> Result<String, ExportError> {
    if system.kind() != SystemType::Interval2 {
        return Err(fail(
            "the IT2-FLS toolbox holds interval type-2 systems only (use .fis)",
        ));
    }
    let [block] = system.blocks() else {
        return Err(fail("a .t2fis file has exactly one rule block"));
    };
    if block.activation != Activation::General {
        return Err(fail("the IT2-FLS toolbox has no activation methods"));
    }
    let [output_first, ..] = system.outputs() else {
        return Err(fail("a .t2fis file needs an output"));
    };
    let sugeno = output_first.method() == Ok(fuzzy_core::OutputMethod::Sugeno);
    for output in system.outputs() {
        if output.reducer != output_first.reducer {
            return Err(fail(
                "the outputs have different type reducers; a .t2fis file has one",
            ));
        }
        if (output.method() == Ok(fuzzy_core::OutputMethod::Sugeno)) != sugeno {
            return Err(fail("a .t2fis system is all Sugeno or all Mamdani"));
        }
        if sugeno && output.aggregation.is_some() {
            return Err(fail(format!(
                "output '{}': the toolbox weighs every rule separately",
                output.name()
            )));
        }
    }
    let reducer = match output_first.reducer {
        TypeReducer::KarnikMendel => "KM".to_owned(),
        TypeReducer::Bmm { m, n } => format!("BMM({},{})", number(m), number(n)),
        other => reducer_name(other)
            .ok_or_else(|| fail("unknown type reducer"))?
            .to_ascii_uppercase(),
    };
    let mut out = String::new();
    let q = |kind: &str, name: &str| -> Result<String, ExportError> {
        if name.contains('\'') || name.contains('\n') {
            return Err(fail(format!(
                "{kind} name '{name}' has a quote or a line break"
            )));
        }
        Ok(format!("'{name}'"))
    };
    // Writing to a `String` cannot fail.
    let _ = writeln!(out, "[System]");
    let _ = writeln!(out, "Name={}", q("system", system.name())?);
    let _ = writeln!(out, "Type='{}'", if sugeno { "sugeno" } else { "mamdani" });
    let _ = writeln!(out, "Version=2.0");
    let _ = writeln!(out, "NumInputs={}", system.inputs().len());
    let _ = writeln!(out, "NumOutputs={}", system.outputs().len());
    let _ = writeln!(out, "NumRules={}", block.rules.len());
    let _ = writeln!(out, "AndMethod='{}'", tnorm_name(block.and));
    let _ = writeln!(out, "OrMethod='{}'", snorm_name(block.or));
    let _ = writeln!(out, "ImpMethod='{}'", tnorm_name(block.implication));
    let _ = writeln!(
        out,
        "AggMethod='{}'",
        snorm_name(
            output_first
                .aggregation
                .unwrap_or(fuzzy_core::SNorm::UnboundedSum)
        )
    );
    let _ = writeln!(out, "DefuzzMethod='{}'", output_first.defuzzifier.name());
    let _ = writeln!(out, "TypeRedMethod='{reducer}'");
    for (idx, input) in system.inputs().iter().enumerate() {
        let _ = writeln!(out, "\n[Input{}]", idx + 1);
        let _ = writeln!(out, "Name={}", q("input", input.name())?);
        let (min, max) = input.range();
        let _ = writeln!(out, "Range=[{} {}]", number(min), number(max));
        let _ = writeln!(out, "NumMFs={}", input.terms().len());
        for (k, term) in input.terms().iter().enumerate() {
            write_pair(
                &mut out,
                k + 1,
                &q("term", &term.name)?,
                &term.name,
                &term.mf,
            )?;
        }
    }
    for (idx, output) in system.outputs().iter().enumerate() {
        let _ = writeln!(out, "\n[Output{}]", idx + 1);
        let _ = writeln!(out, "Name={}", q("output", output.name())?);
        let (min, max) = output.range();
        let _ = writeln!(out, "Range=[{} {}]", number(min), number(max));
        let _ = writeln!(out, "NumMFs={}", output.terms().len());
        for (k, term) in output.terms().iter().enumerate() {
            match &term.set {
                OutputSet::Constant(c) => {
                    let _ = writeln!(
                        out,
                        "MF{}={}:'constant',[{} {}]",
                        k + 1,
                        q("term", &term.name)?,
                        number(c.lower),
                        number(c.upper)
                    );
                }
                OutputSet::Linear(linear) => {
                    let half: Vec<String> = linear
                        .coefficients
                        .iter()
                        .chain([&linear.constant])
                        .map(|&c| number(c))
                        .collect();
                    let _ = writeln!(
                        out,
                        "MF{}={}:'linear',[{} {}]",
                        k + 1,
                        q("term", &term.name)?,
                        half.join(" "),
                        half.join(" ")
                    );
                }
                OutputSet::IntervalLinear(interval) => {
                    let half = |linear: &Linear| -> Vec<String> {
                        linear
                            .coefficients
                            .iter()
                            .chain([&linear.constant])
                            .map(|&c| number(c))
                            .collect()
                    };
                    let _ = writeln!(
                        out,
                        "MF{}={}:'linear',[{} {}]",
                        k + 1,
                        q("term", &term.name)?,
                        half(&interval.lower).join(" "),
                        half(&interval.upper).join(" ")
                    );
                }
                OutputSet::Set(mf) => {
                    write_pair(&mut out, k + 1, &q("term", &term.name)?, &term.name, mf)?
                }
                OutputSet::Formula(_) => {
                    return Err(fail(format!(
                        "term '{}': the toolbox has no formula consequents",
                        term.name
                    )))
                }
            }
        }
    }
    let _ = writeln!(out, "\n[Rules]");
    for (rule_idx, rule) in block.rules.iter().enumerate() {
        let fail_rule = |m: &str| fail(format!("rule {}: {m}", rule_idx + 1));
        let or = matches!(rule.antecedent, Antecedent::Or(..));
        let mut codes = vec!["0".to_owned(); system.inputs().len()];
        let mut stack = vec![&rule.antecedent];
        while let Some(a) = stack.pop() {
            match a {
                Antecedent::And(x, y) if !or => stack.extend([y.as_ref(), x.as_ref()]),
                Antecedent::Or(x, y) if or => stack.extend([y.as_ref(), x.as_ref()]),
                Antecedent::Is {
                    input,
                    term,
                    hedges,
                } if hedges.is_empty() || hedges == &[fuzzy_core::Hedge::Not] => {
                    if codes[input.0] != "0" {
                        return Err(fail_rule("an input appears twice"));
                    }
                    let sign = if hedges.is_empty() { "" } else { "-" };
                    codes[input.0] = format!("{sign}{}", term.0 + 1);
                }
                Antecedent::Not(inner) => match inner.as_ref() {
                    Antecedent::Is {
                        input,
                        term,
                        hedges,
                    } if hedges.is_empty() => {
                        if codes[input.0] != "0" {
                            return Err(fail_rule("an input appears twice"));
                        }
                        codes[input.0] = format!("-{}", term.0 + 1);
                    }
                    _ => return Err(fail_rule("only single conditions can be negated")),
                },
                _ => {
                    return Err(fail_rule(
                        "a .t2fis rule is one conjunction or disjunction of plain conditions",
                    ))
                }
            }
        }
        let mut outs = vec!["0".to_owned(); system.outputs().len()];
        for c in &rule.consequents {
            if !c.hedges.is_empty() {
                return Err(fail_rule("conclusions cannot be hedged"));
            }
            outs[c.output.0] = (c.term.0 + 1).to_string();
        }
        let _ = writeln!(
            out,
            "{}, {} ({}) : {}",
            codes.join(" "),
            outs.join(" "),
            number(rule.weight),
            if or { 2 } else { 1 }
        );
    }
    Ok(out)
}

fn write_pair(
    out: &mut String,
    k: usize,
    quoted: &str,
    name: &str,
    mf: &IntervalMf,
) -> Result<(), ExportError> {
    let upper = mf.upper();
    let lower = match mf.lower() {
        Lower::Same => upper.clone(),
        Lower::Explicit(lower) => lower.clone(),
        // A clamped set (see `IntervalMf::clamped`): the file's lower function.
        Lower::Min(first, lower) if first == upper => lower.clone(),
        Lower::Scaled { height, lag, .. } if *lag == [0.0, 0.0] => upper
            .clone()
            .with_height(*height)
            .map_err(|e| fail(e.to_string()))?,
        _ => {
            return Err(fail(format!(
                "term '{name}': the toolbox needs an explicit lower function"
            )))
        }
    };
    for (suffix, f) in [("U", upper), ("L", &lower)] {
        let (kind, params) = shape_to_matlab(f.shape()).ok_or_else(|| {
            fail(format!(
                "term '{name}': no .t2fis name for the {} shape",
                f.name()
            ))
        })?;
        let mut text: Vec<String> = params.iter().map(|&p| number(p)).collect();
        text.push(number(f.height()));
        let _ = writeln!(out, "MF{k}{suffix}={quoted}:'{kind}',[{}]", text.join(" "));
    }
    Ok(())
}
