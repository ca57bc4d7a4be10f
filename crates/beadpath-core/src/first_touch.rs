//! Mapping fresh memory now rather than at its first use.
//!
//! A large allocation comes from the operating system as address space only: each 4 KB
//! page is mapped (and zeroed) by a page fault the first time it is written. A search on
//! a kept lattice otherwise pays those faults inside its first query (on the 16 M-node
//! site, several thousand of them, more than the search itself). Writing one value per
//! page once, while the lattice is prepared, moves that cost there. The written value is
//! passed through [`std::hint::black_box`]: the compiler may not drop a store of zero
//! into memory it knows to be freshly zeroed, nor turn the writes back into a zeroed
//! allocation.

/// Bytes of the smallest page the writes must reach (a larger page is reached by more
/// writes than it needs).
const PAGE_BYTES: usize = 4096;

/// Write `value` once into every page `v` spans, so that all of them are mapped.
pub(crate) fn pages<T: Copy>(v: &mut [T], value: T) {
    let stride = (PAGE_BYTES / std::mem::size_of::<T>().max(1)).max(1);
    let value = std::hint::black_box(value);
    for x in v.iter_mut().step_by(stride) {
        *x = value;
    }
    if let Some(last) = v.last_mut() {
        *last = value;
    }
}

/// Give `v` room for `room` more elements than it holds and map that room: the
/// elements are written with `value` and then dropped again, so `v` keeps its length
/// and contents, and pushing up to `room` elements neither reallocates nor faults.
pub(crate) fn spare<T: Copy>(v: &mut Vec<T>, room: usize, value: T) {
    let len = v.len();
    v.reserve(room);
    v.resize(len + room, std::hint::black_box(value));
    v.truncate(len);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every page is written (the first element of each, and the last element), nothing
    /// else changes; the spare room leaves a list as it was, with that much capacity.
    #[test]
    fn writes_every_page_and_keeps_contents() {
        let mut v = vec![0u64; 3 * 512 + 7];
        pages(&mut v, 9);
        let written: Vec<usize> = (0..v.len()).filter(|&i| v[i] == 9).collect();
        assert_eq!(written, vec![0, 512, 1024, 1536, 1542]);
        let mut w: Vec<u32> = vec![];
        pages(&mut w, 1);
        let mut list = vec![3u32, 4];
        spare(&mut list, 1000, 0);
        assert_eq!(list, vec![3, 4]);
        assert!(list.capacity() >= 1002);
    }
}
