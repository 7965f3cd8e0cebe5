//! Type-1 membership grades of triangles and trapezoids with selects instead of branches:
//! which side of a term's peak the input falls on is a coin toss at every evaluation.

use super::*;
use crate::mf::Shape;
use crate::select::{slopes, Slopes};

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

impl SlotGrade {
    /// A triangle or trapezoid as the trapezoid `[a, b, c, d]` (a triangle is `[a, b, b, c]`),
    /// its height and slopes; `None` for [`SlotGrade::General`].
    pub(crate) fn as_trapezoid(&self) -> Option<([f64; 4], f64, Slopes)> {
        match *self {
            SlotGrade::Triangle {
                a,
                b,
                c,
                height,
                slopes,
            } => Some(([a, b, b, c], height, slopes)),
            SlotGrade::Trapezoid {
                a,
                b,
                c,
                d,
                height,
                slopes,
            } => Some(([a, b, c, d], height, slopes)),
            SlotGrade::General => None,
        }
    }
}

/// How [`Plan::grade`] evaluates the term of a slot: type-1 triangles and trapezoids with
/// finite feet by one branch-free kernel (a triangle is the trapezoid `[a, b, b, c]`);
/// type-1 Gaussians, bells and sigmoids by `mf.rs`'s own functions on parameters read
/// here; the rest, and every term of an IT2 plan, by [`IntervalMf::eval`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct SlotKernel {
    kernel: Kernel,
    /// The input whose value the slot grades.
    pub(crate) input: u32,
    /// The feet `a`, `d` and the left end of the plateau `b` of the upper function; the
    /// centre of a Gaussian or bell, the inflection of a sigmoid; the ends of a ramp, of
    /// an S or Z spline, or of a pi spline's rise, in `a` and `b`.
    a: f64,
    b: f64,
    d: f64,
    /// Indexed by side (0 rising, 1 falling): the side's numerator is
    /// `sign[k] * x + offset[k]`, which is `x - a` and `d - x` exactly (`x + (-a)` is
    /// `x - a` in IEEE arithmetic, and `1 * x`, `-1 * x` are exact). Arrays read by index,
    /// not selects, which the compiler turns into branches.
    sign: [f64; 2],
    offset: [f64; 2],
    /// Widths of the rising and falling sides, or their exact reciprocals for
    /// [`Kernel::Multiply`] (see [`Slopes`]); a Gaussian's sigma, a bell's width and power
    /// (twice its slope), a sigmoid's slope, the ends of a pi spline's fall.
    widths: [f64; 2],
    height: f64,
}

/// Which arithmetic a [`SlotKernel`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kernel {
    /// `finite_trapezoid`, dividing by the widths.
    Divide,
    /// `finite_trapezoid`, multiplying by the reciprocals.
    Multiply,
    /// `mf::gaussian`.
    Gaussian,
    /// `mf::bell`.
    Bell,
    /// `mf::sigmoid`.
    Sigmoid,
    /// `mf::ramp` from `a` to `b`.
    Ramp,
    /// `mf::s_curve` from `a` to `b`.
    SShape,
    /// `mf::z_curve` from `a` to `b`.
    ZShape,
    /// `mf::s_curve` from `a` to `b` times `mf::z_curve` from `widths[0]` to `widths[1]`.
    PiShape,
    /// [`IntervalMf::eval`] (of the upper function alone in type-1 plans).
    General,
}

impl SlotKernel {
    /// True unless the slot takes [`Kernel::General`].
    pub(super) fn is_inline(&self) -> bool {
        self.kernel != Kernel::General
    }

    /// The grade of the kernel's function at a non-NaN `x`; `None` for
    /// [`Kernel::General`].
    #[inline(always)]
    pub(super) fn grade(&self, x: f64) -> Option<f64> {
        self.unit(x).map(|unit| self.height * unit)
    }

    /// The grade of the kernel's shape at height 1 at a non-NaN `x`; `None` for
    /// [`Kernel::General`].
    #[inline(always)]
    fn unit(&self, x: f64) -> Option<f64> {
        Some(match self.kernel {
            Kernel::Divide => finite_trapezoid::<false>(self, x),
            Kernel::Multiply => finite_trapezoid::<true>(self, x),
            Kernel::Gaussian => crate::mf::gaussian(x, self.a, self.widths[0]),
            Kernel::Bell => crate::mf::bell(x, self.a, self.widths[0], self.widths[1]),
            Kernel::Sigmoid => crate::mf::sigmoid(x, self.a, self.widths[0]),
            Kernel::Ramp => crate::mf::ramp(x, self.a, self.b),
            Kernel::SShape => crate::mf::s_curve(x, self.a, self.b),
            Kernel::ZShape => crate::mf::z_curve(x, self.a, self.b),
            Kernel::PiShape => {
                crate::mf::s_curve(x, self.a, self.b)
                    * crate::mf::z_curve(x, self.widths[0], self.widths[1])
            }
            Kernel::General => return None,
        })
    }
}

