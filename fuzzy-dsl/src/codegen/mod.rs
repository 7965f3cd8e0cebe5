//! Code generation: a [`System`] as a dependency-free C99 or `no_std` Rust function that
//! computes what [`fuzzy_core::Plan::eval`] computes, with the parameters as constants.
//!
//! One generator walks the system in the order `Plan::eval` evaluates it (inputs admitted,
//! terms graded, rules fired block by block, outputs inferred link by link, policies
//! applied) and writes every operation through an [`syntax::Emitter`]; `c.rs` and `rust.rs`
//! only spell the statements. Each operation is the engine's, in the engine's order, so
//! f64 code gives the engine's bits wherever the elementary functions (`exp`, `pow`, ...)
//! are the same library's. A feature the generator does not cover is an error naming it,
//! never code that computes something else.
//!
//! ```
//! use fuzzy_dsl::codegen::{generate, Float, Lang, Options};
//! let source = "input x in [0, 1] { lo = tri(-1, 0, 1) hi = tri(0, 1, 2) }
//! output y in [0, 1] { a = 0 b = 1 }
//! rules { if x is lo then y is a  if x is hi then y is b }";
//! let system = fuzzy_dsl::load_str(source, "demo.fz", &[]).expect("a valid system");
//! let code = generate(&system, &Options::new(Lang::C, Float::F64, "demo.fz"))?;
//! assert!(code.files[1].1.contains("_eval(const double in["));
//! # Ok::<(), fuzzy_dsl::codegen::CodegenError>(())
//! ```

mod c;
mod cos;
mod exact;
mod fire;
mod formula;
mod grade;
mod infer;
mod norm;
mod reduce;
mod rust;
mod syntax;
mod walk;
mod window;

use fuzzy_core::defuzz::SamplePoints;
use fuzzy_core::it2::Lower;
use fuzzy_core::rule::Activation;
use fuzzy_core::system::{NanInput, NoFire, OutOfRange, OutputMethod, OutputSet, SystemType};
use fuzzy_core::{
    Antecedent, Defuzzifier, Hedge, Integration, IntervalMf, Linear, Mf, SNorm, Shape, System,
    TNorm, TypeReducer,
};
use std::collections::HashMap;
use std::fmt;
use syntax::{Emitter, Param, Syntax};

/// The generator's version, named in every file it writes.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The bound the generator states for f32 code: an f32 output differs from the engine's
/// f64 output (at the same, f32-rounded, inputs) by at most this fraction of the larger of
/// the output's range and the two values, except where a decision of the evaluation (a
/// term's side, a rule firing or not, a maximum, a switch point, an inverse at a grade
/// that rounds to 1) turns on single-precision rounding: at most [`F32_DECISIONS`] of the
/// values of seeded points.
pub const F32_BOUND: f64 = 1e-4;

/// The share of f32 values that may differ by more than [`F32_BOUND`], on seeded points:
/// the decisions that turn on rounding.
pub const F32_DECISIONS: f64 = 0.01;

/// The bound the generator states for f64 code, relative to the larger magnitude of the
/// two outputs (0 where the elementary functions are the same library's, as with C and
/// glibc).
pub const F64_BOUND: f64 = 1e-12;

/// The target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// C99: `NAME.h` and `NAME.c`.
    C,
    /// Rust, `#![no_std]`-compatible: `NAME.rs`.
    Rust,
}

/// The float type of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Float {
    /// `double` / `f64`.
    F64,
    /// `float` / `f32`: every operation in single precision.
    F32,
}

/// What to generate.
#[derive(Clone, Debug)]
pub struct Options {
    /// The target language.
    pub lang: Lang,
    /// The float type.
    pub float: Float,
    /// The identifier of the function and files; `None` takes the system's name made into
    /// an identifier ([`identifier`]).
    pub name: Option<String>,
    /// A type reducer for every IT2 output in place of the system's own.
    pub reducer: Option<TypeReducer>,
    /// The source file, as named in the header comment.
    pub source: String,
}

