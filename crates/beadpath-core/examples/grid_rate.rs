//! Search rate on a 4000 x 4000 raster with 20 % random blocked cells (profiling aid):
//! `cargo run --release -p beadpath-core --example grid_rate -- dijkstra [side] [queries]`
//! (side 4000 and 3 queries by default).
use beadpath_core::planners::grid::GridMap;
use std::time::Instant;
fn main() {
    let astar = std::env::args().nth(1).as_deref() == Some("astar");
    let arg = |i: usize, d: usize| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let n = arg(2, 4000);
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
    let mut map = GridMap::new(occ.iter().copied(), n, n).unwrap();
    for _ in 0..arg(3, 3) {
        let t = Instant::now();
        let r = map.path((a / n, a % n), (b / n, b % n), astar).unwrap();
        let dt = t.elapsed().as_secs_f64();
        println!(
            "{} expansions in {dt:.3} s: {:.2} M/s, cost {:.3}",
            r.expansions,
            r.expansions as f64 / dt / 1e6,
            r.cost
        );
    }
}
