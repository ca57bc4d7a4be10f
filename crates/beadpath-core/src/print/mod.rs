//! A print: many structures, many layers, and the moves between them.
//!
//! [`plan_print`] turns the structures into strokes ([`strokes`]: shared points,
//! T junctions, joining), orders them ([`order`]), plans every stroke around the
//! obstacles of its layers and the beads printed before it in the layer (each stroke
//! once per distinct situation: the obstacles it meets and the strokes planned before
//! it), checks how far a stroke moves between layers ([`shift`]), and plans the travels
//! of every layer around its obstacles and wet beads ([`travel`]).
//!
//! The layers' obstacles come as environments (`envs`, built by the caller from the
//! obstacles' heights): each structure names, per layer it is printed in, the
//! environment its beads meet; each layer names the one its travels meet. With one
//! environment for all (the default layer mode of walls) every stroke is planned once.

pub mod order;
pub mod shift;
pub mod strokes;
pub mod travel;

use crate::crossing::BeadLeg;
use crate::env::Environment;
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::metrics::{aggregate, Metrics};
use crate::planning::{self, PlanStatus};
use crate::structure::{plan_legs_among, prepare, PlanOptions, Structure, StructurePlan};
use std::collections::HashMap;
use travel::{Lift, TravelPlan, Travels};

/// A structure of a print.
#[derive(Clone, Debug)]
pub struct PrintStructure {
    /// Design vertices in print order.
    pub vertices: Vec<Point>,
    /// True for a closed structure.
    pub closed: bool,
    /// Bead width (mm).
    pub bead_width: f64,
    /// Clearance (mm) of its centre line from the obstacles.
    pub clearance: f64,
    /// The first layer it is printed in.
    pub first_layer: usize,
    /// How many layers it is printed in.
    pub layers: usize,
    /// Per layer it is printed in (`layers` of them), the index of the environment its
    /// beads meet there.
    pub groups: Vec<usize>,
}

/// Where a closed stroke starts in each layer (and which way an open one runs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seam {
    /// The same vertex (direction) every layer.
    Aligned,
    /// A closed stroke starts one vertex later each layer; odd layers run the print
    /// order backwards, open strokes reversed.
    Staggered,
    /// Every closed stroke starts at this vertex (modulo its count).
    Vertex(usize),
}

/// The print's settings besides the planner's.
#[derive(Clone, Debug)]
pub struct PrintSettings {
    /// Keep the structures' order (open ones forwards, closed ones from vertex 0).
    pub given_order: bool,
    /// Join the structures that meet into as few strokes as possible.
    pub join: bool,
    /// The seam rule.
    pub seam: Seam,
    /// When travels lift over the beads.
    pub lift: Lift,
    /// The nozzle's clearance (mm) during travels, from obstacles and bead edges.
    pub travel_clearance: f64,
    /// The largest shift (mm) of a stroke between consecutive layers; `None`: a
    /// quarter of its bead width.
    pub max_layer_shift: Option<f64>,
}

/// Where a stroke's leg comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StrokePart {
    /// Index of the structure.
    pub structure: usize,
    /// Index of the structure's leg (split legs give several parts with one index).
    pub leg: usize,
    /// True when the stroke runs it from its goal to its start.
    pub reversed: bool,
}

/// One continuous bead.
#[derive(Clone, Debug)]
pub struct Stroke {
    /// Design vertices in print order.
    pub vertices: Vec<Point>,
    /// True when it ends where it starts.
    pub closed: bool,
    /// Where each of its legs comes from.
    pub parts: Vec<StrokePart>,
    /// Bead width (mm).
    pub bead_width: f64,
    /// Clearance (mm).
    pub clearance: f64,
    /// First layer.
    pub first_layer: usize,
    /// Layer count.
    pub layers: usize,
}

impl Stroke {
    /// True when it is printed in layer `k`.
    #[must_use]
    pub fn in_layer(&self, k: usize) -> bool {
        k >= self.first_layer && k < self.first_layer + self.layers
    }

    /// The legs as `(start, goal)` design points.
    #[must_use]
    pub fn legs(&self) -> Vec<(Point, Point)> {
        self.structure().legs()
    }

    fn structure(&self) -> Structure {
        Structure {
            vertices: self.vertices.clone(),
            closed: self.closed,
        }
    }

