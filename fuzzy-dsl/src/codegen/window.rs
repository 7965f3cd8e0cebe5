//! Rule tables over partitions: where every input's terms are triangles that partition it
//! (at most two neighbours graded above 0 anywhere) and the rules are the full grid of
//! their combinations, a point fires at most the 2^n rules of the window around it. The
//! body grades those two terms per input, found by comparisons with the peaks, and sums
//! the window's rules in rule order. The other rules' strengths are 0, which add nothing
//! to sums that start at +0, so the outputs are the dense body's bit for bit. The body has
//! no branch and no loop: the batch's loop vectorizes it across points (tables read by a
//! computed index become gathers).

use super::grade::is_finite_increasing;
use super::walk::collect_terms;
use super::*;

/// How a system's rules lie on the grid of its inputs' terms.
pub(super) struct Window {
    /// By input: the terms in the order of their peaks.
    order: Vec<Vec<usize>>,
    /// The window's cells as offsets per input (0 or 1), in the rule order every window
    /// shares.
    cells: Vec<Vec<usize>>,
    /// By grid position (inputs in order, the last varying fastest): the rule there.
    rule_at: Vec<usize>,
}

impl<'a> Gen<'a> {
    /// The window of a Takagi-Sugeno system whose rules form a grid over partitions, or
    /// `None`: one block of `General` activation under the minimum or the product; each
    /// rule an `and` of one term of every input without hedges, all in the same order,
    /// with a finite weight of at least 0, concluding a constant of every output; outputs
    /// weighted averages or sums (type-1) or a point type reducer (IT2: Nie-Tan, BMM,
    /// LBMM), without grouping; every input's terms triangles of increasing finite
    /// parameters whose neighbours' supports end at the peaks, all in the grid (IT2: lower
    /// functions the same or scaled without lag).
    pub(super) fn window(&self) -> Option<Window> {
        let s = self.system;
        if s.blocks().len() != 1 || s.inputs().is_empty() || s.inputs().len() > 4 {
            return None;
        }
        let block = &s.blocks()[0];
        if block.activation != Activation::General
            || !matches!(block.and, TNorm::Minimum | TNorm::Product)
        {
            return None;
        }
        let sugeno = s.outputs().iter().all(|o| {
            o.method().ok() == Some(OutputMethod::Sugeno)
                && o.aggregation.is_none()
                && if self.two() {
                    o.reducer.is_point()
                } else {
                    matches!(
                        o.defuzzifier,
                        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum
                    )
                }
        });
        if !sugeno {
            return None;
        }
        let order: Vec<Vec<usize>> = s
            .inputs()
            .iter()
            .map(|input| partition(input.terms().iter().map(|t| &t.mf).collect()))
            .collect::<Option<_>>()?;
        let sizes: Vec<usize> = order.iter().map(Vec::len).collect();
        let position: Vec<Vec<usize>> = order
            .iter()
            .map(|o| {
                let mut at = vec![0; o.len()];
                for (p, &t) in o.iter().enumerate() {
                    at[t] = p;
                }
                at
            })
            .collect();
        let n_cells: usize = sizes.iter().product();
        if block.rules.len() != n_cells {
            return None;
        }
        // Rule 0 reads each input once, and every rule has its shape.
        let shape = signature(&block.rules[0].antecedent)?;
        let mut reads = Vec::new();
        collect_terms(&block.rules[0].antecedent, &mut reads);
        reads.sort_unstable();
        if !reads.iter().map(|r| r.0).eq(0..sizes.len()) {
            return None;
        }
        let mut rule_at = vec![usize::MAX; n_cells];
        for (r, rule) in block.rules.iter().enumerate() {
            let weight_ok = rule.weight.is_finite() && rule.weight >= 0.0;
            if !weight_ok || signature(&rule.antecedent)? != shape {
                return None;
            }
            let mut terms = Vec::new();
            collect_terms(&rule.antecedent, &mut terms);
            terms.sort_unstable();
            let mut cell = 0;
            for &(i, t) in &terms {
                cell = cell * sizes[i] + position[i][t];
            }
            if rule_at[cell] != usize::MAX {
                return None;
            }
            rule_at[cell] = r;
            for k in 0..s.outputs().len() {
                let mut links = rule.consequents.iter().filter(|c| c.output.0 == k);
                let (Some(link), None) = (links.next(), links.next()) else {
                    return None;
                };
                let constant = matches!(
                    &s.outputs()[k].terms()[link.term.0].set,
                    OutputSet::Constant(c) if c.lower.is_finite() && c.upper.is_finite()
                );
                if !link.hedges.is_empty() || !constant {
                    return None;
                }
            }
        }
        // Every window must visit its cells in one rule order.
        let offsets: Vec<Vec<usize>> = (0..1usize << sizes.len())
            .map(|bits| {
                (0..sizes.len())
                    .map(|i| (bits >> (sizes.len() - 1 - i)) & 1)
                    .collect()
            })
            .collect();
        let mut cells: Option<Vec<Vec<usize>>> = None;
        let mut base = vec![0; sizes.len()];
        loop {
            let mut ranked: Vec<(usize, &Vec<usize>)> = offsets
                .iter()
                .map(|d| {
                    let mut cell = 0;
                    for i in 0..sizes.len() {
                        cell = cell * sizes[i] + base[i] + d[i];
                    }
                    (rule_at[cell], d)
                })
                .collect();
            ranked.sort_unstable();
            let here: Vec<Vec<usize>> = ranked.into_iter().map(|(_, d)| d.clone()).collect();
            match &cells {
                Some(first) if *first != here => return None,
                Some(_) => {}
                None => cells = Some(here),
            }
            // The next window base, the last input fastest.
            let mut i = sizes.len();
            loop {
                if i == 0 {
                    return Some(Window {
                        order,
                        cells: cells?,
                        rule_at,
                    });
                }
                i -= 1;
                base[i] += 1;
                if base[i] + 1 < sizes[i] {
                    break;
                }
                base[i] = 0;
            }
        }
    }

