//! The sealed [`Real`] trait: the float types the engine runs on (`f32`, `f64`).
//!
//! All transcendental maths of the crate goes through this trait, which forwards to `libm` when
//! the `libm` feature is on (bit-identical on every platform) and to `std` otherwise.

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

pub(crate) mod sealed {
    /// Seals [`Real`](super::Real): the engine's exactness is stated for f32 and f64 only.
    pub trait Sealed: Sized + 'static {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point type the engine can compute with: `f32` or `f64`.
///
/// The trait is sealed: the exactness guarantees of the defuzzifiers are stated for IEEE-754
/// binary32 and binary64 only.
pub trait Real:
    sealed::Sealed
    + Copy
    + Default
    + PartialEq
    + PartialOrd
    + Debug
    + Display
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + Send
    + Sync
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// Machine epsilon.
    const EPSILON: Self;
    /// Positive infinity.
    const INFINITY: Self;
    /// Negative infinity.
    const NEG_INFINITY: Self;
    /// Not a number.
    const NAN: Self;

    /// Converts from `f64` (rounding to nearest for `f32`).
    fn from_f64(x: f64) -> Self;
    /// Converts to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Converts a count.
    fn from_usize(n: usize) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// e^x.
    fn exp(self) -> Self;
    /// x^y.
    fn powf(self, y: Self) -> Self;
    /// `true` for NaN.
    fn is_nan(self) -> bool;
    /// `true` unless NaN or infinite.
    fn is_finite(self) -> bool;

    /// The smaller of two values (NaN-propagation is not guaranteed; the engine never feeds NaN).
    #[inline]
    fn min(self, other: Self) -> Self {
        if other < self { other } else { self }
    }
    /// The larger of two values.
    #[inline]
    fn max(self, other: Self) -> Self {
        if other > self { other } else { self }
    }
    /// `self` limited to `[lo, hi]`.
    #[inline]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
}

macro_rules! impl_real {
    ($t:ident, $sqrt:ident, $exp:ident, $pow:ident) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const EPSILON: Self = $t::EPSILON;
            const INFINITY: Self = $t::INFINITY;
            const NEG_INFINITY: Self = $t::NEG_INFINITY;
            const NAN: Self = $t::NAN;

            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn from_usize(n: usize) -> Self {
                n as $t
            }
            #[inline]
            fn abs(self) -> Self {
                $t::abs(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                #[cfg(feature = "libm")]
                {
                    libm::$sqrt(self)
                }
                #[cfg(not(feature = "libm"))]
                {
                    $t::sqrt(self)
                }
            }
            #[inline]
            fn exp(self) -> Self {
                #[cfg(feature = "libm")]
                {
                    libm::$exp(self)
                }
                #[cfg(not(feature = "libm"))]
                {
                    $t::exp(self)
                }
            }
            #[inline]
            fn powf(self, y: Self) -> Self {
                #[cfg(feature = "libm")]
                {
                    libm::$pow(self, y)
                }
                #[cfg(not(feature = "libm"))]
                {
                    $t::powf(self, y)
                }
            }
            #[inline]
            fn is_nan(self) -> bool {
                $t::is_nan(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
        }
    };
}

impl_real!(f32, sqrtf, expf, powf);
impl_real!(f64, sqrt, exp, pow);

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn maths_agree_between_precisions() {
        assert!((Real::exp(1.0_f64) - core::f64::consts::E).abs() < 1e-15);
        assert!((Real::exp(1.0_f32) - core::f32::consts::E).abs() < 1e-6);
        assert_eq!(Real::sqrt(16.0_f64), 4.0);
        assert_eq!(Real::powf(2.0_f32, 10.0), 1024.0);
        assert_eq!(Real::min(3.0_f64, -1.0), -1.0);
        assert_eq!(Real::clamp_to(5.0_f64, 0.0, 2.0), 2.0);
    }
}
