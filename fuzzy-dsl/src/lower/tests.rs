//! Unit tests of lowering: settings, IT2 forms, consequents and diagnostics.

use fuzzy_core::it2::Lower as LowerMf;
use fuzzy_core::mf::Shape;
use fuzzy_core::{
    Activation, Comparison, Consequent, Defuzzifier, Hedge, InputId, Integration, Interval,
    IntervalLinear, IntervalMf, Linear, NanInput, NoFire, OutOfRange, OutputId, OutputSet, SNorm,
    SamplePoints, TNorm, TermId, TypeReducer,
};

use super::*;

const IT2_FPD: &str = include_str!("../../../tests/data/dsl/ok/it2_fpd.fz");

fn load(source: &str, overrides: &[(&str, f64)]) -> System {
    match crate::load_str(source, "test.fz", overrides) {
        Ok(system) => system,
        Err(errors) => panic!("{}", errors),
    }
}

fn errors(source: &str) -> String {
    match crate::load_str(source, "test.fz", &[]) {
        Ok(_) => panic!("loaded:\n{source}"),
        Err(errors) => errors.rendered().unwrap_or_default().to_owned(),
    }
}

fn lower_height(mf: &IntervalMf) -> f64 {
    match mf.lower() {
        LowerMf::Explicit(lower) => lower.height(),
        LowerMf::Scaled { height, .. } => *height,
        other => panic!("a lower function with a height, got {other:?}"),
    }
}

#[test]
fn lowers_the_paper_file() {
    let system = load(IT2_FPD, &[]);
    assert_eq!(system.name(), "IT2-FPD");
    assert_eq!(system.kind(), SystemType::Interval2);
    assert_eq!(system.inputs().len(), 2);
    let e = &system.inputs()[0];
    assert_eq!(e.name(), "E");
    assert_eq!(e.range(), (-1.0, 1.0));
    let names: Vec<&str> = e.terms().iter().map(|term| term.name.as_str()).collect();
    assert_eq!(names, ["NB", "NS", "ZE", "PS", "PB"]);
    assert_eq!(
        e.terms()[0].mf.upper().shape(),
        &Shape::Triangle {
            a: -1.5,
            b: -1.0,
            c: -0.5
        }
    );
    assert!((lower_height(&e.terms()[0].mf) - 0.7).abs() < 1e-15);
    assert!((lower_height(&e.terms()[2].mf) - 0.3).abs() < 1e-15);
    let u = &system.outputs()[0];
    assert_eq!(u.reducer, TypeReducer::Bmm { m: 0.3, n: 0.7 });
    assert_eq!(u.terms()[0].set, OutputSet::Constant(Interval::point(-1.0)));
    let block = &system.blocks()[0];
    assert_eq!(block.and, TNorm::Product);
    assert_eq!(block.rules.len(), 25);
    // Row dE = PS (index 3), column E = NB (index 0) concludes PS (index 3).
    let rule = &block.rules[3 * 5];
    let expected = fuzzy_core::Antecedent::is(InputId(1), TermId(3))
        .and(fuzzy_core::Antecedent::is(InputId(0), TermId(0)));
    assert_eq!(rule.antecedent, expected);
    assert_eq!(
        rule.consequents,
        vec![Consequent::new(OutputId(0), TermId(3))]
    );
}

#[test]
fn overrides_replace_constants_and_reach_later_ones() {
    let system = load(IT2_FPD, &[("alpha", 0.5), ("beta", 0.25)]);
    assert!((lower_height(&system.inputs()[0].terms()[0].mf) - 0.5).abs() < 1e-15);
    assert_eq!(
        system.outputs()[0].reducer,
        TypeReducer::Bmm { m: 0.25, n: 0.75 }
    );
    let system = load(
        "let a = 1\nlet b = a * 2\ninput E in [-b, b] { Z = tri(-1, 0, 1) }",
        &[("a", 3.0)],
    );
    assert_eq!(system.inputs()[0].range(), (-6.0, 6.0));
    let rendered = match crate::load_str(IT2_FPD, "it2.fz", &[("alpah", 0.5)]) {
        Ok(_) => panic!("an unknown override is an error"),
        Err(errors) => errors.to_string(),
    };
    assert!(
        rendered.contains("no constant 'alpah' to override"),
        "{rendered}"
    );
    assert!(rendered.contains("did you mean 'alpha'?"), "{rendered}");
}

