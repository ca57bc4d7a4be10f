//! The paper's framework: plan a structure leg by leg between its fixed vertices.

use crate::around::{bead_name, overlap_reason, Around};
use crate::around::{joined, own_beads};
use crate::crossing::BeadLeg;
use crate::env::{Environment, MARGIN_CLEAR};
use crate::error::{Error, Result};
use crate::geometry::{Point, Segment};
use crate::metrics::{aggregate, leg_metrics, Metrics};
use crate::path::{Element, Toolpath};
use crate::planning::{
    self, mix_seed, Cause, LegContext, LegPlan, Params, PlanStatus, Planner, ResolvedOptions,
    Termination, RESOLUTION, TIME_LIMIT, TURN_TOLERANCE,
};
use crate::smooth::{smooth, SmoothMode, Smoothing};
use crate::{crossing, discretize};
use std::time::{Duration, Instant};

/// A structure: ordered fixed vertices, open (polyline) or closed (polygon).
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// The design vertices in print order.
    pub vertices: Vec<Point>,
    /// True for a closed structure (last leg back to the first vertex).
    pub closed: bool,
}

impl Structure {
    /// The legs as `(start, goal)` pairs.
    #[must_use]
    pub fn legs(&self) -> Vec<(Point, Point)> {
        let n = self.vertices.len();
        let count = if self.closed { n } else { n.saturating_sub(1) };
        (0..count)
            .map(|i| (self.vertices[i], self.vertices[(i + 1) % n]))
            .collect()
    }

    /// Check the vertices against the workspace of `env` (see [`Structure::check_in`]).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming `structure.vertices[i]` and the value.
    pub fn validate(&self, env: &Environment) -> Result<()> {
        self.check_in(env.width(), env.height())
    }

    /// The scene rules of a structure in a `width x height` workspace: enough vertices
    /// for its kind, every vertex finite and in the closed rectangle, no leg between
    /// two equal vertices. The messages are the ones a scene file's reader shows.
    ///
    /// ```
    /// use beadpath_core::geometry::Point;
    /// use beadpath_core::structure::Structure;
    /// let s = Structure { vertices: vec![Point::new(1.0, 1.0), Point::new(900.0, 10.0)], closed: false };
    /// let e = s.check_in(800.0, 800.0).unwrap_err();
    /// assert_eq!(
    ///     e.to_string(),
    ///     "invalid structure.vertices[1] = (900, 10): outside the workspace [0, 800] x [0, 800]"
    /// );
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming `structure.vertices` or `structure.vertices[i]` and the value.
    pub fn check_in(&self, width: f64, height: f64) -> Result<()> {
        let n = self.vertices.len();
        let need = if self.closed { 3 } else { 2 };
        if n < need {
            let kind = if self.closed { "closed" } else { "open" };
            return Err(Error::invalid(
                "structure.vertices",
                format!("{n} vertices"),
                format!("a {kind} structure needs >= {need}"),
            ));
        }
        let at = |v: &Point| format!("({}, {})", fmt_g(v.x), fmt_g(v.y));
        for (i, v) in self.vertices.iter().enumerate() {
            let field = format!("structure.vertices[{i}]");
            if !v.is_finite() {
                return Err(Error::invalid(field, at(v), "coordinates must be finite"));
            }
            if !((0.0..=width).contains(&v.x) && (0.0..=height).contains(&v.y)) {
                return Err(Error::invalid(
                    field,
                    at(v),
                    format!(
                        "outside the workspace [0, {}] x [0, {}]",
                        fmt_g(width),
                        fmt_g(height)
                    ),
                ));
            }
        }
        for (i, (a, b)) in self.legs().iter().enumerate() {
            if a == b {
                return Err(Error::invalid(
                    format!("structure.vertices[{}]", (i + 1) % n),
                    at(b),
                    "repeats the previous vertex",
                ));
            }
        }
        Ok(())
    }
}

