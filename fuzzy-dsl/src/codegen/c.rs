//! C99 spelling of the generated code, and the layout of `NAME.h` and `NAME.c`.

use super::syntax::{any_of, bounds, names, Param, Syntax, Variable};
use super::{Float, Interface};
use std::fmt::Write as _;

/// C99.
pub(crate) struct C;

impl Syntax for C {
    fn float_type(&self, float: Float) -> &'static str {
        match float {
            Float::F64 => "double",
            Float::F32 => "float",
        }
    }

    fn literal(&self, digits: &str, float: Float) -> String {
        match float {
            Float::F64 => digits.to_string(),
            Float::F32 => format!("{digits}f"),
        }
    }

    fn infinity(&self, float: Float) -> String {
        format!("(({})INFINITY)", self.float_type(float))
    }

    fn nan(&self, float: Float) -> String {
        format!("(({})NAN)", self.float_type(float))
    }

    fn declare(&self, name: &str, value: &str, mutable: bool, float: Float) -> String {
        let constness = if mutable { "" } else { "const " };
        format!("{constness}{} {name} = {value};", self.float_type(float))
    }

    fn declare_count(&self, name: &str, value: &str, mutable: bool) -> String {
        let constness = if mutable { "" } else { "const " };
        format!("{constness}size_t {name} = {value};")
    }

    fn declare_bool(&self, name: &str, value: &str) -> String {
        format!("int {name} = {value};")
    }

    fn boolean(&self, value: bool) -> &'static str {
        if value {
            "1"
        } else {
            "0"
        }
    }

    fn declare_array(&self, name: &str, n: usize, fill: &str, float: Float) -> String {
        let t = self.float_type(float);
        if fill == "0" {
            format!("{t} {name}[{n}] = {{0}};")
        } else {
            format!("{t} {name}[{n}]; for (size_t i_ = 0; i_ < {n}; i_++) {name}[i_] = {fill};")
        }
    }

    fn declare_count_array(&self, name: &str, n: usize) -> String {
        format!("size_t {name}[{n}] = {{0}};")
    }

    fn table(&self, name: &str, values: &[String], float: Float) -> String {
        let mut text = format!(
            "static const {} {name}[{}] = {{\n",
            self.float_type(float),
            values.len()
        );
        for chunk in values.chunks(6) {
            let _ = writeln!(text, "    {},", chunk.join(", "));
        }
        text.push_str("};\n");
        text
    }

    fn count_table(&self, name: &str, values: &[usize]) -> String {
        let values: Vec<String> = values.iter().map(usize::to_string).collect();
        let mut text = format!("static const size_t {name}[{}] = {{\n", values.len());
        for chunk in values.chunks(12) {
            let _ = writeln!(text, "    {},", chunk.join(", "));
        }
        text.push_str("};\n");
        text
    }

    fn sign_negative(&self, value: &str) -> String {
        format!("(signbit({value}) != 0)")
    }

    fn if_open(&self, cond: &str) -> String {
        format!("if ({cond}) {{")
    }

    fn else_if(&self, cond: &str) -> String {
        format!("}} else if ({cond}) {{")
    }

    fn for_range(&self, var: &str, start: &str, end: &str) -> String {
        format!("for (size_t {var} = {start}; {var} < {end}; {var}++) {{")
    }

    fn for_range_rev(&self, var: &str, start: &str, end: &str) -> String {
        format!("for (size_t {var} = {end}; {var}-- > {start};) {{")
    }

    fn loop_open(&self) -> &'static str {
        "for (;;) {"
    }

    fn while_open(&self, cond: &str) -> String {
        format!("while ({cond}) {{")
    }

    fn select(&self, cond: &str, a: &str, b: &str) -> String {
        format!("(({cond}) ? ({a}) : ({b}))")
    }

    fn count_of(&self, cond: &str) -> String {
        format!("((size_t)({cond}))")
    }

    fn count_to_float(&self, count: &str, float: Float) -> String {
        format!("(({}){count})", self.float_type(float))
    }

    fn math(&self, function: &str, args: &[&str], float: Float) -> String {
        let suffix = match float {
            Float::F64 => "",
            Float::F32 => "f",
        };
        format!("{function}{suffix}({})", args.join(", "))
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
                Param::Scalar(n) => format!("{t} {n}"),
                Param::Slice(n) => format!("const {t} *{n}"),
                Param::Count(n) => format!("size_t {n}"),
            })
            .collect();
        let ret = if returns_count { "size_t" } else { t };
        format!("static {ret} {name}({}) {{", list.join(", "))
    }

    fn slice_arg(&self, name: &str) -> String {
        name.to_string()
    }

    fn previous(&self, k: usize) -> String {
        format!("state->previous[{k}]")
    }

    fn refuse(&self) -> String {
        "refuse(out); return;".to_string()
    }
}

