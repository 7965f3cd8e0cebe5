//! The type reducers (`fuzzy_core::reduce`) as helper functions over sorted points, each
//! in the engine's arithmetic order.

use super::*;

impl<'a> Gen<'a> {
    /// The point reducers from their sums `(sum lo c, sum lo, sum hi c, sum hi)`
    /// (`nie_tan_of`, `bmm_of`). `finite`: the sums are never NaN (finite constant
    /// consequents, strengths never NaN), so that the lower end's mean is NaN exactly where
    /// its sum is not positive.
    pub(super) fn point_of_sums(
        &mut self,
        reducer: TypeReducer,
        sums: &[String],
        y: &str,
        finite: bool,
    ) {
        let (zero, nan) = (self.num(0.0), self.syntax.nan(self.float));
        let (lo_c, lo_sum, hi_c, hi_sum) = (&sums[0], &sums[1], &sums[2], &sums[3]);
        match reducer {
            // Divisions by a selected NaN where the engine returns NaN, rather than a branch
            // around them: a compiler may not make a division conditional (it could trap).
            TypeReducer::NieTan => {
                let den = self.syntax.select(
                    &format!("{hi_sum} > {zero}"),
                    &format!("{lo_sum} + {hi_sum}"),
                    &nan,
                );
                self.body.set(y, &format!("({lo_c} + {hi_c}) / {den}"));
            }
            TypeReducer::Bmm { m, n } | TypeReducer::Lbmm { m, n } => {
                let upper = self.body.fresh("upper");
                let hi_den = self.syntax.select(
                    &format!("{hi_sum} > {zero} && {lo_sum} == {lo_sum}"),
                    hi_sum,
                    &nan,
                );
                self.body.let_(&upper, &format!("{hi_c} / {hi_den}"));
                if finite {
                    // The lower end's mean, or the upper end's where that is NaN: the lower
                    // sums are read outside any select, so a compiler does not move them
                    // into one (where it would not vectorize them).
                    let lower = self.body.fresh("lower");
                    let lo_den = self
                        .syntax
                        .select(&format!("{lo_sum} > {zero}"), lo_sum, &nan);
                    self.body.let_(&lower, &format!("{lo_c} / {lo_den}"));
                    let pick = self
                        .syntax
                        .select(&format!("{lower} == {lower}"), &lower, &upper);
                    self.body.set(
                        y,
                        &format!("{} * {pick} + {} * {upper}", self.num(m), self.num(n)),
                    );
                    return;
                }
                // The lower end's mean where its sum is positive, else the upper end's: one
                // division of selected operands.
                let lower = self.body.fresh("lower");
                let (num, den) = (self.body.fresh("num"), self.body.fresh("den"));
                let has_lower = format!("{lo_sum} > {zero}");
                let sel = self.syntax.select(&has_lower, lo_c, hi_c);
                self.body.let_(&num, &sel);
                let sel = self.syntax.select(&has_lower, lo_sum, &hi_den);
                self.body.let_(&den, &sel);
                self.body.let_(&lower, &format!("{num} / {den}"));
                let pick = lower;
                self.body.set(
                    y,
                    &format!("{} * {pick} + {} * {upper}", self.num(m), self.num(n)),
                );
            }
            _ => {}
        }
    }

