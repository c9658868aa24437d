//! Sonar range sensors: cones of rays cast into a [`World`].
//!
//! Frames: a sonar is mounted on the body at `mount_in_body` (x forward, y left,
//! yaw counter-clockwise from body x). A reading is the nearest echo inside the
//! cone, or `max_range_m` with [`SonarEcho::no_echo`] set.
//!
//! Per beam, `rays_per_beam` rays are spread evenly across the cone, edges
//! included. Each ray's hit is dropped when its incidence angle (between the
//! reversed ray and the surface normal) exceeds `grazing_limit_rad`: a sonar
//! pulse that meets a wall at a shallow angle is reflected away and never comes
//! back. Point obstacles are also found by an exact cone test
//! ([`PointEcho::Cone`]), because a fan of rays would miss a point between rays.
//!
//! ```
//! use braitenberg_robot::Posture;
//! use braitenberg_sim::sonar::{SonarEcho, SonarRing};
//! use braitenberg_sim::world::World;
//!
//! let world = World::rectangular_arena(20.0, 10.0, [0.0, 0.0])?;
//! let mut ring = SonarRing::thesis_wall_following();
//! let mut out = [SonarEcho::default(); 3];
//! ring.read(&world, &Posture::new(5.0, 3.0, 0.0), &mut out)?;
//! assert_eq!(out[0].range_m, 10.0); // front: the wall at x = 20 is 15 m away
//! assert!(out[0].no_echo);
//! assert!((out[1].range_m - 7.0).abs() < 1e-12); // left: y = 10
//! assert!((out[2].range_m - 3.0).abs() < 1e-12); // right: y = 0
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```

use braitenberg_control::{SonarMount, SonarReading};
use braitenberg_robot::Posture;
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::format::TextFormat;
use crate::geometry::{self, Vec2};
use crate::world::{MAX_CANDIDATES, ObjectId, World};
use braitenberg_control::rng::SimRng;
use braitenberg_control::validate;
use parry2d_f64::bounding_volume::Aabb;

/// Where a sensor sits on the body, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mount {
    /// Forward offset from the body origin \[m\].
    #[serde(default)]
    pub x_m: f64,
    /// Leftward offset from the body origin \[m\].
    #[serde(default)]
    pub y_m: f64,
    /// Direction of the beam axis, counter-clockwise from body x \[rad\].
    #[serde(default)]
    pub yaw_rad: f64,
}

impl Mount {
    /// Where the sensor is when the body is at `posture`: its world position (the origin its
    /// rays are cast from) and the world direction of its beam axis, `heading + yaw_rad`
    /// (not wrapped), as a posture.
    ///
    /// ```
    /// use braitenberg_sim::robot::Posture;
    /// use braitenberg_sim::sonar::Mount;
    /// let m = Mount { x_m: 0.2, y_m: 0.0, yaw_rad: 0.5 };
    /// let p = m.in_world(&Posture::new(1.0, 2.0, std::f64::consts::FRAC_PI_2));
    /// assert!((p.x_m - 1.0).abs() < 1e-12 && (p.y_m - 2.2).abs() < 1e-12);
    /// assert_eq!(p.heading_rad, std::f64::consts::FRAC_PI_2 + 0.5);
    /// ```
    pub fn in_world(&self, posture: &Posture) -> Posture {
        let (s, c) = geometry::sin_cos(posture.heading_rad);
        let at = Vec2::new(posture.x_m, posture.y_m)
            + geometry::rotate(Vec2::new(self.x_m, self.y_m), c, s);
        Posture::new(at.x, at.y, posture.heading_rad + self.yaw_rad)
    }
}

/// How a sonar detects point obstacles ([`crate::world::Obstacle::Point`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointEcho {
    /// A point obstacle echoes whenever its bearing is inside the cone and no
    /// other object is in between (the thesis's point model); its range is the
    /// distance to its collision disc.
    #[default]
    Cone,
    /// Only the rays see the obstacle's collision disc (it may fall between rays).
    RaysOnly,
}

fn default_rays() -> u32 {
    8
}

