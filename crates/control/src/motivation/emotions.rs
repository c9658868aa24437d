//! Emotions: motivations that set behaviour gains from internal state (sections 2.3.3, 5.1.7
//! and 5.4.3, and the conclusion's fuzzy emotions).
//!
//! - [`EmotionGainer`]: emotions are data. Each [`Emotion`] has a name, a level in `[0, 1]`,
//!   a rule for its dynamics ([`EmotionRule`]) and the gains it enables for each behaviour
//!   (by name; resolved to indices at construction). A behaviour's gain is the sum (or the
//!   max, see [`Combine`]) over emotions of `level * table gain`; a behaviour no emotion
//!   mentions has gain 0.
//!   - [`EmotionGainer::thesis_timers`]: section 5.4.3's timers.
//!   - [`EmotionGainer::thesis_gradual`]: section 5.1.7's ramps.
//! - [`FuzzyEmotions`]: emotion levels as the outputs of a fuzzy system over internal state
//!   (time since the goal, recent collisions).
//! - [`MotivationSpec`]: the serde description of any of these (and of fixed gains).
//!
//! The *dominant* emotion is the one with the highest level (a tie keeps the current one);
//! [`Motivation::update`] returns its index on the tick it changes (an "emotion switch").

use alloc::collections::BTreeMap;

use braitenberg_fuzzy::{FuzzySystem, MembershipFunction as Mf, Scratch, SystemBuilder};
use serde::{Deserialize, Serialize};

use crate::error::ControlError;
use crate::motivation::{FixedGains, Motivation, MotivationInput};
use crate::prelude::*;
use crate::validate::{in_range, non_negative, positive, resolve_name};

/// How an emotion's level evolves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum EmotionRule {
    /// The level stays at its initial value.
    Constant {},
    /// Level 1 while `from_s <= s < until_s`, else 0, where `s` is the time since the start or
    /// the last counted goal \[s\] (section 5.4.3's timers).
    Window {
        /// Start of the window \[s\] (>= 0).
        from_s: f64,
        /// End of the window \[s\] (> `from_s`); open-ended if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        until_s: Option<f64>,
    },
    /// `level += rate_per_s * dt`, clamped to `[0, 1]`; set to `on_goal` when a goal is
    /// counted and to `on_collision` on a collision, if given (section 5.1.7).
    Ramp {
        /// Rate \[1/s\] (finite; negative falls).
        rate_per_s: f64,
        /// Level after a counted goal (in `[0, 1]`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        on_goal: Option<f64>,
        /// Level after a collision (in `[0, 1]`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        on_collision: Option<f64>,
    },
}

/// One emotion: its name, initial level, dynamics and the gains it enables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Emotion {
    /// The emotion's name (`hunger`, `wander`, ...).
    pub name: String,
    /// Level at the start (in `[0, 1]`; default 0).
    #[serde(default)]
    pub initial: f64,
    /// Its dynamics.
    pub rule: EmotionRule,
    /// Gain enabled per behaviour name at level 1.
    #[serde(default)]
    pub gains: BTreeMap<String, f64>,
}

impl Emotion {
    /// An emotion with no gains yet.
    pub fn new(name: impl Into<String>, initial: f64, rule: EmotionRule) -> Self {
        Self {
            name: name.into(),
            initial,
            rule,
            gains: BTreeMap::new(),
        }
    }

    /// Adds gains (`behaviour name`, gain at level 1).
    pub fn enabling<'a>(mut self, gains: impl IntoIterator<Item = (&'a str, f64)>) -> Self {
        for (b, g) in gains {
            self.gains.insert(b.to_owned(), g);
        }
        self
    }

    fn validate(&self, field: &str) -> Result<(), ControlError> {
        if self.name.is_empty() {
            return Err(ControlError::field(
                format!("{field}.name"),
                "must not be empty",
            ));
        }
        in_range(format_args!("{field}.initial"), self.initial, 0.0, 1.0)?;
        match self.rule {
            EmotionRule::Constant {} => {}
            EmotionRule::Window { from_s, until_s } => {
                non_negative(format_args!("{field}.rule.from_s"), from_s)?;
                if let Some(u) = until_s {
                    positive(format_args!("{field}.rule.until_s"), u)?;
                    if u <= from_s {
                        return Err(ControlError::field(
                            format!("{field}.rule.until_s"),
                            format!("must be > from_s ({from_s}) (got {u})"),
                        ));
                    }
                }
            }
            EmotionRule::Ramp {
                rate_per_s,
                on_goal,
                on_collision,
            } => {
                crate::validate::finite(format_args!("{field}.rule.rate_per_s"), rate_per_s)?;
                if let Some(v) = on_goal {
                    in_range(format_args!("{field}.rule.on_goal"), v, 0.0, 1.0)?;
                }
                if let Some(v) = on_collision {
                    in_range(format_args!("{field}.rule.on_collision"), v, 0.0, 1.0)?;
                }
            }
        }
        for (b, &g) in &self.gains {
            crate::validate::finite(format_args!("{field}.gains.{b}"), g)?;
        }
        Ok(())
    }
}

