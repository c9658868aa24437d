//! Arbitration (section 2.2.1.1): a strict hierarchy.

use crate::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Limits, channels};
use crate::behavior::{Coordinated, MotionCommand};

/// One rung of a [`PriorityArbiter`]'s hierarchy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PriorityLevel {
    /// Index of the behaviour (registration order).
    pub behavior: usize,
    /// The behaviour is active only if it commands a steer with `|steer| >=` this \[rad\]
    /// (0: any command counts; obstacle avoidance says "ahead" when nothing is near, so give it
    /// a threshold).
    pub min_abs_steer_rad: f64,
    /// The behaviour is active only if it commands a speed with `|speed| >=` this \[m/s\]
    /// (0: no speed test).
    pub min_abs_speed_mps: f64,
}

impl PriorityLevel {
    /// A level without thresholds.
    pub fn new(behavior: usize) -> Self {
        Self {
            behavior,
            min_abs_steer_rad: 0.0,
            min_abs_speed_mps: 0.0,
        }
    }

    /// The same level with a steer threshold \[rad\].
    pub fn with_min_abs_steer(mut self, rad: f64) -> Self {
        self.min_abs_steer_rad = rad;
        self
    }

    /// Whether `cmd` with `gain` counts as active at this level.
    pub fn is_active(&self, cmd: &MotionCommand, gain: f64) -> bool {
        if gain <= 0.0 || *cmd == MotionCommand::NONE {
            return false;
        }
        if self.min_abs_steer_rad > 0.0
            && !cmd
                .steer_rad
                .is_some_and(|s| s.abs() >= self.min_abs_steer_rad)
        {
            return false;
        }
        if self.min_abs_speed_mps > 0.0
            && !cmd
                .speed_mps
                .is_some_and(|v| v.abs() >= self.min_abs_speed_mps)
        {
            return false;
        }
        true
    }
}

/// Strict hierarchy: the highest level whose response is active wins, and its gained command
/// is used. Channels the winner does not command (a steer-only avoidance says nothing about
/// speed) come from the next active levels down, in order; channels nobody commands are 0.
/// Behaviours that are on no level never win. Then [`Limits`] apply.
///
/// ```
/// use braitenberg_control::coordination::{Limits, PriorityArbiter, PriorityLevel};
/// use braitenberg_control::MotionCommand;
/// let mut p = PriorityArbiter::new(
///     vec![PriorityLevel::new(0).with_min_abs_steer(0.05), PriorityLevel::new(1)],
///     Limits::default(),
/// );
/// let r = [MotionCommand::steer(-0.6), MotionCommand::speed_steer(0.8, 0.3)];
/// let c = p.arbitrate(&r, &[1.0, 1.0]);
/// assert_eq!((c.speed_mps, c.steer_rad, p.winner()), (0.8, -0.6, Some(0)));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PriorityArbiter {
    levels: Vec<PriorityLevel>,
    limits: Limits,
    winner: Option<usize>,
}

impl PriorityArbiter {
    /// Levels from highest to lowest priority.
    pub fn new(levels: Vec<PriorityLevel>, limits: Limits) -> Self {
        Self {
            levels,
            limits,
            winner: None,
        }
    }

    /// The levels, highest first.
    pub fn levels(&self) -> &[PriorityLevel] {
        &self.levels
    }

    /// The behaviour that won the last tick, if any.
    pub fn winner(&self) -> Option<usize> {
        self.winner
    }

    /// The coordinated command.
    pub fn arbitrate(&mut self, responses: &[MotionCommand], gains: &[f64]) -> Coordinated {
        let mut out = [None; 3];
        self.winner = None;
        for level in &self.levels {
            let (Some(cmd), Some(&g)) = (responses.get(level.behavior), gains.get(level.behavior))
            else {
                continue;
            };
            if !level.is_active(cmd, g) {
                continue;
            }
            self.winner.get_or_insert(level.behavior);
            for (o, c) in out.iter_mut().zip(channels(&cmd.scaled(g))) {
                if o.is_none() {
                    *o = c;
                }
            }
            if out.iter().all(Option::is_some) {
                break;
            }
        }
        self.limits.apply_channels(out)
    }
}

coordinator_from_responses!(
    PriorityArbiter,
    "priority",
    arbitrate,
    reset = |p| p.winner = None
);
