//! Serde for the mesh: its tables exactly as they are (ids included), so a saved and
//! reloaded mesh is equal to the original and every later operation sees the same ids in
//! the same order. Loading validates everything before building anything; a bad file is
//! an error naming the offending item, never a panic or a mesh that breaks later.

use nalgebra::{Point2, Point3};
use serde::{Deserialize, Serialize};

use super::{Edge, EdgeId, Mesh, NO_TRIANGLE, OriginId, Triangle, TriangleId, VertexId};
use crate::{Error, Result};

/// The serialised form of a [`Mesh`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshData {
    /// Rest positions.
    pub positions: Vec<[f64; 3]>,
    /// Texture coordinates per triangle corner, if the mesh has them.
    pub corner_uvs: Option<Vec<[[f64; 2]; 3]>>,
    /// Triangles: vertices, edges, origin.
    pub triangles: Vec<([u32; 3], [u32; 3], u32)>,
    /// Edges: sorted vertices, triangle slots (`u32::MAX` for none), crack flag.
    pub edges: Vec<([u32; 2], [u32; 2], bool)>,
    /// Each vertex's star, in stored order.
    pub stars: Vec<Vec<u32>>,
    /// Seam rings: the next copy of each vertex's material point.
    pub seams: Vec<u32>,
    /// Area of each original element.
    pub origin_areas: Vec<f64>,
}

impl From<&Mesh> for MeshData {
    fn from(m: &Mesh) -> MeshData {
        MeshData {
            positions: m.positions.iter().map(|p| [p.x, p.y, p.z]).collect(),
            corner_uvs: m
                .corner_uvs
                .as_ref()
                .map(|uv| uv.iter().map(|c| c.map(|p| [p.x, p.y])).collect()),
            triangles: m
                .triangles
                .iter()
                .map(|t| (t.vertices.map(|v| v.0), t.edges.map(|e| e.0), t.origin.0))
                .collect(),
            edges: m
                .edges
                .iter()
                .map(|e| (e.vertices.map(|v| v.0), e.triangles, e.crack))
                .collect(),
            stars: m
                .stars
                .iter()
                .map(|s| s.iter().map(|t| t.0).collect())
                .collect(),
            seams: m.seams.iter().map(|v| v.0).collect(),
            origin_areas: m.origin_areas.clone(),
        }
    }
}

impl From<Mesh> for MeshData {
    fn from(m: Mesh) -> MeshData {
        MeshData::from(&m)
    }
}

impl TryFrom<MeshData> for Mesh {
    type Error = Error;

    fn try_from(d: MeshData) -> Result<Mesh> {
        d.check_ranges()?;
        let mesh = Mesh {
            positions: d.positions.iter().map(|p| Point3::from(*p)).collect(),
            corner_uvs: d
                .corner_uvs
                .map(|uv| uv.iter().map(|c| c.map(Point2::from)).collect()),
            triangles: d
                .triangles
                .iter()
                .map(|(v, e, o)| Triangle {
                    vertices: v.map(VertexId),
                    edges: e.map(EdgeId),
                    origin: OriginId(*o),
                })
                .collect(),
            edges: d
                .edges
                .iter()
                .map(|(v, t, crack)| Edge {
                    vertices: v.map(VertexId),
                    triangles: *t,
                    crack: *crack,
                })
                .collect(),
            stars: d
                .stars
                .iter()
                .map(|s| s.iter().map(|&t| TriangleId(t)).collect())
                .collect(),
            seams: d.seams.iter().map(|&v| VertexId(v)).collect(),
            origin_areas: d.origin_areas,
            revision: super::new_revision(),
        };
        mesh.check_conformity()?;
        Ok(mesh)
    }
}

impl MeshData {
    /// Every id in range, every number finite, seams a permutation: what the conformity
    /// check needs to run without indexing out of bounds.
    fn check_ranges(&self) -> Result<()> {
        let (nv, ne, nt, no) = (
            self.positions.len(),
            self.edges.len(),
            self.triangles.len(),
            self.origin_areas.len(),
        );
        let bad = |item: String, reason: &str| Err(Error::field(item, reason.to_string()));
        for (v, p) in self.positions.iter().enumerate() {
            if p.iter().any(|c| !c.is_finite()) {
                return bad(format!("positions[{v}]"), "must be finite");
            }
        }
        if let Some(uv) = &self.corner_uvs {
            if uv.len() != self.triangles.len() {
                return bad(
                    "corner_uvs".into(),
                    "needs three texture coordinates per triangle",
                );
            }
            if let Some(t) = uv
                .iter()
                .position(|c| c.iter().flatten().any(|x| !x.is_finite()))
            {
                return bad(format!("corner_uvs[{t}]"), "must be finite");
            }
        }
        for (t, (v, e, o)) in self.triangles.iter().enumerate() {
            if v.iter().any(|&x| x as usize >= nv)
                || e.iter().any(|&x| x as usize >= ne)
                || *o as usize >= no
            {
                return bad(
                    format!("triangles[{t}]"),
                    "names a vertex, edge or origin out of range",
                );
            }
        }
        for (e, (v, t, _)) in self.edges.iter().enumerate() {
            if v.iter().any(|&x| x as usize >= nv)
                || t.iter().any(|&x| x != NO_TRIANGLE && x as usize >= nt)
            {
                return bad(
                    format!("edges[{e}]"),
                    "names a vertex or triangle out of range",
                );
            }
        }
        if self.stars.len() != nv {
            return bad("stars".into(), "needs one star per vertex");
        }
        for (v, s) in self.stars.iter().enumerate() {
            if s.iter().any(|&t| t as usize >= nt) {
                return bad(format!("stars[{v}]"), "names a triangle out of range");
            }
        }
        if self.seams.len() != nv {
            return bad("seams".into(), "needs one entry per vertex");
        }
        let mut seen = vec![false; nv];
        for (v, &next) in self.seams.iter().enumerate() {
            if next as usize >= nv || std::mem::replace(&mut seen[next as usize], true) {
                return bad(
                    format!("seams[{v}]"),
                    "seam rings must be a permutation of the vertices",
                );
            }
        }
        if let Some(o) = self
            .origin_areas
            .iter()
            .position(|a| !(a.is_finite() && *a > 0.0))
        {
            return bad(format!("origin_areas[{o}]"), "must be positive and finite");
        }
        Ok(())
    }
}

impl Serialize for Mesh {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        MeshData::from(self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Mesh {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Mesh, D::Error> {
        let data = MeshData::deserialize(d)?;
        Mesh::try_from(data).map_err(serde::de::Error::custom)
    }
}
