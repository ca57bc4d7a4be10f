//! The core's immutable environment with its exact clearance queries (for tests and
//! tools such as `beadpath verify`).

use crate::convert::{obstacles_from, site_from};
use crate::errors::{bad_value, to_py_err};
use beadpath_core::env::Environment;
use beadpath_core::geometry::{Arc, Point};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyList};

/// An immutable environment with exact clearance queries (for tests and tools).
#[pyclass(name = "Environment", module = "beadpath._core", frozen)]
pub struct PyEnvironment {
    env: Environment,
}

/// The arguments `values` as numbers, each named by its entry of `names` when it is not one.
fn numbers<const N: usize>(names: [&str; N], values: [&Bound<'_, PyAny>; N]) -> PyResult<[f64; N]> {
    let mut out = [0.0; N];
    for ((o, name), value) in out.iter_mut().zip(names).zip(values) {
        *o = number(name, value)?;
    }
    Ok(out)
}

/// A Python number (not a bool) as `f64`; an `InvalidInputError` naming `field` otherwise.
fn number(field: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let py = value.py();
    let is_bool = value.is_instance_of::<PyBool>();
    match value.extract::<f64>() {
        Ok(v) if !is_bool => Ok(v),
        _ => {
            let shown = value
                .repr()
                .map_or_else(|_| "?".to_string(), |r| r.to_string());
            Err(bad_value(py, field, shown, "must be a number"))
        }
    }
}

/// A segment's ends from `x0, y0, x1, y1` (each named in an error).
fn segment_of(v: [&Bound<'_, PyAny>; 4]) -> PyResult<(Point, Point)> {
    let [x0, y0, x1, y1] = numbers(["x0", "y0", "x1", "y1"], v)?;
    Ok((Point::new(x0, y0), Point::new(x1, y1)))
}

/// An arc from `cx, cy, r, start_angle, sweep` (radians; each named in an error).
fn arc_of(v: [&Bound<'_, PyAny>; 5]) -> PyResult<Arc> {
    let [cx, cy, r, start, sweep] = numbers(["cx", "cy", "r", "start_angle", "sweep"], v)?;
    Ok(Arc::new(Point::new(cx, cy), r, start, sweep))
}

#[pymethods]
impl PyEnvironment {
    #[new]
    #[pyo3(signature = (width, height, clearance, circles, polygons=None, site=None))]
    fn new(
        py: Python<'_>,
        width: Bound<'_, PyAny>,
        height: Bound<'_, PyAny>,
        clearance: Bound<'_, PyAny>,
        circles: Bound<'_, PyAny>,
        polygons: Option<Bound<'_, PyAny>>,
        site: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let width = number("width", &width)?;
        let height = number("height", &height)?;
        let clearance = number("clearance", &clearance)?;
        let polygons = polygons.unwrap_or_else(|| PyList::empty(py).into_any());
        let obstacles = obstacles_from(&circles, &polygons)?;
        let site = site_from(site.as_ref())?;
        let env = Environment::with_site(width, height, clearance, obstacles, &site)
            .map_err(|e| to_py_err(py, e))?;
        Ok(Self { env })
    }

    /// True when the point is inside the workspace and at least the clearance from every obstacle.
    fn point_clear(&self, x: Bound<'_, PyAny>, y: Bound<'_, PyAny>) -> PyResult<bool> {
        let [x, y] = numbers(["x", "y"], [&x, &y])?;
        Ok(self.env.point_clear(Point::new(x, y)))
    }

    /// True when every point of the segment is clear (exact).
    fn segment_clear(
        &self,
        x0: Bound<'_, PyAny>,
        y0: Bound<'_, PyAny>,
        x1: Bound<'_, PyAny>,
        y1: Bound<'_, PyAny>,
    ) -> PyResult<bool> {
        let (a, b) = segment_of([&x0, &y0, &x1, &y1])?;
        Ok(self.env.segment_clear(a, b))
    }

    /// True when every point of the arc is clear (exact); angles in radians.
    fn arc_clear(
        &self,
        cx: Bound<'_, PyAny>,
        cy: Bound<'_, PyAny>,
        r: Bound<'_, PyAny>,
        start_angle: Bound<'_, PyAny>,
        sweep: Bound<'_, PyAny>,
    ) -> PyResult<bool> {
        Ok(self
            .env
            .arc_clear(&arc_of([&cx, &cy, &r, &start_angle, &sweep])?))
    }

    /// Distance from the point to the nearest obstacle region.
    fn point_distance(&self, x: Bound<'_, PyAny>, y: Bound<'_, PyAny>) -> PyResult<f64> {
        let [x, y] = numbers(["x", "y"], [&x, &y])?;
        Ok(self.env.point_distance(Point::new(x, y)))
    }

    /// Distance from the segment to the nearest obstacle region.
    fn segment_distance(
        &self,
        x0: Bound<'_, PyAny>,
        y0: Bound<'_, PyAny>,
        x1: Bound<'_, PyAny>,
        y1: Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let (a, b) = segment_of([&x0, &y0, &x1, &y1])?;
        Ok(self.env.segment_distance(a, b))
    }

    /// Distance from the arc to the nearest obstacle region; angles in radians.
    fn arc_distance(
        &self,
        cx: Bound<'_, PyAny>,
        cy: Bound<'_, PyAny>,
        r: Bound<'_, PyAny>,
        start_angle: Bound<'_, PyAny>,
        sweep: Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        Ok(self
            .env
            .arc_distance(&arc_of([&cx, &cy, &r, &start_angle, &sweep])?))
    }

    /// Number of obstacles.
    fn __len__(&self) -> usize {
        self.env.obstacles().len()
    }
}
