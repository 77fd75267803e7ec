//! A point on the surface of a mesh, the currency of a cut (docs/method.md §1): a vertex,
//! a point of an edge, or a point inside a triangle. It means the same point in the rest
//! shape, the deformed shape and texture space, since each is linear over a triangle.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::{Mesh, TriangleId, VertexId};
use crate::{Error, Result};

/// A point on a mesh's surface.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SurfacePoint {
    /// An existing vertex.
    Vertex(VertexId),
    /// The point `t` of the way from vertex `from` to vertex `to` along the edge joining
    /// them (0 < t < 1).
    Edge {
        /// The end `t` is measured from.
        from: VertexId,
        /// The other end.
        to: VertexId,
        /// Fraction of the edge from `from`.
        t: f64,
    },
    /// A point inside a triangle, with barycentric coordinates over its three vertices
    /// in their order (each in [0, 1], summing to 1).
    Face {
        /// The triangle.
        triangle: TriangleId,
        /// Barycentric coordinates.
        bary: [f64; 3],
    },
}

/// Barycentric coordinates summing to 1 within this: a user's coordinates are rounded.
const BARY_SUM_TOLERANCE: f64 = 1e-9;

impl SurfacePoint {
    /// Check the point against `mesh`: ids in range, an edge that exists, parameters in
    /// range. `field` names it in the error.
    pub(crate) fn validate(&self, mesh: &Mesh, field: &str) -> Result<()> {
        match *self {
            SurfacePoint::Vertex(v) => mesh.check_vertex(v).map_err(|e| e.within(field)),
            SurfacePoint::Edge { from, to, t } => {
                mesh.check_vertex(from).map_err(|e| e.within(field))?;
                mesh.check_vertex(to).map_err(|e| e.within(field))?;
                if mesh.edge_between(from, to).is_none() {
                    return Err(Error::field(
                        field,
                        format!("vertices {from} and {to} share no edge"),
                    ));
                }
                if !(t > 0.0 && t < 1.0) {
                    return Err(Error::field(
                        format!("{field}.t"),
                        format!("must lie strictly between 0 and 1, got {t}"),
                    ));
                }
                Ok(())
            }
            SurfacePoint::Face { triangle, bary } => {
                if triangle.index() >= mesh.triangle_count() {
                    return Err(Error::NoSuchItem {
                        kind: "triangle",
                        id: triangle.0,
                        count: mesh.triangle_count(),
                    }
                    .within(field));
                }
                let sum: f64 = bary.iter().sum();
                if !bary.iter().all(|b| (0.0..=1.0).contains(b))
                    || !((sum - 1.0).abs() <= BARY_SUM_TOLERANCE)
                {
                    return Err(Error::field(
                        format!("{field}.bary"),
                        format!("must lie in [0, 1] and sum to 1, got {bary:?}"),
                    ));
                }
                Ok(())
            }
        }
    }

    /// Where the point is for vertex positions `x` (the rest positions, or a deformed
    /// shape of the same mesh); `None` when an id is out of range.
    pub fn position(&self, mesh: &Mesh, x: &[Point3<f64>]) -> Option<Point3<f64>> {
        let at = |v: VertexId| x.get(v.index()).copied();
        match *self {
            SurfacePoint::Vertex(v) => at(v),
            SurfacePoint::Edge { from, to, t } => {
                let (a, b) = (at(from)?, at(to)?);
                Some(a + (b - a) * t)
            }
            SurfacePoint::Face { triangle, bary } => {
                let c = mesh.triangle(triangle)?.vertices;
                let (a, b, d) = (at(c[0])?, at(c[1])?, at(c[2])?);
                Some(Point3::from(
                    a.coords * bary[0] + b.coords * bary[1] + d.coords * bary[2],
                ))
            }
        }
    }
}
