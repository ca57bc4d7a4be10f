use super::{Arc, Point, Segment};

/// A simple polygon given by its vertices in order (either orientation; not repeated
/// at the end).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Vertices in order.
    pub vertices: Vec<Point>,
}

impl Polygon {
    /// A polygon from its vertices.
    #[must_use]
    pub fn new(vertices: Vec<Point>) -> Self {
        Self { vertices }
    }

    /// Iterator over the closed boundary's edges.
    pub fn edges(&self) -> impl Iterator<Item = Segment> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| Segment::new(self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// Signed area (positive when counter-clockwise).
    #[must_use]
    pub fn signed_area(&self) -> f64 {
        self.edges().map(|e| e.a.cross(e.b)).sum::<f64>() / 2.0
    }

    /// True when `p` is inside or on the boundary.
    ///
    /// ```
    /// use beadpath_core::geometry::{Point, Polygon};
    /// let sq = Polygon::new(vec![Point::new(0., 0.), Point::new(2., 0.), Point::new(2., 2.), Point::new(0., 2.)]);
    /// assert!(sq.contains(Point::new(1.0, 1.0)));
    /// assert!(!sq.contains(Point::new(3.0, 1.0)));
    /// ```
    #[must_use]
    pub fn contains(&self, p: Point) -> bool {
        let mut inside = false;
        for e in self.edges() {
            if e.dist_point(p) == 0.0 {
                return true;
            }
            let (a, b) = (e.a, e.b);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Exact distance from `p` to the polygon region (0 inside).
    #[must_use]
    pub fn dist_point(&self, p: Point) -> f64 {
        if self.contains(p) {
            return 0.0;
        }
        self.edges()
            .map(|e| e.dist_point(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// Exact distance from a segment to the polygon region (0 when they meet).
    #[must_use]
    pub fn dist_segment(&self, s: &Segment) -> f64 {
        if self.contains(s.a) {
            return 0.0;
        }
        self.edges()
            .map(|e| e.dist_segment(s))
            .fold(f64::INFINITY, f64::min)
    }

    /// Exact distance from an arc to the polygon region (0 when they meet).
    #[must_use]
    pub fn dist_arc(&self, a: &Arc) -> f64 {
        if self.contains(a.start()) {
            return 0.0;
        }
        self.edges()
            .map(|e| a.dist_segment(&e))
            .fold(f64::INFINITY, f64::min)
    }

    /// Axis-aligned bounding box `(min, max)`.
    #[must_use]
    pub fn bbox(&self) -> (Point, Point) {
        let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for v in &self.vertices {
            lo = Point::new(lo.x.min(v.x), lo.y.min(v.y));
            hi = Point::new(hi.x.max(v.x), hi.y.max(v.y));
        }
        (lo, hi)
    }

    /// True when no two non-adjacent edges meet (the polygon is simple).
    #[must_use]
    pub fn is_simple(&self) -> bool {
        let n = self.vertices.len();
        if n < 3 {
            return false;
        }
        let edges: Vec<Segment> = self.edges().collect();
        for i in 0..n {
            for j in (i + 1)..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                if adjacent {
                    continue;
                }
                if edges[i].intersects(&edges[j]) {
                    return false;
                }
            }
        }
        self.signed_area().abs() > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Polygon {
        Polygon::new(vec![
            Point::new(0., 0.),
            Point::new(4., 0.),
            Point::new(4., 4.),
            Point::new(0., 4.),
        ])
    }

    #[test]
    fn distances() {
        let sq = square();
        assert_eq!(sq.dist_point(Point::new(2., 2.)), 0.0);
        assert!((sq.dist_point(Point::new(7., 8.)) - 5.0).abs() < 1e-12);
        let s = Segment::new(Point::new(-1., 6.), Point::new(5., 6.));
        assert!((sq.dist_segment(&s) - 2.0).abs() < 1e-12);
        let through = Segment::new(Point::new(-1., 2.), Point::new(5., 2.));
        assert_eq!(sq.dist_segment(&through), 0.0);
    }

    #[test]
    fn simplicity() {
        assert!(square().is_simple());
        let bow = Polygon::new(vec![
            Point::new(0., 0.),
            Point::new(4., 4.),
            Point::new(4., 0.),
            Point::new(0., 4.),
        ]);
        assert!(!bow.is_simple());
    }
}
