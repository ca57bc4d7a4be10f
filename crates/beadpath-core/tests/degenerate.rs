//! `tangent` at the degenerate cases a site produces: vertices exactly at the
//! clearance from a circle, a polygon edge or a polygon corner, both vertices on
//! the same inflated obstacle. Each length is checked against a closed form.

use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{rect, SplitMix64};
use beadpath_core::geometry::{Point, Polygon};
use beadpath_core::planning::PlanStatus;
use beadpath_core::structure::{plan_structure, PlanOptions, Structure, StructurePlan};
use std::f64::consts::PI;

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn circle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle {
        center: p(x, y),
        radius: r,
    }
}

fn plan(
    obstacles: Vec<Obstacle>,
    clearance: f64,
    a: Point,
    b: Point,
    planner: &str,
) -> StructurePlan {
    let env = Environment::new(800.0, 800.0, clearance, obstacles).unwrap();
    let s = Structure {
        vertices: vec![a, b],
        closed: false,
    };
    plan_structure(&env, &s, planner, &[], &PlanOptions::default()).unwrap()
}

fn length(plan: &StructurePlan) -> f64 {
    plan.legs[0].plan.path.length()
}

/// Arc from a point on a circle, then the tangent to an outside point: the shortest
/// path from `(100, 100)` around a disc of radius `R` centred at `(100, 140)`.
fn around(center: Point, r: f64, goal: Point, start_angle: f64) -> f64 {
    let v = goal - center;
    let d = v.norm();
    let depart = v.angle() - (r / d).acos();
    let sweep = (depart - start_angle).rem_euclid(2.0 * PI);
    r * sweep + (d * d - r * r).sqrt()
}

#[test]
fn start_exactly_at_the_clearance_of_a_circle() {
    // the reproduction: the start (100, 100) is exactly 20 mm from the circle
    let want = around(p(100.0, 140.0), 40.0, p(700.0, 700.0), -PI / 2.0);
    for extra in [vec![], vec![circle(400.0, 40.0, 10.0)]] {
        let mut obs = vec![circle(100.0, 140.0, 20.0)];
        obs.extend(extra);
        let r = plan(obs, 20.0, p(100.0, 100.0), p(700.0, 700.0), "tangent");
        assert_eq!(r.status, PlanStatus::Exact, "{}", r.legs[0].plan.reason);
        assert!((length(&r) - want).abs() < 1e-6, "{} vs {want}", length(&r));
    }
}

#[test]
fn goal_exactly_at_the_clearance_of_a_circle() {
    let want = around(p(100.0, 140.0), 40.0, p(700.0, 700.0), -PI / 2.0);
    let r = plan(
        vec![circle(100.0, 140.0, 20.0)],
        20.0,
        p(700.0, 700.0),
        p(100.0, 100.0),
        "tangent",
    );
    assert_eq!(r.status, PlanStatus::Exact, "{}", r.legs[0].plan.reason);
    assert!((length(&r) - want).abs() < 1e-6, "{} vs {want}", length(&r));
}

#[test]
fn both_vertices_on_one_inflated_circle() {
    // opposite points of the inflated circle: half of it, either way
    let r = plan(
        vec![circle(400.0, 400.0, 80.0)],
        20.0,
        p(400.0, 300.0),
        p(400.0, 500.0),
        "tangent",
    );
    assert_eq!(r.status, PlanStatus::Exact, "{}", r.legs[0].plan.reason);
    assert!((length(&r) - PI * 100.0).abs() < 1e-6, "{}", length(&r));
}

#[test]
fn vertices_exactly_at_the_clearance_of_polygon_edges() {
    let square = Obstacle::Polygon(Polygon::new(vec![
        p(300.0, 300.0),
        p(400.0, 300.0),
        p(400.0, 400.0),
        p(300.0, 400.0),
    ]));
    // below the bottom edge to above the top edge: along the offset boundary
    let r = plan(
        vec![square],
        20.0,
        p(350.0, 280.0),
        p(350.0, 420.0),
        "tangent",
    );
    assert_eq!(r.status, PlanStatus::Exact, "{}", r.legs[0].plan.reason);
    let want = 50.0 + PI * 10.0 + 100.0 + PI * 10.0 + 50.0;
    assert!((length(&r) - want).abs() < 1e-6, "{} vs {want}", length(&r));
}

