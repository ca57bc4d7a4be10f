//! Motion timing: the velocity profile a machine runs along a toolpath under its limits,
//! and the time it takes.
//!
//! The path is a polyline (arcs given as their chords, with the radius of the arc each
//! chord approximates so the centripetal limit holds on it). The profile is the
//! time-optimal one under a path speed `v_max`, a path acceleration `a_max` (both also
//! per axis, for gantries: a move along direction `u` may go at most `v_axis / |u_axis|`
//! and accelerate at most `a_axis / |u_axis|` on each axis), a centripetal limit
//! `sqrt(a_max r)` on arcs, and a speed at each corner from the junction deviation `delta`
//! (the corner is rounded by a circle that stays within `delta` of it, taken at its
//! centripetal limit: `v = sqrt(a R)`, `R = delta sin(t / 2) / (1 - sin(t / 2))` for the
//! angle `t` between the two moves; a straight joint keeps full speed, a reversal stops),
//! the model of Grbl and Marlin. The machine starts and ends at rest. Accelerations are
//! trapezoidal (no jerk limit): a backward pass caps each entry speed by what can still
//! be braked to the next, a forward pass by what can be reached from the last; each move
//! then accelerates, cruises and brakes.

use crate::geometry::Point;

/// A machine's motion limits (mm/s, mm/s², mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Path speed (the programmed feed), mm/s.
    pub v_max: f64,
    /// Path acceleration, mm/s².
    pub a_max: f64,
    /// Junction deviation, mm (0: every corner is a stop).
    pub junction_deviation: f64,
    /// Per-axis speed limits (x, y), mm/s; infinite for none.
    pub v_axis: (f64, f64),
    /// Per-axis acceleration limits (x, y), mm/s²; infinite for none.
    pub a_axis: (f64, f64),
}

impl Limits {
    /// Limits of a path speed and acceleration alone (no axis limits) with a junction
    /// deviation.
    #[must_use]
    pub fn path(v_max: f64, a_max: f64, junction_deviation: f64) -> Self {
        Self {
            v_max,
            a_max,
            junction_deviation,
            v_axis: (f64::INFINITY, f64::INFINITY),
            a_axis: (f64::INFINITY, f64::INFINITY),
        }
    }

    /// Why the limits cannot time a path, naming the field, or `None`.
    #[must_use]
    pub fn problem(&self) -> Option<(&'static str, f64)> {
        let positive = |v: f64| v > 0.0 && !v.is_nan();
        [
            (
                "v_max",
                self.v_max,
                positive(self.v_max) && self.v_max.is_finite(),
            ),
            (
                "a_max",
                self.a_max,
                positive(self.a_max) && self.a_max.is_finite(),
            ),
            (
                "junction_deviation",
                self.junction_deviation,
                self.junction_deviation >= 0.0 && self.junction_deviation.is_finite(),
            ),
            ("v_axis.x", self.v_axis.0, positive(self.v_axis.0)),
            ("v_axis.y", self.v_axis.1, positive(self.v_axis.1)),
            ("a_axis.x", self.a_axis.0, positive(self.a_axis.0)),
            ("a_axis.y", self.a_axis.1, positive(self.a_axis.1)),
        ]
        .into_iter()
        .find(|&(_, _, ok)| !ok)
        .map(|(f, v, _)| (f, v))
    }
}

/// The profile of a path: per move, its length, entry, peak and exit speeds and time;
/// per point, the speed there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile {
    /// Per move: (length mm, entry mm/s, peak mm/s, exit mm/s, time s).
    pub moves: Vec<(f64, f64, f64, f64, f64)>,
    /// The total time, s.
    pub time: f64,
}

impl Profile {
    /// The speed at each point of the path (entry of each move, then the last exit).
    #[must_use]
    pub fn speeds(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.moves.iter().map(|m| m.1).collect();
        if let Some(m) = self.moves.last() {
            v.push(m.3);
        }
        v
    }
}

