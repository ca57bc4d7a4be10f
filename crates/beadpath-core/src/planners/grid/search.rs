//! The shared search machinery of `dijkstra` and `astar` (and the heap entry of
//! `theta_star`): reusable search memory with cost keys, the exact bidirectional
//! Dijkstra on bucket queues, A* on buckets of f with the octile heuristic, and the
//! parent-free trace back of the path.

use super::heuristic::GoalBound;
use super::lattice::{Lattice, DIRS};
use super::{buckets, flood, heuristic, spare};
use crate::first_touch;
use crate::planners::heap::HeapEntry;
use crate::planning::Termination;
use crate::prefetch::prefetch;
use std::f64::consts::SQRT_2;

pub(super) const NONE: u32 = u32::MAX;

/// Reusable search memory. A node's cost is kept as a key, `!cost.to_bits()`, so that
/// the zeroed memory a new array gets from the OS means "not reached" (key 0 ranks
/// below every cost: costs are non-negative, where the bits of an `f64` order like the
/// value). Each search lists the nodes it reached and the next one resets only those, so
/// a query costs what it visits, never the grid size.
#[derive(Clone, Debug, Default)]
pub(super) struct SearchBuffers {
    pub(super) key: Vec<u64>,
    pub(super) touched: Vec<u32>,
    /// The backward search's memory (bidirectional Dijkstra).
    pub(super) back: Option<Box<SearchBuffers>>,
    /// Bucket vectors of both Dijkstra sides, kept for their allocations.
    pub(super) rings: Vec<Vec<(u32, f64)>>,
    /// A*'s open list, kept for its allocations.
    pub(super) open: buckets::BucketQueue,
    /// A*'s reachability flood from the goals.
    pub(super) flood: flood::Flood,
    /// The ends (node, end cost) the backward side of the last bidirectional Dijkstra
    /// was seeded from, while that side's state (`back`, the second half of `rings`,
    /// `back_bucket`) is intact: a search from exactly these sources resumes it as its
    /// forward side (see [`Lattice::dijkstra_bidirectional`]).
    pub(super) resumable: Option<Vec<(u32, f64)>>,
    /// The bucket the backward side of the last bidirectional Dijkstra stopped at.
    pub(super) back_bucket: u64,
    /// The forward side of the last bidirectional Dijkstra that started afresh, kept
    /// whole: a later search whose goals are exactly its sources (the last leg of a
    /// closed structure, back to the first vertex) resumes it as its backward side.
    pub(super) first: Option<Box<KeptSide>>,
}

impl Drop for SearchBuffers {
    /// The cost array goes back to the thread's spares (see [`spare`]) for the next
    /// plan's searches.
    fn drop(&mut self) {
        spare::give(std::mem::take(&mut self.key), &self.touched);
    }
}

/// One side of a bidirectional Dijkstra kept to be resumed: its costs and reached
/// nodes, its bucket vectors, the bucket it stopped at and the ends it grew from.
#[derive(Clone, Debug, Default)]
pub(super) struct KeptSide {
    pub(super) side: SearchBuffers,
    pub(super) rings: Vec<Vec<(u32, f64)>>,
    pub(super) bucket: u64,
    pub(super) ends: Vec<(u32, f64)>,
}

/// A fresh search's forward side is kept for the last leg (see [`SearchBuffers::first`])
/// on lattices of at most this many nodes (8 bytes a node; larger lattices reuse that
/// memory for the next search instead).
pub(super) const KEEP_FIRST_NODES: usize = 1 << 20;

/// The key of a cost (larger key = smaller cost).
#[inline]
pub(super) fn key_of(c: f64) -> u64 {
    !c.to_bits()
}

/// The bound an old key must lie below for key `k` to improve it by more than rounding
/// noise: `k > old + NOISE_ULPS` written as `old < k - NOISE_ULPS` (both saturating, the
/// same test for every `old`), so a search computes it once per cost, not per neighbour.
#[inline]
pub(super) fn improve_below(k: u64) -> u64 {
    k.saturating_sub(NOISE_ULPS)
}

