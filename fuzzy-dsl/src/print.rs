//! The canonical pretty-printer (`fuzzy fmt`): an AST back to source text.
//!
//! The layout is fixed: two-space indentation, one item per line, `=` aligned within a
//! block, table columns aligned, a blank line between top-level items (not between
//! consecutive `let`s), settings before terms. Parentheses appear only where precedence
//! needs them. Comments come back in source order: a comment that followed code on its
//! line trails the line printed before it, the others stand on their own line.
//! `parse(print(file))` equals `file` (spans aside), and printing is idempotent.

use std::fmt::Write as _;

use crate::ast::{
    Antecedent, Arg, ArgValue, Call, Comment, Expr, File, Item, LowerModifier, MfTerm, Proposition,
    Rule, RuleEntry, Setting, Table, Term, TermBody, Value, VarBlock,
};

/// Prints a file in the canonical layout.
#[must_use]
pub fn print(file: &File) -> String {
    let mut printer = Printer {
        out: String::new(),
        comments: &file.comments,
        next_comment: 0,
    };
    printer.file(file);
    printer.out
}

struct Printer<'a> {
    out: String,
    /// In source order; those before `next_comment` are printed.
    comments: &'a [Comment],
    next_comment: usize,
}

const INDENT: &str = "  ";

impl Printer<'_> {
    /// Prints the comments that start before `pos`.
    fn comments_before(&mut self, pos: usize, indent: &str) {
        while let Some(comment) = self.comments.get(self.next_comment) {
            if comment.span.start >= pos {
                break;
            }
            self.next_comment += 1;
            let last_line_has_code = self
                .out
                .strip_suffix('\n')
                .map(|body| body.rsplit('\n').next().unwrap_or(body))
                .is_some_and(|line| {
                    let line = line.trim_start();
                    !line.is_empty() && !line.starts_with('#')
                });
            if comment.trailing && last_line_has_code {
                self.out.pop();
                let _ = writeln!(self.out, "  #{}", comment.text);
            } else {
                let _ = writeln!(self.out, "{indent}#{}", comment.text);
            }
        }
    }

    /// Attaches the trailing comments that start before `pos` to the last line.
    fn trailing_before(&mut self, pos: usize) {
        while self
            .comments
            .get(self.next_comment)
            .is_some_and(|comment| comment.trailing && comment.span.start < pos)
        {
            let end = self.comments[self.next_comment].span.end;
            self.comments_before(end, "");
        }
    }

    fn file(&mut self, file: &File) {
        let mut previous: Option<&Item> = None;
        let mut idx = 0;
        while idx < file.items.len() {
            let item = &file.items[idx];
            // A comment trailing the previous item's last line goes before the blank line.
            self.trailing_before(item.span().start);
            if previous
                .is_some_and(|prev| !(matches!(prev, Item::Let(_)) && matches!(item, Item::Let(_))))
            {
                self.out.push('\n');
            }
            if let Item::Let(_) = item {
                // Consecutive `let`s form one aligned group.
                let group_end = file.items[idx..]
                    .iter()
                    .position(|item| !matches!(item, Item::Let(_)))
                    .map_or(file.items.len(), |len| idx + len);
                let width = file.items[idx..group_end]
                    .iter()
                    .filter_map(|item| match item {
                        Item::Let(binding) => Some(binding.name.name.len()),
                        _ => None,
                    })
                    .max()
                    .unwrap_or(0);
                for item in &file.items[idx..group_end] {
                    if let Item::Let(binding) = item {
                        self.comments_before(binding.span.start, "");
                        let _ = writeln!(
                            self.out,
                            "let {:width$} = {}",
                            binding.name.name,
                            expr(&binding.value)
                        );
                    }
                }
                previous = file.items.get(group_end - 1);
                idx = group_end;
                continue;
            }
            self.comments_before(item.span().start, "");
            match item {
                Item::Let(_) => unreachable!("handled above"),
                Item::System(system) => {
                    self.out.push_str("system ");
                    if let Some(name) = &system.name {
                        let _ = write!(self.out, "{} ", quote(&name.value));
                    }
                    self.out.push_str("{\n");
                    self.settings(&system.settings, INDENT, 0);
                    self.close(system.span.end, "");
                }
                Item::Input(block) => self.var_block("input", block),
                Item::Output(block) => self.var_block("output", block),
                Item::Rules(rules) => {
                    self.out.push_str("rules ");
                    if let Some(name) = &rules.name {
                        let _ = write!(self.out, "{} ", quote(&name.value));
                    }
                    self.out.push_str("{\n");
                    for entry in &rules.entries {
                        match entry {
                            RuleEntry::Rule(rule) => {
                                self.comments_before(rule.span.start, INDENT);
                                let _ = writeln!(self.out, "{INDENT}{}", print_rule(rule));
                            }
                            RuleEntry::Table(table) => self.table(table),
                        }
                    }
                    self.close(rules.span.end, "");
                }
            }
            previous = Some(item);
            idx += 1;
        }
        self.comments_before(usize::MAX, "");
    }

    /// Prints the comments left inside a block, then its closing brace.
    fn close(&mut self, block_end: usize, indent: &str) {
        self.comments_before(block_end.saturating_sub(1), &format!("{indent}{INDENT}"));
        let _ = writeln!(self.out, "{indent}}}");
    }

    /// Prints settings with their `=` aligned at least at `min_width`.
    fn settings(&mut self, settings: &[Setting], indent: &str, min_width: usize) {
        let width = settings
            .iter()
            .map(|setting| setting.key.name.len())
            .max()
            .unwrap_or(0)
            .max(min_width);
        for setting in settings {
            self.comments_before(setting.span.start, indent);
            let _ = writeln!(
                self.out,
                "{indent}{:width$} = {}",
                setting.key.name,
                value(&setting.value)
            );
        }
    }

    fn var_block(&mut self, keyword: &str, block: &VarBlock) {
        let _ = write!(self.out, "{keyword} {}", block.name.name);
        if let Some(range) = &block.range {
            let _ = write!(self.out, " in [{}, {}]", expr(&range.lo), expr(&range.hi));
        }
        self.out.push_str(" {\n");
        let width = block
            .terms
            .iter()
            .map(|term| term.name.name.len())
            .max()
            .unwrap_or(0);
        self.settings(&block.settings, INDENT, 0);
        for term in &block.terms {
            self.comments_before(term.span.start, INDENT);
            let _ = writeln!(
                self.out,
                "{INDENT}{:width$} = {}",
                term.name.name,
                term_body(term)
            );
        }
        self.close(block.span.end, "");
    }

    fn table(&mut self, table: &Table) {
        self.comments_before(table.span.start, INDENT);
        let indent = format!("{INDENT}{INDENT}");
        let _ = writeln!(
            self.out,
            "{INDENT}table {}[{}, {}] {{",
            table.output.name, table.row_var.name, table.column_var.name
        );
        let label_width = table
            .rows
            .iter()
            .map(|row| row.label.name.len() + 1)
            .max()
            .unwrap_or(0);
        let n_columns = table
            .rows
            .iter()
            .map(|row| row.cells.len())
            .max()
            .unwrap_or(0)
            .max(table.columns.len());
        let mut widths = vec![0; n_columns];
        for (idx, column) in table.columns.iter().enumerate() {
            widths[idx] = column.name.len();
        }
        for row in &table.rows {
            for (idx, cell) in row.cells.iter().enumerate() {
                widths[idx] = widths[idx].max(cell_text(cell.term.as_ref()).len());
            }
        }
        let mut line = format!("{indent}{:label_width$}", "");
        for (column, width) in table.columns.iter().zip(&widths) {
            let _ = write!(line, "  {:width$}", column.name);
        }
        let _ = writeln!(self.out, "{}", line.trim_end());
        for row in &table.rows {
            self.comments_before(row.span.start, &indent);
            let mut line = format!("{indent}{:label_width$}", format!("{}:", row.label.name));
            for (cell, width) in row.cells.iter().zip(&widths) {
                let _ = write!(line, "  {:width$}", cell_text(cell.term.as_ref()));
            }
            let _ = writeln!(self.out, "{}", line.trim_end());
        }
        self.close(table.span.end, INDENT);
    }
}

