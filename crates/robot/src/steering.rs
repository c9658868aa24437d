//! Steering strategy of section 4.3 and the inverse / forward kinematics a controller needs.
//!
//! Superposition (4.3.3) is a sum of *wheel velocity vectors*, `v_i = v_translation +
//! w (-y_i, x_i)`, which is linear in the twist; the steer angles of the sum are not the
//! sums of the steer angles.

use core::f64::consts::{FRAC_PI_2, PI};

use crate::error::finite;
use crate::math;
use crate::{
    BodyTwist, ChassisGeometry, RobotError, SteerLimits, WheelCommand, WheelId, wrap_angle,
};

/// The three motions of section 4.3.
///
/// ```
/// use braitenberg_robot::SteeringStrategy;
/// let t = SteeringStrategy::Superposition { bearing_rad: 0.0, speed_mps: 1.0, yaw_rate_radps: 0.5 }.twist();
/// assert_eq!((t.vx_mps, t.vy_mps, t.yaw_rate_radps), (1.0, 0.0, 0.5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SteeringStrategy {
    /// 4.3.1: translate along `bearing_rad` (body frame) at `speed_mps`; `beta_1 = beta_2 =
    /// bearing` (and so all four wheels).
    Translation {
        /// Direction of travel in the body frame \[rad\].
        bearing_rad: f64,
        /// Speed of the body \[m/s\].
        speed_mps: f64,
    },
    /// 4.3.2: rotate in place (ICR at the body origin) at `yaw_rate_radps`.
    Rotation {
        /// Yaw rate, counter-clockwise positive \[rad/s\].
        yaw_rate_radps: f64,
    },
    /// 4.3.3: both at once; wheel velocity vectors add.
    Superposition {
        /// Direction of the translation part in the body frame \[rad\].
        bearing_rad: f64,
        /// Speed of the translation part \[m/s\].
        speed_mps: f64,
        /// Yaw rate of the rotation part \[rad/s\].
        yaw_rate_radps: f64,
    },
}

impl SteeringStrategy {
    /// The body twist of the strategy.
    ///
    /// ```
    /// use braitenberg_robot::SteeringStrategy;
    /// let t = SteeringStrategy::Rotation { yaw_rate_radps: 2.0 }.twist();
    /// assert_eq!(t.yaw_rate_radps, 2.0);
    /// ```
    pub fn twist(&self) -> BodyTwist {
        match *self {
            Self::Translation {
                bearing_rad,
                speed_mps,
            } => {
                let (s, c) = math::sin_cos(bearing_rad);
                BodyTwist::new(speed_mps * c, speed_mps * s, 0.0)
            }
            Self::Rotation { yaw_rate_radps } => BodyTwist::new(0.0, 0.0, yaw_rate_radps),
            Self::Superposition {
                bearing_rad,
                speed_mps,
                yaw_rate_radps,
            } => {
                let (s, c) = math::sin_cos(bearing_rad);
                BodyTwist::new(speed_mps * c, speed_mps * s, yaw_rate_radps)
            }
        }
    }
}

/// Result of [`ChassisGeometry::inverse_kinematics`].
///
/// ```
/// use braitenberg_robot::{BodyTwist, ChassisGeometry};
/// let ik = ChassisGeometry::thesis()
///     .inverse_kinematics(&BodyTwist::new(1.0, 0.0, 0.0), &[0.0; 4], None)
///     .unwrap();
/// assert_eq!(ik.speed_scale, 1.0);
/// assert!(!ik.held);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Angle and spin rate of each wheel (table 5-1 order).
    pub wheels: [WheelCommand; 4],
    /// The twist the wheels realise (after desaturation; least squares if rate-limited).
    pub twist: BodyTwist,
    /// Factor in `(0, 1]` applied to all spin rates (and the twist) to respect
    /// `max_speed_radps`; the ICR is unchanged.
    pub speed_scale: f64,
    /// `true` if some wheel could not reach its angle within one `dt_s` at
    /// `max_rate_radps`; its speed is then cosine-compensated and `twist` is the
    /// least-squares motion of the wheels as they are.
    pub steer_rate_limited: bool,
    /// `true` if the command was zero and all wheels kept their angles.
    pub held: bool,
    /// For each wheel, `true` if the shortest steering chose the reverse of the contact
    /// heading (spin rate negated).
    pub reversed: [bool; 4],
    /// `(cos, sin)` of each steer angle, kept to spare trigonometry in the tick.
    pub(crate) dirs: [(f64, f64); 4],
}

