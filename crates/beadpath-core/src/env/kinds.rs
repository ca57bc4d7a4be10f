//! The site obstacle kinds — polygons with holes, thick polylines with arcs, occupancy
//! rasters — and how the environment sees each: as discs and simple polygons whose union
//! is the obstacle exactly, or contains it (never smaller).
//!
//! - A [`Region`] becomes the triangles of its ear clipping (`earcutr`), whose corners are
//!   the region's own vertices bit for bit: their union is the region.
//! - A [`ThickPolyline`] of width `w` becomes a disc of radius `w / 2` at every point and,
//!   along each straight segment, the rectangle of half-width `w / 2` grown by [`GROW`]
//!   (so rounding never narrows it): their union is the swept band. Along an arc, the
//!   band (an annular sector) is replaced by polygons around it — outer side
//!   circumscribed, inner side inscribed — lying outside it by at most [`ARC_TOLERANCE`]
//!   and never inside.
//! - A [`Raster`] becomes its occupied cells merged into rectangles: the runs of each
//!   row, equal runs of consecutive rows joined; each rectangle is exactly its cells.
//!
//! [`lower`] appends them to the obstacles an [`super::Environment`] is built from; errors
//! name the kind's own list (`obstacles.regions[2]`).

use super::Obstacle;
use crate::error::{Error, Result};
use crate::geometry::{orient, Point, Polygon, Segment};
use std::f64::consts::FRAC_PI_2;

/// Largest distance (mm) by which the polygons replacing an arc's band lie outside it.
pub const ARC_TOLERANCE: f64 = 0.05;
/// Relative growth (and absolute, in mm) of a band's rectangles and arc polygons, so that
/// rounding never puts their sides inside the band.
pub const GROW: f64 = 1e-12;
/// Most sides of the polygon around a quarter of an arc (enough for the tolerance up to
/// a radius of about 4 km; a larger arc's polygon lies further outside, never inside).
pub const MAX_ARC_SIDES: usize = 4096;
/// Most cells of one raster.
pub const MAX_RASTER_CELLS: usize = 100_000_000;

/// A polygon with holes: the `outer` ring and the `holes` inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The outer ring (>= 3 points, no repeated closing point), either orientation.
    pub outer: Vec<Point>,
    /// The inner rings, each inside the outer ring, none touching another.
    pub holes: Vec<Vec<Point>>,
}

/// A centre line of segments and arcs swept by a disc of diameter `width`.
#[derive(Clone, Debug, PartialEq)]
pub struct ThickPolyline {
    /// The points (>= 2; >= 3 when closed).
    pub points: Vec<Point>,
    /// Width of the band (mm), `>= 0`.
    pub width: f64,
    /// Empty, or one bulge per segment: `tan(sweep / 4)` of the arc to the next point,
    /// positive counter-clockwise (DXF's convention); 0 is a straight segment.
    pub bulges: Vec<f64>,
    /// True when the last point joins the first.
    pub closed: bool,
}

/// An occupancy raster of square cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Raster {
    /// Corner of cell (0, 0) (mm).
    pub origin: Point,
    /// Side of a cell (mm), `> 0`.
    pub resolution: f64,
    /// Rotation about the origin (radians, counter-clockwise).
    pub yaw: f64,
    /// Number of rows (along y before rotation); row 0 at the origin.
    pub rows: usize,
    /// Number of columns (along x before rotation).
    pub cols: usize,
    /// The occupied bits, row-major, packed eight to a byte, the first cell in the
    /// byte's highest bit (numpy's `packbits`).
    pub bits: Vec<u8>,
}

/// The site obstacles of a scene, each list numbered on its own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SiteObstacles {
    /// Polygons with holes.
    pub regions: Vec<Region>,
    /// Thick polylines.
    pub polylines: Vec<ThickPolyline>,
    /// Occupancy rasters.
    pub rasters: Vec<Raster>,
}

impl SiteObstacles {
    /// True when there is no site obstacle.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.regions.is_empty() && self.polylines.is_empty() && self.rasters.is_empty()
    }
}

