//! Timing of the exact planner `tangent` on the closed hexagon (the paper's preset)
//! among N uniform random point obstacles in 800 x 800, clearance 10 mm, over many
//! seeds: whole structures (through `plan_structure`, `prepare` included) and single
//! legs (the planner called directly on a fresh planner, `prepare` excluded), split by
//! outcome.
//!
//! `cargo run --release -p beadpath-core --example tangent_bench -- [seeds] [reps] [n...]`
//! (defaults: 50 seeds, 5 repetitions per timing (the median is kept), n = 64 1024);
//! `-- [seeds] [reps] headline` times the paper's headline scenes (clearance 20).
//! Scenes are `beadpath_core::fixtures::paper_env`, as in `tests/tangent.rs`, so seed `s`
//! here is seed `s` there.
//!
//! A structure's time is the wall time of `plan_structure` (which also checks each
//! path and computes its metrics); "of which prepare + legs" is the planner's share
//! (`setup_s` plus the legs' `runtime_s`). With `TANGENT_BENCH_SLOW=1` every all-exact
//! structure and every exact leg over 1 ms is listed; with `TANGENT_BENCH_LENGTHS=1`
//! every exact leg's length is printed, to 12 decimals and as its bits in hex (to
//! compare two builds' answers bit for bit).
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{hexagon, open_wall, paper_env, periodic};
use beadpath_core::planners::exact::tangent::TangentPlanner;
use beadpath_core::planning::{LegContext, PlanStatus, Planner};
use beadpath_core::structure::{plan_structure, PlanOptions};
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median of `reps` timings (ms) of `f`.
fn time_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(&mut t)
}

fn summary(name: &str, v: &mut [f64]) {
    if v.is_empty() {
        println!("  {name:<34} none");
        return;
    }
    let n = v.len();
    let med = median(v);
    let sum: f64 = v.iter().sum();
    println!(
        "  {name:<34} n {n:>4}  median {med:>8.3} ms  max {:>8.3} ms  sum {sum:>9.2} ms",
        v[n - 1]
    );
}

