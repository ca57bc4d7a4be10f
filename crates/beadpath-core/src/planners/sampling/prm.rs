//! PRM as in PythonRobotics (`prm_planning`), the planner the paper used: `n_sample`
//! free samples; each node tries its neighbours in order of distance, within
//! `max_edge_len`, keeping clear edges until it has `n_knn`; the two vertices join the
//! roadmap the same way; then the shortest path on the roadmap.
//!
//! Corrected and changed, as documented in `docs/planners.md`: edges are checked
//! exactly; sampling is bounded (PythonRobotics loops forever when free space is
//! nearly empty); the roadmap is undirected (an edge kept by either end serves both
//! directions); and the roadmap is built once per structure from the structure seed
//! (multi-query PRM) while each leg only links its two vertices, where PythonRobotics
//! resamples a roadmap per leg.

use super::rng::Sampler;
use super::roadmap::{min_entry, query, sample_free, MinEntry};
use crate::env::Environment;
use crate::error::Result;
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planning::{
    mix_seed, LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, PlannerSpec,
};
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

/// How many roadmap nodes, and how many neighbours offered to a node, between two
/// looks at the termination.
const STOP_EVERY: usize = 64;

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "prm",
    summary: "probabilistic roadmap with k nearest clear neighbours (PythonRobotics), exact edge clearance",
    complete: false,
    optimal: false,
    asymptotically_optimal: false,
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
    /// The structure seed given to `prepare`: the roadmap's, whichever leg builds it.
    seed: Option<u64>,
    roadmap: Option<Roadmap>,
}

/// A roadmap shared by the legs of one structure.
#[derive(Clone, Debug)]
struct Roadmap {
    pts: Vec<Point>,
    adj: Vec<Vec<u32>>,
    buckets: Buckets,
    stats: PlanStats,
    failure: Option<String>,
}

/// Samples bucketed in a uniform grid (CSR), for ring-by-ring neighbour search.
#[derive(Clone, Debug)]
struct Buckets {
    size: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Buckets {
    fn new(pts: &[Point], w: f64, h: f64, k: usize) -> Self {
        // about k samples in a 2 x 2 block of cells
        let n = pts.len().max(1) as f64;
        let mut size = (w * h * k as f64 / (4.0 * n)).sqrt().max(w.max(h) / 1024.0);
        if !(size.is_finite() && size > 0.0) {
            size = w.max(h);
        }
        let nx = ((w / size).ceil() as usize).max(1);
        let ny = ((h / size).ceil() as usize).max(1);
        let cell_of = |p: Point| {
            let i = ((p.x / size).floor().max(0.0) as usize).min(nx - 1);
            let j = ((p.y / size).floor().max(0.0) as usize).min(ny - 1);
            j * nx + i
        };
        let mut start = vec![0u32; nx * ny + 1];
        for p in pts {
            start[cell_of(*p) + 1] += 1;
        }
        for k in 0..nx * ny {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; pts.len()];
        for (idx, p) in pts.iter().enumerate() {
            let c = cell_of(*p);
            items[fill[c] as usize] = idx as u32;
            fill[c] += 1;
        }
        Self {
            size,
            nx,
            ny,
            start,
            items,
        }
    }

    fn cell(&self, p: Point) -> (usize, usize) {
        let i = ((p.x / self.size).floor().max(0.0) as usize).min(self.nx - 1);
        let j = ((p.y / self.size).floor().max(0.0) as usize).min(self.ny - 1);
        (i, j)
    }

    /// Visit the samples of the cells at Chebyshev distance `r` from `(ci, cj)`;
    /// false when no such cell lies in the grid.
    fn ring(&self, ci: usize, cj: usize, r: usize, mut f: impl FnMut(u32)) -> bool {
        let (ci, cj, r) = (ci as i64, cj as i64, r as i64);
        let mut any = false;
        for j in (cj - r)..=(cj + r) {
            if j < 0 || j >= self.ny as i64 {
                continue;
            }
            let edge_row = j == cj - r || j == cj + r;
            let step = if edge_row || r == 0 { 1 } else { 2 * r };
            let mut i = ci - r;
            while i <= ci + r {
                if i >= 0 && i < self.nx as i64 {
                    any = true;
                    let k = j as usize * self.nx + i as usize;
                    for &it in &self.items[self.start[k] as usize..self.start[k + 1] as usize] {
                        f(it);
                    }
                }
                i += step;
            }
        }
        any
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
            seed: None,
            roadmap: None,
        }
    }

