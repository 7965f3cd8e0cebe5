#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

//! From firing strengths to outputs: Mamdani aggregation and defuzzification,
//! weighted averages, Tsukamoto, and centre-of-sets type reduction.

use super::*;
use crate::defuzz;
use crate::norm::{with_snorm, with_tnorm};
use crate::reduce::SortedFirings;

impl Plan {
    /// Infers one output from the firing strengths into `scratch.reduced[output_idx]`,
    /// returning its `y`: a float comes back in a register, where a returned `Reduced`
    /// goes through memory and its piecewise stores stall the copy that reads them back.
    ///
    /// The fused kernels of type-1 outputs (`max_centroid.rs`, `weighted_sugeno.rs`) are
    /// tried here, before the general path's setup. Recording evaluations take the
    /// general path, so that tests comparing the two cover the kernels.
    #[inline]
    pub(crate) fn infer(
        &self,
        output_idx: usize,
        output: &OutputPlan,
        scratch: &mut Scratch,
    ) -> f64 {
        if !scratch.recording {
            match &output.kind {
                OutputKind::Mamdani {
                    max_centroid: Some(kernel),
                    ..
                } => {
                    if let Some(y) = kernel.centroid(&scratch.w_hi) {
                        return scratch.set_point(output_idx, y);
                    }
                }
                OutputKind::Sugeno {
                    weighted: Some(kernel),
                    ..
                } => return scratch.set_point(output_idx, kernel.y(&scratch.w_hi, &scratch.x)),
                _ => {}
            }
        }
        self.infer_general(output_idx, output, scratch)
    }

