//! Braitenberg vehicles 2a, 2b, 3a and 3b (section 2.1.2.1, figure 2-5): two stimulus sensors
//! wired straight to two wheels.

use crate::prelude::*;
use braitenberg_robot::Posture;
use serde::{Deserialize, Serialize};

use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::error::ControlError;
use crate::validate::{finite, in_range, non_negative, positive};

/// Which of Braitenberg's vehicles: how the two sensors are wired to the two wheels.
///
/// | kind | name | wiring | the source on the left |
/// |---|---|---|---|
/// | `"2a"` | fear | uncrossed, excitatory | left wheel faster: turns away, speeds up near it |
/// | `"2b"` | aggression | crossed, excitatory | right wheel faster: turns toward it and hits it |
/// | `"3a"` | love | uncrossed, inhibitory | left wheel slower: turns toward it, stops facing it |
/// | `"3b"` | explorer | crossed, inhibitory | right wheel slower: turns away, slows near it |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum VehicleKind {
    /// 2a, "fear": uncrossed excitatory connections.
    #[default]
    #[serde(rename = "2a")]
    Fear,
    /// 2b, "aggression": crossed excitatory connections.
    #[serde(rename = "2b")]
    Aggression,
    /// 3a, "love": uncrossed inhibitory connections.
    #[serde(rename = "3a")]
    Love,
    /// 3b, "explorer" (the thesis's "wander around"): crossed inhibitory connections.
    #[serde(rename = "3b")]
    Explorer,
}

impl VehicleKind {
    /// All four, in Braitenberg's order.
    pub const ALL: [VehicleKind; 4] = [Self::Fear, Self::Aggression, Self::Love, Self::Explorer];

    /// The scenario name (`"2a"`, `"2b"`, `"3a"`, `"3b"`).
    pub fn code(self) -> &'static str {
        match self {
            Self::Fear => "2a",
            Self::Aggression => "2b",
            Self::Love => "3a",
            Self::Explorer => "3b",
        }
    }

    /// Braitenberg's name (`"fear"`, `"aggression"`, `"love"`, `"explorer"`).
    pub fn nickname(self) -> &'static str {
        match self {
            Self::Fear => "fear",
            Self::Aggression => "aggression",
            Self::Love => "love",
            Self::Explorer => "explorer",
        }
    }

    /// Whether each sensor drives the wheel on the other side (2b, 3b).
    pub fn crossed(self) -> bool {
        matches!(self, Self::Aggression | Self::Explorer)
    }

    /// Whether a stronger stimulus speeds its wheel up (2a, 2b) rather than slowing it down
    /// (3a, 3b).
    pub fn excitatory(self) -> bool {
        matches!(self, Self::Fear | Self::Aggression)
    }
}

/// [`BraitenbergVehicle`]'s parameters (defaults: [`VehicleParams::default`]; the scenario
/// spec [`BraitenbergVehicleSpec`] has the same names and defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleParams {
    /// The wiring.
    pub kind: VehicleKind,
    /// Forward offset of both sensors from the body origin \[m\] (finite; default 0.3, the
    /// front of the thesis robot's 0.35 m footprint).
    pub sensor_x_m: f64,
    /// Leftward offset of the left sensor \[m\]; the right one sits at `-sensor_y_m` (> 0;
    /// default 0.1).
    pub sensor_y_m: f64,
    /// Each sensor's axis is yawed this far outward from body x: the left one to
    /// `+sensor_yaw_rad`, the right one to `-sensor_yaw_rad` \[rad\] (in `[0, pi/2]`; default
    /// 0.35, about 20 degrees).
    pub sensor_yaw_rad: f64,
    /// Distance at which a sensor facing the source reads 1/2 \[m\] (> 0; default 0.7).
    pub half_distance_m: f64,
    /// Exponent of the directional factor `max(cos angle, 0)^directivity` (>= 0; default 1;
    /// 0: no directionality).
    pub directivity: f64,
    /// The share of the stimulus a sensor reads from behind (in `[0, 1]`; default 0.1: the rear
    /// is not totally blind).
    pub rear_sensitivity: f64,
    /// The excitatory vehicles' wheel speed without stimulus \[m/s\] (>= 0, <= `max_speed_mps`;
    /// default 0.2).
    pub base_speed_mps: f64,
    /// The excitatory vehicles' wheel speed added per unit of stimulus \[m/s\] (>= 0; default
    /// 3).
    pub excitation_mps: f64,
    /// Every wheel's top speed, and the inhibitory vehicles' wheel speed without stimulus
    /// \[m/s\] (> 0; default 0.6).
    pub max_speed_mps: f64,
    /// The inhibitory vehicles' wheel speed removed per unit of stimulus \[m/s\] (>= 0;
    /// default 1.2, so they stop where each sensor reads `0.6 / 1.2 = 0.5`).
    pub inhibition_mps: f64,
    /// Distance between the two wheels \[m\] that turns the wheel speeds into a yaw rate
    /// (> 0; default 0.42, [`DifferentialDriveConfig::default`](braitenberg_robot::DifferentialDriveConfig)'s
    /// track, twice the thesis robot's mount distance `l` = 0.21 m of table 5-1).
    pub track_m: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self {
            kind: VehicleKind::Fear,
            sensor_x_m: 0.3,
            sensor_y_m: 0.1,
            sensor_yaw_rad: 0.35,
            half_distance_m: 0.7,
            directivity: 1.0,
            rear_sensitivity: 0.1,
            base_speed_mps: 0.2,
            excitation_mps: 3.0,
            max_speed_mps: 0.6,
            inhibition_mps: 1.2,
            track_m: 0.42,
        }
    }
}

