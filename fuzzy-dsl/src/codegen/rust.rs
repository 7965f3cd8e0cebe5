//! Rust spelling of the generated code (`#![no_std]`-compatible, `libm` for the elementary
//! functions), and the layout of `NAME.rs`.

use super::syntax::{any_of, bounds, names, Param, Syntax, Variable};
use super::{Float, Interface};
use std::fmt::Write as _;

/// Rust, no `std`.
pub(crate) struct Rust;

impl Syntax for Rust {
    fn float_type(&self, float: Float) -> &'static str {
        match float {
            Float::F64 => "f64",
            Float::F32 => "f32",
        }
    }

    fn literal(&self, digits: &str, float: Float) -> String {
        format!("{digits}_{}", self.float_type(float))
    }

    fn infinity(&self, float: Float) -> String {
        format!("{}::INFINITY", self.float_type(float))
    }

    fn nan(&self, float: Float) -> String {
        format!("{}::NAN", self.float_type(float))
    }

    fn declare(&self, name: &str, value: &str, mutable: bool, float: Float) -> String {
        let m = if mutable { "mut " } else { "" };
        format!("let {m}{name}: {} = {value};", self.float_type(float))
    }

    fn declare_count(&self, name: &str, value: &str, mutable: bool) -> String {
        let m = if mutable { "mut " } else { "" };
        format!("let {m}{name}: usize = {value};")
    }

    fn declare_bool(&self, name: &str, value: &str) -> String {
        format!("let mut {name}: bool = {value};")
    }

    fn boolean(&self, value: bool) -> &'static str {
        if value {
            "true"
        } else {
            "false"
        }
    }

    fn declare_array(&self, name: &str, n: usize, fill: &str, float: Float) -> String {
        let t = self.float_type(float);
        let fill = if fill == "0" {
            format!("0.0_{t}")
        } else {
            fill.to_string()
        };
        format!("let mut {name}: [{t}; {n}] = [{fill}; {n}];")
    }

    fn declare_count_array(&self, name: &str, n: usize) -> String {
        format!("let mut {name}: [usize; {n}] = [0; {n}];")
    }

    fn table(&self, name: &str, values: &[String], float: Float) -> String {
        let mut text = format!(
            "static {name}: [{}; {}] = [\n",
            self.float_type(float),
            values.len()
        );
        for chunk in values.chunks(6) {
            let _ = writeln!(text, "    {},", chunk.join(", "));
        }
        text.push_str("];\n");
        text
    }

    fn count_table(&self, name: &str, values: &[usize]) -> String {
        let values: Vec<String> = values.iter().map(usize::to_string).collect();
        let mut text = format!("static {name}: [usize; {}] = [\n", values.len());
        for chunk in values.chunks(12) {
            let _ = writeln!(text, "    {},", chunk.join(", "));
        }
        text.push_str("];\n");
        text
    }

    fn sign_negative(&self, value: &str) -> String {
        format!("({value}).is_sign_negative()")
    }

    fn if_open(&self, cond: &str) -> String {
        format!("if {cond} {{")
    }

    fn else_if(&self, cond: &str) -> String {
        format!("}} else if {cond} {{")
    }

    fn for_range(&self, var: &str, start: &str, end: &str) -> String {
        format!("for {var} in {start}..{end} {{")
    }

    fn for_range_rev(&self, var: &str, start: &str, end: &str) -> String {
        format!("for {var} in ({start}..{end}).rev() {{")
    }

    fn loop_open(&self) -> &'static str {
        "loop {"
    }

    fn while_open(&self, cond: &str) -> String {
        format!("while {cond} {{")
    }

    fn select(&self, cond: &str, a: &str, b: &str) -> String {
        format!("(if {cond} {{ {a} }} else {{ {b} }})")
    }

    fn count_of(&self, cond: &str) -> String {
        format!("(({cond}) as usize)")
    }

    fn count_to_float(&self, count: &str, float: Float) -> String {
        format!("({count} as {})", self.float_type(float))
    }

    fn math(&self, function: &str, args: &[&str], float: Float) -> String {
        let suffix = match float {
            Float::F64 => "",
            Float::F32 => "f",
        };
        format!("libm::{function}{suffix}({})", args.join(", "))
    }

    fn helper_open(
        &self,
        name: &str,
        params: &[Param<'_>],
        returns_count: bool,
        float: Float,
    ) -> String {
        let t = self.float_type(float);
        let list: Vec<String> = params
            .iter()
            .map(|p| match p {
                Param::Scalar(n) => format!("{n}: {t}"),
                Param::Slice(n) => format!("{n}: &[{t}]"),
                Param::Count(n) => format!("{n}: usize"),
            })
            .collect();
        let ret = if returns_count { "usize" } else { t };
        format!("#[inline]\nfn {name}({}) -> {ret} {{", list.join(", "))
    }

    fn slice_arg(&self, name: &str) -> String {
        format!("&{name}")
    }

    fn previous(&self, k: usize) -> String {
        format!("state.previous[{k}]")
    }

    fn refuse(&self) -> String {
        "return [NAN; OUTPUTS];".to_string()
    }
}

