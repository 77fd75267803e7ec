//! Barycentric coordinates and distances in the plane.

use nalgebra::Point2;

use super::orient2d;

/// Barycentric coordinates of `p` in triangle `c` (counter-clockwise), summing to one; the
/// first two from exact orientations.
pub(crate) fn barycentric(c: &[Point2<f64>; 3], p: &Point2<f64>) -> [f64; 3] {
    let total = orient2d(&c[0], &c[1], &c[2]);
    let b0 = orient2d(&c[1], &c[2], p) / total;
    let b1 = orient2d(&c[2], &c[0], p) / total;
    [b0, b1, 1.0 - b0 - b1]
}

/// Distance from `q` to the segment from `a` to `b` (to `a` when they coincide).
pub(crate) fn segment_distance(a: &Point2<f64>, b: &Point2<f64>, q: &Point2<f64>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((q - a).dot(&d) / len2).clamp(0.0, 1.0)
    };
    (a + d * t - q).norm()
}