impl VehicleParams {
    /// Checks every value; the errors name `braitenberg_vehicle.<field>`.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] for the first value out of its range (see the fields).
    pub fn validate(&self) -> Result<(), ControlError> {
        let f = |field: &str| format!("braitenberg_vehicle.{field}");
        finite(f("sensor_x_m"), self.sensor_x_m)?;
        positive(f("sensor_y_m"), self.sensor_y_m)?;
        in_range(
            f("sensor_yaw_rad"),
            self.sensor_yaw_rad,
            0.0,
            core::f64::consts::FRAC_PI_2,
        )?;
        positive(f("half_distance_m"), self.half_distance_m)?;
        non_negative(f("directivity"), self.directivity)?;
        in_range(f("rear_sensitivity"), self.rear_sensitivity, 0.0, 1.0)?;
        non_negative(f("base_speed_mps"), self.base_speed_mps)?;
        non_negative(f("excitation_mps"), self.excitation_mps)?;
        positive(f("max_speed_mps"), self.max_speed_mps)?;
        non_negative(f("inhibition_mps"), self.inhibition_mps)?;
        positive(f("track_m"), self.track_m)?;
        if self.base_speed_mps > self.max_speed_mps {
            return Err(ControlError::field(
                f("base_speed_mps"),
                format!(
                    "must be <= max_speed_mps ({}), the top wheel speed (got {}): lower it or \
                     raise max_speed_mps",
                    self.max_speed_mps, self.base_speed_mps
                ),
            ));
        }
        Ok(())
    }
}