fn cell_text(term: Option<&crate::ast::Ident>) -> &str {
    term.map_or("-", |term| term.name.as_str())
}

fn quote(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            _ => out.push(c),
        }
    }
    out.push('"');
    out
}

fn value(value: &Value) -> String {
    match value {
        Value::Expr(e) => expr(e),
        Value::Call(c) => call(c),
    }
}

fn call(call: &Call) -> String {
    let args: Vec<String> = call.args.iter().map(arg).collect();
    format!("{}({})", call.name.name, args.join(", "))
}

fn arg(arg: &Arg) -> String {
    let value = match &arg.value {
        ArgValue::Expr(e) => expr(e),
        ArgValue::Range(lo, hi) => format!("{} .. {}", expr(lo), expr(hi)),
        ArgValue::Compare(op, bound) => format!("{} {}", op.as_str(), expr(bound)),
        ArgValue::Point(x, y) => format!("({}, {})", expr(x), expr(y)),
    };
    match &arg.name {
        Some(name) => format!("{} = {value}", name.name),
        None => value,
    }
}

fn term_body(term: &Term) -> String {
    match &term.body {
        TermBody::Mf(mf) => mf_term(mf),
        TermBody::Expr(e) => expr(e),
        TermBody::Interval { lo, hi, .. } => format!("[{}, {}]", expr(lo), expr(hi)),
        TermBody::Formula { text, .. } => format!("formula({text})"),
    }
}

