//! The drive trait the simulator steps, its command and per-tick record, and the three
//! drives: 4-wheel-steered ([`FourWheelSteer`]), differential ([`DifferentialDrive`]) and
//! car-like ([`CarLike`], the thesis's non-degenerate bicycle form, figure 4-6).
//!
//! Every `step` works on fixed-size arrays and allocates nothing.

use core::f64::consts::FRAC_PI_2;

use crate::PairMotion;
use crate::dynamics::{TickMotion, WheelSet, tick_torques_one_dof};
use crate::error::{
    check_dt, check_non_negative, check_optional_positive, check_positive, check_posture, finite,
};
use crate::integrate::{arc, rk4_constant};
use crate::limits::MotionLimits;
use crate::math;
use crate::{
    BodyTwist, ChassisGeometry, Icr, Integrator, Posture, RobotError, SteerLimits,
    TorqueDistribution, WheelCommand,
};

/// What the simulator asks a drive to do for one tick.
///
/// ```
/// use braitenberg_robot::{BodyTwist, DriveCommand};
/// let c = DriveCommand::Steer { speed_mps: 0.5, beta_1_rad: 0.1, beta_2_rad: 0.1 };
/// assert!(matches!(c, DriveCommand::Steer { .. }));
/// let _ = DriveCommand::Twist(BodyTwist::new(0.5, 0.0, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DriveCommand {
    /// The thesis's command: a speed and the steer pair `beta_c = (beta_1, beta_2)` from the
    /// behaviours' adder.
    ///
    /// - [`FourWheelSteer`]: the motion is `Sigma(beta_c)` (4.10) scaled so the fastest
    ///   wheel's contact point moves at `|speed_mps|`, positive when wheel 1 rolls forward
    ///   along `beta_1` (see [`ChassisGeometry::pair_motion`]); wheels 3 and 4 follow the ICR.
    /// - [`CarLike`]: `speed_mps` is the rear-axle speed, `beta_1_rad` the bicycle's front
    ///   steer angle; `beta_2_rad` is ignored (the rear wheel is fixed).
    /// - [`DifferentialDrive`]: not supported (send a twist).
    Steer {
        /// Speed \[m/s\] (see above).
        speed_mps: f64,
        /// Steer angle of wheel 1 \[rad\].
        beta_1_rad: f64,
        /// Steer angle of wheel 2 \[rad\].
        beta_2_rad: f64,
    },
    /// A body twist; the drive solves its inverse kinematics. Non-holonomic drives reject
    /// twists they cannot follow.
    Twist(BodyTwist),
    /// The thesis's model verbatim (4.11): twist `Sigma(beta_c) eta` with `eta` in 1/s, for
    /// reproducing its figures. The body speed then depends on the pair (it vanishes where
    /// `Sigma` does, e.g. near-sideways translation); prefer [`DriveCommand::Steer`].
    /// [`FourWheelSteer`] only.
    SteerEta {
        /// The thesis's `eta` \[1/s\].
        eta_per_s: f64,
        /// Steer angle of wheel 1 \[rad\].
        beta_1_rad: f64,
        /// Steer angle of wheel 2 \[rad\].
        beta_2_rad: f64,
    },
}

/// Everything one tick produced: what figure 5-15 of the thesis plots (wheel angles, speeds,
/// torques over time) and more. Plain `Copy` data, one per tick.
///
/// Wheel arrays are in table 5-1 order for 4-wheel drives (front left, rear left, rear right,
/// front right); a [`DifferentialDrive`] fills `[left, right, 0, 0]` and sets
/// `wheel_count = 2`.
///
/// ```
/// use braitenberg_robot::{Drive, DriveCommand, FourWheelSteer, BodyTwist};
/// let mut robot = FourWheelSteer::thesis();
/// let rec = robot.step(&DriveCommand::Twist(BodyTwist::new(1.0, 0.0, 0.0)), 0.01).unwrap();
/// assert!((rec.posture.x_m - 0.01).abs() < 1e-12);
/// assert_eq!(rec.wheel_speeds_radps, [5.0; 4]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[allow(clippy::struct_excessive_bools)] // independent flags of one tick, not a state machine
pub struct TickRecord {
    /// Length of the tick \[s\].
    pub dt_s: f64,
    /// Posture at the end of the tick (heading in `[-pi, pi)`).
    pub posture: Posture,
    /// Body twist during the tick.
    pub twist: BodyTwist,
    /// The thesis's `eta` (4.11) for the realised wheel pair \[1/s\]; `None` for other drives
    /// or where `Sigma` vanishes.
    pub eta: Option<f64>,
    /// ICR of the twist (body frame).
    pub icr: Icr,
    /// Number of meaningful entries in the wheel arrays (4, or 2 for differential drive).
    pub wheel_count: usize,
    /// Steer angle `beta_i` of each wheel \[rad\].
    pub steer_angles_rad: [f64; 4],
    /// Spin rate `phi_dot_i` of each wheel, positive forward \[rad/s\].
    pub wheel_speeds_radps: [f64; 4],
    /// Drive torque of each wheel, positive forward \[N m\].
    pub wheel_torques_nm: [f64; 4],
    /// The computed-torque effort `L = h1 eta_dot + Phi1 zeta eta = Sigma^T E tau` of the
    /// corrected 4.13/4.19, in the thesis's normalisation \[N m\]; `None` where `eta` is not
    /// defined (other drives, degenerate pair, robot at rest).
    pub effort_nm: Option<f64>,
    /// Mechanical power of the drive torques, `sum tau_i phi_dot_i` \[W\].
    pub power_w: f64,
    /// Factor applied to the command to respect wheel speed limits (1 = none).
    pub speed_scale: f64,
    /// A steer-rate limit held some wheel back this tick.
    pub steer_rate_limited: bool,
    /// The drive's [`MotionLimits`] ramped the command this tick (the body could not speed
    /// up, brake or change its turn as fast as commanded).
    pub accel_limited: bool,
    /// A steer-angle limit cut the command (car-like maximum steer).
    pub steer_saturated: bool,
    /// A wheel torque limit cut the torques.
    pub torque_saturated: bool,
    /// Largest lateral slip speed of a wheel, `max |C1 nu|` \[m/s\] (rounding level unless a
    /// rate limit forced the wheels off the common ICR).
    pub slip_residual_mps: f64,
}

