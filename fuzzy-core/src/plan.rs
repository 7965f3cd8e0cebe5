//! The evaluation plan: a [`System`] compiled into flat arrays, evaluated without
//! allocation, strings or dynamic dispatch.
//!
//! Layout: every input term of every input gets a *slot* (indexed like the flattened term
//! list). Every rule's antecedent becomes a short postfix program over slots. Every
//! `(rule, output)` conclusion becomes a *link*; each output owns a contiguous range of
//! links. Mamdani outputs keep their implied sets sampled on the output grid, computed once
//! here; Sugeno outputs with constant consequents keep their centre-of-sets sort orders
//! (input-dependent ones, linear, interval linear and formulas, are sorted per call).

// `!(x > 0.0)` is deliberate: true for NaN, which `x <= 0.0` is not. Index loops walk
// several arrays indexed alike.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod compile;
mod fire;
mod flat;
mod grade;
mod infer;
mod max_centroid;
mod scratch;
mod sparse;
mod table;
mod weighted_sugeno;

pub(crate) use table::PairLayout;

pub(crate) use compile::apply_hedge;
pub(crate) use fire::{activate, ordered_lower};
pub use scratch::Scratch;
pub(crate) use sparse::Sparse;

use crate::defuzz::{Defuzzifier, SamplePoints};
use crate::exact::ExactOutput;
use crate::formula::{Formula, FormulaVars};
use crate::interval::Interval;
use crate::it2::IntervalMf;
use crate::norm::{Hedge, SNorm, TNorm};
use crate::reduce::{Reduced, TypeReducer};
use crate::rule::Activation;
use crate::system::{IntervalLinear, Linear, NanInput, NoFire, OutOfRange, SystemType};
use alloc::vec::Vec;
use core::ops::Range;

/// A compiled system. Build it with [`System::compile`]; evaluate it with [`Plan::eval`].
#[derive(Clone, Debug)]
pub struct Plan {
    pub(crate) kind: SystemType,
    pub(crate) nan_input: NanInput,
    /// Indexed by input.
    pub(crate) inputs: Vec<InputPlan>,
    /// Indexed by slot (input terms flattened, input by input).
    pub(crate) input_terms: Vec<IntervalMf>,
    /// Indexed by slot: how [`Plan::grade`] evaluates the term.
    pub(crate) slot_grades: Vec<grade::SlotKernel>,
    /// Postfix programs of all rules, concatenated.
    pub(crate) ops: Vec<Op>,
    /// Indexed by rule (all blocks, in order).
    pub(crate) rules: Vec<RulePlan>,
    pub(crate) blocks: Vec<BlockPlan>,
    /// Deepest stack any program needs.
    pub(crate) max_stack: usize,
    /// Indexed by output.
    pub(crate) outputs: Vec<OutputPlan>,
    /// Conclusions, grouped by output (each output owns `links` of its own).
    pub(crate) links: Vec<Link>,
    /// Hedges on the strengths of Sugeno and Tsukamoto links (see [`Link::hedges`]),
    /// concatenated, each link's as written (applied right to left).
    pub(crate) link_hedges: Vec<Hedge>,
    /// Deepest stack a formula consequent needs (0 without formulas).
    pub(crate) max_formula_stack: usize,
    /// True when a formula reads an output: each output then depends on the ones before
    /// it at the same point, after their policies (batches run point by point).
    pub(crate) formulas_read_outputs: bool,
    /// Sampled implied sets of Mamdani outputs, lower grades (equal to `set_hi` for type-1).
    pub(crate) set_lo: Vec<f64>,
    /// Sampled implied sets of Mamdani outputs, upper grades.
    pub(crate) set_hi: Vec<f64>,
    /// Sample grids of Mamdani outputs, concatenated.
    pub(crate) grids: Vec<f64>,
    /// Centre-of-sets sort orders of Sugeno outputs, concatenated.
    pub(crate) orders: Vec<u32>,
    /// Scratch sizes.
    pub(crate) max_points: usize,
    pub(crate) max_terms: usize,
    pub(crate) max_exact_pieces: usize,
    pub(crate) max_exact_vertices: usize,
    /// Loaded slots of and-only rules (see [`RulePlan::slots`]), concatenated.
    pub(crate) rule_slots: Vec<u32>,
    /// Sparse activation tables; `None` when no input has terms of bounded support, or
    /// where skipping cannot pay and the rules are no table.
    pub(crate) sparse: Option<Sparse>,
    /// The rule table, when the rules are one complete grid (read by the table route and
    /// by the batch kernels).
    pub(crate) table: Option<table::Table>,
    /// How [`Plan::eval`] evaluates a point: [`Plan::choose_route`]'s decision.
    pub(crate) route: Route,
}

