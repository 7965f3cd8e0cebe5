//! The statements and expressions the generator writes, and the one [`Emitter`] that
//! writes them through a language's [`Syntax`] (`c.rs`, `rust.rs`): the generator says what
//! to compute once, each language says how it is spelt.

use super::Float;

/// A parameter of a generated helper function.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Param<'a> {
    /// A number of the generated float type.
    Scalar(&'a str),
    /// A read-only array of numbers.
    Slice(&'a str),
    /// A count or an index.
    Count(&'a str),
}

/// How one target language spells the generator's statements.
pub(crate) trait Syntax {
    /// The float type's name (`double`, `f64`, ...).
    fn float_type(&self, float: Float) -> &'static str;
    /// A finite literal, already rounded to the float type and printed shortest.
    fn literal(&self, digits: &str, float: Float) -> String;
    /// Positive infinity and NaN of the float type.
    fn infinity(&self, float: Float) -> String;
    fn nan(&self, float: Float) -> String;
    /// `let` of a number, immutable or not.
    fn declare(&self, name: &str, value: &str, mutable: bool, float: Float) -> String;
    /// `let` of a count (`size_t`, `usize`).
    fn declare_count(&self, name: &str, value: &str, mutable: bool) -> String;
    /// `let` of a truth value.
    fn declare_bool(&self, name: &str, value: &str) -> String;
    /// `true` / `false`.
    fn boolean(&self, value: bool) -> &'static str;
    /// A local array of `n` numbers, every one `fill`.
    fn declare_array(&self, name: &str, n: usize, fill: &str, float: Float) -> String;
    /// A local array of `n` counts, every one 0.
    fn declare_count_array(&self, name: &str, n: usize) -> String;
    /// A constant table of numbers at file scope.
    fn table(&self, name: &str, values: &[String], float: Float) -> String;
    /// A constant table of counts at file scope.
    fn count_table(&self, name: &str, values: &[usize]) -> String;
    /// True when a number's sign bit is set (`signbit`, `is_sign_negative`).
    fn sign_negative(&self, value: &str) -> String;
    /// `if (cond) {`, `} else if (cond) {`, `} else {`.
    fn if_open(&self, cond: &str) -> String;
    fn else_if(&self, cond: &str) -> String;
    /// `for i in start..end {`.
    fn for_range(&self, var: &str, start: &str, end: &str) -> String;
    /// `for i in (start..end).rev() {` (start <= end).
    fn for_range_rev(&self, var: &str, start: &str, end: &str) -> String;
    /// A loop left only by `return`.
    fn loop_open(&self) -> &'static str;
    /// `while (cond) {`.
    fn while_open(&self, cond: &str) -> String;
    /// `cond ? a : b`, bracketed.
    fn select(&self, cond: &str, a: &str, b: &str) -> String;
    /// 1 where `cond` holds, else 0, as a count.
    fn count_of(&self, cond: &str) -> String;
    /// A count as a number.
    fn count_to_float(&self, count: &str, float: Float) -> String;
    /// A call of an elementary function (`exp`, `pow`, `sqrt`, `cos`, `log`, `fabs`).
    fn math(&self, function: &str, args: &[&str], float: Float) -> String;
    /// The opening line of a helper function returning a number (or a count).
    fn helper_open(
        &self,
        name: &str,
        params: &[Param<'_>],
        returns_count: bool,
        float: Float,
    ) -> String;
    /// An array argument passed to a helper.
    fn slice_arg(&self, name: &str) -> String;
    /// Leaves `eval` with every output NaN.
    fn refuse(&self) -> String;
    /// The previous value of output `k`, in the state argument of a stateful `eval`.
    fn previous(&self, k: usize) -> String;
}

/// Writes indented lines through a [`Syntax`].
pub(crate) struct Emitter<'s> {
    pub(crate) syntax: &'s dyn Syntax,
    pub(crate) float: Float,
    pub(crate) text: String,
    indent: usize,
    /// Numbers each temporary the generator asks for, so that names never clash.
    counter: usize,
}

impl<'s> Emitter<'s> {
    pub(crate) fn new(syntax: &'s dyn Syntax, float: Float) -> Self {
        Emitter {
            syntax,
            float,
            text: String::new(),
            indent: 0,
            counter: 0,
        }
    }

    /// A fresh name with `prefix`.
    pub(crate) fn fresh(&mut self, prefix: &str) -> String {
        self.counter += 1;
        format!("{prefix}{}", self.counter)
    }

    /// One line at the current indentation.
    pub(crate) fn line(&mut self, line: &str) {
        for _ in 0..self.indent {
            self.text.push_str("    ");
        }
        self.text.push_str(line);
        self.text.push('\n');
    }

    /// A line that opens a block.
    pub(crate) fn open(&mut self, line: &str) {
        self.line(line);
        self.indent += 1;
    }

    /// `}`.
    pub(crate) fn close(&mut self) {
        self.indent = self.indent.saturating_sub(1);
        self.line("}");
    }

    pub(crate) fn if_(&mut self, cond: &str) {
        let line = self.syntax.if_open(cond);
        self.open(&line);
    }

    pub(crate) fn else_if(&mut self, cond: &str) {
        self.indent = self.indent.saturating_sub(1);
        let line = self.syntax.else_if(cond);
        self.open(&line);
    }

    pub(crate) fn for_(&mut self, var: &str, start: &str, end: &str) {
        let line = self.syntax.for_range(var, start, end);
        self.open(&line);
    }

    pub(crate) fn for_rev(&mut self, var: &str, start: &str, end: &str) {
        let line = self.syntax.for_range_rev(var, start, end);
        self.open(&line);
    }

    pub(crate) fn while_(&mut self, cond: &str) {
        let line = self.syntax.while_open(cond);
        self.open(&line);
    }

    /// An immutable number.
    pub(crate) fn let_(&mut self, name: &str, value: &str) {
        let line = self.syntax.declare(name, value, false, self.float);
        self.line(&line);
    }

    /// A mutable number.
    pub(crate) fn var(&mut self, name: &str, value: &str) {
        let line = self.syntax.declare(name, value, true, self.float);
        self.line(&line);
    }

    pub(crate) fn count(&mut self, name: &str, value: &str, mutable: bool) {
        let line = self.syntax.declare_count(name, value, mutable);
        self.line(&line);
    }

    pub(crate) fn flag(&mut self, name: &str, value: bool) {
        let value = self.syntax.boolean(value);
        self.flag_of(name, value);
    }

    /// A truth value from an expression.
    pub(crate) fn flag_of(&mut self, name: &str, value: &str) {
        let line = self.syntax.declare_bool(name, value);
        self.line(&line);
    }

    pub(crate) fn array(&mut self, name: &str, n: usize, fill: &str) {
        let line = self.syntax.declare_array(name, n, fill, self.float);
        self.line(&line);
    }

    pub(crate) fn count_array(&mut self, name: &str, n: usize) {
        let line = self.syntax.declare_count_array(name, n);
        self.line(&line);
    }

    /// `target = value;`
    pub(crate) fn set(&mut self, target: &str, value: &str) {
        self.line(&format!("{target} = {value};"));
    }

    pub(crate) fn ret(&mut self, value: &str) {
        self.line(&format!("return {value};"));
    }

    pub(crate) fn comment(&mut self, text: &str) {
        self.line(&format!("// {text}"));
    }

    pub(crate) fn blank(&mut self) {
        self.text.push('\n');
    }

    /// A literal of the float type for `value` (rounded to it first).
    pub(crate) fn num(&self, value: f64) -> String {
        number(self.syntax, self.float, value)
    }

    pub(crate) fn nan(&self) -> String {
        self.syntax.nan(self.float)
    }

    pub(crate) fn select(&self, cond: &str, a: &str, b: &str) -> String {
        self.syntax.select(cond, a, b)
    }

    pub(crate) fn boolean(&self, value: bool) -> &'static str {
        self.syntax.boolean(value)
    }
}

/// A literal of `float` for `value`: rounded to the type, printed shortest (so it reads back
/// to the same bits), negative ones bracketed.
pub(crate) fn number(syntax: &dyn Syntax, float: Float, value: f64) -> String {
    let (finite, negative, digits) = match float {
        Float::F64 => (
            value.is_finite(),
            value.is_sign_negative(),
            format!("{:e}", value.abs()),
        ),
        Float::F32 => {
            let v = value as f32;
            (
                v.is_finite(),
                v.is_sign_negative(),
                format!("{:e}", v.abs()),
            )
        }
    };
    if value.is_nan() {
        return syntax.nan(float);
    }
    let body = if finite {
        syntax.literal(&digits, float)
    } else {
        syntax.infinity(float)
    };
    if negative {
        format!("(-{body})")
    } else {
        body
    }
}

/// An input or output of the generated interface: `(name, min, max)`.
pub(crate) type Variable = (String, f64, f64);

/// The variables' names as a list of literals, each quoted by `quote`.
pub(crate) fn names(vars: &[Variable], quote: impl Fn(&str) -> String) -> String {
    vars.iter()
        .map(|(n, _, _)| quote(n))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One bound of each variable (`pick`) as a list of literals of `float`.
pub(crate) fn bounds(
    syntax: &dyn Syntax,
    float: Float,
    vars: &[Variable],
    pick: fn(&Variable) -> f64,
) -> String {
    vars.iter()
        .map(|v| number(syntax, float, pick(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Conditions joined by the operator `or`, each bracketed; `none` where there are none.
pub(crate) fn any_of(conditions: &[String], or: &str, none: &str) -> String {
    if conditions.is_empty() {
        return none.to_string();
    }
    let parts: Vec<String> = conditions.iter().map(|c| format!("({c})")).collect();
    parts.join(or)
}
