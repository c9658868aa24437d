//! The thesis controller on a real 4-wheel-steered robot: sonar lines in, wheel commands out.
//!
//! Şirin (2005)'s control tick, as a robot runs it: six obstacle sonars and the goal's
//! distance and bearing → avoid obstacle (table 3-1, gain 2) + move to goal (table 3-2 with
//! figure 3-15's clear "ahead", gain 1) → the thesis's adder → body-twist steering → inverse
//! kinematics of the table 5-1 chassis → four wheel angles and spin rates for the motor
//! controllers. The wheel angles are carried from tick to tick (the inverse kinematics turns
//! each wheel the short way from where it is).
//!
//! ```text
//! cargo run -p braitenberg-control --example robot_loop -- crates/control/examples/data/sonar_log.txt
//! some-sonar-driver | cargo run -p braitenberg-control --example robot_loop
//! ```
//!
//! The input is a file given as the only argument, or stdin when there is none (standing in
//! for a serial port: each line is answered as soon as it is read).
//!
//! # Input: one line per sonar sweep
//!
//! ```text
//! t_s r1 r2 r3 r4 r5 r6 goal_distance_m goal_bearing_rad
//! 0.00 - - 7.42 inf - - 6.00 0.00
//! ```
//!
//! Nine whitespace-separated fields:
//!
//! - `t_s`: time of the sweep \[s\], any finite number, strictly increasing from line to line;
//!   the tick length is the difference to the previous line's (0.01 s for the first line);
//! - `r1` ... `r6`: the six obstacle sonars' ranges \[m\], left to right (thesis section 3.2:
//!   beams at +38, +23, +8, -8, -23, -38 degrees), each `>= 0`; `-`, `inf` or any value
//!   `>= 10` (the sonars' maximum range) means no echo;
//! - `goal_distance_m`: distance from the body origin to the goal \[m\], `>= 0`;
//! - `goal_bearing_rad`: the goal's direction in the body frame \[rad\], counter-clockwise
//!   from straight ahead (left positive); any finite angle, wrapped into `[-pi, pi]`.
//!
//! Everything from a `#` to the end of a line is a comment; blank lines are skipped.
//!
//! # Output: one line per sweep, on stdout
//!
//! ```text
//! t_s b1 b2 b3 b4 w1 w2 w3 w4
//! ```
//!
//! `t_s` the time read (shortest form: `0.20` prints `0.2`); `b1` ... `b4` the wheels' steer
//! angles \[rad\] (counter-clockwise from body x) and `w1` ... `w4` their spin rates \[rad/s\]
//! (positive rolling forward along the wheel's angle), six decimals, wheels in table 5-1
//! order: front left, rear left, rear right, front right.
//!
//! A line that cannot be read stops the loop with a message on stderr naming the line, what
//! is wrong with it and how to fix it, and exit status 1 (2 for bad arguments). A bad value is
//! never passed on to the wheels: every output is finite.
//!
//! # On the robot
//!
//! Everything above [`main`] uses only `core`, `alloc` and braitenberg-control (no std, no
//! I/O): copy it into firmware (`braitenberg-control = { version = "0.1", default-features =
//! false }`, a global allocator), feed [`RobotLoop::line`] (or [`RobotLoop::tick`], with
//! readings straight from the sonar driver) and send each [`WheelTick`] to the motor
//! controllers. [`main`] is the std part: reading lines and printing.
//!
//! The binary runs [`RobotLoop::physical`], what a built robot needs: the command filter
//! (so that a behaviour switching on and off at the edge of a sonar beam does not reverse the
//! wheels every tick), the body ramp of 1 m/s² and 3 rad/s² (so that the motors are never asked
//! for more torque than they have), and the inverse kinematics of table 5-1's chassis with
//! steering motors of 3 rad/s (each wheel stops where it can get to within the tick, which is
//! why the wheel angles are carried and the tick length is measured). Put your own robot's
//! `ChassisConfig` and `MotionLimits` there. `--idealised` runs [`RobotLoop::thesis`], the
//! thesis's idealised controller (wheels that turn to any angle and speed within one tick), on
//! which the sample log was recorded.

extern crate alloc;

use alloc::boxed::Box;
use alloc::string::{String, ToString};
use alloc::vec;
use core::fmt;

