//! A small deterministic pseudo-random generator for sensor noise.
//!
//! # Why not the `rand` crate
//!
//! Recordings of a simulation must be bit-identical on every platform, in every
//! thread and with every future version of this crate's dependencies:
//!
//! - `rand`'s `StdRng` is documented as *not* reproducible across `rand` versions
//!   (its algorithm may change in any release), and `rand_distr`'s normal sampler
//!   (Ziggurat tables) is likewise free to change.
//! - Box-Muller needs `ln`, `sin` and `cos`. `f64::ln` and friends call the
//!   platform's C maths library, whose last bit differs between glibc, musl,
//!   macOS and MSVC. This module uses the pure-Rust [`libm`] crate instead, so the
//!   same seed gives the same bits everywhere.
//!
//! The generator is xoshiro256++ (Blackman and Vigna, 2019), seeded through
//! `SplitMix64` as its authors recommend. It is ~15 lines, passes `BigCrush`, has a
//! period of 2^256 − 1 and is not cryptographic (it does not need to be).
//!
//! ```
//! use braitenberg_control::rng::SimRng;
//! let mut a = SimRng::seed_from_u64(7);
//! let mut b = SimRng::seed_from_u64(7);
//! assert_eq!(a.next_u64(), b.next_u64());
//! let z = a.standard_normal();
//! assert!(z.is_finite());
//! ```

/// xoshiro256++ with a cached second Box-Muller deviate.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRng {
    s: [u64; 4],
    spare_normal: Option<f64>,
}

/// One step of `SplitMix64`, used only to expand a 64-bit seed into 256 bits.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SimRng {
    /// A generator whose whole stream is determined by `seed`.
    ///
    /// ```
    /// use braitenberg_control::rng::SimRng;
    /// // First output of xoshiro256++ seeded with SplitMix64(0).
    /// assert_eq!(SimRng::seed_from_u64(0).next_u64(), 0x53175d61490b23df);
    /// ```
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Self {
            s,
            spare_normal: None,
        }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform deviate in `[0, 1)` with 53 random bits.
    ///
    /// ```
    /// let mut r = braitenberg_control::rng::SimRng::seed_from_u64(1);
    /// let u = r.next_f64();
    /// assert!((0.0..1.0).contains(&u));
    /// ```
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal deviate (mean 0, standard deviation 1), by Box-Muller.
    ///
    /// Deviates come in pairs; the second of each pair is cached and returned by
    /// the next call, so the stream is a pure function of the seed and the
    /// number of calls.
    ///
    /// ```
    /// let mut r = braitenberg_control::rng::SimRng::seed_from_u64(3);
    /// let n = 20_000;
    /// let mean = (0..n).map(|_| r.standard_normal()).sum::<f64>() / n as f64;
    /// assert!(mean.abs() < 0.05);
    /// ```
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        // u1 in (0, 1]: never take the log of zero.
        let u1 = 1.0 - self.next_f64();
        let u2 = self.next_f64();
        let radius = libm::sqrt(-2.0 * libm::log(u1));
        let (s, c) = libm::sincos(core::f64::consts::TAU * u2);
        self.spare_normal = Some(radius * s);
        radius * c
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn reference_stream_is_stable() {
        // Pinned values: any change here changes every noisy recording.
        let mut r = SimRng::seed_from_u64(0);
        let first: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
        assert_eq!(
            first,
            vec![
                0x5317_5d61_490b_23df,
                0x61da_6f3d_c380_d507,
                0x5c0f_df91_ec9a_7bfc
            ]
        );
    }

    #[test]
    fn normal_moments() {
        let mut r = SimRng::seed_from_u64(42);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.standard_normal()).collect();
        let mean = xs.iter().sum::<f64>() / f64::from(n);
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / f64::from(n - 1);
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "var {var}");
    }
}
