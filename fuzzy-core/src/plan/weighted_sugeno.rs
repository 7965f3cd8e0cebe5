//! Type-1 Takagi-Sugeno outputs with constant or linear consequents and no hedges: the
//! weighted average or sum over (rule, consequent) pairs, or over terms when grouped, with
//! the consequents' coefficients in one flat array.
//!
//! The general path (`infer.rs`'s `weighted`) skips the links whose rule did not fire
//! (strength 0, or NaN). This kernel instead evaluates every link's consequent and adds a
//! selected zero for an unfired one, to the sum of strengths and to the sum of products:
//! both sums start at +0, so they are never -0 (`x + y` is -0 only when both are), and
//! adding a zero of either sign leaves them as they are. So the sums are the general
//! path's bit for bit, without an unpredictable branch per link. With finite constants
//! the strength is selected (`0 * z` is a zero); otherwise the product is, since a linear
//! consequent can be infinite at an admitted input, where `0 * z` is NaN.

use super::infer::weighted_y;
use super::*;

/// The links of one output in link order, each with its consequent.
#[derive(Clone, Debug)]
pub(crate) struct WeightedSugeno {
    links: Vec<SugenoLink>,
    /// The linear consequents' coefficients, each link's at `SugenoLink::coefficients`.
    coefficients: Vec<f64>,
    weighted_sum: bool,
    /// True when every consequent is a finite constant: the kernel then skips the
    /// coefficients, and selects the strength rather than the product (`0 * z` is a zero).
    finite_constants: bool,
    /// Grouped outputs (fuzzylite's aggregation of Takagi-Sugeno terms): `links` then holds
    /// one entry per term, in term order, each weighed by its group's strength.
    grouping: Option<Grouping>,
    /// `n` when every consequent is linear with `n` coefficients (1 to
    /// [`MAX_UNROLLED`]): the coefficients are then rows of `n`, evaluated unrolled; 0
    /// otherwise.
    stride: usize,
}

/// The strength of each term of a grouped output: the S-norm `norm`, from its identity,
/// over the strengths of the term's links in link order (`infer.rs`'s `weighted`).
#[derive(Clone, Debug)]
struct Grouping {
    norm: SNorm,
    /// Indexed by term: the range of `rules` holding its links' rules.
    ranges: Vec<(u32, u32)>,
    rules: Vec<u32>,
}

/// Adds strength `g` and product `g * z` to the sums `(sum_w, sum_wz)`, or a selected +0
/// to each where the rule did not fire (strength 0, or NaN, which fails `>`; see the
/// module's comment).
#[inline(always)]
fn add_weighed(sums: &mut (f64, f64), g: f64, z: f64) {
    let fired = g > 0.0;
    let gz = g * z;
    sums.0 += if fired { g } else { 0.0 };
    sums.1 += if fired { gz } else { 0.0 };
}

