//! Writing a system as `.fll`, exactly or in the closest form fuzzylite can state.

use std::fmt::Write as _;

use fuzzy_core::formula::Var;
use fuzzy_core::{
    Activation, Antecedent, Defuzzifier, Formula as CoreFormula, Hedge, Integration, Mf, NoFire,
    OutOfRange, Output, OutputMethod, OutputSet, Rule, RuleBlock, SamplePoints, System, SystemType,
};

use crate::formats::common::number;
use crate::formats::ExportError;
use crate::formula::{print_formula, Flavor};

use super::names::{comparison_name, hedge_name, shape_to_fll, snorm_name, tnorm_name};
use super::rules::RULE_KEYWORDS;
use super::GENERAL;

#[derive(Default)]
pub(super) struct Writer {
    pub(super) out: String,
    /// Settings written in their closest form (see [`write_closest`]).
    pub(super) notes: Vec<String>,
}

/// A formula as fuzzylite or the rule language writes it; `x` is the firing degree, so a
/// variable called `x` cannot be read.
pub(crate) fn formula_text(
    system: &System,
    formula: &CoreFormula,
    flavor: Flavor,
) -> Result<String, String> {
    let name_of = |var: Var| -> Option<String> {
        match var {
            Var::Input(i) => system.inputs().get(i).map(|v| v.name().to_owned()),
            Var::Output(i) => system.outputs().get(i).map(|v| v.name().to_owned()),
            Var::Degree => Some("x".to_owned()),
        }
    };
    let mut bad = None;
    formula.expr().for_each_var(&mut |var| {
        if var != Var::Degree && name_of(var).as_deref().is_none_or(|n| n == "x") {
            bad = Some(var);
        }
    });
    if let Some(var) = bad {
        return Err(format!(
            "the formula reads {var:?}, which has no name other than 'x' (the firing degree in formulas)"
        ));
    }
    Ok(print_formula(
        formula.expr(),
        &|var| name_of(var).unwrap_or_default(),
        flavor,
    ))
}

fn fail(message: impl Into<String>) -> ExportError {
    ExportError::new("fll", message)
}

fn check_name(kind: &str, name: &str) -> Result<(), ExportError> {
    if name.is_empty()
        || name
            .contains(|c: char| c.is_whitespace() || c == '#' || c == '(' || c == ')' || c == ':')
    {
        return Err(fail(format!(
            "{kind} name '{name}' is empty or has spaces or special characters"
        )));
    }
    if RULE_KEYWORDS.contains(&name) {
        return Err(fail(format!(
            "{kind} name '{name}' is a keyword of the rule language"
        )));
    }
    Ok(())
}

impl Writer {
    pub(super) fn write(&mut self, system: &System) -> Result<(), ExportError> {
        if system.kind() != SystemType::Type1 {
            return Err(fail("fuzzylite has no interval type-2 systems"));
        }
        if system.nan_input != fuzzy_core::NanInput::Propagate {
            return Err(fail("fuzzylite has no policy refusing NaN inputs"));
        }
        // Writing to a `String` cannot fail.
        let _ = writeln!(self.out, "Engine: {}", system.name());
        for input in system.inputs() {
            check_name("input", input.name())?;
            let (min, max) = input.range();
            let lock = match input.out_of_range() {
                OutOfRange::AsIs => false,
                OutOfRange::Clamp => true,
                _ => {
                    return Err(fail(format!(
                        "input '{}': fuzzylite cannot refuse out-of-range values",
                        input.name()
                    )))
                }
            };
            let _ = writeln!(self.out, "InputVariable: {}", input.name());
            let _ = writeln!(self.out, "  enabled: true");
            let _ = writeln!(self.out, "  range: {} {}", number(min), number(max));
            let _ = writeln!(self.out, "  lock-range: {lock}");
            for term in input.terms() {
                check_name("term", &term.name)?;
                if !term.mf.is_type1() {
                    return Err(fail(format!("term '{}' is interval type-2", term.name)));
                }
                let line = self.mf_line(&term.name, term.mf.upper())?;
                let _ = writeln!(self.out, "  term: {line}");
            }
        }
        for output in system.outputs() {
            self.output(system, output)?;
        }
        for block in system.blocks() {
            self.block(system, block)?;
        }
        Ok(())
    }

    fn mf_line(&self, name: &str, mf: &Mf) -> Result<String, ExportError> {
        let (kind, params) = shape_to_fll(mf.shape()).ok_or_else(|| {
            fail(format!(
                "term '{name}': fuzzylite has no {} shape",
                mf.name()
            ))
        })?;
        let mut line = format!("{name} {kind}");
        for p in params {
            line.push(' ');
            line.push_str(&number(p));
        }
        if mf.height() != 1.0 {
            line.push(' ');
            line.push_str(&number(mf.height()));
        }
        Ok(line)
    }

