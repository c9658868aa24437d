//! World, sonar and collision tests with hand-computed values.
#![allow(clippy::float_cmp)] // exact values are the point of several tests

use approx::assert_relative_eq;
use braitenberg_robot::Posture;
use braitenberg_sim::SimError;
use braitenberg_sim::TextFormat;
use braitenberg_sim::collision::{Footprint, FootprintSpec};
use braitenberg_sim::geometry::{Vec2, unit};
use braitenberg_sim::sonar::{PointEcho, Sonar, SonarEcho, SonarRing, SonarRingSpec};
use braitenberg_sim::world::{Goal, ObjectId, Obstacle, Target, Wall, World, WorldSpec};
use braitenberg_test_support::{CountingAllocator, allocations_during};

/// Counts heap allocations per thread, so that tests running in parallel do not disturb each
/// other's counts.
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// The thesis's arena: 20 m x 10 m, lower-left corner at the origin.
fn arena() -> WorldSpec {
    WorldSpec::rectangular_arena(20.0, 10.0, [0.0, 0.0])
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn ring(sonars: Vec<Sonar>, seed: u64) -> SonarRing {
    SonarRing::new(SonarRingSpec {
        sonars,
        noise_seed: seed,
        update_hz: None,
    })
    .unwrap()
}

fn read(ring: &mut SonarRing, world: &World, posture: Posture) -> Vec<SonarEcho> {
    let mut out = vec![SonarEcho::default(); ring.len()];
    ring.read(world, &posture, &mut out).unwrap();
    out
}

// ---------------------------------------------------------------- ray casts

#[test]
fn ray_straight_at_a_wall() {
    let world = World::new(arena()).unwrap();
    let hit = world
        .cast_ray(Vec2::new(5.0, 5.0), Vec2::X, 100.0)
        .expect("the right wall is 15 m away");
    assert_eq!(hit.distance_m, 15.0);
    assert_eq!(hit.point, Vec2::new(20.0, 5.0));
    assert_eq!(hit.normal, Vec2::new(-1.0, 0.0));
    // Segments of the rectangle: bottom, right, top, left.
    assert_eq!(
        hit.object,
        ObjectId::Wall {
            index: 0,
            segment: 1
        }
    );
    // Diagonal: to the top wall at 45 degrees.
    let hit = world
        .cast_ray(Vec2::new(5.0, 5.0), unit(deg(45.0)), 100.0)
        .unwrap();
    assert_relative_eq!(hit.distance_m, 5.0 * 2f64.sqrt(), epsilon = 1e-12);
    assert_eq!(
        hit.object,
        ObjectId::Wall {
            index: 0,
            segment: 2
        }
    );
}

#[test]
fn ray_missing_everything_is_none() {
    let world = World::new(WorldSpec::default().with_wall(Wall::Segment {
        a_m: [5.0, -1.0],
        b_m: [5.0, 1.0],
    }))
    .unwrap();
    assert!(world.cast_ray(Vec2::ZERO, -Vec2::X, 100.0).is_none());
    assert!(world.cast_ray(Vec2::ZERO, Vec2::Y, 100.0).is_none());
    // In range it hits; just short of it, it does not.
    assert!(world.cast_ray(Vec2::ZERO, Vec2::X, 5.0 + 1e-9).is_some());
    assert!(world.cast_ray(Vec2::ZERO, Vec2::X, 5.0 - 1e-9).is_none());
    // An empty world never hits.
    let empty = World::new(WorldSpec::default()).unwrap();
    assert!(empty.cast_ray(Vec2::ZERO, Vec2::X, 1e9).is_none());
}

#[test]
fn ray_hits_circle_and_polygon_obstacles() {
    let world = World::new(
        WorldSpec::default()
            .with_obstacle(Obstacle::Circle {
                center_m: [4.0, 0.0],
                radius_m: 1.0,
            })
            .with_obstacle(Obstacle::Polygon {
                points_m: vec![[-3.0, -1.0], [-2.0, -1.0], [-2.0, 1.0], [-3.0, 1.0]],
            }),
    )
    .unwrap();
    let hit = world.cast_ray(Vec2::ZERO, Vec2::X, 10.0).unwrap();
    assert_relative_eq!(hit.distance_m, 3.0, epsilon = 1e-12);
    assert_relative_eq!(hit.normal.x, -1.0, epsilon = 1e-12);
    assert_eq!(hit.object, ObjectId::Obstacle { index: 0 });
    let hit = world.cast_ray(Vec2::ZERO, -Vec2::X, 10.0).unwrap();
    assert_relative_eq!(hit.distance_m, 2.0, epsilon = 1e-9);
    assert_relative_eq!(hit.normal.x, 1.0, epsilon = 1e-9);
    assert_eq!(hit.object, ObjectId::Obstacle { index: 1 });
}

// ---------------------------------------------------------------- sonar cone

#[test]
fn cone_picks_the_nearest_of_its_rays() {
    // Three rays at -10, 0, +10 degrees. Far disc on the axis, near disc on the +10 ray.
    let near = unit(deg(10.0)) * 3.0;
    let world = World::new(
        WorldSpec::default()
            .with_obstacle(Obstacle::Circle {
                center_m: [8.0, 0.0],
                radius_m: 0.2,
            })
            .with_obstacle(Obstacle::Circle {
                center_m: [near.x, near.y],
                radius_m: 0.2,
            }),
    )
    .unwrap();
    let mut r = ring(vec![Sonar::new("s", 0.0, deg(20.0), 10.0, 3)], 0);
    let out = read(&mut r, &world, Posture::new(0.0, 0.0, 0.0));
    assert_relative_eq!(out[0].range_m, 2.8, epsilon = 1e-12);
    assert_eq!(out[0].object, Some(ObjectId::Obstacle { index: 1 }));
    assert!(!out[0].no_echo);
    // Turned by -10 degrees the near disc is outside the cone (-20..0 degrees) and
    // the upper edge ray meets the far one.
    let out = read(&mut r, &world, Posture::new(0.0, 0.0, deg(-10.0)));
    assert_relative_eq!(out[0].range_m, 7.8, epsilon = 1e-12);
    assert_eq!(out[0].object, Some(ObjectId::Obstacle { index: 0 }));
}

#[test]
fn no_echo_reads_max_range_with_flag() {
    let world = World::new(arena()).unwrap();
    let mut r = ring(vec![Sonar::new("s", 0.0, deg(16.0), 10.0, 8)], 0);
    let out = read(&mut r, &world, Posture::new(5.0, 5.0, 0.0));
    assert_eq!(out[0].range_m, 10.0);
    assert!(out[0].no_echo);
    assert_eq!(out[0].object, None);
}

#[test]
fn thesis_ring_in_thesis_arena_sees_the_obstacle() {
    // Robot at the arena centre-left, heading +x; point obstacle 4 m away at +8 degrees,
    // i.e. on the axis of `front_left`.
    let robot = Posture::new(5.0, 5.0, 0.0);
    let at = Vec2::new(5.0, 5.0) + unit(deg(8.0)) * 4.0;
    let world = World::new(arena().with_obstacle(Obstacle::point([at.x, at.y]))).unwrap();
    let mut front = SonarRing::thesis_front();
    let out = read(&mut front, &world, robot);
    let by_name = |n: &str| out[front.index_of(n).unwrap()];

    // front_left: the obstacle's collision disc, 4 - 0.05 m.
    let fl = by_name("front_left");
    assert_relative_eq!(fl.range_m, 3.95, epsilon = 1e-12);
    assert_eq!(fl.object, Some(ObjectId::Obstacle { index: 0 }));
    // front_right covers -16..0 degrees: the right wall is 15 m and the bottom wall
    // 5 / sin 16 = 18.1 m away, both beyond 10 m.
    let fr = by_name("front_right");
    assert!(fr.no_echo);
    assert_eq!(fr.range_m, 10.0);
    // left covers +30..+46: its upper edge ray meets the top wall at 5 / sin 46.
    assert_relative_eq!(
        by_name("left").range_m,
        5.0 / deg(46.0).sin(),
        epsilon = 1e-12
    );
    // mid_left covers +15..+31: 5 / sin 31 = 9.71 m.
    assert_relative_eq!(
        by_name("mid_left").range_m,
        5.0 / deg(31.0).sin(),
        epsilon = 1e-12
    );
    // Symmetric on the right: the bottom wall.
    assert_relative_eq!(
        by_name("right").range_m,
        5.0 / deg(46.0).sin(),
        epsilon = 1e-12
    );
    assert!(by_name("mid_right").range_m < 10.0);
}

#[test]
fn point_obstacle_between_rays_is_still_seen_by_the_cone() {
    // 8 rays over 16 degrees are 2.29 degrees apart: at 6 m that is 0.24 m,
    // wider than the 0.1 m disc. Put the point half-way between two rays.
    let robot = Posture::new(2.0, 5.0, 0.0);
    // The rays of a beam centred on +8 degrees are at 0, 2.29, ..., 16 degrees:
    // its axis (+8) lies half-way between rays 3 and 4, 0.12 m from each at 6 m.
    let at = Vec2::new(2.0, 5.0) + unit(deg(8.0)) * 6.0;
    let world = World::new(arena().with_obstacle(Obstacle::point([at.x, at.y]))).unwrap();

    let mut cone = ring(vec![Sonar::new("s", deg(8.0), deg(16.0), 10.0, 8)], 0);
    let mut rays_only_sonar = Sonar::new("s", deg(8.0), deg(16.0), 10.0, 8);
    rays_only_sonar.point_echo = PointEcho::RaysOnly;
    let mut rays_only = ring(vec![rays_only_sonar], 0);

    let seen = read(&mut cone, &world, robot)[0];
    assert_relative_eq!(seen.range_m, 5.95, epsilon = 1e-12);
    let missed = read(&mut rays_only, &world, robot)[0];
    assert!(missed.object.is_none(), "{missed:?}");
}

#[test]
fn point_obstacle_behind_a_wall_is_occluded() {
    let world = World::new(
        WorldSpec::default()
            .with_wall(Wall::Segment {
                a_m: [3.0, -1.0],
                b_m: [3.0, 1.0],
            })
            .with_obstacle(Obstacle::point([5.0, 0.0])),
    )
    .unwrap();
    let mut r = ring(vec![Sonar::new("s", 0.0, deg(16.0), 10.0, 1)], 0);
    let out = read(&mut r, &world, Posture::new(0.0, 0.0, 0.0));
    assert_eq!(out[0].range_m, 3.0);
    assert!(matches!(out[0].object, Some(ObjectId::Wall { .. })));
}

#[test]
fn blind_spot_outside_plus_minus_46_degrees() {
    // Thesis 5.4.2: an obstacle at 60 degrees is outside every front cone.
    let robot = Posture::new(5.0, 5.0, 0.0);
    let at = Vec2::new(5.0, 5.0) + unit(deg(60.0)) * 2.0;
    let world = World::new(arena().with_obstacle(Obstacle::point([at.x, at.y]))).unwrap();
    let mut front = SonarRing::thesis_front();
    let out = read(&mut front, &world, robot);
    assert!(
        out.iter()
            .all(|r| r.object != Some(ObjectId::Obstacle { index: 0 }))
    );
    // At 45 degrees it is inside `left` (30..46).
    let at = Vec2::new(5.0, 5.0) + unit(deg(45.0)) * 2.0;
    let world = World::new(arena().with_obstacle(Obstacle::point([at.x, at.y]))).unwrap();
    let out = read(&mut front, &world, robot);
    assert_relative_eq!(out[0].range_m, 1.95, epsilon = 1e-12);
}

#[test]
fn wall_following_sensors() {
    let world = World::new(arena()).unwrap();
    let mut wall = SonarRing::thesis_wall_following();
    // Heading +y: front looks at the top wall, left at the left wall, right at the right wall.
    let out = read(
        &mut wall,
        &world,
        Posture::new(3.0, 4.0, core::f64::consts::FRAC_PI_2),
    );
    assert_relative_eq!(out[0].range_m, 6.0, epsilon = 1e-12);
    assert_relative_eq!(out[1].range_m, 3.0, epsilon = 1e-12);
    assert!(out[2].no_echo); // 17 m to the right wall
}

#[test]
fn mount_offset_moves_the_sensor() {
    let world = World::new(arena()).unwrap();
    let mut s = Sonar::new("s", 0.0, 0.0, 30.0, 1);
    s.mount_in_body.x_m = 0.5;
    s.mount_in_body.y_m = 0.25;
    let mut r = ring(vec![s], 0);
    let out = read(&mut r, &world, Posture::new(5.0, 5.0, 0.0));
    assert_relative_eq!(out[0].range_m, 14.5, epsilon = 1e-12);
    // Heading +y: the mount is then at (4.75, 5.5) looking at the top wall.
    let out = read(
        &mut r,
        &world,
        Posture::new(5.0, 5.0, core::f64::consts::FRAC_PI_2),
    );
    assert_relative_eq!(out[0].range_m, 4.5, epsilon = 1e-12);
}

#[test]
fn grazing_incidence_loses_the_echo() {
    let world = World::new(WorldSpec::default().with_wall(Wall::Segment {
        a_m: [-100.0, 0.0],
        b_m: [100.0, 0.0],
    }))
    .unwrap();
    let sonar_at = |yaw_deg: f64| {
        let mut s = Sonar::new(format!("at {yaw_deg}"), deg(yaw_deg), 0.0, 10.0, 1);
        s.grazing_limit_rad = Some(deg(60.0));
        s
    };
    let mut r = ring(vec![sonar_at(-90.0), sonar_at(-45.0), sonar_at(-10.0)], 0);
    let out = read(&mut r, &world, Posture::new(0.0, 1.0, 0.0));
    // Normal incidence: echo at 1 m.
    assert_relative_eq!(out[0].range_m, 1.0, epsilon = 1e-12);
    // 45 degrees of incidence < 60: echo at sqrt 2.
    assert_relative_eq!(out[1].range_m, 2f64.sqrt(), epsilon = 1e-12);
    // 80 degrees of incidence > 60: lost, although the wall is only 5.8 m away.
    assert!(out[2].no_echo);
    assert_eq!(out[2].range_m, 10.0);
    // Without the limit the same ray echoes.
    let mut plain = ring(vec![Sonar::new("s", deg(-10.0), 0.0, 10.0, 1)], 0);
    let out = read(&mut plain, &world, Posture::new(0.0, 1.0, 0.0));
    assert_relative_eq!(out[0].range_m, 1.0 / deg(10.0).sin(), epsilon = 1e-12);
}

#[test]
fn non_finite_posture_is_refused() {
    let world = World::new(arena()).unwrap();
    let mut r = SonarRing::thesis_front();
    let mut out = [SonarEcho::default(); 6];
    let err = r
        .read(&world, &Posture::new(5.0, f64::NAN, 0.0), &mut out)
        .unwrap_err();
    assert_eq!(err.to_string(), "posture.y_m: must be finite (got NaN)");
}

#[test]
fn hand_written_sonar_ring() {
    let text = r#"
        noise_seed = 7

        [[sonars]]
        name = "front"
        beam_width_rad = 0.2
        max_range_m = 5.0
        rays_per_beam = 5
        grazing_limit_rad = 1.0
        noise_sigma_per_m = 0.01

        [[sonars]]
        name = "back"
        mount_in_body = { x_m = -0.3, yaw_rad = 3.141592653589793 }
        beam_width_rad = 0.1
        max_range_m = 5.0
    "#;
    let mut r = SonarRing::from_str(text, TextFormat::Toml).unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r.ray_count(), 5 + 8);
    assert_eq!(r.spec().sonars[1].point_echo, PointEcho::Cone);
    let world = World::new(arena()).unwrap();
    // Back sensor at x = 2 - 0.3 looking at the left wall. Its 8 rays straddle
    // the axis: the two middle ones are 0.05 / 7 rad off it.
    let out = read(&mut r, &world, Posture::new(2.0, 5.0, 0.0));
    assert_relative_eq!(out[1].range_m, 1.7 / (0.05f64 / 7.0).cos(), epsilon = 1e-9);
    // Unknown keys are refused.
    let err = SonarRing::from_str(
        "[[sonars]]\nname = \"a\"\nbeam_width_rad = 0.1\nmax_range_m = 1.0\nrange = 2.0\n",
        TextFormat::Toml,
    )
    .unwrap_err();
    assert!(err.to_string().contains("range"), "{err}");
}

