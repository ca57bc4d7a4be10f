//! Values across the boundary: Python obstacles, points and arrays into core values,
//! and core results (metrics, stats, points, elements, words) into Python objects.
//! Only types are checked here; every rule on the values is the core's.

use crate::errors::{bad_type, bad_value};
use beadpath_core::env::kinds::{Raster, Region, SiteObstacles, ThickPolyline};
use beadpath_core::env::Obstacle;
use beadpath_core::geometry::{Arc, Point, Polygon, Segment};
use beadpath_core::metrics::{Metrics, METRIC_NAMES};
use beadpath_core::path::Element;
use beadpath_core::planning::PlanStats;
use numpy::{PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyList, PyMemoryView, PyString, PyTuple};

/// The repr of a Python value, for a message (`?` when it has none).
fn repr(item: &Bound<'_, PyAny>) -> String {
    item.repr()
        .map_or_else(|_| "?".to_string(), |s| s.to_string())
}

/// The rows of an (n, 2) float array as points.
fn points_of_array(
    py: Python<'_>,
    arr: &PyReadonlyArray2<'_, f64>,
    field: &str,
) -> PyResult<Vec<Point>> {
    let a = arr.as_array();
    if a.ncols() != 2 {
        let value = format!("array of shape {:?}", a.shape());
        return Err(bad_value(py, field, value, "must have shape (n, 2)"));
    }
    Ok(a.rows()
        .into_iter()
        .map(|r| Point::new(r[0], r[1]))
        .collect())
}

/// One `(x, y)` pair (a tuple or a list of two numbers).
fn pair(item: &Bound<'_, PyAny>) -> Option<(f64, f64)> {
    item.extract()
        .ok()
        .or_else(|| match item.extract::<Vec<f64>>() {
            Ok(v) if v.len() == 2 => Some((v[0], v[1])),
            _ => None,
        })
}

/// Points given as a list of `(x, y)` pairs (a scene's validated list, read as it is:
/// no array to build first) or as an (n, 2) float array.
pub fn points_from(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Vec<Point>> {
    let py = obj.py();
    if let Ok(list) = obj.downcast::<PyList>() {
        let mut out = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            let Some((x, y)) = pair(&item) else {
                let at = format!("{field}[{i}]");
                return Err(bad_value(py, &at, repr(&item), "must be [x, y] numbers"));
            };
            out.push(Point::new(x, y));
        }
        return Ok(out);
    }
    let Ok(arr) = obj.extract::<PyReadonlyArray2<'_, f64>>() else {
        let reason = "must be a list of [x, y] or an (n, 2) float array";
        return Err(bad_type(py, field, reason));
    };
    points_of_array(py, &arr, field)
}

/// Circles given as a list of `(x, y, radius)` triples (read as it is) or as an
/// (n, 3) float array.
fn circles_from(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Obstacle>> {
    let py = obj.py();
    let circle = |x: f64, y: f64, radius: f64| Obstacle::Circle {
        center: Point::new(x, y),
        radius,
    };
    if let Ok(list) = obj.downcast::<PyList>() {
        let mut out = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            let Ok((x, y, r)) = item.extract::<(f64, f64, f64)>() else {
                let at = format!("obstacles.circles[{i}]");
                return Err(bad_value(
                    py,
                    &at,
                    repr(&item),
                    "must be [x, y, radius] numbers",
                ));
            };
            out.push(circle(x, y, r));
        }
        return Ok(out);
    }
    let field = "obstacles.circles";
    let Ok(arr) = obj.extract::<PyReadonlyArray2<'_, f64>>() else {
        let reason = "must be a list of [x, y, radius] or an (n, 3) float array";
        return Err(bad_type(py, field, reason));
    };
    let c = arr.as_array();
    if c.ncols() != 3 && !c.is_empty() {
        let value = format!("array of shape {:?}", c.shape());
        return Err(bad_value(
            py,
            field,
            value,
            "must have shape (n, 3) [x, y, radius]",
        ));
    }
    Ok(c.rows()
        .into_iter()
        .filter(|r| !r.is_empty())
        .map(|r| circle(r[0], r[1], r[2]))
        .collect())
}

