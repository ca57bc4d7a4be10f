//! The split certificate: a proof that the two vertices of a leg lie in different
//! pieces of the free space, found on the environment's surely-blocked raster
//! ([`Environment::blocked_raster`]) instead of by exhausting the tangent graph.
//!
//! The cells are closed rectangles tiling the workspace, and a blocked cell holds no
//! clear point, not even on its sides and corners. A clear path only passes through
//! cells that are not blocked, and it goes from one cell to another across a point
//! they share: a point of a side (both cells then share that side), or a corner, which
//! lies in four cells, all four then not blocked, each sharing a side with the next.
//! So the cells a clear path visits are joined by shared sides (4-connected), and when
//! a 4-connected flood over the unblocked cells from the start's cell never reaches the
//! goal's cell, no clear path exists, whatever the search has done. (Where two
//! inflated discs touch, the path through their contact point passes a point at exactly
//! the clearance: clear, so no cell holding it is blocked.) Two floods race, one from each vertex, a cell at a time: the
//! first whose region is exhausted proves it, and that vertex is the enclosed one (its
//! side is the smaller). When the floods meet, nothing is proved.
//!
//! The planner runs it once per leg, and only after its search has spent more than
//! [`SPLIT_AFTER_PER_DISC`] states reached per wrap disc (at least [`SPLIT_AFTER_MIN`]): the
//! legs that the search answers fast never pay for it.

use crate::env::{BlockedRaster, Environment};
use crate::geometry::Point;

/// States reached per wrap disc of the scene after which the certificate is tried.
pub(super) const SPLIT_AFTER_PER_DISC: u64 = 4;

/// Fewest states reached after which the certificate is tried.
pub(super) const SPLIT_AFTER_MIN: u64 = 2049;

/// Side of the raster's cells, as a share of the clearance (coarser on a huge site,
/// see [`crate::env::MAX_CELLS`]).
pub(super) const CELL_PER_CLEARANCE: f64 = 0.5;

/// A proof that no clear path joins the two vertices.
#[derive(Clone, Debug)]
pub(super) struct Split {
    /// The vertex whose region was exhausted.
    pub(super) vertex: Point,
    /// The obstacles blocking the cells that bound its region, the most cells first
    /// (then by index).
    pub(super) blockers: Vec<u32>,
    /// True when the region reaches the workspace edge.
    pub(super) wall: bool,
    /// The cells of the region.
    pub(super) cells: usize,
    /// The raster's cell width and height (mm).
    pub(super) cell: (f64, f64),
}

const FREE: u8 = 0;
const BLOCKED: u8 = 1;
/// `SIDE + k`: reached by the flood from vertex `k` (0 the start, 1 the goal).
const SIDE: u8 = 2;
/// A blocked cell already counted on the boundary.
const COUNTED: u8 = 4;

/// The flood from one vertex: its cells in the order reached (the queue is the tail
/// from `head` on).
struct Flood {
    cells: Vec<u32>,
    head: usize,
}

/// Try to prove that `start` and `goal` (both clear) are disconnected in `env`.
pub(super) fn prove_split(env: &Environment, start: Point, goal: Point) -> Option<Split> {
    let raster = env.blocked_raster(CELL_PER_CLEARANCE * env.clearance());
    let (nx, ny) = (raster.columns(), raster.rows());
    let mut state: Vec<u8> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| {
            if raster.is_blocked(i, j) {
                BLOCKED
            } else {
                FREE
            }
        })
        .collect();
    let id = |(i, j): (usize, usize)| (j * nx + i) as u32;
    let (s, g) = (id(raster.cell_of(start)), id(raster.cell_of(goal)));
    if s == g || state[s as usize] == BLOCKED || state[g as usize] == BLOCKED {
        // the same cell, or (cannot happen for clear vertices) a vertex's cell blocked
        return None;
    }
    state[s as usize] = SIDE;
    state[g as usize] = SIDE + 1;
    let mut floods = [
        Flood {
            cells: vec![s],
            head: 0,
        },
        Flood {
            cells: vec![g],
            head: 0,
        },
    ];
    loop {
        for k in 0..2 {
            let f = &mut floods[k];
            let Some(&c) = f.cells.get(f.head) else {
                // exhausted: no cell of this side's region borders the other's
                return Some(report(&raster, &mut state, &f.cells, [start, goal][k]));
            };
            f.head += 1;
            let (i, j) = ((c as usize) % nx, (c as usize) / nx);
            for (ni, nj) in neighbours((i, j), (nx, ny)) {
                let n = nj * nx + ni;
                match state[n] {
                    FREE => {
                        state[n] = SIDE + k as u8;
                        f.cells.push(n as u32);
                    }
                    v if v == SIDE + 1 - k as u8 => return None, // the floods met
                    _ => {}
                }
            }
        }
    }
}

