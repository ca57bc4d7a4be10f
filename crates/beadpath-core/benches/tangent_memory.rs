//! Memory of `tangent` at site scale, measured by a counting global allocator in this
//! bench binary (every byte the process asks the allocator for, live and peak; the
//! allocator's own overhead and the pages it keeps are not counted).
//!
//! The open wall at the paper's density (64 point obstacles per 800 x 800 mm, clearance
//! 20) on a square site of `n` obstacles, `n` from 1,024 to 65,536 (or the sizes given as
//! arguments; `quick` for 1,024 and 4,096 only), the leg from (1/8, 1/8) to (7/8, 7/8) of
//! the site, on the first 3 seeds whose leg ends are clear (`seeds=N` for more). Per
//! size, the median over the seeds of the bytes per obstacle of:
//!
//! - `env`: the [`Environment`] (the obstacles it holds and its index), live after the
//!   build;
//! - `scene`: what `tangent`'s `prepare` keeps (wrap discs, their bucket grid, the empty
//!   list cache);
//! - `leg`: what one leg leaves behind (the tangent lists it built, kept for later legs),
//!   and `leg peak`: the most held during the leg above what was live before it (the
//!   search's heap, records, closed set and segment verdicts, dropped at its end);
//! - `site`: a prepared [`Site`] after 10 legs (`legs=N` for another count) planned on
//!   it with `tangent` (the diagonal and seeded legs of at least half the side), all it
//!   holds: environment, kept planner, scene and lists.
//!
//! With `grid`, the grid planners' bytes per lattice node on the same sites (cell 12 mm):
//! the lattice `prepare` keeps, and the most held during the diagonal leg.
//! `BEADPATH_MEMORY_SIZES=1` also prints, per seed and stage, the allocation sizes
//! holding the most bytes (what dominates), and the site's bytes after 1, 2, 4, ... legs. Figures are for notes, never for pass/fail.
//! `cargo bench -p beadpath-core --bench tangent_memory [-- quick] [-- grid] [-- seeds=N]
//! [-- legs=N] [-- 1024 4096]`.

use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{random_points, SplitMix64};
use beadpath_core::geometry::Point;
use beadpath_core::planning::{registry, LegContext, Planner};
use beadpath_core::site::Site;
use beadpath_core::structure::{PlanOptions, Structure};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

/// Allocation sizes counted one by one; larger ones share the last slot.
const SIZES: usize = 1 << 15;

/// The system allocator, counting live bytes, their peak and live allocations per size.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// The most bytes ever live in the process (never reset, unlike [`PEAK`]).
static MOST: AtomicUsize = AtomicUsize::new(0);
/// Live allocations of each size below [`SIZES`].
static BY_SIZE: [AtomicUsize; SIZES] = [const { AtomicUsize::new(0) }; SIZES];
/// Live bytes in allocations of [`SIZES`] bytes or more.
static BIG: AtomicUsize = AtomicUsize::new(0);

fn added(size: usize) {
    let now = LIVE.fetch_add(size, Relaxed) + size;
    PEAK.fetch_max(now, Relaxed);
    MOST.fetch_max(now, Relaxed);
    if size < SIZES {
        BY_SIZE[size].fetch_add(1, Relaxed);
    } else {
        BIG.fetch_add(size, Relaxed);
    }
}

fn removed(size: usize) {
    LIVE.fetch_sub(size, Relaxed);
    if size < SIZES {
        BY_SIZE[size].fetch_sub(1, Relaxed);
    } else {
        BIG.fetch_sub(size, Relaxed);
    }
}

// SAFETY: every call is passed on to `System` unchanged; only counters are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract for `layout` is the one `System` needs.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            added(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as `alloc`.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            added(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this `layout` (all allocations do).
        unsafe { System.dealloc(ptr, layout) };
        removed(layout.size());
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as `dealloc`, and the caller's contract for `new_size`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            removed(layout.size());
            added(new_size);
        }
        p
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Live allocations per size and the bytes of the big ones (its own vector included), at
/// one moment.
struct Snapshot(Vec<usize>, usize);

fn snapshot() -> Snapshot {
    Snapshot(
        BY_SIZE.iter().map(|c| c.load(Relaxed)).collect(),
        BIG.load(Relaxed),
    )
}

/// What a stage held: bytes live at its end and the most held during it, both above
/// what was live when it began.
struct Held {
    live: isize,
    peak: usize,
    /// Allocation sizes that gained the most live bytes: (size, allocations, bytes);
    /// size 0 stands for every allocation of [`SIZES`] bytes or more.
    top: Vec<(usize, isize, isize)>,
}

