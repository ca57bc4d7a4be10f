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
