//! T-norms, s-norms and hedges (`norm.rs`) as expressions and helpers.

use super::*;

impl<'a> Gen<'a> {
    // ---- norms and hedges ----

    /// `min_nan` or `max_nan` (norm.rs): NaN when either operand is.
    pub(super) fn nan_helper(&mut self, which: &str) {
        for (name, op) in [("min_nan", "<"), ("max_nan", ">")]
            .into_iter()
            .filter(|(n, _)| *n == which)
        {
            self.helper(name, |e| {
                let open = e.syntax.helper_open(
                    name,
                    &[Param::Scalar("a"), Param::Scalar("b")],
                    false,
                    e.float,
                );
                e.open(&open);
                let nan = e.nan();
                e.if_("a != a || b != b");
                e.ret(&nan);
                e.close();
                let sel = e.select(&format!("a {op} b"), "a", "b");
                e.ret(&sel);
                e.close();
            });
        }
    }

    /// `T(a, b)` as an expression (norm.rs `TNorm::apply`).
    pub(super) fn tnorm(&mut self, norm: TNorm, a: &str, b: &str) -> String {
        match norm {
            TNorm::Minimum | TNorm::NilpotentMinimum => self.nan_helper("min_nan"),
            TNorm::BoundedDifference => self.nan_helper("max_nan"),
            _ => {}
        }
        let name = match norm {
            TNorm::Minimum => return format!("min_nan({a}, {b})"),
            TNorm::Product => return format!("({a} * {b})"),
            TNorm::BoundedDifference => "t_bounded_difference",
            TNorm::Drastic => "t_drastic",
            TNorm::EinsteinProduct => "t_einstein",
            TNorm::HamacherProduct => "t_hamacher",
            TNorm::NilpotentMinimum => "t_nilpotent_min",
        };
        self.helper(name, |e| {
            let open = e.syntax.helper_open(
                name,
                &[Param::Scalar("a"), Param::Scalar("b")],
                false,
                e.float,
            );
            e.open(&open);
            let (zero, one, two, nan) = (e.num(0.0), e.num(1.0), e.num(2.0), e.nan());
            match norm {
                TNorm::BoundedDifference => e.ret(&format!("max_nan({zero}, a + b - {one})")),
                TNorm::Drastic => {
                    e.if_(&format!("a == {one}"));
                    e.ret("b");
                    e.close();
                    e.if_(&format!("b == {one}"));
                    e.ret("a");
                    e.close();
                    let sel = e.select("a != a || b != b", &nan, &zero);
                    e.ret(&sel);
                }
                TNorm::EinsteinProduct => e.ret(&format!("a * b / ({two} - (a + b - a * b))")),
                TNorm::HamacherProduct => {
                    e.let_("d", "a + b - a * b");
                    let sel = e.select(&format!("d == {zero}"), &zero, "a * b / d");
                    e.ret(&sel);
                }
                _ => {
                    e.if_(&format!("a + b > {one}"));
                    e.ret("min_nan(a, b)");
                    e.close();
                    let sel = e.select("a != a || b != b", &nan, &zero);
                    e.ret(&sel);
                }
            }
            e.close();
        });
        format!("{name}({a}, {b})")
    }

