//! Type-1 membership grades of triangles and trapezoids with selects instead of branches:
//! which side of a term's peak the input falls on is a coin toss at every evaluation.

use super::*;
use crate::mf::Shape;
use crate::select::{slopes, trapezoid_select, triangle_select, Slopes};

/// How [`Plan::grade`] evaluates the term of a slot.
#[derive(Clone, Copy, Debug)]
pub(crate) enum SlotGrade {
    /// `height * triangle(a, b, c)`, by `triangle_select` (`eval_shape`'s bits).
    Triangle {
        a: f64,
        b: f64,
        c: f64,
        height: f64,
        slopes: Slopes,
    },
    /// `height * trapezoid(a, b, c, d)`, by `trapezoid_select`.
    Trapezoid {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
        height: f64,
        slopes: Slopes,
    },
    /// Other shapes, and every term of an IT2 plan: [`IntervalMf::eval`].
    General,
}

/// The [`SlotGrade`] of every slot.
pub(super) fn slot_grades(kind: SystemType, input_terms: &[IntervalMf]) -> Vec<SlotGrade> {
    input_terms
        .iter()
        .map(|mf| match kind {
            SystemType::Type1 => upper_grade(mf),
            SystemType::Interval2 => SlotGrade::General,
        })
        .collect()
}

/// The [`SlotGrade`] of a term's upper function.
pub(super) fn upper_grade(mf: &IntervalMf) -> SlotGrade {
    let height = mf.upper().height();
    match *mf.upper().shape() {
        Shape::Triangle { a, b, c } => SlotGrade::Triangle {
            a,
            b,
            c,
            height,
            slopes: slopes(b - a, c - b),
        },
        Shape::Trapezoid { a, b, c, d } => SlotGrade::Trapezoid {
            a,
            b,
            c,
            d,
            height,
            slopes: slopes(b - a, d - c),
        },
        _ => SlotGrade::General,
    }
}

impl Plan {
    /// The grade of the term in `slot` at `x` (type-1 systems evaluate the upper function
    /// only, as `height * shape`, which is [`crate::Mf::eval`]).
    #[inline]
    pub(crate) fn grade(&self, slot: usize, x: f64) -> Interval {
        let mf = &self.input_terms[slot];
        if self.kind == SystemType::Interval2 {
            return mf.eval(x);
        }
        // The selects assume a number (NaN takes `eval_shape`'s NaN rule).
        let g = match &self.slot_grades[slot] {
            _ if x.is_nan() => mf.eval_upper(x),
            &SlotGrade::Triangle {
                a,
                b,
                c,
                height,
                slopes,
            } => height * triangle_select(a, b, c, slopes, x),
            &SlotGrade::Trapezoid {
                a,
                b,
                c,
                d,
                height,
                slopes,
            } => height * trapezoid_select(a, b, c, d, slopes, x),
            SlotGrade::General => mf.eval_upper(x),
        };
        Interval::point(g)
    }
}
