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
mod buckets;
pub mod dijkstra;
mod heuristic;
pub mod lazy_theta_star;
pub mod theta_star;

use crate::env::{keeps_clearance, Environment, Obstacle, CLEARANCE_EPS};
use crate::error::{Error, Result};
use crate::geometry::{Point, Segment};
use crate::path::Toolpath;
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, Termination,
};
use crate::prefetch::prefetch;
use std::cmp::Ordering;
use std::f64::consts::SQRT_2;

/// Bit of a cell's mask: the node itself is blocked.
const NODE_BLOCKED: u16 = 1 << 8;
/// Neighbour offsets; direction `d` and `d + 4` are opposite.
pub(crate) const DIRS: [(i64, i64); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];
/// Bytes of memory a lattice node may cost at most (mask, both search sides' cost
/// keys and lists of reached nodes).
const BYTES_PER_NODE: f64 = 26.0;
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
///
/// Once built (`finish`), bit `d` of a node's mask says whether the move in direction
/// `d` is unusable for any reason (edge not clear, neighbour blocked, corner cut, off the
/// grid), so a search reads one word per node it expands.
#[derive(Clone, Debug, Default)]
pub struct Lattice {
    nx: usize,
    ny: usize,
    mask: Vec<u16>,
    /// Index offset of a move in each direction.
    off: [isize; 8],
}

/// Reusable search memory. A node's cost is kept as a key, `!cost.to_bits()`, so that
/// the zeroed memory a new array gets from the OS means "not reached" (key 0 ranks
/// below every cost: costs are non-negative, where the bits of an `f64` order like the
/// value). Each search lists the nodes it reached and the next one resets only those, so
/// a query costs what it visits, never the grid size.
#[derive(Clone, Debug, Default)]
struct SearchBuffers {
    key: Vec<u64>,
    touched: Vec<u32>,
    /// The backward search's memory (bidirectional Dijkstra).
    back: Option<Box<SearchBuffers>>,
    /// Bucket vectors of both Dijkstra sides, kept for their allocations.
    rings: Vec<Vec<(u32, f64)>>,
    /// A*'s open list, kept for its allocations.
    open: buckets::BucketQueue,
}

/// The key of a cost (larger key = smaller cost).
#[inline]
fn key_of(c: f64) -> u64 {
    !c.to_bits()
}

/// The bound an old key must lie below for key `k` to improve it by more than rounding
/// noise: `k > old + NOISE_ULPS` written as `old < k - NOISE_ULPS` (both saturating, the
/// same test for every `old`), so a search computes it once per cost, not per neighbour.
#[inline]
fn improve_below(k: u64) -> u64 {
    k.saturating_sub(NOISE_ULPS)
}

/// Improvements of fewer units in the last place than this are rounding noise, not a
/// shorter path: the same lattice cost summed in another order. Ignoring them keeps a
/// node from being queued and expanded again for nothing. 2^16 ulps is 1.5e-11 relative,
/// far below the least difference between two distinct lattice costs a + b sqrt 2 on any
/// grid that fits in memory (about 1e-9 relative at 20000 cells per side).
const NOISE_ULPS: u64 = 1 << 16;

/// A*'s flood from the goals advances one node per this many expansions (a few per cent
/// of the search's work while the goal is reachable)...
const FLOOD_EVERY: u64 = 4;
/// ... from this many expansions on.
const FLOOD_AFTER: u64 = 4096;
/// Dijkstra starts loading a node's memory this many expansions before it expands it
/// (a few hundred nanoseconds ahead: about a cache miss).
const PREFETCH_AHEAD: usize = 8;
/// ... on lattices of at least this many nodes (smaller ones stay in cache).
const PREFETCH_FROM: usize = 1 << 18;
/// A*'s buckets of f per orthogonal move length.
const BUCKETS_PER_STEP: f64 = 32.0;

impl SearchBuffers {
    /// Size the arrays for `n` nodes and forget the previous search.
    fn begin(&mut self, n: usize) {
        if self.key.len() == n {
            for &v in &self.touched {
                self.key[v as usize] = 0;
            }
        } else {
            self.key = vec![0; n];
        }
        self.touched.clear();
    }

    /// Lower the cost of `v` to `c` if that improves it by more than rounding noise
    /// ([`NOISE_ULPS`]); true when it did.
    #[inline]
    fn relax(&mut self, v: usize, c: f64) -> bool {
        let k = key_of(c);
        let old = self.key[v];
        if old < improve_below(k) {
            if old == 0 {
                self.touched.push(v as u32);
            }
            self.key[v] = k;
            true
        } else {
            false
        }
    }

    /// [`SearchBuffers::relax`] over every usable move of `lattice` out of `u`, reached
    /// at cost `g`: `f(v, cost, direction)` for each neighbour improved. The two move
    /// classes' costs (`weight`: orthogonal, diagonal), keys and thresholds are computed
    /// once, not per move: the search loops' hot path.
    #[inline(always)]
    fn relax_moves(
        &mut self,
        lattice: &Lattice,
        u: usize,
        g: f64,
        weight: [f64; 2],
        mut f: impl FnMut(usize, f64, usize),
    ) {
        let cost = [g + weight[0], g + weight[1]];
        let k = [key_of(cost[0]), key_of(cost[1])];
        let need = [improve_below(k[0]), improve_below(k[1])];
        let (key, touched) = (&mut self.key[..], &mut self.touched);
        // First, branch-free, which of the eight neighbours this cost would improve; then
        // only those of the usable moves are taken. (A window that wraps to the next row
        // at the first or last column reads a key the mask then discards.)
        let nx = lattice.nx;
        let row =
            |r: usize| -> Option<&[u64; 3]> { key.get(r.checked_sub(1)?..r + 2)?.try_into().ok() };
        let better = match (u.checked_sub(nx).and_then(row), row(u), row(u + nx)) {
            // the three rows through the node, one bounds check each (directions as DIRS)
            (Some(s), Some(m), Some(n)) => {
                let (o, d) = (need[0], need[1]);
                u16::from(m[2] < o)
                    | u16::from(n[2] < d) << 1
                    | u16::from(n[1] < o) << 2
                    | u16::from(n[0] < d) << 3
                    | u16::from(m[0] < o) << 4
                    | u16::from(s[0] < d) << 5
                    | u16::from(s[1] < o) << 6
                    | u16::from(s[2] < d) << 7
            }
            // a node of the first or last row: an index off the grid counts as no gain
            _ => {
                let mut better = 0u16;
                for (d, &off) in lattice.off.iter().enumerate() {
                    let v = (u as isize + off) as usize;
                    let old = key.get(v).copied().unwrap_or(u64::MAX);
                    better |= u16::from(old < need[d & 1]) << d;
                }
                better
            }
        };
        let mut todo = !lattice.mask[u] & better;
        while todo != 0 {
            let d = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let v = (u as isize + lattice.off[d]) as usize;
            let c = d & 1;
            if key[v] == 0 {
                touched.push(v as u32);
            }
            key[v] = k[c];
            f(v, cost[c], d);
        }
    }