/// The obstacles: circles (see [`circles_from`]) then polygons (a list or tuple of
/// point lists or (k, 2) arrays, see [`points_from`]).
pub fn obstacles_from(
    circles: &Bound<'_, PyAny>,
    polygons: &Bound<'_, PyAny>,
) -> PyResult<Vec<Obstacle>> {
    let mut out = circles_from(circles)?;
    let polygons: Vec<Bound<'_, PyAny>> = if let Ok(list) = polygons.downcast::<PyList>() {
        list.iter().collect()
    } else if let Ok(tuple) = polygons.downcast::<PyTuple>() {
        tuple.iter().collect()
    } else {
        let reason = "must be a list of polygons";
        return Err(bad_type(polygons.py(), "obstacles.polygons", reason));
    };
    for (i, p) in polygons.iter().enumerate() {
        let field = format!("obstacles.polygons[{i}]");
        out.push(Obstacle::Polygon(Polygon::new(points_from(p, &field)?)));
    }
    Ok(out)
}

/// The items of a list or tuple (`field` named when it is neither).
fn items<'py>(obj: &Bound<'py, PyAny>, field: &str) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if let Ok(list) = obj.downcast::<PyList>() {
        return Ok(list.iter().collect());
    }
    if let Ok(tuple) = obj.downcast::<PyTuple>() {
        return Ok(tuple.iter().collect());
    }
    Err(bad_type(obj.py(), field, "must be a list"))
}

/// The site obstacles `(regions, polylines, rasters)`: each region `(outer, holes)`
/// (point lists), each polyline `(points, width, bulges, closed)`, each raster
/// `(origin_x, origin_y, resolution, yaw, rows, cols, bits)` (`bits` bytes, numpy's
/// `packbits` of the row-major cells). Only types are checked here.
pub fn site_from(obj: Option<&Bound<'_, PyAny>>) -> PyResult<SiteObstacles> {
    let mut site = SiteObstacles::default();
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(site);
    };
    let py = obj.py();
    let Ok((regions, polylines, rasters)) =
        obj.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>, Bound<'_, PyAny>)>()
    else {
        return Err(bad_type(
            py,
            "site",
            "must be (regions, polylines, rasters)",
        ));
    };
    for (i, r) in items(&regions, "obstacles.regions")?.iter().enumerate() {
        let field = format!("obstacles.regions[{i}]");
        let Ok((outer, holes)) = r.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() else {
            return Err(bad_type(py, &field, "must be (outer, holes)"));
        };
        let outer = points_from(&outer, &format!("{field}.outer"))?;
        let mut rings = Vec::new();
        for (h, ring) in items(&holes, &format!("{field}.holes"))?.iter().enumerate() {
            rings.push(points_from(ring, &format!("{field}.holes[{h}]"))?);
        }
        site.regions.push(Region {
            outer,
            holes: rings,
        });
    }
    for (i, p) in items(&polylines, "obstacles.polylines")?.iter().enumerate() {
        let field = format!("obstacles.polylines[{i}]");
        let Ok((points, width, bulges, closed)) =
            p.extract::<(Bound<'_, PyAny>, f64, Vec<f64>, bool)>()
        else {
            return Err(bad_type(
                py,
                &field,
                "must be (points, width, bulges, closed)",
            ));
        };
        let points = points_from(&points, &format!("{field}.points"))?;
        site.polylines.push(ThickPolyline {
            points,
            width,
            bulges,
            closed,
        });
    }
    for (i, r) in items(&rasters, "obstacles.rasters")?.iter().enumerate() {
        let field = format!("obstacles.rasters[{i}]");
        let Ok((ox, oy, resolution, yaw, rows, cols, bits)) =
            r.extract::<(f64, f64, f64, f64, usize, usize, Bound<'_, PyBytes>)>()
        else {
            let reason = "must be (origin_x, origin_y, resolution, yaw, rows, cols, bits: bytes)";
            return Err(bad_type(py, &field, reason));
        };
        let bits = bits.as_bytes().to_vec();
        site.rasters.push(Raster {
            origin: Point::new(ox, oy),
            resolution,
            yaw,
            rows,
            cols,
            bits,
        });
    }
    Ok(site)
}

/// A dict with `keys` in order, all `None`, and the keys as interned strings: copied
/// (one allocation of the right size, the keys' hashes kept) and filled, instead of
/// grown key by key.
struct Template {
    dict: Py<PyDict>,
    keys: Vec<Py<PyString>>,
}

impl Template {
    fn new(py: Python<'_>, keys: &[&'static str]) -> Self {
        let dict = PyDict::new(py);
        let keys: Vec<Py<PyString>> = keys
            .iter()
            .map(|k| PyString::intern(py, k).unbind())
            .collect();
        for k in &keys {
            dict.set_item(k.bind(py), py.None())
                .expect("a str key and None");
        }
        Self {
            dict: dict.unbind(),
            keys,
        }
    }

    /// A fresh dict of the template's keys with `values`, in order.
    fn fill<'py, V: IntoPyObject<'py> + Copy>(
        &self,
        py: Python<'py>,
        values: &[V],
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = self.dict.bind(py).copy()?;
        for (k, v) in self.keys.iter().zip(values) {
            d.set_item(k.bind(py), *v)?;
        }
        Ok(d)
    }
}