/// The time-optimal profile along `points` under `limits` (see the module docs);
/// `radius[i]` is the radius of the arc move `i` (from point `i` to `i + 1`) lies on,
/// infinite for a straight move (empty: all straight). Moves of zero length are kept
/// with zero time.
///
/// ```
/// use beadpath_core::geometry::Point;
/// use beadpath_core::timing::{profile, Limits};
/// // 100 mm at up to 50 mm/s, 100 mm/s²: 0.5 s up, 1.5 s at speed, 0.5 s down
/// let p = profile(&[Point::new(0.0, 0.0), Point::new(100.0, 0.0)], &[], &Limits::path(50.0, 100.0, 0.05));
/// assert!((p.time - 2.5).abs() < 1e-12);
/// ```
#[must_use]
pub fn profile(points: &[Point], radius: &[f64], limits: &Limits) -> Profile {
    let n = points.len().saturating_sub(1);
    if n == 0 {
        return Profile::default();
    }
    let mut len = vec![0.0; n];
    let mut dir = vec![Point::new(0.0, 0.0); n];
    let mut vcap = vec![0.0; n];
    let mut acc = vec![0.0; n];
    for i in 0..n {
        let d = points[i + 1] - points[i];
        let l = d.norm();
        len[i] = l;
        let u = if l > 0.0 {
            d * (1.0 / l)
        } else {
            Point::new(0.0, 0.0)
        };
        dir[i] = u;
        let per = |lim: (f64, f64), base: f64| {
            let mut v = base;
            if u.x != 0.0 {
                v = v.min(lim.0 / u.x.abs());
            }
            if u.y != 0.0 {
                v = v.min(lim.1 / u.y.abs());
            }
            v
        };
        let a = per(limits.a_axis, limits.a_max);
        acc[i] = a;
        let mut v = per(limits.v_axis, limits.v_max);
        let r = radius.get(i).copied().unwrap_or(f64::INFINITY);
        if r.is_finite() {
            v = v.min((a * r).sqrt());
        }
        vcap[i] = v;
    }
    // the speed limit at each point: 0 at the ends, the junction's inside
    let mut vj = vec![0.0; n + 1];
    for k in 1..n {
        let (a, b) = (dir[k - 1], dir[k]);
        let cap = vcap[k - 1].min(vcap[k]);
        if len[k - 1] == 0.0 || len[k] == 0.0 {
            vj[k] = cap;
            continue;
        }
        let cos = (a.x * b.x + a.y * b.y).clamp(-1.0, 1.0);
        // t: the angle between the moves' directions reversed, pi for a straight joint
        let sin_half = ((1.0 + cos) / 2.0).sqrt(); // sin(t / 2) with cos t = -cos
        let v = if sin_half >= 1.0 - 1e-12 {
            cap
        } else {
            let r = limits.junction_deviation * sin_half / (1.0 - sin_half);
            (acc[k - 1].min(acc[k]) * r).sqrt()
        };
        vj[k] = v.min(cap);
    }
    // backward: each point's speed can still be braked to the next
    for k in (0..n).rev() {
        vj[k] = vj[k].min((vj[k + 1] * vj[k + 1] + 2.0 * acc[k] * len[k]).sqrt());
    }
    // forward: each point's speed can be reached from the last
    for k in 0..n {
        vj[k + 1] = vj[k + 1].min((vj[k] * vj[k] + 2.0 * acc[k] * len[k]).sqrt());
    }
    let mut moves = Vec::with_capacity(n);
    let mut total = 0.0;
    for k in 0..n {
        let (v0, v1, a, l) = (vj[k], vj[k + 1], acc[k], len[k]);
        let peak = vcap[k]
            .min(((2.0 * a * l + v0 * v0 + v1 * v1) / 2.0).sqrt())
            .max(v0.max(v1));
        let t = if l == 0.0 {
            0.0
        } else {
            let d1 = (peak * peak - v0 * v0) / (2.0 * a);
            let d2 = (peak * peak - v1 * v1) / (2.0 * a);
            let cruise = (l - d1 - d2).max(0.0);
            (peak - v0) / a + (peak - v1) / a + if peak > 0.0 { cruise / peak } else { 0.0 }
        };
        total += t;
        moves.push((l, v0, peak, v1, t));
    }
    Profile { moves, time: total }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn a_short_move_never_reaches_full_speed() {
        // 10 mm at 100 mm/s² from rest to rest: a triangle, peak sqrt(a L) = 31.6 mm/s
        let pr = profile(
            &[p(0.0, 0.0), p(10.0, 0.0)],
            &[],
            &Limits::path(50.0, 100.0, 0.05),
        );
        let m = pr.moves[0];
        assert!((m.2 - 1000f64.sqrt()).abs() < 1e-12);
        assert!((pr.time - 2.0 * 1000f64.sqrt() / 100.0).abs() < 1e-12);
    }

    #[test]
    fn a_straight_joint_keeps_speed_and_a_reversal_stops() {
        let lim = Limits::path(50.0, 100.0, 0.05);
        let straight = profile(&[p(0.0, 0.0), p(50.0, 0.0), p(100.0, 0.0)], &[], &lim);
        assert!((straight.time - 2.5).abs() < 1e-12);
        assert!((straight.speeds()[1] - 50.0).abs() < 1e-12);
        let back = profile(&[p(0.0, 0.0), p(50.0, 0.0), p(0.0, 0.0)], &[], &lim);
        assert_eq!(back.speeds()[1], 0.0);
        // a right angle: sin(45 deg) = 0.707, R = 0.05 * 0.707 / 0.293 = 0.1207 mm
        let corner = profile(&[p(0.0, 0.0), p(50.0, 0.0), p(50.0, 50.0)], &[], &lim);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let want = (100.0 * 0.05 * h / (1.0 - h)).sqrt();
        assert!((corner.speeds()[1] - want).abs() < 1e-9);
    }

    #[test]
    fn axis_limits_slow_a_diagonal_and_arcs_keep_their_centripetal_limit() {
        let mut lim = Limits::path(100.0, 1000.0, 0.05);
        lim.v_axis = (50.0, 50.0);
        // along the diagonal each axis moves at v / sqrt 2: the path may go 70.7 mm/s
        let d = profile(&[p(0.0, 0.0), p(1000.0, 1000.0)], &[], &lim);
        assert!((d.moves[0].2 - 50.0 * 2f64.sqrt()).abs() < 1e-9);
        let arc = profile(
            &[p(0.0, 0.0), p(100.0, 0.0)],
            &[4.0],
            &Limits::path(100.0, 1000.0, 0.05),
        );
        assert!((arc.moves[0].2 - (1000.0f64 * 4.0).sqrt()).abs() < 1e-9);
    }
}
