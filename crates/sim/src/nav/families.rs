//! The world families of the navigation benchmark: `barn`, `clutter` and `traps`.
//!
//! Every world is a pure function of its family, its seed and the [`NavParams`]; a world is
//! kept only when the footprint (plus a margin) has a collision-free path from the start to
//! the goal, and its shortest path and difficulty metrics come with it.

use serde::{Deserialize, Serialize};

use super::grid::{ClearanceGrid, GridPath};
use braitenberg_control::validate;

use crate::error::SimError;
use crate::rng::SimRng;
use crate::scenario::{StartPosture, WorldSection};
use crate::world::{Goal, Obstacle, Wall, WorldSpec};

/// A family of worlds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// BARN's generator (Perille et al. 2020): a cellular automaton on a 30 x 30 grid of
    /// 0.15 m cells, one 0.075 m cylinder per occupied cell.
    Barn,
    /// Walled arenas with 5-40 random discs and polygons, random start and goal.
    Clutter,
    /// U-shaped and box canyons, walls with a doorway, bent corridors: the local minima of a
    /// purely reactive robot.
    Traps,
}

impl Family {
    /// Every family, in table order.
    pub const ALL: [Family; 3] = [Family::Barn, Family::Clutter, Family::Traps];

    /// The family's name (`"barn"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Family::Barn => "barn",
            Family::Clutter => "clutter",
            Family::Traps => "traps",
        }
    }

    /// The family of a name.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] (`family`) naming the families.
    pub fn from_name(name: &str) -> Result<Self, SimError> {
        Self::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| {
                SimError::field(
                    "family",
                    format!("unknown family {name:?}: use \"barn\", \"clutter\" or \"traps\""),
                )
            })
    }
}

/// Settings shared by every family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavParams {
    /// Radius of the robot's footprint disc \[m\] (default 0.3).
    pub footprint_radius_m: f64,
    /// A world is kept only if a disc this much wider than the footprint has a path \[m\]
    /// (default 0.05: worlds whose only way through is a gap the footprint fits to the
    /// millimetre are not kept).
    pub path_margin_m: f64,
    /// Cell of the clearance grid for the shortest path and the metrics \[m\] (default 0.025).
    pub grid_cell_m: f64,
    /// The goal counts as reached within this distance \[m\] (BARN: 1).
    pub goal_radius_m: f64,
}

impl Default for NavParams {
    fn default() -> Self {
        Self {
            footprint_radius_m: 0.3,
            path_margin_m: 0.05,
            grid_cell_m: 0.025,
            goal_radius_m: 1.0,
        }
    }
}

impl NavParams {
    /// Checks every value.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] naming the field.
    pub fn validate(&self) -> Result<(), SimError> {
        for (f, v, lo, hi) in [
            ("footprint_radius_m", self.footprint_radius_m, 0.01, 2.0),
            ("path_margin_m", self.path_margin_m, 0.0, 1.0),
            ("grid_cell_m", self.grid_cell_m, 0.005, 0.2),
            ("goal_radius_m", self.goal_radius_m, 0.05, 5.0),
        ] {
            validate::in_range(f, v, lo, hi)?;
        }
        Ok(())
    }
}

/// BARN's difficulty metrics, averaged over the cells of the shortest path (Perille et al.
/// 2020, section IV; our reading of their definitions is in `ARCHITECTURE.md`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Difficulty {
    /// Distance from the path to the nearest object \[m\] (smaller is harder).
    pub closest_obstacle_m: f64,
    /// Mean free ray length over 32 directions, capped at 5 m \[m\] (smaller is harder).
    pub visibility_m: f64,
    /// Switches between blocked and open around 32 rays of 2 m (larger is harder).
    pub dispersion: f64,
    /// The narrowest width through the path's cells, over 16 axes \[m\] (smaller is harder).
    pub characteristic_dimension_m: f64,
    /// Shortest path length over the straight start-goal distance (larger is harder).
    pub tortuosity: f64,
}

