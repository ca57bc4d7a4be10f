//! `beadpath._core`: the thin PyO3 binding of beadpath-core. It converts values,
//! maps errors to Python exceptions, releases the GIL around planning, and turns any
//! Rust panic into `InternalError`. No planning logic lives here.

use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::{Arc, Point, Polygon};
use beadpath_core::metrics::Metrics;
use beadpath_core::path::Element;
use beadpath_core::planners::grid::{GridMap, GridPathResult};
use beadpath_core::planning::{registry, Cause, PlanStats, PlanStatus, Termination};
use beadpath_core::smooth::{SmoothMode, Smoothing, DEFAULT_MIN_RADIUS};
use beadpath_core::structure::{
    plan_structure as core_plan_structure, LegResult, PlanOptions, Structure, StructurePlan,
};
use beadpath_core::Error;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::cell::Cell;
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, Once};

create_exception!(
    _core,
    BeadpathError,
    PyException,
    "Base of every beadpath error."
);
create_exception!(
    _core,
    InvalidInputError,
    BeadpathError,
    "A field of the input has a bad value."
);
create_exception!(
    _core,
    UnknownPlannerError,
    InvalidInputError,
    "The planner name is not registered."
);
create_exception!(
    _core,
    ResourceLimitError,
    InvalidInputError,
    "The request would need too much memory or work."
);
create_exception!(
    _core,
    InternalError,
    BeadpathError,
    "A bug in beadpath (a Rust panic was caught); please report it."
);

fn to_py_err(e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::InvalidInput { .. } => InvalidInputError::new_err(msg),
        Error::UnknownPlanner { .. } => UnknownPlannerError::new_err(msg),
        Error::ResourceLimit { .. } => ResourceLimitError::new_err(msg),
    }
}

thread_local! {
    /// True while this thread runs guarded core code: a panic there becomes an
    /// `InternalError` carrying the message, so the panic hook stays quiet.
    static GUARDED: Cell<bool> = const { Cell::new(false) };
}

/// Install (once) a panic hook that is silent inside [`guarded`] and defers to the
/// previous hook elsewhere.
fn install_quiet_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !GUARDED.with(Cell::get) {
                previous(info);
            }
        }));
    });
}

/// Run `f` without the GIL and with panics turned into `InternalError`.
fn guarded<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Error> + Send) -> PyResult<T> {
    let out = py.allow_threads(|| {
        GUARDED.with(|g| g.set(true));
        let r = catch_unwind(AssertUnwindSafe(f));
        GUARDED.with(|g| g.set(false));
        r
    });
    match out {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_py_err(e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_string()))
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(InternalError::new_err(format!(
                "internal error (please report): {what}"
            )))
        }
    }
}

fn points_of(arr: &PyReadonlyArray2<'_, f64>, field: &str) -> PyResult<Vec<Point>> {
    let a = arr.as_array();
    if a.ncols() != 2 {
        return Err(InvalidInputError::new_err(format!(
            "invalid {field} = array of shape {:?}: must have shape (n, 2)",
            a.shape()
        )));
    }
    Ok(a.rows()
        .into_iter()
        .map(|r| Point::new(r[0], r[1]))
        .collect())
}

/// Circles given as a list of `(x, y, radius)` triples (a scene's validated list, read
/// as it is: no array to build first) or as an (n, 3) float array.
fn circles_from_list(list: &Bound<'_, PyList>) -> PyResult<Vec<Obstacle>> {
    let mut out = Vec::with_capacity(list.len());
    for (i, item) in list.iter().enumerate() {
        let (x, y, r): (f64, f64, f64) = item.extract().map_err(|_| {
            InvalidInputError::new_err(format!(
                "invalid obstacles.circles[{i}] = {}: must be [x, y, radius] numbers",
                item.repr()
                    .map_or_else(|_| "?".to_string(), |s| s.to_string())
            ))
        })?;
        out.push(Obstacle::Circle {
            center: Point::new(x, y),
            radius: r,
        });
    }
    Ok(out)
}

