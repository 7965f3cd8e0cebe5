//! The importers' warnings (renamed duplicate term names of `.fll` and `.fis` files) reach
//! stderr, rendered with the file's line, in `check`, `eval`, `convert` and `explain`;
//! stdout is unchanged.

mod cli_support;

use cli_support::{data, fuzzy, golden, temp_path};

/// The warning of `duplicate_terms.fll`, as every command prints it.
const FLL_WARNING: &str = "\
warning: output 'y': duplicate term name 'c' renamed 'c_2'; rules naming 'c' use the first (as fuzzylite does)
  --> tests/data/cli/duplicate_terms.fll:17:9
   |
17 |   term: c Constant 0.800
   |         ^^^^^^^^^^^^^^^^
16 |   term: c Constant 0.200
   |         ---------------- the first term of that name
";

#[test]
fn check_prints_and_counts_the_importers_warnings() {
    let run = fuzzy(
        &[
            "check",
            &data("duplicate_terms.fll"),
            &data("duplicate_terms.fis"),
        ],
        None,
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.starts_with(FLL_WARNING), "{}", run.stderr);
    golden("check_import_warnings.stderr", &run.stderr);
    // The .fll rules name 'c', which is the first term: the renamed one is unused (a lint).
    assert_eq!(
        run.stdout,
        "tests/data/cli/duplicate_terms.fll: ok, 1 input, 1 output, 2 rules, 2 warnings\n\
         tests/data/cli/duplicate_terms.fis: ok, 1 input, 1 output, 2 rules, 1 warning\n"
    );
}

#[test]
fn eval_prints_them_before_the_outputs() {
    let run = fuzzy(&["eval", &data("duplicate_terms.fll")], Some("x\n0.25\n"));
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.stderr, FLL_WARNING);
    // Both rules conclude the first 'c' (0.2), as fuzzylite reads them.
    assert_eq!(run.stdout, "y\n0.2\n");
    let run = fuzzy(&["eval", &data("duplicate_terms.fis")], Some("x\n0.5\n"));
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.starts_with(
            "warning: output 'y': duplicate term name 'c' renamed 'c_2' (rules refer to terms by index)\n  \
             --> tests/data/cli/duplicate_terms.fis:26:5\n"
        ),
        "{}",
        run.stderr
    );
    // By index: 0.5 * 0.2 + 0.5 * 0.8.
    assert_eq!(run.stdout, "y\n0.5\n");
}

#[test]
fn convert_and_explain_print_them_too() {
    let out = temp_path("duplicate_terms.json");
    let out = out.to_str().expect("a UTF-8 temporary path");
    let run = fuzzy(
        &["convert", &data("duplicate_terms.fll"), "--output", out],
        None,
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.stderr, format!("{FLL_WARNING}wrote {out}\n"));
    // The converted file has unique names: no warnings from it.
    let run = fuzzy(&["check", out], None);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        !run.stderr.contains("duplicate term name"),
        "{}",
        run.stderr
    );

    let run = fuzzy(
        &["explain", &data("duplicate_terms.fll"), "--at", "x=0.25"],
        None,
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.stderr, FLL_WARNING);
    assert!(
        run.stdout.contains("crisp output y = 0.2"),
        "{}",
        run.stdout
    );
}

#[test]
fn files_without_duplicates_print_no_warnings() {
    let run = fuzzy(&["eval", &data("t1_fpd.json")], Some("E,dE\n0,0\n"));
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.stderr, "");
}
