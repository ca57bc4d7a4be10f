//! From structures to strokes: the shared points snapped together, the legs split at T
//! junctions, and (optionally) the structures that meet joined into as few strokes as
//! possible, so the pump stops less often.
//!
//! Two design vertices within [`SNAP`] of each other are one point (the earlier one's
//! coordinates); a vertex within [`SNAP`] of another structure's leg, away from its ends,
//! splits that leg there (a T junction). Joining works per group of structures that can
//! print as one bead (the same bead width, clearance and layers): their legs are the edges
//! of a graph on the shared points, and each connected part is covered by the fewest
//! trails (Euler: one per pair of odd points, or one closed stroke when there is none),
//! continuing as straight as the graph allows at every point.

use crate::geometry::{Point, Segment};
use crate::print::{PrintStructure, Stroke, StrokePart};
use std::collections::{BTreeMap, HashMap};

/// Distance (mm) within which two design points are one.
pub const SNAP: f64 = 1e-6;

/// One leg of a structure after snapping and splitting: its ends and where it comes from.
#[derive(Clone, Copy, Debug)]
struct Edge {
    a: Point,
    b: Point,
    part: StrokePart,
}

/// A uniform grid of points for the near-point queries of [`edges`] (snapping, T
/// junctions): cells of side `side`, keyed by their integer coordinates.
struct PointGrid {
    side: f64,
    cells: HashMap<(i64, i64), Vec<(Point, usize)>>,
}

impl PointGrid {
    fn key(&self, p: Point) -> (i64, i64) {
        (
            (p.x / self.side).floor() as i64,
            (p.y / self.side).floor() as i64,
        )
    }

    /// The points (with their structure) in the cells that the box `lo..hi` grown by
    /// `SNAP` meets.
    fn near(&self, lo: Point, hi: Point) -> impl Iterator<Item = &(Point, usize)> {
        let g = Point::new(SNAP, SNAP);
        let (k0, k1) = (self.key(lo - g), self.key(hi + g));
        (k0.1..=k1.1)
            .flat_map(move |j| (k0.0..=k1.0).map(move |i| (i, j)))
            .filter_map(|k| self.cells.get(&k))
            .flatten()
    }

    /// The points in the cells within one cell of the segment `a`-`b` (a corridor
    /// wider than `SNAP` on both sides, the cells along it found by steps of half a cell).
    fn along(&self, a: Point, b: Point) -> Vec<(Point, usize)> {
        let steps = ((b - a).norm() / (0.5 * self.side)).ceil().max(1.0) as usize;
        let mut keys: Vec<(i64, i64)> = Vec::with_capacity(9 * (steps + 1));
        for k in 0..=steps {
            let (cx, cy) = self.key(a + (b - a) * (k as f64 / steps as f64));
            for dj in -1..=1 {
                for di in -1..=1 {
                    keys.push((cx + di, cy + dj));
                }
            }
        }
        keys.sort_unstable();
        keys.dedup();
        keys.iter()
            .filter_map(|k| self.cells.get(k))
            .flatten()
            .copied()
            .collect()
    }
}