    /// [`Plan::infer`] by the general path.
    #[inline(never)]
    fn infer_general(&self, output_idx: usize, output: &OutputPlan, scratch: &mut Scratch) -> f64 {
        let links = &self.links[output.links.start as usize..output.links.end as usize];
        match &output.kind {
            OutputKind::MamdaniExact(exact) => {
                let y = exact.defuzzify(
                    (output.min, output.max),
                    links.iter().map(|link| {
                        (
                            link.term,
                            scratch.w_hi[link.rule as usize],
                            link.implication,
                        )
                    }),
                    &mut scratch.exact,
                );
                scratch.set_point(output_idx, y)
            }
            OutputKind::Mamdani {
                defuzzifier,
                points,
                aggregation,
                grid,
                reducer,
                unit_sets,
                ..
            } => {
                let xs = &self.grids[grid.start as usize..grid.end as usize];
                let n = xs.len();
                // A type-1 centroid sums over the samples, in `defuzz::SUM_LANES` running
                // sums by sample index modulo the lanes. Samples no fired set reaches hold the
                // identity 0 and add exact zeros to those sums (a running sum starts at +0
                // and never becomes -0), so only the window from the first whole lane block
                // holding a fired sample to the last fired sample is filled and summed.
                // Other defuzzifiers and the type reducers read every sample.
                let window = self.kind == SystemType::Type1
                    && *defuzzifier == Defuzzifier::Centroid
                    && *points != SamplePoints::Trapezoid;
                // Type-1 max aggregation over sets in [0, inf): the links of one set under
                // min or product implication merge into its first link with the largest
                // strength. The max of I(w_k, s) over k is I(max w_k, s) (min and max
                // select operands; the rounding of w * s is monotonic in w for s >= 0), so
                // the grades are the same values (a zero may take the other sign, which no
                // defuzzifier sees). Links under other implications keep their own.
                let merge =
                    self.kind == SystemType::Type1 && *unit_sets && *aggregation == SNorm::Maximum;
                let first_link = output.links.start;
                let merged = &mut scratch.merged[..links.len()];
                if merge {
                    merged.fill(0.0);
                }
                let mut fired = false;
                let mut finite = true;
                let (mut lo, mut hi) = (n, 0);
                for (link_idx, link) in links.iter().enumerate() {
                    let w = scratch.w_hi[link.rule as usize];
                    if w > 0.0 {
                        fired = true;
                        finite &= w.is_finite();
                        if link.span.0 < link.span.1 {
                            lo = lo.min(link.span.0 as usize);
                            hi = hi.max(link.span.1 as usize);
                        }
                        if merge {
                            let into = if mergeable(link.implication) {
                                (link.same_set - first_link) as usize
                            } else {
                                link_idx
                            };
                            let m = &mut merged[into];
                            *m = if *m > w { *m } else { w };
                        }
                    }
                }
                if !fired {
                    return scratch.set_point(output_idx, f64::NAN);
                }
                let (lo, hi) = if !window {
                    (0, n)
                } else if lo < hi {
                    (lo / defuzz::SUM_LANES * defuzz::SUM_LANES, hi)
                } else {
                    (0, 0)
                };
                let (agg_lo, agg_hi) = (&mut scratch.agg_lo[..n], &mut scratch.agg_hi[..n]);
                agg_hi[lo..hi].fill(aggregation.identity());
                if self.kind == SystemType::Interval2 {
                    agg_lo.fill(aggregation.identity());
                }
                if merge && finite {
                    for (link, &w) in links.iter().zip(merged.iter()) {
                        if w > 0.0 {
                            let (first, end) = (link.span.0 as usize, link.span.1 as usize);
                            let set = link.set as usize + first..link.set as usize + end;
                            if mergeable(link.implication) {
                                aggregate_max_finite(
                                    link.implication,
                                    w,
                                    &self.set_hi[set],
                                    &mut agg_hi[first..end],
                                );
                            } else {
                                aggregate(
                                    SNorm::Maximum,
                                    link.implication,
                                    w,
                                    &self.set_hi[set],
                                    &mut agg_hi[first..end],
                                );
                            }
                        }
                    }
                }
                for link in links.iter().filter(|_| !(merge && finite)) {
                    let (w_lo, w_hi) = (
                        scratch.w_lo[link.rule as usize],
                        scratch.w_hi[link.rule as usize],
                    );
                    // T(0, x) = 0 and S(s, 0) = s for every norm: unfired rules change nothing.
                    if !(w_hi > 0.0) {
                        continue;
                    }
                    // Only the samples where the set is not 0: elsewhere I(w, 0) = 0 and
                    // S(agg, 0) = agg for every norm.
                    let (first, end) = (link.span.0 as usize, link.span.1 as usize);
                    let set = link.set as usize + first..link.set as usize + end;
                    aggregate(
                        *aggregation,
                        link.implication,
                        w_hi,
                        &self.set_hi[set.clone()],
                        &mut agg_hi[first..end],
                    );
                    if self.kind == SystemType::Interval2 {
                        aggregate(
                            *aggregation,
                            link.implication,
                            w_lo,
                            &self.set_lo[set],
                            &mut agg_lo[first..end],
                        );
                    }
                }
                match self.kind {
                    SystemType::Type1 => {
                        let (xs, mu) = (&xs[lo..hi], &agg_hi[lo..hi]);
                        let y = if window {
                            defuzz::sampled_centroid(xs, mu)
                        } else {
                            defuzz::defuzzify(*defuzzifier, *points, xs, mu)
                        };
                        scratch.set_point(output_idx, y)
                    }
                    SystemType::Interval2 => {
                        let out = &mut scratch.reduced[output_idx];
                        reducer.reduce_into(
                            &SortedFirings {
                                left_c: xs,
                                left_lo: agg_lo,
                                left_hi: agg_hi,
                                right_c: xs,
                                right_lo: agg_lo,
                                right_hi: agg_hi,
                            },
                            out,
                        );
                        out.y
                    }
                }
            }
            OutputKind::Sugeno {
                weighted_sum,
                grouping,
                consequents,
                reducer,
                orders,
                ..
            } => match self.kind {
                SystemType::Type1 => {
                    let (x, outputs, stack) =
                        (&scratch.x, &scratch.previous, &mut scratch.formula_stack);
                    let y = self.weighted(
                        links,
                        *grouping,
                        *weighted_sum,
                        scratch.w_hi.as_slice(),
                        &mut scratch.group_hi,
                        |term, degree| consequents[term].value(x, outputs, degree, stack).lower,
                    );
                    scratch.set_point(output_idx, y)
                }
                SystemType::Interval2 => self.center_of_sets(
                    output_idx,
                    links,
                    *grouping,
                    consequents,
                    *reducer,
                    orders.as_ref(),
                    scratch,
                ),
            },
            OutputKind::Tsukamoto {
                weighted_sum,
                grouping,
                sets,
            } => {
                // The inverse at the strength: each rule's crisp conclusion (fuzzylite's
                // `Term::tsukamoto`). With grouping, one strength per term.
                let y = self.weighted(
                    links,
                    *grouping,
                    *weighted_sum,
                    scratch.w_hi.as_slice(),
                    &mut scratch.group_hi,
                    |term, w| sets[term].tsukamoto(w),
                );
                scratch.set_point(output_idx, y)
            }
        }
    }

