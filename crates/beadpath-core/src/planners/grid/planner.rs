//! The planner behind `dijkstra` and `astar`: one lattice per environment and grid size,
//! one search with or without the octile heuristic, vertices joined by checked segments
//! (the goal's connectors reused as the next leg's start).

use super::dstar::{Answer, DStar};
use super::landmarks::{Landmarks, MAX_LANDMARKS};
use super::occupancy::{Ends, EnvGrid};
use super::search::{Heuristic, SearchBuffers, BUCKETS_PER_STEP};
use crate::env::Environment;
use crate::error::Result;
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planning::{LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner};

/// The parameters shared by the grid planners: the cell side (Table 1: 12 mm) and where
/// the nodes sit in a cell. Node `(i, j)` is at `((i + node_offset_x) g, (j +
/// node_offset_y) g)`: 0.5 (the default) puts them at cell centres; 0 puts them where
/// PythonRobotics' grid planners do (`min_x + i * resolution`, with `min_x` the
/// workspace's corner, which the paper's boundary obstacles make 0).
pub const GRID_PARAMS: [ParamSpec; 3] = [
    ParamSpec {
        name: "grid_size",
        default: 12.0,
        min: 0.01,
        max: 1.0e5,
        integer: false,
        doc: "side of a grid cell, mm",
    },
    ParamSpec {
        name: "node_offset_x",
        default: 0.5,
        min: 0.0,
        max: 1.0,
        integer: false,
        doc: "x of node 0 in cells: nodes at (i + offset) grid_size; 0.5 cell centres, 0 PythonRobotics",
    },
    ParamSpec {
        name: "node_offset_y",
        default: 0.5,
        min: 0.0,
        max: 1.0,
        integer: false,
        doc: "y of node 0 in cells: nodes at (j + offset) grid_size; 0.5 cell centres, 0 PythonRobotics",
    },
];

/// A*'s parameters: [`GRID_PARAMS`] and the landmarks it keeps on its lattice.
pub const ASTAR_PARAMS: [ParamSpec; 4] = [
    GRID_PARAMS[0],
    GRID_PARAMS[1],
    GRID_PARAMS[2],
    ParamSpec {
        name: "landmarks",
        default: 0.0,
        min: 0.0,
        max: MAX_LANDMARKS as f64,
        integer: true,
        doc: "landmarks (ALT) kept on the lattice for a tighter heuristic, 4 k bytes per node; for a kept site, 0 none",
    },
];

/// The node offset (in cells) of resolved [`GRID_PARAMS`].
pub(super) fn node_offset(params: &Params) -> (f64, f64) {
    (params.get("node_offset_x"), params.get("node_offset_y"))
}

/// The planner behind `dijkstra` and `astar`: same lattice, same search, with or
/// without the octile heuristic. Both return a shortest lattice path, so equal costs.
#[derive(Debug)]
pub struct GridPlanner {
    pub(super) size: f64,
    /// Node offset in cells (see [`GRID_PARAMS`]).
    pub(super) offset: (f64, f64),
    pub(super) heuristic: Heuristic,
    pub(super) grid: Option<EnvGrid>,
    pub(super) buffers: SearchBuffers,
    /// The previous leg's goal and its connectors (see [`EnvGrid::endpoints_reusing`]).
    pub(super) last_goal: Option<(Point, Ends)>,
    /// A site's planner ([`Planner::keep_searches`]): the D* Lite searches kept per
    /// goal, most recently used last; `None` for plain searches.
    pub(super) kept: Option<Vec<DStar>>,
    /// Landmarks asked for (A*'s `landmarks` parameter; 0 for none).
    pub(super) want_landmarks: usize,
    /// The landmarks of the current lattice, once built (see [`GridPlanner::landmarks`]).
    pub(super) landmarks: Option<Landmarks>,
    /// The lattice changed since the landmarks were dropped and has answered no query
    /// since: the next query runs without them, the one after builds them again.
    pub(super) landmarks_wait: bool,
}

/// The most D* Lite searches a site's grid planner keeps (the least recently used goes).
const MAX_SEARCHES: usize = 8;

/// Lattices of more nodes than this are searched afresh even on a site (a kept search
/// costs 40 bytes a node).
const MAX_KEPT_NODES: usize = 1 << 22;

