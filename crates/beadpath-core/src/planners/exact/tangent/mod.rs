//! `tangent`: the exact shortest clear path between two clear points.
//!
//! The free space is the workspace minus every obstacle inflated by the clearance
//! `c` (a circle of radius `r` becomes a disc of radius `r + c`; a polygon becomes its
//! Minkowski sum with a disc of radius `c`). Its boundary, where a shortest path can
//! bend, is made of circular arcs: the inflated circles, and the radius-`c` arcs
//! around the convex corners of the polygons (the straight offset edges are the
//! external bitangents of two neighbouring corner discs). So the shortest path is a
//! chain of tangent segments between those *wrap discs* and arcs along them, and it
//! is found by A* over the tangent graph with the Euclidean heuristic:
//!
//! - a state is the contact point where a tangent segment arrives on a wrap disc,
//!   with the sense of travel (counter-clockwise or clockwise) it arrives in;
//! - the successors of a state on disc `i` are the tangent segments leaving `i` in
//!   that sense, each preceded by the arc of `i` from the arrival point to the
//!   departure point; they are generated when the state is popped (lazily), from
//!   the discs near `i` only: discs are visited ring by ring in a bucket grid, and
//!   the visit stops once every ray leaving `i` is proved blocked closer than any
//!   unvisited disc (an exact bound, see `Coverage`); a ring beyond the first few is
//!   visited only where a ray in a bin still open can meet it (`Scene::ring_spans`),
//!   so a list that reaches far costs the cells along its open directions, not whole
//!   rings; the list of a (disc, sense) is kept across the legs of a structure;
//! - partial expansion: a state's list is grown only as far as the search needs.
//!   Popping a state pushes the tangents found so far and a continuation keyed by a
//!   lower bound on the cost of the rest (`TanList::bound`); popping that grows
//!   the list by one ring, past the first three in the directions of one word of 64
//!   bins only, the word whose bound is the least (`TanList::extend_toward`), so the
//!   far rings in directions away from the goal are never visited, and the search
//!   stays exactly A*;
//! - a state is not expanded when an earlier expanded state on the same disc, in the
//!   same sense, reaches its point along the disc by a clear arc at no more cost
//!   (`Search::dominated`): every successor it would push, the earlier state has
//!   pushed no dearer, so on a large site a disc is expanded about once per sense
//!   instead of once per tangent arriving on it;
//! - arcs and segments are checked exactly by the environment when their state is
//!   popped (lazy A*), so a state can be reached by a longer arc when its shorter
//!   one is blocked, which keeps overlapping discs and the workspace edge exact.
//!
//! When the search exhausts the tangent graph, no clear path exists: the leg is
//! `infeasible`, with the obstacles that enclose the vertex. With `min_radius >
//! c`, discs smaller than `min_radius` are wrapped at `min_radius`; the graph then
//! holds only paths whose arcs have radius `>= min_radius`, and exhausting it is not
//! a proof that no clear path exists, so the leg is `failed`.
//!
//! A leg whose search has grown costly (a thin obstacle splitting a large site in two:
//! both regions large) tries once the split certificate (`split.rs`): a flood on the
//! environment's surely-blocked raster that, when the vertices' regions do not meet,
//! proves the leg `infeasible` (whatever `min_radius`); else the search goes on.
//!
//! Numerics: wrap discs use radius `R (1 + 1e-12) + 1e-10` so that tangent points
//! computed by rounding stay clear; the path is longer than the true optimum by at
//! most that inflation times its total turning.

//!
//! The concepts, one file each under `planners/exact/tangent/`: `discs.rs` (the wrap
//! and blocking discs, their bucket grid, which keeps a copy of each cell's discs in
//! cell order for the ring visit), `coverage.rs` (direction bins, the blocked-ray
//! coverage and the walls), `scene.rs` (the prepared scene and its ring visit),
//! `lists.rs` (tangent lists and their cache), `graph.rs` (every list built in advance,
//! [`crate::site::Site::prepare_graph`]), `search.rs` (the A* over the tangent
//! graph), `queue.rs` (its open list, which keeps an expansion's successors in a group
//! with only the best in the heap), `split.rs` (the split certificate) and [`bitangent`] (the tangent geometry
//! of oriented circles).

