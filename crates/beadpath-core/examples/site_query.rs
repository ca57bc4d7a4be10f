//! Repeated leg queries on a prepared site (issue 17's target): `n` random point
//! obstacles at the paper's density (64 per 800 x 800 mm, clearance 20), legs between
//! random clear points 400 to 800 mm apart, on one [`Site`] kept across queries.
//!
//! `cargo run --release -p beadpath-core --example site_query -- [n] [queries] [rounds]`
//! prints the median time of a query through `Site::plan_structure` (the whole leg as a
//! structure: the planner, the exact check, the metrics, the machine points) and of the
//! planner's own query (`Site::query`), once every pair was planned once (lists warm),
//! and of the query from a start moved a little (a new point: its own list is built).
use beadpath_core::fixtures::{clear_leg, random_points, SplitMix64};
use beadpath_core::geometry::Point;
use beadpath_core::site::Site;
use beadpath_core::structure::{PlanOptions, Structure};
use std::time::Instant;

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let n = args.first().copied().unwrap_or(256);
    let k = args.get(1).copied().unwrap_or(200);
    let rounds = args.get(2).copied().unwrap_or(20);
    let side = (n as f64 * 800.0 * 800.0 / 64.0).sqrt();
    let mut site = Site::new(side, side, 20.0, random_points(n, side, side, 1)).unwrap();
    let mut rng = SplitMix64(2);
    let mut pairs = Vec::new();
    while pairs.len() < k {
        pairs.push(clear_leg(site.environment(), side, &mut rng));
    }
    let options = PlanOptions::default();
    let structure = |(a, b): (Point, Point)| Structure {
        vertices: vec![a, b],
        closed: false,
    };
    let t0 = Instant::now();
    let mut exact = 0;
    for &p in &pairs {
        let sp = site
            .plan_structure(&structure(p), "tangent", &[], &options)
            .unwrap();
        exact += usize::from(sp.status == beadpath_core::planning::PlanStatus::Exact);
    }
    println!(
        "n {n}: {k} pairs, {exact} exact; first pass {:.3} ms per query",
        t0.elapsed().as_secs_f64() * 1e3 / k as f64
    );
    // SITE_QUERY_ONLY=1: time the queries only (for a profile)
    let only_query = std::env::var_os("SITE_QUERY_ONLY").is_some();
    let mut whole = Vec::new();
    let mut query = Vec::new();
    for _ in 0..rounds {
        let t0 = Instant::now();
        for &p in pairs.iter().take(if only_query { 0 } else { k }) {
            site.plan_structure(&structure(p), "tangent", &[], &options)
                .unwrap();
        }
        whole.push(t0.elapsed().as_secs_f64() * 1e3 / k as f64);
        let t0 = Instant::now();
        for &(a, b) in &pairs {
            site.query("tangent", &[], (a, b), &options).unwrap();
        }
        query.push(t0.elapsed().as_secs_f64() * 1e3 / k as f64);
    }
    // the same legs from a start moved a little each round (a nozzle's new point: its
    // own list is built anew, the discs' lists are kept)
    let mut moved = Vec::new();
    for r in 1..=rounds {
        let off = Point::new(0.37 * r as f64, 0.21 * r as f64);
        let legs: Vec<(Point, Point)> = pairs
            .iter()
            .map(|&(a, b)| (a + off, b))
            .filter(|&(a, _)| site.environment().point_clear(a))
            .collect();
        let t0 = Instant::now();
        for &(a, b) in &legs {
            site.query("tangent", &[], (a, b), &options).unwrap();
        }
        moved.push(t0.elapsed().as_secs_f64() * 1e3 / legs.len().max(1) as f64);
    }
    moved.sort_by(f64::total_cmp);
    let (mut e, mut p, mut c) = (0, 0, 0);
    for &(a, b) in &pairs {
        let s = site.query("tangent", &[], (a, b), &options).unwrap().stats;
        (e, p, c) = (e + s.expansions, p + s.edges, c + s.collision_checks);
    }
    let k64 = k as u64;
    println!(
        "  per query: {} expansions, {} pushes, {} exact checks",
        e / k64,
        p / k64,
        c / k64
    );
    whole.sort_by(f64::total_cmp);
    query.sort_by(f64::total_cmp);
    println!(
        "  plan_structure median {:.4} ms (least {:.4}); query median {:.4} ms (least {:.4})",
        whole[rounds / 2],
        whole[0],
        query[rounds / 2],
        query[0]
    );
    println!(
        "  query from a new start point median {:.4} ms (least {:.4})",
        moved[rounds / 2],
        moved[0]
    );
}