/// How the emotions' gain contributions combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// `gain_b = sum_e level_e * table[e][b]`.
    #[default]
    Sum,
    /// `gain_b = max_e level_e * table[e][b]`.
    Max,
}

/// A dense `emotions x behaviours` gain table.
#[derive(Debug, Clone, PartialEq)]
struct GainTable {
    behaviors: usize,
    rows: Vec<f64>,
    combine: Combine,
}

impl GainTable {
    fn write(&self, levels: &[f64], gains: &mut [f64]) {
        for (b, g) in gains.iter_mut().enumerate().take(self.behaviors) {
            let terms = levels
                .iter()
                .enumerate()
                .map(|(e, &l)| l * self.rows[e * self.behaviors + b]);
            *g = match self.combine {
                Combine::Sum => terms.sum(),
                Combine::Max => terms.fold(0.0, f64::max),
            };
        }
        for g in gains.iter_mut().skip(self.behaviors) {
            *g = 0.0;
        }
    }
}

/// The dominant emotion and its switches.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Dominance {
    current: Option<usize>,
}

impl Dominance {
    fn of(levels: &[f64], current: Option<usize>) -> Option<usize> {
        let max = levels.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !max.is_finite() {
            return current;
        }
        if let Some(c) = current.filter(|&c| levels.get(c).is_some_and(|&l| l >= max)) {
            return Some(c);
        }
        levels.iter().position(|&l| l >= max)
    }

    /// Updates; `Some(new)` on a change.
    fn update(&mut self, levels: &[f64]) -> Option<usize> {
        let next = Self::of(levels, self.current);
        let switched = next != self.current;
        self.current = next;
        if switched { next } else { None }
    }
}

/// The end of an update of either motivation: `levels` copied to `emotions`, the gains
/// `table` makes of them written to `gains`; `Some(new)` when the dominant emotion changed.
fn publish(
    levels: &[f64],
    table: &GainTable,
    dominance: &mut Dominance,
    emotions: &mut [f64],
    gains: &mut [f64],
) -> Option<usize> {
    for (o, &l) in emotions.iter_mut().zip(levels) {
        *o = l;
    }
    table.write(levels, gains);
    dominance.update(levels)
}

/// Emotions as data (see the module docs).
///
/// Goals are *counted* (resetting the emotion clock and firing `on_goal` levels) when
/// [`MotivationInput::goal_reached`] is true and at least `goal_refractory_s` have passed since
/// the last reset; the thesis's timers ignore the goal during the 15 s of wander.
///
/// ```
/// use braitenberg_control::motivation::emotions::EmotionGainer;
/// let names = ["move_to_goal", "avoid_obstacle", "head_on", "wall_following", "wander"];
/// let g = EmotionGainer::thesis_timers(&names, 15.0).unwrap();
/// assert_eq!(g.levels(), &[0.0, 1.0]); // hunger, wander
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct EmotionGainer {
    names: Vec<String>,
    emotions: Vec<Emotion>,
    levels: Vec<f64>,
    table: GainTable,
    goal_refractory_s: f64,
    clock_origin_s: f64,
    dominance: Dominance,
}

impl EmotionGainer {
    /// Emotions with their gain tables, resolved against `behavior_names` (registration
    /// order).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `emotions[i].<field>` for a bad value,
    /// `emotions[i].gains.<behaviour>` for an unknown behaviour, or `emotions` when empty or
    /// when two emotions share a name.
    pub fn new<S: AsRef<str>>(
        emotions: Vec<Emotion>,
        behavior_names: &[S],
        combine: Combine,
        goal_refractory_s: f64,
    ) -> Result<Self, ControlError> {
        Self::build(emotions, behavior_names, combine, goal_refractory_s, false)
    }

