//! Kinematics of section 4.1.2: constraint matrices, ICR, direction of motion, spin rates.
//!
//! Row `i` of every matrix belongs to wheel `i` at `(l_i cos gamma_i, l_i sin gamma_i)` with
//! rolling direction `u_i = (cos beta_i, sin beta_i)` and axle direction
//! `n_i = (-sin beta_i, cos beta_i)`, both in the body frame. The contact point moves at
//! `v_i = (vx - w y_i, vy + w x_i)` for the body twist `(vx, vy, w)`, so
//!
//! - rolling (4.3): `u_i . v_i = r_i phi_dot_i`, the row `[cos b, sin b, l sin(b - gamma)]` of
//!   `J1` (4.7), with `J2 = diag(r_i)` (4.8): `J1 nu = J2 phi_dot`;
//! - no slip (4.4): `n_i . v_i = 0`, the row `[-sin b, cos b, l cos(b - gamma)]` of `C1` (4.9).
//!
//! The thesis (after Campion et al.) writes `J1 R xi_dot + J2 phi_dot = 0`; its spin is
//! positive rolling backward. Here spin is positive rolling forward, hence the sign.
//! 4.7 and 4.9 are printed correctly. The printed 4.3/4.4 use Campion's angle `beta^C`,
//! measured from the mount line (rolling direction `gamma + beta^C + pi/2`); with
//! `beta^C = beta - gamma - pi/2` they become the rows of `J1` and `-C1`, except that the
//! printed no-slip equation 4.4 carries a spurious `+ r phi_dot`.

use core::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix3x2, Matrix4, Matrix4x3, Vector3, Vector4};

use crate::math;
use crate::{BodyTwist, ChassisGeometry, RobotError, WheelId, wrap_angle};

/// Instantaneous centre of rotation, in the body frame.
///
/// ```
/// use braitenberg_robot::{ChassisGeometry, Icr};
/// let c = ChassisGeometry::thesis();
/// assert!(matches!(c.icr(0.3, 0.3), Icr::AtInfinity { .. }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Icr {
    /// A point of the plane \[m\] (body frame).
    Point {
        /// Body x \[m\].
        x_m: f64,
        /// Body y \[m\].
        y_m: f64,
    },
    /// Pure translation; the body moves along `direction_rad` (body frame) for positive
    /// `eta`.
    AtInfinity {
        /// Direction of the translation in the body frame \[rad\].
        direction_rad: f64,
    },
    /// The wheel pair does not fix the ICR (the two axle lines coincide): the ICR is anywhere
    /// on that line (also: robot at rest). The default.
    #[default]
    Undetermined,
}

/// Degree of mobility and steerability (Campion et al.; section 4.2.1).
///
/// ```
/// let t = braitenberg_robot::ChassisGeometry::thesis().robot_type(&[0.0; 4]).unwrap();
/// assert_eq!((t.mobility, t.steerability), (1, 2));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RobotType {
    /// `delta_m = 3 - rank C1(beta)`: motions possible without re-steering.
    pub mobility: u8,
    /// `delta_s = rank C1s(beta)`, the steered wheels' rows (all four wheels here), capped
    /// at 2; meaningful when `mobility >= 1` (2 for a 4WS robot).
    pub steerability: u8,
}

/// The motion a steer pair `(beta_1, beta_2)` asks for, normalised for a speed command.
///
/// ```
/// let m = braitenberg_robot::ChassisGeometry::thesis().pair_motion(0.0, 0.0);
/// assert!((m.unit_twist.vx_mps - 1.0).abs() < 1e-12);
/// assert!(!m.degenerate);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMotion {
    /// The twist whose fastest wheel contact point moves at 1 m/s, signed so that wheel 1
    /// rolls forward along `beta_1` (wheel 2 if wheel 1 is on the ICR).
    pub unit_twist: BodyTwist,
    /// `eta` per m/s of command: `unit_twist = Sigma(beta_c) * eta_per_mps` \[1/m\]; 0 when
    /// `degenerate`.
    pub eta_per_mps: f64,
    /// `true` when `Sigma(beta_c)` vanishes (axle lines of wheels 1 and 2 coincide); then the
    /// pair does not fix the motion and `unit_twist` is the translation along `beta_1`.
    pub degenerate: bool,
    /// The pair and `(cos, sin)` of each, for the tick.
    pub(crate) pair: [(f64, (f64, f64)); 2],
}

