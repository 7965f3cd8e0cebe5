//! Type-1 Takagi-Sugeno outputs with constant or linear consequents, no grouping and no
//! hedges: the weighted average or sum over (rule, consequent) pairs, with the
//! consequents' coefficients in one flat array.
//!
//! The general path (`infer.rs`'s `weighted`) skips the links whose rule did not fire
//! (strength 0, or NaN), and evaluates a linear consequent only for a fired rule. When
//! every consequent is a finite constant, the unfired links instead add `0` to the sum of
//! strengths and `0 * z`, a zero, to the sum of products: both sums start at +0, so they
//! are never -0 (`x + y` is -0 only when both are), and adding a zero of either sign
//! leaves them as they are. So the sums are the general path's bit for bit, without an
//! unpredictable branch per link. A linear consequent can be infinite at an admitted
//! input, where `0 * z` is NaN: those outputs keep the branch.

use super::infer::weighted_y;
use super::*;

/// The links of one output in link order, each with its consequent.
#[derive(Clone, Debug)]
pub(crate) struct WeightedSugeno {
    links: Vec<SugenoLink>,
    /// The linear consequents' coefficients, each link's at `SugenoLink::coefficients`.
    coefficients: Vec<f64>,
    weighted_sum: bool,
    /// True when every consequent is a finite constant (see the module's comment).
    branch_free: bool,
}

/// One link: the rule whose strength weighs the consequent `constant + sum(c_i * x_i)`,
/// where `c` is `coefficients[range]`, `x` the inputs from the first (empty for a
/// constant consequent).
#[derive(Clone, Copy, Debug)]
struct SugenoLink {
    rule: u32,
    constant: f64,
    coefficients: (u32, u32),
}

impl WeightedSugeno {
    /// The kernel of a type-1 Sugeno output whose links are unhedged and conclude
    /// constants or linear functions, without grouping; `None` for other outputs.
    pub(super) fn new(
        kind: SystemType,
        grouping: Option<SNorm>,
        weighted_sum: bool,
        n_inputs: usize,
        links: &[Link],
        consequents: &[Consequent],
    ) -> Option<WeightedSugeno> {
        if kind != SystemType::Type1 || grouping.is_some() {
            return None;
        }
        let mut coefficients = Vec::new();
        let mut branch_free = true;
        let mut kernel_links = Vec::with_capacity(links.len());
        for link in links {
            if link.is_hedged() {
                return None;
            }
            let start = coefficients.len() as u32;
            let constant = match &consequents[link.term as usize] {
                Consequent::Constant(c) => {
                    branch_free &= c.lower.is_finite();
                    c.lower
                }
                Consequent::Linear(linear) => {
                    branch_free = false;
                    // `Linear::eval` zips the coefficients with the inputs.
                    let n = linear.coefficients.len().min(n_inputs);
                    coefficients.extend_from_slice(&linear.coefficients[..n]);
                    linear.constant
                }
                Consequent::IntervalLinear(_) | Consequent::Formula(_) => return None,
            };
            kernel_links.push(SugenoLink {
                rule: link.rule,
                constant,
                coefficients: (start, coefficients.len() as u32),
            });
        }
        Some(WeightedSugeno {
            links: kernel_links,
            coefficients,
            weighted_sum,
            branch_free,
        })
    }

    /// The output's `y` from the rules' strengths `w` at the admitted inputs `x` (NaN when
    /// no rule fired).
    #[inline]
    pub(super) fn y(&self, w: &[f64], x: &[f64]) -> f64 {
        if !self.branch_free {
            return self.y_with_branches(w, x);
        }
        let mut sum_w = 0.0;
        let mut sum_wz = 0.0;
        for link in &self.links {
            let g = w[link.rule as usize];
            // An unfired rule's strength as 0 (NaN fails `>`).
            let g = if g > 0.0 { g } else { 0.0 };
            sum_w += g;
            sum_wz += g * link.constant;
        }
        weighted_y(sum_w, sum_wz, self.weighted_sum)
    }

    /// [`WeightedSugeno::y`] skipping unfired links, out of line so that the branch-free
    /// loop inlines into its caller without this one's registers.
    #[inline(never)]
    fn y_with_branches(&self, w: &[f64], x: &[f64]) -> f64 {
        let mut sum_w = 0.0;
        let mut sum_wz = 0.0;
        for link in &self.links {
            let g = w[link.rule as usize];
            if g > 0.0 {
                sum_w += g;
                sum_wz += g * self.value(link, x);
            }
        }
        weighted_y(sum_w, sum_wz, self.weighted_sum)
    }

    /// The consequent of the output's link `link_idx` (indexed from its first link) at the
    /// admitted inputs `x`.
    #[inline]
    pub(super) fn z(&self, link_idx: usize, x: &[f64]) -> f64 {
        self.value(&self.links[link_idx], x)
    }

    /// The output's `y` from its sums of strengths and of weighted consequents.
    #[inline]
    pub(super) fn finish(&self, sum_w: f64, sum_wz: f64) -> f64 {
        weighted_y(sum_w, sum_wz, self.weighted_sum)
    }

    /// `link`'s consequent at `x`: `Linear::eval`'s fold, in its order.
    #[inline]
    fn value(&self, link: &SugenoLink, x: &[f64]) -> f64 {
        let (start, end) = (link.coefficients.0 as usize, link.coefficients.1 as usize);
        self.coefficients[start..end]
            .iter()
            .zip(x)
            .fold(link.constant, |acc, (c, x)| acc + c * x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn constants(links: &[(u32, f64)], weighted_sum: bool) -> WeightedSugeno {
        WeightedSugeno {
            links: links
                .iter()
                .map(|&(rule, constant)| SugenoLink {
                    rule,
                    constant,
                    coefficients: (0, 0),
                })
                .collect(),
            coefficients: Vec::new(),
            weighted_sum,
            branch_free: true,
        }
    }

    #[test]
    fn unfired_rules_add_nothing() {
        let k = constants(&[(0, -5.0), (1, 15.0), (2, -25.0)], false);
        assert!(k.y(&[0.0, f64::NAN, 0.0], &[]).is_nan());
        assert_eq!(k.y(&[0.0, 0.5, f64::NAN], &[]), 15.0);
        assert_eq!(k.y(&[0.25, 0.0, 0.75], &[]).to_bits(), (-20.0f64).to_bits());
        // A zero sum of products stays +0 past unfired negative constants.
        let k = constants(&[(0, 0.0), (1, -5.0)], true);
        assert_eq!(k.y(&[0.5, 0.0], &[]).to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn linear_consequents_of_unfired_rules_are_not_evaluated() {
        // z = 1 + 2 x0 - x1 for rule 0, z = inf * x0 for rule 1 (NaN at x0 = 0).
        let k = WeightedSugeno {
            links: vec![
                SugenoLink {
                    rule: 0,
                    constant: 1.0,
                    coefficients: (0, 2),
                },
                SugenoLink {
                    rule: 1,
                    constant: 0.0,
                    coefficients: (2, 3),
                },
            ],
            coefficients: vec![2.0, -1.0, f64::INFINITY],
            weighted_sum: false,
            branch_free: false,
        };
        assert_eq!(k.y(&[0.5, 0.0], &[0.0, 3.0]), 1.0 + 2.0 * 0.0 - 3.0);
        assert!(k.y(&[0.5, 0.5], &[0.0, 3.0]).is_nan());
        assert!(k.y(&[0.0, 0.0], &[1.0, 1.0]).is_nan());
    }
}