/// One generated world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavWorld {
    /// The family.
    pub family: Family,
    /// The world's seed.
    pub seed: u64,
    /// What the generator drew (`"fill 0.25, smoothing 2"`, `"u_trap 2.1 x 1.6 m"`).
    pub layout: String,
    /// Walls, obstacles and the goal (a scenario's `world`).
    pub world: WorldSection,
    /// The start posture.
    pub start: StartPosture,
    /// The goal \[m\].
    pub goal_m: [f64; 2],
    /// The shortest collision-free path for the footprint \[m\] (BARN's `L`).
    pub path_length_m: f64,
    /// The path's corners \[m\].
    pub path_m: Vec<[f64; 2]>,
    /// Difficulty metrics.
    pub difficulty: Difficulty,
}

/// Attempts per world before the generator gives up.
const MAX_ATTEMPTS: usize = 500;

struct Draft {
    layout: String,
    walls: Vec<Wall>,
    obstacles: Vec<Obstacle>,
    start: [f64; 2],
    heading_rad: f64,
    goal: [f64; 2],
    lo: [f64; 2],
    hi: [f64; 2],
    /// Where the difficulty metrics are taken (BARN: the obstacle grid, not the open lane
    /// beyond it).
    metric_lo: [f64; 2],
    metric_hi: [f64; 2],
}

fn uniform(rng: &mut SimRng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.next_f64()
}

fn below(rng: &mut SimRng, n: u64) -> u64 {
    rng.next_u64() % n
}

/// Generates world `seed` of `family`.
///
/// # Errors
/// [`SimError::InvalidField`] for bad parameters, or when no passable world was drawn in
/// 500 attempts (a footprint too wide for the family).
pub fn generate(family: Family, seed: u64, params: &NavParams) -> Result<NavWorld, SimError> {
    params.validate()?;
    let mut rng = SimRng::seed_from_u64(seed ^ (family as u64).wrapping_mul(0xA076_1D64_78BD_642F));
    for _ in 0..MAX_ATTEMPTS {
        let d = match family {
            Family::Barn => barn(&mut rng),
            Family::Clutter => clutter(&mut rng, params),
            Family::Traps => traps(&mut rng),
        };
        if let Some(w) = finish(family, seed, d, params)? {
            return Ok(w);
        }
    }
    Err(SimError::field(
        "footprint_radius_m",
        format!(
            "no passable {} world in {MAX_ATTEMPTS} attempts for a footprint of {} m: use a \
             smaller footprint",
            family.name(),
            params.footprint_radius_m
        ),
    ))
}

fn finish(
    family: Family,
    seed: u64,
    d: Draft,
    params: &NavParams,
) -> Result<Option<NavWorld>, SimError> {
    let spec = WorldSpec {
        walls: d.walls.clone(),
        obstacles: d.obstacles.clone(),
        ..WorldSpec::default()
    };
    let grid = ClearanceGrid::new(&spec, d.lo, d.hi, params.grid_cell_m, 1.0)?;
    let needed = params.footprint_radius_m + params.path_margin_m;
    let Some(path) = grid.shortest_path(d.start, d.goal, needed) else {
        return Ok(None);
    };
    // The length a robot of the footprint itself needs (BARN's L), on the same grid.
    let l = grid
        .shortest_path(d.start, d.goal, params.footprint_radius_m)
        .map_or(path.length_m, |p| p.length_m);
    let difficulty = metrics(&grid, &path, d.start, d.goal, d.metric_lo, d.metric_hi);
    Ok(Some(NavWorld {
        family,
        seed,
        layout: d.layout,
        world: WorldSection {
            arena: None,
            walls: d.walls,
            obstacles: d.obstacles,
            goals: vec![Goal {
                at_m: d.goal,
                reach_radius_m: params.goal_radius_m,
            }],
            targets: Vec::new(),
        },
        start: StartPosture {
            x_m: d.start[0],
            y_m: d.start[1],
            heading_rad: Some(d.heading_rad),
            heading_deg: None,
        },
        goal_m: d.goal,
        path_length_m: l,
        path_m: path.points_m,
        difficulty,
    }))
}

