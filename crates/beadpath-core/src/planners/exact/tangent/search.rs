//! The search: lazy A* with partial expansion over the tangent graph, its heap entry
//! and reached-state records, the hasher of the state keys, and the path rebuilt from the
//! records (segments and arcs).

use super::bitangent::{tangent, OrientedCircle};
use super::lists::{ListCache, Tan, TanList, BLOCKED, CLEAR, FIRST_RINGS, UNKNOWN};
use super::queue::Queue;
use super::scene::{OnDisc, Scene};
use crate::env::{arc_bbox, Environment};
use crate::geometry::{Arc, Point};
use crate::path::{Element, Toolpath};
use crate::planners::heap::HeapEntry;
use crate::planning::PlanStats;
use std::collections::{HashMap, HashSet};
use std::f64::consts::TAU;
use std::hash::{BuildHasherDefault, Hasher};

/// Pops between two looks at the termination condition.
pub(super) const STOP_CHECK_EVERY: u64 = 256;

/// A reached state: the arrival point on a disc, and how it was reached.
#[derive(Clone, Copy, Debug)]
pub(super) struct Record {
    pub(super) disc: u32,
    pub(super) ccw: bool,
    pub(super) theta: f64,
    /// Index of the parent record (`NONE` for the start).
    pub(super) parent: u32,
    /// Signed sweep of the arc on the parent's disc before the segment.
    pub(super) sweep: f64,
    pub(super) from: Point,
    pub(super) to: Point,
    pub(super) g: f64,
}

/// What a heap entry stands for: a tangent `idx` of list `list` leaving record
/// `parent` (the entry's `tie` the state it reaches), or, with `tie == CONTINUE`, the
/// tangents of `list` from `idx` on that `parent` has not pushed yet (the entry's `f` a
/// lower bound on their `f`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Step {
    pub(super) parent: u32,
    /// Signed sweep of the arc on the parent's disc before the segment.
    pub(super) sweep: f64,
    pub(super) list: u32,
    pub(super) idx: u32,
    /// The [`Queue`] group the entry waited in, or `NONE`.
    pub(super) group: u32,
}

/// A heap entry of the search: the shared [`HeapEntry`] keyed by the state reached
/// (smaller key first among equal `(f, g)`, deterministic). `f` may be negative (a
/// continuation's bound), so entries are built by [`HeapEntry::new`].
pub(super) type Entry = HeapEntry<u64, Step>;

/// The `tie` of a continuation entry.
pub(super) const CONTINUE: u64 = u64::MAX;
/// `Step::list` of the lists of one search (the starts', `Search::local`) from
/// here on: `LOCAL + i`. The cache never holds this many lists.
pub(super) const LOCAL: u32 = 1 << 31;
/// `Step::list` of the point start's list.
pub(super) const START_LIST: u32 = LOCAL;
/// `Step::list` of a goal tangent (in `Search::goal_tans`).
pub(super) const GOAL_LIST: u32 = u32::MAX;

/// Multiply-shift hasher for the `u64` state keys.
#[derive(Default)]
pub(super) struct KeyHasher(pub(super) u64);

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

pub(super) type KeyBuild = BuildHasherDefault<KeyHasher>;

pub(super) const NONE: u32 = u32::MAX;

/// Outcome of one search.
pub(super) enum Outcome {
    Found(Toolpath),
    Exhausted {
        /// Obstacles the search ran along, or that blocked the vertex's rays.
        enclosing: Vec<u32>,
        wall: bool,
        /// States reached: the size of the vertex's region.
        reached: usize,
    },
    Stopped,
    /// More states were reached than [`Search::max_records`] allows.
    Capped,
    /// Every path left is longer than [`Search::max_f`].
    Longer,
    /// The search's memory outgrew [`MAX_SEARCH_BYTES`]: the bytes it held.
    TooBig(usize),
}

/// A search between two calls of [`Search::run`].
pub(super) struct RunState {
    heap: Queue,
    closed: HashSet<u64, KeyBuild>,
    seg_ok: HashMap<u64, bool, KeyBuild>,
    records: Vec<Record>,
    /// The record to expand before the next pop.
    to_expand: Option<u32>,
    pops: u64,
    /// Per wrap disc and sense (`disc * 2 + ccw`): the records on it expanded so far
    /// (see [`Search::dominated`]).
    expanded: HashMap<u32, Vec<u32>, KeyBuild>,
}