fn mf_term(mf: &MfTerm) -> String {
    let mut out = call(&mf.shape);
    if let Some(height) = &mf.height {
        let _ = write!(out, " height {}", expr(height));
    }
    if let Some(lower) = &mf.lower {
        out.push_str(" lower");
        if let Some(shape) = &lower.shape {
            let _ = write!(out, " {}", call(shape));
        }
        for modifier in &lower.modifiers {
            match modifier {
                LowerModifier::Height(h, _) => {
                    let _ = write!(out, " height {}", expr(h));
                }
                LowerModifier::Blur(b, _) => {
                    let _ = write!(out, " blur {}", expr(b));
                }
                LowerModifier::Lag(first, second, _) => {
                    let _ = write!(out, " lag {}", expr(first));
                    if let Some(second) = second {
                        let _ = write!(out, ", {}", expr(second));
                    }
                }
            }
        }
    }
    out
}

/// An expression with the fewest parentheses that parse back to the same tree.
#[must_use]
pub(crate) fn expr(e: &Expr) -> String {
    match e {
        Expr::Number(number) => number.text.clone(),
        Expr::Name(name) => name.name.clone(),
        Expr::Neg { operand, .. } => match **operand {
            Expr::Binary { .. } => format!("-({})", expr(operand)),
            _ => format!("-{}", expr(operand)),
        },
        Expr::Binary { op, lhs, rhs, .. } => {
            let prec = op.precedence();
            let left = match &**lhs {
                Expr::Binary { op: inner, .. } if inner.precedence() < prec => {
                    format!("({})", expr(lhs))
                }
                _ => expr(lhs),
            };
            // Operators group to the left, so a right operand of the same precedence
            // needs parentheses too.
            let right = match &**rhs {
                Expr::Binary { op: inner, .. } if inner.precedence() <= prec => {
                    format!("({})", expr(rhs))
                }
                _ => expr(rhs),
            };
            format!("{left} {} {right}", op.as_str())
        }
    }
}