    /// `S(a, b)` as an expression (norm.rs `SNorm::apply`).
    pub(super) fn snorm(&mut self, norm: SNorm, a: &str, b: &str) -> String {
        match norm {
            SNorm::BoundedSum => self.nan_helper("min_nan"),
            SNorm::Maximum | SNorm::NilpotentMaximum | SNorm::NormalizedSum => {
                self.nan_helper("max_nan")
            }
            _ => {}
        }
        let name = match norm {
            SNorm::Maximum => return format!("max_nan({a}, {b})"),
            SNorm::UnboundedSum => return format!("({a} + {b})"),
            SNorm::ProbabilisticSum => "s_probabilistic",
            SNorm::BoundedSum => "s_bounded_sum",
            SNorm::Drastic => "s_drastic",
            SNorm::EinsteinSum => "s_einstein",
            SNorm::HamacherSum => "s_hamacher",
            SNorm::NilpotentMaximum => "s_nilpotent_max",
            SNorm::NormalizedSum => "s_normalized_sum",
        };
        self.helper(name, |e| {
            let open = e.syntax.helper_open(
                name,
                &[Param::Scalar("a"), Param::Scalar("b")],
                false,
                e.float,
            );
            e.open(&open);
            let (zero, one, nan) = (e.num(0.0), e.num(1.0), e.nan());
            match norm {
                SNorm::ProbabilisticSum => e.ret("a + b - a * b"),
                SNorm::BoundedSum => e.ret(&format!("min_nan({one}, a + b)")),
                SNorm::Drastic => {
                    e.if_(&format!("a == {zero}"));
                    e.ret("b");
                    e.close();
                    e.if_(&format!("b == {zero}"));
                    e.ret("a");
                    e.close();
                    let sel = e.select("a != a || b != b", &nan, &one);
                    e.ret(&sel);
                }
                SNorm::EinsteinSum => e.ret(&format!("(a + b) / ({one} + a * b)")),
                SNorm::HamacherSum => {
                    e.let_("x", &format!("{one} - a"));
                    e.let_("y", &format!("{one} - b"));
                    e.let_("d", "x + y - x * y");
                    let sel =
                        e.select(&format!("d == {zero}"), &one, &format!("{one} - x * y / d"));
                    e.ret(&sel);
                }
                SNorm::NilpotentMaximum => {
                    e.if_(&format!("a + b < {one}"));
                    e.ret("max_nan(a, b)");
                    e.close();
                    let sel = e.select("a != a || b != b", &nan, &one);
                    e.ret(&sel);
                }
                _ => {
                    e.let_("sum", "a + b");
                    e.ret(&format!("sum / max_nan({one}, sum)"));
                }
            }
            e.close();
        });
        format!("{name}({a}, {b})")
    }

    /// `hedge.apply(g)` as an expression.
    pub(super) fn hedge(&mut self, hedge: Hedge, g: &str) -> String {
        let one = self.num(1.0);
        match hedge {
            Hedge::Not => format!("({one} - {g})"),
            Hedge::Very => format!("({g} * {g})"),
            Hedge::Somewhat => self.math("sqrt", &[g]),
            Hedge::Extremely => {
                self.helper("h_extremely", |e| {
                    let open =
                        e.syntax
                            .helper_open("h_extremely", &[Param::Scalar("x")], false, e.float);
                    e.open(&open);
                    let (one, two, half) = (e.num(1.0), e.num(2.0), e.num(0.5));
                    e.if_(&format!("x <= {half}"));
                    e.ret(&format!("{two} * x * x"));
                    e.close();
                    e.let_("y", &format!("{one} - x"));
                    e.ret(&format!("{one} - {two} * y * y"));
                    e.close();
                });
                format!("h_extremely({g})")
            }
            Hedge::Seldom => {
                let half = self.num(0.5);
                let s1 = self.math("sqrt", &[&format!("{half} * x")]);
                let s2 = self.math("sqrt", &[&format!("{half} * ({one} - x)")]);
                self.helper("h_seldom", |e| {
                    let open =
                        e.syntax
                            .helper_open("h_seldom", &[Param::Scalar("x")], false, e.float);
                    e.open(&open);
                    let (one, half) = (e.num(1.0), e.num(0.5));
                    e.if_(&format!("x <= {half}"));
                    e.ret(&s1);
                    e.close();
                    e.ret(&format!("{one} - {s2}"));
                    e.close();
                });
                format!("h_seldom({g})")
            }
            Hedge::Any => {
                let nan = self.syntax.nan(self.float);
                self.syntax.select(&format!("{g} != {g}"), &nan, &one)
            }
        }
    }

    /// Hedges as written, applied right to left (`very not A` is `very(not(A))`).
    pub(super) fn hedges(&mut self, hedges: &[Hedge], g: &str) -> String {
        let mut expr = g.to_string();
        for &h in hedges.iter().rev() {
            expr = self.hedge(h, &expr);
        }
        expr
    }

    /// An interval grade through hedges (`apply_hedge`: decreasing ones swap the ends).
    pub(super) fn hedges_interval(
        &mut self,
        hedges: &[Hedge],
        lo: &str,
        hi: &str,
    ) -> (String, String) {
        let (mut lo, mut hi) = (lo.to_string(), hi.to_string());
        for &h in hedges.iter().rev() {
            if h == Hedge::Not {
                let new_lo = self.hedge(h, &hi);
                hi = self.hedge(h, &lo);
                lo = new_lo;
            } else {
                lo = self.hedge(h, &lo);
                hi = self.hedge(h, &hi);
            }
        }
        (lo, hi)
    }
}
