//! Wheels: identity, configuration, command and limits.

use core::f64::consts::PI;

use crate::RobotError;
use crate::math;

/// A wheel of a 4-wheel robot, in the order of thesis table 5-1 (counter-clockwise from the
/// front left when seen from above).
///
/// ```
/// use braitenberg_robot::WheelId;
/// assert_eq!(WheelId::RearRight.index(), 2);
/// assert_eq!(WheelId::ALL[3], WheelId::FrontRight);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum WheelId {
    /// Wheel 1 of the thesis (gamma = 0.69 rad).
    FrontLeft = 0,
    /// Wheel 2 of the thesis (gamma = 2.44 rad).
    RearLeft = 1,
    /// Wheel 3 of the thesis (gamma = -2.44 rad).
    RearRight = 2,
    /// Wheel 4 of the thesis (gamma = -0.69 rad).
    FrontRight = 3,
}

impl WheelId {
    /// All four wheels in table 5-1 order (thesis wheels 1, 2, 3, 4).
    pub const ALL: [Self; 4] = [
        Self::FrontLeft,
        Self::RearLeft,
        Self::RearRight,
        Self::FrontRight,
    ];

    /// Zero-based index (thesis wheel number minus one).
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::WheelId::FrontLeft.index(), 0);
    /// ```
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Limits of a wheel's steering joint.
///
/// ```
/// let s = braitenberg_robot::SteerLimits::default();
/// assert!(s.contains(1.0));
/// assert!(s.max_rate_radps.is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SteerLimits {
    /// Smallest steer angle \[rad\]. Default `-pi`.
    pub min_rad: f64,
    /// Largest steer angle \[rad\]. Default `pi`.
    pub max_rad: f64,
    /// Largest steer rate \[rad/s\]; `None` (default) is unlimited, as in the thesis.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub max_rate_radps: Option<f64>,
}

impl Default for SteerLimits {
    fn default() -> Self {
        Self {
            min_rad: -PI,
            max_rad: PI,
            max_rate_radps: None,
        }
    }
}

impl SteerLimits {
    /// Whether `angle_rad` lies within `[min_rad, max_rad]` (with 1e-12 rad slack).
    ///
    /// ```
    /// let s = braitenberg_robot::SteerLimits { min_rad: -1.0, max_rad: 1.0, max_rate_radps: None };
    /// assert!(!s.contains(1.5));
    /// ```
    pub fn contains(&self, angle_rad: f64) -> bool {
        angle_rad >= self.min_rad - 1e-12 && angle_rad <= self.max_rad + 1e-12
    }
}

/// One wheel of a chassis: mount, radius, limits and mass properties.
///
/// The mount is polar in the body frame: the contact point is at
/// `(l cos(gamma), l sin(gamma))` (thesis figure 4-2 and table 5-1).
///
/// ```
/// use braitenberg_robot::WheelConfig;
/// let w = WheelConfig::thesis(0.69);
/// assert_eq!(w.radius_m, 0.2);
/// assert!((w.spin_inertia() - 0.04).abs() < 1e-15); // m r^2 / 2 = 2 * 0.04 / 2
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WheelConfig {
    /// Distance `l_i` of the steering axis from the body origin \[m\].
    pub mount_distance_m: f64,
    /// Angle `gamma_i` of the mount, counter-clockwise from body x \[rad\].
    pub mount_angle_rad: f64,
    /// Wheel radius `r_i` \[m\].
    pub radius_m: f64,
    /// Mass `m_w` of the wheel assembly \[kg\].
    pub mass_kg: f64,
    /// Spin inertia `I_w` about the axle \[kg m^2\]; `None` means the disc value `m r^2 / 2`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub spin_inertia_kgm2: Option<f64>,
    /// Steering joint limits.
    #[cfg_attr(feature = "serde", serde(default))]
    pub steer: SteerLimits,
    /// Largest spin rate magnitude \[rad/s\]; `None` is unlimited. Inverse kinematics
    /// desaturates (scales all wheels alike, keeping the ICR) to respect it.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub max_speed_radps: Option<f64>,
    /// Largest drive torque magnitude \[N m\]; `None` is unlimited. Torques beyond it are
    /// saturated (and flagged in the tick record).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub max_torque_nm: Option<f64>,
    /// Whether the wheel is driven (receives a torque). Default `true`.
    #[cfg_attr(feature = "serde", serde(default = "default_true"))]
    pub driven: bool,
}

#[cfg(feature = "serde")]
const fn default_true() -> bool {
    true
}

impl WheelConfig {
    /// A wheel of the thesis robot (table 5-1: l = 0.21 m, r = 0.2 m, m = 2 kg) at mount
    /// angle `gamma_rad`, with default limits.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::WheelConfig::thesis(2.44).mount_distance_m, 0.21);
    /// ```
    pub fn thesis(gamma_rad: f64) -> Self {
        Self {
            mount_distance_m: 0.21,
            mount_angle_rad: gamma_rad,
            radius_m: 0.2,
            mass_kg: 2.0,
            spin_inertia_kgm2: None,
            steer: SteerLimits::default(),
            max_speed_radps: None,
            max_torque_nm: None,
            driven: true,
        }
    }