/// The [`SlotKernel`] of every slot of `inputs`.
pub(super) fn slot_grades(
    kind: SystemType,
    inputs: &[InputPlan],
    input_terms: &[IntervalMf],
) -> Vec<SlotKernel> {
    let mut kernels = Vec::with_capacity(input_terms.len());
    for (input_idx, input) in inputs.iter().enumerate() {
        for mf in &input_terms[input.slots.start as usize..input.slots.end as usize] {
            let kernel = match kind {
                SystemType::Type1 => {
                    smooth_kernel(mf).unwrap_or_else(|| slot_kernel(upper_grade(mf)))
                }
                SystemType::Interval2 => slot_kernel(SlotGrade::General),
            };
            kernels.push(SlotKernel {
                input: input_idx as u32,
                ..kernel
            });
        }
    }
    kernels
}

/// The [`SlotKernel`] of a term's upper shape. Infinite feet (`a = -inf` or `d = inf`)
/// are shoulders, which `finite_trapezoid` leaves out, so they take the general path.
fn slot_kernel(grade: SlotGrade) -> SlotKernel {
    let general = SlotKernel {
        kernel: Kernel::General,
        input: 0,
        a: 0.0,
        b: 0.0,
        d: 0.0,
        sign: [1.0, -1.0],
        offset: [0.0; 2],
        widths: [1.0; 2],
        height: 0.0,
    };
    let Some(([a, b, c, d], height, slopes)) = grade.as_trapezoid() else {
        return general;
    };
    if !(a.is_finite() && d.is_finite()) {
        return general;
    }
    let (kernel, widths) = match slopes {
        Some(reciprocals) => (Kernel::Multiply, reciprocals),
        None => (Kernel::Divide, [b - a, d - c]),
    };
    SlotKernel {
        kernel,
        a,
        b,
        d,
        offset: [-a, d],
        widths,
        height,
        ..general
    }
}

/// The [`SlotKernel`] of a type-1 term whose upper function is a Gaussian, a bell, a
/// sigmoid, a ramp or an S, Z or pi spline; `None` for other shapes.
fn smooth_kernel(mf: &IntervalMf) -> Option<SlotKernel> {
    let (kernel, a, b, widths) = match *mf.upper().shape() {
        Shape::Gaussian { mean, sigma } => (Kernel::Gaussian, mean, 0.0, [sigma, 0.0]),
        Shape::Bell {
            center,
            width,
            slope,
        } => (Kernel::Bell, center, 0.0, [width, 2.0 * slope]),
        Shape::Sigmoid { inflection, slope } => (Kernel::Sigmoid, inflection, 0.0, [slope, 0.0]),
        Shape::Ramp { start, end } => (Kernel::Ramp, start, end, [0.0; 2]),
        Shape::SShape { start, end } => (Kernel::SShape, start, end, [0.0; 2]),
        Shape::ZShape { start, end } => (Kernel::ZShape, start, end, [0.0; 2]),
        Shape::PiShape { a, b, c, d } => (Kernel::PiShape, a, b, [c, d]),
        _ => return None,
    };
    Some(SlotKernel {
        kernel,
        a,
        b,
        widths,
        height: mf.upper().height(),
        ..slot_kernel(SlotGrade::General)
    })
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
    #[inline(always)]
    pub(crate) fn grade(&self, slot: usize, x: f64) -> Interval {
        self.grade_by(&self.slot_grades[slot], slot, x)
    }

    /// [`Plan::grade`] with the slot's kernel at hand (loops over an input's slots zip
    /// them).
    #[inline(always)]
    pub(crate) fn grade_by(&self, slot_kernel: &SlotKernel, slot: usize, x: f64) -> Interval {
        // The kernels assume a number (NaN takes `eval_shape`'s NaN rule).
        if x.is_nan() {
            return self.grade_general(slot, x);
        }
        match slot_kernel.grade(x) {
            Some(grade) => Interval::point(grade),
            None => self.grade_general(slot, x),
        }
    }

    /// Every slot's grade at its input's admitted value (`scratch.x`): one pass over the
    /// slots, each reading its input by index.
    pub(super) fn dense_memberships(&self, scratch: &mut Scratch) {
        let n = self.slot_grades.len();
        let (x, mu_lo, mu_hi) = (&scratch.x, &mut scratch.mu_lo[..n], &mut scratch.mu_hi[..n]);
        for (slot, ((kernel, lo), hi)) in self.slot_grades.iter().zip(mu_lo).zip(mu_hi).enumerate()
        {
            let grade = self.grade_by(kernel, slot, x[kernel.input as usize]);
            *lo = grade.lower;
            *hi = grade.upper;
        }
    }

    /// The grades of a sparse plan: the inputs with a sparse table grade the terms whose
    /// support holds the value, the others every term.
    pub(super) fn sparse_or_dense_memberships(&self, tables: &Sparse, scratch: &mut Scratch) {
        for (input_idx, plan) in self.inputs.iter().enumerate() {
            let x = scratch.x[input_idx];
            match &tables.inputs[input_idx] {
                Some(table) => self.sparse_memberships(input_idx, table, x, scratch),
                None => {
                    for slot in plan.slots.start as usize..plan.slots.end as usize {
                        let grade = self.grade(slot, x);
                        scratch.mu_lo[slot] = grade.lower;
                        scratch.mu_hi[slot] = grade.upper;
                    }
                }
            }
        }
    }

    /// [`Plan::grade`] by the term's own evaluation, out of line so that the kernels inline.
    #[inline(never)]
    pub(super) fn grade_general(&self, slot: usize, x: f64) -> Interval {
        let mf = &self.input_terms[slot];
        match self.kind {
            SystemType::Type1 => Interval::point(mf.eval_upper(x)),
            SystemType::Interval2 => mf.eval(x),
        }
    }
}

