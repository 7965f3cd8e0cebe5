//! Reading a `.t2fis` file into an interval type-2 system: variables, their upper and
//! lower functions, crisp and interval consequents, and the rules.

use fuzzy_core::{
    Activation, Antecedent, BuildError, Consequent, Defuzzifier, Input, InputId, Interval,
    IntervalLinear, IntervalMf, Linear, Mf, NoFire, Output, OutputId, OutputSet, Rule, RuleBlock,
    System, SystemType, TermId,
};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::{diag, number, parse_number};
use crate::formats::fis::{
    check_term, connection, decode_index, matlab_mf, reducer_of, snorm_of, term_indices, tnorm_of,
    Entry, Ini, MfSpec, Section, MF_NAMES,
};

pub(super) fn read_diagnosed(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), Diagnostic> {
    let ini = Ini::parse(source, file_name)?;
    let reader = Reader {
        ini: &ini,
        source,
        file_name,
        warnings: std::cell::RefCell::new(Vec::new()),
    };
    let system = reader.read()?;
    Ok((system, reader.warnings.into_inner()))
}

struct Reader<'r, 'a> {
    ini: &'r Ini<'a>,
    source: &'a str,
    file_name: &'a str,
    /// What was read otherwise than written, in file order.
    warnings: std::cell::RefCell<Vec<Diagnostic>>,
}