    /// Type-1 weighted average or sum over links of `value(term, strength)`, optionally
    /// grouping strengths by term. Links whose rule did not fire are skipped; the others'
    /// strengths are hedged first (see [`Consequent`](crate::Consequent)'s hedges).
    #[inline]
    fn weighted(
        &self,
        links: &[Link],
        grouping: Option<SNorm>,
        weighted_sum: bool,
        w: &[f64],
        groups: &mut [f64],
        mut value: impl FnMut(usize, f64) -> f64,
    ) -> f64 {
        let mut sum_w = 0.0;
        let mut sum_wz = 0.0;
        if let Some(s) = grouping {
            let n_terms = groups.len();
            groups.fill(s.identity());
            for link in links {
                let g = &mut groups[link.term as usize];
                let w = w[link.rule as usize];
                // An unfired rule leaves the group as it is (S(g, 0) = g), hedged or not.
                if link.is_hedged() {
                    if w > 0.0 {
                        *g = s.apply(*g, self.hedged(link, w));
                    }
                } else {
                    *g = s.apply(*g, w);
                }
            }
            for (term, &g) in groups.iter().enumerate().take(n_terms) {
                if g > 0.0 {
                    sum_w += g;
                    sum_wz += g * value(term, g);
                }
            }
        } else {
            for link in links {
                let mut g = w[link.rule as usize];
                if g > 0.0 {
                    if link.is_hedged() {
                        g = self.hedged(link, g);
                    }
                    sum_w += g;
                    sum_wz += g * value(link.term as usize, g);
                }
            }
        }
        weighted_y(sum_w, sum_wz, weighted_sum)
    }

