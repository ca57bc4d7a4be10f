//! Occupancy: the lattice of an environment at a grid size, built by stamping each
//! obstacle's footprint with the exact clearance test per move (so grid and environment
//! agree), within a memory limit; and the clear segments that join a vertex to it.

use super::lattice::{cell_ceil, cell_floor, node_coord, Lattice, DIRS, NODE_BLOCKED};
use crate::env::{keeps_clearance, Environment, Obstacle, CLEARANCE_EPS};
use crate::error::{Error, Result};
use crate::geometry::{Point, Segment};
use crate::planning::{LegPlan, PlanStats, PlanStatus};
use std::f64::consts::SQRT_2;

/// Bytes of memory a lattice node may cost at most (mask, both search sides' cost
/// keys and lists of reached nodes).
pub(super) const BYTES_PER_NODE: f64 = 26.0;
/// The most memory a lattice may take.
pub(super) const MAX_GRID_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Where node 0 sits in its cell, per axis, in cells: [`Centres`] for the default (a
/// constant, so the default lattice is built by the same code as with a literal 0.5) or
/// any pair of values.
pub(super) trait NodeOffset: Copy {
    /// The offsets `(x, y)`.
    fn get(self) -> (f64, f64);
}

/// The default offset, [`CELL_CENTRES`], as a constant.
#[derive(Clone, Copy, Debug)]
pub(super) struct Centres;

impl NodeOffset for Centres {
    #[inline(always)]
    fn get(self) -> (f64, f64) {
        CELL_CENTRES
    }
}

impl NodeOffset for (f64, f64) {
    #[inline(always)]
    fn get(self) -> (f64, f64) {
        self
    }
}

/// Stamp one disc obstacle (`center`, `radius`, clearance `c`) into `mask`: nodes closer
/// than `R = radius + c` are blocked, and so is every move between free nodes that
/// passes closer. A segment of length `L` whose ends are both at least `R` from the
/// centre comes within `R` only if one end is within `sqrt(R^2 + L^2 / 4)`, so only the
/// nodes within that radius are visited. Per row, the run of nodes well inside the disc
/// is blocked without a distance per node. A move's squared distance to the centre is
/// found by projection (end or perpendicular foot); only where it falls within a narrow
/// band of `R^2` does the environment's exact expression decide, so grid and environment
/// agree. A move is judged from each visited end (the same answer twice at worst).
/// Node `(i, j)` sits at `((i + offset.0) size, (j + offset.1) size)`.
#[allow(clippy::too_many_arguments)]
pub(super) fn stamp_disc(
    mask: &mut [u16],
    nx: usize,
    ny: usize,
    size: f64,
    offset: impl NodeOffset,
    center: Point,
    radius: f64,
    c: f64,
) {
    let disc = Obstacle::Circle { center, radius };
    let big_r = radius + c;
    let big_r2 = big_r * big_r;
    // squared-distance band around R^2 where rounding could matter: decided exactly
    let band = 1e-6 * (1.0 + big_r2);
    let lim = |l: f64| (big_r2 + l * l / 4.0) * (1.0 + 1e-9) + 1e-9;
    let (lim_orth, lim_diag) = (lim(size), lim(size * SQRT_2));
    // every node this disc can block, or that is an end of a move it may block
    let outer2 = lim_diag.max(big_r2 + band) * (1.0 + 1e-12);
    let reach = outer2.sqrt();
    // nodes nearer than this are blocked outright (far inside the band)
    let inner2 = big_r2 - 2.0 * band;
    let (fx, fy) = offset.get();
    let pos = |i: usize, j: usize| Point::new(node_coord(i, size, fx), node_coord(j, size, fy));
    let blocked_at = |p: Point, d2: f64| -> bool {
        if (d2 - big_r2).abs() <= band {
            !keeps_clearance(disc.dist_point(p), c)
        } else {
            d2 < big_r2
        }
    };
    // moves as vectors, with their squared lengths and visiting limits
    let moves: [(f64, f64, f64, f64); 8] = std::array::from_fn(|d| {
        let (dx, dy) = DIRS[d];
        let l2 = if d % 2 == 1 {
            2.0 * size * size
        } else {
            size * size
        };
        let lim_d = if d % 2 == 1 { lim_diag } else { lim_orth };
        (dx as f64 * size, dy as f64 * size, l2, lim_d)
    });
    // in lattice units (node i at i): the centre, and the visited and inner radii
    let inv = 1.0 / size;
    let (cu, cv) = (center.x * inv - fx, center.y * inv - fy);
    for j in cell_floor(cv - reach * inv, ny)..=cell_ceil(cv + reach * inv, ny) {
        let y = node_coord(j, size, fy);
        let dy2 = (y - center.y) * (y - center.y);
        let span2 = outer2 - dy2;
        if span2 < 0.0 {
            continue;
        }
        let half = span2.sqrt() * inv;
        let (i0, i1) = (cell_floor(cu - half, nx), cell_ceil(cu + half, nx));
        let row = j * nx;
        // The run [a, b) of nodes within the inner radius, blocked outright. Rounding
        // may move its ends by a node whose squared distance is within a few ulps of
        // `inner2`, two bands below R^2: still blocked, so the run needs no check.
        let (mut a, mut b) = (i0, i0);
        if inner2 - dy2 > 0.0 {
            let h = (inner2 - dy2).sqrt() * inv;
            // ceil(cu - h) ..= floor(cu + h), cut to the visited nodes i0 ..= i1
            let (lo, hi) = (cu - h, cu + h);
            let (tl, th) = (lo as i64, hi as i64);
            let first = tl + i64::from((tl as f64) < lo);
            let last = th - i64::from((th as f64) > hi);
            let end = i1 as i64 + 1;
            let a64 = first.clamp(i0 as i64, end);
            a = a64 as usize;
            b = (last + 1).clamp(a64, end) as usize;
            for m in &mut mask[row + a..row + b] {
                *m |= NODE_BLOCKED;
            }
        }
        for i in (i0..a).chain(b..=i1) {
            let p = pos(i, j);
            let du = p.dist_sq(center);
            if du >= outer2 {
                continue;
            }
            let u = row + i;
            if blocked_at(p, du) {
                mask[u] |= NODE_BLOCKED;
                continue;
            }
            if du >= lim_diag.max(lim_orth) {
                continue;
            }
            let cu = center - p;
            // only a move at less than 90 degrees from the centre's direction can come
            // nearer than the node: with the centre in sector k (of 45 degrees, k = 0 E,
            // counter-clockwise as DIRS), those are among directions k - 1 ..= k + 2
            let k = if cu.y >= 0.0 {
                if cu.x > 0.0 {
                    usize::from(cu.x <= cu.y)
                } else {
                    2 + usize::from(-cu.x >= cu.y)
                }
            } else if cu.x < 0.0 {
                4 + usize::from(cu.x >= cu.y)
            } else {
                6 + usize::from(cu.x >= -cu.y)
            };
            for m in 0..4 {
                let d = (k + 7 + m) & 7;
                let (sx, sy, l2, lim_d) = moves[d];
                if du >= lim_d {
                    continue;
                }
                // squared distance from the centre to the move p -> p + s
                let t = cu.x * sx + cu.y * sy;
                let ds2 = if t <= 0.0 {
                    du
                } else if t >= l2 {
                    du - 2.0 * t + l2
                } else {
                    du - t * t / l2
                };
                if ds2 > big_r2 + band {
                    continue;
                }
                let (vi, vj) = (i as i64 + DIRS[d].0, j as i64 + DIRS[d].1);
                if vi < 0 || vj < 0 || vi >= nx as i64 || vj >= ny as i64 {
                    continue;
                }
                let (vi, vj) = (vi as usize, vj as usize);
                let blocked = ds2 < big_r2 - band
                    || !keeps_clearance(disc.dist_segment(&Segment::new(p, pos(vi, vj))), c);
                if blocked {
                    mask[u] |= 1 << d;
                    mask[vj * nx + vi] |= 1 << ((d + 4) % 8);
                }
            }
        }
    }
}

/// Stamp one obstacle's footprint into `mask` (`dims` = `(nx, ny)` nodes, node `(i, j)`
/// at `((i + offset.0) size, (j + offset.1) size)`): a disc by [`stamp_disc`]; a polygon
/// by the exact distance of each node near it and the exact test of each move between
/// free nodes near it. `extent` is the workspace's size (a polygon beyond it by more
/// than its reach is skipped).
pub(super) fn stamp_obstacle(
    mask: &mut [u16],
    (nx, ny): (usize, usize),
    size: f64,
    node_offset: impl NodeOffset,
    o: &Obstacle,
    c: f64,
    extent: (f64, f64),
) {
    let (fx, fy) = node_offset.get();
    if let Obstacle::Circle { center, radius } = o {
        stamp_disc(mask, nx, ny, size, node_offset, *center, *radius, c);
        return;
    }
    let reach = c + 1.5 * size;
    let half_diag = size * SQRT_2 / 2.0 * (1.0 + 1e-9) + CLEARANCE_EPS;
    let pos = |i: usize, j: usize| Point::new(node_coord(i, size, fx), node_coord(j, size, fy));
    let idx_lo = |x: f64, f: f64, n: usize| cell_floor(x / size - f, n);
    let idx_hi = |x: f64, f: f64, n: usize| cell_ceil(x / size - f, n);
    let (lo, hi) = o.bbox();
    if hi.x + reach < 0.0
        || hi.y + reach < 0.0
        || lo.x - reach > extent.0
        || lo.y - reach > extent.1
    {
        return;
    }
    let (i0, i1) = (idx_lo(lo.x - reach, fx, nx), idx_hi(hi.x + reach, fx, nx));
    let (j0, j1) = (idx_lo(lo.y - reach, fy, ny), idx_hi(hi.y + reach, fy, ny));
    let w = i1 - i0 + 1;
    let inside =
        |vi: i64, vj: i64| vi >= i0 as i64 && vj >= j0 as i64 && vi <= i1 as i64 && vj <= j1 as i64;
    // per footprint node, its distance to the region (the environment's exact
    // expression, so grid and environment agree); -1 for a blocked node
    let mut dist = vec![f64::INFINITY; w * (j1 - j0 + 1)];
    for j in j0..=j1 {
        for i in i0..=i1 {
            let d = o.dist_point(pos(i, j));
            let blocked = !keeps_clearance(d, c);
            if blocked {
                mask[j * nx + i] |= NODE_BLOCKED;
            }
            dist[(j - j0) * w + (i - i0)] = if blocked { -1.0 } else { d };
        }
    }
    // every point of a segment is within L / 2 of an end
    let lim = c + half_diag;
    for j in j0..=j1 {
        for i in i0..=i1 {
            let du = dist[(j - j0) * w + (i - i0)];
            if du < 0.0 || du >= lim {
                continue; // blocked nodes' edges are never used; far nodes' edges are decided by the near end
            }
            for (d, &(dx, dy)) in DIRS.iter().enumerate() {
                let (vi, vj) = (i as i64 + dx, j as i64 + dy);
                if !inside(vi, vj) {
                    continue;
                }
                let (vi, vj) = (vi as usize, vj as usize);
                let dv = dist[(vj - j0) * w + (vi - i0)];
                // each edge once: from its end with the smaller key (ties: dirs 0..3)
                if dv < 0.0 || du.min(dv) >= lim || dv < du || (dv == du && d >= 4) {
                    continue;
                }
                if !keeps_clearance(o.dist_segment(&Segment::new(pos(i, j), pos(vi, vj))), c) {
                    mask[j * nx + i] |= 1 << d;
                    mask[vj * nx + vi] |= 1 << ((d + 4) % 8);
                }
            }
        }
    }
}

/// Number of nodes `(i + offset) size` (i = 0, 1, ...) within `[0, extent]`, at least 1:
/// `floor(extent / size + 1 - offset)` (for the default offset 0.5, `floor(extent /
/// size + 0.5)`, the count of cells whose centre lies in the workspace).
#[inline]
fn node_count(extent: f64, size: f64, offset: f64) -> usize {
    ((extent / size + (1.0 - offset)).floor() as usize).max(1)
}

/// Nodes a vertex joins the lattice at, each with its segment's length.
pub(super) type Ends = Vec<(u32, f64)>;

/// The lattice of an environment at a given grid size and node offset.
#[derive(Clone, Debug, Default)]
pub struct EnvGrid {
    pub(super) lattice: Lattice,
    pub(super) size: f64,
    /// Node `(i, j)` sits at `((i + offset.0) size, (j + offset.1) size)`.
    pub(super) offset: (f64, f64),
}

/// The default node offset: nodes at cell centres, `((i + 0.5) g, (j + 0.5) g)`.
pub const CELL_CENTRES: (f64, f64) = (0.5, 0.5);

impl EnvGrid {
    /// Build the lattice with nodes at cell centres ([`CELL_CENTRES`]); see
    /// [`EnvGrid::build_at`].
    ///
    /// # Errors
    /// [`Error::ResourceLimit`] when the lattice would need more than 4 GiB.
    pub fn build(env: &Environment, size: f64) -> Result<Self> {
        Self::build_at(env, size, CELL_CENTRES)
    }

    /// Build the lattice with node `(i, j)` at `((i + offset.0) size, (j + offset.1)
    /// size)` (offsets in cells, in `[0, 1]`; every such node within the workspace), by
    /// stamping each obstacle's footprint: work proportional to the obstacles times their
    /// footprints, never to every cell times every obstacle.
    ///
    /// # Errors
    /// [`Error::ResourceLimit`] when the lattice would need more than 4 GiB.
    pub fn build_at(env: &Environment, size: f64, offset: (f64, f64)) -> Result<Self> {
        if offset == CELL_CENTRES {
            Self::build_with(env, size, Centres)
        } else {
            Self::build_with(env, size, offset)
        }
    }

    /// [`EnvGrid::build_at`], compiled per kind of offset.
    fn build_with(env: &Environment, size: f64, node_offset: impl NodeOffset) -> Result<Self> {
        let offset = node_offset.get();
        let (fx, fy) = offset;
        let nx = node_count(env.width(), size, fx);
        let ny = node_count(env.height(), size, fy);
        let bytes = nx as f64 * ny as f64 * BYTES_PER_NODE;
        if bytes > MAX_GRID_BYTES || (nx as f64 * ny as f64) >= f64::from(u32::MAX) {
            return Err(Error::ResourceLimit {
                field: "grid_size".into(),
                value: format!("{size}"),
                needed: format!("a {nx} x {ny} grid ({:.1} GiB)", bytes / 1024f64.powi(3)),
                limit: format!("{:.0} GiB", MAX_GRID_BYTES / 1024f64.powi(3)),
            });
        }
        let mut mask = vec![0u16; nx * ny];
        let c = env.clearance();
        for o in env.obstacles() {
            stamp_obstacle(
                &mut mask,
                (nx, ny),
                size,
                node_offset,
                o,
                c,
                (env.width(), env.height()),
            );
        }
        Ok(Self {
            // every move was judged exactly above: no rule on top removes clear moves
            lattice: Lattice::from_masks(nx, ny, mask, false),
            size,
            offset,
        })
    }

    /// The grid in `slot`, built there first (at `size` and `offset`, see
    /// [`EnvGrid::build_at`]) when the planner was not prepared; a build error becomes an
    /// `Invalid` leg.
    pub(crate) fn ensure<'a>(
        slot: &'a mut Option<EnvGrid>,
        env: &Environment,
        size: f64,
        offset: (f64, f64),
    ) -> std::result::Result<&'a EnvGrid, LegPlan> {
        if slot.is_none() {
            let built = Self::build_at(env, size, offset).map_err(|e| {
                LegPlan::without_path(PlanStatus::Invalid, e.to_string(), PlanStats::default())
            })?;
            *slot = Some(built);
        }
        slot.as_ref().ok_or_else(|| {
            LegPlan::without_path(
                PlanStatus::Invalid,
                "grid not prepared",
                PlanStats::default(),
            )
        })
    }

    /// The lattice.
    #[must_use]
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// Position of node `n`.
    #[must_use]
    pub fn position(&self, n: u32) -> Point {
        let n = n as usize;
        Point::new(
            node_coord(n % self.lattice.nx, self.size, self.offset.0),
            node_coord(n / self.lattice.nx, self.size, self.offset.1),
        )
    }

    /// The start's and the goal's connectors (see `connectors`), or a `Failed` leg
    /// naming the vertex that reaches no free node.
    pub(crate) fn endpoints(
        &self,
        env: &Environment,
        start: Point,
        goal: Point,
        stats: &mut PlanStats,
    ) -> std::result::Result<(Ends, Ends), LegPlan> {
        self.endpoints_reusing(env, start, goal, stats, &mut None)
    }

    /// [`EnvGrid::endpoints`] that takes the start's list from `last` when `last` holds
    /// the previous leg's goal and it is this leg's start (consecutive legs share a
    /// vertex), and leaves this leg's goal list there for the next leg. `last` must be
    /// cleared whenever the grid or the environment changes.
    pub(crate) fn endpoints_reusing(
        &self,
        env: &Environment,
        start: Point,
        goal: Point,
        stats: &mut PlanStats,
        last: &mut Option<(Point, Ends)>,
    ) -> std::result::Result<(Ends, Ends), LegPlan> {
        let sources = match last.take() {
            Some((v, list)) if v == start => list,
            _ => self.connectors(env, start, stats),
        };
        let goals = self.connectors(env, goal, stats);
        *last = Some((goal, goals.clone()));
        for (list, v) in [(&sources, start), (&goals, goal)] {
            if list.is_empty() {
                return Err(LegPlan::without_path(
                    PlanStatus::Failed,
                    format!(
                        "no free node of the {} mm grid is reachable by a clear segment from vertex ({}, {})",
                        self.size, v.x, v.y
                    ),
                    *stats,
                ));
            }
        }
        Ok((sources, goals))
    }

    /// The cell whose 4 x 4 block of nodes (from one below to two above) holds the
    /// candidates for `v`'s connectors.
    fn window_of(&self, v: Point) -> (i64, i64) {
        (
            (v.x / self.size - self.offset.0).floor() as i64,
            (v.y / self.size - self.offset.1).floor() as i64,
        )
    }

    /// Whether the connector windows of `a` and `b` overlap: a node could join both, so
    /// the two points are near enough to be joined by a connector of their own (a leg
    /// that starts mid-way, a short design leg). Only then do the grid planners try the
    /// straight segment between them; far apart, a leg stays on the lattice.
    pub(crate) fn windows_meet(&self, a: Point, b: Point) -> bool {
        let (ai, aj) = self.window_of(a);
        let (bi, bj) = self.window_of(b);
        (ai - bi).abs() <= 3 && (aj - bj).abs() <= 3
    }

    /// Free nodes near `v` that `v` reaches by a clear segment, with that segment's length.
    pub(super) fn connectors(
        &self,
        env: &Environment,
        v: Point,
        stats: &mut PlanStats,
    ) -> Vec<(u32, f64)> {
        let (nx, ny) = (self.lattice.nx as i64, self.lattice.ny as i64);
        let (ci, cj) = self.window_of(v);
        let mut out = Vec::with_capacity(16);
        for j in (cj - 1)..=(cj + 2) {
            for i in (ci - 1)..=(ci + 2) {
                if i < 0 || j < 0 || i >= nx || j >= ny {
                    continue;
                }
                let n = (j * nx + i) as u32;
                if self.lattice.blocked(n as usize) {
                    continue;
                }
                let p = self.position(n);
                stats.collision_checks += 1;
                if env.segment_clear(v, p) {
                    out.push((n, v.dist(p)));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Polygon;

    /// Every node and move of a built lattice agrees with the environment's exact
    /// queries: a node is free exactly when its centre is clear, and a move is usable
    /// exactly when both nodes are free and the segment between them is clear (a
    /// diagonal past a blocked orthogonal neighbour included: no corner rule), at cell
    /// centres and at other node offsets (PythonRobotics' 0 among them).
    #[test]
    fn lattice_agrees_with_the_environment() {
        let mut rng = crate::fixtures::XorShift(0x2545_F491_4F6C_DD1Du64);
        let mut u = move || rng.unit();
        for case in 0..60 {
            let (w, h) = (200.0 + 100.0 * u(), 150.0 + 100.0 * u());
            let mut obs: Vec<Obstacle> = (0..(1 + case % 12))
                .map(|_| Obstacle::Circle {
                    center: Point::new(u() * (w + 40.0) - 20.0, u() * (h + 40.0) - 20.0),
                    radius: if u() < 0.5 { 0.0 } else { u() * 25.0 },
                })
                .collect();
            if case % 3 == 0 {
                let (x, y) = (u() * w, u() * h);
                obs.push(Obstacle::Polygon(Polygon::new(vec![
                    Point::new(x, y),
                    Point::new(x + 30.0, y + 5.0),
                    Point::new(x + 10.0, y + 25.0),
                ])));
            }
            let c = [0.0, 4.0, 10.0, 20.0][case % 4];
            let env = Environment::new(w, h, c, obs).unwrap();
            let size = [12.0, 5.0, 7.7, 3.0][(case / 4) % 4];
            let offset = match case % 5 {
                0 | 1 => CELL_CENTRES,
                2 => (0.0, 0.0),
                3 => (1.0, 0.25),
                _ => (u(), u()),
            };
            let grid = EnvGrid::build_at(&env, size, offset).unwrap();
            let l = &grid.lattice;
            let (nx, ny) = (l.nx as i64, l.ny as i64);
            let free = |i: i64, j: i64| {
                i >= 0 && j >= 0 && i < nx && j < ny && !l.blocked((j * nx + i) as usize)
            };
            for j in 0..ny {
                for i in 0..nx {
                    let n = (j * nx + i) as u32;
                    let p = grid.position(n);
                    assert_eq!(
                        free(i, j),
                        env.point_clear(p),
                        "case {case} node ({i}, {j})"
                    );
                    let mut usable = [false; 8];
                    l.moves(n as usize, size, |v, _| {
                        let (vi, vj) = ((v % l.nx) as i64, (v / l.nx) as i64);
                        let d = DIRS.iter().position(|&dd| dd == (vi - i, vj - j)).unwrap();
                        usable[d] = true;
                    });
                    for (d, &(dx, dy)) in DIRS.iter().enumerate() {
                        let (vi, vj) = (i + dx, j + dy);
                        let want = free(i, j)
                            && free(vi, vj)
                            && env.segment_clear(p, grid.position((vj * nx + vi) as u32));
                        assert_eq!(usable[d], want, "case {case} move ({i}, {j}) dir {d}");
                    }
                }
            }
        }
    }

    /// Nodes sit at `(i + offset) g`, every one of them within the workspace and none
    /// missing; offset 0 gives PythonRobotics' nodes `i * resolution` (67 per row at
    /// 12 mm on 800 mm, 0 to 792), the default the cell centres (6 to 798); the default
    /// build is the one at [`CELL_CENTRES`].
    #[test]
    fn nodes_sit_at_the_offset() {
        let env = Environment::new(800.0, 530.0, 20.0, vec![]).unwrap();
        for (size, offset) in [
            (12.0, (0.0, 0.0)),
            (12.0, CELL_CENTRES),
            (10.0, (0.0, 1.0)),
            (7.3, (0.3, 0.9)),
        ] {
            let g = EnvGrid::build_at(&env, size, offset).unwrap();
            let (nx, ny) = (g.lattice.nx, g.lattice.ny);
            for (n, k, f, w) in [(nx, 1, offset.0, 800.0), (ny, nx, offset.1, 530.0)] {
                let first = g.position(0);
                let last = g.position(((n - 1) * k) as u32);
                let (a, b) = if k == 1 {
                    (first.x, last.x)
                } else {
                    (first.y, last.y)
                };
                assert_eq!(a, f * size);
                assert_eq!(b, (n as f64 - 1.0 + f) * size);
                assert!(
                    b <= w && b + size > w,
                    "{size} {offset:?}: last node {b} of {w}"
                );
            }
        }
        let pr = EnvGrid::build_at(&env, 12.0, (0.0, 0.0)).unwrap();
        assert_eq!((pr.lattice.nx, pr.position(66).x), (67, 792.0));
        let d = EnvGrid::build(&env, 12.0).unwrap();
        let c = EnvGrid::build_at(&env, 12.0, CELL_CENTRES).unwrap();
        assert_eq!(d.lattice.mask, c.lattice.mask);
        assert_eq!(d.position(66), c.position(66));
        assert_eq!(d.position(0), Point::new(6.0, 6.0));
    }
}