    /// A reducer on sorted points: `left`, `right` = (c, lo, hi) arrays with `n` points
    /// (`TypeReducer::reduce_into`). Interval reducers call one helper per end and take the
    /// midpoint (`interval`: NaN at either end is NaN); point reducers sum both ends.
    pub(super) fn reduce_sorted(
        &mut self,
        reducer: TypeReducer,
        left: [&str; 3],
        right: [&str; 3],
        n: &str,
        y: &str,
    ) {
        let zero = self.num(0.0);
        if reducer.gives_interval() {
            let (fl, fr) = self.interval_helpers(reducer);
            let args = |g: &Gen<'_>, side: [&str; 3]| -> String {
                side.iter()
                    .map(|a| g.syntax.slice_arg(a))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let (yl, yr) = (self.body.fresh("y_l"), self.body.fresh("y_r"));
            let (la, ra) = (args(self, left), args(self, right));
            self.body.let_(&yl, &format!("{fl}({la}, {n})"));
            self.body.let_(&yr, &format!("{fr}({ra}, {n})"));
            self.body.if_(&format!("{yl} == {yl} && {yr} == {yr}"));
            self.body
                .set(y, &format!("{} * ({yl} + {yr})", self.num(0.5)));
            self.body.close();
            return;
        }
        // `midpoint_sums` over both sorted ends (LBMM: the lower grades with the left ends,
        // the upper ones with the right ends).
        let sums: Vec<String> = (0..4).map(|_| self.body.fresh("sum")).collect();
        for s in &sums {
            self.body.var(s, &zero);
        }
        let [lc, llo, lhi] = left;
        let [rc, rlo, rhi] = right;
        let lbmm = matches!(reducer, TypeReducer::Lbmm { .. });
        self.body.for_("i", "0", n);
        self.body
            .set(&sums[0], &format!("{} + {llo}[i] * {lc}[i]", sums[0]));
        if lbmm {
            self.body.set(&sums[1], &format!("{} + {llo}[i]", sums[1]));
        } else {
            self.body
                .set(&sums[2], &format!("{} + {lhi}[i] * {lc}[i]", sums[2]));
        }
        self.body.close();
        self.body.for_("i", "0", n);
        if lbmm {
            self.body
                .set(&sums[2], &format!("{} + {rhi}[i] * {rc}[i]", sums[2]));
            self.body.set(&sums[3], &format!("{} + {rhi}[i]", sums[3]));
        } else {
            self.body
                .set(&sums[0], &format!("{} + {rlo}[i] * {rc}[i]", sums[0]));
            self.body
                .set(&sums[2], &format!("{} + {rhi}[i] * {rc}[i]", sums[2]));
            self.body.set(&sums[1], &format!("{} + {rlo}[i]", sums[1]));
            self.body.set(&sums[3], &format!("{} + {rhi}[i]", sums[3]));
        }
        self.body.close();
        if !lbmm {
            let half = self.num(0.5);
            self.body.set(&sums[0], &format!("{half} * {}", sums[0]));
            self.body.set(&sums[2], &format!("{half} * {}", sums[2]));
        }
        self.point_of_sums(reducer, &sums, y, false);
    }

    pub(super) fn sort_helper(&mut self) {
        let t = self.syntax.float_type(self.float);
        let text = match self.lang {
            Lang::C => format!(
                "/* Sorts idx (0..n) by keys, ascending, stably: infer.rs `sort_indices`. */\n\
                 static void sort_indices(size_t *idx, const {t} *keys, size_t n) {{\n    \
                 for (size_t i = 0; i < n; i++) idx[i] = i;\n    \
                 for (size_t i = 1; i < n; i++) {{\n        \
                 size_t current = idx[i];\n        {t} key = keys[current];\n        \
                 size_t j = i;\n        \
                 while (j > 0 && keys[idx[j - 1]] > key) {{ idx[j] = idx[j - 1]; j--; }}\n        \
                 idx[j] = current;\n    }}\n}}\n\n"
            ),
            Lang::Rust => format!(
                "/// Sorts `idx` (0..n) by `keys`, ascending, stably: infer.rs `sort_indices`.\n\
                 fn sort_indices(idx: &mut [usize], keys: &[{t}], n: usize) {{\n    \
                 for i in 0..n {{ idx[i] = i; }}\n    \
                 for i in 1..n {{\n        \
                 let current = idx[i];\n        let key = keys[current];\n        \
                 let mut j = i;\n        \
                 while j > 0 && keys[idx[j - 1]] > key {{ idx[j] = idx[j - 1]; j -= 1; }}\n        \
                 idx[j] = current;\n    }}\n}}\n\n"
            ),
        };
        if !self.helpers.iter().any(|(n, _)| n == "sort_indices") {
            self.helpers.push(("sort_indices".to_string(), text));
        }
    }

