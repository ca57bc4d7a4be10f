//! A growing nearest-neighbour index for the sampling planners' trees and roadmaps: a
//! uniform bucket grid over the workspace, searched ring by ring, so that a nearest or
//! radius query costs about the number of points near the query, not the tree size.
//! Small sets are scanned linearly. Every query is deterministic (ties by index).

use crate::geometry::Point;

/// Below this many points a nearest query scans the list.
const LINEAR_BELOW: usize = 64;
/// Most buckets per side.
const MAX_SIDE: f64 = 64.0;

/// Points in insertion order, bucketed in a uniform grid.
#[derive(Clone, Debug)]
pub struct NnGrid {
    size: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
    pts: Vec<Point>,
}

impl NnGrid {
    /// An empty index over the workspace `[0, width] x [0, height]`.
    #[must_use]
    pub fn new(width: f64, height: f64) -> Self {
        let span = width.max(height);
        let mut size = span / MAX_SIDE;
        if !(size.is_finite() && size > 0.0) {
            size = 1.0;
        }
        let nx = ((width / size).ceil() as usize).clamp(1, MAX_SIDE as usize);
        let ny = ((height / size).ceil() as usize).clamp(1, MAX_SIDE as usize);
        Self {
            size,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
            pts: Vec::new(),
        }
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

    fn col(&self, x: f64) -> usize {
        let c = (x / self.size).floor();
        if c.is_nan() || c < 0.0 {
            0
        } else {
            (c as usize).min(self.nx - 1)
        }
    }

    fn row(&self, y: f64) -> usize {
        let r = (y / self.size).floor();
        if r.is_nan() || r < 0.0 {
            0
        } else {
            (r as usize).min(self.ny - 1)
        }
    }

    /// Add a point; returns its index.
    pub fn insert(&mut self, p: Point) -> u32 {
        let i = self.pts.len() as u32;
        let k = self.row(p.y) * self.nx + self.col(p.x);
        self.cells[k].push(i);
        self.pts.push(p);
        i
    }

    /// Index of the point nearest to `p` (smallest index among equals), `None` when empty.
    #[must_use]
    pub fn nearest(&self, p: Point) -> Option<u32> {
        if self.pts.is_empty() {
            return None;
        }
        let better = |d: f64, i: u32, best: (f64, u32)| d < best.0 || (d == best.0 && i < best.1);
        let mut best = (f64::INFINITY, u32::MAX);
        if self.pts.len() < LINEAR_BELOW {
            for (i, q) in self.pts.iter().enumerate() {
                let d = p.dist_sq(*q);
                if better(d, i as u32, best) {
                    best = (d, i as u32);
                }
            }
            return Some(best.1);
        }
        let (ci, cj) = (self.col(p.x) as i64, self.row(p.y) as i64);
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        let mut r = 0i64;
        loop {
            let mut any = false;
            for j in (cj - r)..=(cj + r) {
                if j < 0 || j >= ny {
                    continue;
                }
                let edge_row = j == cj - r || j == cj + r;
                let step = if edge_row || r == 0 { 1 } else { 2 * r };
                let mut i = ci - r;
                while i <= ci + r {
                    if i >= 0 && i < nx {
                        any = true;
                        for &k in &self.cells[(j * nx + i) as usize] {
                            let d = p.dist_sq(self.pts[k as usize]);
                            if better(d, k, best) {
                                best = (d, k);
                            }
                        }
                    }
                    i += step;
                }
            }
            // every point not yet seen is at least r * size away
            let safe = r as f64 * self.size;
            if !any || best.0 <= safe * safe {
                break;
            }
            r += 1;
        }
        Some(best.1)
    }

    /// Indices of the points within distance `radius` of `p` (inclusive), in
    /// increasing order, into `out` (cleared first).
    pub fn within(&self, p: Point, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        if radius.is_nan() || radius < 0.0 {
            return;
        }
        let r2 = radius * radius;
        if self.pts.len() < LINEAR_BELOW {
            out.extend(
                (0..self.pts.len() as u32).filter(|&i| p.dist_sq(self.pts[i as usize]) <= r2),
            );
            return;
        }
        for j in self.row(p.y - radius)..=self.row(p.y + radius) {
            for i in self.col(p.x - radius)..=self.col(p.x + radius) {
                for &k in &self.cells[j * self.nx + i] {
                    if p.dist_sq(self.pts[k as usize]) <= r2 {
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
        for _ in 0..500 {
            g.insert(Point::new(u() * 800.0, u() * 500.0));
        }
        let mut out = Vec::new();
        for _ in 0..200 {
            let q = Point::new(u() * 900.0 - 50.0, u() * 600.0 - 50.0);
            let brute = (0..g.len() as u32)
                .min_by(|&a, &b| {
                    q.dist_sq(g.point(a))
                        .total_cmp(&q.dist_sq(g.point(b)))
                        .then(a.cmp(&b))
                })
                .unwrap();
            assert_eq!(g.nearest(q), Some(brute));
            g.within(q, 60.0, &mut out);
            let want: Vec<u32> = (0..g.len() as u32)
                .filter(|&i| q.dist_sq(g.point(i)) <= 3600.0)
                .collect();
            assert_eq!(out, want);
        }
    }
}
