//! Time to sense one control tick in the thesis's set-up.
//!
//! The thesis's six 16-degree sonars at 8 rays each plus the three single-ray
//! wall-following sensors (51 rays) in a 20 m x 10 m arena (4 walls) with one
//! point obstacle. Budget: well under 2 us of the 5 us control tick.
//!
//! Run: `cargo bench -p braitenberg-sim --bench sensing`
//!
//! Log (2-core Intel Xeon VM shared with other builds, load average 3-4, so
//! treat these as upper bounds; criterion medians):
//!
//! | date       | change                                              | 51-ray tick |
//! |------------|-----------------------------------------------------|-------------|
//! | 2026-12-14 | per-ray `Bvh::find_best` with `BvhNode::cast_ray`   | ~3.5 us     |
//! | 2026-12-14 | same, node test = slab with precomputed 1/dir       | ~2.4 us     |
//! | 2026-12-14 | + one `Bvh::intersect_aabb` per beam (fan box)      | 1.35 us     |
//!
//! Same run as the last row: one ray through the BVH 69 ns (including a libm
//! `sincos`), footprint collision + clearance 291 ns.
#![allow(missing_docs)]

use core::hint::black_box;

use braitenberg_robot::Posture;
use braitenberg_sim::collision::Footprint;
use braitenberg_sim::geometry::{Vec2, unit};
use braitenberg_sim::sonar::{SonarEcho, SonarRing, SonarRingSpec};
use braitenberg_sim::world::{Obstacle, World, WorldSpec};
use criterion::{Criterion, criterion_group, criterion_main};

fn thesis_world() -> World {
    World::new(
        WorldSpec::rectangular_arena(20.0, 10.0, [0.0, 0.0])
            .with_obstacle(Obstacle::point([9.0, 5.5])),
    )
    .expect("valid world")
}

/// A few postures around the arena, some with the obstacle in a cone.
fn postures() -> Vec<Posture> {
    (0..16)
        .map(|k| {
            let k = f64::from(k);
            Posture::new(3.0 + 0.9 * k, 2.0 + 0.35 * k, 0.4 * k)
        })
        .collect()
}

/// `name`: one tick's sensing, the six-sonar `front` ring and the three `wall` sensors,
/// at the next of `postures` each iteration.
fn bench_tick(
    c: &mut Criterion,
    name: &str,
    world: &World,
    front: &mut SonarRing,
    wall: &mut SonarRing,
    postures: &[Posture],
) {
    let mut out_front = [SonarEcho::default(); 6];
    let mut out_wall = [SonarEcho::default(); 3];
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            let p = &postures[i % postures.len()];
            i += 1;
            front
                .read(world, black_box(p), &mut out_front)
                .expect("buffer fits");
            wall.read(world, black_box(p), &mut out_wall)
                .expect("buffer fits");
            black_box((&out_front, &out_wall));
        });
    });
}

fn sensing(c: &mut Criterion) {
    let world = thesis_world();
    let mut front = SonarRing::thesis_front();
    let mut wall = SonarRing::thesis_wall_following();
    assert_eq!(front.ray_count() + wall.ray_count(), 51);
    let postures = postures();
    bench_tick(
        c,
        "tick_sonars_51_rays",
        &world,
        &mut front,
        &mut wall,
        &postures,
    );

    let mut noisy_spec = SonarRingSpec::thesis_front();
    for s in &mut noisy_spec.sonars {
        s.noise_sigma_per_m = 0.01;
        s.grazing_limit_rad = Some(1.2);
    }
    let mut noisy = SonarRing::new(noisy_spec).expect("valid ring");
    bench_tick(
        c,
        "tick_sonars_51_rays_noise_grazing",
        &world,
        &mut noisy,
        &mut wall,
        &postures,
    );

    c.bench_function("cast_ray_single", |b| {
        let mut k = 0u32;
        b.iter(|| {
            k = k.wrapping_add(1);
            let dir = unit(f64::from(k % 628) * 0.01);
            black_box(world.cast_ray(black_box(Vec2::new(5.0, 5.0)), dir, 10.0))
        });
    });

    let body = Footprint::thesis_robot();
    let mut i = 0;
    c.bench_function("collides_and_clearance", |b| {
        b.iter(|| {
            let p = &postures[i % postures.len()];
            i += 1;
            black_box(world.collides(&body, black_box(p)));
            black_box(world.clearance(&body, black_box(p)))
        });
    });
}

criterion_group!(benches, sensing);
criterion_main!(benches);
