//! `tangent`: the exact shortest clear path between two clear points.
//!
//! The free space is the workspace minus every obstacle inflated by the clearance
//! `c` (a circle of radius `r` becomes a disc of radius `r + c`; a polygon becomes its
//! Minkowski sum with a disc of radius `c`). Its boundary, where a shortest path can
//! bend, is made of circular arcs: the inflated circles, and the radius-`c` arcs
//! around the convex corners of the polygons (the straight offset edges are the
//! external bitangents of two neighbouring corner discs). So the shortest path is a
//! chain of tangent segments between those *wrap discs* and arcs along them, and it
//! is found by A* over the tangent graph with the Euclidean heuristic:
//!
//! - a state is the contact point where a tangent segment arrives on a wrap disc,
//!   with the sense of travel (counter-clockwise or clockwise) it arrives in;
//! - the successors of a state on disc `i` are the tangent segments leaving `i` in
//!   that sense, each preceded by the arc of `i` from the arrival point to the
//!   departure point; they are generated when the state is popped (lazily), from
//!   the discs near `i` only: discs are visited ring by ring in a bucket grid, and
//!   the visit stops once every ray leaving `i` is proved blocked closer than any
//!   unvisited disc (an exact bound, see `Coverage`); the list of a (disc, sense)
//!   is kept across the legs of a structure;
//! - partial expansion: a state's list is grown only as far as the search needs.
//!   Popping a state pushes the tangents found so far and a continuation keyed by a
//!   lower bound on the cost of the rest (`TanList::bound`); popping that grows
//!   the list by one ring, so the far rings in directions away from the goal are
//!   never visited, and the search stays exactly A*;
//! - arcs and segments are checked exactly by the environment when their state is
//!   popped (lazy A*), so a state can be reached by a longer arc when its shorter
//!   one is blocked, which keeps overlapping discs and the workspace edge exact.
//!
//! When the search exhausts the tangent graph, no clear path exists: the leg is
//! `infeasible`, with the obstacles that enclose the vertex. With `min_radius >
//! c`, discs smaller than `min_radius` are wrapped at `min_radius`; the graph then
//! holds only paths whose arcs have radius `>= min_radius`, and exhausting it is not
//! a proof that no clear path exists, so the leg is `failed`.
//!
//! Numerics: wrap discs use radius `R (1 + 1e-12) + 1e-10` so that tangent points
//! computed by rounding stay clear; the path is longer than the true optimum by at
//! most that inflation times its total turning.

use super::bitangent::{tangent, OrientedCircle};
use crate::env::{arc_bbox, Environment, Obstacle};
use crate::geometry::{Arc, Point};
use crate::path::{Element, Toolpath};
use crate::planning::{
    LegContext, LegPlan, ParamSpec, Params, PlanStats, PlanStatus, Planner, PlannerSpec,
};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::f64::consts::TAU;
use std::hash::{BuildHasherDefault, Hasher};

/// The parameters of `tangent`.
pub const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "min_radius",
    default: 0.0,
    min: 0.0,
    max: 1.0e5,
    integer: false,
    doc: "smallest arc radius, mm (0 = the clearance); obstacles whose inflated radius is \
          smaller are wrapped at this radius",
}];

/// Registry entry.
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "tangent",
    summary: "exact shortest clear path: tangent segments and arcs on the inflated \
              obstacles, lazy A* on the tangent graph",
    complete: true,
    optimal: true,
    asymptotically_optimal: false,
    any_angle: true,
    randomized: false,
    params: &PARAMS,
    build: |p| Box::new(TangentPlanner::new(p.get("min_radius"))),
};

/// Relative growth of a wrap disc's radius over the exact inflated radius.
pub const REL_INFLATE: f64 = 1e-12;
/// Absolute growth (mm) of a wrap disc's radius over the exact inflated radius.
pub const ABS_INFLATE: f64 = 1e-10;
/// Relative shrink of a blocking disc, so that "blocked" is certain despite rounding.
const REL_SHRINK: f64 = 1e-9;
/// Absolute shrink (mm) of a blocking disc.
const ABS_SHRINK: f64 = 1e-7;
/// Direction bins of a [`Coverage`].
const BINS: usize = 256;
/// Most blocking discs sampled along one polygon edge.
const MAX_EDGE_SAMPLES: usize = 256;
/// Pops between two looks at the termination condition.
const STOP_CHECK_EVERY: u64 = 256;

/// The wrap radius of an exact inflated radius `r`.
#[must_use]
pub fn wrap_radius(r: f64) -> f64 {
    r * (1.0 + REL_INFLATE) + ABS_INFLATE
}

/// A disc of the planner's scene: a wrap disc the path may run along, a blocking
/// disc that only proves rays blocked, or both.
#[derive(Clone, Copy, Debug)]
struct Disc {
    center: Point,
    /// Wrap radius (0 when the disc is not wrapped).
    radius: f64,
    /// Radius of a disc surely inside the inflated obstacle (0 when none).
    block: f64,
    /// Index of the obstacle in the environment.
    obstacle: u32,
    wraps: bool,
}

