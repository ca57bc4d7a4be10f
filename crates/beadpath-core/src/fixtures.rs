//! Seeded scenes shared by the unit tests, the integration tests (`tests/`), the
//! benches and the examples: the paper's two structures (the closed hexagon and the open
//! wall), point fields (random and periodic) and random mixed scenes, each from a small
//! self-contained generator so that a scene depends on its seed only (not on the core's
//! sampler). Not part of the planning API; nothing in the library itself uses it.

use crate::env::{Environment, Obstacle};
use crate::geometry::{Point, Polygon};
use crate::planning::{LegContext, PlanStatus, PlannerSpec, Termination};
use crate::structure::Structure;
use std::f64::consts::TAU;

/// `xorshift64`: the generator of the point fields ([`random_points`]).
#[derive(Clone, Debug)]
pub struct XorShift(pub u64);

impl XorShift {
    /// The next number, uniform in `[0, 1)` (53 bits).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `SplitMix64`: the generator of the paper fields ([`paper_env`]) and of the random
/// mixed scenes ([`random_scene`]).
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// The next number, uniform in `[0, 1)` (53 bits).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The next number, uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// The paper's closed hexagon, vertex by vertex (800 x 800 workspace).
pub const HEXAGON: [(f64, f64); 6] = [
    (700.0, 480.0),
    (480.0, 700.0),
    (180.0, 619.0),
    (100.0, 319.0),
    (319.0, 100.0),
    (619.0, 180.0),
];

/// The paper's closed hexagon as a structure.
#[must_use]
pub fn hexagon() -> Structure {
    Structure {
        vertices: HEXAGON.iter().map(|&(x, y)| Point::new(x, y)).collect(),
        closed: true,
    }
}

/// The paper's open wall: one leg from `(100, 100)` to `(700, 700)`.
#[must_use]
pub fn open_wall() -> Structure {
    Structure {
        vertices: vec![Point::new(100.0, 100.0), Point::new(700.0, 700.0)],
        closed: false,
    }
}

/// `n` point obstacles uniform in `w x h`, drawn by an [`XorShift`] started at `state`
/// (x then y per point).
#[must_use]
pub fn xorshift_points(n: usize, w: f64, h: f64, state: u64) -> Vec<Obstacle> {
    let mut r = XorShift(state);
    (0..n)
        .map(|_| Obstacle::Circle {
            center: Point::new(r.unit() * w, r.unit() * h),
            radius: 0.0,
        })
        .collect()
}

/// `n` point obstacles uniform in `w x h` for seed `seed`: [`xorshift_points`] started
/// at `seed * 2654435761 + 88172645463325252`.
#[must_use]
pub fn random_points(n: usize, w: f64, h: f64, seed: u64) -> Vec<Obstacle> {
    xorshift_points(
        n,
        w,
        h,
        seed.wrapping_mul(2_654_435_761)
            .wrapping_add(88_172_645_463_325_252),
    )
}

/// A random leg of a square `side x side` site: a start at least 50 mm inside the
/// edges, a goal 400 to 800 mm from it in a random direction inside the site, both
/// clear on `env`; drawn from `rng` until one is (the examples' repeated legs).
///
/// # Panics
/// When no clear leg turns up in a million draws (a site with no room).
#[must_use]
pub fn clear_leg(
    env: &crate::env::Environment,
    side: f64,
    rng: &mut SplitMix64,
) -> (crate::geometry::Point, crate::geometry::Point) {
    use crate::geometry::Point;
    for _ in 0..1_000_000 {
        let a = Point::new(rng.range(50.0, side - 50.0), rng.range(50.0, side - 50.0));
        let (ang, d) = (
            rng.range(0.0, std::f64::consts::TAU),
            rng.range(400.0, 800.0),
        );
        let b = a + Point::new(d * ang.cos(), d * ang.sin());
        let inside = b.x > 0.0 && b.x < side && b.y > 0.0 && b.y < side;
        if inside && env.point_clear(a) && env.point_clear(b) {
            return (a, b);
        }
    }
    panic!("no clear leg in a million draws");
}

/// A `rows x cols` lattice of point obstacles over 800 x 800 (cell centres), like the
/// paper's periodic arrangement.
#[must_use]
pub fn periodic(rows: usize, cols: usize) -> Vec<Obstacle> {
    let mut out = Vec::with_capacity(rows * cols);
    for j in 0..rows {
        for i in 0..cols {
            out.push(Obstacle::Circle {
                center: Point::new(
                    (i as f64 + 0.5) * 800.0 / cols as f64,
                    (j as f64 + 0.5) * 800.0 / rows as f64,
                ),
                radius: 0.0,
            });
        }
    }
    out
}

/// `n` circles with centres uniform in `w x h` and radii uniform in `[0, max_radius)`,
/// drawing x, y, then the radius of each from `unit` (any source of numbers in
/// `[0, 1)`, which may serve other draws in between calls).
pub fn random_circles(
    unit: &mut impl FnMut() -> f64,
    n: usize,
    w: f64,
    h: f64,
    max_radius: f64,
) -> Vec<Obstacle> {
    (0..n)
        .map(|_| Obstacle::Circle {
            center: Point::new(unit() * w, unit() * h),
            radius: unit() * max_radius,
        })
        .collect()
}

/// `n` point obstacles uniform in `w x h`, drawn from `rng` (x then y per point).
pub fn uniform_points(rng: &mut SplitMix64, n: usize, w: f64, h: f64) -> Vec<Obstacle> {
    (0..n)
        .map(|_| Obstacle::Circle {
            center: Point::new(rng.range(0.0, w), rng.range(0.0, h)),
            radius: 0.0,
        })
        .collect()
}

/// The paper's random field: `n` point obstacles over 800 x 800 from
/// `SplitMix64(seed)`, at clearance `clearance`.
///
/// # Panics
/// If `clearance` is not a valid clearance.
#[must_use]
pub fn paper_env(n: usize, clearance: f64, seed: u64) -> Environment {
    let mut rng = SplitMix64(seed);
    let obstacles = uniform_points(&mut rng, n, 800.0, 800.0);
    Environment::new(800.0, 800.0, clearance, obstacles).expect("valid paper scene")
}

/// A random mixed scene of `w x w` at clearance `c`: `n` obstacles, centres reaching 5
/// past the workspace edge; with `polygons`, about 15 % are simple polygons of 3 to 6
/// vertices (some corners pulled in, so reflex corners too), the rest are circles, half
/// of them points.
///
/// # Panics
/// If `w` or `c` is not valid for an environment.
pub fn random_scene(rng: &mut SplitMix64, w: f64, n: usize, c: f64, polygons: bool) -> Environment {
    let mut obstacles = Vec::new();
    for _ in 0..n {
        let center = Point::new(rng.range(-5.0, w + 5.0), rng.range(-5.0, w + 5.0));
        if polygons && rng.unit() < 0.15 {
            let k = 3 + (rng.unit() * 4.0) as usize;
            let r = rng.range(0.02, 0.08) * w;
            let a0 = rng.range(0.0, TAU);
            let v: Vec<Point> = (0..k)
                .map(|i| {
                    let a = a0 + TAU * i as f64 / k as f64;
                    // every other vertex pulled in: reflex corners too
                    let rr = if i % 2 == 1 && rng.unit() < 0.5 {
                        r * 0.3
                    } else {
                        r * rng.range(0.6, 1.0)
                    };
                    center + Point::from_angle(a) * rr
                })
                .collect();
            let poly = Polygon::new(v);
            if poly.is_simple() {
                obstacles.push(Obstacle::Polygon(poly));
            }
        } else {
            let radius = if rng.unit() < 0.5 {
                0.0
            } else {
                rng.range(0.0, 0.04 * w)
            };
            obstacles.push(Obstacle::Circle { center, radius });
        }
    }
    Environment::new(w, w, c, obstacles).expect("valid random scene")
}

/// A clear point of `env` drawn from `rng` (at most 200 tries over the square of side
/// `env.width()`), if one is found.
pub fn clear_point(rng: &mut SplitMix64, env: &Environment) -> Option<Point> {
    let w = env.width();
    (0..200)
        .map(|_| Point::new(rng.range(0.0, w), rng.range(0.0, w)))
        .find(|&p| env.point_clear(p))
}

/// Plan every leg `(a, b, seed)` of `legs` in `env` twice: with one planner of `spec`
/// kept across the legs, and with a fresh one per leg; asserts that both give the same
/// status, work counters and path (what a planner keeps between legs must change
/// nothing). Returns the number of exact legs.
///
/// # Panics
/// If `params` do not resolve, or a kept and a fresh plan differ.
pub fn kept_plans_like_fresh(
    spec: &PlannerSpec,
    params: &[(String, f64)],
    env: &Environment,
    legs: &[(Point, Point, u64)],
) -> usize {
    let (_, mut kept) = spec.instantiate(params).expect("valid parameters");
    let mut exact = 0;
    for &(a, b, seed) in legs {
        let ctx = LegContext {
            seed,
            termination: Termination::default(),
            max_length: None,
        };
        let (_, mut fresh) = spec.instantiate(params).expect("valid parameters");
        let x = kept.plan(env, a, b, &ctx);
        let y = fresh.plan(env, a, b, &ctx);
        assert_eq!(x.status, y.status, "{a:?} -> {b:?}");
        assert_eq!(x.stats, y.stats, "{a:?} -> {b:?}");
        assert_eq!(x.path, y.path, "{a:?} -> {b:?}");
        exact += usize::from(x.status == PlanStatus::Exact);
    }
    exact
}

/// The axis-aligned rectangle `[x0, x1] x [y0, y1]` as a polygon obstacle.
#[must_use]
pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle::Polygon(Polygon::new(vec![
        Point::new(x0, y0),
        Point::new(x1, y0),
        Point::new(x1, y1),
        Point::new(x0, y1),
    ]))
}

