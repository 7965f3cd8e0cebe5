//! Unit tests of the `.fis` reader and writer.

use fuzzy_core::it2::Lower;
use fuzzy_core::{
    Antecedent, Hedge, InputId, Integration, NoFire, OutputSet, SamplePoints, SystemType, TermId,
    TypeReducer,
};

use crate::formats::common::parse_number;

use super::rule_index::{decode_index, encode_index};
use super::{read, write};

const TIPPER: &str = "[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 -2, 3 (0.5) : 2
";

#[test]
fn reads_matlab_tipper() {
    let system = read(TIPPER, "tipper.fis").unwrap();
    assert_eq!(system.inputs().len(), 2);
    let tip = &system.outputs()[0];
    assert_eq!(tip.no_fire, NoFire::MidRange);
    assert_eq!(
        tip.integration,
        Integration::Sampled {
            resolution: 101,
            points: SamplePoints::Endpoints
        }
    );
    let rules = &system.blocks()[0].rules;
    assert_eq!(rules.len(), 3);
    assert_eq!(rules[1].antecedent, Antecedent::is(InputId(0), TermId(1)));
    assert_eq!(
        rules[2].antecedent,
        Antecedent::is(InputId(0), TermId(2)).or(Antecedent::is_hedged(
            InputId(1),
            TermId(1),
            vec![Hedge::Not]
        ))
    );
    assert_eq!(rules[2].weight, 0.5);
}

#[test]
fn round_trips() {
    let system = read(TIPPER, "tipper.fis").unwrap();
    let text = write(&system).unwrap();
    assert_eq!(read(&text, "again.fis").unwrap(), system, "{text}");
}

#[test]
fn hedge_codes_round_trip() {
    for hedges in [
        vec![],
        vec![Hedge::Not],
        vec![Hedge::Very],
        vec![Hedge::Not, Hedge::Extremely],
        vec![Hedge::Somewhat],
    ] {
        let code = encode_index(3, &hedges).unwrap();
        assert_eq!(
            decode_index(parse_number(&code).unwrap()).unwrap(),
            (3, hedges)
        );
    }
    assert!(decode_index(1.15).is_err());
}

#[test]
fn type2_reads_scale_and_lag() {
    let source = TIPPER
        .replace(
            "Type='mamdani'",
            "Type='mamdanitype2'\nTypeReductionMethod='ekm'",
        )
        .replace(
            "MF1='cheap':'trimf',[0 5 10]",
            "MF1='cheap':'trimf',[0 5 10],0.8,[0.1 0.2]",
        );
    let system = read(&source, "t2.fis").unwrap();
    assert_eq!(system.kind(), SystemType::Interval2);
    assert_eq!(system.outputs()[0].reducer, TypeReducer::Ekm);
    let OutputSet::Set(cheap) = &system.outputs()[0].terms()[0].set else {
        panic!("a set")
    };
    assert!(
        matches!(cheap.lower(), Lower::Scaled { height, lag, .. } if *height == 0.8 && *lag == [0.1, 0.2])
    );
    let text = write(&system).unwrap();
    assert_eq!(read(&text, "again.fis").unwrap(), system, "{text}");
    let swapped = source.replace("[0 5 10],0.8,[0.1 0.2]", "[0 5 10],[0.1 0.2],0.8");
    assert_eq!(read(&swapped, "swapped.fis").unwrap(), system);
    let lag_only = source.replace("[0 5 10],0.8,[0.1 0.2]", "[0 5 10],[0.1 0.2]");
    let lag_only = read(&lag_only, "lag.fis").unwrap();
    let OutputSet::Set(cheap) = &lag_only.outputs()[0].terms()[0].set else {
        panic!("a set")
    };
    assert!(matches!(cheap.lower(), Lower::Scaled { height, .. } if *height == 1.0));
}