impl PairMotion {
    pub(crate) fn hint(&self) -> [(f64, (f64, f64)); 2] {
        self.pair
    }
}

/// Relative size below which `Sigma` counts as zero.
const SIGMA_EPS: f64 = 1e-12;

/// [`ChassisGeometry::eta_of`] reports no `eta` when `|Sigma| < ETA_SIGMA_MIN d12`, so a
/// reported `eta` is at most `1000 |nu| / d12` (near the degeneracy the thesis's `eta`
/// diverges while the motion does not).
pub const ETA_SIGMA_MIN: f64 = 1e-3;

impl ChassisGeometry {
    /// `J1(beta)` of equation 4.7: rows `[cos b_i, sin b_i, l_i sin(b_i - gamma_i)]`.
    ///
    /// ```
    /// let j1 = braitenberg_robot::ChassisGeometry::thesis().j1(&[0.0; 4]);
    /// assert!((j1[(0, 2)] - 0.21 * (-0.69_f64).sin()).abs() < 1e-15);
    /// ```
    pub fn j1(&self, beta_rad: &[f64; 4]) -> Matrix4x3<f64> {
        let mut m = Matrix4x3::zeros();
        for i in 0..4 {
            let (s, c) = math::sin_cos(beta_rad[i]);
            let (x, y) = self.set.pos[i];
            m[(i, 0)] = c;
            m[(i, 1)] = s;
            m[(i, 2)] = x * s - y * c;
        }
        m
    }

    /// `C1(beta)` of equation 4.9: rows `[-sin b_i, cos b_i, l_i cos(b_i - gamma_i)]`.
    ///
    /// ```
    /// let c1 = braitenberg_robot::ChassisGeometry::thesis().c1(&[0.0; 4]);
    /// assert!((c1[(1, 2)] - 0.21 * (-2.44_f64).cos()).abs() < 1e-15);
    /// ```
    pub fn c1(&self, beta_rad: &[f64; 4]) -> Matrix4x3<f64> {
        let mut m = Matrix4x3::zeros();
        for i in 0..4 {
            let (s, c) = math::sin_cos(beta_rad[i]);
            let (x, y) = self.set.pos[i];
            m[(i, 0)] = -s;
            m[(i, 1)] = c;
            m[(i, 2)] = x * c + y * s;
        }
        m
    }

    /// `J2 = diag(r_1, r_2, r_3, r_4)` of equation 4.8 \[m\].
    ///
    /// ```
    /// assert_eq!(braitenberg_robot::ChassisGeometry::thesis().j2()[(3, 3)], 0.2);
    /// ```
    pub fn j2(&self) -> Matrix4<f64> {
        Matrix4::from_diagonal(&Vector4::from(self.set.radius))
    }

    /// `Sigma(beta_c)` of equation 4.10 for `beta_c = (beta_1, beta_2)` \[m, m, 1\]: the
    /// cross product of rows 2 and 1 of `C1`, so `C1 Sigma = 0` for wheels 1 and 2 and, with
    /// `beta_3, beta_4` from [`ChassisGeometry::betas_from_pair`], for all four. The
    /// printed 4.10 is correct.
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let s = c.sigma(0.0, 0.0);
    /// // l (cos(gamma_1) - cos(gamma_2)) = 0.21 (cos 0.69 - cos 2.44)
    /// assert!((s.x - 0.21 * (0.69_f64.cos() - 2.44_f64.cos())).abs() < 1e-15);
    /// assert_eq!(s.z, 0.0);
    /// ```
    pub fn sigma(&self, beta_1_rad: f64, beta_2_rad: f64) -> Vector3<f64> {
        let (s1, c1) = math::sin_cos(beta_1_rad);
        let (s2, c2) = math::sin_cos(beta_2_rad);
        self.sigma_cs((c1, s1), (c2, s2))
    }

