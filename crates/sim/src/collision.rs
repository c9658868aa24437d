//! Collision and clearance of the robot's footprint against a [`World`].
//!
//! The footprint is a circle, an axis-aligned (in the body frame) rectangle or a
//! convex polygon. Queries go through the world's single BVH: only the shapes
//! whose boxes are near the footprint are tested with parry's narrow phase.
//!
//! ```
//! use braitenberg_robot::Posture;
//! use braitenberg_sim::collision::Footprint;
//! use braitenberg_sim::world::World;
//!
//! let world = World::rectangular_arena(20.0, 10.0, [0.0, 0.0])?;
//! let body = Footprint::circle(0.35)?;
//! // 1 m from the bottom wall: clearance is 1 - 0.35.
//! let c = world.clearance(&body, &Posture::new(10.0, 1.0, 0.0));
//! assert!((c - 0.65).abs() < 1e-12);
//! assert!(world.collides(&body, &Posture::new(10.0, 0.2, 0.0)).is_some());
//! # Ok::<(), braitenberg_sim::SimError>(())
//! ```

use braitenberg_control::validate;
use braitenberg_robot::Posture;
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape};
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::geometry::{self, Pose, Vec2, v2};
use crate::world::{ObjectId, World};

/// Footprint radius of the thesis robot: half-axle l = 0.21 m plus the wheel \[m\].
pub const THESIS_ROBOT_RADIUS_M: f64 = 0.35;

#[allow(clippy::trivially_copy_pass_by_ref)] // serde skip_serializing_if takes &T
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The plain description of a footprint, in the body frame (x forward, y left).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FootprintSpec {
    /// A disc centred on the body origin.
    Circle {
        /// Radius \[m\] (> 0).
        radius_m: f64,
    },
    /// A rectangle aligned with the body axes, centred `offset_x_m` ahead of the origin.
    Rectangle {
        /// Extent along body x \[m\] (> 0).
        length_m: f64,
        /// Extent along body y \[m\] (> 0).
        width_m: f64,
        /// Forward offset of the rectangle's centre \[m\].
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_x_m: f64,
    },
    /// A convex polygon in the body frame, vertices in either orientation.
    Polygon {
        /// The vertices \[m\] (at least 3, convex, non-zero area).
        points_m: Vec<[f64; 2]>,
    },
}

impl FootprintSpec {
    /// The radius \[m\] of the smallest disc around the body origin that holds the
    /// footprint: a circle's radius, a rectangle's farthest corner, a polygon's farthest
    /// vertex.
    ///
    /// ```
    /// use braitenberg_sim::collision::FootprintSpec;
    /// let r = FootprintSpec::Rectangle { length_m: 0.6, width_m: 0.8, offset_x_m: 0.1 };
    /// assert!((r.bounding_radius_m() - 0.5657).abs() < 1e-4); // corner (0.4, 0.4)
    /// assert_eq!(FootprintSpec::Circle { radius_m: 0.35 }.bounding_radius_m(), 0.35);
    /// ```
    pub fn bounding_radius_m(&self) -> f64 {
        match self {
            FootprintSpec::Circle { radius_m } => *radius_m,
            FootprintSpec::Rectangle {
                length_m,
                width_m,
                offset_x_m,
            } => (offset_x_m.abs() + length_m / 2.0).hypot(width_m / 2.0),
            FootprintSpec::Polygon { points_m } => points_m
                .iter()
                .map(|p| p[0].hypot(p[1]))
                .fold(0.0, f64::max),
        }
    }
}

#[derive(Debug, Clone)]
enum FootprintShape {
    Ball(Ball),
    Cuboid(Cuboid, Pose),
    Convex(ConvexPolygon),
}

/// A validated footprint, compiled to a parry shape once.
///
/// Serialises as its [`FootprintSpec`].
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "FootprintSpec", into = "FootprintSpec")]
pub struct Footprint {
    spec: FootprintSpec,
    shape: FootprintShape,
}

impl PartialEq for Footprint {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec
    }
}

impl From<Footprint> for FootprintSpec {
    fn from(f: Footprint) -> Self {
        f.spec
    }
}

impl TryFrom<FootprintSpec> for Footprint {
    type Error = SimError;
    fn try_from(spec: FootprintSpec) -> Result<Self, SimError> {
        Footprint::new(spec)
    }
}

