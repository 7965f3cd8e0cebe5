//! Working memory of an evaluation.

use super::Plan;
use crate::exact::ExactScratch;
use crate::interval::Interval;
use crate::reduce::{Reduced, NO_SWITCH};
use alloc::vec;
use alloc::vec::Vec;

/// Working memory of [`Plan::eval`], reused across calls so that evaluation never allocates.
///
/// After an evaluation it also holds the type-reduced intervals ([`Scratch::reduced`]) and,
/// when recording is on ([`Scratch::set_recording`]), the memberships and firing strengths
/// the evaluation computed, which `explain` uses.
#[derive(Clone, Debug)]
pub struct Scratch {
    pub(crate) x: Vec<f64>,
    pub(crate) mu_lo: Vec<f64>,
    pub(crate) mu_hi: Vec<f64>,
    pub(crate) stack_lo: Vec<f64>,
    pub(crate) stack_hi: Vec<f64>,
    pub(crate) w_lo: Vec<f64>,
    pub(crate) w_hi: Vec<f64>,
    pub(crate) order: Vec<u32>,
    pub(crate) agg_lo: Vec<f64>,
    pub(crate) agg_hi: Vec<f64>,
    pub(crate) group_lo: Vec<f64>,
    pub(crate) group_hi: Vec<f64>,
    pub(crate) c_lo: Vec<f64>,
    pub(crate) c_hi: Vec<f64>,
    pub(crate) sorted: [Vec<f64>; 6],
    pub(crate) sort_left: Vec<u32>,
    pub(crate) sort_right: Vec<u32>,
    /// Sorted index of each point kept for type reduction (unfired points are left out).
    pub(crate) kept_left: Vec<u32>,
    pub(crate) kept_right: Vec<u32>,
    pub(crate) previous: Vec<f64>,
    pub(crate) reduced: Vec<Reduced>,
    pub(crate) exact: ExactScratch,
    /// Rules evaluated by the last sparse evaluation, ascending (`n_active` of them); the
    /// others have strength 0.
    pub(crate) active_rules: Vec<u32>,
    pub(crate) n_active: usize,
    /// True when a dense evaluation may have left non-zero strengths anywhere.
    pub(crate) w_dirty: bool,
    /// Indexed by slot: the active terms of each sparse input, from the input's first slot.
    pub(crate) active_terms: Vec<u32>,
    /// Indexed by input: how many terms are active.
    pub(crate) active_count: Vec<u32>,
    /// Whether evaluations keep every membership and strength (see `set_recording`).
    pub(crate) recording: bool,
    /// Odometer over the active terms of a grid's inputs.
    pub(crate) odometer: Vec<u32>,
    /// Stack of formula consequents.
    pub(crate) formula_stack: Vec<f64>,
    /// Indexed by link of one output: the strengths of the links sharing its set (see
    /// `Link::same_set`), merged into the first.
    pub(crate) merged: Vec<f64>,
}

impl Scratch {
    /// Working memory sized for `plan`.
    #[must_use]
    pub fn new(plan: &Plan) -> Self {
        let n_slots = plan.input_terms.len();
        let n_rules = plan.rules.len();
        let points = plan.max_points.max(1);
        let nan_reduced = Reduced {
            y: f64::NAN,
            y_l: f64::NAN,
            y_r: f64::NAN,
            l: NO_SWITCH,
            r: NO_SWITCH,
        };
        Scratch {
            x: vec![0.0; plan.inputs.len()],
            mu_lo: vec![0.0; n_slots],
            // The flat route keeps its hedged and negated grades after the slots'.
            mu_hi: vec![0.0; n_slots + super::flat::max_derived(plan)],
            stack_lo: vec![0.0; plan.max_stack.max(1)],
            stack_hi: vec![0.0; plan.max_stack.max(1)],
            w_lo: vec![0.0; n_rules],
            w_hi: vec![0.0; n_rules],
            order: vec![0; n_rules],
            agg_lo: vec![0.0; points],
            agg_hi: vec![0.0; points],
            group_lo: vec![0.0; plan.max_terms.max(1)],
            group_hi: vec![0.0; plan.max_terms.max(1)],
            c_lo: vec![0.0; points],
            c_hi: vec![0.0; points],
            sorted: core::array::from_fn(|_| vec![0.0; points]),
            sort_left: vec![0; points],
            sort_right: vec![0; points],
            kept_left: vec![0; points],
            kept_right: vec![0; points],
            previous: vec![f64::NAN; plan.outputs.len()],
            reduced: vec![nan_reduced; plan.outputs.len()],
            exact: ExactScratch::new(
                plan.max_exact_pieces,
                plan.max_exact_vertices,
                plan.max_terms,
            ),
            active_rules: vec![0; n_rules],
            n_active: 0,
            w_dirty: true,
            active_terms: vec![0; n_slots],
            active_count: vec![0; plan.inputs.len()],
            odometer: vec![0; plan.inputs.len()],
            recording: false,
            formula_stack: vec![0.0; plan.max_formula_stack.max(1)],
            merged: vec![
                0.0;
                plan.outputs
                    .iter()
                    .map(|output| output.links.len())
                    .max()
                    .unwrap_or(0)
            ],
        }
    }

    /// Turns recording on or off (off by default). With it on, every evaluation keeps the
    /// membership grade of every term and the firing strength of every rule for
    /// [`Scratch::membership`] and [`Scratch::firing`]; with it off, the fast kernels of
    /// rule tables compute them in registers and keep nothing, and type-1 max-min and
    /// max-product centroids aggregate in registers too. The outputs are the same bit for
    /// bit either way.
    pub fn set_recording(&mut self, on: bool) {
        self.recording = on;
    }

    /// True when recording is on (see [`Scratch::set_recording`]).
    #[must_use]
    pub fn is_recording(&self) -> bool {
        self.recording
    }

    /// Membership grades of the last evaluation, by slot (input terms flattened in order);
    /// see [`Plan::slot`]. Only meaningful after an evaluation with recording on.
    #[must_use]
    pub fn membership(&self, slot: usize) -> Interval {
        Interval::new(self.mu_lo[slot], self.mu_hi[slot])
    }

    /// Firing strength of a rule (all blocks' rules numbered in order) in the last
    /// evaluation, after weight and activation. Only meaningful after an evaluation with
    /// recording on.
    #[must_use]
    pub fn firing(&self, rule: usize) -> Interval {
        Interval::new(self.w_lo[rule], self.w_hi[rule])
    }

    /// The type-reduced result of an output in the last evaluation (for type-1 outputs
    /// `y_l = y_r = y` and no switch points), before the no-fire policy and range lock.
    #[must_use]
    pub fn reduced(&self, output: usize) -> Reduced {
        self.reduced[output]
    }

    /// Records `y` as the reduction of a type-1 (or point-reduced) output; returns it.
    #[inline]
    pub(crate) fn set_point(&mut self, output_idx: usize, y: f64) -> f64 {
        self.reduced[output_idx] = Reduced::point(y);
        y
    }

    /// Forgets previous outputs (for `NoFire::Previous`).
    pub fn reset(&mut self) {
        self.previous.fill(f64::NAN);
    }
}