/// Run `f`, measuring what it holds (its result is kept: returned with the figures).
fn measure<T>(f: impl FnOnce() -> T) -> (T, Held) {
    let before = snapshot();
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    let out = f();
    let live = LIVE.load(Relaxed) as isize - base as isize;
    let peak = PEAK.load(Relaxed) - base;
    let after = snapshot();
    let mut top: Vec<(usize, isize, isize)> = (1..SIZES)
        .filter_map(|s| {
            let d = after.0[s] as isize - before.0[s] as isize;
            (d != 0).then_some((s, d, d * s as isize))
        })
        .collect();
    // `after.1` counts the vector of `before` too (it is live, and of SIZES words)
    let own = (SIZES * std::mem::size_of::<usize>()) as isize;
    top.push((0, 0, after.1 as isize - before.1 as isize - own));
    top.sort_by_key(|t| std::cmp::Reverse(t.2));
    top.truncate(6);
    (out, Held { live, peak, top })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn per(bytes: isize, n: usize) -> f64 {
    bytes as f64 / n as f64
}

fn show_top(stage: &str, h: &Held) {
    if std::env::var_os("BEADPATH_MEMORY_SIZES").is_none() {
        return;
    }
    let share = |b: isize| 100.0 * b as f64 / h.live.max(1) as f64;
    let parts: Vec<String> = h
        .top
        .iter()
        .filter(|t| t.2 > 0)
        .map(|&(s, c, b)| {
            if s == 0 {
                format!(
                    "{:.1} MB ({:.0} %) in allocations of 32 KiB or more",
                    b as f64 / 1e6,
                    share(b)
                )
            } else {
                format!("{c} x {s} B = {:.1} MB ({:.0} %)", b as f64 / 1e6, share(b))
            }
        })
        .collect();
    println!("    {stage}: {}", parts.join("; "));
}

fn tangent() -> Box<dyn Planner> {
    let spec = registry().iter().find(|s| s.name == "tangent").unwrap();
    spec.instantiate(&[]).unwrap().1
}

/// The diagonal leg and `count - 1` seeded legs between clear points at least `side / 2`
/// apart.
fn legs(env: &Environment, seed: u64, count: usize) -> Vec<(Point, Point)> {
    let side = env.width();
    let mut out = vec![(
        Point::new(side / 8.0, side / 8.0),
        Point::new(side * 7.0 / 8.0, side * 7.0 / 8.0),
    )];
    let mut rng = SplitMix64(seed);
    let clear = |rng: &mut SplitMix64| loop {
        let p = Point::new(
            rng.range(0.05 * side, 0.95 * side),
            rng.range(0.05 * side, 0.95 * side),
        );
        if env.point_clear(p) {
            break p;
        }
    };
    while out.len() < count {
        let (a, b) = (clear(&mut rng), clear(&mut rng));
        if (a - b).norm() >= side / 2.0 {
            out.push((a, b));
        }
    }
    out
}

/// Figures of one site size.
struct Row {
    env: Held,
    scene: Held,
    leg: Held,
    site: Held,
    leg_ms: f64,
    site_ms: f64,
    /// Bytes the site held after each leg, above what was live before it.
    site_curve: Vec<isize>,
}

/// The side of the site of `n` obstacles and its diagonal leg.
fn site(n: usize) -> (f64, Point, Point) {
    let side = 800.0 * (n as f64 / 64.0).sqrt();
    (
        side,
        Point::new(side / 8.0, side / 8.0),
        Point::new(side * 7.0 / 8.0, side * 7.0 / 8.0),
    )
}

/// The first `k` seeds whose diagonal leg has clear ends on the site of `n` obstacles.
fn clear_seeds(n: usize, k: usize) -> Vec<u64> {
    let (side, a, b) = site(n);
    (1..)
        .filter(|&s| {
            let e = Environment::new(side, side, 20.0, random_points(n, side, side, s)).unwrap();
            e.point_clear(a) && e.point_clear(b)
        })
        .take(k)
        .collect()
}

fn site_row(n: usize, seed: u64, count: usize) -> Row {
    let (side, a, b) = site(n);
    let (env, env_h) =
        measure(|| Environment::new(side, side, 20.0, random_points(n, side, side, seed)).unwrap());
    let ctx = LegContext::default();
    let (mut planner, scene_h) = measure(|| {
        let mut p = tangent();
        p.prepare(&env, &ctx).unwrap();
        p
    });
    let t = Instant::now();
    let (plan, leg_h) = measure(|| planner.plan(&env, a, b, &ctx).status);
    let leg_ms = t.elapsed().as_secs_f64() * 1e3;
    assert_eq!(plan.as_str(), "exact", "the diagonal leg of seed {seed}");
    let legs = legs(&env, seed, count);
    drop(planner);
    drop(env);
    let t = Instant::now();
    let ((site, site_curve), site_h) = measure(|| {
        let base = LIVE.load(Relaxed) as isize;
        let mut curve = Vec::with_capacity(legs.len());
        let obstacles = random_points(n, side, side, seed);
        let mut site = Site::new(side, side, 20.0, obstacles).unwrap();
        for &(p, q) in &legs {
            let s = Structure {
                vertices: vec![p, q],
                closed: false,
            };
            let plan = site
                .plan_structure(&s, "tangent", &[], &PlanOptions::default())
                .unwrap();
            std::hint::black_box(plan.status);
            drop(plan);
            curve.push(LIVE.load(Relaxed) as isize - base);
        }
        (site, curve)
    });
    let site_ms = t.elapsed().as_secs_f64() * 1e3;
    drop(site);
    Row {
        env: env_h,
        scene: scene_h,
        leg: leg_h,
        site: site_h,
        leg_ms,
        site_ms,
        site_curve,
    }
}

/// Bytes per lattice node of `name` (cell 12 mm) on the site of `n` obstacles: kept by
/// `prepare`, and the most held during the diagonal leg.
fn grid_row(name: &str, n: usize) -> (f64, f64, f64, String) {
    let (side, a, b) = site(n);
    let seed = clear_seeds(n, 1)[0];
    let env = Environment::new(side, side, 20.0, random_points(n, side, side, seed)).unwrap();
    let nodes = (side / 12.0).ceil().powi(2);
    let spec = registry().iter().find(|s| s.name == name).unwrap();
    let ctx = LegContext::default();
    let (mut planner, prep) = measure(|| {
        let mut p = spec.instantiate(&[]).unwrap().1;
        p.prepare(&env, &ctx).unwrap();
        p
    });
    let (status, leg) = measure(|| planner.plan(&env, a, b, &ctx).status);
    (
        nodes,
        prep.live as f64 / nodes,
        leg.peak as f64 / nodes,
        status.as_str().to_string(),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut sizes: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if sizes.is_empty() {
        sizes = if args.iter().any(|a| a == "quick") {
            vec![1024, 4096]
        } else {
            vec![1024, 4096, 16384, 65536]
        };
    }
    println!(
        "bytes per obstacle, median of the seeds (open wall, 64 per 800 x 800 mm, clearance 20; \
         an Obstacle is {} B)",
        std::mem::size_of::<Obstacle>()
    );
    let option = |name: &str, default: usize| {
        args.iter()
            .find_map(|a| a.strip_prefix(name).and_then(|s| s.parse().ok()))
            .unwrap_or(default)
    };
    let seeds = option("seeds=", 3);
    let count = option("legs=", 10).max(1);
    println!(
        "{:>7} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9} {:>10} {:>10}",
        "n",
        "env",
        "env_peak",
        "scene",
        "leg_lists",
        "leg_peak",
        format!("site_{count}"),
        "leg_ms",
        "site_ms"
    );
    let verbose = std::env::var_os("BEADPATH_MEMORY_SIZES").is_some();
    for &n in &sizes {
        let rows: Vec<Row> = clear_seeds(n, seeds)
            .into_iter()
            .map(|seed| {
                let r = site_row(n, seed, count);
                if verbose {
                    println!("  n {n}, seed {seed}:");
                    show_top("env", &r.env);
                    show_top("scene", &r.scene);
                    show_top("leg (kept)", &r.leg);
                    show_top(&format!("site after {count} legs"), &r.site);
                    let curve: Vec<String> = r
                        .site_curve
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| (i + 1).is_power_of_two() || i + 1 == count)
                        .map(|(i, &b)| format!("{}: {:.0}", i + 1, per(b, n)))
                        .collect();
                    println!(
                        "    site, bytes per obstacle after legs {}",
                        curve.join(", ")
                    );
                }
                r
            })
            .collect();
        let col = |f: &dyn Fn(&Row) -> f64| median(rows.iter().map(f).collect());
        println!(
            "{:>7} {:>9.1} {:>9.1} {:>9.1} {:>10.1} {:>9.1} {:>9.1} {:>10.1} {:>10.1}",
            n,
            col(&|r| per(r.env.live, n)),
            col(&|r| per(r.env.peak as isize, n)),
            col(&|r| per(r.scene.live, n)),
            col(&|r| per(r.leg.live, n)),
            col(&|r| per(r.leg.peak as isize, n)),
            col(&|r| per(r.site.live, n)),
            col(&|r| r.leg_ms),
            col(&|r| r.site_ms)
        );
    }
    if args.iter().any(|a| a == "grid") {
        println!("grid planners, cell 12 mm: bytes per lattice node");
        println!(
            "{:>7} {:<10} {:>11} {:>9} {:>10} {:>9}",
            "n", "planner", "nodes", "prepared", "leg_peak", "status"
        );
        for &n in &sizes {
            for name in ["astar", "theta_star", "dijkstra"] {
                let (nodes, prep, peak, status) = grid_row(name, n);
                println!("{n:>7} {name:<10} {nodes:>11.0} {prep:>9.2} {peak:>10.2} {status:>9}");
            }
        }
    }
    // a check against the kernel's count: the resident peak differs from the count by the
    // allocator's overhead, the binary and stacks (more) and pages allocated but never
    // touched (less)
    let hwm = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or_else(
            || "not known".to_string(),
            |kb| format!("{:.1} MB", kb * 1024.0 / 1e6),
        );
    println!(
        "process: {:.1} MB most live by the count, resident peak (VmHWM) {hwm}",
        MOST.load(Relaxed) as f64 / 1e6
    );
}
