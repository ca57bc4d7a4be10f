//! A* on the 8-connected lattice with the admissible, consistent octile heuristic
//! (PythonRobotics `AStarPlanner`, corrected as for Dijkstra). Same cost as Dijkstra.

use super::{GridPlanner, Heuristic, ASTAR_PARAMS};
use crate::planning::PlannerSpec;

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "astar",
    summary: "A* on an 8-connected grid with the octile heuristic, exact edge clearance",
    complete: true,
    optimal: true,
    asymptotically_optimal: false,
    any_angle: false,
    randomized: false,
    params: &ASTAR_PARAMS,
    build: |p| Box::new(GridPlanner::new(p, Heuristic::Octile)),
};
