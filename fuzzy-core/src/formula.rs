//! Formula terms: arithmetic over the inputs, the outputs and the firing degree (fuzzylite's
//! `Function` term), checked when built and compiled to a flat postfix program that
//! evaluates on a fixed stack without allocating.
//!
//! A [`Formula`] is built from an [`Expr`] tree (the importers and the rule language parse
//! text into one; this crate knows no text). It stands for a Sugeno consequent through
//! [`OutputSet::Formula`](crate::OutputSet::Formula).
//!
//! Semantics follow fuzzylite's `Function` (its `FunctionFactory` and `Operation`):
//! - arithmetic is IEEE 754: `1 / 0` is +inf, `0 / 0` and `sqrt(-1)` are NaN, `%` and
//!   `fmod` are C's `fmod` (the sign of the dividend); nothing traps or panics;
//! - comparisons (`gt ge eq neq le lt`) and the logical operators (`and`, `or`, `!`) give
//!   1 or 0 and compare with fuzzylite's tolerance: a and b are equal when `a == b`,
//!   `|a - b| < 1e-6`, or both are NaN; `and`/`or`/`!` treat a value equal to 1 as true;
//! - `round` rounds half away from zero (fuzzylite's `Op::round`, Rust's `f64::round`);
//! - [`Var::Output`] reads an output's value as fuzzylite's `OutputVariable::getValue`
//!   does during `Engine::process`: outputs are computed in order, so an earlier output
//!   gives this evaluation's value (after its no-fire policy and range lock) and the output
//!   itself or a later one the previous evaluation's (NaN before the first);
//! - [`Var::Degree`] is fuzzylite's `x` in `Function::membership(x)`: for a Sugeno
//!   consequent, the firing degree of the rule concluding it (after conclusion hedges).

use crate::error::{BuildError, Result};
use alloc::boxed::Box;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// Deepest nesting of an expression (guards recursion on imported text and serde input).
pub const MAX_FORMULA_DEPTH: usize = 64;

/// fuzzylite's tolerance in comparisons (`fuzzylite::macheps`).
pub const FORMULA_MACHEPS: f64 = 1e-6;

/// A value a formula reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Var {
    /// An input's value (after its out-of-range policy), by index.
    Input(usize),
    /// An output's current value, by index (see the [module docs](self) for which).
    Output(usize),
    /// The firing degree of the rule concluding the term (fuzzylite's `x`).
    Degree,
}

/// A prefix operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum UnaryOp {
    /// -a (fuzzylite's `~`).
    Neg,
    /// Logical not: 0 when a equals 1, else 1 (fuzzylite's `!`).
    Not,
}

/// An infix operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BinaryOp {
    /// a + b.
    Add,
    /// a - b.
    Sub,
    /// a * b.
    Mul,
    /// a / b (IEEE: division by zero gives an infinity or NaN).
    Div,
    /// C's fmod(a, b) (`%`).
    Rem,
    /// a^b (C's pow).
    Pow,
    /// 1 when both equal 1, else 0 (`and`).
    And,
    /// 1 when either equals 1, else 0 (`or`).
    Or,
}

impl BinaryOp {
    /// The operator's symbol (`and`/`or` as words).
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Rem => "%",
            BinaryOp::Pow => "^",
            BinaryOp::And => "and",
            BinaryOp::Or => "or",
        }
    }
}

/// A named function. Unary ones take one argument, the others two.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[allow(missing_docs)] // Each variant is the C function of the same name (see `name`).
pub enum Function {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Exp,
    Log,
    Log10,
    Log2,
    Log1p,
    Sqrt,
    Abs,
    Fabs,
    Floor,
    Ceil,
    Round,
    Pow,
    Atan2,
    Fmod,
    Min,
    Max,
    Gt,
    Ge,
    Eq,
    Neq,
    Le,
    Lt,
}