    fn build<S: AsRef<str>>(
        emotions: Vec<Emotion>,
        behavior_names: &[S],
        combine: Combine,
        goal_refractory_s: f64,
        skip_unknown: bool,
    ) -> Result<Self, ControlError> {
        if emotions.is_empty() {
            return Err(ControlError::field(
                "emotions",
                "needs at least one emotion",
            ));
        }
        non_negative("goal_refractory_s", goal_refractory_s)?;
        let nb = behavior_names.len();
        let mut rows = vec![0.0; emotions.len() * nb];
        for (e, emo) in emotions.iter().enumerate() {
            let field = format!("emotions[{e}]");
            emo.validate(&field)?;
            if emotions[..e].iter().any(|o| o.name == emo.name) {
                return Err(ControlError::field(
                    format!("{field}.name"),
                    format!("duplicate emotion name {:?}", emo.name),
                ));
            }
            for (b, &g) in &emo.gains {
                match resolve_name(&format!("{field}.gains.{b}"), b, behavior_names) {
                    Ok(i) => rows[e * nb + i] = g,
                    Err(_) if skip_unknown => {}
                    Err(err) => return Err(err),
                }
            }
        }
        let levels: Vec<f64> = emotions.iter().map(|e| e.initial).collect();
        let names = emotions.iter().map(|e| e.name.clone()).collect();
        let dominance = Dominance {
            current: Dominance::of(&levels, None),
        };
        Ok(Self {
            names,
            emotions,
            levels,
            table: GainTable {
                behaviors: nb,
                rows,
                combine,
            },
            goal_refractory_s,
            clock_origin_s: 0.0,
            dominance,
        })
    }

    /// The thesis's gain table: hunger enables `move_to_goal`, `avoid_obstacle` and `head_on`;
    /// wander enables `wall_following`, `wander`, `avoid_obstacle` and `head_on` (all with
    /// gain 1; figure 5-12).
    pub fn thesis_table(hunger: Emotion, wander: Emotion) -> Vec<Emotion> {
        vec![
            hunger.enabling([
                ("move_to_goal", 1.0),
                ("avoid_obstacle", 1.0),
                ("head_on", 1.0),
            ]),
            wander.enabling([
                ("wall_following", 1.0),
                ("wander", 1.0),
                ("avoid_obstacle", 1.0),
                ("head_on", 1.0),
            ]),
        ]
    }

    /// Section 5.4.3: emotions `hunger` (index 0) and `wander` (1). Wander is 1 for
    /// `wander_s` seconds (thesis: 15) from the start and from each goal, hunger 1 after that
    /// until the goal is reached; goals during wander are not counted, so "Wander is always
    /// 15 sec, but Hunger may change". Behaviours of the thesis table that are not in
    /// `behavior_names` are skipped.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `wander_s` unless it is > 0.
    pub fn thesis_timers<S: AsRef<str>>(
        behavior_names: &[S],
        wander_s: f64,
    ) -> Result<Self, ControlError> {
        positive("wander_s", wander_s)?;
        let hunger = Emotion::new(
            "hunger",
            0.0,
            EmotionRule::Window {
                from_s: wander_s,
                until_s: None,
            },
        );
        let wander = Emotion::new(
            "wander",
            1.0,
            EmotionRule::Window {
                from_s: 0.0,
                until_s: Some(wander_s),
            },
        );
        Self::build(
            Self::thesis_table(hunger, wander),
            behavior_names,
            Combine::Sum,
            wander_s,
            true,
        )
    }

