//! Scenario files: world, robot, sensors, behaviours, coordination, gains or motivation, goals
//! and run settings in one TOML, JSON or YAML document.
//!
//! ```toml
//! name = "avoid and reach"
//! dt_s = 0.01
//! duration_s = 60.0
//! seed = 1
//! stop_on_collision = true
//! after_goal = "stop"               # "next" (default), "same", "stop"
//! steering = "body_twist"           # default by drive: "body_twist" (four_wheel_steer),
//!                                   # { turn_toward = { turn_rate_per_s = 2.0 } } (differential),
//!                                   # "front_wheels_toward" (car_like); see control::Steering
//!
//! [world]
//! arena = { width_m = 20.0, height_m = 20.0 }   # four walls, lower-left corner at the origin
//! obstacles = [{ kind = "point", at_m = [10.0, 10.2] }]
//! goals = [{ at_m = [16.0, 10.0], reach_radius_m = 0.5 }]
//!
//! [robot]
//! start = { x_m = 3.0, y_m = 10.0, heading_deg = 0.0 }
//! drive = { kind = "four_wheel_steer" }        # or "differential", "car_like"; the thesis
//!                                               # robot takes `chassis = { wheels = [...] }`
//!                                               # and `max_steer_rate_radps = 2.0`
//! footprint = { kind = "circle", radius_m = 0.35 }
//!
//! [sensors]
//! obstacle = "thesis_front"        # or "wide_front", or a fan, or a full SonarRingSpec
//! wall = "thesis_wall_following"
//!
//! [[behaviors]]
//! type = "avoid_obstacle"
//! [[behaviors]]
//! type = "move_to_goal"
//! variant = "clear_ahead"
//!
//! [coordinator]
//! type = "adder"
//!
//! [gains]
//! avoid_obstacle = 2.0             # behaviours not listed have gain 1
//! ```
//!
//! Instead of `[gains]`, a `[motivation]` table (the emotions) may set the gains. Every
//! number is checked before anything is built; errors name the field (`robot.start.x_m`,
//! `gains.wall_folowing`, `sensors.obstacle.sonars[2].max_range_m`).

// A std crate: `alloc` is not declared separately, so `BTreeMap` comes from std.
#![allow(clippy::std_instead_of_alloc)]

use std::collections::BTreeMap;
use std::path::Path;

use braitenberg_robot::{
    CarLike, CarLikeConfig, ChassisConfig, ChassisGeometry, DifferentialDrive,
    DifferentialDriveConfig, Drive, FourWheelSteer, MotionLimits, Posture,
};
use serde::{Deserialize, Serialize};

use crate::behaviors::BehaviorSpec;
use crate::collision::{Footprint, FootprintSpec, THESIS_ROBOT_RADIUS_M};
use crate::control::{ControlStack, Steering};
use crate::coordination::CoordinatorSpec;
use crate::emotions::MotivationSpec;
use crate::error::SimError;
use crate::format::TextFormat;
use crate::motivation::FixedGains;
use crate::simulation::{AfterGoal, SimConfig, SimSetup, Simulation};
use crate::sonar::{Sonar, SonarRing, SonarRingSpec, THESIS_MAX_RANGE_M};
use crate::world::{Goal, Obstacle, Target, Wall, World, WorldSpec};
use braitenberg_control::{CommandFilter, validate};

/// The four walls of an axis-aligned arena.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Extent along world x \[m\].
    pub width_m: f64,
    /// Extent along world y \[m\].
    pub height_m: f64,
    /// Lower-left corner \[m\] (default the origin).
    #[serde(default)]
    pub origin_m: [f64; 2],
}

/// The world of a scenario: an optional arena shorthand plus any [`WorldSpec`] content.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSection {
    /// Four walls around a rectangle (added before `walls`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arena: Option<Arena>,
    /// More walls.
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// Obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Goals, in the order they are visited.
    #[serde(default)]
    pub goals: Vec<Goal>,
    /// Moving targets.
    #[serde(default)]
    pub targets: Vec<Target>,
}

impl WorldSection {
    /// The plain world description.
    pub fn to_spec(&self) -> WorldSpec {
        let mut walls = Vec::with_capacity(self.walls.len() + 1);
        if let Some(a) = self.arena {
            walls.push(Wall::Rectangle {
                origin_m: a.origin_m,
                width_m: a.width_m,
                height_m: a.height_m,
            });
        }
        walls.extend(self.walls.iter().cloned());
        WorldSpec {
            walls,
            obstacles: self.obstacles.clone(),
            goals: self.goals.clone(),
            targets: self.targets.clone(),
        }
    }
}

/// A start posture; the heading in radians or degrees (not both; default 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPosture {
    /// World x \[m\].
    pub x_m: f64,
    /// World y \[m\].
    pub y_m: f64,
    /// Heading \[rad\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_rad: Option<f64>,
    /// Heading \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
}

