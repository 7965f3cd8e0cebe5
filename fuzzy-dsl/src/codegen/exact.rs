//! Closed-form centroid and bisector of type-1 Mamdani outputs (`fuzzy_core::exact`): the
//! implied sets' pieces, their breakpoints sorted, and the aggregated set walked segment by
//! segment, in fixed-size arrays sized here.
//!
//! Which outputs take it mirrors `compile.rs`'s `exact_output`; the others keep their
//! sampled grid (the `fallback` resolution), as in the engine.

use super::*;

/// A Mamdani output the engine defuzzifies in closed form.
pub(super) struct ExactPlan {
    bisector: bool,
    /// Sum aggregation, else max.
    sum: bool,
    /// Strengths merged per term with max (every link has the same implication).
    group_by_term: bool,
    /// Vertices of each term's upper set, x non-decreasing.
    vertices: Vec<Vec<(f64, f64)>>,
}

impl<'a> Gen<'a> {
    /// Output `k`'s closed form, when the engine takes it (`compile.rs` `exact_output`):
    /// exact integration, centroid or bisector, max or sum aggregation, min or product
    /// implications, no hedges, every term a set with vertices.
    pub(super) fn exact_plan(&self, k: usize, links: &[Link<'_>]) -> Option<ExactPlan> {
        let output = &self.system.outputs()[k];
        if !matches!(output.integration, Integration::Exact { .. }) {
            return None;
        }
        let bisector = match output.defuzzifier {
            Defuzzifier::Centroid => false,
            Defuzzifier::Bisector => true,
            _ => return None,
        };
        let sum = match output.aggregation? {
            SNorm::Maximum => false,
            SNorm::UnboundedSum => true,
            _ => return None,
        };
        if links
            .iter()
            .any(|l| !matches!(l.implication, TNorm::Minimum | TNorm::Product))
            || links.iter().any(|l| !l.hedges.is_empty())
        {
            return None;
        }
        let mut vertices = Vec::new();
        for term in output.terms() {
            let OutputSet::Set(mf) = &term.set else {
                return None;
            };
            let v = mf.upper().vertices()?;
            if v.is_empty() {
                return None;
            }
            vertices.push(v);
        }
        let group_by_term = !sum
            && links
                .windows(2)
                .all(|pair| pair[0].implication == pair[1].implication);
        Some(ExactPlan {
            bisector,
            sum,
            group_by_term,
            vertices,
        })
    }

    /// `ExactOutput::defuzzify` into `y` (NaN when nothing fired).
    pub(super) fn mamdani_exact(
        &mut self,
        k: usize,
        links: &[Link<'_>],
        plan: &ExactPlan,
        y: &str,
    ) {
        let (min, max) = self.system.outputs()[k].range();
        let (lo, hi) = (self.num(min), self.num(max));
        let (zero, half) = (self.num(0.0), self.num(0.5));
        let n_terms = plan.vertices.len();
        // The vertex tables, and each term's range in them.
        let (mut vx, mut vy, mut starts, mut ends) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for v in &plan.vertices {
            starts.push(vx.len());
            vx.extend(v.iter().map(|p| p.0));
            vy.extend(v.iter().map(|p| p.1));
            ends.push(vx.len());
        }
        let vx = self.table(&format!("exact{k}_x"), &vx);
        let vy = self.table(&format!("exact{k}_y"), &vy);
        let ts = self.count_table(&format!("exact{k}_start"), &starts);
        let te = self.count_table(&format!("exact{k}_end"), &ends);
        // Sizes: a piece per term (grouped) or per link; each piece gives at most its
        // vertices and a clipping point per edge, plus both range ends.
        let n_pieces = if plan.group_by_term {
            n_terms
        } else {
            links.len()
        }
        .max(1);
        let max_vertices = plan.vertices.iter().map(Vec::len).max().unwrap_or(1);
        let n_points = 2 + n_pieces * 2 * max_vertices;
        let n_crossings = n_pieces * (n_pieces - 1) / 2 + 1;

        self.body.open("{");
        self.body.count_array("pt", n_pieces);
        self.body.array("pw", n_pieces, "0");
        self.body.count_array("pp", n_pieces);
        self.body.count("np", "0", true);
        let product = |t: TNorm| if t == TNorm::Product { "1" } else { "0" };
        if plan.group_by_term {
            // The strongest firing per term (max of strengths, then implication, is the
            // implication of the max for min and product).
            // Terms no link concludes stay at 0 and give no piece.
            let mut linked = vec![false; n_terms];
            for link in links {
                linked[link.term] = true;
            }
            for term in (0..n_terms).filter(|&t| linked[t]) {
                self.body.var(&format!("gx{term}"), &zero);
            }
            for link in links {
                let (g, w) = (format!("gx{}", link.term), format!("w_{}", link.rule));
                self.body.if_(&format!("{w} > {zero}"));
                let m = self.syntax.select(&format!("{w} > {g}"), &w, &g);
                self.body.set(&g, &m);
                self.body.close();
            }
            let flag = links.last().map_or("0", |l| product(l.implication));
            for term in (0..n_terms).filter(|&t| linked[t]) {
                let g = format!("gx{term}");
                self.body.if_(&format!("{g} > {zero}"));
                self.push_piece(&term.to_string(), &g, flag);
                self.body.close();
            }
        } else {
            for link in links {
                let w = format!("w_{}", link.rule);
                self.body.if_(&format!("{w} > {zero}"));
                self.push_piece(&link.term.to_string(), &w, product(link.implication));
                self.body.close();
            }
        }
        self.body.if_("np > 0");
        // Breakpoints inside the range: vertices and clipping points; then both ends.
        self.body.array("pts", n_points, "0");
        self.body.count("npts", "0", true);
        self.body.for_("p", "0", "np");
        self.body.count("s", &format!("{ts}[pt[p]]"), false);
        self.body.count("e", &format!("{te}[pt[p]]"), false);
        self.body.let_("w", "pw[p]");
        self.body.for_("v", "s", "e");
        self.push_point(&format!("{vx}[v]"), &lo, &hi);
        self.body.if_("pp[p] == 0 && v + 1 < e");
        self.body.let_("g0", &format!("{vy}[v]"));
        self.body.let_("g1", &format!("{vy}[v + 1]"));
        self.body.if_(&format!("(g0 - w) * (g1 - w) < {zero}"));
        self.body.let_(
            "xc",
            &format!("{vx}[v] + ((w - g0) * ({vx}[v + 1] - {vx}[v])) / (g1 - g0)"),
        );
        self.push_point("xc", &lo, &hi);
        self.body.close();
        self.body.close();
        self.body.close();
        self.body.close();
        self.body.set("pts[npts]", &lo);
        self.body.set("pts[npts + 1]", &hi);
        self.body.set("npts", "npts + 2");
        self.sort_total("pts", "npts");
        self.body.array("ps", n_pieces, "0");
        self.body.array("pe", n_pieces, "0");
        if !plan.sum {
            self.body.array("cr", n_crossings, "0");
        }
        let ends = [&vx, &vy, &ts, &te];
        if plan.bisector {
            self.body.var("total", &zero);
            self.segments(plan, ends, |e, [x0, f0, x1, f1]| {
                let h = e.num(0.5);
                e.set(
                    "total",
                    &format!("total + {h} * ({x1} - {x0}) * ({f0} + {f1})"),
                );
            });
            self.body.if_(&format!("total > {zero}"));
            self.body.let_("half", &format!("{half} * total"));
            self.body.var("running", &zero);
            self.body.var("found", &self.syntax.nan(self.float));
            self.partial_area_helper();
            self.segments(plan, ends, |e, [x0, f0, x1, f1]| {
                let (h, zero) = (e.num(0.5), e.num(0.0));
                e.if_("found != found");
                e.let_("area", &format!("{h} * ({x1} - {x0}) * ({f0} + {f1})"));
                e.if_(&format!("running + area >= half && area > {zero}"));
                e.set(
                    "found",
                    &format!("{x0} + partial_area(half - running, {x1} - {x0}, {f0}, {f1})"),
                );
                e.close();
                e.set("running", "running + area");
                e.close();
            });
            self.body.set(y, "found");
            self.body.close();
        } else {
            self.body.var("area", &zero);
            self.body.var("moment", &zero);
            self.segments(plan, ends, |e, [x0, f0, x1, f1]| {
                let (h, two, six) = (e.num(0.5), e.num(2.0), e.num(6.0));
                e.let_("h", &format!("{x1} - {x0}"));
                e.set("area", &format!("area + {h} * h * ({f0} + {f1})"));
                // The integral of x f(x) over the segment for linear f.
                e.set(
                    "moment",
                    &format!(
                        "moment + h / {six} * ({f0} * ({two} * {x0} + {x1}) + {f1} * ({x0} + {two} * {x1}))"
                    ),
                );
            });
            self.body.if_(&format!("area > {zero}"));
            self.body.set(y, "moment / area");
            self.body.close();
        }
        self.body.close();
        self.body.close();
    }

    /// Appends a piece: term, strength, product implication or not.
    fn push_piece(&mut self, term: &str, strength: &str, product: &str) {
        self.body.set("pt[np]", term);
        self.body.set("pw[np]", strength);
        self.body.set("pp[np]", product);
        self.body.set("np", "np + 1");
    }

    /// Appends `x` to the breakpoints when strictly inside the range.
    fn push_point(&mut self, x: &str, lo: &str, hi: &str) {
        self.body.if_(&format!("{x} > {lo} && {x} < {hi}"));
        self.body.set("pts[npts]", x);
        self.body.set("npts", "npts + 1");
        self.body.close();
    }

    /// Insertion sort of `array[..n]` in `f64::total_cmp`'s order (the values are never
    /// NaN; of two zeros, -0 first).
    fn sort_total(&mut self, array: &str, n: &str) {
        self.body.for_("si", "1", n);
        self.body.let_("sv", &format!("{array}[si]"));
        self.body.count("sj", "si", true);
        let (neg_v, neg_u) = (
            self.syntax.sign_negative("sv"),
            self.syntax.sign_negative(&format!("{array}[sj - 1]")),
        );
        self.body.while_(&format!(
            "sj > 0 && (sv < {array}[sj - 1] || (sv == {array}[sj - 1] && {neg_v} && !{neg_u}))"
        ));
        self.body
            .set(&format!("{array}[sj]"), &format!("{array}[sj - 1]"));
        self.body.set("sj", "sj - 1");
        self.body.close();
        self.body.set(&format!("{array}[sj]"), "sv");
        self.body.close();
    }

    /// `ExactOutput::for_each_segment`: calls `visit` with the names of `(x0, f0, x1, f1)`
    /// of every segment on which the aggregated set is linear, left to right.
    fn segments(
        &mut self,
        plan: &ExactPlan,
        [vx, vy, ts, te]: [&String; 4],
        visit: impl Fn(&mut Emitter<'_>, [&str; 4]),
    ) {
        let (zero, half) = (self.num(0.0), self.num(0.5));
        self.body.for_("i", "0", "npts - 1");
        self.body.let_("a", "pts[i]");
        self.body.let_("b", "pts[i + 1]");
        self.body.if_("b > a");
        // Each piece is one line on (a, b), found from the midpoint (`piece_line`).
        self.body.let_("mid", &format!("{half} * (a + b)"));
        self.body.for_("p", "0", "np");
        self.body.count("s", &format!("{ts}[pt[p]]"), false);
        self.body.count("last", &format!("{te}[pt[p]] - 1"), false);
        self.body.let_("w", "pw[p]");
        self.body.var("ya", &format!("{vy}[last]"));
        self.body.var("yb", &format!("{vy}[last]"));
        self.body.if_(&format!("mid < {vx}[s]"));
        self.body.set("ya", &format!("{vy}[s]"));
        self.body.set("yb", &format!("{vy}[s]"));
        self.body.else_if(&format!("mid < {vx}[last]"));
        // The segment holding mid: vx[kk] <= mid < vx[kk + 1] (the engine's
        // partition_point, over non-decreasing x).
        self.body.count("kk", "s", true);
        self.body.while_(&format!("{vx}[kk + 1] <= mid"));
        self.body.set("kk", "kk + 1");
        self.body.close();
        self.body.let_(
            "slope",
            &format!("({vy}[kk + 1] - {vy}[kk]) / ({vx}[kk + 1] - {vx}[kk])"),
        );
        self.body
            .set("ya", &format!("{vy}[kk] + slope * (a - {vx}[kk])"));
        self.body
            .set("yb", &format!("{vy}[kk] + slope * (b - {vx}[kk])"));
        self.body.close();
        self.body.if_("pp[p] != 0");
        self.body.set("ps[p]", "w * ya");
        self.body.set("pe[p]", "w * yb");
        self.body.else_if(&format!("{half} * (ya + yb) <= w"));
        self.body.set("ps[p]", "ya");
        self.body.set("pe[p]", "yb");
        self.body.else_if(self.syntax.boolean(true));
        self.body.set("ps[p]", "w");
        self.body.set("pe[p]", "w");
        self.body.close();
        self.body.close();
        // `max` of the engine's folds from 0: the larger, never NaN here.
        let max = |s: &dyn Syntax, acc: &str, v: &str| s.select(&format!("{v} > {acc}"), v, acc);
        if plan.sum {
            // `Iterator::sum` of f64 starts at -0.
            let neg_zero = self.num(-0.0);
            self.body.var("fa", &neg_zero);
            self.body.var("fb", &neg_zero);
            self.body.for_("p", "0", "np");
            self.body.set("fa", "fa + ps[p]");
            self.body.set("fb", "fb + pe[p]");
            self.body.close();
            visit(&mut self.body, ["a", "fa", "b", "fb"]);
        } else {
            // Where two pieces cross, sorted; the upper envelope is linear between.
            self.body.count("nc", "0", true);
            self.body.for_("p", "0", "np");
            self.body.for_("q", "p + 1", "np");
            self.body.let_("da", "ps[p] - ps[q]");
            self.body.let_("db", "pe[p] - pe[q]");
            self.body.if_(&format!("da * db < {zero}"));
            self.body.set("cr[nc]", "a + ((b - a) * da) / (da - db)");
            self.body.set("nc", "nc + 1");
            self.body.close();
            self.body.close();
            self.body.close();
            self.sort_total("cr", "nc");
            // Names apart from the inputs' `x0`, `x1`, ...
            self.body.var("xl", "a");
            self.body.var("fl", &zero);
            self.body.for_("p", "0", "np");
            let m = max(self.syntax, "fl", "ps[p]");
            self.body.set("fl", &m);
            self.body.close();
            self.body.for_("c", "0", "nc + 1");
            let xr = self.syntax.select("c < nc", "cr[c]", "b");
            self.body.let_("xr", &xr);
            self.body.var("fr", &zero);
            self.body.if_("xr == b");
            self.body.for_("p", "0", "np");
            let m = max(self.syntax, "fr", "pe[p]");
            self.body.set("fr", &m);
            self.body.close();
            self.body.else_if(self.syntax.boolean(true));
            self.body.let_("t", "(xr - a) / (b - a)");
            self.body.for_("p", "0", "np");
            let m = max(self.syntax, "fr", "ps[p] + (pe[p] - ps[p]) * t");
            self.body.set("fr", &m);
            self.body.close();
            self.body.close();
            self.body.if_("xr > xl");
            visit(&mut self.body, ["xl", "fl", "xr", "fr"]);
            self.body.close();
            self.body.set("xl", "xr");
            self.body.set("fl", "fr");
            self.body.close();
        }
        self.body.close();
        self.body.close();
    }

    /// `solve_partial_area`: the t in [0, h] where the area under the line from f0 to f1
    /// reaches `target`.
    fn partial_area_helper(&mut self) {
        let sqrt = self.math("sqrt", &["d"]);
        self.helper("partial_area", |e| {
            let open = e.syntax.helper_open(
                "partial_area",
                &[
                    Param::Scalar("target"),
                    Param::Scalar("h"),
                    Param::Scalar("f0"),
                    Param::Scalar("f1"),
                ],
                false,
                e.float,
            );
            e.open(&open);
            let (zero, two) = (e.num(0.0), e.num(2.0));
            e.let_("k", "(f1 - f0) / h");
            e.var("d", &format!("f0 * f0 + {two} * k * target"));
            // `f64::max(d, 0)`: 0 for NaN.
            let d = e.select(&format!("d > {zero}"), "d", &zero);
            e.set("d", &d);
            e.let_("denominator", &format!("f0 + {sqrt}"));
            e.if_(&format!("denominator > {zero}"));
            e.var("t", &format!("{two} * target / denominator"));
            e.if_(&format!("t < {zero}"));
            e.set("t", &zero);
            e.close();
            e.if_("t > h");
            e.set("t", "h");
            e.close();
            e.ret("t");
            e.close();
            e.ret("h");
            e.close();
        });
    }

    /// A file-scope table of counts; returns its name.
    fn count_table(&mut self, prefix: &str, values: &[usize]) -> String {
        self.n_tables += 1;
        let name = format!("{prefix}_{}", self.n_tables).to_ascii_uppercase();
        self.tables
            .push_str(&self.syntax.count_table(&name, values));
        self.tables.push('\n');
        name
    }
}
