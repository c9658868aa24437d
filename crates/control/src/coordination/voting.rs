//! Voting (section 2.2.1.1, figure 2-22; DAMN, Rosenblatt): the response with most votes.

use super::{Limits, gained_steers, mean_speed_and_yaw_sum};
use crate::behavior::{Coordinated, MotionCommand};
use crate::prelude::*;

/// A discrete set of `angles` steer angles evenly spread over `[-steer_limit_rad,
/// steer_limit_rad]`. Every behaviour that commands a steer and has gain > 0 votes for every
/// angle `a` with `gain * exp(-((a - steer) / spread_rad)^2 / 2)`; the angle with most votes
/// wins (ties: the first, i.e. the rightmost). Speed is the gain-weighted mean of the
/// commanded speeds (gain > 0), yaw rate the sum of gained yaw rates. Then [`Limits`] apply.
///
/// ```
/// use braitenberg_control::coordination::{Limits, Voting};
/// use braitenberg_control::MotionCommand;
/// let mut v = Voting::new(Limits::default(), 31, 0.2);
/// let c = v.vote(&[MotionCommand::steer(0.5), MotionCommand::steer(-0.5)], &[1.0, 2.0]);
/// assert!((c.steer_rad + core::f64::consts::PI / 6.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Voting {
    limits: Limits,
    spread_rad: f64,
    votes: Vec<f64>,
}

impl Voting {
    /// `angles` candidate steers (at least 2), bells of standard deviation `spread_rad`.
    pub fn new(limits: Limits, angles: usize, spread_rad: f64) -> Self {
        Self {
            limits,
            spread_rad,
            votes: vec![0.0; angles.max(2)],
        }
    }

    /// The candidate steer `k` \[rad\].
    pub fn angle(&self, k: usize) -> f64 {
        let lim = self.limits.steer_limit_rad;
        -lim + 2.0 * lim * k as f64 / (self.votes.len() - 1) as f64
    }

    /// The votes of the last tick, one per candidate angle.
    pub fn votes(&self) -> &[f64] {
        &self.votes
    }

    /// The coordinated command.
    pub fn vote(&mut self, responses: &[MotionCommand], gains: &[f64]) -> Coordinated {
        let mut best = (f64::NEG_INFINITY, 0);
        for k in 0..self.votes.len() {
            let a = self.angle(k);
            let mut total = 0.0;
            for (s, g) in gained_steers(responses, gains) {
                let z = (a - s) / self.spread_rad;
                total += g * libm::exp(-0.5 * z * z);
            }
            self.votes[k] = total;
            if total > best.0 {
                best = (total, k);
            }
        }
        let steer = if best.0 > 0.0 {
            self.angle(best.1)
        } else {
            0.0
        };
        let (speed, yaw_rate) = mean_speed_and_yaw_sum(responses, gains);
        self.limits.apply(speed, steer, yaw_rate)
    }
}

coordinator_from_responses!(Voting, "voting", vote, reset = |v| v.votes.fill(0.0));
