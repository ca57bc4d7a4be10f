//! The sensor's question ([`beadpath_core::sensing::first_within`]): where along a path
//! each obstacle first comes within range. Convert, call the core, convert.

use crate::convert::{elements_from, obstacles_from};
use crate::errors::bad_value;
use beadpath_core::env::Obstacle;
use beadpath_core::sensing::first_within as core_first_within;
use pyo3::prelude::*;

/// For each obstacle (the circles, then the polygons, as `plan` takes them) the length
/// along `elements` (packed rows) of the path's first point within `range` mm of it,
/// `None` when no point is.
#[pyfunction]
pub fn first_within(
    py: Python<'_>,
    elements: Bound<'_, PyAny>,
    circles: Bound<'_, PyAny>,
    polygons: Bound<'_, PyAny>,
    range: f64,
) -> PyResult<Vec<Option<f64>>> {
    if !(range.is_finite() && range >= 0.0) {
        return Err(bad_value(
            py,
            "range",
            format!("{range}"),
            "must be a number >= 0",
        ));
    }
    let path = elements_from(&elements, "elements")?;
    let obstacles = obstacles_from(&circles, &polygons)?;
    // the distances need finite obstacles (polygons of 3 points and more)
    for (i, o) in obstacles.iter().enumerate() {
        let (field, ok) = match o {
            Obstacle::Circle { center, radius } => (
                format!("circles[{i}]"),
                center.x.is_finite()
                    && center.y.is_finite()
                    && radius.is_finite()
                    && *radius >= 0.0,
            ),
            Obstacle::Polygon(p) => (
                format!("polygons[{}]", i),
                p.vertices.len() >= 3
                    && p.vertices
                        .iter()
                        .all(|v| v.x.is_finite() && v.y.is_finite()),
            ),
        };
        if !ok {
            return Err(bad_value(
                py,
                &field,
                format!("{o:?}"),
                "must be finite, a radius >= 0, a polygon of 3 points or more",
            ));
        }
    }
    Ok(py.allow_threads(|| {
        obstacles
            .iter()
            .map(|o| core_first_within(&path, o, range))
            .collect()
    }))
}
