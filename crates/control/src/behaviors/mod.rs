//! The behaviours (section 2.1.2, chapter 3): one type per job, each implementing
//! [`Behavior`], and [`BehaviorSpec`], their serde description for scenario files.
//!
//! | type | thesis | reads | commands |
//! |---|---|---|---|
//! | [`AvoidObstacle`] | 3.2, table 3-1 | six obstacle sonars | steer |
//! | [`MoveToGoal`] | 3.3, table 3-2, figure 3-15 | goal distance, bearing | speed, steer |
//! | [`WallFollowing`] | 3.4, table 3-3 | front, left, right wall sensors | steer |
//! | [`HeadOn`] | 2.1.2.5 | previous coordinated steer | yaw rate |
//! | [`Wander`] | 5.1.6 | its seeded generator | speed, steer |
//! | [`Track`] | 2.1.2.4 | the moving target's position | speed, steer |
//! | [`BackUp`] | 2.3.3, figure 2-29 | nothing | speed (reverse), steer |
//! | [`PotentialMoveToGoal`] | 2.1.2.2 | goal | vector (speed, steer) |
//! | [`PotentialAvoidObstacle`] | 2.1.2.3 | sonars or nearest obstacle | vector (speed, steer) |
//! | [`BraitenbergVehicle`] | 2.1.2.1, figure 2-5 | two stimulus sensors (the goal) | speed, steer 0, yaw rate |
//!
//! The fuzzy behaviours own a [`FuzzySystem`] and its [`Scratch`](braitenberg_fuzzy::Scratch)
//! and accept any user system with the right numbers of inputs and outputs (for example one
//! loaded from a file by braitenberg-sim's `load_fuzzy_system`). No behaviour allocates in
//! [`respond`](Behavior::respond).
//!
//! # Scenario files
//! ```
//! use braitenberg_control::behaviors::BehaviorSpec;
//! let specs: Vec<BehaviorSpec> = toml::from_str::<toml::Table>(r#"
//! [[behaviors]]
//! type = "avoid_obstacle"
//! [[behaviors]]
//! type = "move_to_goal"
//! variant = "clear_ahead"
//! [[behaviors]]
//! type = "wander"
//! seed = 7
//! period_s = 3.0
//! "#).unwrap()["behaviors"].clone().try_into().unwrap();
//! let built: Vec<_> = specs.iter().map(|s| s.build().unwrap()).collect();
//! assert_eq!(built[1].name(), "move_to_goal");
//! ```

use crate::prelude::*;
mod avoid_obstacle;
mod back_up;
mod free_direction;
mod fuzzy_core;
mod head_on;
mod move_to_goal;
mod potential;
mod track;
mod vehicle;
mod wall_following;
mod wander;

use braitenberg_fuzzy::FuzzySystem;
use serde::{Deserialize, Serialize};

pub use avoid_obstacle::AvoidObstacle;
pub use back_up::BackUp;
pub use free_direction::{
    DIRECTIONS as FREE_DIRECTIONS, FreeDirection, FreeDirectionParams, Mode as FreeDirectionMode,
    default_speed_system,
};
pub use head_on::HeadOn;
pub use move_to_goal::MoveToGoal;
pub use potential::{ObstacleSource, PotentialAvoidObstacle, PotentialMoveToGoal};
pub use track::Track;
pub use vehicle::{BraitenbergVehicle, BraitenbergVehicleSpec, VehicleKind, VehicleParams};
pub use wall_following::{WHOLE_HARD_TURNS_RAD, WallFollowing};
pub use wander::{Wander, WanderParams};

use crate::behavior::Behavior;
use crate::error::ControlError;
use crate::validate::{finite, in_range, non_negative, positive};
use fuzzy_core::resolve_system;
pub(crate) use fuzzy_core::unloaded_file;

/// A fuzzy behaviour's system: the thesis's by default, else inline or from a file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyBehaviorSpec {
    /// The behaviour's name (its key in gain tables and recordings); the type's name if
    /// absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// An inline fuzzy system definition.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<FuzzySystem<'static, f64>>,
    /// A fuzzy system file (`.toml`, `.json`, `.yaml`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system_file: Option<String>,
    /// How the built-in thesis system treats its hard turns (only without `system` and
    /// `system_file`). Absent: [`HardTurns::Whole`] for wall following (robust at corners),
    /// [`HardTurns::Cut`] for avoid obstacle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hard_turns: Option<HardTurns>,
}

