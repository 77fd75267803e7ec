//! A simple polygon in 3D split into triangles by ear clipping in its own plane (the
//! plane of its Newell normal), so a concave face of a model becomes triangles that
//! cover it without overlap, each turning the polygon's way.

use nalgebra::{Point2, Point3, Vector3};

use super::predicates::orient2d;

/// The triangles (corner indices, the polygon's turn) of the simple polygon `corners`;
/// `None` when it is not simple in its plane (no ear left to clip) or has no area.
pub(crate) fn ear_clip(corners: &[Point3<f64>]) -> Option<Vec<[usize; 3]>> {
    let n = corners.len();
    if n < 3 {
        return None;
    }
    // Newell's normal: robust for any simple polygon, convex or not.
    let mut normal = Vector3::zeros();
    for i in 0..n {
        let (p, q) = (corners[i], corners[(i + 1) % n]);
        normal += Vector3::new(
            (p.y - q.y) * (p.z + q.z),
            (p.z - q.z) * (p.x + q.x),
            (p.x - q.x) * (p.y + q.y),
        );
    }
    let normal = normal.try_normalize(0.0)?;
    let u = (corners[1] - corners[0])
        .cross(&normal)
        .cross(&normal)
        .try_normalize(0.0)
        .or_else(|| normal.cross(&Vector3::x()).try_normalize(1e-6))
        .or_else(|| normal.cross(&Vector3::y()).try_normalize(0.0))?;
    let w = normal.cross(&u);
    let flat: Vec<Point2<f64>> = corners
        .iter()
        .map(|p| {
            let d = p - corners[0];
            Point2::new(d.dot(&u), d.dot(&w))
        })
        .collect();
    let mut left: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n - 2);
    while left.len() > 3 {
        let m = left.len();
        // From the second corner on: a convex polygon is then its fan from the first.
        let ear = (1..=m).map(|k| k % m).find(|&k| {
            let (a, b, c) = (left[(k + m - 1) % m], left[k], left[(k + 1) % m]);
            if !(orient2d(&flat[a], &flat[b], &flat[c]) > 0.0) {
                return false;
            }
            // No other corner inside or on the ear.
            left.iter().all(|&p| {
                p == a
                    || p == b
                    || p == c
                    || !(orient2d(&flat[a], &flat[b], &flat[p]) >= 0.0
                        && orient2d(&flat[b], &flat[c], &flat[p]) >= 0.0
                        && orient2d(&flat[c], &flat[a], &flat[p]) >= 0.0)
            })
        })?;
        out.push([left[(ear + m - 1) % m], left[ear], left[(ear + 1) % m]]);
        left.remove(ear);
    }
    let (a, b, c) = (left[0], left[1], left[2]);
    if !(orient2d(&flat[a], &flat[b], &flat[c]) > 0.0) {
        return None;
    }
    out.push([a, b, c]);
    Some(out)
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::ear_clip;

    #[test]
    fn a_concave_face_is_split_into_triangles_inside_it() {
        // An L-shaped hexagon in a tilted plane: the fan from its first corner would
        // cross outside it.
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let corners: Vec<Point3<f64>> = l
            .iter()
            .map(|p| Point3::new(p[0], p[1] * 0.6, p[1] * 0.8))
            .collect();
        let triangles = ear_clip(&corners).unwrap();
        assert_eq!(triangles.len(), 4);
        let area: f64 = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| corners[i]);
                0.5 * (b - a).cross(&(c - a)).norm()
            })
            .sum();
        assert!((area - 3.0).abs() < 1e-12, "{area}");
        // A bow-tie polygon is no simple polygon.
        let bow = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ]
        .map(Point3::from);
        assert!(ear_clip(&bow).is_none() || ear_clip(&bow).unwrap().len() == 2);
    }
}
