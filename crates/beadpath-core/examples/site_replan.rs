//! A re-plan after one obstacle appears on the path (issue 17's target): on a kept
//! [`Site`] (the obstacle inserted, the planner updated or prepared again) against a
//! plan from scratch (a new environment, preparation and search), for `n` random
//! point obstacles at the paper's density (64 per 800 x 800 mm, clearance 20).
//!
//! `cargo run --release -p beadpath-core --example site_replan -- [n] [legs] [planner]`
//! prints the median times (insert, re-plan, scratch) and their ratio, then the same
//! for the re-plan after that obstacle is taken away again; both answers are compared
//! each time (same status, same length).
use beadpath_core::env::Obstacle;
use beadpath_core::fixtures::{clear_leg, random_points, SplitMix64};
use beadpath_core::geometry::Point;
use beadpath_core::path::Element;
use beadpath_core::planning::PlanStatus;
use beadpath_core::site::Site;
use beadpath_core::structure::PlanOptions;
use std::time::Instant;

/// The point `d` mm along `path`.
fn along(path: &[Element], mut d: f64) -> Point {
    for e in path {
        let l = e.length();
        if d <= l {
            let t = if l > 0.0 { d / l } else { 0.0 };
            return match e {
                Element::Line(s) => s.a + (s.b - s.a) * t,
                Element::Arc(a) => a.point_at(t),
            };
        }
        d -= l;
    }
    path.last().map_or(Point::new(0.0, 0.0), Element::end)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(1024);
    let legs: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(30);
    let planner = args.get(2).map_or("tangent", String::as_str);
    let side = (n as f64 * 800.0 * 800.0 / 64.0).sqrt();
    let obstacles = random_points(n, side, side, 1);
    let options = PlanOptions::default();
    let mut rng = SplitMix64(3);
    let (mut ins, mut kept, mut scratch) = (Vec::new(), Vec::new(), Vec::new());
    let (mut gone, mut gone_scratch) = (Vec::new(), Vec::new());
    let mut site = Site::new(side, side, 20.0, obstacles.clone()).unwrap();
    site.repair_searches(true);
    while kept.len() < legs {
        let (a, b) = clear_leg(site.environment(), side, &mut rng);
        let first = site.query(planner, &[], (a, b), &options).unwrap();
        if first.status != PlanStatus::Exact {
            continue;
        }
        let total = first.path.length();
        let from = along(&first.path.elements, 0.4 * total + 20.0);
        let at = along(&first.path.elements, 0.4 * total + 50.0);
        let o = Obstacle::Circle {
            center: at,
            radius: 5.0,
        };
        let t0 = Instant::now();
        let id = site.insert(o.clone()).unwrap();
        let t1 = Instant::now();
        let again = site.query(planner, &[], (from, b), &options).unwrap();
        let t2 = Instant::now();
        let mut all = site.environment().obstacles().to_vec();
        all.truncate(all.len());
        let mut fresh_site = Site::new(side, side, 20.0, all).unwrap();
        let fresh = fresh_site.query(planner, &[], (from, b), &options).unwrap();
        let t3 = Instant::now();
        assert_eq!(again.status, fresh.status, "leg {}", kept.len());
        if again.status == PlanStatus::Exact {
            let (x, y) = (again.path.length(), fresh.path.length());
            assert!((x - y).abs() <= 1e-9 * y, "leg {}: {x} vs {y}", kept.len());
        }
        ins.push((t1 - t0).as_secs_f64() * 1e3);
        kept.push((t2 - t0).as_secs_f64() * 1e3);
        scratch.push((t3 - t2).as_secs_f64() * 1e3);
        // the obstacle taken away again: the re-plan of the same rest of the leg
        let t0 = Instant::now();
        site.remove(id).unwrap();
        let back = site.query(planner, &[], (from, b), &options).unwrap();
        let t1 = Instant::now();
        let mut fresh_site =
            Site::new(side, side, 20.0, site.environment().obstacles().to_vec()).unwrap();
        let fresh = fresh_site.query(planner, &[], (from, b), &options).unwrap();
        let t2 = Instant::now();
        assert_eq!(
            back.status,
            fresh.status,
            "leg {} after the removal",
            kept.len()
        );
        if back.status == PlanStatus::Exact {
            let (x, y) = (back.path.length(), fresh.path.length());
            assert!(
                (x - y).abs() <= 1e-9 * y,
                "leg {} after the removal: {x} vs {y}",
                kept.len()
            );
        }
        gone.push((t1 - t0).as_secs_f64() * 1e3);
        gone_scratch.push((t2 - t1).as_secs_f64() * 1e3);
    }
    // the environment's part of an insert
    let mut env = site.environment().clone();
    let t0 = Instant::now();
    for j in 0..100 {
        let c = Point::new(side * (j as f64 + 0.5) / 100.0, side * 0.5);
        env.push(Obstacle::Circle {
            center: c,
            radius: 5.0,
        })
        .unwrap();
    }
    println!(
        "  Environment::push {:.4} ms each",
        t0.elapsed().as_secs_f64() * 10.0
    );
    let (i, k, s) = (median(&mut ins), median(&mut kept), median(&mut scratch));
    println!(
        "{planner} n {n}: {legs} legs; insert {i:.3} ms, re-plan on the kept site {k:.3} ms (insert included), from scratch {s:.3} ms: x{:.2}",
        s / k
    );
    let (g, gs) = (median(&mut gone), median(&mut gone_scratch));
    println!(
        "{planner} n {n}: after the removal, re-plan on the kept site {g:.3} ms (removal included), from scratch {gs:.3} ms: x{:.2}",
        gs / g
    );
}