    /// `Sigma` from `(cos, sin)` of `beta_1` and `beta_2`.
    #[inline]
    pub(crate) fn sigma_cs(&self, (c1, s1): (f64, f64), (c2, s2): (f64, f64)) -> Vector3<f64> {
        let (x1, y1) = self.set.pos[0];
        let (x2, y2) = self.set.pos[1];
        // l_i cos(beta_i - gamma_i) = x_i cos beta_i + y_i sin beta_i
        let k1 = x1 * c1 + y1 * s1;
        let k2 = x2 * c2 + y2 * s2;
        Vector3::new(
            k1 * c2 - k2 * c1,
            k1 * s2 - k2 * s1,
            s1 * c2 - c1 * s2, // sin(b1 - b2)
        )
    }

    /// `N(beta_c) = [N1 N2] = dSigma / dbeta_c` of equations 4.17-4.18 (printed correctly).
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let n = c.sigma_derivative(0.1, 0.2);
    /// let h = 1e-6;
    /// let fd = (c.sigma(0.1 + h, 0.2) - c.sigma(0.1 - h, 0.2)) / (2.0 * h);
    /// assert!((n.column(0) - fd).norm() < 1e-9);
    /// ```
    pub fn sigma_derivative(&self, beta_1_rad: f64, beta_2_rad: f64) -> Matrix3x2<f64> {
        let (s1, c1) = math::sin_cos(beta_1_rad);
        let (s2, c2) = math::sin_cos(beta_2_rad);
        let (x1, y1) = self.set.pos[0];
        let (x2, y2) = self.set.pos[1];
        let k1 = x1 * c1 + y1 * s1; // l1 cos(b1 - g1)
        let k2 = x2 * c2 + y2 * s2;
        let d1 = -x1 * s1 + y1 * c1; // -l1 sin(b1 - g1)
        let d2 = -x2 * s2 + y2 * c2;
        let c12 = math::cos(beta_1_rad - beta_2_rad);
        Matrix3x2::new(
            d1 * c2 + k2 * s1,
            -k1 * s2 - d2 * c1,
            d1 * s2 - k2 * c1,
            k1 * c2 - d2 * s1,
            c12,
            -c12,
        )
    }

    /// The ICR fixed by `(beta_1, beta_2)`, from `Sigma`: the body point whose velocity
    /// `Sigma eta` gives zero, `(-Sigma_y, Sigma_x) / Sigma_theta`.
    ///
    /// ```
    /// use braitenberg_robot::{ChassisGeometry, Icr};
    /// let c = ChassisGeometry::thesis();
    /// let r = c.rotation_in_place_angles();
    /// let Icr::Point { x_m, y_m } = c.icr(r[0], r[1]) else { panic!() };
    /// assert!(x_m.abs() < 1e-12 && y_m.abs() < 1e-12);
    /// ```
    pub fn icr(&self, beta_1_rad: f64, beta_2_rad: f64) -> Icr {
        let s = self.sigma(beta_1_rad, beta_2_rad);
        let scale = self.pair_scale();
        let lin = math::hypot(s.x, s.y);
        if lin.max(s.z.abs() * scale) <= SIGMA_EPS * scale {
            return Icr::Undetermined;
        }
        // ICR farther than 1e12 reference lengths counts as infinity.
        if s.z.abs() * scale * 1e12 <= lin {
            return Icr::AtInfinity {
                direction_rad: math::atan2(s.y, s.x),
            };
        }
        Icr::Point {
            x_m: -s.y / s.z,
            y_m: s.x / s.z,
        }
    }