impl GridPlanner {
    /// A grid planner from resolved [`GRID_PARAMS`].
    #[must_use]
    pub fn new(params: &Params, heuristic: Heuristic) -> Self {
        Self {
            size: params.get("grid_size"),
            offset: node_offset(params),
            heuristic,
            grid: None,
            buffers: SearchBuffers::default(),
            last_goal: None,
            kept: None,
            want_landmarks: params.values().get("landmarks").map_or(0, |&k| k as usize),
            landmarks: None,
            landmarks_wait: false,
        }
    }

    /// The landmarks kept on the lattice (built when the lattice is prepared, with the
    /// `landmarks` parameter above 0; dropped on any change of the lattice and built again
    /// at the second query after it, so that a site changed between every two queries
    /// never pays for them); `None` without.
    #[must_use]
    pub fn landmarks(&self) -> Option<&Landmarks> {
        self.landmarks.as_ref()
    }

    /// Build the landmarks asked for on the current lattice, if any, and then prime the
    /// search memory ([`SearchBuffers::prime`]), so that the first query after the build
    /// costs what a later one does. The search memory is let go while the landmarks are
    /// built: the build's peak of memory stays its own.
    fn build_landmarks(&mut self) {
        self.landmarks_wait = false;
        self.landmarks = None;
        let Some(grid) = &self.grid else {
            return;
        };
        if self.want_landmarks == 0 || self.heuristic != Heuristic::Octile {
            return;
        }
        self.buffers = SearchBuffers::default();
        self.landmarks = Landmarks::build(&grid.lattice, self.want_landmarks);
        if self.landmarks.is_some() {
            self.buffers.prime(&grid.lattice);
        }
    }
}

impl Planner for GridPlanner {
    fn prepare(&mut self, env: &Environment, _ctx: &LegContext) -> Result<()> {
        self.grid = Some(EnvGrid::build_at(env, self.size, self.offset)?);
        self.last_goal = None;
        self.buffers.forget();
        if let Some(k) = &mut self.kept {
            k.clear();
        }
        self.build_landmarks();
        Ok(())
    }

    fn keep_searches(&mut self) {
        self.kept.get_or_insert_with(Vec::new);
    }

