//! Every `.t2fis` example of the IT2-FLS toolbox imports (but the two with interval
//! linear consequents, which the engine lacks), evaluates, and agrees with a brute-force
//! computation of the toolbox's own semantics.

mod import_common;

use fuzzy_core::{Interval, OutputSet, Scratch, SystemType, TypeReducer};
use fuzzy_dsl::t2fis;
use import_common::{corpus, files, name, points};

#[allow(clippy::result_large_err)] // a test helper returning the importer's own error
fn read(file: &str) -> Result<fuzzy_core::System, fuzzy_dsl::Diagnostic> {
    let source = std::fs::read_to_string(corpus().join("t2tb").join(file)).unwrap();
    t2fis::read(&source, file)
}

#[test]
fn every_example_imports_but_the_interval_linear_ones() {
    let mut imported = Vec::new();
    for path in files(&corpus().join("t2tb"), "t2fis") {
        let file = name(&path);
        match read(&file) {
            Ok(system) => {
                assert_eq!(system.kind(), SystemType::Interval2, "{file}");
                imported.push(file);
            }
            Err(d) => {
                // FIXME(engine): interval linear consequents (two linear functions).
                assert!(
                    ["ExampleFiles_WuTest2.t2fis", "ExampleFiles_test5.t2fis"]
                        .contains(&file.as_str()),
                    "{d}"
                );
                assert!(d.message.contains("interval linear consequents"), "{d}");
            }
        }
    }
    assert_eq!(imported.len(), 9, "{imported:?}");
}

#[test]
fn reducers_are_named_as_in_the_files() {
    let reducer = |file: &str| read(file).unwrap().outputs()[0].reducer;
    assert_eq!(
        reducer("ExampleFiles_test.t2fis"),
        TypeReducer::KarnikMendel
    );
    assert_eq!(
        reducer("3_2_ControlSystemsExample_IT2_FPID.t2fis"),
        TypeReducer::KarnikMendel
    );
    assert_eq!(
        reducer("ExampleFiles_BMM_FPID.t2fis"),
        TypeReducer::Bmm { m: 0.9, n: 0.3 }
    );
    assert_eq!(reducer("ExampleFiles_test2.t2fis"), TypeReducer::NieTan);
}

#[test]
fn heights_and_interval_constants_are_read() {
    let system = read("3_2_ControlSystemsExample_IT2_FPID.t2fis").unwrap();
    let term = &system.inputs()[0].terms()[0];
    // MF1U [-1.8 -1 0 1], MF1L [-1.6 -1 0 0.3]: at the peak, [0.3, 1].
    assert_eq!(term.mf.eval(-1.0), Interval::new(0.3, 1.0));
    let system = read("ExampleFiles_test.t2fis").unwrap();
    assert_eq!(
        system.outputs()[0].terms()[0].set,
        OutputSet::Constant(Interval::new(-1.0, -0.9))
    );
}

/// The toolbox's evalt2 for a Sugeno system with interval constants: product firing
/// intervals, then y = (y_l + y_r) / 2 with the exact (brute-force) Karnik-Mendel ends.
fn brute_force(system: &fuzzy_core::System, x: &[f64]) -> f64 {
    let block = &system.blocks()[0];
    let mut firing = Vec::new();
    let mut consequents = Vec::new();
    for rule in &block.rules {
        let mut leaves = Vec::new();
        let mut stack = vec![&rule.antecedent];
        while let Some(a) = stack.pop() {
            match a {
                fuzzy_core::Antecedent::And(p, q) => stack.extend([p.as_ref(), q.as_ref()]),
                fuzzy_core::Antecedent::Is {
                    input,
                    term,
                    hedges,
                } if hedges.is_empty() => leaves.push((*input, *term)),
                other => panic!("unexpected condition {other:?}"),
            }
        }
        let (mut lo, mut hi) = (1.0, 1.0);
        for (input, term) in leaves {
            let g = system.inputs()[input.0].terms()[term.0].mf.eval(x[input.0]);
            lo *= g.lower;
            hi *= g.upper;
        }
        firing.push((lo, hi));
        let OutputSet::Constant(c) = system.outputs()[0].terms()[rule.consequents[0].term.0].set
        else {
            panic!("constant consequents")
        };
        consequents.push(c);
    }
    let n = firing.len();
    let (mut y_l, mut y_r) = (f64::INFINITY, f64::NEG_INFINITY);
    for mask in 0..(1u32 << n) {
        let (mut sw, mut swl, mut swr) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let w = if mask & (1 << k) != 0 {
                firing[k].1
            } else {
                firing[k].0
            };
            sw += w;
            swl += w * consequents[k].lower;
            swr += w * consequents[k].upper;
        }
        if sw > 0.0 {
            y_l = y_l.min(swl / sw);
            y_r = y_r.max(swr / sw);
        }
    }
    0.5 * (y_l + y_r)
}

#[test]
fn karnik_mendel_examples_agree_with_brute_force() {
    for file in [
        "ExampleFiles_test.t2fis",
        "ExampleFiles_WuTest.t2fis",
        "3_2_ControlSystemsExample_IT2_FPID.t2fis",
    ] {
        let system = read(file).unwrap();
        let plan = system.compile().unwrap();
        let mut scratch = Scratch::new(&plan);
        let mut out = [0.0];
        for p in points(&system, 100, 7) {
            plan.eval(&p, &mut scratch, &mut out);
            let expected = brute_force(&system, &p);
            assert!(
                (out[0] - expected).abs() < 1e-9,
                "{file} at {p:?}: {} != {expected}",
                out[0]
            );
        }
    }
}

#[test]
fn every_imported_example_evaluates_to_finite_outputs_where_a_rule_fires() {
    for path in files(&corpus().join("t2tb"), "t2fis") {
        let file = name(&path);
        let Ok(system) = read(&file) else { continue };
        let plan = system.compile().unwrap_or_else(|e| panic!("{file}: {e}"));
        let mut scratch = Scratch::new(&plan);
        scratch.set_recording(true);
        let mut out = vec![0.0; plan.n_outputs()];
        for p in points(&system, 50, 11) {
            plan.eval(&p, &mut scratch, &mut out);
            // NaN exactly where no rule fires (0 / 0 in the toolbox too).
            let fired = (0..plan.n_rules()).any(|r| scratch.firing(r).upper > 0.0);
            assert!(
                out.iter().all(|y| y.is_finite() == fired),
                "{file} at {p:?}: {out:?}"
            );
        }
    }
}
