//! D* Lite (Koenig and Likhachev, 2002) on the lattice: a search backwards from a goal
//! whose costs-to-goal are kept across queries, so that after the lattice changed (an
//! obstacle added or taken away on a prepared site, [`super::EnvGrid::refresh`]) and
//! the start moved (the nozzle went on), only the nodes whose cost the change touches
//! are expanded again.
//!
//! The goal joins the lattice by its connectors (clear segments to nearby free nodes,
//! their lengths the costs of reaching it), the start by its own; the start is a node of
//! its own past the lattice's, whose only moves are its connectors. The heuristic is the
//! straight distance from a node to the start (consistent: no lattice move or connector
//! is shorter than the distance it covers), and `km` adds up how far the start moved
//! between queries, which keeps the old keys lower bounds. Every answer is a shortest
//! lattice path between the two connector sets: the cost a fresh search finds, though
//! it may take another path of the same cost.

use super::lattice::Lattice;
use super::occupancy::Ends;
use crate::geometry::Point;
use crate::planning::Termination;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A queue entry: the key `(k1, k2)` and the node, smallest key first.
#[derive(Clone, Copy, Debug)]
struct Item {
    k1: f64,
    k2: f64,
    node: u32,
}

impl PartialEq for Item {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        // reversed: BinaryHeap pops the largest
        o.k1.total_cmp(&self.k1)
            .then(o.k2.total_cmp(&self.k2))
            .then(o.node.cmp(&self.node))
    }
}

