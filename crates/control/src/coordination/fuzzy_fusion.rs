//! Fuzzy command fusion (section 2.2.1.2: "the behaviors and responses are processed as fuzzy
//! sets").

use super::{Limits, gained_steers, mean_speed_and_yaw_sum};
use crate::behavior::{Coordinated, MotionCommand};

/// Each behaviour's steer becomes a fuzzy set over the steer universe
/// `[-steer_limit_rad, steer_limit_rad]`: a triangle centred on its (raw) steer, half-width
/// `half_width_rad`, height = its gain divided by the largest positive gain. The sets are
/// united (max) and the union defuzzified by centroid, computed directly on `resolution`
/// evenly spaced samples of the universe (no fuzzy-crate system is needed for sets that
/// change every tick). Behaviours with gain <= 0 take no part.
///
/// Speed is the gain-weighted mean of the commanded speeds (behaviours with gain > 0), yaw
/// rate the sum of gained yaw rates; then [`Limits`] apply. No steer set: steer 0.
///
/// ```
/// use braitenberg_control::coordination::{FuzzyFusion, Limits};
/// use braitenberg_control::MotionCommand;
/// let mut f = FuzzyFusion::new(Limits::default(), 0.3, 2001);
/// // Two disjoint triangles at -0.5 (height 1) and +0.5 (height 0.5):
/// // centroid = (1 * -0.5 + 0.5 * 0.5) / 1.5 = -1/6.
/// let c = f.fuse(&[MotionCommand::steer(-0.5), MotionCommand::steer(0.5)], &[2.0, 1.0]);
/// assert!((c.steer_rad + 1.0 / 6.0).abs() < 1e-3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyFusion {
    limits: Limits,
    half_width_rad: f64,
    resolution: usize,
}

impl FuzzyFusion {
    /// Fusion with triangles of half-width `half_width_rad` \[rad\], sampled at `resolution`
    /// points (at least 3).
    pub fn new(limits: Limits, half_width_rad: f64, resolution: usize) -> Self {
        Self {
            limits,
            half_width_rad,
            resolution: resolution.max(3),
        }
    }

    /// The coordinated command.
    pub fn fuse(&mut self, responses: &[MotionCommand], gains: &[f64]) -> Coordinated {
        let g_max = gained_steers(responses, gains)
            .map(|(_, g)| g)
            .fold(0.0_f64, f64::max);
        let lim = self.limits.steer_limit_rad;
        let n = self.resolution;
        let step = 2.0 * lim / (n - 1) as f64;
        let (mut num, mut den) = (0.0, 0.0);
        if g_max > 0.0 {
            for k in 0..n {
                let x = -lim + step * k as f64;
                let mut mu = 0.0_f64;
                for (s, g) in gained_steers(responses, gains) {
                    let t = 1.0 - (x - s).abs() / self.half_width_rad;
                    if t > 0.0 {
                        mu = mu.max(t * g / g_max);
                    }
                }
                num += mu * x;
                den += mu;
            }
        }
        let steer = if den > 0.0 { num / den } else { 0.0 };
        let (speed, yaw_rate) = mean_speed_and_yaw_sum(responses, gains);
        self.limits.apply(speed, steer, yaw_rate)
    }
}

coordinator_from_responses!(FuzzyFusion, "fuzzy_fusion", fuse);
