//! Generated code against the engine: every system of the conformance corpora (fuzzylite's
//! `.fll` and `.fis`, the IT2-FLS toolbox's `.t2fis`) and the shipped controllers
//! (`quad-demo/controllers/*.fz`) generated as C and as Rust, in f64 and f32, compiled
//! (`cc -std=c99 -O2`; one `rustc` crate per precision) and run on 10,000 seeded points
//! each (range ends, a grid, outside the range, far outside, NaN), compared with
//! `Plan::eval` through `fuzzy codegen --check`'s own machinery.
//!
//! Beside them: every IT2 system under every type reducer, the activation methods and the
//! `previous` no-fire policy on the FPD controllers, a system whose formulas call every
//! function and operator, the type-1 Mamdani systems with closed-form (exact)
//! defuzzification, and the generated Rust in a `no_std` crate. Every harness also runs
//! `eval_batch` over columns and requires `eval`'s bits.
//!
//! f64 must be within `F64_BOUND` (1e-12 relative) everywhere; it is bit for bit here,
//! since C's libm and the engine's are the same. f32 must be within `F32_BOUND` of
//! max(range, |y|) but for at most `F32_DECISIONS` of the values. The systems the generator
//! refuses are listed with the feature it names (none today), so the test fails when the
//! list changes.
//!
//! Needs `cc` and `rustc` on the path (both are there wherever this workspace builds).

use std::path::{Path, PathBuf};

use fuzzy_dsl::codegen::{generate, Float, Generated, Lang, Options};
use fuzzy_toolkit::cli::codegen::verify::{self, Unit};

/// Points per system and precision.
const POINTS: usize = 10_000;

/// Systems the generator refuses today, with the feature its error names.
const KNOWN_GAPS: &[(&str, &str)] = &[];

/// Systems whose f32 code exceeds the share of rounding decisions, and why.
const KNOWN_F32_GAPS: &[(&str, &str)] = &[
    (
        "fuzzylite/tsukamoto/tsukamoto.fis",
        "the sigmoid's inverse ln(1/w - 1) is -inf where a strength just below 1 rounds to 1",
    ),
    (
        "fuzzylite/tsukamoto/tsukamoto.fll",
        "the sigmoid's inverse ln(1/w - 1) is -inf where a strength just below 1 rounds to 1",
    ),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every system file, sorted, as (name relative to the corpus or repo, path).
fn systems() -> Vec<(String, PathBuf)> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("corpus directory")
            .map(|e| e.expect("directory entry").path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                walk(&path, out);
            } else if matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("fll" | "fis" | "t2fis" | "fz")
            ) {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    let corpus = root().join("tests/data/conformance");
    walk(&corpus, &mut files);
    walk(&root().join("quad-demo/controllers"), &mut files);
    files
        .into_iter()
        .map(|path| {
            let name = path
                .strip_prefix(&corpus)
                .or_else(|_| path.strip_prefix(root()))
                .expect("under the repository")
                .display()
                .to_string();
            (name, path)
        })
        .collect()
}

struct Loaded {
    name: String,
    system: fuzzy_core::System,
}

fn load_all() -> (Vec<Loaded>, Vec<(String, String)>) {
    let mut loaded = Vec::new();
    let mut refused = Vec::new();
    for (name, path) in systems() {
        let system = fuzzy_dsl::formats::load_path(&path, &[])
            .unwrap_or_else(|e| panic!("{name} loads: {e:?}"))
            .system;
        // Refusals are the same in every language and precision.
        match generate(&system, &Options::new(Lang::C, Float::F64, &name)) {
            Ok(_) => loaded.push(Loaded { name, system }),
            Err(e) => refused.push((name, e.to_string())),
        }
    }
    (loaded, refused)
}

