//! Time building the 12 mm grid for 64 random point obstacles (profiling aid).
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::planners::grid::EnvGrid;
use std::time::Instant;
fn main() {
    let mut s = 12345u64;
    let mut u = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let obs: Vec<Obstacle> = (0..64)
        .map(|_| Obstacle::Circle {
            center: Point::new(u() * 800.0, u() * 800.0),
            radius: 0.0,
        })
        .collect();
    let env = Environment::new(800.0, 800.0, 20.0, obs).unwrap();
    for _ in 0..3 {
        let t = Instant::now();
        for _ in 0..1000 {
            std::hint::black_box(EnvGrid::build(&env, 12.0).unwrap());
        }
        println!("build {:.1} us", t.elapsed().as_secs_f64() * 1e3);
    }
}
