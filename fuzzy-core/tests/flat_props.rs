//! The flat route of type-1 systems equals the dense route and the general inference
//! (recording) bit for bit:
//! outputs, errors, reductions and the `previous` policy's state, on random systems of the
//! class it serves (hedged and negated terms included) and their near misses (`not` over a
//! fold, mixed norms), with
//! triangles, trapezoids, shoulders, Gaussians, bells, sigmoids and other shapes, constant
//! and linear consequents of every length, weights, thresholds, and every input and output
//! policy.

#[path = "common_rng.rs"]
mod common_rng;

use common_rng::Rng;
use fuzzy_core::formula::{BinaryOp, Var};
use fuzzy_core::*;
use proptest::prelude::*;

fn random_term(rng: &mut Rng, peak: f64) -> Mf {
    let (left, right) = (rng.range(0.05, 0.8), rng.range(0.05, 0.8));
    let mf = match rng.below(9) {
        0 | 1 => Mf::triangle(peak - left, peak, peak + right),
        2 => Mf::trapezoid(
            peak - 0.1 - left,
            peak - 0.1,
            peak + 0.1,
            peak + 0.1 + right,
        ),
        3 => Mf::trapezoid(f64::NEG_INFINITY, peak - 0.1, peak, peak + right),
        4 => Mf::gaussian(peak, rng.range(0.05, 0.5)),
        5 => Mf::bell(peak, rng.range(0.1, 0.6), rng.range(0.5, 4.0)),
        6 => Mf::sigmoid(peak, rng.range(-12.0, 12.0)),
        7 => Mf::s_shape(peak - left, peak + right),
        _ => Mf::pi_shape(
            peak - 0.05 - left,
            peak - 0.05,
            peak + 0.05,
            peak + 0.05 + right,
        ),
    }
    .expect("valid parameters");
    if rng.chance(0.2) {
        mf.with_height(rng.range(0.3, 1.0))
            .expect("height in [0, 1]")
    } else {
        mf
    }
}

/// A fold of one norm over 1 to 4 terms (some hedged or negated), or (sometimes) a near
/// miss: `not` or a mixed norm over a fold.
fn random_antecedent(rng: &mut Rng, inputs: &[(InputId, usize)]) -> Antecedent {
    let leaf = |rng: &mut Rng| {
        let (input, n_terms) = inputs[rng.below(inputs.len())];
        let term = TermId(rng.below(n_terms));
        match rng.below(8) {
            0 => {
                let hedges = (0..1 + rng.below(2))
                    .map(|_| rng.pick(&Hedge::ALL))
                    .collect();
                Antecedent::is_hedged(input, term, hedges)
            }
            1 => Antecedent::is(input, term).not(),
            _ => Antecedent::is(input, term),
        }
    };
    let n = 1 + rng.below(4);
    let or = rng.chance(0.3);
    let mut antecedent = leaf(rng);
    for _ in 1..n {
        antecedent = if or {
            antecedent.or(leaf(rng))
        } else {
            antecedent.and(leaf(rng))
        };
    }
    match rng.below(12) {
        0 => antecedent.not(),
        1 => antecedent.and(leaf(rng).or(leaf(rng))),
        _ => antecedent,
    }
}