    /// Section 5.1.7: hunger rises from 0 at `hunger_rate_per_s`, wander falls from 1 at
    /// `wander_rate_per_s` (both clamped to `[0, 1]`); at the goal hunger drops to 0 and
    /// wander jumps to 1. Thesis table, unknown behaviours skipped as in
    /// [`thesis_timers`](Self::thesis_timers).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the rate unless it is >= 0.
    pub fn thesis_gradual<S: AsRef<str>>(
        behavior_names: &[S],
        hunger_rate_per_s: f64,
        wander_rate_per_s: f64,
    ) -> Result<Self, ControlError> {
        non_negative("hunger_rate_per_s", hunger_rate_per_s)?;
        non_negative("wander_rate_per_s", wander_rate_per_s)?;
        let hunger = Emotion::new(
            "hunger",
            0.0,
            EmotionRule::Ramp {
                rate_per_s: hunger_rate_per_s,
                on_goal: Some(0.0),
                on_collision: None,
            },
        );
        let wander = Emotion::new(
            "wander",
            1.0,
            EmotionRule::Ramp {
                rate_per_s: -wander_rate_per_s,
                on_goal: Some(1.0),
                on_collision: None,
            },
        );
        Self::build(
            Self::thesis_table(hunger, wander),
            behavior_names,
            Combine::Sum,
            0.0,
            true,
        )
    }

    /// The current levels, one per emotion.
    pub fn levels(&self) -> &[f64] {
        &self.levels
    }

    /// The emotions.
    pub fn emotions(&self) -> &[Emotion] {
        &self.emotions
    }

    /// The dominant emotion.
    pub fn dominant(&self) -> Option<usize> {
        self.dominance.current
    }

    /// The gain `emotion` enables for `behavior` at level 1.
    pub fn table_gain(&self, emotion: usize, behavior: usize) -> f64 {
        if behavior >= self.table.behaviors {
            return 0.0;
        }
        self.table
            .rows
            .get(emotion * self.table.behaviors + behavior)
            .copied()
            .unwrap_or(0.0)
    }
}

impl Motivation for EmotionGainer {
    fn name(&self) -> &str {
        "emotions"
    }

    fn emotion_names(&self) -> &[String] {
        &self.names
    }

    fn update(
        &mut self,
        input: &MotivationInput<'_>,
        gains: &mut [f64],
        emotions: &mut [f64],
    ) -> Option<usize> {
        let t = input.t_s;
        let goal = input.goal_reached && t - self.clock_origin_s >= self.goal_refractory_s;
        if goal {
            self.clock_origin_s = t;
        }
        let since = t - self.clock_origin_s;
        let dt = input.dt_s.max(0.0);
        for (level, emo) in self.levels.iter_mut().zip(&self.emotions) {
            match emo.rule {
                EmotionRule::Constant {} => {}
                EmotionRule::Window { from_s, until_s } => {
                    let inside = since >= from_s && until_s.is_none_or(|u| since < u);
                    *level = if inside { 1.0 } else { 0.0 };
                }
                EmotionRule::Ramp {
                    rate_per_s,
                    on_goal,
                    on_collision,
                } => {
                    *level = (*level + rate_per_s * dt).clamp(0.0, 1.0);
                    if let (true, Some(v)) = (input.collided, on_collision) {
                        *level = v;
                    }
                    if let (true, Some(v)) = (goal, on_goal) {
                        *level = v;
                    }
                }
            }
        }
        publish(
            &self.levels,
            &self.table,
            &mut self.dominance,
            emotions,
            gains,
        )
    }

    fn reset(&mut self) {
        for (l, e) in self.levels.iter_mut().zip(&self.emotions) {
            *l = e.initial;
        }
        self.clock_origin_s = 0.0;
        self.dominance = Dominance {
            current: Dominance::of(&self.levels, None),
        };
    }
}

/// Emotions as fuzzy rules over internal state (the thesis's conclusion: "the rulebase of the
/// Fuzzy Emotions will be a kind of principles of the robot that gives it a personality").
///
/// The system's two inputs are `time_since_goal_s` (since the start or the last goal, as in
/// [`EmotionGainer`]) and `collisions` (a leaky count: +1 per collision, decaying with time
/// constant `collision_memory_s`); each output is an emotion (its name is the output's name)
/// whose level is the output clamped to `[0, 1]`. Gains come from a table as in
/// [`EmotionGainer`] (summed).
///
/// The default system ([`FuzzyEmotions::default_system`]) has outputs `hunger` and `wander`
/// and the rules
/// - `if time_since_goal_s is short then hunger is low` / `... wander is high`,
/// - `if time_since_goal_s is long and collisions is few then hunger is high` / `... wander
///   is low`,
/// - `if collisions is many then hunger is low` / `... wander is high` (a shaken robot stops
///   chasing food and keeps to walls).
///
/// ```
/// use braitenberg_control::motivation::emotions::FuzzyEmotions;
/// let names = ["move_to_goal", "avoid_obstacle", "head_on", "wall_following", "wander"];
/// let f = FuzzyEmotions::thesis(&names).unwrap();
/// assert_eq!(f.levels().len(), 2);
/// ```
#[derive(Debug, Clone)]
pub struct FuzzyEmotions {
    system: FuzzySystem<'static, f64>,
    scratch: Scratch<f64>,
    names: Vec<String>,
    levels: Vec<f64>,
    table: GainTable,
    collision_memory_s: f64,
    collisions: f64,
    goal_origin_s: f64,
    dominance: Dominance,
}

