//! Coordination (sections 2.2 and 2.3): every method the thesis names, each a
//! [`Coordinator`], and [`CoordinatorSpec`], their serde description for scenario files.
//!
//! | type | kind | thesis |
//! |---|---|---|
//! | [`Adder`] | cooperative | 5.1.8: gained speeds and steers summed, head-on built in |
//! | [`VectorSum`] | cooperative | 2.2.1.2 potential fields, 2.3.2 motor schemas |
//! | [`FuzzyFusion`] | cooperative | 2.2.1.2 "fuzzy": command fusion of fuzzy sets |
//! | [`PriorityArbiter`] | competitive | 2.2.1.1 arbitration: strict hierarchy |
//! | [`ActionSelection`] | competitive | 2.2.1.1 action selection: situation and motivation |
//! | [`Voting`] | competitive | 2.2.1.1 voting (figure 2-22, DAMN) |
//! | [`Subsumption`] | architecture | 2.3.1: AFSM layers, inhibition and suppression |
//!
//! Every coordinator ends with the same [`Limits`]. None allocates in
//! [`coordinate`](Coordinator::coordinate).
//!
//! # Scenario files
//! ```
//! use braitenberg_control::coordination::CoordinatorSpec;
//! let spec: CoordinatorSpec = toml::from_str(r#"
//! type = "adder"
//! head_on_gain_per_s = 1.0
//! [limits]
//! max_speed_mps = 0.8
//! "#).unwrap();
//! let c = spec.build(&["avoid_obstacle", "move_to_goal"]).unwrap();
//! assert_eq!(c.name(), "adder");
//! ```

use crate::prelude::*;

/// `impl Coordinator for $ty` for a coordinator that combines the gained responses alone (the
/// perception is not needed): `name` is `$name`, `coordinate` is `self.$method(responses,
/// gains)`, and `reset` (default: nothing to reset) is `$reset(self)`.
macro_rules! coordinator_from_responses {
    ($ty:ty, $name:literal, $method:ident $(, reset = $reset:expr)?) => {
        impl $crate::behavior::Coordinator for $ty {
            fn name(&self) -> &str {
                $name
            }

            fn coordinate(
                &mut self,
                _perception: &$crate::behavior::Perception<'_>,
                responses: &[$crate::behavior::MotionCommand],
                gains: &[f64],
            ) -> $crate::behavior::Coordinated {
                self.$method(responses, gains)
            }

            $(
                fn reset(&mut self) {
                    let reset: fn(&mut Self) = $reset;
                    reset(self);
                }
            )?
        }
    };
}

mod action_selection;
mod adder;
mod fuzzy_fusion;
mod limits;
mod priority;
mod subsumption;
mod vector_sum;
mod voting;

use serde::{Deserialize, Serialize};

pub use action_selection::{ActionSelection, Urgency};
pub use adder::{Adder, Normalization};
pub use fuzzy_fusion::FuzzyFusion;
pub use limits::Limits;
pub use priority::{PriorityArbiter, PriorityLevel};
pub use subsumption::{Layer, LayerState, Subsumption, Trigger, Wire};
pub use vector_sum::VectorSum;
pub use voting::Voting;

use crate::behavior::{Coordinator, MotionCommand};
use crate::error::ControlError;
use crate::validate::{Invalid, non_negative, positive, resolve_name};

/// The channels of a command: `[speed, steer, yaw rate]`.
pub(crate) fn channels(cmd: &MotionCommand) -> [Option<f64>; 3] {
    [cmd.speed_mps, cmd.steer_rad, cmd.yaw_rate_radps]
}

/// `(steer, gain)` of every response that commands a steer and has gain > 0: the sets of
/// [`FuzzyFusion`] and the voters of [`Voting`].
pub(crate) fn gained_steers<'a>(
    responses: &'a [MotionCommand],
    gains: &'a [f64],
) -> impl Iterator<Item = (f64, f64)> + 'a {
    responses
        .iter()
        .zip(gains)
        .filter_map(|(cmd, &g)| cmd.steer_rad.filter(|_| g > 0.0).map(|s| (s, g)))
}