#[test]
fn world_and_rings_are_shareable_between_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<World>();
    send_sync::<SonarRing>();
    send_sync::<Footprint>();
    send_sync::<SimError>();
}

#[test]
fn buffer_too_small_is_reported() {
    let world = World::new(arena()).unwrap();
    let mut r = SonarRing::thesis_front();
    let mut out = [SonarEcho::default(); 5];
    let err = r
        .read(&world, &Posture::new(5.0, 5.0, 0.0), &mut out)
        .unwrap_err();
    assert!(matches!(
        err,
        SimError::BufferTooSmall { needed: 6, got: 5 }
    ));
}

// ---------------------------------------------------------------- noise

fn noisy_front(seed: u64, sigma_per_m: f64) -> SonarRing {
    let mut spec = SonarRingSpec::thesis_front();
    for s in &mut spec.sonars {
        s.noise_sigma_per_m = sigma_per_m;
    }
    spec.noise_seed = seed;
    SonarRing::new(spec).unwrap()
}

fn noisy_trace(seed: u64) -> Vec<u64> {
    let world = World::new(arena().with_obstacle(Obstacle::point([9.0, 5.5]))).unwrap();
    let mut r = noisy_front(seed, 0.01);
    let mut bits = Vec::new();
    for k in 0..200 {
        let p = Posture::new(3.0 + 0.01 * f64::from(k), 5.0, 0.1 * f64::from(k));
        bits.extend(read(&mut r, &world, p).iter().map(|x| x.range_m.to_bits()));
    }
    bits
}