/// Points given as a list of `(x, y)` pairs (a scene's validated list, read as it is:
/// no array to build first) or as an (n, 2) float array.
fn points_from(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Vec<Point>> {
    if let Ok(list) = obj.downcast::<PyList>() {
        let mut out = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            let (x, y): (f64, f64) = item
                .extract()
                .or_else(|_| match item.extract::<Vec<f64>>() {
                    Ok(v) if v.len() == 2 => Ok((v[0], v[1])),
                    _ => Err(()),
                })
                .map_err(|()| {
                    InvalidInputError::new_err(format!(
                        "invalid {field}[{i}] = {}: must be [x, y] numbers",
                        item.repr()
                            .map_or_else(|_| "?".to_string(), |s| s.to_string())
                    ))
                })?;
            out.push(Point::new(x, y));
        }
        return Ok(out);
    }
    let arr: PyReadonlyArray2<'_, f64> = obj.extract().map_err(|_| {
        InvalidInputError::new_err(format!(
            "invalid {field}: must be a list of [x, y] or an (n, 2) float array"
        ))
    })?;
    points_of(&arr, field)
}

fn obstacles_of(
    circles: &Bound<'_, PyAny>,
    polygons: &Bound<'_, PyAny>,
) -> PyResult<Vec<Obstacle>> {
    let mut out = if let Ok(list) = circles.downcast::<PyList>() {
        circles_from_list(list)?
    } else {
        let circles: PyReadonlyArray2<'_, f64> = circles.extract().map_err(|_| {
            InvalidInputError::new_err(
                "invalid obstacles.circles: must be a list of [x, y, radius] or an (n, 3) float array",
            )
        })?;
        let c = circles.as_array();
        if c.ncols() != 3 && !c.is_empty() {
            return Err(InvalidInputError::new_err(format!(
                "invalid obstacles.circles = array of shape {:?}: must have shape (n, 3) [x, y, radius]",
                c.shape()
            )));
        }
        c.rows()
            .into_iter()
            .filter(|r| !r.is_empty())
            .map(|r| Obstacle::Circle {
                center: Point::new(r[0], r[1]),
                radius: r[2],
            })
            .collect()
    };
    let polygons: Vec<Bound<'_, PyAny>> = if let Ok(list) = polygons.downcast::<PyList>() {
        list.iter().collect()
    } else if let Ok(tuple) = polygons.downcast::<PyTuple>() {
        tuple.iter().collect()
    } else {
        return Err(InvalidInputError::new_err(
            "invalid obstacles.polygons: must be a list of polygons",
        ));
    };
    for (i, p) in polygons.iter().enumerate() {
        out.push(Obstacle::Polygon(Polygon::new(points_from(
            p,
            &format!("obstacles.polygons[{i}]"),
        )?)));
    }
    Ok(out)
}

/// A dict with `keys` in order, all `None`: copied (one allocation of the right size,
/// the keys' hashes kept) and filled, instead of grown key by key.
fn template(py: Python<'_>, keys: &[&'static str]) -> Py<PyDict> {
    let d = PyDict::new(py);
    for k in keys {
        d.set_item(PyString::intern(py, k), py.None())
            .expect("a str key and None");
    }
    d.unbind()
}

/// The metric names as Python strings and an empty metrics dict, made once (the
/// entries come in a fixed order).
static METRICS_TEMPLATE: GILOnceCell<(Py<PyDict>, Vec<Py<PyString>>)> = GILOnceCell::new();

fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let (t, keys) = METRICS_TEMPLATE.get_or_init(py, || {
        let names: Vec<&'static str> = m.entries().iter().map(|(k, _)| *k).collect();
        (
            template(py, &names),
            names
                .iter()
                .map(|k| PyString::intern(py, k).unbind())
                .collect(),
        )
    });
    let d = t.bind(py).copy()?;
    for ((_, v), k) in m.entries().iter().zip(keys) {
        d.set_item(k.bind(py), v)?;
    }
    Ok(d)
}

/// The stats names, in the order of the dict.
const STATS_KEYS: [&str; 6] = [
    "expansions",
    "samples",
    "iterations",
    "nodes",
    "edges",
    "collision_checks",
];

static STATS_TEMPLATE: GILOnceCell<(Py<PyDict>, Vec<Py<PyString>>)> = GILOnceCell::new();