    /// Centre-of-sets type reduction of an IT2 Sugeno output into
    /// `scratch.reduced[output_idx]`; returns its `y`.
    #[allow(clippy::too_many_arguments)]
    fn center_of_sets(
        &self,
        output_idx: usize,
        links: &[Link],
        grouping: Option<SNorm>,
        consequents: &[Consequent],
        reducer: TypeReducer,
        orders: Option<&(Range<u32>, Range<u32>)>,
        scratch: &mut Scratch,
    ) -> f64 {
        // Points: one per term when grouped, else one per link. Gather their firing
        // intervals and consequent intervals.
        let n = if let Some(s) = grouping {
            let n = consequents.len();
            scratch.group_lo[..n].fill(s.identity());
            scratch.group_hi[..n].fill(s.identity());
            for link in links {
                let term = link.term as usize;
                let w = self.link_strength(link, scratch);
                scratch.group_lo[term] = s.apply(scratch.group_lo[term], w.lower);
                scratch.group_hi[term] = s.apply(scratch.group_hi[term], w.upper);
            }
            for term in 0..n {
                let c = consequents[term].value(
                    &scratch.x,
                    &scratch.previous,
                    f64::NAN,
                    &mut scratch.formula_stack,
                );
                scratch.c_lo[term] = c.lower;
                scratch.c_hi[term] = c.upper;
                scratch.agg_lo[term] = scratch.group_lo[term];
                scratch.agg_hi[term] = scratch.group_hi[term];
            }
            n
        } else {
            for (point, link) in links.iter().enumerate() {
                // IT2 formulas never read the degree (checked when built).
                let c = consequents[link.term as usize].value(
                    &scratch.x,
                    &scratch.previous,
                    f64::NAN,
                    &mut scratch.formula_stack,
                );
                scratch.c_lo[point] = c.lower;
                scratch.c_hi[point] = c.upper;
                let w = self.link_strength(link, scratch);
                scratch.agg_lo[point] = w.lower;
                scratch.agg_hi[point] = w.upper;
            }
            links.len()
        };
        if !scratch.agg_hi[..n].iter().any(|&w| w > 0.0) {
            return scratch.set_point(output_idx, f64::NAN);
        }
        // The point reducers need no sorting: their sums run in point order.
        if let Some(y) = reducer.unsorted_y(
            &scratch.c_lo[..n],
            &scratch.c_hi[..n],
            &scratch.agg_lo[..n],
            &scratch.agg_hi[..n],
        ) {
            return scratch.set_point(output_idx, y);
        }
        let (left, right): (&[u32], &[u32]) = match orders {
            Some((left, right)) => (
                &self.orders[left.start as usize..left.end as usize],
                &self.orders[right.start as usize..right.end as usize],
            ),
            None => {
                // Input-dependent consequents: sort this call's points (insertion sort, no
                // allocation; n is the number of rules or terms).
                sort_indices(&mut scratch.sort_left[..n], &scratch.c_lo[..n]);
                sort_indices(&mut scratch.sort_right[..n], &scratch.c_hi[..n]);
                (&scratch.sort_left[..n], &scratch.sort_right[..n])
            }
        };
        // Unfired points change no centroid: leave them out, so that the reducers walk the
        // fired ones only (a 5 x 5 table fires at most 4 of 25). The switch points are
        // mapped back to indices of all the sorted points.
        let compact = reducer.ignores_unfired();
        let [left_c, left_lo, left_hi, right_c, right_lo, right_hi] = &mut scratch.sorted;
        let (kept_left, kept_right) = (&mut scratch.kept_left, &mut scratch.kept_right);
        let (lo, hi) = (&scratch.agg_lo, &scratch.agg_hi);
        let m = gather(
            left,
            &scratch.c_lo,
            lo,
            hi,
            compact,
            [left_c, left_lo, left_hi],
            kept_left,
        );
        gather(
            right,
            &scratch.c_hi,
            lo,
            hi,
            compact,
            [right_c, right_lo, right_hi],
            kept_right,
        );
        let out = &mut scratch.reduced[output_idx];
        let firings =
            SortedFirings::first(m, [left_c, left_lo, left_hi], [right_c, right_lo, right_hi]);
        reducer.reduce_into(&firings, out);
        full_switches_in_place(out, &kept_left[..m], &kept_right[..m]);
        out.y
    }
}

/// Gathers points in `order` into `out` = (consequents, lower, upper grades), leaving out
/// the unfired ones when `compact`; `kept` gets each kept point's index in `order`.
/// Returns how many were kept.
#[inline]
fn gather(
    order: &[u32],
    c: &[f64],
    lo: &[f64],
    hi: &[f64],
    compact: bool,
    out: [&mut Vec<f64>; 3],
    kept: &mut [u32],
) -> usize {
    let [out_c, out_lo, out_hi] = out;
    let mut m = 0;
    for (k, &p) in order.iter().enumerate() {
        let p = p as usize;
        if compact && hi[p] == 0.0 {
            continue;
        }
        out_c[m] = c[p];
        out_lo[m] = lo[p];
        out_hi[m] = hi[p];
        kept[m] = k as u32;
        m += 1;
    }
    m
}

/// Turns the switch points of a reduction over kept points into indices of all the
/// points.
#[inline]
pub(super) fn full_switches_in_place(reduced: &mut Reduced, kept_left: &[u32], kept_right: &[u32]) {
    if let Some(&l) = kept_left.get(reduced.l as usize) {
        reduced.l = l;
    }
    if let Some(&r) = kept_right.get(reduced.r as usize) {
        reduced.r = r;
    }
}

impl Plan {
    /// A link's interval strength after its hedges; a rule that did not fire keeps its
    /// strength (hedges such as `not` would otherwise fire it).
    #[inline]
    fn link_strength(&self, link: &Link, scratch: &Scratch) -> Interval {
        let w = Interval::new(
            scratch.w_lo[link.rule as usize],
            scratch.w_hi[link.rule as usize],
        );
        if link.is_hedged() && w.upper > 0.0 {
            self.hedged_interval(link, w)
        } else {
            w
        }
    }
}