    /// Its first and last point when printed from `start_vertex` (closed) or, open,
    /// backwards when `reversed`.
    #[must_use]
    pub fn ends(&self, start_vertex: usize, reversed: bool) -> (Point, Point) {
        let v = &self.vertices;
        if self.closed {
            (v[start_vertex], v[start_vertex])
        } else if reversed {
            (v[v.len() - 1], v[0])
        } else {
            (v[0], v[v.len() - 1])
        }
    }
}

/// A stroke's plan for the layers that share its situation.
#[derive(Clone, Debug)]
pub struct StrokePlan {
    /// Index of the stroke.
    pub stroke: usize,
    /// The layers it is printed in.
    pub layers: Vec<usize>,
    /// The environment (index into `envs`) it was planned among.
    pub group: usize,
    /// The planned legs (in the stroke's own order).
    pub plan: StructurePlan,
}

/// One item of a layer.
#[derive(Clone, Debug)]
pub enum Pass {
    /// A stroke printed with plan `plan`, from `start_vertex` (closed) or backwards
    /// (`reversed`, open).
    Stroke {
        /// Index into [`PrintPlan::plans`].
        plan: usize,
        /// The vertex a closed stroke starts at.
        start_vertex: usize,
        /// True when an open stroke runs backwards.
        reversed: bool,
    },
    /// A move without printing.
    Travel(TravelPlan),
}

/// A planned layer.
#[derive(Clone, Debug)]
pub struct LayerPlan {
    /// Strokes and travels in print order.
    pub passes: Vec<Pass>,
    /// `Exact` when every stroke plan and travel of it is.
    pub status: PlanStatus,
    /// The aggregate of its strokes' exact legs.
    pub metrics: Option<Metrics>,
    /// Total travel length (mm).
    pub travel_length: f64,
    /// Number of travels with a length.
    pub travels: usize,
    /// Number of lifted travels.
    pub lifts: usize,
}

/// A leg that moves more than the limit between two layers.
#[derive(Clone, Copy, Debug)]
pub struct Shift {
    /// Index of the stroke.
    pub stroke: usize,
    /// Index of the stroke's leg.
    pub leg: usize,
    /// The upper layer.
    pub layer: usize,
    /// The shift (mm, an upper bound; [`shift::shift_bound`]).
    pub shift: f64,
    /// The limit (mm).
    pub limit: f64,
}

/// Counts of a print's strokes, pump starts and straight-line travel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Counts {
    /// Strokes per print (each printed in its layers).
    pub strokes: usize,
    /// Pump starts over all layers.
    pub starts: usize,
    /// Straight-line length (mm) of the moves between strokes over all layers.
    pub travel_estimate: f64,
}

/// A planned print.
#[derive(Clone, Debug)]
pub struct PrintPlan {
    /// The leg planner's registry name.
    pub planner: &'static str,
    /// Its resolved parameters.
    pub params: planning::Params,
    /// `Exact` when everything is; else `Infeasible` when some part is; else `Failed`.
    pub status: PlanStatus,
    /// The strokes.
    pub strokes: Vec<Stroke>,
    /// The order of the strokes (their indices, layer 0).
    pub order: Vec<usize>,
    /// The stroke plans.
    pub plans: Vec<StrokePlan>,
    /// The layers.
    pub layers: Vec<LayerPlan>,
    /// The legs that move more than the limit between layers.
    pub shifts: Vec<Shift>,
    /// The aggregate over every layer's legs.
    pub metrics: Option<Metrics>,
    /// Per structure, the aggregate over its legs in every layer.
    pub structure_metrics: Vec<Option<Metrics>>,
    /// Without joining (one stroke per structure, its own tour).
    pub before_join: Counts,
    /// As planned.
    pub after_join: Counts,
    /// Time of the planners' preparations (s).
    pub setup_s: f64,
}

/// What a travel depends on: its layer's obstacle set, its ends (bits) and the passes
/// printed before it in the layer.
type TravelKey = (usize, [u64; 4], Vec<(usize, usize, bool)>);

/// The layers' passes before travels: per layer, `(stroke, start_vertex, reversed)` in
/// print order.
fn layout(
    strokes: &[Stroke],
    tour: &order::Tour,
    seam: Seam,
    layers: usize,
) -> Vec<Vec<(usize, usize, bool)>> {
    (0..layers)
        .map(|k| {
            let mut row: Vec<(usize, usize, bool)> = tour
                .choices
                .iter()
                .filter(|c| strokes[c.stroke].in_layer(k))
                .map(|c| {
                    let s = &strokes[c.stroke];
                    if s.closed {
                        let n = s.vertices.len();
                        let sv = match seam {
                            Seam::Staggered => (c.entry + k) % n,
                            _ => c.entry,
                        };
                        (c.stroke, sv, false)
                    } else {
                        let back = c.entry == 1;
                        let flip = seam == Seam::Staggered && k % 2 == 1;
                        (c.stroke, 0, back != flip)
                    }
                })
                .collect();
            if seam == Seam::Staggered && k % 2 == 1 {
                row.reverse();
            }
            row
        })
        .collect()
}