/// One sonar: a cone of rays.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sonar {
    /// Name used by behaviours to find the reading (`"front_left"`).
    pub name: String,
    /// Mount pose on the body (default: the body origin, looking forward).
    #[serde(default)]
    pub mount_in_body: Mount,
    /// Full opening angle of the cone \[rad\], in `[0, pi)`.
    pub beam_width_rad: f64,
    /// Range reported when there is no echo \[m\] (> 0).
    pub max_range_m: f64,
    /// Rays spread evenly across the cone, edges included (>= 1; 1 means the axis only).
    #[serde(default = "default_rays")]
    pub rays_per_beam: u32,
    /// A ray's echo is lost when its incidence angle exceeds this \[rad\], in
    /// `(0, pi/2]`; `None` never loses echoes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grazing_limit_rad: Option<f64>,
    /// Gaussian range noise: sigma = `noise_sigma_per_m` * range \[m/m\] (>= 0, 0 = exact).
    #[serde(default)]
    pub noise_sigma_per_m: f64,
    /// How point obstacles are seen.
    #[serde(default)]
    pub point_echo: PointEcho,
}

impl Sonar {
    /// A noiseless sonar at the body origin pointing at `yaw_rad`, without grazing loss.
    ///
    /// ```
    /// let s = braitenberg_sim::sonar::Sonar::new("front", 0.0, 16f64.to_radians(), 10.0, 8);
    /// assert_eq!(s.rays_per_beam, 8);
    /// ```
    pub fn new(
        name: impl Into<String>,
        yaw_rad: f64,
        beam_width_rad: f64,
        max_range_m: f64,
        rays_per_beam: u32,
    ) -> Self {
        Self {
            name: name.into(),
            mount_in_body: Mount {
                x_m: 0.0,
                y_m: 0.0,
                yaw_rad,
            },
            beam_width_rad,
            max_range_m,
            rays_per_beam,
            grazing_limit_rad: None,
            noise_sigma_per_m: 0.0,
            point_echo: PointEcho::Cone,
        }
    }

    /// The ray directions relative to the beam axis \[rad\], edges included.
    ///
    /// ```
    /// let s = braitenberg_sim::sonar::Sonar::new("s", 0.0, 0.2, 10.0, 3);
    /// assert_eq!(s.ray_offsets_rad().collect::<Vec<_>>(), vec![-0.1, 0.0, 0.1]);
    /// ```
    pub fn ray_offsets_rad(&self) -> impl Iterator<Item = f64> + '_ {
        let n = self.rays_per_beam.max(1);
        let w = self.beam_width_rad;
        (0..n).map(move |i| {
            if n == 1 {
                0.0
            } else {
                -0.5 * w + w * f64::from(i) / f64::from(n - 1)
            }
        })
    }

    fn validate(&self, path: &str) -> Result<(), SimError> {
        if self.name.is_empty() {
            return Err(SimError::field(format!("{path}.name"), "must not be empty"));
        }
        let m = &self.mount_in_body;
        validate::finite(format_args!("{path}.mount_in_body.x_m"), m.x_m)?;
        validate::finite(format_args!("{path}.mount_in_body.y_m"), m.y_m)?;
        validate::finite(format_args!("{path}.mount_in_body.yaw_rad"), m.yaw_rad)?;
        // Half-open ranges, unlike `validate::in_range`'s `[min, max]`.
        let w = validate::finite(format_args!("{path}.beam_width_rad"), self.beam_width_rad)?;
        if !(0.0..core::f64::consts::PI).contains(&w) {
            return Err(SimError::field(
                format!("{path}.beam_width_rad"),
                format!("must be in [0, pi) (got {w})"),
            ));
        }
        validate::positive(format_args!("{path}.max_range_m"), self.max_range_m)?;
        if self.rays_per_beam == 0 {
            return Err(SimError::field(
                format!("{path}.rays_per_beam"),
                "must be >= 1 (got 0)",
            ));
        }
        if let Some(g) = self.grazing_limit_rad {
            validate::finite(format_args!("{path}.grazing_limit_rad"), g)?;
            if !(g > 0.0 && g <= core::f64::consts::FRAC_PI_2) {
                return Err(SimError::field(
                    format!("{path}.grazing_limit_rad"),
                    format!("must be in (0, pi/2] (got {g})"),
                ));
            }
        }
        validate::non_negative(
            format_args!("{path}.noise_sigma_per_m"),
            self.noise_sigma_per_m,
        )?;
        Ok(())
    }
}