/// A drive the simulator can step: one command and one `dt_s` in, the new posture and a
/// [`TickRecord`] out. Implementations never allocate in `step`, and leave their state
/// unchanged when `step` returns an error.
///
/// ```
/// use braitenberg_robot::{BodyTwist, Drive, DriveCommand, DifferentialDrive, FourWheelSteer, CarLike};
/// let mut drives: [Box<dyn Drive>; 3] = [
///     Box::new(FourWheelSteer::thesis()),
///     Box::new(DifferentialDrive::default()),
///     Box::new(CarLike::default()),
/// ];
/// for d in &mut drives {
///     let rec = d.step(&DriveCommand::Twist(BodyTwist::new(0.5, 0.0, 0.1)), 0.02).unwrap();
///     assert!(rec.posture.x_m > 0.0);
/// }
/// ```
pub trait Drive {
    /// Short name of the drive type, for messages.
    fn name(&self) -> &'static str;
    /// Current posture in the world frame.
    fn posture(&self) -> Posture;
    /// Teleports the robot (wheel state is kept).
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] / [`RobotError::OutOfRange`] for a bad coordinate; the
    /// posture is then unchanged.
    fn set_posture(&mut self, posture: Posture) -> Result<(), RobotError>;
    /// Current wheel angles \[rad\] and spin rates \[rad/s\] (unused entries zero).
    fn wheels(&self) -> [WheelCommand; 4];
    /// Advances one tick of `dt_s` seconds under `command`.
    ///
    /// # Errors
    /// [`RobotError::InvalidTimeStep`], [`RobotError::NonFinite`] for bad inputs;
    /// [`RobotError::UnsupportedCommand`] / [`RobotError::NonHolonomic`] for commands the
    /// drive cannot follow; [`RobotError::SteerLimit`] for headings outside narrow limits.
    fn step(&mut self, command: &DriveCommand, dt_s: f64) -> Result<TickRecord, RobotError>;
}

impl Icr {
    /// The ICR of a body twist: `(-vy, vx) / yaw_rate`, at infinity for zero yaw rate,
    /// undetermined at rest.
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, Icr};
    /// assert_eq!(Icr::of_twist(&BodyTwist::new(1.0, 0.0, 1.0)), Icr::Point { x_m: 0.0, y_m: 1.0 });
    /// ```
    #[inline]
    pub fn of_twist(twist: &BodyTwist) -> Self {
        let lin = math::sqrt(twist.vx_mps * twist.vx_mps + twist.vy_mps * twist.vy_mps);
        let w = twist.yaw_rate_radps;
        if lin == 0.0 && w == 0.0 {
            Self::Undetermined
        } else if w.abs() * 1e12 <= lin {
            Self::AtInfinity {
                direction_rad: math::atan2(twist.vy_mps, twist.vx_mps),
            }
        } else {
            Self::Point {
                x_m: -twist.vy_mps / w,
                y_m: twist.vx_mps / w,
            }
        }
    }
}

#[inline]
fn integrate(integrator: Integrator, p: &Posture, t: &BodyTwist, dt_s: f64) -> Posture {
    match integrator {
        Integrator::ExactArc => arc(p, t, dt_s),
        Integrator::Rk4 => rk4_constant(p, t, dt_s),
    }
}

#[inline]
fn power(torques: &[f64; 4], spins: &[f64; 4]) -> f64 {
    torques.iter().zip(spins).map(|(t, w)| t * w).sum()
}

/// The thesis's 4-wheel-steered, 4-wheel-driven robot (or any [`ChassisGeometry`]).
///
/// ```
/// use braitenberg_robot::{Drive, DriveCommand, FourWheelSteer};
/// let mut r = FourWheelSteer::thesis();
/// // Translation at 45 degrees, 1 m/s: beta_1 = beta_2 = bearing (section 4.3.1).
/// let b = std::f64::consts::FRAC_PI_4;
/// let rec = r.step(&DriveCommand::Steer { speed_mps: 1.0, beta_1_rad: b, beta_2_rad: b }, 1.0).unwrap();
/// assert!((rec.posture.x_m - b.cos()).abs() < 1e-12 && (rec.posture.y_m - b.sin()).abs() < 1e-12);
/// assert!(rec.steer_angles_rad.iter().all(|a| (a - b).abs() < 1e-12));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FourWheelSteer {
    chassis: ChassisGeometry,
    posture: Posture,
    wheels: [WheelCommand; 4],
    twist: BodyTwist,
    /// How the effort is split over the wheels.
    pub distribution: TorqueDistribution,
    /// Posture integrator.
    pub integrator: Integrator,
    /// How fast the body may change its motion (none by default, as in the thesis).
    pub limits: MotionLimits,
}

