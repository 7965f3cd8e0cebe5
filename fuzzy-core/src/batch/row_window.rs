//! The IT2 point reducers (BMM, Nie-Tan) of a [`FusedTable`] over each point's two rows:
//! where each point's positive outer grades lie in two adjacent outer terms (the paper's
//! partitions), only the cells of those two rows can fire, and their sums in rule order are
//! the dense sums' bits.
//!
//! Why the bits are the same: grades are finite and non-negative (lower ones at most the
//! upper ones), so every cell of another row has a zero product, and its terms are exact
//! zeros (+0.0 or -0.0) that the dense kernel adds to sums which start at +0.0 and so are
//! never -0.0 (`x + 0 = x`, `+0 + -0 = +0`): leaving them out changes nothing. Rows `i`
//! and `i + 1`, every inner term in order, are the remaining cells in rule order.
//!
//! Only the outer axis is windowed: the inner one stays dense, so the conclusions of a
//! lane's cells are chosen among `outer terms - 1` rows by selects with constants (a
//! window on both axes needs a load per lane and cell, and gathers cost about 0.4 ns per
//! lane on this machine: batch/window_sums.rs in 7b13b83 was slower than the dense sums).

use super::{FusedTable, Group, Lane, FUSED_TERMS, LANES, ZERO};

/// Working memory of the row windows over a chunk, kept by the caller across chunks,
/// written before read.
#[derive(Clone, Debug)]
pub(super) struct RowWork {
    /// Each lane's first row: the first outer term whose upper grade is positive, kept at
    /// most the outer terms less 2.
    start: [u64; LANES],
    /// 1 where a lane's first row is odd, else 0 (as f64: selects on the integer lanes
    /// came out scalar).
    odd_start: Lane,
    /// Indexed by lower/upper and parity: the sums of the even and the odd outer terms'
    /// grades.
    parity_sums: [[Lane; 2]; 2],
    /// Indexed by lower/upper and row (0 or 1): each lane's outer grades at its rows.
    pub(super) grades: [[Lane; 2]; 2],
    /// Indexed by row and inner term: each lane's consequent midpoint and rule weight of
    /// that cell (the weights only for tables without unit weights).
    pub(super) value: [[Lane; FUSED_TERMS]; 2],
    pub(super) weight: [[Lane; FUSED_TERMS]; 2],
}

impl RowWork {
    pub(super) fn new() -> RowWork {
        RowWork {
            start: [0; LANES],
            odd_start: ZERO,
            parity_sums: [[ZERO; 2]; 2],
            grades: [[ZERO; 2]; 2],
            value: [[ZERO; FUSED_TERMS]; 2],
            weight: [[ZERO; FUSED_TERMS]; 2],
        }
    }
}