    /// The ICR by plane geometry: the intersection of the axle lines of wheels 1 and 2
    /// (through `p_i` along `n_i`). Agrees with [`ChassisGeometry::icr`] (tested); parallel
    /// distinct lines give [`Icr::AtInfinity`] along `beta_1` (sign of `eta` not fixed by
    /// geometry), coincident lines [`Icr::Undetermined`].
    ///
    /// ```
    /// use braitenberg_robot::{ChassisGeometry, Icr};
    /// let c = ChassisGeometry::thesis();
    /// let (a, b) = (c.icr(0.4, -0.2), c.icr_geometric(0.4, -0.2));
    /// let (Icr::Point { x_m: ax, y_m: ay }, Icr::Point { x_m: bx, y_m: by }) = (a, b) else { panic!() };
    /// assert!((ax - bx).abs() < 1e-12 && (ay - by).abs() < 1e-12);
    /// ```
    pub fn icr_geometric(&self, beta_1_rad: f64, beta_2_rad: f64) -> Icr {
        let (s1, c1) = math::sin_cos(beta_1_rad);
        let (s2, c2) = math::sin_cos(beta_2_rad);
        let (x1, y1) = self.set.pos[0];
        let (x2, y2) = self.set.pos[1];
        // p1 + t1 n1 = p2 + t2 n2, n = (-s, c): [ -s1  s2 ; c1 -c2 ] [t1 t2]^T = p2 - p1
        let det = (-s1) * (-c2) - s2 * c1; // = sin(b1 - b2)
        let (dx, dy) = (x2 - x1, y2 - y1);
        let scale = self.pair_scale();
        if det.abs() <= SIGMA_EPS {
            // Parallel axles: coincident if p2 - p1 is along n1.
            let off = dx * c1 + dy * s1; // component of p2 - p1 along u1
            return if off.abs() <= SIGMA_EPS * scale {
                Icr::Undetermined
            } else {
                Icr::AtInfinity {
                    direction_rad: wrap_angle(beta_1_rad),
                }
            };
        }
        let t1 = (dx * (-c2) - s2 * dy) / det;
        let (x, y) = (x1 - t1 * s1, y1 + t1 * c1);
        if math::hypot(x, y) > 1e12 * scale {
            return Icr::AtInfinity {
                direction_rad: wrap_angle(beta_1_rad),
            };
        }
        Icr::Point { x_m: x, y_m: y }
    }

    /// Distance between wheels 1 and 2 (the length scale of `Sigma`) \[m\].
    #[inline]
    fn pair_scale(&self) -> f64 {
        self.pair_scale_m
    }

    /// The four wheel angles for the pair `(beta_1, beta_2)`: `beta_1`, `beta_2` as given
    /// and `beta_3`, `beta_4` as the line of their contact point's velocity per unit
    /// `eta`, `atan2` of `Sigma_y + Sigma_theta x_i` over `Sigma_x - Sigma_theta y_i` (the
    /// exact form of 4.5/4.6 for any layout), on the `atan` branch `[-pi/2, pi/2)` as in the
    /// thesis (so wheel 3 or 4 may roll backward for positive `eta`). A wheel on the ICR, or
    /// a degenerate pair, keeps the translation heading `beta_1`.
    ///
    /// ```
    /// let b = braitenberg_robot::ChassisGeometry::thesis().betas_from_pair(0.3, 0.3);
    /// assert!((b[2] - 0.3).abs() < 1e-12 && (b[3] - 0.3).abs() < 1e-12);
    /// ```
    pub fn betas_from_pair(&self, beta_1_rad: f64, beta_2_rad: f64) -> [f64; 4] {
        let s = self.sigma(beta_1_rad, beta_2_rad);
        let mut out = [beta_1_rad, beta_2_rad, beta_1_rad, beta_1_rad];
        let scale = self.pair_scale();
        for (i, o) in out.iter_mut().enumerate().skip(2) {
            let (x, y) = self.set.pos[i];
            let vx = s.x - s.z * y;
            let vy = s.y + s.z * x;
            if math::hypot(vx, vy) > SIGMA_EPS * scale {
                // The thesis's atan branch [-pi/2, pi/2): reverse heading, negative spin.
                let h = math::atan2(vy, vx);
                *o = if h >= FRAC_PI_2 {
                    h - PI
                } else if h < -FRAC_PI_2 {
                    h + PI
                } else {
                    h
                };
            }
        }
        out
    }

