//! Centre-of-sets type reduction of IT2 Sugeno outputs (`infer.rs` `center_of_sets`):
//! the points, their sort orders laid out at generation time, and the gathered ends.

use super::*;

impl<'a> Gen<'a> {
    /// Centre-of-sets type reduction of an IT2 Sugeno output (`infer.rs`
    /// `center_of_sets`).
    pub(super) fn center_of_sets(
        &mut self,
        k: usize,
        links: &[Link<'_>],
        y: &str,
    ) -> Result<(), CodegenError> {
        let output = &self.system.outputs()[k];
        let reducer = output.reducer;
        let zero = self.num(0.0);
        let terms = output.terms();
        let grouped = output.aggregation;
        let n = if grouped.is_some() {
            terms.len()
        } else {
            links.len()
        };
        if n == 0 {
            return Ok(());
        }
        let (c_lo, c_hi, w_lo, w_hi) = (
            format!("c_lo{k}"),
            format!("c_hi{k}"),
            format!("p_lo{k}"),
            format!("p_hi{k}"),
        );
        // Consequent intervals of the terms (constants, linear, interval linear, formulas).
        let consequent = |g: &mut Gen<'_>, term: usize| -> Result<(String, String), CodegenError> {
            Ok(match &terms[term].set {
                OutputSet::Constant(c) => (g.num(c.lower), g.num(c.upper)),
                OutputSet::Linear(l) => {
                    let v = g.body.fresh("lin");
                    let e = g.linear(l);
                    g.body.let_(&v, &e);
                    (v.clone(), v)
                }
                OutputSet::IntervalLinear(il) => {
                    let (a, b) = (g.body.fresh("ila"), g.body.fresh("ilb"));
                    let (ea, eb) = (g.linear(&il.lower), g.linear(&il.upper));
                    g.body.let_(&a, &ea);
                    g.body.let_(&b, &eb);
                    // `IntervalLinear::eval`: swapped where the functions cross.
                    (
                        g.syntax.select(&format!("{b} < {a}"), &b, &a),
                        g.syntax.select(&format!("{b} < {a}"), &a, &b),
                    )
                }
                OutputSet::Formula(f) => {
                    // IT2 formulas never read the firing degree (checked when built).
                    let v = g.body.fresh("fx");
                    let nan = g.syntax.nan(g.float);
                    let e = g.formula(f, k, &nan);
                    g.body.let_(&v, &e);
                    (v.clone(), v)
                }
                _ => return Err(unsupported("this consequent in a centre-of-sets output")),
            })
        };
        // A link's strength after its hedges, unless its rule did not fire.
        let strength = |g: &mut Gen<'_>, link: &Link<'_>| -> (String, String) {
            let (wl, wh) = (format!("wl_{}", link.rule), format!("wh_{}", link.rule));
            if link.hedges.is_empty() {
                return (wl, wh);
            }
            let (hl, hh) = g.hedges_interval(link.hedges, &wl, &wh);
            let (l, h) = (g.body.fresh("hl"), g.body.fresh("hh"));
            let cond = format!("{wh} > {}", g.num(0.0));
            let sl = g.syntax.select(&cond, &hl, &wl);
            let sh = g.syntax.select(&cond, &hh, &wh);
            g.body.let_(&l, &sl);
            g.body.let_(&h, &sh);
            (l, h)
        };
        if grouped.is_none() && reducer.is_point() {
            // The point reducers' sums in point order, taken as each point is made: no
            // arrays. `unsorted_y` checks `sum hi > 0`, which fails exactly where no upper
            // strength is positive, so the engine's test before it changes nothing.
            let sums: Vec<String> = (0..4).map(|_| self.body.fresh("sum")).collect();
            for s in &sums {
                self.body.var(s, &zero);
            }
            let half = self.num(0.5);
            let lbmm = matches!(reducer, TypeReducer::Lbmm { .. });
            for link in links {
                let (l, h) = consequent(self, link.term)?;
                let (wl, wh) = strength(self, link);
                if lbmm {
                    self.body
                        .set(&sums[0], &format!("{} + {wl} * {l}", sums[0]));
                    self.body.set(&sums[1], &format!("{} + {wl}", sums[1]));
                    self.body
                        .set(&sums[2], &format!("{} + {wh} * {h}", sums[2]));
                    self.body.set(&sums[3], &format!("{} + {wh}", sums[3]));
                } else {
                    let m = self.body.fresh("mid");
                    self.body.let_(&m, &format!("{half} * ({l} + {h})"));
                    self.body
                        .set(&sums[0], &format!("{} + {wl} * {m}", sums[0]));
                    self.body.set(&sums[1], &format!("{} + {wl}", sums[1]));
                    self.body
                        .set(&sums[2], &format!("{} + {wh} * {m}", sums[2]));
                    self.body.set(&sums[3], &format!("{} + {wh}", sums[3]));
                }
            }
            self.point_of_sums(reducer, &sums, y, false);
            return Ok(());
        }
        let constants: Option<Vec<(f64, f64)>> = if grouped.is_some() {
            terms.iter().map(|t| constant_of(&t.set)).collect()
        } else {
            links
                .iter()
                .map(|l| constant_of(&terms[l.term].set))
                .collect()
        };
        if let (Some(cs), false) = (constants, reducer.is_point()) {
            // Constant consequents under a sorting reducer: the sort orders and the
            // consequents in them are laid out here (`cos_orders`, a stable sort by total
            // order), and each point's strengths go straight into the gathered ends in that
            // order (`gather`), with no arrays of consequents or of strengths by rule.
            let points: Vec<(String, String)> = if let Some(s) = grouped {
                self.body.array(&w_lo, n, "0");
                self.body.array(&w_hi, n, "0");
                for link in links {
                    let (l, h) = strength(self, link);
                    let t = link.term;
                    let vl = self.snorm(s, &format!("{w_lo}[{t}]"), &l);
                    let vh = self.snorm(s, &format!("{w_hi}[{t}]"), &h);
                    self.body.set(&format!("{w_lo}[{t}]"), &vl);
                    self.body.set(&format!("{w_hi}[{t}]"), &vh);
                }
                (0..n)
                    .map(|t| (format!("{w_lo}[{t}]"), format!("{w_hi}[{t}]")))
                    .collect()
            } else {
                links.iter().map(|link| strength(self, link)).collect()
            };
            self.gather_constant(k, &cs, &points, reducer, y);
            return Ok(());
        }
        for name in [&c_lo, &c_hi, &w_lo, &w_hi] {
            self.body.array(name, n, "0");
        }
        if let Some(s) = grouped {
            for (i, link) in links.iter().enumerate() {
                let _ = i;
                let (l, h) = strength(self, link);
                let t = link.term;
                let vl = self.snorm(s, &format!("{w_lo}[{t}]"), &l);
                let vh = self.snorm(s, &format!("{w_hi}[{t}]"), &h);
                self.body.set(&format!("{w_lo}[{t}]"), &vl);
                self.body.set(&format!("{w_hi}[{t}]"), &vh);
            }
            for term in 0..terms.len() {
                let (l, h) = consequent(self, term)?;
                self.body.set(&format!("{c_lo}[{term}]"), &l);
                self.body.set(&format!("{c_hi}[{term}]"), &h);
            }
        } else {
            for (point, link) in links.iter().enumerate() {
                let (l, h) = consequent(self, link.term)?;
                self.body.set(&format!("{c_lo}[{point}]"), &l);
                self.body.set(&format!("{c_hi}[{point}]"), &h);
                let (wl, wh) = strength(self, link);
                self.body.set(&format!("{w_lo}[{point}]"), &wl);
                self.body.set(&format!("{w_hi}[{point}]"), &wh);
            }
        }
        // Nothing fired: NaN (the no-fire policy follows).
        let any = self.body.fresh("any_fired");
        self.body.flag(&any, false);
        self.body.for_("i", "0", &n.to_string());
        self.body.if_(&format!("{w_hi}[i] > {zero}"));
        self.body.set(&any, self.syntax.boolean(true));
        self.body.close();
        self.body.close();
        self.body.if_(&any);
        let n_s = n.to_string();
        match reducer {
            TypeReducer::NieTan | TypeReducer::Bmm { .. } => {
                // `unsorted_sums`, in point order.
                let half = self.num(0.5);
                let sums: Vec<String> = (0..4).map(|_| self.body.fresh("sum")).collect();
                for s in &sums {
                    self.body.var(s, &zero);
                }
                self.body.for_("i", "0", &n_s);
                self.body
                    .let_("m", &format!("{half} * ({c_lo}[i] + {c_hi}[i])"));
                self.body
                    .set(&sums[0], &format!("{} + {w_lo}[i] * m", sums[0]));
                self.body.set(&sums[1], &format!("{} + {w_lo}[i]", sums[1]));
                self.body
                    .set(&sums[2], &format!("{} + {w_hi}[i] * m", sums[2]));
                self.body.set(&sums[3], &format!("{} + {w_hi}[i]", sums[3]));
                self.body.close();
                self.point_of_sums(reducer, &sums, y, false);
            }
            TypeReducer::Lbmm { .. } => {
                let sums: Vec<String> = (0..4).map(|_| self.body.fresh("sum")).collect();
                for s in &sums {
                    self.body.var(s, &zero);
                }
                self.body.for_("i", "0", &n_s);
                self.body
                    .set(&sums[0], &format!("{} + {w_lo}[i] * {c_lo}[i]", sums[0]));
                self.body.set(&sums[1], &format!("{} + {w_lo}[i]", sums[1]));
                self.body
                    .set(&sums[2], &format!("{} + {w_hi}[i] * {c_hi}[i]", sums[2]));
                self.body.set(&sums[3], &format!("{} + {w_hi}[i]", sums[3]));
                self.body.close();
                self.point_of_sums(reducer, &sums, y, false);
            }
            _ => {
                // Input-dependent consequents: an insertion sort per call (the engine's
                // `sort_indices`).
                let (ol, or) = (format!("order_l{k}"), format!("order_r{k}"));
                self.sort_helper();
                self.body.count_array(&ol.to_ascii_uppercase(), n);
                self.body.count_array(&or.to_ascii_uppercase(), n);
                let sort = |g: &Gen<'_>, idx: &str, keys: &str| match g.lang {
                    Lang::C => format!("sort_indices({idx}, {keys}, {n});"),
                    Lang::Rust => format!("sort_indices(&mut {idx}, &{keys}, {n});"),
                };
                let (a, b) = (
                    sort(self, &ol.to_ascii_uppercase(), &c_lo),
                    sort(self, &or.to_ascii_uppercase(), &c_hi),
                );
                self.body.line(&a);
                self.body.line(&b);
                // `gather`: the points in each order, unfired ones left out.
                let names: Vec<String> = ["lc", "llo", "lhi", "rc", "rlo", "rhi"]
                    .iter()
                    .map(|p| format!("{p}{k}"))
                    .collect();
                for name in &names {
                    self.body.array(name, n, "0");
                }
                let m = format!("m{k}");
                for (side, (order, c)) in [
                    (ol.to_ascii_uppercase(), &c_lo),
                    (or.to_ascii_uppercase(), &c_hi),
                ]
                .iter()
                .enumerate()
                {
                    let count = if side == 0 {
                        m.clone()
                    } else {
                        format!("m{k}_r")
                    };
                    self.body.count(&count, "0", true);
                    self.body.for_("j", "0", &n_s);
                    self.body.count("p", &format!("{order}[j]"), false);
                    let keep = if reducer.ignores_unfired() {
                        format!("{w_hi}[p] != {zero}")
                    } else {
                        self.syntax.boolean(true).to_string()
                    };
                    self.body.if_(&keep);
                    let base = side * 3;
                    self.body
                        .set(&format!("{}[{count}]", names[base]), &format!("{c}[p]"));
                    self.body.set(
                        &format!("{}[{count}]", names[base + 1]),
                        &format!("{w_lo}[p]"),
                    );
                    self.body.set(
                        &format!("{}[{count}]", names[base + 2]),
                        &format!("{w_hi}[p]"),
                    );
                    self.body.set(&count, &format!("{count} + 1"));
                    self.body.close();
                    self.body.close();
                }
                self.reduce_sorted(
                    reducer,
                    [&names[0], &names[1], &names[2]],
                    [&names[3], &names[4], &names[5]],
                    &m,
                    y,
                );
            }
        }
        self.body.close();
        Ok(())
    }

    /// `gather` for constant consequents, in the orders laid out here: each point's
    /// strengths are stored at its place in each end's order, and the consequents in that
    /// order are a table; unfired points are then left out in place, unless the reducer
    /// reads them (Wu-Mendel, which reads the table itself). Crisp consequents sort alike
    /// at both ends and share one gathered end. Then the reducer, under the engine's test
    /// that some upper strength is positive.
    fn gather_constant(
        &mut self,
        k: usize,
        cs: &[(f64, f64)],
        points: &[(String, String)],
        reducer: TypeReducer,
        y: &str,
    ) {
        let n = cs.len();
        let zero = self.num(0.0);
        let order = |end: usize| -> Vec<usize> {
            let pick = |c: (f64, f64)| if end == 0 { c.0 } else { c.1 };
            let mut o: Vec<usize> = (0..n).collect();
            o.sort_by(|&a, &b| pick(cs[a]).total_cmp(&pick(cs[b])));
            o
        };
        let (left, right) = (order(0), order(1));
        let crisp = left == right && cs.iter().all(|c| c.0.to_bits() == c.1.to_bits());
        let compact = reducer.ignores_unfired();
        let any = self.body.fresh("any_fired");
        self.body.flag(&any, false);
        let mut ends: Vec<[String; 3]> = Vec::new();
        let mut count = String::new();
        let sides: Vec<(Vec<usize>, usize)> = if crisp {
            vec![(left, 0)]
        } else {
            vec![(left, 0), (right, 1)]
        };
        for (side, (order, end)) in sides.iter().enumerate() {
            let tag = if *end == 0 { "l" } else { "r" };
            let consequents: Vec<f64> = order
                .iter()
                .map(|&p| if *end == 0 { cs[p].0 } else { cs[p].1 })
                .collect();
            let table = self.table(&format!("{tag}c{k}"), &consequents);
            let (lo, hi) = (format!("{tag}lo{k}"), format!("{tag}hi{k}"));
            self.body.array(&lo, n, "0");
            self.body.array(&hi, n, "0");
            for (j, &p) in order.iter().enumerate() {
                let (pl, ph) = &points[p];
                self.body.set(&format!("{lo}[{j}]"), pl);
                self.body.set(&format!("{hi}[{j}]"), ph);
            }
            let m = format!("m{k}{tag}");
            if compact {
                let c = format!("{tag}c{k}");
                self.body.array(&c, n, "0");
                self.body.count(&m, "0", true);
                self.body.for_("j", "0", &n.to_string());
                self.body.if_(&format!("{hi}[j] != {zero}"));
                if side == 0 {
                    self.body.set(&any, &format!("{any} || {hi}[j] > {zero}"));
                }
                // In place: `m <= j`, so no point is overwritten before it is read.
                self.body.set(&format!("{c}[{m}]"), &format!("{table}[j]"));
                self.body.set(&format!("{lo}[{m}]"), &format!("{lo}[j]"));
                self.body.set(&format!("{hi}[{m}]"), &format!("{hi}[j]"));
                self.body.set(&m, &format!("{m} + 1"));
                self.body.close();
                self.body.close();
                ends.push([c, lo, hi]);
            } else {
                if side == 0 {
                    self.body.count(&m, &n.to_string(), false);
                    self.body.for_("j", "0", &n.to_string());
                    self.body.if_(&format!("{hi}[j] > {zero}"));
                    self.body.set(&any, self.syntax.boolean(true));
                    self.body.close();
                    self.body.close();
                }
                ends.push([table, lo, hi]);
            }
            if side == 0 {
                count = m;
            }
        }
        self.body.if_(&any);
        let (l, r) = (&ends[0], &ends[ends.len() - 1]);
        self.reduce_sorted(
            reducer,
            [&l[0], &l[1], &l[2]],
            [&r[0], &r[1], &r[2]],
            &count,
            y,
        );
        self.body.close();
    }
}

/// The constant interval of a consequent, if it is one.
pub(super) fn constant_of(set: &OutputSet) -> Option<(f64, f64)> {
    match set {
        OutputSet::Constant(c) => Some((c.lower, c.upper)),
        _ => None,
    }
}
