//! Informed RRT* (Gammell, Srinivasa & Barfoot, 2014): RRT* that, once it has a
//! solution of cost `c_best`, draws its samples uniformly from the ellipse (the 2-D
//! prolate hyperspheroid) with the leg's vertices as foci and major axis `c_best` — the
//! only points that can lie on a shorter path — and discards new nodes whose
//! cost-to-come plus straight distance to the goal cannot beat `c_best`. Stops early when
//! the chord itself is found. By default the returned path is shortcut and pulled taut
//! with exact checks (`shortcut` = 1).
//!
//! The engine is [`super::rrt_star::RrtStar`] with `informed` set.

use super::rrt_star::{star_params, RrtStar};
use crate::planning::{ParamSpec, PlannerSpec};

const PARAMS: [ParamSpec; 6] = star_params(1.0, 3000.0);

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "informed_rrt_star",
    summary: "Informed RRT* (Gammell et al.): RRT* sampling the ellipse of the best cost \
              after the first solution, then exact shortcutting; asymptotically optimal (not \
              exactly optimal), anytime, exact edge clearance",
    complete: false,
    optimal: false,
    asymptotically_optimal: true,
    any_angle: true,
    randomized: true,
    params: &PARAMS,
    build: |p| Box::new(RrtStar::new(p, true)),
};