/// The straight-line length of the moves between the passes of `rows`, layer to layer.
fn estimate(strokes: &[Stroke], rows: &[Vec<(usize, usize, bool)>]) -> f64 {
    let mut at: Option<Point> = None;
    let mut total = 0.0;
    for row in rows {
        for &(s, sv, back) in row {
            let (a, b) = strokes[s].ends(sv, back);
            if let Some(p) = at {
                total += (a - p).norm();
            }
            at = Some(b);
        }
    }
    total
}

/// Plan a print (see the module docs). `envs` are the obstacle environments (their
/// clearance is replaced by each stroke's and by the travel clearance), `travel_groups`
/// the environment of each layer's travels (its length is the number of layers).
///
/// # Errors
/// [`Error::UnknownPlanner`], or [`Error::InvalidInput`] naming the field (a structure
/// outside the workspace, a group index out of range, a bad parameter).
#[allow(clippy::too_many_lines)]
pub fn plan_print(
    envs: &[Environment],
    travel_groups: &[usize],
    structures: &[PrintStructure],
    planner: &str,
    params: &[(String, f64)],
    options: &PlanOptions,
    settings: &PrintSettings,
) -> Result<PrintPlan> {
    let spec = planning::find(planner)?;
    let (params, mut p) = spec.instantiate(params)?;
    options.validate()?;
    validate(envs, travel_groups, structures, settings)?;
    let layers = travel_groups.len();
    let (width, height) = (envs[0].width(), envs[0].height());
    // the strokes and their order, and the same without joining for the counts
    let strokes = strokes::strokes(structures, settings.join);
    let seam_vertex = match settings.seam {
        Seam::Vertex(k) => Some(k),
        _ => None,
    };
    let most = strokes
        .iter()
        .map(|s| s.first_layer + s.layers)
        .max()
        .unwrap_or(0);
    let tour = order::tour(&strokes, settings.given_order, seam_vertex, most.max(1));
    let rows = layout(&strokes, &tour, settings.seam, layers);
    let counts = |strokes: &[Stroke], rows: &[Vec<(usize, usize, bool)>]| Counts {
        strokes: strokes.len(),
        starts: rows.iter().map(Vec::len).sum(),
        travel_estimate: estimate(strokes, rows),
    };
    let after_join = counts(&strokes, &rows);
    let before_join = if settings.join {
        let single = strokes::strokes(structures, false);
        let t = order::tour(&single, settings.given_order, seam_vertex, most.max(1));
        counts(&single, &layout(&single, &t, settings.seam, layers))
    } else {
        after_join
    };
    // the group of a stroke in layer k: its first structure's
    let group_of = |s: &Stroke, k: usize| -> usize {
        let st = &structures[s.parts[0].structure];
        st.groups[k - st.first_layer]
    };
    // environments by (group, clearance)
    let mut with_c: HashMap<(usize, u64), Environment> = HashMap::new();
    let mut env_for = |g: usize, c: f64| -> Result<Environment> {
        if let Some(e) = with_c.get(&(g, c.to_bits())) {
            return Ok(e.clone());
        }
        let e = envs[g].with_clearance(c)?;
        with_c.insert((g, c.to_bits()), e.clone());
        Ok(e)
    };
    // stroke plans, in the tour's order per layer (the print direction does not change
    // them: the bead rule is symmetric)
    let mut plans: Vec<StrokePlan> = Vec::new();
    let mut memo: HashMap<(usize, usize, Vec<usize>), usize> = HashMap::new();
    let mut last_plan: HashMap<usize, usize> = HashMap::new();
    let mut plan_of_layer: Vec<HashMap<usize, usize>> = vec![HashMap::new(); layers];
    let mut setup_s = 0.0;
    for (k, in_layer) in plan_of_layer.iter_mut().enumerate() {
        let mut before: Vec<usize> = Vec::new();
        for c in tour
            .choices
            .iter()
            .filter(|c| strokes[c.stroke].in_layer(k))
        {
            let s = &strokes[c.stroke];
            let g = group_of(s, k);
            let key = (c.stroke, g, before.clone());
            // the plan of the layer below when it still keeps the rule here (a stroke that
            // stopped or started elsewhere does not move the others)
            let below = k
                .checked_sub(1)
                .and_then(|b| last_plan.get(&c.stroke).filter(|_| s.in_layer(b)))
                .copied()
                .filter(|&id| plans[id].group == g && fits(&plans, &strokes, &before, id));
            let id = if let Some(&id) = memo.get(&key) {
                id
            } else if let Some(id) = below {
                memo.insert(key, id);
                id
            } else {
                let env = env_for(g, s.clearance)?;
                // the last stroke's legs left the planner on environments of their own
                setup_s += prepare(&env, &mut *p, options)?;
                let mut names = Vec::new();
                let mut earlier: Vec<BeadLeg> = Vec::new();
                for &q in &before {
                    let qs = &strokes[plans[q].stroke];
                    for (j, (leg, ends)) in plans[q].plan.legs.iter().zip(qs.legs()).enumerate() {
                        if leg.plan.status == PlanStatus::Exact {
                            earlier.push(BeadLeg {
                                path: &leg.plan.path,
                                ends,
                                width: qs.bead_width,
                            });
                            names.push(format!("stroke {} leg {j}", plans[q].stroke));
                        }
                    }
                }
                let mut opts = options.clone();
                opts.bead_width = Some(s.bead_width);
                opts.avoid_beads = true;
                let plan = plan_legs_among(
                    &env,
                    &s.structure(),
                    (spec.name, params.clone()),
                    &mut *p,
                    0.0,
                    &opts,
                    &earlier,
                    &names,
                    None,
                );
                plans.push(StrokePlan {
                    stroke: c.stroke,
                    layers: Vec::new(),
                    group: g,
                    plan,
                });
                memo.insert(key, plans.len() - 1);
                plans.len() - 1
            };
            plans[id].layers.push(k);
            in_layer.insert(c.stroke, id);
            last_plan.insert(c.stroke, id);
            before.push(id);
        }
    }
    // shifts between consecutive layers
    let mut shifts = Vec::new();
    for (si, s) in strokes.iter().enumerate() {
        let limit = settings.max_layer_shift.unwrap_or(0.25 * s.bead_width);
        let step = (0.25 * limit)
            .max(1e-6 * (width + height))
            .min(options.resolution);
        for k in s.first_layer + 1..(s.first_layer + s.layers).min(layers) {
            let (Some(&a), Some(&b)) = (plan_of_layer[k - 1].get(&si), plan_of_layer[k].get(&si))
            else {
                continue;
            };
            if a == b {
                continue;
            }
            for (j, (la, lb)) in plans[a]
                .plan
                .legs
                .iter()
                .zip(&plans[b].plan.legs)
                .enumerate()
            {
                if la.plan.status != PlanStatus::Exact || lb.plan.status != PlanStatus::Exact {
                    continue;
                }
                let d = shift::shift_bound(&la.plan.path, &lb.plan.path, step);
                if d > limit {
                    shifts.push(Shift {
                        stroke: si,
                        leg: j,
                        layer: k,
                        shift: d,
                        limit,
                    });
                }
            }
        }
    }
    // travels, layer by layer
    let mut travels = Travels::new(options)?;
    let mut travel_memo: HashMap<TravelKey, TravelPlan> = HashMap::new();
    let mut last_travel: HashMap<(usize, [u64; 4]), (TravelPlan, Vec<usize>)> = HashMap::new();
    let mut out_layers: Vec<LayerPlan> = Vec::with_capacity(layers);
    let mut at: Option<Point> = None;
    for (k, row) in rows.iter().enumerate() {
        let tenv = env_for(travel_groups[k], settings.travel_clearance)?;
        let mut passes = Vec::with_capacity(2 * row.len());
        let mut printed: Vec<(usize, usize, bool)> = Vec::new();
        for &(si, sv, back) in row {
            let s = &strokes[si];
            let id = plan_of_layer[k][&si];
            let (a, b) = s.ends(sv, back);
            if let Some(from) = at {
                let key = (
                    travel_groups[k],
                    [
                        from.x.to_bits(),
                        from.y.to_bits(),
                        a.x.to_bits(),
                        a.y.to_bits(),
                    ],
                    printed.clone(),
                );
                let t = if let Some(t) = travel_memo.get(&key) {
                    t.clone()
                } else {
                    let mut wet: Vec<BeadLeg> = Vec::new();
                    for &(q, _, _) in &printed {
                        let qs = &strokes[plans[q].stroke];
                        for (leg, ends) in plans[q].plan.legs.iter().zip(qs.legs()) {
                            wet.push(BeadLeg {
                                path: &leg.plan.path,
                                ends,
                                width: qs.bead_width,
                            });
                        }
                    }
                    // the travel between the same points of an earlier layer, when it
                    // still holds: a move that keeps its clearance from these beads, or
                    // a lift over beads that include those it was lifted over
                    let ids: Vec<usize> = printed.iter().map(|p| p.0).collect();
                    let ends_key = (travel_groups[k], key.1);
                    let earlier = last_travel.get(&ends_key).filter(|(t, was)| {
                        if t.lift {
                            was.iter().all(|q| ids.contains(q))
                        } else {
                            travels.still_clear(&tenv, &wet, t)
                        }
                    });
                    let t = match earlier {
                        Some((t, _)) => t.clone(),
                        None => travels.plan(&tenv, &wet, (from, a), settings.lift),
                    };
                    last_travel.insert(ends_key, (t.clone(), ids));
                    travel_memo.insert(key, t.clone());
                    t
                };
                if t.start != t.goal {
                    passes.push(Pass::Travel(t));
                }
            }
            passes.push(Pass::Stroke {
                plan: id,
                start_vertex: sv,
                reversed: back,
            });
            printed.push((id, sv, back));
            at = Some(b);
        }
        out_layers.push(layer_plan(passes, &plans));
    }
    // metrics: per structure over all layers, and the whole print
    let mut per_structure: Vec<Vec<Metrics>> = vec![Vec::new(); structures.len()];
    let mut all: Vec<Metrics> = Vec::new();
    for layer in &out_layers {
        for pass in &layer.passes {
            if let Pass::Stroke { plan, .. } = pass {
                let sp = &plans[*plan];
                for (leg, part) in sp.plan.legs.iter().zip(&strokes[sp.stroke].parts) {
                    if let Some(m) = leg.metrics {
                        per_structure[part.structure].push(m);
                        all.push(m);
                    }
                }
            }
        }
    }
    let exact = out_layers.iter().all(|l| l.status == PlanStatus::Exact) && shifts.is_empty();
    let infeasible = !shifts.is_empty()
        || out_layers
            .iter()
            .any(|l| l.status == PlanStatus::Infeasible);
    let _ = (width, height);
    Ok(PrintPlan {
        planner: spec.name,
        params,
        status: if exact {
            PlanStatus::Exact
        } else if infeasible {
            PlanStatus::Infeasible
        } else {
            PlanStatus::Failed
        },
        order: tour.choices.iter().map(|c| c.stroke).collect(),
        strokes,
        plans,
        layers: out_layers,
        shifts,
        metrics: aggregate(&all),
        structure_metrics: per_structure.iter().map(|m| aggregate(m)).collect(),
        before_join,
        after_join,
        setup_s,
    })
}

