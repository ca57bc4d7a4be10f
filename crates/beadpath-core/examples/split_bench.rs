//! The split site (`beadpath_core::fixtures::split_site`): a thin polygon across a
//! site at the paper's density, the open wall's two vertices on either side of it.
//! `tangent` plans the leg once per size, with its disconnection certificate on and
//! off (`TangentPlanner::with_split_check`), and prints the status, the wall time, the
//! expansions and how many times the certificate ran.
//!
//! `cargo run --release -p beadpath-core --example split_bench -- [on|off|both] [n...]`
//! (defaults: both, n = 64 256 1024). With `feasible` first: 200 random legs (400 to
//! 800 mm, `fixtures::clear_leg`) on a site of `n` points at the same density with no
//! polygon, one planner kept across them, certificate off then on, alternated over 5
//! rounds: the total time of each and how many legs ran the certificate.
use beadpath_core::env::Environment;
use beadpath_core::fixtures::{clear_leg, random_points, split_site, SplitMix64};
use beadpath_core::planners::exact::tangent::{SplitCheck, TangentPlanner};
use beadpath_core::planning::{LegContext, Planner};
use std::time::Instant;

/// Feasible site-scale legs with the certificate off and on, alternated.
fn feasible(n: usize) {
    let side = 800.0 * (n as f64 / 64.0).sqrt();
    let env = Environment::new(side, side, 20.0, random_points(n, side, side, 1)).unwrap();
    let mut rng = SplitMix64(5);
    let legs: Vec<_> = (0..200).map(|_| clear_leg(&env, side, &mut rng)).collect();
    let ctx = LegContext::default();
    let mut total = [0.0f64; 2];
    let mut checks = [0u64; 2];
    let mut exact = [0usize; 2];
    for _round in 0..5 {
        for (k, when) in [SplitCheck::Off, SplitCheck::Costly]
            .into_iter()
            .enumerate()
        {
            let mut p = TangentPlanner::new(0.0).with_split_check(when);
            p.prepare(&env, &ctx).expect("prepared");
            let t0 = Instant::now();
            exact[k] = legs
                .iter()
                .filter(|&&(a, b)| p.plan(&env, a, b, &ctx).status.as_str() == "exact")
                .count();
            total[k] += t0.elapsed().as_secs_f64();
            checks[k] += p.split_checks();
        }
    }
    for (k, name) in ["off", "on"].into_iter().enumerate() {
        println!(
            "feasible n {n} side {side:.0}: certificate {name:<3} 5 x 200 legs {:.4} s, \
             {} exact, certificate ran {} times",
            total[k], exact[k], checks[k]
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("feasible") {
        let n = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1024);
        feasible(n);
        return;
    }
    let modes: Vec<bool> = match args.first().map(String::as_str) {
        Some("on") => vec![true],
        Some("off") => vec![false],
        _ => vec![false, true],
    };
    let mut ns: Vec<usize> = args.iter().filter_map(|s| s.parse().ok()).collect();
    if ns.is_empty() {
        ns = vec![64, 256, 1024];
    }
    let ctx = LegContext::default();
    for &n in &ns {
        let (env, a, b) = split_site(n, 1);
        for &on in &modes {
            let when = if on {
                SplitCheck::Costly
            } else {
                SplitCheck::Off
            };
            let mut p = TangentPlanner::new(0.0).with_split_check(when);
            let t0 = Instant::now();
            p.prepare(&env, &ctx).expect("prepared");
            let plan = p.plan(&env, a, b, &ctx);
            let s = t0.elapsed().as_secs_f64();
            println!(
                "n {n:>5} side {:>6.0} certificate {:<3}  {:<10} {s:>9.4} s  expansions {:>8}  \
                 checks {}",
                env.width(),
                if on { "on" } else { "off" },
                plan.status.as_str(),
                plan.stats.expansions,
                p.split_checks()
            );
            println!("    {}", plan.reason);
        }
    }
}
