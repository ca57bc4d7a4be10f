//! A*'s heuristic: the least octile distance to a set of goal nodes plus each goal's
//! end cost, `h(n) = min_g step * oct(n - g) + t_g`, in O(1) for most nodes.
//!
//! Seen from a node outside the goals' bounding box, in one octant of every goal (the
//! same signs of `dx`, `dy` and the same larger axis for all of them), the octile
//! distance is linear: `a sx dx + b sy dy` with `(a, b) = (1, sqrt 2 - 1)` or the
//! reverse. The goal of least distance is then the same for every node of that octant
//! (the one of least `t_g - step (a sx gx + b sy gy)`), found once per search, and `h`
//! is that goal's term evaluated as the direct minimum evaluates it (so the same value
//! to the bit, and A* breaks ties the same way). Nodes near the goals, where the goals
//! fall in different octants, take the minimum over the list.
use std::f64::consts::SQRT_2;

const K: f64 = SQRT_2 - 1.0;

/// The heuristic of one search (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct OctileToGoals {
    step: f64,
    /// Goal nodes in lattice units `(i, j)` with their end costs.
    goals: Vec<(f64, f64, f64)>,
    /// Bounding box of the goals.
    lo: (f64, f64),
    hi: (f64, f64),
    /// Per octant (`sx`, `sy` and the major axis, see `octant`): the goal of least
    /// `t_g - step * (a sx gx + b sy gy)`, and the greatest `major_g` that the node's
    /// own `major` must reach for every goal to lie in that octant.
    nearest: [(f64, f64, f64); 8],
    threshold: [f64; 8],
}

/// Octant index and its coefficients: bit 0 = `sx < 0`, bit 1 = `sy < 0`, bit 2 = y is
/// the major axis.
fn octant(o: usize) -> (f64, f64, f64, f64) {
    let sx = if o & 1 == 0 { 1.0 } else { -1.0 };
    let sy = if o & 2 == 0 { 1.0 } else { -1.0 };
    let (a, b) = if o & 4 == 0 { (1.0, K) } else { (K, 1.0) };
    (sx, sy, a, b)
}

/// The quantity whose sign says which axis is major: `sx dx - sy dy` for an x-major
/// octant, `sy dy - sx dx` for a y-major one, as a node term minus a goal term.
fn major(o: usize, sx: f64, sy: f64, x: f64, y: f64) -> f64 {
    if o & 4 == 0 {
        sx * x - sy * y
    } else {
        sy * y - sx * x
    }
}

impl OctileToGoals {
    /// The heuristic towards `goals` (lattice coordinates, end cost), for moves of
    /// length `step`. `goals` must not be empty.
    pub fn new(goals: Vec<(f64, f64, f64)>, step: f64) -> Self {
        let mut lo = (f64::INFINITY, f64::INFINITY);
        let mut hi = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for &(x, y, _) in &goals {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let mut nearest = [goals[0]; 8];
        let mut threshold = [f64::NEG_INFINITY; 8];
        for o in 0..8 {
            let (sx, sy, a, b) = octant(o);
            let mut least = f64::INFINITY;
            for &(x, y, t) in &goals {
                let c = t - step * (a * sx * x + b * sy * y);
                if c < least {
                    least = c;
                    nearest[o] = (x, y, t);
                }
                threshold[o] = threshold[o].max(major(o, sx, sy, x, y));
            }
        }
        Self {
            step,
            goals,
            lo,
            hi,
            nearest,
            threshold,
        }
    }

    /// One goal's term.
    #[inline]
    fn term(&self, i: f64, j: f64, (gi, gj, t): (f64, f64, f64)) -> f64 {
        let (dx, dy) = ((i - gi).abs(), (j - gj).abs());
        self.step * (dx.max(dy) + K * dx.min(dy)) + t
    }

    /// The minimum over the list (the definition).
    fn direct(&self, i: f64, j: f64) -> f64 {
        let mut best = f64::INFINITY;
        for &g in &self.goals {
            let d = self.term(i, j, g);
            best = if d < best { d } else { best };
        }
        best
    }

    /// `h` at lattice coordinates `(i, j)`.
    #[inline]
    pub fn at(&self, i: f64, j: f64) -> f64 {
        let xs = if i >= self.hi.0 {
            0
        } else if i <= self.lo.0 {
            1
        } else {
            return self.direct(i, j);
        };
        let ys = if j >= self.hi.1 {
            0
        } else if j <= self.lo.1 {
            2
        } else {
            return self.direct(i, j);
        };
        for o in [xs | ys, xs | ys | 4] {
            let (sx, sy, _, _) = octant(o);
            if major(o, sx, sy, i, j) >= self.threshold[o] {
                return self.term(i, j, self.nearest[o]);
            }
        }
        self.direct(i, j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_the_minimum_over_the_goals() {
        let mut s = 0xDEAD_BEEF_1234_5678u64;
        let mut u = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..300 {
            let (cx, cy) = ((u() * 60.0).floor(), (u() * 60.0).floor());
            let goals: Vec<(f64, f64, f64)> = (0..(1 + case % 16))
                .map(|_| {
                    (
                        cx + (u() * 4.0).floor(),
                        cy + (u() * 4.0).floor(),
                        u() * 25.0,
                    )
                })
                .collect();
            let step = [1.0, 12.0, 0.2][case % 3];
            let h = OctileToGoals::new(goals, step);
            for i in 0..70 {
                for j in 0..70 {
                    let (i, j) = (f64::from(i), f64::from(j));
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
