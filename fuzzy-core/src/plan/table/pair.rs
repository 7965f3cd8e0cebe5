//! The kernels of two-input tables (at most `MAX_TERMS` terms each): grades on
//! fixed-size arrays, the fired cells in registers.

use super::shapes::AxisShapes;
use super::*;
use crate::reduce::SortedFirings;

impl Plan {
    /// [`Plan::fire_table`] for a two-input table, `and` given as a function so that the
    /// common norms are inlined. Grades are computed into fixed-size arrays (no bounds
    /// checks), then published to the scratch. With a fast weighted first output, its
    /// sums are accumulated here, in the rule order `infer_table` would use.
    #[inline(always)]
    pub(super) fn fire_pair(
        &self,
        table: &Table,
        pair: &[Axis; 2],
        scratch: &mut Scratch,
        and: impl Fn(f64, f64) -> f64,
    ) -> Option<(f64, f64)> {
        let PairGrades {
            lo: mu_lo,
            hi: mu_hi,
            first,
            last,
        } = pair_grades(self, pair, &scratch.x);
        for (pos, axis) in pair.iter().enumerate() {
            let base = axis.base;
            let stale = (scratch.active_count[axis.input] as usize).min(MAX_TERMS);
            for &term in &scratch.active_terms[base..base + stale] {
                scratch.mu_lo[base + term as usize] = 0.0;
                scratch.mu_hi[base + term as usize] = 0.0;
            }
            let (lo, hi) = (first[pos], last[pos]);
            scratch.mu_lo[base + lo..base + hi].copy_from_slice(&mu_lo[pos][lo..hi]);
            scratch.mu_hi[base + lo..base + hi].copy_from_slice(&mu_hi[pos][lo..hi]);
            for (k, term) in scratch.active_terms[base..base + hi - lo]
                .iter_mut()
                .enumerate()
            {
                *term = (lo + k) as u32;
            }
            scratch.active_count[axis.input] = (hi - lo) as u32;
        }
        let (outer, inner) = (table.nest[0] as usize, table.nest[1] as usize);
        let (s_outer, s_inner) = (table.stride[outer] as usize, table.stride[inner] as usize);
        let fused = table.fused.as_deref();
        let (mut sum_w, mut sum_wz) = (0.0, 0.0);
        let mut n_active = 0;
        for i in first[outer]..last[outer] {
            for j in first[inner]..last[inner] {
                let cell = i * s_outer + j * s_inner;
                let rule_idx = table.first_rule as usize + cell;
                let (t0, t1) = if outer == 0 { (i, j) } else { (j, i) };
                // The `and` chain in load order, as `rule_grade`.
                let lo = and(mu_lo[0][t0], mu_lo[1][t1]);
                let hi = and(mu_hi[0][t0], mu_hi[1][t1]);
                let weight = table.weight[cell];
                let g = weight * hi;
                scratch.w_lo[rule_idx] = weight * ordered_lower(Interval::new(lo, hi));
                scratch.w_hi[rule_idx] = g;
                scratch.active_rules[n_active] = rule_idx as u32;
                n_active += 1;
                if let Some(value) = fused {
                    if g > 0.0 {
                        sum_w += g;
                        sum_wz += g * value[cell];
                    }
                }
            }
        }
        scratch.n_active = n_active;
        fused.map(|_| (sum_w, sum_wz))
    }

    /// [`Plan::try_eval`] (lengths checked, not recording) by the pair kernels: the two
    /// inputs admitted in order and kept in registers, then [`Plan::eval_pair`]. `None`
    /// where the pair kernel does not cover the plan or the point (the general entry then
    /// starts over).
    #[inline(never)]
    pub(in crate::plan) fn eval_pair_entry(
        &self,
        table: &Table,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) -> Option<core::result::Result<(), EvalError>> {
        let x = match admit_two(&self.inputs, inputs) {
            Ok(x) => x,
            Err(input_idx) => return Some(self.refuse(input_idx, inputs[input_idx], outputs)),
        };
        let y = self.eval_pair(table, &x, scratch)?;
        let mut result = Ok(());
        self.publish_y(0, y, scratch, outputs, &mut result);
        Some(result)
    }