/// A finite number as Python's `format(x, "g")` writes it (6 significant digits,
/// trailing zeros dropped, an exponent below 1e-4 and from 1e6), so the core's messages
/// read as the scene reader's always have; `NaN`, `inf` and `-inf` as Rust writes them.
///
/// ```
/// use beadpath_core::structure::fmt_g;
/// let got: Vec<String> = [800.0, 0.1, 123.4567, 1234567.0, 1e-5, -0.0, 1e21].map(fmt_g).into();
/// assert_eq!(got, ["800", "0.1", "123.457", "1.23457e+06", "1e-05", "-0", "1e+21"]);
/// ```
#[must_use]
pub fn fmt_g(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string(); // NaN, inf, -inf: as the core writes them elsewhere
    }
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let sci = format!("{x:.5e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let trim = |t: &str| -> String {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t.to_string()
        }
    };
    if (-4..6).contains(&exp) {
        let decimals = usize::try_from(5 - exp).unwrap_or(0);
        trim(&format!("{x:.decimals$}"))
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa), exp.abs())
    }
}

/// Options of a structure plan besides the planner's own parameters.
#[derive(Clone, Debug)]
pub struct PlanOptions {
    /// Structure seed; each leg gets `mix_seed(seed, leg)`.
    pub seed: u64,
    /// Resolution (mm) at which arcs are discretised for the paper's metrics.
    pub resolution: f64,
    /// Heading change (deg) above which a pair counts as a turn.
    pub turn_tolerance_deg: f64,
    /// Wall-time budget per leg (s); `None` for none.
    pub leg_time_limit: Option<f64>,
    /// Deadline and cancel flag shared by all legs.
    pub termination: Termination,
    /// Smoothing applied to each exact leg after planning, before the metrics
    /// (default: none). Its time is part of the leg's `runtime_s` and also reported
    /// alone in [`LegResult::smooth_s`].
    pub smoothing: Smoothing,
    /// The bead width (mm) whose overlaps fail a leg ([`crate::crossing`]: a leg whose
    /// bead comes closer than this to bead printed elsewhere in the structure is
    /// `failed` with [`Cause::SelfCrossing`]); `None` checks nothing.
    pub bead_width: Option<f64>,
    /// Plan each leg around the beads of the legs printed before it (see
    /// [`crate::beads`]): their centre lines, cut away in the joint zones around the
    /// vertices they share with it, swept by `max(w - c, 1e-6 w)`, are obstacles of that leg
    /// alone, so its centre line keeps the bead width from theirs. A leg that cannot
    /// is `infeasible` (or `failed`, without a proof) with [`Cause::SelfCrossing`].
    /// Needs [`PlanOptions::bead_width`]; default `false` (the paper's legs alone).
    pub avoid_beads: bool,
    /// A bound (mm) on the length of the paths looked for (see
    /// [`planning::LegContext::max_length`]); `None` (default) for none.
    pub max_length: Option<f64>,
}

impl PlanOptions {
    /// The options of a plan from resolved structure options (see
    /// [`planning::StructureOptions::resolve`]), a seed, a smoothing mode and a
    /// termination (its cancel flag raised, for example, by Ctrl-C).
    #[must_use]
    pub fn new(
        seed: u64,
        mode: SmoothMode,
        options: &ResolvedOptions,
        termination: Termination,
    ) -> Self {
        Self {
            seed,
            resolution: options.resolution,
            turn_tolerance_deg: options.turn_tolerance,
            leg_time_limit: options.time_limit,
            termination,
            smoothing: Smoothing {
                mode,
                min_radius: options.fillet_radius,
            },
            bead_width: Some(options.bead_width),
            avoid_beads: false,
            max_length: None,
        }
    }
}

impl PlanOptions {
    /// The smallest fillet radius (mm) when the smoothing fillets, else `None`.
    #[must_use]
    pub fn fillet_radius(&self) -> Option<f64> {
        self.smoothing
            .mode
            .fillets()
            .then_some(self.smoothing.min_radius)
    }
}

