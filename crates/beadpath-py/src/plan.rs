//! Structure planning: [`plan`] (the one plan entry point) and [`check_scene`] (the
//! scene rules of a structure). Convert, call the core, convert.

use crate::convert::{
    metrics_dict, obstacles_from, packed_elements, packed_elements_buffer, points_array,
    points_buffer, points_from, reason_str, site_from, stats_dict, word,
};
use crate::errors::{run_core, to_py_err, Stop};
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::path::Element;
use beadpath_core::planners::grid::GRID_PARAMS;
use beadpath_core::planning::StructureOptions;
use beadpath_core::planning::Termination;
use beadpath_core::smooth::SmoothMode;
use beadpath_core::structure::{plan_structure, LegResult, PlanOptions, Structure, StructurePlan};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::collections::BTreeMap;

/// How a plan's points and elements cross to Python: numpy arrays (`Array`: a
/// `Site`'s plans and a print's) or buffers of `f64` rows that need no numpy (`Buffer`:
/// `plan`'s, see `convert::buffer_of_rows`), the same values either way.
#[derive(Clone, Copy)]
pub(crate) enum Rows {
    Array,
    Buffer,
}

impl Rows {
    /// `pts` as a `(k, 2)` array or buffer.
    fn points<'py>(self, py: Python<'py>, pts: &[Point]) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Rows::Array => Ok(points_array(py, pts).into_any()),
            Rows::Buffer => points_buffer(py, pts),
        }
    }

    /// `elements` as packed rows, `(n, 6)`, in an array or a buffer.
    fn elements<'py>(self, py: Python<'py>, elements: &[Element]) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Rows::Array => Ok(packed_elements(py, elements).into_any()),
            Rows::Buffer => packed_elements_buffer(py, elements),
        }
    }
}

/// One leg as the tuple `(start, goal, status, reason, points, elements, metrics,
/// stats, runtime_s, smooth_s, cause)`: `LegResult`'s fields after `index`, in
/// Python's order, with `elements` packed rows and `metrics` `None` without a path;
/// points and elements as numpy arrays.
pub(crate) fn leg_tuple<'py>(py: Python<'py>, leg: &LegResult) -> PyResult<Bound<'py, PyTuple>> {
    leg_tuple_as(py, leg, Rows::Array)
}

/// [`leg_tuple`] with the points and elements in the form `rows` says.
fn leg_tuple_as<'py>(
    py: Python<'py>,
    leg: &LegResult,
    rows: Rows,
) -> PyResult<Bound<'py, PyTuple>> {
    let metrics = leg
        .metrics
        .as_ref()
        .map(|m| metrics_dict(py, m))
        .transpose()?;
    (
        (leg.start.x, leg.start.y),
        (leg.goal.x, leg.goal.y),
        word(py, leg.plan.status.as_str()),
        reason_str(py, &leg.plan.reason),
        rows.points(py, &leg.points)?,
        rows.elements(py, &leg.plan.path.elements)?,
        metrics,
        stats_dict(py, &leg.plan.stats)?,
        leg.runtime_s,
        leg.smooth_s,
        word(py, leg.plan.cause.as_str()),
    )
        .into_pyobject(py)
}

/// Plan a structure leg by leg; see `beadpath.plan` for the friendly front.
///
/// `circles` is a list of `(x, y, radius)` or an (n, 3) array, each polygon and
/// `vertices` a list of `(x, y)` or an (n, 2) array. `smooth` is `none`, `shortcut`,
/// `fillet` or `both`. `resolution`, `turn_tolerance`, `time_limit` and
/// `fillet_radius` left `None` take the core's defaults (see `option_specs`: the bead
/// width, 1e-6 deg, none, half the bead width). With `check_overlap` a leg whose bead
/// overlaps bead printed elsewhere in the structure is `failed` (`self_crossing`). With
/// `avoid_beads` each leg is planned around the beads printed before it (and checked,
/// whatever `check_overlap` says). `site` is `(regions, polylines, rasters)` (see
/// `site_from`), lowered by the core.
/// Ctrl-C stops the plan (`KeyboardInterrupt`).
///
/// Returns `(status, planner, params, setup_s, smooth, resolution, fillet_radius,
/// metrics, legs, toolpath_points, toolpath_elements)`: `fillet_radius` `None` unless
/// the smoothing fillets, `metrics` a dict (empty when no leg is exact), each leg a
/// tuple (see `leg_tuple`), the toolpath the exact legs concatenated (points (k, 2),
/// elements packed rows). Points and elements (the legs' too) are `memoryview`s of
/// `f64` rows, not numpy arrays (see `convert::buffer_of_rows`): a plan imports no numpy.
#[pyfunction]
#[pyo3(signature = (width, height, clearance, bead_width, circles, polygons, vertices, closed, planner, params, seed=0, resolution=None, turn_tolerance=None, time_limit=None, smooth="none", fillet_radius=None, check_overlap=true, avoid_beads=false, site=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan<'py>(
    py: Python<'py>,
    width: f64,
    height: f64,
    clearance: f64,
    bead_width: f64,
    circles: Bound<'py, PyAny>,
    polygons: Bound<'py, PyAny>,
    vertices: Bound<'py, PyAny>,
    closed: bool,
    planner: &str,
    params: BTreeMap<String, f64>,
    seed: u64,
    resolution: Option<f64>,
    turn_tolerance: Option<f64>,
    time_limit: Option<f64>,
    smooth: &str,
    fillet_radius: Option<f64>,
    check_overlap: bool,
    avoid_beads: bool,
    site: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let obstacles = obstacles_from(&circles, &polygons)?;
    let site = site_from(site.as_ref())?;
    let vertices = points_from(&vertices, "structure.vertices")?;
    let given = StructureOptions {
        resolution,
        turn_tolerance,
        fillet_radius,
        time_limit,
    };
    let params: Vec<(String, f64)> = params.into_iter().collect();
    let discs = obstacles
        .iter()
        .all(|o| matches!(o, Obstacle::Circle { .. }));
    let count = vertices.len() + obstacles.len();
    let small = discs && site.is_empty() && !avoid_beads;
    let stop = if small && grid_work(planner, width, height, &params, count) <= INLINE_WORK {
        Stop::Never
    } else {
        Stop::OnCancel
    };
    let (plan, options) = run_core(py, stop, move |termination| {
        let options = structure_options(
            (seed, smooth),
            &given,
            bead_width,
            (check_overlap, avoid_beads),
            termination,
        )?;
        let env = Environment::with_site(width, height, clearance, obstacles, &site)?;
        let structure = Structure { vertices, closed };
        let plan = plan_structure(&env, &structure, planner, &params, &options)?;
        Ok((plan, options))
    })?;
    plan_tuple_as(py, &plan, &options, Rows::Buffer)
}

