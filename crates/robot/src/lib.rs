//! Kinematics and dynamics of the thesis's 4-wheel-steered, 4-wheel-driven mobile robot
//! (chapter 4), plus differential and car-like drives under one [`Drive`] trait.
//!
//! # Conventions
//!
//! - Body frame: x forward, y left, z up; world frame likewise; all angles counter-clockwise
//!   positive, in radians. [`Posture`] is `(x_m, y_m, heading_rad)` of the body in the world.
//! - `R(theta)` (4.2) maps world rates to body rates; its corner entry is 1 (printed 0).
//!   The body twist is `nu = R(theta) xi_dot`; [`BodyTwist`] `(vx_mps, vy_mps, yaw_rate_radps)`.
//! - Wheel `i` is mounted at polar `(l_i, gamma_i)` in table 5-1's order: 1 front left,
//!   2 rear left, 3 rear right, 4 front right ([`WheelId`]), counter-clockwise.
//! - `beta_i` is the heading of wheel `i`'s rolling direction in the body frame (not relative
//!   to the mount line); spin `phi_dot_i` is positive when it rolls forward along `beta_i`,
//!   so `J1 nu = J2 phi_dot` (the thesis/Campion sign is the opposite).
//! - SI units in every name: `_m`, `_rad`, `_mps`, `_radps`, `_nm`, `_kg`, `_kgm2`, `_s`, `_w`.
//! - Default inertias (the thesis gives none): `I_f = m_f l^2 / 2`, `I_w = m_w r^2 / 2`.
//!
//! # Where the printed equations are wrong
//!
//! | Eq. | Printed | Used here |
//! |-----|---------|-----------|
//! | 4.2 | `R[3,3] = 0` | 1 ([`Posture::rotation_matrix`]) |
//! | 4.3/4.4 | Campion's mount-relative `beta`; 4.4 has a spurious `+ r phi_dot` | `J1`, `C1` rows of 4.7/4.9 with `beta` the body-frame heading ([`ChassisGeometry::j1`], [`ChassisGeometry::c1`]) |
//! | 4.5/4.6 | rectangle numbered clockwise only | contact-point velocity heading ([`ChassisGeometry::betas_from_pair`]); printed form in [`ChassisGeometry::printed_beta_3_4`] |
//! | 4.13 | `h1 Phi1_dot zeta eta` | `h1 eta_dot + Phi1 zeta eta = Sigma^T E tau` ([`ChassisGeometry::drive_effort`]) |
//! | 4.19/4.20 | `eta` for `eta_dot`; `0/0` when `sum a_i = 0` | `tau_i = sign(a_i) L / sum \|a_j\|` ([`distribute_torque`]) |
//! | 4.3.2 | `beta_1 = -beta_2` rotates in place | only if `gamma_1 + gamma_2 = k pi`; exact [`ChassisGeometry::rotation_in_place_angles`] |
//! | 4.3.3 | superposition | of wheel velocity vectors, not steer angles ([`ChassisGeometry::wheel_velocities`]) |
//!
//! `Sigma` (4.10), `J1`, `C1` (4.7, 4.9), `M` (4.12), `h1`, `Phi1`, `E`, `N` (4.14-4.18)
//! are printed correctly. `Sigma(beta_c)` vanishes where the axle lines of wheels 1 and 2
//! coincide (near-sideways translation on table 5-1's layout); [`ChassisGeometry::pair_motion`]
//! normalises the speed so that neither NaN nor a huge `eta` appears. See
//! `crates/robot/CONVENTIONS.md` for the derivations.
//!
//! # Example
//!
//! ```
//! use braitenberg_robot::{BodyTwist, Drive, DriveCommand, FourWheelSteer};
//! let mut robot = FourWheelSteer::thesis();
//! let rec = robot.step(&DriveCommand::Twist(BodyTwist::new(0.0, 0.0, 1.0)), 0.1).unwrap();
//! assert!((rec.posture.heading_rad - 0.1).abs() < 1e-12);
//! // Rotation in place: every wheel moves at yaw rate * l = 0.21 m/s, i.e. 1.05 rad/s.
//! assert!(rec.wheel_speeds_radps.iter().all(|w| (w.abs() - 1.05).abs() < 1e-12));
//! ```
//!
//! # Input policy
//!
//! Entry points that take commands or measurements (`Drive::step`,
//! [`ChassisGeometry::inverse_kinematics`], [`ChassisGeometry::forward_kinematics`],
//! [`ChassisGeometry::drive_effort`], [`ChassisGeometry::computed_torques`],
//! [`integrate_arc`], [`integrate_rk4`], constructors and deserialisation) validate them and
//! return a [`RobotError`] naming the value; limits are documented saturations flagged in the
//! [`TickRecord`]. The formula functions of chapter 4 (`j1`, `c1`, `sigma`, `h1`, ...) are
//! total for finite angles (finite in, finite out, singular cases as `Option`/[`Icr`]);
//! they do not re-check their arguments.
//!
//! # Features
//!
//! | feature | default | what it does |
//! |---------|---------|--------------|
//! | `std` | yes | float maths from `std`; `std` for nalgebra, thiserror and serde |
//! | `libm` | no | float maths from `libm` (the `no_std` backend; wins over `std` when both are on, so results are bit-identical on every platform) |
//! | `serde` | yes | `Serialize`/`Deserialize` for configurations, commands and records; deserializing a [`ChassisGeometry`] validates it (no allocation needed) |
//!
//! Without `std` the crate is `#![no_std]` and does not allocate: build it for firmware with
//! `default-features = false, features = ["libm"]` (add `"serde"` if wanted), e.g.
//! `cargo build -p braitenberg-robot --no-default-features --features libm --target thumbv7em-none-eabihf`.
//! One of `std` and `libm` must be on. All transcendental maths of the crate (`sin`, `cos`,
//! `tan`, `atan`, `atan2`, `hypot`, `sqrt`, `rem_euclid`) goes through one private shim,
//! and rotations ([`Posture::to_isometry`], [`Posture::from_isometry`]) are built with it
//! rather than with nalgebra's own float maths, so the backend is chosen by this crate's
//! features alone. [`RobotError`] implements `core::error::Error` with or without `std`.
#![cfg_attr(docsrs, feature(doc_cfg))]
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "braitenberg-robot needs a float backend: enable the `std` feature (default) or, on no_std targets, `libm`"
);