impl Function {
    /// Every function, in the order of the docs.
    pub const ALL: [Function; 34] = [
        Function::Sin,
        Function::Cos,
        Function::Tan,
        Function::Asin,
        Function::Acos,
        Function::Atan,
        Function::Sinh,
        Function::Cosh,
        Function::Tanh,
        Function::Asinh,
        Function::Acosh,
        Function::Atanh,
        Function::Exp,
        Function::Log,
        Function::Log10,
        Function::Log2,
        Function::Log1p,
        Function::Sqrt,
        Function::Abs,
        Function::Fabs,
        Function::Floor,
        Function::Ceil,
        Function::Round,
        Function::Pow,
        Function::Atan2,
        Function::Fmod,
        Function::Min,
        Function::Max,
        Function::Gt,
        Function::Ge,
        Function::Eq,
        Function::Neq,
        Function::Le,
        Function::Lt,
    ];

    /// The name formulas call it by (fuzzylite's, C's).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Tan => "tan",
            Function::Asin => "asin",
            Function::Acos => "acos",
            Function::Atan => "atan",
            Function::Sinh => "sinh",
            Function::Cosh => "cosh",
            Function::Tanh => "tanh",
            Function::Asinh => "asinh",
            Function::Acosh => "acosh",
            Function::Atanh => "atanh",
            Function::Exp => "exp",
            Function::Log => "log",
            Function::Log10 => "log10",
            Function::Log2 => "log2",
            Function::Log1p => "log1p",
            Function::Sqrt => "sqrt",
            Function::Abs => "abs",
            Function::Fabs => "fabs",
            Function::Floor => "floor",
            Function::Ceil => "ceil",
            Function::Round => "round",
            Function::Pow => "pow",
            Function::Atan2 => "atan2",
            Function::Fmod => "fmod",
            Function::Min => "min",
            Function::Max => "max",
            Function::Gt => "gt",
            Function::Ge => "ge",
            Function::Eq => "eq",
            Function::Neq => "neq",
            Function::Le => "le",
            Function::Lt => "lt",
        }
    }

    /// The function called `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.iter().copied().find(|f| f.name() == name)
    }

    /// Number of arguments: 1 or 2.
    #[must_use]
    pub fn arity(self) -> usize {
        match self {
            Function::Pow
            | Function::Atan2
            | Function::Fmod
            | Function::Min
            | Function::Max
            | Function::Gt
            | Function::Ge
            | Function::Eq
            | Function::Neq
            | Function::Le
            | Function::Lt => 2,
            _ => 1,
        }
    }
}

/// An expression tree, as parsed (printable back to text by the importers).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Expr {
    /// A number (finite).
    Number(f64),
    /// A variable.
    Var(Var),
    /// A prefix operator applied to an operand.
    Unary(UnaryOp, Box<Expr>),
    /// An infix operator.
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    /// A function call; as many arguments as the function's arity.
    Call(Function, Vec<Expr>),
}

impl Expr {
    /// Nesting depth (a number or variable is 1).
    #[must_use]
    pub fn depth(&self) -> usize {
        // Iterative on purpose: serde input may be deep enough to overflow a recursion.
        let mut deepest = 0;
        let mut stack: Vec<(&Expr, usize)> = alloc::vec![(self, 1)];
        while let Some((expr, depth)) = stack.pop() {
            deepest = deepest.max(depth);
            match expr {
                Expr::Number(_) | Expr::Var(_) => {}
                Expr::Unary(_, a) => stack.push((a, depth + 1)),
                Expr::Binary(_, a, b) => {
                    stack.push((a, depth + 1));
                    stack.push((b, depth + 1));
                }
                Expr::Call(_, args) => stack.extend(args.iter().map(|a| (a, depth + 1))),
            }
        }
        deepest
    }