fn stats_dict<'py>(py: Python<'py>, s: &PlanStats) -> PyResult<Bound<'py, PyDict>> {
    let (t, keys) = STATS_TEMPLATE.get_or_init(py, || {
        (
            template(py, &STATS_KEYS),
            STATS_KEYS
                .iter()
                .map(|k| PyString::intern(py, k).unbind())
                .collect(),
        )
    });
    let d = t.bind(py).copy()?;
    let values = [
        s.expansions,
        s.samples,
        s.iterations,
        s.nodes,
        s.edges,
        s.collision_checks,
    ];
    for (k, v) in keys.iter().zip(values) {
        d.set_item(k.bind(py), v)?;
    }
    Ok(d)
}

/// A fresh C-contiguous float64 array of shape `(rows, N)` filled from `rows`.
fn array_of_rows<'py, const N: usize>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [f64; N]>,
) -> Bound<'py, PyArray2<f64>> {
    let n = rows.len();
    // SAFETY: the array is new, C-contiguous, of `n * N` elements, and every element is
    // written below before the array is handed out.
    unsafe {
        let arr = PyArray2::<f64>::new(py, [n, N], false);
        let data = arr.data();
        let mut written = 0;
        for (i, row) in rows.take(n).enumerate() {
            std::ptr::copy_nonoverlapping(row.as_ptr(), data.add(i * N), N);
            written += 1;
        }
        assert_eq!(written, n, "row iterator shorter than its length");
        arr
    }
}

/// A leg's elements packed one row each, `[kind, a, b, c, d, e]`: a line is kind 0 with
/// its start and end (`a, b` and `c, d`); an arc is kind 1 (counter-clockwise) or 2
/// (clockwise) with its centre, radius and start and end angles in degrees. Python
/// unpacks a row into toolpath.json's element dictionary when it is first read.
fn packed_elements<'py>(py: Python<'py>, elements: &[Element]) -> Bound<'py, PyArray2<f64>> {
    array_of_rows(
        py,
        elements.iter().map(|e| match e {
            Element::Line(s) => [0.0, s.a.x, s.a.y, s.b.x, s.b.y, 0.0],
            Element::Arc(a) => [
                if a.ccw() { 1.0 } else { 2.0 },
                a.center.x,
                a.center.y,
                a.radius,
                a.start_angle.to_degrees(),
                a.end_angle().to_degrees(),
            ],
        }),
    )
}

/// The (k, 2) points array of a leg.
fn points_array<'py>(py: Python<'py>, pts: &[Point]) -> Bound<'py, PyArray2<f64>> {
    array_of_rows(py, pts.iter().map(|p| [p.x, p.y]))
}

/// A status word as a Python string (interned: the same object each time).
fn status_str(py: Python<'_>, s: PlanStatus) -> &Bound<'_, PyString> {
    match s {
        PlanStatus::Exact => intern!(py, "exact"),
        PlanStatus::Infeasible => intern!(py, "infeasible"),
        PlanStatus::Failed => intern!(py, "failed"),
        PlanStatus::Invalid => intern!(py, "invalid"),
    }
}

/// A cause word as a Python string (interned).
fn cause_str(py: Python<'_>, c: Cause) -> &Bound<'_, PyString> {
    match c {
        Cause::None => intern!(py, ""),
        Cause::VertexInClearance => intern!(py, "vertex_in_clearance"),
        Cause::Enclosed => intern!(py, "enclosed"),
        Cause::GaveUp => intern!(py, "gave_up"),
        Cause::InternalCheck => intern!(py, "internal_check"),
    }
}

/// A reason as a Python string (the empty one interned: an exact leg's).
fn reason_str<'py>(py: Python<'py>, r: &str) -> Bound<'py, PyString> {
    if r.is_empty() {
        intern!(py, "").clone()
    } else {
        PyString::new(py, r)
    }
}

