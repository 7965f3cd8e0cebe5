//! The words the language accepts for settings, norms, defuzzifiers, reducers, hedges
//! and membership functions, with their aliases, as tables of names (`formats::common`).

use fuzzy_core::mf::Shape;
use fuzzy_core::{
    Comparison, Defuzzifier, Hedge, NanInput, OutOfRange, SNorm, SystemType, TNorm, TypeReducer,
};

use crate::ast::CmpOp;
use crate::formats::common::{canonical, Names};

/// Accepted words for each setting: the first of each group is the canonical name shown
/// in messages, the others are aliases (MATLAB's and fuzzylite's names).
pub(super) const TYPES: &Names<SystemType> = &[
    (&["type1", "t1"], SystemType::Type1),
    (
        &["interval2", "it2", "type2", "interval_type2"],
        SystemType::Interval2,
    ),
];
pub(super) const TNORMS: &Names<TNorm> = &[
    (&["min", "minimum"], TNorm::Minimum),
    (&["prod", "product", "algebraic_product"], TNorm::Product),
    (
        &["bdif", "bounded_difference", "lukasiewicz"],
        TNorm::BoundedDifference,
    ),
    (&["drastic", "drastic_product"], TNorm::Drastic),
    (&["einstein", "einstein_product"], TNorm::EinsteinProduct),
    (&["hamacher", "hamacher_product"], TNorm::HamacherProduct),
    (&["nmin", "nilpotent_minimum"], TNorm::NilpotentMinimum),
];
pub(super) const SNORMS: &Names<SNorm> = &[
    (&["max", "maximum"], SNorm::Maximum),
    (
        &["probor", "probabilistic_sum", "algebraic_sum"],
        SNorm::ProbabilisticSum,
    ),
    (&["bsum", "bounded_sum"], SNorm::BoundedSum),
    (&["drastic", "drastic_sum"], SNorm::Drastic),
    (&["einstein", "einstein_sum"], SNorm::EinsteinSum),
    (&["hamacher", "hamacher_sum"], SNorm::HamacherSum),
    (&["nmax", "nilpotent_maximum"], SNorm::NilpotentMaximum),
    (&["nsum", "normalized_sum"], SNorm::NormalizedSum),
    (&["sum", "unbounded_sum"], SNorm::UnboundedSum),
];
pub(super) const DEFUZZIFIERS: &Names<Defuzzifier> = &[
    (&["centroid", "coa"], Defuzzifier::Centroid),
    (&["bisector"], Defuzzifier::Bisector),
    (&["mom", "mean_of_maximum"], Defuzzifier::MeanOfMaximum),
    (
        &["som", "smallest_of_maximum"],
        Defuzzifier::SmallestOfMaximum,
    ),
    (
        &["lom", "largest_of_maximum"],
        Defuzzifier::LargestOfMaximum,
    ),
    (
        &["wtaver", "weighted_average"],
        Defuzzifier::WeightedAverage,
    ),
    (&["wtsum", "weighted_sum"], Defuzzifier::WeightedSum),
];
/// Reducers without parameters; `bmm` takes arguments and is handled apart.
pub(super) const REDUCERS: &Names<TypeReducer> = &[
    (&["km", "karnik_mendel"], TypeReducer::KarnikMendel),
    (&["ekm"], TypeReducer::Ekm),
    (&["wekm"], TypeReducer::Wekm),
    (&["iasc"], TypeReducer::Iasc),
    (&["eiasc"], TypeReducer::Eiasc),
    (&["eods"], TypeReducer::Eods),
    (&["direct"], TypeReducer::Direct),
    (&["exact"], TypeReducer::Exact),
    (&["wm", "wu_mendel"], TypeReducer::WuMendel),
    (&["nt", "nie_tan"], TypeReducer::NieTan),
];
pub(super) const OUT_OF_RANGE: &Names<OutOfRange> = &[
    (&["as_is", "asis"], OutOfRange::AsIs),
    (&["clamp"], OutOfRange::Clamp),
    (&["error"], OutOfRange::Error),
];
pub(super) const NAN_INPUT: &Names<NanInput> = &[
    (&["propagate"], NanInput::Propagate),
    (&["error"], NanInput::Error),
];
pub(super) const BOOLS: &Names<bool> = &[
    (&["true", "yes", "on"], true),
    (&["false", "no", "off"], false),
];
pub(super) const HEDGES: &Names<Hedge> = &[
    (&["not"], Hedge::Not),
    (&["very"], Hedge::Very),
    (&["somewhat"], Hedge::Somewhat),
    (&["extremely"], Hedge::Extremely),
    (&["seldom"], Hedge::Seldom),
    (&["any"], Hedge::Any),
];

/// One membership-function name: its aliases and parameters in positional order.
pub(super) struct ShapeSpec {
    /// The canonical name first, then aliases.
    pub(super) names: &'static [&'static str],
    /// Parameter names in positional order.
    pub(super) params: &'static [&'static str],
    pub(super) build: fn(&[f64]) -> Shape,
}