/// How [`Plan::eval`] evaluates a point. [`Plan::choose_route`] decides it when the plan is
/// compiled (and again when [`Plan::set_reducer`] changes what a kernel takes); `eval` and
/// `try_eval` match on it, and nothing else picks a path. Every route gives the dense
/// route's results bit for bit.
#[derive(Clone, Debug)]
pub(crate) enum Route {
    /// Any system: every term graded, every rule fired, every output inferred.
    Dense,
    /// Type-1 systems whose rules fold one norm over their terms (a term, an `and` chain,
    /// an `or` chain), in blocks activated by `General` or a threshold: the dense route's
    /// arithmetic in one pass per stage over flat arrays, upper grades only
    /// (`plan/flat.rs`).
    Flat(alloc::boxed::Box<flat::FlatRules>),
    /// Any system with terms of bounded support where skipping pays: only the terms whose
    /// support holds the input are graded, and only the conjunctive rules whose terms are
    /// all active are fired (see [`Plan::set_sparse`]).
    Sparse,
    /// Rules forming one complete table over the inputs, each input's term supports sorted
    /// at both ends: only the box of cells around the point is graded and fired, by the
    /// kernel named.
    Table(TableKernel),
}

/// The kernel of [`Route::Table`]. Each one falls back to [`TableKernel::Box`] while
/// recording (see [`Scratch::set_recording`]), so that recording sees every grade.
#[derive(Clone, Debug)]
pub(crate) enum TableKernel {
    /// Any table: an odometer over the box of active terms (`table.rs`).
    Box,
    /// Tables of two inputs with few terms each: fixed-size arrays per axis and the
    /// output's sums taken while firing (`table/pair.rs`); points it declines take `Box`.
    Pair,
    /// Two-input tables whose terms, triangles and trapezoids, overlap at most two at a
    /// time, under product or minimum, with one type-1 weighted-average output: one 2 x 2
    /// window of cells per point (`table/window.rs`).
    Window(alloc::boxed::Box<table::WindowKernel>),
    /// The same tables with one IT2 Sugeno output of constant consequents under a reducer
    /// that ignores unfired rules: the window's cells in an order laid out at compile time
    /// (`table/cos_window.rs`).
    CosWindow(alloc::boxed::Box<table::CosWindowKernel>),
}

#[derive(Clone, Debug)]
pub(crate) struct InputPlan {
    pub(crate) min: f64,
    pub(crate) max: f64,
    pub(crate) out_of_range: OutOfRange,
    pub(crate) slots: Range<u32>,
}

impl InputPlan {
    /// The value an input is evaluated at: as given, or clamped under
    /// [`OutOfRange::Clamp`]. NaN when refused: NaN input, or out of range under
    /// [`OutOfRange::Error`] (see [`Plan::refuse`]). One float in a register, where a
    /// `Result` carrying the reason cost the hot loop moves.
    #[inline(always)]
    pub(crate) fn admit(&self, value: f64) -> f64 {
        if value < self.min || value > self.max {
            match self.out_of_range {
                OutOfRange::AsIs => value,
                OutOfRange::Clamp => value.clamp(self.min, self.max),
                OutOfRange::Error => f64::NAN,
            }
        } else {
            // NaN fails both comparisons and comes here.
            value
        }
    }
}

/// The two inputs of a two-input kernel admitted in input order (see [`InputPlan::admit`]),
/// or the index of the first refused one, so that it is the one reported.
#[inline(always)]
pub(crate) fn admit_two(
    plans: &[InputPlan],
    inputs: &[f64],
) -> core::result::Result<[f64; 2], usize> {
    let mut x = [0.0; 2];
    for input_idx in 0..2 {
        x[input_idx] = plans[input_idx].admit(inputs[input_idx]);
        if x[input_idx].is_nan() {
            return Err(input_idx);
        }
    }
    Ok(x)
}

