//! Geometry and mass properties of a 4-wheel-steered, 4-wheel-driven chassis.

use nalgebra::{Matrix3, Vector3};

use crate::dynamics::WheelSet;
use crate::math;
use crate::{RobotError, WheelConfig, WheelId};

/// Smallest accepted distance between two contact points \[m\].
pub const MIN_WHEEL_SEPARATION_M: f64 = 1e-6;

/// The file format of a chassis: what a TOML or JSON configuration holds.
///
/// Turn it into a [`ChassisGeometry`] with [`ChassisGeometry::new`] (deserializing a
/// `ChassisGeometry` directly does the same and rejects a bad file).
///
/// ```
/// use braitenberg_robot::{ChassisConfig, ChassisGeometry};
/// let cfg = ChassisConfig::thesis();
/// assert_eq!(cfg.frame_mass_kg, 25.0);
/// assert!(ChassisGeometry::new(cfg).is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ChassisConfig {
    /// The four wheels in table 5-1 order (front left, rear left, rear right, front right;
    /// counter-clockwise).
    pub wheels: [WheelConfig; 4],
    /// Mass `m_f` of the frame (body without wheels) \[kg\].
    pub frame_mass_kg: f64,
    /// Yaw inertia `I_f` of the frame about the body origin \[kg m^2\]; `None` means
    /// `m_f l^2 / 2` with `l` the mean mount distance (the thesis gives no value).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub frame_yaw_inertia_kgm2: Option<f64>,
}

impl ChassisConfig {
    /// The robot of thesis table 5-1: gamma = (0.69, 2.44, -2.44, -0.69) rad, l = 0.21 m,
    /// r = 0.2 m, frame 25 kg, wheels 2 kg each.
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisConfig::thesis();
    /// assert_eq!(c.wheels[1].mount_angle_rad, 2.44);
    /// ```
    pub fn thesis() -> Self {
        Self {
            wheels: [
                WheelConfig::thesis(0.69),
                WheelConfig::thesis(2.44),
                WheelConfig::thesis(-2.44),
                WheelConfig::thesis(-0.69),
            ],
            frame_mass_kg: 25.0,
            frame_yaw_inertia_kgm2: None,
        }
    }
}

impl ChassisConfig {
    /// Table 5-1's robot with the actuator limits a built one has (the thesis gives none;
    /// chosen here, documented in ARCHITECTURE.md "Physical drive"): steering motors of
    /// [`THESIS_PHYSICAL_STEER_RATE_RADPS`] and drive motors of
    /// [`THESIS_PHYSICAL_MAX_TORQUE_NM`] a wheel. Use it with
    /// [`MotionLimits::thesis_physical`](crate::MotionLimits::thesis_physical).
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisConfig::thesis_physical();
    /// assert_eq!(c.wheels[0].steer.max_rate_radps, Some(3.0));
    /// assert_eq!(c.wheels[3].max_torque_nm, Some(10.0));
    /// ```
    pub fn thesis_physical() -> Self {
        let mut c = Self::thesis();
        for w in &mut c.wheels {
            w.steer.max_rate_radps = Some(THESIS_PHYSICAL_STEER_RATE_RADPS);
            w.max_torque_nm = Some(THESIS_PHYSICAL_MAX_TORQUE_NM);
        }
        c
    }
}

/// Steering-motor rate of the physical thesis robot \[rad/s\]: a quarter turn in about half a
/// second, what the steering servos of small 4WS platforms give under load (hobby servos do
/// 5-6 rad/s unloaded; the thesis's "direct drive" steering motors are not specified).
pub const THESIS_PHYSICAL_STEER_RATE_RADPS: f64 = 3.0;

/// Drive-motor torque of the physical thesis robot \[N m\] a wheel: a small geared hub motor
/// (the 1 m/s² ramp of `MotionLimits::thesis_physical` needs 1.65 N m).
pub const THESIS_PHYSICAL_MAX_TORQUE_NM: f64 = 10.0;

impl Default for ChassisConfig {
    fn default() -> Self {
        Self::thesis()
    }
}

/// A validated 4WS4WD chassis: wheel mounts, radii, limits, masses and inertias, plus
/// quantities precomputed for the control tick.
///
/// Built only through [`ChassisGeometry::new`] (or [`ChassisGeometry::thesis`], or serde),
/// so every value inside is finite and consistent.
///
/// ```
/// use braitenberg_robot::{ChassisGeometry, WheelId};
/// let c = ChassisGeometry::thesis();
/// let (x, y) = c.wheel_position_m(WheelId::FrontLeft);
/// assert!((x - 0.21 * 0.69_f64.cos()).abs() < 1e-15 && y > 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "ChassisConfig", into = "ChassisConfig")
)]
pub struct ChassisGeometry {
    config: ChassisConfig,
    pub(crate) set: WheelSet,
    /// `(A^T A)^-1` of the 8x3 least-squares problem of forward kinematics.
    pub(crate) fk_inverse: Matrix3<f64>,
    frame_yaw_inertia_kgm2: f64,
    reference_length_m: f64,
    /// Distance between wheels 1 and 2 \[m\].
    pub(crate) pair_scale_m: f64,
    total_mass_kg: f64,
    yaw_inertia_kgm2: f64,
}

