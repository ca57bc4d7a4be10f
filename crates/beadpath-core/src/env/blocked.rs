//! The surely-blocked raster: the workspace cut into equal cells, a cell marked
//! *blocked* when every point of it (its closed rectangle, grown by a small margin) is
//! closer than the clearance to one obstacle, so that no clear point lies in it. What is
//! not marked is not claimed clear: a planner may use the raster to prove that two
//! points are disconnected (a clear path only passes through cells left unmarked, and
//! two cells it visits one after the other share a side, see the tangent planner's
//! `split.rs`), never that a path exists.

use super::{Environment, Obstacle, CLEARANCE_EPS};
use crate::geometry::Point;

/// Most cells of a raster: a larger workspace gets coarser cells (so no input can
/// inflate the allocation: four bytes a cell).
pub const MAX_CELLS: usize = 1 << 22;

/// Room (mm) below `clearance - CLEARANCE_EPS` that a cell's every point must keep to
/// count as blocked, besides `1e-12` of the workspace's size: far above the rounding
/// of the distances the exact queries compute, so that no point the queries call clear
/// lies in (or within the margin of) a blocked cell.
pub const BLOCK_MARGIN: f64 = 1e-6;

/// A raster of the workspace whose cells are marked where surely blocked (see the
/// module).
#[derive(Clone, Debug)]
pub struct BlockedRaster {
    nx: usize,
    ny: usize,
    sx: f64,
    sy: f64,
    /// Distance below which a point is not clear, less the margins.
    reach: f64,
    /// Per cell, the least index of an obstacle that blocks it, or [`NONE`].
    blocker: Vec<u32>,
}

/// The `blocker` of a cell not blocked.
const NONE: u32 = u32::MAX;

/// True when every point of the box `lo..hi` lies closer than `reach` to `o`'s region.
/// A disc is convex: the box is inside it when its farthest corner is; a polygon is
/// judged at the box's centre, grown by the half-diagonal.
fn blocks_box(o: &Obstacle, lo: Point, hi: Point, reach: f64) -> bool {
    match o {
        Obstacle::Circle { center, radius } => {
            let dx = (lo.x - center.x).abs().max((hi.x - center.x).abs());
            let dy = (lo.y - center.y).abs().max((hi.y - center.y).abs());
            dx.hypot(dy) < radius + reach
        }
        Obstacle::Polygon(_) => {
            let mid = (lo + hi) * 0.5;
            o.dist_point(mid) + 0.5 * lo.dist(hi) < reach
        }
    }
}

/// True when no point of the box `lo..hi` lies closer than `reach` to `o`'s region
/// (then no cell inside the box is blocked by `o`).
fn misses_box(o: &Obstacle, lo: Point, hi: Point, reach: f64) -> bool {
    match o {
        Obstacle::Circle { center, radius } => {
            let q = Point::new(center.x.clamp(lo.x, hi.x), center.y.clamp(lo.y, hi.y));
            q.dist(*center) >= radius + reach
        }
        Obstacle::Polygon(_) => {
            let mid = (lo + hi) * 0.5;
            o.dist_point(mid) - 0.5 * lo.dist(hi) >= reach
        }
    }
}

impl BlockedRaster {
    /// Columns of cells.
    #[must_use]
    pub fn columns(&self) -> usize {
        self.nx
    }

    /// Rows of cells.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.ny
    }

    /// The cell's width and height (mm).
    #[must_use]
    pub fn cell_size(&self) -> (f64, f64) {
        (self.sx, self.sy)
    }

    /// The cell (column, row) holding `p` (a point of the workspace; others are clamped
    /// to the nearest cell).
    #[must_use]
    pub fn cell_of(&self, p: Point) -> (usize, usize) {
        let f = |v: f64, s: f64, n: usize| ((v / s).floor().max(0.0) as usize).min(n - 1);
        (f(p.x, self.sx, self.nx), f(p.y, self.sy, self.ny))
    }

    /// True when cell `(i, j)` is surely blocked.
    #[must_use]
    pub fn is_blocked(&self, i: usize, j: usize) -> bool {
        self.blocker[j * self.nx + i] != NONE
    }

    /// The obstacle (its index in the environment, the least one) that blocks every
    /// point of cell `(i, j)`, or `None` when the cell is not blocked.
    #[must_use]
    pub fn blocker(&self, i: usize, j: usize) -> Option<u32> {
        Some(self.blocker[j * self.nx + i]).filter(|&k| k != NONE)
    }

    /// The closed rectangle of cell `(i, j)`.
    #[must_use]
    pub fn cell_box(&self, i: usize, j: usize) -> (Point, Point) {
        (
            Point::new(i as f64 * self.sx, j as f64 * self.sy),
            Point::new((i + 1) as f64 * self.sx, (j + 1) as f64 * self.sy),
        )
    }

    /// Mark the cells of columns `i0..i1` and rows `j0..j1` that obstacle `k` (`o`)
    /// blocks (those not marked yet): the block is skipped when `o` misses it, marked
    /// whole when `o` blocks it whole, else cut in two along its longer side.
    fn mark(
        &mut self,
        (k, o): (u32, &Obstacle),
        (i0, i1): (usize, usize),
        (j0, j1): (usize, usize),
    ) {
        let (lo, _) = self.cell_box(i0, j0);
        let (_, hi) = self.cell_box(i1 - 1, j1 - 1);
        if misses_box(o, lo, hi, self.reach) {
            return;
        }
        if blocks_box(o, lo, hi, self.reach) {
            for j in j0..j1 {
                for b in &mut self.blocker[j * self.nx + i0..j * self.nx + i1] {
                    if *b == NONE {
                        *b = k;
                    }
                }
            }
            return;
        }
        if i1 - i0 >= j1 - j0 {
            if i1 - i0 > 1 {
                let m = i0.midpoint(i1);
                self.mark((k, o), (i0, m), (j0, j1));
                self.mark((k, o), (m, i1), (j0, j1));
            }
        } else {
            let m = j0.midpoint(j1);
            self.mark((k, o), (i0, i1), (j0, m));
            self.mark((k, o), (i0, i1), (m, j1));
        }
    }
}