fn metrics(
    grid: &ClearanceGrid,
    path: &GridPath,
    start: [f64; 2],
    goal: [f64; 2],
    lo: [f64; 2],
    hi: [f64; 2],
) -> Difficulty {
    use core::f64::consts::{PI, TAU};
    let stride = ((0.15 / grid.cell_m()).round() as usize).max(1);
    let samples: Vec<[f64; 2]> = path
        .cells_m
        .iter()
        .step_by(stride)
        .filter(|p| p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1])
        .copied()
        .collect();
    let n = samples.len().max(1) as f64;
    let mut m = Difficulty::default();
    for &p in &samples {
        m.closest_obstacle_m += grid.clearance(p);
        let rays: Vec<f64> = (0..32)
            .map(|k| grid.ray_length(p, TAU * f64::from(k) / 32.0, 0.0, 5.0))
            .collect();
        m.visibility_m += rays.iter().sum::<f64>() / 32.0;
        let blocked: Vec<bool> = rays.iter().map(|&r| r < 2.0).collect();
        m.dispersion += (0..32)
            .filter(|&k| blocked[k] != blocked[(k + 1) % 32])
            .count() as f64;
        m.characteristic_dimension_m += (0..16)
            .map(|k| {
                let a = PI * f64::from(k) / 16.0;
                grid.ray_length(p, a, 0.0, 5.0) + grid.ray_length(p, a + PI, 0.0, 5.0)
            })
            .fold(f64::INFINITY, f64::min);
    }
    m.closest_obstacle_m /= n;
    m.visibility_m /= n;
    m.dispersion /= n;
    m.characteristic_dimension_m /= n;
    let straight = libm::hypot(goal[0] - start[0], goal[1] - start[1]);
    m.tortuosity = if straight > 0.0 {
        path.length_m / straight
    } else {
        1.0
    };
    m
}

// --- barn -------------------------------------------------------------------------------

/// BARN's grid: 30 x 30 cells of 0.15 m.
pub const BARN_CELLS: usize = 30;
/// BARN's cell \[m\].
pub const BARN_CELL_M: f64 = 0.15;
/// BARN's cylinder radius \[m\].
pub const BARN_CYLINDER_RADIUS_M: f64 = 0.075;
/// BARN's start.
pub const BARN_START_M: [f64; 2] = [-2.25, 3.0];

/// The lower-left corner of our BARN grid: x in [-4.5, 0], y in [2.25, 6.75]; the start
/// 0.75 m above its lower edge, the goal 10 m ahead of the start (6.25 m past the grid), in
/// a walled lane of the grid's width (see `ARCHITECTURE.md`).
const BARN_ORIGIN_M: [f64; 2] = [-4.5, 2.25];

fn barn(rng: &mut SimRng) -> Draft {
    let n = BARN_CELLS;
    let fill = uniform(rng, 0.15, 0.50);
    let smoothing = below(rng, 5) as usize;
    let mut occ: Vec<bool> = (0..n * n).map(|_| rng.next_f64() < fill).collect();
    // The 4-5 rule: a cell is occupied next if 5 or more of its 8 neighbours are, or if it
    // is occupied and 4 or more are (cells outside the grid count as free).
    for _ in 0..smoothing {
        let prev = occ.clone();
        for j in 0..n {
            for i in 0..n {
                let mut c = 0;
                for dj in -1isize..=1 {
                    for di in -1isize..=1 {
                        if di == 0 && dj == 0 {
                            continue;
                        }
                        if let (Some(a), Some(b)) =
                            (i.checked_add_signed(di), j.checked_add_signed(dj))
                            && a < n
                            && b < n
                        {
                            c += usize::from(prev[b * n + a]);
                        }
                    }
                }
                occ[j * n + i] = c >= 5 || (prev[j * n + i] && c >= 4);
            }
        }
    }
    let centre = |i: usize, j: usize| {
        [
            BARN_ORIGIN_M[0] + (i as f64 + 0.5) * BARN_CELL_M,
            BARN_ORIGIN_M[1] + (j as f64 + 0.5) * BARN_CELL_M,
        ]
    };
    // The start area is kept free: cells within 1 m of the start.
    let mut obstacles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let c = centre(i, j);
            let near_start = libm::hypot(c[0] - BARN_START_M[0], c[1] - BARN_START_M[1]) < 1.0;
            if occ[j * n + i] && !near_start {
                obstacles.push(Obstacle::Circle {
                    center_m: c,
                    radius_m: BARN_CYLINDER_RADIUS_M,
                });
            }
        }
    }
    let width = n as f64 * BARN_CELL_M;
    let goal = [BARN_START_M[0], BARN_START_M[1] + 10.0];
    let top = goal[1] + 1.5;
    Draft {
        layout: format!("fill {fill:.3}, smoothing {smoothing}"),
        walls: vec![Wall::Rectangle {
            origin_m: BARN_ORIGIN_M,
            width_m: width,
            height_m: top - BARN_ORIGIN_M[1],
        }],
        obstacles,
        start: BARN_START_M,
        heading_rad: core::f64::consts::FRAC_PI_2,
        goal,
        lo: BARN_ORIGIN_M,
        hi: [BARN_ORIGIN_M[0] + width, top],
        metric_lo: BARN_ORIGIN_M,
        metric_hi: [BARN_ORIGIN_M[0] + width, BARN_ORIGIN_M[1] + width],
    }
}

