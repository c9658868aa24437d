//! The float maths of the crate: every transcendental (and every other float operation that
//! `core` does not provide) goes through these functions.
//!
//! With the `libm` feature they forward to the [`libm`](https://docs.rs/libm) crate, which gives
//! bit-identical results on every platform and needs no `std`; with `libm` off they forward to
//! `std` (the platform's maths library). When both `std` and `libm` are on, **libm wins**, as in
//! `braitenberg-fuzzy`.
//!
//! `sqrt` is correctly rounded in both backends; `rem_euclid` is exact in both (it is built on
//! `fmod`); the other functions may differ between the backends in the last bit.
//!
//! nalgebra's own float maths (e.g. `UnitComplex::new`, `UnitComplex::angle`) follows nalgebra's
//! features instead, so the crate builds its rotations with the functions here.

/// `sin(x)`.
#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::sin(x)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.sin()
    }
}

/// `cos(x)`.
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::cos(x)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.cos()
    }
}

/// `(sin(x), cos(x))`, each equal to [`sin`] and [`cos`] of `x` in both backends.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "libm")]
    {
        libm::sincos(x)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.sin_cos()
    }
}

/// `tan(x)`.
#[inline]
pub(crate) fn tan(x: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::tan(x)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.tan()
    }
}

/// `atan(x)` in `[-pi/2, pi/2]`.
#[inline]
pub(crate) fn atan(x: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::atan(x)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.atan()
    }
}

/// `atan2(y, x)` in `[-pi, pi]` (argument order as in C: `y` first).
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::atan2(y, x)
    }
    #[cfg(not(feature = "libm"))]
    {
        y.atan2(x)
    }
}

/// `sqrt(x * x + y * y)` without undue overflow or underflow.
#[inline]
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::hypot(x, y)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.hypot(y)
    }
}

/// `sqrt(x)` (correctly rounded in both backends).
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        libm::sqrt(x)
    }
    #[cfg(not(feature = "libm"))]
    {
        x.sqrt()
    }
}

/// The least non-negative remainder of `x / y`, as `f64::rem_euclid` (exact in both backends:
/// the libm path is `std`'s own definition on top of `fmod`).
#[inline]
pub(crate) fn rem_euclid(x: f64, y: f64) -> f64 {
    #[cfg(feature = "libm")]
    {
        let r = libm::fmod(x, y);
        if r < 0.0 { r + y.abs() } else { r }
    }
    #[cfg(not(feature = "libm"))]
    {
        x.rem_euclid(y)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn shim_agrees_with_std() {
        // sqrt and rem_euclid are exact in both backends; the rest agree with std to an ulp or so.
        for x in [-7.3, -PI, -1.0, -1e-9, 0.0, 0.3, FRAC_PI_4, 2.0, 12.5] {
            let (s, c) = super::sin_cos(x);
            assert_eq!(s, super::sin(x));
            assert_eq!(c, super::cos(x));
            assert!((s - x.sin()).abs() <= 1e-15);
            assert!((c - x.cos()).abs() <= 1e-15);
            assert!((super::tan(x * 0.1) - (x * 0.1).tan()).abs() <= 1e-15);
            assert!((super::atan(x) - x.atan()).abs() <= 1e-15);
            assert!((super::atan2(x, 1.5) - x.atan2(1.5)).abs() <= 1e-15);
            assert_eq!(super::sqrt(x.abs()), x.abs().sqrt());
            assert!((super::hypot(x, 3.0) - x.hypot(3.0)).abs() <= 1e-14);
            assert_eq!(super::rem_euclid(x, 2.0 * PI), x.rem_euclid(2.0 * PI));
            assert_eq!(super::rem_euclid(x, -2.0), x.rem_euclid(-2.0));
        }
        assert_eq!(super::atan2(1.0, 0.0), FRAC_PI_2);
        assert!(super::rem_euclid(-0.0, 1.0) == 0.0);
        assert!(super::sqrt(-1.0).is_nan());
    }

    /// With `libm` on (also together with `std`), every function is libm's, bit for bit.
    #[cfg(feature = "libm")]
    #[test]
    fn libm_wins() {
        for x in [-7.3, -PI, -1.0, -1e-9, 0.0, 0.3, FRAC_PI_4, 2.0, 12.5, 1e6] {
            assert_eq!(super::sin(x).to_bits(), libm::sin(x).to_bits());
            assert_eq!(super::cos(x).to_bits(), libm::cos(x).to_bits());
            let (s, c) = super::sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (libm::sin(x).to_bits(), libm::cos(x).to_bits())
            );
            assert_eq!(super::tan(x).to_bits(), libm::tan(x).to_bits());
            assert_eq!(super::atan(x).to_bits(), libm::atan(x).to_bits());
            assert_eq!(
                super::atan2(x, -0.7).to_bits(),
                libm::atan2(x, -0.7).to_bits()
            );
            assert_eq!(
                super::hypot(x, 0.7).to_bits(),
                libm::hypot(x, 0.7).to_bits()
            );
        }
    }
}
