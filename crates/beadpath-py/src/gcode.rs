//! G-code move lines ([`beadpath_core::gcode_lines::gcode_lines`]): the moves of a
//! program as G-code text. Convert, call the core, convert.

use crate::errors::{bad_value, run_core, Stop};
use beadpath_core::gcode_lines::{gcode_lines as write_lines, GcodeEvent, GcodeFormat};
use pyo3::prelude::*;
use std::collections::HashMap;

/// The G-code lines (each ending in a newline) of `moves` (the packed move table):
/// `xy_decimals`, `e_decimals`, `relative` E, the print and travel feeds (mm/min), the
/// rotary `axis` ("" for none), the bead and feedstock areas, `areas` (stroke -> bead
/// area), `layer_z` (layer -> z); `events` as `(before move, kind, amount, text)` with
/// kind 0 a whole line `text`, 1 an E move of `amount` followed by `text`, 2 a turn to
/// `amount` deg; `headings` and `speeds` per move (empty: none).
#[pyfunction]
#[pyo3(signature = (moves, xy_decimals, e_decimals, relative, print_feed, travel_feed, axis, bead_area, feed_area, areas, layer_z, events, headings=Vec::new(), speeds=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn gcode_lines(
    py: Python<'_>,
    moves: Bound<'_, PyAny>,
    xy_decimals: usize,
    e_decimals: usize,
    relative: bool,
    print_feed: f64,
    travel_feed: f64,
    axis: String,
    bead_area: f64,
    feed_area: f64,
    areas: HashMap<i64, f64>,
    layer_z: HashMap<i64, f64>,
    events: Vec<(usize, u8, f64, String)>,
    headings: Vec<f64>,
    speeds: Vec<f64>,
) -> PyResult<String> {
    let moves = crate::program::moves_from(py, &moves, "moves")?;
    if xy_decimals > 12 || e_decimals > 12 {
        let value = format!("{xy_decimals}, {e_decimals}");
        return Err(bad_value(py, "decimals", value, "must be at most 12"));
    }
    for (name, v) in [("headings", &headings), ("speeds", &speeds)] {
        if !v.is_empty() && v.len() != moves.len() {
            let value = format!("{} values for {} moves", v.len(), moves.len());
            return Err(bad_value(py, name, value, "one per move"));
        }
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(bad_value(
                py,
                &format!("{name}[{i}]"),
                format!("{x}"),
                "must be finite",
            ));
        }
    }
    let mut evs = Vec::with_capacity(events.len());
    let mut last = 0;
    for (k, (i, kind, amount, text)) in events.into_iter().enumerate() {
        let field = format!("events[{k}]");
        if i > moves.len() || i < last {
            let value = format!("before move {i}");
            return Err(bad_value(
                py,
                &field,
                value,
                "events in order, before a move or after the last",
            ));
        }
        last = i;
        if !amount.is_finite() {
            return Err(bad_value(py, &field, format!("{amount}"), "must be finite"));
        }
        let e = match kind {
            0 => GcodeEvent::Line(text),
            1 => GcodeEvent::Extrude { amount, tail: text },
            2 => GcodeEvent::Turn(amount),
            _ => {
                return Err(bad_value(
                    py,
                    &field,
                    format!("kind {kind}"),
                    "kind 0, 1 or 2",
                ))
            }
        };
        evs.push((i, e));
    }
    let fmt = GcodeFormat {
        xy_decimals,
        e_decimals,
        relative,
        print_feed,
        travel_feed,
        axis,
        bead_area,
        feed_area,
        areas,
        layer_z,
    };
    run_core(py, Stop::Never, |_| {
        Ok(write_lines(&moves, &fmt, &evs, &headings, &speeds))
    })
}
