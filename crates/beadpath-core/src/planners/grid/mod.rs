//! Grid planners on an 8-connected lattice: the shared lattice, its exact occupancy,
//! and one best-first search that Dijkstra and A* both run.
//!
//! Nodes sit at cell centres `((i + 0.5) g, (j + 0.5) g)`. A node is free when it is
//! clear (DESIGN section 2). An edge between neighbouring free nodes is usable when
//! the straight move is clear, decided exactly per obstacle while the obstacle's
//! footprint is stamped, and a diagonal move also needs both orthogonal neighbours
//! free (no corner cutting). So every move the search takes is clear in continuous
//! space, and the vertices join the lattice by exactly checked segments.

pub mod astar;
pub mod dijkstra;

use crate::env::{Environment, CLEARANCE_EPS};
use crate::error::{Error, Result};
use crate::geometry::{Point, Segment};
use crate::path::Toolpath;
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, Termination,
};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::SQRT_2;

/// Bit of a cell's mask: the node itself is blocked.
const NODE_BLOCKED: u16 = 1 << 8;
/// Neighbour offsets; direction `d` and `d + 4` are opposite.
const DIRS: [(i64, i64); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];
/// Bytes of memory a lattice node costs (mask, cost, parent, stamp).
const BYTES_PER_NODE: f64 = 18.0;
/// The most memory a lattice may take.
const MAX_GRID_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;
const NONE: u32 = u32::MAX;

/// The parameters shared by the grid planners (Table 1: 12 mm).
pub const GRID_PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "grid_size",
    default: 12.0,
    min: 0.01,
    max: 1.0e5,
    integer: false,
    doc: "side of a grid cell, mm",
}];

/// An 8-connected lattice with per-node blocked bits and per-direction blocked edges.
#[derive(Clone, Debug, Default)]
pub struct Lattice {
    nx: usize,
    ny: usize,
    mask: Vec<u16>,
}

/// Reusable search memory; stamps make a new search O(visited), not O(grid).
#[derive(Clone, Debug, Default)]
struct SearchBuffers {
    stamp: Vec<u32>,
    cost: Vec<f64>,
    parent: Vec<u32>,
    generation: u32,
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    f: f64,
    g: f64,
    node: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    // Max-heap order: smaller f first, then larger g (deeper), then smaller node.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then(self.g.total_cmp(&o.g))
            .then(o.node.cmp(&self.node))
    }
}

/// Outcome of one lattice search.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOutcome {
    /// Nodes from a source to a goal, or `None` when none is reachable.
    pub nodes: Option<Vec<u32>>,
    /// Cost including the source and goal terms (infinite without a path).
    pub cost: f64,
    /// Nodes expanded.
    pub expansions: u64,
    /// True when the search stopped on the termination condition.
    pub stopped: bool,
}

/// How far a search may go: a heuristic or none (Dijkstra).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Heuristic {
    /// No heuristic: Dijkstra.
    None,
    /// Octile distance to the nearest goal plus its goal term: admissible and consistent.
    Octile,
}

impl Lattice {
    /// Number of columns.
    #[must_use]
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Number of rows.
    #[must_use]
    pub fn ny(&self) -> usize {
        self.ny
    }

    fn blocked(&self, n: usize) -> bool {
        self.mask[n] & NODE_BLOCKED != 0
    }

    /// A lattice from a row-major occupancy (`true` = blocked), rows along y.
    fn from_occupancy(occ: &[bool], rows: usize, cols: usize) -> Self {
        let mask = occ
            .iter()
            .map(|&b| if b { NODE_BLOCKED } else { 0 })
            .collect();
        Self {
            nx: cols,
            ny: rows,
            mask,
        }
    }