    /// The only output of a two-input table, computed in registers without recording, or
    /// `None` when the pair kernel does not cover the plan (see [`Scratch::set_recording`]).
    #[inline(always)]
    pub(in crate::plan) fn eval_pair(
        &self,
        table: &Table,
        x: &[f64; 2],
        scratch: &mut Scratch,
    ) -> Option<f64> {
        let pair = table.pair.as_ref()?;
        let and = self.blocks[table.block as usize].and;
        if let Some(value) = &table.fused {
            let (sum_w, sum_wz) = match and {
                TNorm::Product => pair_sums(table, pair, value, self, x, |a, b| a * b),
                TNorm::Minimum => pair_sums(table, pair, value, self, x, crate::norm::min_nan),
                and => pair_sums(table, pair, value, self, x, |a, b| and.apply(a, b)),
            };
            let weighted_sum = table.weighted[0].as_ref().is_some_and(|w| w.weighted_sum);
            let reduced = super::infer::finish_weighted(sum_w, sum_wz, weighted_sum);
            scratch.reduced[0] = reduced;
            return Some(reduced.y);
        }
        let cos = table.cos.as_ref()?;
        let OutputKind::Sugeno { reducer, .. } = &self.outputs[0].kind else {
            return None;
        };
        if !reducer.ignores_unfired() {
            return None;
        }
        match and {
            TNorm::Product => pair_cos(table, pair, cos, *reducer, self, x, scratch, |a, b| a * b),
            TNorm::Minimum => pair_cos(
                table,
                pair,
                cos,
                *reducer,
                self,
                x,
                scratch,
                crate::norm::min_nan,
            ),
            and => pair_cos(table, pair, cos, *reducer, self, x, scratch, |a, b| {
                and.apply(a, b)
            }),
        }
    }
}

/// The grades of a pair's active terms, in fixed-size arrays indexed by load position and
/// term, and each input's active run `first..last`.
struct PairGrades {
    lo: [[f64; MAX_TERMS]; 2],
    hi: [[f64; MAX_TERMS]; 2],
    first: [usize; 2],
    last: [usize; 2],
}

/// The [`PairGrades`] of a pair at the admitted inputs `x`.
#[inline(always)]
fn pair_grades(plan: &Plan, pair: &[Axis; 2], x: &[f64]) -> PairGrades {
    let mut g = PairGrades {
        lo: [[0.0; MAX_TERMS]; 2],
        hi: [[0.0; MAX_TERMS]; 2],
        first: [0; 2],
        last: [0; 2],
    };
    for (pos, axis) in pair.iter().enumerate() {
        let x = x[axis.input];
        let (lo, hi) = match &axis.shapes {
            Some(shapes) => {
                let (lo, hi) = axis.active(x);
                for term in lo..hi {
                    (g.lo[pos][term], g.hi[pos][term]) = shapes.both(term, x);
                }
                (lo, hi)
            }
            None => {
                let (lo, hi) = axis.active(x);
                for term in lo..hi {
                    let grade = plan.table_grade(axis.grade[term], axis.base + term, x);
                    g.lo[pos][term] = grade.lower;
                    g.hi[pos][term] = grade.upper;
                }
                (lo, hi)
            }
        };
        g.first[pos] = lo;
        g.last[pos] = hi;
    }
    g
}

/// The sums of a type-1 weighted average over a pair's fired cells, in rule order, as
/// `weighted` in infer.rs.
#[inline(always)]
fn pair_sums(
    table: &Table,
    pair: &[Axis; 2],
    value: &[f64],
    plan: &Plan,
    x: &[f64],
    and: impl Fn(f64, f64) -> f64,
) -> (f64, f64) {
    if let (Some(shapes), true) = (windows(pair), table.finite_values) {
        return window_sums(table, pair, shapes, value, x, and);
    }
    let PairGrades {
        hi: mu,
        first,
        last,
        ..
    } = pair_grades(plan, pair, x);
    let (outer, inner) = (table.nest[0] as usize, table.nest[1] as usize);
    let (s_outer, s_inner) = (table.stride[outer] as usize, table.stride[inner] as usize);
    let (mut sum_w, mut sum_wz) = (0.0, 0.0);
    for i in first[outer]..last[outer] {
        for j in first[inner]..last[inner] {
            let cell = i * s_outer + j * s_inner;
            let (t0, t1) = if outer == 0 { (i, j) } else { (j, i) };
            // The `and` chain in load order, as `rule_grade`; then the weight (1 * x = x
            // exactly, so unit weights are skipped).
            let g = and(mu[0][t0], mu[1][t1]);
            let g = if table.unit_weights {
                g
            } else {
                table.weight[cell] * g
            };
            if g > 0.0 {
                sum_w += g;
                sum_wz += g * value[cell];
            }
        }
    }
    (sum_w, sum_wz)
}

