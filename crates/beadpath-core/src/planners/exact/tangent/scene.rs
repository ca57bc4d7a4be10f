//! The prepared scene: the planner's view of one environment (its discs, their bucket
//! grid, the shared bin tables and the identity of the environment it was built from), and the ring-by-ring
//! visit of the discs around a source that feeds the tangent lists.

use super::coverage::{next_bit, turned, BinTables, Coverage, Walls, BINS};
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
    /// The disc's centre and wrap radius (read with the visit's cell, not again from
    /// the scene's disc list).
    pub(super) center: Point,
    pub(super) radius: f64,
}

/// The planner's view of one environment.
#[derive(Clone, Debug)]
pub(super) struct Scene {
    pub(super) discs: Vec<Disc>,
    pub(super) grid: DiscGrid,
    pub(super) max_wrap: f64,
    /// The largest wrap or blocking radius of any disc: a disc whose tangent, or
    /// whose block, meets a ray from a source's centre has its centre within this
    /// and the source's radius of the ray.
    pub(super) max_reach: f64,
    /// Visit only the cells of a ring that the wanted bins can meet
    /// ([`Scene::ring_spans`]); `false` visits whole rings (the tests' reference).
    pub(super) sectors: bool,
    pub(super) width: f64,
    pub(super) height: f64,
    pub(super) walls: &'static Walls,
    /// The direction bins of this scene ([`BinTables::for_site`]).
    pub(super) bins: &'static BinTables,
    /// [`Environment::id`] of the environment it was built from.
    pub(super) env_id: u64,
    /// How many obstacles that environment had.
    pub(super) obstacles: usize,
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
                for disc in g.items(i, j) {
                    let k = disc.disc;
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
        let mut discs = Vec::with_capacity(env.obstacles().len());
        for (k, o) in env.obstacles().iter().enumerate() {
            push_discs(&mut discs, o, k as u32, env.clearance(), min_radius);
        }
        let max_wrap = discs
            .iter()
            .filter(|d| d.wraps)
            .map(|d| d.radius)
            .fold(0.0, f64::max);
        let max_reach = discs
            .iter()
            .map(|d| {
                if d.wraps {
                    d.radius.max(d.block)
                } else {
                    d.block
                }
            })
            .fold(0.0, f64::max);
        let grid = DiscGrid::build(env.width(), env.height(), &discs);
        let rho = discs
            .iter()
            .filter(|d| d.wraps && d.radius > 0.0)
            .map(|d| d.radius)
            .fold(f64::INFINITY, f64::min);
        let bins = BinTables::for_site(
            env.width().hypot(env.height()),
            rho.min(env.clearance().max(1e-9)),
        );
        Self {
            discs,
            grid,
            max_wrap,
            max_reach,
            sectors: true,
            width: env.width(),
            height: env.height(),
            walls: &bins.walls,
            bins,
            env_id: env.id(),
            obstacles: env.obstacles().len(),
        }
    }

