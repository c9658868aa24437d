//! Wander: seeded random steer and positive speed (section 5.1.6).

use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::prelude::*;
use crate::rng::SimRng;

/// The parameters of [`Wander`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WanderParams {
    /// Seed of the random stream.
    pub seed: u64,
    /// A new random target every `period_s` \[s\] (> 0).
    pub period_s: f64,
    /// Time constant of the first-order filter towards the target \[s\] (>= 0; 0 jumps).
    pub time_constant_s: f64,
    /// Targets steer uniformly in `[-max_steer_rad, max_steer_rad]` \[rad\].
    pub max_steer_rad: f64,
    /// Lowest target speed \[m/s\] (> 0).
    pub min_speed_mps: f64,
    /// Highest target speed \[m/s\] (>= `min_speed_mps`).
    pub max_speed_mps: f64,
}

impl Default for WanderParams {
    /// Seed 0, a new target every 2 s, 1 s filter, steer within ±pi/4, speed 0.2..0.6 m/s.
    fn default() -> Self {
        Self {
            seed: 0,
            period_s: 2.0,
            time_constant_s: 1.0,
            max_steer_rad: core::f64::consts::FRAC_PI_4,
            min_speed_mps: 0.2,
            max_speed_mps: 0.6,
        }
    }
}

/// Random steer and random positive speed, smooth and deterministic.
///
/// Every `period_s` a new target `(speed, steer)` is drawn from the seeded [`SimRng`] (first
/// at the first call); the output follows it through a first-order filter
/// `x += dt / (tau + dt) * (target - x)`, starting from steer 0 and speed `min_speed_mps`.
/// The same seed and tick sequence give the same outputs.
///
/// ```
/// use braitenberg_control::behaviors::{Wander, WanderParams};
/// let w = Wander::new(WanderParams { seed: 3, ..WanderParams::default() });
/// assert_eq!(w.params().seed, 3);
/// ```
#[derive(Debug, Clone)]
pub struct Wander {
    name: String,
    params: WanderParams,
    rng: SimRng,
    next_draw_s: Option<f64>,
    target: (f64, f64),
    state: (f64, f64),
}

impl Wander {
    /// Wander with `params`, taken as given (a [`WanderSpec`](super::WanderSpec) checks them
    /// when built).
    pub fn new(params: WanderParams) -> Self {
        Self {
            name: "wander".into(),
            params,
            rng: SimRng::seed_from_u64(params.seed),
            next_draw_s: None,
            target: (params.min_speed_mps, 0.0),
            state: (params.min_speed_mps, 0.0),
        }
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The parameters.
    pub fn params(&self) -> &WanderParams {
        &self.params
    }

    /// The current target `(speed [m/s], steer [rad])`.
    pub fn target(&self) -> (f64, f64) {
        self.target
    }

    fn draw(&mut self) {
        let p = &self.params;
        let speed = p.min_speed_mps + (p.max_speed_mps - p.min_speed_mps) * self.rng.next_f64();
        let steer = p.max_steer_rad * (2.0 * self.rng.next_f64() - 1.0);
        self.target = (speed, steer);
    }
}

impl Behavior for Wander {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        let t = perception.t_s;
        let period = self.params.period_s;
        match self.next_draw_s {
            None => {
                self.draw();
                self.next_draw_s = Some(t + period);
            }
            Some(mut next) => {
                // Catch up by whole periods (a long tick draws once per period missed).
                let mut draws = 0;
                while t >= next && draws < 1_000 {
                    self.draw();
                    next += period;
                    draws += 1;
                }
                if t >= next {
                    next = t + period;
                }
                self.next_draw_s = Some(next);
            }
        }
        let tau = self.params.time_constant_s;
        let dt = perception.dt_s.max(0.0);
        let alpha = if tau > 0.0 { dt / (tau + dt) } else { 1.0 };
        self.state.0 += alpha * (self.target.0 - self.state.0);
        self.state.1 += alpha * (self.target.1 - self.state.1);
        MotionCommand::speed_steer(self.state.0, self.state.1)
    }

    fn reset(&mut self) {
        let name = core::mem::take(&mut self.name);
        *self = Self::new(self.params);
        self.name = name;
    }
}
