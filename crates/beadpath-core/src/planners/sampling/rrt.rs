//! RRT as in PythonRobotics (`RRT.planning`), the planner the paper used: goal-biased
//! random samples, the nearest tree node steered towards the sample by `expand_dis`
//! in steps of `path_resolution` (snapping to the sample when within one step), and a
//! final connection to the goal once the newest node is within `expand_dis`.
//! Corrected: every tree edge and the final connection are checked exactly by the
//! environment instead of at sampled points.
//!
//! The nearest node comes from [`NnGrid`] (exactly PythonRobotics' list scan: the
//! first node at the least distance), and distance comparisons with a radius go
//! through [`dist_at_most`] (the same answer as comparing the square root): same seed,
//! same tree, node for node.

use super::kept::{reroot, KeptTrees, Tree};
use super::nn::NnGrid;
use super::rng::{dist_at_most, Sampler};
use crate::env::Environment;
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, PlannerSpec,
};
use crate::Result;

const PARAMS: [ParamSpec; 4] = [
    ParamSpec {
        name: "expand_dis",
        default: 20.0,
        min: 1e-3,
        max: 1e6,
        integer: false,
        doc: "longest step of a new branch, mm",
    },
    ParamSpec {
        name: "path_resolution",
        default: 20.0,
        min: 1e-3,
        max: 1e6,
        integer: false,
        doc: "step within a branch, mm (the paper's path resolution)",
    },
    ParamSpec {
        name: "goal_sample_rate",
        default: 5.0,
        min: 0.0,
        max: 100.0,
        integer: true,
        doc: "percent of samples drawn at the goal",
    },
    ParamSpec {
        name: "max_iter",
        default: 500.0,
        min: 1.0,
        max: 1e8,
        integer: true,
        doc: "iterations before giving up",
    },
];

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "rrt",
    summary: "RRT with goal bias (PythonRobotics), exact edge clearance",
    complete: false,
    optimal: false,
    asymptotically_optimal: false,
    any_angle: true,
    randomized: true,
    params: &PARAMS,
    build: |p| Box::new(Rrt::new(p)),
};

/// The RRT planner.
#[derive(Clone, Debug)]
pub struct Rrt {
    expand_dis: f64,
    path_resolution: f64,
    goal_sample_rate: u64,
    max_iter: usize,
    /// The tree of the last leg (nodes, parents), kept for its allocations.
    tree: Option<Box<(NnGrid, Vec<u32>)>>,
    /// The trees kept for later queries on a prepared site ([`super::kept`]).
    kept: KeptTrees,
}

impl Rrt {
    /// From resolved parameters.
    #[must_use]
    pub fn new(p: &Params) -> Self {
        Self {
            expand_dis: p.get("expand_dis"),
            path_resolution: p.get("path_resolution"),
            goal_sample_rate: p.get("goal_sample_rate") as u64,
            max_iter: p.get_usize("max_iter"),
            tree: None,
            kept: KeptTrees::default(),
        }
    }

    /// PythonRobotics `steer`: from `from` towards `to`, at most `extend` in whole
    /// `path_resolution` steps, snapping to `to` when within one step of it.
    fn steer(&self, from: Point, to: Point, extend: f64) -> Point {
        let d = from.dist(to);
        if d == 0.0 {
            return to;
        }
        let extend = extend.min(d);
        let steps = (extend / self.path_resolution).floor();
        let p = from + (to - from) * (steps * self.path_resolution / d);
        if dist_at_most(p, to, self.path_resolution) {
            to
        } else {
            p
        }
    }
}

impl Planner for Rrt {
    fn prepare(&mut self, env: &Environment, _ctx: &LegContext) -> Result<()> {
        self.kept.prepared(env);
        Ok(())
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        let (w, h) = (env.width(), env.height());
        let mut tree = self
            .tree
            .take()
            .unwrap_or_else(|| Box::new((NnGrid::new(w, h), Vec::new())));
        tree.0.reset(w, h);
        tree.1.clear();
        // the tree kept for this goal, re-rooted at the start; else the single node
        let mut checks = 0;
        let kept = self.kept.take(env, goal).and_then(|mut trees| {
            let mut t = trees.pop()?;
            reroot(&mut t, env, start, &mut checks).map(|_| t)
        });
        let reused = kept.is_some();
        match kept {
            Some(t) => {
                for &p in &t.pts {
                    tree.0.insert(p);
                }
                tree.1.extend_from_slice(&t.parent);
            }
            None => {
                tree.0.insert(start);
                tree.1.push(u32::MAX);
            }
        }
        let (nodes, parent) = &mut *tree;
        let mut plan = self.grow(env, goal, ctx, nodes, parent, reused);
        plan.stats.collision_checks += checks;
        if self.kept.on {
            let t = Tree {
                pts: nodes.points().to_vec(),
                parent: parent.clone(),
            };
            self.kept.put(env, goal, vec![t]);
        }
        self.tree = Some(tree);
        plan
    }

    fn keep_searches(&mut self) {
        self.kept.on = true;
    }