    /// Calls `f` on every variable the expression reads.
    pub fn for_each_var(&self, f: &mut impl FnMut(Var)) {
        match self {
            Expr::Number(_) => {}
            Expr::Var(v) => f(*v),
            Expr::Unary(_, a) => a.for_each_var(f),
            Expr::Binary(_, a, b) => {
                a.for_each_var(f);
                b.for_each_var(f);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.for_each_var(f)),
        }
    }
}

/// One instruction of a compiled formula.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Instr {
    Number(f64),
    Var(Var),
    Unary(UnaryOp),
    Binary(BinaryOp),
    Call1(Function),
    Call2(Function),
}

/// A checked expression with its postfix program.
///
/// Build it with [`Formula::new`]; evaluate with [`Formula::eval`] (what plans do, on a
/// stack of [`Formula::max_stack`] values) or [`Formula::eval_with`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "Expr", into = "Expr")
)]
pub struct Formula {
    expr: Expr,
    /// Postfix: operands before their operator.
    program: Vec<Instr>,
    /// Deepest stack the program needs.
    max_stack: usize,
}

/// The values a formula reads.
#[derive(Clone, Copy, Debug)]
pub struct FormulaVars<'a> {
    /// Indexed by input.
    pub inputs: &'a [f64],
    /// Indexed by output.
    pub outputs: &'a [f64],
    /// The firing degree.
    pub degree: f64,
}

impl Formula {
    /// Checks and compiles `expr`.
    ///
    /// # Errors
    /// [`BuildError::InvalidParameter`] for a NaN number, a call with the wrong number of
    /// arguments, or nesting deeper than [`MAX_FORMULA_DEPTH`]. Variable indices are
    /// checked against the system by [`System::validate`](crate::System::validate).
    pub fn new(expr: Expr) -> Result<Formula> {
        let depth = expr.depth();
        if depth > MAX_FORMULA_DEPTH {
            return Err(invalid(format!(
                "nested {depth} deep, more than {MAX_FORMULA_DEPTH}"
            )));
        }
        let mut program = Vec::new();
        let max_stack = compile(&expr, &mut program)?;
        Ok(Formula {
            expr,
            program,
            max_stack,
        })
    }

    /// The expression.
    #[must_use]
    pub fn expr(&self) -> &Expr {
        &self.expr
    }

    /// Stack depth [`Formula::eval`] needs.
    #[must_use]
    pub fn max_stack(&self) -> usize {
        self.max_stack
    }

    /// True when the formula reads the firing degree.
    #[must_use]
    pub fn reads_degree(&self) -> bool {
        self.program
            .iter()
            .any(|i| matches!(i, Instr::Var(Var::Degree)))
    }

    /// True when the formula reads an output.
    #[must_use]
    pub fn reads_outputs(&self) -> bool {
        self.program
            .iter()
            .any(|i| matches!(i, Instr::Var(Var::Output(_))))
    }

    /// Evaluates on `stack` (at least [`Formula::max_stack`] long). Never allocates or
    /// fails; a variable index out of range reads NaN.
    ///
    /// # Panics
    /// When `stack` is shorter than [`Formula::max_stack`].
    #[inline]
    #[must_use]
    pub fn eval(&self, vars: &FormulaVars<'_>, stack: &mut [f64]) -> f64 {
        assert!(stack.len() >= self.max_stack, "formula stack too short");
        let mut top = 0usize;
        for &instr in &self.program {
            match instr {
                Instr::Number(v) => {
                    stack[top] = v;
                    top += 1;
                }
                Instr::Var(var) => {
                    stack[top] = match var {
                        Var::Input(i) => vars.inputs.get(i).copied().unwrap_or(f64::NAN),
                        Var::Output(i) => vars.outputs.get(i).copied().unwrap_or(f64::NAN),
                        Var::Degree => vars.degree,
                    };
                    top += 1;
                }
                Instr::Unary(op) => stack[top - 1] = unary(op, stack[top - 1]),
                Instr::Call1(f) => stack[top - 1] = call1(f, stack[top - 1]),
                Instr::Binary(op) => {
                    top -= 1;
                    stack[top - 1] = binary(op, stack[top - 1], stack[top]);
                }
                Instr::Call2(f) => {
                    top -= 1;
                    stack[top - 1] = call2(f, stack[top - 1], stack[top]);
                }
            }
        }
        debug_assert_eq!(top, 1, "a compiled formula leaves one value");
        stack[0]
    }