impl Default for FourWheelSteer {
    /// [`FourWheelSteer::thesis`].
    fn default() -> Self {
        Self::thesis()
    }
}

impl FourWheelSteer {
    /// A robot with `chassis` at `posture`, wheels straight and at rest.
    ///
    /// ```
    /// use braitenberg_robot::{ChassisGeometry, Drive, FourWheelSteer, Posture};
    /// let r = FourWheelSteer::new(ChassisGeometry::thesis(), Posture::new(1.0, 0.0, 0.0));
    /// assert_eq!(r.posture().x_m, 1.0);
    /// ```
    pub fn new(chassis: ChassisGeometry, posture: Posture) -> Self {
        Self {
            chassis,
            posture,
            wheels: [WheelCommand::default(); 4],
            twist: BodyTwist::ZERO,
            distribution: TorqueDistribution::default(),
            integrator: Integrator::default(),
            limits: MotionLimits::NONE,
        }
    }

    /// The thesis robot (table 5-1) at the origin.
    ///
    /// ```
    /// use braitenberg_robot::{Drive, FourWheelSteer};
    /// assert_eq!(FourWheelSteer::thesis().posture().heading_rad, 0.0);
    /// ```
    pub fn thesis() -> Self {
        Self::new(ChassisGeometry::thesis(), Posture::default())
    }

    /// The chassis.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::FourWheelSteer::thesis().chassis().total_mass_kg(), 33.0);
    /// ```
    pub fn chassis(&self) -> &ChassisGeometry {
        &self.chassis
    }

    /// The body twist of the last tick.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::FourWheelSteer::thesis().twist().vx_mps, 0.0);
    /// ```
    pub fn twist(&self) -> BodyTwist {
        self.twist
    }

    /// Sets the wheel state (angles and spin rates), e.g. from measurements.
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] for NaN/infinite values.
    ///
    /// ```
    /// use braitenberg_robot::{Drive, FourWheelSteer, WheelCommand};
    /// let mut r = FourWheelSteer::thesis();
    /// r.set_wheels(&[WheelCommand::new(0.5, 0.0); 4]).unwrap();
    /// assert_eq!(r.wheels()[2].steer_angle_rad, 0.5);
    /// ```
    pub fn set_wheels(&mut self, wheels: &[WheelCommand; 4]) -> Result<(), RobotError> {
        let fk = self.chassis.forward_kinematics(wheels)?;
        self.wheels = *wheels;
        self.twist = fk.twist;
        Ok(())
    }
}

impl Drive for FourWheelSteer {
    fn name(&self) -> &'static str {
        "FourWheelSteer"
    }
    fn posture(&self) -> Posture {
        self.posture
    }
    fn set_posture(&mut self, posture: Posture) -> Result<(), RobotError> {
        self.posture = teleported(posture)?;
        Ok(())
    }
    fn wheels(&self) -> [WheelCommand; 4] {
        self.wheels
    }

    fn step(&mut self, command: &DriveCommand, dt_s: f64) -> Result<TickRecord, RobotError> {
        check_dt(dt_s)?;
        let current = self.wheels.map(|w| w.steer_angle_rad);
        let mut accel_limited = false;
        let ramp = |target: &BodyTwist, limited: &mut bool| {
            let (t, l) = self.limits.apply(&self.twist, target, dt_s);
            *limited = l;
            t
        };
        // A wheel-pair command `scale` times `m.unit_twist`: through the pair's own solution,
        // unless the ramp moved the twist off the pair (then solved for directly).
        let pair_ik = |m: &PairMotion, scale: f64, limited: &mut bool| {
            let ramped = ramp(&m.unit_twist.scaled(scale), limited);
            if *limited {
                self.chassis
                    .inverse_kinematics(&ramped, &current, Some(dt_s))
            } else {
                self.chassis
                    .ik_scaled(&m.unit_twist, scale, &current, Some(dt_s), Some(m.hint()))
            }
        };
        let ik = match *command {
            DriveCommand::Steer {
                speed_mps,
                beta_1_rad,
                beta_2_rad,
            } => {
                finite("speed_mps", speed_mps)?;
                finite("beta_1_rad", beta_1_rad)?;
                finite("beta_2_rad", beta_2_rad)?;
                let m = self.chassis.pair_motion(beta_1_rad, beta_2_rad);
                pair_ik(&m, speed_mps, &mut accel_limited)?
            }
            DriveCommand::Twist(t) => {
                t.check_finite()?;
                let ramped = ramp(&t, &mut accel_limited);
                self.chassis
                    .inverse_kinematics(&ramped, &current, Some(dt_s))?
            }
            DriveCommand::SteerEta {
                eta_per_s,
                beta_1_rad,
                beta_2_rad,
            } => {
                finite("eta_per_s", eta_per_s)?;
                finite("beta_1_rad", beta_1_rad)?;
                finite("beta_2_rad", beta_2_rad)?;
                let m = self.chassis.pair_motion(beta_1_rad, beta_2_rad);
                // unit_twist = Sigma k, so Sigma eta = unit_twist (eta / k); Sigma = 0 stands.
                let scale = if m.degenerate {
                    0.0
                } else {
                    eta_per_s / m.eta_per_mps
                };
                pair_ik(&m, scale, &mut accel_limited)?
            }
        };
        let steer = ik.wheels.map(|w| w.steer_angle_rad);
        let spins = ik.wheels.map(|w| w.wheel_speed_radps);
        let spins_prev = self.wheels.map(|w| w.wheel_speed_radps);
        let tw = ik.twist;
        let motion = TickMotion {
            mass_kg: self.chassis.total_mass_kg(),
            yaw_inertia_kgm2: self.chassis.yaw_inertia_kgm2(),
            steer_dirs: &ik.dirs,
            twist_prev: [
                self.twist.vx_mps,
                self.twist.vy_mps,
                self.twist.yaw_rate_radps,
            ],
            twist: [tw.vx_mps, tw.vy_mps, tw.yaw_rate_radps],
            spins_prev: &spins_prev,
            spins: &spins,
            dt_s,
        };
        let (split, effort, dir) =
            tick_torques_one_dof(&self.chassis.set, &motion, self.distribution);
        let posture = integrate(self.integrator, &self.posture, &tw, dt_s);
        let eta = self.chassis.eta_of_cs(ik.dirs[0], ik.dirs[1], &tw);
        let record = TickRecord {
            dt_s,
            posture,
            twist: tw,
            eta,
            icr: Icr::of_twist(&tw),
            wheel_count: 4,
            steer_angles_rad: steer,
            wheel_speeds_radps: spins,
            wheel_torques_nm: split.torques_nm,
            effort_nm: self
                .chassis
                .eta_of_cs(
                    ik.dirs[0],
                    ik.dirs[1],
                    &BodyTwist::new(dir[0], dir[1], dir[2]),
                )
                .filter(|k| *k != 0.0)
                .map(|k| effort / k),
            power_w: power(&split.torques_nm, &spins),
            speed_scale: ik.speed_scale,
            steer_rate_limited: ik.steer_rate_limited,
            accel_limited,
            steer_saturated: false,
            torque_saturated: split.saturated,
            slip_residual_mps: self.chassis.slip_residual_cs(&ik.dirs, &tw),
        };
        self.posture = posture;
        self.wheels = ik.wheels;
        self.twist = tw;
        Ok(record)
    }
}

