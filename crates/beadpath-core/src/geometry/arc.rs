use super::{Point, Segment};
use std::f64::consts::TAU;

/// A circular arc: centre, radius, start angle and signed sweep (radians; positive
/// is counter-clockwise). A sweep of magnitude `>= 2 pi` is the full circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// Centre of the supporting circle.
    pub center: Point,
    /// Radius (mm), `> 0`.
    pub radius: f64,
    /// Angle of the start point, radians.
    pub start_angle: f64,
    /// Signed sweep, radians (positive = counter-clockwise).
    pub sweep: f64,
}

/// Angular slack when deciding whether a direction lies on an arc.
const ANGLE_EPS: f64 = 1e-12;

impl Arc {
    /// An arc from its centre, radius, start angle and signed sweep.
    #[must_use]
    pub const fn new(center: Point, radius: f64, start_angle: f64, sweep: f64) -> Self {
        Self {
            center,
            radius,
            start_angle,
            sweep,
        }
    }

    /// End angle, `start_angle + sweep`.
    #[must_use]
    pub fn end_angle(&self) -> f64 {
        self.start_angle + self.sweep
    }

    /// True when the arc runs counter-clockwise.
    #[must_use]
    pub fn ccw(&self) -> bool {
        self.sweep >= 0.0
    }

    /// Point at parameter `t` in `[0, 1]`.
    #[must_use]
    pub fn point_at(&self, t: f64) -> Point {
        self.center + Point::from_angle(self.start_angle + self.sweep * t) * self.radius
    }

    /// Start point.
    #[must_use]
    pub fn start(&self) -> Point {
        self.point_at(0.0)
    }

    /// End point.
    #[must_use]
    pub fn end(&self) -> Point {
        self.point_at(1.0)
    }

    /// Arc length.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// True when the direction `theta` (radians, from the centre) lies on the arc.
    #[must_use]
    pub fn contains_angle(&self, theta: f64) -> bool {
        if self.sweep.abs() >= TAU {
            return true;
        }
        let d = if self.sweep >= 0.0 {
            (theta - self.start_angle).rem_euclid(TAU)
        } else {
            (self.start_angle - theta).rem_euclid(TAU)
        };
        d <= self.sweep.abs() + ANGLE_EPS || d >= TAU - ANGLE_EPS
    }

    /// Exact distance from `p` to the arc.
    ///
    /// ```
    /// use beadpath_core::geometry::{Arc, Point};
    /// use std::f64::consts::PI;
    /// // upper half of the unit circle
    /// let a = Arc::new(Point::new(0.0, 0.0), 1.0, 0.0, PI);
    /// assert!((a.dist_point(Point::new(0.0, 3.0)) - 2.0).abs() < 1e-12);
    /// assert!((a.dist_point(Point::new(0.0, -1.0)) - 2f64.sqrt()).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn dist_point(&self, p: Point) -> f64 {
        let v = p - self.center;
        let r = v.norm();
        if r > 0.0 && self.contains_angle(v.angle()) {
            return (r - self.radius).abs();
        }
        if r == 0.0 {
            return self.radius;
        }
        p.dist(self.start()).min(p.dist(self.end()))
    }

    /// Exact distance between the arc and a segment (0 when they meet).
    #[must_use]
    pub fn dist_segment(&self, s: &Segment) -> f64 {
        let mut best = self
            .dist_point(s.a)
            .min(self.dist_point(s.b))
            .min(s.dist_point(self.start()))
            .min(s.dist_point(self.end()));
        let d = s.b - s.a;
        let l2 = d.norm2();
        if l2 == 0.0 {
            return best;
        }
        let c = self.center;
        // Foot of the perpendicular from the centre onto the supporting line.
        let t = (c - s.a).dot(d) / l2;
        let q = s.a + d * t;
        let h = q.dist(c);
        if (0.0..=1.0).contains(&t) && h > 0.0 {
            let n = (q - c) * (1.0 / h);
            if self.contains_angle(n.angle()) {
                best = best.min((h - self.radius).abs());
            }
            if self.contains_angle((-n).angle()) {
                best = best.min(h + self.radius);
            }
        }
        // Intersections of the supporting line with the circle.
        if h <= self.radius {
            let half = (self.radius * self.radius - h * h).max(0.0).sqrt() / l2.sqrt();
            for tt in [t - half, t + half] {
                if (0.0..=1.0).contains(&tt) {
                    let x = s.a + d * tt;
                    if self.contains_angle((x - c).angle()) {
                        return 0.0;
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn contains_angle_both_directions() {
        let ccw = Arc::new(p(0., 0.), 1.0, 0.0, PI / 2.0);
        assert!(ccw.contains_angle(PI / 4.0));
        assert!(!ccw.contains_angle(-PI / 4.0));
        let cw = Arc::new(p(0., 0.), 1.0, 0.0, -PI / 2.0);
        assert!(cw.contains_angle(-PI / 4.0));
        assert!(!cw.contains_angle(PI / 4.0));
    }

    #[test]
    fn segment_crossing_arc() {
        let a = Arc::new(p(0., 0.), 1.0, 0.0, PI);
        let s = Segment::new(p(-2., 0.5), p(2., 0.5));
        assert_eq!(a.dist_segment(&s), 0.0);
        // the same line below the centre does not meet the upper half
        let s2 = Segment::new(p(-2., -0.5), p(2., -0.5));
        assert!((a.dist_segment(&s2) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn segment_outside_arc_perpendicular_foot() {
        let a = Arc::new(p(0., 0.), 1.0, 0.0, PI);
        let s = Segment::new(p(-2., 3.), p(2., 3.));
        assert!((a.dist_segment(&s) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn segment_inside_circle() {
        let a = Arc::new(p(0., 0.), 2.0, 0.0, TAU);
        let s = Segment::new(p(-0.5, 0.), p(0.5, 0.));
        assert!((a.dist_segment(&s) - 1.5).abs() < 1e-12);
    }
}