pub mod bitangent;
mod coverage;
mod discs;
mod graph;
mod lists;
mod queue;
mod scene;
mod search;
mod split;

pub use discs::{wrap_radius, ABS_INFLATE, REL_INFLATE};
pub use graph::MAX_GRAPH_BYTES;

use crate::env::Environment;
use crate::geometry::Point;
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, PlannerSpec,
};
use lists::ListCache;
use scene::Scene;
use search::{Outcome, Search};

/// The parameters of `tangent`.
pub const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "min_radius",
    default: 0.0,
    min: 0.0,
    max: 1.0e5,
    integer: false,
    doc: "smallest arc radius, mm (0 = the clearance); obstacles whose inflated radius is \
          smaller are wrapped at this radius",
}];

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "tangent",
    summary: "exact shortest clear path: tangent segments and arcs on the inflated \
              obstacles, lazy A* on the tangent graph",
    complete: true,
    optimal: true,
    asymptotically_optimal: false,
    any_angle: true,
    randomized: false,
    params: &PARAMS,
    build: |p| Box::new(TangentPlanner::new(p.get("min_radius"))),
};

/// When `tangent` tries its split certificate on a leg (at most once a leg, and never
/// on a leg whose straight segment is clear).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplitCheck {
    /// Never: only exhausting the tangent graph proves a leg `infeasible`.
    Off,
    /// Once the search has reached more than a few states per wrap disc (the
    /// default): the legs the search answers fast never pay for it.
    Costly,
    /// Before the search (the tests compare it with `Off`).
    Always,
}

/// The `tangent` planner.
#[derive(Debug)]
pub struct TangentPlanner {
    min_radius: f64,
    scene: Option<Scene>,
    /// Tangent lists of `scene`, shared by the legs planned in it.
    lists: ListCache,
    /// Most bytes the kept lists may hold before a leg ([`lists::MAX_KEPT_BYTES`];
    /// lowered by tests).
    max_kept_bytes: usize,
    /// The bytes of the whole graph built on `scene` ([`Planner::build_graph`]), 0 when
    /// none: the kept lists are trimmed only past `max_kept_bytes` more than that, so the
    /// first query does not let the graph go.
    graph_bytes: usize,
    /// When a leg tries the split certificate (`split.rs`).
    split_check: SplitCheck,
    /// How many times a leg has tried it.
    split_checks: u64,
}

impl TangentPlanner {
    /// Let the scene and its lists go (the next plan prepares again).
    fn forget(&mut self) {
        self.scene = None;
        self.lists = ListCache::default();
        self.graph_bytes = 0;
    }

    /// A planner wrapping small obstacles at `min_radius` (0 = the clearance).
    #[must_use]
    pub fn new(min_radius: f64) -> Self {
        Self {
            min_radius,
            scene: None,
            lists: ListCache::default(),
            max_kept_bytes: lists::MAX_KEPT_BYTES,
            graph_bytes: 0,
            split_check: SplitCheck::Costly,
            split_checks: 0,
        }
    }

