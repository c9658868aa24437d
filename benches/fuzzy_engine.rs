//! Latency of one fuzzy evaluation: each thesis system, and a dense 4-input, 7-term, 2401-rule
//! system; a 100 000-row batch on one thread and on every core. Run with `cargo bench -p braitenberg-benches --bench fuzzy_engine`; results are
//! logged in benches/README.md.
#![allow(missing_docs, clippy::unwrap_used)]

use braitenberg_benches::varied_rows;
use braitenberg_fuzzy::{
    FixedScratch, FuzzySystem, MembershipFunction as Mf, Scratch, SystemBuilder, thesis,
};
use core::hint::black_box;
use criterion::{Criterion, criterion_group, criterion_main};

/// The `i`-th of seven triangles peaking 1/3 apart over `[-1, 1]`.
fn triangle(i: usize) -> Mf<'static, f64> {
    let p = -1.0 + i as f64 / 3.0;
    Mf::Triangle {
        left: p - 1.0 / 3.0,
        peak: p,
        right: p + 1.0 / 3.0,
    }
}

/// 4 inputs x 7 triangles over [-1, 1], every combination a rule (7^4 = 2401), one output
/// with 7 terms; the consequent is the rounded mean of the term indices.
fn dense_2401() -> FuzzySystem<'static, f64> {
    let names = ["nb", "nm", "ns", "ze", "ps", "pm", "pb"];
    let mut b = SystemBuilder::<f64>::new("dense_2401");
    for v in ["a", "b", "c", "d"] {
        let mut var = b.input(v, -1.0, 1.0);
        for (i, n) in names.iter().enumerate() {
            var = var.term(n, triangle(i)).unwrap();
        }
    }
    let mut out = b.output("u", -1.0, 1.0);
    for (i, n) in names.iter().enumerate() {
        out = out.term(n, triangle(i)).unwrap();
    }
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                for l in 0..7 {
                    let o = (i + j + k + l + 2) / 4;
                    let text = format!(
                        "if a is {} and b is {} and c is {} and d is {} then u is {}",
                        names[i], names[j], names[k], names[l], names[o]
                    );
                    b.rule(&text).unwrap();
                }
            }
        }
    }
    b.build().unwrap()
}

fn bench_system(
    c: &mut Criterion,
    label: &str,
    system: &FuzzySystem<'static, f64>,
    inputs: &[f64],
) {
    let mut scratch = Scratch::new(system);
    let mut out = vec![0.0; system.outputs().len()];
    c.bench_function(label, |b| {
        b.iter(|| {
            system
                .evaluate(black_box(inputs), &mut scratch, &mut out)
                .unwrap();
            black_box(out[0])
        });
    });
}

fn thesis_systems(c: &mut Criterion) {
    // A situation with several rules firing partially: obstacle ahead-left.
    let avoid = thesis::obstacle_avoidance::<f64>().unwrap();
    bench_system(
        c,
        "obstacle_avoidance_f64",
        &avoid,
        &[6.0, 2.0, 1.6, 4.5, 9.0, 10.0],
    );
    let avoid32 = thesis::obstacle_avoidance::<f32>().unwrap();
    let mut s32 = FixedScratch::<f32, 96, 32, 8, 1>::new();
    let mut o32 = [0.0f32];
    c.bench_function("obstacle_avoidance_f32_fixed", |b| {
        b.iter(|| {
            avoid32
                .evaluate(
                    black_box(&[6.0, 2.0, 1.6, 4.5, 9.0, 10.0]),
                    &mut s32,
                    &mut o32,
                )
                .unwrap();
            black_box(o32[0])
        });
    });
    bench_system(
        c,
        "move_to_goal_f64",
        &thesis::move_to_goal::<f64>().unwrap(),
        &[3.0, 0.2],
    );
    bench_system(
        c,
        "move_to_goal_clear_ahead_f64",
        &thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
        &[3.0, 0.7],
    );
    bench_system(
        c,
        "wall_following_f64",
        &thesis::wall_following::<f64>().unwrap(),
        &[2.4, 1.3, 2.6],
    );
    bench_system(
        c,
        "two_sensor_example_f64",
        &thesis::two_sensor_example::<f64>().unwrap(),
        &[8.0, 20.0],
    );
}

/// One call per row on inputs that change every call, as a control loop's sonars and goal
/// bearing do: 20 000 rows per system (see [`varied_rows`]), taken in turn, so the branch
/// predictor cannot learn them as it learns the fixed inputs of [`thesis_systems`]. The
/// figure is the time of one call. `python3 benches/compare.py BASE_REV` runs it against an
/// older commit in the same run.
fn varied_inputs(c: &mut Criterion) {
    const ROWS: usize = 20_000;
    let mut group = c.benchmark_group("varied_inputs");
    for (label, system) in [
        (
            "obstacle_avoidance_f64",
            thesis::obstacle_avoidance::<f64>().unwrap(),
        ),
        ("move_to_goal_f64", thesis::move_to_goal::<f64>().unwrap()),
        (
            "wall_following_f64",
            thesis::wall_following::<f64>().unwrap(),
        ),
    ] {
        let ni = system.inputs().len();
        let rows = varied_rows(&system, ROWS);
        let mut scratch = Scratch::new(&system);
        let mut out = vec![0.0; system.outputs().len()];
        let mut i = 0usize;
        group.bench_function(label, |b| {
            b.iter(|| {
                i = if i + 1 == ROWS { 0 } else { i + 1 };
                system
                    .evaluate(black_box(&rows[i * ni..][..ni]), &mut scratch, &mut out)
                    .unwrap();
                black_box(out[0])
            });
        });
    }
    group.finish();
}

fn dense(c: &mut Criterion) {
    let system = dense_2401();
    bench_system(c, "dense_2401_rules_f64", &system, &[0.1, -0.45, 0.3, 0.8]);
}

/// 100 000 rows of obstacle avoidance (sonar ranges spread over [0.2, 10] m) in one call, on
/// one thread and on every core: the batch path of the Python module's `evaluate_array`.
fn batch(c: &mut Criterion) {
    let system = thesis::obstacle_avoidance::<f64>().unwrap();
    let rows = 100_000;
    let inputs: Vec<f64> = (0..rows * 6)
        .map(|i| 0.2 + 9.8 * (((i * 7919) % 10007) as f64 / 10007.0))
        .collect();
    let mut out = vec![0.0; rows];
    let mut scratch = Scratch::new(&system);
    let mut group = c.benchmark_group("batch_100k_obstacle_avoidance");
    group.sample_size(20);
    for (label, threads) in [("1_thread", 1), ("all_cores", 0)] {
        group.bench_function(label, |b| {
            b.iter(|| {
                system
                    .evaluate_rows_parallel(black_box(&inputs), &mut scratch, &mut out, threads)
                    .unwrap();
                black_box(out[rows - 1])
            });
        });
    }
    group.finish();
}

criterion_group!(benches, thesis_systems, varied_inputs, dense, batch);
criterion_main!(benches);