/// `(speed, yaw rate)` of the coordinators that choose only the steer ([`FuzzyFusion`],
/// [`Voting`]): speed is the gain-weighted mean of the speeds commanded by behaviours with
/// gain > 0 (0 if there are none), yaw rate the sum of the gained yaw rates.
pub(crate) fn mean_speed_and_yaw_sum(responses: &[MotionCommand], gains: &[f64]) -> (f64, f64) {
    let (mut v, mut gv, mut w) = (0.0, 0.0, 0.0);
    for (cmd, &g) in responses.iter().zip(gains) {
        if let (Some(x), true) = (cmd.speed_mps, g > 0.0) {
            v += g * x;
            gv += g;
        }
        if let Some(r) = cmd.yaw_rate_radps {
            w += g * r;
        }
    }
    (if gv > 0.0 { v / gv } else { 0.0 }, w)
}

/// [`Adder`]'s spec.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdderSpec {
    /// Output limits.
    pub limits: Limits,
    /// Built-in head-on rate \[1/s\] on the summed steer (>= 0; default 0: off).
    pub head_on_gain_per_s: f64,
    /// The head-on behaviour whose gain scales the built-in head-on (its own response is then
    /// ignored).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub head_on_behavior: Option<String>,
    /// Plain sums or gain-weighted means.
    pub normalization: Normalization,
}

/// [`VectorSum`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VectorSumSpec {
    /// Output limits.
    pub limits: Limits,
    /// Length of a steer-only command's vector \[m/s\] (>= 0; default 0.5).
    pub steer_only_speed_mps: f64,
}

impl Default for VectorSumSpec {
    fn default() -> Self {
        Self {
            limits: Limits::default(),
            steer_only_speed_mps: 0.5,
        }
    }
}

/// [`FuzzyFusion`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyFusionSpec {
    /// Output limits.
    pub limits: Limits,
    /// Half-width of each behaviour's triangle \[rad\] (> 0; default 0.4).
    pub half_width_rad: f64,
    /// Samples of the steer universe (>= 3; default 181).
    pub resolution: usize,
}

impl Default for FuzzyFusionSpec {
    fn default() -> Self {
        Self {
            limits: Limits::default(),
            half_width_rad: 0.4,
            resolution: 181,
        }
    }
}

/// One level of a [`PrioritySpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorityLevelSpec {
    /// The behaviour's name.
    pub behavior: String,
    /// Activity threshold on `|steer|` \[rad\] (>= 0; default 0).
    #[serde(default)]
    pub min_abs_steer_rad: f64,
    /// Activity threshold on `|speed|` \[m/s\] (>= 0; default 0).
    #[serde(default)]
    pub min_abs_speed_mps: f64,
}

/// [`PriorityArbiter`]'s spec.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PrioritySpec {
    /// Output limits.
    pub limits: Limits,
    /// The hierarchy, highest first; empty: every behaviour in registration order (the first
    /// highest), without thresholds.
    pub levels: Vec<PriorityLevelSpec>,
}

/// One entry of an [`ActionSelectionSpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UrgencySpec {
    /// The behaviour's name.
    pub behavior: String,
    /// Its urgency.
    pub urgency: Urgency,
}

/// [`ActionSelection`]'s spec.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ActionSelectionSpec {
    /// Output limits.
    pub limits: Limits,
    /// Urgencies by behaviour name; unlisted behaviours have urgency 1.
    pub urgencies: Vec<UrgencySpec>,
}

/// [`Voting`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VotingSpec {
    /// Output limits.
    pub limits: Limits,
    /// Number of candidate steers (>= 2; default 31).
    pub angles: usize,
    /// Standard deviation of each vote's bell \[rad\] (> 0; default 0.2).
    pub spread_rad: f64,
}

impl Default for VotingSpec {
    fn default() -> Self {
        Self {
            limits: Limits::default(),
            angles: 31,
            spread_rad: 0.2,
        }
    }
}