/// Discs bucketed by centre on a uniform grid.
#[derive(Clone, Debug, Default)]
struct DiscGrid {
    size: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl DiscGrid {
    fn build(width: f64, height: f64, discs: &[Disc]) -> Self {
        let n = discs.len().max(1) as f64;
        let mut size = (width * height / n)
            .sqrt()
            .max(width.max(height) / 512.0)
            .max(1e-9);
        while (width / size).ceil() * (height / size).ceil() > 262_144.0 {
            size *= 1.5;
        }
        let nx = ((width / size).ceil() as usize).max(1);
        let ny = ((height / size).ceil() as usize).max(1);
        let mut g = Self {
            size,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: vec![0; discs.len()],
        };
        let cells: Vec<usize> = discs
            .iter()
            .map(|d| {
                let (i, j) = g.cell(d.center);
                j * nx + i
            })
            .collect();
        for &k in &cells {
            g.start[k + 1] += 1;
        }
        for k in 0..nx * ny {
            g.start[k + 1] += g.start[k];
        }
        let mut fill = g.start.clone();
        for (d, &k) in cells.iter().enumerate() {
            g.items[fill[k] as usize] = d as u32;
            fill[k] += 1;
        }
        g
    }

    fn axis(v: f64, size: f64, n: usize) -> usize {
        let c = (v / size).floor();
        if c.is_nan() || c < 0.0 {
            0
        } else {
            (c as usize).min(n - 1)
        }
    }

    /// Cell `(column, row)` of a point, clamped to the grid (1-Lipschitz).
    fn cell(&self, p: Point) -> (usize, usize) {
        (
            Self::axis(p.x, self.size, self.nx),
            Self::axis(p.y, self.size, self.ny),
        )
    }

    fn items(&self, i: usize, j: usize) -> &[u32] {
        let k = j * self.nx + i;
        &self.items[self.start[k] as usize..self.start[k + 1] as usize]
    }
}

/// Pseudo-angle of a non-zero direction `v`: a number in `[0, 4]` that increases
/// with the angle of `v` counter-clockwise from the positive x axis (`0` at
/// `+x`, `1` at `+y`, `2` at `-x`, `3` at `-y`), computed with one division. It
/// orders directions exactly like `atan2` and names the direction bins of a
/// [`Coverage`] without a transcendental function.
fn pseudo_angle(v: Point) -> f64 {
    // with t = y / (|x| + |y|): t on the right half (0 to 1 up, 4 + t down), 2 - t
    // on the left; written as selects, without branches
    let t = v.y / (v.x.abs() + v.y.abs());
    let right = if t >= 0.0 { t } else { 4.0 + t };
    if v.x < 0.0 {
        2.0 - t
    } else {
        right
    }
}

/// The unit direction of pseudo-angle `p` in `[0, 4]` (inverse of [`pseudo_angle`]).
fn pseudo_direction(p: f64) -> Point {
    let q = p.floor().clamp(0.0, 3.0);
    let f = p - q;
    let v = match q as u8 {
        0 => Point::new(1.0 - f, f),
        1 => Point::new(-f, 1.0 - f),
        2 => Point::new(f - 1.0, -f),
        _ => Point::new(f, f - 1.0),
    };
    v * (1.0 / v.norm())
}

/// The end directions of each bin, in order.
fn bin_ends() -> impl Iterator<Item = (Point, Point)> {
    (0..BINS).map(|k| {
        (
            pseudo_direction(k as f64 * BIN_WIDTH),
            pseudo_direction((k + 1) as f64 * BIN_WIDTH),
        )
    })
}

/// Width of one direction bin in pseudo-angle.
const BIN_WIDTH: f64 = 4.0 / BINS as f64;

/// The bin holding direction `v` (non-zero).
fn bin_of(v: Point) -> usize {
    ((pseudo_angle(v) * (1.0 / BIN_WIDTH)) as usize).min(BINS - 1)
}

/// The direction of `vh` (unit) turned clockwise by `asin(x)`: `cos = sqrt(1 - x^2)`.
fn turned(vh: Point, x: f64) -> Point {
    let q = (1.0 - x * x).max(0.0).sqrt();
    Point::new(vh.x * q + vh.y * x, vh.y * q - vh.x * x)
}

/// Per direction bin, the least distance within which every ray leaving a disc in
/// that bin's directions is proved to leave the free space.
///
/// Bins are equal intervals of [`pseudo_angle`] (64 per quadrant, so about 0.9 to
/// 1.8 degrees wide). A ray leaving wrap disc `i` (centre `c`, signed radius `s`)
/// in direction `b` starts at `c - s l(b)` (`l` the left normal). It enters a
/// blocking disc `k` (centre at distance `D`, direction `a`, radius `R_k`) when
/// `|D sin(a - b) + s| < R_k` and `cos(a - b) > 0`, within distance `D`: for the
/// directions `b` from `a - asin(hi)` to `a - asin(lo)`, with `hi, lo = (+-R_k -
/// s) / D` clamped to `[-1, 1]`. It leaves the workspace through the wall `x = 0`
/// within `(c_x + r) / (-cos b)`, and so on. Bins are closed direction intervals
/// covered whole.
#[derive(Clone, Debug)]
struct Coverage {
    dist: [f64; BINS],
    /// Room from the disc to the walls ([`Coverage::walls`]): a bin whose distance
    /// is still its wall distance was set by a wall ([`Coverage::by_wall`]).
    room: [f64; 4],
    /// When asked for: the blocking disc (or `u32::MAX` for a wall) that set each
    /// bin's distance.
    by: Option<Box<[u32; BINS]>>,
}

impl Coverage {
    /// Mark the pseudo-angle interval `(p0, p1)` (`0 <= p0 <= 4`, `p1 - p0 <= 2`,
    /// a half turn) blocked within `d` by disc `who`: every bin whose closed interval
    /// lies inside `(p0 + 1e-9, p1 - 1e-9)`. The bin width is a power of two, so the
    /// bin bounds below are exact.
    fn block(&mut self, p0: f64, p1: f64, d: f64, who: u32) {
        let b0 = (p0 + 1e-9) * (1.0 / BIN_WIDTH);
        let b1 = (p1 - 1e-9) * (1.0 / BIN_WIDTH);
        // bins k with k >= b0 and k + 1 <= b1
        let k0 = b0.ceil();
        let k1 = b1.floor();
        if k1 <= k0 {
            return;
        }
        let (k0, k1) = (k0 as usize, k1 as usize);
        let mut mark = |range: std::ops::Range<usize>| {
            if let Some(by) = self.by.as_deref_mut() {
                for (dist, by) in self.dist[range.clone()].iter_mut().zip(&mut by[range]) {
                    let nearer = d < *dist;
                    *dist = if nearer { d } else { *dist };
                    *by = if nearer { who } else { *by };
                }
            } else {
                for dist in &mut self.dist[range] {
                    *dist = if d < *dist { d } else { *dist };
                }
            }
        };
        if k1 <= BINS {
            mark(k0..k1);
        } else if k0 >= BINS {
            mark(k0 - BINS..k1 - BINS);
        } else {
            mark(k0..BINS);
            mark(0..k1 - BINS);
        }
    }

    /// Mark the directions from `e0` counter-clockwise to `e1` (at most a half
    /// turn) blocked within `d` by disc `who`.
    fn block_dirs(&mut self, e0: Point, e1: Point, d: f64, who: u32) {
        let p0 = pseudo_angle(e0);
        let mut p1 = pseudo_angle(e1);
        if p1 < p0 {
            if p0 - p1 < 1.0 {
                // an empty or rounding-reversed interval: a genuine wrap through
                // `+x` of at most a half turn has `p0 - p1 >= 2`
                return;
            }
            p1 += 4.0;
        }
        self.block(p0, p1, d, who);
    }

    /// A coverage of the walls of the workspace alone, for a disc of centre `c`,
    /// radius `r` (`walls` is [`Walls`]): the ray in bin `k` from a point within `r`
    /// of `c` leaves through the wall `x = 0` within `(c_x + r) / v`, `v` the bin's
    /// least speed towards it, and so on. `track`: keep which disc blocks each bin.
    fn walls(
        walls: &Walls,
        (c, r): (Point, f64),
        (width, height): (f64, f64),
        track: bool,
    ) -> Self {
        // a room of 0 (a disc beyond the edge) stays 0 for the approaching
        // directions and infinite for the others
        let room = [c.x + r, width - c.x + r, c.y + r, height - c.y + r].map(|x| x.max(1e-300));
        let mut dist = [0.0; BINS];
        for (k, d) in dist.iter_mut().enumerate() {
            *d = Self::wall_dist(walls, &room, k);
        }
        Self {
            dist,
            room,
            by: track.then(|| Box::new([u32::MAX; BINS])),
        }
    }

    /// The wall distance of bin `k`.
    fn wall_dist(walls: &Walls, room: &[f64; 4], k: usize) -> f64 {
        let m = (room[0] * walls.inv[0][k])
            .min(room[1] * walls.inv[1][k])
            .min(room[2] * walls.inv[2][k])
            .min(room[3] * walls.inv[3][k]);
        m + 1e-9
    }

    /// True when bin `k`'s distance was set by a wall (no disc blocks it closer).
    fn by_wall(&self, walls: &Walls, k: usize) -> bool {
        self.dist[k] == Self::wall_dist(walls, &self.room, k)
    }