    /// The same planner with another [`SplitCheck`] (the default:
    /// [`SplitCheck::Costly`]). The certificate proves on a raster that the two vertices
    /// of a leg lie in different pieces of the free space; the leg is then `infeasible`
    /// at once. Without it, only exhausting the tangent graph proves that. The paths
    /// found and the statuses are the same whatever the setting (the certificate is
    /// sound: it never answers a leg that has a path).
    ///
    /// ```
    /// use beadpath_core::fixtures::split_site;
    /// use beadpath_core::planners::exact::tangent::{SplitCheck, TangentPlanner};
    /// use beadpath_core::planning::{LegContext, PlanStatus, Planner};
    /// let (env, a, b) = split_site(256, 1);
    /// let mut on = TangentPlanner::new(0.0);
    /// let plan = on.plan(&env, a, b, &LegContext::default());
    /// assert_eq!(plan.status, PlanStatus::Infeasible);
    /// assert_eq!(on.split_checks(), 1);
    /// let mut off = TangentPlanner::new(0.0).with_split_check(SplitCheck::Off);
    /// assert_eq!(off.plan(&env, a, b, &LegContext::default()).status, PlanStatus::Infeasible);
    /// assert_eq!(off.split_checks(), 0);
    /// ```
    #[must_use]
    pub fn with_split_check(mut self, when: SplitCheck) -> Self {
        self.split_check = when;
        self
    }

    /// How many legs planned by this planner have tried the split certificate (whether
    /// it proved anything or not).
    #[must_use]
    pub fn split_checks(&self) -> u64 {
        self.split_checks
    }

    /// A planner from resolved [`PARAMS`].
    #[must_use]
    pub fn from_params(params: &Params) -> Self {
        Self::new(params.get("min_radius"))
    }
}

