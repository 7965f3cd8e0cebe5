//! `fuzzy codegen SYSTEM --lang c|rust -o DIR`: a system as C or Rust source
//! (`fuzzy_dsl::codegen`), and `--check`: the generated code compiled, run on seeded
//! points and compared with `Plan::eval`.
//!
//! The comparison machinery ([`verify`]) is public so that the integration test
//! (`tests/codegen.rs`) runs the very same comparison over the corpora.

use std::path::PathBuf;

use fuzzy_core::TypeReducer;
use fuzzy_dsl::codegen::{self, Float, Lang, Options};

use super::{load, CliError, Io, Outcome};

/// Arguments of `fuzzy codegen`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The system to generate (.fz, .fis, .t2fis, .fll, .json).
    #[arg(value_name = "SYSTEM")]
    pub input: PathBuf,
    /// The target language: c (NAME.h, NAME.c) or rust (NAME.rs).
    #[arg(long, value_name = "LANG", value_parser = parse_lang)]
    pub lang: Lang,
    /// The float type of the generated code.
    #[arg(long = "float", value_name = "f64|f32", default_value = "f64", value_parser = parse_float)]
    pub float: Float,
    /// The identifier of the function and the files (default: the system's name made
    /// into an identifier).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// A type reducer for every IT2 output in place of the system's own.
    #[arg(long, value_name = "R", value_parser = super::options::parse_reducer)]
    pub reducer: Option<TypeReducer>,
    /// The directory to write the files into (created if missing).
    #[arg(long, short, value_name = "DIR", required_unless_present = "check")]
    pub output: Option<PathBuf>,
    /// Compile the generated code (C: `cc`, Rust: `rustc`), evaluate seeded points and
    /// print the largest difference from the engine instead of writing files.
    #[arg(long)]
    pub check: bool,
    /// Points evaluated by `--check`.
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub points: usize,
    /// Override a `let` constant of a .fz input.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = super::options::parse_assignment)]
    pub overrides: Vec<(String, f64)>,
}

/// What `fuzzy codegen` does.
#[derive(Clone, Debug)]
pub struct Config {
    /// The file read.
    pub input: PathBuf,
    /// Language, float type, name and reducer.
    pub lang: Lang,
    /// The float type.
    pub float: Float,
    /// The identifier, if given.
    pub name: Option<String>,
    /// The reducer override.
    pub reducer: Option<TypeReducer>,
    /// Where the files go (`None` with `--check`).
    pub output: Option<PathBuf>,
    /// Compare instead of writing.
    pub check: bool,
    /// Points for `--check`.
    pub points: usize,
    /// `let` overrides.
    pub overrides: Vec<(String, f64)>,
}

/// Most points `--check` evaluates (the points and outputs are held in memory).
pub const MAX_CHECK_POINTS: usize = 10_000_000;

fn parse_lang(text: &str) -> Result<Lang, String> {
    match text {
        "c" | "C" => Ok(Lang::C),
        "rust" | "rs" => Ok(Lang::Rust),
        _ => Err(format!("unknown language '{text}', expected c or rust")),
    }
}

fn parse_float(text: &str) -> Result<Float, String> {
    match text {
        "f64" | "double" => Ok(Float::F64),
        "f32" | "float" => Ok(Float::F32),
        _ => Err(format!("unknown float type '{text}', expected f64 or f32")),
    }
}

impl Args {
    /// The configuration.
    ///
    /// # Errors
    /// A usage error for a repeated `--set` name or a point count out of bounds.
    pub fn into_config(self) -> Result<Config, CliError> {
        super::options::check_repeats("--set", &self.overrides)?;
        if self.check && !(1..=MAX_CHECK_POINTS).contains(&self.points) {
            return Err(CliError::Usage(format!(
                "--points {}: expected 1 to {MAX_CHECK_POINTS}",
                self.points
            )));
        }
        Ok(Config {
            input: self.input,
            lang: self.lang,
            float: self.float,
            name: self.name,
            reducer: self.reducer,
            output: self.output,
            check: self.check,
            points: self.points,
            overrides: self.overrides,
        })
    }
}

