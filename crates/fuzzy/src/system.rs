//! [`FuzzySystem`]: a checked definition, and its allocation-free evaluation.

use crate::Real;
use crate::defuzz::{Aggregate, Defuzzifier, Implied};
use crate::error::{FuzzyError, Name};
use crate::membership::MembershipFunction;
use crate::operators::{SNorm, TNorm};
use crate::rule::{MAX_ANTECEDENT_DEPTH, Node, Rule, antecedent_depth};
use crate::scratch::{Requirements, ScratchSpace};
use crate::seq::{Seq, Text};
use crate::variable::{InputVariable, NoRuleFired, OutOfRange, OutputVariable};

/// The connectives of a system.
///
/// With `serde`, a missing (or null) connective takes its default ([`Operators::MAMDANI`]'s)
/// and an unknown key is refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Operators {
    /// AND in antecedents.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "crate::serde_text::null_is_default")
    )]
    pub conjunction: TNorm,
    /// OR in antecedents.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "crate::serde_text::null_is_default")
    )]
    pub disjunction: SNorm,
    /// How a firing strength shapes its consequent set (Mamdani).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "crate::serde_text::null_is_default")
    )]
    pub implication: TNorm,
    /// How the implied sets of an output are combined (Mamdani).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "crate::serde_text::null_is_default")
    )]
    pub aggregation: SNorm,
}

impl Operators {
    /// MATLAB's defaults: min, max, min, max.
    pub const MAMDANI: Self = Self {
        conjunction: TNorm::Minimum,
        disjunction: SNorm::Maximum,
        implication: TNorm::Minimum,
        aggregation: SNorm::Maximum,
    };
}

/// The default number of samples for curved sets.
pub const DEFAULT_RESOLUTION: usize = 1000;

/// Everything that defines a fuzzy system, unchecked.
///
/// With `serde` it serialises with its rules in the postfix form and deserialises each rule
/// from the postfix form or from rule text, parsed against the definition's own variables;
/// unknown keys are refused and `operators` and `resolution` may be left out.
#[cfg_attr(
    feature = "serde",
    doc = "\nSee [`DefinitionSpec`](crate::DefinitionSpec) for the two steps and their errors."
)]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(bound(serialize = "T: serde::Serialize")))]
pub struct Definition<'a, T> {
    /// Name of the system.
    pub name: Text<'a>,
    /// Inputs, in the order [`FuzzySystem::evaluate`] takes their values.
    pub inputs: Seq<'a, InputVariable<'a, T>>,
    /// Outputs, in the order it writes them.
    pub outputs: Seq<'a, OutputVariable<'a, T>>,
    /// Rules.
    pub rules: Seq<'a, Rule<'a, T>>,
    /// Connectives.
    pub operators: Operators,
    /// Samples over the output universe for sets without a closed-form centroid.
    pub resolution: usize,
}

impl<'a, T> Definition<'a, T> {
    /// A definition from borrowed parts (a `const fn`, for `static`s), with MATLAB's default
    /// operators and [`DEFAULT_RESOLUTION`].
    pub const fn borrowed(
        name: &'a str,
        inputs: &'a [InputVariable<'a, T>],
        outputs: &'a [OutputVariable<'a, T>],
        rules: &'a [Rule<'a, T>],
    ) -> Self {
        Self {
            name: Text::Borrowed(name),
            inputs: Seq::Borrowed(inputs),
            outputs: Seq::Borrowed(outputs),
            rules: Seq::Borrowed(rules),
            operators: Operators::MAMDANI,
            resolution: DEFAULT_RESOLUTION,
        }
    }
}

/// A checked fuzzy system, ready to evaluate.
///
/// Build it once with [`FuzzySystem::new`] (or the `alloc` `SystemBuilder`),
/// then call [`evaluate`](Self::evaluate) as often as needed: it never allocates and never panics.
///
/// ```
/// use braitenberg_fuzzy::{thesis, Scratch};
/// let system = thesis::two_sensor_example::<f64>().unwrap();
/// let mut scratch = Scratch::new(&system);
/// let mut steer = [0.0];
/// // Obstacle 8 m away on the left, nothing on the right: steer right (negative, CCW positive).
/// system.evaluate(&[8.0, 20.0], &mut scratch, &mut steer).unwrap();
/// assert!((steer[0] + 0.87).abs() < 0.01);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzySystem<'a, T> {
    def: Definition<'a, T>,
    req: Requirements,
    /// Every antecedent is `Is` nodes joined by `And` only (then a zero degree ends the rule).
    conjunctive: bool,
    /// Maximum aggregation and no hedged consequent: implication reduces to one activation per
    /// output term, taken while the rules fire.
    per_term: bool,
    /// Precomputed cuts of the outputs the table path serves.
    tables: crate::fast::Boxed<T>,
}

