//! The environment: workspace, obstacles inflated by the clearance, a spatial index,
//! and the exact clearance queries every planner asks. Collision checking lives here
//! and nowhere else.

mod blocked;
mod index;
pub mod kinds;

pub use blocked::{BlockedRaster, BLOCK_MARGIN, MAX_CELLS};

use crate::error::{Error, Result};
use crate::geometry::{Arc, Point, Polygon, Segment};
use index::SpatialHash;
use std::sync::atomic::{AtomicU64, Ordering};

/// Slack (mm) when comparing a distance with the clearance, so that a path that
/// runs exactly at the clearance (a tangent path) counts as clear.
pub const CLEARANCE_EPS: f64 = 1e-9;

/// The least room (mm) by which [`Environment::segment_clear_with_margin`] proves a
/// segment clear: the screen's band half-width at a zero reach (see `index::Screen`).
pub const MARGIN_CLEAR: f64 = 1e-7;

/// True when a point at distance `d` from an obstacle region keeps the clearance `c`:
/// `d >= c` up to [`CLEARANCE_EPS`], and never inside or touching the region itself
/// (so a zero clearance still forbids entering an obstacle). Every clearance decision
/// of the crate goes through this function.
#[must_use]
pub fn keeps_clearance(d: f64, c: f64) -> bool {
    d >= c - CLEARANCE_EPS && d > 0.0
}

/// An obstacle. Obstacles never move within one plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// A disc; radius 0 is the paper's point obstacle.
    Circle {
        /// Centre (mm).
        center: Point,
        /// Radius (mm), `>= 0`.
        radius: f64,
    },
    /// A simple polygon (its interior is blocked).
    Polygon(Polygon),
}

impl Obstacle {
    /// Distance from `p` to the obstacle's region (0 inside).
    #[must_use]
    pub fn dist_point(&self, p: Point) -> f64 {
        match self {
            Self::Circle { center, radius } => (p.dist(*center) - radius).max(0.0),
            Self::Polygon(poly) => poly.dist_point(p),
        }
    }

    /// Distance from a segment to the obstacle's region (0 when they meet).
    #[must_use]
    pub fn dist_segment(&self, s: &Segment) -> f64 {
        match self {
            Self::Circle { center, radius } => (s.dist_point(*center) - radius).max(0.0),
            Self::Polygon(poly) => poly.dist_segment(s),
        }
    }

    /// Distance from an arc to the obstacle's region (0 when they meet).
    #[must_use]
    pub fn dist_arc(&self, a: &Arc) -> f64 {
        match self {
            Self::Circle { center, radius } => (a.dist_point(*center) - radius).max(0.0),
            Self::Polygon(poly) => poly.dist_arc(a),
        }
    }

    /// Bounding box of the obstacle region.
    #[must_use]
    pub fn bbox(&self) -> (Point, Point) {
        match self {
            Self::Circle { center, radius } => (
                Point::new(center.x - radius, center.y - radius),
                Point::new(center.x + radius, center.y + radius),
            ),
            Self::Polygon(poly) => poly.bbox(),
        }
    }

