//! The control stack: everything between the sensors and the drive, usable on a real robot
//! without the simulator.
//!
//! One [`ControlStack::tick`] runs, in this order and allocation-free after set-up:
//!
//! 1. **behaviours**: each [`Behavior::respond`]s to the [`Perception`] (raw responses);
//! 2. **gains**: the [`Motivation`] writes one gain per behaviour (and its emotions);
//! 3. **coordination**: the [`Coordinator`] combines raw responses and gains into one
//!    [`Coordinated`] command (speed, steer, yaw rate);
//! 4. **steering**: the [`Steering`] strategy turns it into a [`DriveCommand`] (a sideways
//!    twist for the 4-wheel-steered robot; for a differential or car-like drive, which cannot
//!    move sideways, a command that turns the body toward the wanted direction).
//!
//! The caller senses before (fills the [`Perception`]) and drives after (sends the
//! [`DriveCommand`] to a [`braitenberg_robot::Drive`] or to real motor controllers).
//!
//! ```
//! use braitenberg_control::behavior::{Behavior, Coordinated, Coordinator, MotionCommand, Perception};
//! use braitenberg_control::{ControlStack, Steering, TickEvents};
//! use braitenberg_control::motivation::FixedGains;
//! use braitenberg_control::robot::{DriveCommand, Posture};
//!
//! struct Forward;
//! impl Behavior for Forward {
//!     fn name(&self) -> &str { "forward" }
//!     fn respond(&mut self, _: &Perception<'_>) -> MotionCommand { MotionCommand::speed_steer(0.5, 0.0) }
//! }
//! struct Sum;
//! impl Coordinator for Sum {
//!     fn name(&self) -> &str { "sum" }
//!     fn coordinate(&mut self, _: &Perception<'_>, r: &[MotionCommand], g: &[f64]) -> Coordinated {
//!         let speed_mps = r.iter().zip(g).map(|(m, k)| m.speed_mps.unwrap_or(0.0) * k).sum();
//!         Coordinated { speed_mps, ..Coordinated::default() }
//!     }
//! }
//! let mut stack = ControlStack::new(
//!     vec![Box::new(Forward)],
//!     Box::new(Sum),
//!     Box::new(FixedGains::new(vec![2.0])),
//!     Steering::BodyTwist,
//! )?;
//! let perception = Perception {
//!     t_s: 0.0, dt_s: 0.01, posture: Posture::default(), speed_mps: 0.0,
//!     obstacle_sonars: &[], obstacle_mounts: &[], wall_sonars: &[], wall_mounts: &[], goal: None,
//!     nearest_obstacle_body_m: None, previous_steer_rad: 0.0,
//! };
//! let out = stack.tick(perception, TickEvents::default());
//! assert_eq!(out.coordinated.speed_mps, 1.0);
//! assert!(matches!(out.drive_command, DriveCommand::Twist(t) if t.vx_mps == 1.0));
//! # Ok::<(), braitenberg_control::ControlError>(())
//! ```

use crate::behavior::{Behavior, Coordinated, Coordinator, MotionCommand};
use crate::command_filter::CommandFilter;
use crate::error::ControlError;
use crate::motivation::{FixedGains, Motivation, MotivationInput};
use crate::perception::Perception;
use crate::prelude::*;
use crate::steering::Steering;
use crate::validate::Invalid;
use braitenberg_robot::DriveCommand;

/// What happened in the world since the previous tick (the motivation reads it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TickEvents {
    /// The goal was reached.
    pub goal_reached: bool,
    /// The robot collided.
    pub collided: bool,
}

/// The result of one [`ControlStack::tick`], borrowed from the stack's buffers.
#[derive(Debug, Clone, Copy)]
pub struct TickOutput<'a> {
    /// Each behaviour's raw (un-gained) response, in registration order.
    pub responses: &'a [MotionCommand],
    /// Each behaviour's response scaled by its gain (what the gainer block outputs).
    pub gained: &'a [MotionCommand],
    /// Each behaviour's gain this tick.
    pub gains: &'a [f64],
    /// The motivation's emotion levels, in [`Motivation::emotion_names`] order.
    pub emotions: &'a [f64],
    /// The emotion that became dominant this tick, if one did.
    pub emotion_switch: Option<usize>,
    /// The coordinator's output.
    pub coordinated: Coordinated,
    /// What the steering stage passed on: the coordinator's output after the
    /// [`CommandFilter`] (equal to it when the filter is off).
    pub command: Coordinated,
    /// What to send to the drive.
    pub drive_command: DriveCommand,
}