/// `NAME.h` and `NAME.c` from the generated parts.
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
        uses_math,
        stateful,
    } = interface;
    let t = C.float_type(*float);
    let upper = name.to_ascii_uppercase();
    let (n_in, n_out) = (inputs.len(), outputs.len());
    let names = |vars: &[Variable]| names(vars, |n| format!("\"{}\"", escape(n)));
    let (state_param, state_arg, state_decl, state_def) = if *stateful {
        (
            format!("{name}_state *state, "),
            "state, ",
            format!(
                "/* The state between calls: the previous outputs, which the no-fire policy\n   \
                 'previous' and formulas reading outputs not yet computed read. */\n\
                 typedef struct {{ {t} previous[{upper}_OUTPUTS]; }} {name}_state;\n\n\
                 /* Resets a state: no previous output yet (NaN). */\n\
                 void {name}_state_init({name}_state *state);\n\n"
            ),
            format!(
                "void {name}_state_init({name}_state *state) {{\n    \
                 for (size_t k = 0; k < {upper}_OUTPUTS; k++) state->previous[k] = {};\n}}\n\n",
                C.nan(*float)
            ),
        )
    } else {
        (String::new(), "", String::new(), String::new())
    };
    let mut h = String::new();
    let _ = write!(
        h,
        "{header}\n#ifndef {upper}_H\n#define {upper}_H\n\n#include <stddef.h>\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         #define {upper}_INPUTS {n_in}\n#define {upper}_OUTPUTS {n_out}\n\n\
         /* Names and ranges, indexed like the arrays of {name}_eval. */\n\
         extern const char *const {name}_input_names[{upper}_INPUTS];\n\
         extern const {t} {name}_input_min[{upper}_INPUTS];\n\
         extern const {t} {name}_input_max[{upper}_INPUTS];\n\
         extern const char *const {name}_output_names[{upper}_OUTPUTS];\n\
         extern const {t} {name}_output_min[{upper}_OUTPUTS];\n\
         extern const {t} {name}_output_max[{upper}_OUTPUTS];\n\n\
         {state_decl}\
         /* One point: in[i] is input i, out[k] receives output k. */\n\
         void {name}_eval({state_param}const {t} in[{upper}_INPUTS], {t} out[{upper}_OUTPUTS]);\n\n\
         /* n points by columns: in[i][j] is input i of point j, out[k][j] receives output k. */\n\
         void {name}_eval_batch({state_param}size_t n, const {t} *const in[], {t} *const out[]);\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n#endif\n"
    );
    let mut c = String::new();
    let math = if *uses_math {
        "#include <math.h>\n"
    } else {
        "#include <math.h> /* NAN and INFINITY only: no libm call */\n"
    };
    let bounds = |vars: &[Variable], pick: fn(&Variable) -> f64| bounds(&C, *float, vars, pick);
    // Straight-line code is inlined into the batch's loop, which vectorizes then; code
    // optimized for size keeps one copy.
    let loops = has_loops(interface);
    let inline = if loops {
        format!("#define {upper}_INLINE\n\n")
    } else {
        format!(
            "#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)\n\
             #define {upper}_INLINE inline __attribute__((always_inline))\n\
             #else\n#define {upper}_INLINE inline\n#endif\n\n"
        )
    };
    let _ = write!(
        c,
        "{header}\n{math}#include <stddef.h>\n#include \"{name}.h\"\n\n\
         const char *const {name}_input_names[{upper}_INPUTS] = {{{}}};\n\
         const {t} {name}_input_min[{upper}_INPUTS] = {{{}}};\n\
         const {t} {name}_input_max[{upper}_INPUTS] = {{{}}};\n\
         const char *const {name}_output_names[{upper}_OUTPUTS] = {{{}}};\n\
         const {t} {name}_output_min[{upper}_OUTPUTS] = {{{}}};\n\
         const {t} {name}_output_max[{upper}_OUTPUTS] = {{{}}};\n\n\
         {state_def}\
         static void refuse({t} out[{upper}_OUTPUTS]) {{\n    \
         for (size_t k = 0; k < {upper}_OUTPUTS; k++) out[k] = {};\n}}\n\n\
         {helpers}{tables}\
         /* True where the engine refuses the point (every output NaN); `point` assumes not. */\n\
         static int refused(const {t} in[{upper}_INPUTS]) {{\n    return {};\n}}\n\n\
         {inline}\
         /* One admitted point. */\n\
         static {upper}_INLINE void point({state_param}const {t} in[{upper}_INPUTS], {t} out[{upper}_OUTPUTS]) {{\n{body}}}\n\n\
         void {name}_eval({state_param}const {t} in[{upper}_INPUTS], {t} out[{upper}_OUTPUTS]) {{\n    \
         if (refused(in)) {{\n        refuse(out);\n        return;\n    }}\n    \
         point({state_arg}in, out);\n}}\n\n\
         void {name}_eval_batch({state_param}size_t n, const {t} *const in[], {t} *const out[]) {{\n{}}}\n",
        names(inputs),
        bounds(inputs, |v| v.1),
        bounds(inputs, |v| v.2),
        names(outputs),
        bounds(outputs, |v| v.1),
        bounds(outputs, |v| v.2),
        C.nan(*float),
        // `|`, not `||`: no branch in a batch's loop.
        any_of(refusals, " | ", "0"),
        batch_body(interface, state_arg, loops),
    );
    vec![(format!("{name}.h"), h), (format!("{name}.c"), c)]
}

