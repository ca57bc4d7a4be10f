//! RRT-Connect (Kuffner & LaValle, 2000): two trees, one from each vertex of the leg.
//! Each iteration draws a uniform sample, EXTENDs one tree a `step` towards it and then
//! CONNECTs the other tree to the new node; the trees swap roles every iteration.
//!
//! Every edge is checked exactly by [`Environment::segment_clear`]. CONNECT first
//! asks whether the whole segment from the other tree's nearest node to the new node is
//! clear; when it is, the segment is added as nodes at most `step` apart (the tree the
//! paper's step-by-step CONNECT would build, found with one check), otherwise it
//! advances step by step until blocked. Nearest neighbours come from a bucket grid
//! ([`NnGrid`]); the two trees are kept by the planner between legs for their
//! allocations (each leg starts from the two single-node trees).

use super::kept::{self, reroot, KeptTrees};
use super::nn::NnGrid;
use super::rng::Sampler;
use super::shortcut::{shortcut_param, tighten};
use crate::env::Environment;
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, PlannerSpec,
};
use crate::Result;
use std::time::{Duration, Instant};

const PARAMS: [ParamSpec; 4] = [
    ParamSpec {
        name: "step",
        default: 20.0,
        min: 1e-3,
        max: 1e6,
        integer: false,
        doc: "longest EXTEND step, mm (the paper's expand length)",
    },
    ParamSpec {
        name: "max_iter",
        default: 10000.0,
        min: 1.0,
        max: 1e8,
        integer: true,
        doc: "iterations (samples) before giving up",
    },
    ParamSpec {
        name: "max_time",
        default: 0.0,
        min: 0.0,
        max: 1e6,
        integer: false,
        doc: "wall-time budget per leg, s (0 = none; a budget makes the result time-dependent)",
    },
    shortcut_param(
        0.0,
        "1 = shortcut and pull the found path taut with exact checks",
    ),
];

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "rrt_connect",
    summary: "bidirectional RRT-Connect (Kuffner & LaValle), exact edge clearance; fast, \
              not optimal",
    complete: false,
    optimal: false,
    asymptotically_optimal: false,
    any_angle: true,
    randomized: true,
    params: &PARAMS,
    build: |p| Box::new(RrtConnect::new(p)),
};

/// Rounds of [`tighten`] when `shortcut` is on.
pub(crate) const TIGHTEN_ROUNDS: usize = 4;

/// The RRT-Connect planner.
#[derive(Clone, Debug)]
pub struct RrtConnect {
    step: f64,
    max_iter: usize,
    max_time: f64,
    shortcut: bool,
    /// The two trees of the last leg, kept for their allocations.
    trees: Option<Box<[Tree; 2]>>,
    /// The trees kept for later queries on a prepared site ([`super::kept`]): the
    /// start's, re-rooted at the next start, and the goal's, rooted at the goal.
    kept: KeptTrees,
}

/// One tree: points in a nearest-neighbour grid and parent links.
#[derive(Clone, Debug)]
struct Tree {
    nn: NnGrid,
    parent: Vec<u32>,
}

impl Tree {
    fn new(root: Point, w: f64, h: f64) -> Self {
        let mut nn = NnGrid::new(w, h);
        nn.insert(root);
        Self {
            nn,
            parent: vec![u32::MAX],
        }
    }

    /// Back to the single node `root` (as [`Tree::new`]), keeping the allocations.
    fn reset(&mut self, root: Point, w: f64, h: f64) {
        self.nn.reset(w, h);
        self.nn.insert(root);
        self.parent.clear();
        self.parent.push(u32::MAX);
    }

    /// The kept tree `t` in this one's allocations.
    fn load(&mut self, t: &kept::Tree, w: f64, h: f64) {
        self.nn.reset(w, h);
        for &p in &t.pts {
            self.nn.insert(p);
        }
        self.parent.clear();
        self.parent.extend_from_slice(&t.parent);
    }

    /// This tree as a kept one.
    fn kept(&self) -> kept::Tree {
        kept::Tree {
            pts: self.nn.points().to_vec(),
            parent: self.parent.clone(),
        }
    }

