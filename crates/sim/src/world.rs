//! The 2D world: walls, obstacles, goals and moving targets, and ray casts against it.
//!
//! A [`WorldSpec`] is the plain description (serde: TOML, JSON, YAML). A [`World`]
//! is a validated spec compiled into parry shapes with one [`Bvh`] over all of
//! them; every query ([`World::cast_ray`], the sonars, collision and clearance)
//! goes through that one acceleration structure and allocates nothing.
//!
//! ```
//! use braitenberg_sim::world::{Obstacle, World, WorldSpec};
//! use braitenberg_sim::geometry::Vec2;
//!
//! // The thesis's set-up: four walls around a rectangle and one point obstacle.
//! let spec = WorldSpec::rectangular_arena(20.0, 10.0, [0.0, 0.0])
//!     .with_obstacle(Obstacle::point([12.0, 5.0]));
//! let world = World::new(spec)?;
//! let hit = world.cast_ray(Vec2::new(2.0, 5.0), Vec2::new(-1.0, 0.0), 10.0).unwrap();
//! assert!((hit.distance_m - 2.0).abs() < 1e-12);
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```

use std::path::Path;

use braitenberg_control::validate;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::query::{Ray, RayCast, RayIntersection};
use parry2d_f64::shape::{Ball, ConvexPolygon, Segment, Shape};
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::format::TextFormat;
use crate::geometry::{self, Pose, Vec2, v2};
pub use crate::object::ObjectId;

/// Default collision radius of a point obstacle \[m\].
pub const DEFAULT_POINT_RADIUS_M: f64 = 0.05;

fn default_point_radius() -> f64 {
    DEFAULT_POINT_RADIUS_M
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde skip_serializing_if takes &T
fn is_false(b: &bool) -> bool {
    !*b
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde skip_serializing_if takes &T
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// A wall: a thin, infinitely hard line the robot must not cross.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Wall {
    /// One straight segment from `a_m` to `b_m` \[m\].
    Segment {
        /// First end \[m\].
        a_m: [f64; 2],
        /// Second end \[m\].
        b_m: [f64; 2],
    },
    /// Consecutive points joined by segments; `closed` also joins the last to the first.
    Polyline {
        /// The vertices \[m\] (at least 2).
        points_m: Vec<[f64; 2]>,
        /// Whether the last point is joined back to the first.
        #[serde(default, skip_serializing_if = "is_false")]
        closed: bool,
    },
    /// The four walls of an axis-aligned rectangle whose lower-left corner is `origin_m`.
    Rectangle {
        /// Lower-left corner \[m\].
        origin_m: [f64; 2],
        /// Extent along world x \[m\].
        width_m: f64,
        /// Extent along world y \[m\].
        height_m: f64,
    },
}

impl Wall {
    /// The segments of this wall, in order (segment `k` is `ObjectId::Wall { segment: k }`).
    ///
    /// ```
    /// use braitenberg_sim::world::Wall;
    /// let w = Wall::Rectangle { origin_m: [0.0, 0.0], width_m: 2.0, height_m: 1.0 };
    /// assert_eq!(w.segments().count(), 4);
    /// ```
    pub fn segments(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let (pts, closed): (Vec<Vec2>, bool) = match self {
            Wall::Segment { a_m, b_m } => (vec![v2(*a_m), v2(*b_m)], false),
            Wall::Polyline { points_m, closed } => {
                (points_m.iter().copied().map(v2).collect(), *closed)
            }
            Wall::Rectangle {
                origin_m,
                width_m,
                height_m,
            } => {
                let o = v2(*origin_m);
                (
                    vec![
                        o,
                        o + Vec2::new(*width_m, 0.0),
                        o + Vec2::new(*width_m, *height_m),
                        o + Vec2::new(0.0, *height_m),
                    ],
                    true,
                )
            }
        };
        let n = pts.len();
        let count = if closed { n } else { n.saturating_sub(1) };
        (0..count).map(move |i| (pts[i], pts[(i + 1) % n]))
    }
}

/// An obstacle: a solid object inside the arena.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    /// The thesis's obstacle: a point. For collision it is a disc of
    /// `collision_radius_m` (default [`DEFAULT_POINT_RADIUS_M`]); sonars see it
    /// whenever its bearing lies inside their cone (see [`crate::sonar::PointEcho`]).
    Point {
        /// Position \[m\].
        at_m: [f64; 2],
        /// Radius of the disc used for collision and ray casts \[m\] (> 0).
        #[serde(default = "default_point_radius")]
        collision_radius_m: f64,
    },
    /// A solid disc.
    Circle {
        /// Centre \[m\].
        center_m: [f64; 2],
        /// Radius \[m\] (> 0).
        radius_m: f64,
    },
    /// A solid simple polygon, convex or not, vertices in either orientation.
    Polygon {
        /// The vertices \[m\] (at least 3, no self-intersection, non-zero area).
        points_m: Vec<[f64; 2]>,
    },
}

impl Obstacle {
    /// A point obstacle with the default collision radius.
    pub fn point(at_m: [f64; 2]) -> Self {
        Obstacle::Point {
            at_m,
            collision_radius_m: DEFAULT_POINT_RADIUS_M,
        }
    }

    /// The reference point that [`World::move_obstacle_to`] places: the centre of
    /// a point or circle, the vertex average of a polygon.
    ///
    /// ```
    /// use braitenberg_sim::world::Obstacle;
    /// let o = Obstacle::Polygon { points_m: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]] };
    /// assert_eq!(o.reference_point_m(), [1.0, 1.0]);
    /// ```
    pub fn reference_point_m(&self) -> [f64; 2] {
        match self {
            Obstacle::Point { at_m, .. } => *at_m,
            Obstacle::Circle { center_m, .. } => *center_m,
            Obstacle::Polygon { points_m } => {
                let n = points_m.len().max(1) as f64;
                let (sx, sy) = points_m
                    .iter()
                    .fold((0.0, 0.0), |(sx, sy), p| (sx + p[0], sy + p[1]));
                [sx / n, sy / n]
            }
        }
    }

