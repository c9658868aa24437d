//! Named membership-function shapes of the tools that write FCL and `.fis` files: fuzzylite's
//! term classes (`Triangle a b c`, written by fuzzylite's FCL exporter) and jFuzzyLogic's FCL
//! functions (`trian a b c`, `trape`, `gauss`, ...). One step of the readers: a shape name and
//! its numeric parameters in, the engine's shape (or the reason it has none) out.
//!
//! A shape is mapped only where the engine computes the same function; where the source tool
//! differs (even at one point of an input), the shape is refused with the reason.

// Exact comparisons are the point here: a shape is mapped only where it is the same function.
#![allow(clippy::float_cmp)]

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::membership::MembershipFunction as Mf;
use crate::seq::Seq;

/// Why a shape is not read: a syntax problem (wrong parameter count) or a shape the engine
/// cannot compute exactly.
#[derive(Debug)]
pub(crate) enum ShapeError {
    /// Expected, found.
    Syntax(String, String),
    /// The construct, and why it cannot be mapped.
    Unsupported(String, String),
}

/// Which tool's vocabulary a shape name belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Vocabulary {
    /// fuzzylite's term classes (`Triangle`, `Trapezoid`, ...).
    Fuzzylite,
    /// jFuzzyLogic's FCL functions (`trian`, `trape`, ...).
    JFuzzyLogic,
}

const JFL: [&str; 10] = [
    "trian",
    "trape",
    "gauss",
    "gauss2",
    "gbell",
    "sigm",
    "dsigm",
    "cosine",
    "singletons",
    "function",
];

const FUZZYLITE: [&str; 16] = [
    "Triangle",
    "Trapezoid",
    "Rectangle",
    "Ramp",
    "Gaussian",
    "GaussianProduct",
    "Bell",
    "Sigmoid",
    "SigmoidDifference",
    "SigmoidProduct",
    "SShape",
    "ZShape",
    "PiShape",
    "Discrete",
    "Constant",
    "Linear",
];

/// fuzzylite classes the engine has no shape for.
const FUZZYLITE_OTHER: [&str; 8] = [
    "Arc",
    "Binary",
    "Concave",
    "Cosine",
    "Function",
    "SemiEllipse",
    "Spike",
    "Aggregated",
];

/// The vocabulary a shape name belongs to (jFuzzyLogic's names case-insensitively, as its
/// lexer reads them; fuzzylite's class names case-insensitively too: they do not collide).
pub(crate) fn vocabulary(name: &str) -> Option<Vocabulary> {
    if JFL.iter().any(|k| k.eq_ignore_ascii_case(name)) {
        Some(Vocabulary::JFuzzyLogic)
    } else if FUZZYLITE
        .iter()
        .chain(FUZZYLITE_OTHER.iter())
        .any(|k| k.eq_ignore_ascii_case(name))
    {
        Some(Vocabulary::Fuzzylite)
    } else {
        None
    }
}

fn count(name: &str, p: &[f64], n: usize) -> Result<(), ShapeError> {
    if p.len() == n {
        Ok(())
    } else {
        Err(ShapeError::Syntax(
            format!("{n} parameters for {name}"),
            format!("{} parameters", p.len()),
        ))
    }
}

/// Why a term class is not read: the classes the engine reads.
pub(crate) const NOT_A_CLASS: &str = "not one of Triangle, Trapezoid, Rectangle, Ramp, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference, SigmoidProduct, SShape, ZShape, PiShape, Discrete, Constant, Linear";

/// The fuzzylite term classes the engine reads, as fuzzylite spells them.
pub(crate) fn is_class(class: &str) -> bool {
    FUZZYLITE.contains(&class)
}

/// How many parameters a fuzzylite term class takes before its optional height (`None` for
/// `Discrete` and `Linear`, which take any number).
pub(crate) fn arity(class: &str) -> Option<usize> {
    match class {
        "Triangle" | "Bell" => Some(3),
        "Trapezoid" | "GaussianProduct" | "SigmoidDifference" | "SigmoidProduct" | "PiShape" => {
            Some(4)
        }
        "Rectangle" | "Ramp" | "Gaussian" | "Sigmoid" | "SShape" | "ZShape" => Some(2),
        "Constant" => Some(1),
        _ => None,
    }
}

/// Whether a term of `class` with `n` parameters ends with fuzzylite's optional height: one
/// parameter past the class's [`arity`], or the odd last one of a `Discrete` point list.
pub(crate) fn has_height(class: &str, n: usize) -> bool {
    match arity(class) {
        Some(fixed) => n == fixed + 1,
        None => class == "Discrete" && n % 2 == 1,
    }
}