    fn output(&mut self, system: &System, output: &Output) -> Result<(), ExportError> {
        check_name("output", output.name())?;
        let name = output.name();
        let (min, max) = output.range();
        let _ = writeln!(self.out, "OutputVariable: {name}");
        let _ = writeln!(self.out, "  enabled: true");
        let _ = writeln!(self.out, "  range: {} {}", number(min), number(max));
        let _ = writeln!(self.out, "  lock-range: {}", output.lock_range);
        let aggregation = output.aggregation.map_or("none", snorm_name);
        let _ = writeln!(self.out, "  aggregation: {aggregation}");
        let method = output.method().map_err(|e| fail(e.to_string()))?;
        let defuzzifier = match output.defuzzifier {
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
                let kind = match method {
                    fuzzy_core::OutputMethod::Tsukamoto => "Tsukamoto",
                    _ => "TakagiSugeno",
                };
                let d = if output.defuzzifier == Defuzzifier::WeightedSum {
                    "WeightedSum"
                } else {
                    "WeightedAverage"
                };
                format!("{d} {kind}")
            }
            d => {
                let resolution = match output.integration {
                    Integration::Sampled { resolution, points: SamplePoints::Midpoints } => resolution,
                    _ => {
                        return Err(fail(format!(
                            "output '{name}': fuzzylite integrates at the midpoints of equal slices; this output samples both ends or integrates exactly"
                        )))
                    }
                };
                let d = match d {
                    Defuzzifier::Centroid => "Centroid",
                    Defuzzifier::Bisector => "Bisector",
                    Defuzzifier::MeanOfMaximum => "MeanOfMaximum",
                    Defuzzifier::SmallestOfMaximum => "SmallestOfMaximum",
                    _ => "LargestOfMaximum",
                };
                format!("{d} {resolution}")
            }
        };
        let _ = writeln!(self.out, "  defuzzifier: {defuzzifier}");
        let (default, lock_previous) = match output.no_fire {
            NoFire::Nan => (f64::NAN, false),
            NoFire::MidRange => (0.5 * (min + max), false),
            NoFire::Value(v) => (v, false),
            NoFire::Previous => (f64::NAN, true),
            NoFire::Error => {
                return Err(fail(format!(
                    "output '{name}': fuzzylite cannot refuse when no rule fires"
                )))
            }
        };
        let _ = writeln!(self.out, "  default: {}", number(default));
        let _ = writeln!(self.out, "  lock-previous: {lock_previous}");
        for term in output.terms() {
            check_name("term", &term.name)?;
            let line = match &term.set {
                OutputSet::Set(mf) => {
                    if !mf.is_type1() {
                        return Err(fail(format!("term '{}' is interval type-2", term.name)));
                    }
                    self.mf_line(&term.name, mf.upper())?
                }
                OutputSet::Constant(c) => {
                    if c.lower != c.upper {
                        return Err(fail(format!(
                            "term '{}' is an interval constant",
                            term.name
                        )));
                    }
                    format!("{} Constant {}", term.name, number(c.lower))
                }
                OutputSet::IntervalLinear(_) => {
                    return Err(fail(format!(
                        "term '{}' is an interval linear consequent",
                        term.name
                    )))
                }
                OutputSet::Linear(linear) => {
                    let mut line = format!("{} Linear", term.name);
                    debug_assert_eq!(linear.coefficients.len(), system.inputs().len());
                    for &c in linear.coefficients.iter().chain([&linear.constant]) {
                        line.push(' ');
                        line.push_str(&number(c));
                    }
                    line
                }
                OutputSet::Formula(formula) => {
                    let text = formula_text(system, formula, Flavor::Fuzzylite)
                        .map_err(|e| fail(format!("term '{}': {e}", term.name)))?;
                    format!("{} Function {text}", term.name)
                }
            };
            let _ = writeln!(self.out, "  term: {line}");
        }
        Ok(())
    }

    pub(super) fn block(&mut self, system: &System, block: &RuleBlock) -> Result<(), ExportError> {
        if block.name.contains('#') || block.name.contains('\n') {
            return Err(fail(format!(
                "rule block name '{}' has special characters",
                block.name
            )));
        }
        let _ = writeln!(self.out, "RuleBlock: {}", block.name);
        let _ = writeln!(self.out, "  enabled: true");
        let _ = writeln!(self.out, "  conjunction: {}", tnorm_name(block.and));
        let _ = writeln!(self.out, "  disjunction: {}", snorm_name(block.or));
        let _ = writeln!(self.out, "  implication: {}", tnorm_name(block.implication));
        let activation = match block.activation {
            GENERAL => "General".to_owned(),
            Activation::General => {
                self.notes.push(general_note(&block.name));
                "General".to_owned()
            }
            Activation::Proportional => "Proportional".to_owned(),
            Activation::Threshold {
                comparison,
                threshold,
            } => {
                format!(
                    "Threshold {} {}",
                    comparison_name(comparison),
                    number(threshold)
                )
            }
            Activation::First { count, threshold } => {
                format!("First {count} {}", number(threshold))
            }
            Activation::Last { count, threshold } => format!("Last {count} {}", number(threshold)),
            Activation::Highest { count } => format!("Highest {count}"),
            Activation::Lowest { count } => format!("Lowest {count}"),
        };
        let _ = writeln!(self.out, "  activation: {activation}");
        for (rule_idx, rule) in block.rules.iter().enumerate() {
            let text = rule_text(system, rule).map_err(|e| {
                fail(format!(
                    "rule {} of block '{}': {e}",
                    rule_idx + 1,
                    block.name
                ))
            })?;
            let _ = writeln!(self.out, "  rule: {text}");
        }
        Ok(())
    }
}