    /// The same obstacle with its [`Obstacle::reference_point_m`] at `at_m`: a point's or
    /// circle's centre set exactly (so moving it away and back restores it bit for bit), a
    /// polygon's vertices kept at their offsets from their average.
    #[must_use]
    pub fn placed_at(&self, at_m: [f64; 2]) -> Self {
        let mut o = self.clone();
        match &mut o {
            Obstacle::Point { at_m: p, .. } => *p = at_m,
            Obstacle::Circle { center_m, .. } => *center_m = at_m,
            Obstacle::Polygon { points_m } => {
                let r = self.reference_point_m();
                for p in points_m.iter_mut() {
                    *p = [at_m[0] + (p[0] - r[0]), at_m[1] + (p[1] - r[1])];
                }
            }
        }
        o
    }

    /// The radius \[m\] of the disc around [`Obstacle::reference_point_m`] that holds the
    /// obstacle: a point's collision radius, a circle's radius, a polygon's farthest vertex.
    ///
    /// ```
    /// use braitenberg_sim::world::Obstacle;
    /// let o = Obstacle::Polygon { points_m: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]] };
    /// assert_eq!(o.extent_radius_m(), 2f64.sqrt());
    /// assert_eq!(Obstacle::point([3.0, 4.0]).extent_radius_m(), 0.05);
    /// ```
    pub fn extent_radius_m(&self) -> f64 {
        match self {
            Obstacle::Point {
                collision_radius_m, ..
            } => *collision_radius_m,
            Obstacle::Circle { radius_m, .. } => *radius_m,
            Obstacle::Polygon { points_m } => {
                let c = self.reference_point_m();
                points_m
                    .iter()
                    .map(|p| (p[0] - c[0]).hypot(p[1] - c[1]))
                    .fold(0.0, f64::max)
            }
        }
    }

    /// Moves the obstacle by `delta_m`.
    pub fn translate(&mut self, delta_m: [f64; 2]) {
        let shift = |p: &mut [f64; 2]| {
            p[0] += delta_m[0];
            p[1] += delta_m[1];
        };
        match self {
            Obstacle::Point { at_m, .. } => shift(at_m),
            Obstacle::Circle { center_m, .. } => shift(center_m),
            Obstacle::Polygon { points_m } => points_m.iter_mut().for_each(shift),
        }
    }
}

/// A goal for Move-to-Goal: a place and how close counts as reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// Position \[m\].
    pub at_m: [f64; 2],
    /// The goal is reached when the robot origin is within this distance \[m\] (> 0).
    pub reach_radius_m: f64,
}

impl Goal {
    /// Whether a point is within the reach radius.
    ///
    /// ```
    /// use braitenberg_sim::world::Goal;
    /// let g = Goal { at_m: [1.0, 1.0], reach_radius_m: 0.5 };
    /// assert!(g.is_reached_by([1.3, 1.0]));
    /// assert!(!g.is_reached_by([2.0, 1.0]));
    /// ```
    pub fn is_reached_by(&self, point_m: [f64; 2]) -> bool {
        let d = v2(point_m) - v2(self.at_m);
        d.length_squared() <= self.reach_radius_m * self.reach_radius_m
    }
}

/// A moving target for the Track behaviour; its position is a function of time.
///
/// Targets are not physical: sonars do not see them and they do not collide.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Target {
    /// `start_m + velocity_mps * t`.
    Linear {
        /// Position at t = 0 \[m\].
        start_m: [f64; 2],
        /// Constant velocity \[m/s\].
        velocity_mps: [f64; 2],
    },
    /// A circle around `center_m`, counter-clockwise for positive angular speed.
    Circular {
        /// Centre of the orbit \[m\].
        center_m: [f64; 2],
        /// Orbit radius \[m\] (>= 0).
        radius_m: f64,
        /// Angular speed \[rad/s\].
        angular_speed_radps: f64,
        /// Angle at t = 0, CCW from world x \[rad\].
        #[serde(default, skip_serializing_if = "is_zero")]
        phase_rad: f64,
    },
    /// Along the closed loop through `points_m` at constant speed, starting at the first point.
    WaypointLoop {
        /// The waypoints \[m\] (at least 2, loop of non-zero length).
        points_m: Vec<[f64; 2]>,
        /// Speed along the loop \[m/s\] (> 0).
        speed_mps: f64,
    },
}

impl Target {
    /// The target's position at time `t_s` \[s\]. Allocation-free.
    ///
    /// ```
    /// use braitenberg_sim::world::Target;
    /// let t = Target::WaypointLoop { points_m: vec![[0.0, 0.0], [2.0, 0.0]], speed_mps: 1.0 };
    /// assert_eq!(t.position_at(1.0), [1.0, 0.0]);
    /// assert_eq!(t.position_at(3.0), [1.0, 0.0]); // on the way back
    /// assert_eq!(t.position_at(4.0), [0.0, 0.0]); // one lap
    /// ```
    pub fn position_at(&self, t_s: f64) -> [f64; 2] {
        match self {
            Target::Linear {
                start_m,
                velocity_mps,
            } => [
                start_m[0] + velocity_mps[0] * t_s,
                start_m[1] + velocity_mps[1] * t_s,
            ],
            Target::Circular {
                center_m,
                radius_m,
                angular_speed_radps,
                phase_rad,
            } => {
                let (s, c) = geometry::sin_cos(phase_rad + angular_speed_radps * t_s);
                [center_m[0] + radius_m * c, center_m[1] + radius_m * s]
            }
            Target::WaypointLoop {
                points_m,
                speed_mps,
            } => {
                let n = points_m.len();
                let seg = |i: usize| (v2(points_m[i]), v2(points_m[(i + 1) % n]));
                let total: f64 = (0..n)
                    .map(|i| {
                        let (a, b) = seg(i);
                        (b - a).length()
                    })
                    .sum();
                if n == 0 || total <= 0.0 {
                    return points_m.first().copied().unwrap_or([0.0, 0.0]);
                }
                let mut s = (speed_mps * t_s).rem_euclid(total);
                for i in 0..n {
                    let (a, b) = seg(i);
                    let len = (b - a).length();
                    if s <= len && len > 0.0 {
                        let p = a + (b - a) * (s / len);
                        return [p.x, p.y];
                    }
                    s -= len;
                }
                points_m[0]
            }
        }
    }
}