/// Key comparison: `a < b` lexicographically.
fn less(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// The answer of a query: the lattice nodes from the start's connector to the goal's,
/// or why there is none.
#[derive(Debug)]
pub(super) enum Answer {
    /// The nodes of a shortest lattice path (start connector first) and the expansions.
    Path(Vec<u32>, u64),
    /// No lattice path (the expansions).
    NoPath(u64),
    /// The time limit or a cancel stopped the search.
    Stopped,
}

/// One kept search towards one goal.
#[derive(Debug)]
pub(super) struct DStar {
    /// The goal point and its connectors.
    pub(super) goal: (Point, Ends),
    g: Vec<f64>,
    rhs: Vec<f64>,
    /// The key a node is queued with, `(NaN, _)` when it is not queued.
    queued: Vec<(f64, f64)>,
    heap: BinaryHeap<Item>,
    km: f64,
    /// The start of the last query and its connectors.
    start: Option<(Point, Ends)>,
    /// Nodes whose moves changed since the last query.
    pending: Vec<u32>,
    /// Node positions, for the heuristic.
    nx: usize,
    size: f64,
    offset: (f64, f64),
}

/// Costs this close (relative) are the same cost in [`DStar::trace`]: far above the
/// rounding of a sum of moves in another order, far below the least difference of two
/// distinct lattice costs (see `search::NOISE_ULPS`).
const TIE: f64 = 1e-10;

fn tie(c: f64) -> f64 {
    TIE * c.abs().max(1.0)
}

/// Most expansions between two looks at the time limit.
const CHECK_EVERY: u64 = 4096;

impl DStar {
    /// A search towards `goal` (its connectors on a lattice of `n` nodes, `nx` per row,
    /// node `(i, j)` at `((i + offset.0) size, (j + offset.1) size)`).
    pub(super) fn new(
        goal: (Point, Ends),
        n: usize,
        nx: usize,
        size: f64,
        offset: (f64, f64),
    ) -> Self {
        let mut s = Self {
            goal,
            g: vec![f64::INFINITY; n + 1],
            rhs: vec![f64::INFINITY; n + 1],
            queued: vec![(f64::NAN, 0.0); n + 1],
            heap: BinaryHeap::new(),
            km: 0.0,
            start: None,
            pending: Vec::new(),
            nx,
            size,
            offset,
        };
        let conns = s.goal.1.clone();
        for (n, len) in conns {
            let n = n as usize;
            s.rhs[n] = s.rhs[n].min(len);
        }
        s
    }

    /// The lattice changed at `nodes` (their moves): they and their neighbours are
    /// looked at again at the next query.
    pub(super) fn changed(&mut self, nodes: &[u32]) {
        self.pending.extend_from_slice(nodes);
    }

    fn position(&self, n: usize) -> Point {
        Point::new(
            ((n % self.nx) as u32 as f64 + self.offset.0) * self.size,
            ((n / self.nx) as u32 as f64 + self.offset.1) * self.size,
        )
    }

    /// The virtual start node.
    fn s(&self) -> usize {
        self.g.len() - 1
    }

    fn h(&self, n: usize) -> f64 {
        match &self.start {
            Some((p, _)) if n != self.s() => self.position(n).dist(*p),
            _ => 0.0,
        }
    }

    fn key(&self, n: usize) -> (f64, f64) {
        let m = self.g[n].min(self.rhs[n]);
        (m + self.h(n) + self.km, m)
    }

    fn goal_cost(&self, n: usize) -> f64 {
        self.goal
            .1
            .iter()
            .filter(|&&(k, _)| k as usize == n)
            .map(|&(_, l)| l)
            .fold(f64::INFINITY, f64::min)
    }

    /// Recompute `rhs(u)` from its moves and queue it when inconsistent.
    fn update(&mut self, lat: &Lattice, u: usize) {
        let s = self.s();
        let r = if u == s {
            let conns = &self.start.as_ref().map_or(&[][..], |(_, c)| &c[..]);
            conns
                .iter()
                .map(|&(n, l)| l + self.g[n as usize])
                .fold(f64::INFINITY, f64::min)
        } else if lat.blocked(u) {
            f64::INFINITY
        } else {
            let mut best = self.goal_cost(u);
            let g = &self.g;
            lat.moves(u, self.size, |v, c| best = best.min(c + g[v]));
            best
        };
        self.rhs[u] = r;
        if self.g[u] == r {
            self.queued[u].0 = f64::NAN;
        } else {
            let k = self.key(u);
            self.queued[u] = k;
            self.heap.push(Item {
                k1: k.0,
                k2: k.1,
                node: u as u32,
            });
        }
    }

    /// The nodes whose rhs depends on `u`'s cost: its neighbours, and the start when
    /// `u` is one of its connectors.
    fn update_preds(&mut self, lat: &Lattice, u: usize) {
        let mut preds = [0usize; 8];
        let mut k = 0;
        lat.moves(u, self.size, |v, _| {
            preds[k] = v;
            k += 1;
        });
        for &v in &preds[..k] {
            self.update(lat, v);
        }
        let is_conn = self
            .start
            .as_ref()
            .is_some_and(|(_, c)| c.iter().any(|&(n, _)| n as usize == u));
        if is_conn {
            self.update(lat, self.s());
        }
    }

    /// A shortest lattice path from `start` (its connectors `conns`) to the goal on
    /// `lat`, repairing the kept costs first.
    pub(super) fn query(
        &mut self,
        lat: &Lattice,
        start: Point,
        conns: Ends,
        term: &Termination,
    ) -> Answer {
        let s = self.s();
        let first = self.start.is_none();
        if let Some((p, _)) = &self.start {
            // the old keys stay lower bounds: the heuristic fell by at most this
            self.km += p.dist(start);
        }
        self.start = Some((start, conns));
        if first {
            // the first query: the goal's connectors are the frontier
            let goals: Vec<usize> = self.goal.1.iter().map(|&(n, _)| n as usize).collect();
            for n in goals {
                self.update(lat, n);
            }
        }
        // the changed moves: both ends of each (every neighbour of a changed node)
        let pending = std::mem::take(&mut self.pending);
        let ny = (self.g.len() - 1) / self.nx;
        for &u in &pending {
            let u = u as usize;
            self.update(lat, u);
            for (dx, dy) in super::lattice::DIRS {
                let (i, j) = ((u % self.nx) as i64 + dx, (u / self.nx) as i64 + dy);
                if i >= 0 && j >= 0 && (i as usize) < self.nx && (j as usize) < ny {
                    self.update(lat, j as usize * self.nx + i as usize);
                }
            }
        }
        // the new start: its connectors, its key
        self.g[s] = f64::INFINITY;
        self.update(lat, s);
        let mut expansions = 0u64;
        while let Some(&top) = self.heap.peek() {
            let u = top.node as usize;
            let k_old = (top.k1, top.k2);
            // a stale entry (re-queued with another key, or made consistent)
            if self.queued[u].0.is_nan() || self.queued[u] != k_old {
                self.heap.pop();
                continue;
            }
            // done once the start is consistent and every key left is above its key:
            // keys within rounding of the start's are expanded too (a node straight
            // ahead of the start has, in exact arithmetic, the start's very first key
            // component, and may be the one whose cost changed)
            let ks = self.key(s);
            if k_old.0 > ks.0 + tie(ks.0) && self.rhs[s] == self.g[s] {
                break;
            }
            self.heap.pop();
            expansions += 1;
            if expansions.is_multiple_of(CHECK_EVERY) && term.should_stop() {
                return Answer::Stopped;
            }
            let k_new = self.key(u);
            if less(k_old, k_new) {
                self.queued[u] = k_new;
                self.heap.push(Item {
                    k1: k_new.0,
                    k2: k_new.1,
                    node: u as u32,
                });
            } else if self.g[u] > self.rhs[u] {
                self.g[u] = self.rhs[u];
                self.queued[u].0 = f64::NAN;
                if u != s {
                    self.update_preds(lat, u);
                }
            } else {
                self.g[u] = f64::INFINITY;
                self.update(lat, u);
                if u != s {
                    self.update_preds(lat, u);
                }
            }
        }
        if !self.rhs[s].is_finite() {
            return Answer::NoPath(expansions);
        }
        self.g[s] = self.rhs[s];
        match self.trace(lat) {
            Some(nodes) => Answer::Path(nodes, expansions),
            None => Answer::NoPath(expansions),
        }
    }

    /// Follow the least `cost + g` from the start's best connector to the goal, the
    /// same way whatever order the costs were found in: among moves within [`TIE`] of
    /// the least, the first direction (and the first connector, and the goal before a
    /// move), so a repaired search and a fresh one trace the same path.
    fn trace(&self, lat: &Lattice) -> Option<Vec<u32>> {
        let conns = &self.start.as_ref()?.1;
        let least = conns
            .iter()
            .map(|&(n, l)| l + self.g[n as usize])
            .fold(f64::INFINITY, f64::min);
        if !least.is_finite() {
            return None;
        }
        let first = conns
            .iter()
            .find(|&&(n, l)| l + self.g[n as usize] <= least + tie(least))?
            .0 as usize;
        let mut out = vec![first as u32];
        let mut u = first;
        for _ in 0..self.g.len() {
            let mut best = f64::INFINITY;
            lat.moves(u, self.size, |v, c| best = best.min(c + self.g[v]));
            let stop = self.goal_cost(u);
            let least = best.min(stop);
            if stop <= least + tie(least) {
                return Some(out);
            }
            let mut next = usize::MAX;
            lat.moves(u, self.size, |v, c| {
                if next == usize::MAX && c + self.g[v] <= least + tie(least) {
                    next = v;
                }
            });
            if next == usize::MAX {
                return None;
            }
            u = next;
            out.push(u as u32);
        }
        None
    }
}