/// The steer universe of a built-in thesis steer system (the membership figures are lost;
/// see [`WallFollowing`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HardTurns {
    /// The fuzzy crate's system as it is: universe `[-pi/2, pi/2]`, which cuts the hard-turn
    /// triangles (peaks at `±pi/2`) in half.
    Cut,
    /// Universe `[-3pi/4, 3pi/4]`: the hard turns count whole in the centroid
    /// ([`WHOLE_HARD_TURNS_RAD`]).
    Whole,
}

/// The system of a fuzzy behaviour spec; `hard_turns` only goes with the built-in one.
fn resolve_fuzzy(
    behavior: &str,
    s: &FuzzyBehaviorSpec,
) -> Result<Option<FuzzySystem<'static, f64>>, ControlError> {
    let system = resolve_system(behavior, s.system.as_ref(), s.system_file.as_ref())?;
    if system.is_some() && s.hard_turns.is_some() {
        return Err(ControlError::field(
            format!("{behavior}.hard_turns"),
            "applies to the built-in thesis system only (remove it, or `system`/`system_file`)",
        ));
    }
    Ok(system)
}

/// The robot's two sonar rings, as a behaviour's needs name them.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ring {
    /// The obstacle ring (`obstacle_sonars`).
    Obstacle,
    /// The wall-following sensors (`wall_sonars`).
    Wall,
}

/// Checks that `ring` has the `needed` sonars `behavior` reads; the error names
/// `<behavior>.obstacle_sonars` or `<behavior>.wall_sonars`.
pub(crate) fn check_ring(
    behavior: &str,
    ring: Ring,
    sonars: usize,
    needed: usize,
) -> Result<(), ControlError> {
    if sonars == needed {
        return Ok(());
    }
    let (key, has) = match ring {
        Ring::Obstacle => (
            "obstacle_sonars",
            format!("the obstacle ring has {sonars} sonars"),
        ),
        Ring::Wall => ("wall_sonars", format!("the wall ring has {sonars} sensors")),
    };
    Err(ControlError::field(
        format!("{behavior}.{key}"),
        format!("{has} but {behavior} needs {needed}"),
    ))
}

/// Which thesis move-to-goal system to use when no system is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalVariant {
    /// Table 3-2 with the narrow "ahead".
    #[default]
    Narrow,
    /// Figure 3-15's clear "ahead".
    ClearAhead,
}

/// [`MoveToGoal`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MoveToGoalSpec {
    /// The behaviour's name; `move_to_goal` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The thesis variant used when neither `system` nor `system_file` is given.
    pub variant: GoalVariant,
    /// An inline fuzzy system (inputs distance, bearing; outputs speed, steer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<FuzzySystem<'static, f64>>,
    /// A fuzzy system file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system_file: Option<String>,
    /// Multiplies the speed output (finite, >= 0; default 1).
    pub speed_scale: f64,
}

impl Default for MoveToGoalSpec {
    fn default() -> Self {
        Self {
            name: None,
            variant: GoalVariant::Narrow,
            system: None,
            system_file: None,
            speed_scale: 1.0,
        }
    }
}

/// [`Track`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackSpec {
    /// The behaviour's name; `track` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The thesis variant used when no system is given (default `clear_ahead`).
    pub variant: GoalVariant,
    /// An inline fuzzy system (as move-to-goal's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<FuzzySystem<'static, f64>>,
    /// A fuzzy system file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system_file: Option<String>,
    /// Multiplies the speed output (>= 0; default 1).
    pub speed_scale: f64,
    /// How far ahead the target's position is predicted \[s\] (>= 0; default 1).
    pub lead_time_s: f64,
    /// Cap on the lead \[m\] (>= 0; default 2).
    pub max_lead_m: f64,
    /// Time constant of the velocity estimate \[s\] (>= 0; default 0.2).
    pub velocity_filter_s: f64,
}

impl Default for TrackSpec {
    fn default() -> Self {
        Self {
            name: None,
            variant: GoalVariant::ClearAhead,
            system: None,
            system_file: None,
            speed_scale: 1.0,
            lead_time_s: 1.0,
            max_lead_m: 2.0,
            velocity_filter_s: 0.2,
        }
    }
}

/// [`HeadOn`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeadOnSpec {
    /// The behaviour's name; `head_on` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Yaw rate per steer angle \[1/s\] (>= 0; default 1).
    pub gain_per_s: f64,
}