    fn max(&self) -> f64 {
        self.dist
            .iter()
            .fold(0.0, |m: f64, &d| if d > m { d } else { m })
    }
}

/// Per wall (`x = 0`, `x = W`, `y = 0`, `y = H`) and direction bin, `(1 + 1e-9) /
/// v` with `v` the least speed over the bin's directions towards the wall, or
/// infinite when some direction of the bin does not approach it (`v <= 1e-9`). A bin
/// lies in one quadrant, where both coordinates of the direction are monotone, so its
/// end directions bound them.
#[derive(Clone, Debug)]
struct Walls {
    inv: [[f64; BINS]; 4],
}

impl Walls {
    fn new() -> Self {
        let inv = |v: f64| {
            if v > 1e-9 {
                (1.0 + 1e-9) / v
            } else {
                f64::INFINITY
            }
        };
        let mut w = Self {
            inv: [[0.0; BINS]; 4],
        };
        for (k, (e0, e1)) in bin_ends().enumerate() {
            w.inv[0][k] = inv((-e0.x).min(-e1.x));
            w.inv[1][k] = inv(e0.x.min(e1.x));
            w.inv[2][k] = inv((-e0.y).min(-e1.y));
            w.inv[3][k] = inv(e0.y.min(e1.y));
        }
        w
    }
}

/// A wrap disc near a source, seen from the source's centre.
#[derive(Clone, Copy, Debug)]
struct Cand {
    disc: u32,
    /// Unit vector from the source's centre to the disc's centre.
    vh: Point,
    /// Distance between the centres (> 0).
    d: f64,
    /// `1 / d`.
    inv_d: f64,
}

/// The planner's view of one environment.
#[derive(Clone, Debug)]
struct Scene {
    discs: Vec<Disc>,
    grid: DiscGrid,
    max_wrap: f64,
    width: f64,
    height: f64,
    walls: &'static Walls,
    /// Middle direction of each bin.
    bin_mid: &'static [Point; BINS],
    /// Per side (`-x`, `+x`, `-y`, `+y`) and bin, `1 / (largest speed over the
    /// bin's directions towards that side)`, infinite when none approaches it.
    bin_inv: &'static [[f64; BINS]; 4],
    fingerprint: (u64, u64, u64, usize, u64),
}

/// The tables of the direction bins (the same for every scene), built once.
struct BinTables {
    walls: Walls,
    mid: [Point; BINS],
    inv: [[f64; BINS]; 4],
}

fn bin_tables() -> &'static BinTables {
    static TABLES: std::sync::OnceLock<BinTables> = std::sync::OnceLock::new();
    TABLES.get_or_init(|| {
        let mut mid = [Point::new(0.0, 0.0); BINS];
        for (k, m) in mid.iter_mut().enumerate() {
            *m = pseudo_direction((k as f64 + 0.5) * BIN_WIDTH);
        }
        let mut inv = [[0.0; BINS]; 4];
        // a bin lies in one quadrant: its end directions bound the speeds
        let f = |s: f64| if s > 1e-12 { 1.0 / s } else { f64::INFINITY };
        for (k, (e0, e1)) in bin_ends().enumerate() {
            inv[0][k] = f((-e0.x).max(-e1.x));
            inv[1][k] = f(e0.x.max(e1.x));
            inv[2][k] = f((-e0.y).max(-e1.y));
            inv[3][k] = f(e0.y.max(e1.y));
        }
        BinTables {
            walls: Walls::new(),
            mid,
            inv,
        }
    })
}

/// Enough of an environment to notice when `plan` is called without `prepare`
/// (the tangent lists kept across legs depend on every obstacle): the workspace,
/// the clearance and a hash of the obstacles' coordinates.
fn fingerprint(env: &Environment) -> (u64, u64, u64, usize, u64) {
    let mut h = KeyHasher::default();
    let mut mix = |x: f64| {
        let prev = h.0;
        h.write_u64(prev ^ x.to_bits());
    };
    for o in env.obstacles() {
        match o {
            Obstacle::Circle { center, radius } => {
                mix(center.x);
                mix(center.y);
                mix(*radius);
            }
            Obstacle::Polygon(poly) => {
                for v in &poly.vertices {
                    mix(v.x);
                    mix(v.y);
                }
                mix(f64::NAN);
            }
        }
    }
    (
        env.width().to_bits(),
        env.height().to_bits(),
        env.clearance().to_bits(),
        env.obstacles().len(),
        h.0,
    )
}

