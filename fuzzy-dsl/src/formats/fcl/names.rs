//! FCL's block keywords and names of norms and defuzzification methods.

use fuzzy_core::{Defuzzifier, SNorm, TNorm};

use crate::formats::common::Names;

/// Statements that open or close blocks.
pub(super) const BLOCK_KEYWORDS: [&str; 13] = [
    "FUNCTION_BLOCK",
    "END_FUNCTION_BLOCK",
    "VAR_INPUT",
    "VAR_OUTPUT",
    "END_VAR",
    "FUZZIFY",
    "END_FUZZIFY",
    "DEFUZZIFY",
    "END_DEFUZZIFY",
    "RULEBLOCK",
    "END_RULEBLOCK",
    "OPTION",
    "END_OPTION",
];

/// FCL's t-norm names (IEC 61131-7 and fuzzylite's additions).
pub(super) const FCL_TNORMS: &Names<TNorm> = &[
    (&["MIN"], TNorm::Minimum),
    (&["PROD"], TNorm::Product),
    (&["BDIF"], TNorm::BoundedDifference),
    (&["DPROD"], TNorm::Drastic),
    (&["EPROD"], TNorm::EinsteinProduct),
    (&["HPROD"], TNorm::HamacherProduct),
    (&["NMIN"], TNorm::NilpotentMinimum),
];

/// FCL's s-norm names; the first seven are the duals of [`FCL_TNORMS`], in order.
pub(super) const FCL_SNORMS: &Names<SNorm> = &[
    (&["MAX"], SNorm::Maximum),
    (&["ASUM"], SNorm::ProbabilisticSum),
    (&["BSUM"], SNorm::BoundedSum),
    (&["DSUM"], SNorm::Drastic),
    (&["ESUM"], SNorm::EinsteinSum),
    (&["HSUM"], SNorm::HamacherSum),
    (&["NMAX"], SNorm::NilpotentMaximum),
    (&["NSUM"], SNorm::NormalizedSum),
];

/// FCL's defuzzification methods, with fuzzylite's class names (index 1, for
/// [`fll_name`]).
pub(super) const FCL_DEFUZZIFIERS: [(&str, &str, Defuzzifier); 8] = [
    ("COG", "Centroid", Defuzzifier::Centroid),
    ("COA", "Bisector", Defuzzifier::Bisector),
    ("MM", "MeanOfMaximum", Defuzzifier::MeanOfMaximum),
    ("MOM", "MeanOfMaximum", Defuzzifier::MeanOfMaximum),
    ("LM", "SmallestOfMaximum", Defuzzifier::SmallestOfMaximum),
    ("RM", "LargestOfMaximum", Defuzzifier::LargestOfMaximum),
    ("COGS", "WeightedAverage", Defuzzifier::WeightedAverage),
    ("COGSS", "WeightedSum", Defuzzifier::WeightedSum),
];

/// fuzzylite's class name of an FCL method (fuzzylite's reader accepts both).
pub(super) fn fll_name(fcl: &str) -> &'static str {
    FCL_DEFUZZIFIERS
        .iter()
        .find(|(n, _, _)| *n == fcl)
        .map_or("", |(_, c, _)| c)
}

pub(super) fn dual_of_tnorm(t: TNorm) -> Option<SNorm> {
    let idx = FCL_TNORMS.iter().position(|(_, x)| *x == t)?;
    Some(FCL_SNORMS[idx].1)
}

pub(super) fn dual_of_snorm(s: SNorm) -> Option<TNorm> {
    let idx = FCL_SNORMS[..FCL_TNORMS.len()]
        .iter()
        .position(|(_, x)| *x == s)?;
    Some(FCL_TNORMS[idx].1)
}
