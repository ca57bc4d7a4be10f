//! A uniform hash grid over the workspace. Each obstacle is registered in every cell
//! its clearance-inflated bounding box touches, so any shape that comes within the
//! clearance of an obstacle passes through a cell holding that obstacle.

use super::Obstacle;
use crate::geometry::Point;

/// Most cells the index may use.
const MAX_CELLS: usize = 1 << 18;

/// Compressed (CSR) cell -> obstacle lists.
#[derive(Clone, Debug)]
pub struct SpatialHash {
    size: f64,
    /// `1 / size`.
    inv: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
    /// Per entry of `items`, the obstacle's squared-distance screen (see [`Screen`]).
    screens: Vec<Screen>,
}

/// A cheap, conservative pre-test of one circle obstacle against the clearance, laid
/// out next to the cell lists: a point at squared distance `d2` from `center` keeps
/// the clearance for certain when `d2 > clear2`, and for certain not when
/// `d2 < blocked2`; in between (a band of about 1e-7 mm) only the exact test decides.
/// Polygons have `blocked2 = clear2 = NaN` (never certain).
#[derive(Clone, Copy, Debug)]
pub struct Screen {
    /// Centre of the circle.
    pub center: Point,
    /// Squared distance above which the clearance is kept for certain.
    pub clear2: f64,
    /// Squared distance below which the clearance is violated for certain.
    pub blocked2: f64,
}

impl Screen {
    /// The screen of one obstacle at clearance `clearance`, with `eps` the slack of the
    /// exact clearance test.
    pub fn new(o: &Obstacle, clearance: f64, eps: f64) -> Self {
        match o {
            Obstacle::Circle { center, radius } => {
                let reach = radius + clearance;
                // far beyond any rounding of the screen's squared distance (about 1e-12
                // mm in the workspace's coordinates) and far below any meaningful length
                let m = super::MARGIN_CLEAR + 1e-9 * reach;
                let lo = reach - eps - m;
                Self {
                    center: *center,
                    clear2: (reach + m) * (reach + m),
                    blocked2: if lo > 0.0 { lo * lo } else { -1.0 },
                }
            }
            Obstacle::Polygon(_) => Self {
                center: Point::new(f64::NAN, f64::NAN),
                clear2: f64::NAN,
                blocked2: f64::NAN,
            },
        }
    }
}