impl Scene {
    fn build(env: &Environment, min_radius: f64) -> Self {
        let c = env.clearance();
        let shrink = |r: f64| (r * (1.0 - REL_SHRINK) - ABS_SHRINK).max(0.0);
        let mut discs = Vec::with_capacity(env.obstacles().len());
        for (k, o) in env.obstacles().iter().enumerate() {
            let obstacle = k as u32;
            match o {
                Obstacle::Circle { center, radius } => {
                    let r = radius + c;
                    if r <= 0.0 {
                        continue; // a point with no clearance blocks nothing
                    }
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
            fingerprint: fingerprint(env),
        }
    }

    /// Visit ring `r` of the bucket grid around the cell of `center` (the cells at
    /// Chebyshev distance `r` from it): every blocking disc met blocks `cov`, every
    /// wrap disc met is added to `cands`. `s` is the source's signed radius.
    fn visit_ring(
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
    fn last_ring(&self, center: Point) -> usize {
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
    fn ring_rooms(&self, center: Point, r: usize, radius: f64) -> [f64; 4] {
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
    fn exit_bound(&self, rooms: &[f64; 4], b: usize) -> f64 {
        let inv = self.bin_inv;
        let d = (rooms[0] * inv[0][b])
            .min(rooms[1] * inv[1][b])
            .min(rooms[2] * inv[2][b])
            .min(rooms[3] * inv[3][b]);
        (d * (1.0 - 1e-12) - 1e-9).max(0.0)
    }
}

/// A tangent segment leaving a wrap disc (or the start) in a given sense.
#[derive(Clone, Copy, Debug)]
struct Tan {
    /// Target: a disc index, or the goal's id.
    to_disc: u32,
    to_ccw: bool,
    /// Departure angle on the source disc.
    phi: f64,
    from: Point,
    to: Point,
    len: f64,
}

/// A tangent to judge again with a list's final coverage: `gap` is the centre
/// distance minus the target's radius, `len` the length, `bin` the direction bin.
#[derive(Clone, Copy, Debug)]
struct Judged {
    gap: f64,
    len: f64,
    bin: u16,
}

/// How far the construction of a [`TanList`] has come.
#[derive(Clone, Debug)]
struct Build {
    cov: Coverage,
    /// Rings visited: `0..next`.
    next: usize,
    last: usize,
    /// Per tangent of the list.
    kept: Vec<Judged>,
    /// Per tangent dropped so far because its ray leaves the workspace first
    /// (`false`), or because an end is beyond the workspace edge (`true`).
    walled: Vec<(Judged, bool)>,
    /// Bit per bin: not yet closed before [`Scene::exit_bound`] of the last ring
    /// visited (only these can hold tangents still missing).
    open: [u64; BINS / 64],
    /// The last [`TanList::bound`]: for this goal, at this stage (reset by a ring).
    last_bound: std::cell::Cell<Option<(Point, f64)>>,
}

/// The first set bit of `bits` at or after `from`, going up (`up`) or down,
/// circularly.
fn next_bit(bits: &[u64; BINS / 64], from: usize, up: bool) -> Option<usize> {
    let words = bits.len();
    let (w0, k) = (from / 64, from % 64);
    // the part of the first word on the right side of `from`, then whole words,
    // then the rest of the first word
    let first = if up {
        bits[w0] & (u64::MAX << k)
    } else {
        bits[w0] & (u64::MAX >> (63 - k))
    };
    let pick = |w: usize, m: u64| {
        if up {
            w * 64 + m.trailing_zeros() as usize
        } else {
            w * 64 + 63 - m.leading_zeros() as usize
        }
    };
    if first != 0 {
        return Some(pick(w0, first));
    }
    for step in 1..=words {
        let w = if up {
            (w0 + step) % words
        } else {
            (w0 + words - step) % words
        };
        if bits[w] != 0 {
            return Some(pick(w, bits[w]));
        }
    }
    None
}

/// The tangent segments leaving one (disc, sense) towards other wrap discs, and
/// what is known about them; the goal's tangent is not in it (it is per search).
///
/// The list is built ring by ring ([`TanList::extend`]): each ring's wrap discs
/// add their tangents, dropped when the coverage so far proves them blocked or
/// when an end is not clear. Once the coverage closes every direction bin before
/// the next ring, the list is complete and every tangent is judged again with the
/// final coverage (as if the list had been built in one go): the ones now proved
/// blocked are marked so, without a collision check. Until then, every tangent
/// still missing is longer than [`Scene::exit_bound`] and leaves in a bin the
/// coverage has not closed, which [`TanList::bound`] turns into a lower bound on
/// its cost for the search.
#[derive(Clone, Debug)]
struct TanList {
    center: Point,
    radius: f64,
    ccw: bool,
    /// The source's own disc (no tangent to itself), or `NONE`.
    skip: u32,
    tans: Vec<Tan>,
    /// Per tangent: `UNKNOWN`, `CLEAR` or `BLOCKED` (`Environment::segment_clear`).
    seg: Vec<u8>,
    /// A tangent was dropped at the workspace edge, or had an end beyond it.
    wall: bool,
    /// `None` once complete.
    build: Option<Box<Build>>,
}

const UNKNOWN: u8 = 0;
const CLEAR: u8 = 1;
const BLOCKED: u8 = 2;

/// Bound on the distance, per unit length, between a direction of a bin and the
/// bin's middle direction (half the widest bin is `1 / 64` rad; with margin).
const BIN_SLACK: f64 = 0.02;

/// Room reserved for the tangents of a list (most hold fewer).
const LIST_CAPACITY: usize = 16;

/// Rings a list visits when it is first needed.
const FIRST_RINGS: usize = 3;

/// Bins on either side of the goal's direction whose continuation bound is taken
/// one by one (see [`TanList::bound`]).
const WINDOW: usize = 32;

impl TanList {
    fn new(scene: &Scene, (center, radius, ccw): (Point, f64, bool), skip: u32) -> Self {
        // the start's list (no disc of its own) keeps the blockers of its rays, for
        // the reason of an enclosed vertex
        let track = skip == NONE;
        let cov = Coverage::walls(
            scene.walls,
            (center, radius),
            (scene.width, scene.height),
            track,
        );
        Self {
            center,
            radius,
            ccw,
            skip,
            tans: Vec::with_capacity(LIST_CAPACITY),
            seg: Vec::with_capacity(LIST_CAPACITY),
            wall: false,
            build: Some(Box::new(Build {
                cov,
                next: 0,
                last: scene.last_ring(center),
                kept: Vec::with_capacity(LIST_CAPACITY),
                walled: Vec::new(),
                open: [u64::MAX; BINS / 64],
                last_bound: std::cell::Cell::new(None),
            })),
        }
    }

    /// Visit the next ring and add its tangents. When that completes the list,
    /// return the final build state (its coverage names the blocking discs).
    fn extend(
        &mut self,
        env: &Environment,
        scene: &Scene,
        cands: &mut Vec<Cand>,
    ) -> Option<Box<Build>> {
        let (center, radius) = (self.center, self.radius);
        let s = if self.ccw { radius } else { -radius };
        let src = OrientedCircle::new(center, radius, self.ccw);
        let b = self.build.as_mut()?;
        let r = b.next;
        cands.clear();
        scene.visit_ring(center, s, r, &mut b.cov, cands);
        b.next += 1;
        b.last_bound.set(None);
        for cand in cands.iter() {
            if cand.disc == self.skip {
                continue;
            }
            let disc = &scene.discs[cand.disc as usize];
            for to_ccw in [true, false] {
                // the tangent's direction and length, as in `bitangent::tangent`
                let rb = if to_ccw { disc.radius } else { -disc.radius };
                let k = (rb - s) * cand.inv_d;
                if k.abs() >= 1.0 {
                    continue;
                }
                let q = (1.0 - k * k).sqrt();
                let u = Point::new(cand.vh.x * q + cand.vh.y * k, cand.vh.y * q - cand.vh.x * k);
                let judged = Judged {
                    gap: cand.d - disc.radius,
                    len: cand.d * q,
                    bin: bin_of(u) as u16,
                };
                // the ray in this direction is proved blocked within cov.dist
                let bin = usize::from(judged.bin);
                if judged.len > b.cov.dist[bin] {
                    if b.cov.by_wall(scene.walls, bin) {
                        b.walled.push((judged, false));
                    }
                    continue;
                }
                let dst = OrientedCircle::new(disc.center, disc.radius, to_ccw);
                let Some(t) = tangent(&src, &dst) else {
                    continue;
                };
                // a clear segment has clear ends: drop tangents that start or end
                // inside another inflated obstacle before they reach the heap
                if !(env.in_workspace(t.from) && env.in_workspace(t.to)) {
                    b.walled.push((judged, true));
                } else if env.point_clear(t.from) && env.point_clear(t.to) {
                    let phi = if radius > 0.0 {
                        (t.from - center).angle()
                    } else {
                        0.0
                    };
                    self.tans.push(Tan {
                        to_disc: cand.disc,
                        to_ccw,
                        phi,
                        from: t.from,
                        to: t.to,
                        len: t.length(),
                    });
                    self.seg.push(UNKNOWN);
                    b.kept.push(judged);
                }
            }
        }
        // close the bins whose rays are all blocked before any unvisited disc; once
        // all are, the list holds every tangent a complete build would keep (an
        // unvisited blocker lies outside the square too, so it could only have
        // blocked rays beyond the exit bound: the final judgement is the same)
        let rooms = scene.ring_rooms(center, r, radius);
        if rooms.iter().all(|&x| x > 0.0) {
            for (w, word) in b.open.iter_mut().enumerate() {
                let mut closed = 0u64;
                if word.count_ones() > 16 {
                    // many open: every bin of the word, without branches
                    for j in 0..64 {
                        let k = w * 64 + j;
                        closed |= u64::from(b.cov.dist[k] < scene.exit_bound(&rooms, k)) << j;
                    }
                } else {
                    let mut bits = *word;
                    while bits != 0 {
                        let j = bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        let k = w * 64 + j;
                        closed |= u64::from(b.cov.dist[k] < scene.exit_bound(&rooms, k)) << j;
                    }
                }
                *word &= !closed;
            }
        }
        let any_open = b.open.iter().any(|&w| w != 0);
        if r < b.last && any_open {
            return None;
        }
        // complete: judge every tangent again with the final coverage, as a list
        // built in one go would have (which also decides whether the workspace edge
        // took part: a tangent whose ray leaves it first, or that has an end beyond)
        let b = self.build.take()?;
        let reach = b.cov.max();
        let judge = |j: &Judged| {
            if j.gap - radius > reach {
                Some(false) // farther than any ray goes
            } else if j.len > b.cov.dist[usize::from(j.bin)] {
                Some(b.cov.by_wall(scene.walls, usize::from(j.bin)))
            } else {
                None
            }
        };
        for (j, seg) in b.kept.iter().zip(&mut self.seg) {
            if let Some(wall) = judge(j) {
                if *seg == UNKNOWN {
                    *seg = BLOCKED;
                }
                self.wall |= wall;
            }
        }
        for (j, outside) in &b.walled {
            self.wall |= judge(j).unwrap_or(*outside);
        }
        Some(b)
    }

    /// A lower bound on `length + |end - goal|` over the tangents not yet in the
    /// list (infinite when it is complete). Such a tangent leaves from `P(u) = c -
    /// s l(u)` in a direction `u` of an open bin `b`, with length `L >= D_b`
    /// ([`Scene::exit_bound`]); `L + |P + L u - goal|` grows with `L`, so it is at
    /// least `D_b + |P(u) + D_b u - goal|`, and `u` (so `l(u)`) is within
    /// `BIN_SLACK` of the bin's middle direction. Bins within `WINDOW` of the
    /// goal's direction are bounded that way one by one; the others together by
    /// the least `D` over all bins and `|P - c| = r`, where the distance grows with
    /// the angle from the goal's direction, so the nearest open bin on either side
    /// gives their least.
    fn bound(&self, scene: &Scene, goal: Point) -> f64 {
        let Some(b) = self.build.as_ref() else {
            return f64::INFINITY;
        };
        if let Some((g, v)) = b.last_bound.get() {
            if g == goal {
                return v;
            }
        }
        let (c, r) = (self.center, self.radius);
        let s = if self.ccw { r } else { -r };
        let rooms = scene.ring_rooms(c, b.next.saturating_sub(1), r);
        let inside = rooms.iter().all(|&x| x > 0.0);
        let v = goal - c;
        let gb = if v.x == 0.0 && v.y == 0.0 {
            0
        } else {
            bin_of(v)
        };
        let mut best = f64::INFINITY;
        for off in 0..=2 * WINDOW {
            let k = (gb + BINS - WINDOW + off) % BINS;
            if b.open[k / 64] & (1u64 << (k % 64)) == 0 {
                continue;
            }
            let d = if inside {
                scene.exit_bound(&rooms, k)
            } else {
                0.0
            };
            let u = scene.bin_mid[k];
            let p = c - Point::new(-u.y, u.x) * s;
            best = best.min(d * (1.0 - BIN_SLACK) + (p + u * d).dist(goal));
        }
        best -= r * BIN_SLACK;
        let dmin = (rooms.iter().fold(f64::INFINITY, |m, &x| m.min(x)) - 1e-9).max(0.0);
        for (from, up) in [
            ((gb + WINDOW + 1) % BINS, true),
            ((gb + BINS - WINDOW - 1) % BINS, false),
        ] {
            if let Some(k) = next_bit(&b.open, from, up) {
                let far = (c + scene.bin_mid[k] * dmin).dist(goal);
                best = best.min(far + dmin * (1.0 - BIN_SLACK) - r);
            }
        }
        b.last_bound.set(Some((goal, best)));
        best
    }
}

/// The tangent lists of one scene, built on demand and kept across searches (the
/// legs of a structure, and the backward search of an infeasible leg): a wrap
/// disc's list depends on the scene only.
#[derive(Clone, Debug, Default)]
struct ListCache {
    /// Per `disc * 2 + ccw`: index into `lists`, or `NONE`.
    of: Vec<u32>,
    lists: Vec<TanList>,
    /// Scratch for [`Scene::visit_ring`].
    cands: Vec<Cand>,
}

impl ListCache {
    fn new(discs: usize) -> Self {
        Self {
            of: vec![NONE; 2 * discs],
            lists: Vec::new(),
            cands: Vec::new(),
        }
    }
}

/// A reached state: the arrival point on a disc, and how it was reached.
#[derive(Clone, Copy, Debug)]
struct Record {
    disc: u32,
    ccw: bool,
    theta: f64,
    /// Index of the parent record (`NONE` for the start).
    parent: u32,
    /// Signed sweep of the arc on the parent's disc before the segment.
    sweep: f64,
    from: Point,
    to: Point,
    g: f64,
}

/// A heap entry: a tangent `idx` of list `list` leaving record `parent` (`key` its
/// state), or, with `key == CONTINUE`, the tangents of `list` from `idx` on that
/// `parent` has not pushed yet (`f` a lower bound on their `f`).
#[derive(Clone, Copy, Debug)]
struct Entry {
    f: f64,
    g: f64,
    key: u64,
    parent: u32,
    sweep: f64,
    list: u32,
    idx: u32,
}

/// `Entry::key` of a continuation.
const CONTINUE: u64 = u64::MAX;
/// `Entry::list` of the start's list.
const START_LIST: u32 = u32::MAX;
/// `Entry::list` of a goal tangent (in `Search::goal_tans`).
const GOAL_LIST: u32 = u32::MAX - 1;

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    // Max-heap: smaller f first, then larger g, then smaller key (deterministic).
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then(self.g.total_cmp(&o.g))
            .then(o.key.cmp(&self.key))
    }
}

/// Multiply-shift hasher for the `u64` state keys.
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_u64(&mut self, v: u64) {
        let x = v.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 = x ^ (x >> 29);
    }
}

type KeyBuild = BuildHasherDefault<KeyHasher>;

const NONE: u32 = u32::MAX;

/// Outcome of one search.
enum Outcome {
    Found(Toolpath),
    Exhausted {
        /// Obstacles the search ran along, or that blocked the vertex's rays.
        enclosing: Vec<u32>,
        wall: bool,
        /// States reached: the size of the vertex's region.
        reached: usize,
    },
    Stopped,
}

/// One A* search over the tangent graph from `start` to `goal`.
///
/// Partial expansion: popping a state pushes the tangents its list holds so far
/// and a continuation keyed by a lower bound on the `f` of the rest
/// ([`TanList::bound`]); popping the continuation grows the list by a ring and
/// does the same again. A state is therefore popped only after every entry,
/// pushed or not yet, with a smaller `f`: the search is exactly A*.
struct Search<'a> {
    env: &'a Environment,
    scene: &'a Scene,
    start: Point,
    goal: Point,
    lists: &'a mut ListCache,
    /// The start's tangents (a list of this search only).
    start_list: Option<TanList>,
    /// The goal tangents pushed, one per expanded record at most.
    goal_tans: Vec<Tan>,
    stats: PlanStats,
    wall: bool,
    start_cover: Vec<u32>,
}

impl<'a> Search<'a> {
    fn new(
        env: &'a Environment,
        scene: &'a Scene,
        lists: &'a mut ListCache,
        start: Point,
        goal: Point,
    ) -> Self {
        Self {
            env,
            scene,
            start,
            goal,
            lists,
            start_list: None,
            goal_tans: Vec::new(),
            stats: PlanStats::default(),
            wall: false,
            start_cover: Vec::new(),
        }
    }

