//! [`Route::Flat`]: type-1 systems whose rules fold one norm over their terms, in blocks
//! activated by `General` or a threshold, evaluated in one pass per stage over flat
//! arrays: admit the inputs, grade every slot's upper function, fire every rule, infer
//! every output (weighted averages of constant or linear consequents inline).
//!
//! The dense route does the same arithmetic in the same order; this one leaves out what
//! such systems never need (lower grades, the antecedent programs and their stack,
//! activations that rank a block, the choice among routes), so that a small system costs
//! little more than its arithmetic.

use super::*;

/// The rules of a [`Route::Flat`] plan, in rule order.
#[derive(Clone, Debug)]
pub(crate) struct FlatRules {
    rules: Vec<FlatRule>,
    /// The slots each rule folds after its second, concatenated. Slots from the plan's
    /// slot count on are the derived grades, in order.
    rest: Vec<u32>,
    /// The grades of hedged and negated terms, computed once per point after the slots'.
    derived: Vec<Derived>,
    /// The hedges and `not`s of the derived grades, each one's in program order,
    /// concatenated.
    modifiers: Vec<Op>,
    /// True when every block keeps every strength (no threshold).
    keep_all: bool,
}

/// One rule: `keep(weight * fold(norm, mu[terms[0]], mu[terms[1]], mu[rest...]))`, the
/// left fold of its program `Load s0, (Load s, norm)*`; `terms[1]` is [`NO_TERM`] for a
/// rule of one term.
#[derive(Clone, Copy, Debug)]
struct FlatRule {
    terms: [u32; 2],
    rest: (u32, u32),
    norm: Norm,
    weight: f64,
    keep: fire::Keep,
}

/// The second term of a rule of one term.
const NO_TERM: u32 = u32::MAX;

/// A derived grade: the grade of `slot` with `modifiers[start..end]` applied in order.
#[derive(Clone, Copy, Debug)]
struct Derived {
    slot: u32,
    modifiers: (u32, u32),
}

/// The norm a rule folds.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Norm {
    And(TNorm),
    Or(SNorm),
}

impl Norm {
    #[inline(always)]
    fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Norm::And(t) => t.apply(a, b),
            Norm::Or(s) => s.apply(a, b),
        }
    }
}

impl FlatRules {
    /// The rules of `plan` when the plan is one [`Route::Flat`] serves: type 1, every rule
    /// a fold of one norm over its terms (a term, an `and` chain or an `or` chain; a term
    /// may have hedges and `not`s of its own), every block activated by `General` or a
    /// threshold. `None` otherwise.
    pub(super) fn of(plan: &Plan) -> Option<FlatRules> {
        if plan.kind != SystemType::Type1 {
            return None;
        }
        let mut flat = FlatRules {
            rules: Vec::with_capacity(plan.rules.len()),
            rest: Vec::new(),
            derived: Vec::new(),
            modifiers: Vec::new(),
            keep_all: plan
                .blocks
                .iter()
                .all(|block| block.activation == Activation::General),
        };
        for block in &plan.blocks {
            if !matches!(
                block.activation,
                Activation::General | Activation::Threshold { .. }
            ) {
                return None;
            }
            for rule in &plan.rules[block.rules.start as usize..block.rules.end as usize] {
                let program = &plan.ops[rule.ops.start as usize..rule.ops.end as usize];
                let (terms, norm) = flat.fold(program, block, plan.slot_grades.len())?;
                let mut others = terms[1..].iter().copied();
                let (first, second) = (terms[0], others.next().unwrap_or(NO_TERM));
                let start = flat.rest.len() as u32;
                flat.rest.extend(others);
                flat.rules.push(FlatRule {
                    terms: [first, second],
                    rest: (start, flat.rest.len() as u32),
                    norm,
                    weight: rule.weight,
                    keep: block.keep,
                });
            }
        }
        Some(flat)
    }

    /// The terms (slots, or derived grades numbered from `n_slots`) and the norm of a
    /// program that folds one norm over its terms: `term (term op)*`, where a term is
    /// `Load s` followed by any hedges and `not`s, and every `op` is `And` or every one
    /// `Or`; `None` for any other program.
    fn fold(
        &mut self,
        program: &[Op],
        block: &BlockPlan,
        n_slots: usize,
    ) -> Option<(Vec<u32>, Norm)> {
        let mut terms = Vec::new();
        let mut norm = None;
        let mut ops = program.iter().peekable();
        while let Some(&op) = ops.next() {
            let Op::Load(slot) = op else {
                return None;
            };
            let start = self.modifiers.len() as u32;
            while let Some(&&op @ (Op::Hedge(_) | Op::Not)) = ops.peek() {
                self.modifiers.push(op);
                ops.next();
            }
            let end = self.modifiers.len() as u32;
            if start == end {
                terms.push(slot);
            } else {
                terms.push((n_slots + self.derived.len()) as u32);
                self.derived.push(Derived {
                    slot,
                    modifiers: (start, end),
                });
            }
            if terms.len() > 1 {
                let this = match ops.next() {
                    Some(Op::And) => Norm::And(block.and),
                    Some(Op::Or) => Norm::Or(block.or),
                    _ => return None,
                };
                if *norm.get_or_insert(this) != this {
                    return None;
                }
            }
        }
        Some((terms, norm.unwrap_or(Norm::And(block.and))))
    }
}

