//! One segment of a cut path: a rational Bézier curve of degree 1 to 3 in the plane
//! (3.1, 3.6). Cubic Bézier curves have unit weights, polyline pieces are degree 1 and
//! circle arcs are quadratic with w1 = cos(alpha / 2), so one type serves every shape and
//! one root finder serves every crossing.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Adaptive Gauss quadrature of the arc length stops where halving a piece changes its
/// length by less than this, relative (a few hundred ulps).
const ARC_LENGTH_AGREEMENT: f64 = 1e-13;

/// The flattening tolerance taken for one that is not positive and finite.
const FALLBACK_FLATTENING: f64 = 1e-3;

/// A rational Bézier segment of degree 1, 2 or 3 with positive weights.
///
/// Deserialising validates like [`Segment::rational`]: a stored segment cannot smuggle in
/// a bad degree, a non-finite point or a non-positive weight.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SegmentData", into = "SegmentData")]
pub struct Segment {
    degree: usize,
    points: [Point2<f64>; 4],
    weights: [f64; 4],
}

/// The serialised form of a [`Segment`]: its control points and weights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentData {
    /// Two to four control points.
    pub points: Vec<Point2<f64>>,
    /// One positive weight per point.
    pub weights: Vec<f64>,
}

impl TryFrom<SegmentData> for Segment {
    type Error = Error;
    fn try_from(d: SegmentData) -> Result<Segment> {
        Segment::rational(&d.points, &d.weights)
    }
}

impl From<Segment> for SegmentData {
    fn from(s: Segment) -> SegmentData {
        SegmentData {
            points: s.points().to_vec(),
            weights: s.weights().to_vec(),
        }
    }
}

/// Axis-aligned bounding box.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    /// Lower corner.
    pub min: Point2<f64>,
    /// Upper corner.
    pub max: Point2<f64>,
}

impl Aabb {
    /// Whether the two boxes overlap (touching counts).
    pub fn overlaps(&self, other: &Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }

    /// The box of a set of points.
    pub fn of(points: &[Point2<f64>]) -> Aabb {
        let mut min = Point2::new(f64::INFINITY, f64::INFINITY);
        let mut max = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in points {
            min = min.inf(p);
            max = max.sup(p);
        }
        Aabb { min, max }
    }
}

const BINOMIAL: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [1.0, 1.0, 0.0, 0.0],
    [1.0, 2.0, 1.0, 0.0],
    [1.0, 3.0, 3.0, 1.0],
];

impl Segment {
    /// A rational Bézier segment from 2 to 4 control points and one weight each.
    /// Refused: a wrong count, a non-finite point or weight, a non-positive weight, or
    /// control points that all coincide (the curve would be a single point).
    pub fn rational(points: &[Point2<f64>], weights: &[f64]) -> Result<Segment> {
        if !(2..=4).contains(&points.len()) {
            return Err(Error::field(
                "points",
                format!(
                    "a segment needs 2 to 4 control points, got {}",
                    points.len()
                ),
            ));
        }
        if weights.len() != points.len() {
            return Err(Error::field(
                "weights",
                format!(
                    "{} weights for {} control points",
                    weights.len(),
                    points.len()
                ),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(Error::field(
                    format!("points[{i}]"),
                    format!("must be finite, got ({}, {})", p.x, p.y),
                ));
            }
        }
        for (i, p) in points.iter().enumerate() {
            let bound = crate::geometry::MAX_COORDINATE;
            if p.x.abs() > bound || p.y.abs() > bound {
                return Err(Error::field(
                    format!("points[{i}]"),
                    format!(
                        "coordinates must lie within ±{bound:e}, got ({}, {})",
                        p.x, p.y
                    ),
                ));
            }
        }
        for (i, w) in weights.iter().enumerate() {
            if !(w.is_finite() && *w > 0.0) {
                return Err(Error::field(
                    format!("weights[{i}]"),
                    format!("must be positive and finite, got {w}"),
                ));
            }
        }
        // Weights matter only through their ratios; beyond 1e12 to one the curve is its
        // control polygon to rounding and the crossing arithmetic loses all precision.
        let (lo, hi) = weights
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(l, h), &w| (l.min(w), h.max(w)));
        if hi / lo > 1e12 {
            return Err(Error::field(
                "weights",
                format!("must be within a ratio of 1e12 of each other, got {lo:e} to {hi:e}"),
            ));
        }
        if points.iter().all(|p| p == &points[0]) {
            return Err(Error::field(
                "points",
                "all control points coincide: the segment is a single point",
            ));
        }
        let mut s = Segment {
            degree: points.len() - 1,
            points: [points[0]; 4],
            weights: [1.0; 4],
        };
        s.points[..points.len()].copy_from_slice(points);
        s.weights[..points.len()].copy_from_slice(weights);
        Ok(s)
    }

