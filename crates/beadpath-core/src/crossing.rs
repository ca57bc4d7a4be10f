//! Beads that meet: where a structure's printed bead comes closer than the bead width
//! to bead printed elsewhere in the same structure (the two cross or overlap).
//!
//! The rule, for a bead of width `w` along each leg's centre line:
//!
//! - two legs must keep their centre lines at least `w` apart, except inside the
//!   *joint zone* around a vertex both legs end at (where consecutive legs meet, and
//!   the first and last legs of a closed structure): a disc of radius `w / (2 sin(t /
//!   2))` for legs meeting at an angle `t` (at least `w`, at most `10 w`), where the
//!   corner the design asks for makes the beads overlap; inside it the centre lines
//!   still must not cross (but at the vertex itself);
//! - within one leg, two points closer than `w` overlap when the path between them
//!   is longer than `pi w / 2` (a half turn around a disc of diameter `w`, the
//!   tightest turn whose bead does not fold onto itself); nearer points are the
//!   bead's own width, not an overlap.
//!
//! Distances are exact (segments and arcs, no sampling); a pair counts when it is
//! closer than `w` by more than [`crate::env::CLEARANCE_EPS`].

use crate::env::CLEARANCE_EPS;
use crate::geometry::{Arc, Point, Segment};
use crate::path::{Element, Toolpath};
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

/// Where two parts of a structure's bead meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overlap {
    /// The earlier leg (index in the structure).
    pub first_leg: usize,
    /// The later leg (the same for an overlap within one leg).
    pub second_leg: usize,
    /// The element of the earlier leg.
    pub first_element: usize,
    /// The element of the later leg.
    pub second_element: usize,
    /// Least distance (mm) between the two centre lines there.
    pub distance: f64,
    /// A point of the earlier leg's piece, to name the place.
    pub near: Point,
}

/// A piece of a leg after the joint zones are cut away.
#[derive(Clone, Copy, Debug)]
struct Piece {
    leg: usize,
    element: usize,
    shape: Element,
    /// Path length from the leg's start to the piece's start.
    at: f64,
    /// The piece's length (found once: the same-leg test and the trim read it per pair).
    len: f64,
    lo: Point,
    hi: Point,
}

/// The first overlap of the beads of `legs` (the paths of a structure's legs, in
/// order; empty paths are skipped) of width `bead_width`, or `None` when the beads
/// keep apart. `vertices` are the structure's vertices (leg `i` runs from vertex `i`
/// to vertex `i + 1`, the last one of a closed structure back to vertex 0).
#[must_use]
pub fn first_overlap(
    legs: &[&Toolpath],
    vertices: &[Point],
    closed: bool,
    bead_width: f64,
) -> Option<Overlap> {
    if vertices.is_empty() {
        return None;
    }
    let n = vertices.len();
    let beads: Vec<BeadLeg> = legs
        .iter()
        .enumerate()
        .map(|(i, path)| BeadLeg {
            path,
            ends: (vertices[i % n], vertices[(i + 1) % n]),
            width: bead_width,
        })
        .collect();
    let _ = closed; // the closing leg shares vertex 0 with leg 0 by position
    first_overlap_among(&beads)
}

/// One leg of a layer's bead: its centre line `path`, its design `ends` (start, goal)
/// and its bead `width` (mm).
#[derive(Clone, Copy, Debug)]
pub struct BeadLeg<'a> {
    /// The leg's centre line (empty: no bead printed).
    pub path: &'a Toolpath,
    /// The design vertices the leg runs between.
    pub ends: (Point, Point),
    /// The bead width (mm).
    pub width: f64,
}

