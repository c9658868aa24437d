//! The engine's outputs pinned to the bit: every thesis system (f64 and f32), and obstacle
//! avoidance under the product implication, the bisector and a negated antecedent, evaluated
//! over 60 000 rows (uniform over each universe and a tenth beyond it, and rows made of the
//! terms' own vertices), the outputs and firing strengths hashed. An optimisation of the hot
//! path must leave every hash as it is; a change that means to alter results updates them here
//! and says why.

use braitenberg_fuzzy::{
    Defuzzifier, FuzzySystem, MembershipFunction as Mf, Node, Real, Scratch, TNorm, thesis,
};

/// FNV-1a over 64-bit words.
fn fnv(h: &mut u64, word: u64) {
    for b in word.to_le_bytes() {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x0100_0000_01b3);
    }
}

/// Row `r`'s value of input `i`: a vertex of one of its terms every third row, else uniform
/// over the universe widened by a tenth on each side.
fn rows<T: Real>(system: &FuzzySystem<'static, T>, n: usize) -> Vec<T> {
    let mut lcg: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        lcg = lcg
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (lcg >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut out = Vec::with_capacity(n * system.inputs().len());
    for r in 0..n {
        for var in system.inputs() {
            let (lo, hi) = (var.universe.min.to_f64(), var.universe.max.to_f64());
            let vertices: Vec<f64> = var
                .terms
                .iter()
                .flat_map(|t| match t.membership {
                    Mf::Triangle { left, peak, right } => vec![left, peak, right],
                    Mf::Trapezoid { a, b, c, d } => vec![a, b, c, d],
                    Mf::Ramp { start, end } | Mf::Rectangle { start, end } => vec![start, end],
                    _ => vec![],
                })
                .map(Real::to_f64)
                .filter(|x| x.is_finite())
                .collect();
            let u = next();
            let x = if r % 3 == 0 && !vertices.is_empty() {
                vertices[(u * vertices.len() as f64) as usize % vertices.len()]
            } else {
                lo - 0.1 * (hi - lo) + u * 1.2 * (hi - lo)
            };
            out.push(T::from_f64(x));
        }
    }
    out
}

fn hash<T: Real>(system: &FuzzySystem<'static, T>) -> u64 {
    let ni = system.inputs().len();
    let inputs = rows(system, 60_000);
    let mut scratch = Scratch::new(system);
    let mut out = vec![T::ZERO; system.outputs().len()];
    let mut h = 0xcbf2_9ce4_8422_2325;
    for row in inputs.chunks(ni) {
        match system.evaluate(row, &mut scratch, &mut out) {
            Ok(()) => out.iter().for_each(|y| fnv(&mut h, y.to_f64().to_bits())),
            Err(_) => fnv(&mut h, 1),
        }
        for w in system.firing_strengths(&scratch) {
            fnv(&mut h, w.to_f64().to_bits());
        }
    }
    h
}

fn variant(
    f: impl Fn(&mut braitenberg_fuzzy::Definition<'static, f64>),
) -> FuzzySystem<'static, f64> {
    let mut def = thesis::obstacle_avoidance::<f64>()
        .unwrap()
        .definition()
        .clone();
    f(&mut def);
    FuzzySystem::new(def).unwrap()
}

#[test]
fn outputs_are_pinned_to_the_bit() {
    let mut got = vec![
        (
            "obstacle_avoidance f64",
            hash(&thesis::obstacle_avoidance::<f64>().unwrap()),
        ),
        (
            "move_to_goal f64",
            hash(&thesis::move_to_goal::<f64>().unwrap()),
        ),
        (
            "move_to_goal_clear_ahead f64",
            hash(&thesis::move_to_goal_clear_ahead::<f64>().unwrap()),
        ),
        (
            "wall_following f64",
            hash(&thesis::wall_following::<f64>().unwrap()),
        ),
        (
            "two_sensor_example f64",
            hash(&thesis::two_sensor_example::<f64>().unwrap()),
        ),
        (
            "obstacle_avoidance f32",
            hash(&thesis::obstacle_avoidance::<f32>().unwrap()),
        ),
        (
            "wall_following f32",
            hash(&thesis::wall_following::<f32>().unwrap()),
        ),
    ];
    got.push((
        "obstacle_avoidance product",
        hash(&variant(|d| {
            d.operators.implication = TNorm::AlgebraicProduct;
        })),
    ));
    got.push((
        "obstacle_avoidance bisector",
        hash(&variant(|d| {
            let mut outs = d.outputs.to_vec();
            outs[0].defuzzifier = Defuzzifier::Bisector;
            d.outputs = outs.into();
        })),
    ));
    got.push((
        "obstacle_avoidance negated",
        hash(&variant(|d| {
            let mut rules = d.rules.to_vec();
            let mut nodes = rules[0].antecedent.to_vec();
            nodes.insert(1, Node::Not);
            rules[0].antecedent = nodes.into();
            d.rules = rules.into();
        })),
    ));
    let expected: [(&str, u64); 10] = [
        ("obstacle_avoidance f64", 0xdc8e2bb72928911b),
        ("move_to_goal f64", 0xe2e6f2c40086f179),
        ("move_to_goal_clear_ahead f64", 0x38586db220cc5077),
        ("wall_following f64", 0x2a37072380a9ee79),
        ("two_sensor_example f64", 0x0852e72d5d715642),
        ("obstacle_avoidance f32", 0x5ab8cf5850660a69),
        ("wall_following f32", 0x852c07abfb95c16f),
        ("obstacle_avoidance product", 0xd0b67a07ca913d70),
        ("obstacle_avoidance bisector", 0xed4a9d63828d468e),
        ("obstacle_avoidance negated", 0xca770c99522300e5),
    ];
    let printed: Vec<String> = got
        .iter()
        .map(|(n, h)| format!("(\"{n}\", {h:#018x}),"))
        .collect();
    assert_eq!(got, expected, "now:\n{}", printed.join("\n"));
}
