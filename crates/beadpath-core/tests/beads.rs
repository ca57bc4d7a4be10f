//! The printed bead as an obstacle (`PlanOptions::avoid_beads`): every planner plans
//! each leg around the beads printed before it; no plan it makes has an overlap;
//! where avoidance is impossible the leg says so; `tangent` stays the shortest.

use beadpath_core::beads::bead_obstacles;
use beadpath_core::crossing::first_overlap;
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{self, SplitMix64};
use beadpath_core::geometry::Point;
use beadpath_core::path::Toolpath;
use beadpath_core::planning::{registry, Cause, PlanStatus};
use beadpath_core::structure::{plan_structure, PlanOptions, Structure, StructurePlan};

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn avoiding(w: f64) -> PlanOptions {
    PlanOptions {
        bead_width: Some(w),
        avoid_beads: true,
        seed: 1,
        ..PlanOptions::default()
    }
}

/// The paths of the exact legs (empty for the others), in order.
fn paths(plan: &StructurePlan) -> Vec<Toolpath> {
    plan.legs
        .iter()
        .map(|l| {
            if l.plan.status == PlanStatus::Exact {
                l.plan.path.clone()
            } else {
                Toolpath::default()
            }
        })
        .collect()
}

fn assert_no_overlap(plan: &StructurePlan, s: &Structure, w: f64, what: &str) {
    let ps = paths(plan);
    let refs: Vec<&Toolpath> = ps.iter().collect();
    let o = first_overlap(&refs, &s.vertices, s.closed, w);
    assert_eq!(o, None, "{what}: {:?}", o);
    for leg in &plan.legs {
        // a leg without a path has no points and no metrics
        if leg.plan.status != PlanStatus::Exact {
            assert!(leg.points.is_empty() && leg.metrics.is_none(), "{what}");
        }
    }
}

/// A closed zigzag: the last leg's straight line crosses the diagonal (leg 1); around
/// the beads it detours round vertex 1, and every planner that finds it keeps apart.
fn zigzag() -> Structure {
    Structure {
        vertices: vec![
            p(100.0, 100.0),
            p(600.0, 100.0),
            p(100.0, 400.0),
            p(600.0, 400.0),
        ],
        closed: true,
    }
}

#[test]
fn the_closed_zigzag_detours_around_the_diagonal() {
    let env = Environment::new(800.0, 800.0, 20.0, vec![]).unwrap();
    let s = zigzag();
    let w = 20.0;
    // without avoidance the last leg crosses the diagonal
    let plain = plan_structure(
        &env,
        &s,
        "tangent",
        &[],
        &PlanOptions {
            bead_width: Some(w),
            ..PlanOptions::default()
        },
    )
    .unwrap();
    assert_eq!(plain.legs[3].plan.cause, Cause::SelfCrossing);
    for planner in [
        "tangent",
        "astar",
        "theta_star",
        "prm",
        "rrt_connect",
        "rrt_star",
    ] {
        let plan = plan_structure(&env, &s, planner, &[], &avoiding(w)).unwrap();
        assert_no_overlap(&plan, &s, w, planner);
        if planner == "tangent" || planner == "astar" || planner == "theta_star" {
            assert_eq!(
                plan.status,
                PlanStatus::Exact,
                "{planner}: {:?}",
                plan.legs[3].plan.reason
            );
        }
        let diagonal = plan.legs[1].plan.status == PlanStatus::Exact;
        if diagonal && plan.legs[3].plan.status == PlanStatus::Exact {
            // a detour: longer than the straight line
            let straight = s.vertices[3].dist(s.vertices[0]);
            assert!(
                plan.legs[3].plan.path.length() > straight + 50.0,
                "{planner}"
            );
        }
    }
}

/// A wall of bead across the whole workspace: the leg that would cross it is
/// infeasible, because of the bead (`tangent`'s proof), or failed for the others.
#[test]
fn a_leg_walled_off_by_a_bead_is_infeasible() {
    let env = Environment::new(800.0, 800.0, 20.0, vec![]).unwrap();
    let s = Structure {
        vertices: vec![
            p(0.0, 400.0),
            p(800.0, 400.0),
            p(400.0, 600.0),
            p(400.0, 200.0),
        ],
        closed: false,
    };
    let plan = plan_structure(&env, &s, "tangent", &[], &avoiding(20.0)).unwrap();
    let leg = &plan.legs[2].plan;
    assert_eq!(
        (leg.status, leg.cause),
        (PlanStatus::Infeasible, Cause::SelfCrossing),
        "{}",
        leg.reason
    );
    assert_eq!(plan.status, PlanStatus::Infeasible);
    for planner in ["astar", "prm"] {
        let plan = plan_structure(&env, &s, planner, &[], &avoiding(20.0)).unwrap();
        let leg = &plan.legs[2].plan;
        assert_ne!(leg.status, PlanStatus::Exact, "{planner}");
        assert_eq!(leg.cause, Cause::SelfCrossing, "{planner}: {}", leg.reason);
    }
    // a vertex on an earlier bead: infeasible at once
    let s = Structure {
        vertices: vec![
            p(100.0, 400.0),
            p(700.0, 400.0),
            p(400.0, 600.0),
            p(400.0, 410.0),
        ],
        closed: false,
    };
    let plan = plan_structure(&env, &s, "astar", &[], &avoiding(20.0)).unwrap();
    let leg = &plan.legs[2].plan;
    assert_eq!(
        (leg.status, leg.cause),
        (PlanStatus::Infeasible, Cause::SelfCrossing)
    );
    assert!(leg.reason.contains("bead of leg 0"), "{}", leg.reason);
}