impl StartPosture {
    /// The posture.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`robot.start.*`) when both headings are given or a value is
    /// not finite.
    pub fn posture(&self) -> Result<Posture, SimError> {
        let heading_rad = match (self.heading_rad, self.heading_deg) {
            (Some(_), Some(_)) => {
                return Err(SimError::field(
                    "robot.start.heading_deg",
                    "give heading_rad or heading_deg, not both",
                ));
            }
            (Some(r), None) => r,
            (None, Some(d)) => d.to_radians(),
            (None, None) => 0.0,
        };
        for (f, v) in [
            ("robot.start.x_m", self.x_m),
            ("robot.start.y_m", self.y_m),
            ("robot.start.heading", heading_rad),
        ] {
            validate::finite(f, v)?;
        }
        Ok(Posture::new(self.x_m, self.y_m, heading_rad))
    }
}

/// The drive type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DriveSpec {
    /// The thesis's 4-wheel-steered robot: table 5-1's chassis unless `chassis` gives another
    /// (section 5.1.2: "any 4x4x4 mobile robot can be simulated" by changing the parameters),
    /// with its wheel mounts, radii, masses and limits (steer range and rate, spin rate,
    /// torque).
    FourWheelSteer {
        /// The chassis; absent: [`ChassisConfig::thesis`].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        chassis: Option<Box<ChassisConfig>>,
        /// Largest steer rate of every wheel \[rad/s\] (finite, > 0), replacing the chassis's
        /// own: steering motors that cannot turn a wheel instantly. Absent: the chassis's
        /// (unlimited in table 5-1, as in the thesis).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max_steer_rate_radps: Option<f64>,
        /// The actuators: `"physical"` (default: steering motors, drive-motor torque and a
        /// ramp; see [`Actuators`]), `"ideal"` (the thesis's robot, which follows every
        /// command at once), or a ramp of its own `{ max_accel_mps2, max_yaw_accel_radps2 }`.
        #[serde(default, skip_serializing_if = "Actuators::is_default")]
        actuators: Actuators,
    },
    /// A differential drive (default configuration if none given); needs twists without
    /// sideways speed (steering [`Steering::TurnToward`] by default).
    Differential {
        /// Geometry and masses.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        config: Option<DifferentialDriveConfig>,
        /// The ramp (see [`Actuators`]; `"physical"` by default).
        #[serde(default, skip_serializing_if = "Actuators::is_default")]
        actuators: Actuators,
    },
    /// A car-like drive (default configuration if none given); cannot move sideways or turn
    /// in place (steering [`Steering::FrontWheelsToward`] by default).
    CarLike {
        /// Geometry and masses.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        config: Option<CarLikeConfig>,
        /// The speed ramp (see [`Actuators`]; `"physical"` by default).
        #[serde(default, skip_serializing_if = "Actuators::is_default")]
        actuators: Actuators,
    },
}

/// A drive's actuators in a scenario.
///
/// Table 5-1 gives the thesis robot no actuator limits: as printed, it goes from rest to
/// 0.86 m/s in one 10 ms tick (a 159 N m spike) and reverses its wheels tick after tick. A
/// built robot cannot, so the default is `"physical"`:
///
/// - the 4WS robot: table 5-1's chassis with steering motors of
///   [`THESIS_PHYSICAL_STEER_RATE_RADPS`](braitenberg_robot::THESIS_PHYSICAL_STEER_RATE_RADPS)
///   and 10 N m drive motors ([`ChassisConfig::thesis_physical`]; a `chassis` given in the
///   scenario keeps its own limits), and the body ramp [`MotionLimits::thesis_physical`]
///   (1 m/s², 3 rad/s²);
/// - the differential and car-like drives: the same ramp.
///
/// `"ideal"` is the thesis's idealised robot (no ramp; table 5-1's chassis without limits).
/// A table `{ max_accel_mps2 = .., max_yaw_accel_radps2 = .. }` sets a ramp of its own (on
/// table 5-1's chassis with the physical motors, unless `chassis` is given).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Actuators {
    /// `"physical"` or `"ideal"`.
    Preset(ActuatorPreset),
    /// A ramp of its own.
    Ramp(MotionLimits),
}

/// The named actuator sets of [`Actuators`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorPreset {
    /// Actuators a built robot has (the default).
    #[default]
    Physical,
    /// The thesis's idealised robot: every command followed at once.
    Ideal,
}

impl Default for Actuators {
    fn default() -> Self {
        Self::Preset(ActuatorPreset::Physical)
    }
}

impl Actuators {
    /// The thesis's idealised robot.
    pub const IDEAL: Self = Self::Preset(ActuatorPreset::Ideal);

    /// Whether this is the default (`"physical"`).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Whether this is `"ideal"`.
    pub fn is_ideal(&self) -> bool {
        *self == Self::IDEAL
    }

    /// The body ramp.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`robot.drive.actuators.<field>`) for a bad value.
    pub fn limits(&self) -> Result<MotionLimits, SimError> {
        let l = match self {
            Self::Preset(ActuatorPreset::Physical) => MotionLimits::thesis_physical(),
            Self::Preset(ActuatorPreset::Ideal) => MotionLimits::NONE,
            Self::Ramp(l) => *l,
        };
        l.validate().map_err(|e| match e {
            braitenberg_robot::RobotError::InvalidParameter {
                field,
                value,
                requirement,
            } => SimError::field(
                format!(
                    "robot.drive.actuators.{}",
                    field.trim_start_matches("limits.")
                ),
                format!("must be {requirement} (got {value})"),
            ),
            other => SimError::field("robot.drive.actuators", other.to_string()),
        })?;
        Ok(l)
    }
}