fn fmt(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// States the forward search reaches before the backward one gets its turn (and 4 times
/// more each round).
const RACE_START: usize = 1024;

/// The backward search reaches this share of the forward one's states each round
/// (`cap / BACK_SHARE`): on a feasible leg its work is not used by the answer (its lists
/// are mostly those of the other senses), and an enclosed goal is still proved at about
/// `1 + BACK_SHARE` times its region's cost.
const BACK_SHARE: usize = 4;

/// The bound of the race's backward search: the forward one's.
fn search_bound(ctx: &LegContext) -> f64 {
    ctx.max_length.unwrap_or(f64::INFINITY)
}

/// `total` plus the work counters of `more`.
fn add(total: &mut crate::planning::PlanStats, more: &crate::planning::PlanStats) {
    total.expansions += more.expansions;
    total.collision_checks += more.collision_checks;
    total.nodes += more.nodes;
    total.edges += more.edges;
}

fn list(ids: &[u32]) -> String {
    const SHOWN: usize = 12;
    let mut s: Vec<String> = ids.iter().take(SHOWN).map(u32::to_string).collect();
    if ids.len() > SHOWN {
        s.push(format!("... ({} in all)", ids.len()));
    }
    s.join(", ")
}

/// The reason of an enclosed vertex `v`: the obstacles `ids` (and the workspace edge
/// when `wall`) bound its region, which `how` proved.
fn enclosed_reason(env: &Environment, v: Point, ids: &[u32], wall: bool, how: &str) -> String {
    let edge = if wall { " and the workspace edge" } else { "" };
    let what = if ids.is_empty() {
        format!("the workspace edge{}", if wall { "" } else { " (none)" })
    } else {
        format!("obstacles {}{edge}", list(ids))
    };
    format!(
        "no clear path: vertex ({}, {}) is enclosed by {what} (clearance {} mm; {how})",
        fmt(v.x),
        fmt(v.y),
        fmt(env.clearance())
    )
}

impl Planner for TangentPlanner {
    fn prepare(&mut self, env: &Environment, _ctx: &LegContext) -> crate::error::Result<()> {
        let scene = Scene::build(env, self.min_radius);
        self.lists = ListCache::new(scene.discs.len());
        self.graph_bytes = 0;
        self.scene = Some(scene);
        Ok(())
    }

    /// Every wrap disc's two tangent lists built to completion (`graph.rs`), kept with
    /// the scene: a query then only searches (and judges the segments it pops). The
    /// lists kept stay past `MAX_KEPT_BYTES` (256 MiB) while the graph is there (the trim
    /// budget is the graph's bytes plus that); a change the site repairs
    /// ([`Planner::update`]) drops the lists it reaches, which the queries build again
    /// on demand; a new `prepare` lets the graph go.
    fn build_graph(
        &mut self,
        env: &Environment,
        max_bytes: usize,
    ) -> crate::error::Result<Option<crate::planning::GraphSize>> {
        let scene = match self.scene.take() {
            Some(s) if s.env_id == env.id() => s,
            _ => {
                let s = Scene::build(env, self.min_radius);
                self.lists = ListCache::new(s.discs.len());
                s
            }
        };
        let built = graph::build(env, &scene, &mut self.lists, max_bytes);
        self.scene = Some(scene);
        self.graph_bytes = built.as_ref().map_or(0, |g| g.bytes);
        built.map(Some)
    }

    /// An obstacle added after the others ([`crate::site::Site::insert`], a circle or a
    /// polygon) joins the scene, and only the lists that have visited its bucket cells
    /// are built again (`ListCache::note_added`); any other change but a removal
    /// ([`Planner::update_removed`]) prepares the scene again.
    fn update(&mut self, env: &Environment, _lo: Point, _hi: Point) -> bool {
        let Some(scene) = self.scene.as_mut() else {
            return false;
        };
        if let Some(changed) = scene.add_last(env, self.min_radius) {
            self.lists.note_added(scene, &changed);
            true
        } else {
            self.forget();
            false
        }
    }

    /// An obstacle taken away ([`crate::site::Site::remove`]) leaves the scene (its
    /// discs out of the bucket grid, the others keeping their indices), and only the
    /// lists it could have changed are built again (`ListCache::note_removed`).
    fn update_removed(
        &mut self,
        env: &Environment,
        (index, gone): (usize, &crate::env::Obstacle),
        _lo: Point,
        _hi: Point,
    ) -> bool {
        let Some(scene) = self.scene.as_mut() else {
            return false;
        };
        if let Some(changed) = scene.remove(env, index, gone) {
            self.lists.note_removed(scene, &changed);
            true
        } else {
            self.forget();
            false
        }
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        let mut stats = PlanStats::default();
        for (name, v) in [("start", start), ("goal", goal)] {
            if !v.is_finite() || !env.point_clear(v) {
                return LegPlan::without_path(
                    PlanStatus::Infeasible,
                    format!(
                        "{name} vertex ({}, {}) is not clear (outside the workspace or within \
                         the clearance of an obstacle)",
                        fmt(v.x),
                        fmt(v.y)
                    ),
                    stats,
                )
                .with_cause(crate::planning::Cause::VertexInClearance);
            }
        }
        // the straight segment, when clear, is the shortest path: the search would pop
        // it first (its f is the least any path has) after building the start's list
        if start != goal && ctx.max_length.is_none_or(|m| start.dist(goal) <= m) {
            stats.collision_checks += 1;
            if env.segment_clear(start, goal) {
                let line = crate::path::Element::Line(crate::geometry::Segment::new(start, goal));
                return LegPlan::exact(
                    crate::path::Toolpath {
                        elements: vec![line],
                    },
                    stats,
                );
            }
        }
        let scene = match self.scene.take() {
            Some(s) if s.env_id == env.id() => s,
            _ => {
                let s = Scene::build(env, self.min_radius);
                self.lists = ListCache::new(s.discs.len());
                s
            }
        };
        // lists kept over many legs of a large site are let go past a budget
        if self
            .lists
            .trim(self.max_kept_bytes.saturating_add(self.graph_bytes))
        {
            self.graph_bytes = 0;
        }
        let mut lists = std::mem::take(&mut self.lists);
        let relaxed = self.min_radius > env.clearance();
        // The two directions race: the forward search runs up to `cap` states, then the
        // backward one up to `cap / BACK_SHARE`; a side whose region is exhausted within
        // its cap is enclosed (no path), so proving that costs about the smaller region
        // (times `1 + BACK_SHARE` for the goal's), not the larger. A
        // backward path proves that one exists: the forward search then runs to the end.
        let mut cap = RACE_START;
        let mut enclosed_goal: Option<(Vec<u32>, bool)> = None;
        // both directions resume where their last round stopped; the lists go with the
        // direction that runs
        let mut fwd = Search::new(env, &scene, std::mem::take(&mut lists), start, goal);
        fwd.max_f = ctx.max_length.unwrap_or(f64::INFINITY);
        let mut back: Option<Search> = None;
        // the split certificate, once, when the search has grown costly (states reached,
        // not expansions: a state dominated by an earlier one on its disc is reached but
        // not expanded, `Search::dominated`)
        let split_after = match self.split_check {
            SplitCheck::Always => 0,
            _ => split::SPLIT_AFTER_MIN
                .max(split::SPLIT_AFTER_PER_DISC.saturating_mul(scene.discs.len() as u64)),
        };
        let mut split_due = self.split_check != SplitCheck::Off;
        let mut proved: Option<split::Split> = None;
        let mut try_split = |spent: u64, checks: &mut u64| {
            if split_due && spent >= split_after {
                split_due = false;
                *checks += 1;
                split::prove_split(env, start, goal)
            } else {
                None
            }
        };
        if let Some(p) = try_split(0, &mut self.split_checks) {
            proved = Some(p);
        }
        let outcome = loop {
            if proved.is_some() {
                break Outcome::Capped;
            }
            fwd.max_records = cap;
            let o = fwd.run(&ctx.termination);
            if !matches!(o, Outcome::Capped) {
                break o;
            }
            let spent = fwd.stats.nodes + back.as_ref().map_or(0, |b| b.stats.nodes);
            if let Some(p) = try_split(spent, &mut self.split_checks) {
                proved = Some(p);
                break Outcome::Capped;
            }
            let b = back.get_or_insert_with(|| {
                let mut b = Search::new(env, &scene, ListCache::default(), goal, start);
                b.max_f = search_bound(ctx);
                b
            });
            b.lists = std::mem::take(&mut fwd.lists);
            b.max_records = cap / BACK_SHARE;
            let r = b.run(&ctx.termination);
            fwd.lists = std::mem::take(&mut b.lists);
            match r {
                Outcome::Capped => {
                    let spent = fwd.stats.nodes + b.stats.nodes;
                    if let Some(p) = try_split(spent, &mut self.split_checks) {
                        proved = Some(p);
                        break Outcome::Capped;
                    }
                    cap = cap.saturating_mul(4);
                }
                Outcome::Found(_) => cap = usize::MAX,
                Outcome::Longer => break Outcome::Longer,
                Outcome::Exhausted {
                    enclosing, wall, ..
                } => {
                    enclosed_goal = Some((enclosing, wall));
                    break Outcome::Exhausted {
                        enclosing: Vec::new(),
                        wall: false,
                        reached: usize::MAX,
                    };
                }
                other => break other,
            }
        };
        add(&mut stats, &fwd.stats);
        if let Some(b) = &back {
            add(&mut stats, &b.stats);
        }
        // the two points' own lists stay for the next search from either
        lists = std::mem::take(&mut fwd.lists);
        if let Some(b) = back.as_mut() {
            b.give_start(&mut lists);
        }
        fwd.give_start(&mut lists);
        drop((fwd, back));
        let plan = match outcome {
            _ if proved.is_some() => {
                let p = proved.take().expect("a proof");
                let how = format!(
                    "proved on a raster of {} x {} mm cells: the {} cells around the vertex \
                     not surely within the clearance of an obstacle do not reach the other \
                     vertex",
                    fmt(p.cell.0),
                    fmt(p.cell.1),
                    p.cells
                );
                LegPlan::without_path(
                    PlanStatus::Infeasible,
                    enclosed_reason(env, p.vertex, &p.blockers, p.wall, &how),
                    stats,
                )
            }
            Outcome::Found(path) => LegPlan::exact(path, stats),
            Outcome::Stopped => LegPlan::without_path(
                PlanStatus::Failed,
                "stopped by the time limit or cancel",
                stats,
            ),
            Outcome::Capped => unreachable!("the race runs until an answer or a split proof"),
            Outcome::Longer => LegPlan::without_path(
                PlanStatus::Failed,
                format!(
                    "no clear path of at most {} mm (the bound asked for)",
                    fmt(ctx.max_length.unwrap_or(f64::INFINITY))
                ),
                stats,
            ),
            Outcome::TooBig(bytes) => LegPlan::without_path(
                PlanStatus::Failed,
                format!(
                    "the tangent search outgrew its memory budget ({} MiB held, limit {} MiB): \
                     the scene is too dense for it; use fewer obstacles or a grid planner",
                    bytes >> 20,
                    search::MAX_SEARCH_BYTES >> 20
                ),
                stats,
            ),
            Outcome::Exhausted {
                enclosing,
                wall,
                reached,
            } => {
                // Which side is enclosed? The goal when the race said so; else search
                // back from the goal (no farther than the start's region reached) and
                // report the vertex whose reachable region is bounded by fewer obstacles.
                let (v, ids, wall) = if let Some((e2, w2)) = enclosed_goal {
                    (goal, e2, w2)
                } else {
                    let mut back =
                        Search::new(env, &scene, std::mem::take(&mut lists), goal, start);
                    back.max_records = reached;
                    let other = back.run(&ctx.termination);
                    add(&mut stats, &back.stats);
                    lists = std::mem::take(&mut back.lists);
                    back.give_start(&mut lists);
                    match other {
                        Outcome::Exhausted {
                            enclosing: e2,
                            wall: w2,
                            reached: r2,
                        } if (r2, e2.len()) < (reached, enclosing.len()) => (goal, e2, w2),
                        _ => (start, enclosing, wall),
                    }
                };
                let mut reason =
                    enclosed_reason(env, v, &ids, wall, "the tangent graph is exhausted");
                if relaxed {
                    reason.push_str(&format!(
                        "; with min_radius {} mm > clearance, this is no proof: lower \
                         min_radius to check",
                        fmt(self.min_radius)
                    ));
                    LegPlan::without_path(PlanStatus::Failed, reason, stats)
                } else {
                    LegPlan::without_path(PlanStatus::Infeasible, reason, stats)
                }
            }
        };
        self.scene = Some(scene);
        self.lists = lists;
        plan
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::paper_env;

    /// Past its budget the cache of kept lists is emptied before a leg: the legs plan
    /// the same paths as with every list kept, and the cache stays small.
    #[test]
    fn kept_lists_let_go_past_their_budget_plan_the_same() {
        let env = paper_env(256, 20.0, 3);
        let legs = [
            (100.0, 100.0, 700.0, 650.0),
            (700.0, 650.0, 120.0, 600.0),
            (120.0, 600.0, 650.0, 120.0),
        ];
        let ctx = LegContext::default();
        let mut kept = TangentPlanner::new(0.0);
        let mut small = TangentPlanner::new(0.0);
        small.max_kept_bytes = 64 << 10;
        kept.prepare(&env, &ctx).unwrap();
        small.prepare(&env, &ctx).unwrap();
        let mut checked = 0;
        for round in 0..3 {
            for &(ax, ay, bx, by) in &legs {
                let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
                if !(env.point_clear(a) && env.point_clear(b)) {
                    continue;
                }
                let (x, y) = (kept.plan(&env, a, b, &ctx), small.plan(&env, a, b, &ctx));
                assert_eq!((x.status, &x.path), (y.status, &y.path), "round {round}");
                checked += 1;
            }
            assert!(small.lists.bytes() <= kept.lists.bytes());
        }
        assert!(checked > 0);
        assert!(
            kept.lists.bytes() > 64 << 10,
            "the budget was passed: {}",
            kept.lists.bytes()
        );
    }
}
