//! Landmark (ALT) lower bounds for A* on a kept lattice: a few nodes, each with its
//! exact lattice distance to every node, and the heuristic that the triangle inequality
//! draws from them.
//!
//! **Fields.** Each landmark's field is one full Dijkstra over the lattice with
//! *integer* move costs: an orthogonal move costs [`UNITS_PER_STEP`] units (2^14), a
//! diagonal `floor(2^14 sqrt 2)` units, so that every stored distance is an exact
//! shortest-path distance of that integer lattice (no rounding anywhere in the sums).
//! The integer costs are at most the true ones (the diagonal rounds down), so an
//! integer distance times `step / 2^14` is at most the true distance, and the bound
//! stays a *lower* bound; and an exact integer distance `D` changes by at most one
//! move's integer cost along a move, so `|D_L(g) - D_L(n)|` is exactly consistent. The
//! fields are `u32` (4 bytes per node per landmark, against 8 for an `f64`): distances
//! beyond `u32::MAX - 1` units (262,143 orthogonal steps, 1.3 km at 5 mm) saturate there,
//! and `min(D, cap)` keeps both properties; `u32::MAX` marks a node the landmark does not
//! reach. The fields are interleaved (node-major: the `k` distances of a node side by
//! side), so a search reads one cache line for all of a node's landmarks. The bucket
//! queue is Dial's with buckets one orthogonal move wide: no move is shorter, so a
//! bucket's nodes are final when it is emptied and each node is expanded once.
//! Dijkstra's own machinery (`search.rs`) keeps `f64` costs and grows from both ends,
//! so it does not fit.
//!
//! **Choice.** The first landmark is the free node nearest the lattice's corner `(0, 0)`
//! (least `i + j`) whose component holds at least half the free nodes (a node walled into
//! a pocket is passed over, at the cost of its pocket's search); each next one is the
//! reached node farthest from all landmarks so far (the farthest-point rule), which puts
//! them on the periphery of the free space, in its corners first.
//!
//! **Bound.** Towards goals `g` with end costs `t_g`, landmark `L` gives, for a node at
//! integer distance `x` from it, `min_g |D_L(g) - x| u + t_g` (`u = step / 2^14`), which
//! is at least `max(x u - A, B - x u)` with `A = max_g (D_L(g) u - t_g)` and `B = min_g
//! (D_L(g) u + t_g)`: exact beyond the goals' own range of distances, one load and two
//! subtractions per landmark, and, as a maximum of functions that change by at most a
//! move's length along a move, consistent. Goals the landmark does not reach lie in
//! another component than the nodes it reaches and are left out of `A` and `B`; a node it
//! does not reach gets nothing from it. The heuristic is the largest of these bounds and
//! the octile one ([`OctileToGoals`]): admissible and consistent, so A* keeps its exact
//! cost.
//!
//! **Memory.** `4 k` bytes per node for `k` landmarks (16 bytes at 4: 256 MB on a
//! 16 M-node site), plus, while building, a 4-byte distance per node, the list of the
//! nodes a Dijkstra reached (4 bytes per node of the component) and the queue.

use super::heuristic::{GoalBound, OctileToGoals};
use super::lattice::{Lattice, NODE_BLOCKED};
use crate::prefetch::prefetch;
use std::f64::consts::SQRT_2;

/// Integer units of an orthogonal move (a power of two, so `step / UNITS_PER_STEP` is
/// exact).
pub(super) const UNITS_PER_STEP: u32 = 1 << 14;
/// A node a landmark does not reach.
const FAR: u32 = u32::MAX;
/// The most landmarks a lattice keeps.
pub const MAX_LANDMARKS: usize = 16;
/// Candidates tried for the first landmark before the largest component seen is taken.
const FIRST_TRIES: usize = 64;

/// Integer units of a diagonal move, rounded down.
fn diag_units() -> u32 {
    (f64::from(UNITS_PER_STEP) * SQRT_2).floor() as u32
}

