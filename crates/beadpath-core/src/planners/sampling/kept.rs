//! Trees a tree planner (`rrt`, `rrt_connect`) keeps across the queries of a prepared
//! site (issue 17, part 2; [`crate::planning::Planner::keep_searches`]).
//!
//! After each leg the planner keeps its tree, by the leg's goal, for the environment it
//! grew it on. When the site changes ([`crate::planning::Planner::update`]) every node
//! whose edge to its parent is no longer clear goes, with the subtree below it (an
//! obstacle taken away leaves every edge clear); a later query to the same goal starts
//! from what is left, re-rooted at its start ([`reroot`]: the start joined to the
//! nearest node it sees, and the parent links on the way to the old root reversed), and
//! grows it as a fresh search would grow a single node. Every edge of a kept tree was
//! checked exactly on the environment it is kept for, so a path through it is as clear
//! as a fresh one. Without `keep_searches` (a plain `plan`) nothing is kept and every
//! leg starts from a single node, as before.

use crate::env::Environment;
use crate::geometry::Point;

/// Most trees kept (one per goal; the oldest goes first).
const MAX_TREES: usize = 32;

/// Most nodes of a kept tree: a larger one is dropped (the next query starts afresh).
pub(crate) const MAX_KEPT_NODES: usize = 50_000;

/// How many of the nodes nearest to a new start [`reroot`] tries to join it to.
const JOIN_TRIES: usize = 8;

/// A tree: its points and parent links (`u32::MAX` at the root).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Tree {
    pub pts: Vec<Point>,
    pub parent: Vec<u32>,
}

/// One kept tree: the goal of the leg it grew for, the environment it is valid on
/// ([`Environment::id`]) and the tree (or the planner's trees, for RRT-Connect).
#[derive(Clone, Debug)]
struct Kept {
    goal: Point,
    env: u64,
    trees: Vec<Tree>,
}

/// The trees a planner keeps (see the module docs).
#[derive(Clone, Debug, Default)]
pub(crate) struct KeptTrees {
    /// True once the planner was told to keep them.
    pub on: bool,
    /// The environment the planner was last prepared on.
    prepared_on: u64,
    kept: Vec<Kept>,
}

impl KeptTrees {
    /// The planner was prepared on `env`: trees kept for another environment go.
    pub fn prepared(&mut self, env: &Environment) {
        self.prepared_on = env.id();
        self.kept.retain(|k| k.env == env.id());
    }

    /// The trees kept for a leg to `goal` on `env` (taken out), if any.
    pub fn take(&mut self, env: &Environment, goal: Point) -> Option<Vec<Tree>> {
        if !self.on {
            return None;
        }
        let i = self
            .kept
            .iter()
            .position(|k| k.goal == goal && k.env == env.id())?;
        Some(self.kept.remove(i).trees)
    }

    /// Keep `trees`, grown for a leg to `goal` on `env` (when keeping, and not too large).
    pub fn put(&mut self, env: &Environment, goal: Point, trees: Vec<Tree>) {
        if !self.on || trees.iter().map(|t| t.pts.len()).sum::<usize>() > MAX_KEPT_NODES {
            return;
        }
        self.kept.retain(|k| k.goal != goal);
        self.kept.push(Kept {
            goal,
            env: env.id(),
            trees,
        });
        if self.kept.len() > MAX_TREES {
            self.kept.remove(0);
        }
    }

    /// The site is now `env`, the environment prepared before but for obstacles within
    /// the box `(lo, hi)`: the trees kept for that environment lose the edges no longer
    /// clear (and what hangs below them) and are kept for `env`; others go.
    pub fn update(&mut self, env: &Environment, lo: Point, hi: Point) {
        let old = self.prepared_on;
        self.kept.retain(|k| k.env == old);
        for k in &mut self.kept {
            for t in &mut k.trees {
                prune(t, env, lo, hi);
            }
            k.env = env.id();
        }
        self.prepared_on = env.id();
    }
}

/// `t` without the nodes whose edge to their parent is no longer clear on `env` (only
/// edges within the clearance of the box `(lo, hi)` can be) and the subtrees below
/// them; the order of the nodes left is kept.
pub(crate) fn prune(t: &mut Tree, env: &Environment, lo: Point, hi: Point) {
    let c = env.clearance();
    let (lo, hi) = (
        Point::new(lo.x - c, lo.y - c),
        Point::new(hi.x + c, hi.y + c),
    );
    let near = |a: Point, b: Point| {
        a.x.min(b.x) <= hi.x && a.x.max(b.x) >= lo.x && a.y.min(b.y) <= hi.y && a.y.max(b.y) >= lo.y
    };
    let n = t.pts.len();
    // 0 unknown, 1 alive, 2 gone
    let mut state = vec![0u8; n];
    for (i, &p) in t.parent.iter().enumerate() {
        if p != u32::MAX
            && near(t.pts[i], t.pts[p as usize])
            && !env.segment_clear(t.pts[i], t.pts[p as usize])
        {
            state[i] = 2;
        }
    }
    let mut chain = Vec::new();
    for i in 0..n {
        // walk up to a node whose fate is known (the root is alive)
        let mut cur = i;
        while state[cur] == 0 {
            chain.push(cur);
            match t.parent[cur] {
                u32::MAX => {
                    state[cur] = 1;
                    chain.pop();
                    break;
                }
                p => cur = p as usize,
            }
        }
        let fate = state[cur];
        for &j in &chain {
            state[j] = fate;
        }
        chain.clear();
    }
    if state.iter().all(|&s| s == 1) {
        return;
    }
    let mut index = vec![u32::MAX; n];
    let mut k = 0u32;
    for (slot, _) in index.iter_mut().zip(&state).filter(|(_, &s)| s == 1) {
        *slot = k;
        k += 1;
    }
    let mut pts = Vec::with_capacity(k as usize);
    let mut parent = Vec::with_capacity(k as usize);
    for ((&p, &up), _) in t
        .pts
        .iter()
        .zip(&t.parent)
        .zip(&state)
        .filter(|(_, &s)| s == 1)
    {
        pts.push(p);
        parent.push(match up {
            u32::MAX => u32::MAX,
            up => index[up as usize],
        });
    }
    *t = Tree { pts, parent };
}

