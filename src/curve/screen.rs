//! Screen space: clicks in pixels become a cubic path in normalised device coordinates,
//! and the deformed mesh is projected into the same space (docs/method.md §1, Figs. 3.2-3.3).

use nalgebra::{Matrix4, Point2, Point3, Vector4};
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

    /// Every point projected; `None` marks the points behind the camera.
    pub fn project_all(&self, points: &[Point3<f64>]) -> Vec<Option<Point3<f64>>> {
        points.iter().map(|p| self.project(p)).collect()
    }
}