fn random_system(seed: u64) -> Option<System> {
    let mut rng = Rng(seed);
    let mut system = System::new("flat", SystemType::Type1);
    system.nan_input = rng.pick(&[NanInput::Propagate, NanInput::Error]);
    let mut inputs = Vec::new();
    // Up to 5 inputs: linear consequents of 1 to 4 coefficients are unrolled, 5 not.
    let n_inputs = 1 + rng.below(5);
    for i in 0..n_inputs {
        let n_terms = 1 + rng.below(5);
        let mut input = Input::new(format!("x{i}"), -1.0, 1.0).with_out_of_range(rng.pick(&[
            OutOfRange::AsIs,
            OutOfRange::Clamp,
            OutOfRange::Error,
        ]));
        for t in 0..n_terms {
            let peak = rng.range(-1.0, 1.0);
            input = input.with_term(
                format!("t{t}"),
                IntervalMf::from_type1(random_term(&mut rng, peak)),
            );
        }
        inputs.push((system.add_input(input).ok()?, n_terms));
    }
    let mut outputs = Vec::new();
    for o in 0..1 + rng.below(2) {
        let mut output = random_output(&mut rng, o, n_inputs)?;
        output.no_fire = rng.pick(&[
            NoFire::Nan,
            NoFire::MidRange,
            NoFire::Value(0.25),
            NoFire::Previous,
            NoFire::Error,
        ]);
        output.lock_range = rng.chance(0.3);
        let n_terms = output.terms().len();
        outputs.push((system.add_output(output).ok()?, n_terms));
    }
    let activation = if rng.chance(0.7) {
        Activation::General
    } else {
        Activation::Threshold {
            comparison: rng.pick(&[
                Comparison::Less,
                Comparison::Equal,
                Comparison::NotEqual,
                Comparison::GreaterOrEqual,
                Comparison::Greater,
            ]),
            threshold: rng.pick(&[0.0, 0.2, 0.5]),
        }
    };
    let mut block = RuleBlock {
        and: rng.pick(&TNorm::ALL),
        or: rng.pick(&SNorm::ALL),
        activation,
        ..RuleBlock::default()
    };
    for _ in 0..1 + rng.below(10) {
        let then = outputs
            .iter()
            .map(|&(output, n)| {
                let mut consequent = Consequent::new(output, TermId(rng.below(n)));
                if rng.chance(0.1) {
                    consequent.hedges = vec![rng.pick(&Hedge::ALL)];
                }
                consequent
            })
            .collect();
        let mut rule = Rule::new(random_antecedent(&mut rng, &inputs), then);
        if rng.chance(0.3) {
            rule = rule.with_weight(rng.unit());
        }
        block.rules.push(rule);
    }
    system.add_block(block).ok()?;
    Some(system)
}

/// An output of any kind: Sugeno (constants, linear, both; averaged, summed or grouped),
/// formulas (reading an input, the degree and the output before), Mamdani (sampled or in
/// closed form, every defuzzifier), Tsukamoto.
fn random_output(rng: &mut Rng, o: usize, n_inputs: usize) -> Option<Output> {
    let name = format!("y{o}");
    let n_terms = 1 + rng.below(4);
    let mut output = match rng.below(8) {
        0..=3 => {
            let mut output = Output::sugeno(name, -1.0, 1.0);
            // Constants, linear consequents, or both.
            let linear_share = rng.pick(&[0.0, 0.5, 1.0]);
            for t in 0..n_terms {
                let set = if rng.chance(linear_share) {
                    OutputSet::Linear(Linear {
                        coefficients: (0..n_inputs).map(|_| rng.range(-1e3, 1e3)).collect(),
                        constant: rng.range(-0.5, 0.5),
                    })
                } else {
                    OutputSet::Constant(Interval::point(rng.range(-1.0, 1.0)))
                };
                output = output.with_term(format!("t{t}"), set);
            }
            if rng.chance(0.3) {
                output.defuzzifier = Defuzzifier::WeightedSum;
            }
            if rng.chance(0.15) {
                output.aggregation = Some(rng.pick(&SNorm::ALL));
            }
            output
        }
        4 => {
            // (x0 + y0) * degree, or x0 - degree for the first output.
            let read = if o > 0 { Var::Output(0) } else { Var::Degree };
            let expr = Expr::Binary(
                rng.pick(&[BinaryOp::Mul, BinaryOp::Sub, BinaryOp::Add]),
                Box::new(Expr::Binary(
                    BinaryOp::Add,
                    Box::new(Expr::Var(Var::Input(0))),
                    Box::new(Expr::Var(read)),
                )),
                Box::new(Expr::Var(Var::Degree)),
            );
            Output::sugeno(name, -1.0, 1.0)
                .with_term("f", OutputSet::Formula(Formula::new(expr).ok()?))
                .with_constant("c", rng.range(-1.0, 1.0))
        }
        5 => {
            let mut output = Output::new(name, 0.0, 10.0);
            for t in 0..n_terms {
                let ramp = if rng.chance(0.5) {
                    Mf::ramp(0.0, 10.0)
                } else {
                    Mf::ramp(10.0, 0.0)
                };
                output = output.with_set(format!("t{t}"), IntervalMf::from_type1(ramp.ok()?));
            }
            output.defuzzifier = Defuzzifier::WeightedAverage;
            output.aggregation = None;
            output
        }
        _ => {
            let mut output = Output::new(name, -1.0, 1.0);
            for t in 0..n_terms {
                let c = rng.range(-1.0, 1.0);
                let set = Mf::triangle(c - 0.4, c, c + 0.4).ok()?;
                output = output.with_set(format!("t{t}"), IntervalMf::from_type1(set));
            }
            output.defuzzifier = rng.pick(&[
                Defuzzifier::Centroid,
                Defuzzifier::Bisector,
                Defuzzifier::MeanOfMaximum,
                Defuzzifier::SmallestOfMaximum,
                Defuzzifier::LargestOfMaximum,
            ]);
            output.aggregation = Some(rng.pick(&[SNorm::Maximum, SNorm::BoundedSum]));
            output.integration = if rng.chance(0.3) {
                Integration::Exact { fallback: 101 }
            } else {
                Integration::Sampled {
                    resolution: 21 + rng.below(40),
                    points: rng.pick(&[SamplePoints::Midpoints, SamplePoints::Endpoints]),
                }
            };
            output
        }
    };
    output.lock_range = rng.chance(0.3);
    Some(output)
}