/// The beads of stroke plans `ids`, each leg with its design ends and width.
fn beads_of<'a>(plans: &'a [StrokePlan], strokes: &[Stroke], ids: &[usize]) -> Vec<BeadLeg<'a>> {
    let mut out = Vec::new();
    for &q in ids {
        let s = &strokes[plans[q].stroke];
        for (leg, ends) in plans[q].plan.legs.iter().zip(s.legs()) {
            if leg.plan.status == PlanStatus::Exact {
                out.push(BeadLeg {
                    path: &leg.plan.path,
                    ends,
                    width: s.bead_width,
                });
            }
        }
    }
    out
}

/// True when plan `id` keeps the bead rule with the plans `before` (printed before it).
fn fits(plans: &[StrokePlan], strokes: &[Stroke], before: &[usize], id: usize) -> bool {
    if before.is_empty() {
        return true;
    }
    let mut ids = before.to_vec();
    ids.push(id);
    crate::crossing::first_overlap_among(&beads_of(plans, strokes, &ids)).is_none()
}

/// A layer's status, metrics and travel counts from its passes.
fn layer_plan(passes: Vec<Pass>, plans: &[StrokePlan]) -> LayerPlan {
    let mut metrics = Vec::new();
    let (mut exact, mut infeasible) = (true, false);
    let (mut travel_length, mut travels, mut lifts) = (0.0, 0, 0);
    for pass in &passes {
        let status = match pass {
            Pass::Stroke { plan, .. } => {
                metrics.extend(plans[*plan].plan.legs.iter().filter_map(|l| l.metrics));
                plans[*plan].plan.status
            }
            Pass::Travel(t) => {
                travel_length += t.length();
                travels += 1;
                lifts += usize::from(t.lift);
                t.plan.status
            }
        };
        exact &= status == PlanStatus::Exact;
        infeasible |= status == PlanStatus::Infeasible;
    }
    LayerPlan {
        passes,
        status: if exact {
            PlanStatus::Exact
        } else if infeasible {
            PlanStatus::Infeasible
        } else {
            PlanStatus::Failed
        },
        metrics: aggregate(&metrics),
        travel_length,
        travels,
        lifts,
    }
}