/// The largest gain magnitude a stack takes: section 2.1.3's gains are of order 1 (the thesis
/// uses 0 to 7); 10^6 leaves room for any scaling while a gain of 10^308 (which turns every
/// response into infinity) is refused.
pub const MAX_GAIN: f64 = 1e6;

/// `gain` if it is finite and within [`MAX_GAIN`] (`field` is formatted only for the error, so
/// live changes allocate nothing: `check_gain(format_args!("gains[{i}]"), g)`).
///
/// # Errors
/// [`ControlError::InvalidField`] naming `field`.
pub fn check_gain(field: core::fmt::Arguments<'_>, gain: f64) -> Result<f64, ControlError> {
    if gain.is_finite() && gain.abs() <= MAX_GAIN {
        Ok(gain)
    } else {
        Err(Invalid::new(
            field,
            format!("must be finite and within +-{MAX_GAIN:e} (got {gain})"),
        )
        .into())
    }
}

/// The motivation, kept concrete when it is [`FixedGains`] so that gains can be set live.
enum MotivationSlot {
    Fixed(FixedGains),
    Other(Box<dyn Motivation>),
}

impl MotivationSlot {
    fn get(&self) -> &dyn Motivation {
        match self {
            MotivationSlot::Fixed(f) => f,
            MotivationSlot::Other(m) => m.as_ref(),
        }
    }
    fn get_mut(&mut self) -> &mut dyn Motivation {
        match self {
            MotivationSlot::Fixed(f) => f,
            MotivationSlot::Other(m) => m.as_mut(),
        }
    }
}

/// Behaviours, gains, coordination and steering, with preallocated buffers.
pub struct ControlStack {
    behaviors: Vec<Box<dyn Behavior>>,
    coordinator: Box<dyn Coordinator>,
    motivation: MotivationSlot,
    steering: Steering,
    filter: CommandFilter,
    responses: Vec<MotionCommand>,
    gained: Vec<MotionCommand>,
    gains: Vec<f64>,
    emotions: Vec<f64>,
    previous: Coordinated,
}

impl core::fmt::Debug for ControlStack {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ControlStack")
            .field(
                "behaviors",
                &self.behaviors.iter().map(|b| b.name()).collect::<Vec<_>>(),
            )
            .field("coordinator", &self.coordinator.name())
            .field("motivation", &self.motivation.get().name())
            .field("steering", &self.steering)
            .finish_non_exhaustive()
    }
}

impl ControlStack {
    /// A stack over `behaviors` (their order is the order of responses and gains).
    ///
    /// A [`FixedGains`] motivation given as a `Box<dyn Motivation>` cannot be changed later;
    /// use [`ControlStack::with_fixed_gains`] for live gains.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] (`behaviors`) when there is no behaviour, or the steering's
    /// parameters are invalid ([`Steering::validate`]).
    pub fn new(
        behaviors: Vec<Box<dyn Behavior>>,
        coordinator: Box<dyn Coordinator>,
        motivation: Box<dyn Motivation>,
        steering: Steering,
    ) -> Result<Self, ControlError> {
        Self::build(
            behaviors,
            coordinator,
            MotivationSlot::Other(motivation),
            steering,
        )
    }

    /// A stack with constant gains that [`ControlStack::set_gain`] can change live.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] when there is no behaviour, or `gains` has not one entry
    /// per behaviour, or a gain is not finite, or the steering's parameters are invalid.
    pub fn with_fixed_gains(
        behaviors: Vec<Box<dyn Behavior>>,
        coordinator: Box<dyn Coordinator>,
        gains: FixedGains,
        steering: Steering,
    ) -> Result<Self, ControlError> {
        if gains.gains().len() != behaviors.len() {
            return Err(ControlError::field(
                "gains",
                format!(
                    "{} gains for {} behaviours",
                    gains.gains().len(),
                    behaviors.len()
                ),
            ));
        }
        for (i, &g) in gains.gains().iter().enumerate() {
            check_gain(format_args!("gains[{i}]"), g)?;
        }
        Self::build(
            behaviors,
            coordinator,
            MotivationSlot::Fixed(gains),
            steering,
        )
    }