impl Environment {
    /// The surely-blocked raster of this environment with cells of side at most `side`
    /// (mm), coarser when the workspace would need more than [`MAX_CELLS`]: each
    /// obstacle marks the cells within its clearance, a block of cells at a time.
    /// Costs about the cells near the obstacles' inflated outlines, plus one byte a
    /// cell (and four bytes a cell: the obstacle that blocks it).
    ///
    /// ```
    /// use beadpath_core::env::{Environment, Obstacle};
    /// use beadpath_core::geometry::Point;
    /// let env = Environment::new(100.0, 100.0, 10.0, vec![
    ///     Obstacle::Circle { center: Point::new(50.0, 50.0), radius: 10.0 },
    /// ]).unwrap();
    /// let raster = env.blocked_raster(5.0);
    /// assert!(raster.is_blocked(10, 10)); // (50..55, 50..55): inside the circle
    /// assert!(!raster.is_blocked(0, 0));
    /// ```
    #[must_use]
    pub fn blocked_raster(&self, side: f64) -> BlockedRaster {
        let side = if side.is_finite() && side > 0.0 {
            side
        } else {
            self.width.max(self.height)
        };
        // cells of side `side`, grown until their number fits
        let mut s = side.max((self.width * self.height / MAX_CELLS as f64).sqrt());
        let count = |s: f64| {
            let n = |len: f64| ((len / s).ceil().max(1.0) as usize).min(MAX_CELLS);
            (n(self.width), n(self.height))
        };
        let (mut nx, mut ny) = count(s);
        while nx.saturating_mul(ny) > MAX_CELLS {
            s *= 1.25;
            (nx, ny) = count(s);
        }
        let margin = BLOCK_MARGIN + 1e-12 * self.width.max(self.height);
        let mut raster = BlockedRaster {
            nx,
            ny,
            sx: self.width / nx as f64,
            sy: self.height / ny as f64,
            reach: self.clearance - CLEARANCE_EPS - margin,
            blocker: vec![NONE; nx * ny],
        };
        if raster.reach <= 0.0 {
            return raster;
        }
        // `push` keeps the count below u32::MAX, so the index fits
        for (k, o) in self.obstacles.iter().enumerate() {
            let (lo, hi) = o.bbox();
            let r = raster.reach;
            let (lo, hi) = (
                Point::new(lo.x - r, lo.y - r),
                Point::new(hi.x + r, hi.y + r),
            );
            if hi.x < 0.0 || hi.y < 0.0 || lo.x > self.width || lo.y > self.height {
                continue;
            }
            let (i0, j0) = raster.cell_of(lo);
            let (i1, j1) = raster.cell_of(hi);
            raster.mark((k as u32, o), (i0, i1 + 1), (j0, j1 + 1));
        }
        raster
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{random_scene, SplitMix64};

    /// No point the environment calls clear lies in a blocked cell, nor within the
    /// clearance of the cell's blocker.
    #[test]
    fn no_clear_point_lies_in_a_blocked_cell() {
        let mut rng = SplitMix64(7);
        for round in 0..20 {
            let env = random_scene(&mut rng, 200.0, 30, 6.0, true);
            let raster = env.blocked_raster(3.0);
            assert!(raster.blocker.iter().any(|&b| b != NONE), "round {round}");
            for _ in 0..20_000 {
                let p = Point::new(rng.range(0.0, 200.0), rng.range(0.0, 200.0));
                let (i, j) = raster.cell_of(p);
                if env.point_clear(p) {
                    assert!(!raster.is_blocked(i, j), "round {round}: {p:?}");
                }
                if let Some(k) = raster.blocker(i, j) {
                    let d = env.obstacles()[k as usize].dist_point(p);
                    assert!(d < env.clearance() - 1e-6, "round {round}: {p:?}");
                }
            }
        }
    }

    /// Points exactly at the clearance (the contact point of two inflated discs that
    /// touch) are clear: the cells around them stay unmarked.
    #[test]
    fn a_point_at_the_clearance_is_not_in_a_blocked_cell() {
        // two points 2c apart: (50, 50) is at exactly c from both
        let env = Environment::new(
            100.0,
            100.0,
            10.0,
            vec![
                Obstacle::Circle {
                    center: Point::new(40.0, 50.0),
                    radius: 0.0,
                },
                Obstacle::Circle {
                    center: Point::new(60.0, 50.0),
                    radius: 0.0,
                },
            ],
        )
        .unwrap();
        let p = Point::new(50.0, 50.0);
        assert!(env.point_clear(p));
        let raster = env.blocked_raster(5.0);
        for (di, dj) in [(0, 0), (1, 1), (0, 1), (1, 0)] {
            // (50, 50) is the corner of the four cells around it
            assert!(!raster.is_blocked(9 + di, 9 + dj));
        }
    }

    /// A huge workspace gets coarse cells, never more than the cap.
    #[test]
    fn cells_are_capped() {
        let env = Environment::new(1e7, 1e6, 1.0, vec![]).unwrap();
        let raster = env.blocked_raster(0.5);
        assert!(raster.columns() * raster.rows() <= MAX_CELLS);
        assert!(raster.columns() > 1 && raster.rows() > 1);
    }
}