/// The paper's headline scenes at clearance 20: the open wall (100,100)-(700,700)
/// among 256 random points, the hexagon among 64 random points, both among a
/// periodic lattice of 128; whole structures, median over seeds (and runs).
fn headline(seeds: u64, reps: usize) {
    let wall = open_wall();
    let lattice: Vec<Obstacle> = periodic(8, 16);
    println!("headline scenes, clearance 20, seeds 1..={seeds}, median of {reps} runs each");
    for (name, st, n) in [
        ("random-open-256", &wall, 256),
        ("random-closed-64", &hexagon(), 64),
        ("periodic-open-128", &wall, 0),
        ("periodic-closed-128", &hexagon(), 0),
    ] {
        let mut t = Vec::new();
        let mut exact = 0;
        for seed in 1..=seeds {
            let env = if n == 0 {
                Environment::new(800.0, 800.0, 20.0, lattice.clone()).unwrap()
            } else {
                paper_env(n, 20.0, seed)
            };
            t.push(time_ms(reps, || {
                let sp = plan_structure(&env, st, "tangent", &[], &PlanOptions::default())
                    .expect("valid input");
                exact += usize::from(sp.status == PlanStatus::Exact);
            }));
            if n == 0 {
                break; // the lattice has no seed
            }
        }
        summary(&format!("{name} ({} all exact)", exact / reps), &mut t);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(50);
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    if args.get(3).map(String::as_str) == Some("headline") {
        headline(seeds, reps);
        return;
    }
    let mut ns: Vec<usize> = args.iter().skip(3).filter_map(|s| s.parse().ok()).collect();
    if ns.is_empty() {
        ns = vec![64, 1024];
    }
    let show_lengths = std::env::var_os("TANGENT_BENCH_LENGTHS").is_some();
    let st = hexagon();
    let ctx = LegContext::default();
    for &n in &ns {
        let (mut s_exact, mut s_blocked, mut s_exhausted) = (Vec::new(), Vec::new(), Vec::new());
        let (mut l_exact, mut l_blocked, mut l_exhausted) = (Vec::new(), Vec::new(), Vec::new());
        let mut prep = Vec::new();
        let mut s_inner = Vec::new();
        let mut expansions = (0u64, 0u64);
        for seed in 1..=seeds {
            let env = paper_env(n, 10.0, seed);
            // whole structure, as a user calls it
            let mut status = PlanStatus::Exact;
            let mut vertex_blocked = false;
            let mut inner = Vec::new();
            let ms = time_ms(reps, || {
                let sp = plan_structure(&env, &st, "tangent", &[], &PlanOptions::default())
                    .expect("valid input");
                status = sp.status;
                vertex_blocked = st.vertices.iter().any(|&v| !env.point_clear(v));
                inner.push((sp.setup_s + sp.legs.iter().map(|l| l.runtime_s).sum::<f64>()) * 1e3);
            });
            match (status, vertex_blocked) {
                (PlanStatus::Exact, _) => {
                    if std::env::var_os("TANGENT_BENCH_SLOW").is_some() {
                        println!("exact structure: n {n} seed {seed}: {ms:.3} ms");
                    }
                    s_exact.push(ms);
                    s_inner.push(median(&mut inner));
                }
                (_, true) => s_blocked.push(ms),
                _ => s_exhausted.push(ms),
            }
            // single legs, planner called directly on a fresh planner (nothing kept
            // from an earlier leg)
            let mut p = TangentPlanner::new(0.0);
            prep.push(time_ms(reps, || p.prepare(&env, &ctx).unwrap()));
            for (k, (a, b)) in st.legs().into_iter().enumerate() {
                let mut plan = None;
                let mut t: Vec<f64> = (0..reps)
                    .map(|_| {
                        let mut p = TangentPlanner::new(0.0);
                        p.prepare(&env, &ctx).unwrap();
                        let t0 = Instant::now();
                        plan = Some(p.plan(&env, a, b, &ctx));
                        t0.elapsed().as_secs_f64() * 1e3
                    })
                    .collect();
                let ms = median(&mut t);
                let plan = plan.unwrap();
                match plan.status {
                    PlanStatus::Exact => {
                        l_exact.push(ms);
                        if std::env::var_os("TANGENT_BENCH_SLOW").is_some() && ms > 1.0 {
                            println!(
                                "slow leg: n {n} seed {seed} leg {k}: {ms:.3} ms, {} expansions, {} checks, length {:.1}, chord {:.1}",
                                plan.stats.expansions,
                                plan.stats.collision_checks,
                                plan.path.length(),
                                a.dist(b)
                            );
                        }
                        expansions.0 += plan.stats.expansions;
                        expansions.1 += 1;
                        if show_lengths {
                            let len = plan.path.length();
                            println!(
                                "len n {n} seed {seed} leg {k} {len:.12} {:016x}",
                                len.to_bits()
                            );
                        }
                    }
                    _ if !(env.point_clear(a) && env.point_clear(b)) => l_blocked.push(ms),
                    _ => {
                        l_exhausted.push(ms);
                        if show_lengths {
                            println!("len n {n} seed {seed} leg {k} none");
                        }
                    }
                }
            }
        }
        println!(
            "hexagon, {n} random point obstacles, clearance 10, seeds 1..={seeds}, median of \
             {reps} runs each"
        );
        summary("structure, all legs exact", &mut s_exact);
        summary("  of which prepare + legs", &mut s_inner);
        summary("structure, a vertex blocked", &mut s_blocked);
        summary("structure, graph exhausted", &mut s_exhausted);
        summary("prepare", &mut prep);
        summary("leg exact", &mut l_exact);
        summary("leg exhausted (enclosed)", &mut l_exhausted);
        summary("leg with a blocked vertex", &mut l_blocked);
        if expansions.1 > 0 {
            println!(
                "  mean expansions per exact leg: {:.0}",
                expansions.0 as f64 / expansions.1 as f64
            );
        }
    }
}