/// Append the discs and simple polygons of every site obstacle to `out` (see the module
/// doc), and to `owners` the number of each one's obstacle: `first` for the first region,
/// then on through the regions, polylines and rasters.
///
/// # Errors
/// [`Error::InvalidInput`] naming `obstacles.regions[i]`, `obstacles.polylines[i]` or
/// `obstacles.rasters[i]` for a malformed one; [`Error::ResourceLimit`] for a raster of
/// more than [`MAX_RASTER_CELLS`] cells.
pub fn lower(
    site: &SiteObstacles,
    out: &mut Vec<Obstacle>,
    owners: &mut Vec<usize>,
    first: usize,
) -> Result<()> {
    let mut id = first;
    let own = |out: &Vec<Obstacle>, owners: &mut Vec<usize>, id: usize| {
        owners.resize(out.len(), id);
    };
    for (i, r) in site.regions.iter().enumerate() {
        lower_region(r, i, out)?;
        own(out, owners, id);
        id += 1;
    }
    for (i, p) in site.polylines.iter().enumerate() {
        lower_polyline(p, i, out)?;
        own(out, owners, id);
        id += 1;
    }
    for (i, r) in site.rasters.iter().enumerate() {
        lower_raster(r, i, out)?;
        own(out, owners, id);
        id += 1;
    }
    Ok(())
}

/// The ring without a closing repeat of its first point and without points repeated in
/// a row (the same ring).
fn clean_ring(ring: &[Point]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(ring.len());
    for &p in ring {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    if out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

fn ring_ok(ring: &[Point], field: &str) -> Result<()> {
    if ring.len() < 3 {
        return Err(Error::invalid(
            field,
            ring.len(),
            "a ring needs >= 3 points",
        ));
    }
    if let Some(v) = ring.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(
            field,
            format!("({}, {})", v.x, v.y),
            "points must be finite",
        ));
    }
    Ok(())
}

fn area(ring: &[Point]) -> f64 {
    Polygon::new(ring.to_vec()).signed_area().abs()
}

/// True when two segments cross at a point inside both, or overlap along a length
/// (collinear): touching at a single point (a vertex on the other, shared ends) is not.
fn crosses(a: &Segment, b: &Segment) -> bool {
    let (d1, d2) = (orient(b.a, b.b, a.a), orient(b.a, b.b, a.b));
    let (d3, d4) = (orient(a.a, a.b, b.a), orient(a.a, a.b, b.b));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    if d1 == 0.0 && d2 == 0.0 {
        // collinear: the overlap along the longer axis
        let along = |p: Point| {
            if (a.b.x - a.a.x).abs() >= (a.b.y - a.a.y).abs() {
                p.x
            } else {
                p.y
            }
        };
        let (a0, a1) = (along(a.a).min(along(a.b)), along(a.a).max(along(a.b)));
        let (b0, b1) = (along(b.a).min(along(b.b)), along(b.a).max(along(b.b)));
        return a1.min(b1) > a0.max(b0);
    }
    false
}

/// True when two edges of the rings cross (see [`crosses`]): any two edges of different
/// rings, or two non-adjacent edges of one ring. Rings may touch at single points (a hole
/// touching the outer ring at a vertex), as in shapely's validity. A sweep over the edges
/// sorted by their lowest x, so only edges whose x ranges overlap are compared.
fn rings_cross(rings: &[&[Point]]) -> bool {
    let mut edges: Vec<(f64, f64, usize, usize, Segment)> = Vec::new();
    for (k, ring) in rings.iter().enumerate() {
        let n = ring.len();
        for i in 0..n {
            let s = Segment::new(ring[i], ring[(i + 1) % n]);
            edges.push((s.a.x.min(s.b.x), s.a.x.max(s.b.x), k, i, s));
        }
    }
    edges.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut active: Vec<usize> = Vec::new();
    for j in 0..edges.len() {
        let (lo, _, kj, ij, sj) = edges[j];
        active.retain(|&a| edges[a].1 >= lo);
        for &a in &active {
            let (_, _, ka, ia, sa) = edges[a];
            if ka == kj {
                let n = rings[ka].len();
                if ia.abs_diff(ij) == 1 || ia.abs_diff(ij) == n - 1 {
                    // neighbours share their vertex; they may only fold back on each other
                    if crosses(&sa, &sj) {
                        return true;
                    }
                    continue;
                }
            }
            if crosses(&sa, &sj) {
                return true;
            }
        }
        active.push(j);
    }
    false
}

/// True when `p` lies inside `poly` and off its boundary.
fn strictly_inside(poly: &Polygon, p: Point) -> bool {
    poly.contains(p) && poly.edges().all(|e| e.dist_point(p) > 0.0)
}

