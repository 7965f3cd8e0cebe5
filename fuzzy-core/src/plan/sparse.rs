#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

//! Sparse activation: the terms that can be non-zero at x, and the rules made of them.

use super::infer::weighted_y;
use super::*;
use alloc::vec;

/// Sparse activation tables (see [`Plan::set_sparse`]).
#[derive(Clone, Debug)]
pub(crate) struct Sparse {
    /// Indexed by input: how to find the terms that can be non-zero, or `None` (every term
    /// is evaluated).
    pub(crate) inputs: Vec<Option<SparseInput>>,
    /// Conjunctive rules keyed by the terms of sparse inputs they load.
    pub(crate) grids: Vec<RuleGrid>,
    /// Rules evaluated at every point (not in a grid), ascending.
    pub(crate) dense_rules: Vec<u32>,
    /// Indexed by output: `n_rules + 1` offsets into the output's links, so that rule `r`
    /// concludes links `by_rule[r]..by_rule[r + 1]` (links are in rule order).
    pub(crate) by_rule: Vec<Vec<u32>>,
}

/// The supports of one input's terms, sorted to find the terms active at x.
#[derive(Clone, Debug)]
pub(crate) struct SparseInput {
    /// Term indices sorted by support start.
    pub(crate) terms: Vec<u32>,
    /// Support starts in the order of `terms` (ascending).
    pub(crate) lo: Vec<f64>,
    /// Support ends in the order of `terms`.
    pub(crate) hi: Vec<f64>,
    /// True when `hi` is ascending too, so the active terms are one contiguous run.
    pub(crate) contiguous: bool,
}

/// Conjunctive rules of one block loading one term each of the same sparse inputs, in a
/// dense table indexed by those terms (a 5 x 5 rule table is one grid).
#[derive(Clone, Debug)]
pub(crate) struct RuleGrid {
    /// The sparse inputs, ascending.
    pub(crate) inputs: Vec<u32>,
    /// Cell index stride of each input in `inputs`.
    pub(crate) strides: Vec<u32>,
    /// `n_cells + 1` offsets into `rules`.
    pub(crate) cells: Vec<u32>,
    /// Rules of each cell, ascending.
    pub(crate) rules: Vec<u32>,
}

impl Plan {
    /// Memberships of a sparse input: the terms whose support holds `x` are evaluated and
    /// listed in `active_terms`; the others are 0, which is what they evaluate to.
    pub(super) fn sparse_memberships(
        &self,
        input_idx: usize,
        table: &SparseInput,
        x: f64,
        scratch: &mut Scratch,
    ) {
        let slots = &self.inputs[input_idx].slots;
        let base = slots.start as usize;
        let n_terms = slots.len();
        scratch.mu_lo[base..base + n_terms].fill(0.0);
        scratch.mu_hi[base..base + n_terms].fill(0.0);
        let (first, last) = if table.contiguous {
            // Both ends ascending: the supports holding x are one run, between the last
            // support ending before x and the first starting after it.
            (
                table.hi.partition_point(|&hi| hi < x),
                table.lo.partition_point(|&lo| lo <= x),
            )
        } else {
            (0, n_terms)
        };
        let mut count = 0;
        for k in first..last.max(first) {
            if table.lo[k] <= x && x <= table.hi[k] {
                let term = table.terms[k];
                let slot = base + term as usize;
                let grade = self.grade(slot, x);
                scratch.mu_lo[slot] = grade.lower;
                scratch.mu_hi[slot] = grade.upper;
                scratch.active_terms[base + count] = term;
                count += 1;
            }
        }
        scratch.active_count[input_idx] = count as u32;
    }