    /// Writes the helpers of an interval reducer's two ends and returns their names: each
    /// `(c, lo, hi, n) -> y`, the engine's function for that end (`reduce.rs`
    /// `reduce_into`), operation for operation. WEKM on discrete points is EKM there too.
    fn interval_helpers(&mut self, reducer: TypeReducer) -> (&'static str, &'static str) {
        match reducer {
            TypeReducer::Exact => {
                self.exact_helpers(Exact::Plain);
                ("exact_left", "exact_right")
            }
            TypeReducer::KarnikMendel => {
                self.km_helpers();
                ("km_left", "km_right")
            }
            TypeReducer::Ekm | TypeReducer::Wekm => {
                self.ekm_helpers();
                ("ekm_left", "ekm_right")
            }
            TypeReducer::Iasc => {
                self.iasc_helpers();
                ("iasc_left", "iasc_right")
            }
            TypeReducer::Eiasc => {
                self.eiasc_helpers();
                ("eiasc_left", "eiasc_right")
            }
            TypeReducer::Eods => {
                self.eods_helpers();
                ("eods_left", "eods_right")
            }
            TypeReducer::Direct => {
                self.direct_helpers();
                ("direct_left", "direct_right")
            }
            _ => {
                self.wu_mendel_helpers();
                ("wm_left", "wm_right")
            }
        }
    }