/// The posture a drive takes on [`Drive::set_posture`]: every coordinate finite, heading
/// wrapped into `[-pi, pi)`.
fn teleported(posture: Posture) -> Result<Posture, RobotError> {
    check_posture(&posture)?;
    Ok(posture.wrapped())
}

/// Checks the fields the differential and car-like configurations share (track, wheel radius,
/// masses, inertias), in their declaration order.
fn check_body_fields(
    track_m: f64,
    wheel_radius_m: f64,
    frame_mass_kg: f64,
    wheel_mass_kg: f64,
    frame_yaw_inertia_kgm2: Option<f64>,
    wheel_spin_inertia_kgm2: Option<f64>,
) -> Result<(), RobotError> {
    check_positive("track_m", track_m)?;
    check_positive("wheel_radius_m", wheel_radius_m)?;
    check_positive("frame_mass_kg", frame_mass_kg)?;
    check_non_negative("wheel_mass_kg", wheel_mass_kg)?;
    check_optional_positive("frame_yaw_inertia_kgm2", frame_yaw_inertia_kgm2)?;
    if let Some(i) = wheel_spin_inertia_kgm2 {
        check_non_negative("wheel_spin_inertia_kgm2", i)?;
    }
    Ok(())
}

/// Checks the optional speed and torque limits of the differential and car-like
/// configurations.
fn check_drive_limits(
    max_speed_radps: Option<f64>,
    max_torque_nm: Option<f64>,
) -> Result<(), RobotError> {
    check_optional_positive("max_speed_radps", max_speed_radps)?;
    check_optional_positive("max_torque_nm", max_torque_nm)
}

/// The factor in `(0, 1]` that brings every spin rate within `max_speed_radps` (1 without a
/// limit); scaling all spins by one factor keeps the ICR.
fn desaturation(spins: impl IntoIterator<Item = f64>, max_speed_radps: Option<f64>) -> f64 {
    let mut k: f64 = 1.0;
    if let Some(lim) = max_speed_radps {
        for s in spins {
            if s.abs() > lim {
                k = k.min(lim / s.abs());
            }
        }
    }
    k
}

/// Geometry and masses of a differential drive (two coaxial driven wheels on body y).
///
/// ```
/// let c = braitenberg_robot::DifferentialDriveConfig::default();
/// assert!(c.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DifferentialDriveConfig {
    /// Distance between the two wheels' contact points \[m\].
    pub track_m: f64,
    /// Wheel radius \[m\].
    pub wheel_radius_m: f64,
    /// Frame mass \[kg\].
    pub frame_mass_kg: f64,
    /// Mass of each wheel \[kg\].
    pub wheel_mass_kg: f64,
    /// Frame yaw inertia \[kg m^2\]; `None` = `m_f (track/2)^2 / 2`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub frame_yaw_inertia_kgm2: Option<f64>,
    /// Wheel spin inertia \[kg m^2\]; `None` = `m_w r^2 / 2`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub wheel_spin_inertia_kgm2: Option<f64>,
    /// Largest spin rate \[rad/s\]; `None` = unlimited (desaturation keeps the ICR).
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_speed_radps: Option<f64>,
    /// Largest drive torque \[N m\]; `None` = unlimited.
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_torque_nm: Option<f64>,
}

impl Default for DifferentialDriveConfig {
    /// The thesis robot's size and masses on two wheels: track 0.42 m, r = 0.2 m, 25 + 2 x 2 kg.
    fn default() -> Self {
        Self {
            track_m: 0.42,
            wheel_radius_m: 0.2,
            frame_mass_kg: 25.0,
            wheel_mass_kg: 2.0,
            frame_yaw_inertia_kgm2: None,
            wheel_spin_inertia_kgm2: None,
            max_speed_radps: None,
            max_torque_nm: None,
        }
    }
}