#[cfg(feature = "serde")]
impl<T: Real + serde::Serialize> serde::Serialize for FuzzySystem<'_, T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.def.serialize(s)
    }
}

#[cfg(feature = "serde")]
impl<'de, T: Real + serde::Deserialize<'de>> serde::Deserialize<'de> for FuzzySystem<'_, T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let def = Definition::deserialize(d)?;
        FuzzySystem::new(def).map_err(serde::de::Error::custom)
    }
}

fn polyline_vertices<T: Real>(mf: &MembershipFunction<'_, T>) -> usize {
    mf.polyline().map_or(0, |p| p.points().len())
}

impl<'a, T: Real> FuzzySystem<'a, T> {
    /// Checks `definition` and computes its scratch requirements.
    ///
    /// # Errors
    /// The first problem found, naming the variable, term or rule.
    pub fn new(definition: Definition<'a, T>) -> Result<Self, FuzzyError> {
        let req = check(&definition)?;
        let conjunctive = definition.rules.iter().all(|r| {
            r.antecedent.iter().enumerate().all(|(i, n)| match n {
                Node::Is { .. } => i == 0 || i % 2 == 1,
                Node::And => i >= 2 && i % 2 == 0,
                _ => false,
            })
        });
        let per_term = definition.operators.aggregation == SNorm::Maximum
            && definition
                .rules
                .iter()
                .all(|r| r.consequents.iter().all(|c| c.hedges.is_empty()));
        let tables = crate::fast::Tables::boxed(&definition, &req, per_term);
        Ok(Self {
            def: definition,
            req,
            conjunctive,
            per_term,
            tables,
        })
    }

