//! Raw occupancy rasters: a [`GridMap`] keeps the lattice of a row-major grid of
//! blocked cells for many shortest-path queries between cells ([`grid_path`] for one
//! query), the same search as the grid planners.

use super::landmarks::{Landmarks, MAX_LANDMARKS};
use super::lattice::{Lattice, NODE_BLOCKED};
use super::occupancy::{BYTES_PER_NODE, MAX_GRID_BYTES};
use super::search::{Heuristic, SearchBuffers, BUCKETS_PER_STEP};
use crate::error::{Error, Result};
use crate::planning::Termination;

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
    pub(super) lattice: Lattice,
    pub(super) buffers: SearchBuffers,
    /// Landmarks for A* (see [`GridMap::keep_landmarks`]).
    pub(super) landmarks: Option<Landmarks>,
}

impl GridMap {
    /// A map from row-major occupancy values (`true` = blocked), `rows x cols`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the count disagrees with the shape or the grid is
    /// empty; [`Error::ResourceLimit`] when the grid would need more than 4 GiB (about
    /// 165 million cells), checked before anything is allocated.
    pub fn new(occ: impl ExactSizeIterator<Item = bool>, rows: usize, cols: usize) -> Result<Self> {
        let n = occ.len();
        if rows == 0 || cols == 0 || n != rows * cols {
            return Err(Error::invalid(
                "occupancy",
                format!("{n} cells for {rows} x {cols}"),
                "must be a non-empty 2-D array",
            ));
        }
        // estimated before anything is allocated: the lattice and the search buffers
        // take about `BYTES_PER_NODE` per cell, as the grid planners' lattices do
        let bytes = n as f64 * BYTES_PER_NODE;
        if n >= u32::MAX as usize || bytes > MAX_GRID_BYTES {
            return Err(Error::ResourceLimit {
                field: "occupancy".into(),
                value: format!("{rows} x {cols}"),
                needed: format!("{n} cells ({:.1} GiB)", bytes / 1024f64.powi(3)),
                limit: format!("{:.0} GiB", MAX_GRID_BYTES / 1024f64.powi(3)),
            });
        }
        let mask = occ.map(|b| if b { NODE_BLOCKED } else { 0 }).collect();
        let lattice = Lattice::from_masks(cols, rows, mask, true); // the MovingAI rule: no corner cutting
        Ok(Self {
            lattice,
            buffers: SearchBuffers::default(),
            landmarks: None,
        })
    }

    /// Keep `k` landmarks on the grid for A*'s heuristic (see `landmarks.rs`): `k`
    /// full searches of the grid now, `4 k` bytes per cell, and the same costs with
    /// fewer expansions on every later A* query; 0 drops them. With landmarks, the
    /// search memory is then primed (`SearchBuffers::prime`: 8 more bytes per cell
    /// resident), so that the first query costs what a later one does.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming `landmarks` when `k` is above [`MAX_LANDMARKS`].
    pub fn keep_landmarks(&mut self, k: usize) -> Result<()> {
        if k > MAX_LANDMARKS {
            return Err(Error::invalid(
                "landmarks",
                k,
                format!("must be 0 to {MAX_LANDMARKS}"),
            ));
        }
        // the search memory goes while the fields are built (the build's peak of memory
        // stays its own) and comes back primed
        self.buffers = SearchBuffers::default();
        self.landmarks = Landmarks::build(&self.lattice, k);
        if self.landmarks.is_some() {
            self.buffers.prime(&self.lattice);
        }
        Ok(())
    }

    /// The landmarks kept (see [`GridMap::keep_landmarks`]).
    #[must_use]
    pub fn landmarks(&self) -> Option<&Landmarks> {
        self.landmarks.as_ref()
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
        self.path_until(start, goal, astar, &Termination::default())
    }

