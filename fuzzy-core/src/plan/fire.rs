#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

//! Firing strengths: antecedent programs, and the activation methods of rule blocks.

use super::*;
use crate::norm::{with_snorm, with_tnorm};
use crate::rule::Comparison;

impl Plan {
    /// A rule's antecedent grade: `and` chains folded directly (the interpreter's
    /// operations in its order, without the stack), other programs interpreted.
    #[inline]
    pub(super) fn rule_grade(
        &self,
        rule: &RulePlan,
        block: &BlockPlan,
        scratch: &mut Scratch,
    ) -> Interval {
        if rule.chain {
            let slots = &self.rule_slots[rule.slots.start as usize..rule.slots.end as usize];
            let (mut lo, mut hi) = (
                scratch.mu_lo[slots[0] as usize],
                scratch.mu_hi[slots[0] as usize],
            );
            for &slot in &slots[1..] {
                lo = block.and.apply(lo, scratch.mu_lo[slot as usize]);
                hi = block.and.apply(hi, scratch.mu_hi[slot as usize]);
            }
            return Interval::new(lo, hi);
        }
        self.run(
            &self.ops[rule.ops.start as usize..rule.ops.end as usize],
            block,
            scratch,
        )
    }

    /// Computes the firing strengths of a block's rules, then applies its activation.
    pub(super) fn fire_block(&self, block: &BlockPlan, scratch: &mut Scratch) {
        if self.kind == SystemType::Type1 {
            self.fire_block_type1(block, scratch);
            return;
        }
        for rule_idx in block.rules.clone() {
            let rule = &self.rules[rule_idx as usize];
            let grade = self.rule_grade(rule, block, scratch);
            scratch.w_lo[rule_idx as usize] = rule.weight * ordered_lower(grade);
            scratch.w_hi[rule_idx as usize] = rule.weight * grade.upper;
        }
        let range = block.rules.start as usize..block.rules.end as usize;
        activate(block.activation, range, scratch);
    }

    /// [`Plan::fire_block`] of a type-1 plan. Its grades are points (`mu_lo == mu_hi`), on
    /// which the interval computation repeats each operation on two equal operands: the
    /// upper grades alone give both ends, bit for bit (and `ordered_lower` keeps them).
    ///
    /// A threshold looks at one rule at a time: it is applied as each strength is computed
    /// (`block.keep`), not in a pass of its own. The other activations rank or sum the
    /// whole block afterwards.
    #[inline]
    fn fire_block_type1(&self, block: &BlockPlan, scratch: &mut Scratch) {
        self.fire_long_rules_type1(block, scratch);
        if !matches!(
            block.activation,
            Activation::General | Activation::Threshold { .. }
        ) {
            let range = block.rules.start as usize..block.rules.end as usize;
            activate(block.activation, range, scratch);
        }
    }

    /// The strengths of a type-1 block with rules of any form. Each pair of norms gets a
    /// loop of its own, with the norms inlined rather than dispatched at every
    /// application of a long antecedent (the same `apply`, so the same bits).
    #[inline(never)]
    fn fire_long_rules_type1(&self, block: &BlockPlan, scratch: &mut Scratch) {
        with_tnorm!(block.and, |and| with_snorm!(block.or, |or| {
            self.fire_rules_type1(block, scratch, and, or)
        }));
    }

    /// The strengths of a type-1 block's rules, with its norms `and` and `or`.
    #[inline(always)]
    fn fire_rules_type1(
        &self,
        block: &BlockPlan,
        scratch: &mut Scratch,
        and: impl Fn(f64, f64) -> f64 + Copy,
        or: impl Fn(f64, f64) -> f64 + Copy,
    ) {
        let range = block.rules.start as usize..block.rules.end as usize;
        // Slices of the block's length, so that the loop checks no bounds but the slots'.
        let rules = &self.rules[range.clone()];
        let (mu, stack) = (scratch.mu_hi.as_slice(), scratch.stack_hi.as_mut_slice());
        let w_lo = &mut scratch.w_lo[range.clone()];
        let w_hi = &mut scratch.w_hi[range];
        for ((rule, lo), hi) in rules.iter().zip(w_lo).zip(w_hi) {
            let w = block
                .keep
                .apply(rule.weight * self.rule_grade_type1(rule, mu, stack, and, or));
            *lo = w;
            *hi = w;
        }
    }

