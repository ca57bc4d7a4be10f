//! The whole tangent graph, built in advance: every wrap disc's two tangent lists
//! (counter-clockwise and clockwise) grown to completion in the planner's list cache,
//! the counterpart of a navigation mesh kept for queries ([`crate::site::Site::prepare_graph`]).
//!
//! A complete list holds exactly what the search would build on demand (`TanList::extend`
//! until its build state is gone), so a query on a built graph finds the same status and
//! length as one on an empty cache; it only skips the building. The tangents' segment
//! verdicts stay lazy (the search judges a tangent the first time it pops it).

use super::lists::{ListCache, TanList};
use super::scene::Scene;
use crate::env::Environment;
use crate::error::{Error, Result};
use crate::planning::GraphSize;

/// Default most bytes a built graph may hold ([`crate::site::Site::prepare_graph`]):
/// about 10 KiB per obstacle on random point fields, so 1 GiB takes some 100,000 discs.
pub const MAX_GRAPH_BYTES: usize = 1 << 30;

/// Lists built between two looks at the cache's bytes.
const BYTES_EVERY: usize = 512;

/// Build every wrap disc's two lists of `scene` to completion in `cache` (a list already
/// there is completed, one complete is left as it is): the lists, tangents and bytes
/// the cache then holds.
///
/// # Errors
/// [`Error::ResourceLimit`] once the cache holds more than `max_bytes`
/// ([`ListCache::bytes`], looked at every few hundred lists); the cache is then emptied
/// (the planner answers as before, building lists on demand).
pub(super) fn build(
    env: &Environment,
    scene: &Scene,
    cache: &mut ListCache,
    max_bytes: usize,
) -> Result<GraphSize> {
    let wraps: Vec<u32> = (0..scene.discs.len() as u32)
        .filter(|&k| scene.discs[k as usize].wraps)
        .collect();
    let total = 2 * wraps.len();
    let mut made = 0usize;
    for &k in &wraps {
        for ccw in [true, false] {
            let (li, _) = cache.list_of(scene, k, ccw);
            let (lists, cands, spans) = (&mut cache.lists, &mut cache.cands, &mut cache.spans);
            let list = &mut lists[li as usize];
            // ring after ring, as the search grows a list (the same list whenever built)
            while list.build.is_some() {
                list.extend(env, scene, cands, spans);
            }
            made += 1;
            if made.is_multiple_of(BYTES_EVERY) || made == total {
                let bytes = cache.bytes();
                if bytes > max_bytes {
                    *cache = ListCache::new(scene.discs.len());
                    return Err(Error::ResourceLimit {
                        field: "max_graph_bytes".into(),
                        value: max_bytes.to_string(),
                        needed: format!(
                            "more than {} MiB for tangent's whole graph ({bytes} B held after \
                             {made} of the {total} tangent lists of {} wrap discs)",
                            bytes >> 20,
                            wraps.len()
                        ),
                        limit: format!(
                            "{} MiB (raise max_graph_bytes, or prepare without the graph: \
                             the queries then build the lists they need)",
                            max_bytes >> 20
                        ),
                    });
                }
            }
        }
    }
    let live = |l: &&TanList| l.rings > 0;
    Ok(GraphSize {
        lists: cache.lists.iter().filter(live).count(),
        tangents: cache.lists.iter().filter(live).map(|l| l.tans.len()).sum(),
        bytes: cache.bytes(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::{SplitCheck, TangentPlanner};
    use crate::env::{Environment, Obstacle};
    use crate::fixtures::{clear_point, random_scene, split_site, SplitMix64};
    use crate::geometry::Point;
    use crate::planning::{LegContext, LegPlan, PlanStatus, Planner};

    /// Legs of `env`: random clear pairs, and pairs whose start lies exactly on an
    /// obstacle's inflated circle (at the clearance from it) where that point is clear.
    fn legs(env: &Environment, rng: &mut SplitMix64, n: usize) -> Vec<(Point, Point)> {
        let mut out = Vec::new();
        for _ in 0..n {
            if let (Some(a), Some(b)) = (clear_point(rng, env), clear_point(rng, env)) {
                out.push((a, b));
            }
        }
        let c = env.clearance();
        for o in env.obstacles().iter().take(40) {
            if let Obstacle::Circle { center, radius } = o {
                let u = Point::from_angle(rng.range(0.0, std::f64::consts::TAU));
                let on = *center + u * (radius + c);
                if let Some(b) = clear_point(rng, env) {
                    if env.point_clear(on) {
                        out.push((on, b));
                    }
                }
            }
        }
        out
    }

    /// The same status, path and length bits.
    fn same(x: &LegPlan, y: &LegPlan, what: &str) {
        assert_eq!(x.status, y.status, "{what}: {} / {}", x.reason, y.reason);
        assert_eq!(
            x.path.length().to_bits(),
            y.path.length().to_bits(),
            "{what}"
        );
        assert_eq!(x.path, y.path, "{what}");
    }

    /// Planners with the whole graph built plan every leg as fresh planners do (the
    /// lists built on demand): random scenes with circles and polygons, legs from points
    /// on an inflated circle, an enclosed vertex (the graph exhausted), a site split in
    /// two; and the graph is still whole after its queries, though far over the kept
    /// lists' budget.
    #[test]
    fn a_built_graph_plans_like_lists_built_on_demand() {
        let mut rng = SplitMix64(0x6EA9);
        let ctx = LegContext::default();
        let mut checked = (0, 0, 0);
        for case in 0..8 {
            let (w, n) = if case % 2 == 0 {
                (800.0, 120)
            } else {
                (1600.0, 700)
            };
            let c = rng.range(5.0, 20.0);
            let mut env = random_scene(&mut rng, w, n, c, case % 4 < 2);
            // an enclosed pocket: a ring of touching point obstacles around (w/2, w/2)
            let mid = Point::new(w / 2.0, w / 2.0);
            let mut obs = env.obstacles().to_vec();
            obs.retain(|o| o.bbox().0.dist(mid) > 8.0 * c);
            for k in 0..24 {
                let p = mid + Point::from_angle(std::f64::consts::TAU * k as f64 / 24.0) * 4.0 * c;
                obs.push(Obstacle::Circle {
                    center: p,
                    radius: 0.0,
                });
            }
            env = Environment::new(w, w, c, obs).unwrap();
            let mut all = legs(&env, &mut rng, 12);
            if let Some(b) = clear_point(&mut rng, &env) {
                all.push((mid, b));
                all.push((b, mid));
            }
            let mut built = TangentPlanner::new(0.0).with_split_check(SplitCheck::Off);
            built.max_kept_bytes = 256 << 10;
            built.prepare(&env, &ctx).unwrap();
            let size = built
                .build_graph(&env, super::MAX_GRAPH_BYTES)
                .unwrap()
                .unwrap();
            assert!(size.bytes > 256 << 10 && size.lists > 0, "{size:?}");
            for (i, &(a, b)) in all.iter().enumerate() {
                let mut fresh = TangentPlanner::new(0.0).with_split_check(SplitCheck::Off);
                let y = fresh.plan(&env, a, b, &ctx);
                let x = built.plan(&env, a, b, &ctx);
                same(&x, &y, &format!("case {case} leg {i} {a:?} -> {b:?}"));
                checked.0 += usize::from(x.status == PlanStatus::Exact);
                checked.1 += usize::from(x.status == PlanStatus::Infeasible);
                // still whole: every list complete, none dropped by the trim
                assert_eq!(built.lists.lists.len(), size.lists, "case {case} leg {i}");
                assert!(built.lists.lists.iter().all(|l| l.build.is_none()));
            }
            checked.2 += all.len();
        }
        let (env, a, b) = split_site(256, 1);
        let mut built = TangentPlanner::new(0.0);
        built.prepare(&env, &ctx).unwrap();
        built.build_graph(&env, super::MAX_GRAPH_BYTES).unwrap();
        let mut fresh = TangentPlanner::new(0.0);
        same(
            &built.plan(&env, a, b, &ctx),
            &fresh.plan(&env, a, b, &ctx),
            "split",
        );
        assert!(checked.0 > 50 && checked.1 >= 8, "{checked:?}");
    }

    /// Past its budget the build stops with a clear error and lets the lists go; the
    /// planner still answers.
    #[test]
    fn a_graph_over_its_budget_is_refused() {
        let mut rng = SplitMix64(3);
        let env = random_scene(&mut rng, 1600.0, 2000, 10.0, false);
        let ctx = LegContext::default();
        let mut p = TangentPlanner::new(0.0);
        p.prepare(&env, &ctx).unwrap();
        let err = p.build_graph(&env, 1 << 20).unwrap_err().to_string();
        assert!(
            err.starts_with("max_graph_bytes = 1048576 needs more than 1 MiB")
                && err.contains("over the limit of 1 MiB"),
            "{err}"
        );
        assert_eq!((p.graph_bytes, p.lists.lists.len()), (0, 0));
        let (a, b) = (
            clear_point(&mut rng, &env).unwrap(),
            clear_point(&mut rng, &env).unwrap(),
        );
        let mut fresh = TangentPlanner::new(0.0);
        same(
            &p.plan(&env, a, b, &ctx),
            &fresh.plan(&env, a, b, &ctx),
            "after",
        );
    }
}