#[test]
fn noise_same_seed_is_bit_identical_and_seeds_differ() {
    let a = noisy_trace(1234);
    let b = noisy_trace(1234);
    assert_eq!(a, b);
    let c = noisy_trace(1235);
    assert_ne!(a, c);
    // Reading on another thread gives the same bits.
    let d = std::thread::spawn(|| noisy_trace(1234)).join().unwrap();
    assert_eq!(a, d);
}

#[test]
fn noise_sigma_is_proportional_to_range() {
    // One sonar facing the right wall 5 m away, sigma = 2 % of the range = 0.1 m.
    let world = World::new(arena()).unwrap();
    let mut s = Sonar::new("s", 0.0, 0.0, 10.0, 1);
    s.noise_sigma_per_m = 0.02;
    let mut r = ring(vec![s], 99);
    let n = 20_000;
    let xs: Vec<f64> = (0..n)
        .map(|_| read(&mut r, &world, Posture::new(15.0, 5.0, 0.0))[0].range_m)
        .collect();
    let mean = xs.iter().sum::<f64>() / f64::from(n);
    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / f64::from(n - 1)).sqrt();
    assert!((mean - 5.0).abs() < 0.005, "mean {mean}");
    assert!((sd - 0.1).abs() < 0.005, "sd {sd}");
    // The noiseless range is still reported.
    let out = read(&mut r, &world, Posture::new(15.0, 5.0, 0.0));
    assert_relative_eq!(out[0].true_range_m, 5.0, epsilon = 1e-12);
    // read_exact ignores the noise.
    let mut exact = [SonarEcho::default()];
    r.read_exact(&world, &Posture::new(15.0, 5.0, 0.0), &mut exact)
        .unwrap();
    assert_relative_eq!(exact[0].range_m, 5.0, epsilon = 1e-12);
}

