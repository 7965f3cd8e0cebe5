#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

//! From a [`System`] to a [`Plan`]: slots, postfix programs, links, sampled sets,
//! centre-of-sets orders and the sparse tables.

use super::sparse::sparse_tables;
use super::*;
use crate::defuzz::{too_many_samples, MAX_SAMPLES};
use crate::error::{BuildError, Result};
use crate::exact::ExactAggregation;
use crate::rule::Antecedent;
use crate::system::{OutputMethod, OutputSet, System};
use alloc::format;

impl System {
    /// Compiles the system into an evaluation plan.
    ///
    /// # Errors
    /// Everything [`System::validate`] reports, and settings the plan does not support
    /// (Tsukamoto outputs in IT2 systems).
    pub fn compile(&self) -> Result<Plan> {
        self.validate()?;
        Compiler::default().compile(self)
    }
}

/// A Mamdani set sampled for one output: its term and hedges, its offset in
/// `set_lo`/`set_hi`, and the span of samples where it is not 0.
type SampledSet<'h> = (usize, &'h [Hedge], u32, (u32, u32));

#[derive(Default)]
struct Compiler {
    ops: Vec<Op>,
    links: Vec<Link>,
    link_hedges: Vec<Hedge>,
    set_lo: Vec<f64>,
    set_hi: Vec<f64>,
    grids: Vec<f64>,
    orders: Vec<u32>,
}