    fn update(&mut self, env: &Environment, lo: Point, hi: Point) -> bool {
        let Some(grid) = &mut self.grid else {
            return true; // nothing built yet: the next plan builds on `env`
        };
        let changed = grid.refresh(env, lo, hi);
        // an added obstacle lengthens paths, so an old field's bound could exceed the new
        // distance: the landmarks go (and come back at the second query from now)
        if self.want_landmarks > 0 {
            self.landmarks = None;
            self.landmarks_wait = true;
        }
        self.last_goal = None;
        self.buffers.forget();
        if let Some(k) = &mut self.kept {
            for d in k.iter_mut() {
                d.changed(&changed);
            }
        }
        true
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        let fresh = self.grid.is_none();
        if fresh {
            self.last_goal = None; // a grid built here: no list of another grid's
            self.buffers.forget(); // nor a search on it
        }
        if let Err(leg) = EnvGrid::ensure(&mut self.grid, env, self.size, self.offset) {
            return leg;
        }
        if self.want_landmarks > 0 && self.landmarks.is_none() {
            if self.landmarks_wait {
                self.landmarks_wait = false; // this query without, the next one builds
            } else {
                self.build_landmarks();
            }
        }
        let Some(grid) = self.grid.as_ref() else {
            return LegPlan::without_path(
                PlanStatus::Invalid,
                "grid not prepared",
                PlanStats::default(),
            );
        };
        let mut stats = PlanStats {
            nodes: (grid.lattice.nx * grid.lattice.ny) as u64,
            ..PlanStats::default()
        };
        // a start and a goal near enough to share connector candidates are joined by
        // their own connector when it is clear: the straight segment, the shortest of all
        // paths (a lattice path between them could only overshoot and come back, a
        // spike the next leg's bead would have to cross)
        if grid.windows_meet(start, goal) {
            stats.collision_checks += 1;
            if env.segment_clear(start, goal) {
                return LegPlan::exact(Toolpath::polyline(&[start, goal]), stats);
            }
        }
        let ends = grid.endpoints_reusing(env, start, goal, &mut stats, &mut self.last_goal);
        let (sources, goals) = match ends {
            Ok(ends) => ends,
            Err(leg) => return leg,
        };
        let size = self.size;
        let n = grid.lattice.nx * grid.lattice.ny;
        // with landmarks asked for, A* on them replaces the kept D* Lite searches
        let kept = self
            .kept
            .as_mut()
            .filter(|_| n <= MAX_KEPT_NODES && self.want_landmarks == 0);
        if let Some(kept) = kept {
            let found = kept
                .iter()
                .position(|d| d.goal.0 == goal && d.goal.1 == goals);
            let mut d = match found {
                Some(i) => kept.remove(i),
                None => DStar::new((goal, goals), n, grid.lattice.nx, size, grid.offset),
            };
            let mut answer = d.query(&grid.lattice, start, sources.clone(), &ctx.termination);
            if matches!(answer, Answer::NoPath(_)) && found.is_some() {
                // a repaired search that finds no path is checked by a fresh one
                d = DStar::new(d.goal.clone(), n, grid.lattice.nx, size, grid.offset);
                answer = d.query(&grid.lattice, start, sources, &ctx.termination);
            }
            kept.push(d);
            if kept.len() > MAX_SEARCHES {
                kept.remove(0);
            }
            return match answer {
                Answer::Path(nodes, expansions) => {
                    stats.expansions = expansions;
                    lattice_path(grid, start, goal, &nodes, stats)
                }
                Answer::NoPath(expansions) => {
                    stats.expansions = expansions;
                    let reason = format!(
                        "no path on the {size} mm grid (search exhausted the reachable cells)"
                    );
                    LegPlan::without_path(PlanStatus::Failed, reason, stats)
                }
                Answer::Stopped => LegPlan::without_path(
                    PlanStatus::Failed,
                    "stopped by the time limit or cancel".to_string(),
                    stats,
                ),
            };
        }
        let out = match &self.landmarks {
            Some(marks) if self.heuristic == Heuristic::Octile => {
                let to_goals = marks.to_goals(grid.lattice.octile_to(&goals, size), &goals, size);
                grid.lattice.astar_by(
                    &mut self.buffers,
                    &sources,
                    &goals,
                    size,
                    &ctx.termination,
                    BUCKETS_PER_STEP,
                    to_goals,
                )
            }
            _ => grid.lattice.search(
                &mut self.buffers,
                &sources,
                &goals,
                self.heuristic,
                size,
                &ctx.termination,
            ),
        };
        stats.expansions = out.expansions;
        let Some(nodes) = out.nodes else {
            let reason = if out.stopped {
                "stopped by the time limit or cancel".to_string()
            } else {
                format!("no path on the {size} mm grid (search exhausted the reachable cells)")
            };
            return LegPlan::without_path(PlanStatus::Failed, reason, stats);
        };
        lattice_path(grid, start, goal, &nodes, stats)
    }
}