fn lower_region(r: &Region, i: usize, out: &mut Vec<Obstacle>) -> Result<()> {
    let r = &Region {
        outer: clean_ring(&r.outer),
        holes: r.holes.iter().map(|h| clean_ring(h)).collect(),
    };
    let field = format!("obstacles.regions[{i}]");
    ring_ok(&r.outer, &format!("{field}.outer"))?;
    for (h, ring) in r.holes.iter().enumerate() {
        ring_ok(ring, &format!("{field}.holes[{h}]"))?;
    }
    let mut rings: Vec<&[Point]> = vec![&r.outer];
    rings.extend(r.holes.iter().map(Vec::as_slice));
    let vertices: usize = rings.iter().map(|x| x.len()).sum();
    let outer = Polygon::new(r.outer.clone());
    if rings_cross(&rings) || area(&r.outer) <= 0.0 {
        return Err(Error::invalid(
            field,
            format!("{vertices} vertices"),
            "rings cross or have no area: the rings of a polygon with holes meet at most at points",
        ));
    }
    let holes: Vec<Polygon> = r.holes.iter().map(|h| Polygon::new(h.clone())).collect();
    for (h, ring) in r.holes.iter().enumerate() {
        // no two rings cross, so a hole with every vertex in or on the outer ring is inside
        if let Some(v) = ring.iter().find(|&&v| outer.dist_point(v) > 0.0) {
            return Err(Error::invalid(
                format!("{field}.holes[{h}]"),
                format!("({}, {})", v.x, v.y),
                "a hole must lie inside the outer ring",
            ));
        }
        let within = holes
            .iter()
            .enumerate()
            .find(|(g, other)| *g != h && ring.iter().any(|&v| strictly_inside(other, v)));
        if let Some((g, _)) = within {
            return Err(Error::invalid(
                format!("{field}.holes[{h}]"),
                format!("{} points", ring.len()),
                format!("a hole must not lie inside another hole (holes[{g}])"),
            ));
        }
    }
    if r.holes.is_empty() {
        out.push(Obstacle::Polygon(outer));
        return Ok(());
    }
    let mut flat = Vec::with_capacity(2 * vertices);
    let mut starts = Vec::with_capacity(r.holes.len());
    for ring in &rings {
        if !flat.is_empty() {
            starts.push(flat.len() / 2);
        }
        flat.extend(ring.iter().flat_map(|p| [p.x, p.y]));
    }
    let points: Vec<Point> = rings.iter().flat_map(|x| x.iter().copied()).collect();
    let tris = earcutr::earcut(&flat, &starts, 2).map_err(|e| {
        Error::invalid(
            field.clone(),
            format!("{vertices} vertices"),
            format!("cannot be triangulated ({e:?})"),
        )
    })?;
    let expected = area(&r.outer) - r.holes.iter().map(|h| area(h)).sum::<f64>();
    let mut covered = 0.0;
    for t in tris.chunks_exact(3) {
        let tri = vec![points[t[0]], points[t[1]], points[t[2]]];
        let a = area(&tri);
        if a > 0.0 {
            covered += a;
            out.push(Obstacle::Polygon(Polygon::new(tri)));
        }
    }
    // the triangles must cover the region: their areas add up to its area
    if (covered - expected).abs() > 1e-9 * expected.max(f64::MIN_POSITIVE) + 1e-9 {
        return Err(Error::invalid(
            field,
            format!("{vertices} vertices"),
            format!("its triangles cover {covered} mm^2 of {expected}: check the rings"),
        ));
    }
    Ok(())
}

/// Centre, radius, start angle and signed sweep of the arc of `bulge` from `p` to `q`.
fn arc_of(p: Point, q: Point, bulge: f64) -> (Point, f64, f64, f64) {
    let sweep = 4.0 * bulge.atan();
    let d = q - p;
    let chord = d.norm();
    let radius = chord / (2.0 * (sweep / 2.0).sin().abs());
    // the centre lies on the chord's bisector, left of p -> q for a ccw arc under pi
    let h = chord / (2.0 * (sweep / 2.0).tan());
    let m = (p + q) * 0.5;
    let center = Point::new(m.x - h * d.y / chord, m.y + h * d.x / chord);
    let start = (p.y - center.y).atan2(p.x - center.x);
    (center, radius, start, sweep)
}

