//! Repairing a lattice after its environment changed within a box (an obstacle added or
//! taken away on a prepared site): the nodes the change can reach are built again as a
//! build on the new environment builds them, the rest are kept. The repaired lattice is
//! the one [`EnvGrid::build_at`] builds on the new environment, node for node (the test
//! below compares them after random changes).

use super::lattice::{cell_ceil, cell_floor, node_coord, DIRS, NODE_BLOCKED};
use super::occupancy::{stamp_obstacle, EnvGrid};
use crate::env::Environment;
use crate::geometry::Point;

/// The border bits [`super::lattice::Lattice::seal_border`] sets on node `(i, j)` of an
/// `nx` x `ny` lattice (the moves that would leave it).
fn seal_bits(i: usize, j: usize, nx: usize, ny: usize) -> u16 {
    let mut b = 0;
    if j == 0 {
        b |= 0b1110_0000;
    }
    if j == ny - 1 {
        b |= 0b0000_1110;
    }
    if i == 0 {
        b |= 0b0011_1000;
    }
    if i == nx - 1 {
        b |= 0b1000_0011;
    }
    b
}

impl EnvGrid {
    /// Make the lattice that of `env`, which differs from the environment it was built
    /// on only by obstacles whose regions lie within the box `(lo, hi)` (added or taken
    /// away). The nodes whose mask changed, in order.
    ///
    /// Every node an obstacle in the box can touch lies within the clearance and three
    /// cells of the box (its own footprint, the far ends of the moves it blocks, the
    /// neighbours that lose a move to a node it blocks): those are stamped again, on a
    /// local lattice one node wider, by every obstacle of `env` whose footprint reaches
    /// them, and take their lost moves from the local lattice.
    pub(crate) fn refresh(&mut self, env: &Environment, lo: Point, hi: Point) -> Vec<u32> {
        let (nx, ny) = (self.lattice.nx, self.lattice.ny);
        let size = self.size;
        let (fx, fy) = self.offset;
        let c = env.clearance();
        let m = c + 4.0 * size;
        if hi.x + m < 0.0 || hi.y + m < 0.0 || lo.x - m > env.width() || lo.y - m > env.height() {
            return Vec::new();
        }
        let (i0, i1) = (
            cell_floor((lo.x - m) / size - fx, nx),
            cell_ceil((hi.x + m) / size - fx, nx),
        );
        let (j0, j1) = (
            cell_floor((lo.y - m) / size - fy, ny),
            cell_ceil((hi.y + m) / size - fy, ny),
        );
        // the local lattice: one node more on each side (its edge nodes are incomplete)
        let (a0, a1) = (i0.saturating_sub(1), (i1 + 1).min(nx - 1));
        let (b0, b1) = (j0.saturating_sub(1), (j1 + 1).min(ny - 1));
        let (wn, wm) = (a1 - a0 + 1, b1 - b0 + 1);
        let mut local = vec![0u16; wn * wm];
        let offset = (fx + a0 as f64, fy + b0 as f64);
        let (wlo, whi) = (
            Point::new(node_coord(a0, size, fx), node_coord(b0, size, fy)),
            Point::new(node_coord(a1, size, fx), node_coord(b1, size, fy)),
        );
        let reach = c + 3.0 * size;
        for o in env.obstacles() {
            let (olo, ohi) = o.bbox();
            if ohi.x + reach < wlo.x
                || ohi.y + reach < wlo.y
                || olo.x - reach > whi.x
                || olo.y - reach > whi.y
            {
                continue;
            }
            stamp_obstacle(
                &mut local,
                (wn, wm),
                size,
                offset,
                o,
                c,
                (env.width(), env.height()),
            );
        }
        // the moves each node loses to a blocked neighbour (all of a blocked node's)
        let blocked = |k: usize| local[k] & NODE_BLOCKED != 0;
        let mut changed = Vec::new();
        for j in j0..=j1 {
            for i in i0..=i1 {
                let k = (j - b0) * wn + (i - a0);
                let mut mask = local[k];
                if blocked(k) {
                    mask |= 0xFF;
                } else {
                    for (d, &(dx, dy)) in DIRS.iter().enumerate() {
                        let (vi, vj) = (i as i64 + dx, j as i64 + dy);
                        if vi < a0 as i64 || vj < b0 as i64 || vi > a1 as i64 || vj > b1 as i64 {
                            continue;
                        }
                        if blocked((vj as usize - b0) * wn + (vi as usize - a0)) {
                            mask |= 1 << d;
                        }
                    }
                }
                mask |= seal_bits(i, j, nx, ny);
                let n = j * nx + i;
                if self.lattice.mask[n] != mask {
                    self.lattice.mask[n] = mask;
                    changed.push(n as u32);
                }
            }
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Obstacle;
    use crate::geometry::Polygon;

    /// After every random insertion or removal (discs of every size, points, polygons,
    /// near the workspace's edge too), the repaired lattice is the one built afresh.
    #[test]
    fn a_repaired_lattice_is_the_fresh_one() {
        let mut rng = crate::fixtures::XorShift(0x9E37_79B9_7F4A_7C15u64);
        let mut u = move || rng.unit();
        for case in 0..30 {
            let (w, h) = (300.0 + 200.0 * u(), 200.0 + 200.0 * u());
            let c = [0.0, 5.0, 20.0][case % 3];
            let size = [12.0, 7.3, 5.0][(case / 3) % 3];
            let offset = if case % 2 == 0 {
                (0.5, 0.5)
            } else {
                (u(), u())
            };
            let mut obs: Vec<Obstacle> = Vec::new();
            let mut env = Environment::new(w, h, c, obs.clone()).unwrap();
            let mut grid = EnvGrid::build_at(&env, size, offset).unwrap();
            for step in 0..12 {
                let remove = !obs.is_empty() && u() < 0.35;
                let gone = if remove {
                    let k = (u() * obs.len() as f64) as usize % obs.len();
                    Some(obs.remove(k))
                } else {
                    let (x, y) = (u() * (w + 40.0) - 20.0, u() * (h + 40.0) - 20.0);
                    obs.push(if u() < 0.3 {
                        Obstacle::Polygon(Polygon::new(vec![
                            Point::new(x, y),
                            Point::new(x + 40.0 * u() + 5.0, y + 3.0),
                            Point::new(x + 10.0, y + 30.0 * u() + 5.0),
                        ]))
                    } else {
                        Obstacle::Circle {
                            center: Point::new(x, y),
                            radius: if u() < 0.3 { 0.0 } else { 30.0 * u() },
                        }
                    });
                    None
                };
                let o = gone.unwrap_or_else(|| obs.last().unwrap().clone());
                env = Environment::new(w, h, c, obs.clone()).unwrap();
                let (lo, hi) = o.bbox();
                let changed = grid.refresh(&env, lo, hi);
                let fresh = EnvGrid::build_at(&env, size, offset).unwrap();
                assert_eq!(
                    grid.lattice.mask, fresh.lattice.mask,
                    "case {case} step {step}"
                );
                assert!(changed.windows(2).all(|p| p[0] < p[1]));
            }
        }
    }
}