/// Improvements of fewer units in the last place than this are rounding noise, not a
/// shorter path: the same lattice cost summed in another order. Ignoring them keeps a
/// node from being queued and expanded again for nothing. 2^16 ulps is 1.5e-11 relative,
/// far below the least difference between two distinct lattice costs a + b sqrt 2 on any
/// grid that fits in memory (about 1e-9 relative at 20000 cells per side).
pub(super) const NOISE_ULPS: u64 = 1 << 16;

/// A*'s flood from the goals advances one node per this many expansions (a walled-in
/// goal is proved unreachable after 16 times its pocket's size; on the 16 M-node site one
/// node per 4 cost about 10 % of a far query, since its nodes lie away from the search's
/// band and miss the caches)...
pub(super) const FLOOD_EVERY: u64 = 16;
/// ... from this many expansions on.
pub(super) const FLOOD_AFTER: u64 = 4096;
/// Dijkstra starts loading a node's memory this many expansions before it expands it
/// (a few hundred nanoseconds ahead: about a cache miss).
pub(super) const PREFETCH_AHEAD: usize = 8;
/// ... on lattices of at least this many nodes (smaller ones stay in cache).
pub(super) const PREFETCH_FROM: usize = 1 << 18;
/// A* starts loading the memory of this many of the next entries of its current
/// bucket whenever it takes one from the queue (see [`Lattice::astar`]).
pub(super) const ASTAR_PREFETCH_DEPTH: usize = 2;
/// A*'s buckets of f per orthogonal move length.
pub(super) const BUCKETS_PER_STEP: f64 = 32.0;
/// Nodes a fresh search's list of reached nodes has room for at once (at most the
/// lattice's); beyond, it grows by doubling.
const RESERVE_TOUCHED: usize = 4096;
/// A primed search memory ([`SearchBuffers::prime`]) has room for the reached nodes and
/// queue entries of a band this many nodes wide across the lattice (`PRIMED_BAND (nx +
/// ny)` of each). The site's far query with 4 landmarks reaches 10.4 (nx + ny) nodes and
/// queues at most 14.9 (nx + ny) entries at once; a search that needs more grows its
/// lists as an unprimed one does.
pub(super) const PRIMED_BAND: usize = 32;
/// Entries each of Dijkstra's bucket vectors has room for at once (a front of a few
/// hundred nodes on a lattice of a few thousand); beyond, they grow by doubling.
const RESERVE_BUCKET: usize = 256;

impl SearchBuffers {
    /// Forget the kept backward search (the lattice changed, or another search is
    /// about to use its memory).
    pub(super) fn forget(&mut self) {
        self.resumable = None;
        self.first = None;
    }

    /// Size the arrays for `n` nodes and forget the previous search.
    pub(super) fn begin(&mut self, n: usize) {
        if self.key.len() == n {
            for &v in &self.touched {
                self.key[v as usize] = 0;
            }
        } else {
            spare::give(std::mem::take(&mut self.key), &self.touched);
            self.key = spare::zeroed(n);
            // room for the nodes a short search reaches, taken at once rather than by
            // doubling (a plan's buffers start empty)
            self.touched.reserve(n.min(RESERVE_TOUCHED));
        }
        self.touched.clear();
    }

    /// Make the first A* search on `lattice` cost what a later one does: the cost keys
    /// sized for its nodes and every page of them mapped now, and room, mapped too, for
    /// the reached nodes and queue entries of a band [`PRIMED_BAND`] nodes wide across the
    /// lattice, the goal-side flood's marks and its list (see [`crate::first_touch`]).
    /// Otherwise a search pays the operating system's first touch of each page it
    /// reaches. The memory is then resident whether a search reaches it or not: 8 bytes
    /// a node of keys, an eighth of a byte of flood marks, and `28 PRIMED_BAND (nx + ny)`
    /// bytes of lists.
    pub(super) fn prime(&mut self, lattice: &Lattice) {
        let n = lattice.nx * lattice.ny;
        let room = (PRIMED_BAND * (lattice.nx + lattice.ny)).min(n);
        self.forget();
        self.begin(n);
        first_touch::pages(&mut self.key, 0);
        first_touch::spare(&mut self.touched, room, 0);
        self.flood.prime(n, room / FLOOD_EVERY as usize);
        self.open.prime(room);
    }

