//! Evaluates a system many times, for profilers: `profile_loop [N] [SYSTEM]`.
//!
//! `SYSTEM` is one of the benchmark's cases (`benches/fuzzy_engine.rs`, same inputs): `avoid`
//! (the default; obstacle avoidance with its third sonar swept over [1, 2) m), `avoid_bench`
//! (the bench's fixed input), `avoid_uniform` (every sonar drawn uniformly from [0, 10] m, as
//! the Python bench script does), `avoid32` (that in f32 on a `FixedScratch`), `far` (all sonars
//! clear), `goal`, `clear`, `wall`, `two`, `dense`
//! (4 inputs, 7 terms, 2401 rules; third input swept). Instructions per evaluation: run with
//! `N` and with `0` under callgrind and divide the difference by `N`.
#![allow(clippy::print_stdout, clippy::unwrap_used)]
use braitenberg_fuzzy::{
    FixedScratch, FuzzySystem, MembershipFunction as Mf, Scratch, SystemBuilder, thesis,
};

/// The benchmark's 4-input, 7-term, 2401-rule system.
fn dense() -> FuzzySystem<'static, f64> {
    let names = ["nb", "nm", "ns", "ze", "ps", "pm", "pb"];
    let tri = |i: usize| {
        let p = -1.0 + i as f64 / 3.0;
        Mf::Triangle {
            left: p - 1.0 / 3.0,
            peak: p,
            right: p + 1.0 / 3.0,
        }
    };
    let mut b = SystemBuilder::<f64>::new("dense_2401");
    for v in ["a", "b", "c", "d"] {
        let mut var = b.input(v, -1.0, 1.0);
        for (i, n) in names.iter().enumerate() {
            var = var.term(n, tri(i)).unwrap();
        }
    }
    let mut out = b.output("u", -1.0, 1.0);
    for (i, n) in names.iter().enumerate() {
        out = out.term(n, tri(i)).unwrap();
    }
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                for l in 0..7 {
                    let o = (i + j + k + l + 2) / 4;
                    b.rule(&format!(
                        "if a is {} and b is {} and c is {} and d is {} then u is {}",
                        names[i], names[j], names[k], names[l], names[o]
                    ))
                    .unwrap();
                }
            }
        }
    }
    b.build().unwrap()
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let which = std::env::args().nth(2).unwrap_or_else(|| "avoid".into());
    if which == "avoid32" {
        // The bench's f32 case: the bench input on a `FixedScratch`.
        let system = thesis::obstacle_avoidance::<f32>().unwrap();
        let mut scratch = FixedScratch::<f32, 96, 32, 8, 1>::new();
        let (mut out, mut acc) = ([0.0f32], 0.0f32);
        for _ in 0..n {
            let inputs = [6.0, 2.0, 1.6, 4.5, 9.0, 10.0];
            system
                .evaluate(core::hint::black_box(&inputs), &mut scratch, &mut out)
                .unwrap();
            acc += out[0];
        }
        println!("{acc}");
        return;
    }
    let system = match which.as_str() {
        "dense" => dense(),
        "goal" => thesis::move_to_goal::<f64>().unwrap(),
        "clear" => thesis::move_to_goal_clear_ahead::<f64>().unwrap(),
        "wall" => thesis::wall_following::<f64>().unwrap(),
        "two" => thesis::two_sensor_example::<f64>().unwrap(),
        "avoid" | "avoid_bench" | "far" | "avoid_uniform" => {
            thesis::obstacle_avoidance::<f64>().unwrap()
        }
        other => panic!("unknown system {other:?}"),
    };
    let mut scratch = Scratch::new(&system);
    let mut out = vec![0.0; system.outputs().len()];
    let mut acc = 0.0;
    let mut lcg: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = move |hi: f64| {
        lcg = lcg
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        hi * ((lcg >> 11) as f64 / (1u64 << 53) as f64)
    };
    for i in 0..n {
        let x = 1.0 + (i % 100) as f64 * 0.01;
        let swept: [f64; 6];
        let inputs: &[f64] = match which.as_str() {
            "dense" => {
                swept = [0.1, -0.45, x - 1.7, 0.8, 0.0, 0.0];
                &swept[..4]
            }
            "far" => {
                swept = [10.0, 10.0, 9.0 + x * 0.1, 10.0, 10.0, 10.0];
                &swept
            }
            "avoid" => {
                swept = [6.0, 2.0, x, 4.5, 9.0, 10.0];
                &swept
            }
            "avoid_bench" => &[6.0, 2.0, 1.6, 4.5, 9.0, 10.0],
            "avoid_uniform" => {
                swept = core::array::from_fn(|_| uniform(10.0));
                &swept
            }
            "goal" => &[3.0, 0.2],
            "clear" => &[3.0, 0.7],
            "wall" => &[2.4, 1.3, 2.6],
            _ => &[8.0, 20.0],
        };
        system
            .evaluate(core::hint::black_box(inputs), &mut scratch, &mut out)
            .unwrap();
        acc += out[0];
    }
    println!("{acc}");
}