/// The options of the paper's scenes: every structure-level default applied for its
/// bead ([`planning::PAPER_BEAD_WIDTH`]), no smoothing, seed 0, each leg alone (no
/// bead-overlap check; [`PlanOptions::new`] turns it on for the scene's bead).
impl Default for PlanOptions {
    fn default() -> Self {
        let paper = ResolvedOptions {
            resolution: RESOLUTION.default_for(planning::PAPER_BEAD_WIDTH),
            turn_tolerance: TURN_TOLERANCE.default_for(planning::PAPER_BEAD_WIDTH),
            fillet_radius: crate::smooth::DEFAULT_MIN_RADIUS,
            time_limit: None,
            bead_width: planning::PAPER_BEAD_WIDTH,
        };
        // the paper's framework plans each leg alone: no bead-overlap check
        let mut options = Self::new(0, SmoothMode::None, &paper, Termination::default());
        options.bead_width = None;
        options
    }
}

/// One planned leg.
#[derive(Clone, Debug)]
pub struct LegResult {
    /// The leg's first vertex.
    pub start: Point,
    /// The leg's last vertex.
    pub goal: Point,
    /// The planner's answer (status, reason, path, stats).
    pub plan: LegPlan,
    /// Metrics of the path, for `Exact` legs.
    pub metrics: Option<Metrics>,
    /// Wall time of planning the leg (s), smoothing included.
    pub runtime_s: f64,
    /// Wall time of smoothing the leg (s), 0 without smoothing; part of `runtime_s`.
    pub smooth_s: f64,
    /// The path as the points a machine is given, at the plan's resolution: a polyline
    /// that keeps the clearance, from exactly the leg's start to exactly its goal (see
    /// [`leg_points`]); empty without a path.
    pub points: Vec<Point>,
    /// With [`PlanOptions::avoid_beads`], the radii (mm) of the joint zones cut from
    /// the earlier beads around the leg's start and goal vertices for the plan kept
    /// (see [`crate::beads::bead_obstacles`]); `None` when no bead was in the way.
    pub bead_cuts: Option<(f64, f64)>,
}

/// A planned structure.
#[derive(Clone, Debug)]
pub struct StructurePlan {
    /// Registry name of the planner used.
    pub planner: &'static str,
    /// The resolved parameters.
    pub params: Params,
    /// `Exact` when every leg is; else `Infeasible` when some leg is; else `Failed`.
    pub status: PlanStatus,
    /// Per-leg results in order.
    pub legs: Vec<LegResult>,
    /// The concatenated paths of the exact legs.
    pub toolpath: Toolpath,
    /// The exact legs' points concatenated, a joint kept once where a leg starts at
    /// the point the previous exact leg ended.
    pub toolpath_points: Vec<Point>,
    /// Aggregate metrics over the exact legs (see [`aggregate`]).
    pub metrics: Option<Metrics>,
    /// Time spent in [`planning::Planner::prepare`] (grid or roadmap shared by the legs), s.
    pub setup_s: f64,
    /// [`Environment::id`] of the environment the planner was prepared on last: the
    /// scene's, unless a leg was planned around beads on an environment of its own.
    pub prepared_on: u64,
}

/// Plan a structure with a registered planner.
///
/// # Errors
/// [`Error::UnknownPlanner`], or [`Error::InvalidInput`] / [`Error::ResourceLimit`]
/// naming the field and value. A leg without a path is a status, not an error.
pub fn plan_structure(
    env: &Environment,
    structure: &Structure,
    planner: &str,
    params: &[(String, f64)],
    options: &PlanOptions,
) -> Result<StructurePlan> {
    let spec = planning::find(planner)?;
    let (params, mut p) = spec.instantiate(params)?;
    structure.validate(env)?;
    options.validate()?;
    let setup_s = prepare(env, &mut *p, options)?;
    Ok(plan_legs(
        env,
        structure,
        (spec.name, params),
        &mut *p,
        setup_s,
        options,
    ))
}

impl PlanOptions {
    /// Check every option against its spec.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the option and its value.
    pub fn validate(&self) -> Result<()> {
        RESOLUTION.check(self.resolution)?;
        TURN_TOLERANCE.check(self.turn_tolerance_deg)?;
        self.smoothing.validate()?;
        if let Some(t) = self.leg_time_limit {
            TIME_LIMIT.check(t)?;
        }
        if self.avoid_beads && !self.bead_width.is_some_and(|w| w.is_finite() && w > 0.0) {
            return Err(Error::invalid(
                "avoid_beads",
                "true",
                "needs a finite bead width > 0 (the bead-overlap check on)",
            ));
        }
        Ok(())
    }
}