    fn build(
        behaviors: Vec<Box<dyn Behavior>>,
        coordinator: Box<dyn Coordinator>,
        motivation: MotivationSlot,
        steering: Steering,
    ) -> Result<Self, ControlError> {
        if behaviors.is_empty() {
            return Err(ControlError::field("behaviors", "at least one behaviour"));
        }
        steering.validate()?;
        let n = behaviors.len();
        let initial_gains = match &motivation {
            MotivationSlot::Fixed(f) => f.gains().to_vec(),
            MotivationSlot::Other(_) => vec![1.0; n],
        };
        let emotions = vec![0.0; motivation.get().emotion_names().len()];
        Ok(Self {
            behaviors,
            coordinator,
            motivation,
            steering,
            filter: CommandFilter::OFF,
            responses: vec![MotionCommand::NONE; n],
            gained: vec![MotionCommand::NONE; n],
            gains: initial_gains,
            emotions,
            previous: Coordinated::default(),
        })
    }

    /// One control tick: behaviours -> gains -> coordination -> steering.
    ///
    /// `perception.previous_steer_rad` is overwritten with this stack's own previous
    /// coordinated steer angle (the stack owns that state; head-on reads it). Allocation-free.
    pub fn tick(&mut self, mut perception: Perception<'_>, events: TickEvents) -> TickOutput<'_> {
        perception.previous_steer_rad = self.previous.steer_rad;
        // Behaviours: raw responses.
        for (b, r) in self.behaviors.iter_mut().zip(self.responses.iter_mut()) {
            *r = b.respond(&perception);
        }
        // Gains (the gainer block).
        let input = MotivationInput {
            t_s: perception.t_s,
            dt_s: perception.dt_s,
            goal_reached: events.goal_reached,
            collided: events.collided,
            perception: &perception,
        };
        let emotion_switch =
            self.motivation
                .get_mut()
                .update(&input, &mut self.gains, &mut self.emotions);
        for ((g, r), &k) in self.gained.iter_mut().zip(&self.responses).zip(&self.gains) {
            *g = r.scaled(k);
        }
        // Coordination (the adder block).
        let coordinated = self
            .coordinator
            .coordinate(&perception, &self.responses, &self.gains);
        // Steering stage: the command filter, then the steering strategy.
        let command = self.filter.apply(&coordinated, perception.dt_s);
        self.previous = command;
        let drive_command = self.steering.command(&command);
        TickOutput {
            responses: &self.responses,
            gained: &self.gained,
            gains: &self.gains,
            emotions: &self.emotions,
            emotion_switch,
            coordinated,
            command,
            drive_command,
        }
    }

    /// Steering only, for a command that an outside agent chose in place of the behaviours,
    /// the motivation and the coordinator (a learning policy, a replay): `c` becomes the
    /// stack's previous coordinated command (head-on reads its steer on the next behaviour
    /// tick) and the [`Steering`] strategy turns it into the drive command. The behaviours,
    /// gains and emotions are left as they were. Allocation-free.
    ///
    /// ```
    /// use braitenberg_control::behavior::Coordinated;
    /// use braitenberg_control::{ControlStack, Steering};
    /// # use braitenberg_control::behavior::{Behavior, Coordinator, MotionCommand, Perception};
    /// # use braitenberg_control::motivation::FixedGains;
    /// # struct Idle;
    /// # impl Behavior for Idle {
    /// #     fn name(&self) -> &str { "idle" }
    /// #     fn respond(&mut self, _: &Perception<'_>) -> MotionCommand { MotionCommand::NONE }
    /// # }
    /// # struct Zero;
    /// # impl Coordinator for Zero {
    /// #     fn name(&self) -> &str { "zero" }
    /// #     fn coordinate(&mut self, _: &Perception<'_>, _: &[MotionCommand], _: &[f64]) -> Coordinated {
    /// #         Coordinated::default()
    /// #     }
    /// # }
    /// let mut stack = ControlStack::with_fixed_gains(
    ///     vec![Box::new(Idle)], Box::new(Zero), FixedGains::new(vec![1.0]), Steering::BodyTwist,
    /// )?;
    /// let c = Coordinated { speed_mps: 0.5, steer_rad: 0.2, yaw_rate_radps: 0.1 };
    /// let drive = stack.external(c);
    /// assert_eq!(drive, Steering::BodyTwist.command(&c));
    /// assert_eq!(stack.previous(), c);
    /// # Ok::<(), braitenberg_control::ControlError>(())
    /// ```
    #[inline]
    pub fn external(&mut self, c: Coordinated) -> DriveCommand {
        self.previous = c;
        self.steering.command(&c)
    }

    /// Back to the initial state: every behaviour, the coordinator and the motivation reset.
    pub fn reset(&mut self) {
        for b in &mut self.behaviors {
            b.reset();
        }
        self.coordinator.reset();
        self.motivation.get_mut().reset();
        self.filter.reset();
        self.previous = Coordinated::default();
        self.responses.fill(MotionCommand::NONE);
        self.gained.fill(MotionCommand::NONE);
        self.emotions.fill(0.0);
        if let MotivationSlot::Fixed(f) = &self.motivation {
            self.gains.copy_from_slice(f.gains());
        }
    }

    /// Sets behaviour `index`'s gain live (the viewer's sliders).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] when the motivation is not [`FixedGains`] (emotions own
    /// the gains), the gain is not finite, or `index` is out of range.
    pub fn set_gain(&mut self, index: usize, gain: f64) -> Result<(), ControlError> {
        let n = self.behaviors.len();
        if index >= n {
            return Err(ControlError::NoSuchObject {
                kind: "behaviour",
                index,
                count: n,
            });
        }
        check_gain(format_args!("gains[{index}]"), gain)?;
        match &mut self.motivation {
            MotivationSlot::Fixed(f) => {
                f.set_gain(index, gain);
                self.gains[index] = gain;
                Ok(())
            }
            MotivationSlot::Other(m) => Err(ControlError::field(
                "gains",
                format!(
                    "the {:?} motivation sets the gains; only fixed gains can be changed",
                    m.name()
                ),
            )),
        }
    }

    /// The index of the behaviour called `name`.
    pub fn behavior_index(&self, name: &str) -> Option<usize> {
        self.behaviors.iter().position(|b| b.name() == name)
    }

    /// The behaviours, in registration order.
    pub fn behaviors(&self) -> &[Box<dyn Behavior>] {
        &self.behaviors
    }

    /// The coordinator.
    pub fn coordinator(&self) -> &dyn Coordinator {
        self.coordinator.as_ref()
    }

    /// The motivation.
    pub fn motivation(&self) -> &dyn Motivation {
        self.motivation.get()
    }

    /// The steering strategy.
    pub fn steering(&self) -> Steering {
        self.steering
    }

    /// The same stack with `filter` shaping the coordinated command before the steering
    /// strategy (off by default: [`CommandFilter::OFF`]).
    ///
    /// # Errors
    /// As [`CommandFilter::validate`].
    pub fn with_command_filter(mut self, filter: CommandFilter) -> Result<Self, ControlError> {
        filter.validate()?;
        self.filter = filter;
        self.filter.reset();
        Ok(self)
    }

    /// The command filter.
    pub fn command_filter(&self) -> &CommandFilter {
        &self.filter
    }

    /// The gains of the last tick (the initial fixed gains, or 1, before the first tick).
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }

