//! The search's open list: a binary heap that holds, of the successors one expansion
//! pushes together, only the best one; the others wait in their group until it is
//! popped.
//!
//! A record's tangent list gives it tens of successors at once, and on a large site
//! the search pops only a few of them: most entries of a plain heap are pushed and
//! never popped, and the heap outgrows the caches. Here each group waits as a binary
//! max-heap of its own in one shared arena, and the heap holds the group's best entry;
//! popping that entry moves the group's next best into the heap. Since every waiting
//! entry ranks after its group's entry in the heap, the heap's top is always the best
//! of all entries, pushed or waiting: the entries come out in exactly the order one
//! heap holding them all would give.

use super::search::{Entry, NONE};
use std::collections::BinaryHeap;

/// The open list (see the module's text).
#[derive(Debug, Default)]
pub(super) struct Queue {
    heap: BinaryHeap<Entry>,
    /// The waiting entries of every group, each group a max-heap in `waiting[lo..hi]`.
    waiting: Vec<Entry>,
    /// Per group: its range `(lo, hi)` in `waiting` (`hi` falls as it is popped).
    groups: Vec<(u32, u32)>,
}

/// Groups of at most this many entries go to the heap entry by entry.
const SMALL_GROUP: usize = 2;

/// Most bytes of a dropped queue's memory kept for the next search of the thread.
const MAX_SPARE_BYTES: usize = 64 << 20;

thread_local! {
    /// The memory of the last queue dropped on this thread (its vectors emptied), for
    /// the next search: a search's queue grows to megabytes on a large site, and
    /// growing it again by doubling from empty copies and faults in as much memory at
    /// every leg.
    static SPARE: std::cell::Cell<Option<Queue>> = const { std::cell::Cell::new(None) };
}

impl Queue {
    /// An empty queue with room for `n` entries in the heap (or more: the memory
    /// of the last queue dropped on this thread).
    pub(super) fn with_capacity(n: usize) -> Self {
        if let Some(q) = SPARE.take() {
            return q;
        }
        Self {
            heap: BinaryHeap::with_capacity(n),
            waiting: Vec::new(),
            groups: Vec::new(),
        }
    }

    /// Add one entry.
    #[inline]
    pub(super) fn push(&mut self, e: Entry) {
        self.heap.push(e);
    }

    /// Start a group: the entries [`Queue::add`] brings until [`Queue::close`].
    #[inline]
    pub(super) fn open(&self) -> usize {
        self.waiting.len()
    }

    /// Add an entry to the group being built.
    #[inline]
    pub(super) fn add(&mut self, e: Entry) {
        self.waiting.push(e);
    }

    /// Close the group opened at `lo`: its best entry goes to the heap, the others wait.
    pub(super) fn close(&mut self, lo: usize) {
        let n = self.waiting.len() - lo;
        if n <= SMALL_GROUP || self.groups.len() >= NONE as usize - 1 || lo >= NONE as usize {
            for e in self.waiting.drain(lo..) {
                self.heap.push(e);
            }
            return;
        }
        let id = self.groups.len() as u32;
        let slice = &mut self.waiting[lo..];
        for e in slice.iter_mut() {
            e.item.group = id;
        }
        for i in (0..n / 2).rev() {
            sift_down(slice, i);
        }
        self.groups.push((lo as u32, self.waiting.len() as u32));
        if let Some(e) = self.next(id) {
            self.heap.push(e);
        }
    }

    /// The best waiting entry of group `id`, taken out of it.
    fn next(&mut self, id: u32) -> Option<Entry> {
        let (lo, hi) = self.groups[id as usize];
        if lo == hi {
            return None;
        }
        let slice = &mut self.waiting[lo as usize..hi as usize];
        let last = slice.len() - 1;
        slice.swap(0, last);
        let mut best = slice[last];
        sift_down(&mut slice[..last], 0);
        self.groups[id as usize].1 = hi - 1;
        if hi - 1 == lo {
            // the group's last entry: it no longer names the group, so the newest
            // group, once spent, gives its room back
            best.item.group = NONE;
            if hi as usize == self.waiting.len() {
                self.waiting.truncate(lo as usize);
                self.groups.pop();
            }
        }
        Some(best)
    }

    /// The best entry of all; its group's next best takes its place in the heap.
    #[inline]
    pub(super) fn pop(&mut self) -> Option<Entry> {
        let e = self.heap.pop()?;
        if e.item.group != NONE {
            if let Some(n) = self.next(e.item.group) {
                self.heap.push(n);
            }
        }
        Some(e)
    }