// ---------------------------------------------------------------- collision and clearance

#[test]
fn circle_footprint_against_walls() {
    let world = World::new(arena()).unwrap();
    let body = Footprint::thesis_robot(); // r = 0.35
    assert_relative_eq!(
        world.clearance(&body, &Posture::new(1.0, 5.0, 0.0)),
        0.65,
        epsilon = 1e-12
    );
    assert!(
        world
            .collides(&body, &Posture::new(1.0, 5.0, 0.0))
            .is_none()
    );
    // Corner: nearest is the bottom wall at 0.5 - 0.35.
    let (d, obj) = world
        .nearest_object(&body, &Posture::new(2.0, 0.5, 1.0))
        .unwrap();
    assert_relative_eq!(d, 0.15, epsilon = 1e-12);
    assert_eq!(
        obj,
        ObjectId::Wall {
            index: 0,
            segment: 0
        }
    );
    // Through the left wall by 5 cm.
    let c = world
        .collides(&body, &Posture::new(0.3, 5.0, 0.0))
        .expect("overlaps the left wall");
    assert_eq!(
        c.object,
        ObjectId::Wall {
            index: 0,
            segment: 3
        }
    );
    assert_relative_eq!(c.depth_m, 0.05, epsilon = 1e-12);
    assert_relative_eq!(c.point.x, 0.0, epsilon = 1e-12);
    assert_relative_eq!(c.point.y, 5.0, epsilon = 1e-12);
    assert_eq!(world.clearance(&body, &Posture::new(0.3, 5.0, 0.0)), 0.0);
}

#[test]
fn rectangle_footprint_turns_with_the_heading() {
    let world = World::new(arena()).unwrap();
    let body = Footprint::new(FootprintSpec::Rectangle {
        length_m: 0.8,
        width_m: 0.4,
        offset_x_m: 0.0,
    })
    .unwrap();
    // Heading +x: half-width 0.2 below y = 0.3.
    assert_relative_eq!(
        world.clearance(&body, &Posture::new(5.0, 0.3, 0.0)),
        0.1,
        epsilon = 1e-9
    );
    // Heading +y: half-length 0.4 reaches y = -0.1.
    let c = world
        .collides(&body, &Posture::new(5.0, 0.3, core::f64::consts::FRAC_PI_2))
        .unwrap();
    assert_relative_eq!(c.depth_m, 0.1, epsilon = 1e-9);
    // Offset forward by 0.3 m, heading -x: front edge at x = 1 - 0.3 - 0.4 = 0.3.
    let ahead = Footprint::new(FootprintSpec::Rectangle {
        length_m: 0.8,
        width_m: 0.4,
        offset_x_m: 0.3,
    })
    .unwrap();
    assert_relative_eq!(
        world.clearance(&ahead, &Posture::new(1.0, 5.0, core::f64::consts::PI)),
        0.3,
        epsilon = 1e-9
    );
}

#[test]
fn collision_and_clearance_against_obstacles() {
    let world = World::new(
        arena()
            .with_obstacle(Obstacle::point([10.0, 5.0]))
            .with_obstacle(Obstacle::Polygon {
                points_m: vec![[14.0, 4.0], [15.0, 4.0], [15.0, 5.0], [14.0, 5.0]],
            })
            .with_obstacle(Obstacle::Polygon {
                // L shape, clockwise on purpose.
                points_m: vec![
                    [4.0, 4.0],
                    [4.0, 6.0],
                    [5.0, 6.0],
                    [5.0, 5.0],
                    [6.0, 5.0],
                    [6.0, 4.0],
                ],
            }),
    )
    .unwrap();
    let body = Footprint::thesis_robot();
    // Point obstacle: 0.5 - 0.35 - 0.05.
    assert_relative_eq!(
        world.clearance(&body, &Posture::new(10.5, 5.0, 0.0)),
        0.1,
        epsilon = 1e-12
    );
    let c = world
        .collides(&body, &Posture::new(10.39, 5.0, 0.0))
        .unwrap();
    assert_eq!(c.object, ObjectId::Obstacle { index: 0 });
    assert_relative_eq!(c.depth_m, 0.01, epsilon = 1e-12);
    // Square: 16 - 15 - 0.35.
    assert_relative_eq!(
        world.clearance(&body, &Posture::new(16.0, 4.5, 0.0)),
        0.65,
        epsilon = 1e-12
    );
    // In the notch of the L (x, y in 5..6): both inner edges are 0.5 away.
    let small = Footprint::circle(0.2).unwrap();
    let (d, obj) = world
        .nearest_object(&small, &Posture::new(5.5, 5.5, 0.0))
        .unwrap();
    assert_relative_eq!(d, 0.3, epsilon = 1e-9);
    assert_eq!(obj, ObjectId::Obstacle { index: 2 });
    // Fully inside the lower arm of the L: a collision, although no edge is crossed.
    assert!(
        world
            .collides(&small, &Posture::new(5.5, 4.5, 0.0))
            .is_some_and(|c| c.object == ObjectId::Obstacle { index: 2 })
    );
}