/// The description of a ring of sonars, as written in a config file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SonarRingSpec {
    /// The sonars, in reading order.
    pub sonars: Vec<Sonar>,
    /// Seed of the noise stream (used only by sonars with noise).
    #[serde(default)]
    pub noise_seed: u64,
    /// How often the ring delivers a new scan \[Hz\] (`None`: every control tick). Between
    /// scans the control stack reads the last one, as from a lidar at 10-20 Hz under a
    /// faster control loop. The simulator rounds the period to whole ticks (at least one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub update_hz: Option<f64>,
}

/// The thesis's beam width of the six front sonars: 16 degrees.
pub const THESIS_BEAM_WIDTH_RAD: f64 = 16.0 * core::f64::consts::PI / 180.0;
/// The thesis's sonar range: 10 m.
pub const THESIS_MAX_RANGE_M: f64 = 10.0;
/// Beam width of the wall-following sensors (narrow: 2 degrees, one ray).
pub const WALL_BEAM_WIDTH_RAD: f64 = 2.0 * core::f64::consts::PI / 180.0;

impl SonarRingSpec {
    /// The thesis's six front sonars (section 3.2): 16 degree beams, 10 m range,
    /// axes at +38, +23, +8, -8, -23, -38 degrees (CCW positive, so left first),
    /// named `left`, `mid_left`, `front_left`, `front_right`, `mid_right`, `right`;
    /// 8 rays per beam, no noise, no grazing loss, mounted at the body origin.
    ///
    /// Together they cover -46..+46 degrees; anything outside is in the blind
    /// spot the thesis describes in section 5.4.2.
    pub fn thesis_front() -> Self {
        let axes = [
            ("left", 38.0),
            ("mid_left", 23.0),
            ("front_left", 8.0),
            ("front_right", -8.0),
            ("mid_right", -23.0),
            ("right", -38.0),
        ];
        Self::at_axes(&axes, THESIS_BEAM_WIDTH_RAD, THESIS_MAX_RANGE_M, 8)
    }

    /// Sonars on the named axes (degrees, counter-clockwise from straight ahead), all with
    /// the same beam, range and rays; no noise, read every control tick.
    fn at_axes(axes: &[(&str, f64)], beam_width_rad: f64, max_range_m: f64, rays: u32) -> Self {
        let sonars = axes
            .iter()
            .map(|&(name, deg)| {
                Sonar::new(name, deg.to_radians(), beam_width_rad, max_range_m, rays)
            })
            .collect();
        Self {
            sonars,
            noise_seed: 0,
            update_hz: None,
        }
    }

    /// A Pioneer-style ring of 16 sonars around the whole body: axes every 22.5 degrees
    /// from straight ahead (`s0`, counter-clockwise), 25 degree beams (neighbours overlap a
    /// little), 5 m range, 8 rays per beam, read every tick.
    pub fn ring16() -> Self {
        let sonars = (0..16)
            .map(|i| {
                let deg = 22.5 * f64::from(i);
                let deg = if deg > 180.0 { deg - 360.0 } else { deg };
                Sonar::new(
                    format!("s{i}"),
                    deg.to_radians(),
                    25f64.to_radians(),
                    5.0,
                    8,
                )
            })
            .collect();
        Self {
            sonars,
            noise_seed: 0,
            update_hz: None,
        }
    }

    /// A 2D lidar: 541 single-ray beams over 270 degrees in 0.5 degree steps (`b0` at
    /// +135 degrees, left, to `b540` at -135 degrees), 30 m range, a scan at 20 Hz.
    pub fn lidar() -> Self {
        let sonars = (0..=540)
            .map(|i| {
                let deg = 135.0 - 0.5 * f64::from(i);
                Sonar::new(format!("b{i}"), deg.to_radians(), 0.0, 30.0, 1)
            })
            .collect();
        Self {
            sonars,
            noise_seed: 0,
            update_hz: Some(20.0),
        }
    }