/// The first overlap among the beads of `legs` (a layer's legs in print order, of one
/// structure or several), or `None`. Two legs keep their centre lines the mean of their
/// widths apart outside the joint zone of every point that is an end of both (by
/// position: consecutive legs, a closed structure's first and last, strokes that meet
/// at a vertex); within one leg the rule of the module docs holds with its own width.
#[must_use]
pub fn first_overlap_among(legs: &[BeadLeg]) -> Option<Overlap> {
    let good = |w: f64| w.is_finite() && w > 0.0;
    if legs.is_empty() || !legs.iter().all(|l| good(l.width)) {
        return None;
    }
    let reach = legs.iter().map(|l| l.width).fold(0.0, f64::max);
    let pieces = pieces_of(legs);
    // sweep the pieces by x: only boxes within `reach` of each other are compared
    // (the boxes in that order, side by side: the scan reads nothing else)
    let mut order: Vec<(Point, Point, usize)> = pieces
        .iter()
        .enumerate()
        .map(|(k, p)| (p.lo, p.hi, k))
        .collect();
    order.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
    let mut best: Option<Overlap> = None;
    // the joint zones of each pair of legs that has pieces near each other, found once
    let mut zones_of: HashMap<(usize, usize), Vec<(Point, f64)>> = HashMap::new();
    for (oa, &(a_lo, a_hi, a)) in order.iter().enumerate() {
        for &(b_lo, b_hi, b) in &order[oa + 1..] {
            if b_lo.x > a_hi.x + reach {
                break;
            }
            if b_lo.y > a_hi.y + reach || a_lo.y > b_hi.y + reach {
                continue;
            }
            let (pa, pb) = (&pieces[a], &pieces[b]);
            let (p, q) = if (pa.leg, pa.element) < (pb.leg, pb.element) {
                (pa, pb)
            } else {
                (pb, pa)
            };
            let found = if p.leg == q.leg {
                same_leg(p, q, legs[p.leg].width)
            } else {
                let (a, b) = (&legs[p.leg], &legs[q.leg]);
                let w = 0.5 * (a.width + b.width);
                if apart_lines(&p.shape, &q.shape, w) {
                    None
                } else {
                    let zones = zones_of
                        .entry((p.leg, q.leg))
                        .or_insert_with(|| shared_zones(a, b, w));
                    other_legs(p, q, zones, w)
                }
            };
            keep_first(&mut best, p, q, found);
        }
    }
    best
}

/// True when `p` and `q` are both lines whose whole segments are so far apart that no
/// part of them left by [`outside`] can be closer than either limit of [`other_legs`]
/// (`w - CLEARANCE_EPS` outside the joint zones, `CLEARANCE_EPS` inside): the parts
/// are sub-segments, whose ends lie on the segment up to rounding (a few units in the
/// last place of the coordinates), far within [`APART_SLACK`]. So skipping the pair
/// gives the answer that cutting it would: most pairs of pieces of a grid polyline near
/// another leg are apart, and cutting them allocates.
fn apart_lines(p: &Element, q: &Element, w: f64) -> bool {
    let (Element::Line(s), Element::Line(t)) = (p, q) else {
        return false;
    };
    let limit = (w - CLEARANCE_EPS).max(CLEARANCE_EPS);
    s.dist_segment(t) >= limit + APART_SLACK * (1.0 + limit)
}

/// Relative room (see [`apart_lines`]) above the limits of [`other_legs`].
const APART_SLACK: f64 = 1e-9;

/// Keep in `best` the overlap `found` (distance, a point near it) between pieces `p`
/// and `q` (`p` the earlier) if it comes first: by the later leg and element, then the
/// earlier ones (so the answer does not depend on the order the pairs are met in).
fn keep_first(best: &mut Option<Overlap>, p: &Piece, q: &Piece, found: Option<(f64, Point)>) {
    let Some((distance, near)) = found else {
        return;
    };
    let o = Overlap {
        first_leg: p.leg,
        second_leg: q.leg,
        first_element: p.element,
        second_element: q.element,
        distance,
        near,
    };
    let key = |o: &Overlap| (o.second_leg, o.second_element, o.first_leg, o.first_element);
    if best.is_none_or(|b| key(&o) < key(&b)) {
        *best = Some(o);
    }
}

/// Every element of `legs` as a piece, in order, each with its full extent (joint zones
/// are cut per pair).
fn pieces_of(legs: &[BeadLeg]) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(legs.iter().map(|l| l.path.elements.len()).sum());
    for (i, leg) in legs.iter().enumerate() {
        let mut at = 0.0;
        for (k, e) in leg.path.elements.iter().enumerate() {
            let (lo, hi) = bbox(e);
            let len = e.length();
            pieces.push(Piece {
                leg: i,
                element: k,
                shape: *e,
                at,
                len,
                lo,
                hi,
            });
            at += len;
        }
    }
    pieces
}

