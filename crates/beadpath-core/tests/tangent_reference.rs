//! The optimised `tangent` planner against the verbatim earlier implementation
//! (`common/reference.rs`, the test oracle): same status, same reason, same length, on
//! random dense scenes, on the paper's point fields, and when the lists kept from one
//! environment must not serve another.

mod common;

use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{clear_point, random_scene as scene, SplitMix64 as Rng};
use beadpath_core::geometry::Point;
use beadpath_core::path::Element;
use beadpath_core::planners::exact::tangent::TangentPlanner;
use beadpath_core::planning::{LegContext, PlanStatus, Planner};
use common::reference::ReferencePlanner;

/// Plan `legs` legs of one scene with one planner of each kind (the new one
/// keeps its lists across the legs); compare every answer. Returns the number
/// of exact legs.
fn compare(env: &Environment, legs: &[(Point, Point)], min_radius: f64) -> usize {
    let ctx = LegContext::default();
    let mut new = TangentPlanner::new(min_radius);
    new.prepare(env, &ctx).unwrap();
    let mut exact = 0;
    for &(a, b) in legs {
        let mut old = ReferencePlanner::new(min_radius);
        old.prepare(env, &ctx).unwrap();
        let (po, pn) = (old.plan(env, a, b, &ctx), new.plan(env, a, b, &ctx));
        assert_eq!(
            po.status, pn.status,
            "{a:?} -> {b:?}: {} / {}",
            po.reason, pn.reason
        );
        assert_eq!(po.reason, pn.reason, "{a:?} -> {b:?}");
        if po.status == PlanStatus::Exact {
            let (lo, ln) = (po.path.length(), pn.path.length());
            assert!(
                (lo - ln).abs() <= 1e-9 * lo.max(1.0),
                "{a:?} -> {b:?}: reference {lo}, new {ln}"
            );
            let (first, last) = (&pn.path.elements[0], pn.path.elements.last().unwrap());
            assert!(first.start().dist(a) < 1e-9 && last.end().dist(b) < 1e-9);
            for e in &pn.path.elements {
                match e {
                    Element::Line(s) => assert!(env.segment_clear(s.a, s.b)),
                    Element::Arc(arc) => assert!(env.arc_clear(arc)),
                }
            }
            exact += 1;
        }
    }
    exact
}

#[test]
fn same_answers_as_the_reference_on_dense_small_scenes() {
    let mut rng = Rng(7);
    let (mut legs, mut exact) = (0, 0);
    for i in 0..300 {
        let n = 20 + (rng.unit() * 220.0) as usize;
        let c = if i % 10 == 0 {
            0.0
        } else {
            rng.range(1.0, 8.0)
        };
        let env = scene(&mut rng, 200.0, n, c, true);
        let pts: Vec<Point> = (0..3).filter_map(|_| clear_point(&mut rng, &env)).collect();
        let pairs: Vec<(Point, Point)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
        let min_radius = if i % 7 == 3 {
            c + rng.range(1.0, 6.0)
        } else {
            0.0
        };
        exact += compare(&env, &pairs, min_radius);
        legs += pairs.len();
    }
    eprintln!("{legs} legs, {exact} exact");
    assert!(
        legs > 400 && exact > 150 && legs - exact > 50,
        "{legs} legs, {exact} exact"
    );
}

#[test]
fn same_answers_as_the_reference_on_paper_scenes() {
    let mut rng = Rng(11);
    let mut exact = 0;
    for n in [64usize, 256, 1024] {
        for _ in 0..4 {
            let mut obstacles = Vec::new();
            for _ in 0..n {
                let center = Point::new(rng.range(0.0, 800.0), rng.range(0.0, 800.0));
                obstacles.push(Obstacle::Circle {
                    center,
                    radius: 0.0,
                });
            }
            let env = Environment::new(800.0, 800.0, 10.0, obstacles).unwrap();
            let pts: Vec<Point> = (0..4).filter_map(|_| clear_point(&mut rng, &env)).collect();
            let pairs: Vec<(Point, Point)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
            exact += compare(&env, &pairs, 0.0);
        }
    }
    eprintln!("{exact} exact");
    assert!(exact > 20, "{exact} exact");
}

#[test]
fn same_answers_as_the_reference_on_larger_sites() {
    // sites at the paper's density whose centres all lie inside the workspace, so
    // the far rings of the lists are visited by sectors; points, circles and some
    // polygons, legs across the site
    let mut rng = Rng(29);
    let mut exact = 0;
    for (n, polygons) in [(2048usize, false), (2048, true), (4096, true)] {
        let w = 800.0 * (n as f64 / 64.0).sqrt();
        let mut obstacles = Vec::new();
        for _ in 0..n {
            let center = Point::new(rng.range(0.0, w), rng.range(0.0, w));
            if polygons && rng.unit() < 0.05 {
                let r = rng.range(5.0, 40.0);
                let v: Vec<Point> = (0..4)
                    .map(|i| {
                        let a = std::f64::consts::FRAC_PI_2 * f64::from(i) + rng.range(0.0, 0.5);
                        let p = center + Point::from_angle(a) * r;
                        Point::new(p.x.clamp(0.0, w * 0.999), p.y.clamp(0.0, w * 0.999))
                    })
                    .collect();
                let poly = beadpath_core::geometry::Polygon::new(v);
                if poly.is_simple() {
                    obstacles.push(Obstacle::Polygon(poly));
                }
            } else {
                let radius = if rng.unit() < 0.7 {
                    0.0
                } else {
                    rng.range(0.0, 25.0)
                };
                obstacles.push(Obstacle::Circle { center, radius });
            }
        }
        let env = Environment::new(w, w, 20.0, obstacles).unwrap();
        let pts: Vec<Point> = (0..4).filter_map(|_| clear_point(&mut rng, &env)).collect();
        let pairs: Vec<(Point, Point)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
        exact += compare(&env, &pairs, 0.0);
    }
    eprintln!("{exact} exact");
    assert!(exact >= 5, "{exact} exact");
}

#[test]
fn kept_lists_follow_the_environment() {
    // prepare on one scene, plan on another of the same size and clearance: the
    // lists kept from the first must not be used for the second
    let mut rng = Rng(17);
    let ctx = LegContext::default();
    for _ in 0..10 {
        let a = scene(&mut rng, 200.0, 120, 5.0, false);
        let b = scene(&mut rng, 200.0, 120, 5.0, false);
        let (Some(p), Some(q)) = (clear_point(&mut rng, &b), clear_point(&mut rng, &b)) else {
            continue;
        };
        let mut new = TangentPlanner::new(0.0);
        new.prepare(&a, &ctx).unwrap();
        if let (Some(pa), Some(qa)) = (clear_point(&mut rng, &a), clear_point(&mut rng, &a)) {
            let _ = new.plan(&a, pa, qa, &ctx);
        }
        let mut old = ReferencePlanner::new(0.0);
        old.prepare(&b, &ctx).unwrap();
        let (po, pn) = (old.plan(&b, p, q, &ctx), new.plan(&b, p, q, &ctx));
        assert_eq!(po.status, pn.status);
        assert!((po.path.length() - pn.path.length()).abs() <= 1e-9 * po.path.length().max(1.0));
    }
}