/// `NAME.rs` from the generated parts.
pub(crate) fn files(interface: &Interface<'_>) -> Vec<(String, String)> {
    let Interface {
        name,
        float,
        header,
        helpers,
        tables,
        body,
        refusals,
        inputs,
        outputs,
        uses_math: _,
        stateful,
    } = interface;
    let t = Rust.float_type(*float);
    let names = |vars: &[Variable]| names(vars, |n| format!("{n:?}"));
    let bounds = |vars: &[Variable], pick: fn(&Variable) -> f64| bounds(&Rust, *float, vars, pick);
    let (n_in, n_out) = (inputs.len(), outputs.len());
    let (state_param, state_arg, state_decl) = if *stateful {
        (
            "state: &mut State, ",
            "state, ",
            format!(
                "/// The state between calls: the previous outputs, which the no-fire policy\n\
                 /// 'previous' and formulas reading outputs not yet computed read. One state\n\
                 /// per stream of points.\n\
                 #[derive(Clone, Copy, Debug)]\n\
                 pub struct State {{\n    previous: [{t}; OUTPUTS],\n}}\n\n\
                 impl State {{\n    \
                 /// A fresh state: no previous output yet (NaN).\n    \
                 #[must_use]\n    \
                 pub const fn new() -> Self {{\n        State {{ previous: [NAN; OUTPUTS] }}\n    }}\n}}\n\n\
                 impl Default for State {{\n    fn default() -> Self {{\n        State::new()\n    }}\n}}\n\n"
            ),
        )
    } else {
        ("", "", String::new())
    };
    let mut text = String::new();
    let _ = write!(
        text,
        "{header}\n\
         // Generated: parentheses, ranges and names are kept as the generator writes them.\n\
         #![allow(unused_parens, unused_mut, unused_variables, unused_assignments, dead_code, non_snake_case)]\n\
         #![allow(clippy::all)]\n\n\
         /// Number of inputs.\npub const INPUTS: usize = {n_in};\n\
         /// Number of outputs.\npub const OUTPUTS: usize = {n_out};\n\
         /// Input names, in the order of `eval`'s argument.\n\
         pub const INPUT_NAMES: [&str; INPUTS] = [{}];\n\
         /// Lower ends of the input ranges.\npub const INPUT_MIN: [{t}; INPUTS] = [{}];\n\
         /// Upper ends of the input ranges.\npub const INPUT_MAX: [{t}; INPUTS] = [{}];\n\
         /// Output names, in the order of `eval`'s result.\n\
         pub const OUTPUT_NAMES: [&str; OUTPUTS] = [{}];\n\
         /// Lower ends of the output ranges.\npub const OUTPUT_MIN: [{t}; OUTPUTS] = [{}];\n\
         /// Upper ends of the output ranges.\npub const OUTPUT_MAX: [{t}; OUTPUTS] = [{}];\n\n\
         const NAN: {t} = {t}::NAN;\n\n\
         {state_decl}\
         {helpers}{tables}\
         /// True where the engine refuses the point (every output NaN).\n\
         fn refused(input: &[{t}; INPUTS]) -> bool {{\n    {}\n}}\n\n\
         /// Evaluates one point: `input[i]` is input `i`; output `k` is element `k`.\n\
         #[must_use]\n\
         pub fn eval({state_param}input: &[{t}; INPUTS]) -> [{t}; OUTPUTS] {{\n    \
         if refused(input) {{\n        return [NAN; OUTPUTS];\n    }}\n    \
         let mut out: [{t}; OUTPUTS] = [0.0; OUTPUTS];\n{body}    out\n}}\n\n\
         /// Evaluates points by columns: `input[i][j]` is input `i` of point `j`, and\n\
         /// `output[k][j]` receives output `k`. Evaluates as many points as the shortest\n\
         /// column holds, in order.\n\
         pub fn eval_batch({state_param}input: &[&[{t}]; INPUTS], output: &mut [&mut [{t}]; OUTPUTS]) {{\n    \
         let mut n = usize::MAX;\n    \
         for column in input.iter() {{\n        n = n.min(column.len());\n    }}\n    \
         for column in output.iter() {{\n        n = n.min(column.len());\n    }}\n    \
         if n == usize::MAX {{\n        return;\n    }}\n    \
         for j in 0..n {{\n        \
         let mut x: [{t}; INPUTS] = [0.0; INPUTS];\n        \
         for i in 0..INPUTS {{\n            x[i] = input[i][j];\n        }}\n        \
         let y = eval({state_arg}&x);\n        \
         for k in 0..OUTPUTS {{\n            output[k][j] = y[k];\n        }}\n    }}\n}}\n",
        names(inputs),
        bounds(inputs, |v| v.1),
        bounds(inputs, |v| v.2),
        names(outputs),
        bounds(outputs, |v| v.1),
        bounds(outputs, |v| v.2),
        any_of(refusals, " || ", "false"),
    );
    vec![(format!("{name}.rs"), text)]
}

/// Line comments from comment lines.
pub(crate) fn comment(lines: &[String]) -> String {
    let mut text = String::new();
    for line in lines {
        let _ = writeln!(text, "//! {line}");
    }
    text
}