    /// [`Plan::rule_grade`] on the upper grades `mu` only (type-1 plans), with the
    /// interpreter's `stack` and the block's norms.
    #[inline(always)]
    fn rule_grade_type1(
        &self,
        rule: &RulePlan,
        mu: &[f64],
        stack: &mut [f64],
        and: impl Fn(f64, f64) -> f64,
        or: impl Fn(f64, f64) -> f64,
    ) -> f64 {
        // The short forms without the chain's slot list or the program: one term,
        // `a and b` (the chain's first fold), `a or b`.
        match rule.short {
            ShortForm::Load(a) => return mu[a as usize],
            ShortForm::And(a, b) => return and(mu[a as usize], mu[b as usize]),
            ShortForm::Or(a, b) => return or(mu[a as usize], mu[b as usize]),
            ShortForm::Program => {}
        }
        if rule.chain {
            let slots = &self.rule_slots[rule.slots.start as usize..rule.slots.end as usize];
            return match *slots {
                [first, ref rest @ ..] => rest
                    .iter()
                    .fold(mu[first as usize], |g, &slot| and(g, mu[slot as usize])),
                [] => unreachable!("a chain loads at least one slot"),
            };
        }
        let program = &self.ops[rule.ops.start as usize..rule.ops.end as usize];
        let mut top = 0usize;
        for &op in program {
            match op {
                Op::Load(slot) => {
                    stack[top] = mu[slot as usize];
                    top += 1;
                }
                // On a point, `apply_hedge` applies the hedge to both (equal) ends.
                Op::Hedge(hedge) => stack[top - 1] = hedge.apply(stack[top - 1]),
                Op::Not => stack[top - 1] = 1.0 - stack[top - 1],
                Op::And => {
                    top -= 1;
                    stack[top - 1] = and(stack[top - 1], stack[top]);
                }
                Op::Or => {
                    top -= 1;
                    stack[top - 1] = or(stack[top - 1], stack[top]);
                }
            }
        }
        debug_assert_eq!(top, 1, "a compiled antecedent leaves one value");
        stack[0]
    }

    /// Runs an antecedent program on interval grades (type-1 grades are degenerate
    /// intervals, so one interpreter serves both).
    #[inline]
    pub(crate) fn run(&self, program: &[Op], block: &BlockPlan, scratch: &mut Scratch) -> Interval {
        let (lo, hi) = (&mut scratch.stack_lo, &mut scratch.stack_hi);
        let mut top = 0usize;
        for &op in program {
            match op {
                Op::Load(slot) => {
                    lo[top] = scratch.mu_lo[slot as usize];
                    hi[top] = scratch.mu_hi[slot as usize];
                    top += 1;
                }
                Op::Hedge(hedge) => {
                    let g = apply_hedge(hedge, Interval::new(lo[top - 1], hi[top - 1]));
                    lo[top - 1] = g.lower;
                    hi[top - 1] = g.upper;
                }
                Op::Not => {
                    let l = lo[top - 1];
                    lo[top - 1] = 1.0 - hi[top - 1];
                    hi[top - 1] = 1.0 - l;
                }
                Op::And => {
                    top -= 1;
                    lo[top - 1] = block.and.apply(lo[top - 1], lo[top]);
                    hi[top - 1] = block.and.apply(hi[top - 1], hi[top]);
                }
                Op::Or => {
                    top -= 1;
                    lo[top - 1] = block.or.apply(lo[top - 1], lo[top]);
                    hi[top - 1] = block.or.apply(hi[top - 1], hi[top]);
                }
            }
        }
        debug_assert_eq!(top, 1, "a compiled antecedent leaves one value");
        Interval::new(lo[0], hi[0])
    }
}

/// The lower end of a firing grade, at most the upper end. The norms are monotonic, but
/// the rounding of Hamacher's and Einstein's products is not: the lower grade can come out
/// an ulp above the upper one, which the type reducers' invariant forbids. NaN passes.
#[inline]
pub(crate) fn ordered_lower(grade: Interval) -> f64 {
    if grade.lower > grade.upper {
        grade.upper
    } else {
        grade.lower
    }
}

