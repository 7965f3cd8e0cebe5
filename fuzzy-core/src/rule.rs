//! Rules: antecedents as expression trees over `input is term`, consequents, weights, and
//! rule blocks that share operators.

use crate::id::{InputId, OutputId, TermId};
use crate::norm::{Hedge, SNorm, TNorm};
use alloc::boxed::Box;
use alloc::vec::Vec;

/// The condition of a rule.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Antecedent {
    /// `input is [hedges] term`. Hedges are listed as written (`very not PS` is
    /// `[Very, Not]`) and applied right to left, innermost first.
    Is {
        /// The input variable.
        input: InputId,
        /// The term of that input.
        term: TermId,
        /// Hedges as written, applied right to left.
        hedges: Vec<Hedge>,
    },
    /// Complement of a sub-condition.
    Not(Box<Antecedent>),
    /// Conjunction, with the rule block's t-norm.
    And(Box<Antecedent>, Box<Antecedent>),
    /// Disjunction, with the rule block's s-norm.
    Or(Box<Antecedent>, Box<Antecedent>),
}

impl Antecedent {
    /// `input is term`.
    #[must_use]
    pub fn is(input: InputId, term: TermId) -> Self {
        Antecedent::Is {
            input,
            term,
            hedges: Vec::new(),
        }
    }

    /// `input is hedges... term`.
    #[must_use]
    pub fn is_hedged(input: InputId, term: TermId, hedges: Vec<Hedge>) -> Self {
        Antecedent::Is {
            input,
            term,
            hedges,
        }
    }

    /// `self and other`.
    #[must_use]
    pub fn and(self, other: Antecedent) -> Self {
        Antecedent::And(Box::new(self), Box::new(other))
    }

    /// `self or other`.
    #[must_use]
    pub fn or(self, other: Antecedent) -> Self {
        Antecedent::Or(Box::new(self), Box::new(other))
    }

    /// `not self`.
    #[must_use]
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Self {
        Antecedent::Not(Box::new(self))
    }

    /// The conjunction of all `(input, term)` pairs: the shape of a rule-table cell.
    ///
    /// Returns `None` for an empty list.
    #[must_use]
    pub fn all_of(pairs: &[(InputId, TermId)]) -> Option<Self> {
        let mut iter = pairs.iter();
        let &(input, term) = iter.next()?;
        Some(
            iter.fold(Antecedent::is(input, term), |acc, &(input, term)| {
                acc.and(Antecedent::is(input, term))
            }),
        )
    }

    /// Depth of the tree (a leaf has depth 1).
    #[must_use]
    pub fn depth(&self) -> usize {
        match self {
            Antecedent::Is { .. } => 1,
            Antecedent::Not(inner) => 1 + inner.depth(),
            Antecedent::And(a, b) | Antecedent::Or(a, b) => 1 + a.depth().max(b.depth()),
        }
    }
}

/// `output is [hedges] term`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Consequent {
    /// The output variable.
    pub output: OutputId,
    /// The term of that output.
    pub term: TermId,
    /// Hedges, applied right to left. On a Mamdani output they hedge the output set
    /// (MATLAB's negative consequent index is `[Not]`); on a Sugeno or Tsukamoto output,
    /// which has no set to hedge, they hedge the rule's firing strength for this
    /// conclusion, as fuzzylite's `Consequent::modify` does for every output (after the
    /// rule's weight and the block's activation, before grouping; a rule that did not fire
    /// stays unfired even under `not` or `any`).
    pub hedges: Vec<Hedge>,
}

impl Consequent {
    /// `output is term`.
    #[must_use]
    pub fn new(output: OutputId, term: TermId) -> Self {
        Consequent {
            output,
            term,
            hedges: Vec::new(),
        }
    }
}

/// `if antecedent then consequents with weight`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rule {
    /// The condition.
    pub antecedent: Antecedent,
    /// One or more conclusions.
    pub consequents: Vec<Consequent>,
    /// Multiplies the firing strength; in `[0, 1]`.
    pub weight: f64,
}

impl Rule {
    /// A rule of weight 1.
    #[must_use]
    pub fn new(antecedent: Antecedent, consequents: Vec<Consequent>) -> Self {
        Rule {
            antecedent,
            consequents,
            weight: 1.0,
        }
    }

    /// The same rule with another weight.
    #[must_use]
    pub fn with_weight(self, weight: f64) -> Self {
        Rule { weight, ..self }
    }
}

/// Which rules of a block are activated, after the firing strengths are known
/// (fuzzylite's activation methods; MATLAB uses `General`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Activation {
    /// Every rule, with its strength.
    General,
    /// Strengths normalized to sum to 1 (type-1 only).
    Proportional,
    /// Rules whose strength satisfies `strength OP threshold`; the others get 0.
    Threshold {
        /// The comparison.
        comparison: Comparison,
        /// The threshold.
        threshold: f64,
    },
    /// The first `count` rules (in order) with strength > 0 and >= `threshold`.
    First {
        /// How many.
        count: usize,
        /// Minimum strength.
        threshold: f64,
    },
    /// The last `count` rules with strength > 0 and >= `threshold`.
    Last {
        /// How many.
        count: usize,
        /// Minimum strength.
        threshold: f64,
    },
    /// The `count` rules of highest strength (> 0).
    Highest {
        /// How many.
        count: usize,
    },
    /// The `count` rules of lowest strength (> 0).
    Lowest {
        /// How many.
        count: usize,
    },
}

/// A comparison for [`Activation::Threshold`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Comparison {
    /// `<`
    Less,
    /// `<=`
    LessOrEqual,
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
    /// `>=`
    GreaterOrEqual,
    /// `>`
    Greater,
}

impl Comparison {
    /// `a OP b`.
    #[inline]
    #[must_use]
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparison::Less => a < b,
            Comparison::LessOrEqual => a <= b,
            Comparison::Equal => a == b,
            Comparison::NotEqual => a != b,
            Comparison::GreaterOrEqual => a >= b,
            Comparison::Greater => a > b,
        }
    }
}

/// Rules that share their operators (fuzzylite's `RuleBlock`; MATLAB systems have one).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RuleBlock {
    /// The block's name (may be empty).
    pub name: alloc::string::String,
    /// Conjunction (`and`).
    pub and: TNorm,
    /// Disjunction (`or`).
    pub or: SNorm,
    /// Implication: how a rule's strength shapes a Mamdani output set.
    pub implication: TNorm,
    /// Which rules are activated.
    pub activation: Activation,
    /// The rules.
    pub rules: Vec<Rule>,
}

impl Default for RuleBlock {
    /// MATLAB's defaults: min, max, min implication, every rule activated.
    fn default() -> Self {
        RuleBlock {
            name: alloc::string::String::new(),
            and: TNorm::Minimum,
            or: SNorm::Maximum,
            implication: TNorm::Minimum,
            activation: Activation::General,
            rules: Vec::new(),
        }
    }
}
