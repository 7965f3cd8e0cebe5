//! Property tests of membership functions and interval type-2 sets: grades in [0, height],
//! NaN in gives NaN out, supports, monotonicity, Tsukamoto inverses, vertices, and
//! lower <= upper for every IT2 construction.

use fuzzy_core::it2::Lower;
use fuzzy_core::{IntervalMf, Mf};
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = f64> {
    -10.0..10.0f64
}

fn width() -> impl Strategy<Value = f64> {
    0.05..5.0f64
}

fn slope() -> impl Strategy<Value = f64> {
    prop_oneof![0.1..20.0f64, -20.0..-0.1f64]
}

fn sorted<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    proptest::array::uniform(coord()).prop_map(|mut v: [f64; N]| {
        v.sort_by(f64::total_cmp);
        v
    })
}

/// Any valid shape of height 1, including degenerate and infinite-shoulder cases.
fn arb_shape() -> impl Strategy<Value = Mf> {
    prop_oneof![
        sorted::<3>().prop_map(|[a, b, c]| Mf::triangle(a, b, c).unwrap()),
        sorted::<1>().prop_map(|[a]| Mf::triangle(a, a, a).unwrap()),
        sorted::<2>().prop_map(|[b, c]| Mf::triangle(f64::NEG_INFINITY, b, c).unwrap()),
        sorted::<4>().prop_map(|[a, b, c, d]| Mf::trapezoid(a, b, c, d).unwrap()),
        sorted::<2>()
            .prop_map(|[b, c]| Mf::trapezoid(f64::NEG_INFINITY, b, c, f64::INFINITY).unwrap()),
        (coord(), width()).prop_map(|(m, s)| Mf::gaussian(m, s).unwrap()),
        (coord(), width(), coord(), width())
            .prop_map(|(m1, s1, m2, s2)| Mf::gaussian2(m1, s1, m2, s2).unwrap()),
        (coord(), width(), 0.1..5.0f64).prop_map(|(c, w, s)| Mf::bell(c, w, s).unwrap()),
        (coord(), slope()).prop_map(|(c, a)| Mf::sigmoid(c, a).unwrap()),
        (slope(), coord(), slope(), coord())
            .prop_map(|(a1, c1, a2, c2)| Mf::diff_sigmoid(a1, c1, a2, c2).unwrap()),
        (slope(), coord(), slope(), coord())
            .prop_map(|(a1, c1, a2, c2)| Mf::prod_sigmoid(a1, c1, a2, c2).unwrap()),
        sorted::<2>().prop_map(|[s, e]| Mf::s_shape(s, e).unwrap()),
        sorted::<2>().prop_map(|[s, e]| Mf::z_shape(s, e).unwrap()),
        sorted::<4>().prop_map(|[a, b, c, d]| Mf::pi_shape(a, b, c, d).unwrap()),
        (coord(), coord()).prop_map(|(s, e)| Mf::ramp(s, e).unwrap()),
        sorted::<2>().prop_map(|[s, e]| Mf::rectangle(s, e).unwrap()),
        (coord(), width()).prop_map(|(c, w)| Mf::cosine(c, w).unwrap()),
        (coord(), coord()).prop_map(|(i, e)| Mf::concave(i, e).unwrap()),
        (coord(), width()).prop_map(|(c, w)| Mf::spike(c, w).unwrap()),
        (
            coord(),
            prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY), slope()]
        )
            .prop_map(|(s, d)| Mf::binary(s, d).unwrap()),
        (0.0..=1.0f64).prop_map(|v| Mf::constant(v).unwrap()),
        proptest::collection::vec((coord(), 0.0..=1.0f64), 1..8).prop_map(|mut points| {
            points.sort_by(|p, q| p.0.total_cmp(&q.0));
            points.dedup_by(|p, q| p.0 == q.0);
            Mf::discrete(points).unwrap()
        }),
    ]
}

