//! Unit tests of the `.fcl` reader and writer.

use fuzzy_core::{
    Activation, Antecedent, Defuzzifier, Hedge, InputId, Integration, NoFire, OutputId, OutputSet,
    RuleBlock, SNorm, SamplePoints, Shape, System, TNorm, TermId,
};

use crate::diagnostics::Diagnostic;
use crate::formats::fll::{self, GENERAL};

use super::{read, write, write_closest};

/// `system` with its rule blocks edited.
fn with_blocks(system: &System, edit: impl Fn(&mut RuleBlock)) -> System {
    let mut out = System::new(system.name(), system.kind());
    for input in system.inputs() {
        out.add_input(input.clone()).unwrap();
    }
    for output in system.outputs() {
        out.add_output(output.clone()).unwrap();
    }
    for block in system.blocks() {
        let mut block = block.clone();
        edit(&mut block);
        out.add_block(block).unwrap();
    }
    out
}

/// IEC 61131-7 style: points, comments of three kinds, upper-case keywords, NC, LOCK.
const TIPPER: &str = "(* a tipper, as the standard writes it *)
FUNCTION_BLOCK tipper
VAR_INPUT  service : REAL; END_VAR
VAR_OUTPUT tip : REAL;     END_VAR
FUZZIFY service
  RANGE := (0 .. 10);
  TERM poor := (0, 1) (4, 0);            (* points *)
  TERM good := Gaussian 5 1.5;           // a fuzzylite shape
END_FUZZIFY
DEFUZZIFY tip
  RANGE := (0 .. 30);
  TERM cheap := Triangle 0 5 10;
  TERM generous := (20, 0) (25, 1) (30, 0);
  METHOD : COG;  ACCU : MAX;  DEFAULT := NC;  LOCK : RANGE;
END_DEFUZZIFY
RULEBLOCK first
  AND : MIN;  ACT : MIN;
  # fuzzylite's comment
  RULE 1 : IF service IS poor THEN tip IS cheap;
  RULE 2 : IF service IS NOT poor THEN tip IS generous WITH 0.5;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn reads_the_standards_layout() {
    let system = read(TIPPER, "tipper.fcl").unwrap();
    assert_eq!(system.name(), "tipper");
    let service = &system.inputs()[0];
    assert_eq!(service.range(), (0.0, 10.0));
    assert_eq!(
        service.terms()[0].mf.upper().shape(),
        &Shape::Discrete {
            points: vec![(0.0, 1.0), (4.0, 0.0)]
        }
    );
    let tip = &system.outputs()[0];
    assert_eq!(tip.no_fire, NoFire::Previous);
    assert!(tip.lock_range);
    assert_eq!(tip.aggregation, Some(SNorm::Maximum));
    assert_eq!(
        tip.integration,
        Integration::Sampled {
            resolution: 100,
            points: SamplePoints::Midpoints
        }
    );
    let block = &system.blocks()[0];
    assert_eq!(block.name, "first");
    // AND : MIN states OR : MAX too (IEC 61131-7 pairs them).
    assert_eq!(block.or, SNorm::Maximum);
    assert_eq!(block.activation, GENERAL);
    assert_eq!(block.rules[1].weight, 0.5);
    assert_eq!(
        block.rules[1].antecedent,
        Antecedent::is_hedged(InputId(0), TermId(0), vec![Hedge::Not])
    );
}

#[test]
fn round_trips_through_write() {
    let system = read(TIPPER, "tipper.fcl").unwrap();
    let text = write(&system).unwrap();
    assert_eq!(read(&text, "again.fcl").unwrap(), system, "{text}");
}

#[test]
fn singletons_commas_duals_and_block_accu() {
    let source = "FUNCTION_BLOCK
VAR_INPUT x : REAL; y : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY x TERM lo := (0, 1) (1, 0); TERM hi := (0, 0) (1, 1); END_FUZZIFY
FUZZIFY y
  TERM lo := (0, 1) (2, 0);
END_FUZZIFY
DEFUZZIFY u
  TERM neg := -1; TERM pos := 1;
  METHOD : COGS;
END_DEFUZZIFY
RULEBLOCK
  or : asum;
  ACCU : BSUM;
  RULE 1 : if x is lo or y is lo then u is neg;
  RULE 2 : IF (x IS hi) AND y IS very lo THEN u IS pos;
END_RULEBLOCK
END_FUNCTION_BLOCK
";
    let system = read(source, "s.fcl").unwrap();
    // No RANGE: the points span it.
    assert_eq!(system.inputs()[1].range(), (0.0, 2.0));
    assert_eq!(system.outputs()[0].range(), (-1.0, 1.0));
    assert!(matches!(
        system.outputs()[0].terms()[0].set,
        OutputSet::Constant(c) if c.lower == -1.0
    ));
    // The dual of ASUM, and the block's ACCU on the output without one.
    assert_eq!(system.blocks()[0].and, TNorm::Product);
    assert_eq!(system.outputs()[0].aggregation, Some(SNorm::BoundedSum));
}

