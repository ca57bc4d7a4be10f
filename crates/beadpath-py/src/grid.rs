//! Raw occupancy grids: [`grid_path`] (one query) and [`PyGridMap`] (a grid kept for
//! many). Convert, call the core, convert.

use crate::convert::word;
use crate::errors::{run_core, to_py_err, Stop};
use beadpath_core::planners::grid::{GridMap, GridPathResult};
use beadpath_core::planning::{grid_query_until, PlanStatus};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Mutex;

/// A query's answer as a dict: `status`, `cells` ((k, 2) int64 or `None`), `cost`,
/// `expansions`, `reason`.
fn grid_result<'py>(py: Python<'py>, r: &GridPathResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let status = if r.cells.is_some() {
        PlanStatus::Exact
    } else {
        PlanStatus::Infeasible
    };
    d.set_item(intern!(py, "status"), word(py, status.as_str()))?;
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

/// The core's grid from a bool array (row-major, `True` = blocked).
fn grid_map_of(py: Python<'_>, occupancy: &PyReadonlyArray2<'_, bool>) -> PyResult<GridMap> {
    let a = occupancy.as_array();
    let (rows, cols) = (a.nrows(), a.ncols());
    match a.as_slice() {
        Some(flat) => GridMap::new(flat.iter().copied(), rows, cols),
        None => GridMap::new(a.iter().copied(), rows, cols),
    }
    .map_err(|e| to_py_err(py, e))
}

/// Shortest 8-connected path on a boolean occupancy grid (True = blocked), MovingAI rules;
/// `planner` is a name the core's `grid_query` knows (`beadpath.grid_path` defaults it).
/// Grids of at least this many cells are searched on a watched worker thread, so that
/// Ctrl-C stops them; smaller ones finish well within 100 ms and run on the calling
/// thread (no thread to start per query).
const WATCHED_CELLS: usize = 1 << 21;

fn stop_for(cells: usize) -> Stop {
    if cells >= WATCHED_CELLS {
        Stop::OnCancel
    } else {
        Stop::Never
    }
}

#[pyfunction]
pub fn grid_path<'py>(
    py: Python<'py>,
    occupancy: PyReadonlyArray2<'py, bool>,
    start: (i64, i64),
    goal: (i64, i64),
    planner: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let mut map = grid_map_of(py, &occupancy)?;
    let stop = stop_for(map.rows() * map.cols());
    let r = run_core(py, stop, move |term| {
        grid_query_until(&mut map, start, goal, planner, &term)
    })?;
    grid_result(py, &r)
}

/// An occupancy grid kept for many queries (the lattice is built once; a query costs
/// what it visits).
#[pyclass(name = "GridMap", module = "beadpath._core")]
pub struct PyGridMap {
    map: Mutex<GridMap>,
}

#[pymethods]
impl PyGridMap {
    /// `landmarks`: landmarks kept for A* (0 to 16; `GridMap::keep_landmarks`).
    #[new]
    #[pyo3(signature = (occupancy, landmarks = 0))]
    fn new(
        py: Python<'_>,
        occupancy: PyReadonlyArray2<'_, bool>,
        landmarks: usize,
    ) -> PyResult<Self> {
        let mut map = grid_map_of(py, &occupancy)?;
        if landmarks > 0 {
            // the build is not cancellable (a few full searches of the grid)
            map = run_core(py, Stop::Never, move |_| {
                map.keep_landmarks(landmarks).map(|()| map)
            })?;
        }
        Ok(Self {
            map: Mutex::new(map),
        })
    }

    /// `(rows, cols)` of the grid.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        let m = self
            .map
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        (m.rows(), m.cols())
    }

    /// Shortest path between two `(row, col)` cells; as `grid_path`.
    fn path<'py>(
        &self,
        py: Python<'py>,
        start: (i64, i64),
        goal: (i64, i64),
        planner: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let map = &self.map;
        let (rows, cols) = self.shape();
        // a search that panicked may have left the buffers half written: refuse them
        let r = run_core(py, stop_for(rows * cols), move |term| match map.lock() {
            Ok(mut m) => grid_query_until(&mut m, start, goal, planner, &term),
            Err(_) => panic!("grid map lock poisoned"),
        })?;
        grid_result(py, &r)
    }
}
