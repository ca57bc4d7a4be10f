//! A prepared site: one workspace and clearance whose obstacles change by explicit
//! insertions and removals, with the planners prepared on it kept across queries.
//!
//! An [`Environment`] changes only by [`Environment::push`] and [`Environment::remove`], under a new id. A site
//! holds the current one and, per planner
//! configuration (name, parameters, structure seed), the planner prepared on it: a
//! query on an unchanged site reuses that planner's grid, roadmap or tangent lists
//! (no `prepare`, `setup_s` 0). Inserting an obstacle adds it to the environment in
//! place, removing one takes it out in place; either makes a new revision; a planner kept from an older revision is prepared
//! again when it is next asked. Nothing is guessed from the obstacles' coordinates:
//! the revision says what changed. Obstacles keep a stable [`ObstacleId`] across
//! changes (their index in the environment shifts as others are removed).

use crate::crossing::BeadLeg;
use crate::env::{Environment, Obstacle};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::metrics::{self, Metrics};
use crate::path::{Element, Toolpath};
use crate::planning::{self, LegPlan, Params, Planner};
use crate::structure::{self, PlanOptions, Structure, StructurePlan};

/// A stable name of an obstacle of a [`Site`], never reused.
pub type ObstacleId = u64;

/// A planner kept on a site, with what it was prepared for.
struct Kept {
    name: &'static str,
    given: Vec<(String, f64)>,
    seed: u64,
    params: Params,
    planner: Box<dyn Planner>,
    /// The site revision it was prepared on, `None` before its first `prepare`.
    revision: Option<u64>,
}

/// A prepared site (see the module docs).
pub struct Site {
    ids: Vec<ObstacleId>,
    next_id: ObstacleId,
    env: Environment,
    revision: u64,
    kept: Vec<Kept>,
    /// Planners kept with the searches they can repair ([`Site::repair_searches`]).
    repair: bool,
}

/// What [`Site::prepare_graph`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedGraph {
    /// Seconds [`Site::prepare`]'s part took (0 when the planner was ready).
    pub setup_s: f64,
    /// Seconds building the graph took.
    pub graph_s: f64,
    /// The graph's lists, tangents and bytes.
    pub size: planning::GraphSize,
}

/// The most planner configurations a site keeps (the least recently used goes).
const MAX_KEPT: usize = 8;

impl std::fmt::Debug for Site {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Site")
            .field("obstacles", &self.ids.len())
            .field("revision", &self.revision)
            .field(
                "kept",
                &self.kept.iter().map(|k| k.name).collect::<Vec<_>>(),
            )
            .finish_non_exhaustive()
    }
}

impl Site {
    /// A site with these obstacles, numbered `0..n` in order.
    ///
    /// ```
    /// use beadpath_core::env::Obstacle;
    /// use beadpath_core::geometry::Point;
    /// use beadpath_core::site::Site;
    /// let mut site = Site::new(800.0, 800.0, 20.0, vec![]).unwrap();
    /// let id = site.insert(Obstacle::Circle { center: Point::new(400.0, 400.0), radius: 30.0 }).unwrap();
    /// assert_eq!((site.revision(), site.environment().obstacles().len()), (1, 1));
    /// site.remove(id).unwrap();
    /// assert!(site.remove(id).is_err());
    /// ```
    ///
    /// # Errors
    /// As [`Environment::new`].
    pub fn new(width: f64, height: f64, clearance: f64, obstacles: Vec<Obstacle>) -> Result<Self> {
        let n = obstacles.len() as u64;
        let env = Environment::new(width, height, clearance, obstacles)?;
        Ok(Self {
            ids: (0..n).collect(),
            next_id: n,
            env,
            revision: 0,
            kept: Vec::new(),
            repair: false,
        })
    }

    /// Keep each planner with what it can repair after a change ([`Planner::update`],
    /// [`Planner::keep_searches`]: the grid planners' lattice and D* Lite searches, one
    /// per goal; `prm`'s roadmap): a re-plan after an obstacle appeared expands only
    /// what the change touches. A
    /// repaired search finds the same length as a fresh plan but may take another
    /// shortest lattice path than `plan_structure`'s search (every repaired search takes
    /// the path a fresh one of its own kind takes). Off by default: a site then plans as
    /// `plan_structure` does, path for path. Planners kept so far are dropped.
    pub fn repair_searches(&mut self, on: bool) {
        if on != self.repair {
            self.repair = on;
            self.kept.clear();
        }
    }

    /// The current environment.
    #[must_use]
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// How many times the obstacles changed since [`Site::new`].
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The ids of the current obstacles, in the environment's order.
    #[must_use]
    pub fn ids(&self) -> &[ObstacleId] {
        &self.ids
    }