impl Footprint {
    /// Validates and compiles a footprint.
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] (paths start with `footprint`) for a non-finite
    /// or non-positive size, or a polygon that is degenerate or not convex.
    ///
    /// ```
    /// use braitenberg_sim::collision::{Footprint, FootprintSpec};
    /// let err = Footprint::new(FootprintSpec::Circle { radius_m: -0.1 }).unwrap_err();
    /// assert_eq!(err.to_string(), "footprint.radius_m: must be finite and > 0 (got -0.1)");
    /// ```
    pub fn new(spec: FootprintSpec) -> Result<Self, SimError> {
        let shape = match &spec {
            FootprintSpec::Circle { radius_m } => {
                validate::positive("footprint.radius_m", *radius_m)?;
                FootprintShape::Ball(Ball::new(*radius_m))
            }
            FootprintSpec::Rectangle {
                length_m,
                width_m,
                offset_x_m,
            } => {
                validate::positive("footprint.length_m", *length_m)?;
                validate::positive("footprint.width_m", *width_m)?;
                validate::finite("footprint.offset_x_m", *offset_x_m)?;
                FootprintShape::Cuboid(
                    Cuboid::new(Vec2::new(0.5 * length_m, 0.5 * width_m)),
                    Pose::from_translation(Vec2::new(*offset_x_m, 0.0)),
                )
            }
            FootprintSpec::Polygon { points_m } => {
                validate::points("footprint.points_m", points_m, 3)?;
                let mut pts: Vec<Vec2> = points_m.iter().copied().map(v2).collect();
                let area2 = geometry::twice_signed_area(&pts);
                if area2.abs() <= 2e-12 {
                    return Err(SimError::field(
                        "footprint.points_m",
                        "degenerate polygon: zero area",
                    ));
                }
                if area2 < 0.0 {
                    pts.reverse();
                }
                if !geometry::is_convex_ccw(&pts)
                    || geometry::first_self_intersection(&pts).is_some()
                {
                    return Err(SimError::field(
                        "footprint.points_m",
                        "footprint polygon must be convex",
                    ));
                }
                let poly = ConvexPolygon::from_convex_polyline(pts)
                    .ok_or_else(|| SimError::field("footprint.points_m", "degenerate polygon"))?;
                FootprintShape::Convex(poly)
            }
        };
        Ok(Self { spec, shape })
    }

    /// A disc of radius `radius_m` \[m\].
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] unless `radius_m` is finite and > 0.
    pub fn circle(radius_m: f64) -> Result<Self, SimError> {
        Self::new(FootprintSpec::Circle { radius_m })
    }

    /// The thesis robot as a disc of [`THESIS_ROBOT_RADIUS_M`].
    ///
    /// # Panics
    ///
    /// Never: the radius is a positive constant.
    pub fn thesis_robot() -> Self {
        Self::circle(THESIS_ROBOT_RADIUS_M).expect("positive radius")
    }

    /// The description this footprint was built from.
    pub fn spec(&self) -> &FootprintSpec {
        &self.spec
    }

    /// The parry shape and its world pose for a posture.
    #[inline]
    fn placed(&self, posture: &Posture) -> (&dyn Shape, Pose) {
        let body = geometry::pose_of(posture);
        match &self.shape {
            FootprintShape::Ball(b) => (b, body),
            FootprintShape::Cuboid(c, offset) => (c, body * *offset),
            FootprintShape::Convex(p) => (p, body),
        }
    }
}

/// Where and with what the footprint touches the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The contact point on the world object's surface, world frame \[m\].
    pub point: Vec2,
    /// The object touched.
    pub object: ObjectId,
    /// Penetration depth \[m\] (>= 0).
    pub depth_m: f64,
    /// Unit normal pointing from the footprint towards the object, world frame.
    pub normal: Vec2,
}