    /// Best-first search from several sources (node, start cost) to several goals
    /// (node, end cost). `step` is the length of an orthogonal move.
    #[allow(clippy::too_many_arguments)]
    fn search(
        &self,
        buf: &mut SearchBuffers,
        sources: &[(u32, f64)],
        goals: &[(u32, f64)],
        heuristic: Heuristic,
        step: f64,
        term: &Termination,
    ) -> SearchOutcome {
        let n = self.nx * self.ny;
        if buf.stamp.len() != n {
            buf.stamp = vec![0; n];
            buf.cost = vec![0.0; n];
            buf.parent = vec![0; n];
            buf.generation = 0;
        }
        buf.generation = buf.generation.wrapping_add(1);
        if buf.generation == 0 {
            buf.stamp.iter_mut().for_each(|s| *s = 0);
            buf.generation = 1;
        }
        let gen = buf.generation;
        let nx = self.nx;
        let goal_xy: Vec<(i64, i64, f64)> = goals
            .iter()
            .map(|&(g, t)| ((g as usize % nx) as i64, (g as usize / nx) as i64, t))
            .collect();
        let h = |node: usize| -> f64 {
            match heuristic {
                Heuristic::None => 0.0,
                Heuristic::Octile => {
                    let (i, j) = ((node % nx) as i64, (node / nx) as i64);
                    goal_xy
                        .iter()
                        .map(|&(gi, gj, t)| {
                            let dx = (i - gi).abs() as f64;
                            let dy = (j - gj).abs() as f64;
                            step * (dx.max(dy) + (SQRT_2 - 1.0) * dx.min(dy)) + t
                        })
                        .fold(f64::INFINITY, f64::min)
                }
            }
        };
        let mut heap = BinaryHeap::new();
        for &(s, c) in sources {
            let s_us = s as usize;
            if buf.stamp[s_us] != gen || c < buf.cost[s_us] {
                buf.stamp[s_us] = gen;
                buf.cost[s_us] = c;
                buf.parent[s_us] = NONE;
                heap.push(Entry {
                    f: c + h(s_us),
                    g: c,
                    node: s,
                });
            }
        }
        let mut best_total = f64::INFINITY;
        let mut best_goal = NONE;
        let mut expansions = 0u64;
        let mut stopped = false;
        while let Some(e) = heap.pop() {
            if e.f >= best_total {
                break;
            }
            let u = e.node as usize;
            if e.g > buf.cost[u] {
                continue;
            }
            expansions += 1;
            if expansions.is_multiple_of(4096) && term.should_stop() {
                stopped = true;
                break;
            }
            if let Some(&(_, t)) = goals.iter().find(|&&(g, _)| g == e.node) {
                if e.g + t < best_total {
                    best_total = e.g + t;
                    best_goal = e.node;
                }
            }
            let (i, j) = ((u % nx) as i64, (u / nx) as i64);
            let m = self.mask[u];
            for (d, &(dx, dy)) in DIRS.iter().enumerate() {
                if m & (1 << d) != 0 {
                    continue;
                }
                let (vi, vj) = (i + dx, j + dy);
                if vi < 0 || vj < 0 || vi >= nx as i64 || vj >= self.ny as i64 {
                    continue;
                }
                let v = vj as usize * nx + vi as usize;
                if self.blocked(v) {
                    continue;
                }
                let diagonal = d % 2 == 1;
                if diagonal
                    && (self.blocked(j as usize * nx + vi as usize)
                        || self.blocked(vj as usize * nx + i as usize))
                {
                    continue;
                }
                let ng = e.g + if diagonal { step * SQRT_2 } else { step };
                if buf.stamp[v] != gen || ng < buf.cost[v] {
                    buf.stamp[v] = gen;
                    buf.cost[v] = ng;
                    buf.parent[v] = e.node;
                    heap.push(Entry {
                        f: ng + h(v),
                        g: ng,
                        node: v as u32,
                    });
                }
            }
        }
        let nodes = (best_goal != NONE).then(|| {
            let mut path = vec![best_goal];
            let mut cur = best_goal;
            while buf.parent[cur as usize] != NONE {
                cur = buf.parent[cur as usize];
                path.push(cur);
            }
            path.reverse();
            path
        });
        SearchOutcome {
            nodes,
            cost: best_total,
            expansions,
            stopped,
        }
    }
}

/// The lattice of an environment at a given grid size.
#[derive(Clone, Debug, Default)]
pub struct EnvGrid {
    lattice: Lattice,
    size: f64,
}