static METRICS_TEMPLATE: GILOnceCell<Template> = GILOnceCell::new();

/// A leg's or a structure's metrics as a fresh dict, in [`METRIC_NAMES`] order.
pub fn metrics_dict<'py>(py: Python<'py>, m: &Metrics) -> PyResult<Bound<'py, PyDict>> {
    let values = m.entries().map(|(_, v)| v);
    METRICS_TEMPLATE
        .get_or_init(py, || Template::new(py, &METRIC_NAMES))
        .fill(py, &values)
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

static STATS_TEMPLATE: GILOnceCell<Template> = GILOnceCell::new();

/// A leg's work counters as a fresh dict.
pub fn stats_dict<'py>(py: Python<'py>, s: &PlanStats) -> PyResult<Bound<'py, PyDict>> {
    let values = [
        s.expansions,
        s.samples,
        s.iterations,
        s.nodes,
        s.edges,
        s.collision_checks,
    ];
    STATS_TEMPLATE
        .get_or_init(py, || Template::new(py, &STATS_KEYS))
        .fill(py, &values)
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

/// A fresh buffer of `f64` rows of `N` columns filled from `rows`, without numpy: a
/// `memoryview` (format `d`, native byte order) over a new `bytearray`, of shape
/// `(rows, N)`, or one-dimensional and empty when there are no rows (a `memoryview`
/// cannot have a zero in its shape). `tolist()` gives the rows as lists, `numpy.asarray`
/// the same `(rows, N)` float64 array [`array_of_rows`] makes (writable, no copy; an
/// empty one reshaped by its reader), so the command line's plan need not import numpy.
fn buffer_of_rows<'py, const N: usize>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [f64; N]>,
) -> PyResult<Bound<'py, PyAny>> {
    let n = rows.len();
    let bytes = PyByteArray::new_with(py, n * N * 8, |buf| {
        let mut written = 0;
        for (chunk, row) in buf.chunks_exact_mut(N * 8).zip(rows) {
            for (out, v) in chunk.chunks_exact_mut(8).zip(row) {
                out.copy_from_slice(&v.to_ne_bytes());
            }
            written += 1;
        }
        assert_eq!(written, n, "row iterator shorter than its length");
        Ok(())
    })?;
    let view = PyMemoryView::from(bytes.as_any())?;
    if n == 0 {
        view.call_method1(intern!(py, "cast"), (intern!(py, "d"),))
    } else {
        view.call_method1(intern!(py, "cast"), (intern!(py, "d"), (n, N)))
    }
}

/// Elements packed one row each, `[kind, a, b, c, d, e]`: a line is kind 0 with its
/// start and end (`a, b` and `c, d`); an arc is kind 1 (counter-clockwise) or 2
/// (clockwise) with its centre, radius and start and end angles in degrees. Python's
/// codec (`beadpath.toolpath.element_from_row`) reads a row.
pub fn packed_elements<'py>(py: Python<'py>, elements: &[Element]) -> Bound<'py, PyArray2<f64>> {
    array_of_rows(py, elements.iter().map(element_row))
}

