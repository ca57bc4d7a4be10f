//! A print's moves built in the core ([`beadpath_core::program_build`]) and split for
//! the pump ([`beadpath_core::program_process`]): float64 arrays in, the packed move
//! table out. Convert, call the core, convert.

use crate::errors::{bad_value, run_core, Stop};
use crate::program::py_float;
use beadpath_core::program_build::{
    build_moves as build, elements_from, steps_from, BuildProblem, ELEMENT_COLUMNS, MAX_MOVES,
    STEP_COLUMNS,
};
use beadpath_core::program_moves::COLUMNS;
use beadpath_core::program_process::split_for_pump;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;

/// The numbers of `array` (an (n, `columns`) float64 array named `field`), row-major.
fn rows_of(
    py: Python<'_>,
    array: &Bound<'_, PyAny>,
    field: &str,
    columns: usize,
) -> PyResult<Vec<f64>> {
    let Ok(arr) = array.extract::<PyReadonlyArray2<'_, f64>>() else {
        return Err(bad_value(
            py,
            field,
            "not a float64 array".into(),
            &format!("must be an (n, {columns}) float64 array"),
        ));
    };
    let a = arr.as_array();
    if a.ncols() != columns {
        let value = format!("array of shape {:?}", a.shape());
        return Err(bad_value(
            py,
            field,
            value,
            &format!("must have shape (n, {columns})"),
        ));
    }
    Ok(a.as_slice()
        .map_or_else(|| a.iter().copied().collect(), <[f64]>::to_vec))
}

/// `rows` (row-major, `columns` per row) as an (n, columns) array.
fn table<'py>(
    py: Python<'py>,
    rows: Vec<f64>,
    columns: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = rows.len() / columns;
    PyArray1::from_vec(py, rows).reshape([n, columns])
}

/// A gap: `(check, x, y, nozzle x, y, z)`.
type Gap = (usize, f64, f64, f64, f64, f64);

/// Build a print's moves: `steps` an (n, 10) array of building steps, `elements` an
/// (m, 10) array of the legs' elements (see `beadpath_core::program_build`), arcs kept
/// (`keep_arcs`) or as chords within `tolerance` mm. Returns `(table, printed, gap)`:
/// the (k, 19) move table, the printed length (mm), and `None` or the first gap
/// `(check, x, y, nozzle x, nozzle y, nozzle z)` (the table then holds the moves before it).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn build_print_moves<'py>(
    py: Python<'py>,
    steps: Bound<'py, PyAny>,
    elements: Bound<'py, PyAny>,
    tolerance: f64,
    keep_arcs: bool,
) -> PyResult<(Bound<'py, PyArray2<f64>>, f64, Option<Gap>)> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(bad_value(
            py,
            "tolerance",
            py_float(tolerance),
            "must be finite and > 0",
        ));
    }
    let els = rows_of(py, &elements, "elements", ELEMENT_COLUMNS)?;
    let stp = rows_of(py, &steps, "steps", STEP_COLUMNS)?;
    let problem = |py: Python<'_>, p: BuildProblem| match p {
        BuildProblem::Bad {
            table,
            row,
            column,
            value,
        } => bad_value(
            py,
            &format!("{table}[{row}][{column}]"),
            py_float(value),
            "must be finite (a code, flag, whole number or index in range where one is meant)",
        ),
        BuildProblem::TooMany { element: Some(i) } => bad_value(
            py,
            &format!("elements[{i}]"),
            "an arc".into(),
            "gives more than 1000000 chords at this tolerance",
        ),
        _ => bad_value(
            py,
            "steps",
            format!("{} steps", stp.len() / STEP_COLUMNS),
            &format!("make more than {MAX_MOVES} moves"),
        ),
    };
    let els = elements_from(&els).map_err(|p| problem(py, p))?;
    let stp_parsed = steps_from(&stp, els.len()).map_err(|p| problem(py, p))?;
    let answer = run_core(py, Stop::Never, |_| {
        Ok(build(&stp_parsed, &els, tolerance, keep_arcs))
    })?;
    match answer {
        Ok(b) => Ok((table(py, b.table, COLUMNS)?, b.printed, None)),
        Err(BuildProblem::Gap {
            check: usize::MAX, ..
        }) => Err(bad_value(
            py,
            "steps",
            format!("{} steps", stp.len() / STEP_COLUMNS),
            "a step needs the nozzle's position before any is known",
        )),
        Err(BuildProblem::Gap { check, at, nozzle }) => {
            // the moves before the gap are not needed: the caller raises
            Ok((
                table(py, Vec::new(), COLUMNS)?,
                0.0,
                Some((check, at.0, at.1, nozzle[0], nozzle[1], nozzle[2])),
            ))
        }
        Err(p) => Err(problem(py, p)),
    }
}

/// `moves` (the packed (n, 19) table) split for the pump's `lead` and `lag` (mm):
/// `(table, events, short)` with `events` a list of `(before move, on, mm ahead)` and
/// `short` the beads with less travel before them than the lead.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn pump_split<'py>(
    py: Python<'py>,
    moves: Bound<'py, PyAny>,
    lead: f64,
    lag: f64,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<(usize, bool, f64)>, usize)> {
    for (name, v) in [("lead", lead), ("lag", lag)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad_value(py, name, py_float(v), "must be finite and >= 0"));
        }
    }
    // read through the one row check (names the first bad value)
    crate::program::moves_from(py, &moves, "moves")?;
    let rows = rows_of(py, &moves, "moves", COLUMNS)?;
    let s = run_core(py, Stop::Never, |_| Ok(split_for_pump(&rows, lead, lag)))?;
    let events = s.events.iter().map(|e| (e.before, e.on, e.ahead)).collect();
    Ok((table(py, s.table, COLUMNS)?, events, s.short))
}