impl Compiler {
    fn compile(mut self, system: &System) -> Result<Plan> {
        let mut input_terms = Vec::new();
        let mut inputs = Vec::new();
        let mut slot_of = Vec::new();
        for input in system.inputs() {
            let start = input_terms.len() as u32;
            slot_of.push(start);
            input_terms.extend(input.terms().iter().map(|t| t.mf.clone()));
            let (min, max) = input.range();
            inputs.push(InputPlan {
                min,
                max,
                out_of_range: input.out_of_range(),
                slots: start..input_terms.len() as u32,
            });
        }

        let mut rules = Vec::new();
        let mut blocks = Vec::new();
        let mut rule_slots = Vec::new();
        let mut max_stack = 1;
        for block in system.blocks() {
            let first = rules.len() as u32;
            for rule in &block.rules {
                let start = self.ops.len() as u32;
                let depth = self.emit(&rule.antecedent, &slot_of);
                max_stack = max_stack.max(depth);
                let program = &self.ops[start as usize..];
                let and_only = program.iter().all(|op| matches!(op, Op::Load(_) | Op::And));
                // Left fold: Load, then pairs (Load, And).
                let chain = and_only
                    && matches!(program.first(), Some(Op::Load(_)))
                    && program[1..]
                        .chunks(2)
                        .all(|pair| matches!(pair, [Op::Load(_), Op::And]));
                let slots_start = rule_slots.len() as u32;
                if and_only {
                    rule_slots.extend(program.iter().filter_map(|op| match op {
                        Op::Load(slot) => Some(*slot),
                        _ => None,
                    }));
                }
                let short = match *program {
                    [Op::Load(a)] => ShortForm::Load(a),
                    [Op::Load(a), Op::Load(b), Op::And] => ShortForm::And(a, b),
                    [Op::Load(a), Op::Load(b), Op::Or] => ShortForm::Or(a, b),
                    _ => ShortForm::Program,
                };
                rules.push(RulePlan {
                    ops: start..self.ops.len() as u32,
                    weight: rule.weight,
                    block: blocks.len() as u32,
                    and_only,
                    chain,
                    slots: slots_start..rule_slots.len() as u32,
                    short,
                });
            }
            blocks.push(BlockPlan {
                and: block.and,
                or: block.or,
                activation: block.activation,
                keep: super::fire::Keep::of(block.activation),
                rules: first..rules.len() as u32,
            });
        }

        let mut outputs = Vec::new();
        let mut max_points = 1;
        let mut max_terms = 1;
        let mut max_exact_pieces = 0;
        let mut max_exact_vertices = 0;
        let mut max_formula_stack = 0;
        let mut formulas_read_outputs = false;
        for (output_idx, output) in system.outputs().iter().enumerate() {
            let first_link = self.links.len() as u32;
            let method = output.method()?;
            let mut rule_idx = 0u32;
            // (term, hedges, implication) of each distinct conclusion, with its first link.
            let mut conclusions: Vec<(usize, &[Hedge], TNorm, u32)> = Vec::new();
            // (term, hedges) of each Mamdani set sampled, with its offset and span: a set is
            // sampled once however many rules conclude it, so that memory grows with the
            // distinct conclusions, not with the rules.
            let mut sampled: Vec<SampledSet<'_>> = Vec::new();
            if method == OutputMethod::Mamdani {
                // The distinct sets are counted before any is sampled: too many is an
                // error, not an allocation that aborts.
                let mut keys: Vec<(usize, &[Hedge])> = Vec::new();
                let consequents = system.blocks().iter().flat_map(|b| &b.rules);
                for c in consequents.flat_map(|r| &r.consequents) {
                    let key = (c.term.0, &c.hedges[..]);
                    if c.output.0 == output_idx && !keys.contains(&key) {
                        keys.push(key);
                    }
                }
                let resolution = output.integration.resolution();
                let needed = keys.len().saturating_mul(resolution);
                if needed > MAX_SAMPLES - self.set_hi.len().min(MAX_SAMPLES) {
                    return Err(too_many_samples(
                        output.name(),
                        resolution,
                        keys.len(),
                        self.set_hi.len(),
                    ));
                }
            }
            for block in system.blocks() {
                for rule in &block.rules {
                    for consequent in rule.consequents.iter().filter(|c| c.output.0 == output_idx) {
                        let (set, span) = if method == OutputMethod::Mamdani {
                            let key = (consequent.term.0, &consequent.hedges[..]);
                            match sampled.iter().find(|s| (s.0, s.1) == key) {
                                Some(&(_, _, set, span)) => (set, span),
                                None => {
                                    let (set, span) =
                                        self.sample_set(output, key.0, &consequent.hedges);
                                    sampled.push((key.0, key.1, set, span));
                                    (set, span)
                                }
                            }
                        } else {
                            (0, (0, 0))
                        };
                        // Mamdani hedges are in the sampled set; the others hedge the
                        // strength.
                        let hedges_start = self.link_hedges.len() as u32;
                        if method != OutputMethod::Mamdani {
                            self.link_hedges.extend_from_slice(&consequent.hedges);
                        }
                        let link_idx = self.links.len() as u32;
                        let key = (consequent.term.0, &consequent.hedges[..], block.implication);
                        let same_set = match conclusions.iter().find(|c| (c.0, c.1, c.2) == key) {
                            Some(c) if method == OutputMethod::Mamdani => c.3,
                            Some(_) => link_idx,
                            None => {
                                conclusions.push((key.0, key.1, key.2, link_idx));
                                link_idx
                            }
                        };
                        self.links.push(Link {
                            rule: rule_idx,
                            term: consequent.term.0 as u32,
                            implication: block.implication,
                            set,
                            span,
                            hedges: (hedges_start, self.link_hedges.len() as u32),
                            same_set,
                        });
                    }
                    rule_idx += 1;
                }
            }
            let links = first_link..self.links.len() as u32;
            let n_links = links.len();
            max_terms = max_terms.max(output.terms().len());
            let (min, max) = output.range();
            let weighted_sum = output.defuzzifier == Defuzzifier::WeightedSum;
            let exact = if method == OutputMethod::Mamdani && system.kind() == SystemType::Type1 {
                exact_output(
                    system,
                    output,
                    &self.links[links.start as usize..links.end as usize],
                )
            } else {
                None
            };
            let kind = match method {
                OutputMethod::Mamdani if exact.is_some() => {
                    let exact = exact.expect("checked by the guard");
                    max_exact_pieces = max_exact_pieces.max(if exact.group_by_term {
                        output.terms().len()
                    } else {
                        n_links
                    });
                    max_exact_vertices = max_exact_vertices.max(exact.max_vertices());
                    OutputKind::MamdaniExact(exact)
                }
                OutputMethod::Mamdani => {
                    let start = self.grids.len() as u32;
                    let integration = output.integration;
                    self.grids.extend(
                        (0..integration.resolution()).map(|i| integration.sample(min, max, i)),
                    );
                    max_points = max_points.max(integration.resolution());
                    let n = integration.resolution();
                    let unit_sets = self.links[links.start as usize..links.end as usize]
                        .iter()
                        .all(|link| {
                            let set = link.set as usize..link.set as usize + n;
                            self.set_lo[set.clone()]
                                .iter()
                                .chain(&self.set_hi[set])
                                .all(|g| g.is_finite() && *g >= 0.0)
                        });
                    let aggregation = output.aggregation.unwrap_or(SNorm::Maximum);
                    let max_centroid = super::max_centroid::MaxCentroid::new(
                        system.kind(),
                        output.defuzzifier,
                        integration.points(),
                        aggregation,
                        unit_sets,
                        links.start,
                        &self.links[links.start as usize..links.end as usize],
                        &self.set_hi,
                        &self.grids[start as usize..],
                    );
                    OutputKind::Mamdani {
                        defuzzifier: output.defuzzifier,
                        points: integration.points(),
                        aggregation,
                        grid: start..self.grids.len() as u32,
                        reducer: output.reducer,
                        unit_sets,
                        max_centroid,
                    }
                }
                OutputMethod::Sugeno => {
                    let consequents: Vec<Consequent> = output
                        .terms()
                        .iter()
                        .map(|t| match &t.set {
                            OutputSet::Constant(c) => Consequent::Constant(*c),
                            OutputSet::Linear(l) => Consequent::Linear(l.clone()),
                            OutputSet::IntervalLinear(l) => Consequent::IntervalLinear(l.clone()),
                            OutputSet::Formula(f) => {
                                max_formula_stack = max_formula_stack.max(f.max_stack());
                                formulas_read_outputs |= f.reads_outputs();
                                Consequent::Formula(f.clone())
                            }
                            OutputSet::Set(_) => {
                                unreachable!("method() classified the output as Sugeno")
                            }
                        })
                        .collect();
                    let n_points = if output.aggregation.is_some() {
                        output.terms().len()
                    } else {
                        n_links
                    };
                    max_points = max_points.max(n_points);
                    let all_constant = consequents
                        .iter()
                        .all(|c| matches!(c, Consequent::Constant(_)));
                    let orders = if all_constant && system.kind() == SystemType::Interval2 {
                        Some(self.cos_orders(
                            &consequents,
                            output.aggregation.is_some(),
                            links.clone(),
                        ))
                    } else {
                        None
                    };
                    let cos = match &orders {
                        Some((left, right)) if output.aggregation.is_none() => {
                            let resolve =
                                |order: &Range<u32>, upper: bool| -> (Vec<u32>, Vec<f64>) {
                                    self.orders[order.start as usize..order.end as usize]
                                        .iter()
                                        .map(|&point| {
                                            let link =
                                                self.links[links.start as usize + point as usize];
                                            let c = consequents[link.term as usize]
                                                .constant()
                                                .expect("orders are built for constants only");
                                            (link.rule, if upper { c.upper } else { c.lower })
                                        })
                                        .unzip()
                                };
                            let (left_rule, left_c) = resolve(left, false);
                            let (right_rule, right_c) = resolve(right, true);
                            let (rule, mid) = self.links[links.start as usize..links.end as usize]
                                .iter()
                                .map(|link| {
                                    let c = consequents[link.term as usize]
                                        .constant()
                                        .expect("orders are built for constants only");
                                    // As `unsorted_sums` in reduce/point.rs computes it.
                                    (link.rule, 0.5 * (c.lower + c.upper))
                                })
                                .unzip();
                            let same_orders = left_rule == right_rule && left_c == right_c;
                            Some(CosPoints {
                                left_rule,
                                left_c,
                                right_rule,
                                right_c,
                                rule,
                                mid,
                                same_orders,
                            })
                        }
                        _ => None,
                    };
                    let weighted = super::weighted_sugeno::WeightedSugeno::new(
                        system.kind(),
                        output.aggregation,
                        weighted_sum,
                        system.inputs().len(),
                        &self.links[links.start as usize..links.end as usize],
                        &consequents,
                    );
                    OutputKind::Sugeno {
                        weighted_sum,
                        grouping: output.aggregation,
                        consequents,
                        reducer: output.reducer,
                        orders,
                        cos,
                        weighted,
                    }
                }
                OutputMethod::Tsukamoto => {
                    if system.kind() == SystemType::Interval2 {
                        return Err(BuildError::Incompatible {
                            detail: format!("output '{}': Tsukamoto inference is implemented for type-1 systems only", output.name()),
                        });
                    }
                    let sets = output
                        .terms()
                        .iter()
                        .map(|t| match &t.set {
                            OutputSet::Set(mf) => mf.upper().clone(),
                            _ => unreachable!("method() classified the output as Tsukamoto"),
                        })
                        .collect();
                    OutputKind::Tsukamoto {
                        weighted_sum,
                        grouping: output.aggregation,
                        sets,
                    }
                }
            };
            outputs.push(OutputPlan {
                min,
                max,
                no_fire: output.no_fire,
                lock_range: output.lock_range,
                links,
                kind,
            });
        }

        let sparse = sparse_tables(
            &inputs,
            &input_terms,
            &rules,
            &rule_slots,
            &self.links,
            &outputs,
        );
        let slot_grades = super::grade::slot_grades(system.kind(), &inputs, &input_terms);
        let mut plan = Plan {
            rule_slots,
            sparse,
            table: None,
            route: Route::Dense,
            kind: system.kind(),
            nan_input: system.nan_input,
            inputs,
            slot_grades,
            input_terms,
            ops: self.ops,
            rules,
            blocks,
            max_stack,
            outputs,
            links: self.links,
            link_hedges: self.link_hedges,
            max_formula_stack,
            formulas_read_outputs,
            set_lo: self.set_lo,
            set_hi: self.set_hi,
            grids: self.grids,
            orders: self.orders,
            max_points,
            max_terms,
            max_exact_pieces,
            max_exact_vertices,
        };
        plan.table = super::table::Table::detect(&plan);
        // Rule tables always keep their tables (their kernels are fired through them).
        if plan.table.is_none()
            && plan
                .sparse
                .as_ref()
                .is_some_and(|sparse| !sparse.pays(&plan.inputs, &plan.input_terms))
        {
            plan.sparse = None;
        }
        plan.route = plan.choose_route();
        Ok(plan)
    }

