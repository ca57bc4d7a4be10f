//! Print planning: [`plan_print`], many structures over many layers. Convert, call the
//! core ([`beadpath_core::print::plan_print`]), convert.

use crate::convert::{
    metrics_dict, obstacles_from, packed_elements, points_array, points_from, reason_str,
    site_from, word,
};
use crate::errors::{bad_value, run_core, Stop};
use crate::plan::{leg_tuple, structure_options};
use beadpath_core::env::Environment;
use beadpath_core::metrics::Metrics;
use beadpath_core::planning::StructureOptions;
use beadpath_core::print::travel::Lift;
use beadpath_core::print::{
    plan_print as core_plan_print, Counts, Pass, PrintSettings, PrintStructure, Seam,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::collections::BTreeMap;

/// An obstacle set: `(circles, polygons, site)` as `plan` takes them.
type EnvIn<'py> = (
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Option<Bound<'py, PyAny>>,
);

/// A structure: `(vertices, closed, bead_width, clearance, first_layer, layers, groups)`.
type StructureIn<'py> = (Bound<'py, PyAny>, bool, f64, f64, usize, usize, Vec<usize>);

fn metrics_or_empty<'py>(py: Python<'py>, m: Option<&Metrics>) -> PyResult<Bound<'py, PyDict>> {
    match m {
        Some(m) => metrics_dict(py, m),
        None => Ok(PyDict::new(py)),
    }
}

fn counts_dict<'py>(py: Python<'py>, c: &Counts) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("strokes", c.strokes)?;
    d.set_item("starts", c.starts)?;
    d.set_item("travel_estimate", c.travel_estimate)?;
    Ok(d)
}