    /// The thesis's three wall-following sensors (section 3.4): `front` at 0,
    /// `left` at +90 and `right` at -90 degrees; narrow single-ray beams, 10 m.
    pub fn thesis_wall_following() -> Self {
        let axes = [("front", 0.0), ("left", 90.0), ("right", -90.0)];
        Self::at_axes(&axes, WALL_BEAM_WIDTH_RAD, THESIS_MAX_RANGE_M, 1)
    }

    /// Checks every value; the error names the first bad field (`sonars[2].max_range_m`).
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] for an empty or repeated name, a non-finite
    /// number, a beam width outside `[0, pi)`, a non-positive range, zero rays, a
    /// grazing limit outside `(0, pi/2]` or negative noise.
    pub fn validate(&self) -> Result<(), SimError> {
        validate::positive_or_none("update_hz", self.update_hz)
            .map_err(|e| e.with_hint("leave it out to read every tick"))?;
        let mut names = std::collections::HashSet::with_capacity(self.sonars.len());
        for (i, s) in self.sonars.iter().enumerate() {
            s.validate(&format!("sonars[{i}]"))?;
            if !names.insert(s.name.as_str()) {
                return Err(SimError::field(
                    format!("sonars[{i}].name"),
                    format!("duplicate sonar name {:?}", s.name),
                ));
            }
        }
        Ok(())
    }
}

/// One reading of one simulated sonar, with the simulator's ground truth beside it: what the
/// robot measures is [`SonarEcho::reading`] (the control stack sees only that); the true range
/// and the object that echoed are for recordings and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SonarEcho {
    /// Measured range \[m\], in `[0, max_range_m]`; `max_range_m` when there is no echo.
    pub range_m: f64,
    /// `true` when nothing echoed inside the range (then `range_m == max_range_m`).
    pub no_echo: bool,
    /// The noiseless range \[m\] (equal to `range_m` without noise).
    pub true_range_m: f64,
    /// The object that echoed, if any.
    pub object: Option<ObjectId>,
}

impl SonarEcho {
    /// What the robot measures: the (noisy) range, or no echo.
    #[inline]
    pub fn reading(&self) -> SonarReading {
        SonarReading {
            range_m: self.range_m,
            no_echo: self.no_echo,
        }
    }
}

impl Sonar {
    /// Where the sonar sits and what it covers, as the control stack reads it.
    pub fn control_mount(&self) -> SonarMount {
        SonarMount {
            x_m: self.mount_in_body.x_m,
            y_m: self.mount_in_body.y_m,
            yaw_rad: self.mount_in_body.yaw_rad,
            beam_width_rad: self.beam_width_rad,
            max_range_m: self.max_range_m,
        }
    }
}

/// A beam compiled for reading: everything precomputed except the posture.
#[derive(Debug, Clone)]
struct Beam {
    origin_body: Vec2,
    axis_body: Vec2,
    first_ray: usize,
    ray_count: usize,
    max_range_m: f64,
    cos_half_width: f64,
    /// Echo kept when `cos(incidence) >= min_cos_incidence`.
    min_cos_incidence: f64,
    sigma_per_m: f64,
    point_echo: PointEcho,
}

/// A set of sonars read together into a caller-provided slice.
///
/// Owns its noise stream, so readings are a pure function of the seed and the
/// sequence of calls: bit-identical across runs, threads and platforms.
#[derive(Debug, Clone)]
pub struct SonarRing {
    spec: SonarRingSpec,
    beams: Vec<Beam>,
    ray_dirs_body: Vec<Vec2>,
    rng: SimRng,
}

impl SonarRing {
    /// Validates and compiles a ring.
    ///
    /// # Errors
    ///
    /// See [`SonarRingSpec::validate`].
    pub fn new(spec: SonarRingSpec) -> Result<Self, SimError> {
        spec.validate()?;
        let mut beams = Vec::with_capacity(spec.sonars.len());
        let mut ray_dirs_body = Vec::new();
        for s in &spec.sonars {
            let first_ray = ray_dirs_body.len();
            ray_dirs_body.extend(
                s.ray_offsets_rad()
                    .map(|off| geometry::unit(s.mount_in_body.yaw_rad + off)),
            );
            beams.push(Beam {
                origin_body: Vec2::new(s.mount_in_body.x_m, s.mount_in_body.y_m),
                axis_body: geometry::unit(s.mount_in_body.yaw_rad),
                first_ray,
                ray_count: ray_dirs_body.len() - first_ray,
                max_range_m: s.max_range_m,
                cos_half_width: geometry::sin_cos(0.5 * s.beam_width_rad).1,
                min_cos_incidence: s
                    .grazing_limit_rad
                    .map_or(f64::NEG_INFINITY, |g| geometry::sin_cos(g).1),
                sigma_per_m: s.noise_sigma_per_m,
                point_echo: s.point_echo,
            });
        }
        let rng = SimRng::seed_from_u64(spec.noise_seed);
        Ok(Self {
            spec,
            beams,
            ray_dirs_body,
            rng,
        })
    }