use braitenberg_control::behaviors::{AvoidObstacle, MoveToGoal};
use braitenberg_control::coordination::Adder;
use braitenberg_control::fuzzy::Real;
use braitenberg_control::robot::{
    BodyTwist, ChassisConfig, ChassisGeometry, DriveCommand, MotionLimits, Posture, RobotError,
    wrap_angle,
};
use braitenberg_control::{
    CommandFilter, ControlError, ControlStack, FixedGains, GoalView, Perception, SonarReading,
    Steering, TickEvents,
};

/// The number of obstacle sonars (left to right).
pub const SONARS: usize = 6;
/// The sonars' maximum range \[m\]: a reading at or beyond it is no echo.
pub const MAX_RANGE_M: f64 = 10.0;
/// The tick length of the first line, which has no previous time \[s\].
pub const FIRST_DT_S: f64 = 0.01;
/// The gains of avoid obstacle and move to goal (the thesis's fixed gains).
pub const GAINS: [f64; 2] = [2.0, 1.0];

/// The field names, in line order (for messages).
const FIELDS: [&str; 9] = [
    "t_s",
    "r1",
    "r2",
    "r3",
    "r4",
    "r5",
    "r6",
    "goal_distance_m",
    "goal_bearing_rad",
];

/// One sonar sweep: what a line holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sweep {
    /// Time \[s\].
    pub t_s: f64,
    /// The six obstacle sonars, left to right.
    pub sonars: [SonarReading; SONARS],
    /// Distance to the goal \[m\].
    pub goal_distance_m: f64,
    /// Bearing of the goal in the body frame, in `[-pi, pi]` \[rad\].
    pub goal_bearing_rad: f64,
}

/// What the four wheels are told in one tick (table 5-1 order: front left, rear left, rear
/// right, front right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelTick {
    /// Time of the sweep \[s\].
    pub t_s: f64,
    /// Steer angles \[rad\].
    pub steer_rad: [f64; 4],
    /// Spin rates \[rad/s\].
    pub spin_radps: [f64; 4],
}

impl fmt::Display for WheelTick {
    /// The output line: `t_s b1 b2 b3 b4 w1 w2 w3 w4`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.t_s)?;
        for x in self.steer_rad.iter().chain(&self.spin_radps) {
            // `+ 0.0` prints -0 as 0.
            write!(f, " {:.6}", x + 0.0)?;
        }
        Ok(())
    }
}

/// What is wrong with a line (or with the tick it asked for).
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// Not nine fields.
    FieldCount {
        /// How many fields the line has.
        got: usize,
    },
    /// A field is not a number.
    NotANumber {
        /// Which field.
        field: &'static str,
        /// What it says.
        text: String,
    },
    /// A field is NaN, or infinite where only a range may be.
    NotFinite {
        /// Which field.
        field: &'static str,
        /// What it says.
        text: String,
    },
    /// A range or the goal distance is negative.
    Negative {
        /// Which field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// `t_s` is not after the previous line's.
    TimeNotIncreasing {
        /// This line's time \[s\].
        t_s: f64,
        /// The previous line's time \[s\].
        previous_t_s: f64,
    },
    /// The inverse kinematics refused the tick (a tick longer than the drive accepts).
    Drive(RobotError),
    /// The steering produced something other than a body twist (not with body-twist
    /// steering).
    NotATwist,
    /// A wheel command came out non-finite (not with finite inputs; never sent).
    NonFiniteOutput,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The fix of a sonar field (`r1`..`r6`) also has the no-echo spelling.
        let sonar_hint = |field: &str, hint: &'static str| {
            if field.starts_with('r') { hint } else { "" }
        };
        match self {
            Problem::FieldCount { got } => write!(
                f,
                "{got} fields, expected 9: `t_s r1 r2 r3 r4 r5 r6 goal_distance_m \
                 goal_bearing_rad` separated by spaces (write `-` for a sonar without echo)"
            ),
            Problem::NotANumber { field, text } => write!(
                f,
                "{field} = {text:?} is not a number; write a decimal number such as 1.25{}",
                sonar_hint(field, " (or `-` / `inf` for no echo)")
            ),
            Problem::NotFinite { field, text } => write!(
                f,
                "{field} = {text:?} is not finite; write a finite number{}",
                sonar_hint(field, " (or `-` / `inf` for no echo)")
            ),
            Problem::Negative { field, value } => write!(
                f,
                "{field} = {value} is negative; distances are >= 0 m{}",
                sonar_hint(field, " (write `-` for no echo)")
            ),
            Problem::TimeNotIncreasing { t_s, previous_t_s } => write!(
                f,
                "t_s = {t_s} is not after the previous line's {previous_t_s}; times must \
                 increase strictly (remove the repeated or out-of-order line)"
            ),
            Problem::Drive(e) => write!(f, "the drive refused the tick: {e}"),
            Problem::NotATwist => f.write_str(
                "the steering gave no body twist; use Steering::BodyTwist for a 4WS robot",
            ),
            Problem::NonFiniteOutput => f.write_str(
                "a wheel command came out non-finite and was not sent; please report this line",
            ),
        }
    }
}