    /// Emits the postfix program of `antecedent`; returns the stack depth it needs.
    fn emit(&mut self, antecedent: &Antecedent, slot_of: &[u32]) -> usize {
        match antecedent {
            Antecedent::Is {
                input,
                term,
                hedges,
            } => {
                self.ops.push(Op::Load(slot_of[input.0] + term.0 as u32));
                // Written `very not A`: apply `not` first, then `very`.
                self.ops.extend(hedges.iter().rev().map(|&h| Op::Hedge(h)));
                1
            }
            Antecedent::Not(inner) => {
                let depth = self.emit(inner, slot_of);
                self.ops.push(Op::Not);
                depth
            }
            Antecedent::And(a, b) | Antecedent::Or(a, b) => {
                let depth_a = self.emit(a, slot_of);
                let depth_b = self.emit(b, slot_of);
                self.ops.push(if matches!(antecedent, Antecedent::And(..)) {
                    Op::And
                } else {
                    Op::Or
                });
                depth_a.max(depth_b + 1)
            }
        }
    }

    /// Samples output term `term` (with hedges) on the output's grid; returns its offset.
    /// Samples a Mamdani term's implied set (with its hedges) onto the output's grid:
    /// its offset in `set_lo`/`set_hi`, and the span of samples where it is not 0.
    fn sample_set(
        &mut self,
        output: &crate::system::Output,
        term: usize,
        hedges: &[Hedge],
    ) -> (u32, (u32, u32)) {
        let OutputSet::Set(mf) = &output.terms()[term].set else {
            unreachable!("Mamdani outputs have fuzzy-set terms")
        };
        let (min, max) = output.range();
        let integration = output.integration;
        let offset = self.set_hi.len() as u32;
        for i in 0..integration.resolution() {
            let grade = mf.eval(integration.sample(min, max, i));
            let grade = hedges.iter().rev().fold(grade, |g, &h| apply_hedge(h, g));
            self.set_lo.push(grade.lower);
            self.set_hi.push(grade.upper);
        }
        let (lo, hi) = (
            &self.set_lo[offset as usize..],
            &self.set_hi[offset as usize..],
        );
        let nonzero = |k: &usize| lo[*k] != 0.0 || hi[*k] != 0.0;
        let n = hi.len();
        let span = match ((0..n).find(nonzero), (0..n).rev().find(nonzero)) {
            (Some(first), Some(last)) => (first as u32, last as u32 + 1),
            _ => (0, 0),
        };
        (offset, span)
    }