#[test]
fn start_posture_check() {
    let world = World::new(arena().with_obstacle(Obstacle::Circle {
        center_m: [10.0, 5.0],
        radius_m: 1.0,
    }))
    .unwrap();
    let body = Footprint::thesis_robot();
    assert!(
        world
            .check_start(&body, &Posture::new(3.0, 3.0, 0.0))
            .is_ok()
    );
    let err = world
        .check_start(&body, &Posture::new(10.5, 5.0, 0.0))
        .unwrap_err();
    assert!(
        matches!(
            err,
            SimError::StartInCollision {
                object: ObjectId::Obstacle { index: 0 },
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("obstacles[0]"), "{err}");
    let err = world
        .check_start(&body, &Posture::new(f64::NAN, 5.0, 0.0))
        .unwrap_err();
    assert!(err.to_string().starts_with("start.x_m:"), "{err}");
}

#[test]
fn moving_an_obstacle_rebuilds_the_bvh() {
    let mut world = World::new(arena().with_obstacle(Obstacle::point([10.0, 5.0]))).unwrap();
    let body = Footprint::thesis_robot();
    let p = Posture::new(4.0, 5.0, 0.0);
    assert!(world.collides(&body, &p).is_none());
    world.move_obstacle_to(0, [4.2, 5.0]).unwrap();
    assert!(world.collides(&body, &p).is_some());
    let hit = world.cast_ray(Vec2::new(2.0, 5.0), Vec2::X, 10.0).unwrap();
    assert_relative_eq!(hit.distance_m, 2.15, epsilon = 1e-12);
    assert!(matches!(
        world.move_obstacle_to(3, [0.0, 0.0]),
        Err(SimError::NoSuchObject {
            kind: "obstacle",
            index: 3,
            count: 1
        })
    ));
    // A bad replacement leaves the world as it was.
    let err = world
        .set_obstacle(
            0,
            Obstacle::Circle {
                center_m: [1.0, 1.0],
                radius_m: 0.0,
            },
        )
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "obstacles[0].radius_m: must be finite and > 0 (got 0)"
    );
    assert!(world.collides(&body, &p).is_some());
    // Goals move too.
    let mut world = World::new(arena().with_goal(Goal {
        at_m: [1.0, 1.0],
        reach_radius_m: 0.5,
    }))
    .unwrap();
    world.move_goal_to(0, [2.0, 2.0]).unwrap();
    assert_eq!(world.spec().goals[0].at_m, [2.0, 2.0]);
    let i = world.add_obstacle(Obstacle::point([3.0, 3.0])).unwrap();
    assert_eq!(i, 0);
    assert!(
        world
            .cast_ray(Vec2::new(1.0, 3.0), Vec2::X, 5.0)
            .is_some_and(|h| h.object == ObjectId::Obstacle { index: 0 })
    );
}

#[test]
fn moving_targets() {
    let lin = Target::Linear {
        start_m: [1.0, 2.0],
        velocity_mps: [0.5, -1.0],
    };
    assert_eq!(lin.position_at(2.0), [2.0, 0.0]);
    let orbit = Target::Circular {
        center_m: [5.0, 5.0],
        radius_m: 2.0,
        angular_speed_radps: core::f64::consts::FRAC_PI_2,
        phase_rad: 0.0,
    };
    let p = orbit.position_at(1.0);
    assert_relative_eq!(p[0], 5.0, epsilon = 1e-12);
    assert_relative_eq!(p[1], 7.0, epsilon = 1e-12);
    let square = Target::WaypointLoop {
        points_m: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]],
        speed_mps: 1.0,
    };
    assert_eq!(square.position_at(3.0), [2.0, 1.0]);
    assert_eq!(square.position_at(8.0 + 7.0), [0.0, 1.0]);
}

// ---------------------------------------------------------------- files

fn full_spec() -> WorldSpec {
    arena()
        .with_wall(Wall::Segment {
            a_m: [5.0, 0.0],
            b_m: [5.0, 3.0],
        })
        .with_wall(Wall::Polyline {
            points_m: vec![[8.0, 8.0], [9.0, 9.5], [10.0, 8.0]],
            closed: false,
        })
        .with_obstacle(Obstacle::point([12.0, 5.0]))
        .with_obstacle(Obstacle::Circle {
            center_m: [3.0, 7.0],
            radius_m: 0.5,
        })
        .with_obstacle(Obstacle::Polygon {
            points_m: vec![
                [14.0, 4.0],
                [15.5, 4.0],
                [15.5, 5.0],
                [15.0, 4.5],
                [14.0, 5.0],
            ],
        })
        .with_goal(Goal {
            at_m: [18.0, 8.0],
            reach_radius_m: 0.5,
        })
        .with_target(Target::Linear {
            start_m: [1.0, 1.0],
            velocity_mps: [0.1, 0.0],
        })
        .with_target(Target::Circular {
            center_m: [10.0, 5.0],
            radius_m: 3.0,
            angular_speed_radps: 0.2,
            phase_rad: 0.5,
        })
        .with_target(Target::WaypointLoop {
            points_m: vec![[2.0, 2.0], [18.0, 2.0], [18.0, 8.0]],
            speed_mps: 0.8,
        })
}