/// The most coefficients per consequent that [`WeightedSugeno::y`] evaluates unrolled.
const MAX_UNROLLED: usize = 4;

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
    /// constants or linear functions, grouped or not; `None` for other outputs.
    pub(super) fn new(
        kind: SystemType,
        grouping: Option<SNorm>,
        weighted_sum: bool,
        n_inputs: usize,
        links: &[Link],
        consequents: &[Consequent],
    ) -> Option<WeightedSugeno> {
        if kind != SystemType::Type1 || links.iter().any(Link::is_hedged) {
            return None;
        }
        // Grouped outputs weigh each term once, ungrouped ones each link.
        let weighed: Vec<(u32, u32)> = match grouping {
            Some(_) => (0..consequents.len() as u32)
                .map(|term| (0, term))
                .collect(),
            None => links.iter().map(|link| (link.rule, link.term)).collect(),
        };
        let mut coefficients = Vec::new();
        let mut finite_constants = true;
        let mut kernel_links = Vec::with_capacity(weighed.len());
        for (rule, term) in weighed {
            let start = coefficients.len() as u32;
            let constant = match &consequents[term as usize] {
                Consequent::Constant(c) => {
                    finite_constants &= c.lower.is_finite();
                    c.lower
                }
                Consequent::Linear(linear) => {
                    finite_constants = false;
                    // `Linear::eval` zips the coefficients with the inputs.
                    let n = linear.coefficients.len().min(n_inputs);
                    coefficients.extend_from_slice(&linear.coefficients[..n]);
                    linear.constant
                }
                Consequent::IntervalLinear(_) | Consequent::Formula(_) => return None,
            };
            kernel_links.push(SugenoLink {
                rule,
                constant,
                coefficients: (start, coefficients.len() as u32),
            });
        }
        let n = kernel_links
            .first()
            .map_or(0, |link| link.coefficients.1 as usize);
        let rows = kernel_links
            .iter()
            .all(|link| (link.coefficients.1 - link.coefficients.0) as usize == n);
        let stride = if rows && (1..=MAX_UNROLLED).contains(&n) {
            n
        } else {
            0
        };
        let grouping = grouping.map(|norm| {
            let mut ranges = Vec::with_capacity(consequents.len());
            let mut rules = Vec::new();
            for term in 0..consequents.len() as u32 {
                let start = rules.len() as u32;
                rules.extend(links.iter().filter(|l| l.term == term).map(|l| l.rule));
                ranges.push((start, rules.len() as u32));
            }
            Grouping {
                norm,
                ranges,
                rules,
            }
        });
        Some(WeightedSugeno {
            links: kernel_links,
            coefficients,
            weighted_sum,
            finite_constants,
            grouping,
            stride,
        })
    }

    /// The output's `y` from the rules' strengths `w` at the admitted inputs `x` (NaN when
    /// no rule fired).
    #[inline(always)]
    pub(super) fn y(&self, w: &[f64], x: &[f64]) -> f64 {
        if let Some(grouping) = &self.grouping {
            return self.y_grouped(grouping, w, x);
        }
        let (sum_w, sum_wz) = if self.finite_constants {
            let mut sums = (0.0, 0.0);
            for link in &self.links {
                let g = w[link.rule as usize];
                // An unfired rule's strength as +0 (NaN fails `>`).
                let g = if g > 0.0 { g } else { 0.0 };
                sums.0 += g;
                sums.1 += g * link.constant;
            }
            sums
        } else {
            match self.stride {
                1 => self.linear_rows::<1>(w, x),
                2 => self.linear_rows::<2>(w, x),
                3 => self.linear_rows::<3>(w, x),
                4 => self.linear_rows::<4>(w, x),
                _ => {
                    let mut sums = (0.0, 0.0);
                    for link in &self.links {
                        add_weighed(&mut sums, w[link.rule as usize], self.value(link, x));
                    }
                    sums
                }
            }
        };
        weighted_y(sum_w, sum_wz, self.weighted_sum)
    }

    /// [`WeightedSugeno::y`] of a grouped output: each term weighed by the S-norm of its
    /// links' strengths.
    #[inline(never)]
    fn y_grouped(&self, grouping: &Grouping, w: &[f64], x: &[f64]) -> f64 {
        let mut sums = (0.0, 0.0);
        for (link, &(start, end)) in self.links.iter().zip(&grouping.ranges) {
            let rules = &grouping.rules[start as usize..end as usize];
            let g = rules.iter().fold(grouping.norm.identity(), |g, &rule| {
                grouping.norm.apply(g, w[rule as usize])
            });
            add_weighed(&mut sums, g, self.value(link, x));
        }
        weighted_y(sums.0, sums.1, self.weighted_sum)
    }

    /// True when the output groups its links by term (the kernel then weighs terms, not
    /// links).
    pub(super) fn is_grouped(&self) -> bool {
        self.grouping.is_some()
    }

    /// The sums of strengths and of products over linear consequents of `N` coefficients
    /// each, the coefficients in rows of `N`: `Linear::eval`'s fold, unrolled.
    #[inline(always)]
    fn linear_rows<const N: usize>(&self, w: &[f64], x: &[f64]) -> (f64, f64) {
        let Some(x) = x.first_chunk::<N>() else {
            unreachable!("a linear consequent has at most one coefficient per input")
        };
        let mut sums = (0.0, 0.0);
        for (link, row) in self.links.iter().zip(self.coefficients.chunks_exact(N)) {
            let z = (0..N).fold(link.constant, |acc, i| acc + row[i] * x[i]);
            add_weighed(&mut sums, w[link.rule as usize], z);
        }
        sums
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
            finite_constants: true,
            grouping: None,
            stride: 0,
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
        // An unfired infinite consequent adds nothing (not `0 * inf`, NaN).
        let mut k = constants(&[(0, f64::INFINITY), (1, 2.0)], false);
        k.finite_constants = false;
        assert_eq!(k.y(&[0.0, 0.5], &[]), 2.0);
        assert_eq!(k.y(&[f64::NAN, 0.5], &[]), 2.0);
    }

    #[test]
    fn linear_consequents_of_unfired_rules_add_nothing() {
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
            finite_constants: false,
            grouping: None,
            stride: 0,
        };
        assert_eq!(k.y(&[0.5, 0.0], &[0.0, 3.0]), 1.0 + 2.0 * 0.0 - 3.0);
        assert!(k.y(&[0.5, 0.5], &[0.0, 3.0]).is_nan());
        assert!(k.y(&[0.0, 0.0], &[1.0, 1.0]).is_nan());
    }

    /// Rows of 1 to 4 coefficients, unrolled, give the general fold's bits, fired or not,
    /// with infinite consequents.
    #[test]
    fn unrolled_rows_are_the_general_fold() {
        let w = [0.3, 0.0, f64::NAN, 1.0, 0.7];
        let x = [0.1, -7.5, 1e300, 3.0];
        for n in 1..=MAX_UNROLLED {
            let mut coefficients = Vec::new();
            let links: Vec<SugenoLink> = (0..w.len() as u32)
                .map(|rule| {
                    let start = coefficients.len() as u32;
                    coefficients.extend((0..n).map(|i| f64::from(rule) * 0.37 - i as f64 * 1.3));
                    SugenoLink {
                        rule,
                        constant: 0.25 - f64::from(rule),
                        coefficients: (start, coefficients.len() as u32),
                    }
                })
                .collect();
            let general = WeightedSugeno {
                links,
                coefficients,
                weighted_sum: false,
                finite_constants: false,
                grouping: None,
                stride: 0,
            };
            let unrolled = WeightedSugeno {
                stride: n,
                ..general.clone()
            };
            for x in [&x[..], &[0.0, 0.0, 0.0, 0.0], &[1e300, 1e300, -1e300, 2.0]] {
                let (a, b) = (general.y(&w, x), unrolled.y(&w, x));
                assert_eq!(a.to_bits(), b.to_bits(), "{n} coefficients at {x:?}");
            }
        }
    }
}