/// The most rules a flat plan fires where the sparse and table routes could skip some.
const MAX_RULES_OVER_SKIPPING: usize = 32;

/// True when the flat route outruns the routes that skip inactive terms and rules: every
/// slot grades inline (no general function, whose grading skipping saves) and the rules
/// are few.
pub(super) fn outruns_skipping(plan: &Plan) -> bool {
    plan.rules.len() <= MAX_RULES_OVER_SKIPPING
        && plan.slot_grades.iter().all(|kernel| kernel.is_inline())
}

/// How many derived grades a flat plan of `plan` can have at most: one per term of a rule
/// with hedges or `not`s (sizes [`Scratch`]'s grades whatever the route).
pub(super) fn max_derived(plan: &Plan) -> usize {
    plan.ops
        .windows(2)
        .filter(|pair| matches!(pair[0], Op::Load(_)) && matches!(pair[1], Op::Hedge(_) | Op::Not))
        .count()
}

impl Plan {
    /// [`Plan::eval`] by [`Route::Flat`], the NaNs filled in as [`Plan::eval`] does.
    #[inline(never)]
    pub(super) fn eval_flat_or_nan(
        &self,
        rules: &FlatRules,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) {
        if self.eval_flat(rules, inputs, scratch, outputs).is_err() {
            outputs.fill(f64::NAN);
        }
    }

    /// [`Plan::try_eval`] by [`Route::Flat`], lengths checked.
    #[inline(always)]
    pub(super) fn eval_flat(
        &self,
        flat: &FlatRules,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) -> core::result::Result<(), EvalError> {
        let x = &mut scratch.x[..self.inputs.len()];
        for (input_idx, ((plan, &value), x)) in self.inputs.iter().zip(inputs).zip(x).enumerate() {
            *x = plan.admit(value);
            if x.is_nan() {
                return self.refuse(input_idx, value, outputs);
            }
        }
        // Type-1 rules fire on the upper grades alone (see `Plan::fire_block_type1`).
        let mu = &mut scratch.mu_hi[..self.slot_grades.len()];
        for (slot, (kernel, mu)) in self.slot_grades.iter().zip(mu.iter_mut()).enumerate() {
            // Admitted inputs are numbers, as the kernels assume.
            let x = scratch.x[kernel.input as usize];
            *mu = match kernel.grade(x) {
                Some(grade) => grade,
                None => self.grade_general(slot, x).upper,
            };
        }
        if !flat.derived.is_empty() {
            let (mu, derived) = scratch.mu_hi.split_at_mut(self.slot_grades.len());
            for (d, grade) in flat.derived.iter().zip(derived) {
                // `Plan::rule_grade_type1`'s operations on a point.
                let modifiers = &flat.modifiers[d.modifiers.0 as usize..d.modifiers.1 as usize];
                *grade = modifiers
                    .iter()
                    .fold(mu[d.slot as usize], |g, op| match *op {
                        Op::Hedge(hedge) => hedge.apply(g),
                        Op::Not => 1.0 - g,
                        _ => unreachable!("`FlatRules::fold` keeps hedges and `not`s only"),
                    });
            }
        }
        let mu = scratch.mu_hi.as_slice();
        // Type-1 inference reads the upper strengths only.
        let w = &mut scratch.w_hi[..flat.rules.len()];
        for (rule, w) in flat.rules.iter().zip(w.iter_mut()) {
            let mut grade = mu[rule.terms[0] as usize];
            // Predictable branches: the same at every evaluation.
            if rule.terms[1] != NO_TERM {
                grade = rule.norm.apply(grade, mu[rule.terms[1] as usize]);
                if rule.rest.0 != rule.rest.1 {
                    for &slot in &flat.rest[rule.rest.0 as usize..rule.rest.1 as usize] {
                        grade = rule.norm.apply(grade, mu[slot as usize]);
                    }
                }
            }
            let strength = rule.weight * grade;
            *w = if flat.keep_all {
                strength
            } else {
                rule.keep.apply(strength)
            };
        }
        scratch.w_dirty = true;
        let mut result = Ok(());
        for (output_idx, output) in self.outputs.iter().enumerate() {
            // The weighted-average kernel here rather than through `Plan::infer`, whose
            // frame (out of line from this loop) costs more than a small system's kernel.
            let y = match &output.kind {
                OutputKind::Sugeno {
                    weighted: Some(kernel),
                    ..
                } => {
                    let y = kernel.y(&scratch.w_hi, &scratch.x);
                    scratch.set_point(output_idx, y)
                }
                _ => self.infer(output_idx, output, scratch),
            };
            self.publish_y(output_idx, y, scratch, outputs, &mut result);
        }
        result
    }
}
