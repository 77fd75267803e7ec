//! Screen space: clicks in pixels become a cubic path in normalised device coordinates,
//! and the deformed mesh is projected into the same space (docs/method.md §1, Figs. 3.2-3.3).

use nalgebra::{Matrix4, Point2, Point3, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::path::CutPath;
use crate::{Error, Result};

/// A camera: a view-projection matrix (world to clip space, column-major like OpenGL) and
/// a viewport in pixels.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// World-to-clip matrix.
    pub view_projection: Matrix4<f64>,
    /// Viewport width and height in pixels.
    pub viewport: [f64; 2],
}

impl Camera {
    /// A camera with a finite matrix and a positive viewport.
    pub fn new(view_projection: Matrix4<f64>, viewport: [f64; 2]) -> Result<Camera> {
        if let Some(i) = view_projection.iter().position(|x| !x.is_finite()) {
            return Err(Error::field(
                format!("view_projection[{i}]"),
                "must be finite",
            ));
        }
        for (i, v) in viewport.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(Error::field(
                    format!("viewport[{i}]"),
                    format!("must be positive and finite, got {v}"),
                ));
            }
        }
        Ok(Camera {
            view_projection,
            viewport,
        })
    }

    /// A camera from 16 numbers in column-major order (as a scene file gives them).
    pub fn from_column_major(m: &[f64; 16], viewport: [f64; 2]) -> Result<Camera> {
        Camera::new(Matrix4::from_column_slice(m), viewport)
    }

    /// A pixel position (origin top-left, y down) in normalised device coordinates.
    pub fn pixel_to_ndc(&self, pixel: [f64; 2]) -> Point2<f64> {
        Point2::new(
            2.0 * pixel[0] / self.viewport[0] - 1.0,
            1.0 - 2.0 * pixel[1] / self.viewport[1],
        )
    }

    /// Four clicks in pixels as the control points of a cubic path in normalised device
    /// coordinates.
    pub fn clicks_to_path(&self, clicks: &[[f64; 2]]) -> Result<CutPath> {
        if clicks.len() != 4 {
            return Err(Error::field(
                "clicks",
                format!("need exactly 4 clicks, got {}", clicks.len()),
            ));
        }
        for (i, c) in clicks.iter().enumerate() {
            if !(c[0].is_finite() && c[1].is_finite()) {
                return Err(Error::field(format!("clicks[{i}]"), "must be finite"));
            }
        }
        let p: Vec<Point2<f64>> = clicks.iter().map(|c| self.pixel_to_ndc(*c)).collect();
        CutPath::cubic(p[0], p[1], p[2], p[3]).map_err(|e| e.within("clicks"))
    }

    /// A world point in normalised device coordinates (x, y) with its depth (z), or `None`
    /// when it lies behind the camera (clip w ≤ 0) or projects to a non-finite point.
    pub fn project(&self, p: &Point3<f64>) -> Option<Point3<f64>> {
        let clip = self.view_projection * Vector4::new(p.x, p.y, p.z, 1.0);
        if !(clip.w > 0.0) {
            return None;
        }
        let ndc = Point3::new(clip.x / clip.w, clip.y / clip.w, clip.z / clip.w);
        (ndc.x.is_finite() && ndc.y.is_finite() && ndc.z.is_finite()).then_some(ndc)
    }

    /// The ray under `pixel` (origin top-left, y down): its point on the near plane and its
    /// unit direction toward the far plane, for picking. Refused, naming `pixel` or
    /// `view_projection`, for a non-finite pixel or a matrix that cannot be inverted
    /// there.
    pub fn ray(&self, pixel: [f64; 2]) -> Result<(Point3<f64>, Vector3<f64>)> {
        if !(pixel[0].is_finite() && pixel[1].is_finite()) {
            return Err(Error::field("pixel", "must be finite"));
        }
        let singular = || Error::field("view_projection", "must be invertible to cast rays");
        let inverse = self.view_projection.try_inverse().ok_or_else(singular)?;
        let q = self.pixel_to_ndc(pixel);
        let near = Camera::unproject(&inverse, q, -1.0).ok_or_else(singular)?;
        let far = Camera::unproject(&inverse, q, 1.0).ok_or_else(singular)?;
        let direction = (far - near).try_normalize(0.0).ok_or_else(singular)?;
        Ok((near, direction))
    }

    /// Every point projected; `None` marks the points behind the camera.
    pub fn project_all(&self, points: &[Point3<f64>]) -> Vec<Option<Point3<f64>>> {
        points.iter().map(|p| self.project(p)).collect()
    }
}