/// One instruction of an antecedent program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Op {
    /// Push the grade of a slot.
    Load(u32),
    /// Apply a hedge to the top.
    Hedge(Hedge),
    /// Complement the top.
    Not,
    /// Pop two, push their conjunction.
    And,
    /// Pop two, push their disjunction.
    Or,
}

#[derive(Clone, Debug)]
pub(crate) struct RulePlan {
    pub(crate) ops: Range<u32>,
    pub(crate) weight: f64,
    /// Index of the rule's block in `Plan::blocks`.
    pub(crate) block: u32,
    /// True when the program is only `Load`s and `And`s: the grade is 0 as soon as one
    /// loaded grade is 0 (T(0, x) = 0 for every t-norm).
    pub(crate) and_only: bool,
    /// True when the program is the left fold `Load s0, Load s1, And, Load s2, And, ...`
    /// (or one `Load`): the grade is `T(T(mu[s0], mu[s1]), mu[s2])...` over `slots`.
    pub(crate) chain: bool,
    /// The slots the program loads, in program order, in `Plan::rule_slots` (empty unless
    /// `and_only`).
    pub(crate) slots: Range<u32>,
    /// The program when it is one of the short forms type-1 plans fire without it.
    pub(crate) short: ShortForm,
}

/// A rule's antecedent in one of the short forms type-1 plans fire without the program or
/// the chain's slot list (see `Plan::rule_grade_type1`): the same operations on the same
/// grades.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum ShortForm {
    /// `Load a`: the grade is `mu[a]`.
    Load(u32),
    /// `Load a, Load b, And`: `T(mu[a], mu[b])`.
    And(u32, u32),
    /// `Load a, Load b, Or`: `S(mu[a], mu[b])`.
    Or(u32, u32),
    /// Any other program.
    Program,
}

/// The centre-of-sets points of an IT2 Sugeno output with constant consequents and no
/// grouping, in both sort orders, with the rule each point belongs to.
#[derive(Clone, Debug)]
pub(crate) struct CosPoints {
    /// Rule of each point in ascending order of left consequent ends.
    pub(crate) left_rule: Vec<u32>,
    /// Left consequent ends, ascending.
    pub(crate) left_c: Vec<f64>,
    /// Rule of each point in ascending order of right consequent ends.
    pub(crate) right_rule: Vec<u32>,
    /// Right consequent ends, ascending.
    pub(crate) right_c: Vec<f64>,
    /// Rule of each point in link order, and the midpoint of its consequent (the point
    /// reducers' sums run in this order: `reduce_unsorted`).
    pub(crate) rule: Vec<u32>,
    pub(crate) mid: Vec<f64>,
    /// True when both ends have the same order and points (crisp consequents).
    pub(crate) same_orders: bool,
}