/// The shapes of a pair whose two axes are both `pairwise`: their two-term windows hold
/// every fired cell.
#[inline(always)]
pub(super) fn windows(pair: &[Axis; 2]) -> Option<[&AxisShapes; 2]> {
    match pair {
        [Axis {
            shapes: Some(first),
            pairwise: true,
            ..
        }, Axis {
            shapes: Some(second),
            pairwise: true,
            ..
        }] => Some([first, second]),
        _ => None,
    }
}

/// [`pair_sums`] on two `pairwise` axes: the 2 x 2 cells of each input's two terms that can
/// be non-zero, with no branches. A cell that did not fire adds exact zeros (its strength
/// is 0 under any t-norm, and its conclusion finite), which leave the sums' bits as they
/// are: the same sums as over the fired cells, in the same order.
#[inline(always)]
fn window_sums(
    table: &Table,
    pair: &[Axis; 2],
    shapes: [&AxisShapes; 2],
    value: &[f64],
    x: &[f64],
    and: impl Fn(f64, f64) -> f64,
) -> (f64, f64) {
    let mut mu = [[0.0; 2]; 2];
    let mut start = [0; 2];
    for pos in 0..2 {
        let axis = &pair[pos];
        let x = x[axis.input];
        let j = axis.window(x);
        mu[pos] = [shapes[pos].upper(j, x), shapes[pos].upper(j + 1, x)];
        start[pos] = j;
    }
    let (outer, inner) = (table.nest[0] as usize, table.nest[1] as usize);
    let (s_outer, s_inner) = (table.stride[outer] as usize, table.stride[inner] as usize);
    let (mut sum_w, mut sum_wz) = (0.0, 0.0);
    for a in 0..2 {
        for b in 0..2 {
            let cell = (start[outer] + a) * s_outer + (start[inner] + b) * s_inner;
            let (m0, m1) = if outer == 0 {
                (mu[0][a], mu[1][b])
            } else {
                (mu[0][b], mu[1][a])
            };
            let g = and(m0, m1);
            let g = if table.unit_weights {
                g
            } else {
                table.weight[cell] * g
            };
            sum_w += g;
            sum_wz += g * value[cell];
        }
    }
    (sum_w, sum_wz)
}

/// Most fired cells [`pair_cos`] keeps on the stack; more (wide, overlapping terms) take
/// the general path.
const MAX_CELLS: usize = 16;

/// The cells of a pair whose upper strength is not 0, in rule order, with their weighted
/// lower and upper strengths; or, on two `pairwise` axes, the four cells of a window
/// whether they fired or not (`window` tells which; the unfired have `w_hi == 0`).
struct Fired {
    n: usize,
    cells: [u32; MAX_CELLS],
    w_lo: [f64; MAX_CELLS],
    w_hi: [f64; MAX_CELLS],
    window: Option<usize>,
}

impl Fired {
    /// Keeps `cell` unless its upper strength is 0 (written either way, counted only if
    /// kept: no branch).
    #[inline(always)]
    fn keep(&mut self, cell: usize, lo: f64, hi: f64, weight: f64) {
        let hi_w = self.put(self.n % MAX_CELLS, cell, lo, hi, weight);
        self.n += usize::from(hi_w != 0.0);
    }

    /// Writes `cell` at `at`; returns its weighted upper strength.
    #[inline(always)]
    fn put(&mut self, at: usize, cell: usize, lo: f64, hi: f64, weight: f64) -> f64 {
        let hi_w = weight * hi;
        self.cells[at] = cell as u32;
        self.w_lo[at] = weight * ordered_lower(Interval::new(lo, hi));
        self.w_hi[at] = hi_w;
        hi_w
    }
}