impl DifferentialDriveConfig {
    /// Checks every field.
    ///
    /// # Errors
    /// [`RobotError::InvalidParameter`] naming the first bad field.
    ///
    /// ```
    /// let mut c = braitenberg_robot::DifferentialDriveConfig::default();
    /// c.track_m = 0.0;
    /// assert!(c.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), RobotError> {
        check_body_fields(
            self.track_m,
            self.wheel_radius_m,
            self.frame_mass_kg,
            self.wheel_mass_kg,
            self.frame_yaw_inertia_kgm2,
            self.wheel_spin_inertia_kgm2,
        )?;
        check_drive_limits(self.max_speed_radps, self.max_torque_nm)
    }
}

/// A differential drive: wheel 0 left at `(0, track/2)`, wheel 1 right at `(0, -track/2)`.
/// Type(2,0): it follows `(vx, yaw rate)` and rejects any lateral speed.
///
/// ```
/// use braitenberg_robot::{BodyTwist, Drive, DriveCommand, DifferentialDrive};
/// let mut d = DifferentialDrive::default();
/// let rec = d.step(&DriveCommand::Twist(BodyTwist::new(1.0, 0.0, 1.0)), 0.01).unwrap();
/// // left (1 - 0.21) / 0.2, right (1 + 0.21) / 0.2
/// assert!((rec.wheel_speeds_radps[0] - 3.95).abs() < 1e-12);
/// assert!((rec.wheel_speeds_radps[1] - 6.05).abs() < 1e-12);
/// assert_eq!(rec.wheel_count, 2);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DifferentialDrive {
    config: DifferentialDriveConfig,
    posture: Posture,
    spins: [f64; 2],
    twist: BodyTwist,
    /// Posture integrator.
    pub integrator: Integrator,
    /// How fast the body may change its motion (none by default).
    pub limits: MotionLimits,
}

impl Default for DifferentialDrive {
    fn default() -> Self {
        Self {
            config: DifferentialDriveConfig::default(),
            posture: Posture::default(),
            spins: [0.0; 2],
            twist: BodyTwist::ZERO,
            integrator: Integrator::default(),
            limits: MotionLimits::NONE,
        }
    }
}

impl DifferentialDrive {
    /// A differential drive at `posture`.
    ///
    /// # Errors
    /// [`RobotError::InvalidParameter`] for a bad configuration.
    ///
    /// ```
    /// use braitenberg_robot::{DifferentialDrive, DifferentialDriveConfig, Posture};
    /// assert!(DifferentialDrive::new(DifferentialDriveConfig::default(), Posture::default()).is_ok());
    /// ```
    pub fn new(config: DifferentialDriveConfig, posture: Posture) -> Result<Self, RobotError> {
        config.validate()?;
        Ok(Self {
            config,
            posture,
            ..Self::default()
        })
    }

    /// The configuration.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::DifferentialDrive::default().config().track_m, 0.42);
    /// ```
    pub fn config(&self) -> &DifferentialDriveConfig {
        &self.config
    }
}

impl Drive for DifferentialDrive {
    fn name(&self) -> &'static str {
        "DifferentialDrive"
    }
    fn posture(&self) -> Posture {
        self.posture
    }
    fn set_posture(&mut self, posture: Posture) -> Result<(), RobotError> {
        self.posture = teleported(posture)?;
        Ok(())
    }
    fn wheels(&self) -> [WheelCommand; 4] {
        [
            WheelCommand::new(0.0, self.spins[0]),
            WheelCommand::new(0.0, self.spins[1]),
            WheelCommand::default(),
            WheelCommand::default(),
        ]
    }

    fn step(&mut self, command: &DriveCommand, dt_s: f64) -> Result<TickRecord, RobotError> {
        check_dt(dt_s)?;
        let DriveCommand::Twist(t) = *command else {
            return Err(RobotError::UnsupportedCommand {
                drive: "DifferentialDrive",
                command: "Steer/SteerEta",
                reason: "it has no steered wheels; send DriveCommand::Twist with vy_mps = 0",
            });
        };
        t.check_finite()?;
        let (t, accel_limited) = self.limits.apply(&self.twist, &t, dt_s);
        if t.vy_mps.abs() > 1e-9 {
            return Err(RobotError::NonHolonomic {
                drive: "DifferentialDrive",
                vx_mps: t.vx_mps,
                vy_mps: t.vy_mps,
                yaw_rate_radps: t.yaw_rate_radps,
                reason: "the wheels cannot slide sideways; set vy_mps = 0",
            });
        }
        let c = &self.config;
        let half = 0.5 * c.track_m;
        let r = c.wheel_radius_m;
        let mut spins = [
            (t.vx_mps - t.yaw_rate_radps * half) / r,
            (t.vx_mps + t.yaw_rate_radps * half) / r,
        ];
        let k = desaturation(spins, c.max_speed_radps);
        spins = spins.map(|s| s * k);
        let tw = BodyTwist::new(t.vx_mps * k, 0.0, t.yaw_rate_radps * k);
        let m = c.frame_mass_kg + 2.0 * c.wheel_mass_kg;
        let i_f = c
            .frame_yaw_inertia_kgm2
            .unwrap_or(0.5 * c.frame_mass_kg * half * half);
        let i_yaw = i_f + 2.0 * c.wheel_mass_kg * half * half;
        let i_w = c
            .wheel_spin_inertia_kgm2
            .unwrap_or(0.5 * c.wheel_mass_kg * r * r);
        let fx = m * (tw.vx_mps - self.twist.vx_mps) / dt_s;
        let tz = i_yaw * (tw.yaw_rate_radps - self.twist.yaw_rate_radps) / dt_s;
        let f_left = 0.5 * fx - tz / c.track_m;
        let f_right = 0.5 * fx + tz / c.track_m;
        let mut torques = [
            r * f_left + i_w * (spins[0] - self.spins[0]) / dt_s,
            r * f_right + i_w * (spins[1] - self.spins[1]) / dt_s,
            0.0,
            0.0,
        ];
        let mut saturated = false;
        if let Some(lim) = c.max_torque_nm {
            let worst = torques[0].abs().max(torques[1].abs());
            if worst > lim {
                saturated = true;
                torques = torques.map(|x| x * lim / worst);
            }
        }
        let spins4 = [spins[0], spins[1], 0.0, 0.0];
        let posture = integrate(self.integrator, &self.posture, &tw, dt_s);
        let record = TickRecord {
            dt_s,
            posture,
            twist: tw,
            eta: None,
            icr: Icr::of_twist(&tw),
            wheel_count: 2,
            steer_angles_rad: [0.0; 4],
            wheel_speeds_radps: spins4,
            wheel_torques_nm: torques,
            effort_nm: None,
            power_w: power(&torques, &spins4),
            speed_scale: k,
            steer_rate_limited: false,
            accel_limited,
            steer_saturated: false,
            torque_saturated: saturated,
            slip_residual_mps: 0.0,
        };
        self.posture = posture;
        self.spins = spins;
        self.twist = tw;
        Ok(record)
    }
}

