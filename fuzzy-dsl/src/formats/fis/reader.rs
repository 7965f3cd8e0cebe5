//! Reading a `.fis` file into a system: the `[System]` settings, the variables and their
//! membership functions (type-1 and type-2), and the rules.

use std::cell::RefCell;

use fuzzy_core::formula::Var;
use fuzzy_core::{
    Defuzzifier, Formula, Input, Integration, Interval, IntervalMf, Linear, Mf, NoFire, Output,
    OutputSet, SNorm, SamplePoints, System, SystemType, TNorm, TypeReducer,
};

use crate::ast::Span;
use crate::diagnostics::{did_you_mean, Diagnostic};
use crate::formats::common::{canonical, diag, lookup, parse_number, unique_names, Names};
use crate::formula::parse_formula;

use super::ini::{Entry, Ini, MfSpec, Section};
use super::names::{matlab_mf, reducer_of, DEFUZZIFIERS, MF_NAMES, SNORMS, TNORMS};
use super::{MATLAB_DEFAULT_LAG, MATLAB_RESOLUTION};

pub(super) fn read_diagnosed(
    source: &str,
    file_name: &str,
) -> Result<(System, Vec<Diagnostic>), Diagnostic> {
    let ini = Ini::parse(source, file_name)?;
    let reader = Reader {
        ini: &ini,
        source,
        file_name,
        warnings: RefCell::new(Vec::new()),
    };
    let system = reader.read()?;
    Ok((system, reader.warnings.into_inner()))
}

pub(super) struct Reader<'r, 'a> {
    pub(super) ini: &'r Ini<'a>,
    pub(super) source: &'a str,
    pub(super) file_name: &'a str,
    /// Warnings so far (renamed duplicate terms).
    pub(super) warnings: RefCell<Vec<Diagnostic>>,
}

/// The system-wide settings of `[System]`.
pub(super) struct Settings {
    pub(super) kind: Kind,
    pub(super) and: TNorm,
    pub(super) or: SNorm,
    pub(super) implication: TNorm,
    pub(super) aggregation: SNorm,
    pub(super) defuzzifier: Defuzzifier,
    pub(super) reducer: TypeReducer,
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Mamdani,
    Sugeno,
    /// fuzzylite's mixed systems: each output by its terms.
    Hybrid,
}

