//! The raw-grid search (`GridMap`, both A* and bidirectional Dijkstra) against a plain
//! reference Dijkstra written from the MovingAI rules, on random occupancy grids, with
//! one map answering many queries in a row (so reused search memory is exercised).
use beadpath_core::planners::grid::GridMap;
use proptest::prelude::*;
use std::f64::consts::SQRT_2;

const DIRS: [(i64, i64); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// True when the 8-connected move from (r, c) by (dr, dc) is allowed: inside, onto a
/// free cell, and a diagonal only with both orthogonal neighbours free.
fn allowed(occ: &[bool], rows: usize, cols: usize, r: i64, c: i64, dr: i64, dc: i64) -> bool {
    let free = |r: i64, c: i64| {
        r >= 0
            && c >= 0
            && r < rows as i64
            && c < cols as i64
            && !occ[r as usize * cols + c as usize]
    };
    free(r, c)
        && free(r + dr, c + dc)
        && (dr == 0 || dc == 0 || (free(r + dr, c) && free(r, c + dc)))
}

/// Reference: O(n^2) Dijkstra, no queue tricks.
fn reference(occ: &[bool], rows: usize, cols: usize, s: usize, g: usize) -> f64 {
    let n = rows * cols;
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[s] = 0.0;
    while let Some(u) = (0..n)
        .filter(|&u| !done[u] && dist[u].is_finite())
        .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    {
        done[u] = true;
        let (r, c) = ((u / cols) as i64, (u % cols) as i64);
        for &(dc, dr) in &DIRS {
            if allowed(occ, rows, cols, r, c, dr, dc) {
                let v = ((r + dr) as usize) * cols + (c + dc) as usize;
                let w = if dr != 0 && dc != 0 { SQRT_2 } else { 1.0 };
                if dist[u] + w < dist[v] {
                    dist[v] = dist[u] + w;
                }
            }
        }
    }
    dist[g]
}

fn grid() -> impl Strategy<Value = (usize, usize, Vec<bool>, Vec<(usize, usize)>)> {
    (2usize..18, 2usize..18).prop_flat_map(|(rows, cols)| {
        (
            Just(rows),
            Just(cols),
            proptest::collection::vec(proptest::bool::weighted(0.3), rows * cols),
            proptest::collection::vec((0..rows, 0..cols), 2..12),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn gridmap_costs_and_paths_match_the_reference((rows, cols, occ, cells) in grid()) {
        let mut map = GridMap::new(occ.iter().copied(), rows, cols).unwrap();
        for pair in cells.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let (sa, sb) = (a.0 * cols + a.1, b.0 * cols + b.1);
            let want = if occ[sa] || occ[sb] { f64::INFINITY } else { reference(&occ, rows, cols, sa, sb) };
            for astar in [true, false] {
                let got = map.path(a, b, astar).unwrap();
                if want.is_infinite() {
                    prop_assert!(got.cells.is_none() && got.cost.is_infinite(), "{a:?}->{b:?} astar {astar}: {got:?}");
                    continue;
                }
                prop_assert!((got.cost - want).abs() <= 1e-9 * (1.0 + want), "{a:?}->{b:?} astar {astar}: {} vs {want}", got.cost);
                let path = got.cells.expect("a path");
                prop_assert_eq!(path[0], a);
                prop_assert_eq!(*path.last().unwrap(), b);
                let mut len = 0.0;
                for w in path.windows(2) {
                    let (dr, dc) = (w[1].0 as i64 - w[0].0 as i64, w[1].1 as i64 - w[0].1 as i64);
                    prop_assert!(dr.abs() <= 1 && dc.abs() <= 1 && (dr, dc) != (0, 0));
                    prop_assert!(allowed(&occ, rows, cols, w[0].0 as i64, w[0].1 as i64, dr, dc), "illegal move {w:?}");
                    len += if dr != 0 && dc != 0 { SQRT_2 } else { 1.0 };
                }
                prop_assert!((len - want).abs() <= 1e-9 * (1.0 + want), "path length {len} vs {want}");
            }
        }
    }
}

/// Cells reachable from `s` by allowed moves (breadth-first): the independent answer to
/// "is there a path at all" on maps too big for [`reference`].
fn reachable(occ: &[bool], rows: usize, cols: usize, s: usize) -> Vec<bool> {
    let mut seen = vec![false; rows * cols];
    if occ[s] {
        return seen;
    }
    seen[s] = true;
    let mut queue = std::collections::VecDeque::from([s]);
    while let Some(u) = queue.pop_front() {
        let (r, c) = ((u / cols) as i64, (u % cols) as i64);
        for &(dc, dr) in &DIRS {
            if allowed(occ, rows, cols, r, c, dr, dc) {
                let v = ((r + dr) as usize) * cols + (c + dc) as usize;
                if !seen[v] {
                    seen[v] = true;
                    queue.push_back(v);
                }
            }
        }
    }
    seen
}

/// Maps large enough that A*'s flood from the goals starts (beyond 4096 expansions),
/// dense enough to split into components: A* agrees with bidirectional Dijkstra (checked
/// against the reference above on small maps) in cost, and both agree with a plain
/// breadth-first search on whether a path exists.
#[test]
fn large_maps_with_pockets_agree() {
    let mut rng = beadpath_core::planners::sampling::rng::Sampler::new(5);
    let mut u = move || rng.unit();
    for case in 0..12 {
        let (rows, cols) = (120 + case * 7, 150 - case * 3);
        let density = 0.30 + 0.012 * case as f64;
        let occ: Vec<bool> = (0..rows * cols).map(|_| u() < density).collect();
        let mut map = GridMap::new(occ.iter().copied(), rows, cols).unwrap();
        for q in 0..25 {
            let a = ((u() * rows as f64) as usize, (u() * cols as f64) as usize);
            let b = ((u() * rows as f64) as usize, (u() * cols as f64) as usize);
            let (sa, sb) = (a.0 * cols + a.1, b.0 * cols + b.1);
            let exists = !occ[sb] && reachable(&occ, rows, cols, sa)[sb];
            let x = map.path(a, b, true).unwrap();
            let y = map.path(a, b, false).unwrap();
            assert_eq!(x.cells.is_some(), exists, "case {case} query {q} A*");
            assert_eq!(y.cells.is_some(), exists, "case {case} query {q} Dijkstra");
            if exists {
                assert!(
                    (x.cost - y.cost).abs() <= 1e-9 * (1.0 + y.cost),
                    "case {case} query {q}"
                );
            }
        }
    }
}

/// A goal walled into a small pocket of a big open map: A* proves it unreachable from
/// the goal side, after far fewer expansions than the start's component holds.
#[test]
fn astar_proves_a_walled_in_goal_unreachable_quickly() {
    let (rows, cols) = (400usize, 400usize);
    let mut occ = vec![false; rows * cols];
    // a ring of blocked cells around (300, 300), leaving a 5 x 5 pocket inside
    for r in 297..=303 {
        for c in 297..=303 {
            if r == 297 || r == 303 || c == 297 || c == 303 {
                occ[r * cols + c] = true;
            }
        }
    }
    let mut map = GridMap::new(occ.iter().copied(), rows, cols).unwrap();
    let r = map.path((10, 10), (300, 300), true).unwrap();
    assert!(r.cells.is_none() && r.cost.is_infinite());
    assert!(r.expansions < 20_000, "{} expansions", r.expansions);
    // and the reverse query: the start in the pocket exhausts the pocket itself
    let r = map.path((300, 300), (10, 10), true).unwrap();
    assert!(
        r.cells.is_none() && r.expansions < 100,
        "{} expansions",
        r.expansions
    );
    // a reachable goal beside the pocket is still found, at the Dijkstra cost
    let x = map.path((10, 10), (300, 310), true).unwrap();
    let y = map.path((10, 10), (300, 310), false).unwrap();
    assert!(x.cells.is_some() && (x.cost - y.cost).abs() <= 1e-9 * y.cost);
}