    /// Sort orders of centre-of-sets points by left and by right consequent end.
    fn cos_orders(
        &mut self,
        consequents: &[Consequent],
        grouped: bool,
        links: Range<u32>,
    ) -> (Range<u32>, Range<u32>) {
        let point_c: Vec<Interval> = if grouped {
            consequents.iter().map(constant_of).collect()
        } else {
            self.links[links.start as usize..links.end as usize]
                .iter()
                .map(|link| constant_of(&consequents[link.term as usize]))
                .collect()
        };
        let mut left: Vec<u32> = (0..point_c.len() as u32).collect();
        let mut right = left.clone();
        left.sort_by(|&a, &b| {
            point_c[a as usize]
                .lower
                .total_cmp(&point_c[b as usize].lower)
        });
        right.sort_by(|&a, &b| {
            point_c[a as usize]
                .upper
                .total_cmp(&point_c[b as usize].upper)
        });
        let start = self.orders.len() as u32;
        self.orders.extend(left);
        let mid = self.orders.len() as u32;
        self.orders.extend(right);
        (start..mid, mid..self.orders.len() as u32)
    }
}

fn constant_of(consequent: &Consequent) -> Interval {
    consequent
        .constant()
        .expect("centre-of-sets orders are built for constant consequents only")
}

/// A hedge on an interval grade: decreasing hedges swap the ends.
#[inline]
pub(crate) fn apply_hedge(hedge: Hedge, grade: Interval) -> Interval {
    if hedge.is_decreasing() {
        Interval::new(hedge.apply(grade.upper), hedge.apply(grade.lower))
    } else {
        Interval::new(hedge.apply(grade.lower), hedge.apply(grade.upper))
    }
}