/// Polygons around the band of half-width `half` along an arc, each spanning at most a
/// quarter turn (so each is simple).
fn arc_band(center: Point, radius: f64, start: f64, sweep: f64, half: f64) -> Vec<Polygon> {
    let outer = (radius + half) * (1.0 + GROW) + GROW;
    let inner = ((radius - half) * (1.0 - GROW) - GROW).max(0.0);
    let pieces = ((sweep.abs() / FRAC_PI_2).ceil() as usize).max(1);
    let mut step_max = 2.0 * (outer / (outer + ARC_TOLERANCE)).acos();
    if step_max.is_nan() || step_max <= 0.0 {
        // a radius so large that the tolerance is below its rounding
        step_max = FRAC_PI_2 / MAX_ARC_SIDES as f64;
    }
    let mut out = Vec::with_capacity(pieces);
    for k in 0..pieces {
        let a0 = start + sweep * k as f64 / pieces as f64;
        let span = sweep / pieces as f64;
        let n = ((span.abs() / step_max).ceil() as usize).clamp(1, MAX_ARC_SIDES);
        let pad = 1e-12_f64.copysign(span); // a sliver past each radial side
        let total = span + 2.0 * pad;
        // corners at outer / cos(step / 2): each side tangent to the outer circle
        let r_out = outer / (total.abs() / n as f64 / 2.0).cos();
        let angle = |s: usize| a0 - pad + total * s as f64 / n as f64;
        let at = |a: f64, r: f64| Point::new(center.x + r * a.cos(), center.y + r * a.sin());
        let mut v: Vec<Point> = (0..=n).map(|s| at(angle(s), r_out)).collect();
        if inner > 0.0 {
            v.extend((0..=n).rev().map(|s| at(angle(s), inner)));
        } else {
            v.push(center);
        }
        out.push(Polygon::new(v));
    }
    out
}

fn lower_polyline(pl: &ThickPolyline, i: usize, out: &mut Vec<Obstacle>) -> Result<()> {
    let field = format!("obstacles.polylines[{i}]");
    let n = pl.points.len();
    let least = if pl.closed { 3 } else { 2 };
    if n < least {
        return Err(Error::invalid(
            field,
            format!("{n} points"),
            format!("needs >= {least} points"),
        ));
    }
    if let Some(v) = pl.points.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(
            field,
            format!("({}, {})", v.x, v.y),
            "points must be finite",
        ));
    }
    if !(pl.width.is_finite() && pl.width >= 0.0) {
        return Err(Error::invalid(
            format!("{field}.width"),
            pl.width,
            "must be finite and >= 0",
        ));
    }
    let segments = if pl.closed { n } else { n - 1 };
    if !pl.bulges.is_empty() && pl.bulges.len() != segments {
        return Err(Error::invalid(
            format!("{field}.bulges"),
            format!("{} values", pl.bulges.len()),
            format!("must be empty or one per segment ({segments})"),
        ));
    }
    if let Some(b) = pl.bulges.iter().find(|b| !b.is_finite()) {
        return Err(Error::invalid(
            format!("{field}.bulges"),
            b,
            "must be finite",
        ));
    }
    let half = pl.width / 2.0;
    out.extend(pl.points.iter().map(|&center| Obstacle::Circle {
        center,
        radius: half,
    }));
    for s in 0..segments {
        let (p, q) = (pl.points[s], pl.points[(s + 1) % n]);
        if p == q {
            continue; // its disc is at the point already
        }
        let bulge = pl.bulges.get(s).copied().unwrap_or(0.0);
        let d = q - p;
        let mut grow = 0.0;
        if bulge != 0.0 {
            let sagitta = bulge.abs() * d.norm() / 2.0; // how far the arc leaves its chord
            if sagitta > ARC_TOLERANCE {
                let (c, r, a, sweep) = arc_of(p, q, bulge);
                out.extend(
                    arc_band(c, r, a, sweep, half)
                        .into_iter()
                        .map(Obstacle::Polygon),
                );
                continue;
            }
            // an arc this flat lies within its sagitta of the chord: the chord's band
            // grown by it (ends included) holds the arc's band
            grow = sagitta;
            let radius = half + grow;
            out.push(Obstacle::Circle { center: p, radius });
            out.push(Obstacle::Circle { center: q, radius });
        }
        let w = (half + grow) * (1.0 + GROW) + GROW;
        let nrm = Point::new(-d.y, d.x) * (w / d.norm());
        out.push(Obstacle::Polygon(Polygon::new(vec![
            p + nrm,
            p - nrm,
            q - nrm,
            q + nrm,
        ])));
    }
    Ok(())
}

