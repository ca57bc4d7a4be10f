//! A*'s reachability flood from the goals: one bit per node (is it reached?) and the
//! list of reached nodes in the order reached, which is both the flood's queue and what
//! the next flood clears. A bit per node where a cost key takes 64: on a 16 M-node site
//! the flood's marks take 2 MB, not 128 MB, so they stay in the caches beside the search.

use crate::first_touch;

/// Reachability marks and the breadth-first list of marked nodes (see the module
/// documentation).
#[derive(Clone, Debug, Default)]
pub(super) struct Flood {
    bits: Vec<u64>,
    list: Vec<u32>,
}

impl Flood {
    /// Size the marks for `n` nodes and forget the previous flood (clearing only the
    /// words it marked).
    pub(super) fn begin(&mut self, n: usize) {
        let words = n.div_ceil(64);
        if self.bits.len() == words {
            for &v in &self.list {
                self.bits[v as usize >> 6] = 0;
            }
        } else {
            self.bits = vec![0; words];
        }
        self.list.clear();
    }

    /// [`Flood::begin`] for `n` nodes with every page of the marks mapped now and room
    /// for `room` marked nodes (see [`crate::first_touch`]).
    pub(super) fn prime(&mut self, n: usize, room: usize) {
        self.begin(n);
        first_touch::pages(&mut self.bits, 0);
        first_touch::spare(&mut self.list, room, 0);
    }

    /// The marks' words and the room of the list (tests).
    #[cfg(test)]
    pub(super) fn sizes(&self) -> (usize, usize) {
        (self.bits.len(), self.list.capacity())
    }

    /// Mark `v` reached, listing it when new.
    #[inline]
    pub(super) fn mark(&mut self, v: usize) {
        let (w, b) = (v >> 6, 1u64 << (v & 63));
        if self.bits[w] & b == 0 {
            self.bits[w] |= b;
            self.list.push(v as u32);
        }
    }

    /// True when `v` is marked.
    #[inline]
    pub(super) fn contains(&self, v: usize) -> bool {
        self.bits[v >> 6] & (1u64 << (v & 63)) != 0
    }

    /// The `k`-th node marked, if that many were.
    #[inline]
    pub(super) fn at(&self, k: usize) -> Option<usize> {
        self.list.get(k).map(|&v| v as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Marks are kept once each, in order, across word boundaries and the last partial
    /// word; a new flood starts empty and clears what the last one marked.
    #[test]
    fn marks_once_in_order_and_begins_empty() {
        let mut f = Flood::default();
        f.begin(130);
        for v in [0, 63, 64, 129, 63, 5, 129] {
            f.mark(v);
        }
        assert_eq!(f.list, vec![0, 63, 64, 129, 5]);
        assert!(f.contains(64) && f.contains(129) && !f.contains(65));
        assert_eq!((f.at(3), f.at(5)), (Some(129), None));
        f.begin(130);
        assert!((0..130).all(|v| !f.contains(v)));
        assert_eq!(f.at(0), None);
        f.begin(10);
        f.mark(9);
        assert!(f.contains(9) && !f.contains(8));
    }
}