fn random_point(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| match rng.below(24) {
            0 => f64::NAN,
            1 => rng.pick(&[f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300]),
            2 => rng.range(-3.0, 3.0),
            3 => rng.pick(&[-1.0, -0.5, 0.0, -0.0, 0.5, 1.0]),
            _ => rng.range(-1.0, 1.0),
        })
        .collect()
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn flat_equals_dense(seed in any::<u64>(), n in 1usize..30) {
        let Some(system) = random_system(seed) else { return Ok(()) };
        let Ok(flat) = system.compile() else { return Ok(()) };
        let mut dense = flat.clone();
        dense.set_sparse(false);
        let (mut s_flat, mut s_dense) = (Scratch::new(&flat), Scratch::new(&dense));
        // Recording takes the general inference, not the output kernels the others share.
        let mut s_general = Scratch::new(&dense);
        s_general.set_recording(true);
        let (mut a, mut b) = (vec![0.0; flat.n_outputs()], vec![0.0; flat.n_outputs()]);
        let mut c = vec![0.0; flat.n_outputs()];
        let mut rng = Rng(seed ^ 0xa5a5);
        for k in 0..n {
            let point = random_point(&mut rng, flat.n_inputs());
            // `eval` and `try_eval` alternate, so both entries are compared.
            if k % 2 == 0 {
                flat.eval(&point, &mut s_flat, &mut a);
                dense.eval(&point, &mut s_dense, &mut b);
                dense.eval(&point, &mut s_general, &mut c);
            } else {
                let (ra, rb, rc) = (
                    flat.try_eval(&point, &mut s_flat, &mut a),
                    dense.try_eval(&point, &mut s_dense, &mut b),
                    dense.try_eval(&point, &mut s_general, &mut c),
                );
                prop_assert_eq!(&ra, &rb, "at {:?}", point);
                prop_assert_eq!(&ra, &rc, "at {:?}", point);
            }
            for o in 0..a.len() {
                prop_assert!(same(a[o], b[o]), "output {} at {:?}: {} vs dense {}", o, point, a[o], b[o]);
                prop_assert!(same(a[o], c[o]), "output {} at {:?}: {} vs general {}", o, point, a[o], c[o]);
                let (r, q) = (s_flat.reduced(o), s_dense.reduced(o));
                prop_assert!(same(r.y, q.y), "reduced {} at {:?}: {:?} vs {:?}", o, point, r, q);
            }
        }
    }
}

/// The generator builds most of its systems (a property over systems that never build
/// would pass without testing anything).
#[test]
fn most_random_systems_build() {
    let built = (0..500)
        .filter(|&seed| random_system(seed).is_some())
        .count();
    assert!(built > 400, "{built} of 500 random systems build");
}