/// The leg through the lattice `nodes` from `start` to `goal`.
fn lattice_path(
    grid: &EnvGrid,
    start: Point,
    goal: Point,
    nodes: &[u32],
    stats: PlanStats,
) -> LegPlan {
    let mut pts = Vec::with_capacity(nodes.len() + 2);
    pts.push(start);
    for &n in nodes {
        let p = grid.position(n);
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    if pts.last() != Some(&goal) {
        pts.push(goal);
    }
    LegPlan::exact(Toolpath::polyline(&pts), stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::random_circles;

    /// A* with landmarks plans every leg as plain A* does (same status, same length),
    /// on a site kept across changes too: after an obstacle is added across the path
    /// (which can make an old field's bound too large) and after one is taken away, the
    /// next queries (the first without landmarks, the second with new ones) give the
    /// fresh plan's length.
    #[test]
    fn landmarks_plan_like_plain_astar_across_changes() {
        use crate::env::Obstacle;
        let mut rng = crate::planners::sampling::rng::Sampler::new(0x1A2D);
        let mut u = move || rng.unit();
        let params = |k: f64| {
            let given = [("grid_size".into(), 6.0), ("landmarks".into(), k)];
            Params::resolve("astar", &ASTAR_PARAMS, &given).unwrap()
        };
        let ctx = LegContext::default();
        let mut rebuilt = 0;
        for case in 0..12 {
            let mut obs = random_circles(&mut u, 20 + 3 * case, 300.0, 300.0, 9.0);
            let env = Environment::new(300.0, 300.0, 6.0, obs.clone()).unwrap();
            let (a, b) = (
                Point::new(20.0, 25.0 + u() * 20.0),
                Point::new(280.0, 270.0),
            );
            if !env.point_clear(a) || !env.point_clear(b) {
                continue;
            }
            let mut alt = GridPlanner::new(&params(4.0), Heuristic::Octile);
            alt.keep_searches();
            alt.prepare(&env, &ctx).unwrap();
            assert!(alt.landmarks().is_some_and(|m| m.count() == 4));
            let same = |alt: &mut GridPlanner, env: &Environment, what: &str| {
                let mut fresh = GridPlanner::new(&params(0.0), Heuristic::Octile);
                fresh.prepare(env, &ctx).unwrap();
                let (x, y) = (alt.plan(env, a, b, &ctx), fresh.plan(env, a, b, &ctx));
                assert_eq!(x.status, y.status, "case {case} {what}");
                let (p, q) = (x.path.length(), y.path.length());
                assert!((p - q).abs() <= 1e-9 * q, "case {case} {what}: {p} vs {q}");
            };
            same(&mut alt, &env, "kept");
            // a disc across the straight line, then the first one taken away
            let t = 0.3 + 0.4 * u();
            let c = Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            let disc = Obstacle::Circle {
                center: c,
                radius: 25.0,
            };
            let (lo, hi) = disc.bbox();
            obs.push(disc);
            let added = Environment::new(300.0, 300.0, 6.0, obs.clone()).unwrap();
            if !added.point_clear(a) || !added.point_clear(b) {
                continue;
            }
            assert!(alt.update(&added, lo, hi));
            assert!(
                alt.landmarks().is_none(),
                "case {case}: kept across a change"
            );
            same(&mut alt, &added, "added, first query");
            same(&mut alt, &added, "added, second query");
            rebuilt += usize::from(alt.landmarks().is_some());
            let gone = obs.remove(0);
            let (lo, hi) = gone.bbox();
            let removed = Environment::new(300.0, 300.0, 6.0, obs).unwrap();
            assert!(alt.update(&removed, lo, hi));
            same(&mut alt, &removed, "removed");
            same(&mut alt, &removed, "removed, again");
        }
        assert!(rebuilt >= 6, "landmarks rebuilt in only {rebuilt} cases");
    }

    /// With landmarks, `prepare` leaves the search memory primed (the cost keys sized
    /// for the lattice, room in the lists), and so does the rebuild at the second query
    /// after a change; the first query after either plans what a later (warm) query
    /// plans and what a planner on fresh search memory plans: the same path, to the
    /// bit, and the same expansions.
    #[test]
    fn first_query_after_a_primed_prepare_plans_as_a_warm_one() {
        use crate::env::Obstacle;
        let mut rng = crate::planners::sampling::rng::Sampler::new(0x6F1E);
        let mut u = move || rng.unit();
        let given = [("grid_size".into(), 4.0), ("landmarks".into(), 3.0)];
        let params = Params::resolve("astar", &ASTAR_PARAMS, &given).unwrap();
        let ctx = LegContext::default();
        let mut planned = 0;
        for case in 0..8 {
            let mut obs = random_circles(&mut u, 30 + 5 * case, 400.0, 300.0, 10.0);
            let env = Environment::new(400.0, 300.0, 6.0, obs.clone()).unwrap();
            let (a, b) = (
                Point::new(15.0, 20.0 + 50.0 * u()),
                Point::new(385.0, 280.0),
            );
            if !env.point_clear(a) || !env.point_clear(b) {
                continue;
            }
            let primed_for = |p: &GridPlanner| {
                let l = &p.grid.as_ref().unwrap().lattice;
                let room = (super::super::search::PRIMED_BAND * (l.nx + l.ny)).min(l.nx * l.ny);
                p.buffers.key.len() == l.nx * l.ny && p.buffers.touched.capacity() >= room
            };
            let mut alt = GridPlanner::new(&params, Heuristic::Octile);
            alt.keep_searches();
            alt.prepare(&env, &ctx).unwrap();
            assert!(primed_for(&alt), "case {case}: not primed after prepare");
            let first = alt.plan(&env, a, b, &ctx);
            let warm = alt.plan(&env, a, b, &ctx);
            let mut unprimed = GridPlanner::new(&params, Heuristic::Octile);
            unprimed.prepare(&env, &ctx).unwrap();
            unprimed.buffers = SearchBuffers::default();
            let fresh = unprimed.plan(&env, a, b, &ctx);
            for other in [&warm, &fresh] {
                assert_eq!(first.status, other.status, "case {case}");
                assert_eq!(first.path, other.path, "case {case}");
                assert_eq!(
                    first.stats.expansions, other.stats.expansions,
                    "case {case}"
                );
            }
            planned += usize::from(first.status == PlanStatus::Exact);
            // a disc off the path's ends: the query after it runs without landmarks, the
            // one after that builds and primes them again
            let disc = Obstacle::Circle {
                center: Point::new(200.0, 150.0),
                radius: 20.0,
            };
            let (lo, hi) = disc.bbox();
            obs.push(disc);
            let changed = Environment::new(400.0, 300.0, 6.0, obs).unwrap();
            assert!(alt.update(&changed, lo, hi));
            alt.plan(&changed, a, b, &ctx);
            let rebuilt = alt.plan(&changed, a, b, &ctx);
            assert!(alt.landmarks().is_some() && primed_for(&alt), "case {case}");
            let again = alt.plan(&changed, a, b, &ctx);
            assert_eq!(rebuilt.path, again.path, "case {case}");
            assert_eq!(
                rebuilt.stats.expansions, again.stats.expansions,
                "case {case}"
            );
        }
        assert!(planned >= 5, "only {planned} cases planned");
    }

    /// A planner that reuses the previous leg's goal connectors as the next start's
    /// plans every leg of a closed structure as a fresh planner per leg does (same
    /// status and cost; for A* the same path and expansions, for Dijkstra, which also
    /// resumes the previous leg's backward search, a clear path of the same length),
    /// including legs whose vertex has no clear connector and legs planned out of order.
    #[test]
    fn reused_connectors_plan_like_fresh_ones() {
        let mut rng = crate::planners::sampling::rng::Sampler::new(11);
        let mut u = move || rng.unit();
        let params = Params::resolve("astar", &GRID_PARAMS, &[("grid_size".into(), 7.0)]).unwrap();
        for case in 0..40 {
            let obs = random_circles(&mut u, case + 5, 400.0, 400.0, 8.0);
            let env = Environment::new(400.0, 400.0, 6.0, obs).unwrap();
            let verts: Vec<Point> = (0..5)
                .map(|_| Point::new(u() * 400.0, u() * 400.0))
                .collect();
            let ctx = LegContext::default();
            for h in [Heuristic::Octile, Heuristic::None] {
                let mut reused = GridPlanner::new(&params, h);
                reused.prepare(&env, &ctx).unwrap();
                // consecutive legs, then legs out of order (starts that are not the
                // previous goal), then a leg again
                for k in [0, 1, 2, 3, 4, 2, 0, 3, 3] {
                    let (a, b) = (verts[k], verts[(k + 1) % verts.len()]);
                    let mut fresh = GridPlanner::new(&params, h);
                    fresh.prepare(&env, &ctx).unwrap();
                    let (x, y) = (reused.plan(&env, a, b, &ctx), fresh.plan(&env, a, b, &ctx));
                    assert_eq!(x.status, y.status, "case {case} leg {k}");
                    assert_eq!(x.reason, y.reason, "case {case} leg {k}");
                    if h == Heuristic::Octile {
                        assert_eq!(x.path, y.path, "case {case} leg {k}");
                        assert_eq!(
                            x.stats.expansions, y.stats.expansions,
                            "case {case} leg {k}"
                        );
                    } else {
                        let (p, q) = (&x.path, &y.path);
                        // Dijkstra resumes the previous leg's backward search on a
                        // consecutive leg: the same cost, a path through the same
                        // lattice (among equally short ones, perhaps another)
                        let (a, b) = (p.length(), q.length());
                        assert!((a - b).abs() <= 1e-9 * b, "case {case} leg {k}: {a} vs {b}");
                        for w in p.points(1.0).windows(2) {
                            assert!(env.segment_clear(w[0], w[1]), "case {case} leg {k}");
                        }
                    }
                }
            }
        }
    }
}
