//! The fixed-step simulation loop.
//!
//! Every [`Simulation::step`] runs one control tick of `dt_s` (default 10 ms):
//!
//! **sense** (obstacle sonar ring, wall sensors, goal or moving target, nearest obstacle) →
//! **behaviours** → **gains** → **coordination** → **steering** (the [`ControlStack`]) →
//! **kinematics** and **dynamics** (the [`Drive`]) → collision and goal checks → **record**.
//!
//! Collisions: the thesis's kinematics block stops the simulation when the robot touches a
//! wall (section 5.1.3). With [`SimConfig::stop_on_collision`] the run ends there (the
//! colliding posture is kept and recorded); without it the move into contact is replaced by
//! its slide along the contact (the component into the object removed; if even that touches,
//! the robot stays where it was) and the run goes on. Either way one
//! [`EventKind::Collision`] is recorded per contact episode (consecutive blocked ticks).
//!
//! ```
//! use braitenberg_sim::scenario::Scenario;
//! use braitenberg_sim::{EndReason, TextFormat};
//! let text = r#"
//! duration_s = 20.0
//! stop_on_collision = true
//! after_goal = "stop"
//! [world]
//! arena = { width_m = 20.0, height_m = 20.0 }
//! obstacles = [{ kind = "point", at_m = [10.0, 10.2] }]
//! goals = [{ at_m = [16.0, 10.0], reach_radius_m = 0.5 }]
//! [robot]
//! start = { x_m = 4.0, y_m = 10.0 }
//! [[behaviors]]
//! type = "avoid_obstacle"
//! [[behaviors]]
//! type = "move_to_goal"
//! "#;
//! let mut sim = Scenario::from_str(text, TextFormat::Toml)?.build()?;
//! assert_eq!(sim.run()?, EndReason::GoalsReached);
//! let rec = sim.recording();
//! let clearance = rec.signal("obstacle_clearance_m").unwrap();
//! assert!(clearance.iter().all(|&d| d > 0.0)); // went round the obstacle
//! assert_eq!(rec.summary().goals_reached, 1);
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```
//!
//! An outside agent (a learning policy, a replay of recorded commands) drives with
//! [`Simulation::step_command`] instead: the same tick with the control stack's coordinated
//! output replaced by the agent's command. [`Simulation::sense`] reads the sensors at the
//! current posture between ticks (what the agent observes); the next tick uses those
//! readings rather than reading again, so a run observed that way stays bit-identical to one
//! that is not.
//!
//! Nothing allocates per tick after [`Simulation::new`] as long as the recording stays
//! within its preallocated capacity (the time limit) and fewer than
//! [`crate::recording::EVENT_CAPACITY`] events happen.

use braitenberg_robot::{Drive, FourWheelSteer, Posture, TickRecord};
use serde::{Deserialize, Serialize};

use crate::collision::Footprint;
use crate::control::{ControlStack, TickEvents, TickOutput};
use crate::error::SimError;
use crate::recording::{EndReason, Event, EventKind, Recording, Row};
use crate::sonar::{SonarEcho, SonarRing};
use crate::world::{Obstacle, World, WorldSpec};
use braitenberg_control::{
    Coordinated, GoalView, MotionCommand, Perception, SonarMount, SonarReading, validate,
};

/// What happens when the current goal is reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AfterGoal {
    /// Go on to the next goal of the list (after the last, back to the first).
    #[default]
    Next,
    /// Keep the same goal (it counts again after the robot has left its reach radius).
    Same,
    /// Go on to the next goal; end the run when the last one is reached.
    Stop,
}

/// Run settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Fixed step \[s\] (> 0; default 0.01, the thesis's control tick).
    pub dt_s: f64,
    /// Time limit of [`Simulation::run`] \[s\] (> 0; default 60); also sizes the recording.
    pub duration_s: f64,
    /// Seed of the sonar noise streams (obstacle ring `seed`, wall sensors `seed + 1`).
    pub seed: u64,
    /// End the run at the first collision (the thesis's kinematics block).
    pub stop_on_collision: bool,
    /// What happens when a goal is reached.
    pub after_goal: AfterGoal,
    /// Track this moving target (index into the world's targets) instead of the goals.
    pub track_target: Option<usize>,
    /// Reach radius of a tracked target \[m\] (> 0; default 0.5).
    pub target_reach_radius_m: f64,
    /// Record every tick (default true).
    pub record: bool,
    /// Most ticks a run may have (`duration_s / dt_s`; default [`DEFAULT_MAX_TICKS`]): a
    /// mistyped duration or tick is an error before anything is allocated, not an abort.
    pub max_ticks: u64,
}

/// `x` in plain notation when it is of a readable size, else in scientific notation.
fn readable(x: f64) -> String {
    if x == 0.0 || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The default of [`SimConfig::max_ticks`]: 10^7 ticks (27.8 hours at the thesis's 10 ms).
pub const DEFAULT_MAX_TICKS: u64 = 10_000_000;

/// The longest tick the simulator accepts \[s\]: at 1 m/s the robot moves 0.1 m a tick, under a
/// third of the thesis footprint's radius, so it cannot pass through a wall or a thin obstacle
/// between two collision checks (at 1.2 s and more it did).
pub const MAX_SIM_DT_S: f64 = 0.1;

/// The recording reserves at most this many ticks up front; a longer run's columns grow as it
/// goes (so `duration_s` alone never reserves memory the run may not use).
pub const MAX_RESERVED_TICKS: usize = 1 << 16;

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt_s: 0.01,
            duration_s: 60.0,
            seed: 0,
            stop_on_collision: false,
            after_goal: AfterGoal::default(),
            track_target: None,
            target_reach_radius_m: 0.5,
            record: true,
            max_ticks: DEFAULT_MAX_TICKS,
        }
    }
}

impl SimConfig {
    /// Checks every value; the error names the field.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] for `dt_s <= 0`, `duration_s <= 0`, a non-finite value, or
    /// a non-positive target reach radius.
    ///
    /// ```
    /// use braitenberg_sim::simulation::SimConfig;
    /// let bad = SimConfig { dt_s: 0.0, ..SimConfig::default() };
    /// assert_eq!(bad.validate().unwrap_err().to_string(), "dt_s: must be finite and > 0 (got 0)");
    /// ```
    pub fn validate(&self) -> Result<(), SimError> {
        for (field, v) in [
            ("dt_s", self.dt_s),
            ("duration_s", self.duration_s),
            ("target_reach_radius_m", self.target_reach_radius_m),
        ] {
            validate::positive(field, v)?;
        }
        if self.dt_s > MAX_SIM_DT_S {
            return Err(SimError::field(
                "dt_s",
                format!(
                    "must be at most {MAX_SIM_DT_S} s (got {}): with longer ticks the robot can \
                     pass through thin obstacles between two collision checks; the thesis \
                     uses 0.01",
                    self.dt_s
                ),
            ));
        }
        if self.max_ticks == 0 {
            return Err(SimError::field("max_ticks", "must be at least 1"));
        }
        let ticks = (self.duration_s / self.dt_s).round();
        if ticks > self.max_ticks as f64 {
            return Err(SimError::field(
                "duration_s",
                format!(
                    "{} s at dt_s = {} s is {} ticks, more than max_ticks = {}: shorten \
                     the run, lengthen the tick, or raise max_ticks",
                    readable(self.duration_s),
                    readable(self.dt_s),
                    readable(ticks),
                    self.max_ticks
                ),
            ));
        }
        Ok(())
    }

    /// Ticks in `duration_s` (rounded to the nearest whole tick, at least 1).
    pub fn ticks(&self) -> usize {
        ((self.duration_s / self.dt_s).round() as usize).max(1)
    }
}