impl FuzzyEmotions {
    /// The default system (see the type docs): `time_since_goal_s` over `[0, 60]` s
    /// (`short` below 10-20 s, `long` above), `collisions` over `[0, 5]` (`few` below
    /// 0.5-1.5, `many` above), outputs `hunger` and `wander` over `[0, 1]` (`low`, `high`).
    ///
    /// # Errors
    /// Never in practice (the definition is fixed).
    pub fn default_system() -> Result<FuzzySystem<'static, f64>, ControlError> {
        let fz = |e: braitenberg_fuzzy::FuzzyError| {
            ControlError::field("fuzzy_emotions.system", e.to_string())
        };
        let (ninf, inf) = (f64::NEG_INFINITY, f64::INFINITY);
        let trap = |a, b, c, d| Mf::Trapezoid { a, b, c, d };
        let mut b = SystemBuilder::<f64>::new("fuzzy_emotions");
        b.input("time_since_goal_s", 0.0, 60.0)
            .term("short", trap(ninf, ninf, 10.0, 20.0))
            .map_err(fz)?
            .term("long", trap(10.0, 20.0, inf, inf))
            .map_err(fz)?;
        b.input("collisions", 0.0, 5.0)
            .term("few", trap(ninf, ninf, 0.5, 1.5))
            .map_err(fz)?
            .term("many", trap(0.5, 1.5, inf, inf))
            .map_err(fz)?;
        for out in ["hunger", "wander"] {
            b.output(out, 0.0, 1.0)
                .term("low", trap(ninf, ninf, 0.2, 0.5))
                .map_err(fz)?
                .term("high", trap(0.5, 0.8, inf, inf))
                .map_err(fz)?
                .no_rule_fired(braitenberg_fuzzy::NoRuleFired::Default(0.0));
        }
        for rule in [
            "if time_since_goal_s is short then hunger is low",
            "if time_since_goal_s is short then wander is high",
            "if time_since_goal_s is long and collisions is few then hunger is high",
            "if time_since_goal_s is long and collisions is few then wander is low",
            "if collisions is many then hunger is low",
            "if collisions is many then wander is high",
        ] {
            b.rule(rule).map_err(fz)?;
        }
        b.build().map_err(fz)
    }

    /// The default system with the thesis's gain table (hunger and wander as in
    /// [`EmotionGainer::thesis_table`]), 10 s collision memory; unknown behaviours skipped.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn thesis<S: AsRef<str>>(behavior_names: &[S]) -> Result<Self, ControlError> {
        let table = EmotionGainer::thesis_table(
            Emotion::new("hunger", 0.0, EmotionRule::Constant {}),
            Emotion::new("wander", 0.0, EmotionRule::Constant {}),
        );
        let gains: BTreeMap<String, BTreeMap<String, f64>> =
            table.into_iter().map(|e| (e.name, e.gains)).collect();
        Self::build(Self::default_system()?, &gains, behavior_names, 10.0, true)
    }

    /// Any system with two inputs (`time_since_goal_s`, `collisions`) and at least one output
    /// (one per emotion); `gains` maps emotion (output) names to behaviour-name gain tables.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `fuzzy_emotions.system` for wrong counts,
    /// `fuzzy_emotions.gains.<emotion>` for an emotion that is no output,
    /// `fuzzy_emotions.gains.<emotion>.<behaviour>` for an unknown behaviour, or
    /// `fuzzy_emotions.collision_memory_s` unless it is > 0.
    pub fn new<S: AsRef<str>>(
        system: FuzzySystem<'static, f64>,
        gains: &BTreeMap<String, BTreeMap<String, f64>>,
        behavior_names: &[S],
        collision_memory_s: f64,
    ) -> Result<Self, ControlError> {
        Self::build(system, gains, behavior_names, collision_memory_s, false)
    }

    fn build<S: AsRef<str>>(
        system: FuzzySystem<'static, f64>,
        gains: &BTreeMap<String, BTreeMap<String, f64>>,
        behavior_names: &[S],
        collision_memory_s: f64,
        skip_unknown: bool,
    ) -> Result<Self, ControlError> {
        positive("fuzzy_emotions.collision_memory_s", collision_memory_s)?;
        let req = system.requirements();
        if req.inputs != 2 || req.outputs == 0 {
            return Err(ControlError::field(
                "fuzzy_emotions.system",
                format!(
                    "system {:?} has {} inputs and {} outputs but fuzzy_emotions needs 2 inputs \
                     (time_since_goal_s, collisions) and at least 1 output",
                    system.name(),
                    req.inputs,
                    req.outputs
                ),
            ));
        }
        let names: Vec<String> = system
            .outputs()
            .iter()
            .map(|o| o.name.to_string())
            .collect();
        let nb = behavior_names.len();
        let mut rows = vec![0.0; names.len() * nb];
        for (emotion, table) in gains {
            let field = format!("fuzzy_emotions.gains.{emotion}");
            let Some(e) = names.iter().position(|n| n == emotion) else {
                return Err(ControlError::field(
                    field,
                    format!("no such emotion (the system's outputs: {names:?})"),
                ));
            };
            for (b, &g) in table {
                crate::validate::finite(format_args!("{field}.{b}"), g)?;
                match resolve_name(&format!("{field}.{b}"), b, behavior_names) {
                    Ok(i) => rows[e * nb + i] = g,
                    Err(_) if skip_unknown => {}
                    Err(err) => return Err(err),
                }
            }
        }
        let scratch = Scratch::new(&system);
        let levels = vec![0.0; names.len()];
        let mut me = Self {
            system,
            scratch,
            names,
            levels,
            table: GainTable {
                behaviors: nb,
                rows,
                combine: Combine::Sum,
            },
            collision_memory_s,
            collisions: 0.0,
            goal_origin_s: 0.0,
            dominance: Dominance { current: None },
        };
        me.evaluate(0.0);
        me.dominance.current = Dominance::of(&me.levels, None);
        Ok(me)
    }

    fn evaluate(&mut self, since_goal_s: f64) {
        let inputs = [since_goal_s, self.collisions];
        // On an evaluation error (impossible for finite inputs) the levels are kept.
        if self
            .system
            .evaluate(&inputs, &mut self.scratch, &mut self.levels)
            .is_ok()
        {
            for l in &mut self.levels {
                *l = if l.is_finite() {
                    l.clamp(0.0, 1.0)
                } else {
                    0.0
                };
            }
        }
    }

    /// The current levels, one per output.
    pub fn levels(&self) -> &[f64] {
        &self.levels
    }

    /// The leaky collision count.
    pub fn collisions(&self) -> f64 {
        self.collisions
    }

    /// The fuzzy system.
    pub fn system(&self) -> &FuzzySystem<'static, f64> {
        &self.system
    }
}