/// The cells sharing a side with cell `(i, j)` of an `nx x ny` raster.
fn neighbours(
    (i, j): (usize, usize),
    (nx, ny): (usize, usize),
) -> impl Iterator<Item = (usize, usize)> {
    [
        (i > 0).then(|| (i - 1, j)),
        (i + 1 < nx).then_some((i + 1, j)),
        (j > 0).then(|| (i, j - 1)),
        (j + 1 < ny).then_some((i, j + 1)),
    ]
    .into_iter()
    .flatten()
}

/// The proof for the region `cells` of `vertex`: the obstacles of the blocked cells
/// next to it, and whether it reaches the workspace edge.
fn report(raster: &BlockedRaster, state: &mut [u8], cells: &[u32], vertex: Point) -> Split {
    let (nx, ny) = (raster.columns(), raster.rows());
    let mut wall = false;
    let mut count: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    for &c in cells {
        let (i, j) = ((c as usize) % nx, (c as usize) / nx);
        wall |= i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
        for (ni, nj) in neighbours((i, j), (nx, ny)) {
            let n = nj * nx + ni;
            if state[n] == BLOCKED {
                state[n] = COUNTED;
                if let Some(o) = raster.blocker(ni, nj) {
                    *count.entry(o).or_default() += 1;
                }
            }
        }
    }
    let mut blockers: Vec<(usize, u32)> = count.into_iter().map(|(o, n)| (n, o)).collect();
    blockers.sort_unstable_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    Split {
        vertex,
        blockers: blockers.into_iter().map(|(_, o)| o).collect(),
        wall,
        cells: cells.len(),
        cell: raster.cell_size(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Obstacle;
    use crate::fixtures::rect;

    fn pt(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    fn dot(x: f64, y: f64) -> Obstacle {
        Obstacle::Circle {
            center: pt(x, y),
            radius: 0.0,
        }
    }

    /// A thin wall across the workspace splits it: proved, the smaller side named, the
    /// wall first among its blockers, the workspace edge taking part.
    #[test]
    fn a_wall_across_the_site_is_proved() {
        let env = Environment::new(
            200.0,
            100.0,
            10.0,
            vec![dot(50.0, 20.0), rect(-5.0, 39.0, 205.0, 41.0)],
        )
        .unwrap();
        // the goal's side (above the wall) is the larger
        let p = prove_split(&env, pt(20.0, 10.0), pt(150.0, 90.0)).expect("a proof");
        assert_eq!(p.vertex, pt(20.0, 10.0));
        assert_eq!(p.blockers[0], 1, "{:?}", p.blockers);
        assert!(p.blockers.contains(&0) && p.wall);
        // from either end, the same side is named
        let q = prove_split(&env, pt(150.0, 90.0), pt(20.0, 10.0)).expect("a proof");
        assert_eq!(q.vertex, pt(20.0, 10.0));
    }

    /// Point obstacles exactly twice the clearance apart across the workspace: the
    /// inflated discs touch, and a path passes through each contact point (clear,
    /// at exactly the clearance from two obstacles): nothing is proved, whatever the
    /// cells' alignment with the contact points.
    #[test]
    fn touching_inflated_discs_are_not_a_split() {
        let c = 10.0;
        for (w, angle) in [(100.0, 0.0), (97.0, 0.0), (120.0, 0.3), (133.0, -0.7)] {
            // a row through the middle at `angle`, spaced 2c, reaching past the edges
            let (mid, d) = (pt(w / 2.0, 50.0), Point::from_angle(angle));
            let dots: Vec<Obstacle> = (-12..=12)
                .map(|k| {
                    let q = mid + d * (2.0 * c * f64::from(k));
                    dot(q.x, q.y)
                })
                .collect();
            let env = Environment::new(w, 100.0, c, dots).unwrap();
            let contact = mid + d * c;
            assert!(env.point_clear(contact), "{w} {angle}");
            let (a, b) = (pt(w / 2.0, 5.0), pt(w / 2.0, 95.0));
            assert!(env.point_clear(a) && env.point_clear(b));
            assert!(prove_split(&env, a, b).is_none(), "{w} {angle}");
        }
    }

    /// A corridor exactly twice the clearance wide (its centre line at exactly the
    /// clearance from both sides) is the only way through: nothing is proved.
    #[test]
    fn a_corridor_exactly_twice_the_clearance_is_open() {
        let c = 10.0;
        for x0 in [60.0, 61.3, 65.0 + 1.0 / 3.0] {
            let env = Environment::new(
                150.0,
                100.0,
                c,
                vec![
                    rect(-5.0, 40.0, x0, 60.0),
                    rect(x0 + 2.0 * c, 40.0, 155.0, 60.0),
                ],
            )
            .unwrap();
            let (a, b) = (pt(x0 + c, 10.0), pt(x0 + c, 90.0));
            assert!(env.point_clear(pt(x0 + c, 50.0)));
            assert!(prove_split(&env, a, b).is_none(), "{x0}");
        }
    }

    /// A vertex exactly at the clearance from an obstacle of the wall that splits the
    /// site: its cell is not blocked, and the split is proved.
    #[test]
    fn a_vertex_at_the_clearance_is_in_an_open_cell() {
        let c = 10.0;
        let env = Environment::new(100.0, 100.0, c, vec![rect(-5.0, 45.0, 105.0, 55.0)]).unwrap();
        let a = pt(37.0, 45.0 - c);
        assert!(env.point_clear(a));
        let p = prove_split(&env, a, pt(50.0, 90.0)).expect("a proof");
        assert_eq!(p.blockers, vec![0]);
    }

    /// A pocket: a vertex inside a ring of discs is named, from either end.
    #[test]
    fn the_enclosed_vertex_is_named() {
        let ring: Vec<Obstacle> = (0..16)
            .map(|k| {
                let q = pt(100.0, 100.0)
                    + Point::from_angle(f64::from(k) * std::f64::consts::FRAC_PI_8) * 40.0;
                Obstacle::Circle {
                    center: q,
                    radius: 6.0,
                }
            })
            .collect();
        let env = Environment::new(200.0, 200.0, 5.0, ring).unwrap();
        let (inside, outside) = (pt(100.0, 100.0), pt(10.0, 10.0));
        for (a, b) in [(inside, outside), (outside, inside)] {
            let p = prove_split(&env, a, b).expect("a proof");
            assert_eq!(p.vertex, inside);
            assert!(!p.wall);
            let mut ids = p.blockers.clone();
            ids.sort_unstable();
            assert_eq!(ids, (0..16).collect::<Vec<u32>>());
        }
    }

    /// A gap a little narrower than twice the clearance is closed, but cells of half the
    /// clearance cannot see it: nothing is proved (the search decides).
    #[test]
    fn a_gap_finer_than_the_cells_proves_nothing() {
        let c = 10.0;
        let env = Environment::new(
            100.0,
            100.0,
            c,
            vec![
                rect(-5.0, 45.0, 40.0, 55.0),
                rect(40.0 + 2.0 * c - 0.5, 45.0, 105.0, 55.0),
            ],
        )
        .unwrap();
        assert!(prove_split(&env, pt(50.0, 10.0), pt(50.0, 90.0)).is_none());
    }
}
