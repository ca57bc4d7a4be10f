//! A robot program's per-move numbers ([`beadpath_core::robot_targets`],
//! [`beadpath_core::krl_lines`]): the nozzle's tangent headings, the RAPID robtargets and
//! the KRL motion lines of the packed move table. Convert, call the core, convert.

use crate::errors::{bad_value, run_core, Stop};
use beadpath_core::krl_lines::{krl_motions as motions, KrlFrames};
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
    let moves = checked_moves(py, &moves, decimals, &headings)?;
    run_core(py, Stop::Never, |_| {
        Ok(targets(&moves, decimals, quaternion, &headings, movec))
    })
}

/// The packed move table `moves`, with `decimals` at most 12 and `headings` empty or one
/// per move.
fn checked_moves(
    py: Python<'_>,
    moves: &Bound<'_, PyAny>,
    decimals: usize,
    headings: &[f64],
) -> PyResult<Vec<beadpath_core::program_moves::ProgramMove>> {
    let moves = crate::program::moves_from(py, moves, "moves")?;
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
    Ok(moves)
}

/// The KRL motion lines of each move of `moves` (the packed move table) that has a start,
/// one per line of a text, and how many each move has: `LIN` to its end, or with `circ`
/// an arc's pieces of at most 90 deg as `CIRC`; positions with `decimals` decimals, the
/// tool's A angle `a` turned by `headings[i]` deg (empty: `a_text`, Python's `f"{a:g}"`),
/// then `bc_text` (`B ..,C ..`, as Python writes them). The texts are numbers Python
/// formatted, no user text.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn krl_motions(
    py: Python<'_>,
    moves: Bound<'_, PyAny>,
    decimals: usize,
    a: f64,
    a_text: String,
    bc_text: String,
    headings: Vec<f64>,
    circ: bool,
) -> PyResult<(String, Vec<u32>)> {
    let moves = checked_moves(py, &moves, decimals, &headings)?;
    let frames = KrlFrames {
        decimals,
        a,
        a_text,
        bc_text,
        circ,
    };
    run_core(py, Stop::Never, |_| Ok(motions(&moves, &frames, &headings)))
}
