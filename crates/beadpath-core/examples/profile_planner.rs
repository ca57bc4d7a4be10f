//! Plan the closed hexagon among 64 random point obstacles many times with one
//! planner (profiling aid): `cargo run --release --example profile_planner -- prm 50`.
//!
//! A third argument names a scene file instead, e.g. one of the peer benchmark's headline
//! scenes written by `python -m benchmarks.peers.dump_scenes DIR`: a first line
//! `width height clearance closed(0/1) resolution`, then `v x y` (structure vertices),
//! `c x y r` (circles) and `k name value` (planner parameters, used where the planner takes them) lines.
//! With `PROFILE_LEGS` set, the first run also prints one line per leg: its status, the
//! bits of its path's length and the nodes it expanded (to compare two builds exactly).
//! With `PROFILE_OVERLAP` set, a scene file's plans also check the bead overlap at the
//! scene's bead width (the header's resolution), as `beadpath.plan` does by default.
use beadpath_core::env::{Environment, Obstacle};
use beadpath_core::fixtures::{hexagon, xorshift_points};
use beadpath_core::geometry::Point;
use beadpath_core::structure::{plan_structure, PlanOptions, Structure};
use std::time::Instant;

/// A scene read from a file (see the module documentation).
struct SceneFile {
    env: Environment,
    structure: Structure,
    resolution: f64,
    params: Vec<(String, f64)>,
}

fn read_scene(path: &str) -> SceneFile {
    let text = std::fs::read_to_string(path).expect("scene file");
    let mut lines = text.lines();
    let head: Vec<f64> = lines
        .next()
        .expect("header line")
        .split_whitespace()
        .map(|t| t.parse().expect("header number"))
        .collect();
    let (mut vertices, mut obstacles, mut params) = (Vec::new(), Vec::new(), Vec::new());
    for line in lines {
        let t: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| -> f64 { t[i].parse().expect("number") };
        match t.first() {
            Some(&"v") => vertices.push(Point::new(num(1), num(2))),
            Some(&"c") => obstacles.push(Obstacle::Circle {
                center: Point::new(num(1), num(2)),
                radius: num(3),
            }),
            Some(&"k") => params.push((t[1].to_string(), num(2))),
            _ => {}
        }
    }
    SceneFile {
        env: Environment::new(head[0], head[1], head[2], obstacles).expect("environment"),
        structure: Structure {
            vertices,
            closed: head[3] != 0.0,
        },
        resolution: head[4],
        params,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let planner = args.get(1).map_or("astar", String::as_str);
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    if let Some(path) = args.get(3) {
        let sc = read_scene(path);
        // parameters the planner does not take (grid_size for rrt, say) are left out
        let known = beadpath_core::planning::find(planner)
            .expect("planner")
            .params;
        let params: Vec<(String, f64)> = sc
            .params
            .iter()
            .filter(|(k, _)| known.iter().any(|p| p.name == k))
            .cloned()
            .collect();
        let overlap = std::env::var_os("PROFILE_OVERLAP").is_some();
        let t = Instant::now();
        let mut exact = 0;
        for i in 0..reps {
            let opts = PlanOptions {
                seed: i as u64,
                resolution: sc.resolution,
                bead_width: overlap.then_some(sc.resolution),
                ..Default::default()
            };
            let p = plan_structure(&sc.env, &sc.structure, planner, &params, &opts).unwrap();
            exact += p.legs.iter().filter(|l| l.metrics.is_some()).count();
            if i == 0 && std::env::var_os("PROFILE_LEGS").is_some() {
                // one line per leg: status, the path's length as exact bits, expansions
                for l in &p.legs {
                    println!(
                        "leg {:?} {:x} {}",
                        l.plan.status,
                        l.plan.path.length().to_bits(),
                        l.plan.stats.expansions
                    );
                }
            }
        }
        println!(
            "{planner} on {path}: {:.1} us per structure, {exact} exact legs",
            t.elapsed().as_secs_f64() * 1e6 / reps as f64
        );
        return;
    }
    let env = Environment::new(800.0, 800.0, 20.0, xorshift_points(64, 800.0, 800.0, 99)).unwrap();
    let st = hexagon();
    let t = Instant::now();
    let mut exact = 0;
    let mut checks = 0u64;
    let mut samples = 0u64;
    for i in 0..reps {
        let p = plan_structure(
            &env,
            &st,
            planner,
            &[],
            &PlanOptions {
                seed: i as u64,
                ..Default::default()
            },
        )
        .unwrap();
        exact += p.legs.iter().filter(|l| l.metrics.is_some()).count();
        checks += p
            .legs
            .iter()
            .map(|l| l.plan.stats.collision_checks)
            .sum::<u64>();
        samples += p
            .legs
            .iter()
            .map(|l| l.plan.stats.samples + l.plan.stats.expansions)
            .sum::<u64>();
    }
    println!(
        "{planner}: {:.1} us per structure, {exact} exact legs, {} checks and {} samples per structure",
        t.elapsed().as_secs_f64() * 1e6 / reps as f64,
        checks / reps as u64,
        samples / reps as u64
    );
}
