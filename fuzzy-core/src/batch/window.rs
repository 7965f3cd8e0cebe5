//! The exact reducer of a [`FusedTable`] over 2 x 2 windows: where each point's positive
//! grades lie in two adjacent terms per axis (the paper's partitions), its fired cells lie
//! in one window of 4 cells, whose order by rank is known at build time. Each lane then
//! lays out its window's 4 points in that order with selects and table loads, and
//! `exact_end` runs 4 steps: no per-point branches, no sorting.
//!
//! The window's unfired cells are zero points (`lo = hi = 0`), which may sit anywhere in
//! the sorted list: they add exact zeros to every sum (which start at +0.0 and so are never
//! -0.0) and repeat the previous candidate, which never wins a strict comparison, so both
//! ends are those of `exact_left` / `exact_right` over the fired cells alone.

use super::{
    exact_end, FusedTable, Group, Lane, SortedPoints, FUSED_LANES, FUSED_TERMS, LANES, ZERO,
};

/// Cells per window.
const CELLS: usize = 4;

/// Most windows of a [`FusedTable`]: `(FUSED_TERMS - 1)^2`.
const MAX_WINDOWS: usize = (FUSED_TERMS - 1) * (FUSED_TERMS - 1);

/// Every window of a [`FusedTable`] with at least two terms per axis: window `(w0, w1)`
/// holds the cells of outer terms `w0, w0 + 1` and inner terms `w1, w1 + 1`, and is
/// indexed by `w0 * inner + w1`. Its cell `2 a + b` is that of outer term `w0 + a` and
/// inner term `w1 + b`.
#[derive(Clone, Debug)]
pub(super) struct Windows {
    /// Windows per outer term: the inner axis's terms less one.
    inner: usize,
    /// Indexed by end (left, right) and window: the window's cells ascending by rank at
    /// that end, two bits per step (step `m` in bits `2m..2m + 2`).
    order: [[u64; MAX_WINDOWS]; 2],
    /// Indexed by end, step and window: the consequent end and the rule weight of the
    /// cell at that step.
    c: [[[f64; MAX_WINDOWS]; CELLS]; 2],
    weight: [[[f64; MAX_WINDOWS]; CELLS]; 2],
    /// Both ends have the same orders and ends in every window (crisp consequents): the
    /// right end reads the left end's points.
    same_ends: bool,
}

impl Windows {
    /// The windows of `table` (its ranks, ends and weights set), or `None` when an axis
    /// has fewer than two terms.
    pub(super) fn of(table: &FusedTable) -> Option<Windows> {
        let [n_outer, n_inner] = table.n_terms;
        if n_outer < 2 || n_inner < 2 || n_outer > FUSED_TERMS || n_inner > FUSED_TERMS {
            return None;
        }
        let inner = n_inner - 1;
        let mut windows = Windows {
            inner,
            order: [[0; MAX_WINDOWS]; 2],
            c: [[[0.0; MAX_WINDOWS]; CELLS]; 2],
            weight: [[[1.0; MAX_WINDOWS]; CELLS]; 2],
            same_ends: true,
        };
        for w0 in 0..n_outer - 1 {
            for w1 in 0..inner {
                let win = w0 * inner + w1;
                let cells: [usize; CELLS] =
                    core::array::from_fn(|q| (w0 + q / 2) * n_inner + w1 + q % 2);
                for side in 0..2 {
                    // Ranks are distinct: a strict order.
                    let mut by_rank: [usize; CELLS] = core::array::from_fn(|q| q);
                    by_rank.sort_unstable_by_key(|&q| table.rank[cells[q]][side]);
                    for (m, &q) in by_rank.iter().enumerate() {
                        windows.order[side][win] |= (q as u64) << (2 * m);
                        windows.c[side][m][win] = table.ends[cells[q]][side];
                        windows.weight[side][m][win] = table.weight[cells[q]];
                    }
                }
            }
        }
        windows.same_ends = windows.order[0] == windows.order[1]
            && (0..CELLS).all(|m| {
                let (left, right) = (&windows.c[0][m], &windows.c[1][m]);
                left.iter()
                    .zip(right)
                    .all(|(l, r)| l.to_bits() == r.to_bits())
            });
        Some(windows)
    }

