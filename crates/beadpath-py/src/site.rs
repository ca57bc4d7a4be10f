//! A prepared site ([`beadpath_core::site::Site`]): obstacles added and removed by id,
//! the planners prepared on it kept across plans. Convert, call the core, convert.

use crate::convert::{obstacles_from, points_from};
use crate::errors::{run_core, to_py_err, Stop};
use crate::plan::{plan_tuple, structure_options};
use beadpath_core::env::Obstacle;
use beadpath_core::geometry::{Point, Polygon};
use beadpath_core::planning::StructureOptions;
use beadpath_core::site::Site;
use beadpath_core::structure::Structure;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::collections::BTreeMap;
use std::sync::Mutex;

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
    #[new]
    fn new(
        py: Python<'_>,
        width: f64,
        height: f64,
        clearance: f64,
        circles: Bound<'_, PyAny>,
        polygons: Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let obstacles = obstacles_from(&circles, &polygons)?;
        let site = Site::new(width, height, clearance, obstacles).map_err(|e| to_py_err(py, e))?;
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
    #[pyo3(signature = (vertices, closed, planner, params, bead_width, seed=0, resolution=None, turn_tolerance=None, time_limit=None, smooth="none", fillet_radius=None, check_overlap=true, avoid_beads=false))]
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
    ) -> PyResult<Bound<'py, PyTuple>> {
        let vertices = points_from(&vertices, "structure.vertices")?;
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
            let plan = site.plan_structure(&structure, planner, &params, &options)?;
            Ok((plan, options))
        })?;
        plan_tuple(py, &plan, &options)
    }
}
