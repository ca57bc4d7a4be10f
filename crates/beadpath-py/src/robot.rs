//! A robot program's per-move numbers ([`beadpath_core::robot_targets`]): the nozzle's
//! tangent headings and the RAPID robtargets of the packed move table. Convert, call the
//! core, convert.

use crate::errors::{bad_value, run_core, Stop};
use beadpath_core::robot_targets::{rapid_targets as targets, tangent_headings as headings_of};
use pyo3::prelude::*;

/// Headings per move and the turns in place `(before move, heading)`.
type Headings = (Vec<f64>, Vec<(usize, f64)>);

/// The nozzle's heading (deg, unwound) at each move's end of `moves` (the packed move
/// table) and the turns in place `(before move, heading)`, with `offset` deg added to
/// the path's direction and a turn where a bead's start turns it more than `max_step`.
#[pyfunction]
pub fn tangent_headings(
    py: Python<'_>,
    moves: Bound<'_, PyAny>,
    offset: f64,
    max_step: f64,
) -> PyResult<Headings> {
    let moves = crate::program::moves_from(py, &moves, "moves")?;
    run_core(py, Stop::Never, |_| {
        Ok(headings_of(&moves, offset, max_step))
    })
}

/// The RAPID robtargets each move of `moves` (the packed move table) goes to, one per
/// line of a text, and how many each move has: its end, or with `movec` an arc's pieces
/// of at most 90 deg as `via, end, ...`; none for a lift from an unknown position. `decimals` of the positions, the orientation
/// `quaternion` (scalar first) turned about z by `headings[i]` deg (empty: not turned).
#[pyfunction]
pub fn rapid_targets(
    py: Python<'_>,
    moves: Bound<'_, PyAny>,
    decimals: usize,
    quaternion: [f64; 4],
    headings: Vec<f64>,
    movec: bool,
) -> PyResult<(String, Vec<u32>)> {
    let moves = crate::program::moves_from(py, &moves, "moves")?;
    if decimals > 12 {
        return Err(bad_value(
            py,
            "decimals",
            format!("{decimals}"),
            "must be at most 12",
        ));
    }
    if !headings.is_empty() && headings.len() != moves.len() {
        let value = format!("{} values for {} moves", headings.len(), moves.len());
        return Err(bad_value(py, "headings", value, "one per move"));
    }
    run_core(py, Stop::Never, |_| {
        Ok(targets(&moves, decimals, quaternion, &headings, movec))
    })
}