    fn start_id(&self) -> u32 {
        self.scene.discs.len() as u32
    }

    fn goal_id(&self) -> u32 {
        self.scene.discs.len() as u32 + 1
    }

    fn circle(&self, id: u32) -> (Point, f64) {
        if id == self.start_id() {
            (self.start, 0.0)
        } else if id == self.goal_id() {
            (self.goal, 0.0)
        } else {
            let d = &self.scene.discs[id as usize];
            (d.center, d.radius)
        }
    }

    fn in_ws(&self, p: Point) -> bool {
        self.env.in_workspace(p)
    }

    fn list(&self, li: u32) -> &TanList {
        if li == START_LIST {
            self.start_list
                .as_ref()
                .expect("the start's list is built first")
        } else {
            &self.lists.lists[li as usize]
        }
    }

    /// Grow list `li` by a ring (when it is not complete yet).
    fn extend(&mut self, li: u32) {
        let (env, scene) = (self.env, self.scene);
        let cands = &mut self.lists.cands;
        let list = if li == START_LIST {
            self.start_list
                .as_mut()
                .expect("the start's list is built first")
        } else {
            &mut self.lists.lists[li as usize]
        };
        if let Some(b) = list.extend(env, scene, cands) {
            if li == START_LIST {
                self.start_cover = b.cov.by.map(|by| by.to_vec()).unwrap_or_default();
            }
        }
        self.wall |= list.wall;
    }

    /// The tangent list of `(id, ccw)`, created (and grown by `FIRST_RINGS`) when
    /// first needed.
    fn ensure_list(&mut self, id: u32, ccw: bool) -> u32 {
        let (c, r) = self.circle(id);
        let li = if id == self.start_id() {
            if self.start_list.is_none() {
                self.start_list = Some(TanList::new(self.scene, (c, r, ccw), NONE));
                for _ in 0..FIRST_RINGS {
                    self.extend(START_LIST);
                }
            }
            START_LIST
        } else {
            let slot = (id * 2 + u32::from(ccw)) as usize;
            if self.lists.of[slot] == NONE {
                let li = self.lists.lists.len() as u32;
                self.lists.of[slot] = li;
                self.lists
                    .lists
                    .push(TanList::new(self.scene, (c, r, ccw), id));
                for _ in 0..FIRST_RINGS {
                    self.extend(li);
                }
            }
            self.lists.of[slot]
        };
        self.wall |= self.list(li).wall;
        li
    }

