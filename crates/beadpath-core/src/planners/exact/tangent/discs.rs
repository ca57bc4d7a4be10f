//! Discs: every obstacle inflated by the clearance becomes wrap discs (the path may run
//! along them: inflated circles, radius-`c` discs at convex polygon corners) and blocking
//! discs (surely inside the inflated obstacle, they only prove rays blocked), with the
//! radii grown or shrunk so that rounding stays on the safe side, and the bucket grid
//! that finds the discs near a point.

use crate::geometry::Point;

/// Relative growth of a wrap disc's radius over the exact inflated radius.
pub const REL_INFLATE: f64 = 1e-12;
/// Absolute growth (mm) of a wrap disc's radius over the exact inflated radius.
pub const ABS_INFLATE: f64 = 1e-10;
/// Relative shrink of a blocking disc, so that "blocked" is certain despite rounding.
pub(super) const REL_SHRINK: f64 = 1e-9;
/// Absolute shrink (mm) of a blocking disc.
pub(super) const ABS_SHRINK: f64 = 1e-7;

/// The wrap radius of an exact inflated radius `r`.
#[must_use]
pub fn wrap_radius(r: f64) -> f64 {
    r * (1.0 + REL_INFLATE) + ABS_INFLATE
}

/// A disc of the planner's scene: a wrap disc the path may run along, a blocking
/// disc that only proves rays blocked, or both.
#[derive(Clone, Copy, Debug)]
pub(super) struct Disc {
    pub(super) center: Point,
    /// Wrap radius (0 when the disc is not wrapped).
    pub(super) radius: f64,
    /// Radius of a disc surely inside the inflated obstacle (0 when none).
    pub(super) block: f64,
    /// Index of the obstacle in the environment.
    pub(super) obstacle: u32,
    pub(super) wraps: bool,
}

/// What the ring visit reads of a disc, kept in the bucket grid in cell order: a ring's
/// cells are then read from consecutive memory instead of from the scene's disc list,
/// which is in obstacle order (a cache miss per disc on a large site).
#[derive(Clone, Copy, Debug)]
pub(super) struct Spot {
    pub(super) center: Point,
    /// [`Disc::radius`].
    pub(super) radius: f64,
    /// [`Disc::block`].
    pub(super) block: f64,
    /// The disc's index in the scene.
    pub(super) disc: u32,
    /// [`Disc::wraps`].
    pub(super) wraps: bool,
}

impl Spot {
    fn of(k: u32, d: &Disc) -> Self {
        Self {
            center: d.center,
            radius: d.radius,
            block: d.block,
            disc: k,
            wraps: d.wraps,
        }
    }
}

/// Discs bucketed by centre on a uniform grid.
#[derive(Clone, Debug, Default)]
pub(super) struct DiscGrid {
    pub(super) size: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    /// Some centre lies outside the cells' extent (clamped into a border cell).
    pub(super) outside: bool,
    pub(super) start: Vec<u32>,
    /// The discs of each cell, cell after cell (`start` indexes it).
    pub(super) items: Vec<Spot>,
}

impl DiscGrid {
    pub(super) fn build(width: f64, height: f64, discs: &[Disc]) -> Self {
        let n = discs.len().max(1) as f64;
        let mut size = (width * height / n)
            .sqrt()
            .max(width.max(height) / 512.0)
            .max(1e-9);
        while (width / size).ceil() * (height / size).ceil() > 262_144.0 {
            size *= 1.5;
        }
        let nx = ((width / size).ceil() as usize).max(1);
        let ny = ((height / size).ceil() as usize).max(1);
        let mut g = Self {
            size,
            nx,
            ny,
            outside: false,
            start: vec![0; nx * ny + 1],
            items: Vec::new(),
        };
        g.outside = discs.iter().any(|d| !g.holds(d.center));
        let cells: Vec<usize> = discs
            .iter()
            .map(|d| {
                let (i, j) = g.cell(d.center);
                j * nx + i
            })
            .collect();
        for &k in &cells {
            g.start[k + 1] += 1;
        }
        for k in 0..nx * ny {
            g.start[k + 1] += g.start[k];
        }
        let mut fill = g.start.clone();
        let mut at = vec![0u32; discs.len()];
        for (d, &k) in cells.iter().enumerate() {
            at[fill[k] as usize] = d as u32;
            fill[k] += 1;
        }
        g.items = at
            .iter()
            .map(|&k| Spot::of(k, &discs[k as usize]))
            .collect();
        g
    }

    /// Bucket disc `k` (centre `center`, inside the cells' extent) at the end of its
    /// cell's list, as [`DiscGrid::build`] on the longer disc list would in cells of
    /// this size.
    pub(super) fn insert(&mut self, k: u32, disc: &Disc) {
        let (i, j) = self.cell(disc.center);
        let cell = j * self.nx + i;
        self.items
            .insert(self.start[cell + 1] as usize, Spot::of(k, disc));
        for s in &mut self.start[cell + 1..] {
            *s += 1;
        }
    }

    /// Take disc `k` (centre `center`) out of its cell's list, the others of the cell
    /// kept in their order; false when the cell does not hold it.
    pub(super) fn remove(&mut self, k: u32, center: Point) -> bool {
        let (i, j) = self.cell(center);
        let cell = j * self.nx + i;
        let (lo, hi) = (self.start[cell] as usize, self.start[cell + 1] as usize);
        let Some(at) = self.items[lo..hi].iter().position(|d| d.disc == k) else {
            return false;
        };
        self.items.remove(lo + at);
        for s in &mut self.start[cell + 1..] {
            *s -= 1;
        }
        true
    }

    /// True when `p` lies inside the cells' extent (its cell holds it unclamped).
    pub(super) fn holds(&self, p: Point) -> bool {
        p.x >= 0.0
            && p.y >= 0.0
            && p.x < self.nx as f64 * self.size
            && p.y < self.ny as f64 * self.size
    }

    pub(super) fn axis(v: f64, size: f64, n: usize) -> usize {
        let c = (v / size).floor();
        if c.is_nan() || c < 0.0 {
            0
        } else {
            (c as usize).min(n - 1)
        }
    }

    /// Cell `(column, row)` of a point, clamped to the grid (1-Lipschitz).
    pub(super) fn cell(&self, p: Point) -> (usize, usize) {
        (
            Self::axis(p.x, self.size, self.nx),
            Self::axis(p.y, self.size, self.ny),
        )
    }

    pub(super) fn items(&self, i: usize, j: usize) -> &[Spot] {
        let k = j * self.nx + i;
        &self.items[self.start[k] as usize..self.start[k + 1] as usize]
    }
}