/// The occupied cells of a raster as rectangles `(c0, r0, c1, r1)` of half-open cell
/// ranges: the runs of each row, equal runs of consecutive rows joined. They do not
/// overlap and cover the occupied cells exactly.
#[must_use]
pub fn raster_rectangles(
    rows: usize,
    cols: usize,
    bits: &[u8],
) -> Vec<(usize, usize, usize, usize)> {
    let bit = |k: usize| bits[k >> 3] & (0x80 >> (k & 7)) != 0;
    let mut done = Vec::new();
    // the open rectangles: (c0, c1, first row), sorted by c0, extended row by row
    let mut open: Vec<(usize, usize, usize)> = Vec::new();
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for r in 0..=rows {
        runs.clear();
        if r < rows {
            let row = r * cols;
            let mut c = 0;
            while c < cols {
                // skip whole empty bytes quickly
                let k = row + c;
                if k & 7 == 0 && c + 8 <= cols && bits[k >> 3] == 0 {
                    c += 8;
                    continue;
                }
                if bit(k) {
                    let c0 = c;
                    while c < cols && bit(row + c) {
                        c += 1;
                    }
                    runs.push((c0, c));
                } else {
                    c += 1;
                }
            }
        }
        let mut next = Vec::with_capacity(runs.len());
        let (mut a, mut b) = (0, 0);
        while a < open.len() || b < runs.len() {
            let take_open = b == runs.len() || (a < open.len() && open[a].0 <= runs[b].0);
            if take_open && b < runs.len() && open[a].0 == runs[b].0 && open[a].1 == runs[b].1 {
                next.push(open[a]); // the same run one row up: the rectangle grows
                a += 1;
                b += 1;
            } else if take_open {
                let (c0, c1, r0) = open[a];
                done.push((c0, r0, c1, r));
                a += 1;
            } else {
                next.push((runs[b].0, runs[b].1, r));
                b += 1;
            }
        }
        open = next;
    }
    done
}