/// Everything a [`Simulation`] is built from. [`SimSetup::thesis`] fills the thesis's robot
/// and sensors; change fields before [`Simulation::new`].
pub struct SimSetup {
    /// The world.
    pub world: World,
    /// The drive (default [`FourWheelSteer::thesis`]).
    pub drive: Box<dyn Drive + Send>,
    /// The obstacle sonar ring (default [`SonarRing::thesis_front`]).
    pub obstacle_sonars: SonarRing,
    /// The wall-following sensors (default [`SonarRing::thesis_wall_following`]).
    pub wall_sonars: SonarRing,
    /// The footprint (default [`Footprint::thesis_robot`]).
    pub footprint: Footprint,
    /// Start posture (default the origin, heading 0).
    pub start: Posture,
    /// The control stack.
    pub control: ControlStack,
    /// Run settings.
    pub config: SimConfig,
}

impl SimSetup {
    /// The thesis robot and sensors in `world`, controlled by `control`.
    pub fn thesis(world: World, control: ControlStack) -> Self {
        Self {
            world,
            drive: Box::new(FourWheelSteer::thesis()),
            obstacle_sonars: SonarRing::thesis_front(),
            wall_sonars: SonarRing::thesis_wall_following(),
            footprint: Footprint::thesis_robot(),
            start: Posture::default(),
            control,
            config: SimConfig::default(),
        }
    }

    /// Sets the start posture.
    pub fn with_start(mut self, start: Posture) -> Self {
        self.start = start;
        self
    }

    /// Sets the run settings.
    pub fn with_config(mut self, config: SimConfig) -> Self {
        self.config = config;
        self
    }
}

/// Whether a [`Simulation::step`] left the run going. Its serde names (`"running"`,
/// `"ended"`) are what the Python module returns from its stepping methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepOutcome {
    /// The run goes on.
    Running,
    /// The run has ended (this step or before); further steps do nothing.
    Ended(EndReason),
}

/// Where [`Simulation::step_many`] stops before its count of ticks, besides the run's end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StopAt {
    /// Only at the run's end.
    #[default]
    End,
    /// Also after the first tick that ends in contact ([`Simulation::in_contact`]), so an
    /// agent can stop at the first contact in one call. The call's first tick always runs,
    /// even if the robot is in contact when it starts, so that the agent can back off.
    Contact,
}

/// What one [`Simulation::step_many`] call did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stepped {
    /// Whether the run goes on after the last tick done.
    pub outcome: StepOutcome,
    /// The ticks done: the count asked for, fewer when the run ended or a stop was reached.
    pub ticks: u64,
    /// Whether the last tick ended in contact under [`StopAt::Contact`] (no tick followed it).
    pub at_contact: bool,
}

impl Stepped {
    /// Whether no further tick belongs to the same stepping: the run ended or the stop was
    /// reached. A caller that splits one stepping into several [`Simulation::step_many`]
    /// calls (to check for an interrupt between them, say) stops there.
    pub fn stopped(&self) -> bool {
        self.at_contact || matches!(self.outcome, StepOutcome::Ended(_))
    }
}

/// The simulator: world, robot, sensors, control stack and recording.
pub struct Simulation {
    config: SimConfig,
    world: World,
    walls_world: World,
    obstacles_world: World,
    drive: Box<dyn Drive + Send>,
    obstacle_sonars: SonarRing,
    wall_sonars: SonarRing,
    obstacle_echoes: Vec<SonarEcho>,
    wall_echoes: Vec<SonarEcho>,
    obstacle_readings: Vec<SonarReading>,
    wall_readings: Vec<SonarReading>,
    obstacle_mounts: Vec<SonarMount>,
    wall_mounts: Vec<SonarMount>,
    footprint: Footprint,
    control: ControlStack,
    start: Posture,
    tick: u64,
    /// Ticks to the time limit (`duration_s / dt_s`).
    run_ticks: u64,
    goal_index: usize,
    inside_goal: bool,
    in_contact: bool,
    sensed: bool,
    /// Ticks between scans of the obstacle ring and of the wall sensors (>= 1).
    scan_period_ticks: [u64; 2],
    /// The tick the held scans were taken at; `None` after a reset or a change by hand,
    /// which makes the rings scan again whatever their rate.
    scanned_at: Option<u64>,
    unevaluated_responses: Vec<MotionCommand>,
    unevaluated_gains: Vec<f64>,
    unevaluated_emotions: Vec<f64>,
    pending: TickEvents,
    last_drive: TickRecord,
    ended: Option<EndReason>,
    recording: Recording,
}

impl core::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Simulation")
            .field("config", &self.config)
            .field("t_s", &self.time_s())
            .field("posture", &self.posture())
            .field("control", &self.control)
            .finish_non_exhaustive()
    }
}

fn walls_only(spec: &WorldSpec) -> WorldSpec {
    WorldSpec {
        walls: spec.walls.clone(),
        ..WorldSpec::default()
    }
}

fn obstacles_only(spec: &WorldSpec) -> WorldSpec {
    WorldSpec {
        obstacles: spec.obstacles.clone(),
        ..WorldSpec::default()
    }
}

impl Simulation {
    /// Validates and builds a simulation; the robot is placed at `setup.start`.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] for bad settings (`dt_s`, ...) or a tracked target that does
    /// not exist, [`SimError::StartInCollision`] when the start posture overlaps an object.
    pub fn new(setup: SimSetup) -> Result<Self, SimError> {
        let SimSetup {
            world,
            mut drive,
            mut obstacle_sonars,
            mut wall_sonars,
            footprint,
            start,
            control,
            config,
        } = setup;
        config.validate()?;
        if let Some(i) = config.track_target {
            let count = world.spec().targets.len();
            if i >= count {
                return Err(SimError::field(
                    "track_target",
                    format!("no target {i} (the world has {count})"),
                ));
            }
        }
        world.check_start(&footprint, &start)?;
        drive.set_posture(start)?;
        obstacle_sonars.reseed(config.seed);
        wall_sonars.reseed(config.seed.wrapping_add(1));
        let walls_world = World::new(walls_only(world.spec()))?;
        let obstacles_world = World::new(obstacles_only(world.spec()))?;
        let names = |r: &SonarRing| -> Vec<String> {
            r.spec().sonars.iter().map(|s| s.name.clone()).collect()
        };
        let behaviors: Vec<String> = control
            .behaviors()
            .iter()
            .map(|b| b.name().to_string())
            .collect();
        let run_ticks = config.ticks() as u64;
        let period = |r: &SonarRing| {
            r.spec().update_hz.map_or(1, |hz| {
                // At least one tick; a rate below one scan per run scans once.
                let ticks = (1.0 / (hz * config.dt_s)).round();
                if ticks.is_finite() && ticks >= 1.0 {
                    (ticks as u64).min(u64::MAX / 2)
                } else {
                    1
                }
            })
        };
        let scan_period_ticks = [period(&obstacle_sonars), period(&wall_sonars)];
        let capacity = if config.record {
            config.ticks().min(MAX_RESERVED_TICKS)
        } else {
            0
        };
        let recording = Recording::new(
            &behaviors,
            control.motivation().emotion_names(),
            &names(&obstacle_sonars),
            &names(&wall_sonars),
            capacity,
        );
        let unevaluated_responses = vec![MotionCommand::NONE; behaviors.len()];
        let unevaluated_gains = vec![f64::NAN; behaviors.len()];
        let unevaluated_emotions = vec![f64::NAN; control.motivation().emotion_names().len()];
        let mounts = |r: &SonarRing| -> Vec<SonarMount> {
            r.spec()
                .sonars
                .iter()
                .map(crate::sonar::Sonar::control_mount)
                .collect()
        };
        Ok(Self {
            obstacle_echoes: vec![SonarEcho::default(); obstacle_sonars.len()],
            wall_echoes: vec![SonarEcho::default(); wall_sonars.len()],
            obstacle_readings: vec![SonarReading::default(); obstacle_sonars.len()],
            wall_readings: vec![SonarReading::default(); wall_sonars.len()],
            obstacle_mounts: mounts(&obstacle_sonars),
            wall_mounts: mounts(&wall_sonars),
            config,
            world,
            walls_world,
            obstacles_world,
            drive,
            obstacle_sonars,
            wall_sonars,
            footprint,
            control,
            start,
            tick: 0,
            run_ticks,
            goal_index: 0,
            inside_goal: false,
            in_contact: false,
            sensed: false,
            scan_period_ticks,
            scanned_at: None,
            unevaluated_responses,
            unevaluated_gains,
            unevaluated_emotions,
            pending: TickEvents::default(),
            last_drive: TickRecord::default(),
            ended: None,
            recording,
        })
    }