/// `mf.rs`'s unit trapezoid `[a, b, c, d]` at a non-NaN `x`, for finite `a` and `d` (no
/// infinite shoulder), without branches: which side of the peak x falls on is a coin toss
/// at every evaluation.
///
/// Left of `b` it is the rising side's `(x - a) / (b - a)`, from `b` on the falling side's
/// `(d - x) / (d - c)` (or the numerators times the exact reciprocals when `RECIPROCAL`),
/// capped at 1, and 0 outside `[a, d]`. The cap is `mf.rs`'s plateau: rounding is
/// monotone, so the rising side is at most 1 left of `b` (`fl(x - a) <= fl(b - a)`), and
/// the falling side is at least 1 up to `c` (`fl(d - x) >= fl(d - c)`, and NaN or inf for
/// a vertical edge `c == d`, which the cap turns into 1) and at most 1 past it. `mf.rs`'s
/// triangle is the trapezoid with `c == b`: it is 1 at `x == b` either way.
#[inline(always)]
fn finite_trapezoid<const RECIPROCAL: bool>(slot_kernel: &SlotKernel, x: f64) -> f64 {
    let k = usize::from(x >= slot_kernel.b);
    let num = slot_kernel.sign[k] * x + slot_kernel.offset[k];
    let width = slot_kernel.widths[k];
    let v = if RECIPROCAL { num * width } else { num / width };
    // NaN (a vertical falling edge at x) gives 1.
    let v = if v < 1.0 { v } else { 1.0 };
    // `|`, not `||`: no branch.
    if (x < slot_kernel.a) | (x > slot_kernel.d) {
        0.0
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mf::Mf;

    /// The neighbours of `x` one ulp away (through zero and the infinities as the bits go).
    fn around(x: f64) -> [f64; 3] {
        let bits = x.to_bits();
        [
            f64::from_bits(bits.wrapping_sub(1)),
            x,
            f64::from_bits(bits.wrapping_add(1)),
        ]
    }

    /// The kernels give `Mf::eval`'s bits at and around the corners, at signed zeros,
    /// huge and infinite inputs, for triangles and trapezoids with vertical edges, spikes,
    /// huge and subnormal widths and power-of-two widths (the reciprocal kernel).
    #[test]
    fn kernels_are_mf_eval_bit_for_bit() {
        let shapes = [
            Shape::Triangle {
                a: 0.0,
                b: 5.0,
                c: 10.0,
            },
            Shape::Triangle {
                a: 2.5,
                b: 5.0,
                c: 7.5,
            },
            Shape::Triangle {
                a: 0.0,
                b: 0.0,
                c: 5.0,
            },
            Shape::Triangle {
                a: 0.0,
                b: 5.0,
                c: 5.0,
            },
            Shape::Triangle {
                a: 1.0,
                b: 1.0,
                c: 1.0,
            },
            Shape::Triangle {
                a: -1.0,
                b: 0.0,
                c: 1.0,
            },
            Shape::Triangle {
                a: -0.5,
                b: 0.0,
                c: 0.5,
            },
            Shape::Triangle {
                a: -1e300,
                b: 0.0,
                c: 1e300,
            },
            Shape::Triangle {
                a: -1e-310,
                b: 0.0,
                c: 1e-310,
            },
            Shape::Triangle {
                a: f64::NEG_INFINITY,
                b: 0.0,
                c: 1.0,
            },
            Shape::Trapezoid {
                a: 0.0,
                b: 0.0,
                c: 2.5,
                d: 5.0,
            },
            Shape::Trapezoid {
                a: 5.0,
                b: 7.5,
                c: 10.0,
                d: 10.0,
            },
            Shape::Trapezoid {
                a: 0.0,
                b: 0.0,
                c: 10.0,
                d: 10.0,
            },
            Shape::Trapezoid {
                a: 0.1,
                b: 0.2,
                c: 0.3,
                d: 0.7,
            },
            Shape::Trapezoid {
                a: -2.0,
                b: -1.0,
                c: 1.0,
                d: 2.0,
            },
            Shape::Trapezoid {
                a: -1.0,
                b: 0.0,
                c: 0.0,
                d: 1.0,
            },
            Shape::Trapezoid {
                a: 3.0,
                b: 3.0,
                c: 3.0,
                d: 3.0,
            },
            Shape::Trapezoid {
                a: 0.0,
                b: 1.0,
                c: 2.0,
                d: f64::INFINITY,
            },
        ];
        let mut inlined = 0;
        for shape in shapes {
            for height in [1.0, 0.7] {
                let Ok(mf) = Mf::new(shape.clone()).and_then(|mf| mf.with_height(height)) else {
                    continue;
                };
                let slot_kernel = slot_kernel(upper_grade(&IntervalMf::from_type1(mf.clone())));
                let (a, b, c, d) = match shape {
                    Shape::Triangle { a, b, c } => (a, b, b, c),
                    Shape::Trapezoid { a, b, c, d } => (a, b, c, d),
                    _ => unreachable!("only triangles and trapezoids above"),
                };
                if slot_kernel.kernel == Kernel::General {
                    assert!(!(a.is_finite() && d.is_finite()), "{shape:?} inlines");
                    continue;
                }
                inlined += 1;
                let mut xs = vec![0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::MAX];
                xs.extend([-f64::MAX, 1e-300, -1e-300, 0.5 * (a + b), 0.5 * (c + d)]);
                for corner in [a, b, c, d] {
                    xs.extend(around(corner));
                    xs.extend(around(-corner));
                }
                // The kernels assume a number (`Plan::grade` sends NaN elsewhere).
                for x in xs.into_iter().filter(|x| !x.is_nan()) {
                    let got = slot_kernel.height * slot_kernel.unit(x).expect("inlined");
                    let want = mf.eval(x);
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "{shape:?} height {height} at {x:e}: {got:e}, want {want:e}"
                    );
                }
            }
        }
        assert_eq!(
            inlined,
            2 * 16,
            "every finite shape above is valid and inlined"
        );
    }

    /// Gaussians, bells, sigmoids and splines give `Mf::eval`'s bits, their parameters
    /// read right.
    #[test]
    fn smooth_kernels_are_mf_eval_bit_for_bit() {
        let shapes = [
            Shape::Gaussian {
                mean: 5.0,
                sigma: 1.5,
            },
            Shape::Gaussian {
                mean: -0.3,
                sigma: 1e-3,
            },
            Shape::Bell {
                center: 2.0,
                width: 3.0,
                slope: 2.5,
            },
            Shape::Bell {
                center: 0.0,
                width: 0.5,
                slope: 1.0,
            },
            Shape::Sigmoid {
                inflection: 4.0,
                slope: -3.0,
            },
            Shape::Sigmoid {
                inflection: 0.0,
                slope: 20.0,
            },
            Shape::SShape {
                start: -1.0,
                end: 2.0,
            },
            Shape::Ramp {
                start: 0.0,
                end: 1.0,
            },
            Shape::Ramp {
                start: 3.0,
                end: -1.5,
            },
            Shape::Ramp {
                start: 0.5,
                end: 0.5,
            },
            Shape::SShape {
                start: 1.0,
                end: 1.0,
            },
            Shape::ZShape {
                start: 0.5,
                end: 3.7,
            },
            Shape::PiShape {
                a: -2.0,
                b: 0.0,
                c: 0.0,
                d: 4.0,
            },
            Shape::PiShape {
                a: 0.5,
                b: 1.0,
                c: 2.5,
                d: 3.0,
            },
        ];
        let mut xs = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            1e-300,
        ];
        xs.extend((-40..=40).map(|i| f64::from(i) * 0.37));
        for shape in shapes {
            for height in [1.0, 0.7] {
                let mf = Mf::new(shape.clone()).unwrap().with_height(height).unwrap();
                let slot_kernel = smooth_kernel(&IntervalMf::from_type1(mf.clone())).unwrap();
                for &x in &xs {
                    let got = slot_kernel.height * slot_kernel.unit(x).unwrap();
                    assert_eq!(got.to_bits(), mf.eval(x).to_bits(), "{shape:?} at {x:e}");
                }
            }
        }
    }
}