#[test]
fn conclusions_separated_by_commas() {
    let source = TIPPER
        .replace("VAR_OUTPUT tip : REAL;", "VAR_OUTPUT tip : REAL; tip2 : REAL;")
        .replace(
            "END_DEFUZZIFY\n",
            "END_DEFUZZIFY\nDEFUZZIFY tip2\n RANGE := (0 .. 1);\n TERM a := Triangle 0 0.5 1;\n METHOD : COA;\n ACCU : MAX;\n END_DEFUZZIFY\n",
        )
        .replace("THEN tip IS cheap;", "THEN tip IS cheap, tip2 IS a;");
    let system = read(&source, "t.fcl").unwrap();
    assert_eq!(system.blocks()[0].rules[0].consequents.len(), 2);
    assert_eq!(system.outputs()[1].defuzzifier, Defuzzifier::Bisector);
}

/// The diagnostic for `TIPPER` with `from` replaced by `to`.
fn error_for(from: &str, to: &str) -> Diagnostic {
    assert!(TIPPER.contains(from), "{from}");
    let broken = TIPPER.replace(from, to);
    read(&broken, "t.fcl").expect_err(to).diagnostics()[0].clone()
}

#[test]
fn errors_point_at_line_and_column_with_hints() {
    let err = error_for("Gaussian 5 1.5", "Gausian 5 1.5");
    assert_eq!((err.line, err.column), (8, 16));
    assert_eq!(err.message, "unknown term type 'Gausian'");
    assert_eq!(err.hint.as_deref(), Some("did you mean 'Gaussian'?"));

    let err = error_for("METHOD : COG;", "METHOD : CGO;");
    assert_eq!((err.line, err.column), (14, 12));
    assert_eq!(err.message, "unknown defuzzification method 'CGO'");
    assert_eq!(err.hint.as_deref(), Some("did you mean 'COG'?"));

    let err = error_for("END_FUZZIFY\n", "");
    assert_eq!(err.line, 9);
    assert_eq!(err.message, "expected END_FUZZIFY before DEFUZZIFY");
    assert_eq!(err.labels[0].message, "the block opened here");

    let err = error_for("FUZZIFY service", "FUZZIFY servise");
    assert_eq!(err.message, "FUZZIFY 'servise': no VAR_INPUT declares it");
    assert_eq!(err.hint.as_deref(), Some("did you mean 'service'?"));

    let err = error_for("service IS poor THEN", "service IS pour THEN");
    assert_eq!((err.line, err.column), (19, 26));
    assert_eq!(err.message, "unknown term 'pour' of input 'service'");

    let err = error_for("DEFAULT := NC;", "DEFAULT := 3 | NC;");
    assert!(
        err.message.contains("DEFAULT value together with NC"),
        "{}",
        err.message
    );

    let err = error_for("RANGE := (0 .. 10);", "RANGE := (0 , 10);");
    assert_eq!(err.message, "expected '(MIN .. MAX)'");

    let err = error_for("(* points *)", "(* points");
    assert_eq!(err.message, "unterminated comment '(*'");

    let err = error_for("VAR_OUTPUT tip : REAL;", "VAR_OUTPUT tip : INT;");
    assert!(
        err.message.contains("expected type REAL"),
        "{}",
        err.message
    );

    let err = error_for("END_FUNCTION_BLOCK\n", "");
    assert_eq!(
        err.message,
        "expected END_FUNCTION_BLOCK before the end of the file"
    );

    let err = error_for(
        "TERM cheap := Triangle 0 5 10;",
        "TERM cheap := Triangle 0 5;",
    );
    assert!(
        err.message.starts_with("term 'cheap': Triangle takes 3"),
        "{}",
        err.message
    );
}

#[test]
fn closest_forms_are_noted_and_strict_writing_refuses() {
    let system = with_blocks(&read(TIPPER, "tipper.fcl").unwrap(), |b| {
        b.activation = Activation::General;
    });
    let (text, notes) = write_closest(&system).unwrap();
    assert_eq!(notes, vec![fll::general_note("first")]);
    assert_eq!(
        read(&text, "t.fcl").unwrap().blocks()[0].activation,
        GENERAL
    );
    let refused = write(&system).unwrap_err();
    assert_eq!(
        refused.to_string(),
        format!("cannot write .fcl: {}", notes[0])
    );

    let mut system = read(TIPPER, "tipper.fcl").unwrap();
    system.output_mut(OutputId(0)).unwrap().integration = Integration::Sampled {
        resolution: 200,
        points: SamplePoints::Midpoints,
    };
    let (_, notes) = write_closest(&system).unwrap();
    assert_eq!(
        notes,
        vec!["output 'tip': FCL states no resolution, and fuzzylite integrates 100 midpoint slices where this output uses 200 midpoint slices"]
    );

    let system = with_blocks(&read(TIPPER, "tipper.fcl").unwrap(), |b| {
        b.activation = Activation::Highest { count: 1 };
    });
    assert!(write_closest(&system)
        .unwrap_err()
        .message
        .contains("no activation method"));
}

#[test]
fn not_of_a_condition_and_names_that_would_not_read_back() {
    let source = TIPPER.replace(
        "IF service IS NOT poor THEN",
        "IF NOT (service IS poor OR service IS good) THEN",
    );
    let system = read(&source, "t.fcl").unwrap();
    assert!(matches!(
        system.blocks()[0].rules[1].antecedent,
        Antecedent::Not(_)
    ));
    // fuzzylite cannot negate a compound condition, so neither can the export.
    assert!(write(&system).unwrap_err().message.contains("negate"));
    for bad in ["END_VAR", "1x", "a b", "then"] {
        let source = TIPPER.replace("service", bad);
        if let Ok(system) = read(&source, "t.fcl") {
            assert!(write(&system).is_err(), "{bad}");
        }
    }
}
