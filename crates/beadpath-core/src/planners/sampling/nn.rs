//! A growing nearest-neighbour index for the sampling planners' trees and roadmaps: a
//! uniform bucket grid over the workspace, searched ring by ring, so that a nearest or
//! radius query costs about the number of points near the query, not the tree size.
//!
//! - Below [`LINEAR_BELOW`] points there is no grid: queries scan the coordinate arrays
//!   with four independent running minima (no chain of dependent comparisons, so the
//!   scan vectorises; a tree of a few hundred points is scanned faster than a grid is
//!   searched, and costs no allocation beyond its points).
//! - The grid is rebuilt whenever the point count has doubled, with cells sized for
//!   about [`PER_CELL`] points each over the workspace (at most [`MAX_SIDE`] a side).
//! - Each bucket keeps its points' coordinates and indices contiguously in one shared
//!   slot array (a bucket that outgrows its slots moves to twice as many at the end),
//!   so a query reads memory in order and an insertion costs amortised O(1); buckets
//!   are read in groups of four slots, the unused ones holding a point at infinity.
//! - The ring search visits only the cells inside the bounding box of the occupied cells
//!   (a far query jumps straight to the first ring that reaches the points) and stops as
//!   soon as no unseen cell can hold a nearer point.
//!
//! Every query is exact and deterministic: it returns what a brute-force scan returns
//! (the smallest squared distance, ties by the smallest index).

use crate::geometry::Point;

/// Below this many points queries scan the list and no grid exists.
const LINEAR_BELOW: usize = 256;
/// Points per cell the grid is sized for (over the whole workspace).
const PER_CELL: f64 = 4.0;
/// Most buckets per side.
const MAX_SIDE: usize = 128;

/// What an unused slot holds: a point farther than any (its squared distance from
/// every finite point is infinite).
const FAR: Point = Point::new(f64::INFINITY, f64::INFINITY);

/// One bucket: its slots `start..start + cap`, the first `len` in use.
#[derive(Clone, Copy, Debug, Default)]
struct Bucket {
    start: u32,
    len: u32,
    cap: u32,
}

/// The least of four running minima (squared distance, index), ties by index.
fn merge(best: &([f64; 4], [u32; 4])) -> (f64, u32) {
    let (bd, bi) = best;
    let mut m = (bd[0], bi[0]);
    for l in 1..4 {
        if bd[l] < m.0 || (bd[l] == m.0 && bi[l] < m.1) {
            m = (bd[l], bi[l]);
        }
    }
    m
}

/// Points in insertion order, bucketed in a uniform grid.
#[derive(Clone, Debug)]
pub struct NnGrid {
    width: f64,
    height: f64,
    pts: Vec<Point>,
    /// The points' coordinates apart, for the list scan.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Point count at which the grid is rebuilt next.
    rebuild_at: usize,
    size: f64,
    inv: f64,
    nx: usize,
    ny: usize,
    /// Per cell; empty: no grid yet.
    buckets: Vec<Bucket>,
    /// Coordinates and index of the point in each slot.
    slot_pt: Vec<Point>,
    slot_id: Vec<u32>,
    /// Inclusive bounding box of the occupied cells (columns, rows).
    occ: (usize, usize, usize, usize),
}

impl NnGrid {
    /// An empty index over the workspace `[0, width] x [0, height]` (points outside are
    /// allowed: they go to the border buckets).
    #[must_use]
    pub fn new(width: f64, height: f64) -> Self {
        let ok = |v: f64| if v.is_finite() && v > 0.0 { v } else { 1.0 };
        Self {
            width: ok(width),
            height: ok(height),
            pts: Vec::new(),
            xs: Vec::new(),
            ys: Vec::new(),
            rebuild_at: LINEAR_BELOW,
            size: 1.0,
            inv: 1.0,
            nx: 1,
            ny: 1,
            buckets: Vec::new(),
            slot_pt: Vec::new(),
            slot_id: Vec::new(),
            occ: (usize::MAX, 0, usize::MAX, 0),
        }
    }

    /// Remove every point and cover the workspace `[0, width] x [0, height]`, keeping
    /// the allocations (for reuse across legs): the same index as [`NnGrid::new`].
    pub fn reset(&mut self, width: f64, height: f64) {
        let fresh = Self::new(width, height);
        self.width = fresh.width;
        self.height = fresh.height;
        self.clear();
    }

    /// Remove every point, keeping the allocations (for reuse across legs).
    pub fn clear(&mut self) {
        self.pts.clear();
        self.xs.clear();
        self.ys.clear();
        self.buckets.clear();
        self.slot_pt.clear();
        self.slot_id.clear();
        self.rebuild_at = LINEAR_BELOW;
        self.occ = (usize::MAX, 0, usize::MAX, 0);
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.pts.len()
    }