    fn add(&mut self, p: Point, parent: u32) -> u32 {
        self.parent.push(parent);
        self.nn.insert(p)
    }

    /// Points from node `i` back to the root.
    fn to_root(&self, mut i: u32) -> Vec<Point> {
        let mut out = Vec::new();
        while i != u32::MAX {
            out.push(self.nn.point(i));
            i = self.parent[i as usize];
        }
        out
    }
}

enum Grow {
    Trapped,
    Advanced(u32),
    Reached(u32),
}

impl RrtConnect {
    /// From resolved parameters.
    #[must_use]
    pub fn new(p: &Params) -> Self {
        Self {
            step: p.get("step"),
            max_iter: p.get_usize("max_iter"),
            max_time: p.get("max_time"),
            shortcut: p.get("shortcut") != 0.0,
            trees: None,
            kept: KeptTrees::default(),
        }
    }

    fn steer(&self, from: Point, to: Point) -> Point {
        let d = from.dist(to);
        if d <= self.step {
            to
        } else {
            from + (to - from) * (self.step / d)
        }
    }

    fn extend(&self, env: &Environment, t: &mut Tree, q: Point, stats: &mut PlanStats) -> Grow {
        let Some(near) = t.nn.nearest(q) else {
            return Grow::Trapped;
        };
        let p = t.nn.point(near);
        if p == q {
            return Grow::Trapped;
        }
        let x = self.steer(p, q);
        stats.collision_checks += 1;
        if !env.segment_clear(p, x) {
            return Grow::Trapped;
        }
        let i = t.add(x, near);
        if x == q {
            Grow::Reached(i)
        } else {
            Grow::Advanced(i)
        }
    }

    fn connect(&self, env: &Environment, t: &mut Tree, q: Point, stats: &mut PlanStats) -> Grow {
        let Some(near) = t.nn.nearest(q) else {
            return Grow::Trapped;
        };
        let p = t.nn.point(near);
        stats.collision_checks += 1;
        if env.segment_clear(p, q) {
            let d = p.dist(q);
            let k = (d / self.step).ceil().max(1.0);
            let mut cur = near;
            let mut i = 1.0;
            while i < k {
                cur = t.add(p + (q - p) * (i / k), cur);
                i += 1.0;
            }
            return Grow::Reached(t.add(q, cur));
        }
        let mut cur = near;
        let mut last = Grow::Trapped;
        loop {
            let from = t.nn.point(cur);
            let x = self.steer(from, q);
            stats.collision_checks += 1;
            if x == from || !env.segment_clear(from, x) {
                return last;
            }
            cur = t.add(x, cur);
            if x == q {
                return Grow::Reached(cur);
            }
            last = Grow::Advanced(cur);
        }
    }
}