#[test]
fn settings_reach_the_engine() {
    let source = include_str!("../../../tests/data/dsl/ok/t1_settings.fz");
    let system = load(source, &[]);
    assert_eq!(system.kind(), SystemType::Type1);
    assert_eq!(system.nan_input, NanInput::Error);
    assert_eq!(system.inputs()[0].out_of_range(), OutOfRange::Clamp);
    let block = &system.blocks()[0];
    assert_eq!(
        (block.and, block.or, block.implication),
        (TNorm::Product, SNorm::ProbabilisticSum, TNorm::Product)
    );
    assert_eq!(block.activation, Activation::Highest { count: 2 });
    let power = &system.outputs()[0];
    assert_eq!(power.defuzzifier, Defuzzifier::Centroid);
    assert_eq!(power.integration, Integration::Exact { fallback: 101 });
    assert_eq!(power.aggregation, Some(SNorm::Maximum));
    assert_eq!(power.no_fire, NoFire::Previous);
    assert!(power.lock_range);
    let fan = &system.outputs()[1];
    assert_eq!(fan.defuzzifier, Defuzzifier::LargestOfMaximum);
    assert_eq!(fan.aggregation, Some(SNorm::UnboundedSum));
    assert!(!fan.lock_range);
    // The system-wide bisector settings were overridden by both outputs' own.
    let temp = &system.inputs()[0];
    let shape = |name: &str| {
        temp.terms()[temp.term_id(name).expect("the term exists").0]
            .mf
            .upper()
            .clone()
    };
    assert_eq!(shape("hot").height(), 0.9);
    assert_eq!(
        shape("hot").shape(),
        &Shape::Sigmoid {
            inflection: 35.0,
            slope: 2.0
        }
    );
    // MATLAB's parameter orders.
    assert_eq!(
        shape("g2").shape(),
        &Shape::Gaussian2 {
            mean1: 10.0,
            sigma1: 1.0,
            mean2: 20.0,
            sigma2: 2.0
        }
    );
    assert_eq!(
        shape("bell").shape(),
        &Shape::Bell {
            center: 20.0,
            width: 5.0,
            slope: 2.0
        }
    );
    assert_eq!(
        shape("lin").shape(),
        &Shape::Ramp {
            start: 30.0,
            end: 10.0
        }
    );
    let third = &block.rules[2];
    let fuzzy_core::Antecedent::And(lhs, _) = &third.antecedent else {
        panic!("a conjunction")
    };
    assert!(
        matches!(&**lhs, fuzzy_core::Antecedent::Is { hedges, .. } if hedges == &[Hedge::Extremely])
    );
    assert_eq!(third.consequents[0].hedges, vec![Hedge::Very]);
    assert_eq!(block.rules[1].weight, 0.8);
    assert_eq!(block.rules[0].consequents.len(), 2);
}