impl Default for ChassisGeometry {
    fn default() -> Self {
        Self::thesis()
    }
}

impl TryFrom<ChassisConfig> for ChassisGeometry {
    type Error = RobotError;
    fn try_from(config: ChassisConfig) -> Result<Self, RobotError> {
        Self::new(config)
    }
}

impl From<ChassisGeometry> for ChassisConfig {
    fn from(c: ChassisGeometry) -> Self {
        c.config
    }
}

impl ChassisGeometry {
    /// Validates a configuration and precomputes what the control tick needs.
    ///
    /// # Errors
    /// - [`RobotError::InvalidWheel`] for a bad wheel field (zero radius, NaN, ...);
    /// - [`RobotError::InvalidParameter`] for a bad frame mass or inertia;
    /// - [`RobotError::CoincidentWheels`] when two contact points are closer than
    ///   [`MIN_WHEEL_SEPARATION_M`].
    ///
    /// ```
    /// use braitenberg_robot::{ChassisConfig, ChassisGeometry, RobotError};
    /// let mut cfg = ChassisConfig::thesis();
    /// cfg.wheels[3] = cfg.wheels[0];
    /// assert!(matches!(ChassisGeometry::new(cfg), Err(RobotError::CoincidentWheels { .. })));
    /// ```
    pub fn new(config: ChassisConfig) -> Result<Self, RobotError> {
        for (w, id) in config.wheels.iter().zip(WheelId::ALL) {
            w.validate(id)?;
        }
        crate::error::check_positive("frame_mass_kg", config.frame_mass_kg)?;
        if let Some(i) = config.frame_yaw_inertia_kgm2
            && !(i.is_finite() && i > 0.0)
        {
            return Err(RobotError::InvalidParameter {
                field: "frame_yaw_inertia_kgm2",
                value: i,
                requirement: "finite and > 0 (or absent for m_f l^2 / 2)",
            });
        }
        if !config.wheels.iter().any(|w| w.driven) {
            return Err(RobotError::InvalidParameter {
                field: "wheels[..].driven",
                value: 0.0,
                requirement: "at least one driven wheel (with none, no torque moves the robot)",
            });
        }
        for a in 0..4 {
            for b in (a + 1)..4 {
                let (xa, ya) = config.wheels[a].position_m();
                let (xb, yb) = config.wheels[b].position_m();
                let d = math::hypot(xa - xb, ya - yb);
                if d < MIN_WHEEL_SEPARATION_M {
                    return Err(RobotError::CoincidentWheels {
                        first: WheelId::ALL[a],
                        second: WheelId::ALL[b],
                        distance_m: d,
                        min_distance_m: MIN_WHEEL_SEPARATION_M,
                    });
                }
            }
        }
        Ok(Self::build(&config))
    }

    /// Derived data; `config` must be valid.
    fn build(config: &ChassisConfig) -> Self {
        let config = *config;
        let set = WheelSet::from_configs(&config.wheels);
        let mut ata = Matrix3::zeros();
        for &(x, y) in &set.pos {
            // Rows [1 0 -y] and [0 1 x] of A.
            ata[(0, 0)] += 1.0;
            ata[(1, 1)] += 1.0;
            ata[(0, 2)] -= y;
            ata[(2, 0)] -= y;
            ata[(1, 2)] += x;
            ata[(2, 1)] += x;
            ata[(2, 2)] += x * x + y * y;
        }
        // Invertible: det = n^2 * sum |p_i - mean|^2 > 0 since the wheels are distinct.
        let fk_inverse = ata.try_inverse().unwrap_or_else(Matrix3::zeros);
        let reference_length_m = config
            .wheels
            .iter()
            .map(|w| w.mount_distance_m)
            .sum::<f64>()
            / 4.0;
        let frame_yaw_inertia_kgm2 = config
            .frame_yaw_inertia_kgm2
            .unwrap_or(0.5 * config.frame_mass_kg * reference_length_m * reference_length_m);
        let (x1, y1) = set.pos[0];
        let (x2, y2) = set.pos[1];
        let total_mass_kg =
            config.frame_mass_kg + config.wheels.iter().map(|w| w.mass_kg).sum::<f64>();
        let yaw_inertia_kgm2 = frame_yaw_inertia_kgm2
            + config
                .wheels
                .iter()
                .map(|w| w.mass_kg * w.mount_distance_m * w.mount_distance_m)
                .sum::<f64>();
        Self {
            config,
            set,
            fk_inverse,
            frame_yaw_inertia_kgm2,
            reference_length_m,
            pair_scale_m: math::hypot(x1 - x2, y1 - y2),
            total_mass_kg,
            yaw_inertia_kgm2,
        }
    }