/// Grid plans of at most this much work (lattice nodes times legs and discs, see
/// [`grid_work`]) run on the calling thread: they finish well within the 25 ms poll of
/// a watched call, and a watched call starts a thread (20 to 90 µs on the test machine,
/// as long as a whole headline plan). Every other plan (another planner, polygons or
/// site obstacles, beads avoided, a larger lattice) runs watched, so that Ctrl-C stops it.
const INLINE_WORK: f64 = (1u64 << 22) as f64;

/// The lattice nodes of a plan by a grid planner (`dijkstra`, `astar`) times `count`
/// (its legs plus its discs: each leg searches the lattice at most once, each disc is
/// stamped on it at most once): the bound of its work. Infinite for another planner or
/// a grid size that is not a number > 0 (the core names it).
fn grid_work(
    planner: &str,
    width: f64,
    height: f64,
    params: &[(String, f64)],
    count: usize,
) -> f64 {
    if !matches!(planner, "dijkstra" | "astar") {
        return f64::INFINITY;
    }
    let size = params
        .iter()
        .find(|(k, _)| k == "grid_size")
        .map_or(GRID_PARAMS[0].default, |&(_, v)| v);
    let nodes = (width / size).ceil().max(1.0) * (height / size).ceil().max(1.0);
    let work = nodes * count as f64;
    if size > 0.0 && work.is_finite() {
        work
    } else {
        f64::INFINITY
    }
}

/// The options of a structure plan: the seed and smoothing mode, the structure options
/// resolved for `bead_width`, the bead checks (`check_overlap`, `avoid_beads`; avoiding
/// implies the check) and the termination.
///
/// # Errors
/// An unknown smoothing mode or an option out of its range.
pub(crate) fn structure_options(
    (seed, smooth): (u64, &str),
    given: &StructureOptions,
    bead_width: f64,
    (check_overlap, avoid_beads): (bool, bool),
    termination: Termination,
) -> beadpath_core::Result<PlanOptions> {
    let mode = SmoothMode::parse(smooth)?;
    let mut options = PlanOptions::new(seed, mode, &given.resolve(bead_width)?, termination);
    options.avoid_beads = avoid_beads;
    if !check_overlap && !avoid_beads {
        options.bead_width = None;
    }
    Ok(options)
}

/// A structure plan as `plan` returns it: `(status, planner, params, setup_s, smooth,
/// resolution, fillet_radius, metrics, legs, toolpath_points, toolpath_elements)`, its
/// points and elements numpy arrays (a `Site`'s plans).
pub(crate) fn plan_tuple<'py>(
    py: Python<'py>,
    plan: &StructurePlan,
    options: &PlanOptions,
) -> PyResult<Bound<'py, PyTuple>> {
    plan_tuple_as(py, plan, options, Rows::Array)
}

/// [`plan_tuple`] with the points and elements in the form `rows` says.
fn plan_tuple_as<'py>(
    py: Python<'py>,
    plan: &StructurePlan,
    options: &PlanOptions,
    rows: Rows,
) -> PyResult<Bound<'py, PyTuple>> {
    let params_out = PyDict::new(py);
    for (k, v) in plan.params.values() {
        params_out.set_item(*k, *v)?;
    }
    let metrics = match &plan.metrics {
        Some(m) => metrics_dict(py, m)?,
        None => PyDict::new(py),
    };
    let legs = plan
        .legs
        .iter()
        .map(|leg| leg_tuple_as(py, leg, rows))
        .collect::<PyResult<Vec<_>>>()?;
    (
        word(py, plan.status.as_str()),
        plan.planner,
        params_out,
        plan.setup_s,
        word(py, options.smoothing.mode.as_str()),
        options.resolution,
        options.fillet_radius(),
        metrics,
        PyList::new(py, legs)?,
        rows.points(py, &plan.toolpath_points)?,
        rows.elements(py, &plan.toolpath.elements)?,
    )
        .into_pyobject(py)
}

/// Check a scene's structure against its workspace (the core's scene rules: enough
/// vertices, each in the workspace, no repeated vertex); raises `InvalidInputError`
/// with the field, value and reason.
#[pyfunction]
pub fn check_scene(
    py: Python<'_>,
    width: f64,
    height: f64,
    vertices: Bound<'_, PyAny>,
    closed: bool,
) -> PyResult<()> {
    let structure = Structure {
        vertices: points_from(&vertices, "structure.vertices")?,
        closed,
    };
    structure
        .check_in(width, height)
        .map_err(|e| to_py_err(py, e))
}