    /// A polynomial Bézier segment (unit weights) from 2 to 4 control points.
    pub fn bezier(points: &[Point2<f64>]) -> Result<Segment> {
        Segment::rational(points, &[1.0; 4][..points.len().min(4)])
    }

    /// A straight segment from `a` to `b`.
    pub fn line(a: Point2<f64>, b: Point2<f64>) -> Result<Segment> {
        Segment::bezier(&[a, b])
    }

    /// Degree: 1 (line), 2 (conic arc) or 3 (cubic).
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Control points.
    pub fn points(&self) -> &[Point2<f64>] {
        &self.points[..=self.degree]
    }

    /// Weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights[..=self.degree]
    }

    /// Start point B(0).
    pub fn start(&self) -> Point2<f64> {
        self.points[0]
    }

    /// End point B(1).
    pub fn end(&self) -> Point2<f64> {
        self.points[self.degree]
    }

    /// The point B(t), by de Casteljau's algorithm on homogeneous points (stable for every
    /// t in [0, 1]).
    pub fn point(&self, t: f64) -> Point2<f64> {
        let h = |i: usize| {
            let w = self.weights[i];
            [self.points[i].x * w, self.points[i].y * w, w]
        };
        let s = 1.0 - t;
        let lerp = |a: [f64; 3], b: [f64; 3]| [0, 1, 2].map(|k| a[k] * s + b[k] * t);
        // De Casteljau in homogeneous coordinates, unrolled per degree: the cut evaluates
        // points thousands of times (chords, the report's deviation), and the loop over a
        // scratch array was a visible share of it in perf. The same operations in the
        // same order, so the same bits.
        let p = match self.degree {
            0 => h(0),
            1 => lerp(h(0), h(1)),
            2 => lerp(lerp(h(0), h(1)), lerp(h(1), h(2))),
            _ => {
                let (a, b, c) = (lerp(h(0), h(1)), lerp(h(1), h(2)), lerp(h(2), h(3)));
                lerp(lerp(a, b), lerp(b, c))
            }
        };
        Point2::new(p[0] / p[2], p[1] / p[2])
    }

    /// Power-form coefficients of the homogeneous numerator (x w, y w) and of the
    /// denominator w: `coefficient[k]` multiplies `t^k`.
    fn power_form(&self) -> ([Vector2<f64>; 4], [f64; 4]) {
        let n = self.degree;
        let mut num = [Vector2::zeros(); 4];
        let mut den = [0.0; 4];
        // b_{n,i}(t) = C(n,i) t^i (1-t)^(n-i) = sum_k C(n,i) C(n-i,k-i) (-1)^(k-i) t^k.
        for i in 0..=n {
            let wp = self.points[i].coords * self.weights[i];
            for k in i..=n {
                let c = BINOMIAL[n][i]
                    * BINOMIAL[n - i][k - i]
                    * if (k - i) % 2 == 0 { 1.0 } else { -1.0 };
                num[k] += wp * c;
                den[k] += self.weights[i] * c;
            }
        }
        (num, den)
    }

    /// B(t), B'(t) and B''(t).
    pub fn derivatives(&self, t: f64) -> (Point2<f64>, Vector2<f64>, Vector2<f64>) {
        derivatives_from(&self.power_form(), t)
    }

    /// [`Segment::derivatives`] as a function of t, its power form computed once (for a
    /// search that evaluates it many times).
    pub(crate) fn derivatives_fn(
        &self,
    ) -> impl Fn(f64) -> (Point2<f64>, Vector2<f64>, Vector2<f64>) {
        let form = self.power_form();
        move |t| derivatives_from(&form, t)
    }

    /// [`Segment::curvature`] as a function of t, its power form computed once (a search
    /// for the largest curvature evaluates it dozens of times).
    fn curvature_fn(&self) -> impl Fn(f64) -> f64 {
        let derivatives = self.derivatives_fn();
        move |t| curvature_of(derivatives(t))
    }

    /// First derivative B'(t).
    pub fn derivative(&self, t: f64) -> Vector2<f64> {
        self.derivatives(t).1
    }

    /// Second derivative B''(t).
    pub fn second_derivative(&self, t: f64) -> Vector2<f64> {
        self.derivatives(t).2
    }

    /// Unit tangent at t (zero where the derivative vanishes, at a cusp).
    pub fn tangent(&self, t: f64) -> Vector2<f64> {
        let d = self.derivative(t);
        let n = d.norm();
        if n > 0.0 { d / n } else { Vector2::zeros() }
    }

    /// Curvature k(t) = |B' x B''| / |B'|³. The thesis prints |B'|² in (3.8); the cube is
    /// right (a circle of radius r must give 1/r). Infinite at a cusp.
    pub fn curvature(&self, t: f64) -> f64 {
        curvature_of(self.derivatives(t))
    }

    /// The parameter and value of the largest curvature on [t0, t1]: 12 samples, then a
    /// golden-section search around the best.
    pub fn max_curvature(&self, t0: f64, t1: f64) -> (f64, f64) {
        let (t0, t1) = (t0.clamp(0.0, 1.0), t1.clamp(0.0, 1.0));
        let (lo, hi) = (t0.min(t1), t0.max(t1));
        const SAMPLES: usize = 12;
        let curvature = self.curvature_fn();
        let h = (hi - lo) / SAMPLES as f64;
        let mut best = (lo, curvature(lo));
        for i in 1..=SAMPLES {
            let t = lo + h * i as f64;
            let k = curvature(t);
            if k > best.1 {
                best = (t, k);
            }
        }
        if h == 0.0 || !best.1.is_finite() {
            return best;
        }
        let (mut a, mut b) = ((best.0 - h).max(lo), (best.0 + h).min(hi));
        let g = (5f64.sqrt() - 1.0) / 2.0;
        // Golden section: each round keeps one of its two inner points as an inner point
        // of the next, so it evaluates once a round.
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut kc, mut kd) = (curvature(c), curvature(d));
        for _ in 0..24 {
            if kc > kd {
                (b, d, kd) = (d, c, kc);
                c = b - g * (b - a);
                kc = curvature(c);
            } else {
                (a, c, kc) = (c, d, kd);
                d = a + g * (b - a);
                kd = curvature(d);
            }
        }
        let t = 0.5 * (a + b);
        let k = curvature(t);
        if k > best.1 { (t, k) } else { best }
    }

    /// Control points (projected from homogeneous ones) of the piece of the curve over
    /// [t0, t1], and how many (degree + 1); their hull holds that piece (positive
    /// weights). In a fixed array: the cut asks for one per chord it checks.
    pub(crate) fn piece_points(&self, t0: f64, t1: f64) -> ([Point2<f64>; 4], usize) {
        let (points, _, count) = self.piece(t0, t1);
        (points, count)
    }

    /// [`Segment::piece_points`] with the piece's weights (the homogeneous coordinates'
    /// last components).
    pub(crate) fn piece(&self, t0: f64, t1: f64) -> ([Point2<f64>; 4], [f64; 4], usize) {
        let n = self.degree;
        let mut h = [[0.0f64; 3]; 4];
        for (i, q) in h.iter_mut().enumerate().take(n + 1) {
            let w = self.weights[i];
            *q = [self.points[i].x * w, self.points[i].y * w, w];
        }
        // Split at t1, keep the left part; then split that at t0 / t1, keep the right.
        h = split_homogeneous(&h, n, t1).0;
        if t1 > 0.0 {
            h = split_homogeneous(&h, n, t0 / t1).1;
        }
        (
            h.map(|q| Point2::new(q[0] / q[2], q[1] / q[2])),
            h.map(|q| q[2]),
            n + 1,
        )
    }

    /// Bounding box of the control polygon, which holds the curve (positive weights).
    pub fn bounding_box(&self) -> Aabb {
        Aabb::of(self.points())
    }

    /// Arc length, by adaptive Gauss–Legendre quadrature of |B'| to about 1e-12 relative.
    pub fn arc_length(&self) -> f64 {
        self.arc_length_between(0.0, 1.0)
    }

    /// Arc length between parameters t0 ≤ t1.
    pub fn arc_length_between(&self, t0: f64, t1: f64) -> f64 {
        fn gauss(s: &Segment, a: f64, b: f64) -> f64 {
            // 5-point Gauss–Legendre.
            const X: [f64; 5] = [
                0.0,
                0.538_469_310_105_683,
                -0.538_469_310_105_683,
                0.906_179_845_938_664,
                -0.906_179_845_938_664,
            ];
            const W: [f64; 5] = [
                0.568_888_888_888_889,
                0.478_628_670_499_366,
                0.478_628_670_499_366,
                0.236_926_885_056_189,
                0.236_926_885_056_189,
            ];
            let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
            (0..5)
                .map(|i| W[i] * s.derivative(m + r * X[i]).norm())
                .sum::<f64>()
                * r
        }
        fn adapt(s: &Segment, a: f64, b: f64, whole: f64, depth: u32) -> f64 {
            let m = 0.5 * (a + b);
            let (l, r) = (gauss(s, a, m), gauss(s, m, b));
            if depth == 0
                || (l + r - whole).abs()
                    <= ARC_LENGTH_AGREEMENT * (l + r).abs().max(f64::MIN_POSITIVE)
            {
                l + r
            } else {
                adapt(s, a, m, l, depth - 1) + adapt(s, m, b, r, depth - 1)
            }
        }
        adapt(self, t0, t1, gauss(self, t0, t1), 20)
    }

    /// The curve flattened to a polyline whose chords deviate from it by at most
    /// `tolerance`: parameters and points, from t = 0 to t = 1.
    pub fn flatten(&self, tolerance: f64) -> Vec<(f64, Point2<f64>)> {
        let mut out = vec![(0.0, self.start())];
        if self.degree == 1 {
            out.push((1.0, self.end()));
            return out;
        }
        let tol = if tolerance.is_finite() && tolerance > 0.0 {
            tolerance
        } else {
            FALLBACK_FLATTENING
        };
        // Depth 16: at most 65,536 chords, however small the tolerance against the curve.
        self.flatten_into(0.0, 1.0, self.start(), self.end(), tol, 16, &mut out);
        out
    }

    #[allow(clippy::too_many_arguments)]
    fn flatten_into(
        &self,
        a: f64,
        b: f64,
        pa: Point2<f64>,
        pb: Point2<f64>,
        tol: f64,
        depth: u32,
        out: &mut Vec<(f64, Point2<f64>)>,
    ) {
        let m = 0.5 * (a + b);
        let pm = self.point(m);
        let chord = pb - pa;
        let dev = |p: Point2<f64>| {
            let len = chord.norm();
            if len == 0.0 {
                (p - pa).norm()
            } else {
                (chord.x * (p.y - pa.y) - chord.y * (p.x - pa.x)).abs() / len
            }
        };
        let flat = [0.25, 0.5, 0.75].iter().all(|&f| {
            let p = if f == 0.5 {
                pm
            } else {
                self.point(a + f * (b - a))
            };
            dev(p) <= tol
        });
        // At least two pieces for the whole curve, so an S-curve whose middle lies on
        // the chord is not taken as straight.
        if depth == 0 || (flat && (b - a) < 0.75) {
            out.push((b, pb));
        } else {
            self.flatten_into(a, m, pa, pm, tol, depth - 1, out);
            self.flatten_into(m, b, pm, pb, tol, depth - 1, out);
        }
    }

    /// Bernstein coefficients of `orient2d(a, b, B(t))` times the denominator: the
    /// polynomial whose roots are the crossings of the curve with the line through a, b
    /// (3.3, multiplied through by the denominator for a rational curve). Each control
    /// point's orientation is computed exactly.
    pub(crate) fn line_function(&self, a: &Point2<f64>, b: &Point2<f64>) -> ([f64; 4], usize) {
        let mut c = [0.0; 4];
        for (i, ci) in c.iter_mut().enumerate().take(self.degree + 1) {
            *ci = self.weights[i] * crate::geometry::orient2d(a, b, &self.points[i]);
        }
        (c, self.degree)
    }

    /// A copy starting exactly at `p` (to make a join exact).
    pub(crate) fn with_start(&self, p: Point2<f64>) -> Segment {
        let mut s = *self;
        s.points[0] = p;
        s
    }

    /// A copy ending exactly at `p`.
    pub(crate) fn with_end(&self, p: Point2<f64>) -> Segment {
        let mut s = *self;
        s.points[self.degree] = p;
        s
    }
}
/// De Casteljau's split at `t` of a degree-`n` curve's homogeneous control points: the
/// pieces over [0, t] and [t, 1], unused rows zero. Unrolled per degree (the cut splits a
/// piece for every chord it bounds, and the loop over rows was most of that); each point
/// is the same `a (1 - t) + b t` as the loop computed, so the same bits.
fn split_homogeneous(h: &[[f64; 3]; 4], n: usize, t: f64) -> ([[f64; 3]; 4], [[f64; 3]; 4]) {
    let lerp = |a: [f64; 3], b: [f64; 3]| [0, 1, 2].map(|k| a[k] * (1.0 - t) + b[k] * t);
    let z = [0.0; 3];
    match n {
        0 => ([h[0], z, z, z], [h[0], z, z, z]),
        1 => {
            let m = lerp(h[0], h[1]);
            ([h[0], m, z, z], [m, h[1], z, z])
        }
        2 => {
            let (a, b) = (lerp(h[0], h[1]), lerp(h[1], h[2]));
            let m = lerp(a, b);
            ([h[0], a, m, z], [m, b, h[2], z])
        }
        _ => {
            let (a, b, c) = (lerp(h[0], h[1]), lerp(h[1], h[2]), lerp(h[2], h[3]));
            let (ab, bc) = (lerp(a, b), lerp(b, c));
            let m = lerp(ab, bc);
            ([h[0], a, ab, m], [m, bc, c, h[3]])
        }
    }
}