impl Default for DriveSpec {
    /// The thesis robot.
    fn default() -> Self {
        DriveSpec::FourWheelSteer {
            chassis: None,
            max_steer_rate_radps: None,
            actuators: Actuators::default(),
        }
    }
}

impl DriveSpec {
    /// Builds the drive at `posture`.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`robot.drive`) for an invalid configuration.
    pub fn build(&self, posture: Posture) -> Result<Box<dyn Drive + Send>, SimError> {
        let err = |e: braitenberg_robot::RobotError| SimError::field("robot.drive", e.to_string());
        Ok(match self {
            DriveSpec::FourWheelSteer {
                chassis,
                max_steer_rate_radps,
                actuators,
            } => {
                let limits = actuators.limits()?;
                let mut c = chassis.as_deref().copied().unwrap_or_else(|| {
                    if actuators.is_ideal() {
                        ChassisConfig::thesis()
                    } else {
                        ChassisConfig::thesis_physical()
                    }
                });
                if let Some(rate) = validate::positive_or_none(
                    "robot.drive.max_steer_rate_radps",
                    *max_steer_rate_radps,
                )
                .map_err(|e| e.with_hint("omit it for unlimited steering"))?
                {
                    for w in &mut c.wheels {
                        w.steer.max_rate_radps = Some(rate);
                    }
                }
                let geometry = ChassisGeometry::new(c)
                    .map_err(|e| SimError::field("robot.drive.chassis", e.to_string()))?;
                let mut d = FourWheelSteer::new(geometry, posture);
                d.set_posture(posture).map_err(err)?;
                d.limits = limits;
                Box::new(d)
            }
            DriveSpec::Differential { config, actuators } => {
                let mut d =
                    DifferentialDrive::new(config.unwrap_or_default(), posture).map_err(err)?;
                d.limits = actuators.limits()?;
                Box::new(d)
            }
            DriveSpec::CarLike { config, actuators } => {
                let mut d = CarLike::new(config.unwrap_or_default(), posture).map_err(err)?;
                d.limits = actuators.limits()?;
                Box::new(d)
            }
        })
    }

    /// The drive's name in a scenario (`kind`).
    pub fn kind(&self) -> &'static str {
        match self {
            DriveSpec::FourWheelSteer { .. } => "four_wheel_steer",
            DriveSpec::Differential { .. } => "differential",
            DriveSpec::CarLike { .. } => "car_like",
        }
    }

    /// The steering strategy a scenario uses with this drive when it gives none:
    /// [`Steering::BodyTwist`] for the thesis robot (as the thesis),
    /// [`Steering::TURN_TOWARD`] for a differential drive,
    /// [`Steering::FrontWheelsToward`] for a car-like drive.
    pub fn default_steering(&self) -> Steering {
        match self {
            DriveSpec::FourWheelSteer { .. } => Steering::BodyTwist,
            DriveSpec::Differential { .. } => Steering::TURN_TOWARD,
            DriveSpec::CarLike { .. } => Steering::FrontWheelsToward,
        }
    }

    /// The strategy to use: `requested`, or [`DriveSpec::default_steering`] if `None`.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`steering`) when the drive cannot follow the strategy's
    /// commands (sideways twists on a differential or car-like drive; wheel-pair commands on
    /// a differential drive; `turn_toward`, which turns in place, on a car-like drive), and
    /// those of [`Steering::validate`].
    pub fn steering(&self, requested: Option<Steering>) -> Result<Steering, SimError> {
        let Some(s) = requested else {
            return Ok(self.default_steering());
        };
        s.validate()?;
        let refused = match (self, s) {
            (DriveSpec::FourWheelSteer { .. }, _) => None,
            (_, s) if s.needs_sideways_motion() => {
                Some("its commands move sideways, which this drive cannot")
            }
            (DriveSpec::Differential { .. }, Steering::FrontWheelsToward) => {
                Some("it steers front wheels, which this drive has not")
            }
            (DriveSpec::CarLike { .. }, Steering::TurnToward { .. }) => {
                Some("it turns in place, which this drive cannot")
            }
            _ => None,
        };
        match refused {
            None => Ok(s),
            Some(why) => {
                let use_instead = match self.default_steering() {
                    Steering::TurnToward { turn_rate_per_s } => format!(
                        "steering = {{ turn_toward = {{ turn_rate_per_s = {turn_rate_per_s:?} }} }}"
                    ),
                    other => format!("steering = {:?}", other.name()),
                };
                Err(SimError::field(
                    "steering",
                    format!(
                        "{:?} cannot drive robot.drive.kind = {:?}: {why}; use {use_instead} \
                         (the default for this drive when `steering` is left out)",
                        s.name(),
                        self.kind()
                    ),
                ))
            }
        }
    }
}

fn default_footprint() -> FootprintSpec {
    FootprintSpec::Circle {
        radius_m: THESIS_ROBOT_RADIUS_M,
    }
}

/// The robot: start posture, drive and footprint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// Start posture (default the origin).
    #[serde(default)]
    pub start: StartPosture,
    /// Drive type (default the thesis robot).
    #[serde(default)]
    pub drive: DriveSpec,
    /// Footprint (default a disc of [`THESIS_ROBOT_RADIUS_M`]).
    #[serde(default = "default_footprint")]
    pub footprint: FootprintSpec,
}

