//! Formula consequents (`fuzzy_core::formula`, fuzzylite's `Function` term) as plain
//! expressions: every operator and function the engine's postfix program applies, in the
//! same order, with fuzzylite's comparisons and NaN rules in small helpers.
//!
//! The elementary functions are the C library's (`<math.h>`, `libm` in Rust), as the
//! engine's are with `std`, except `asinh`, `acosh` and `atanh`: Rust's `std` computes
//! those from `log1p`, `hypot` and `sqrt` rather than calling the C library, so the
//! generated code spells out the same formulas.

use super::*;
use fuzzy_core::formula::{BinaryOp, Expr, Function, UnaryOp, Var, FORMULA_MACHEPS};
use fuzzy_core::Formula;

impl<'a> Gen<'a> {
    /// The value of `formula` as an expression for output `k`: inputs read the admitted
    /// `x{i}`, the firing degree reads `degree`, an earlier output its finished `y{j}` and
    /// output `k` or a later one the previous evaluation's value in the state (the
    /// engine's `scratch.previous`, which `finish` keeps for every output).
    pub(super) fn formula(&mut self, formula: &Formula, k: usize, degree: &str) -> String {
        self.expr(formula.expr(), k, degree)
    }

    fn expr(&mut self, expr: &Expr, k: usize, degree: &str) -> String {
        match expr {
            Expr::Number(v) => self.num(*v),
            Expr::Var(Var::Input(i)) if *i < self.system.inputs().len() => format!("x{i}"),
            Expr::Var(Var::Output(j)) if *j < self.system.outputs().len() => {
                if *j < k {
                    format!("y{j}")
                } else {
                    debug_assert!(self.stateful, "a formula reading output {j} needs a state");
                    self.syntax.previous(*j)
                }
            }
            Expr::Var(Var::Degree) => degree.to_string(),
            // `Formula::eval`: an index beyond the system reads NaN (validation forbids it).
            Expr::Var(_) => self.syntax.nan(self.float),
            Expr::Unary(op, a) => {
                let a = self.expr(a, k, degree);
                match op {
                    UnaryOp::Neg => format!("(-{a})"),
                    UnaryOp::Not => {
                        self.truth_helper("fz_not");
                        format!("fz_not({a})")
                    }
                }
            }
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.expr(a, k, degree), self.expr(b, k, degree));
                match op {
                    BinaryOp::Add => format!("({a} + {b})"),
                    BinaryOp::Sub => format!("({a} - {b})"),
                    BinaryOp::Mul => format!("({a} * {b})"),
                    BinaryOp::Div => format!("({a} / {b})"),
                    BinaryOp::Rem => self.fmod(&a, &b),
                    BinaryOp::Pow => self.math("pow", &[&a, &b]),
                    BinaryOp::And => {
                        self.truth_helper("fz_and");
                        format!("fz_and({a}, {b})")
                    }
                    BinaryOp::Or => {
                        self.truth_helper("fz_or");
                        format!("fz_or({a}, {b})")
                    }
                }
            }
            Expr::Call(f, args) => {
                let args: Vec<String> = args.iter().map(|a| self.expr(a, k, degree)).collect();
                self.call(*f, &args)
            }
        }
    }

    /// C's `fmod` (exact, so every library gives the engine's `%`). Rust calls `libm`'s
    /// too: `%` on floats needs a `fmod` from the target's runtime, which bare-metal
    /// targets may lack.
    fn fmod(&mut self, a: &str, b: &str) -> String {
        self.math("fmod", &[a, b])
    }

    fn call(&mut self, f: Function, args: &[String]) -> String {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        if a.len() != f.arity() {
            // `Formula::new` checks arities; `Formula::eval` gives NaN for what it cannot
            // call.
            return self.syntax.nan(self.float);
        }
        let library = match f {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Tan => "tan",
            Function::Asin => "asin",
            Function::Acos => "acos",
            Function::Atan => "atan",
            Function::Sinh => "sinh",
            Function::Cosh => "cosh",
            Function::Tanh => "tanh",
            Function::Exp => "exp",
            Function::Log => "log",
            Function::Log10 => "log10",
            Function::Log2 => "log2",
            Function::Log1p => "log1p",
            Function::Sqrt => "sqrt",
            Function::Abs | Function::Fabs => "fabs",
            Function::Floor => "floor",
            Function::Ceil => "ceil",
            Function::Round => "round",
            Function::Pow => "pow",
            Function::Atan2 => "atan2",
            Function::Fmod => return self.fmod(a[0], a[1]),
            Function::Asinh | Function::Acosh | Function::Atanh => {
                let name = self.inverse_hyperbolic(f);
                return format!("{name}({})", a[0]);
            }
            Function::Min | Function::Max => {
                let name = self.min_max(f);
                return format!("{name}({}, {})", a[0], a[1]);
            }
            Function::Gt
            | Function::Ge
            | Function::Eq
            | Function::Neq
            | Function::Le
            | Function::Lt => {
                let name = format!("fz_{}", f.name());
                self.truth_helper(&name);
                return format!("{name}({}, {})", a[0], a[1]);
            }
        };
        self.math(library, &a)
    }

    /// `asinh`, `acosh` or `atanh` as Rust's `std` computes them; returns the helper's
    /// name.
    fn inverse_hyperbolic(&mut self, f: Function) -> &'static str {
        let (one, two, half) = (self.num(1.0), self.num(2.0), self.num(0.5));
        let nan = self.syntax.nan(self.float);
        let name = match f {
            Function::Asinh => "fz_asinh",
            Function::Acosh => "fz_acosh",
            _ => "fz_atanh",
        };
        // asinh: (ax + ax / (hypot(1, 1/ax) + 1/ax)).ln_1p().copysign(x), ax = |x|;
        // acosh: NaN below 1, else ln(x + sqrt(x - 1) sqrt(x + 1));
        // atanh: 0.5 ln_1p(2x / (1 - x)).
        let abs = self.math("fabs", &["x"]);
        let value = match f {
            Function::Asinh => {
                let hypot = self.math("hypot", &[&one, "ix"]);
                let log1p = self.math("log1p", &[&format!("ax + ax / ({hypot} + ix)")]);
                self.math("copysign", &[&log1p, "x"])
            }
            Function::Acosh => {
                let s1 = self.math("sqrt", &[&format!("x - {one}")]);
                let s2 = self.math("sqrt", &[&format!("x + {one}")]);
                self.math("log", &[&format!("x + {s1} * {s2}")])
            }
            _ => {
                let log1p = self.math("log1p", &[&format!("({two} * x) / ({one} - x)")]);
                format!("{half} * {log1p}")
            }
        };
        self.helper(name, |e| {
            let open = e
                .syntax
                .helper_open(name, &[Param::Scalar("x")], false, e.float);
            e.open(&open);
            match f {
                Function::Asinh => {
                    e.let_("ax", &abs);
                    e.let_("ix", &format!("{one} / ax"));
                }
                Function::Acosh => {
                    e.if_(&format!("x < {one}"));
                    e.ret(&nan);
                    e.close();
                }
                _ => {}
            }
            e.ret(&value);
            e.close();
        });
        name
    }

    /// fuzzylite's `Op::min`/`Op::max`: NaN loses to a number; returns the helper's name.
    fn min_max(&mut self, f: Function) -> &'static str {
        let (name, op) = if f == Function::Min {
            ("fz_min", "<")
        } else {
            ("fz_max", ">")
        };
        self.helper(name, |e| {
            let open = e.syntax.helper_open(
                name,
                &[Param::Scalar("a"), Param::Scalar("b")],
                false,
                e.float,
            );
            e.open(&open);
            e.if_("a != a");
            e.ret("b");
            e.close();
            e.if_(&format!("b != b || a {op} b"));
            e.ret("a");
            e.close();
            e.ret("b");
            e.close();
        });
        name
    }

    /// Helper `name` of the comparisons and logical operators, which give 1 or 0 by
    /// fuzzylite's `Op::isEq` (equal, within 1e-6, or both NaN), after `fz_eq`, which the
    /// others call.
    fn truth_helper(&mut self, name: &str) {
        let eps = self.num(FORMULA_MACHEPS);
        let abs = self.math("fabs", &["a - b"]);
        let pair = [Param::Scalar("a"), Param::Scalar("b")];
        self.helper("fz_eq", |e| {
            let open = e.syntax.helper_open("fz_eq", &pair, false, e.float);
            e.open(&open);
            let (zero, one) = (e.num(0.0), e.num(1.0));
            let cond = format!("a == b || {abs} < {eps} || (a != a && b != b)");
            let value = e.select(&cond, &one, &zero);
            e.ret(&value);
            e.close();
        });
        let one = self.num(1.0);
        let eq = format!("fz_eq(a, b) == {one}");
        let ne = format!("fz_eq(a, b) != {one}");
        // The condition under which the helper gives 1, and its parameters.
        let (cond, params): (String, &[Param<'_>]) = match name {
            "fz_eq" => return,
            "fz_neq" => (ne, &pair),
            "fz_gt" => (format!("{ne} && a > b"), &pair),
            "fz_ge" => (format!("{eq} || a > b"), &pair),
            "fz_le" => (format!("{eq} || a < b"), &pair),
            "fz_lt" => (format!("{ne} && a < b"), &pair),
            "fz_and" => (
                format!("fz_eq(a, {one}) == {one} && fz_eq(b, {one}) == {one}"),
                &pair,
            ),
            "fz_or" => (
                format!("fz_eq(a, {one}) == {one} || fz_eq(b, {one}) == {one}"),
                &pair,
            ),
            "fz_not" => (format!("fz_eq(a, {one}) != {one}"), &[Param::Scalar("a")]),
            _ => {
                debug_assert!(false, "no truth helper {name}");
                return;
            }
        };
        self.helper(name, |e| {
            let open = e.syntax.helper_open(name, params, false, e.float);
            e.open(&open);
            let (zero, one) = (e.num(0.0), e.num(1.0));
            let value = e.select(&cond, &one, &zero);
            e.ret(&value);
            e.close();
        });
    }
}

/// True when a formula of output `k` reads output `k` or a later one: its value from the
/// previous evaluation, which the generated code then keeps in a state.
pub(super) fn reads_later_outputs(system: &System) -> bool {
    system.outputs().iter().enumerate().any(|(k, output)| {
        output.terms().iter().any(|term| {
            let OutputSet::Formula(f) = &term.set else {
                return false;
            };
            let mut later = false;
            f.expr().for_each_var(&mut |v| {
                if let Var::Output(j) = v {
                    later |= j >= k;
                }
            });
            later
        })
    })
}