/// A site split in two by a thin polygon: `n` point obstacles uniform over a square of
/// side `800 sqrt(n / 64)` (the paper's density, 64 per 800 x 800) from
/// `SplitMix64(seed)`, clearance 20, and a 4 mm thick quadrilateral from beyond the left
/// edge to beyond the right one, rising from 45 % to 55 % of the height; with the open
/// wall scaled to the site, whose two vertices lie on either side of the polygon (the
/// points within 25 mm of them left out, so both are clear). No clear path joins them.
/// Returns the environment (the polygon last) and the two vertices.
///
/// # Panics
/// If `n` is 0.
#[must_use]
pub fn split_site(n: usize, seed: u64) -> (Environment, Point, Point) {
    assert!(n > 0, "a split site needs obstacles");
    let side = 800.0 * (n as f64 / 64.0).sqrt();
    let k = side / 800.0;
    let (a, b) = (
        Point::new(100.0 * k, 100.0 * k),
        Point::new(700.0 * k, 700.0 * k),
    );
    let mut rng = SplitMix64(seed);
    let mut obstacles: Vec<Obstacle> = uniform_points(&mut rng, n, side, side)
        .into_iter()
        .filter(|o| o.dist_point(a) > 25.0 && o.dist_point(b) > 25.0)
        .collect();
    let (y0, y1) = (0.45 * side, 0.55 * side);
    obstacles.push(Obstacle::Polygon(Polygon::new(vec![
        Point::new(-10.0, y0 - 2.0),
        Point::new(side + 10.0, y1 - 2.0),
        Point::new(side + 10.0, y1 + 2.0),
        Point::new(-10.0, y0 + 2.0),
    ])));
    let env = Environment::new(side, side, 20.0, obstacles).expect("valid split site");
    (env, a, b)
}
