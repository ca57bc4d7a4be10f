//! Property tests: the environment's exact queries against a brute-force oracle.

mod common;

use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::{Arc, Point, Polygon, Segment};
use common::raw_dist;
use proptest::prelude::*;

fn circle() -> impl Strategy<Value = Obstacle> {
    (0.0..200.0f64, 0.0..200.0f64, 0.0..15.0f64).prop_map(|(x, y, r)| Obstacle::Circle {
        center: Point::new(x, y),
        radius: r,
    })
}

fn square() -> impl Strategy<Value = Obstacle> {
    (0.0..180.0f64, 0.0..180.0f64, 2.0..30.0f64).prop_map(|(x, y, s)| {
        Obstacle::Polygon(Polygon::new(vec![
            Point::new(x, y),
            Point::new(x + s, y),
            Point::new(x + s, y + s * 0.7),
            Point::new(x, y + s),
        ]))
    })
}

fn pt() -> impl Strategy<Value = Point> {
    (0.0..200.0f64, 0.0..200.0f64).prop_map(|(x, y)| Point::new(x, y))
}

/// Least distance from a densely sampled segment to the obstacles.
fn brute_segment(obs: &[Obstacle], a: Point, b: Point) -> f64 {
    let n = ((a.dist(b) / 0.01).ceil() as usize).max(1);
    (0..=n)
        .map(|k| a + (b - a) * (k as f64 / n as f64))
        .map(|p| {
            obs.iter()
                .map(|o| raw_dist(o, p))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn segment_clear_matches_brute_force(
        circles in prop::collection::vec(circle(), 0..12),
        squares in prop::collection::vec(square(), 0..3),
        a in pt(), b in pt(), c in 0.0..20.0f64,
    ) {
        let mut obs = circles;
        obs.extend(squares);
        let env = Environment::new(200.0, 200.0, c, obs.clone()).unwrap();
        let d = brute_segment(&obs, a, b);
        // the sampled distance overestimates the true one by at most half the step
        prop_assume!((d - c).abs() > 0.02);
        prop_assert_eq!(env.segment_clear(a, b), d >= c, "brute distance {} clearance {}", d, c);
        let exact = env.segment_distance(a, b);
        prop_assert!(exact <= d + 1e-9 && exact >= d - 0.011, "exact {} brute {}", exact, d);
    }

    #[test]
    fn capped_distance_is_the_min_of_cap_and_distance(
        circles in prop::collection::vec(circle(), 0..30),
        a in pt(), b in pt(), cap in 0.0..80.0f64,
    ) {
        let env = Environment::new(200.0, 200.0, 1.0, circles).unwrap();
        let full = env.segment_distance(a, b);
        prop_assert_eq!(env.segment_distance_capped(a, b, cap), full.min(cap));
        let arc = Arc::new(a, 5.0 + b.x / 20.0, b.y / 30.0, 1.0 - b.x / 100.0);
        prop_assert_eq!(env.arc_distance_capped(&arc, cap), env.arc_distance(&arc).min(cap));
    }

    #[test]
    fn point_clear_matches_brute_force(circles in prop::collection::vec(circle(), 0..20), p in pt(), c in 0.0..20.0f64) {
        let env = Environment::new(200.0, 200.0, c, circles.clone()).unwrap();
        let d = circles.iter().map(|o| raw_dist(o, p)).fold(f64::INFINITY, f64::min);
        prop_assume!((d - c).abs() > 1e-7);
        prop_assert_eq!(env.point_clear(p), d >= c);
        prop_assert!((env.point_distance(p) - d).abs() < 1e-9 || d.is_infinite());
    }

    #[test]
    fn arc_distance_matches_brute_force(
        circles in prop::collection::vec(circle(), 1..8),
        cx in 50.0..150.0f64, cy in 50.0..150.0f64, r in 1.0..40.0f64,
        start in -7.0..7.0f64, sweep in -6.5..6.5f64,
    ) {
        let arc = Arc::new(Point::new(cx, cy), r, start, sweep);
        let env = Environment::new(200.0, 200.0, 0.0, circles.clone()).unwrap();
        let n = ((arc.length() / 0.01).ceil() as usize).max(1);
        let brute = (0..=n)
            .map(|k| arc.point_at(k as f64 / n as f64))
            .map(|p| circles.iter().map(|o| raw_dist(o, p)).fold(f64::INFINITY, f64::min))
            .fold(f64::INFINITY, f64::min);
        let exact = env.arc_distance(&arc);
        prop_assert!(exact <= brute + 1e-9 && exact >= brute - 0.011, "exact {} brute {}", exact, brute);
    }

    #[test]
    fn arc_segment_distance_matches_brute_force(
        cx in 50.0..150.0f64, cy in 50.0..150.0f64, r in 1.0..40.0f64,
        start in -7.0..7.0f64, sweep in -6.5..6.5f64, a in pt(), b in pt(),
    ) {
        let arc = Arc::new(Point::new(cx, cy), r, start, sweep);
        let s = Segment::new(a, b);
        let n = ((arc.length() / 0.02).ceil() as usize).max(1);
        let brute = (0..=n)
            .map(|k| s.dist_point(arc.point_at(k as f64 / n as f64)))
            .fold(f64::INFINITY, f64::min);
        let exact = arc.dist_segment(&s);
        prop_assert!(exact <= brute + 1e-9 && exact >= brute - 0.011, "exact {} brute {}", exact, brute);
    }
}

#[test]
fn workspace_edge_is_a_constraint() {
    let env = Environment::new(100.0, 100.0, 5.0, vec![]).unwrap();
    assert!(env.segment_clear(Point::new(0.0, 0.0), Point::new(100.0, 100.0)));
    assert!(!env.segment_clear(Point::new(-1.0, 0.0), Point::new(50.0, 50.0)));
    assert!(!env.arc_clear(&Arc::new(
        Point::new(50.0, 95.0),
        10.0,
        0.0,
        std::f64::consts::PI
    )));
    assert!(env.arc_clear(&Arc::new(
        Point::new(50.0, 95.0),
        10.0,
        0.0,
        -std::f64::consts::PI
    )));
}

#[test]
fn bad_input_names_the_field() {
    let e = Environment::new(f64::NAN, 1.0, 1.0, vec![])
        .unwrap_err()
        .to_string();
    assert!(e.contains("workspace.width") && e.contains("NaN"), "{e}");
    let e = Environment::new(
        10.0,
        10.0,
        1.0,
        vec![Obstacle::Circle {
            center: Point::new(1.0, 1.0),
            radius: -2.0,
        }],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("obstacles.circles[0].radius") && e.contains("-2"),
        "{e}"
    );
}
