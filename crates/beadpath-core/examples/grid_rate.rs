//! Search rate of the grid search (profiling aid), on a 4000 x 4000 raster with 20 %
//! random blocked cells:
//! `cargo run --release -p beadpath-core --example grid_rate -- dijkstra [side] [queries]`
//! (side 4000 and 3 queries by default), or on a raster written by
//! `python -m benchmarks.peers.dump_scenes DIR --rasters` (the peer benchmark's own
//! search-rate queries): `... --example grid_rate -- astar file DIR/far_4000^2 [queries]`.
//! The first query on a new map also pays the OS's first touch of the search memory.
use beadpath_core::planners::grid::GridMap;
use std::time::Instant;

/// A raster and its query: cells, rows, columns, start and goal `(row, col)`.
type Raster = (Vec<bool>, usize, usize, usize, usize);

fn from_file(stem: &str) -> Raster {
    let head = std::fs::read_to_string(format!("{stem}.txt")).expect("STEM.txt");
    let v: Vec<usize> = head
        .split_whitespace()
        .map(|t| t.parse().expect("a number"))
        .collect();
    let (rows, cols) = (v[0], v[1]);
    let bytes = std::fs::read(format!("{stem}.bin")).expect("STEM.bin");
    assert_eq!(bytes.len(), rows * cols, "STEM.bin holds rows x cols bytes");
    let occ = bytes.iter().map(|&b| b != 0).collect();
    (occ, rows, cols, v[2] * cols + v[3], v[4] * cols + v[5])
}

fn random(n: usize) -> Raster {
    let mut s = 7u64;
    let occ: Vec<bool> = (0..n * n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11).is_multiple_of(5)
        })
        .collect();
    let free = |k: usize| {
        (0..n * n)
            .map(|i| (i + k) % (n * n))
            .find(|&i| !occ[i])
            .unwrap_or(0)
    };
    let (a, b) = (free(0), free(n * n - 1));
    (occ, n, n, a, b)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let astar = args.get(1).map(String::as_str) == Some("astar");
    let arg = |i: usize, d: usize| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(d);
    let (occ, rows, cols, a, b, queries) = if args.get(2).map(String::as_str) == Some("file") {
        let (occ, rows, cols, a, b) = from_file(args.get(3).expect("file STEM"));
        (occ, rows, cols, a, b, arg(4, 3))
    } else {
        let (occ, rows, cols, a, b) = random(arg(2, 4000));
        (occ, rows, cols, a, b, arg(3, 3))
    };
    let n = cols;
    let mut map = GridMap::new(occ.iter().copied(), rows, cols).unwrap();
    for _ in 0..queries {
        let t = Instant::now();
        let r = map.path((a / n, a % n), (b / n, b % n), astar).unwrap();
        let dt = t.elapsed().as_secs_f64();
        println!(
            "{} expansions in {:.3} ms: {:.2} M/s, cost {:.3}",
            r.expansions,
            dt * 1e3,
            r.expansions as f64 / dt / 1e6,
            r.cost
        );
    }
}
