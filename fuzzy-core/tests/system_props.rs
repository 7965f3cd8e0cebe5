//! Laws of whole systems, on random systems and inputs: grades in range, every interval
//! reducer equal to exact enumeration inside a compiled plan, a degenerate IT2 system equal
//! to its type-1 twin, outputs within the consequents' hull; and the regression that rules
//! concluding the same term combine rather than overwrite each other.

use fuzzy_core::*;
use proptest::prelude::*;

/// A random two-input IT2 Sugeno system: each input has `n_terms` triangles with random
/// lower heights; each of the `n_terms^2` rules concludes a random interval constant.
#[derive(Clone, Debug)]
struct Spec {
    peaks: Vec<f64>,
    heights: Vec<f64>,
    consequents: Vec<(f64, f64)>,
    table: Vec<usize>,
}

fn spec() -> impl Strategy<Value = Spec> {
    (2usize..=5).prop_flat_map(|n| {
        (
            proptest::collection::vec(0.05..1.0f64, n),
            proptest::collection::vec(0.0..=1.0f64, n),
            proptest::collection::vec((-5.0..5.0f64, 0.0..1.0f64), n),
            proptest::collection::vec(0..n, n * n),
        )
            .prop_map(|(gaps, heights, consequents, table)| {
                let mut peaks = Vec::new();
                let mut x = -1.0;
                for gap in gaps {
                    peaks.push(x);
                    x += gap;
                }
                let consequents = consequents.into_iter().map(|(c, w)| (c, c + w)).collect();
                Spec {
                    peaks,
                    heights,
                    consequents,
                    table,
                }
            })
    })
}

fn build(spec: &Spec, kind: SystemType, degenerate: bool, reducer: TypeReducer) -> System {
    let n = spec.peaks.len();
    let width = 0.6;
    let input = |name: &str| {
        let mut input = Input::new(name, -2.0, 6.0);
        for (k, (&peak, &height)) in spec.peaks.iter().zip(&spec.heights).enumerate() {
            let upper = Mf::triangle(peak - width, peak, peak + width).expect("ordered");
            let set = if degenerate || kind == SystemType::Type1 {
                IntervalMf::from_type1(upper)
            } else {
                let lower = upper.clone().with_height(height).expect("height in [0, 1]");
                IntervalMf::new(upper, lower).expect("scaled lower lies below")
            };
            input = input.with_term(format!("T{k}"), set);
        }
        input
    };
    let mut system = System::new("random", kind);
    let a = system.add_input(input("a")).expect("valid");
    let b = system.add_input(input("b")).expect("valid");
    let mut output = Output::sugeno("y", -5.0, 6.0);
    for (k, &(lo, hi)) in spec.consequents.iter().enumerate() {
        let c = if degenerate || kind == SystemType::Type1 {
            Interval::point(lo)
        } else {
            Interval::new(lo, hi)
        };
        output = output.with_term(format!("C{k}"), OutputSet::Constant(c));
    }
    output.reducer = reducer;
    let y = system.add_output(output).expect("valid");
    let mut block = RuleBlock {
        and: TNorm::Product,
        ..RuleBlock::default()
    };
    for i in 0..n {
        for j in 0..n {
            let condition = Antecedent::is(a, TermId(i)).and(Antecedent::is(b, TermId(j)));
            block.rules.push(Rule::new(
                condition,
                vec![Consequent::new(y, TermId(spec.table[i * n + j]))],
            ));
        }
    }
    system.add_block(block).expect("valid");
    system
}

fn reducers() -> Vec<TypeReducer> {
    TypeReducer::ALL.to_vec()
}

fn eval(plan: &Plan, x: [f64; 2]) -> (f64, Reduced, Scratch) {
    let mut scratch = Scratch::new(plan);
    scratch.set_recording(true);
    let mut out = [0.0];
    plan.eval(&x, &mut scratch, &mut out);
    let reduced = scratch.reduced(0);
    (out[0], reduced, scratch)
}

