//! Subsumption (section 2.3.1, Brooks): layers of augmented finite-state machines wired with
//! inhibition and suppression.

use crate::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Limits, channels};
use crate::behavior::{Coordinated, Coordinator, MotionCommand, Perception};

/// When a layer's AFSM fires.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Trigger {
    /// Always (the bottom layer, typically wander).
    Always {},
    /// Some echoing obstacle sonar reads less than `range_m` \[m\].
    ObstacleWithin {
        /// Range threshold \[m\] (> 0).
        range_m: f64,
    },
    /// Some echoing wall sensor reads less than `range_m` \[m\].
    WallWithin {
        /// Range threshold \[m\] (> 0).
        range_m: f64,
    },
    /// The exact nearest obstacle is closer than `distance_m` \[m\] (a bump: back-up).
    NearestWithin {
        /// Distance threshold \[m\] (> 0).
        distance_m: f64,
    },
    /// A goal is perceived.
    GoalPresent {},
    /// The behaviour's own response commands a steer with `|steer| >= min_abs_steer_rad`.
    ResponseActive {
        /// Steer threshold \[rad\] (>= 0).
        min_abs_steer_rad: f64,
    },
}

impl Trigger {
    /// Whether the trigger fires.
    pub fn fires(&self, perception: &Perception<'_>, response: &MotionCommand) -> bool {
        let within = |rs: &[crate::perception::SonarReading], r: f64| {
            rs.iter().any(|x| !x.no_echo && x.range_m < r)
        };
        match *self {
            Self::Always {} => true,
            Self::ObstacleWithin { range_m } => within(perception.obstacle_sonars, range_m),
            Self::WallWithin { range_m } => within(perception.wall_sonars, range_m),
            Self::NearestWithin { distance_m } => perception
                .nearest_obstacle_body_m
                .is_some_and(|p| libm::hypot(p[0], p[1]) < distance_m),
            Self::GoalPresent {} => perception.goal.is_some(),
            Self::ResponseActive { min_abs_steer_rad } => response
                .steer_rad
                .is_some_and(|s| s.abs() >= min_abs_steer_rad),
        }
    }
}

/// How an active layer acts on the signal coming up from the layers below.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Wire {
    /// Suppression: the layer's commanded channels *replace* the lower signal; channels it
    /// does not command pass through from below.
    #[default]
    Suppress,
    /// Inhibition: the lower signal is *blocked* entirely; only the layer's own commanded
    /// channels go on (a layer that commands nothing stops the robot).
    Inhibit,
}

/// One layer: an AFSM around a behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    /// Index of the behaviour (registration order).
    pub behavior: usize,
    /// When the AFSM fires.
    pub trigger: Trigger,
    /// Suppression or inhibition of the layers below.
    pub wire: Wire,
    /// The AFSM's timer: once fired it stays active this long \[s\] after the trigger stops
    /// (0: only while triggered).
    pub hold_s: f64,
}

impl Layer {
    /// A layer that suppresses, without timer.
    pub fn suppress(behavior: usize, trigger: Trigger) -> Self {
        Self {
            behavior,
            trigger,
            wire: Wire::Suppress,
            hold_s: 0.0,
        }
    }

    /// A layer that inhibits, without timer.
    pub fn inhibit(behavior: usize, trigger: Trigger) -> Self {
        Self {
            wire: Wire::Inhibit,
            ..Self::suppress(behavior, trigger)
        }
    }

    /// The same layer with a timer \[s\].
    pub fn with_hold(mut self, hold_s: f64) -> Self {
        self.hold_s = hold_s;
        self
    }
}

/// The state of one AFSM.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LayerState {
    /// Active in the last tick (triggered, or held by its timer).
    pub active: bool,
    /// The timer runs out at this time \[s\].
    pub active_until_s: f64,
}

/// Layers from the lowest (index 0) to the highest. The signal rises through the layers: each
/// active layer suppresses or inhibits what comes from below (see [`Wire`]); an inactive layer
/// (trigger false and timer run out, or gain <= 0) passes the signal unchanged. A layer's
/// output is its behaviour's gained command. Channels no layer commands are 0; then
/// [`Limits`] apply. Lower layers never depend on higher ones.
///
/// ```
/// use braitenberg_control::coordination::{Layer, Limits, Subsumption, Trigger};
/// let s = Subsumption::new(vec![Layer::suppress(0, Trigger::Always {})], Limits::default());
/// assert_eq!(s.layers().len(), 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Subsumption {
    layers: Vec<Layer>,
    states: Vec<LayerState>,
    limits: Limits,
    sources: [Option<usize>; 3],
}

impl Subsumption {
    /// Layers, lowest first.
    pub fn new(layers: Vec<Layer>, limits: Limits) -> Self {
        let states = vec![LayerState::default(); layers.len()];
        Self {
            layers,
            states,
            limits,
            sources: [None; 3],
        }
    }

    /// The layers, lowest first.
    pub fn layers(&self) -> &[Layer] {
        &self.layers
    }

    /// The AFSM states after the last tick.
    pub fn states(&self) -> &[LayerState] {
        &self.states
    }

    /// Which behaviour supplied each channel `[speed, steer, yaw rate]` in the last tick.
    pub fn channel_sources(&self) -> [Option<usize>; 3] {
        self.sources
    }

    /// The coordinated command.
    pub fn run(
        &mut self,
        perception: &Perception<'_>,
        responses: &[MotionCommand],
        gains: &[f64],
    ) -> Coordinated {
        let t = perception.t_s;
        let mut out: [Option<f64>; 3] = [None; 3];
        let mut src: [Option<usize>; 3] = [None; 3];
        for (layer, state) in self.layers.iter().zip(self.states.iter_mut()) {
            let cmd = responses
                .get(layer.behavior)
                .copied()
                .unwrap_or(MotionCommand::NONE);
            let g = gains.get(layer.behavior).copied().unwrap_or(0.0);
            let triggered = g > 0.0 && layer.trigger.fires(perception, &cmd);
            if triggered {
                state.active_until_s = t + layer.hold_s;
            }
            state.active = g > 0.0 && (triggered || t < state.active_until_s);
            if !state.active {
                continue;
            }
            let gained = channels(&cmd.scaled(g));
            for k in 0..3 {
                match (layer.wire, gained[k]) {
                    (_, Some(v)) => {
                        out[k] = Some(v);
                        src[k] = Some(layer.behavior);
                    }
                    (Wire::Inhibit, None) => {
                        out[k] = None;
                        src[k] = None;
                    }
                    (Wire::Suppress, None) => {}
                }
            }
        }
        self.sources = src;
        self.limits.apply_channels(out)
    }
}

impl Coordinator for Subsumption {
    fn name(&self) -> &str {
        "subsumption"
    }

    fn coordinate(
        &mut self,
        perception: &Perception<'_>,
        responses: &[MotionCommand],
        gains: &[f64],
    ) -> Coordinated {
        self.run(perception, responses, gains)
    }

    fn reset(&mut self) {
        self.states
            .iter_mut()
            .for_each(|s| *s = LayerState::default());
        self.sources = [None; 3];
    }
}
