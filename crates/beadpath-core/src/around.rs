//! Planning one leg around the beads printed before it in its layer
//! ([`crate::structure::PlanOptions::avoid_beads`]): the earlier legs of its own
//! structure, and the legs of the strokes printed before it (a print's layer).
//!
//! The beads are those of [`crate::beads::layer_bead_obstacles`], cut away within the
//! joint zones of the leg's ends where an earlier leg ends too (by position); the rule
//! is [`crate::crossing::first_overlap_among`]'s.

use crate::beads::{arc_tolerance, half_width, layer_bead_obstacles};
use crate::crossing::{self, angle_between, away, zone_of_angle, BeadLeg, Overlap};
use crate::env::Environment;
use crate::geometry::{Point, Segment};
use crate::path::{Element, Toolpath};
use crate::planning::{self, mix_seed, Cause, LegPlan, PlanStatus, Planner};
use crate::smooth::{SmoothMode, Smoothing};
use crate::structure::{
    blocked_vertex, fmt_mm, plan_leg, prepare, smooth_plan, LegResult, PlanOptions, Structure,
};
use std::f64::consts::FRAC_PI_2;
use std::time::Instant;

/// Most plans of one leg around the beads: the first with the largest joint zones,
/// then, while the path found overlaps, with smaller zones (an earlier bead) or, for a
/// randomised planner, another seed (its own bead).
const MAX_ATTEMPTS: usize = 6;

/// A leg's own environment (the scene's obstacles and the earlier beads) and the joint
/// zones cut from those beads at its start and goal.
pub(crate) type LegEnv = (Environment, (f64, f64));

/// Planning one leg around the beads printed before it.
pub(crate) struct Around<'a> {
    /// The scene's environment.
    pub env: &'a Environment,
    pub structure: &'a Structure,
    /// The bead width.
    pub w: f64,
    pub planner: &'a mut dyn Planner,
    /// [`Environment::id`] of the environment the planner is prepared on.
    pub on: &'a mut u64,
    pub options: &'a PlanOptions,
    pub t: Instant,
    /// True for a randomised planner: an overlapping path is tried again with another
    /// seed.
    pub randomized: bool,
    /// The beads printed before the structure in its layer (other strokes).
    pub earlier: &'a [BeadLeg<'a>],
    /// Their names in messages (`stroke 2 leg 0`).
    pub names: &'a [String],
    /// The part of the structure's first leg printed already, when the structure begins
    /// mid-leg (an online re-plan from the nozzle's position): its `ends` are the leg's
    /// start vertex and the structure's first vertex. The first leg's bead is then this
    /// part and the leg's path together, between the leg's start vertex and its goal.
    pub prefix: Option<BeadLeg<'a>>,
}

/// `prefix` and `path` run one after the other.
pub(crate) fn joined(prefix: &Toolpath, path: &Toolpath) -> Toolpath {
    let mut t = prefix.clone();
    t.extend(path);
    t
}

/// The name of bead `j` of a layer whose first `names.len()` beads are named, the rest
/// being the structure's legs.
pub(crate) fn bead_name(names: &[String], j: usize) -> String {
    match names.get(j) {
        Some(s) => s.clone(),
        None => format!("leg {}", j - names.len()),
    }
}

/// True when bead `b`'s bounding box comes within `reach` of the bounding box of the
/// segment `ends`.
pub(crate) fn near(b: &BeadLeg, ends: (Point, Point), reach: f64) -> bool {
    let (lo, hi) = (lo_of(ends.0, ends.1), hi_of(ends.0, ends.1));
    boxes_near(bbox_of(b.path), (lo, hi), reach)
}

fn lo_of(p: Point, q: Point) -> Point {
    Point::new(p.x.min(q.x), p.y.min(q.y))
}

fn hi_of(p: Point, q: Point) -> Point {
    Point::new(p.x.max(q.x), p.y.max(q.y))
}