/// `tangent` around the beads is `tangent` among the same beads given as plain
/// obstacles: the same shortest length.
#[test]
fn tangent_stays_optimal() {
    let w = 20.0;
    for (k, s) in [zigzag(), fixtures::hexagon()].into_iter().enumerate() {
        let base = fixtures::paper_env(64, 20.0, 3 + k as u64);
        let plan = plan_structure(&base, &s, "tangent", &[], &avoiding(w)).unwrap();
        let ps = paths(&plan);
        let refs: Vec<&Toolpath> = ps.iter().collect();
        for (i, leg) in plan.legs.iter().enumerate().skip(1) {
            if leg.plan.status != PlanStatus::Exact {
                continue;
            }
            // a leg planned alone kept the rule: it is clear of the beads cut at the
            // largest zones too, so the shortest among them is as long
            let cuts = leg.bead_cuts.unwrap_or((10.0 * w, 10.0 * w));
            let beads = bead_obstacles(&refs, &s.vertices, s.closed, i, (w, 20.0), cuts);
            let mut all: Vec<Obstacle> = base.obstacles().to_vec();
            all.extend(beads);
            let e = Environment::new(800.0, 800.0, 20.0, all).unwrap();
            let one = Structure {
                vertices: vec![leg.start, leg.goal],
                closed: false,
            };
            let alone = plan_structure(&e, &one, "tangent", &[], &PlanOptions::default()).unwrap();
            assert_eq!(alone.status, PlanStatus::Exact);
            let (a, b) = (leg.plan.path.length(), alone.legs[0].plan.path.length());
            assert!(
                (a - b).abs() <= 1e-9 * a,
                "structure {k} leg {i}: {a} vs {b}"
            );
        }
    }
}

/// Every planner on random scenes, open and closed: no plan around the beads has an
/// overlap, and legs without a path say why.
#[test]
fn no_planner_overlaps_around_the_beads() {
    let mut rng = SplitMix64(17);
    let mut exact = 0;
    for case in 0..6 {
        let env = fixtures::random_scene(&mut rng, 800.0, 40 + 20 * case, 20.0, case % 2 == 1);
        let mut vs = Vec::new();
        while vs.len() < 5 {
            if let Some(v) = fixtures::clear_point(&mut rng, &env) {
                vs.push(v);
            }
        }
        let s = Structure {
            vertices: vs,
            closed: case % 3 != 0,
        };
        for spec in registry() {
            let plan = plan_structure(&env, &s, spec.name, &[], &avoiding(20.0)).unwrap();
            assert_no_overlap(&plan, &s, 20.0, &format!("{} case {case}", spec.name));
            exact += plan
                .legs
                .iter()
                .filter(|l| l.plan.status == PlanStatus::Exact)
                .count();
        }
    }
    assert!(exact > 200, "too few exact legs: {exact}");
}

/// Off by default, and asking for it without a bead width is an error naming it.
#[test]
fn avoid_beads_is_off_by_default_and_needs_a_width() {
    assert!(!PlanOptions::default().avoid_beads);
    let env = Environment::new(800.0, 800.0, 20.0, vec![]).unwrap();
    let options = PlanOptions {
        avoid_beads: true,
        bead_width: None,
        ..PlanOptions::default()
    };
    let e = plan_structure(&env, &zigzag(), "astar", &[], &options).unwrap_err();
    assert!(e.to_string().contains("avoid_beads"), "{e}");
}

/// A site plans around the beads like a fresh plan, and a plan after it on the same
/// site is prepared again when its planner was last prepared on a leg's environment
/// (and only then).
#[test]
fn a_site_plans_around_the_beads_like_a_fresh_plan() {
    let mut site = beadpath_core::site::Site::new(800.0, 800.0, 20.0, vec![]).unwrap();
    let plain = PlanOptions {
        seed: 1,
        ..PlanOptions::default()
    };
    for planner in ["astar", "tangent", "prm"] {
        let env = site.environment().clone();
        let fresh = plan_structure(&env, &zigzag(), planner, &[], &avoiding(20.0)).unwrap();
        let kept = site
            .plan_structure(&zigzag(), planner, &[], &avoiding(20.0))
            .unwrap();
        assert_eq!(kept.toolpath, fresh.toolpath, "{planner}");
        let around = kept.prepared_on != site.environment().id();
        let fresh = plan_structure(&env, &zigzag(), planner, &[], &plain).unwrap();
        let kept = site
            .plan_structure(&zigzag(), planner, &[], &plain)
            .unwrap();
        assert_eq!(kept.toolpath, fresh.toolpath, "{planner}");
        // prepared again exactly when a leg was planned on an environment of its own
        assert_eq!(kept.setup_s > 0.0, around, "{planner}");
    }
}