    /// One tick. Does nothing once the run has ended; the tick that reaches the time limit
    /// ([`SimConfig::duration_s`]) ends the run with [`EndReason::TimeLimit`], as [`Simulation::run`] does.
    ///
    /// # Errors
    /// [`SimError::Robot`] when the drive refuses the command (a car-like drive asked to move
    /// sideways, say); [`SimError::InvalidField`] when the posture became non-finite.
    pub fn step(&mut self) -> Result<StepOutcome, SimError> {
        self.advance(None)
    }

    /// One tick driven by `cmd` instead of the behaviours: sensing, the steering strategy,
    /// the drive's kinematics, wheel limits and dynamics, collision (stop or slide, one
    /// [`EventKind::Collision`] per contact episode), goal checks, events and the record run
    /// exactly as in [`Simulation::step`], with `cmd` in place of the coordinator's output.
    /// The coordinator's own limits are not applied (the caller chose the command; the drive
    /// still enforces its wheel limits).
    ///
    /// The behaviours, the motivation and the coordinator are not evaluated: their recorded
    /// columns (`raw.*`, `gained.*`, `gain.*`, emotions) are NaN for this tick, no emotion
    /// switch happens, and the `cmd.*` columns hold `cmd`. `cmd` becomes the control stack's
    /// previous command, so behaviour ticks may follow. Replaying the `cmd.*` columns of a
    /// behaviour-driven run this way gives its postures bit for bit. Does nothing once the
    /// run has ended (after `cmd` is checked).
    ///
    /// ```
    /// use braitenberg_sim::behavior::Coordinated;
    /// use braitenberg_sim::scenario::Scenario;
    /// use braitenberg_sim::TextFormat;
    /// let text = r#"
    /// [world]
    /// arena = { width_m = 10.0, height_m = 10.0 }
    /// [robot]
    /// start = { x_m = 2.0, y_m = 5.0 }
    /// [[behaviors]]
    /// type = "move_to_goal"
    /// "#;
    /// let mut sim = Scenario::from_str(text, TextFormat::Toml)?.build()?;
    /// let cmd = Coordinated { speed_mps: 0.5, steer_rad: 0.0, yaw_rate_radps: 0.0 };
    /// sim.step_command(cmd)?;
    /// // The physical drive ramps: 1 m/s² for one 10 ms tick gives 0.01 m/s, 0.1 mm.
    /// assert!((sim.posture().x_m - 2.0001).abs() < 1e-12);
    /// let nan = Coordinated { speed_mps: f64::NAN, ..cmd };
    /// assert!(sim.step_command(nan).unwrap_err().to_string().starts_with("cmd.speed_mps"));
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`cmd.speed_mps`, `cmd.steer_rad`, `cmd.yaw_rate_radps`)
    /// for a non-finite value (nothing happens then); otherwise as [`Simulation::step`].
    pub fn step_command(&mut self, cmd: Coordinated) -> Result<StepOutcome, SimError> {
        for (field, v) in [
            ("cmd.speed_mps", cmd.speed_mps),
            ("cmd.steer_rad", cmd.steer_rad),
            ("cmd.yaw_rate_radps", cmd.yaw_rate_radps),
        ] {
            validate::finite(field, v)?;
        }
        self.advance(Some(cmd))
    }

    /// Up to `n` ticks, each a [`Simulation::step`] or, with `command`, a
    /// [`Simulation::step_command`] of that command; fewer when the run ends or, with
    /// [`StopAt::Contact`], after the first tick that ends in contact. An ended run does no
    /// tick (`ticks == 0`, the outcome [`StepOutcome::Ended`]).
    ///
    /// ```
    /// use braitenberg_sim::behavior::Coordinated;
    /// use braitenberg_sim::simulation::{StepOutcome, StopAt};
    /// use braitenberg_sim::{Scenario, TextFormat};
    /// let text = r#"
    /// [world]
    /// arena = { width_m = 10.0, height_m = 10.0 }
    /// [robot]
    /// start = { x_m = 8.5, y_m = 5.0 }
    /// [[behaviors]]
    /// type = "move_to_goal"
    /// "#;
    /// let mut sim = Scenario::from_str(text, TextFormat::Toml)?.build()?;
    /// let ahead = Coordinated { speed_mps: 1.0, steer_rad: 0.0, yaw_rate_radps: 0.0 };
    /// // Ahead at the wall 1.5 m away: the call stops at the first contact.
    /// let s = sim.step_many(1000, Some(ahead), StopAt::Contact)?;
    /// assert!(s.at_contact && s.ticks < 1000 && sim.in_contact());
    /// assert_eq!((s.outcome, sim.ticks()), (StepOutcome::Running, s.ticks));
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Simulation::step_command`] (a non-finite `command` is refused at the first tick,
    /// which then does nothing) and [`Simulation::step`]; the ticks done before an error
    /// stay done.
    pub fn step_many(
        &mut self,
        n: u64,
        command: Option<Coordinated>,
        stop: StopAt,
    ) -> Result<Stepped, SimError> {
        let mut done = Stepped {
            outcome: self.ended.map_or(StepOutcome::Running, StepOutcome::Ended),
            ticks: 0,
            at_contact: false,
        };
        while done.ticks < n && !done.stopped() {
            done.outcome = match command {
                Some(c) => self.step_command(c)?,
                None => self.step()?,
            };
            done.ticks += 1;
            done.at_contact = stop == StopAt::Contact && self.in_contact;
        }
        Ok(done)
    }

    /// Reads the obstacle sonars and the wall sensors at the current posture now, if they
    /// have not been read there yet (what an outside agent observes between ticks; the
    /// readings are then in [`Simulation::obstacle_readings`] and
    /// [`Simulation::wall_readings`]). The next tick uses these readings instead of reading
    /// again, so noise streams advance once per tick whether or not anyone looked; calling it
    /// twice reads once. Moving the robot or an obstacle by hand makes it read again.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] when the posture is not finite.
    pub fn sense(&mut self) -> Result<(), SimError> {
        if !self.sensed {
            let posture = self.drive.posture();
            let due = |period: u64| self.scanned_at.is_none() || self.tick.is_multiple_of(period);
            let [obstacle_due, wall_due] = self.scan_period_ticks.map(due);
            if obstacle_due {
                self.obstacle_sonars
                    .read(&self.world, &posture, &mut self.obstacle_echoes)?;
                // What the robot measures; the ground truth stays in the echoes.
                for (r, e) in self.obstacle_readings.iter_mut().zip(&self.obstacle_echoes) {
                    *r = e.reading();
                }
            }
            if wall_due {
                self.wall_sonars
                    .read(&self.world, &posture, &mut self.wall_echoes)?;
                for (r, e) in self.wall_readings.iter_mut().zip(&self.wall_echoes) {
                    *r = e.reading();
                }
            }
            self.sensed = true;
            self.scanned_at = Some(self.tick);
        }
        Ok(())
    }

    /// Whether the footprint touched an object on the last tick (the contact episode that
    /// [`EventKind::Collision`] marks at its start is still going on).
    pub fn in_contact(&self) -> bool {
        self.in_contact
    }

    fn advance(&mut self, external: Option<Coordinated>) -> Result<StepOutcome, SimError> {
        if let Some(end) = self.ended {
            return Ok(StepOutcome::Ended(end));
        }
        let dt_s = self.config.dt_s;
        let t_s = self.tick as f64 * dt_s;
        let posture = self.drive.posture();

        // Sense (unless `sense` already read at this posture).
        self.sense()?;
        self.sensed = false;

        let events = core::mem::take(&mut self.pending);
        let out = if let Some(c) = external {
            // The agent's command in place of behaviours -> gains -> coordination.
            TickOutput {
                responses: &self.unevaluated_responses,
                gained: &self.unevaluated_responses,
                gains: &self.unevaluated_gains,
                emotions: &self.unevaluated_emotions,
                emotion_switch: None,
                coordinated: c,
                command: c,
                drive_command: self.control.external(c),
            }
        } else {
            let goal = goal_position(&self.world, &self.config, self.goal_index, t_s)
                .map(|(at, _)| GoalView::from_posture(&posture, at));
            let tw = self.last_drive.twist;
            let perception = Perception {
                t_s,
                dt_s,
                posture,
                speed_mps: libm::hypot(tw.vx_mps, tw.vy_mps),
                obstacle_sonars: &self.obstacle_readings,
                obstacle_mounts: &self.obstacle_mounts,
                wall_sonars: &self.wall_readings,
                wall_mounts: &self.wall_mounts,
                goal,
                nearest_obstacle_body_m: nearest_obstacle_body(&self.world, &posture),
                previous_steer_rad: self.control.previous().steer_rad,
            };
            // Behaviours -> gains -> coordination -> steering.
            self.control.tick(perception, events)
        };

        // Kinematics and dynamics.
        let record = self.drive.step(&out.drive_command, dt_s)?;
        self.last_drive = record;
        let t_end = (self.tick + 1) as f64 * dt_s;
        let mut now = record.posture;

        // Collision.
        match self.world.collides(&self.footprint, &now) {
            Some(contact) => {
                if !self.in_contact {
                    self.pending.collided = true;
                    self.recording.push_event(Event {
                        t_s: t_end,
                        kind: EventKind::Collision {
                            at_m: [contact.point.x, contact.point.y],
                            robot_m: [now.x_m, now.y_m],
                            object: contact.object,
                        },
                    });
                }
                self.in_contact = true;
                if self.config.stop_on_collision {
                    self.ended = Some(EndReason::Collision);
                } else {
                    now = slide(&self.world, &self.footprint, &posture, &now, contact.normal);
                    self.drive.set_posture(now)?;
                }
            }
            None => self.in_contact = false,
        }

        // Goal.
        let mut goal_distance_m = f64::NAN;
        let mut goal_index = f64::NAN;
        if let Some((at, reach)) = goal_position(&self.world, &self.config, self.goal_index, t_end)
        {
            let d = libm::hypot(at[0] - now.x_m, at[1] - now.y_m);
            goal_distance_m = d;
            goal_index = self.config.track_target.unwrap_or(self.goal_index) as f64;
            let inside = d <= reach;
            if inside && !self.inside_goal {
                self.pending.goal_reached = true;
                self.recording.push_event(Event {
                    t_s: t_end,
                    kind: EventKind::GoalReached {
                        goal: self.config.track_target.unwrap_or(self.goal_index),
                        at_m: at,
                    },
                });
                let n = self.world.spec().goals.len();
                match (self.config.track_target, self.config.after_goal) {
                    (Some(_), _) | (None, AfterGoal::Same) => self.inside_goal = true,
                    (None, AfterGoal::Next) => self.goal_index = (self.goal_index + 1) % n,
                    (None, AfterGoal::Stop) => {
                        if self.goal_index + 1 >= n {
                            self.ended = Some(EndReason::GoalsReached);
                            self.inside_goal = true;
                        } else {
                            self.goal_index += 1;
                        }
                    }
                }
                if self.ended.is_none() && self.config.track_target.is_none() {
                    // A new goal counts only once the robot has been outside its radius (the
                    // same goal again when the list has one entry, or goals that overlap).
                    let g = self.world.spec().goals[self.goal_index];
                    self.inside_goal = g.is_reached_by([now.x_m, now.y_m]);
                }
            } else if !inside {
                self.inside_goal = false;
            }
        }

        if let Some(e) = out.emotion_switch {
            self.recording.push_event(Event {
                t_s: t_end,
                kind: EventKind::EmotionSwitch { emotion: e },
            });
        }

        // Record.
        if self.config.record {
            let obstacle_clearance_m = self.obstacles_world.clearance(&self.footprint, &now);
            let wall_clearance_m = self.walls_world.clearance(&self.footprint, &now);
            self.recording.push(&Row {
                t_s: t_end,
                posture: now,
                drive: &record,
                obstacle_sonars: &self.obstacle_readings,
                wall_sonars: &self.wall_readings,
                responses: out.responses,
                gained: out.gained,
                gains: out.gains,
                emotions: out.emotions,
                coordinated: out.command,
                clearance_m: obstacle_clearance_m.min(wall_clearance_m),
                obstacle_clearance_m,
                wall_clearance_m,
                goal_distance_m,
                goal_index,
            });
        }
        self.tick += 1;
        if self.ended.is_none() && self.tick >= self.run_ticks {
            // The time limit ends a stepped run as it ends `run` (`step` after it does nothing).
            self.ended = Some(EndReason::TimeLimit);
        }
        match self.ended {
            Some(end) => {
                self.recording.set_end(end);
                Ok(StepOutcome::Ended(end))
            }
            None => Ok(StepOutcome::Running),
        }
    }

    /// The whole ticks `seconds` of simulated time are ([`SimConfig::dt_s`] each, rounded to
    /// the nearest): what [`Simulation::run_for`] steps. More than `u64::MAX` ticks saturate
    /// (the time limit ends the run first).
    ///
    /// # Errors
    /// [`SimError::InvalidField`] `seconds` for a NaN, infinite or negative duration.
    ///
    /// ```
    /// use braitenberg_sim::{Scenario, TextFormat};
    /// let text = std::fs::read_to_string("../../scenarios/avoid_gain.toml").unwrap();
    /// let sim = Scenario::from_str(&text, TextFormat::Toml)?.build()?;
    /// assert_eq!(sim.ticks_for(0.254)?, 25); // dt 10 ms
    /// assert!(sim.ticks_for(f64::NAN).unwrap_err().to_string().starts_with("seconds"));
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    pub fn ticks_for(&self, seconds: f64) -> Result<u64, SimError> {
        let seconds = validate::non_negative("seconds", seconds)?;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok((seconds / self.config.dt_s).round() as u64)
    }

    /// Steps for `seconds` of simulated time ([`Simulation::ticks_for`]) or until the run
    /// ends.
    ///
    /// # Errors
    /// As [`Simulation::ticks_for`] and [`Simulation::step`].
    pub fn run_for(&mut self, seconds: f64) -> Result<StepOutcome, SimError> {
        let n = self.ticks_for(seconds)?;
        Ok(self.step_many(n, None, StopAt::End)?.outcome)
    }

    /// Steps to the time limit ([`SimConfig::duration_s`]) or until the run ends; returns why
    /// it ended.
    ///
    /// # Errors
    /// As [`Simulation::step`].
    pub fn run(&mut self) -> Result<EndReason, SimError> {
        // `step` ends the run at the time limit at the latest.
        loop {
            if let StepOutcome::Ended(end) = self.step()? {
                return Ok(end);
            }
        }
    }

    /// Back to the start: t = 0 at [`Simulation::start`] (the posture the simulation was
    /// built with, or the last [`Simulation::set_posture`]), with the goals, control stack,
    /// sonar noise and recording of a new run. Moved obstacles and goals stay where they
    /// are. The drive's wheel state (angles, spin rates) is kept, since [`Drive`] cannot
    /// reset it; for a bit-identical rerun build a new simulation (e.g. from the scenario).
    ///
    /// # Errors
    /// [`SimError::StartInCollision`] when a moved obstacle now overlaps the start (nothing
    /// is reset then: move the obstacle away or [`Simulation::set_posture`] elsewhere);
    /// [`SimError::Robot`] if the drive refuses the start posture (it accepted it before, so
    /// only a drive that changed its limits would).
    pub fn reset(&mut self) -> Result<(), SimError> {
        self.world.check_start(&self.footprint, &self.start)?;
        self.drive.set_posture(self.start)?;
        self.control.reset();
        self.obstacle_sonars.reseed(self.config.seed);
        self.wall_sonars.reseed(self.config.seed.wrapping_add(1));
        self.tick = 0;
        self.goal_index = 0;
        self.inside_goal = false;
        self.in_contact = false;
        self.sensed = false;
        self.scanned_at = None;
        self.pending = TickEvents::default();
        self.last_drive = TickRecord::default();
        self.ended = None;
        self.recording.clear();
        Ok(())
    }

    /// Teleports the robot (the viewer's drag); `posture` is also the start that
    /// [`Simulation::reset`] returns to from now on. Time, goals and recording go on.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] for a non-finite posture, [`SimError::StartInCollision`]
    /// when the footprint would overlap an object there (nothing changes then).
    pub fn set_posture(&mut self, posture: Posture) -> Result<(), SimError> {
        self.world.check_start(&self.footprint, &posture)?;
        self.drive.set_posture(posture)?;
        self.start = posture;
        self.in_contact = false;
        self.sensed = false;
        self.scanned_at = None;
        Ok(())
    }

    /// Moves obstacle `index` so that its reference point is at `at_m`.
    ///
    /// # Errors
    /// As [`World::move_obstacle_to`].
    pub fn move_obstacle(&mut self, index: usize, at_m: [f64; 2]) -> Result<(), SimError> {
        self.world.move_obstacle_to(index, at_m)?;
        self.sensed = false;
        self.scanned_at = None;
        self.obstacles_world.move_obstacle_to(index, at_m)
    }

    /// Moves goal `index` to `at_m`.
    ///
    /// # Errors
    /// As [`World::move_goal_to`].
    pub fn move_goal(&mut self, index: usize, at_m: [f64; 2]) -> Result<(), SimError> {
        self.world.move_goal_to(index, at_m)?;
        self.inside_goal = false;
        Ok(())
    }

    /// Sets the gain of the behaviour called `name` (fixed-gain motivations only).
    ///
    /// # Errors
    /// [`SimError::InvalidField`] for an unknown name, a non-finite gain or emotions that own
    /// the gains.
    pub fn set_gain(&mut self, name: &str, gain: f64) -> Result<(), SimError> {
        let i = self
            .control
            .behavior_index(name)
            .ok_or_else(|| SimError::field("gains", format!("unknown behaviour {name:?}")))?;
        Ok(self.control.set_gain(i, gain)?)
    }

    /// Turns per-tick recording on or off (events are always kept). With recording off a
    /// simulation can step forever without allocating (benchmarks, a live viewer that keeps
    /// its own trail).
    pub fn set_record(&mut self, on: bool) {
        self.config.record = on;
    }

    /// Simulated time \[s\].
    pub fn time_s(&self) -> f64 {
        self.tick as f64 * self.config.dt_s
    }

    /// The posture [`Simulation::reset`] returns to: the one the simulation was built with,
    /// or the last [`Simulation::set_posture`].
    pub fn start(&self) -> Posture {
        self.start
    }

    /// Ticks done.
    pub fn ticks(&self) -> u64 {
        self.tick
    }

    /// Current posture.
    pub fn posture(&self) -> Posture {
        self.drive.posture()
    }

    /// Why the run ended, if it has.
    pub fn ended(&self) -> Option<EndReason> {
        self.ended
    }

    /// Index of the current goal.
    pub fn goal_index(&self) -> usize {
        self.goal_index
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The drive.
    pub fn drive(&self) -> &dyn Drive {
        self.drive.as_ref()
    }

    /// The drive's record of the last tick.
    pub fn last_tick(&self) -> &TickRecord {
        &self.last_drive
    }

    /// The control stack.
    pub fn control(&self) -> &ControlStack {
        &self.control
    }

    /// The control stack, mutably (live gains by index; ticking it by hand does not advance
    /// the simulation).
    pub fn control_mut(&mut self) -> &mut ControlStack {
        &mut self.control
    }

    /// The footprint.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The obstacle sonar ring.
    pub fn obstacle_sonars(&self) -> &SonarRing {
        &self.obstacle_sonars
    }

    /// The wall sensors.
    pub fn wall_sonars(&self) -> &SonarRing {
        &self.wall_sonars
    }

    /// The last obstacle sonar readings: what the control stack saw.
    pub fn obstacle_readings(&self) -> &[SonarReading] {
        &self.obstacle_readings
    }

    /// The last wall sensor readings: what the control stack saw.
    pub fn wall_readings(&self) -> &[SonarReading] {
        &self.wall_readings
    }

    /// The last obstacle sonar echoes with the simulator's ground truth (true range, the
    /// object that echoed).
    pub fn obstacle_echoes(&self) -> &[SonarEcho] {
        &self.obstacle_echoes
    }

    /// The last wall sensor echoes with the simulator's ground truth.
    pub fn wall_echoes(&self) -> &[SonarEcho] {
        &self.wall_echoes
    }

    /// The obstacle sonars' mounts, as the control stack reads them.
    pub fn obstacle_mounts(&self) -> &[SonarMount] {
        &self.obstacle_mounts
    }

    /// The recording so far.
    pub fn recording(&self) -> &Recording {
        &self.recording
    }

    /// Takes the recording out (the simulation keeps an empty one of the same layout).
    pub fn take_recording(&mut self) -> Recording {
        let mut empty = self.recording.clone();
        empty.clear();
        core::mem::replace(&mut self.recording, empty)
    }
}

