//! The split certificate: a proof that the two vertices of a leg lie in different
//! pieces of the free space, found on the environment's surely-blocked raster
//! ([`Environment::blocked_raster`]) instead of by exhausting the tangent graph.
//!
//! A clear path only passes through cells that are not surely blocked, and two cells it
//! visits one after the other share a side or a corner (the cells are closed
//! rectangles tiling the workspace; two of them meet exactly when they are
//! 8-neighbours). So when an 8-connected flood over the unblocked cells from the
//! start's cell never reaches the goal's cell, no clear path exists, whatever the
//! search has done. Two floods race, one from each vertex, a cell at a time: the
//! first whose region is exhausted proves it, and that vertex is the enclosed one (its
//! side is the smaller). When the floods meet, nothing is proved.
//!
//! The planner runs it once per leg, and only after its search has spent more than
//! [`SPLIT_AFTER_PER_DISC`] expansions per wrap disc (at least [`SPLIT_AFTER_MIN`]): the
//! legs that the search answers fast never pay for it.

use crate::env::{BlockedRaster, Environment};
use crate::geometry::Point;

/// Expansions per wrap disc of the scene after which the certificate is tried.
pub(super) const SPLIT_AFTER_PER_DISC: u64 = 4;

/// Fewest expansions after which the certificate is tried.
pub(super) const SPLIT_AFTER_MIN: u64 = 2048;

/// Side of the raster's cells, as a share of the clearance (coarser on a huge site,
/// see [`crate::env::MAX_CELLS`]).
pub(super) const CELL_PER_CLEARANCE: f64 = 0.5;

/// A proof that no clear path joins the two vertices.
#[derive(Clone, Debug)]
pub(super) struct Split {
    /// The vertex whose region was exhausted.
    pub(super) vertex: Point,
    /// The obstacles blocking the cells that bound its region, the most cells first
    /// (then by index).
    pub(super) blockers: Vec<u32>,
    /// True when the region reaches the workspace edge.
    pub(super) wall: bool,
    /// The cells of the region.
    pub(super) cells: usize,
    /// The raster's cell width and height (mm).
    pub(super) cell: (f64, f64),
}

const FREE: u8 = 0;
const BLOCKED: u8 = 1;
/// `SIDE + k`: reached by the flood from vertex `k` (0 the start, 1 the goal).
const SIDE: u8 = 2;
/// A blocked cell already counted on the boundary.
const COUNTED: u8 = 4;

/// The flood from one vertex: its cells in the order reached (the queue is the tail
/// from `head` on).
struct Flood {
    cells: Vec<u32>,
    head: usize,
}

/// Try to prove that `start` and `goal` (both clear) are disconnected in `env`.
pub(super) fn prove_split(env: &Environment, start: Point, goal: Point) -> Option<Split> {
    let raster = env.blocked_raster(CELL_PER_CLEARANCE * env.clearance());
    let (nx, ny) = (raster.columns(), raster.rows());
    let mut state: Vec<u8> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| if raster.is_blocked(i, j) { BLOCKED } else { FREE })
        .collect();
    let id = |(i, j): (usize, usize)| (j * nx + i) as u32;
    let (s, g) = (id(raster.cell_of(start)), id(raster.cell_of(goal)));
    if s == g || state[s as usize] == BLOCKED || state[g as usize] == BLOCKED {
        // the same cell, or (cannot happen for clear vertices) a vertex's cell blocked
        return None;
    }
    state[s as usize] = SIDE;
    state[g as usize] = SIDE + 1;
    let mut floods = [
        Flood {
            cells: vec![s],
            head: 0,
        },
        Flood {
            cells: vec![g],
            head: 0,
        },
    ];
    loop {
        for k in 0..2 {
            let f = &mut floods[k];
            let Some(&c) = f.cells.get(f.head) else {
                // exhausted: no cell of this side's region borders the other's
                return Some(report(env, &raster, &mut state, &f.cells, [start, goal][k]));
            };
            f.head += 1;
            let (i, j) = ((c as usize) % nx, (c as usize) / nx);
            for (ni, nj) in neighbours((i, j), (nx, ny)) {
                let n = nj * nx + ni;
                match state[n] {
                    FREE => {
                        state[n] = SIDE + k as u8;
                        f.cells.push(n as u32);
                    }
                    v if v == SIDE + 1 - k as u8 => return None, // the floods met
                    _ => {}
                }
            }
        }
    }
}

/// The 8-neighbours of cell `(i, j)` of an `nx x ny` raster.
fn neighbours(
    (i, j): (usize, usize),
    (nx, ny): (usize, usize),
) -> impl Iterator<Item = (usize, usize)> {
    let (i0, i1) = (i.saturating_sub(1), (i + 1).min(nx - 1));
    let (j0, j1) = (j.saturating_sub(1), (j + 1).min(ny - 1));
    (j0..=j1)
        .flat_map(move |nj| (i0..=i1).map(move |ni| (ni, nj)))
        .filter(move |&n| n != (i, j))
}

/// The proof for the region `cells` of `vertex`: the obstacles of the blocked cells
/// next to it, and whether it reaches the workspace edge.
fn report(
    env: &Environment,
    raster: &BlockedRaster,
    state: &mut [u8],
    cells: &[u32],
    vertex: Point,
) -> Split {
    let (nx, ny) = (raster.columns(), raster.rows());
    let mut wall = false;
    let mut count: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    for &c in cells {
        let (i, j) = ((c as usize) % nx, (c as usize) / nx);
        wall |= i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
        for (ni, nj) in neighbours((i, j), (nx, ny)) {
            let n = nj * nx + ni;
            if state[n] == BLOCKED {
                state[n] = COUNTED;
                if let Some(o) = env.cell_blocker(raster, (ni, nj)) {
                    *count.entry(o as u32).or_default() += 1;
                }
            }
        }
    }
    let mut blockers: Vec<(usize, u32)> = count.into_iter().map(|(o, n)| (n, o)).collect();
    blockers.sort_unstable_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    Split {
        vertex,
        blockers: blockers.into_iter().map(|(_, o)| o).collect(),
        wall,
        cells: cells.len(),
        cell: raster.cell_size(),
    }
}
