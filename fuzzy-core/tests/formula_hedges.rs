//! Formula consequents and hedged Sugeno/Tsukamoto strengths: values by hand, and batch
//! evaluation equal to point-by-point evaluation, bit for bit.

use fuzzy_core::formula::{BinaryOp, Function, Var};
use fuzzy_core::{
    Antecedent, BatchScratch, Consequent, Expr, Formula, Hedge, Input, IntervalMf, Mf, Output,
    OutputId, OutputSet, Rule, RuleBlock, Scratch, System, SystemType, TermId,
};

fn var(v: Var) -> Box<Expr> {
    Box::new(Expr::Var(v))
}

/// Input `x` in [0, 10] with low/high ramps; output `y` Sugeno with constants 2 and 8, the
/// second rule concluding `very high`; output `z` a formula `fabs(y - x) * degree`.
fn system() -> System {
    let mut system = System::new("t", SystemType::Type1);
    system
        .add_input(
            Input::new("x", 0.0, 10.0)
                .with_term("low", IntervalMf::from_type1(Mf::ramp(10.0, 0.0).unwrap()))
                .with_term("high", IntervalMf::from_type1(Mf::ramp(0.0, 10.0).unwrap())),
        )
        .unwrap();
    system
        .add_output(
            Output::sugeno("y", 0.0, 10.0)
                .with_constant("a", 2.0)
                .with_constant("b", 8.0),
        )
        .unwrap();
    let formula = Formula::new(Expr::Binary(
        BinaryOp::Mul,
        Box::new(Expr::Call(
            Function::Fabs,
            vec![Expr::Binary(
                BinaryOp::Sub,
                var(Var::Output(0)),
                var(Var::Input(0)),
            )],
        )),
        var(Var::Degree),
    ))
    .unwrap();
    system
        .add_output(Output::sugeno("z", -100.0, 100.0).with_term("f", OutputSet::Formula(formula)))
        .unwrap();
    let low = Antecedent::is(fuzzy_core::InputId(0), TermId(0));
    let high = Antecedent::is(fuzzy_core::InputId(0), TermId(1));
    let mut hedged = Consequent::new(OutputId(0), TermId(1));
    hedged.hedges = vec![Hedge::Very];
    system
        .add_block(RuleBlock {
            rules: vec![
                Rule::new(low, vec![Consequent::new(OutputId(0), TermId(0))]),
                Rule::new(high, vec![hedged, Consequent::new(OutputId(1), TermId(0))]),
            ],
            ..RuleBlock::default()
        })
        .unwrap();
    system
}

#[test]
fn hand_values() {
    let plan = system().compile().unwrap();
    let mut scratch = Scratch::new(&plan);
    let mut out = [0.0; 2];
    plan.eval(&[4.0], &mut scratch, &mut out);
    // low = 0.6, high = 0.4, very high = 0.16: y = (0.6*2 + 0.16*8) / 0.76.
    let y = (0.6 * 2.0 + 0.16 * 8.0) / (0.6 + 0.16);
    assert!((out[0] - y).abs() < 1e-12, "{out:?}");
    // z reads this point's y (an earlier output) and the (unhedged) degree 0.4.
    let z = (y - 4.0f64).abs() * 0.4;
    assert!((out[1] - z).abs() < 1e-12, "{out:?}");
}

#[test]
fn batch_equals_scalar_bit_for_bit() {
    let plan = system().compile().unwrap();
    let xs: Vec<f64> = (0..200)
        .map(|k| -1.0 + 0.061 * k as f64)
        .chain([f64::NAN])
        .collect();
    let mut ys = vec![0.0; xs.len()];
    let mut zs = vec![0.0; xs.len()];
    let mut batch = BatchScratch::new(&plan);
    plan.eval_batch(&[&xs], &mut batch, &mut [&mut ys, &mut zs])
        .unwrap();
    let mut scratch = Scratch::new(&plan);
    for (k, &x) in xs.iter().enumerate() {
        let mut out = [0.0; 2];
        plan.eval(&[x], &mut scratch, &mut out);
        assert_eq!(out[0].to_bits(), ys[k].to_bits(), "y at {x}");
        assert_eq!(out[1].to_bits(), zs[k].to_bits(), "z at {x}");
    }
}

#[test]
fn hedged_output_without_formulas_uses_the_per_point_kernel_identically() {
    let mut system = system();
    // Only the hedged output: no formula reading outputs, so the lane path runs.
    let y_only = {
        let mut s = System::new("y", SystemType::Type1);
        s.add_input(system.inputs()[0].clone()).unwrap();
        s.add_output(system.outputs()[0].clone()).unwrap();
        let mut block = system.blocks()[0].clone();
        for rule in &mut block.rules {
            rule.consequents.retain(|c| c.output.0 == 0);
        }
        s.add_block(block).unwrap();
        s
    };
    system = y_only;
    let plan = system.compile().unwrap();
    let xs: Vec<f64> = (0..100).map(|k| 0.1 * k as f64).collect();
    let mut ys = vec![0.0; xs.len()];
    let mut batch = BatchScratch::new(&plan);
    plan.eval_batch(&[&xs], &mut batch, &mut [&mut ys]).unwrap();
    let mut scratch = Scratch::new(&plan);
    for (k, &x) in xs.iter().enumerate() {
        let mut out = [0.0];
        plan.eval(&[x], &mut scratch, &mut out);
        assert_eq!(out[0].to_bits(), ys[k].to_bits(), "y at {x}");
    }
}