/// One layer of a [`SubsumptionSpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// The behaviour's name.
    pub behavior: String,
    /// When the layer's AFSM fires (default `always`).
    #[serde(default = "always")]
    pub trigger: Trigger,
    /// `suppress` (default) or `inhibit`.
    #[serde(default)]
    pub wire: Wire,
    /// AFSM timer \[s\] (>= 0; default 0).
    #[serde(default)]
    pub hold_s: f64,
}

fn always() -> Trigger {
    Trigger::Always {}
}

/// [`Subsumption`]'s spec.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SubsumptionSpec {
    /// Output limits.
    pub limits: Limits,
    /// The layers, lowest first (at least one).
    pub layers: Vec<LayerSpec>,
}

/// A coordinator as a scenario file names it: `type` is the method, the other keys its
/// parameters (all optional except the behaviour lists of `subsumption`).
///
/// ```toml
/// [coordinator]
/// type = "subsumption"
/// limits = { max_speed_mps = 0.8, min_speed_mps = -0.3 }
/// layers = [
///   { behavior = "wander" },
///   { behavior = "avoid_obstacle", trigger = { kind = "obstacle_within", range_m = 2.0 } },
///   { behavior = "back_up", wire = "inhibit", hold_s = 1.0, trigger = { kind = "nearest_within", distance_m = 0.4 } },
/// ]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum CoordinatorSpec {
    /// [`Adder`].
    Adder(AdderSpec),
    /// [`VectorSum`].
    VectorSum(VectorSumSpec),
    /// [`FuzzyFusion`].
    FuzzyFusion(FuzzyFusionSpec),
    /// [`PriorityArbiter`].
    Priority(PrioritySpec),
    /// [`ActionSelection`].
    ActionSelection(ActionSelectionSpec),
    /// [`Voting`].
    Voting(VotingSpec),
    /// [`Subsumption`].
    Subsumption(SubsumptionSpec),
}

impl Default for CoordinatorSpec {
    /// The plain adder.
    fn default() -> Self {
        Self::Adder(AdderSpec::default())
    }
}

fn check_urgency(field: &str, u: &Urgency) -> Result<(), Invalid> {
    match *u {
        Urgency::Constant { value } => non_negative(format_args!("{field}.value"), value).map(drop),
        Urgency::ObstacleProximity { influence_m } | Urgency::WallProximity { influence_m } => {
            positive(format_args!("{field}.influence_m"), influence_m).map(drop)
        }
        Urgency::GoalDistance { full_at_m } => {
            positive(format_args!("{field}.full_at_m"), full_at_m).map(drop)
        }
        Urgency::SteerMagnitude { full_at_rad } => {
            positive(format_args!("{field}.full_at_rad"), full_at_rad).map(drop)
        }
    }
}

fn check_trigger(field: &str, t: &Trigger) -> Result<(), Invalid> {
    match *t {
        Trigger::Always {} | Trigger::GoalPresent {} => Ok(()),
        Trigger::ObstacleWithin { range_m } | Trigger::WallWithin { range_m } => {
            positive(format_args!("{field}.range_m"), range_m).map(drop)
        }
        Trigger::NearestWithin { distance_m } => {
            positive(format_args!("{field}.distance_m"), distance_m).map(drop)
        }
        Trigger::ResponseActive { min_abs_steer_rad } => {
            non_negative(format_args!("{field}.min_abs_steer_rad"), min_abs_steer_rad).map(drop)
        }
    }
}