/// Plan a print; see `beadpath.plan_print` for the friendly front.
///
/// `envs` is a list of `(circles, polygons, site)` obstacle sets (as `plan` takes them),
/// `travel_groups` the set of each layer's travels, `structures` a list of
/// `(vertices, closed, bead_width, clearance, first_layer, layers, groups)` (`groups` the
/// set its beads meet in each of its layers). `seam` is `aligned`, `staggered` or a
/// vertex number; `lift` `never`, `when_needed` or `always`; `max_layer_shift` `None`
/// for a quarter of each stroke's bead width.
///
/// Returns a dict: `status`, `planner`, `params`, `setup_s`, `smooth`, `resolution`,
/// `fillet_radius`, `strokes` (dicts), `order`, `plans` (dicts with `legs` as `plan`'s
/// leg tuples), `layers` (dicts with `passes`: `("stroke", plan, start_vertex,
/// reversed)` or `("travel", start, goal, status, reason, cause, lift, points,
/// elements, length)`), `shifts` (tuples `(stroke, leg, layer, shift, limit)`),
/// `metrics`, `structure_metrics`, `before_join`, `after_join`.
#[pyfunction]
#[pyo3(signature = (width, height, envs, travel_groups, structures, planner, params, bead_width, seed=0, resolution=None, turn_tolerance=None, time_limit=None, smooth="none", fillet_radius=None, given_order=false, join=false, seam=None, lift="when_needed", travel_clearance=0.0, max_layer_shift=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_print<'py>(
    py: Python<'py>,
    width: f64,
    height: f64,
    envs: Vec<EnvIn<'py>>,
    travel_groups: Vec<usize>,
    structures: Vec<StructureIn<'py>>,
    planner: &str,
    params: BTreeMap<String, f64>,
    bead_width: f64,
    seed: u64,
    resolution: Option<f64>,
    turn_tolerance: Option<f64>,
    time_limit: Option<f64>,
    smooth: &str,
    fillet_radius: Option<f64>,
    given_order: bool,
    join: bool,
    seam: Option<Bound<'py, PyAny>>,
    lift: &str,
    travel_clearance: f64,
    max_layer_shift: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut sets = Vec::with_capacity(envs.len());
    for (c, p, s) in &envs {
        sets.push((obstacles_from(c, p)?, site_from(s.as_ref())?));
    }
    let mut structs = Vec::with_capacity(structures.len());
    for (i, (v, closed, w, c, first, layers, groups)) in structures.into_iter().enumerate() {
        structs.push(PrintStructure {
            vertices: points_from(&v, &format!("structures[{i}].vertices"))?,
            closed,
            bead_width: w,
            clearance: c,
            first_layer: first,
            layers,
            groups,
        });
    }
    let seam = match &seam {
        None => Seam::Aligned,
        Some(s) => {
            if let Ok(k) = s.extract::<usize>() {
                Seam::Vertex(k)
            } else {
                match s.extract::<String>().as_deref() {
                    Ok("aligned") => Seam::Aligned,
                    Ok("staggered") => Seam::Staggered,
                    _ => {
                        return Err(bad_value(
                            py,
                            "print.seam",
                            s.repr()?.to_string(),
                            "must be aligned, staggered or a vertex number >= 0",
                        ))
                    }
                }
            }
        }
    };
    let lift = match lift {
        "never" => Lift::Never,
        "when_needed" => Lift::WhenNeeded,
        "always" => Lift::Always,
        other => {
            return Err(bad_value(
                py,
                "print.travel.lift",
                format!("{other:?}"),
                "must be never, when_needed or always",
            ))
        }
    };
    let settings = PrintSettings {
        given_order,
        join,
        seam,
        lift,
        travel_clearance,
        max_layer_shift,
    };
    let given = StructureOptions {
        resolution,
        turn_tolerance,
        fillet_radius,
        time_limit,
    };
    let params: Vec<(String, f64)> = params.into_iter().collect();
    let (plan, options) = run_core(py, Stop::OnCancel, move |termination| {
        // the bead checks are the print's own (every stroke avoids the beads before it)
        let options = structure_options(
            (seed, smooth),
            &given,
            bead_width,
            (true, false),
            termination,
        )?;
        let envs = sets
            .into_iter()
            .map(|(obstacles, site)| Environment::with_site(width, height, 0.0, obstacles, &site))
            .collect::<Result<Vec<_>, _>>()?;
        let plan = core_plan_print(
            &envs,
            &travel_groups,
            &structs,
            planner,
            &params,
            &options,
            &settings,
        )?;
        Ok((plan, options))
    })?;
    let out = PyDict::new(py);
    out.set_item("status", word(py, plan.status.as_str()))?;
    out.set_item("planner", plan.planner)?;
    let params_out = PyDict::new(py);
    for (k, v) in plan.params.values() {
        params_out.set_item(*k, *v)?;
    }
    out.set_item("params", params_out)?;
    out.set_item("setup_s", plan.setup_s)?;
    out.set_item("smooth", word(py, options.smoothing.mode.as_str()))?;
    out.set_item("resolution", options.resolution)?;
    out.set_item("fillet_radius", options.fillet_radius())?;
    let strokes = PyList::empty(py);
    for s in &plan.strokes {
        let d = PyDict::new(py);
        d.set_item("vertices", points_array(py, &s.vertices))?;
        d.set_item("closed", s.closed)?;
        let parts: Vec<(usize, usize, bool)> = s
            .parts
            .iter()
            .map(|p| (p.structure, p.leg, p.reversed))
            .collect();
        d.set_item("parts", parts)?;
        d.set_item("bead_width", s.bead_width)?;
        d.set_item("clearance", s.clearance)?;
        d.set_item("first_layer", s.first_layer)?;
        d.set_item("layers", s.layers)?;
        strokes.append(d)?;
    }
    out.set_item("strokes", strokes)?;
    out.set_item("order", plan.order.clone())?;
    let plans = PyList::empty(py);
    for sp in &plan.plans {
        let d = PyDict::new(py);
        d.set_item("stroke", sp.stroke)?;
        d.set_item("layers", sp.layers.clone())?;
        d.set_item("group", sp.group)?;
        d.set_item("status", word(py, sp.plan.status.as_str()))?;
        d.set_item("metrics", metrics_or_empty(py, sp.plan.metrics.as_ref())?)?;
        let legs = sp
            .plan
            .legs
            .iter()
            .map(|l| leg_tuple(py, l))
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("legs", PyList::new(py, legs)?)?;
        plans.append(d)?;
    }
    out.set_item("plans", plans)?;
    let layers = PyList::empty(py);
    for l in &plan.layers {
        let d = PyDict::new(py);
        d.set_item("status", word(py, l.status.as_str()))?;
        d.set_item("metrics", metrics_or_empty(py, l.metrics.as_ref())?)?;
        d.set_item("travel_length", l.travel_length)?;
        d.set_item("travels", l.travels)?;
        d.set_item("lifts", l.lifts)?;
        let passes = PyList::empty(py);
        for p in &l.passes {
            let t: Bound<'py, PyTuple> = match p {
                Pass::Stroke {
                    plan,
                    start_vertex,
                    reversed,
                } => ("stroke", *plan, *start_vertex, *reversed).into_pyobject(py)?,
                Pass::Travel(t) => (
                    "travel",
                    (t.start.x, t.start.y),
                    (t.goal.x, t.goal.y),
                    word(py, t.plan.status.as_str()),
                    reason_str(py, &t.plan.reason),
                    word(py, t.plan.cause.as_str()),
                    t.lift,
                    points_array(py, &t.points),
                    packed_elements(py, &t.plan.path.elements),
                    t.length(),
                )
                    .into_pyobject(py)?,
            };
            passes.append(t)?;
        }
        d.set_item("passes", passes)?;
        layers.append(d)?;
    }
    out.set_item("layers", layers)?;
    let shifts: Vec<(usize, usize, usize, f64, f64)> = plan
        .shifts
        .iter()
        .map(|s| (s.stroke, s.leg, s.layer, s.shift, s.limit))
        .collect();
    out.set_item("shifts", shifts)?;
    out.set_item("metrics", metrics_or_empty(py, plan.metrics.as_ref())?)?;
    let per = PyList::empty(py);
    for m in &plan.structure_metrics {
        per.append(metrics_or_empty(py, m.as_ref())?)?;
    }
    out.set_item("structure_metrics", per)?;
    out.set_item("before_join", counts_dict(py, &plan.before_join)?)?;
    out.set_item("after_join", counts_dict(py, &plan.after_join)?)?;
    Ok(out)
}
