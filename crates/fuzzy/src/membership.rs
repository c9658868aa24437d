//! Membership functions: the shapes of fuzzy sets, and the Sugeno consequents.
//!
//! Every shape that MATLAB's Fuzzy Logic Toolbox has is computed exactly as its `*mf.m`
//! function does (same branches, same tie rules), so `.fis` systems give the same degrees:
//!
//! | variant | MATLAB | parameters (MATLAB order) |
//! |---|---|---|
//! | [`Triangle`](MembershipFunction::Triangle) | `trimf` | `[left peak right]` |
//! | [`Trapezoid`](MembershipFunction::Trapezoid) | `trapmf` | `[a b c d]` |
//! | [`Gaussian`](MembershipFunction::Gaussian) | `gaussmf` | `[sigma mean]` |
//! | [`Gaussian2`](MembershipFunction::Gaussian2) | `gauss2mf` | `[sigma1 mean1 sigma2 mean2]` |
//! | [`Bell`](MembershipFunction::Bell) | `gbellmf` | `[width slope center]` |
//! | [`Sigmoid`](MembershipFunction::Sigmoid) | `sigmf` | `[slope center]` |
//! | [`SigmoidDifference`](MembershipFunction::SigmoidDifference) | `dsigmf` | `[a1 c1 a2 c2]` |
//! | [`SigmoidProduct`](MembershipFunction::SigmoidProduct) | `psigmf` | `[a1 c1 a2 c2]` |
//! | [`SShape`](MembershipFunction::SShape) | `smf` | `[start end]` |
//! | [`ZShape`](MembershipFunction::ZShape) | `zmf` | `[start end]` |
//! | [`PiShape`](MembershipFunction::PiShape) | `pimf` | `[a b c d]` |
//!
//! The others follow fuzzylite (`Ramp`, `Rectangle`), IEC 61131-7 (`Singleton`, point lists as
//! [`PiecewiseLinear`](MembershipFunction::PiecewiseLinear)) and MATLAB's Sugeno outputs
//! (`Constant`, `Linear`).

use crate::Real;
use crate::seq::Seq;