/// Braitenberg's vehicles 2 and 3 (section 2.1.2.1, figure 2-5): two stimulus sensors at the
/// front, each wired to one wheel, excitatory (2: the wheel speeds up with the stimulus) or
/// inhibitory (3: it slows down), uncrossed (a: the sensor drives the wheel on its own side)
/// or crossed (b: the other side). See [`VehicleKind`] for the four.
///
/// # Stimulus
/// The source is the goal the robot perceives ([`Perception::goal`]; its world position).
/// Each sensor sits on the body at `(sensor_x_m, ±sensor_y_m)` (left `+`) with its axis yawed
/// `±sensor_yaw_rad` outward; from the posture its world position `p` and axis `a` follow.
/// With `d = |source - p|` and `phi` the angle between `a` and the direction from `p` to the
/// source, it reads
///
/// ```text
/// s = (rear + (1 - rear) max(cos phi, 0)^directivity) / (1 + (d / half_distance_m)^2)
/// ```
///
/// in `[0, 1]`: 1 on the source, 1/2 facing it from `half_distance_m`, and from behind
/// (`cos phi <= 0`) the `rear_sensitivity` share only. A sensor on the source reads 1.
///
/// # Motors
/// The left wheel is driven by the left sensor (uncrossed) or the right one (crossed), and
/// likewise the right wheel; for a driving stimulus `s`
///
/// - excitatory: `v = min(base_speed_mps + excitation_mps s, max_speed_mps)`,
/// - inhibitory: `v = max(max_speed_mps - inhibition_mps s, 0)` (at rest where
///   `s >= max_speed_mps / inhibition_mps`).
///
/// The command is the differential drive's twist for the two wheel speeds: speed
/// `(v_l + v_r) / 2`, steer 0 and yaw rate `(v_r - v_l) / track_m`. A differential drive
/// follows it with the default steering `turn_toward` (steer 0: the yaw rate passes as it is);
/// the 4-wheel-steered robot with `body_twist`. No goal: [`MotionCommand::NONE`].
///
/// ```
/// use braitenberg_control::behaviors::{BraitenbergVehicle, VehicleKind, VehicleParams};
/// use braitenberg_control::robot::Posture;
/// let love = BraitenbergVehicle::new(VehicleParams { kind: VehicleKind::Love, ..VehicleParams::default() })?;
/// // Source 3 m ahead and 1 m to the left: love turns toward it (positive yaw rate).
/// let (speed, yaw) = love.command_for(&Posture::new(0.0, 0.0, 0.0), [3.0, 1.0]);
/// assert!(speed > 0.0 && yaw > 0.0);
/// # Ok::<(), braitenberg_control::ControlError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BraitenbergVehicle {
    name: String,
    params: VehicleParams,
}

impl BraitenbergVehicle {
    /// A vehicle with `params`, named `braitenberg_vehicle`.
    ///
    /// # Errors
    /// Those of [`VehicleParams::validate`].
    pub fn new(params: VehicleParams) -> Result<Self, ControlError> {
        params.validate()?;
        Ok(Self {
            name: "braitenberg_vehicle".into(),
            params,
        })
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The parameters.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// What the left and right sensors read \[0..1\] at `posture` for a source at
    /// `source_m` (world frame).
    pub fn stimuli(&self, posture: &Posture, source_m: [f64; 2]) -> [f64; 2] {
        let p = &self.params;
        let (sin_h, cos_h) = libm::sincos(posture.heading_rad);
        [1.0, -1.0].map(|side: f64| {
            let (bx, by) = (p.sensor_x_m, side * p.sensor_y_m);
            let px = posture.x_m + bx * cos_h - by * sin_h;
            let py = posture.y_m + bx * sin_h + by * cos_h;
            let (dx, dy) = (source_m[0] - px, source_m[1] - py);
            let d = libm::hypot(dx, dy);
            let (sin_a, cos_a) = libm::sincos(posture.heading_rad + side * p.sensor_yaw_rad);
            let cos_phi = if d > 0.0 {
                (dx * cos_a + dy * sin_a) / d
            } else {
                1.0
            };
            let facing = libm::pow(cos_phi.max(0.0), p.directivity);
            let directional = p.rear_sensitivity + (1.0 - p.rear_sensitivity) * facing;
            let q = d / p.half_distance_m;
            directional / (1.0 + q * q)
        })
    }

    /// The left and right wheel speeds \[m/s\] for the left and right sensors' readings.
    pub fn wheel_speeds(&self, stimuli: [f64; 2]) -> [f64; 2] {
        let p = &self.params;
        let [s_l, s_r] = stimuli;
        let drive = if p.kind.crossed() {
            [s_r, s_l]
        } else {
            [s_l, s_r]
        };
        drive.map(|s| {
            if p.kind.excitatory() {
                (p.base_speed_mps + p.excitation_mps * s).min(p.max_speed_mps)
            } else {
                (p.max_speed_mps - p.inhibition_mps * s).max(0.0)
            }
        })
    }

    /// `(speed [m/s], yaw rate [rad/s])` at `posture` for a source at `source_m`.
    pub fn command_for(&self, posture: &Posture, source_m: [f64; 2]) -> (f64, f64) {
        let [v_l, v_r] = self.wheel_speeds(self.stimuli(posture, source_m));
        (0.5 * (v_l + v_r), (v_r - v_l) / self.params.track_m)
    }
}

impl Behavior for BraitenbergVehicle {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        let Some(goal) = perception.goal else {
            return MotionCommand::NONE;
        };
        let (speed, yaw) = self.command_for(&perception.posture, goal.position_m);
        if !(speed.is_finite() && yaw.is_finite()) {
            return MotionCommand::NONE;
        }
        MotionCommand {
            speed_mps: Some(speed),
            steer_rad: Some(0.0),
            yaw_rate_radps: Some(yaw),
        }
    }
}

