//! The headline shapes at densities up to the feasibility limit: the open wall (one leg)
//! and the closed hexagon (6 legs) in 800 x 800 mm, clearance 20, among `n` random point
//! obstacles, `n` from the paper's 64 up to where most seeds have no clear path.
//!
//! Scenes: the headline generator (`benches/headline.rs`: uniform points drawn x then y
//! from an [`XorShift`] started at `seed * 0x9E3779B97F4A7C15 | 1`), with the keep-out of
//! the Python generator (`beadpath.generate.random_circles(keep_out=..., vertices=...)`):
//! a point closer than the clearance to a structure vertex is drawn again, in rounds, in
//! index order, from the same stream. Without it a vertex is blocked on most seeds at high
//! densities (the column `clear`: of the seeds without keep-out, how many leave every
//! vertex clear), and the legs would be answered before any planning. With it every
//! vertex is clear, so whether a leg has a path says how connected the free space is.
//!
//! Per shape and density, over seeds 1..=20 (keep-out): `eta` the covered share `n pi c^2
//! / 800^2` of the discs the clearance blocks (before overlaps); for `tangent`, how many
//! seeds have every leg exact (`feas`; an `infeasible` leg is a proof that no clear path
//! exists), the leg statuses (exact / infeasible / failed), the median and largest time
//! per leg and the median time of a structure (`prepare` and every leg, one planner per
//! seed); for `astar` and `theta_star` (12 mm cells), the seeds with every leg exact, the
//! legs exact and their median time per leg; `+T` the legs exact by `tangent` and by
//! neither grid planner (passages narrower than the lattice sees), `+G` the legs exact by
//! a grid planner and not by `tangent` (never expected: it would contradict a proof).
//! Figures are for notes, never for pass/fail.
//! `side=MM` scales the workspace and the shapes (the open wall from (1/8, 1/8) to (7/8,
//! 7/8) of the side, the hexagon likewise), densities still per 800 x 800 mm; `shape=wall`
//! or `shape=hexagon` runs one.
//! `cargo bench -p beadpath-core --bench density [-- quick] [-- seeds=N] [-- side=MM]
//! [-- shape=wall] [-- 64 512]`.

use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{self, XorShift};
use beadpath_core::geometry::Point;
use beadpath_core::planning::{registry, LegContext, PlanStatus};
use beadpath_core::structure::Structure;
use std::time::Instant;

const CLEARANCE: f64 = 20.0;
/// Redraw rounds allowed before the keep-out gives up (as the Python generator's).
const MAX_REDRAW_ROUNDS: usize = 1000;