    /// The kept trees lose the edges the change blocks (and what hangs below them).
    fn update(&mut self, env: &Environment, lo: Point, hi: Point) -> bool {
        self.kept.update(env, lo, hi);
        true
    }
}

impl Rrt {
    /// The path from the goal's side: `goal`, then node `from` and its way to the root.
    fn path_from(goal: Point, from: u32, nodes: &NnGrid, parent: &[u32]) -> Toolpath {
        let mut pts = vec![goal];
        let mut cur = from;
        while cur != u32::MAX {
            let q = nodes.point(cur);
            if pts.last() != Some(&q) {
                pts.push(q);
            }
            cur = parent[cur as usize];
        }
        pts.reverse();
        Toolpath::polyline(&pts)
    }

    /// The search of one leg from the tree holding only the start, or (`reused`) from a
    /// kept tree rooted at the start: its node nearest to the goal is first tried for
    /// the final connection.
    fn grow(
        &self,
        env: &Environment,
        goal: Point,
        ctx: &LegContext,
        nodes: &mut NnGrid,
        parent: &mut Vec<u32>,
        reused: bool,
    ) -> LegPlan {
        let mut rng = Sampler::new(ctx.seed);
        let (w, h) = (env.width(), env.height());
        let mut stats = PlanStats::default();
        // the node nearest to the goal and its squared distance (the tree's first
        // node when this starts), as `nodes.nearest(goal)` would find it
        let first = if reused {
            nodes.nearest(goal).unwrap_or(0)
        } else {
            0
        };
        let mut goal_near = (goal.dist_sq(nodes.point(first)), first);
        if reused {
            let pn = nodes.point(first);
            if dist_at_most(pn, goal, self.expand_dis)
                && self.steer(pn, goal, self.expand_dis) == goal
            {
                stats.collision_checks += 1;
                if env.segment_clear(pn, goal) {
                    stats.nodes = nodes.len() as u64;
                    return LegPlan::exact(Self::path_from(goal, first, nodes, parent), stats);
                }
            }
        }
        for it in 0..self.max_iter {
            stats.iterations = it as u64 + 1;
            if (it + 1).is_multiple_of(256) && ctx.termination.should_stop() {
                stats.nodes = nodes.len() as u64;
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    "stopped by the time limit or cancel",
                    stats,
                );
            }
            // PythonRobotics: random.randint(0, 100) > goal_sample_rate -> random sample.
            let random = rng.int_inclusive(100) > self.goal_sample_rate;
            let rnd = if random {
                stats.samples += 1;
                rng.point(w, h)
            } else {
                goal
            };
            // the first node at the least distance, as PythonRobotics' list scan (for
            // the goal, kept up to date as nodes are added)
            let near = if random {
                nodes.nearest(rnd).unwrap_or(0)
            } else {
                goal_near.1
            };
            let pn = nodes.point(near);
            let new = self.steer(pn, rnd, self.expand_dis);
            if new != pn {
                stats.collision_checks += 1;
                if env.segment_clear(pn, new) {
                    let k = nodes.insert(new);
                    parent.push(near);
                    // a later node is nearer only when strictly nearer (ties: the
                    // smallest index)
                    let d = goal.dist_sq(new);
                    if d < goal_near.0 {
                        goal_near = (d, k);
                    }
                }
            }
            let last = nodes.len() as u32 - 1;
            let pl = nodes.point(last);
            if dist_at_most(pl, goal, self.expand_dis) {
                let fin = self.steer(pl, goal, self.expand_dis);
                stats.collision_checks += 1;
                if fin == goal && env.segment_clear(pl, goal) {
                    stats.nodes = nodes.len() as u64;
                    return LegPlan::exact(Self::path_from(goal, last, nodes, parent), stats);
                }
            }
        }
        stats.nodes = nodes.len() as u64;
        LegPlan::without_path(
            PlanStatus::Failed,
            format!(
                "max_iter {} reached without reaching the goal ({} tree nodes)",
                self.max_iter,
                nodes.len()
            ),
            stats,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{kept_plans_like_fresh, xorshift_points, HEXAGON};
    use crate::planning::find;

    /// A planner that kept its tree from earlier legs plans a leg exactly as a fresh one.
    #[test]
    fn tree_kept_between_legs_changes_nothing() {
        let obs = xorshift_points(64, 800.0, 800.0, 5);
        let env = Environment::new(800.0, 800.0, 20.0, obs).unwrap();
        let hex = HEXAGON.map(|(x, y)| Point::new(x, y));
        let legs: Vec<(Point, Point, u64)> = (0..hex.len())
            .map(|k| (hex[k], hex[(k + 1) % hex.len()], 7 + k as u64))
            .filter(|&(a, b, _)| env.point_clear(a) && env.point_clear(b))
            .collect();
        let params = [("max_iter".to_string(), 2000.0)];
        let exact = kept_plans_like_fresh(find("rrt").unwrap(), &params, &env, &legs);
        assert!(exact >= 2, "most legs of the scene should be solved");
    }
}
