//! Sampled type-1 Mamdani outputs against a naive reference, bit for bit: every link's set
//! sampled on the whole grid, aggregated over the samples between its first and last
//! non-zero one with the norms' own `apply`, and defuzzified over the whole grid. This is
//! the arithmetic the plan's shortcuts (the centroid's window of fired samples, max-min and
//! max-product aggregation without NaN rules, dense plans where sparse activation would not
//! pay) must keep. Also fuzzylite's hybrid tipper: one at a time (recording or not, sparse
//! activation on or off) equals the batch and the reference.

#[path = "common_rng.rs"]
mod common_rng;
#[path = "common_systems.rs"]
mod common_systems;

use common_rng::Rng;
use fuzzy_core::batch::BatchScratch;
use fuzzy_core::*;
use proptest::prelude::*;

const INTEGRAL: [Defuzzifier; 5] = [
    Defuzzifier::Centroid,
    Defuzzifier::Bisector,
    Defuzzifier::MeanOfMaximum,
    Defuzzifier::SmallestOfMaximum,
    Defuzzifier::LargestOfMaximum,
];

/// A random type-1 function around `peak` of width about `width`.
fn random_mf(rng: &mut Rng, peak: f64, width: f64) -> Mf {
    let (l, r) = (width * rng.range(0.2, 1.0), width * rng.range(0.2, 1.0));
    let mf = match rng.below(5) {
        0 | 1 => Mf::triangle(peak - l, peak, peak + r),
        2 => Mf::trapezoid(peak - l, peak - 0.3 * l, peak + 0.3 * r, peak + r),
        3 => Mf::triangle(peak - l, peak - l, peak + r),
        _ => Mf::gaussian(peak, 0.5 * l),
    }
    .expect("valid parameters");
    if rng.chance(0.2) {
        mf.with_height(rng.range(0.3, 1.0))
            .expect("height in [0, 1]")
    } else {
        mf
    }
}

/// A random type-1 system with one sampled Mamdani output and random norms, defuzzifier,
/// sample points and resolution; `None` when it does not validate. With `fused`, the
/// family of the fused max-min/max-product centroid kernel (`plan/max_centroid.rs`): max
/// aggregation, the centroid over endpoints or midpoints, min or product implication, up
/// to 12 sets (more hedged ones) on grids up to 200 samples, in one or two blocks.
fn random_mamdani(seed: u64, fused: bool) -> Option<System> {
    let mut rng = Rng(seed);
    let mut system = System::new("mamdani", SystemType::Type1);
    let mut inputs = Vec::new();
    for i in 0..1 + rng.below(2) {
        let n_terms = 2 + rng.below(3);
        let mut input = Input::new(format!("x{i}"), -1.0, 1.0)
            .with_out_of_range(rng.pick(&[OutOfRange::AsIs, OutOfRange::Clamp]));
        for t in 0..n_terms {
            let peak = -1.0 + 2.0 * t as f64 / (n_terms - 1) as f64;
            let mf = random_mf(&mut rng, peak, 2.0 / (n_terms - 1) as f64);
            input = input.with_term(format!("t{t}"), IntervalMf::from_type1(mf));
        }
        inputs.push((system.add_input(input).ok()?, n_terms));
    }
    let n_sets = 2 + rng.below(if fused { 11 } else { 4 });
    let mut output = Output::new("y", -1.0, 1.0);
    for t in 0..n_sets {
        // Some sets reach beyond the range, some are narrow: windows at both ends.
        let peak = rng.range(-1.3, 1.3);
        let width = rng.range(0.1, 0.8);
        let mf = random_mf(&mut rng, peak, width);
        output = output.with_set(format!("s{t}"), IntervalMf::from_type1(mf));
    }
    output.integration = if fused {
        Integration::Sampled {
            // Whole blocks of 8 samples and a few past them.
            resolution: rng.pick(&[2, 7, 8, 9, 16, 17, 100, 101, 200]) + rng.below(3),
            points: rng.pick(&[SamplePoints::Midpoints, SamplePoints::Endpoints]),
        }
    } else {
        Integration::Sampled {
            resolution: 2 + rng.below(80),
            points: rng.pick(&[
                SamplePoints::Midpoints,
                SamplePoints::Endpoints,
                SamplePoints::Trapezoid,
            ]),
        }
    };
    output.defuzzifier = if fused || rng.chance(0.6) {
        Defuzzifier::Centroid
    } else {
        rng.pick(&INTEGRAL)
    };
    output.aggregation = Some(if fused || rng.chance(0.6) {
        SNorm::Maximum
    } else {
        rng.pick(&SNorm::ALL)
    });
    let y = system.add_output(output).ok()?;
    let implication = if fused || rng.chance(0.7) {
        rng.pick(&[TNorm::Minimum, TNorm::Product])
    } else {
        rng.pick(&TNorm::ALL)
    };
    let leaf = |rng: &mut Rng| {
        let (input, n) = inputs[rng.below(inputs.len())];
        Antecedent::is(input, TermId(rng.below(n)))
    };
    let mut rules = Vec::new();
    for _ in 0..1 + rng.below(if fused { 12 } else { 8 }) {
        let antecedent = match rng.below(4) {
            0 => leaf(&mut rng).or(leaf(&mut rng)),
            1 => leaf(&mut rng).not().and(leaf(&mut rng)),
            2 => leaf(&mut rng),
            _ => leaf(&mut rng).and(leaf(&mut rng)),
        };
        let mut consequent = Consequent::new(y, TermId(rng.below(n_sets)));
        if rng.chance(if fused { 0.25 } else { 0.15 }) {
            consequent.hedges = vec![rng.pick(&Hedge::ALL)];
        }
        let mut rule = Rule::new(antecedent, vec![consequent]);
        if rng.chance(0.3) {
            rule = rule.with_weight(rng.unit());
        }
        rules.push(rule);
    }
    // Two blocks of one implication: their links concluding one set merge.
    let second = if fused && rules.len() > 1 && rng.chance(0.5) {
        rules.split_off(rules.len() / 2)
    } else {
        Vec::new()
    };
    for rules in [rules, second]
        .into_iter()
        .filter(|rules| !rules.is_empty())
    {
        system
            .add_block(RuleBlock {
                and: rng.pick(&TNorm::ALL),
                or: rng.pick(&SNorm::ALL),
                implication,
                rules,
                ..RuleBlock::default()
            })
            .ok()?;
    }
    Some(system)
}

