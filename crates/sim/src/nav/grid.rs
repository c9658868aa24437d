//! A clearance grid over a world: the distance from each cell centre to the nearest object,
//! the shortest collision-free path for a disc (A* on the grid, then shortened by line of
//! sight), and ray marching for the difficulty metrics.
//!
//! Distances are exact to the shapes (not to a rasterised copy of them) at each cell centre,
//! capped at `cap_m`: a cell farther than that from everything reads `cap_m`.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use braitenberg_control::validate;

use crate::error::SimError;
use crate::world::{Obstacle, WorldSpec};

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    libm::hypot(ap[0] - t * ab[0], ap[1] - t * ab[1])
}

/// Whether `p` is inside the polygon (even-odd rule).
fn inside_polygon(p: [f64; 2], pts: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = pts.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (pts[i], pts[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// One shape's distance function and bounding box.
enum Shape<'a> {
    Disc([f64; 2], f64),
    Polygon(&'a [[f64; 2]]),
    Segment([f64; 2], [f64; 2]),
}

impl Shape<'_> {
    fn distance(&self, p: [f64; 2]) -> f64 {
        match self {
            Shape::Disc(c, r) => (libm::hypot(p[0] - c[0], p[1] - c[1]) - r).max(0.0),
            Shape::Segment(a, b) => segment_distance(p, *a, *b),
            Shape::Polygon(pts) => {
                if inside_polygon(p, pts) {
                    return 0.0;
                }
                let n = pts.len();
                (0..n)
                    .map(|i| segment_distance(p, pts[i], pts[(i + 1) % n]))
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }

    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Shape::Disc(c, r) => ([c[0] - r, c[1] - r], [c[0] + r, c[1] + r]),
            Shape::Segment(a, b) => (
                [a[0].min(b[0]), a[1].min(b[1])],
                [a[0].max(b[0]), a[1].max(b[1])],
            ),
            Shape::Polygon(pts) => pts.iter().fold(
                ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
                |(lo, hi), p| {
                    (
                        [lo[0].min(p[0]), lo[1].min(p[1])],
                        [hi[0].max(p[0]), hi[1].max(p[1])],
                    )
                },
            ),
        }
    }
}

fn shapes(spec: &WorldSpec) -> Vec<Shape<'_>> {
    let mut out = Vec::new();
    for w in &spec.walls {
        for (a, b) in w.segments() {
            out.push(Shape::Segment([a.x, a.y], [b.x, b.y]));
        }
    }
    for o in &spec.obstacles {
        out.push(match o {
            Obstacle::Point {
                at_m,
                collision_radius_m,
            } => Shape::Disc(*at_m, *collision_radius_m),
            Obstacle::Circle { center_m, radius_m } => Shape::Disc(*center_m, *radius_m),
            Obstacle::Polygon { points_m } => Shape::Polygon(points_m),
        });
    }
    out
}

/// The clearance grid of a world (see the module docs).
#[derive(Debug, Clone)]
pub struct ClearanceGrid {
    origin_m: [f64; 2],
    cell_m: f64,
    nx: usize,
    ny: usize,
    cap_m: f64,
    dist: Vec<f32>,
}

/// The most cells a grid may have (a 40 m x 40 m world at 2 cm).
pub const MAX_GRID_CELLS: usize = 4_000_000;

/// A path and its length.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPath {
    /// Length of the shortened path \[m\].
    pub length_m: f64,
    /// Its corners, start first, goal last \[m\].
    pub points_m: Vec<[f64; 2]>,
    /// Centres of the grid cells the A* path visits, in order \[m\].
    pub cells_m: Vec<[f64; 2]>,
}

