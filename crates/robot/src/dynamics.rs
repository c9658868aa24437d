//! Dynamics of section 4.2: mass matrix, `E`, `h1`, `Phi1`, computed torque and its
//! distribution over the wheels.
//!
//! # The reduced model (equation 4.13, corrected)
//!
//! With the twist `nu = Sigma(beta_c) eta` and the spin rates `phi_dot = J2^-1 J1 Sigma eta`,
//! the kinetic energy is `T = 1/2 nu^T M nu + 1/2 phi_dot^T J_phi phi_dot`. Projecting
//! Newton's law onto `Sigma` removes the unknown lateral (no-slip) forces, since
//! `C1 Sigma = 0`, and gives
//!
//! ```text
//! h1(beta) eta_dot + Phi1(beta) zeta eta = Sigma^T E tau_phi          (4.13, corrected)
//! h1   = Sigma^T (M + E J_phi E^T) Sigma                              (4.14)
//! Phi1 = Sigma^T (M + E J_phi E^T) N(beta_c),   N = dSigma/dbeta_c    (4.15, 4.17, 4.18)
//! E    = J1^T J2^-1                                                   (4.16)
//! ```
//!
//! where `zeta = beta_c_dot`. The printed 4.13 reads `h1 Phi1_dot zeta eta`, which is not
//! even dimensionally consistent. Two terms vanish exactly and are correctly absent: the
//! frame-rotation term (`R R_dot^T` is skew and `M` is isotropic in x, y) and the term in
//! `J1_dot Sigma` (its rows are `beta_i_dot` times the rows of `C1`, and `C1 Sigma = 0`).
//!
//! # Distribution (4.19, 4.20, corrected)
//!
//! `L = h1 eta_dot + Phi1 zeta eta` (the printed 4.19/4.20 have `eta` where `eta_dot` is
//! meant) must equal `a . tau` with `a = Sigma^T E`. The thesis's "even" split
//! `tau_i = sign(a_i) tau_0` gives `tau_0 = L / sum |a_i|`: equal magnitudes. As printed,
//! with `H_i = L sign(a_i) / sigma` and `sigma = sum a_i`, it is `0/0` whenever
//! `sum a_i = 0` (rotation in place, where the front wheels roll backward), although the
//! result does not depend on `sigma` at all. [`distribute_torque`] uses the reduced form.

use nalgebra::{Matrix3x4, RowVector2};

use crate::{ChassisGeometry, RobotError, SteerLimits, WheelConfig};

/// How the drive effort `L` is split over the driven wheels.
///
/// ```
/// assert_eq!(braitenberg_robot::TorqueDistribution::default(),
///            braitenberg_robot::TorqueDistribution::EqualMagnitude);
/// ```
///
/// With the `serde` feature a value is its `snake_case` name, `"equal_magnitude"` or
/// `"minimum_norm"` (the names the Python bindings take):
///
/// ```
/// # #[cfg(feature = "serde")]
/// assert_eq!(serde_json::to_string(&braitenberg_robot::TorqueDistribution::MinimumNorm).unwrap(),
///            "\"minimum_norm\"");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum TorqueDistribution {
    /// The thesis's even distribution (4.19-4.20): `tau_i = sign(a_i) L / sum |a_j|`.
    #[default]
    EqualMagnitude,
    /// Least squares: `tau_i = a_i L / sum a_j^2`, the smallest `sum tau_i^2`.
    MinimumNorm,
}

/// Wheel torques of one tick and whether a torque limit cut them.
///
/// ```
/// let s = braitenberg_robot::TorqueSplit::default();
/// assert_eq!(s.torques_nm, [0.0; 4]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TorqueSplit {
    /// Drive torque of each wheel, positive driving it forward \[N m\].
    pub torques_nm: [f64; 4],
    /// `true` when some wheel hit its `max_torque_nm`; then all torques were scaled by the
    /// same factor (the split keeps its shape, the effort falls short).
    pub saturated: bool,
}