/// The move `from -> to` that ran into contact, replaced by its slide along the contact:
/// the displacement's component into the object (along `normal`) is removed. If the slid
/// posture still touches something, the robot stays at `from` (turned, if the turn alone
/// is free).
fn slide(
    world: &World,
    footprint: &Footprint,
    from: &Posture,
    to: &Posture,
    normal: crate::geometry::Vec2,
) -> Posture {
    let dx = to.x_m - from.x_m;
    let dy = to.y_m - from.y_m;
    let into = dx * normal.x + dy * normal.y;
    let (sx, sy) = if into > 0.0 {
        (dx - into * normal.x, dy - into * normal.y)
    } else {
        (dx, dy)
    };
    let slid = Posture::new(from.x_m + sx, from.y_m + sy, to.heading_rad);
    if world.collides(footprint, &slid).is_none() {
        return slid;
    }
    let turned = Posture::new(from.x_m, from.y_m, to.heading_rad);
    if world.collides(footprint, &turned).is_none() {
        turned
    } else {
        *from
    }
}

/// The position the robot is heading for at `t_s` and its reach radius: the tracked target,
/// else the current goal.
fn goal_position(
    world: &World,
    config: &SimConfig,
    goal_index: usize,
    t_s: f64,
) -> Option<([f64; 2], f64)> {
    let spec = world.spec();
    // The choice is the world's (`WorldSpec::current_goal`, which displays use too); the reach
    // radius is the tracked target's setting or the goal's own.
    let (i, at) = spec.current_goal(config.track_target, goal_index, t_s)?;
    let radius = match config.track_target {
        Some(_) => config.target_reach_radius_m,
        None => spec.goals.get(i)?.reach_radius_m,
    };
    Some((at, radius))
}