/// Geometry and masses of a car-like robot (front-steered, rear-driven, Ackermann).
///
/// ```
/// assert!(braitenberg_robot::CarLikeConfig::default().validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CarLikeConfig {
    /// Distance from the rear axle to the front axle \[m\].
    pub wheelbase_m: f64,
    /// Distance between left and right contact points \[m\].
    pub track_m: f64,
    /// Wheel radius \[m\].
    pub wheel_radius_m: f64,
    /// Frame mass \[kg\] (centre of mass at the middle of the wheel rectangle).
    pub frame_mass_kg: f64,
    /// Mass of each wheel \[kg\].
    pub wheel_mass_kg: f64,
    /// Frame yaw inertia about its centre \[kg m^2\]; `None` = `m_f l^2 / 2` with `l` the
    /// half diagonal.
    #[cfg_attr(feature = "serde", serde(default))]
    pub frame_yaw_inertia_kgm2: Option<f64>,
    /// Wheel spin inertia \[kg m^2\]; `None` = `m_w r^2 / 2`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub wheel_spin_inertia_kgm2: Option<f64>,
    /// Largest bicycle steer angle magnitude \[rad\], below `pi/2`.
    pub max_steer_rad: f64,
    /// Largest spin rate \[rad/s\]; `None` = unlimited.
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_speed_radps: Option<f64>,
    /// Largest drive torque \[N m\]; `None` = unlimited.
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_torque_nm: Option<f64>,
}

impl Default for CarLikeConfig {
    /// The thesis robot's footprint as a car: wheelbase 0.32 m, track 0.27 m, r = 0.2 m,
    /// 25 + 4 x 2 kg, steer up to 0.6 rad.
    fn default() -> Self {
        Self {
            wheelbase_m: 0.32,
            track_m: 0.27,
            wheel_radius_m: 0.2,
            frame_mass_kg: 25.0,
            wheel_mass_kg: 2.0,
            frame_yaw_inertia_kgm2: None,
            wheel_spin_inertia_kgm2: None,
            max_steer_rad: 0.6,
            max_speed_radps: None,
            max_torque_nm: None,
        }
    }
}

impl CarLikeConfig {
    /// Checks every field.
    ///
    /// # Errors
    /// [`RobotError::InvalidParameter`] naming the first bad field.
    ///
    /// ```
    /// let mut c = braitenberg_robot::CarLikeConfig::default();
    /// c.max_steer_rad = 2.0;
    /// assert!(c.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), RobotError> {
        check_positive("wheelbase_m", self.wheelbase_m)?;
        check_body_fields(
            self.track_m,
            self.wheel_radius_m,
            self.frame_mass_kg,
            self.wheel_mass_kg,
            self.frame_yaw_inertia_kgm2,
            self.wheel_spin_inertia_kgm2,
        )?;
        // The inner front wheel must not turn past 90 degrees: tan(d) < 2 L / T.
        let max_ok = math::atan(2.0 * self.wheelbase_m / self.track_m).min(FRAC_PI_2 - 1e-6);
        if !(self.max_steer_rad.is_finite()
            && self.max_steer_rad > 0.0
            && self.max_steer_rad < max_ok)
        {
            return Err(RobotError::InvalidParameter {
                field: "max_steer_rad",
                value: self.max_steer_rad,
                requirement: "in (0, atan(2 wheelbase / track)) so no wheel turns past 90 degrees",
            });
        }
        check_drive_limits(self.max_speed_radps, self.max_torque_nm)
    }
}