#[test]
fn activations_and_reducers_by_every_form() {
    let cases: &[(&str, Activation)] = &[
        ("general", Activation::General),
        ("proportional", Activation::Proportional),
        (
            "threshold(>= 0.1)",
            Activation::Threshold {
                comparison: Comparison::GreaterOrEqual,
                threshold: 0.1,
            },
        ),
        (
            "threshold(< 0.5)",
            Activation::Threshold {
                comparison: Comparison::Less,
                threshold: 0.5,
            },
        ),
        (
            "threshold(0.2)",
            Activation::Threshold {
                comparison: Comparison::GreaterOrEqual,
                threshold: 0.2,
            },
        ),
        (
            "first(2, 0.1)",
            Activation::First {
                count: 2,
                threshold: 0.1,
            },
        ),
        (
            "first(threshold = 0.3)",
            Activation::First {
                count: 1,
                threshold: 0.3,
            },
        ),
        (
            "last(3)",
            Activation::Last {
                count: 3,
                threshold: 0.0,
            },
        ),
        ("highest(2)", Activation::Highest { count: 2 }),
        ("lowest(count = 4)", Activation::Lowest { count: 4 }),
    ];
    for (text, expected) in cases {
        let source = format!("system {{ activation = {text} }} input E in [0, 1] {{ A = tri(0, 0, 1) }} output U in [0, 1] {{ Z = 0 }} rules {{ if E is A then U is Z }}");
        assert_eq!(
            load(&source, &[]).blocks()[0].activation,
            *expected,
            "{text}"
        );
    }
    let cases: &[(&str, TypeReducer)] = &[
        ("km", TypeReducer::KarnikMendel),
        ("ekm", TypeReducer::Ekm),
        ("wekm", TypeReducer::Wekm),
        ("iasc", TypeReducer::Iasc),
        ("eiasc", TypeReducer::Eiasc),
        ("eods", TypeReducer::Eods),
        ("direct", TypeReducer::Direct),
        ("exact", TypeReducer::Exact),
        ("wm", TypeReducer::WuMendel),
        ("nt", TypeReducer::NieTan),
        ("bmm(0.25)", TypeReducer::Bmm { m: 0.25, n: 0.75 }),
        ("bmm(beta = 0.5)", TypeReducer::Bmm { m: 0.5, n: 0.5 }),
        ("bmm(0.2, 0.6)", TypeReducer::Bmm { m: 0.2, n: 0.6 }),
        ("bmm(n = 0.1, m = 0.9)", TypeReducer::Bmm { m: 0.9, n: 0.1 }),
        ("lbmm(0.25)", TypeReducer::Lbmm { m: 0.25, n: 0.75 }),
        ("lbmm(0.2, 0.6)", TypeReducer::Lbmm { m: 0.2, n: 0.6 }),
    ];
    for (text, expected) in cases {
        let source = format!("system {{ type = it2 reduction = {text} }} input E in [0, 1] {{ A = tri(0, 0, 1) }} output U in [0, 1] {{ Z = 0 }}");
        assert_eq!(load(&source, &[]).outputs()[0].reducer, *expected, "{text}");
    }
}

