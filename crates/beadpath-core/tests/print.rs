//! Prints: strokes at T, L and X junctions, joining, the bead rule between the strokes of
//! a layer, travels that keep their clearance, layer shifts.

use beadpath_core::crossing::{distance, first_overlap_among, outside, BeadLeg};
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::path::Element;
use beadpath_core::planning::{PlanStatus, StructureOptions, Termination};
use beadpath_core::print::strokes::strokes;
use beadpath_core::print::travel::{end_zone, Lift};
use beadpath_core::print::{plan_print, Pass, PrintPlan, PrintSettings, PrintStructure, Seam};
use beadpath_core::smooth::SmoothMode;
use beadpath_core::structure::PlanOptions;

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn wall(v: &[(f64, f64)], closed: bool, layers: usize) -> PrintStructure {
    PrintStructure {
        vertices: v.iter().map(|&(x, y)| p(x, y)).collect(),
        closed,
        bead_width: 20.0,
        clearance: 10.0,
        first_layer: 0,
        layers,
        groups: vec![0; layers],
    }
}

fn settings(join: bool) -> PrintSettings {
    PrintSettings {
        given_order: false,
        join,
        seam: Seam::Aligned,
        lift: Lift::WhenNeeded,
        travel_clearance: 10.0,
        max_layer_shift: None,
    }
}

fn options() -> PlanOptions {
    let resolved = StructureOptions::default().resolve(20.0).unwrap();
    PlanOptions::new(0, SmoothMode::None, &resolved, Termination::default())
}

#[test]
fn a_t_junction_splits_the_through_wall_and_joins_into_two_strokes() {
    let s = [
        wall(&[(100.0, 100.0), (900.0, 100.0)], false, 1),
        wall(&[(500.0, 100.0), (500.0, 600.0)], false, 1),
    ];
    let apart = strokes(&s, false);
    assert_eq!(apart.len(), 2);
    assert_eq!(
        apart[0].vertices,
        vec![p(100.0, 100.0), p(500.0, 100.0), p(900.0, 100.0)]
    );
    assert_eq!(apart[0].parts.len(), 2);
    assert!(apart[0]
        .parts
        .iter()
        .all(|q| q.structure == 0 && q.leg == 0));
    let joined = strokes(&s, true);
    // four odd points (three ends and the T of degree 3): two trails
    assert_eq!(joined.len(), 2);
    assert_eq!(joined.iter().map(|s| s.parts.len()).sum::<usize>(), 3);
}

#[test]
fn an_l_chain_joins_into_one_stroke_and_a_cross_runs_straight() {
    let l = [
        wall(&[(100.0, 100.0), (900.0, 100.0)], false, 1),
        wall(&[(900.0, 700.0), (900.0, 100.0)], false, 1),
        wall(&[(900.0, 700.0), (100.0, 700.0)], false, 1),
    ];
    let joined = strokes(&l, true);
    assert_eq!(joined.len(), 1);
    assert_eq!(joined[0].parts.len(), 3);
    assert!(!joined[0].closed);
    // a reversed part is marked
    assert_eq!(joined[0].parts.iter().filter(|q| q.reversed).count(), 1);
    let x = [
        wall(&[(100.0, 500.0), (900.0, 500.0)], false, 1),
        wall(&[(500.0, 100.0), (500.0, 900.0)], false, 1),
    ];
    let joined = strokes(&x, true);
    assert_eq!(joined.len(), 2);
    for s in &joined {
        // each trail goes straight through the crossing: one structure per stroke
        assert!(
            s.parts.iter().all(|q| q.structure == s.parts[0].structure),
            "{:?}",
            s.parts
        );
    }
    // a closed loop of walls is one closed stroke
    let ring = [
        wall(&[(100.0, 100.0), (900.0, 100.0)], false, 1),
        wall(&[(900.0, 100.0), (900.0, 900.0), (100.0, 900.0)], false, 1),
        wall(&[(100.0, 900.0), (100.0, 100.0)], false, 1),
    ];
    let joined = strokes(&ring, true);
    assert_eq!(joined.len(), 1);
    assert!(joined[0].closed);
    assert_eq!(joined[0].vertices.len(), 4);
}

