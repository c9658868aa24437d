//! The command filter of the steering stage: what keeps a switching behaviour from making the
//! drive chatter.
//!
//! Behaviours switch: an obstacle at the edge of a sonar cone is seen on one tick and not on
//! the next, so avoid obstacle's steer jumps between its answer and nothing, and the summed
//! command flips sign tick after tick (the thesis's figure 3-14 run does this about 94 times a
//! second at 10 ms ticks, 377 at 2.5 ms: locked to the tick). Passed on, that reverses the
//! wheels every tick. Control engineers put a low-pass on such a command; this one is a
//! critically damped second-order low-pass (two first-order lags of time constant `tau`) on
//! the steer angle (through its shortest way round, so `+pi` and `-pi` are neighbours) and on
//! the yaw rate. Two lags rather than one, because with one lag a relay (a behaviour switching
//! on and off) in the loop still oscillates at a rate set by the tick (`~1/sqrt(tau dt)`);
//! with two, the oscillation's phase is made by the filter and its rate by `tau`, not by `dt`.
//! The lags are exact discretisations (`1 - exp(-dt/tau)`), so a run at 2.5 ms and one at 10 ms
//! see the same filter. The speed is not filtered: the drive's ramp
//! (`braitenberg_robot::MotionLimits`) limits how fast it changes.
//!
//! ```
//! use braitenberg_control::{CommandFilter, Coordinated};
//! let mut f = CommandFilter::new(0.1).unwrap();
//! // A command flipping sign every 10 ms tick comes out as a small ripple about its mean.
//! let mut out = Vec::new();
//! for k in 0..200 {
//!     let steer_rad = if k % 2 == 0 { -0.48 } else { 0.99 };
//!     out.push(f.apply(&Coordinated { speed_mps: 0.5, steer_rad, yaw_rate_radps: 0.0 }, 0.01).steer_rad);
//! }
//! let last = &out[150..];
//! let (lo, hi) = last.iter().fold((f64::MAX, f64::MIN), |(l, h), &s| (l.min(s), h.max(s)));
//! assert!((0.2..0.3).contains(&lo) && hi - lo < 0.02, "{lo} {hi}");
//! ```

use serde::{Deserialize, Serialize};

use crate::behavior::Coordinated;
use crate::error::ControlError;
use crate::validate;

/// The default time constant of each lag \[s\].
pub const DEFAULT_COMMAND_FILTER_S: f64 = 0.1;

/// A critically damped second-order low-pass on the coordinated steer and yaw rate (see the
/// module docs). In a scenario: `command_filter = { time_constant_s = 0.1 }`; 0 switches it
/// off (the thesis's idealised controller).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandFilter {
    /// Time constant of each of the two lags \[s\] (finite, >= 0; 0 passes the command on).
    pub time_constant_s: f64,
    /// The first lag's state.
    #[serde(skip)]
    first: Coordinated,
    /// The second lag's state (the output).
    #[serde(skip)]
    second: Coordinated,
    /// The tick length and lag factor of the last tick (the factor is computed once per `dt`).
    #[serde(skip)]
    factor: (f64, f64),
}

/// Two filters are equal when they are set alike (their state is not compared).
impl PartialEq for CommandFilter {
    fn eq(&self, other: &Self) -> bool {
        self.time_constant_s == other.time_constant_s
    }
}

impl Default for CommandFilter {
    fn default() -> Self {
        Self::at_rest(DEFAULT_COMMAND_FILTER_S)
    }
}

/// Steer 0, yaw rate 0.
const REST: Coordinated = Coordinated {
    speed_mps: 0.0,
    steer_rad: 0.0,
    yaw_rate_radps: 0.0,
};

impl CommandFilter {
    /// No filter: the command is passed on as it is.
    pub const OFF: Self = Self::at_rest(0.0);

    /// Lags of `time_constant_s` at rest, unchecked.
    const fn at_rest(time_constant_s: f64) -> Self {
        Self {
            time_constant_s,
            first: REST,
            second: REST,
            factor: (f64::NAN, 0.0),
        }
    }

    /// A filter with lags of `time_constant_s`, at rest (steer 0, yaw rate 0).
    ///
    /// # Errors
    /// As [`CommandFilter::validate`].
    pub fn new(time_constant_s: f64) -> Result<Self, ControlError> {
        let f = Self::at_rest(time_constant_s);
        f.validate()?;
        Ok(f)
    }

    /// Whether the filter passes commands on unchanged.
    pub fn is_off(&self) -> bool {
        self.time_constant_s == 0.0
    }

    /// Checks the time constant.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] (`command_filter.time_constant_s`) unless it is finite and
    /// `>= 0`.
    pub fn validate(&self) -> Result<(), ControlError> {
        validate::non_negative("command_filter.time_constant_s", self.time_constant_s)
            .map_err(|e| e.with_hint("0 switches the filter off"))?;
        Ok(())
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.first = REST;
        self.second = REST;
    }

    /// The filtered command for this tick of `dt_s` \[s\].
    #[inline]
    pub fn apply(&mut self, c: &Coordinated, dt_s: f64) -> Coordinated {
        if self.is_off() {
            return *c;
        }
        if self.factor.0.to_bits() != dt_s.to_bits() {
            self.factor = (dt_s, -libm::expm1(-dt_s / self.time_constant_s));
        }
        let a = self.factor.1;
        let lag = |state: &mut Coordinated, input: &Coordinated| {
            state.steer_rad = braitenberg_robot::wrap_angle(
                state.steer_rad
                    + a * braitenberg_robot::wrap_angle(input.steer_rad - state.steer_rad),
            );
            state.yaw_rate_radps += a * (input.yaw_rate_radps - state.yaw_rate_radps);
        };
        lag(&mut self.first, c);
        let first = self.first;
        lag(&mut self.second, &first);
        Coordinated {
            speed_mps: c.speed_mps,
            steer_rad: self.second.steer_rad,
            yaw_rate_radps: self.second.yaw_rate_radps,
        }
    }
}