    /// The definition.
    pub fn definition(&self) -> &Definition<'a, T> {
        &self.def
    }

    /// Gives the definition back.
    pub fn into_definition(self) -> Definition<'a, T> {
        self.def
    }

    /// The system's name.
    pub fn name(&self) -> &str {
        &self.def.name
    }

    /// The inputs.
    pub fn inputs(&self) -> &[InputVariable<'a, T>] {
        &self.def.inputs
    }

    /// The outputs.
    pub fn outputs(&self) -> &[OutputVariable<'a, T>] {
        &self.def.outputs
    }

    /// The rules.
    pub fn rules(&self) -> &[Rule<'a, T>] {
        &self.def.rules
    }

    /// The connectives.
    pub fn operators(&self) -> Operators {
        self.def.operators
    }

    /// How much scratch an evaluation needs.
    pub fn requirements(&self) -> Requirements {
        self.req
    }

    /// Index of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.def.inputs.iter().position(|v| &*v.name == name)
    }

    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.def.outputs.iter().position(|v| &*v.name == name)
    }

    /// `true` if the output uses Sugeno consequents.
    pub fn is_sugeno_output(&self, output: usize) -> bool {
        self.def
            .outputs
            .get(output)
            .is_some_and(|o| o.defuzzifier.is_sugeno())
    }

    /// Evaluates the system: reads one value per input, writes one value per output.
    ///
    /// Allocation-free; `scratch` must be at least [`requirements`](Self::requirements).
    ///
    /// # Errors
    /// Wrong slice lengths, a too-small scratch, a NaN/infinite input, an out-of-range input
    /// under [`OutOfRange::Reject`], or no rule fired under [`NoRuleFired::Error`]. On error
    /// the outputs are left unchanged.
    pub fn evaluate<S: ScratchSpace<T> + ?Sized>(
        &self,
        inputs: &[T],
        scratch: &mut S,
        outputs: &mut [T],
    ) -> Result<(), FuzzyError> {
        let req = &self.req;
        if inputs.len() != req.inputs {
            return Err(FuzzyError::WrongLength {
                what: "inputs",
                expected: req.inputs,
                found: inputs.len(),
            });
        }
        if outputs.len() != req.outputs {
            return Err(FuzzyError::WrongLength {
                what: "outputs",
                expected: req.outputs,
                found: outputs.len(),
            });
        }
        let b = scratch.buffers();
        check_len("reals", req.reals(), b.reals.len())?;
        check_len("pairs", req.pairs, b.pairs.len())?;
        check_len("implied", req.implied(), b.implied.len())?;
        check_len("outputs", req.outputs, b.outputs.len())?;

        let (firing, rest) = b.reals.split_at_mut(req.rules);
        let (degrees, rest) = rest.split_at_mut(req.inputs * req.terms_per_input);
        let (effective, rest) = rest.split_at_mut(req.inputs);
        let breakpoints = &mut rest[..req.breakpoints];

        // Sense -> fire (and imply) -> aggregate and defuzzify -> apply the no-rule policies.
        self.fuzzify(inputs, degrees, effective)?;
        self.fire(degrees, firing, b.implied);
        self.defuzzify_outputs(
            firing,
            effective,
            b.implied,
            breakpoints,
            b.pairs,
            b.outputs,
        );
        self.apply_policies(b.outputs, outputs)
    }

    /// Step 1: every input's degree in each of its terms (`degrees`, `terms_per_input` per
    /// input) and its effective value after the out-of-range policy (`effective`).
    // One function in the compiled code, as before the split (measured: 2-3 % slower as
    // separate calls).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn fuzzify(
        &self,
        inputs: &[T],
        degrees: &mut [T],
        effective: &mut [T],
    ) -> Result<(), FuzzyError> {
        let stride = self.req.terms_per_input;
        for (i, (var, &x)) in self.def.inputs.iter().zip(inputs).enumerate() {
            if !x.is_finite() {
                return Err(FuzzyError::InputNotFinite {
                    variable: Name::new(&var.name),
                });
            }
            let u = var.universe;
            let x = if u.contains(x) {
                x
            } else {
                match var.out_of_range {
                    OutOfRange::Clamp => x.clamp_to(u.min, u.max),
                    OutOfRange::Allow => x,
                    OutOfRange::Reject => {
                        return Err(FuzzyError::InputOutOfRange {
                            variable: Name::new(&var.name),
                            value: x.to_f64(),
                            min: u.min.to_f64(),
                            max: u.max.to_f64(),
                        });
                    }
                }
            };
            effective[i] = x;
            let row = &mut degrees[i * stride..][..var.terms.len()];
            if !self.tables.fuzzify(i, x, row) {
                for (d, term) in row.iter_mut().zip(var.terms.iter()) {
                    *d = term.membership.degree(x);
                }
            }
        }
        Ok(())
    }

    /// Step 2: every rule's firing strength (`firing`) and, for maximum aggregation (per
    /// term), each Mamdani output term's level in its slot of `implied`.
    // One function in the compiled code, as before the split (measured: 2-3 % slower as
    // separate calls).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn fire(&self, degrees: &[T], firing: &mut [T], implied: &mut [Implied<T>]) {
        let ops = self.def.operators;
        let stride = self.req.terms_per_input;
        let slot_stride = self.req.implied_per_output;
        if self.per_term {
            for (o, var) in self.def.outputs.iter().enumerate() {
                if var.defuzzifier.is_sugeno() {
                    continue;
                }
                let slots = &mut implied[o * slot_stride..][..var.terms.len()];
                for (t, slot) in slots.iter_mut().enumerate() {
                    *slot = Implied {
                        level: T::ZERO,
                        term: t as u8,
                        consequent: 0,
                        rule: u32::MAX,
                    };
                }
            }
        }
        // Conjunctive rule bases that fit fire from a flat table.
        if self.tables.fire(ops.conjunction, degrees, firing, implied) {
            return;
        }
        let per_term = self.per_term;
        let mut imply = |rule: &Rule<'a, T>, w: T| {
            if per_term && w > T::ZERO {
                for cons in rule.consequents.iter() {
                    let t = cons.term as usize;
                    if t < slot_stride
                        && let Some(slot) = implied.get_mut(cons.output as usize * slot_stride + t)
                    {
                        slot.level = slot.level.max(w);
                    }
                }
            }
        };
        if self.conjunctive {
            // Every T-norm has T(0, x) = 0: the first zero degree decides the rule. The
            // propositions of a conjunctive antecedent sit at index 0 and every odd index.
            let degree = |node: &Node| match *node {
                Node::Is { input, term } => degrees
                    .get(input as usize * stride + term as usize)
                    .copied()
                    .unwrap_or(T::ZERO),
                _ => T::ZERO,
            };
            for (rule, strength) in self.def.rules.iter().zip(firing.iter_mut()) {
                let nodes: &[Node] = &rule.antecedent;
                let mut acc = nodes.first().map_or(T::ZERO, degree);
                let mut i = 1;
                while acc > T::ZERO && i < nodes.len() {
                    let d = degree(&nodes[i]);
                    acc = if d > T::ZERO {
                        ops.conjunction.apply(acc, d)
                    } else {
                        T::ZERO
                    };
                    i += 2;
                }
                let w = acc * rule.weight;
                *strength = w;
                imply(rule, w);
            }
        } else {
            let mut stack = [T::ZERO; MAX_ANTECEDENT_DEPTH];
            for (rule, strength) in self.def.rules.iter().zip(firing.iter_mut()) {
                let w = eval_antecedent(&rule.antecedent, degrees, stride, ops, &mut stack)
                    * rule.weight;
                *strength = w;
                imply(rule, w);
            }
        }
    }

    /// Step 3: per output, implication, aggregation and defuzzification (or the Sugeno
    /// weighted average); each value waits in its state's `pending`.
    // One function in the compiled code, as before the split (measured: 2-3 % slower as
    // separate calls).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn defuzzify_outputs(
        &self,
        firing: &[T],
        effective: &[T],
        implied: &mut [Implied<T>],
        breakpoints: &mut [T],
        pairs: &mut [(T, T)],
        states: &mut [crate::scratch::OutputState<T>],
    ) {
        let ops = self.def.operators;
        let per_output = self.req.implied_per_output;
        for (o, var) in self.def.outputs.iter().enumerate() {
            let slots = &mut implied[o * per_output..][..per_output];
            let state = &mut states[o];
            let (value, used) = if var.defuzzifier.is_sugeno() {
                (self.sugeno(o, var, firing, effective), 0)
            } else {
                let used = if self.per_term {
                    var.terms.len()
                } else {
                    self.imply(o, var, firing, slots)
                };
                let tabled = if self.per_term {
                    self.tables.defuzzify(
                        o,
                        &slots[..used],
                        var.defuzzifier,
                        ops.implication == TNorm::AlgebraicProduct,
                        var.universe.min,
                        var.universe.max,
                    )
                } else {
                    None
                };
                let value = tabled.unwrap_or_else(|| {
                    Aggregate {
                        output: var,
                        rules: &self.def.rules,
                        implied: &slots[..used],
                        implication: ops.implication,
                        aggregation: ops.aggregation,
                    }
                    .defuzzify(
                        var.defuzzifier,
                        self.def.resolution,
                        breakpoints,
                        pairs,
                    )
                });
                (value, used)
            };
            state.implied = used as u32;
            state.fired = value.is_some();
            // Defuzzified values wait in `pending` until every output is known, so an error
            // on a later output leaves all held values untouched.
            state.pending = value.unwrap_or(T::ZERO);
        }
    }

    /// Step 4: the no-rule policies, all or nothing: an error for any output leaves every
    /// held value and `outputs` as they were; else every output gets its value.
    // One function in the compiled code, as before the split (measured: 2-3 % slower as
    // separate calls).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn apply_policies(
        &self,
        states: &mut [crate::scratch::OutputState<T>],
        outputs: &mut [T],
    ) -> Result<(), FuzzyError> {
        for (var, state) in self.def.outputs.iter().zip(states.iter()) {
            if !state.fired && var.no_rule_fired == NoRuleFired::Error {
                return Err(FuzzyError::NoRuleFired {
                    output: Name::new(&var.name),
                });
            }
            if state.fired && !state.pending.is_finite() {
                return Err(FuzzyError::OutputNotFinite {
                    output: Name::new(&var.name),
                });
            }
        }
        for (var, state) in self.def.outputs.iter().zip(states.iter_mut()) {
            let out = if state.fired {
                state.pending
            } else {
                match var.no_rule_fired {
                    NoRuleFired::Default(d) => d,
                    NoRuleFired::HoldPrevious(initial) if !state.has_value => initial,
                    _ => state.value,
                }
            };
            state.value = out;
            state.has_value = true;
        }
        for (dst, state) in outputs.iter_mut().zip(states.iter()) {
            *dst = state.value;
        }
        Ok(())
    }

    /// Fills the implied-set slots of output `o`; returns how many are used.
    fn imply(
        &self,
        o: usize,
        var: &OutputVariable<'a, T>,
        firing: &[T],
        slots: &mut [Implied<T>],
    ) -> usize {
        let merge = self.def.operators.aggregation == SNorm::Maximum;
        let mut used = 0;
        if merge {
            for (t, slot) in slots.iter_mut().take(var.terms.len()).enumerate() {
                *slot = Implied {
                    level: T::ZERO,
                    term: t as u8,
                    consequent: 0,
                    rule: u32::MAX,
                };
            }
            used = var.terms.len();
        }
        for (r, (rule, &w)) in self.def.rules.iter().zip(firing).enumerate() {
            if w <= T::ZERO {
                continue;
            }
            for (c, cons) in rule.consequents.iter().enumerate() {
                if cons.output as usize != o {
                    continue;
                }
                if merge && cons.hedges.is_empty() {
                    let slot = &mut slots[cons.term as usize];
                    slot.level = slot.level.max(w);
                } else if used < slots.len() {
                    slots[used] = Implied {
                        level: w,
                        term: cons.term,
                        consequent: c as u8,
                        rule: r as u32,
                    };
                    used += 1;
                }
            }
        }
        used
    }

    fn sugeno(
        &self,
        o: usize,
        var: &OutputVariable<'a, T>,
        firing: &[T],
        inputs: &[T],
    ) -> Option<T> {
        let (mut num, mut den) = (T::ZERO, T::ZERO);
        for (rule, &w) in self.def.rules.iter().zip(firing) {
            if w <= T::ZERO {
                continue;
            }
            for cons in rule.consequents.iter().filter(|c| c.output as usize == o) {
                let z = match var.terms[cons.term as usize].membership {
                    MembershipFunction::Constant { value } => value,
                    MembershipFunction::Linear { ref coefficients } => {
                        let (c, k) = coefficients.split_at(inputs.len());
                        c.iter().zip(inputs).fold(k[0], |acc, (&c, &x)| acc + c * x)
                    }
                    _ => T::ZERO,
                };
                num += w * z;
                den += w;
            }
        }
        if den <= T::ZERO {
            return None;
        }
        let v = match var.defuzzifier {
            Defuzzifier::WeightedSum => num,
            _ => num / den,
        };
        Some(if var.clamp_to_universe {
            v.clamp_to(var.universe.min, var.universe.max)
        } else {
            v
        })
    }

    /// The firing strength of every rule in the last evaluation with `scratch`.
    pub fn firing_strengths<'s, S: ScratchSpace<T> + ?Sized>(&self, scratch: &'s S) -> &'s [T] {
        let r = scratch.buffers_ref().reals;
        &r[..self.req.rules.min(r.len())]
    }

    /// Whether any rule fired for `output` in the last evaluation.
    pub fn output_fired<S: ScratchSpace<T> + ?Sized>(&self, scratch: &S, output: usize) -> bool {
        scratch
            .buffers_ref()
            .outputs
            .get(output)
            .is_some_and(|s| s.fired)
    }

    /// The implied sets of `output` in the last evaluation (Mamdani outputs).
    pub fn implied_sets<'s, S: ScratchSpace<T> + ?Sized>(
        &self,
        scratch: &'s S,
        output: usize,
    ) -> &'s [Implied<T>] {
        let b = scratch.buffers_ref();
        let Some(state) = b.outputs.get(output) else {
            return &[];
        };
        let start = output * self.req.implied_per_output;
        b.implied
            .get(start..start + state.implied as usize)
            .unwrap_or(&[])
    }

    /// The degree of `output`'s aggregated set at `x` in the last evaluation (for plots).
    ///
    /// # Errors
    /// [`FuzzyError::UnknownName`] if `output` is out of range, [`FuzzyError::InputNotFinite`]
    /// (naming the output) if `x` is NaN or infinite.
    pub fn aggregated_degree<S: ScratchSpace<T> + ?Sized>(
        &self,
        scratch: &S,
        output: usize,
        x: T,
    ) -> Result<T, FuzzyError> {
        let var = self
            .def
            .outputs
            .get(output)
            .ok_or(FuzzyError::UnknownName {
                kind: "output",
                name: Name::new("?"),
            })?;
        if !x.is_finite() {
            // A degree at NaN is no degree: it read 1.0 (every comparison false).
            return Err(FuzzyError::InputNotFinite {
                variable: Name::new(&var.name),
            });
        }
        if var.defuzzifier.is_sugeno() {
            return Ok(T::ZERO);
        }
        let agg = Aggregate {
            output: var,
            rules: &self.def.rules,
            implied: self.implied_sets(scratch, output),
            implication: self.def.operators.implication,
            aggregation: self.def.operators.aggregation,
        };
        Ok(agg.degree(x))
    }

    /// Evaluates with a fresh scratch and returns the outputs (`alloc`).
    ///
    /// # Errors
    /// As [`evaluate`](Self::evaluate).
    #[cfg(feature = "alloc")]
    pub fn evaluate_to_vec(&self, inputs: &[T]) -> Result<alloc::vec::Vec<T>, FuzzyError> {
        let mut scratch = crate::Scratch::new(self);
        let mut out = alloc::vec![T::ZERO; self.req.outputs];
        self.evaluate(inputs, &mut scratch, &mut out)?;
        Ok(out)
    }
}

