//! Building a system from the definitions the `.fll` and `.fcl` readers fill: terms with
//! unique names, membership functions, formulas and rule blocks.

use fuzzy_core::formula::Var;
use fuzzy_core::{
    BuildError, Defuzzifier, Formula as CoreFormula, Input, Integration, IntervalMf, Linear, Mf,
    NoFire, OutOfRange, Output, OutputSet, SamplePoints, System, SystemType,
};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::unique_names;
use crate::formula::parse_formula;

use super::linear::linear_formula;
use super::names::{shape_from_fll, TERM_NAMES};
use super::reader::{BlockDef, InputDef, OutputDef, Reader, TermDef};
use super::DEFAULT_RESOLUTION;

impl<'a> Reader<'a> {
    pub(crate) fn build(
        &self,
        name: &str,
        inputs: &[InputDef<'a>],
        outputs: &[OutputDef<'a>],
        blocks: &[BlockDef<'a>],
    ) -> Result<System, Diagnostic> {
        let mut system = System::new(name, SystemType::Type1);
        for def in inputs {
            let (min, max) = def.range.ok_or_else(|| {
                self.err(
                    def.line.span(),
                    format!("input '{}' has no range", def.name),
                )
            })?;
            let mut input = Input::new(def.name, min, max);
            if def.lock_range {
                input = input.with_out_of_range(OutOfRange::Clamp);
            }
            let names = self.unique_names("input", def.name, &def.terms);
            for (term, name) in def.terms.iter().zip(names) {
                let mf = self.mf(term)?;
                input = input.with_term(name, IntervalMf::from_type1(mf));
            }
            system
                .add_input(input)
                .map_err(|e| self.err(def.line.span(), format!("input '{}': {e}", def.name)))?;
        }
        let n_inputs = inputs.len();
        for def in outputs {
            let (min, max) = def.range.ok_or_else(|| {
                self.err(
                    def.line.span(),
                    format!("output '{}' has no range", def.name),
                )
            })?;
            let mut output = Output::new(def.name, min, max);
            let (defuzzifier, resolution) =
                def.defuzzifier.unwrap_or((Defuzzifier::Centroid, None));
            if def.defuzzifier.is_none() {
                return Err(self.err(
                    def.line.span(),
                    format!("output '{}' has no defuzzifier", def.name),
                ));
            }
            output.defuzzifier = defuzzifier;
            output.integration = Integration::Sampled {
                resolution: resolution.unwrap_or(DEFAULT_RESOLUTION),
                points: SamplePoints::Midpoints,
            };
            output.aggregation = def.aggregation;
            output.lock_range = def.lock_range;
            output.no_fire = match (def.lock_previous, def.default.is_nan()) {
                (true, true) => NoFire::Previous,
                (true, false) => {
                    return Err(self.err(
                        def.line.span(),
                        format!(
                            "output '{}': lock-previous with a default value is not supported (the engine's previous value is NaN before the first)",
                            def.name
                        ),
                    ))
                }
                (false, true) => NoFire::Nan,
                (false, false) => NoFire::Value(def.default),
            };
            let names = self.unique_names("output", def.name, &def.terms);
            let mut formula_vars: Vec<(&str, Var)> = vec![("x", Var::Degree)];
            formula_vars.extend(
                inputs
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (d.name, Var::Input(i))),
            );
            formula_vars.extend(
                outputs
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (d.name, Var::Output(i))),
            );
            for (term, name) in def.terms.iter().zip(names) {
                let set = match term.kind {
                    "Constant" => {
                        let [(value, _)] = term.params[..] else {
                            return Err(self.err(term.span, "a Constant term takes one value"));
                        };
                        if !value.is_finite() {
                            return Err(self.err(term.params[0].1, "a constant must be finite"));
                        }
                        OutputSet::Constant(fuzzy_core::Interval::point(value))
                    }
                    "Linear" => {
                        if term.params.len() != n_inputs + 1 {
                            return Err(self.err(
                                term.span,
                                format!(
                                    "a Linear term takes {} coefficients (one per input) and a constant, found {} numbers",
                                    n_inputs,
                                    term.params.len()
                                ),
                            ));
                        }
                        let coefficients = term.params[..n_inputs].iter().map(|p| p.0).collect();
                        OutputSet::Linear(Linear {
                            coefficients,
                            constant: term.params[n_inputs].0,
                        })
                    }
                    "Function" => {
                        let (formula, formula_span) =
                            term.formula.expect("Function terms keep their formula");
                        let names: Vec<&str> = inputs.iter().map(|i| i.name).collect();
                        // Linear in the inputs: a linear term, the fast path. fuzzylite's
                        // `x` (the degree) is never an input here, so such formulas are not
                        // linear.
                        match linear_formula(formula, &names) {
                            Ok(linear) if !names.contains(&"x") => OutputSet::Linear(linear),
                            _ => OutputSet::Formula(self.formula(
                                term.name,
                                formula,
                                formula_span,
                                &formula_vars,
                            )?),
                        }
                    }
                    _ => OutputSet::Set(IntervalMf::from_type1(self.mf(term)?)),
                };
                output = output.with_term(name, set);
            }
            system
                .add_output(output)
                .map_err(|e| self.err(def.line.span(), format!("output '{}': {e}", def.name)))?;
        }
        for block in blocks.iter().filter(|b| b.enabled) {
            let built = self.block(&system, block, outputs)?;
            system.add_block(built).map_err(|e| {
                // An error about one rule points at that rule's line, others at the
                // block's first rule.
                let rule_idx = match &e {
                    BuildError::UnknownReference { rule, .. } => *rule,
                    _ => 0,
                };
                let line = block
                    .rules
                    .get(rule_idx)
                    .or(block.rules.first())
                    .map_or(Span::new(0, 0), |(line, _)| line.span());
                self.err(line, format!("rule block '{}': {e}", block.name))
            })?;
        }
        Ok(system)
    }

    /// The names of a variable's terms, with later duplicates renamed `NAME_2`, `NAME_3`,
    /// ... (each with a warning): fuzzylite accepts duplicates and resolves a name in rules
    /// to the first term with it (`Variable::getTerm`), which the renaming keeps.
    fn unique_names(&self, kind: &str, variable: &str, terms: &[TermDef<'a>]) -> Vec<String> {
        let names: Vec<&str> = terms.iter().map(|term| term.name).collect();
        unique_names(&names, |idx, name, first| {
            let term = &terms[idx];
            self.warnings.borrow_mut().push(
                self.err(
                    term.span,
                    format!(
                        "{kind} '{variable}': duplicate term name '{}' renamed '{name}'; rules naming '{}' use the first (as fuzzylite does)",
                        term.name, term.name
                    ),
                )
                .with_label(terms[first].span, "the first term of that name"),
            );
        })
    }

    /// A `Function` term's formula, over `x` (the degree), the inputs and the outputs.
    fn formula(
        &self,
        term: &str,
        text: &str,
        span: Span,
        vars: &[(&str, Var)],
    ) -> Result<CoreFormula, Diagnostic> {
        let expr = parse_formula(text, vars).map_err(|e| {
            let at = Span::new(span.start + e.range.start, span.start + e.range.end);
            self.err(at, format!("term '{term}': {}", e.message))
                .with_hint_opt(e.hint)
        })?;
        CoreFormula::new(expr).map_err(|e| self.err(span, format!("term '{term}': {e}")))
    }

    /// A membership function from a term definition (fuzzylite's parameter order).
    fn mf(&self, term: &TermDef<'a>) -> Result<Mf, Diagnostic> {
        let p: Vec<f64> = term.params.iter().map(|p| p.0).collect();
        let arity = match term.kind {
            "Triangle" | "Bell" => 3,
            "Trapezoid" | "PiShape" | "GaussianProduct" | "SigmoidDifference"
            | "SigmoidProduct" => 4,
            "Gaussian" | "Sigmoid" | "SShape" | "ZShape" | "Ramp" | "Rectangle" | "Cosine"
            | "Concave" | "Spike" | "Binary" => 2,
            "Constant" => 1,
            "Discrete" => 0,
            "Linear" | "Function" => {
                return Err(self.err(
                    term.kind_span,
                    format!(
                        "term '{}': {} terms belong to output variables",
                        term.name, term.kind
                    ),
                ))
            }
            other => {
                return Err(self
                    .err(term.kind_span, format!("unknown term type '{other}'"))
                    .with_hint_opt(did_you_mean(other, TERM_NAMES)))
            }
        };
        let (shape_params, height) = if term.kind == "Discrete" {
            if p.len() % 2 == 1 {
                (&p[..p.len() - 1], p.last().copied())
            } else {
                (&p[..], None)
            }
        } else if p.len() == arity {
            (&p[..], None)
        } else if p.len() == arity + 1 {
            (&p[..arity], Some(p[arity]))
        } else {
            return Err(self.err(
                term.span,
                format!(
                    "term '{}': {} takes {} parameters and an optional height, found {}",
                    term.name,
                    term.kind,
                    arity,
                    p.len()
                ),
            ));
        };
        let shape = shape_from_fll(term.kind, shape_params);
        let mf = Mf::new(shape)
            .map_err(|e| self.err(term.span, format!("term '{}': {e}", term.name)))?;
        match height {
            Some(h) => mf
                .with_height(h)
                .map_err(|e| self.err(term.span, format!("term '{}': {e}", term.name))),
            None => Ok(mf),
        }
    }
}
