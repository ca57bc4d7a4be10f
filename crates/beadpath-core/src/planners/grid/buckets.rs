//! A*'s open list: buckets of `f` of a fixed width in a ring, each a last-in-first-out
//! list threaded through one pool of slots (no allocation per bucket; a popped slot is
//! reused, so the pool holds at most as many entries as are queued at once).
//!
//! An entry goes into the bucket of its `f`, or into the bucket being emptied when its
//! `f` rounds below it. The ring must be longer than the spread of `f` over the queued
//! entries, in buckets; the search sizes it from the largest rise of `f` along a move.
use super::{Entry, NONE};
use crate::first_touch;

/// One queued entry (`Entry`'s keys and node, flattened into 24 bytes) and the slot
/// below it in its bucket (or in the free list).
#[derive(Clone, Copy, Debug)]
struct Slot {
    keys: (i64, i64),
    node: u32,
    next: u32,
}

/// The ring of buckets (see the module documentation).
#[derive(Clone, Debug, Default)]
pub(super) struct BucketQueue {
    /// Top slot of each bucket, `NONE` when empty.
    heads: Vec<u32>,
    slots: Vec<Slot>,
    /// Top of the list of reusable slots.
    free: u32,
    mask: usize,
    f0: f64,
    inv_width: f64,
    /// Index of the bucket being emptied (not reduced modulo the ring).
    cur: usize,
    len: usize,
}

impl BucketQueue {
    /// Empty the queue for a search whose least `f` is `f0`, with buckets `width` wide
    /// and room for a spread of `f` of `span` (both > 0) among the queued entries.
    pub fn reset(&mut self, f0: f64, width: f64, span: f64) {
        let ring = ((span / width) as usize + 4).next_power_of_two();
        self.heads.clear();
        self.heads.resize(ring, NONE);
        self.slots.clear();
        self.free = NONE;
        self.mask = ring - 1;
        self.f0 = f0;
        self.inv_width = 1.0 / width;
        self.cur = 0;
        self.len = 0;
    }

    /// Room for `room` queued entries at once, mapped now (see [`crate::first_touch`]):
    /// a search that queues no more neither reallocates nor faults in its pool of slots.
    pub fn prime(&mut self, room: usize) {
        let free = Slot {
            keys: (0, 0),
            node: NONE,
            next: NONE,
        };
        first_touch::spare(&mut self.slots, room, free);
    }

    /// Entries the pool of slots holds without reallocating.
    #[cfg(test)]
    pub fn capacity(&self) -> usize {
        self.slots.capacity()
    }

    /// Number of queued entries.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.len
    }

    /// The bucket `e` goes into: that of its `f`, the current one at least.
    #[inline]
    fn bucket(&self, e: &Entry) -> usize {
        // truncation is the floor for f >= f0; below, the clamp takes over
        (((e.f_non_negative() - self.f0) * self.inv_width) as i64).max(self.cur as i64) as usize
    }

    /// True when [`BucketQueue::push`] would put `e` into the current bucket.
    #[inline]
    pub fn in_current(&self, e: &Entry) -> bool {
        self.bucket(e) == self.cur
    }

    /// Queue `e` in the bucket of its `f` (the current one at least).
    #[inline]
    pub fn push(&mut self, e: Entry) {
        let b = self.bucket(&e);
        let head = &mut self.heads[b & self.mask];
        let slot = Slot {
            keys: e.keys(),
            node: e.tie,
            next: *head,
        };
        if self.free == NONE {
            *head = self.slots.len() as u32;
            self.slots.push(slot);
        } else {
            let s = self.free;
            *head = s;
            self.free = self.slots[s as usize].next;
            self.slots[s as usize] = slot;
        }
        self.len += 1;
    }

    /// Take the newest entry of the current bucket, if it has one.
    #[inline]
    pub fn pop_current(&mut self) -> Option<Entry> {
        let head = &mut self.heads[self.cur & self.mask];
        if *head == NONE {
            return None;
        }
        let s = *head;
        let slot = self.slots[s as usize];
        *head = slot.next;
        self.slots[s as usize].next = self.free;
        self.free = s;
        self.len -= 1;
        Some(Entry::from_keys(slot.keys, slot.node, ()))
    }

    /// The nodes of the current bucket's newest entries, up to `depth` of them, newest
    /// first (what [`BucketQueue::pop_current`] returns next), for prefetching.
    #[inline]
    pub fn peek_current(&self, depth: usize, mut f: impl FnMut(u32)) {
        let mut s = self.heads[self.cur & self.mask];
        for _ in 0..depth {
            if s == NONE {
                return;
            }
            let slot = &self.slots[s as usize];
            f(slot.node);
            s = slot.next;
        }
    }

    /// Move to the first non-empty bucket and return a lower bound of the `f` of every
    /// queued entry (one bucket of slack for rounding), or `None` when the queue is empty.
    #[inline]
    pub fn advance(&mut self) -> Option<f64> {
        if self.len == 0 {
            return None;
        }
        while self.heads[self.cur & self.mask] == NONE {
            self.cur += 1;
        }
        Some(self.f0 + (self.cur as f64 - 1.0) / self.inv_width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entries come out bucket by bucket in order of `f` up to the bucket width, newest
    /// first within a bucket, none lost, and slots are reused.
    #[test]
    fn pops_in_bucket_order_and_reuses_slots() {
        let mut q = BucketQueue::default();
        q.reset(10.0, 0.5, 4.0);
        let fs = [11.2, 10.1, 12.9, 10.3, 11.0, 13.9, 10.0];
        for (k, &f) in fs.iter().enumerate() {
            q.push(Entry::non_negative(f, 0.0, k as u32, ()));
        }
        let mut out = Vec::new();
        while let Some(lb) = q.advance() {
            while let Some(e) = q.pop_current() {
                assert!(
                    e.f_non_negative() >= lb,
                    "{} below the bound {lb}",
                    e.f_non_negative()
                );
                out.push(e.tie);
            }
        }
        // buckets [10, 10.5): 6 (newest), 3, 1; [11, 11.5): 4, 0; then 2; then 5
        assert_eq!(out, vec![6, 3, 1, 4, 0, 2, 5]);
        // refill: the pool does not grow past the most entries queued at once
        for k in 0..7 {
            q.push(Entry::non_negative(14.0 + 0.1 * f64::from(k), 0.0, k, ()));
        }
        assert_eq!(q.len(), 7);
        assert_eq!(q.slots.len(), 7);
        // an entry whose f rounds below the current bucket joins the current one
        q.push(Entry::non_negative(1.0, 0.0, 99, ()));
        q.advance();
        assert_eq!(q.pop_current().map(|e| e.tie), Some(99));
    }
}