    /// `(y_l + y_r) / 2` of [`TypeReducer::Exact`](crate::reduce::TypeReducer::Exact)
    /// over a chunk whose grades are `mu_lo`, `mu_hi` and positive runs `runs` (as
    /// [`FusedTable::runs`]), or `None` when some lane has positive grades outside one
    /// window (then the caller's general path applies). `points` is working memory.
    #[inline(always)]
    pub(super) fn exact_lanes(
        &self,
        table: &FusedTable,
        mu_lo: &[[Lane; FUSED_TERMS]; 2],
        mu_hi: &[[Lane; FUSED_TERMS]; 2],
        runs: &[[[u64; LANES]; 2]; 2],
        points: &mut SortedPoints,
    ) -> Option<Lane> {
        let start = window_starts(table.n_terms, runs)?;
        let mut win = [0usize; LANES];
        for l in 0..LANES {
            // Below MAX_WINDOWS: `start` is below the terms less one on each axis.
            win[l] =
                (start[0][l] as usize * self.inner + start[1][l] as usize).min(MAX_WINDOWS - 1);
        }
        let grades = window_grades(table.n_terms, &start, mu_lo, mu_hi);
        let sides = if self.same_ends { 1 } else { 2 };
        for side in 0..sides {
            if table.unit_weights {
                self.lay_out::<false>(side, &win, &grades, &mut points[side]);
            } else {
                self.lay_out::<true>(side, &win, &grades, &mut points[side]);
            }
        }
        let right = if self.same_ends { 0 } else { 1 };
        let y_l = exact_end::<true>(&points[0], CELLS);
        let y_r = exact_end::<false>(&points[right], CELLS);
        let mut y = ZERO;
        for l in 0..LANES {
            let valid = !y_l[l].is_nan() && !y_r[l].is_nan();
            y[l] = if valid {
                0.5 * (y_l[l] + y_r[l])
            } else {
                f64::NAN
            };
        }
        Some(y)
    }

    /// Each lane's 4 points `(c, lo, hi)` at one end, in its window's order, as
    /// `lane_cells` weighs them (`ordered_lower`, then the weight; with `WEIGHTED` false
    /// every weight is 1 and 1 * x = x exactly). In groups of [`FUSED_LANES`], as
    /// [`window_grades`].
    #[inline(always)]
    fn lay_out<const WEIGHTED: bool>(
        &self,
        side: usize,
        win: &[usize; LANES],
        grades: &WindowGrades,
        points: &mut [[Lane; FusedTable::MAX_CELLS]; 3],
    ) {
        let [[lo0, hi0], [lo1, hi1]] = grades;
        let order = &self.order[side];
        let [c_out, lo_out, hi_out] = points;
        for at in (0..LANES).step_by(FUSED_LANES) {
            let win: [usize; FUSED_LANES] = core::array::from_fn(|l| win[at + l]);
            let code: [u64; FUSED_LANES] = core::array::from_fn(|l| order[win[l]]);
            let load =
                |grades: &[Lane; 2]| [Group::load(&grades[0], at), Group::load(&grades[1], at)];
            let (lo0, hi0, lo1, hi1) = (load(lo0), load(hi0), load(lo1), load(hi1));
            for m in 0..CELLS {
                let (c, weight) = (&self.c[side][m], &self.weight[side][m]);
                let outer = core::array::from_fn(|l| (code[l] >> (2 * m)) & 2 != 0);
                let inner = core::array::from_fn(|l| (code[l] >> (2 * m)) & 1 != 0);
                let lo = lo0[1]
                    .select(&outer, lo0[0])
                    .mul(lo1[1].select(&inner, lo1[0]));
                let hi = hi0[1]
                    .select(&outer, hi0[0])
                    .mul(hi1[1].select(&inner, hi1[0]));
                // `ordered_lower` in plan.rs.
                let lo = Group(core::array::from_fn(|l| {
                    if lo.0[l] > hi.0[l] {
                        hi.0[l]
                    } else {
                        lo.0[l]
                    }
                }));
                let (lo, hi) = if WEIGHTED {
                    let weight = Group(core::array::from_fn(|l| weight[win[l]]));
                    (weight.mul(lo), weight.mul(hi))
                } else {
                    (lo, hi)
                };
                let lanes = at..at + FUSED_LANES;
                for l in 0..FUSED_LANES {
                    c_out[m][at + l] = c[win[l]];
                }
                lo_out[m][lanes.clone()].copy_from_slice(&lo.0);
                hi_out[m][lanes].copy_from_slice(&hi.0);
            }
        }
    }
}