    /// The body through `window`: admission, the window per input, its rules in rule
    /// order, the outputs finished as in the dense body.
    pub(super) fn window_body(&mut self, window: &Window) -> Result<(), CodegenError> {
        let s = self.system;
        let block = &s.blocks()[0];
        self.admit();
        let zero = self.num(0.0);
        self.body.comment(
            "The two terms around each input (rule tables over partitions: every other \
             term is 0 there).",
        );
        for (i, order) in window.order.iter().enumerate() {
            let mfs: Vec<&Mf> = order
                .iter()
                .map(|&t| s.inputs()[i].terms()[t].mf.upper())
                .collect();
            let corners: Vec<[f64; 3]> = mfs
                .iter()
                .map(|m| match *m.shape() {
                    Shape::Triangle { a, b, c } => [a, b, c],
                    _ => unreachable!("window: triangles"),
                })
                .collect();
            // By term in peak order: the falling line's anchor and span, then the rising
            // one's, each span the float type's own difference.
            let mut anchors = Vec::new();
            let mut spans = Vec::new();
            for &[a, b, c] in &corners {
                anchors.extend([c, a]);
                spans.extend([-self.difference(c, b), self.difference(b, a)]);
            }
            let anchor = self.table(&format!("anchor{i}"), &anchors);
            // Terms of one width (a uniform partition) divide by it, a constant (which a
            // compiler makes a product where it is a power of two), and negate on the
            // falling side; others read the span.
            let width = spans[1];
            let uniform = spans.iter().all(|&v| v.abs() == width);
            self.piece_helper(uniform);
            let span = if uniform {
                Span::Uniform(self.num(width))
            } else {
                Span::Table(self.table(&format!("span{i}"), &spans))
            };
            let heights: Vec<f64> = mfs.iter().map(|m| m.height()).collect();
            let height = self.heights(&format!("height{i}"), &heights);
            let lower = if self.two() {
                let lowers: Vec<f64> = order
                    .iter()
                    .map(|&t| lower_height(&s.inputs()[i].terms()[t].mf).unwrap_or(f64::NAN))
                    .collect();
                self.heights(&format!("lower{i}"), &lowers)
            } else {
                Factors::One(self.num(1.0))
            };
            // The window starts at the last inner peak at or left of x.
            let x = format!("x{i}");
            let mut count = "0".to_string();
            for &[_, peak, _] in &corners[1..corners.len() - 1] {
                let step = self.syntax.count_of(&format!("{x} >= {}", self.num(peak)));
                count = if count == "0" {
                    step
                } else {
                    format!("{count} + {step}")
                };
            }
            let k = format!("k{i}");
            self.body.count(&k, &count, false);
            // Its lower term is left of its peak only left of the first peak, its upper term
            // only left of the last one.
            let peaks = [corners[0][1], corners[corners.len() - 1][1]];
            for (side, peak) in peaks.into_iter().enumerate() {
                let term = if side == 0 {
                    k.clone()
                } else {
                    format!("{k} + 1")
                };
                let left = format!("left{i}_{side}");
                let test = self.syntax.count_of(&format!("{x} < {}", self.num(peak)));
                self.body.count(&left, &test, false);
                let line = format!("line{i}_{side}");
                self.body
                    .count(&line, &format!("2 * ({term}) + {left}"), false);
                let piece = |h: &str| match &span {
                    Span::Uniform(w) => {
                        format!("tri_piece_uniform({x}, {anchor}[{line}], {left}, {w}, {h})")
                    }
                    Span::Table(t) => format!("tri_piece({x}, {anchor}[{line}], {t}[{line}], {h})"),
                };
                let upper = piece(&height.at(&term));
                if !self.two() {
                    self.body.let_(&format!("g{i}_{side}"), &upper);
                    continue;
                }
                // IT2: the lower function is the shape at its own height, capped by the upper
                // grade (neither is NaN: min_num is the plain select).
                let (lo, hi) = (format!("lo{i}_{side}"), format!("hi{i}_{side}"));
                self.body.let_(&hi, &upper);
                let scaled = format!("scaled{i}_{side}");
                self.body.let_(&scaled, &piece(&lower.at(&term)));
                let min = self
                    .syntax
                    .select(&format!("{scaled} < {hi}"), &scaled, &hi);
                self.body.let_(&lo, &min);
            }
        }
        let sizes: Vec<usize> = window.order.iter().map(Vec::len).collect();
        let mut cell = String::new();
        for (i, &size) in sizes.iter().enumerate() {
            cell = if i == 0 {
                format!("k{i}")
            } else {
                format!("({cell}) * {size} + k{i}")
            };
        }
        self.body.count("cell", &cell, false);
        // The tables by grid position: weights, and each output's constants.
        let rules = self.rules();
        let weights: Vec<f64> = window.rule_at.iter().map(|&r| rules[r].weight).collect();
        let weight = self.heights("weight", &weights);
        let n_sums = if self.two() { 4 } else { 2 };
        let mut constants = Vec::new();
        let mut sums = Vec::new();
        for k in 0..s.outputs().len() {
            let ends: Vec<(f64, f64)> = window
                .rule_at
                .iter()
                .map(|&r| {
                    let link = rules[r]
                        .consequents
                        .iter()
                        .find(|c| c.output.0 == k)
                        .expect("window: every rule concludes every output");
                    match &s.outputs()[k].terms()[link.term.0].set {
                        OutputSet::Constant(c) => (c.lower, c.upper),
                        _ => (f64::NAN, f64::NAN),
                    }
                })
                .collect();
            let lower: Vec<f64> = ends.iter().map(|e| e.0).collect();
            let upper: Vec<f64> = ends.iter().map(|e| e.1).collect();
            let lower = self.table(&format!("consequent{k}"), &lower);
            let upper = if self.two() {
                self.table(&format!("consequent_upper{k}"), &upper)
            } else {
                lower.clone()
            };
            constants.push((lower, upper));
            let names: Vec<String> = (0..n_sums).map(|_| self.body.fresh("sum")).collect();
            for name in &names {
                self.body.var(name, &zero);
            }
            sums.push(names);
        }
        // The cells' positions in the grid, relative to `cell`.
        let mut strides = vec![1; sizes.len()];
        for i in (0..sizes.len().saturating_sub(1)).rev() {
            strides[i] = strides[i + 1] * sizes[i + 1];
        }
        let template = block.rules[0].antecedent.clone();
        let half = self.num(0.5);
        for offsets in &window.cells {
            let at: usize = offsets.iter().zip(&strides).map(|(d, s)| d * s).sum();
            let here = if at == 0 {
                "cell".to_string()
            } else {
                format!("cell + {at}")
            };
            // Minimum and product of grades in [0, 1] keep lower <= upper, so the lower
            // strength needs no ordering (`fire.rs`).
            let prefixes: &[&str] = if self.two() { &["lo", "hi"] } else { &["g"] };
            let mut strengths = Vec::new();
            for prefix in prefixes {
                let g = self.window_antecedent(&template, offsets, block.and, prefix);
                let w = self.body.fresh("w");
                self.body.let_(&w, &weight.times(&here, &g));
                strengths.push(w);
            }
            for (k, (lower, upper)) in constants.iter().enumerate() {
                let sum = &sums[k];
                let add = |g: &mut Gen<'_>, i: usize, term: &str| {
                    g.body.set(&sum[i], &format!("{} + {term}", sum[i]));
                };
                if !self.two() {
                    let w = &strengths[0];
                    add(self, 0, w);
                    add(self, 1, &format!("{w} * {lower}[{here}]"));
                    continue;
                }
                let (wl, wh) = (&strengths[0], &strengths[1]);
                // `cos.rs`'s point sums: (lower c, lower, upper c, upper).
                let (cl, ch) = if matches!(s.outputs()[k].reducer, TypeReducer::Lbmm { .. }) {
                    (format!("{lower}[{here}]"), format!("{upper}[{here}]"))
                } else {
                    let m = self.body.fresh("mid");
                    self.body
                        .let_(&m, &format!("{half} * ({lower}[{here}] + {upper}[{here}])"));
                    (m.clone(), m)
                };
                add(self, 0, &format!("{wl} * {cl}"));
                add(self, 1, wl);
                add(self, 2, &format!("{wh} * {ch}"));
                add(self, 3, wh);
            }
        }
        let outputs = s.outputs();
        self.outputs(|g, k| {
            let (y, sum) = (format!("y{k}"), &sums[k]);
            g.body.blank();
            g.body.comment(&format!("Output '{}'.", outputs[k].name()));
            g.body.var(&y, &g.syntax.nan(g.float));
            if g.two() {
                g.point_of_sums(outputs[k].reducer, sum, &y, true);
            } else {
                g.set_weighted(k, &sum[0], &sum[1], &y);
            }
            g.finish(k, &y);
            Ok(())
        })
    }

    /// A table of factors by position, or `None` (no table) when every one is 1.
    fn heights(&mut self, prefix: &str, values: &[f64]) -> Factors {
        if values.iter().all(|&v| v == 1.0) {
            Factors::One(self.num(1.0))
        } else {
            Factors::Table(self.table(prefix, values))
        }
    }

    /// A rule's antecedent over the window's grades: `g{input}_{offset}`.
    fn window_antecedent(
        &mut self,
        a: &Antecedent,
        offsets: &[usize],
        and: TNorm,
        prefix: &str,
    ) -> String {
        match a {
            Antecedent::Is { input, .. } => format!("{prefix}{}_{}", input.0, offsets[input.0]),
            Antecedent::And(x, y) => {
                let gx = self.window_antecedent(x, offsets, and, prefix);
                let gy = self.window_antecedent(y, offsets, and, prefix);
                self.tnorm(and, &gx, &gy)
            }
            Antecedent::Not(_) | Antecedent::Or(..) => unreachable!("window: an and of terms"),
        }
    }

    /// `height * eval_shape(triangle(a, b, c), x)` for a < b < c, finite, from the line of
    /// x's side of the peak: `(x - a) / (b - a)` on the rising side, and
    /// `(x - c) / -(c - b)` on the falling one, which is `(c - x) / (c - b)` but for the sign
    /// of a zero (at x = c; a zero grade adds nothing to the window's sums whatever its
    /// sign). Its line's anchor and span are read from tables, not selected: a compiler
    /// moves an operation on selected operands into the select's arms, and does not
    /// vectorize an operation that could trap there.
    fn piece_helper(&mut self, uniform: bool) {
        if uniform {
            self.uniform_piece_helper();
            return;
        }
        self.helper("tri_piece", |e| {
            let params = ["x", "anchor", "span", "height"].map(Param::Scalar);
            let open = e.syntax.helper_open("tri_piece", &params, false, e.float);
            e.open(&open);
            let zero = e.num(0.0);
            e.let_("v", "height * ((x - anchor) / span)");
            let sel = e.select(&format!("{zero} > v"), &zero, "v");
            e.ret(&sel);
            e.close();
        });
    }

    /// `tri_piece` for lines of one width: `-(height * ((x - c) / width))` on the falling
    /// side, the same value as dividing by `-width` (signs are symmetric in IEEE arithmetic).
    fn uniform_piece_helper(&mut self) {
        self.helper("tri_piece_uniform", |e| {
            let params = [
                Param::Scalar("x"),
                Param::Scalar("anchor"),
                Param::Count("left"),
                Param::Scalar("width"),
                Param::Scalar("height"),
            ];
            let open = e
                .syntax
                .helper_open("tri_piece_uniform", &params, false, e.float);
            e.open(&open);
            let zero = e.num(0.0);
            e.let_("q", "height * ((x - anchor) / width)");
            let v = e.select("left != 0", "q", "-q");
            e.let_("v", &v);
            let sel = e.select(&format!("{zero} > v"), &zero, "v");
            e.ret(&sel);
            e.close();
        });
    }

    /// `a - b` in the generated float type.
    fn difference(&self, a: f64, b: f64) -> f64 {
        match self.float {
            Float::F64 => a - b,
            Float::F32 => f64::from(a as f32 - b as f32),
        }
    }
}

