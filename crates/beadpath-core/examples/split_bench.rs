//! The split site (`beadpath_core::fixtures::split_site`): a thin polygon across a
//! site at the paper's density, the open wall's two vertices on either side of it.
//! `tangent` plans the leg once per size, with its disconnection certificate on and
//! off (`TangentPlanner::with_split_check`), and prints the status, the wall time, the
//! expansions and how many times the certificate ran.
//!
//! `cargo run --release -p beadpath-core --example split_bench -- [on|off|both] [n...]`
//! (defaults: both, n = 64 256 1024).
use beadpath_core::fixtures::split_site;
use beadpath_core::planners::exact::tangent::{SplitCheck, TangentPlanner};
use beadpath_core::planning::{LegContext, Planner};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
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