/// What [`write`] says of the engine's `General` activation, which fuzzylite (and FCL, read
/// as fuzzylite does) can only state with the 1e-6 threshold.
pub(crate) fn general_note(block: &str) -> String {
    format!(
        "rule block '{block}': fuzzylite's General activation ignores rules below an activation degree of 1e-6, the engine's General activation does not (fll::GENERAL states fuzzylite's)"
    )
}

/// A rule as fuzzylite writes it after `rule:` (FCL's `RULE n :` takes the same text).
///
/// # Errors
/// What fuzzylite's rules cannot say: negated compound conditions, conclusion hedges on
/// Mamdani outputs or hedges that do not follow fuzzylite's carrying over.
pub(crate) fn rule_text(system: &System, rule: &Rule) -> Result<String, String> {
    let mut text = String::from("if ");
    antecedent_text(system, &rule.antecedent, false, &mut text)?;
    text.push_str(" then ");
    // fuzzylite carries each conclusion's hedges over to the later ones (see the
    // reader), so conclusion k is written with the hedges it adds to the carried
    // ones; Mamdani conclusions take none (fuzzylite would hedge their degree).
    let mut carried: &[Hedge] = &[];
    for (idx, c) in rule.consequents.iter().enumerate() {
        let output = &system.outputs()[c.output.0];
        let mamdani = output.method() == Ok(OutputMethod::Mamdani);
        let own = c
            .hedges
            .strip_suffix(carried)
            .filter(|_| !mamdani || c.hedges.is_empty());
        let Some(own) = own else {
            return Err(if mamdani {
                "fuzzylite applies conclusion hedges to the activation degree, not the set"
            } else {
                "fuzzylite carries the hedges of a conclusion over to the later ones of its rule, which these hedges do not follow"
            }
            .to_owned());
        };
        carried = &c.hedges;
        if idx > 0 {
            text.push_str(" and ");
        }
        let _ = write!(text, "{} is ", output.name());
        for hedge in own {
            let _ = write!(text, "{} ", hedge_name(*hedge));
        }
        text.push_str(&output.terms()[c.term.0].name);
    }
    if rule.weight != 1.0 {
        let _ = write!(text, " with {}", number(rule.weight));
    }
    Ok(text)
}

/// Writes an antecedent; `in_and` says whether it is an operand of `and` (so that an `or`
/// needs parentheses).
fn antecedent_text(
    system: &System,
    a: &Antecedent,
    in_and: bool,
    out: &mut String,
) -> Result<(), String> {
    match a {
        Antecedent::Is {
            input,
            term,
            hedges,
        } => {
            let variable = &system.inputs()[input.0];
            let _ = write!(out, "{} is ", variable.name());
            let names: Vec<&str> = hedges.iter().map(|h| hedge_name(*h)).collect();
            out.push_str(&names.join(" "));
            // `is any` names no term (fuzzylite's syntax); the reader takes the first.
            if hedges.last() != Some(&Hedge::Any) {
                if !names.is_empty() {
                    out.push(' ');
                }
                out.push_str(&variable.terms()[term.0].name);
            } else if term.0 != 0 {
                return Err("'any' on a term other than the first does not read back".to_owned());
            }
            Ok(())
        }
        Antecedent::Not(inner) => match inner.as_ref() {
            Antecedent::Is {
                input,
                term,
                hedges,
            } => {
                let mut with_not = vec![Hedge::Not];
                with_not.extend(hedges);
                antecedent_text(
                    system,
                    &Antecedent::is_hedged(*input, *term, with_not),
                    in_and,
                    out,
                )
            }
            _ => Err("fuzzylite cannot negate a compound condition".to_owned()),
        },
        Antecedent::And(x, y) => {
            antecedent_text(system, x, true, out)?;
            out.push_str(" and ");
            // `and` is left-associative: a right operand that is itself an `and` needs
            // parentheses to keep the tree.
            let paren = matches!(y.as_ref(), Antecedent::And(..));
            if paren {
                out.push('(');
            }
            antecedent_text(system, y, true, out)?;
            if paren {
                out.push(')');
            }
            Ok(())
        }
        Antecedent::Or(x, y) => {
            if in_and {
                out.push('(');
            }
            antecedent_text(system, x, false, out)?;
            out.push_str(" or ");
            let paren = matches!(y.as_ref(), Antecedent::Or(..));
            if paren {
                out.push('(');
            }
            antecedent_text(system, y, false, out)?;
            if paren {
                out.push(')');
            }
            if in_and {
                out.push(')');
            }
            Ok(())
        }
    }
}