impl Motivation for FuzzyEmotions {
    fn name(&self) -> &str {
        "fuzzy_emotions"
    }

    fn emotion_names(&self) -> &[String] {
        &self.names
    }

    fn update(
        &mut self,
        input: &MotivationInput<'_>,
        gains: &mut [f64],
        emotions: &mut [f64],
    ) -> Option<usize> {
        let dt = input.dt_s.max(0.0);
        self.collisions *= libm::exp(-dt / self.collision_memory_s);
        if input.collided {
            self.collisions += 1.0;
        }
        if input.goal_reached {
            self.goal_origin_s = input.t_s;
        }
        self.evaluate((input.t_s - self.goal_origin_s).max(0.0));
        publish(
            &self.levels,
            &self.table,
            &mut self.dominance,
            emotions,
            gains,
        )
    }

    fn reset(&mut self) {
        self.collisions = 0.0;
        self.goal_origin_s = 0.0;
        self.evaluate(0.0);
        self.dominance.current = Dominance::of(&self.levels, None);
    }
}

/// Fixed gains by behaviour name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FixedGainsSpec {
    /// Gain per behaviour name.
    pub gains: BTreeMap<String, f64>,
    /// Gain of the behaviours not listed (default 1).
    pub default_gain: f64,
}

impl Default for FixedGainsSpec {
    fn default() -> Self {
        Self {
            gains: BTreeMap::new(),
            default_gain: 1.0,
        }
    }
}

