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
//! use braitenberg_sim::behavior::{Behavior, Coordinated, Coordinator, MotionCommand, Perception};
//! use braitenberg_sim::control::{ControlStack, Steering, TickEvents};
//! use braitenberg_sim::motivation::FixedGains;
//! use braitenberg_sim::robot::{DriveCommand, Posture};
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
//!     obstacle_sonars: &[], wall_sonars: &[], goal: None,
//!     nearest_obstacle_body_m: None, previous_steer_rad: 0.0,
//! };
//! let out = stack.tick(perception, TickEvents::default());
//! assert_eq!(out.coordinated.speed_mps, 1.0);
//! assert!(matches!(out.drive_command, DriveCommand::Twist(t) if t.vx_mps == 1.0));
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```

use braitenberg_robot::{BodyTwist, DriveCommand};
use serde::{Deserialize, Serialize};

use crate::behavior::{Behavior, Coordinated, Coordinator, MotionCommand, Perception};
use crate::error::SimError;
use crate::motivation::{FixedGains, Motivation, MotivationInput};

/// The default turn rate of [`Steering::TurnToward`] \[1/s\].
pub const DEFAULT_TURN_RATE_PER_S: f64 = 2.0;

fn default_turn_rate() -> f64 {
    DEFAULT_TURN_RATE_PER_S
}

/// How a [`Coordinated`] command becomes a [`DriveCommand`] (thesis section 4.3).
///
/// The steer of a [`Coordinated`] command is the direction of travel the behaviours want,
/// relative to the body. The thesis's 4-wheel-steered robot travels in that direction without
/// turning ([`Steering::BodyTwist`], [`Steering::ThesisSteerPair`]); a robot that cannot move
/// sideways turns its body toward it instead ([`Steering::TurnToward`] for a differential
/// drive, [`Steering::FrontWheelsToward`] for a car-like one).
///
/// In a scenario file: `steering = "body_twist"`, `"thesis_steer_pair"`,
/// `"front_wheels_toward"`, or `steering = { turn_toward = { turn_rate_per_s = 2.0 } }`
/// (`{ turn_toward = {} }` for the default rate).
///
/// ```
/// use braitenberg_sim::behavior::Coordinated;
/// use braitenberg_sim::control::Steering;
/// use braitenberg_sim::robot::DriveCommand;
/// let c = Coordinated { speed_mps: 1.0, steer_rad: 0.3, yaw_rate_radps: 0.0 };
/// assert!(matches!(Steering::ThesisSteerPair.command(&c),
///     DriveCommand::Steer { speed_mps, beta_1_rad, beta_2_rad }
///         if speed_mps == 1.0 && beta_1_rad == 0.3 && beta_2_rad == 0.3));
/// let DriveCommand::Twist(t) = Steering::BodyTwist.command(&c) else { unreachable!() };
/// assert!((t.vx_mps - 0.3f64.cos()).abs() < 1e-15 && (t.vy_mps - 0.3f64.sin()).abs() < 1e-15);
/// // A differential drive: no sideways speed, the body turns toward the steer at 2/s.
/// let turn = Steering::TurnToward { turn_rate_per_s: 2.0 };
/// let DriveCommand::Twist(t) = turn.command(&c) else { unreachable!() };
/// assert!((t.vx_mps - 0.3f64.cos()).abs() < 1e-15 && t.vy_mps == 0.0);
/// assert!((t.yaw_rate_radps - 0.6).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Steering {
    /// Superposition (section 4.3.3): always
    /// `Twist(vx = v cos steer, vy = v sin steer, yaw_rate)`; the drive solves the wheel
    /// angles. Only for drives that can move sideways (the 4-wheel-steered robot);
    /// non-holonomic drives reject the sideways speed.
    #[default]
    BodyTwist,
    /// The thesis's adder output (sections 4.3.1, 5.1.8): when the yaw rate is exactly 0, the
    /// pure translation `Steer { speed, beta_1 = beta_2 = steer }` (both wheel pairs at the
    /// travel direction); otherwise the same twist as [`Steering::BodyTwist`]. For the
    /// 4-wheel-steered robot both give the same motion; this one exercises the drive's
    /// `Steer` path exactly as the thesis's Simulink model did.
    ThesisSteerPair,
    /// For a differential drive (no sideways motion, turns in place): the body turns toward
    /// the travel direction,
    /// `Twist(vx = v max(cos steer, 0), vy = 0, yaw = yaw_rate + turn_rate_per_s * steer)`.
    /// The forward speed is the part of the wanted velocity along the body; a direction
    /// more than a quarter turn off (behind the robot) gives no forward speed but a turn in
    /// place, never a reversal (a negative coordinated speed, a behaviour backing up, still
    /// reverses). A car-like drive cannot follow it (it rejects a yaw rate without forward
    /// speed): use [`Steering::FrontWheelsToward`] there.
    TurnToward {
        /// Gain `k` from the steer \[rad\] to the added yaw rate \[rad/s\] (finite, > 0;
        /// default [`DEFAULT_TURN_RATE_PER_S`]). Larger turns faster toward the direction.
        #[serde(default = "default_turn_rate")]
        turn_rate_per_s: f64,
    },
    /// For a car-like drive (front wheels steered, cannot turn in place): the front wheels
    /// point at the travel direction, `Steer { speed = v, beta_1 = steer, beta_2 = 0 }`; the
    /// drive limits `beta_1` to its largest steer angle, so the body turns toward the
    /// direction at most at `v tan(max_steer) / wheelbase`. The drive accepts every such
    /// command (speed 0 stands still). The coordinated yaw rate is not used: a car's yaw rate
    /// follows from its speed and steer.
    FrontWheelsToward,
}

