//! MATLAB's (and fuzzylite's `.fis`) names of membership functions, norms, defuzzifiers
//! and type reducers, both ways.

use fuzzy_core::{Defuzzifier, Mf, SNorm, Shape, TNorm, TypeReducer};

use crate::formats::common::{lookup, name_of, number, parse_number, Names};

/// Builds a type-1 MF from MATLAB's (or fuzzylite's) name and parameter order.
///
/// # Errors
/// The message (the caller locates it).
pub(crate) fn matlab_mf(kind: &str, p: &[f64]) -> Result<Mf, String> {
    let need = |n: usize| -> Result<(), String> {
        if p.len() == n {
            Ok(())
        } else {
            Err(format!("{kind} takes {n} parameters, found {}", p.len()))
        }
    };
    let shape = match kind {
        "trimf" | "trianglemf" => {
            need(3)?;
            Shape::Triangle {
                a: p[0],
                b: p[1],
                c: p[2],
            }
        }
        "trapmf" | "trapezoidmf" => {
            need(4)?;
            Shape::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            }
        }
        "gaussmf" | "gaussianmf" => {
            need(2)?;
            Shape::Gaussian {
                sigma: p[0],
                mean: p[1],
            }
        }
        "gauss2mf" | "gaussianproductmf" => {
            need(4)?;
            Shape::Gaussian2 {
                sigma1: p[0],
                mean1: p[1],
                sigma2: p[2],
                mean2: p[3],
            }
        }
        "gbellmf" | "bellmf" => {
            need(3)?;
            // MATLAB's bell is symmetric in the sign of a.
            Shape::Bell {
                width: p[0].abs(),
                slope: p[1],
                center: p[2],
            }
        }
        "sigmf" | "sigmoidmf" => {
            need(2)?;
            Shape::Sigmoid {
                slope: p[0],
                inflection: p[1],
            }
        }
        "dsigmf" | "sigmoiddifferencemf" => {
            need(4)?;
            Shape::DiffSigmoid {
                slope1: p[0],
                inflection1: p[1],
                slope2: p[2],
                inflection2: p[3],
            }
        }
        "psigmf" | "sigmoidproductmf" => {
            need(4)?;
            Shape::ProdSigmoid {
                slope1: p[0],
                inflection1: p[1],
                slope2: p[2],
                inflection2: p[3],
            }
        }
        "smf" | "sshapemf" => {
            need(2)?;
            Shape::SShape {
                start: p[0],
                end: p[1],
            }
        }
        "zmf" | "zshapemf" => {
            need(2)?;
            Shape::ZShape {
                start: p[0],
                end: p[1],
            }
        }
        "pimf" | "pishapemf" => {
            need(4)?;
            Shape::PiShape {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            }
        }
        "linsmf" | "rampmf" => {
            need(2)?;
            Shape::Ramp {
                start: p[0],
                end: p[1],
            }
        }
        // linzmf [a b]: 1 up to a, falling to 0 at b.
        "linzmf" => {
            need(2)?;
            if p[0] == p[1] {
                Shape::ZShape {
                    start: p[0],
                    end: p[1],
                }
            } else {
                Shape::Ramp {
                    start: p[1],
                    end: p[0],
                }
            }
        }
        "rectmf" | "rectanglemf" => {
            need(2)?;
            Shape::Rectangle {
                start: p[0].min(p[1]),
                end: p[0].max(p[1]),
            }
        }
        "cosinemf" => {
            need(2)?;
            Shape::Cosine {
                center: p[0],
                width: p[1],
            }
        }
        "concavemf" => {
            need(2)?;
            Shape::Concave {
                inflection: p[0],
                end: p[1],
            }
        }
        "spikemf" => {
            need(2)?;
            Shape::Spike {
                center: p[0],
                width: p[1],
            }
        }
        "binarymf" => {
            need(2)?;
            Shape::Binary {
                start: p[0],
                direction: p[1] - p[0],
            }
        }
        "discretemf" => {
            if p.is_empty() || !p.len().is_multiple_of(2) {
                return Err(format!(
                    "discretemf takes x y pairs, found {} numbers",
                    p.len()
                ));
            }
            Shape::Discrete {
                points: p.chunks_exact(2).map(|c| (c[0], c[1])).collect(),
            }
        }
        "constant" | "constantmf" => {
            need(1)?;
            Shape::Constant { value: p[0] }
        }
        _ => return Err(format!("unknown membership function '{kind}'")),
    };
    Mf::new(shape).map_err(|e| e.to_string())
}