    /// True when `c` is worse than the best cost known for `v` (a stale queue entry).
    #[inline]
    fn stale(&self, v: usize, c: f64) -> bool {
        key_of(c) < self.key[v]
    }

    /// Mark `v` reached (reachability floods: cost 0), listing it when new.
    #[inline]
    fn mark(&mut self, v: usize) {
        if self.key[v] == 0 {
            self.key[v] = key_of(0.0);
            self.touched.push(v as u32);
        }
    }

    /// The cost of `v` in this search, if it has one.
    #[inline]
    fn get(&self, v: usize) -> Option<f64> {
        let k = self.key[v];
        (k != 0).then(|| f64::from_bits(!k))
    }
}

/// A heap entry of the best-first searches: `f` and `g` kept as their bit patterns,
/// which order like the values since both are non-negative, so the heap compares
/// integers instead of floats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Entry {
    f_bits: u64,
    g_bits: u64,
    node: u32,
}

impl Entry {
    /// The entry of `node` reached at cost `g`, ranked by `f`; both must be >= 0.
    #[inline]
    fn new(f: f64, g: f64, node: u32) -> Self {
        debug_assert!(f >= 0.0 && g >= 0.0);
        // `+ 0.0` turns a -0.0 into +0.0, whose bits order first
        Self {
            f_bits: (f + 0.0).to_bits(),
            g_bits: (g + 0.0).to_bits(),
            node,
        }
    }

    /// The entry's rank `f`.
    #[inline]
    fn f(&self) -> f64 {
        f64::from_bits(self.f_bits)
    }

