//! Rules: an antecedent of nested AND / OR / NOT over input terms, consequents and a weight.

use crate::operators::Hedge;
use crate::seq::Seq;

/// One step of a rule's antecedent, in postfix (reverse Polish) order.
///
/// `front_left is near and not right is far` is
/// `[Is(front_left, near), Is(right, far), Not, And]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Node {
    /// Push the degree of input `input` in its term `term`.
    Is {
        /// Index of the input variable.
        input: u8,
        /// Index of the term in that variable.
        term: u8,
    },
    /// Replace the top degree `a` with `1 - a`.
    Not,
    /// Apply a hedge to the top degree.
    Hedge(Hedge),
    /// Pop two degrees, push their T-norm (the system's conjunction).
    And,
    /// Pop two degrees, push their S-norm (the system's disjunction).
    Or,
}

impl Node {
    /// `Is { input, term }` (a `const fn`).
    pub const fn is(input: u8, term: u8) -> Self {
        Self::Is { input, term }
    }
}

/// Up to [`Hedges::CAPACITY`] hedges, stored inline (so consequents are `Copy` and can be
/// written in `static`s).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Hedges {
    len: u8,
    items: [Hedge; Hedges::CAPACITY],
}

impl Hedges {
    /// The most hedges one consequent can carry.
    pub const CAPACITY: usize = 4;
    /// No hedge.
    pub const NONE: Self = Self {
        len: 0,
        items: [Hedge::Not; Self::CAPACITY],
    };

    /// Hedges from a slice, outermost first (`not very` is `[Not, Very]`); `None` if longer
    /// than [`Hedges::CAPACITY`].
    pub const fn new(hedges: &[Hedge]) -> Option<Self> {
        if hedges.len() > Self::CAPACITY {
            return None;
        }
        let mut items = [Hedge::Not; Self::CAPACITY];
        let mut i = 0;
        while i < hedges.len() {
            items[i] = hedges[i];
            i += 1;
        }
        Some(Self {
            len: hedges.len() as u8,
            items,
        })
    }

    /// `true` when there is no hedge.
    #[inline]
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The hedges, outermost first.
    #[inline]
    pub fn as_slice(&self) -> &[Hedge] {
        &self.items[..self.len as usize]
    }
}

impl Default for Hedges {
    fn default() -> Self {
        Self::NONE
    }
}

impl core::fmt::Debug for Hedges {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl core::ops::Deref for Hedges {
    type Target = [Hedge];
    fn deref(&self) -> &[Hedge] {
        self.as_slice()
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Hedges {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(self.as_slice(), s)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Hedges {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = <alloc::vec::Vec<Hedge> as serde::Deserialize>::deserialize(d)?;
        Self::new(&v).ok_or_else(|| serde::de::Error::custom("at most 4 hedges per consequent"))
    }
}

/// `output is [hedges] term`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Consequent {
    /// Index of the output variable.
    pub output: u8,
    /// Index of the term in that output.
    pub term: u8,
    /// Hedges applied to the term's membership, innermost last (`not very high` is
    /// `[Not, Very]`). Mamdani outputs only.
    #[cfg_attr(feature = "serde", serde(default))]
    pub hedges: Hedges,
}

impl Consequent {
    /// `output is term` (a `const fn`).
    pub const fn new(output: u8, term: u8) -> Self {
        Self {
            output,
            term,
            hedges: Hedges::NONE,
        }
    }
}

/// `if antecedent then consequents with weight`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        bound(
            deserialize = "T: serde::Deserialize<'de>",
            serialize = "T: serde::Serialize"
        ),
        deny_unknown_fields
    )
)]
pub struct Rule<'a, T> {
    /// The condition, in postfix order.
    pub antecedent: Seq<'a, Node>,
    /// What the rule concludes.
    pub consequents: Seq<'a, Consequent>,
    /// Weight in `[0, 1]`; the firing strength is the antecedent's degree times the weight.
    pub weight: T,
}

impl<'a, T> Rule<'a, T> {
    /// A rule from borrowed parts (a `const fn`).
    pub const fn borrowed(
        antecedent: &'a [Node],
        consequents: &'a [Consequent],
        weight: T,
    ) -> Self {
        Self {
            antecedent: Seq::Borrowed(antecedent),
            consequents: Seq::Borrowed(consequents),
            weight,
        }
    }
}

/// The deepest antecedent the engine evaluates (its stack lives on the call stack).
pub const MAX_ANTECEDENT_DEPTH: usize = 32;

/// Checks the postfix structure and returns the maximum stack depth.
pub(crate) fn antecedent_depth(nodes: &[Node]) -> Result<usize, &'static str> {
    let mut depth = 0usize;
    let mut max = 0usize;
    for node in nodes {
        match node {
            Node::Is { .. } => {
                depth += 1;
                max = max.max(depth);
            }
            Node::Not | Node::Hedge(_) => {
                if depth == 0 {
                    return Err("a NOT or hedge has no operand");
                }
            }
            Node::And | Node::Or => {
                if depth < 2 {
                    return Err("an AND or OR has fewer than two operands");
                }
                depth -= 1;
            }
        }
    }
    if depth != 1 {
        return Err("the antecedent must reduce to exactly one degree");
    }
    if max > MAX_ANTECEDENT_DEPTH {
        return Err("the antecedent is nested too deeply (more than 32 pending operands)");
    }
    Ok(max)
}
