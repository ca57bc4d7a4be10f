//! Sampling-based planners. Each takes its randomness from a [`rng::Sampler`]
//! seeded by the leg's seed: same seed, same path, bit for bit.

pub mod informed_rrt_star;
mod kept;
pub mod nn;
pub mod prm;
pub mod prm_star;
pub mod rng;
mod roadmap;
pub mod rrt;
pub mod rrt_connect;
pub mod rrt_star;
pub mod shortcut;
