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
