//! Where along a path an obstacle first comes within a distance of the nozzle: the
//! moment a sensor of that range on the head sees it (the online print's sensor).
//!
//! The distance from the path's first `s` mm to an obstacle never grows with `s`, so
//! the first length at which it reaches `range` is found exactly by bisection on the
//! element that first comes within range, each step an exact distance
//! ([`Obstacle::dist_segment`], [`Obstacle::dist_arc`]).

use crate::env::Obstacle;
use crate::geometry::{Arc, Segment};
use crate::path::Element;

/// Bisection steps on one element (the sub-millimetre precision is reached long before:
/// the interval halves each step).
const STEPS: usize = 64;

/// The first part of `e`, a fraction `t` in `[0, 1]` of it.
fn prefix(e: &Element, t: f64) -> Element {
    match e {
        Element::Line(s) => Element::Line(Segment::new(s.a, s.a + (s.b - s.a) * t)),
        Element::Arc(a) => Element::Arc(Arc::new(a.center, a.radius, a.start_angle, a.sweep * t)),
    }
}

fn distance(o: &Obstacle, e: &Element) -> f64 {
    match e {
        Element::Line(s) => o.dist_segment(s),
        Element::Arc(a) => o.dist_arc(a),
    }
}

fn length(e: &Element) -> f64 {
    match e {
        Element::Line(s) => s.length(),
        Element::Arc(a) => a.length(),
    }
}

/// The length along `path` (mm from its start) of its first point within `range` of
/// `obstacle`, or `None` when no point of it is. Exact up to the bisection's last step
/// (1e-9 mm where the path crosses the range; where it only touches it, a tangency, the
/// distance varies with the square of the length and the point is found to 1e-6 mm).
///
/// ```
/// use beadpath_core::env::Obstacle;
/// use beadpath_core::geometry::{Point, Segment};
/// use beadpath_core::path::Element;
/// use beadpath_core::sensing::first_within;
/// let path = [Element::Line(Segment::new(Point::new(0.0, 0.0), Point::new(100.0, 0.0)))];
/// let post = Obstacle::Circle { center: Point::new(80.0, 0.0), radius: 5.0 };
/// let s = first_within(&path, &post, 20.0).unwrap();
/// assert!((s - 55.0).abs() < 1e-9);
/// assert_eq!(first_within(&path, &post, 0.0).map(|s| s.round()), Some(75.0));
/// ```
#[must_use]
pub fn first_within(path: &[Element], obstacle: &Obstacle, range: f64) -> Option<f64> {
    let mut before = 0.0;
    for e in path {
        let n = length(e);
        if distance(obstacle, e) > range {
            before += n;
            continue;
        }
        if distance(obstacle, &prefix(e, 0.0)) <= range {
            return Some(before);
        }
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..STEPS {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if distance(obstacle, &prefix(e, mid)) <= range {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        return Some(before + hi * n);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Point, Polygon};

    fn line(a: (f64, f64), b: (f64, f64)) -> Element {
        Element::Line(Segment::new(Point::new(a.0, a.1), Point::new(b.0, b.1)))
    }

    #[test]
    fn a_square_is_seen_by_its_corner_and_an_arc_by_the_exact_angle() {
        let square = Obstacle::Polygon(Polygon::new(vec![
            Point::new(50.0, 10.0),
            Point::new(60.0, 10.0),
            Point::new(60.0, 20.0),
            Point::new(50.0, 20.0),
        ]));
        let path = [
            line((0.0, 0.0), (30.0, 0.0)),
            line((30.0, 0.0), (100.0, 0.0)),
        ];
        // the corner (50, 10) comes within 10 mm at x = 50 only: a tangency, where the
        // distance varies with the square of the length (found to the root of 1 ulp)
        let s = first_within(&path, &square, 10.0).unwrap();
        assert!((s - 50.0).abs() < 1e-6, "{s}");
        // already within range at the start
        assert_eq!(first_within(&path, &square, 60.0), Some(0.0));
        assert_eq!(first_within(&path, &square, 9.0), None);
        // a quarter circle of radius 100 about the origin from (100, 0) and a post at
        // (0, 100): the chord 2 r sin(phi / 2) to it is 100 mm at phi = 60 degrees
        let arc = [Element::Arc(Arc::new(
            Point::new(0.0, 0.0),
            100.0,
            0.0,
            std::f64::consts::FRAC_PI_2,
        ))];
        let post = Obstacle::Circle {
            center: Point::new(0.0, 100.0),
            radius: 0.0,
        };
        let s = first_within(&arc, &post, 100.0).unwrap();
        let want = 100.0 * (std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_3);
        assert!((s - want).abs() < 1e-9, "{s} {want}");
    }
}