fn check_len(what: &'static str, needed: usize, available: usize) -> Result<(), FuzzyError> {
    if available < needed {
        Err(FuzzyError::ScratchTooSmall {
            what,
            needed,
            available,
        })
    } else {
        Ok(())
    }
}

#[inline]
pub(crate) fn eval_antecedent<T: Real>(
    nodes: &[Node],
    degrees: &[T],
    stride: usize,
    ops: Operators,
    stack: &mut [T; MAX_ANTECEDENT_DEPTH],
) -> T {
    // Fast path: a single proposition.
    if let [Node::Is { input, term }] = nodes {
        return degrees[*input as usize * stride + *term as usize];
    }
    let mut top = 0usize;
    for node in nodes {
        match *node {
            Node::Is { input, term } => {
                stack[top] = degrees[input as usize * stride + term as usize];
                top += 1;
            }
            Node::Not => stack[top - 1] = T::ONE - stack[top - 1],
            Node::Hedge(h) => stack[top - 1] = h.apply(stack[top - 1]),
            Node::And => {
                top -= 1;
                stack[top - 1] = ops.conjunction.apply(stack[top - 1], stack[top]);
            }
            Node::Or => {
                top -= 1;
                stack[top - 1] = ops.disjunction.apply(stack[top - 1], stack[top]);
            }
        }
    }
    stack[0]
}