    fn validate(&self, i: usize) -> Result<()> {
        match self {
            Self::Circle { center, radius } => {
                if !center.is_finite() {
                    return Err(Error::invalid(
                        format!("obstacles.circles[{i}]"),
                        format!("({}, {})", center.x, center.y),
                        "centre must be finite",
                    ));
                }
                if !(radius.is_finite() && *radius >= 0.0) {
                    return Err(Error::invalid(
                        format!("obstacles.circles[{i}].radius"),
                        radius,
                        "radius must be finite and >= 0",
                    ));
                }
            }
            Self::Polygon(poly) => {
                let field = format!("obstacles.polygons[{i}]");
                if poly.vertices.len() < 3 {
                    return Err(Error::invalid(
                        field,
                        poly.vertices.len(),
                        "a polygon needs at least 3 vertices",
                    ));
                }
                if let Some(v) = poly.vertices.iter().find(|v| !v.is_finite()) {
                    return Err(Error::invalid(
                        field,
                        format!("({}, {})", v.x, v.y),
                        "vertices must be finite",
                    ));
                }
                if !poly.is_simple() {
                    return Err(Error::invalid(
                        field,
                        format!("{} vertices", poly.vertices.len()),
                        "polygon is not simple (edges cross or area is 0)",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The immutable planning environment.
#[derive(Clone, Debug)]
pub struct Environment {
    id: u64,
    width: f64,
    height: f64,
    clearance: f64,
    obstacles: Vec<Obstacle>,
    index: SpatialHash,
    /// The number, in what the user gave, of each obstacle's owner (empty: each its own).
    owners: Vec<usize>,
    /// How many of the obstacles are circles (each kind is numbered on its own).
    circles: usize,
}

/// Index of the obstacle nearest to a point and the distance to its region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Index of the obstacle in the order given.
    pub index: usize,
    /// Distance from the point to the obstacle region (mm).
    pub distance: f64,
}

/// A new environment identity (see [`Environment::id`]).
fn next_id() -> u64 {
    static NEXT_ID: AtomicU64 = AtomicU64::new(1);
    NEXT_ID.fetch_add(1, Ordering::Relaxed)
}

impl Environment {
    /// Build an environment: workspace `[0, width] x [0, height]`, the least allowed
    /// distance `clearance` from the toolpath to any obstacle, and the obstacles.
    ///
    /// ```
    /// use beadpath_core::env::{Environment, Obstacle};
    /// use beadpath_core::geometry::Point;
    /// let env = Environment::new(100.0, 100.0, 5.0, vec![
    ///     Obstacle::Circle { center: Point::new(50.0, 50.0), radius: 10.0 },
    /// ]).unwrap();
    /// assert!(!env.point_clear(Point::new(50.0, 64.0)));
    /// assert!(env.point_clear(Point::new(50.0, 65.0)));
    /// assert!(env.segment_clear(Point::new(0.0, 80.0), Point::new(100.0, 80.0)));
    /// assert!(!env.segment_clear(Point::new(0.0, 50.0), Point::new(100.0, 50.0)));
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the field for a non-finite or non-positive
    /// workspace, a negative clearance, or a malformed obstacle.
    pub fn new(width: f64, height: f64, clearance: f64, obstacles: Vec<Obstacle>) -> Result<Self> {
        if !(width.is_finite() && width > 0.0) {
            return Err(Error::invalid(
                "workspace.width",
                width,
                "must be finite and > 0",
            ));
        }
        if !(height.is_finite() && height > 0.0) {
            return Err(Error::invalid(
                "workspace.height",
                height,
                "must be finite and > 0",
            ));
        }
        if !(clearance.is_finite() && clearance >= 0.0) {
            return Err(Error::invalid(
                "clearance",
                clearance,
                "must be finite and >= 0",
            ));
        }
        // each kind is numbered on its own, as in the scene (`circles[i]`, `polygons[j]`)
        let (mut circles, mut polygons) = (0, 0);
        for o in &obstacles {
            let counter = match o {
                Obstacle::Circle { .. } => &mut circles,
                Obstacle::Polygon(_) => &mut polygons,
            };
            o.validate(*counter)?;
            *counter += 1;
        }
        let index = SpatialHash::build(width, height, clearance, CLEARANCE_EPS, &obstacles);
        Ok(Self {
            id: next_id(),
            width,
            height,
            clearance,
            obstacles,
            index,
            owners: Vec::new(),
            circles,
        })
    }

    /// An environment of `obstacles` and the site obstacles `site` (regions, thick
    /// polylines, rasters), each lowered to the discs and simple polygons of
    /// [`kinds::lower`] and appended after `obstacles`.
    ///
    /// # Errors
    /// As [`Environment::new`], and [`kinds::lower`]'s for a malformed site obstacle.
    pub fn with_site(
        width: f64,
        height: f64,
        clearance: f64,
        mut obstacles: Vec<Obstacle>,
        site: &kinds::SiteObstacles,
    ) -> Result<Self> {
        let given = obstacles.len();
        let mut owners: Vec<usize> = (0..given).collect();
        kinds::lower(site, &mut obstacles, &mut owners, given)?;
        let mut env = Self::new(width, height, clearance, obstacles)?;
        if !site.is_empty() {
            env.owners = owners;
        }
        Ok(env)
    }

    /// Add `obstacle` after the others: the environment is then the one
    /// [`Environment::new`] would make of the longer list (the same answers to every
    /// query), with a new [`Environment::id`], at the cost of one insertion into the
    /// index instead of a new index (its cells keep their size). For a site that
    /// changes as obstacles appear ([`crate::site::Site::insert`]).
    ///
    /// ```
    /// use beadpath_core::env::{Environment, Obstacle};
    /// use beadpath_core::geometry::Point;
    /// let mut env = Environment::new(100.0, 100.0, 5.0, vec![]).unwrap();
    /// let before = env.id();
    /// env.push(Obstacle::Circle { center: Point::new(50.0, 50.0), radius: 10.0 }).unwrap();
    /// assert!(!env.point_clear(Point::new(50.0, 64.0)) && env.id() != before);
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the obstacle (`obstacles.circles[i]`, numbered
    /// among those of its kind) when it is malformed; the environment is unchanged.
    pub fn push(&mut self, obstacle: Obstacle) -> Result<()> {
        let circle = matches!(obstacle, Obstacle::Circle { .. });
        let same_kind = if circle {
            self.circles
        } else {
            self.obstacles.len() - self.circles
        };
        obstacle.validate(same_kind)?;
        let index = u32::try_from(self.obstacles.len())
            .map_err(|_| Error::invalid("obstacles", self.obstacles.len(), "too many obstacles"))?;
        self.index
            .insert(index, &obstacle, self.clearance, CLEARANCE_EPS);
        if !self.owners.is_empty() {
            self.owners
                .push(self.owners.iter().max().map_or(0, |m| m + 1));
        }
        self.obstacles.push(obstacle);
        self.circles += usize::from(circle);
        self.id = next_id();
        Ok(())
    }

    /// Take obstacle `index` away, in place, under a new [`Environment::id`]: the later
    /// obstacles move down by one, the index keeps its cells (the same answers as an
    /// environment built without it), and each obstacle becomes its own owner again
    /// (as [`Environment::new`] makes them). The obstacle taken away.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming `index` when there is no such obstacle; the
    /// environment is unchanged.
    pub fn remove(&mut self, index: usize) -> Result<Obstacle> {
        if index >= self.obstacles.len() {
            return Err(Error::invalid(
                "obstacle index",
                index,
                "no obstacle has this index",
            ));
        }
        // `push` keeps the count below u32::MAX, so the index fits
        self.index.remove(index as u32);
        let gone = self.obstacles.remove(index);
        self.circles -= usize::from(matches!(gone, Obstacle::Circle { .. }));
        self.owners.clear();
        self.id = next_id();
        Ok(gone)
    }

    /// The same obstacles (and owners) with another `clearance`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming `clearance` when it is not finite and >= 0.
    pub fn with_clearance(&self, clearance: f64) -> Result<Self> {
        let mut env = Self::new(self.width, self.height, clearance, self.obstacles.clone())?;
        env.owners.clone_from(&self.owners);
        Ok(env)
    }

    /// The number of obstacle `index`'s owner among the obstacles as given: itself for a
    /// circle or polygon; for a piece of a site obstacle, that obstacle's number counting
    /// the circles, the polygons, then the regions, polylines and rasters (the ids of
    /// `beadpath scene info`).
    #[must_use]
    pub fn owner(&self, index: usize) -> usize {
        self.owners.get(index).copied().unwrap_or(index)
    }

    /// The identity of this environment's contents: every [`Environment::new`] and
    /// every [`Environment::push`] and [`Environment::remove`] makes a new one and a clone keeps it. Planners key
    /// what they keep across calls on it (the contents never change under one id; see
    /// [`crate::site::Site`]).
    #[must_use]
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Workspace width (mm).
    #[must_use]
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Workspace height (mm).
    #[must_use]
    pub fn height(&self) -> f64 {
        self.height
    }

    /// The clearance (mm).
    #[must_use]
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// The obstacles, in the order given.
    #[must_use]
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// True when `p` lies in the closed workspace rectangle.
    #[must_use]
    pub fn in_workspace(&self, p: Point) -> bool {
        p.x >= 0.0 && p.y >= 0.0 && p.x <= self.width && p.y <= self.height
    }

    fn far_enough(&self, d: f64) -> bool {
        keeps_clearance(d, self.clearance)
    }

    /// True when `p` is inside the workspace and at least the clearance from every obstacle.
    #[must_use]
    pub fn point_clear(&self, p: Point) -> bool {
        if !self.in_workspace(p) {
            return false;
        }
        self.index
            .cell_items(self.index.cell_of(p))
            .iter()
            .all(|&i| self.far_enough(self.obstacles[i as usize].dist_point(p)))
    }

    /// True when every point of the segment `a`-`b` is clear (exact).
    ///
    /// Each obstacle near the segment is first screened by the squared distance from
    /// its centre to the segment (circles); only when that lies within about 1e-7 mm
    /// of the clearance, and for polygons, is the exact distance taken. The answer is
    /// always the exact test's: `keeps_clearance(distance, clearance)` for every
    /// obstacle. A short segment (its bounding box within 2 x 2 cells of the index)
    /// tests the obstacles of those cells; a longer one walks the cells it crosses.
    #[must_use]
    pub fn segment_clear(&self, a: Point, b: Point) -> bool {
        if !(self.in_workspace(a) && self.in_workspace(b)) {
            return false;
        }
        let s = Segment::new(a, b);
        let d = b - a;
        let l2 = d.norm2();
        let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
        let lo = Point::new(a.x.min(b.x), a.y.min(b.y));
        let hi = Point::new(a.x.max(b.x), a.y.max(b.y));
        let (i0, i1, j0, j1) = self.index.cell_range_padded(lo, hi);
        if i1 - i0 <= 1 && j1 - j0 <= 1 {
            let nx = self.index.columns();
            for j in j0..=j1 {
                let (k0, _) = self.index.cell_entries(j * nx + i0);
                let (_, k1) = self.index.cell_entries(j * nx + i1);
                if !self.entries_clear(&s, d, inv, k0, k1) {
                    return false;
                }
            }
            return true;
        }
        let mut ok = true;
        self.index.for_cell_ids_on_segment(a, b, |k| {
            let (k0, k1) = self.index.cell_entries(k);
            ok = self.entries_clear(&s, d, inv, k0, k1);
            ok
        });
        ok
    }

    /// True when the segment `a`-`b` keeps the clearance with room to spare: both ends
    /// in the workspace and every obstacle near it decided clear by the squared-distance
    /// screen of [`Environment::segment_clear`] alone, that is, farther than the clearance
    /// by more than [`MARGIN_CLEAR`] (no polygon near, none in the screen's band). Then
    /// every segment with its ends in the workspace and within [`MARGIN_CLEAR`] / 100 of
    /// this one (a piece of it, in particular) is clear by the exact test. `false` says
    /// only that the screen could not decide.
    #[must_use]
    pub fn segment_clear_with_margin(&self, a: Point, b: Point) -> bool {
        if !(self.in_workspace(a) && self.in_workspace(b)) {
            return false;
        }
        let d = b - a;
        let l2 = d.norm2();
        let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
        let screened = |k0: usize, k1: usize| {
            (k0..k1).all(|k| {
                let (_, sc) = self.index.entry(k);
                let t = ((sc.center - a).dot(d) * inv).clamp(0.0, 1.0);
                // false for NaN (a polygon) too
                (a + d * t).dist_sq(sc.center) > sc.clear2
            })
        };
        let lo = Point::new(a.x.min(b.x), a.y.min(b.y));
        let hi = Point::new(a.x.max(b.x), a.y.max(b.y));
        let (i0, i1, j0, j1) = self.index.cell_range_padded(lo, hi);
        if i1 - i0 <= 1 && j1 - j0 <= 1 {
            let nx = self.index.columns();
            return (j0..=j1).all(|j| {
                let (k0, _) = self.index.cell_entries(j * nx + i0);
                let (_, k1) = self.index.cell_entries(j * nx + i1);
                screened(k0, k1)
            });
        }
        let mut ok = true;
        self.index.for_cell_ids_on_segment(a, b, |k| {
            let (k0, k1) = self.index.cell_entries(k);
            ok = screened(k0, k1);
            ok
        });
        ok
    }

    /// True when the segment `s` (direction `d = s.b - s.a`, `inv = 1 / |d|^2` or 0 for
    /// a point) keeps the clearance from the obstacles of index entries `k0..k1`.
    #[inline]
    fn entries_clear(&self, s: &Segment, d: Point, inv: f64, k0: usize, k1: usize) -> bool {
        for k in k0..k1 {
            let (i, sc) = self.index.entry(k);
            // squared distance from the centre to the segment (the same closest point
            // as `Segment::dist_point`, up to rounding far below the screen's band)
            let t = ((sc.center - s.a).dot(d) * inv).clamp(0.0, 1.0);
            let d2 = (s.a + d * t).dist_sq(sc.center);
            if d2 > sc.clear2 {
                continue;
            }
            if d2 < sc.blocked2 {
                return false;
            }
            // in the band, or a polygon (NaN screen): the exact test
            if !self.far_enough(self.obstacles[i as usize].dist_segment(s)) {
                return false;
            }
        }
        true
    }

    /// True when every point of the arc is clear (exact).
    #[must_use]
    pub fn arc_clear(&self, arc: &Arc) -> bool {
        let (lo, hi) = arc_bbox(arc);
        if !(self.in_workspace(lo) && self.in_workspace(hi)) {
            return false;
        }
        let mut ok = true;
        self.index.for_cells_in_box(lo, hi, |items| {
            for &i in items {
                if !self.far_enough(self.obstacles[i as usize].dist_arc(arc)) {
                    ok = false;
                    return false;
                }
            }
            true
        });
        ok
    }

    /// The obstacle nearest to `p` and its distance, or `None` without obstacles.
    #[must_use]
    pub fn nearest_obstacle(&self, p: Point) -> Option<Nearest> {
        self.nearest_by(p, p, f64::INFINITY, |o| o.dist_point(p))
    }

    /// Distance from `p` to the nearest obstacle region (infinite without obstacles).
    #[must_use]
    pub fn point_distance(&self, p: Point) -> f64 {
        self.nearest_obstacle(p)
            .map_or(f64::INFINITY, |n| n.distance)
    }

    /// Distance from the segment to the nearest obstacle region.
    #[must_use]
    pub fn segment_distance(&self, a: Point, b: Point) -> f64 {
        self.segment_distance_capped(a, b, f64::INFINITY)
    }

    /// `min(cap, distance from the segment to the nearest obstacle region)`: searches
    /// only within `cap` of the segment, so a path's least clearance costs what its
    /// neighbourhood holds (pass the least distance found so far as `cap`).
    #[must_use]
    pub fn segment_distance_capped(&self, a: Point, b: Point, cap: f64) -> f64 {
        let s = Segment::new(a, b);
        let lo = Point::new(a.x.min(b.x), a.y.min(b.y));
        let hi = Point::new(a.x.max(b.x), a.y.max(b.y));
        self.nearest_by(lo, hi, cap, |o| o.dist_segment(&s))
            .map_or(cap, |n| n.distance.min(cap))
    }

    /// Distance from the arc to the nearest obstacle region.
    #[must_use]
    pub fn arc_distance(&self, arc: &Arc) -> f64 {
        self.arc_distance_capped(arc, f64::INFINITY)
    }

    /// `min(cap, distance from the arc to the nearest obstacle region)`, searching only
    /// within `cap` (see [`Environment::segment_distance_capped`]).
    #[must_use]
    pub fn arc_distance_capped(&self, arc: &Arc, cap: f64) -> f64 {
        let (lo, hi) = arc_bbox(arc);
        self.nearest_by(lo, hi, cap, |o| o.dist_arc(arc))
            .map_or(cap, |n| n.distance.min(cap))
    }

    /// Nearest obstacle to a shape with bounding box `lo..hi`, searching the index in
    /// growing boxes; `dist` is the exact distance from the shape to one obstacle.
    /// `None` when there are no obstacles or none lies within `cap` (infinite: no cap).
    fn nearest_by(
        &self,
        lo: Point,
        hi: Point,
        cap: f64,
        dist: impl Fn(&Obstacle) -> f64,
    ) -> Option<Nearest> {
        if self.obstacles.is_empty() || cap.is_nan() || cap < 0.0 {
            return None;
        }
        let mut r = self.index.cell_size().min(cap);
        let span = self.width.max(self.height);
        loop {
            if r > 2.0 * span + (hi.x - lo.x).max(hi.y - lo.y) {
                break;
            }
            let mut best: Option<Nearest> = None;
            self.index.for_cells_in_box(
                Point::new(lo.x - r, lo.y - r),
                Point::new(hi.x + r, hi.y + r),
                |items| {
                    for &i in items {
                        let d = dist(&self.obstacles[i as usize]);
                        if best.is_none_or(|b| {
                            d < b.distance || (d == b.distance && (i as usize) < b.index)
                        }) {
                            best = Some(Nearest {
                                index: i as usize,
                                distance: d,
                            });
                        }
                    }
                    true
                },
            );
            // Obstacles outside the workspace are clamped into border cells, so only a
            // hit within `r` is proven to be the nearest.
            if let Some(b) = best {
                if b.distance <= r {
                    return Some(b);
                }
            }
            if r >= cap {
                return None; // nothing within the cap
            }
            r = (r * 4.0).min(cap);
        }
        self.obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| Nearest {
                index: i,
                distance: dist(o),
            })
            .min_by(|a, b| {
                a.distance
                    .total_cmp(&b.distance)
                    .then(a.index.cmp(&b.index))
            })
    }
}

/// Bounding box of an arc: its end points and every axis extreme it sweeps over.
#[must_use]
pub fn arc_bbox(arc: &Arc) -> (Point, Point) {
    let mut pts = vec![arc.start(), arc.end()];
    for k in 0..4 {
        let th = f64::from(k) * std::f64::consts::FRAC_PI_2;
        if arc.contains_angle(th) {
            pts.push(arc.center + Point::from_angle(th) * arc.radius);
        }
    }
    let mut lo = pts[0];
    let mut hi = pts[0];
    for p in &pts {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// `segment_clear` by definition: both ends in the workspace and the exact test
    /// against every obstacle, no index, no screen.
    fn reference_clear(env: &Environment, a: Point, b: Point) -> bool {
        let s = Segment::new(a, b);
        env.in_workspace(a)
            && env.in_workspace(b)
            && env
                .obstacles()
                .iter()
                .all(|o| keeps_clearance(o.dist_segment(&s), env.clearance()))
    }

    fn scene() -> impl Strategy<Value = Vec<Obstacle>> {
        let circle = (
            0.0..200.0f64,
            0.0..200.0f64,
            prop_oneof![Just(0.0), 0.0..12.0f64],
        )
            .prop_map(|(x, y, r)| Obstacle::Circle {
                center: Point::new(x, y),
                radius: r,
            });
        let square = (0.0..180.0f64, 0.0..180.0f64, 2.0..25.0f64).prop_map(|(x, y, s)| {
            Obstacle::Polygon(Polygon::new(vec![
                Point::new(x, y),
                Point::new(x + s, y),
                Point::new(x + s, y + s * 0.6),
                Point::new(x, y + s),
            ]))
        });
        (
            prop::collection::vec(circle, 0..60),
            prop::collection::vec(square, 0..3),
        )
            .prop_map(|(mut c, s)| {
                c.extend(s);
                c
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Short and long segments, anywhere (also partly outside the workspace).
        #[test]
        fn segment_clear_is_the_exact_test(
            obs in scene(),
            c in prop_oneof![Just(0.0), 0.0..25.0f64],
            a in (-5.0..205.0f64, -5.0..205.0f64),
            v in (-1.0..1.0f64, -1.0..1.0f64),
            len in prop_oneof![0.0..3.0f64, 0.0..25.0f64, 0.0..250.0f64],
        ) {
            let env = Environment::new(200.0, 200.0, c, obs).unwrap();
            let a = Point::new(a.0, a.1);
            let b = a + Point::new(v.0, v.1) * len;
            prop_assert_eq!(env.segment_clear(a, b), reference_clear(&env, a, b));
        }

        /// Segments that pass a circle at the clearance, give or take the slack of the
        /// exact test and the screen's band: the screen never decides there.
        #[test]
        fn grazing_segments_get_the_exact_answer(
            obs in scene(),
            pick in any::<prop::sample::Index>(),
            c in prop_oneof![Just(0.0), 0.0..25.0f64],
            theta in 0.0..std::f64::consts::TAU,
            delta in prop_oneof![
                Just(0.0),
                Just(CLEARANCE_EPS),
                Just(-CLEARANCE_EPS),
                -1e-8..1e-8f64,
                -1e-6..1e-6f64,
            ],
            before in 0.0..30.0f64,
            after in 0.0..30.0f64,
        ) {
            let circles: Vec<(Point, f64)> = obs
                .iter()
                .filter_map(|o| match o {
                    Obstacle::Circle { center, radius } => Some((*center, *radius)),
                    Obstacle::Polygon(_) => None,
                })
                .collect();
            prop_assume!(!circles.is_empty());
            let (o, r) = circles[pick.index(circles.len())];
            let u = Point::from_angle(theta);
            let n = Point::new(-u.y, u.x);
            let foot = o + n * (r + c + delta);
            let (a, b) = (foot - u * before, foot + u * after);
            let env = Environment::new(200.0, 200.0, c, obs).unwrap();
            prop_assert_eq!(env.segment_clear(a, b), reference_clear(&env, a, b));
            prop_assert_eq!(env.segment_clear(b, a), reference_clear(&env, b, a));
        }

        /// An environment grown by `push` answers every query as the one built with
        /// all the obstacles at once: points, segments (short, long, grazing the new
        /// obstacle), arcs and distances; and a malformed pushed obstacle is refused by
        /// name with the environment unchanged.
        #[test]
        fn pushed_obstacles_answer_as_a_fresh_build(
            obs in scene(),
            more in scene(),
            c in prop_oneof![Just(0.0), 0.0..25.0f64],
            queries in prop::collection::vec(
                ((-5.0..205.0f64, -5.0..205.0f64), (-1.0..1.0f64, -1.0..1.0f64), 0.0..120.0f64),
                24,
            ),
        ) {
            let mut grown = Environment::new(200.0, 200.0, c, obs.clone()).unwrap();
            let obs_len = obs.len();
            let mut all = obs;
            for o in more.into_iter().take(12) {
                let id = grown.id();
                grown.push(o.clone()).unwrap();
                prop_assert_ne!(id, grown.id());
                all.push(o);
            }
            let fresh = Environment::new(200.0, 200.0, c, all).unwrap();
            prop_assert_eq!(grown.obstacles(), fresh.obstacles());
            let last = fresh.obstacles().last().cloned();
            for ((ax, ay), (vx, vy), len) in queries {
                let a = Point::new(ax, ay);
                let b = a + Point::new(vx, vy) * len;
                prop_assert_eq!(grown.point_clear(a), fresh.point_clear(a));
                prop_assert_eq!(grown.segment_clear(a, b), fresh.segment_clear(a, b));
                prop_assert_eq!(grown.segment_clear(a, b), reference_clear(&fresh, a, b));
                // the margin test may leave undecided what its cells do not screen: sound
                prop_assert!(!grown.segment_clear_with_margin(a, b) || reference_clear(&fresh, a, b));
                prop_assert_eq!(grown.point_distance(a), fresh.point_distance(a));
                let arc = Arc::new(a, 5.0 + len * 0.2, vx * 3.0, vy * 6.0);
                prop_assert_eq!(grown.arc_clear(&arc), fresh.arc_clear(&arc));
                // a segment that grazes the last obstacle pushed
                if let Some(o) = &last {
                    let (lo, hi) = o.bbox();
                    let mid = (lo + hi) * 0.5;
                    let p = Point::new(mid.x + vx * 40.0, hi.y + c);
                    let q = Point::new(mid.x - vx * 40.0, hi.y + c);
                    prop_assert_eq!(grown.segment_clear(p, q), fresh.segment_clear(p, q));
                }
            }
            // then taken away again one by one, from anywhere: as a fresh build of the rest
            let mut shrunk = grown.clone();
            let mut rest = fresh.obstacles().to_vec();
            let mut k = 7usize;
            while rest.len() > obs_len / 2 {
                k = (k * 31 + 3) % rest.len();
                let id = shrunk.id();
                prop_assert_eq!(shrunk.remove(k).unwrap(), rest.remove(k));
                prop_assert_ne!(id, shrunk.id());
            }
            prop_assert!(shrunk.remove(rest.len()).is_err());
            let kept = Environment::new(200.0, 200.0, c, rest).unwrap();
            prop_assert_eq!(shrunk.obstacles(), kept.obstacles());
            for o in fresh.obstacles().iter().take(8) {
                let (lo, hi) = o.bbox();
                for p in [lo, hi, (lo + hi) * 0.5, Point::new(lo.x - c, hi.y + c)] {
                    let q = p + Point::new(13.0, -7.0);
                    prop_assert_eq!(shrunk.point_clear(p), kept.point_clear(p));
                    prop_assert_eq!(shrunk.segment_clear(p, q), kept.segment_clear(p, q));
                    prop_assert_eq!(shrunk.segment_clear(p, q), reference_clear(&kept, p, q));
                    prop_assert_eq!(shrunk.point_distance(p), kept.point_distance(p));
                    prop_assert_eq!(shrunk.nearest_obstacle(p), kept.nearest_obstacle(p));
                }
            }
            let bad = Obstacle::Circle { center: Point::new(f64::NAN, 1.0), radius: 1.0 };
            let n = grown.obstacles().len();
            let err = grown.push(bad).unwrap_err().to_string();
            prop_assert!(err.contains("obstacles.circles["), "{}", err);
            prop_assert_eq!(grown.obstacles().len(), n);
        }
    }
}