    /// Fires the rules that can be non-zero: every rule outside the grids, and the rules
    /// of the grid cells made of active terms. The others keep strength 0.
    pub(super) fn fire_sparse(&self, tables: &Sparse, scratch: &mut Scratch) {
        if scratch.w_dirty {
            scratch.w_lo.fill(0.0);
            scratch.w_hi.fill(0.0);
            scratch.w_dirty = false;
        } else {
            for &rule_idx in &scratch.active_rules[..scratch.n_active] {
                scratch.w_lo[rule_idx as usize] = 0.0;
                scratch.w_hi[rule_idx as usize] = 0.0;
            }
        }
        let mut n_active = 0;
        for &rule_idx in &tables.dense_rules {
            scratch.active_rules[n_active] = rule_idx;
            n_active += 1;
        }
        for grid in &tables.grids {
            let n = grid.inputs.len();
            if grid
                .inputs
                .iter()
                .any(|&input| scratch.active_count[input as usize] == 0)
            {
                continue;
            }
            scratch.odometer[..n].fill(0);
            'cells: loop {
                let mut cell = 0;
                for (j, &input) in grid.inputs.iter().enumerate() {
                    let base = self.inputs[input as usize].slots.start as usize;
                    cell +=
                        grid.strides[j] * scratch.active_terms[base + scratch.odometer[j] as usize];
                }
                for &rule_idx in &grid.rules
                    [grid.cells[cell as usize] as usize..grid.cells[cell as usize + 1] as usize]
                {
                    scratch.active_rules[n_active] = rule_idx;
                    n_active += 1;
                }
                // Next combination of active terms.
                for j in 0..n {
                    scratch.odometer[j] += 1;
                    if scratch.odometer[j] < scratch.active_count[grid.inputs[j] as usize] {
                        continue 'cells;
                    }
                    scratch.odometer[j] = 0;
                }
                break;
            }
        }
        // Ascending rule order keeps every sum over rules in the dense path's order.
        scratch.active_rules[..n_active].sort_unstable();
        scratch.n_active = n_active;
        for k in 0..n_active {
            let rule_idx = scratch.active_rules[k] as usize;
            let rule = &self.rules[rule_idx];
            let block = &self.blocks[rule.block as usize];
            let grade = self.rule_grade(rule, block, scratch);
            scratch.w_lo[rule_idx] = rule.weight * ordered_lower(grade);
            scratch.w_hi[rule_idx] = rule.weight * grade.upper;
        }
        for block in &self.blocks {
            if !matches!(block.activation, Activation::General) {
                activate(
                    block.activation,
                    block.rules.start as usize..block.rules.end as usize,
                    scratch,
                );
            }
        }
    }

    /// [`Plan::infer`] after [`Plan::fire_sparse`]: type-1 weighted averages visit the
    /// fired rules only (in rule order, so the sums are the dense path's); other outputs
    /// read every strength, the unfired ones being 0. Writes `scratch.reduced[output_idx]`
    /// and returns its `y`.
    pub(super) fn infer_sparse(
        &self,
        output_idx: usize,
        output: &OutputPlan,
        tables: &Sparse,
        scratch: &mut Scratch,
    ) -> f64 {
        match &output.kind {
            // The flat consequents of the weighted-average kernel, in link order (recording
            // evaluations take the general loop below, which tests compare with it).
            OutputKind::Sugeno {
                weighted: Some(kernel),
                ..
            } if !scratch.recording && !kernel.is_grouped() => {
                let by_rule = &tables.by_rule[output_idx];
                let mut sum_w = 0.0;
                let mut sum_wz = 0.0;
                for &rule_idx in &scratch.active_rules[..scratch.n_active] {
                    let w = scratch.w_hi[rule_idx as usize];
                    if w > 0.0 {
                        let links = by_rule[rule_idx as usize]..by_rule[rule_idx as usize + 1];
                        for link_idx in links {
                            sum_w += w;
                            sum_wz += w * kernel.z(link_idx as usize, &scratch.x);
                        }
                    }
                }
                scratch.set_point(output_idx, kernel.finish(sum_w, sum_wz))
            }
            OutputKind::Sugeno {
                weighted_sum,
                grouping: None,
                consequents,
                ..
            } if self.kind == SystemType::Type1 => {
                let by_rule = &tables.by_rule[output_idx];
                let links = &self.links[output.links.start as usize..output.links.end as usize];
                let mut sum_w = 0.0;
                let mut sum_wz = 0.0;
                for &rule_idx in &scratch.active_rules[..scratch.n_active] {
                    let w = scratch.w_hi[rule_idx as usize];
                    if w > 0.0 {
                        for link in &links[by_rule[rule_idx as usize] as usize
                            ..by_rule[rule_idx as usize + 1] as usize]
                        {
                            let g = if link.is_hedged() {
                                self.hedged(link, w)
                            } else {
                                w
                            };
                            sum_w += g;
                            sum_wz += g * consequents[link.term as usize]
                                .value(&scratch.x, &scratch.previous, g, &mut scratch.formula_stack)
                                .lower;
                        }
                    }
                }
                scratch.set_point(output_idx, weighted_y(sum_w, sum_wz, *weighted_sum))
            }
            _ => self.infer(output_idx, output, scratch),
        }
    }
}

