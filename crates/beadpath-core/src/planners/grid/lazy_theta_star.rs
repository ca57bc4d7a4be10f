//! Lazy Theta* (Nash, Koenig and Tovey 2010): Theta* that assumes line of sight from
//! a node's grandparent when the node is generated, and checks it exactly (by
//! [`crate::env::Environment::segment_clear`]) only when the node is expanded; where
//! the check fails the node takes its best expanded lattice neighbour as parent. Fewer
//! line-of-sight checks than Theta*, paths of about the same length.

use super::theta_star::AnyAnglePlanner;
use super::GRID_PARAMS;
use crate::planning::PlannerSpec;

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "lazy_theta_star",
    summary: "Lazy Theta*: any-angle grid search, line of sight checked exactly on expansion",
    complete: true,
    optimal: false,
    asymptotically_optimal: false,
    any_angle: true,
    randomized: false,
    params: &GRID_PARAMS,
    build: |p| Box::new(AnyAnglePlanner::new(p, true)),
};
