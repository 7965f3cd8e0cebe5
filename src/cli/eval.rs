//! `fuzzy eval SYSTEM`: evaluate a system on CSV points, write the outputs as CSV.
//!
//! The input has a header naming every input variable (in any order) and one row per
//! point; the output has a header of output names, with `NAME_lower` and `NAME_upper`
//! after each interval type-2 output whose reducer gives an interval when `--interval` is
//! given, and one row per input row. Numbers are written in shortest round-trip form, NaN
//! as `nan`. The first bad row stops the command with an error naming its row and column:
//! nothing is skipped.

use std::path::PathBuf;

use fuzzy_core::defuzz::MAX_RESOLUTION;
use fuzzy_core::{
    EvalError, Integration, OutputId, Plan, Reduced, Scratch, System, SystemType, TypeReducer,
};

use super::load::{self, Loaded};
use super::numbers::{self, round_trip};
use super::{CliError, Io, Outcome};

/// Arguments of `fuzzy eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The system (.fz, .fis, .t2fis, .fll, .json).
    #[arg(value_name = "SYSTEM")]
    pub system: PathBuf,
    /// CSV points to evaluate; `-` or nothing reads standard input.
    #[arg(long, short, value_name = "CSV")]
    pub input: Option<PathBuf>,
    /// Type reducer of every IT2 output: exact, km, ekm, wekm, iasc, eiasc, eods, direct,
    /// wm, nt, bmm, bmm(BETA), bmm(M, N).
    #[arg(long, value_name = "R", value_parser = super::options::parse_reducer)]
    pub reducer: Option<TypeReducer>,
    /// Override a `let` constant of a .fz system.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = super::options::parse_assignment)]
    pub overrides: Vec<(String, f64)>,
    /// Sample points of every Mamdani output's range (its integration resolution).
    #[arg(long, value_name = "N")]
    pub resolution: Option<usize>,
    /// Also write NAME_lower and NAME_upper, the type-reduced interval of each IT2 output.
    #[arg(long)]
    pub interval: bool,
}

/// Where the points come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// Standard input.
    Stdin,
    /// A file.
    File(PathBuf),
}

/// Settings that change a system before it is compiled (shared by `eval`, `explain` and
/// `bench`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tuning {
    /// `let` overrides for .fz systems.
    pub overrides: Vec<(String, f64)>,
    /// Reducer for every output.
    pub reducer: Option<TypeReducer>,
    /// Mamdani output resolution.
    pub resolution: Option<usize>,
}

/// What `fuzzy eval` does.
#[derive(Clone, Debug)]
pub struct Config {
    /// The system file.
    pub system: PathBuf,
    /// The points.
    pub source: Source,
    /// Changes to the system.
    pub tuning: Tuning,
    /// Write the type-reduced intervals too.
    pub interval: bool,
}

impl Args {
    /// The configuration.
    ///
    /// # Errors
    /// A usage error for a resolution outside `[2, MAX_RESOLUTION]`.
    pub fn into_config(self) -> Result<Config, CliError> {
        check_resolution(self.resolution)?;
        let source = match self.input {
            Some(path) if path.as_os_str() != "-" => Source::File(path),
            _ => Source::Stdin,
        };
        Ok(Config {
            system: self.system,
            source,
            tuning: Tuning {
                overrides: self.overrides,
                reducer: self.reducer,
                resolution: self.resolution,
            },
            interval: self.interval,
        })
    }
}

/// Checks a `--resolution` value.
///
/// # Errors
/// A usage error naming the allowed range.
pub fn check_resolution(resolution: Option<usize>) -> Result<(), CliError> {
    match resolution {
        Some(n) if !(2..=MAX_RESOLUTION).contains(&n) => Err(CliError::Usage(format!(
            "--resolution {n}: expected a number of points in [2, {MAX_RESOLUTION}]"
        ))),
        _ => Ok(()),
    }
}

/// Loads a system and applies `tuning` to it (before compiling).
///
/// # Errors
/// Whatever [`load::load`] reports.
pub fn load_tuned(path: &std::path::Path, tuning: &Tuning) -> Result<Loaded, CliError> {
    let mut loaded = load::load(path, &tuning.overrides)?;
    tune(&mut loaded.system, tuning);
    Ok(loaded)
}