impl Default for RobotSection {
    fn default() -> Self {
        Self {
            start: StartPosture::default(),
            drive: DriveSpec::default(),
            footprint: default_footprint(),
        }
    }
}

/// A named sonar ring preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RingPreset {
    /// The thesis's six 16-degree front sonars, -46..+46 degrees ([`SonarRingSpec::thesis_front`]).
    ThesisFront,
    /// Six 30-degree sonars at +-15, +-45, +-75 degrees, covering -90..+90 degrees (same names
    /// and order as the thesis ring, so the thesis avoid-obstacle system reads it).
    WideFront,
    /// The thesis's front/left/right wall sensors ([`SonarRingSpec::thesis_wall_following`]).
    ThesisWallFollowing,
    /// A Pioneer-style ring of 16 sonars around the body ([`SonarRingSpec::ring16`]).
    Ring16,
    /// A 2D lidar, 270 degrees in 0.5 degree steps, 30 m, 20 Hz ([`SonarRingSpec::lidar`]).
    Lidar,
    /// No sensors.
    None,
}

/// An evenly spread fan of identical sonars.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fan {
    /// Number of sonars (>= 1). Six get the thesis names (`left` .. `right`), others `s0`...
    pub count: u32,
    /// Angle between the axes of the outermost sonars \[deg\] (>= 0).
    pub spread_deg: f64,
    /// Beam width of each \[deg\].
    pub beam_width_deg: f64,
    /// Range \[m\] (default 10).
    #[serde(default = "default_range")]
    pub max_range_m: f64,
    /// Rays per beam (default 8).
    #[serde(default = "default_rays")]
    pub rays_per_beam: u32,
}

fn default_range() -> f64 {
    THESIS_MAX_RANGE_M
}
fn default_rays() -> u32 {
    8
}

/// A sonar ring: a preset name, a fan, or a full [`SonarRingSpec`].
///
/// Read by shape (a string is a preset, a table with only `fan` a fan, any other table a
/// ring), so that an error inside a ring names its field rather than "no variant matched".
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RingChoice {
    /// A preset (`"thesis_front"`, `"wide_front"`, `"thesis_wall_following"`, `"none"`).
    Preset(RingPreset),
    /// `{ fan = { count = 6, spread_deg = 150, beam_width_deg = 30 } }`.
    Fan {
        /// The fan.
        fan: Fan,
    },
    /// Every sonar spelled out.
    Custom(SonarRingSpec),
}

impl<'de> Deserialize<'de> for RingChoice {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = serde_json::Value::deserialize(deserializer)?;
        let is_fan = v
            .as_object()
            .is_some_and(|m| m.len() == 1 && m.contains_key("fan"));
        let out = if v.is_string() {
            RingPreset::deserialize(v).map(RingChoice::Preset)
        } else if is_fan {
            #[derive(Deserialize)]
            #[serde(deny_unknown_fields)]
            struct FanOnly {
                fan: Fan,
            }
            FanOnly::deserialize(v).map(|f| RingChoice::Fan { fan: f.fan })
        } else {
            SonarRingSpec::deserialize(v).map(RingChoice::Custom)
        };
        out.map_err(D::Error::custom)
    }
}

const THESIS_NAMES: [&str; 6] = [
    "left",
    "mid_left",
    "front_left",
    "front_right",
    "mid_right",
    "right",
];

impl RingChoice {
    /// The ring description.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (under `field`) for a bad fan.
    pub fn to_spec(&self, field: &str) -> Result<SonarRingSpec, SimError> {
        Ok(match self {
            RingChoice::Preset(RingPreset::ThesisFront) => SonarRingSpec::thesis_front(),
            RingChoice::Preset(RingPreset::ThesisWallFollowing) => {
                SonarRingSpec::thesis_wall_following()
            }
            RingChoice::Preset(RingPreset::None) => SonarRingSpec::default(),
            RingChoice::Preset(RingPreset::Ring16) => SonarRingSpec::ring16(),
            RingChoice::Preset(RingPreset::Lidar) => SonarRingSpec::lidar(),
            RingChoice::Preset(RingPreset::WideFront) => fan_spec(&Fan {
                count: 6,
                spread_deg: 150.0,
                beam_width_deg: 30.0,
                max_range_m: THESIS_MAX_RANGE_M,
                rays_per_beam: 8,
            }),
            RingChoice::Fan { fan } => {
                if fan.count == 0 {
                    return Err(SimError::field(
                        format!("{field}.fan.count"),
                        "must be >= 1",
                    ));
                }
                validate::non_negative(format_args!("{field}.fan.spread_deg"), fan.spread_deg)?;
                validate::finite(
                    format_args!("{field}.fan.beam_width_deg"),
                    fan.beam_width_deg,
                )?;
                fan_spec(fan)
            }
            RingChoice::Custom(s) => s.clone(),
        })
    }
}