/// The plain description of a world, as written in a world file.
///
/// TOML example:
///
/// ```toml
/// [[walls]]
/// kind = "rectangle"
/// origin_m = [0.0, 0.0]
/// width_m = 20.0
/// height_m = 10.0
///
/// [[obstacles]]
/// kind = "point"
/// at_m = [12.0, 5.0]
///
/// [[goals]]
/// at_m = [18.0, 8.0]
/// reach_radius_m = 0.5
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// Walls (segments, polylines, rectangles).
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// Solid obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Goals for Move-to-Goal.
    #[serde(default)]
    pub goals: Vec<Goal>,
    /// Moving targets for Track.
    #[serde(default)]
    pub targets: Vec<Target>,
}

impl WorldSpec {
    /// The thesis's arena: four walls around a `width_m` x `height_m` rectangle
    /// whose lower-left corner is `origin_m` \[m\].
    ///
    /// ```
    /// let spec = braitenberg_sim::world::WorldSpec::rectangular_arena(20.0, 10.0, [0.0, 0.0]);
    /// assert_eq!(spec.walls.len(), 1);
    /// ```
    pub fn rectangular_arena(width_m: f64, height_m: f64, origin_m: [f64; 2]) -> Self {
        Self {
            walls: vec![Wall::Rectangle {
                origin_m,
                width_m,
                height_m,
            }],
            ..Self::default()
        }
    }

    /// Adds a wall.
    pub fn with_wall(mut self, wall: Wall) -> Self {
        self.walls.push(wall);
        self
    }

    /// Adds an obstacle.
    pub fn with_obstacle(mut self, obstacle: Obstacle) -> Self {
        self.obstacles.push(obstacle);
        self
    }

    /// Adds a goal.
    pub fn with_goal(mut self, goal: Goal) -> Self {
        self.goals.push(goal);
        self
    }

    /// Adds a moving target.
    pub fn with_target(mut self, target: Target) -> Self {
        self.targets.push(target);
        self
    }

    /// Checks every value; the error names the first bad field.
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] for a non-finite number, a non-positive radius,
    /// speed or size, a zero-length wall segment, or a polygon with fewer than 3
    /// points, zero area, repeated consecutive points or self-intersections.
    ///
    /// ```
    /// use braitenberg_sim::world::{Obstacle, WorldSpec};
    /// let spec = WorldSpec::default()
    ///     .with_obstacle(Obstacle::Circle { center_m: [0.0, 0.0], radius_m: -1.0 });
    /// let err = spec.validate().unwrap_err();
    /// assert_eq!(err.to_string(), "obstacles[0].radius_m: must be finite and > 0 (got -1)");
    /// ```
    pub fn validate(&self) -> Result<(), SimError> {
        for (i, w) in self.walls.iter().enumerate() {
            validate_wall(&format!("walls[{i}]"), w)?;
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            validate_obstacle(&format!("obstacles[{i}]"), o)?;
        }
        for (i, g) in self.goals.iter().enumerate() {
            let p = format!("goals[{i}]");
            validate::point(format_args!("{p}.at_m"), g.at_m)?;
            validate::positive(format_args!("{p}.reach_radius_m"), g.reach_radius_m)?;
        }
        for (i, t) in self.targets.iter().enumerate() {
            validate_target(&format!("targets[{i}]"), t)?;
        }
        Ok(())
    }
}

/// Exact equality of two points: a zero-length edge is only the exact repeat.
#[allow(clippy::float_cmp)]
fn same_point(a: [f64; 2], b: [f64; 2]) -> bool {
    a == b
}

fn validate_wall(path: &str, wall: &Wall) -> Result<(), SimError> {
    match wall {
        Wall::Segment { a_m, b_m } => {
            validate::point(format_args!("{path}.a_m"), *a_m)?;
            validate::point(format_args!("{path}.b_m"), *b_m)?;
            if same_point(*a_m, *b_m) {
                return Err(SimError::field(
                    format!("{path}.b_m"),
                    "zero-length wall: must differ from a_m",
                ));
            }
        }
        Wall::Polyline { points_m, closed } => {
            let field = format!("{path}.points_m");
            validate::points(&field, points_m, 2)?;
            let n = points_m.len();
            let count = if *closed { n } else { n - 1 };
            for k in 0..count {
                if same_point(points_m[k], points_m[(k + 1) % n]) {
                    return Err(SimError::field(
                        format!("{field}[{}]", (k + 1) % n),
                        format!("zero-length wall segment: equals points_m[{k}]"),
                    ));
                }
            }
        }
        Wall::Rectangle {
            origin_m,
            width_m,
            height_m,
        } => {
            validate::point(format_args!("{path}.origin_m"), *origin_m)?;
            validate::positive(format_args!("{path}.width_m"), *width_m)?;
            validate::positive(format_args!("{path}.height_m"), *height_m)?;
        }
    }
    Ok(())
}

