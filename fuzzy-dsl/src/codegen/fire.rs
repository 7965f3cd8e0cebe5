//! Firing strengths (`Plan::run`, `fire_block`) and the activation methods of rule
//! blocks (`fire.rs` `activate`).

use super::*;

impl<'a> Gen<'a> {
    // ---- firing ----

    /// A type-1 antecedent as an expression over the grades `mu_I_T`.
    pub(super) fn antecedent(&mut self, a: &Antecedent, and: TNorm, or: SNorm) -> String {
        match a {
            Antecedent::Is {
                input,
                term,
                hedges,
            } => {
                let g = format!("mu_{}_{}", input.0, term.0);
                self.hedges(hedges, &g)
            }
            Antecedent::Not(inner) => {
                let g = self.antecedent(inner, and, or);
                format!("({} - {g})", self.num(1.0))
            }
            Antecedent::And(x, y) => {
                let (gx, gy) = (self.antecedent(x, and, or), self.antecedent(y, and, or));
                self.tnorm(and, &gx, &gy)
            }
            Antecedent::Or(x, y) => {
                let (gx, gy) = (self.antecedent(x, and, or), self.antecedent(y, and, or));
                self.snorm(or, &gx, &gy)
            }
        }
    }

    /// An IT2 antecedent as (lower, upper) expressions (`Plan::run`).
    pub(super) fn antecedent_interval(
        &mut self,
        a: &Antecedent,
        and: TNorm,
        or: SNorm,
    ) -> (String, String) {
        match a {
            Antecedent::Is {
                input,
                term,
                hedges,
            } => {
                let (lo, hi) = (
                    format!("lo_{}_{}", input.0, term.0),
                    format!("hi_{}_{}", input.0, term.0),
                );
                self.hedges_interval(hedges, &lo, &hi)
            }
            Antecedent::Not(inner) => {
                let (lo, hi) = self.antecedent_interval(inner, and, or);
                let one = self.num(1.0);
                (format!("({one} - {hi})"), format!("({one} - {lo})"))
            }
            Antecedent::And(x, y) => {
                let (xl, xh) = self.antecedent_interval(x, and, or);
                let (yl, yh) = self.antecedent_interval(y, and, or);
                (self.tnorm(and, &xl, &yl), self.tnorm(and, &xh, &yh))
            }
            Antecedent::Or(x, y) => {
                let (xl, xh) = self.antecedent_interval(x, and, or);
                let (yl, yh) = self.antecedent_interval(y, and, or);
                (self.snorm(or, &xl, &yl), self.snorm(or, &xh, &yh))
            }
        }
    }

    pub(super) fn weighted(&self, weight: f64, g: &str) -> String {
        if weight == 1.0 {
            g.to_string()
        } else {
            format!("{} * {g}", self.num(weight))
        }
    }

    /// Declares rule `r`'s strength: `w_R` (type-1, a threshold applied as computed) or
    /// `wl_R`, `wh_R` (IT2).
    pub(super) fn fire(
        &mut self,
        r: usize,
        rule: &fuzzy_core::Rule,
        and: TNorm,
        or: SNorm,
        activation: Activation,
    ) {
        if !self.two() {
            let g = self.antecedent(&rule.antecedent, and, or);
            let w = self.weighted(rule.weight, &g);
            let name = format!("w_{r}");
            if let Activation::Threshold {
                comparison,
                threshold,
            } = activation
            {
                self.body.var(&name, &w);
                let cond = comparison_expr(comparison, &name, &self.num(threshold));
                let zero = self.num(0.0);
                let sel = self.syntax.select(&cond, &name, &zero);
                self.body.set(&name, &sel);
            } else {
                self.body.var(&name, &w);
            }
            return;
        }
        let (lo, hi) = self.antecedent_interval(&rule.antecedent, and, or);
        let (gl, gh) = (format!("gl_{r}"), format!("gh_{r}"));
        self.body.let_(&gl, &lo);
        self.body.let_(&gh, &hi);
        // `ordered_lower`: the lower end at most the upper one. Minimum, product and
        // maximum of grades in [0, 1] with lower <= upper keep that order, rounding too
        // (each rounds monotonically), so there the select never picks the upper end.
        let ordered = if monotone(&rule.antecedent, and, or) {
            gl.clone()
        } else {
            self.syntax.select(&format!("{gl} > {gh}"), &gh, &gl)
        };
        let wl = self.weighted(rule.weight, &ordered);
        let wh = self.weighted(rule.weight, &gh);
        self.body.var(&format!("wl_{r}"), &wl);
        self.body.var(&format!("wh_{r}"), &wh);
    }

