//! fuzzylite's names of terms, norms, hedges and comparisons, and its shapes' parameters,
//! both ways.

use fuzzy_core::rule::Comparison;
use fuzzy_core::{Defuzzifier, Hedge, SNorm, Shape, TNorm};

use crate::formats::common::{lookup, name_of, Names};

pub(crate) const TERM_NAMES: [&str; 20] = [
    "Triangle",
    "Trapezoid",
    "Rectangle",
    "Discrete",
    "Gaussian",
    "GaussianProduct",
    "Bell",
    "PiShape",
    "SigmoidDifference",
    "SigmoidProduct",
    "Sigmoid",
    "SShape",
    "ZShape",
    "Ramp",
    "Cosine",
    "Concave",
    "Spike",
    "Binary",
    "Constant",
    "Linear",
];

/// fuzzylite's t-norm names.
pub(crate) const TNORM_NAMES: &Names<TNorm> = &[
    (&["Minimum"], TNorm::Minimum),
    (&["AlgebraicProduct"], TNorm::Product),
    (&["BoundedDifference"], TNorm::BoundedDifference),
    (&["DrasticProduct"], TNorm::Drastic),
    (&["EinsteinProduct"], TNorm::EinsteinProduct),
    (&["HamacherProduct"], TNorm::HamacherProduct),
    (&["NilpotentMinimum"], TNorm::NilpotentMinimum),
];

/// fuzzylite's s-norm names.
pub(crate) const SNORM_NAMES: &Names<SNorm> = &[
    (&["Maximum"], SNorm::Maximum),
    (&["AlgebraicSum"], SNorm::ProbabilisticSum),
    (&["BoundedSum"], SNorm::BoundedSum),
    (&["DrasticSum"], SNorm::Drastic),
    (&["EinsteinSum"], SNorm::EinsteinSum),
    (&["HamacherSum"], SNorm::HamacherSum),
    (&["NilpotentMaximum"], SNorm::NilpotentMaximum),
    (&["NormalizedSum"], SNorm::NormalizedSum),
    (&["UnboundedSum"], SNorm::UnboundedSum),
];

/// fuzzylite's defuzzifier names.
pub(super) const DEFUZZIFIER_NAMES: &Names<Defuzzifier> = &[
    (&["Centroid"], Defuzzifier::Centroid),
    (&["Bisector"], Defuzzifier::Bisector),
    (&["MeanOfMaximum"], Defuzzifier::MeanOfMaximum),
    (&["SmallestOfMaximum"], Defuzzifier::SmallestOfMaximum),
    (&["LargestOfMaximum"], Defuzzifier::LargestOfMaximum),
    (&["WeightedAverage"], Defuzzifier::WeightedAverage),
    (&["WeightedSum"], Defuzzifier::WeightedSum),
];

/// fuzzylite's name of a t-norm.
pub(crate) fn tnorm_name(t: TNorm) -> &'static str {
    name_of(TNORM_NAMES, t).expect("TNORM_NAMES names every t-norm (tested)")
}

/// fuzzylite's name of an s-norm.
pub(crate) fn snorm_name(s: SNorm) -> &'static str {
    name_of(SNORM_NAMES, s).expect("SNORM_NAMES names every s-norm (tested)")
}

/// fuzzylite's hedge names.
pub(super) const HEDGE_NAMES: &Names<Hedge> = &[
    (&["not"], Hedge::Not),
    (&["very"], Hedge::Very),
    (&["somewhat"], Hedge::Somewhat),
    (&["extremely"], Hedge::Extremely),
    (&["seldom"], Hedge::Seldom),
    (&["any"], Hedge::Any),
];

pub(super) fn hedge_of(word: &str) -> Option<Hedge> {
    lookup(HEDGE_NAMES, word)
}

pub(super) fn hedge_name(h: Hedge) -> &'static str {
    name_of(HEDGE_NAMES, h).expect("HEDGE_NAMES names every hedge (tested)")
}

pub(super) fn comparison_of(op: &str) -> Option<Comparison> {
    Some(match op {
        "<" => Comparison::Less,
        "<=" => Comparison::LessOrEqual,
        "==" => Comparison::Equal,
        "!=" => Comparison::NotEqual,
        ">=" => Comparison::GreaterOrEqual,
        ">" => Comparison::Greater,
        _ => return None,
    })
}

pub(super) fn comparison_name(c: Comparison) -> &'static str {
    match c {
        Comparison::Less => "<",
        Comparison::LessOrEqual => "<=",
        Comparison::Equal => "==",
        Comparison::NotEqual => "!=",
        Comparison::GreaterOrEqual => ">=",
        Comparison::Greater => ">",
    }
}