/// The landmarks of one lattice and their distance fields (see the module
/// documentation).
#[derive(Clone, Debug)]
pub struct Landmarks {
    k: usize,
    nodes: Vec<u32>,
    /// `dist[v * k + l]`: integer distance from landmark `l` to node `v`.
    dist: Vec<u32>,
    /// Seconds the build took.
    build_s: f64,
}

/// One Dijkstra's reusable memory.
struct Field {
    dist: Vec<u32>,
    touched: Vec<u32>,
    ring: [Vec<(u32, u32)>; 4],
}

impl Field {
    /// Distances from `src` over the lattice's usable moves, into `dist` (which holds
    /// [`FAR`] everywhere on entry); the nodes reached are listed in `touched`.
    fn grow(&mut self, lattice: &Lattice, src: usize) {
        let w = [UNITS_PER_STEP, diag_units()];
        let shift = UNITS_PER_STEP.trailing_zeros();
        let (dist, touched) = (&mut self.dist, &mut self.touched);
        dist[src] = 0;
        touched.push(src as u32);
        self.ring[0].push((src as u32, 0));
        let mut pending = 1usize;
        let mut bucket = 0usize;
        while pending > 0 {
            let slot = bucket % 4;
            while let Some((u, d)) = self.ring[slot].pop() {
                pending -= 1;
                let u = u as usize;
                if d != dist[u] {
                    continue;
                }
                let mut free = !lattice.mask[u] & 0xFF;
                while free != 0 {
                    let dir = free.trailing_zeros() as usize;
                    free &= free - 1;
                    let v = (u as isize + lattice.off[dir]) as usize;
                    let nd = d.saturating_add(w[dir & 1]).min(FAR - 1);
                    if nd < dist[v] {
                        if dist[v] == FAR {
                            touched.push(v as u32);
                        }
                        dist[v] = nd;
                        self.ring[(nd >> shift) as usize % 4].push((v as u32, nd));
                        pending += 1;
                    }
                }
            }
            bucket += 1;
        }
    }

    /// Forget the last field (back to [`FAR`] on the nodes it reached).
    fn clear(&mut self) {
        for &v in &self.touched {
            self.dist[v as usize] = FAR;
        }
        self.touched.clear();
    }
}

