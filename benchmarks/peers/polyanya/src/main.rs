//! The Polyanya peer of beadpath's benchmark: one JSON task on stdin, one JSON answer on
//! stdout.
//!
//! Input: `{"width", "height", "clearance", "sides", "circles": [[x, y, r], ...],
//! "legs": [[ax, ay, bx, by], ...], "reps", "merge"}`. Every circle is inflated by the
//! clearance (as beadpath does) and replaced by the regular `sides`-gon circumscribed about
//! the inflated circle, so that the stand-in contains it and a path that avoids the stand-in
//! keeps the clearance. The apothem is padded by a few units in the last place of `f32` at
//! the workspace's size, since polyanya stores coordinates as `f32`.
//!
//! Output: `{"build_s", "polygons_s", "triangulate_s", "merge_s", "bake_s", "vertices",
//! "mesh_polygons", "pad", "legs": [{"found", "length", "path", "query_s", "query_all_s"}]}`;
//! `build_s` is the stand-ins, the triangulation, the merge (when asked) and the bake, and
//! `query_s` the median of `reps` queries on the kept mesh.

use std::f64::consts::PI;
use std::io::Read;
use std::time::Instant;

use glam::{vec2, Vec2};
use polyanya::{Mesh, Triangulation};
use serde::{Deserialize, Serialize};

#[derive(Deserialize)]
struct Task {
    width: f64,
    height: f64,
    clearance: f64,
    sides: u32,
    circles: Vec<[f64; 3]>,
    legs: Vec<[f64; 4]>,
    #[serde(default = "one")]
    reps: usize,
    #[serde(default)]
    merge: bool,
}

fn one() -> usize {
    1
}

#[derive(Serialize)]
struct Leg {
    found: bool,
    length: Option<f64>,
    path: Vec<[f64; 2]>,
    query_s: f64,
    query_all_s: Vec<f64>,
}

#[derive(Serialize)]
struct Answer {
    build_s: f64,
    polygons_s: f64,
    triangulate_s: f64,
    merge_s: f64,
    bake_s: f64,
    vertices: usize,
    mesh_polygons: usize,
    pad: f64,
    legs: Vec<Leg>,
}

/// The regular `sides`-gon circumscribed about the circle (`cx`, `cy`, `apothem`),
/// counter-clockwise.
fn circumscribed(cx: f64, cy: f64, apothem: f64, sides: u32) -> Vec<Vec2> {
    let corner = apothem / (PI / sides as f64).cos();
    (0..sides)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / sides as f64;
            vec2(
                (cx + corner * a.cos()) as f32,
                (cy + corner * a.sin()) as f32,
            )
        })
        .collect()
}

/// The median of the query times (the upper one of the middle two for an even count).
fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn run(task: &Task) -> Result<Answer, String> {
    if task.sides < 3 {
        return Err(format!("sides: {} is fewer than 3", task.sides));
    }
    if !(task.width > 0.0 && task.height > 0.0 && task.clearance >= 0.0) {
        return Err("width, height and clearance must be positive".into());
    }
    let scale = task.width.max(task.height);
    let pad = 8.0 * f32::EPSILON as f64 * scale;
    let t0 = Instant::now();
    let stand_ins: Vec<Vec<Vec2>> = task
        .circles
        .iter()
        .map(|&[x, y, r]| circumscribed(x, y, r + task.clearance + pad, task.sides))
        .collect();
    let t1 = Instant::now();
    let (w, h) = (task.width as f32, task.height as f32);
    let mut tri =
        Triangulation::from_outer_edges(&[vec2(0.0, 0.0), vec2(w, 0.0), vec2(w, h), vec2(0.0, h)]);
    tri.add_obstacles(stand_ins);
    let mut mesh: Mesh = tri.as_navmesh();
    let t2 = Instant::now();
    if task.merge {
        mesh.merge_polygons();
    }
    let t3 = Instant::now();
    mesh.bake();
    let t4 = Instant::now();
    let layer = &mesh.layers[0];
    let (vertices, mesh_polygons) = (layer.vertices.len(), layer.polygons.len());
    let mut legs = Vec::with_capacity(task.legs.len());
    for &[ax, ay, bx, by] in &task.legs {
        let (from, to) = (vec2(ax as f32, ay as f32), vec2(bx as f32, by as f32));
        let mut times = Vec::with_capacity(task.reps.max(1));
        let mut found = None;
        for _ in 0..task.reps.max(1) {
            let q = Instant::now();
            let p = mesh.path(from, to);
            times.push(q.elapsed().as_secs_f64());
            found = p;
        }
        let leg = match found {
            Some(p) => {
                let mut path = vec![[ax, ay]];
                path.extend(p.path.iter().map(|v| [v.x as f64, v.y as f64]));
                Leg {
                    found: true,
                    length: Some(p.length as f64),
                    path,
                    query_s: median(&times),
                    query_all_s: times,
                }
            }
            None => Leg {
                found: false,
                length: None,
                path: Vec::new(),
                query_s: median(&times),
                query_all_s: times,
            },
        };
        legs.push(leg);
    }
    let secs = |a: Instant, b: Instant| (b - a).as_secs_f64();
    Ok(Answer {
        build_s: secs(t0, t4),
        polygons_s: secs(t0, t1),
        triangulate_s: secs(t1, t2),
        merge_s: secs(t2, t3),
        bake_s: secs(t3, t4),
        vertices,
        mesh_polygons,
        pad,
        legs,
    })
}

fn main() {
    let mut text = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut text) {
        eprintln!("polyanya-peer: cannot read stdin: {e}");
        std::process::exit(2);
    }
    let task: Task = match serde_json::from_str(&text) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("polyanya-peer: bad task: {e}");
            std::process::exit(2);
        }
    };
    match run(&task) {
        Ok(answer) => println!(
            "{}",
            serde_json::to_string(&answer).expect("answer is JSON")
        ),
        Err(e) => {
            eprintln!("polyanya-peer: {e}");
            std::process::exit(2);
        }
    }
}