/// Run [`Planner::prepare`] on `env` with the structure seed of `options`; the
/// seconds it took.
///
/// # Errors
/// What `prepare` refuses ([`Error::ResourceLimit`] for a grid or roadmap too big).
pub fn prepare(env: &Environment, planner: &mut dyn Planner, options: &PlanOptions) -> Result<f64> {
    let t0 = Instant::now();
    planner.prepare(
        env,
        &LegContext {
            seed: options.seed,
            termination: options.termination.clone(),
            max_length: None,
        },
    )?;
    Ok(t0.elapsed().as_secs_f64())
}

/// Plan every leg of `structure` with `planner`, already prepared for `env` (see
/// [`prepare`]); `(name, params)` are the planner's registry name and resolved
/// parameters, `setup_s` the preparation time to report. The structure and the
/// options must have been validated.
#[must_use]
pub fn plan_legs(
    env: &Environment,
    structure: &Structure,
    (name, params): (&'static str, Params),
    p: &mut dyn Planner,
    setup_s: f64,
    options: &PlanOptions,
) -> StructurePlan {
    plan_legs_among(
        env,
        structure,
        (name, params),
        p,
        setup_s,
        options,
        &[],
        &[],
        None,
    )
}

/// [`plan_legs`] after the beads `earlier` were printed in the same layer (other
/// strokes of a print, named `names[j]` in messages): with
/// [`PlanOptions::avoid_beads`] every leg is planned around them too, and with the
/// overlap check a leg whose bead overlaps one of them fails (`self_crossing`).
/// `prefix` is the printed part of the first leg when the structure begins mid-leg
/// (an online re-plan; its ends are the leg's start vertex and the structure's first
/// vertex): the first leg's bead is that part and the leg's path together, its joint
/// zones those of the leg's start vertex and goal.
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn plan_legs_among(
    env: &Environment,
    structure: &Structure,
    (name, params): (&'static str, Params),
    p: &mut dyn Planner,
    setup_s: f64,
    options: &PlanOptions,
    earlier: &[BeadLeg],
    names: &[String],
    prefix: Option<BeadLeg>,
) -> StructurePlan {
    let mut legs: Vec<LegResult> = Vec::new();
    let mut toolpath = Toolpath::default();
    let mut toolpath_points: Vec<Point> = Vec::new();
    let avoid = options.bead_width.filter(|_| options.avoid_beads);
    // the environment the planner is prepared on
    let mut on = env.id();
    for (i, (start, goal)) in structure.legs().into_iter().enumerate() {
        let t = Instant::now();
        let (plan, smooth_s, leg_env) = match avoid {
            Some(w) => {
                let mut around = Around {
                    env,
                    structure,
                    w,
                    planner: &mut *p,
                    on: &mut on,
                    options,
                    t,
                    randomized: planning::find(name).is_ok_and(|s| s.randomized),
                    earlier,
                    names,
                    prefix,
                };
                around.plan(&legs, i, (start, goal))
            }
            None => {
                let (plan, smooth_s) = plan_leg(
                    env,
                    (start, goal),
                    mix_seed(options.seed, i as u64),
                    p,
                    options,
                    t,
                );
                (plan, smooth_s, None)
            }
        };
        let runtime_s = t.elapsed().as_secs_f64();
        let metrics = (plan.status == PlanStatus::Exact).then(|| {
            leg_metrics(
                &plan.path,
                start,
                goal,
                options.resolution,
                Some(env),
                options.turn_tolerance_deg,
            )
        });
        let points = leg_points(
            leg_env.as_ref().map_or(env, |(e, _)| e),
            &plan.path,
            (start, goal),
            options.resolution,
        );
        legs.push(LegResult {
            start,
            goal,
            plan,
            metrics,
            runtime_s,
            smooth_s,
            points,
            bead_cuts: leg_env.map(|(_, cuts)| cuts),
        });
    }
    if let Some(w) = options.bead_width {
        fail_overlapping(&mut legs, structure, w, earlier, names, prefix.as_ref());
    }
    for leg in legs.iter().filter(|l| l.plan.status == PlanStatus::Exact) {
        toolpath.extend(&leg.plan.path);
        let joint =
            toolpath_points.last().is_some() && toolpath_points.last() == leg.points.first();
        toolpath_points.extend_from_slice(&leg.points[usize::from(joint)..]);
    }
    let status = if legs.iter().all(|l| l.plan.status == PlanStatus::Exact) {
        PlanStatus::Exact
    } else if legs.iter().any(|l| l.plan.status == PlanStatus::Infeasible) {
        PlanStatus::Infeasible
    } else {
        PlanStatus::Failed
    };
    let leg_metrics: Vec<Metrics> = legs.iter().filter_map(|l| l.metrics).collect();
    StructurePlan {
        planner: name,
        params,
        status,
        metrics: aggregate(&leg_metrics),
        legs,
        toolpath,
        toolpath_points,
        setup_s,
        prepared_on: on,
    }
}

/// Fail, one at a time, the exact legs whose bead overlaps bead printed elsewhere in
/// the structure or in `earlier` (the later leg of the first overlap, until none of the
/// structure's is left).
fn fail_overlapping(
    legs: &mut [LegResult],
    structure: &Structure,
    w: f64,
    earlier: &[BeadLeg],
    names: &[String],
    prefix: Option<&BeadLeg>,
) {
    let empty = Toolpath::default();
    let m = earlier.len();
    loop {
        let mut all: Vec<BeadLeg> = earlier.to_vec();
        // the first leg's whole bead: the printed prefix and its path
        let first = prefix.map(|p| match legs.first() {
            Some(l) if l.plan.status == PlanStatus::Exact => joined(p.path, &l.plan.path),
            _ => p.path.clone(),
        });
        let own: Vec<&Toolpath> = legs
            .iter()
            .enumerate()
            .map(|(j, l)| match (j, &first) {
                (0, Some(t)) => t,
                _ if l.plan.status == PlanStatus::Exact => &l.plan.path,
                _ => &empty,
            })
            .collect();
        all.extend(own_beads(structure, &own, w, prefix));
        let Some(o) = crossing::first_overlap_among(&all) else {
            return;
        };
        if o.second_leg < m {
            return; // between earlier beads: not this structure's to fail
        }
        if legs[o.second_leg - m].plan.status != PlanStatus::Exact {
            // the overlap is the printed prefix's own (the leg has no path of its own):
            // printed already, not this plan's to fail
            return;
        }
        let reason = overlap_reason(&o, w, |j| bead_name(names, j));
        let leg = &mut legs[o.second_leg - m];
        leg.plan = LegPlan::without_path(PlanStatus::Failed, reason, leg.plan.stats)
            .with_cause(Cause::SelfCrossing);
        leg.metrics = None;
        leg.points.clear();
    }
}

/// Plan a leg from `start` to `goal` on `env` with the leg's `seed`, `p` prepared on
/// it: the stop and vertex checks, the planner, the exact check, the smoothing; the plan
/// and the smoothing's seconds. `t` is when the leg began (its time limit runs from there).
pub(crate) fn plan_leg(
    env: &Environment,
    (start, goal): (Point, Point),
    seed: u64,
    p: &mut dyn Planner,
    options: &PlanOptions,
    t: Instant,
) -> (LegPlan, f64) {
    let plan = if options.termination.should_stop() {
        LegPlan::without_path(
            PlanStatus::Failed,
            "not planned: the plan was stopped (cancelled or out of time) before this leg",
            planning::PlanStats::default(),
        )
    } else if let Some(reason) = blocked_vertex(env, start).or_else(|| blocked_vertex(env, goal)) {
        LegPlan::without_path(
            PlanStatus::Infeasible,
            reason,
            planning::PlanStats::default(),
        )
        .with_cause(Cause::VertexInClearance)
    } else {
        let mut termination = options.termination.clone();
        if let Some(limit) = options.leg_time_limit {
            let d = t + Duration::from_secs_f64(limit);
            termination.deadline = Some(termination.deadline.map_or(d, |old| old.min(d)));
        }
        let ctx = LegContext {
            seed,
            termination,
            max_length: options.max_length,
        };
        check_plan(env, start, goal, p.plan(env, start, goal, &ctx))
    };
    let ts = Instant::now();
    let plan = smooth_plan(env, start, goal, plan, &options.smoothing);
    (plan, ts.elapsed().as_secs_f64())
}

/// The points of a leg's path for machines: [`discretize::clear_points`] (arcs as
/// polygons that keep the clearance, every segment checked exactly), with the first
/// and last point exactly the leg's vertices (a path that begins or ends with an arc
/// meets them within [`JOIN_TOL`]). Empty for an empty path.
#[must_use]
pub fn leg_points(
    env: &Environment,
    path: &Toolpath,
    (start, goal): (Point, Point),
    resolution: f64,
) -> Vec<Point> {
    let mut points = discretize::clear_points(env, path, resolution).points;
    if let Some(first) = points.first_mut() {
        *first = start;
    }
    if let Some(last) = points.last_mut() {
        *last = goal;
    }
    points
}

/// Why a vertex cannot be on any clear path, or `None` when it is clear.
#[must_use]
pub fn blocked_vertex(env: &Environment, v: Point) -> Option<String> {
    if env.point_clear(v) {
        return None;
    }
    if !env.in_workspace(v) {
        return Some(format!(
            "vertex ({}, {}) lies outside the workspace",
            fmt_mm(v.x),
            fmt_mm(v.y)
        ));
    }
    let n = env.nearest_obstacle(v)?;
    Some(format!(
        "vertex ({}, {}) lies {:.1} mm from obstacle {}; clearance is {} mm",
        fmt_mm(v.x),
        fmt_mm(v.y),
        n.distance,
        env.owner(n.index),
        fmt_mm(env.clearance())
    ))
}

/// `x` with at most three decimals, trailing zeros dropped (`12.5`, `0.001`).
pub(crate) fn fmt_mm(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Smooth an exact leg; the smoothed path passes [`check_plan`] or the leg keeps the
/// planner's path.
pub(crate) fn smooth_plan(
    env: &Environment,
    start: Point,
    goal: Point,
    plan: LegPlan,
    smoothing: &Smoothing,
) -> LegPlan {
    if plan.status != PlanStatus::Exact || smoothing.mode == crate::smooth::SmoothMode::None {
        return plan;
    }
    let smoothed = LegPlan {
        path: smooth(env, &plan.path, smoothing),
        ..plan.clone()
    };
    let checked = check_plan(env, start, goal, smoothed);
    if checked.status == PlanStatus::Exact {
        checked
    } else {
        plan
    }
}

/// The last line of defence: an `Exact` plan must start and end at the vertices and
/// every element must be clear; anything else is turned into `Failed` with the reason.
fn check_plan(env: &Environment, start: Point, goal: Point, plan: LegPlan) -> LegPlan {
    if plan.status != PlanStatus::Exact {
        return plan;
    }
    let path = &plan.path;
    let near = |p: Option<Point>, v: Point| p.is_some_and(|p| p.dist(v) <= JOIN_TOL);
    let problem = if !near(path.start(), start) || !near(path.end(), goal) {
        Some("internal check: the path does not start and end at the leg's vertices".to_string())
    } else if path
        .elements
        .windows(2)
        .any(|w| w[0].end().dist(w[1].start()) > JOIN_TOL)
    {
        Some("internal check: the path has a gap between elements".to_string())
    } else {
        first_unclear(env, &path.elements)
            .map(|k| format!("internal check: element {k} of the path is not clear"))
    };
    match problem {
        Some(reason) => LegPlan::without_path(PlanStatus::Failed, reason, plan.stats)
            .with_cause(Cause::InternalCheck),
        None => plan,
    }
}

/// Index of the first element that is not clear, or `None`: the exact test of every
/// element, in order.
///
/// A run of line elements that continue one another (each starts where the last ended,
/// in the same direction: a grid path is mostly such runs) is first tried as the one
/// segment that is their union, with [`Environment::segment_clear_with_margin`]: when
/// the union is clear with room to spare and every joint lies in the workspace and on
/// the union (within [`JOINT_SLACK`], far inside that room), every piece is clear by
/// the exact test, so one query decides them all. Otherwise each piece is tested
/// alone, so the answer and the index are always those of the element-by-element test.
fn first_unclear(env: &Environment, elements: &[Element]) -> Option<usize> {
    let mut k = 0;
    while k < elements.len() {
        let s = match &elements[k] {
            Element::Arc(a) => {
                if !env.arc_clear(a) {
                    return Some(k);
                }
                k += 1;
                continue;
            }
            Element::Line(s) => s,
        };
        let (a, mut b) = (s.a, s.b);
        let mut end = k + 1;
        while let Some(Element::Line(t)) = elements.get(end) {
            let (u, v) = (b - a, t.b - t.a);
            if !(b == t.a && u.cross(v) == 0.0 && u.dot(v) > 0.0) {
                break;
            }
            b = t.b;
            end += 1;
        }
        let union = Segment::new(a, b);
        let run_clear = end - k > 1
            && elements[k..end - 1].iter().all(|e| {
                let joint = e.end();
                env.in_workspace(joint) && union.dist_point(joint) <= JOINT_SLACK
            })
            && env.segment_clear_with_margin(a, b);
        if !run_clear {
            for (i, e) in elements.iter().enumerate().take(end).skip(k) {
                if let Element::Line(t) = e {
                    if !env.segment_clear(t.a, t.b) {
                        return Some(i);
                    }
                }
            }
        }
        k = end;
    }
    None
}

/// How far (mm) a joint of a run may lie from the run's union segment for the union's
/// margin to cover the pieces: a thousandth of [`MARGIN_CLEAR`] (ten times below what
/// the margin covers, for the rounding of the distance itself).
const JOINT_SLACK: f64 = MARGIN_CLEAR / 1000.0;

/// How far (mm) a path's ends may lie from the leg's vertices, and consecutive
/// elements from each other: a path that starts or ends with an arc (a vertex on an
/// inflated obstacle's boundary) meets the vertex only up to rounding.
pub const JOIN_TOL: f64 = 1e-9;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Obstacle;
    use crate::geometry::Polygon;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// A structure whose legs' beads overlap fails the later leg with
    /// `self_crossing`, keeps the earlier ones, and leaves the overlap out of the
    /// toolpath; without a bead width nothing is checked.
    #[test]
    fn overlapping_beads_fail_the_later_leg() {
        let env = Environment::new(100.0, 100.0, 1.0, vec![]).unwrap();
        let structure = Structure {
            vertices: vec![p(10.0, 10.0), p(90.0, 10.0), p(50.0, 90.0)],
            closed: true,
        };
        let options = PlanOptions {
            bead_width: Some(20.0),
            ..PlanOptions::default()
        };
        let plan = plan_structure(&env, &structure, "astar", &[], &options).unwrap();
        assert_eq!(plan.status, PlanStatus::Failed);
        let leg = &plan.legs[2];
        assert_eq!(
            (leg.plan.status, leg.plan.cause),
            (PlanStatus::Failed, Cause::SelfCrossing)
        );
        assert!(
            leg.plan.reason.contains("of leg 1's"),
            "{}",
            leg.plan.reason
        );
        assert!(plan.legs[..2]
            .iter()
            .all(|l| l.plan.status == PlanStatus::Exact));
        assert_eq!(
            plan.toolpath.elements.len(),
            plan.legs[0].plan.path.elements.len() + plan.legs[1].plan.path.elements.len()
        );
        // the straight triangle keeps its beads apart
        let plan = plan_structure(&env, &structure, "tangent", &[], &options).unwrap();
        assert_eq!(plan.status, PlanStatus::Exact);
    }

    /// A raised cancel flag stops the plan before each leg: every leg is `Failed`
    /// (gave up) and says why; the same plan without it is exact.
    #[test]
    fn a_cancelled_plan_plans_no_leg() {
        use std::sync::atomic::AtomicBool;
        use std::sync::Arc as Shared;
        let env = Environment::new(100.0, 100.0, 1.0, vec![]).unwrap();
        let structure = Structure {
            vertices: vec![p(10.0, 10.0), p(90.0, 10.0), p(50.0, 90.0)],
            closed: true,
        };
        // a small triangle whose grid legs come closer than a 20 mm bead: no overlap check
        let mut options = PlanOptions {
            bead_width: None,
            ..PlanOptions::default()
        };
        let plan = plan_structure(&env, &structure, "astar", &[], &options).unwrap();
        assert_eq!(plan.status, PlanStatus::Exact);
        options.termination.cancel = Some(Shared::new(AtomicBool::new(true)));
        let plan = plan_structure(&env, &structure, "astar", &[], &options).unwrap();
        assert_eq!(plan.status, PlanStatus::Failed);
        assert_eq!(plan.legs.len(), 3);
        for leg in &plan.legs {
            assert_eq!(leg.plan.status, PlanStatus::Failed);
            assert_eq!(leg.plan.cause, Cause::GaveUp);
            assert!(leg.plan.reason.contains("stopped"), "{}", leg.plan.reason);
            assert!(leg.points.is_empty());
        }
        assert!(plan.toolpath.is_empty() && plan.toolpath_points.is_empty());
    }

    /// The element-by-element test `first_unclear` must agree with.
    fn reference(env: &Environment, elements: &[Element]) -> Option<usize> {
        elements.iter().position(|e| match e {
            Element::Line(s) => !env.segment_clear(s.a, s.b),
            Element::Arc(a) => !env.arc_clear(a),
        })
    }

    /// Lattice-like polylines (long straight runs, doubling back, repeated points,
    /// leaving the workspace) among random discs, discs placed to graze a run at the
    /// clearance give or take the slack and the screen's band, and a polygon: the run
    /// test gives the element-by-element answer and index every time.
    #[test]
    fn runs_give_the_element_by_element_answer() {
        let mut rng = crate::planners::sampling::rng::Sampler::new(5);
        let mut u = move || rng.unit();
        // the lattice's eight moves and a knight's move
        let dirs: Vec<(i64, i64)> = crate::planners::grid::DIRS
            .iter()
            .copied()
            .chain([(2, 1)])
            .collect();
        let mut merged = 0;
        for case in 0..3000 {
            let size = [12.0, 7.0, 3.0 + u() * 10.0][case % 3];
            let c = [20.0, 0.0, 5.0][case % 3];
            let (mut i, mut j) = (12i64, 12i64);
            let mut pts = vec![];
            let mut d = 0usize;
            for _ in 0..(3 + case % 50) {
                pts.push(p((i as f64 + 0.5) * size, (j as f64 + 0.5) * size));
                let r = u();
                if r < 0.3 {
                    d = (u() * 9.0) as usize % 9;
                } else if r < 0.33 {
                    d = (d + 4) % 8;
                } else if r < 0.35 {
                    continue; // a repeated point: a zero-length piece
                }
                i = (i + dirs[d].0).clamp(-1, 70);
                j = (j + dirs[d].1).clamp(-1, 70);
            }
            let t = crate::path::Toolpath::polyline(&pts);
            let mut obs = crate::fixtures::random_circles(&mut u, case % 30, 400.0, 400.0, 15.0);
            // graze one piece's supporting line at the clearance
            if let Some(Element::Line(s)) = t.elements.get((u() * t.elements.len() as f64) as usize)
            {
                let len = s.length();
                if len > 0.0 {
                    let dir = (s.b - s.a) * (1.0 / len);
                    let n = p(-dir.y, dir.x);
                    let radius = [0.0, 4.0][case % 2];
                    let delta = [0.0, 1e-9, -1e-9, 5e-8, -5e-8, 2e-7, -2e-7, 1e-3][case % 8];
                    obs.push(Obstacle::Circle {
                        center: s.a + dir * (u() * len) + n * (radius + c + delta),
                        radius,
                    });
                }
            }
            if case % 5 == 0 {
                let (x, y) = (u() * 350.0, u() * 350.0);
                obs.push(Obstacle::Polygon(Polygon::new(vec![
                    p(x, y),
                    p(x + 30.0, y),
                    p(x + 30.0, y + 20.0),
                ])));
            }
            let env = Environment::new(400.0, 400.0, c, obs).unwrap();
            let want = reference(&env, &t.elements);
            assert_eq!(first_unclear(&env, &t.elements), want, "case {case}");
            merged += usize::from(want.is_none());
        }
        assert!(
            merged > 300,
            "too few clear paths to exercise the runs: {merged}"
        );
    }
}
