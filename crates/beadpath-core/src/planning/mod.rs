//! What every planner shares: the [`Planner`] trait, statuses and results, parameters
//! and capabilities as data, termination, and the one registry.

mod options;
mod params;
mod registry;

pub use options::{
    option_spec, option_specs, OptionDefault, OptionSpec, ResolvedOptions, StructureOptions,
    FILLET_RADIUS, PAPER_BEAD_WIDTH, RESOLUTION, TIME_LIMIT, TURN_TOLERANCE,
};
pub use params::{ParamSpec, Params};
pub use registry::{find, registry, PlannerSpec};

use crate::env::Environment;
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planners::grid::{GridMap, GridPathResult};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Outcome of planning one leg (DESIGN section 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlanStatus {
    /// A clear path was found.
    Exact,
    /// Proved that no clear path exists.
    Infeasible,
    /// The planner gave up (iterations, time, resolution) without a proof.
    Failed,
    /// The input could not be planned.
    Invalid,
}

impl PlanStatus {
    /// The status word used in files and in Python.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Infeasible => "infeasible",
            Self::Failed => "failed",
            Self::Invalid => "invalid",
        }
    }
}

/// Counters a planner reports about its work.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanStats {
    /// Search nodes expanded (grid and graph planners).
    pub expansions: u64,
    /// Random samples drawn (sampling planners).
    pub samples: u64,
    /// Iterations run (sampling planners).
    pub iterations: u64,
    /// Vertices of the tree or roadmap (sampling planners), or grid cells.
    pub nodes: u64,
    /// Edges of the roadmap.
    pub edges: u64,
    /// Exact segment / arc clearance queries made.
    pub collision_checks: u64,
}

/// The size of a planner's graph built in advance ([`Planner::build_graph`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GraphSize {
    /// Lists (or nodes) built.
    pub lists: usize,
    /// Edges they hold (`tangent`: tangent segments, before their clearance check).
    pub tangents: usize,
    /// About the bytes the planner keeps for them.
    pub bytes: usize,
}

/// Machine-readable cause of a leg without a path (the `reason` says it for people).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Cause {
    /// The leg has a path.
    #[default]
    None,
    /// A vertex lies within an obstacle's clearance or outside the workspace (proof).
    VertexInClearance,
    /// The free space holding one vertex does not reach the other (proof).
    Enclosed,
    /// The planner gave up: iterations, samples, time, or its resolution.
    GaveUp,
    /// The planner's path failed the structure's exact re-check (a bug).
    InternalCheck,
    /// The leg's bead crosses or overlaps bead printed elsewhere in the structure
    /// (centre lines closer than the bead width outside the joint zones; see
    /// [`crate::crossing`]).
    SelfCrossing,
}

impl Cause {
    /// The cause word used in files and in Python (empty for [`Cause::None`]).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::None => "",
            Self::VertexInClearance => "vertex_in_clearance",
            Self::Enclosed => "enclosed",
            Self::GaveUp => "gave_up",
            Self::InternalCheck => "internal_check",
            Self::SelfCrossing => "self_crossing",
        }
    }
}

/// The result of planning one leg.
#[derive(Clone, Debug)]
pub struct LegPlan {
    /// Status of the leg.
    pub status: PlanStatus,
    /// Why there is no path (empty for `Exact`).
    pub reason: String,
    /// The same, as a [`Cause`].
    pub cause: Cause,
    /// The path, empty unless `Exact`.
    pub path: Toolpath,
    /// Work counters.
    pub stats: PlanStats,
}

impl LegPlan {
    /// A successful plan.
    #[must_use]
    pub fn exact(path: Toolpath, stats: PlanStats) -> Self {
        Self {
            status: PlanStatus::Exact,
            reason: String::new(),
            cause: Cause::None,
            path,
            stats,
        }
    }

    /// A leg without a path, with its status and reason. The cause is
    /// [`Cause::Enclosed`] for `Infeasible` and [`Cause::GaveUp`] otherwise; use
    /// [`LegPlan::with_cause`] to say otherwise.
    #[must_use]
    pub fn without_path(status: PlanStatus, reason: impl Into<String>, stats: PlanStats) -> Self {
        let cause = if status == PlanStatus::Infeasible {
            Cause::Enclosed
        } else {
            Cause::GaveUp
        };
        Self {
            status,
            reason: reason.into(),
            cause,
            path: Toolpath::default(),
            stats,
        }
    }

    /// The same plan with another cause.
    #[must_use]
    pub fn with_cause(mut self, cause: Cause) -> Self {
        self.cause = cause;
        self
    }
}