#[test]
fn world_file_round_trips() {
    let spec = full_spec();
    let world = World::new(spec.clone()).unwrap();
    let dir = std::env::temp_dir().join(format!("braitenberg-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (format, ext) in [
        (TextFormat::Toml, "toml"),
        (TextFormat::Json, "json"),
        (TextFormat::Yaml, "yaml"),
    ] {
        let text = world.to_string(format).unwrap();
        let back = World::from_str(&text, format).unwrap();
        assert_eq!(back.spec(), &spec, "{format}:\n{text}");
        let path = dir.join(format!("world.{ext}"));
        std::fs::write(&path, &text).unwrap();
        assert_eq!(World::load(&path).unwrap().spec(), &spec);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hand_written_toml_world() {
    let text = r#"
        [[walls]]
        kind = "rectangle"
        origin_m = [0.0, 0.0]
        width_m = 20.0
        height_m = 10.0

        [[obstacles]]
        kind = "point"
        at_m = [12.0, 5.0]

        [[goals]]
        at_m = [18.0, 8.0]
        reach_radius_m = 0.5
    "#;
    let world = World::from_str(text, TextFormat::Toml).unwrap();
    assert_eq!(
        world.spec().obstacles[0],
        Obstacle::Point {
            at_m: [12.0, 5.0],
            collision_radius_m: 0.05
        }
    );
    assert_eq!(world.shape_count(), 5);
}

#[test]
fn sonar_ring_and_footprint_files_round_trip() {
    let mut spec = SonarRingSpec::thesis_front();
    spec.sonars[0].grazing_limit_rad = Some(1.0);
    spec.sonars[1].noise_sigma_per_m = 0.01;
    spec.sonars[2].point_echo = PointEcho::RaysOnly;
    spec.noise_seed = 77;
    for format in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        let text = format.write(&spec).unwrap();
        let back: SonarRingSpec = format.parse(&text).unwrap();
        assert_eq!(back, spec, "{format}:\n{text}");
        let ring = SonarRing::from_str(&text, format).unwrap();
        assert_eq!(ring.ray_count(), 48);

        let fp = Footprint::new(FootprintSpec::Polygon {
            points_m: vec![[0.5, 0.0], [-0.3, 0.3], [-0.3, -0.3]],
        })
        .unwrap();
        let text = format.write(&fp).unwrap();
        let back: Footprint = format.parse(&text).unwrap();
        assert_eq!(back, fp);
    }
    // A bad footprint in a file is refused with its field.
    let err = TextFormat::Json
        .parse::<Footprint>(r#"{"kind": "circle", "radius_m": 0}"#)
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("footprint.radius_m: must be finite and > 0"),
        "{err}"
    );
}

// ---------------------------------------------------------------- bad input

fn world_err(text: &str, format: TextFormat) -> String {
    World::from_str(text, format).unwrap_err().to_string()
}

#[test]
fn bad_world_values_name_the_field() {
    use TextFormat::{Json, Toml, Yaml};
    let cases: &[(&str, TextFormat, &str)] = &[
        (
            r#"{"obstacles": [{"kind": "point", "at_m": [1, 1]}, {"kind": "point", "at_m": [2, 2]},
                {"kind": "circle", "center_m": [3, 3], "radius_m": -0.5}]}"#,
            Json,
            "obstacles[2].radius_m: must be finite and > 0 (got -0.5)",
        ),
        (
            "[[obstacles]]\nkind = \"point\"\nat_m = [nan, 1.0]\n",
            Toml,
            "obstacles[0].at_m[0]: must be finite (got NaN)",
        ),
        (
            "obstacles:\n  - kind: circle\n    center_m: [1.0, .inf]\n    radius_m: 1.0\n",
            Yaml,
            "obstacles[0].center_m[1]: must be finite (got inf)",
        ),
        (
            "[[obstacles]]\nkind = \"point\"\nat_m = [1.0, 1.0]\ncollision_radius_m = -0.01\n",
            Toml,
            "obstacles[0].collision_radius_m: must be finite and > 0 (got -0.01)",
        ),
        (
            r#"{"obstacles": [{"kind": "polygon", "points_m": [[0, 0], [1, 0]]}]}"#,
            Json,
            "obstacles[0].points_m: needs at least 3 points (got 2)",
        ),
        (
            r#"{"obstacles": [{"kind": "polygon", "points_m": [[0, 0], [1, 1], [2, 2]]}]}"#,
            Json,
            "obstacles[0].points_m: degenerate polygon: zero area (got 0 m^2)",
        ),
        (
            r#"{"obstacles": [{"kind": "polygon", "points_m": [[0, 0], [1, 1], [1, 0], [0, 1]]}]}"#,
            Json,
            "obstacles[0].points_m: polygon is not simple: edge 0 touches edge 2",
        ),
        (
            r#"{"obstacles": [{"kind": "polygon", "points_m": [[0, 0], [1, 0], [1, 0], [0, 1]]}]}"#,
            Json,
            "obstacles[0].points_m[2]: degenerate polygon: repeats points_m[1]",
        ),
        (
            "walls:\n  - kind: segment\n    a_m: [1.0, 2.0]\n    b_m: [1.0, 2.0]\n",
            Yaml,
            "walls[0].b_m: zero-length wall: must differ from a_m",
        ),
        (
            r#"{"walls": [{"kind": "polyline", "points_m": [[0, 0], [1, 0], [1, 0]]}]}"#,
            Json,
            "walls[0].points_m[2]: zero-length wall segment: equals points_m[1]",
        ),
        (
            "[[walls]]\nkind = \"rectangle\"\norigin_m = [0.0, 0.0]\nwidth_m = 0.0\nheight_m = 1.0\n",
            Toml,
            "walls[0].width_m: must be finite and > 0 (got 0)",
        ),
        (
            "[[goals]]\nat_m = [1.0, 1.0]\nreach_radius_m = -1.0\n",
            Toml,
            "goals[0].reach_radius_m: must be finite and > 0 (got -1)",
        ),
        (
            r#"{"targets": [{"kind": "waypoint_loop", "points_m": [[0, 0], [1, 0]], "speed_mps": 0}]}"#,
            Json,
            "targets[0].speed_mps: must be finite and > 0 (got 0)",
        ),
        (
            r#"{"targets": [{"kind": "circular", "center_m": [0, 0], "radius_m": -2, "angular_speed_radps": 1}]}"#,
            Json,
            "targets[0].radius_m: must be finite and >= 0 (got -2)",
        ),
    ];
    for (text, format, expected) in cases {
        assert_eq!(
            &world_err(text, *format),
            expected,
            "{format} input:\n{text}"
        );
    }
}