/// The points that are an end of both `a` and `b` (by position), each with the radius
/// of its joint zone for beads `w` apart (see [`zone_of_angle`]).
#[must_use]
pub fn shared_zones(a: &BeadLeg, b: &BeadLeg, w: f64) -> Vec<(Point, f64)> {
    let mut out = Vec::new();
    for (pa, a_start) in [(a.ends.0, true), (a.ends.1, false)] {
        for (pb, b_start) in [(b.ends.0, true), (b.ends.1, false)] {
            if pa == pb && !out.iter().any(|&(v, _)| v == pa) {
                let z = match (away(a.path, a_start), away(b.path, b_start)) {
                    (Some(x), Some(y)) => zone_of_angle(angle_between(x, y), w),
                    _ => w,
                };
                out.push((pa, z));
            }
        }
    }
    out
}

/// The heading (radians) pointing away from the leg's start (`at_start`) or from its
/// goal, into the leg; `None` without a heading there.
#[must_use]
pub fn away(path: &Toolpath, at_start: bool) -> Option<f64> {
    if at_start {
        path.elements.iter().find_map(Element::start_heading)
    } else {
        path.elements
            .iter()
            .rev()
            .find_map(Element::end_heading)
            .map(|h| h + PI)
    }
}

/// The angle (radians, in `[0, pi]`) between two headings.
#[must_use]
pub fn angle_between(a: f64, b: f64) -> f64 {
    let t = (b - a).rem_euclid(TAU);
    t.min(TAU - t)
}

/// Radius of the joint zone of two beads `w` apart leaving a point at an angle `t`
/// between them: `w / (2 sin(t / 2))`, at least `w`, at most [`MAX_ZONE`] `w`.
#[must_use]
pub fn zone_of_angle(t: f64, w: f64) -> f64 {
    let s = (0.5 * t).sin();
    if s * 2.0 * MAX_ZONE <= 1.0 {
        MAX_ZONE * w
    } else {
        (w / (2.0 * s)).max(w) * (1.0 + 1e-9)
    }
}

/// Largest joint zone, in bead widths: beads that leave a vertex almost back along
/// each other are an overlap, not a corner.
pub const MAX_ZONE: f64 = 10.0;

/// Two pieces of one leg: closer than `w` with more than `pi w / 2` of path between
/// (the pieces' near ends are trimmed, half of the missing path length each).
fn same_leg(p: &Piece, q: &Piece, w: f64) -> Option<(f64, Point)> {
    let between = q.at - (p.at + p.len);
    let missing = 0.5 * PI * w - between;
    let (a, b) = if missing > 0.0 {
        (
            trim(&p.shape, p.len, 0.0, 0.5 * missing)?,
            trim(&q.shape, q.len, 0.5 * missing, 0.0)?,
        )
    } else {
        (p.shape, q.shape)
    };
    let d = distance(&a, &b);
    (d < w - CLEARANCE_EPS).then(|| (d, a.start()))
}

/// `e` (of length `len`) without its first `head` and last `tail` mm of length, or
/// `None` when nothing is left.
fn trim(e: &Element, len: f64, head: f64, tail: f64) -> Option<Element> {
    if head + tail >= len {
        return None;
    }
    let (t0, t1) = (head / len, 1.0 - tail / len);
    Some(match e {
        Element::Line(s) => {
            let d = s.b - s.a;
            Element::Line(Segment::new(s.a + d * t0, s.a + d * t1))
        }
        Element::Arc(a) => Element::Arc(Arc::new(
            a.center,
            a.radius,
            a.start_angle + a.sweep * t0,
            a.sweep * (t1 - t0),
        )),
    })
}

/// Pieces of two legs: closer than `w` outside the joint `zones` (point, radius).
fn other_legs(p: &Piece, q: &Piece, zones: &[(Point, f64)], w: f64) -> Option<(f64, Point)> {
    let mut best: Option<(f64, Point)> = None;
    let mut closer = |zones: &[(Point, f64)], limit: f64| {
        let (ps, qs) = (outside(&p.shape, zones), outside(&q.shape, zones));
        for a in &ps {
            for b in &qs {
                let d = distance(a, b);
                if d < limit && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, a.start()));
                }
            }
        }
    };
    // outside the joint zones: closer than the bead width
    closer(zones, w - CLEARANCE_EPS);
    // inside them too, but only where the centre lines cross (not at the vertex itself)
    let vertices: Vec<(Point, f64)> = zones.iter().map(|&(v, _)| (v, VERTEX_ZONE * w)).collect();
    closer(&vertices, CLEARANCE_EPS);
    best
}

/// Radius (in bead widths) around a shared vertex where two legs' centre lines may
/// meet: they do at the vertex itself.
const VERTEX_ZONE: f64 = 1e-3;

