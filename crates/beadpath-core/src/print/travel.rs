//! Travels: the moves without printing between strokes, planned like legs with the
//! exact `tangent` planner (shortest, or a proof that none exists), around the
//! obstacles of the layer and the beads printed before in it, or lifted over the beads.
//!
//! The nozzle keeps the travel clearance `c_t` from the obstacles and from the edge of
//! every wet bead (its centre line swept by half its width), except within
//! `w / 2 + c_t` of the travel's ends (the nozzle leaves the bead it ends and reaches
//! the one it starts; [`crate::beads::travel_bead_obstacles`]). A lifted travel rises by
//! the print's lift height and avoids only the obstacles.

use crate::beads::travel_bead_obstacles;
use crate::crossing::{self, BeadLeg};
use crate::discretize;
use crate::env::Environment;
use crate::error::Result;
use crate::geometry::Point;
use crate::path::Toolpath;
use crate::planning::{self, LegPlan, PlanStats, PlanStatus, Planner};
use crate::structure::{plan_leg, prepare, PlanOptions};
use std::time::Instant;

/// When a travel lifts over the wet beads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lift {
    /// Never: a travel with no way round the beads has no path.
    Never,
    /// When no travel on the layer keeps its clearance from the beads.
    WhenNeeded,
    /// Every travel between strokes of a layer.
    Always,
}

/// A planned travel.
#[derive(Clone, Debug)]
pub struct TravelPlan {
    /// Where it starts (the end of a stroke).
    pub start: Point,
    /// Where it ends (the start of the next stroke).
    pub goal: Point,
    /// The planner's answer: status, reason, cause and the exact path.
    pub plan: LegPlan,
    /// True when the nozzle lifts for it.
    pub lift: bool,
    /// The path as points that keep the clearance (arcs discretised), empty without one.
    pub points: Vec<Point>,
}

impl TravelPlan {
    /// The path's length (mm), 0 without one.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.plan.path.length()
    }
}

/// The radius (mm) of the zone around a travel's end `p` within which the wet `beads`
/// are not obstacles: `r = w / 2 + c` (`w` the widest bead, `c` the travel clearance)
/// where at most one bead ends at `p`; where several do (a corner, a junction), `r /
/// sin(t / 2)` for the narrowest angle `t` between them, so a travel leaving along the
/// middle of that angle keeps its clearance past the zone (at most
/// [`crossing::MAX_ZONE`] bead widths).
#[must_use]
pub fn end_zone(beads: &[BeadLeg], p: Point, c: f64) -> f64 {
    let widest = beads.iter().map(|b| b.width).fold(0.0, f64::max);
    let r = 0.5 * widest + c;
    let mut headings: Vec<f64> = beads
        .iter()
        .filter_map(|b| {
            if b.ends.0 == p {
                crossing::away(b.path, true)
            } else if b.ends.1 == p {
                crossing::away(b.path, false)
            } else {
                None
            }
        })
        .map(|h| h.rem_euclid(std::f64::consts::TAU))
        .collect();
    let grow = |x: f64| x * (1.0 + 1e-9) + 1e-9;
    if headings.len() < 2 {
        return grow(r);
    }
    headings.sort_by(f64::total_cmp);
    let n = headings.len();
    let narrowest = (0..n)
        .map(|k| {
            let next = if k + 1 < n {
                headings[k + 1]
            } else {
                headings[0] + std::f64::consts::TAU
            };
            next - headings[k]
        })
        .fold(std::f64::consts::PI, f64::min);
    let s = (0.5 * narrowest).sin();
    let cap = crossing::MAX_ZONE * widest.max(r);
    grow(if s * cap <= r { cap } else { r / s })
}

/// True when `path` keeps `c` from the edges of `beads` (centre lines swept by half their
/// width) outside the discs `cuts` around `ends`.
fn clear_of(
    path: &Toolpath,
    beads: &[BeadLeg],
    ends: (Point, Point),
    cuts: (f64, f64),
    c: f64,
) -> bool {
    let zones = [(ends.0, cuts.0), (ends.1, cuts.1)];
    beads.iter().all(|b| {
        b.path.elements.iter().all(|be| {
            crossing::outside(be, &zones).iter().all(|piece| {
                path.elements
                    .iter()
                    .all(|e| crossing::distance(e, piece) >= 0.5 * b.width + c)
            })
        })
    })
}

/// The travel planner: `tangent` with its default parameters, prepared again only when
/// the environment changes.
pub struct Travels {
    planner: Box<dyn Planner>,
    on: u64,
    options: PlanOptions,
}