/// One end's sorted order of a window's four cells (see [`window_orders`]), with each
/// cell's consequent end and rank in that order: read without lookups per call.
#[derive(Clone, Copy, Debug)]
pub(super) struct WindowOrder {
    /// Cells numbered as [`window_cells`] writes them, ascending by rank.
    cells: [u8; 4],
    c: [f64; 4],
    pub(super) rank: [u32; 4],
}

/// For each window of two `pairwise` axes, its four cells (numbered `2 * a + b` for the
/// outer term `start + a` and the inner term `start + b`, as [`window_cells`] writes them)
/// in the ascending order of the left ends and of the right ends. Empty unless both axes
/// are `pairwise` and every end is finite. Windows are numbered `outer_start * (inner_terms - 1) + inner_start`.
pub(super) fn window_orders(
    pair: &[Axis; 2],
    nest: &[u32],
    stride: &[u32],
    cos: &CosTable,
) -> Vec<[WindowOrder; 2]> {
    // A window's unfired cells add `0 * c` to the point reducers' sums: zeros only where
    // `c` is finite.
    let finite = cos.left_c.iter().chain(&cos.right_c).all(|c| c.is_finite());
    if windows(pair).is_none() || !finite {
        return Vec::new();
    }
    let (outer, inner) = (nest[0] as usize, nest[1] as usize);
    let (s_outer, s_inner) = (stride[outer] as usize, stride[inner] as usize);
    let mut orders = Vec::new();
    for i in 0..pair[outer].terms - 1 {
        for j in 0..pair[inner].terms - 1 {
            let cell =
                |p: u8| (i + usize::from(p / 2)) * s_outer + (j + usize::from(p % 2)) * s_inner;
            let order = |rank: &[u32], ends: &[f64]| {
                let mut cells = [0, 1, 2, 3];
                cells.sort_by_key(|&p| rank.get(cell(p)).copied().unwrap_or(u32::MAX));
                WindowOrder {
                    cells,
                    c: cells.map(|p| ends.get(cell(p)).copied().unwrap_or(f64::NAN)),
                    rank: cells.map(|p| rank.get(cell(p)).copied().unwrap_or(u32::MAX)),
                }
            };
            orders.push([
                order(&cos.left_rank, &cos.left_c),
                order(&cos.right_rank, &cos.right_c),
            ]);
        }
    }
    orders
}

/// [`Fired`] cells of two `pairwise` axes: the 2 x 2 cells of their windows. True when
/// some upper strength is positive.
#[inline(always)]
fn window_cells(
    table: &Table,
    pair: &[Axis; 2],
    shapes: [&AxisShapes; 2],
    x: &[f64],
    and: &impl Fn(f64, f64) -> f64,
    fired: &mut Fired,
) -> bool {
    let mut mu_lo = [[0.0; 2]; 2];
    let mut mu_hi = [[0.0; 2]; 2];
    let mut start = [0; 2];
    for pos in 0..2 {
        let axis = &pair[pos];
        let x = x[axis.input];
        let j = axis.window(x);
        for t in 0..2 {
            (mu_lo[pos][t], mu_hi[pos][t]) = shapes[pos].both(j + t, x);
        }
        start[pos] = j;
    }
    let (outer, inner) = (table.nest[0] as usize, table.nest[1] as usize);
    let (s_outer, s_inner) = (table.stride[outer] as usize, table.stride[inner] as usize);
    let mut any = false;
    for a in 0..2 {
        for b in 0..2 {
            let cell = (start[outer] + a) * s_outer + (start[inner] + b) * s_inner;
            let (t0, t1) = if outer == 0 { (a, b) } else { (b, a) };
            let hi = and(mu_hi[0][t0], mu_hi[1][t1]);
            let weight = table.weight[cell];
            let hi_w = fired.put(2 * a + b, cell, and(mu_lo[0][t0], mu_lo[1][t1]), hi, weight);
            any |= hi_w > 0.0;
        }
    }
    fired.n = 4;
    fired.window = Some(start[outer] * (pair[inner].terms - 1) + start[inner]);
    any
}

