//! World, sonar, behaviours, coordination and the simulation loop of the thesis's simulator.
//!
//! The world-and-sensing layer, called every 10 ms control tick:
//!
//! - [`world`]: walls, obstacles, goals and moving targets ([`WorldSpec`], serde
//!   TOML/JSON/YAML), compiled into one parry BVH ([`World`]) with
//!   [`World::cast_ray`].
//! - [`sonar`]: cones of rays with grazing loss, seeded noise and the thesis's
//!   presets ([`SonarRing`]), read into a caller-provided slice.
//! - [`collision`]: footprint collision, clearance and start-posture checks.
//! - [`rng`]: the deterministic generator behind the noise.
//! - [`geometry`]: vectors, poses and the libm trigonometry shim.
//!
//! Queries never allocate after set-up.
//!
//! The control layer, one tick after sensing ([`behavior`] holds the contract):
//!
//! - [`behaviors`]: the thesis's behaviours (fuzzy avoid-obstacle, move-to-goal and wall
//!   following, head-on, wander, track, back-up, potential fields) and [`BehaviorSpec`].
//! - [`coordination`]: adder, vector sum, fuzzy fusion, priority arbitration, action
//!   selection, voting and subsumption, and [`CoordinatorSpec`].
//! - [`motivation`] and [`emotions`]: fixed gains, emotion gainers (the thesis's timers and
//!   ramps, emotions as data) and fuzzy emotions, and [`MotivationSpec`].
#![deny(missing_docs)]

pub use braitenberg_fuzzy as fuzzy;
pub use braitenberg_robot as robot;
/// The parry version this crate is built on (its `Vec2`/`Pose` appear in the API).
pub use parry2d_f64 as parry;

pub mod batch;
pub mod behavior;
pub mod behaviors;
pub mod collision;
pub mod control;
pub mod coordination;
pub mod emotions;
pub mod error;
pub mod geometry;
pub mod motivation;
mod parse;
pub mod recording;
pub mod rng;
pub mod scenario;
pub mod simulation;
pub mod sonar;
pub mod world;

pub use behavior::{
    Behavior, BehaviorGain, Coordinated, Coordinator, GoalView, MotionCommand, Perception,
};
pub use behaviors::BehaviorSpec;
pub use collision::{Contact, Footprint, FootprintSpec};
pub use control::{ControlStack, Steering, TickEvents, TickOutput};
pub use coordination::CoordinatorSpec;
pub use emotions::{EmotionGainer, FuzzyEmotions, MotivationSpec};
pub use error::SimError;
pub use motivation::{FixedGains, Motivation, MotivationInput};
pub use recording::{EndReason, Event, EventKind, Recording, RunSummary};
pub use scenario::Scenario;
pub use simulation::{AfterGoal, SimConfig, SimSetup, Simulation, StepOutcome};
pub use sonar::{Mount, PointEcho, Sonar, SonarReading, SonarRing, SonarRingSpec};
pub use world::{Goal, ObjectId, Obstacle, RayHit, Target, Wall, World, WorldFormat, WorldSpec};
