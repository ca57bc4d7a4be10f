//! Plan the closed hexagon among 64 random point obstacles many times with one
//! planner (profiling aid): `cargo run --release --example profile_planner -- prm 50`.
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::structure::{plan_structure, PlanOptions, Structure};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let planner = args.get(1).map_or("astar", String::as_str);
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let mut s = 99u64;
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
    let hex = [
        (700., 480.),
        (480., 700.),
        (180., 619.),
        (100., 319.),
        (319., 100.),
        (619., 180.),
    ];
    let st = Structure {
        vertices: hex.iter().map(|&(x, y)| Point::new(x, y)).collect(),
        closed: true,
    };
    let t = Instant::now();
    let mut exact = 0;
    let mut checks = 0u64;
    let mut samples = 0u64;
    for i in 0..reps {
        let p = plan_structure(
            &env,
            &st,
            planner,
            &[],
            &PlanOptions {
                seed: i as u64,
                ..Default::default()
            },
        )
        .unwrap();
        exact += p.legs.iter().filter(|l| l.metrics.is_some()).count();
        checks += p
            .legs
            .iter()
            .map(|l| l.plan.stats.collision_checks)
            .sum::<u64>();
        samples += p
            .legs
            .iter()
            .map(|l| l.plan.stats.samples + l.plan.stats.expansions)
            .sum::<u64>();
    }
    println!(
        "{planner}: {:.1} us per structure, {exact} exact legs, {} checks and {} samples per structure",
        t.elapsed().as_secs_f64() * 1e6 / reps as f64,
        checks / reps as u64,
        samples / reps as u64
    );
}
