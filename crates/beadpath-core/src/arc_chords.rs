//! The circumscribed polyline of an arc: its first and last vertex on the arc, the ones
//! between at radius `r / cos(d / 2)` (`d` the angular step), so every chord is tangent
//! to the arc and the polyline stays at most `tolerance` outside it and never inside it.
//! The same construction as `beadpath.export.program.arc_polyline`, operation for
//! operation, so both give the same bits.

use crate::program_moves::MoveArc;

/// The polyline's vertices from the arc's start to its end (`n + 2` points for `n`
/// steps: the start, one per step, the end); steps of at most 45 degrees.
#[must_use]
pub fn arc_chords(arc: &MoveArc, tolerance: f64) -> Vec<(f64, f64)> {
    let r = arc.r;
    let dmax = if r > 0.0 {
        2.0 * (r / (r + tolerance)).acos()
    } else {
        std::f64::consts::FRAC_PI_2
    };
    let dmax = dmax.min(std::f64::consts::FRAC_PI_4);
    let steps = (arc.sweep.abs() / dmax - 1e-12).ceil().max(1.0);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = steps as usize;
    #[allow(clippy::cast_precision_loss)]
    let d = arc.sweep / n as f64;
    let rv = r / (d / 2.0).cos();
    let mut pts = Vec::with_capacity(n + 2);
    pts.push(arc.point(0.0));
    for k in 0..n {
        #[allow(clippy::cast_precision_loss)]
        let a = arc.start + (k as f64 + 0.5) * d;
        pts.push((arc.cx + rv * a.cos(), arc.cy + rv * a.sin()));
    }
    pts.push(arc.point(1.0));
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_is_circumscribed() {
        let arc = MoveArc {
            cx: 0.0,
            cy: 0.0,
            r: 10.0,
            start: 0.0,
            sweep: std::f64::consts::FRAC_PI_2,
        };
        let pts = arc_chords(&arc, 0.05);
        assert!(pts.len() > 3);
        let (x, y) = pts[pts.len() - 1];
        assert!(x.abs() < 1e-12 && (y - 10.0).abs() < 1e-12);
        for &(x, y) in &pts[1..pts.len() - 1] {
            let d = x.hypot(y);
            assert!((10.0..=10.05 + 1e-9).contains(&d));
        }
    }
}
