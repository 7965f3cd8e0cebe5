//! The walk of a system in `Plan::eval`'s order: inputs admitted, terms graded, rules
//! fired block by block, outputs inferred and finished; and what the generator refuses.

use super::*;

impl<'a> Gen<'a> {
    /// The body of `eval`: admission, grades, firing, outputs.
    pub(super) fn body_of_eval(&mut self) -> Result<(), CodegenError> {
        let s = self.system;
        self.check_supported()?;
        if let Some(window) = self.window() {
            self.windowed = true;
            self.window_body(&window)?;
            self.body.text = indented(&self.body.text);
            return Ok(());
        }
        self.admit();
        // Grades of the terms some live rule reads (dead terms are gone).
        let live = self.live_rules();
        let mut used: Vec<(usize, usize)> = Vec::new();
        for (rule_idx, rule) in self.rules().into_iter().enumerate() {
            if live[rule_idx] {
                collect_terms(&rule.antecedent, &mut used);
            }
        }
        used.sort_unstable();
        used.dedup();
        for &(input, term) in &used {
            let mf = &s.inputs()[input].terms()[term].mf;
            let x = format!("x{input}");
            self.grade(mf, &x, &format!("{input}_{term}"))?;
        }
        // Firing strengths, block by block.
        let mut rule_idx = 0;
        for block in s.blocks() {
            let first = rule_idx;
            for rule in &block.rules {
                if live[rule_idx] {
                    self.fire(rule_idx, rule, block.and, block.or, block.activation);
                }
                rule_idx += 1;
            }
            self.activate(block.activation, first..rule_idx, &live);
        }
        self.outputs(|g, k| g.output(k, &live))?;
        self.body.text = indented(&self.body.text);
        Ok(())
    }

    /// The end of the body: every output in order, each written by `output`; a refusal
    /// under `NoFire::Error` makes every output NaN.
    pub(super) fn outputs(
        &mut self,
        mut output: impl FnMut(&mut Self, usize) -> Result<(), CodegenError>,
    ) -> Result<(), CodegenError> {
        let any_error = self
            .system
            .outputs()
            .iter()
            .any(|o| o.no_fire == NoFire::Error);
        if any_error {
            self.body.flag("refused", false);
        }
        for k in 0..self.system.outputs().len() {
            output(self, k)?;
        }
        if any_error {
            let refuse = self.syntax.refuse();
            self.body.if_("refused");
            self.body.line(&refuse);
            self.body.close();
        }
        if self.lang == Lang::C {
            self.body.line("return;");
        }
        Ok(())
    }

    /// The inputs admitted as `InputPlan::admit` does. The points it refuses (NaN, or out
    /// of range under `Error`) are the language layout's test before the body
    /// ([`Interface::refusals`]), so that a batch can run the body on every point and
    /// overwrite the refused ones after.
    pub(super) fn admit(&mut self) {
        for (i, input) in self.system.inputs().iter().enumerate() {
            let (min, max) = input.range();
            let (lo, hi) = (self.num(min), self.num(max));
            let x = format!("x{i}");
            let value = self.input_ref(i);
            if input.out_of_range() == OutOfRange::Error {
                self.refusals
                    .push(format!("{value} < {lo} || {value} > {hi}"));
            }
            self.refusals.push(format!("{value} != {value}"));
            self.body.var(&x, &value);
            if input.out_of_range() == OutOfRange::Clamp {
                self.body.if_(&format!("{x} < {lo}"));
                self.body.set(&x, &lo);
                self.body.else_if(&format!("{x} > {hi}"));
                self.body.set(&x, &hi);
                self.body.close();
            }
        }
    }