/// `n` uniform points in `side x side` for `seed`; with `keep_out`, points closer than it
/// to a vertex are drawn again (x then y, in index order, round after round).
fn scene(
    n: usize,
    side: f64,
    seed: u64,
    vertices: &[Point],
    keep_out: Option<f64>,
) -> Vec<Obstacle> {
    let mut r = XorShift(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let draw = |r: &mut XorShift| Point::new(r.unit() * side, r.unit() * side);
    let mut pts: Vec<Point> = (0..n).map(|_| draw(&mut r)).collect();
    if let Some(k) = keep_out {
        let near = |p: Point| vertices.iter().any(|&v| p.dist(v) < k);
        for _ in 0..MAX_REDRAW_ROUNDS {
            let bad: Vec<usize> = (0..n).filter(|&i| near(pts[i])).collect();
            if bad.is_empty() {
                break;
            }
            for i in bad {
                pts[i] = draw(&mut r);
            }
        }
        assert!(pts.iter().all(|&p| !near(p)), "keep-out did not settle");
    }
    pts.into_iter()
        .map(|center| Obstacle::Circle {
            center,
            radius: 0.0,
        })
        .collect()
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// What one planner did over the seeds of one shape and density.
#[derive(Default)]
struct Tally {
    /// Seeds whose every leg is exact.
    feasible: usize,
    exact: usize,
    infeasible: usize,
    failed: usize,
    /// The status of every leg, seed by seed.
    statuses: Vec<PlanStatus>,
    leg_ms: Vec<f64>,
    structure_ms: Vec<f64>,
}

/// Legs exact by `tangent` and by no grid planner, and legs exact by a grid planner and
/// not by `tangent`.
fn only(tangent: &Tally, grids: &[&Tally]) -> (usize, usize) {
    let exact = |t: &Tally, i: usize| t.statuses[i] == PlanStatus::Exact;
    let legs = 0..tangent.statuses.len();
    let by_tangent = legs
        .clone()
        .filter(|&i| exact(tangent, i) && grids.iter().all(|g| !exact(g, i)))
        .count();
    let by_grid = legs
        .filter(|&i| !exact(tangent, i) && grids.iter().any(|g| exact(g, i)))
        .count();
    (by_tangent, by_grid)
}

fn run(planner: &str, structure: &Structure, scenes: &[Environment]) -> Tally {
    let spec = registry().iter().find(|s| s.name == planner).unwrap();
    let ctx = LegContext::default();
    let mut t = Tally::default();
    for env in scenes {
        let start = Instant::now();
        let mut p = spec.instantiate(&[]).unwrap().1;
        p.prepare(env, &ctx).unwrap();
        let mut all = true;
        for (a, b) in structure.legs() {
            let s = Instant::now();
            let plan = p.plan(env, a, b, &ctx);
            t.leg_ms.push(s.elapsed().as_secs_f64() * 1e3);
            match plan.status {
                PlanStatus::Exact => t.exact += 1,
                PlanStatus::Infeasible => t.infeasible += 1,
                _ => t.failed += 1,
            }
            all &= plan.status == PlanStatus::Exact;
            t.statuses.push(plan.status);
        }
        t.structure_ms.push(start.elapsed().as_secs_f64() * 1e3);
        t.feasible += usize::from(all);
    }
    t
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "quick");
    let seeds: u64 = args
        .iter()
        .find_map(|a| a.strip_prefix("seeds=").and_then(|s| s.parse().ok()))
        .unwrap_or(if quick { 3 } else { 20 });
    let side: f64 = args
        .iter()
        .find_map(|a| a.strip_prefix("side=").and_then(|s| s.parse().ok()))
        .filter(|s: &f64| s.is_finite() && *s >= 100.0)
        .unwrap_or(800.0);
    let only_shape = args.iter().find_map(|a| a.strip_prefix("shape="));
    let mut densities: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if densities.is_empty() {
        densities = if quick {
            vec![64, 512]
        } else {
            vec![64, 128, 256, 384, 448, 512, 576, 640, 768, 1024]
        };
    }
    // the headline shapes, scaled with the workspace
    let scaled = |s: Structure| Structure {
        vertices: s.vertices.iter().map(|&v| v * (side / 800.0)).collect(),
        closed: s.closed,
    };
    let shapes: Vec<(&str, Structure)> = [
        ("wall", scaled(fixtures::open_wall())),
        ("hexagon", scaled(fixtures::hexagon())),
    ]
    .into_iter()
    .filter(|(name, _)| !matches!(only_shape, Some(o) if o != *name))
    .collect();
    let per_800 = |n: usize| (n as f64 * (side / 800.0).powi(2)).round() as usize;
    println!(
        "workspace {side} x {side} mm, clearance {CLEARANCE} mm; n per 800 x 800 mm ({} obstacles \
         per n = 64)",
        per_800(64)
    );
    println!(
        "{seeds} seeds per row. tangent: seeds with every leg exact, legs exact/infeasible/failed, \
         ms per leg (median, max), ms per structure (median); A* and Theta* (12 mm cells): \
         seeds with every leg exact, legs exact, ms per leg (median); +T: legs exact by tangent \
         only, +G: legs exact by a grid planner only (a grid path where tangent proved none)"
    );
    println!(
        "{:<9} {:>5} {:>5} {:>5} | {:>6} {:>11} {:>7} {:>7} {:>7} | {:>6} {:>7} {:>7} | {:>6} {:>7} {:>7} | {:>4} {:>3}",
        "shape", "n", "eta", "clear", "feas", "legs E/I/F", "leg_ms", "max_ms", "str_ms",
        "A*", "exact", "ms", "Th*", "exact", "ms", "+T", "+G"
    );
    for (name, structure) in &shapes {
        for &density in &densities {
            let n = per_800(density);
            let clear = (1..=seeds)
                .filter(|&s| {
                    let obstacles = scene(n, side, s, &structure.vertices, None);
                    let env = Environment::new(side, side, CLEARANCE, obstacles).unwrap();
                    structure.vertices.iter().all(|&v| env.point_clear(v))
                })
                .count();
            let scenes: Vec<Environment> = (1..=seeds)
                .map(|s| {
                    let obstacles = scene(n, side, s, &structure.vertices, Some(CLEARANCE));
                    Environment::new(side, side, CLEARANCE, obstacles).unwrap()
                })
                .collect();
            let mut tan = run("tangent", structure, &scenes);
            let mut astar = run("astar", structure, &scenes);
            let mut theta = run("theta_star", structure, &scenes);
            let eta = n as f64 * std::f64::consts::PI * CLEARANCE * CLEARANCE / (side * side);
            let max = tan.leg_ms.iter().copied().fold(0.0, f64::max);
            let legs = structure.legs().len() * seeds as usize;
            let (tangent_only, grid_only) = only(&tan, &[&astar, &theta]);
            println!(
                "{name:<9} {density:>5} {eta:>5.2} {clear:>5} | {:>6} {:>11} {:>7.3} {:>7.2} {:>7.3} | {:>6} {:>7} {:>7.3} | {:>6} {:>7} {:>7.3} | {tangent_only:>4} {grid_only:>3}",
                tan.feasible,
                format!("{}/{}/{}", tan.exact, tan.infeasible, tan.failed),
                median(&mut tan.leg_ms),
                max,
                median(&mut tan.structure_ms),
                astar.feasible,
                format!("{}/{legs}", astar.exact),
                median(&mut astar.leg_ms),
                theta.feasible,
                format!("{}/{legs}", theta.exact),
                median(&mut theta.leg_ms),
            );
        }
    }
}