/// [`Fired`] cells of any pair: the box of active terms. `None` when more than
/// [`MAX_CELLS`] fire; else true when some upper strength is positive.
#[inline(always)]
fn general_cells(
    table: &Table,
    pair: &[Axis; 2],
    plan: &Plan,
    x: &[f64],
    and: &impl Fn(f64, f64) -> f64,
    fired: &mut Fired,
) -> Option<bool> {
    let PairGrades {
        lo: mu_lo,
        hi: mu_hi,
        first,
        last,
    } = pair_grades(plan, pair, x);
    let (outer, inner) = (table.nest[0] as usize, table.nest[1] as usize);
    let (s_outer, s_inner) = (table.stride[outer] as usize, table.stride[inner] as usize);
    let mut any = false;
    for i in first[outer]..last[outer] {
        for j in first[inner]..last[inner] {
            let cell = i * s_outer + j * s_inner;
            let (t0, t1) = if outer == 0 { (i, j) } else { (j, i) };
            let hi = and(mu_hi[0][t0], mu_hi[1][t1]);
            let weight = table.weight[cell];
            if weight * hi != 0.0 {
                if fired.n == MAX_CELLS {
                    return None;
                }
                fired.keep(cell, and(mu_lo[0][t0], mu_lo[1][t1]), hi, weight);
                any |= weight * hi > 0.0;
            }
        }
    }
    Some(any)
}

/// Centre-of-sets type reduction over a pair's fired cells: the points `center_of_sets`
/// in infer.rs keeps (upper strength not 0), in the same sorted orders.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the pieces eval_pair has already unpacked
fn pair_cos(
    table: &Table,
    pair: &[Axis; 2],
    cos: &CosTable,
    reducer: TypeReducer,
    plan: &Plan,
    x: &[f64; 2],
    scratch: &mut Scratch,
    and: impl Fn(f64, f64) -> f64,
) -> Option<f64> {
    let mut fired = Fired {
        n: 0,
        cells: [0; MAX_CELLS],
        w_lo: [0.0; MAX_CELLS],
        w_hi: [0.0; MAX_CELLS],
        window: None,
    };
    // Windows hold unfired cells too, which only `cos.windows` knows how to skip.
    let any_fired = match windows(pair).filter(|_| !cos.windows.is_empty()) {
        Some(shapes) => window_cells(table, pair, shapes, x, &and, &mut fired),
        None => general_cells(table, pair, plan, x, &and, &mut fired)?,
    };
    // Borrowed, not moved: a copy of the arrays would read them back right after their
    // piecewise stores, which stalls the loads.
    let Fired {
        n,
        cells,
        w_lo,
        w_hi,
        window,
    } = &fired;
    let n = *n;
    let out = &mut scratch.reduced[0];
    if !any_fired {
        *out = super::infer::nan_reduced();
        return Some(f64::NAN);
    }
    // The point reducers need no sorting: their sums run in rule order, as in
    // `center_of_sets` (the points it keeps besides these add exact zeros, as do a
    // window's unfired cells: window orders exist only for finite ends).
    if reducer.is_point() {
        let mut c_lo = [0.0f64; MAX_CELLS];
        let mut c_hi = [0.0f64; MAX_CELLS];
        for k in 0..n {
            c_lo[k] = cos.left_c[cells[k] as usize];
            c_hi[k] = cos.right_c[cells[k] as usize];
        }
        if let Some(y) = reducer.unsorted_y(&c_lo[..n], &c_hi[..n], &w_lo[..n], &w_hi[..n]) {
            *out = Reduced::point(y);
            return Some(y);
        }
    }
    if let (Some(orders), Some(w_lo), Some(w_hi)) = (
        window.and_then(|w| cos.windows.get(w)),
        w_lo.first_chunk(),
        w_hi.first_chunk(),
    ) {
        return Some(window_reduce(
            orders,
            reducer,
            w_lo,
            w_hi,
            &mut scratch.reduced[0],
        ));
    }
    let [left_c, left_lo, left_hi, right_c, right_lo, right_hi] = &mut scratch.sorted;
    let (kept_left, kept_right) = (&mut scratch.kept_left, &mut scratch.kept_right);
    let sides = [
        (
            &cos.left_rank,
            &cos.left_c,
            &mut *left_c,
            &mut *left_lo,
            &mut *left_hi,
            &mut *kept_left,
        ),
        (
            &cos.right_rank,
            &cos.right_c,
            &mut *right_c,
            &mut *right_lo,
            &mut *right_hi,
            &mut *kept_right,
        ),
    ];
    for (rank, c, out_c, out_lo, out_hi, kept) in sides {
        let (out_c, out_lo, out_hi, kept) = (
            &mut out_c[..n],
            &mut out_lo[..n],
            &mut out_hi[..n],
            &mut kept[..n],
        );
        // Kept points in each sorted order. A pair has at most 64 cells, so each order's
        // ranks of the fired cells fit in one bitmask, which lists them ascending with no
        // comparisons.
        let mut mask = 0u64;
        let mut at_rank = [0u8; 64];
        for k in 0..n {
            let r = rank[cells[k] as usize] & 63;
            mask |= 1 << r;
            at_rank[r as usize] = k as u8;
        }
        for m in 0..n {
            let r = mask.trailing_zeros();
            mask &= mask.wrapping_sub(1);
            let k = at_rank[(r & 63) as usize] as usize % MAX_CELLS;
            out_c[m] = c[cells[k] as usize];
            out_lo[m] = w_lo[k];
            out_hi[m] = w_hi[k];
            kept[m] = r;
        }
    }
    // Reduced in place, for the same reason.
    let out = &mut scratch.reduced[0];
    let firings =
        SortedFirings::first(n, [left_c, left_lo, left_hi], [right_c, right_lo, right_hi]);
    reducer.reduce_into(&firings, out);
    super::infer::full_switches_in_place(out, &kept_left[..n], &kept_right[..n]);
    Some(out.y)
}

