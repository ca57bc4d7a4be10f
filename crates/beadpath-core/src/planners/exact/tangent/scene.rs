//! The prepared scene: the planner's view of one environment (its discs, their bucket
//! grid, the shared bin tables and the identity of the environment it was built from), and the ring-by-ring
//! visit of the discs around a source that feeds the tangent lists.

use super::coverage::{bin_tables, turned, Coverage, Walls, BINS};
use super::discs::{wrap_radius, Disc, DiscGrid, ABS_INFLATE, ABS_SHRINK, REL_INFLATE, REL_SHRINK};
use crate::env::{Environment, Obstacle};
use crate::geometry::Point;

/// Most blocking discs sampled along one polygon edge.
pub(super) const MAX_EDGE_SAMPLES: usize = 256;

/// A wrap disc near a source, seen from the source's centre.
#[derive(Clone, Copy, Debug)]
pub(super) struct Cand {
    pub(super) disc: u32,
    /// Unit vector from the source's centre to the disc's centre.
    pub(super) vh: Point,
    /// Distance between the centres (> 0).
    pub(super) d: f64,
    /// `1 / d`.
    pub(super) inv_d: f64,
}

/// The planner's view of one environment.
#[derive(Clone, Debug)]
pub(super) struct Scene {
    pub(super) discs: Vec<Disc>,
    pub(super) grid: DiscGrid,
    pub(super) max_wrap: f64,
    pub(super) width: f64,
    pub(super) height: f64,
    pub(super) walls: &'static Walls,
    /// Middle direction of each bin.
    pub(super) bin_mid: &'static [Point; BINS],
    /// Per side (`-x`, `+x`, `-y`, `+y`) and bin, `1 / (largest speed over the
    /// bin's directions towards that side)`, infinite when none approaches it.
    pub(super) bin_inv: &'static [[f64; BINS]; 4],
    /// [`Environment::id`] of the environment it was built from.
    pub(super) env_id: u64,
}

/// A leg's end that lies inside a wrap disc by no more than the disc's inflation
/// and the clearance slack ([`crate::env::CLEARANCE_EPS`]): a vertex exactly at the
/// clearance from an obstacle. No tangent reaches it from that disc, so the search
/// may also leave (or reach) it along the circle of the disc's centre through it.
#[derive(Clone, Copy, Debug)]
pub(super) struct OnDisc {
    pub(super) center: Point,
    /// `|vertex - center|`.
    pub(super) radius: f64,
    /// The scene disc.
    pub(super) disc: u32,
}

