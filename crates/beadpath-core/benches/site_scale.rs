//! `tangent` at site scale: one open leg from (1/8, 1/8) to (7/8, 7/8) of a square site
//! of `n` random point obstacles at the paper's density (64 per 800 x 800 mm,
//! clearance 20), for `n` from 1,024 to 65,536 (or the sizes given as arguments).
//! Per size: the environment build, the first leg (cold lists) and the same leg
//! again (kept lists), with the search's counters, over several seeds; the growth
//! per 4x obstacles is the ratio of the medians. Figures are for notes, never for
//! pass/fail. `cargo bench -p beadpath-core --bench site_scale [-- 1024 4096]`.

use beadpath_core::env::Environment;
use beadpath_core::fixtures::random_points;
use beadpath_core::geometry::Point;
use beadpath_core::planning::{registry, LegContext, Planner};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if args.is_empty() {
        vec![1024, 4096, 16384, 65536]
    } else {
        args
    };
    let seeds = 5;
    println!(
        "{:>7} {:>9} {:>11} {:>11} {:>11} {:>9} {:>9}",
        "n", "side_mm", "env_ms", "cold_ms", "warm_ms", "expand", "checks"
    );
    let mut last: Option<(f64, f64)> = None;
    for &n in &sizes {
        let side = 800.0 * (n as f64 / 64.0).sqrt();
        let (a, b) = (
            Point::new(side / 8.0, side / 8.0),
            Point::new(side * 7.0 / 8.0, side * 7.0 / 8.0),
        );
        let (mut env_ms, mut cold, mut warm, mut exp, mut checks) =
            (vec![], vec![], vec![], vec![], vec![]);
        let mut seed = 0;
        let mut done = 0;
        while done < seeds {
            seed += 1;
            let obstacles = random_points(n, side, side, seed);
            let t = Instant::now();
            let env = Environment::new(side, side, 20.0, obstacles).unwrap();
            let e_ms = t.elapsed().as_secs_f64() * 1e3;
            if !(env.point_clear(a) && env.point_clear(b)) {
                continue;
            }
            done += 1;
            env_ms.push(e_ms);
            let spec = registry().iter().find(|s| s.name == "tangent").unwrap();
            let (_, mut planner): (_, Box<dyn Planner>) = spec.instantiate(&[]).unwrap();
            let ctx = LegContext::default();
            let t = Instant::now();
            planner.prepare(&env, &ctx).unwrap();
            let first = planner.plan(&env, a, b, &ctx);
            cold.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let again = planner.plan(&env, a, b, &ctx);
            warm.push(t.elapsed().as_secs_f64() * 1e3);
            assert_eq!(first.status.as_str(), again.status.as_str());
            exp.push(first.stats.expansions as f64);
            checks.push(first.stats.collision_checks as f64);
            if std::env::var_os("SITE_SCALE_VERBOSE").is_some() {
                println!("  seed {seed}: cold {:.2} ms, warm {:.2} ms, {} expansions, {} pushes, {} checks", cold[cold.len() - 1], warm[warm.len() - 1], first.stats.expansions, first.stats.edges, first.stats.collision_checks);
            }
        }
        let (c, w) = (median(cold), median(warm));
        let growth = last.map_or(String::new(), |(lc, lw)| {
            format!("  x{:.1} cold, x{:.1} warm", c / lc, w / lw)
        });
        last = Some((c, w));
        println!(
            "{n:>7} {side:>9.0} {:>11.2} {c:>11.2} {w:>11.2} {:>9.0} {:>9.0}{growth}",
            median(env_ms),
            median(exp),
            median(checks)
        );
    }
}