/// The points of a window whose four cells all fired, in each end's order: `[c, w_lo,
/// w_hi]` by end.
#[inline(always)]
pub(super) fn fired_points(
    orders: &[WindowOrder; 2],
    w_lo: &[f64; 4],
    w_hi: &[f64; 4],
    points: &mut [[[f64; 4]; 3]; 2],
) {
    for (side, order) in orders.iter().enumerate() {
        points[side][0] = order.c;
        for step in 0..4 {
            let p = usize::from(order.cells[step]) % 4;
            points[side][1][step] = w_lo[p];
            points[side][2][step] = w_hi[p];
        }
    }
}

/// [`pair_cos`]'s sorted reduction of a window's cells (numbered as [`window_cells`]
/// writes them, unfired ones included), in the orders found at compile time, on the stack:
/// each end's fired cells are laid out in order (an unfired one is written and then
/// overwritten, the count moves only past a fired cell), reduced into `out`, and the switch
/// points mapped to full ranks. Returns `y`.
#[inline(always)]
pub(super) fn window_reduce(
    orders: &[WindowOrder; 2],
    reducer: TypeReducer,
    w_lo: &[f64; 4],
    w_hi: &[f64; 4],
    out: &mut Reduced,
) -> f64 {
    let mut points = [[[0.0; 4]; 3]; 2];
    // Inside a window of two partitions' terms all four cells fire but on the terms'
    // edges (and at zero weights): then the orders are used as they are, with no counts
    // or padding.
    if w_hi.iter().all(|&w| w != 0.0) {
        fired_points(orders, w_lo, w_hi, &mut points);
        reducer.reduce_four_into(&points, 4, out);
        super::infer::full_switches_in_place(out, &orders[0].rank, &orders[1].rank);
        return out.y;
    }
    let mut kept = [[0u32; 4]; 2];
    let mut n = 0;
    for (side, order) in orders.iter().enumerate() {
        let mut m = 0;
        for step in 0..4 {
            let (p, at) = (usize::from(order.cells[step]) % 4, m % 4);
            points[side][0][at] = order.c[step];
            points[side][1][at] = w_lo[p];
            points[side][2][at] = w_hi[p];
            kept[side][at] = order.rank[step];
            m += usize::from(w_hi[p] != 0.0);
        }
        n = m;
    }
    let n = n.clamp(1, 4);
    // Padding past the fired cells (see `TypeReducer::reduce_four_into`).
    for [c, lo, hi] in &mut points {
        for at in n..4 {
            (c[at], lo[at], hi[at]) = (c[n - 1], 0.0, 0.0);
        }
    }
    reducer.reduce_four_into(&points, n, out);
    super::infer::full_switches_in_place(out, &kept[0][..n], &kept[1][..n]);
    out.y
}