    /// Equations 4.5/4.6 exactly as printed, with `d14`, `d12` the distances from wheel 1 to
    /// wheels 4 and 2. They are right only for a rectangle numbered clockwise from the front
    /// right (1 FR, 2 RR, 3 RL, 4 FL, so `d12` is the wheelbase); table 5-1's layout is a
    /// trapezoid numbered counter-clockwise and needs
    /// [`ChassisGeometry::betas_from_pair`]. Returned in `[-pi/2, pi/2]` (it is an `atan`);
    /// `None` where the printed form is `0/0` (e.g. both wheels sideways) or an input is not
    /// finite.
    ///
    /// ```
    /// use braitenberg_robot::ChassisGeometry;
    /// let (b3, b4) = ChassisGeometry::printed_beta_3_4(0.0, 0.0, 0.3, 0.4).unwrap();
    /// assert_eq!((b3, b4), (0.0, 0.0));
    /// // Both wheels sideways: 0/0 in exact arithmetic, an arbitrary +-pi/2 in floating point.
    /// assert_eq!(ChassisGeometry::printed_beta_3_4(f64::NAN, 0.0, 0.3, 0.4), None);
    /// ```
    pub fn printed_beta_3_4(
        beta_1_rad: f64,
        beta_2_rad: f64,
        d14_m: f64,
        d12_m: f64,
    ) -> Option<(f64, f64)> {
        let (s1, c1) = math::sin_cos(beta_1_rad);
        let (s2, c2) = math::sin_cos(beta_2_rad);
        let den = c1 * c2 + d14_m / d12_m * math::sin(beta_2_rad - beta_1_rad);
        let out = (math::atan(c1 * s2 / den), math::atan(s1 * c2 / den));
        (out.0.is_finite() && out.1.is_finite()).then_some(out)
    }

    /// Exact rotation-in-place angles (ICR at the body origin): `beta_i = gamma_i - pi/2`
    /// wrapped into `[-pi/2, pi/2)` side, i.e. each wheel perpendicular to its mount line.
    /// For table 5-1 this is `(-0.8808, 0.8692, -0.8692, 0.8808)` rad: `beta_2 != -beta_1`
    /// because `gamma_1 + gamma_2 = 3.13 != pi` (the printed `beta_1 = -beta_2` rule puts
    /// the ICR 2.5 mm off the centre). Positive spin on these angles turns clockwise
    /// for the thesis robot (front wheels roll backward for counter-clockwise).
    ///
    /// ```
    /// let r = braitenberg_robot::ChassisGeometry::thesis().rotation_in_place_angles();
    /// assert!((r[0] - (0.69 - std::f64::consts::FRAC_PI_2)).abs() < 1e-15);
    /// assert!((r[1] - (2.44 - std::f64::consts::FRAC_PI_2)).abs() < 1e-15);
    /// ```
    pub fn rotation_in_place_angles(&self) -> [f64; 4] {
        let mut out = [0.0; 4];
        for (o, w) in out.iter_mut().zip(&self.config().wheels) {
            let mut b = wrap_angle(w.mount_angle_rad + PI / 2.0);
            if b >= PI / 2.0 {
                b -= PI;
            } else if b < -PI / 2.0 {
                b += PI;
            }
            *o = b;
        }
        out
    }