/// Runs `fuzzy codegen`.
///
/// # Errors
/// An input that does not load, a system the generator does not support (naming the
/// feature), files that cannot be written; with `--check`, a compiler that fails.
pub fn run(config: &Config, io: &mut Io<'_>) -> Result<Outcome, CliError> {
    let loaded = load::load(&config.input, &config.overrides)?;
    loaded.write_warnings(io.stderr)?;
    let options = Options {
        lang: config.lang,
        float: config.float,
        name: config.name.clone(),
        reducer: config.reducer,
        source: loaded.file_name(),
    };
    let generated = codegen::generate(&loaded.system, &options).map_err(|e| match e {
        codegen::CodegenError::BadName(_) => CliError::Usage(e.to_string()),
        _ => CliError::failed(e),
    })?;
    if config.check {
        let report = verify::check(
            &loaded.system,
            config.reducer,
            &generated,
            &options,
            config.points,
            1,
        )
        .map_err(CliError::failed)?;
        writeln!(io.stdout, "{}", report.summary(config.float))?;
        return Ok(if report.within_bound(config.float) {
            Outcome::Success
        } else {
            Outcome::Failure
        });
    }
    let dir = config
        .output
        .as_ref()
        .expect("clap requires -o unless --check");
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::Io(format!(
            "{}: {}",
            dir.display(),
            fuzzy_dsl::files::os_message(&e)
        ))
    })?;
    let paths: Vec<PathBuf> = generated
        .files
        .iter()
        .map(|(name, _)| dir.join(name))
        .collect();
    let files: Vec<(&std::path::Path, &[u8])> = paths
        .iter()
        .zip(&generated.files)
        .map(|(path, (_, text))| (path.as_path(), text.as_bytes()))
        .collect();
    fuzzy_dsl::files::write_all(&files).map_err(|e| CliError::Io(e.to_string()))?;
    for path in &paths {
        writeln!(io.stderr, "wrote {}", path.display())?;
    }
    Ok(Outcome::Success)
}

/// Compiling generated code, running it on seeded points and comparing with
/// `Plan::eval`.
pub mod verify {
    use std::fmt::Write as _;
    use std::path::{Path, PathBuf};
    use std::process::Command;

    use fuzzy_core::{Scratch, System, TypeReducer};
    use fuzzy_dsl::codegen::{
        Float, Generated, Lang, Options, F32_BOUND, F32_DECISIONS, F64_BOUND,
    };

    /// The largest difference found, and where.
    #[derive(Clone, Debug, Default)]
    pub struct Report {
        /// Points compared.
        pub n_points: usize,
        /// The largest difference: relative to the larger magnitude (f64) or to the larger
        /// of the output's range and the magnitudes (f32); infinite where one side is NaN
        /// and the other not.
        pub max_diff: f64,
        /// The point, output, engine value and generated value of the largest difference.
        pub worst: Option<(Vec<f64>, usize, f64, f64)>,
        /// Output values beyond the stated bound.
        pub n_over: usize,
        /// The largest difference within the bound (for f32, the rounding of the
        /// arithmetic, not of decisions).
        pub max_within: f64,
        /// Output values where one side is NaN and the other is not.
        pub n_nan_mismatch: usize,
        /// Output values compared that are bit for bit the engine's.
        pub n_identical: usize,
        /// Output values compared.
        pub n_values: usize,
    }

    impl Report {
        /// True when every value is within the stated bound (f64), or all but the values
        /// where a decision turns on single-precision rounding (f32: at most
        /// [`F32_DECISIONS`] of them).
        #[must_use]
        pub fn within_bound(&self, float: Float) -> bool {
            match float {
                Float::F64 => self.n_over == 0,
                Float::F32 => self.n_over as f64 <= F32_DECISIONS * self.n_values as f64,
            }
        }

        /// One line for people.
        #[must_use]
        pub fn summary(&self, float: Float) -> String {
            let (what, bound) = match float {
                Float::F64 => ("relative", F64_BOUND),
                Float::F32 => ("of max(range, |y|)", F32_BOUND),
            };
            let mut text = format!(
                "{} points, {} of {} values bit for bit; largest difference {:e} {what} \
                 (bound {bound:e}); {} over the bound, {} NaN mismatches",
                self.n_points,
                self.n_identical,
                self.n_values,
                self.max_diff,
                self.n_over,
                self.n_nan_mismatch
            );
            if let Some((x, k, want, got)) = &self.worst {
                let _ = write!(
                    text,
                    "; at {x:?} output {k}: engine {want:e}, generated {got:e}"
                );
            }
            text
        }
    }