#[test]
fn it2_forms_build_the_expected_sets() {
    let source = include_str!("../../../tests/data/dsl/ok/it2_forms.fz");
    let system = load(source, &[]);
    let x = &system.inputs()[0];
    let term = |name: &str| {
        x.terms()[x.term_id(name).expect("the term exists").0]
            .mf
            .clone()
    };
    let explicit = |mf: &IntervalMf| match mf.lower() {
        LowerMf::Explicit(lower) => lower.clone(),
        other => panic!("an explicit lower function, got {other:?}"),
    };
    // blur 0.2 moves each foot of tri(-1, 0, 1) inward by a fifth of its side.
    let a = explicit(&term("A"));
    assert_eq!(
        a.shape(),
        &Shape::Triangle {
            a: -0.8,
            b: 0.0,
            c: 0.8
        }
    );
    assert_eq!(a.height(), 0.7);
    // lag 0.1, 0.2 on trimf(-1, -0.5, 0): MATLAB's LowerLag, feet where the upper
    // reaches 0.1 and 0.2.
    let b = term("B");
    assert!(
        matches!(b.lower(), LowerMf::Scaled { height, lag, .. } if *height == 0.8 && *lag == [0.1, 0.2]),
        "{b:?}"
    );
    assert!(b.eval(-0.95).lower.abs() < 1e-12 && (b.eval(-0.5).lower - 0.8).abs() < 1e-12);
    assert!(b.eval(-0.1).lower.abs() < 1e-12 && b.eval(-0.2).lower > 0.0);
    assert_eq!(
        explicit(&term("C")).shape(),
        &Shape::Trapezoid {
            a: -0.8,
            b: -0.4,
            c: 0.4,
            d: 0.8
        }
    );
    assert_eq!(explicit(&term("C")).height(), 0.9);
    let d = term("D");
    assert_eq!(
        d.upper().shape(),
        &Shape::Gaussian {
            mean: 0.0,
            sigma: 0.3
        }
    );
    assert_eq!(
        explicit(&d).shape(),
        &Shape::Gaussian {
            mean: 0.0,
            sigma: 0.2
        }
    );
    assert_eq!(
        explicit(&term("E")).shape(),
        &Shape::Gaussian {
            mean: 0.5,
            sigma: 0.15
        }
    );
    assert_eq!(
        explicit(&term("F")).shape(),
        &Shape::Bell {
            center: 0.0,
            width: 0.2,
            slope: 2.0
        }
    );
    let h = term("H");
    assert_eq!(
        h.upper().shape(),
        &Shape::Gaussian2 {
            mean1: -0.1,
            sigma1: 0.2,
            mean2: 0.1,
            sigma2: 0.2
        }
    );
    assert!(matches!(h.lower(), LowerMf::Min(..)), "{h:?}");
    let i = term("I");
    assert!(
        matches!(i.lower(), LowerMf::Scaled { lag, .. } if *lag == [0.25, 0.25]),
        "{i:?}"
    );
    // blur on a bell (an extension): the width shrinks by the fraction.
    assert_eq!(
        explicit(&term("J")).shape(),
        &Shape::Bell {
            center: 0.0,
            width: 0.35,
            slope: 2.0
        }
    );
    let y = &system.outputs()[0];
    assert_eq!(y.reducer, TypeReducer::Bmm { m: 0.4, n: 0.6 });
    assert_eq!(y.no_fire, NoFire::Value(0.0));
    assert_eq!(
        y.terms()[0].set,
        OutputSet::Constant(Interval::new(-1.0, -0.8))
    );
    assert_eq!(system.blocks()[0].rules[1].weight, 0.5);
}

#[test]
fn linear_consequents_collect_coefficients() {
    let source = "let k = 3\ninput a in [0, 1] { A = tri(0, 0, 1) }\ninput b in [0, 1] { B = tri(0, 0, 1) }\n\
                  output y in [-9, 9] { L = k*a - (b - 1) / 2 + a  C = -k / 2 }";
    let system = load(source, &[]);
    let terms = system.outputs()[0].terms();
    assert_eq!(
        terms[0].set,
        OutputSet::Linear(Linear {
            coefficients: vec![4.0, -0.5],
            constant: 0.5
        })
    );
    assert_eq!(terms[1].set, OutputSet::Constant(Interval::point(-1.5)));
    assert_eq!(
        system.outputs()[0].defuzzifier,
        Defuzzifier::WeightedAverage
    );
    assert_eq!(system.outputs()[0].aggregation, None);
}

#[test]
fn interval_ends_linear_in_the_inputs_are_interval_linear_consequents() {
    let source = "let k = 2\ninput a in [-1, 1] { A = tri(-1, 0, 1) }\ninput b in [-1, 1] { B = tri(-1, 0, 1) }\n\
                  output y in [-9, 9] { L = [a - b, k*a + 0.5]  M = [0, b]  C = [-1, k] }";
    let system = load(source, &[]);
    assert_eq!(system.kind(), SystemType::Interval2);
    let terms = system.outputs()[0].terms();
    let line = |coefficients: [f64; 2], constant| Linear {
        coefficients: coefficients.to_vec(),
        constant,
    };
    assert_eq!(
        terms[0].set,
        OutputSet::IntervalLinear(IntervalLinear {
            lower: line([1.0, -1.0], 0.0),
            upper: line([2.0, 0.0], 0.5),
        })
    );
    // One end constant: still a function of the inputs.
    assert_eq!(
        terms[1].set,
        OutputSet::IntervalLinear(IntervalLinear {
            lower: line([0.0, 0.0], 0.0),
            upper: line([0.0, 1.0], 0.0),
        })
    );
    assert_eq!(terms[2].set, OutputSet::Constant(Interval::new(-1.0, 2.0)));
}

