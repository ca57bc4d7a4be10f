//! A prepared site: one workspace and clearance whose obstacles change by explicit
//! insertions and removals, with the planners prepared on it kept across queries.
//!
//! An [`Environment`] never changes. A site holds the current one and, per planner
//! configuration (name, parameters, structure seed), the planner prepared on it: a
//! query on an unchanged site reuses that planner's grid, roadmap or tangent lists
//! (no `prepare`, `setup_s` 0). Inserting or removing an obstacle makes a new
//! environment and a new revision; a planner kept from an older revision is prepared
//! again when it is next asked. Nothing is guessed from the obstacles' coordinates:
//! the revision says what changed. Obstacles keep a stable [`ObstacleId`] across
//! changes (their index in the environment shifts as others are removed).

use crate::crossing::BeadLeg;
use crate::env::{Environment, Obstacle};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::metrics::{self, Metrics};
use crate::path::{Element, Toolpath};
use crate::planning::{self, Params, Planner};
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
    width: f64,
    height: f64,
    clearance: f64,
    ids: Vec<ObstacleId>,
    next_id: ObstacleId,
    env: Environment,
    revision: u64,
    kept: Vec<Kept>,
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
            width,
            height,
            clearance,
            ids: (0..n).collect(),
            next_id: n,
            env,
            revision: 0,
            kept: Vec::new(),
        })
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
        let mut obstacles = self.env.obstacles().to_vec();
        obstacles.push(obstacle);
        self.rebuild(obstacles)?;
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
        let mut obstacles = self.env.obstacles().to_vec();
        let gone = obstacles.remove(i);
        self.rebuild(obstacles)?;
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

    fn rebuild(&mut self, obstacles: Vec<Obstacle>) -> Result<()> {
        self.env = Environment::new(self.width, self.height, self.clearance, obstacles)?;
        self.revision += 1;
        Ok(())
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
        let spec = planning::find(planner)?;
        let found = self
            .kept
            .iter()
            .position(|k| k.name == spec.name && k.given == params && k.seed == options.seed);
        let mut kept = match found {
            Some(i) => self.kept.remove(i),
            None => {
                let (resolved, built) = spec.instantiate(params)?;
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
        if options.avoid_beads {
            // planned around the beads: prepared last on a leg's environment, not the site's
            kept.revision = None;
        }
        // most recently used last; the oldest goes when too many are kept
        self.kept.push(kept);
        if self.kept.len() > MAX_KEPT {
            self.kept.remove(0);
        }
        Ok(plan)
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
                assert_eq!(kept.status, fresh.status, "{planner} at step {step}");
                assert_eq!(kept.toolpath, fresh.toolpath, "{planner} at step {step}");
                // asked again on the unchanged site: kept, not prepared
                let again = site
                    .plan_structure(&hexagon, planner, &[], &options)
                    .unwrap();
                assert_eq!(again.setup_s, 0.0);
                assert_eq!(again.toolpath, fresh.toolpath);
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
}
