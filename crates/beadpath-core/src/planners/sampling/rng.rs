//! The seeded random stream of the sampling planners: ChaCha8, so a seed gives the
//! same numbers on every platform and build.

use crate::geometry::Point;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded uniform sampler.
#[derive(Clone, Debug)]
pub struct Sampler {
    rng: ChaCha8Rng,
}

impl Sampler {
    /// A stream from a 64-bit seed.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in `0..=n`.
    pub fn int_inclusive(&mut self, n: u64) -> u64 {
        // Rejection sampling keeps it exactly uniform.
        let span = n + 1;
        let zone = u64::MAX - (u64::MAX % span);
        loop {
            let x = self.rng.next_u64();
            if x < zone {
                return x % span;
            }
        }
    }

    /// Uniform point in `[0, w) x [0, h)`.
    pub fn point(&mut self, w: f64, h: f64) -> Point {
        let x = self.unit() * w;
        let y = self.unit() * h;
        Point::new(x, y)
    }
}

/// `a.dist(b) <= r`, bit for bit, mostly without the square root: the squared
/// distance decides unless it lies within a relative 1e-14 of `r * r` (far beyond the
/// rounding of either side), where the square root is taken as in `Point::dist`.
#[inline]
#[must_use]
pub fn dist_at_most(a: Point, b: Point, r: f64) -> bool {
    let d2 = a.dist_sq(b);
    let r2 = r * r;
    if d2 < r2 * (1.0 - 1e-14) {
        true
    } else if d2 > r2 * (1.0 + 1e-14) {
        false
    } else {
        d2.sqrt() <= r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn dist_at_most_is_the_distance_test(
            a in (-1e3..1e3f64, -1e3..1e3f64),
            v in (-1.0..1.0f64, -1.0..1.0f64),
            r in 0.0..100.0f64,
            k in prop_oneof![Just(1.0), 0.999_999_999_999..1.000_000_000_001f64, 0.0..2.0f64],
        ) {
            // b at about `k * r` from a: right at the radius, near it, or anywhere
            let a = Point::new(a.0, a.1);
            let u = Point::new(v.0, v.1);
            let n = u.norm();
            prop_assume!(n > 1e-6);
            let b = a + u * (k * r / n);
            prop_assert_eq!(dist_at_most(a, b, r), a.dist(b) <= r);
        }
    }
}
