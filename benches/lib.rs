//! Benchmark-only package; the benchmarks are the `[[bench]]` targets beside this file, and
//! this library holds what they share with the profiling example (`examples/profile_varied.rs`).

use braitenberg_fuzzy::{FuzzySystem, InputVariable, MembershipFunction as Mf};

/// Where input `var`'s terms change: from its smallest finite term vertex to its largest,
/// widened by a quarter of that span on each side and kept inside the universe. (Uniform over
/// the whole universe would put most rows where every term is flat: sonar ranges of 6-10 m
/// with "far" at 1, goal bearings beyond +-0.3 rad.)
fn active_span(var: &InputVariable<'static, f64>) -> (f64, f64) {
    let vertices = var.terms.iter().flat_map(|t| match t.membership {
        Mf::Triangle { left, peak, right } => vec![left, peak, right],
        Mf::Trapezoid { a, b, c, d } => vec![a, b, c, d],
        _ => vec![],
    });
    let (lo, hi) = vertices
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let margin = 0.25 * (hi - lo);
    (
        (lo - margin).max(var.universe.min),
        (hi + margin).min(var.universe.max),
    )
}

/// The rows of the `varied_inputs` bench (`fuzzy_engine.rs`): `n` rows of one value per input,
/// each drawn uniformly from its input's [`active_span`] with a fixed LCG (the same table on
/// every run and machine).
#[must_use]
pub fn varied_rows(system: &FuzzySystem<'static, f64>, n: usize) -> Vec<f64> {
    let mut lcg: u64 = 0x2545_f491_4f6c_dd1d;
    let spans: Vec<(f64, f64)> = system.inputs().iter().map(active_span).collect();
    let mut rows = Vec::with_capacity(n * spans.len());
    for _ in 0..n {
        for &(lo, hi) in &spans {
            lcg = lcg
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (lcg >> 11) as f64 / (1u64 << 53) as f64;
            rows.push(lo + u * (hi - lo));
        }
    }
    rows
}
