//! The sums of a [`FusedTable`]'s type-1 weighted average and IT2 point reducers (BMM,
//! Nie-Tan) over 2 x 2 windows: where each point's positive grades lie in two adjacent
//! terms per axis (the paper's partitions), only the 4 cells of its window can fire, and
//! their sums in rule order are the dense sums' bits.
//!
//! Why the bits are the same: grades are finite and non-negative (lower ones at most the
//! upper ones), so every cell outside the window has a zero product, and its terms are
//! exact zeros (+0.0 or -0.0) that the dense kernel adds to sums which start at +0.0 and
//! so are never -0.0 (`x + 0 = x`, `+0 + -0 = +0`): leaving them out changes nothing. The
//! window's cells `(i, j), (i, j + 1), (i + 1, j), (i + 1, j + 1)` are in rule order
//! (the rule index is `i * inner + j`), so the remaining additions are the dense ones in
//! the dense order.
//!
//! Per chunk, in lane loops: each lane's window start (its first positive upper grade) and
//! its grades there (sums by parity, see `axis_windows`); a check that no lane has a
//! positive grade past its window (else false: the caller sums densely); each lane's 4
//! conclusions (and weights) loaded at its window; the 4 cells.
//!
//! Measured on the paper's FPD (1e6 points, -C target-cpu=native, a 2-core AVX-512 Xeon):
//! slower than the dense sums for both the type-1 weighted average and IT2 BMM (numbers in
//! the commit message).

use super::{FusedTable, Lane, FUSED_TERMS, LANES, ZERO};

/// Cells of a [`FusedTable`]: the length of its `value` and `weight` arrays.
const TABLE_CELLS: usize = FUSED_TERMS * FUSED_TERMS;

/// Working memory of the window sums over a chunk, kept by the caller across chunks
/// (returning these arrays by value cost a copy each), written before read.
#[derive(Clone, Debug)]
pub(super) struct WindowWork {
    /// Indexed by axis: each lane's first window term, the first term whose upper grade
    /// is positive, kept at most the axis's terms less 2.
    start: [[u64; LANES]; 2],
    /// Indexed by axis, lower/upper and window term (0 or 1): each lane's grades there.
    grades: [[[Lane; 2]; 2]; 2],
    /// Indexed by axis, lower/upper and parity: the sums of the grades of even and of odd
    /// terms.
    parity_sums: [[[Lane; 2]; 2]; 2],
    /// Indexed by axis: 1 where a lane's window starts at an odd term, else 0 (as f64:
    /// selects on integer lanes of the start came out scalar).
    odd_start: [Lane; 2],
    /// Each lane's first window cell `i * inner + j`.
    first: [usize; LANES],
    /// The sums, as [`weighted`] and [`point`] say.
    pub(super) sums: [Lane; 4],
}

impl WindowWork {
    pub(super) fn new() -> WindowWork {
        WindowWork {
            start: [[0; LANES]; 2],
            grades: [[[ZERO; 2]; 2]; 2],
            parity_sums: [[[ZERO; 2]; 2]; 2],
            odd_start: [ZERO; 2],
            first: [0; LANES],
            sums: [ZERO; 4],
        }
    }
}