/// Every membership function by name. MATLAB's names (`trimf`, `gaussmf`, ...) take
/// MATLAB's parameter order (`gaussmf(sigma, c)`), which differs from the short names'
/// for `gaussmf`, `gauss2mf`, `gbellmf` and `sigmf`. `discrete` takes points and is
/// handled apart.
pub(super) const SHAPES: &[ShapeSpec] = &[
    ShapeSpec {
        names: &["tri", "trimf", "triangle"],
        params: &["a", "b", "c"],
        build: |p| Shape::Triangle {
            a: p[0],
            b: p[1],
            c: p[2],
        },
    },
    ShapeSpec {
        names: &["trap", "trapmf", "trapezoid"],
        params: &["a", "b", "c", "d"],
        build: |p| Shape::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
    },
    ShapeSpec {
        names: &["gauss", "gaussian"],
        params: &["mean", "sigma"],
        build: |p| Shape::Gaussian {
            mean: p[0],
            sigma: p[1],
        },
    },
    ShapeSpec {
        names: &["gaussmf"],
        params: &["sigma", "mean"],
        build: |p| Shape::Gaussian {
            mean: p[1],
            sigma: p[0],
        },
    },
    ShapeSpec {
        names: &["gauss2", "gaussian2", "gaussian_product"],
        params: &["mean1", "sigma1", "mean2", "sigma2"],
        build: |p| Shape::Gaussian2 {
            mean1: p[0],
            sigma1: p[1],
            mean2: p[2],
            sigma2: p[3],
        },
    },
    ShapeSpec {
        names: &["gauss2mf"],
        params: &["sigma1", "mean1", "sigma2", "mean2"],
        build: |p| Shape::Gaussian2 {
            mean1: p[1],
            sigma1: p[0],
            mean2: p[3],
            sigma2: p[2],
        },
    },
    ShapeSpec {
        names: &["gbell", "bell"],
        params: &["center", "width", "slope"],
        build: |p| Shape::Bell {
            center: p[0],
            width: p[1],
            slope: p[2],
        },
    },
    ShapeSpec {
        names: &["gbellmf"],
        params: &["width", "slope", "center"],
        build: |p| Shape::Bell {
            center: p[2],
            width: p[0],
            slope: p[1],
        },
    },
    ShapeSpec {
        names: &["sig", "sigmoid"],
        params: &["inflection", "slope"],
        build: |p| Shape::Sigmoid {
            inflection: p[0],
            slope: p[1],
        },
    },
    ShapeSpec {
        names: &["sigmf"],
        params: &["slope", "inflection"],
        build: |p| Shape::Sigmoid {
            inflection: p[1],
            slope: p[0],
        },
    },
    ShapeSpec {
        names: &["dsig", "dsigmf", "sigmoid_difference"],
        params: &["slope1", "inflection1", "slope2", "inflection2"],
        build: |p| Shape::DiffSigmoid {
            slope1: p[0],
            inflection1: p[1],
            slope2: p[2],
            inflection2: p[3],
        },
    },
    ShapeSpec {
        names: &["psig", "psigmf", "sigmoid_product"],
        params: &["slope1", "inflection1", "slope2", "inflection2"],
        build: |p| Shape::ProdSigmoid {
            slope1: p[0],
            inflection1: p[1],
            slope2: p[2],
            inflection2: p[3],
        },
    },
    ShapeSpec {
        names: &["smf", "s", "sshape"],
        params: &["start", "end"],
        build: |p| Shape::SShape {
            start: p[0],
            end: p[1],
        },
    },
    ShapeSpec {
        names: &["zmf", "z", "zshape"],
        params: &["start", "end"],
        build: |p| Shape::ZShape {
            start: p[0],
            end: p[1],
        },
    },
    ShapeSpec {
        names: &["pimf", "pi", "pishape"],
        params: &["a", "b", "c", "d"],
        build: |p| Shape::PiShape {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
    },
    ShapeSpec {
        names: &["ramp", "linsmf"],
        params: &["start", "end"],
        build: |p| Shape::Ramp {
            start: p[0],
            end: p[1],
        },
    },
    // MATLAB's linzmf(a, b) falls from 1 at a to 0 at b: a ramp from b to a.
    ShapeSpec {
        names: &["linzmf"],
        params: &["start", "end"],
        build: |p| Shape::Ramp {
            start: p[1],
            end: p[0],
        },
    },
    ShapeSpec {
        names: &["rect", "rectangle"],
        params: &["start", "end"],
        build: |p| Shape::Rectangle {
            start: p[0],
            end: p[1],
        },
    },
    ShapeSpec {
        names: &["cos", "cosine"],
        params: &["center", "width"],
        build: |p| Shape::Cosine {
            center: p[0],
            width: p[1],
        },
    },
    ShapeSpec {
        names: &["concave"],
        params: &["inflection", "end"],
        build: |p| Shape::Concave {
            inflection: p[0],
            end: p[1],
        },
    },
    ShapeSpec {
        names: &["spike"],
        params: &["center", "width"],
        build: |p| Shape::Spike {
            center: p[0],
            width: p[1],
        },
    },
    ShapeSpec {
        names: &["binary"],
        params: &["start", "direction"],
        build: |p| Shape::Binary {
            start: p[0],
            direction: p[1],
        },
    },
    ShapeSpec {
        names: &["constant", "const"],
        params: &["value"],
        build: |p| Shape::Constant { value: p[0] },
    },
];

/// The canonical names of every membership function, for messages.
pub(super) fn shape_names() -> Vec<&'static str> {
    let mut names: Vec<&str> = SHAPES.iter().map(|spec| spec.names[0]).collect();
    names.push("discrete");
    names
}

/// The canonical names of a table, for messages.
pub(super) fn listed<T>(table: &Names<T>) -> String {
    canonical(table).collect::<Vec<_>>().join(", ")
}

/// The engine's comparison for a comparison operator of the language.
pub(super) fn comparison(op: CmpOp) -> Comparison {
    match op {
        CmpOp::Ge => Comparison::GreaterOrEqual,
        CmpOp::Gt => Comparison::Greater,
        CmpOp::Le => Comparison::LessOrEqual,
        CmpOp::Lt => Comparison::Less,
        CmpOp::Eq => Comparison::Equal,
        CmpOp::Ne => Comparison::NotEqual,
    }
}
