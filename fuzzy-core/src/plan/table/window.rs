//! The type-1 window kernel: a rule table of two `pairwise` inputs (at most two terms of
//! each can be non-zero at a point) whose only output is a weighted average with finite
//! conclusions, under the product or the minimum. The paper's T1 FPD is one.
//!
//! Everything an evaluation reads is copied into one struct at compile time, so that
//! [`Plan::try_eval`] goes from the inputs to the output without the general entry's
//! dispatch, `Option`s and lookups: the inputs stay in registers, each axis's window is a
//! count, and the four cells of the two windows are summed without branches. The steps
//! and their order are those of the general entry with `window_sums` in pair.rs, so the
//! results are the same bits (and equal to the dense path's, see the module docs).

use super::shapes::AxisShapes;
use super::*;

/// See the module docs.
#[derive(Clone, Debug)]
pub(crate) struct WindowKernel {
    /// By input: the range and its policy.
    admit: [InputPlan; 2],
    /// The slower-varying axis of the rule index, then the faster one.
    axes: [WindowAxis; 2],
    /// Conclusion and weight by cell, `outer_term * MAX_TERMS + inner_term`.
    value: [f64; MAX_TERMS * MAX_TERMS],
    weight: [f64; MAX_TERMS * MAX_TERMS],
    unit_weights: bool,
    weighted_sum: bool,
    minimum: bool,
}

/// One axis of a [`WindowKernel`].
#[derive(Clone, Debug)]
struct WindowAxis {
    input: usize,
    /// Support ends, ascending; `+inf` past the last term (never counted).
    hi: [f64; MAX_TERMS],
    /// The last window's first term: `terms - 2`.
    last: usize,
    shapes: AxisShapes,
}

impl WindowAxis {
    /// The axis's window at an admitted `x` (as `Axis::window`) and its two upper grades.
    #[inline(always)]
    fn grades(&self, x: f64) -> (usize, [f64; 2]) {
        let first = self.hi.iter().map(|&hi| usize::from(hi < x)).sum::<usize>();
        let j = first.min(self.last);
        (j, [self.shapes.upper(j, x), self.shapes.upper(j + 1, x)])
    }
}

impl Table {
    /// The [`WindowKernel`] of this table's plan, when it has one (see the module docs).
    pub(in crate::plan) fn window_kernel(&self, plan: &Plan) -> Option<WindowKernel> {
        let pair = self.pair.as_ref()?;
        let shapes = pair::windows(pair)?;
        let value = self.fused.as_deref()?;
        let minimum = match plan.blocks[self.block as usize].and {
            TNorm::Product => false,
            TNorm::Minimum => true,
            _ => return None,
        };
        if !self.finite_values || plan.inputs.len() != 2 || plan.outputs.len() != 1 {
            return None;
        }
        let (outer, inner) = (self.nest[0] as usize, self.nest[1] as usize);
        let axis = |pos: usize| WindowAxis {
            input: pair[pos].input,
            hi: pair[pos].hi,
            last: pair[pos].terms - 2,
            shapes: shapes[pos].clone(),
        };
        let mut kernel = WindowKernel {
            admit: [plan.inputs[0].clone(), plan.inputs[1].clone()],
            axes: [axis(outer), axis(inner)],
            value: [0.0; MAX_TERMS * MAX_TERMS],
            weight: [0.0; MAX_TERMS * MAX_TERMS],
            unit_weights: self.unit_weights,
            weighted_sum: self.weighted[0].as_ref()?.weighted_sum,
            minimum,
        };
        let (s_outer, s_inner) = (self.stride[outer] as usize, self.stride[inner] as usize);
        for i in 0..pair[outer].terms {
            for j in 0..pair[inner].terms {
                let cell = i * s_outer + j * s_inner;
                kernel.value[i * MAX_TERMS + j] = *value.get(cell)?;
                kernel.weight[i * MAX_TERMS + j] = *self.weight.get(cell)?;
            }
        }
        Some(kernel)
    }
}

impl Plan {
    /// [`Plan::try_eval`] by a [`WindowKernel`], lengths checked and not recording.
    #[inline(never)]
    pub(in crate::plan) fn eval_window(
        &self,
        kernel: &WindowKernel,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) -> core::result::Result<(), EvalError> {
        // Admitted in input order, so that the first refused input is the one reported.
        let mut x = [0.0; 2];
        for (input_idx, plan) in kernel.admit.iter().enumerate() {
            x[input_idx] = plan.admit(inputs[input_idx]);
            if x[input_idx].is_nan() {
                return self.refuse(input_idx, inputs[input_idx], outputs);
            }
        }
        let [outer, inner] = &kernel.axes;
        let (i, g_outer) = outer.grades(x[outer.input % 2]);
        let (j, g_inner) = inner.grades(x[inner.input % 2]);
        // The cells in rule order; an unfired one adds exact zeros (finite conclusions).
        // Both norms are symmetric, so the load order of their operands does not matter.
        let (mut sum_w, mut sum_wz) = (0.0, 0.0);
        for (a, &m_outer) in g_outer.iter().enumerate() {
            for (b, &m_inner) in g_inner.iter().enumerate() {
                let cell = ((i + a) * MAX_TERMS + j + b) % (MAX_TERMS * MAX_TERMS);
                let g = if kernel.minimum {
                    crate::norm::min_nan(m_outer, m_inner)
                } else {
                    m_outer * m_inner
                };
                let g = if kernel.unit_weights {
                    g
                } else {
                    kernel.weight[cell] * g
                };
                sum_w += g;
                sum_wz += g * kernel.value[cell];
            }
        }
        let reduced = super::infer::finish_weighted(sum_w, sum_wz, kernel.weighted_sum);
        scratch.reduced[0] = reduced;
        let mut result = Ok(());
        self.publish_y(0, reduced.y, scratch, outputs, &mut result);
        result
    }
}