/// The shape of a fuzzy set (or, for Sugeno outputs, a crisp consequent).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        deserialize = "T: serde::Deserialize<'de>",
        serialize = "T: serde::Serialize"
    ))
)]
#[cfg_attr(
    feature = "serde",
    serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum MembershipFunction<'a, T> {
    /// 0 at `left` and `right`, 1 at `peak` (`left <= peak <= right`). `left == peak` or
    /// `peak == right` gives a vertical edge (MATLAB `trimf`).
    Triangle {
        /// Left foot.
        left: T,
        /// Peak (degree 1).
        peak: T,
        /// Right foot.
        right: T,
    },
    /// Rises from `a` to `b`, 1 on `[b, c]`, falls from `c` to `d` (MATLAB `trapmf`).
    /// An open left shoulder is `a = b = -inf`, an open right shoulder `c = d = +inf`.
    Trapezoid {
        /// Left foot.
        #[cfg_attr(feature = "serde", serde(deserialize_with = "serde_inf::neg"))]
        a: T,
        /// Left shoulder.
        #[cfg_attr(feature = "serde", serde(deserialize_with = "serde_inf::neg"))]
        b: T,
        /// Right shoulder.
        #[cfg_attr(feature = "serde", serde(deserialize_with = "serde_inf::pos"))]
        c: T,
        /// Right foot.
        #[cfg_attr(feature = "serde", serde(deserialize_with = "serde_inf::pos"))]
        d: T,
    },
    /// 1 on `[start, end]`, 0 elsewhere: a crisp interval.
    Rectangle {
        /// Start of the interval.
        start: T,
        /// End of the interval.
        end: T,
    },
    /// 0 at `start`, 1 at `end`, flat beyond both: rising when `start < end`, falling when
    /// `start > end` (fuzzylite `Ramp`).
    Ramp {
        /// Where the degree is 0.
        start: T,
        /// Where the degree is 1.
        end: T,
    },
    /// Degree 1 at `value` only. In an output, a point mass (IEC 61131-7 singleton).
    Singleton {
        /// The point.
        value: T,
    },
    /// `exp(-(x - mean)^2 / (2 sigma^2))` (MATLAB `gaussmf`), `sigma > 0`.
    Gaussian {
        /// Centre.
        mean: T,
        /// Standard deviation.
        sigma: T,
    },
    /// Left half of one Gaussian, 1 between the means, right half of another (MATLAB
    /// `gauss2mf`; if `mean1 > mean2` the middle is the product of both, below 1).
    Gaussian2 {
        /// Centre of the left Gaussian.
        mean1: T,
        /// Spread of the left Gaussian.
        sigma1: T,
        /// Centre of the right Gaussian.
        mean2: T,
        /// Spread of the right Gaussian.
        sigma2: T,
    },
    /// Generalised bell `1 / (1 + |(x - center) / width|^(2 slope))` (MATLAB `gbellmf`).
    Bell {
        /// Centre.
        center: T,
        /// Half width (non-zero).
        width: T,
        /// Slope exponent.
        slope: T,
    },
    /// `1 / (1 + exp(-slope (x - center)))` (MATLAB `sigmf`).
    Sigmoid {
        /// Inflection point.
        center: T,
        /// Slope (negative for a falling sigmoid).
        slope: T,
    },
    /// `|sigmoid(slope1, center1) - sigmoid(slope2, center2)|` (MATLAB `dsigmf`).
    SigmoidDifference {
        /// Slope of the first sigmoid.
        slope1: T,
        /// Centre of the first sigmoid.
        center1: T,
        /// Slope of the second sigmoid.
        slope2: T,
        /// Centre of the second sigmoid.
        center2: T,
    },
    /// `sigmoid(slope1, center1) * sigmoid(slope2, center2)` (MATLAB `psigmf`).
    SigmoidProduct {
        /// Slope of the first sigmoid.
        slope1: T,
        /// Centre of the first sigmoid.
        center1: T,
        /// Slope of the second sigmoid.
        slope2: T,
        /// Centre of the second sigmoid.
        center2: T,
    },
    /// Spline-based S curve from 0 at `start` to 1 at `end` (MATLAB `smf`; `start >= end` is a
    /// step at the midpoint, as in MATLAB).
    SShape {
        /// Foot.
        start: T,
        /// Shoulder.
        end: T,
    },
    /// Spline-based Z curve from 1 at `start` to 0 at `end` (MATLAB `zmf`).
    ZShape {
        /// Shoulder.
        start: T,
        /// Foot.
        end: T,
    },
    /// `SShape(a, b) * ZShape(c, d)` (MATLAB `pimf`).
    PiShape {
        /// Left foot.
        a: T,
        /// Left shoulder.
        b: T,
        /// Right shoulder.
        c: T,
        /// Right foot.
        d: T,
    },
    /// Straight lines through `(x, degree)` points with non-decreasing `x`, flat beyond the
    /// first and last point (IEC 61131-7 point lists, fuzzylite `Discrete`). Two points with
    /// the same `x` make a vertical edge; at the edge the larger degree counts.
    PiecewiseLinear {
        /// The points `(x, degree)`.
        points: Seq<'a, (T, T)>,
    },
    /// Sugeno consequent: a constant output value.
    Constant {
        /// The value.
        value: T,
    },
    /// Sugeno consequent: `c_0 x_0 + ... + c_(n-1) x_(n-1) + c_n` over the system's inputs.
    Linear {
        /// One coefficient per input, then the constant term.
        coefficients: Seq<'a, T>,
    },
}

/// JSON has no infinity (`serde_json` writes it as `null`), but open trapezoid shoulders are
/// infinite: read `null` back as `-inf` (left shoulder) or `+inf` (right shoulder).
#[cfg(feature = "serde")]
mod serde_inf {
    use serde::de::IntoDeserializer;
    use serde::{Deserialize, Deserializer};

    fn or_inf<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
        d: D,
        inf: f64,
    ) -> Result<T, D::Error> {
        match Option::<T>::deserialize(d)? {
            Some(v) => Ok(v),
            None => T::deserialize(IntoDeserializer::<D::Error>::into_deserializer(inf)),
        }
    }

    pub(super) fn neg<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
        or_inf(d, f64::NEG_INFINITY)
    }

    pub(super) fn pos<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
        or_inf(d, f64::INFINITY)
    }
}

/// Why a membership function's parameters are refused.
pub(crate) type Invalid = &'static str;

/// `if cond { a } else { b }`, compiled as a select rather than a branch.
#[inline]
fn select<T: Copy>(cond: bool, a: T, b: T) -> T {
    core::hint::select_unpredictable(cond, a, b)
}

// The ramps of triangles and trapezoids, with their widths (`peak - left`, `right - peak`;
// `b - a`, `d - c`) given, so a table built once can hold them (`fast.rs`). Both sides are
// computed and the result chosen without a branch (a control loop's inputs change every call,
// so a branch on the region would be mispredicted); the same value, to the bit, as choosing
// first and dividing after.