/// A [`Problem`] on a numbered line (1 = the first line of the input).
#[derive(Debug, Clone, PartialEq)]
pub struct LineError {
    /// The line number, from 1.
    pub line: usize,
    /// What is wrong.
    pub problem: Problem,
}

impl fmt::Display for LineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.problem)
    }
}

fn number(field: &'static str, text: &str) -> Result<f64, Problem> {
    let x: f64 = text.parse().map_err(|_| Problem::NotANumber {
        field,
        text: text.to_string(),
    })?;
    if x.is_nan() {
        return Err(Problem::NotFinite {
            field,
            text: text.to_string(),
        });
    }
    Ok(x)
}

fn finite(field: &'static str, text: &str) -> Result<f64, Problem> {
    let x = number(field, text)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Problem::NotFinite {
            field,
            text: text.to_string(),
        })
    }
}

fn non_negative(field: &'static str, x: f64) -> Result<f64, Problem> {
    if x < 0.0 {
        Err(Problem::Negative { field, value: x })
    } else {
        Ok(x)
    }
}

fn sonar(field: &'static str, text: &str) -> Result<SonarReading, Problem> {
    if text == "-" {
        return Ok(SonarReading::none(MAX_RANGE_M));
    }
    let r = non_negative(field, number(field, text)?)?;
    Ok(if r >= MAX_RANGE_M {
        SonarReading::none(MAX_RANGE_M)
    } else {
        SonarReading::echo(r)
    })
}

/// Reads one line: `Ok(None)` for a blank or comment-only line.
///
/// # Errors
/// A [`Problem`] naming the bad field and how to write it.
pub fn parse_line(text: &str) -> Result<Option<Sweep>, Problem> {
    let data = text.split_once('#').map_or(text, |(data, _)| data);
    let mut fields = [""; 9];
    let mut got = 0;
    for word in data.split_whitespace() {
        if got < fields.len() {
            fields[got] = word;
        }
        got += 1;
    }
    if got == 0 {
        return Ok(None);
    }
    if got != fields.len() {
        return Err(Problem::FieldCount { got });
    }
    let t_s = finite(FIELDS[0], fields[0])?;
    let mut sonars = [SonarReading::none(MAX_RANGE_M); SONARS];
    for (i, s) in sonars.iter_mut().enumerate() {
        *s = sonar(FIELDS[1 + i], fields[1 + i])?;
    }
    let goal_distance_m = non_negative(FIELDS[7], finite(FIELDS[7], fields[7])?)?;
    let goal_bearing_rad = wrap_angle(finite(FIELDS[8], fields[8])?);
    Ok(Some(Sweep {
        t_s,
        sonars,
        goal_distance_m,
        goal_bearing_rad,
    }))
}

/// The thesis controller and the state it carries between ticks.
#[derive(Debug)]
pub struct RobotLoop {
    stack: ControlStack,
    chassis: ChassisGeometry,
    limits: MotionLimits,
    twist: BodyTwist,
    steer_rad: [f64; 4],
    previous_t_s: Option<f64>,
    speed_mps: f64,
}