/// True for the implications whose links of one set merge (see `Link::same_set`).
#[inline]
fn mergeable(implication: TNorm) -> bool {
    matches!(implication, TNorm::Minimum | TNorm::Product)
}

/// [`aggregate`] for max aggregation with min or product implication (others go to
/// `aggregate`) when `w` and `set` are finite: then no operand is NaN, and the NaN rules
/// are left out (the selects are `aggregate`'s, so the results are its values).
#[inline]
fn aggregate_max_finite(implication: TNorm, w: f64, set: &[f64], agg: &mut [f64]) {
    debug_assert!(w.is_finite() && set.iter().all(|s| s.is_finite()));
    match implication {
        TNorm::Minimum => {
            for (a, &s) in agg.iter_mut().zip(set) {
                let m = if w < s { w } else { s };
                *a = if *a > m { *a } else { m };
            }
        }
        TNorm::Product => {
            for (a, &s) in agg.iter_mut().zip(set) {
                let m = w * s;
                *a = if *a > m { *a } else { m };
            }
        }
        _ => aggregate(SNorm::Maximum, implication, w, set, agg),
    }
}

/// `agg = S(agg, I(w, set))` pointwise. The usual max-min and max-product pairs are
/// spelled out (with `norm.rs`'s NaN rules) so that the loop over the grid vectorizes.
#[inline]
fn aggregate(aggregation: SNorm, implication: TNorm, w: f64, set: &[f64], agg: &mut [f64]) {
    #[inline(always)]
    fn max_nan(a: f64, b: f64) -> f64 {
        let m = if a > b { a } else { b };
        // `|`, not `||`: no branch, so the loops below vectorize.
        if a.is_nan() | b.is_nan() {
            f64::NAN
        } else {
            m
        }
    }
    #[inline(always)]
    fn min_nan(a: f64, b: f64) -> f64 {
        let m = if a < b { a } else { b };
        if a.is_nan() | b.is_nan() {
            f64::NAN
        } else {
            m
        }
    }
    match (aggregation, implication) {
        (SNorm::Maximum, TNorm::Minimum) => {
            for (a, &s) in agg.iter_mut().zip(set) {
                *a = max_nan(*a, min_nan(w, s));
            }
        }
        (SNorm::Maximum, TNorm::Product) => {
            for (a, &s) in agg.iter_mut().zip(set) {
                *a = max_nan(*a, w * s);
            }
        }
        _ => with_snorm!(aggregation, |aggregate| with_tnorm!(implication, |imply| {
            for (a, &s) in agg.iter_mut().zip(set) {
                *a = aggregate(*a, imply(w, s));
            }
        })),
    }
}

/// The reduction of a weighted average or sum (see [`weighted_y`]).
#[inline]
pub(super) fn finish_weighted(sum_w: f64, sum_wz: f64, weighted_sum: bool) -> Reduced {
    Reduced::point(weighted_y(sum_w, sum_wz, weighted_sum))
}

/// A weighted average `sum_wz / sum_w`, or the sum `sum_wz`; NaN when nothing fired.
#[inline]
pub(super) fn weighted_y(sum_w: f64, sum_wz: f64, weighted_sum: bool) -> f64 {
    if !(sum_w > 0.0) {
        return f64::NAN;
    }
    if weighted_sum {
        sum_wz
    } else {
        sum_wz / sum_w
    }
}

#[inline]
pub(super) fn nan_reduced() -> Reduced {
    Reduced::point(f64::NAN)
}

/// Sorts `indices` (filled with 0..n) by `keys`, ascending; stable.
fn sort_indices(indices: &mut [u32], keys: &[f64]) {
    for (i, slot) in indices.iter_mut().enumerate() {
        *slot = i as u32;
    }
    for i in 1..indices.len() {
        let current = indices[i];
        let key = keys[current as usize];
        let mut j = i;
        while j > 0 && keys[indices[j - 1] as usize] > key {
            indices[j] = indices[j - 1];
            j -= 1;
        }
        indices[j] = current;
    }
}