    /// [`Formula::eval`] with a stack of its own (allocates; for tests and one-off use).
    #[must_use]
    pub fn eval_with(&self, inputs: &[f64], outputs: &[f64], degree: f64) -> f64 {
        let mut stack = alloc::vec![0.0; self.max_stack];
        self.eval(
            &FormulaVars {
                inputs,
                outputs,
                degree,
            },
            &mut stack,
        )
    }
}

impl TryFrom<Expr> for Formula {
    type Error = BuildError;

    fn try_from(expr: Expr) -> Result<Formula> {
        Formula::new(expr)
    }
}

impl From<Formula> for Expr {
    fn from(formula: Formula) -> Expr {
        formula.expr
    }
}

fn invalid(detail: String) -> BuildError {
    BuildError::InvalidParameter {
        what: "formula",
        detail,
    }
}

/// Emits `expr` in postfix; returns the stack depth it needs. Depth is bounded by
/// [`MAX_FORMULA_DEPTH`], checked before.
fn compile(expr: &Expr, program: &mut Vec<Instr>) -> Result<usize> {
    Ok(match expr {
        Expr::Number(v) => {
            if v.is_nan() {
                return Err(invalid(String::from("a number is NaN")));
            }
            program.push(Instr::Number(*v));
            1
        }
        Expr::Var(v) => {
            program.push(Instr::Var(*v));
            1
        }
        Expr::Unary(op, a) => {
            let depth = compile(a, program)?;
            program.push(Instr::Unary(*op));
            depth
        }
        Expr::Binary(op, a, b) => {
            let depth_a = compile(a, program)?;
            let depth_b = compile(b, program)?;
            program.push(Instr::Binary(*op));
            depth_a.max(depth_b + 1)
        }
        Expr::Call(f, args) => {
            if args.len() != f.arity() {
                return Err(invalid(format!(
                    "{}() takes {} argument{}, given {}",
                    f.name(),
                    f.arity(),
                    if f.arity() == 1 { "" } else { "s" },
                    args.len()
                )));
            }
            let mut depth = 0;
            for (k, arg) in args.iter().enumerate() {
                depth = depth.max(compile(arg, program)? + k);
            }
            program.push(if f.arity() == 1 {
                Instr::Call1(*f)
            } else {
                Instr::Call2(*f)
            });
            depth
        }
    })
}

/// fuzzylite's `Op::isEq`.
#[inline]
fn is_eq(a: f64, b: f64) -> bool {
    a == b || libm::fabs(a - b) < FORMULA_MACHEPS || (a.is_nan() && b.is_nan())
}

#[inline]
fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

#[inline]
fn unary(op: UnaryOp, a: f64) -> f64 {
    match op {
        UnaryOp::Neg => -a,
        UnaryOp::Not => truth(!is_eq(a, 1.0)),
    }
}

#[inline]
fn binary(op: BinaryOp, a: f64, b: f64) -> f64 {
    match op {
        BinaryOp::Add => a + b,
        BinaryOp::Sub => a - b,
        BinaryOp::Mul => a * b,
        BinaryOp::Div => a / b,
        BinaryOp::Rem => fmod(a, b),
        BinaryOp::Pow => crate::math::powf(a, b),
        BinaryOp::And => truth(is_eq(a, 1.0) && is_eq(b, 1.0)),
        BinaryOp::Or => truth(is_eq(a, 1.0) || is_eq(b, 1.0)),
    }
}