fn lower_raster(r: &Raster, i: usize, out: &mut Vec<Obstacle>) -> Result<()> {
    let field = format!("obstacles.rasters[{i}]");
    if !(r.origin.is_finite() && r.yaw.is_finite()) {
        return Err(Error::invalid(field, "origin or yaw", "must be finite"));
    }
    if !(r.resolution.is_finite() && r.resolution > 0.0) {
        return Err(Error::invalid(
            format!("{field}.resolution"),
            r.resolution,
            "must be finite and > 0",
        ));
    }
    let cells = r
        .rows
        .checked_mul(r.cols)
        .filter(|&c| c > 0 && c <= MAX_RASTER_CELLS);
    let Some(cells) = cells else {
        return Err(Error::ResourceLimit {
            field: format!("{field}.cells"),
            value: format!("{} x {}", r.rows, r.cols),
            needed: "that many cells".into(),
            limit: format!("1 to {MAX_RASTER_CELLS} cells"),
        });
    };
    if r.bits.len() != cells.div_ceil(8) {
        return Err(Error::invalid(
            format!("{field}.cells"),
            format!("{} bytes", r.bits.len()),
            format!(
                "{} x {} cells need {} bytes",
                r.rows,
                r.cols,
                cells.div_ceil(8)
            ),
        ));
    }
    let (c, s) = (r.yaw.cos(), r.yaw.sin());
    let place = |u: usize, v: usize| {
        let (u, v) = (u as f64 * r.resolution, v as f64 * r.resolution);
        if r.yaw == 0.0 {
            Point::new(r.origin.x + u, r.origin.y + v)
        } else {
            Point::new(r.origin.x + u * c - v * s, r.origin.y + u * s + v * c)
        }
    };
    for (c0, r0, c1, r1) in raster_rectangles(r.rows, r.cols, &r.bits) {
        out.push(Obstacle::Polygon(Polygon::new(vec![
            place(c0, r0),
            place(c1, r0),
            place(c1, r1),
            place(c0, r1),
        ])));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lower_all(site: &SiteObstacles, out: &mut Vec<Obstacle>) -> Result<()> {
        lower(site, out, &mut Vec::new(), 0)
    }

    fn pack(cells: &[bool]) -> Vec<u8> {
        let mut out = vec![0u8; cells.len().div_ceil(8)];
        for (k, &b) in cells.iter().enumerate() {
            if b {
                out[k >> 3] |= 0x80 >> (k & 7);
            }
        }
        out
    }

    #[test]
    fn raster_rectangles_cover_the_cells_exactly() {
        // pseudo-random masks, with wide and narrow shapes
        let mut seed = 7u64;
        for (rows, cols) in [(1, 1), (1, 17), (9, 1), (13, 29), (40, 64)] {
            for density in [0.0, 0.2, 0.7, 1.0] {
                let cells: Vec<bool> = (0..rows * cols)
                    .map(|_| {
                        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                        ((seed >> 33) as f64 / (1u64 << 31) as f64) < density
                    })
                    .collect();
                let rects = raster_rectangles(rows, cols, &pack(&cells));
                let mut seen = vec![0u8; rows * cols];
                for (c0, r0, c1, r1) in rects {
                    for r in r0..r1 {
                        for c in c0..c1 {
                            seen[r * cols + c] += 1;
                        }
                    }
                }
                for k in 0..rows * cols {
                    assert_eq!(seen[k], u8::from(cells[k]), "{rows}x{cols} cell {k}");
                }
            }
        }
    }

    #[test]
    fn arcs_run_from_p_to_q() {
        for (p, q, b) in [
            (Point::new(0.0, 0.0), Point::new(2.0, 0.0), 1.0),
            (Point::new(0.0, 0.0), Point::new(2.0, 0.0), -0.3),
            (Point::new(5.0, -1.0), Point::new(-3.0, 4.0), 2.5),
        ] {
            let (c, r, a, sweep) = arc_of(p, q, b);
            let end = Point::new(c.x + r * (a + sweep).cos(), c.y + r * (a + sweep).sin());
            assert!(p.dist(c) - r < 1e-9 && end.dist(q) < 1e-9);
        }
    }

    #[test]
    fn bad_site_obstacles_are_named() {
        let mut out = Vec::new();
        let sq = |x: f64, y: f64, s: f64| {
            vec![
                Point::new(x, y),
                Point::new(x + s, y),
                Point::new(x + s, y + s),
                Point::new(x, y + s),
            ]
        };
        let crossing = Region {
            outer: sq(0.0, 0.0, 10.0),
            holes: vec![sq(5.0, 5.0, 10.0)],
        };
        let e = lower_all(
            &SiteObstacles {
                regions: vec![crossing],
                ..Default::default()
            },
            &mut out,
        );
        assert!(
            matches!(e, Err(Error::InvalidInput { field, .. }) if field == "obstacles.regions[0]")
        );
        let outside = Region {
            outer: sq(0.0, 0.0, 10.0),
            holes: vec![sq(20.0, 0.0, 1.0)],
        };
        let e = lower_all(
            &SiteObstacles {
                regions: vec![outside],
                ..Default::default()
            },
            &mut out,
        );
        assert!(
            matches!(e, Err(Error::InvalidInput { field, .. }) if field == "obstacles.regions[0].holes[0]")
        );
        let r = Raster {
            origin: Point::new(0.0, 0.0),
            resolution: 1.0,
            yaw: 0.0,
            rows: 4,
            cols: 4,
            bits: vec![0],
        };
        let e = lower_all(
            &SiteObstacles {
                rasters: vec![r],
                ..Default::default()
            },
            &mut out,
        );
        assert!(
            matches!(e, Err(Error::InvalidInput { field, .. }) if field == "obstacles.rasters[0].cells")
        );
        let huge = Raster {
            origin: Point::new(0.0, 0.0),
            resolution: 1.0,
            yaw: 0.0,
            rows: usize::MAX,
            cols: 3,
            bits: vec![],
        };
        let e = lower_all(
            &SiteObstacles {
                rasters: vec![huge],
                ..Default::default()
            },
            &mut out,
        );
        assert!(matches!(e, Err(Error::ResourceLimit { .. })));
        assert!(out.is_empty());
    }

    #[test]
    fn a_region_becomes_triangles_of_its_own_vertices() {
        let outer = vec![
            Point::new(0.0, 0.0),
            Point::new(9.0, 0.0),
            Point::new(9.0, 6.0),
            Point::new(0.0, 6.0),
        ];
        let hole = vec![
            Point::new(2.0, 2.0),
            Point::new(4.0, 2.0),
            Point::new(3.0, 4.0),
        ];
        let mut out = Vec::new();
        lower_region(
            &Region {
                outer: outer.clone(),
                holes: vec![hole.clone()],
            },
            0,
            &mut out,
        )
        .unwrap();
        let mut total = 0.0;
        for o in &out {
            let Obstacle::Polygon(t) = o else {
                panic!("a disc")
            };
            assert_eq!(t.vertices.len(), 3);
            assert!(t
                .vertices
                .iter()
                .all(|v| outer.contains(v) || hole.contains(v)));
            total += t.signed_area().abs();
        }
        assert!((total - (54.0 - 2.0)).abs() < 1e-12);
    }
}
