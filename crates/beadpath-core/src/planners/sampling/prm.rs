//! PRM as in PythonRobotics (`prm_planning`), the planner the paper used: `n_sample`
//! free samples plus the two vertices; each node tries its neighbours in order of
//! distance, within `max_edge_len`, keeping clear edges until it has `n_knn`; then the
//! shortest path on the roadmap. Corrected: edges are checked exactly, sampling is
//! bounded (PythonRobotics loops forever when free space is nearly empty), and the
//! roadmap is undirected (an edge kept by either end serves both directions).

use super::rng::Sampler;
use crate::env::Environment;
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, PlannerSpec,
};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

const PARAMS: [ParamSpec; 4] = [
    ParamSpec {
        name: "n_sample",
        default: 500.0,
        min: 1.0,
        max: 1e7,
        integer: true,
        doc: "free samples in the roadmap",
    },
    ParamSpec {
        name: "n_knn",
        default: 10.0,
        min: 1.0,
        max: 1e6,
        integer: true,
        doc: "clear edges each node keeps",
    },
    ParamSpec {
        name: "max_edge_len",
        default: 410.0,
        min: 1e-3,
        max: 1e7,
        integer: false,
        doc: "longest roadmap edge, mm",
    },
    ParamSpec {
        name: "max_sample_factor",
        default: 100.0,
        min: 1.0,
        max: 1e6,
        integer: true,
        doc: "draws allowed per wanted sample before giving up",
    },
];

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "prm",
    summary: "probabilistic roadmap with k nearest clear neighbours (PythonRobotics), exact edge clearance",
    complete: false,
    optimal: false,
    any_angle: true,
    randomized: true,
    params: &PARAMS,
    build: |p| Box::new(Prm::new(p)),
};

/// The PRM planner.
#[derive(Clone, Debug)]
pub struct Prm {
    n_sample: usize,
    n_knn: usize,
    max_edge_len: f64,
    max_draws: u64,
}

#[derive(Clone, Copy, PartialEq)]
struct QEntry(f64, u32);
impl Eq for QEntry {}
impl PartialOrd for QEntry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for QEntry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

impl Prm {
    /// From resolved parameters.
    #[must_use]
    pub fn new(p: &Params) -> Self {
        let n_sample = p.get_usize("n_sample");
        Self {
            n_sample,
            n_knn: p.get_usize("n_knn"),
            max_edge_len: p.get("max_edge_len"),
            max_draws: (n_sample as u64).saturating_mul(p.get("max_sample_factor") as u64),
        }
    }
}

impl Planner for Prm {
    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        let mut rng = Sampler::new(ctx.seed);
        let mut stats = PlanStats::default();
        let mut pts: Vec<Point> = Vec::with_capacity(self.n_sample + 2);
        while pts.len() < self.n_sample {
            if stats.samples >= self.max_draws {
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    format!(
                        "sampling budget exhausted: {} of n_sample {} free samples after {} draws",
                        pts.len(),
                        self.n_sample,
                        stats.samples
                    ),
                    stats,
                );
            }
            if (stats.samples + 1).is_multiple_of(4096) && ctx.termination.should_stop() {
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    "stopped by the time limit or cancel",
                    stats,
                );
            }
            stats.samples += 1;
            let p = rng.point(env.width(), env.height());
            if env.point_clear(p) {
                pts.push(p);
            }
        }
        pts.push(start);
        pts.push(goal);
        let n = pts.len();
        let (s, g) = (n - 2, n - 1);

        // For each node, its neighbours within max_edge_len by distance; keep clear
        // edges until n_knn. `tried[j]` remembers j's verdicts so no edge is checked twice.
        let max2 = self.max_edge_len * self.max_edge_len;
        let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
        let mut tried: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
        let mut cand: Vec<(f64, u32)> = Vec::with_capacity(n);
        for i in 0..n {
            if (i + 1).is_multiple_of(64) && ctx.termination.should_stop() {
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    "stopped by the time limit or cancel",
                    stats,
                );
            }
            cand.clear();
            let pi = pts[i];
            for (j, pj) in pts.iter().enumerate() {
                let d2 = pi.dist_sq(*pj);
                if j != i && d2 < max2 {
                    cand.push((d2, j as u32));
                }
            }
            let mut kept = 0usize;
            let mut lo = 0usize;
            let chunk = (2 * self.n_knn).max(8);
            while kept < self.n_knn && lo < cand.len() {
                let hi = (lo + chunk).min(cand.len());
                if hi < cand.len() {
                    cand[lo..].select_nth_unstable_by(hi - lo - 1, |a, b| {
                        a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
                    });
                }
                cand[lo..hi].sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                for &(_, j) in &cand[lo..hi] {
                    let ju = j as usize;
                    let ok = if let Some(&(_, v)) = tried[ju].iter().find(|e| e.0 == i as u32) {
                        v
                    } else {
                        stats.collision_checks += 1;
                        let v = env.segment_clear(pi, pts[ju]);
                        tried[i].push((j, v));
                        v
                    };
                    if ok {
                        adj[i].push(j);
                        adj[ju].push(i as u32);
                        kept += 1;
                        if kept >= self.n_knn {
                            break;
                        }
                    }
                }
                lo = hi;
            }
        }
        for a in &mut adj {
            a.sort_unstable();
            a.dedup();
        }
        stats.nodes = n as u64;
        stats.edges = adj.iter().map(|a| a.len() as u64).sum::<u64>() / 2;

        // Dijkstra on the roadmap.
        let mut dist = vec![f64::INFINITY; n];
        let mut parent = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        dist[s] = 0.0;
        heap.push(QEntry(0.0, s as u32));
        while let Some(QEntry(d, u)) = heap.pop() {
            let u = u as usize;
            if d > dist[u] {
                continue;
            }
            stats.expansions += 1;
            if u == g {
                break;
            }
            for &v in &adj[u] {
                let v = v as usize;
                let nd = d + pts[u].dist(pts[v]);
                if nd < dist[v] {
                    dist[v] = nd;
                    parent[v] = u as u32;
                    heap.push(QEntry(nd, v as u32));
                }
            }
        }
        if dist[g].is_infinite() {
            return LegPlan::without_path(
                PlanStatus::Failed,
                format!(
                    "no path on the roadmap ({} nodes, {} edges)",
                    n, stats.edges
                ),
                stats,
            );
        }
        let mut path = vec![goal];
        let mut cur = g;
        while parent[cur] != u32::MAX {
            cur = parent[cur] as usize;
            path.push(pts[cur]);
        }
        path.reverse();
        LegPlan::exact(Toolpath::polyline(&path), stats)
    }
}