/// Result of [`ChassisGeometry::forward_kinematics`].
///
/// ```
/// use braitenberg_robot::{ChassisGeometry, WheelCommand};
/// let fk = ChassisGeometry::thesis().forward_kinematics(&[WheelCommand::new(0.0, 5.0); 4]).unwrap();
/// assert!((fk.twist.vx_mps - 1.0).abs() < 1e-12 && fk.residual_rms_mps < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForwardKinematics {
    /// Least-squares body twist.
    pub twist: BodyTwist,
    /// RMS over the 8 velocity components of what the twist does not explain \[m/s\]:
    /// zero (to rounding) for consistent wheels, the slip otherwise.
    pub residual_rms_mps: f64,
}

/// Below this a twist counts as zero and the wheels hold their angles \[m/s\].
pub const HOLD_THRESHOLD_MPS: f64 = 1e-9;

/// Chooses `heading` or `heading + pi` (reversed), whichever needs the smallest turn from
/// `current` and lies within the limits; at most a quarter turn when the limits allow it.
#[inline]
pub(crate) fn shortest_steer(
    heading: f64,
    current: f64,
    limits: &SteerLimits,
) -> Option<(f64, bool)> {
    let d = wrap_angle(heading - current);
    let forward = current + d;
    let reverse = if d > 0.0 { forward - PI } else { forward + PI };
    // The nearer of the two is at most a quarter turn away; the +-2 pi candidates below are
    // at least half a turn away, so try these two first.
    let (first, second) = if d.abs() <= FRAC_PI_2 {
        ((forward, false), (reverse, true))
    } else {
        ((reverse, true), (forward, false))
    };
    for (cand, rev) in [first, second] {
        if limits.contains(cand) {
            return Some((cand.clamp(limits.min_rad, limits.max_rad), rev));
        }
    }
    let mut best: Option<(f64, bool)> = None;
    let mut best_turn = f64::INFINITY;
    for (cand, rev) in [
        (forward, false),
        (reverse, true),
        (forward - 2.0 * PI, false),
        (forward + 2.0 * PI, false),
        (reverse - 2.0 * PI, true),
        (reverse + 2.0 * PI, true),
    ] {
        let turn = (cand - current).abs();
        if limits.contains(cand) && turn < best_turn - 1e-12 {
            best = Some((cand.clamp(limits.min_rad, limits.max_rad), rev));
            best_turn = turn;
        }
    }
    best
}