fn fan_spec(fan: &Fan) -> SonarRingSpec {
    let n = fan.count as usize;
    let sonars = (0..n)
        .map(|i| {
            // Left (counter-clockwise) first, as the thesis ring.
            let yaw_deg = if n == 1 {
                0.0
            } else {
                fan.spread_deg / 2.0 - fan.spread_deg * i as f64 / (n - 1) as f64
            };
            let name = if n == 6 {
                THESIS_NAMES[i].to_string()
            } else {
                format!("s{i}")
            };
            Sonar::new(
                name,
                yaw_deg.to_radians(),
                fan.beam_width_deg.to_radians(),
                fan.max_range_m,
                fan.rays_per_beam,
            )
        })
        .collect();
    SonarRingSpec {
        sonars,
        noise_seed: 0,
        update_hz: None,
    }
}

fn default_obstacle_ring() -> RingChoice {
    RingChoice::Preset(RingPreset::ThesisFront)
}
fn default_wall_ring() -> RingChoice {
    RingChoice::Preset(RingPreset::ThesisWallFollowing)
}

/// The sensors: the obstacle ring and the wall sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsSection {
    /// Obstacle sonar ring (default `"thesis_front"`).
    #[serde(default = "default_obstacle_ring")]
    pub obstacle: RingChoice,
    /// Wall sensors (default `"thesis_wall_following"`).
    #[serde(default = "default_wall_ring")]
    pub wall: RingChoice,
    /// Scan rate of the obstacle ring \[Hz\], in place of its own `update_hz` (a preset's
    /// included).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_update_hz: Option<f64>,
    /// Scan rate of the wall sensors \[Hz\], in place of their own `update_hz`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_update_hz: Option<f64>,
}

impl Default for SensorsSection {
    fn default() -> Self {
        Self {
            obstacle: default_obstacle_ring(),
            wall: default_wall_ring(),
            obstacle_update_hz: None,
            wall_update_hz: None,
        }
    }
}

// The run settings' defaults are [`SimConfig`]'s: written once, in `SimConfig::default`.
fn default_dt() -> f64 {
    SimConfig::default().dt_s
}
fn default_duration() -> f64 {
    SimConfig::default().duration_s
}
fn default_target_reach() -> f64 {
    SimConfig::default().target_reach_radius_m
}

/// A complete scenario (see the module docs for the file format).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A short name.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Fixed step \[s\] (> 0; default 0.01).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Time limit \[s\] (> 0; default 60).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Seed: sonar noise streams, and added (mixed) to every wander behaviour's own seed.
    #[serde(default)]
    pub seed: u64,
    /// End the run at the first collision (the thesis's kinematics block).
    #[serde(default)]
    pub stop_on_collision: bool,
    /// What happens when a goal is reached.
    #[serde(default)]
    pub after_goal: AfterGoal,
    /// Track this moving target (index into `world.targets`) instead of the goals. Required
    /// by a `track` behaviour (a scenario with one and no `track_target` is refused, naming
    /// this key).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_target: Option<usize>,
    /// Reach radius of a tracked target \[m\] (> 0; default 0.5).
    #[serde(default = "default_target_reach")]
    pub target_reach_radius_m: f64,
    /// Most ticks the run may have (`duration_s / dt_s`); absent:
    /// [`DEFAULT_MAX_TICKS`](crate::simulation::DEFAULT_MAX_TICKS) (10^7). Raise it for runs
    /// longer than 27.8 hours at 10 ms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_ticks: Option<u64>,
    /// How the coordinated command becomes a drive command; `None` (not given): the drive's
    /// [`DriveSpec::default_steering`] (`body_twist` for the thesis robot, `turn_toward` for a
    /// differential drive, `front_wheels_toward` for a car-like one). A strategy with
    /// sideways twists (`body_twist`, `thesis_steer_pair`) on a drive that cannot move
    /// sideways is refused at build time, naming `steering`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steering: Option<Steering>,
    /// The steering stage's command filter (default: two lags of
    /// [`DEFAULT_COMMAND_FILTER_S`](braitenberg_control::command_filter::DEFAULT_COMMAND_FILTER_S);
    /// `{ time_constant_s = 0 }` passes the coordinated command on as it is, as the thesis's
    /// Simulink model did).
    #[serde(default, skip_serializing_if = "is_default_filter")]
    pub command_filter: CommandFilter,
    /// The world.
    pub world: WorldSection,
    /// The robot.
    #[serde(default)]
    pub robot: RobotSection,
    /// The sensors.
    #[serde(default)]
    pub sensors: SensorsSection,
    /// The behaviours, in registration order (names must be unique).
    pub behaviors: Vec<BehaviorSpec>,
    /// The coordinator.
    #[serde(default)]
    pub coordinator: CoordinatorSpec,
    /// Fixed gains by behaviour name (behaviours not listed: 1). Not with `motivation`.
    #[serde(default)]
    pub gains: BTreeMap<String, f64>,
    /// Emotions that set the gains. Not with `gains`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motivation: Option<MotivationSpec>,
}

fn is_default_filter(f: &CommandFilter) -> bool {
    *f == CommandFilter::default()
}

fn prefixed(prefix: &str, e: impl Into<SimError>) -> SimError {
    match e.into() {
        SimError::InvalidField { field, reason } => SimError::InvalidField {
            field: format!("{prefix}.{field}"),
            reason,
        },
        other => other,
    }
}