    /// The entry's cost `g`.
    #[inline]
    fn g(&self) -> f64 {
        f64::from_bits(self.g_bits)
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    // Max-heap order: smaller f first, then larger g (deeper), then smaller node.
    #[inline]
    fn cmp(&self, o: &Self) -> Ordering {
        (o.f_bits, self.g_bits, o.node).cmp(&(self.f_bits, o.g_bits, self.node))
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

    /// Visit the usable moves from node `u`: `f(v, cost)` per free neighbour whose move
    /// is clear, diagonal moves only when both orthogonal neighbours are free.
    #[inline]
    fn moves(&self, u: usize, step: f64, mut f: impl FnMut(usize, f64)) {
        // `finish` folded every reason a move is unusable into the low mask bits.
        let mut free = !self.mask[u] & 0xFF;
        let diag = step * SQRT_2;
        while free != 0 {
            let d = free.trailing_zeros() as usize;
            free &= free - 1;
            let v = (u as isize + self.off[d]) as usize;
            f(v, if d % 2 == 1 { diag } else { step });
        }
    }

    /// Start loading what expanding node `u` will read: its mask, and its row of
    /// costs with the rows above and below (see [`crate::prefetch`]).
    #[inline(always)]
    fn prefetch_node(&self, buf: &SearchBuffers, u: usize) {
        prefetch(&self.mask, u);
        prefetch(&buf.key, u);
        prefetch(&buf.key, u.wrapping_sub(self.nx));
        prefetch(&buf.key, u + self.nx);
    }

    /// Fold into each node's mask every reason a move is unusable: a move off the grid,
    /// onto a blocked node, or diagonally past a blocked orthogonal neighbour (no corner
    /// cutting); a blocked node gets no moves. Called once, after all stamping: one
    /// branch-free pass over the nodes, reading the blocked bits of each node's eight
    /// neighbours from a copy padded by a free border (the compiler vectorises it).
    fn finish(&mut self) {
        let (nx, ny) = (self.nx, self.ny);
        for (d, &(dx, dy)) in DIRS.iter().enumerate() {
            self.off[d] = dy as isize * nx as isize + dx as isize;
        }
        self.seal_border();
        // blocked bits, 1 or 0, on an (nx + 2) x (ny + 2) grid with a free border
        let w = nx + 2;
        let mut blk = vec![0u16; w * (ny + 2)];
        for (row, src) in blk[w..].chunks_exact_mut(w).zip(self.mask.chunks_exact(nx)) {
            for (b, &m) in row[1..=nx].iter_mut().zip(src) {
                *b = (m >> 8) & 1;
            }
        }
        for (j, row) in self.mask.chunks_exact_mut(nx).enumerate() {
            // rows j - 1, j, j + 1 of the padded grid, each as three windows of `nx`
            // cells shifted by 0, 1 and 2 columns (west, here, east), all of one length
            // so that the loop below has no bounds checks and vectorises
            let win = |r: usize, k: usize| &blk[r * w + k..][..nx];
            let (sw, s, se) = (win(j, 0), win(j, 1), win(j, 2));
            let (wst, own, e) = (win(j + 1, 0), win(j + 1, 1), win(j + 1, 2));
            let (nw, n, ne) = (win(j + 2, 0), win(j + 2, 1), win(j + 2, 2));
            for i in 0..nx {
                let (e, ne, n, nw) = (e[i], ne[i], n[i], nw[i]);
                let (wst, sw, s, se) = (wst[i], sw[i], s[i], se[i]);
                // directions as in DIRS: 0 E, 1 NE, 2 N, 3 NW, 4 W, 5 SW, 6 S, 7 SE
                let lost = e
                    | ((ne | n | e) << 1)
                    | (n << 2)
                    | ((nw | n | wst) << 3)
                    | (wst << 4)
                    | ((sw | s | wst) << 5)
                    | (s << 6)
                    | ((se | s | e) << 7);
                // a blocked node (bit 8 of its own mask) loses every move
                row[i] |= lost | (0u16.wrapping_sub(own[i]) & 0xFF);
            }
        }
    }

    /// Block every move that would leave the grid.
    fn seal_border(&mut self) {
        let (nx, ny) = (self.nx, self.ny);
        // directions (see DIRS) that leave through each side
        let (right, up, left, down): (u16, u16, u16, u16) =
            (0b1000_0011, 0b0000_1110, 0b0011_1000, 0b1110_0000);
        for i in 0..nx {
            self.mask[i] |= down;
            self.mask[(ny - 1) * nx + i] |= up;
        }
        for j in 0..ny {
            self.mask[j * nx] |= left;
            self.mask[j * nx + nx - 1] |= right;
        }
    }

    /// Nodes from `end` back to one of `ends` (node, start cost) along reached nodes of
    /// `buf`, so that each step's cost is exactly the difference of the two costs. No
    /// parent links are kept: the node whose cost a node's cost was computed from is
    /// found again among its neighbours (costs are sums of the same terms, so the
    /// equality is exact in floating point). Should a cost rounded across a bucket edge
    /// have left no exact predecessor, the cheapest reached neighbour of lower cost is
    /// taken; costs fall strictly along the walk, so it ends at a start node.
    fn trace(&self, buf: &SearchBuffers, end: u32, ends: &[(u32, f64)], step: f64) -> Vec<u32> {
        let mut path = Vec::with_capacity(64);
        path.push(end);
        let mut cur = end as usize;
        // a node costlier than every end is not one (most of the walk)
        let top = ends.iter().fold(f64::NEG_INFINITY, |m, &(_, sc)| m.max(sc));
        let diag = step * SQRT_2;
        while let Some(c) = buf.get(cur) {
            if c <= top && ends.iter().any(|&(s, sc)| s as usize == cur && sc == c) {
                break;
            }
            // the exact predecessor of highest direction (directions from 7 down, so
            // the first found), else the cheapest reached neighbour of lower cost
            let mut exact = None;
            let mut free = !self.mask[cur] & 0xFF;
            while free != 0 {
                let d = 15 - free.leading_zeros() as usize;
                free &= !(1 << d);
                let p = (cur as isize + self.off[d]) as usize;
                let w = if d % 2 == 1 { diag } else { step };
                if buf.get(p).is_some_and(|cp| cp + w == c) {
                    exact = Some(p);
                    break;
                }
            }
            let next = exact.or_else(|| {
                let mut fallback: Option<(f64, usize)> = None;
                self.moves(cur, step, |p, w| {
                    if let Some(cp) = buf.get(p) {
                        if cp < c && fallback.is_none_or(|(b, _)| cp + w < b) {
                            fallback = Some((cp + w, p));
                        }
                    }
                });
                fallback.map(|(_, p)| p)
            });
            match next {
                Some(p) => {
                    path.push(p as u32);
                    cur = p;
                }
                None => break,
            }
        }
        path
    }

    /// Dijkstra from both ends: a forward search from the sources (start costs) and a
    /// backward one from the goals (end costs), each on Dial's buckets of width `step`
    /// (exact, since no move is shorter than `step`; a node whose cost rounds across a
    /// bucket edge is at worst expanded again). The side with the lower bucket floor
    /// expands a bucket; `mu`, the best start-to-goal cost through a node both sides
    /// have reached, is final once the two floors add up to it. The moves are symmetric
    /// (an edge is blocked from both ends, and a diagonal needs the same two orthogonal
    /// nodes both ways), so the backward search runs on the same lattice. About half the
    /// nodes of a one-sided search, and the same cost.
    fn dijkstra_bidirectional(
        &self,
        fwd: &mut SearchBuffers,
        sources: &[(u32, f64)],
        goals: &[(u32, f64)],
        step: f64,
        term: &Termination,
    ) -> SearchOutcome {
        const RING: usize = 8; // a move adds at most sqrt 2 steps; end costs span < 4
        let n = self.nx * self.ny;
        let mut bwd = fwd.back.take().unwrap_or_default();
        fwd.begin(n);
        bwd.begin(n);
        let inv_step = 1.0 / step;
        // on a lattice whose costs outgrow the caches, load each node's memory ahead
        let ahead_by = if n >= PREFETCH_FROM {
            PREFETCH_AHEAD
        } else {
            usize::MAX
        };
        let weight = [step, step * SQRT_2];
        // truncation = floor here (c >= 0); through i64, a cheaper conversion than to u64
        let bucket = |c: f64| (c * inv_step).max(0.0) as i64 as u64;
        let mut kept = std::mem::take(&mut fwd.rings);
        kept.resize_with(2 * RING, Vec::new);
        kept.iter_mut().for_each(Vec::clear);
        let (r0, r1) = kept.split_at_mut(RING);
        type Ring = [Vec<(u32, f64)>; RING];
        let (r0, r1): (&mut Ring, &mut Ring) = (
            r0.try_into().expect("RING bucket vectors per side"),
            r1.try_into().expect("RING bucket vectors per side"),
        );
        let rings = [r0, r1];
        // whether a side has queued entries: asked once per bucket, not counted per entry
        let queued = |ring: &Ring| ring.iter().any(|b| !b.is_empty());
        let mut k = [u64::MAX; 2];
        let mut mu = f64::INFINITY;
        let mut meet = NONE;
        for (side, ends) in [(0usize, sources), (1usize, goals)] {
            let buf: &mut SearchBuffers = if side == 0 { &mut *fwd } else { &mut bwd };
            for &(v, c) in ends {
                if buf.relax(v as usize, c) {
                    rings[side][(bucket(c) as usize) % RING].push((v, c));
                    k[side] = k[side].min(bucket(c));
                }
            }
        }
        // a node that is both a source and a goal
        for &(v, _) in goals {
            if let (Some(a), Some(b)) = (fwd.get(v as usize), bwd.get(v as usize)) {
                if a + b < mu {
                    mu = a + b;
                    meet = v;
                }
            }
        }
        let mut expansions = 0u64;
        let mut stopped = false;
        while queued(rings[0]) && queued(rings[1]) {
            for side in 0..2 {
                while rings[side][(k[side] as usize) % RING].is_empty() {
                    k[side] += 1;
                }
            }
            if (k[0] + k[1]) as f64 * step >= mu {
                break;
            }
            let side = usize::from(k[1] < k[0]);
            let (me, other) = if side == 0 {
                (&mut *fwd, &*bwd)
            } else {
                (&mut *bwd, &*fwd)
            };
            let slot = (k[side] as usize) % RING;
            // A node of this bucket has a cost in [k, k + 1) steps, so a move takes it to
            // bucket k + 1 (orthogonal) or k + 1 or k + 2 (diagonal): found by comparing
            // with the next two bucket edges, not by converting each cost. An entry whose
            // cost rounds below the next edge stays in this bucket (expanded in this pass).
            let edge = [(k[side] + 1) as f64 * step, (k[side] + 2) as f64 * step];
            while let Some((u, g)) = rings[side][slot].pop() {
                // the node expanded `ahead_by` expansions from now (newest first)
                let now = &rings[side][slot];
                if let Some(&(ahead, _)) = now.len().checked_sub(ahead_by).map(|i| &now[i]) {
                    self.prefetch_node(me, ahead as usize);
                }
                let uu = u as usize;
                if me.stale(uu, g) {
                    continue;
                }
                expansions += 1;
                if expansions.is_multiple_of(4096) && term.should_stop() {
                    stopped = true;
                    break;
                }
                let ring = &mut *rings[side];
                let (ortho, diag) = (g + weight[0], g + weight[1]);
                let slot = [
                    (slot + usize::from(ortho >= edge[0])) % RING,
                    (slot + usize::from(diag >= edge[0]) + usize::from(diag >= edge[1])) % RING,
                ];
                me.relax_moves(self, uu, g, weight, |v, ng, d| {
                    ring[slot[d & 1]].push((v as u32, ng));
                    if let Some(oc) = other.get(v) {
                        if ng + oc < mu {
                            mu = ng + oc;
                            meet = v as u32;
                        }
                    }
                });
            }
            if stopped {
                break;
            }
            k[side] += 1;
        }
        let nodes = (meet != NONE && !stopped).then(|| {
            let mut path = self.trace(fwd, meet, sources, step);
            path.reverse();
            path.extend(self.trace(&bwd, meet, goals, step).into_iter().skip(1));
            path
        });
        fwd.back = Some(bwd);
        fwd.rings = kept;
        SearchOutcome {
            cost: if nodes.is_some() { mu } else { f64::INFINITY },
            nodes,
            expansions,
            stopped,
        }
    }

    /// Shortest path from several sources (node, start cost) to several goals (node,
    /// end cost). `step` is the length of an orthogonal move. Dijkstra runs from both
    /// ends on bucket queues of width `step` (exact, since no move is shorter than
    /// `step`); A* on buckets of f (see [`Lattice::astar`]), the best successor going
    /// in last, or straight on when it belongs in the bucket being emptied.
    fn search(
        &self,
        buf: &mut SearchBuffers,
        sources: &[(u32, f64)],
        goals: &[(u32, f64)],
        heuristic: Heuristic,
        step: f64,
        term: &Termination,
    ) -> SearchOutcome {
        match heuristic {
            Heuristic::None => self.dijkstra_bidirectional(buf, sources, goals, step, term),
            Heuristic::Octile => self.astar(buf, sources, goals, step, term, BUCKETS_PER_STEP),
        }
    }

    /// A* with the octile heuristic on buckets of f, `per_step` buckets per `step` (any
    /// width gives the exact cost; narrower buckets re-expand fewer nodes).
    fn astar(
        &self,
        buf: &mut SearchBuffers,
        sources: &[(u32, f64)],
        goals: &[(u32, f64)],
        step: f64,
        term: &Termination,
        per_step: f64,
    ) -> SearchOutcome {
        buf.begin(self.nx * self.ny);
        let nx = self.nx;
        let mut to_goals = heuristic::OctileToGoals::new(
            goals
                .iter()
                .map(|&(g, t)| ((g as usize % nx) as i32, (g as usize / nx) as i32, t))
                .collect(),
            step,
        );
        // goals sit in a small block; test the block before the list
        let (gmin, gmax) = goals
            .iter()
            .fold((u32::MAX, 0u32), |(lo, hi), &(g, _)| (lo.min(g), hi.max(g)));
        let goal_term = |u: u32| -> Option<f64> {
            if u < gmin || u > gmax {
                return None;
            }
            goals
                .iter()
                .filter(|&&(g, _)| g == u)
                .map(|&(_, t)| t)
                .reduce(f64::min)
        };
        // lattice coordinates of a node (one integer division per expansion; a
        // successor's are its parent's plus the move's direction)
        let coords = |node: usize| -> (i32, i32) { ((node % nx) as i32, (node / nx) as i32) };
        let mut best_total = f64::INFINITY;
        let mut best_goal = NONE;
        let mut expansions = 0u64;
        let mut stopped = false;
        // The open list: buckets of f of width step / per_step, newest first
        // within a bucket (see `buckets`). A move raises f by at most twice its length
        // (h is consistent), which sizes the ring. A node expanded before its cost is
        // final (another node of its bucket improves it) is queued and expanded again,
        // so the cost is exact; the search ends once the buckets' floor reaches the
        // best cost found.
        let mut seeds = Vec::with_capacity(sources.len());
        for &(s, c) in sources {
            if buf.relax(s as usize, c) {
                let (i, j) = coords(s as usize);
                seeds.push(Entry::new(c + to_goals.at(i, j), c, s));
            }
        }
        let (f0, f_hi) = seeds.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), e| {
            (lo.min(e.f()), hi.max(e.f()))
        });
        let mut open = std::mem::take(&mut buf.open);
        open.reset(
            f0.min(f_hi),
            step / per_step,
            (f_hi - f0).max(0.0) + 2.0 * SQRT_2 * step,
        );
        for e in seeds {
            open.push(e);
        }
        // Beside a long search, a flood from the goals (reachability only, one node per
        // FLOOD_EVERY expansions from expansion FLOOD_AFTER on, in the backward
        // buffers): once it has exhausted the goals' component without holding a
        // source, no path exists. So a goal walled into a pocket is proved unreachable
        // after a few times the pocket's size, not after the start's whole component;
        // short searches never start it.
        let mut flood: Option<Box<SearchBuffers>> = None;
        let mut flood_head = 0usize;
        let mut flooding = true;
        let weight = [step, step * SQRT_2];
        'search: while let Some(floor) = open.advance() {
            if floor >= best_total {
                break;
            }
            // the best successor of the last expansion when it belongs in the current
            // bucket: it would go on top and come straight back out, so it skips the queue
            let mut next: Option<Entry> = None;
            while let Some(e) = next.take().or_else(|| open.pop_current()) {
                let (ef, eg) = (e.f(), e.g());
                if ef >= best_total {
                    continue;
                }
                let u = e.node as usize;
                if buf.stale(u, eg) {
                    continue;
                }
                expansions += 1;
                if expansions.is_multiple_of(4096) && term.should_stop() {
                    stopped = true;
                    break 'search;
                }
                if flooding && expansions >= FLOOD_AFTER && expansions.is_multiple_of(FLOOD_EVERY) {
                    let fl = flood.get_or_insert_with(|| {
                        let mut fl = buf.back.take().unwrap_or_default();
                        fl.begin(self.nx * self.ny);
                        for &(g, _) in goals {
                            fl.mark(g as usize);
                        }
                        fl
                    });
                    if let Some(&x) = fl.touched.get(flood_head) {
                        flood_head += 1;
                        self.moves(x as usize, step, |y, _| fl.mark(y));
                    } else {
                        flooding = false;
                        if !sources.iter().any(|&(s, _)| fl.get(s as usize).is_some()) {
                            break 'search; // the goals' component holds no source
                        }
                    }
                }
                if let Some(t) = goal_term(e.node) {
                    if eg + t < best_total {
                        best_total = eg + t;
                        best_goal = e.node;
                    }
                }
                let (ui, uj) = coords(u);
                // the best successor (least f, then deepest) goes in last, so that it is
                // the next out of its bucket: on a plateau of equal f the search runs
                // straight on instead of widening
                let mut best: Option<Entry> = None;
                buf.relax_moves(self, u, eg, weight, |v, ng, d| {
                    let (dx, dy) = DIRS[d];
                    let h = to_goals.at(ui + dx as i32, uj + dy as i32);
                    let entry = Entry::new(ng + h, ng, v as u32);
                    let out = match best {
                        Some(b) if b >= entry => entry,
                        Some(b) => {
                            best = Some(entry);
                            b
                        }
                        None => {
                            best = Some(entry);
                            return;
                        }
                    };
                    open.push(out);
                });
                if let Some(b) = best {
                    if open.in_current(&b) {
                        next = Some(b);
                    } else {
                        open.push(b);
                    }
                }
            }
        }
        buf.open = open;
        if flood.is_some() {
            buf.back = flood;
        }
        let nodes = (best_goal != NONE).then(|| {
            let mut path = self.trace(buf, best_goal, sources, step);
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

/// Coordinate of node index `i` along an axis: the centre of cell `i`, `(i + 0.5) size`.
/// Node indices fit in `u32` (the lattice has fewer than `u32::MAX` nodes), and the
/// `u32` conversion is cheaper than the `usize` one and gives the same value.
#[inline]
fn node_coord(i: usize, size: f64) -> f64 {
    (i as u32 as f64 + 0.5) * size
}

/// `floor(v)` clamped to `0..n`, for a node range's lower end (`as` saturates and maps
/// NaN to 0; truncation is the floor for `v >= 0`, and below 0 both clamp to 0).
#[inline]
fn cell_floor(v: f64, n: usize) -> usize {
    (v as i64).clamp(0, n as i64 - 1) as usize
}

/// `ceil(v)` clamped to `0..n`, for a node range's upper end.
#[inline]
fn cell_ceil(v: f64, n: usize) -> usize {
    let t = v as i64;
    t.saturating_add(i64::from((t as f64) < v))
        .clamp(0, n as i64 - 1) as usize
}

/// Stamp one disc obstacle (`center`, `radius`, clearance `c`) into `mask`: nodes closer
/// than `R = radius + c` are blocked, and so is every move between free nodes that
/// passes closer. A segment of length `L` whose ends are both at least `R` from the
/// centre comes within `R` only if one end is within `sqrt(R^2 + L^2 / 4)`, so only the
/// nodes within that radius are visited. Per row, the run of nodes well inside the disc
/// is blocked without a distance per node. A move's squared distance to the centre is
/// found by projection (end or perpendicular foot); only where it falls within a narrow
/// band of `R^2` does the environment's exact expression decide, so grid and environment
/// agree. A move is judged from each visited end (the same answer twice at worst).
#[allow(clippy::too_many_arguments)]
fn stamp_disc(
    mask: &mut [u16],
    nx: usize,
    ny: usize,
    size: f64,
    center: Point,
    radius: f64,
    c: f64,
) {
    let disc = Obstacle::Circle { center, radius };
    let big_r = radius + c;
    let big_r2 = big_r * big_r;
    // squared-distance band around R^2 where rounding could matter: decided exactly
    let band = 1e-6 * (1.0 + big_r2);
    let lim = |l: f64| (big_r2 + l * l / 4.0) * (1.0 + 1e-9) + 1e-9;
    let (lim_orth, lim_diag) = (lim(size), lim(size * SQRT_2));
    // every node this disc can block, or that is an end of a move it may block
    let outer2 = lim_diag.max(big_r2 + band) * (1.0 + 1e-12);
    let reach = outer2.sqrt();
    // nodes nearer than this are blocked outright (far inside the band)
    let inner2 = big_r2 - 2.0 * band;
    let pos = |i: usize, j: usize| Point::new(node_coord(i, size), node_coord(j, size));
    let blocked_at = |p: Point, d2: f64| -> bool {
        if (d2 - big_r2).abs() <= band {
            !keeps_clearance(disc.dist_point(p), c)
        } else {
            d2 < big_r2
        }
    };
    // moves as vectors, with their squared lengths and visiting limits
    let moves: [(f64, f64, f64, f64); 8] = std::array::from_fn(|d| {
        let (dx, dy) = DIRS[d];
        let l2 = if d % 2 == 1 {
            2.0 * size * size
        } else {
            size * size
        };
        let lim_d = if d % 2 == 1 { lim_diag } else { lim_orth };
        (dx as f64 * size, dy as f64 * size, l2, lim_d)
    });
    // in lattice units (node i at i): the centre, and the visited and inner radii
    let inv = 1.0 / size;
    let (cu, cv) = (center.x * inv - 0.5, center.y * inv - 0.5);
    for j in cell_floor(cv - reach * inv, ny)..=cell_ceil(cv + reach * inv, ny) {
        let y = node_coord(j, size);
        let dy2 = (y - center.y) * (y - center.y);
        let span2 = outer2 - dy2;
        if span2 < 0.0 {
            continue;
        }
        let half = span2.sqrt() * inv;
        let (i0, i1) = (cell_floor(cu - half, nx), cell_ceil(cu + half, nx));
        let row = j * nx;
        // The run [a, b) of nodes within the inner radius, blocked outright. Rounding
        // may move its ends by a node whose squared distance is within a few ulps of
        // `inner2`, two bands below R^2: still blocked, so the run needs no check.
        let (mut a, mut b) = (i0, i0);
        if inner2 - dy2 > 0.0 {
            let h = (inner2 - dy2).sqrt() * inv;
            // ceil(cu - h) ..= floor(cu + h), cut to the visited nodes i0 ..= i1
            let (lo, hi) = (cu - h, cu + h);
            let (tl, th) = (lo as i64, hi as i64);
            let first = tl + i64::from((tl as f64) < lo);
            let last = th - i64::from((th as f64) > hi);
            let end = i1 as i64 + 1;
            let a64 = first.clamp(i0 as i64, end);
            a = a64 as usize;
            b = (last + 1).clamp(a64, end) as usize;
            for m in &mut mask[row + a..row + b] {
                *m |= NODE_BLOCKED;
            }
        }
        for i in (i0..a).chain(b..=i1) {
            let p = pos(i, j);
            let du = p.dist_sq(center);
            if du >= outer2 {
                continue;
            }
            let u = row + i;
            if blocked_at(p, du) {
                mask[u] |= NODE_BLOCKED;
                continue;
            }
            if du >= lim_diag.max(lim_orth) {
                continue;
            }
            let cu = center - p;
            // only a move at less than 90 degrees from the centre's direction can come
            // nearer than the node: with the centre in sector k (of 45 degrees, k = 0 E,
            // counter-clockwise as DIRS), those are among directions k - 1 ..= k + 2
            let k = if cu.y >= 0.0 {
                if cu.x > 0.0 {
                    usize::from(cu.x <= cu.y)
                } else {
                    2 + usize::from(-cu.x >= cu.y)
                }
            } else if cu.x < 0.0 {
                4 + usize::from(cu.x >= cu.y)
            } else {
                6 + usize::from(cu.x >= -cu.y)
            };
            for m in 0..4 {
                let d = (k + 7 + m) & 7;
                let (sx, sy, l2, lim_d) = moves[d];
                if du >= lim_d {
                    continue;
                }
                // squared distance from the centre to the move p -> p + s
                let t = cu.x * sx + cu.y * sy;
                let ds2 = if t <= 0.0 {
                    du
                } else if t >= l2 {
                    du - 2.0 * t + l2
                } else {
                    du - t * t / l2
                };
                if ds2 > big_r2 + band {
                    continue;
                }
                let (vi, vj) = (i as i64 + DIRS[d].0, j as i64 + DIRS[d].1);
                if vi < 0 || vj < 0 || vi >= nx as i64 || vj >= ny as i64 {
                    continue;
                }
                let (vi, vj) = (vi as usize, vj as usize);
                let blocked = ds2 < big_r2 - band
                    || !keeps_clearance(disc.dist_segment(&Segment::new(p, pos(vi, vj))), c);
                if blocked {
                    mask[u] |= 1 << d;
                    mask[vj * nx + vi] |= 1 << ((d + 4) % 8);
                }
            }
        }
    }
}

/// Nodes a vertex joins the lattice at, each with its segment's length.
type Ends = Vec<(u32, f64)>;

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
        let pos = |i: usize, j: usize| Point::new(node_coord(i, size), node_coord(j, size));
        let idx_lo = |x: f64, n: usize| cell_floor(x / size - 0.5, n);
        let idx_hi = |x: f64, n: usize| cell_ceil(x / size - 0.5, n);
        let mut dist = Vec::new();
        for o in env.obstacles() {
            if let Obstacle::Circle { center, radius } = o {
                stamp_disc(&mut mask, nx, ny, size, *center, *radius, c);
                continue;
            }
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
            let inside = |vi: i64, vj: i64| {
                vi >= i0 as i64 && vj >= j0 as i64 && vi <= i1 as i64 && vj <= j1 as i64
            };
            // A polygon: `dist` holds, per footprint node, its distance to the region
            // (the environment's exact expression, so grid and environment agree).
            dist.clear();
            dist.resize(w * (j1 - j0 + 1), f64::INFINITY);
            let (lim_orth, lim_diag) = match o {
                Obstacle::Circle { .. } => continue, // stamped by `stamp_disc` above
                Obstacle::Polygon(_) => {
                    for j in j0..=j1 {
                        for i in i0..=i1 {
                            let d = o.dist_point(pos(i, j));
                            let blocked = !keeps_clearance(d, c);
                            if blocked {
                                mask[j * nx + i] |= NODE_BLOCKED;
                            }
                            dist[(j - j0) * w + (i - i0)] = if blocked { -1.0 } else { d };
                        }
                    }
                    // every point of a segment is within L / 2 of an end
                    (c + half_diag, c + half_diag)
                }
            };
            let lim = |d: usize| if d % 2 == 1 { lim_diag } else { lim_orth };
            let lim_max = lim_orth.max(lim_diag);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let du = dist[(j - j0) * w + (i - i0)];
                    if du < 0.0 || du >= lim_max {
                        continue; // blocked nodes' edges are never used; far nodes' edges are decided by the near end
                    }
                    for (d, &(dx, dy)) in DIRS.iter().enumerate() {
                        let (vi, vj) = (i as i64 + dx, j as i64 + dy);
                        if !inside(vi, vj) {
                            continue;
                        }
                        let (vi, vj) = (vi as usize, vj as usize);
                        let dv = dist[(vj - j0) * w + (vi - i0)];
                        // each edge once: from its end with the smaller key (ties: dirs 0..3)
                        if dv < 0.0 || du.min(dv) >= lim(d) || dv < du || (dv == du && d >= 4) {
                            continue;
                        }
                        if !keeps_clearance(
                            o.dist_segment(&Segment::new(pos(i, j), pos(vi, vj))),
                            c,
                        ) {
                            mask[j * nx + i] |= 1 << d;
                            mask[vj * nx + vi] |= 1 << ((d + 4) % 8);
                        }
                    }
                }
            }
        }
        Ok(Self {
            lattice: {
                let mut l = Lattice {
                    nx,
                    ny,
                    mask,
                    off: [0; 8],
                };
                l.finish();
                l
            },
            size,
        })
    }

    /// The grid in `slot`, built there first when the planner was not prepared; a
    /// build error becomes an `Invalid` leg.
    pub(crate) fn ensure<'a>(
        slot: &'a mut Option<EnvGrid>,
        env: &Environment,
        size: f64,
    ) -> std::result::Result<&'a EnvGrid, LegPlan> {
        if slot.is_none() {
            let built = Self::build(env, size).map_err(|e| {
                LegPlan::without_path(PlanStatus::Invalid, e.to_string(), PlanStats::default())
            })?;
            *slot = Some(built);
        }
        slot.as_ref().ok_or_else(|| {
            LegPlan::without_path(
                PlanStatus::Invalid,
                "grid not prepared",
                PlanStats::default(),
            )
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
            node_coord(n % self.lattice.nx, self.size),
            node_coord(n / self.lattice.nx, self.size),
        )
    }

    /// The start's and the goal's connectors (see `connectors`), or a `Failed` leg
    /// naming the vertex that reaches no free node.
    pub(crate) fn endpoints(
        &self,
        env: &Environment,
        start: Point,
        goal: Point,
        stats: &mut PlanStats,
    ) -> std::result::Result<(Ends, Ends), LegPlan> {
        self.endpoints_reusing(env, start, goal, stats, &mut None)
    }

    /// [`EnvGrid::endpoints`] that takes the start's list from `last` when `last` holds
    /// the previous leg's goal and it is this leg's start (consecutive legs share a
    /// vertex), and leaves this leg's goal list there for the next leg. `last` must be
    /// cleared whenever the grid or the environment changes.
    pub(crate) fn endpoints_reusing(
        &self,
        env: &Environment,
        start: Point,
        goal: Point,
        stats: &mut PlanStats,
        last: &mut Option<(Point, Ends)>,
    ) -> std::result::Result<(Ends, Ends), LegPlan> {
        let sources = match last.take() {
            Some((v, list)) if v == start => list,
            _ => self.connectors(env, start, stats),
        };
        let goals = self.connectors(env, goal, stats);
        *last = Some((goal, goals.clone()));
        for (list, v) in [(&sources, start), (&goals, goal)] {
            if list.is_empty() {
                return Err(LegPlan::without_path(
                    PlanStatus::Failed,
                    format!(
                        "no free node of the {} mm grid is reachable by a clear segment from vertex ({}, {})",
                        self.size, v.x, v.y
                    ),
                    *stats,
                ));
            }
        }
        Ok((sources, goals))
    }

    /// Free nodes near `v` that `v` reaches by a clear segment, with that segment's length.
    fn connectors(&self, env: &Environment, v: Point, stats: &mut PlanStats) -> Vec<(u32, f64)> {
        let (nx, ny) = (self.lattice.nx as i64, self.lattice.ny as i64);
        let ci = (v.x / self.size - 0.5).floor() as i64;
        let cj = (v.y / self.size - 0.5).floor() as i64;
        let mut out = Vec::with_capacity(16);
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
    /// The previous leg's goal and its connectors (see [`EnvGrid::endpoints_reusing`]).
    last_goal: Option<(Point, Ends)>,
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
            last_goal: None,
        }
    }
}