/// Most arcs [`Search::dominated`] checks for one record.
const DOMINANCE_ARCS: usize = 4;

/// Most memory one search may hold (heap, records, closed set, segment verdicts),
/// looked at with the termination: a dense scene (10^6 circles) otherwise grows the
/// heap until the allocator aborts the process.
pub(super) const MAX_SEARCH_BYTES: usize = 512 << 20;

/// One A* search over the tangent graph from `start` to `goal`.
///
/// Partial expansion: popping a state pushes the tangents its list holds so far
/// and a continuation keyed by a lower bound on the `f` of the rest
/// ([`TanList::bound`]); popping the continuation grows the list by a ring and
/// does the same again. A state is therefore popped only after every entry,
/// pushed or not yet, with a smaller `f`: the search is exactly A*.
pub(super) struct Search<'a> {
    pub(super) env: &'a Environment,
    pub(super) scene: &'a Scene,
    pub(super) start: Point,
    pub(super) goal: Point,
    /// The lists kept across searches, lent to this one (handed back, or on to the
    /// other direction of a race, by moving them out).
    pub(super) lists: ListCache,
    /// The heap, records and closed set between two calls of [`Search::run`]: a
    /// capped search resumes where it stopped.
    pub(super) state: Option<Box<RunState>>,
    /// The lists of this search only besides the point start's: per circle of
    /// `start_on`, one per sense (slot `1 + 2 j + ccw`, at index `slot - 1`).
    pub(super) local: Vec<Option<TanList>>,
    /// The point start's list (slot `0` of the lists of this search), kept apart so
    /// that a search with no circle in `start_on` allocates no vector.
    pub(super) start_list: Option<TanList>,
    /// The wrap discs whose circle the start lies on (see [`OnDisc`]).
    pub(super) start_on: Vec<OnDisc>,
    /// The wrap discs whose circle the goal lies on.
    pub(super) goal_on: Vec<OnDisc>,
    /// The number of state ids (discs, the two points, the circles of `start_on` and
    /// `goal_on`): the radix of [`Search::key`].
    pub(super) ids: u64,
    /// The goal tangents pushed, one per expanded record at most.
    pub(super) goal_tans: Vec<Tan>,
    pub(super) stats: PlanStats,
    pub(super) wall: bool,
    pub(super) start_cover: Vec<u32>,
    /// Most bytes the search may hold ([`MAX_SEARCH_BYTES`]; lowered by tests).
    pub(super) max_bytes: usize,
    /// Most states the search may reach before it answers [`Outcome::Capped`] (the
    /// race of the two directions, see the planner).
    pub(super) max_records: usize,
    /// Most length of the paths looked for: a popped entry whose `f` (a lower bound of
    /// every path through it) is larger ends the search with [`Outcome::Longer`].
    pub(super) max_f: f64,
}

impl<'a> Search<'a> {
    pub(super) fn new(
        env: &'a Environment,
        scene: &'a Scene,
        lists: ListCache,
        start: Point,
        goal: Point,
    ) -> Self {
        let (start_on, goal_on) = (scene.on_discs(start), scene.on_discs(goal));
        let ids = (scene.discs.len() + 2 + start_on.len() + goal_on.len()) as u64;
        Self {
            env,
            scene,
            start,
            goal,
            lists,
            state: None,
            local: Vec::new(),
            start_list: None,
            start_on,
            goal_on,
            ids,
            goal_tans: Vec::new(),
            stats: PlanStats::default(),
            wall: false,
            start_cover: Vec::new(),
            max_bytes: MAX_SEARCH_BYTES,
            max_records: usize::MAX,
            max_f: f64::INFINITY,
        }
    }

    pub(super) fn start_id(&self) -> u32 {
        self.scene.discs.len() as u32
    }

    pub(super) fn goal_id(&self) -> u32 {
        self.scene.discs.len() as u32 + 1
    }

    /// The circle of an end on a disc: `start_on` from `goal_id() + 1` on, then
    /// `goal_on`.
    fn on(&self, id: u32) -> &OnDisc {
        let j = (id - self.goal_id() - 1) as usize;
        self.start_on
            .get(j)
            .unwrap_or_else(|| &self.goal_on[j - self.start_on.len()])
    }

    /// True for the id of a circle of `goal_on`.
    fn is_goal_on(&self, id: u32) -> bool {
        id > self.goal_id() + self.start_on.len() as u32
    }

