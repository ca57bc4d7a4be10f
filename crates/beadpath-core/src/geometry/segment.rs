use super::Point;

/// A straight segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point.
    pub a: Point,
    /// End point.
    pub b: Point,
}

impl Segment {
    /// A segment between two points.
    #[must_use]
    pub const fn new(a: Point, b: Point) -> Self {
        Self { a, b }
    }

    /// Length of the segment.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.a.dist(self.b)
    }

    /// The point of the segment closest to `p`.
    #[must_use]
    pub fn closest_point(&self, p: Point) -> Point {
        let d = self.b - self.a;
        let l2 = d.norm2();
        if l2 == 0.0 {
            return self.a;
        }
        let t = ((p - self.a).dot(d) / l2).clamp(0.0, 1.0);
        self.a + d * t
    }

    /// Exact distance from `p` to the segment.
    ///
    /// ```
    /// use beadpath_core::geometry::{Point, Segment};
    /// let s = Segment::new(Point::new(0.0, 0.0), Point::new(10.0, 0.0));
    /// assert_eq!(s.dist_point(Point::new(5.0, 3.0)), 3.0);
    /// assert_eq!(s.dist_point(Point::new(13.0, 4.0)), 5.0);
    /// ```
    #[must_use]
    pub fn dist_point(&self, p: Point) -> f64 {
        self.closest_point(p).dist(p)
    }

    /// True when the two closed segments share at least one point.
    #[must_use]
    pub fn intersects(&self, o: &Self) -> bool {
        let d1 = orient(o.a, o.b, self.a);
        let d2 = orient(o.a, o.b, self.b);
        let d3 = orient(self.a, self.b, o.a);
        let d4 = orient(self.a, self.b, o.b);
        if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
            && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
        {
            return true;
        }
        (d1 == 0.0 && on_box(o.a, o.b, self.a))
            || (d2 == 0.0 && on_box(o.a, o.b, self.b))
            || (d3 == 0.0 && on_box(self.a, self.b, o.a))
            || (d4 == 0.0 && on_box(self.a, self.b, o.b))
    }

    /// Exact distance between two segments (0 when they intersect).
    #[must_use]
    pub fn dist_segment(&self, o: &Self) -> f64 {
        if self.intersects(o) {
            return 0.0;
        }
        self.dist_point(o.a)
            .min(self.dist_point(o.b))
            .min(o.dist_point(self.a))
            .min(o.dist_point(self.b))
    }
}

/// Twice the signed area of the triangle `a, b, c` (positive when counter-clockwise).
#[must_use]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b - a).cross(c - a)
}

fn on_box(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
        Segment::new(Point::new(ax, ay), Point::new(bx, by))
    }

    #[test]
    fn crossing_segments_have_zero_distance() {
        assert_eq!(s(0., 0., 2., 2.).dist_segment(&s(0., 2., 2., 0.)), 0.0);
    }

    #[test]
    fn parallel_segments() {
        assert!((s(0., 0., 4., 0.).dist_segment(&s(1., 3., 3., 3.)) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn collinear_touching() {
        assert_eq!(s(0., 0., 2., 0.).dist_segment(&s(2., 0., 3., 0.)), 0.0);
        assert!((s(0., 0., 2., 0.).dist_segment(&s(3., 0., 4., 0.)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_segment() {
        let p = s(1., 1., 1., 1.);
        assert!((p.dist_point(Point::new(4., 5.)) - 5.0).abs() < 1e-12);
    }
}
