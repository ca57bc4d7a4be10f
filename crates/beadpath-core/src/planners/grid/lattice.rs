//! The lattice: an 8-connected grid of nodes (at cell centres by default, or at any
//! offset within a cell: see [`node_coord`]) with, per node, one mask
//! word of blocked bits (the node, and each of its eight moves), folded once after the
//! obstacles are stamped so that a search reads one word per node it expands; and the
//! node-coordinate helpers.

use std::f64::consts::SQRT_2;

/// Bit of a cell's mask: the node itself is blocked.
pub(super) const NODE_BLOCKED: u16 = 1 << 8;
/// Neighbour offsets; direction `d` and `d + 4` are opposite.
pub(crate) const DIRS: [(i64, i64); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// An 8-connected lattice with per-node blocked bits and per-direction blocked edges.
///
/// Once built (`finish`), bit `d` of a node's mask says whether the move in direction
/// `d` is unusable for any reason (edge not clear, neighbour blocked, corner cut where
/// that rule applies, off the grid), so a search reads one word per node it expands.
#[derive(Clone, Debug, Default)]
pub struct Lattice {
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) mask: Vec<u16>,
    /// Index offset of a move in each direction.
    pub(super) off: [isize; 8],
}

impl Lattice {
    /// Number of columns.
    #[must_use]
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Number of rows.
    #[must_use]
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// The lattice of `nx` x `ny` nodes whose masks (blocked bits and blocked edges)
    /// are `mask`, finished ([`Lattice::finish`] with `no_corner_cutting`).
    pub(super) fn from_masks(
        nx: usize,
        ny: usize,
        mask: Vec<u16>,
        no_corner_cutting: bool,
    ) -> Self {
        let mut l = Self {
            nx,
            ny,
            mask,
            off: [0; 8],
        };
        l.finish(no_corner_cutting);
        l
    }

    pub(super) fn blocked(&self, n: usize) -> bool {
        self.mask[n] & NODE_BLOCKED != 0
    }

    /// Visit the usable moves from node `u`: `f(v, cost)` per free neighbour whose move
    /// is usable (see [`Lattice::finish`]).
    #[inline]
    pub(super) fn moves(&self, u: usize, step: f64, mut f: impl FnMut(usize, f64)) {
        // `finish` folded every reason a move is unusable into the low mask bits.
        let mut free = !self.mask[u] & 0xFF;
        let diag = step * SQRT_2;
        while free != 0 {
            let d = free.trailing_zeros() as usize;
            free &= free - 1;
            let v = (u as isize + self.off[d]) as usize;
            f(v, if d % 2 == 1 { diag } else { step });
        }
    }

    /// Fold into each node's mask every reason a move is unusable: a move off the grid,
    /// onto a blocked node, and, with `no_corner_cutting` (the MovingAI rule of raw
    /// occupancy grids), diagonally past a blocked orthogonal neighbour; a blocked node
    /// gets no moves. Called once, after all stamping: one branch-free pass over the
    /// nodes, reading the blocked bits of each node's eight neighbours from a copy
    /// padded by a free border (the compiler vectorises it).
    pub(super) fn finish(&mut self, no_corner_cutting: bool) {
        // with the rule, a diagonal also needs both orthogonal neighbours free
        let corner = u16::from(no_corner_cutting);
        let (nx, ny) = (self.nx, self.ny);
        for (d, &(dx, dy)) in DIRS.iter().enumerate() {
            self.off[d] = dy as isize * nx as isize + dx as isize;
        }
        self.seal_border();
        // blocked bits, 1 or 0, on an (nx + 2) x (ny + 2) grid with a free border
        let w = nx + 2;
        let mut blk = vec![0u16; w * (ny + 2)];
        for (row, src) in blk[w..].chunks_exact_mut(w).zip(self.mask.chunks_exact(nx)) {
            for (b, &m) in row[1..=nx].iter_mut().zip(src) {
                *b = (m >> 8) & 1;
            }
        }
        for (j, row) in self.mask.chunks_exact_mut(nx).enumerate() {
            // rows j - 1, j, j + 1 of the padded grid, each as three windows of `nx`
            // cells shifted by 0, 1 and 2 columns (west, here, east), all of one length
            // so that the loop below has no bounds checks and vectorises
            let win = |r: usize, k: usize| &blk[r * w + k..][..nx];
            let (sw, s, se) = (win(j, 0), win(j, 1), win(j, 2));
            let (wst, own, e) = (win(j + 1, 0), win(j + 1, 1), win(j + 1, 2));
            let (nw, n, ne) = (win(j + 2, 0), win(j + 2, 1), win(j + 2, 2));
            for i in 0..nx {
                let (e, ne, n, nw) = (e[i], ne[i], n[i], nw[i]);
                let (wst, sw, s, se) = (wst[i], sw[i], s[i], se[i]);
                // directions as in DIRS: 0 E, 1 NE, 2 N, 3 NW, 4 W, 5 SW, 6 S, 7 SE
                let lost = e
                    | ((ne | (corner & (n | e))) << 1)
                    | (n << 2)
                    | ((nw | (corner & (n | wst))) << 3)
                    | (wst << 4)
                    | ((sw | (corner & (s | wst))) << 5)
                    | (s << 6)
                    | ((se | (corner & (s | e))) << 7);
                // a blocked node (bit 8 of its own mask) loses every move
                row[i] |= lost | (0u16.wrapping_sub(own[i]) & 0xFF);
            }
        }
    }

    /// Block every move that would leave the grid.
    pub(super) fn seal_border(&mut self) {
        let (nx, ny) = (self.nx, self.ny);
        // directions (see DIRS) that leave through each side
        let (right, up, left, down): (u16, u16, u16, u16) =
            (0b1000_0011, 0b0000_1110, 0b0011_1000, 0b1110_0000);
        for i in 0..nx {
            self.mask[i] |= down;
            self.mask[(ny - 1) * nx + i] |= up;
        }
        for j in 0..ny {
            self.mask[j * nx] |= left;
            self.mask[j * nx + nx - 1] |= right;
        }
    }
}

/// Coordinate of node index `i` along an axis, `(i + offset) size`: with the default
/// offset 0.5 the centre of cell `i`, with 0 PythonRobotics' `i * resolution`. Node
/// indices fit in `u32` (the lattice has fewer than `u32::MAX` nodes), and the `u32`
/// conversion is cheaper than the `usize` one and gives the same value.
#[inline]
pub(super) fn node_coord(i: usize, size: f64, offset: f64) -> f64 {
    (i as u32 as f64 + offset) * size
}

/// `floor(v)` clamped to `0..n`, for a node range's lower end (`as` saturates and maps
/// NaN to 0; truncation is the floor for `v >= 0`, and below 0 both clamp to 0).
#[inline]
pub(super) fn cell_floor(v: f64, n: usize) -> usize {
    (v as i64).clamp(0, n as i64 - 1) as usize
}

/// `ceil(v)` clamped to `0..n`, for a node range's upper end.
#[inline]
pub(super) fn cell_ceil(v: f64, n: usize) -> usize {
    let t = v as i64;
    t.saturating_add(i64::from((t as f64) < v))
        .clamp(0, n as i64 - 1) as usize
}