/// A wheel is on the ICR when its rolling coefficient (or its contact point's speed) is at most
/// this fraction of the largest of the four: 0 up to the rounding of `Sigma` and `E`.
pub const ON_ICR_RELATIVE: f64 = 1e-12;

/// Splits the effort `L` \[N m\] (the right-hand side of 4.19) over wheels with coefficients
/// `a_i = (Sigma^T E)_i` \[1/m\], then applies the torque limits (`None` = unlimited).
///
/// Wheels with `|a_i| <= ON_ICR_RELATIVE * max |a_j|` (on the ICR, where `a_i` is 0 up to
/// rounding, or undriven when you pass 0) get no torque and take no share of the effort; this
/// is the rule inverse kinematics uses for a wheel on the ICR (its contact point's speed at
/// most [`ON_ICR_RELATIVE`] times the fastest). If all `a_i` are zero the result is all zeros.
///
/// ```
/// use braitenberg_robot::{distribute_torque, TorqueDistribution};
/// // Rotation in place: front wheels roll backward (a < 0), rear forward. sum a = 0.
/// let a = [-2.0, 2.0, 2.0, -2.0];
/// let s = distribute_torque(&a, 8.0, TorqueDistribution::EqualMagnitude, &[None; 4]);
/// assert_eq!(s.torques_nm, [-1.0, 1.0, 1.0, -1.0]); // a . tau = 8
/// let s = distribute_torque(&a, 8.0, TorqueDistribution::EqualMagnitude, &[Some(0.5); 4]);
/// assert_eq!(s.torques_nm, [-0.5, 0.5, 0.5, -0.5]);
/// assert!(s.saturated);
/// ```
#[inline]
pub fn distribute_torque(
    a: &[f64; 4],
    effort: f64,
    distribution: TorqueDistribution,
    max_torque_nm: &[Option<f64>; 4],
) -> TorqueSplit {
    let mut torques = [0.0; 4];
    // A coefficient that is a rounding residue of 0 (the wheel on the ICR) is 0: with the even
    // split it would otherwise take a full +-tau0 for a wheel that does not roll.
    let largest = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let a = a.map(|ai| {
        if ai.abs() <= ON_ICR_RELATIVE * largest {
            0.0
        } else {
            ai
        }
    });
    match distribution {
        TorqueDistribution::EqualMagnitude => {
            let sum_abs: f64 = a.iter().map(|x| x.abs()).sum();
            if sum_abs > 0.0 && sum_abs.is_finite() {
                let tau0 = effort / sum_abs;
                for (t, &ai) in torques.iter_mut().zip(&a) {
                    *t = if ai > 0.0 {
                        tau0
                    } else if ai < 0.0 {
                        -tau0
                    } else {
                        0.0
                    };
                }
            }
        }
        TorqueDistribution::MinimumNorm => {
            let sum_sq: f64 = a.iter().map(|x| x * x).sum();
            if sum_sq > 0.0 && sum_sq.is_finite() {
                for (t, &ai) in torques.iter_mut().zip(&a) {
                    *t = ai * effort / sum_sq;
                }
            }
        }
    }
    let mut scale: f64 = 1.0;
    for (t, lim) in torques.iter().zip(max_torque_nm) {
        if let Some(lim) = lim
            && t.abs() > *lim
        {
            scale = scale.min(lim / t.abs());
        }
    }
    let saturated = scale < 1.0;
    if saturated {
        for t in &mut torques {
            *t *= scale;
        }
    }
    TorqueSplit {
        torques_nm: torques,
        saturated,
    }
}