/// [`EmotionGainer`]'s spec.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EmotionsSpec {
    /// The emotions with their rules and gain tables.
    pub emotions: Vec<Emotion>,
    /// Sum (default) or max.
    pub combine: Combine,
    /// Goals within this time of the last reset are not counted \[s\] (>= 0; default 0).
    pub goal_refractory_s: f64,
}

/// [`EmotionGainer::thesis_timers`]' spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThesisTimersSpec {
    /// Length of the wander phase \[s\] (> 0; default 15).
    pub wander_s: f64,
}

impl Default for ThesisTimersSpec {
    fn default() -> Self {
        Self { wander_s: 15.0 }
    }
}

/// [`EmotionGainer::thesis_gradual`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThesisGradualSpec {
    /// Rise rate of hunger \[1/s\] (>= 0; default 1/15).
    pub hunger_rate_per_s: f64,
    /// Fall rate of wander \[1/s\] (>= 0; default 1/15).
    pub wander_rate_per_s: f64,
}

impl Default for ThesisGradualSpec {
    fn default() -> Self {
        Self {
            hunger_rate_per_s: 1.0 / 15.0,
            wander_rate_per_s: 1.0 / 15.0,
        }
    }
}

/// [`FuzzyEmotions`]' spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyEmotionsSpec {
    /// An inline fuzzy system; the default system if neither this nor `system_file` is given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<FuzzySystem<'static, f64>>,
    /// A fuzzy system file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system_file: Option<String>,
    /// Gain tables per emotion (output) name; the thesis table if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gains: Option<BTreeMap<String, BTreeMap<String, f64>>>,
    /// Time constant of the leaky collision count \[s\] (> 0; default 10).
    pub collision_memory_s: f64,
}

impl Default for FuzzyEmotionsSpec {
    fn default() -> Self {
        Self {
            system: None,
            system_file: None,
            gains: None,
            collision_memory_s: 10.0,
        }
    }
}

/// A motivation as a scenario file names it.
///
/// ```toml
/// [motivation]
/// type = "thesis_timers"
/// wander_s = 15.0
/// ```
/// ```toml
/// [motivation]
/// type = "fixed"
/// gains = { avoid_obstacle = 1.0, move_to_goal = 0.8 }
/// ```
/// ```toml
/// [motivation]
/// type = "emotions"
/// [[motivation.emotions]]
/// name = "hunger"
/// rule = { kind = "ramp", rate_per_s = 0.1, on_goal = 0.0 }
/// gains = { move_to_goal = 1.0, avoid_obstacle = 1.0 }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
// Built once at set-up; boxing a variant would change the public API.
#[allow(clippy::large_enum_variant)]
pub enum MotivationSpec {
    /// [`FixedGains`].
    Fixed(FixedGainsSpec),
    /// [`EmotionGainer::new`].
    Emotions(EmotionsSpec),
    /// [`EmotionGainer::thesis_timers`].
    ThesisTimers(ThesisTimersSpec),
    /// [`EmotionGainer::thesis_gradual`].
    ThesisGradual(ThesisGradualSpec),
    /// [`FuzzyEmotions`].
    FuzzyEmotions(FuzzyEmotionsSpec),
}

impl Default for MotivationSpec {
    /// Fixed gains of 1.
    fn default() -> Self {
        Self::Fixed(FixedGainsSpec::default())
    }
}

impl MotivationSpec {
    /// The fuzzy emotions' system and system file (`None` for the other motivations), for a
    /// caller that reads files (see `BehaviorSpec::system_slots_mut`).
    pub fn system_slots_mut(
        &mut self,
    ) -> Option<(&mut Option<FuzzySystem<'static, f64>>, &mut Option<String>)> {
        match self {
            Self::FuzzyEmotions(s) => Some((&mut s.system, &mut s.system_file)),
            _ => None,
        }
    }

