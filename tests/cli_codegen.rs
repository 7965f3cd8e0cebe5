//! `fuzzy codegen`: the files it writes, `--check`, and what it refuses.

mod cli_support;

use cli_support::fuzzy;

fn out_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzy-cli-codegen-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `fuzzy codegen SYSTEM --lang LANG --check --points POINTS EXTRA...` succeeds and prints
/// a report starting with `report`.
fn assert_check(system: &str, lang: &str, points: &str, extra: &[&str], report: &str) {
    let mut args = vec![
        "codegen", system, "--lang", lang, "--check", "--points", points,
    ];
    args.extend_from_slice(extra);
    let run = fuzzy(&args, None);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.starts_with(report), "{lang}: {}", run.stdout);
}

#[test]
fn writes_the_c_header_and_source() {
    let dir = out_dir("c");
    let run = fuzzy(
        &[
            "codegen",
            "quad-demo/controllers/it2_fpd.fz",
            "--lang",
            "c",
            "--float",
            "f32",
            "--name",
            "fpd",
            "--reducer",
            "km",
            "-o",
            dir.to_str().expect("utf-8 path"),
        ],
        None,
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let h = std::fs::read_to_string(dir.join("fpd.h")).expect("fpd.h written");
    let c = std::fs::read_to_string(dir.join("fpd.c")).expect("fpd.c written");
    assert!(h.contains("#define FPD_INPUTS 2") && h.contains("#define FPD_OUTPUTS 1"));
    assert!(h.contains("void fpd_eval(const float in[FPD_INPUTS], float out[FPD_OUTPUTS]);"));
    assert!(
        h.contains("void fpd_eval_batch(size_t n, const float *const in[], float *const out[]);")
    );
    // The header comment names the source, the generator and the semantics.
    assert!(c.contains("from quad-demo/controllers/it2_fpd.fz") && c.contains("fuzzy-dsl"));
    assert!(c.contains("type reducer km"), "{c}");
    // Constant consequents: their sorted order is a table, no sorting at run time.
    assert!(c.contains("LC0_") && !c.contains("sort_indices"));
    assert!(!c.contains("malloc"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn writes_a_rust_module_with_the_default_name() {
    let dir = out_dir("rust");
    let run = fuzzy(
        &[
            "codegen",
            "quad-demo/controllers/t1_fpd.fz",
            "--lang",
            "rust",
            "-o",
            dir.to_str().expect("utf-8 path"),
        ],
        None,
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let rs = std::fs::read_to_string(dir.join("t1_fpd.rs")).expect("t1_fpd.rs written");
    assert!(rs.contains("pub fn eval(input: &[f64; INPUTS]) -> [f64; OUTPUTS]"));
    assert!(
        rs.contains("pub const INPUT_NAMES: [&str; INPUTS] = [\"E\", \"dE\"];"),
        "{rs}"
    );
    // Triangles only: no elementary function, so no libm.
    assert!(!rs.contains("libm::"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_prints_the_largest_difference() {
    assert_check(
        "quad-demo/controllers/it2_fpd.fz",
        "c",
        "2000",
        &["--reducer", "bmm"],
        "2000 points, 2000 of 2000 values bit for bit; largest difference 0e0",
    );
    // Formula consequents, one reading the outputs before it: bit for bit.
    assert_check(
        "tests/data/conformance/fuzzylite/takagi-sugeno/approximation.fll",
        "c",
        "2000",
        &[],
        "2000 points, 6000 of 6000 values bit for bit; largest difference 0e0",
    );
    // Every type reducer is generated: EKM, bit for bit.
    assert_check(
        "quad-demo/controllers/it2_fpd.fz",
        "c",
        "2000",
        &["--reducer", "ekm"],
        "2000 points, 2000 of 2000 values bit for bit",
    );
}

#[test]
fn refuses_what_it_cannot_generate() {
    // What the engine does not compile is not generated either, and nothing is written.
    let dir = out_dir("refused");
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let source = dir.join("tsukamoto_it2.fz");
    std::fs::write(
        &source,
        "system \"t\" { type = it2 }
input a in [0, 1] { lo = tri(-1, 0, 1) hi = tri(0, 1, 2) }
output y in [0, 1] { defuzzify = wtaver  up = ramp(0, 1)  down = ramp(1, 0) }
rules { if a is lo then y is down  if a is hi then y is up }
",
    )
    .expect("write the system");
    let target = dir.join("out");
    let run = fuzzy(
        &[
            "codegen",
            source.to_str().expect("utf-8 path"),
            "--lang",
            "c",
            "-o",
            target.to_str().expect("utf-8 path"),
        ],
        None,
    );
    assert_eq!(run.code, 1);
    assert!(
        run.stderr.contains(
            "invalid system: output 'y': Tsukamoto inference is implemented for type-1 systems only"
        ),
        "{}",
        run.stderr
    );
    assert!(!target.exists());
    let _ = std::fs::remove_dir_all(&dir);
    // A name that is not an identifier is a usage error.
    let run = fuzzy(
        &[
            "codegen",
            "tests/data/conformance/fuzzylite/takagi-sugeno/approximation.fll",
            "--lang",
            "c",
            "--name",
            "9 lives",
            "-o",
            "unused",
        ],
        None,
    );
    assert_eq!(run.code, 2);
    assert!(
        run.stderr.contains("'9 lives' is not an identifier"),
        "{}",
        run.stderr
    );
    assert!(!std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("unused")
        .exists());
}

#[test]
fn usage_errors() {
    let run = fuzzy(
        &["codegen", "quad-demo/controllers/t1_fpd.fz", "--lang", "c"],
        None,
    );
    assert_eq!(run.code, 2, "-o or --check is required: {}", run.stderr);
    let run = fuzzy(
        &[
            "codegen",
            "quad-demo/controllers/t1_fpd.fz",
            "--lang",
            "fortran",
            "--check",
        ],
        None,
    );
    assert_eq!(run.code, 2);
    assert!(
        run.stderr.contains("unknown language 'fortran'"),
        "{}",
        run.stderr
    );
    let run = fuzzy(
        &[
            "codegen",
            "quad-demo/controllers/t1_fpd.fz",
            "--lang",
            "c",
            "--name",
            "9lives",
            "--check",
        ],
        None,
    );
    assert_eq!(run.code, 2);
    assert!(run.stderr.contains("not an identifier"), "{}", run.stderr);
}

#[test]
fn check_covers_both_bisectors() {
    for lang in ["c", "rust"] {
        assert_check(
            "tests/data/cli/codegen_bisector.fz",
            lang,
            "3000",
            &[],
            "3000 points, 6000 of 6000 values bit for bit",
        );
    }
}