/// When a planner must stop: a deadline and a shared cancel flag.
#[derive(Clone, Debug, Default)]
pub struct Termination {
    /// Stop after this instant.
    pub deadline: Option<Instant>,
    /// Stop when this flag is raised (for example by Ctrl-C).
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Termination {
    /// True when the planner should stop now.
    #[must_use]
    pub fn should_stop(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
            || self
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// Per-leg inputs besides the geometry.
#[derive(Clone, Debug, Default)]
pub struct LegContext {
    /// Seed for this leg (derived from the structure seed and the leg index).
    pub seed: u64,
    /// When to give up.
    pub termination: Termination,
    /// For an optimal planner that can prove it (`tangent`): look for paths no longer
    /// than this (mm) only, and answer `Failed` with [`Cause::GaveUp`] when none is;
    /// `None` for no bound.
    pub max_length: Option<f64>,
}

/// A planner: one `plan` call per leg between two clear points of one environment.
///
/// [`Planner::prepare`] is called once per structure before the legs, with the
/// structure seed (grid planners build their grid there, PRM its roadmap), and
/// [`Planner::plan`] once per leg, with the leg's seed.
pub trait Planner: Send {
    /// Build what the planner reuses across the legs of one environment.
    ///
    /// # Errors
    /// [`crate::Error::ResourceLimit`] when the work would not fit.
    fn prepare(&mut self, _env: &Environment, _ctx: &LegContext) -> Result<()> {
        Ok(())
    }

    /// Plan one leg from `start` to `goal`, both already known to be clear. A returned
    /// `Exact` path starts exactly at `start`, ends exactly at `goal` and is clear.
    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan;

    /// Build, after [`Planner::prepare`] on `env`, the whole graph the queries would
    /// otherwise build on demand (`tangent`: every wrap disc's tangent lists), holding at
    /// most `max_bytes`: its size, or `None` for a planner without such a graph (the
    /// default). The answers are the same; only the queries' work changes.
    ///
    /// # Errors
    /// [`crate::Error::ResourceLimit`] past `max_bytes` (what was built is let go).
    fn build_graph(&mut self, _env: &Environment, _max_bytes: usize) -> Result<Option<GraphSize>> {
        Ok(None)
    }

    /// Keep what lets later queries repair cheaply after the environment changed (the
    /// planners of a [`crate::site::Site`]); a planner without such state ignores it.
    fn keep_searches(&mut self) {}

    /// Make what the planner prepared that of `env`, the environment it was prepared on
    /// but for obstacles within the box `(lo, hi)` (added or taken away): true when it
    /// did (it now plans on `env` as if prepared on it), false when it must be prepared
    /// again (the default).
    fn update(&mut self, _env: &Environment, _lo: Point, _hi: Point) -> bool {
        false
    }

    /// [`Planner::update`] for the change that took obstacle `index` (`gone`, within the
    /// box `(lo, hi)`) away from the environment it was prepared on (the later obstacles
    /// moved down by one): a planner that needs to know which one overrides it; the
    /// default is [`Planner::update`].
    fn update_removed(
        &mut self,
        env: &Environment,
        (_index, _gone): (usize, &crate::env::Obstacle),
        lo: Point,
        hi: Point,
    ) -> bool {
        self.update(env, lo, hi)
    }
}

/// `SplitMix64` step: mixes a seed with a stream index into a new seed.
#[must_use]
pub fn mix_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The searches a raw occupancy grid query runs, by name.
const GRID_SEARCHES: [(&str, bool); 2] = [("astar", true), ("dijkstra", false)];

/// One query on a raw occupancy grid, with the planner by name (`astar` or `dijkstra`)
/// and the cells as a caller gives them (signed: a negative cell is outside the grid).
///
/// ```
/// use beadpath_core::planners::grid::GridMap;
/// use beadpath_core::planning::grid_query;
/// let mut map = GridMap::new([false; 9].into_iter(), 3, 3).unwrap();
/// assert_eq!(grid_query(&mut map, (0, 0), (2, 2), "dijkstra").unwrap().expansions > 0, true);
/// assert!(grid_query(&mut map, (-1, 0), (2, 2), "astar").is_err());
/// assert!(grid_query(&mut map, (0, 0), (2, 2), "rrt").is_err());
/// ```
///
/// # Errors
/// [`Error::UnknownPlanner`] for another name; [`Error::InvalidInput`] naming `start` or
/// `goal` outside the grid.
pub fn grid_query(
    map: &mut GridMap,
    start: (i64, i64),
    goal: (i64, i64),
    planner: &str,
) -> Result<GridPathResult> {
    grid_query_until(map, start, goal, planner, &Termination::default())
}

/// As [`grid_query`], the search stopping when `term` says so (see
/// [`GridMap::path_until`]).
///
/// # Errors
/// As [`grid_query`].
pub fn grid_query_until(
    map: &mut GridMap,
    start: (i64, i64),
    goal: (i64, i64),
    planner: &str,
    term: &Termination,
) -> Result<GridPathResult> {
    let astar = GRID_SEARCHES
        .iter()
        .find(|(name, _)| *name == planner)
        .map(|&(_, astar)| astar)
        .ok_or_else(|| Error::UnknownPlanner {
            name: planner.to_string(),
            known: GRID_SEARCHES.map(|(name, _)| name).join(", "),
            scope: Some("grid_path"),
        })?;
    let (rows, cols) = (map.rows(), map.cols());
    let cell = |name: &str, (r, c): (i64, i64)| match (usize::try_from(r), usize::try_from(c)) {
        (Ok(r), Ok(c)) => Ok((r, c)),
        _ => Err(Error::invalid(
            name,
            format!("({r}, {c})"),
            format!("outside the {rows} x {cols} grid"),
        )),
    };
    let (s, g) = (cell("start", start)?, cell("goal", goal)?);
    map.path_until(s, g, astar, term)
}