/// Checks a definition and sizes its scratch: the counts and resolution, the names, the
/// inputs, the outputs, the rules, then the scratch the evaluation needs.
fn check<T: Real>(def: &Definition<'_, T>) -> Result<Requirements, FuzzyError> {
    check_counts(def)?;
    check_variable_names(def)?;
    let terms_per_input = check_inputs(def)?;
    for var in def.outputs.iter() {
        check_output(var, def.inputs.len())?;
    }
    let per_output = check_rules(def)?;
    Ok(scratch_requirements(def, terms_per_input, &per_output))
}

/// At least one input and output, at most 255 of each, a resolution in 2..=10^7.
fn check_counts<T: Real>(def: &Definition<'_, T>) -> Result<(), FuzzyError> {
    let (ni, no) = (def.inputs.len(), def.outputs.len());
    if ni == 0 || no == 0 {
        return Err(FuzzyError::InvalidConfiguration {
            reason: "a system needs at least one input and one output",
        });
    }
    if ni > 255 || no > 255 {
        return Err(FuzzyError::CapacityExceeded {
            what: "inputs or outputs",
            limit: 255,
        });
    }
    if def.resolution < 2 || def.resolution > 10_000_000 {
        return Err(FuzzyError::InvalidConfiguration {
            reason: "resolution must be between 2 and 10 000 000 samples",
        });
    }
    Ok(())
}