/// The spans of an input's lines: one width, or a table by line.
enum Span {
    Uniform(String),
    Table(String),
}

/// Factors by position: all 1 (a literal), or a table.
enum Factors {
    One(String),
    Table(String),
}

impl Factors {
    /// The factor at `index`.
    fn at(&self, index: &str) -> String {
        match self {
            Factors::One(one) => one.clone(),
            Factors::Table(t) => format!("{t}[{index}]"),
        }
    }

    /// `factor * g` at `index`, as `Gen::weighted` writes it (nothing for a factor of 1).
    fn times(&self, index: &str, g: &str) -> String {
        match self {
            Factors::One(_) => g.to_string(),
            Factors::Table(t) => format!("{t}[{index}] * {g}"),
        }
    }
}

/// The terms of an input in peak order when they partition it: at least two triangles of
/// increasing finite parameters and positive height, each one's support ending at its
/// neighbours' peaks (right end at most the next peak, left end at least the previous).
fn partition(mfs: Vec<&IntervalMf>) -> Option<Vec<usize>> {
    let mut corners = Vec::new();
    for (t, interval) in mfs.iter().enumerate() {
        let mf = interval.upper();
        let Shape::Triangle { a, b, c } = *mf.shape() else {
            return None;
        };
        lower_height(interval)?;
        let h = mf.height();
        if !(is_finite_increasing(&[a, b, c]) && h > 0.0 && h <= 1.0) {
            return None;
        }
        corners.push((b, a, c, t));
    }
    if corners.len() < 2 {
        return None;
    }
    corners.sort_by(|p, q| p.0.total_cmp(&q.0));
    for pair in corners.windows(2) {
        let ((b0, _, c0, _), (b1, a1, _, _)) = (pair[0], pair[1]);
        if !(b0 < b1 && c0 <= b1 && a1 >= b0) {
            return None;
        }
    }
    Some(corners.into_iter().map(|c| c.3).collect())
}

/// The height of a term's lower function over its upper shape: the upper height for the
/// same function, the scale of a lower function scaled without lag (`IntervalMf::eval`:
/// its minimum with the upper grade); `None` for the others.
fn lower_height(mf: &IntervalMf) -> Option<f64> {
    match mf.lower() {
        Lower::Same => Some(mf.upper().height()),
        Lower::Scaled { height, lag, .. }
            if *lag == [0.0, 0.0] && *height > 0.0 && height.is_finite() =>
        {
            Some(*height)
        }
        _ => None,
    }
}

/// An `and` of terms without hedges, one of every input at most, as the inputs in the
/// tree's shape (`((0 1) 2)`); `None` for anything else.
fn signature(a: &Antecedent) -> Option<String> {
    match a {
        Antecedent::Is { input, hedges, .. } if hedges.is_empty() => Some(input.0.to_string()),
        Antecedent::And(x, y) => Some(format!("({} {})", signature(x)?, signature(y)?)),
        _ => None,
    }
}