impl Steering {
    /// A [`Steering::TurnToward`] with the default turn rate.
    pub const TURN_TOWARD: Steering = Steering::TurnToward {
        turn_rate_per_s: DEFAULT_TURN_RATE_PER_S,
    };

    /// The strategy's name in a scenario (`"body_twist"`, `"turn_toward"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Steering::BodyTwist => "body_twist",
            Steering::ThesisSteerPair => "thesis_steer_pair",
            Steering::TurnToward { .. } => "turn_toward",
            Steering::FrontWheelsToward => "front_wheels_toward",
        }
    }

    /// Whether the commands can have sideways speed (only a drive that moves sideways, the
    /// 4-wheel-steered robot, follows them).
    pub fn needs_sideways_motion(self) -> bool {
        matches!(self, Steering::BodyTwist | Steering::ThesisSteerPair)
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`steering.turn_toward.turn_rate_per_s`) when the turn rate
    /// is not finite and > 0.
    pub fn validate(self) -> Result<(), SimError> {
        if let Steering::TurnToward { turn_rate_per_s } = self {
            if !(turn_rate_per_s.is_finite() && turn_rate_per_s > 0.0) {
                return Err(SimError::field(
                    "steering.turn_toward.turn_rate_per_s",
                    format!("must be finite and > 0 (got {turn_rate_per_s})"),
                ));
            }
        }
        Ok(())
    }

    /// The drive command for `c`.
    #[inline]
    pub fn command(self, c: &Coordinated) -> DriveCommand {
        match self {
            Steering::ThesisSteerPair if c.yaw_rate_radps == 0.0 => DriveCommand::Steer {
                speed_mps: c.speed_mps,
                beta_1_rad: c.steer_rad,
                beta_2_rad: c.steer_rad,
            },
            Steering::TurnToward { turn_rate_per_s } => {
                let along = libm::cos(c.steer_rad).max(0.0);
                DriveCommand::Twist(BodyTwist::new(
                    c.speed_mps * along,
                    0.0,
                    c.yaw_rate_radps + turn_rate_per_s * c.steer_rad,
                ))
            }
            Steering::FrontWheelsToward => DriveCommand::Steer {
                speed_mps: c.speed_mps,
                beta_1_rad: c.steer_rad,
                beta_2_rad: 0.0,
            },
            Steering::BodyTwist | Steering::ThesisSteerPair => {
                let (s, co) = libm::sincos(c.steer_rad);
                DriveCommand::Twist(BodyTwist::new(
                    c.speed_mps * co,
                    c.speed_mps * s,
                    c.yaw_rate_radps,
                ))
            }
        }
    }
}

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
    /// What to send to the drive.
    pub drive_command: DriveCommand,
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
    /// [`SimError::InvalidField`] (`behaviors`) when there is no behaviour, or the steering's
    /// parameters are invalid ([`Steering::validate`]).
    pub fn new(
        behaviors: Vec<Box<dyn Behavior>>,
        coordinator: Box<dyn Coordinator>,
        motivation: Box<dyn Motivation>,
        steering: Steering,
    ) -> Result<Self, SimError> {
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
    /// [`SimError::InvalidField`] when there is no behaviour, or `gains` has not one entry
    /// per behaviour, or a gain is not finite, or the steering's parameters are invalid.
    pub fn with_fixed_gains(
        behaviors: Vec<Box<dyn Behavior>>,
        coordinator: Box<dyn Coordinator>,
        gains: FixedGains,
        steering: Steering,
    ) -> Result<Self, SimError> {
        if gains.gains().len() != behaviors.len() {
            return Err(SimError::field(
                "gains",
                format!(
                    "{} gains for {} behaviours",
                    gains.gains().len(),
                    behaviors.len()
                ),
            ));
        }
        if let Some(i) = gains.gains().iter().position(|g| !g.is_finite()) {
            return Err(SimError::field(
                format!("gains[{i}]"),
                format!("must be finite (got {})", gains.gains()[i]),
            ));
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
    ) -> Result<Self, SimError> {
        if behaviors.is_empty() {
            return Err(SimError::field("behaviors", "at least one behaviour"));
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
        self.previous = coordinated;
        // Steering strategy.
        let drive_command = self.steering.command(&coordinated);
        TickOutput {
            responses: &self.responses,
            gained: &self.gained,
            gains: &self.gains,
            emotions: &self.emotions,
            emotion_switch,
            coordinated,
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
    /// use braitenberg_sim::behavior::Coordinated;
    /// use braitenberg_sim::control::{ControlStack, Steering};
    /// # use braitenberg_sim::behavior::{Behavior, Coordinator, MotionCommand, Perception};
    /// # use braitenberg_sim::motivation::FixedGains;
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
    /// # Ok::<(), braitenberg_sim::SimError>(())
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
    /// [`SimError::InvalidField`] when the motivation is not [`FixedGains`] (emotions own
    /// the gains), the gain is not finite, or `index` is out of range.
    pub fn set_gain(&mut self, index: usize, gain: f64) -> Result<(), SimError> {
        let n = self.behaviors.len();
        if index >= n {
            return Err(SimError::NoSuchObject {
                kind: "behaviour",
                index,
                count: n,
            });
        }
        if !gain.is_finite() {
            return Err(SimError::field(
                format!("gains[{index}]"),
                format!("must be finite (got {gain})"),
            ));
        }
        match &mut self.motivation {
            MotivationSlot::Fixed(f) => {
                f.set_gain(index, gain);
                self.gains[index] = gain;
                Ok(())
            }
            MotivationSlot::Other(m) => Err(SimError::field(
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

    /// The last coordinated command.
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
            wall_sonars: &[],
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
    fn steering_twist_components() {
        let c = Coordinated {
            speed_mps: 2.0,
            steer_rad: core::f64::consts::FRAC_PI_2,
            yaw_rate_radps: 0.5,
        };
        for s in [Steering::BodyTwist, Steering::ThesisSteerPair] {
            let DriveCommand::Twist(t) = s.command(&c) else {
                panic!("expected a twist")
            };
            assert!(t.vx_mps.abs() < 1e-15 && (t.vy_mps - 2.0).abs() < 1e-15);
            assert_eq!(t.yaw_rate_radps, 0.5);
        }
    }

    #[test]
    fn turn_toward_never_slides_and_turns_toward_the_steer() {
        let k = 2.0;
        let s = Steering::TurnToward { turn_rate_per_s: k };
        let twist = |speed_mps, steer_rad, yaw_rate_radps| {
            let c = Coordinated {
                speed_mps,
                steer_rad,
                yaw_rate_radps,
            };
            let DriveCommand::Twist(t) = s.command(&c) else {
                panic!("expected a twist")
            };
            (t.vx_mps, t.vy_mps, t.yaw_rate_radps)
        };
        // Straight ahead: all speed forward, no turn.
        assert_eq!(twist(0.8, 0.0, 0.0), (0.8, 0.0, 0.0));
        // 0.5 rad to the left: forward 0.8 cos 0.5, yaw 0.1 + 2 * 0.5.
        let (vx, vy, w) = twist(0.8, 0.5, 0.1);
        assert!((vx - 0.8 * 0.5f64.cos()).abs() < 1e-15, "{vx}");
        assert_eq!(vy, 0.0);
        assert!((w - 1.1).abs() < 1e-15, "{w}");
        // To the right: turns right (negative yaw).
        let (_, _, w) = twist(0.8, -0.5, 0.0);
        assert_eq!(w, -1.0);
        // A quarter turn: no forward speed (cos pi/2 rounds to 6e-17, kept), turn in place.
        let (vx, _, w) = twist(1.0, core::f64::consts::FRAC_PI_2, 0.0);
        assert!(vx.abs() < 1e-15 && vx >= 0.0, "{vx}");
        assert_eq!(w, core::f64::consts::PI);
        // Behind the robot: turns, never reverses.
        assert_eq!(twist(1.0, 2.5, 0.0), (0.0, 0.0, 5.0));
        // A behaviour backing up (negative speed, straight) still reverses.
        assert_eq!(twist(-0.3, 0.0, 0.0), (-0.3, 0.0, 0.0));
    }

    #[test]
    fn front_wheels_toward_steers_the_front_pair_only() {
        let c = Coordinated {
            speed_mps: 0.7,
            steer_rad: -0.4,
            yaw_rate_radps: 0.9,
        };
        assert_eq!(
            Steering::FrontWheelsToward.command(&c),
            DriveCommand::Steer {
                speed_mps: 0.7,
                beta_1_rad: -0.4,
                beta_2_rad: 0.0
            }
        );
    }

    #[test]
    fn steering_parameters_are_checked() {
        for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = Steering::TurnToward { turn_rate_per_s: k }
                .validate()
                .unwrap_err();
            assert!(
                matches!(&e, SimError::InvalidField { field, .. }
                    if field == "steering.turn_toward.turn_rate_per_s"),
                "{e}"
            );
            assert!(
                ControlStack::new(
                    vec![Box::new(Constant(MotionCommand::NONE))],
                    Box::new(SteerSum),
                    Box::new(FixedGains::new(vec![1.0])),
                    Steering::TurnToward { turn_rate_per_s: k },
                )
                .is_err()
            );
        }
        Steering::TURN_TOWARD.validate().unwrap();
        assert!(Steering::BodyTwist.needs_sideways_motion());
        assert!(Steering::ThesisSteerPair.needs_sideways_motion());
        assert!(!Steering::TURN_TOWARD.needs_sideways_motion());
        assert!(!Steering::FrontWheelsToward.needs_sideways_motion());
    }

    #[test]
    fn steering_serde_names() {
        let s: Steering = serde_json::from_str(r#"{"turn_toward": {}}"#).unwrap();
        assert_eq!(s, Steering::TURN_TOWARD);
        let s: Steering =
            serde_json::from_str(r#"{"turn_toward": {"turn_rate_per_s": 3.5}}"#).unwrap();
        assert_eq!(
            s,
            Steering::TurnToward {
                turn_rate_per_s: 3.5
            }
        );
        let s: Steering = serde_json::from_str(r#""front_wheels_toward""#).unwrap();
        assert_eq!(s, Steering::FrontWheelsToward);
        assert!(serde_json::from_str::<Steering>(r#"{"turn_toward": {"rate": 1.0}}"#).is_err());
    }
}
