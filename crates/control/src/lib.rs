//! The control stack of a behaviour-based mobile robot, after Şirin (2005): fuzzy and crisp
//! behaviours, their gains (motivation and emotions), coordination and the steering stage,
//! fed by what a robot has (sonar ranges, odometry, the goal's bearing and distance) and
//! producing a [`DriveCommand`](braitenberg_robot::DriveCommand) for its drive.
//!
//! One control tick flows one way, and the modules follow it:
//!
//! | step | module | what |
//! |---|---|---|
//! | sense | [`perception`] | [`SonarReading`]s, [`SonarMount`]s, [`GoalView`], time: one tick's [`Perception`] |
//! | behaviours | [`behaviors`] | each [`Behavior`] responds with a [`MotionCommand`] (tables 3-1, 3-2, 3-3, head-on, wander, ...) |
//! | gains | [`motivation`] | a [`Motivation`] writes one gain per behaviour (fixed gains, the thesis's emotions) |
//! | coordination | [`coordination`] | a [`Coordinator`] combines gained responses into one [`Coordinated`] command |
//! | steering | [`command_filter`], [`steering`] | a [`CommandFilter`] shapes it (no tick-locked chattering), [`Steering`] turns it into a drive command (crab, turn toward, front wheels toward) |
//! | (all of it) | [`stack`] | [`ControlStack::tick`] runs the four steps above, allocation-free after set-up |
//!
//! Kinematics and dynamics (inverse kinematics to wheel angles and speeds, torques) are
//! [`braitenberg_robot`]'s; the world, ray casts and recording are braitenberg-sim's. Nothing
//! here knows a simulator: a real robot's loop fills a [`Perception`] from its sensors and
//! sends the tick's drive command to its motor controllers (`examples/robot_loop.rs`).
//!
//! Every spec's `validate` checks its values with [`validate`]'s rules (one wording per
//! rule; every error names the field), as braitenberg-sim's specs do.
//!
//! # `no_std`
//! The crate is `#![no_std]` with `alloc` (behaviours and coordinators are boxed trait objects
//! built once). Float maths goes through `libm` (bit-identical on every platform); the `std`
//! feature (default) only adds `std::error::Error`-based conveniences of the crates below.
//!
//! ```toml
//! braitenberg-control = { version = "0.1", default-features = false }
//! ```
#![cfg_attr(docsrs, feature(doc_cfg))]
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::std_instead_of_alloc)]

extern crate alloc;

pub use braitenberg_fuzzy as fuzzy;
pub use braitenberg_robot as robot;

pub mod behavior;
pub mod behaviors;
pub mod command_filter;
pub mod coordination;
pub mod error;
pub mod motivation;
pub mod perception;
pub mod rng;
pub mod stack;
pub mod steering;
pub mod validate;

pub use behavior::{Behavior, BehaviorGain, Coordinated, Coordinator, MotionCommand};
pub use behaviors::BehaviorSpec;
pub use command_filter::CommandFilter;
pub use coordination::CoordinatorSpec;
pub use error::ControlError;
pub use motivation::emotions::{EmotionGainer, FuzzyEmotions, MotivationSpec};
pub use motivation::{FixedGains, Motivation, MotivationInput};
pub use perception::{GoalView, Perception, SonarMount, SonarReading};
pub use stack::{ControlStack, TickEvents, TickOutput};
pub use steering::Steering;

/// The `alloc` items every module uses (the crate is `no_std`).
mod prelude {
    pub(crate) use alloc::borrow::ToOwned;
    pub(crate) use alloc::boxed::Box;
    pub(crate) use alloc::format;
    pub(crate) use alloc::string::{String, ToString};
    pub(crate) use alloc::vec;
    pub(crate) use alloc::vec::Vec;
}