/// The first edge of an `SShape`, `ZShape` or `PiShape` that is a step (where fuzzylite steps at
/// the start, the engine at the midpoint): its two parameters and what they are.
pub(crate) fn step(class: &str, p: &[f64]) -> Option<(f64, f64, &'static str)> {
    let edges: &[(usize, usize, &'static str)] = match class {
        "SShape" | "ZShape" => &[(0, 1, "start >= end")],
        "PiShape" => &[
            (0, 1, "bottom-left >= top-left"),
            (2, 3, "top-right >= bottom-right"),
        ],
        _ => &[],
    };
    edges
        .iter()
        .find(|&&(a, b, _)| p[a].partial_cmp(&p[b]) != Some(core::cmp::Ordering::Less))
        .map(|&(a, b, what)| (p[a], p[b], what))
}

/// `true` if a point list has an `x` twice in a row (fuzzylite takes the last point there, the
/// engine the largest degree).
pub(crate) fn repeated_x<T: PartialEq>(points: &[(T, T)]) -> bool {
    points.windows(2).any(|w| w[0].0 == w[1].0)
}

/// The engine's shape of a fuzzylite term class, with parameters in fuzzylite's order that are
/// checked already: as many as [`arity`] says (no height), no [`step`], `Discrete`'s as `x y`
/// pairs. `Linear` keeps its coefficients as given.
pub(crate) fn shape(class: &str, p: Vec<f64>) -> Mf<'static, f64> {
    match class {
        "Triangle" => Mf::Triangle {
            left: p[0],
            peak: p[1],
            right: p[2],
        },
        "Trapezoid" => Mf::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        "Rectangle" => Mf::Rectangle {
            start: p[0],
            end: p[1],
        },
        "Ramp" => Mf::Ramp {
            start: p[0],
            end: p[1],
        },
        "Gaussian" => Mf::Gaussian {
            mean: p[0],
            sigma: p[1],
        },
        "GaussianProduct" => Mf::Gaussian2 {
            mean1: p[0],
            sigma1: p[1],
            mean2: p[2],
            sigma2: p[3],
        },
        "Bell" => Mf::Bell {
            center: p[0],
            width: p[1],
            slope: p[2],
        },
        "Sigmoid" => Mf::Sigmoid {
            center: p[0],
            slope: p[1],
        },
        "SigmoidDifference" => Mf::SigmoidDifference {
            center1: p[0],
            slope1: p[1],
            slope2: p[2],
            center2: p[3],
        },
        "SigmoidProduct" => Mf::SigmoidProduct {
            center1: p[0],
            slope1: p[1],
            slope2: p[2],
            center2: p[3],
        },
        "SShape" => Mf::SShape {
            start: p[0],
            end: p[1],
        },
        "ZShape" => Mf::ZShape {
            start: p[0],
            end: p[1],
        },
        "PiShape" => Mf::PiShape {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        "Constant" => Mf::Constant { value: p[0] },
        "Discrete" => Mf::PiecewiseLinear {
            points: Seq::Owned(p.chunks(2).map(|c| (c[0], c[1])).collect()),
        },
        _ => Mf::Linear {
            coefficients: Seq::Owned(p),
        },
    }
}

/// A fuzzylite term class with its parameters (fuzzylite's order; an extra last parameter is
/// the height, of which only 1 is accepted). `Linear` keeps its coefficients as given (the
/// caller completes a missing constant term once the inputs are known).
pub(crate) fn fuzzylite(class: &str, params: &[f64]) -> Result<Mf<'static, f64>, ShapeError> {
    let Some(canon) = FUZZYLITE.iter().find(|k| k.eq_ignore_ascii_case(class)) else {
        return Err(ShapeError::Unsupported(
            format!("term class `{class}`"),
            String::from(NOT_A_CLASS),
        ));
    };
    let mut p: Vec<f64> = params.to_vec();
    let height = |h: f64| {
        if h == 1.0 {
            Ok(())
        } else {
            Err(ShapeError::Unsupported(
                format!("height {h} of a {canon} term"),
                String::from("the engine's terms have height 1"),
            ))
        }
    };
    if has_height(canon, p.len())
        && let Some(h) = p.pop()
    {
        height(h)?;
    }
    if let Some(fixed) = arity(canon) {
        count(canon, &p, fixed)?;
    }
    if let Some((a, b, _)) = step(canon, &p) {
        return Err(ShapeError::Unsupported(
            format!("{canon} with a step ({a} >= {b})"),
            String::from("fuzzylite steps at the start, the engine at the midpoint"),
        ));
    }
    let m = shape(canon, p);
    if let Mf::PiecewiseLinear { points } = &m
        && repeated_x(points)
    {
        return Err(ShapeError::Unsupported(
            String::from("a point list with a repeated x"),
            String::from(
                "fuzzylite takes the last point at a repeated x, the engine the largest degree",
            ),
        ));
    }
    Ok(m)
}

