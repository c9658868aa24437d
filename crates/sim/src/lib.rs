//! World, sonar, collision and the simulation loop of the thesis's simulator, around the control
//! stack of [`braitenberg_control`].
//!
//! The world-and-sensing layer, called every 10 ms control tick:
//!
//! - [`world`]: walls, obstacles, goals and moving targets ([`WorldSpec`], serde
//!   TOML/JSON/YAML), compiled into one parry BVH ([`World`]) with
//!   [`World::cast_ray`].
//! - [`sonar`]: cones of rays with grazing loss, seeded noise and the thesis's
//!   presets ([`SonarRing`]), read into a caller-provided slice.
//! - [`collision`]: footprint collision, clearance and start-posture checks.
//! - [`rng`]: the deterministic generator behind the noise (braitenberg-control's).
//! - [`geometry`]: vectors, poses and the libm trigonometry shim.
//! - [`names`]: enum values by their serde names (for bindings and command lines).
//!
//! Queries never allocate after set-up.
//!
//! The control layer, one tick after sensing, is the crate [`braitenberg_control`] (re-exported
//! here under its old module names, so `braitenberg_sim::behaviors::BehaviorSpec` still
//! works): behaviours, gains (motivation and emotions), coordination and steering. The
//! simulator feeds it what a robot would have: each sonar's [`SonarReading`] (from the ray
//! casts' [`SonarEcho`], whose ground truth stays here) and the goal's bearing and distance.
#![cfg_attr(docsrs, feature(doc_cfg))]
#![deny(missing_docs)]

pub use braitenberg_control as control_stack;
pub use braitenberg_fuzzy as fuzzy;
pub use braitenberg_robot as robot;
/// The parry version this crate is built on (its `Vec2`/`Pose` appear in the API).
pub use parry2d_f64 as parry;

/// The emotions (the control crate's `motivation::emotions`).
pub use braitenberg_control::motivation::emotions;
pub use braitenberg_control::{behavior, behaviors, coordination, motivation, rng};

pub mod analysis;
pub mod batch;
pub mod collision;
/// The control stack and the steering stage (the control crate's `stack` and `steering`).
pub mod control {
    pub use braitenberg_control::stack::*;
    pub use braitenberg_control::steering::*;
}
pub mod error;
mod files;
pub mod format;
pub mod geometry;
pub mod names;
pub mod nav;
pub mod object;
mod parse;
pub mod recording;
pub mod scenario;
pub mod simulation;
pub mod sonar;
pub mod world;

pub use behaviors::BehaviorSpec;
pub use braitenberg_control::{
    Behavior, BehaviorGain, CommandFilter, ControlError, Coordinated, Coordinator, GoalView,
    MotionCommand, Perception, SonarMount, SonarReading,
};
pub use collision::{Contact, Footprint, FootprintSpec};
pub use control::{ControlStack, Steering, TickEvents, TickOutput};
pub use coordination::CoordinatorSpec;
pub use emotions::{EmotionGainer, FuzzyEmotions, MotivationSpec};
pub use error::SimError;
pub use files::{build_behavior, load_fuzzy_system};
pub use format::TextFormat;
pub use motivation::{FixedGains, Motivation, MotivationInput};
pub use object::ObjectId;
pub use recording::{EndReason, Event, EventKind, Recording, RunSummary};
pub use scenario::{Document, Scenario};
pub use simulation::{AfterGoal, SimConfig, SimSetup, Simulation, StepOutcome, Stepped, StopAt};
pub use sonar::{Mount, PointEcho, Sonar, SonarEcho, SonarRing, SonarRingSpec};
pub use world::{Goal, Obstacle, RayHit, Target, Wall, World, WorldSpec};