    /// Every rule of every block, in the engine's rule order.
    pub(super) fn rules(&self) -> Vec<&'a fuzzy_core::Rule> {
        self.system.blocks().iter().flat_map(|b| &b.rules).collect()
    }

    /// The rules whose strength can matter: a rule concluding nothing is dead unless its
    /// block's activation ranks or counts rules.
    pub(super) fn live_rules(&self) -> Vec<bool> {
        let mut live = Vec::new();
        for block in self.system.blocks() {
            let ranks = !matches!(
                block.activation,
                Activation::General | Activation::Threshold { .. }
            );
            for rule in &block.rules {
                live.push(ranks || !rule.consequents.is_empty());
            }
        }
        live
    }

    /// Refuses outputs without a method before anything is written; what the generator
    /// does not cover is refused, named, where the walk meets it.
    pub(super) fn check_supported(&self) -> Result<(), CodegenError> {
        for output in self.system.outputs() {
            output
                .method()
                .map_err(|e| CodegenError::Invalid(e.to_string()))?;
        }
        Ok(())
    }

    // ---- outputs ----

    /// The links of output `k` in the engine's order.
    pub(super) fn links(&self, k: usize) -> Vec<Link<'a>> {
        let mut links = Vec::new();
        let mut rule_idx = 0;
        for block in self.system.blocks() {
            for rule in &block.rules {
                for c in rule.consequents.iter().filter(|c| c.output.0 == k) {
                    links.push(Link {
                        rule: rule_idx,
                        term: c.term.0,
                        hedges: &c.hedges,
                        implication: block.implication,
                    });
                }
                rule_idx += 1;
            }
        }
        links
    }

    pub(super) fn output(&mut self, k: usize, live: &[bool]) -> Result<(), CodegenError> {
        let output = &self.system.outputs()[k];
        let method = output
            .method()
            .map_err(|e| CodegenError::Invalid(e.to_string()))?;
        let links = self.links(k);
        debug_assert!(links.iter().all(|l| live[l.rule]));
        let y = format!("y{k}");
        self.body.blank();
        self.body.comment(&format!("Output '{}'.", output.name()));
        self.body.var(&y, &self.syntax.nan(self.float));
        match (method, self.two()) {
            (OutputMethod::Sugeno | OutputMethod::Tsukamoto, false) => {
                self.weighted_output(k, &links, &y, method)?
            }
            (OutputMethod::Mamdani, false) => self.mamdani_type1(k, &links, &y)?,
            (OutputMethod::Sugeno, true) => self.center_of_sets(k, &links, &y)?,
            (OutputMethod::Mamdani, true) => self.mamdani_it2(k, &links, &y)?,
            (OutputMethod::Tsukamoto, true) => {
                return Err(unsupported("Tsukamoto outputs in IT2 systems"))
            }
        }
        self.finish(k, &y);
        Ok(())
    }

    /// `OutputPlan::finish`: the no-fire policy, then the range lock; written to `out[k]`.
    pub(super) fn finish(&mut self, k: usize, y: &str) {
        let output = &self.system.outputs()[k];
        let (min, max) = output.range();
        let value = match output.no_fire {
            NoFire::Nan => None,
            NoFire::Previous => Some(self.syntax.previous(k)),
            NoFire::MidRange => Some(self.num(0.5 * (min + max))),
            NoFire::Value(v) => Some(self.num(v)),
            NoFire::Error => {
                self.body.if_(&format!("{y} != {y}"));
                self.body.set("refused", self.syntax.boolean(true));
                self.body.close();
                None
            }
        };
        if let Some(v) = value {
            self.body.if_(&format!("{y} != {y}"));
            self.body.set(y, &v);
            self.body.close();
        }
        if output.lock_range {
            let (lo, hi) = (self.num(min), self.num(max));
            self.body.if_(&format!("{y} < {lo}"));
            self.body.set(y, &lo);
            self.body.else_if(&format!("{y} > {hi}"));
            self.body.set(y, &hi);
            self.body.close();
        }
        self.body.set(&format!("out[{k}]"), y);
        if self.stateful {
            // `publish_y`: every output's value is kept, whichever policy reads it.
            let previous = self.syntax.previous(k);
            self.body.set(&previous, y);
        }
    }
}

/// The `(input, term)` pairs an antecedent reads.
pub(super) fn collect_terms(a: &Antecedent, out: &mut Vec<(usize, usize)>) {
    match a {
        Antecedent::Is { input, term, .. } => out.push((input.0, term.0)),
        Antecedent::Not(inner) => collect_terms(inner, out),
        Antecedent::And(x, y) | Antecedent::Or(x, y) => {
            collect_terms(x, out);
            collect_terms(y, out);
        }
    }
}

/// A body at one level of indentation inside its function.
fn indented(text: &str) -> String {
    text.lines()
        .map(|l| {
            if l.is_empty() {
                "\n".to_string()
            } else {
                format!("    {l}\n")
            }
        })
        .collect()
}