/// [`distribute_torque`] for inputs from outside the model: every coefficient, the effort and
/// every limit must be finite, and each limit `>= 0` (a negative limit would give torques of
/// the wrong sign).
///
/// ```
/// use braitenberg_robot::{try_distribute_torque, TorqueDistribution};
/// let a = [-2.0, 2.0, 2.0, -2.0];
/// let e = try_distribute_torque(&a, 8.0, TorqueDistribution::EqualMagnitude, &[Some(-1.0); 4]);
/// assert!(e.unwrap_err().to_string().starts_with("max_torque_nm[0] = -1 is invalid"));
/// ```
///
/// # Errors
/// [`RobotError::NonFinite`] naming `a[i]`, `effort_nm` or `max_torque_nm[i]`;
/// [`RobotError::InvalidParameter`] for a negative limit.
pub fn try_distribute_torque(
    a: &[f64; 4],
    effort: f64,
    distribution: TorqueDistribution,
    max_torque_nm: &[Option<f64>; 4],
) -> Result<TorqueSplit, crate::RobotError> {
    const A: [&str; 4] = ["a[0]", "a[1]", "a[2]", "a[3]"];
    const LIMIT: [&str; 4] = [
        "max_torque_nm[0]",
        "max_torque_nm[1]",
        "max_torque_nm[2]",
        "max_torque_nm[3]",
    ];
    for (name, &ai) in A.iter().zip(a) {
        crate::check_finite(name, ai)?;
    }
    crate::check_finite("effort_nm", effort)?;
    for (name, lim) in LIMIT.iter().zip(max_torque_nm) {
        if let Some(l) = *lim {
            crate::check_finite(name, l)?;
            if l < 0.0 {
                return Err(crate::RobotError::InvalidParameter {
                    field: name,
                    value: l,
                    requirement: ">= 0 N m (a torque limit; None for no limit)",
                });
            }
        }
    }
    let split = distribute_torque(a, effort, distribution, max_torque_nm);
    if split.torques_nm.iter().all(|t| t.is_finite()) {
        Ok(split)
    } else {
        Err(crate::RobotError::InvalidParameter {
            field: "a",
            value: a.iter().map(|x| x.abs()).sum(),
            requirement: "large enough (sum of |a_i|) that effort_nm / sum |a_i| stays finite; \
                          coefficients this small mean wheels on the ICR: pass 0 for them",
        })
    }
}

/// Equations 4.19-4.20 exactly as printed (with `eta_dot` for `eta`): `H_i = L sign(a_i) /
/// sigma`, `sigma = sum a_i`, `tau_0 = L / (a . H)`, `tau = H tau_0`. Kept to document the
/// printed form: it returns `None` where it divides by zero (`sum a_i = 0`, e.g. rotation
/// in place, or `L = 0`), and otherwise equals [`distribute_torque`]'s
/// [`TorqueDistribution::EqualMagnitude`].
///
/// ```
/// use braitenberg_robot::printed_even_distribution;
/// assert_eq!(printed_even_distribution(&[-2.0, 2.0, 2.0, -2.0], 8.0), None);
/// let t = printed_even_distribution(&[1.0, 1.0, 1.0, 1.0], 8.0).unwrap();
/// assert_eq!(t, [2.0; 4]);
/// ```
pub fn printed_even_distribution(a: &[f64; 4], effort: f64) -> Option<[f64; 4]> {
    let sigma: f64 = a.iter().sum();
    let h = a.map(|ai| effort * sign0(ai) / sigma);
    let aeh: f64 = a.iter().zip(&h).map(|(x, y)| x * y).sum();
    let tau0 = effort / aeh;
    let tau = h.map(|hi| hi * tau0);
    tau.iter().all(|t| t.is_finite()).then_some(tau)
}