    /// The tangent from `(c, r, ccw)` to the goal, if it exists and has clear ends.
    fn goal_tangent(&mut self, c: Point, r: f64, ccw: bool) -> Option<Tan> {
        let t = tangent(
            &OrientedCircle::new(c, r, ccw),
            &OrientedCircle::point(self.goal),
        )?;
        if !(self.in_ws(t.from) && self.in_ws(t.to)) {
            self.wall = true;
            return None;
        }
        if !(self.env.point_clear(t.from) && self.env.point_clear(t.to)) {
            return None;
        }
        Some(Tan {
            to_disc: self.goal_id(),
            to_ccw: true,
            phi: if r > 0.0 { (t.from - c).angle() } else { 0.0 },
            from: t.from,
            to: t.to,
            len: t.length(),
        })
    }

    fn tan(&self, li: u32, idx: u32) -> Tan {
        if li == GOAL_LIST {
            self.goal_tans[idx as usize]
        } else {
            self.list(li).tans[idx as usize]
        }
    }

    /// The state key of a tangent from `(from, from_ccw)` to `(to, to_ccw)`.
    fn key(&self, from: u32, from_ccw: bool, to: u32, to_ccw: bool) -> u64 {
        let m = u64::from(self.goal_id()) + 1;
        ((u64::from(from) * 2 + u64::from(from_ccw)) * m + u64::from(to)) * 2 + u64::from(to_ccw)
    }

    /// Push the successor of record `ri` along tangent `idx` of list `li`.
    fn push(
        &mut self,
        heap: &mut BinaryHeap<Entry>,
        closed: &HashSet<u64, KeyBuild>,
        (ri, rec): (u32, &Record),
        (li, idx): (u32, u32),
    ) {
        let t = self.tan(li, idx);
        let key = self.key(rec.disc, rec.ccw, t.to_disc, t.to_ccw);
        if closed.contains(&key) {
            return;
        }
        let (_, r) = self.circle(rec.disc);
        let sweep = if r > 0.0 {
            let d = if rec.ccw {
                t.phi - rec.theta
            } else {
                rec.theta - t.phi
            };
            // both angles are in [-pi, pi]: this is d.rem_euclid(TAU)
            let s = if d < 0.0 { d + TAU } else { d };
            let s = if s > TAU - 1e-12 { 0.0 } else { s };
            if rec.ccw {
                s
            } else {
                -s
            }
        } else {
            0.0
        };
        let g = rec.g + r * sweep.abs() + t.len;
        self.stats.edges += 1;
        heap.push(Entry {
            f: g + t.to.dist(self.goal),
            g,
            key,
            parent: ri,
            sweep,
            list: li,
            idx,
        });
    }

    /// Push the tangents of list `li` from `from` on, leaving record `ri`, and a
    /// continuation when the list is not complete.
    fn push_list(
        &mut self,
        heap: &mut BinaryHeap<Entry>,
        closed: &HashSet<u64, KeyBuild>,
        (ri, rec): (u32, &Record),
        (li, from): (u32, u32),
    ) {
        let n = self.list(li).tans.len() as u32;
        for idx in from..n {
            self.push(heap, closed, (ri, rec), (li, idx));
        }
        let bound = self.list(li).bound(self.scene, self.goal);
        if bound < f64::INFINITY {
            heap.push(Entry {
                f: rec.g + bound,
                g: rec.g,
                key: CONTINUE,
                parent: ri,
                sweep: 0.0,
                list: li,
                idx: n,
            });
        }
    }

    fn run(&mut self, term: &crate::planning::Termination) -> Outcome {
        let mut heap = BinaryHeap::with_capacity(256);
        let mut closed: HashSet<u64, KeyBuild> = HashSet::default();
        let mut seg_ok: HashMap<u64, bool, KeyBuild> = HashMap::default();
        let mut records: Vec<Record> = vec![Record {
            disc: self.start_id(),
            ccw: true,
            theta: 0.0,
            parent: NONE,
            sweep: 0.0,
            from: self.start,
            to: self.start,
            g: 0.0,
        }];
        let mut to_expand = Some(0u32);
        let mut pops = 0u64;
        loop {
            if let Some(ri) = to_expand.take() {
                let rec = records[ri as usize];
                self.stats.expansions += 1;
                let (c, r) = self.circle(rec.disc);
                let li = self.ensure_list(rec.disc, rec.ccw);
                if let Some(t) = self.goal_tangent(c, r, rec.ccw) {
                    self.goal_tans.push(t);
                    let idx = (self.goal_tans.len() - 1) as u32;
                    self.push(&mut heap, &closed, (ri, &rec), (GOAL_LIST, idx));
                }
                self.push_list(&mut heap, &closed, (ri, &rec), (li, 0));
            }
            let Some(e) = heap.pop() else {
                // the graph is exhausted: finish the lists of the states reached, so
                // that what took part (the workspace edge, the start's blockers) is
                // judged on complete lists
                for rec in &records {
                    let li = if rec.disc == self.start_id() {
                        START_LIST
                    } else {
                        match self.lists.of[(rec.disc * 2 + u32::from(rec.ccw)) as usize] {
                            NONE => continue, // not expanded (cannot happen here)
                            li => li,
                        }
                    };
                    while self.list(li).build.is_some() {
                        self.extend(li);
                    }
                }
                let mut enclosing: Vec<u32> = records
                    .iter()
                    .skip(1)
                    .map(|r| self.scene.discs[r.disc as usize].obstacle)
                    .collect();
                if enclosing.is_empty() {
                    enclosing = self
                        .start_cover
                        .iter()
                        .filter(|&&k| k != NONE)
                        .map(|&k| self.scene.discs[k as usize].obstacle)
                        .collect();
                    if self.start_cover.contains(&NONE) {
                        self.wall = true;
                    }
                }
                enclosing.sort_unstable();
                enclosing.dedup();
                return Outcome::Exhausted {
                    enclosing,
                    wall: self.wall,
                    reached: records.len(),
                };
            };
            pops += 1;
            if pops.is_multiple_of(STOP_CHECK_EVERY) && term.should_stop() {
                return Outcome::Stopped;
            }
            if e.key == CONTINUE {
                self.extend(e.list);
                let rec = records[e.parent as usize];
                self.push_list(&mut heap, &closed, (e.parent, &rec), (e.list, e.idx));
                continue;
            }
            if closed.contains(&e.key) {
                continue;
            }
            let parent = records[e.parent as usize];
            if e.sweep != 0.0 {
                let (c, r) = self.circle(parent.disc);
                let arc = Arc::new(c, r, parent.theta, e.sweep);
                self.stats.collision_checks += 1;
                if !self.env.arc_clear(&arc) {
                    let (lo, hi) = arc_bbox(&arc);
                    if !(self.in_ws(lo) && self.in_ws(hi)) {
                        self.wall = true;
                    }
                    continue;
                }
            }
            let tan = self.tan(e.list, e.idx);
            let ok = if e.list == START_LIST || e.list == GOAL_LIST {
                *seg_ok.entry(e.key).or_insert_with(|| {
                    self.stats.collision_checks += 1;
                    self.env.segment_clear(tan.from, tan.to)
                })
            } else {
                let state = &mut self.lists.lists[e.list as usize].seg[e.idx as usize];
                if *state == UNKNOWN {
                    self.stats.collision_checks += 1;
                    *state = if self.env.segment_clear(tan.from, tan.to) {
                        CLEAR
                    } else {
                        BLOCKED
                    };
                }
                *state == CLEAR
            };
            if !ok {
                continue;
            }
            closed.insert(e.key);
            let (c, _) = self.circle(tan.to_disc);
            records.push(Record {
                disc: tan.to_disc,
                ccw: tan.to_ccw,
                theta: (tan.to - c).angle(),
                parent: e.parent,
                sweep: e.sweep,
                from: tan.from,
                to: tan.to,
                g: e.g,
            });
            self.stats.nodes += 1;
            let ri = (records.len() - 1) as u32;
            if tan.to_disc == self.goal_id() {
                return Outcome::Found(self.path(&records, ri));
            }
            to_expand = Some(ri);
        }
    }