/// `t` rooted at `start`: `start` itself when it is a node, else `start` added (the
/// last node) and joined to the nearest of the [`JOIN_TRIES`] nodes nearest to it that
/// it sees (the first at the least distance); the parent links from that node to the
/// old root are reversed. The new root's index, or `None` when `start` sees none of
/// them (the tree is then left as it was). `checks` counts the exact checks.
pub(crate) fn reroot(
    t: &mut Tree,
    env: &Environment,
    start: Point,
    checks: &mut u64,
) -> Option<u32> {
    let at = match t.pts.iter().position(|&p| p == start) {
        Some(i) => i as u32,
        None => {
            let key = |i: u32| (start.dist_sq(t.pts[i as usize]), i);
            let by = |a: &u32, b: &u32| {
                let (x, y) = (key(*a), key(*b));
                x.0.total_cmp(&y.0).then(x.1.cmp(&y.1))
            };
            let mut order: Vec<u32> = (0..t.pts.len() as u32).collect();
            if order.len() > JOIN_TRIES {
                order.select_nth_unstable_by(JOIN_TRIES - 1, by);
                order.truncate(JOIN_TRIES);
            }
            order.sort_by(by);
            let join = order.into_iter().find(|&i| {
                *checks += 1;
                env.segment_clear(start, t.pts[i as usize])
            })?;
            let k = t.pts.len() as u32;
            t.pts.push(start);
            t.parent.push(u32::MAX);
            flip_to(t, join);
            t.parent[join as usize] = k;
            return Some(k);
        }
    };
    flip_to(t, at);
    Some(at)
}