/// [`BraitenbergVehicle`]'s spec (scenario `type = "braitenberg_vehicle"`): the fields of
/// [`VehicleParams`], same names and defaults.
///
/// ```toml
/// [[behaviors]]
/// type = "braitenberg_vehicle"
/// kind = "3a"                 # "2a" fear, "2b" aggression, "3a" love, "3b" explorer
/// half_distance_m = 1.0
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BraitenbergVehicleSpec {
    /// The behaviour's name; `braitenberg_vehicle` if absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// [`VehicleParams::kind`].
    pub kind: VehicleKind,
    /// [`VehicleParams::sensor_x_m`].
    pub sensor_x_m: f64,
    /// [`VehicleParams::sensor_y_m`].
    pub sensor_y_m: f64,
    /// [`VehicleParams::sensor_yaw_rad`].
    pub sensor_yaw_rad: f64,
    /// [`VehicleParams::half_distance_m`].
    pub half_distance_m: f64,
    /// [`VehicleParams::directivity`].
    pub directivity: f64,
    /// [`VehicleParams::rear_sensitivity`].
    pub rear_sensitivity: f64,
    /// [`VehicleParams::base_speed_mps`].
    pub base_speed_mps: f64,
    /// [`VehicleParams::excitation_mps`].
    pub excitation_mps: f64,
    /// [`VehicleParams::max_speed_mps`].
    pub max_speed_mps: f64,
    /// [`VehicleParams::inhibition_mps`].
    pub inhibition_mps: f64,
    /// [`VehicleParams::track_m`].
    pub track_m: f64,
}

impl Default for BraitenbergVehicleSpec {
    fn default() -> Self {
        let p = VehicleParams::default();
        Self {
            name: None,
            kind: p.kind,
            sensor_x_m: p.sensor_x_m,
            sensor_y_m: p.sensor_y_m,
            sensor_yaw_rad: p.sensor_yaw_rad,
            half_distance_m: p.half_distance_m,
            directivity: p.directivity,
            rear_sensitivity: p.rear_sensitivity,
            base_speed_mps: p.base_speed_mps,
            excitation_mps: p.excitation_mps,
            max_speed_mps: p.max_speed_mps,
            inhibition_mps: p.inhibition_mps,
            track_m: p.track_m,
        }
    }
}