/// Every variable has a non-empty name that rule text can hold, unique across all of them.
fn check_variable_names<T: Real>(def: &Definition<'_, T>) -> Result<(), FuzzyError> {
    // Names: unique across all variables, and per variable across its terms.
    let names = def
        .inputs
        .iter()
        .map(|v| &*v.name)
        .chain(def.outputs.iter().map(|v| &*v.name));
    for (i, a) in names.clone().enumerate() {
        if a.is_empty() {
            return Err(FuzzyError::InvalidConfiguration {
                reason: "every variable needs a non-empty name",
            });
        }
        check_name(a)?;
        if names.clone().skip(i + 1).any(|b| b == a) {
            return Err(FuzzyError::DuplicateName { name: Name::new(a) });
        }
    }
    Ok(())
}

/// Every input's terms (no Sugeno ones); returns the most terms of one input.
fn check_inputs<T: Real>(def: &Definition<'_, T>) -> Result<usize, FuzzyError> {
    let mut terms_per_input = 0;
    for var in def.inputs.iter() {
        check_terms(&var.name, var.universe, &var.terms)?;
        if var.terms.iter().any(|t| t.membership.is_sugeno()) {
            return Err(FuzzyError::InvalidVariable {
                variable: Name::new(&var.name),
                reason: "an input cannot have Constant or Linear terms",
            });
        }
        terms_per_input = terms_per_input.max(var.terms.len());
    }
    Ok(terms_per_input)
}

/// One output: its terms, their kinds against its defuzzifier, its no-rule-fired value.
fn check_output<T: Real>(var: &OutputVariable<'_, T>, ni: usize) -> Result<(), FuzzyError> {
    check_terms(&var.name, var.universe, &var.terms)?;
    let vname = || Name::new(&var.name);
    let sugeno_terms = var
        .terms
        .iter()
        .filter(|t| t.membership.is_sugeno())
        .count();
    if var.defuzzifier.is_sugeno() {
        if sugeno_terms != var.terms.len() {
            return Err(FuzzyError::InvalidVariable {
                variable: vname(),
                reason: "a Sugeno output (weighted average/sum) needs only Constant or Linear terms",
            });
        }
        for t in var.terms.iter() {
            if let MembershipFunction::Linear { coefficients } = &t.membership
                && coefficients.len() != ni + 1
            {
                return Err(FuzzyError::InvalidMembership {
                    variable: vname(),
                    term: Name::new(&t.name),
                    reason: "a Linear term needs one coefficient per input plus a constant",
                });
            }
        }
    } else {
        if sugeno_terms > 0 {
            return Err(FuzzyError::InvalidVariable {
                variable: vname(),
                reason: "Constant and Linear terms need a Sugeno defuzzifier (weighted average or weighted sum)",
            });
        }
        let singletons = var
            .terms
            .iter()
            .filter(|t| matches!(t.membership, MembershipFunction::Singleton { .. }))
            .count();
        if singletons != 0 && singletons != var.terms.len() {
            return Err(FuzzyError::InvalidVariable {
                variable: vname(),
                reason: "an output mixes singletons with other shapes; make all terms singletons or none",
            });
        }
        for t in var.terms.iter() {
            if let MembershipFunction::Singleton { value } = t.membership
                && !var.universe.contains(value)
            {
                return Err(FuzzyError::InvalidMembership {
                    variable: vname(),
                    term: Name::new(&t.name),
                    reason: "a singleton output term must lie inside the universe",
                });
            }
        }
    }
    match var.no_rule_fired {
        NoRuleFired::Default(v) | NoRuleFired::HoldPrevious(v) if !v.is_finite() => {
            return Err(FuzzyError::InvalidVariable {
                variable: vname(),
                reason: "the no-rule-fired value must be finite",
            });
        }
        _ => {}
    }
    Ok(())
}

