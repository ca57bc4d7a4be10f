//! The printed bead as an obstacle: the beads of a structure's earlier legs as exact
//! circles and polygons, for planning a later leg of the same layer around them.
//!
//! The rule is [`crate::crossing`]'s: two legs keep their centre lines at least the bead
//! width `w` apart outside the joint zone around a vertex they share. An earlier leg's
//! centre line, cut away inside a disc of radius `cut` around each vertex it shares with
//! the leg being planned, swept by a disc of radius `h = max(w - c, w * MIN_HALF)` (`c`
//! the clearance), is an obstacle that a path keeping the clearance `c` stays at least
//! `h + c >= w` from. The swept region is written with the environment's own kinds:
//!
//! - a disc of radius `h` at every end of a piece (the cut ends, the joints between
//!   elements);
//! - along a straight piece, the rectangle of half-width `h`;
//! - along an arc, a polygon around its band (the annular sector of radii `R - h` and
//!   `R + h`): its outer side circumscribed about the outer circle, within
//!   [`arc_tolerance`] of it, its inner side inscribed in the inner circle (or the arc's
//!   centre), in pieces of at most a quarter turn;
//!
//! each grown by [`GROW`] (relative, and relative to the coordinates' size) so that
//! rounding never makes it narrower than the band. The union contains the swept bead and
//! lies outside it by at most the arc tolerance (and the growth), never inside.

use crate::crossing::{self, BeadLeg};
use crate::env::Obstacle;
use crate::geometry::{Arc, Point, Polygon, Segment};
use crate::path::{Element, Toolpath};
use std::f64::consts::FRAC_PI_2;

/// Relative growth of every disc, rectangle and arc polygon of a bead (of its radius or
/// half-width, and of the coordinates' magnitude), so rounding never narrows them.
pub const GROW: f64 = 1e-12;

/// Least half-width of a bead obstacle, in bead widths: when the clearance is the bead
/// width or more (`w - c <= 0`), the bead is its centre line thickened by this much, so
/// that its rectangles have an area (centre lines then keep `c + MIN_HALF * w` apart).
pub const MIN_HALF: f64 = 1e-6;

/// Most sides of the polygon around one quarter turn of an arc's band.
const MAX_ARC_SIDES: usize = 512;

/// How far (mm) the polygon around an arc's band may lie outside it: a thousandth of
/// the bead width.
#[must_use]
pub fn arc_tolerance(bead_width: f64) -> f64 {
    1e-3 * bead_width
}

/// The half-width (mm) of the bead obstacles for bead width `w` and clearance `c`.
#[must_use]
pub fn half_width(w: f64, c: f64) -> f64 {
    (w - c).max(MIN_HALF * w)
}

/// The obstacles of the beads of legs `0..leg` (`paths[j]` the path of leg `j`; empty
/// paths are skipped: no bead was printed) for planning leg `leg` of a structure with
/// `vertices` (closed or not). The part of leg `leg - 1` within `cuts.0` of the leg's
/// start vertex is cut away, and for the last leg of a closed structure the part of
/// leg 0 within `cuts.1` of the leg's goal (vertex 0). `w` is the bead width, `c` the
/// clearance (see the module docs).
#[must_use]
pub fn bead_obstacles(
    paths: &[&Toolpath],
    vertices: &[Point],
    closed: bool,
    leg: usize,
    (w, c): (f64, f64),
    cuts: (f64, f64),
) -> Vec<Obstacle> {
    let n = paths.len();
    let h = half_width(w, c);
    let tol = arc_tolerance(w);
    let mut out = Vec::new();
    for (j, path) in paths.iter().enumerate().take(leg.min(n)) {
        let mut zones: Vec<(Point, f64)> = Vec::new();
        if j + 1 == leg {
            zones.push((vertices[leg % vertices.len()], cuts.0));
        }
        if closed && j == 0 && leg + 1 == n && n > 1 {
            zones.push((vertices[0], cuts.1));
        }
        let mut pieces = Vec::new();
        for e in merged_runs(&path.elements) {
            pieces.extend(crossing::outside(&e, &zones));
        }
        sweep(&pieces, h, tol, &mut out);
    }
    out
}