impl Travels {
    /// A travel planner with the structure options `options` (resolution, time limit,
    /// termination; no smoothing, no bead checks).
    ///
    /// # Errors
    /// None in practice (the `tangent` planner with its defaults).
    pub fn new(options: &PlanOptions) -> Result<Self> {
        let (_, planner) = planning::find("tangent")?.instantiate(&[])?;
        let mut options = options.clone();
        options.smoothing = crate::smooth::Smoothing::default();
        options.bead_width = None;
        options.avoid_beads = false;
        Ok(Self {
            planner,
            on: 0,
            options,
        })
    }

    fn on(&mut self, env: &Environment, start: Point, goal: Point) -> LegPlan {
        if env.id() != self.on {
            if let Err(e) = prepare(env, &mut *self.planner, &self.options) {
                return LegPlan::without_path(
                    PlanStatus::Failed,
                    e.to_string(),
                    PlanStats::default(),
                );
            }
            self.on = env.id();
        }
        let (plan, _) = plan_leg(
            env,
            (start, goal),
            0,
            &mut *self.planner,
            &self.options,
            Instant::now(),
        );
        plan
    }

    /// The travel from `start` to `goal` in `env` (the layer's obstacles, the travel
    /// clearance) among the wet `beads`, under the `lift` rule.
    pub fn plan(
        &mut self,
        env: &Environment,
        beads: &[BeadLeg],
        (start, goal): (Point, Point),
        lift: Lift,
    ) -> TravelPlan {
        let done = |plan: LegPlan, lift: bool, env: &Environment, res: f64| {
            let points = if plan.status == PlanStatus::Exact {
                let mut p = discretize::clear_points(env, &plan.path, res).points;
                if let Some(f) = p.first_mut() {
                    *f = start;
                }
                if let Some(l) = p.last_mut() {
                    *l = goal;
                }
                p
            } else {
                Vec::new()
            };
            TravelPlan {
                start,
                goal,
                plan,
                lift,
                points,
            }
        };
        let res = self.options.resolution;
        if start == goal {
            return done(
                LegPlan::exact(Toolpath::default(), PlanStats::default()),
                false,
                env,
                res,
            );
        }
        let wet: Vec<BeadLeg> = beads
            .iter()
            .filter(|b| !b.path.elements.is_empty())
            .copied()
            .collect();
        if lift == Lift::Always || wet.is_empty() {
            let plan = self.on(env, start, goal);
            return done(plan, lift == Lift::Always && !wet.is_empty(), env, res);
        }
        let c = env.clearance();
        let cuts = (end_zone(&wet, start, c), end_zone(&wet, goal, c));
        // the beads near the straight move first; a path that comes too close to a far
        // one is planned again among all
        let widest = wet.iter().map(|b| b.width).fold(0.0, f64::max);
        let reach = (goal - start).norm() + crossing::MAX_ZONE * widest + c;
        let near: Vec<bool> = wet
            .iter()
            .map(|b| crate::around::near(b, (start, goal), reach))
            .collect();
        let among_beads = |all: bool| -> std::result::Result<Environment, String> {
            let used: Vec<BeadLeg> = wet
                .iter()
                .zip(&near)
                .filter(|(_, &n)| all || n)
                .map(|(b, _)| *b)
                .collect();
            let mut obstacles = env.obstacles().to_vec();
            obstacles.extend(travel_bead_obstacles(&used, (start, goal), cuts));
            Environment::new(env.width(), env.height(), c, obstacles).map_err(|e| e.to_string())
        };
        let mut among = match among_beads(near.iter().all(|&n| n)) {
            Ok(e) => e,
            Err(e) => {
                let plan = LegPlan::without_path(PlanStatus::Failed, e, PlanStats::default());
                return done(plan, false, env, res);
            }
        };
        let mut plan = self.on(&among, start, goal);
        let far: Vec<BeadLeg> = wet
            .iter()
            .zip(&near)
            .filter(|(_, &n)| !n)
            .map(|(b, _)| *b)
            .collect();
        if plan.status == PlanStatus::Exact && !clear_of(&plan.path, &far, (start, goal), cuts, c) {
            among = match among_beads(true) {
                Ok(e) => e,
                Err(e) => {
                    let plan = LegPlan::without_path(PlanStatus::Failed, e, PlanStats::default());
                    return done(plan, false, env, res);
                }
            };
            plan = self.on(&among, start, goal);
        }
        if plan.status == PlanStatus::Exact {
            return done(plan, false, &among, res);
        }
        if lift == Lift::Never {
            plan.reason = format!(
                "no travel keeps the clearance from the wet beads of the layer (lifts are off): {}",
                plan.reason
            );
            return done(plan, false, &among, res);
        }
        let lifted = self.on(env, start, goal);
        done(lifted, true, env, res)
    }
}