/// Triangle `[left, peak, right]`, widths `[rise, fall]`.
#[inline]
pub(crate) fn triangle<T: Real>(x: T, [left, peak, right]: [T; 3], [rise, fall]: [T; 2]) -> T {
    // trimf: the centre assignment comes last, so x == peak is 1 even on a vertical edge.
    let inside = select(x < peak, (x - left) / rise, (right - x) / fall);
    // `|`, not `||`: no branch on the first comparison either.
    #[allow(clippy::needless_bitwise_bool)]
    let outside = (x <= left) | (right <= x);
    let inside = select(outside, T::ZERO, inside);
    select(x == peak, T::ONE, inside)
}

/// Trapezoid `[a, b, c, d]`, widths `[rise, fall]`.
#[inline]
pub(crate) fn trapezoid<T: Real>(x: T, [a, b, c, d]: [T; 4], [rise, fall]: [T; 2]) -> T {
    rising(x, a, b, rise).min(falling(x, c, d, fall))
}

/// The rising side of a trapezoid, alone the degree of an open right shoulder
/// (`c = d = inf`): the trapezoid's `min` with 1 leaves it as it is.
#[inline]
pub(crate) fn rising<T: Real>(x: T, a: T, b: T, rise: T) -> T {
    select(x >= b, T::ONE, select(x < a, T::ZERO, (x - a) / rise))
}

/// The falling side of a trapezoid, alone the degree of an open left shoulder
/// (`a = b = -inf`): the trapezoid's `min` with 1 leaves it as it is.
#[inline]
pub(crate) fn falling<T: Real>(x: T, c: T, d: T, fall: T) -> T {
    select(x <= c, T::ONE, select(x > d, T::ZERO, (d - x) / fall))
}

#[cfg(feature = "alloc")]
impl<T: Copy> MembershipFunction<'_, T> {
    /// The same shape with every parameter passed through `f`, e.g. to another number type:
    /// `mf.map(|v| v as f32)`. Point and coefficient lists are copied.
    ///
    /// ```
    /// use braitenberg_fuzzy::MembershipFunction as Mf;
    /// let near = Mf::Triangle { left: 0.0f64, peak: 1.0, right: 3.0 };
    /// assert_eq!(near.map(|v| v as f32), Mf::Triangle { left: 0.0f32, peak: 1.0, right: 3.0 });
    /// ```
    #[must_use]
    pub fn map<U>(&self, mut f: impl FnMut(T) -> U) -> MembershipFunction<'static, U> {
        use MembershipFunction as M;
        match *self {
            M::Triangle { left, peak, right } => M::Triangle {
                left: f(left),
                peak: f(peak),
                right: f(right),
            },
            M::Trapezoid { a, b, c, d } => M::Trapezoid {
                a: f(a),
                b: f(b),
                c: f(c),
                d: f(d),
            },
            M::Rectangle { start, end } => M::Rectangle {
                start: f(start),
                end: f(end),
            },
            M::Ramp { start, end } => M::Ramp {
                start: f(start),
                end: f(end),
            },
            M::Singleton { value } => M::Singleton { value: f(value) },
            M::Gaussian { mean, sigma } => M::Gaussian {
                mean: f(mean),
                sigma: f(sigma),
            },
            M::Gaussian2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => M::Gaussian2 {
                mean1: f(mean1),
                sigma1: f(sigma1),
                mean2: f(mean2),
                sigma2: f(sigma2),
            },
            M::Bell {
                center,
                width,
                slope,
            } => M::Bell {
                center: f(center),
                width: f(width),
                slope: f(slope),
            },
            M::Sigmoid { center, slope } => M::Sigmoid {
                center: f(center),
                slope: f(slope),
            },
            M::SigmoidDifference {
                slope1,
                center1,
                slope2,
                center2,
            } => M::SigmoidDifference {
                slope1: f(slope1),
                center1: f(center1),
                slope2: f(slope2),
                center2: f(center2),
            },
            M::SigmoidProduct {
                slope1,
                center1,
                slope2,
                center2,
            } => M::SigmoidProduct {
                slope1: f(slope1),
                center1: f(center1),
                slope2: f(slope2),
                center2: f(center2),
            },
            M::SShape { start, end } => M::SShape {
                start: f(start),
                end: f(end),
            },
            M::ZShape { start, end } => M::ZShape {
                start: f(start),
                end: f(end),
            },
            M::PiShape { a, b, c, d } => M::PiShape {
                a: f(a),
                b: f(b),
                c: f(c),
                d: f(d),
            },
            M::PiecewiseLinear { ref points } => M::PiecewiseLinear {
                points: Seq::Owned(points.iter().map(|&(x, y)| (f(x), f(y))).collect()),
            },
            M::Constant { value } => M::Constant { value: f(value) },
            M::Linear { ref coefficients } => M::Linear {
                coefficients: Seq::Owned(coefficients.iter().map(|&c| f(c)).collect()),
            },
        }
    }
}

