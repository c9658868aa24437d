//! The steering stage: how a coordinated command (speed, travel direction, yaw rate) becomes
//! a [`DriveCommand`] for the drive (thesis section 4.3).

use braitenberg_robot::{BodyTwist, DriveCommand};
use serde::{Deserialize, Serialize};

use crate::behavior::Coordinated;
use crate::error::ControlError;
use crate::validate;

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
/// use braitenberg_control::behavior::Coordinated;
/// use braitenberg_control::Steering;
/// use braitenberg_control::robot::DriveCommand;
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
    /// [`ControlError::InvalidField`] (`steering.turn_toward.turn_rate_per_s`) when the turn rate
    /// is not finite and > 0.
    pub fn validate(self) -> Result<(), ControlError> {
        if let Steering::TurnToward { turn_rate_per_s } = self {
            validate::positive("steering.turn_toward.turn_rate_per_s", turn_rate_per_s)?;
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

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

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
                matches!(&e, ControlError::InvalidField { field, .. }
                    if field == "steering.turn_toward.turn_rate_per_s"),
                "{e}"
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
