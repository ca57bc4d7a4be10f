//! Grid planners on an 8-connected lattice: the shared lattice, its exact occupancy,
//! and one best-first search that Dijkstra and A* both run.
//!
//! Nodes sit at cell centres `((i + 0.5) g, (j + 0.5) g)` by default, or at `((i + ox)
//! g, (j + oy) g)` for the node offsets `node_offset_x`, `node_offset_y` of
//! [`GRID_PARAMS`] (0 is where PythonRobotics puts them). A node is free when it is
//! clear (DESIGN section 2). An edge between neighbouring free nodes is usable exactly
//! when the straight move is clear, decided per obstacle while the obstacle's
//! footprint is stamped: no rule on top (a diagonal past a blocked orthogonal
//! neighbour is used when its segment keeps the clearance). So every move the search
//! takes is clear in continuous space, none that is clear is lost, and the vertices
//! join the lattice by exactly checked segments. Raw occupancy grids ([`GridMap`])
//! keep the MovingAI convention of no corner cutting.
//!
//! The concepts, one file each under `planners/grid/`: `lattice.rs` (nodes, masks,
//! moves), `occupancy.rs` (the lattice of an environment, [`EnvGrid`]), `search.rs` (the
//! A*/Dijkstra machinery shared by both entries, [`astar`] and [`dijkstra`]),
//! `planner.rs` ([`GridPlanner`]), `raster.rs` (raw occupancy grids, [`GridMap`]),
//! `buckets.rs`, `heuristic.rs` and `flood.rs` (A*'s open list, heuristic and goal-side
//! reachability flood), `spare.rs` (zeroed cost arrays kept on a thread between plans);
//! then one file per planner.

pub mod astar;
mod buckets;
pub mod dijkstra;
mod dstar;
mod flood;
mod heuristic;
mod landmarks;
mod lattice;
pub mod lazy_theta_star;
mod occupancy;
mod planner;
mod raster;
mod refresh;
mod search;
mod spare;
pub mod theta_star;

pub use landmarks::{Landmarks, MAX_LANDMARKS};
pub use lattice::Lattice;
#[cfg(test)]
pub(crate) use lattice::DIRS;
pub use occupancy::{EnvGrid, CELL_CENTRES};
pub use planner::{GridPlanner, ASTAR_PARAMS, GRID_PARAMS};
pub use raster::{grid_path, GridMap, GridPathResult};
pub use search::{Heuristic, SearchOutcome};

use search::{Entry, NONE};