impl<T: Real> MembershipFunction<'_, T> {
    /// The degree of membership of `x`, in `[0, 1]`.
    ///
    /// For the Sugeno consequents (`Constant`, `Linear`) the degree is 0; use
    /// [`FuzzySystem`](crate::FuzzySystem) to evaluate them.
    ///
    /// ```
    /// use braitenberg_fuzzy::MembershipFunction as Mf;
    /// let near = Mf::Triangle { left: 0.0, peak: 1.0, right: 3.0 };
    /// assert_eq!(near.degree(2.0), 0.5);
    /// let g = Mf::Gaussian { mean: 0.0, sigma: 1.0 };
    /// assert!((g.degree(1.0) - (-0.5f64).exp()).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn degree(&self, x: T) -> T {
        let zero = T::ZERO;
        let one = T::ONE;
        match *self {
            Self::Triangle { left, peak, right } => {
                triangle(x, [left, peak, right], [peak - left, right - peak])
            }
            Self::Trapezoid { a, b, c, d } => trapezoid(x, [a, b, c, d], [b - a, d - c]),
            Self::Rectangle { start, end } => {
                if start <= x && x <= end {
                    one
                } else {
                    zero
                }
            }
            Self::Ramp { start, end } => {
                if start < end {
                    if x <= start {
                        zero
                    } else if x >= end {
                        one
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    zero
                } else if x <= end {
                    one
                } else {
                    (start - x) / (start - end)
                }
            }
            Self::Singleton { value } => {
                if x == value {
                    one
                } else {
                    zero
                }
            }
            Self::Gaussian { mean, sigma } => gauss(x, mean, sigma),
            Self::Gaussian2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => {
                let y1 = if x <= mean1 {
                    gauss(x, mean1, sigma1)
                } else {
                    one
                };
                let y2 = if x >= mean2 {
                    gauss(x, mean2, sigma2)
                } else {
                    one
                };
                y1 * y2
            }
            Self::Bell {
                center,
                width,
                slope,
            } => {
                let t = (x - center) / width;
                let t = t * t;
                if t == zero && slope == zero {
                    T::HALF
                } else if t == zero && slope < zero {
                    zero
                } else {
                    one / (one + t.powf(slope))
                }
            }
            Self::Sigmoid { center, slope } => sigmoid(x, slope, center),
            Self::SigmoidDifference {
                slope1,
                center1,
                slope2,
                center2,
            } => (sigmoid(x, slope1, center1) - sigmoid(x, slope2, center2)).abs(),
            Self::SigmoidProduct {
                slope1,
                center1,
                slope2,
                center2,
            } => sigmoid(x, slope1, center1) * sigmoid(x, slope2, center2),
            Self::SShape { start, end } => s_shape(x, start, end),
            Self::ZShape { start, end } => z_shape(x, start, end),
            Self::PiShape { a, b, c, d } => s_shape(x, a, b) * z_shape(x, c, d),
            Self::PiecewiseLinear { ref points } => piecewise_degree(points, x),
            Self::Constant { .. } | Self::Linear { .. } => zero,
        }
    }

    /// `true` for the Sugeno consequents `Constant` and `Linear`.
    pub fn is_sugeno(&self) -> bool {
        matches!(self, Self::Constant { .. } | Self::Linear { .. })
    }

    /// `true` for shapes made of straight lines (their centroids are computed exactly).
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            Self::Triangle { .. }
                | Self::Trapezoid { .. }
                | Self::Rectangle { .. }
                | Self::Ramp { .. }
                | Self::PiecewiseLinear { .. }
        )
    }

    /// Checks the parameters; the error says what is wrong.
    ///
    /// # Errors
    /// A reason string when a parameter is NaN, out of order or out of its domain.
    pub(crate) fn check(&self) -> Result<(), Invalid> {
        let fin = |v: T| v.is_finite();
        match *self {
            Self::Triangle { left, peak, right } => {
                if !(fin(left) && fin(peak) && fin(right)) {
                    return Err("triangle parameters must be finite");
                }
                if !(left <= peak && peak <= right) {
                    return Err("triangle needs left <= peak <= right");
                }
                if left == right {
                    return Err("triangle has zero width (left == right); use a Singleton");
                }
            }
            Self::Trapezoid { a, b, c, d } => {
                if a.is_nan() || b.is_nan() || c.is_nan() || d.is_nan() {
                    return Err("trapezoid parameters must not be NaN");
                }
                if !(a <= b && b <= c && c <= d) {
                    return Err("trapezoid needs a <= b <= c <= d");
                }
                let left_open = a == T::NEG_INFINITY && b == T::NEG_INFINITY;
                let right_open = c == T::INFINITY && d == T::INFINITY;
                if (!fin(a) || !fin(b)) && !left_open {
                    return Err(
                        "an open left shoulder needs a = b = -inf; otherwise a and b must be finite",
                    );
                }
                if (!fin(c) || !fin(d)) && !right_open {
                    return Err(
                        "an open right shoulder needs c = d = +inf; otherwise c and d must be finite",
                    );
                }
                if !fin(b) && !fin(c) {
                    return Err(
                        "a trapezoid open on both sides is the whole line; use a Rectangle over the universe",
                    );
                }
            }
            Self::Rectangle { start, end } => {
                if !(fin(start) && fin(end)) {
                    return Err("rectangle bounds must be finite");
                }
                if start > end {
                    return Err("rectangle needs start <= end");
                }
            }
            Self::Ramp { start, end } => {
                if !(fin(start) && fin(end)) {
                    return Err("ramp parameters must be finite");
                }
                if start == end {
                    return Err("ramp needs start != end (use a Rectangle for a step)");
                }
            }
            Self::Singleton { value } | Self::Constant { value } => {
                if !fin(value) {
                    return Err("value must be finite");
                }
            }
            Self::Gaussian { mean, sigma } => {
                if !(fin(mean) && fin(sigma)) {
                    return Err("Gaussian parameters must be finite");
                }
                if sigma <= T::ZERO {
                    return Err("Gaussian needs sigma > 0");
                }
            }
            Self::Gaussian2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => {
                if !(fin(mean1) && fin(sigma1) && fin(mean2) && fin(sigma2)) {
                    return Err("Gaussian2 parameters must be finite");
                }
                if sigma1 <= T::ZERO || sigma2 <= T::ZERO {
                    return Err("Gaussian2 needs sigma1 > 0 and sigma2 > 0");
                }
            }
            Self::Bell {
                center,
                width,
                slope,
            } => {
                if !(fin(center) && fin(width) && fin(slope)) {
                    return Err("bell parameters must be finite");
                }
                if width == T::ZERO {
                    return Err("bell needs width != 0");
                }
            }
            Self::Sigmoid { center, slope } => {
                if !(fin(center) && fin(slope)) {
                    return Err("sigmoid parameters must be finite");
                }
            }
            Self::SigmoidDifference {
                slope1,
                center1,
                slope2,
                center2,
            }
            | Self::SigmoidProduct {
                slope1,
                center1,
                slope2,
                center2,
            } => {
                if !(fin(slope1) && fin(center1) && fin(slope2) && fin(center2)) {
                    return Err("sigmoid parameters must be finite");
                }
            }
            Self::SShape { start, end } | Self::ZShape { start, end } => {
                if !(fin(start) && fin(end)) {
                    return Err("S/Z-shape parameters must be finite");
                }
            }
            Self::PiShape { a, b, c, d } => {
                if !(fin(a) && fin(b) && fin(c) && fin(d)) {
                    return Err("Pi-shape parameters must be finite");
                }
            }
            Self::PiecewiseLinear { ref points } => {
                if points.is_empty() {
                    return Err("a piecewise-linear set needs at least one point");
                }
                let mut prev = T::NEG_INFINITY;
                for &(x, y) in points.iter() {
                    if !(fin(x) && fin(y)) {
                        return Err("piecewise-linear points must be finite");
                    }
                    if !(T::ZERO <= y && y <= T::ONE) {
                        return Err("piecewise-linear degrees must lie in [0, 1]");
                    }
                    if x < prev {
                        return Err("piecewise-linear points need non-decreasing x");
                    }
                    prev = x;
                }
            }
            Self::Linear { ref coefficients } => {
                if coefficients.iter().any(|c| !c.is_finite()) {
                    return Err("linear coefficients must be finite");
                }
            }
        }
        Ok(())
    }
}