    /// Body-frame position of the contact point `(l cos gamma, l sin gamma)` \[m\].
    ///
    /// ```
    /// let (x, y) = braitenberg_robot::WheelConfig::thesis(0.0).position_m();
    /// assert_eq!((x, y), (0.21, 0.0));
    /// ```
    pub fn position_m(&self) -> (f64, f64) {
        let (s, c) = math::sin_cos(self.mount_angle_rad);
        (self.mount_distance_m * c, self.mount_distance_m * s)
    }

    /// Spin inertia `I_w` \[kg m^2\]: the configured value or `m r^2 / 2`.
    ///
    /// ```
    /// let mut w = braitenberg_robot::WheelConfig::thesis(0.0);
    /// w.spin_inertia_kgm2 = Some(0.1);
    /// assert_eq!(w.spin_inertia(), 0.1);
    /// ```
    pub fn spin_inertia(&self) -> f64 {
        self.spin_inertia_kgm2
            .unwrap_or(0.5 * self.mass_kg * self.radius_m * self.radius_m)
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`RobotError::InvalidWheel`] naming the first bad field.
    ///
    /// ```
    /// use braitenberg_robot::{WheelConfig, WheelId};
    /// let mut w = WheelConfig::thesis(0.0);
    /// w.radius_m = 0.0;
    /// assert!(w.validate(WheelId::FrontLeft).is_err());
    /// ```
    pub fn validate(&self, wheel: WheelId) -> Result<(), RobotError> {
        let bad = |field, value, requirement| {
            Err(RobotError::InvalidWheel {
                wheel,
                field,
                value,
                requirement,
            })
        };
        if !(self.mount_distance_m.is_finite() && self.mount_distance_m >= 0.0) {
            return bad("mount_distance_m", self.mount_distance_m, "finite and >= 0");
        }
        if !self.mount_angle_rad.is_finite() {
            return bad("mount_angle_rad", self.mount_angle_rad, "finite");
        }
        if !(self.radius_m.is_finite() && self.radius_m > 0.0) {
            return bad("radius_m", self.radius_m, "finite and > 0");
        }
        if !(self.mass_kg.is_finite() && self.mass_kg >= 0.0) {
            return bad("mass_kg", self.mass_kg, "finite and >= 0");
        }
        if let Some(i) = self.spin_inertia_kgm2
            && !(i.is_finite() && i >= 0.0)
        {
            return bad("spin_inertia_kgm2", i, "finite and >= 0");
        }
        if !self.steer.min_rad.is_finite() {
            return bad("steer.min_rad", self.steer.min_rad, "finite");
        }
        if !(self.steer.max_rad.is_finite() && self.steer.max_rad > self.steer.min_rad) {
            return bad(
                "steer.max_rad",
                self.steer.max_rad,
                "finite and > steer.min_rad",
            );
        }
        if let Some(v) = self.steer.max_rate_radps
            && !(v.is_finite() && v > 0.0)
        {
            return bad("steer.max_rate_radps", v, "finite and > 0 (or absent)");
        }
        if let Some(v) = self.max_speed_radps
            && !(v.is_finite() && v > 0.0)
        {
            return bad("max_speed_radps", v, "finite and > 0 (or absent)");
        }
        if let Some(v) = self.max_torque_nm
            && !(v.is_finite() && v > 0.0)
        {
            return bad("max_torque_nm", v, "finite and > 0 (or absent)");
        }
        Ok(())
    }
}

/// What a wheel is told to do (or, measured, what it does).
///
/// ```
/// let c = braitenberg_robot::WheelCommand::new(0.5, 10.0);
/// assert_eq!(c.steer_angle_rad, 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WheelCommand {
    /// Heading `beta_i` of the wheel's rolling direction in the body frame \[rad\].
    pub steer_angle_rad: f64,
    /// Spin rate `phi_dot_i`, positive when rolling forward along `beta_i` \[rad/s\].
    pub wheel_speed_radps: f64,
}

impl WheelCommand {
    /// A command from its steer angle \[rad\] and spin rate \[rad/s\].
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::WheelCommand::new(0.0, 1.0).wheel_speed_radps, 1.0);
    /// ```
    pub const fn new(steer_angle_rad: f64, wheel_speed_radps: f64) -> Self {
        Self {
            steer_angle_rad,
            wheel_speed_radps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Breaker = fn(&mut WheelConfig);

    #[test]
    fn validation_names_each_bad_field() {
        let id = WheelId::RearLeft;
        let cases: [(Breaker, &str); 6] = [
            (|w| w.mount_distance_m = -1.0, "mount_distance_m"),
            (|w| w.mass_kg = f64::NAN, "mass_kg"),
            (|w| w.spin_inertia_kgm2 = Some(-1.0), "spin_inertia_kgm2"),
            (
                |w| w.steer.max_rate_radps = Some(0.0),
                "steer.max_rate_radps",
            ),
            (
                |w| w.max_speed_radps = Some(f64::INFINITY),
                "max_speed_radps",
            ),
            (|w| w.max_torque_nm = Some(-2.0), "max_torque_nm"),
        ];
        for (break_it, name) in cases {
            let mut w = WheelConfig::thesis(1.0);
            break_it(&mut w);
            let Err(RobotError::InvalidWheel { wheel, field, .. }) = w.validate(id) else {
                panic!("{name} accepted");
            };
            assert_eq!((wheel, field), (id, name));
        }
    }

    #[test]
    fn ids_follow_table_order() {
        for (i, id) in WheelId::ALL.iter().enumerate() {
            assert_eq!(id.index(), i);
        }
    }
}