/// The MF names [`matlab_mf`] knows, for hints.
pub(crate) const MF_NAMES: [&str; 22] = [
    "trimf",
    "trapmf",
    "gaussmf",
    "gauss2mf",
    "gbellmf",
    "sigmf",
    "dsigmf",
    "psigmf",
    "smf",
    "zmf",
    "pimf",
    "linsmf",
    "linzmf",
    "rampmf",
    "rectmf",
    "cosinemf",
    "concavemf",
    "spikemf",
    "binarymf",
    "discretemf",
    "constant",
    "linear",
];

/// MATLAB's (or fuzzylite's) name and parameters of a shape.
pub(crate) fn shape_to_matlab(shape: &Shape) -> Option<(&'static str, Vec<f64>)> {
    Some(match *shape {
        Shape::Triangle { a, b, c } => ("trimf", vec![a, b, c]),
        Shape::Trapezoid { a, b, c, d } => ("trapmf", vec![a, b, c, d]),
        Shape::Gaussian { mean, sigma } => ("gaussmf", vec![sigma, mean]),
        Shape::Gaussian2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => ("gauss2mf", vec![sigma1, mean1, sigma2, mean2]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![width, slope, center]),
        Shape::Sigmoid { inflection, slope } => ("sigmf", vec![slope, inflection]),
        Shape::DiffSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => ("dsigmf", vec![slope1, inflection1, slope2, inflection2]),
        Shape::ProdSigmoid {
            slope1,
            inflection1,
            slope2,
            inflection2,
        } => ("psigmf", vec![slope1, inflection1, slope2, inflection2]),
        Shape::SShape { start, end } => ("smf", vec![start, end]),
        Shape::ZShape { start, end } => ("zmf", vec![start, end]),
        Shape::PiShape { a, b, c, d } => ("pimf", vec![a, b, c, d]),
        Shape::Ramp { start, end } if start <= end => ("linsmf", vec![start, end]),
        Shape::Ramp { start, end } => ("linzmf", vec![end, start]),
        Shape::Rectangle { start, end } => ("rectmf", vec![start, end]),
        Shape::Cosine { center, width } => ("cosinemf", vec![center, width]),
        Shape::Concave { inflection, end } => ("concavemf", vec![inflection, end]),
        Shape::Spike { center, width } => ("spikemf", vec![center, width]),
        Shape::Binary { start, direction } => (
            "binarymf",
            vec![
                start,
                if direction > 0.0 {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                },
            ],
        ),
        Shape::Discrete { ref points } => (
            "discretemf",
            points.iter().flat_map(|&(x, y)| [x, y]).collect(),
        ),
        Shape::Constant { value } => ("constant", vec![value]),
        _ => return None,
    })
}

/// MATLAB's t-norm names, then fuzzylite's (`.fis` files written by fuzzylite use them).
pub(crate) const TNORMS: &Names<TNorm> = &[
    (&["min", "minimum"], TNorm::Minimum),
    (&["prod", "algebraic_product"], TNorm::Product),
    (&["bounded_difference"], TNorm::BoundedDifference),
    (&["drastic_product"], TNorm::Drastic),
    (&["einstein_product"], TNorm::EinsteinProduct),
    (&["hamacher_product"], TNorm::HamacherProduct),
    (&["nilpotent_minimum"], TNorm::NilpotentMinimum),
];

/// MATLAB's s-norm names, then fuzzylite's.
pub(crate) const SNORMS: &Names<SNorm> = &[
    (&["max", "maximum"], SNorm::Maximum),
    (&["probor", "algebraic_sum"], SNorm::ProbabilisticSum),
    (&["bounded_sum"], SNorm::BoundedSum),
    (&["drastic_sum"], SNorm::Drastic),
    (&["einstein_sum"], SNorm::EinsteinSum),
    (&["hamacher_sum"], SNorm::HamacherSum),
    (&["nilpotent_maximum"], SNorm::NilpotentMaximum),
    (&["normalized_sum"], SNorm::NormalizedSum),
    (&["sum", "unbounded_sum"], SNorm::UnboundedSum),
];