    /// `n` seeded points over the inputs' ranges: mostly inside, with the range ends,
    /// points on a coarse grid (where terms meet), points outside the range (no-fire
    /// regions), points far outside and NaN.
    ///
    /// Far outside is a million ranges away for f64 code and one for f32 code, whose
    /// membership tails underflow long before (a grade of 1e-50 is a rule firing in f64
    /// and none in f32).
    #[must_use]
    pub fn points(system: &System, n: usize, seed: u64, float: Float) -> Vec<Vec<f64>> {
        let far = match float {
            Float::F64 => 1e6,
            Float::F32 => 1.0,
        };
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut next = move || {
            // xorshift64*
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            state.wrapping_mul(0x2545_F491_4F6C_DD1D)
        };
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let inputs = system.inputs();
        (0..n)
            .map(|_| {
                inputs
                    .iter()
                    .map(|input| {
                        let (min, max) = input.range();
                        let span = max - min;
                        let r = unit();
                        let u = unit();
                        if r < 0.70 {
                            min + span * u
                        } else if r < 0.76 {
                            if u < 0.5 {
                                min
                            } else {
                                max
                            }
                        } else if r < 0.86 {
                            min + span * (u * 16.0).floor() / 16.0
                        } else if r < 0.96 {
                            if u < 0.5 {
                                min - span * unit()
                            } else {
                                max + span * unit()
                            }
                        } else if r < 0.98 {
                            // Far outside, finite: `Plan::eval` at +inf panics in the table
                            // kernels of some IT2 plans (an engine bug, reported).
                            if u < 0.5 {
                                min - span * far
                            } else {
                                max + span * far
                            }
                        } else {
                            f64::NAN
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// `Plan::eval` at every point (inputs rounded to f32 first for f32 code), row by row.
    ///
    /// # Errors
    /// The engine's compile error.
    pub fn engine(
        system: &System,
        reducer: Option<TypeReducer>,
        points: &[Vec<f64>],
        float: Float,
    ) -> Result<Vec<f64>, String> {
        let mut plan = system.compile().map_err(|e| e.to_string())?;
        if let Some(r) = reducer {
            plan.set_reducer(r);
        }
        let mut scratch = Scratch::new(&plan);
        let mut out = vec![0.0; plan.n_outputs()];
        let mut all = Vec::with_capacity(points.len() * out.len());
        for x in points {
            let x: Vec<f64> = match float {
                Float::F64 => x.clone(),
                Float::F32 => x.iter().map(|&v| f64::from(v as f32)).collect(),
            };
            plan.eval(&x, &mut scratch, &mut out);
            all.extend_from_slice(&out);
        }
        Ok(all)
    }

    /// Compares the generated outputs with the engine's.
    #[must_use]
    pub fn compare(
        system: &System,
        points: &[Vec<f64>],
        expected: &[f64],
        got: &[f64],
        float: Float,
    ) -> Report {
        let n_out = system.outputs().len();
        let mut report = Report {
            n_points: points.len(),
            ..Report::default()
        };
        for (p, x) in points.iter().enumerate() {
            for k in 0..n_out {
                let (want, have) = (expected[p * n_out + k], got[p * n_out + k]);
                report.n_values += 1;
                if want.to_bits() == have.to_bits() || (want.is_nan() && have.is_nan()) {
                    report.n_identical += 1;
                    continue;
                }
                let diff = if want.is_nan() != have.is_nan() {
                    report.n_nan_mismatch += 1;
                    f64::INFINITY
                } else if want == have {
                    0.0
                } else if !(want - have).is_finite() {
                    f64::INFINITY
                } else {
                    match float {
                        Float::F64 => (want - have).abs() / want.abs().max(have.abs()),
                        Float::F32 => {
                            // Relative to the range, or to the value where a linear
                            // consequent takes it far beyond.
                            let (min, max) = system.outputs()[k].range();
                            (want - have).abs() / (max - min).max(want.abs()).max(have.abs())
                        }
                    }
                };
                let bound = match float {
                    Float::F64 => F64_BOUND,
                    Float::F32 => F32_BOUND,
                };
                // NaN differences count as over the bound.
                if diff.is_nan() || diff > bound {
                    report.n_over += 1;
                } else if diff > report.max_within {
                    report.max_within = diff;
                }
                if diff > report.max_diff || (diff.is_nan() && !report.max_diff.is_nan()) {
                    report.max_diff = diff;
                    report.worst = Some((x.clone(), k, want, have));
                }
            }
        }
        report
    }

    /// A fresh directory under the system's temporary directory.
    ///
    /// # Errors
    /// When it cannot be created.
    pub fn scratch_dir(tag: &str) -> Result<PathBuf, String> {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "fuzzy-codegen-{tag}-{}-{}-{nanos}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        Ok(dir)
    }

    fn run_tool(command: &mut Command, what: &str) -> Result<(), String> {
        let output = command
            .output()
            .map_err(|e| format!("cannot run {what}: {e}"))?;
        if !output.status.success() {
            let stderr = String::from_utf8_lossy(&output.stderr);
            let head: String = stderr.lines().take(30).collect::<Vec<_>>().join("\n");
            return Err(format!("{what} failed:\n{head}"));
        }
        Ok(())
    }

    /// One system of a harness: its generated code and its numbers of inputs and outputs.
    pub struct Unit<'a> {
        /// The generated files.
        pub generated: &'a Generated,
        /// Inputs.
        pub n_inputs: usize,
        /// Outputs.
        pub n_outputs: usize,
    }

    /// Writes and compiles one program running every unit: `PROGRAM INDEX IN OUT` reads
    /// little-endian f64 rows of unit INDEX's inputs from IN and writes its outputs as f64
    /// to OUT, evaluated point by point through `eval` (one state for the whole stream, for
    /// stateful code); the same points through `eval_batch` over columns must give the same
    /// bits, else the program fails. C through `cc -std=c99 -O2`, Rust through `rustc -O` with a `libm` crate of
    /// std's functions (the engine's, so that f64 compares bit for bit).
    ///
    /// # Errors
    /// A compiler that is missing or fails.
    pub fn build(
        dir: &Path,
        lang: Lang,
        float: Float,
        units: &[Unit<'_>],
    ) -> Result<PathBuf, String> {
        let write = |name: &str, text: &str| -> Result<PathBuf, String> {
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(path)
        };
        for unit in units {
            for (name, text) in &unit.generated.files {
                write(name, text)?;
            }
        }
        let program = dir.join("harness");
        match lang {
            Lang::C => {
                let t = if float == Float::F64 {
                    "double"
                } else {
                    "float"
                };
                let mut main =
                    String::from("#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n");
                for unit in units {
                    let _ = writeln!(main, "#include \"{}.h\"", unit.generated.name);
                }
                // Each unit through `eval` point by point and through `eval_batch` over
                // columns, with a fresh state each (stateful systems).
                for (i, unit) in units.iter().enumerate() {
                    let name = &unit.generated.name;
                    if unit.generated.stateful {
                        let _ = write!(
                            main,
                            "static void u{i}_eval(const {t} *x, {t} *y) {{\n\
                             static {name}_state s; static int ready = 0;\n\
                             if (!ready) {{ {name}_state_init(&s); ready = 1; }}\n\
                             {name}_eval(&s, x, y);\n}}\n\
                             static void u{i}_batch(size_t n, const {t} *const *in, {t} *const *out) {{\n\
                             {name}_state s; {name}_state_init(&s);\n\
                             {name}_eval_batch(&s, n, in, out);\n}}\n"
                        );
                    } else {
                        let _ = write!(
                            main,
                            "static void u{i}_eval(const {t} *x, {t} *y) {{ {name}_eval(x, y); }}\n\
                             static void u{i}_batch(size_t n, const {t} *const *in, {t} *const *out) {{\n\
                             {name}_eval_batch(n, in, out);\n}}\n"
                        );
                    }
                }
                let _ = write!(
                    main,
                    "typedef void (*eval_fn)(const {t} *, {t} *);\n\
                     typedef void (*batch_fn)(size_t, const {t} *const *, {t} *const *);\n\
                     struct unit {{ eval_fn eval; batch_fn batch; size_t n_in, n_out; }};\n\
                     static const struct unit units[] = {{\n"
                );
                for (i, unit) in units.iter().enumerate() {
                    let _ = writeln!(
                        main,
                        "    {{ u{i}_eval, u{i}_batch, {}, {} }},",
                        unit.n_inputs, unit.n_outputs
                    );
                }
                let _ = write!(
                    main,
                    "}};\n\
                     int main(int argc, char **argv) {{\n\
                     if (argc != 4) return 2;\n\
                     const struct unit *u = &units[atoi(argv[1])];\n\
                     FILE *in = fopen(argv[2], \"rb\"), *out = fopen(argv[3], \"wb\");\n\
                     if (!in || !out) return 3;\n\
                     size_t cap = 1024, n = 0;\n\
                     {t} *xs = malloc(cap * u->n_in * sizeof({t})), *ys = malloc(cap * u->n_out * sizeof({t}));\n\
                     double row[64]; {t} x[64], y[64]; double z[64];\n\
                     while (fread(row, sizeof(double), u->n_in, in) == u->n_in) {{\n\
                     if (n == cap) {{ cap *= 2; xs = realloc(xs, cap * u->n_in * sizeof({t})); ys = realloc(ys, cap * u->n_out * sizeof({t})); }}\n\
                     for (size_t i = 0; i < u->n_in; i++) x[i] = ({t})row[i];\n\
                     u->eval(x, y);\n\
                     for (size_t k = 0; k < u->n_out; k++) z[k] = (double)y[k];\n\
                     fwrite(z, sizeof(double), u->n_out, out);\n\
                     memcpy(xs + n * u->n_in, x, u->n_in * sizeof({t}));\n\
                     memcpy(ys + n * u->n_out, y, u->n_out * sizeof({t}));\n\
                     n++;\n\
                     }}\n\
                     fclose(in); fclose(out);\n\
                     {t} *cin[64], *cout[64];\n\
                     for (size_t i = 0; i < u->n_in; i++) {{\n\
                     cin[i] = malloc((n + 1) * sizeof({t}));\n\
                     for (size_t j = 0; j < n; j++) cin[i][j] = xs[j * u->n_in + i];\n\
                     }}\n\
                     for (size_t k = 0; k < u->n_out; k++) cout[k] = malloc((n + 1) * sizeof({t}));\n\
                     u->batch(n, (const {t} *const *)cin, cout);\n\
                     for (size_t j = 0; j < n; j++)\n\
                     for (size_t k = 0; k < u->n_out; k++)\n\
                     if (memcmp(&cout[k][j], &ys[j * u->n_out + k], sizeof({t})) != 0) {{\n\
                     fprintf(stderr, \"eval_batch differs from eval at point %zu output %zu\\n\", j, k);\n\
                     return 4;\n\
                     }}\n\
                     return 0;\n}}\n"
                );
                let main_path = write("harness_main.c", &main)?;
                let mut cc = Command::new("cc");
                cc.args([
                    "-std=c99",
                    "-O2",
                    "-ffp-contract=off",
                    "-Wall",
                    "-Werror",
                    "-o",
                ])
                .arg(&program)
                .arg(&main_path);
                for unit in units {
                    cc.arg(dir.join(format!("{}.c", unit.generated.name)));
                }
                cc.arg("-lm");
                run_tool(&mut cc, "cc")?;
            }
            Lang::Rust => {
                let t = if float == Float::F64 { "f64" } else { "f32" };
                // The engine's elementary functions (std's, the platform libm) under the
                // names of the libm crate.
                let mut shim = String::from("#![allow(missing_docs)]\n");
                for (f, g) in [
                    ("exp", "exp"),
                    ("sqrt", "sqrt"),
                    ("sin", "sin"),
                    ("cos", "cos"),
                    ("tan", "tan"),
                    ("asin", "asin"),
                    ("acos", "acos"),
                    ("atan", "atan"),
                    ("sinh", "sinh"),
                    ("cosh", "cosh"),
                    ("tanh", "tanh"),
                    ("log", "ln"),
                    ("log10", "log10"),
                    ("log2", "log2"),
                    ("log1p", "ln_1p"),
                    ("floor", "floor"),
                    ("ceil", "ceil"),
                    ("round", "round"),
                ] {
                    let _ = writeln!(shim, "#[inline] pub fn {f}(x: f64) -> f64 {{ x.{g}() }}");
                    let _ = writeln!(shim, "#[inline] pub fn {f}f(x: f32) -> f32 {{ x.{g}() }}");
                }
                for (f, g) in [
                    ("pow", "x.powf(y)"),
                    ("atan2", "x.atan2(y)"),
                    ("hypot", "x.hypot(y)"),
                    ("copysign", "x.copysign(y)"),
                    ("fmod", "x % y"),
                ] {
                    let _ = writeln!(
                        shim,
                        "#[inline] pub fn {f}(x: f64, y: f64) -> f64 {{ {g} }}"
                    );
                    let _ = writeln!(
                        shim,
                        "#[inline] pub fn {f}f(x: f32, y: f32) -> f32 {{ {g} }}"
                    );
                }
                let shim_path = write("libm.rs", &shim)?;
                run_tool(
                    Command::new("rustc")
                        .args([
                            "--edition",
                            "2021",
                            "--crate-type",
                            "rlib",
                            "--crate-name",
                            "libm",
                            "-O",
                            "-o",
                        ])
                        .arg(dir.join("liblibm.rlib"))
                        .arg(&shim_path),
                    "rustc (libm shim)",
                )?;
                let mut main = String::new();
                for (i, unit) in units.iter().enumerate() {
                    let _ = writeln!(
                        main,
                        "#[path = \"{}.rs\"]\nmod unit{i};",
                        unit.generated.name
                    );
                }
                let _ = write!(
                    main,
                    "use std::io::{{Read, Write}};\n\
                     // One `run` for every unit (its code is compiled once): each unit's\n\
                     // `eval` and `eval_batch` behind slices.\n\
                     fn run(n_in: usize, n_out: usize,\n\
                     f: &mut dyn FnMut(&[{t}], &mut [{t}]),\n\
                     batch: &mut dyn FnMut(&[&[{t}]], &mut [&mut [{t}]]),\n\
                     input: &[u8], out: &mut Vec<u8>) {{\n\
                     let mut columns: Vec<Vec<{t}>> = vec![Vec::new(); n_in];\n\
                     let mut ys: Vec<{t}> = Vec::new();\n\
                     let (mut x, mut y) = (vec![0.0 as {t}; n_in], vec![0.0 as {t}; n_out]);\n\
                     for row in input.chunks_exact(8 * n_in) {{\n\
                     for i in 0..n_in {{ x[i] = f64::from_le_bytes(row[8 * i..8 * i + 8].try_into().unwrap()) as {t}; columns[i].push(x[i]); }}\n\
                     f(&x, &mut y);\n\
                     for &v in &y {{ out.extend_from_slice(&(v as f64).to_le_bytes()); }}\n\
                     ys.extend_from_slice(&y);\n\
                     }}\n\
                     let n = ys.len() / n_out;\n\
                     let mut results: Vec<Vec<{t}>> = vec![vec![0.0 as {t}; n]; n_out];\n\
                     {{\n\
                     let ins: Vec<&[{t}]> = columns.iter().map(|c| c.as_slice()).collect();\n\
                     let mut outs: Vec<&mut [{t}]> = results.iter_mut().map(|r| r.as_mut_slice()).collect();\n\
                     batch(&ins, &mut outs);\n\
                     }}\n\
                     for j in 0..n {{ for k in 0..n_out {{ if results[k][j].to_bits() != ys[j * n_out + k].to_bits() {{\n\
                     eprintln!(\"eval_batch differs from eval at point {{j}} output {{k}}\");\n\
                     std::process::exit(4);\n\
                     }} }} }}\n\
                     }}\n\
                     fn main() {{\n\
                     let args: Vec<String> = std::env::args().collect();\n\
                     let mut input = Vec::new();\n\
                     std::fs::File::open(&args[2]).unwrap().read_to_end(&mut input).unwrap();\n\
                     let mut out = Vec::new();\n\
                     match args[1].parse::<usize>().unwrap() {{\n"
                );
                for (i, unit) in units.iter().enumerate() {
                    if unit.generated.stateful {
                        let _ = writeln!(
                            main,
                            "{i} => {{ let (mut s, mut b) = (unit{i}::State::new(), unit{i}::State::new()); \
                             run(unit{i}::INPUTS, unit{i}::OUTPUTS, \
                             &mut |x, y| y.copy_from_slice(&unit{i}::eval(&mut s, x.try_into().unwrap())), \
                             &mut |x, y| unit{i}::eval_batch(&mut b, x.try_into().unwrap(), y.try_into().unwrap()), \
                             &input, &mut out) }}"
                        );
                    } else {
                        let _ = writeln!(
                            main,
                            "{i} => run(unit{i}::INPUTS, unit{i}::OUTPUTS, \
                             &mut |x, y| y.copy_from_slice(&unit{i}::eval(x.try_into().unwrap())), \
                             &mut |x, y| unit{i}::eval_batch(x.try_into().unwrap(), y.try_into().unwrap()), \
                             &input, &mut out),"
                        );
                    }
                }
                let _ = write!(
                    main,
                    "_ => std::process::exit(2),\n}}\n\
                     std::fs::File::create(&args[3]).unwrap().write_all(&out).unwrap();\n}}\n"
                );
                let main_path = write("harness_main.rs", &main)?;
                run_tool(
                    Command::new("rustc")
                        .args([
                            "--edition",
                            "2021",
                            "-C",
                            "opt-level=1",
                            "-D",
                            "warnings",
                            "--extern",
                        ])
                        .arg(format!("libm={}", dir.join("liblibm.rlib").display()))
                        .arg("-L")
                        .arg(dir)
                        .arg("-o")
                        .arg(&program)
                        .arg(&main_path),
                    "rustc",
                )?;
            }
        }
        Ok(program)
    }

    /// Runs unit `index` of a harness on `points`.
    ///
    /// # Errors
    /// When the program fails or its output is short.
    pub fn run(
        program: &Path,
        dir: &Path,
        index: usize,
        points: &[Vec<f64>],
        n_outputs: usize,
    ) -> Result<Vec<f64>, String> {
        let input = dir.join(format!("in{index}.bin"));
        let output = dir.join(format!("out{index}.bin"));
        let bytes: Vec<u8> = points
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        std::fs::write(&input, bytes).map_err(|e| format!("{}: {e}", input.display()))?;
        run_tool(
            Command::new(program)
                .arg(index.to_string())
                .arg(&input)
                .arg(&output),
            "the compiled harness",
        )?;
        let bytes = std::fs::read(&output).map_err(|e| format!("{}: {e}", output.display()))?;
        let values: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
            .collect();
        if values.len() != points.len() * n_outputs {
            return Err(format!(
                "the harness wrote {} values, expected {}",
                values.len(),
                points.len() * n_outputs
            ));
        }
        Ok(values)
    }

    /// Generated code of one system checked against the engine on `n` seeded points.
    ///
    /// # Errors
    /// A compiler or the compiled program failing.
    pub fn check(
        system: &System,
        reducer: Option<TypeReducer>,
        generated: &Generated,
        options: &Options,
        n: usize,
        seed: u64,
    ) -> Result<Report, String> {
        let dir = scratch_dir("check")?;
        let result = (|| {
            let unit = Unit {
                generated,
                n_inputs: system.inputs().len(),
                n_outputs: system.outputs().len(),
            };
            let program = build(&dir, options.lang, options.float, &[unit])?;
            let points = points(system, n, seed, options.float);
            let expected = engine(system, reducer, &points, options.float)?;
            let got = run(&program, &dir, 0, &points, system.outputs().len())?;
            Ok(compare(system, &points, &expected, &got, options.float))
        })();
        let _ = std::fs::remove_dir_all(&dir);
        result
    }
}