impl SpatialHash {
    /// Build the index for obstacles inflated by `clearance`.
    ///
    /// `eps` is the slack of the exact clearance test (for the screens).
    pub fn build(
        width: f64,
        height: f64,
        clearance: f64,
        eps: f64,
        obstacles: &[Obstacle],
    ) -> Self {
        let n = obstacles.len().max(1) as f64;
        let mut size = (width * height / n)
            .sqrt()
            .max(clearance)
            .max(width.max(height) / 512.0);
        while ((width / size).ceil() * (height / size).ceil()) as usize > MAX_CELLS {
            size *= 1.5;
        }
        let nx = ((width / size).ceil() as usize).max(1);
        let ny = ((height / size).ceil() as usize).max(1);
        let mut me = Self {
            size,
            inv: 1.0 / size,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: Vec::new(),
            screens: Vec::new(),
        };
        let ranges: Vec<_> = obstacles
            .iter()
            .map(|o| {
                let (lo, hi) = o.bbox();
                me.cell_range(
                    Point::new(lo.x - clearance, lo.y - clearance),
                    Point::new(hi.x + clearance, hi.y + clearance),
                )
            })
            .collect();
        let mut counts = vec![0u32; nx * ny];
        for &(i0, i1, j0, j1) in &ranges {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    counts[j * nx + i] += 1;
                }
            }
        }
        let mut acc = 0u32;
        for (k, c) in counts.iter().enumerate() {
            me.start[k] = acc;
            acc += c;
        }
        me.start[nx * ny] = acc;
        me.items = vec![0; acc as usize];
        let mut fill = me.start.clone();
        for (o, &(i0, i1, j0, j1)) in ranges.iter().enumerate() {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let k = j * nx + i;
                    me.items[fill[k] as usize] = o as u32;
                    fill[k] += 1;
                }
            }
        }
        let screens: Vec<Screen> = obstacles
            .iter()
            .map(|o| Screen::new(o, clearance, eps))
            .collect();
        me.screens = me.items.iter().map(|&o| screens[o as usize]).collect();
        me
    }

    /// Register obstacle `index` (the last of the obstacles, `o`) in every cell its
    /// clearance-inflated bounding box touches, at the end of each cell's list: the
    /// lists then hold what [`SpatialHash::build`] on the longer obstacle list would put
    /// in cells of this size, in the same order. The cell size stays the one chosen for
    /// the obstacles of the build (every query stays exact; only their cost depends on
    /// the size). Costs one move of the entries after each cell touched.
    pub fn insert(&mut self, index: u32, o: &Obstacle, clearance: f64, eps: f64) {
        let (lo, hi) = o.bbox();
        let (i0, i1, j0, j1) = self.cell_range(
            Point::new(lo.x - clearance, lo.y - clearance),
            Point::new(hi.x + clearance, hi.y + clearance),
        );
        let screen = Screen::new(o, clearance, eps);
        let cells = (i1 - i0 + 1) * (j1 - j0 + 1);
        // in place, from the back: the entries after each touched cell move up by the
        // number of touched cells up to it, the new entry goes after the cell's own
        let old = self.items.len();
        self.items.resize(old + cells, index);
        self.screens.resize(old + cells, screen);
        let (mut src_end, mut dst_end) = (old, old + cells);
        for j in (j0..=j1).rev() {
            for i in (i0..=i1).rev() {
                let end = self.start[j * self.nx + i + 1] as usize;
                let len = src_end - end;
                self.items.copy_within(end..src_end, dst_end - len);
                self.screens.copy_within(end..src_end, dst_end - len);
                dst_end -= len + 1;
                self.items[dst_end] = index;
                self.screens[dst_end] = screen;
                src_end = end;
            }
        }
        // each cell's end moves up by the touched cells up to it
        let mut added = 0;
        for k in j0 * self.nx + i0..self.nx * self.ny {
            let (i, j) = (k % self.nx, k / self.nx);
            if j > j1 {
                for s in &mut self.start[k + 1..] {
                    *s += added;
                }
                break;
            }
            added += u32::from((i0..=i1).contains(&i));
            self.start[k + 1] += added;
        }
    }

    /// Take obstacle `index` out of the cell lists, the later obstacles numbered one
    /// lower, every other entry kept in its cell and order (one pass, no geometry).
    pub fn remove(&mut self, index: u32) {
        let (mut w, mut r) = (0usize, 0usize);
        for k in 0..self.start.len() - 1 {
            let end = self.start[k + 1] as usize;
            while r < end {
                let item = self.items[r];
                if item != index {
                    self.items[w] = item - u32::from(item > index);
                    self.screens[w] = self.screens[r];
                    w += 1;
                }
                r += 1;
            }
            self.start[k + 1] = w as u32;
        }
        self.items.truncate(w);
        self.screens.truncate(w);
    }

    /// Obstacle and screen of entry `k` of the cell lists.
    #[inline]
    pub fn entry(&self, k: usize) -> (u32, &Screen) {
        (self.items[k], &self.screens[k])
    }

    /// Entries `start..end` (into [`SpatialHash::entry`]) of cell `k`.
    #[inline]
    pub fn cell_entries(&self, k: usize) -> (usize, usize) {
        (self.start[k] as usize, self.start[k + 1] as usize)
    }

    /// Inclusive cell range `(i0, i1, j0, j1)` covering the box `lo..hi` grown by a
    /// tiny margin (the one of [`SpatialHash::for_cell_ids_on_segment`]), clamped to
    /// the grid. It multiplies by `1 / size` instead of dividing: the rounding
    /// difference (about 1e-16 of a coordinate) is far inside the margin (1e-9 of a
    /// cell), so the range still holds every cell the box meets.
    #[inline]
    pub fn cell_range_padded(&self, lo: Point, hi: Point) -> (usize, usize, usize, usize) {
        let eps = 1e-9 * self.size;
        let c = |v: f64, n: usize| ((v * self.inv) as i64).clamp(0, n as i64 - 1) as usize;
        (
            c(lo.x - eps, self.nx),
            c(hi.x + eps, self.nx),
            c(lo.y - eps, self.ny),
            c(hi.y + eps, self.ny),
        )
    }

    /// Number of columns of the grid.
    #[inline]
    pub fn columns(&self) -> usize {
        self.nx
    }

    /// Side of a cell (mm).
    pub fn cell_size(&self) -> f64 {
        self.size
    }

    /// Column of `x`: `floor(x / size)` clamped to the grid, NaN to 0. (The cast
    /// truncates towards zero, saturating, NaN to 0: the floor for every value the
    /// clamp keeps, without a call to `floor`.)
    fn col(&self, x: f64) -> usize {
        ((x / self.size) as i64).clamp(0, self.nx as i64 - 1) as usize
    }

    /// Row of `y`, as [`SpatialHash::col`].
    fn row(&self, y: f64) -> usize {
        ((y / self.size) as i64).clamp(0, self.ny as i64 - 1) as usize
    }

    /// Inclusive cell range `(i0, i1, j0, j1)` of a box, clamped to the grid.
    fn cell_range(&self, lo: Point, hi: Point) -> (usize, usize, usize, usize) {
        (
            self.col(lo.x),
            self.col(hi.x),
            self.row(lo.y),
            self.row(hi.y),
        )
    }

    /// The cell holding `p` (clamped to the grid).
    pub fn cell_of(&self, p: Point) -> usize {
        self.row(p.y) * self.nx + self.col(p.x)
    }

    /// Obstacles registered in cell `k`.
    pub fn cell_items(&self, k: usize) -> &[u32] {
        &self.items[self.start[k] as usize..self.start[k + 1] as usize]
    }

    /// Call `f` with each cell's obstacles for the cells touching the box; stop
    /// when `f` returns false. An obstacle may be seen more than once.
    pub fn for_cells_in_box(&self, lo: Point, hi: Point, mut f: impl FnMut(&[u32]) -> bool) {
        let (i0, i1, j0, j1) = self.cell_range(lo, hi);
        for j in j0..=j1 {
            for i in i0..=i1 {
                if !f(self.cell_items(j * self.nx + i)) {
                    return;
                }
            }
        }
    }

    /// Call `f` with the index of every cell the segment passes through (with a tiny
    /// margin), column by column from the smaller x; stop when `f` returns false.
    pub fn for_cell_ids_on_segment(&self, a: Point, b: Point, mut f: impl FnMut(usize) -> bool) {
        let eps = 1e-9 * self.size;
        let (xa, xb) = if a.x <= b.x { (a, b) } else { (b, a) };
        let (i0, i1, _, _) = self.cell_range_padded(xa, xb);
        let dx = xb.x - xa.x;
        // t per unit x (rounding far inside the margin, as in `cell_range_padded`)
        let inv_dx = if dx <= eps { 0.0 } else { 1.0 / dx };
        let (ylo, yhi) = (a.y.min(b.y), a.y.max(b.y));
        for i in i0..=i1 {
            let (y0, y1) = if dx <= eps {
                (ylo, yhi)
            } else {
                let cx0 = (i as f64 * self.size).max(xa.x);
                let cx1 = ((i + 1) as f64 * self.size).min(xb.x);
                let t0 = ((cx0 - xa.x) * inv_dx).clamp(0.0, 1.0);
                let t1 = ((cx1 - xa.x) * inv_dx).clamp(0.0, 1.0);
                let ya = xa.y + (xb.y - xa.y) * t0;
                let yb = xa.y + (xb.y - xa.y) * t1;
                (ya.min(yb), ya.max(yb))
            };
            let (_, _, j0, j1) = self.cell_range_padded(Point::new(0.0, y0), Point::new(0.0, y1));
            for j in j0..=j1 {
                if !f(j * self.nx + i) {
                    return;
                }
            }
        }
    }
}