impl Options {
    /// Options with the system's name and reducers.
    #[must_use]
    pub fn new(lang: Lang, float: Float, source: impl Into<String>) -> Self {
        Options {
            lang,
            float,
            name: None,
            reducer: None,
            source: source.into(),
        }
    }
}

/// The generated files: `(file name, contents)`.
#[derive(Clone, Debug)]
pub struct Generated {
    /// `NAME.h` and `NAME.c`, or `NAME.rs`.
    pub files: Vec<(String, String)>,
    /// The identifier used.
    pub name: String,
    /// True when the code calls elementary functions (C: link with `-lm`; Rust: needs the
    /// `libm` crate).
    pub uses_math: bool,
    /// True when the code keeps state between calls (an output with the no-fire policy
    /// `previous`, or a formula reading its own output or a later one, which is the
    /// previous evaluation's value): C's `NAME_eval` then takes a `NAME_state *`, Rust's `eval` a
    /// `&mut State`.
    pub stateful: bool,
}

/// Why a system cannot be generated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CodegenError {
    /// The system uses a feature the generator does not cover yet.
    Unsupported {
        /// The feature, in words.
        feature: String,
    },
    /// The system does not compile (the engine's own error).
    Invalid(String),
    /// `--name` is not an identifier.
    BadName(String),
}

impl fmt::Display for CodegenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CodegenError::Unsupported { feature } => {
                write!(f, "code generation does not support {feature} yet")
            }
            CodegenError::Invalid(detail) => write!(f, "invalid system: {detail}"),
            CodegenError::BadName(name) => write!(
                f,
                "'{name}' is not an identifier (letters, digits and '_', not starting with a digit)"
            ),
        }
    }
}

impl std::error::Error for CodegenError {}

fn unsupported(feature: impl Into<String>) -> CodegenError {
    CodegenError::Unsupported {
        feature: feature.into(),
    }
}

/// A name made into a C and Rust identifier: lower case, other characters `_`, a leading
/// digit or a keyword prefixed with `fis_`.
#[must_use]
pub fn identifier(name: &str) -> String {
    let mut id: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if id.is_empty() || id.starts_with(|c: char| c.is_ascii_digit()) || is_keyword(&id) {
        id.insert_str(0, "fis_");
    }
    id
}

fn is_keyword(id: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
        "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
        "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
        "union", "unsigned", "void", "volatile", "while", "as", "crate", "fn", "impl", "in", "let",
        "loop", "match", "mod", "move", "mut", "pub", "ref", "self", "super", "trait", "type",
        "unsafe", "use", "where", "async", "await", "dyn", "main", "eval", "refuse", "_",
    ];
    KEYWORDS.contains(&id)
}

/// The parts a language's file layout assembles.
pub(crate) struct Interface<'a> {
    pub(crate) name: &'a str,
    pub(crate) float: Float,
    pub(crate) header: String,
    pub(crate) helpers: String,
    pub(crate) tables: String,
    pub(crate) body: String,
    /// The conditions on the raw inputs under which the engine refuses a point (every
    /// output NaN); the body assumes none holds.
    pub(crate) refusals: Vec<String>,
    /// `(name, min, max)` of each input.
    pub(crate) inputs: Vec<syntax::Variable>,
    pub(crate) outputs: Vec<syntax::Variable>,
    pub(crate) uses_math: bool,
    pub(crate) stateful: bool,
}

