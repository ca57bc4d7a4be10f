//! Tangent lists: the tangent segments leaving one (disc, sense), built ring by ring as
//! far as the search needs, with the lower bound on the cost of the tangents still
//! missing; and the cache that keeps each disc's lists across the legs of a structure.

use super::bitangent::TangentSegment;
use super::coverage::{Coverage, BINS, BIN_SLACK};
use super::scene::{Cand, Changed, Scene};
use super::search::NONE;
use crate::env::Environment;
use crate::geometry::Point;
use std::cell::Cell;

/// A tangent segment leaving a wrap disc (or the start) in a given sense.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tan {
    /// Target: a disc index, or the goal's id.
    pub(super) to_disc: u32,
    pub(super) to_ccw: bool,
    /// Departure angle on the source disc.
    pub(super) phi: f64,
    pub(super) from: Point,
    pub(super) to: Point,
    pub(super) len: f64,
}

/// A tangent to judge again with a list's final coverage: `gap` is the centre
/// distance minus the target's radius, `len` the length, `bin` the direction bin.
#[derive(Clone, Copy, Debug)]
pub(super) struct Judged {
    pub(super) gap: f64,
    pub(super) len: f64,
    pub(super) bin: u16,
}

/// How far the construction of a [`TanList`] has come.
#[derive(Clone, Debug)]
pub(super) struct Build {
    pub(super) cov: Coverage,
    /// Per word of bins (64 directions): the rings visited in its directions, `0..next`.
    /// Every word visits the same rings while the list is built in one go
    /// ([`TanList::extend`]); [`TanList::extend_toward`] visits one word's next ring.
    pub(super) next: [u16; BINS / 64],
    pub(super) last: usize,
    /// Per tangent of the list.
    pub(super) kept: Vec<Judged>,
    /// Per tangent dropped so far because its ray leaves the workspace first
    /// (`false`), or because an end is beyond the workspace edge (`true`).
    pub(super) walled: Vec<(Judged, bool)>,
    /// Bit per bin: not yet closed before [`Scene::exit_bound`] of the last ring
    /// visited (only these can hold tangents still missing).
    pub(super) open: [u64; BINS / 64],
    /// Bit per bin: closed by the workspace walls (the tangents the rings beyond
    /// add there still tell that the edge took part).
    pub(super) walled_bins: [u64; BINS / 64],
    /// The goal of the bounds kept in `word_bound` (`None`: none kept).
    pub(super) bound_goal: Cell<Option<Point>>,
    /// Per word of bins: the least bound of its bins towards `bound_goal`
    /// ([`TanList::bound_word`]), valid unless its bit in `stale` is set (a ring
    /// visited in its directions sets it).
    pub(super) word_bound: [Cell<f64>; BINS / 64],
    /// Bit per word: its `word_bound` is to be taken again.
    pub(super) stale: Cell<u16>,
    /// The least of `word_bound` over the active words and its word, when no word is
    /// stale.
    pub(super) least: Cell<(f64, usize)>,
}

/// The tangent segments leaving one (disc, sense) towards other wrap discs, and
/// what is known about them; the goal's tangent is not in it (it is per search).
///
/// The list is built ring by ring ([`TanList::extend`]; for the search, past the first
/// rings, one word of bins at a time, [`TanList::extend_toward`]): each ring's wrap discs
/// add their tangents, dropped when the coverage so far proves them blocked or
/// when an end is not clear. Once the coverage closes every direction bin before
/// the next ring, the list is complete and every tangent is judged again with the
/// final coverage (as if the list had been built in one go): the ones now proved
/// blocked are marked so, without a collision check. Until then, every tangent
/// still missing is longer than [`Scene::exit_bound`] and leaves in a bin the
/// coverage has not closed, which [`TanList::bound`] turns into a lower bound on
/// its cost for the search.
#[derive(Clone, Debug)]
pub(super) struct TanList {
    pub(super) center: Point,
    pub(super) radius: f64,
    pub(super) ccw: bool,
    /// The source's own disc (no tangent to itself), or `NONE`.
    pub(super) skip: u32,
    pub(super) tans: Vec<Tan>,
    /// Per tangent: `UNKNOWN`, `CLEAR` or `BLOCKED` (`Environment::segment_clear`).
    pub(super) seg: Vec<u8>,
    /// A tangent was dropped at the workspace edge, or had an end beyond it.
    pub(super) wall: bool,
    /// Rings of the bucket grid visited so far (`0..rings`).
    pub(super) rings: usize,
    /// The longest tangent of the list (0 when none).
    pub(super) longest: f64,
    /// Some ring was visited in some words' directions only ([`TanList::extend_toward`]):
    /// the list holds the tangents a build in one go would, but which tangents left at
    /// the workspace edge it saw is not the same, so [`TanList::wall`] is not that of a
    /// build in one go (an exhausted search judges the edge's part with one,
    /// `Search::finish_list`).
    pub(super) diverged: bool,
    /// `None` once complete.
    pub(super) build: Option<Box<Build>>,
}

impl Build {
    /// Whether word `w` of bins still has rings to visit: some bin of it open, and
    /// rings left.
    #[inline]
    fn active(&self, w: usize) -> bool {
        self.open[w] != 0 && usize::from(self.next[w]) <= self.last
    }

    /// The words (of the first `words`) still active at ring `r`, as a bit set.
    fn words_at(&self, words: usize, r: u16) -> u16 {
        (0..words)
            .filter(|&w| self.active(w) && self.next[w] == r)
            .fold(0, |m, w| m | 1 << w)
    }
}