impl<'a> Reader<'_, 'a> {
    fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        diag(self.source, self.file_name, span, message)
    }

    fn read(&self) -> Result<System, Diagnostic> {
        let ini = self.ini;
        let sys = ini
            .section("System")
            .ok_or_else(|| self.err(Span::new(0, 0), "expected a [System] section"))?;
        let name = match sys.get("Name") {
            Some(e) => ini.string(e)?,
            None => "Untitled",
        };
        let type_entry = ini.require(sys, "Type")?;
        let sugeno = match ini.string(type_entry)? {
            "sugeno" => true,
            "mamdani" => false,
            other => {
                return Err(self
                    .err(
                        type_entry.value_span(),
                        format!("unknown system type '{other}'"),
                    )
                    .with_hint_opt(did_you_mean(other, ["sugeno", "mamdani"])))
            }
        };
        let text_of = |key: &str, default: &'static str| -> Result<(String, Span), Diagnostic> {
            match sys.get(key) {
                Some(e) => Ok((ini.string(e)?.to_owned(), e.value_span())),
                None => Ok((default.to_owned(), sys.header.span())),
            }
        };
        let (and_name, and_span) = text_of("AndMethod", "min")?;
        let and = tnorm_of(&and_name)
            .ok_or_else(|| self.err(and_span, format!("unknown AndMethod '{and_name}'")))?;
        let (or_name, or_span) = text_of("OrMethod", "max")?;
        let or = snorm_of(&or_name)
            .ok_or_else(|| self.err(or_span, format!("unknown OrMethod '{or_name}'")))?;
        let (imp_name, imp_span) = text_of("ImpMethod", "min")?;
        let implication = tnorm_of(&imp_name)
            .ok_or_else(|| self.err(imp_span, format!("unknown ImpMethod '{imp_name}'")))?;
        let (agg_name, agg_span) = text_of("AggMethod", "max")?;
        let aggregation = snorm_of(&agg_name)
            .ok_or_else(|| self.err(agg_span, format!("unknown AggMethod '{agg_name}'")))?;
        let (red_name, red_span) = text_of("TypeRedMethod", "Karnik-Mendel")?;
        let reducer = reducer_of(&red_name).ok_or_else(|| {
            self.err(
                red_span,
                format!("unknown type-reduction method '{red_name}'"),
            )
            .with_hint_opt(did_you_mean(
                &red_name,
                [
                    "Karnik-Mendel",
                    "KM",
                    "EKM",
                    "IASC",
                    "EIASC",
                    "EODS",
                    "WM",
                    "NT",
                    "BMM(0.5,0.5)",
                ],
            ))
        })?;
        let (defuzz_name, defuzz_span) =
            text_of("DefuzzMethod", if sugeno { "wtaver" } else { "centroid" })?;
        let n_inputs = ini.count(ini.require(sys, "NumInputs")?)?;
        let n_outputs = ini.count(ini.require(sys, "NumOutputs")?)?;

        let mut system = System::new(name, SystemType::Interval2);
        for idx in 1..=n_inputs {
            let section = self.ini.variable_section("Input", idx)?;
            let (name, (min, max), pairs) = self.variable(section, true)?;
            let mut input = Input::new(name, min, max);
            for (upper, lower) in pairs {
                let (term_name, mf) =
                    self.pair(&upper, lower.as_ref().expect("inputs come in pairs"))?;
                input = input.with_term(term_name, mf);
            }
            system
                .add_input(input)
                .map_err(|e| self.err(section.header.span(), format!("input {idx}: {e}")))?;
        }
        for idx in 1..=n_outputs {
            let section = self.ini.variable_section("Output", idx)?;
            let (name, (min, max), pairs) = self.variable(section, !sugeno)?;
            let mut output = if sugeno {
                let mut o = Output::sugeno(name, min, max);
                if defuzz_name == "wtsum" {
                    o.defuzzifier = Defuzzifier::WeightedSum;
                }
                o
            } else {
                let mut o = Output::new(name, min, max);
                o.aggregation = Some(aggregation);
                o.defuzzifier = match defuzz_name.as_str() {
                    "centroid" => Defuzzifier::Centroid,
                    _ => {
                        return Err(self.err(
                            defuzz_span,
                            format!(
                            "unsupported DefuzzMethod '{defuzz_name}' for an IT2 Mamdani output"
                        ),
                        ))
                    }
                };
                o
            };
            output.reducer = reducer;
            output.no_fire = NoFire::Nan;
            for (first, second) in pairs {
                if sugeno {
                    let spec = ini.mf(&first)?;
                    output = output.with_term(spec.name, self.crisp_term(&spec, n_inputs)?);
                } else {
                    let (term_name, mf) = self.pair(
                        &first,
                        second.as_ref().expect("Mamdani outputs come in pairs"),
                    )?;
                    output = output.with_set(term_name, mf);
                }
            }
            system
                .add_output(output)
                .map_err(|e| self.err(section.header.span(), format!("output {idx}: {e}")))?;
        }
        let block = self.rules(&system, and, or, implication)?;
        let first_rule = ini
            .section("Rules")
            .and_then(|s| s.raw.first())
            .map_or(ini.end(), |l| l.span());
        system
            .add_block(block)
            .map_err(|e| self.err(first_rule, e.to_string()))?;
        Ok(system)
    }

    /// Name, range and MF entries: `(MFkU, Some(MFkL))` pairs, or `(MFk, None)` singles.
    #[allow(clippy::type_complexity)]
    fn variable(
        &self,
        section: &Section<'a>,
        pairs: bool,
    ) -> Result<(&'a str, (f64, f64), Vec<(Entry<'a>, Option<Entry<'a>>)>), Diagnostic> {
        let ini = self.ini;
        let name = ini.string(ini.require(section, "Name")?)?;
        let range = ini.range(ini.require(section, "Range")?)?;
        let count_entry = ini.require(section, "NumMFs")?;
        let n_mfs = ini.count(count_entry)?;
        let mut out = Vec::new();
        for k in 1..=n_mfs {
            let missing = |key: &str| {
                self.err(
                    count_entry.value_span(),
                    format!("NumMFs is {n_mfs} but there is no {key}"),
                )
            };
            if pairs {
                let upper = section
                    .get(&format!("MF{k}U"))
                    .ok_or_else(|| missing(&format!("MF{k}U")))?;
                let lower = section
                    .get(&format!("MF{k}L"))
                    .ok_or_else(|| missing(&format!("MF{k}L")))?;
                out.push((*upper, Some(*lower)));
            } else {
                let single = section
                    .get(&format!("MF{k}"))
                    .ok_or_else(|| missing(&format!("MF{k}")))?;
                out.push((*single, None));
            }
        }
        Ok((name, range, out))
    }

    /// An `MF` with its trailing height.
    fn height_mf(&self, spec: &MfSpec<'_>) -> Result<Mf, Diagnostic> {
        let (params, span) = self.ini.array(&spec.line, spec.params_text)?;
        let Some((&height, shape_params)) = params.split_last() else {
            return Err(self.err(
                span,
                format!("term '{}': expected parameters and a height", spec.name),
            ));
        };
        let mf = matlab_mf(spec.kind, shape_params).map_err(|message| {
            let at = if message.starts_with("unknown") {
                spec.kind_span
            } else {
                span
            };
            self.err(
                at,
                format!(
                    "term '{}': {message} (the last number is the height)",
                    spec.name
                ),
            )
            .with_hint_opt(did_you_mean(spec.kind, MF_NAMES))
        })?;
        mf.with_height(height)
            .map_err(|e| self.err(span, format!("term '{}': {e}", spec.name)))
    }

    /// The interval set of an `MFkU`/`MFkL` pair, named after the upper entry.
    fn pair(
        &self,
        upper: &Entry<'a>,
        lower: &Entry<'a>,
    ) -> Result<(&'a str, IntervalMf), Diagnostic> {
        let upper_spec = self.ini.mf(upper)?;
        let lower_spec = self.ini.mf(lower)?;
        let upper_mf = self.height_mf(&upper_spec)?;
        let lower_mf = self.height_mf(&lower_spec)?;
        let set = match IntervalMf::new(upper_mf.clone(), lower_mf.clone()) {
            Ok(set) => set,
            Err(BuildError::LowerAboveUpper { at, lower, upper }) => {
                self.warnings.borrow_mut().push(self.err(
                    lower_spec.params_span,
                    format!(
                        "term '{}': the lower function rises above the upper one (at x = {}: \
                         lower {} > upper {}); it is clipped to the upper one",
                        upper_spec.name,
                        number(at),
                        number(lower),
                        number(upper)
                    ),
                ));
                IntervalMf::clamped(upper_mf, lower_mf)
            }
            Err(e) => {
                return Err(self.err(
                    lower_spec.params_span,
                    format!("term '{}': {e}", upper_spec.name),
                ))
            }
        };
        Ok((upper_spec.name, set))
    }

    fn crisp_term(&self, spec: &MfSpec<'_>, n_inputs: usize) -> Result<OutputSet, Diagnostic> {
        let (params, span) = self.ini.array(&spec.line, spec.params_text)?;
        match spec.kind {
            "constant" => match params[..] {
                [v] => Ok(OutputSet::Constant(Interval::point(v))),
                [lower, upper] if lower <= upper => {
                    Ok(OutputSet::Constant(Interval::new(lower, upper)))
                }
                [_, _] => Err(self.err(
                    span,
                    format!(
                        "term '{}': interval constant with lower end above upper end",
                        spec.name
                    ),
                )),
                _ => Err(self.err(
                    span,
                    format!("term '{}': constant takes [lower upper]", spec.name),
                )),
            },
            "linear" => {
                let n = n_inputs + 1;
                if params.len() == n {
                    return Ok(OutputSet::Linear(Linear {
                        coefficients: params[..n_inputs].to_vec(),
                        constant: params[n_inputs],
                    }));
                }
                if params.len() != 2 * n {
                    return Err(self.err(
                        span,
                        format!(
                            "term '{}': linear takes two functions of {} coefficients and a constant ({} numbers), found {}",
                            spec.name,
                            n_inputs,
                            2 * n,
                            params.len()
                        ),
                    ));
                }
                let half = |part: &[f64]| Linear {
                    coefficients: part[..n_inputs].to_vec(),
                    constant: part[n_inputs],
                };
                // Two equal halves are a crisp linear function.
                if params[..n] == params[n..] {
                    return Ok(OutputSet::Linear(half(&params[..n])));
                }
                Ok(OutputSet::IntervalLinear(IntervalLinear {
                    lower: half(&params[..n]),
                    upper: half(&params[n..]),
                }))
            }
            other => Err(self.err(
                spec.kind_span,
                format!(
                    "term '{}': a Sugeno output needs constant or linear terms, found '{other}'",
                    spec.name
                ),
            )),
        }
    }

    fn rules(
        &self,
        system: &System,
        and: fuzzy_core::TNorm,
        or: fuzzy_core::SNorm,
        implication: fuzzy_core::TNorm,
    ) -> Result<RuleBlock, Diagnostic> {
        let mut block = RuleBlock {
            name: String::new(),
            and,
            or,
            implication,
            activation: Activation::General,
            rules: Vec::new(),
        };
        let Some(section) = self.ini.section("Rules") else {
            return Ok(block);
        };
        let n_inputs = system.inputs().len();
        let n_outputs = system.outputs().len();
        for line in &section.raw {
            let text = line.text.trim();
            let bad = || {
                self.err(
                    line.span_of(text),
                    "expected a rule 'INPUTS, OUTPUTS (WEIGHT) : CONNECTION'",
                )
            };
            let (indices, rest) = text.split_once('(').ok_or_else(bad)?;
            let (weight_text, rest) = rest.split_once(')').ok_or_else(bad)?;
            let connection_text = rest.trim().strip_prefix(':').ok_or_else(bad)?.trim();
            let (antecedent_text, consequent_text) = indices.split_once(',').ok_or_else(bad)?;
            let antecedents = term_indices(line, antecedent_text, |span, m| self.err(span, m))?;
            let consequents = term_indices(line, consequent_text, |span, m| self.err(span, m))?;
            if antecedents.len() != n_inputs {
                return Err(self.err(
                    line.span(),
                    format!(
                        "expected {n_inputs} input indices, found {}",
                        antecedents.len()
                    ),
                ));
            }
            if consequents.len() != n_outputs {
                return Err(self.err(
                    line.span(),
                    format!(
                        "expected {n_outputs} output indices, found {}",
                        consequents.len()
                    ),
                ));
            }
            let weight = parse_number(weight_text.trim())
                .filter(|w| (0.0..=1.0).contains(w))
                .ok_or_else(|| {
                    self.err(
                        line.span_of(weight_text.trim()),
                        "expected a weight in [0, 1]",
                    )
                })?;
            let is_or = connection(connection_text)
                .map_err(|m| self.err(line.span_of(connection_text), m))?;
            let mut leaves = Vec::new();
            for (input_idx, &(code, span)) in antecedents.iter().enumerate() {
                let (term, hedges) = decode_index(code).map_err(|m| self.err(span, m))?;
                if term == 0 {
                    continue;
                }
                if hedges.iter().any(|h| *h != fuzzy_core::Hedge::Not) {
                    return Err(self.err(
                        span,
                        "the IT2-FLS toolbox has no hedges (only negative indices)",
                    ));
                }
                let variable = &system.inputs()[input_idx];
                check_term("input", variable.name(), variable.terms().len(), term)
                    .map_err(|m| self.err(span, m))?;
                leaves.push(Antecedent::is_hedged(
                    InputId(input_idx),
                    TermId(term - 1),
                    hedges,
                ));
            }
            let antecedent = leaves
                .into_iter()
                .reduce(|a, b| if is_or { a.or(b) } else { a.and(b) })
                .ok_or_else(|| self.err(line.span(), "a rule needs at least one condition"))?;
            let mut conclusions = Vec::new();
            for (output_idx, &(code, span)) in consequents.iter().enumerate() {
                let (term, hedges) = decode_index(code).map_err(|m| self.err(span, m))?;
                if term == 0 {
                    continue;
                }
                if !hedges.is_empty() {
                    return Err(self.err(span, "conclusions cannot be negated"));
                }
                let variable = &system.outputs()[output_idx];
                check_term("output", variable.name(), variable.terms().len(), term)
                    .map_err(|m| self.err(span, m))?;
                conclusions.push(Consequent::new(OutputId(output_idx), TermId(term - 1)));
            }
            if conclusions.is_empty() {
                continue;
            }
            block.rules.push(Rule {
                antecedent,
                consequents: conclusions,
                weight,
            });
        }
        Ok(block)
    }
}