    /// The emotion levels of the last tick.
    pub fn emotions(&self) -> &[f64] {
        &self.emotions
    }

    /// Each behaviour's raw (un-gained) response of the last tick, in registration order
    /// ([`MotionCommand::NONE`] before the first tick and after [`ControlStack::reset`]).
    pub fn responses(&self) -> &[MotionCommand] {
        &self.responses
    }

    /// Each behaviour's gained response of the last tick, in registration order
    /// ([`MotionCommand::NONE`] before the first tick and after [`ControlStack::reset`]).
    pub fn gained(&self) -> &[MotionCommand] {
        &self.gained
    }

    /// The last command the steering stage passed on (after the command filter).
    pub fn previous(&self) -> Coordinated {
        self.previous
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use braitenberg_robot::Posture;

    struct Constant(MotionCommand);
    impl Behavior for Constant {
        fn name(&self) -> &str {
            "constant"
        }
        fn respond(&mut self, _: &Perception<'_>) -> MotionCommand {
            self.0
        }
    }
    struct SteerSum;
    impl Coordinator for SteerSum {
        fn name(&self) -> &str {
            "sum"
        }
        fn coordinate(
            &mut self,
            p: &Perception<'_>,
            r: &[MotionCommand],
            g: &[f64],
        ) -> Coordinated {
            let steer_rad = r
                .iter()
                .zip(g)
                .map(|(m, k)| m.steer_rad.unwrap_or(0.0) * k)
                .sum::<f64>()
                + p.previous_steer_rad;
            Coordinated {
                speed_mps: 1.0,
                steer_rad,
                yaw_rate_radps: 0.0,
            }
        }
    }

    fn perception() -> Perception<'static> {
        Perception {
            t_s: 0.0,
            dt_s: 0.01,
            posture: Posture::default(),
            speed_mps: 0.0,
            obstacle_sonars: &[],
            obstacle_mounts: &[],
            wall_sonars: &[],
            wall_mounts: &[],
            goal: None,
            nearest_obstacle_body_m: None,
            previous_steer_rad: 99.0,
        }
    }