#[test]
fn malformed_files_are_parse_errors_naming_the_key() {
    // Unknown field: the full path of the unknown key, with the place.
    let e = world_err(
        "[[obstacles]]\nkind = \"circle\"\ncenter_m = [1.0, 1.0]\nradius = 1.0\n",
        TextFormat::Toml,
    );
    assert!(
        e.starts_with("obstacles[0].radius: unknown field `radius`"),
        "{e}"
    );
    assert!(e.ends_with("(TOML line 1, column 1)"), "{e}");
    // Missing field.
    let e = world_err(
        "obstacles:\n  - kind: circle\n    center_m: [1.0, 1.0]\n",
        TextFormat::Yaml,
    );
    assert!(
        e.starts_with("obstacles[0].radius_m: missing field `radius_m`"),
        "{e}"
    );
    // Unknown kind.
    let e = world_err(r#"{"walls": [{"kind": "arc"}]}"#, TextFormat::Json);
    assert!(e.starts_with("walls[0].kind: unknown variant `arc`"), "{e}");
    assert!(e.ends_with("(JSON line 1, column 25)"), "{e}");
    // Malformed text: a parse error with the place.
    let e = world_err("obstacles = [", TextFormat::Toml);
    assert!(e.starts_with("cannot parse TOML text"), "{e}");
    assert!(e.contains("line 1, column"), "{e}");
    // Unknown extension.
    assert!(matches!(
        World::load("world.ini"),
        Err(SimError::UnknownFormat { .. })
    ));
    // Missing file.
    assert!(matches!(
        World::load("/nonexistent/world.toml"),
        Err(SimError::Io { .. })
    ));
}

#[test]
fn bad_sonar_values_name_the_field() {
    let base = SonarRingSpec::thesis_front();
    let check = |edit: &dyn Fn(&mut SonarRingSpec), expected: &str| {
        let mut spec = base.clone();
        edit(&mut spec);
        let err = SonarRing::new(spec).unwrap_err().to_string();
        assert_eq!(err, expected);
    };
    check(
        &|s| s.sonars[1].max_range_m = 0.0,
        "sonars[1].max_range_m: must be finite and > 0 (got 0)",
    );
    check(
        &|s| s.sonars[2].beam_width_rad = f64::NAN,
        "sonars[2].beam_width_rad: must be finite (got NaN)",
    );
    check(
        &|s| s.sonars[3].beam_width_rad = 4.0,
        "sonars[3].beam_width_rad: must be in [0, pi) (got 4)",
    );
    check(
        &|s| s.sonars[0].rays_per_beam = 0,
        "sonars[0].rays_per_beam: must be >= 1 (got 0)",
    );
    check(
        &|s| s.sonars[4].grazing_limit_rad = Some(2.0),
        "sonars[4].grazing_limit_rad: must be in (0, pi/2] (got 2)",
    );
    check(
        &|s| s.sonars[5].noise_sigma_per_m = -0.1,
        "sonars[5].noise_sigma_per_m: must be finite and >= 0 (got -0.1)",
    );
    check(
        &|s| s.sonars[5].mount_in_body.x_m = f64::INFINITY,
        "sonars[5].mount_in_body.x_m: must be finite (got inf)",
    );
    check(
        &|s| s.sonars[5].name = "left".into(),
        "sonars[5].name: duplicate sonar name \"left\"",
    );
}

#[test]
fn bad_footprints_name_the_field() {
    let cases = [
        (
            FootprintSpec::Rectangle {
                length_m: 1.0,
                width_m: -1.0,
                offset_x_m: 0.0,
            },
            "footprint.width_m: must be finite and > 0 (got -1)",
        ),
        (
            FootprintSpec::Polygon {
                points_m: vec![[0.0, 0.0], [1.0, 0.0]],
            },
            "footprint.points_m: needs at least 3 points (got 2)",
        ),
        (
            FootprintSpec::Polygon {
                points_m: vec![[0.0, 0.0], [1.0, 0.0], [0.5, f64::NAN]],
            },
            "footprint.points_m[2][1]: must be finite (got NaN)",
        ),
        (
            FootprintSpec::Polygon {
                points_m: vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.2], [1.0, 1.0]],
            },
            "footprint.points_m: footprint polygon must be convex",
        ),
    ];
    for (spec, expected) in cases {
        assert_eq!(Footprint::new(spec).unwrap_err().to_string(), expected);
    }
}