fn validate_obstacle(path: &str, obstacle: &Obstacle) -> Result<(), SimError> {
    match obstacle {
        Obstacle::Point {
            at_m,
            collision_radius_m,
        } => {
            validate::point(format_args!("{path}.at_m"), *at_m)?;
            validate::positive(
                format_args!("{path}.collision_radius_m"),
                *collision_radius_m,
            )?;
        }
        Obstacle::Circle { center_m, radius_m } => {
            validate::point(format_args!("{path}.center_m"), *center_m)?;
            validate::positive(format_args!("{path}.radius_m"), *radius_m)?;
        }
        Obstacle::Polygon { points_m } => {
            let field = format!("{path}.points_m");
            validate::points(&field, points_m, 3)?;
            let n = points_m.len();
            for k in 0..n {
                if same_point(points_m[k], points_m[(k + 1) % n]) {
                    return Err(SimError::field(
                        format!("{field}[{}]", (k + 1) % n),
                        format!("degenerate polygon: repeats points_m[{k}]"),
                    ));
                }
            }
            let pts: Vec<Vec2> = points_m.iter().copied().map(v2).collect();
            if let Some((i, j)) = geometry::first_self_intersection(&pts) {
                return Err(SimError::field(
                    field,
                    format!("polygon is not simple: edge {i} touches edge {j}"),
                ));
            }
            let area = 0.5 * geometry::twice_signed_area(&pts).abs();
            if area <= 1e-12 {
                return Err(SimError::field(
                    field,
                    format!("degenerate polygon: zero area (got {area} m^2)"),
                ));
            }
        }
    }
    Ok(())
}

fn validate_target(path: &str, target: &Target) -> Result<(), SimError> {
    match target {
        Target::Linear {
            start_m,
            velocity_mps,
        } => {
            validate::point(format_args!("{path}.start_m"), *start_m)?;
            validate::point(format_args!("{path}.velocity_mps"), *velocity_mps)?;
        }
        Target::Circular {
            center_m,
            radius_m,
            angular_speed_radps,
            phase_rad,
        } => {
            validate::point(format_args!("{path}.center_m"), *center_m)?;
            validate::non_negative(format_args!("{path}.radius_m"), *radius_m)?;
            validate::finite(
                format_args!("{path}.angular_speed_radps"),
                *angular_speed_radps,
            )?;
            validate::finite(format_args!("{path}.phase_rad"), *phase_rad)?;
        }
        Target::WaypointLoop {
            points_m,
            speed_mps,
        } => {
            let field = format!("{path}.points_m");
            validate::points(&field, points_m, 2)?;
            validate::positive(format_args!("{path}.speed_mps"), *speed_mps)?;
            let n = points_m.len();
            let total: f64 = (0..n)
                .map(|i| (v2(points_m[(i + 1) % n]) - v2(points_m[i])).length())
                .sum();
            if total <= 0.0 {
                return Err(SimError::field(field, "loop has zero length"));
            }
        }
    }
    Ok(())
}

/// The nearest hit of a ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Distance from the ray origin to the hit \[m\].
    pub distance_m: f64,
    /// The hit point in the world frame \[m\].
    pub point: Vec2,
    /// Unit surface normal at the hit, facing the ray (its dot with the ray
    /// direction is <= 0). Zero when the ray starts inside a solid.
    pub normal: Vec2,
    /// The object hit.
    pub object: ObjectId,
}

/// A compiled parry shape in world coordinates (no per-query transform).
#[derive(Debug, Clone)]
pub(crate) enum Primitive {
    Segment(Segment),
    Ball { center: Vec2, ball: Ball },
    Convex(ConvexPolygon),
}

impl Primitive {
    /// The shape and its pose (identity except for balls, placed at their centre).
    #[inline]
    pub(crate) fn shape_and_pose(&self) -> (&dyn Shape, Pose) {
        match self {
            Primitive::Segment(s) => (s, Pose::IDENTITY),
            Primitive::Ball { center, ball } => (ball, Pose::from_translation(*center)),
            Primitive::Convex(c) => (c, Pose::IDENTITY),
        }
    }

    #[inline]
    fn cast(&self, ray: &Ray, max_toi: f64) -> Option<RayIntersection> {
        match self {
            Primitive::Segment(s) => s.cast_local_ray_and_get_normal(ray, max_toi, true),
            Primitive::Ball { center, ball } => {
                let local = Ray::new(ray.origin - *center, ray.dir);
                ball.cast_local_ray_and_get_normal(&local, max_toi, true)
            }
            Primitive::Convex(c) => c.cast_local_ray_and_get_normal(ray, max_toi, true),
        }
    }

    fn aabb(&self) -> Aabb {
        let (shape, pose) = self.shape_and_pose();
        shape.compute_aabb(&pose)
    }
}

/// One leaf of the BVH: a primitive and the object it belongs to.
#[derive(Debug, Clone)]
pub(crate) struct Leaf {
    pub(crate) primitive: Primitive,
    pub(crate) object: ObjectId,
}

/// A point obstacle as the sonar cone test sees it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointTarget {
    pub(crate) center: Vec2,
    pub(crate) radius_m: f64,
    pub(crate) object: ObjectId,
}

/// A validated world compiled for fast queries.
///
/// Built once (or after an edit through [`World::move_obstacle_to`] and friends);
/// queries take `&self` and never allocate, so one `World` can be shared by
/// many threads.
#[derive(Debug, Clone)]
pub struct World {
    spec: WorldSpec,
    pub(crate) leaves: Vec<Leaf>,
    pub(crate) bvh: Bvh,
    /// `aabbs[i]` bounds `leaves[i]` (the BVH's leaf boxes).
    pub(crate) aabbs: Vec<Aabb>,
    pub(crate) points: Vec<PointTarget>,
}

/// Capacity of the fixed candidate buffer of [`World::leaves_in`].
pub(crate) const MAX_CANDIDATES: usize = 32;

/// Ray-box slab test with a precomputed inverse direction: the entry distance,
/// or `f64::MAX` when the ray misses the box within `max_toi`.
#[inline]
fn slab(mins: Vec2, maxs: Vec2, origin: Vec2, inv_dir: Vec2, max_toi: f64) -> f64 {
    let t1 = (mins - origin) * inv_dir;
    let t2 = (maxs - origin) * inv_dir;
    let t_near = t1.min(t2).max_element().max(0.0);
    let t_far = t1.max(t2).min_element().min(max_toi);
    if t_near <= t_far { t_near } else { f64::MAX }
}