    /// Index in [`Site::environment`] of the obstacle `id`, if it is on the site.
    #[must_use]
    pub fn index_of(&self, id: ObstacleId) -> Option<usize> {
        self.ids.iter().position(|&k| k == id)
    }

    /// Add an obstacle; its new id.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a malformed obstacle (the site is unchanged).
    pub fn insert(&mut self, obstacle: Obstacle) -> Result<ObstacleId> {
        let (lo, hi) = obstacle.bbox();
        // added after the others, into the index in place ([`Environment::push`])
        self.env.push(obstacle)?;
        self.changed((lo, hi), None);
        let id = self.next_id;
        self.next_id += 1;
        self.ids.push(id);
        Ok(id)
    }

    /// Take the obstacle `id` off the site; the obstacle.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when no obstacle of the site has that id.
    pub fn remove(&mut self, id: ObstacleId) -> Result<Obstacle> {
        let i = self.index_of(id).ok_or_else(|| {
            Error::invalid("obstacle id", id, "no obstacle of the site has this id")
        })?;
        // out of the index in place ([`Environment::remove`])
        let gone = self.env.remove(i)?;
        self.changed(gone.bbox(), Some((i, &gone)));
        self.ids.remove(i);
        Ok(gone)
    }

    /// The index of the first element of `path` that comes closer than the clearance
    /// to an obstacle of the site or leaves the workspace (the exact check of
    /// [`Environment::segment_clear`] and [`Environment::arc_clear`]), `None` when the
    /// whole path is clear.
    #[must_use]
    pub fn first_unclear(&self, path: &[Element]) -> Option<usize> {
        path.iter().position(|e| match e {
            Element::Line(s) => !self.env.segment_clear(s.a, s.b),
            Element::Arc(a) => !self.env.arc_clear(a),
        })
    }

    /// The points (as [`structure::leg_points`]) and the metrics (as
    /// [`metrics::leg_metrics`], the clearance measured on the site) of `path` as the
    /// leg from `start` to `goal`: the report of a leg printed in pieces.
    #[must_use]
    pub fn leg_report(
        &self,
        path: &Toolpath,
        (start, goal): (Point, Point),
        resolution: f64,
        turn_tolerance_deg: f64,
    ) -> (Vec<Point>, Metrics) {
        let points = structure::leg_points(&self.env, path, (start, goal), resolution);
        let m = metrics::leg_metrics(
            path,
            start,
            goal,
            resolution,
            Some(&self.env),
            turn_tolerance_deg,
        );
        (points, m)
    }

    /// A new revision: the environment changed within the box `(lo, hi)` (an obstacle
    /// added after the others, or `removed`: its index before and the obstacle); with
    /// [`Site::repair_searches`], each planner prepared on the last revision is
    /// updated for the new one where it can ([`Planner::update`]: the grid planners
    /// repair their lattice and searches, `prm` takes the edges that are no longer
    /// clear out of its roadmap, `tangent` its lists); the others are prepared again
    /// when next asked.
    fn changed(&mut self, (lo, hi): (Point, Point), removed: Option<(usize, &Obstacle)>) {
        let old = self.revision;
        self.revision += 1;
        if self.repair {
            for k in &mut self.kept {
                if k.revision != Some(old) {
                    continue; // prepared on an older revision: prepared again when asked
                }
                let updated = match removed {
                    Some(gone) => k.planner.update_removed(&self.env, gone, lo, hi),
                    None => k.planner.update(&self.env, lo, hi),
                };
                if updated {
                    k.revision = Some(self.revision);
                }
            }
        }
    }

    /// Plan a structure on the current site, as [`structure::plan_structure`], with
    /// a planner kept across calls: prepared only when it is new or the site changed
    /// since (then `setup_s` is the preparation time, else 0).
    ///
    /// # Errors
    /// As [`structure::plan_structure`].
    pub fn plan_structure(
        &mut self,
        structure: &Structure,
        planner: &str,
        params: &[(String, f64)],
        options: &PlanOptions,
    ) -> Result<StructurePlan> {
        self.plan_structure_among(structure, planner, params, options, &[], &[], None)
    }