    /// Make this the scene of `env`, the environment it was built from with one more
    /// obstacle after the others (a circle or a polygon), whose discs are added
    /// (bucketed at the end of their cells, as a build would). Returns what changed,
    /// with the rings by which the new discs' radius adds to the reach of a list's
    /// visited square: a list built before rests on every unvisited disc having its
    /// centre outside that square and a wrap radius of at most [`Scene::max_wrap`],
    /// so a larger disc counts as inside the square when it lies within that many more
    /// rings ([`ListCache::note_added`]). `None`, with the scene unchanged, when the
    /// change is not that: then build again.
    ///
    /// [`ListCache::note_added`]: super::lists::ListCache::note_added
    pub(super) fn add_last(&mut self, env: &Environment, min_radius: f64) -> Option<Changed> {
        if env.obstacles().len() != self.obstacles + 1
            || env.width() != self.width
            || env.height() != self.height
        {
            return None;
        }
        let o = env.obstacles().last()?;
        let obstacle = u32::try_from(self.obstacles).ok()?;
        let first = self.discs.len();
        let mut added = Vec::new();
        push_discs(&mut added, o, obstacle, env.clearance(), min_radius);
        u32::try_from(first + added.len()).ok()?;
        let widest = added
            .iter()
            .filter(|d| d.wraps)
            .map(|d| d.radius)
            .fold(0.0, f64::max);
        let extra = if widest > self.max_wrap {
            ((widest - self.max_wrap) / self.grid.size).ceil() as usize
        } else {
            0
        };
        self.max_wrap = self.max_wrap.max(widest);
        for (i, disc) in added.into_iter().enumerate() {
            // a centre outside the cells is clamped into a border cell, whose ring is
            // never farther from a source than the centre's own: the lists' test still
            // holds, and the rings visited from now on are visited whole
            self.grid.outside |= !self.grid.holds(disc.center);
            let reach = if disc.wraps {
                disc.radius.max(disc.block)
            } else {
                disc.block
            };
            self.max_reach = self.max_reach.max(reach);
            self.grid.insert((first + i) as u32, &disc);
            self.discs.push(disc);
        }
        self.obstacles += 1;
        self.env_id = env.id();
        Some(Changed {
            discs: (first as u32..self.discs.len() as u32).collect(),
            extra,
            zone: Zone::of(o, env.clearance()),
        })
    }

    /// Make this the scene of `env`, the environment it was built from without its
    /// obstacle `index` (`gone`, the later ones moved down by one): the obstacle's
    /// discs leave the bucket grid and stay in the disc list as discs that neither wrap
    /// nor block (so the other discs keep their indices). Returns what changed; `None`,
    /// with the scene unchanged, when the change is not that.
    pub(super) fn remove(
        &mut self,
        env: &Environment,
        index: usize,
        gone: &Obstacle,
    ) -> Option<Changed> {
        if env.obstacles().len() + 1 != self.obstacles
            || index >= self.obstacles
            || env.width() != self.width
            || env.height() != self.height
        {
            return None;
        }
        let index = u32::try_from(index).ok()?;
        let mine: Vec<u32> = (0..self.discs.len() as u32)
            .filter(|&k| self.discs[k as usize].obstacle == index)
            .collect();
        for &k in &mine {
            let disc = &mut self.discs[k as usize];
            if !self.grid.remove(k, disc.center) {
                return None; // not reached: every disc of the scene is bucketed
            }
            *disc = Disc {
                center: disc.center,
                radius: 0.0,
                block: 0.0,
                obstacle: u32::MAX,
                wraps: false,
            };
        }
        for disc in &mut self.discs {
            if disc.obstacle != u32::MAX && disc.obstacle > index {
                disc.obstacle -= 1;
            }
        }
        self.obstacles -= 1;
        self.env_id = env.id();
        Some(Changed {
            discs: mine,
            extra: 0,
            zone: Zone::of(gone, env.clearance()),
        })
    }