/// The bounding box of a path (empty: the inverted infinite box).
fn bbox_of(path: &Toolpath) -> (Point, Point) {
    let (mut lo, mut hi) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for e in &path.elements {
        let (a, z) = match e {
            Element::Line(s) => (lo_of(s.a, s.b), hi_of(s.a, s.b)),
            Element::Arc(a) => crate::env::arc_bbox(a),
        };
        lo = lo_of(lo, a);
        hi = hi_of(hi, z);
    }
    (lo, hi)
}

/// True when two boxes come within `reach` of each other.
fn boxes_near((lo, hi): (Point, Point), (slo, shi): (Point, Point), reach: f64) -> bool {
    lo.x <= shi.x + reach && slo.x <= hi.x + reach && lo.y <= shi.y + reach && slo.y <= hi.y + reach
}

/// Why the later bead of `o` overlaps, in words (`name` names a bead by its index).
pub(crate) fn overlap_reason(o: &Overlap, w: f64, name: impl Fn(usize) -> String) -> String {
    let other = if o.first_leg == o.second_leg {
        "itself".to_string()
    } else {
        format!("{}'s", name(o.first_leg))
    };
    format!(
        "the bead of {} comes within {:.1} mm of {other} near ({}, {}); beads need the \
         bead width, {} mm, between them",
        name(o.second_leg),
        o.distance,
        fmt_mm(o.near.x),
        fmt_mm(o.near.y),
        fmt_mm(w)
    )
}