impl Scene {
    /// The wrap discs whose circle `v` lies on, in the sense of [`OnDisc`].
    pub(super) fn on_discs(&self, v: Point) -> Vec<OnDisc> {
        let mut out = Vec::new();
        if self.max_wrap <= 0.0 || !v.is_finite() {
            return out;
        }
        let g = &self.grid;
        let reach = Point::new(self.max_wrap, self.max_wrap);
        let (i0, j0) = g.cell(v - reach);
        let (i1, j1) = g.cell(v + reach);
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &k in g.items(i, j) {
                    let disc = &self.discs[k as usize];
                    if !disc.wraps {
                        continue;
                    }
                    let d = v.dist(disc.center);
                    let band =
                        2.0 * (crate::env::CLEARANCE_EPS + ABS_INFLATE + REL_INFLATE * disc.radius);
                    if d > 0.0 && d < disc.radius && d >= disc.radius - band {
                        out.push(OnDisc {
                            center: disc.center,
                            radius: d,
                            disc: k,
                        });
                    }
                }
            }
        }
        out
    }

    pub(super) fn build(env: &Environment, min_radius: f64) -> Self {
        let c = env.clearance();
        let shrink = |r: f64| (r * (1.0 - REL_SHRINK) - ABS_SHRINK).max(0.0);
        let mut discs = Vec::with_capacity(env.obstacles().len());
        for (k, o) in env.obstacles().iter().enumerate() {
            let obstacle = k as u32;
            match o {
                Obstacle::Circle { center, radius } => {
                    // a point with no clearance still forbids touching it (`keeps_clearance`
                    // asks d > 0): it is wrapped at the least radius and blocks nothing
                    let r = radius + c;
                    discs.push(Disc {
                        center: *center,
                        radius: wrap_radius(r.max(min_radius)),
                        block: shrink(r),
                        obstacle,
                        wraps: true,
                    });
                }
                Obstacle::Polygon(poly) => {
                    let v = &poly.vertices;
                    let n = v.len();
                    let orient = poly.signed_area().signum();
                    for i in 0..n {
                        let (a, b, d) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
                        let convex = (b - a).cross(d - b) * orient > 0.0;
                        discs.push(Disc {
                            center: b,
                            radius: wrap_radius(c.max(min_radius)),
                            block: shrink(c),
                            obstacle,
                            wraps: convex,
                        });
                        // blocking-only discs along the edge b-d, spaced <= c
                        if c > 0.0 {
                            let len = b.dist(d);
                            let m = ((len / c).ceil() as usize).min(MAX_EDGE_SAMPLES);
                            for s in 1..m {
                                let t = s as f64 / m as f64;
                                // spacing len/m; a disc of radius c still covers the
                                // edge band when len/m <= c, else it is only a hint
                                let block = if len / m as f64 <= c { shrink(c) } else { 0.0 };
                                if block > 0.0 {
                                    discs.push(Disc {
                                        center: b + (d - b) * t,
                                        radius: 0.0,
                                        block,
                                        obstacle,
                                        wraps: false,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        let max_wrap = discs
            .iter()
            .filter(|d| d.wraps)
            .map(|d| d.radius)
            .fold(0.0, f64::max);
        let grid = DiscGrid::build(env.width(), env.height(), &discs);
        Self {
            discs,
            grid,
            max_wrap,
            width: env.width(),
            height: env.height(),
            walls: &bin_tables().walls,
            bin_mid: &bin_tables().mid,
            bin_inv: &bin_tables().inv,
            env_id: env.id(),
        }
    }

    /// Visit ring `r` of the bucket grid around the cell of `center` (the cells at
    /// Chebyshev distance `r` from it): every blocking disc met blocks `cov`, every
    /// wrap disc met is added to `cands`. `s` is the source's signed radius.
    #[inline]
    pub(super) fn visit_ring(
        &self,
        center: Point,
        s: f64,
        r: usize,
        cov: &mut Coverage,
        cands: &mut Vec<Cand>,
    ) {
        let g = &self.grid;
        let (ci, cj) = g.cell(center);
        let mut visit = |k: u32| {
            let disc = &self.discs[k as usize];
            let v = disc.center - center;
            let d = v.norm();
            if !(d > 0.0 && d.is_finite()) {
                return; // no tangent to a disc of the same centre; it blocks nothing
            }
            let inv_d = 1.0 / d;
            let vh = v * inv_d;
            if disc.wraps {
                cands.push(Cand {
                    disc: k,
                    vh,
                    d,
                    inv_d,
                });
            }
            if disc.block > 0.0 {
                let lo = ((-disc.block - s) * inv_d).max(-1.0);
                let hi = ((disc.block - s) * inv_d).min(1.0);
                if lo < hi {
                    cov.block_dirs(turned(vh, hi), turned(vh, lo), d, k);
                }
            }
        };
        let (r_i, ci_i, cj_i) = (r as i64, ci as i64, cj as i64);
        for j in (cj_i - r_i)..=(cj_i + r_i) {
            if j < 0 || j >= g.ny as i64 {
                continue;
            }
            let edge_row = j == cj_i - r_i || j == cj_i + r_i;
            let step = if edge_row || r == 0 {
                1
            } else {
                (2 * r_i) as usize
            };
            let mut i = ci_i - r_i;
            while i <= ci_i + r_i {
                if i >= 0 && i < g.nx as i64 {
                    for &k in g.items(i as usize, j as usize) {
                        visit(k);
                    }
                }
                i += step as i64;
            }
        }
    }

    /// The last ring around the cell of `center` that holds cells.
    pub(super) fn last_ring(&self, center: Point) -> usize {
        let g = &self.grid;
        let (ci, cj) = g.cell(center);
        ci.max(g.nx - 1 - ci).max(cj).max(g.ny - 1 - cj)
    }

    /// After rings `0..=r` around a source of radius `radius` at `center` are
    /// visited, the centres of the unvisited discs lie outside the square `S` of
    /// those cells. A tangent to one of them, from `P` (`|P - c| = radius`) in
    /// direction `u`, ends within `max_wrap` of a point outside `S`, so `c + L u`
    /// lies outside `S` shrunk by `radius + max_wrap` on every side: `L` is at least
    /// the distance from `c` along `u` to that shrunk square's boundary. Returns the
    /// room from `c` to its four sides (left, right, bottom, top; negative when `c`
    /// is not inside it), for [`Scene::exit_bound`].
    pub(super) fn ring_rooms(&self, center: Point, r: usize, radius: f64) -> [f64; 4] {
        let g = &self.grid;
        let (ci, cj) = g.cell(center);
        let m = radius + self.max_wrap;
        let (r, ci, cj) = (r as f64, ci as f64, cj as f64);
        [
            center.x - (ci - r) * g.size - m,
            (ci + r + 1.0) * g.size - center.x - m,
            center.y - (cj - r) * g.size - m,
            (cj + r + 1.0) * g.size - center.y - m,
        ]
    }

    /// The least distance along any direction of bin `b` from `c` to the boundary
    /// of the square whose sides are `rooms` away ([`Scene::ring_rooms`], all
    /// positive: `c` inside), rounded down.
    pub(super) fn exit_bound(&self, rooms: &[f64; 4], b: usize) -> f64 {
        let inv = self.bin_inv;
        let d = (rooms[0] * inv[0][b])
            .min(rooms[1] * inv[1][b])
            .min(rooms[2] * inv[2][b])
            .min(rooms[3] * inv[3][b]);
        (d * (1.0 - 1e-12) - 1e-9).max(0.0)
    }
}