/// The nearest point of any obstacle to the body origin, in the body frame (the "relative
/// place of the obstacle directly calculated" of section 5.4.2). Allocation-free.
fn nearest_obstacle_body(world: &World, posture: &Posture) -> Option<[f64; 2]> {
    let p = [posture.x_m, posture.y_m];
    let mut best: Option<([f64; 2], f64)> = None;
    let mut consider = |q: [f64; 2]| {
        let d = (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((q, d));
        }
    };
    for o in &world.spec().obstacles {
        match o {
            Obstacle::Point { at_m, .. } => consider(*at_m),
            Obstacle::Circle { center_m, radius_m } => {
                let dx = p[0] - center_m[0];
                let dy = p[1] - center_m[1];
                let d = libm::hypot(dx, dy);
                if d > 0.0 {
                    consider([
                        center_m[0] + dx / d * radius_m,
                        center_m[1] + dy / d * radius_m,
                    ]);
                } else {
                    consider(*center_m);
                }
            }
            Obstacle::Polygon { points_m } => {
                let n = points_m.len();
                for i in 0..n {
                    let a = points_m[i];
                    let b = points_m[(i + 1) % n];
                    consider(closest_on_segment(p, a, b));
                }
            }
        }
    }
    best.map(|(q, _)| {
        let (x, y) = posture.world_to_body(q[0], q[1]);
        [x, y]
    })
}