impl BraitenbergVehicleSpec {
    /// The parameters.
    pub fn params(&self) -> VehicleParams {
        VehicleParams {
            kind: self.kind,
            sensor_x_m: self.sensor_x_m,
            sensor_y_m: self.sensor_y_m,
            sensor_yaw_rad: self.sensor_yaw_rad,
            half_distance_m: self.half_distance_m,
            directivity: self.directivity,
            rear_sensitivity: self.rear_sensitivity,
            base_speed_mps: self.base_speed_mps,
            excitation_mps: self.excitation_mps,
            max_speed_mps: self.max_speed_mps,
            inhibition_mps: self.inhibition_mps,
            track_m: self.track_m,
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::behavior::GoalView;

    fn vehicle(kind: VehicleKind) -> BraitenbergVehicle {
        BraitenbergVehicle::new(VehicleParams {
            kind,
            ..VehicleParams::default()
        })
        .unwrap()
    }

    fn at_origin() -> Posture {
        Posture::new(0.0, 0.0, 0.0)
    }

    fn perception(posture: Posture, goal: Option<[f64; 2]>) -> Perception<'static> {
        Perception {
            t_s: 0.0,
            dt_s: 0.01,
            posture,
            speed_mps: 0.0,
            obstacle_sonars: &[],
            obstacle_mounts: &[],
            wall_sonars: &[],
            wall_mounts: &[],
            goal: goal.map(|g| GoalView::from_posture(&posture, g)),
            nearest_obstacle_body_m: None,
            previous_steer_rad: 0.0,
        }
    }

    #[test]
    fn the_stimulus_model_on_hand_computed_points() {
        let v = vehicle(VehicleKind::Fear);
        // On the left sensor's axis (sensor at (0.3, 0.1), axis 0.35 rad), 0.7 m out: facing
        // it from the half distance reads (0.1 + 0.9 * 1) / (1 + 1) = 1/2.
        let (sa, ca) = (0.35f64.sin(), 0.35f64.cos());
        let [l, r] = v.stimuli(&at_origin(), [0.3 + 0.7 * ca, 0.1 + 0.7 * sa]);
        assert!((l - 0.5).abs() < 1e-12, "{l}");
        // The right sensor sees it off its axis and farther away: 0.27705 (by hand, as
        // (0.1 + 0.9 cos phi) / (1 + (d / 0.7)^2)).
        assert!((r - 0.277_047_531).abs() < 1e-8, "{r}");
        // Behind the robot both sensors read the rear share only: 0.1 / (1 + (d / 0.7)^2)
        // with d = hypot(2.3, 0.1).
        let [l, r] = v.stimuli(&at_origin(), [-2.0, 0.0]);
        let expected = 0.1 / (1.0 + (2.3f64.hypot(0.1) / 0.7).powi(2));
        assert!(
            (l - expected).abs() < 1e-15 && (r - expected).abs() < 1e-15,
            "{l} {r}"
        );
        assert!((expected - 0.008_462_867).abs() < 1e-8);
        // On a sensor: 1. The posture moves the sensors: turned a quarter turn left at
        // (1, 1), the left sensor sits at (0.9, 1.3).
        let turned = Posture::new(1.0, 1.0, core::f64::consts::FRAC_PI_2);
        let [l, r] = v.stimuli(&turned, [0.9, 1.3]);
        assert!((l - 1.0).abs() < 1e-12 && r < l, "{l} {r}");
        // Every reading is in [0, 1].
        for x in [-3.0, -0.5, 0.0, 0.3, 0.31, 2.0, 50.0] {
            for y in [-2.0, -0.1, 0.0, 0.1, 4.0] {
                for s in v.stimuli(&at_origin(), [x, y]) {
                    assert!((0.0..=1.0).contains(&s), "({x}, {y}): {s}");
                }
            }
        }
    }

    #[test]
    fn a_source_straight_ahead_gives_no_turn_for_every_kind() {
        for kind in VehicleKind::ALL {
            let mut v = vehicle(kind);
            let c = v.respond(&perception(at_origin(), Some([3.0, 0.0])));
            assert_eq!(c.yaw_rate_radps, Some(0.0), "{kind:?}");
            assert_eq!(c.steer_rad, Some(0.0), "{kind:?}");
            // Both sensors read 0.058714 at 3 m: 2a, 2b drive 0.2 + 3 * 0.058714, 3a, 3b
            // 0.6 - 1.2 * 0.058714.
            let expected = if kind.excitatory() {
                0.376_142
            } else {
                0.529_543
            };
            let v = c.speed_mps.unwrap();
            assert!((v - expected).abs() < 1e-6, "{kind:?}: {v}");
        }
    }

    #[test]
    fn a_source_on_the_left_repels_2a_and_3b_and_attracts_2b_and_3a() {
        // Omnidirectional sensors at (0, +-0.5), half distance 1 m, track 0.5 m, gains 1: a
        // source at (0, 1.5) is 1 m from the left sensor (s = 1/2) and 2 m from the right
        // one (s = 1/5).
        let params = VehicleParams {
            sensor_x_m: 0.0,
            sensor_y_m: 0.5,
            sensor_yaw_rad: 0.0,
            half_distance_m: 1.0,
            directivity: 0.0,
            rear_sensitivity: 0.0,
            base_speed_mps: 0.2,
            excitation_mps: 1.0,
            max_speed_mps: 1.0,
            inhibition_mps: 1.0,
            track_m: 0.5,
            kind: VehicleKind::Fear,
        };
        let source = [0.0, 1.5];
        let stimuli = BraitenbergVehicle::new(params)
            .unwrap()
            .stimuli(&at_origin(), source);
        assert!((stimuli[0] - 0.5).abs() < 1e-15 && (stimuli[1] - 0.2).abs() < 1e-15);
        // (kind, left wheel, right wheel, speed, yaw rate): 2a 0.2 + (0.5, 0.2), 2b crossed
        // 0.2 + (0.2, 0.5), 3a 1 - (0.5, 0.2), 3b crossed 1 - (0.2, 0.5); yaw rate
        // (v_r - v_l) / 0.5.
        let cases = [
            (VehicleKind::Fear, [0.7, 0.4], 0.55, -0.6),
            (VehicleKind::Aggression, [0.4, 0.7], 0.55, 0.6),
            (VehicleKind::Love, [0.5, 0.8], 0.65, 0.6),
            (VehicleKind::Explorer, [0.8, 0.5], 0.65, -0.6),
        ];
        for (kind, wheels, speed, yaw) in cases {
            let mut v = BraitenbergVehicle::new(VehicleParams { kind, ..params }).unwrap();
            let w = v.wheel_speeds(stimuli);
            assert!(
                (w[0] - wheels[0]).abs() < 1e-12 && (w[1] - wheels[1]).abs() < 1e-12,
                "{kind:?}: {w:?}"
            );
            let c = v.respond(&perception(at_origin(), Some(source)));
            let (s, y) = (c.speed_mps.unwrap(), c.yaw_rate_radps.unwrap());
            assert!((s - speed).abs() < 1e-12, "{kind:?}: speed {s}");
            assert!((y - yaw).abs() < 1e-12, "{kind:?}: yaw rate {y}");
        }
        // The default vehicles, source at (2, 1) (ahead, to the left): the same signs,
        // 2a/2b -+0.3386 rad/s, 3a/3b +-0.1355 rad/s.
        for (kind, yaw) in [
            (VehicleKind::Fear, -0.338_631),
            (VehicleKind::Aggression, 0.338_631),
            (VehicleKind::Love, 0.135_452),
            (VehicleKind::Explorer, -0.135_452),
        ] {
            let (_, y) = vehicle(kind).command_for(&at_origin(), [2.0, 1.0]);
            assert!((y - yaw).abs() < 1e-6, "{kind:?}: {y}");
        }
    }

    #[test]
    fn love_slows_to_rest_near_the_source_and_aggression_speeds_up() {
        // Straight ahead at 5, 3, 2, 1.5, 1.2, 1 and 0.8 m.
        let distances = [5.0, 3.0, 2.0, 1.5, 1.2, 1.0, 0.8];
        let speeds = |kind| distances.map(|d| vehicle(kind).command_for(&at_origin(), [d, 0.0]).0);
        let love = speeds(VehicleKind::Love);
        let aggression = speeds(VehicleKind::Aggression);
        for w in love.windows(2) {
            assert!(w[1] < w[0] || w[1] == 0.0, "love: {love:?}");
        }
        for w in aggression.windows(2) {
            assert!(w[1] >= w[0], "aggression: {aggression:?}");
        }
        // Love: 0.5757 m/s at 5 m, 0.0694 at 1 m, at rest at 0.8 m (each sensor reads
        // 0.567 > 0.6 / 1.2).
        assert!((love[0] - 0.575_567).abs() < 1e-6, "{love:?}");
        assert!((love[5] - 0.069_437).abs() < 1e-6, "{love:?}");
        assert_eq!(love[6], 0.0);
        // Aggression: 0.2611 m/s at 5 m, 0.3761 at 3 m, the top speed 0.6 from 2 m on.
        assert!((aggression[0] - 0.261_083).abs() < 1e-6, "{aggression:?}");
        assert!((aggression[1] - 0.376_142).abs() < 1e-6, "{aggression:?}");
        assert_eq!(aggression[2], 0.6);
    }

    #[test]
    fn no_goal_no_command() {
        for kind in VehicleKind::ALL {
            assert_eq!(
                vehicle(kind).respond(&perception(at_origin(), None)),
                MotionCommand::NONE
            );
        }
    }

    #[test]
    fn kinds_have_braitenbergs_names_and_wiring() {
        let codes = VehicleKind::ALL.map(VehicleKind::code);
        assert_eq!(codes, ["2a", "2b", "3a", "3b"]);
        let names = VehicleKind::ALL.map(VehicleKind::nickname);
        assert_eq!(names, ["fear", "aggression", "love", "explorer"]);
        for k in VehicleKind::ALL {
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.code()));
            assert_eq!(serde_json::from_str::<VehicleKind>(&json).unwrap(), k);
        }
        assert!(serde_json::from_str::<VehicleKind>("\"fear\"").is_err());
        assert_eq!(
            VehicleKind::ALL.map(|k| (k.crossed(), k.excitatory())),
            [(false, true), (true, true), (false, false), (true, false)]
        );
    }

    #[test]
    fn the_spec_has_the_defaults_and_refuses_unknown_keys() {
        let spec: BraitenbergVehicleSpec = serde_json::from_str(r#"{"kind": "3b"}"#).unwrap();
        assert_eq!(
            spec.params(),
            VehicleParams {
                kind: VehicleKind::Explorer,
                ..VehicleParams::default()
            }
        );
        assert_eq!(
            BraitenbergVehicleSpec::default().params(),
            VehicleParams::default()
        );
        assert!(serde_json::from_str::<BraitenbergVehicleSpec>(r#"{"gain": 1.0}"#).is_err());
        assert!(serde_json::from_str::<BraitenbergVehicleSpec>(r#"{"kind": "4"}"#).is_err());
    }

    #[test]
    fn every_parameter_is_checked_naming_its_field() {
        let d = VehicleParams::default();
        let bad = [
            (
                VehicleParams {
                    sensor_x_m: f64::NAN,
                    ..d
                },
                "sensor_x_m",
            ),
            (
                VehicleParams {
                    sensor_y_m: 0.0,
                    ..d
                },
                "sensor_y_m",
            ),
            (
                VehicleParams {
                    sensor_yaw_rad: -0.1,
                    ..d
                },
                "sensor_yaw_rad",
            ),
            (
                VehicleParams {
                    sensor_yaw_rad: 2.0,
                    ..d
                },
                "sensor_yaw_rad",
            ),
            (
                VehicleParams {
                    half_distance_m: 0.0,
                    ..d
                },
                "half_distance_m",
            ),
            (
                VehicleParams {
                    directivity: -1.0,
                    ..d
                },
                "directivity",
            ),
            (
                VehicleParams {
                    rear_sensitivity: 1.5,
                    ..d
                },
                "rear_sensitivity",
            ),
            (
                VehicleParams {
                    base_speed_mps: -0.1,
                    ..d
                },
                "base_speed_mps",
            ),
            (
                VehicleParams {
                    base_speed_mps: 0.7,
                    ..d
                },
                "base_speed_mps",
            ),
            (
                VehicleParams {
                    excitation_mps: f64::INFINITY,
                    ..d
                },
                "excitation_mps",
            ),
            (
                VehicleParams {
                    max_speed_mps: 0.0,
                    ..d
                },
                "max_speed_mps",
            ),
            (
                VehicleParams {
                    inhibition_mps: -1.0,
                    ..d
                },
                "inhibition_mps",
            ),
            (VehicleParams { track_m: 0.0, ..d }, "track_m"),
        ];
        for (p, field) in bad {
            let e = BraitenbergVehicle::new(p).unwrap_err();
            assert!(
                matches!(&e, ControlError::InvalidField { field: f, .. }
                    if *f == format!("braitenberg_vehicle.{field}")),
                "{field}: {e}"
            );
        }
        let e = BraitenbergVehicle::new(VehicleParams {
            base_speed_mps: 0.7,
            ..d
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("must be <= max_speed_mps (0.6)") && e.contains("raise max_speed_mps"));
        // Through the scenario spec, with its name.
        let spec: crate::BehaviorSpec =
            serde_json::from_str(r#"{"type": "braitenberg_vehicle", "half_distance_m": -1}"#)
                .unwrap();
        let e = spec.build().map(|_| ()).unwrap_err().to_string();
        assert_eq!(
            e,
            "braitenberg_vehicle.half_distance_m: must be finite and > 0 (got -1)"
        );
        let spec: crate::BehaviorSpec = serde_json::from_str(
            r#"{"type": "braitenberg_vehicle", "name": "love", "kind": "3a"}"#,
        )
        .unwrap();
        assert_eq!(spec.build().unwrap().name(), "love");
    }
}