impl Around<'_> {
    /// Prepare the planner on `e` unless it is already; why, when that failed.
    fn prepared_on(&mut self, e: &Environment) -> std::result::Result<(), String> {
        if e.id() == *self.on {
            return Ok(());
        }
        prepare(e, &mut *self.planner, self.options).map_err(|err| err.to_string())?;
        *self.on = e.id();
        Ok(())
    }

    /// The structure's legs as beads, `own[j]` the path of leg `j` (with a
    /// [`Around::prefix`], `own[0]` the whole bead of the first leg).
    fn own_beads<'p>(&self, own: &[&'p Toolpath]) -> Vec<BeadLeg<'p>> {
        own_beads(self.structure, own, self.w, self.prefix.as_ref())
    }

    /// The design ends of leg `i`'s bead: its vertices, the first leg's start being the
    /// [`Around::prefix`]'s.
    fn bead_ends(&self, i: usize, ends: (Point, Point)) -> (Point, Point) {
        match (&self.prefix, i) {
            (Some(p), 0) => (p.ends.0, ends.1),
            _ => ends,
        }
    }

    /// Leg `i`'s whole bead for the path `path`: the prefix and `path` for the first leg.
    fn whole<'p>(&self, i: usize, path: &'p Toolpath) -> std::borrow::Cow<'p, Toolpath> {
        match (&self.prefix, i) {
            (Some(p), 0) => std::borrow::Cow::Owned(joined(p.path, path)),
            _ => std::borrow::Cow::Borrowed(path),
        }
    }

    /// Plan leg `i` around the earlier strokes' beads and those of the exact legs of
    /// `done` (legs `0..i`): the plan, the smoothing's seconds and the leg's environment
    /// with the joint zones cut (`None`: the scene's, no bead in the way).
    ///
    /// The beads, cut away within the joint zones of the leg's ends where they end too
    /// ([`layer_bead_obstacles`]), join the scene's obstacles. The first plan cuts the
    /// largest zone a joint can have (`crossing::MAX_ZONE` bead widths); a path found is
    /// checked by [`crossing::first_overlap_among`] with its own joint zones, and when it
    /// overlaps (it ran close to an earlier bead inside the larger zone) the leg is
    /// planned again with the zones of that path, smaller, down to the least.
    pub fn plan(
        &mut self,
        done: &[LegResult],
        i: usize,
        ends: (Point, Point),
    ) -> (LegPlan, f64, Option<LegEnv>) {
        let (env, w) = (self.env, self.w);
        let n = self.structure.legs().len();
        let m = self.earlier.len();
        let empty = Toolpath::default();
        // the first leg's whole bead so far (the prefix and, once planned, its path)
        let first: Option<Toolpath> = self.prefix.map(|p| match done.first() {
            Some(l) if l.plan.status == PlanStatus::Exact => joined(p.path, &l.plan.path),
            _ => p.path.clone(),
        });
        let own: Vec<&Toolpath> = (0..n)
            .map(|j| match (j, &first, done.get(j)) {
                (0, Some(t), _) => t,
                (_, _, Some(l)) if l.plan.status == PlanStatus::Exact => &l.plan.path,
                _ => &empty,
            })
            .collect();
        let mine = self.own_beads(&own);
        let bead_ends = self.bead_ends(i, ends);
        let before: Vec<BeadLeg> = self
            .earlier
            .iter()
            .copied()
            .chain(mine[..i].iter().copied())
            .collect();
        let mut smooth_s = 0.0;
        // a vertex in a scene obstacle's clearance is that, beads or not
        if blocked_vertex(env, ends.0).is_some() || blocked_vertex(env, ends.1).is_some() {
            let (plan, s) = self.plan_alone(i, ends);
            return (plan, s, None);
        }
        if !before.is_empty() {
            // the leg alone first: a path that keeps the rule with every bead is also the
            // planner's among them (and the shortest among them for an optimal planner);
            // without a path alone there is none among the beads either
            let (plan, s) = self.plan_alone(i, ends);
            smooth_s += s;
            if plan.status != PlanStatus::Exact {
                return (plan, smooth_s, None);
            }
            // the earlier strokes' beads within reach of the path (a farther one keeps
            // more than any bead width from it), and all of the structure's own
            let reach = self.earlier.iter().map(|b| b.width).fold(w, f64::max);
            let around = bbox_of(&plan.path);
            let mut all: Vec<BeadLeg> = self
                .earlier
                .iter()
                .filter(|b| boxes_near(bbox_of(b.path), around, reach))
                .copied()
                .collect();
            let k = all.len();
            all.extend(mine.iter().copied());
            let whole = self.whole(i, &plan.path);
            all[k + i].path = &whole;
            if crossing::first_overlap_among(&all).is_none() {
                return (plan, smooth_s, None);
            }
        }
        // the least cut: the joint zone's least, and never so small that an earlier
        // bead's end (half-width `h >= w - c`) reaches into the shared vertex's clearance
        let c = env.clearance();
        let wide = before.iter().map(|b| 0.5 * (w + b.width)).fold(w, f64::max);
        let least = (wide.max(half_width(wide, c) + c)) * (1.0 + 1e-9);
        // the largest zone at a point an earlier bead ends at too (the least elsewhere:
        // nothing to cut there)
        let shares = |v: Point| before.iter().any(|b| b.ends.0 == v || b.ends.1 == v);
        let largest = crossing::MAX_ZONE * wide;
        let mut cuts = (
            if shares(bead_ends.0) { largest } else { least },
            if shares(ends.1) { largest } else { least },
        );
        // the zone cut from the leg's own printed part (the prefix) where the path goes on
        // from it: the largest first, smaller when the path comes back near that part
        let mut at_b = largest;
        let mut overlapped: Option<String> = None;
        let mut leg_env: Option<Environment> = None;
        let mut built: Option<((f64, f64), f64, bool)> = None;
        // the earlier strokes' beads near the leg are its obstacles first; a path found is
        // checked against all of them, and one that meets a far bead is planned again
        // among all
        let reach = (ends.1 - ends.0).norm().max(crossing::MAX_ZONE * wide) + wide + c;
        let near_mask: Vec<bool> = self.earlier.iter().map(|b| near(b, ends, reach)).collect();
        let mut everything = near_mask.iter().all(|&x| x);
        let names = self.names;
        let name = |j: usize| bead_name(names, j);
        // one more plan when a far bead was met (that happens once at most)
        let mut switched = false;
        for attempt in 0..=MAX_ATTEMPTS {
            if built != Some((cuts, at_b, everything)) {
                let used: Vec<BeadLeg> = before
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| everything || j >= m || near_mask[j])
                    .map(|(_, b)| *b)
                    .collect();
                let mut beads = layer_bead_obstacles(&used, bead_ends, w, c, cuts);
                if let (Some(p), 0) = (&self.prefix, i) {
                    // the leg's own printed part, cut where the path goes on from it
                    beads.extend(layer_bead_obstacles(&[*p], ends, w, c, (at_b, cuts.1)));
                }
                leg_env = if beads.is_empty() {
                    None
                } else {
                    let mut all = env.obstacles().to_vec();
                    all.extend(beads);
                    match Environment::new(env.width(), env.height(), c, all) {
                        Ok(e) => Some(e),
                        Err(err) => return (failed_setup(&err.to_string()), smooth_s, None),
                    }
                };
                built = Some((cuts, at_b, everything));
            }
            let e = leg_env.as_ref().unwrap_or(env);
            let done = |plan: LegPlan, smooth_s: f64, leg_env: Option<Environment>| {
                (plan, smooth_s, leg_env.map(|e| (e, cuts)))
            };
            // a zone at the leg's start vertex so small that the nozzle's point (a
            // mid-leg start) falls in an earlier bead: once, the zone that reaches past
            // that point by the least cut (it keeps the point clear of those beads)
            let floor = (ends.0 - bead_ends.0).norm() + least;
            if self.prefix.is_some()
                && i == 0
                && attempt < MAX_ATTEMPTS
                && cuts.0 < floor
                && !e.point_clear(ends.0)
            {
                cuts.0 = floor;
                continue;
            }
            if let Some(reason) = self.bead_on_vertex(e, &before, ends) {
                let plan = match &overlapped {
                    None => LegPlan::without_path(
                        PlanStatus::Infeasible,
                        reason,
                        planning::PlanStats::default(),
                    ),
                    Some(why) => LegPlan::without_path(
                        PlanStatus::Failed,
                        format!("{why}; planned again with smaller joint zones: {reason}"),
                        planning::PlanStats::default(),
                    ),
                };
                return done(plan.with_cause(Cause::SelfCrossing), smooth_s, leg_env);
            }
            if let Err(why) = self.prepared_on(e) {
                return done(failed_setup(&why), smooth_s, leg_env);
            }
            let seed = self.seed(i, attempt);
            let (plan, s) = plan_leg(e, ends, seed, &mut *self.planner, self.options, self.t);
            smooth_s += s;
            if plan.status != PlanStatus::Exact {
                let plan = match &overlapped {
                    None => self.blame_beads(plan, leg_env.is_some(), ends, i),
                    Some(why) => LegPlan::without_path(
                        PlanStatus::Failed,
                        format!(
                            "{why}; planned again (joint zones of {} mm): {}",
                            fmt_mm(cuts.0.min(cuts.1)),
                            plan.reason
                        ),
                        plan.stats,
                    )
                    .with_cause(Cause::SelfCrossing),
                };
                return done(plan, smooth_s, leg_env);
            }
            let overlap_of = |path: &Toolpath| self.overlap_among(&mine, i, path);
            let mut found = overlap_of(&plan.path);
            let mut plan = plan;
            if found.is_some() {
                // a leg wandering close to a bead (its own, where no obstacle can stop
                // it, or an earlier one inside the larger zone): shortcut it (checked
                // exactly among the beads) and look again
                let shortcut = Smoothing {
                    mode: SmoothMode::Shortcut,
                    min_radius: self.options.smoothing.min_radius,
                };
                let ts = Instant::now();
                let short = smooth_plan(e, ends.0, ends.1, plan.clone(), &shortcut);
                smooth_s += ts.elapsed().as_secs_f64();
                found = overlap_of(&short.path);
                plan = short;
            }
            let Some(o) = found else {
                return done(plan, smooth_s, leg_env);
            };
            if o.first_leg < m && !near_mask[o.first_leg] && !everything {
                everything = true; // a far bead it was not planned around
                switched = true;
                continue;
            }
            let why = overlap_reason(&o, w, name);
            let (next, next_b) = if o.first_leg == m + i {
                // its own bead: smaller zones at the leg's ends would not help, a smaller
                // one cut from its printed part where the path goes on from it may
                match (&self.prefix, i) {
                    (Some(p), 0) => {
                        // past the least cut by the arc bands' tolerance, so that the
                        // nozzle's point stays clear of a curved part's band too
                        let least_b = least + 2.0 * arc_tolerance(w);
                        let first = at_b >= largest;
                        (
                            cuts,
                            smaller_at_b(p.path, &plan.path, at_b, w, least_b, first),
                        )
                    }
                    _ => (cuts, at_b),
                }
            } else {
                let whole = self.whole(i, &plan.path);
                (
                    self.smaller_cuts(&before, &whole, bead_ends, cuts, least),
                    at_b,
                )
            };
            // the same zones again only with another seed (a randomised planner)
            if (next == cuts && next_b == at_b && !self.randomized)
                || attempt + 1 >= MAX_ATTEMPTS + usize::from(switched)
            {
                if o.first_leg == m + i {
                    if let Some(turned) = self.turn_back(e, &mine, ends, cuts.1) {
                        return done(turned, smooth_s, leg_env);
                    }
                }
                let plan = LegPlan::without_path(PlanStatus::Failed, why, plan.stats)
                    .with_cause(Cause::SelfCrossing);
                return done(plan, smooth_s, leg_env);
            }
            overlapped.get_or_insert(why);
            cuts = next;
            at_b = next_b;
        }
        unreachable!("the last attempt returns")
    }

    /// Whether leg `i` with the path `path` breaks the bead rule with an earlier bead
    /// or its own (`mine`: the structure's legs as beads): the first overlap.
    fn overlap_among(&self, mine: &[BeadLeg], i: usize, path: &Toolpath) -> Option<Overlap> {
        let mut all: Vec<BeadLeg> = self.earlier.to_vec();
        let m = all.len();
        all.extend(mine.iter().copied());
        let whole = self.whole(i, path);
        all[m + i].path = &whole;
        crossing::first_overlap_among(&all)
    }

    /// The first leg's path when it must turn back along its own printed part (the
    /// [`Around::prefix`]) and no cut of that part gave a path that keeps the rule:
    /// a straight stub of one bead width (and two arc tolerances) square to the part's
    /// end, on either side, then the planner's path from the stub's end around the
    /// whole part (cut by two arc tolerances only) and the environment `e` the leg was
    /// planned on. The shorter of the two that keeps the rule with every bead; `None`
    /// when neither does.
    ///
    /// Any path that leaves the part's clearance circle at its cut end along a tangent
    /// comes back within the bead width of the part just inside the cut, whatever the
    /// cut (see [`smaller_at_b`]): the bead needs half a turn of its width before its
    /// centre line may run alongside itself, which the stub gives (two straight pieces
    /// square to each other keep `w` apart once `pi w / 2` of path lies between them).
    fn turn_back(
        &mut self,
        e: &Environment,
        mine: &[BeadLeg],
        ends: (Point, Point),
        cut_goal: f64,
    ) -> Option<LegPlan> {
        let p = self.prefix?;
        let back = away(p.path, false)?;
        let (w, c) = (self.w, e.clearance());
        let tol = arc_tolerance(w);
        let mut obstacles = e.obstacles().to_vec();
        obstacles.extend(layer_bead_obstacles(&[p], ends, w, c, (tol, cut_goal)));
        let around = Environment::new(e.width(), e.height(), c, obstacles).ok()?;
        let mut best: Option<LegPlan> = None;
        for side in [FRAC_PI_2, -FRAC_PI_2] {
            let h = back + side;
            let x = ends.0 + Point::new(h.cos(), h.sin()) * (w + 2.0 * tol);
            if !e.segment_clear(ends.0, x) || !around.point_clear(x) {
                continue;
            }
            if self.prepared_on(&around).is_err() {
                return None;
            }
            let seed = self.seed(0, MAX_ATTEMPTS + 1);
            let (rest, _) = plan_leg(
                &around,
                (x, ends.1),
                seed,
                &mut *self.planner,
                self.options,
                self.t,
            );
            if rest.status != PlanStatus::Exact {
                continue;
            }
            let mut elements = vec![Element::Line(Segment { a: ends.0, b: x })];
            elements.extend(rest.path.elements.iter().cloned());
            let path = Toolpath { elements };
            let shorter = best
                .as_ref()
                .is_none_or(|b| path.length() < b.path.length());
            if shorter && self.overlap_among(mine, 0, &path).is_none() {
                best = Some(LegPlan::exact(path, rest.stats));
            }
        }
        best
    }

    /// Leg `i` planned on the scene's environment alone (no bead), with its first seed;
    /// a leg that failed when the planner could not be prepared.
    fn plan_alone(&mut self, i: usize, ends: (Point, Point)) -> (LegPlan, f64) {
        if let Err(why) = self.prepared_on(self.env) {
            return (failed_setup(&why), 0.0);
        }
        let seed = self.seed(i, 0);
        plan_leg(
            self.env,
            ends,
            seed,
            &mut *self.planner,
            self.options,
            self.t,
        )
    }

    /// The leg's seed for attempt `k`: the structure's leg seed first, then others.
    fn seed(&self, i: usize, k: usize) -> u64 {
        let leg = mix_seed(self.options.seed, i as u64);
        if k == 0 {
            leg
        } else {
            mix_seed(leg, k as u64)
        }
    }

    /// Smaller joint zones for a leg from `ends.0` to `ends.1` after `path` overlapped an
    /// earlier bead with the zones `cuts` (`cuts` again when none is smaller): from the
    /// corners `path` makes with the beads that end where it does, first the zone in
    /// which a straight leg leaving at that angle keeps the width from a straight earlier
    /// one (`w / sin t`), then the joint zone of that angle, then the least; the first
    /// that shrinks a zone by more than a hundredth. With several beads at an end, each
    /// zone is the largest they need.
    fn smaller_cuts(
        &self,
        before: &[BeadLeg],
        path: &Toolpath,
        ends: (Point, Point),
        cuts: (f64, f64),
        least: f64,
    ) -> (f64, f64) {
        let w = self.w;
        let side = |v: Point, at_start: bool| -> [f64; 3] {
            let mut z = [least; 3];
            let Some(mine) = away(path, at_start) else {
                return z;
            };
            for b in before.iter().filter(|b| b.ends.0 == v || b.ends.1 == v) {
                let Some(theirs) = away(b.path, b.ends.0 == v) else {
                    continue;
                };
                let t = angle_between(mine, theirs);
                let wp = 0.5 * (w + b.width);
                let straight = if t < FRAC_PI_2 && t > 0.0 {
                    wp / t.sin() * (1.0 + 1e-9)
                } else {
                    least
                };
                let need = [straight, zone_of_angle(t, wp), least];
                for k in 0..3 {
                    z[k] = z[k].max(need[k]);
                }
            }
            z
        };
        let (z0, z1) = (side(ends.0, true), side(ends.1, false));
        for k in 0..3 {
            let (a, b) = (z0[k].max(least), z1[k].max(least));
            if a < 0.99 * cuts.0 || b < 0.99 * cuts.1 {
                return (a.min(cuts.0), b.min(cuts.1));
            }
        }
        cuts
    }

    /// Why a vertex of the leg is within the clearance of an earlier bead (`e` the
    /// leg's environment, its vertices clear of the scene's obstacles), or `None`.
    fn bead_on_vertex(
        &self,
        e: &Environment,
        before: &[BeadLeg],
        (start, goal): (Point, Point),
    ) -> Option<String> {
        let v = [start, goal].into_iter().find(|&v| !e.point_clear(v))?;
        let at = Element::Line(Segment::new(v, v));
        let (j, d) = before
            .iter()
            .enumerate()
            .flat_map(|(j, b)| {
                b.path
                    .elements
                    .iter()
                    .map(move |el| (j, crossing::distance(el, &at)))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        Some(format!(
            "vertex ({}, {}) lies {:.1} mm from the bead of {} (centre lines need the bead \
             width, {} mm, between them)",
            fmt_mm(v.x),
            fmt_mm(v.y),
            d,
            bead_name(self.names, j),
            fmt_mm(self.w)
        ))
    }

    /// A leg without a path among the beads whose scene alone has one: `Infeasible`
    /// (a proof among the beads) or `Failed` (the planner gave up among them) because
    /// of the beads, [`Cause::SelfCrossing`]. Other legs are kept as they are.
    fn blame_beads(
        &mut self,
        plan: LegPlan,
        beads: bool,
        ends: (Point, Point),
        i: usize,
    ) -> LegPlan {
        let proof = plan.status == PlanStatus::Infeasible && plan.cause == Cause::Enclosed;
        let gave_up = plan.status == PlanStatus::Failed
            && plan.cause == Cause::GaveUp
            && !plan.reason.contains("stopped");
        if !(beads && (proof || gave_up)) {
            return plan;
        }
        let (alone, _) = self.plan_alone(i, ends);
        if alone.status != PlanStatus::Exact {
            return plan;
        }
        let what = if proof {
            "no path keeps"
        } else {
            "the planner found no path that keeps"
        };
        LegPlan::without_path(
            plan.status,
            format!(
                "{what} the bead width from the beads printed before (outside {} bead widths \
                 of the shared vertices), and the scene alone has one: {}",
                fmt_mm(crossing::MAX_ZONE),
                plan.reason
            ),
            plan.stats,
        )
        .with_cause(Cause::SelfCrossing)
    }
}

/// The legs of `structure` as beads, `own[j]` the path of leg `j`; with a `prefix`
/// (see [`Around::prefix`]) the first leg's bead starts at the prefix's start.
pub(crate) fn own_beads<'p>(
    structure: &Structure,
    own: &[&'p Toolpath],
    w: f64,
    prefix: Option<&BeadLeg>,
) -> Vec<BeadLeg<'p>> {
    structure
        .legs()
        .into_iter()
        .zip(own)
        .enumerate()
        .map(|(j, (ends, path))| BeadLeg {
            path,
            ends: match (prefix, j) {
                (Some(p), 0) => (p.ends.0, ends.1),
                _ => ends,
            },
            width: w,
        })
        .collect()
}