fn sign0(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Per-wheel data the tick needs, flattened for speed (shared by all drives).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WheelSet {
    pub(crate) count: usize,
    pub(crate) pos: [(f64, f64); 4],
    pub(crate) radius: [f64; 4],
    pub(crate) inv_radius: [f64; 4],
    pub(crate) inertia: [f64; 4],
    pub(crate) driven: [bool; 4],
    pub(crate) max_torque: [Option<f64>; 4],
    pub(crate) max_speed: [Option<f64>; 4],
    pub(crate) steer: [SteerLimits; 4],
}

impl WheelSet {
    pub(crate) fn from_configs(w: &[WheelConfig; 4]) -> Self {
        Self {
            count: 4,
            pos: w.map(|c| c.position_m()),
            radius: w.map(|c| c.radius_m),
            inv_radius: w.map(|c| 1.0 / c.radius_m),
            inertia: w.map(|c| c.spin_inertia()),
            driven: w.map(|c| c.driven),
            max_torque: w.map(|c| c.max_torque_nm),
            max_speed: w.map(|c| c.max_speed_radps),
            steer: w.map(|c| c.steer),
        }
    }
}

/// Inputs of the per-tick torque computation.
pub(crate) struct TickMotion<'a> {
    pub(crate) mass_kg: f64,
    pub(crate) yaw_inertia_kgm2: f64,
    /// `(cos, sin)` of each steer angle.
    pub(crate) steer_dirs: &'a [(f64, f64); 4],
    pub(crate) twist_prev: [f64; 3],
    pub(crate) twist: [f64; 3],
    pub(crate) spins_prev: &'a [f64; 4],
    pub(crate) spins: &'a [f64; 4],
    pub(crate) dt_s: f64,
}

/// Computed torque for a drive with one degree of mobility (4WS, car-like): projects
/// `F = M a` plus the wheels' spin inertia onto the current direction of motion `s`
/// (the twist, which is parallel to `Sigma`), so the no-slip forces drop out:
/// `sum_i (J1_i s / r_i) tau_i = s^T F + sum_i (J1_i s / r_i) I_w phi_ddot_i`.
///
/// For a constant `beta_c` this is exactly `h1 eta_dot` (4.13); with the steering moving it
/// is its first-order finite-difference form (`Phi1 zeta eta` comes from `a` changing
/// direction between ticks). Returns the split, the effort along `s` and `s`.
// Inlined into the tick, see `ik_scaled`.
#[allow(clippy::inline_always)]
#[inline(always)]
pub(crate) fn tick_torques_one_dof(
    set: &WheelSet,
    m: &TickMotion<'_>,
    distribution: TorqueDistribution,
) -> (TorqueSplit, f64, [f64; 3]) {
    let s = if m.twist.iter().any(|x| *x != 0.0) {
        m.twist
    } else {
        m.twist_prev
    };
    if s.iter().all(|x| *x == 0.0) {
        return (TorqueSplit::default(), 0.0, s);
    }
    let inv_dt = 1.0 / m.dt_s;
    let acc = [
        (m.twist[0] - m.twist_prev[0]) * inv_dt,
        (m.twist[1] - m.twist_prev[1]) * inv_dt,
        (m.twist[2] - m.twist_prev[2]) * inv_dt,
    ];
    let w = 0.5 * (m.twist[2] + m.twist_prev[2]);
    let vx = 0.5 * (m.twist[0] + m.twist_prev[0]);
    let vy = 0.5 * (m.twist[1] + m.twist_prev[1]);
    let force = [
        m.mass_kg * (acc[0] - w * vy),
        m.mass_kg * (acc[1] + w * vx),
        m.yaw_inertia_kgm2 * acc[2],
    ];
    let mut effort = s[0] * force[0] + s[1] * force[1] + s[2] * force[2];
    let mut a = [0.0; 4];
    for (i, a_i) in a.iter_mut().enumerate().take(set.count) {
        let (cb, sb) = m.steer_dirs[i];
        let (x, y) = set.pos[i];
        // J1 row i: [cos b, sin b, x sin b - y cos b] = [cos b, sin b, l sin(b - gamma)].
        let ai = (cb * s[0] + sb * s[1] + (x * sb - y * cb) * s[2]) * set.inv_radius[i];
        let phi_ddot = (m.spins[i] - m.spins_prev[i]) * inv_dt;
        effort += ai * set.inertia[i] * phi_ddot;
        if set.driven[i] {
            *a_i = ai;
        }
    }
    (
        distribute_torque(&a, effort, distribution, &set.max_torque),
        effort,
        s,
    )
}

