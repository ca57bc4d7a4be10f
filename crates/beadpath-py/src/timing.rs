//! Motion timing ([`beadpath_core::timing::profile`]): the velocity profile along a
//! polyline under a machine's limits, and the timing of a whole program
//! ([`beadpath_core::program_timing`]). Convert, call the core, convert.

use crate::convert::points_from;
use crate::errors::{bad_value, run_core, Stop};
use beadpath_core::program_timing::{
    program_timing as timed, ProgramLimits, TimingProblem, MAX_CHORDS,
};
use beadpath_core::timing::{profile, Limits};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// The time-optimal profile along `points` (a list of `(x, y)` or an (n, 2) array) under
/// the limits (mm/s, mm/s², mm; the axis limits `(x, y)`, infinite for none); `radius`
/// per move the radius of the arc it is a chord of (infinite: straight; `None`: all
/// straight). Returns `(moves, time)`: per move `[length, entry, peak, exit, time]` as an
/// (n - 1, 5) array, and the total time (s).
#[pyfunction]
#[pyo3(signature = (points, v_max, a_max, junction_deviation, radius=None, v_axis=(f64::INFINITY, f64::INFINITY), a_axis=(f64::INFINITY, f64::INFINITY)))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
pub fn motion_profile<'py>(
    py: Python<'py>,
    points: Bound<'py, PyAny>,
    v_max: f64,
    a_max: f64,
    junction_deviation: f64,
    radius: Option<Vec<f64>>,
    v_axis: (f64, f64),
    a_axis: (f64, f64),
) -> PyResult<(Bound<'py, PyArray2<f64>>, f64)> {
    let pts = points_from(&points, "points")?;
    if let Some((i, p)) = pts.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(bad_value(
            py,
            &format!("points[{i}]"),
            format!("({}, {})", p.x, p.y),
            "must be finite",
        ));
    }
    let limits = checked(
        py,
        Limits {
            v_max,
            a_max,
            junction_deviation,
            v_axis,
            a_axis,
        },
    )?;
    let radius = radius.unwrap_or_default();
    if !radius.is_empty() && radius.len() + 1 != pts.len() {
        let value = format!("{} radii for {} points", radius.len(), pts.len());
        return Err(bad_value(
            py,
            "radius",
            value,
            "one per move (len(points) - 1)",
        ));
    }
    if let Some((i, r)) = radius
        .iter()
        .enumerate()
        .find(|(_, r)| r.is_nan() || **r <= 0.0)
    {
        return Err(bad_value(
            py,
            &format!("radius[{i}]"),
            format!("{r}"),
            "must be > 0 (inf: straight)",
        ));
    }
    let p = py.allow_threads(|| profile(&pts, &radius, &limits));
    let n = p.moves.len();
    let arr = PyArray2::<f64>::zeros(py, [n, 5], false);
    {
        let mut rw = arr.readwrite();
        let mut a = rw.as_array_mut();
        for (i, m) in p.moves.iter().enumerate() {
            for (j, v) in [m.0, m.1, m.2, m.3, m.4].into_iter().enumerate() {
                a[[i, j]] = v;
            }
        }
    }
    Ok((arr, p.time))
}

/// The timing of a whole program ([`beadpath_core::program_timing::program_timing`]):
/// `moves` its packed move table (an (n, 19) float64 array), the print and travel
/// speeds, the limits as [`motion_profile`] takes them and the arc tolerance of the
/// chords. Returns `(per_move, runs, per_leg)`: each move's time (an (n,) array); per run
/// `[print, first, moves, time, layer, profiled, inner_min, slow, length]` (an (r, 9)
/// array, `inner_min` NaN when the run has fewer than two chords); `(leg, seconds)` of
/// printing per leg in the order the legs are first printed.
#[pyfunction]
#[pyo3(signature = (moves, print_speed, travel_speed, a_max, junction_deviation, tolerance, v_axis=(f64::INFINITY, f64::INFINITY), a_axis=(f64::INFINITY, f64::INFINITY)))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
pub fn program_timing<'py>(
    py: Python<'py>,
    moves: Bound<'py, PyAny>,
    print_speed: f64,
    travel_speed: f64,
    a_max: f64,
    junction_deviation: f64,
    tolerance: f64,
    v_axis: (f64, f64),
    a_axis: (f64, f64),
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    Vec<(i64, f64)>,
)> {
    let moves = crate::program::moves_from(py, &moves, "moves")?;
    for (field, v) in [
        ("print_speed", print_speed),
        ("travel_speed", travel_speed),
        ("tolerance", tolerance),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad_value(py, field, format!("{v}"), "must be a number > 0"));
        }
    }
    let limits = checked(
        py,
        Limits {
            v_max: print_speed,
            a_max,
            junction_deviation,
            v_axis,
            a_axis,
        },
    )?;
    let lim = ProgramLimits {
        print_speed,
        travel_speed,
        limits,
        tolerance,
    };
    let answer = run_core(py, Stop::Never, |_| Ok(timed(&moves, &lim)))?;
    let t = match answer {
        Ok(t) => t,
        Err(TimingProblem::Radius(i, r)) => {
            return Err(bad_value(
                py,
                &format!("moves[{i}].arc.r"),
                format!("{r}"),
                "must be > 0",
            ))
        }
        Err(TimingProblem::TooManyChords(i)) => {
            return Err(bad_value(
                py,
                &format!("moves[{i}]"),
                format!("more than {MAX_CHORDS} chords"),
                "too many arc chords to time (a huge radius at a tiny arc tolerance)",
            ))
        }
    };
    let per_move = PyArray1::from_vec(py, t.per_move);
    let runs = PyArray2::<f64>::zeros(py, [t.runs.len(), 9], false);
    {
        let mut rw = runs.readwrite();
        let mut a = rw.as_array_mut();
        for (i, r) in t.runs.iter().enumerate() {
            #[allow(clippy::cast_precision_loss)]
            let row = [
                f64::from(u8::from(r.print)),
                r.first as f64,
                r.moves as f64,
                r.time,
                r.layer as f64,
                f64::from(u8::from(r.profiled)),
                r.inner_min,
                r.slow,
                r.length,
            ];
            for (j, v) in row.into_iter().enumerate() {
                a[[i, j]] = v;
            }
        }
    }
    Ok((per_move, runs, t.per_leg))
}

/// `limits` when every one is a number > 0 (the junction deviation >= 0), else the error
/// naming the first that is not.
fn checked(py: Python<'_>, limits: Limits) -> PyResult<Limits> {
    match limits.problem() {
        Some((field, v)) => Err(bad_value(
            py,
            field,
            format!("{v}"),
            "must be a number > 0 (junction_deviation >= 0)",
        )),
        None => Ok(limits),
    }
}
