//! The control loop of the thesis robot (`scenarios/emotions.toml`): six 16-degree sonars at
//! 8 rays each and three wall sensors, fuzzy avoid-obstacle, move-to-goal and wall
//! following, wander, head-on (built into the adder), the emotion gainer, 4WS kinematics
//! and torques, in the 20 m x 20 m thesis arena with a point obstacle.
//!
//! - `tick/simulation_step`: one full tick (sense, behave, gain, coordinate, steer, drive,
//!   collision and goal checks), recording off.
//! - `tick/simulation_step_cut_hard_turns`: the same with wall following on the fuzzy crate's
//!   table 3-3 system as it is (`hard_turns = "cut"`), the baseline of the default
//!   (`"whole"`).
//! - `tick/control_stack`: behaviours + gains + coordination + steering alone.
//! - `run/thesis_150s`: a 150 s run at 10 ms (15 000 ticks) with full recording.
//! - `batch/8x150s/{1,2}_threads`: eight such runs on 1 and 2 threads.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::Path;

use braitenberg_sim::batch;
use braitenberg_sim::behaviors::{BehaviorSpec, HardTurns};
use braitenberg_sim::control::TickEvents;
use braitenberg_sim::scenario::Scenario;
use braitenberg_sim::simulation::Simulation;
use braitenberg_sim::{Perception, SonarReading};
use criterion::measurement::WallTime;
use criterion::{BatchSize, BenchmarkGroup, Criterion, criterion_group, criterion_main};

fn thesis() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/emotions.toml");
    Scenario::load(path).expect("scenario")
}

/// `control_stack`: the control stack of `sim` alone (what runs on the robot's computer),
/// ticking on `perception` with its clock advanced by its `dt_s` every tick.
fn bench_control_stack(
    g: &mut BenchmarkGroup<'_, WallTime>,
    mut sim: Simulation,
    perception: Perception<'_>,
) {
    let mut t = 0.0;
    g.bench_function("control_stack", |b| {
        b.iter(|| {
            t += perception.dt_s;
            let p = Perception {
                t_s: t,
                ..perception
            };
            black_box(
                sim.control_mut()
                    .tick(p, TickEvents::default())
                    .drive_command,
            )
        });
    });
}

fn tick(c: &mut Criterion) {
    let mut g = c.benchmark_group("tick");
    let mut sim = thesis().build().expect("build");
    sim.set_record(false);
    g.bench_function("simulation_step", |b| {
        b.iter(|| black_box(sim.step().expect("step")));
    });
    let mut cut = thesis();
    for b in &mut cut.behaviors {
        if let BehaviorSpec::WallFollowing(w) = b {
            w.hard_turns = Some(HardTurns::Cut);
        }
    }
    let mut sim = cut.build().expect("build");
    sim.set_record(false);
    g.bench_function("simulation_step_cut_hard_turns", |b| {
        b.iter(|| black_box(sim.step().expect("step")));
    });

    // The control stack alone, on a fixed perception (what runs on the robot's computer).
    let sim = thesis().build().expect("build");
    let obstacle: Vec<SonarReading> = sim.obstacle_readings().to_vec();
    let wall: Vec<SonarReading> = sim.wall_readings().to_vec();
    let posture = sim.posture();
    let perception = Perception {
        t_s: 0.0,
        dt_s: 0.01,
        posture,
        speed_mps: 0.5,
        obstacle_sonars: &obstacle,
        obstacle_mounts: &[],
        wall_sonars: &wall,
        wall_mounts: &[],
        goal: Some(braitenberg_sim::GoalView::from_posture(
            &posture,
            [10.0, 10.0],
        )),
        nearest_obstacle_body_m: None,
        previous_steer_rad: 0.0,
    };
    bench_control_stack(&mut g, thesis().build().expect("build"), perception);
    g.finish();
}

/// The navigation preset in a BARN-style world: one simulator tick (541-beam lidar scan at
/// 20 Hz, the free-direction choice every tick, the 4WS drive) and the control stack alone on
/// a fixed scan (what the robot's computer pays a tick).
fn navigation(c: &mut Criterion) {
    use braitenberg_sim::nav::{self, Family, NavParams};
    let mut g = c.benchmark_group("navigate");
    let preset =
        Scenario::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/navigate.toml"))
            .expect("scenario");
    let params = NavParams::default();
    let world = nav::generate(Family::Barn, 7, &params).expect("world");
    let scenario = nav::scenario_for(&preset, &world, &params);
    let mut sim = scenario.build().expect("build");
    sim.set_record(false);
    // Into the obstacle field: 2 s of driving.
    for _ in 0..100 {
        sim.step().expect("step");
    }
    let scan: Vec<SonarReading> = sim.obstacle_readings().to_vec();
    let mounts = sim.obstacle_mounts().to_vec();
    let posture = sim.posture();
    g.bench_function("simulation_step", |b| {
        b.iter(|| {
            if sim.ended().is_some() {
                // The run reached the goal: start it again (rare: ~600 ticks a run).
                sim = scenario.build().expect("build");
                sim.set_record(false);
            }
            black_box(sim.step().expect("step"))
        });
    });
    let perception = Perception {
        t_s: 0.0,
        dt_s: 0.02,
        posture,
        speed_mps: 0.5,
        obstacle_sonars: &scan,
        obstacle_mounts: &mounts,
        wall_sonars: &[],
        wall_mounts: &[],
        goal: Some(braitenberg_sim::GoalView::from_posture(
            &posture,
            world.goal_m,
        )),
        nearest_obstacle_body_m: None,
        previous_steer_rad: 0.0,
    };
    bench_control_stack(&mut g, scenario.build().expect("build"), perception);
    g.finish();
}

fn run(c: &mut Criterion) {
    let mut g = c.benchmark_group("run");
    g.sample_size(20);
    let s = thesis();
    g.bench_function("thesis_150s", |b| {
        b.iter_batched(
            || s.build().expect("build"),
            |mut sim| {
                sim.run().expect("run");
                black_box(sim.recording().len())
            },
            BatchSize::PerIteration,
        );
    });
    g.finish();
}

fn batch_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("batch");
    g.sample_size(10);
    let list: Vec<Scenario> = (0..8)
        .map(|seed| {
            let mut s = thesis();
            s.seed = seed;
            s
        })
        .collect();
    for threads in [1, 2] {
        g.bench_function(format!("8x150s/{threads}_threads"), |b| {
            b.iter(|| black_box(batch::run_all_on(threads, &list).expect("pool").len()));
        });
    }
    g.finish();
}

criterion_group!(benches, tick, navigation, run, batch_runs);
criterion_main!(benches);