/// The windows of axis `axis` of `n` terms (2 to [`FUSED_TERMS`]) over a chunk with
/// grades `mu_lo` (read only when `IT2`) and `mu_hi`, into `work`; false when a lane has
/// a positive grade past its window.
///
/// The grades at the window are sums by parity: a window holds one even and one odd
/// term, and every term outside it has a zero grade, so the sum of the even terms' grades
/// is the grade of the window's even term exactly (adding zeros; a zero's sign cannot
/// matter, see the module docs), and so for the odd ones. Loading each lane's grades at
/// its term measured slower (gathers cost about 0.4 ns per lane on this machine), and
/// selects over the terms came out partly scalar.
#[inline(always)]
fn axis_windows<const IT2: bool>(
    axis: usize,
    n: usize,
    mu_lo: &[Lane; FUSED_TERMS],
    mu_hi: &[Lane; FUSED_TERMS],
    work: &mut WindowWork,
) -> bool {
    debug_assert!((2..=FUSED_TERMS).contains(&n));
    let last = n as u64 - 2;
    let start = &mut work.start[axis];
    *start = [last; LANES];
    // The last positive term (0 where none is).
    let mut end = [0u64; LANES];
    let [[even_lo, odd_lo], [even_hi, odd_hi]] = &mut work.parity_sums[axis];
    let odd_start = &mut work.odd_start[axis];
    *odd_start = [(last % 2) as f64; LANES];
    for term in (0..n.min(FUSED_TERMS)).rev() {
        let (hi, lo) = (&mu_hi[term], &mu_lo[term]);
        let (sum_lo, sum_hi) = if term % 2 == 0 {
            (&mut *even_lo, &mut *even_hi)
        } else {
            (&mut *odd_lo, &mut *odd_hi)
        };
        // Descending: the last two terms start the sums of their parities.
        let first_of_parity = term + 2 >= n;
        // The window a positive grade at `term` starts.
        let at = (term as u64).min(last);
        let odd = (at % 2) as f64;
        for l in 0..LANES {
            let positive = hi[l] > 0.0;
            // The first positive term is the last taken.
            start[l] = if positive { at } else { start[l] };
            odd_start[l] = if positive { odd } else { odd_start[l] };
            end[l] = end[l].max(if positive { term as u64 } else { 0 });
            sum_hi[l] = if first_of_parity {
                hi[l]
            } else {
                sum_hi[l] + hi[l]
            };
            if IT2 {
                sum_lo[l] = if first_of_parity {
                    lo[l]
                } else {
                    sum_lo[l] + lo[l]
                };
            }
        }
    }
    let mut outside = 0u64;
    for l in 0..LANES {
        outside |= u64::from(end[l] > start[l] + 1);
    }
    if outside != 0 {
        return false;
    }
    for side in 0..2 {
        if side == 0 && !IT2 {
            continue;
        }
        window_order(
            &work.odd_start[axis],
            &work.parity_sums[axis][side],
            &mut work.grades[axis][side],
        );
    }
    true
}

/// The grades of the window's first and second terms from the sums of the even and the
/// odd terms' grades: the first term is even or odd with the start.
///
/// The selects are on the bits: written as `if swap { odd[l] } else { even[l] }`, the
/// compiler chose between the addresses and loaded once per lane, a scalar loop.
#[inline(always)]
fn window_order(odd_start: &Lane, [even, odd]: &[Lane; 2], [first, second]: &mut [Lane; 2]) {
    for l in 0..LANES {
        let swap = 0u64.wrapping_sub(u64::from(odd_start[l] != 0.0));
        let (e, o) = (even[l].to_bits(), odd[l].to_bits());
        first[l] = f64::from_bits((o & swap) | (e & !swap));
        second[l] = f64::from_bits((e & swap) | (o & !swap));
    }
}

/// Both axes' windows into `work` and each lane's first window cell; false when a lane
/// has a positive grade past its window.
#[inline(always)]
fn windows<const IT2: bool>(
    table: &FusedTable,
    mu_lo: &[[Lane; FUSED_TERMS]; 2],
    mu_hi: &[[Lane; FUSED_TERMS]; 2],
    work: &mut WindowWork,
) -> bool {
    let [n_outer, n_inner] = table.n_terms;
    if !axis_windows::<IT2>(0, n_outer, &mu_lo[0], &mu_hi[0], work)
        || !axis_windows::<IT2>(1, n_inner, &mu_lo[1], &mu_hi[1], work)
    {
        return false;
    }
    let [outer, inner] = &work.start;
    for l in 0..LANES {
        // Below TABLE_CELLS less `n_inner + 1`: each start is at most its axis's terms
        // less 2.
        work.first[l] = (outer[l] * n_inner as u64 + inner[l]) as usize;
    }
    true
}

