//! A blade in world space: a plane, or the disc of a given radius on it (docs/method.md
//! §1). A mesh is cut where its surface crosses the blade: the signed distances of the
//! vertices change sign along an edge, and the crossing's edge parameter is the same in
//! the current and the rest shape.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// A cutting plane through `point` with unit `normal`, bounded to the disc of `radius`
/// around `point` when a radius is given (a partial cut where the disc ends inside the
/// surface).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Blade {
    point: Point3<f64>,
    normal: Vector3<f64>,
    radius: Option<f64>,
}

impl Blade {
    /// The whole plane through `point` with normal `normal` (any non-zero length).
    pub fn plane(point: Point3<f64>, normal: Vector3<f64>) -> Result<Blade> {
        if let Some(i) = point.iter().position(|x| !x.is_finite()) {
            return Err(Error::field(format!("point[{i}]"), "must be finite"));
        }
        if let Some(i) = normal.iter().position(|x| !x.is_finite()) {
            return Err(Error::field(format!("normal[{i}]"), "must be finite"));
        }
        let length = normal.norm();
        if !(length > 0.0 && length.is_finite()) {
            return Err(Error::field("normal", "must not be zero"));
        }
        Ok(Blade {
            point,
            normal: normal / length,
            radius: None,
        })
    }

    /// The disc of `radius` around `point` on the plane with normal `normal`.
    pub fn disc(point: Point3<f64>, normal: Vector3<f64>, radius: f64) -> Result<Blade> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::field(
                "radius",
                format!("must be positive and finite, got {radius}"),
            ));
        }
        Ok(Blade {
            radius: Some(radius),
            ..Blade::plane(point, normal)?
        })
    }

    /// The point the plane passes through (the disc's centre).
    pub fn point(&self) -> Point3<f64> {
        self.point
    }

    /// The plane's unit normal.
    pub fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// The disc's radius; `None` for the whole plane.
    pub fn radius(&self) -> Option<f64> {
        self.radius
    }

    /// Signed distance of `x` from the plane, positive on the normal's side.
    pub fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        self.normal.dot(&(x - self.point))
    }

    /// Whether `x`, a point of the plane, lies on the blade (within the disc).
    pub fn reaches(&self, x: &Point3<f64>) -> bool {
        self.radius
            .is_none_or(|r| (x - self.point).norm_squared() <= r * r)
    }

    /// The part of the segment from `a` to `b` (both on the plane) that the blade reaches,
    /// as parameters `t0 <= t1` in [0, 1], or `None` when it reaches none of it.
    pub fn clip(&self, a: &Point3<f64>, b: &Point3<f64>) -> Option<(f64, f64)> {
        let Some(r) = self.radius else {
            return Some((0.0, 1.0));
        };
        // |a + t d - p|² = r²: a quadratic in t, opening upwards.
        let d = b - a;
        let f = a - self.point;
        let qa = d.norm_squared();
        let qb = 2.0 * f.dot(&d);
        let qc = f.norm_squared() - r * r;
        if qa == 0.0 {
            return (qc <= 0.0).then_some((0.0, 1.0));
        }
        let discriminant = qb * qb - 4.0 * qa * qc;
        if !(discriminant >= 0.0) {
            return None;
        }
        let root = discriminant.sqrt();
        // The numerically stable pair of roots.
        let q = -0.5 * (qb + root.copysign(qb));
        let (mut t0, mut t1) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            (q / qa, qc / q)
        };
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let (t0, t1) = (t0.max(0.0), t1.min(1.0));
        (t0 < t1).then_some((t0, t1))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Vector3};

    use super::Blade;

    #[test]
    fn a_disc_clips_a_chord_through_it_at_its_rim() {
        let blade = Blade::disc(Point3::origin(), Vector3::z(), 1.0).unwrap();
        let (t0, t1) = blade
            .clip(&Point3::new(-2.0, 0.0, 0.0), &Point3::new(2.0, 0.0, 0.0))
            .unwrap();
        assert!((t0 - 0.25).abs() < 1e-15 && (t1 - 0.75).abs() < 1e-15);
        assert!(
            blade
                .clip(&Point3::new(-2.0, 1.5, 0.0), &Point3::new(2.0, 1.5, 0.0))
                .is_none()
        );
        let plane = Blade::plane(Point3::origin(), Vector3::new(0.0, 0.0, 3.0)).unwrap();
        assert_eq!(plane.normal(), Vector3::z());
        assert_eq!(plane.signed_distance(&Point3::new(5.0, 1.0, -2.0)), -2.0);
    }

    #[test]
    fn bad_blades_are_refused_naming_the_field() {
        let zero = Blade::plane(Point3::origin(), Vector3::zeros()).unwrap_err();
        assert!(zero.to_string().contains("normal"), "{zero}");
        let nan = Blade::plane(Point3::new(0.0, f64::NAN, 0.0), Vector3::z()).unwrap_err();
        assert!(nan.to_string().contains("point[1]"), "{nan}");
        let radius = Blade::disc(Point3::origin(), Vector3::z(), -1.0).unwrap_err();
        assert!(radius.to_string().contains("radius"), "{radius}");
    }
}