    /// Sample the roadmap from `seed` and link every sample to its nearest clear
    /// neighbours, stopping when `ctx`'s termination says so.
    fn build(&self, env: &Environment, seed: u64, ctx: &LegContext) -> Roadmap {
        let mut rng = Sampler::new(mix_seed(seed, 0x5052_4d00));
        let mut stats = PlanStats::default();
        let mut pts: Vec<Point> = Vec::with_capacity(self.n_sample);
        let fail = |pts: Vec<Point>, stats: PlanStats, why: String| Roadmap {
            buckets: Buckets::new(&[], env.width(), env.height(), 1),
            adj: vec![Vec::new(); pts.len()],
            pts,
            stats,
            failure: Some(why),
        };
        if let Err(why) = sample_free(
            env,
            &mut rng,
            self.n_sample,
            self.max_draws,
            &mut stats,
            &ctx.termination,
            |p| pts.push(p),
        ) {
            return fail(pts, stats, why);
        }
        let n = pts.len();
        let buckets = Buckets::new(&pts, env.width(), env.height(), self.n_knn);
        let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
        // `tried[j]` remembers j's verdicts so no edge is checked twice.
        let mut tried: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
        let mut heap = BinaryHeap::new();
        // The termination is looked at every `STOP_EVERY` nodes and every `STOP_EVERY`
        // neighbours offered: one node's scan alone can offer every sample (a dense
        // roadmap whose edges are blocked), so the per-node check is not enough.
        let mut offered = 0u64;
        let mut stopped = false;
        for i in 0..n {
            if (i + 1).is_multiple_of(STOP_EVERY) && ctx.termination.should_stop() {
                stopped = true;
            }
            if stopped {
                return fail(pts, stats, "stopped by the time limit or cancel".into());
            }
            let pi = pts[i];
            let mut kept = 0usize;
            self.by_distance(&pts, &buckets, pi, Some(i), &mut heap, |j| {
                offered += 1;
                if offered.is_multiple_of(STOP_EVERY as u64) && ctx.termination.should_stop() {
                    stopped = true;
                    return false;
                }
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
                }
                kept < self.n_knn
            });
        }
        if stopped {
            return fail(pts, stats, "stopped by the time limit or cancel".into());
        }
        for a in &mut adj {
            a.sort_unstable();
            a.dedup();
        }
        stats.nodes = n as u64;
        stats.edges = adj.iter().map(|a| a.len() as u64).sum::<u64>() / 2;
        Roadmap {
            pts,
            adj,
            buckets,
            stats,
            failure: None,
        }
    }

    /// Offer the samples within `max_edge_len` of `p` to `f` in order of distance
    /// (ties by index), ring by ring over the buckets, until `f` returns false.
    fn by_distance(
        &self,
        pts: &[Point],
        buckets: &Buckets,
        p: Point,
        skip: Option<usize>,
        heap: &mut BinaryHeap<MinEntry>,
        mut f: impl FnMut(u32) -> bool,
    ) {
        let max2 = self.max_edge_len * self.max_edge_len;
        let (ci, cj) = buckets.cell(p);
        heap.clear();
        let mut ring = 0usize;
        loop {
            let any = buckets.ring(ci, cj, ring, |j| {
                let d2 = p.dist_sq(pts[j as usize]);
                if Some(j as usize) != skip && d2 < max2 {
                    heap.push(min_entry(d2, j));
                }
            });
            // every sample within ring * size of p has been collected
            let safe = ring as f64 * buckets.size;
            let done = !any || safe * safe >= max2;
            while let Some(&e) = heap.peek() {
                let (d2, j) = (e.f(), e.tie);
                if !done && d2 > safe * safe {
                    break;
                }
                heap.pop();
                if !f(j) {
                    return;
                }
            }
            if done {
                return;
            }
            ring += 1;
        }
    }

    /// The samples a vertex links to: its `n_knn` nearest clear ones, with edge lengths.
    fn links(
        &self,
        env: &Environment,
        rm: &Roadmap,
        v: Point,
        stats: &mut PlanStats,
    ) -> Vec<(u32, f64)> {
        let mut out = Vec::new();
        let mut heap = BinaryHeap::new();
        self.by_distance(&rm.pts, &rm.buckets, v, None, &mut heap, |j| {
            stats.collision_checks += 1;
            let q = rm.pts[j as usize];
            if env.segment_clear(v, q) {
                out.push((j, v.dist(q)));
            }
            out.len() < self.n_knn
        });
        out
    }
}