    /// A helper `name(c, lo, hi, n[, k])` returning a number, its body written by `build`.
    fn side_helper(&mut self, name: &str, from: bool, build: impl FnOnce(&mut Emitter<'_>)) {
        self.helper(name, |e| {
            let mut params = vec![
                Param::Slice("c"),
                Param::Slice("lo"),
                Param::Slice("hi"),
                Param::Count("n"),
            ];
            if from {
                params.push(Param::Count("k"));
            }
            let open = e.syntax.helper_open(name, &params, false, e.float);
            e.open(&open);
            build(e);
            e.close();
        });
    }

    /// `exact_left`, `exact_right` (reduce/exact.rs), or EKM's fallbacks
    /// `exact_left_weighted`, `exact_right_weighted` with unit weights (reduce/km.rs), which
    /// do not try the all-lower (left) and all-upper (right) vertices.
    fn exact_helpers(&mut self, which: Exact) {
        let vertices = which == Exact::Plain;
        for left in [true, false] {
            let name = which.name(left);
            self.side_helper(name, false, |e| {
                let (zero, nan) = (e.num(0.0), e.nan());
                e.var("num", &zero);
                e.var("den", &zero);
                e.for_("i", "0", "n");
                e.set("num", "num + lo[i] * c[i]");
                e.set("den", "den + lo[i]");
                e.close();
                let inf = e.num(if left {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                });
                if left && !vertices {
                    e.var("best", &inf);
                    e.flag("found", false);
                } else {
                    e.let_("y0", "num / den");
                    e.flag_of("valid", "y0 == y0");
                    let sel = e.select("valid", "y0", &inf);
                    e.var("best", &sel);
                    e.flag_of("found", "valid");
                }
                if left {
                    e.for_("k", "0", "n");
                    e.let_("d", "hi[k] - lo[k]");
                    e.set("num", "num + d * c[k]");
                    e.set("den", "den + d");
                    e.let_("y", "num / den");
                    e.if_("y < best");
                    e.set("best", "y");
                    e.set("found", e.boolean(true));
                    e.close();
                    e.close();
                    e.if_(&format!("!(den > {zero}) || num != num || !found"));
                    e.ret(&nan);
                    e.close();
                    e.ret("best");
                } else {
                    e.for_rev("k", "0", "n - 1");
                    e.let_("d", "hi[k + 1] - lo[k + 1]");
                    e.set("num", "num + d * c[k + 1]");
                    e.set("den", "den + d");
                    e.let_("y", "num / den");
                    e.if_("y > best");
                    e.set("best", "y");
                    e.set("found", e.boolean(true));
                    e.close();
                    e.close();
                    e.let_("d0", "hi[0] - lo[0]");
                    e.set("num", "num + d0 * c[0]");
                    e.set("den", "den + d0");
                    e.if_(&format!("!(den > {zero}) || num != num"));
                    e.ret(&nan);
                    e.close();
                    e.let_("y_all", "num / den");
                    e.if_("!found");
                    e.ret("y_all");
                    e.close();
                    if vertices {
                        let sel = e.select("y_all > best", "y_all", "best");
                        e.ret(&sel);
                    } else {
                        e.ret("best");
                    }
                }
            });
        }
    }

    /// `km_switch` (reduce.rs `switch_index`, counted) and `km_left_at` or `km_right_at`
    /// (`left_at`, `right_at`: `weighted_at` in index order). Each helper is written only
    /// where it is called: C warns of unused static functions.
    fn km_basics(&mut self, left: bool) {
        self.helper("km_switch", |e| {
            let open = e.syntax.helper_open(
                "km_switch",
                &[Param::Slice("c"), Param::Count("n"), Param::Scalar("y")],
                true,
                e.float,
            );
            e.open(&open);
            e.comment("The largest k with c[k] <= y, or 0 (reduce.rs `switch_index`).");
            e.count("below", "0", true);
            e.for_("i", "0", "n");
            e.if_("c[i] <= y");
            e.set("below", "below + 1");
            e.close();
            e.close();
            let sel = e.select("below > 0", "below - 1", "0");
            e.ret(&sel);
            e.close();
        });
        {
            let at = if left { "km_left_at" } else { "km_right_at" };
            self.side_helper(at, true, |e| {
                let zero = e.num(0.0);
                e.var("num", &zero);
                e.var("den", &zero);
                e.for_("i", "0", "n");
                let (first, then) = if left { ("hi", "lo") } else { ("lo", "hi") };
                let w = e.select("i <= k", &format!("{first}[i]"), &format!("{then}[i]"));
                e.let_("w", &w);
                e.set("num", "num + w * c[i]");
                e.set("den", "den + w");
                e.close();
                e.ret("num / den");
            });
        }
    }

    /// KM Steps 2 to 5 from switch point `k` (reduce/km.rs `km_from_left`,
    /// `km_from_right`; with `which` = [`Exact::Unit`], EKM's certification
    /// `certify_left_weighted`, the same rounds with the weighted fallback): at most
    /// `n + 2` moves, stopping when the switch point stays or `y` fails to improve.
    fn km_from_helpers(&mut self, which: Exact, sides: &[bool]) {
        self.exact_helpers(which);
        for &left in sides {
            self.km_basics(left);
            let name = match (which, left) {
                (Exact::Plain, true) => "km_left_from",
                (Exact::Plain, false) => "km_right_from",
                (Exact::Unit, true) => "ekm_left_certify",
                (Exact::Unit, false) => "ekm_right_certify",
            };
            let at = if left { "km_left_at" } else { "km_right_at" };
            let exact = format!("{}(c, lo, hi, n)", which.name(left));
            let better = if left { "y_new < y" } else { "y_new > y" };
            self.side_helper(name, true, |e| {
                e.count("j", "k", true);
                e.var("y", &format!("{at}(c, lo, hi, n, j)"));
                e.if_("y != y");
                e.ret(&exact);
                e.close();
                e.count("rounds", "n + 2", true);
                let forever = e.syntax.loop_open();
                e.open(forever);
                e.if_("rounds == 0");
                e.ret(&exact);
                e.close();
                e.count("j_new", "km_switch(c, n, y)", false);
                e.if_("j_new == j");
                e.ret("y");
                e.close();
                e.let_("y_new", &format!("{at}(c, lo, hi, n, j_new)"));
                e.if_(&format!("!({better})"));
                let sel = e.select("y_new != y_new", &exact, "y");
                e.ret(&sel);
                e.close();
                e.set("y", "y_new");
                e.set("j", "j_new");
                e.set("rounds", "rounds - 1");
                e.close();
            });
        }
    }

    /// Karnik-Mendel for one end (reduce/km.rs `Side`): Step 1 from the mean weights, then
    /// [`Gen::km_from_helpers`]; the exact reducer where Step 1 is 0/0 or NaN.
    fn km_helpers(&mut self) {
        self.km_from_helpers(Exact::Plain, &[true, false]);
        for left in [true, false] {
            let name = if left { "km_left" } else { "km_right" };
            let exact = if left { "exact_left" } else { "exact_right" };
            let from = if left {
                "km_left_from"
            } else {
                "km_right_from"
            };
            self.side_helper(name, false, |e| {
                let zero = e.num(0.0);
                e.var("num", &zero);
                e.var("den", &zero);
                e.for_("i", "0", "n");
                e.let_("t", "lo[i] + hi[i]");
                e.set("num", "num + t * c[i]");
                e.set("den", "den + t");
                e.close();
                e.let_("y0", "num / den");
                e.if_(&format!("!(den > {zero}) || y0 != y0"));
                e.ret(&format!("{exact}(c, lo, hi, n)"));
                e.close();
                e.ret(&format!("{from}(c, lo, hi, n, km_switch(c, n, y0))"));
            });
        }
    }

    /// Enhanced KM (reduce/km.rs `wekm_left_with`, `wekm_right_with` with unit weights):
    /// Wu & Mendel (2009) Steps 1-5 with incremental sums, then certified.
    fn ekm_helpers(&mut self) {
        self.km_from_helpers(Exact::Unit, &[true, false]);
        for left in [true, false] {
            let name = if left { "ekm_left" } else { "ekm_right" };
            let exact = format!("{}(c, lo, hi, n)", Exact::Unit.name(left));
            let certify = if left {
                "ekm_left_certify"
            } else {
                "ekm_right_certify"
            };
            self.side_helper(name, false, |e| {
                let zero = e.num(0.0);
                e.if_("n == 1");
                e.ret(&exact);
                e.close();
                // Step 1: round(n / 2.4) (left) or round(n / 1.7) (right) in integers,
                // clamped to 1..=n-1, 0-based.
                let start = if left {
                    "(5 * n + 6) / 12"
                } else {
                    "(20 * n + 17) / 34"
                };
                e.count("s", start, true);
                e.if_("s < 1");
                e.set("s", "1");
                e.close();
                e.if_("s > n - 1");
                e.set("s", "n - 1");
                e.close();
                e.count("k", "s - 1", true);
                e.var("a", &zero);
                e.var("b", &zero);
                e.var("probe", &zero);
                e.for_("i", "0", "n");
                let (first, then) = if left { ("hi", "lo") } else { ("lo", "hi") };
                let g = e.select("i <= k", &format!("{first}[i]"), &format!("{then}[i]"));
                e.let_("g", &g);
                e.set("a", "a + g * c[i]");
                e.set("b", "b + g");
                e.set("probe", "probe + (lo[i] + hi[i])");
                e.close();
                e.var("y", "a / b");
                e.if_("y != y || probe != probe");
                e.ret(&exact);
                e.close();
                e.count("rounds", "0", true);
                let forever = e.syntax.loop_open();
                e.open(forever);
                e.count("k_new", "km_switch(c, n, y)", false);
                e.if_("k_new == k");
                e.ret(&format!("{certify}(c, lo, hi, n, k)"));
                e.close();
                e.set("rounds", "rounds + 1");
                e.if_("rounds > n + 2");
                e.ret(&exact);
                e.close();
                // Step 4: the grades between the two switch points change sides.
                let (up, down) = if left { ("+", "-") } else { ("-", "+") };
                e.if_("k_new > k");
                e.for_("i", "k + 1", "k_new + 1");
                e.let_("d", "hi[i] - lo[i]");
                e.set("a", &format!("a {up} d * c[i]"));
                e.set("b", &format!("b {up} d"));
                e.close();
                e.else_if(e.boolean(true));
                e.for_("i", "k_new + 1", "k + 1");
                e.let_("d", "hi[i] - lo[i]");
                e.set("a", &format!("a {down} d * c[i]"));
                e.set("b", &format!("b {down} d"));
                e.close();
                e.close();
                e.set("y", "a / b");
                e.set("k", "k_new");
                e.if_("y != y");
                e.ret(&exact);
                e.close();
                e.close();
            });
        }
    }

    /// `side_sums` and `usable` of reduce/iasc.rs: `(sum lo c, sum lo, sum hi c, sum hi)` in
    /// one pass as locals `lc`, `l`, `hc`, `h` of the helper, and the test that something
    /// fired and no NaN reached them; the exact reducer otherwise.
    fn side_sums(e: &mut Emitter<'_>, left: bool) {
        let zero = e.num(0.0);
        for v in ["lc", "l", "hc", "h"] {
            e.var(v, &zero);
        }
        e.for_("i", "0", "n");
        e.set("lc", "lc + lo[i] * c[i]");
        e.set("l", "l + lo[i]");
        e.set("hc", "hc + hi[i] * c[i]");
        e.set("h", "h + hi[i]");
        e.close();
        e.if_(&format!("!(h > {zero}) || lc != lc || l != l || hc != hc"));
        e.ret(&format!(
            "{}(c, lo, hi, n)",
            if left { "exact_left" } else { "exact_right" }
        ));
        e.close();
    }

    /// IASC (Melgarejo 2007; reduce/iasc.rs `iasc_left`, `iasc_right`): one index a step
    /// from the smallest point, stopping when the average turns back; the right end's
    /// subtractive scan certified by KM from its switch point.
    fn iasc_helpers(&mut self) {
        self.km_from_helpers(Exact::Plain, &[false]);
        self.side_helper("iasc_left", false, |e| {
            Gen::side_sums(e, true);
            e.var("a", "lc");
            e.var("b", "l");
            e.var("y", &e.num(f64::INFINITY));
            e.for_("k", "0", "n");
            e.let_("d", "hi[k] - lo[k]");
            e.set("a", "a + c[k] * d");
            e.set("b", "b + d");
            e.let_("t", "a / b");
            e.if_("t > y");
            e.ret("y");
            e.close();
            e.set("y", "t");
            e.close();
            e.ret("y");
        });
        self.side_helper("iasc_right", false, |e| {
            Gen::side_sums(e, false);
            e.var("a", "hc");
            e.var("b", "h");
            e.var("y", &e.num(f64::NEG_INFINITY));
            e.count("k_found", "n - 1", true);
            e.for_("k", "0", "n");
            e.let_("d", "hi[k] - lo[k]");
            e.set("a", "a - c[k] * d");
            e.set("b", "b - d");
            e.let_("t", "a / b");
            e.if_("t < y");
            e.set("k_found", "k - 1");
            e.line("break;");
            e.close();
            e.set("y", "t");
            e.close();
            e.ret("km_right_from(c, lo, hi, n, k_found)");
        });
    }

    /// EIASC (Wu & Nie 2011; reduce/iasc.rs `eiasc_left`, `eiasc_right`): from all lower
    /// grades, the left end scanned up and the right end down to the KM switch condition.
    fn eiasc_helpers(&mut self) {
        self.eiasc_left_helper();
        self.eiasc_right_helper();
    }

    fn eiasc_left_helper(&mut self) {
        self.exact_helpers(Exact::Plain);
        self.side_helper("eiasc_left", false, |e| {
            Gen::side_sums(e, true);
            e.var("a", "lc");
            e.var("b", "l");
            e.for_("k", "0", "n - 1");
            e.let_("d", "hi[k] - lo[k]");
            e.set("a", "a + c[k] * d");
            e.set("b", "b + d");
            e.let_("y", "a / b");
            e.if_("y <= c[k + 1]");
            e.ret("y");
            e.close();
            e.close();
            e.let_("d", "hi[n - 1] - lo[n - 1]");
            e.ret("(a + c[n - 1] * d) / (b + d)");
        });
    }

    fn eiasc_right_helper(&mut self) {
        self.exact_helpers(Exact::Plain);
        self.side_helper("eiasc_right", false, |e| {
            Gen::side_sums(e, false);
            e.var("a", "lc");
            e.var("b", "l");
            e.for_rev("k", "1", "n");
            e.let_("d", "hi[k] - lo[k]");
            e.set("a", "a + c[k] * d");
            e.set("b", "b + d");
            e.let_("y", "a / b");
            e.if_("y >= c[k - 1]");
            e.ret("y");
            e.close();
            e.close();
            e.let_("d", "hi[0] - lo[0]");
            e.ret("(a + c[0] * d) / (b + d)");
        });
    }

    /// Our EODS (reduce/iasc.rs `eods_left`, `eods_right`): EIASC's scan and the reverse
    /// one, interleaved, stopping at the first fixed point either reaches; results of the
    /// subtractive scan certified by KM.
    fn eods_helpers(&mut self) {
        self.km_from_helpers(Exact::Plain, &[true, false]);
        self.eiasc_right_helper();
        self.side_helper("eods_left", false, |e| {
            Gen::side_sums(e, true);
            e.var("ua", "lc");
            e.var("ub", "l");
            e.var("da", "hc");
            e.var("db", "h");
            e.count("up", "0", true);
            e.count("down", "n - 1", true);
            e.flag("down_active", true);
            let forever = e.syntax.loop_open();
            e.open(forever);
            e.let_("d", "hi[up] - lo[up]");
            e.set("ua", "ua + c[up] * d");
            e.set("ub", "ub + d");
            e.let_("y", "ua / ub");
            e.if_("up + 1 == n || y <= c[up + 1]");
            e.ret("y");
            e.close();
            e.set("up", "up + 1");
            e.if_("down_active");
            e.let_("y_down", "da / db");
            e.if_("c[down] <= y_down");
            e.ret("km_left_from(c, lo, hi, n, down)");
            e.close();
            e.if_("down == 0");
            e.set("down_active", e.boolean(false));
            e.else_if(e.boolean(true));
            e.let_("d_down", "hi[down] - lo[down]");
            e.set("da", "da - c[down] * d_down");
            e.set("db", "db - d_down");
            e.set("down", "down - 1");
            e.close();
            e.close();
            e.close();
        });
        self.side_helper("eods_right", false, |e| {
            Gen::side_sums(e, false);
            e.if_("n == 1");
            e.ret("eiasc_right(c, lo, hi, n)");
            e.close();
            e.var("da", "lc");
            e.var("db", "l");
            e.count("down", "n", true);
            e.var("ua", "hc");
            e.var("ub", "h");
            e.count("up", "0", true);
            let forever = e.syntax.loop_open();
            e.open(forever);
            e.set("down", "down - 1");
            e.let_("d", "hi[down] - lo[down]");
            e.set("da", "da + c[down] * d");
            e.set("db", "db + d");
            e.let_("y", "da / db");
            e.if_("down == 0");
            e.ret("da / db");
            e.close();
            e.if_("y >= c[down - 1]");
            e.ret("y");
            e.close();
            e.if_("up < n - 1");
            e.let_("d_up", "hi[up] - lo[up]");
            e.set("ua", "ua - c[up] * d_up");
            e.set("ub", "ub - d_up");
            e.let_("y_up", "ua / ub");
            e.if_("y_up <= c[up + 1]");
            e.ret("km_right_from(c, lo, hi, n, up)");
            e.close();
            e.set("up", "up + 1");
            e.close();
            e.close();
        });
    }

    /// The direct approach (Chen et al. 2018; reduce/direct.rs): the switch point from the
    /// sign of the "derivatives" `D_k` by their recurrence, certified by KM.
    fn direct_helpers(&mut self) {
        self.km_from_helpers(Exact::Plain, &[true, false]);
        for left in [true, false] {
            let name = if left { "direct_left" } else { "direct_right" };
            let (first, rest) = if left { ("hi", "lo") } else { ("lo", "hi") };
            let (exact, from) = if left {
                ("exact_left", "km_left_from")
            } else {
                ("exact_right", "km_right_from")
            };
            self.side_helper(name, false, |e| {
                let zero = e.num(0.0);
                e.var("d", &zero);
                e.var("b", &format!("{first}[0]"));
                e.var("probe", &format!("{rest}[0]"));
                e.for_("i", "1", "n");
                e.set("d", &format!("d + {rest}[i] * (c[0] - c[i])"));
                e.set("b", &format!("b + {rest}[i]"));
                e.set("probe", &format!("probe + {first}[i]"));
                e.close();
                e.if_("d != d || b != b || probe != probe");
                e.ret(&format!("{exact}(c, lo, hi, n)"));
                e.close();
                e.count("k", "0", true);
                e.while_("k + 1 < n");
                e.let_("d_next", "d + (c[k + 1] - c[k]) * b");
                e.if_(&format!("!(d_next < {zero})"));
                e.line("break;");
                e.close();
                e.set("d", "d_next");
                let op = if left { "+" } else { "-" };
                e.set("b", &format!("b {op} (hi[k + 1] - lo[k + 1])"));
                e.set("k", "k + 1");
                e.close();
                e.ret(&format!("{from}(c, lo, hi, n, k)"));
            });
        }
    }

    /// The Wu-Mendel uncertainty bounds (reduce/bounds.rs `side`), one end: the midpoint of
    /// its inner and outer bounds, NaN when nothing fired.
    fn wu_mendel_helpers(&mut self) {
        self.max_num_helper();
        let _ = self.fmin("a", "b");
        for left in [true, false] {
            let name = if left { "wm_left" } else { "wm_right" };
            self.side_helper(name, false, |e| {
                let (zero, nan, half) = (e.num(0.0), e.nan(), e.num(0.5));
                // The extreme points of the fired rules.
                e.count("first", "n", true);
                e.count("last", "n", true);
                e.for_("i", "0", "n");
                e.if_(&format!("hi[i] > {zero}"));
                e.if_("first == n");
                e.set("first", "i");
                e.close();
                e.set("last", "i");
                e.close();
                e.close();
                e.if_("first == n");
                e.ret(&nan);
                e.close();
                e.let_("c_first", "c[first]");
                e.let_("c_last", "c[last]");
                let sums = [
                    ("s_lo", "lo[i]"),
                    ("s_hi", "hi[i]"),
                    ("s_lo_c", "lo[i] * c[i]"),
                    ("s_hi_c", "hi[i] * c[i]"),
                    ("lo_from_first", "lo[i] * (c[i] - c_first)"),
                    ("lo_to_last", "lo[i] * (c_last - c[i])"),
                    ("hi_from_first", "hi[i] * (c[i] - c_first)"),
                    ("hi_to_last", "hi[i] * (c_last - c[i])"),
                ];
                for (v, _) in sums {
                    e.var(v, &zero);
                }
                e.for_("i", "0", "n");
                for (v, term) in sums {
                    e.set(v, &format!("{v} + {term}"));
                }
                e.close();
                e.if_(&format!(
                    "!(s_hi > {zero}) || s_lo != s_lo || s_lo_c != s_lo_c || s_hi_c != s_hi_c"
                ));
                e.ret(&nan);
                e.close();
                e.let_("upper_avg", "s_hi_c / s_hi");
                e.if_(&format!("!(s_lo > {zero})"));
                // Every lower grade 0: the exact end is the extreme fired point.
                let extreme = if left { "c_first" } else { "c_last" };
                e.ret(&format!("{half} * (upper_avg + {extreme})"));
                e.close();
                e.let_("lower_avg", "s_lo_c / s_lo");
                e.let_("q", "(s_hi - s_lo) / (s_hi * s_lo)");
                let (a, b) = if left {
                    ("lo_from_first", "hi_to_last")
                } else {
                    ("hi_from_first", "lo_to_last")
                };
                e.let_("a", a);
                e.let_("b", b);
                let product = e.select(&format!("a + b > {zero}"), "a * b / (a + b)", &zero);
                e.let_("product", &product);
                if left {
                    e.let_("inner", "min_num(lower_avg, upper_avg)");
                    e.let_("outer", "max_num(inner - q * product, c_first)");
                } else {
                    e.let_("inner", "max_num(lower_avg, upper_avg)");
                    e.let_("outer", "min_num(inner + q * product, c_last)");
                }
                e.ret(&format!("{half} * (inner + outer)"));
            });
        }
    }

    /// `f64::max` (the number when one is NaN).
    fn max_num_helper(&mut self) {
        self.helper("max_num", |e| {
            let open = e.syntax.helper_open(
                "max_num",
                &[Param::Scalar("a"), Param::Scalar("b")],
                false,
                e.float,
            );
            e.open(&open);
            e.comment("f64::max: the number when one is NaN.");
            e.if_("a != a");
            e.ret("b");
            e.close();
            e.if_("b != b");
            e.ret("a");
            e.close();
            let sel = e.select("a > b", "a", "b");
            e.ret(&sel);
            e.close();
        });
    }
}

/// Which exact reducer a family falls back on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Exact {
    /// `exact_left`, `exact_right`: every switch point and the vertices.
    Plain,
    /// EKM's `exact_left_weighted`, `exact_right_weighted` with unit weights.
    Unit,
}

impl Exact {
    fn name(self, left: bool) -> &'static str {
        match (self, left) {
            (Exact::Plain, true) => "exact_left",
            (Exact::Plain, false) => "exact_right",
            (Exact::Unit, true) => "ekm_exact_left",
            (Exact::Unit, false) => "ekm_exact_right",
        }
    }
}