impl Default for HeadOnSpec {
    fn default() -> Self {
        Self {
            name: None,
            gain_per_s: 1.0,
        }
    }
}

/// [`Wander`]'s spec (defaults as [`WanderParams::default`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WanderSpec {
    /// The behaviour's name; `wander` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Seed of the random stream.
    pub seed: u64,
    /// New target every `period_s` \[s\] (> 0).
    pub period_s: f64,
    /// Filter time constant \[s\] (>= 0).
    pub time_constant_s: f64,
    /// Steer targets within `±max_steer_rad` \[rad\] (in `[0, pi]`).
    pub max_steer_rad: f64,
    /// Lowest target speed \[m/s\] (> 0).
    pub min_speed_mps: f64,
    /// Highest target speed \[m/s\] (>= `min_speed_mps`).
    pub max_speed_mps: f64,
}

impl Default for WanderSpec {
    fn default() -> Self {
        let p = WanderParams::default();
        Self {
            name: None,
            seed: p.seed,
            period_s: p.period_s,
            time_constant_s: p.time_constant_s,
            max_steer_rad: p.max_steer_rad,
            min_speed_mps: p.min_speed_mps,
            max_speed_mps: p.max_speed_mps,
        }
    }
}

/// [`BackUp`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BackUpSpec {
    /// The behaviour's name; `back_up` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Reverse speed \[m/s\] (> 0; default 0.3).
    pub speed_mps: f64,
}

impl Default for BackUpSpec {
    fn default() -> Self {
        Self {
            name: None,
            speed_mps: 0.3,
        }
    }
}

/// [`PotentialMoveToGoal`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PotentialMoveToGoalSpec {
    /// The behaviour's name; `potential_move_to_goal` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Magnitude per metre of distance \[1/s\] (> 0; default 0.5).
    pub gain_per_s: f64,
    /// Magnitude cap \[m/s\] (> 0; default 1).
    pub max_speed_mps: f64,
    /// No attraction within this distance \[m\] (>= 0; default 0).
    pub dead_zone_m: f64,
}

impl Default for PotentialMoveToGoalSpec {
    fn default() -> Self {
        Self {
            name: None,
            gain_per_s: 0.5,
            max_speed_mps: 1.0,
            dead_zone_m: 0.0,
        }
    }
}

/// [`PotentialAvoidObstacle`]'s spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PotentialAvoidObstacleSpec {
    /// The behaviour's name; `potential_avoid_obstacle` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// No repulsion beyond this distance \[m\] (> 0; default 2).
    pub influence_m: f64,
    /// Magnitude at distance 0 \[m/s\] (> 0; default 1).
    pub max_speed_mps: f64,
    /// Sonar echoes or the exact nearest obstacle (default `sonar`).
    pub source: ObstacleSource,
    /// Axes of the obstacle sonars, in ring order \[rad\]; the thesis ring's if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sonar_axes_rad: Option<Vec<f64>>,
}

impl Default for PotentialAvoidObstacleSpec {
    fn default() -> Self {
        Self {
            name: None,
            influence_m: 2.0,
            max_speed_mps: 1.0,
            source: ObstacleSource::Sonar,
            sonar_axes_rad: None,
        }
    }
}

/// [`FreeDirection`]'s spec: its parameters (as [`FreeDirectionParams`], same names and
/// defaults) and an optional speed system.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FreeDirectionSpec {
    /// The behaviour's name; `free_direction` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// An inline speed system (inputs free distance, turn, goal distance; output speed as a
    /// fraction of `max_speed_mps`); [`default_speed_system`] if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<FuzzySystem<'static, f64>>,
    /// A speed system file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system_file: Option<String>,
    /// [`FreeDirectionParams::robot_radius_m`].
    pub robot_radius_m: f64,
    /// [`FreeDirectionParams::hard_margin_m`].
    pub hard_margin_m: f64,
    /// [`FreeDirectionParams::soft_margin_m`].
    pub soft_margin_m: f64,
    /// [`FreeDirectionParams::stop_m`].
    pub stop_m: f64,
    /// [`FreeDirectionParams::clear_m`].
    pub clear_m: f64,
    /// [`FreeDirectionParams::soft_weight`].
    pub soft_weight: f64,
    /// [`FreeDirectionParams::goal_weight`].
    pub goal_weight: f64,
    /// [`FreeDirectionParams::steady_weight`].
    pub steady_weight: f64,
    /// [`FreeDirectionParams::max_speed_mps`].
    pub max_speed_mps: f64,
    /// [`FreeDirectionParams::brake_mps2`].
    pub brake_mps2: f64,
    /// [`FreeDirectionParams::memory_s`].
    pub memory_s: f64,
    /// [`FreeDirectionParams::progress_m`].
    pub progress_m: f64,
    /// [`FreeDirectionParams::patience_s`].
    pub patience_s: f64,
    /// [`FreeDirectionParams::follow_max_s`].
    pub follow_max_s: f64,
}

