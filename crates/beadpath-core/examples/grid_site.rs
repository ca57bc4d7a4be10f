//! One leg on a large site with a grid planner kept across queries (the site-scale
//! benchmark in Rust alone): `cargo run --release -p beadpath-core --example grid_site --
//! astar SCENE 3 [cpu] [landmarks=K]`, with SCENE a file in `profile_planner`'s format (first line `width
//! height clearance closed resolution`, then `v x y`, `c x y r`, `k name value` lines;
//! `python -m benchmarks.grid_scale --dump DIR` writes the 16 M-cell site as
//! `DIR/site_16M.txt`). Prints the
//! lattice's build time and each query's time as `... in X ms` lines (the format
//! `benchmarks/alternate.py` reads), with the nodes each query expanded. `cpu` times
//! the thread's time on a core instead of wall time; `landmarks=K` keeps K landmarks on
//! the lattice for A* (its build is then part of `build`, and also printed alone). Each
//! line also gives the process's minor page faults of that step (the operating system's
//! first touch of fresh memory). With four vertices or more, query `k` plans pair `k mod
//! (vertices / 2)`: from vertex `2m` to vertex `2m + 1` (a query on memory a search has
//! used, but along another band of the lattice); with two, every query plans the same leg.
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::planners::grid::{GridPlanner, Heuristic, ASTAR_PARAMS, GRID_PARAMS};
use beadpath_core::planning::{LegContext, Params, Planner};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let planner = args.get(1).map_or("astar", String::as_str);
    let path = args.get(2).expect("a scene file");
    let reps: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(3);
    let on_cpu = args.iter().skip(4).any(|s| s == "cpu");
    let landmarks = args
        .iter()
        .skip(4)
        .find_map(|s| s.strip_prefix("landmarks="))
        .map(|k| k.parse::<f64>().expect("landmarks=K, K a count"));
    let clock = || -> f64 {
        if on_cpu {
            cpu_ns() * 1e-6
        } else {
            START.with(|t| t.elapsed().as_secs_f64() * 1e3)
        }
    };
    let text = std::fs::read_to_string(path).expect("scene file");
    let mut lines = text.lines();
    let head: Vec<f64> = lines
        .next()
        .expect("header line")
        .split_whitespace()
        .map(|t| t.parse().expect("header number"))
        .collect();
    let (mut vertices, mut obstacles, mut params) = (Vec::new(), Vec::new(), Vec::new());
    for line in lines {
        let t: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| -> f64 { t[i].parse().expect("number") };
        match t.first() {
            Some(&"v") => vertices.push(Point::new(num(1), num(2))),
            Some(&"c") => obstacles.push(Obstacle::Circle {
                center: Point::new(num(1), num(2)),
                radius: num(3),
            }),
            Some(&"k") => params.push((t[1].to_string(), num(2))),
            _ => {}
        }
    }
    let env = Environment::new(head[0], head[1], head[2], obstacles).expect("environment");
    let heuristic = if planner == "dijkstra" {
        Heuristic::None
    } else {
        Heuristic::Octile
    };
    let specs: &[_] = if planner == "astar" {
        &ASTAR_PARAMS
    } else {
        &GRID_PARAMS
    };
    params.extend(landmarks.map(|k| ("landmarks".to_string(), k)));
    let params = Params::resolve(planner, specs, &params).expect("grid parameters");
    let mut grid = GridPlanner::new(&params, heuristic);
    let ctx = LegContext::default();
    let (t, f) = (clock(), minor_faults());
    grid.prepare(&env, &ctx).expect("lattice");
    println!(
        "build ({} faults) in {:.3} ms",
        minor_faults() - f,
        clock() - t
    );
    if let Some(marks) = grid.landmarks() {
        println!(
            "landmarks {} ({:.1} MB) in {:.3} ms (wall)",
            marks.count(),
            marks.bytes() as f64 / 1e6,
            marks.build_s() * 1e3
        );
    }
    for k in 0..reps {
        let (t, f) = (clock(), minor_faults());
        let m = 2 * (k % (vertices.len() / 2).max(1));
        let leg = grid.plan(&env, vertices[m], vertices[m + 1], &ctx);
        let (t, f) = (clock() - t, minor_faults() - f);
        println!(
            "query {k} (leg {}, {:?}, {} expansions, {:.1} mm, {f} faults) in {t:.3} ms",
            m / 2,
            leg.status,
            leg.stats.expansions,
            leg.path.length(),
        );
    }
}

thread_local! {
    static START: Instant = Instant::now();
}

/// Nanoseconds this thread has spent on a CPU (first field of its schedstat).
fn cpu_ns() -> f64 {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").expect("schedstat");
    text.split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .expect("schedstat's first field")
}

/// Minor page faults of this process so far (field 10 of `/proc/self/stat`, counted
/// after the command name, which may hold spaces).
fn minor_faults() -> u64 {
    let text = std::fs::read_to_string("/proc/self/stat").expect("stat");
    let (_, fields) = text.rsplit_once(')').expect("stat's command name");
    fields
        .split_whitespace()
        .nth(7)
        .and_then(|t| t.parse().ok())
        .expect("stat's minflt field")
}