// ---------------------------------------------------------------- properties

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn rotate(p: [f64; 2], angle: f64, shift: [f64; 2]) -> [f64; 2] {
        let (s, c) = angle.sin_cos();
        [
            c * p[0] - s * p[1] + shift[0],
            s * p[0] + c * p[1] + shift[1],
        ]
    }

    /// The arena with an obstacle of each kind, everything rotated by `angle`
    /// about the origin and then shifted by `shift`.
    fn scene(obstacle: [f64; 2], angle: f64, shift: [f64; 2]) -> World {
        let t = |p: [f64; 2]| rotate(p, angle, shift);
        let corners = [[0.0, 0.0], [20.0, 0.0], [20.0, 10.0], [0.0, 10.0]];
        let square = [[14.0, 2.0], [15.0, 2.0], [15.0, 3.0], [14.0, 3.0]];
        let l_shape = [
            [3.0, 7.0],
            [5.0, 7.0],
            [5.0, 8.0],
            [4.0, 8.0],
            [4.0, 9.0],
            [3.0, 9.0],
        ];
        World::new(
            WorldSpec::default()
                .with_wall(Wall::Polyline {
                    points_m: corners.iter().map(|p| t(*p)).collect(),
                    closed: true,
                })
                .with_obstacle(Obstacle::point(t(obstacle)))
                .with_obstacle(Obstacle::Circle {
                    center_m: t([16.0, 7.0]),
                    radius_m: 0.8,
                })
                .with_obstacle(Obstacle::Polygon {
                    points_m: square.iter().map(|p| t(*p)).collect(),
                })
                .with_obstacle(Obstacle::Polygon {
                    points_m: l_shape.iter().map(|p| t(*p)).collect(),
                }),
        )
        .unwrap()
    }

    fn rings() -> Vec<SonarRing> {
        let mut grazing = SonarRingSpec::thesis_front();
        for s in &mut grazing.sonars {
            s.grazing_limit_rad = Some(1.2);
        }
        vec![
            SonarRing::thesis_front(),
            SonarRing::thesis_wall_following(),
            SonarRing::new(grazing).unwrap(),
        ]
    }

    fn readings(world: &World, posture: Posture) -> Vec<SonarEcho> {
        let mut all = Vec::new();
        for mut ring in rings() {
            all.extend(read(&mut ring, world, posture));
        }
        all
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn ranges_are_finite_and_within_max_range(
            x in 0.5..19.5f64, y in 0.5..9.5f64, heading in -7.0..7.0f64,
            ox in 1.0..19.0f64, oy in 1.0..9.0f64, seed in any::<u64>(),
        ) {
            let world = scene([ox, oy], 0.0, [0.0, 0.0]);
            for r in readings(&world, Posture::new(x, y, heading)) {
                prop_assert!(r.range_m.is_finite());
                prop_assert!((0.0..=10.0).contains(&r.range_m), "{r:?}");
                prop_assert_eq!(r.no_echo, r.object.is_none());
                if r.no_echo {
                    prop_assert_eq!(r.range_m, 10.0);
                }
            }
            // With heavy noise too.
            let mut noisy = noisy_front(seed, 0.5);
            for r in read(&mut noisy, &world, Posture::new(x, y, heading)) {
                prop_assert!(r.range_m.is_finite());
                prop_assert!((0.0..=10.0).contains(&r.range_m), "{r:?}");
            }
        }

        #[test]
        fn rotating_world_and_robot_together_changes_nothing(
            x in 0.5..19.5f64, y in 0.5..9.5f64, heading in -3.2..3.2f64,
            ox in 1.0..19.0f64, oy in 1.0..9.0f64,
            angle in -3.2..3.2f64, sx in -50.0..50.0f64, sy in -50.0..50.0f64,
        ) {
            let world = scene([ox, oy], 0.0, [0.0, 0.0]);
            let moved = scene([ox, oy], angle, [sx, sy]);
            let p = rotate([x, y], angle, [sx, sy]);
            let a = readings(&world, Posture::new(x, y, heading));
            let b = readings(&moved, Posture::new(p[0], p[1], heading + angle));
            for (ra, rb) in a.iter().zip(&b) {
                prop_assert!((ra.range_m - rb.range_m).abs() <= 1e-9, "{ra:?} vs {rb:?}");
                prop_assert_eq!(ra.no_echo, rb.no_echo);
            }
            let body = Footprint::thesis_robot();
            let ca = world.clearance(&body, &Posture::new(x, y, heading));
            let cb = moved.clearance(&body, &Posture::new(p[0], p[1], heading + angle));
            prop_assert!((ca - cb).abs() <= 1e-9, "{ca} vs {cb}");
        }

        #[test]
        fn ring_matches_one_cast_ray_per_ray(
            x in 0.5..19.5f64, y in 0.5..9.5f64, heading in -3.2..3.2f64,
            discs in proptest::collection::vec((0.5..19.5f64, 0.5..9.5f64, 0.05..0.6f64), 0..60),
        ) {
            // Up to 64 shapes: the fan's candidate buffer (32) overflows in some
            // cases, so both the per-beam and the per-ray paths are exercised.
            let mut spec = arena();
            for (cx, cy, r) in &discs {
                spec = spec.with_obstacle(Obstacle::Circle { center_m: [*cx, *cy], radius_m: *r });
            }
            let world = World::new(spec).unwrap();
            let mut ring_spec = SonarRingSpec::thesis_front();
            for s in &mut ring_spec.sonars {
                s.grazing_limit_rad = Some(1.2);
                s.rays_per_beam = 11;
            }
            let mut ring = SonarRing::new(ring_spec.clone()).unwrap();
            let posture = Posture::new(x, y, heading);
            let out = read(&mut ring, &world, posture);
            for (sonar, reading) in ring_spec.sonars.iter().zip(&out) {
                let mut best = sonar.max_range_m;
                for off in sonar.ray_offsets_rad() {
                    let dir = unit(heading + sonar.mount_in_body.yaw_rad + off);
                    if let Some(hit) = world.cast_ray(Vec2::new(x, y), dir, sonar.max_range_m) {
                        let lost = hit.distance_m > 0.0 && -dir.dot(hit.normal) < 1.2f64.cos();
                        if !lost {
                            best = best.min(hit.distance_m);
                        }
                    }
                }
                prop_assert!((reading.range_m - best).abs() <= 1e-9, "{reading:?} vs {best}");
            }
        }

        #[test]
        fn clearance_is_zero_exactly_when_colliding(
            x in 0.0..20.0f64, y in 0.0..10.0f64, heading in -3.2..3.2f64,
            ox in 1.0..19.0f64, oy in 1.0..9.0f64,
        ) {
            let world = scene([ox, oy], 0.0, [0.0, 0.0]);
            let body = Footprint::thesis_robot();
            let p = Posture::new(x, y, heading);
            let c = world.clearance(&body, &p);
            prop_assert!(c >= 0.0 && c.is_finite());
            match world.collides(&body, &p) {
                Some(contact) => prop_assert!(c <= 1e-9 && contact.depth_m >= 0.0),
                None => prop_assert!(c >= -1e-9),
            }
        }
    }
}

// ---------------------------------------------------------------- no allocation per query

#[test]
fn queries_do_not_allocate() {
    let world = World::new(full_spec()).unwrap();
    let mut front = noisy_front(5, 0.01);
    let mut wall = SonarRing::thesis_wall_following();
    let mut grazing_spec = SonarRingSpec::thesis_front();
    for s in &mut grazing_spec.sonars {
        s.grazing_limit_rad = Some(1.0);
    }
    let mut grazing = SonarRing::new(grazing_spec).unwrap();
    let circle = Footprint::thesis_robot();
    let rect = Footprint::new(FootprintSpec::Rectangle {
        length_m: 0.8,
        width_m: 0.5,
        offset_x_m: 0.1,
    })
    .unwrap();
    let targets = world.spec().targets.clone();
    let mut out = [SonarEcho::default(); 6];
    let mut out3 = [SonarEcho::default(); 3];
    let postures: Vec<Posture> = (0..200)
        .map(|k| {
            let k = f64::from(k);
            Posture::new(1.0 + 0.09 * k, 1.0 + 0.04 * k, 0.37 * k)
        })
        .collect();
    let n = allocations_during(|| {
        for (k, p) in postures.iter().enumerate() {
            front.read(&world, p, &mut out).unwrap();
            grazing.read(&world, p, &mut out).unwrap();
            wall.read(&world, p, &mut out3).unwrap();
            let _ = world.cast_ray(Vec2::new(p.x_m, p.y_m), unit(p.heading_rad), 10.0);
            let _ = world.collides(&circle, p);
            let _ = world.clearance(&circle, p);
            let _ = world.nearest_object(&rect, p);
            let _ = world.check_start(&circle, p).is_ok();
            for t in &targets {
                let _ = t.position_at(0.01 * k as f64);
            }
        }
    });
    assert_eq!(n, 0, "{n} heap allocations during queries");
    // The counter does count.
    assert_eq!(
        allocations_during(|| {
            core::hint::black_box(vec![1u8; 10]);
        }),
        1
    );
}
