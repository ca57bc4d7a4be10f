//! Zeroed cost arrays kept on a thread between plans: a grid plan's searches take their
//! arrays of cost keys (`SearchBuffers::key`, 8 bytes a node) from here and give them
//! back when they are dropped, so that a plan of a small lattice does not allocate and
//! clear three arrays of the lattice's size every time (a closed structure's
//! bidirectional Dijkstra holds a forward side, a backward side and the kept first
//! side at once).
//!
//! An array is given back zeroed: only the entries its search reached are cleared (the
//! search lists them), or the whole array when it reached more than a quarter of it.
//! At most [`MAX_ARRAYS`] arrays of at most [`MAX_NODES`] entries are kept per thread
//! (1 MiB); larger lattices allocate as before.

use std::cell::RefCell;

/// Arrays kept per thread.
pub(super) const MAX_ARRAYS: usize = 4;
/// Entries of the largest array kept (256 KiB; larger lattices allocate their own).
pub(super) const MAX_NODES: usize = 1 << 15;

thread_local! {
    static SPARE: RefCell<Vec<Vec<u64>>> = const { RefCell::new(Vec::new()) };
}

/// A zeroed array of `n` entries: a kept one of that length if the thread has one, else
/// a new one.
pub(super) fn zeroed(n: usize) -> Vec<u64> {
    let kept = SPARE
        .try_with(|s| {
            let mut s = s.borrow_mut();
            let i = s.iter().position(|a| a.len() == n)?;
            Some(s.swap_remove(i))
        })
        .ok()
        .flatten();
    kept.unwrap_or_else(|| vec![0; n])
}

/// Keep `key` for a later [`zeroed`], once its entries at `reached` (every non-zero
/// entry is among them) are cleared; dropped instead when it is empty, larger than
/// [`MAX_NODES`] or the thread keeps [`MAX_ARRAYS`] already.
pub(super) fn give(mut key: Vec<u64>, reached: &[u32]) {
    let n = key.len();
    if n == 0 || n > MAX_NODES {
        return;
    }
    // the thread is exiting (its pool gone) or already keeps enough: drop the array
    let full = SPARE
        .try_with(|s| s.borrow().len() >= MAX_ARRAYS)
        .unwrap_or(true);
    if full {
        return;
    }
    if reached.len() > n / 4 {
        key.fill(0);
    } else {
        for &v in reached {
            key[v as usize] = 0;
        }
    }
    debug_assert!(
        key.iter().all(|&k| k == 0),
        "a reached entry was not listed"
    );
    let _ = SPARE.try_with(|s| s.borrow_mut().push(key));
}

/// Arrays the calling thread keeps now.
#[cfg(test)]
pub(super) fn kept() -> usize {
    SPARE.with(|s| s.borrow().len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Environment;
    use crate::fixtures::{hexagon, xorshift_points};
    use crate::structure::{plan_structure, PlanOptions};

    /// Plans on one thread take the arrays the plans before them gave back (their
    /// searches' memory is not new), and give the same answers as the first plan, on
    /// fresh memory, did: leg statuses, path bits and expansions, for both planners,
    /// with plans of other grid sizes (other array lengths) in between.
    #[test]
    fn plans_on_kept_arrays_give_the_same_answers() {
        std::thread::spawn(|| {
            let env = Environment::new(800.0, 800.0, 20.0, xorshift_points(64, 800.0, 800.0, 99))
                .unwrap();
            let st = hexagon();
            let run = |planner: &str, size: f64| {
                let params = [("grid_size".to_string(), size)];
                let p =
                    plan_structure(&env, &st, planner, &params, &PlanOptions::default()).unwrap();
                p.legs
                    .iter()
                    .map(|l| {
                        let pts: Vec<(u64, u64)> = l
                            .points
                            .iter()
                            .map(|q| (q.x.to_bits(), q.y.to_bits()))
                            .collect();
                        (l.plan.status, l.plan.stats.expansions, pts)
                    })
                    .collect::<Vec<_>>()
            };
            for planner in ["dijkstra", "astar"] {
                let first = run(planner, 12.0);
                assert!(kept() > 0, "{planner}: no array given back");
                for size in [10.0, 12.0, 7.0, 12.0] {
                    let again = run(planner, size);
                    if size == 12.0 {
                        assert_eq!(again, first, "{planner}");
                    }
                }
            }
        })
        .join()
        .unwrap();
    }

    /// An array given back comes out zeroed, at its length only; the pool keeps no more
    /// than its caps.
    #[test]
    fn arrays_come_back_zeroed_and_capped() {
        std::thread::spawn(|| {
            assert_eq!(kept(), 0);
            let mut a = zeroed(100);
            a[3] = 7;
            a[99] = 1;
            give(a, &[3, 99]);
            assert_eq!(kept(), 1);
            // another length allocates; the kept one stays
            let b = zeroed(50);
            assert_eq!(b.len(), 50);
            assert_eq!(kept(), 1);
            let c = zeroed(100);
            assert_eq!(kept(), 0);
            assert!(c.len() == 100 && c.iter().all(|&k| k == 0));
            // a search that reached most of its array: cleared whole
            let mut d = vec![0u64; 8];
            d.iter_mut().for_each(|k| *k = 5);
            give(d, &[0, 1, 2, 3, 4, 5, 6, 7]);
            assert!(zeroed(8).iter().all(|&k| k == 0));
            for _ in 0..MAX_ARRAYS + 2 {
                give(vec![0; 10], &[]);
            }
            assert_eq!(kept(), MAX_ARRAYS);
            give(vec![0; MAX_NODES + 1], &[]);
            give(Vec::new(), &[]);
            assert_eq!(kept(), MAX_ARRAYS);
        })
        .join()
        .unwrap();
    }
}
