//! The posture of the robot in the world frame (thesis section 4.1.1).

use core::f64::consts::PI;

use nalgebra::{Isometry2, Matrix3, Translation2, UnitComplex, Vector3};

use crate::BodyTwist;
use crate::math;

/// Wraps an angle into `[-pi, pi)` \[rad\].
///
/// Uses `rem_euclid`, so wrapping an already wrapped angle returns it unchanged and repeated
/// wrapping does not drift.
///
/// ```
/// use braitenberg_robot::wrap_angle;
/// assert!((wrap_angle(3.0 * std::f64::consts::PI) + std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(wrap_angle(0.5), 0.5);
/// ```
#[inline]
pub fn wrap_angle(angle_rad: f64) -> f64 {
    // Fast paths for the common case of at most one turn off (no fmod).
    let w = if (-PI..PI).contains(&angle_rad) {
        angle_rad
    } else if (PI..3.0 * PI).contains(&angle_rad) {
        angle_rad - 2.0 * PI
    } else if (-3.0 * PI..-PI).contains(&angle_rad) {
        angle_rad + 2.0 * PI
    } else {
        math::rem_euclid(angle_rad + PI, 2.0 * PI) - PI
    };
    if w < -PI {
        return -PI;
    }
    // rem_euclid can return exactly 2 pi for tiny negative inputs; keep the half-open range.
    if w >= PI { w - 2.0 * PI } else { w }
}

/// Position and heading of the body frame in the world frame (thesis equation 4.1,
/// `xi = [X Y theta]^T`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Posture {
    /// World x of the body origin \[m\].
    pub x_m: f64,
    /// World y of the body origin \[m\].
    pub y_m: f64,
    /// Heading of the body x axis, counter-clockwise from world x \[rad\].
    pub heading_rad: f64,
}

impl Posture {
    /// A posture from its three coordinates.
    ///
    /// ```
    /// let p = braitenberg_robot::Posture::new(1.0, 2.0, 0.5);
    /// assert_eq!(p.heading_rad, 0.5);
    /// ```
    pub const fn new(x_m: f64, y_m: f64, heading_rad: f64) -> Self {
        Self {
            x_m,
            y_m,
            heading_rad,
        }
    }