/// MATLAB's defuzzification methods.
pub(super) const DEFUZZIFIERS: &Names<Defuzzifier> = &[
    (&["centroid"], Defuzzifier::Centroid),
    (&["bisector"], Defuzzifier::Bisector),
    (&["mom"], Defuzzifier::MeanOfMaximum),
    (&["som"], Defuzzifier::SmallestOfMaximum),
    (&["lom"], Defuzzifier::LargestOfMaximum),
    (&["wtaver"], Defuzzifier::WeightedAverage),
    (&["wtsum"], Defuzzifier::WeightedSum),
];

/// A t-norm by `.fis` name.
pub(crate) fn tnorm_of(name: &str) -> Option<TNorm> {
    lookup(TNORMS, name)
}

/// An s-norm by `.fis` name.
pub(crate) fn snorm_of(name: &str) -> Option<SNorm> {
    lookup(SNORMS, name)
}

/// The `.fis` name of a t-norm (MATLAB's where it has one).
pub(crate) fn tnorm_name(t: TNorm) -> &'static str {
    name_of(TNORMS, t).expect("TNORMS names every t-norm (tested)")
}

/// The `.fis` name of an s-norm (MATLAB's where it has one).
pub(crate) fn snorm_name(s: SNorm) -> &'static str {
    name_of(SNORMS, s).expect("SNORMS names every s-norm (tested)")
}

/// MATLAB's type-reduction names (and those of the IT2-FLS toolbox's `TypeRedMethod`).
pub(crate) fn reducer_of(name: &str) -> Option<TypeReducer> {
    let lower = name.to_ascii_lowercase().replace(['-', '_', ' '], "");
    Some(match lower.as_str() {
        "karnikmendel" | "km" => TypeReducer::KarnikMendel,
        "ekm" | "enhancedkarnikmendel" => TypeReducer::Ekm,
        "wekm" => TypeReducer::Wekm,
        "iasc" => TypeReducer::Iasc,
        "eiasc" => TypeReducer::Eiasc,
        "eods" => TypeReducer::Eods,
        "wm" | "wumendel" => TypeReducer::WuMendel,
        "nt" | "nietan" => TypeReducer::NieTan,
        "exact" => TypeReducer::Exact,
        "direct" => TypeReducer::Direct,
        _ => {
            // BMM(m,n); a bare BMM is the toolbox's default m = n = 0.5.
            let rest = lower.strip_prefix("bmm")?;
            if rest.is_empty() {
                return Some(TypeReducer::Bmm { m: 0.5, n: 0.5 });
            }
            let inner = rest.strip_prefix('(')?.strip_suffix(')')?;
            let (m, n) = inner.split_once(',')?;
            TypeReducer::Bmm {
                m: parse_number(m.trim())?,
                n: parse_number(n.trim())?,
            }
        }
    })
}

pub(crate) fn reducer_name(reducer: TypeReducer) -> Option<String> {
    Some(match reducer {
        TypeReducer::KarnikMendel => "karnikmendel".to_owned(),
        TypeReducer::Ekm => "ekm".to_owned(),
        TypeReducer::Iasc => "iasc".to_owned(),
        TypeReducer::Eiasc => "eiasc".to_owned(),
        TypeReducer::Wekm => "wekm".to_owned(),
        TypeReducer::Eods => "eods".to_owned(),
        TypeReducer::WuMendel => "wm".to_owned(),
        TypeReducer::NieTan => "nt".to_owned(),
        TypeReducer::Exact => "exact".to_owned(),
        TypeReducer::Direct => "direct".to_owned(),
        TypeReducer::Bmm { m, n } => format!("bmm({},{})", number(m), number(n)),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_norm_has_a_name() {
        for t in TNorm::ALL {
            assert_eq!(tnorm_of(tnorm_name(t)), Some(t));
        }
        for s in SNorm::ALL {
            assert_eq!(snorm_of(snorm_name(s)), Some(s));
        }
    }
}