/// A car-like robot: the bicycle of figure 4-6 (Type(1,1)) with Ackermann front wheels.
/// Body origin at the rear-axle centre; wheels in table order: front left `(L, T/2)`,
/// rear left `(0, T/2)`, rear right `(0, -T/2)`, front right `(L, -T/2)`; the rear wheels
/// are driven with equal torque.
///
/// ```
/// use braitenberg_robot::{CarLike, Drive, DriveCommand};
/// let mut car = CarLike::default();
/// let rec = car.step(&DriveCommand::Steer { speed_mps: 1.0, beta_1_rad: 0.3, beta_2_rad: 0.0 }, 0.01).unwrap();
/// // yaw rate v tan(delta) / L
/// assert!((rec.twist.yaw_rate_radps - 0.3_f64.tan() / 0.32).abs() < 1e-12);
/// // inner (left) wheel steers more than outer
/// assert!(rec.steer_angles_rad[0] > 0.3 && rec.steer_angles_rad[3] < 0.3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CarLike {
    config: CarLikeConfig,
    set: WheelSet,
    mass_kg: f64,
    yaw_inertia_kgm2: f64,
    posture: Posture,
    wheels: [WheelCommand; 4],
    twist: BodyTwist,
    /// Posture integrator.
    pub integrator: Integrator,
    /// How fast the car may change its speed (none by default; its turn follows from speed
    /// and steer).
    pub limits: MotionLimits,
}

impl Default for CarLike {
    fn default() -> Self {
        Self::build(CarLikeConfig::default(), Posture::default())
    }
}

impl CarLike {
    /// A car-like robot at `posture`.
    ///
    /// # Errors
    /// [`RobotError::InvalidParameter`] for a bad configuration.
    ///
    /// ```
    /// use braitenberg_robot::{CarLike, CarLikeConfig, Posture};
    /// assert!(CarLike::new(CarLikeConfig::default(), Posture::default()).is_ok());
    /// ```
    pub fn new(config: CarLikeConfig, posture: Posture) -> Result<Self, RobotError> {
        config.validate()?;
        Ok(Self::build(config, posture))
    }

    fn build(config: CarLikeConfig, posture: Posture) -> Self {
        let (l, h) = (config.wheelbase_m, 0.5 * config.track_m);
        let r = config.wheel_radius_m;
        let i_w = config
            .wheel_spin_inertia_kgm2
            .unwrap_or(0.5 * config.wheel_mass_kg * r * r);
        // Positions relative to the centre of mass (L/2, 0): the torque computation works
        // about the centre of mass, where M is diagonal.
        let half_l = 0.5 * l;
        let set = WheelSet {
            count: 4,
            pos: [(half_l, h), (-half_l, h), (-half_l, -h), (half_l, -h)],
            radius: [r; 4],
            inv_radius: [1.0 / r; 4],
            inertia: [i_w; 4],
            driven: [false, true, true, false],
            max_torque: [config.max_torque_nm; 4],
            max_speed: [config.max_speed_radps; 4],
            steer: [SteerLimits {
                min_rad: -FRAC_PI_2,
                max_rad: FRAC_PI_2,
                max_rate_radps: None,
            }; 4],
        };
        let diag2 = half_l * half_l + h * h;
        let i_f = config
            .frame_yaw_inertia_kgm2
            .unwrap_or(0.5 * config.frame_mass_kg * diag2);
        Self {
            config,
            set,
            mass_kg: config.frame_mass_kg + 4.0 * config.wheel_mass_kg,
            yaw_inertia_kgm2: i_f + 4.0 * config.wheel_mass_kg * diag2,
            posture,
            wheels: [WheelCommand::default(); 4],
            twist: BodyTwist::ZERO,
            integrator: Integrator::default(),
            limits: MotionLimits::NONE,
        }
    }

    /// The configuration.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::CarLike::default().config().wheelbase_m, 0.32);
    /// ```
    pub fn config(&self) -> &CarLikeConfig {
        &self.config
    }

    /// Front wheel angles `(left, right)` \[rad\] for bicycle steer `delta_rad` (Ackermann):
    /// `atan(L tan d / (L -+ T/2 tan d))`.
    ///
    /// ```
    /// let (l, r) = braitenberg_robot::CarLike::default().ackermann_angles(0.0);
    /// assert_eq!((l, r), (0.0, 0.0));
    /// ```
    pub fn ackermann_angles(&self, delta_rad: f64) -> (f64, f64) {
        let (l, h) = (self.config.wheelbase_m, 0.5 * self.config.track_m);
        let t = math::tan(delta_rad);
        (math::atan2(l * t, l - h * t), math::atan2(l * t, l + h * t))
    }
}