    fn path(&self, records: &[Record], last: u32) -> Toolpath {
        let mut rev = Vec::new();
        let mut k = last;
        while k != NONE {
            let rec = records[k as usize];
            if rec.parent == NONE {
                break;
            }
            rev.push(Element::Line(crate::geometry::Segment::new(
                rec.from, rec.to,
            )));
            let parent = records[rec.parent as usize];
            if rec.sweep != 0.0 {
                let (c, r) = self.circle(parent.disc);
                rev.push(Element::Arc(Arc::new(c, r, parent.theta, rec.sweep)));
            }
            k = rec.parent;
        }
        rev.reverse();
        Toolpath { elements: rev }
    }
}

/// The `tangent` planner.
#[derive(Debug)]
pub struct TangentPlanner {
    min_radius: f64,
    scene: Option<Scene>,
    /// Tangent lists of `scene`, shared by the legs planned in it.
    lists: ListCache,
}

impl TangentPlanner {
    /// A planner wrapping small obstacles at `min_radius` (0 = the clearance).
    #[must_use]
    pub fn new(min_radius: f64) -> Self {
        Self {
            min_radius,
            scene: None,
            lists: ListCache::default(),
        }
    }

    /// A planner from resolved [`PARAMS`].
    #[must_use]
    pub fn from_params(params: &Params) -> Self {
        Self::new(params.get("min_radius"))
    }
}

fn fmt(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn list(ids: &[u32]) -> String {
    const SHOWN: usize = 12;
    let mut s: Vec<String> = ids.iter().take(SHOWN).map(u32::to_string).collect();
    if ids.len() > SHOWN {
        s.push(format!("... ({} in all)", ids.len()));
    }
    s.join(", ")
}

impl Planner for TangentPlanner {
    fn prepare(&mut self, env: &Environment, _ctx: &LegContext) -> crate::error::Result<()> {
        let scene = Scene::build(env, self.min_radius);
        self.lists = ListCache::new(scene.discs.len());
        self.scene = Some(scene);
        Ok(())
    }

    fn plan(&mut self, env: &Environment, start: Point, goal: Point, ctx: &LegContext) -> LegPlan {
        let mut stats = PlanStats::default();
        for (name, v) in [("start", start), ("goal", goal)] {
            if !v.is_finite() || !env.point_clear(v) {
                return LegPlan::without_path(
                    PlanStatus::Infeasible,
                    format!(
                        "{name} vertex ({}, {}) is not clear (outside the workspace or within \
                         the clearance of an obstacle)",
                        fmt(v.x),
                        fmt(v.y)
                    ),
                    stats,
                )
                .with_cause(crate::planning::Cause::VertexInClearance);
            }
        }
        let scene = match self.scene.take() {
            Some(s) if s.fingerprint == fingerprint(env) => s,
            _ => {
                let s = Scene::build(env, self.min_radius);
                self.lists = ListCache::new(s.discs.len());
                s
            }
        };
        let mut lists = std::mem::take(&mut self.lists);
        let relaxed = self.min_radius > env.clearance();
        let mut search = Search::new(env, &scene, &mut lists, start, goal);
        let outcome = search.run(&ctx.termination);
        stats = search.stats;
        let plan = match outcome {
            Outcome::Found(path) => LegPlan::exact(path, stats),
            Outcome::Stopped => LegPlan::without_path(
                PlanStatus::Failed,
                "stopped by the time limit or cancel",
                stats,
            ),
            Outcome::Exhausted {
                enclosing,
                wall,
                reached,
            } => {
                // Which side is enclosed? Search back from the goal and report the
                // vertex whose reachable region is bounded by fewer obstacles.
                let mut back = Search::new(env, &scene, &mut lists, goal, start);
                let other = back.run(&ctx.termination);
                stats.expansions += back.stats.expansions;
                stats.collision_checks += back.stats.collision_checks;
                let (v, ids, wall) = match other {
                    Outcome::Exhausted {
                        enclosing: e2,
                        wall: w2,
                        reached: r2,
                    } if (r2, e2.len()) < (reached, enclosing.len()) => (goal, e2, w2),
                    _ => (start, enclosing, wall),
                };
                let edge = if wall { " and the workspace edge" } else { "" };
                let what = if ids.is_empty() {
                    format!("the workspace edge{}", if wall { "" } else { " (none)" })
                } else {
                    format!("obstacles {}{edge}", list(&ids))
                };
                let mut reason = format!(
                    "no clear path: vertex ({}, {}) is enclosed by {what} (clearance {} mm; \
                     the tangent graph is exhausted)",
                    fmt(v.x),
                    fmt(v.y),
                    fmt(env.clearance())
                );
                if relaxed {
                    reason.push_str(&format!(
                        "; with min_radius {} mm > clearance, this is no proof: lower \
                         min_radius to check",
                        fmt(self.min_radius)
                    ));
                    LegPlan::without_path(PlanStatus::Failed, reason, stats)
                } else {
                    LegPlan::without_path(PlanStatus::Infeasible, reason, stats)
                }
            }
        };
        self.scene = Some(scene);
        self.lists = lists;
        plan
    }
}

#[cfg(test)]
mod tests {
    //! The optimised search against the verbatim earlier implementation
    //! ([`super::super::reference`]): same status, same reason, same length.
    use super::super::reference::ReferencePlanner;
    use super::*;
    use crate::geometry::Polygon;
    use crate::planning::LegContext;

    /// `SplitMix64`.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
    }

    /// A random scene of `w x w`: `n` circles, points and (some) polygons.
    fn scene(rng: &mut Rng, w: f64, n: usize, c: f64, polygons: bool) -> Environment {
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
        Environment::new(w, w, c, obstacles).unwrap()
    }

    /// A clear point of `env`, if one is found.
    fn clear_point(rng: &mut Rng, env: &Environment) -> Option<Point> {
        let w = env.width();
        (0..200)
            .map(|_| Point::new(rng.range(0.0, w), rng.range(0.0, w)))
            .find(|&p| env.point_clear(p))
    }

    /// Plan `legs` legs of one scene with one planner of each kind (the new one
    /// keeps its lists across the legs); compare every answer. Returns the number
    /// of exact legs.
    fn compare(env: &Environment, legs: &[(Point, Point)], min_radius: f64) -> usize {
        let ctx = LegContext::default();
        let mut new = TangentPlanner::new(min_radius);
        new.prepare(env, &ctx).unwrap();
        let mut exact = 0;
        for &(a, b) in legs {
            let mut old = ReferencePlanner::new(min_radius);
            old.prepare(env, &ctx).unwrap();
            let (po, pn) = (old.plan(env, a, b, &ctx), new.plan(env, a, b, &ctx));
            assert_eq!(
                po.status, pn.status,
                "{a:?} -> {b:?}: {} / {}",
                po.reason, pn.reason
            );
            assert_eq!(po.reason, pn.reason, "{a:?} -> {b:?}");
            if po.status == PlanStatus::Exact {
                let (lo, ln) = (po.path.length(), pn.path.length());
                assert!(
                    (lo - ln).abs() <= 1e-9 * lo.max(1.0),
                    "{a:?} -> {b:?}: reference {lo}, new {ln}"
                );
                let (first, last) = (&pn.path.elements[0], pn.path.elements.last().unwrap());
                assert!(first.start().dist(a) < 1e-9 && last.end().dist(b) < 1e-9);
                for e in &pn.path.elements {
                    match e {
                        Element::Line(s) => assert!(env.segment_clear(s.a, s.b)),
                        Element::Arc(arc) => assert!(env.arc_clear(arc)),
                    }
                }
                exact += 1;
            }
        }
        exact
    }

    #[test]
    fn same_answers_as_the_reference_on_dense_small_scenes() {
        let mut rng = Rng(7);
        let (mut legs, mut exact) = (0, 0);
        for i in 0..300 {
            let n = 20 + (rng.unit() * 220.0) as usize;
            let c = if i % 10 == 0 {
                0.0
            } else {
                rng.range(1.0, 8.0)
            };
            let env = scene(&mut rng, 200.0, n, c, true);
            let pts: Vec<Point> = (0..3).filter_map(|_| clear_point(&mut rng, &env)).collect();
            let pairs: Vec<(Point, Point)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
            let min_radius = if i % 7 == 3 {
                c + rng.range(1.0, 6.0)
            } else {
                0.0
            };
            exact += compare(&env, &pairs, min_radius);
            legs += pairs.len();
        }
        eprintln!("{legs} legs, {exact} exact");
        assert!(
            legs > 400 && exact > 150 && legs - exact > 50,
            "{legs} legs, {exact} exact"
        );
    }

    #[test]
    fn same_answers_as_the_reference_on_paper_scenes() {
        let mut rng = Rng(11);
        let mut exact = 0;
        for n in [64usize, 256, 1024] {
            for _ in 0..4 {
                let mut obstacles = Vec::new();
                for _ in 0..n {
                    let center = Point::new(rng.range(0.0, 800.0), rng.range(0.0, 800.0));
                    obstacles.push(Obstacle::Circle {
                        center,
                        radius: 0.0,
                    });
                }
                let env = Environment::new(800.0, 800.0, 10.0, obstacles).unwrap();
                let pts: Vec<Point> = (0..4).filter_map(|_| clear_point(&mut rng, &env)).collect();
                let pairs: Vec<(Point, Point)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
                exact += compare(&env, &pairs, 0.0);
            }
        }
        eprintln!("{exact} exact");
        assert!(exact > 20, "{exact} exact");
    }

    #[test]
    fn kept_lists_follow_the_environment() {
        // prepare on one scene, plan on another of the same size and clearance: the
        // lists kept from the first must not be used for the second
        let mut rng = Rng(17);
        let ctx = LegContext::default();
        for _ in 0..10 {
            let a = scene(&mut rng, 200.0, 120, 5.0, false);
            let b = scene(&mut rng, 200.0, 120, 5.0, false);
            let (Some(p), Some(q)) = (clear_point(&mut rng, &b), clear_point(&mut rng, &b)) else {
                continue;
            };
            let mut new = TangentPlanner::new(0.0);
            new.prepare(&a, &ctx).unwrap();
            if let (Some(pa), Some(qa)) = (clear_point(&mut rng, &a), clear_point(&mut rng, &a)) {
                let _ = new.plan(&a, pa, qa, &ctx);
            }
            let mut old = ReferencePlanner::new(0.0);
            old.prepare(&b, &ctx).unwrap();
            let (po, pn) = (old.plan(&b, p, q, &ctx), new.plan(&b, p, q, &ctx));
            assert_eq!(po.status, pn.status);
            assert!(
                (po.path.length() - pn.path.length()).abs() <= 1e-9 * po.path.length().max(1.0)
            );
        }
    }

    #[test]
    fn continuation_bound_is_a_lower_bound() {
        // every tangent a list gains after `bound` was taken costs at least the
        // bound (length + distance from its end to the goal), on every stage
        let mut rng = Rng(5);
        let mut checked = 0;
        for i in 0..40 {
            let (w, n) = if i % 2 == 0 {
                (800.0, 1024)
            } else {
                (200.0, 150)
            };
            let c = rng.range(2.0, 10.0);
            let env = scene(&mut rng, w, n, c, i % 4 == 1);
            let sc = Scene::build(&env, 0.0);
            let mut cands = Vec::new();
            for _ in 0..10 {
                let id = (rng.unit() * sc.discs.len() as f64) as usize;
                let disc = sc.discs[id];
                if !disc.wraps {
                    continue;
                }
                let ccw = rng.unit() < 0.5;
                let goal = Point::new(rng.range(0.0, w), rng.range(0.0, w));
                let src = (disc.center, disc.radius, ccw);
                let mut list = TanList::new(&sc, src, id as u32);
                list.extend(&env, &sc, &mut cands);
                let mut bound = f64::NEG_INFINITY;
                while list.build.is_some() {
                    // each bound holds for every tangent added later, not only next
                    bound = bound.max(list.bound(&sc, goal));
                    let before = list.tans.len();
                    list.extend(&env, &sc, &mut cands);
                    for t in &list.tans[before..] {
                        assert!(
                            t.len + t.to.dist(goal) >= bound - 1e-9,
                            "{} < {bound}",
                            t.len + t.to.dist(goal)
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 1000, "{checked}");
    }

    #[test]
    fn next_bit_scans_circularly() {
        let mut bits = [0u64; BINS / 64];
        assert_eq!(next_bit(&bits, 17, true), None);
        for k in [3usize, 64, 200] {
            bits[k / 64] |= 1 << (k % 64);
        }
        assert_eq!(next_bit(&bits, 3, true), Some(3));
        assert_eq!(next_bit(&bits, 4, true), Some(64));
        assert_eq!(next_bit(&bits, 65, true), Some(200));
        assert_eq!(next_bit(&bits, 201, true), Some(3));
        assert_eq!(next_bit(&bits, 63, false), Some(3));
        assert_eq!(next_bit(&bits, 2, false), Some(200));
        assert_eq!(next_bit(&bits, 255, false), Some(200));
        assert_eq!(next_bit(&bits, 199, false), Some(64));
    }

    #[test]
    fn pseudo_angle_orders_like_atan2() {
        let mut rng = Rng(3);
        let mut v: Vec<Point> = (0..2000)
            .map(|_| Point::from_angle(rng.range(-3.2, 3.2)) * rng.range(1e-3, 1e3))
            .collect();
        v.extend([
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
            Point::new(-1.0, 0.0),
            Point::new(0.0, -1.0),
        ]);
        let key = |p: &Point| p.angle().rem_euclid(TAU);
        v.sort_by(|a, b| key(a).total_cmp(&key(b)));
        for w in v.windows(2) {
            assert!(pseudo_angle(w[0]) <= pseudo_angle(w[1]), "{w:?}");
        }
        for k in 0..BINS {
            let p = k as f64 * BIN_WIDTH;
            assert!((pseudo_angle(pseudo_direction(p)) - p).abs() < 1e-12);
        }
        // the bin slack covers every bin: each direction is within BIN_SLACK of
        // its bin's middle
        let mids: Vec<Point> = (0..BINS)
            .map(|k| pseudo_direction((k as f64 + 0.5) * BIN_WIDTH))
            .collect();
        for p in &v {
            let u = *p * (1.0 / p.norm());
            assert!(u.dist(mids[bin_of(u)]) <= BIN_SLACK * 0.8);
        }
    }
}