mod chassis;
mod drive;
mod dynamics;
mod error;
mod integrate;
mod kinematics;
mod limits;
mod math;
mod posture;
mod steering;
mod twist;
mod wheel;

pub use chassis::{
    ChassisConfig, ChassisGeometry, MIN_WHEEL_SEPARATION_M, THESIS_PHYSICAL_MAX_TORQUE_NM,
    THESIS_PHYSICAL_STEER_RATE_RADPS,
};
pub use drive::{
    CarLike, CarLikeConfig, DifferentialDrive, DifferentialDriveConfig, Drive, DriveCommand,
    FourWheelSteer, TickRecord,
};
pub use dynamics::{
    ON_ICR_RELATIVE, TorqueDistribution, TorqueSplit, distribute_torque, printed_even_distribution,
    try_distribute_torque,
};
pub use error::{
    MAX_DT_S, MAX_INPUT_MAGNITUDE, RobotError, check_finite, check_steer_pair, check_wheel_angles,
};
pub use integrate::{Integrator, integrate_arc, integrate_rk4};
pub use kinematics::{ETA_SIGMA_MIN, Icr, PairMotion, RobotType};
pub use limits::MotionLimits;
pub use posture::{Posture, wrap_angle};
pub use steering::{ForwardKinematics, HOLD_THRESHOLD_MPS, IkSolution, SteeringStrategy};
pub use twist::BodyTwist;
pub use wheel::{SteerLimits, WheelCommand, WheelConfig, WheelId};