impl Planner for RrtConnect {
    fn prepare(&mut self, env: &Environment, _ctx: &LegContext) -> Result<()> {
        self.kept.prepared(env);
        Ok(())
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        let (w, h) = (env.width(), env.height());
        let mut trees = match self.trees.take() {
            Some(mut t) => {
                t[0].reset(start, w, h);
                t[1].reset(goal, w, h);
                t
            }
            None => Box::new([Tree::new(start, w, h), Tree::new(goal, w, h)]),
        };
        // the trees kept for this goal: the start's re-rooted at the start
        let mut checks = 0;
        if let Some(mut kept) = self.kept.take(env, goal) {
            if kept.len() == 2 && reroot(&mut kept[0], env, start, &mut checks).is_some() {
                trees[0].load(&kept[0], w, h);
                trees[1].load(&kept[1], w, h);
            }
        }
        let mut plan = self.grow(env, &mut trees, ctx);
        plan.stats.collision_checks += checks;
        if self.kept.on {
            self.kept
                .put(env, goal, vec![trees[0].kept(), trees[1].kept()]);
        }
        self.trees = Some(trees);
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

impl RrtConnect {
    /// The search of one leg from the two single-node trees (start, goal).
    fn grow(&self, env: &Environment, trees: &mut [Tree; 2], ctx: &LegContext) -> LegPlan {
        let t0 = Instant::now();
        let deadline = (self.max_time > 0.0).then(|| t0 + Duration::from_secs_f64(self.max_time));
        let mut rng = Sampler::new(ctx.seed);
        let (w, h) = (env.width(), env.height());
        let mut stats = PlanStats::default();
        let nodes = |t: &[Tree; 2]| (t[0].nn.len() + t[1].nn.len()) as u64;
        for it in 0..self.max_iter {
            stats.iterations = it as u64 + 1;
            if (it + 1).is_multiple_of(32)
                && (ctx.termination.should_stop() || deadline.is_some_and(|d| Instant::now() >= d))
            {
                stats.nodes = nodes(trees);
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    format!(
                        "stopped by the time limit or cancel after {} iterations ({} tree nodes); \
                         allow more time",
                        it,
                        nodes(trees)
                    ),
                    stats,
                );
            }
            stats.samples += 1;
            let q = rng.point(w, h);
            let a = it % 2;
            let (ta, tb) = if a == 0 {
                let (x, y) = trees.split_at_mut(1);
                (&mut x[0], &mut y[0])
            } else {
                let (x, y) = trees.split_at_mut(1);
                (&mut y[0], &mut x[0])
            };
            let new = match self.extend(env, ta, q, &mut stats) {
                Grow::Trapped => continue,
                Grow::Advanced(i) | Grow::Reached(i) => i,
            };
            let qn = ta.nn.point(new);
            if let Grow::Reached(j) = self.connect(env, tb, qn, &mut stats) {
                // ta: root .. qn ; tb: qn .. root (qn twice, drop one)
                let mut from_a = ta.to_root(new);
                from_a.reverse();
                let from_b = tb.to_root(j);
                let mut pts = Vec::with_capacity(from_a.len() + from_b.len());
                if a == 0 {
                    pts.extend_from_slice(&from_a);
                    pts.extend_from_slice(&from_b[1..]);
                } else {
                    let mut b = from_b;
                    b.reverse();
                    let mut aa = from_a;
                    aa.reverse();
                    pts.extend_from_slice(&b);
                    pts.extend_from_slice(&aa[1..]);
                }
                stats.nodes = nodes(trees);
                if self.shortcut {
                    pts = tighten(env, &pts, TIGHTEN_ROUNDS, &mut stats, &ctx.termination);
                }
                return LegPlan::exact(Toolpath::polyline(&pts), stats);
            }
        }
        stats.nodes = nodes(trees);
        LegPlan::without_path(
            PlanStatus::Failed,
            format!(
                "max_iter {} reached without connecting the two trees ({} tree nodes); raise \
                 max_iter, or the vertices may be walled in (try the tangent planner for a proof)",
                self.max_iter,
                nodes(trees)
            ),
            stats,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{kept_plans_like_fresh, xorshift_points};
    use crate::planning::find;

    /// A planner that kept its trees from earlier legs plans a leg exactly as a fresh one.
    #[test]
    fn trees_kept_between_legs_change_nothing() {
        let obs = xorshift_points(120, 800.0, 800.0, 11);
        let env = Environment::new(800.0, 800.0, 20.0, obs).unwrap();
        let legs = [
            (Point::new(100.0, 100.0), Point::new(700.0, 700.0)),
            (Point::new(700.0, 480.0), Point::new(100.0, 319.0)),
            (Point::new(480.0, 700.0), Point::new(619.0, 180.0)),
        ];
        let clear: Vec<(Point, Point, u64)> = legs
            .iter()
            .filter(|(a, b)| env.point_clear(*a) && env.point_clear(*b))
            .enumerate()
            .map(|(k, &(a, b))| (a, b, 40 + k as u64))
            .collect();
        assert!(
            clear.len() >= 2,
            "the scene should leave most vertices clear"
        );
        kept_plans_like_fresh(find("rrt_connect").unwrap(), &[], &env, &clear);
    }
}