#[inline]
fn gauss<T: Real>(x: T, mean: T, sigma: T) -> T {
    let d = x - mean;
    (-(d * d) / (T::TWO * sigma * sigma)).exp()
}

#[inline]
fn sigmoid<T: Real>(x: T, slope: T, center: T) -> T {
    T::ONE / (T::ONE + (-slope * (x - center)).exp())
}

fn s_shape<T: Real>(x: T, a: T, b: T) -> T {
    if a >= b {
        return if x >= (a + b) * T::HALF {
            T::ONE
        } else {
            T::ZERO
        };
    }
    let mid = (a + b) * T::HALF;
    if x <= a {
        T::ZERO
    } else if x <= mid {
        let t = (x - a) / (b - a);
        T::TWO * t * t
    } else if x <= b {
        let t = (x - b) / (b - a);
        T::ONE - T::TWO * t * t
    } else {
        T::ONE
    }
}

fn z_shape<T: Real>(x: T, a: T, b: T) -> T {
    if a >= b {
        return if x <= (a + b) * T::HALF {
            T::ONE
        } else {
            T::ZERO
        };
    }
    let mid = (a + b) * T::HALF;
    if x <= a {
        T::ONE
    } else if x <= mid {
        let t = (x - a) / (b - a);
        T::ONE - T::TWO * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        T::TWO * t * t
    } else {
        T::ZERO
    }
}

