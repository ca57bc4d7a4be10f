//! A prepared site ([`beadpath_core::site::Site`]): obstacles added and removed by id,
//! the planners prepared on it kept across plans. Convert, call the core, convert.

use crate::convert::{
    elements_from, metrics_dict, obstacles_from, packed_elements, points_array, points_from,
    reason_str, word,
};
use crate::errors::{bad_value, run_core, to_py_err, Stop};
use crate::plan::{plan_tuple, structure_options};
use beadpath_core::crossing::BeadLeg;
use beadpath_core::env::Obstacle;
use beadpath_core::geometry::{Point, Polygon};
use beadpath_core::metrics::aggregate;
use beadpath_core::path::Toolpath;
use beadpath_core::planning::StructureOptions;
use beadpath_core::site::Site;
use beadpath_core::structure::{PlanOptions, Structure};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// A piece of path from Python: packed elements and its ends `(x, y)`.
type Piece<'py> = (Bound<'py, PyAny>, (f64, f64), (f64, f64));

/// A prepared site: circles and polygons with stable ids, planners kept across plans.
#[pyclass(name = "Site", module = "beadpath._core")]
pub struct PySite {
    /// Behind a mutex so the class is `Sync` (a kept planner is only `Send`).
    site: Mutex<Site>,
}

impl PySite {
    fn site(&self) -> std::sync::MutexGuard<'_, Site> {
        // a panic inside a plan is turned into InternalError by `run_core`; the site is
        // still whole (a plan does not change it)
        self.site
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

#[pymethods]
impl PySite {
    /// With `repair`, the planners keep the searches they can repair after a change
    /// (the grid planners' D* Lite searches; see `Site::repair_searches`).
    #[new]
    #[pyo3(signature = (width, height, clearance, circles, polygons, repair=false))]
    fn new(
        py: Python<'_>,
        width: f64,
        height: f64,
        clearance: f64,
        circles: Bound<'_, PyAny>,
        polygons: Bound<'_, PyAny>,
        repair: bool,
    ) -> PyResult<Self> {
        let obstacles = obstacles_from(&circles, &polygons)?;
        let mut site =
            Site::new(width, height, clearance, obstacles).map_err(|e| to_py_err(py, e))?;
        site.repair_searches(repair);
        Ok(Self {
            site: Mutex::new(site),
        })
    }

    /// Add a circle `(x, y, radius)`; its id.
    fn add_circle(&mut self, py: Python<'_>, x: f64, y: f64, radius: f64) -> PyResult<u64> {
        let o = Obstacle::Circle {
            center: Point::new(x, y),
            radius,
        };
        self.site().insert(o).map_err(|e| to_py_err(py, e))
    }

    /// Add a polygon (a list of `(x, y)` or an (n, 2) array); its id.
    fn add_polygon(&mut self, py: Python<'_>, points: Bound<'_, PyAny>) -> PyResult<u64> {
        let pts = points_from(&points, "polygon")?;
        self.site()
            .insert(Obstacle::Polygon(Polygon::new(pts)))
            .map_err(|e| to_py_err(py, e))
    }

    /// Take the obstacle `id` off the site.
    fn remove(&mut self, py: Python<'_>, id: u64) -> PyResult<()> {
        self.site()
            .remove(id)
            .map(|_| ())
            .map_err(|e| to_py_err(py, e))
    }

    /// The ids of the obstacles, in the order the planners see them.
    fn ids(&self) -> Vec<u64> {
        self.site().ids().to_vec()
    }

    /// The index of the first of `elements` (packed rows) that comes closer than the
    /// clearance to an obstacle of the site or leaves the workspace, `None` when all
    /// are clear (the core's exact check).
    fn first_unclear(&self, elements: Bound<'_, PyAny>) -> PyResult<Option<usize>> {
        let path = elements_from(&elements, "elements")?;
        Ok(self.site().first_unclear(&path))
    }