/// The plane one chord of a screen stroke sweeps through the camera (the preimage of the
/// chord's line: the plane through the eye and the chord, as a knife tool takes it),
/// bounded at the chord's two ends by the preimages of lines across the stroke there (at
/// a joint, across the bisector of the two chords, so neighbouring wedges share it).
#[derive(Copy, Clone, Debug)]
pub(crate) struct Wedge {
    origin: Point3<f64>,
    normal: Vector3<f64>,
    /// Half-spaces `n · (x - o) >= 0` the chord's part of the plane lies in.
    bounds: [(Point3<f64>, Vector3<f64>); 2],
}

impl Wedge {
    /// Signed distance from the wedge's plane.
    pub(crate) fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        self.normal.dot(&(x - self.origin))
    }

    /// The normal of the wedge's plane.
    pub(crate) fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// Whether `x` lies between the wedge's two bounds (on the chord's part of space).
    pub(crate) fn spans(&self, x: &Point3<f64>) -> bool {
        self.bounds.iter().all(|(o, n)| n.dot(&(x - o)) >= 0.0)
    }

    /// The part of the segment from `a` to `b` between the wedge's two bounds.
    pub(crate) fn clip(&self, a: &Point3<f64>, b: &Point3<f64>) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (o, n) in &self.bounds {
            let (ga, gb) = (n.dot(&(a - o)), n.dot(&(b - o)));
            match (ga >= 0.0, gb >= 0.0) {
                (true, true) => {}
                (false, false) => return None,
                (true, false) => t1 = t1.min(ga / (ga - gb)),
                (false, true) => t0 = t0.max(ga / (ga - gb)),
            }
        }
        (t0 < t1).then_some((t0, t1))
    }
}

impl Camera {
    /// The world point at normalised device coordinates `q` and depth `z` (-1 near,
    /// 1 far), or `None` when the matrix cannot be inverted there.
    fn unproject(inverse: &Matrix4<f64>, q: Point2<f64>, z: f64) -> Option<Point3<f64>> {
        let h = inverse * Vector4::new(q.x, q.y, z, 1.0);
        let p = Point3::new(h.x / h.w, h.y / h.w, h.z / h.w);
        (h.w != 0.0 && p.iter().all(|c| c.is_finite())).then_some(p)
    }

    /// The wedges of a stroke given by its corners in normalised device coordinates,
    /// one per chord of non-zero length.
    pub(crate) fn stroke_wedges(&self, corners: &[Point2<f64>]) -> Result<Vec<Wedge>> {
        let inverse = self
            .view_projection
            .try_inverse()
            .ok_or_else(|| Error::field("view_projection", "must be invertible to cast rays"))?;
        let degenerate = || Error::field("view_projection", "maps the stroke to no plane");
        let mut c: Vec<Point2<f64>> = Vec::with_capacity(corners.len());
        for &p in corners {
            if c.last().is_none_or(|l| (p - l).norm() > 0.0) {
                c.push(p);
            }
        }
        let direction = |k: usize| (c[k + 1] - c[k]).normalize();
        // The line across the stroke at corner k: across the bisector of its chords.
        let across = |k: usize| {
            let along = match (k.checked_sub(1), k + 1 < c.len()) {
                (Some(j), true) => {
                    let b = direction(j) + direction(k);
                    if b.norm() > 1e-9 { b } else { direction(k) }
                }
                (Some(j), false) => direction(j),
                (None, _) => direction(k),
            };
            nalgebra::Vector2::new(-along.y, along.x)
        };
        let bound = |k: usize, inside: Point3<f64>| -> Result<(Point3<f64>, Vector3<f64>)> {
            let near = Camera::unproject(&inverse, c[k], -1.0).ok_or_else(degenerate)?;
            let far = Camera::unproject(&inverse, c[k], 1.0).ok_or_else(degenerate)?;
            let side =
                Camera::unproject(&inverse, c[k] + across(k), -1.0).ok_or_else(degenerate)?;
            let n = (far - near).cross(&(side - near));
            let n = if n.dot(&(inside - near)) < 0.0 { -n } else { n };
            Ok((near, n))
        };
        let mut wedges = Vec::with_capacity(c.len().saturating_sub(1));
        for k in 0..c.len().saturating_sub(1) {
            let n0 = Camera::unproject(&inverse, c[k], -1.0).ok_or_else(degenerate)?;
            let f0 = Camera::unproject(&inverse, c[k], 1.0).ok_or_else(degenerate)?;
            let n1 = Camera::unproject(&inverse, c[k + 1], -1.0).ok_or_else(degenerate)?;
            let normal = (f0 - n0).cross(&(n1 - n0));
            let length = normal.norm();
            if !(length > 0.0 && length.is_finite()) {
                return Err(degenerate());
            }
            let middle = Camera::unproject(&inverse, nalgebra::center(&c[k], &c[k + 1]), -1.0)
                .ok_or_else(degenerate)?;
            wedges.push(Wedge {
                origin: n0,
                normal: normal / length,
                bounds: [bound(k, middle)?, bound(k + 1, middle)?],
            });
        }
        Ok(wedges)
    }
}