/// The registered planners with their capabilities and parameters.
#[pyfunction]
fn planners(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let out = PyList::empty(py);
    for spec in registry() {
        let d = PyDict::new(py);
        d.set_item(intern!(py, "name"), spec.name)?;
        d.set_item(intern!(py, "summary"), spec.summary)?;
        d.set_item(intern!(py, "complete"), spec.complete)?;
        d.set_item(intern!(py, "optimal"), spec.optimal)?;
        d.set_item(
            intern!(py, "asymptotically_optimal"),
            spec.asymptotically_optimal,
        )?;
        d.set_item(intern!(py, "any_angle"), spec.any_angle)?;
        d.set_item(intern!(py, "randomized"), spec.randomized)?;
        let ps = PyList::empty(py);
        for p in spec.params {
            let pd = PyDict::new(py);
            pd.set_item(intern!(py, "name"), p.name)?;
            pd.set_item(intern!(py, "default"), p.default)?;
            pd.set_item(intern!(py, "min"), p.min)?;
            pd.set_item(intern!(py, "max"), p.max)?;
            pd.set_item(intern!(py, "integer"), p.integer)?;
            pd.set_item(intern!(py, "doc"), p.doc)?;
            ps.append(pd)?;
        }
        d.set_item(intern!(py, "params"), ps)?;
        out.append(d)?;
    }
    Ok(out)
}

/// Read the arguments, build the environment and plan (without the GIL); also the
/// legs' points at the resolution.
#[allow(clippy::too_many_arguments)]
fn run_plan(
    py: Python<'_>,
    width: f64,
    height: f64,
    clearance: f64,
    circles: &Bound<'_, PyAny>,
    polygons: &Bound<'_, PyAny>,
    vertices: &Bound<'_, PyAny>,
    closed: bool,
    planner: &str,
    params: BTreeMap<String, f64>,
    seed: u64,
    resolution: f64,
    turn_tolerance_deg: f64,
    time_limit: Option<f64>,
    smooth: &str,
    fillet_radius: Option<f64>,
) -> PyResult<(StructurePlan, Vec<Vec<Point>>, SmoothMode)> {
    let smoothing = Smoothing {
        mode: SmoothMode::parse(smooth).map_err(to_py_err)?,
        min_radius: fillet_radius.unwrap_or(DEFAULT_MIN_RADIUS),
    };
    let obstacles = obstacles_of(circles, polygons)?;
    let vertices = points_from(vertices, "structure.vertices")?;
    let planner = planner.to_string();
    let params: Vec<(String, f64)> = params.into_iter().collect();
    let (plan, points) = guarded(py, move || {
        let env = Environment::new(width, height, clearance, obstacles)?;
        let structure = Structure { vertices, closed };
        let options = PlanOptions {
            seed,
            resolution,
            turn_tolerance_deg,
            leg_time_limit: time_limit,
            termination: Termination::default(),
            smoothing,
        };
        let plan = core_plan_structure(&env, &structure, &planner, &params, &options)?;
        let pts: Vec<Vec<Point>> = plan
            .legs
            .iter()
            .map(|l| l.plan.path.points(resolution))
            .collect();
        Ok((plan, pts))
    })?;
    Ok((plan, points, smoothing.mode))
}

/// The resolved parameters as a fresh dict.
fn params_dict<'py>(py: Python<'py>, plan: &StructurePlan) -> PyResult<Bound<'py, PyDict>> {
    let pd = PyDict::new(py);
    for (k, v) in plan.params.values() {
        pd.set_item(*k, *v)?;
    }
    Ok(pd)
}

/// One leg as the tuple `(start, goal, status, reason, points, elements, metrics,
/// stats, runtime_s, smooth_s, cause)`: `LegResult`'s fields after `index`, in order,
/// with `elements` packed (see [`packed_elements`]) and `metrics` `None` without a path.
fn leg_tuple<'py>(
    py: Python<'py>,
    leg: &LegResult,
    pts: &[Point],
) -> PyResult<Bound<'py, PyTuple>> {
    let metrics = match &leg.metrics {
        Some(m) => Some(metrics_dict(py, m)?),
        None => None,
    };
    (
        (leg.start.x, leg.start.y),
        (leg.goal.x, leg.goal.y),
        status_str(py, leg.plan.status),
        reason_str(py, &leg.plan.reason),
        points_array(py, pts),
        packed_elements(py, &leg.plan.path.elements),
        metrics,
        stats_dict(py, &leg.plan.stats)?,
        leg.runtime_s,
        leg.smooth_s,
        cause_str(py, leg.plan.cause),
    )
        .into_pyobject(py)
}