fn arb_mf() -> impl Strategy<Value = Mf> {
    (arb_shape(), prop_oneof![Just(1.0), 0.0..=1.0f64])
        .prop_map(|(mf, h)| mf.with_height(h).unwrap())
}

fn arb_x() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -15.0..15.0f64,
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => -1e300..1e300f64,
    ]
}

fn arb_monotonic() -> impl Strategy<Value = Mf> {
    prop_oneof![
        (coord(), coord()).prop_map(|(s, e)| Mf::ramp(s, e).unwrap()),
        (coord(), slope()).prop_map(|(c, a)| Mf::sigmoid(c, a).unwrap()),
        sorted::<2>().prop_map(|[s, e]| Mf::s_shape(s, e).unwrap()),
        sorted::<2>().prop_map(|[s, e]| Mf::z_shape(s, e).unwrap()),
        (coord(), coord()).prop_map(|(i, e)| Mf::concave(i, e).unwrap()),
    ]
    .prop_flat_map(|mf| (Just(mf), 0.05..=1.0f64))
    .prop_map(|(mf, h)| mf.with_height(h).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn grade_is_within_zero_and_height(mf in arb_mf(), x in arb_x()) {
        let y = mf.eval(x);
        prop_assert!((0.0..=mf.height()).contains(&y), "{mf:?} at {x}: {y}");
    }

    #[test]
    fn nan_in_gives_nan_out(mf in arb_mf()) {
        prop_assert!(mf.eval(f64::NAN).is_nan());
        prop_assert!(IntervalMf::from_type1(mf).eval(f64::NAN).upper.is_nan());
    }

    #[test]
    fn grade_is_zero_outside_the_support(mf in arb_mf(), x in arb_x()) {
        let (lo, hi) = mf.support();
        if x < lo || x > hi {
            prop_assert_eq!(mf.eval(x), 0.0, "{:?} at {} (support {:?})", mf, x, (lo, hi));
        }
    }

    #[test]
    fn peak_is_a_maximum(mf in arb_mf(), x in -15.0..15.0f64) {
        // Sigmoids never reach their supremum; their documented peak is the 0.99 point.
        if mf.name() != "sig" {
            let peak = mf.peak();
            prop_assert!(peak.is_finite());
            prop_assert!(mf.eval(x) <= mf.eval(peak) + 1e-9, "{mf:?}: {x} beats the peak {peak}");
        }
    }

    #[test]
    fn monotonic_shapes_are_monotonic(mf in arb_monotonic(), x1 in arb_x(), x2 in arb_x()) {
        let (lo, hi) = if x1 <= x2 { (x1, x2) } else { (x2, x1) };
        let (y_lo, y_hi) = (mf.eval(lo), mf.eval(hi));
        let increasing = mf.eval(1e9) >= mf.eval(-1e9);
        if increasing {
            prop_assert!(y_lo <= y_hi, "{mf:?}: f({lo}) = {y_lo} > f({hi}) = {y_hi}");
        } else {
            prop_assert!(y_lo >= y_hi, "{mf:?}: f({lo}) = {y_lo} < f({hi}) = {y_hi}");
        }
    }

    #[test]
    fn tsukamoto_inverts_eval(mf in arb_monotonic(), w in 0.001..0.999f64) {
        let grade = w * mf.height();
        let z = mf.tsukamoto(grade);
        prop_assert!(z.is_finite());
        // Steps (start == end) have no inverse inside the jump; the step point is returned.
        let at = mf.eval(z);
        let step = matches!(*mf.shape(),
            fuzzy_core::Shape::Ramp { start, end }
            | fuzzy_core::Shape::SShape { start, end }
            | fuzzy_core::Shape::ZShape { start, end } if start == end)
            || matches!(*mf.shape(), fuzzy_core::Shape::Concave { inflection, end } if inflection == end);
        if !step {
            prop_assert!((at - grade).abs() <= 1e-9, "{mf:?}: tsukamoto({grade}) = {z}, f(z) = {at}");
        }
    }

    #[test]
    fn vertices_reproduce_eval(mf in arb_mf(), x in -15.0..15.0f64) {
        if let Some(v) = mf.vertices() {
            prop_assert!(v.windows(2).all(|w| w[0].0 <= w[1].0));
            // Away from jumps, linear interpolation (constant beyond the ends) is the function.
            if v.iter().all(|p| (p.0 - x).abs() > 1e-9) {
                let y = if x <= v[0].0 {
                    v[0].1
                } else if x >= v[v.len() - 1].0 {
                    v[v.len() - 1].1
                } else {
                    let idx = v.iter().rposition(|p| p.0 <= x).unwrap();
                    let (p, q) = (v[idx], v[idx + 1]);
                    p.1 + (q.1 - p.1) * (x - p.0) / (q.0 - p.0)
                };
                prop_assert!((y - mf.eval(x)).abs() <= 1e-9, "{mf:?} at {x}: {y} vs {}", mf.eval(x));
            }
        }
    }

    #[test]
    fn from_type1_is_degenerate(mf in arb_mf(), x in arb_x()) {
        let set = IntervalMf::from_type1(mf.clone());
        let grade = set.eval(x);
        prop_assert_eq!(grade.lower, mf.eval(x));
        prop_assert_eq!(grade.upper, mf.eval(x));
        prop_assert!(set.is_type1());
    }

    #[test]
    fn scaled_lower_is_below_upper(
        mf in arb_mf(),
        scale in 0.0..=1.0f64,
        lag in proptest::array::uniform2(prop_oneof![Just(0.0), 0.0..0.99f64]),
        x in arb_x(),
    ) {
        let height = scale * mf.height();
        let set = IntervalMf::scaled(mf.clone(), height, lag).unwrap();
        let grade = set.eval(x);
        prop_assert!(grade.lower <= grade.upper, "{set:?} at {x}: {grade:?}");
        prop_assert!(grade.lower >= 0.0 && grade.lower <= height);
        prop_assert_eq!(grade.upper, mf.eval(x));
        // Piecewise-linear uppers give exact lower vertices.
        if let (Some(v), true) = (set.lower_vertices(), x.is_finite()) {
            if v.iter().all(|p| (p.0 - x).abs() > 1e-9) {
                let y = if x <= v[0].0 {
                    v[0].1
                } else if x >= v[v.len() - 1].0 {
                    v[v.len() - 1].1
                } else {
                    let idx = v.iter().rposition(|p| p.0 <= x).unwrap();
                    let (p, q) = (v[idx], v[idx + 1]);
                    p.1 + (q.1 - p.1) * (x - p.0) / (q.0 - p.0)
                };
                prop_assert!((y - grade.lower).abs() <= 1e-9, "{set:?} at {x}: {y} vs {}", grade.lower);
            }
        }
    }

    #[test]
    fn blurred_lower_is_below_upper_and_passes_new(
        shape in prop_oneof![
            sorted::<3>().prop_map(|[a, b, c]| Mf::triangle(a, b, c).unwrap()),
            sorted::<4>().prop_map(|[a, b, c, d]| Mf::trapezoid(a, b, c, d).unwrap()),
            (coord(), width()).prop_map(|(m, s)| Mf::gaussian(m, s).unwrap()),
        ],
        fraction in 0.0..0.99f64,
        scale in 0.0..=1.0f64,
        x in arb_x(),
    ) {
        let set = IntervalMf::blurred(shape.clone(), fraction, scale).unwrap();
        let grade = set.eval(x);
        prop_assert!(grade.lower <= grade.upper);
        // The independent check of `new` agrees that the pair is valid.
        if let Lower::Explicit(lower) = set.lower() {
            prop_assert!(IntervalMf::new(shape, lower.clone()).is_ok());
        }
    }

    #[test]
    fn gaussian_constructions_are_ordered(m1 in coord(), d in 0.0..5.0f64, s1 in width(), s2 in width(), x in arb_x()) {
        let mean = IntervalMf::gauss_uncertain_mean(m1, m1 + d, s1).unwrap();
        let grade = mean.eval(x);
        prop_assert!(grade.lower <= grade.upper);
        let sigma = IntervalMf::gauss_uncertain_sigma(m1, s1, s2).unwrap();
        let grade = sigma.eval(x);
        prop_assert!(grade.lower <= grade.upper);
        if let Lower::Explicit(lower) = sigma.lower() {
            prop_assert!(IntervalMf::new(sigma.upper().clone(), lower.clone()).is_ok());
        }
    }

    #[test]
    fn new_rejects_a_lower_that_pokes_out(mf in arb_shape(), x in -10.0..10.0f64) {
        // A constant lower at a level the upper falls below somewhere must be rejected,
        // unless the upper is at least that high everywhere.
        let level = 0.5;
        let result = IntervalMf::new(mf.clone(), Mf::constant(level).unwrap());
        if mf.eval(x) < level - 1e-9 {
            prop_assert!(result.is_err(), "{mf:?} is {} at {x}", mf.eval(x));
        }
    }
}

fn arb_piecewise_linear() -> impl Strategy<Value = Mf> {
    prop_oneof![
        sorted::<3>().prop_map(|[a, b, c]| Mf::triangle(a, b, c).unwrap()),
        sorted::<2>().prop_map(|[a, c]| Mf::triangle(a, a, c).unwrap()),
        sorted::<4>().prop_map(|[a, b, c, d]| Mf::trapezoid(a, b, c, d).unwrap()),
        sorted::<2>()
            .prop_map(|[b, c]| Mf::trapezoid(f64::NEG_INFINITY, b, c, f64::INFINITY).unwrap()),
        (coord(), coord()).prop_map(|(s, e)| Mf::ramp(s, e).unwrap()),
        sorted::<2>().prop_map(|[s, e]| Mf::rectangle(s, e).unwrap()),
        (0.0..=1.0f64).prop_map(|v| Mf::constant(v).unwrap()),
        proptest::collection::vec((coord(), 0.0..=1.0f64), 1..6).prop_map(|mut points| {
            points.sort_by(|p, q| p.0.total_cmp(&q.0));
            points.dedup_by(|p, q| p.0 == q.0);
            Mf::discrete(points).unwrap()
        }),
    ]
    .prop_flat_map(|mf| (Just(mf), 0.0..=1.0f64))
    .prop_map(|(mf, h)| mf.with_height(h).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// The exact check of piecewise-linear pairs agrees with brute force, and every
    /// reported violation is real at the reported point.
    #[test]
    fn exact_check_agrees_with_brute_force(upper in arb_piecewise_linear(), lower in arb_piecewise_linear()) {
        match IntervalMf::new(upper.clone(), lower.clone()) {
            Ok(_) => {
                for idx in 0..=4000 {
                    let x = -12.0 + 24.0 * (idx as f64 / 4000.0);
                    prop_assert!(
                        lower.eval(x) <= upper.eval(x) + 1e-12,
                        "accepted, but at {x}: lower {} > upper {}", lower.eval(x), upper.eval(x)
                    );
                }
            }
            Err(fuzzy_core::BuildError::LowerAboveUpper { at, lower: l, upper: u }) => {
                prop_assert_eq!(l, lower.eval(at));
                prop_assert_eq!(u, upper.eval(at));
                prop_assert!(l > u + 1e-12);
            }
            Err(other) => prop_assert!(false, "unexpected error {other:?}"),
        }
    }

    /// Curved pairs: a reported violation is real at the reported point.
    #[test]
    fn sampled_check_reports_real_violations(upper in arb_mf(), lower in arb_mf()) {
        if let Err(fuzzy_core::BuildError::LowerAboveUpper { at, lower: l, upper: u }) =
            IntervalMf::new(upper.clone(), lower.clone())
        {
            prop_assert_eq!(l, lower.eval(at));
            prop_assert_eq!(u, upper.eval(at));
            prop_assert!(l > u + 1e-12);
        }
    }
}