fn compile_polygon(points_m: &[[f64; 2]]) -> Option<Vec<ConvexPolygon>> {
    let mut pts: Vec<Vec2> = points_m.iter().copied().map(v2).collect();
    if geometry::twice_signed_area(&pts) < 0.0 {
        pts.reverse();
    }
    if geometry::is_convex_ccw(&pts) {
        return Some(vec![ConvexPolygon::from_convex_polyline(pts)?]);
    }
    let triangles = geometry::ear_clip(&pts)?;
    let pieces = parry2d_f64::transformation::hertel_mehlhorn(&pts, &triangles);
    pieces
        .into_iter()
        .map(ConvexPolygon::from_convex_polyline)
        .collect()
}

impl World {
    /// Validates `spec` and compiles it.
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] naming the first bad value (see [`WorldSpec::validate`]).
    pub fn new(spec: WorldSpec) -> Result<Self, SimError> {
        spec.validate()?;
        let mut world = Self {
            spec,
            leaves: Vec::new(),
            bvh: Bvh::new(),
            aabbs: Vec::new(),
            points: Vec::new(),
        };
        world.rebuild()?;
        Ok(world)
    }

    /// The thesis's arena without obstacles: see [`WorldSpec::rectangular_arena`].
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] if a size is not positive or a value is not finite.
    pub fn rectangular_arena(
        width_m: f64,
        height_m: f64,
        origin_m: [f64; 2],
    ) -> Result<Self, SimError> {
        Self::new(WorldSpec::rectangular_arena(width_m, height_m, origin_m))
    }

    /// Parses a world from text in the given format and validates it.
    ///
    /// # Errors
    ///
    /// [`SimError::Parse`] for malformed text or unknown fields,
    /// [`SimError::InvalidField`] for bad values.
    ///
    /// ```
    /// use braitenberg_sim::world::World;
    /// use braitenberg_sim::TextFormat;
    /// let text = r#"{"obstacles": [{"kind": "circle", "center_m": [1, 1], "radius_m": 0}]}"#;
    /// let err = World::from_str(text, TextFormat::Json).unwrap_err();
    /// assert_eq!(err.to_string(), "obstacles[0].radius_m: must be finite and > 0 (got 0)");
    /// ```
    #[allow(clippy::should_implement_trait)] // takes a format, unlike FromStr
    pub fn from_str(text: &str, format: TextFormat) -> Result<Self, SimError> {
        Self::new(format.parse(text)?)
    }

    /// Loads a world file; the format comes from the extension (`.toml`, `.json`, `.yaml`, `.yml`).
    ///
    /// # Errors
    ///
    /// [`SimError::UnknownFormat`], [`SimError::Io`], [`SimError::Parse`] or
    /// [`SimError::InvalidField`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SimError> {
        let (text, format) = crate::files::read_document(path.as_ref())?;
        Self::from_str(&text, format)
    }

    /// Writes the world's spec as text.
    ///
    /// # Errors
    ///
    /// [`SimError::Serialize`] if the format cannot represent a value.
    pub fn to_string(&self, format: TextFormat) -> Result<String, SimError> {
        format.write(&self.spec)
    }

    /// The description this world was built from (including later moves).
    pub fn spec(&self) -> &WorldSpec {
        &self.spec
    }

    /// Replaces an obstacle and rebuilds the acceleration structure.
    ///
    /// # Errors
    ///
    /// [`SimError::NoSuchObject`] for a bad index, [`SimError::InvalidField`]
    /// for a bad obstacle (the world is then left unchanged).
    pub fn set_obstacle(&mut self, index: usize, obstacle: Obstacle) -> Result<(), SimError> {
        let count = self.spec.obstacles.len();
        if index >= count {
            return Err(SimError::NoSuchObject {
                kind: "obstacle",
                index,
                count,
            });
        }
        validate_obstacle(&format!("obstacles[{index}]"), &obstacle)?;
        let old = core::mem::replace(&mut self.spec.obstacles[index], obstacle);
        if let Err(e) = self.rebuild() {
            self.spec.obstacles[index] = old;
            self.rebuild()?;
            return Err(e);
        }
        Ok(())
    }

    /// Moves an obstacle so that its [`Obstacle::reference_point_m`] is at `at_m`
    /// (the viewer's drag), then rebuilds the acceleration structure.
    ///
    /// # Errors
    ///
    /// [`SimError::NoSuchObject`] for a bad index, [`SimError::InvalidField`] for a
    /// non-finite position.
    ///
    /// ```
    /// use braitenberg_sim::world::{Obstacle, World, WorldSpec};
    /// use braitenberg_sim::geometry::Vec2;
    /// let mut world = World::new(WorldSpec::default().with_obstacle(
    ///     Obstacle::Circle { center_m: [5.0, 0.0], radius_m: 1.0 }))?;
    /// world.move_obstacle_to(0, [3.0, 0.0])?;
    /// let hit = world.cast_ray(Vec2::ZERO, Vec2::X, 10.0).unwrap();
    /// assert!((hit.distance_m - 2.0).abs() < 1e-12);
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    pub fn move_obstacle_to(&mut self, index: usize, at_m: [f64; 2]) -> Result<(), SimError> {
        validate::point("at_m", at_m)?;
        let obstacle = self
            .spec
            .obstacles
            .get(index)
            .ok_or(SimError::NoSuchObject {
                kind: "obstacle",
                index,
                count: self.spec.obstacles.len(),
            })?
            .placed_at(at_m);
        self.set_obstacle(index, obstacle)
    }

    /// Moves a goal (goals are not in the acceleration structure, so this is cheap).
    ///
    /// # Errors
    ///
    /// [`SimError::NoSuchObject`] for a bad index, [`SimError::InvalidField`] for a
    /// non-finite position.
    pub fn move_goal_to(&mut self, index: usize, at_m: [f64; 2]) -> Result<(), SimError> {
        validate::point("at_m", at_m)?;
        let count = self.spec.goals.len();
        let goal = self
            .spec
            .goals
            .get_mut(index)
            .ok_or(SimError::NoSuchObject {
                kind: "goal",
                index,
                count,
            })?;
        goal.at_m = at_m;
        Ok(())
    }

    /// Adds an obstacle, rebuilds, and returns its index.
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] for a bad obstacle (the world is then unchanged).
    pub fn add_obstacle(&mut self, obstacle: Obstacle) -> Result<usize, SimError> {
        let index = self.spec.obstacles.len();
        validate_obstacle(&format!("obstacles[{index}]"), &obstacle)?;
        self.spec.obstacles.push(obstacle);
        if let Err(e) = self.rebuild() {
            self.spec.obstacles.pop();
            self.rebuild()?;
            return Err(e);
        }
        Ok(index)
    }

    /// Recompiles every shape and rebuilds the BVH from the current spec.
    fn rebuild(&mut self) -> Result<(), SimError> {
        let mut leaves = Vec::new();
        let mut points = Vec::new();
        for (i, wall) in self.spec.walls.iter().enumerate() {
            for (k, (a, b)) in wall.segments().enumerate() {
                leaves.push(Leaf {
                    primitive: Primitive::Segment(Segment::new(a, b)),
                    object: ObjectId::Wall {
                        index: i as u32,
                        segment: k as u32,
                    },
                });
            }
        }
        for (i, obstacle) in self.spec.obstacles.iter().enumerate() {
            let object = ObjectId::Obstacle { index: i as u32 };
            match obstacle {
                Obstacle::Point {
                    at_m,
                    collision_radius_m,
                } => {
                    leaves.push(Leaf {
                        primitive: Primitive::Ball {
                            center: v2(*at_m),
                            ball: Ball::new(*collision_radius_m),
                        },
                        object,
                    });
                    points.push(PointTarget {
                        center: v2(*at_m),
                        radius_m: *collision_radius_m,
                        object,
                    });
                }
                Obstacle::Circle { center_m, radius_m } => leaves.push(Leaf {
                    primitive: Primitive::Ball {
                        center: v2(*center_m),
                        ball: Ball::new(*radius_m),
                    },
                    object,
                }),
                Obstacle::Polygon { points_m } => {
                    let pieces = compile_polygon(points_m).ok_or_else(|| {
                        SimError::field(
                            format!("obstacles[{i}].points_m"),
                            "polygon could not be decomposed into convex parts",
                        )
                    })?;
                    leaves.extend(pieces.into_iter().map(|c| Leaf {
                        primitive: Primitive::Convex(c),
                        object,
                    }));
                }
            }
        }
        let aabbs: Vec<Aabb> = leaves.iter().map(|l| l.primitive.aabb()).collect();
        self.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        self.aabbs = aabbs;
        self.leaves = leaves;
        self.points = points;
        Ok(())
    }

    /// Number of parry shapes in the acceleration structure.
    pub fn shape_count(&self) -> usize {
        self.leaves.len()
    }

    /// The nearest hit of the ray `origin + s * dir`, `0 <= s <= max_range_m`.
    ///
    /// `dir` must be a unit vector (then `distance_m` is in metres). Solids
    /// (discs, polygons) are solid: a ray starting inside one hits at distance 0.
    /// Walls are hit from both sides. Allocation-free.
    ///
    /// ```
    /// use braitenberg_sim::world::World;
    /// use braitenberg_sim::geometry::Vec2;
    /// let world = World::rectangular_arena(4.0, 2.0, [0.0, 0.0])?;
    /// let hit = world.cast_ray(Vec2::new(1.0, 1.0), Vec2::X, 10.0).unwrap();
    /// assert_eq!(hit.distance_m, 3.0);
    /// assert_eq!(hit.normal, Vec2::new(-1.0, 0.0));
    /// assert!(world.cast_ray(Vec2::new(1.0, 1.0), Vec2::X, 2.5).is_none());
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    #[inline]
    pub fn cast_ray(&self, origin: Vec2, dir: Vec2, max_range_m: f64) -> Option<RayHit> {
        debug_assert!(
            (dir.length_squared() - 1.0).abs() < 1e-9,
            "cast_ray needs a unit direction"
        );
        let ray = Ray::new(origin, dir);
        // Slab test with the inverse direction computed once per ray: the same
        // answer as `BvhNode::cast_ray` (parry's generic `Aabb` ray cast, two
        // divisions and side bookkeeping per node) at a fraction of the cost.
        let inv_dir = Vec2::ONE / dir;
        let (leaf, hit) = self.bvh.find_best(
            max_range_m,
            |node, best| slab(node.mins(), node.maxs(), origin, inv_dir, best),
            |leaf, best| self.leaves[leaf as usize].primitive.cast(&ray, best),
        )?;
        Some(self.hit(leaf, &ray, &hit))
    }

    #[inline]
    fn hit(&self, leaf: u32, ray: &Ray, hit: &RayIntersection) -> RayHit {
        RayHit {
            distance_m: hit.time_of_impact,
            point: ray.point_at(hit.time_of_impact),
            normal: hit.normal,
            object: self.leaves[leaf as usize].object,
        }
    }

    /// The BVH leaves whose boxes overlap `aabb`, written to `out`; `None` if
    /// there are more than `out` holds. Allocation-free.
    #[inline]
    pub(crate) fn leaves_in(&self, aabb: &Aabb, out: &mut [u32; MAX_CANDIDATES]) -> Option<usize> {
        let mut n = 0;
        for leaf in self.bvh.intersect_aabb(aabb) {
            *out.get_mut(n)? = leaf;
            n += 1;
        }
        Some(n)
    }

    /// [`World::cast_ray`] restricted to `candidates` (from [`World::leaves_in`]
    /// with a box that contains the whole ray). Same answer, without the per-ray
    /// BVH descent: a sonar beam queries the BVH once for all its rays.
    #[inline]
    pub(crate) fn cast_ray_among(
        &self,
        candidates: &[u32],
        origin: Vec2,
        dir: Vec2,
        max_range_m: f64,
    ) -> Option<RayHit> {
        let ray = Ray::new(origin, dir);
        let inv_dir = Vec2::ONE / dir;
        let mut best = max_range_m;
        let mut found = None;
        for &leaf in candidates {
            let b = &self.aabbs[leaf as usize];
            if slab(b.mins, b.maxs, origin, inv_dir, best) > best {
                continue;
            }
            if let Some(hit) = self.leaves[leaf as usize].primitive.cast(&ray, best)
                && hit.time_of_impact < best
            {
                best = hit.time_of_impact;
                found = Some((leaf, hit));
            }
        }
        found.map(|(leaf, hit)| self.hit(leaf, &ray, &hit))
    }
}