    /// Visit ring `r` of the bucket grid around the cell of `center` (the cells at
    /// Chebyshev distance `r` from it): every blocking disc met blocks `cov`, every
    /// wrap disc met is added to `cands`. `s` is the source's signed radius.
    ///
    /// Only the cells that can matter to the direction bins of `wanted` are visited
    /// (see [`Scene::ring_spans`]): a disc whose tangent from the source leaves in a
    /// bin, or that blocks a ray of it, has its centre within `|s| + max_reach` of a
    /// ray from `center` in that bin; the discs of the other cells could only add
    /// tangents, or blocks, in the other bins.
    #[inline]
    pub(super) fn visit_ring(
        &self,
        (center, s): (Point, f64),
        r: usize,
        wanted: &[u64; BINS / 64],
        cov: &mut Coverage,
        cands: &mut Vec<Cand>,
        spans: &mut Vec<(u8, i64, i64)>,
    ) {
        let g = &self.grid;
        let (ci, cj) = g.cell(center);
        let mut visit = |i: i64, j: i64| {
            if i < 0 || j < 0 || i >= g.nx as i64 || j >= g.ny as i64 {
                return;
            }
            for disc in g.items(i as usize, j as usize) {
                let k = disc.disc;
                let v = disc.center - center;
                let d = v.norm();
                if !(d > 0.0 && d.is_finite()) {
                    continue; // no tangent to a disc of the same centre; it blocks nothing
                }
                let inv_d = 1.0 / d;
                let vh = v * inv_d;
                if disc.wraps {
                    cands.push(Cand {
                        disc: k,
                        vh,
                        d,
                        inv_d,
                        center: disc.center,
                        radius: disc.radius,
                    });
                }
                if disc.block > 0.0 {
                    let lo = ((-disc.block - s) * inv_d).max(-1.0);
                    let hi = ((disc.block - s) * inv_d).min(1.0);
                    if lo < hi {
                        cov.block_dirs(turned(vh, hi), turned(vh, lo), d, k);
                    }
                }
            }
        };
        let (r_i, ci_i, cj_i) = (r as i64, ci as i64, cj as i64);
        if !self.ring_spans((center, s.abs()), r, wanted, spans) {
            for j in (cj_i - r_i)..=(cj_i + r_i) {
                let edge_row = j == cj_i - r_i || j == cj_i + r_i;
                let step = if edge_row || r == 0 { 1 } else { 2 * r_i };
                let mut i = ci_i - r_i;
                while i <= ci_i + r_i {
                    visit(i, j);
                    i += step;
                }
            }
            return;
        }
        for &(side, lo, hi) in spans.iter() {
            for k in lo..=hi {
                match side {
                    0 => visit(k, cj_i + r_i),
                    1 => visit(k, cj_i - r_i),
                    2 => visit(ci_i + r_i, k),
                    _ => visit(ci_i - r_i, k),
                }
            }
        }
    }

    /// Whether ring `r` around the cell of `center` can be visited by the cells of some
    /// bins only ([`Scene::ring_spans`]), for a source of radius `reach`: not when the
    /// scene's rings are visited whole, when some centre lies outside the grid, on the
    /// two nearest rings, or when a side's band starts within the reach.
    pub(super) fn ring_by_spans(&self, (center, reach): (Point, f64), r: usize) -> bool {
        let g = &self.grid;
        if !self.sectors || g.outside || r < 2 {
            return false;
        }
        let m = self.span_margin(reach);
        let (ci, cj) = g.cell(center);
        let (r, ci, cj) = (r as f64, ci as f64, cj as f64);
        let sz = g.size;
        // the near edge of each side's band, along its outward normal
        [
            (cj + r) * sz - center.y,
            center.y - (cj - r + 1.0) * sz,
            (ci + r) * sz - center.x,
            center.x - (ci - r + 1.0) * sz,
        ]
        .iter()
        .all(|&a| a - m > 0.0)
    }

    /// How far from a ray of a wanted bin a disc's centre may lie and still matter to
    /// it ([`Scene::ring_spans`]): the source's radius `reach` plus
    /// [`Scene::max_reach`], rounded up.
    fn span_margin(&self, reach: f64) -> f64 {
        (reach + self.max_reach) * (1.0 + 1e-9) + 1e-6
    }

