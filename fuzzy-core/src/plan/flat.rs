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
    /// The slots each rule folds after its second, concatenated.
    rest: Vec<u32>,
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

/// The norm a rule folds.
#[derive(Clone, Copy, Debug)]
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
    /// a fold of one norm (a term, an `and` chain or an `or` chain, unhedged and without
    /// `not`), every block activated by `General` or a threshold. `None` otherwise.
    pub(super) fn of(plan: &Plan) -> Option<FlatRules> {
        if plan.kind != SystemType::Type1 {
            return None;
        }
        let mut flat = FlatRules {
            rules: Vec::with_capacity(plan.rules.len()),
            rest: Vec::new(),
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
                let (first, norm) = fold(program, block)?;
                let mut others = program[1..].chunks(2).map(|pair| match pair[0] {
                    Op::Load(slot) => slot,
                    _ => unreachable!("`fold` checked the program"),
                });
                let second = others.next().unwrap_or(NO_TERM);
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

/// The first slot and the norm of a program `Load first, (Load s, op)*` whose operations
/// are all `And` or all `Or`; `None` for any other program.
fn fold(program: &[Op], block: &BlockPlan) -> Option<(u32, Norm)> {
    let (&Op::Load(first), rest) = program.split_first()? else {
        return None;
    };
    let mut norm = Norm::And(block.and);
    let mut ors = None;
    if rest.len() % 2 != 0 {
        return None;
    }
    for pair in rest.chunks(2) {
        let or = match pair {
            [Op::Load(_), Op::And] => false,
            [Op::Load(_), Op::Or] => true,
            _ => return None,
        };
        if *ors.get_or_insert(or) != or {
            return None;
        }
        if or {
            norm = Norm::Or(block.or);
        }
    }
    Some((first, norm))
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
