//! Integration of the posture rate `xi_dot = R(theta)^T nu` (equation 4.11).

use crate::math;
use crate::{BodyTwist, Posture, RobotError, wrap_angle};

/// Which integrator a drive uses for the posture.
///
/// ```
/// assert_eq!(braitenberg_robot::Integrator::default(), braitenberg_robot::Integrator::ExactArc);
/// ```
///
/// With the `serde` feature a value is its `snake_case` name, `"exact_arc"` or `"rk4"` (the
/// names the Python bindings take):
///
/// ```
/// # #[cfg(feature = "serde")]
/// assert_eq!(serde_json::to_string(&braitenberg_robot::Integrator::Rk4).unwrap(), "\"rk4\"");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Integrator {
    /// The exact solution for a twist constant over the step (an arc of a circle, or a line).
    #[default]
    ExactArc,
    /// Classic fourth-order Runge-Kutta with the twist held over the step.
    Rk4,
}

/// Exact posture after `dt_s` at a constant body twist: the robot follows an arc about the
/// ICR (a straight line when the yaw rate is zero). Heading wrapped into `[-pi, pi)`.
///
/// # Errors
/// [`RobotError::InvalidTimeStep`] or [`RobotError::NonFinite`] for bad inputs.
///
/// ```
/// use braitenberg_robot::{integrate_arc, BodyTwist, Posture};
/// use std::f64::consts::PI;
/// // Half a turn at 1 m/s on a 1 m radius ends 2 m to the left, facing back.
/// let p = integrate_arc(&Posture::default(), &BodyTwist::new(1.0, 0.0, 1.0), PI).unwrap();
/// assert!(p.x_m.abs() < 1e-12 && (p.y_m - 2.0).abs() < 1e-12);
/// assert!((p.heading_rad.abs() - PI).abs() < 1e-12);
/// ```
pub fn integrate_arc(
    posture: &Posture,
    twist: &BodyTwist,
    dt_s: f64,
) -> Result<Posture, RobotError> {
    crate::error::check_dt(dt_s)?;
    twist.check_finite()?;
    Ok(arc(posture, twist, dt_s))
}

#[inline]
pub(crate) fn arc(posture: &Posture, twist: &BodyTwist, dt_s: f64) -> Posture {
    let dth = twist.yaw_rate_radps * dt_s;
    // Body-frame displacement of the SE(2) exponential, with series near dth = 0.
    let (a, b) = if dth.abs() < 0.05 {
        // sin(t)/t and (1 - cos t)/t by Taylor series; the first omitted terms are below
        // 0.05^10 / 10! = 3e-20, so this is exact in f64 and cheaper than sin/cos.
        let t2 = dth * dth;
        let a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)));
        let b = dth / 2.0
            * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0))));
        (a, b)
    } else {
        (math::sin(dth) / dth, (1.0 - math::cos(dth)) / dth)
    };
    let dx = (a * twist.vx_mps - b * twist.vy_mps) * dt_s;
    let dy = (b * twist.vx_mps + a * twist.vy_mps) * dt_s;
    let (s, c) = math::sin_cos(posture.heading_rad);
    Posture::new(
        posture.x_m + c * dx - s * dy,
        posture.y_m + s * dx + c * dy,
        wrap_angle(posture.heading_rad + dth),
    )
}

/// One RK4 step of `xi_dot = R(theta)^T nu(t, xi)`, where `twist_at(t_s, posture)` gives the
/// body twist at time `t_s` in `[0, dt_s]` into the step. Heading wrapped into `[-pi, pi)`.
///
/// # Errors
/// [`RobotError::InvalidTimeStep`] for a bad `dt_s`, [`RobotError::NonFinite`] if the twist
/// function returns a non-finite value.
///
/// ```
/// use braitenberg_robot::{integrate_rk4, BodyTwist, Posture};
/// let p = integrate_rk4(&Posture::default(), 1.0, |_, _| BodyTwist::new(1.0, 0.0, 0.0)).unwrap();
/// assert!((p.x_m - 1.0).abs() < 1e-15);
/// ```
pub fn integrate_rk4(
    posture: &Posture,
    dt_s: f64,
    mut twist_at: impl FnMut(f64, &Posture) -> BodyTwist,
) -> Result<Posture, RobotError> {
    crate::error::check_dt(dt_s)?;
    let mut f = |t: f64, p: &Posture| {
        let tw = twist_at(t, p);
        tw.check_finite().map(|()| p.world_rate(&tw))
    };
    let add = |p: &Posture, k: &nalgebra::Vector3<f64>, h: f64| {
        Posture::new(p.x_m + h * k.x, p.y_m + h * k.y, p.heading_rad + h * k.z)
    };
    let k1 = f(0.0, posture)?;
    let k2 = f(0.5 * dt_s, &add(posture, &k1, 0.5 * dt_s))?;
    let k3 = f(0.5 * dt_s, &add(posture, &k2, 0.5 * dt_s))?;
    let k4 = f(dt_s, &add(posture, &k3, dt_s))?;
    let k = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    Ok(add(posture, &k, dt_s).wrapped())
}

pub(crate) fn rk4_constant(posture: &Posture, twist: &BodyTwist, dt_s: f64) -> Posture {
    let add = |p: &Posture, k: &nalgebra::Vector3<f64>, h: f64| {
        Posture::new(p.x_m + h * k.x, p.y_m + h * k.y, p.heading_rad + h * k.z)
    };
    let k1 = posture.world_rate(twist);
    let k2 = add(posture, &k1, 0.5 * dt_s).world_rate(twist);
    let k3 = add(posture, &k2, 0.5 * dt_s).world_rate(twist);
    let k4 = add(posture, &k3, dt_s).world_rate(twist);
    add(posture, &((k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0), dt_s).wrapped()
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn rk4_matches_arc() {
        let p0 = Posture::new(1.0, -2.0, 0.3);
        let t = BodyTwist::new(0.8, 0.2, 0.9);
        let mut a = p0;
        let mut b = p0;
        for _ in 0..1000 {
            a = arc(&a, &t, 0.01);
            b = rk4_constant(&b, &t, 0.01);
        }
        assert!((a.x_m - b.x_m).abs() < 1e-9 && (a.y_m - b.y_m).abs() < 1e-9);
        assert!((a.heading_rad - b.heading_rad).abs() < 1e-9);
    }

    #[test]
    fn series_branch_is_continuous() {
        // Just inside the series branch, compare with the closed form.
        let p0 = Posture::default();
        let w: f64 = 0.0499;
        let a = arc(&p0, &BodyTwist::new(1.0, 0.5, w), 1.0);
        let (sa, ca) = (w.sin() / w, (1.0 - w.cos()) / w);
        assert!((a.x_m - (sa - 0.5 * ca)).abs() < 1e-13);
        assert!((a.y_m - (ca + 0.5 * sa)).abs() < 1e-13);
    }
}
