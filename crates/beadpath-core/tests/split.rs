//! `tangent`'s split certificate (`SplitCheck`): on the split site it answers
//! `infeasible` after a few thousand expansions instead of exhausting the tangent graph;
//! everywhere (random scenes, split or not, site kinds, printed beads, the degenerate
//! gaps and corridors) it gives the status and path of the search without it; and it
//! never runs on the paper's headline scenes.

use beadpath_core::beads::layer_bead_obstacles;
use beadpath_core::crossing::BeadLeg;
use beadpath_core::env::kinds::{SiteObstacles, ThickPolyline};
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{
    clear_point, hexagon, open_wall, paper_env, periodic, random_scene, rect, split_site,
    SplitMix64,
};
use beadpath_core::geometry::{Point, Polygon, Segment};
use beadpath_core::path::{Element, Toolpath};
use beadpath_core::planners::exact::tangent::{SplitCheck, TangentPlanner};
use beadpath_core::planning::{LegContext, LegPlan, PlanStatus, Planner};

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

/// The leg planned by a fresh planner with the certificate set to `when`, and how many
/// times it ran.
fn plan_with(env: &Environment, a: Point, b: Point, when: SplitCheck, r: f64) -> (LegPlan, u64) {
    let mut planner = TangentPlanner::new(r).with_split_check(when);
    let plan = planner.plan(env, a, b, &LegContext::default());
    (plan, planner.split_checks())
}

/// The leg with the certificate before the search and without it: the same status and
/// path. Returns the plan with it and whether it proved the leg (`infeasible` with no
/// search at all).
fn same_with_and_without(env: &Environment, a: Point, b: Point) -> (LegPlan, bool) {
    let (on, _) = plan_with(env, a, b, SplitCheck::Always, 0.0);
    let (off, checks) = plan_with(env, a, b, SplitCheck::Off, 0.0);
    assert_eq!(checks, 0);
    assert_eq!(
        on.status, off.status,
        "{a:?} -> {b:?}: {} / {}",
        on.reason, off.reason
    );
    assert_eq!(on.path, off.path, "{a:?} -> {b:?}");
    let proved = on.reason.contains("raster");
    if proved {
        assert_eq!(on.stats.expansions, 0);
    }
    (on, proved)
}

#[test]
fn the_split_site_is_proved_early() {
    let (env, a, b) = split_site(256, 1);
    let (on, checks) = plan_with(&env, a, b, SplitCheck::Costly, 0.0);
    let (off, _) = plan_with(&env, a, b, SplitCheck::Off, 0.0);
    assert_eq!(
        (on.status, off.status),
        (PlanStatus::Infeasible, PlanStatus::Infeasible)
    );
    assert_eq!(checks, 1);
    assert!(
        on.reason.contains("raster of 10 x 10 mm cells"),
        "{}",
        on.reason
    );
    // the polygon (the last obstacle) bounds most of the region: named first
    let wall = env.obstacles().len() - 1;
    assert!(
        on.reason
            .contains(&format!("enclosed by obstacles {wall}, ")),
        "{}",
        on.reason
    );
    assert!(
        on.reason.contains("and the workspace edge"),
        "{}",
        on.reason
    );
    // exhausting the graph expands each disc and sense about once (a state dominated
    // on its disc is not expanded again), so the saving is about x2.4 here
    assert!(
        on.stats.expansions * 2 < off.stats.expansions,
        "{} vs {}",
        on.stats.expansions,
        off.stats.expansions
    );
}

/// With `min_radius` above the clearance the search proves nothing (`failed`); the
/// certificate is a proof whatever the radius: `infeasible`.
#[test]
fn the_certificate_proves_what_a_relaxed_search_cannot() {
    let (env, a, b) = split_site(64, 1);
    let (off, _) = plan_with(&env, a, b, SplitCheck::Off, 30.0);
    assert_eq!(off.status, PlanStatus::Failed, "{}", off.reason);
    let (on, checks) = plan_with(&env, a, b, SplitCheck::Always, 30.0);
    assert_eq!(
        (on.status, checks),
        (PlanStatus::Infeasible, 1),
        "{}",
        on.reason
    );
}

/// Many random small scenes, a third of them crossed by a thin polygon (with a gap of
/// zero, a little less than, exactly, or more than twice the clearance): the status and
/// path with the certificate are those without it, and it proves a good share of the
/// split ones.
#[test]
fn random_scenes_answer_the_same_with_and_without_the_certificate() {
    let mut rng = SplitMix64(2026);
    let (mut legs, mut proved, mut infeasible) = (0, 0, 0);
    for round in 0..240 {
        let (w, c) = (200.0, rng.range(2.0, 8.0));
        let base = random_scene(&mut rng, w, 6 + round % 20, c, true);
        let mut obstacles = base.obstacles().to_vec();
        if round % 3 == 0 {
            let gap = [0.0, 2.0 * c - 0.3, 2.0 * c, 2.0 * c + 0.5][round / 3 % 4];
            let (y0, y1) = (rng.range(60.0, 140.0), rng.range(60.0, 140.0));
            let x = rng.range(30.0, 170.0);
            let t = rng.range(0.5, 3.0);
            let at = |x: f64| y0 + (y1 - y0) * (x + 10.0) / (w + 20.0);
            let piece = |x0: f64, x1: f64| {
                Obstacle::Polygon(Polygon::new(vec![
                    p(x0, at(x0) - t),
                    p(x1, at(x1) - t),
                    p(x1, at(x1) + t),
                    p(x0, at(x0) + t),
                ]))
            };
            if gap == 0.0 {
                obstacles.push(piece(-10.0, w + 10.0));
            } else {
                // the gap measured along x between two vertical ends
                obstacles.push(piece(-10.0, x));
                obstacles.push(piece(x + gap, w + 10.0));
            }
        }
        let env = Environment::new(w, w, c, obstacles).unwrap();
        for _ in 0..4 {
            let (Some(a), Some(b)) = (clear_point(&mut rng, &env), clear_point(&mut rng, &env))
            else {
                continue;
            };
            let (plan, by_raster) = same_with_and_without(&env, a, b);
            legs += 1;
            proved += usize::from(by_raster);
            infeasible += usize::from(plan.status == PlanStatus::Infeasible);
        }
    }
    assert!(legs > 600, "{legs} legs");
    assert!(
        proved * 3 > infeasible && proved > 30,
        "{proved} of {infeasible}"
    );
}