    /// [`Site::plan_structure`] after the beads `earlier` were printed (named
    /// `names[j]` in messages), as [`structure::plan_legs_among`]: the rest of a
    /// structure planned from the nozzle's position (a mid-leg point) around the bead
    /// already printed. With [`PlanOptions::avoid_beads`] every leg is planned around
    /// them; the overlap check fails a leg whose bead overlaps one of them. `prefix` is
    /// the printed part of the structure's first leg when the structure begins mid-leg
    /// (its ends: the leg's start vertex and the structure's first vertex): the leg's
    /// bead is that part and its path together.
    ///
    /// # Errors
    /// As [`structure::plan_structure`].
    #[allow(clippy::too_many_arguments)]
    pub fn plan_structure_among(
        &mut self,
        structure: &Structure,
        planner: &str,
        params: &[(String, f64)],
        options: &PlanOptions,
        earlier: &[BeadLeg],
        names: &[String],
        prefix: Option<BeadLeg>,
    ) -> Result<StructurePlan> {
        structure.validate(&self.env)?;
        options.validate()?;
        let (mut kept, setup_s) = self.ready(planner, params, options)?;
        let plan = structure::plan_legs_among(
            &self.env,
            structure,
            (kept.name, kept.params.clone()),
            &mut *kept.planner,
            setup_s,
            options,
            earlier,
            names,
            prefix,
        );
        if plan.prepared_on != self.env.id() {
            // a leg planned around beads: prepared last on its environment, not the site's
            kept.revision = None;
        }
        self.put_back(kept);
        Ok(plan)
    }

    /// Prepare `planner` (with `params` and the seed of `options`) on the current
    /// revision now, as the next [`Site::query`] or plan with that configuration would,
    /// and keep it: what a site prepared beforehand holds (for `tangent` its scene of
    /// wrap discs and their bucket grid; the tangent lists are still built on demand by
    /// the queries, unless [`Site::prepare_graph`] builds them all). Returns the seconds the preparation took, 0 when the planner was
    /// ready.
    ///
    /// ```
    /// use beadpath_core::geometry::Point;
    /// use beadpath_core::site::Site;
    /// use beadpath_core::structure::PlanOptions;
    /// let mut site = Site::new(800.0, 800.0, 20.0, beadpath_core::fixtures::periodic(8, 16)).unwrap();
    /// let options = PlanOptions::default();
    /// site.prepare("tangent", &[], &options).unwrap();
    /// assert_eq!(site.prepare("tangent", &[], &options).unwrap(), 0.0);
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for an unknown planner, bad parameters or options; as
    /// [`Planner::prepare`].
    pub fn prepare(
        &mut self,
        planner: &str,
        params: &[(String, f64)],
        options: &PlanOptions,
    ) -> Result<f64> {
        options.validate()?;
        let (kept, setup_s) = self.ready(planner, params, options)?;
        self.put_back(kept);
        Ok(setup_s)
    }

    /// [`Site::prepare`], then the planner's whole graph built in advance
    /// ([`Planner::build_graph`]; `tangent`: every wrap disc's two tangent lists,
    /// complete), holding at most `max_bytes`
    /// ([`crate::planners::exact::tangent::MAX_GRAPH_BYTES`] is the usual budget): the
    /// counterpart of a navigation mesh kept for queries. A later [`Site::query`] or plan
    /// with this configuration answers as without the graph (the same status, path and
    /// length) and builds no list. The graph is that of the current revision: a change
    /// the site repairs drops the lists it reaches (the queries build them again), any
    /// other prepares the planner again without it.
    ///
    /// ```
    /// use beadpath_core::site::Site;
    /// use beadpath_core::structure::PlanOptions;
    /// let mut site = Site::new(800.0, 800.0, 20.0, beadpath_core::fixtures::periodic(8, 16)).unwrap();
    /// let built = site.prepare_graph("tangent", &[], &PlanOptions::default(), 64 << 20).unwrap();
    /// assert_eq!(built.size.lists, 2 * 8 * 16); // every disc, both senses
    /// assert!(site.prepare_graph("tangent", &[], &PlanOptions::default(), 1 << 10).is_err());
    /// assert!(site.prepare_graph("astar", &[], &PlanOptions::default(), 1 << 30).is_err());
    /// ```
    ///
    /// # Errors
    /// As [`Site::prepare`]; [`Error::InvalidInput`] for a planner without such a graph;
    /// [`Error::ResourceLimit`] when the graph would hold more than `max_bytes` (the
    /// planner stays prepared, without the graph).
    pub fn prepare_graph(
        &mut self,
        planner: &str,
        params: &[(String, f64)],
        options: &PlanOptions,
        max_bytes: usize,
    ) -> Result<PreparedGraph> {
        options.validate()?;
        let (mut kept, setup_s) = self.ready(planner, params, options)?;
        let t0 = std::time::Instant::now();
        let built = kept.planner.build_graph(&self.env, max_bytes);
        let graph_s = t0.elapsed().as_secs_f64();
        let name = kept.name;
        self.put_back(kept);
        match built? {
            Some(size) => Ok(PreparedGraph {
                setup_s,
                graph_s,
                size,
            }),
            None => Err(Error::invalid(
                "planner",
                name,
                "has no graph to build in advance (tangent has: its tangent lists)",
            )),
        }
    }