impl Planner for GridPlanner {
    fn prepare(&mut self, env: &Environment, _ctx: &LegContext) -> Result<()> {
        self.grid = Some(EnvGrid::build(env, self.size)?);
        self.last_goal = None;
        Ok(())
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        if self.grid.is_none() {
            self.last_goal = None; // a grid built here: no list of another grid's
        }
        let grid = match EnvGrid::ensure(&mut self.grid, env, self.size) {
            Ok(g) => g,
            Err(leg) => return leg,
        };
        let mut stats = PlanStats {
            nodes: (grid.lattice.nx * grid.lattice.ny) as u64,
            ..PlanStats::default()
        };
        let ends = grid.endpoints_reusing(env, start, goal, &mut stats, &mut self.last_goal);
        let (sources, goals) = match ends {
            Ok(ends) => ends,
            Err(leg) => return leg,
        };
        let size = self.size;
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

/// A raw occupancy grid kept for many queries: the lattice is built once and the
/// search memory is reused, so a query costs what it visits, not the grid size.
///
/// ```
/// use beadpath_core::planners::grid::GridMap;
/// let occ = [false, false, false, false, true, false, false, false, false];
/// let mut map = GridMap::new(occ.iter().copied(), 3, 3).unwrap();
/// let r = map.path((0, 0), (2, 2), true).unwrap();
/// assert!((r.cost - 4.0).abs() < 1e-12);
/// let back = map.path((2, 2), (0, 0), false).unwrap();
/// assert!((back.cost - 4.0).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct GridMap {
    lattice: Lattice,
    buffers: SearchBuffers,
}

impl GridMap {
    /// A map from row-major occupancy values (`true` = blocked), `rows x cols`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the count disagrees with the shape or the grid is
    /// empty; [`Error::ResourceLimit`] past `u32::MAX - 1` cells.
    pub fn new(occ: impl ExactSizeIterator<Item = bool>, rows: usize, cols: usize) -> Result<Self> {
        let n = occ.len();
        if rows == 0 || cols == 0 || n != rows * cols {
            return Err(Error::invalid(
                "occupancy",
                format!("{n} cells for {rows} x {cols}"),
                "must be a non-empty 2-D array",
            ));
        }
        if n >= u32::MAX as usize {
            return Err(Error::ResourceLimit {
                field: "occupancy".into(),
                value: format!("{rows} x {cols}"),
                needed: format!("{n} cells"),
                limit: format!("{} cells", u32::MAX - 1),
            });
        }
        let mut lattice = Lattice {
            nx: cols,
            ny: rows,
            mask: occ.map(|b| if b { NODE_BLOCKED } else { 0 }).collect(),
            off: [0; 8],
        };
        lattice.finish();
        Ok(Self {
            lattice,
            buffers: SearchBuffers::default(),
        })
    }