/// Every word of a bin set of `words` words, as a bit set of words.
#[inline]
fn all_words(words: usize) -> u16 {
    ((1u32 << words) - 1) as u16
}

pub(super) const UNKNOWN: u8 = 0;
pub(super) const CLEAR: u8 = 1;
pub(super) const BLOCKED: u8 = 2;

/// Room reserved for the tangents of a list (most hold fewer).
pub(super) const LIST_CAPACITY: usize = 16;

/// Rings a list visits when it is first needed.
pub(super) const FIRST_RINGS: usize = 3;

/// The most two wrap circles may overlap (mm) and still meet in a contact tangent
/// ([`contact`]): each arc then ends within half of it from the contact point, and
/// at least the clearance less [`crate::env::CLEARANCE_EPS`] from the other obstacle.
pub(super) const CONTACT_OVERLAP: f64 = 8e-10;

/// The internal tangent of zero length from the circle `(center, radius, ccw)` to
/// the wrap disc of `cand` (radius `rb`, sense `to_ccw`) when the two touch (they
/// overlap by at most [`CONTACT_OVERLAP`]): the path passes from one to the other
/// where they meet, exactly at the clearance from both obstacles (a gap of exactly
/// twice the clearance). `None` when they do not touch or that point is not clear.
fn contact(
    scene: &Scene,
    env: &Environment,
    (center, radius, ccw): (Point, f64, bool),
    cand: &Cand,
    (rb, to_ccw): (f64, bool),
) -> Option<(Tan, Judged)> {
    let overlap = radius + rb - cand.d;
    if overlap.is_nan() || overlap > CONTACT_OVERLAP {
        return None;
    }
    let m = center + cand.vh * (0.5 * (radius + cand.d - rb));
    if !env.point_clear(m) {
        return None;
    }
    let heading = Point::new(-cand.vh.y, cand.vh.x) * if ccw { 1.0 } else { -1.0 };
    let tan = Tan {
        to_disc: cand.disc,
        to_ccw,
        phi: cand.vh.angle(),
        from: m,
        to: m,
        len: 0.0,
    };
    let judged = Judged {
        gap: cand.d - rb,
        len: 0.0,
        bin: scene.bins.bin_of(heading) as u16,
    };
    Some((tan, judged))
}

/// [`tangent`] from the circle `(center, radius)` of signed radius `s` to the disc of
/// `cand` (`center`, `radius`, signed radius `rb`), the same segment bit for bit from
/// the centre distance and direction the ring visit already took (`tangent` takes them
/// again from the centres, by the same operations).
#[inline]
fn tangent_to(
    (center, radius, s): (Point, f64, f64),
    cand: &Cand,
    (to, rb_abs, rb): (Point, f64, f64),
) -> Option<TangentSegment> {
    let k = (rb - s) / cand.d;
    if k.abs() >= 1.0 {
        return None;
    }
    let vh = cand.vh;
    let vp = Point::new(-vh.y, vh.x);
    let l = vh * k + vp * (1.0 - k * k).sqrt();
    let from = if radius == 0.0 {
        center
    } else {
        center - l * s
    };
    let to = if rb_abs == 0.0 { to } else { to - l * rb };
    Some(TangentSegment { from, to })
}

impl TanList {
    pub(super) fn new(scene: &Scene, (center, radius, ccw): (Point, f64, bool), skip: u32) -> Self {
        // the start's list (no disc of its own) keeps the blockers of its rays, for
        // the reason of an enclosed vertex
        let track = skip == NONE;
        let cov = Coverage::walls(
            scene.bins,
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
            rings: 0,
            longest: 0.0,
            diverged: false,
            build: Some(Box::new(Build {
                cov,
                next: [0; BINS / 64],
                last: scene.last_ring(center),
                kept: Vec::with_capacity(LIST_CAPACITY),
                walled: Vec::new(),
                open: std::array::from_fn(|w| if w < scene.bins.words() { u64::MAX } else { 0 }),
                walled_bins: [0; BINS / 64],
                bound_goal: Cell::new(None),
                word_bound: Default::default(),
                stale: Cell::new(u16::MAX),
                least: Cell::new((f64::INFINITY, usize::MAX)),
            })),
        }
    }

    /// Visit the next ring and add its tangents, in every direction (the words still
    /// open at the least ring visited, once [`TanList::extend_toward`] has visited some
    /// words farther). When that completes the list, return the final build state
    /// (its coverage names the blocking discs).
    pub(super) fn extend(
        &mut self,
        env: &Environment,
        scene: &Scene,
        cands: &mut Vec<Cand>,
        spans: &mut Vec<(u8, i64, i64)>,
    ) -> Option<Box<Build>> {
        let b = self.build.as_ref()?;
        let words = scene.bins.words();
        let mask = if self.diverged {
            let r = (0..words)
                .filter(|&w| b.active(w))
                .map(|w| b.next[w])
                .min()
                .unwrap_or(b.next[0]);
            b.words_at(words, r)
        } else {
            all_words(words)
        };
        self.visit(env, scene, mask, cands, spans)
    }

    /// A list of the same source built anew in one go and completed: the list a build
    /// by words ([`TanList::diverged`]) is replaced by when the workspace edge's part in
    /// it must be judged (an exhausted search).
    pub(super) fn built_whole(
        &self,
        env: &Environment,
        scene: &Scene,
        cands: &mut Vec<Cand>,
        spans: &mut Vec<(u8, i64, i64)>,
    ) -> TanList {
        let mut list = TanList::new(scene, (self.center, self.radius, self.ccw), self.skip);
        while list.build.is_some() {
            list.extend(env, scene, cands, spans);
        }
        list
    }