/// [`packed_elements`]' rows in a buffer (see [`buffer_of_rows`]): no numpy.
pub fn packed_elements_buffer<'py>(
    py: Python<'py>,
    elements: &[Element],
) -> PyResult<Bound<'py, PyAny>> {
    buffer_of_rows(py, elements.iter().map(element_row))
}

/// One element's packed row (see [`packed_elements`]).
fn element_row(e: &Element) -> [f64; 6] {
    match e {
        Element::Line(s) => [0.0, s.a.x, s.a.y, s.b.x, s.b.y, 0.0],
        Element::Arc(a) => [
            if a.ccw() { 1.0 } else { 2.0 },
            a.center.x,
            a.center.y,
            a.radius,
            a.start_angle.to_degrees(),
            a.end_angle().to_degrees(),
        ],
    }
}

/// Elements from packed rows (an (n, 6) float array, the form of
/// [`packed_elements`]): kind 0 a line, 1 or 2 an arc (counter-clockwise or clockwise,
/// angles in degrees). A row of another kind, a radius that is not positive or a value
/// that is not finite is refused naming `field[i]`.
pub fn elements_from(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<Vec<Element>> {
    let py = obj.py();
    let Ok(arr) = obj.extract::<PyReadonlyArray2<'_, f64>>() else {
        return Err(bad_type(
            py,
            field,
            "must be an (n, 6) float array of packed elements",
        ));
    };
    let a = arr.as_array();
    if a.ncols() != 6 && !a.is_empty() {
        let value = format!("array of shape {:?}", a.shape());
        return Err(bad_value(py, field, value, "must have shape (n, 6)"));
    }
    let mut out = Vec::with_capacity(a.nrows());
    for (i, r) in a.rows().into_iter().enumerate() {
        let at = || format!("{field}[{i}]");
        if r.iter().any(|v| !v.is_finite()) {
            return Err(bad_value(
                py,
                &at(),
                format!("{r}"),
                "must be finite numbers",
            ));
        }
        let e = match r[0] {
            0.0 => Element::Line(Segment::new(Point::new(r[1], r[2]), Point::new(r[3], r[4]))),
            k if k == 1.0 || k == 2.0 => {
                if r[3] <= 0.0 {
                    return Err(bad_value(
                        py,
                        &at(),
                        format!("{r}"),
                        "an arc's radius must be > 0",
                    ));
                }
                let (start, end) = (r[4].to_radians(), r[5].to_radians());
                let mut sweep = end - start;
                let tau = std::f64::consts::TAU;
                if k == 1.0 && sweep < 0.0 {
                    sweep += tau;
                } else if k == 2.0 && sweep > 0.0 {
                    sweep -= tau;
                }
                Element::Arc(Arc::new(Point::new(r[1], r[2]), r[3], start, sweep))
            }
            _ => {
                return Err(bad_value(
                    py,
                    &at(),
                    format!("{r}"),
                    "kind must be 0 (line), 1 or 2 (arc)",
                ));
            }
        };
        out.push(e);
    }
    Ok(out)
}

/// Points as a (k, 2) float64 array.
pub fn points_array<'py>(py: Python<'py>, pts: &[Point]) -> Bound<'py, PyArray2<f64>> {
    array_of_rows(py, pts.iter().map(|p| [p.x, p.y]))
}

/// Points as a `(k, 2)` buffer of `f64` (see [`buffer_of_rows`]): no numpy.
pub fn points_buffer<'py>(py: Python<'py>, pts: &[Point]) -> PyResult<Bound<'py, PyAny>> {
    buffer_of_rows(py, pts.iter().map(|p| [p.x, p.y]))
}

/// A word of the core (status, cause, mode) as an interned Python string.
pub fn word<'py>(py: Python<'py>, w: &'static str) -> Bound<'py, PyString> {
    PyString::intern(py, w)
}

/// A reason as a Python string (the empty one interned: an exact leg's).
pub fn reason_str<'py>(py: Python<'py>, r: &str) -> Bound<'py, PyString> {
    if r.is_empty() {
        intern!(py, "").clone()
    } else {
        PyString::new(py, r)
    }
}
