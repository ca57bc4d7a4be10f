//! Timing and optimality of the sampling planners against `tangent` (the exact optimum)
//! on the paper's headline scenes: the open wall (100,100)->(700,700) among 256 random
//! point obstacles and the closed hexagon among 64, clearance 20 mm.
//!
//! `cargo run --release -p beadpath-core --example sampling_bench -- [scenes]`
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::planning::PlanStatus;
use beadpath_core::structure::{plan_structure, PlanOptions, Structure};
use std::time::Instant;

fn obstacles(n: usize, seed: u64) -> Vec<Obstacle> {
    let mut s = seed
        .wrapping_mul(2_654_435_761)
        .wrapping_add(88_172_645_463_325_252);
    let mut u = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| Obstacle::Circle {
            center: Point::new(u() * 800.0, u() * 800.0),
            radius: 0.0,
        })
        .collect()
}

#[derive(Default)]
struct Row {
    legs: usize,
    exact: usize,
    time: f64,
    setup: f64,
    gaps: Vec<f64>,
    checks: u64,
    iters: u64,
}

fn run(
    env: &Environment,
    st: &Structure,
    planner: &str,
    params: &[(String, f64)],
    seed: u64,
    tangent: &[Option<f64>],
    row: &mut Row,
) {
    let t = Instant::now();
    let p = plan_structure(
        env,
        st,
        planner,
        params,
        &PlanOptions {
            seed,
            ..Default::default()
        },
    )
    .unwrap();
    let _ = t;
    row.setup += p.setup_s;
    for (leg, opt) in p.legs.iter().zip(tangent) {
        if opt.is_none() {
            continue;
        }
        row.legs += 1;
        row.time += leg.runtime_s;
        row.checks += leg.plan.stats.collision_checks;
        row.iters += leg.plan.stats.iterations;
        if leg.plan.status == PlanStatus::Exact {
            row.exact += 1;
            row.gaps.push(leg.plan.path.length() / opt.unwrap() - 1.0);
        }
    }
}

fn main() {
    let scenes: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let hex = [
        (700., 480.),
        (480., 700.),
        (180., 619.),
        (100., 319.),
        (319., 100.),
        (619., 180.),
    ];
    let cases = [
        (
            "open wall, 256 obstacles",
            Structure {
                vertices: vec![Point::new(100., 100.), Point::new(700., 700.)],
                closed: false,
            },
            256,
        ),
        (
            "hexagon, 64 obstacles",
            Structure {
                vertices: hex.iter().map(|&(x, y)| Point::new(x, y)).collect(),
                closed: true,
            },
            64,
        ),
    ];
    let p = |v: &[(&str, f64)]| {
        v.iter()
            .map(|(k, x)| ((*k).to_string(), *x))
            .collect::<Vec<_>>()
    };
    let configs: Vec<(&str, Vec<(String, f64)>)> = vec![
        ("rrt", p(&[])),
        ("rrt_connect", p(&[])),
        ("rrt_connect", p(&[("shortcut", 1.0)])),
        ("rrt_star", p(&[])),
        ("rrt_star", p(&[("shortcut", 1.0)])),
        ("informed_rrt_star", p(&[("shortcut", 0.0)])),
        ("informed_rrt_star", p(&[])),
        ("prm_star", p(&[])),
        ("prm_star", p(&[("shortcut", 1.0)])),
        ("tangent", p(&[])),
    ];
    // optional: `-- <scenes> <planner> k=v ...` runs only that configuration
    let args: Vec<String> = std::env::args().skip(2).collect();
    let only: Option<(String, Vec<(String, f64)>)> = args.first().map(|name| {
        let kv = args[1..]
            .iter()
            .filter_map(|a| a.split_once('='))
            .filter_map(|(k, v)| Some((k.to_string(), v.parse().ok()?)))
            .collect();
        (name.clone(), kv)
    });
    let configs: Vec<(&str, Vec<(String, f64)>)> = match &only {
        Some((name, kv)) => vec![(name.as_str(), kv.clone())],
        None => configs,
    };
    for (name, st, n) in &cases {
        println!("\n## {name} ({scenes} scenes, clearance 20 mm; time per leg, mean over legs tangent solves)");
        println!("| planner | params | solved | ms/leg | setup ms | mean gap % | max gap % | iterations/leg | checks/leg |");
        println!("|---|---|---|---|---|---|---|---|---|");
        let envs: Vec<Environment> = (0..scenes)
            .map(|s| Environment::new(800., 800., 20., obstacles(*n, s + 1)).unwrap())
            .collect();
        let tangents: Vec<Vec<Option<f64>>> = envs
            .iter()
            .map(|e| {
                plan_structure(e, st, "tangent", &[], &PlanOptions::default())
                    .unwrap()
                    .legs
                    .iter()
                    .map(|l| (l.plan.status == PlanStatus::Exact).then(|| l.plan.path.length()))
                    .collect()
            })
            .collect();
        for (planner, params) in &configs {
            let mut row = Row::default();
            for (s, e) in envs.iter().enumerate() {
                run(e, st, planner, params, s as u64, &tangents[s], &mut row);
            }
            let mean = row.gaps.iter().sum::<f64>() / row.gaps.len().max(1) as f64;
            let max = row.gaps.iter().copied().fold(0.0, f64::max);
            let ps: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
            println!(
                "| {planner} | {} | {}/{} | {:.3} | {:.2} | {:.3} | {:.3} | {} | {} |",
                ps.join(" "),
                row.exact,
                row.legs,
                row.time * 1e3 / row.legs.max(1) as f64,
                row.setup * 1e3 / scenes as f64,
                mean * 100.0,
                max * 100.0,
                row.iters / row.legs.max(1) as u64,
                row.checks / row.legs.max(1) as u64
            );
        }
        if only.is_some() {
            continue;
        }
        println!("\ninformed_rrt_star gap to tangent vs iterations / time:");
        println!("| max_iter | shortcut | ms/leg | mean gap % | max gap % | solved |");
        println!("|---|---|---|---|---|---|");
        for &it in &[100.0, 300.0, 1000.0, 3000.0, 10000.0] {
            for sc in [0.0, 1.0] {
                let mut row = Row::default();
                for (s, e) in envs.iter().enumerate() {
                    run(
                        e,
                        st,
                        "informed_rrt_star",
                        &p(&[("max_iter", it), ("shortcut", sc)]),
                        s as u64,
                        &tangents[s],
                        &mut row,
                    );
                }
                let mean = row.gaps.iter().sum::<f64>() / row.gaps.len().max(1) as f64;
                let max = row.gaps.iter().copied().fold(0.0, f64::max);
                println!(
                    "| {it} | {sc} | {:.3} | {:.3} | {:.3} | {}/{} |",
                    row.time * 1e3 / row.legs.max(1) as f64,
                    mean * 100.0,
                    max * 100.0,
                    row.exact,
                    row.legs
                );
            }
        }
    }
}