/// The parts of `e` outside every open disc of `zones` (centre, radius).
pub fn outside(e: &Element, zones: &[(Point, f64)]) -> Vec<Element> {
    let mut parts = vec![*e];
    for &(v, z) in zones {
        parts = parts.iter().flat_map(|p| cut(p, v, z)).collect();
    }
    parts
}

/// `e` minus the open disc of radius `z` around `v`: up to two pieces.
fn cut(e: &Element, v: Point, z: f64) -> Vec<Element> {
    match e {
        Element::Line(s) => {
            let d = s.b - s.a;
            let (a2, f) = (d.norm2(), s.a - v);
            if a2 == 0.0 {
                return if f.norm() >= z { vec![*e] } else { vec![] };
            }
            // |f + t d|^2 < z^2 for t in (t0, t1)
            let (bq, cq) = (f.dot(d), f.norm2() - z * z);
            let disc = bq * bq - a2 * cq;
            if disc <= 0.0 {
                return vec![*e];
            }
            let r = disc.sqrt();
            let (t0, t1) = ((-bq - r) / a2, (-bq + r) / a2);
            let at = |t: f64| s.a + d * t;
            let mut out = Vec::new();
            if t0 > 0.0 {
                out.push(Element::Line(Segment::new(s.a, at(t0.min(1.0)))));
            }
            if t1 < 1.0 {
                out.push(Element::Line(Segment::new(at(t1.max(0.0)), s.b)));
            }
            out
        }
        Element::Arc(a) => {
            // |c - v + r u(t)|^2 < z^2  <=>  cos(t - phi) < k
            let f = a.center - v;
            let df = f.norm();
            if df == 0.0 {
                return if a.radius >= z { vec![*e] } else { vec![] };
            }
            let k = (z * z - df * df - a.radius * a.radius) / (2.0 * a.radius * df);
            if k <= -1.0 {
                return vec![*e]; // never inside
            }
            if k >= 1.0 {
                return vec![]; // always inside
            }
            // inside for angles within `half` of the direction from c away from v
            let (mid, half) = ((-f).angle(), PI - k.acos());
            keep_outside(a, mid, half)
        }
    }
}

/// The parts of arc `a` outside the angular interval `mid ± half`.
fn keep_outside(a: &Arc, mid: f64, half: f64) -> Vec<Element> {
    // work along the arc: parameter s in [0, |sweep|] from its start, in its sense
    let sense = if a.sweep >= 0.0 { 1.0 } else { -1.0 };
    let len = a.sweep.abs();
    let rel = |theta: f64| ((theta - a.start_angle) * sense).rem_euclid(TAU);
    let (s0, s1) = (
        rel(mid - sense * half),
        rel(mid - sense * half) + 2.0 * half,
    );
    let mut out = Vec::new();
    let mut piece = |from: f64, to: f64| {
        if to > from {
            out.push(Element::Arc(Arc::new(
                a.center,
                a.radius,
                a.start_angle + sense * from,
                sense * (to - from),
            )));
        }
    };
    // the inside interval is [s0, s1] and its copy one turn earlier
    if s1 - TAU > 0.0 {
        piece((s1 - TAU).min(len), s0.min(len));
    } else {
        piece(0.0, s0.min(len));
    }
    if s1 < len {
        piece(s1, len);
    }
    out
}

/// Bounding box of an element (an arc by its circle: enough for pruning).
fn bbox(e: &Element) -> (Point, Point) {
    match e {
        Element::Line(s) => (
            Point::new(s.a.x.min(s.b.x), s.a.y.min(s.b.y)),
            Point::new(s.a.x.max(s.b.x), s.a.y.max(s.b.y)),
        ),
        Element::Arc(a) => (
            a.center - Point::new(a.radius, a.radius),
            a.center + Point::new(a.radius, a.radius),
        ),
    }
}

/// Exact least distance between two elements.
#[must_use]
pub fn distance(a: &Element, b: &Element) -> f64 {
    match (a, b) {
        (Element::Line(s), Element::Line(t)) => s.dist_segment(t),
        (Element::Line(s), Element::Arc(c)) | (Element::Arc(c), Element::Line(s)) => {
            c.dist_segment(s)
        }
        (Element::Arc(p), Element::Arc(q)) => arc_arc(p, q),
    }
}