    /// Rows of the grid.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.lattice.ny
    }

    /// Columns of the grid.
    #[must_use]
    pub fn cols(&self) -> usize {
        self.lattice.nx
    }

    /// Shortest 8-connected path between two `(row, col)` cells, without corner
    /// cutting (A* with the octile heuristic, or Dijkstra).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming `start` or `goal` outside the grid.
    pub fn path(
        &mut self,
        start: (usize, usize),
        goal: (usize, usize),
        astar: bool,
    ) -> Result<GridPathResult> {
        let (rows, cols) = (self.lattice.ny, self.lattice.nx);
        for (name, (r, c)) in [("start", start), ("goal", goal)] {
            if r >= rows || c >= cols {
                return Err(Error::invalid(
                    name,
                    format!("({r}, {c})"),
                    format!("outside the {rows} x {cols} grid"),
                ));
            }
        }
        for (name, (r, c)) in [("start", start), ("goal", goal)] {
            if self.lattice.blocked(r * cols + c) {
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
        let out = self.lattice.search(
            &mut self.buffers,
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
}

/// Shortest 8-connected path on a raw occupancy grid (row-major, `true` = blocked),
/// without corner cutting: the MovingAI rules. One query; use [`GridMap`] for many.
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
    GridMap::new(occ.iter().copied(), rows, cols)?.path(start, goal, astar)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Polygon;
    use crate::planners::sampling::rng::Sampler;

    /// A planner that reuses the previous leg's goal connectors as the next start's
    /// plans every leg of a closed structure exactly as a fresh planner per leg does
    /// (same status, path and cost), for A* and Dijkstra, including legs whose vertex
    /// has no clear connector and legs planned out of order.
    #[test]
    fn reused_connectors_plan_like_fresh_ones() {
        let mut rng = crate::planners::sampling::rng::Sampler::new(11);
        let mut u = move || rng.unit();
        let params = Params::resolve("astar", &GRID_PARAMS, &[("grid_size".into(), 7.0)]).unwrap();
        for case in 0..40 {
            let obs: Vec<Obstacle> = (0..(case + 5))
                .map(|_| Obstacle::Circle {
                    center: Point::new(u() * 400.0, u() * 400.0),
                    radius: u() * 8.0,
                })
                .collect();
            let env = Environment::new(400.0, 400.0, 6.0, obs).unwrap();
            let verts: Vec<Point> = (0..5)
                .map(|_| Point::new(u() * 400.0, u() * 400.0))
                .collect();
            let ctx = LegContext::default();
            for h in [Heuristic::Octile, Heuristic::None] {
                let mut reused = GridPlanner::new(&params, h);
                reused.prepare(&env, &ctx).unwrap();
                // consecutive legs, then legs out of order (starts that are not the
                // previous goal), then a leg again
                for k in [0, 1, 2, 3, 4, 2, 0, 3, 3] {
                    let (a, b) = (verts[k], verts[(k + 1) % verts.len()]);
                    let mut fresh = GridPlanner::new(&params, h);
                    fresh.prepare(&env, &ctx).unwrap();
                    let (x, y) = (reused.plan(&env, a, b, &ctx), fresh.plan(&env, a, b, &ctx));
                    assert_eq!(x.status, y.status, "case {case} leg {k}");
                    assert_eq!(x.reason, y.reason, "case {case} leg {k}");
                    assert_eq!(x.path, y.path, "case {case} leg {k}");
                    assert_eq!(
                        x.stats.expansions, y.stats.expansions,
                        "case {case} leg {k}"
                    );
                }
            }
        }
    }

    /// A* on buckets of any width, even several moves wide (where many nodes are
    /// expanded before their cost is final and must be expanded again), finds the cost
    /// of bidirectional Dijkstra, with several sources and goals at fractional end costs.
    #[test]
    fn astar_is_exact_for_any_bucket_width() {
        let mut rng = Sampler::new(0xB0C4E7);
        let mut checked = 0;
        for case in 0..40 {
            let (w, h) = (300.0 + 200.0 * rng.unit(), 250.0 + 200.0 * rng.unit());
            let obs: Vec<Obstacle> = (0..(10 + case * 3))
                .map(|_| Obstacle::Circle {
                    center: Point::new(rng.unit() * w, rng.unit() * h),
                    radius: 8.0 * rng.unit(),
                })
                .collect();
            let env = Environment::new(w, h, 6.0, obs).unwrap();
            let size = [10.0, 7.0, 5.5][case % 3];
            let grid = EnvGrid::build(&env, size).unwrap();
            let l = &grid.lattice;
            let n = (l.nx * l.ny) as u32;
            let ends = |rng: &mut Sampler| -> Vec<(u32, f64)> {
                (0..(1 + (rng.unit() * 5.0) as usize))
                    .map(|_| {
                        (
                            ((rng.unit() * f64::from(n)) as u32).min(n - 1),
                            rng.unit() * 2.0 * size,
                        )
                    })
                    .filter(|&(v, _)| !l.blocked(v as usize))
                    .collect()
            };
            let (src, dst) = (ends(&mut rng), ends(&mut rng));
            if src.is_empty() || dst.is_empty() {
                continue;
            }
            let term = Termination::default();
            let mut buf = SearchBuffers::default();
            let want = l
                .dijkstra_bidirectional(&mut buf, &src, &dst, size, &term)
                .cost;
            checked += usize::from(want.is_finite());
            for per_step in [0.2, 1.0, 4.0, BUCKETS_PER_STEP] {
                let got = l.astar(&mut buf, &src, &dst, size, &term, per_step);
                assert!(
                    (got.cost == want) || (got.cost - want).abs() <= 1e-9 * want,
                    "case {case}, {per_step} buckets per step: {} vs {want}",
                    got.cost
                );
                if let Some(nodes) = &got.nodes {
                    // the path's own cost: its end terms plus its moves
                    let pos = |v: u32| grid.position(v);
                    let len: f64 = nodes.windows(2).map(|p| pos(p[0]).dist(pos(p[1]))).sum();
                    let s = src
                        .iter()
                        .filter(|e| e.0 == nodes[0])
                        .map(|e| e.1)
                        .fold(f64::INFINITY, f64::min);
                    let t = dst
                        .iter()
                        .filter(|e| e.0 == *nodes.last().unwrap())
                        .map(|e| e.1)
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        (s + len + t - want).abs() <= 1e-9 * want,
                        "case {case}: path cost {}",
                        s + len + t
                    );
                }
            }
        }
        assert!(checked >= 30, "only {checked} cases with a path");
    }

    /// Every node and move of a built lattice agrees with the environment's exact
    /// queries: a node is free exactly when its centre is clear, and a move is usable
    /// exactly when both nodes are free, the segment between them is clear, and (for a
    /// diagonal) both orthogonal neighbours are free.
    #[test]
    fn lattice_agrees_with_the_environment() {
        let mut s = 0x2545_F491_4F6C_DD1Du64;
        let mut u = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..60 {
            let (w, h) = (200.0 + 100.0 * u(), 150.0 + 100.0 * u());
            let mut obs: Vec<Obstacle> = (0..(1 + case % 12))
                .map(|_| Obstacle::Circle {
                    center: Point::new(u() * (w + 40.0) - 20.0, u() * (h + 40.0) - 20.0),
                    radius: if u() < 0.5 { 0.0 } else { u() * 25.0 },
                })
                .collect();
            if case % 3 == 0 {
                let (x, y) = (u() * w, u() * h);
                obs.push(Obstacle::Polygon(Polygon::new(vec![
                    Point::new(x, y),
                    Point::new(x + 30.0, y + 5.0),
                    Point::new(x + 10.0, y + 25.0),
                ])));
            }
            let c = [0.0, 4.0, 10.0, 20.0][case % 4];
            let env = Environment::new(w, h, c, obs).unwrap();
            let size = [12.0, 5.0, 7.7, 3.0][(case / 4) % 4];
            let grid = EnvGrid::build(&env, size).unwrap();
            let l = &grid.lattice;
            let (nx, ny) = (l.nx as i64, l.ny as i64);
            let free = |i: i64, j: i64| {
                i >= 0 && j >= 0 && i < nx && j < ny && !l.blocked((j * nx + i) as usize)
            };
            for j in 0..ny {
                for i in 0..nx {
                    let n = (j * nx + i) as u32;
                    let p = grid.position(n);
                    assert_eq!(
                        free(i, j),
                        env.point_clear(p),
                        "case {case} node ({i}, {j})"
                    );
                    let mut usable = [false; 8];
                    l.moves(n as usize, size, |v, _| {
                        let (vi, vj) = ((v % l.nx) as i64, (v / l.nx) as i64);
                        let d = DIRS.iter().position(|&dd| dd == (vi - i, vj - j)).unwrap();
                        usable[d] = true;
                    });
                    for (d, &(dx, dy)) in DIRS.iter().enumerate() {
                        let (vi, vj) = (i + dx, j + dy);
                        let want = free(i, j)
                            && free(vi, vj)
                            && (d % 2 == 0 || (free(vi, j) && free(i, vj)))
                            && env.segment_clear(p, grid.position((vj * nx + vi) as u32));
                        assert_eq!(usable[d], want, "case {case} move ({i}, {j}) dir {d}");
                    }
                }
            }
        }
    }
}