    /// The thesis's six front sonars; see [`SonarRingSpec::thesis_front`].
    ///
    /// # Panics
    ///
    /// Never: the preset is valid (a unit test checks it).
    pub fn thesis_front() -> Self {
        Self::new(SonarRingSpec::thesis_front()).expect("the thesis preset is valid")
    }

    /// The thesis's three wall-following sensors; see [`SonarRingSpec::thesis_wall_following`].
    ///
    /// # Panics
    ///
    /// Never: the preset is valid (a unit test checks it).
    pub fn thesis_wall_following() -> Self {
        Self::new(SonarRingSpec::thesis_wall_following()).expect("the thesis preset is valid")
    }

    /// Parses and compiles a ring from TOML, JSON or YAML text.
    ///
    /// # Errors
    ///
    /// [`SimError::Parse`] or [`SimError::InvalidField`].
    #[allow(clippy::should_implement_trait)] // takes a format, unlike FromStr
    pub fn from_str(text: &str, format: TextFormat) -> Result<Self, SimError> {
        Self::new(format.parse(text)?)
    }

    /// The description this ring was built from.
    pub fn spec(&self) -> &SonarRingSpec {
        &self.spec
    }

    /// Number of sonars (the length `read` needs).
    pub fn len(&self) -> usize {
        self.beams.len()
    }

    /// Whether the ring has no sonar.
    pub fn is_empty(&self) -> bool {
        self.beams.is_empty()
    }

    /// Total number of rays cast per read.
    pub fn ray_count(&self) -> usize {
        self.ray_dirs_body.len()
    }