/// Expected number of grid rules sparse activation skips at a point before it is used:
/// below it, the bookkeeping (clearing, searching the supports, walking the grids, sorting
/// the fired rules) costs more than firing every rule, as in fuzzylite's hybrid tipper
/// (four rules in four one-rule grids per block).
const MIN_SKIPPED_RULES: f64 = 8.0;

impl Sparse {
    /// True when sparse activation is expected to skip at least [`MIN_SKIPPED_RULES`] rules
    /// at a point drawn uniformly from the input ranges. A grid's rule fires only where
    /// each of its inputs has its term active; that is estimated as the fraction of the
    /// input's terms active at an average point (the total support length within the range
    /// over the range and the number of terms), as if the inputs' terms were independent.
    pub(super) fn pays(&self, inputs: &[InputPlan], input_terms: &[IntervalMf]) -> bool {
        let active_fraction = |input_idx: u32| -> f64 {
            let input = &inputs[input_idx as usize];
            let terms = &input_terms[input.slots.start as usize..input.slots.end as usize];
            let width = input.max - input.min;
            if !(width > 0.0) || !width.is_finite() || terms.is_empty() {
                return 1.0;
            }
            let covered: f64 = terms
                .iter()
                .map(|mf| {
                    let (lo, hi) = mf.support();
                    (hi.min(input.max) - lo.max(input.min)).max(0.0)
                })
                .sum();
            let fraction = covered / width / terms.len() as f64;
            if fraction.is_nan() {
                1.0
            } else {
                fraction.min(1.0)
            }
        };
        let skipped: f64 = self
            .grids
            .iter()
            .map(|grid| {
                let fired: f64 = grid.inputs.iter().map(|&i| active_fraction(i)).product();
                grid.rules.len() as f64 * (1.0 - fired)
            })
            .sum();
        skipped >= MIN_SKIPPED_RULES
    }
}