/// Plan a structure leg by leg; see `beadpath.plan` for the friendly front.
///
/// `circles` is a list of `(x, y, radius)` or an (n, 3) array, each polygon and
/// `vertices` a list of `(x, y)` or an (n, 2) array. `smooth` is `none`, `shortcut`,
/// `fillet` or `both`; `fillet_radius` (mm) is the smallest fillet radius, `None` for
/// the core's default (10 mm, half the paper's bead). Returns a dict (`status`,
/// `planner`, `params`, `setup_s`, `smooth`, `metrics`, `legs` as dicts).
#[pyfunction]
#[pyo3(signature = (width, height, clearance, circles, polygons, vertices, closed, planner, params, seed=0, resolution=20.0, turn_tolerance_deg=1e-6, time_limit=None, smooth="none", fillet_radius=None))]
#[allow(clippy::too_many_arguments)]
fn plan_structure<'py>(
    py: Python<'py>,
    width: f64,
    height: f64,
    clearance: f64,
    circles: Bound<'py, PyAny>,
    polygons: Bound<'py, PyAny>,
    vertices: Bound<'py, PyAny>,
    closed: bool,
    planner: &str,
    params: BTreeMap<String, f64>,
    seed: u64,
    resolution: f64,
    turn_tolerance_deg: f64,
    time_limit: Option<f64>,
    smooth: &str,
    fillet_radius: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let (plan, leg_points, mode) = run_plan(
        py,
        width,
        height,
        clearance,
        &circles,
        &polygons,
        &vertices,
        closed,
        planner,
        params,
        seed,
        resolution,
        turn_tolerance_deg,
        time_limit,
        smooth,
        fillet_radius,
    )?;
    let d = PyDict::new(py);
    d.set_item(intern!(py, "status"), status_str(py, plan.status))?;
    d.set_item(intern!(py, "planner"), plan.planner)?;
    d.set_item(intern!(py, "params"), params_dict(py, &plan)?)?;
    d.set_item(intern!(py, "setup_s"), plan.setup_s)?;
    d.set_item(intern!(py, "smooth"), mode.as_str())?;
    match &plan.metrics {
        Some(m) => d.set_item(intern!(py, "metrics"), metrics_dict(py, m)?)?,
        None => d.set_item(intern!(py, "metrics"), py.None())?,
    }
    let legs = PyList::empty(py);
    for (leg, pts) in plan.legs.iter().zip(&leg_points) {
        let t = leg_tuple(py, leg, pts)?;
        let l = PyDict::new(py);
        for (k, i) in [
            (intern!(py, "start"), 0),
            (intern!(py, "goal"), 1),
            (intern!(py, "status"), 2),
            (intern!(py, "reason"), 3),
            (intern!(py, "cause"), 10),
            (intern!(py, "points"), 4),
            (intern!(py, "elements"), 5),
            (intern!(py, "metrics"), 6),
            (intern!(py, "stats"), 7),
            (intern!(py, "runtime_s"), 8),
            (intern!(py, "smooth_s"), 9),
        ] {
            l.set_item(k, t.get_item(i)?)?;
        }
        legs.append(l)?;
    }
    d.set_item(intern!(py, "legs"), legs)?;
    Ok(d)
}

/// As [`plan_structure`], returning the tuple `(status, planner, params, setup_s,
/// smooth, metrics, legs)` with `metrics` a dict (empty when no leg is exact) and each
/// leg a tuple (see [`leg_tuple`]): what `beadpath.plan` reads, without a dict per leg.
#[pyfunction]
#[pyo3(signature = (width, height, clearance, circles, polygons, vertices, closed, planner, params, seed=0, resolution=20.0, turn_tolerance_deg=1e-6, time_limit=None, smooth="none", fillet_radius=None))]
#[allow(clippy::too_many_arguments)]
fn plan_structure_rows<'py>(
    py: Python<'py>,
    width: f64,
    height: f64,
    clearance: f64,
    circles: Bound<'py, PyAny>,
    polygons: Bound<'py, PyAny>,
    vertices: Bound<'py, PyAny>,
    closed: bool,
    planner: &str,
    params: BTreeMap<String, f64>,
    seed: u64,
    resolution: f64,
    turn_tolerance_deg: f64,
    time_limit: Option<f64>,
    smooth: &str,
    fillet_radius: Option<f64>,
) -> PyResult<Bound<'py, PyTuple>> {
    let (plan, leg_points, mode) = run_plan(
        py,
        width,
        height,
        clearance,
        &circles,
        &polygons,
        &vertices,
        closed,
        planner,
        params,
        seed,
        resolution,
        turn_tolerance_deg,
        time_limit,
        smooth,
        fillet_radius,
    )?;
    let legs = plan
        .legs
        .iter()
        .zip(&leg_points)
        .map(|(leg, pts)| leg_tuple(py, leg, pts))
        .collect::<PyResult<Vec<_>>>()?;
    let metrics = match &plan.metrics {
        Some(m) => metrics_dict(py, m)?,
        None => PyDict::new(py),
    };
    (
        status_str(py, plan.status),
        plan.planner,
        params_dict(py, &plan)?,
        plan.setup_s,
        mode.as_str(),
        metrics,
        PyList::new(py, legs)?,
    )
        .into_pyobject(py)
}