    #[test]
    fn gains_scale_and_previous_steer_is_owned() {
        let mut s = ControlStack::with_fixed_gains(
            vec![Box::new(Constant(MotionCommand::steer(0.1)))],
            Box::new(SteerSum),
            FixedGains::new(vec![2.0]),
            Steering::ThesisSteerPair,
        )
        .unwrap();
        let out = s.tick(perception(), TickEvents::default());
        assert_eq!(out.gained[0].steer_rad, Some(0.2));
        assert_eq!(out.coordinated.steer_rad, 0.2);
        assert_eq!(s.responses()[0].steer_rad, Some(0.1));
        assert_eq!(s.gained()[0].steer_rad, Some(0.2));
        let out = s.tick(perception(), TickEvents::default());
        assert!((out.coordinated.steer_rad - 0.4).abs() < 1e-15);
        s.set_gain(0, 0.0).unwrap();
        let out = s.tick(perception(), TickEvents::default());
        assert!((out.coordinated.steer_rad - 0.4).abs() < 1e-15);
        assert!(s.set_gain(1, 0.0).is_err());
        assert!(s.set_gain(0, f64::NAN).is_err());
        s.reset();
        assert_eq!(s.previous(), Coordinated::default());
        assert_eq!(s.responses(), &[MotionCommand::NONE]);
        assert_eq!(s.gained(), &[MotionCommand::NONE]);
        // A live gain survives a reset (the viewer's slider keeps its place).
        assert_eq!(s.gains(), &[0.0]);
    }

    #[test]
    fn boxed_motivation_refuses_live_gains_and_empty_stack_is_refused() {
        let mut s = ControlStack::new(
            vec![Box::new(Constant(MotionCommand::NONE))],
            Box::new(SteerSum),
            Box::new(FixedGains::new(vec![1.0])),
            Steering::BodyTwist,
        )
        .unwrap();
        assert!(s.set_gain(0, 1.0).is_err());
        assert!(
            ControlStack::new(
                vec![],
                Box::new(SteerSum),
                Box::new(FixedGains::new(vec![])),
                Steering::BodyTwist
            )
            .is_err()
        );
        assert!(
            ControlStack::with_fixed_gains(
                vec![Box::new(Constant(MotionCommand::NONE))],
                Box::new(SteerSum),
                FixedGains::new(vec![1.0, 2.0]),
                Steering::BodyTwist
            )
            .is_err()
        );
    }

    #[test]
    fn a_steering_with_bad_parameters_is_refused() {
        for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = ControlStack::new(
                vec![Box::new(Constant(MotionCommand::NONE))],
                Box::new(SteerSum),
                Box::new(FixedGains::new(vec![1.0])),
                Steering::TurnToward { turn_rate_per_s: k },
            )
            .unwrap_err();
            assert!(
                matches!(&e, ControlError::InvalidField { field, .. }
                    if field == "steering.turn_toward.turn_rate_per_s"),
                "{e}"
            );
        }
    }
}