/// The sparse activation tables of a plan, or `None` when no input has a term of bounded
/// support or no conjunctive rule uses one.
pub(super) fn sparse_tables(
    inputs: &[InputPlan],
    input_terms: &[IntervalMf],
    rules: &[RulePlan],
    rule_slots: &[u32],
    links: &[Link],
    outputs: &[OutputPlan],
) -> Option<Sparse> {
    /// Largest grid (cells) built; bigger rule tables are fired densely.
    const MAX_CELLS: usize = 1 << 16;
    let tables: Vec<Option<SparseInput>> = inputs
        .iter()
        .map(|input| {
            let mfs = &input_terms[input.slots.start as usize..input.slots.end as usize];
            let supports: Vec<(f64, f64)> = mfs.iter().map(IntervalMf::support).collect();
            let bounded = supports
                .iter()
                .any(|&(lo, hi)| lo > f64::NEG_INFINITY || hi < f64::INFINITY);
            if mfs.len() < 2 || !bounded {
                return None;
            }
            let mut terms: Vec<u32> = (0..mfs.len() as u32).collect();
            terms.sort_by(|&a, &b| supports[a as usize].0.total_cmp(&supports[b as usize].0));
            let lo: Vec<f64> = terms.iter().map(|&t| supports[t as usize].0).collect();
            let hi: Vec<f64> = terms.iter().map(|&t| supports[t as usize].1).collect();
            let contiguous = hi.windows(2).all(|w| w[0] <= w[1]);
            Some(SparseInput {
                terms,
                lo,
                hi,
                contiguous,
            })
        })
        .collect();
    if tables.iter().all(Option::is_none) {
        return None;
    }
    let input_of_slot = |slot: u32| {
        inputs
            .iter()
            .position(|i| i.slots.contains(&slot))
            .expect("every slot belongs to an input")
    };
    // (block, inputs) -> (grid, per-rule cells)
    let mut keys: Vec<(u32, Vec<u32>)> = Vec::new();
    let mut members: Vec<Vec<(u32, u32)>> = Vec::new();
    let mut dense_rules = Vec::new();
    for (rule_idx, rule) in rules.iter().enumerate() {
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        if rule.and_only {
            for &slot in &rule_slots[rule.slots.start as usize..rule.slots.end as usize] {
                let input = input_of_slot(slot);
                if tables[input].is_some() {
                    pairs.push((input as u32, slot - inputs[input].slots.start));
                }
            }
        }
        pairs.sort_unstable();
        let repeated = pairs.windows(2).any(|w| w[0].0 == w[1].0);
        let n_cells: usize = pairs
            .iter()
            .map(|&(input, _)| inputs[input as usize].slots.len())
            .product();
        if pairs.is_empty() || repeated || n_cells > MAX_CELLS {
            dense_rules.push(rule_idx as u32);
            continue;
        }
        let key = (
            rule.block,
            pairs.iter().map(|&(input, _)| input).collect::<Vec<u32>>(),
        );
        let grid_idx = match keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                keys.push(key);
                members.push(Vec::new());
                keys.len() - 1
            }
        };
        // Cell: terms in mixed radix, the first input varying fastest.
        let mut cell = 0u32;
        let mut stride = 1u32;
        for &(input, term) in &pairs {
            cell += stride * term;
            stride *= inputs[input as usize].slots.len() as u32;
        }
        members[grid_idx].push((cell, rule_idx as u32));
    }
    if keys.is_empty() {
        return None;
    }
    let grids = keys
        .into_iter()
        .zip(members)
        .map(|((_, grid_inputs), cells_of_rules)| {
            let mut strides = Vec::new();
            let mut stride = 1u32;
            for &input in &grid_inputs {
                strides.push(stride);
                stride *= inputs[input as usize].slots.len() as u32;
            }
            let n_cells = stride as usize;
            let mut cells = vec![0u32; n_cells + 1];
            for &(cell, _) in &cells_of_rules {
                cells[cell as usize + 1] += 1;
            }
            for i in 0..n_cells {
                cells[i + 1] += cells[i];
            }
            let mut fill = cells.clone();
            let mut grid_rules = vec![0u32; cells_of_rules.len()];
            for &(cell, rule_idx) in &cells_of_rules {
                grid_rules[fill[cell as usize] as usize] = rule_idx;
                fill[cell as usize] += 1;
            }
            RuleGrid {
                inputs: grid_inputs,
                strides,
                cells,
                rules: grid_rules,
            }
        })
        .collect();
    let by_rule = outputs
        .iter()
        .map(|output| {
            let links = &links[output.links.start as usize..output.links.end as usize];
            debug_assert!(
                links.windows(2).all(|w| w[0].rule <= w[1].rule),
                "links are in rule order"
            );
            (0..=rules.len() as u32)
                .map(|rule_idx| links.partition_point(|l| l.rule < rule_idx) as u32)
                .collect()
        })
        .collect();
    Some(Sparse {
        inputs: tables,
        grids,
        dense_rules,
        by_rule,
    })
}