impl CoordinatorSpec {
    /// The `type` key (also the built coordinator's [`name`](Coordinator::name)).
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::Adder(_) => "adder",
            Self::VectorSum(_) => "vector_sum",
            Self::FuzzyFusion(_) => "fuzzy_fusion",
            Self::Priority(_) => "priority",
            Self::ActionSelection(_) => "action_selection",
            Self::Voting(_) => "voting",
            Self::Subsumption(_) => "subsumption",
        }
    }

    /// Checks every value, resolves behaviour names against `behavior_names` (registration
    /// order) and builds the coordinator.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the field (`voting.spread_rad`,
    /// `subsumption.layers[1].behavior` for an unknown behaviour).
    pub fn build<S: AsRef<str>>(
        &self,
        behavior_names: &[S],
    ) -> Result<Box<dyn Coordinator>, ControlError> {
        let t = self.type_name();
        let f = |field: &str| format!("{t}.{field}");
        Ok(match self {
            Self::Adder(s) => {
                s.limits.validate(&f("limits"))?;
                let k = non_negative(f("head_on_gain_per_s"), s.head_on_gain_per_s)?;
                let idx = match &s.head_on_behavior {
                    Some(name) => {
                        if k == 0.0 {
                            return Err(ControlError::field(
                                f("head_on_gain_per_s"),
                                "must be > 0 when head_on_behavior is set",
                            ));
                        }
                        Some(resolve_name(&f("head_on_behavior"), name, behavior_names)?)
                    }
                    None => None,
                };
                Box::new(
                    Adder::new(s.limits)
                        .with_head_on(k, idx)
                        .with_normalization(s.normalization),
                )
            }
            Self::VectorSum(s) => {
                s.limits.validate(&f("limits"))?;
                let m = non_negative(f("steer_only_speed_mps"), s.steer_only_speed_mps)?;
                Box::new(VectorSum::new(s.limits, m))
            }
            Self::FuzzyFusion(s) => {
                s.limits.validate(&f("limits"))?;
                let w = positive(f("half_width_rad"), s.half_width_rad)?;
                if s.resolution < 3 {
                    return Err(ControlError::field(f("resolution"), "must be >= 3"));
                }
                Box::new(FuzzyFusion::new(s.limits, w, s.resolution))
            }
            Self::Priority(s) => {
                s.limits.validate(&f("limits"))?;
                let levels = if s.levels.is_empty() {
                    (0..behavior_names.len()).map(PriorityLevel::new).collect()
                } else {
                    let mut levels = Vec::with_capacity(s.levels.len());
                    for (i, l) in s.levels.iter().enumerate() {
                        let p = |x: &str| f(&format!("levels[{i}].{x}"));
                        levels.push(PriorityLevel {
                            behavior: resolve_name(&p("behavior"), &l.behavior, behavior_names)?,
                            min_abs_steer_rad: non_negative(
                                p("min_abs_steer_rad"),
                                l.min_abs_steer_rad,
                            )?,
                            min_abs_speed_mps: non_negative(
                                p("min_abs_speed_mps"),
                                l.min_abs_speed_mps,
                            )?,
                        });
                    }
                    levels
                };
                Box::new(PriorityArbiter::new(levels, s.limits))
            }
            Self::ActionSelection(s) => {
                s.limits.validate(&f("limits"))?;
                let mut urgencies = vec![Urgency::default(); behavior_names.len()];
                for (i, u) in s.urgencies.iter().enumerate() {
                    let p = |x: &str| f(&format!("urgencies[{i}].{x}"));
                    let idx = resolve_name(&p("behavior"), &u.behavior, behavior_names)?;
                    check_urgency(&p("urgency"), &u.urgency)?;
                    urgencies[idx] = u.urgency;
                }
                Box::new(ActionSelection::new(urgencies, s.limits))
            }
            Self::Voting(s) => {
                s.limits.validate(&f("limits"))?;
                if s.angles < 2 {
                    return Err(ControlError::field(f("angles"), "must be >= 2"));
                }
                let sp = positive(f("spread_rad"), s.spread_rad)?;
                Box::new(Voting::new(s.limits, s.angles, sp))
            }
            Self::Subsumption(s) => {
                s.limits.validate(&f("limits"))?;
                if s.layers.is_empty() {
                    return Err(ControlError::field(f("layers"), "needs at least one layer"));
                }
                let mut layers = Vec::with_capacity(s.layers.len());
                for (i, l) in s.layers.iter().enumerate() {
                    let p = |x: &str| f(&format!("layers[{i}].{x}"));
                    check_trigger(&p("trigger"), &l.trigger)?;
                    layers.push(Layer {
                        behavior: resolve_name(&p("behavior"), &l.behavior, behavior_names)?,
                        trigger: l.trigger,
                        wire: l.wire,
                        hold_s: non_negative(p("hold_s"), l.hold_s)?,
                    });
                }
                Box::new(Subsumption::new(layers, s.limits))
            }
        })
    }
}
