//! The thesis's adder (section 5.1.8): gained speeds and steers summed separately.

use serde::{Deserialize, Serialize};

use super::Limits;
use crate::behavior::{Coordinated, MotionCommand};

/// How the adder normalises its sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalization {
    /// Plain sums (the thesis).
    #[default]
    None,
    /// Each sum divided by the sum of `|gain|` of the behaviours that contributed to it (a
    /// gain-weighted mean).
    GainSum,
}

/// Cooperative coordination by addition (sections 2.2.1.2 and 5.1.8).
///
/// - speed = sum of `gain * speed` over the behaviours that command a speed,
/// - steer = sum of `gain * steer` over the behaviours that command a steer,
/// - yaw rate = sum of `gain * yaw_rate` over the behaviours that command one,
///
/// then (optionally) normalised, the steer limited, and the built-in head-on applied on the
/// limited steer: `yaw += head_on_gain_per_s * g_h * steer`, where `g_h` is the gain of the
/// behaviour named as `head_on_behavior` (whose own response is then ignored, so the
/// motivation can still switch head-on on and off) or 1 if none is named. Finally speed and
/// yaw rate are limited.
///
/// ```
/// use braitenberg_control::coordination::{Adder, Limits};
/// use braitenberg_control::MotionCommand;
/// let r = [MotionCommand::speed_steer(0.5, 0.2), MotionCommand::steer(-0.4)];
/// let c = Adder::new(Limits::default()).sum(&r, &[1.0, 0.5]);
/// assert_eq!((c.speed_mps, c.steer_rad), (0.5, 0.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Adder {
    limits: Limits,
    head_on_gain_per_s: f64,
    head_on_behavior: Option<usize>,
    normalization: Normalization,
}

impl Adder {
    /// An adder with `limits`, no built-in head-on, plain sums.
    pub fn new(limits: Limits) -> Self {
        Self {
            limits,
            head_on_gain_per_s: 0.0,
            head_on_behavior: None,
            normalization: Normalization::None,
        }
    }

    /// The thesis's adder: default limits and built-in head-on with rate 1/s.
    pub fn thesis() -> Self {
        Self::new(Limits::default()).with_head_on(1.0, None)
    }

    /// Built-in head-on: `yaw += gain_per_s * g_h * steer`; `behavior` is the index of the
    /// head-on behaviour whose gain is `g_h` (its response is then ignored), `None` for
    /// `g_h = 1`.
    pub fn with_head_on(mut self, gain_per_s: f64, behavior: Option<usize>) -> Self {
        self.head_on_gain_per_s = gain_per_s;
        self.head_on_behavior = behavior;
        self
    }

    /// Sets the normalisation.
    pub fn with_normalization(mut self, normalization: Normalization) -> Self {
        self.normalization = normalization;
        self
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The coordinated command for gained responses (the perception is not needed).
    pub fn sum(&self, responses: &[MotionCommand], gains: &[f64]) -> Coordinated {
        let (mut v, mut s, mut w) = (0.0, 0.0, 0.0);
        let (mut gv, mut gs, mut gw) = (0.0, 0.0, 0.0);
        for (i, (cmd, &g)) in responses.iter().zip(gains).enumerate() {
            if Some(i) == self.head_on_behavior {
                continue;
            }
            if let Some(x) = cmd.speed_mps {
                v += g * x;
                gv += g.abs();
            }
            if let Some(x) = cmd.steer_rad {
                s += g * x;
                gs += g.abs();
            }
            if let Some(x) = cmd.yaw_rate_radps {
                w += g * x;
                gw += g.abs();
            }
        }
        if self.normalization == Normalization::GainSum {
            let div = |x: f64, d: f64| if d > 0.0 { x / d } else { x };
            v = div(v, gv);
            s = div(s, gs);
            w = div(w, gw);
        }
        let steer = self.limits.limit_steer(s);
        if self.head_on_gain_per_s != 0.0 {
            let g_h = self
                .head_on_behavior
                .map_or(1.0, |h| gains.get(h).copied().unwrap_or(0.0));
            w += self.head_on_gain_per_s * g_h * steer;
        }
        self.limits.apply(v, steer, w)
    }
}

coordinator_from_responses!(Adder, "adder", sum);