impl EnvGrid {
    /// Build the lattice by stamping each obstacle's footprint: work proportional to
    /// the obstacles times their footprints, never to every cell times every obstacle.
    ///
    /// # Errors
    /// [`Error::ResourceLimit`] when the lattice would need more than 4 GiB.
    pub fn build(env: &Environment, size: f64) -> Result<Self> {
        let nx = ((env.width() / size + 0.5).floor() as usize).max(1);
        let ny = ((env.height() / size + 0.5).floor() as usize).max(1);
        let bytes = nx as f64 * ny as f64 * BYTES_PER_NODE;
        if bytes > MAX_GRID_BYTES || (nx as f64 * ny as f64) >= f64::from(u32::MAX) {
            return Err(Error::ResourceLimit {
                field: "grid_size".into(),
                value: format!("{size}"),
                needed: format!("a {nx} x {ny} grid ({:.1} GiB)", bytes / 1024f64.powi(3)),
                limit: format!("{:.0} GiB", MAX_GRID_BYTES / 1024f64.powi(3)),
            });
        }
        let mut mask = vec![0u16; nx * ny];
        let c = env.clearance();
        let reach = c + 1.5 * size;
        let half_diag = size * SQRT_2 / 2.0 * (1.0 + 1e-9) + CLEARANCE_EPS;
        let pos = |i: usize, j: usize| Point::new((i as f64 + 0.5) * size, (j as f64 + 0.5) * size);
        let idx_lo = |x: f64, n: usize| ((x / size - 0.5).floor().max(0.0) as usize).min(n - 1);
        let idx_hi = |x: f64, n: usize| ((x / size - 0.5).ceil().max(0.0) as usize).min(n - 1);
        let mut dist = Vec::new();
        for o in env.obstacles() {
            let (lo, hi) = o.bbox();
            if hi.x + reach < 0.0
                || hi.y + reach < 0.0
                || lo.x - reach > env.width()
                || lo.y - reach > env.height()
            {
                continue;
            }
            let (i0, i1) = (idx_lo(lo.x - reach, nx), idx_hi(hi.x + reach, nx));
            let (j0, j1) = (idx_lo(lo.y - reach, ny), idx_hi(hi.y + reach, ny));
            let w = i1 - i0 + 1;
            dist.clear();
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let d = o.dist_point(pos(i, j));
                    if d < c - CLEARANCE_EPS {
                        mask[j * nx + i] |= NODE_BLOCKED;
                    }
                    dist.push(d);
                }
            }
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let du = dist[(j - j0) * w + (i - i0)];
                    for (d, &(dx, dy)) in DIRS.iter().enumerate().take(4) {
                        let (vi, vj) = (i as i64 + dx, j as i64 + dy);
                        if vi < i0 as i64 || vj < j0 as i64 || vi > i1 as i64 || vj > j1 as i64 {
                            continue;
                        }
                        let (vi, vj) = (vi as usize, vj as usize);
                        let dv = dist[(vj - j0) * w + (vi - i0)];
                        if du >= c + half_diag && dv >= c + half_diag {
                            continue;
                        }
                        if o.dist_segment(&Segment::new(pos(i, j), pos(vi, vj))) < c - CLEARANCE_EPS
                        {
                            mask[j * nx + i] |= 1 << d;
                            mask[vj * nx + vi] |= 1 << (d + 4);
                        }
                    }
                }
            }
        }
        Ok(Self {
            lattice: Lattice { nx, ny, mask },
            size,
        })
    }

    /// The lattice.
    #[must_use]
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// Position of node `n`.
    #[must_use]
    pub fn position(&self, n: u32) -> Point {
        let n = n as usize;
        Point::new(
            ((n % self.lattice.nx) as f64 + 0.5) * self.size,
            ((n / self.lattice.nx) as f64 + 0.5) * self.size,
        )
    }

    /// Free nodes near `v` that `v` reaches by a clear segment, with that segment's length.
    fn connectors(&self, env: &Environment, v: Point, stats: &mut PlanStats) -> Vec<(u32, f64)> {
        let (nx, ny) = (self.lattice.nx as i64, self.lattice.ny as i64);
        let ci = (v.x / self.size - 0.5).floor() as i64;
        let cj = (v.y / self.size - 0.5).floor() as i64;
        let mut out = Vec::new();
        for j in (cj - 1)..=(cj + 2) {
            for i in (ci - 1)..=(ci + 2) {
                if i < 0 || j < 0 || i >= nx || j >= ny {
                    continue;
                }
                let n = (j * nx + i) as u32;
                if self.lattice.blocked(n as usize) {
                    continue;
                }
                let p = self.position(n);
                stats.collision_checks += 1;
                if env.segment_clear(v, p) {
                    out.push((n, v.dist(p)));
                }
            }
        }
        out
    }
}

/// The planner behind `dijkstra` and `astar`: same lattice, same search, with or
/// without the octile heuristic. Both return a shortest lattice path, so equal costs.
#[derive(Debug)]
pub struct GridPlanner {
    size: f64,
    heuristic: Heuristic,
    grid: Option<EnvGrid>,
    buffers: SearchBuffers,
}

impl GridPlanner {
    /// A grid planner from resolved [`GRID_PARAMS`].
    #[must_use]
    pub fn new(params: &Params, heuristic: Heuristic) -> Self {
        Self {
            size: params.get("grid_size"),
            heuristic,
            grid: None,
            buffers: SearchBuffers::default(),
        }
    }
}