/// The exact form of a type-1 Mamdani output, when its integration asks for it and every
/// piece is piecewise linear under min or product implication and max or sum aggregation.
fn exact_output(
    system: &System,
    output: &crate::system::Output,
    links: &[Link],
) -> Option<ExactOutput> {
    if !matches!(output.integration, crate::defuzz::Integration::Exact { .. }) {
        return None;
    }
    if !matches!(
        output.defuzzifier,
        Defuzzifier::Centroid | Defuzzifier::Bisector
    ) {
        return None;
    }
    let aggregation = match output.aggregation? {
        SNorm::Maximum => ExactAggregation::Max,
        SNorm::UnboundedSum => ExactAggregation::Sum,
        _ => return None,
    };
    if links
        .iter()
        .any(|l| !matches!(l.implication, TNorm::Minimum | TNorm::Product))
    {
        return None;
    }
    let hedged = system
        .blocks()
        .iter()
        .flat_map(|b| &b.rules)
        .flat_map(|r| &r.consequents)
        .any(|c| output.name() == system.outputs()[c.output.0].name() && !c.hedges.is_empty());
    if hedged {
        return None;
    }
    let (mut terms, mut vx, mut vy) = (Vec::new(), Vec::new(), Vec::new());
    for term in output.terms() {
        let OutputSet::Set(mf) = &term.set else {
            return None;
        };
        let vertices = mf.upper().vertices()?;
        if vertices.is_empty() {
            return None;
        }
        let start = vx.len() as u32;
        for (x, y) in vertices {
            vx.push(x);
            vy.push(y);
        }
        terms.push(start..vx.len() as u32);
    }
    let group_by_term = aggregation == ExactAggregation::Max
        && links
            .windows(2)
            .all(|pair| pair[0].implication == pair[1].implication);
    Some(ExactOutput {
        defuzzifier: output.defuzzifier,
        aggregation,
        group_by_term,
        terms,
        vx,
        vy,
    })
}