#[derive(Clone, Debug)]
pub(crate) struct BlockPlan {
    pub(crate) and: TNorm,
    pub(crate) or: SNorm,
    pub(crate) activation: Activation,
    /// The strengths a type-1 block keeps as they are computed: its threshold, or every
    /// strength under the other activations.
    pub(crate) keep: fire::Keep,
    pub(crate) rules: Range<u32>,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Link {
    pub(crate) rule: u32,
    /// The output term concluded.
    pub(crate) term: u32,
    /// Implication of the rule's block.
    pub(crate) implication: TNorm,
    /// Offset of the sampled implied set in `set_lo`/`set_hi` (Mamdani only).
    pub(crate) set: u32,
    /// Samples `span.0..span.1` of the set hold every non-zero grade (Mamdani only):
    /// aggregation skips the rest, where `S(agg, I(w, 0)) = agg` for every norm.
    pub(crate) span: (u32, u32),
    /// Range in `Plan::link_hedges` of the hedges on this link's strength (Sugeno and
    /// Tsukamoto; empty for Mamdani links, whose hedges are sampled into the set).
    pub(crate) hedges: (u32, u32),
    /// Index in `Plan::links` of the first link of the same output concluding the same
    /// term with the same hedges and implication, so the same sampled set (itself when it
    /// is the first; Mamdani only).
    pub(crate) same_set: u32,
}

impl Link {
    /// True when the link hedges its strength.
    #[inline]
    pub(crate) fn is_hedged(&self) -> bool {
        self.hedges.0 != self.hedges.1
    }
}

#[derive(Clone, Debug)]
pub(crate) struct OutputPlan {
    pub(crate) min: f64,
    pub(crate) max: f64,
    pub(crate) no_fire: NoFire,
    pub(crate) lock_range: bool,
    pub(crate) links: Range<u32>,
    pub(crate) kind: OutputKind,
}

impl OutputPlan {
    /// An output's value from its reduced `y`: the no-fire policy when `y` is NaN (with the
    /// last value for `NoFire::Previous`), then the range lock. True when the policy
    /// refuses (`NoFire::Error`; the value is then NaN).
    #[inline]
    pub(crate) fn finish(&self, y: f64, previous: f64) -> (f64, bool) {
        let (y, refused) = if y.is_nan() {
            match self.no_fire {
                NoFire::Nan => (f64::NAN, false),
                NoFire::MidRange => (0.5 * (self.min + self.max), false),
                NoFire::Value(v) => (v, false),
                NoFire::Previous => (previous, false),
                NoFire::Error => (f64::NAN, true),
            }
        } else {
            (y, false)
        };
        let y = if self.lock_range && !y.is_nan() {
            y.clamp(self.min, self.max)
        } else {
            y
        };
        (y, refused)
    }
}

#[derive(Clone, Debug)]
pub(crate) enum OutputKind {
    /// Type-1 Mamdani output defuzzified in closed form.
    MamdaniExact(ExactOutput),
    Mamdani {
        defuzzifier: Defuzzifier,
        points: SamplePoints,
        aggregation: SNorm,
        /// Range of the grid in `Plan::grids`.
        grid: Range<u32>,
        reducer: TypeReducer,
        /// True when every sampled grade of the output's links is finite and not negative:
        /// max-min and max-product aggregation then skip the NaN rules and merge the links
        /// of one set (see `Link::same_set`).
        unit_sets: bool,
        /// The fused aggregation and centroid, for the outputs it admits (see
        /// [`max_centroid::MaxCentroid::new`]).
        max_centroid: Option<max_centroid::MaxCentroid>,
    },
    Sugeno {
        weighted_sum: bool,
        /// `Some` groups the strengths of rules concluding one term.
        grouping: Option<SNorm>,
        /// Indexed by output term.
        consequents: Vec<Consequent>,
        reducer: TypeReducer,
        /// Precomputed sort orders of the centre-of-sets points (left, right) in
        /// `Plan::orders`, when every consequent is constant.
        orders: Option<(Range<u32>, Range<u32>)>,
        /// The same points resolved to rules and consequents (constant, ungrouped IT2
        /// outputs), for the batch kernels.
        cos: Option<CosPoints>,
        /// The weighted average over flat consequents, for the outputs it admits (see
        /// [`weighted_sugeno::WeightedSugeno::new`]).
        weighted: Option<weighted_sugeno::WeightedSugeno>,
    },
    Tsukamoto {
        weighted_sum: bool,
        grouping: Option<SNorm>,
        /// Indexed by output term.
        sets: Vec<crate::mf::Mf>,
    },
}

#[derive(Clone, Debug)]
pub(crate) enum Consequent {
    Constant(Interval),
    Linear(Linear),
    /// Interval type-2 systems only (checked when built).
    IntervalLinear(IntervalLinear),
    Formula(Formula),
}

impl Consequent {
    /// The consequent at inputs `x`; `outputs` (the outputs' current values) and `degree`
    /// are read by formulas only, on `stack`.
    #[inline]
    fn value(&self, x: &[f64], outputs: &[f64], degree: f64, stack: &mut [f64]) -> Interval {
        if let Consequent::Constant(c) = self {
            return *c;
        }
        self.value_of_function(x, outputs, degree, stack)
    }