#[test]
fn vertices_exactly_at_the_clearance_of_polygon_corners() {
    let square = Obstacle::Polygon(Polygon::new(vec![
        p(300.0, 300.0),
        p(400.0, 300.0),
        p(400.0, 400.0),
        p(300.0, 400.0),
    ]));
    // from 20 mm off the lower-left corner (on its diagonal) to 20 mm off the
    // upper-right one: an eighth of a corner arc, an offset edge, a quarter arc...
    let s = 20.0 / 2f64.sqrt();
    let r = plan(
        vec![square],
        20.0,
        p(300.0 - s, 300.0 - s),
        p(400.0 + s, 400.0 + s),
        "tangent",
    );
    assert_eq!(r.status, PlanStatus::Exact, "{}", r.legs[0].plan.reason);
    let want = PI * 20.0 / 4.0 + 100.0 + PI * 20.0 / 2.0 + 100.0 + PI * 20.0 / 4.0;
    // the straight diagonal would cut the square: around it, either side
    assert!((length(&r) - want).abs() < 1e-6, "{} vs {want}", length(&r));
}

#[test]
fn through_a_gap_of_exactly_twice_the_clearance() {
    // two point obstacles 40 mm apart, clearance 20: their inflated discs touch at
    // (400, 400); the shortest path bends through that point (an S: clockwise on the
    // lower disc, counter-clockwise on the upper one), point-symmetric about it
    let obs = vec![circle(400.0, 380.0, 0.0), circle(400.0, 420.0, 0.0)];
    let (s, c, r) = (p(300.0, 350.0), p(400.0, 380.0), 20.0);
    let d = s.dist(c);
    let half =
        (d * d - r * r).sqrt() + r * ((s - c).angle() + 2.0 * PI - (r / d).acos() - PI / 2.0);
    let want = 2.0 * half;
    let r = plan(obs.clone(), 20.0, s, p(500.0, 450.0), "tangent");
    assert_eq!(r.status, PlanStatus::Exact, "{}", r.legs[0].plan.reason);
    assert!((length(&r) - want).abs() < 1e-6, "{} vs {want}", length(&r));
    // straight through the contact point
    let r = plan(obs, 20.0, p(300.0, 400.0), p(500.0, 400.0), "tangent");
    assert!((length(&r) - 200.0).abs() < 1e-9, "{}", length(&r));
}

#[test]
fn between_a_wall_and_a_column_exactly_twice_the_clearance_apart() {
    // wall top at y = 340, column of radius 20 centred at (400, 400): the gap is 40 mm
    // = 2 c, so the path under the column touches the wall's clearance at (400, 360)
    let obs = vec![rect(200.0, 300.0, 600.0, 340.0), circle(400.0, 400.0, 20.0)];
    let (s, c, r) = (p(300.0, 380.0), p(400.0, 400.0), 40.0);
    let d = s.dist(c);
    let depart = (s - c).angle() + 2.0 * PI + (r / d).acos(); // the lower tangent point
    let sweep = 2.0 * (1.5 * PI - depart);
    let want = 2.0 * (d * d - r * r).sqrt() + r * sweep;
    let plan = plan(obs, 20.0, s, p(500.0, 380.0), "tangent");
    assert_eq!(
        plan.status,
        PlanStatus::Exact,
        "{}",
        plan.legs[0].plan.reason
    );
    assert!(
        (length(&plan) - want).abs() < 1e-6,
        "{} vs {want}",
        length(&plan)
    );
}

#[test]
fn through_a_contact_onto_the_disc_the_goal_lies_on() {
    // the soundness run's touching_discs scene 2747 (seed 2026008825), leg 2: a column
    // of circles whose inflated discs touch; the goal lies exactly c right of one of
    // them, and the shortest path passes the contact below it and follows that disc
    let column = (0..15).map(|k| {
        let y = -18.0 + 24.0 * f64::from(k);
        circle(102.0, y, if k == 0 { 31.0 } else { 7.0 })
    });
    let rest = [
        (115.0, 137.0, 2.0),
        (115.0, 152.0, 3.0),
        (143.0, 264.0, 7.0),
        (143.0, 290.0, 9.0),
        (83.0, 214.0, 1.0),
        (83.0, 225.0, 0.0),
    ];
    let obs: Vec<Obstacle> = column
        .chain(rest.iter().map(|&(x, y, r)| circle(x, y, r)))
        .collect();
    let (a, b) = (p(18.0, 78.0), p(114.0, 174.0));
    let env = Environment::new(150.0, 324.0, 5.0, obs).unwrap();
    let s = Structure {
        vertices: vec![a, b],
        closed: false,
    };
    let t = plan_structure(&env, &s, "tangent", &[], &PlanOptions::default()).unwrap();
    assert_eq!(t.status, PlanStatus::Exact, "{}", t.legs[0].plan.reason);
    let d = plan_structure(&env, &s, "dijkstra", &[], &PlanOptions::default()).unwrap();
    assert_eq!(d.status, PlanStatus::Exact);
    assert!(
        length(&t) <= length(&d) + 1e-6,
        "{} > {}",
        length(&t),
        length(&d)
    );
}