/// A smaller zone to cut from a leg's printed part `prefix` around the point where
/// `path` goes on from it, after `path` came back near that part with the zone `at_b`
/// (`at_b` again when none is smaller): on the `first` shrink, the joint zone of the
/// corner the two make there (two straight pieces leaving it at that angle keep `w`
/// apart outside it), else `least`; the first that shrinks it by more than a hundredth.
///
/// A corner zone is tried once only. A path that leaves the cut end of a part along
/// the tangent to its clearance circle (a turn back) makes a corner whose joint zone
/// is always smaller than the cut (`w / (2 sin(t / 2)) < w / sin t`), so each corner
/// zone in turn would only shrink the cut by a few per cent; the least cut is the one
/// such a path keeps the rule with.
fn smaller_at_b(
    prefix: &Toolpath,
    path: &Toolpath,
    at_b: f64,
    w: f64,
    least: f64,
    first: bool,
) -> f64 {
    let corner = match (first, away(prefix, false), away(path, true)) {
        (true, Some(x), Some(y)) => zone_of_angle(angle_between(x, y), w).max(least),
        _ => least,
    };
    [corner, least]
        .into_iter()
        .find(|&z| z < 0.99 * at_b)
        .unwrap_or(at_b)
}

/// A leg whose environment or planner could not be set up around the beads.
fn failed_setup(why: &str) -> LegPlan {
    LegPlan::without_path(
        PlanStatus::Failed,
        format!("internal check: the leg's environment around the beads: {why}"),
        planning::PlanStats::default(),
    )
    .with_cause(Cause::InternalCheck)
}