/// C's fmod: `a - trunc(a / b) * b` computed exactly, sign of `a` (Rust's `%` on f64).
#[inline]
fn fmod(a: f64, b: f64) -> f64 {
    a % b
}

/// Calls the platform's libm with `std` (what fuzzylite's C++ calls), the `libm` crate
/// without.
macro_rules! libm_call {
    ($std:ident, $libm:ident, $($arg:expr),+) => {{
        #[cfg(feature = "std")]
        {
            f64::$std($($arg),+)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::$libm($($arg),+)
        }
    }};
}

#[inline]
fn call1(f: Function, a: f64) -> f64 {
    match f {
        Function::Sin => libm_call!(sin, sin, a),
        Function::Cos => libm_call!(cos, cos, a),
        Function::Tan => libm_call!(tan, tan, a),
        Function::Asin => libm_call!(asin, asin, a),
        Function::Acos => libm_call!(acos, acos, a),
        Function::Atan => libm_call!(atan, atan, a),
        Function::Sinh => libm_call!(sinh, sinh, a),
        Function::Cosh => libm_call!(cosh, cosh, a),
        Function::Tanh => libm_call!(tanh, tanh, a),
        Function::Asinh => libm_call!(asinh, asinh, a),
        Function::Acosh => libm_call!(acosh, acosh, a),
        Function::Atanh => libm_call!(atanh, atanh, a),
        Function::Exp => libm_call!(exp, exp, a),
        Function::Log => libm_call!(ln, log, a),
        Function::Log10 => libm_call!(log10, log10, a),
        Function::Log2 => libm_call!(log2, log2, a),
        Function::Log1p => libm_call!(ln_1p, log1p, a),
        Function::Sqrt => libm_call!(sqrt, sqrt, a),
        Function::Abs | Function::Fabs => libm::fabs(a),
        Function::Floor => libm::floor(a),
        Function::Ceil => libm::ceil(a),
        Function::Round => libm::round(a),
        _ => f64::NAN,
    }
}