    /// The id of `start_on[j]` (`goal == false`) or of `goal_on[j]`.
    fn on_id(&self, goal: bool, j: usize) -> u32 {
        let skip = if goal { self.start_on.len() } else { 0 };
        self.goal_id() + 1 + (skip + j) as u32
    }

    pub(super) fn circle(&self, id: u32) -> (Point, f64) {
        if (id as usize) < self.scene.discs.len() {
            let d = &self.scene.discs[id as usize];
            (d.center, d.radius)
        } else if id == self.start_id() {
            (self.start, 0.0)
        } else if id == self.goal_id() {
            (self.goal, 0.0)
        } else {
            let e = self.on(id);
            (e.center, e.radius)
        }
    }

    /// The obstacle behind a state's disc.
    fn obstacle_of(&self, id: u32) -> u32 {
        if (id as usize) < self.scene.discs.len() {
            self.scene.discs[id as usize].obstacle
        } else {
            self.scene.discs[self.on(id).disc as usize].obstacle
        }
    }

    pub(super) fn in_ws(&self, p: Point) -> bool {
        self.env.in_workspace(p)
    }

    pub(super) fn list(&self, li: u32) -> &TanList {
        if li >= LOCAL {
            let slot = (li - LOCAL) as usize;
            let list = if slot == 0 {
                &self.start_list
            } else {
                &self.local[slot - 1]
            };
            list.as_ref().expect("a start's list is built first")
        } else {
            &self.lists.lists[li as usize]
        }
    }

    /// Grow list `li` by a ring (when it is not complete yet): in every direction, or
    /// (`toward`, a list of the cache) in the word of bins whose tangents still
    /// missing can be the shortest towards the goal ([`TanList::extend_toward`]).
    pub(super) fn extend(&mut self, li: u32, toward: bool) {
        let (env, scene, goal) = (self.env, self.scene, self.goal);
        let (cands, spans) = (&mut self.lists.cands, &mut self.lists.spans);
        let list = if li >= LOCAL {
            let slot = (li - LOCAL) as usize;
            let list = if slot == 0 {
                &mut self.start_list
            } else {
                &mut self.local[slot - 1]
            };
            list.as_mut().expect("a start's list is built first")
        } else {
            &mut self.lists.lists[li as usize]
        };
        let done = if toward && li < LOCAL {
            list.extend_toward(env, scene, goal, cands, spans)
        } else {
            list.extend(env, scene, cands, spans)
        };
        if let Some(b) = done {
            if li == START_LIST {
                self.start_cover = b.cov.by.map(Vec::from).unwrap_or_default();
            }
        }
        // (a list built by words judges the edge's part at the end, `Search::walls`)
        self.wall |= list.wall && !list.diverged;
    }

    /// Complete list `li` (the graph is exhausted), and take the workspace edge's part in
    /// it as a build in one go judges it: a list of the cache built by words
    /// ([`TanList::diverged`]) is replaced by one built so (the same tangents; which of
    /// those the search has judged is forgotten), so that the edge's part, and the
    /// reason of an enclosed vertex, do not depend on the order the search grew it in.
    fn finish_list(&mut self, li: u32) {
        while self.list(li).build.is_some() {
            self.extend(li, false);
        }
        if li < LOCAL && self.list(li).diverged {
            let (cands, spans) = (&mut self.lists.cands, &mut self.lists.spans);
            let list =
                self.lists.lists[li as usize].built_whole(self.env, self.scene, cands, spans);
            self.wall |= list.wall;
            self.lists.lists[li as usize] = list;
        }
    }

    /// The tangent list of `(id, ccw)`, created (and grown by `FIRST_RINGS`) when
    /// first needed.
    pub(super) fn ensure_list(&mut self, id: u32, ccw: bool) -> u32 {
        let (c, r) = self.circle(id);
        let li = if (id as usize) >= self.scene.discs.len() {
            // the point start (slot 0) or a circle of `start_on` (one slot per sense)
            let (slot, skip) = if id == self.start_id() {
                (0, NONE)
            } else {
                let j = (id - self.goal_id() - 1) as usize;
                (1 + 2 * j + usize::from(ccw), self.start_on[j].disc)
            };
            if slot > 0 && self.local.len() < slot {
                self.local.resize_with(slot, || None);
            }
            let li = LOCAL + slot as u32;
            if slot == 0 && self.start_list.is_none() {
                // the point's list as the last search from it left it
                if let Some((list, cover)) = self.lists.take_point(self.start) {
                    self.start_list = Some(list);
                    self.start_cover = cover;
                }
            }
            let list = if slot == 0 {
                &mut self.start_list
            } else {
                &mut self.local[slot - 1]
            };
            if list.is_none() {
                *list = Some(TanList::new(self.scene, (c, r, ccw), skip));
                for _ in 0..FIRST_RINGS {
                    self.extend(li, false);
                }
            }
            li
        } else {
            let (li, created) = self.lists.list_of(self.scene, id, ccw);
            if created {
                for _ in 0..FIRST_RINGS {
                    self.extend(li, false);
                }
            }
            li
        };
        let list = self.list(li);
        self.wall |= list.wall && !list.diverged;
        li
    }