impl Planner for Prm {
    fn prepare(&mut self, _env: &Environment, ctx: &LegContext) -> Result<()> {
        // The roadmap is built by the first leg, under that leg's time limit (the
        // preparation has none): a large `n_sample` then stops with the limit.
        self.seed = Some(ctx.seed);
        self.roadmap = None;
        Ok(())
    }

    /// The roadmap kept for `env`: every edge that is no longer clear taken out (an
    /// obstacle added; taken away, every edge stays clear). The roadmap is then sparser
    /// than a fresh one of the same seed would be, never wrong.
    fn update(&mut self, env: &Environment, lo: Point, hi: Point) -> bool {
        let Some(rm) = self.roadmap.as_mut() else {
            return true; // built by the next leg, on `env`
        };
        if rm.failure.is_some() {
            self.roadmap = None;
            return true;
        }
        let c = env.clearance();
        let (lo, hi) = (
            Point::new(lo.x - c, lo.y - c),
            Point::new(hi.x + c, hi.y + c),
        );
        let pts = &rm.pts;
        let near = |a: Point, b: Point| {
            a.x.min(b.x) <= hi.x
                && a.x.max(b.x) >= lo.x
                && a.y.min(b.y) <= hi.y
                && a.y.max(b.y) >= lo.y
        };
        // each edge judged once, from its lower end, then taken out of both lists
        let mut gone: Vec<(u32, u32)> = Vec::new();
        for (u, list) in rm.adj.iter().enumerate() {
            for &v in list {
                let (a, b) = (pts[u], pts[v as usize]);
                if (u as u32) < v && near(a, b) && !env.segment_clear(a, b) {
                    gone.push((u as u32, v));
                }
            }
        }
        for &(u, v) in &gone {
            rm.adj[u as usize].retain(|&w| w != v);
            rm.adj[v as usize].retain(|&w| w != u);
        }
        rm.stats.edges = rm.stats.edges.saturating_sub(gone.len() as u64);
        true
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        if self.roadmap.is_none() {
            let built = self.build(env, self.seed.unwrap_or(ctx.seed), ctx);
            if built.failure.is_some() && ctx.termination.should_stop() {
                // out of this leg's time: the next leg tries again with its own
                let why = built.failure.clone().unwrap_or_default();
                return LegPlan::without_path(PlanStatus::Failed, why, built.stats);
            }
            self.roadmap = Some(built);
        }
        let rm = self.roadmap.as_ref().expect("roadmap built above");
        let mut stats = PlanStats {
            collision_checks: 0,
            ..rm.stats
        };
        if let Some(why) = &rm.failure {
            return LegPlan::without_path(PlanStatus::Failed, why.clone(), stats);
        }
        let from = self.links(env, rm, start, &mut stats);
        let to = self.links(env, rm, goal, &mut stats);
        let m = rm.pts.len();
        // The direct edge, as PythonRobotics would have it: only when one vertex is
        // among the other's n_knn nearest clear neighbours.
        let direct = start.dist(goal);
        let among = |links: &[(u32, f64)]| {
            links.len() < self.n_knn || links.iter().any(|&(_, c)| c > direct)
        };
        let mut direct_cost = f64::INFINITY;
        if direct < self.max_edge_len && (among(&from) || among(&to)) {
            stats.collision_checks += 1;
            if env.segment_clear(start, goal) {
                direct_cost = direct;
            }
        }
        let pts = &rm.pts;
        let adj = &rm.adj;
        let neighbours = |u: usize, f: &mut dyn FnMut(u32, f64)| {
            for &v in &adj[u] {
                f(v, pts[u].dist(pts[v as usize]));
            }
        };
        let Some(route) = query(m, &from, &to, direct_cost, neighbours, &mut stats) else {
            return LegPlan::without_path(
                PlanStatus::Failed,
                format!(
                    "no path on the roadmap ({} samples, {} edges; start links {}, goal links {})",
                    m,
                    stats.edges,
                    from.len(),
                    to.len()
                ),
                stats,
            );
        };
        let mut path = vec![start];
        path.extend(route.iter().map(|&j| pts[j as usize]));
        path.push(goal);
        LegPlan::exact(Toolpath::polyline(&path), stats)
    }
}