/// Margin \[m\] the bounds of a [`Drawing`] keep around the robot at least (its footprint
/// radius when larger), so that a robot in an empty world still has room on the picture.
pub const DRAWING_ROBOT_MARGIN_M: f64 = 1.0;

/// A world in the plain form a viewer draws (see [`WorldSpec::drawing`]); serde gives the
/// dict of `braitenberg.sim.Scenario.world_geometry`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drawing<'a> {
    /// Every wall as its segments `[[x0, y0], [x1, y1]]` \[m\].
    pub walls: Vec<[[f64; 2]; 2]>,
    /// The obstacles, in world order.
    pub obstacles: Vec<DrawnObstacle>,
    /// The goals, in world order.
    pub goals: Vec<DrawnGoal>,
    /// The targets, in world order, each at the drawing's time.
    pub targets: Vec<DrawnTarget<'a>>,
    /// `[xmin, ymin, xmax, ymax]` \[m\] of everything above and the robot.
    pub bounds: [f64; 4],
}

/// An obstacle of a [`Drawing`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawnObstacle {
    /// Its serde kind: `"point"`, `"circle"` or `"polygon"`.
    pub kind: String,
    /// [`Obstacle::reference_point_m`] \[m\].
    pub center: [f64; 2],
    /// [`Obstacle::extent_radius_m`] \[m\].
    pub radius: f64,
    /// A polygon's vertices \[m\]; empty for the other kinds.
    pub points: Vec<[f64; 2]>,
}

