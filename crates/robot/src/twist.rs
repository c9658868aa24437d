//! The velocity of the body, expressed in the body frame.

use nalgebra::Vector3;

/// Velocity of the body frame, expressed in the body frame (x forward, y left).
///
/// This is the thesis's `R(theta) xi_dot` (equation 4.11: `xi_dot = R(theta)^T Sigma eta`, so
/// the twist of a 4WS robot is `Sigma(beta_c) eta`).
///
/// ```
/// use braitenberg_robot::BodyTwist;
/// let t = BodyTwist::new(1.0, 0.5, 0.25);
/// assert_eq!(t.to_vector().z, 0.25);
/// assert_eq!(BodyTwist::from_vector(&t.to_vector()), t);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BodyTwist {
    /// Forward speed of the body origin along body x \[m/s\].
    pub vx_mps: f64,
    /// Lateral speed of the body origin along body y (left) \[m/s\].
    pub vy_mps: f64,
    /// Yaw rate, counter-clockwise positive \[rad/s\].
    pub yaw_rate_radps: f64,
}

impl BodyTwist {
    /// The zero twist (robot at rest).
    pub const ZERO: Self = Self::new(0.0, 0.0, 0.0);

    /// A twist from its components \[m/s, m/s, rad/s\].
    ///
    /// ```
    /// let t = braitenberg_robot::BodyTwist::new(1.0, 0.0, 0.0);
    /// assert_eq!(t.vx_mps, 1.0);
    /// ```
    pub const fn new(vx_mps: f64, vy_mps: f64, yaw_rate_radps: f64) -> Self {
        Self {
            vx_mps,
            vy_mps,
            yaw_rate_radps,
        }
    }

    /// As the column `(vx, vy, yaw rate)` used by the matrices of chapter 4.
    ///
    /// ```
    /// let v = braitenberg_robot::BodyTwist::new(1.0, 2.0, 3.0).to_vector();
    /// assert_eq!(v.y, 2.0);
    /// ```
    pub fn to_vector(&self) -> Vector3<f64> {
        Vector3::new(self.vx_mps, self.vy_mps, self.yaw_rate_radps)
    }

    /// From the column `(vx, vy, yaw rate)`.
    ///
    /// ```
    /// let t = braitenberg_robot::BodyTwist::from_vector(&nalgebra::Vector3::new(1.0, 2.0, 3.0));
    /// assert_eq!(t.yaw_rate_radps, 3.0);
    /// ```
    pub fn from_vector(v: &Vector3<f64>) -> Self {
        Self::new(v.x, v.y, v.z)
    }

    /// The twist multiplied by `k`.
    ///
    /// ```
    /// let t = braitenberg_robot::BodyTwist::new(1.0, 2.0, 3.0).scaled(2.0);
    /// assert_eq!(t.vy_mps, 4.0);
    /// ```
    #[inline]
    pub fn scaled(&self, k: f64) -> Self {
        Self::new(self.vx_mps * k, self.vy_mps * k, self.yaw_rate_radps * k)
    }

    /// Velocity of a body point `(x_m, y_m)`, in the body frame \[m/s\]:
    /// `(vx - yaw_rate * y, vy + yaw_rate * x)`.
    ///
    /// ```
    /// // Turning in place at 1 rad/s, the point 1 m ahead moves left at 1 m/s.
    /// let v = braitenberg_robot::BodyTwist::new(0.0, 0.0, 1.0).point_velocity(1.0, 0.0);
    /// assert_eq!(v, (0.0, 1.0));
    /// ```
    #[inline]
    pub fn point_velocity(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        (
            self.vx_mps - self.yaw_rate_radps * y_m,
            self.vy_mps + self.yaw_rate_radps * x_m,
        )
    }

    /// Whether all three components are finite.
    ///
    /// ```
    /// assert!(!braitenberg_robot::BodyTwist::new(f64::NAN, 0.0, 0.0).is_finite());
    /// ```
    pub fn is_finite(&self) -> bool {
        self.vx_mps.is_finite() && self.vy_mps.is_finite() && self.yaw_rate_radps.is_finite()
    }

    /// `Ok(())` if every component is finite and within
    /// [`MAX_INPUT_MAGNITUDE`](crate::MAX_INPUT_MAGNITUDE), else the error naming it
    /// (`twist.vx_mps`, ...).
    ///
    /// # Errors
    /// [`RobotError::NonFinite`](crate::RobotError::NonFinite),
    /// [`RobotError::OutOfRange`](crate::RobotError::OutOfRange).
    #[inline]
    pub fn check_finite(&self) -> Result<(), crate::RobotError> {
        crate::error::finite("twist.vx_mps", self.vx_mps)?;
        crate::error::finite("twist.vy_mps", self.vy_mps)?;
        crate::error::finite("twist.yaw_rate_radps", self.yaw_rate_radps)
    }
}