#[test]
fn interval_linear_consequents_need_an_it2_system_and_linear_ends() {
    let type1 = errors(
        "system { type = type1 }\ninput a in [0, 1] { A = tri(0, 0, 1) }\n\
         output y in [0, 1] { L = [a, 2*a] }",
    );
    assert!(
        type1.contains("an interval linear consequent needs an interval type-2 system"),
        "{type1}"
    );
    assert!(type1.contains(":3:"), "{type1}");
    let product =
        errors("input a in [0, 1] { A = tri(0, 0, 1) }\noutput y in [0, 1] { L = [a, a*a] }");
    assert!(product.contains("not linear in the inputs"), "{product}");
    assert!(product.contains("test.fz:2:30"), "{product}");
}

#[test]
fn the_kind_is_inferred_when_not_given() {
    let it2 = load(
        "input E in [0, 1] { A = tri(0, 0, 1) lower height 0.5 }",
        &[],
    );
    assert_eq!(it2.kind(), SystemType::Interval2);
    let t1 = load("input E in [0, 1] { A = tri(0, 0, 1) }", &[]);
    assert_eq!(t1.kind(), SystemType::Type1);
    assert_eq!(t1.name(), "test");
}

#[test]
fn reports_several_problems_at_once_in_source_order() {
    let rendered = errors(
        "input E in [0, 1] { A = tri(0, 0, 1) }\noutput U in [0, 1] { Z = 0 }\n\
         rules {\n  if E is B then U is Z\n  if F is A then U is Y\n  if E is A then V is Z\n}",
    );
    let messages: Vec<&str> = rendered
        .lines()
        .filter(|line| line.starts_with("error: "))
        .collect();
    assert_eq!(
        messages,
        [
            "error: unknown term 'B' of input 'E'",
            "error: unknown input 'F'",
            "error: unknown term 'Y' of output 'U'",
            "error: unknown output 'V'",
        ]
    );
}

#[test]
fn settings_typos_get_hints_and_lists() {
    let rendered = errors("output U in [0, 1] { defuzzify = centriod Z = tri(0, 0, 1) }");
    assert!(rendered.contains("unknown value 'centriod' for 'defuzzify': expected one of centroid, bisector, mom, som, lom, wtaver, wtsum"), "{rendered}");
    assert!(rendered.contains("did you mean 'centroid'?"), "{rendered}");
    let rendered = errors("output U in [0, 1] { defuzzify = wtaver Z = tri(0, 0, 1) lower height 0.5 W = tri(0, 1, 1) }");
    assert!(
        rendered.contains("not monotonic"),
        "the engine's Tsukamoto check is reported: {rendered}"
    );
    let rendered = errors("output U in [0, 1] { defuzzify = centroid Z = 0 }");
    assert!(
        rendered.contains("'centroid' needs membership functions"),
        "{rendered}"
    );
}

#[test]
fn tables_may_leave_cells_empty() {
    let source = "input a in [0, 1] { L = tri(0, 0, 1) H = tri(0, 1, 1) }\ninput b in [0, 1] { L = tri(0, 0, 1) H = tri(0, 1, 1) }\n\
                  output y in [0, 1] { Z = 0 O = 1 }\nrules { table y[a, b] {\n  L H\n L: Z -\n H: - O\n } }";
    let system = load(source, &[]);
    assert_eq!(system.blocks()[0].rules.len(), 2);
}

#[test]
fn discrete_and_points_are_checked() {
    let system = load(
        "input x in [0, 1] { D = discrete((0, 0), (0.5, 1), (1, 0)) }",
        &[],
    );
    let shape = system.inputs()[0].terms()[0].mf.upper().shape().clone();
    assert_eq!(
        shape,
        Shape::Discrete {
            points: vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)]
        }
    );
    assert!(
        errors("input x in [0, 1] { D = discrete(1, 2) }").contains("expected a point `(x, y)`")
    );
    assert!(errors("input x in [0, 1] { D = discrete((1, 0), (0, 1)) }").contains("invalid"));
    let _ = SamplePoints::Midpoints;
}