/// Generates, builds and compares every system in one language and precision; returns the
/// per-system reports.
fn run(lang: Lang, float: Float, systems: &[Loaded], n_points: usize) -> Vec<verify::Report> {
    let generated: Vec<Generated> = systems
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut options = Options::new(lang, float, &s.name);
            // Unique names: several corpus systems share one.
            options.name = Some(format!("sys{i}"));
            generate(&s.system, &options).expect("generated once already")
        })
        .collect();
    let units: Vec<Unit<'_>> = systems
        .iter()
        .zip(&generated)
        .map(|(s, g)| Unit {
            generated: g,
            n_inputs: s.system.inputs().len(),
            n_outputs: s.system.outputs().len(),
        })
        .collect();
    let tag = format!("{lang:?}-{float:?}").to_lowercase();
    let dir = verify::scratch_dir(&tag).expect("temporary directory");
    let program = verify::build(&dir, lang, float, &units)
        .unwrap_or_else(|e| panic!("{lang:?} {float:?} build: {e}"));
    let reports = systems
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let points = verify::points(&s.system, n_points, 1000 + i as u64, float);
            let expected = verify::engine(&s.system, None, &points, float).expect("compiles");
            let got = verify::run(&program, &dir, i, &points, s.system.outputs().len())
                .unwrap_or_else(|e| panic!("{}: {e}", s.name));
            verify::compare(&s.system, &points, &expected, &got, float)
        })
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    reports
}

/// Every language and precision the generator writes.
const TARGETS: [(Lang, Float); 4] = [
    (Lang::C, Float::F64),
    (Lang::C, Float::F32),
    (Lang::Rust, Float::F64),
    (Lang::Rust, Float::F32),
];

/// Values compared in one language and precision.
struct Totals {
    identical: usize,
    values: usize,
    largest: f64,
}

/// Runs `variants` in every language and precision on `n_points` points each; each report
/// out of its bound, or (with `f64_bit_for_bit`) an f64 report not bit for bit, goes to
/// `failures`. Returns the totals of each target, in [`TARGETS`] order.
fn check_every_target(
    variants: &[Loaded],
    n_points: usize,
    f64_bit_for_bit: bool,
    failures: &mut Vec<String>,
) -> Vec<(Lang, Float, Totals)> {
    let mut totals = Vec::new();
    for (lang, float) in TARGETS {
        let reports = run(lang, float, variants, n_points);
        let mut t = Totals {
            identical: 0,
            values: 0,
            largest: 0.0,
        };
        for (s, report) in variants.iter().zip(&reports) {
            let exact =
                !f64_bit_for_bit || float == Float::F32 || report.n_identical == report.n_values;
            if !report.within_bound(float) || !exact {
                failures.push(format!(
                    "{lang:?} {float:?} {}: {}",
                    s.name,
                    report.summary(float)
                ));
            }
            t.largest = t.largest.max(report.max_diff);
            t.identical += report.n_identical;
            t.values += report.n_values;
        }
        totals.push((lang, float, t));
    }
    totals
}

