//! A print program's packed move table ([`beadpath_core::program_moves`]) read from
//! Python: an (n, 19) float64 array, one row per move.

use crate::errors::bad_value;
use beadpath_core::program_moves::{ProgramMove, COLUMNS};
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;

/// `v` as Python shows a float (`nan`, `inf`, `1e+300`).
pub fn py_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        let s = format!("{v:?}");
        match s.split_once('e') {
            Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
            _ => s,
        }
    }
}

/// The moves of `table` (`field` names it in errors): an `InvalidInputError` naming the
/// row and column of the first bad value.
pub fn moves_from(
    py: Python<'_>,
    table: &Bound<'_, PyAny>,
    field: &str,
) -> PyResult<Vec<ProgramMove>> {
    let Ok(arr) = table.extract::<PyReadonlyArray2<'_, f64>>() else {
        return Err(bad_value(
            py,
            field,
            "not a float64 array".into(),
            "must be an (n, 19) float64 array",
        ));
    };
    let a = arr.as_array();
    if a.ncols() != COLUMNS {
        let value = format!("array of shape {:?}", a.shape());
        return Err(bad_value(py, field, value, "must have shape (n, 19)"));
    }
    let mut out = Vec::with_capacity(a.nrows());
    let mut row = [0.0; COLUMNS];
    for (i, r) in a.rows().into_iter().enumerate() {
        for (dst, src) in row.iter_mut().zip(r.iter()) {
            *dst = *src;
        }
        match ProgramMove::from_row(i, &row) {
            Ok(m) => out.push(m),
            Err(p) => {
                return Err(bad_value(
                    py,
                    &format!("{field}[{}].{}", p.row, p.field),
                    py_float(p.value),
                    "must be finite (a flag 0 or 1, a whole number where a count is meant)",
                ))
            }
        }
    }
    Ok(out)
}
