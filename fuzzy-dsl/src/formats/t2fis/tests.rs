//! Unit tests of the `.t2fis` reader and writer.

use fuzzy_core::{Interval, OutputSet, SystemType, TypeReducer};

use super::{read, write};

const TEST: &str = "[System]
Name='Test'
Type='sugeno'
Version=2.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'
TypeRedMethod='BMM(0.9,0.3)'

[Input1]
Name='x'
Range=[-1 1]
NumMFs=2
MF1U='nU':'trimf',[-2 -1 1 1]
MF1L='nL':'trimf',[-1.5 -1 0.5 0.8]
MF2U='pU':'trapmf',[-4.2 -1.8 -0.5 1.5 1]
MF2L='pL':'trimf',[-4.5 -1.5 0.5 1]

[Output1]
Name='y'
CrispInterval='crisp'
Range=[-1 1]
NumMFs=2
MF1='a':'constant',[-1 -0.9]
MF2='b':'constant',[0.4 0.6]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
";

#[test]
fn reads_pairs_heights_and_intervals() {
    let system = read(TEST, "t.t2fis").unwrap();
    assert_eq!(system.kind(), SystemType::Interval2);
    assert_eq!(
        system.outputs()[0].reducer,
        TypeReducer::Bmm { m: 0.9, n: 0.3 }
    );
    let n = &system.inputs()[0].terms()[0];
    assert_eq!(n.name, "nU");
    assert!((n.mf.eval(-1.0).lower - 0.8).abs() < 1e-12);
    assert_eq!(
        system.outputs()[0].terms()[0].set,
        OutputSet::Constant(Interval::new(-1.0, -0.9))
    );
    // The second pair's lower triangle starts left of the upper trapezoid: clipped.
    let p = &system.inputs()[0].terms()[1].mf;
    let g = p.eval(-4.3);
    assert!(g.lower <= g.upper);
    assert!((p.eval(0.0).lower - 0.25).abs() < 1e-12);
}

#[test]
fn round_trips() {
    let system = read(TEST, "t.t2fis").unwrap();
    let text = write(&system).unwrap();
    let again = read(&text, "again.t2fis").unwrap();
    for x in [-1.0, -0.5, 0.0, 0.3, 1.0] {
        for (a, b) in system.inputs()[0]
            .terms()
            .iter()
            .zip(again.inputs()[0].terms())
        {
            assert_eq!(a.mf.eval(x), b.mf.eval(x));
        }
    }
    assert_eq!(system.outputs(), again.outputs());
    assert_eq!(system.blocks(), again.blocks());
}