    /// Spin rates `phi_dot = J2^-1 J1(beta) nu` \[rad/s\] (rolling constraint 4.3/4.7), for
    /// wheel angles `beta` and body twist `nu`.
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry};
    /// let s = ChassisGeometry::thesis().spin_rates(&[0.0; 4], &BodyTwist::new(1.0, 0.0, 0.0));
    /// assert!(s.iter().all(|w| (w - 5.0).abs() < 1e-12)); // 1 m/s / 0.2 m
    /// ```
    pub fn spin_rates(&self, beta_rad: &[f64; 4], twist: &BodyTwist) -> [f64; 4] {
        let mut out = [0.0; 4];
        for (i, o) in out.iter_mut().enumerate() {
            let (s, c) = math::sin_cos(beta_rad[i]);
            let (vx, vy) = twist.point_velocity(self.set.pos[i].0, self.set.pos[i].1);
            *o = (c * vx + s * vy) / self.set.radius[i];
        }
        out
    }

    /// Largest no-slip residual `max_i |C1_i(beta) nu|` \[m/s\]: the lateral slip speed of the
    /// worst wheel. Zero (to rounding) when all axles meet at the ICR of `nu`.
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry};
    /// let c = ChassisGeometry::thesis();
    /// assert_eq!(c.slip_residual_mps(&[0.0; 4], &BodyTwist::new(1.0, 0.0, 0.0)), 0.0);
    /// assert!((c.slip_residual_mps(&[0.0; 4], &BodyTwist::new(0.0, 1.0, 0.0)) - 1.0).abs() < 1e-15);
    /// ```
    pub fn slip_residual_mps(&self, beta_rad: &[f64; 4], twist: &BodyTwist) -> f64 {
        self.slip_residual_cs(
            &beta_rad.map(|b| {
                let (s, c) = math::sin_cos(b);
                (c, s)
            }),
            twist,
        )
    }

    /// [`ChassisGeometry::slip_residual_mps`] from `(cos, sin)` of the angles.
    #[inline]
    pub(crate) fn slip_residual_cs(&self, dirs: &[(f64, f64); 4], twist: &BodyTwist) -> f64 {
        let mut worst: f64 = 0.0;
        for (&(c, s), &(x, y)) in dirs.iter().zip(&self.set.pos) {
            let (vx, vy) = twist.point_velocity(x, y);
            worst = worst.max((c * vy - s * vx).abs());
        }
        worst
    }

    /// Mobility and steerability at wheel angles `beta` (ranks by SVD, tolerance 1e-9).
    /// Consistent angles (axles meeting at one ICR) give Type(1,2).
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] naming `beta_rad[i]` for a NaN or infinite angle (the SVD
    /// would never converge on it).
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// // Inconsistent angles: no motion possible.
    /// assert_eq!(c.robot_type(&[0.0, 1.0, 0.0, 2.0]).unwrap().mobility, 0);
    /// assert!(c.robot_type(&[f64::NAN, 0.0, 0.0, 0.0]).is_err());
    /// ```
    pub fn robot_type(&self, beta_rad: &[f64; 4]) -> Result<RobotType, RobotError> {
        const NAMES: [&str; 4] = ["beta_rad[0]", "beta_rad[1]", "beta_rad[2]", "beta_rad[3]"];
        for (name, &b) in NAMES.iter().zip(beta_rad) {
            crate::error::finite_any(name, b)?;
        }
        let rank = self.c1(beta_rad).rank(1e-9);
        let mobility = 3u8.saturating_sub(rank as u8);
        // No fixed wheels: C1s = C1.
        let steerability = (rank as u8).min(2);
        Ok(RobotType {
            mobility,
            steerability,
        })
    }

    /// The motion asked for by the pair `(beta_1, beta_2)`, normalised so the fastest wheel
    /// moves at 1 m/s (see [`PairMotion`]). Never NaN: a degenerate pair (Sigma = 0, axle
    /// lines of wheels 1 and 2 coincide, e.g. near-sideways translation on table 5-1's layout)
    /// is read as the translation along `beta_1`, the limit of `beta_1 = beta_2` commands.
    ///
    /// ```
    /// use braitenberg_robot::ChassisGeometry;
    /// let c = ChassisGeometry::thesis();
    /// // Sideways translation: Sigma of the thesis nearly vanishes, the motion does not.
    /// let m = c.pair_motion(std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
    /// assert!((m.unit_twist.vy_mps - 1.0).abs() < 1e-9);
    /// ```
    #[inline]
    pub fn pair_motion(&self, beta_1_rad: f64, beta_2_rad: f64) -> PairMotion {
        let (s1, c1) = math::sin_cos(beta_1_rad);
        let (s2, c2) = math::sin_cos(beta_2_rad);
        let s = self.sigma_cs((c1, s1), (c2, s2));
        let twist = BodyTwist::from_vector(&s);
        let mut fastest: f64 = 0.0;
        for &(x, y) in &self.set.pos {
            let (vx, vy) = twist.point_velocity(x, y);
            fastest = fastest.max(math::sqrt(vx * vx + vy * vy));
        }
        if fastest.is_nan() || fastest <= SIGMA_EPS * self.pair_scale() || fastest.is_infinite() {
            return PairMotion {
                unit_twist: BodyTwist::new(c1, s1, 0.0),
                eta_per_mps: 0.0,
                degenerate: true,
                pair: [(beta_1_rad, (c1, s1)), (beta_2_rad, (c2, s2))],
            };
        }
        let roll = |i: usize, (cb, sb): (f64, f64)| {
            let (vx, vy) = twist.point_velocity(self.set.pos[i].0, self.set.pos[i].1);
            cb * vx + sb * vy
        };
        let r1 = roll(0, (c1, s1));
        let r = if r1.abs() > 1e-9 * fastest {
            r1
        } else {
            roll(1, (c2, s2))
        };
        let k = if r < 0.0 { -1.0 } else { 1.0 } / fastest;
        PairMotion {
            unit_twist: twist.scaled(k),
            eta_per_mps: k,
            degenerate: false,
            pair: [(beta_1_rad, (c1, s1)), (beta_2_rad, (c2, s2))],
        }
    }

    /// `eta` of a twist for the pair `(beta_1, beta_2)`: the least-squares coefficient
    /// `nu . Sigma / |Sigma|^2` (exact when `nu` is parallel to `Sigma`) \[1/s\]; `None`
    /// when `|Sigma| < ETA_SIGMA_MIN d12` (near the degeneracy, where it would diverge).
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry};
    /// let c = ChassisGeometry::thesis();
    /// let s = c.sigma(0.0, 0.0);
    /// let eta = c.eta_of(0.0, 0.0, &BodyTwist::new(2.0 * s.x, 0.0, 0.0)).unwrap();
    /// assert!((eta - 2.0).abs() < 1e-12);
    /// ```
    pub fn eta_of(&self, beta_1_rad: f64, beta_2_rad: f64, twist: &BodyTwist) -> Option<f64> {
        let (s1, c1) = math::sin_cos(beta_1_rad);
        let (s2, c2) = math::sin_cos(beta_2_rad);
        self.eta_of_cs((c1, s1), (c2, s2), twist)
    }

    /// [`ChassisGeometry::eta_of`] from `(cos, sin)` of the pair.
    #[inline]
    pub(crate) fn eta_of_cs(
        &self,
        d1: (f64, f64),
        d2: (f64, f64),
        twist: &BodyTwist,
    ) -> Option<f64> {
        let s = self.sigma_cs(d1, d2);
        let n2 = s.norm_squared();
        let scale = self.pair_scale();
        (math::sqrt(n2) > ETA_SIGMA_MIN * scale).then(|| s.dot(&twist.to_vector()) / n2)
    }

    /// Heading of wheel `id`'s contact-point velocity for a twist \[rad\], `None` when the
    /// wheel is on the ICR (speed below 1e-12 m/s).
    ///
    /// ```
    /// use braitenberg_robot::{BodyTwist, ChassisGeometry, WheelId};
    /// let h = ChassisGeometry::thesis().contact_heading(WheelId::FrontLeft, &BodyTwist::new(0.0, 1.0, 0.0));
    /// assert_eq!(h, Some(std::f64::consts::FRAC_PI_2));
    /// ```
    pub fn contact_heading(&self, id: WheelId, twist: &BodyTwist) -> Option<f64> {
        let (x, y) = self.set.pos[id.index()];
        let (vx, vy) = twist.point_velocity(x, y);
        (math::hypot(vx, vy) > 1e-12).then(|| math::atan2(vy, vx))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn sigma_is_null_vector_of_c1_for_all_wheels() {
        let c = ChassisGeometry::thesis();
        for (b1, b2) in [(0.1, 0.5), (-0.7, 0.2), (1.2, -1.0), (0.0, 0.0)] {
            let betas = c.betas_from_pair(b1, b2);
            let r = c.c1(&betas) * c.sigma(b1, b2);
            assert!(r.amax() < 1e-15, "{r}");
        }
    }

    #[test]
    fn icr_of_rotation_pair_printed_rule_is_off_centre() {
        let c = ChassisGeometry::thesis();
        let b1 = 0.69 - PI / 2.0;
        // Printed rule: beta_2 = -beta_1. Exact: 2.44 - pi/2.
        let Icr::Point { x_m, y_m } = c.icr(b1, -b1) else {
            panic!("expected a point");
        };
        let off = x_m.hypot(y_m);
        assert!(off > 1e-4 && off < 5e-3, "{off}");
    }
}