/// B(t), B'(t) and B''(t) from the power form (numerator, denominator) of a segment.
fn derivatives_from(
    (num, den): &([Vector2<f64>; 4], [f64; 4]),
    t: f64,
) -> (Point2<f64>, Vector2<f64>, Vector2<f64>) {
    let (mut x, mut x1, mut x2) = (Vector2::zeros(), Vector2::zeros(), Vector2::zeros());
    let (mut w, mut w1, mut w2) = (0.0, 0.0, 0.0);
    for k in (0..4).rev() {
        x2 = x2 * t + x1 * 2.0;
        x1 = x1 * t + x;
        x = x * t + num[k];
        w2 = w2 * t + w1 * 2.0;
        w1 = w1 * t + w;
        w = w * t + den[k];
    }
    let b = x / w;
    let d1 = (x1 - b * w1) / w;
    let d2 = (x2 - d1 * (2.0 * w1) - b * w2) / w;
    (Point2::from(b), d1, d2)
}

/// Curvature |B' x B''| / |B'|³ from the derivatives; infinite at a cusp.
fn curvature_of((_, d1, d2): (Point2<f64>, Vector2<f64>, Vector2<f64>)) -> f64 {
    let speed = d1.norm();
    let cross = (d1.x * d2.y - d1.y * d2.x).abs();
    if speed == 0.0 {
        if cross == 0.0 { 0.0 } else { f64::INFINITY }
    } else {
        cross / (speed * speed * speed)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use proptest::prelude::*;

    use super::Segment;

    proptest! {
        /// A piece's control points start and end at the curve's points there, and hold
        /// the piece: no sample of it lies farther from a line than the farthest of them
        /// (what the cut's chord bound relies on).
        #[test]
        fn a_piece_s_control_points_hold_the_piece(
            coords in prop::collection::vec(-2.0f64..2.0, 8),
            weights in prop::collection::vec(0.2f64..3.0, 4),
            degree in 1usize..4,
            t0 in 0.0f64..1.0,
            t1 in 0.0f64..1.0,
            line in prop::collection::vec(-2.0f64..2.0, 4),
        ) {
            let points: Vec<_> = (0..=degree).map(|i| Point2::new(coords[2 * i], coords[2 * i + 1])).collect();
            let Ok(s) = Segment::rational(&points, &weights[..=degree]) else { return Ok(()) };
            let (t0, t1) = (t0.min(t1), t0.max(t1));
            let (piece, count) = s.piece_points(t0, t1);
            prop_assert_eq!(count, degree + 1);
            prop_assert!((piece[0] - s.point(t0)).norm() <= 1e-9);
            prop_assert!((piece[degree] - s.point(t1)).norm() <= 1e-9);
            let (a, b) = (Point2::new(line[0], line[1]), Point2::new(line[2], line[3]));
            let n = (b - a).yx().component_mul(&nalgebra::Vector2::new(-1.0, 1.0));
            prop_assume!(n.norm() > 1e-3);
            let side = |p: Point2<f64>| n.dot(&(p - a)) / n.norm();
            let (lo, hi) = piece[..count].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(side(*p)), hi.max(side(*p)))
            });
            for k in 0..=32 {
                let d = side(s.point(t0 + (t1 - t0) * k as f64 / 32.0));
                prop_assert!(d >= lo - 1e-9 && d <= hi + 1e-9, "sample {} at {} outside [{}, {}]", k, d, lo, hi);
            }
        }
    }
}