/// The naive sampled Mamdani value of output `output_idx` from the rules' type-1 firing
/// strengths (rules numbered over all blocks); NaN when no rule fired.
fn reference(system: &System, output_idx: usize, firing: &[f64]) -> f64 {
    let output = &system.outputs()[output_idx];
    let (min, max) = output.range();
    let integration = output.integration;
    let n = integration.resolution();
    let xs: Vec<f64> = (0..n).map(|i| integration.sample(min, max, i)).collect();
    let aggregation = output.aggregation.unwrap_or(SNorm::Maximum);
    let mut agg = vec![aggregation.identity(); n];
    let mut fired = false;
    let mut rule_idx = 0;
    for block in system.blocks() {
        for rule in &block.rules {
            let w = firing[rule_idx];
            rule_idx += 1;
            for consequent in rule.consequents.iter().filter(|c| c.output.0 == output_idx) {
                let OutputSet::Set(mf) = &output.terms()[consequent.term.0].set else {
                    panic!("a Mamdani output has sets");
                };
                let set: Vec<f64> = xs
                    .iter()
                    .map(|&x| {
                        let g = mf.eval(x).upper;
                        consequent.hedges.iter().rev().fold(g, |g, h| h.apply(g))
                    })
                    .collect();
                if w.is_nan() || w <= 0.0 {
                    continue;
                }
                fired = true;
                let (Some(first), Some(last)) = (
                    set.iter().position(|&g| g != 0.0),
                    set.iter().rposition(|&g| g != 0.0),
                ) else {
                    continue;
                };
                for i in first..=last {
                    agg[i] = aggregation.apply(agg[i], block.implication.apply(w, set[i]));
                }
            }
        }
    }
    if !fired {
        return f64::NAN;
    }
    defuzz::defuzzify(output.defuzzifier, integration.points(), &xs, &agg)
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Checks `plan` at `points`: recording on and off, sparse activation on and off, and the
/// batch give the same outputs, and output `mamdani` the reference's reduced value.
fn check(system: &System, points: &[Vec<f64>], mamdani: usize) -> Result<(), TestCaseError> {
    let plan = system.compile().expect("valid system");
    let mut dense = plan.clone();
    dense.set_sparse(false);
    let (mut fast, mut recording, mut off) = (
        Scratch::new(&plan),
        Scratch::new(&plan),
        Scratch::new(&dense),
    );
    recording.set_recording(true);
    let n_out = plan.n_outputs();
    let (mut a, mut b, mut c) = (vec![0.0; n_out], vec![0.0; n_out], vec![0.0; n_out]);
    let mut singles = vec![Vec::new(); n_out];
    for point in points {
        plan.eval(point, &mut fast, &mut a);
        plan.eval(point, &mut recording, &mut b);
        dense.eval(point, &mut off, &mut c);
        for o in 0..n_out {
            prop_assert!(
                same(a[o], b[o]) && same(a[o], c[o]),
                "output {o} at {point:?}: {} / recording {} / sparse off {}",
                a[o],
                b[o],
                c[o]
            );
            singles[o].push(a[o]);
        }
        if point.iter().any(|x| x.is_nan()) {
            continue;
        }
        let firing: Vec<f64> = (0..plan.n_rules())
            .map(|r| recording.firing(r).upper)
            .collect();
        let expected = reference(system, mamdani, &firing);
        let got = recording.reduced(mamdani).y;
        prop_assert!(
            same(expected, got),
            "at {point:?}: reference {expected:e}, plan {got:e}"
        );
    }
    let columns: Vec<Vec<f64>> = (0..plan.n_inputs())
        .map(|i| points.iter().map(|p| p[i]).collect())
        .collect();
    let inputs: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let mut out = vec![vec![0.0; points.len()]; n_out];
    let mut outputs: Vec<&mut [f64]> = out.iter_mut().map(Vec::as_mut_slice).collect();
    let mut batch = BatchScratch::new(&plan);
    plan.eval_batch(&inputs, &mut batch, &mut outputs)
        .expect("matching columns");
    for o in 0..n_out {
        for (k, (s, b)) in singles[o].iter().zip(&out[o]).enumerate() {
            prop_assert!(
                same(*s, *b),
                "output {o} at {:?}: single {s}, batch {b}",
                points[k]
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn sampled_mamdani_equals_the_naive_reference(seed in any::<u64>(), n in 1usize..40) {
        let Some(system) = random_mamdani(seed, false) else { return Ok(()) };
        if system.compile().is_err() {
            return Ok(());
        }
        check(&system, &random_points(&system, seed, n), 0)?;
    }

    /// The fused max-min/max-product centroid (taken when recording is off) against the
    /// general path (recording on) and the reference.
    #[test]
    fn the_fused_centroid_equals_the_general_path(seed in any::<u64>(), n in 1usize..40) {
        let Some(system) = random_mamdani(seed, true) else { return Ok(()) };
        if system.compile().is_err() {
            return Ok(());
        }
        check(&system, &random_points(&system, seed, n), 0)?;
    }
}

/// `n` seeded points for `system`: mostly in range, some outside, corners, infinities and
/// NaN.
fn random_points(system: &System, seed: u64, n: usize) -> Vec<Vec<f64>> {
    let mut rng = Rng(seed ^ 0xabcd);
    (0..n)
        .map(|_| {
            (0..system.inputs().len())
                .map(|_| match rng.below(13) {
                    0 => f64::NAN,
                    1 => rng.range(-2.0, 2.0),
                    2 => rng.pick(&[-1.0, -0.5, 0.0, 0.5, 1.0]),
                    3 => rng.pick(&[f64::INFINITY, f64::NEG_INFINITY]),
                    _ => rng.range(-1.0, 1.0),
                })
                .collect()
        })
        .collect()
}

#[test]
fn the_hybrid_tipper_agrees_everywhere() {
    let system = common_systems::fuzzylite_hybrid_tipper();
    // Four rules in one-rule grids per block: sparse activation cannot pay.
    assert!(!system.compile().expect("valid system").is_sparse());
    let mut rng = Rng(11);
    let mut points: Vec<Vec<f64>> = (0..3000)
        .map(|_| vec![rng.range(-1.0, 11.0), rng.range(-1.0, 11.0)])
        .collect();
    // Every corner of the terms, in every combination.
    let corners = [0.0, 2.5, 5.0, 7.5, 10.0];
    for &s in &corners {
        for &f in &corners {
            points.push(vec![s, f]);
        }
    }
    points.push(vec![f64::NAN, 5.0]);
    check(&system, &points, 0).expect("the tipper agrees");
}

#[test]
fn generated_systems_mostly_compile() {
    let compiled = (0..400)
        .filter(|&seed| random_mamdani(seed, false).is_some_and(|s| s.compile().is_ok()))
        .count();
    assert!(compiled > 300, "{compiled} of 400");
    let compiled = (0..400)
        .filter(|&seed| random_mamdani(seed, true).is_some_and(|s| s.compile().is_ok()))
        .count();
    assert!(compiled > 300, "fused family: {compiled} of 400");
}