fn print_rule(rule: &Rule) -> String {
    let consequents: Vec<String> = rule.consequents.iter().map(proposition).collect();
    let mut out = format!(
        "if {} then {}",
        antecedent(&rule.antecedent),
        consequents.join(", ")
    );
    if let Some(weight) = &rule.weight {
        let _ = write!(out, " with {}", expr(weight));
    }
    out
}

fn antecedent(a: &Antecedent) -> String {
    // Propositions and negations are atoms; `and` binds tighter than `or`; both group
    // to the left, so a right operand of the same operator needs parentheses.
    let atom = |a: &Antecedent| matches!(a, Antecedent::Is(_) | Antecedent::Not(..));
    match a {
        Antecedent::Is(p) => proposition(p),
        Antecedent::Not(inner, _) => format!("not ({})", antecedent(inner)),
        Antecedent::Or(lhs, rhs, _) => {
            let right = match **rhs {
                Antecedent::Or(..) => format!("({})", antecedent(rhs)),
                _ => antecedent(rhs),
            };
            format!("{} or {right}", antecedent(lhs))
        }
        Antecedent::And(lhs, rhs, _) => {
            let left = match **lhs {
                Antecedent::Or(..) => format!("({})", antecedent(lhs)),
                _ => antecedent(lhs),
            };
            let right = if atom(rhs) {
                antecedent(rhs)
            } else {
                format!("({})", antecedent(rhs))
            };
            format!("{left} and {right}")
        }
    }
}

