//! How far a stroke's path moves from one layer to the next: an upper bound of the
//! Hausdorff distance between two centre lines.
//!
//! Each path is sampled every `step` mm of its length (its ends included); the exact
//! distance from every sample to the other path is taken (segments and arcs), and the
//! largest, plus `step / 2`, bounds the distance from any point of the path to the other
//! (every point lies within `step / 2` of a sample along the path, and the distance to a
//! set is 1-Lipschitz). The bound is at most `step / 2` above the true value.

use crate::geometry::Point;
use crate::path::{Element, Toolpath};

/// Most samples of one path (the step grows past it).
const MAX_SAMPLES: f64 = 100_000.0;

/// The distance from `p` to the nearest element of `path`.
fn distance_to(path: &Toolpath, p: Point) -> f64 {
    path.elements
        .iter()
        .map(|e| match e {
            Element::Line(s) => s.dist_point(p),
            Element::Arc(a) => a.dist_point(p),
        })
        .fold(f64::INFINITY, f64::min)
}

/// The largest distance from `a`'s samples to `b`, plus half the step used.
fn directed(a: &Toolpath, b: &Toolpath, step: f64) -> f64 {
    let len = a.length();
    let step = step.max(len / MAX_SAMPLES);
    let mut worst: f64 = 0.0;
    for e in &a.elements {
        let l = e.length();
        let n = ((l / step).ceil() as usize).max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p = match e {
                Element::Line(s) => s.a + (s.b - s.a) * t,
                Element::Arc(arc) => arc.point_at(t),
            };
            worst = worst.max(distance_to(b, p));
        }
    }
    worst + 0.5 * step
}

/// An upper bound (mm) of the Hausdorff distance between the centre lines `a` and `b`,
/// at most `step / 2` above it (see the module docs); infinite when one is empty.
#[must_use]
pub fn shift_bound(a: &Toolpath, b: &Toolpath, step: f64) -> f64 {
    if a.elements.is_empty() || b.elements.is_empty() {
        return f64::INFINITY;
    }
    directed(a, b, step).max(directed(b, a, step))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_lines_shift_by_their_offset() {
        let a = Toolpath::polyline(&[Point::new(0.0, 0.0), Point::new(100.0, 0.0)]);
        let b = Toolpath::polyline(&[Point::new(0.0, 3.0), Point::new(100.0, 3.0)]);
        let s = shift_bound(&a, &b, 0.5);
        assert!((3.0..=3.25).contains(&s), "{s}");
        assert!(shift_bound(&a, &a, 0.5) <= 0.25);
    }

    #[test]
    fn a_detour_shifts_by_its_depth() {
        let a = Toolpath::polyline(&[Point::new(0.0, 0.0), Point::new(100.0, 0.0)]);
        let b = Toolpath::polyline(&[
            Point::new(0.0, 0.0),
            Point::new(50.0, 20.0),
            Point::new(100.0, 0.0),
        ]);
        let s = shift_bound(&a, &b, 1.0);
        assert!((20.0..=20.5).contains(&s), "{s}");
    }
}
