//! A*'s heuristic: the least octile distance to a set of goal nodes plus each goal's
//! end cost, `h(n) = min_g step * oct(n - g) + t_g`, in O(1) for nearly every node.
//!
//! Take a node beyond the goals' bounding box in both axes, in quadrant `(sx, sy)` of
//! every goal, and write `X_g = sx (i - g_i) >= 0`, `Y_g = sy (j - g_j) >= 0`. Then
//! `oct = (1 - K) max(X_g, Y_g) + K (X_g + Y_g)` with `K = sqrt 2 - 1`. A diagonal move
//! away from the box, `(sx, sy)`, adds 1 to every `X_g` and `Y_g`, so the same amount
//! to every goal's term: the goal of least term is the same all along the diagonal
//! line, and the line is named by `k = sx i - sy j`. Per quadrant, a short table over
//! `k` (clamped to the range of the goals' own `k`, beyond which every goal has the same
//! major axis and the choice no longer changes) gives that goal. Likewise, in the band
//! of rows through the box, far enough out that the x axis is major for every goal, a
//! move along x adds 1 to every term: one goal per row; the same for the band of
//! columns. `h` is then that goal's term, evaluated as the direct minimum evaluates it.
//! Nodes in or next to the box take the minimum over the list.
use std::f64::consts::SQRT_2;

const K: f64 = SQRT_2 - 1.0;

/// A goal node `(i, j)` with its end cost.
pub(crate) type Goal = (i32, i32, f64);

/// The heuristic of one search (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct OctileToGoals {
    step: f64,
    goals: Vec<Goal>,
    /// Bounding box of the goals.
    lo: (i32, i32),
    hi: (i32, i32),
    /// Per quadrant (bit 0: `sx < 0`, bit 1: `sy < 0`): its signs, the least goal `k`,
    /// and `sx i` of the quadrant's nodes at which its table is filled.
    sign: [(i32, i32); 4],
    kmin: [i32; 4],
    fill_x: [i32; 4],
    /// Distance beyond the box from which a band's table holds (the other axis' extent,
    /// beyond which every goal has the same major axis).
    reach: (i32, i32),
    /// The tables one after the other, filled when first read (`NaN` end cost: not yet):
    /// quadrants 0..4 (per diagonal line from `kmin` on, the last entry serving beyond),
    /// then bands 4 east, 5 west (per row from `lo.1`), 6 north, 7 south (per column
    /// from `lo.0`). Table `t` is `table[start[t]..start[t + 1]]`.
    table: Vec<Goal>,
    start: [usize; 9],
}

const UNSET: Goal = (0, 0, f64::NAN);