impl Landmarks {
    /// Up to `k` landmarks (at most [`MAX_LANDMARKS`]) on `lattice` and their fields:
    /// `k` full searches of the lattice (fewer when its free space has fewer distinct
    /// farthest points). `None` when `k` is 0 or no node is free.
    #[must_use]
    pub fn build(lattice: &Lattice, k: usize) -> Option<Self> {
        let t0 = std::time::Instant::now();
        let k = k.min(MAX_LANDMARKS);
        let n = lattice.nx * lattice.ny;
        let free_count = lattice
            .mask
            .iter()
            .filter(|&&m| m & NODE_BLOCKED == 0)
            .count();
        if k == 0 || free_count == 0 {
            return None;
        }
        let mut field = Field {
            dist: vec![FAR; n],
            touched: Vec::new(),
            ring: Default::default(),
        };
        let first = first_landmark(lattice, &mut field, free_count);
        let mut nodes = vec![first];
        let mut dist = vec![FAR; n * k];
        // Landmark `l`'s field into column `l`, and the node farthest from landmarks 0 to
        // `l` (the first of the largest least distance, over the first one's component):
        // read from each row while it is written, so the build keeps no array of least
        // distances (4 bytes a node) and makes no pass of its own for them.
        let keep = |dist: &mut [u32], l: usize, f: &[u32]| {
            let mut far = (0u32, 0usize);
            for (v, (row, &d)) in dist.chunks_exact_mut(k).zip(f).enumerate() {
                row[l] = d;
                let least = row[..=l].iter().copied().fold(FAR, u32::min);
                if least != FAR && least > far.0 {
                    far = (least, v);
                }
            }
            far
        };
        let mut far = keep(&mut dist, 0, &field.dist);
        field.clear();
        while nodes.len() < k {
            let (d, at) = far;
            if d == 0 {
                break; // every reached node is a landmark already
            }
            field.grow(lattice, at);
            far = keep(&mut dist, nodes.len(), &field.dist);
            nodes.push(at as u32);
            field.clear();
        }
        if nodes.len() < k {
            // fewer distinct landmarks than asked: repack the rows
            let m = nodes.len();
            dist = dist
                .chunks_exact(k)
                .flat_map(|row| row[..m].iter().copied())
                .collect();
        }
        let k = nodes.len();
        Some(Self {
            k,
            nodes,
            dist,
            build_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// Number of landmarks.
    #[must_use]
    pub fn count(&self) -> usize {
        self.k
    }

    /// The landmark nodes (lattice indices).
    #[must_use]
    pub fn nodes(&self) -> &[u32] {
        &self.nodes
    }

    /// Seconds the build took (the `k` searches and the choice of landmarks).
    #[must_use]
    pub fn build_s(&self) -> f64 {
        self.build_s
    }

    /// Bytes held by the fields (`4 k` per node).
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.dist.len() * std::mem::size_of::<u32>()
    }

    /// Distance from landmark `l` to node `v` in lengths of an orthogonal move, rounded
    /// down to the integer lattice; `None` where `l` does not reach `v`.
    #[must_use]
    pub fn steps(&self, l: usize, v: usize) -> Option<f64> {
        let d = self.dist[v * self.k + l];
        (d != FAR).then(|| f64::from(d) / f64::from(UNITS_PER_STEP))
    }

    /// The heuristic towards `goals` (node, end cost) for moves of length `step`: the
    /// largest of `octile` and the landmarks' bounds (see the module documentation).
    pub(super) fn to_goals(
        &self,
        octile: OctileToGoals,
        goals: &[(u32, f64)],
        step: f64,
    ) -> AltToGoals<'_> {
        let unit = step / f64::from(UNITS_PER_STEP);
        let mut a = [f64::NEG_INFINITY; MAX_LANDMARKS];
        let mut b = [f64::INFINITY; MAX_LANDMARKS];
        for &(g, t) in goals {
            for l in 0..self.k {
                let d = self.dist[g as usize * self.k + l];
                if d != FAR {
                    let x = f64::from(d) * unit;
                    a[l] = a[l].max(x - t);
                    b[l] = b[l].min(x + t);
                }
            }
        }
        // a landmark that reaches no goal bounds nothing: both terms stay -inf
        for l in 0..self.k {
            if a[l] == f64::NEG_INFINITY {
                (a[l], b[l]) = (f64::INFINITY, f64::NEG_INFINITY);
            }
        }
        AltToGoals {
            octile,
            dist: &self.dist,
            k: self.k,
            a,
            b,
            unit,
        }
    }
}

/// The first landmark: the free node of least `i + j` whose component holds at least
/// half the free nodes (or, after [`FIRST_TRIES`] pockets, the start of the largest
/// component seen); its field is left in `field`.
fn first_landmark(lattice: &Lattice, field: &mut Field, free_count: usize) -> u32 {
    let (nx, ny) = (lattice.nx, lattice.ny);
    let mut seen = vec![false; nx * ny];
    let mut largest = (0usize, 0usize);
    let mut tries = 0;
    for s in 0..nx + ny - 1 {
        for i in s.saturating_sub(ny - 1)..=s.min(nx - 1) {
            let v = (s - i) * nx + i;
            if seen[v] || lattice.blocked(v) {
                continue;
            }
            field.clear();
            field.grow(lattice, v);
            let size = field.touched.len();
            if 2 * size >= free_count {
                return v as u32;
            }
            for &u in &field.touched {
                seen[u as usize] = true;
            }
            if size > largest.0 {
                largest = (size, v);
            }
            tries += 1;
            if tries == FIRST_TRIES {
                field.clear();
                field.grow(lattice, largest.1);
                return largest.1 as u32;
            }
        }
    }
    // every component tried: the largest
    field.clear();
    field.grow(lattice, largest.1);
    largest.1 as u32
}

/// A*'s heuristic with landmarks (see [`Landmarks::to_goals`]).
pub(super) struct AltToGoals<'a> {
    octile: OctileToGoals,
    dist: &'a [u32],
    k: usize,
    /// Per landmark, `max_g (D_L(g) u - t_g)` and `min_g (D_L(g) u + t_g)`.
    a: [f64; MAX_LANDMARKS],
    b: [f64; MAX_LANDMARKS],
    unit: f64,
}