impl<'a> Reader<'_, 'a> {
    pub(super) fn err(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        diag(self.source, self.file_name, span, message)
    }

    fn read(&self) -> Result<System, Diagnostic> {
        let ini = self.ini;
        let system_section = ini
            .section("System")
            .ok_or_else(|| self.err(Span::new(0, 0), "expected a [System] section"))?;
        let name = match system_section.get("Name") {
            Some(e) => ini.string(e)?,
            None => "Untitled",
        };
        let type_entry = ini.require(system_section, "Type")?;
        let type_name = ini.string(type_entry)?;
        let (kind, type2) = match type_name {
            "mamdani" => (Kind::Mamdani, false),
            "sugeno" => (Kind::Sugeno, false),
            "hybrid" | "tsukamoto" => (Kind::Hybrid, false),
            "mamdanitype2" => (Kind::Mamdani, true),
            "sugenotype2" => (Kind::Sugeno, true),
            other => {
                return Err(self
                    .err(
                        type_entry.value_span(),
                        format!("unknown system type '{other}'"),
                    )
                    .with_hint_opt(did_you_mean(
                        other,
                        ["mamdani", "sugeno", "mamdanitype2", "sugenotype2"],
                    )))
            }
        };
        let settings = Settings {
            kind,
            and: self.norm(system_section, "AndMethod", "min", TNORMS)?,
            or: self.norm(system_section, "OrMethod", "max", SNORMS)?,
            implication: self.norm(system_section, "ImpMethod", "min", TNORMS)?,
            aggregation: self.norm(system_section, "AggMethod", "max", SNORMS)?,
            defuzzifier: self.norm(
                system_section,
                "DefuzzMethod",
                if kind == Kind::Sugeno {
                    "wtaver"
                } else {
                    "centroid"
                },
                DEFUZZIFIERS,
            )?,
            reducer: match system_section.get("TypeReductionMethod") {
                None => TypeReducer::KarnikMendel,
                Some(e) => {
                    let text = ini.string(e)?;
                    reducer_of(text).ok_or_else(|| {
                        self.err(
                            e.value_span(),
                            format!("unknown type-reduction method '{text}'"),
                        )
                        .with_hint_opt(did_you_mean(text, ["karnikmendel", "ekm", "iasc", "eiasc"]))
                    })?
                }
            },
        };
        let n_inputs = ini.count(ini.require(system_section, "NumInputs")?)?;
        let n_outputs = ini.count(ini.require(system_section, "NumOutputs")?)?;
        let mut system = System::new(
            name,
            if type2 {
                SystemType::Interval2
            } else {
                SystemType::Type1
            },
        );
        for idx in 1..=n_inputs {
            let section = self.ini.variable_section("Input", idx)?;
            let (name, range, mfs) = self.variable(section)?;
            let mut input = Input::new(name, range.0, range.1);
            let specs: Vec<MfSpec<'_>> = mfs.iter().map(|e| ini.mf(e)).collect::<Result<_, _>>()?;
            let names = self.unique_names("input", name, &specs);
            for (spec, term_name) in specs.iter().zip(names) {
                let mf = self.input_mf(spec, type2)?;
                input = input.with_term(term_name, mf);
            }
            system
                .add_input(input)
                .map_err(|e| self.err(section.header.span(), format!("input {idx}: {e}")))?;
        }
        // Formulas read `x` (the degree, as in fuzzylite), the inputs and every output.
        let input_names: Vec<String> = system
            .inputs()
            .iter()
            .map(|i| i.name().to_owned())
            .collect();
        let mut vars: Vec<(&str, Var)> = vec![("x", Var::Degree)];
        for (i, input) in input_names.iter().enumerate() {
            vars.push((input.as_str(), Var::Input(i)));
        }
        for idx in 1..=n_outputs {
            let section = self.ini.variable_section("Output", idx)?;
            vars.push((
                ini.string(ini.require(section, "Name")?)?,
                Var::Output(idx - 1),
            ));
        }
        for idx in 1..=n_outputs {
            let section = self.ini.variable_section("Output", idx)?;
            let output = self.output(section, &settings, n_inputs, type2, &vars)?;
            system
                .add_output(output)
                .map_err(|e| self.err(section.header.span(), format!("output {idx}: {e}")))?;
        }
        let block = self.rules(&system, &settings)?;
        let first_rule = ini
            .section("Rules")
            .and_then(|s| s.raw.first())
            .map_or(ini.end(), |l| l.span());
        system
            .add_block(block)
            .map_err(|e| self.err(first_rule, e.to_string()))?;
        Ok(system)
    }

    /// The norm or defuzzifier named by `key`, `default` when the key is missing.
    fn norm<T: Copy>(
        &self,
        section: &Section<'_>,
        key: &str,
        default: &str,
        names: &Names<T>,
    ) -> Result<T, Diagnostic> {
        let (name, span) = match section.get(key) {
            Some(e) => (self.ini.string(e)?, e.value_span()),
            None => (default, section.header.span()),
        };
        lookup(names, name).ok_or_else(|| {
            self.err(span, format!("unknown {key} '{name}'"))
                .with_hint_opt(did_you_mean(name, canonical(names)))
        })
    }

    /// Name, range and MF entries (in order, checked against `NumMFs`).
    #[allow(clippy::type_complexity)]
    fn variable(
        &self,
        section: &Section<'a>,
    ) -> Result<(&'a str, (f64, f64), Vec<Entry<'a>>), Diagnostic> {
        let ini = self.ini;
        let name = ini.string(ini.require(section, "Name")?)?;
        let range = ini.range(ini.require(section, "Range")?)?;
        let n_mfs_entry = ini.require(section, "NumMFs")?;
        let n_mfs = ini.count(n_mfs_entry)?;
        let mut mfs = Vec::new();
        for k in 1..=n_mfs {
            let key = format!("MF{k}");
            let entry = section.get(&key).ok_or_else(|| {
                self.err(
                    n_mfs_entry.value_span(),
                    format!("NumMFs is {n_mfs} but there is no {key}"),
                )
            })?;
            mfs.push(*entry);
        }
        Ok((name, range, mfs))
    }

    fn input_mf(&self, spec: &MfSpec<'_>, type2: bool) -> Result<IntervalMf, Diagnostic> {
        let mf = self.type1_mf(spec)?;
        if type2 {
            self.type2_lower(spec, mf)
        } else {
            if !spec.tail.is_empty() {
                return Err(self.err(
                    spec.line.span_of(spec.tail),
                    "unexpected text after the parameters",
                ));
            }
            Ok(IntervalMf::from_type1(mf))
        }
    }

    fn type1_mf(&self, spec: &MfSpec<'_>) -> Result<Mf, Diagnostic> {
        if spec.kind == "function" {
            return Err(self.err(
                spec.kind_span,
                format!("term '{}': function terms (formulas) are not supported: the engine has no formula terms", spec.name),
            ));
        }
        if spec.kind == "linear" {
            return Err(self.err(
                spec.kind_span,
                format!(
                    "term '{}': linear terms belong to Sugeno outputs",
                    spec.name
                ),
            ));
        }
        let (params, _) = self.ini.array(&spec.line, spec.params_text)?;
        matlab_mf(spec.kind, &params).map_err(|message| {
            let span = if message.starts_with("unknown") {
                spec.kind_span
            } else {
                spec.params_span
            };
            self.err(span, format!("term '{}': {message}", spec.name))
                .with_hint_opt(did_you_mean(spec.kind, MF_NAMES))
        })
    }

    /// MATLAB type-2: `,SCALE,[LAG]` after the upper parameters.
    fn type2_lower(&self, spec: &MfSpec<'_>, upper: Mf) -> Result<IntervalMf, Diagnostic> {
        let mut scale = 1.0;
        let mut lag = [MATLAB_DEFAULT_LAG; 2];
        let tail = spec.tail;
        if !tail.is_empty() {
            let rest = tail
                .strip_prefix(',')
                .ok_or_else(|| {
                    self.err(
                        spec.line.span_of(tail),
                        "expected ',LOWERSCALE,[LOWERLAG]' after the parameters",
                    )
                })?
                .trim();
            // SCALE,[LAG] or, bracketed lag first, [LAG],SCALE (the order is not
            // documented; a bracketed item is always the lag).
            let (first, second) = match rest.split_once(',').filter(|_| !rest.starts_with('[')) {
                Some((s, l)) => (s.trim(), Some(l.trim())),
                None => match rest.find(']') {
                    Some(close) if rest.starts_with('[') => {
                        let after = rest[close + 1..].trim().strip_prefix(',').map(str::trim);
                        (&rest[..=close], after)
                    }
                    _ => (rest, None),
                },
            };
            let (scale_text, lag_text) = if first.starts_with('[') {
                (second.unwrap_or("1"), Some(first))
            } else {
                (first, second)
            };
            scale = parse_number(scale_text).ok_or_else(|| {
                self.err(
                    spec.line.span_of(scale_text),
                    "expected the lower scale, a number in (0, 1]",
                )
            })?;
            if let Some(lag_text) = lag_text {
                lag = if lag_text.starts_with('[') {
                    let (values, span) = self.ini.array(&spec.line, lag_text)?;
                    match values[..] {
                        [l] => [l, l],
                        [l, r] => [l, r],
                        _ => return Err(self.err(span, "expected the lower lag as 'L' or '[L R]'")),
                    }
                } else {
                    let l = parse_number(lag_text).ok_or_else(|| {
                        self.err(
                            spec.line.span_of(lag_text),
                            "expected the lower lag, a number in [0, 1)",
                        )
                    })?;
                    [l, l]
                };
            }
        }
        if !(scale > 0.0 && scale <= 1.0) {
            return Err(self.err(
                spec.line.span_of(spec.tail),
                format!("term '{}': lower scale {scale} outside (0, 1]", spec.name),
            ));
        }
        let height = scale * upper.height();
        IntervalMf::scaled(upper, height, lag).map_err(|e| {
            self.err(
                spec.line.span_of(spec.tail),
                format!("term '{}': {e}", spec.name),
            )
        })
    }

    fn output(
        &self,
        section: &Section<'a>,
        settings: &Settings,
        n_inputs: usize,
        type2: bool,
        vars: &[(&str, Var)],
    ) -> Result<Output, Diagnostic> {
        let (name, (min, max), mfs) = self.variable(section)?;
        let specs: Vec<MfSpec<'_>> = mfs
            .iter()
            .map(|e| self.ini.mf(e))
            .collect::<Result<_, _>>()?;
        let crisp = specs
            .iter()
            .filter(|s| matches!(s.kind, "constant" | "linear" | "function"))
            .count();
        let is_sugeno = match settings.kind {
            Kind::Sugeno => true,
            Kind::Mamdani => false,
            Kind::Hybrid => crisp > 0 && crisp == specs.len(),
        };
        if settings.kind == Kind::Sugeno && crisp != specs.len() {
            let bad = specs
                .iter()
                .find(|s| !matches!(s.kind, "constant" | "linear" | "function"))
                .expect("counted above");
            return Err(self.err(
                bad.kind_span,
                format!("Sugeno output '{name}' needs constant, linear or function terms"),
            ));
        }
        let mut output = if is_sugeno {
            let mut o = Output::sugeno(name, min, max);
            if settings.defuzzifier == Defuzzifier::WeightedSum {
                o.defuzzifier = Defuzzifier::WeightedSum;
            }
            o
        } else {
            let mut o = Output::new(name, min, max);
            o.defuzzifier = settings.defuzzifier;
            if settings.defuzzifier.is_weighted() {
                // Tsukamoto (fuzzylite): each rule separately, as its weighted defuzzifiers do.
                o.aggregation = None;
            } else {
                o.aggregation = Some(settings.aggregation);
            }
            o
        };
        output.integration = Integration::Sampled {
            resolution: MATLAB_RESOLUTION,
            points: SamplePoints::Endpoints,
        };
        output.no_fire = NoFire::MidRange;
        output.reducer = settings.reducer;
        let names = self.unique_names("output", name, &specs);
        for (spec, term_name) in specs.iter().zip(names) {
            let set = match spec.kind {
                "function" if is_sugeno => {
                    // `[formula]`: the text between the brackets.
                    let inner = spec
                        .params_text
                        .strip_prefix('[')
                        .and_then(|t| t.strip_suffix(']'))
                        .unwrap_or(spec.params_text);
                    let offset =
                        spec.params_text.len() - spec.params_text.trim_start_matches('[').len();
                    let text = inner;
                    let span = Span::new(
                        spec.params_span.start + offset,
                        spec.params_span.start + offset + inner.len(),
                    );
                    let expr = parse_formula(text, vars).map_err(|e| {
                        let at = Span::new(span.start + e.range.start, span.start + e.range.end);
                        self.err(at, format!("term '{}': {}", spec.name, e.message))
                            .with_hint_opt(e.hint)
                    })?;
                    OutputSet::Formula(
                        Formula::new(expr)
                            .map_err(|e| self.err(span, format!("term '{}': {e}", spec.name)))?,
                    )
                }
                "constant" if is_sugeno => {
                    let (params, span) = self.ini.array(&spec.line, spec.params_text)?;
                    let [value] = params[..] else {
                        return Err(self.err(
                            span,
                            format!("term '{}': constant takes one value", spec.name),
                        ));
                    };
                    OutputSet::Constant(Interval::point(value))
                }
                "linear" => {
                    let (params, span) = self.ini.array(&spec.line, spec.params_text)?;
                    if params.len() != n_inputs + 1 {
                        return Err(self.err(
                            span,
                            format!(
                                "term '{}': linear takes {} coefficients (one per input) and a constant, found {} numbers",
                                spec.name,
                                n_inputs,
                                params.len()
                            ),
                        ));
                    }
                    OutputSet::Linear(Linear {
                        coefficients: params[..n_inputs].to_vec(),
                        constant: params[n_inputs],
                    })
                }
                _ => {
                    let mf = self.type1_mf(spec)?;
                    if type2 {
                        OutputSet::Set(self.type2_lower(spec, mf)?)
                    } else {
                        if !spec.tail.is_empty() {
                            return Err(self.err(
                                spec.line.span_of(spec.tail),
                                "unexpected text after the parameters",
                            ));
                        }
                        OutputSet::Set(IntervalMf::from_type1(mf))
                    }
                }
            };
            output = output.with_term(term_name, set);
        }
        Ok(output)
    }

    /// The names of a variable's terms, with later duplicates renamed `NAME_2`, `NAME_3`,
    /// ... (each with a warning).
    fn unique_names(&self, kind: &str, variable: &str, specs: &[MfSpec<'_>]) -> Vec<String> {
        let names: Vec<&str> = specs.iter().map(|spec| spec.name).collect();
        unique_names(&names, |idx, name, first| {
            self.warnings.borrow_mut().push(
                self.err(
                    specs[idx].name_span,
                    format!(
                        "{kind} '{variable}': duplicate term name '{}' renamed '{name}' (rules refer to terms by index)",
                        specs[idx].name
                    ),
                )
                .with_label(specs[first].name_span, "the first term of that name"),
            );
        })
    }
}