    /// One leg from `start` to `goal` with the planner kept on the site: its own query
    /// (the vertex checks, the planner, the exact check of its path, the smoothing of
    /// `options`), without the structure's metrics, machine points and bead checks that
    /// [`Site::plan_structure`] adds. The leg's seed is the one
    /// [`Site::plan_structure`] gives a structure's first leg.
    ///
    /// ```
    /// use beadpath_core::geometry::Point;
    /// use beadpath_core::planning::PlanStatus;
    /// use beadpath_core::site::Site;
    /// use beadpath_core::structure::PlanOptions;
    /// let mut site = Site::new(800.0, 800.0, 20.0, beadpath_core::fixtures::periodic(8, 16)).unwrap();
    /// let (a, b) = (Point::new(100.0, 400.0), Point::new(700.0, 400.0));
    /// let leg = site.query("tangent", &[], (a, b), &PlanOptions::default()).unwrap();
    /// assert_eq!(leg.status, PlanStatus::Exact);
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for an unknown planner, bad parameters or options, or a
    /// point outside the workspace; as [`Planner::prepare`].
    pub fn query(
        &mut self,
        planner: &str,
        params: &[(String, f64)],
        (start, goal): (Point, Point),
        options: &PlanOptions,
    ) -> Result<LegPlan> {
        Structure {
            vertices: vec![start, goal],
            closed: false,
        }
        .validate(&self.env)?;
        options.validate()?;
        let (mut kept, _) = self.ready(planner, params, options)?;
        let (plan, _) = structure::plan_leg(
            &self.env,
            (start, goal),
            planning::mix_seed(options.seed, 0),
            &mut *kept.planner,
            options,
            std::time::Instant::now(),
        );
        self.put_back(kept);
        Ok(plan)
    }

    /// The planner kept for this configuration (taken out of the site; give it back
    /// with [`Site::put_back`]), prepared on the current revision, and the seconds its
    /// preparation took now (0 when it was ready).
    fn ready(
        &mut self,
        planner: &str,
        params: &[(String, f64)],
        options: &PlanOptions,
    ) -> Result<(Kept, f64)> {
        let spec = planning::find(planner)?;
        let found = self
            .kept
            .iter()
            .position(|k| k.name == spec.name && k.given == params && k.seed == options.seed);
        let mut kept = match found {
            Some(i) => self.kept.remove(i),
            None => {
                let (resolved, mut built) = spec.instantiate(params)?;
                if self.repair {
                    built.keep_searches();
                }
                Kept {
                    name: spec.name,
                    given: params.to_vec(),
                    seed: options.seed,
                    params: resolved,
                    planner: built,
                    revision: None,
                }
            }
        };
        let setup_s = if kept.revision == Some(self.revision) {
            0.0
        } else {
            let s = structure::prepare(&self.env, &mut *kept.planner, options)?;
            kept.revision = Some(self.revision);
            s
        };
        Ok((kept, setup_s))
    }