fn piecewise_degree<T: Real>(points: &[(T, T)], x: T) -> T {
    let Some(&(x0, y0)) = points.first() else {
        return T::ZERO;
    };
    let &(xn, yn) = points.last().unwrap_or(&(x0, y0));
    if x < x0 {
        return y0;
    }
    if x > xn {
        return yn;
    }
    // First index whose x is >= the query.
    let i = points.partition_point(|p| p.0 < x);
    let mut best = T::ZERO;
    let mut found = false;
    // Points exactly at x (a vertical edge may hold several): the largest degree counts.
    let mut j = i;
    while j < points.len() && points[j].0 == x {
        best = best.max(points[j].1);
        found = true;
        j += 1;
    }
    if found {
        return best;
    }
    // Strictly between points[i - 1] and points[i].
    let (xa, ya) = points[i - 1];
    let (xb, yb) = points[i];
    ya + (yb - ya) * (x - xa) / (xb - xa)
}

/// A membership function as straight pieces, for exact integration.
///
/// `points` are the vertices in order; the degree is `left` before the first vertex and
/// `right` after the last one.
#[derive(Clone, Copy)]
pub(crate) struct Polyline<'p, T> {
    inline: [(T, T); 4],
    len: usize,
    slice: Option<&'p [(T, T)]>,
    pub(crate) left: T,
    pub(crate) right: T,
}

impl<T: Real> Polyline<'_, T> {
    fn inline(points: &[(T, T)], left: T, right: T) -> Self {
        let mut inline = [(T::ZERO, T::ZERO); 4];
        inline[..points.len()].copy_from_slice(points);
        Self {
            inline,
            len: points.len(),
            slice: None,
            left,
            right,
        }
    }

    /// The vertices.
    #[inline]
    pub(crate) fn points(&self) -> &[(T, T)] {
        match self.slice {
            Some(s) => s,
            None => &self.inline[..self.len],
        }
    }

    /// The values at `xa` (from the right) and `xb` (from the left) of the straight piece that
    /// covers the open interval `(xa, xb)`, which must contain no vertex.
    #[inline]
    pub(crate) fn piece(&self, xa: T, xb: T) -> (T, T) {
        let pts = self.points();
        let mid = (xa + xb) * T::HALF;
        let n = pts.len();
        if n == 0 || mid < pts[0].0 {
            return (self.left, self.left);
        }
        if mid > pts[n - 1].0 {
            return (self.right, self.right);
        }
        // Index of the first vertex right of `mid`; the piece is [i-1, i].
        let i = if n <= 6 {
            let mut i = 1;
            while i < n && pts[i].0 <= mid {
                i += 1;
            }
            i
        } else {
            pts.partition_point(|p| p.0 <= mid)
        };
        if i >= n {
            return (self.right, self.right);
        }
        let (x0, y0) = pts[i - 1];
        let (x1, y1) = pts[i];
        let k = (y1 - y0) / (x1 - x0);
        (y0 + k * (xa - x0), y0 + k * (xb - x0))
    }
}