impl Planner for GridPlanner {
    fn prepare(&mut self, env: &Environment) -> Result<()> {
        self.grid = Some(EnvGrid::build(env, self.size)?);
        Ok(())
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        if self.grid.is_none() {
            if let Err(e) = self.prepare(env) {
                return LegPlan::without_path(
                    PlanStatus::Invalid,
                    e.to_string(),
                    PlanStats::default(),
                );
            }
        }
        let grid = self.grid.as_ref().expect("grid prepared above");
        let mut stats = PlanStats {
            nodes: (grid.lattice.nx * grid.lattice.ny) as u64,
            ..PlanStats::default()
        };
        let sources = grid.connectors(env, start, &mut stats);
        let goals = grid.connectors(env, goal, &mut stats);
        let size = self.size;
        for (list, v) in [(&sources, start), (&goals, goal)] {
            if list.is_empty() {
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    format!(
                        "no free node of the {size} mm grid is reachable by a clear segment from vertex ({}, {})",
                        v.x, v.y
                    ),
                    stats,
                );
            }
        }
        let out = grid.lattice.search(
            &mut self.buffers,
            &sources,
            &goals,
            self.heuristic,
            size,
            &ctx.termination,
        );
        stats.expansions = out.expansions;
        let Some(nodes) = out.nodes else {
            let reason = if out.stopped {
                "stopped by the time limit or cancel".to_string()
            } else {
                format!("no path on the {size} mm grid (search exhausted the reachable cells)")
            };
            return LegPlan::without_path(PlanStatus::Failed, reason, stats);
        };
        let mut pts = Vec::with_capacity(nodes.len() + 2);
        pts.push(start);
        for &n in &nodes {
            let p = grid.position(n);
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        if pts.last() != Some(&goal) {
            pts.push(goal);
        }
        LegPlan::exact(Toolpath::polyline(&pts), stats)
    }
}

/// Result of [`grid_path`].
#[derive(Clone, Debug, PartialEq)]
pub struct GridPathResult {
    /// `(row, col)` cells from start to goal, or `None` without a path.
    pub cells: Option<Vec<(usize, usize)>>,
    /// Path cost in cells (orthogonal 1, diagonal sqrt 2); infinite without a path.
    pub cost: f64,
    /// Nodes expanded.
    pub expansions: u64,
    /// Why there is no path (empty with one).
    pub reason: String,
}

/// Shortest 8-connected path on a raw occupancy grid (row-major, `true` = blocked),
/// without corner cutting: the MovingAI rules.
///
/// ```
/// use beadpath_core::planners::grid::grid_path;
/// // 3 x 3 with the centre blocked: corner to corner goes around, cost 4
/// let occ = [false, false, false, false, true, false, false, false, false];
/// let r = grid_path(&occ, 3, 3, (0, 0), (2, 2), true).unwrap();
/// assert!((r.cost - 4.0).abs() < 1e-12);
/// ```
///
/// # Errors
/// [`Error::InvalidInput`] when the sizes disagree or a cell is outside the grid.
pub fn grid_path(
    occ: &[bool],
    rows: usize,
    cols: usize,
    start: (usize, usize),
    goal: (usize, usize),
    astar: bool,
) -> Result<GridPathResult> {
    if rows == 0 || cols == 0 || occ.len() != rows * cols {
        return Err(Error::invalid(
            "occupancy",
            format!("{} cells for {rows} x {cols}", occ.len()),
            "must be a non-empty 2-D array",
        ));
    }
    if rows * cols >= u32::MAX as usize {
        return Err(Error::ResourceLimit {
            field: "occupancy".into(),
            value: format!("{rows} x {cols}"),
            needed: format!("{} cells", rows * cols),
            limit: format!("{} cells", u32::MAX - 1),
        });
    }
    for (name, (r, c)) in [("start", start), ("goal", goal)] {
        if r >= rows || c >= cols {
            return Err(Error::invalid(
                name,
                format!("({r}, {c})"),
                format!("outside the {rows} x {cols} grid"),
            ));
        }
    }
    let lattice = Lattice::from_occupancy(occ, rows, cols);
    for (name, (r, c)) in [("start", start), ("goal", goal)] {
        if lattice.blocked(r * cols + c) {
            return Ok(GridPathResult {
                cells: None,
                cost: f64::INFINITY,
                expansions: 0,
                reason: format!("{name} cell ({r}, {c}) is blocked"),
            });
        }
    }
    let s = (start.0 * cols + start.1) as u32;
    let g = (goal.0 * cols + goal.1) as u32;
    let heuristic = if astar {
        Heuristic::Octile
    } else {
        Heuristic::None
    };
    let out = lattice.search(
        &mut SearchBuffers::default(),
        &[(s, 0.0)],
        &[(g, 0.0)],
        heuristic,
        1.0,
        &Termination::default(),
    );
    let reason = if out.nodes.is_none() {
        "goal not reachable from start".to_string()
    } else {
        String::new()
    };
    Ok(GridPathResult {
        cells: out.nodes.map(|ns| {
            ns.iter()
                .map(|&n| (n as usize / cols, n as usize % cols))
                .collect()
        }),
        cost: out.cost,
        expansions: out.expansions,
        reason,
    })
}