    /// Keep `kept` as the most recently used configuration (the oldest goes when too
    /// many are kept).
    fn put_back(&mut self, kept: Kept) {
        self.kept.push(kept);
        if self.kept.len() > MAX_KEPT {
            self.kept.remove(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;
    use crate::geometry::Point;
    use crate::planning::PlanStatus;

    fn circle(x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle::Circle {
            center: Point::new(x, y),
            radius: r,
        }
    }

    /// The same plan: the same status per leg and the same path, or for a grid planner
    /// whose searches are repaired (another shortest lattice path may be taken, and
    /// then the bead check may judge it otherwise) the same length where both found one.
    fn same_plan(kept: &StructurePlan, fresh: &StructurePlan, what: &str) {
        let grid = matches!(kept.planner, "astar" | "dijkstra");
        if !grid {
            assert_eq!(kept.status, fresh.status, "{what}");
        }
        for (i, (a, b)) in kept.legs.iter().zip(&fresh.legs).enumerate() {
            if grid {
                let (x, y) = (a.plan.path.length(), b.plan.path.length());
                let both = a.plan.status == PlanStatus::Exact && b.plan.status == PlanStatus::Exact;
                assert!(
                    !both || (x - y).abs() <= 1e-9 * y.max(1.0),
                    "{what} leg {i}: {x} vs {y}"
                );
            } else {
                assert_eq!(a.plan.status, b.plan.status, "{what} leg {i}");
                assert_eq!(a.plan.path, b.plan.path, "{what} leg {i}");
            }
        }
    }

    /// After every random change (discs added and taken away across the legs), a grid
    /// planner kept on the site (its lattice repaired, its D* Lite searches kept and
    /// repaired) plans what a fresh plan on the site's environment plans: the same
    /// status and the same length on every leg, at cell centres and at another node
    /// offset, A* and Dijkstra.
    #[test]
    fn kept_grid_searches_plan_like_fresh_ones_after_random_changes() {
        let mut rng = crate::fixtures::XorShift(0x2545_F491_4F6C_DD1Du64);
        let mut u = move || rng.unit();
        let hexagon = fixtures::hexagon();
        let options = PlanOptions::default();
        for case in 0..6 {
            let obs: Vec<Obstacle> = (0..20)
                .map(|_| circle(u() * 800.0, u() * 800.0, u() * 10.0))
                .filter(|o| {
                    let e = Environment::new(800.0, 800.0, 20.0, vec![o.clone()]).unwrap();
                    hexagon.vertices.iter().all(|&v| e.point_clear(v))
                })
                .collect();
            let mut site = Site::new(800.0, 800.0, 20.0, obs).unwrap();
            site.repair_searches(true);
            let planner = if case % 2 == 0 { "astar" } else { "dijkstra" };
            let params: Vec<(String, f64)> = if case % 3 == 2 {
                vec![("node_offset_x".into(), 0.0), ("grid_size".into(), 9.0)]
            } else {
                vec![]
            };
            let mut ids: Vec<ObstacleId> = site.ids().to_vec();
            for step in 0..25 {
                let kept = site
                    .plan_structure(&hexagon, planner, &params, &options)
                    .unwrap();
                let fresh = structure::plan_structure(
                    site.environment(),
                    &hexagon,
                    planner,
                    &params,
                    &options,
                )
                .unwrap();
                same_plan(&kept, &fresh, &format!("case {case} step {step}"));
                // a fresh site that repairs: the same path, leg for leg
                let mut new =
                    Site::new(800.0, 800.0, 20.0, site.environment().obstacles().to_vec()).unwrap();
                new.repair_searches(true);
                let again = new
                    .plan_structure(&hexagon, planner, &params, &options)
                    .unwrap();
                assert_eq!(kept.toolpath, again.toolpath, "case {case} step {step}");
                if step > 0 {
                    assert_eq!(
                        kept.setup_s, 0.0,
                        "case {case} step {step}: repaired, not prepared"
                    );
                }
                if u() < 0.3 && !ids.is_empty() {
                    let k = (u() * ids.len() as f64) as usize % ids.len();
                    site.remove(ids.remove(k)).unwrap();
                } else {
                    // on a leg, or anywhere
                    let legs = hexagon.legs();
                    let (a, b) = legs[(u() * 6.0) as usize % 6];
                    let t = u();
                    let p = if u() < 0.7 {
                        a + (b - a) * t + Point::new(u() * 40.0 - 20.0, u() * 40.0 - 20.0)
                    } else {
                        Point::new(u() * 800.0, u() * 800.0)
                    };
                    let o = circle(p.x, p.y, u() * 25.0);
                    let e = Environment::new(800.0, 800.0, 20.0, vec![o.clone()]).unwrap();
                    if hexagon.vertices.iter().all(|&v| e.point_clear(v)) {
                        ids.push(site.insert(o).unwrap());
                    }
                }
            }
        }
    }

    /// The nozzle moved on along a leg and an obstacle appeared ahead: the repaired
    /// search from the new start finds what a fresh one finds (the moved start of D*
    /// Lite, with its `km`).
    #[test]
    fn a_repaired_search_from_a_moved_start_is_the_fresh_one() {
        let mut rng = crate::fixtures::XorShift(0x1234_5678_9ABC_DEF1u64);
        let mut u = move || rng.unit();
        let hexagon = fixtures::hexagon();
        let options = PlanOptions::default();
        let mut checked = 0;
        for case in 0..40 {
            let obs: Vec<Obstacle> = (0..30)
                .map(|_| circle(u() * 800.0, u() * 800.0, 0.0))
                .filter(|o| {
                    let e = Environment::new(800.0, 800.0, 20.0, vec![o.clone()]).unwrap();
                    hexagon.vertices.iter().all(|&v| e.point_clear(v))
                })
                .collect();
            let mut site = Site::new(800.0, 800.0, 20.0, obs).unwrap();
            site.repair_searches(true);
            let planner = if case % 2 == 0 { "astar" } else { "dijkstra" };
            let first = site
                .plan_structure(&hexagon, planner, &[], &options)
                .unwrap();
            let leg = &first.legs[case % 6];
            if leg.plan.status != PlanStatus::Exact {
                continue;
            }
            let pts = leg.plan.path.points(1.0);
            let b = pts[pts.len() / 5];
            let ahead = pts[pts.len() / 2];
            let o = circle(
                ahead.x + u() * 20.0 - 10.0,
                ahead.y + u() * 20.0 - 10.0,
                0.0,
            );
            let e = Environment::new(800.0, 800.0, 20.0, vec![o.clone()]).unwrap();
            if !e.point_clear(b) || !e.point_clear(leg.goal) {
                continue;
            }
            site.insert(o).unwrap();
            if !site.environment().point_clear(b) {
                continue;
            }
            let rest = Structure {
                vertices: vec![b, leg.goal],
                closed: false,
            };
            let kept = site.plan_structure(&rest, planner, &[], &options).unwrap();
            let fresh =
                structure::plan_structure(site.environment(), &rest, planner, &[], &options)
                    .unwrap();
            let mut new =
                Site::new(800.0, 800.0, 20.0, site.environment().obstacles().to_vec()).unwrap();
            new.repair_searches(true);
            let again = new.plan_structure(&rest, planner, &[], &options).unwrap();
            let why = |p: &StructurePlan| {
                format!("{:?} {}", p.legs[0].plan.status, p.legs[0].plan.reason)
            };
            assert_eq!(
                kept.status,
                fresh.status,
                "case {case}: kept {} fresh {} new {}",
                why(&kept),
                why(&fresh),
                why(&again)
            );
            same_plan(&kept, &fresh, &format!("case {case}"));
            checked += 1;
        }
        assert!(checked > 10, "{checked}");
    }

    /// `prm` on a repairing site keeps its roadmap across changes, the edges no longer
    /// clear taken out: every path it gives is clear on the current environment.
    #[test]
    fn a_kept_roadmap_loses_the_edges_an_obstacle_blocks() {
        let hexagon = fixtures::hexagon();
        let mut site = Site::new(800.0, 800.0, 20.0, vec![]).unwrap();
        site.repair_searches(true);
        let options = PlanOptions::default();
        let first = site.plan_structure(&hexagon, "prm", &[], &options).unwrap();
        assert!(first.setup_s > 0.0);
        for step in 0..8 {
            let (a, b) = hexagon.legs()[step % 6];
            let p = a + (b - a) * 0.5;
            site.insert(circle(p.x + 3.0 * step as f64, p.y, 12.0))
                .unwrap();
            let plan = site.plan_structure(&hexagon, "prm", &[], &options).unwrap();
            assert_eq!(plan.setup_s, 0.0, "step {step}: the roadmap is kept");
            for leg in plan
                .legs
                .iter()
                .filter(|l| l.plan.status == PlanStatus::Exact)
            {
                for e in &leg.plan.path.elements {
                    if let Element::Line(s) = e {
                        assert!(site.environment().segment_clear(s.a, s.b), "step {step}");
                    }
                }
            }
        }
    }

    /// Every query on a site plans like a fresh `plan_structure` on its current
    /// environment, whether the planner was kept or prepared again.
    #[test]
    fn a_site_plans_like_a_fresh_environment_after_every_change() {
        let hexagon = fixtures::hexagon();
        let mut site = Site::new(800.0, 800.0, 20.0, vec![circle(400.0, 400.0, 40.0)]).unwrap();
        let options = PlanOptions::default();
        let mut ids = Vec::new();
        for step in 0..6 {
            for planner in ["tangent", "astar", "prm"] {
                let kept = site
                    .plan_structure(&hexagon, planner, &[], &options)
                    .unwrap();
                let fresh =
                    structure::plan_structure(site.environment(), &hexagon, planner, &[], &options)
                        .unwrap();
                same_plan(&kept, &fresh, &format!("{planner} at step {step}"));
                // asked again on the unchanged site: kept, not prepared
                let again = site
                    .plan_structure(&hexagon, planner, &[], &options)
                    .unwrap();
                assert_eq!(again.setup_s, 0.0);
                same_plan(&again, &fresh, &format!("{planner} again at step {step}"));
            }
            // an obstacle appears on a leg (the third one is later taken away again)
            let x = 300.0 + 60.0 * step as f64;
            ids.push(site.insert(circle(x, 180.0 - 0.2 * x, 15.0)).unwrap());
            if step == 3 {
                site.remove(ids[2]).unwrap();
            }
        }
        assert_eq!(site.revision(), 7);
        assert_eq!(site.environment().obstacles().len(), 6);
        assert_eq!(site.index_of(ids[2]), None);
        assert_eq!(site.index_of(ids[3]), Some(3));
    }

    #[test]
    fn a_bad_obstacle_leaves_the_site_unchanged() {
        let mut site = Site::new(800.0, 800.0, 20.0, vec![]).unwrap();
        let err = site.insert(circle(10.0, 10.0, -1.0)).unwrap_err();
        assert!(
            err.to_string().contains("obstacles.circles[0].radius"),
            "{err}"
        );
        assert_eq!((site.revision(), site.ids().len()), (0, 0));
        let plan = site
            .plan_structure(
                &fixtures::open_wall(),
                "tangent",
                &[],
                &PlanOptions::default(),
            )
            .unwrap();
        assert_eq!(plan.status, PlanStatus::Exact);
    }

    /// Circles added one at a time to a repairing site (24 sites, 50 changes each, 1,200
    /// in all) keep `tangent`'s scene and the lists that have not seen them ([`Planner::update`]): every query after each change
    /// answers as a fresh site of the same obstacles (same status, same length), also
    /// when the new circle lies on the path just planned, touches another inflated
    /// obstacle exactly (gap of twice the clearance), or puts a vertex exactly at the
    /// clearance; and the kept planner is never prepared again.
    /// One site per case (40 to 1,024 obstacles), 50 legs on it, after each leg one
    /// change made by `change` (false: none this step); every query on the kept site
    /// has the status and length of a fresh site's, its path clear, and the kept
    /// planner is never prepared again.
    fn kept_tangent_like_fresh(
        seed: u64,
        mut change: impl FnMut(
            &mut Site,
            &mut crate::fixtures::SplitMix64,
            usize,
            Option<&LegPlan>,
            Point,
        ) -> bool,
    ) {
        let mut rng = crate::fixtures::SplitMix64(seed);
        let options = PlanOptions::default();
        let c = 20.0;
        for case in 0..24 {
            let side = if case % 4 == 3 { 3200.0 } else { 800.0 };
            let n = if case % 4 == 3 { 1024 } else { 40 + 10 * case };
            let obs = fixtures::random_points(n, side, side, case as u64 + 1);
            let mut site = Site::new(side, side, c, obs).unwrap();
            site.repair_searches(true);
            let clear_point = |site: &Site, rng: &mut crate::fixtures::SplitMix64| loop {
                let p = Point::new(rng.range(1.0, side - 1.0), rng.range(1.0, side - 1.0));
                if site.environment().point_clear(p) {
                    break p;
                }
            };
            let (mut a, mut b) = (clear_point(&site, &mut rng), clear_point(&site, &mut rng));
            let mut last: Option<LegPlan> = None;
            for step in 0..50 {
                // every other step the leg the other way: the goal's kept point list
                // (the race's backward search) becomes the start's
                let ends = if step % 2 == 1 { (b, a) } else { (a, b) };
                let kept = site.query("tangent", &[], ends, &options).unwrap();
                let mut fresh_site =
                    Site::new(side, side, c, site.environment().obstacles().to_vec()).unwrap();
                let fresh = fresh_site.query("tangent", &[], ends, &options).unwrap();
                let what = format!(
                    "case {case} step {step}: {} / {}",
                    kept.reason, fresh.reason
                );
                assert_eq!(kept.status, fresh.status, "{what}");
                let (x, y) = (kept.path.length(), fresh.path.length());
                assert!((x - y).abs() <= 1e-9 * y.max(1.0), "{what}: {x} vs {y}");
                for e in &kept.path.elements {
                    let clear = match e {
                        Element::Line(seg) => site.environment().segment_clear(seg.a, seg.b),
                        Element::Arc(arc) => site.environment().arc_clear(arc),
                    };
                    assert!(clear, "{what}");
                }
                if kept.status == PlanStatus::Exact {
                    last = Some(kept);
                }
                let before = site.revision();
                if !change(&mut site, &mut rng, step, last.as_ref(), a) {
                    continue;
                }
                assert_eq!(site.revision(), before + 1);
                assert!(
                    site.kept.iter().all(|k| k.revision == Some(site.revision)),
                    "{what}"
                );
                // the next leg: from a point of the path (the nozzle), or new ends
                if !site.environment().point_clear(a) || rng.unit() < 0.3 {
                    a = clear_point(&site, &mut rng);
                }
                if !site.environment().point_clear(b) || rng.unit() < 0.3 {
                    b = clear_point(&site, &mut rng);
                }
            }
        }
    }

    /// A point of `plan`'s path, picked by `rng`.
    fn on_path(plan: &LegPlan, rng: &mut crate::fixtures::SplitMix64) -> Point {
        let pts = plan.path.points(5.0);
        pts[(rng.unit() * pts.len() as f64) as usize % pts.len()]
    }

    /// Kept tangent lists after added circles (1,200 changes): on the path just
    /// planned, touching another inflated obstacle exactly (a gap of twice the
    /// clearance), exactly at the clearance from the next start, or anywhere.
    #[test]
    fn kept_tangent_lists_plan_like_fresh_ones_after_added_circles() {
        let c = 20.0;
        kept_tangent_like_fresh(0x5EED_7A46, |site, rng, step, last, a| {
            let side = site.environment().width();
            let o = match (last, step % 4) {
                (Some(p), 0) => {
                    let q = on_path(p, rng);
                    circle(q.x, q.y, rng.range(0.0, 12.0))
                }
                (_, 1) => {
                    let env = site.environment();
                    let k = (rng.unit() * env.obstacles().len() as f64) as usize;
                    match &env.obstacles()[k % env.obstacles().len()] {
                        Obstacle::Circle { center, radius } => {
                            let r = rng.range(0.0, 10.0);
                            let u = Point::from_angle(rng.range(0.0, std::f64::consts::TAU));
                            let q = *center + u * (radius + r + 2.0 * c);
                            circle(q.x, q.y, r)
                        }
                        Obstacle::Polygon(_) => circle(side / 2.0, side / 2.0, 1.0),
                    }
                }
                (_, 2) => {
                    let u = Point::from_angle(rng.range(0.0, std::f64::consts::TAU));
                    let r = rng.range(0.0, 10.0);
                    let q = a + u * (r + c);
                    circle(q.x, q.y, r)
                }
                _ => circle(
                    rng.range(0.0, side),
                    rng.range(0.0, side),
                    rng.range(0.0, 15.0),
                ),
            };
            site.insert(o).is_ok()
        });
    }

    /// Kept tangent lists after removals and added polygons (1,200 changes): the
    /// obstacle the last path wraps round taken away (the path gets shorter), any
    /// obstacle taken away, a square put on the path, a triangle with a corner exactly
    /// at the clearance from the next start, a thin long sliver (its edges sampled
    /// more sparsely than the clearance) across the path.
    #[test]
    fn kept_tangent_lists_plan_like_fresh_ones_after_removals_and_polygons() {
        let c = 20.0;
        kept_tangent_like_fresh(0x5EED_7A47, |site, rng, step, last, a| {
            let env = site.environment();
            let n = env.obstacles().len();
            let remove = |site: &mut Site, i: usize| {
                let id = site.ids()[i];
                site.remove(id).is_ok()
            };
            let poly = |v: Vec<Point>| Obstacle::Polygon(crate::geometry::Polygon::new(v));
            match (last, step % 5) {
                (Some(p), 0) => {
                    let wrapped = p.path.elements.iter().find_map(|e| {
                        match e {
                        Element::Arc(arc) => env.obstacles().iter().position(|o| {
                            matches!(o, Obstacle::Circle { center, .. } if *center == arc.center)
                        }),
                        Element::Line(_) => None,
                    }
                    });
                    match wrapped {
                        Some(i) => remove(site, i),
                        None => n > 0 && remove(site, (rng.unit() * n as f64) as usize % n),
                    }
                }
                (Some(p), 2) => {
                    let q = on_path(p, rng);
                    let h = rng.range(2.0, 15.0);
                    site.insert(poly(vec![
                        q + Point::new(-h, -h),
                        q + Point::new(h, -h),
                        q + Point::new(h, h),
                        q + Point::new(-h, h),
                    ]))
                    .is_ok()
                }
                (_, 3) => {
                    // the corner nearest `a` exactly at the clearance
                    let u = Point::from_angle(rng.range(0.0, std::f64::consts::TAU));
                    let q = a + u * c;
                    let w = Point::new(-u.y, u.x);
                    site.insert(poly(vec![
                        q,
                        q + u * 30.0 + w * 15.0,
                        q + u * 30.0 - w * 15.0,
                    ]))
                    .is_ok()
                }
                (Some(p), 4) => {
                    let q = on_path(p, rng);
                    let u = Point::from_angle(rng.range(0.0, std::f64::consts::TAU));
                    let w = Point::new(-u.y, u.x);
                    // long enough on the small sites to leave the long edges without
                    // blocking discs (past 256 samples); shorter on the large ones,
                    // where a sliver across the site makes every query prove it
                    // infeasible by exhausting the tangent graph (minutes)
                    let l = rng.range(100.0, if env.width() < 1000.0 { 3_000.0 } else { 600.0 });
                    site.insert(poly(vec![q - u * l, q + u * l, q + u * l + w * 0.5]))
                        .is_ok()
                }
                _ => n > 0 && remove(site, (rng.unit() * n as f64) as usize % n),
            }
        });
    }
}