/// The obstacles of the beads `before` (a layer's legs printed before, of any
/// structure) for planning a leg from `ends.0` to `ends.1` of bead width `w` with
/// clearance `c`: each bead's centre line, cut away within `cuts.0` of the leg's start
/// and `cuts.1` of its goal where that point is one of the bead's ends too (by position),
/// swept by `half_width((w + w_j) / 2, c)` (`w_j` its width), so a path keeping `c` from
/// it keeps the mean width from its centre line. Empty paths print no bead.
#[must_use]
pub fn layer_bead_obstacles(
    before: &[BeadLeg],
    ends: (Point, Point),
    w: f64,
    c: f64,
    cuts: (f64, f64),
) -> Vec<Obstacle> {
    let mut out = Vec::new();
    for b in before {
        if b.path.elements.is_empty() {
            continue;
        }
        let mut zones: Vec<(Point, f64)> = Vec::new();
        for (v, z) in [(ends.0, cuts.0), (ends.1, cuts.1)] {
            if b.ends.0 == v || b.ends.1 == v {
                zones.push((v, z));
            }
        }
        let wp = 0.5 * (w + b.width);
        swept_bead(
            b.path,
            half_width(wp, c),
            arc_tolerance(wp.min(w)),
            &zones,
            &mut out,
        );
    }
    out
}

/// The wet beads `beads` as obstacles of a travel between `ends` for a nozzle that keeps
/// its clearance from the beads' edges: each centre line swept by half its width, cut
/// away within `cuts.0` of the travel's start and `cuts.1` of its goal (whatever bead
/// passes there: the travel leaves the bead it ends and reaches the one it starts).
#[must_use]
pub fn travel_bead_obstacles(
    beads: &[BeadLeg],
    ends: (Point, Point),
    cuts: (f64, f64),
) -> Vec<Obstacle> {
    let mut out = Vec::new();
    let zones = [(ends.0, cuts.0), (ends.1, cuts.1)];
    for b in beads {
        swept_bead(
            b.path,
            0.5 * b.width,
            arc_tolerance(b.width),
            &zones,
            &mut out,
        );
    }
    out
}

/// `path` without the open discs `zones`, swept by `h` (see the module docs).
fn swept_bead(path: &Toolpath, h: f64, tol: f64, zones: &[(Point, f64)], out: &mut Vec<Obstacle>) {
    let mut pieces = Vec::new();
    for e in merged_runs(&path.elements) {
        pieces.extend(crossing::outside(&e, zones));
    }
    sweep(&pieces, h, tol, out);
}

/// The elements with each run of lines that continue one another exactly (the same
/// direction, each starting where the last ended) replaced by its union segment.
fn merged_runs(elements: &[Element]) -> Vec<Element> {
    let mut out: Vec<Element> = Vec::with_capacity(elements.len());
    for e in elements {
        if let (Some(Element::Line(s)), Element::Line(t)) = (out.last_mut(), e) {
            let (u, v) = (s.b - s.a, t.b - t.a);
            if s.b == t.a && u.cross(v) == 0.0 && u.dot(v) > 0.0 {
                s.b = t.b;
                continue;
            }
        }
        out.push(*e);
    }
    out
}

/// `x` grown by [`GROW`]: relatively, and relatively to the magnitude `scale` of the
/// coordinates it is measured among.
fn grown(x: f64, scale: f64) -> f64 {
    x * (1.0 + GROW) + GROW * (1.0 + scale)
}

fn magnitude(p: Point) -> f64 {
    p.x.abs().max(p.y.abs())
}

/// Discs, rectangles and arc polygons whose union contains `pieces` swept by a disc
/// of radius `h` (see the module docs).
fn sweep(pieces: &[Element], h: f64, tol: f64, out: &mut Vec<Obstacle>) {
    let mut ends: Vec<Point> = Vec::new();
    for e in pieces {
        for p in [e.start(), e.end()] {
            if ends.last() != Some(&p) && !ends.contains(&p) {
                ends.push(p);
            }
        }
        match e {
            Element::Line(s) => {
                let scale = magnitude(s.a).max(magnitude(s.b));
                if too_thin(s.length(), h, scale) {
                    out.push(disc_around((s.a + s.b) * 0.5, 0.5 * s.length(), h));
                } else if let Some(r) = rectangle(s, h) {
                    out.push(Obstacle::Polygon(r));
                }
            }
            Element::Arc(a) => {
                let scale = magnitude(a.center) + a.radius + h;
                if too_thin(a.length(), h, scale) {
                    out.push(disc_around(a.point_at(0.5), 0.5 * a.length(), h));
                } else {
                    out.extend(arc_band(a, h, tol).into_iter().map(Obstacle::Polygon));
                }
            }
        }
    }
    for p in ends {
        out.push(Obstacle::Circle {
            center: p,
            radius: grown(h, magnitude(p)),
        });
    }
}

