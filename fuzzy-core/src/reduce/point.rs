//! Closed-form point reducers: Nie-Tan and Biglarbegian-Melek-Mendel, and the type-1
//! weighted average.
//!
//! Both use one point per rule; with interval consequents `[c_l, c_r]` that point is the
//! midpoint `(c_l + c_r) / 2`, as in pyit2fls. Sums do not depend on the order, so the
//! midpoint sums are the halves of the left-side and right-side sums, and no unsorting is
//! needed.

use super::SortedFirings;

/// Type-1 weighted average (the centroid of a discrete type-1 set, or the centre-of-sets
/// output of a type-1 system): `sum w c / sum w`.
///
/// NaN when `sum w` is 0 (nothing fired) or any input is NaN. `c` and `w` need not be
/// sorted; `w >= 0` is expected (no check).
///
/// # Panics
///
/// In debug builds, when the lengths differ.
#[inline]
#[must_use]
pub fn centroid(c: &[f64], w: &[f64]) -> f64 {
    debug_assert_eq!(c.len(), w.len());
    let mut num = 0.0;
    let mut den = 0.0;
    for (&c, &w) in c.iter().zip(w) {
        num += w * c;
        den += w;
    }
    if den > 0.0 {
        num / den
    } else {
        f64::NAN
    }
}

/// `(sum lo c_mid, sum lo, sum hi c_mid, sum hi)` with `c_mid` the rule's midpoint.
#[inline]
fn midpoint_sums(firings: &SortedFirings<'_>) -> (f64, f64, f64, f64) {
    let mut lo_c = 0.0;
    let mut hi_c = 0.0;
    for ((&c, &lo), &hi) in firings
        .left_c
        .iter()
        .zip(firings.left_lo)
        .zip(firings.left_hi)
    {
        lo_c += lo * c;
        hi_c += hi * c;
    }
    let mut lo_sum = 0.0;
    let mut hi_sum = 0.0;
    for ((&c, &lo), &hi) in firings
        .right_c
        .iter()
        .zip(firings.right_lo)
        .zip(firings.right_hi)
    {
        lo_c += lo * c;
        hi_c += hi * c;
        lo_sum += lo;
        hi_sum += hi;
    }
    (0.5 * lo_c, lo_sum, 0.5 * hi_c, hi_sum)
}

/// Nie & Tan (2008), "Towards an efficient type-reduction method for interval type-2
/// fuzzy logic systems", FUZZ-IEEE: the type-1 weighted average with the mean grades,
/// `y = sum (lo + hi) c / sum (lo + hi)`.
///
/// Nothing fired (every upper grade 0) or NaN input: NaN. All lower grades 0: the upper
/// centroid is halved in numerator and denominator alike, so it is the upper centroid.
pub(super) fn nie_tan(firings: &SortedFirings<'_>) -> f64 {
    let (lo_c, lo_sum, hi_c, hi_sum) = midpoint_sums(firings);
    nie_tan_of([lo_c, lo_sum, hi_c, hi_sum])
}

/// Biglarbegian, Melek & Mendel (2010), "On the stability of interval type-2 TSK fuzzy
/// logic control systems", IEEE TSMC-B 40(3): `y = m sum lo c / sum lo + n sum hi c / sum hi`.
///
/// When every lower grade is 0 the lower term is 0/0; we drop it and use the upper
/// centroid in its place, `y = (m + n) sum hi c / sum hi` (with `m + n = 1`, the upper
/// centroid). Nothing fired or NaN input: NaN. With `m, n >= 0` and `m + n = 1` the
/// output lies within `[min c, max c]`.
pub(super) fn bmm(firings: &SortedFirings<'_>, m: f64, n: f64) -> f64 {
    let (lo_c, lo_sum, hi_c, hi_sum) = midpoint_sums(firings);
    bmm_of([lo_c, lo_sum, hi_c, hi_sum], m, n)
}

/// Li et al.'s extension of BMM to interval consequents: `y = m sum lo c_l / sum lo + n
/// sum hi c_r / sum hi` (lower grades with left ends, upper grades with right ends). All
/// lower grades 0: the lower term is replaced by the upper one. Nothing fired or NaN: NaN.
pub(super) fn lbmm(firings: &SortedFirings<'_>, m: f64, n: f64) -> f64 {
    let (mut lo_c, mut lo_sum) = (0.0, 0.0);
    for (&c, &lo) in firings.left_c.iter().zip(firings.left_lo) {
        lo_c += lo * c;
        lo_sum += lo;
    }
    let (mut hi_c, mut hi_sum) = (0.0, 0.0);
    for (&c, &hi) in firings.right_c.iter().zip(firings.right_hi) {
        hi_c += hi * c;
        hi_sum += hi;
    }
    bmm_of([lo_c, lo_sum, hi_c, hi_sum], m, n)
}

/// The sums of the point reducers over points in any order: point `i` has the consequent
/// interval `[c_lo[i], c_hi[i]]` (its midpoint `m_i`) and the grades `lo[i] <= hi[i]`.
/// Returns `(sum lo m, sum lo, sum hi m, sum hi)`, accumulated in the order given.
#[inline]
pub(crate) fn unsorted_sums(c_lo: &[f64], c_hi: &[f64], lo: &[f64], hi: &[f64]) -> [f64; 4] {
    let mut sums = [0.0; 4];
    for (((&cl, &ch), &lo), &hi) in c_lo.iter().zip(c_hi).zip(lo).zip(hi) {
        let m = 0.5 * (cl + ch);
        sums[0] += lo * m;
        sums[1] += lo;
        sums[2] += hi * m;
        sums[3] += hi;
    }
    sums
}

/// Nie-Tan from the sums `(sum lo c, sum lo, sum hi c, sum hi)`.
#[inline]
pub(crate) fn nie_tan_of([lo_c, lo_sum, hi_c, hi_sum]: [f64; 4]) -> f64 {
    if !(hi_sum > 0.0) {
        return f64::NAN;
    }
    (lo_c + hi_c) / (lo_sum + hi_sum)
}

/// BMM from the sums `(sum lo c, sum lo, sum hi c, sum hi)` ([`unsorted_sums`] or the
/// sorted forms).
#[inline]
pub(crate) fn bmm_of([lo_c, lo_sum, hi_c, hi_sum]: [f64; 4], m: f64, n: f64) -> f64 {
    if !(hi_sum > 0.0) || lo_sum.is_nan() {
        return f64::NAN;
    }
    let upper = hi_c / hi_sum;
    let lower = if lo_sum > 0.0 { lo_c / lo_sum } else { upper };
    m * lower + n * upper
}

/// LBMM over points in any order (lower grades with left ends, upper with right ends).
#[inline]
pub(crate) fn lbmm_unsorted(
    c_lo: &[f64],
    c_hi: &[f64],
    lo: &[f64],
    hi: &[f64],
    m: f64,
    n: f64,
) -> f64 {
    let (mut lo_c, mut lo_sum, mut hi_c, mut hi_sum) = (0.0, 0.0, 0.0, 0.0);
    for (((&cl, &ch), &lo), &hi) in c_lo.iter().zip(c_hi).zip(lo).zip(hi) {
        lo_c += lo * cl;
        lo_sum += lo;
        hi_c += hi * ch;
        hi_sum += hi;
    }
    bmm_of([lo_c, lo_sum, hi_c, hi_sum], m, n)
}