fn closest_on_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    if len2 == 0.0 {
        return a;
    }
    let t = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0);
    [a[0] + t * ab[0], a[1] + t * ab[1]]
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::behavior::{Behavior, Coordinated, Coordinator, MotionCommand};
    use crate::control::Steering;
    use crate::motivation::FixedGains;
    use crate::world::Goal;

    /// Drives at 1 m/s towards the goal (or straight on).
    struct Seek;
    impl Behavior for Seek {
        fn name(&self) -> &str {
            "seek"
        }
        fn respond(&mut self, p: &Perception<'_>) -> MotionCommand {
            MotionCommand::speed_steer(1.0, p.goal.map_or(0.0, |g| g.bearing_rad))
        }
    }
    struct Sum;
    impl Coordinator for Sum {
        fn name(&self) -> &str {
            "sum"
        }
        fn coordinate(
            &mut self,
            _: &Perception<'_>,
            r: &[MotionCommand],
            g: &[f64],
        ) -> Coordinated {
            let mut c = Coordinated::default();
            for (m, k) in r.iter().zip(g) {
                c.speed_mps += m.speed_mps.unwrap_or(0.0) * k;
                c.steer_rad += m.steer_rad.unwrap_or(0.0) * k;
            }
            c
        }
    }

    /// [`Seek`] alone, summed, steering with `steering`.
    fn seek_stack(steering: Steering) -> ControlStack {
        ControlStack::with_fixed_gains(
            vec![Box::new(Seek)],
            Box::new(Sum),
            FixedGains::new(vec![1.0]),
            steering,
        )
        .unwrap()
    }

    fn sim(spec: WorldSpec, config: SimConfig, start: Posture) -> Simulation {
        let control = seek_stack(Steering::BodyTwist);
        Simulation::new(
            SimSetup::thesis(World::new(spec).unwrap(), control)
                .with_start(start)
                .with_config(config),
        )
        .unwrap()
    }

    #[test]
    fn collision_stops_the_run_like_the_kinematics_block() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let config = SimConfig {
            stop_on_collision: true,
            duration_s: 20.0,
            ..SimConfig::default()
        };
        let mut s = sim(spec, config, Posture::new(5.0, 5.0, 0.0));
        assert_eq!(s.run().unwrap(), EndReason::Collision);
        let rec = s.recording();
        let ev = rec.events()[0];
        assert!(
            matches!(ev.kind, EventKind::Collision { at_m, .. } if (at_m[0] - 10.0).abs() < 1e-9)
        );
        // 5 m to the wall minus the 0.35 m footprint at 1 m/s.
        assert!((ev.t_s - 4.65).abs() < 0.011, "{}", ev.t_s);
        assert_eq!(rec.summary().collisions, 1);
        assert_eq!(s.step().unwrap(), StepOutcome::Ended(EndReason::Collision));
    }

    #[test]
    fn blocked_robot_stays_outside_and_counts_one_episode() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let mut s = sim(spec, SimConfig::default(), Posture::new(5.0, 5.0, 0.0));
        s.run_for(10.0).unwrap();
        assert_eq!(s.recording().summary().collisions, 1);
        assert!(s.posture().x_m < 10.0 - 0.35);
        assert_eq!(s.ended(), None);
    }

    #[test]
    fn goals_in_sequence_and_stop() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0])
            .with_goal(Goal {
                at_m: [8.0, 2.0],
                reach_radius_m: 0.3,
            })
            .with_goal(Goal {
                at_m: [8.0, 8.0],
                reach_radius_m: 0.3,
            });
        let config = SimConfig {
            after_goal: AfterGoal::Stop,
            ..SimConfig::default()
        };
        let mut s = sim(spec, config, Posture::new(2.0, 2.0, 0.0));
        assert_eq!(s.run().unwrap(), EndReason::GoalsReached);
        let s = s.recording().summary();
        assert_eq!(s.goals_reached, 2);
        assert!(s.first_goal_s.unwrap() > 5.0 && s.first_goal_s.unwrap() < 6.0);
    }

    #[test]
    fn same_seed_same_bits_on_another_thread_and_after_reset() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0])
            .with_obstacle(Obstacle::point([6.0, 5.5]))
            .with_goal(Goal {
                at_m: [8.0, 8.0],
                reach_radius_m: 0.3,
            });
        let config = SimConfig {
            duration_s: 5.0,
            ..SimConfig::default()
        };
        let run = {
            let spec = spec.clone();
            move || {
                let mut s = sim(spec, config, Posture::new(2.0, 5.0, 0.0));
                s.run().unwrap();
                s.take_recording()
            }
        };
        let a = std::thread::spawn(run.clone()).join().unwrap();
        let b = run();
        assert!(a.bit_identical(&b));
        let mut s = sim(spec, config, Posture::new(2.0, 5.0, 0.0));
        s.run().unwrap();
        s.reset().unwrap();
        assert_eq!(s.time_s(), 0.0);
        assert_eq!(s.posture(), Posture::new(2.0, 5.0, 0.0));
        assert!(s.recording().is_empty() && s.ended().is_none());
    }

    #[test]
    fn reset_returns_to_the_last_set_posture_and_refuses_a_covered_start() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0])
            .with_obstacle(Obstacle::point([6.0, 5.0]));
        let built = Posture::new(2.0, 5.0, 0.0);
        let mut s = sim(spec, SimConfig::default(), built);
        assert_eq!(s.start(), built);
        s.run_for(0.5).unwrap();
        s.reset().unwrap();
        assert_eq!((s.posture(), s.ticks()), (built, 0));
        // A refused posture changes neither the robot nor the start.
        assert!(s.set_posture(Posture::new(6.0, 5.0, 0.0)).is_err());
        assert_eq!((s.posture(), s.start()), (built, built));
        let dragged = Posture::new(3.0, 3.0, 1.0);
        s.run_for(0.2).unwrap();
        s.set_posture(dragged).unwrap();
        assert_eq!(s.ticks(), 20, "teleporting keeps time");
        s.run_for(0.3).unwrap();
        assert_ne!(s.posture(), dragged);
        s.reset().unwrap();
        assert_eq!((s.posture(), s.start(), s.ticks()), (dragged, dragged, 0));
        assert!(s.recording().is_empty());
        // An obstacle moved onto the start: reset is refused and changes nothing.
        s.run_for(0.1).unwrap();
        let before = s.posture();
        s.move_obstacle(0, [3.0, 3.0]).unwrap();
        let e = s.reset().unwrap_err();
        assert!(
            matches!(e, SimError::StartInCollision { x_m, y_m, .. } if (x_m, y_m) == (3.0, 3.0)),
            "{e}"
        );
        assert_eq!((s.posture(), s.ticks()), (before, 10));
        s.move_obstacle(0, [6.0, 5.0]).unwrap();
        s.reset().unwrap();
        assert_eq!(s.posture(), dragged);
    }

    #[test]
    fn step_many_stops_at_the_end_or_the_first_contact() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let config = SimConfig {
            duration_s: 3.0,
            ..SimConfig::default()
        };
        let at = Posture::new(8.5, 5.0, 0.0);
        let ahead = Some(cmd(1.0, 0.0, 0.0));
        // In one call and in chunks of 7 (what the Python binding does between Ctrl-C
        // checks), the stepping stops after the same tick: the first in contact.
        let mut whole = sim(spec.clone(), config, at);
        let one = whole.step_many(1000, ahead, StopAt::Contact).unwrap();
        assert!(one.at_contact && one.stopped() && whole.in_contact());
        assert_eq!(
            (one.outcome, one.ticks),
            (StepOutcome::Running, whole.ticks())
        );
        assert!((100..=130).contains(&one.ticks), "{one:?}");
        let mut chunked = sim(spec.clone(), config, at);
        let mut total = 0;
        loop {
            let c = chunked.step_many(7, ahead, StopAt::Contact).unwrap();
            total += c.ticks;
            if c.stopped() {
                break;
            }
            assert_eq!(c.ticks, 7);
        }
        assert_eq!((total, chunked.posture()), (one.ticks, whole.posture()));
        // In contact already: the first tick runs (backing off leaves the contact).
        let back = whole
            .step_many(5, Some(cmd(-0.5, 0.0, 0.0)), StopAt::Contact)
            .unwrap();
        assert_eq!((back.ticks, back.at_contact), (5, false));
        // StopAt::End slides along the wall to the time limit (300 ticks).
        let rest = whole.step_many(1000, ahead, StopAt::End).unwrap();
        assert_eq!(rest.outcome, StepOutcome::Ended(EndReason::TimeLimit));
        assert_eq!((rest.ticks, whole.ticks()), (300 - one.ticks - 5, 300));
        assert!(!rest.at_contact && rest.stopped());
        // An ended run does no tick.
        let after = whole.step_many(10, None, StopAt::End).unwrap();
        assert_eq!((after.ticks, after.outcome), (0, rest.outcome));
        // A non-finite command is refused before anything moves.
        let mut fresh = sim(spec, config, at);
        let e = fresh
            .step_many(10, Some(cmd(f64::NAN, 0.0, 0.0)), StopAt::End)
            .unwrap_err();
        assert!(e.to_string().starts_with("cmd.speed_mps"), "{e}");
        assert_eq!((fresh.ticks(), fresh.posture()), (0, at));
        assert_eq!(
            fresh.step_many(0, None, StopAt::Contact).unwrap(),
            Stepped {
                outcome: StepOutcome::Running,
                ticks: 0,
                at_contact: false
            }
        );
    }

    #[test]
    fn setters_move_things_and_refuse_bad_input() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0])
            .with_obstacle(Obstacle::point([6.0, 5.0]))
            .with_goal(Goal {
                at_m: [8.0, 8.0],
                reach_radius_m: 0.3,
            });
        let mut s = sim(spec, SimConfig::default(), Posture::new(2.0, 5.0, 0.0));
        assert!(s.set_posture(Posture::new(6.0, 5.0, 0.0)).is_err());
        s.set_posture(Posture::new(3.0, 3.0, 1.0)).unwrap();
        assert_eq!(s.posture().x_m, 3.0);
        s.move_obstacle(0, [3.0, 7.0]).unwrap();
        assert_eq!(
            s.world().spec().obstacles[0].reference_point_m(),
            [3.0, 7.0]
        );
        s.move_goal(0, [1.0, 1.0]).unwrap();
        assert!(s.move_goal(3, [1.0, 1.0]).is_err());
        s.set_gain("seek", 0.0).unwrap();
        assert!(s.set_gain("nope", 1.0).is_err());
        s.step().unwrap();
        assert_eq!(s.recording().signal("gain.seek").unwrap(), &[0.0]);
        assert_eq!(s.recording().signal("x_m").unwrap(), &[3.0]);
        let oc = s.recording().signal("obstacle_clearance_m").unwrap()[0];
        assert!(
            (oc - (libm::hypot(0.0, 4.0) - 0.35 - 0.05)).abs() < 1e-9,
            "{oc}"
        );
    }

    #[test]
    fn tracks_a_moving_target_and_steer_pair_matches_twist() {
        use crate::world::Target;
        let spec =
            WorldSpec::rectangular_arena(20.0, 20.0, [0.0, 0.0]).with_target(Target::Linear {
                start_m: [10.0, 5.0],
                velocity_mps: [0.0, 0.3],
            });
        let config = SimConfig {
            track_target: Some(0),
            duration_s: 20.0,
            ..SimConfig::default()
        };
        let mut s = sim(spec.clone(), config, Posture::new(2.0, 5.0, 0.0));
        s.run().unwrap();
        let first = s
            .recording()
            .events()
            .iter()
            .find(|e| matches!(e.kind, EventKind::GoalReached { goal: 0, .. }))
            .copied()
            .expect("target reached");
        // The target moves at 0.3 m/s up from (10, 5); the robot at 1 m/s catches it in ~8.5 s.
        assert!(first.t_s > 7.0 && first.t_s < 10.0, "{}", first.t_s);
        let bad = SimConfig {
            track_target: Some(1),
            ..config
        };
        let control = seek_stack(Steering::ThesisSteerPair);
        assert!(
            Simulation::new(
                SimSetup::thesis(World::new(spec.clone()).unwrap(), control).with_config(bad)
            )
            .is_err()
        );
        // The thesis's steer pair and the body twist give the same translation.
        let control = seek_stack(Steering::ThesisSteerPair);
        let mut pair = Simulation::new(
            SimSetup::thesis(World::new(spec).unwrap(), control)
                .with_start(Posture::new(2.0, 5.0, 0.0))
                .with_config(config),
        )
        .unwrap();
        pair.run_for(3.0).unwrap();
        let mut twist = sim(
            WorldSpec::rectangular_arena(20.0, 20.0, [0.0, 0.0]).with_target(Target::Linear {
                start_m: [10.0, 5.0],
                velocity_mps: [0.0, 0.3],
            }),
            config,
            Posture::new(2.0, 5.0, 0.0),
        );
        twist.run_for(3.0).unwrap();
        let (a, b) = (pair.posture(), twist.posture());
        assert!(
            (a.x_m - b.x_m).abs() < 1e-6 && (a.y_m - b.y_m).abs() < 1e-6,
            "{a:?} {b:?}"
        );
    }

    #[test]
    fn a_single_goal_with_next_counts_once_per_visit() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]).with_goal(Goal {
            at_m: [5.0, 5.0],
            reach_radius_m: 0.5,
        });
        let mut s = sim(spec, SimConfig::default(), Posture::new(2.0, 5.0, 0.0));
        s.run_for(5.0).unwrap();
        // Each entry into the radius counts once (not once per tick inside).
        let n = s.recording().summary().goals_reached;
        let d = s.recording().signal("goal_distance_m").unwrap();
        let mut entries = usize::from(d[0] <= 0.5);
        entries += d.windows(2).filter(|w| w[0] > 0.5 && w[1] <= 0.5).count();
        let inside = d.iter().filter(|&&x| x <= 0.5).count();
        assert!(
            n >= 1 && n == entries && n < inside,
            "{n} events, {entries} entries, {inside} ticks inside"
        );
    }

    fn cmd(speed_mps: f64, steer_rad: f64, yaw_rate_radps: f64) -> Coordinated {
        Coordinated {
            speed_mps,
            steer_rad,
            yaw_rate_radps,
        }
    }

    #[test]
    fn a_straight_command_moves_the_robot_by_v_dt() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let mut s = sim(spec, SimConfig::default(), Posture::new(5.0, 5.0, 0.0));
        for k in 1..=10 {
            assert_eq!(
                s.step_command(cmd(0.8, 0.0, 0.0)).unwrap(),
                StepOutcome::Running
            );
            let p = s.posture();
            assert!(
                (p.x_m - (5.0 + 0.8 * 0.01 * f64::from(k))).abs() < 1e-12,
                "{p:?}"
            );
            assert_eq!((p.y_m, p.heading_rad), (5.0, 0.0));
        }
        // Sideways at 90 degrees of steer (the 4-wheel-steered robot can crab).
        s.step_command(cmd(0.5, core::f64::consts::FRAC_PI_2, 0.0))
            .unwrap();
        assert!((s.posture().y_m - 5.005).abs() < 1e-12);
        let rec = s.recording();
        assert_eq!(rec.len(), 11);
        assert_eq!(rec.signal("cmd.speed_mps").unwrap()[0], 0.8);
        assert_eq!(
            rec.signal("cmd.steer_rad").unwrap()[10],
            core::f64::consts::FRAC_PI_2
        );
        // The behaviours were not evaluated: their columns are NaN.
        assert!(rec.signal("gain.seek").unwrap().iter().all(|g| g.is_nan()));
        assert!(rec.signal("raw.seek.speed_mps").unwrap()[0].is_nan());
        assert_eq!(
            s.control().previous(),
            cmd(0.5, core::f64::consts::FRAC_PI_2, 0.0)
        );
        // A behaviour tick may follow (seek: 1 m/s straight on, no goal).
        s.step().unwrap();
        assert_eq!(rec_last(&s, "gain.seek"), 1.0);
        assert_eq!(rec_last(&s, "cmd.speed_mps"), 1.0);
    }

    fn rec_last(s: &Simulation, name: &str) -> f64 {
        *s.recording().signal(name).unwrap().last().unwrap()
    }

    #[test]
    fn a_non_finite_command_is_refused_naming_the_field() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let mut s = sim(spec, SimConfig::default(), Posture::new(5.0, 5.0, 0.0));
        for (c, field) in [
            (cmd(f64::NAN, 0.0, 0.0), "cmd.speed_mps"),
            (cmd(1.0, f64::INFINITY, 0.0), "cmd.steer_rad"),
            (cmd(1.0, 0.0, f64::NEG_INFINITY), "cmd.yaw_rate_radps"),
        ] {
            let e = s.step_command(c).unwrap_err();
            assert!(
                matches!(&e, SimError::InvalidField { field: f, .. } if f == field),
                "{e}"
            );
        }
        assert_eq!(s.ticks(), 0);
        assert_eq!(s.posture(), Posture::new(5.0, 5.0, 0.0));
    }

    #[test]
    fn a_command_into_a_wall_gives_one_collision_event() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let mut s = sim(
            spec.clone(),
            SimConfig::default(),
            Posture::new(8.5, 5.0, 0.0),
        );
        let mut first_contact = None;
        for k in 0..300 {
            s.step_command(cmd(1.0, 0.0, 0.0)).unwrap();
            if s.in_contact() && first_contact.is_none() {
                first_contact = Some(k + 1);
            }
        }
        // 1.5 m to the wall minus the 0.35 m footprint at 1 m/s: contact on tick 115 or 116.
        let k = first_contact.expect("contact");
        assert!((115..=116).contains(&k), "{k}");
        let events = s.recording().events();
        assert_eq!(events.len(), 1);
        assert!(matches!(
            events[0].kind,
            EventKind::Collision { at_m, .. } if (at_m[0] - 10.0).abs() < 1e-9
        ));
        // Slid, not through: the robot stays outside the wall.
        assert!(s.posture().x_m < 10.0 - 0.35 && s.posture().x_m > 9.6);
        assert!(s.in_contact());
        // Backing off ends the episode.
        s.step_command(cmd(-0.5, 0.0, 0.0)).unwrap();
        assert!(!s.in_contact());
        // With stop_on_collision the run ends there.
        let config = SimConfig {
            stop_on_collision: true,
            ..SimConfig::default()
        };
        let mut s = sim(spec, config, Posture::new(8.5, 5.0, 0.0));
        let mut outcome = StepOutcome::Running;
        for _ in 0..300 {
            outcome = s.step_command(cmd(1.0, 0.0, 0.0)).unwrap();
            if outcome != StepOutcome::Running {
                break;
            }
        }
        assert_eq!(outcome, StepOutcome::Ended(EndReason::Collision));
        assert!((s.time_s() - 1.16).abs() < 0.011, "{}", s.time_s());
    }

    fn obstacle_course() -> Simulation {
        let text = r#"
duration_s = 20.0
after_goal = "stop"
[world]
arena = { width_m = 20.0, height_m = 20.0 }
obstacles = [{ kind = "point", at_m = [10.0, 10.2] }]
goals = [{ at_m = [16.0, 10.0], reach_radius_m = 0.5 }]
[robot]
start = { x_m = 4.0, y_m = 10.0 }
[[behaviors]]
type = "avoid_obstacle"
[[behaviors]]
type = "move_to_goal"
[coordinator]
type = "adder"
head_on_gain_per_s = 1.0
"#;
        crate::scenario::Scenario::from_str(text, crate::format::TextFormat::Toml)
            .unwrap()
            .build()
            .unwrap()
    }

    #[test]
    fn replaying_a_runs_commands_gives_its_postures_bit_for_bit() {
        let mut a = obstacle_course();
        assert_eq!(a.run().unwrap(), EndReason::GoalsReached);
        let rec = a.take_recording();
        let col = |n: &str| rec.signal(n).unwrap().to_vec();
        let (v, st, w) = (
            col("cmd.speed_mps"),
            col("cmd.steer_rad"),
            col("cmd.yaw_rate_radps"),
        );
        let (x, y, h) = (col("x_m"), col("y_m"), col("heading_rad"));
        // It went round the obstacle and turned (head-on), so the replay is not trivial.
        assert!(w.iter().any(|&r| r.abs() > 0.05));
        assert!(y.iter().any(|&q| (q - 10.0).abs() > 0.2));
        let mut b = obstacle_course();
        let mut end = StepOutcome::Running;
        for i in 0..v.len() {
            // Observing between ticks changes nothing.
            b.sense().unwrap();
            end = b.step_command(cmd(v[i], st[i], w[i])).unwrap();
            let p = b.posture();
            assert_eq!(
                (p.x_m, p.y_m, p.heading_rad),
                (x[i], y[i], h[i]),
                "tick {i}"
            );
        }
        assert_eq!(end, StepOutcome::Ended(EndReason::GoalsReached));
        let replay = b.recording();
        assert_eq!(
            replay.signal("obstacle_clearance_m").unwrap(),
            rec.signal("obstacle_clearance_m").unwrap()
        );
        for n in ["front_left", "front_right", "left"] {
            let name = format!("sonar.{n}_m");
            assert_eq!(
                replay.signal(&name).unwrap(),
                rec.signal(&name).unwrap(),
                "{name}"
            );
        }
        assert_eq!(replay.events().len(), rec.events().len());
        assert_eq!(replay.summary().goals_reached, 1);
    }

    #[test]
    fn sensing_between_ticks_reads_the_current_posture_and_changes_no_run() {
        let mut a = obstacle_course();
        let mut b = obstacle_course();
        for _ in 0..300 {
            a.step().unwrap();
            b.sense().unwrap();
            b.sense().unwrap();
            b.step().unwrap();
        }
        assert!(a.recording().bit_identical(b.recording()));
        // Read at the current posture: what the next tick records.
        b.sense().unwrap();
        let now: Vec<f64> = b.obstacle_readings().iter().map(|r| r.range_m).collect();
        b.step().unwrap();
        let recorded: Vec<f64> = b
            .obstacle_sonars()
            .spec()
            .sonars
            .iter()
            .map(|s| rec_last(&b, &format!("sonar.{}_m", s.name)))
            .collect();
        assert_eq!(now, recorded);
        // Teleporting reads again at the new place: 2 m in front of the wall x = 0.
        b.set_posture(Posture::new(2.0, 5.0, core::f64::consts::PI))
            .unwrap();
        b.sense().unwrap();
        let front = b
            .obstacle_sonars()
            .spec()
            .sonars
            .iter()
            .position(|s| s.name == "front_left")
            .unwrap();
        assert!(
            (b.obstacle_readings()[front].range_m - 2.0).abs() < 1e-9,
            "{:?}",
            b.obstacle_readings()[front]
        );
    }

    #[test]
    fn simulation_is_send() {
        fn send<T: Send>() {}
        send::<Simulation>();
        send::<crate::recording::Recording>();
    }

    #[test]
    fn bad_config_and_start_are_refused() {
        let spec = WorldSpec::rectangular_arena(10.0, 10.0, [0.0, 0.0]);
        let control = || seek_stack(Steering::BodyTwist);
        let world = World::new(spec).unwrap();
        let bad_dt = SimSetup::thesis(world.clone(), control()).with_config(SimConfig {
            dt_s: -0.01,
            ..SimConfig::default()
        });
        assert!(
            matches!(Simulation::new(bad_dt), Err(SimError::InvalidField { field, .. }) if field == "dt_s")
        );
        let on_wall = SimSetup::thesis(world, control()).with_start(Posture::new(0.1, 5.0, 0.0));
        assert!(matches!(
            Simulation::new(on_wall),
            Err(SimError::StartInCollision { .. })
        ));
    }
}