#[test]
fn generated_code_matches_the_engine() {
    let (systems, refused) = load_all();
    let refused_names: Vec<(&str, &str)> = refused
        .iter()
        .map(|(name, error)| (name.as_str(), error.as_str()))
        .collect();
    assert_eq!(
        refused_names.len(),
        KNOWN_GAPS.len(),
        "refused: {refused_names:#?}"
    );
    for ((name, error), (gap, feature)) in refused_names.iter().zip(KNOWN_GAPS) {
        assert_eq!(name, gap, "refused: {refused_names:#?}");
        assert!(error.contains(feature), "{name}: {error}");
    }
    let total = systems.len() + refused.len();
    assert!(
        total >= 90,
        "the corpora and controllers hold {total} systems"
    );

    let mut summary = Vec::new();
    let mut failures = Vec::new();
    for (lang, float) in TARGETS {
        let reports = run(lang, float, &systems, POINTS);
        let mut largest: (f64, &str) = (0.0, "");
        let mut identical = 0;
        let mut values = 0;
        let (mut over, mut within) = (0, 0.0f64);
        for (s, report) in systems.iter().zip(&reports) {
            let known = KNOWN_F32_GAPS.iter().any(|(gap, _)| *gap == s.name);
            let ok = report.within_bound(float);
            if float == Float::F32 && known {
                if ok {
                    failures.push(format!(
                        "{}: f32 now within bound; drop it from KNOWN_F32_GAPS",
                        s.name
                    ));
                }
                continue;
            }
            if !ok {
                failures.push(format!(
                    "{lang:?} {float:?} {}: {}",
                    s.name,
                    report.summary(float)
                ));
            }
            identical += report.n_identical;
            values += report.n_values;
            over += report.n_over;
            within = within.max(report.max_within);
            if report.max_diff > largest.0 {
                largest = (report.max_diff, &s.name);
            }
        }
        summary.push(format!(
            "{lang:?} {float:?}: {} systems x {POINTS} points, {identical} of {values} values \
             bit for bit, largest difference {:e} ({}); {over} values over the bound \
             (rounding decisions), largest difference within it {within:e}",
            systems.len(),
            largest.0,
            largest.1
        ));
    }
    println!("supported {} of {total} systems", systems.len());
    for line in &summary {
        println!("{line}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Points per system, reducer and precision in [`every_reducer_matches_the_engine`].
const REDUCER_POINTS: usize = 10_000;

/// Every IT2 system of the corpora and controllers under every type reducer the engine has
/// (`TypeReducer::ALL`, with BMM and LBMM at their own weights too), in both languages and
/// precisions, on `REDUCER_POINTS` seeded points each: f64 within `F64_BOUND` (bit for bit
/// here), f32 within `F32_BOUND` but for at most `F32_DECISIONS` of the values.
#[test]
fn every_reducer_matches_the_engine() {
    let (systems, _) = load_all();
    let mut variants = Vec::new();
    for s in systems
        .iter()
        .filter(|s| s.system.kind() == fuzzy_core::system::SystemType::Interval2)
    {
        for reducer in fuzzy_core::TypeReducer::ALL.into_iter().chain([
            fuzzy_core::TypeReducer::bmm(0.3),
            fuzzy_core::TypeReducer::lbmm(0.7),
        ]) {
            let mut system = s.system.clone();
            system.set_reducer(reducer);
            variants.push(Loaded {
                name: format!("{} --reducer {}", s.name, reducer.name()),
                system,
            });
        }
    }
    assert!(variants.len() >= 14 * 14, "{} variants", variants.len());
    let mut failures = Vec::new();
    for (lang, float, t) in check_every_target(&variants, REDUCER_POINTS, false, &mut failures) {
        println!(
            "{lang:?} {float:?}: {} IT2 system-reducer pairs x {REDUCER_POINTS} points, \
             {} of {} values bit for bit, largest difference {:e}",
            variants.len(),
            t.identical,
            t.values,
            t.largest
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The activation methods and the stateful no-fire policy on the shipped FPD controllers
/// (no corpus system ranks or counts rules): each setting added to the system block, both
/// languages and precisions, 10,000 points each. With `default = previous` the points run
/// in one stream through one state, as through one engine `Scratch`.
#[test]
fn activations_and_previous_match_the_engine() {
    let mut variants = Vec::new();
    for file in ["t1_fpd.fz", "it2_fpd.fz"] {
        let path = root().join("quad-demo/controllers").join(file);
        let source = std::fs::read_to_string(&path).expect("shipped controller");
        for setting in [
            "activation = first(3, 0.2)",
            "activation = last(2, 0.1)",
            "activation = highest(3)",
            "activation = lowest(2)",
            "activation = proportional",
            "activation = threshold(> 0.3)",
            "activation = threshold(> 0.4)\n  default = previous",
            "activation = highest(1)\n  default = previous\n  lock_range = true",
        ] {
            if file.starts_with("it2") && setting.contains("proportional") {
                // Proportional activation is type-1 only (refused when the file is read).
                continue;
            }
            let text = source.replacen("\n  type", &format!("\n  {setting}\n  type"), 1);
            let system = fuzzy_dsl::load_str(&text, file, &[])
                .unwrap_or_else(|e| panic!("{file} with {setting}: {e}"));
            variants.push(Loaded {
                name: format!("{file} with {}", setting.replace('\n', ";")),
                system,
            });
        }
    }
    let mut failures = Vec::new();
    check_every_target(&variants, POINTS, true, &mut failures);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A system whose formulas call every function and operator of `Formula`, read the firing
/// degree, earlier outputs (this evaluation's values) and their own and later outputs (the
/// previous evaluation's, through the state), in both languages and precisions on
/// `POINTS` points in one stream: f64 bit for bit, f32 within its bound.
const FORMULAS: &str = "
system \"formulas\" { type = type1 }
input a in [-3, 3] { all = trap(-10, -3, 3, 10) }
input b in [-3, 3] { all = trap(-10, -3, 3, 10) }
output trig in [-1, 1] { f = formula(sin(a) + cos(b) * tan(a) - atan(b) + asin(a / 3) + acos(b / 3)) }
output hyperbolic in [-1, 1] { f = formula(sinh(a) - cosh(b) + tanh(a * b) + asinh(a) + acosh(b + 1.5) + atanh(a / 2.5)) }
output logs in [-1, 1] { f = formula(exp(a) + log(b + 2) + log10(abs(a)) + log2(b * b) + log1p(a + 1)) }
output rounding in [-1, 1] { f = formula(floor(a * 2) + ceil(b * 3) + round(a * b) + fabs(b) + sqrt(b + 2)) }
output powers in [-1, 1] { f = formula(pow(abs(a), b) + a ^ 2 ^ 0.5 + atan2(a, b) + fmod(a * 5, b) + (a * 7) % 2 - ~b) }
output extremes in [-1, 1] { f = formula(min(a, b) + 2 * max(a, b) + min(log(a), b) + max(a, log(b)) + min(log(a), log(b))) }
output compare in [0, 64] { f = formula(gt(a, b) + 2 * ge(a, b) + 4 * eq(a, round(a)) + 8 * neq(a, b) + 16 * le(a, 1) + 32 * lt(b, a * 1.0000001)) }
output logic in [0, 8] { f = formula((gt(a, 0) and lt(b, 0)) + 2 * (gt(a, 1) or eq(b, b)) + 4 * !(gt(a, 0)) + !0.5) }
output degree in [-3, 3] { f = formula(x * a + x) }
output earlier in [-10, 10] { f = formula(trig - logic * degree) }
output counter in [0, 4] {
  default = 0
  f = formula(0.5 * counter + 1 + 0.1 * min(abs(last), 1))
}
output last in [-10, 10] {
  default = previous
  f = formula(counter - a * b)
}
rules {
  if a is all and b is all then trig is f, hyperbolic is f, logs is f, rounding is f, powers is f,
    extremes is f, compare is f, logic is f, degree is f, earlier is f, counter is f, last is f
}
";

#[test]
fn formulas_match_the_engine() {
    let system = fuzzy_dsl::load_str(FORMULAS, "formulas.fz", &[])
        .unwrap_or_else(|e| panic!("formulas.fz: {e}"));
    let variants = [Loaded {
        name: "formulas.fz".to_string(),
        system,
    }];
    let mut failures = Vec::new();
    for (lang, float, t) in check_every_target(&variants, POINTS, true, &mut failures) {
        println!(
            "{lang:?} {float:?} formulas.fz: {} of {} values bit for bit, largest difference {:e}",
            t.identical, t.values, t.largest
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The second variant of each system in [`exact_defuzzification_matches_the_engine`].
const SWAPPED: &str =
    ", centroid and bisector swapped, the first block again with the other implication";

/// Closed-form defuzzification: every type-1 system of the corpora and controllers with a
/// Mamdani output, with exact integration set on its Mamdani outputs (no corpus system asks
/// for it), and each of those again with the other of centroid and bisector and a copy of
/// its first rule block under the other of min and product implication. Outputs the
/// closed form covers are generated as it, the others keep their sampled grid, as in the
/// engine. Both languages and precisions, `POINTS` points each: f64 bit for bit, f32
/// within its bound.
#[test]
fn exact_defuzzification_matches_the_engine() {
    use fuzzy_core::system::{OutputMethod, SystemType};
    use fuzzy_core::{Defuzzifier, Integration, OutputId, TNorm};
    let (systems, _) = load_all();
    let mut variants = Vec::new();
    for s in systems
        .iter()
        .filter(|s| s.system.kind() == SystemType::Type1)
    {
        let mamdani: Vec<usize> = (0..s.system.outputs().len())
            .filter(|&k| s.system.outputs()[k].method().ok() == Some(OutputMethod::Mamdani))
            .collect();
        if mamdani.is_empty() {
            continue;
        }
        for swap in [false, true] {
            let mut system = s.system.clone();
            for &k in &mamdani {
                let output = system.output_mut(OutputId(k)).expect("an output");
                output.integration = Integration::Exact {
                    fallback: output.integration.resolution(),
                };
                if swap {
                    output.defuzzifier = match output.defuzzifier {
                        Defuzzifier::Centroid => Defuzzifier::Bisector,
                        Defuzzifier::Bisector => Defuzzifier::Centroid,
                        other => other,
                    };
                }
            }
            if swap {
                // Links of min and product implication in one output: no grouping by term.
                let mut block = system.blocks()[0].clone();
                block.implication = match block.implication {
                    TNorm::Product => TNorm::Minimum,
                    _ => TNorm::Product,
                };
                system.add_block(block).expect("a copy of a valid block");
            }
            variants.push(Loaded {
                name: format!(
                    "{} with exact integration{}",
                    s.name,
                    if swap { SWAPPED } else { "" }
                ),
                system,
            });
        }
    }
    // How many outputs take the closed form, by the header line the generator writes.
    let mut closed = 0;
    for v in &variants {
        let g = generate(&v.system, &Options::new(Lang::C, Float::F64, &v.name)).expect("ok");
        closed += g.files[1].1.matches("closed-form").count();
    }
    assert!(
        closed >= 40,
        "{closed} outputs in closed form in {} variants",
        variants.len()
    );
    let mut failures = Vec::new();
    for (lang, float, t) in check_every_target(&variants, POINTS, true, &mut failures) {
        println!(
            "{lang:?} {float:?}: {} variants ({closed} outputs in closed form) x {POINTS} \
             points, {} of {} values bit for bit, largest difference {:e}",
            variants.len(),
            t.identical,
            t.values,
            t.largest
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The generated Rust builds in a `#![no_std]` crate: nothing but `core` and `libm`, with
/// an IT2 controller, every membership function, every formula function and the closed
/// form.
#[test]
fn generated_rust_is_no_std() {
    let source = std::fs::read_to_string(root().join("quad-demo/controllers/it2_fpd.fz"))
        .expect("shipped controller");
    let system = fuzzy_dsl::load_str(&source, "it2_fpd.fz", &[]).expect("valid");
    let tsk = fuzzy_dsl::formats::load_path(
        &root().join("tests/data/conformance/fuzzylite/mamdani/AllTerms.fll"),
        &[],
    )
    .expect("valid")
    .system;
    let formulas = fuzzy_dsl::load_str(FORMULAS, "formulas.fz", &[]).expect("valid");
    let mut exact = fuzzy_dsl::formats::load_path(
        &root().join("tests/data/conformance/fuzzylite/mamdani/SimpleDimmer.fll"),
        &[],
    )
    .expect("valid")
    .system;
    let output = exact
        .output_mut(fuzzy_core::OutputId(0))
        .expect("an output");
    output.integration = fuzzy_core::Integration::Exact { fallback: 100 };
    let dir = verify::scratch_dir("nostd").expect("temporary directory");
    let mut lib = String::from("#![no_std]\n");
    for (i, (system, float)) in [
        (&system, Float::F32),
        (&tsk, Float::F64),
        (&formulas, Float::F32),
        (&exact, Float::F64),
    ]
    .into_iter()
    .enumerate()
    {
        let mut options = Options::new(Lang::Rust, float, "test");
        options.name = Some(format!("m{i}"));
        let g = generate(system, &options).expect("supported");
        assert!(
            i != 3 || g.files[0].1.contains("closed-form"),
            "SimpleDimmer's closed form"
        );
        std::fs::write(dir.join(&g.files[0].0), &g.files[0].1).expect("write");
        lib.push_str(&format!("#[path = \"m{i}.rs\"]\npub mod m{i};\n"));
    }
    std::fs::write(dir.join("lib.rs"), lib).expect("write");
    // A libm of the same signatures as the crate's.
    let mut shim = String::from("#![no_std]\n");
    for f in [
        "exp", "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "log",
        "log10", "log2", "log1p", "floor", "ceil", "round",
    ] {
        shim.push_str(&format!(
            "pub fn {f}(x: f64) -> f64 {{ x }}\npub fn {f}f(x: f32) -> f32 {{ x }}\n"
        ));
    }
    for f in ["pow", "atan2", "hypot", "copysign", "fmod"] {
        shim.push_str(&format!(
            "pub fn {f}(x: f64, _: f64) -> f64 {{ x }}\npub fn {f}f(x: f32, _: f32) -> f32 {{ x }}\n"
        ));
    }
    std::fs::write(dir.join("libm.rs"), shim).expect("write");
    let rustc = |args: &[&str]| {
        let out = std::process::Command::new("rustc")
            .current_dir(&dir)
            .args(args)
            .output()
            .expect("rustc runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    rustc(&[
        "--edition",
        "2021",
        "--crate-type",
        "rlib",
        "--crate-name",
        "libm",
        "libm.rs",
    ]);
    rustc(&[
        "--edition",
        "2021",
        "--crate-type",
        "rlib",
        "--crate-name",
        "generated",
        "-D",
        "warnings",
        "--extern",
        "libm=liblibm.rlib",
        "lib.rs",
    ]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A seeded xorshift64* stream for the random systems below.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A whole number in `0..n`.
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random rule table over partitions, as `.fz` text: 1 to 3 inputs on [-2, 2] of 2 to 5
/// triangles each (corners on the quarters, which the checked points' grid meets; uniform
/// partitions and others with gaps between neighbours; some heights below 1; declared out
/// of peak order), the full grid of
/// rules under the minimum or the product with the inputs in one random order, listed in
/// a random lexicographic order or (one system in four) shuffled, some weights below 1,
/// and one or two outputs of constants, weighted average or sum. Half the systems are IT2
/// under Nie-Tan, BMM or LBMM, with some lower functions scaled and some interval
/// consequents.
fn window_source(seed: u64) -> String {
    let mut rng = Stream(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let q = |v: i64| format!("{}", v as f64 / 4.0);
    let n_inputs = 1 + rng.below(3);
    let two = rng.below(2) == 0;
    let mut text = format!(
        "system \"window {seed}\" {{\n  and = {}\n",
        ["prod", "min"][rng.below(2)]
    );
    if two {
        let reducer = ["bmm(0.3)", "nt", "lbmm(0.4)"][rng.below(3)];
        text += &format!("  type = interval2\n  reduction = {reducer}\n");
    }
    text += "}\n";
    let mut sizes = Vec::new();
    for i in 0..n_inputs {
        let n = 2 + rng.below(4);
        sizes.push(n);
        // Peaks in quarters of [-2, 2], strictly increasing.
        // One input in three is a uniform partition (one step, each term's support from
        // one neighbour's peak to the other's), the others are not.
        let uniform = rng.below(3) == 0;
        let step = 1 + rng.below(3) as i64;
        let mut peaks: Vec<i64> = Vec::new();
        let mut at = -8 + rng.below(3) as i64;
        for _ in 0..n {
            peaks.push(at);
            at += if uniform {
                step
            } else {
                1 + rng.below(4) as i64
            };
        }
        let mut terms: Vec<String> = (0..n)
            .map(|t| {
                let left = if uniform {
                    peaks[t] - step
                } else if t == 0 {
                    peaks[0] - 1 - rng.below(3) as i64
                } else {
                    peaks[t - 1] + rng.below((peaks[t] - peaks[t - 1]) as usize) as i64
                };
                let right = if uniform {
                    peaks[t] + step
                } else if t + 1 == n {
                    peaks[t] + 1 + rng.below(3) as i64
                } else {
                    peaks[t + 1] - rng.below((peaks[t + 1] - peaks[t]) as usize) as i64
                };
                let height = if rng.below(4) == 0 {
                    " height 0.75"
                } else {
                    ""
                };
                let lower = if two && rng.below(3) > 0 {
                    " lower height 0.5"
                } else {
                    ""
                };
                format!(
                    "  t{t} = tri({}, {}, {}){height}{lower}\n",
                    q(left),
                    q(peaks[t]),
                    q(right)
                )
            })
            .collect();
        for t in (1..terms.len()).rev() {
            terms.swap(t, rng.below(t + 1));
        }
        text += &format!("input x{i} in [-2, 2] {{\n{}}}\n", terms.concat());
    }
    let n_outputs = 1 + rng.below(2);
    for k in 0..n_outputs {
        text += &format!("output y{k} in [-1, 1] {{\n");
        if !two {
            text += &format!("  defuzzify = {}\n", ["wtaver", "wtsum"][rng.below(2)]);
        }
        for z in 0..5 {
            let value = (z as f64 - 2.0) / 2.0 + rng.below(3) as f64 / 8.0;
            if two && rng.below(2) == 0 {
                text += &format!("  z{z} = [{value}, {}]\n", value + 0.25);
            } else {
                text += &format!("  z{z} = {value}\n");
            }
        }
        text += "}\n";
    }
    // The grid, the inputs of each antecedent in one order, the rules in the lexicographic
    // order of another.
    let mut reading: Vec<usize> = (0..n_inputs).collect();
    let mut listing: Vec<usize> = (0..n_inputs).collect();
    for order in [&mut reading, &mut listing] {
        for t in (1..order.len()).rev() {
            order.swap(t, rng.below(t + 1));
        }
    }
    let mut rules = Vec::new();
    let total: usize = sizes.iter().product();
    for r in 0..total {
        let mut terms = vec![0; n_inputs];
        let mut rest = r;
        for &i in listing.iter().rev() {
            terms[i] = rest % sizes[i];
            rest /= sizes[i];
        }
        let antecedent: Vec<String> = reading
            .iter()
            .map(|&i| format!("x{i} is t{}", terms[i]))
            .collect();
        let consequents: Vec<String> = (0..n_outputs)
            .map(|k| format!("y{k} is z{}", rng.below(5)))
            .collect();
        let weight = ["", "", "", " with 0.5", " with 0.25"][rng.below(5)];
        rules.push(format!(
            "  if {} then {}{weight}\n",
            antecedent.join(" and "),
            consequents.join(", ")
        ));
    }
    if rng.below(4) == 0 {
        for t in (1..rules.len()).rev() {
            rules.swap(t, rng.below(t + 1));
        }
    }
    text + &format!("rules {{\n{}}}\n", rules.concat())
}

/// Rule tables over partitions, which one point at a time takes through the window of the
/// rules it can fire (`codegen/window.rs`): 40 random ones (`window_source`), every
/// language and precision, f64 bit for bit. Most must take the window, IT2 ones too (the
/// shuffled rule orders may not).
#[test]
fn rule_tables_over_partitions_match_the_engine() {
    let mut variants = Vec::new();
    let (mut windowed, mut windowed_it2) = (0, 0);
    for seed in 0..40 {
        let source = window_source(seed);
        let name = format!("window{seed}.fz");
        let system =
            fuzzy_dsl::load_str(&source, &name, &[]).unwrap_or_else(|e| panic!("{e}\n{source}"));
        let code = generate(&system, &Options::new(Lang::C, Float::F64, &name)).expect("generated");
        if code.files[1].1.contains("tri_piece(x") {
            windowed += 1;
            if system.kind() == fuzzy_core::system::SystemType::Interval2 {
                windowed_it2 += 1;
            }
        }
        variants.push(Loaded { name, system });
    }
    assert!(
        windowed >= 25 && windowed_it2 >= 10,
        "only {windowed} of 40 took the window, {windowed_it2} of them IT2"
    );
    let mut failures = Vec::new();
    for (lang, float, t) in check_every_target(&variants, 2_000, true, &mut failures) {
        println!(
            "{lang:?} {float:?} {windowed} of 40 through the window ({windowed_it2} IT2): {} of \
             {} values bit for bit, largest difference {:e}",
            t.identical, t.values, t.largest
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