fn grid_planner(planner: &str) -> PyResult<bool> {
    match planner {
        "astar" => Ok(true),
        "dijkstra" => Ok(false),
        other => Err(UnknownPlannerError::new_err(format!(
            "unknown planner {other:?} for grid_path; known planners: astar, dijkstra"
        ))),
    }
}

fn cell_of(name: &str, (r, c): (i64, i64), rows: usize, cols: usize) -> PyResult<(usize, usize)> {
    if r < 0 || c < 0 {
        return Err(InvalidInputError::new_err(format!(
            "invalid {name} = ({r}, {c}): outside the {rows} x {cols} grid"
        )));
    }
    Ok((r as usize, c as usize))
}

fn grid_result<'py>(py: Python<'py>, r: &GridPathResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "status",
        if r.cells.is_some() {
            "exact"
        } else {
            "infeasible"
        },
    )?;
    match &r.cells {
        Some(cells) => {
            let mut arr = Array2::<i64>::zeros((cells.len(), 2));
            for (i, &(rr, cc)) in cells.iter().enumerate() {
                arr[[i, 0]] = rr as i64;
                arr[[i, 1]] = cc as i64;
            }
            d.set_item(intern!(py, "cells"), arr.into_pyarray(py))?;
        }
        None => d.set_item(intern!(py, "cells"), py.None())?,
    }
    d.set_item(intern!(py, "cost"), r.cost)?;
    d.set_item(intern!(py, "expansions"), r.expansions)?;
    d.set_item(intern!(py, "reason"), &r.reason)?;
    Ok(d)
}

fn grid_map_of(occupancy: &PyReadonlyArray2<'_, bool>) -> Result<GridMap, Error> {
    let a = occupancy.as_array();
    let (rows, cols) = (a.nrows(), a.ncols());
    match a.as_slice() {
        Some(flat) => GridMap::new(flat.iter().copied(), rows, cols),
        None => GridMap::new(a.iter().copied(), rows, cols),
    }
}

/// Shortest 8-connected path on a boolean occupancy grid (True = blocked), MovingAI rules.
#[pyfunction]
#[pyo3(signature = (occupancy, start, goal, planner="astar"))]
fn grid_path<'py>(
    py: Python<'py>,
    occupancy: PyReadonlyArray2<'py, bool>,
    start: (i64, i64),
    goal: (i64, i64),
    planner: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let astar = grid_planner(planner)?;
    let (rows, cols) = (occupancy.as_array().nrows(), occupancy.as_array().ncols());
    let s = cell_of("start", start, rows, cols)?;
    let g = cell_of("goal", goal, rows, cols)?;
    let mut map = grid_map_of(&occupancy).map_err(to_py_err)?;
    let r = guarded(py, move || map.path(s, g, astar))?;
    grid_result(py, &r)
}

/// An occupancy grid kept for many queries (the lattice is built once; a query costs
/// what it visits).
#[pyclass(name = "GridMap", module = "beadpath._core")]
struct PyGridMap {
    map: Mutex<GridMap>,
}

#[pymethods]
impl PyGridMap {
    #[new]
    fn new(occupancy: PyReadonlyArray2<'_, bool>) -> PyResult<Self> {
        Ok(Self {
            map: Mutex::new(grid_map_of(&occupancy).map_err(to_py_err)?),
        })
    }

