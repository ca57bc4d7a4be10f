//! Sampling-based planners. Each takes its randomness from a [`rng::Sampler`]
//! seeded by the leg's seed: same seed, same path, bit for bit.

pub mod prm;
pub mod rng;
pub mod rrt;