    /// The index of the sonar called `name`.
    ///
    /// ```
    /// let ring = braitenberg_sim::sonar::SonarRing::thesis_front();
    /// assert_eq!(ring.index_of("front_right"), Some(3));
    /// ```
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.spec.sonars.iter().position(|s| s.name == name)
    }

    /// Restarts the noise stream from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.spec.noise_seed = seed;
        self.rng = SimRng::seed_from_u64(seed);
    }

    /// Reads every sonar from `posture` into `out[..self.len()]`, with noise.
    ///
    /// Each sonar with noise draws exactly one normal deviate per call (echo or
    /// not), so the noise stream never shifts with the scene. Allocation-free.
    ///
    /// # Errors
    ///
    /// [`SimError::BufferTooSmall`] if `out` is shorter than [`Self::len`],
    /// [`SimError::InvalidField`] (`posture.x_m`, ...) for a non-finite posture.
    pub fn read(
        &mut self,
        world: &World,
        posture: &Posture,
        out: &mut [SonarEcho],
    ) -> Result<(), SimError> {
        self.read_exact(world, posture, out)?;
        for (beam, r) in self.beams.iter().zip(out.iter_mut()) {
            if beam.sigma_per_m > 0.0 {
                let z = self.rng.standard_normal();
                if !r.no_echo {
                    let noisy = r.true_range_m + beam.sigma_per_m * r.true_range_m * z;
                    r.range_m = noisy.clamp(0.0, beam.max_range_m);
                }
            }
        }
        Ok(())
    }

    /// Reads every sonar without noise (does not advance the noise stream).
    ///
    /// # Errors
    ///
    /// [`SimError::BufferTooSmall`] if `out` is shorter than [`Self::len`],
    /// [`SimError::InvalidField`] (`posture.x_m`, ...) for a non-finite posture.
    pub fn read_exact(
        &self,
        world: &World,
        posture: &Posture,
        out: &mut [SonarEcho],
    ) -> Result<(), SimError> {
        if out.len() < self.beams.len() {
            return Err(SimError::BufferTooSmall {
                needed: self.beams.len(),
                got: out.len(),
            });
        }
        for (field, x) in [
            ("posture.x_m", posture.x_m),
            ("posture.y_m", posture.y_m),
            ("posture.heading_rad", posture.heading_rad),
        ] {
            validate::finite(field, x)?;
        }
        let (s, c) = geometry::sin_cos(posture.heading_rad);
        let position = Vec2::new(posture.x_m, posture.y_m);
        for (beam, r) in self.beams.iter().zip(out.iter_mut()) {
            *r = self.read_beam(world, beam, position, c, s);
        }
        Ok(())
    }

    #[inline]
    fn read_beam(&self, world: &World, beam: &Beam, position: Vec2, c: f64, s: f64) -> SonarEcho {
        let origin = position + geometry::rotate(beam.origin_body, c, s);
        let mut best = beam.max_range_m;
        let mut object = None;
        let rays = &self.ray_dirs_body[beam.first_ray..beam.first_ray + beam.ray_count];
        // Broad phase once per beam: the BVH leaves that overlap the box of the
        // fan (the origin and every ray's end point). Falls back to one BVH
        // descent per ray for single-ray beams or when the buffer overflows.
        let mut candidates = [0u32; MAX_CANDIDATES];
        let shared = if rays.len() > 1 {
            let mut fan = Aabb::new(origin, origin);
            for dir_body in rays {
                fan.take_point(origin + geometry::rotate(*dir_body, c, s) * best);
            }
            world.leaves_in(&fan, &mut candidates)
        } else {
            None
        };
        for dir_body in rays {
            let dir = geometry::rotate(*dir_body, c, s);
            // Only hits nearer than the best so far can matter.
            let hit = match shared {
                Some(n) => world.cast_ray_among(&candidates[..n], origin, dir, best),
                None => world.cast_ray(origin, dir, best),
            };
            let Some(hit) = hit else {
                continue;
            };
            let cos_incidence = -dir.dot(hit.normal);
            if hit.distance_m > 0.0 && cos_incidence < beam.min_cos_incidence {
                continue; // grazing: the echo is reflected away
            }
            // `cast_ray` only returns hits strictly nearer than `best`.
            best = hit.distance_m;
            object = Some(hit.object);
        }
        if beam.point_echo == PointEcho::Cone && !world.points.is_empty() {
            let axis = geometry::rotate(beam.axis_body, c, s);
            for p in &world.points {
                let d = p.center - origin;
                let dist = d.length();
                let range = (dist - p.radius_m).max(0.0);
                if range >= best {
                    continue;
                }
                if dist > p.radius_m && d.dot(axis) < beam.cos_half_width * dist {
                    continue; // outside the cone
                }
                if range > 0.0 {
                    // Occluded if something else is hit first on the line of sight.
                    if let Some(hit) = world.cast_ray(origin, d / dist, range)
                        && hit.object != p.object
                        && hit.distance_m < range
                    {
                        continue;
                    }
                }
                best = range;
                object = Some(p.object);
            }
        }
        SonarEcho {
            range_m: best,
            no_echo: object.is_none(),
            true_range_m: best,
            object,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::float_cmp)] // the same arithmetic, so the same bits
    fn a_mount_in_the_world_is_where_its_rays_start() {
        let ring = SonarRing::thesis_front();
        let posture = Posture::new(3.0, -1.0, 2.5);
        let world = World::new(crate::world::WorldSpec::default()).unwrap();
        let mut out = vec![SonarEcho::default(); ring.len()];
        ring.read_exact(&world, &posture, &mut out).unwrap();
        let (s, c) = geometry::sin_cos(posture.heading_rad);
        for (sonar, beam) in ring.spec().sonars.iter().zip(&ring.beams) {
            let p = sonar.mount_in_body.in_world(&posture);
            let origin =
                Vec2::new(posture.x_m, posture.y_m) + geometry::rotate(beam.origin_body, c, s);
            assert_eq!((p.x_m, p.y_m), (origin.x, origin.y));
            assert_eq!(p.heading_rad, 2.5 + sonar.mount_in_body.yaw_rad);
        }
    }
}