// --- clutter ----------------------------------------------------------------------------

fn clutter(rng: &mut SimRng, params: &NavParams) -> Draft {
    let w = uniform(rng, 8.0, 12.0);
    let h = uniform(rng, 8.0, 12.0);
    let r = params.footprint_radius_m;
    let margin = r + 0.3;
    let pick = |rng: &mut SimRng| {
        [
            uniform(rng, margin, w - margin),
            uniform(rng, margin, h - margin),
        ]
    };
    let start = pick(rng);
    let mut goal = pick(rng);
    for _ in 0..100 {
        if libm::hypot(goal[0] - start[0], goal[1] - start[1]) >= 0.5 * libm::hypot(w, h) {
            break;
        }
        goal = pick(rng);
    }
    let count = 5 + below(rng, 36) as usize;
    let mut obstacles = Vec::with_capacity(count);
    while obstacles.len() < count {
        let c = [uniform(rng, 0.0, w), uniform(rng, 0.0, h)];
        let size = uniform(rng, 0.1, 0.6);
        let keep_out = size + r + 0.2;
        if libm::hypot(c[0] - start[0], c[1] - start[1]) < keep_out
            || libm::hypot(c[0] - goal[0], c[1] - goal[1]) < keep_out
        {
            continue;
        }
        if rng.next_f64() < 0.5 {
            obstacles.push(Obstacle::Circle {
                center_m: c,
                radius_m: size,
            });
        } else {
            // A convex polygon: 3-6 vertices at sorted random angles around the centre.
            let k = 3 + below(rng, 4) as usize;
            let mut angles: Vec<f64> = (0..k)
                .map(|_| uniform(rng, 0.0, core::f64::consts::TAU))
                .collect();
            angles.sort_by(f64::total_cmp);
            let spread_ok = angles.windows(2).all(|a| a[1] - a[0] > 0.3)
                && core::f64::consts::TAU - (angles[k - 1] - angles[0]) > 0.3;
            if !spread_ok {
                continue;
            }
            let points_m = angles
                .iter()
                .map(|a| {
                    let (s, co) = libm::sincos(*a);
                    [c[0] + size * co, c[1] + size * s]
                })
                .collect();
            obstacles.push(Obstacle::Polygon { points_m });
        }
    }
    let heading_rad = uniform(rng, -core::f64::consts::PI, core::f64::consts::PI);
    Draft {
        layout: format!("{w:.1} x {h:.1} m, {count} obstacles"),
        walls: vec![Wall::Rectangle {
            origin_m: [0.0, 0.0],
            width_m: w,
            height_m: h,
        }],
        obstacles,
        start,
        heading_rad,
        goal,
        lo: [0.0, 0.0],
        hi: [w, h],
        metric_lo: [0.0, 0.0],
        metric_hi: [w, h],
    }
}

// --- traps ------------------------------------------------------------------------------

fn polyline(points_m: Vec<[f64; 2]>) -> Wall {
    Wall::Polyline {
        points_m,
        closed: false,
    }
}

/// A wall across the arena at `x` (from y = 0 to `h`) with a door `door` wide centred at `y`.
fn wall_with_door(x: f64, y: f64, door: f64, h: f64) -> Vec<Wall> {
    vec![
        Wall::Segment {
            a_m: [x, 0.0],
            b_m: [x, y - door / 2.0],
        },
        Wall::Segment {
            a_m: [x, y + door / 2.0],
            b_m: [x, h],
        },
    ]
}