/// Make node `i` the root: the links on its way to the root reversed.
fn flip_to(t: &mut Tree, i: u32) {
    let mut prev = u32::MAX;
    let mut cur = i;
    while cur != u32::MAX {
        let next = t.parent[cur as usize];
        t.parent[cur as usize] = prev;
        prev = cur;
        cur = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Obstacle;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// A chain 0 - 1 - 2 - 3 along y = 100 with a branch 4 off node 1.
    fn chain() -> Tree {
        Tree {
            pts: vec![
                p(100.0, 100.0),
                p(200.0, 100.0),
                p(300.0, 100.0),
                p(400.0, 100.0),
                p(200.0, 200.0),
            ],
            parent: vec![u32::MAX, 0, 1, 2, 1],
        }
    }

    use crate::fixtures::xorshift_points;
    use crate::path::Element;
    use crate::planning::{find, LegContext, PlanStatus, Termination};

    fn ctx(seed: u64) -> LegContext {
        LegContext {
            seed,
            termination: Termination::default(),
            max_length: None,
        }
    }

    /// Every segment of an exact path is clear on `env` (checked exactly) and the path
    /// runs from `a` to `b`.
    fn clear_between(env: &Environment, path: &crate::path::Toolpath, a: Point, b: Point) {
        assert_eq!((path.start(), path.end()), (Some(a), Some(b)));
        for e in &path.elements {
            let Element::Line(s) = e else {
                panic!("a tree's path is a polyline")
            };
            assert!(env.segment_clear(s.a, s.b), "{s:?} is not clear");
        }
    }

    /// The point of the polyline `path` at the fraction `f` of its length.
    fn along(path: &crate::path::Toolpath, f: f64) -> Point {
        let mut left = f * path.length();
        for e in &path.elements {
            let Element::Line(s) = e else {
                panic!("a tree's path is a polyline")
            };
            let len = s.a.dist(s.b);
            if left <= len {
                return s.a + (s.b - s.a) * (left / len);
            }
            left -= len;
        }
        path.end().expect("a path")
    }

    /// One online re-plan on a planner that keeps its trees: plan `a -> goal`, then an
    /// obstacle put down across that path, then from a point of the path (the nozzle
    /// moved on) to the same goal. The second plan, the nozzle and the new site.
    fn replan(name: &str, keep: bool) -> (crate::planning::LegPlan, Point, Environment) {
        let mut obs = xorshift_points(48, 800.0, 800.0, 9);
        let env0 = Environment::new(800.0, 800.0, 20.0, obs.clone()).unwrap();
        let (a, goal) = (Point::new(60.0, 60.0), Point::new(740.0, 740.0));
        assert!(env0.point_clear(a) && env0.point_clear(goal));
        let params = [("max_iter".to_string(), 20_000.0)];
        let (_, mut p) = find(name).unwrap().instantiate(&params).unwrap();
        if keep {
            p.keep_searches();
        }
        p.prepare(&env0, &ctx(1)).unwrap();
        let first = p.plan(&env0, a, goal, &ctx(5));
        assert_eq!(first.status, PlanStatus::Exact, "{name}: {}", first.reason);
        // the nozzle is a quarter of the way along; a disc lands on the path ahead
        let nozzle = along(&first.path, 0.25);
        let ahead = along(&first.path, 0.5);
        let disc = Obstacle::Circle {
            center: ahead,
            radius: 30.0,
        };
        let (lo, hi) = disc.bbox();
        obs.push(disc);
        let env1 = Environment::new(800.0, 800.0, 20.0, obs).unwrap();
        assert!(env1.point_clear(nozzle), "the nozzle stays clear");
        if !p.update(&env1, lo, hi) {
            p.prepare(&env1, &ctx(1)).unwrap();
        }
        (p.plan(&env1, nozzle, goal, &ctx(6)), nozzle, env1)
    }

    /// RRT and RRT-Connect re-planned with the kept tree: clear (every segment checked
    /// exactly on the new site), from the nozzle to the goal, and the same for the same
    /// seed and history; a fresh search (nothing kept) is clear too.
    #[test]
    fn a_replan_on_the_kept_tree_is_clear_and_repeatable() {
        let goal = Point::new(740.0, 740.0);
        for name in ["rrt", "rrt_connect"] {
            let (kept, nozzle, env) = replan(name, true);
            assert_eq!(kept.status, PlanStatus::Exact, "{name}: {}", kept.reason);
            clear_between(&env, &kept.path, nozzle, goal);
            let (again, _, _) = replan(name, true);
            assert_eq!(again.path, kept.path, "{name}: same seed, same path");
            assert_eq!(again.stats, kept.stats);
            let (fresh, fresh_nozzle, fresh_env) = replan(name, false);
            assert_eq!(fresh.status, PlanStatus::Exact);
            clear_between(&fresh_env, &fresh.path, fresh_nozzle, goal);
        }
    }

    #[test]
    fn an_obstacle_on_an_edge_takes_its_subtree() {
        let disc = Obstacle::Circle {
            center: p(250.0, 100.0),
            radius: 5.0,
        };
        let env = Environment::new(800.0, 800.0, 10.0, vec![disc]).unwrap();
        let mut t = chain();
        prune(&mut t, &env, p(245.0, 95.0), p(255.0, 105.0));
        assert_eq!(
            t.pts,
            vec![p(100.0, 100.0), p(200.0, 100.0), p(200.0, 200.0)]
        );
        assert_eq!(t.parent, vec![u32::MAX, 0, 1]);
        // nothing in the way: nothing goes
        let open = Environment::new(800.0, 800.0, 10.0, vec![]).unwrap();
        let mut t = chain();
        prune(&mut t, &open, p(0.0, 0.0), p(800.0, 800.0));
        assert_eq!(t, chain());
    }

    #[test]
    fn rerooting_reverses_the_way_to_the_old_root() {
        let env = Environment::new(800.0, 800.0, 10.0, vec![]).unwrap();
        let mut checks = 0;
        // at a node
        let mut t = chain();
        assert_eq!(reroot(&mut t, &env, p(300.0, 100.0), &mut checks), Some(2));
        assert_eq!(t.parent, vec![1, 2, u32::MAX, 2, 1]);
        // between nodes: joined to the nearest (node 3 at 40 mm)
        let mut t = chain();
        let k = reroot(&mut t, &env, p(360.0, 100.0), &mut checks).unwrap();
        assert_eq!((k, t.pts[k as usize]), (5, p(360.0, 100.0)));
        assert_eq!(t.parent, vec![1, 2, 3, 5, 1, u32::MAX]);
        // every node reaches the new root
        for i in 0..t.pts.len() {
            let mut cur = i as u32;
            let mut steps = 0;
            while t.parent[cur as usize] != u32::MAX {
                cur = t.parent[cur as usize];
                steps += 1;
                assert!(steps <= t.pts.len());
            }
            assert_eq!(cur, k);
        }
        // a start that sees none of the nearest nodes: the tree is left as it was
        let wall = Obstacle::Circle {
            center: p(100.0, 400.0),
            radius: 200.0,
        };
        let env = Environment::new(800.0, 800.0, 10.0, vec![wall]).unwrap();
        let mut t = Tree {
            pts: vec![p(100.0, 100.0)],
            parent: vec![u32::MAX],
        };
        assert_eq!(reroot(&mut t, &env, p(100.0, 700.0), &mut checks), None);
        assert_eq!(t.pts.len(), 1);
    }
}