/// Most stroke passes of a print (every structure once per layer it is printed in):
/// the result holds a pass, and a travel, for each.
pub const MAX_PASSES: usize = 1_000_000;

/// The input rules of [`plan_print`].
fn validate(
    envs: &[Environment],
    travel_groups: &[usize],
    structures: &[PrintStructure],
    settings: &PrintSettings,
) -> Result<()> {
    if envs.is_empty() {
        return Err(Error::invalid("envs", "[]", "a print needs an environment"));
    }
    if structures.is_empty() {
        return Err(Error::invalid(
            "structures",
            "[]",
            "a print needs a structure",
        ));
    }
    let layers = travel_groups.len();
    if let Some((k, &g)) = travel_groups
        .iter()
        .enumerate()
        .find(|(_, &g)| g >= envs.len())
    {
        return Err(Error::invalid(
            format!("travel_groups[{k}]"),
            g,
            format!("no such environment (there are {})", envs.len()),
        ));
    }
    let passes: usize = structures.iter().map(|s| s.layers).sum();
    if passes > MAX_PASSES {
        return Err(Error::ResourceLimit {
            field: "structures[*].layers".into(),
            value: format!("{} structures", structures.len()),
            needed: format!("{passes} stroke passes (structures times their layers)"),
            limit: format!("{MAX_PASSES}"),
        });
    }
    let (w, h) = (envs[0].width(), envs[0].height());
    for (i, s) in structures.iter().enumerate() {
        let st = Structure {
            vertices: s.vertices.clone(),
            closed: s.closed,
        };
        st.check_in(w, h).map_err(|e| rename(e, i))?;
        for (name, v) in [("bead_width", s.bead_width), ("clearance", s.clearance)] {
            let ok = v.is_finite() && (v > 0.0 || (name == "clearance" && v >= 0.0));
            if !ok {
                return Err(Error::invalid(
                    format!("structures[{i}].{name}"),
                    v,
                    "must be finite and > 0",
                ));
            }
        }
        if s.layers == 0 || s.first_layer + s.layers > layers {
            return Err(Error::invalid(
                format!("structures[{i}].layers"),
                s.layers,
                format!(
                    "layers {}..{} are not all in the print's {layers} layers",
                    s.first_layer,
                    s.first_layer + s.layers
                ),
            ));
        }
        if s.groups.len() != s.layers {
            return Err(Error::invalid(
                format!("structures[{i}].groups"),
                s.groups.len(),
                format!("needs one environment per layer ({})", s.layers),
            ));
        }
        if let Some(&g) = s.groups.iter().find(|&&g| g >= envs.len()) {
            return Err(Error::invalid(
                format!("structures[{i}].groups"),
                g,
                format!("no such environment (there are {})", envs.len()),
            ));
        }
    }
    let c = settings.travel_clearance;
    if !(c.is_finite() && c >= 0.0) {
        return Err(Error::invalid(
            "print.travel.clearance",
            c,
            "must be finite and >= 0",
        ));
    }
    if let Some(m) = settings.max_layer_shift {
        if !(m.is_finite() && m >= 0.0) {
            return Err(Error::invalid(
                "print.max_layer_shift",
                m,
                "must be finite and >= 0",
            ));
        }
    }
    Ok(())
}

/// A structure rule's error with `structure.` named as `structures[i].`.
fn rename(e: Error, i: usize) -> Error {
    match e {
        Error::InvalidInput {
            field,
            value,
            reason,
        } => Error::InvalidInput {
            field: field.replacen("structure.", &format!("structures[{i}]."), 1),
            value,
            reason,
        },
        other => other,
    }
}