    /// The thesis robot of table 5-1 (see [`ChassisConfig::thesis`]).
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// assert_eq!(c.total_mass_kg(), 33.0);
    /// ```
    pub fn thesis() -> Self {
        Self::build(&ChassisConfig::thesis())
    }

    /// The configuration this chassis was built from.
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// assert_eq!(c.config().frame_mass_kg, 25.0);
    /// ```
    pub fn config(&self) -> &ChassisConfig {
        &self.config
    }

    /// The configuration of one wheel.
    ///
    /// ```
    /// use braitenberg_robot::{ChassisGeometry, WheelId};
    /// assert_eq!(ChassisGeometry::thesis().wheel(WheelId::RearRight).mount_angle_rad, -2.44);
    /// ```
    pub fn wheel(&self, id: WheelId) -> &WheelConfig {
        &self.config.wheels[id.index()]
    }

    /// Body-frame position of a wheel's contact point \[m\].
    ///
    /// ```
    /// use braitenberg_robot::{ChassisGeometry, WheelId};
    /// let (_, y) = ChassisGeometry::thesis().wheel_position_m(WheelId::RearRight);
    /// assert!(y < 0.0);
    /// ```
    pub fn wheel_position_m(&self, id: WheelId) -> (f64, f64) {
        self.set.pos[id.index()]
    }

    /// Mean mount distance `l` \[m\] (0.21 m for the thesis robot); the length that turns a
    /// yaw rate into a wheel speed in the docs and in default inertias.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::ChassisGeometry::thesis().reference_length_m(), 0.21);
    /// ```
    pub fn reference_length_m(&self) -> f64 {
        self.reference_length_m
    }

    /// Frame mass plus the four wheel masses \[kg\].
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::ChassisGeometry::thesis().total_mass_kg(), 25.0 + 4.0 * 2.0);
    /// ```
    #[inline]
    pub fn total_mass_kg(&self) -> f64 {
        self.total_mass_kg
    }

    /// Frame yaw inertia `I_f` \[kg m^2\] (configured, or `m_f l^2 / 2`).
    ///
    /// ```
    /// let i = braitenberg_robot::ChassisGeometry::thesis().frame_yaw_inertia_kgm2();
    /// assert!((i - 25.0 * 0.21 * 0.21 / 2.0).abs() < 1e-12);
    /// ```
    pub fn frame_yaw_inertia_kgm2(&self) -> f64 {
        self.frame_yaw_inertia_kgm2
    }

    /// Total yaw inertia about the body origin, `I_f + sum m_w l_i^2` \[kg m^2\]
    /// (the (3,3) entry of equation 4.12).
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// assert!((c.yaw_inertia_kgm2() - (0.55125 + 4.0 * 2.0 * 0.0441)).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn yaw_inertia_kgm2(&self) -> f64 {
        self.yaw_inertia_kgm2
    }

    /// The mass matrix `M` of equation 4.12 (frame symmetric about x and y), with the wheel
    /// masses summed per wheel so unequal wheels are allowed \[kg, kg, kg m^2\].
    ///
    /// ```
    /// let m = braitenberg_robot::ChassisGeometry::thesis().mass_matrix();
    /// assert_eq!(m[(0, 0)], 33.0);
    /// assert_eq!(m[(0, 2)], 0.0);
    /// ```
    pub fn mass_matrix(&self) -> Matrix3<f64> {
        let m = self.total_mass_kg();
        Matrix3::from_diagonal(&Vector3::new(m, m, self.yaw_inertia_kgm2()))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn thesis_needs_no_validation_but_passes_it() {
        assert_eq!(
            ChassisGeometry::new(ChassisConfig::thesis()),
            Ok(ChassisGeometry::thesis())
        );
    }

    #[test]
    fn fk_matrix_is_the_inverse_of_the_normal_matrix() {
        let c = ChassisGeometry::thesis();
        let mut ata = Matrix3::zeros();
        for &(x, y) in &c.set.pos {
            let a = nalgebra::Matrix2x3::new(1.0, 0.0, -y, 0.0, 1.0, x);
            ata += a.transpose() * a;
        }
        assert!((ata * c.fk_inverse - Matrix3::identity()).amax() < 1e-12);
    }

    #[test]
    fn configured_inertia_overrides_default() {
        let mut cfg = ChassisConfig::thesis();
        cfg.frame_yaw_inertia_kgm2 = Some(2.0);
        let c = ChassisGeometry::new(cfg).unwrap();
        assert_eq!(c.frame_yaw_inertia_kgm2(), 2.0);
        cfg.frame_yaw_inertia_kgm2 = Some(-1.0);
        assert!(ChassisGeometry::new(cfg).is_err());
    }
}