/// Per output, what its rules need of the scratch (see [`scratch_requirements`]).
struct OutputNeeds {
    pairs: usize,
    hedged: usize,
    bps_pairs: usize,
    bps_hedged: usize,
}

/// Every rule: weight, antecedent and consequents refer to what exists; returns what the
/// rules need per output.
fn check_rules<T: Real>(def: &Definition<'_, T>) -> Result<[OutputNeeds; 256], FuzzyError> {
    let mut needs = core::array::from_fn::<_, 256, _>(|_| OutputNeeds {
        pairs: 0,
        hedged: 0,
        bps_pairs: 0,
        bps_hedged: 0,
    });
    for (r, rule) in def.rules.iter().enumerate() {
        let bad = |reason| FuzzyError::InvalidRule { rule: r, reason };
        if rule.weight.is_nan() || rule.weight < T::ZERO || rule.weight > T::ONE {
            return Err(FuzzyError::InvalidWeight {
                rule: r,
                weight: rule.weight.to_f64(),
            });
        }
        if rule.antecedent.is_empty() {
            return Err(bad("the rule has no antecedent"));
        }
        antecedent_depth(&rule.antecedent).map_err(bad)?;
        for node in rule.antecedent.iter() {
            if let Node::Is { input, term } = *node {
                let var = def
                    .inputs
                    .get(input as usize)
                    .ok_or(bad("it refers to an input that does not exist"))?;
                if term as usize >= var.terms.len() {
                    return Err(bad("it refers to a term its input does not have"));
                }
            }
        }
        if rule.consequents.is_empty() {
            return Err(bad("the rule has no consequent"));
        }
        if rule.consequents.len() > 255 {
            return Err(FuzzyError::CapacityExceeded {
                what: "consequents per rule",
                limit: 255,
            });
        }
        for cons in rule.consequents.iter() {
            let o = cons.output as usize;
            let var = def
                .outputs
                .get(o)
                .ok_or(bad("it refers to an output that does not exist"))?;
            let term = var
                .terms
                .get(cons.term as usize)
                .ok_or(bad("it refers to a term its output does not have"))?;
            if !cons.hedges.is_empty() {
                if var.defuzzifier.is_sugeno() {
                    return Err(bad("hedges cannot apply to a Sugeno consequent"));
                }
                if matches!(term.membership, MembershipFunction::Singleton { .. }) {
                    return Err(bad("hedges cannot apply to a singleton consequent"));
                }
                needs[o].hedged += 1;
                needs[o].bps_hedged += 2 * polyline_vertices(&term.membership);
            }
            needs[o].pairs += 1;
            needs[o].bps_pairs += 2 * polyline_vertices(&term.membership);
        }
    }
    if def.rules.len() > u32::MAX as usize - 1 {
        return Err(FuzzyError::CapacityExceeded {
            what: "rules",
            limit: u32::MAX as usize - 1,
        });
    }
    Ok(needs)
}

/// The scratch an evaluation needs: implied-set slots, cut points and pairs per output.
fn scratch_requirements<T: Real>(
    def: &Definition<'_, T>,
    terms_per_input: usize,
    needs: &[OutputNeeds; 256],
) -> Requirements {
    let merge = def.operators.aggregation == SNorm::Maximum;
    let (mut implied_per_output, mut breakpoints, mut pairs) = (0usize, 2usize, 0usize);
    for (o, var) in def.outputs.iter().enumerate() {
        if var.defuzzifier.is_sugeno() {
            continue;
        }
        let term_bps: usize = var
            .terms
            .iter()
            .map(|t| 2 * polyline_vertices(&t.membership))
            .sum();
        let (slots, bps) = if merge {
            (
                var.terms.len() + needs[o].hedged,
                term_bps + needs[o].bps_hedged,
            )
        } else {
            (needs[o].pairs, needs[o].bps_pairs)
        };
        implied_per_output = implied_per_output.max(slots);
        // Lines need one pair per slot; the cursor sweep stores the implied vertex lists.
        pairs = pairs.max(slots).max(bps);
        breakpoints = breakpoints.max(bps + 2);
    }
    Requirements {
        rules: def.rules.len(),
        inputs: def.inputs.len(),
        outputs: def.outputs.len(),
        terms_per_input,
        implied_per_output,
        breakpoints,
        pairs,
    }
}

/// Names must be expressible in rule text (see [`parse_rule`](crate::parse_rule)).
fn check_name(name: &str) -> Result<(), FuzzyError> {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    let rest_ok = chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    let keyword = ["if", "then", "is", "and", "or", "not", "with"]
        .iter()
        .any(|k| k.eq_ignore_ascii_case(name));
    if first_ok && rest_ok && !keyword {
        Ok(())
    } else {
        Err(FuzzyError::InvalidName {
            name: Name::new(name),
        })
    }
}