/// A shape from fuzzylite's name and parameters (arity already checked).
pub(crate) fn shape_from_fll(kind: &str, p: &[f64]) -> Shape {
    match kind {
        "Triangle" => Shape::Triangle {
            a: p[0],
            b: p[1],
            c: p[2],
        },
        "Trapezoid" => Shape::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        // fuzzylite swaps reversed ends.
        "Rectangle" => Shape::Rectangle {
            start: p[0].min(p[1]),
            end: p[0].max(p[1]),
        },
        "Discrete" => Shape::Discrete {
            points: p.chunks_exact(2).map(|c| (c[0], c[1])).collect(),
        },
        "Gaussian" => Shape::Gaussian {
            mean: p[0],
            sigma: p[1],
        },
        "GaussianProduct" => Shape::Gaussian2 {
            mean1: p[0],
            sigma1: p[1],
            mean2: p[2],
            sigma2: p[3],
        },
        "Bell" => Shape::Bell {
            center: p[0],
            width: p[1],
            slope: p[2],
        },
        "PiShape" => Shape::PiShape {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        "SigmoidDifference" => Shape::DiffSigmoid {
            slope1: p[1],
            inflection1: p[0],
            slope2: p[2],
            inflection2: p[3],
        },
        "SigmoidProduct" => Shape::ProdSigmoid {
            slope1: p[1],
            inflection1: p[0],
            slope2: p[2],
            inflection2: p[3],
        },
        "Sigmoid" => Shape::Sigmoid {
            inflection: p[0],
            slope: p[1],
        },
        "SShape" => Shape::SShape {
            start: p[0],
            end: p[1],
        },
        "ZShape" => Shape::ZShape {
            start: p[0],
            end: p[1],
        },
        "Ramp" => Shape::Ramp {
            start: p[0],
            end: p[1],
        },
        "Cosine" => Shape::Cosine {
            center: p[0],
            width: p[1],
        },
        "Concave" => Shape::Concave {
            inflection: p[0],
            end: p[1],
        },
        "Spike" => Shape::Spike {
            center: p[0],
            width: p[1],
        },
        // fuzzylite compares the direction with the start; the engine takes its sign.
        "Binary" => Shape::Binary {
            start: p[0],
            direction: p[1] - p[0],
        },
        _ => Shape::Constant { value: p[0] },
    }
}

/// fuzzylite's name and parameters of a shape, or `None` for shapes it lacks.
pub(crate) fn shape_to_fll(shape: &Shape) -> Option<(&'static str, Vec<f64>)> {
    Some(match *shape {
        Shape::Triangle { a, b, c } => ("Triangle", vec![a, b, c]),
        Shape::Trapezoid { a, b, c, d } => ("Trapezoid", vec![a, b, c, d]),
        Shape::Rectangle { start, end } => ("Rectangle", vec![start, end]),
        Shape::Discrete { ref points } => (
            "Discrete",
            points.iter().flat_map(|&(x, y)| [x, y]).collect(),
        ),
        Shape::Gaussian { mean, sigma } => ("Gaussian", vec![mean, sigma]),
        Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => ("GaussianProduct", vec![mean1, sigma1, mean2, sigma2]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("Bell", vec![center, width, slope]),
        Shape::PiShape { a, b, c, d } => ("PiShape", vec![a, b, c, d]),
        Shape::DiffSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => (
            "SigmoidDifference",
            vec![inflection1, slope1, slope2, inflection2],
        ),
        Shape::ProdSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => (
            "SigmoidProduct",
            vec![inflection1, slope1, slope2, inflection2],
        ),
        Shape::Sigmoid { inflection, slope } => ("Sigmoid", vec![inflection, slope]),
        Shape::SShape { start, end } => ("SShape", vec![start, end]),
        Shape::ZShape { start, end } => ("ZShape", vec![start, end]),
        Shape::Ramp { start, end } => ("Ramp", vec![start, end]),
        Shape::Cosine { center, width } => ("Cosine", vec![center, width]),
        Shape::Concave { inflection, end } => ("Concave", vec![inflection, end]),
        Shape::Spike { center, width } => ("Spike", vec![center, width]),
        // Written with an infinite direction, which fuzzylite reads as the same sign.
        Shape::Binary { start, direction } => (
            "Binary",
            vec![
                start,
                if direction > 0.0 {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                },
            ],
        ),
        Shape::Constant { value } => ("Constant", vec![value]),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_norm_has_a_name() {
        for t in TNorm::ALL {
            assert_eq!(lookup(TNORM_NAMES, tnorm_name(t)), Some(t));
        }
        for s in SNorm::ALL {
            assert_eq!(lookup(SNORM_NAMES, snorm_name(s)), Some(s));
        }
    }

    #[test]
    fn every_hedge_has_a_name() {
        for h in Hedge::ALL {
            assert_eq!(hedge_of(hedge_name(h)), Some(h));
        }
    }
}
