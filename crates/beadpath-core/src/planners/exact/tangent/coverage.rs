//! Direction bins and coverage: pseudo-angles name 1,024 direction bins without a
//! transcendental function; a [`Coverage`] holds, per bin, the distance within which every
//! ray leaving a disc is proved blocked (by blocking discs or by the workspace walls), the
//! exact bound that stops the ring-by-ring visit of a tangent list.

use crate::geometry::Point;

/// Most direction bins of a [`Coverage`] (the size of its arrays); a scene uses
/// [`FEW_BINS`] or this many ([`BinTables::for_site`]). A disc proves a bin blocked
/// only when it covers the bin's whole angle, so the finer the bins, the farther a
/// disc still closes one: with 1,024 bins a disc of radius 20 mm closes bins up to
/// 6.5 m away (1.6 m with 256), and at the paper's density nearly every bin of a list
/// is closed within 2 to 3 m instead of staying open to the workspace edge (measured
/// at 16,384 obstacles on a 12.8 m site: a tenth of the tangents and of the pushes of
/// 256 bins). On a small site every ray meets a wall first, and 256 bins cost a quarter.
pub(super) const BINS: usize = 1024;

/// The direction bins of a small site.
pub(super) const FEW_BINS: usize = 256;

/// Pseudo-angle of a non-zero direction `v`: a number in `[0, 4]` that increases
/// with the angle of `v` counter-clockwise from the positive x axis (`0` at
/// `+x`, `1` at `+y`, `2` at `-x`, `3` at `-y`), computed with one division. It
/// orders directions exactly like `atan2` and names the direction bins of a
/// [`Coverage`] without a transcendental function.
pub(super) fn pseudo_angle(v: Point) -> f64 {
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
pub(super) fn pseudo_direction(p: f64) -> Point {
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

/// The end directions of each of `n` bins, in order.
pub(super) fn bin_ends(n: usize) -> impl Iterator<Item = (Point, Point)> {
    let width = 4.0 / n as f64;
    (0..n).map(move |k| {
        (
            pseudo_direction(k as f64 * width),
            pseudo_direction((k + 1) as f64 * width),
        )
    })
}

/// The direction of `vh` (unit) turned clockwise by `asin(x)`: `cos = sqrt(1 - x^2)`.
pub(super) fn turned(vh: Point, x: f64) -> Point {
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
pub(super) struct Coverage {
    /// Per bin in use (`n` of them: a list on a small scene holds no more).
    pub(super) dist: Box<[f64]>,
    /// Bins in use ([`BinTables::n`]).
    pub(super) n: usize,
    /// Room from the disc to the walls ([`Coverage::walls`]): a bin whose distance
    /// is still its wall distance was set by a wall ([`Coverage::by_wall`]).
    pub(super) room: [f64; 4],
    /// The least of `room`.
    pub(super) room_min: f64,
    /// When asked for: the blocking disc (or `u32::MAX` for a wall) that set each
    /// bin's distance.
    pub(super) by: Option<Box<[u32]>>,
    /// Per word of bins, at most the least distance of its bins (the least room, or a
    /// block's distance): a word no farther than that from the exit bounds closes no
    /// bin (`Scene::closes_none`).
    pub(super) word_min: [f64; BINS / 64],
}

impl Coverage {
    /// Mark the pseudo-angle interval `(p0, p1)` (`0 <= p0 <= 4`, `p1 - p0 <= 2`,
    /// a half turn) blocked within `d` by disc `who`: every bin whose closed interval
    /// lies inside `(p0 + 1e-9, p1 - 1e-9)`. The bin width is a power of two, so the
    /// bin bounds below are exact.
    #[inline]
    pub(super) fn block(&mut self, p0: f64, p1: f64, d: f64, who: u32) {
        let per = self.n as f64 * 0.25;
        let b0 = (p0 + 1e-9) * per;
        let b1 = (p1 - 1e-9) * per;
        // bins k with k >= b0 and k + 1 <= b1
        let k0 = b0.ceil();
        let k1 = b1.floor();
        if k1 <= k0 {
            return;
        }
        // (through `u32`: a shorter saturating conversion, exact here, where both
        // are at most `2 n`)
        let (k0, k1, n) = (k0 as u32 as usize, k1 as u32 as usize, self.n);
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
        let (first, second) = if k1 <= n {
            (k0..k1, 0..0)
        } else if k0 >= n {
            (k0 - n..k1 - n, 0..0)
        } else {
            (k0..n, 0..k1 - n)
        };
        for range in [first, second] {
            if range.is_empty() {
                continue;
            }
            for m in &mut self.word_min[range.start / 64..=(range.end - 1) / 64] {
                *m = if d < *m { d } else { *m };
            }
            mark(range);
        }
    }

    /// Mark the directions from `e0` counter-clockwise to `e1` (at most a half
    /// turn) blocked within `d` by disc `who`.
    #[inline]
    pub(super) fn block_dirs(&mut self, e0: Point, e1: Point, d: f64, who: u32) {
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
    pub(super) fn walls(
        bins: &BinTables,
        (c, r): (Point, f64),
        (width, height): (f64, f64),
        track: bool,
    ) -> Self {
        // a room of 0 (a disc beyond the edge) stays 0 for the approaching
        // directions and infinite for the others
        let room = [c.x + r, width - c.x + r, c.y + r, height - c.y + r].map(|x| x.max(1e-300));
        // quadrant by quadrant: the two sides it approaches are fixed there, and the
        // loop over its bins vectorises
        let n = bins.n;
        let mut dist = Vec::with_capacity(n);
        for (q, &[s0, s1]) in APPROACHED.iter().enumerate() {
            let range = q * n / 4..(q + 1) * n / 4;
            let (i0, i1) = (
                &bins.walls.inv[s0][range.clone()],
                &bins.walls.inv[s1][range],
            );
            let (r0, r1) = (room[s0], room[s1]);
            dist.extend(i0.iter().zip(i1).map(|(&a, &b)| wall_of(r0 * a, r1 * b)));
        }
        let dist = dist.into_boxed_slice();
        let room_min = room
            .iter()
            .fold(f64::INFINITY, |m, &x| if x < m { x } else { m });
        Self {
            dist,
            n,
            room,
            room_min,
            by: track.then(|| vec![u32::MAX; n].into_boxed_slice()),
            // (a wall distance is at least the least room, `Coverage::by_wall`)
            word_min: [room_min; BINS / 64],
        }
    }

    /// The wall distance of bin `k`: the least over the two walls its quadrant
    /// approaches (`APPROACHED`; the other two entries of [`Walls`] are infinite
    /// there, so the least over four is the same bit for bit).
    #[inline]
    pub(super) fn wall_dist(&self, walls: &Walls, k: usize) -> f64 {
        let [s0, s1] = APPROACHED[quadrant(k, self.n)];
        wall_of(
            self.room[s0] * walls.inv[s0][k],
            self.room[s1] * walls.inv[s1][k],
        )
    }

    /// True when bin `k`'s distance was set by a wall (no disc blocks it closer). A
    /// wall distance is at least the least room (every table entry is at least 1, and
    /// a product with a factor of at least 1 rounds to at least the other), so a
    /// nearer distance is a disc's without computing it.
    #[inline]
    pub(super) fn by_wall(&self, walls: &Walls, k: usize) -> bool {
        let d = self.dist[k];
        d >= self.room_min && d == self.wall_dist(walls, k)
    }

    pub(super) fn max(&self) -> f64 {
        self.dist[..self.n]
            .iter()
            .fold(0.0, |m: f64, &d| if d > m { d } else { m })
    }
}

/// A bin's wall distance from its times to the two walls it approaches.
#[inline]
fn wall_of(t0: f64, t1: f64) -> f64 {
    // plain comparisons, not `f64::min` (its NaN rule costs branches): every room
    // is positive (at least 1e-300) and every table entry positive or infinite, so
    // no product is NaN
    (if t0 < t1 { t0 } else { t1 }) + 1e-9
}

/// Per wall (`x = 0`, `x = W`, `y = 0`, `y = H`) and direction bin, `(1 + 1e-9) /
/// v` with `v` the least speed over the bin's directions towards the wall, or
/// infinite when some direction of the bin does not approach it (`v <= 1e-9`). A bin
/// lies in one quadrant, where both coordinates of the direction are monotone, so its
/// end directions bound them.
#[derive(Clone, Debug)]
pub(super) struct Walls {
    pub(super) inv: [[f64; BINS]; 4],
}

impl Walls {
    pub(super) fn new(n: usize) -> Self {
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
        for (k, (e0, e1)) in bin_ends(n).enumerate() {
            w.inv[0][k] = inv((-e0.x).min(-e1.x));
            w.inv[1][k] = inv(e0.x.min(e1.x));
            w.inv[2][k] = inv((-e0.y).min(-e1.y));
            w.inv[3][k] = inv(e0.y.min(e1.y));
        }
        w
    }
}

/// The tables of `n` direction bins (the same for every scene of that many), built
/// once per count.
#[derive(Debug)]
pub(super) struct BinTables {
    /// Bins in use: [`FEW_BINS`] or [`BINS`].
    pub(super) n: usize,
    /// Bins on either side of the goal's direction whose continuation bound is
    /// taken one by one (see `TanList::bound`): of 1,024, 16 (5.6 degrees; a list grown
    /// by words re-takes its word's at every ring, and at 65,536 obstacles 16 bins cost
    /// 7 % fewer instructions than 48, every other bin of a word bounded with its least
    /// room).
    pub(super) window: usize,
    pub(super) walls: Walls,
    /// Middle direction of each bin.
    pub(super) mid: [Point; BINS],
    /// Per side (`-x`, `+x`, `-y`, `+y`) and bin, `1 / (largest speed over the
    /// bin's directions towards that side)`, infinite when none approaches it.
    pub(super) inv: [[f64; BINS]; 4],
    /// Per word of bins, the most over its bins of the lesser `inv` entry of the two
    /// sides its quadrant approaches (finite: a direction approaches one of them at a
    /// speed of at least `1 / sqrt 2`).
    pub(super) word_inv: [f64; BINS / 64],
    /// Per bin `k`, the direction of pseudo-angle `k * width - 1e-9` (the first edge
    /// of a wedge of bins from `k`, [`Scene::ring_spans`]).
    ///
    /// [`Scene::ring_spans`]: super::scene::Scene::ring_spans
    pub(super) wedge_from: [Point; BINS],
    /// Per bin `k`, the direction of pseudo-angle `k * width + 1e-9` (the last edge of
    /// a wedge of bins ending before `k`).
    pub(super) wedge_to: [Point; BINS],
}

/// The quadrant of pseudo-angle (0 to 3) of bin `k` of `n` (a power of two, at least 4).
#[inline]
pub(super) fn quadrant(k: usize, n: usize) -> usize {
    (k >> (n.trailing_zeros() - 2)) & 3
}

/// The two sides (indices into [`BinTables::inv`] and the rooms of a square: `-x`,
/// `+x`, `-y`, `+y`) that the directions of a quadrant of
/// pseudo-angle approach; the other two entries of every bin of the quadrant are
/// infinite (a bin lies in one quadrant: its directions do not approach them), so
/// they never set a least time, and a least over the two is the least over the four
/// bit for bit.
pub(super) const APPROACHED: [[usize; 2]; 4] = [[1, 3], [0, 3], [0, 2], [1, 2]];

impl BinTables {
    fn new(n: usize) -> Self {
        let width = 4.0 / n as f64;
        let mut mid = [Point::new(0.0, 0.0); BINS];
        for (k, m) in mid[..n].iter_mut().enumerate() {
            *m = pseudo_direction((k as f64 + 0.5) * width);
        }
        let mut inv = [[0.0; BINS]; 4];
        // a bin lies in one quadrant: its end directions bound the speeds
        let f = |s: f64| if s > 1e-12 { 1.0 / s } else { f64::INFINITY };
        for (k, (e0, e1)) in bin_ends(n).enumerate() {
            inv[0][k] = f((-e0.x).max(-e1.x));
            inv[1][k] = f(e0.x.max(e1.x));
            inv[2][k] = f((-e0.y).max(-e1.y));
            inv[3][k] = f(e0.y.max(e1.y));
        }
        let mut wedge_from = [Point::new(0.0, 0.0); BINS];
        let mut wedge_to = [Point::new(0.0, 0.0); BINS];
        for k in 0..n {
            wedge_from[k] = pseudo_direction(k as f64 * width - 1e-9);
            wedge_to[k] = pseudo_direction(k as f64 * width + 1e-9);
        }
        let mut word_inv = [0.0; BINS / 64];
        for (w, x) in word_inv.iter_mut().enumerate().take(n / 64) {
            let [s0, s1] = APPROACHED[quadrant(w * 64, n)];
            *x = (w * 64..w * 64 + 64).fold(0.0, |m: f64, k| m.max(inv[s0][k].min(inv[s1][k])));
        }
        Self {
            word_inv,
            n,
            window: if n == FEW_BINS { 32 } else { 16 },
            walls: Walls::new(n),
            mid,
            inv,
            wedge_from,
            wedge_to,
        }
    }

    /// The bins `first, first + 1, ...` (`len` of them, at most `n`), taken
    /// circularly, as `(word, mask)` of a bin set, in that order.
    #[inline]
    pub(super) fn words_of(
        &self,
        first: usize,
        len: usize,
    ) -> impl Iterator<Item = (usize, u64)> + '_ {
        let (mut k, mut left) = (self.wrap(first), len);
        std::iter::from_fn(move || {
            if left == 0 {
                return None;
            }
            let (w, j) = (k / 64, k % 64);
            let take = (64 - j).min(left);
            let mask = if take == 64 {
                u64::MAX
            } else {
                ((1u64 << take) - 1) << j
            };
            left -= take;
            k = self.wrap(k + take);
            Some((w, mask))
        })
    }

    /// The bin `k` taken circularly (`n` is a power of two).
    #[inline]
    pub(super) fn wrap(&self, k: usize) -> usize {
        k & (self.n - 1)
    }

    /// The sides the bins of word `w` of a bin set approach ([`APPROACHED`]): a
    /// quadrant holds a whole number of words.
    #[inline]
    pub(super) fn word_sides(&self, w: usize) -> [usize; 2] {
        APPROACHED[quadrant(w * 64, self.n)]
    }

    /// The tables of `n` bins ([`FEW_BINS`] or [`BINS`]).
    pub(super) fn of(n: usize) -> &'static Self {
        static FEW: std::sync::OnceLock<BinTables> = std::sync::OnceLock::new();
        static MANY: std::sync::OnceLock<BinTables> = std::sync::OnceLock::new();
        if n == FEW_BINS {
            FEW.get_or_init(|| Self::new(FEW_BINS))
        } else {
            MANY.get_or_init(|| Self::new(BINS))
        }
    }

    /// The bins for a site of diagonal `diag` whose thinnest wrap disc has radius
    /// `rho`: [`BINS`] when a ray can run more than three times as far as such a
    /// disc still closes one of [`FEW_BINS`] (about `81 rho`), else [`FEW_BINS`].
    pub(super) fn for_site(diag: f64, rho: f64) -> &'static Self {
        if diag > 3.0 * 81.0 * rho {
            Self::of(BINS)
        } else {
            Self::of(FEW_BINS)
        }
    }

    /// The bin holding direction `v` (non-zero).
    #[inline]
    pub(super) fn bin_of(&self, v: Point) -> usize {
        // (through `u32`: a shorter saturating conversion, the same bin after the `min`)
        ((pseudo_angle(v) * (self.n as f64 * 0.25)) as u32 as usize).min(self.n - 1)
    }

    /// Words of a bit set of the bins in use.
    #[inline]
    pub(super) fn words(&self) -> usize {
        self.n / 64
    }
}

/// The first set bit of `bits` (a power of two of words) at or after `from`, going up
/// (`up`) or down, circularly.
pub(super) fn next_bit(bits: &[u64], from: usize, up: bool) -> Option<usize> {
    let words = bits.len();
    debug_assert!(words.is_power_of_two());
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
    let mask = words - 1;
    for step in 1..=words {
        let w = if up {
            (w0 + step) & mask
        } else {
            (w0 + words - step) & mask
        };
        if bits[w] != 0 {
            return Some(pick(w, bits[w]));
        }
    }
    None
}

/// Bound on the distance, per unit length, between a direction of a bin and the
/// bin's middle direction (half the widest bin is `1 / 64` rad; with margin).
pub(super) const BIN_SLACK: f64 = 0.02;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::SplitMix64 as Rng;
    use std::f64::consts::TAU;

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
    fn approached_sides_hold_every_finite_time() {
        // the two sides of a bin's quadrant hold its only finite entries, in both
        // tables and for both bin counts
        for n in [FEW_BINS, BINS] {
            let bins = BinTables::of(n);
            for k in 0..n {
                let sides = APPROACHED[quadrant(k, n)];
                assert_eq!(sides, bins.word_sides(k / 64), "bin {k} of {n}");
                for side in (0..4).filter(|x| !sides.contains(x)) {
                    assert_eq!(bins.inv[side][k], f64::INFINITY, "bin {k} of {n}");
                    assert_eq!(bins.walls.inv[side][k], f64::INFINITY, "bin {k} of {n}");
                }
            }
        }
    }

    #[test]
    fn wall_distances_are_the_least_over_the_four_walls() {
        // the two approached walls give every bin's wall distance bit for bit, for
        // discs inside, on the edge of and beyond the workspace
        let mut rng = Rng(41);
        for i in 0..400 {
            let n = if i % 2 == 0 { BINS } else { FEW_BINS };
            let bins = BinTables::of(n);
            let (w, h) = (rng.range(10.0, 2e4), rng.range(10.0, 2e4));
            let c = Point::new(rng.range(-0.1 * w, 1.1 * w), rng.range(-0.1 * h, 1.1 * h));
            let r = if i % 3 == 0 {
                0.0
            } else {
                rng.range(0.0, 40.0)
            };
            let cov = Coverage::walls(bins, (c, r), (w, h), false);
            let room = cov.room;
            for k in 0..n {
                let four = (0..4)
                    .map(|side| room[side] * bins.walls.inv[side][k])
                    .fold(f64::INFINITY, f64::min)
                    + 1e-9;
                assert_eq!(cov.dist[k].to_bits(), four.to_bits(), "bin {k} of {n}");
                assert_eq!(cov.wall_dist(&bins.walls, k).to_bits(), four.to_bits());
                assert!(cov.by_wall(&bins.walls, k), "bin {k} of {n}");
            }
        }
    }

    #[test]
    fn exit_times_are_at_most_wall_times() {
        // per bin and side, the exit table (largest speed) is at most the wall table
        // (least speed, grown by 1e-9): what lets a list skip the wall test of the
        // bins its square closes while the square lies within the walls
        for n in [FEW_BINS, BINS] {
            let bins = BinTables::of(n);
            for k in 0..n {
                for side in 0..4 {
                    assert!(
                        bins.inv[side][k] <= bins.walls.inv[side][k],
                        "bin {k} of {n}, side {side}"
                    );
                }
            }
        }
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
        for n in [FEW_BINS, BINS] {
            let bins = BinTables::of(n);
            for k in 0..n {
                let p = k as f64 * 4.0 / n as f64;
                assert!((pseudo_angle(pseudo_direction(p)) - p).abs() < 1e-12);
            }
            // the bin slack covers every bin: each direction is within BIN_SLACK of
            // its bin's middle
            for p in &v {
                let u = *p * (1.0 / p.norm());
                assert!(u.dist(bins.mid[bins.bin_of(u)]) <= BIN_SLACK * 0.8);
            }
        }
    }
}