/// Applies a block's activation method to its rules' strengths (selection by the upper
/// strength in IT2 systems; unselected rules get `[0, 0]`).
pub(crate) fn activate(activation: Activation, range: Range<usize>, scratch: &mut Scratch) {
    let (w_lo, w_hi) = (
        &mut scratch.w_lo[range.clone()],
        &mut scratch.w_hi[range.clone()],
    );
    let clear = |i: usize, w_lo: &mut [f64], w_hi: &mut [f64]| {
        w_lo[i] = 0.0;
        w_hi[i] = 0.0;
    };
    match activation {
        Activation::General => {}
        Activation::Proportional => {
            let sum: f64 = w_hi.iter().sum();
            if sum > 0.0 {
                for (lo, hi) in w_lo.iter_mut().zip(w_hi.iter_mut()) {
                    *lo /= sum;
                    *hi /= sum;
                }
            }
        }
        Activation::Threshold {
            comparison,
            threshold,
        } => {
            for i in 0..w_hi.len() {
                if !comparison.holds(w_hi[i], threshold) {
                    clear(i, w_lo, w_hi);
                }
            }
        }
        Activation::First { count, threshold } | Activation::Last { count, threshold } => {
            let n = w_hi.len();
            let mut activated = 0usize;
            for k in 0..n {
                let i = if matches!(activation, Activation::First { .. }) {
                    k
                } else {
                    n - 1 - k
                };
                if activated < count && w_hi[i] > 0.0 && w_hi[i] >= threshold {
                    activated += 1;
                } else {
                    clear(i, w_lo, w_hi);
                }
            }
        }
        Activation::Highest { count } | Activation::Lowest { count } => {
            let highest = matches!(activation, Activation::Highest { .. });
            let order = &mut scratch.order[range];
            // Rank the fired rules; ties keep rule order.
            let mut n_fired = 0;
            for i in 0..w_hi.len() {
                if w_hi[i] > 0.0 {
                    order[n_fired] = i as u32;
                    n_fired += 1;
                }
            }
            let ranked = &mut order[..n_fired];
            for i in 1..ranked.len() {
                let current = ranked[i];
                let key = w_hi[current as usize];
                let mut j = i;
                while j > 0 && {
                    let other = w_hi[ranked[j - 1] as usize];
                    if highest {
                        other < key
                    } else {
                        other > key
                    }
                } {
                    ranked[j] = ranked[j - 1];
                    j -= 1;
                }
                ranked[j] = current;
            }
            for (rank, &i) in ranked.iter().enumerate() {
                if rank >= count {
                    clear(i as usize, w_lo, w_hi);
                }
            }
        }
    }
}

/// A type-1 block's threshold as the strengths it keeps: `w` is kept when
/// `(lo <= w && w <= hi) != outside`, and replaced by 0 otherwise. Every [`Comparison`]
/// with a threshold is such a range (`w > t` is `w >= next_up(t)`), so the test is two
/// comparisons without a dispatch per rule. Keeping every strength, NaN included, is the
/// empty range taken from outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Keep {
    lo: f64,
    hi: f64,
    outside: bool,
}

impl Keep {
    const EMPTY: (f64, f64) = (f64::INFINITY, f64::NEG_INFINITY);

    /// What `activation` keeps as each strength is computed: its threshold's range, or
    /// every strength.
    pub(crate) fn of(activation: Activation) -> Keep {
        let Activation::Threshold {
            comparison,
            threshold: t,
        } = activation
        else {
            return Keep::range(Keep::EMPTY, true);
        };
        if t.is_nan() {
            // Every comparison with NaN fails but `!=`.
            return Keep::range(Keep::EMPTY, comparison == Comparison::NotEqual);
        }
        let inf = f64::INFINITY;
        match comparison {
            Comparison::Less if t == -inf => Keep::range(Keep::EMPTY, false),
            Comparison::Less => Keep::range((-inf, t.next_down()), false),
            Comparison::LessOrEqual => Keep::range((-inf, t), false),
            Comparison::Equal => Keep::range((t, t), false),
            Comparison::NotEqual => Keep::range((t, t), true),
            Comparison::GreaterOrEqual => Keep::range((t, inf), false),
            Comparison::Greater if t == inf => Keep::range(Keep::EMPTY, false),
            Comparison::Greater => Keep::range((t.next_up(), inf), false),
        }
    }

    fn range((lo, hi): (f64, f64), outside: bool) -> Keep {
        Keep { lo, hi, outside }
    }

    /// `w` if it is kept, else 0.
    #[inline(always)]
    pub(crate) fn apply(self, w: f64) -> f64 {
        if (self.lo <= w && w <= self.hi) != self.outside {
            w
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Strengths and thresholds where the ranges could go wrong: zeros of both signs,
    /// infinities, NaN, subnormals and the neighbours of each.
    fn edges() -> Vec<f64> {
        let mut values = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1e-6,
            0.5,
            1.0,
            -1.0,
            f64::MAX,
            f64::MIN,
        ];
        let neighbours: Vec<f64> = values
            .iter()
            .flat_map(|&v: &f64| [v.next_up(), v.next_down()])
            .collect();
        values.extend(neighbours);
        values
    }

    #[test]
    fn keep_is_the_threshold_comparison() {
        let comparisons = [
            Comparison::Less,
            Comparison::LessOrEqual,
            Comparison::Equal,
            Comparison::NotEqual,
            Comparison::GreaterOrEqual,
            Comparison::Greater,
        ];
        for comparison in comparisons {
            for &threshold in &edges() {
                let keep = Keep::of(Activation::Threshold {
                    comparison,
                    threshold,
                });
                for &w in &edges() {
                    let expected = if comparison.holds(w, threshold) {
                        w
                    } else {
                        0.0
                    };
                    assert_eq!(
                        keep.apply(w).to_bits(),
                        expected.to_bits(),
                        "{w:?} {comparison:?} {threshold:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn other_activations_keep_every_strength() {
        let keep = Keep::of(Activation::General);
        for &w in &edges() {
            assert_eq!(keep.apply(w).to_bits(), w.to_bits());
        }
    }
}
