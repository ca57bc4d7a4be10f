//! A cache prefetch hint: the crate's one use of `unsafe`.
//!
//! The grid searches know which nodes they expand next (the next entries of the bucket
//! being emptied). A node's first touch is a cache miss on its own row and the rows
//! above and below it, and the search stalls on it. Asking for those lines a few
//! expansions ahead overlaps the misses with useful work.

/// Ask the CPU to start loading the cache line holding `slice[i]`, without waiting for
/// it. A hint only: nothing is read, and `i` may lie outside the slice (the address is
/// then meaningless but harmless). A no-op on targets other than x86_64.
#[inline(always)]
pub(crate) fn prefetch<T>(slice: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    // SAFETY: `prefetcht0` never faults, whatever the address, and has no effect a
    // program can observe other than timing; it needs SSE, which every x86_64 CPU has.
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        _mm_prefetch::<_MM_HINT_T0>(slice.as_ptr().wrapping_add(i).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (slice, i);
}