#[derive(PartialEq)]
struct Open(f64, usize);
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Smallest f first; ties broken by index for determinism.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl ClearanceGrid {
    /// The grid over the rectangle `lo`..`hi` with cells of `cell_m`, distances capped at
    /// `cap_m`.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`cell_m`, `bounds`) for a non-positive cell, an empty
    /// rectangle or more than [`MAX_GRID_CELLS`] cells.
    pub fn new(
        spec: &WorldSpec,
        lo: [f64; 2],
        hi: [f64; 2],
        cell_m: f64,
        cap_m: f64,
    ) -> Result<Self, SimError> {
        validate::positive("cell_m", cell_m)?;
        let w = hi[0] - lo[0];
        let h = hi[1] - lo[1];
        if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
            return Err(SimError::field(
                "bounds",
                format!("must be a non-empty rectangle (got {lo:?}..{hi:?})"),
            ));
        }
        let nx = (w / cell_m).ceil() as usize;
        let ny = (h / cell_m).ceil() as usize;
        if nx.saturating_mul(ny) > MAX_GRID_CELLS {
            return Err(SimError::field(
                "bounds",
                format!(
                    "{nx} x {ny} cells of {cell_m} m is more than {MAX_GRID_CELLS}: use larger \
                     cells or a smaller world"
                ),
            ));
        }
        let mut g = Self {
            origin_m: lo,
            cell_m,
            nx,
            ny,
            cap_m,
            dist: vec![cap_m as f32; nx * ny],
        };
        for s in shapes(spec) {
            let (a, b) = s.bounds();
            let (i0, j0) = g.cell_clamped([a[0] - cap_m, a[1] - cap_m]);
            let (i1, j1) = g.cell_clamped([b[0] + cap_m, b[1] + cap_m]);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let d = s.distance(g.centre(i, j)).min(cap_m) as f32;
                    let slot = &mut g.dist[j * nx + i];
                    if d < *slot {
                        *slot = d;
                    }
                }
            }
        }
        Ok(g)
    }

    /// The cell size \[m\].
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// The distance cap \[m\].
    pub fn cap_m(&self) -> f64 {
        self.cap_m
    }

    /// The centre of cell `(i, j)` \[m\].
    pub fn centre(&self, i: usize, j: usize) -> [f64; 2] {
        [
            self.origin_m[0] + (i as f64 + 0.5) * self.cell_m,
            self.origin_m[1] + (j as f64 + 0.5) * self.cell_m,
        ]
    }

    fn cell_clamped(&self, p: [f64; 2]) -> (usize, usize) {
        let f = |v: f64, o: f64, n: usize| {
            (((v - o) / self.cell_m).floor().max(0.0) as usize).min(n - 1)
        };
        (
            f(p[0], self.origin_m[0], self.nx),
            f(p[1], self.origin_m[1], self.ny),
        )
    }

    fn cell_of(&self, p: [f64; 2]) -> Option<(usize, usize)> {
        let fx = (p[0] - self.origin_m[0]) / self.cell_m;
        let fy = (p[1] - self.origin_m[1]) / self.cell_m;
        (fx >= 0.0 && fy >= 0.0 && fx < self.nx as f64 && fy < self.ny as f64)
            .then_some((fx as usize, fy as usize))
    }

    /// Clearance at the cell containing `p` \[m\] (0 outside the grid).
    pub fn clearance(&self, p: [f64; 2]) -> f64 {
        self.cell_of(p)
            .map_or(0.0, |(i, j)| f64::from(self.dist[j * self.nx + i]))
    }

    /// Whether a disc of `radius_m` fits on the whole segment `a`-`b` (sampled every quarter
    /// cell).
    fn segment_free(&self, a: [f64; 2], b: [f64; 2], radius_m: f64) -> bool {
        let len = libm::hypot(b[0] - a[0], b[1] - a[1]);
        let n = (len / (self.cell_m * 0.25)).ceil().max(1.0) as usize;
        (0..=n).all(|k| {
            let t = k as f64 / n as f64;
            self.clearance([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]) > radius_m
        })
    }

    /// The shortest path for a disc of `radius_m` from `start` to `goal` (both must lie in
    /// cells with more clearance than the radius), or `None` when there is none.
    ///
    /// # Panics
    /// Never: the path holds at least the start.
    pub fn shortest_path(
        &self,
        start: [f64; 2],
        goal: [f64; 2],
        radius_m: f64,
    ) -> Option<GridPath> {
        let (si, sj) = self.cell_of(start)?;
        let (gi, gj) = self.cell_of(goal)?;
        let nx = self.nx;
        let free = |k: usize| f64::from(self.dist[k]) > radius_m;
        let s = sj * nx + si;
        let gk = gj * nx + gi;
        if !free(s) || !free(gk) {
            return None;
        }
        let h = |k: usize| {
            let dx = (k % nx).abs_diff(gi) as f64;
            let dy = (k / nx).abs_diff(gj) as f64;
            let (a, b) = if dx > dy { (dx, dy) } else { (dy, dx) };
            (a - b + b * core::f64::consts::SQRT_2) * self.cell_m
        };
        let mut g = vec![f64::INFINITY; nx * self.ny];
        let mut parent = vec![usize::MAX; nx * self.ny];
        let mut open = BinaryHeap::new();
        g[s] = 0.0;
        open.push(Open(h(s), s));
        while let Some(Open(_, k)) = open.pop() {
            if k == gk {
                break;
            }
            let (i, j) = (k % nx, k / nx);
            for (di, dj) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (Some(ni), Some(nj)) = (i.checked_add_signed(di), j.checked_add_signed(dj))
                else {
                    continue;
                };
                if ni >= nx || nj >= self.ny {
                    continue;
                }
                let n = nj * nx + ni;
                if !free(n) {
                    continue;
                }
                let diagonal = di != 0 && dj != 0;
                if diagonal && !(free(j * nx + ni) && free(nj * nx + i)) {
                    continue; // no corner cutting
                }
                let step = if diagonal {
                    core::f64::consts::SQRT_2
                } else {
                    1.0
                } * self.cell_m;
                let cand = g[k] + step;
                if cand < g[n] {
                    g[n] = cand;
                    parent[n] = k;
                    open.push(Open(cand + h(n), n));
                }
            }
        }
        if !g[gk].is_finite() {
            return None;
        }
        let mut cells = vec![gk];
        while let Some(&k) = cells.last() {
            if k == s {
                break;
            }
            cells.push(parent[k]);
        }
        cells.reverse();
        let cells_m: Vec<[f64; 2]> = cells.iter().map(|&k| self.centre(k % nx, k / nx)).collect();
        // Line-of-sight shortening: from each corner, the farthest path point in sight.
        let mut pts = vec![start];
        let mut route: Vec<[f64; 2]> = cells_m.clone();
        route[0] = start;
        *route.last_mut().expect("at least the start") = goal;
        let mut anchor = 0;
        while anchor + 1 < route.len() {
            let mut next = anchor + 1;
            let mut k = route.len() - 1;
            while k > anchor + 1 {
                if self.segment_free(route[anchor], route[k], radius_m) {
                    next = k;
                    break;
                }
                k -= 1;
            }
            pts.push(route[next]);
            anchor = next;
        }
        let length_m = pts
            .windows(2)
            .map(|w| libm::hypot(w[1][0] - w[0][0], w[1][1] - w[0][1]))
            .sum();
        Some(GridPath {
            length_m,
            points_m: pts,
            cells_m,
        })
    }

    /// How far a ray from `p` in direction `angle_rad` runs before it comes within `hit_m`
    /// of an object, up to `max_m` (sphere tracing on the distance field).
    pub fn ray_length(&self, p: [f64; 2], angle_rad: f64, hit_m: f64, max_m: f64) -> f64 {
        let (s, c) = libm::sincos(angle_rad);
        let mut t = 0.0;
        while t < max_m {
            let q = [p[0] + c * t, p[1] + s * t];
            let d = self.clearance(q);
            if d <= hit_m {
                return t;
            }
            t += (d - hit_m).max(self.cell_m * 0.5);
        }
        max_m
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::world::Wall;

    #[test]
    fn distances_are_exact_at_cell_centres() {
        let spec = WorldSpec::default().with_obstacle(Obstacle::Circle {
            center_m: [1.0, 1.0],
            radius_m: 0.25,
        });
        let g = ClearanceGrid::new(&spec, [0.0, 0.0], [2.0, 2.0], 0.1, 1.0).unwrap();
        // Cell (2, 9): centre (0.25, 0.95), 0.7517 from the centre.
        let want = libm::hypot(0.75, 0.05) - 0.25;
        assert!((g.clearance([0.26, 0.96]) - want).abs() < 1e-6);
        assert_eq!(g.clearance([1.0, 1.0]), 0.0);
        assert_eq!(g.clearance([0.01, 0.01]), 1.0); // capped
        assert_eq!(g.clearance([-1.0, 0.5]), 0.0); // outside
    }

    #[test]
    fn shortest_path_goes_around_a_wall_and_is_near_the_true_length() {
        // A wall from (2, 0) to (2, 3) in a 4 x 4 box; a disc of 0.2 from (1, 1) to (3, 1)
        // goes over the wall's end: two tangents to the 0.2 m circle around (2, 3) and the
        // arc between them, 4.9329 m.
        let spec = WorldSpec::rectangular_arena(4.0, 4.0, [0.0, 0.0]).with_wall(Wall::Segment {
            a_m: [2.0, 0.0],
            b_m: [2.0, 3.0],
        });
        let g = ClearanceGrid::new(&spec, [0.0, 0.0], [4.0, 4.0], 0.02, 1.0).unwrap();
        let p = g.shortest_path([1.0, 1.0], [3.0, 1.0], 0.2).unwrap();
        let exact = 4.932_896;
        assert!(
            p.length_m > exact - 0.01 && p.length_m < exact * 1.02,
            "{}",
            p.length_m
        );
        assert!(p.points_m.iter().all(|q| q[1] < 3.3));
        // A disc too wide for the gap above the wall (1 m) has no path.
        assert!(g.shortest_path([1.0, 1.0], [3.0, 1.0], 0.55).is_none());
        // A straight line when nothing is in the way.
        let p = g.shortest_path([0.5, 3.5], [3.5, 3.5], 0.2).unwrap();
        assert!((p.length_m - 3.0).abs() < 1e-9, "{}", p.length_m);
    }

    #[test]
    fn rays_stop_at_objects() {
        let spec = WorldSpec::rectangular_arena(4.0, 2.0, [0.0, 0.0]);
        let g = ClearanceGrid::new(&spec, [0.0, 0.0], [4.0, 2.0], 0.01, 2.0).unwrap();
        let l = g.ray_length([1.0, 1.0], 0.0, 0.0, 10.0);
        assert!((l - 3.0).abs() < 0.02, "{l}");
        assert_eq!(g.ray_length([1.0, 1.0], 0.0, 0.0, 1.0), 1.0);
    }
}