    /// [`Consequent::value`] of the input-dependent consequents, out of line so that the
    /// constant case inlines.
    #[inline(never)]
    fn value_of_function(
        &self,
        x: &[f64],
        outputs: &[f64],
        degree: f64,
        stack: &mut [f64],
    ) -> Interval {
        match self {
            Consequent::Constant(c) => *c,
            Consequent::Linear(linear) => Interval::point(linear.eval(x)),
            Consequent::IntervalLinear(interval) => interval.eval(x),
            Consequent::Formula(formula) => Interval::point(formula.eval(
                &FormulaVars {
                    inputs: x,
                    outputs,
                    degree,
                },
                stack,
            )),
        }
    }

    /// The value of a constant consequent.
    #[inline]
    fn constant(&self) -> Option<Interval> {
        match self {
            Consequent::Constant(c) => Some(*c),
            _ => None,
        }
    }
}

impl Plan {
    /// A link's strength `w` after the link's hedges (right to left).
    #[inline]
    pub(crate) fn hedged(&self, link: &Link, w: f64) -> f64 {
        self.link_hedges[link.hedges.0 as usize..link.hedges.1 as usize]
            .iter()
            .rev()
            .fold(w, |g, &h| h.apply(g))
    }

    /// [`Plan::hedged`] on an interval strength (decreasing hedges swap the ends).
    #[inline]
    pub(crate) fn hedged_interval(&self, link: &Link, w: Interval) -> Interval {
        self.link_hedges[link.hedges.0 as usize..link.hedges.1 as usize]
            .iter()
            .rev()
            .fold(w, |g, &h| apply_hedge(h, g))
    }
}

/// Why [`Plan::try_eval`] refused an input.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum EvalError {
    /// The number of inputs or output slots does not match the plan.
    WrongLength {
        /// Inputs expected.
        inputs: usize,
        /// Outputs expected.
        outputs: usize,
    },
    /// An input is NaN and the system's policy is [`NanInput::Error`].
    NanInput {
        /// Which input (index).
        input: usize,
    },
    /// An input is outside its range and its policy is [`OutOfRange::Error`].
    OutOfRange {
        /// Which input (index).
        input: usize,
        /// The value given.
        value: f64,
    },
    /// No rule fired for an output whose policy is [`NoFire::Error`].
    NoRuleFired {
        /// Which output (index).
        output: usize,
    },
    /// The columns of a batch ([`Plan::eval_batch`]) differ in length.
    ColumnLength {
        /// The length of the first column.
        expected: usize,
        /// The length of a column that differs.
        got: usize,
    },
}

impl core::fmt::Display for EvalError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            EvalError::WrongLength { inputs, outputs } => {
                write!(f, "expected {inputs} inputs and room for {outputs} outputs")
            }
            EvalError::NanInput { input } => write!(f, "input {} is NaN", input + 1),
            EvalError::OutOfRange { input, value } => {
                write!(f, "input {} = {value} is outside its range", input + 1)
            }
            EvalError::NoRuleFired { output } => {
                write!(f, "no rule fired for output {}", output + 1)
            }
            EvalError::ColumnLength { expected, got } => {
                write!(f, "batch columns differ in length: {expected} and {got}")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for EvalError {}

impl EvalError {
    /// The error in the system's names, with the input's range and the policy that
    /// refused: `input 'E' = 1.6 is outside its range [-1, 1], which its policy refuses`.
    /// `system` is the one the plan was compiled from; an index it does not have is
    /// shown as a number.
    #[must_use]
    pub fn named<'a>(&'a self, system: &'a crate::System) -> NamedEvalError<'a> {
        NamedEvalError {
            error: self,
            system,
        }
    }
}

/// An [`EvalError`] shown in the system's names (see [`EvalError::named`]).
#[derive(Clone, Copy, Debug)]
pub struct NamedEvalError<'a> {
    error: &'a EvalError,
    system: &'a crate::System,
}

