//! The paper scenario's metrics pinned by a golden CSV: every flight of `quad-demo paper`
//! (5 families x hand-set and tuned gains x unlimited and capped rotors x both attitude
//! inversions, 40 s each) must give the RMSEs and divergence times of
//! `tests/data/table3_golden.csv` within a relative tolerance of 1e-9, so that an
//! unintended change in the model, a controller or the fuzzy engine shows here.
//!
//! The golden file is `quad_demo::study::paper::csv` of the shipped setup, the same text as
//! the `table3.csv` that `cargo run --release -p quad-demo -- paper` writes. To accept an
//! intended change, rewrite it with
//! `UPDATE_GOLDENS=1 cargo test -p quad-demo --test golden` and review the diff.

use std::path::Path;

use quad_demo::study::{paper, Setup};

/// Largest accepted `|got - expected| / max(|got|, |expected|)`. Results are bit-identical
/// across optimisation levels (Rust does not contract or reorder floating-point
/// operations), so any difference means the arithmetic changed; 1e-9 leaves room for a
/// reordering of sums in the engine, not for a change of model or controller.
const RELATIVE_TOLERANCE: f64 = 1e-9;

/// Columns that name a flight rather than measure it.
const N_KEY_COLUMNS: usize = 4;

#[test]
fn paper_scenario_matches_the_golden_csv() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/table3_golden.csv");
    let got = paper::csv(&paper::simulate(&Setup::shipped().unwrap()));
    if std::env::var_os("UPDATE_GOLDENS").is_some() {
        std::fs::write(&path, &got).unwrap();
        eprintln!("rewrote {}: review the diff", path.display());
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {} ({e}); create it with UPDATE_GOLDENS=1",
            path.display()
        )
    });
    let mismatches = compare(&expected, &got);
    assert!(
        mismatches.is_empty(),
        "{} value(s) differ from {} (relative tolerance {RELATIVE_TOLERANCE:e}):\n{}",
        mismatches.len(),
        path.display(),
        mismatches.join("\n")
    );
}

/// One line per difference: the flight, the column, expected, got and the difference.
fn compare(expected: &str, got: &str) -> Vec<String> {
    let (mut expected, mut got) = (expected.lines(), got.lines());
    let header = expected.next().unwrap_or_default();
    assert_eq!(got.next().unwrap_or_default(), header, "CSV header changed");
    let columns: Vec<&str> = header.split(',').collect();
    let (expected, got): (Vec<&str>, Vec<&str>) = (expected.collect(), got.collect());
    assert_eq!(got.len(), expected.len(), "number of flights changed");
    let mut mismatches = Vec::new();
    for (e_line, g_line) in expected.iter().zip(&got) {
        let e: Vec<&str> = e_line.split(',').collect();
        let g: Vec<&str> = g_line.split(',').collect();
        assert_eq!(e.len(), columns.len(), "golden line '{e_line}'");
        assert_eq!(g.len(), columns.len(), "computed line '{g_line}'");
        let flight = e[..N_KEY_COLUMNS].join(" ");
        assert_eq!(g[..N_KEY_COLUMNS].join(" "), flight, "flights out of order");
        for ((column, e), g) in columns.iter().zip(&e).zip(&g).skip(N_KEY_COLUMNS) {
            if let Some(difference) = differs(e, g) {
                mismatches.push(format!(
                    "  {flight}, {column}: expected {e:?}, got {g:?} ({difference})"
                ));
            }
        }
    }
    mismatches
}

/// `None` when two cells agree: both empty (no divergence, no paper value), both NaN, or
/// numbers within the tolerance; otherwise what differs.
fn differs(expected: &str, got: &str) -> Option<String> {
    if expected == got {
        return None;
    }
    let (Ok(e), Ok(g)) = (expected.parse::<f64>(), got.parse::<f64>()) else {
        return Some(String::from("one is empty or not a number"));
    };
    if e.is_nan() && g.is_nan() {
        return None;
    }
    let relative = (g - e).abs() / e.abs().max(g.abs());
    (relative.is_nan() || relative > RELATIVE_TOLERANCE)
        .then(|| format!("relative difference {relative:.3e}"))
}

#[test]
fn the_comparison_flags_what_it_should() {
    let header = "gains,actuators,inversion,controller,rmse_x,diverged_at";
    let golden = format!("{header}\ntuned,capped,eq24,pid,0.25,\n");
    assert!(compare(&golden, &golden).is_empty());
    let close = format!("{header}\ntuned,capped,eq24,pid,0.2500000000001,\n");
    assert!(compare(&golden, &close).is_empty());
    let off = format!("{header}\ntuned,capped,eq24,pid,0.2500001,\n");
    let mismatches = compare(&golden, &off);
    assert_eq!(mismatches.len(), 1);
    assert!(mismatches[0].contains("rmse_x"), "{mismatches:?}");
    let diverged = format!("{header}\ntuned,capped,eq24,pid,0.25,6.13\n");
    assert_eq!(compare(&golden, &diverged).len(), 1);
}