    /// The column `(X, Y, theta)` of equation 4.1.
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::Posture::new(1.0, 2.0, 3.0).to_vector().x, 1.0);
    /// ```
    pub fn to_vector(&self) -> Vector3<f64> {
        Vector3::new(self.x_m, self.y_m, self.heading_rad)
    }

    /// The rotation matrix `R(theta)` of equation 4.2, mapping world-frame rates to body-frame
    /// rates: `twist_body = R(theta) xi_dot`.
    ///
    /// The thesis prints a 0 in the lower-right corner; it must be 1, otherwise `R` is singular
    /// and the yaw rate would be lost.
    ///
    /// ```
    /// let r = braitenberg_robot::Posture::new(0.0, 0.0, 0.3).rotation_matrix();
    /// assert_eq!(r[(2, 2)], 1.0);
    /// assert!((r * r.transpose() - nalgebra::Matrix3::identity()).norm() < 1e-15);
    /// ```
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        let (s, c) = math::sin_cos(self.heading_rad);
        Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
    }

    /// The posture rate `xi_dot = R(theta)^T twist` of equation 4.11 \[m/s, m/s, rad/s\].
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, Posture};
    /// // Heading +90 degrees, driving forward at 1 m/s moves along world +y.
    /// let rate = Posture::new(0.0, 0.0, std::f64::consts::FRAC_PI_2)
    ///     .world_rate(&BodyTwist::new(1.0, 0.0, 0.0));
    /// assert!(rate.x.abs() < 1e-15 && (rate.y - 1.0).abs() < 1e-15);
    /// ```
    pub fn world_rate(&self, twist: &BodyTwist) -> Vector3<f64> {
        let (s, c) = math::sin_cos(self.heading_rad);
        Vector3::new(
            c * twist.vx_mps - s * twist.vy_mps,
            s * twist.vx_mps + c * twist.vy_mps,
            twist.yaw_rate_radps,
        )
    }

    /// The same posture with its heading wrapped into `[-pi, pi)`.
    ///
    /// ```
    /// let p = braitenberg_robot::Posture::new(0.0, 0.0, 7.0).wrapped();
    /// assert!((p.heading_rad - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-12);
    /// ```
    pub fn wrapped(&self) -> Self {
        Self::new(self.x_m, self.y_m, wrap_angle(self.heading_rad))
    }

    /// The body pose as an nalgebra isometry (body to world).
    ///
    /// ```
    /// let iso = braitenberg_robot::Posture::new(1.0, 2.0, 0.0).to_isometry();
    /// assert_eq!(iso.translation.vector.x, 1.0);
    /// ```
    pub fn to_isometry(&self) -> Isometry2<f64> {
        // What `Isometry2::new` computes, with this crate's sin/cos (nalgebra's own maths
        // follows nalgebra's features, not the `libm` feature of this crate).
        let (s, c) = math::sin_cos(self.heading_rad);
        Isometry2::from_parts(
            Translation2::new(self.x_m, self.y_m),
            UnitComplex::from_cos_sin_unchecked(c, s),
        )
    }

    /// The posture of a body-to-world isometry (heading in `(-pi, pi]`).
    ///
    /// ```
    /// use braitenberg_robot::Posture;
    /// let p = Posture::new(1.0, 2.0, 0.5);
    /// let q = Posture::from_isometry(&p.to_isometry());
    /// assert!((q.heading_rad - 0.5).abs() < 1e-15);
    /// ```
    pub fn from_isometry(iso: &Isometry2<f64>) -> Self {
        Self::new(
            iso.translation.vector.x,
            iso.translation.vector.y,
            math::atan2(iso.rotation.im, iso.rotation.re),
        )
    }

    /// A world point expressed in the body frame \[m\].
    ///
    /// ```
    /// use braitenberg_robot::Posture;
    /// let (x, y) = Posture::new(1.0, 0.0, std::f64::consts::FRAC_PI_2).world_to_body(1.0, 1.0);
    /// assert!((x - 1.0).abs() < 1e-12 && y.abs() < 1e-12);
    /// ```
    pub fn world_to_body(&self, x_world_m: f64, y_world_m: f64) -> (f64, f64) {
        let (s, c) = math::sin_cos(self.heading_rad);
        let dx = x_world_m - self.x_m;
        let dy = y_world_m - self.y_m;
        (c * dx + s * dy, -s * dx + c * dy)
    }

    /// Whether all three coordinates are finite.
    ///
    /// ```
    /// assert!(braitenberg_robot::Posture::default().is_finite());
    /// ```
    pub fn is_finite(&self) -> bool {
        self.x_m.is_finite() && self.y_m.is_finite() && self.heading_rad.is_finite()
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn wrap_is_idempotent_and_half_open() {
        for k in -50..50 {
            let a = f64::from(k) * 0.37;
            let w = wrap_angle(a);
            assert!((-PI..PI).contains(&w));
            assert_eq!(wrap_angle(w), w);
            assert!(
                ((a - w) / (2.0 * PI)).fract().abs() < 1e-9
                    || ((a - w) / (2.0 * PI)).fract().abs() > 1.0 - 1e-9
            );
        }
        assert_eq!(wrap_angle(PI), -PI);
        assert_eq!(wrap_angle(-PI), -PI);
    }

    #[test]
    fn world_rate_is_rotation_transpose() {
        let p = Posture::new(0.0, 0.0, 1.1);
        let t = BodyTwist::new(0.3, -0.7, 0.2);
        let a = p.world_rate(&t);
        let b = p.rotation_matrix().transpose() * t.to_vector();
        assert!((a - b).norm() < 1e-15);
    }
}