/// Generates the files of `system`.
///
/// # Errors
/// [`CodegenError::Unsupported`] naming the first feature the generator does not cover,
/// [`CodegenError::Invalid`] when the system does not compile, [`CodegenError::BadName`]
/// for a name that is not an identifier.
pub fn generate(system: &System, options: &Options) -> Result<Generated, CodegenError> {
    let mut system = system.clone();
    if let Some(reducer) = options.reducer {
        system.set_reducer(reducer);
    }
    // The engine's own checks first: what it refuses to compile is not generated either.
    system
        .compile()
        .map_err(|e| CodegenError::Invalid(e.to_string()))?;
    let name = match &options.name {
        Some(name) => {
            if identifier(name) != *name {
                return Err(CodegenError::BadName(name.clone()));
            }
            name.clone()
        }
        None => identifier(system.name()),
    };
    let syntax: &dyn Syntax = match options.lang {
        Lang::C => &c::C,
        Lang::Rust => &rust::Rust,
    };
    let mut gen = Gen {
        system: &system,
        syntax,
        lang: options.lang,
        float: options.float,
        body: Emitter::new(syntax, options.float),
        helpers: Vec::new(),
        tables: String::new(),
        refusals: Vec::new(),
        windowed: false,
        uses_math: false,
        n_tables: 0,
        stateful: system
            .outputs()
            .iter()
            .any(|o| o.no_fire == NoFire::Previous)
            || formula::reads_later_outputs(&system),
    };
    gen.body_of_eval()?;
    let header_lines = gen.header(options, &name);
    let header = match options.lang {
        Lang::C => c::comment(&header_lines),
        Lang::Rust => rust::comment(&header_lines),
    };
    let interface = Interface {
        name: &name,
        float: options.float,
        header,
        helpers: gen.helpers.iter().map(|(_, text)| text.as_str()).collect(),
        tables: gen.tables.clone(),
        body: gen.body.text.clone(),
        refusals: gen.refusals.clone(),
        inputs: system
            .inputs()
            .iter()
            .map(|i| (i.name().to_string(), i.range().0, i.range().1))
            .collect(),
        outputs: system
            .outputs()
            .iter()
            .map(|o| (o.name().to_string(), o.range().0, o.range().1))
            .collect(),
        uses_math: gen.uses_math,
        stateful: gen.stateful,
    };
    let files = match options.lang {
        Lang::C => c::files(&interface),
        Lang::Rust => rust::files(&interface),
    };
    Ok(Generated {
        files,
        name,
        uses_math: gen.uses_math,
        stateful: gen.stateful,
    })
}

/// The generator's state while writing one system.
struct Gen<'a> {
    system: &'a System,
    syntax: &'a dyn Syntax,
    lang: Lang,
    float: Float,
    /// The body of `eval`.
    body: Emitter<'a>,
    /// Helper functions `(name, text)`, each written once, in the order first asked for
    /// (a helper asks for the ones it calls first, so C sees them declared).
    helpers: Vec<(String, String)>,
    /// File-scope constant tables.
    tables: String,
    /// The admission's refusals ([`Interface::refusals`]).
    refusals: Vec<String>,
    /// True when the body goes through the window of rules (`window.rs`).
    windowed: bool,
    uses_math: bool,
    n_tables: usize,
    /// True when an output's no-fire policy or a formula reads the previous outputs.
    stateful: bool,
}

/// The tables of an output's sampled sets: by `(term, hedges)`, the names of the lower and
/// upper tables and the span of samples they hold.
type SampledSets = HashMap<(usize, Vec<Hedge>), (String, String, (usize, usize))>;

/// One conclusion of an output: `(rule index, term, hedges, implication)`, in the
/// engine's link order (blocks, rules, consequents).
struct Link<'a> {
    rule: usize,
    term: usize,
    hedges: &'a [Hedge],
    implication: TNorm,
}

impl<'a> Gen<'a> {
    fn two(&self) -> bool {
        self.system.kind() == SystemType::Interval2
    }

    fn num(&self, v: f64) -> String {
        syntax::number(self.syntax, self.float, v)
    }

    fn input_ref(&self, i: usize) -> String {
        match self.lang {
            Lang::C => format!("in[{i}]"),
            Lang::Rust => format!("input[{i}]"),
        }
    }