/// Each lane's rows over a chunk with grades `mu_lo`, `mu_hi` into `work`: the outer
/// grades at them and the cells' conclusions (and weights); false when a lane has a
/// positive outer grade past its rows (then the caller sums densely).
///
/// The grades at the rows are sums by parity: two adjacent rows hold one even and one odd
/// term, and every other term has a zero grade, so the sum of the even terms' grades is
/// the grade of the even row exactly (adding zeros), and so for the odd one.
#[inline(always)]
pub(super) fn rows(
    table: &FusedTable,
    mu_lo: &[Lane; FUSED_TERMS],
    mu_hi: &[Lane; FUSED_TERMS],
    work: &mut RowWork,
) -> bool {
    let [n, n_inner] = table.n_terms;
    debug_assert!((2..=FUSED_TERMS).contains(&n) && n_inner <= FUSED_TERMS);
    let last = n as u64 - 2;
    let start = &mut work.start;
    *start = [last; LANES];
    let odd_start = &mut work.odd_start;
    *odd_start = [(last % 2) as f64; LANES];
    // The last positive term (0 where none is).
    let mut end = [0u64; LANES];
    let [[even_lo, odd_lo], [even_hi, odd_hi]] = &mut work.parity_sums;
    for term in (0..n.min(FUSED_TERMS)).rev() {
        let (hi, lo) = (&mu_hi[term], &mu_lo[term]);
        let (sum_lo, sum_hi) = if term % 2 == 0 {
            (&mut *even_lo, &mut *even_hi)
        } else {
            (&mut *odd_lo, &mut *odd_hi)
        };
        // Descending: the last two terms start the sums of their parities.
        let first_of_parity = term + 2 >= n;
        // The first row of a lane whose first positive term is `term`.
        let row = (term as u64).min(last);
        let odd = (row % 2) as f64;
        for l in 0..LANES {
            let positive = hi[l] > 0.0;
            // The first positive term is the last taken.
            start[l] = if positive { row } else { start[l] };
            odd_start[l] = if positive { odd } else { odd_start[l] };
            end[l] = end[l].max(if positive { term as u64 } else { 0 });
            sum_hi[l] = if first_of_parity {
                hi[l]
            } else {
                sum_hi[l] + hi[l]
            };
            sum_lo[l] = if first_of_parity {
                lo[l]
            } else {
                sum_lo[l] + lo[l]
            };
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
        row_order(
            &work.odd_start,
            &work.parity_sums[side],
            &mut work.grades[side],
        );
    }
    row_cells(&table.value, n_inner, last, &work.start, &mut work.value);
    if !table.unit_weights {
        row_cells(&table.weight, n_inner, last, &work.start, &mut work.weight);
    }
    true
}

/// The grades of the first and second rows from the sums of the even and the odd terms'
/// grades: the first row is even or odd with the start.
///
/// The selects are on the bits: written as `if swap { odd[l] } else { even[l] }`, the
/// compiler chose between the addresses and loaded once per lane, a scalar loop.
#[inline(always)]
fn row_order(odd_start: &Lane, [even, odd]: &[Lane; 2], [first, second]: &mut [Lane; 2]) {
    for l in 0..LANES {
        let swap = 0u64.wrapping_sub(u64::from(odd_start[l] != 0.0));
        let (e, o) = (even[l].to_bits(), odd[l].to_bits());
        first[l] = f64::from_bits((o & swap) | (e & !swap));
        second[l] = f64::from_bits((e & swap) | (o & !swap));
    }
}

/// Each lane's entries of `cells` (indexed as a [`FusedTable`]'s `value`, `n_inner` per
/// row) at its rows `start, start + 1` (starts at most `last`), by row and inner term: a
/// select per candidate row against constants.
#[inline(always)]
fn row_cells(
    cells: &[f64; FUSED_TERMS * FUSED_TERMS],
    n_inner: usize,
    last: u64,
    start: &[u64; LANES],
    out: &mut [[Lane; FUSED_TERMS]; 2],
) {
    for (a, row) in out.iter_mut().enumerate() {
        for (j, lanes) in row.iter_mut().enumerate().take(n_inner) {
            let first = cells[(a * n_inner + j) % cells.len()];
            for l in 0..LANES {
                lanes[l] = first;
            }
        }
    }
    for i in 1..=last as usize {
        let mut take = [0u64; LANES];
        for l in 0..LANES {
            take[l] = 0u64.wrapping_sub(u64::from(start[l] == i as u64));
        }
        for (a, row) in out.iter_mut().enumerate() {
            for (j, lanes) in row.iter_mut().enumerate().take(n_inner) {
                // Below the table size: `i + a` is at most the outer terms less 1.
                let v = cells[((i + a) * n_inner + j) % cells.len()].to_bits();
                for l in 0..LANES {
                    let old = lanes[l].to_bits();
                    lanes[l] = f64::from_bits((v & take[l]) | (old & !take[l]));
                }
            }
        }
    }
}

/// `(sum lo m, sum lo, sum hi m, sum hi)` of an IT2 point reducer over the group of a
/// chunk at `at` from its rows ([`rows`]) and inner grades `mu_lo`, `mu_hi`: the dense
/// kernel's loop over the two rows, with each lane's conclusions (and weights).
#[inline(always)]
pub(super) fn point_sums(
    table: &FusedTable,
    rows: &RowWork,
    mu_lo: &[Lane; FUSED_TERMS],
    mu_hi: &[Lane; FUSED_TERMS],
    at: usize,
) -> [Group; 4] {
    let n_inner = table.n_terms[1];
    let [mut lo_c, mut lo_sum, mut hi_c, mut hi_sum] = [Group::ZERO; 4];
    for row in 0..2 {
        let a_lo = Group::load(&rows.grades[0][row], at);
        let a_hi = Group::load(&rows.grades[1][row], at);
        for j in 0..n_inner.min(FUSED_TERMS) {
            // As the dense loop: `lo <= hi`, so `ordered_lower` keeps `lo`.
            let lo = a_lo.mul(Group::load(&mu_lo[j], at));
            let hi = a_hi.mul(Group::load(&mu_hi[j], at));
            let (w_lo, w_hi) = if table.unit_weights {
                (lo, hi)
            } else {
                let weight = Group::load(&rows.weight[row][j], at);
                (weight.mul(lo), weight.mul(hi))
            };
            let m = Group::load(&rows.value[row][j], at);
            lo_c = lo_c.add(w_lo.mul(m));
            lo_sum = lo_sum.add(w_lo);
            hi_c = hi_c.add(w_hi.mul(m));
            hi_sum = hi_sum.add(w_hi);
        }
    }
    [lo_c, lo_sum, hi_c, hi_sum]
}