/// The independent-ish checks of a print: the bead rule among each layer's legs, every
/// travel clear of the obstacles and (outside its end zones) of the wet beads' edges.
fn check(plan: &PrintPlan, env: &Environment, c_t: f64) {
    for (k, layer) in plan.layers.iter().enumerate() {
        let mut wet: Vec<BeadLeg> = Vec::new();
        for pass in &layer.passes {
            match pass {
                Pass::Stroke { plan: id, .. } => {
                    let sp = &plan.plans[*id];
                    let s = &plan.strokes[sp.stroke];
                    for (leg, ends) in sp.plan.legs.iter().zip(s.legs()) {
                        assert_eq!(
                            leg.plan.status,
                            PlanStatus::Exact,
                            "layer {k}: {}",
                            leg.plan.reason
                        );
                        wet.push(BeadLeg {
                            path: &leg.plan.path,
                            ends,
                            width: s.bead_width,
                        });
                    }
                }
                Pass::Travel(t) => {
                    assert_eq!(
                        t.plan.status,
                        PlanStatus::Exact,
                        "layer {k}: {}",
                        t.plan.reason
                    );
                    let zones = [
                        (t.start, end_zone(&wet, t.start, c_t)),
                        (t.goal, end_zone(&wet, t.goal, c_t)),
                    ];
                    for e in &t.plan.path.elements {
                        let (a, b) = (e.start(), e.end());
                        if let Element::Line(_) = e {
                            assert!(env.with_clearance(c_t).unwrap().segment_clear(a, b));
                        }
                        if t.lift {
                            continue;
                        }
                        // the beads, without the discs around the travel's ends
                        for bead in &wet {
                            for be in &bead.path.elements {
                                for piece in outside(be, &zones) {
                                    let d = distance(e, &piece);
                                    assert!(
                                        d >= 10.0 + c_t - 1e-6,
                                        "layer {k}: travel {d} from a wet bead"
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
        assert!(
            first_overlap_among(&wet).is_none(),
            "layer {k}: {:?}",
            first_overlap_among(&wet)
        );
    }
}

#[test]
fn a_floor_plan_prints_clear_in_every_layer() {
    // an outer room, an inner wall with a T onto it, a wall crossing that one, and columns
    let s = [
        wall(
            &[
                (100.0, 100.0),
                (1900.0, 100.0),
                (1900.0, 1300.0),
                (100.0, 1300.0),
            ],
            true,
            3,
        ),
        wall(&[(1000.0, 100.0), (1000.0, 1000.0)], false, 3),
        wall(&[(500.0, 700.0), (1500.0, 700.0)], false, 3),
        wall(&[(300.0, 300.0), (700.0, 300.0), (700.0, 500.0)], false, 3),
    ];
    let obstacles = vec![
        Obstacle::Circle {
            center: p(1250.0, 700.0),
            radius: 30.0,
        },
        Obstacle::Circle {
            center: p(1000.0, 400.0),
            radius: 25.0,
        },
        Obstacle::Circle {
            center: p(1500.0, 1000.0),
            radius: 60.0,
        },
    ];
    let env = Environment::new(2000.0, 1400.0, 0.0, obstacles).unwrap();
    for join in [false, true] {
        for planner in ["tangent", "astar", "prm"] {
            let plan = plan_print(
                std::slice::from_ref(&env),
                &[0, 0, 0],
                &s,
                planner,
                &[],
                &options(),
                &settings(join),
            )
            .unwrap();
            assert_eq!(plan.status, PlanStatus::Exact, "{planner} join {join}");
            check(&plan, &env, 10.0);
            assert!(plan.after_join.starts <= plan.before_join.starts);
            if join {
                assert!(plan.after_join.strokes < plan.before_join.strokes);
            }
        }
    }
}

#[test]
fn an_obstacle_of_the_upper_layers_shifts_the_wall_and_is_reported() {
    let mut w = wall(&[(100.0, 500.0), (900.0, 500.0)], false, 4);
    // layers 0-1 meet nothing, layers 2-3 a pipe on the wall's line
    w.groups = vec![0, 0, 1, 1];
    let free = Environment::new(1000.0, 1000.0, 0.0, vec![]).unwrap();
    let pipe = Environment::new(
        1000.0,
        1000.0,
        0.0,
        vec![Obstacle::Circle {
            center: p(500.0, 500.0),
            radius: 40.0,
        }],
    )
    .unwrap();
    let plan = plan_print(
        &[free, pipe],
        &[0, 0, 1, 1],
        &[w],
        "tangent",
        &[],
        &options(),
        &settings(false),
    )
    .unwrap();
    assert_eq!(plan.plans.len(), 2);
    assert_eq!(plan.shifts.len(), 1);
    let s = plan.shifts[0];
    assert_eq!((s.stroke, s.leg, s.layer), (0, 0, 2));
    // the detour keeps 40 + 10 from the centre: about 50 mm off the line
    assert!(
        s.shift >= 50.0 && s.shift <= 50.0 + 0.5 * 5.0,
        "{}",
        s.shift
    );
    assert_eq!(plan.status, PlanStatus::Infeasible);
}