/// Area (relative to the squared magnitude of the coordinates, `(1 + scale)^2`) below
/// which a piece's rectangle or band polygon is too thin for the polygon checks'
/// rounding (its signed area, summed from the absolute coordinates, may come out 0).
const THIN: f64 = 1e-12;

/// True when the band of half-width `h` along a piece of length `len` among coordinates
/// of magnitude `scale` is too thin to be a polygon ([`THIN`]).
fn too_thin(len: f64, h: f64, scale: f64) -> bool {
    len * h <= THIN * (1.0 + scale) * (1.0 + scale)
}

/// The disc that contains the band of half-width `h` along a piece of length at most
/// `2 * half` around its point `mid` (every point of the piece is within `half` of it
/// along the piece), grown.
fn disc_around(mid: Point, half: f64, h: f64) -> Obstacle {
    Obstacle::Circle {
        center: mid,
        radius: grown(h + half, magnitude(mid)),
    }
}

/// The rectangle of half-width `h` (grown) along `s`, `None` for a point.
fn rectangle(s: &Segment, h: f64) -> Option<Polygon> {
    let d = s.b - s.a;
    let len = d.norm();
    // a piece this short is inside the grown discs at its ends (they fall short of the
    // band by len^2 / 8h, below the growth), and its rectangle would not be simple
    if len <= 1e-6 * h {
        return None;
    }
    let g = grown(h, magnitude(s.a).max(magnitude(s.b)));
    let n = Point::new(-d.y, d.x) * (g / len);
    Some(Polygon::new(vec![s.a + n, s.a - n, s.b - n, s.b + n]))
}