impl core::fmt::Display for NamedEvalError<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self.error {
            EvalError::NanInput { input } => match self.system.inputs().get(input) {
                Some(variable) => write!(
                    f,
                    "input '{}' is NaN, which the system's NaN policy refuses",
                    variable.name()
                ),
                None => self.error.fmt(f),
            },
            EvalError::OutOfRange { input, value } => match self.system.inputs().get(input) {
                Some(variable) => {
                    let (min, max) = variable.range();
                    write!(
                        f,
                        "input '{}' = {value} is outside its range [{min}, {max}], which its policy refuses",
                        variable.name()
                    )
                }
                None => self.error.fmt(f),
            },
            EvalError::NoRuleFired { output } => match self.system.outputs().get(output) {
                Some(variable) => write!(
                    f,
                    "no rule fired for output '{}', whose no-fire policy is error",
                    variable.name()
                ),
                None => self.error.fmt(f),
            },
            _ => self.error.fmt(f),
        }
    }
}

impl Plan {
    /// Number of inputs.
    #[must_use]
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Number of outputs.
    #[must_use]
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of rules (all blocks).
    #[must_use]
    pub fn n_rules(&self) -> usize {
        self.rules.len()
    }

    /// Type-1 or interval type-2.
    #[must_use]
    pub fn kind(&self) -> SystemType {
        self.kind
    }

    /// The slot of term `term` of input `input` (for [`Scratch::membership`]).
    #[must_use]
    pub fn slot(&self, input: usize, term: usize) -> usize {
        self.inputs[input].slots.start as usize + term
    }

    /// Turns sparse activation on (the default) or off.
    ///
    /// With it on, [`Plan::eval`] evaluates only the terms whose support holds the input
    /// (for inputs where some term has bounded support, found by binary search over the
    /// sorted support ends) and fires only the conjunctive rules (`and` of terms, no hedges,
    /// `not` or `or`) whose terms are all active; a 5 x 5 table fires at most 4 rules at a
    /// point. Other rules are fired at every point. The results are the dense path's, bit
    /// for bit: unfired terms and rules are exactly 0 either way, and sums over rules run
    /// in rule order. Turning it off is for comparisons and benchmarks.
    ///
    /// Plans where it cannot pay are compiled without it (it then stays off): unless the
    /// rules are one table ([`Plan::is_rule_table`]), the conjunctive rules it could skip
    /// must be expected to skip about 8 rules at a point, which systems of a few rules, or
    /// of `or` rules, are not.
    #[doc(hidden)] // For tests and benchmarks comparing routes.
    pub fn set_sparse(&mut self, on: bool) {
        self.route = if on {
            self.choose_route()
        } else {
            Route::Dense
        };
    }

    /// True when [`Plan::eval`] uses sparse activation: it is on, some input has terms of
    /// bounded support, and it pays (see [`Plan::set_sparse`]).
    #[must_use]
    pub fn is_sparse(&self) -> bool {
        matches!(self.route, Route::Sparse | Route::Table(_))
    }

    /// The route [`Plan::eval`] takes, from what the plan compiled (the one decision; see
    /// [`Route`]).
    pub(crate) fn choose_route(&self) -> Route {
        let flat =
            flat::FlatRules::of(self).map(|rules| Route::Flat(alloc::boxed::Box::new(rules)));
        if self.sparse.is_none() {
            return flat.unwrap_or(Route::Dense);
        }
        // Skipping terms and rules costs a setup per point that a small system of cheap
        // terms does not earn back.
        let flat = flat.filter(|_| flat::outruns_skipping(self));
        let Some(table) = &self.table else {
            return flat.unwrap_or(Route::Sparse);
        };
        let kernel = if let Some(kernel) = table.window_kernel(self) {
            TableKernel::Window(alloc::boxed::Box::new(kernel))
        } else if let Some(kernel) = self.cos_window_of() {
            TableKernel::CosWindow(kernel)
        } else if table.has_pair_kernel() {
            TableKernel::Pair
        } else if let Some(route) = flat {
            return route;
        } else {
            TableKernel::Box
        };
        Route::Table(kernel)
    }

    /// True when the rules are one complete table over the inputs (one `General` block,
    /// every rule an `and` of one term of each input, every combination once, in table
    /// order; each input's term supports sorted at both ends). Such plans fire only the
    /// box of rules around the point, with the fast kernels when recording is off (see
    /// [`Scratch::set_recording`]).
    #[must_use]
    pub fn is_rule_table(&self) -> bool {
        self.table.is_some()
    }