impl Default for FreeDirectionSpec {
    fn default() -> Self {
        let p = FreeDirectionParams::default();
        Self {
            name: None,
            system: None,
            system_file: None,
            robot_radius_m: p.robot_radius_m,
            hard_margin_m: p.hard_margin_m,
            soft_margin_m: p.soft_margin_m,
            stop_m: p.stop_m,
            clear_m: p.clear_m,
            soft_weight: p.soft_weight,
            goal_weight: p.goal_weight,
            steady_weight: p.steady_weight,
            max_speed_mps: p.max_speed_mps,
            brake_mps2: p.brake_mps2,
            memory_s: p.memory_s,
            progress_m: p.progress_m,
            patience_s: p.patience_s,
            follow_max_s: p.follow_max_s,
        }
    }
}

impl FreeDirectionSpec {
    /// The parameters.
    pub fn params(&self) -> FreeDirectionParams {
        FreeDirectionParams {
            robot_radius_m: self.robot_radius_m,
            hard_margin_m: self.hard_margin_m,
            soft_margin_m: self.soft_margin_m,
            stop_m: self.stop_m,
            clear_m: self.clear_m,
            soft_weight: self.soft_weight,
            goal_weight: self.goal_weight,
            steady_weight: self.steady_weight,
            max_speed_mps: self.max_speed_mps,
            brake_mps2: self.brake_mps2,
            memory_s: self.memory_s,
            progress_m: self.progress_m,
            patience_s: self.patience_s,
            follow_max_s: self.follow_max_s,
        }
    }
}

/// A behaviour as a scenario file names it: `type` is the behaviour (snake case), the other
/// keys its parameters (all optional).
///
/// ```toml
/// [[behaviors]]
/// type = "avoid_obstacle"            # table 3-1; or system_file = "my_avoid.toml"
/// [[behaviors]]
/// type = "move_to_goal"
/// variant = "clear_ahead"            # or "narrow" (default)
/// [[behaviors]]
/// type = "head_on"
/// gain_per_s = 1.5
/// [[behaviors]]
/// type = "wander"
/// seed = 7
/// period_s = 2.0
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum BehaviorSpec {
    /// [`AvoidObstacle`].
    AvoidObstacle(FuzzyBehaviorSpec),
    /// [`MoveToGoal`].
    MoveToGoal(MoveToGoalSpec),
    /// [`WallFollowing`].
    WallFollowing(FuzzyBehaviorSpec),
    /// [`HeadOn`].
    HeadOn(HeadOnSpec),
    /// [`Wander`].
    Wander(WanderSpec),
    /// [`Track`].
    Track(TrackSpec),
    /// [`BackUp`].
    BackUp(BackUpSpec),
    /// [`PotentialMoveToGoal`].
    PotentialMoveToGoal(PotentialMoveToGoalSpec),
    /// [`PotentialAvoidObstacle`].
    PotentialAvoidObstacle(PotentialAvoidObstacleSpec),
    /// [`FreeDirection`].
    FreeDirection(FreeDirectionSpec),
    /// [`BraitenbergVehicle`].
    BraitenbergVehicle(BraitenbergVehicleSpec),
}

