//! The exact reducer: every switch point evaluated with running sums, O(N), branch-free.

use super::NO_SWITCH;

/// Left end of the reduced interval, exactly: the minimum over the switch point `k` of
///
/// ```text
/// y_l(k) = (sum_{i<=k} hi_i c_i + sum_{i>k} lo_i c_i) / (sum_{i<=k} hi_i + sum_{i>k} lo_i)
/// ```
///
/// with its minimizing `k` (the smallest one on ties), for `c` ascending and `0 <= lo <= hi`.
///
/// This is the ground truth the iterative reducers are tested against. Every switch point
/// in `0..n` is evaluated, and the "all lower" vertex too (reported as `k = 0`): in exact
/// arithmetic it is never below the minimum, but trying it makes the rounded result
/// independent of points whose grades are all 0, which plans leave out.
///
/// Computed as `(S + sum_{i<=k} d_i c_i) / (D + sum_{i<=k} d_i)` with `S = sum lo c`,
/// `D = sum lo` and `d = hi - lo >= 0`: the denominator only ever adds non-negative terms,
/// so it suffers no cancellation. The loop has no data-dependent branch (a select keeps the
/// minimum).
///
/// Edge cases:
/// - a switch point whose denominator is 0 gives 0/0 = NaN there, and NaN never compares
///   less, so it is skipped;
/// - ties in `c` need nothing special;
/// - nothing fired (every `hi` is 0), or any NaN among `c`, `lo`, `hi`: `(NaN, NO_SWITCH)`.
///
/// `c` must be finite. See also [`exact_right`].
///
/// # Panics
///
/// In debug builds, when the slices differ in length, are empty, `c` is not ascending or
/// `0 <= lo <= hi` fails (NaN is not a failure).
#[must_use]
pub fn exact_left(c: &[f64], lo: &[f64], hi: &[f64]) -> (f64, u32) {
    let n = c.len();
    debug_assert!(super::well_formed(c, lo, hi));
    let (lo, hi) = (&lo[..n], &hi[..n]);
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..n {
        num += lo[i] * c[i];
        den += lo[i];
    }
    // The all-lower sums are a candidate too (reported as switch point 0): then points
    // whose grades are all 0 never change the result, which lets plans leave them out.
    let y = num / den;
    let valid = !y.is_nan();
    let mut best = if valid { y } else { f64::INFINITY };
    let mut best_k = if valid { 0 } else { NO_SWITCH };
    for k in 0..n {
        // Here `num`, `den` are the sums with the upper grades on `0..k`.
        let d = hi[k] - lo[k];
        num += d * c[k];
        den += d;
        let y = num / den;
        let better = y < best;
        best = if better { y } else { best };
        best_k = if better { k as u32 } else { best_k };
    }
    // After the loop `den = sum hi` and `num = sum hi c`: NaN anywhere in the input has
    // reached them (0 * NaN is NaN).
    if !(den > 0.0) || num.is_nan() || best_k == NO_SWITCH {
        return (f64::NAN, NO_SWITCH);
    }
    (best, best_k)
}

/// Right end of the reduced interval, exactly: the maximum over the switch point `k` of
///
/// ```text
/// y_r(k) = (sum_{i<=k} lo_i c_i + sum_{i>k} hi_i c_i) / (sum_{i<=k} lo_i + sum_{i>k} hi_i)
/// ```
///
/// with its maximizing `k` (the largest one on ties), for `c` ascending and `0 <= lo <= hi`.
///
/// Evaluated from the top, `k = n - 1` (all lower) down to `k = 0`, adding `d_i = hi_i - lo_i`
/// for `i > k` to the all-lower sums, so the denominator suffers no cancellation.
///
/// Edge cases as in [`exact_left`], plus one the switch-point convention cannot express:
/// when only the rules at the smallest point fired and their lower grades are 0, every
/// `k` gives 0/0, while the all-upper vertex gives `y_r = c[0]`. That value is returned
/// with the switch point [`NO_SWITCH`] (read it as -1: "the upper grades everywhere").
/// The all-upper vertex is a candidate in general too (reported as `k = 0`), for the reason
/// given in [`exact_left`].
///
/// # Panics
///
/// In debug builds, when the slices differ in length, are empty, `c` is not ascending or
/// `0 <= lo <= hi` fails (NaN is not a failure).
#[must_use]
pub fn exact_right(c: &[f64], lo: &[f64], hi: &[f64]) -> (f64, u32) {
    let n = c.len();
    debug_assert!(super::well_formed(c, lo, hi));
    let (lo, hi) = (&lo[..n], &hi[..n]);
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..n {
        num += lo[i] * c[i];
        den += lo[i];
    }
    // k = n - 1: all lower.
    let y = num / den;
    let valid = !y.is_nan();
    let mut best = if valid { y } else { f64::NEG_INFINITY };
    let mut best_k = if valid { (n - 1) as u32 } else { NO_SWITCH };
    for k in (0..n - 1).rev() {
        // Here `num`, `den` carry the upper grades on `k + 2..n`; add index `k + 1`.
        let d = hi[k + 1] - lo[k + 1];
        num += d * c[k + 1];
        den += d;
        let y = num / den;
        let better = y > best;
        best = if better { y } else { best };
        best_k = if better { k as u32 } else { best_k };
    }
    // All upper: reached by adding index 0; a candidate like the others (reported as
    // switch point 0, see `exact_left`).
    let d = hi[0] - lo[0];
    num += d * c[0];
    den += d;
    if !(den > 0.0) || num.is_nan() {
        return (f64::NAN, NO_SWITCH);
    }
    let y = num / den;
    if best_k == NO_SWITCH {
        return (y, NO_SWITCH);
    }
    if y > best {
        return (y, 0);
    }
    (best, best_k)
}