/// Exact least distance between two arcs: zero where they cross; otherwise the
/// least over the end points against the other arc and the pairs of points on the
/// line through both centres (where an interior minimum lies).
fn arc_arc(p: &Arc, q: &Arc) -> f64 {
    let mut best = p
        .dist_point(q.start())
        .min(p.dist_point(q.end()))
        .min(q.dist_point(p.start()))
        .min(q.dist_point(p.end()));
    let v = q.center - p.center;
    let d = v.norm();
    if d == 0.0 {
        // concentric: the radial gap where the sweeps share an angle
        let shared = [p.start_angle, p.end_angle(), q.start_angle, q.end_angle()]
            .iter()
            .any(|&t| p.contains_angle(t) && q.contains_angle(t));
        if shared {
            best = best.min((p.radius - q.radius).abs());
        }
        return best;
    }
    // crossing points of the two circles
    if d <= p.radius + q.radius && d >= (p.radius - q.radius).abs() {
        let a = (p.radius * p.radius - q.radius * q.radius + d * d) / (2.0 * d);
        let h = (p.radius * p.radius - a * a).max(0.0).sqrt();
        let u = v * (1.0 / d);
        let base = p.center + u * a;
        for x in [
            base + Point::new(-u.y, u.x) * h,
            base - Point::new(-u.y, u.x) * h,
        ] {
            let (tp, tq) = ((x - p.center).angle(), (x - q.center).angle());
            if p.contains_angle(tp) && q.contains_angle(tq) {
                return 0.0;
            }
        }
    }
    let u = v * (1.0 / d);
    for sp in [1.0, -1.0] {
        for sq in [1.0, -1.0] {
            let (dp, dq) = (u * sp, u * sq);
            if p.contains_angle(dp.angle()) && q.contains_angle(dq.angle()) {
                best = best.min((p.center + dp * p.radius).dist(q.center + dq * q.radius));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    fn poly(pts: &[Point]) -> Toolpath {
        Toolpath::polyline(pts)
    }

    #[test]
    fn crossing_legs_are_found_and_joints_are_not() {
        // a closed triangle: legs meet only at the vertices
        let v = [p(0.0, 0.0), p(300.0, 0.0), p(150.0, 250.0)];
        let legs = [
            poly(&[v[0], v[1]]),
            poly(&[v[1], v[2]]),
            poly(&[v[2], v[0]]),
        ];
        let refs: Vec<&Toolpath> = legs.iter().collect();
        assert_eq!(first_overlap(&refs, &v, true, 20.0), None);
        // the third leg detours across the first
        let bad = poly(&[v[2], p(100.0, -50.0), v[0]]);
        let refs = [&legs[0], &legs[1], &bad];
        let o = first_overlap(&refs, &v, true, 20.0).expect("the legs cross");
        assert_eq!((o.first_leg, o.second_leg), (0, 2));
        assert_eq!(o.distance, 0.0);
    }

    #[test]
    fn legs_crossing_inside_the_joint_zone_are_found() {
        // the last leg arrives at vertex 0 from below-right and the first one leaves it
        // through a small loop that crosses the last one 10 mm from the vertex
        let v = [p(0.0, 0.0), p(200.0, 200.0), p(-100.0, 200.0)];
        let first = poly(&[v[0], p(10.0, -10.0), p(30.0, 0.0), v[1]]);
        let legs = [
            first,
            poly(&[v[1], v[2]]),
            poly(&[v[2], p(0.0, -15.0), p(5.0, -5.0), v[0]]),
        ];
        let refs: Vec<&Toolpath> = legs.iter().collect();
        let o = first_overlap(&refs, &v, true, 20.0).expect("the legs cross near the vertex");
        assert_eq!((o.first_leg, o.second_leg, o.distance), (0, 2, 0.0));
    }

    #[test]
    fn parallel_beads_closer_than_the_width_overlap() {
        let v = [p(0.0, 0.0), p(400.0, 0.0), p(0.0, 0.0 + 15.0)];
        // open: out along y = 0, back along y = 15, 15 mm apart with a 20 mm bead
        let legs = [poly(&[v[0], v[1]]), poly(&[v[1], p(400.0, 15.0), v[2]])];
        let refs: Vec<&Toolpath> = legs.iter().collect();
        let o = first_overlap(&refs, &v, false, 20.0).expect("overlap");
        assert!((o.distance - 15.0).abs() < 1e-9, "{o:?}");
        // with a 10 mm bead they keep apart
        assert_eq!(first_overlap(&refs, &v, false, 10.0), None);
    }

    #[test]
    fn a_leg_folding_back_onto_itself_overlaps() {
        let v = [p(0.0, 0.0), p(0.0, 10.0)];
        let leg = poly(&[v[0], p(300.0, 0.0), p(300.0, 10.0), v[1]]);
        let o = first_overlap(&[&leg], &v, false, 20.0).expect("folded");
        assert_eq!((o.first_leg, o.second_leg), (0, 0));
        // a wide U keeps apart
        let v = [p(0.0, 0.0), p(0.0, 40.0)];
        let leg = poly(&[v[0], p(300.0, 0.0), p(300.0, 40.0), v[1]]);
        assert_eq!(first_overlap(&[&leg], &v, false, 20.0), None);
    }

    #[test]
    fn arcs_against_arcs() {
        let a = Arc::new(p(0.0, 0.0), 10.0, 0.0, PI);
        let b = Arc::new(p(0.0, 30.0), 10.0, PI, PI);
        assert!((arc_arc(&a, &b) - 10.0).abs() < 1e-12);
        let c = Arc::new(p(15.0, 0.0), 10.0, 0.0, TAU - 1e-9);
        assert_eq!(arc_arc(&a, &c), 0.0);
        let d = Arc::new(p(0.0, 0.0), 4.0, 0.5, 1.0);
        assert!((arc_arc(&a, &d) - 6.0).abs() < 1e-12);
    }

    /// The exact element distance against dense sampling of both elements.
    /// A pair of lines [`apart_lines`] skips is one that cutting the joint zones and
    /// measuring the parts finds no overlap in ([`other_legs`]), at random and at the
    /// edge: parallel lines exactly `w - CLEARANCE_EPS` apart (and a few ulps either
    /// side), lines that meet, lines crossing a zone; and the whole check over grid
    /// polylines gives the overlap an all-pairs search over their pieces gives.
    #[test]
    fn skipped_pairs_are_apart() {
        let mut rng = crate::fixtures::XorShift(0x9E37_79B9_7F4A_7C15);
        let mut unit = move || rng.unit();
        let piece = |leg: usize, e: Element| {
            let (lo, hi) = bbox(&e);
            Piece {
                leg,
                element: 0,
                shape: e,
                at: 0.0,
                len: e.length(),
                lo,
                hi,
            }
        };
        let w = 20.0;
        let gap = w - CLEARANCE_EPS;
        let mut skipped = 0;
        for case in 0..4000 {
            let (a, b) = if case % 4 == 0 {
                // parallel at the limit, nudged by a few ulps
                let y = f64::from_bits((gap.to_bits() as i64 + (case / 4 % 9) as i64 - 4) as u64);
                let x0 = unit() * 30.0;
                (
                    Segment::new(p(x0, 0.0), p(x0 + 12.0, 0.0)),
                    Segment::new(p(unit() * 30.0, y), p(unit() * 30.0 + 12.0, y)),
                )
            } else {
                let q = |u: &mut dyn FnMut() -> f64| p(u() * 60.0, u() * 60.0);
                let a0 = q(&mut unit);
                let a1 = a0 + p(unit() * 17.0 - 8.5, unit() * 17.0 - 8.5);
                let b0 = if case % 3 == 0 { a1 } else { q(&mut unit) };
                (Segment::new(a0, a1), Segment::new(b0, q(&mut unit)))
            };
            let zones = match case % 3 {
                0 => vec![(a.b, w * (1.0 + 2.0 * unit()))],
                1 => vec![(p(unit() * 60.0, unit() * 60.0), w * (1.0 + 9.0 * unit()))],
                _ => vec![],
            };
            let (pp, pq) = (piece(0, Element::Line(a)), piece(1, Element::Line(b)));
            if apart_lines(&pp.shape, &pq.shape, w) {
                skipped += 1;
                assert_eq!(
                    other_legs(&pp, &pq, &zones, w),
                    None,
                    "case {case}: {a:?} {b:?}"
                );
            }
        }
        assert!(skipped > 1000, "only {skipped} pairs skipped");
        // closed lattice polylines (12 mm steps, diagonals among them) around a ring,
        // some folding near each other: the check against every pair of pieces
        let mut found = 0;
        for case in 0..60 {
            let n = 3 + case % 4;
            let centre = p(200.0, 200.0);
            let verts: Vec<Point> = (0..n)
                .map(|k| {
                    let t = TAU * k as f64 / n as f64;
                    let r = 60.0 + unit() * 100.0;
                    let v = centre + p(t.cos(), t.sin()) * r;
                    p((v.x / 12.0).round() * 12.0, (v.y / 12.0).round() * 12.0)
                })
                .collect();
            let paths: Vec<Toolpath> = (0..n)
                .map(|k| {
                    let (s, g) = (verts[k], verts[(k + 1) % n]);
                    let mut pts = vec![s];
                    let mut cur = s;
                    while cur != g {
                        let step = |d: f64| 12.0 * d.signum() * f64::from(u8::from(d != 0.0));
                        let (dx, dy) = (g.x - cur.x, g.y - cur.y);
                        // wander off the straight line now and then
                        let (sx, sy) = if case % 3 == 0 && unit() < 0.15 {
                            (step(-dy), step(dx))
                        } else {
                            (step(dx), step(dy))
                        };
                        cur = p(cur.x + sx, cur.y + sy);
                        pts.push(cur);
                        if pts.len() > 200 {
                            pts.push(g);
                            break;
                        }
                    }
                    poly(&pts)
                })
                .collect();
            let beads: Vec<BeadLeg> = paths
                .iter()
                .enumerate()
                .map(|(k, path)| BeadLeg {
                    path,
                    ends: (verts[k], verts[(k + 1) % n]),
                    width: w,
                })
                .collect();
            let pieces = pieces_of(&beads);
            let mut best: Option<Overlap> = None;
            for (x, a) in pieces.iter().enumerate() {
                for b in &pieces[x + 1..] {
                    let found = if a.leg == b.leg {
                        same_leg(a, b, w)
                    } else {
                        other_legs(a, b, &shared_zones(&beads[a.leg], &beads[b.leg], w), w)
                    };
                    keep_first(&mut best, a, b, found);
                }
            }
            found += usize::from(best.is_some());
            assert_eq!(first_overlap_among(&beads), best, "case {case}");
        }
        assert!((5..60).contains(&found), "{found} of 60 with an overlap");
    }

    #[test]
    fn distance_against_sampling() {
        let mut state = 12345u64;
        let mut unit = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let element = |unit: &mut dyn FnMut() -> f64| {
                let c = p(unit() * 100.0, unit() * 100.0);
                if unit() < 0.4 {
                    Element::Line(Segment::new(c, p(unit() * 100.0, unit() * 100.0)))
                } else {
                    let sweep = (unit() - 0.5) * 2.0 * TAU * 0.99;
                    Element::Arc(Arc::new(
                        c,
                        1.0 + unit() * 40.0,
                        (unit() - 0.5) * TAU,
                        sweep,
                    ))
                }
            };
            let (a, b) = (element(&mut unit), element(&mut unit));
            let at = |e: &Element, t: f64| match e {
                Element::Line(s) => s.a + (s.b - s.a) * t,
                Element::Arc(a) => a.point_at(t),
            };
            let n = 600;
            let mut sampled = f64::INFINITY;
            for i in 0..=n {
                let x = at(&a, i as f64 / n as f64);
                for j in 0..=n {
                    sampled = sampled.min(x.dist(at(&b, j as f64 / n as f64)));
                }
            }
            let exact = distance(&a, &b);
            let spacing = (a.length() + b.length()) / n as f64;
            assert!(exact <= sampled + 1e-9, "{a:?} {b:?}: {exact} > {sampled}");
            assert!(
                sampled <= exact + spacing,
                "{a:?} {b:?}: {exact} vs {sampled}"
            );
        }
    }

    #[test]
    fn cutting_the_joint_zone() {
        let s = Element::Line(Segment::new(p(0.0, 0.0), p(100.0, 0.0)));
        let parts = cut(&s, p(0.0, 0.0), 20.0);
        assert_eq!(parts.len(), 1);
        assert!((parts[0].start().x - 20.0).abs() < 1e-12);
        let a = Element::Arc(Arc::new(p(0.0, 0.0), 50.0, 0.0, PI));
        // a zone of radius 20 around the arc's start point
        let parts = cut(&a, p(50.0, 0.0), 20.0);
        assert_eq!(parts.len(), 1);
        assert!((parts[0].start().dist(p(50.0, 0.0)) - 20.0).abs() < 1e-9);
        assert!((parts[0].end().dist(p(-50.0, 0.0))) < 1e-9);
    }
}