    /// True when [`Plan::eval`] takes one of the window kernels (unless recording, see
    /// [`Scratch::set_recording`]): the rules are a table of two inputs whose terms are
    /// triangles and trapezoids at most two of which are non-zero at any point, under the
    /// product or the minimum, and the only output is a type-1 weighted average, or an IT2
    /// Sugeno output with constant consequents reduced by a method that ignores unfired
    /// rules (all but [`TypeReducer::WuMendel`]). For tests and benchmarks: the results are
    /// those of the other kernels, bit for bit.
    #[must_use]
    #[doc(hidden)] // For tests and benchmarks.
    pub fn has_window_kernel(&self) -> bool {
        matches!(
            self.route,
            Route::Table(TableKernel::Window(_) | TableKernel::CosWindow(_))
        )
    }

    /// Sets the type reducer of every IT2 output (the CLI's `--reducer`).
    pub fn set_reducer(&mut self, new: TypeReducer) {
        for output in &mut self.outputs {
            match &mut output.kind {
                OutputKind::Mamdani { reducer, .. } | OutputKind::Sugeno { reducer, .. } => {
                    *reducer = new
                }
                OutputKind::Tsukamoto { .. } | OutputKind::MamdaniExact(_) => {}
            }
        }
        // A kernel may have copied the reducer, or admit only some.
        if !matches!(self.route, Route::Dense) {
            self.route = self.choose_route();
        }
    }

    /// Evaluates one point: `inputs` indexed by input, results written to `outputs` indexed
    /// by output. Never fails and never allocates.
    ///
    /// NaN rules: a NaN input makes every output NaN; an input refused by its
    /// [`OutOfRange::Error`] policy, or a wrong slice length, makes every output NaN; an
    /// output whose rules did not fire follows its [`NoFire`] policy (`Error` gives NaN).
    /// Use [`Plan::try_eval`] to learn why.
    pub fn eval(&self, inputs: &[f64], scratch: &mut Scratch, outputs: &mut [f64]) {
        if inputs.len() != self.inputs.len() || outputs.len() != self.outputs.len() {
            outputs.fill(f64::NAN);
            return;
        }
        // The type-1 window kernel's whole evaluation is shorter than the other entries'
        // setup (saved registers, the error passed back in memory): it goes first, in a
        // function of its own that fills in the NaNs itself.
        if let (Route::Table(TableKernel::Window(kernel)), false) = (&self.route, scratch.recording)
        {
            return self.eval_window_or_nan(kernel, inputs, scratch, outputs);
        }
        if let (Route::Flat(rules), false) = (&self.route, scratch.recording) {
            return self.eval_flat_or_nan(rules, inputs, scratch, outputs);
        }
        self.eval_other_or_nan(inputs, scratch, outputs);
    }

    /// [`Plan::eval`] with the lengths checked, by [`Plan::eval_other`].
    #[inline(never)]
    fn eval_other_or_nan(&self, inputs: &[f64], scratch: &mut Scratch, outputs: &mut [f64]) {
        if self.eval_other(inputs, scratch, outputs).is_err() {
            outputs.fill(f64::NAN);
        }
    }

    /// Evaluates one point like [`Plan::eval`], reporting refused inputs and outputs where
    /// no rule fired under the [`NoFire::Error`] policy.
    ///
    /// # Errors
    /// See [`EvalError`]. On error, outputs that were computed are written; the others are
    /// NaN.
    #[inline]
    pub fn try_eval(
        &self,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) -> core::result::Result<(), EvalError> {
        if inputs.len() != self.inputs.len() || outputs.len() != self.outputs.len() {
            return Err(EvalError::WrongLength {
                inputs: self.inputs.len(),
                outputs: self.outputs.len(),
            });
        }
        if let (Route::Table(TableKernel::Window(kernel)), false) = (&self.route, scratch.recording)
        {
            return self.eval_window_entry(kernel, inputs, scratch, outputs);
        }
        self.eval_other(inputs, scratch, outputs)
    }