    /// The report of legs printed in pieces: each of `legs` is `(elements, start,
    /// goal)` (packed rows and the leg's ends). Returns `(legs, metrics)`: per leg its
    /// points and metrics on the site (see `Site::leg_report`), and their aggregate
    /// (a plan's `metrics`, empty for no leg).
    #[pyo3(signature = (legs, resolution, turn_tolerance=1e-6))]
    fn report<'py>(
        &self,
        py: Python<'py>,
        legs: Vec<Piece<'py>>,
        resolution: f64,
        turn_tolerance: f64,
    ) -> PyResult<Bound<'py, PyTuple>> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(bad_value(
                py,
                "resolution",
                format!("{resolution}"),
                "must be > 0",
            ));
        }
        let site = self.site();
        let out = PyList::empty(py);
        let mut all = Vec::with_capacity(legs.len());
        for (i, (elements, a, b)) in legs.iter().enumerate() {
            let path = Toolpath {
                elements: elements_from(elements, &format!("legs[{i}].elements"))?,
            };
            let ends = (Point::new(a.0, a.1), Point::new(b.0, b.1));
            let (points, m) = site.leg_report(&path, ends, resolution, turn_tolerance);
            out.append((points_array(py, &points), metrics_dict(py, &m)?))?;
            all.push(m);
        }
        let total = match aggregate(&all) {
            Some(m) => metrics_dict(py, &m)?,
            None => PyDict::new(py),
        };
        (out, total).into_pyobject(py)
    }

    /// How many times the obstacles changed.
    #[getter]
    fn revision(&self) -> u64 {
        self.site().revision()
    }

    fn __len__(&self) -> usize {
        self.site().ids().len()
    }

    /// Plan a structure on the site with a planner kept across calls (prepared only when
    /// new or when the site changed since: `setup_s` is then its time, else 0). The
    /// arguments and the answer are `plan`'s (without the obstacles).
    ///
    /// `printed` is the bead already printed: a list of `(elements, start, goal)`, each
    /// a piece of a leg as packed rows (see `convert::elements_from`) between the
    /// points `start` and `goal` (a leg's vertices, or the nozzle's position for a leg
    /// printed in part), all of `bead_width`. The structure is then planned around it
    /// as a print plans a stroke around the strokes before it (named `printed i` in
    /// messages). With `continues` the last of them is the printed part of the
    /// structure's first leg (the structure begins mid-leg, at its `goal`): the leg's
    /// bead is that part and its path together.
    #[pyo3(signature = (vertices, closed, planner, params, bead_width, seed=0, resolution=None, turn_tolerance=None, time_limit=None, smooth="none", fillet_radius=None, check_overlap=true, avoid_beads=false, printed=None, continues=false))]
    #[allow(clippy::too_many_arguments)]
    fn plan<'py>(
        &mut self,
        py: Python<'py>,
        vertices: Bound<'py, PyAny>,
        closed: bool,
        planner: &str,
        params: BTreeMap<String, f64>,
        bead_width: f64,
        seed: u64,
        resolution: Option<f64>,
        turn_tolerance: Option<f64>,
        time_limit: Option<f64>,
        smooth: &str,
        fillet_radius: Option<f64>,
        check_overlap: bool,
        avoid_beads: bool,
        printed: Option<Vec<Piece<'py>>>,
        continues: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let vertices = points_from(&vertices, "structure.vertices")?;
        let mut pieces = Vec::new();
        for (i, (elements, a, b)) in printed.unwrap_or_default().iter().enumerate() {
            let path = Toolpath {
                elements: elements_from(elements, &format!("printed[{i}].elements"))?,
            };
            pieces.push((path, (Point::new(a.0, a.1), Point::new(b.0, b.1))));
        }
        if continues && pieces.last().map(|(_, ends)| ends.1) != vertices.first().copied() {
            let reason = "continues needs a last printed piece that ends at the first vertex";
            return Err(bad_value(
                py,
                "printed",
                format!("{} pieces", pieces.len()),
                reason,
            ));
        }
        // the piece a structure continues is its first leg's prefix, not an earlier bead
        let names: Vec<String> = (0..pieces.len() - usize::from(continues))
            .map(|i| format!("printed {i}"))
            .collect();
        let given = StructureOptions {
            resolution,
            turn_tolerance,
            fillet_radius,
            time_limit,
        };
        let params: Vec<(String, f64)> = params.into_iter().collect();
        let mut guard = self.site();
        let site = &mut *guard;
        let (plan, options) = run_core(py, Stop::OnCancel, move |termination| {
            let options = structure_options(
                (seed, smooth),
                &given,
                bead_width,
                (check_overlap, avoid_beads),
                termination,
            )?;
            let structure = Structure { vertices, closed };
            let mut earlier: Vec<BeadLeg> = pieces
                .iter()
                .map(|(path, ends)| BeadLeg {
                    path,
                    ends: *ends,
                    width: bead_width,
                })
                .collect();
            let prefix = if continues { earlier.pop() } else { None };
            let plan = site.plan_structure_among(
                &structure, planner, &params, &options, &earlier, &names, prefix,
            )?;
            Ok((plan, options))
        })?;
        plan_tuple(py, &plan, &options)
    }

    /// Prepare `planner` on the site now and keep it (`Site::prepare`): the seconds it
    /// took, 0 when it was ready. A later `query` or `plan` with the same planner,
    /// parameters and seed starts from it.
    #[pyo3(signature = (planner, params=BTreeMap::new(), seed=0))]
    fn prepare(
        &mut self,
        py: Python<'_>,
        planner: &str,
        params: BTreeMap<String, f64>,
        seed: u64,
    ) -> PyResult<f64> {
        let params: Vec<(String, f64)> = params.into_iter().collect();
        let options = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let mut guard = self.site();
        guard
            .prepare(planner, &params, &options)
            .map_err(|e| to_py_err(py, e))
    }

    /// `prepare`, then the planner's whole graph built in advance (`Site::prepare_graph`;
    /// `tangent`: every wrap disc's tangent lists), at most `max_bytes` bytes (`None`:
    /// `MAX_GRAPH_BYTES`, 1 GiB). Returns `{"setup_s", "graph_s", "lists", "tangents",
    /// "bytes"}`; past the budget a `ResourceLimitError` (the planner stays prepared).
    #[pyo3(signature = (planner, params=BTreeMap::new(), seed=0, max_bytes=None))]
    fn prepare_graph<'py>(
        &mut self,
        py: Python<'py>,
        planner: &str,
        params: BTreeMap<String, f64>,
        seed: u64,
        max_bytes: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let max_bytes = match max_bytes {
            None => beadpath_core::planners::exact::tangent::MAX_GRAPH_BYTES,
            Some(b) if b.is_finite() && b >= 0.0 => b.min(usize::MAX as f64) as usize,
            Some(b) => {
                return Err(bad_value(
                    py,
                    "max_bytes",
                    b.to_string(),
                    "must be a number of bytes >= 0",
                ))
            }
        };
        let params: Vec<(String, f64)> = params.into_iter().collect();
        let options = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let built = {
            let mut guard = self.site();
            guard.prepare_graph(planner, &params, &options, max_bytes)
        }
        .map_err(|e| to_py_err(py, e))?;
        let out = PyDict::new(py);
        out.set_item("setup_s", built.setup_s)?;
        out.set_item("graph_s", built.graph_s)?;
        out.set_item("lists", built.size.lists)?;
        out.set_item("tangents", built.size.tangents)?;
        out.set_item("bytes", built.size.bytes)?;
        Ok(out)
    }

    /// One leg between the points `start` and `goal` with the planner kept on the site:
    /// the planner's own query (vertex checks, search, the exact check of its path),
    /// without the metrics, machine points and bead checks of `plan`
    /// (`Site::query`). Returns `(status, reason, elements, length)`, the elements as
    /// packed rows.
    #[pyo3(signature = (start, goal, planner, params=BTreeMap::new(), seed=0))]
    fn query<'py>(
        &mut self,
        py: Python<'py>,
        start: (f64, f64),
        goal: (f64, f64),
        planner: &str,
        params: BTreeMap<String, f64>,
        seed: u64,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let params: Vec<(String, f64)> = params.into_iter().collect();
        let options = PlanOptions {
            seed,
            ..PlanOptions::default()
        };
        let ends = (Point::new(start.0, start.1), Point::new(goal.0, goal.1));
        let plan = {
            let mut guard = self.site();
            guard.query(planner, &params, ends, &options)
        }
        .map_err(|e| to_py_err(py, e))?;
        (
            word(py, plan.status.as_str()),
            reason_str(py, &plan.reason),
            packed_elements(py, &plan.path.elements),
            plan.path.length(),
        )
            .into_pyobject(py)
    }
}
