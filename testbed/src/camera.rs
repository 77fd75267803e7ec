//! The orbiting camera: a target, two angles and a distance, z up (the simulation's
//! gravity points down z).

use nalgebra::{Matrix4, Point3, Vector3};

/// Steepest the camera looks up or down, short of the poles where "up" is undefined.
const MAX_PITCH: f64 = 1.45;
/// The camera's vertical field of view, radians.
const FIELD_OF_VIEW: f64 = 0.8;
/// Near and far planes, relative to the distance to the target.
const NEAR: f64 = 0.02;
const FAR: f64 = 20.0;

/// An orbit around a target.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Orbit {
    /// The point looked at.
    pub target: Point3<f64>,
    /// Angle around z, radians (0 looks from +x).
    pub yaw: f64,
    /// Angle above the horizontal, radians.
    pub pitch: f64,
    /// Distance from the target.
    pub distance: f64,
}

impl Orbit {
    /// The eye's position.
    pub fn eye(&self) -> Point3<f64> {
        let (cp, sp) = (self.pitch.cos(), self.pitch.sin());
        self.target + self.distance * Vector3::new(cp * self.yaw.cos(), cp * self.yaw.sin(), sp)
    }

    /// World to clip (OpenGL conventions) for a viewport of `size` pixels.
    pub fn view_projection(&self, size: [usize; 2]) -> Matrix4<f64> {
        let view = Matrix4::look_at_rh(&self.eye(), &self.target, &Vector3::z());
        let aspect = size[0] as f64 / size[1].max(1) as f64;
        let projection = Matrix4::new_perspective(
            aspect,
            FIELD_OF_VIEW,
            NEAR * self.distance,
            FAR * self.distance,
        );
        projection * view
    }

    /// Turn around the target.
    pub fn turn(&mut self, yaw: f64, pitch: f64) {
        self.yaw += yaw;
        self.pitch = (self.pitch + pitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Move toward (factor < 1) or away from the target.
    pub fn zoom(&mut self, factor: f64) {
        self.distance = (self.distance * factor).clamp(0.05, 50.0);
    }
}