impl<T: Real> MembershipFunction<'_, T> {
    /// The straight pieces of a piecewise-linear shape, `None` for curved ones and singletons.
    pub(crate) fn polyline(&self) -> Option<Polyline<'_, T>> {
        let (z, o) = (T::ZERO, T::ONE);
        Some(match *self {
            Self::Triangle { left, peak, right } => {
                Polyline::inline(&[(left, z), (peak, o), (right, z)], z, z)
            }
            Self::Trapezoid { a, b, c, d } => {
                let left_open = !b.is_finite();
                let right_open = !c.is_finite();
                match (left_open, right_open) {
                    (false, false) => Polyline::inline(&[(a, z), (b, o), (c, o), (d, z)], z, z),
                    (true, false) => Polyline::inline(&[(c, o), (d, z)], o, z),
                    (false, true) => Polyline::inline(&[(a, z), (b, o)], z, o),
                    (true, true) => Polyline::inline(&[], o, o),
                }
            }
            Self::Rectangle { start, end } => {
                Polyline::inline(&[(start, z), (start, o), (end, o), (end, z)], z, z)
            }
            Self::Ramp { start, end } => {
                if start < end {
                    Polyline::inline(&[(start, z), (end, o)], z, o)
                } else {
                    Polyline::inline(&[(end, o), (start, z)], o, z)
                }
            }
            Self::PiecewiseLinear { ref points } => {
                let pts: &[(T, T)] = points;
                let left = pts.first().map_or(z, |p| p.1);
                let right = pts.last().map_or(z, |p| p.1);
                Polyline {
                    inline: [(z, z); 4],
                    len: 0,
                    slice: Some(pts),
                    left,
                    right,
                }
            }
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::MembershipFunction as Mf;
    use crate::seq::Seq;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-14
    }

    // Reference values below are MATLAB's documented definitions worked by hand.
    #[test]
    fn trimf_matches_matlab() {
        let t = Mf::Triangle {
            left: 3.0,
            peak: 6.0,
            right: 8.0,
        };
        assert_eq!(t.degree(3.0), 0.0);
        assert_eq!(t.degree(4.5), 0.5);
        assert_eq!(t.degree(6.0), 1.0);
        assert_eq!(t.degree(7.0), 0.5);
        assert_eq!(t.degree(9.0), 0.0);
        // Vertical left edge (a == b): degree 1 at the edge, as trimf's last assignment says.
        let s = Mf::Triangle {
            left: 0.0,
            peak: 0.0,
            right: 2.0,
        };
        assert_eq!(s.degree(0.0), 1.0);
        assert_eq!(s.degree(-0.1), 0.0);
        assert_eq!(s.degree(1.5), 0.25);
    }

    #[test]
    fn trapmf_matches_matlab_including_open_shoulders() {
        let t = Mf::Trapezoid {
            a: 1.0,
            b: 5.0,
            c: 7.0,
            d: 8.0,
        };
        assert_eq!(t.degree(0.0), 0.0);
        assert_eq!(t.degree(3.0), 0.5);
        assert_eq!(t.degree(6.0), 1.0);
        assert_eq!(t.degree(7.5), 0.5);
        let left = Mf::Trapezoid {
            a: f64::NEG_INFINITY,
            b: f64::NEG_INFINITY,
            c: 2.0,
            d: 4.0,
        };
        assert_eq!(left.degree(-1e300), 1.0);
        assert_eq!(left.degree(3.0), 0.5);
        assert!(left.check().is_ok());
        let bad = Mf::Trapezoid {
            a: 2.0,
            b: 1.0,
            c: 3.0,
            d: 4.0,
        };
        assert_eq!(bad.check(), Err("trapezoid needs a <= b <= c <= d"));
    }

    #[test]
    fn curved_shapes_match_matlab_definitions() {
        let g = Mf::Gaussian {
            mean: 5.0,
            sigma: 2.0,
        };
        assert!(close(g.degree(7.0), (-0.5f64).exp()));
        let g2 = Mf::Gaussian2 {
            mean1: 4.0,
            sigma1: 1.0,
            mean2: 6.0,
            sigma2: 2.0,
        };
        assert_eq!(g2.degree(5.0), 1.0);
        assert!(close(g2.degree(3.0), (-0.5f64).exp()));
        assert!(close(g2.degree(8.0), (-0.5f64).exp()));
        // mean1 > mean2: the middle is the product of both halves.
        let g3 = Mf::Gaussian2 {
            mean1: 6.0,
            sigma1: 1.0,
            mean2: 4.0,
            sigma2: 1.0,
        };
        assert!(close(g3.degree(5.0), (-0.5f64).exp() * (-0.5f64).exp()));
        // gbellmf [2 4 6] at x = 8: 1 / (1 + 1^8) = 0.5; at x = 10: 1 / (1 + 2^8).
        let b = Mf::Bell {
            center: 6.0,
            width: 2.0,
            slope: 4.0,
        };
        assert!(close(b.degree(8.0), 0.5));
        assert!(close(b.degree(10.0), 1.0 / 257.0));
        let b0 = Mf::Bell {
            center: 0.0,
            width: 1.0,
            slope: 0.0,
        };
        assert_eq!(b0.degree(0.0), 0.5);
        let s = Mf::Sigmoid {
            center: 4.0,
            slope: 2.0,
        };
        assert_eq!(s.degree(4.0), 0.5);
        assert!(close(s.degree(5.0), 1.0 / (1.0 + (-2.0f64).exp())));
        let ds = Mf::SigmoidDifference {
            slope1: 5.0,
            center1: 2.0,
            slope2: 5.0,
            center2: 7.0,
        };
        let s1 = 1.0 / (1.0 + (-5.0f64 * 2.5).exp());
        let s2 = 1.0 / (1.0 + (5.0f64 * 2.5).exp());
        assert!(close(ds.degree(4.5), (s1 - s2).abs()));
        let ps = Mf::SigmoidProduct {
            slope1: 2.0,
            center1: 3.0,
            slope2: -5.0,
            center2: 8.0,
        };
        let p = 1.0 / (1.0 + (-2.0f64 * 2.0).exp()) * (1.0 / (1.0 + (5.0f64 * -3.0).exp()));
        assert!(close(ps.degree(5.0), p));
    }

    #[test]
    fn spline_shapes_match_matlab() {
        let s = Mf::SShape {
            start: 1.0,
            end: 8.0,
        };
        assert_eq!(s.degree(1.0), 0.0);
        assert!(close(s.degree(2.75), 2.0 * 0.25f64.powi(2)));
        assert_eq!(s.degree(4.5), 0.5);
        assert!(close(s.degree(6.25), 1.0 - 2.0 * 0.25f64.powi(2)));
        assert_eq!(s.degree(8.0), 1.0);
        let z = Mf::ZShape {
            start: 3.0,
            end: 7.0,
        };
        assert_eq!(z.degree(3.0), 1.0);
        assert_eq!(z.degree(5.0), 0.5);
        assert!(close(z.degree(4.0), 1.0 - 2.0 * 0.25f64.powi(2)));
        assert!(close(z.degree(6.0), 2.0 * 0.25f64.powi(2)));
        assert_eq!(z.degree(7.0), 0.0);
        // a >= b: a step at the midpoint.
        let step = Mf::SShape {
            start: 4.0,
            end: 2.0,
        };
        assert_eq!(step.degree(2.9), 0.0);
        assert_eq!(step.degree(3.0), 1.0);
        let pi = Mf::PiShape {
            a: 1.0,
            b: 4.0,
            c: 5.0,
            d: 10.0,
        };
        assert_eq!(pi.degree(4.5), 1.0);
        assert_eq!(pi.degree(2.5), 0.5);
        assert_eq!(pi.degree(7.5), 0.5);
    }

    #[test]
    fn ramp_rectangle_singleton_points() {
        assert_eq!(
            Mf::Ramp {
                start: 0.0,
                end: 4.0
            }
            .degree(1.0),
            0.25
        );
        assert_eq!(
            Mf::Ramp {
                start: 4.0,
                end: 0.0
            }
            .degree(1.0),
            0.75
        );
        assert_eq!(
            Mf::Ramp {
                start: 4.0,
                end: 0.0
            }
            .degree(-1.0),
            1.0
        );
        assert_eq!(
            Mf::Rectangle {
                start: 1.0,
                end: 2.0
            }
            .degree(2.0),
            1.0
        );
        assert_eq!(
            Mf::Rectangle {
                start: 1.0,
                end: 2.0
            }
            .degree(2.1),
            0.0
        );
        assert_eq!(Mf::Singleton { value: 3.0 }.degree(3.0), 1.0);
        let pts = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.2), (3.0, 0.2)];
        let p = Mf::PiecewiseLinear {
            points: Seq::borrowed(&pts),
        };
        assert_eq!(p.degree(-5.0), 0.0);
        assert_eq!(p.degree(0.5), 0.5);
        assert_eq!(p.degree(1.0), 1.0);
        assert!(close(p.degree(2.0), 0.2));
        assert!(close(p.degree(9.0), 0.2));
        assert!(p.check().is_ok());
        let bad = [(1.0, 0.0), (0.0, 1.0)];
        assert!(
            Mf::PiecewiseLinear {
                points: Seq::borrowed(&bad)
            }
            .check()
            .is_err()
        );
    }

    #[test]
    fn polyline_agrees_with_degree() {
        let shapes: [Mf<'_, f64>; 5] = [
            Mf::Triangle {
                left: -1.0,
                peak: 0.5,
                right: 2.0,
            },
            Mf::Trapezoid {
                a: -2.0,
                b: -1.0,
                c: 1.0,
                d: 3.0,
            },
            Mf::Trapezoid {
                a: f64::NEG_INFINITY,
                b: f64::NEG_INFINITY,
                c: 1.0,
                d: 3.0,
            },
            Mf::Ramp {
                start: 2.0,
                end: -1.0,
            },
            Mf::Rectangle {
                start: -0.5,
                end: 1.5,
            },
        ];
        for mf in &shapes {
            let pl = mf.polyline().expect("piecewise linear");
            let mut x = -3.05;
            while x < 3.5 {
                let (a, b) = pl.piece(x, x + 1e-9);
                assert!((a - mf.degree(x)).abs() < 1e-6, "{mf:?} at {x}: {a}");
                assert!((b - mf.degree(x + 1e-9)).abs() < 1e-6);
                x += 0.1;
            }
        }
    }
}
