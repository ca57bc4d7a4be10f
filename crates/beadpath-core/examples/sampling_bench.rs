//! Timing and optimality of the sampling planners against `tangent` (the exact optimum)
//! on the paper's headline scenes: the open wall (100,100)->(700,700) among 256 random
//! point obstacles and the closed hexagon among 64, clearance 20 mm.
//!
//! `cargo run --release -p beadpath-core --example sampling_bench -- [scenes]`
//!
//! `... --example sampling_bench -- speed [rounds] [seeds] [planner]` instead times
//! `rrt` (the headline's `max_iter` 500) and `rrt_connect` per leg and per iteration on
//! the four headline scenes of `benchmarks/peers/tasks.py` (the `beadpath demo` scenes,
//! embedded below) over `seeds` structure seeds, and `rrt_connect` on this example's
//! open-wall scenes. It prints medians over `rounds` rounds, the least per-iteration
//! time, and a digest of every path and iteration count (equal digests: bit-identical
//! plans).
//!
//! `... --example sampling_bench -- count [planner] [seeds] [scene]` plans the four
//! headline scenes (or only scene `0..4`) once per structure seed with `planner`
//! (`rrt` at `max_iter` 500, or `rrt_connect`) and prints the legs, iterations and a
//! digest per scene: a fixed, untimed workload for instruction counts, e.g.
//! `valgrind --tool=callgrind --toggle-collect='*Planner*plan*' ...` gives the
//! planner's instructions, to divide by the printed iterations.
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::geometry::Point;
use beadpath_core::planning::PlanStatus;
use beadpath_core::structure::{plan_structure, PlanOptions, Structure};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::time::Instant;

fn obstacles(n: usize, seed: u64) -> Vec<Obstacle> {
    let mut s = seed
        .wrapping_mul(2_654_435_761)
        .wrapping_add(88_172_645_463_325_252);
    let mut u = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| Obstacle::Circle {
            center: Point::new(u() * 800.0, u() * 800.0),
            radius: 0.0,
        })
        .collect()
}

#[derive(Default)]
struct Row {
    legs: usize,
    exact: usize,
    time: f64,
    setup: f64,
    gaps: Vec<f64>,
    checks: u64,
    iters: u64,
}