    /// [`Plan::try_eval`] with the lengths checked, by any route but the type-1 window
    /// kernel: the IT2 window kernel and the pair kernels have entries of their own
    /// (unless recording), the other routes share the general entry.
    #[inline(always)]
    fn eval_other(
        &self,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) -> core::result::Result<(), EvalError> {
        match (&self.route, &self.table, scratch.recording) {
            (Route::Table(TableKernel::CosWindow(kernel)), _, false) => {
                return self.eval_cos_window(kernel, inputs, scratch, outputs)
            }
            (Route::Flat(rules), _, false) => {
                return self.eval_flat(rules, inputs, scratch, outputs)
            }
            (Route::Table(TableKernel::Pair), Some(table), false) => {
                if let Some(result) = self.eval_pair_entry(table, inputs, scratch, outputs) {
                    return result;
                }
            }
            _ => {}
        }
        self.eval_general(inputs, scratch, outputs)
    }

    /// [`Plan::try_eval`] with the lengths checked, by any kernel.
    #[inline(never)]
    fn eval_general(
        &self,
        inputs: &[f64],
        scratch: &mut Scratch,
        outputs: &mut [f64],
    ) -> core::result::Result<(), EvalError> {
        let (sparse, table) = match self.route {
            Route::Dense | Route::Flat(_) => (None, None),
            Route::Sparse => (self.sparse.as_ref(), None),
            Route::Table(_) => (self.sparse.as_ref(), self.table.as_ref()),
        };
        for (input_idx, (plan, &value)) in self.inputs.iter().zip(inputs).enumerate() {
            let x = plan.admit(value);
            if x.is_nan() {
                return self.refuse(input_idx, value, outputs);
            }
            scratch.x[input_idx] = x;
        }
        match (sparse, table) {
            (_, Some(_)) => {}
            (Some(tables), None) => self.sparse_or_dense_memberships(tables, scratch),
            (None, None) => self.dense_memberships(scratch),
        }
        let mut fused = None;
        match (sparse, table) {
            (Some(_), Some(table)) => fused = self.fire_table(table, scratch),
            (Some(tables), None) => self.fire_sparse(tables, scratch),
            (None, _) => {
                for block in &self.blocks {
                    self.fire_block(block, scratch);
                }
                scratch.w_dirty = true;
            }
        }
        let mut result = Ok(());
        for (output_idx, output) in self.outputs.iter().enumerate() {
            // Each writes its reduction into `scratch.reduced[output_idx]` and returns `y`.
            let y = match (sparse, table) {
                (Some(tables), Some(table)) => {
                    self.infer_table(output_idx, output, table, tables, fused, scratch)
                }
                (Some(tables), None) => self.infer_sparse(output_idx, output, tables, scratch),
                (None, _) => self.infer(output_idx, output, scratch),
            };
            self.publish_y(output_idx, y, scratch, outputs, &mut result);
        }
        result
    }

    /// The outcome of an evaluation whose input `input_idx` is refused at `value` (see
    /// [`InputPlan::admit`]): NaN outputs, and an error unless a NaN input propagates.
    #[cold]
    pub(crate) fn refuse(
        &self,
        input_idx: usize,
        value: f64,
        outputs: &mut [f64],
    ) -> core::result::Result<(), EvalError> {
        outputs.fill(f64::NAN);
        match (value.is_nan(), self.nan_input) {
            (true, NanInput::Propagate) => Ok(()),
            (true, NanInput::Error) => Err(EvalError::NanInput { input: input_idx }),
            (false, _) => Err(EvalError::OutOfRange {
                input: input_idx,
                value,
            }),
        }
    }

    /// Writes an output from the `y` of its reduction (already in `scratch.reduced`): the
    /// no-fire policy, the range lock, and `previous`; the first refusal goes to `result`.
    #[inline(always)]
    fn publish_y(
        &self,
        output_idx: usize,
        y: f64,
        scratch: &mut Scratch,
        outputs: &mut [f64],
        result: &mut core::result::Result<(), EvalError>,
    ) {
        let (y, refused) = self.outputs[output_idx].finish(y, scratch.previous[output_idx]);
        if refused && result.is_ok() {
            *result = Err(EvalError::NoRuleFired { output: output_idx });
        }
        scratch.previous[output_idx] = y;
        outputs[output_idx] = y;
    }
}