impl ChassisGeometry {
    /// Inverse kinematics: from a body twist to four wheel angles and spin rates, the way a
    /// swerve controller needs it.
    ///
    /// - each wheel's heading is that of its contact-point velocity (all axles meet at the
    ///   twist's ICR, for any layout);
    /// - shortest steering: the heading or its reverse (spin negated), whichever is the
    ///   smaller turn from `current_steer_rad` within the steer limits, so never more than a
    ///   quarter turn unless the limits forbid it;
    /// - a wheel exactly on the ICR keeps its angle, with zero spin;
    /// - a zero twist (below [`HOLD_THRESHOLD_MPS`]) keeps all angles (`held`);
    /// - desaturation: if a spin exceeds `max_speed_radps`, all spins and the twist are scaled
    ///   by the same factor (the ICR stays);
    /// - with `dt_s`, steer-rate limits: a wheel that cannot reach its angle stops at the
    ///   limit, its spin is cosine-compensated, and the realised twist is the least-squares
    ///   twist of the wheels.
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] for a NaN/infinite twist or angle,
    /// [`RobotError::InvalidTimeStep`] for a bad `dt_s`, [`RobotError::SteerLimit`] if no
    /// representation of a heading fits the limits (limits narrower than pi).
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry};
    /// let c = ChassisGeometry::thesis();
    /// // Driving backward from straight wheels: no turn, spins negative.
    /// let ik = c.inverse_kinematics(&BodyTwist::new(-1.0, 0.0, 0.0), &[0.0; 4], None).unwrap();
    /// assert!(ik.wheels.iter().all(|w| w.steer_angle_rad.abs() < 1e-12 && (w.wheel_speed_radps + 5.0).abs() < 1e-12));
    /// ```
    #[inline]
    pub fn inverse_kinematics(
        &self,
        twist: &BodyTwist,
        current_steer_rad: &[f64; 4],
        dt_s: Option<f64>,
    ) -> Result<IkSolution, RobotError> {
        twist.check_finite()?;
        let mag = twist
            .vx_mps
            .abs()
            .max(twist.vy_mps.abs())
            .max(twist.yaw_rate_radps.abs() * self.reference_length_m());
        if mag <= HOLD_THRESHOLD_MPS {
            for &b in current_steer_rad {
                finite("current_steer_rad", b)?;
            }
            return Ok(IkSolution {
                wheels: current_steer_rad.map(|b| WheelCommand::new(b, 0.0)),
                twist: BodyTwist::ZERO,
                speed_scale: 1.0,
                steer_rate_limited: false,
                held: true,
                reversed: [false; 4],
                dirs: current_steer_rad.map(|b| {
                    let (s, c) = math::sin_cos(b);
                    (c, s)
                }),
            });
        }
        self.ik_scaled(twist, 1.0, current_steer_rad, dt_s, None)
    }

    /// IK with angles from `direction` and spins (and twist) `scale` times those of
    /// `direction` (`scale` may be 0 or negative). `direction` must be non-zero and finite.
    // Inlined into the tick: measured 203 -> 138 ns per tick (examples/tick_timing.rs).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    /// `pair_hint` gives `beta_1`, `beta_2` and their `(cos, sin)` when `direction` came from
    /// that pair: wheels 1 and 2 then take those headings (or their reverse) exactly, without
    /// `atan2`.
    pub(crate) fn ik_scaled(
        &self,
        direction: &BodyTwist,
        scale: f64,
        current_steer_rad: &[f64; 4],
        dt_s: Option<f64>,
        pair_hint: Option<[(f64, (f64, f64)); 2]>,
    ) -> Result<IkSolution, RobotError> {
        if let Some(dt) = dt_s {
            crate::error::check_dt(dt)?;
        }
        let set = &self.set;
        let mut wheels = [WheelCommand::default(); 4];
        let mut reversed = [false; 4];
        let mut dirs = [(1.0, 0.0); 4];
        let mut fastest: f64 = 0.0;
        let mut contact = [(0.0, 0.0, 0.0); 4];
        for (i, c) in contact.iter_mut().enumerate() {
            let (vx, vy) = direction.point_velocity(set.pos[i].0, set.pos[i].1);
            // Plain sqrt (not hypot): finite twists of any practical size cannot overflow.
            let speed = math::sqrt(vx * vx + vy * vy);
            *c = (vx, vy, speed);
            fastest = fastest.max(speed);
        }
        for i in 0..4 {
            let current = current_steer_rad[i];
            finite("current_steer_rad", current)?;
            let (vx, vy, speed) = contact[i];
            if speed <= crate::dynamics::ON_ICR_RELATIVE * fastest {
                // On the ICR: the heading is free; keep the angle.
                let kept = current.clamp(set.steer[i].min_rad, set.steer[i].max_rad);
                wheels[i] = WheelCommand::new(kept, 0.0);
                let (s, c) = math::sin_cos(kept);
                dirs[i] = (c, s);
                continue;
            }
            let heading = match pair_hint {
                Some(hint) if i < 2 => {
                    let (b, (c, s)) = hint[i];
                    if c * vx + s * vy >= 0.0 {
                        b
                    } else {
                        wrap_angle(b + PI)
                    }
                }
                _ => math::atan2(vy, vx),
            };
            let (angle, rev) =
                shortest_steer(heading, current, &set.steer[i]).ok_or(RobotError::SteerLimit {
                    wheel: WheelId::ALL[i],
                    heading_rad: heading,
                    min_rad: set.steer[i].min_rad,
                    max_rad: set.steer[i].max_rad,
                })?;
            reversed[i] = rev;
            let sign = if rev { -1.0 } else { 1.0 };
            let inv = sign / speed;
            dirs[i] = (vx * inv, vy * inv);
            let spin = sign * speed * scale * set.inv_radius[i];
            wheels[i] = WheelCommand::new(angle, spin);
        }
        // Desaturation keeping the ICR.
        let mut k: f64 = 1.0;
        for (w, lim) in wheels.iter().zip(&set.max_speed) {
            if let Some(lim) = lim
                && w.wheel_speed_radps.abs() > *lim
            {
                k = k.min(lim / w.wheel_speed_radps.abs());
            }
        }
        if k < 1.0 {
            for w in &mut wheels {
                w.wheel_speed_radps *= k;
            }
        }
        let mut twist = direction.scaled(scale * k);
        // Steer-rate limits.
        let mut limited = false;
        if let Some(dt) = dt_s {
            for i in 0..4 {
                if let Some(rate) = set.steer[i].max_rate_radps {
                    let target = wheels[i].steer_angle_rad;
                    let step = rate * dt;
                    let d = target - current_steer_rad[i];
                    if d.abs() > step {
                        let reached = current_steer_rad[i] + step.copysign(d);
                        wheels[i].steer_angle_rad = reached;
                        wheels[i].wheel_speed_radps *= math::cos(target - reached).max(0.0);
                        let (s, c) = math::sin_cos(reached);
                        dirs[i] = (c, s);
                        limited = true;
                    }
                }
            }
            if limited {
                twist = self.least_squares_twist(&wheels).0;
            }
        }
        Ok(IkSolution {
            wheels,
            twist,
            speed_scale: k,
            steer_rate_limited: limited,
            held: false,
            reversed,
            dirs,
        })
    }

    /// Forward kinematics (odometry): the least-squares body twist from measured wheel angles
    /// and spin rates. Each wheel gives its contact velocity `r phi_dot (cos b, sin b)`,
    /// modelled as `(vx - w y_i, vy + w x_i)`; the 8x3 normal equations use a matrix
    /// precomputed for the chassis.
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] for a NaN/infinite measurement.
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry};
    /// let c = ChassisGeometry::thesis();
    /// let t = BodyTwist::new(0.3, -0.2, 0.7);
    /// let ik = c.inverse_kinematics(&t, &[0.0; 4], None).unwrap();
    /// let fk = c.forward_kinematics(&ik.wheels).unwrap();
    /// assert!((fk.twist.to_vector() - t.to_vector()).norm() < 1e-12);
    /// ```
    pub fn forward_kinematics(
        &self,
        wheels: &[WheelCommand; 4],
    ) -> Result<ForwardKinematics, RobotError> {
        for w in wheels {
            finite("wheels.steer_angle_rad", w.steer_angle_rad)?;
            finite("wheels.wheel_speed_radps", w.wheel_speed_radps)?;
        }
        let (twist, residual_rms_mps) = self.least_squares_twist(wheels);
        Ok(ForwardKinematics {
            twist,
            residual_rms_mps,
        })
    }

    fn least_squares_twist(&self, wheels: &[WheelCommand; 4]) -> (BodyTwist, f64) {
        let mut atb = nalgebra::Vector3::zeros();
        let mut meas = [(0.0, 0.0); 4];
        for (i, w) in wheels.iter().enumerate() {
            let (s, c) = math::sin_cos(w.steer_angle_rad);
            let v = w.wheel_speed_radps * self.set.radius[i];
            let (bx, by) = (v * c, v * s);
            meas[i] = (bx, by);
            let (x, y) = self.set.pos[i];
            atb.x += bx;
            atb.y += by;
            atb.z += -y * bx + x * by;
        }
        let t = BodyTwist::from_vector(&(self.fk_inverse * atb));
        let mut sq = 0.0;
        for (i, (bx, by)) in meas.iter().enumerate() {
            let (px, py) = t.point_velocity(self.set.pos[i].0, self.set.pos[i].1);
            // d * d is what `powi(2)` computes (one rounding), without needing std.
            let (dx, dy) = (px - bx, py - by);
            sq += dx * dx + dy * dy;
        }
        (t, math::sqrt(sq / 8.0))
    }

    /// Wheel velocity vectors `v_i` \[m/s\] (body frame) of a twist: the vectors that
    /// superpose in section 4.3.3.
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry};
    /// let v = ChassisGeometry::thesis().wheel_velocities(&BodyTwist::new(1.0, 0.0, 0.0));
    /// assert_eq!(v[2], (1.0, 0.0));
    /// ```
    pub fn wheel_velocities(&self, twist: &BodyTwist) -> [(f64, f64); 4] {
        self.set.pos.map(|(x, y)| twist.point_velocity(x, y))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn shortest_steer_never_more_than_quarter_turn_with_wide_limits() {
        let lim = SteerLimits::default();
        for k in 0..200 {
            let h = -PI + f64::from(k) * 0.0314;
            // From anywhere in [-pi/2, pi/2] a quarter turn always suffices; nearer the
            // +-pi limits the seam can force a longer turn (still within limits).
            for cur in [-1.5, -1.0, 0.0, 0.4, 1.5] {
                let (a, _) = shortest_steer(h, cur, &lim).unwrap();
                assert!((a - cur).abs() <= PI / 2.0 + 1e-12, "h {h} cur {cur} a {a}");
                assert!(lim.contains(a));
            }
        }
    }

    #[test]
    fn narrow_limits_report_error() {
        let mut cfg = crate::ChassisConfig::thesis();
        for w in &mut cfg.wheels {
            w.steer = SteerLimits {
                min_rad: -0.5,
                max_rad: 0.5,
                max_rate_radps: None,
            };
        }
        let c = ChassisGeometry::new(cfg).unwrap();
        let e = c.inverse_kinematics(&BodyTwist::new(0.0, 1.0, 0.0), &[0.0; 4], None);
        assert!(matches!(
            e,
            Err(RobotError::SteerLimit {
                wheel: WheelId::FrontLeft,
                ..
            })
        ));
    }
}
