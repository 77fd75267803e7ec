//! The shapes a user draws a cut with. Each validates its input and turns into one or
//! more [`Segment`]s.

use nalgebra::{Point2, Rotation2, Vector2};
use serde::{Deserialize, Serialize};

use super::segment::Segment;
use crate::{Error, Result};

fn finite_point(field: &str, p: &Point2<f64>) -> Result<()> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("must be finite, got ({}, {})", p.x, p.y),
        ))
    }
}

/// A cubic Bézier curve (3.1): the user's four clicks.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CubicBezier {
    /// Control points P0..P3.
    pub points: [Point2<f64>; 4],
}

impl CubicBezier {
    /// A cubic from four finite control points that do not all coincide.
    pub fn new(
        p0: Point2<f64>,
        p1: Point2<f64>,
        p2: Point2<f64>,
        p3: Point2<f64>,
    ) -> Result<CubicBezier> {
        Segment::bezier(&[p0, p1, p2, p3])?;
        Ok(CubicBezier {
            points: [p0, p1, p2, p3],
        })
    }

    /// Power-form coefficients (3.2): `B(t) = a0 t³ + a1 t² + a2 t + a3`.
    pub fn power_form(&self) -> [Vector2<f64>; 4] {
        let [p0, p1, p2, p3] = self.points.map(|p| p.coords);
        [
            -p0 + p1 * 3.0 - p2 * 3.0 + p3,
            p0 * 3.0 - p1 * 6.0 + p2 * 3.0,
            (p1 - p0) * 3.0,
            p0,
        ]
    }

    /// As a path segment (validated again: the fields are public).
    pub fn segment(&self) -> Result<Segment> {
        Segment::bezier(&self.points)
    }
}

/// A rational Bézier curve of degree 2 or 3 (3.6; the quadratic form is the corrected
/// 3.7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RationalBezier {
    /// Three or four control points.
    pub points: Vec<Point2<f64>>,
    /// One positive weight per point.
    pub weights: Vec<f64>,
}

impl RationalBezier {
    /// A rational curve of degree 2 or 3.
    pub fn new(points: Vec<Point2<f64>>, weights: Vec<f64>) -> Result<RationalBezier> {
        if !(3..=4).contains(&points.len()) {
            return Err(Error::field(
                "points",
                format!(
                    "a rational Bézier here has degree 2 or 3 (3 or 4 points), got {} points",
                    points.len()
                ),
            ));
        }
        Segment::rational(&points, &weights)?;
        Ok(RationalBezier { points, weights })
    }

    /// As a path segment (validated again: the fields are public).
    pub fn segment(&self) -> Result<Segment> {
        RationalBezier::new(self.points.clone(), self.weights.clone())?;
        Segment::rational(&self.points, &self.weights)
    }
}

/// The four quarter arcs of the unit circle as quadratic rational Béziers with
/// w1 = cos(45°), mapped by `map`. The arc ends are exact quadrant points and the middle
/// control points the square's corners, so no trigonometric rounding enters.
fn quarter_arcs(map: impl Fn(Vector2<f64>) -> Point2<f64>) -> Result<Vec<Segment>> {
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let ends = [
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(-1.0, 0.0),
        Vector2::new(0.0, -1.0),
    ];
    (0..4)
        .map(|k| {
            let (a, b) = (ends[k], ends[(k + 1) % 4]);
            Segment::rational(&[map(a), map(a + b), map(b)], &[1.0, w, 1.0])
        })
        .collect()
}

/// A full circle: four exactly circular quadratic rational arcs (Fig. 3.1),
/// counter-clockwise from angle 0.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    /// Centre.
    pub center: Point2<f64>,
    /// Radius.
    pub radius: f64,
}

impl Circle {
    /// A circle with a finite centre and positive finite radius.
    pub fn new(center: Point2<f64>, radius: f64) -> Result<Circle> {
        finite_point("center", &center)?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::field(
                "radius",
                format!("must be positive and finite, got {radius}"),
            ));
        }
        Ok(Circle { center, radius })
    }

    /// The four arcs (validated again: the fields are public).
    pub fn segments(&self) -> Result<Vec<Segment>> {
        Circle::new(self.center, self.radius)?;
        quarter_arcs(|v| self.center + v * self.radius)
    }
}

/// A full ellipse: the circle's arcs under an affine map (rational Béziers are affine
/// invariant, so the arcs stay exact).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ellipse {
    /// Centre.
    pub center: Point2<f64>,
    /// Semi-axes along the rotated x and y.
    pub radii: [f64; 2],
    /// Rotation of the first axis from x, radians.
    pub angle: f64,
}

impl Ellipse {
    /// An ellipse with positive finite semi-axes.
    pub fn new(center: Point2<f64>, radii: [f64; 2], angle: f64) -> Result<Ellipse> {
        finite_point("center", &center)?;
        for (i, r) in radii.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                return Err(Error::field(
                    format!("radii[{i}]"),
                    format!("must be positive and finite, got {r}"),
                ));
            }
        }
        if !angle.is_finite() {
            return Err(Error::field(
                "angle",
                format!("must be finite, got {angle}"),
            ));
        }
        Ok(Ellipse {
            center,
            radii,
            angle,
        })
    }

    /// The four arcs (validated again: the fields are public).
    pub fn segments(&self) -> Result<Vec<Segment>> {
        Ellipse::new(self.center, self.radii, self.angle)?;
        let rot = Rotation2::new(self.angle);
        quarter_arcs(|v| self.center + rot * Vector2::new(v.x * self.radii[0], v.y * self.radii[1]))
    }
}

/// A polyline through points; consecutive repeated points are dropped.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polyline {
    /// The distinct consecutive points.
    pub points: Vec<Point2<f64>>,
}

impl Polyline {
    /// A polyline through at least two distinct points.
    pub fn new(points: &[Point2<f64>]) -> Result<Polyline> {
        let mut kept: Vec<Point2<f64>> = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            finite_point(&format!("points[{i}]"), p)?;
            if kept.last() != Some(p) {
                kept.push(*p);
            }
        }
        if kept.len() < 2 {
            return Err(Error::field(
                "points",
                "a polyline needs two distinct points",
            ));
        }
        Ok(Polyline { points: kept })
    }

    /// One straight segment per pair of consecutive points (repeated points skipped, as
    /// the fields are public).
    pub fn segments(&self) -> Result<Vec<Segment>> {
        Polyline::new(&self.points)?
            .points
            .windows(2)
            .map(|w| Segment::line(w[0], w[1]))
            .collect()
    }
}
