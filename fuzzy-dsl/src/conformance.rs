//! The conformance runner: evaluates every `NAME.fis` / `NAME.fll` that has a recorded
//! `NAME.fld` (FuzzyLite Dataset) next to it and compares the outputs.
//!
//! A `.fld` file has a header line naming the input then output variables and rows of
//! whitespace-separated numbers. Rows are evaluated in order with one [`Scratch`], so
//! `lock-previous` sees the row before. NaN equals NaN; NaN against a number is an
//! infinite error. `.fll` systems are evaluated with their stated resolution (as
//! fuzzylite integrates); `.fis` systems as MATLAB would (101 points with both ends), so
//! fuzzylite-recorded Mamdani outputs are expected to differ by the quadrature error.

// A `Diagnostic` is large, but errors are the cold path: boxing it would only complicate
// every caller.
#![allow(clippy::result_large_err)]

use std::fmt;
use std::path::{Path, PathBuf};

use fuzzy_core::{Plan, Scratch, System};

use crate::formats::Format;

/// Default tolerance on the absolute error.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// How [`run_with`] compares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Largest absolute error that passes.
    pub tolerance: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Where a file's largest error is.
#[derive(Clone, Debug, PartialEq)]
pub struct Worst {
    /// 1-based data row (the header is row 0).
    pub row: usize,
    /// The inputs of that row.
    pub inputs: Vec<f64>,
    /// The output variable.
    pub output: String,
    /// The recorded value.
    pub expected: f64,
    /// What the engine computed.
    pub got: f64,
}

/// The result of one system file.
#[derive(Clone, Debug, PartialEq)]
pub struct FileResult {
    /// The system file.
    pub path: PathBuf,
    /// `.fis` or `.fll`.
    pub format: Format,
    /// Data rows compared.
    pub rows: usize,
    /// Largest absolute error over all rows and outputs (0 when nothing was compared,
    /// infinite when a NaN met a number).
    pub max_error: f64,
    /// Where that error is.
    pub worst: Option<Worst>,
    /// Rows with an output outside the tolerance.
    pub failed_rows: usize,
    /// Why the file could not be evaluated (import or dataset error).
    pub error: Option<String>,
    /// `max_error <= tolerance` and no error.
    pub passed: bool,
}

/// The results of a directory.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// One per system file with a dataset, sorted by path.
    pub files: Vec<FileResult>,
    /// The tolerance used.
    pub tolerance: f64,
}

impl Report {
    /// Files that passed.
    #[must_use]
    pub fn passed(&self) -> usize {
        self.files.iter().filter(|f| f.passed).count()
    }

    /// Files that failed (including those that could not be evaluated).
    #[must_use]
    pub fn failed(&self) -> usize {
        self.files.len() - self.passed()
    }

    /// The result of the file whose path ends with `suffix` (e.g. `"mamdani/tipper.fll"`).
    #[must_use]
    pub fn file(&self, suffix: &str) -> Option<&FileResult> {
        self.files.iter().find(|f| f.path.ends_with(suffix))
    }
}

impl fmt::Display for FileResult {
    /// `pass  path  rows  max error`, with the worst row or the error for failures.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let status = if self.passed { "pass" } else { "FAIL" };
        write!(f, "{status} {}", self.path.display())?;
        if let Some(error) = &self.error {
            return write!(f, ": {error}");
        }
        write!(f, ": {} rows, max error {:.3e}", self.rows, self.max_error)?;
        if self.failed_rows > 0 {
            write!(f, ", {} rows off", self.failed_rows)?;
        }
        if let (false, Some(w)) = (self.passed, &self.worst) {
            write!(
                f,
                " at row {} (inputs {:?}) output '{}': expected {}, got {}",
                w.row, w.inputs, w.output, w.expected, w.got
            )?;
        }
        Ok(())
    }
}

impl fmt::Display for Report {
    /// One line per file, then `N passed, M failed`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for file in &self.files {
            writeln!(f, "{file}")?;
        }
        write!(f, "{} passed, {} failed", self.passed(), self.failed())
    }
}

/// Runs every system with a dataset under `dir` (recursively) at [`DEFAULT_TOLERANCE`].
#[must_use]
pub fn run(dir: &Path) -> Report {
    run_with(dir, &Config::default())
}