fn traps(rng: &mut SimRng) -> Draft {
    let (w, h) = (12.0, 10.0);
    let cy = h / 2.0;
    let start = [1.5, cy + uniform(rng, -0.5, 0.5)];
    let goal = [w - 1.5, cy + uniform(rng, -0.5, 0.5)];
    let kind = below(rng, 4);
    let (layout, walls) = match kind {
        0 | 1 => {
            // A U (0) or a deep, narrow box canyon (1) opening toward the start, across the
            // straight line to the goal.
            let (width, depth) = if kind == 0 {
                (uniform(rng, 1.8, 3.5), uniform(rng, 1.0, 2.5))
            } else {
                (uniform(rng, 1.0, 1.6), uniform(rng, 2.0, 3.5))
            };
            let back = uniform(rng, 6.0, 7.5);
            let oy = cy + uniform(rng, -0.4, 0.4);
            let (lo, hi) = (oy - width / 2.0, oy + width / 2.0);
            (
                format!(
                    "{} {width:.2} m wide, {depth:.2} m deep",
                    if kind == 0 { "u_trap" } else { "box_canyon" }
                ),
                vec![polyline(vec![
                    [back - depth, hi],
                    [back, hi],
                    [back, lo],
                    [back - depth, lo],
                ])],
            )
        }
        2 => {
            // A wall across the arena with one doorway away from the straight line.
            let x = uniform(rng, 5.0, 7.0);
            let door = uniform(rng, 1.0, 1.5);
            let off = uniform(rng, 2.0, 3.5) * if rng.next_f64() < 0.5 { -1.0 } else { 1.0 };
            let dy = (cy + off).clamp(door, h - door);
            (
                format!("doorway {door:.2} m at y = {dy:.2} m"),
                wall_with_door(x, dy, door, h),
            )
        }
        _ => {
            // A bent corridor: two walls across the arena with doors at opposite ends, so
            // the way to the goal zigzags.
            let x1 = uniform(rng, 4.0, 5.0);
            let x2 = x1 + uniform(rng, 1.5, 2.5);
            let door = uniform(rng, 1.0, 1.4);
            let up = rng.next_f64() < 0.5;
            let (d1, d2) = if up { (h - 1.0, 1.0) } else { (1.0, h - 1.0) };
            let mut walls = wall_with_door(x1, d1, door, h);
            walls.extend(wall_with_door(x2, d2, door, h));
            (
                format!("bent corridor {:.2} m, doors {door:.2} m", x2 - x1),
                walls,
            )
        }
    };
    let mut all = vec![Wall::Rectangle {
        origin_m: [0.0, 0.0],
        width_m: w,
        height_m: h,
    }];
    all.extend(walls);
    Draft {
        layout,
        walls: all,
        obstacles: Vec::new(),
        start,
        heading_rad: 0.0,
        goal,
        lo: [0.0, 0.0],
        hi: [w, h],
        metric_lo: [0.0, 0.0],
        metric_hi: [w, h],
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn worlds_are_reproducible_and_passable() {
        let p = NavParams::default();
        for family in Family::ALL {
            for seed in 0..4 {
                let a = generate(family, seed, &p).unwrap();
                let b = generate(family, seed, &p).unwrap();
                assert_eq!(a, b);
                let straight = libm::hypot(a.goal_m[0] - a.start.x_m, a.goal_m[1] - a.start.y_m);
                assert!(a.path_length_m >= straight - 1e-9, "{family:?} {seed}");
                assert!(a.difficulty.tortuosity >= 1.0 - 1e-9);
                assert!(a.difficulty.closest_obstacle_m > p.footprint_radius_m);
                crate::world::World::new(a.world.to_spec()).unwrap();
            }
        }
    }

    #[test]
    fn barn_worlds_are_barn_shaped() {
        let w = generate(Family::Barn, 3, &NavParams::default()).unwrap();
        assert!(w.world.obstacles.iter().all(|o| matches!(o,
            Obstacle::Circle { radius_m, .. } if (*radius_m - 0.075).abs() < 1e-12)));
        assert!(w.goal_m[0] == -2.25 && (w.goal_m[1] - 13.0).abs() < 1e-12);
        assert!(w.path_length_m >= 10.0);
    }
}