    /// Visit the next ring in the directions of the word of bins whose continuation
    /// bound towards `goal` is the least ([`TanList::bound`]), and add its tangents:
    /// the search grows a list only where the tangents still missing can be short
    /// enough. The words at the same ring go with it when that ring is visited whole
    /// anyway ([`Scene::ring_by_spans`]). When that completes the list, return the
    /// final build state.
    pub(super) fn extend_toward(
        &mut self,
        env: &Environment,
        scene: &Scene,
        goal: Point,
        cands: &mut Vec<Cand>,
        spans: &mut Vec<(u8, i64, i64)>,
    ) -> Option<Box<Build>> {
        let (_, w) = self.bound_word(scene, goal)?;
        let b = self.build.as_ref()?;
        let words = scene.bins.words();
        let r = b.next[w];
        let mask = if scene.ring_by_spans((self.center, self.radius), usize::from(r)) {
            1 << w
        } else if self.diverged {
            b.words_at(words, r)
        } else {
            all_words(words) // the whole ring, every word with it: as a build in one go
        };
        self.visit(env, scene, mask, cands, spans)
    }

    /// Visit the next ring of the words of `mask` (all at the same ring) and add their
    /// tangents; `mask` holds every word for a build in one go. When that completes the
    /// list, return the final build state.
    fn visit(
        &mut self,
        env: &Environment,
        scene: &Scene,
        mask: u16,
        cands: &mut Vec<Cand>,
        spans: &mut Vec<(u8, i64, i64)>,
    ) -> Option<Box<Build>> {
        let (center, radius) = (self.center, self.radius);
        let s = if self.ccw { radius } else { -radius };
        let words = scene.bins.words();
        let whole = mask == all_words(words);
        let b = self.build.as_mut()?;
        let first = mask.trailing_zeros() as usize;
        let r = usize::from(b.next[first]);
        debug_assert!((0..words).all(|w| mask >> w & 1 == 0 || usize::from(b.next[w]) == r));
        cands.clear();
        let mut wanted = [0u64; BINS / 64];
        for (w, x) in wanted.iter_mut().enumerate().take(words) {
            if mask >> w & 1 == 0 {
                continue;
            }
            *x = if whole {
                b.open[w] | b.walled_bins[w]
            } else {
                // by words: the run from the word's first open bin to its last, one
                // wedge whose cells are about those of the open bins (the reach
                // dilates each far wider than the gaps between them); the walls'
                // bins are left out (a list built by words has its edge's part
                // judged by a build in one go)
                let m = b.open[w];
                let (lo, hi) = (m.trailing_zeros(), 63 - m.leading_zeros());
                (u64::MAX >> (63 - hi)) & (u64::MAX << lo)
            };
        }
        scene.visit_ring((center, s), r, &wanted, &mut b.cov, cands, spans);
        for w in 0..words {
            if mask >> w & 1 == 1 {
                b.next[w] += 1;
            }
        }
        self.diverged |= !whole;
        self.rings = self.rings.max(r + 1);
        b.stale.set(b.stale.get() | mask);
        let had = self.tans.len();
        for cand in cands.iter() {
            if cand.disc == self.skip {
                continue;
            }
            for to_ccw in [true, false] {
                // the tangent's direction and length, as in `bitangent::tangent`
                let rb = if to_ccw { cand.radius } else { -cand.radius };
                let k = (rb - s) * cand.inv_d;
                if k.abs() >= 1.0 {
                    if to_ccw != self.ccw && radius > 0.0 {
                        let src = (center, radius, self.ccw);
                        if let Some((t, j)) = contact(scene, env, src, cand, (cand.radius, to_ccw))
                        {
                            if mask >> (j.bin / 64) & 1 == 1 {
                                self.tans.push(t);
                                self.seg.push(UNKNOWN);
                                b.kept.push(j);
                            }
                        }
                    }
                    continue;
                }
                let q = (1.0 - k * k).sqrt();
                let u = Point::new(cand.vh.x * q + cand.vh.y * k, cand.vh.y * q - cand.vh.x * k);
                let judged = Judged {
                    gap: cand.d - cand.radius,
                    len: cand.d * q,
                    bin: scene.bins.bin_of(u) as u16,
                };
                // the ray in this direction is proved blocked within cov.dist
                let bin = usize::from(judged.bin);
                if mask >> (bin / 64) & 1 == 0 {
                    continue; // another word's: it visits this ring for itself
                }
                if judged.len > b.cov.dist[bin] {
                    if b.cov.by_wall(scene.walls, bin) {
                        b.walled.push((judged, false));
                    }
                    continue;
                }
                let Some(t) = tangent_to((center, radius, s), cand, (cand.center, cand.radius, rb))
                else {
                    continue;
                };
                // an end inside another inflated obstacle is left to the segment's
                // exact check, made only when the search pops the tangent (most are
                // never popped): that check fails it, so the records are the same
                if !(env.in_workspace(t.from) && env.in_workspace(t.to)) {
                    b.walled.push((judged, true));
                } else {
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
        for t in &self.tans[had..] {
            self.longest = self.longest.max(t.len);
        }
        // close the bins whose rays are all blocked before any unvisited disc; once
        // all are, the list holds every tangent a complete build would keep (an
        // unvisited blocker lies outside the square too, so it could only have
        // blocked rays beyond the exit bound: the final judgement is the same)
        let rooms = scene.ring_rooms(center, r, radius);
        if rooms.iter().all(|&x| x > 0.0) {
            // while the square's sides are no farther than the walls, no bin it closes
            // was set by a wall: per bin, the square's exit bound is at most the wall
            // distance (`BinTables::inv` is at most `Walls::inv`, entry by entry, and
            // the roundings are monotone), and a closed bin's distance lies below it
            let inside = rooms.iter().zip(&b.cov.room).all(|(x, y)| x <= y);
            for (w, word) in b.open.iter_mut().enumerate() {
                if *word == 0
                    || mask >> w & 1 == 0
                    || scene.closes_none(&rooms, w, b.cov.word_min[w])
                {
                    continue;
                }
                // (a bin closed before that the walls set was marked then: a disc's
                // block only lowers a bin's distance, below its wall distance)
                let closed = scene.closed_in_word(&rooms, &b.cov.dist, w, *word);
                *word &= !closed;
                if inside {
                    debug_assert!(
                        (0..64).all(
                            |j| closed >> j & 1 == 0 || !b.cov.by_wall(scene.walls, w * 64 + j)
                        ),
                        "a bin closed inside the walls was set by a wall"
                    );
                    continue;
                }
                let mut bits = closed;
                while bits != 0 {
                    let j = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if b.cov.by_wall(scene.walls, w * 64 + j) {
                        b.walled_bins[w] |= 1 << j;
                    }
                }
            }
        }
        if (0..words).any(|w| b.active(w)) {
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
    /// ([`Scene::exit_bound`] of the rings its word has visited); `L + |P + L u -
    /// goal|` grows with `L`, so it is at least `D_b + |P(u) + D_b u - goal|`, and `u`
    /// (so `l(u)`) is within `BIN_SLACK` of the bin's middle direction. Bins within
    /// `BinTables::window` of the goal's direction are bounded that way one by one;
    /// the others of a word together by the least `D` over its square's sides and
    /// `|P - c| = r`, where the distance grows with the angle from the goal's
    /// direction, so the word's open bins nearest to the goal's direction on either
    /// side of the window (going round) give their least.
    #[inline]
    pub(super) fn bound(&self, scene: &Scene, goal: Point) -> f64 {
        self.bound_word(scene, goal)
            .map_or(f64::INFINITY, |(v, _)| v)
    }

    /// [`TanList::bound`] and the word of bins that sets it (`None` when complete).
    pub(super) fn bound_word(&self, scene: &Scene, goal: Point) -> Option<(f64, usize)> {
        let b = self.build.as_ref()?;
        let (n, window, words) = (scene.bins.n, scene.bins.window, scene.bins.words());
        if b.bound_goal.get() != Some(goal) {
            b.bound_goal.set(Some(goal));
            b.stale.set(u16::MAX);
        }
        let stale = b.stale.get();
        if stale == 0 {
            return Some(b.least.get());
        }
        b.stale.set(0);
        let active = (0..words)
            .filter(|&w| b.active(w))
            .fold(0u16, |m, w| m | 1 << w);
        let todo = stale & active;
        for w in bits_of(stale & !active & all_words(words)) {
            b.word_bound[w].set(f64::INFINITY);
        }
        if todo != 0 {
            let (c, r) = (self.center, self.radius);
            let s = if self.ccw { r } else { -r };
            let v = goal - c;
            let gb = if v.x == 0.0 && v.y == 0.0 {
                0
            } else {
                scene.bins.bin_of(v)
            };
            // per word: the rooms of its square, then its least bound
            let mut rooms = [[0.0; 4]; BINS / 64];
            for w in bits_of(todo) {
                rooms[w] = scene.ring_rooms(c, usize::from(b.next[w]).saturating_sub(1), r);
            }
            let mut best = [f64::INFINITY; BINS / 64];
            // the open bins of the window, word by word: every bin from the first to
            // the last, the others' values left out (a loop without branches)
            for (w, mask) in scene.bins.words_of(gb + n - window, 2 * window + 1) {
                let bits = b.open[w] & mask;
                if todo >> w & 1 == 0 || bits == 0 {
                    continue;
                }
                let inside = rooms[w].iter().all(|&x| x > 0.0);
                let (lo, hi) = (
                    bits.trailing_zeros() as usize,
                    63 - bits.leading_zeros() as usize,
                );
                let mut least = f64::INFINITY;
                for j in lo..=hi {
                    let k = w * 64 + j;
                    let d = if inside {
                        scene.exit_bound(&rooms[w], k)
                    } else {
                        0.0
                    };
                    let u = scene.bins.mid[k];
                    let p = c - Point::new(-u.y, u.x) * s;
                    let x = d * (1.0 - BIN_SLACK) + (p + u * d).dist(goal);
                    let x = if bits >> j & 1 == 1 { x } else { f64::INFINITY };
                    least = if x < least { x } else { least };
                }
                best[w] = least;
            }
            let (up, down) = (
                scene.bins.wrap(gb + window + 1),
                scene.bins.wrap(gb + n - window - 1),
            );
            for w in bits_of(todo) {
                let mut bw = best[w] - r * BIN_SLACK;
                let room = rooms[w].iter().fold(f64::INFINITY, |m, &x| m.min(x));
                let dmin = (room - 1e-9).max(0.0);
                for k in [
                    first_going(b.open[w], w, up, true),
                    first_going(b.open[w], w, down, false),
                ] {
                    let far = (c + scene.bins.mid[k] * dmin).dist(goal);
                    bw = bw.min(far + dmin * (1.0 - BIN_SLACK) - r);
                }
                b.word_bound[w].set(bw);
            }
        }
        let mut least = (f64::INFINITY, usize::MAX);
        for w in bits_of(active) {
            let bw = b.word_bound[w].get();
            if bw < least.0 || least.1 == usize::MAX {
                least = (bw, w);
            }
        }
        b.least.set(least);
        Some(least)
    }
}

/// The set bits of a bit set of words, lowest first.
#[inline]
fn bits_of(mut m: u16) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        if m == 0 {
            return None;
        }
        let w = m.trailing_zeros() as usize;
        m &= m - 1;
        Some(w)
    })
}

/// The first set bit of word `w`'s bits `m` (not zero) met going round the bins from
/// bin `from`, up or down.
#[inline]
fn first_going(m: u64, w: usize, from: usize, up: bool) -> usize {
    let j = from % 64;
    let part = match (from / 64 == w, up) {
        (true, true) => m & (u64::MAX << j),
        (true, false) => m & (u64::MAX >> (63 - j)),
        _ => 0,
    };
    let m = if part != 0 { part } else { m };
    if up {
        w * 64 + m.trailing_zeros() as usize
    } else {
        w * 64 + 63 - m.leading_zeros() as usize
    }
}

/// The tangent lists of one scene, built on demand and kept across searches (the
/// legs of a structure, and the backward search of an infeasible leg): a wrap
/// disc's list depends on the scene only.
#[derive(Clone, Debug, Default)]
pub(super) struct ListCache {
    /// Per `disc * 2 + ccw`: index into `lists`, or `NONE`.
    pub(super) of: Vec<u32>,
    pub(super) lists: Vec<TanList>,
    /// Scratch for [`Scene::visit_ring`].
    pub(super) cands: Vec<Cand>,
    /// Scratch for [`Scene::ring_spans`].
    pub(super) spans: Vec<(u8, i64, i64)>,
    /// The lists of the points searched from (a leg's start, or its goal for the
    /// race's backward search): a search from the same point again
    /// (a prepared site queried from one vertex many times, a print's layers) goes on
    /// with that point's list instead of building it anew.
    pub(super) points: Vec<PointList>,
    /// Point lists kept so far (the next [`PointList::stamp`]).
    pub(super) stamp: u64,
}

/// A point's own list, kept by [`ListCache::keep_point`].
#[derive(Clone, Debug)]
pub(super) struct PointList {
    /// The point (compared exactly).
    pub(super) at: Point,
    pub(super) list: TanList,
    /// The discs (or walls) that set each direction bin once the list is complete
    /// (the search's `start_cover`), else empty.
    pub(super) cover: Vec<u32>,
    /// When it was kept ([`ListCache::stamp`]): the oldest goes first.
    pub(super) stamp: u64,
}

/// Most point lists kept ([`ListCache::points`]), about a few hundred kilobytes on
/// the paper's scenes: a structure's vertices, or a site's, over its layers.
pub(super) const MAX_POINT_LISTS: usize = 256;

/// Most bytes the lists kept across legs may hold: past it, a leg starts with an empty
/// cache (the lists are rebuilt as the search needs them, the answers are the same), so a
/// site planned on for many legs does not grow without bound.
pub(super) const MAX_KEPT_BYTES: usize = 256 << 20;

impl ListCache {
    /// About the bytes the lists hold (their tangents, verdicts and build states).
    pub(super) fn bytes(&self) -> usize {
        let per = |l: &TanList| {
            std::mem::size_of::<TanList>()
                + l.tans.capacity() * std::mem::size_of::<Tan>()
                + l.seg.capacity()
                + l.build.as_ref().map_or(0, |b| {
                    std::mem::size_of::<Build>()
                        + (b.kept.capacity() + b.walled.capacity())
                            * std::mem::size_of::<(Judged, bool)>()
                })
        };
        self.of.capacity() * 4
            + self.lists.iter().map(per).sum::<usize>()
            + self
                .points
                .iter()
                .map(|p| per(&p.list) + p.cover.capacity() * 4)
                .sum::<usize>()
    }

    /// The list of point `at` kept by [`ListCache::keep_point`] (and its cover), taken
    /// out of the cache.
    pub(super) fn take_point(&mut self, at: Point) -> Option<(TanList, Vec<u32>)> {
        let i = self.points.iter().position(|p| p.at == at)?;
        let p = self.points.swap_remove(i);
        Some((p.list, p.cover))
    }

    /// Keep point `at`'s list `list` (with the cover of a complete one) for the next
    /// search from there; the oldest kept goes past [`MAX_POINT_LISTS`].
    pub(super) fn keep_point(&mut self, at: Point, list: TanList, cover: Vec<u32>) {
        if self.points.len() >= MAX_POINT_LISTS {
            let oldest = (0..self.points.len()).min_by_key(|&i| self.points[i].stamp);
            if let Some(i) = oldest {
                self.points.swap_remove(i);
            }
        }
        self.stamp += 1;
        let stamp = self.stamp;
        self.points.push(PointList {
            at,
            list,
            cover,
            stamp,
        });
    }

    /// Empty the cache when it holds more than `max` bytes ([`ListCache::bytes`]): true
    /// when it did.
    pub(super) fn trim(&mut self, max: usize) -> bool {
        if self.bytes() <= max {
            return false;
        }
        let slots = self.of.len();
        *self = Self::new(slots / 2);
        true
    }

    /// The index of wrap disc `k`'s list in sense `ccw`, and whether it was created
    /// (empty, no ring visited) by this call because the cache had none.
    pub(super) fn list_of(&mut self, scene: &Scene, k: u32, ccw: bool) -> (u32, bool) {
        let slot = k as usize * 2 + usize::from(ccw);
        if self.of[slot] != NONE {
            return (self.of[slot], false);
        }
        let d = &scene.discs[k as usize];
        let li = self.lists.len() as u32;
        self.of[slot] = li;
        self.lists
            .push(TanList::new(scene, (d.center, d.radius, ccw), k));
        (li, true)
    }

    pub(super) fn new(discs: usize) -> Self {
        Self {
            of: vec![NONE; 2 * discs],
            lists: Vec::new(),
            cands: Vec::new(),
            spans: Vec::new(),
            points: Vec::new(),
            stamp: 0,
        }
    }

    /// Make the lists those of `scene` after an obstacle was added
    /// ([`Scene::add_last`], its discs and the `extra` rings of their radius), as if
    /// built on it: a list that has visited one of the discs' bucket cells, or comes
    /// within `extra` rings of it (whose tangents and coverage it would change), is
    /// dropped, to be built again when next needed; a list that has not would find
    /// them in a ring still to visit, so it stays, but every tangent of it judged clear
    /// that meets the obstacle's zone is judged again by the search. (A tangent judged
    /// blocked stays so: an obstacle added blocks, it never clears.) The lists dropped.
    pub(super) fn note_added(&mut self, scene: &Scene, changed: &Changed) -> usize {
        self.of.resize(2 * scene.discs.len(), NONE);
        self.note(scene, changed, CLEAR)
    }

    /// Make the lists those of `scene` after an obstacle was taken away
    /// ([`Scene::remove`]): a list whose visited square, grown by the largest wrap
    /// radius, meets the obstacle's zone is dropped (it may hold a tangent to its
    /// discs or bins they closed, or have left out a tangent whose end the obstacle
    /// made unclear: such an end lies on a visited disc's circle); any other stays,
    /// every tangent of it judged blocked that meets the zone judged again (it may be
    /// clear now). The lists dropped.
    pub(super) fn note_removed(&mut self, scene: &Scene, changed: &Changed) -> usize {
        self.note(scene, changed, BLOCKED)
    }

    /// The lists the change reaches ([`TanList::note_changed`]) dropped, the verdicts
    /// `stale` of the others' tangents that meet the zone reset: the lists dropped.
    fn note(&mut self, scene: &Scene, changed: &Changed, stale: u8) -> usize {
        let cells: Vec<(usize, usize)> = changed
            .discs
            .iter()
            .map(|&k| scene.grid.cell(scene.discs[k as usize].center))
            .collect();
        let mut dropped = 0;
        for list in &mut self.lists {
            if list.rings == 0 {
                continue; // dropped before
            }
            if list.note_changed(scene, (&cells, changed), stale) {
                // the source disc's slot: lists of the cache all have one
                let slot = list.skip as usize * 2 + usize::from(list.ccw);
                self.of[slot] = NONE;
                *list = TanList::dropped();
                dropped += 1;
            }
        }
        let before = self.points.len();
        self.points
            .retain_mut(|p| !p.list.note_changed(scene, (&cells, changed), stale));
        dropped + (before - self.points.len())
    }
}

impl TanList {
    /// [`ListCache::note_added`] (`stale` = `CLEAR`) and [`ListCache::note_removed`]
    /// (`stale` = `BLOCKED`) for this list (visited at least one ring): true when it
    /// must be dropped (an addition: it visited one of the bucket `cells` of the
    /// changed discs, or comes within the change's `extra` rings of one; a removal:
    /// its visited square grown by [`Scene::max_wrap`] meets the zone); else every
    /// tangent whose verdict is `stale` and that meets the change's zone is judged
    /// again.
    fn note_changed(
        &mut self,
        scene: &Scene,
        (cells, changed): (&[(usize, usize)], &Changed),
        stale: u8,
    ) -> bool {
        let (li, lj) = scene.grid.cell(self.center);
        let reached = if stale == BLOCKED {
            let (lo, hi) = self.visited_box(scene, scene.max_wrap);
            changed.zone.meets_box(lo, hi)
        } else {
            cells
                .iter()
                .any(|&(ci, cj)| ci.abs_diff(li).max(cj.abs_diff(lj)) < self.rings + changed.extra)
        };
        if reached {
            return true;
        }
        // every tangent lies within its length and the source's radius of the centre
        if changed.zone.dist_point(self.center) > self.longest + self.radius {
            return false;
        }
        for (t, seg) in self.tans.iter().zip(&mut self.seg) {
            if *seg == stale && changed.zone.meets(t.from, t.to) {
                *seg = UNKNOWN;
            }
        }
        false
    }
}

impl TanList {
    /// The box of the bucket cells this list has visited, grown by `by` (unbounded on
    /// a side where the square reaches the grid's border: a border cell also holds the
    /// centres clamped into it).
    fn visited_box(&self, scene: &Scene, by: f64) -> (Point, Point) {
        let g = &scene.grid;
        let (li, lj) = g.cell(self.center);
        let r = self.rings.saturating_sub(1);
        let side = |c: usize, n: usize| {
            let lo = if c <= r {
                f64::NEG_INFINITY
            } else {
                (c - r) as f64 * g.size - by
            };
            let hi = if c + r + 1 >= n {
                f64::INFINITY
            } else {
                (c + r + 1) as f64 * g.size + by
            };
            (lo, hi)
        };
        let ((x0, x1), (y0, y1)) = (side(li, g.nx), side(lj, g.ny));
        (Point::new(x0, y0), Point::new(x1, y1))
    }

    /// The empty stand-in of a list dropped from the cache (its memory given back).
    fn dropped() -> Self {
        Self {
            center: Point::new(0.0, 0.0),
            radius: 0.0,
            ccw: true,
            skip: NONE,
            tans: Vec::new(),
            seg: Vec::new(),
            wall: false,
            rings: 0,
            longest: 0.0,
            diverged: false,
            build: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{random_scene as scene, SplitMix64 as Rng};

    /// A scene of `n` obstacles whose centres all lie inside the `w x w`
    /// workspace (so the bucket grid's cells hold their own centres and rings are
    /// visited by sectors): points, circles of a few radii, and some polygons.
    fn inside_scene(rng: &mut Rng, w: f64, n: usize, c: f64) -> Environment {
        let mut obstacles = Vec::new();
        for _ in 0..n {
            let center = Point::new(rng.range(0.0, w), rng.range(0.0, w));
            let kind = rng.unit();
            if kind < 0.08 {
                let r = rng.range(5.0, 40.0);
                let k = 3 + (rng.unit() * 4.0) as usize;
                let v: Vec<Point> = (0..k)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / k as f64;
                        let p = center + Point::from_angle(a) * r;
                        Point::new(p.x.clamp(0.0, w * 0.999), p.y.clamp(0.0, w * 0.999))
                    })
                    .collect();
                let poly = crate::geometry::Polygon::new(v);
                if poly.is_simple() {
                    obstacles.push(crate::env::Obstacle::Polygon(poly));
                }
            } else {
                let radius = if kind < 0.6 {
                    0.0
                } else {
                    rng.range(0.0, 30.0)
                };
                obstacles.push(crate::env::Obstacle::Circle { center, radius });
            }
        }
        Environment::new(w, w, c, obstacles).expect("valid scene")
    }

    /// A list's source for the tests: a point of the `w x w` workspace (a fifth of the
    /// time) or a wrap disc of `sc` in a random sense (`None`: the disc drawn only blocks).
    fn random_source(rng: &mut Rng, sc: &Scene, w: f64) -> Option<((Point, f64, bool), u32)> {
        let id = (rng.unit() * sc.discs.len() as f64) as usize;
        if rng.unit() < 0.2 {
            let p = Point::new(rng.range(0.0, w), rng.range(0.0, w));
            Some(((p, 0.0, true), NONE))
        } else if sc.discs[id].wraps {
            let d = sc.discs[id];
            Some(((d.center, d.radius, rng.unit() < 0.5), id as u32))
        } else {
            None
        }
    }

    /// The tangents of a complete list, in an order that does not depend on the
    /// order the rings' cells were visited in.
    fn complete(list: &mut TanList, env: &Environment, sc: &Scene) -> Vec<(u32, bool, u64, u8)> {
        let (mut cands, mut spans) = (Vec::new(), Vec::new());
        while list.build.is_some() {
            list.extend(env, sc, &mut cands, &mut spans);
        }
        let mut out: Vec<_> = list
            .tans
            .iter()
            .zip(&list.seg)
            .map(|(t, &seg)| (t.to_disc, t.to_ccw, t.len.to_bits(), seg))
            .collect();
        out.sort_unstable();
        out
    }

    #[test]
    fn rings_by_sectors_keep_every_list_as_whole_rings_do() {
        // the same tangents, the same judgement and the same wall flag as when every
        // ring is visited whole; on sparse sites (far rings, few open bins) and dense ones
        let mut rng = Rng(23);
        let (mut lists, mut sectored) = (0, 0);
        for i in 0..24 {
            let (w, n, c) = match i % 3 {
                0 => (3200.0, 1024, 20.0),
                1 => (1600.0, 1024, rng.range(2.0, 20.0)),
                _ => (800.0, 120, rng.range(5.0, 30.0)),
            };
            let env = inside_scene(&mut rng, w, n, c);
            let sc = Scene::build(&env, 0.0);
            let mut whole = sc.clone();
            whole.sectors = false;
            assert!(!sc.grid.outside);
            for _ in 0..12 {
                let Some((src, skip)) = random_source(&mut rng, &sc, w) else {
                    continue;
                };
                let mut a = TanList::new(&sc, src, skip);
                let mut b = TanList::new(&whole, src, skip);
                let (ta, tb) = (complete(&mut a, &env, &sc), complete(&mut b, &env, &whole));
                assert_eq!(ta, tb, "scene {i}, source {src:?}");
                assert_eq!(a.wall, b.wall, "scene {i}, source {src:?}");
                lists += 1;
                let mut spans = Vec::new();
                let mut wanted = [0u64; BINS / 64];
                wanted[0] = 1;
                sectored += usize::from(sc.ring_spans((src.0, src.1), 8, &wanted, &mut spans));
            }
        }
        assert!(
            lists > 150 && sectored > 50,
            "{lists} lists, {sectored} by sectors"
        );
    }

    #[test]
    fn tangent_from_the_ring_visit_is_bitangent_bit_for_bit() {
        // every sense pair, points and circles, near-tangent and far discs: the same
        // segment (or none) as `bitangent::tangent` from the centres
        use super::super::bitangent::{tangent, OrientedCircle};
        let mut rng = Rng(29);
        let mut some = 0;
        for i in 0..20_000 {
            let a = Point::new(rng.range(-1e3, 1e3), rng.range(-1e3, 1e3));
            let b = a + Point::from_angle(rng.range(-3.2, 3.2)) * rng.range(1e-3, 3e3);
            let ra = if i % 5 == 0 {
                0.0
            } else {
                rng.range(0.0, 50.0)
            };
            let rb = if i % 7 == 0 {
                1e-10
            } else {
                rng.range(0.0, 50.0)
            };
            let (ccw, to_ccw) = (rng.unit() < 0.5, rng.unit() < 0.5);
            let v = b - a;
            let d = v.norm();
            let inv_d = 1.0 / d;
            let cand = Cand {
                disc: 0,
                vh: v * inv_d,
                d,
                inv_d,
                center: b,
                radius: rb,
            };
            let (s, sb) = (if ccw { ra } else { -ra }, if to_ccw { rb } else { -rb });
            let mine = tangent_to((a, ra, s), &cand, (b, rb, sb));
            let theirs = tangent(
                &OrientedCircle::new(a, ra, ccw),
                &OrientedCircle::new(b, rb, to_ccw),
            );
            let bits = |t: Option<TangentSegment>| {
                t.map(|t| [t.from.x, t.from.y, t.to.x, t.to.y].map(f64::to_bits))
            };
            assert_eq!(
                bits(mine),
                bits(theirs),
                "{a:?} {ra} {ccw} {b:?} {rb} {to_ccw}"
            );
            some += usize::from(mine.is_some());
        }
        assert!(some > 10_000, "{some}");
    }

    /// The clear tangents of a complete list: those not judged blocked whose segment
    /// the environment finds clear, in an order that does not depend on the visit.
    fn clear_tangents(list: &TanList, env: &Environment) -> Vec<(u32, bool, u64)> {
        let mut out: Vec<_> = list
            .tans
            .iter()
            .zip(&list.seg)
            .filter(|(t, &seg)| seg != BLOCKED && env.segment_clear(t.from, t.to))
            .map(|(t, _)| (t.to_disc, t.to_ccw, t.len.to_bits()))
            .collect();
        out.sort_unstable();
        out
    }

    #[test]
    fn lists_grown_by_words_hold_the_clear_tangents_of_one_go() {
        // a list grown word by word towards a goal, the least bound first (as the
        // search grows it), holds the same clear tangents as one built in one go, and
        // every bound it gave holds for the tangents it gained later; on sparse sites
        // (far rings, most words apart), dense ones and small ones, from discs and
        // points
        let mut rng = Rng(31);
        let (mut lists, mut apart, mut checked, mut walls_apart) = (0, 0, 0, 0);
        for i in 0..WORD_SCENES {
            let (w, n, c) = match i % 3 {
                0 => (3200.0, 1024, rng.range(2.0, 20.0)),
                1 => (1600.0, 1024, rng.range(2.0, 20.0)),
                _ => (800.0, 120, rng.range(5.0, 30.0)),
            };
            let env = inside_scene(&mut rng, w, n, c);
            let sc = Scene::build(&env, 0.0);
            let (mut cands, mut spans) = (Vec::new(), Vec::new());
            for _ in 0..12 {
                let Some((src, skip)) = random_source(&mut rng, &sc, w) else {
                    continue;
                };
                let goal = Point::new(rng.range(0.0, w), rng.range(0.0, w));
                let mut a = TanList::new(&sc, src, skip);
                for _ in 0..FIRST_RINGS {
                    a.extend(&env, &sc, &mut cands, &mut spans);
                }
                let mut bound = f64::NEG_INFINITY;
                while a.build.is_some() {
                    bound = bound.max(a.bound(&sc, goal));
                    let before = a.tans.len();
                    a.extend_toward(&env, &sc, goal, &mut cands, &mut spans);
                    for t in &a.tans[before..] {
                        assert!(t.len + t.to.dist(goal) >= bound - 1e-9);
                        checked += 1;
                    }
                }
                let mut b = TanList::new(&sc, src, skip);
                complete(&mut b, &env, &sc);
                assert_eq!(
                    clear_tangents(&a, &env),
                    clear_tangents(&b, &env),
                    "scene {i}, source {src:?}, goal {goal:?}"
                );
                assert!(!b.diverged);
                // the edge's part as a build in one go judges it
                let whole = a.built_whole(&env, &sc, &mut cands, &mut spans);
                assert_eq!(whole.wall, b.wall);
                assert_eq!(clear_tangents(&whole, &env), clear_tangents(&b, &env));
                walls_apart += usize::from(a.wall != b.wall);
                lists += 1;
                apart += usize::from(a.diverged);
            }
        }
        assert!(
            lists > 3000 && apart > 1000 && checked > 10_000,
            "{lists} lists, {apart} grown apart, {checked} bounds checked"
        );
        // the edge's part can differ from a build in one go's (2 of these lists):
        // so an exhausted search judges it with one (`Search::finish_list`)
        assert!(walls_apart > 0, "{walls_apart}");
    }

    /// Scenes of [`lists_grown_by_words_hold_the_clear_tangents_of_one_go`].
    const WORD_SCENES: usize = 400;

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
            let (mut cands, mut spans) = (Vec::new(), Vec::new());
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
                list.extend(&env, &sc, &mut cands, &mut spans);
                let mut bound = f64::NEG_INFINITY;
                while list.build.is_some() {
                    // each bound holds for every tangent added later, not only next
                    bound = bound.max(list.bound(&sc, goal));
                    let before = list.tans.len();
                    list.extend(&env, &sc, &mut cands, &mut spans);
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
}