/// [`run`] with a configuration.
#[must_use]
pub fn run_with(dir: &Path, config: &Config) -> Report {
    let mut paths = Vec::new();
    collect(dir, &mut paths);
    paths.sort();
    let files = paths
        .into_iter()
        .filter_map(|path| {
            let format = Format::from_path(&path)?;
            if !matches!(format, Format::Fis | Format::Fll) {
                return None;
            }
            let dataset = path.with_extension("fld");
            dataset
                .is_file()
                .then(|| check_file(&path, format, &dataset, config))
        })
        .collect();
    Report {
        files,
        tolerance: config.tolerance,
    }
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// Evaluates one system file against its dataset.
#[must_use]
pub fn check_file(path: &Path, format: Format, dataset: &Path, config: &Config) -> FileResult {
    let mut result = FileResult {
        path: path.to_path_buf(),
        format,
        rows: 0,
        max_error: 0.0,
        worst: None,
        failed_rows: 0,
        error: None,
        passed: false,
    };
    let outcome = (|| -> Result<(), String> {
        let source = std::fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"))?;
        let file_name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        // One line per failing file: the diagnostic's `file:line:column: message` form.
        let system = format.read(&source, file_name, &[]).map_err(|e| {
            e.diagnostics()
                .first()
                .map_or_else(|| e.to_string(), ToString::to_string)
        })?;
        let data = std::fs::read_to_string(dataset)
            .map_err(|e| format!("cannot read the dataset: {e}"))?;
        compare(&system, &data, config.tolerance, &mut result)
    })();
    if let Err(error) = outcome {
        result.error = Some(error);
    }
    result.passed =
        result.error.is_none() && result.failed_rows == 0 && result.max_error <= config.tolerance;
    result
}

/// A dataset's rows, its columns matched to a system's variables by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    /// Data rows.
    pub rows: usize,
    /// The input values, row after row, in the system's input order (`rows` times the
    /// number of inputs).
    pub inputs: Vec<f64>,
    /// The recorded outputs, row after row, in the system's output order.
    pub outputs: Vec<f64>,
}

/// Reads a `.fld` dataset for `system`: a header line naming variables, then rows of
/// whitespace-separated numbers (blank lines and `#` comments skipped). Columns are found
/// by the names of the system's inputs and outputs, in any order; other columns are
/// ignored.
///
/// # Errors
/// An empty dataset, a variable without a column, a value that is not a number or a row
/// whose length differs from the header's, as a message naming the row.
pub fn read_dataset(system: &System, data: &str) -> Result<Dataset, String> {
    let mut lines = data
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .ok_or("the dataset is empty")?
        .split_whitespace()
        .collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("the dataset has no column '{name}'"))
    };
    let input_cols: Vec<usize> = system
        .inputs()
        .iter()
        .map(|input| column(input.name()))
        .collect::<Result<_, _>>()?;
    let output_cols: Vec<usize> = system
        .outputs()
        .iter()
        .map(|output| column(output.name()))
        .collect::<Result<_, _>>()?;
    let mut dataset = Dataset {
        rows: 0,
        inputs: Vec::new(),
        outputs: Vec::new(),
    };
    for (row_idx, line) in lines.enumerate() {
        let values: Vec<f64> = line
            .split_whitespace()
            .map(|w| {
                crate::formats::common::parse_number(w)
                    .ok_or_else(|| format!("row {}: '{w}' is not a number", row_idx + 1))
            })
            .collect::<Result<_, _>>()?;
        if values.len() != header.len() {
            return Err(format!(
                "row {}: {} values for {} columns",
                row_idx + 1,
                values.len(),
                header.len()
            ));
        }
        dataset
            .inputs
            .extend(input_cols.iter().map(|&col| values[col]));
        dataset
            .outputs
            .extend(output_cols.iter().map(|&col| values[col]));
        dataset.rows += 1;
    }
    Ok(dataset)
}

fn compare(
    system: &System,
    data: &str,
    tolerance: f64,
    result: &mut FileResult,
) -> Result<(), String> {
    let plan: Plan = system
        .compile()
        .map_err(|e| format!("cannot compile: {e}"))?;
    let dataset = read_dataset(system, data)?;
    let (n_inputs, n_outputs) = (system.inputs().len(), system.outputs().len());
    let mut scratch = Scratch::new(&plan);
    let mut outputs = vec![0.0; n_outputs];
    for row_idx in 0..dataset.rows {
        let inputs = &dataset.inputs[row_idx * n_inputs..(row_idx + 1) * n_inputs];
        let recorded = &dataset.outputs[row_idx * n_outputs..(row_idx + 1) * n_outputs];
        plan.eval(inputs, &mut scratch, &mut outputs);
        let mut row_failed = false;
        for (output_idx, (&expected, &got)) in recorded.iter().zip(&outputs).enumerate() {
            // Equal values agree, equal infinities included (their difference is NaN);
            // NaN agrees with NaN only, and any other pair differs by |expected - got|,
            // infinite when one of them is infinite.
            let error = if expected == got || (expected.is_nan() && got.is_nan()) {
                0.0
            } else if expected.is_nan() || got.is_nan() {
                f64::INFINITY
            } else {
                (expected - got).abs()
            };
            row_failed |= error > tolerance;
            if error > result.max_error {
                result.max_error = error;
                result.worst = Some(Worst {
                    row: row_idx + 1,
                    inputs: inputs.to_vec(),
                    output: system.outputs()[output_idx].name().to_owned(),
                    expected,
                    got,
                });
            }
        }
        result.rows += 1;
        result.failed_rows += usize::from(row_failed);
    }
    Ok(())
}