/// Polygons (each spanning at most a quarter turn) whose union contains the band of
/// half-width `h` along the arc `a`: outer side circumscribed, within `tol` of the outer
/// circle, inner side inscribed in the inner circle (see the module docs).
fn arc_band(a: &Arc, h: f64, tol: f64) -> Vec<Polygon> {
    let scale = magnitude(a.center) + a.radius + h;
    let outer = grown(a.radius + h, scale);
    let inner = ((a.radius - h) * (1.0 - GROW) - GROW * (1.0 + scale)).max(0.0);
    let pieces = ((a.sweep.abs() / FRAC_PI_2).ceil() as usize).max(1);
    let step_max = 2.0 * (outer / (outer + tol)).acos();
    let mut out = Vec::with_capacity(pieces);
    for k in 0..pieces {
        let span = a.sweep / pieces as f64;
        let a0 = a.start_angle + a.sweep * k as f64 / pieces as f64;
        let sides = ((span.abs() / step_max).ceil() as usize).clamp(1, MAX_ARC_SIDES);
        // a sliver past each radial side, so neighbouring pieces overlap
        let pad = 1e-12_f64.copysign(span);
        let step = (span + 2.0 * pad) / sides as f64;
        let angles: Vec<f64> = (0..=sides).map(|i| a0 - pad + step * i as f64).collect();
        // corners at outer / cos(step / 2): each side tangent to the outer circle
        let r_out = outer / (0.5 * step.abs()).cos();
        let mut pts: Vec<Point> = angles
            .iter()
            .map(|&t| a.center + Point::from_angle(t) * r_out)
            .collect();
        if inner > 0.0 {
            pts.extend(
                angles
                    .iter()
                    .rev()
                    .map(|&t| a.center + Point::from_angle(t) * inner),
            );
        } else {
            pts.push(a.center);
        }
        out.push(Polygon::new(pts));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// Least distance from `q` to the union of the obstacles (0 inside).
    fn dist(obs: &[Obstacle], q: Point) -> f64 {
        obs.iter()
            .map(|o| o.dist_point(q))
            .fold(f64::INFINITY, f64::min)
    }

    /// Points of the swept band are covered; points beyond it by more than the
    /// tolerance are not; every obstacle is a valid environment obstacle.
    #[test]
    fn the_sweep_contains_the_band_and_little_more() {
        let (w, c) = (20.0, 8.0);
        let h = half_width(w, c);
        let tol = arc_tolerance(w);
        let arc = Arc::new(p(300.0, 300.0), 40.0, 0.3, 2.5);
        let small = Arc::new(p(500.0, 300.0), 5.0, -1.0, -4.0);
        let path = Toolpath {
            elements: vec![
                Element::Line(Segment::new(p(100.0, 100.0), arc.start())),
                Element::Arc(arc),
                Element::Line(Segment::new(arc.end(), small.start())),
                Element::Arc(small),
            ],
        };
        let obs = bead_obstacles(
            &[&path, &Toolpath::default()],
            &[p(100.0, 100.0), small.end(), p(0.0, 0.0)],
            false,
            1,
            (w, c),
            (0.0, 0.0), // nothing cut
        );
        crate::env::Environment::new(800.0, 800.0, c, obs.clone()).expect("valid obstacles");
        let mut rng = crate::planners::sampling::rng::Sampler::new(3);
        for _ in 0..20000 {
            let q = p(60.0 + 520.0 * rng.unit(), 60.0 + 400.0 * rng.unit());
            let d = path
                .elements
                .iter()
                .map(|e| match e {
                    Element::Line(s) => s.dist_point(q),
                    Element::Arc(a) => a.dist_point(q),
                })
                .fold(f64::INFINITY, f64::min);
            let covered = dist(&obs, q) == 0.0;
            if d <= h {
                assert!(covered, "{q:?} at {d} from the path is not covered");
            }
            if d > h + tol + 1e-9 {
                assert!(!covered, "{q:?} at {d} from the path is covered");
            }
        }
    }

    /// A piece far shorter than the coordinates' rounding allows a polygon of (a
    /// sub-micrometre segment of an online print, far from the origin, with the
    /// clearance equal to the bead width so that the band is 2e-5 mm thin) is a disc
    /// that contains its band: the environment takes it, and the band is covered.
    #[test]
    fn a_piece_too_thin_for_a_polygon_is_a_disc() {
        let (w, c) = (20.0, 20.0);
        let h = half_width(w, c);
        let a = p(442.959_777_541_085_15, 706.906_856_605_859);
        let b = p(442.959_776_702_239_2, 706.906_856_522_912_2);
        let arc = Arc::new(p(400.0, 700.0), 43.0, 0.1, 2e-8);
        for e in [Element::Line(Segment::new(a, b)), Element::Arc(arc)] {
            let before = Element::Line(Segment::new(e.start() - p(10.0, 0.0), e.start()));
            let path = Toolpath {
                elements: vec![before, e],
            };
            let leg = BeadLeg {
                path: &path,
                ends: (p(0.0, 0.0), p(800.0, 800.0)),
                width: w,
            };
            let obs = layer_bead_obstacles(&[leg], (p(1.0, 1.0), p(2.0, 2.0)), w, c, (0.0, 0.0));
            crate::env::Environment::new(800.0, 800.0, c, obs.clone()).expect("valid obstacles");
            for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
                let on = match e {
                    Element::Line(s) => s.a + (s.b - s.a) * t,
                    Element::Arc(a) => a.point_at(t),
                };
                for k in 0..8 {
                    let q = on + Point::from_angle(f64::from(k) * 0.785) * h;
                    assert_eq!(dist(&obs, q), 0.0, "{q:?} on the band is not covered");
                }
            }
        }
    }

    /// The cut removes the part of the adjacent leg near the shared vertex.
    #[test]
    fn the_joint_zone_is_cut() {
        let v = [p(0.0, 0.0), p(100.0, 0.0), p(100.0, 100.0)];
        let legs = [Toolpath::polyline(&[v[0], v[1]]), Toolpath::default()];
        let refs: Vec<&Toolpath> = legs.iter().collect();
        let obs = bead_obstacles(&refs, &v, false, 1, (20.0, 20.0), (30.0, 30.0));
        assert!(dist(&obs, p(71.0, 0.0)) > 0.0);
        assert_eq!(dist(&obs, p(69.0, 0.0)), 0.0);
        // a closed triangle's last leg: leg 0 cut at vertex 0 too
        let legs = [
            Toolpath::polyline(&[v[0], v[1]]),
            Toolpath::polyline(&[v[1], v[2]]),
            Toolpath::default(),
        ];
        let refs: Vec<&Toolpath> = legs.iter().collect();
        let obs = bead_obstacles(&refs, &v, true, 2, (20.0, 20.0), (30.0, 25.0));
        assert!(dist(&obs, p(24.0, 0.0)) > 0.0);
        assert_eq!(dist(&obs, p(26.0, 0.0)), 0.0);
        assert!(dist(&obs, p(100.0, 71.0)) > 0.0);
        // leg 0 is not cut at vertex 1 for leg 2
        assert_eq!(dist(&obs, p(100.0, 0.0)), 0.0);
    }
}