    /// Lower the cost of `v` to `c` if that improves it by more than rounding noise
    /// ([`NOISE_ULPS`]); true when it did.
    #[inline]
    pub(super) fn relax(&mut self, v: usize, c: f64) -> bool {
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
    pub(super) fn relax_moves(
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
        // the three rows through the node, one window of 2 nx + 3 keys (directions as
        // DIRS; within the window every row is in bounds)
        let window = u
            .checked_sub(nx + 1)
            .and_then(|lo| key.get(lo..lo + 2 * nx + 3));
        let better = match window {
            Some(w) => {
                let (s, m, n) = (&w[..3], &w[nx..nx + 3], &w[2 * nx..2 * nx + 3]);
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
    pub(super) fn stale(&self, v: usize, c: f64) -> bool {
        key_of(c) < self.key[v]
    }

    /// The cost of `v` in this search, if it has one.
    #[inline]
    pub(super) fn get(&self, v: usize) -> Option<f64> {
        let k = self.key[v];
        (k != 0).then(|| f64::from_bits(!k))
    }
}

/// The heap entry of the lattice searches (A*'s bucket queue, Theta*'s heap): the
/// shared [`HeapEntry`] with the node as its tie-break (`tie`), built by
/// [`HeapEntry::non_negative`] (costs are never negative).
pub(super) type Entry = HeapEntry<u32>;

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
    /// Start loading what expanding node `u` will read: its mask, and its row of
    /// costs with the rows above and below (see [`crate::prefetch`]).
    #[inline(always)]
    pub(super) fn prefetch_node(&self, buf: &SearchBuffers, u: usize) {
        prefetch(&self.mask, u);
        prefetch(&buf.key, u);
        prefetch(&buf.key, u.wrapping_sub(self.nx));
        prefetch(&buf.key, u + self.nx);
    }

    /// Nodes from `end` back to one of `ends` (node, start cost) along reached nodes of
    /// `buf`, so that each step's cost is exactly the difference of the two costs. No
    /// parent links are kept: the node whose cost a node's cost was computed from is
    /// found again among its neighbours (costs are sums of the same terms, so the
    /// equality is exact in floating point). Should a cost rounded across a bucket edge
    /// have left no exact predecessor, the cheapest reached neighbour of lower cost is
    /// taken; costs fall strictly along the walk, so it ends at a start node.
    pub(super) fn trace(
        &self,
        buf: &SearchBuffers,
        end: u32,
        ends: &[(u32, f64)],
        step: f64,
    ) -> Vec<u32> {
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
    /// have reached, is final once the two floors plus one move add up to it. The moves
    /// are symmetric (an edge is blocked from both ends, and a diagonal needs the same
    /// two orthogonal nodes both ways), so the backward search runs on the same lattice.
    /// About half the nodes of a one-sided search, and the same cost. Both sides stay
    /// uniform-cost searches (no heuristic orders them): a side resumed from an earlier
    /// search (the last backward side as this forward side, the first fresh forward side
    /// as the backward side of a search back to its sources) goes on expanding by cost
    /// exactly as if it had never stopped.
    pub(super) fn dijkstra_bidirectional(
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
        let mut kept = std::mem::take(&mut fwd.rings);
        let mut k = [u64::MAX; 2];
        // The last search's backward side grew from these very ends on this lattice: it
        // goes on as this search's forward side (its costs below its bucket are final,
        // the rest are tentative, as in any Dijkstra stopped between two buckets), and
        // the old forward side's memory becomes the new backward side.
        let resume = fwd.resumable.take().is_some_and(|ends| ends == sources)
            && bwd.key.len() == n
            && kept.len() == 2 * RING;
        if resume {
            std::mem::swap(&mut fwd.key, &mut bwd.key);
            std::mem::swap(&mut fwd.touched, &mut bwd.touched);
            let (a, b) = kept.split_at_mut(RING);
            a.swap_with_slice(b);
            k[0] = fwd.back_bucket;
        } else {
            fwd.begin(n);
            kept.resize_with(2 * RING, Vec::new);
            kept[..RING].iter_mut().for_each(Vec::clear);
        }
        // bucket vectors that start empty (a new search, a side kept away) take their
        // room at once rather than by doubling
        let room = (n / RING).clamp(1, RESERVE_BUCKET);
        kept.iter_mut().for_each(|r| r.reserve(room));
        // The first search's forward side grew from these very ends (a closed
        // structure's last leg ends where its first began): it goes on as this search's
        // backward side, for the same reason (the moves are symmetric).
        let back_to_first = fwd
            .first
            .as_ref()
            .is_some_and(|f| f.ends == goals && f.side.key.len() == n && f.rings.len() == RING);
        let first = if back_to_first {
            fwd.first.take()
        } else {
            None
        };
        let resume_back = first.is_some();
        if let Some(mut f) = first {
            std::mem::swap(&mut bwd.key, &mut f.side.key);
            std::mem::swap(&mut bwd.touched, &mut f.side.touched);
            kept[RING..].swap_with_slice(&mut f.rings);
            k[1] = f.bucket;
        } else {
            bwd.begin(n);
            kept[RING..].iter_mut().for_each(Vec::clear);
        }
        let inv_step = 1.0 / step;
        // on a lattice whose costs outgrow the caches, load each node's memory ahead
        let prefetching = n >= PREFETCH_FROM;
        let weight = [step, step * SQRT_2];
        // truncation = floor here (c >= 0); through i64, a cheaper conversion than to u64
        let bucket = |c: f64| (c * inv_step).max(0.0) as i64 as u64;
        let (r0, r1) = kept.split_at_mut(RING);
        type Ring = [Vec<(u32, f64)>; RING];
        let (r0, r1): (&mut Ring, &mut Ring) = (
            r0.try_into().expect("RING bucket vectors per side"),
            r1.try_into().expect("RING bucket vectors per side"),
        );
        let rings = [r0, r1];
        // whether a side has queued entries: asked once per bucket, not counted per entry
        let queued = |ring: &Ring| ring.iter().any(|b| !b.is_empty());
        let mut mu = f64::INFINITY;
        let mut meet = NONE;
        let seeded = [(0, sources), (1, goals)];
        let fresh = [!resume, !resume_back];
        for &(side, ends) in seeded.iter().filter(|(side, _)| fresh[*side]) {
            let buf: &mut SearchBuffers = if side == 0 { &mut *fwd } else { &mut bwd };
            for &(v, c) in ends {
                if buf.relax(v as usize, c) {
                    rings[side][(bucket(c) as usize) % RING].push((v, c));
                    k[side] = k[side].min(bucket(c));
                }
            }
        }
        // a node that is both a source and a goal, or (resumed) a goal the forward side
        // has reached already; with both sides resumed, any node both have reached
        let both: &[u32] = if resume_back { &fwd.touched } else { &[] };
        for v in goals.iter().map(|&(v, _)| v).chain(both.iter().copied()) {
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
            if (k[0] + k[1] + 1) as f64 * step >= mu {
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
                // the node expanded `PREFETCH_AHEAD` expansions from now (newest first)
                if prefetching {
                    let now = &rings[side][slot];
                    if let Some(&(ahead, _)) =
                        now.len().checked_sub(PREFETCH_AHEAD).map(|i| &now[i])
                    {
                        self.prefetch_node(me, ahead as usize);
                    }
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
                    // (the slots are below RING already: the mask only drops a bounds check)
                    ring[slot[d & 1] % RING].push((v as u32, ng));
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
        // a fresh forward side is kept whole for a search back to its sources; its
        // memory is then not reused by the next search (which takes new memory)
        let keep = !resume && !stopped && n <= KEEP_FIRST_NODES;
        if keep && fwd.first.is_none() {
            let mut side = SearchBuffers::default();
            std::mem::swap(&mut side.key, &mut fwd.key);
            std::mem::swap(&mut side.touched, &mut fwd.touched);
            fwd.first = Some(Box::new(KeptSide {
                side,
                rings: kept[..RING].iter_mut().map(std::mem::take).collect(),
                bucket: k[0],
                ends: sources.to_vec(),
            }));
        }
        fwd.back = Some(bwd);
        fwd.rings = kept;
        // a stopped search left a popped entry unexpanded: not resumable
        fwd.back_bucket = k[1];
        fwd.resumable = (!stopped).then(|| goals.to_vec());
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
    pub(super) fn search(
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
    pub(super) fn astar(
        &self,
        buf: &mut SearchBuffers,
        sources: &[(u32, f64)],
        goals: &[(u32, f64)],
        step: f64,
        term: &Termination,
        per_step: f64,
    ) -> SearchOutcome {
        let to_goals = self.octile_to(goals, step);
        self.astar_by(buf, sources, goals, step, term, per_step, to_goals)
    }

    /// The octile heuristic towards `goals` for moves of length `step`.
    pub(super) fn octile_to(&self, goals: &[(u32, f64)], step: f64) -> heuristic::OctileToGoals {
        let nx = self.nx;
        heuristic::OctileToGoals::new(
            goals
                .iter()
                .map(|&(g, t)| ((g as usize % nx) as i32, (g as usize / nx) as i32, t))
                .collect(),
            step,
        )
    }

    /// [`Lattice::astar`] with the heuristic `to_goals` (consistent: see [`GoalBound`]).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn astar_by<H: GoalBound>(
        &self,
        buf: &mut SearchBuffers,
        sources: &[(u32, f64)],
        goals: &[(u32, f64)],
        step: f64,
        term: &Termination,
        per_step: f64,
        mut to_goals: H,
    ) -> SearchOutcome {
        buf.forget(); // a kept Dijkstra side is not resumed across an A* search
        buf.begin(self.nx * self.ny);
        let nx = self.nx;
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
                seeds.push(Entry::non_negative(
                    c + to_goals.at(i, j, s as usize),
                    c,
                    s,
                    (),
                ));
            }
        }
        let (f0, f_hi) = seeds.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), e| {
            (lo.min(e.f_non_negative()), hi.max(e.f_non_negative()))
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
        // FLOOD_EVERY expansions from expansion FLOOD_AFTER on, one bit per node: see
        // `flood`): once it has exhausted the goals' component without holding a
        // source, no path exists. So a goal walled into a pocket is proved unreachable
        // after a few times the pocket's size, not after the start's whole component;
        // short searches never start it.
        let mut flood_on = false;
        let mut flood_head = 0usize;
        let mut flooding = true;
        let weight = [step, step * SQRT_2];
        let prefetching = self.nx * self.ny >= PREFETCH_FROM;
        'search: while let Some(floor) = open.advance() {
            if floor >= best_total {
                break;
            }
            // the best successor of the last expansion when it belongs in the current
            // bucket: it would go on top and come straight back out, so it skips the queue
            let mut next: Option<Entry> = None;
            while let Some(e) = next.take().or_else(|| {
                let e = open.pop_current();
                // The entries below it are expanded once the run of successors that
                // starts here ends, and on a large lattice they lie anywhere along the
                // search's front (a plateau of f spans the whole corridor): load their
                // memory now, while this run is expanded.
                if prefetching {
                    open.peek_current(ASTAR_PREFETCH_DEPTH, |v| {
                        self.prefetch_node(buf, v as usize);
                        to_goals.prefetch(v as usize, nx);
                    });
                }
                e
            }) {
                let (ef, eg) = (e.f_non_negative(), e.g_non_negative());
                if ef >= best_total {
                    continue;
                }
                let u = e.tie as usize;
                if buf.stale(u, eg) {
                    continue;
                }
                expansions += 1;
                if expansions.is_multiple_of(4096) && term.should_stop() {
                    stopped = true;
                    break 'search;
                }
                if flooding && expansions >= FLOOD_AFTER && expansions.is_multiple_of(FLOOD_EVERY) {
                    let fl = &mut buf.flood;
                    if !flood_on {
                        flood_on = true;
                        fl.begin(self.nx * self.ny);
                        for &(g, _) in goals {
                            fl.mark(g as usize);
                        }
                    }
                    if let Some(x) = fl.at(flood_head) {
                        flood_head += 1;
                        self.moves(x, step, |y, _| fl.mark(y));
                    } else {
                        flooding = false;
                        if !sources.iter().any(|&(s, _)| fl.contains(s as usize)) {
                            break 'search; // the goals' component holds no source
                        }
                    }
                }
                if let Some(t) = goal_term(e.tie) {
                    if eg + t < best_total {
                        best_total = eg + t;
                        best_goal = e.tie;
                    }
                }
                let (ui, uj) = coords(u);
                // the best successor (least f, then deepest) goes in last, so that it is
                // the next out of its bucket: on a plateau of equal f the search runs
                // straight on instead of widening
                let mut best: Option<Entry> = None;
                buf.relax_moves(self, u, eg, weight, |v, ng, d| {
                    let (dx, dy) = DIRS[d];
                    let h = to_goals.at(ui + dx as i32, uj + dy as i32, v);
                    let entry = Entry::non_negative(ng + h, ng, v as u32, ());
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{Environment, Obstacle};
    use crate::fixtures::random_circles;
    use crate::geometry::Point;
    use crate::planners::grid::EnvGrid;
    use crate::planners::sampling::rng::Sampler;

    /// A* on buckets of any width, even several moves wide (where many nodes are
    /// expanded before their cost is final and must be expanded again), finds the cost
    /// of bidirectional Dijkstra, with several sources and goals at fractional end costs.
    #[test]
    fn astar_is_exact_for_any_bucket_width() {
        let mut rng = Sampler::new(0xB0C4E7);
        let mut checked = 0;
        for case in 0..40 {
            let (w, h) = (300.0 + 200.0 * rng.unit(), 250.0 + 200.0 * rng.unit());
            let obs = random_circles(&mut || rng.unit(), 10 + case * 3, w, h, 8.0);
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

    /// Primed memory ([`SearchBuffers::prime`]) is sized for the lattice with the room
    /// it promises, clean after any earlier search (no key set, no flood mark, empty
    /// lists), and A* on it finds what A* on fresh memory finds: the same cost bits,
    /// nodes and expansions, also when a search reaches more nodes than the room (the
    /// lists then grow) and on lattices smaller than the room.
    #[test]
    fn primed_memory_searches_as_fresh_memory_does() {
        let mut rng = Sampler::new(0x0098_173E);
        let (mut compared, mut beyond, mut small) = (0, 0, 0);
        for case in 0..32 {
            let (w, h) = (150.0 + 400.0 * rng.unit(), 120.0 + 400.0 * rng.unit());
            let mut obs = random_circles(&mut || rng.unit(), 30 + case * 6, w, h, 12.0);
            if case % 2 == 0 {
                // a wall across 90 % of the width: a search from one side to the other
                // floods the first side, beyond the primed room
                obs.extend((0..(0.9 * w / 8.0) as usize).map(|k| Obstacle::Circle {
                    center: Point::new(8.0 * k as f64, h / 2.0),
                    radius: 6.0,
                }));
            }
            let env = Environment::new(w, h, 6.0, obs).unwrap();
            let size = [2.0, 3.0, 9.0][case % 3];
            let grid = EnvGrid::build(&env, size).unwrap();
            let l = &grid.lattice;
            let n = l.nx * l.ny;
            let room = (PRIMED_BAND * (l.nx + l.ny)).min(n);
            let term = Termination::default();
            // a node in the left fifth of row `j` (a fraction of the lattice's height)
            let pick = |rng: &mut Sampler, j: f64| {
                let (i, j) = (
                    (rng.unit() * 0.2 * l.nx as f64) as usize,
                    (j * l.ny as f64) as usize,
                );
                let v = (j.min(l.ny - 1) * l.nx + i) as u32;
                (!l.blocked(v as usize)).then(|| vec![(v, rng.unit() * size)])
            };
            let mut primed = SearchBuffers::default();
            for q in 0..4 {
                let (a, b) = (0.1 + 0.3 * rng.unit(), 0.6 + 0.3 * rng.unit());
                let (Some(src), Some(dst)) = (pick(&mut rng, a), pick(&mut rng, b)) else {
                    continue;
                };
                // an earlier search on the memory (A* or Dijkstra) before it is primed
                if q % 2 == 1 {
                    l.dijkstra_bidirectional(&mut primed, &dst, &src, size, &term);
                }
                primed.prime(l);
                assert_eq!(primed.key.len(), n, "case {case}");
                assert!(
                    primed.key.iter().all(|&k| k == 0),
                    "case {case}: a key left"
                );
                assert!(primed.touched.is_empty() && primed.touched.capacity() >= room);
                assert!(primed.open.capacity() >= room, "case {case}");
                assert_eq!(primed.flood.sizes().0, n.div_ceil(64));
                assert!((0..n).all(|v| !primed.flood.contains(v)), "case {case}");
                assert!(primed.flood.sizes().1 >= room / FLOOD_EVERY as usize);
                let got = l.astar(&mut primed, &src, &dst, size, &term, BUCKETS_PER_STEP);
                let want = l.astar(
                    &mut SearchBuffers::default(),
                    &src,
                    &dst,
                    size,
                    &term,
                    BUCKETS_PER_STEP,
                );
                assert_eq!(got.cost.to_bits(), want.cost.to_bits(), "case {case}");
                assert_eq!(got.nodes, want.nodes, "case {case}");
                assert_eq!(got.expansions, want.expansions, "case {case}");
                compared += usize::from(got.nodes.is_some());
                beyond += usize::from(primed.touched.len() > room);
                small += usize::from(room == n);
            }
        }
        assert!(compared >= 20, "only {compared} searches with a path");
        assert!(
            beyond >= 3 && small >= 3,
            "{beyond} beyond the room, {small} small"
        );
    }

    /// The cost of `nodes` as a path from `src` to `dst`: its end terms plus its moves.
    fn path_cost(grid: &EnvGrid, src: &[(u32, f64)], dst: &[(u32, f64)], nodes: &[u32]) -> f64 {
        let pos = |v: u32| grid.position(v);
        let term = |ends: &[(u32, f64)], v: u32| {
            ends.iter()
                .filter(|e| e.0 == v)
                .map(|e| e.1)
                .fold(f64::INFINITY, f64::min)
        };
        let len: f64 = nodes.windows(2).map(|p| pos(p[0]).dist(pos(p[1]))).sum();
        term(src, nodes[0]) + len + term(dst, *nodes.last().unwrap())
    }

    /// A chain of queries, each from the previous one's goals (so each resumes the
    /// previous backward search as its forward side), and one back to the first one's
    /// sources (which also resumes the first forward side), costs what fresh searches cost,
    /// and its paths are lattice paths of that cost; a query from other ends, or after
    /// an A* search on the same memory, starts afresh and agrees too. Walls in some
    /// cases leave ends unreachable (a resumed side that has exhausted its component).
    #[test]
    fn resumed_dijkstra_costs_what_a_fresh_one_costs() {
        let mut rng = Sampler::new(0x005E_EDD1);
        let mut compared = 0;
        let mut chained = (0u64, 0u64);
        for case in 0..30 {
            let (w, h) = (300.0 + 200.0 * rng.unit(), 250.0 + 200.0 * rng.unit());
            let obs = random_circles(&mut || rng.unit(), 20 + case * 4, w, h, 10.0);
            let env = Environment::new(w, h, 6.0, obs).unwrap();
            let size = [9.0, 6.5, 5.0][case % 3];
            let grid = EnvGrid::build(&env, size).unwrap();
            let l = &grid.lattice;
            let n = (l.nx * l.ny) as u32;
            let ends = |rng: &mut Sampler| -> Vec<(u32, f64)> {
                let c = ((rng.unit() * f64::from(n)) as u32).min(n - 1);
                let (ci, cj) = ((c as usize % l.nx) as i64, (c as usize / l.nx) as i64);
                // a vertex's connectors: a few free nodes of one small block
                (0..(1 + (rng.unit() * 4.0) as usize))
                    .filter_map(|_| {
                        let i = (ci + (rng.unit() * 3.0) as i64).min(l.nx as i64 - 1);
                        let j = (cj + (rng.unit() * 3.0) as i64).min(l.ny as i64 - 1);
                        let v = (j as usize * l.nx + i as usize) as u32;
                        (!l.blocked(v as usize)).then(|| (v, rng.unit() * 1.5 * size))
                    })
                    .collect()
            };
            let chain: Vec<Vec<(u32, f64)>> = (0..7).map(|_| ends(&mut rng)).collect();
            if chain.iter().any(Vec::is_empty) {
                continue;
            }
            let term = Termination::default();
            let mut kept = SearchBuffers::default();
            // legs 0->1, 1->2, ..., then one from unrelated ends, an A* on the same
            // memory, and a leg that would resume had A* not run
            // the chain closed back to its first ends (both sides resumed: the last
            // backward side, and the first leg's forward side kept whole),
            let mut legs: Vec<(usize, usize, bool)> = (0..6).map(|i| (i, i + 1, false)).collect();
            legs.extend([
                (6, 0, false),
                (0, 3, false),
                (3, 5, true),
                (5, 2, false),
                (2, 4, false),
            ]);
            for (a, b, astar_first) in legs {
                let (src, dst) = (&chain[a], &chain[b]);
                if astar_first {
                    l.astar(
                        &mut kept,
                        &chain[4],
                        &chain[5],
                        size,
                        &term,
                        BUCKETS_PER_STEP,
                    );
                }
                let got = l.dijkstra_bidirectional(&mut kept, src, dst, size, &term);
                let want =
                    l.dijkstra_bidirectional(&mut SearchBuffers::default(), src, dst, size, &term);
                assert_eq!(
                    got.nodes.is_some(),
                    want.nodes.is_some(),
                    "case {case} leg {a}->{b}"
                );
                if let Some(nodes) = &got.nodes {
                    assert!(
                        (got.cost - want.cost).abs() <= 1e-9 * want.cost,
                        "case {case} leg {a}->{b}: {} vs {}",
                        got.cost,
                        want.cost
                    );
                    let c = path_cost(&grid, src, dst, nodes);
                    assert!(
                        (c - want.cost).abs() <= 1e-9 * want.cost,
                        "case {case}: path cost {c}"
                    );
                    for p in nodes.windows(2) {
                        let (u, v) = (p[0] as usize, p[1] as usize);
                        let mut usable = false;
                        l.moves(u, size, |x, _| usable |= x == v);
                        assert!(usable, "case {case}: move {u} -> {v} not in the lattice");
                    }
                    compared += 1;
                    if (b == a + 1 && a > 0) || (a, b) == (6, 0) {
                        // a leg of the chain: it went on from the last backward side
                        chained.0 += got.expansions;
                        chained.1 += want.expansions;
                    }
                }
            }
        }
        assert!(compared >= 100, "only {compared} legs with a path");
        assert!(
            chained.0 < chained.1,
            "resumed legs expanded {} nodes, fresh ones {}",
            chained.0,
            chained.1
        );
    }
}