impl OctileToGoals {
    /// The heuristic towards `goals` (lattice coordinates, end cost), for moves of
    /// length `step`. `goals` must not be empty. Built once per search: kept out of line
    /// so that inlining it does not change how the search's hot loops are compiled.
    #[inline(never)]
    pub fn new(goals: Vec<Goal>, step: f64) -> Self {
        let mut lo = (i32::MAX, i32::MAX);
        let mut hi = (i32::MIN, i32::MIN);
        for &(x, y, _) in &goals {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let (wx, wy) = (hi.0 - lo.0, hi.1 - lo.1);
        let sign = [(1, 1), (-1, 1), (1, -1), (-1, -1)];
        let mut kmin = [0; 4];
        let mut fill_x = [0; 4];
        let mut start = [0usize; 9];
        for (q, &(sx, sy)) in sign.iter().enumerate() {
            let (mut k0, mut k1, mut top) = (i32::MAX, i32::MIN, i32::MIN);
            for &(x, y, _) in &goals {
                let k = sx * x - sy * y;
                (k0, k1, top) = (k0.min(k), k1.max(k), top.max(sy * y));
            }
            // a node of the quadrant on line k: `sx i` beyond every `sx g_i` (edge), and
            // far enough out that `sy j = sx i - k` is beyond every `sy g_j` too
            let edge = if sx > 0 { hi.0 } else { -lo.0 };
            kmin[q] = k0;
            fill_x[q] = edge + (k1 + top - edge).max(0);
            start[q + 1] = start[q] + (k1 - k0) as usize + 1;
        }
        for b in 4..8 {
            let len = if b < 6 { wy } else { wx };
            start[b + 1] = start[b] + len as usize + 1;
        }
        Self {
            step,
            goals,
            lo,
            hi,
            sign,
            kmin,
            fill_x,
            reach: (wy, wx),
            table: vec![UNSET; start[8]],
            start,
        }
    }

    /// Entry `n` of table `t`: the goal of least term at a node of the table's region.
    #[cold]
    fn fill(&self, t: usize, n: usize) -> Goal {
        let n = n as i32;
        let (i, j) = match t {
            0..=3 => {
                let (sx, sy) = self.sign[t];
                let sxi = self.fill_x[t];
                (sx * sxi, sy * (sxi - (self.kmin[t] + n)))
            }
            4 => (self.hi.0 + self.reach.0, self.lo.1 + n),
            5 => (self.lo.0 - self.reach.0, self.lo.1 + n),
            6 => (self.lo.0 + n, self.hi.1 + self.reach.1),
            _ => (self.lo.0 + n, self.lo.1 - self.reach.1),
        };
        self.nearest(i, j)
    }

    /// One goal's term.
    #[inline]
    fn term(&self, i: i32, j: i32, (gi, gj, t): Goal) -> f64 {
        let dx = f64::from((i - gi).unsigned_abs());
        let dy = f64::from((j - gj).unsigned_abs());
        self.step * (dx.max(dy) + K * dx.min(dy)) + t
    }

    /// The goal of least term at `(i, j)` (the first of equal ones).
    fn nearest(&self, i: i32, j: i32) -> Goal {
        let mut best = (f64::INFINITY, self.goals[0]);
        for &g in &self.goals {
            let d = self.term(i, j, g);
            if d < best.0 {
                best = (d, g);
            }
        }
        best.1
    }

    /// The minimum over the list (the definition), kept out of line so that `at`
    /// inlines into the search loop.
    #[inline(never)]
    fn direct(&self, i: i32, j: i32) -> f64 {
        let mut best = f64::INFINITY;
        for &g in &self.goals {
            let d = self.term(i, j, g);
            best = if d < best { d } else { best };
        }
        best
    }

    /// `h` at node `(i, j)`.
    #[inline(always)]
    pub fn at(&mut self, i: i32, j: i32) -> f64 {
        if let [goal] = self.goals[..] {
            return self.term(i, j, goal);
        }
        // 0: beyond the box on the positive side, 1: on the negative side, 2: within
        let side = |v: i32, lo: i32, hi: i32| {
            if v >= hi {
                0
            } else if v <= lo {
                1
            } else {
                2
            }
        };
        let (t, n) = match (side(i, self.lo.0, self.hi.0), side(j, self.lo.1, self.hi.1)) {
            (2, 2) => return self.direct(i, j),
            (2, ys) => {
                let out = if ys == 0 {
                    j - self.hi.1
                } else {
                    self.lo.1 - j
                };
                if out < self.reach.1 {
                    return self.direct(i, j);
                }
                (6 + ys, (i - self.lo.0) as usize)
            }
            (xs, 2) => {
                let out = if xs == 0 {
                    i - self.hi.0
                } else {
                    self.lo.0 - i
                };
                if out < self.reach.0 {
                    return self.direct(i, j);
                }
                (4 + xs, (j - self.lo.1) as usize)
            }
            (xs, ys) => {
                let q = xs | (ys << 1);
                let (sx, sy) = self.sign[q];
                let last = (self.start[q + 1] - self.start[q] - 1) as i32;
                (q, (sx * i - sy * j - self.kmin[q]).clamp(0, last) as usize)
            }
        };
        let slot = self.start[t] + n;
        let mut goal = self.table[slot];
        if goal.2.is_nan() {
            goal = self.fill(t, n);
            self.table[slot] = goal;
        }
        self.term(i, j, goal)
    }
}

/// A lower bound on the cost to the goals of one A* search, consistent along every move:
/// the octile one ([`OctileToGoals`]) or the landmarks' (`landmarks::AltToGoals`).
pub(crate) trait GoalBound {
    /// `h` at node `v`, which sits at `(i, j)`.
    fn at(&mut self, i: i32, j: i32, v: usize) -> f64;

    /// Start loading what [`GoalBound::at`] reads for the neighbours of node `v`, on a
    /// lattice of `nx` columns (nothing, for a bound computed from coordinates alone).
    #[inline(always)]
    fn prefetch(&self, _v: usize, _nx: usize) {}
}

impl GoalBound for OctileToGoals {
    #[inline(always)]
    fn at(&mut self, i: i32, j: i32, _v: usize) -> f64 {
        OctileToGoals::at(self, i, j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_the_minimum_over_the_goals() {
        let mut rng = crate::fixtures::XorShift(0xDEAD_BEEF_1234_5678u64);
        let mut u = move || rng.unit();
        for case in 0..300 {
            let (cx, cy) = ((u() * 60.0) as i32, (u() * 60.0) as i32);
            // blocks of 4 x 4 (the connectors' window) and, every fifth case, 8 x 8
            let side = if case % 5 == 4 { 8.0 } else { 4.0 };
            let goals: Vec<Goal> = (0..(1 + case % 16))
                .map(|_| {
                    (
                        cx + (u() * side) as i32,
                        cy + (u() * side) as i32,
                        u() * 25.0,
                    )
                })
                .collect();
            let step = [1.0, 12.0, 0.2][case % 3];
            let mut h = OctileToGoals::new(goals, step);
            for i in 0..70 {
                for j in 0..70 {
                    let (want, got) = (h.direct(i, j), h.at(i, j));
                    assert!(
                        (want - got).abs() <= 1e-9 * (1.0 + want),
                        "case {case} at ({i}, {j}): {got} vs {want}"
                    );
                }
            }
        }
    }
}
