//! Systems built in Rust code, shared by the integration tests of fuzzy-core.
#![allow(dead_code, missing_docs)]

use fuzzy_core::*;

/// The paper's Table 2 as printed: rows dE (NB..PB), columns E (NB..PB), entries index the
/// output terms NB=0 .. PB=4.
pub const TABLE2: [[usize; 5]; 5] = [
    [0, 0, 0, 1, 2],
    [0, 0, 1, 2, 3],
    [0, 1, 2, 3, 4],
    [3, 2, 3, 4, 4],
    [2, 3, 4, 4, 4],
];

const PEAKS: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];
const NAMES: [&str; 5] = ["NB", "NS", "ZE", "PS", "PB"];

fn fpd_input(name: &str, alpha: Option<f64>, policy: OutOfRange) -> Input {
    let input = Input::new(name, -1.0, 1.0).with_out_of_range(policy);
    NAMES.iter().zip(PEAKS).fold(input, |input, (term, peak)| {
        let upper = Mf::triangle(peak - 0.5, peak, peak + 0.5).expect("valid triangle");
        let set = match alpha {
            None => IntervalMf::from_type1(upper),
            Some(alpha) => {
                // The paper's m1 = m3 = 1 - alpha, m2 = alpha read as: ZE gets alpha.
                let height = if *term == "ZE" { alpha } else { 1.0 - alpha };
                let lower = upper.clone().with_height(height).expect("height in [0, 1]");
                IntervalMf::new(upper, lower).expect("scaled lower lies below upper")
            }
        };
        input.with_term(*term, set)
    })
}

/// The paper's 5 x 5 fuzzy PD: type-1 when `alpha` is `None`, else IT2 with lower heights.
pub fn fpd(alpha: Option<f64>, reducer: TypeReducer) -> System {
    fpd_with_policy(alpha, reducer, OutOfRange::AsIs)
}

/// [`fpd`] with both inputs under the out-of-range `policy`.
pub fn fpd_with_policy(alpha: Option<f64>, reducer: TypeReducer, policy: OutOfRange) -> System {
    let kind = if alpha.is_some() {
        SystemType::Interval2
    } else {
        SystemType::Type1
    };
    let mut system = System::new("FPD", kind);
    let e = system
        .add_input(fpd_input("E", alpha, policy))
        .expect("valid input");
    let de = system
        .add_input(fpd_input("dE", alpha, policy))
        .expect("valid input");
    let mut output = NAMES
        .iter()
        .zip(PEAKS)
        .fold(Output::sugeno("U", -1.0, 1.0), |o, (n, c)| {
            o.with_constant(*n, c)
        });
    output.reducer = reducer;
    let u = system.add_output(output).expect("valid output");
    let mut block = RuleBlock {
        and: TNorm::Product,
        ..RuleBlock::default()
    };
    for (row, entries) in TABLE2.iter().enumerate() {
        for (col, &out) in entries.iter().enumerate() {
            let antecedent =
                Antecedent::all_of(&[(de, TermId(row)), (e, TermId(col))]).expect("two conditions");
            block
                .rules
                .push(Rule::new(antecedent, vec![Consequent::new(u, TermId(out))]));
        }
    }
    system.add_block(block).expect("valid rules");
    system
}

fn tri(a: f64, b: f64, c: f64) -> IntervalMf {
    IntervalMf::from_type1(Mf::triangle(a, b, c).expect("valid triangle"))
}

fn trap(a: f64, b: f64, c: f64, d: f64) -> IntervalMf {
    IntervalMf::from_type1(Mf::new(Shape::Trapezoid { a, b, c, d }).expect("valid trapezoid"))
}

/// fuzzylite's `hybrid/tipper.fll`, written out by hand: a Mamdani and a Sugeno output,
/// two rule blocks with their own operators.
pub fn fuzzylite_hybrid_tipper() -> System {
    let mut system = System::new("tipper", SystemType::Type1);
    let service = system
        .add_input(
            Input::new("service", 0.0, 10.0)
                .with_term("poor", trap(0.0, 0.0, 2.5, 5.0))
                .with_term("good", tri(2.5, 5.0, 7.5))
                .with_term("excellent", trap(5.0, 7.5, 10.0, 10.0))
                .with_out_of_range(OutOfRange::Clamp),
        )
        .expect("valid input");
    let food = system
        .add_input(
            Input::new("food", 0.0, 10.0)
                .with_term("rancid", trap(0.0, 0.0, 2.5, 7.5))
                .with_term("delicious", trap(2.5, 7.5, 10.0, 10.0))
                .with_out_of_range(OutOfRange::Clamp),
        )
        .expect("valid input");
    let mut m_tip = Output::new("mTip", 0.0, 30.0)
        .with_set("cheap", tri(0.0, 5.0, 10.0))
        .with_set("average", tri(10.0, 15.0, 20.0))
        .with_set("generous", tri(20.0, 25.0, 30.0));
    m_tip.integration = Integration::Sampled {
        resolution: 100,
        points: SamplePoints::Midpoints,
    };
    let m_tip = system.add_output(m_tip).expect("valid output");
    let ts_tip = system
        .add_output(
            Output::sugeno("tsTip", 0.0, 30.0)
                .with_constant("cheap", 5.0)
                .with_constant("average", 15.0)
                .with_constant("generous", 25.0),
        )
        .expect("valid output");
    for (name, output, implication) in [
        ("mamdani", m_tip, TNorm::Minimum),
        ("takagiSugeno", ts_tip, TNorm::Minimum),
    ] {
        let is = |input, term| Antecedent::is(input, TermId(term));
        let then = |term| vec![Consequent::new(output, TermId(term))];
        let rules = vec![
            Rule::new(is(service, 0).or(is(food, 0)), then(0)),
            Rule::new(is(service, 1), then(1)),
            Rule::new(is(service, 2).or(is(food, 1)), then(2)).with_weight(0.5),
            Rule::new(is(service, 2).and(is(food, 1)), then(2)),
        ];
        let block = RuleBlock {
            name: name.into(),
            and: TNorm::Product,
            or: SNorm::ProbabilisticSum,
            implication,
            activation: Activation::General,
            rules,
        };
        system.add_block(block).expect("valid rules");
    }
    system
}

/// The Mamdani variant of the type-1 FPD: output triangles of half-width 0.5 at the
/// consequent constants, `and` as given, min implication, max aggregation, centroid.
pub fn fpd_mamdani(and: TNorm, integration: Integration) -> System {
    let mut system = System::new("FPD-Mamdani", SystemType::Type1);
    let e = system
        .add_input(fpd_input("E", None, OutOfRange::AsIs))
        .expect("valid input");
    let de = system
        .add_input(fpd_input("dE", None, OutOfRange::AsIs))
        .expect("valid input");
    let mut output = NAMES
        .iter()
        .zip(PEAKS)
        .fold(Output::new("U", -1.0, 1.0), |o, (n, c)| {
            o.with_set(*n, tri(c - 0.5, c, c + 0.5))
        });
    output.integration = integration;
    let u = system.add_output(output).expect("valid output");
    let mut block = RuleBlock {
        and,
        ..RuleBlock::default()
    };
    for (row, entries) in TABLE2.iter().enumerate() {
        for (col, &out) in entries.iter().enumerate() {
            let antecedent =
                Antecedent::all_of(&[(de, TermId(row)), (e, TermId(col))]).expect("two conditions");
            block
                .rules
                .push(Rule::new(antecedent, vec![Consequent::new(u, TermId(out))]));
        }
    }
    system.add_block(block).expect("valid rules");
    system
}
