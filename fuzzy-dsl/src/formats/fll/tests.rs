//! Unit tests of the `.fll` reader and writer.

use fuzzy_core::{Antecedent, Hedge, Integration, OutputSet, SamplePoints, TermId};

use super::linear::linear_formula;
use super::{read, write};

const TIPPER: &str = "Engine: tipper
InputVariable: service
  enabled: true
  range: 0.000 10.000
  lock-range: false
  term: poor Gaussian 0.000 1.500
  term: good Gaussian 5.000 1.500
  term: excellent Gaussian 10.000 1.500
OutputVariable: tip
  enabled: true
  range: 0.000 30.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  lock-previous: false
  term: cheap Triangle 0.000 5.000 10.000
  term: average Triangle 10.000 15.000 20.000
  term: generous Triangle 20.000 25.000 30.000 0.5
RuleBlock: mamdani
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if service is poor then tip is cheap
  rule: if service is not very good then tip is average with 0.5
  rule: if (service is excellent or service is good) and service is any then tip is generous
";

#[test]
fn reads_variables_terms_and_rules() {
    let system = read(TIPPER, "t.fll").unwrap();
    assert_eq!(system.name(), "tipper");
    assert_eq!(system.inputs().len(), 1);
    let tip = &system.outputs()[0];
    assert_eq!(
        tip.integration,
        Integration::Sampled {
            resolution: 200,
            points: SamplePoints::Midpoints
        }
    );
    let OutputSet::Set(generous) = &tip.terms()[2].set else {
        panic!("a set")
    };
    assert_eq!(generous.upper().height(), 0.5);
    let rules = &system.blocks()[0].rules;
    assert_eq!(rules[1].weight, 0.5);
    assert_eq!(
        rules[1].antecedent,
        Antecedent::is_hedged(
            fuzzy_core::InputId(0),
            TermId(1),
            vec![Hedge::Not, Hedge::Very]
        )
    );
    let Antecedent::And(left, right) = &rules[2].antecedent else {
        panic!("and at the top")
    };
    assert!(matches!(left.as_ref(), Antecedent::Or(..)));
    assert!(matches!(right.as_ref(), Antecedent::Is { hedges, .. } if hedges == &[Hedge::Any]));
}

#[test]
fn round_trips_through_write() {
    let system = read(TIPPER, "t.fll").unwrap();
    let text = write(&system).unwrap();
    let again = read(&text, "again.fll").unwrap();
    assert_eq!(system, again, "{text}");
}

#[test]
fn linear_formulas_map_to_linear_terms() {
    let inputs = ["x", "y"];
    let l = linear_formula("2*x - (y - 3)/4 + pi", &inputs).unwrap();
    assert_eq!(l.coefficients, vec![2.0, -0.25]);
    assert!((l.constant - (0.75 + std::f64::consts::PI)).abs() < 1e-12);
    assert_eq!(
        linear_formula("-x*1e-1", &inputs).unwrap().coefficients,
        vec![-0.1, 0.0]
    );
    for bad in [
        "sin(x)/x", "x*y", "1/x", "x^2", "z + 1", "(x", "x +", "x / 0",
    ] {
        assert!(linear_formula(bad, &inputs).is_err(), "{bad}");
    }
}

#[test]
fn errors_point_at_the_line() {
    let broken = TIPPER.replace(
        "term: good Gaussian 5.000 1.500",
        "term: good Gausian 5.000 1.500",
    );
    let err = read(&broken, "t.fll").unwrap_err();
    let err = &err.diagnostics()[0];
    assert_eq!(err.line, 7);
    assert_eq!(err.column, 14);
    assert_eq!(err.message, "unknown term type 'Gausian'");
    assert_eq!(err.hint.as_deref(), Some("did you mean 'Gaussian'?"));
}