/// True when the helpers or the body loop (C spells every loop the generator writes
/// `for (` or `while (`).
fn has_loops(interface: &Interface<'_>) -> bool {
    [&interface.helpers, &interface.body]
        .iter()
        .any(|text| text.contains("for (") || text.contains("while ("))
}

/// The statements of `NAME_eval_batch`. Where the code has no loop, every point goes
/// through `point` in a loop without a branch out, which the compiler can vectorize across
/// points (restrict columns: an output column never aliases an input one); straight-line
/// arithmetic is harmless on a refused point, whose outputs a second pass overwrites with
/// NaN. A stateful system's points depend on the ones before, and a loop (sampling,
/// sorting, iterating) is not to be run on a refused point, so those evaluate point by
/// point through `NAME_eval`.
fn batch_body(interface: &Interface<'_>, state_arg: &str, loops: bool) -> String {
    let Interface {
        name,
        float,
        inputs,
        outputs,
        stateful,
        ..
    } = interface;
    let t = C.float_type(*float);
    let upper = name.to_ascii_uppercase();
    let mut text = String::new();
    if *stateful || loops {
        let _ = write!(
            text,
            "    for (size_t j = 0; j < n; j++) {{\n        \
             {t} x[{upper}_INPUTS];\n        {t} y[{upper}_OUTPUTS];\n        \
             for (size_t i = 0; i < {upper}_INPUTS; i++) x[i] = in[i][j];\n        \
             {name}_eval({state_arg}x, y);\n        \
             for (size_t k = 0; k < {upper}_OUTPUTS; k++) out[k][j] = y[k];\n    }}\n"
        );
        return text;
    }
    for i in 0..inputs.len() {
        let _ = writeln!(text, "    const {t} *restrict in{i} = in[{i}];");
    }
    for k in 0..outputs.len() {
        let _ = writeln!(text, "    {t} *restrict out{k} = out[{k}];");
    }
    let row: Vec<String> = (0..inputs.len()).map(|i| format!("in{i}[j]")).collect();
    let row = row.join(", ");
    let _ = write!(
        text,
        "    for (size_t j = 0; j < n; j++) {{\n        \
         const {t} x[{upper}_INPUTS] = {{{row}}};\n        {t} y[{upper}_OUTPUTS];\n        \
         point(x, y);\n"
    );
    for k in 0..outputs.len() {
        let _ = writeln!(text, "        out{k}[j] = y[{k}];");
    }
    let _ = write!(
        text,
        "    }}\n    for (size_t j = 0; j < n; j++) {{\n        \
         const {t} x[{upper}_INPUTS] = {{{row}}};\n        \
         if (refused(x)) {{\n"
    );
    for k in 0..outputs.len() {
        let _ = writeln!(text, "            out{k}[j] = {};", C.nan(*float));
    }
    text.push_str("        }\n    }\n");
    text
}

/// A C string literal's contents.
fn escape(text: &str) -> String {
    text.chars()
        .flat_map(|ch| match ch {
            '"' => vec!['\\', '"'],
            '\\' => vec!['\\', '\\'],
            c if c.is_ascii_graphic() || c == ' ' => vec![c],
            _ => vec!['?'],
        })
        .collect()
}

/// A block comment from comment lines.
pub(crate) fn comment(lines: &[String]) -> String {
    let mut text = String::from("/*\n");
    for line in lines {
        let _ = writeln!(text, " * {}", line.replace("*/", "* /"));
    }
    text.push_str(" */\n");
    text
}