    /// The `type` key.
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::Fixed(_) => "fixed",
            Self::Emotions(_) => "emotions",
            Self::ThesisTimers(_) => "thesis_timers",
            Self::ThesisGradual(_) => "thesis_gradual",
            Self::FuzzyEmotions(_) => "fuzzy_emotions",
        }
    }

    /// Checks every value, resolves behaviour names against `behavior_names` (registration
    /// order) and builds the motivation.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the field (`<type>.` prefixed, e.g.
    /// `fixed.gains.wandr` for an unknown behaviour).
    pub fn build<S: AsRef<str>>(
        &self,
        behavior_names: &[S],
    ) -> Result<Box<dyn Motivation>, ControlError> {
        let t = self.type_name();
        let prefix = |e: ControlError| match e {
            ControlError::InvalidField { field, reason }
                if !field.starts_with(&format!("{t}.")) =>
            {
                ControlError::InvalidField {
                    field: format!("{t}.{field}"),
                    reason,
                }
            }
            other => other,
        };
        Ok(match self {
            Self::Fixed(s) => {
                let d = crate::validate::finite("default_gain", s.default_gain)
                    .map_err(|e| prefix(e.into()))?;
                let mut gains = vec![d; behavior_names.len()];
                for (b, &g) in &s.gains {
                    let field = format!("gains.{b}");
                    let i = resolve_name(&field, b, behavior_names).map_err(prefix)?;
                    gains[i] = crate::validate::finite(&field, g).map_err(|e| prefix(e.into()))?;
                }
                Box::new(FixedGains::new(gains))
            }
            Self::Emotions(s) => Box::new(
                EmotionGainer::new(
                    s.emotions.clone(),
                    behavior_names,
                    s.combine,
                    s.goal_refractory_s,
                )
                .map_err(prefix)?,
            ),
            Self::ThesisTimers(s) => {
                Box::new(EmotionGainer::thesis_timers(behavior_names, s.wander_s).map_err(prefix)?)
            }
            Self::ThesisGradual(s) => Box::new(
                EmotionGainer::thesis_gradual(
                    behavior_names,
                    s.hunger_rate_per_s,
                    s.wander_rate_per_s,
                )
                .map_err(prefix)?,
            ),
            Self::FuzzyEmotions(s) => {
                let system = match (&s.system, &s.system_file) {
                    (Some(_), Some(_)) => {
                        return Err(ControlError::field(
                            "fuzzy_emotions.system_file",
                            "give either `system` or `system_file`, not both",
                        ));
                    }
                    (Some(sys), None) => sys.clone(),
                    (None, Some(p)) => {
                        return Err(crate::behaviors::unloaded_file(
                            "fuzzy_emotions.system_file",
                            p,
                        ));
                    }
                    (None, None) => FuzzyEmotions::default_system()?,
                };
                if let Some(g) = &s.gains {
                    Box::new(FuzzyEmotions::new(
                        system,
                        g,
                        behavior_names,
                        s.collision_memory_s,
                    )?)
                } else {
                    let table = EmotionGainer::thesis_table(
                        Emotion::new("hunger", 0.0, EmotionRule::Constant {}),
                        Emotion::new("wander", 0.0, EmotionRule::Constant {}),
                    );
                    let g: BTreeMap<String, BTreeMap<String, f64>> =
                        table.into_iter().map(|e| (e.name, e.gains)).collect();
                    Box::new(FuzzyEmotions::build(
                        system,
                        &g,
                        behavior_names,
                        s.collision_memory_s,
                        true,
                    )?)
                }
            }
        })
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn dominance_keeps_the_current_emotion_on_a_tie() {
        let mut d = Dominance {
            current: Dominance::of(&[0.5, 0.5], None),
        };
        assert_eq!(d.current, Some(0), "lowest index first");
        assert_eq!(d.update(&[0.4, 0.6]), Some(1));
        assert_eq!(d.update(&[0.6, 0.6]), None, "tie: wander stays");
        assert_eq!(d.current, Some(1));
        assert_eq!(d.update(&[0.7, 0.6]), Some(0));
    }

    #[test]
    fn gain_table_sums_or_takes_the_max_and_zeroes_extra_slots() {
        let t = GainTable {
            behaviors: 2,
            rows: vec![1.0, 0.5, 0.0, 2.0],
            combine: Combine::Sum,
        };
        let mut g = [9.0; 3];
        t.write(&[0.5, 0.25], &mut g);
        assert_eq!(g, [0.5, 0.75, 0.0]);
        let t = GainTable {
            combine: Combine::Max,
            ..t
        };
        t.write(&[0.5, 0.25], &mut g);
        assert_eq!(g, [0.5, 0.5, 0.0]);
    }
}