/// The structures' legs with shared points snapped and T junctions split, per structure.
fn edges(structures: &[PrintStructure]) -> Vec<Vec<Edge>> {
    // every design point, snapped to the first one within SNAP (a grid of cells of
    // 1000 SNAP: a point's match is in its cell or a neighbour)
    let mut snap_grid = PointGrid {
        side: 1000.0 * SNAP,
        cells: HashMap::new(),
    };
    let mut snap = |p: Point| -> Point {
        let found = snap_grid
            .near(p, p)
            .find(|(q, _)| (*q - p).norm() <= SNAP)
            .map(|(q, _)| *q);
        if let Some(q) = found {
            return q;
        }
        let k = snap_grid.key(p);
        snap_grid.cells.entry(k).or_default().push((p, 0));
        p
    };
    let snapped: Vec<Vec<Point>> = structures
        .iter()
        .map(|s| s.vertices.iter().map(|&v| snap(v)).collect())
        .collect();
    // the snapped points by structure, in a grid of about one point a cell
    let all: Vec<(Point, usize)> = snapped
        .iter()
        .enumerate()
        .flat_map(|(si, v)| v.iter().map(move |&p| (p, si)))
        .collect();
    let (mut lo, mut hi) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for (p, _) in &all {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let extent = (hi.x - lo.x).max(hi.y - lo.y).max(1.0);
    let mut grid = PointGrid {
        side: (extent / (all.len() as f64).sqrt().max(1.0)).max(1000.0 * SNAP),
        cells: HashMap::new(),
    };
    for &(p, si) in &all {
        let k = grid.key(p);
        grid.cells.entry(k).or_default().push((p, si));
    }
    let mut out = Vec::with_capacity(structures.len());
    for (si, s) in structures.iter().enumerate() {
        let v = &snapped[si];
        let n = v.len();
        let count = if s.closed { n } else { n.saturating_sub(1) };
        let mut legs = Vec::new();
        for i in 0..count {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let seg = Segment::new(a, b);
            // points of other structures on this leg, away from its ends: T junctions
            let mut cuts: Vec<(f64, Point)> = grid
                .along(a, b)
                .into_iter()
                .filter(|&(_, sj)| sj != si)
                .map(|(p, _)| p)
                .filter(|&p| (p - a).norm() > SNAP && (p - b).norm() > SNAP)
                .filter(|&p| seg.dist_point(p) <= SNAP)
                .map(|p| ((p - a).dot(b - a), p))
                .collect();
            cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
            cuts.dedup_by(|x, y| x.1 == y.1);
            let mut from = a;
            for (_, p) in cuts {
                legs.push(Edge {
                    a: from,
                    b: p,
                    part: StrokePart {
                        structure: si,
                        leg: i,
                        reversed: false,
                    },
                });
                from = p;
            }
            legs.push(Edge {
                a: from,
                b,
                part: StrokePart {
                    structure: si,
                    leg: i,
                    reversed: false,
                },
            });
        }
        out.push(legs);
    }
    out
}

/// The strokes of `structures`: one per structure (its legs split at T junctions), or
/// with `join`, the fewest that cover each group of structures that meet.
#[must_use]
pub fn strokes(structures: &[PrintStructure], join: bool) -> Vec<Stroke> {
    let per = edges(structures);
    let stroke_of = |s: &PrintStructure, legs: &[Edge], closed: bool| {
        let mut vertices: Vec<Point> = legs.iter().map(|e| e.a).collect();
        if !closed {
            vertices.push(legs.last().map_or(Point::new(0.0, 0.0), |e| e.b));
        }
        Stroke {
            vertices,
            closed,
            parts: legs.iter().map(|e| e.part).collect(),
            bead_width: s.bead_width,
            clearance: s.clearance,
            first_layer: s.first_layer,
            layers: s.layers,
        }
    };
    if !join {
        return structures
            .iter()
            .zip(&per)
            .map(|(s, legs)| stroke_of(s, legs, s.closed))
            .collect();
    }
    // groups of structures that may share a bead, in the order of their first member
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, s) in structures.iter().enumerate() {
        let key = |t: &PrintStructure| {
            (
                t.bead_width.to_bits(),
                t.clearance.to_bits(),
                t.first_layer,
                t.layers,
            )
        };
        match groups.iter_mut().find(|g| key(&structures[g[0]]) == key(s)) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    let mut out = Vec::new();
    for g in groups {
        let edges: Vec<Edge> = g.iter().flat_map(|&i| per[i].iter().copied()).collect();
        for (legs, closed) in trails(&edges) {
            out.push(stroke_of(&structures[g[0]], &legs, closed));
        }
    }
    out
}

/// The fewest trails covering `edges`, each as its edges in order (oriented) and
/// whether it is closed. A connected part with `2k` odd points gives `k` open trails
/// (`k >= 1`), one without gives a closed trail.
fn trails(edges: &[Edge]) -> Vec<(Vec<Edge>, bool)> {
    // points by exact coordinates (snapped), in the order met
    let mut ids: BTreeMap<(u64, u64), usize> = BTreeMap::new();
    let mut at: Vec<Point> = Vec::new();
    let mut id = |p: Point| {
        *ids.entry((p.x.to_bits(), p.y.to_bits()))
            .or_insert_with(|| {
                at.push(p);
                at.len() - 1
            })
    };
    let ends: Vec<(usize, usize)> = edges.iter().map(|e| (id(e.a), id(e.b))).collect();
    let n = at.len();
    // incidence: (edge, true when leaving from its a end), virtual edges after the real
    let mut inc: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut all: Vec<(usize, usize)> = ends.clone();
    for (k, &(a, b)) in ends.iter().enumerate() {
        inc[a].push(k);
        inc[b].push(k);
    }
    // connected parts (union-find)
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for &(a, b) in &ends {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let real = edges.len();
    let mut out = Vec::new();
    let mut used = vec![false; real];
    let mut parts: Vec<usize> = Vec::new();
    for &(a, _) in &ends {
        let r = root(&mut parent, a);
        if !parts.contains(&r) {
            parts.push(r);
        }
    }
    for r in parts {
        // odd points of the part, paired nearest first by virtual edges
        let mut odd: Vec<usize> = (0..n)
            .filter(|&v| root(&mut parent, v) == r && inc[v].len() % 2 == 1)
            .collect();
        let closed = odd.is_empty();
        while odd.len() > 2 {
            let a = odd.remove(0);
            let (k, _) = odd
                .iter()
                .enumerate()
                .map(|(k, &b)| (k, (at[a] - at[b]).norm()))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap_or((0, 0.0));
            let b = odd.remove(k);
            all.push((a, b));
            let e = all.len() - 1;
            inc[a].push(e);
            inc[b].push(e);
        }
        // an Euler circuit (or path between the last two odd points), Hierholzer
        let start = if odd.len() == 2 {
            odd[0]
        } else {
            ends.iter()
                .map(|&(a, _)| a)
                .find(|&a| root(&mut parent, a) == r)
                .unwrap_or(0)
        };
        let mut taken = vec![false; all.len()];
        let mut stack: Vec<(usize, Option<usize>)> = vec![(start, None)];
        let mut circuit: Vec<(usize, Option<usize>)> = Vec::new();
        while let Some(&(v, came)) = stack.last() {
            // continue as straight as possible
            let heading = came.map(|e| {
                let (a, b) = all[e];
                let from = if b == v { a } else { b };
                at[v] - at[from]
            });
            let next = inc[v]
                .iter()
                .copied()
                .filter(|&e| !taken[e])
                .max_by(|&x, &y| {
                    let turn = |e: usize| {
                        let (a, b) = all[e];
                        let to = if a == v { b } else { a };
                        let d = at[to] - at[v];
                        heading.map_or(0.0, |h| {
                            let den = h.norm() * d.norm();
                            if den > 0.0 {
                                h.dot(d) / den
                            } else {
                                0.0
                            }
                        })
                    };
                    turn(x).total_cmp(&turn(y)).then(y.cmp(&x))
                });
            match next {
                Some(e) => {
                    taken[e] = true;
                    let (a, b) = all[e];
                    stack.push((if a == v { b } else { a }, Some(e)));
                }
                None => {
                    circuit.push((v, came));
                    stack.pop();
                }
            }
        }
        circuit.reverse();
        // the walk as oriented edges; virtual edges split it into trails
        let mut walk: Vec<(usize, usize)> = Vec::new(); // (edge, from point)
        for k in 1..circuit.len() {
            if let Some(e) = circuit[k].1 {
                walk.push((e, circuit[k - 1].0));
            }
        }
        // all but two odd points are paired, so the walk runs between those two (or is a
        // circuit without virtual edges): no virtual edge is at either end of it
        let mut current: Vec<Edge> = Vec::new();
        for (e, from) in walk {
            if e >= real {
                if !current.is_empty() {
                    out.push((std::mem::take(&mut current), false));
                }
                continue;
            }
            used[e] = true;
            let mut edge = edges[e];
            if ends[e].0 != from {
                edge = Edge {
                    a: edge.b,
                    b: edge.a,
                    part: StrokePart {
                        reversed: !edge.part.reversed,
                        ..edge.part
                    },
                };
            }
            current.push(edge);
        }
        if !current.is_empty() {
            let is_closed = closed && current.first().map(|e| e.a) == current.last().map(|e| e.b);
            out.push((current, is_closed));
        }
    }
    debug_assert!(used.iter().all(|&u| u), "every leg is in a trail");
    out
}