/// Applies the reducer and resolution of `tuning` to every output.
pub fn tune(system: &mut System, tuning: &Tuning) {
    if let Some(reducer) = tuning.reducer {
        system.set_reducer(reducer);
    }
    if let Some(resolution) = tuning.resolution {
        for output_idx in 0..system.outputs().len() {
            if let Some(output) = system.output_mut(OutputId(output_idx)) {
                output.integration = match output.integration {
                    Integration::Sampled { points, .. } => {
                        Integration::Sampled { resolution, points }
                    }
                    Integration::Exact { .. } => Integration::Exact {
                        fallback: resolution,
                    },
                };
            }
        }
    }
}

/// Compiles a loaded system, naming the file in the error.
///
/// # Errors
/// [`CliError::Failed`] with the build error.
pub fn compile(loaded: &Loaded) -> Result<Plan, CliError> {
    loaded
        .system
        .compile()
        .map_err(|e| CliError::Failed(format!("{}: {e}", loaded.file_name())))
}

/// Whether output `output_idx` has a type-reduced interval to show.
#[must_use]
pub fn gives_interval(system: &System, output_idx: usize) -> bool {
    system.kind() == SystemType::Interval2 && system.outputs()[output_idx].reducer.gives_interval()
}

/// Runs `fuzzy eval`.
///
/// # Errors
/// A system that does not load or compile, an input that is not CSV or has a bad header,
/// the first bad row, or a failed write.
pub fn run(config: &Config, io: &mut Io<'_>) -> Result<Outcome, CliError> {
    let loaded = load_tuned(&config.system, &config.tuning)?;
    loaded.write_warnings(io.stderr)?;
    let plan = compile(&loaded)?;
    let system = &loaded.system;
    if config.interval && !(0..system.outputs().len()).any(|o| gives_interval(system, o)) {
        let why = if system.kind() == SystemType::Type1 {
            "it is type-1"
        } else {
            "its reducers give points"
        };
        writeln!(
            io.stderr,
            "note: --interval adds no columns: no output of '{}' has a type-reduced interval ({why})",
            system.name()
        )?;
    }
    match &config.source {
        Source::Stdin => evaluate(
            system,
            &plan,
            config.interval,
            &mut *io.stdin,
            "standard input",
            &mut *io.stdout,
        ),
        Source::File(path) => {
            let file = std::fs::File::open(path).map_err(|e| {
                CliError::Io(format!(
                    "cannot read '{}': {}",
                    path.display(),
                    super::error::lower_first(&e.to_string())
                ))
            })?;
            evaluate(
                system,
                &plan,
                config.interval,
                std::io::BufReader::new(file),
                &path.display().to_string(),
                &mut *io.stdout,
            )
        }
    }
}

fn evaluate(
    system: &System,
    plan: &Plan,
    interval: bool,
    input: impl std::io::Read,
    input_name: &str,
    stdout: &mut dyn std::io::Write,
) -> Result<Outcome, CliError> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(input);
    let header = reader
        .headers()
        .map_err(|e| csv_error(input_name, &e))?
        .clone();
    let columns = map_columns(system, &header, input_name)?;
    let intervals: Vec<bool> = (0..system.outputs().len())
        .map(|o| interval && gives_interval(system, o))
        .collect();

    let mut writer = csv::WriterBuilder::new().from_writer(stdout);
    let mut names = Vec::new();
    for (output, &with_interval) in system.outputs().iter().zip(&intervals) {
        names.push(output.name().to_owned());
        if with_interval {
            names.push(format!("{}_lower", output.name()));
            names.push(format!("{}_upper", output.name()));
        }
    }
    writer.write_record(&names).map_err(write_error)?;

    let mut scratch = Scratch::new(plan);
    let mut x = vec![f64::NAN; system.inputs().len()];
    let mut y = vec![f64::NAN; system.outputs().len()];
    let mut fields = Vec::with_capacity(names.len());
    let mut record = csv::StringRecord::new();
    let mut row = 0usize;
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(input_name, &e)),
        }
        row += 1;
        let line = record.position().map_or(row + 1, |p| p.line() as usize);
        let at = |column: &str| format!("{input_name}: row {row} (line {line}), column '{column}'");
        for (field, &input_idx) in record.iter().zip(&columns) {
            if let Some(input_idx) = input_idx {
                x[input_idx] = numbers::parse(field).map_err(|m| {
                    CliError::Failed(format!("{}: {m}", at(system.inputs()[input_idx].name())))
                })?;
            }
        }
        if let Err(error) = plan.try_eval(&x, &mut scratch, &mut y) {
            let message = match error {
                EvalError::NanInput { input } => format!("{}: NaN is refused by the system's NaN policy", at(system.inputs()[input].name())),
                EvalError::OutOfRange { input, value } => {
                    let variable = &system.inputs()[input];
                    let (min, max) = variable.range();
                    format!("{}: {value} is outside [{min}, {max}], the range of input '{}'", at(variable.name()), variable.name())
                }
                EvalError::NoRuleFired { output } => format!(
                    "{input_name}: row {row} (line {line}): no rule fired for output '{}', whose no-fire policy is error",
                    system.outputs()[output].name()
                ),
                other => format!("{input_name}: row {row} (line {line}): {other}"),
            };
            writer.flush().map_err(CliError::from)?;
            return Err(CliError::Failed(message));
        }
        fields.clear();
        for (output_idx, &with_interval) in intervals.iter().enumerate() {
            fields.push(round_trip(y[output_idx]));
            if with_interval {
                // A NaN input stops the evaluation before type reduction, leaving the
                // previous row's interval in the scratch.
                let nan = Reduced {
                    y: f64::NAN,
                    y_l: f64::NAN,
                    y_r: f64::NAN,
                    l: 0,
                    r: 0,
                };
                let reduced = if x.iter().any(|v| v.is_nan()) {
                    nan
                } else {
                    scratch.reduced(output_idx)
                };
                fields.push(round_trip(reduced.y_l));
                fields.push(round_trip(reduced.y_r));
            }
        }
        writer.write_record(&fields).map_err(write_error)?;
    }
    writer.flush().map_err(CliError::from)?;
    Ok(Outcome::Success)
}