impl GoalBound for AltToGoals<'_> {
    #[inline(always)]
    fn at(&mut self, i: i32, j: i32, v: usize) -> f64 {
        let mut h = self.octile.at(i, j);
        let row = &self.dist[v * self.k..][..self.k];
        for (l, &d) in row.iter().enumerate() {
            if d != FAR {
                let x = f64::from(d) * self.unit;
                h = h.max(x - self.a[l]).max(self.b[l] - x);
            }
        }
        h
    }

    #[inline(always)]
    fn prefetch(&self, v: usize, nx: usize) {
        for r in [v.wrapping_sub(nx), v, v + nx] {
            prefetch(self.dist, r.wrapping_mul(self.k));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planners::grid::lattice::DIRS;
    use crate::planners::grid::search::{SearchBuffers, BUCKETS_PER_STEP};
    use crate::planners::sampling::rng::Sampler;
    use crate::planning::Termination;
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;

    /// A random `nx x ny` lattice: nodes blocked with probability `p_node`, and moves
    /// blocked (from both ends, as the lattice of an environment blocks them) with
    /// probability `p_move`.
    fn random_lattice(
        rng: &mut Sampler,
        nx: usize,
        ny: usize,
        p_node: f64,
        p_move: f64,
    ) -> Lattice {
        let mut mask: Vec<u16> = (0..nx * ny)
            .map(|_| if rng.unit() < p_node { NODE_BLOCKED } else { 0 })
            .collect();
        for j in 0..ny as i64 {
            for i in 0..nx as i64 {
                for (d, &(dx, dy)) in DIRS.iter().enumerate().take(4) {
                    let (a, b) = (i + dx, j + dy);
                    if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 || rng.unit() >= p_move {
                        continue;
                    }
                    mask[(j * nx as i64 + i) as usize] |= 1 << d;
                    mask[(b * nx as i64 + a) as usize] |= 1 << (d + 4);
                }
            }
        }
        Lattice::from_masks(nx, ny, mask, false)
    }

    /// Exact least cost from every node to the goals (end costs included): a plain
    /// Dijkstra on a binary heap, independent of the searches under test.
    fn exact_to_goals(l: &Lattice, goals: &[(u32, f64)], step: f64) -> Vec<f64> {
        let mut cost = vec![f64::INFINITY; l.nx * l.ny];
        let mut heap = BinaryHeap::new();
        for &(g, t) in goals {
            if t < cost[g as usize] {
                cost[g as usize] = t;
                heap.push(Reverse((t.to_bits(), g as usize)));
            }
        }
        while let Some(Reverse((bits, u))) = heap.pop() {
            let c = f64::from_bits(bits);
            if c > cost[u] {
                continue;
            }
            l.moves(u, step, |v, w| {
                if c + w < cost[v] {
                    cost[v] = c + w;
                    heap.push(Reverse(((c + w).to_bits(), v)));
                }
            });
        }
        cost
    }

    fn free_nodes(l: &Lattice, rng: &mut Sampler, count: usize) -> Vec<u32> {
        let n = l.nx * l.ny;
        (0..count * 20)
            .map(|_| ((rng.unit() * n as f64) as usize).min(n - 1))
            .filter(|&v| !l.blocked(v))
            .take(count)
            .map(|v| v as u32)
            .collect()
    }

    /// Ends in a small block around a random free node, with fractional end costs.
    fn ends(l: &Lattice, rng: &mut Sampler, step: f64) -> Vec<(u32, f64)> {
        let Some(&c) = free_nodes(l, rng, 1).first() else {
            return Vec::new();
        };
        let (ci, cj) = (c as usize % l.nx, c as usize / l.nx);
        (0..1 + (rng.unit() * 6.0) as usize)
            .filter_map(|_| {
                let i = (ci + (rng.unit() * 4.0) as usize).min(l.nx - 1);
                let j = (cj + (rng.unit() * 4.0) as usize).min(l.ny - 1);
                let v = j * l.nx + i;
                (!l.blocked(v)).then(|| (v as u32, rng.unit() * 2.0 * step))
            })
            .collect()
    }

    fn alt_astar(
        l: &Lattice,
        marks: &Landmarks,
        buf: &mut SearchBuffers,
        src: &[(u32, f64)],
        dst: &[(u32, f64)],
        step: f64,
    ) -> crate::planners::grid::SearchOutcome {
        let h = marks.to_goals(l.octile_to(dst, step), dst, step);
        l.astar_by(
            buf,
            src,
            dst,
            step,
            &Termination::default(),
            BUCKETS_PER_STEP,
            h,
        )
    }

    /// A* with landmarks finds the cost plain A* finds (and the independent Dijkstra
    /// above), with no more expansions in sum, on random lattices with blocked nodes and
    /// moves, several sources and goals at fractional end costs, 1 to 8 landmarks.
    #[test]
    fn alt_astar_costs_what_plain_astar_costs() {
        let mut rng = Sampler::new(0xA17_0001);
        let (mut with, mut without, mut paths) = (0u64, 0u64, 0);
        for case in 0..60 {
            let (nx, ny) = (
                20 + (rng.unit() * 60.0) as usize,
                15 + (rng.unit() * 60.0) as usize,
            );
            let (pn, pm) = (0.05 + 0.25 * rng.unit(), 0.2 * rng.unit());
            let l = random_lattice(&mut rng, nx, ny, pn, pm);
            let step = [1.0, 5.0, 0.7][case % 3];
            let k = [1, 2, 4, 8][case % 4];
            let Some(marks) = Landmarks::build(&l, k) else {
                continue;
            };
            assert!(marks.count() <= k && marks.bytes() == 4 * marks.count() * nx * ny);
            let mut buf = SearchBuffers::default();
            for _ in 0..6 {
                let (src, dst) = (ends(&l, &mut rng, step), ends(&l, &mut rng, step));
                if src.is_empty() || dst.is_empty() {
                    continue;
                }
                let want = l.astar(
                    &mut buf,
                    &src,
                    &dst,
                    step,
                    &Termination::default(),
                    BUCKETS_PER_STEP,
                );
                let got = alt_astar(&l, &marks, &mut buf, &src, &dst, step);
                let exact = exact_to_goals(&l, &dst, step);
                let best = src
                    .iter()
                    .map(|&(s, c)| c + exact[s as usize])
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(got.nodes.is_some(), want.nodes.is_some(), "case {case}");
                assert_eq!(got.nodes.is_some(), best.is_finite(), "case {case}");
                if want.nodes.is_some() {
                    for c in [want.cost, best] {
                        assert!(
                            (got.cost - c).abs() <= 1e-9 * c.max(1.0),
                            "case {case}: {} vs {c}",
                            got.cost
                        );
                    }
                    paths += 1;
                    with += got.expansions;
                    without += want.expansions;
                }
            }
        }
        assert!(paths >= 200, "only {paths} queries with a path");
        assert!(
            with <= without,
            "landmarks expanded {with} nodes, octile {without}"
        );
    }

    /// On small lattices, edge by edge: the heuristic with landmarks is at most the
    /// exact cost to the goals at every node (admissible), falls by at most a move's
    /// length along every usable move (consistent), and is at least the octile bound.
    #[test]
    fn heuristic_is_admissible_and_consistent_on_every_move() {
        let mut rng = Sampler::new(0xA17_0002);
        let mut moves = 0u64;
        for case in 0..40 {
            let (nx, ny) = (
                8 + (rng.unit() * 25.0) as usize,
                8 + (rng.unit() * 25.0) as usize,
            );
            let (pn, pm) = (0.3 * rng.unit(), 0.3 * rng.unit());
            let l = random_lattice(&mut rng, nx, ny, pn, pm);
            let step = [1.0, 3.0, 0.25][case % 3];
            let Some(marks) = Landmarks::build(&l, 1 + case % 6) else {
                continue;
            };
            let dst = ends(&l, &mut rng, step);
            if dst.is_empty() {
                continue;
            }
            let exact = exact_to_goals(&l, &dst, step);
            let mut octile = l.octile_to(&dst, step);
            let mut h = marks.to_goals(l.octile_to(&dst, step), &dst, step);
            let coords = |v: usize| ((v % nx) as i32, (v / nx) as i32);
            let tol = 1e-9 * step * (nx + ny) as f64;
            for u in (0..nx * ny).filter(|&u| !l.blocked(u)) {
                let (i, j) = coords(u);
                let hu = h.at(i, j, u);
                assert!(
                    hu <= exact[u] + tol,
                    "case {case} node {u}: h {hu} > {}",
                    exact[u]
                );
                assert!(hu >= octile.at(i, j) - tol, "case {case} node {u}");
                l.moves(u, step, |v, w| {
                    let (a, b) = coords(v);
                    let hv = h.at(a, b, v);
                    assert!(
                        hu <= w + hv + tol,
                        "case {case}: {u} -> {v}: {hu} > {w} + {hv}"
                    );
                    moves += 1;
                });
            }
        }
        assert!(moves > 20_000, "only {moves} moves checked");
    }

    /// The fields are exact distances of the integer lattice: checked against the
    /// independent Dijkstra (at most the true distance, within the rounding of the
    /// diagonal's integer cost), 0 at the landmark, and absent exactly where it has no path.
    #[test]
    fn fields_are_lower_bounds_of_the_lattice_distance() {
        let mut rng = Sampler::new(0xA17_0003);
        for _ in 0..20 {
            let l = random_lattice(&mut rng, 30, 25, 0.3, 0.1);
            let Some(marks) = Landmarks::build(&l, 4) else {
                continue;
            };
            for (m, &lm) in marks.nodes().iter().enumerate() {
                let exact = exact_to_goals(&l, &[(lm, 0.0)], 1.0);
                assert_eq!(marks.steps(m, lm as usize), Some(0.0));
                for (v, &e) in exact.iter().enumerate() {
                    match marks.steps(m, v) {
                        None => assert!(e.is_infinite(), "node {v}"),
                        Some(d) => assert!(d <= e && d >= e * (1.0 - 1e-4) - 1e-9, "{d} vs {e}"),
                    }
                }
            }
        }
    }

    /// The landmarks after the first follow the farthest-point rule: landmark `l` is the
    /// first node (least index) of the largest least distance to landmarks `0..l` among
    /// the nodes the first one reaches; fewer landmarks than asked only when every
    /// reached node is one already.
    #[test]
    fn each_next_landmark_is_the_farthest_from_those_before() {
        let mut rng = Sampler::new(0xA17_0005);
        for case in 0..20 {
            let (nx, ny) = (10 + case * 3, 8 + case * 2);
            let l = random_lattice(&mut rng, nx, ny, 0.2, 0.1);
            let k = 1 + case % 6;
            let Some(marks) = Landmarks::build(&l, k) else {
                continue;
            };
            let units =
                |m: usize, v: usize| marks.steps(m, v).map(|d| d * f64::from(UNITS_PER_STEP));
            for at in 1..marks.count() {
                let far = (0..nx * ny)
                    .filter_map(|v| {
                        let least = (0..at)
                            .filter_map(|m| units(m, v))
                            .fold(f64::INFINITY, f64::min);
                        units(0, v).map(|_| (least, v))
                    })
                    .fold((0.0, 0), |b, (d, v)| if d > b.0 { (d, v) } else { b });
                assert!(far.0 > 0.0, "case {case}");
                assert_eq!(
                    marks.nodes()[at] as usize,
                    far.1,
                    "case {case}, landmark {at}"
                );
            }
            if marks.count() < k {
                let reached = (0..nx * ny).filter(|&v| units(0, v).is_some()).count();
                assert_eq!(marks.count(), reached, "case {case}");
            }
        }
    }

    /// Degenerate queries: a goal on a landmark, an unreachable goal (walled in), a
    /// start that is the goal, and a lattice with a single free node.
    #[test]
    fn degenerate_queries() {
        let mut rng = Sampler::new(0xA17_0004);
        let step = 2.0;
        let mut l = random_lattice(&mut rng, 40, 30, 0.1, 0.05);
        // wall in a pocket around (30, 20): its ring of nodes blocked
        let nx = l.nx;
        let mut mask = l.mask.clone();
        for j in 17..=23 {
            for i in 27..=33 {
                let v = j * nx + i;
                mask[v] &= !0xFF;
                let ring = j == 17 || j == 23 || i == 27 || i == 33;
                mask[v] = if ring {
                    NODE_BLOCKED
                } else {
                    mask[v] & !NODE_BLOCKED
                };
            }
        }
        l.mask = mask;
        l.finish(false);
        let marks = Landmarks::build(&l, 4).expect("free nodes");
        let mut buf = SearchBuffers::default();
        let term = Termination::default();
        let outside = free_nodes(&l, &mut rng, 50)
            .into_iter()
            .filter(|&v| {
                let (i, j) = (v as usize % nx, v as usize / nx);
                !(27..=33).contains(&i) || !(17..=23).contains(&j)
            })
            .take(5)
            .collect::<Vec<_>>();
        let pocket = (20 * nx + 30) as u32;
        for &s in &outside {
            // the goal on each landmark
            for &lm in marks.nodes() {
                let (src, dst) = ([(s, 0.5)], [(lm, 1.0)]);
                let want = l.astar(&mut buf, &src, &dst, step, &term, BUCKETS_PER_STEP);
                let got = alt_astar(&l, &marks, &mut buf, &src, &dst, step);
                assert_eq!(got.nodes.is_some(), want.nodes.is_some());
                assert!((got.cost - want.cost).abs() <= 1e-9 * want.cost || got.cost == want.cost);
            }
            // an unreachable goal, both ways
            let got = alt_astar(&l, &marks, &mut buf, &[(s, 0.0)], &[(pocket, 0.0)], step);
            assert!(got.nodes.is_none() && got.cost.is_infinite() && !got.stopped);
            let got = alt_astar(&l, &marks, &mut buf, &[(pocket, 0.0)], &[(s, 0.0)], step);
            assert!(got.nodes.is_none() && !got.stopped);
            // start = goal: the node alone, at its two end costs
            let got = alt_astar(&l, &marks, &mut buf, &[(s, 0.25)], &[(s, 0.75)], step);
            assert_eq!(got.nodes, Some(vec![s]));
            assert!((got.cost - 1.0).abs() < 1e-12);
        }
        // a single free node: one landmark, on it
        let mut mask = vec![NODE_BLOCKED; 9];
        mask[4] = 0;
        let mut one = Lattice::from_masks(3, 3, mask, false);
        let marks = Landmarks::build(&one, 8).expect("a free node");
        assert_eq!(marks.nodes(), &[4]);
        let got = alt_astar(&one, &marks, &mut buf, &[(4, 0.0)], &[(4, 0.0)], step);
        assert_eq!(got.nodes, Some(vec![4]));
        // no free node, or no landmark asked for: none
        one.mask[4] = NODE_BLOCKED;
        assert!(Landmarks::build(&one, 8).is_none());
        assert!(Landmarks::build(&l, 0).is_none());
    }
}