/// `(sum w, sum w z)` of the type-1 weighted average over a chunk with upper grades
/// `mu_hi` into `work.sums[..2]`, as the dense loop of `fused_chunk` sums them; false
/// (and nothing summed) when a lane's positive grades leave its window.
#[inline(always)]
pub(super) fn weighted(
    table: &FusedTable,
    mu_hi: &[[Lane; FUSED_TERMS]; 2],
    work: &mut WindowWork,
) -> bool {
    if !windows::<false>(table, mu_hi, mu_hi, work) {
        return false;
    }
    if table.unit_weights {
        weighted_cells::<false>(table, work);
    } else {
        weighted_cells::<true>(table, work);
    }
    true
}

/// The cells of [`weighted`], with weights when `WEIGHTED` (else every weight is 1 and
/// `1 * w = w` exactly).
#[inline(always)]
fn weighted_cells<const WEIGHTED: bool>(table: &FusedTable, work: &mut WindowWork) {
    let n_inner = table.n_terms[1];
    // The window's cells in rule order: `(a, b)` is outer term `start + a`, inner
    // `start + b`.
    let offsets = [0, 1, n_inner, n_inner + 1];
    let ([_, outer], [_, inner]) = (&work.grades[0], &work.grades[1]);
    let [sum_w, sum_wz, _, _] = &mut work.sums;
    for l in 0..LANES {
        let (mut w_sum, mut wz_sum) = (0.0, 0.0);
        for q in 0..4 {
            let k = (work.first[l] + offsets[q]) % TABLE_CELLS;
            let w = outer[q / 2][l] * inner[q % 2][l];
            let w = if WEIGHTED { table.weight[k] * w } else { w };
            w_sum += w;
            wz_sum += w * table.value[k];
        }
        sum_w[l] = w_sum;
        sum_wz[l] = wz_sum;
    }
}

/// `(sum lo m, sum lo, sum hi m, sum hi)` of an IT2 point reducer over a chunk with grades
/// `mu_lo`, `mu_hi` into `work.sums`, as the dense loop of `fused_chunk` sums them; false
/// (and nothing summed) when a lane's positive grades leave its window.
#[inline(always)]
pub(super) fn point(
    table: &FusedTable,
    mu_lo: &[[Lane; FUSED_TERMS]; 2],
    mu_hi: &[[Lane; FUSED_TERMS]; 2],
    work: &mut WindowWork,
) -> bool {
    if !windows::<true>(table, mu_lo, mu_hi, work) {
        return false;
    }
    if table.unit_weights {
        point_cells::<false>(table, work);
    } else {
        point_cells::<true>(table, work);
    }
    true
}

/// The cells of [`point`], as [`weighted_cells`].
#[inline(always)]
fn point_cells<const WEIGHTED: bool>(table: &FusedTable, work: &mut WindowWork) {
    let n_inner = table.n_terms[1];
    let offsets = [0, 1, n_inner, n_inner + 1];
    let ([outer_lo, outer_hi], [inner_lo, inner_hi]) = (&work.grades[0], &work.grades[1]);
    let [lo_c, lo_sum, hi_c, hi_sum] = &mut work.sums;
    for l in 0..LANES {
        let mut acc = [0.0; 4];
        for q in 0..4 {
            let k = (work.first[l] + offsets[q]) % TABLE_CELLS;
            let (a, b) = (q / 2, q % 2);
            // As the dense loop: `lo <= hi`, so `ordered_lower` keeps `lo`.
            let lo = outer_lo[a][l] * inner_lo[b][l];
            let hi = outer_hi[a][l] * inner_hi[b][l];
            let (w_lo, w_hi) = if WEIGHTED {
                (table.weight[k] * lo, table.weight[k] * hi)
            } else {
                (lo, hi)
            };
            let m = table.value[k];
            acc[0] += w_lo * m;
            acc[1] += w_lo;
            acc[2] += w_hi * m;
            acc[3] += w_hi;
        }
        lo_c[l] = acc[0];
        lo_sum[l] = acc[1];
        hi_c[l] = acc[2];
        hi_sum[l] = acc[3];
    }
}