fn proposition(p: &Proposition) -> String {
    let mut out = format!("{} is", p.var.name);
    for hedge in &p.hedges {
        let _ = write!(out, " {}", hedge.name);
    }
    let _ = write!(out, " {}", p.term.name);
    out
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::print;
    use crate::ast::*;
    use crate::parse;

    fn parse_ok(source: &str) -> File {
        match parse(source, "test.fz") {
            Ok(file) => file,
            Err(errors) => panic!("{}\n{source}", errors),
        }
    }

    #[test]
    fn prints_the_paper_file_canonically() {
        let source = include_str!("../../tests/data/dsl/ok/it2_fpd.fz");
        let file = parse_ok(source);
        let printed = print(&file);
        let expected_start = "\
# Interval type-2 fuzzy PD controller: 5 x 5 rules, BMM type reduction.
let alpha = 0.3  # FOU parameter: heights of the lower membership functions
let beta  = 0.3  # BMM weight of the lower firing strengths

system \"IT2-FPD\" {
  type      = interval2
  and       = prod
  reduction = bmm(beta)
}

input E in [-1, 1] {
  NB = tri(-1.5, -1.0, -0.5) lower height 1 - alpha
";
        assert!(printed.starts_with(expected_start), "{printed}");
        let expected_end = "\
rules {
  # rows: dE, columns: E (the paper's Table 2, as printed)
  table U[dE, E] {
         NB  NS  ZE  PS  PB
    NB:  NB  NB  NB  NS  ZE
    NS:  NB  NB  NS  ZE  PS
    ZE:  NB  NS  ZE  PS  PB
    PS:  PS  ZE  PS  PB  PB
    PB:  ZE  PS  PB  PB  PB
  }
}
";
        assert!(printed.ends_with(expected_end), "{printed}");
        assert_eq!(parse_ok(&printed), file);
        assert_eq!(print(&parse_ok(&printed)), printed);
    }

    #[test]
    fn keeps_comments_in_place() {
        let source = "input E { # the error\n  # negative\n  N = tri(-1, -1, 0)  # left\n  P = 1\n  # last\n}\n# end\n";
        let printed = print(&parse_ok(source));
        assert_eq!(
            printed,
            "input E {  # the error\n  # negative\n  N = tri(-1, -1, 0)  # left\n  P = 1\n  # last\n}\n# end\n"
        );
        assert_eq!(print(&parse_ok(&printed)), printed);
    }

    #[test]
    fn parenthesizes_only_where_needed() {
        let cases = [
            ("let x = 1 - (2 - 3)", "let x = 1 - (2 - 3)\n"),
            ("let x = (1 - 2) - 3", "let x = 1 - 2 - 3\n"),
            ("let x = (1 + 2) * -(3 / 4)", "let x = (1 + 2) * -(3 / 4)\n"),
            ("let x = 1 + 2 * 3", "let x = 1 + 2 * 3\n"),
            ("let x = 8 / (2 * 2)", "let x = 8 / (2 * 2)\n"),
            ("let x = --(1)", "let x = --1\n"),
        ];
        for (source, expected) in cases {
            assert_eq!(print(&parse_ok(source)), expected);
        }
        let source = "rules { if (a is X or b is Y) and (c is Z and d is W) or (e is V or f is U) then o is T }";
        assert_eq!(
            print(&parse_ok(source)),
            "rules {\n  if (a is X or b is Y) and (c is Z and d is W) or (e is V or f is U) then o is T\n}\n"
        );
    }

    /// Every example file prints to a fixed point that parses back to the same tree.
    #[test]
    fn printing_is_idempotent_on_the_examples() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/dsl/ok");
        let mut n_files = 0;
        for entry in std::fs::read_dir(dir).expect("the ok/ examples exist") {
            let path = entry.expect("a directory entry").path();
            if path.extension().is_some_and(|ext| ext == "fz") {
                let source = std::fs::read_to_string(&path).expect("an example is readable");
                let file = parse_ok(&source);
                let printed = print(&file);
                assert_eq!(parse_ok(&printed), file, "{}", path.display());
                assert_eq!(print(&parse_ok(&printed)), printed, "{}", path.display());
                n_files += 1;
            }
        }
        assert!(n_files >= 2);
    }

    // ------------------------------------------------------------ generated trees

    /// Setting keys, which generated names avoid besides the keywords.
    const SETTING_KEYS: &[&str] = &[
        "defuzzify",
        "default",
        "lock_range",
        "out_of_range",
        "on_nan",
        "aggregation",
        "reduction",
    ];

    fn ident() -> impl Strategy<Value = Ident> {
        "[A-Za-z_][A-Za-z0-9_]{0,5}"
            .prop_filter("not a keyword", |name| {
                !crate::raise::KEYWORDS.contains(&name.as_str())
                    && !SETTING_KEYS.contains(&name.as_str())
            })
            .prop_map(Ident::new)
    }

    fn number() -> impl Strategy<Value = Expr> {
        prop_oneof![
            (0u32..2000).prop_map(|n| Expr::Number(Number::new(f64::from(n) / 8.0))),
            (0.0..1e300f64).prop_map(|v| Expr::Number(Number::new(v))),
            Just(Expr::Number(Number::new(f64::NAN))),
            Just(Expr::Number(Number::new(f64::INFINITY))),
            Just(Expr::Number(Number {
                value: 1.0,
                text: "1.0".to_owned(),
                span: Span::default()
            })),
        ]
    }

    fn expr() -> impl Strategy<Value = Expr> {
        let leaf = prop_oneof![number(), ident().prop_map(Expr::Name)];
        leaf.prop_recursive(4, 24, 2, |inner| {
            prop_oneof![
                inner.clone().prop_map(|operand| Expr::Neg {
                    operand: Box::new(operand),
                    span: Span::default()
                }),
                (
                    inner.clone(),
                    inner,
                    prop_oneof![
                        Just(BinOp::Add),
                        Just(BinOp::Sub),
                        Just(BinOp::Mul),
                        Just(BinOp::Div)
                    ]
                )
                    .prop_map(|(lhs, rhs, op)| Expr::Binary {
                        op,
                        lhs: Box::new(lhs),
                        rhs: Box::new(rhs),
                        span: Span::default()
                    }),
            ]
        })
    }

    fn arg() -> impl Strategy<Value = Arg> {
        let cmp = prop_oneof![
            Just(CmpOp::Ge),
            Just(CmpOp::Gt),
            Just(CmpOp::Le),
            Just(CmpOp::Lt),
            Just(CmpOp::Eq),
            Just(CmpOp::Ne)
        ];
        let value = prop_oneof![
            3 => expr().prop_map(ArgValue::Expr),
            1 => (expr(), expr()).prop_map(|(lo, hi)| ArgValue::Range(lo, hi)),
            1 => (cmp, expr()).prop_map(|(op, e)| ArgValue::Compare(op, e)),
            1 => (expr(), expr()).prop_map(|(x, y)| ArgValue::Point(x, y)),
        ];
        (proptest::option::of(ident()), value).prop_map(|(name, value)| Arg {
            name,
            value,
            span: Span::default(),
        })
    }

    fn call() -> impl Strategy<Value = Call> {
        (ident(), proptest::collection::vec(arg(), 0..4)).prop_map(|(name, args)| Call {
            name,
            args,
            span: Span::default(),
        })
    }

    fn value() -> impl Strategy<Value = Value> {
        prop_oneof![expr().prop_map(Value::Expr), call().prop_map(Value::Call)]
    }

    fn setting(key: BoxedStrategy<Ident>) -> impl Strategy<Value = Setting> {
        (key, value()).prop_map(|(key, value)| Setting {
            key,
            value,
            span: Span::default(),
        })
    }

    fn lower() -> impl Strategy<Value = Lower> {
        let modifier = prop_oneof![
            expr().prop_map(|e| LowerModifier::Height(e, Span::default())),
            expr().prop_map(|e| LowerModifier::Blur(e, Span::default())),
            (expr(), proptest::option::of(expr())).prop_map(|(a, b)| LowerModifier::Lag(
                a,
                b,
                Span::default()
            )),
        ];
        (
            proptest::option::of(call()),
            proptest::collection::vec(modifier, 0..3),
        )
            .prop_map(|(shape, modifiers)| Lower {
                shape,
                modifiers,
                span: Span::default(),
            })
    }

    fn term() -> impl Strategy<Value = Term> {
        let mf = (
            call(),
            proptest::option::of(expr()),
            proptest::option::of(lower()),
        )
            .prop_map(|(shape, height, lower)| {
                TermBody::Mf(MfTerm {
                    shape,
                    height,
                    lower,
                    span: Span::default(),
                })
            });
        let body = prop_oneof![
            2 => mf,
            1 => expr().prop_map(TermBody::Expr),
            1 => (expr(), expr()).prop_map(|(lo, hi)| TermBody::Interval { lo, hi, span: Span::default() }),
            1 => prop_oneof![
                Just("sin(E) / E"),
                Just("fabs(U - x)"),
                Just("(1 + (2)) * pow(E,\n 2)"),
                Just("~E^2 % 3"),
            ]
            .prop_map(|text| TermBody::Formula { text: text.to_owned(), span: Span::default() }),
        ];
        (ident(), body).prop_map(|(name, body)| Term {
            name,
            body,
            span: Span::default(),
        })
    }

    fn var_block() -> impl Strategy<Value = VarBlock> {
        let key = prop_oneof![
            Just("defuzzify"),
            Just("default"),
            Just("lock_range"),
            Just("out_of_range"),
            Just("on_nan"),
            Just("reduction"),
            Just("aggregation")
        ]
        .prop_map(Ident::new)
        .boxed();
        let range = proptest::option::of((expr(), expr()).prop_map(|(lo, hi)| Universe {
            lo,
            hi,
            span: Span::default(),
        }));
        (
            ident(),
            range,
            proptest::collection::vec(setting(key), 0..3),
            proptest::collection::vec(term(), 0..4),
        )
            .prop_map(|(name, range, settings, terms)| VarBlock {
                name,
                range,
                settings,
                terms,
                span: Span::default(),
            })
    }

    fn proposition() -> impl Strategy<Value = Proposition> {
        let hedge = prop_oneof![
            Just("not"),
            Just("very"),
            Just("somewhat"),
            Just("extremely"),
            Just("seldom"),
            Just("any")
        ]
        .prop_map(Ident::new);
        (ident(), proptest::collection::vec(hedge, 0..3), ident()).prop_map(
            |(var, hedges, term)| Proposition {
                var,
                hedges,
                term,
                span: Span::default(),
            },
        )
    }

    fn antecedent() -> impl Strategy<Value = Antecedent> {
        proposition()
            .prop_map(Antecedent::Is)
            .prop_recursive(4, 16, 2, |inner| {
                (inner.clone(), inner, 0u8..3).prop_map(|(lhs, rhs, kind)| match kind {
                    0 => Antecedent::And(Box::new(lhs), Box::new(rhs), Span::default()),
                    1 => Antecedent::Or(Box::new(lhs), Box::new(rhs), Span::default()),
                    _ => Antecedent::Not(Box::new(lhs), Span::default()),
                })
            })
    }

    fn rule_entry() -> impl Strategy<Value = RuleEntry> {
        let rule = (
            antecedent(),
            proptest::collection::vec(proposition(), 1..3),
            proptest::option::of(expr()),
        )
            .prop_map(|(antecedent, consequents, weight)| {
                RuleEntry::Rule(Rule {
                    antecedent,
                    consequents,
                    weight,
                    span: Span::default(),
                })
            });
        let cell = proptest::option::of(ident()).prop_map(|term| Cell {
            term,
            span: Span::default(),
        });
        let row =
            (ident(), proptest::collection::vec(cell, 0..4)).prop_map(|(label, cells)| TableRow {
                label,
                cells,
                span: Span::default(),
            });
        let table = (
            ident(),
            ident(),
            ident(),
            proptest::collection::vec(ident(), 0..4),
            proptest::collection::vec(row, 0..4),
        )
            .prop_map(|(output, row_var, column_var, columns, rows)| {
                RuleEntry::Table(Table {
                    output,
                    row_var,
                    column_var,
                    columns,
                    rows,
                    span: Span::default(),
                })
            });
        prop_oneof![rule, table]
    }

    fn item() -> impl Strategy<Value = Item> {
        let system_key = "[A-Za-z_][A-Za-z0-9_]{0,5}".prop_map(Ident::new).boxed();
        let system = (
            proptest::option::of("[ -~éλ\\n\\t]{0,8}".prop_map(|value| StringLit {
                value,
                span: Span::default(),
            })),
            proptest::collection::vec(setting(system_key), 0..4),
        )
            .prop_map(|(name, settings)| {
                Item::System(SystemBlock {
                    name,
                    settings,
                    span: Span::default(),
                })
            });
        prop_oneof![
            (ident(), expr()).prop_map(|(name, value)| Item::Let(Let {
                name,
                value,
                span: Span::default()
            })),
            system,
            var_block().prop_map(Item::Input),
            var_block().prop_map(Item::Output),
            (
                proptest::option::of("[ -~]{0,6}".prop_map(|value| StringLit {
                    value,
                    span: Span::default()
                })),
                proptest::collection::vec(rule_entry(), 0..4)
            )
                .prop_map(|(name, entries)| Item::Rules(RulesBlock {
                    name,
                    entries,
                    span: Span::default()
                })),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

        #[test]
        fn print_then_parse_gives_the_same_tree(items in proptest::collection::vec(item(), 0..6)) {
            let file = File { items, comments: Vec::new(), span: Span::default() };
            let printed = print(&file);
            let reparsed = parse(&printed, "generated.fz")
                .map_err(|errors| TestCaseError::fail(format!("{}\n{printed}", errors)))?;
            prop_assert_eq!(&reparsed, &file, "{}", printed);
            prop_assert_eq!(print(&reparsed), printed);
        }
    }
}