    /// A block's activation after its rules fired (`fire.rs` `activate`); type-1
    /// thresholds were applied as each strength was computed.
    pub(super) fn activate(
        &mut self,
        activation: Activation,
        rules: std::ops::Range<usize>,
        live: &[bool],
    ) {
        let zero = self.num(0.0);
        match activation {
            Activation::General => {}
            Activation::Threshold {
                comparison,
                threshold,
            } => {
                if !self.two() {
                    return;
                }
                let t = self.num(threshold);
                for r in rules.filter(|&r| live[r]) {
                    let cond = comparison_expr(comparison, &format!("wh_{r}"), &t);
                    self.body.if_(&format!("!({cond})"));
                    self.body.set(&format!("wl_{r}"), &zero);
                    self.body.set(&format!("wh_{r}"), &zero);
                    self.body.close();
                }
            }
            Activation::Proportional => {
                let sum = self.body.fresh("block_sum");
                // `Iterator::sum` of f64 starts from -0.0.
                self.body.var(&sum, &self.num(-0.0));
                let hi = |r: usize, two: bool| {
                    if two {
                        format!("wh_{r}")
                    } else {
                        format!("w_{r}")
                    }
                };
                let two = self.two();
                for r in rules.clone() {
                    self.body.set(&sum, &format!("{sum} + {}", hi(r, two)));
                }
                self.body.if_(&format!("{sum} > {zero}"));
                for r in rules {
                    if two {
                        self.body
                            .set(&format!("wl_{r}"), &format!("wl_{r} / {sum}"));
                        self.body
                            .set(&format!("wh_{r}"), &format!("wh_{r} / {sum}"));
                    } else {
                        self.body.set(&format!("w_{r}"), &format!("w_{r} / {sum}"));
                    }
                }
                self.body.close();
            }
            Activation::First { count, threshold } | Activation::Last { count, threshold } => {
                // The first (last) `count` rules in rule order that fired at or above the
                // threshold keep their strengths; the others get 0.
                let activated = self.body.fresh("activated");
                self.body.count(&activated, "0", true);
                let t = self.num(threshold);
                let order: Vec<usize> = if matches!(activation, Activation::First { .. }) {
                    rules.collect()
                } else {
                    rules.rev().collect()
                };
                for r in order {
                    let hi = self.upper_strength(r);
                    self.body.if_(&format!(
                        "{activated} < {count} && {hi} > {zero} && {hi} >= {t}"
                    ));
                    self.body.set(&activated, &format!("{activated} + 1"));
                    self.body.else_if(self.syntax.boolean(true));
                    self.clear_strength(r);
                    self.body.close();
                }
            }
            Activation::Highest { count } | Activation::Lowest { count } => {
                // The fired rules ranked by upper strength (ties in rule order, as the
                // engine's stable insertion sort ranks them): a rule's rank is the number
                // of fired rules before it in that order. Ranks `count` and beyond get 0.
                let n = rules.len();
                let better = if matches!(activation, Activation::Highest { .. }) {
                    ">"
                } else {
                    "<"
                };
                let (act, rank) = (self.body.fresh("act"), self.body.fresh("rank"));
                self.body.array(&act, n, "0");
                self.body.count_array(&rank, n);
                for (i, r) in rules.clone().enumerate() {
                    let hi = self.upper_strength(r);
                    self.body.set(&format!("{act}[{i}]"), &hi);
                }
                self.body.for_("i", "0", &n.to_string());
                self.body.for_("j", "0", &n.to_string());
                self.body.if_(&format!(
                    "{act}[j] > {zero} && ({act}[j] {better} {act}[i] || ({act}[j] == {act}[i] && j < i))"
                ));
                self.body
                    .set(&format!("{rank}[i]"), &format!("{rank}[i] + 1"));
                self.body.close();
                self.body.close();
                self.body.close();
                for (i, r) in rules.enumerate() {
                    self.body
                        .if_(&format!("{act}[{i}] > {zero} && {rank}[{i}] >= {count}"));
                    self.clear_strength(r);
                    self.body.close();
                }
            }
        }
    }