fn run(
    env: &Environment,
    st: &Structure,
    planner: &str,
    params: &[(String, f64)],
    seed: u64,
    tangent: &[Option<f64>],
    row: &mut Row,
) {
    let t = Instant::now();
    let p = plan_structure(
        env,
        st,
        planner,
        params,
        &PlanOptions {
            seed,
            ..Default::default()
        },
    )
    .unwrap();
    let _ = t;
    row.setup += p.setup_s;
    for (leg, opt) in p.legs.iter().zip(tangent) {
        if opt.is_none() {
            continue;
        }
        row.legs += 1;
        row.time += leg.runtime_s;
        row.checks += leg.plan.stats.collision_checks;
        row.iters += leg.plan.stats.iterations;
        if leg.plan.status == PlanStatus::Exact {
            row.exact += 1;
            row.gaps.push(leg.plan.path.length() / opt.unwrap() - 1.0);
        }
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("speed") {
        let arg = |k: usize, d: usize| {
            std::env::args()
                .nth(k)
                .and_then(|s| s.parse().ok())
                .unwrap_or(d)
        };
        let only = std::env::args().nth(4);
        speed(arg(2, 7), arg(3, 20) as u64, only.as_deref());
        return;
    }
    if std::env::args().nth(1).as_deref() == Some("nn") {
        nn_speed();
        return;
    }
    if std::env::args().nth(1).as_deref() == Some("count") {
        let planner = std::env::args().nth(2).unwrap_or_else(|| "rrt".to_string());
        let seeds = std::env::args()
            .nth(3)
            .and_then(|s| s.parse().ok())
            .unwrap_or(20);
        let scene = std::env::args().nth(4).and_then(|s| s.parse().ok());
        count(&planner, seeds, scene);
        return;
    }
    let scenes: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let hex = [
        (700., 480.),
        (480., 700.),
        (180., 619.),
        (100., 319.),
        (319., 100.),
        (619., 180.),
    ];
    let cases = [
        (
            "open wall, 256 obstacles",
            Structure {
                vertices: vec![Point::new(100., 100.), Point::new(700., 700.)],
                closed: false,
            },
            256,
        ),
        (
            "hexagon, 64 obstacles",
            Structure {
                vertices: hex.iter().map(|&(x, y)| Point::new(x, y)).collect(),
                closed: true,
            },
            64,
        ),
    ];
    let p = |v: &[(&str, f64)]| {
        v.iter()
            .map(|(k, x)| ((*k).to_string(), *x))
            .collect::<Vec<_>>()
    };
    let configs: Vec<(&str, Vec<(String, f64)>)> = vec![
        ("rrt", p(&[])),
        ("rrt_connect", p(&[])),
        ("rrt_connect", p(&[("shortcut", 1.0)])),
        ("rrt_star", p(&[])),
        ("rrt_star", p(&[("shortcut", 1.0)])),
        ("informed_rrt_star", p(&[("shortcut", 0.0)])),
        ("informed_rrt_star", p(&[])),
        ("prm_star", p(&[])),
        ("prm_star", p(&[("shortcut", 1.0)])),
        ("tangent", p(&[])),
    ];
    // optional: `-- <scenes> <planner> k=v ...` runs only that configuration
    let args: Vec<String> = std::env::args().skip(2).collect();
    let only: Option<(String, Vec<(String, f64)>)> = args.first().map(|name| {
        let kv = args[1..]
            .iter()
            .filter_map(|a| a.split_once('='))
            .filter_map(|(k, v)| Some((k.to_string(), v.parse().ok()?)))
            .collect();
        (name.clone(), kv)
    });
    let configs: Vec<(&str, Vec<(String, f64)>)> = match &only {
        Some((name, kv)) => vec![(name.as_str(), kv.clone())],
        None => configs,
    };
    for (name, st, n) in &cases {
        println!("\n## {name} ({scenes} scenes, clearance 20 mm; time per leg, mean over legs tangent solves)");
        println!("| planner | params | solved | ms/leg | setup ms | mean gap % | max gap % | iterations/leg | checks/leg |");
        println!("|---|---|---|---|---|---|---|---|---|");
        let envs: Vec<Environment> = (0..scenes)
            .map(|s| Environment::new(800., 800., 20., obstacles(*n, s + 1)).unwrap())
            .collect();
        let tangents: Vec<Vec<Option<f64>>> = envs
            .iter()
            .map(|e| {
                plan_structure(e, st, "tangent", &[], &PlanOptions::default())
                    .unwrap()
                    .legs
                    .iter()
                    .map(|l| (l.plan.status == PlanStatus::Exact).then(|| l.plan.path.length()))
                    .collect()
            })
            .collect();
        for (planner, params) in &configs {
            let mut row = Row::default();
            for (s, e) in envs.iter().enumerate() {
                run(e, st, planner, params, s as u64, &tangents[s], &mut row);
            }
            let mean = row.gaps.iter().sum::<f64>() / row.gaps.len().max(1) as f64;
            let max = row.gaps.iter().copied().fold(0.0, f64::max);
            let ps: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
            println!(
                "| {planner} | {} | {}/{} | {:.3} | {:.2} | {:.3} | {:.3} | {} | {} |",
                ps.join(" "),
                row.exact,
                row.legs,
                row.time * 1e3 / row.legs.max(1) as f64,
                row.setup * 1e3 / scenes as f64,
                mean * 100.0,
                max * 100.0,
                row.iters / row.legs.max(1) as u64,
                row.checks / row.legs.max(1) as u64
            );
        }
        if only.is_some() {
            continue;
        }
        println!("\ninformed_rrt_star gap to tangent vs iterations / time:");
        println!("| max_iter | shortcut | ms/leg | mean gap % | max gap % | solved |");
        println!("|---|---|---|---|---|---|");
        for &it in &[100.0, 300.0, 1000.0, 3000.0, 10000.0] {
            for sc in [0.0, 1.0] {
                let mut row = Row::default();
                for (s, e) in envs.iter().enumerate() {
                    run(
                        e,
                        st,
                        "informed_rrt_star",
                        &p(&[("max_iter", it), ("shortcut", sc)]),
                        s as u64,
                        &tangents[s],
                        &mut row,
                    );
                }
                let mean = row.gaps.iter().sum::<f64>() / row.gaps.len().max(1) as f64;
                let max = row.gaps.iter().copied().fold(0.0, f64::max);
                println!(
                    "| {it} | {sc} | {:.3} | {:.3} | {:.3} | {}/{} |",
                    row.time * 1e3 / row.legs.max(1) as f64,
                    mean * 100.0,
                    max * 100.0,
                    row.exact,
                    row.legs
                );
            }
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn points(v: &[(f64, f64)]) -> Vec<Obstacle> {
    v.iter()
        .map(|&(x, y)| Obstacle::Circle {
            center: Point::new(x, y),
            radius: 0.0,
        })
        .collect()
}

/// One timed configuration: plans every structure seed once per round.
struct Case<'a> {
    name: String,
    envs: Vec<&'a Environment>,
    st: &'a Structure,
    planner: &'static str,
    params: Vec<(String, f64)>,
    /// Per environment, the legs to count (those `tangent` solves); `None`: all.
    legs: Option<Vec<Vec<bool>>>,
}

/// (ms per leg: median over legs, us per iteration: total time / total iterations,
/// ms per leg: mean, iterations per leg, solved legs / legs) of one round, and the
/// digest; adds the tree nodes of the counted legs to `nodes`.
fn round(
    c: &Case,
    seeds: u64,
    digest: &mut DefaultHasher,
    nodes: &mut u64,
) -> (f64, f64, f64, f64, String) {
    let mut times = Vec::new();
    let (mut total, mut iters, mut exact) = (0.0, 0u64, 0usize);
    for (k, env) in c.envs.iter().enumerate() {
        for seed in 0..seeds {
            let p = plan_structure(
                env,
                c.st,
                c.planner,
                &c.params,
                &PlanOptions {
                    seed,
                    ..Default::default()
                },
            )
            .unwrap();
            for (l, leg) in p.legs.iter().enumerate() {
                if c.legs.as_ref().is_some_and(|m| !m[k][l]) {
                    continue;
                }
                times.push(leg.runtime_s * 1e3);
                total += leg.runtime_s;
                iters += leg.plan.stats.iterations;
                exact += usize::from(leg.plan.status == PlanStatus::Exact);
                leg.plan.stats.iterations.hash(digest);
                leg.plan.stats.nodes.hash(digest);
                *nodes += leg.plan.stats.nodes;
                for q in leg.plan.path.points(1e9) {
                    q.x.to_bits().hash(digest);
                    q.y.to_bits().hash(digest);
                }
            }
        }
    }
    let legs = times.len();
    let mean = total * 1e3 / legs as f64;
    (
        median(times),
        total * 1e6 / iters.max(1) as f64,
        mean,
        iters as f64 / legs as f64,
        format!("{exact}/{legs}"),
    )
}

/// The four headline scenes of `benchmarks/peers/tasks.py`: name, obstacles, closed.
fn headline_scenes() -> [(&'static str, Environment, bool); 4] {
    let env = |v: &[(f64, f64)]| Environment::new(800., 800., 20., points(v)).unwrap();
    [
        ("random open 256", env(&RANDOM_OPEN_256), false),
        ("random closed 64", env(&RANDOM_CLOSED_64), true),
        ("periodic open 128", env(&PERIODIC_128), false),
        ("periodic closed 128", env(&PERIODIC_128), true),
    ]
}

/// The `nn` mode: nanoseconds per `NnGrid::nearest` query on trees of uniform random
/// points over 800 x 800 (the least of 400 runs of 1024 queries), and a checksum of the answers.
fn nn_speed() {
    use beadpath_core::planners::sampling::nn::NnGrid;
    let mut s = 3u64;
    let mut u = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let qs: Vec<Point> = (0..1024)
        .map(|_| Point::new(u() * 800.0, u() * 800.0))
        .collect();
    for n in [8, 16, 32, 64, 100, 128, 192, 255, 400] {
        let mut g = NnGrid::new(800.0, 800.0);
        for _ in 0..n {
            g.insert(Point::new(u() * 800.0, u() * 800.0));
        }
        let mut best = f64::INFINITY;
        let mut sum = 0u64;
        // short runs, many of them: the least is the least disturbed
        for _ in 0..400 {
            let t = Instant::now();
            sum = 0;
            for &q in &qs {
                sum += u64::from(g.nearest(std::hint::black_box(q)).unwrap());
            }
            best = best.min(t.elapsed().as_secs_f64() * 1e9 / qs.len() as f64);
        }
        println!("nn | {n} points | {best:.1} ns/query | {sum}");
    }
}

/// The paper's two headline structures: the open wall and the closed hexagon.
fn headline_structures() -> (Structure, Structure) {
    let hex = [
        (700., 480.),
        (480., 700.),
        (180., 619.),
        (100., 319.),
        (319., 100.),
        (619., 180.),
    ];
    let open = Structure {
        vertices: vec![Point::new(100., 100.), Point::new(700., 700.)],
        closed: false,
    };
    let closed = Structure {
        vertices: hex.iter().map(|&(x, y)| Point::new(x, y)).collect(),
        closed: true,
    };
    (open, closed)
}

/// The untimed workload of the `count` mode.
fn count(planner: &str, seeds: u64, scene: Option<usize>) {
    let (open, closed) = headline_structures();
    let params = if planner == "rrt" {
        vec![("max_iter".to_string(), 500.0)]
    } else {
        vec![]
    };
    let mut all = DefaultHasher::new();
    for (k, (name, env, is_closed)) in headline_scenes().iter().enumerate() {
        if scene.is_some_and(|s| s != k) {
            continue;
        }
        let st = if *is_closed { &closed } else { &open };
        let c = Case {
            name: (*name).to_string(),
            envs: vec![env],
            st,
            planner: if planner == "rrt" {
                "rrt"
            } else {
                "rrt_connect"
            },
            params: params.clone(),
            legs: None,
        };
        let mut d = DefaultHasher::new();
        let mut nodes = 0;
        let (_, _, _, per_leg, solved) = round(&c, seeds, &mut d, &mut nodes);
        let h = d.finish();
        h.hash(&mut all);
        let legs: usize = solved.split('/').nth(1).unwrap().parse().unwrap();
        println!(
            "{planner} | {name} | solved {solved} | iterations {} | nodes {nodes} | {h:016x}",
            (per_leg * legs as f64).round()
        );
    }
    println!("digest {:016x}", all.finish());
}

fn speed(rounds: usize, seeds: u64, only: Option<&str>) {
    let (open, closed) = headline_structures();
    let env = |v: &[(f64, f64)]| Environment::new(800., 800., 20., points(v)).unwrap();
    let headline = [
        ("random open 256", env(&RANDOM_OPEN_256), &open),
        ("random closed 64", env(&RANDOM_CLOSED_64), &closed),
        ("periodic open 128", env(&PERIODIC_128), &open),
        ("periodic closed 128", env(&PERIODIC_128), &closed),
    ];
    let walls: Vec<Environment> = (0..10)
        .map(|s| Environment::new(800., 800., 20., obstacles(256, s + 1)).unwrap())
        .collect();
    let mut cases = Vec::new();
    for (planner, params) in [
        ("rrt", vec![("max_iter".to_string(), 500.0)]),
        ("rrt_connect", vec![]),
    ] {
        for (name, e, st) in &headline {
            cases.push(Case {
                name: (*name).to_string(),
                envs: vec![e],
                st,
                planner,
                params: params.clone(),
                legs: None,
            });
        }
    }
    cases.push(Case {
        name: "open wall 256 (the 10 scenes above, legs tangent solves)".to_string(),
        envs: walls.iter().collect(),
        st: &open,
        planner: "rrt_connect",
        params: vec![],
        legs: only.is_none_or(|o| o == "rrt_connect").then(|| {
            walls
                .iter()
                .map(|e| {
                    plan_structure(e, &open, "tangent", &[], &PlanOptions::default())
                        .unwrap()
                        .legs
                        .iter()
                        .map(|l| l.plan.status == PlanStatus::Exact)
                        .collect()
                })
                .collect()
        }),
    });
    println!(
        "## per leg and per iteration ({seeds} structure seeds, median of {rounds} rounds; \
         headline rrt max_iter 500)"
    );
    println!(
        "| planner | scene | solved | median ms/leg | mean ms/leg | us/iteration | min us/iteration | iterations/leg |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut all = DefaultHasher::new();
    for c in cases.iter().filter(|c| only.is_none_or(|o| o == c.planner)) {
        let mut rows = Vec::new();
        let mut digest = DefaultHasher::new();
        for r in 0..rounds {
            let mut d = DefaultHasher::new();
            rows.push(round(c, seeds, &mut d, &mut 0));
            if r == 0 {
                digest = d;
            }
        }
        let col =
            |f: fn(&(f64, f64, f64, f64, String)) -> f64| median(rows.iter().map(f).collect());
        let h = digest.finish();
        h.hash(&mut all);
        println!(
            "| {} | {} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {:.1} | {:016x}",
            c.planner,
            c.name,
            rows[0].4,
            col(|r| r.0),
            col(|r| r.2),
            col(|r| r.1),
            rows.iter().map(|r| r.1).fold(f64::INFINITY, f64::min),
            rows[0].3,
            h
        );
    }
    println!("digest {:016x}", all.finish());
}

/// `random open 256` (demo seed 1): point obstacles (x, y).
const RANDOM_OPEN_256: [(f64, f64); 256] = [
    (409.4572997602054, 15.867316375949514),
    (760.3709570607482, 65.48639766179365),
    (115.32769017570699, 173.16286399924311),
    (758.9195577097951, 331.7201289129989),
    (249.46516160838837, 370.59202902990387),
    (338.66115917806053, 707.6172252944904),
    (662.1620750563534, 253.32675373921063),
    (327.359309095329, 17.1711010217531),
    (439.67495013844757, 660.9786774169321),
    (22.047290594454694, 49.477548298858224),
    (602.8104869398453, 74.39359412978268),
    (430.5146505754226, 770.545373391788),
    (263.78537319927375, 602.6923345026868),
    (630.7429627427234, 270.283362223404),
    (242.55586343331598, 105.74307329535655),
    (362.79831158452123, 309.38445853748925),
    (107.2333577977318, 271.35591422413887),
    (322.49038915770336, 699.5529611539786),
    (162.76419254091968, 335.002413851232),
    (209.8506723534796, 65.63600481249763),
    (600.2917381040421, 741.444161886869),
    (224.32700638883193, 497.8506909722081),
    (388.152779545308, 93.36788542480177),
    (784.589759840991, 90.53932803713786),
    (769.3257549310295, 372.74659293141144),
    (579.8319526188269, 73.67117255129294),
    (432.98148443794736, 505.4017537622068),
    (221.51296323629666, 493.1070328759282),
    (128.5216070201015, 25.665078894522964),
    (775.9403305729061, 645.9382248330356),
    (412.85486843830296, 629.4358087515989),
    (92.69248997661626, 732.2466148922467),
    (498.79180443000035, 536.2453173907817),
    (621.3464914738383, 554.2897858681786),
    (490.4026408424324, 130.99332356253433),
    (733.8381638327221, 19.111051183049366),
    (31.674301331362287, 52.45052193473594),
    (422.8714106080173, 771.5690721282858),
    (367.46870630832296, 516.5770924477068),
    (49.87966331990048, 757.5253331947259),
    (513.0625353114999, 279.5074870976765),
    (682.1062707845253, 604.1772613291312),
    (474.3528144834272, 52.31917228933342),
    (208.07795818977857, 132.96413247437692),
    (671.905216825127, 221.70666789759198),
    (407.5967052172075, 440.2546013605933),
    (408.7111075732264, 445.92710407272807),
    (602.4241661617423, 399.1891618456119),
    (118.33762862796524, 339.57086770566207),
    (655.7013752954216, 460.56412827127883),
    (546.6295248026057, 773.3299163102706),
    (629.6775532438409, 366.46364838889536),
    (153.29300721610818, 669.9771374387238),
    (641.891328907624, 44.69757202549695),
    (153.05914084576023, 308.46980578404606),
    (65.24209389081017, 448.39715491391934),
    (684.1815794296562, 496.2564445239497),
    (689.0267969421348, 200.01467194560902),
    (701.2296771332644, 319.4328107892762),
    (377.52777548703216, 757.604934988552),
    (219.23871089097463, 519.0806032095592),
    (5.673462882533009, 467.9729987298357),
    (516.5767164599582, 52.23896841587275),
    (575.9275068069544, 41.741006114518164),
    (668.4553732002194, 169.1187582656517),
    (225.5022618916337, 110.25822067890641),
    (172.17453373037887, 786.9999434186301),
    (511.4651040532703, 2.197718082131317),
    (644.0438665160077, 292.67482334441365),
    (770.9366982759767, 46.737959699041284),
    (120.41986433694198, 512.0084466541413),
    (385.7699105594692, 37.226561659887295),
    (715.7726897569388, 54.72770843337784),
    (338.17352555634983, 63.95400448649511),
    (471.60164966723846, 217.4281050423036),
    (19.59254199469056, 461.08645439732044),
    (538.7679097223511, 644.358894104683),
    (735.270895707058, 213.75326760100864),
    (661.4602636453768, 226.53684525557313),
    (708.4162133679574, 659.5857151615496),
    (528.2843044164186, 596.758704141058),
    (196.44181379454207, 101.45179868586771),
    (614.8135991170035, 645.0791477650855),
    (169.3397940860084, 665.000886908225),
    (665.019867731569, 142.2606268536847),
    (50.1743380566146, 501.55839885804284),
    (660.3902507148447, 157.39489745699035),
    (131.60581317928103, 194.79416962246603),
    (300.1175971973135, 395.2046042629136),
    (253.39053324557145, 417.7760223606468),
    (553.069628222193, 383.22681231854983),
    (142.85750253949755, 432.91284264336696),
    (317.00492977358914, 170.53174114036196),
    (4.659676086384756, 622.8642945023297),
    (209.9957702000812, 222.27872962288666),
    (336.9510513831642, 730.1466317752883),
    (84.73698936585956, 412.1242428716717),
    (506.52795682924625, 242.9472423556678),
    (304.33941590922586, 139.50712200664012),
    (580.2351504609911, 388.1631699328242),
    (523.0928088547155, 301.03784012108184),
    (344.981399021925, 498.4750325775462),
    (693.8564045137593, 398.7676660983599),
    (505.70809400013366, 29.56775840055741),
    (648.2194816850392, 666.4758150468269),
    (273.4357791520904, 41.3391512955168),
    (434.9354317347645, 662.0761310873684),
    (157.03750809180272, 650.199714733421),
    (796.9129520949023, 739.1865002300494),
    (194.5723714450617, 531.5208329212262),
    (205.4939737816822, 128.49890728428042),
    (58.55205791277278, 353.5435291632302),
    (206.24249519738927, 351.54612813637647),
    (610.5028260352426, 505.8663891855319),
    (558.3148565464651, 304.91002592323485),
    (102.93856985373554, 540.5424703752947),
    (300.9908011424754, 163.12590407827017),
    (336.73711569397034, 282.68062251724695),
    (531.9873970895686, 434.65072902988356),
    (364.7431704349991, 342.12084097155923),
    (469.21466146042513, 98.02052061520018),
    (671.7476828871539, 772.6624966100035),
    (581.1788882498963, 553.0363217091772),
    (292.00581080684714, 666.4280622328206),
    (358.71704747558744, 285.9685970313172),
    (294.1596557520053, 755.9167281352699),
    (87.78773120535739, 649.9576804422741),
    (162.59323526991727, 783.6049964703087),
    (227.04519115530485, 157.91540191184436),
    (251.30711648184177, 381.7355812805941),
    (250.43828705595016, 308.6791952578955),
    (461.35977300236164, 491.1159964824296),
    (777.3519804958038, 200.1757869343681),
    (619.7313079389855, 80.37783180054907),
    (632.9071585382442, 381.2932694631317),
    (607.4148004316639, 511.5775492157067),
    (477.59018441900514, 307.21233479304783),
    (734.1538057367302, 789.9514741730297),
    (551.7041243576648, 324.79101771911854),
    (400.2851445894968, 239.85243395025043),
    (61.667046800431, 651.1182600796092),
    (390.7593816684191, 373.35184242623683),
    (170.26479627226746, 218.5734261593657),
    (106.1570380374298, 229.19281957728518),
    (404.85193802349835, 757.7246313953907),
    (628.0682340775672, 769.3893985279376),
    (236.00515424441556, 516.9895169943896),
    (615.0174079273331, 223.01438133981097),
    (420.50361852980325, 569.095234975188),
    (119.23841869657004, 173.41558554888704),
    (771.9741951837885, 257.66774993114876),
    (321.308979110814, 433.38908776221234),
    (236.18740453015664, 320.9153289316365),
    (677.5986965069837, 280.81909010766947),
    (99.56826601238387, 779.3075435891905),
    (586.8723688589628, 136.16493958379925),
    (150.25979405237467, 491.02284715953425),
    (313.99342081006597, 30.833111587079642),
    (185.51990276971077, 73.37178970712355),
    (672.9823941539096, 167.99680400937964),
    (312.0596415518894, 793.3489568115717),
    (779.7542503058314, 581.13971138224),
    (500.2091875320854, 694.430476503359),
    (554.8982677623321, 39.58702770937323),
    (417.220097705934, 545.1507621221383),
    (247.1745592604729, 351.9491835488046),
    (316.445136841943, 333.1359588442795),
    (752.7473501295214, 566.6038353983773),
    (160.9625605797316, 246.65516042846446),
    (790.5751209761698, 410.77425861681974),
    (606.6446896030548, 208.57977745897313),
    (287.82954119408816, 313.12325647392686),
    (513.2108716044827, 426.6609401638018),
    (304.78523143447, 126.30480226101054),
    (305.194346111936, 220.94969752416284),
    (403.04236015562367, 336.32472417723227),
    (13.378257308301666, 378.1983828225243),
    (394.85724795471697, 640.0031744088146),
    (777.2787307575104, 514.3600910940795),
    (228.37218302846276, 449.99205321769387),
    (598.5743672612897, 695.8939149603173),
    (354.23111205639606, 157.87909182141098),
    (167.42483409422837, 83.26642814242797),
    (724.0020566545036, 314.98017069418836),
    (13.461827744170396, 109.75196444582255),
    (242.80714127960854, 444.78483048069324),
    (799.22070585915, 458.91466565270787),
    (209.7174369519916, 105.27483979975214),
    (679.2356174874176, 572.8431957571147),
    (484.54651892456343, 445.231586740489),
    (644.8285660216989, 338.54559541571285),
    (504.2542043547826, 733.9854186394465),
    (290.1574856462787, 684.7298355066745),
    (608.631027666786, 176.77533101189357),
    (21.18763912317787, 133.2665412206552),
    (357.45036138756154, 732.429123131774),
    (297.4836558960848, 125.80151081101647),
    (381.6592045098796, 605.7650611348972),
    (102.09654919685569, 250.01361264969094),
    (178.00549275701795, 288.9482773060111),
    (449.64127207976753, 442.9797167742218),
    (310.2152925247632, 740.7713339386698),
    (633.3249644722724, 1.645474451695872),
    (484.10927142201155, 129.82986752185593),
    (689.0133478295953, 576.1694229279591),
    (585.8886698604837, 315.5732235395966),
    (481.458758206852, 230.24833591743814),
    (230.09248175679656, 770.3165265020332),
    (626.2083743409348, 211.22273865942373),
    (201.01406253686545, 571.3335662947111),
    (60.16888945152354, 771.3805352740441),
    (770.2916627545823, 610.21284499715),
    (432.00896407717534, 567.5312287364094),
    (619.1154380398491, 578.565370214152),
    (423.3782461042881, 644.1808854647566),
    (489.26378429745716, 216.97091913593835),
    (27.11380041320499, 501.3493801427398),
    (149.43494348304682, 642.3087152348536),
    (539.751516347822, 710.5837130374659),
    (456.4516783619986, 724.6673225664465),
    (126.84402718937014, 723.1171148699967),
    (761.6234149809478, 78.10703957189817),
    (123.48290603792344, 301.12486990230514),
    (408.2425997909483, 365.1136667923353),
    (115.20230001540614, 713.348323173533),
    (573.8973808849878, 335.4028955038907),
    (221.0504112761222, 211.92968268730442),
    (107.30718009742661, 15.88701852740666),
    (36.78974453641253, 231.00342220973235),
    (139.8684303180989, 624.5793477867423),
    (153.43897337885312, 16.136750447881276),
    (429.5776636574341, 131.99514235879013),
    (360.83110893711296, 248.77473667725152),
    (765.8354938028299, 425.60885750761645),
    (763.321069493314, 290.43465455585095),
    (637.2368883747444, 706.1117556718127),
    (537.2701071845627, 165.98210308149152),
    (676.0184732546771, 449.30752033521884),
    (751.0014627839076, 622.2540041101596),
    (18.094183109602202, 743.6865832751892),
    (94.48418172068696, 698.7842186731004),
    (288.2111077469145, 108.41680299254443),
    (74.86948243407979, 633.4400637164715),
    (479.61957844262173, 540.277015598409),
    (208.2913778784869, 337.2828459096029),
    (211.4717833058604, 20.453679169970496),
    (230.66239091829246, 134.38517676638907),
    (78.17252606751204, 599.5686609856463),
    (592.7555625905271, 67.20381422141975),
    (520.5379436797201, 250.1199399904513),
    (485.20647251300994, 204.16995062128356),
    (27.236465822220346, 596.8807175189125),
    (343.571315711102, 287.247863341054),
    (548.1628719198741, 69.75059279100151),
    (125.0773199228691, 296.3536814528933),
    (308.52627572604064, 261.46390137494546),
];
/// `random closed 64` (demo seed 5): point obstacles (x, y).
const RANDOM_CLOSED_64: [(f64, f64); 64] = [
    (644.0023389963042, 85.67159690982918),
    (646.352631789195, 553.7778197158639),
    (412.2604488337136, 508.3094399125686),
    (228.64110407051328, 301.2100204701538),
    (43.14456190532514, 638.8186766448844),
    (306.6951046284146, 155.22038080563564),
    (326.7785643359989, 312.36713103817726),
    (36.22015512195613, 638.3471088776167),
    (39.00616858173444, 304.3802965146589),
    (799.3408920520571, 570.6062912995617),
    (521.8952892703902, 490.0142433322495),
    (187.60816133585917, 752.8007801940814),
    (347.9580417801136, 793.3413735921571),
    (779.3489546074043, 578.941003720637),
    (718.142086486839, 647.0750472277359),
    (675.3848300869928, 122.29201851653828),
    (313.9237314678225, 570.3122100532547),
    (394.41841498539407, 678.0995042036271),
    (541.3514814648528, 320.98059839410513),
    (48.642170366444844, 442.60003183483275),
    (444.47689353657876, 383.59020140868967),
    (217.16128362408122, 766.8183998394971),
    (703.7209386679377, 253.82227222137254),
    (51.37154984975281, 321.6676215502127),
    (543.345226417092, 0.7358312886926122),
    (696.0708018620027, 336.14762775450436),
    (181.8548201287265, 505.14888490583206),
    (716.3585915313008, 747.9688753493202),
    (697.756374419468, 738.9412678061877),
    (14.8137741361686, 261.8798506592783),
    (565.9964538697419, 791.0888204952154),
    (0.9597468694629185, 150.13995218761505),
    (402.6911724429316, 658.6016144288252),
    (349.3336417405222, 125.80758966723566),
    (162.60226889165185, 324.07892228892763),
    (259.95411566048483, 58.778649445822055),
    (644.9722648216349, 686.4311449584138),
    (253.16166992359211, 663.0384567812179),
    (119.23086682684465, 111.83143883417301),
    (558.8095922546486, 421.68518124566606),
    (358.835280608301, 206.51319753304512),
    (639.1515927705072, 393.42056001506893),
    (188.41316584493714, 442.56480475939907),
    (255.82772345462902, 85.00964095900576),
    (639.9036208439627, 691.500450480906),
    (405.654511138713, 222.95705522744962),
    (405.10800113725674, 357.69865725949865),
    (188.95530271669082, 45.80687737259899),
    (11.629024291050616, 2.196165126590266),
    (746.579120180347, 156.127617277589),
    (68.66063286946398, 273.34014729467253),
    (675.941441178888, 742.490736811659),
    (294.3045911292134, 711.7826308076379),
    (760.8183849566395, 384.40081331691715),
    (319.54020926304514, 363.80785486606504),
    (749.1536494736024, 533.5944350831046),
    (444.92782042711764, 687.0039219678832),
    (192.10826264222067, 269.8380045989592),
    (593.1373360222502, 634.9236222069248),
    (539.5117719094103, 319.1898024704351),
    (547.3641699076786, 475.2431059101659),
    (371.0594880666938, 589.9735862321816),
    (177.51084733156378, 401.0857635337009),
    (512.7521131850488, 552.6206169653595),
];
/// `periodic open 128` and `periodic closed 128` (demo seed 1; the same lattice of
/// point obstacles, x, y).
const PERIODIC_128: [(f64, f64); 128] = [
    (25.0, 50.0),
    (75.0, 50.0),
    (125.0, 50.0),
    (175.0, 50.0),
    (225.0, 50.0),
    (275.0, 50.0),
    (325.0, 50.0),
    (375.0, 50.0),
    (425.0, 50.0),
    (475.0, 50.0),
    (525.0, 50.0),
    (575.0, 50.0),
    (625.0, 50.0),
    (675.0, 50.0),
    (725.0, 50.0),
    (775.0, 50.0),
    (25.0, 150.0),
    (75.0, 150.0),
    (125.0, 150.0),
    (175.0, 150.0),
    (225.0, 150.0),
    (275.0, 150.0),
    (325.0, 150.0),
    (375.0, 150.0),
    (425.0, 150.0),
    (475.0, 150.0),
    (525.0, 150.0),
    (575.0, 150.0),
    (625.0, 150.0),
    (675.0, 150.0),
    (725.0, 150.0),
    (775.0, 150.0),
    (25.0, 250.0),
    (75.0, 250.0),
    (125.0, 250.0),
    (175.0, 250.0),
    (225.0, 250.0),
    (275.0, 250.0),
    (325.0, 250.0),
    (375.0, 250.0),
    (425.0, 250.0),
    (475.0, 250.0),
    (525.0, 250.0),
    (575.0, 250.0),
    (625.0, 250.0),
    (675.0, 250.0),
    (725.0, 250.0),
    (775.0, 250.0),
    (25.0, 350.0),
    (75.0, 350.0),
    (125.0, 350.0),
    (175.0, 350.0),
    (225.0, 350.0),
    (275.0, 350.0),
    (325.0, 350.0),
    (375.0, 350.0),
    (425.0, 350.0),
    (475.0, 350.0),
    (525.0, 350.0),
    (575.0, 350.0),
    (625.0, 350.0),
    (675.0, 350.0),
    (725.0, 350.0),
    (775.0, 350.0),
    (25.0, 450.0),
    (75.0, 450.0),
    (125.0, 450.0),
    (175.0, 450.0),
    (225.0, 450.0),
    (275.0, 450.0),
    (325.0, 450.0),
    (375.0, 450.0),
    (425.0, 450.0),
    (475.0, 450.0),
    (525.0, 450.0),
    (575.0, 450.0),
    (625.0, 450.0),
    (675.0, 450.0),
    (725.0, 450.0),
    (775.0, 450.0),
    (25.0, 550.0),
    (75.0, 550.0),
    (125.0, 550.0),
    (175.0, 550.0),
    (225.0, 550.0),
    (275.0, 550.0),
    (325.0, 550.0),
    (375.0, 550.0),
    (425.0, 550.0),
    (475.0, 550.0),
    (525.0, 550.0),
    (575.0, 550.0),
    (625.0, 550.0),
    (675.0, 550.0),
    (725.0, 550.0),
    (775.0, 550.0),
    (25.0, 650.0),
    (75.0, 650.0),
    (125.0, 650.0),
    (175.0, 650.0),
    (225.0, 650.0),
    (275.0, 650.0),
    (325.0, 650.0),
    (375.0, 650.0),
    (425.0, 650.0),
    (475.0, 650.0),
    (525.0, 650.0),
    (575.0, 650.0),
    (625.0, 650.0),
    (675.0, 650.0),
    (725.0, 650.0),
    (775.0, 650.0),
    (25.0, 750.0),
    (75.0, 750.0),
    (125.0, 750.0),
    (175.0, 750.0),
    (225.0, 750.0),
    (275.0, 750.0),
    (325.0, 750.0),
    (375.0, 750.0),
    (425.0, 750.0),
    (475.0, 750.0),
    (525.0, 750.0),
    (575.0, 750.0),
    (625.0, 750.0),
    (675.0, 750.0),
    (725.0, 750.0),
    (775.0, 750.0),
];
