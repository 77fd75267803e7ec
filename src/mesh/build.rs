//! Construction of a mesh from indexed triangles, with validation that names the
//! offending item.

use rustc_hash::FxHashMap;

use nalgebra::{Point2, Point3};

use super::{Mesh, OriginId, TriangleId, VertexId};
use crate::{Error, Result};

/// A texture coordinate must be finite.
fn check_uv(vertex: usize, uv: &[f64; 2]) -> Result<()> {
    for (axis, value) in ["u", "v"].into_iter().zip(uv) {
        if !value.is_finite() {
            return Err(Error::NonFiniteCoordinate {
                vertex,
                axis,
                value: *value,
            });
        }
    }
    Ok(())
}

impl Mesh {
    /// Build a mesh from rest positions and counter-clockwise vertex triples.
    ///
    /// Refused, with the offending item named: a non-finite coordinate, a vertex index
    /// out of range, a repeated vertex in a triangle, a zero-area triangle, an edge shared
    /// by more than two triangles, or two triangles whose orientations disagree.
    pub fn from_indexed(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<Mesh> {
        Self::build(positions, None, triangles)
    }

    /// As [`Mesh::from_indexed`], with one texture coordinate per vertex.
    pub fn from_indexed_with_uvs(
        positions: &[[f64; 3]],
        uvs: &[[f64; 2]],
        triangles: &[[u32; 3]],
    ) -> Result<Mesh> {
        if uvs.len() != positions.len() {
            return Err(Error::field(
                "uvs",
                format!(
                    "{} texture coordinates for {} vertices",
                    uvs.len(),
                    positions.len()
                ),
            ));
        }
        for (vertex, uv) in uvs.iter().enumerate() {
            check_uv(vertex, uv)?;
        }
        // Each corner takes its vertex's coordinate; an index out of range is the
        // build's to report.
        let corners: Vec<[[f64; 2]; 3]> = triangles
            .iter()
            .map(|t| t.map(|v| uvs.get(v as usize).copied().unwrap_or([0.0; 2])))
            .collect();
        Self::build(positions, Some(&corners), triangles)
    }

    /// As [`Mesh::from_indexed`], with texture coordinates per triangle corner (in each
    /// triangle's vertex order): a vertex may have different coordinates in different
    /// triangles, a UV seam, as a textured asset has.
    pub fn from_indexed_with_corner_uvs(
        positions: &[[f64; 3]],
        triangles: &[[u32; 3]],
        corner_uvs: &[[[f64; 2]; 3]],
    ) -> Result<Mesh> {
        if corner_uvs.len() != triangles.len() {
            return Err(Error::field(
                "corner_uvs",
                format!(
                    "{} corner triples for {} triangles",
                    corner_uvs.len(),
                    triangles.len()
                ),
            ));
        }
        for (t, corners) in corner_uvs.iter().enumerate() {
            for uv in corners {
                check_uv(t, uv)
                    .map_err(|_| Error::field(format!("corner_uvs[{t}]"), "must be finite"))?;
            }
        }
        Self::build(positions, Some(corner_uvs), triangles)
    }

    fn build(
        positions: &[[f64; 3]],
        uvs: Option<&[[[f64; 2]; 3]]>,
        triangles: &[[u32; 3]],
    ) -> Result<Mesh> {
        if positions.len() >= (u32::MAX - 1) as usize || triangles.len() >= (u32::MAX - 1) as usize
        {
            return Err(Error::field(
                "mesh",
                "more than u32::MAX - 2 vertices or triangles",
            ));
        }
        for (vertex, p) in positions.iter().enumerate() {
            for (axis, value) in ["x", "y", "z"].into_iter().zip(p) {
                if !value.is_finite() {
                    return Err(Error::NonFiniteCoordinate {
                        vertex,
                        axis,
                        value: *value,
                    });
                }
                let bound = crate::geometry::MAX_COORDINATE;
                if value.abs() > bound {
                    return Err(Error::field(
                        format!("vertex {vertex}"),
                        format!("coordinate {axis} = {value:e} is beyond ±{bound:e}"),
                    ));
                }
            }
        }
        let points: Vec<Point3<f64>> = positions.iter().map(|p| Point3::from(*p)).collect();
        let mut edge_uses: FxHashMap<(u32, u32), Vec<(usize, bool)>> = FxHashMap::default();
        let mut areas = Vec::with_capacity(triangles.len());
        for (triangle, tri) in triangles.iter().enumerate() {
            for &index in tri {
                if index as usize >= positions.len() {
                    return Err(Error::VertexIndexOutOfRange {
                        triangle,
                        index: index as u64,
                        count: positions.len(),
                    });
                }
            }
            for i in 0..3 {
                if tri[i] == tri[(i + 1) % 3] {
                    return Err(Error::RepeatedVertex {
                        triangle,
                        vertex: tri[i],
                    });
                }
            }
            let p = tri.map(|v| points[v as usize]);
            let doubled = (p[1] - p[0]).cross(&(p[2] - p[0])).norm();
            // A flat triangle (see the tolerance's doc) is refused as of zero area.
            if super::quality::is_flat(doubled, &p) {
                return Err(Error::ZeroAreaTriangle {
                    triangle,
                    vertices: *tri,
                });
            }
            areas.push(doubled / 2.0);
            for i in 0..3 {
                let (a, b) = (tri[i], tri[(i + 1) % 3]);
                let uses = edge_uses.entry((a.min(b), a.max(b))).or_default();
                uses.push((triangle, a < b));
                if uses.len() > 2 {
                    return Err(Error::NonManifoldEdge {
                        a: a.min(b),
                        b: a.max(b),
                        triangles: [uses[0].0, uses[1].0, uses[2].0],
                    });
                }
            }
        }
        // Report the first inconsistency in triangle order, so the message is reproducible.
        let mut first_bad: Option<(usize, Error)> = None;
        for (&(a, b), uses) in &edge_uses {
            if uses.len() == 2 && uses[0].1 == uses[1].1 {
                let at = uses[1].0;
                if first_bad.as_ref().is_none_or(|(k, _)| at < *k) {
                    first_bad = Some((
                        at,
                        Error::InconsistentOrientation {
                            a,
                            b,
                            first: uses[0].0,
                            second: uses[1].0,
                        },
                    ));
                }
            }
        }
        if let Some((_, err)) = first_bad {
            return Err(err);
        }
        let mut mesh = Mesh {
            positions: points,
            corner_uvs: uvs.map(|u| u.iter().map(|c| c.map(Point2::from)).collect()),
            triangles: Vec::with_capacity(triangles.len()),
            edges: Vec::with_capacity(triangles.len() * 3 / 2 + 8),
            stars: vec![super::Star::new(); positions.len()],
            seams: (0..positions.len() as u32).map(VertexId).collect(),
            origin_areas: areas,
            revision: super::new_revision(),
        };
        for (i, tri) in triangles.iter().enumerate() {
            let t = TriangleId::from_index(i);
            mesh.attach(t, tri.map(VertexId), OriginId(i as u32), &|_, _| false);
        }
        // What the checks above cannot see — a vertex no triangle uses, a vertex lying
        // inside another triangle's edge (a T-junction) — the conformity check does; a
        // mesh is only ever handed out conformal (found by the OBJ fuzz target).
        mesh.check_conformity()?;
        Ok(mesh)
    }
}