    /// The cells of ring `r` around the cell of `center` that a ray from `center` in
    /// a bin of `wanted` comes within `reach` (the source's radius) plus
    /// [`Scene::max_reach`] of, as merged runs `(side, first, last)` in `spans`: side
    /// 0 is the top row and 1 the bottom row (columns `first..=last`, corners
    /// included), 2 the right column and 3 the left column (rows, corners
    /// excluded). Each side is a band at distance `[a, b]` from `center` along its
    /// outward normal; a wedge of directions (a run of wanted bins) meets the band
    /// dilated by the reach in the tangential range of its two edge rays, which a
    /// cell meets when its own range dilated by the reach does. `false` when the
    /// whole ring must be visited: every bin wanted, a ring so near that a band
    /// starts within the reach, or discs outside the grid (the clamped cells at its
    /// border then hold centres beyond their own extent).
    pub(super) fn ring_spans(
        &self,
        (center, reach): (Point, f64),
        r: usize,
        wanted: &[u64; BINS / 64],
        spans: &mut Vec<(u8, i64, i64)>,
    ) -> bool {
        spans.clear();
        let g = &self.grid;
        let (n, words) = (self.bins.n, self.bins.words());
        if wanted[..words].iter().all(|&w| w == u64::MAX) || !self.ring_by_spans((center, reach), r)
        {
            return false;
        }
        let m = self.span_margin(reach);
        let (ci, cj) = g.cell(center);
        let (r_i, ci, cj) = (r as i64, ci as i64, cj as i64);
        let sz = g.size;
        // per side: (band from, band to) along the normal; the tangential offset of
        // the cell index origin; the first and last cell index of the side
        let sides: [(f64, f64, f64, i64, i64); 4] = [
            (
                (cj + r_i) as f64 * sz - center.y,
                (cj + r_i + 1) as f64 * sz - center.y,
                center.x,
                ci - r_i,
                ci + r_i,
            ),
            (
                center.y - (cj - r_i + 1) as f64 * sz,
                center.y - (cj - r_i) as f64 * sz,
                center.x,
                ci - r_i,
                ci + r_i,
            ),
            (
                (ci + r_i) as f64 * sz - center.x,
                (ci + r_i + 1) as f64 * sz - center.x,
                center.y,
                cj - r_i + 1,
                cj + r_i - 1,
            ),
            (
                center.x - (ci - r_i + 1) as f64 * sz,
                center.x - (ci - r_i) as f64 * sz,
                center.y,
                cj - r_i + 1,
                cj + r_i - 1,
            ),
        ];
        // one run within one word (a list built by words): its one wedge gives at most
        // one span a side, which the merge below would leave as they are
        if let Some((b, len)) = one_run(&wanted[..words]) {
            if len <= n / 8 {
                self.wedge_spans(m, (b, len), &sides, spans);
                return true;
            }
        }
        // runs of wanted bins, at most a quarter turn of pseudo-angle each (well under
        // a half turn), so that a wedge lies in a half-plane; found word by word from a
        // bin not wanted, once around
        let unwanted = wanted.map(|w| !w);
        let (wanted, unwanted) = (&wanted[..words], &unwanted[..words]);
        let Some(start) = next_bit(unwanted, 0, true) else {
            return false;
        };
        let mut k = 0usize;
        while k < n {
            let p = self.bins.wrap(start + k);
            let Some(b) = next_bit(wanted, p, true) else {
                break;
            };
            k += self.bins.wrap(b + n - p);
            if k >= n {
                break;
            }
            let end = next_bit(unwanted, b, true).unwrap_or(start);
            let run = self.bins.wrap(end + n - b);
            k += run;
            for piece in (0..run).step_by(n / 8) {
                let len = (run - piece).min(n / 8);
                self.wedge_spans(m, (self.bins.wrap(b + piece), len), &sides, spans);
            }
        }
        merge_spans(
            spans,
            [ci - r_i, ci - r_i, cj - r_i + 1, cj - r_i + 1],
            2 * r + 1,
        );
        true
    }

