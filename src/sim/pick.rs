//! Picking: the nearest point of the deformed surface on a ray, as a mouse pick or a
//! game's raycast needs it (to grab a vertex, to start a drag on the sheet).

use nalgebra::{Point3, Vector3};
use rustc_hash::FxHashSet;
use serde::{Deserialize, Serialize};

use super::Simulation;
use crate::mesh::{TriangleId, VertexId};
use crate::{Error, Result};

/// Where a ray meets the deformed surface ([`Simulation::raycast`]).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayHit {
    /// The triangle hit.
    pub triangle: TriangleId,
    /// The hit's barycentric coordinates in it, in the order of its vertices.
    pub barycentric: [f64; 3],
    /// Distance from the ray's origin, in world units.
    pub distance: f64,
    /// The hit point on the deformed surface.
    pub point: Point3<f64>,
    /// The same barycentric coordinates in the rest triangle: the material point hit.
    pub rest: Point3<f64>,
    /// The triangle's vertex nearest the hit (largest coordinate): the one a grab takes.
    pub nearest_vertex: VertexId,
}

/// A hit this far outside a triangle, in barycentric terms, still counts as on it, so a
/// ray through a shared edge or vertex is not lost between the triangles around it.
const ON_TRIANGLE_SLACK: f64 = 1e-12;

impl Simulation {
    /// The first point of the current (deformed) surface on the ray from `origin` along
    /// `direction` (any non-zero length), a triangle hit from either side, or
    /// `None` when the ray misses. [`crate::Camera::ray`] gives a pixel's ray. Costs one
    /// test per triangle. Refused, naming `origin` or `direction`, for a non-finite
    /// origin or a zero or non-finite direction.
    pub fn raycast(
        &self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
    ) -> Result<Option<RayHit>> {
        check_ray(origin, direction)?;
        Ok(self.first_hit_among(origin, direction, 0..self.mesh.triangle_count()))
    }

    /// [`Simulation::raycast`], looking first around vertex `near` (a blade's last
    /// point), ring by ring out to [`NEAR_RINGS`]: the first ring with a hit gives it, so
    /// a blade keeps to the layer it cuts and a move costs the patch it crossed;
    /// beyond, every triangle.
    pub(super) fn raycast_near(
        &self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
        near: Option<VertexId>,
    ) -> Result<Option<RayHit>> {
        check_ray(origin, direction)?;
        if let Some(v) = near.filter(|v| v.index() < self.mesh.vertex_count()) {
            let mut seen_vertices: FxHashSet<VertexId> = FxHashSet::default();
            let mut seen_triangles: FxHashSet<usize> = FxHashSet::default();
            let mut frontier = vec![v];
            seen_vertices.insert(v);
            for _ in 0..NEAR_RINGS {
                let mut ring: Vec<usize> = Vec::new();
                let mut next: Vec<VertexId> = Vec::new();
                for &w in &frontier {
                    for &t in self.mesh.triangles_around(w) {
                        if seen_triangles.insert(t.index()) {
                            ring.push(t.index());
                            for u in self.mesh.triangles()[t.index()].vertices {
                                if seen_vertices.insert(u) {
                                    next.push(u);
                                }
                            }
                        }
                    }
                }
                ring.sort_unstable();
                if let Some(hit) = self.first_hit_among(origin, direction, ring) {
                    return Ok(Some(hit));
                }
                if next.is_empty() {
                    break;
                }
                frontier = next;
            }
        }
        Ok(self.first_hit_among(origin, direction, 0..self.mesh.triangle_count()))
    }
}

impl Simulation {
    /// The nearest hit of the ray among `triangles` (ids; the caller checked the ray).
    pub(super) fn first_hit_among(
        &self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
        triangles: impl IntoIterator<Item = usize>,
    ) -> Option<RayHit> {
        let length = direction.norm();
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for t in triangles {
            let Some(triangle) = self.mesh.triangles().get(t) else {
                continue;
            };
            let x = triangle.vertices.map(|v| self.positions[v.index()]);
            let Some((s, b)) = crate::geometry::ray_plane_barycentric(origin, direction, &x) else {
                continue;
            };
            let on = s >= 0.0 && b.iter().all(|&c| c >= -ON_TRIANGLE_SLACK);
            if on && best.is_none_or(|(nearest, _, _)| s < nearest) {
                best = Some((s, t, b));
            }
        }
        let (s, t, b) = best?;
        let triangle = &self.mesh.triangles()[t];
        let at = |points: &[Point3<f64>]| {
            let c = triangle.vertices.map(|v| points[v.index()].coords);
            Point3::from(c[0] * b[0] + c[1] * b[1] + c[2] * b[2])
        };
        let corner = (0..3).fold(0, |k, i| if b[i] > b[k] { i } else { k });
        Some(RayHit {
            triangle: TriangleId(t as u32),
            barycentric: b,
            distance: s * length,
            point: at(&self.positions),
            rest: at(self.mesh.positions()),
            nearest_vertex: triangle.vertices[corner],
        })
    }
}

/// Rings of triangles a blade's next point is looked for in around its last one before
/// the whole surface is: a blade moving a dozen edges a frame stays within them.
const NEAR_RINGS: usize = 16;

/// A ray with a finite origin and a finite, non-zero direction, or an error naming the
/// one that is not.
fn check_ray(origin: &Point3<f64>, direction: &Vector3<f64>) -> Result<()> {
    if origin.iter().any(|c| !c.is_finite()) {
        return Err(Error::field("origin", "must be finite"));
    }
    let length = direction.norm();
    if !(length.is_finite() && length > 0.0) {
        return Err(Error::field("direction", "must be finite and non-zero"));
    }
    Ok(())
}