impl Drive for CarLike {
    fn name(&self) -> &'static str {
        "CarLike"
    }
    fn posture(&self) -> Posture {
        self.posture
    }
    fn set_posture(&mut self, posture: Posture) -> Result<(), RobotError> {
        self.posture = teleported(posture)?;
        Ok(())
    }
    fn wheels(&self) -> [WheelCommand; 4] {
        self.wheels
    }

    fn step(&mut self, command: &DriveCommand, dt_s: f64) -> Result<TickRecord, RobotError> {
        check_dt(dt_s)?;
        let c = self.config;
        let (speed, delta, hold) = match *command {
            DriveCommand::Steer {
                speed_mps,
                beta_1_rad,
                ..
            } => {
                finite("speed_mps", speed_mps)?;
                finite("beta_1_rad", beta_1_rad)?;
                (speed_mps, beta_1_rad, false)
            }
            DriveCommand::SteerEta { .. } => {
                return Err(RobotError::UnsupportedCommand {
                    drive: "CarLike",
                    command: "SteerEta",
                    reason: "eta is the 4WS parametrisation; send Steer (speed, front steer) or Twist",
                });
            }
            DriveCommand::Twist(t) => {
                t.check_finite()?;
                let reject = |reason| RobotError::NonHolonomic {
                    drive: "CarLike",
                    vx_mps: t.vx_mps,
                    vy_mps: t.vy_mps,
                    yaw_rate_radps: t.yaw_rate_radps,
                    reason,
                };
                if t.vy_mps.abs() > 1e-9 {
                    return Err(reject(
                        "the rear axle cannot slide sideways; set vy_mps = 0",
                    ));
                }
                if t.vx_mps.abs() <= 1e-9 {
                    if t.yaw_rate_radps.abs() > 1e-9 {
                        return Err(reject(
                            "a car cannot turn in place; give a forward speed with the yaw rate",
                        ));
                    }
                    (0.0, 0.0, true)
                } else {
                    (
                        t.vx_mps,
                        math::atan(t.yaw_rate_radps * c.wheelbase_m / t.vx_mps),
                        false,
                    )
                }
            }
        };
        let (speed, accel_limited) = self.limits.apply_speed(self.twist.vx_mps, speed, dt_s);
        let steer_saturated = delta.abs() > c.max_steer_rad;
        let delta = delta.clamp(-c.max_steer_rad, c.max_steer_rad);
        let curvature = math::tan(delta) / c.wheelbase_m;
        // Unit twist at the rear axle, and the same motion about the centre of mass.
        let unit = BodyTwist::new(1.0, 0.0, curvature);
        let unit_cm = BodyTwist::new(1.0, 0.5 * c.wheelbase_m * curvature, curvature);
        let mut wheels = [WheelCommand::default(); 4];
        for (i, w) in wheels.iter_mut().enumerate() {
            let (x, y) = self.set.pos[i];
            let (vx, vy) = unit_cm.point_velocity(x, y);
            // |heading| < pi/2 by the max_steer_rad check, vx > 0.
            let angle = if hold {
                self.wheels[i].steer_angle_rad
            } else {
                math::atan2(vy, vx)
            };
            *w = WheelCommand::new(angle, speed * math::hypot(vx, vy) / c.wheel_radius_m);
        }
        let k = desaturation(wheels.map(|w| w.wheel_speed_radps), c.max_speed_radps);
        for w in &mut wheels {
            w.wheel_speed_radps *= k;
        }
        let tw = unit.scaled(speed * k);
        let tw_cm = unit_cm.scaled(speed * k);
        let prev_cm = [
            self.twist.vx_mps,
            self.twist.vy_mps + 0.5 * c.wheelbase_m * self.twist.yaw_rate_radps,
            self.twist.yaw_rate_radps,
        ];
        let steer = wheels.map(|w| w.steer_angle_rad);
        let dirs = steer.map(|b| {
            let (s, c) = math::sin_cos(b);
            (c, s)
        });
        let spins = wheels.map(|w| w.wheel_speed_radps);
        let spins_prev = self.wheels.map(|w| w.wheel_speed_radps);
        let motion = TickMotion {
            mass_kg: self.mass_kg,
            yaw_inertia_kgm2: self.yaw_inertia_kgm2,
            steer_dirs: &dirs,
            twist_prev: prev_cm,
            twist: [tw_cm.vx_mps, tw_cm.vy_mps, tw_cm.yaw_rate_radps],
            spins_prev: &spins_prev,
            spins: &spins,
            dt_s,
        };
        let (split, _, _) =
            tick_torques_one_dof(&self.set, &motion, TorqueDistribution::EqualMagnitude);
        let posture = integrate(self.integrator, &self.posture, &tw, dt_s);
        let record = TickRecord {
            dt_s,
            posture,
            twist: tw,
            eta: None,
            icr: Icr::of_twist(&tw),
            wheel_count: 4,
            steer_angles_rad: steer,
            wheel_speeds_radps: spins,
            wheel_torques_nm: split.torques_nm,
            effort_nm: None,
            power_w: power(&split.torques_nm, &spins),
            speed_scale: k,
            steer_rate_limited: false,
            accel_limited,
            steer_saturated,
            torque_saturated: split.saturated,
            slip_residual_mps: 0.0,
        };
        self.posture = posture;
        self.wheels = wheels;
        self.twist = tw;
        Ok(record)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn icr_of_twist_cases() {
        assert_eq!(Icr::of_twist(&BodyTwist::ZERO), Icr::Undetermined);
        assert_eq!(
            Icr::of_twist(&BodyTwist::new(0.0, 1.0, 0.0)),
            Icr::AtInfinity {
                direction_rad: core::f64::consts::FRAC_PI_2
            }
        );
        assert_eq!(
            Icr::of_twist(&BodyTwist::new(0.0, 0.0, 2.0)),
            Icr::Point { x_m: 0.0, y_m: 0.0 }
        );
    }

    #[test]
    fn car_rejects_bad_config() {
        let c = CarLikeConfig {
            wheelbase_m: f64::NAN,
            ..CarLikeConfig::default()
        };
        assert!(CarLike::new(c, Posture::default()).is_err());
        let d = DifferentialDriveConfig {
            max_torque_nm: Some(0.0),
            ..DifferentialDriveConfig::default()
        };
        assert!(DifferentialDrive::new(d, Posture::default()).is_err());
    }

    #[test]
    fn steer_eta_unsupported_on_car() {
        let mut car = CarLike::default();
        let e = car.step(
            &DriveCommand::SteerEta {
                eta_per_s: 1.0,
                beta_1_rad: 0.0,
                beta_2_rad: 0.0,
            },
            0.1,
        );
        assert!(matches!(e, Err(RobotError::UnsupportedCommand { .. })));
    }
}