fn check_terms<T: Real>(
    variable: &str,
    universe: crate::Universe<T>,
    terms: &[crate::Term<'_, T>],
) -> Result<(), FuzzyError> {
    universe.check(variable)?;
    if terms.is_empty() {
        return Err(FuzzyError::InvalidVariable {
            variable: Name::new(variable),
            reason: "a variable needs at least one term",
        });
    }
    if terms.len() > 255 {
        return Err(FuzzyError::CapacityExceeded {
            what: "terms per variable",
            limit: 255,
        });
    }
    for (i, t) in terms.iter().enumerate() {
        if t.name.is_empty() {
            return Err(FuzzyError::InvalidVariable {
                variable: Name::new(variable),
                reason: "every term needs a non-empty name",
            });
        }
        check_name(&t.name)?;
        if terms[i + 1..].iter().any(|u| u.name == t.name) {
            return Err(FuzzyError::DuplicateName {
                name: Name::new(&t.name),
            });
        }
        t.check(variable)?;
    }
    Ok(())
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use crate::{MembershipFunction as Mf, NoRuleFired, Scratch, SystemBuilder};

    /// An error on a later output must not update the value an earlier output holds.
    #[test]
    fn hold_previous_is_untouched_by_a_failed_evaluation() {
        let mut b = SystemBuilder::<f64>::new("two");
        b.input("x", 0.0, 10.0)
            .term(
                "low",
                Mf::Triangle {
                    left: 0.0,
                    peak: 0.0,
                    right: 5.0,
                },
            )
            .unwrap()
            .term(
                "high",
                Mf::Triangle {
                    left: 5.0,
                    peak: 10.0,
                    right: 10.0,
                },
            )
            .unwrap();
        b.input("y", 0.0, 10.0)
            .term(
                "on",
                Mf::Rectangle {
                    start: 5.0,
                    end: 10.0,
                },
            )
            .unwrap();
        b.output("held", 0.0, 10.0)
            .term(
                "a",
                Mf::Triangle {
                    left: 0.0,
                    peak: 2.0,
                    right: 4.0,
                },
            )
            .unwrap()
            .term(
                "b",
                Mf::Triangle {
                    left: 6.0,
                    peak: 8.0,
                    right: 10.0,
                },
            )
            .unwrap()
            .no_rule_fired(NoRuleFired::HoldPrevious(-1.0));
        b.output("strict", 0.0, 10.0)
            .term(
                "c",
                Mf::Triangle {
                    left: 0.0,
                    peak: 5.0,
                    right: 10.0,
                },
            )
            .unwrap();
        b.rule("if x is low then held is a").unwrap();
        b.rule("if x is high then held is b").unwrap();
        b.rule("if y is on then strict is c").unwrap();
        let sys = b.build().unwrap();
        let mut s = Scratch::new(&sys);
        let mut out = [0.0, 0.0];
        sys.evaluate(&[0.0, 7.0], &mut s, &mut out).unwrap();
        assert!((out[0] - 2.0).abs() < 1e-12 && (out[1] - 5.0).abs() < 1e-12);
        // `held` fires (at 8) but `strict` does not: an error, and nothing is held.
        assert!(sys.evaluate(&[10.0, 0.0], &mut s, &mut out).is_err());
        assert!((out[0] - 2.0).abs() < 1e-12, "outputs untouched on error");
        // x = 5: neither term of `held` fires; it holds the last *returned* value, 2.
        sys.evaluate(&[5.0, 7.0], &mut s, &mut out).unwrap();
        assert!((out[0] - 2.0).abs() < 1e-12, "held {}", out[0]);
    }

    #[test]
    fn names_must_be_usable_in_rule_text() {
        // One input named `input` with one term named `term`, and one output.
        let system = |input: &str, term: &str| {
            let mut b = SystemBuilder::<f64>::new("n");
            b.input(input, 0.0, 1.0)
                .term(
                    term,
                    Mf::Rectangle {
                        start: 0.0,
                        end: 1.0,
                    },
                )
                .unwrap();
            b.output("out", 0.0, 1.0)
                .term(
                    "u",
                    Mf::Triangle {
                        left: 0.0,
                        peak: 0.5,
                        right: 1.0,
                    },
                )
                .unwrap();
            b.build()
        };
        for bad in ["front left", "1st", "then", "", "é"] {
            let err = system(bad, "t").unwrap_err();
            assert!(
                matches!(
                    err,
                    crate::FuzzyError::InvalidName { .. }
                        | crate::FuzzyError::InvalidConfiguration { .. }
                ),
                "{bad:?}: {err}"
            );
        }
        assert!(system("front-left.v2", "very_near").is_ok());
    }
}