/// The key of an inline fuzzy system (`behaviors[i].<type>.system`,
/// `motivation.fuzzy_emotions.system`): its numbers are the fuzzy crate's to check, which takes
/// `-inf`/`inf` for open shoulders and refuses every other non-finite parameter.
const FUZZY_SYSTEM_KEY: &str = "system";

/// Walks a parsed document for non-finite numbers (outside inline fuzzy systems); returns the
/// path of the first.
fn find_non_finite_toml(v: &toml::Value, path: &str) -> Option<(String, f64)> {
    match v {
        toml::Value::Float(x) if !x.is_finite() => Some((path.to_string(), *x)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| find_non_finite_toml(x, &format!("{path}[{i}]"))),
        toml::Value::Table(t) => t.iter().find_map(|(k, x)| {
            if k == FUZZY_SYSTEM_KEY {
                return None;
            }
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            find_non_finite_toml(x, &p)
        }),
        _ => None,
    }
}

fn find_non_finite_yaml(v: &serde_yaml_ng::Value, path: &str) -> Option<(String, f64)> {
    use serde_yaml_ng::Value;
    match v {
        Value::Number(n) => n
            .as_f64()
            .filter(|x| !x.is_finite())
            .map(|x| (path.to_string(), x)),
        Value::Sequence(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| find_non_finite_yaml(x, &format!("{path}[{i}]"))),
        Value::Mapping(m) => m.iter().find_map(|(k, x)| {
            if k.as_str() == Some(FUZZY_SYSTEM_KEY) {
                return None;
            }
            let key = k.as_str().map_or_else(|| format!("{k:?}"), str::to_string);
            let p = if path.is_empty() {
                key
            } else {
                format!("{path}.{key}")
            };
            find_non_finite_yaml(x, &p)
        }),
        Value::Tagged(t) => find_non_finite_yaml(&t.value, path),
        _ => None,
    }
}

/// A scenario, or a value inside one, as any serde source gives it (a Python dict through
/// `pythonize`, say) before it is read as a scenario. Unlike a [`serde_json::Value`] it keeps
/// NaN and infinite numbers, so that [`Scenario::from_document`] and
/// [`crate::batch::with_document`] refuse them naming their path rather than read them as
/// `null` (a type error, or an unset optional field).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(transparent)]
pub struct Document(serde_yaml_ng::Value);

impl From<f64> for Document {
    fn from(x: f64) -> Self {
        Self(serde_yaml_ng::Value::from(x))
    }
}

impl Document {
    /// The document as a JSON value, once no number in it is NaN or infinite. `path` is where
    /// the document sits in a scenario (empty for a whole one): the start of the field paths
    /// in errors.
    pub(crate) fn to_json(&self, path: &str) -> Result<serde_json::Value, SimError> {
        if let Some((field, x)) = find_non_finite_yaml(&self.0, path) {
            return Err(SimError::field(field, format!("must be finite (got {x})")));
        }
        serde_json::to_value(&self.0).map_err(|e| {
            if path.is_empty() {
                SimError::Parse {
                    format: TextFormat::Json,
                    message: format!("the scenario document: {e}"),
                }
            } else {
                SimError::field(path, format!("not a scenario value ({e})"))
            }
        })
    }
}

impl Scenario {
    /// Parses a scenario (no building; call [`Scenario::validate`] or [`Scenario::build`]).
    /// A NaN or infinite number anywhere in the text is refused, naming its path.
    ///
    /// # Errors
    /// [`SimError::Parse`] for malformed text or unknown keys, [`SimError::InvalidField`]
    /// for a non-finite number.
    #[allow(clippy::should_implement_trait)] // takes a format, unlike FromStr
    pub fn from_str(text: &str, format: TextFormat) -> Result<Self, SimError> {
        let bad = match format {
            TextFormat::Toml => {
                let v: toml::Value = format.parse(text)?;
                find_non_finite_toml(&v, "")
            }
            TextFormat::Yaml => {
                let v: serde_yaml_ng::Value = format.parse(text)?;
                find_non_finite_yaml(&v, "")
            }
            // JSON has no NaN or infinity literals.
            TextFormat::Json => None,
        };
        if let Some((path, x)) = bad {
            validate::finite(path, x)?;
        }
        format.parse(text)
    }

    /// Parses a scenario held as a JSON value (what a Python dict converts to), with the same
    /// field paths in its errors as [`Scenario::from_str`] (no line or column: there is no
    /// text).
    ///
    /// # Errors
    /// [`SimError::InvalidField`] naming the field, [`SimError::Parse`] when the value is not
    /// a table at all.
    ///
    /// ```
    /// use braitenberg_sim::scenario::Scenario;
    /// let doc = serde_json::json!({"name": "s", "robot": {"start": {"x_m": 1.0, "y_m": 1.0}},
    ///     "world": {"arena": {"width_m": 5.0, "height_m": 5.0}},
    ///     "behaviors": [{"type": "head_on", "gain": 1.0}]});
    /// let e = Scenario::from_value(&doc).unwrap_err();
    /// assert!(e.to_string().starts_with("behaviors[0].gain"), "{e}");
    /// ```
    pub fn from_value(doc: &serde_json::Value) -> Result<Self, SimError> {
        crate::parse::parse_value(doc)
    }