#[inline]
fn call2(f: Function, a: f64, b: f64) -> f64 {
    match f {
        Function::Pow => crate::math::powf(a, b),
        Function::Atan2 => libm_call!(atan2, atan2, a, b),
        Function::Fmod => fmod(a, b),
        // fuzzylite's Op::min/max: NaN loses to a number.
        Function::Min => {
            if a.is_nan() {
                b
            } else if b.is_nan() || a < b {
                a
            } else {
                b
            }
        }
        Function::Max => {
            if a.is_nan() {
                b
            } else if b.is_nan() || a > b {
                a
            } else {
                b
            }
        }
        Function::Gt => truth(!is_eq(a, b) && a > b),
        Function::Ge => truth(is_eq(a, b) || a > b),
        Function::Eq => truth(is_eq(a, b)),
        Function::Neq => truth(!is_eq(a, b)),
        Function::Le => truth(is_eq(a, b) || a < b),
        Function::Lt => truth(!is_eq(a, b) && a < b),
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    fn num(v: f64) -> Expr {
        Expr::Number(v)
    }
    fn var(i: usize) -> Expr {
        Expr::Var(Var::Input(i))
    }
    fn bin(op: BinaryOp, a: Expr, b: Expr) -> Expr {
        Expr::Binary(op, Box::new(a), Box::new(b))
    }
    fn call(f: Function, args: Vec<Expr>) -> Expr {
        Expr::Call(f, args)
    }
    fn eval(expr: Expr, inputs: &[f64]) -> f64 {
        Formula::new(expr).unwrap().eval_with(inputs, &[], 0.5)
    }

    #[test]
    fn hand_values() {
        // sin(x)/x at 1 and 0.
        let sinc = bin(BinaryOp::Div, call(Function::Sin, vec![var(0)]), var(0));
        assert_eq!(eval(sinc.clone(), &[1.0]), 1f64.sin());
        assert!(eval(sinc, &[0.0]).is_nan()); // 0/0, IEEE
        assert_eq!(
            eval(bin(BinaryOp::Div, num(1.0), num(0.0)), &[]),
            f64::INFINITY
        );
        assert_eq!(
            eval(bin(BinaryOp::Div, num(-1.0), num(0.0)), &[]),
            f64::NEG_INFINITY
        );
        // 2 - 3 - 4 is left-associative; 2^3^2 = 2^9 right-associative by construction.
        let e = bin(
            BinaryOp::Sub,
            bin(BinaryOp::Sub, num(2.0), num(3.0)),
            num(4.0),
        );
        assert_eq!(eval(e, &[]), -5.0);
        let e = bin(
            BinaryOp::Pow,
            num(2.0),
            bin(BinaryOp::Pow, num(3.0), num(2.0)),
        );
        assert_eq!(eval(e, &[]), 512.0);
        assert_eq!(eval(bin(BinaryOp::Rem, num(-7.0), num(3.0)), &[]), -1.0);
        assert_eq!(
            eval(call(Function::Fmod, vec![num(7.5), num(2.0)]), &[]),
            1.5
        );
        assert_eq!(eval(call(Function::Round, vec![num(-2.5)]), &[]), -3.0);
        assert_eq!(eval(call(Function::Round, vec![num(2.5)]), &[]), 3.0);
        assert_eq!(
            eval(call(Function::Min, vec![var(0), num(2.0)]), &[f64::NAN]),
            2.0
        );
        assert_eq!(
            eval(call(Function::Max, vec![num(1.0), num(2.0)]), &[]),
            2.0
        );
        assert_eq!(eval(call(Function::Abs, vec![num(-3.0)]), &[]), 3.0);
        assert_eq!(
            eval(Expr::Unary(UnaryOp::Neg, Box::new(var(0))), &[4.0]),
            -4.0
        );
        assert!(eval(call(Function::Sqrt, vec![num(-1.0)]), &[]).is_nan());
    }

    #[test]
    fn comparisons_use_fuzzylite_tolerance() {
        let cmp = |f, a, b| eval(call(f, vec![num(a), num(b)]), &[]);
        assert_eq!(cmp(Function::Eq, 1.0, 1.0 + 1e-7), 1.0);
        assert_eq!(cmp(Function::Gt, 1.0 + 1e-7, 1.0), 0.0);
        assert_eq!(cmp(Function::Gt, 1.1, 1.0), 1.0);
        assert_eq!(cmp(Function::Ge, 1.0, 1.0 + 1e-7), 1.0);
        assert_eq!(cmp(Function::Lt, 0.5, 1.0), 1.0);
        assert_eq!(cmp(Function::Le, 2.0, 1.0), 0.0);
        assert_eq!(cmp(Function::Neq, 2.0, 1.0), 1.0);
        assert_eq!(
            eval(call(Function::Eq, vec![var(0), var(0)]), &[f64::NAN]),
            1.0
        );
        assert_eq!(eval(bin(BinaryOp::And, num(1.0), num(1.0)), &[]), 1.0);
        assert_eq!(eval(bin(BinaryOp::And, num(1.0), num(0.5)), &[]), 0.0);
        assert_eq!(eval(bin(BinaryOp::Or, num(0.0), num(1.0)), &[]), 1.0);
        assert_eq!(
            eval(Expr::Unary(UnaryOp::Not, Box::new(num(1.0))), &[]),
            0.0
        );
        assert_eq!(
            eval(Expr::Unary(UnaryOp::Not, Box::new(num(0.3))), &[]),
            1.0
        );
    }

    #[test]
    fn every_function_matches_rust() {
        let xs = [
            -2.5,
            -1.0,
            -0.3,
            0.0,
            0.4,
            0.9,
            1.0,
            2.0,
            7.25,
            f64::INFINITY,
        ];
        for &x in &xs {
            for f in Function::ALL.iter().copied().filter(|f| f.arity() == 1) {
                let expected = match f {
                    Function::Sin => x.sin(),
                    Function::Cos => x.cos(),
                    Function::Tan => x.tan(),
                    Function::Asin => x.asin(),
                    Function::Acos => x.acos(),
                    Function::Atan => x.atan(),
                    Function::Sinh => x.sinh(),
                    Function::Cosh => x.cosh(),
                    Function::Tanh => x.tanh(),
                    Function::Asinh => x.asinh(),
                    Function::Acosh => x.acosh(),
                    Function::Atanh => x.atanh(),
                    Function::Exp => x.exp(),
                    Function::Log => x.ln(),
                    Function::Log10 => x.log10(),
                    Function::Log2 => x.log2(),
                    Function::Log1p => x.ln_1p(),
                    Function::Sqrt => x.sqrt(),
                    Function::Abs | Function::Fabs => x.abs(),
                    Function::Floor => x.floor(),
                    Function::Ceil => x.ceil(),
                    Function::Round => x.round(),
                    _ => unreachable!("unary functions only"),
                };
                let got = eval(call(f, vec![num(x)]), &[]);
                assert!(
                    got == expected || (got.is_nan() && expected.is_nan()),
                    "{}({x}) = {got}, Rust says {expected}",
                    f.name()
                );
            }
            for &y in &xs {
                for (f, expected) in [
                    (Function::Pow, x.powf(y)),
                    (Function::Atan2, x.atan2(y)),
                    (Function::Fmod, x % y),
                ] {
                    let got = eval(call(f, vec![num(x), num(y)]), &[]);
                    assert!(
                        got == expected || (got.is_nan() && expected.is_nan()),
                        "{}({x}, {y}) = {got}, Rust says {expected}",
                        f.name()
                    );
                }
            }
        }
    }

    #[test]
    fn variables_and_degree() {
        let e = bin(
            BinaryOp::Add,
            Expr::Var(Var::Output(1)),
            bin(BinaryOp::Mul, Expr::Var(Var::Degree), var(0)),
        );
        let f = Formula::new(e).unwrap();
        assert!(f.reads_outputs() && f.reads_degree());
        assert_eq!(f.eval_with(&[3.0], &[0.0, 10.0], 0.5), 11.5);
        // Missing indices read NaN rather than panic.
        assert!(f.eval_with(&[], &[], 0.5).is_nan());
    }

    #[test]
    fn bad_formulas_are_errors() {
        assert!(Formula::new(call(Function::Sin, vec![])).is_err());
        assert!(Formula::new(call(Function::Pow, vec![num(1.0)])).is_err());
        assert!(Formula::new(num(f64::NAN)).is_err());
        let mut deep = num(1.0);
        for _ in 0..MAX_FORMULA_DEPTH {
            deep = Expr::Unary(UnaryOp::Neg, Box::new(deep));
        }
        assert!(Formula::new(deep).is_err());
    }

    #[test]
    fn stack_depth_is_exact() {
        // (1 + (2 + (3 + 4))) needs 4 slots; ((1 + 2) + 3) + 4 needs 2.
        let right = bin(
            BinaryOp::Add,
            num(1.0),
            bin(
                BinaryOp::Add,
                num(2.0),
                bin(BinaryOp::Add, num(3.0), num(4.0)),
            ),
        );
        assert_eq!(Formula::new(right).unwrap().max_stack(), 4);
        let left = bin(
            BinaryOp::Add,
            bin(
                BinaryOp::Add,
                bin(BinaryOp::Add, num(1.0), num(2.0)),
                num(3.0),
            ),
            num(4.0),
        );
        assert_eq!(Formula::new(left).unwrap().max_stack(), 2);
        let f = call(
            Function::Max,
            vec![num(1.0), bin(BinaryOp::Add, num(1.0), num(2.0))],
        );
        assert_eq!(Formula::new(f).unwrap().max_stack(), 3);
    }
}