    /// `(rows, cols)` of the grid.
    #[getter]
    fn shape(&self) -> PyResult<(usize, usize)> {
        let m = self
            .map
            .lock()
            .map_err(|_| InternalError::new_err("grid map lock poisoned"))?;
        Ok((m.rows(), m.cols()))
    }

    /// Shortest path between two `(row, col)` cells; as `grid_path`.
    #[pyo3(signature = (start, goal, planner="astar"))]
    fn path<'py>(
        &self,
        py: Python<'py>,
        start: (i64, i64),
        goal: (i64, i64),
        planner: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let astar = grid_planner(planner)?;
        let (rows, cols) = self.shape()?;
        let s = cell_of("start", start, rows, cols)?;
        let g = cell_of("goal", goal, rows, cols)?;
        let map = &self.map;
        let r = guarded(py, move || match map.lock() {
            Ok(mut m) => m.path(s, g, astar),
            Err(_) => panic!("grid map lock poisoned"),
        })?;
        grid_result(py, &r)
    }
}

/// An immutable environment with exact clearance queries (for tests and tools).
#[pyclass(name = "Environment", module = "beadpath._core", frozen)]
struct PyEnvironment {
    env: Environment,
}

#[pymethods]
impl PyEnvironment {
    #[new]
    #[pyo3(signature = (width, height, clearance, circles, polygons=None))]
    fn new(
        py: Python<'_>,
        width: f64,
        height: f64,
        clearance: f64,
        circles: Bound<'_, PyAny>,
        polygons: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let polygons = polygons.unwrap_or_else(|| PyList::empty(py).into_any());
        let obstacles = obstacles_of(&circles, &polygons)?;
        Ok(Self {
            env: Environment::new(width, height, clearance, obstacles).map_err(to_py_err)?,
        })
    }

    /// True when the point is inside the workspace and at least the clearance from every obstacle.
    fn point_clear(&self, x: f64, y: f64) -> bool {
        self.env.point_clear(Point::new(x, y))
    }

    /// True when every point of the segment is clear (exact).
    fn segment_clear(&self, x0: f64, y0: f64, x1: f64, y1: f64) -> bool {
        self.env
            .segment_clear(Point::new(x0, y0), Point::new(x1, y1))
    }

    /// True when every point of the arc is clear (exact); angles in radians.
    fn arc_clear(&self, cx: f64, cy: f64, r: f64, start_angle: f64, sweep: f64) -> bool {
        self.env
            .arc_clear(&Arc::new(Point::new(cx, cy), r, start_angle, sweep))
    }

    /// Distance from the point to the nearest obstacle region.
    fn point_distance(&self, x: f64, y: f64) -> f64 {
        self.env.point_distance(Point::new(x, y))
    }

    /// Distance from the segment to the nearest obstacle region.
    fn segment_distance(&self, x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
        self.env
            .segment_distance(Point::new(x0, y0), Point::new(x1, y1))
    }

    /// Distance from the arc to the nearest obstacle region; angles in radians.
    fn arc_distance(&self, cx: f64, cy: f64, r: f64, start_angle: f64, sweep: f64) -> f64 {
        self.env
            .arc_distance(&Arc::new(Point::new(cx, cy), r, start_angle, sweep))
    }

    /// Number of obstacles.
    fn __len__(&self) -> usize {
        self.env.obstacles().len()
    }
}

/// Raise a Rust panic inside the guard (tests check it becomes `InternalError`).
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    guarded(py, || -> Result<(), Error> {
        panic!("deliberate panic for the test suite")
    })
}

/// The `beadpath._core` module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    install_quiet_hook();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BeadpathError", py.get_type::<BeadpathError>())?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("UnknownPlannerError", py.get_type::<UnknownPlannerError>())?;
    m.add("ResourceLimitError", py.get_type::<ResourceLimitError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add_function(wrap_pyfunction!(planners, m)?)?;
    m.add_function(wrap_pyfunction!(plan_structure, m)?)?;
    m.add_function(wrap_pyfunction!(plan_structure_rows, m)?)?;
    m.add_function(wrap_pyfunction!(grid_path, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add_class::<PyEnvironment>()?;
    m.add_class::<PyGridMap>()?;
    Ok(())
}