    /// True without points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pts.is_empty()
    }

    /// The points, by index.
    #[must_use]
    pub fn points(&self) -> &[Point] {
        &self.pts
    }

    /// The point with index `i`.
    #[must_use]
    pub fn point(&self, i: u32) -> Point {
        self.pts[i as usize]
    }

    /// Column of `x`, clamped to the grid (NaN: 0). The cast truncates towards zero
    /// (saturating, NaN to 0), which is the floor for the values the clamp keeps.
    fn col(&self, x: f64) -> usize {
        ((x * self.inv) as i32).clamp(0, self.nx as i32 - 1) as usize
    }

    /// Row of `y`, as [`NnGrid::col`].
    fn row(&self, y: f64) -> usize {
        ((y * self.inv) as i32).clamp(0, self.ny as i32 - 1) as usize
    }

    /// Put point `i` into its bucket.
    fn bucket(&mut self, i: u32) {
        let p = self.pts[i as usize];
        let (c, r) = (self.col(p.x), self.row(p.y));
        let b = &mut self.buckets[r * self.nx + c];
        if b.len == b.cap {
            // move to twice the slots at the end of the slot array
            let cap = (2 * b.cap).max(4); // a multiple of 4
            let (old, new) = (b.start as usize, self.slot_pt.len());
            let len = b.len as usize;
            b.start = new as u32;
            b.cap = cap;
            self.slot_pt.resize(new + cap as usize, FAR);
            self.slot_id.resize(new + cap as usize, u32::MAX);
            self.slot_pt.copy_within(old..old + len, new);
            self.slot_id.copy_within(old..old + len, new);
        }
        let k = (b.start + b.len) as usize;
        b.len += 1;
        self.slot_pt[k] = p;
        self.slot_id[k] = i;
        let o = &mut self.occ;
        *o = (o.0.min(c), o.1.max(c), o.2.min(r), o.3.max(r));
    }

    /// (Re)build the grid for the current points.
    fn rebuild(&mut self) {
        let n = self.pts.len() as f64;
        let span = self.width.max(self.height);
        let side = ((span * span / (self.width * self.height) * n / PER_CELL)
            .sqrt()
            .ceil() as usize)
            .clamp(1, MAX_SIDE);
        self.size = span / side as f64;
        self.inv = 1.0 / self.size;
        self.nx = ((self.width * self.inv).ceil() as usize).clamp(1, MAX_SIDE);
        self.ny = ((self.height * self.inv).ceil() as usize).clamp(1, MAX_SIDE);
        // count, then give every bucket room for twice its points
        self.buckets.clear();
        self.buckets.resize(self.nx * self.ny, Bucket::default());
        for q in &self.pts {
            let k = self.row(q.y) * self.nx + self.col(q.x);
            self.buckets[k].cap += 2;
        }
        let mut acc = 0u32;
        for b in &mut self.buckets {
            b.cap = (b.cap + 3) & !3;
            b.start = acc;
            acc += b.cap;
        }
        self.slot_pt.clear();
        self.slot_pt.resize(acc as usize, FAR);
        self.slot_id.clear();
        self.slot_id.resize(acc as usize, u32::MAX);
        self.occ = (usize::MAX, 0, usize::MAX, 0);
        for i in 0..self.pts.len() as u32 {
            self.bucket(i);
        }
        self.rebuild_at = self.pts.len() * 2;
    }

    /// Add a point; returns its index.
    pub fn insert(&mut self, p: Point) -> u32 {
        let i = self.pts.len() as u32;
        self.pts.push(p);
        self.xs.push(p.x);
        self.ys.push(p.y);
        if self.pts.len() >= self.rebuild_at {
            self.rebuild();
        } else if !self.buckets.is_empty() {
            self.bucket(i);
        }
        i
    }

    /// Fold the points of cells `k0..k1` into the four running minima `best` (squared
    /// distance, index; merged by [`merge`]). A bucket is read in whole groups of four
    /// slots: the unused ones hold infinitely far points with index `u32::MAX`, which
    /// never win.
    #[inline(always)]
    fn scan(&self, p: Point, k0: usize, k1: usize, best: &mut ([f64; 4], [u32; 4])) {
        let (bd, bi) = best;
        for b in &self.buckets[k0..k1] {
            let s = b.start as usize;
            let e = s + ((b.len as usize + 3) & !3);
            for (q, id) in self.slot_pt[s..e]
                .chunks_exact(4)
                .zip(self.slot_id[s..e].chunks_exact(4))
            {
                for l in 0..4 {
                    let d = p.dist_sq(q[l]);
                    let better = d < bd[l] || (d == bd[l] && id[l] < bi[l]);
                    bd[l] = if better { d } else { bd[l] };
                    bi[l] = if better { id[l] } else { bi[l] };
                }
            }
        }
    }

    /// Nearest by scanning the list (at least one point): four independent running
    /// minima (points `4k + l`), merged with the tie rule, so the scan is not one long
    /// chain of dependent comparisons.
    fn linear_nearest(&self, p: Point) -> u32 {
        let mut bd = [f64::INFINITY; 4];
        let mut bc = [0u32; 4];
        let xs = self.xs.chunks_exact(4);
        let ys = self.ys.chunks_exact(4);
        let base = self.xs.len() - xs.remainder().len();
        let (rx, ry) = (xs.remainder(), ys.remainder());
        for (c, (qx, qy)) in xs.zip(ys).enumerate() {
            for l in 0..4 {
                // `p.dist_sq(q)`, operation for operation
                let (dx, dy) = (p.x - qx[l], p.y - qy[l]);
                let d = dx * dx + dy * dy;
                // indices grow within a lane: strict `<` keeps the smallest among equals
                let better = d < bd[l];
                bd[l] = if better { d } else { bd[l] };
                bc[l] = if better { c as u32 } else { bc[l] };
            }
        }
        let mut bi = [u32::MAX; 4];
        for l in 0..4 {
            if bd[l] < f64::INFINITY {
                bi[l] = 4 * bc[l] + l as u32;
            }
        }
        for (l, (&x, &y)) in rx.iter().zip(ry).enumerate() {
            let d = p.dist_sq(Point::new(x, y));
            if d < bd[l] {
                bd[l] = d;
                bi[l] = (base + l) as u32;
            }
        }
        // no finite distance at all (a non-finite query): the first point
        let (_, i) = merge(&(bd, bi));
        if i == u32::MAX {
            0
        } else {
            i
        }
    }

    /// Index of the point nearest to `p` (smallest index among equals), `None` when empty.
    #[must_use]
    pub fn nearest(&self, p: Point) -> Option<u32> {
        if self.pts.is_empty() {
            return None;
        }
        if self.buckets.is_empty() {
            return Some(self.linear_nearest(p));
        }
        let mut best = ([f64::INFINITY; 4], [u32::MAX; 4]);
        let (ci, cj) = (self.col(p.x) as isize, self.row(p.y) as isize);
        let (oi0, oi1, oj0, oj1) = (
            self.occ.0 as isize,
            self.occ.1 as isize,
            self.occ.2 as isize,
            self.occ.3 as isize,
        );
        let nx = self.nx as isize;
        // the first ring that reaches the occupied box; from there on every side of the
        // ring's square is at most one ring outside the box
        let mut r = (oi0 - ci).max(ci - oi1).max(oj0 - cj).max(cj - oj1).max(0);
        loop {
            let (i0, i1, j0, j1) = (ci - r, ci + r, cj - r, cj + r);
            // the ring's cells inside the box: rows j0 and j1 in full, columns i0 and
            // i1 between them
            let (ri0, ri1) = (i0.max(oi0), i1.min(oi1) + 1);
            if j0 >= oj0 {
                self.scan(
                    p,
                    (j0 * nx + ri0) as usize,
                    (j0 * nx + ri1) as usize,
                    &mut best,
                );
            }
            if r > 0 {
                if j1 <= oj1 {
                    self.scan(
                        p,
                        (j1 * nx + ri0) as usize,
                        (j1 * nx + ri1) as usize,
                        &mut best,
                    );
                }
                let (rj0, rj1) = ((j0 + 1).max(oj0), (j1 - 1).min(oj1));
                for i in [i0, i1] {
                    if i >= oi0 && i <= oi1 {
                        let mut j = rj0;
                        while j <= rj1 {
                            let k = (j * nx + i) as usize;
                            self.scan(p, k, k + 1, &mut best);
                            j += 1;
                        }
                    }
                }
            }
            // every unseen point lies beyond one of the square's open sides
            let mut bound = f64::INFINITY;
            if i0 > oi0 {
                bound = bound.min(p.x - i0 as f64 * self.size);
            }
            if i1 < oi1 {
                bound = bound.min((i1 + 1) as f64 * self.size - p.x);
            }
            if j0 > oj0 {
                bound = bound.min(p.y - j0 as f64 * self.size);
            }
            if j1 < oj1 {
                bound = bound.min((j1 + 1) as f64 * self.size - p.y);
            }
            if bound == f64::INFINITY {
                break; // the square covers every occupied cell
            }
            // strict, with margins for rounding (cell of a point, squares): an unseen
            // point could tie
            let bound = bound - self.size * 1e-9;
            if bound > 0.0 && merge(&best).0 < bound * bound * (1.0 - 1e-12) {
                break;
            }
            r += 1;
        }
        Some(merge(&best).1)
    }

    /// Indices of the points within distance `radius` of `p` (inclusive), in
    /// increasing order, into `out` (cleared first).
    pub fn within(&self, p: Point, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        if radius.is_nan() || radius < 0.0 {
            return;
        }
        let r2 = radius * radius;
        if self.buckets.is_empty() {
            out.extend(
                (0..self.pts.len() as u32).filter(|&i| p.dist_sq(self.pts[i as usize]) <= r2),
            );
            return;
        }
        let (oi0, oi1, oj0, oj1) = self.occ;
        let (i0, i1) = (
            self.col(p.x - radius).max(oi0),
            self.col(p.x + radius).min(oi1),
        );
        let (j0, j1) = (
            self.row(p.y - radius).max(oj0),
            self.row(p.y + radius).min(oj1),
        );
        for j in j0..=j1 {
            for i in i0..=i1 {
                let b = self.buckets[j * self.nx + i];
                let (s, e) = (b.start as usize, (b.start + b.len) as usize);
                for (q, &k) in self.slot_pt[s..e].iter().zip(&self.slot_id[s..e]) {
                    if p.dist_sq(*q) <= r2 {
                        out.push(k);
                    }
                }
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_nearest(g: &NnGrid, q: Point) -> u32 {
        (0..g.len() as u32)
            .min_by(|&a, &b| {
                q.dist_sq(g.point(a))
                    .total_cmp(&q.dist_sq(g.point(b)))
                    .then(a.cmp(&b))
            })
            .unwrap()
    }

    #[test]
    fn grid_agrees_with_brute_force() {
        let mut s = 7u64;
        let mut u = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut g = NnGrid::new(800.0, 500.0);
        let mut out = Vec::new();
        for n in 0..3000 {
            g.insert(Point::new(u() * 800.0, u() * 500.0));
            if n % 7 != 0 {
                continue;
            }
            let q = Point::new(u() * 900.0 - 50.0, u() * 600.0 - 50.0);
            assert_eq!(g.nearest(q), Some(brute_nearest(&g, q)));
            g.within(q, 60.0, &mut out);
            let want: Vec<u32> = (0..g.len() as u32)
                .filter(|&i| q.dist_sq(g.point(i)) <= 3600.0)
                .collect();
            assert_eq!(out, want);
        }
    }

    #[test]
    fn clustered_points_and_far_queries() {
        // a tree grown in one corner, queried from everywhere; duplicates tie by index
        let mut g = NnGrid::new(800.0, 800.0);
        for k in 0..400 {
            let t = f64::from(k);
            g.insert(Point::new(100.0 + (t * 0.37).sin() * 40.0, 90.0 + t * 0.2));
            if k % 50 == 0 {
                g.insert(Point::new(100.0, 90.0));
            }
        }
        for k in 0..500 {
            let t = f64::from(k);
            let q = Point::new((t * 7.3) % 850.0 - 25.0, (t * 11.9) % 850.0 - 25.0);
            assert_eq!(g.nearest(q), Some(brute_nearest(&g, q)));
        }
        assert_eq!(g.nearest(Point::new(100.0, 90.0)), Some(0));
        g.clear();
        assert!(g.is_empty());
        assert_eq!(g.nearest(Point::new(1.0, 1.0)), None);
        g.insert(Point::new(3.0, 4.0));
        assert_eq!(g.nearest(Point::new(1.0, 1.0)), Some(0));
    }

    proptest! {
        #[test]
        fn nearest_and_within_match_brute_force(
            pts in prop::collection::vec((-20.0f64..820.0, -20.0f64..420.0), 0..400),
            qs in prop::collection::vec((-100.0f64..900.0, -100.0f64..500.0), 1..20),
            radius in 0.0f64..200.0,
            snap in 0u8..3,
        ) {
            // `snap` puts points on a coarse lattice so that ties occur
            let f = |v: f64| match snap {
                0 => v,
                1 => (v / 25.0).round() * 25.0,
                _ => (v / 100.0).round() * 100.0,
            };
            let mut g = NnGrid::new(800.0, 400.0);
            for &(x, y) in &pts {
                g.insert(Point::new(f(x), f(y)));
            }
            let mut out = Vec::new();
            for &(x, y) in &qs {
                let q = Point::new(f(x), f(y));
                let want = (!pts.is_empty()).then(|| brute_nearest(&g, q));
                prop_assert_eq!(g.nearest(q), want);
                g.within(q, radius, &mut out);
                let w: Vec<u32> = (0..g.len() as u32)
                    .filter(|&i| q.dist_sq(g.point(i)) <= radius * radius)
                    .collect();
                prop_assert_eq!(&out, &w);
            }
        }
    }
}