    /// Rule `r`'s upper strength (its only one in a type-1 system).
    fn upper_strength(&self, r: usize) -> String {
        if self.two() {
            format!("wh_{r}")
        } else {
            format!("w_{r}")
        }
    }

    /// Sets rule `r`'s strengths to 0.
    fn clear_strength(&mut self, r: usize) {
        let zero = self.num(0.0);
        if self.two() {
            self.body.set(&format!("wl_{r}"), &zero);
            self.body.set(&format!("wh_{r}"), &zero);
        } else {
            self.body.set(&format!("w_{r}"), &zero);
        }
    }
}

/// `comparison.holds(a, b)` as an expression.
impl Gen<'_> {
    /// By rule: true when the type-1 strength is never NaN and never negative at admitted
    /// inputs, so that adding it unconditionally equals adding it where it is positive (a
    /// zero adds nothing to a sum that starts at +0). Its terms are plain
    /// ([`grade::is_plain`]) without hedges, under `not`, minimum, product, maximum and the
    /// probabilistic sum, with a finite non-negative weight, in a block of `General`
    /// activation.
    pub(super) fn plain_strengths(&self) -> Vec<bool> {
        let inputs = self.system.inputs();
        let plain_term =
            |input: usize, term: usize| grade::is_plain(inputs[input].terms()[term].mf.upper());
        let mut plain = Vec::new();
        for block in self.system.blocks() {
            let norms = matches!(block.and, TNorm::Minimum | TNorm::Product)
                && matches!(block.or, SNorm::Maximum | SNorm::ProbabilisticSum)
                && block.activation == Activation::General;
            for rule in &block.rules {
                plain.push(
                    !self.two()
                        && norms
                        && rule.weight.is_finite()
                        && rule.weight >= 0.0
                        && plain_antecedent(&rule.antecedent, &plain_term),
                );
            }
        }
        plain
    }
}

fn plain_antecedent(a: &Antecedent, plain_term: &impl Fn(usize, usize) -> bool) -> bool {
    match a {
        Antecedent::Is {
            input,
            term,
            hedges,
        } => hedges.is_empty() && plain_term(input.0, term.0),
        Antecedent::Not(inner) => plain_antecedent(inner, plain_term),
        Antecedent::And(x, y) | Antecedent::Or(x, y) => {
            plain_antecedent(x, plain_term) && plain_antecedent(y, plain_term)
        }
    }
}

pub(super) fn comparison_expr(comparison: fuzzy_core::Comparison, a: &str, b: &str) -> String {
    use fuzzy_core::Comparison as C;
    let op = match comparison {
        C::Less => "<",
        C::LessOrEqual => "<=",
        C::Equal => "==",
        C::NotEqual => "!=",
        C::GreaterOrEqual => ">=",
        C::Greater => ">",
    };
    format!("{a} {op} {b}")
}

/// True when an antecedent is terms without hedges under minimum, product and maximum only:
/// its lower grade cannot exceed its upper one.
fn monotone(a: &Antecedent, and: TNorm, or: SNorm) -> bool {
    match a {
        Antecedent::Is { hedges, .. } => hedges.is_empty(),
        Antecedent::Not(_) => false,
        Antecedent::And(x, y) => {
            matches!(and, TNorm::Minimum | TNorm::Product)
                && monotone(x, and, or)
                && monotone(y, and, or)
        }
        Antecedent::Or(x, y) => {
            or == SNorm::Maximum && monotone(x, and, or) && monotone(y, and, or)
        }
    }
}
