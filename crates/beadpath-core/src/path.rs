//! Toolpaths: sequences of straight segments and circular arcs, with resampling.

use crate::geometry::{Arc, Point, Segment};

/// One piece of a toolpath.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Element {
    /// A straight segment.
    Line(Segment),
    /// A circular arc.
    Arc(Arc),
}

impl Element {
    /// Start point.
    #[must_use]
    pub fn start(&self) -> Point {
        match self {
            Self::Line(s) => s.a,
            Self::Arc(a) => a.start(),
        }
    }

    /// End point.
    #[must_use]
    pub fn end(&self) -> Point {
        match self {
            Self::Line(s) => s.b,
            Self::Arc(a) => a.end(),
        }
    }

    /// Exact length.
    #[must_use]
    pub fn length(&self) -> f64 {
        match self {
            Self::Line(s) => s.length(),
            Self::Arc(a) => a.length(),
        }
    }

    /// Heading (radians) at the start, or `None` for a zero-length line.
    #[must_use]
    pub fn start_heading(&self) -> Option<f64> {
        match self {
            Self::Line(s) => (s.length() > 0.0).then(|| (s.b - s.a).angle()),
            Self::Arc(a) => Some(a.start_angle + a.sweep.signum() * std::f64::consts::FRAC_PI_2),
        }
    }

    /// Heading (radians) at the end, or `None` for a zero-length line.
    #[must_use]
    pub fn end_heading(&self) -> Option<f64> {
        match self {
            Self::Line(_) => self.start_heading(),
            Self::Arc(a) => Some(a.end_angle() + a.sweep.signum() * std::f64::consts::FRAC_PI_2),
        }
    }
}

/// A toolpath: elements joined end to start.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Toolpath {
    /// The elements in order.
    pub elements: Vec<Element>,
}

impl Toolpath {
    /// A polyline through `points` (one line element per consecutive pair).
    ///
    /// ```
    /// use beadpath_core::geometry::Point;
    /// use beadpath_core::path::Toolpath;
    /// let t = Toolpath::polyline(&[Point::new(0., 0.), Point::new(3., 0.), Point::new(3., 4.)]);
    /// assert_eq!(t.length(), 7.0);
    /// ```
    #[must_use]
    pub fn polyline(points: &[Point]) -> Self {
        Self {
            elements: points
                .windows(2)
                .map(|w| Element::Line(Segment::new(w[0], w[1])))
                .collect(),
        }
    }

    /// True without elements.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// Exact length.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.elements.iter().map(Element::length).sum()
    }

    /// First point, if any.
    #[must_use]
    pub fn start(&self) -> Option<Point> {
        self.elements.first().map(Element::start)
    }

    /// Last point, if any.
    #[must_use]
    pub fn end(&self) -> Option<Point> {
        self.elements.last().map(Element::end)
    }

    /// The path as points: every element end point, with each arc split into
    /// `ceil(length / resolution)` equal pieces.
    #[must_use]
    pub fn points(&self, resolution: f64) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.elements.len() + 1);
        if let Some(p) = self.start() {
            out.push(p);
        }
        for e in &self.elements {
            match e {
                Element::Line(s) => out.push(s.b),
                Element::Arc(a) => {
                    let n = if resolution > 0.0 {
                        (a.length() / resolution).ceil().max(1.0) as usize
                    } else {
                        1
                    };
                    for k in 1..=n {
                        out.push(a.point_at(k as f64 / n as f64));
                    }
                }
            }
        }
        out
    }

    /// Append another toolpath.
    pub fn extend(&mut self, other: &Self) {
        self.elements.extend_from_slice(&other.elements);
    }
}