    /// Adds helper `name` unless present, written by `build` into an emitter of its own.
    fn helper(&mut self, name: &str, build: impl FnOnce(&mut Emitter<'_>)) {
        if self.helpers.iter().any(|(n, _)| n == name) {
            return;
        }
        let mut e = Emitter::new(self.syntax, self.float);
        build(&mut e);
        e.blank();
        self.helpers.push((name.to_string(), e.text));
    }

    /// A file-scope table; returns its name.
    fn table(&mut self, prefix: &str, values: &[f64]) -> String {
        self.n_tables += 1;
        let name = format!("{prefix}_{}", self.n_tables);
        let literals: Vec<String> = values.iter().map(|&v| self.num(v)).collect();
        self.tables.push_str(
            &self
                .syntax
                .table(&name.to_ascii_uppercase(), &literals, self.float),
        );
        self.tables.push('\n');
        name.to_ascii_uppercase()
    }

    fn math(&mut self, function: &str, args: &[&str]) -> String {
        if function != "fabs" {
            self.uses_math = true;
        }
        if function == "fabs" && self.lang == Lang::Rust {
            // `abs` is in `core`: no libm call.
            return format!("({}).abs()", args[0]);
        }
        self.syntax.math(function, args, self.float)
    }

    fn header(&self, options: &Options, name: &str) -> Vec<String> {
        let s = self.system;
        let mut lines = vec![
            format!(
                "{name}: generated by fuzzy codegen (fuzzy-dsl {VERSION}) from {}.",
                options.source
            ),
            "Do not edit: regenerate from the source instead.".to_string(),
            String::new(),
            format!(
                "System '{}', {}, {} inputs, {} outputs, {} rules.",
                s.name(),
                match s.kind() {
                    SystemType::Type1 => "type-1",
                    SystemType::Interval2 => "interval type-2",
                },
                s.inputs().len(),
                s.outputs().len(),
                s.blocks().iter().map(|b| b.rules.len()).sum::<usize>()
            ),
            if self.windowed {
                "Semantics: fuzzy_core::Plan::eval's, as a rule table over partitions: only the \
                 2^n rules around the point are summed, in rule order (every other rule's \
                 strength is 0, which adds nothing)."
                    .to_string()
            } else {
                "Semantics: fuzzy_core::Plan::eval, operation for operation in its order."
                    .to_string()
            },
        ];
        for input in s.inputs() {
            lines.push(format!(
                "Input '{}' in [{}, {}]: out of range {}.",
                input.name(),
                input.range().0,
                input.range().1,
                match input.out_of_range() {
                    OutOfRange::AsIs => "evaluated as given",
                    OutOfRange::Clamp => "clamped to the range",
                    OutOfRange::Error => "refused (every output NaN)",
                }
            ));
        }
        lines.push(format!(
            "NaN input: every output NaN{}.",
            match s.nan_input {
                NanInput::Propagate => "",
                NanInput::Error => " (the engine's try_eval reports an error)",
            }
        ));
        for (k, output) in s.outputs().iter().enumerate() {
            let method = output.method().ok();
            let how = match method {
                Some(OutputMethod::Sugeno) if self.two() => {
                    format!("centre of sets, type reducer {}", output.reducer.name())
                }
                Some(OutputMethod::Sugeno) => {
                    format!("Takagi-Sugeno, {}", output.defuzzifier.name())
                }
                Some(OutputMethod::Tsukamoto) => {
                    format!("Tsukamoto, {}", output.defuzzifier.name())
                }
                Some(OutputMethod::Mamdani)
                    if !self.two() && self.exact_plan(k, &self.links(k)).is_some() =>
                {
                    format!(
                        "Mamdani, closed-form {} of the piecewise-linear aggregated set, \
                         aggregation {:?}",
                        output.defuzzifier.name(),
                        output.aggregation.unwrap_or(SNorm::Maximum)
                    )
                }
                Some(OutputMethod::Mamdani) => {
                    let sampling = match output.integration.points() {
                        SamplePoints::Endpoints => "both ends included, sums",
                        SamplePoints::Midpoints => "midpoints of equal slices",
                        SamplePoints::Trapezoid => "both ends included, trapezoid rule",
                    };
                    let reduce = if self.two() {
                        format!("type reducer {}", output.reducer.name())
                    } else {
                        format!("defuzzifier {}", output.defuzzifier.name())
                    };
                    format!(
                        "Mamdani, {} samples ({sampling}), aggregation {:?}, {reduce}",
                        output.integration.resolution(),
                        output.aggregation.unwrap_or(SNorm::Maximum)
                    )
                }
                None => "invalid".to_string(),
            };
            let no_fire = match output.no_fire {
                NoFire::Nan => "NaN".to_string(),
                NoFire::MidRange => "the middle of the range".to_string(),
                NoFire::Value(v) => format!("{v}"),
                NoFire::Previous => "the previous value".to_string(),
                NoFire::Error => "refused (every output NaN)".to_string(),
            };
            lines.push(format!(
                "Output '{}' in [{}, {}]: {how}; no rule fired: {no_fire}{}.",
                output.name(),
                output.range().0,
                output.range().1,
                if output.lock_range {
                    "; clamped to the range"
                } else {
                    ""
                }
            ));
        }
        if self.stateful {
            lines.push(match self.lang {
                Lang::C => format!(
                    "State: {name}_state holds the previous outputs (NaN before the first call, \
                     as a new engine Scratch); {name}_state_init resets it. One state per \
                     stream of points."
                ),
                Lang::Rust => "State: `State` holds the previous outputs (NaN before the first \
                               call, as a new engine Scratch); `State::new` resets it. One \
                               state per stream of points."
                    .to_string(),
            });
        }
        lines.push(String::new());
        match self.float {
            Float::F64 => lines.push(format!(
                "double precision: equal to the engine within {F64_BOUND:e} relative (bit for bit \
                 with the same libm)."
            )),
            Float::F32 => lines.push(format!(
                "single precision throughout: within {F32_BOUND:e} of max(output range, |y|) of \
                 the engine's f64 result, except where a decision turns on rounding."
            )),
        }
        if self.lang == Lang::C {
            lines.push(
                "Compile with -ffp-contract=off (implied by -std=c99 on GCC): fused \
                 multiply-adds change the rounding."
                    .to_string(),
            );
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOURCE: &str = "input x in [0, 1] { lo = tri(-1, 0, 1) hi = gauss(1, 0.5) }
output y in [0, 1] { a = 0 b = 1 }
rules { if x is lo then y is a  if x is hi then y is b }";

    fn system() -> System {
        crate::load_str(SOURCE, "t.fz", &[]).expect("valid")
    }

    #[test]
    fn identifiers() {
        assert_eq!(identifier("IT2 FPD"), "it2_fpd");
        assert_eq!(identifier("3_1 image"), "fis_3_1_image");
        assert_eq!(identifier(""), "fis_");
        assert_eq!(identifier("double"), "fis_double");
        assert_eq!(identifier("tipper-v2"), "tipper_v2");
    }

    #[test]
    fn literals_read_back_to_the_same_bits() {
        let e = Emitter::new(&c::C, Float::F64);
        assert_eq!(e.num(0.1), "1e-1");
        assert_eq!(e.num(-2.5), "(-2.5e0)");
        assert_eq!(e.num(f64::NEG_INFINITY), "(-((double)INFINITY))");
        let r = Emitter::new(&rust::Rust, Float::F32);
        assert_eq!(r.num(0.1), "1e-1_f32");
        for v in [0.1f64, 1.0 / 3.0, 1e-300, 123456.789] {
            let text = format!("{v:e}");
            assert_eq!(
                text.parse::<f64>().expect("a number").to_bits(),
                v.to_bits()
            );
        }
    }

    #[test]
    fn c_and_rust_files() {
        let c = generate(&system(), &Options::new(Lang::C, Float::F64, "t.fz")).expect("ok");
        let names: Vec<&str> = c.files.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(
            names,
            ["t.h", "t.c"],
            "the name of the system, from its file"
        );
        assert!(c.uses_math, "a Gaussian calls exp");
        assert!(c.files[1].1.contains("exp("));
        let mut options = Options::new(Lang::Rust, Float::F32, "t.fz");
        options.name = Some("tiny".into());
        let r = generate(&system(), &options).expect("ok");
        assert_eq!(r.files[0].0, "tiny.rs");
        assert!(r.files[0].1.contains("libm::expf("));
        assert!(r.files[0]
            .1
            .contains("pub fn eval(input: &[f32; INPUTS]) -> [f32; OUTPUTS]"));
        options.name = Some("not an id".into());
        assert!(matches!(
            generate(&system(), &options),
            Err(CodegenError::BadName(_))
        ));
    }

    #[test]
    fn formulas_are_expressions() {
        let source = "input a in [-3, 3] { all = trap(-10, -3, 3, 10) }
output o in [-1, 1] { f = formula(asinh(a) + gt(a, 1) + min(a, 2) + a % 2) }
output p in [-1, 1] { f = formula(o * x + p) }
rules { if a is all then o is f, p is f }";
        let s = crate::load_str(source, "f.fz", &[]).expect("valid");
        let c = generate(&s, &Options::new(Lang::C, Float::F64, "f.fz")).expect("ok");
        let text = &c.files[1].1;
        // Only the helpers the formulas call, `fz_eq` before the comparison calling it.
        assert!(text.contains("static double fz_asinh(double x) {"));
        let (eq, gt) = (
            text.find("fz_eq(double a").unwrap(),
            text.find("fz_gt(").unwrap(),
        );
        assert!(eq < gt);
        assert!(!text.contains("fz_lt") && !text.contains("fz_not"));
        assert!(text.contains("fmod(x0, 2e0)"));
        // An earlier output is this evaluation's, the output itself the previous one's.
        assert!(text.contains("(y0 * w_0) + state->previous[1]"), "{text}");
        assert!(c.stateful && c.uses_math);
        let r = generate(&s, &Options::new(Lang::Rust, Float::F32, "f.fz")).expect("ok");
        let text = &r.files[0].1;
        assert!(text.contains("libm::copysignf(libm::log1pf("));
        assert!(text.contains("libm::fmodf(x0, 2e0_f32)"));
        assert!(text.contains("state.previous[1]"));
    }

    #[test]
    fn exact_integration_is_the_closed_form_where_the_engine_takes_it() {
        let source = "input a in [0, 1] { lo = tri(-1, 0, 1) hi = trap(0, 1, 2, 3) }
output y in [0, 1] {
  defuzzify = bisector(exact)
  aggregation = max
  s = tri(0, 0.2, 0.6)
  t = rect(0.4, 0.9)
}
output z in [0, 1] {
  defuzzify = centroid(exact, resolution = 101)
  aggregation = max
  g = gauss(0.5, 0.1)
}
rules { if a is lo then y is s, z is g  if a is hi then y is t }";
        let s = crate::load_str(source, "e.fz", &[]).expect("valid");
        for lang in [Lang::C, Lang::Rust] {
            let g = generate(&s, &Options::new(lang, Float::F64, "e.fz")).expect("ok");
            let text = g.files.last().expect("a file").1.as_str();
            assert!(text.contains(
                "Output 'y' in [0, 1]: Mamdani, closed-form bisector of the piecewise-linear \
                 aggregated set"
            ));
            assert!(
                text.contains("partial_area("),
                "the bisector's partial area"
            );
            // A Gaussian has no vertices: the sampled grid, as in the engine.
            assert!(text.contains("Output 'z' in [0, 1]: Mamdani, 101 samples"));
            assert!(g.uses_math);
        }
    }

    #[test]
    fn previous_outputs_are_an_explicit_state() {
        let mut s = system();
        s.output_mut(fuzzy_core::OutputId(0))
            .expect("output")
            .no_fire = NoFire::Previous;
        let c = generate(&s, &Options::new(Lang::C, Float::F64, "t.fz")).expect("ok");
        assert!(c.stateful);
        assert!(c.files[0]
            .1
            .contains("typedef struct { double previous[T_OUTPUTS]; } t_state;"));
        assert!(c.files[0].1.contains(
            "void t_eval(t_state *state, const double in[T_INPUTS], double out[T_OUTPUTS]);"
        ));
        let r = generate(&s, &Options::new(Lang::Rust, Float::F32, "t.fz")).expect("ok");
        assert!(r.files[0].1.contains("pub struct State {"));
        assert!(r.files[0]
            .1
            .contains("pub fn eval(state: &mut State, input: &[f32; INPUTS]) -> [f32; OUTPUTS]"));
        let plain = generate(&system(), &Options::new(Lang::C, Float::F64, "t.fz")).expect("ok");
        assert!(!plain.stateful && !plain.files[0].1.contains("t_state"));
    }
}