impl RobotLoop {
    /// Avoid obstacle (gain 2) + move to goal with clear ahead (gain 1), the thesis's adder,
    /// body-twist steering, the table 5-1 chassis; wheels straight ahead.
    ///
    /// # Errors
    /// Only if the thesis set-up were invalid (it is not).
    pub fn thesis() -> Result<Self, ControlError> {
        let stack = ControlStack::with_fixed_gains(
            vec![
                Box::new(AvoidObstacle::thesis()),
                Box::new(MoveToGoal::thesis_clear_ahead()),
            ],
            Box::new(Adder::thesis()),
            FixedGains::new(GAINS.to_vec()),
            Steering::BodyTwist,
        )?;
        Ok(Self {
            stack,
            chassis: ChassisGeometry::thesis(),
            limits: MotionLimits::NONE,
            twist: BodyTwist::ZERO,
            steer_rad: [0.0; 4],
            previous_t_s: None,
            speed_mps: 0.0,
        })
    }

    /// [`RobotLoop::thesis`] on a built robot: the command filter's default two lags of 0.1 s,
    /// the body ramp [`MotionLimits::thesis_physical`] and table 5-1's chassis with steering
    /// motors of 3 rad/s ([`ChassisConfig::thesis_physical`]).
    ///
    /// # Errors
    /// Only if the set-up were invalid (it is not).
    pub fn physical() -> Result<Self, ControlError> {
        let mut r = Self::thesis()?;
        r.stack = r.stack.with_command_filter(CommandFilter::default())?;
        r.chassis = ChassisGeometry::new(ChassisConfig::thesis_physical())
            .map_err(|e| ControlError::field("chassis", e.to_string()))?;
        r.limits = MotionLimits::thesis_physical();
        Ok(r)
    }

    /// The wheel angles the last tick commanded \[rad\] (0 before the first).
    pub fn steer_rad(&self) -> [f64; 4] {
        self.steer_rad
    }

    /// One control tick for one sweep. On an error nothing changes (the wheels keep their
    /// last command).
    ///
    /// # Errors
    /// [`Problem::TimeNotIncreasing`], or the drive's refusal ([`Problem::Drive`]).
    pub fn tick(&mut self, sweep: &Sweep) -> Result<WheelTick, Problem> {
        let dt_s = match self.previous_t_s {
            None => FIRST_DT_S,
            Some(previous_t_s) if sweep.t_s > previous_t_s => sweep.t_s - previous_t_s,
            Some(previous_t_s) => {
                return Err(Problem::TimeNotIncreasing {
                    t_s: sweep.t_s,
                    previous_t_s,
                });
            }
        };
        let perception = Perception {
            t_s: sweep.t_s,
            dt_s,
            // The goal comes as distance and bearing, so the behaviours need no odometry.
            posture: Posture::default(),
            speed_mps: self.speed_mps,
            obstacle_sonars: &sweep.sonars,
            obstacle_mounts: &[],
            wall_sonars: &[],
            wall_mounts: &[],
            goal: Some(GoalView {
                position_m: [0.0, 0.0],
                distance_m: sweep.goal_distance_m,
                bearing_rad: sweep.goal_bearing_rad,
            }),
            nearest_obstacle_body_m: None,
            previous_steer_rad: 0.0,
        };
        let out = self.stack.tick(perception, TickEvents::default());
        let DriveCommand::Twist(twist) = out.drive_command else {
            return Err(Problem::NotATwist);
        };
        // The ramp: no faster change of the body's motion than the motors can give.
        let (twist, _) = self.limits.apply(&self.twist, &twist, dt_s);
        let ik = self
            .chassis
            .inverse_kinematics(&twist, &self.steer_rad, Some(dt_s))
            .map_err(Problem::Drive)?;
        let tick = WheelTick {
            t_s: sweep.t_s,
            steer_rad: ik.wheels.map(|w| w.steer_angle_rad),
            spin_radps: ik.wheels.map(|w| w.wheel_speed_radps),
        };
        if !tick
            .steer_rad
            .iter()
            .chain(&tick.spin_radps)
            .all(|x| x.is_finite())
        {
            return Err(Problem::NonFiniteOutput);
        }
        self.steer_rad = tick.steer_rad;
        self.twist = ik.twist;
        self.previous_t_s = Some(sweep.t_s);
        // `Real::sqrt` (libm) rather than `f64::sqrt`, which needs std.
        self.speed_mps =
            Real::sqrt(ik.twist.vx_mps * ik.twist.vx_mps + ik.twist.vy_mps * ik.twist.vy_mps);
        Ok(tick)
    }