impl World {
    /// The deepest contact of the footprint at `posture` with any world object,
    /// or `None` if it touches nothing.
    ///
    /// Only shapes whose bounding boxes overlap the footprint's are tested, so
    /// the usual no-contact case costs a BVH descent. Allocation-free when there
    /// is no contact; a polygon-polygon penetration (rare, it is a crash) may let
    /// parry's EPA allocate.
    ///
    /// ```
    /// use braitenberg_robot::Posture;
    /// use braitenberg_sim::collision::Footprint;
    /// use braitenberg_sim::world::{Obstacle, ObjectId, World, WorldSpec};
    /// let world = World::new(WorldSpec::default().with_obstacle(Obstacle::point([1.0, 0.0])))?;
    /// let c = world.collides(&Footprint::circle(0.5)?, &Posture::new(0.5, 0.0, 0.0)).unwrap();
    /// assert_eq!(c.object, ObjectId::Obstacle { index: 0 });
    /// assert!((c.depth_m - 0.05).abs() < 1e-12); // 0.5 + 0.05 - 0.5
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    pub fn collides(&self, footprint: &Footprint, posture: &Posture) -> Option<Contact> {
        let (shape, pose) = footprint.placed(posture);
        let aabb = shape.compute_aabb(&pose);
        let mut best: Option<Contact> = None;
        for leaf in self.bvh.intersect_aabb(&aabb) {
            let leaf = &self.leaves[leaf as usize];
            let (other, other_pose) = leaf.primitive.shape_and_pose();
            let Ok(Some(c)) = query::contact(&pose, shape, &other_pose, other, 0.0) else {
                continue;
            };
            if c.dist > 0.0 {
                continue;
            }
            let depth_m = -c.dist;
            if best.is_none_or(|b| depth_m > b.depth_m) {
                best = Some(Contact {
                    point: c.point2,
                    object: leaf.object,
                    depth_m,
                    normal: c.normal1,
                });
            }
        }
        best
    }

    /// The nearest object to the footprint at `posture` and its distance \[m\]
    /// (0 when touching or overlapping), or `None` for an empty world.
    ///
    /// Best-first search of the BVH: boxes farther than the best distance so
    /// far are never opened. Allocation-free.
    pub fn nearest_object(
        &self,
        footprint: &Footprint,
        posture: &Posture,
    ) -> Option<(f64, ObjectId)> {
        let (shape, pose) = footprint.placed(posture);
        let aabb = shape.compute_aabb(&pose);
        let (leaf, d) = self.bvh.find_best(
            f64::INFINITY,
            |node, _| geometry::aabb_distance(&node.aabb(), &aabb),
            |leaf, _| {
                let (other, other_pose) = self.leaves[leaf as usize].primitive.shape_and_pose();
                query::distance(&pose, shape, &other_pose, other)
                    .ok()
                    .map(|d| d.distance.max(0.0))
            },
        )?;
        Some((d, self.leaves[leaf as usize].object))
    }

    /// Distance from the footprint at `posture` to the nearest world object \[m\]:
    /// 0 when touching or overlapping, infinity for an empty world.
    pub fn clearance(&self, footprint: &Footprint, posture: &Posture) -> f64 {
        self.nearest_object(footprint, posture)
            .map_or(f64::INFINITY, |(d, _)| d)
    }

    /// Checks that a start posture is finite and its footprint overlaps nothing
    /// (scenario validation).
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] for a non-finite posture (`start.x_m`, ...),
    /// [`SimError::StartInCollision`] naming the object overlapped.
    pub fn check_start(&self, footprint: &Footprint, posture: &Posture) -> Result<(), SimError> {
        for (field, x) in [
            ("start.x_m", posture.x_m),
            ("start.y_m", posture.y_m),
            ("start.heading_rad", posture.heading_rad),
        ] {
            validate::finite(field, x)?;
        }
        match self.collides(footprint, posture) {
            None => Ok(()),
            Some(c) => Err(SimError::StartInCollision {
                x_m: posture.x_m,
                y_m: posture.y_m,
                object: c.object,
                contact_x_m: c.point.x,
                contact_y_m: c.point.y,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::float_cmp)]
    fn bounding_radius_holds_every_point_of_the_footprint() {
        let rect = FootprintSpec::Rectangle {
            length_m: 1.0,
            width_m: 0.5,
            offset_x_m: -0.25,
        };
        // the far corners are 0.75 behind and 0.25 to the side
        assert_eq!(rect.bounding_radius_m(), 0.75f64.hypot(0.25));
        let poly = FootprintSpec::Polygon {
            points_m: vec![[0.3, 0.0], [-0.1, 0.4], [-0.1, -0.2]],
        };
        assert_eq!(poly.bounding_radius_m(), 0.1f64.hypot(0.4));
        let c = FootprintSpec::Circle { radius_m: 0.2 };
        assert_eq!(c.bounding_radius_m(), 0.2);
    }
}