/// Point obstacles exactly twice the clearance apart across the site: the path runs
/// through a contact point of two inflated discs; a vertex exactly at the clearance;
/// a corridor exactly twice the clearance wide.
#[test]
fn degenerate_gaps_answer_the_same() {
    let c = 10.0;
    let row = |angle: f64| -> Vec<Obstacle> {
        let (mid, d) = (p(100.0, 100.0), Point::from_angle(angle));
        (-12..=12)
            .map(|k| Obstacle::Circle {
                center: mid + d * (2.0 * c * f64::from(k)),
                radius: 0.0,
            })
            .collect()
    };
    for angle in [0.0, 0.25, -0.6] {
        let env = Environment::new(200.0, 200.0, c, row(angle)).unwrap();
        let (plan, proved) = same_with_and_without(&env, p(100.0, 20.0), p(100.0, 180.0));
        assert!(!proved, "{angle}: {}", plan.reason);
    }
    // a vertex at exactly the clearance, below a wall across the site
    let env = Environment::new(200.0, 200.0, c, vec![rect(-5.0, 95.0, 205.0, 105.0)]).unwrap();
    let (plan, proved) = same_with_and_without(&env, p(70.0, 95.0 - c), p(100.0, 180.0));
    assert!(
        proved && plan.status == PlanStatus::Infeasible,
        "{}",
        plan.reason
    );
    // ... and beside it, reached along the wall
    let (plan, _) = same_with_and_without(&env, p(70.0, 95.0 - c), p(150.0, 95.0 - c));
    assert_eq!(plan.status, PlanStatus::Exact);
    // a corridor exactly 2c wide through the wall
    for x0 in [80.0, 81.7] {
        let (left, right) = (
            rect(-5.0, 95.0, x0, 105.0),
            rect(x0 + 2.0 * c, 95.0, 205.0, 105.0),
        );
        let env = Environment::new(200.0, 200.0, c, vec![left, right]).unwrap();
        let (plan, proved) = same_with_and_without(&env, p(x0 + c, 20.0), p(x0 + c, 180.0));
        assert!(!proved, "{x0}: {}", plan.reason);
    }
}

/// A site kind lowered by the core (a thick polyline across the site) and printed beads
/// (the obstacles a leg that avoids beads plans among) split the site: proved, and the
/// same status as without the certificate.
#[test]
fn site_kinds_and_printed_beads_split_the_site() {
    let c = 10.0;
    let site = SiteObstacles {
        polylines: vec![ThickPolyline {
            points: vec![p(-10.0, 80.0), p(120.0, 120.0), p(310.0, 90.0)],
            width: 4.0,
            bulges: vec![0.3, 0.0],
            closed: false,
        }],
        ..Default::default()
    };
    let env = Environment::with_site(300.0, 200.0, c, vec![], &site).unwrap();
    let (plan, proved) = same_with_and_without(&env, p(150.0, 20.0), p(150.0, 180.0));
    assert!(
        proved && plan.status == PlanStatus::Infeasible,
        "{}",
        plan.reason
    );

    // an earlier leg's bead from edge to edge, 20 mm wide
    let bead = Toolpath {
        elements: vec![Element::Line(Segment::new(p(0.0, 100.0), p(300.0, 110.0)))],
    };
    let before = [BeadLeg {
        path: &bead,
        ends: (p(0.0, 100.0), p(300.0, 110.0)),
        width: 20.0,
    }];
    let (a, b) = (p(150.0, 20.0), p(150.0, 180.0));
    let obstacles = layer_bead_obstacles(&before, (a, b), 20.0, c, (0.0, 0.0));
    let env = Environment::new(300.0, 200.0, c, obstacles).unwrap();
    let (plan, proved) = same_with_and_without(&env, a, b);
    assert!(
        proved && plan.status == PlanStatus::Infeasible,
        "{}",
        plan.reason
    );
}

/// The paper's headline scenes and feasible legs never pay for the certificate.
#[test]
fn the_headline_scenes_never_run_the_certificate() {
    let ctx = LegContext::default();
    let lattice = Environment::new(800.0, 800.0, 20.0, periodic(8, 16)).unwrap();
    let mut legs = 0;
    for seed in 1..=20 {
        for (env, st) in [
            (paper_env(256, 20.0, seed), open_wall()),
            (paper_env(64, 20.0, seed), hexagon()),
            (lattice.clone(), open_wall()),
            (lattice.clone(), hexagon()),
        ] {
            let mut planner = TangentPlanner::new(0.0);
            planner.prepare(&env, &ctx).unwrap();
            for (a, b) in st.legs() {
                if env.point_clear(a) && env.point_clear(b) {
                    let _ = planner.plan(&env, a, b, &ctx);
                    legs += 1;
                }
            }
            assert_eq!(planner.split_checks(), 0, "seed {seed}");
        }
    }
    assert!(legs > 200);
}