impl BehaviorSpec {
    /// The `type` key.
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::AvoidObstacle(_) => "avoid_obstacle",
            Self::MoveToGoal(_) => "move_to_goal",
            Self::WallFollowing(_) => "wall_following",
            Self::HeadOn(_) => "head_on",
            Self::Wander(_) => "wander",
            Self::Track(_) => "track",
            Self::BackUp(_) => "back_up",
            Self::PotentialMoveToGoal(_) => "potential_move_to_goal",
            Self::PotentialAvoidObstacle(_) => "potential_avoid_obstacle",
            Self::FreeDirection(_) => "free_direction",
            Self::BraitenbergVehicle(_) => "braitenberg_vehicle",
        }
    }

    fn name_override(&self) -> Option<&str> {
        match self {
            Self::AvoidObstacle(s) | Self::WallFollowing(s) => s.name.as_deref(),
            Self::MoveToGoal(s) => s.name.as_deref(),
            Self::HeadOn(s) => s.name.as_deref(),
            Self::Wander(s) => s.name.as_deref(),
            Self::Track(s) => s.name.as_deref(),
            Self::BackUp(s) => s.name.as_deref(),
            Self::PotentialMoveToGoal(s) => s.name.as_deref(),
            Self::PotentialAvoidObstacle(s) => s.name.as_deref(),
            Self::FreeDirection(s) => s.name.as_deref(),
            Self::BraitenbergVehicle(s) => s.name.as_deref(),
        }
    }

    /// The behaviour's fuzzy system and system file (`None` for behaviours without a fuzzy
    /// system), for a caller that reads files: load the file, put the system in the first
    /// slot and clear the second (braitenberg-sim's `Scenario` does this before building).
    pub fn system_slots_mut(
        &mut self,
    ) -> Option<(&mut Option<FuzzySystem<'static, f64>>, &mut Option<String>)> {
        match self {
            Self::AvoidObstacle(s) | Self::WallFollowing(s) => {
                Some((&mut s.system, &mut s.system_file))
            }
            Self::MoveToGoal(s) => Some((&mut s.system, &mut s.system_file)),
            Self::Track(s) => Some((&mut s.system, &mut s.system_file)),
            Self::FreeDirection(s) => Some((&mut s.system, &mut s.system_file)),
            _ => None,
        }
    }

    /// The name the built behaviour will have: `name` if given, else the `type`.
    pub fn name(&self) -> &str {
        self.name_override().unwrap_or(self.type_name())
    }

    /// How many obstacle and wall sonars the behaviour needs (`None`: any number).
    pub fn required_sonars(&self) -> (Option<usize>, Option<usize>) {
        match self {
            Self::AvoidObstacle(_) => (Some(AvoidObstacle::SONARS), None),
            Self::WallFollowing(_) => (None, Some(WallFollowing::SONARS)),
            Self::PotentialAvoidObstacle(s) if s.source == ObstacleSource::Sonar => {
                (Some(s.sonar_axes_rad.as_ref().map_or(6, Vec::len)), None)
            }
            _ => (None, None),
        }
    }

    /// Checks the robot's rings against [`required_sonars`](Self::required_sonars).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `<name>.obstacle_sonars` or `<name>.wall_sonars`.
    pub fn check_sonars(
        &self,
        obstacle_sonars: usize,
        wall_sonars: usize,
    ) -> Result<(), ControlError> {
        let (o, w) = self.required_sonars();
        let name = self.name();
        if let Some(n) = o {
            check_ring(name, Ring::Obstacle, obstacle_sonars, n)?;
        }
        if let Some(n) = w {
            check_ring(name, Ring::Wall, wall_sonars, n)?;
        }
        Ok(())
    }

    /// Checks every value and builds the behaviour.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming the field (`wander.period_s`, `avoid_obstacle.system`),
    /// or the I/O and parse errors of a `system_file`.
    pub fn build(&self) -> Result<Box<dyn Behavior>, ControlError> {
        let name = self.name().to_owned();
        if name.is_empty() {
            return Err(ControlError::field(
                format!("{}.name", self.type_name()),
                "must not be empty",
            ));
        }
        let t = self.type_name();
        let f = |field: &str| format!("{t}.{field}");
        Ok(match self {
            Self::AvoidObstacle(s) => {
                let b = match resolve_fuzzy(t, s)? {
                    Some(sys) => AvoidObstacle::new(sys)?,
                    None => match s.hard_turns.unwrap_or(HardTurns::Cut) {
                        HardTurns::Cut => AvoidObstacle::thesis(),
                        HardTurns::Whole => {
                            AvoidObstacle::new(wall_following::with_whole_hard_turns(
                                AvoidObstacle::thesis().system().clone(),
                            ))?
                        }
                    },
                };
                Box::new(b.with_name(name))
            }
            Self::WallFollowing(s) => {
                let b = match resolve_fuzzy(t, s)? {
                    Some(sys) => WallFollowing::new(sys)?,
                    None => match s.hard_turns.unwrap_or(HardTurns::Whole) {
                        HardTurns::Cut => WallFollowing::thesis(),
                        HardTurns::Whole => WallFollowing::thesis_whole_hard_turns(),
                    },
                };
                Box::new(b.with_name(name))
            }
            Self::MoveToGoal(s) => {
                let scale = non_negative(f("speed_scale"), s.speed_scale)?;
                let b = match resolve_system(t, s.system.as_ref(), s.system_file.as_ref())? {
                    Some(sys) => MoveToGoal::new(sys)?,
                    None => match s.variant {
                        GoalVariant::Narrow => MoveToGoal::thesis_narrow(),
                        GoalVariant::ClearAhead => MoveToGoal::thesis_clear_ahead(),
                    },
                };
                Box::new(b.with_name(name).with_speed_scale(scale))
            }
            Self::Track(s) => {
                let scale = non_negative(f("speed_scale"), s.speed_scale)?;
                let lead = non_negative(f("lead_time_s"), s.lead_time_s)?;
                let cap = non_negative(f("max_lead_m"), s.max_lead_m)?;
                let filt = non_negative(f("velocity_filter_s"), s.velocity_filter_s)?;
                let system = match resolve_system(t, s.system.as_ref(), s.system_file.as_ref())? {
                    Some(sys) => sys,
                    None => match s.variant {
                        GoalVariant::Narrow => MoveToGoal::thesis_narrow(),
                        GoalVariant::ClearAhead => MoveToGoal::thesis_clear_ahead(),
                    }
                    .system()
                    .clone(),
                };
                Box::new(
                    Track::new(system, lead, cap, filt)?
                        .with_name(name)
                        .with_speed_scale(scale),
                )
            }
            Self::HeadOn(s) => {
                let k = non_negative(f("gain_per_s"), s.gain_per_s)?;
                Box::new(HeadOn::new(k).with_name(name))
            }
            Self::Wander(s) => {
                let params = WanderParams {
                    seed: s.seed,
                    period_s: positive(f("period_s"), s.period_s)?,
                    time_constant_s: non_negative(f("time_constant_s"), s.time_constant_s)?,
                    max_steer_rad: in_range(
                        f("max_steer_rad"),
                        s.max_steer_rad,
                        0.0,
                        core::f64::consts::PI,
                    )?,
                    min_speed_mps: positive(f("min_speed_mps"), s.min_speed_mps)?,
                    max_speed_mps: finite(f("max_speed_mps"), s.max_speed_mps)?,
                };
                if params.max_speed_mps < params.min_speed_mps {
                    return Err(ControlError::field(
                        f("max_speed_mps"),
                        format!(
                            "must be >= min_speed_mps ({}) (got {})",
                            params.min_speed_mps, params.max_speed_mps
                        ),
                    ));
                }
                Box::new(Wander::new(params).with_name(name))
            }
            Self::BackUp(s) => {
                let v = positive(f("speed_mps"), s.speed_mps)?;
                Box::new(BackUp::new(v).with_name(name))
            }
            Self::PotentialMoveToGoal(s) => {
                let k = positive(f("gain_per_s"), s.gain_per_s)?;
                let cap = positive(f("max_speed_mps"), s.max_speed_mps)?;
                let dz = non_negative(f("dead_zone_m"), s.dead_zone_m)?;
                Box::new(PotentialMoveToGoal::new(k, cap, dz).with_name(name))
            }
            Self::PotentialAvoidObstacle(s) => {
                let infl = positive(f("influence_m"), s.influence_m)?;
                let cap = positive(f("max_speed_mps"), s.max_speed_mps)?;
                let mut b = PotentialAvoidObstacle::new(infl, cap, s.source).with_name(name);
                if let Some(axes) = &s.sonar_axes_rad {
                    for (i, &a) in axes.iter().enumerate() {
                        in_range(
                            f(&format!("sonar_axes_rad[{i}]")),
                            a,
                            -core::f64::consts::PI,
                            core::f64::consts::PI,
                        )?;
                    }
                    b = b.with_sonar_axes(axes.clone());
                }
                Box::new(b)
            }
            Self::FreeDirection(s) => {
                let b = match resolve_system(t, s.system.as_ref(), s.system_file.as_ref())? {
                    Some(sys) => FreeDirection::with_speed_system(s.params(), sys)?,
                    None => FreeDirection::new(s.params())?,
                };
                Box::new(b.with_name(name))
            }
            Self::BraitenbergVehicle(s) => {
                Box::new(BraitenbergVehicle::new(s.params())?.with_name(name))
            }
        })
    }
}