    /// Give the memory back now (the drop that follows keeps nothing).
    fn release(&mut self) {
        self.heap = BinaryHeap::new();
        self.waiting = Vec::new();
        self.groups = Vec::new();
    }

    /// The bytes the queue has allocated.
    pub(super) fn bytes(&self) -> usize {
        (self.heap.capacity() + self.waiting.capacity()) * std::mem::size_of::<Entry>()
            + self.groups.capacity() * 8
    }
}

impl Drop for Queue {
    /// Keep the memory for the next queue of the thread (emptied), unless it is large
    /// or the thread's spare is larger.
    fn drop(&mut self) {
        let bytes = self.bytes();
        if bytes == 0 || bytes > MAX_SPARE_BYTES {
            return;
        }
        // `try_with`: the spare itself is dropped when the thread ends
        let Ok(held) = SPARE.try_with(std::cell::Cell::take) else {
            return;
        };
        if let Some(mut old) = held {
            if old.bytes() >= bytes {
                let _ = SPARE.try_with(|c| c.set(Some(old)));
                return;
            }
            old.release();
        }
        let mut heap = std::mem::take(&mut self.heap).into_vec();
        heap.clear();
        let mut spare = Self {
            heap: BinaryHeap::from(heap),
            waiting: std::mem::take(&mut self.waiting),
            groups: std::mem::take(&mut self.groups),
        };
        spare.waiting.clear();
        spare.groups.clear();
        let _ = SPARE.try_with(|c| c.set(Some(spare)));
    }
}

/// Restore the max-heap order of `h` below position `i`.
#[inline]
fn sift_down(h: &mut [Entry], mut i: usize) {
    let n = h.len();
    loop {
        let l = 2 * i + 1;
        if l >= n {
            return;
        }
        let r = l + 1;
        let c = if r < n && h[r] > h[l] { r } else { l };
        if h[c] <= h[i] {
            return;
        }
        h.swap(i, c);
        i = c;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planners::exact::tangent::search::Step;
    use std::collections::BinaryHeap;

    fn entry(f: f64, g: f64, tie: u64) -> Entry {
        Entry::new(
            f,
            g,
            tie,
            Step {
                parent: 0,
                sweep: 0.0,
                list: 0,
                idx: 0,
                group: NONE,
            },
        )
    }

    #[test]
    fn pops_in_the_order_of_one_heap_holding_every_entry() {
        // groups of 0 to 40 entries and single pushes, interleaved with pops; f values
        // drawn from few levels so that ties on f and g are common
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..50 {
            let (mut q, mut all) = (Queue::with_capacity(4), BinaryHeap::new());
            let mut tie = 0;
            let mut floor = 0.0;
            for _ in 0..200 {
                let n = (next() % 41) as usize;
                let lo = q.open();
                for _ in 0..n {
                    let f = floor + (next() % 8) as f64;
                    let e = entry(f, (next() % 3) as f64, tie);
                    tie += 1;
                    if n == 7 {
                        q.push(e);
                    } else {
                        q.add(e);
                    }
                    all.push(e);
                }
                q.close(lo);
                for _ in 0..next() % 30 {
                    let (a, b) = (q.pop(), all.pop());
                    assert_eq!(a.map(|e| e.tie), b.map(|e| e.tie));
                    if let Some(e) = a {
                        assert!(e.f() >= floor);
                        floor = e.f();
                    }
                }
            }
            while let Some(b) = all.pop() {
                assert_eq!(q.pop().map(|e| e.tie), Some(b.tie));
            }
            assert!(q.pop().is_none());
        }
    }

    /// A queue dropped with entries left (a search that found its goal) gives the next
    /// queue of its thread its memory, empty: nothing of the last search comes out.
    #[test]
    fn a_dropped_queue_leaves_its_memory_and_nothing_else() {
        std::thread::spawn(|| {
            let mut q = Queue::with_capacity(4);
            for k in 0..1000u64 {
                let lo = q.open();
                for j in 0..10 {
                    q.add(entry((k + j) as f64, 0.0, k * 10 + j));
                }
                q.close(lo);
            }
            q.pop();
            let bytes = q.bytes();
            drop(q);
            let mut next = Queue::with_capacity(4);
            assert_eq!(next.bytes(), bytes, "the memory is kept");
            assert!(next.pop().is_none(), "no entry of the last queue is left");
            let lo = next.open();
            for j in 0..5u32 {
                next.add(entry(f64::from(5 - j), 0.0, j as u64));
            }
            next.close(lo);
            let order: Vec<u64> = std::iter::from_fn(|| next.pop().map(|e| e.tie)).collect();
            assert_eq!(order, [4, 3, 2, 1, 0]);
        })
        .join()
        .unwrap();
    }
}