    /// Reads line number `line` (from 1) and ticks: `Ok(None)` for a blank or comment line.
    ///
    /// # Errors
    /// A [`LineError`] naming the line and its problem.
    pub fn line(&mut self, line: usize, text: &str) -> Result<Option<WheelTick>, LineError> {
        let at = |problem| LineError { line, problem };
        match parse_line(text).map_err(at)? {
            Some(sweep) => self.tick(&sweep).map(Some).map_err(at),
            None => Ok(None),
        }
    }
}

/// Runs the thesis controller over a whole log, calling `emit` with each tick's wheels;
/// returns the number of ticks.
///
/// # Errors
/// The first bad line's [`LineError`] (the ticks before it were emitted).
///
/// # Panics
/// Never: the thesis set-up is valid.
pub fn run_log(text: &str, emit: impl FnMut(&WheelTick)) -> Result<usize, LineError> {
    run_log_on(
        RobotLoop::thesis().expect("the thesis controller is valid"),
        text,
        emit,
    )
}

/// [`run_log`] on the controller `robot` (e.g. [`RobotLoop::physical`]).
///
/// # Errors
/// The first bad line's [`LineError`] (the ticks before it were emitted).
pub fn run_log_on(
    mut robot: RobotLoop,
    text: &str,
    mut emit: impl FnMut(&WheelTick),
) -> Result<usize, LineError> {
    let mut ticks = 0;
    for (i, line) in text.lines().enumerate() {
        if let Some(tick) = robot.line(i + 1, line)? {
            emit(&tick);
            ticks += 1;
        }
    }
    Ok(ticks)
}

/// The std part: arguments, reading lines, printing.
fn main() -> std::process::ExitCode {
    use std::io::{BufRead, Write};
    use std::process::ExitCode;

    const USAGE: &str = "usage: robot_loop [--idealised] [SONAR_LOG]   (reads stdin when no \
                         file is given; --idealised: the thesis's idealised controller)";
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let idealised = args.iter().any(|a| a == "--idealised");
    args.retain(|a| a != "--idealised");
    if args.iter().any(|a| a == "-h" || a == "--help") {
        eprintln!("{USAGE}\ninput lines: t_s r1 r2 r3 r4 r5 r6 goal_distance_m goal_bearing_rad");
        return ExitCode::SUCCESS;
    }
    if args.len() > 1 {
        eprintln!(
            "error: {} arguments given, expected at most one file\n{USAGE}",
            args.len()
        );
        return ExitCode::from(2);
    }
    let (name, input): (&str, Box<dyn BufRead>) = match args.first() {
        Some(path) => match std::fs::File::open(path) {
            Ok(f) => (path.as_str(), Box::new(std::io::BufReader::new(f))),
            Err(e) => {
                eprintln!("error: cannot open {path}: {e}; give the path of a sonar log");
                return ExitCode::from(2);
            }
        },
        None => ("<stdin>", Box::new(std::io::stdin().lock())),
    };
    let built = if idealised {
        RobotLoop::thesis()
    } else {
        RobotLoop::physical()
    };
    let mut robot = match built {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: cannot build the controller: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut out = std::io::stdout().lock();
    for (i, text) in input.lines().enumerate() {
        let line = i + 1;
        let text = match text {
            Ok(t) => t,
            Err(e) => {
                eprintln!(
                    "error: {name}: line {line}: cannot read it ({e}); the log must be UTF-8 text"
                );
                return ExitCode::FAILURE;
            }
        };
        match robot.line(line, &text) {
            Ok(Some(tick)) => {
                if let Err(e) = writeln!(out, "{tick}") {
                    // `| head` closing the pipe is not an error.
                    if e.kind() == std::io::ErrorKind::BrokenPipe {
                        return ExitCode::SUCCESS;
                    }
                    eprintln!("error: cannot write the output: {e}");
                    return ExitCode::FAILURE;
                }
            }
            Ok(None) => {}
            Err(e) => {
                eprintln!("error: {name}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
