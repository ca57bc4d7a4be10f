//! Planar geometry: points, segments, circular arcs, polygons and the exact
//! distance functions between them that the environment's clearance queries use.
//!
//! Every function here is analytic: no point is ever sampled along a curve to
//! approximate a distance.

mod arc;
mod point;
mod polygon;
mod segment;

pub use arc::Arc;
pub use point::Point;
pub use polygon::Polygon;
pub use segment::{orient, Segment};

/// Wrap an angle in radians into `(-pi, pi]`.
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut r = a % two_pi;
    if r <= -std::f64::consts::PI {
        r += two_pi;
    } else if r > std::f64::consts::PI {
        r -= two_pi;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_range() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-12);
    }
}