    /// Hand the point start's list (and its cover) to `cache` for the next search
    /// from the same point ([`ListCache::keep_point`]).
    pub(super) fn give_start(&mut self, cache: &mut ListCache) {
        if let Some(list) = self.start_list.take() {
            cache.keep_point(self.start, list, std::mem::take(&mut self.start_cover));
        }
    }

    /// The tangent from `(c, r, ccw)` to the goal, if it exists and has clear ends.
    pub(super) fn goal_tangent(&mut self, c: Point, r: f64, ccw: bool) -> Option<Tan> {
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

    /// The tangents from `(c, r, ccw)` to the circles of `goal_on`, in both senses,
    /// with clear ends; and, from the disc of a circle of `goal_on` (or a circle of
    /// `start_on` on it), the arc along it (closed by the radial step between the two
    /// circles, at most the band of [`Scene::on_discs`]).
    fn goal_circle_tangents(&mut self, id: u32, (c, r, ccw): (Point, f64, bool)) {
        for j in 0..self.goal_on.len() {
            let e = self.goal_on[j];
            let to_id = self.on_id(true, j);
            if c == e.center {
                if id != self.start_id() {
                    // on the goal's disc (reached by a tangent, or a start on it): along
                    // it to the goal's angle, then the radial step of at most the band
                    // of `Scene::on_discs` (none when it is within half the join
                    // tolerance: the arc then ends on the goal)
                    let phi = (self.goal - c).angle();
                    let end = c + Point::new(phi.cos(), phi.sin()) * r;
                    let from = if end.dist(self.goal) <= 0.5 * crate::structure::JOIN_TOL {
                        self.goal
                    } else {
                        end
                    };
                    self.goal_tans.push(Tan {
                        to_disc: self.goal_id(),
                        to_ccw: true,
                        phi,
                        from,
                        to: self.goal,
                        len: end.dist(self.goal),
                    });
                }
                continue;
            }
            for to_ccw in [true, false] {
                let Some(t) = tangent(
                    &OrientedCircle::new(c, r, ccw),
                    &OrientedCircle::new(e.center, e.radius, to_ccw),
                ) else {
                    continue;
                };
                if !(self.in_ws(t.from) && self.in_ws(t.to)) {
                    self.wall = true;
                    continue;
                }
                if !(self.env.point_clear(t.from) && self.env.point_clear(t.to)) {
                    continue;
                }
                self.goal_tans.push(Tan {
                    to_disc: to_id,
                    to_ccw,
                    phi: if r > 0.0 { (t.from - c).angle() } else { 0.0 },
                    from: t.from,
                    to: t.to,
                    len: t.length(),
                });
            }
        }
    }

    /// Expand record `ri`: push its tangents (a continuation for the rest of its
    /// list) and those to the goal; a state on a circle of `goal_on` has one
    /// successor, the arc along it to the goal.
    #[inline]
    fn expand(&mut self, heap: &mut Queue, (ri, rec): (u32, &Record)) {
        self.stats.expansions += 1;
        let first_goal = self.goal_tans.len();
        if self.is_goal_on(rec.disc) {
            self.goal_tans.push(Tan {
                to_disc: self.goal_id(),
                to_ccw: true,
                phi: (self.goal - self.on(rec.disc).center).angle(),
                from: self.goal,
                to: self.goal,
                len: 0.0,
            });
        } else {
            let (c, r) = self.circle(rec.disc);
            let li = self.ensure_list(rec.disc, rec.ccw);
            if let Some(t) = self.goal_tangent(c, r, rec.ccw) {
                self.goal_tans.push(t);
            }
            if !self.goal_on.is_empty() {
                self.goal_circle_tangents(rec.disc, (c, r, rec.ccw));
            }
            self.push_list(heap, (ri, rec), (li, 0));
        }
        for idx in first_goal..self.goal_tans.len() {
            self.push(heap, (ri, rec), (GOAL_LIST, idx as u32));
        }
    }

    pub(super) fn tan(&self, li: u32, idx: u32) -> Tan {
        if li == GOAL_LIST {
            self.goal_tans[idx as usize]
        } else {
            self.list(li).tans[idx as usize]
        }
    }

    /// The state key of a tangent from `(from, from_ccw)` to `(to, to_ccw)`.
    pub(super) fn key(&self, from: u32, from_ccw: bool, to: u32, to_ccw: bool) -> u64 {
        let m = self.ids;
        ((u64::from(from) * 2 + u64::from(from_ccw)) * m + u64::from(to)) * 2 + u64::from(to_ccw)
    }

    /// Push the successor of record `ri` along tangent `idx` of list `li`.
    ///
    /// A state already closed is pushed too: the pop skips it (the heap never pops an
    /// entry before one of smaller `f`, so the order of the others is the same as when
    /// it was left out, and a push need not look up the closed set).
    pub(super) fn push(
        &mut self,
        heap: &mut Queue,
        (ri, rec): (u32, &Record),
        (li, idx): (u32, u32),
    ) {
        let t = self.tan(li, idx);
        let (_, r) = self.circle(rec.disc);
        let key = self.key(rec.disc, rec.ccw, t.to_disc, t.to_ccw);
        self.stats.edges += 1;
        heap.push(successor((ri, rec, r), (li, idx, &t), key, self.goal));
    }

    /// Push the tangents of list `li` from `from` on, leaving record `ri`, and a
    /// continuation when the list is not complete.
    pub(super) fn push_list(
        &mut self,
        heap: &mut Queue,
        (ri, rec): (u32, &Record),
        (li, from): (u32, u32),
    ) {
        let (_, r) = self.circle(rec.disc);
        let goal = self.goal;
        // the state keys of this record's successors: `base + to * 2 + to_ccw`
        let base = (u64::from(rec.disc) * 2 + u64::from(rec.ccw)) * self.ids * 2;
        let list = self.list(li);
        let n = list.tans.len() as u32;
        let group = heap.open();
        for (idx, t) in list.tans.iter().enumerate().skip(from as usize) {
            let key = base + u64::from(t.to_disc) * 2 + u64::from(t.to_ccw);
            heap.add(successor((ri, rec, r), (li, idx as u32, t), key, goal));
        }
        heap.close(group);
        self.stats.edges += u64::from(n.saturating_sub(from));
        let bound = self.list(li).bound(self.scene, self.goal);
        if bound < f64::INFINITY {
            heap.push(Entry::new(
                rec.g + bound,
                rec.g,
                CONTINUE,
                Step {
                    parent: ri,
                    sweep: 0.0,
                    list: li,
                    idx: n,
                    group: NONE,
                },
            ));
        }
    }

    /// Run the search until an answer, or until it reaches more than
    /// [`Search::max_records`] states ([`Outcome::Capped`]): called again (with a
    /// larger cap), it goes on from there, as a search run with the larger cap from
    /// the start would.
    pub(super) fn run(&mut self, term: &crate::planning::Termination) -> Outcome {
        let mut st = match self.state.take() {
            Some(st) => st,
            None => self.begin(),
        };
        let outcome = self.advance(&mut st, term);
        self.state = Some(st);
        outcome
    }

    /// The search's first state: the start's records, those on a circle expanded.
    fn begin(&mut self) -> Box<RunState> {
        let mut st = Box::new(RunState {
            heap: Queue::with_capacity(256),
            closed: HashSet::default(),
            seg_ok: HashMap::default(),
            records: vec![Record {
                disc: self.start_id(),
                ccw: true,
                theta: 0.0,
                parent: NONE,
                sweep: 0.0,
                from: self.start,
                to: self.start,
                g: 0.0,
            }],
            to_expand: Some(0),
            pops: 0,
            expanded: HashMap::default(),
        });
        // a start on a wrap disc's circle may also leave along it, in either sense
        for j in 0..self.start_on.len() {
            let theta = (self.start - self.start_on[j].center).angle();
            for ccw in [true, false] {
                st.records.push(Record {
                    disc: self.on_id(false, j),
                    ccw,
                    theta,
                    ..st.records[0]
                });
            }
        }
        for ri in 1..st.records.len() as u32 {
            let rec = st.records[ri as usize];
            self.expand(&mut st.heap, (ri, &rec));
        }
        st
    }

    fn advance(&mut self, st: &mut RunState, term: &crate::planning::Termination) -> Outcome {
        let RunState {
            heap,
            closed,
            seg_ok,
            records,
            to_expand,
            pops,
            expanded,
        } = st;
        loop {
            if let Some(ri) = to_expand.take() {
                let rec = records[ri as usize];
                if (rec.disc as usize) < self.scene.discs.len() {
                    let on = expanded
                        .entry(rec.disc * 2 + u32::from(rec.ccw))
                        .or_default();
                    if !self.dominated(&rec, on, records) {
                        on.push(ri);
                        self.expand(heap, (ri, &rec));
                    }
                } else {
                    self.expand(heap, (ri, &rec));
                }
            }
            let Some(e) = heap.pop() else {
                // the graph is exhausted: finish the lists of the states reached, so
                // that what took part (the workspace edge, the start's blockers) is
                // judged on complete lists
                for rec in records.iter() {
                    if self.is_goal_on(rec.disc) {
                        continue; // no list of its own
                    }
                    let li = if (rec.disc as usize) >= self.scene.discs.len() {
                        self.ensure_list(rec.disc, rec.ccw)
                    } else {
                        match self.lists.of[(rec.disc * 2 + u32::from(rec.ccw)) as usize] {
                            NONE => continue, // not expanded (cannot happen here)
                            li => li,
                        }
                    };
                    self.finish_list(li);
                }
                let mut enclosing: Vec<u32> = records
                    .iter()
                    .skip(1)
                    .map(|r| self.obstacle_of(r.disc))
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
            if e.f() > self.max_f {
                return Outcome::Longer;
            }
            *pops += 1;
            if pops.is_multiple_of(STOP_CHECK_EVERY) {
                if term.should_stop() {
                    return Outcome::Stopped;
                }
                // capacities: what is allocated, not what is used
                let bytes = heap.bytes()
                    + records.capacity() * std::mem::size_of::<Record>()
                    + (closed.capacity() + seg_ok.capacity()) * 2 * std::mem::size_of::<u64>();
                if bytes > self.max_bytes {
                    return Outcome::TooBig(bytes);
                }
            }
            if e.tie == CONTINUE {
                self.extend(e.item.list, true);
                let rec = records[e.item.parent as usize];
                self.push_list(heap, (e.item.parent, &rec), (e.item.list, e.item.idx));
                continue;
            }
            if closed.contains(&e.tie) {
                continue;
            }
            let parent = records[e.item.parent as usize];
            if e.item.sweep != 0.0 {
                let (c, r) = self.circle(parent.disc);
                let arc = Arc::new(c, r, parent.theta, e.item.sweep);
                self.stats.collision_checks += 1;
                if !self.env.arc_clear(&arc) {
                    let (lo, hi) = arc_bbox(&arc);
                    if !(self.in_ws(lo) && self.in_ws(hi)) {
                        self.wall = true;
                    }
                    continue;
                }
            }
            let tan = self.tan(e.item.list, e.item.idx);
            let ok = if e.item.list >= LOCAL {
                *seg_ok.entry(e.tie).or_insert_with(|| {
                    self.stats.collision_checks += 1;
                    self.env.segment_clear(tan.from, tan.to)
                })
            } else {
                let state = &mut self.lists.lists[e.item.list as usize].seg[e.item.idx as usize];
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
            closed.insert(e.tie);
            let (c, _) = self.circle(tan.to_disc);
            records.push(Record {
                disc: tan.to_disc,
                ccw: tan.to_ccw,
                theta: (tan.to - c).angle(),
                parent: e.item.parent,
                sweep: e.item.sweep,
                from: tan.from,
                to: tan.to,
                g: e.g(),
            });
            self.stats.nodes += 1;
            let ri = (records.len() - 1) as u32;
            if tan.to_disc == self.goal_id() {
                return Outcome::Found(self.path(records, ri));
            }
            *to_expand = Some(ri);
            if records.len() > self.max_records {
                return Outcome::Capped;
            }
        }
    }

    /// Whether record `rec`, on a wrap disc, need not be expanded: an earlier record
    /// `a` expanded on the same disc and sense reaches `rec`'s point along the disc at
    /// no more cost, `a.g + r * sweep <= rec.g`, by a clear arc. Then every successor
    /// of `rec` is also one of `a`, no dearer, by an arc that is `a`'s arc to `rec`
    /// followed by `rec`'s own (both clear when `rec`'s is), or part of `a`'s arc to
    /// `rec` (a departure between the two points): `a`'s entry closes each such
    /// state first, and `rec`'s would only be popped and skipped.
    ///
    /// At most [`DOMINANCE_ARCS`] arcs are checked (the latest records first): on a
    /// disc whose circle other obstacles cut into pieces, most arcs are blocked.
    fn dominated(&mut self, rec: &Record, on: &[u32], records: &[Record]) -> bool {
        let (c, r) = self.circle(rec.disc);
        let mut arcs = 0;
        for &ai in on.iter().rev() {
            let a = &records[ai as usize];
            let sweep = sweep_between(a.theta, rec.theta, rec.ccw);
            if a.g + r * sweep.abs() > rec.g {
                continue;
            }
            if sweep == 0.0 {
                return true;
            }
            self.stats.collision_checks += 1;
            if self.env.arc_clear(&Arc::new(c, r, a.theta, sweep)) {
                return true;
            }
            arcs += 1;
            if arcs == DOMINANCE_ARCS {
                return false;
            }
        }
        false
    }

    pub(super) fn path(&self, records: &[Record], last: u32) -> Toolpath {
        let mut rev = Vec::new();
        let mut k = last;
        while k != NONE {
            let rec = records[k as usize];
            if rec.parent == NONE {
                break;
            }
            if rec.from != rec.to {
                rev.push(Element::Line(crate::geometry::Segment::new(
                    rec.from, rec.to,
                )));
            }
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

/// The signed sweep from angle `from` to angle `to` (both in `[-pi, pi]`) travelling
/// in sense `ccw`: in `[0, 2 pi)` counter-clockwise, `(-2 pi, 0]` clockwise, a sweep
/// within 1e-12 of a full turn taken as none.
#[inline]
fn sweep_between(from: f64, to: f64, ccw: bool) -> f64 {
    let d = if ccw { to - from } else { from - to };
    // both angles are in [-pi, pi]: this is d.rem_euclid(TAU)
    let s = if d < 0.0 { d + TAU } else { d };
    let s = if s > TAU - 1e-12 { 0.0 } else { s };
    if ccw {
        s
    } else {
        -s
    }
}

/// The heap entry of the successor of record `ri` (on a circle of radius `r`) along
/// tangent `t` (index `idx` of list `li`), whose state key is `key`, towards `goal`.
#[inline]
fn successor(
    (ri, rec, r): (u32, &Record, f64),
    (li, idx, t): (u32, u32, &Tan),
    key: u64,
    goal: Point,
) -> Entry {
    let sweep = if r > 0.0 {
        sweep_between(rec.theta, t.phi, rec.ccw)
    } else {
        0.0
    };
    let g = rec.g + r * sweep.abs() + t.len;
    Entry::new(
        g + t.to.dist(goal),
        g,
        key,
        Step {
            parent: ri,
            sweep,
            list: li,
            idx,
            group: NONE,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Obstacle;
    use crate::planning::Termination;

    #[test]
    fn a_search_over_its_memory_budget_stops_instead_of_growing() {
        // a dense lattice of points: the search pops far more than one check
        // interval of states before it reaches the far corner
        let obstacles = (0..40 * 40)
            .map(|k| Obstacle::Circle {
                center: Point::new(
                    f64::from(k % 80) * 10.0 + 5.0,
                    f64::from(k / 80) * 10.0 + 5.0,
                ),
                radius: 0.0,
            })
            .collect();
        let env = Environment::new(800.0, 800.0, 2.0, obstacles).unwrap();
        let scene = Scene::build(&env, 0.0);
        let (start, goal) = (Point::new(3.0, 3.0), Point::new(797.0, 797.0));
        assert!(env.point_clear(start) && env.point_clear(goal));
        let lists = ListCache::new(scene.discs.len());
        let mut search = Search::new(&env, &scene, lists, start, goal);
        search.max_bytes = 1024;
        assert!(matches!(
            search.run(&Termination::default()),
            Outcome::TooBig(b) if b > 1024
        ));
    }
}
