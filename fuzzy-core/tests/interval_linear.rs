//! Interval linear consequents of IT2 Takagi-Sugeno outputs at hand-derived points, their
//! validation, and batch = scalar on a system with them.

use fuzzy_core::*;

fn constant_grades(upper: f64, lower: f64) -> IntervalMf {
    IntervalMf::new(
        Mf::constant(upper).expect("grade in [0, 1]"),
        Mf::constant(lower).expect("grade in [0, 1]"),
    )
    .expect("lower below upper")
}

fn linear(coefficient: f64, constant: f64) -> Linear {
    Linear {
        coefficients: vec![coefficient],
        constant,
    }
}

/// Input x in [-3, 3] with terms A (grades [0.5, 1] everywhere) and B ([0.25, 0.5]);
/// output y with L = [x, 2x + 1] and Z = [0, 0]; rules `if x is A then y is L`, `if x
/// is B then y is Z`.
fn system(reducer: TypeReducer) -> System {
    let mut system = System::new("interval-linear", SystemType::Interval2);
    let x = system
        .add_input(
            Input::new("x", -3.0, 3.0)
                .with_term("A", constant_grades(1.0, 0.5))
                .with_term("B", constant_grades(0.5, 0.25)),
        )
        .expect("valid input");
    let mut output = Output::sugeno("y", -10.0, 10.0)
        .with_term(
            "L",
            OutputSet::IntervalLinear(IntervalLinear {
                lower: linear(1.0, 0.0),
                upper: linear(2.0, 1.0),
            }),
        )
        .with_constant("Z", 0.0);
    output.reducer = reducer;
    let y = system.add_output(output).expect("valid output");
    system
        .add_block(RuleBlock {
            and: TNorm::Product,
            rules: vec![
                Rule::new(
                    Antecedent::is(x, TermId(0)),
                    vec![Consequent::new(y, TermId(0))],
                ),
                Rule::new(
                    Antecedent::is(x, TermId(1)),
                    vec![Consequent::new(y, TermId(1))],
                ),
            ],
            ..RuleBlock::default()
        })
        .expect("valid rules");
    system
}

fn eval(reducer: TypeReducer, x: f64) -> Reduced {
    let plan = system(reducer).compile().expect("valid system");
    let mut scratch = Scratch::new(&plan);
    let mut out = [0.0];
    plan.eval(&[x], &mut scratch, &mut out);
    let reduced = scratch.reduced(0);
    assert_eq!(out[0], reduced.y);
    reduced
}

#[test]
fn the_consequent_is_the_interval_between_the_two_functions() {
    let l = IntervalLinear {
        lower: linear(1.0, 0.0),
        upper: linear(2.0, 1.0),
    };
    assert_eq!(l.eval(&[1.0]), Interval::new(1.0, 3.0));
    assert_eq!(l.eval(&[-1.0]), Interval::new(-1.0, -1.0));
    // The functions cross at x = -1: beyond, 2x + 1 is the lower end.
    assert_eq!(l.eval(&[-2.0]), Interval::new(-3.0, -2.0));
}

#[test]
fn karnik_mendel_at_hand_derived_points() {
    // x = 1: L = [1, 3], Z = [0, 0], firing A = [0.5, 1], B = [0.25, 0.5].
    // y_l: left ends 0 (Z), 1 (L); min over switch points is Z upper, L lower:
    //      (0 * 0.5 + 1 * 0.5) / (0.5 + 0.5) = 0.5.
    // y_r: right ends 0 (Z), 3 (L); max is Z lower, L upper: 3 / 1.25 = 2.4.
    for reducer in [
        TypeReducer::KarnikMendel,
        TypeReducer::Ekm,
        TypeReducer::Exact,
    ] {
        let r = eval(reducer, 1.0);
        assert!((r.y_l - 0.5).abs() < 1e-12, "{reducer:?}: {r:?}");
        assert!((r.y_r - 2.4).abs() < 1e-12, "{reducer:?}: {r:?}");
        assert!((r.y - 1.45).abs() < 1e-12, "{reducer:?}: {r:?}");
        // x = -2: L = [-3, -2] (ends swapped), y_l = -3 * 1 / (1 + 0.25) = -2.4,
        // y_r = -2 * 0.5 / (0.5 + 0.5) = -1.
        let r = eval(reducer, -2.0);
        assert!((r.y_l + 2.4).abs() < 1e-12, "{reducer:?}: {r:?}");
        assert!((r.y_r + 1.0).abs() < 1e-12, "{reducer:?}: {r:?}");
        assert!((r.y + 1.7).abs() < 1e-12, "{reducer:?}: {r:?}");
    }
}