impl ChassisGeometry {
    /// `E = J1(beta)^T J2^-1` of equation 4.16 \[1/m\] for the four wheel angles.
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let e = c.e_matrix(&[0.0; 4]);
    /// assert!((e[(0, 0)] - 1.0 / 0.2).abs() < 1e-12); // cos(0) / r
    /// ```
    pub fn e_matrix(&self, beta_rad: &[f64; 4]) -> Matrix3x4<f64> {
        let j1 = self.j1(beta_rad);
        let mut e = j1.transpose();
        for i in 0..4 {
            let r = self.set.radius[i];
            e.column_mut(i).unscale_mut(r);
        }
        e
    }

    /// `a = Sigma^T E`, the coefficients of the wheel torques in 4.19 \[1/s... per unit
    /// `eta`: m/m = 1\], for the pair `(beta_1, beta_2)` with `beta_3, beta_4` from
    /// [`ChassisGeometry::betas_from_pair`].
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let a = c.effort_coefficients(0.0, 0.0);
    /// // Straight ahead every wheel rolls at Sigma_x per unit eta: a_i = Sigma_x / r.
    /// let sx = c.sigma(0.0, 0.0).x;
    /// assert!(a.iter().all(|ai| (ai - sx / 0.2).abs() < 1e-12));
    /// ```
    pub fn effort_coefficients(&self, beta_1_rad: f64, beta_2_rad: f64) -> [f64; 4] {
        let betas = self.betas_from_pair(beta_1_rad, beta_2_rad);
        let s = self.sigma(beta_1_rad, beta_2_rad);
        let a = s.transpose() * self.e_matrix(&betas);
        [a[0], a[1], a[2], a[3]]
    }

    /// The generalized mass matrix `M + E J_phi E^T` (3x3).
    fn generalized_mass(&self, betas: &[f64; 4]) -> nalgebra::Matrix3<f64> {
        let e = self.e_matrix(betas);
        let mut ej = e;
        for i in 0..4 {
            ej.column_mut(i).scale_mut(self.set.inertia[i]);
        }
        self.mass_matrix() + ej * e.transpose()
    }

    /// `h1(beta) = Sigma^T (M + E J_phi E^T) Sigma` of equation 4.14 \[kg m^2\] (> 0 unless
    /// `Sigma` vanishes).
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let s = c.sigma(0.0, 0.0).x;
    /// // Straight ahead: (m + 4 I_w / r^2) Sigma_x^2, with I_w / r^2 = m_w / 2 = 1 kg.
    /// assert!((c.h1(0.0, 0.0) - (33.0 + 4.0) * s * s).abs() < 1e-9);
    /// ```
    pub fn h1(&self, beta_1_rad: f64, beta_2_rad: f64) -> f64 {
        let betas = self.betas_from_pair(beta_1_rad, beta_2_rad);
        let s = self.sigma(beta_1_rad, beta_2_rad);
        (s.transpose() * self.generalized_mass(&betas) * s)[0]
    }

    /// `Phi1(beta) = Sigma^T (M + E J_phi E^T) N(beta_c)` of equation 4.15 \[kg m^2 per rad\].
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let p = c.phi1(0.2, 0.2);
    /// assert!(p[0].is_finite() && p[1].is_finite());
    /// ```
    pub fn phi1(&self, beta_1_rad: f64, beta_2_rad: f64) -> RowVector2<f64> {
        let betas = self.betas_from_pair(beta_1_rad, beta_2_rad);
        let s = self.sigma(beta_1_rad, beta_2_rad);
        s.transpose()
            * self.generalized_mass(&betas)
            * self.sigma_derivative(beta_1_rad, beta_2_rad)
    }