fn close(a: f64, b: f64, relative: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= relative * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn interval_reducers_equal_exact_inside_a_plan(spec in spec(), x in (-1.5..5.0f64, -1.5..5.0f64)) {
        let exact = build(&spec, SystemType::Interval2, false, TypeReducer::Exact).compile().expect("valid");
        let (_, truth, scratch) = eval(&exact, [x.0, x.1]);
        // Grades: in [0, 1], lower <= upper; firing intervals likewise.
        for slot in 0..2 * spec.peaks.len() {
            let g = scratch.membership(slot);
            prop_assert!(0.0 <= g.lower && g.lower <= g.upper && g.upper <= 1.0, "grade {:?}", g);
        }
        for rule in 0..exact.n_rules() {
            let f = scratch.firing(rule);
            prop_assert!(0.0 <= f.lower && f.lower <= f.upper && f.upper <= 1.0, "firing {:?}", f);
        }
        if truth.y.is_nan() {
            return Ok(());
        }
        prop_assert!(truth.y_l <= truth.y_r);
        let c_min = spec.consequents.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
        let c_max = spec.consequents.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
        for reducer in reducers() {
            let plan = build(&spec, SystemType::Interval2, false, reducer).compile().expect("valid");
            let (y, reduced, _) = eval(&plan, [x.0, x.1]);
            prop_assert!(y >= c_min - 1e-12 && y <= c_max + 1e-12, "{}: {} outside [{}, {}]", reducer.name(), y, c_min, c_max);
            if reducer.is_exact() {
                prop_assert!(close(reduced.y_l, truth.y_l, 1e-10) && close(reduced.y_r, truth.y_r, 1e-10),
                    "{}: [{}, {}] vs exact [{}, {}]", reducer.name(), reduced.y_l, reduced.y_r, truth.y_l, truth.y_r);
            }
        }
    }

    #[test]
    fn degenerate_it2_system_equals_its_type1_twin(spec in spec(), x in (-1.5..5.0f64, -1.5..5.0f64)) {
        let t1 = build(&spec, SystemType::Type1, false, TypeReducer::Exact).compile().expect("valid");
        let (y1, _, _) = eval(&t1, [x.0, x.1]);
        for reducer in reducers() {
            let it2 = build(&spec, SystemType::Interval2, true, reducer).compile().expect("valid");
            let (y2, _, _) = eval(&it2, [x.0, x.1]);
            prop_assert!(close(y1, y2, 1e-12), "{}: type-1 {} vs degenerate IT2 {}", reducer.name(), y1, y2);
        }
    }
}

/// Two rules concluding the same term both count (MATLAB and fuzzylite semantics). Peers
/// have been seen to keep only the last rule's strength for a term.
#[test]
fn rules_with_the_same_consequent_combine_instead_of_overwriting() {
    let tri = |a, b, c| IntervalMf::from_type1(Mf::triangle(a, b, c).expect("ordered"));
    let mut system = System::new("same-consequent", SystemType::Type1);
    let x = system
        .add_input(
            Input::new("x", 0.0, 1.0)
                .with_term("A", tri(-1.0, 0.0, 1.0))
                .with_term("B", tri(0.0, 1.0, 2.0)),
        )
        .expect("valid");
    let mut mamdani = Output::new("m", 0.0, 10.0)
        .with_set("low", tri(0.0, 2.0, 4.0))
        .with_set("high", tri(6.0, 8.0, 10.0));
    mamdani.integration = Integration::Exact { fallback: 1001 };
    let m = system.add_output(mamdani).expect("valid");
    let s = system
        .add_output(
            Output::sugeno("s", 0.0, 10.0)
                .with_constant("low", 2.0)
                .with_constant("high", 8.0),
        )
        .expect("valid");
    let then = |term| {
        vec![
            Consequent::new(m, TermId(term)),
            Consequent::new(s, TermId(term)),
        ]
    };
    // At x = 0.25: A = 0.75, B = 0.25. Rules 1 and 2 both conclude `low`; rule 3 `high`.
    let rules = vec![
        Rule::new(Antecedent::is(x, TermId(0)), then(0)),
        Rule::new(Antecedent::is(x, TermId(1)), then(0)),
        Rule::new(Antecedent::is(x, TermId(1)), then(1)),
    ];
    system
        .add_block(RuleBlock {
            rules,
            ..RuleBlock::default()
        })
        .expect("valid");
    let plan = system.compile().expect("valid");
    let mut scratch = Scratch::new(&plan);
    let mut out = [0.0; 2];
    plan.eval(&[0.25], &mut scratch, &mut out);
    // Sugeno, each rule separate: (0.75 * 2 + 0.25 * 2 + 0.25 * 8) / 1.25 = 4 / 1.25 = 3.2.
    // Keeping only the last `low` rule would give (0.25 * 2 + 0.25 * 8) / 0.5 = 5.
    assert!((out[1] - 3.2).abs() < 1e-14, "sugeno {}", out[1]);
    // Mamdani, max aggregation: `low` clipped at max(0.75, 0.25) = 0.75 (area 1.875,
    // centroid 2) and `high` at 0.25 (area 0.875, centroid 8): 10.75 / 2.75. Overwriting
    // with the last `low` rule (0.25) would give 5.
    assert!((out[0] - 10.75 / 2.75).abs() < 1e-12, "mamdani {}", out[0]);
}
