//! Type-1 Takagi-Sugeno outputs with finite constant consequents, no grouping and no
//! hedges: the weighted average or sum over (rule, constant) pairs without branches.
//!
//! The general path (`infer.rs`'s `weighted`) skips the links whose rule did not fire
//! (strength 0, or NaN). Here they add `0` to the sum of strengths and `0 * z`, a zero,
//! to the sum of products: both sums start at +0, so they are never -0 (`x + y` is -0
//! only when both are), and adding a zero of either sign leaves them as they are. So the
//! sums are the general path's bit for bit, where an unpredictable branch per link cost
//! more than the two additions.

use super::infer::weighted_y;
use super::*;

/// The links of one output as (rule, consequent), in link order.
#[derive(Clone, Debug)]
pub(crate) struct ConstantSugeno {
    links: Vec<(u32, f64)>,
    weighted_sum: bool,
}

impl ConstantSugeno {
    /// The kernel of a type-1 Sugeno output whose links are unhedged and conclude finite
    /// constants, without grouping; `None` for other outputs (an infinite constant makes
    /// `0 * z` NaN).
    pub(super) fn new(
        kind: SystemType,
        grouping: Option<SNorm>,
        weighted_sum: bool,
        links: &[Link],
        consequents: &[Consequent],
    ) -> Option<ConstantSugeno> {
        if kind != SystemType::Type1 || grouping.is_some() {
            return None;
        }
        let links = links
            .iter()
            .map(|link| match consequents[link.term as usize].constant() {
                Some(c) if !link.is_hedged() && c.lower.is_finite() => Some((link.rule, c.lower)),
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?;
        Some(ConstantSugeno {
            links,
            weighted_sum,
        })
    }

    /// The output's `y` from the rules' strengths `w` (NaN when no rule fired).
    #[inline]
    pub(super) fn y(&self, w: &[f64]) -> f64 {
        let mut sum_w = 0.0;
        let mut sum_wz = 0.0;
        for &(rule, z) in &self.links {
            let g = w[rule as usize];
            // An unfired rule's strength as 0 (NaN fails `>`).
            let g = if g > 0.0 { g } else { 0.0 };
            sum_w += g;
            sum_wz += g * z;
        }
        weighted_y(sum_w, sum_wz, self.weighted_sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kernel(links: &[(u32, f64)], weighted_sum: bool) -> ConstantSugeno {
        ConstantSugeno {
            links: links.to_vec(),
            weighted_sum,
        }
    }

    #[test]
    fn unfired_rules_add_nothing() {
        let k = kernel(&[(0, -5.0), (1, 15.0), (2, -25.0)], false);
        assert!(k.y(&[0.0, f64::NAN, 0.0]).is_nan());
        assert_eq!(k.y(&[0.0, 0.5, f64::NAN]), 15.0);
        assert_eq!(k.y(&[0.25, 0.0, 0.75]).to_bits(), (-20.0f64).to_bits());
        // A zero sum of products stays +0 past unfired negative constants.
        let k = kernel(&[(0, 0.0), (1, -5.0)], true);
        assert_eq!(k.y(&[0.5, 0.0]).to_bits(), 0.0f64.to_bits());
    }
}