    /// The effort `L = h1 eta_dot + Phi1 zeta eta` of the corrected 4.13/4.19 \[N m\]:
    /// `eta` \[1/s\], `eta_dot` \[1/s^2\], `zeta = (beta_1_dot, beta_2_dot)` \[rad/s\].
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] if an input is NaN or infinite.
    ///
    /// ```
    /// let c = braitenberg_robot::ChassisGeometry::thesis();
    /// let l = c.drive_effort(0.0, 0.0, 1.0, 2.0, [0.0, 0.0]).unwrap();
    /// assert!((l - 2.0 * c.h1(0.0, 0.0)).abs() < 1e-12);
    /// ```
    pub fn drive_effort(
        &self,
        beta_1_rad: f64,
        beta_2_rad: f64,
        eta: f64,
        eta_dot: f64,
        zeta_radps: [f64; 2],
    ) -> Result<f64, RobotError> {
        crate::error::finite("beta_1_rad", beta_1_rad)?;
        crate::error::finite("beta_2_rad", beta_2_rad)?;
        crate::error::finite("eta", eta)?;
        crate::error::finite("eta_dot", eta_dot)?;
        crate::error::finite("zeta_radps[0]", zeta_radps[0])?;
        crate::error::finite("zeta_radps[1]", zeta_radps[1])?;
        let phi = self.phi1(beta_1_rad, beta_2_rad);
        Ok(self.h1(beta_1_rad, beta_2_rad) * eta_dot
            + (phi[0] * zeta_radps[0] + phi[1] * zeta_radps[1]) * eta)
    }

    /// Computed-torque wheel torques (4.19-4.20, corrected) for the thesis inputs, with this
    /// chassis's torque limits.
    ///
    /// # Errors
    /// [`RobotError::NonFinite`] if an input is NaN or infinite.
    ///
    /// ```
    /// use braitenberg_robot::{ChassisGeometry, TorqueDistribution};
    /// let c = ChassisGeometry::thesis();
    /// let s = c.computed_torques(0.0, 0.0, 1.0, 1.0, [0.0; 2], TorqueDistribution::EqualMagnitude).unwrap();
    /// let a = c.effort_coefficients(0.0, 0.0);
    /// let l: f64 = a.iter().zip(&s.torques_nm).map(|(a, t)| a * t).sum();
    /// assert!((l - c.h1(0.0, 0.0)).abs() < 1e-9);
    /// ```
    pub fn computed_torques(
        &self,
        beta_1_rad: f64,
        beta_2_rad: f64,
        eta: f64,
        eta_dot: f64,
        zeta_radps: [f64; 2],
        distribution: TorqueDistribution,
    ) -> Result<TorqueSplit, RobotError> {
        let effort = self.drive_effort(beta_1_rad, beta_2_rad, eta, eta_dot, zeta_radps)?;
        let mut a = self.effort_coefficients(beta_1_rad, beta_2_rad);
        for (ai, d) in a.iter_mut().zip(self.set.driven) {
            if !d {
                *ai = 0.0;
            }
        }
        Ok(distribute_torque(
            &a,
            effort,
            distribution,
            &self.set.max_torque,
        ))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn equal_magnitude_skips_wheels_on_the_icr() {
        let s = distribute_torque(
            &[0.0, 1.0, -1.0, 2.0],
            4.0,
            TorqueDistribution::EqualMagnitude,
            &[None; 4],
        );
        assert_eq!(s.torques_nm, [0.0, 1.0, -1.0, 1.0]);
    }

    #[test]
    fn all_zero_coefficients_give_zero_torque() {
        for d in [
            TorqueDistribution::EqualMagnitude,
            TorqueDistribution::MinimumNorm,
        ] {
            let s = distribute_torque(&[0.0; 4], 4.0, d, &[None; 4]);
            assert_eq!(s.torques_nm, [0.0; 4]);
        }
    }

    #[test]
    fn printed_equals_reduced_form_where_defined() {
        let a = [0.5, 1.5, 2.0, -0.7];
        let p = printed_even_distribution(&a, 3.0).unwrap();
        let r = distribute_torque(&a, 3.0, TorqueDistribution::EqualMagnitude, &[None; 4]);
        for (x, y) in p.iter().zip(r.torques_nm) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn h1_is_positive_where_sigma_is_not_zero() {
        let c = ChassisGeometry::thesis();
        for k in -20..20 {
            let b = f64::from(k) * 0.15;
            if c.sigma(b, 0.3).norm() > 1e-6 {
                assert!(c.h1(b, 0.3) > 0.0);
            }
        }
    }
}