#[test]
fn nie_tan_uses_the_midpoints() {
    // x = -2: mid(L) = -2.5, weights lower + upper: 1.5 (A) and 0.75 (B).
    let r = eval(TypeReducer::NieTan, -2.0);
    assert!((r.y - (-2.5 * 1.5) / 2.25).abs() < 1e-12, "{r:?}");
    // x = 1: mid(L) = 2.
    let r = eval(TypeReducer::NieTan, 1.0);
    assert!((r.y - (2.0 * 1.5) / 2.25).abs() < 1e-12, "{r:?}");
}

#[test]
fn batch_equals_scalar_bit_for_bit() {
    for reducer in TypeReducer::ALL {
        let plan = system(reducer).compile().expect("valid system");
        let mut xs: Vec<f64> = (0..37).map(|i| -3.5 + 7.0 * f64::from(i) / 36.0).collect();
        // A NaN point amid the others: refused before inference, in batch too (the
        // consequents there would be NaN).
        xs[5] = f64::NAN;
        let mut batch = vec![0.0; xs.len()];
        let mut batch_scratch = BatchScratch::new(&plan);
        plan.eval_batch(&[&xs], &mut batch_scratch, &mut [&mut batch])
            .expect("columns of equal length");
        let mut scratch = Scratch::new(&plan);
        for (x, b) in xs.iter().zip(&batch) {
            let mut out = [0.0];
            plan.eval(&[*x], &mut scratch, &mut out);
            assert_eq!(out[0].to_bits(), b.to_bits(), "{reducer:?} at {x}");
        }
    }
}

#[test]
fn validation_names_the_term() {
    let bad = |set: OutputSet, kind: SystemType| {
        let mut system = System::new("bad", kind);
        system
            .add_input(Input::new("x", 0.0, 1.0).with_term("A", constant_grades(1.0, 1.0)))
            .expect("valid input");
        system
            .add_output(Output::sugeno("y", 0.0, 1.0).with_term("L", set))
            .expect_err("refused")
            .to_string()
    };
    let two = IntervalLinear {
        lower: Linear {
            coefficients: vec![1.0, 2.0],
            constant: 0.0,
        },
        upper: linear(1.0, 0.0),
    };
    let message = bad(OutputSet::IntervalLinear(two), SystemType::Interval2);
    assert!(
        message.contains("term 'L'") && message.contains("2 coefficients for 1 inputs"),
        "{message}"
    );
    let infinite = IntervalLinear {
        lower: linear(1.0, 0.0),
        upper: linear(f64::INFINITY, 0.0),
    };
    let message = bad(OutputSet::IntervalLinear(infinite), SystemType::Interval2);
    assert!(message.contains("non-finite"), "{message}");
    let fine = IntervalLinear {
        lower: linear(1.0, 0.0),
        upper: linear(1.0, 1.0),
    };
    let message = bad(OutputSet::IntervalLinear(fine), SystemType::Type1);
    assert!(message.contains("type-1"), "{message}");
}

#[cfg(feature = "serde")]
#[test]
fn serde_round_trips() {
    let system = system(TypeReducer::KarnikMendel);
    let text = serde_json::to_string(&system).expect("serializable");
    assert!(text.contains("IntervalLinear"), "{text}");
    let back: System = serde_json::from_str(&text).expect("deserializable");
    assert_eq!(back, system);
    back.validate().expect("still valid");
}