/// A jFuzzyLogic FCL function with its parameters (jFuzzyLogic's order). `input` says whether
/// the term belongs to an input, where single points matter (an output's sets are integrated,
/// so a difference at one point does not change the defuzzified value).
pub(crate) fn jfuzzylogic(
    name: &str,
    params: &[f64],
    input: bool,
) -> Result<Mf<'static, f64>, ShapeError> {
    let lower = name.to_ascii_lowercase();
    let p = params;
    // The fuzzylite class of the same shape, and where fuzzylite's order takes each parameter.
    let (class, order): (&str, &[usize]) = match lower.as_str() {
        // jFuzzyLogic: 1 at the peak first, then 0 outside [min, max], then the two slopes: the
        // engine's triangle, also with a vertical edge.
        "trian" => ("Triangle", &[0, 1, 2]),
        "trape" => ("Trapezoid", &[0, 1, 2, 3]),
        "gauss" => ("Gaussian", &[0, 1]),
        "gauss2" => ("GaussianProduct", &[0, 1, 2, 3]),
        // `gbell a b mean`: 1 / (1 + |(x - mean) / a|^(2b)).
        "gbell" => ("Bell", &[2, 0, 1]),
        // `sigm gain center`: 1 / (1 + exp(-gain (x - center))).
        "sigm" => ("Sigmoid", &[1, 0]),
        // `dsigm gain1 center1 gain2 center2`.
        "dsigm" => ("SigmoidDifference", &[1, 0, 2, 3]),
        "singletons" => {
            return if p.len() == 2 && p[1] == 1.0 {
                Ok(Mf::Singleton { value: p[0] })
            } else {
                Err(ShapeError::Unsupported(
                    String::from("`singletons` with several points or a degree other than 1"),
                    String::from("the engine's singleton is one point of degree 1"),
                ))
            };
        }
        "cosine" => {
            return Err(ShapeError::Unsupported(
                String::from("membership function `cosine`"),
                String::from("the engine has no cosine shape"),
            ));
        }
        _ => {
            return Err(ShapeError::Unsupported(
                format!("membership function `{name}`"),
                String::from("the engine has no shape defined by a formula"),
            ));
        }
    };
    count(&lower, p, order.len())?;
    match lower.as_str() {
        // jFuzzyLogic's trapezoid gives 0 at x <= a and x >= d before it gives 1 on [b, c]:
        // with a vertical edge (a == b or c == d) the edge point has degree 0, the engine's 1.
        "trape" if input && (p[0] == p[1] || p[2] == p[3]) => {
            return Err(ShapeError::Unsupported(
                format!("trape {} {} {} {} of an input", p[0], p[1], p[2], p[3]),
                String::from(
                    "with a vertical edge (a == b or c == d) jFuzzyLogic gives degree 0 at the edge, the engine 1; write the edge as a point list",
                ),
            ));
        }
        "gauss2" if p[0] > p[2] => {
            return Err(ShapeError::Unsupported(
                String::from("gauss2 with mean1 > mean2"),
                String::from("jFuzzyLogic refuses it"),
            ));
        }
        "dsigm" => {
            // jFuzzyLogic: max(s1 - s2, 0); the engine: |s1 - s2|. They agree where s1 >= s2
            // everywhere: equal gains, the second sigmoid shifted the way the gain points.
            let (a1, c1, a2, c2) = (p[0], p[1], p[2], p[3]);
            let ordered = a1 == a2 && ((a1 >= 0.0 && c1 <= c2) || (a1 <= 0.0 && c1 >= c2));
            if !ordered {
                return Err(ShapeError::Unsupported(
                    format!("dsigm {a1} {c1} {a2} {c2}"),
                    String::from(
                        "jFuzzyLogic clips the difference of the sigmoids at 0, the engine takes its absolute value; they agree only for equal gains with the second sigmoid behind the first",
                    ),
                ));
            }
        }
        _ => {}
    }
    Ok(shape(class, in_order(p, order)))
}

/// The parameters at the indices of `order`, in that order.
pub(crate) fn in_order(p: &[f64], order: &[usize]) -> Vec<f64> {
    order.iter().map(|&i| p[i]).collect()
}

/// The error for a shape name the engine has no shape for, whatever its parameters (checked
/// before the parameters, which may not even be numbers: fuzzylite's `Function` has a formula).
pub(crate) fn refused(name: &str) -> Option<ShapeError> {
    if FUZZYLITE_OTHER.iter().any(|k| k.eq_ignore_ascii_case(name))
        && !name.eq_ignore_ascii_case("cosine")
    {
        return Some(ShapeError::Unsupported(
            format!("term class `{name}`"),
            String::from("the engine has no such shape"),
        ));
    }
    if name.eq_ignore_ascii_case("cosine") || name.eq_ignore_ascii_case("function") {
        return jfuzzylogic(name, &[], false).err();
    }
    None
}

/// A shape read in `f64` as the definition's number type.
pub(crate) fn cast<R: crate::real::Real>(m: &Mf<'static, f64>) -> Mf<'static, R> {
    m.map(R::from_f64)
}
