//! Raw occupancy rasters: a [`GridMap`] keeps the lattice of a row-major grid of
//! blocked cells for many shortest-path queries between cells ([`grid_path`] for one
//! query), the same search as the grid planners.

use super::lattice::{Lattice, NODE_BLOCKED};
use super::occupancy::{BYTES_PER_NODE, MAX_GRID_BYTES};
use super::search::{Heuristic, SearchBuffers};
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
        let mut lattice = Lattice {
            nx: cols,
            ny: rows,
            mask: occ.map(|b| if b { NODE_BLOCKED } else { 0 }).collect(),
            off: [0; 8],
        };
        lattice.finish(true); // the MovingAI rule: no corner cutting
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
        let out = self.lattice.search(
            &mut self.buffers,
            &[(s, 0.0)],
            &[(g, 0.0)],
            heuristic,
            1.0,
            term,
        );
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
}