#[test]
fn along_a_corridor_exactly_twice_the_clearance_wide() {
    // two walls 40 mm apart, clearance 20: only the corridor's centre line is clear
    let obs = vec![
        rect(100.0, 300.0, 700.0, 380.0),
        rect(100.0, 420.0, 700.0, 500.0),
    ];
    let plan = plan(obs, 20.0, p(50.0, 400.0), p(750.0, 400.0), "tangent");
    assert_eq!(
        plan.status,
        PlanStatus::Exact,
        "{}",
        plan.legs[0].plan.reason
    );
    assert!((length(&plan) - 700.0).abs() < 1e-9, "{}", length(&plan));
}

/// Scenes degenerate on purpose: every vertex exactly at the clearance from an
/// obstacle, and pairs of obstacles whose inflated discs touch. `tangent` must find a
/// path whenever another planner finds a clear one, and never a longer one.
#[test]
fn degenerate_scenes_against_the_other_planners() {
    let c = 10.0;
    let (mut exact, mut without) = (0, 0);
    for seed in 0..120u64 {
        let mut rng = SplitMix64(seed * 7919 + 1);
        let mut obs = Vec::new();
        for _ in 0..6 {
            let (x, y, r) = (
                rng.range(60.0, 340.0),
                rng.range(60.0, 340.0),
                rng.range(0.0, 25.0),
            );
            obs.push(circle(x, y, r));
            if rng.unit() < 0.5 {
                // a second circle whose inflated disc touches this one's
                let (a, r2) = (rng.range(0.0, 2.0 * PI), rng.range(0.0, 15.0));
                let d = r + r2 + 2.0 * c;
                obs.push(circle(x + d * a.cos(), y + d * a.sin(), r2));
            }
        }
        let on = |rng: &mut SplitMix64, o: &Obstacle| {
            let Obstacle::Circle { center, radius } = o else {
                unreachable!()
            };
            let a = rng.range(0.0, 2.0 * PI);
            *center + Point::new(a.cos(), a.sin()) * (radius + c)
        };
        let (i, j) = (
            (seed as usize) % obs.len(),
            (seed as usize * 3 + 1) % obs.len(),
        );
        let (a, b) = (on(&mut rng, &obs[i]), on(&mut rng, &obs[j]));
        let env = Environment::new(400.0, 400.0, c, obs.clone()).unwrap();
        if !(env.point_clear(a) && env.point_clear(b)) || a.dist(b) < 1.0 {
            continue; // the vertex landed inside another obstacle's clearance
        }
        let s = Structure {
            vertices: vec![a, b],
            closed: false,
        };
        let run = |planner: &str, params: &[(String, f64)]| {
            plan_structure(&env, &s, planner, params, &PlanOptions::default()).unwrap()
        };
        let t = run("tangent", &[]);
        let fine = [("grid_size".to_string(), 2.0)];
        for (name, params) in [
            ("theta_star", &fine[..]),
            ("astar", &fine[..]),
            ("informed_rrt_star", &[][..]),
        ] {
            let o = run(name, params);
            if o.status == PlanStatus::Exact {
                assert_eq!(
                    t.status,
                    PlanStatus::Exact,
                    "seed {seed}: {name} found {} mm, tangent: {}",
                    length(&o),
                    t.legs[0].plan.reason
                );
                assert!(
                    length(&t) <= length(&o) + 1e-6,
                    "seed {seed}: tangent {} > {name} {}",
                    length(&t),
                    length(&o)
                );
            }
        }
        if t.status == PlanStatus::Exact {
            exact += 1;
        } else {
            without += 1;
        }
    }
    assert!(exact > 40, "{exact} exact, {without} without a path");
}