/// Indexed by axis, then lower/upper, then window term (0 or 1): the grades of each
/// lane's window.
type WindowGrades = [[[Lane; 2]; 2]; 2];

/// Each lane's window start per axis: the first positive term, kept below the last term;
/// `None` when a lane's positive run reaches past its window.
#[inline(always)]
fn window_starts(n_terms: [usize; 2], runs: &[[[u64; LANES]; 2]; 2]) -> Option<[[u64; LANES]; 2]> {
    let mut start = [[0u64; LANES]; 2];
    let mut outside = 0u64;
    for axis in 0..2 {
        let last = n_terms[axis].saturating_sub(2) as u64;
        let [first, end] = &runs[axis];
        for l in 0..LANES {
            let w = first[l].min(last);
            start[axis][l] = w;
            outside |= u64::from(end[l] > w + 2);
        }
    }
    (outside == 0).then_some(start)
}

/// The grades of each lane's window, selected over the terms in groups of
/// [`FUSED_LANES`] held in registers (selects into the lane arrays came out as branches
/// around scalar stores).
#[inline(always)]
fn window_grades(
    n_terms: [usize; 2],
    start: &[[u64; LANES]; 2],
    mu_lo: &[[Lane; FUSED_TERMS]; 2],
    mu_hi: &[[Lane; FUSED_TERMS]; 2],
) -> WindowGrades {
    let mut grades = [[[ZERO; 2]; 2]; 2];
    for axis in 0..2 {
        for at in (0..LANES).step_by(FUSED_LANES) {
            let start: [u64; FUSED_LANES] = core::array::from_fn(|l| start[axis][at + l]);
            let mut window = [Group::ZERO; 4];
            for term in 0..n_terms[axis].min(FUSED_TERMS) {
                let lo = Group::load(&mu_lo[axis][term], at);
                let hi = Group::load(&mu_hi[axis][term], at);
                let t = term as u64;
                let first = core::array::from_fn(|l| start[l] == t);
                let second = core::array::from_fn(|l| start[l] + 1 == t);
                let [lo0, hi0, lo1, hi1] = &mut window;
                *lo0 = lo.select(&first, *lo0);
                *hi0 = hi.select(&first, *hi0);
                *lo1 = lo.select(&second, *lo1);
                *hi1 = hi.select(&second, *hi1);
            }
            let [lo0, hi0, lo1, hi1] = window;
            let lanes = at..at + FUSED_LANES;
            let [[g_lo0, g_lo1], [g_hi0, g_hi1]] = &mut grades[axis];
            g_lo0[lanes.clone()].copy_from_slice(&lo0.0);
            g_hi0[lanes.clone()].copy_from_slice(&hi0.0);
            g_lo1[lanes.clone()].copy_from_slice(&lo1.0);
            g_hi1[lanes].copy_from_slice(&hi1.0);
        }
    }
    grades
}

impl Group {
    /// `self` where `pick` is true, else `other`.
    #[inline(always)]
    fn select(self, pick: &[bool; FUSED_LANES], other: Group) -> Group {
        Group(core::array::from_fn(|l| {
            if pick[l] {
                self.0[l]
            } else {
                other.0[l]
            }
        }))
    }
}