    /// Parses a scenario held as a [`Document`] (what a Python dict deserializes to): a NaN
    /// or infinite number anywhere is refused naming its path, as [`Scenario::from_str`]
    /// refuses one in text; otherwise as [`Scenario::from_value`].
    ///
    /// # Errors
    /// [`SimError::InvalidField`] naming the field (`must be finite (got NaN)` for a NaN),
    /// [`SimError::Parse`] when the document is not a table with text keys.
    ///
    /// ```
    /// use braitenberg_sim::scenario::{Document, Scenario};
    /// use serde::Deserialize;
    /// use serde::de::value::{Error, MapDeserializer};
    /// let doc = Document::deserialize(serde_json::json!({"name": "s",
    ///     "robot": {"start": {"x_m": 1.0, "y_m": 1.0}},
    ///     "world": {"arena": {"width_m": 5.0, "height_m": 5.0}},
    ///     "behaviors": [{"type": "wander"}]}))?;
    /// assert_eq!(Scenario::from_document(&doc)?.name, "s");
    /// // Any serde source: a map of one NaN, as the Python dict {"dt_s": float("nan")} is.
    /// let pairs = [("dt_s", f64::NAN)].into_iter();
    /// let nan = Document::deserialize(MapDeserializer::<_, Error>::new(pairs))?;
    /// let e = Scenario::from_document(&nan).unwrap_err();
    /// assert_eq!(e.to_string(), "dt_s: must be finite (got NaN)");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_document(doc: &Document) -> Result<Self, SimError> {
        Self::from_value(&doc.to_json("")?)
    }

    /// Reads and parses a scenario file (format from the extension).
    ///
    /// # Errors
    /// [`SimError::Io`], [`SimError::UnknownFormat`], and those of [`Scenario::from_str`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SimError> {
        let (text, format) = crate::files::read_document(path.as_ref())?;
        Self::from_str(&text, format)
    }

    /// The scenario as text.
    ///
    /// # Errors
    /// [`SimError::Serialize`].
    pub fn to_string(&self, format: TextFormat) -> Result<String, SimError> {
        format.write(self)
    }

    /// The run settings.
    pub fn sim_config(&self) -> SimConfig {
        SimConfig {
            dt_s: self.dt_s,
            duration_s: self.duration_s,
            seed: self.seed,
            stop_on_collision: self.stop_on_collision,
            after_goal: self.after_goal,
            track_target: self.track_target,
            target_reach_radius_m: self.target_reach_radius_m,
            record: true,
            max_ticks: self.max_ticks.unwrap_or(SimConfig::default().max_ticks),
        }
    }

    /// The behaviour specs as built: each wander's seed mixed with the scenario's seed.
    fn effective_behaviors(&self) -> Vec<BehaviorSpec> {
        self.behaviors
            .iter()
            .cloned()
            .map(|mut b| {
                if let BehaviorSpec::Wander(w) = &mut b {
                    w.seed = w
                        .seed
                        .wrapping_add(self.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
                }
                b
            })
            .collect()
    }

    /// Checks everything by building it (and dropping the result).
    ///
    /// # Errors
    /// As [`Scenario::build`].
    pub fn validate(&self) -> Result<(), SimError> {
        self.build().map(drop)
    }

    /// Validates and builds the simulation; nothing half-built is returned.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] naming the field: `dt_s`/`duration_s` not > 0, a
    /// non-finite number, a world, sensor or footprint value out of range, a behaviour whose
    /// parameters are bad or whose sonars the rings do not provide, a repeated behaviour
    /// name, a gain naming no behaviour, both `gains` and `motivation`, a `steering` the drive
    /// cannot follow or with a bad turn rate, a `track` behaviour without `track_target`;
    /// [`SimError::StartInCollision`] when the robot starts inside an object.
    pub fn build(&self) -> Result<Simulation, SimError> {
        let config = self.sim_config();
        config.validate()?;
        let world = World::new(self.world.to_spec()).map_err(|e| prefixed("world", e))?;
        let start = self.robot.start.posture()?;
        if let Some(a) = self.world.arena {
            let [ox, oy] = a.origin_m;
            let inside = start.x_m > ox
                && start.x_m < ox + a.width_m
                && start.y_m > oy
                && start.y_m < oy + a.height_m;
            if !inside {
                return Err(SimError::field(
                    "robot.start",
                    format!(
                        "({}, {}) is outside world.arena ({ox}..{} x {oy}..{} m): start the \
                         robot inside its walls",
                        start.x_m,
                        start.y_m,
                        ox + a.width_m,
                        oy + a.height_m
                    ),
                ));
            }
        }
        let footprint =
            Footprint::new(self.robot.footprint.clone()).map_err(|e| prefixed("robot", e))?;
        world.check_start(&footprint, &start)?;
        let drive = self.robot.drive.build(start)?;
        let steering = self.robot.drive.steering(self.steering)?;
        let ring = |choice: &RingChoice, rate: Option<f64>, field: &str| {
            let mut spec = choice.to_spec(field)?;
            if rate.is_some() {
                spec.update_hz = rate;
            }
            SonarRing::new(spec).map_err(|e| prefixed(field, e))
        };
        let obstacle_sonars = ring(
            &self.sensors.obstacle,
            self.sensors.obstacle_update_hz,
            "sensors.obstacle",
        )?;
        let wall_sonars = ring(
            &self.sensors.wall,
            self.sensors.wall_update_hz,
            "sensors.wall",
        )?;

        if self.behaviors.is_empty() {
            return Err(SimError::field("behaviors", "at least one behaviour"));
        }
        let mut specs = self.effective_behaviors();
        crate::files::load_behavior_files(&mut specs)?;
        let names: Vec<String> = specs.iter().map(|b| b.name().to_string()).collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(SimError::field(
                    format!("behaviors[{i}].name"),
                    format!("duplicate behaviour name {n:?} (give each a distinct `name`)"),
                ));
            }
        }
        if self.track_target.is_none()
            && let Some((i, s)) = specs
                .iter()
                .enumerate()
                .find(|(_, s)| matches!(s, BehaviorSpec::Track(_)))
        {
            return Err(SimError::field(
                "track_target",
                format!(
                    "behaviors[{i}] ({:?}) is a track behaviour, which follows a moving \
                         target, but the scenario sets no track_target: add `track_target = 0` \
                         (the index of the target in world.targets) and the target, e.g. \
                         `targets = [{{ kind = \"linear\", start_m = [10.0, 5.0], \
                         velocity_mps = [0.0, 0.3] }}]` under [world], or remove the behaviour \
                         (move_to_goal heads for world.goals)",
                    s.name()
                ),
            ));
        }
        let mut behaviors = Vec::with_capacity(specs.len());
        for (i, s) in specs.iter().enumerate() {
            s.check_sonars(obstacle_sonars.len(), wall_sonars.len())
                .map_err(|e| prefixed(&format!("behaviors[{i}]"), e))?;
            behaviors.push(
                s.build()
                    .map_err(|e| prefixed(&format!("behaviors[{i}]"), e))?,
            );
        }
        let coordinator = self
            .coordinator
            .build(&names)
            .map_err(|e| prefixed("coordinator", e))?;
        let control = if let Some(m) = &self.motivation {
            if !self.gains.is_empty() {
                return Err(SimError::field(
                    "gains",
                    "give either fixed `gains` or a `motivation`, not both",
                ));
            }
            let mut m = m.clone();
            crate::files::load_motivation_file(&mut m)?;
            let motivation = m.build(&names).map_err(|e| prefixed("motivation", e))?;
            ControlStack::new(behaviors, coordinator, motivation, steering)?
        } else {
            {
                let mut gains = vec![1.0; names.len()];
                for (k, &g) in &self.gains {
                    let i = names.iter().position(|n| n == k).ok_or_else(|| {
                        SimError::field(
                            format!("gains.{k}"),
                            format!("unknown behaviour {k:?} (behaviours: {names:?})"),
                        )
                    })?;
                    braitenberg_control::stack::check_gain(format_args!("gains.{k}"), g)?;
                    gains[i] = g;
                }
                ControlStack::with_fixed_gains(
                    behaviors,
                    coordinator,
                    FixedGains::new(gains),
                    steering,
                )?
            }
        };
        let control = control
            .with_command_filter(self.command_filter)
            .map_err(SimError::from)?;
        Simulation::new(SimSetup {
            world,
            drive,
            obstacle_sonars,
            wall_sonars,
            footprint,
            start,
            control,
            config,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "
name: y
world:
  arena: { width_m: 10.0, height_m: 10.0 }
robot:
  start: { x_m: 2.0, y_m: 2.0 }
behaviors:
  - type: wander
gains:
  wander: 0.5
";

    #[test]
    fn yaml_json_round_trip_and_nan_paths() {
        let s = Scenario::from_str(YAML, TextFormat::Yaml).unwrap();
        s.validate().unwrap();
        let json = s.to_string(TextFormat::Json).unwrap();
        assert_eq!(Scenario::from_str(&json, TextFormat::Json).unwrap(), s);
        let nan = YAML.replace("y_m: 2.0", "y_m: .nan");
        let e = Scenario::from_str(&nan, TextFormat::Yaml).unwrap_err();
        assert!(
            matches!(&e, SimError::InvalidField { field, .. } if field == "robot.start.y_m"),
            "{e}"
        );
        let mut both = s.clone();
        both.motivation = Some(MotivationSpec::default());
        assert!(both.build().is_err());
        let mut deg = s;
        deg.robot.start.heading_rad = Some(0.0);
        deg.robot.start.heading_deg = Some(0.0);
        assert!(deg.build().is_err());
    }

    #[test]
    fn fan_and_presets() {
        let wide = RingChoice::Preset(RingPreset::WideFront)
            .to_spec("s")
            .unwrap();
        assert_eq!(wide.sonars.len(), 6);
        assert_eq!(wide.sonars[0].name, "left");
        assert!((wide.sonars[0].mount_in_body.yaw_rad - 75f64.to_radians()).abs() < 1e-12);
        let fan = RingChoice::Fan {
            fan: Fan {
                count: 0,
                spread_deg: 10.0,
                beam_width_deg: 5.0,
                max_range_m: 5.0,
                rays_per_beam: 1,
            },
        };
        assert!(fan.to_spec("sensors.obstacle").is_err());
    }
}