/// A goal of a [`Drawing`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DrawnGoal {
    /// Position \[m\].
    pub at: [f64; 2],
    /// Reach radius \[m\].
    pub radius: f64,
}

/// A target of a [`Drawing`]: its description (serde fields flattened in) and position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawnTarget<'a> {
    /// The target.
    #[serde(flatten)]
    pub target: &'a Target,
    /// [`Target::position_at`] the drawing's time \[m\].
    pub position: [f64; 2],
}

/// Running `[xmin, ymin, xmax, ymax]` of discs.
struct Bounds([f64; 4]);

impl Bounds {
    fn add(&mut self, p: [f64; 2], r: f64) {
        let b = &mut self.0;
        b[0] = b[0].min(p[0] - r);
        b[1] = b[1].min(p[1] - r);
        b[2] = b[2].max(p[0] + r);
        b[3] = b[3].max(p[1] + r);
    }
}

impl WorldSpec {
    /// The world as a viewer draws it at time `t_s` \[s\] with the robot at `robot_m`
    /// (footprint radius `robot_radius_m`): walls as segments, obstacles as kind, centre,
    /// radius and vertices, goals, targets at `t_s`, and the bounds of all of it. The bounds
    /// hold every wall end, obstacle disc, goal disc and target position, and a disc around
    /// the robot of its radius or [`DRAWING_ROBOT_MARGIN_M`], whichever is larger.
    ///
    /// ```
    /// use braitenberg_sim::world::{Obstacle, WorldSpec};
    /// let spec = WorldSpec::rectangular_arena(10.0, 5.0, [0.0, 0.0])
    ///     .with_obstacle(Obstacle::Circle { center_m: [12.0, 2.0], radius_m: 0.5 });
    /// let d = spec.drawing(0.0, [1.0, 1.0], 0.3);
    /// assert_eq!(d.walls.len(), 4);
    /// assert_eq!(d.obstacles[0].kind, "circle");
    /// assert_eq!(d.bounds, [0.0, 0.0, 12.5, 5.0]);
    /// ```
    pub fn drawing(&self, t_s: f64, robot_m: [f64; 2], robot_radius_m: f64) -> Drawing<'_> {
        let mut bounds = Bounds([
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ]);
        let mut walls = Vec::new();
        for w in &self.walls {
            for (a, b) in w.segments() {
                let (a, b) = ([a.x, a.y], [b.x, b.y]);
                bounds.add(a, 0.0);
                bounds.add(b, 0.0);
                walls.push([a, b]);
            }
        }
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| {
                let center = o.reference_point_m();
                let radius = o.extent_radius_m();
                bounds.add(center, radius);
                DrawnObstacle {
                    kind: crate::names::name_of(o).unwrap_or_default(),
                    center,
                    radius,
                    points: match o {
                        Obstacle::Polygon { points_m } => points_m.clone(),
                        _ => Vec::new(),
                    },
                }
            })
            .collect();
        let goals = self
            .goals
            .iter()
            .map(|g| {
                bounds.add(g.at_m, g.reach_radius_m);
                DrawnGoal {
                    at: g.at_m,
                    radius: g.reach_radius_m,
                }
            })
            .collect();
        let targets = self
            .targets
            .iter()
            .map(|target| {
                let position = target.position_at(t_s);
                bounds.add(position, 0.0);
                DrawnTarget { target, position }
            })
            .collect();
        bounds.add(robot_m, robot_radius_m.max(DRAWING_ROBOT_MARGIN_M));
        Drawing {
            walls,
            obstacles,
            goals,
            targets,
            bounds: bounds.0,
        }
    }

    /// What the robot heads for at `t_s` \[s\]: with `track_target`, that target (its index
    /// and position at `t_s`), else goal `goal_index`; `None` when there is no such target or
    /// goal (all goals done, or none in the world). This is the simulator's choice of
    /// `Simulation::goal_index` and `SimConfig::track_target`, for displays.
    ///
    /// ```
    /// use braitenberg_sim::world::{Goal, WorldSpec};
    /// let spec = WorldSpec::default().with_goal(Goal { at_m: [3.0, 4.0], reach_radius_m: 0.5 });
    /// assert_eq!(spec.current_goal(None, 0, 0.0), Some((0, [3.0, 4.0])));
    /// assert_eq!(spec.current_goal(None, 1, 0.0), None);
    /// assert_eq!(spec.current_goal(Some(0), 0, 0.0), None); // no targets
    /// ```
    pub fn current_goal(
        &self,
        track_target: Option<usize>,
        goal_index: usize,
        t_s: f64,
    ) -> Option<(usize, [f64; 2])> {
        match track_target {
            Some(i) => self.targets.get(i).map(|t| (i, t.position_at(t_s))),
            None => self.goals.get(goal_index).map(|g| (goal_index, g.at_m)),
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn l_shaped_polygon_is_solid_everywhere() {
        let spec = WorldSpec::default().with_obstacle(Obstacle::Polygon {
            points_m: vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [1.0, 1.0],
                [1.0, 2.0],
                [0.0, 2.0],
            ],
        });
        let world = World::new(spec).unwrap();
        assert!(world.shape_count() >= 2);
        // From the notch, looking down: the top of the lower arm at y = 1.
        let hit = world
            .cast_ray(Vec2::new(1.5, 3.0), Vec2::new(0.0, -1.0), 10.0)
            .unwrap();
        assert!((hit.distance_m - 2.0).abs() < 1e-9, "{hit:?}");
        assert!((hit.normal - Vec2::Y).length() < 1e-9);
        // From the right, at y = 1.5: the inner vertical edge at x = 1.
        let hit = world
            .cast_ray(Vec2::new(5.0, 1.5), Vec2::new(-1.0, 0.0), 10.0)
            .unwrap();
        assert!((hit.distance_m - 4.0).abs() < 1e-9, "{hit:?}");
    }

    #[test]
    fn drawing_bounds_hold_every_object_and_the_robot() {
        let spec = WorldSpec::default()
            .with_obstacle(Obstacle::Circle {
                center_m: [5.0, 5.0],
                radius_m: 2.0,
            })
            .with_obstacle(Obstacle::Polygon {
                points_m: vec![[4.0, 4.0], [6.0, 4.0], [5.0, 5.0]],
            })
            .with_goal(Goal {
                at_m: [10.0, 0.0],
                reach_radius_m: 0.5,
            })
            .with_target(Target::Linear {
                start_m: [0.0, -3.0],
                velocity_mps: [1.0, 0.0],
            });
        let d = spec.drawing(2.0, [0.0, 0.0], 0.2);
        assert!(d.walls.is_empty());
        let kinds: Vec<&str> = d.obstacles.iter().map(|o| o.kind.as_str()).collect();
        assert_eq!(kinds, ["circle", "polygon"]);
        assert!(d.obstacles[0].points.is_empty());
        assert_eq!(d.obstacles[1].points.len(), 3);
        assert_eq!(d.targets[0].position, [2.0, -3.0]);
        // x: robot margin 1 on the left, goal disc on the right; y: target below, circle above
        assert_eq!(d.bounds, [-1.0, -3.0, 10.5, 7.0]);
        // a large footprint beats the margin
        assert_eq!(spec.drawing(2.0, [0.0, 0.0], 4.0).bounds[0], -4.0);
        let json = serde_json::to_value(&d).unwrap();
        assert_eq!(json["targets"][0]["kind"], "linear");
        assert_eq!(json["targets"][0]["position"][0], 2.0);
    }

    #[test]
    fn current_goal_follows_the_target_when_tracking() {
        let spec = WorldSpec::default()
            .with_goal(Goal {
                at_m: [1.0, 1.0],
                reach_radius_m: 0.5,
            })
            .with_target(Target::Linear {
                start_m: [0.0, 0.0],
                velocity_mps: [0.5, 0.0],
            });
        assert_eq!(spec.current_goal(None, 0, 4.0), Some((0, [1.0, 1.0])));
        assert_eq!(spec.current_goal(Some(0), 0, 4.0), Some((0, [2.0, 0.0])));
        assert_eq!(spec.current_goal(Some(1), 0, 4.0), None);
    }

    #[test]
    fn format_names_are_the_serde_names() {
        assert_eq!(
            crate::names::names_of::<TextFormat>(),
            ["toml", "json", "yaml", "yml"]
        );
        for (name, f) in [
            ("TOML", TextFormat::Toml),
            ("json", TextFormat::Json),
            ("Yml", TextFormat::Yaml),
        ] {
            assert_eq!(TextFormat::from_name(name), Some(f));
        }
        assert_eq!(TextFormat::from_path("a/b.YAML").unwrap(), TextFormat::Yaml);
        assert!(TextFormat::from_path("noext").is_err());
    }

    #[test]
    fn waypoint_loop_wraps() {
        let t = Target::WaypointLoop {
            points_m: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            speed_mps: 2.0,
        };
        assert_eq!(t.position_at(0.75), [1.0, 0.5]);
        assert_eq!(t.position_at(2.0 + 0.75), [1.0, 0.5]);
        assert_eq!(t.position_at(-0.25), [0.0, 0.5]);
    }
}