    /// As [`GridMap::path`], stopping when `term` says so (looked at every 4096
    /// expansions); a stopped search has no cells and says so in its reason.
    ///
    /// # Errors
    /// As [`GridMap::path`].
    pub fn path_until(
        &mut self,
        start: (usize, usize),
        goal: (usize, usize),
        astar: bool,
        term: &Termination,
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
        // Each query on its own: a Dijkstra from the last query's goal cell does not go
        // on from that query's backward side, so a query traces the path it traces on a
        // fresh map (the raster's cells are not checked exactly, and another of the
        // equally short paths could pass nearer an obstacle than the one users get now).
        self.buffers.forget();
        let (src, dst) = ([(s, 0.0)], [(g, 0.0)]);
        let out = match &self.landmarks {
            Some(marks) if astar => {
                let to_goals = marks.to_goals(self.lattice.octile_to(&dst, 1.0), &dst, 1.0);
                let (buf, per_step) = (&mut self.buffers, BUCKETS_PER_STEP);
                self.lattice
                    .astar_by(buf, &src, &dst, 1.0, term, per_step, to_goals)
            }
            _ => self
                .lattice
                .search(&mut self.buffers, &src, &dst, heuristic, 1.0, term),
        };
        let reason = if out.nodes.is_none() && term.should_stop() {
            "stopped (cancelled) before the search ended".to_string()
        } else if out.nodes.is_none() {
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

    /// `keep_landmarks` leaves the search memory primed (keys for every cell), and the
    /// first A* query after it returns what a later one and a map on fresh search memory
    /// return: the same cells, cost bits and expansions; 0 landmarks lets it go.
    #[test]
    fn first_query_after_keep_landmarks_is_a_warm_one() {
        let mut rng = crate::planners::sampling::rng::Sampler::new(0x5A17);
        let (rows, cols) = (90, 140);
        let occ: Vec<bool> = (0..rows * cols).map(|_| rng.unit() < 0.25).collect();
        let mut map = GridMap::new(occ.iter().copied(), rows, cols).unwrap();
        map.keep_landmarks(4).unwrap();
        assert_eq!(map.buffers.key.len(), rows * cols);
        let free: Vec<(usize, usize)> = (0..rows * cols)
            .filter(|&v| !occ[v])
            .step_by(613)
            .map(|v| (v / cols, v % cols))
            .collect();
        let (mut with_path, mut unprimed) = (0, map.clone());
        for (k, &a) in free.iter().enumerate() {
            let b = free[(k * 7 + 3) % free.len()];
            unprimed.buffers = SearchBuffers::default();
            let first = map.path(a, b, true).unwrap();
            let warm = map.path(a, b, true).unwrap();
            let fresh = unprimed.path(a, b, true).unwrap();
            for other in [&warm, &fresh] {
                assert_eq!(first.cells, other.cells, "{a:?} -> {b:?}");
                assert_eq!(first.cost.to_bits(), other.cost.to_bits(), "{a:?} -> {b:?}");
                assert_eq!(first.expansions, other.expansions, "{a:?} -> {b:?}");
            }
            with_path += usize::from(first.cells.is_some());
            // primed again before the next query (kept landmarks rebuilt)
            map.keep_landmarks(4).unwrap();
        }
        assert!(with_path >= 5, "only {with_path} queries with a path");
        map.keep_landmarks(0).unwrap();
        assert!(map.landmarks().is_none() && map.buffers.key.is_empty());
    }

    /// A raised cancel flag stops a raw grid search (looked at every 4096 expansions):
    /// no cells, a reason that says so, far fewer expansions than the full search.
    #[test]
    fn a_cancelled_search_stops() {
        use std::sync::atomic::AtomicBool;
        use std::sync::Arc;
        let n = 300;
        let mut map = GridMap::new(std::iter::repeat_n(false, n * n), n, n).unwrap();
        let full = map.path((0, 0), (n - 1, n - 1), false).unwrap();
        assert!(full.cells.is_some() && full.expansions > 50_000);
        let term = Termination {
            deadline: None,
            cancel: Some(Arc::new(AtomicBool::new(true))),
        };
        let stopped = map
            .path_until((0, 0), (n - 1, n - 1), false, &term)
            .unwrap();
        assert!(stopped.cells.is_none());
        assert!(stopped.reason.contains("stopped"), "{}", stopped.reason);
        assert!(stopped.expansions <= 4096, "{}", stopped.expansions);
    }

    #[test]
    fn a_huge_grid_is_refused_before_it_is_read() {
        // 40000 x 40000 cells would need about 39 GiB: refused from the shape alone
        // (the iterator is never consumed, so nothing is allocated)
        let (rows, cols) = (40_000, 40_000);
        let cells = std::iter::repeat_n(false, rows * cols);
        match GridMap::new(cells, rows, cols) {
            Err(Error::ResourceLimit { field, .. }) => assert_eq!(field, "occupancy"),
            other => panic!("expected ResourceLimit, got {other:?}"),
        }
    }

    /// Costs from a plain Dijkstra on a binary heap over the raw occupancy (8-connected,
    /// diagonal sqrt 2, no corner cutting), written apart from the lattice: the reference
    /// of the test below.
    fn reference_cost(occ: &[bool], rows: usize, cols: usize, s: usize, g: usize) -> f64 {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let mut dist = vec![f64::INFINITY; rows * cols];
        let mut heap = BinaryHeap::new();
        dist[s] = 0.0;
        heap.push((Reverse(0u64), s));
        let free = |r: i64, c: i64| {
            r >= 0
                && c >= 0
                && r < rows as i64
                && c < cols as i64
                && !occ[r as usize * cols + c as usize]
        };
        while let Some((Reverse(bits), u)) = heap.pop() {
            let d = f64::from_bits(bits);
            if d > dist[u] {
                continue;
            }
            if u == g {
                return d;
            }
            let (r, c) = ((u / cols) as i64, (u % cols) as i64);
            for (dr, dc) in [
                (0, 1),
                (1, 1),
                (1, 0),
                (1, -1),
                (0, -1),
                (-1, -1),
                (-1, 0),
                (-1, 1),
            ] {
                let (nr, nc) = (r + dr, c + dc);
                let diagonal = dr != 0 && dc != 0;
                if !free(nr, nc) || (diagonal && !(free(r + dr, c) && free(r, c + dc))) {
                    continue;
                }
                let v = nr as usize * cols + nc as usize;
                let nd = d + if diagonal {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                if nd < dist[v] {
                    dist[v] = nd;
                    heap.push((Reverse(nd.to_bits()), v));
                }
            }
        }
        f64::INFINITY
    }

    /// On rasters past the size where the searches prefetch (2^18 cells and more), A*
    /// and Dijkstra find the reference's cost, and a path of that cost made of legal moves,
    /// on degenerate layouts: a serpentine of corridors one cell wide, random blocks,
    /// diagonal walls with one-cell gaps, with start and goal on the border or in corners.
    #[test]
    fn large_rasters_agree_with_a_reference_on_degenerate_layouts() {
        let (rows, cols) = (514usize, 512usize);
        let mut rng = crate::fixtures::XorShift(0x005E_ED0F_6A1D);
        let mut layouts: Vec<Vec<bool>> = Vec::new();
        // serpentine: a wall on every other row, open at alternate ends
        layouts.push(
            (0..rows * cols)
                .map(|k| {
                    let (r, c) = (k / cols, k % cols);
                    r % 2 == 1 && if r % 4 == 1 { c != cols - 1 } else { c != 0 }
                })
                .collect(),
        );
        // random blocks at 25 %
        layouts.push((0..rows * cols).map(|_| rng.unit() < 0.25).collect());
        // diagonal walls every 7 columns with a gap of one cell
        layouts.push(
            (0..rows * cols)
                .map(|k| {
                    let (r, c) = (k / cols, k % cols);
                    (r + c) % 7 == 0 && r % 97 != 13
                })
                .collect(),
        );
        let ends = [
            ((0, 0), (rows - 1, cols - 1)),
            ((rows / 2, 0), (rows / 3, cols - 1)),
            ((0, cols / 2), (rows - 1, cols / 3)),
        ];
        let mut found = 0;
        for (li, occ) in layouts.iter_mut().enumerate() {
            for &((sr, sc), (gr, gc)) in &ends {
                occ[sr * cols + sc] = false;
                occ[gr * cols + gc] = false;
            }
            let mut map = GridMap::new(occ.iter().copied(), rows, cols).unwrap();
            for &(s, g) in &ends {
                let want = reference_cost(occ, rows, cols, s.0 * cols + s.1, g.0 * cols + g.1);
                for astar in [true, false] {
                    let got = map.path(s, g, astar).unwrap();
                    let what = format!("layout {li}, {s:?} -> {g:?}, astar {astar}");
                    if !want.is_finite() {
                        assert!(got.cells.is_none(), "{what}: a path where none exists");
                        continue;
                    }
                    assert!(
                        (got.cost - want).abs() <= 1e-9 * want,
                        "{what}: {} vs {want}",
                        got.cost
                    );
                    let cells = got.cells.expect("a path");
                    assert_eq!((cells[0], *cells.last().unwrap()), (s, g), "{what}");
                    let mut len = 0.0;
                    for w in cells.windows(2) {
                        let ((r0, c0), (r1, c1)) = (w[0], w[1]);
                        let (dr, dc) = (r1 as i64 - r0 as i64, c1 as i64 - c0 as i64);
                        assert!(
                            dr.abs() <= 1 && dc.abs() <= 1 && (dr, dc) != (0, 0),
                            "{what}"
                        );
                        assert!(!occ[r1 * cols + c1], "{what}: through a blocked cell");
                        if dr != 0 && dc != 0 {
                            assert!(
                                !occ[r0 * cols + c1] && !occ[r1 * cols + c0],
                                "{what}: corner cut"
                            );
                            len += std::f64::consts::SQRT_2;
                        } else {
                            len += 1.0;
                        }
                    }
                    assert!(
                        (len - want).abs() <= 1e-9 * want,
                        "{what}: path length {len}"
                    );
                    found += 1;
                }
            }
        }
        assert!(found >= 12, "only {found} paths");
    }
}