/// For each CSV column, the input it feeds. Every input needs exactly one column; a
/// column that is no input is an error (a misspelt name would otherwise leave an input
/// unset).
fn map_columns(
    system: &System,
    header: &csv::StringRecord,
    input_name: &str,
) -> Result<Vec<Option<usize>>, CliError> {
    let input_names: Vec<&str> = system.inputs().iter().map(|i| i.name()).collect();
    if header.is_empty() || header.iter().all(str::is_empty) {
        return Err(CliError::Failed(format!(
            "{input_name}: no header: expected a first line naming the inputs {}",
            input_names.join(", ")
        )));
    }
    let mut columns = Vec::with_capacity(header.len());
    for (column_idx, name) in header.iter().enumerate() {
        let Some(input_idx) = system.input_id(name).map(|id| id.0) else {
            let hint = fuzzy_dsl::diagnostics::did_you_mean(name, input_names.iter().copied())
                .map_or_else(String::new, |hint| format!(" ({hint})"));
            return Err(CliError::Failed(format!(
                "{input_name}: column {} '{name}' is not an input of '{}'{hint}; its inputs are {}",
                column_idx + 1,
                system.name(),
                input_names.join(", ")
            )));
        };
        if columns.contains(&Some(input_idx)) {
            return Err(CliError::Failed(format!(
                "{input_name}: input '{name}' has two columns"
            )));
        }
        columns.push(Some(input_idx));
    }
    let missing: Vec<&str> = input_names
        .iter()
        .enumerate()
        .filter(|(idx, _)| !columns.contains(&Some(*idx)))
        .map(|(_, name)| *name)
        .collect();
    if !missing.is_empty() {
        return Err(CliError::Failed(format!(
            "{input_name}: no column for input{} {}",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", ")
        )));
    }
    Ok(columns)
}

fn csv_error(input_name: &str, error: &csv::Error) -> CliError {
    match error.kind() {
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => {
            let place = pos.as_ref().map_or_else(String::new, |p| {
                format!("row {} (line {}): ", p.record(), p.line())
            });
            CliError::Failed(format!(
                "{input_name}: {place}expected {expected_len} fields like the header, found {len}"
            ))
        }
        csv::ErrorKind::Io(e) => CliError::Io(format!(
            "{input_name}: {}",
            super::error::lower_first(&e.to_string())
        )),
        csv::ErrorKind::Utf8 { pos, .. } => {
            let place = pos.as_ref().map_or_else(String::new, |p| {
                format!("row {} (line {}): ", p.record(), p.line())
            });
            CliError::Failed(format!("{input_name}: {place}not valid UTF-8"))
        }
        _ => CliError::Failed(format!(
            "{input_name}: {}",
            super::error::lower_first(&error.to_string())
        )),
    }
}

fn write_error(error: csv::Error) -> CliError {
    match error.into_kind() {
        csv::ErrorKind::Io(e) => CliError::from(e),
        other => CliError::Io(format!("cannot write CSV: {other:?}")),
    }
}