    /// The cells of the four sides of a ring (`sides`: per side the band along its
    /// outward normal, the tangential offset of the cell origin, the first and last
    /// cell) that the wedge of bins `b..b + len` dilated by `m` meets, added to
    /// `spans` (see [`Scene::ring_spans`]).
    fn wedge_spans(
        &self,
        m: f64,
        (b, len): (usize, usize),
        sides: &[(f64, f64, f64, i64, i64); 4],
        spans: &mut Vec<(u8, i64, i64)>,
    ) {
        let sz = self.grid.size;
        // the directions of pseudo-angle `b * width - 1e-9` and `(b + len) * width +
        // 1e-9` (circularly)
        let u0 = self.bins.wedge_from[b];
        let u1 = self.bins.wedge_to[self.bins.wrap(b + len)];
        for (side, &(a, bb, off, first, last)) in sides.iter().enumerate() {
            if first > last {
                continue;
            }
            // the directions in the side's frame: (normal, tangential)
            let local = |u: Point| match side {
                0 => (u.y, u.x),
                1 => (-u.y, u.x),
                2 => (u.x, u.y),
                _ => (-u.x, u.y),
            };
            let (e0, e1) = (local(u0), local(u1));
            if e0.0 <= 0.0 && e1.0 <= 0.0 {
                continue; // the wedge points away from the band
            }
            let (na, nb) = (a - m, bb + m);
            let (mut tmin, mut tmax) = (f64::INFINITY, f64::NEG_INFINITY);
            for (n, t) in [e0, e1] {
                if n > 0.0 {
                    for x in [na * t / n, nb * t / n] {
                        tmin = tmin.min(x);
                        tmax = tmax.max(x);
                    }
                } else if t > 0.0 {
                    tmax = f64::INFINITY;
                } else {
                    tmin = f64::NEG_INFINITY;
                }
            }
            let lo = ((tmin + off - m) / sz - 1.0).floor();
            let hi = ((tmax + off + m) / sz).floor();
            let lo = if lo.is_nan() {
                first
            } else {
                lo.max(first as f64) as i64
            };
            let hi = if hi.is_nan() {
                last
            } else {
                hi.min(last as f64) as i64
            };
            if lo <= hi {
                spans.push((side as u8, lo, hi));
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
    #[inline]
    pub(super) fn exit_bound(&self, rooms: &[f64; 4], b: usize) -> f64 {
        // only the two sides the bin's quadrant approaches: the other two times are
        // infinite (`coverage::APPROACHED`)
        let [s0, s1] = self.bins.word_sides(b / 64);
        let inv = &self.bins.inv;
        exit_of(rooms[s0] * inv[s0][b], rooms[s1] * inv[s1][b])
    }

    /// True when no bin of word `w` can close before the exit bounds of the square whose
    /// sides are `rooms` away (all positive) with distances of at least `least`: every
    /// exit bound of the word is at most the larger room of its two sides times
    /// [`BinTables::word_inv`] (the products and the least over the two sides round
    /// monotonically), so none exceeds a distance `least` or more.
    ///
    /// [`BinTables::word_inv`]: super::coverage::BinTables::word_inv
    #[inline]
    pub(super) fn closes_none(&self, rooms: &[f64; 4], w: usize, least: f64) -> bool {
        let [s0, s1] = self.bins.word_sides(w);
        let far = if rooms[s0] < rooms[s1] {
            rooms[s1]
        } else {
            rooms[s0]
        };
        least >= far * self.bins.word_inv[w]
    }

    /// The bins of word `w` of `open` that the coverage `dist` closes before the
    /// exit bound of the square whose sides are `rooms` away (all positive): bit `j`
    /// when `dist[w * 64 + j] < self.exit_bound(rooms, w * 64 + j)` (`dist` is never
    /// negative: a coverage's distances are positive).
    #[inline]
    pub(super) fn closed_in_word(
        &self,
        rooms: &[f64; 4],
        dist: &[f64],
        w: usize,
        open: u64,
    ) -> u64 {
        let [s0, s1] = self.bins.word_sides(w);
        let (r0, r1) = (rooms[s0], rooms[s1]);
        let range = w * 64..w * 64 + 64;
        let (i0, i1) = (
            &self.bins.inv[s0][range.clone()],
            &self.bins.inv[s1][range.clone()],
        );
        let dist = &dist[range];
        let mut closed = 0u64;
        if open.count_ones() > 16 {
            // many open: every bin of the word, without branches (a loop the compiler
            // vectorises: one byte per bin, then eight bytes to eight bits at a time)
            let mut flags = [0u8; 64];
            for (j, f) in flags.iter_mut().enumerate() {
                *f = u8::from(dist[j] < exit_unclamped(r0 * i0[j], r1 * i1[j]));
            }
            for (c, bytes) in flags.chunks_exact(8).enumerate() {
                let x = u64::from_le_bytes(bytes.try_into().unwrap_or_default());
                // byte i (0 or 1) to bit i: the product gathers the bytes' low bits in
                // its top byte
                closed |= (x.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * c);
            }
            closed &= open;
        } else {
            let mut bits = open;
            while bits != 0 {
                let j = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                closed |= u64::from(dist[j] < exit_unclamped(r0 * i0[j], r1 * i1[j])) << j;
            }
        }
        closed
    }
}

/// The bins of `wanted` as `(first, len)` when they are one run within one word (and
/// not the whole word set), else `None`.
fn one_run(wanted: &[u64]) -> Option<(usize, usize)> {
    let mut found = None;
    for (w, &m) in wanted.iter().enumerate() {
        if m == 0 {
            continue;
        }
        if found.is_some() {
            return None;
        }
        let x = m >> m.trailing_zeros();
        if x & x.wrapping_add(1) != 0 {
            return None; // two runs in the word
        }
        found = Some((
            w * 64 + m.trailing_zeros() as usize,
            m.count_ones() as usize,
        ));
    }
    found
}

/// The exit bound of a bin from its two times to the sides it approaches, rounded
/// down ([`Scene::exit_bound`]).
#[inline]
fn exit_of(t0: f64, t1: f64) -> f64 {
    let d = exit_unclamped(t0, t1);
    if d > 0.0 {
        d
    } else {
        0.0
    }
}

/// [`exit_of`] before it is clamped at 0: a distance (never negative) lies below the
/// one exactly when it lies below the other, so the test that closes bins skips the
/// clamp.
#[inline]
fn exit_unclamped(t0: f64, t1: f64) -> f64 {
    // plain comparisons, not `f64::min`/`max` (whose NaN rule costs branches and
    // keeps the bins' loop from vectorising): every product here is positive or
    // infinite (rooms > 0, the tables' entries positive or infinite), never NaN
    let d = if t0 < t1 { t0 } else { t1 };
    d * (1.0 - 1e-12) - 1e-9
}

/// The runs of `spans` (`(side, first, last)`, each within its side's cells `first_of[side]
/// ..first_of[side] + cells`) merged into the maximal runs of the cells they cover, by
/// side and first cell. A ring of at most 64 cells a side marks each side's cells in a
/// word and reads the runs back (no sort); a larger one sorts and merges. Both give the
/// one union of the runs, so the same spans in the same order.
fn merge_spans(spans: &mut Vec<(u8, i64, i64)>, first_of: [i64; 4], cells: usize) {
    if cells <= 64 {
        let mut marks = [0u64; 4];
        for &(side, lo, hi) in spans.iter() {
            let base = first_of[usize::from(side)];
            let (a, b) = ((lo - base) as u32, (hi - base) as u32);
            marks[usize::from(side)] |= (u64::MAX >> (63 - b)) & (u64::MAX << a);
        }
        spans.clear();
        for (side, (mut m, base)) in marks.into_iter().zip(first_of).enumerate() {
            while m != 0 {
                let a = m.trailing_zeros();
                let len = (!(m >> a)).trailing_zeros();
                spans.push((
                    side as u8,
                    base + i64::from(a),
                    base + i64::from(a + len) - 1,
                ));
                // clear the lowest run: adding its lowest bit carries through it
                m &= m.wrapping_add(m & m.wrapping_neg());
            }
        }
        return;
    }
    // by side and first cell (the merge below does not depend on the order of runs
    // that start at the same cell); one integer key: a grid has at most 512 cells a
    // side, so `lo` is within `2^31` of 0
    spans.sort_unstable_by_key(|&(side, lo, _)| (u64::from(side) << 32) + (lo + (1 << 31)) as u64);
    let mut w = 0;
    for q in 0..spans.len() {
        if w > 0 && spans[w - 1].0 == spans[q].0 && spans[q].1 <= spans[w - 1].2 + 1 {
            spans[w - 1].2 = spans[w - 1].2.max(spans[q].2);
        } else {
            spans[w] = spans[q];
            w += 1;
        }
    }
    spans.truncate(w);
}

/// The discs of obstacle `o` (index `obstacle`, clearance `c`), pushed onto `discs`:
/// an inflated circle's wrap disc, or a polygon's corner discs (wrapped at convex
/// corners) and the blocking discs along its edges.
fn push_discs(discs: &mut Vec<Disc>, o: &Obstacle, obstacle: u32, c: f64, min_radius: f64) {
    let shrink = |r: f64| (r * (1.0 - REL_SHRINK) - ABS_SHRINK).max(0.0);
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

/// What an obstacle added to a scene, or taken from it, changed: its scene discs, the
/// rings its radius adds to a list's visited square ([`Scene::add_last`]), and the
/// zone that holds every point within the clearance of it.
#[derive(Clone, Debug)]
pub(super) struct Changed {
    pub(super) discs: Vec<u32>,
    pub(super) extra: usize,
    pub(super) zone: Zone,
}

/// A region that holds every point within the clearance of one obstacle, with a margin
/// far above the rounding of the distances and far below any length.
#[derive(Clone, Copy, Debug)]
pub(super) enum Zone {
    /// The points within `reach` of `center` (an inflated circle).
    Disc { center: Point, reach: f64 },
    /// The points of the box (a polygon's box grown by the clearance).
    Box { lo: Point, hi: Point },
}

impl Zone {
    fn of(o: &Obstacle, c: f64) -> Self {
        let margin = |r: f64| 1e-6 * (1.0 + r);
        match o {
            Obstacle::Circle { center, radius } => {
                let r = wrap_radius(radius + c);
                Self::Disc {
                    center: *center,
                    reach: r + margin(r),
                }
            }
            Obstacle::Polygon(_) => {
                let (lo, hi) = o.bbox();
                let m = c + margin(c + (hi - lo).norm());
                Self::Box {
                    lo: lo - Point::new(m, m),
                    hi: hi + Point::new(m, m),
                }
            }
        }
    }

    /// The least distance from `p` to the zone (0 inside).
    pub(super) fn dist_point(&self, p: Point) -> f64 {
        match *self {
            Self::Disc { center, reach } => (p.dist(center) - reach).max(0.0),
            Self::Box { lo, hi } => {
                let dx = (lo.x - p.x).max(p.x - hi.x).max(0.0);
                let dy = (lo.y - p.y).max(p.y - hi.y).max(0.0);
                dx.hypot(dy)
            }
        }
    }

    /// True when the box `(lo, hi)` (its sides may be infinite) may meet the zone.
    pub(super) fn meets_box(&self, lo: Point, hi: Point) -> bool {
        match *self {
            Self::Disc { center, reach } => {
                let dx = (lo.x - center.x).max(center.x - hi.x).max(0.0);
                let dy = (lo.y - center.y).max(center.y - hi.y).max(0.0);
                dx.hypot(dy).partial_cmp(&reach) != Some(std::cmp::Ordering::Greater)
            }
            Self::Box { lo: a, hi: b } => !(a.x > hi.x || b.x < lo.x || a.y > hi.y || b.y < lo.y),
        }
    }

    /// True when the segment `a`-`b` may meet the zone (never false when it does).
    pub(super) fn meets(&self, a: Point, b: Point) -> bool {
        match *self {
            Self::Disc { center, reach } => {
                crate::geometry::Segment::new(a, b).dist_point(center) <= reach
            }
            Self::Box { lo, hi } => {
                // clip the segment's parameter range to the box's slabs
                let (mut t0, mut t1) = (0.0f64, 1.0f64);
                for (p, d, l, h) in [(a.x, b.x - a.x, lo.x, hi.x), (a.y, b.y - a.y, lo.y, hi.y)] {
                    if d == 0.0 {
                        if p < l || p > h {
                            return false;
                        }
                    } else {
                        let (u, v) = ((l - p) / d, (h - p) / d);
                        let (u, v) = if u <= v { (u, v) } else { (v, u) };
                        t0 = t0.max(u);
                        t1 = t1.min(v);
                        if t0 > t1 {
                            return false;
                        }
                    }
                }
                true
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{random_scene, SplitMix64 as Rng};

    /// The exit bound as the least over the four sides (the form before the two
    /// approached sides, `coverage::APPROACHED`).
    fn exit_bound_of_four(scene: &Scene, rooms: &[f64; 4], b: usize) -> f64 {
        let inv = &scene.bins.inv;
        let d = (0..4)
            .map(|s| rooms[s] * inv[s][b])
            .fold(f64::INFINITY, f64::min);
        (d * (1.0 - 1e-12) - 1e-9).max(0.0)
    }

    #[test]
    fn spans_merged_in_words_are_those_sorted_and_merged() {
        // random runs on the four sides of rings of 1 to 64 cells a side: the runs read
        // back from the words are the sorted merge's, in its order
        let mut rng = crate::fixtures::SplitMix64(47);
        let mut merged = 0;
        for i in 0..3000 {
            let cells = 1 + (rng.unit() * 64.0) as usize;
            let first_of = [0, 1, 2, 3].map(|_| (rng.unit() * 200.0) as i64 - 100);
            let mut spans = Vec::new();
            for _ in 0..(rng.unit() * 40.0) as usize {
                let side = (rng.unit() * 4.0) as u8;
                let a = (rng.unit() * cells as f64) as i64;
                let b = a + (rng.unit() * (cells as i64 - a) as f64) as i64;
                let base = first_of[usize::from(side)];
                spans.push((side, base + a, base + b));
            }
            let mut words = spans.clone();
            merge_spans(&mut words, first_of, cells);
            // the reference: over 64 cells, so sorted and merged
            let mut sorted = spans.clone();
            merge_spans(&mut sorted, first_of, 65 + i % 7);
            assert_eq!(words, sorted, "{spans:?}");
            merged += usize::from(words.len() < spans.len());
        }
        assert!(merged > 1000, "{merged}");
    }

    #[test]
    fn exit_bounds_and_closed_bins_are_those_of_the_four_sides() {
        // on small sites (256 bins) and large ones (1,024), from sources and rings
        // at random: the same bound bit for bit, and the same bins closed whether a
        // word holds many open bins (every bin tested) or few (one by one)
        let mut rng = Rng(17);
        let mut closed = 0;
        for (w, n, c) in [(200.0, 40, 5.0), (6400.0, 4096, 20.0)] {
            let env = random_scene(&mut rng, w, n, c, false);
            let sc = Scene::build(&env, 0.0);
            for _ in 0..60 {
                let center = Point::new(rng.range(0.0, w), rng.range(0.0, w));
                let r = (rng.unit() * 12.0) as usize;
                let rooms = sc.ring_rooms(center, r, rng.range(0.0, 30.0));
                if !rooms.iter().all(|&x| x > 0.0) {
                    continue;
                }
                let dist: Vec<f64> = (0..BINS)
                    .map(|k| {
                        let e = exit_bound_of_four(&sc, &rooms, k);
                        // near the bound, either side of it, or exactly on it
                        match (rng.unit() * 4.0) as u8 {
                            0 => e,
                            1 => e * (1.0 - 1e-15),
                            2 => rng.range(0.0, 2.0 * e + 1.0),
                            _ => f64::INFINITY,
                        }
                    })
                    .collect();
                for k in 0..sc.bins.n {
                    let (two, four) =
                        (sc.exit_bound(&rooms, k), exit_bound_of_four(&sc, &rooms, k));
                    assert_eq!(two.to_bits(), four.to_bits(), "bin {k}");
                }
                for word in 0..sc.bins.words() {
                    for open in [
                        u64::MAX,
                        rng.next_u64(),
                        rng.next_u64() & rng.next_u64() & rng.next_u64(),
                    ] {
                        let want = (0..64)
                            .filter(|&j| open >> j & 1 == 1)
                            .filter(|&j| {
                                dist[word * 64 + j] < exit_bound_of_four(&sc, &rooms, word * 64 + j)
                            })
                            .fold(0u64, |m, j| m | 1 << j);
                        assert_eq!(sc.closed_in_word(&rooms, &dist, word, open), want);
                        closed += want.count_ones();
                    }
                }
            }
        }
        assert!(closed > 10_000, "{closed}");
    }
}
