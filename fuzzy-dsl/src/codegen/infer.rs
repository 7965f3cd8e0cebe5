//! Type-1 outputs and IT2 Mamdani outputs: weighted averages, Tsukamoto inverses, sampled
//! sets aggregated and defuzzified (`infer.rs`, `defuzz.rs`).

use super::*;

impl<'a> Gen<'a> {
    /// A linear consequent at the admitted inputs (`Linear::eval`: a fold from the
    /// constant).
    pub(super) fn linear(&self, linear: &Linear) -> String {
        let mut acc = self.num(linear.constant);
        for (i, &c) in linear
            .coefficients
            .iter()
            .take(self.system.inputs().len())
            .enumerate()
        {
            acc = format!("({acc} + {} * x{i})", self.num(c));
        }
        acc
    }

    /// Type-1 weighted average or sum (`infer.rs` `weighted`) of Sugeno or Tsukamoto links.
    pub(super) fn weighted_output(
        &mut self,
        k: usize,
        links: &[Link<'_>],
        y: &str,
        method: OutputMethod,
    ) -> Result<(), CodegenError> {
        let output = &self.system.outputs()[k];
        let zero = self.num(0.0);
        let (sw, swz) = (format!("sw{k}"), format!("swz{k}"));
        self.body.var(&sw, &zero);
        self.body.var(&swz, &zero);
        match output.aggregation {
            Some(s) => {
                let n_terms = output.terms().len();
                for term in 0..n_terms {
                    self.body.var(&format!("g{k}_{term}"), &zero);
                }
                for link in links {
                    let g = format!("g{k}_{}", link.term);
                    let w = format!("w_{}", link.rule);
                    if link.hedges.is_empty() {
                        let v = self.snorm(s, &g, &w);
                        self.body.set(&g, &v);
                    } else {
                        self.body.if_(&format!("{w} > {zero}"));
                        let h = self.hedges(link.hedges, &w);
                        let v = self.snorm(s, &g, &h);
                        self.body.set(&g, &v);
                        self.body.close();
                    }
                }
                for term in 0..n_terms {
                    let g = format!("g{k}_{term}");
                    let value = self.term_value(k, term, &g, method)?;
                    self.body.if_(&format!("{g} > {zero}"));
                    self.body.set(&sw, &format!("{sw} + {g}"));
                    self.body.set(&swz, &format!("{swz} + {g} * {value}"));
                    self.body.close();
                }
            }
            None => {
                let plain = self.plain_strengths();
                for link in links {
                    let w = format!("w_{}", link.rule);
                    let constant = match &output.terms()[link.term].set {
                        OutputSet::Constant(c) if c.lower.is_finite() => Some(c.lower),
                        _ => None,
                    };
                    if let Some(z) = constant.filter(|_| plain[link.rule] && link.hedges.is_empty())
                    {
                        // Added unconditionally (`plain_strengths`); w * 0 is +0, which adds
                        // nothing.
                        self.body.set(&sw, &format!("{sw} + {w}"));
                        if z != 0.0 {
                            self.body
                                .set(&swz, &format!("{swz} + {w} * {}", self.num(z)));
                        }
                        continue;
                    }
                    self.body.if_(&format!("{w} > {zero}"));
                    let g = if link.hedges.is_empty() {
                        w.clone()
                    } else {
                        let g = self.body.fresh("g");
                        let h = self.hedges(link.hedges, &w);
                        self.body.let_(&g, &h);
                        g
                    };
                    let value = self.term_value(k, link.term, &g, method)?;
                    self.body.set(&sw, &format!("{sw} + {g}"));
                    self.body.set(&swz, &format!("{swz} + {g} * {value}"));
                    self.body.close();
                }
            }
        }
        self.set_weighted(k, &sw, &swz, y);
        Ok(())
    }

    /// `y` (NaN until set) from the sums of strengths `sw` and of weighted conclusions
    /// `swz` of output `k`: their quotient, or `swz` for a weighted sum, where something
    /// fired. Selects rather than a branch around the division, which a compiler may not
    /// make conditional (it could trap): nothing fired divides by NaN, giving NaN.
    pub(super) fn set_weighted(&mut self, k: usize, sw: &str, swz: &str, y: &str) {
        let fired = format!("{sw} > {}", self.num(0.0));
        let value = if self.system.outputs()[k].defuzzifier == Defuzzifier::WeightedSum {
            self.syntax.select(&fired, swz, y)
        } else {
            let nan = self.syntax.nan(self.float);
            format!("{swz} / {}", self.syntax.select(&fired, sw, &nan))
        };
        self.body.set(y, &value);
    }

    /// A type-1 term's crisp conclusion at strength `g`: the constant, the linear function,
    /// the formula (reading `g` as its firing degree), or the Tsukamoto inverse.
    pub(super) fn term_value(
        &mut self,
        k: usize,
        term: usize,
        g: &str,
        method: OutputMethod,
    ) -> Result<String, CodegenError> {
        let set = &self.system.outputs()[k].terms()[term].set;
        Ok(match set {
            OutputSet::Constant(c) => self.num(c.lower),
            OutputSet::Linear(l) => self.linear(l),
            OutputSet::Formula(f) => self.formula(f, k, g),
            OutputSet::Set(mf) if method == OutputMethod::Tsukamoto => {
                self.tsukamoto(mf.upper(), g)?
            }
            _ => return Err(unsupported("this output term in a weighted output")),
        })
    }

    /// `Mf::tsukamoto(g)` as an expression.
    pub(super) fn tsukamoto(&mut self, mf: &Mf, g: &str) -> Result<String, CodegenError> {
        let h = self.num(mf.height());
        if mf.height() == 0.0 {
            return Ok(self.syntax.nan(self.float));
        }
        let (name, params): (&str, Vec<f64>) = match *mf.shape() {
            Shape::Ramp { start, end } => ("ts_ramp", vec![start, end]),
            Shape::Sigmoid { inflection, slope } => ("ts_sigmoid", vec![inflection, -slope]),
            Shape::SShape { start, end } => ("ts_s_shape", vec![start, end]),
            Shape::ZShape { start, end } => ("ts_z_shape", vec![start, end]),
            Shape::Concave { inflection, end } => ("ts_concave", vec![inflection, end]),
            ref other => return Err(unsupported(format!("the Tsukamoto inverse of {other:?}"))),
        };
        let (one, half, two) = (self.num(1.0), self.num(0.5), self.num(2.0));
        let body: Vec<String> = match name {
            "ts_ramp" => vec![format!("return p0 + (p1 - p0) * w;")],
            "ts_sigmoid" => {
                let ln = self.math("log", &[&format!("{one} / w - {one}")]);
                vec![format!("return p0 + {ln} / p1;")]
            }
            "ts_s_shape" | "ts_z_shape" => {
                let s1 = self.math("sqrt", &[&format!("{half} * w")]);
                let s2 = self.math("sqrt", &[&format!("{half} * ({one} - w)")]);
                let (a, b) = if name == "ts_s_shape" {
                    (
                        format!("p0 + (p1 - p0) * {s1}"),
                        format!("p1 - (p1 - p0) * {s2}"),
                    )
                } else {
                    (
                        format!("p1 - (p1 - p0) * {s1}"),
                        format!("p0 + (p1 - p0) * {s2}"),
                    )
                };
                vec![format!("\u{1}{half}"), a, b]
            }
            _ => vec![format!("return (p0 - p1) / w + {two} * p1 - p0;")],
        };
        self.helper(name, |e| {
            let open = e.syntax.helper_open(
                name,
                &[
                    Param::Scalar("grade"),
                    Param::Scalar("height"),
                    Param::Scalar("p0"),
                    Param::Scalar("p1"),
                ],
                false,
                e.float,
            );
            e.open(&open);
            let (zero, one, nan) = (e.num(0.0), e.num(1.0), e.nan());
            e.if_("grade != grade");
            e.ret(&nan);
            e.close();
            e.var("w", "grade / height");
            e.if_(&format!("w < {zero}"));
            e.set("w", &zero);
            e.else_if(&format!("w > {one}"));
            e.set("w", &one);
            e.close();
            if let Some(half) = body[0].strip_prefix('\u{1}') {
                e.if_(&format!("w <= {half}"));
                e.ret(&body[1]);
                e.close();
                e.ret(&body[2]);
            } else {
                e.line(&body[0]);
            }
            e.close();
        });
        Ok(format!(
            "{name}({g}, {h}, {}, {})",
            self.num(params[0]),
            self.num(params[1])
        ))
    }

    /// The sampled implied set of `(term, hedges)` on output `k`'s grid (`compile.rs`
    /// `sample_set`): its lower and upper grades and the span of non-zero samples.
    pub(super) fn sample_set(
        &self,
        k: usize,
        term: usize,
        hedges: &[Hedge],
    ) -> (Vec<f64>, Vec<f64>, (usize, usize)) {
        let output = &self.system.outputs()[k];
        let OutputSet::Set(mf) = &output.terms()[term].set else {
            return (Vec::new(), Vec::new(), (0, 0));
        };
        let (min, max) = output.range();
        let integration = output.integration;
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for i in 0..integration.resolution() {
            let grade = mf.eval(integration.sample(min, max, i));
            let (mut l, mut h) = (grade.lower, grade.upper);
            for &hedge in hedges.iter().rev() {
                if hedge.is_decreasing() {
                    (l, h) = (hedge.apply(h), hedge.apply(l));
                } else {
                    (l, h) = (hedge.apply(l), hedge.apply(h));
                }
            }
            lo.push(l);
            hi.push(h);
        }
        let nonzero = |i: &usize| lo[*i] != 0.0 || hi[*i] != 0.0;
        let n = hi.len();
        let span = match ((0..n).find(nonzero), (0..n).rev().find(nonzero)) {
            (Some(first), Some(last)) => (first, last + 1),
            _ => (0, 0),
        };
        (lo, hi, span)
    }

    /// The grid of output `k` as a table.
    pub(super) fn grid(&mut self, k: usize) -> (String, usize) {
        let output = &self.system.outputs()[k];
        let (min, max) = output.range();
        let integration = output.integration;
        let n = integration.resolution();
        let xs: Vec<f64> = (0..n).map(|i| integration.sample(min, max, i)).collect();
        (self.table(&format!("grid{k}"), &xs), n)
    }

    /// Aggregates the implied sets of `links` into `agg` (`infer.rs` `aggregate`, link by
    /// link over each set's span), with strengths named by `strength(rule)`; `upper`
    /// picks the sets' upper grades. Sets `fired` when a link's upper strength is positive.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn aggregate(
        &mut self,
        k: usize,
        links: &[Link<'_>],
        agg: &str,
        aggregation: SNorm,
        upper: bool,
        fired: Option<&str>,
        sets: &mut SampledSets,
    ) {
        let zero = self.num(0.0);
        for link in links {
            let key = (link.term, link.hedges.to_vec());
            if !sets.contains_key(&key) {
                let (lo, hi, span) = self.sample_set(k, link.term, link.hedges);
                let hi_name = self.table(&format!("set{k}_hi"), &hi[span.0..span.1]);
                let lo_name = if self.two() {
                    self.table(&format!("set{k}_lo"), &lo[span.0..span.1])
                } else {
                    hi_name.clone()
                };
                sets.insert(key.clone(), (lo_name, hi_name, span));
            }
            let (lo_name, hi_name, span) = sets[&key].clone();
            let (w_hi, w) = if self.two() {
                let w = if upper {
                    format!("wh_{}", link.rule)
                } else {
                    format!("wl_{}", link.rule)
                };
                (format!("wh_{}", link.rule), w)
            } else {
                (format!("w_{}", link.rule), format!("w_{}", link.rule))
            };
            self.body.if_(&format!("{w_hi} > {zero}"));
            if let Some(fired) = fired {
                self.body.set(fired, self.syntax.boolean(true));
            }
            if span.0 < span.1 {
                let set = if upper { hi_name } else { lo_name };
                self.body.for_("i", "0", &(span.1 - span.0).to_string());
                let a = format!("{agg}[{} + i]", span.0);
                let implied = self.tnorm(link.implication, &w, &format!("{set}[i]"));
                let v = self.snorm(aggregation, &a, &implied);
                self.body.set(&a, &v);
                self.body.close();
            }
            self.body.close();
        }
    }

    pub(super) fn mamdani_type1(
        &mut self,
        k: usize,
        links: &[Link<'_>],
        y: &str,
    ) -> Result<(), CodegenError> {
        if let Some(plan) = self.exact_plan(k, links) {
            self.mamdani_exact(k, links, &plan, y);
            return Ok(());
        }
        let output = &self.system.outputs()[k];
        let aggregation = output.aggregation.unwrap_or(SNorm::Maximum);
        let (grid, n) = self.grid(k);
        let agg = format!("agg{k}");
        let fired = format!("fired{k}");
        self.body.array(&agg, n, "0");
        self.body.flag(&fired, false);
        let mut sets = HashMap::new();
        self.aggregate(k, links, &agg, aggregation, true, Some(&fired), &mut sets);
        self.body.if_(&fired);
        let points = output.integration.points();
        match output.defuzzifier {
            Defuzzifier::Centroid => self.centroid(&grid, &agg, n, points, y),
            Defuzzifier::Bisector => self.bisector(points, &grid, &agg, n, y),
            Defuzzifier::MeanOfMaximum
            | Defuzzifier::SmallestOfMaximum
            | Defuzzifier::LargestOfMaximum => {
                self.maxima(output.defuzzifier, points, &grid, &agg, n, y)
            }
            other => {
                return Err(unsupported(format!(
                    "the defuzzifier {} (output '{}')",
                    other.name(),
                    output.name()
                )))
            }
        }
        self.body.close();
        Ok(())
    }

    /// `defuzz.rs`'s centroid: sums in eight lanes by sample index, combined pairwise (the
    /// trapezoid rule: the inner samples so, plus half of each end).
    pub(super) fn centroid(
        &mut self,
        grid: &str,
        agg: &str,
        n: usize,
        points: SamplePoints,
        y: &str,
    ) {
        let zero = self.num(0.0);
        let (area, moment) = (self.body.fresh("area"), self.body.fresh("moment"));
        self.body.array(&area, 8, "0");
        self.body.array(&moment, 8, "0");
        let (start, end) = if points == SamplePoints::Trapezoid && n >= 2 {
            (1, n - 1)
        } else {
            (0, n)
        };
        self.body.for_("i", &start.to_string(), &end.to_string());
        // Lane of a sample: its index from the first one summed, modulo 8.
        let lane = if start == 0 {
            "i % 8".to_string()
        } else {
            format!("(i - {start}) % 8")
        };
        self.body.set(
            &format!("{area}[{lane}]"),
            &format!("{area}[{lane}] + {agg}[i]"),
        );
        self.body.set(
            &format!("{moment}[{lane}]"),
            &format!("{moment}[{lane}] + {grid}[i] * {agg}[i]"),
        );
        self.body.close();
        let pairwise = |v: &str| {
            format!(
                "((({v}[0] + {v}[1]) + ({v}[2] + {v}[3])) + (({v}[4] + {v}[5]) + ({v}[6] + {v}[7])))"
            )
        };
        let (mut m, mut a) = (pairwise(&moment), pairwise(&area));
        if start == 1 {
            let half = self.num(0.5);
            let last = n - 1;
            a = format!("({a} + {half} * ({agg}[0] + {agg}[{last}]))");
            m = format!("({m} + {half} * ({grid}[0] * {agg}[0] + {grid}[{last}] * {agg}[{last}]))");
        }
        let (mv, av) = (self.body.fresh("m"), self.body.fresh("a"));
        self.body.let_(&mv, &m);
        self.body.let_(&av, &a);
        self.body.if_(&format!("{av} > {zero}"));
        self.body.set(y, &format!("{mv} / {av}"));
        self.body.close();
    }

    /// `defuzz.rs`'s bisector: MATLAB's first sample where the running sum reaches half
    /// the area (endpoint samples), fuzzylite's area grown from both ends (midpoints); NaN
    /// for an empty set.
    pub(super) fn bisector(
        &mut self,
        points: SamplePoints,
        grid: &str,
        agg: &str,
        n: usize,
        y: &str,
    ) {
        let zero = self.num(0.0);
        let total = self.body.fresh("total");
        self.body.var(&total, &self.num(-0.0));
        self.body.for_("i", "0", &n.to_string());
        self.body.set(&total, &format!("{total} + {agg}[i]"));
        self.body.close();
        self.body.if_(&format!("{total} > {zero}"));
        let last = n - 1;
        if points == SamplePoints::Midpoints {
            self.body.count("left", "0", true);
            self.body.count("right", "0", true);
            self.body.var("left_area", &zero);
            self.body.var("right_area", &zero);
            self.body.var("x_left", &format!("{grid}[0]"));
            self.body.var("x_right", &format!("{grid}[{last}]"));
            self.body.for_("i", "0", &n.to_string());
            self.body.if_("left_area <= right_area");
            self.body.set("x_left", &format!("{grid}[left]"));
            self.body
                .set("left_area", &format!("left_area + {agg}[left]"));
            self.body.set("left", "left + 1");
            self.body.else_if(self.syntax.boolean(true));
            self.body.set("x_right", &format!("{grid}[{last} - right]"));
            self.body
                .set("right_area", &format!("right_area + {agg}[{last} - right]"));
            self.body.set("right", "right + 1");
            self.body.close();
            self.body.close();
            self.body.set(
                y,
                "(left_area * x_right + right_area * x_left) / (left_area + right_area)",
            );
        } else {
            let half = self.num(0.5);
            self.body.var("running", &zero);
            self.body.set(y, &format!("{grid}[{last}]"));
            self.body.count("i", "0", true);
            self.body.while_(&format!("i < {n}"));
            self.body.set("running", &format!("running + {agg}[i]"));
            self.body.if_(&format!("running >= {half} * {total}"));
            self.body.set(y, &format!("{grid}[i]"));
            self.body.set("i", &n.to_string());
            self.body.else_if(self.syntax.boolean(true));
            self.body.set("i", "i + 1");
            self.body.close();
            self.body.close();
        }
        self.body.close();
    }

    /// `defuzz.rs`'s maxima: MATLAB's over every sample equal to the maximum, fuzzylite's
    /// first plateau with its tolerance 1e-6; NaN for an empty set.
    pub(super) fn maxima(
        &mut self,
        defuzzifier: Defuzzifier,
        points: SamplePoints,
        grid: &str,
        agg: &str,
        n: usize,
        y: &str,
    ) {
        let zero = self.num(0.0);
        let total = self.body.fresh("total");
        self.body.var(&total, &self.num(-0.0));
        self.body.for_("i", "0", &n.to_string());
        self.body.set(&total, &format!("{total} + {agg}[i]"));
        self.body.close();
        self.body.if_(&format!("{total} > {zero}"));
        if points == SamplePoints::Midpoints {
            let eps = self.num(1e-6);
            let one = self.num(1.0);
            self.body.var("y_max", &format!("(-{one})"));
            self.body.var("x_smallest", &format!("{grid}[0]"));
            self.body.var("x_largest", &format!("{grid}[{}]", n - 1));
            self.body.flag("same_plateau", false);
            self.body.for_("i", "0", &n.to_string());
            self.body.let_("x", &format!("{grid}[i]"));
            self.body.let_("g", &format!("{agg}[i]"));
            match defuzzifier {
                Defuzzifier::MeanOfMaximum => {
                    let abs = self.math("fabs", &["g - y_max"]);
                    self.body.if_(&format!("g > y_max + {eps}"));
                    self.body.set("y_max", "g");
                    self.body.set("x_smallest", "x");
                    self.body.set("x_largest", "x");
                    self.body.set("same_plateau", self.syntax.boolean(true));
                    self.body
                        .else_if(&format!("{abs} <= {eps} && same_plateau"));
                    self.body.set("x_largest", "x");
                    self.body.else_if(&format!("g < y_max - {eps}"));
                    self.body.set("same_plateau", self.syntax.boolean(false));
                    self.body.close();
                }
                Defuzzifier::SmallestOfMaximum => {
                    self.body.if_(&format!("g > y_max + {eps}"));
                    self.body.set("y_max", "g");
                    self.body.set("x_smallest", "x");
                    self.body.close();
                }
                _ => {
                    self.body.if_(&format!("g >= y_max - {eps}"));
                    // `f64::max`: the number when one is NaN.
                    let m = self.syntax.select(
                        "g != g",
                        "y_max",
                        &self.syntax.select(
                            "y_max != y_max",
                            "g",
                            &self.syntax.select("y_max > g", "y_max", "g"),
                        ),
                    );
                    self.body.set("y_max", &m);
                    self.body.set("x_largest", "x");
                    self.body.close();
                }
            }
            self.body.close();
            let value = match defuzzifier {
                Defuzzifier::MeanOfMaximum => {
                    format!("{} * (x_smallest + x_largest)", self.num(0.5))
                }
                Defuzzifier::SmallestOfMaximum => "x_smallest".to_string(),
                _ => "x_largest".to_string(),
            };
            self.body.set(y, &value);
        } else {
            // The maximum by f64::max from -inf (NaN grades skipped).
            self.body.var("y_max", &self.num(f64::NEG_INFINITY));
            self.body.for_("i", "0", &n.to_string());
            let g = format!("{agg}[i]");
            let m = self.syntax.select(
                &format!("{g} != {g}"),
                "y_max",
                &self.syntax.select(&format!("y_max > {g}"), "y_max", &g),
            );
            self.body.set("y_max", &m);
            self.body.close();
            match defuzzifier {
                Defuzzifier::MeanOfMaximum => {
                    self.body.var("sum", &zero);
                    self.body.count("count", "0", true);
                    self.body.for_("i", "0", &n.to_string());
                    self.body.if_(&format!("{agg}[i] == y_max"));
                    self.body.set("sum", &format!("sum + {grid}[i]"));
                    self.body.set("count", "count + 1");
                    self.body.close();
                    self.body.close();
                    let c = self.syntax.count_to_float("count", self.float);
                    self.body.set(y, &format!("sum / {c}"));
                }
                _ => {
                    let smallest = defuzzifier == Defuzzifier::SmallestOfMaximum;
                    self.body.var("best", &self.syntax.nan(self.float));
                    self.body.for_("i", "0", &n.to_string());
                    self.body.if_(&format!("{agg}[i] == y_max"));
                    let x = format!("{grid}[i]");
                    let (ax, ab) = (self.math("fabs", &[&x]), self.math("fabs", &["best"]));
                    let op = if smallest { "<" } else { ">" };
                    self.body.if_(&format!("best != best || {ax} {op} {ab}"));
                    self.body.set("best", &x);
                    self.body.close();
                    self.body.close();
                    self.body.close();
                    self.body.set(y, "best");
                }
            }
        }
        self.body.close();
    }

    /// IT2 Mamdani: the lower and upper aggregated sets on the grid, type-reduced with the
    /// grid as both ends' points.
    pub(super) fn mamdani_it2(
        &mut self,
        k: usize,
        links: &[Link<'_>],
        y: &str,
    ) -> Result<(), CodegenError> {
        let output = &self.system.outputs()[k];
        let aggregation = output.aggregation.unwrap_or(SNorm::Maximum);
        let reducer = output.reducer;
        let (grid, n) = self.grid(k);
        let (agg_lo, agg_hi) = (format!("agg_lo{k}"), format!("agg_hi{k}"));
        let fired = format!("fired{k}");
        self.body.array(&agg_lo, n, "0");
        self.body.array(&agg_hi, n, "0");
        self.body.flag(&fired, false);
        let mut sets = HashMap::new();
        self.aggregate(
            k,
            links,
            &agg_hi,
            aggregation,
            true,
            Some(&fired),
            &mut sets,
        );
        self.aggregate(k, links, &agg_lo, aggregation, false, None, &mut sets);
        self.body.if_(&fired);
        let n_s = n.to_string();
        self.reduce_sorted(
            reducer,
            [&grid, &agg_lo, &agg_hi],
            [&grid, &agg_lo, &agg_hi],
            &n_s,
            y,
        );
        self.body.close();
        Ok(())
    }
}
