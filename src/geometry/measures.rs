//! Barycentric coordinates and distances in the plane, and a ray against a triangle's
//! plane in space.

use nalgebra::{Matrix3, Point2, Point3, Vector3};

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

/// Where the ray `origin + s direction` meets the plane of the triangle `corners`: the ray
/// parameter `s` and the meeting point's barycentric coordinates in the triangle (some
/// negative where the point lies off it), or `None` for a ray parallel to the plane, a
/// degenerate triangle or a non-finite result. The point is `origin + s direction` and
/// equally `Σ b_i corners[i]`, so the same coordinates carry it to the triangle's rest
/// corners or texture coordinates.
pub fn ray_plane_barycentric(
    origin: &Point3<f64>,
    direction: &Vector3<f64>,
    corners: &[Point3<f64>; 3],
) -> Option<(f64, [f64; 3])> {
    // origin + s d = c0 + b1 (c1 - c0) + b2 (c2 - c0), solved for (s, b1, b2).
    let m = Matrix3::from_columns(&[*direction, corners[0] - corners[1], corners[0] - corners[2]]);
    let x = m.try_inverse()? * (corners[0] - origin);
    let (s, b1, b2) = (x[0], x[1], x[2]);
    (s.is_finite() && b1.is_finite() && b2.is_finite()).then_some((s, [1.0 - b1 - b2, b1, b2]))
}

/// The barycentric coordinates (each in [0, 1]) of the point of triangle `c` nearest
/// `p`, in space: inside the triangle's projection the foot of the perpendicular, else the
/// nearest point of the nearest edge. A degenerate triangle gives its nearest edge point.
pub fn nearest_on_triangle(p: &Point3<f64>, c: &[Point3<f64>; 3]) -> [f64; 3] {
    let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
    let area2 = n.norm_squared();
    if area2 > 0.0 {
        // Barycentric coordinates of the projection onto the plane.
        // The offset along the normal drops out of each triple product.
        let b1 = (c[2] - p).cross(&(c[0] - p)).dot(&n) / area2;
        let b2 = (c[0] - p).cross(&(c[1] - p)).dot(&n) / area2;
        let b = [1.0 - b1 - b2, b1, b2];
        if b.iter().all(|&x| x >= 0.0) {
            return b;
        }
    }
    // Outside: the nearest point of the three edges.
    let mut best = ([1.0, 0.0, 0.0], f64::INFINITY);
    for i in 0..3 {
        let (a, z) = (c[i], c[(i + 1) % 3]);
        let d = z - a;
        let len2 = d.norm_squared();
        let t = if len2 > 0.0 {
            ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let distance = (a + d * t - p).norm_squared();
        if distance < best.1 {
            let mut b = [0.0; 3];
            b[i] = 1.0 - t;
            b[(i + 1) % 3] = t;
            best = (b, distance);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_point_of_a_triangle_is_the_foot_inside_and_an_edge_point_outside() {
        let c = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        let at = |b: [f64; 3]| {
            Point3::from(c[0].coords * b[0] + c[1].coords * b[1] + c[2].coords * b[2])
        };
        let inside = nearest_on_triangle(&Point3::new(0.2, 0.3, 0.7), &c);
        assert!((at(inside) - Point3::new(0.2, 0.3, 0.0)).norm() < 1e-15);
        let beyond = nearest_on_triangle(&Point3::new(1.0, 1.0, -0.4), &c);
        assert!((at(beyond) - Point3::new(0.5, 0.5, 0.0)).norm() < 1e-15);
        let corner = nearest_on_triangle(&Point3::new(-1.0, -2.0, 0.3), &c);
        assert_eq!(corner, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn a_ray_meets_the_plane_at_the_point_its_barycentrics_name() {
        let corners = [
            Point3::new(0.0, 0.0, 1.0),
            Point3::new(2.0, 0.0, 1.0),
            Point3::new(0.0, 2.0, 1.5),
        ];
        let origin = Point3::new(0.3, 0.4, 5.0);
        let direction = Vector3::new(0.1, -0.05, -1.0);
        let (s, b) = ray_plane_barycentric(&origin, &direction, &corners).unwrap();
        let on_ray = origin + direction * s;
        let on_plane = Point3::from(
            corners[0].coords * b[0] + corners[1].coords * b[1] + corners[2].coords * b[2],
        );
        assert!((on_ray - on_plane).norm() < 1e-12);
        assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // Off the triangle the coordinates say so; parallel to it there is no point.
        let (_, outside) =
            ray_plane_barycentric(&Point3::new(5.0, 5.0, 5.0), &-Vector3::z(), &corners).unwrap();
        assert!(outside.iter().any(|&c| c < 0.0));
        assert!(ray_plane_barycentric(&origin, &Vector3::x(), &[corners[0]; 3]).is_none());
    }
}
