//! The triangle mesh: vertex, edge and triangle tables with typed ids (thesis Fig. 3.14).
//!
//! This module owns the topology and the rest geometry of the sheet: construction with
//! validation, generators, adjacency, connected components, the edits later stages need
//! (replace a triangle, insert a vertex on an edge, split a vertex along a crack), quality
//! metrics, the conformity check and OBJ I/O. It knows nothing of cutting, FEM or the
//! simulation: those learn of a change through what the edits return.
//!
//! Invariants every public operation keeps (the conformity check tests them):
//! - the three vertices of a triangle are distinct and counter-clockwise about its normal;
//! - `triangle.edges[i]` joins `triangle.vertices[i]` and `triangle.vertices[(i + 1) % 3]`;
//! - the edge table holds exactly the edges of the triangles, each with the one or two
//!   triangles that share it; the vertex stars hold exactly the triangles around each vertex.

mod access;
mod adjacency;
mod area_keeping;
mod build;
mod check;
mod crack_split;
mod delta;
mod edit;
mod flip;
mod generate;
mod ids;
mod moving;
mod obj;
mod quality;
mod slide;
mod snapshot;
mod surface_point;
mod surfaces;
mod topology;
mod validate;

pub use crate::error::Defect;
pub use adjacency::Components;
pub(crate) use area_keeping::{Keep, KeptMove};
pub(crate) use crack_split::Chart;
pub use delta::{MeshDelta, MovedVertex, NewVertex, VertexSource};
pub(crate) use flip::{BentFlip, FlipScope};
pub use ids::{EdgeId, OriginId, TriangleId, VertexId};
pub(crate) use moving::VertexTexture;
pub use obj::ObjInput;
pub use quality::{QualityReport, Stats};
pub use snapshot::MeshData;
pub use surface_point::SurfacePoint;

use nalgebra::{Point2, Point3};

use crate::{Error, Result};

/// Sentinel for "no triangle" in an edge's second slot.
const NO_TRIANGLE: u32 = u32::MAX;

/// What kind of edge an edge is, derived from how many triangles share it and whether a
/// cut made it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EdgeKind {
    /// Shared by two triangles.
    Interior,
    /// On the sheet's outer boundary (one triangle, not made by a cut).
    Boundary,
    /// On a crack: one triangle, the other side of the incision has its own copy.
    Crack,
}

/// A row of the edge table.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Edge {
    /// The two end vertices, smaller id first.
    pub vertices: [VertexId; 2],
    triangles: [u32; 2],
    crack: bool,
}

impl Edge {
    /// The one or two triangles sharing this edge.
    pub fn triangles(&self) -> (TriangleId, Option<TriangleId>) {
        let second = (self.triangles[1] != NO_TRIANGLE).then_some(TriangleId(self.triangles[1]));
        (TriangleId(self.triangles[0]), second)
    }

    /// Interior, boundary or crack.
    pub fn kind(&self) -> EdgeKind {
        if self.triangles[1] != NO_TRIANGLE {
            EdgeKind::Interior
        } else if self.crack {
            EdgeKind::Crack
        } else {
            EdgeKind::Boundary
        }
    }

    /// Whether a cut made this edge (it lies on an incision).
    pub fn is_crack(&self) -> bool {
        self.crack
    }

    /// The triangle across this edge from `t`, if any.
    pub fn other_triangle(&self, t: TriangleId) -> Option<TriangleId> {
        match self.triangles() {
            (a, Some(b)) if a == t => Some(b),
            (a, Some(b)) if b == t => Some(a),
            _ => None,
        }
    }
}

/// A row of the triangle table.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Triangle {
    /// The three vertices, counter-clockwise about the triangle's normal.
    pub vertices: [VertexId; 3],
    /// `edges[i]` joins `vertices[i]` and `vertices[(i + 1) % 3]`.
    pub edges: [EdgeId; 3],
    /// The original element this triangle descends from.
    pub origin: OriginId,
}

/// The triangles around one vertex, inline up to eight, so the star table is one flat
/// array instead of a heap row per vertex: fewer allocations and scattered rows (a clone
/// of the 300 x 300 sheet 2.92 -> 2.48 ms; CHANGELOG.md). Eight, not a grid vertex's six:
/// a vertex on a crossed edge holds the triangles of both sides until the crack opens,
/// and after the refined punch of the 50 x 50 sheet 118 of its 2,716 vertices have seven
/// or eight triangles; at six, a punch spilled about 80 stars to the heap (0.6% of its
/// instructions; a spilled star is one more row to fetch).
type Star = smallvec::SmallVec<[TriangleId; 8]>;

/// A triangle-surface mesh in rest (material) coordinates.
///
/// See the [module docs](self) for the invariants it keeps.
#[derive(Clone)]
pub struct Mesh {
    positions: Vec<Point3<f64>>,
    /// Texture coordinates per triangle corner (in the triangle's vertex order), all or
    /// none: a vertex on a UV seam has different ones in the triangles on either side.
    corner_uvs: Option<Vec<[Point2<f64>; 3]>>,
    triangles: Vec<Triangle>,
    edges: Vec<Edge>,
    stars: Vec<Star>,
    /// Seam rings: each vertex points to the next copy of the same material point (itself
    /// when it was never split), so both sides of a crack can find each other.
    seams: Vec<VertexId>,
    origin_areas: Vec<f64>,
    /// Which state of the tables this is: a number no other mesh or state has had, new
    /// with every edit and kept by a clone (which is the same state). State kept beside
    /// a mesh (the cutter's broad phase and pieces) knows by it that it is still in step.
    /// Not part of the mesh's value: equality ignores it.
    revision: u64,
}

/// The source of [`Mesh::revision`]s: every edit of every mesh draws a new one.
static NEXT_REVISION: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// A revision no mesh state has had yet.
fn new_revision() -> u64 {
    NEXT_REVISION.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl std::fmt::Debug for Mesh {
    /// The tables, without the revision: like equality, the mesh's value (two equal
    /// meshes print alike).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mesh")
            .field("positions", &self.positions)
            .field("corner_uvs", &self.corner_uvs)
            .field("triangles", &self.triangles)
            .field("edges", &self.edges)
            .field("stars", &self.stars)
            .field("seams", &self.seams)
            .field("origin_areas", &self.origin_areas)
            .finish()
    }
}

impl PartialEq for Mesh {
    fn eq(&self, other: &Mesh) -> bool {
        self.positions == other.positions
            && self.corner_uvs == other.corner_uvs
            && self.triangles == other.triangles
            && self.edges == other.edges
            && self.stars == other.stars
            && self.seams == other.seams
            && self.origin_areas == other.origin_areas
    }
}

impl Mesh {
    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Rest positions of all vertices, indexed by [`VertexId`].
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    /// Rest position of one vertex.
    pub(crate) fn pos(&self, v: VertexId) -> Point3<f64> {
        self.positions[v.index()]
    }

    /// Texture coordinates per triangle corner, indexed by [`TriangleId`] (corner `k` is
    /// the triangle's vertex `k`), if the mesh has them. A vertex on a UV seam has
    /// different coordinates in the triangles on either side; cuts and refinement
    /// interpolate each triangle's own.
    pub fn corner_uvs(&self) -> Option<&[[Point2<f64>; 3]]> {
        self.corner_uvs.as_deref()
    }

    /// Whether the mesh carries texture coordinates.
    pub fn has_uvs(&self) -> bool {
        self.corner_uvs.is_some()
    }

    /// The texture coordinate of vertex `v` in triangle `t` (which must use it).
    pub fn uv_at(&self, t: TriangleId, v: VertexId) -> Option<Point2<f64>> {
        let uvs = self.corner_uvs.as_ref()?.get(t.index())?;
        let k = self.triangles[t.index()]
            .vertices
            .iter()
            .position(|&w| w == v)?;
        Some(uvs[k])
    }

    /// Edges whose two triangles give either end different texture coordinates: the
    /// UV seams (0 without texture coordinates).
    pub fn seam_edge_count(&self) -> usize {
        (0..self.edges.len())
            .filter(|&e| self.is_uv_seam(EdgeId::from_index(e)))
            .count()
    }

    /// Whether edge `e` is a UV seam: its two triangles disagree on an end's coordinate.
    pub(crate) fn is_uv_seam(&self, e: EdgeId) -> bool {
        let edge = &self.edges[e.index()];
        let (a, Some(b)) = edge.triangles() else {
            return false;
        };
        edge.vertices
            .iter()
            .any(|&v| self.uv_at(a, v) != self.uv_at(b, v))
    }

    /// Whether the texture coordinates of vertex `v` differ between its triangles.
    pub(crate) fn is_on_uv_seam(&self, v: VertexId) -> bool {
        let star = &self.stars[v.index()];
        let Some(&first) = star.first() else {
            return false;
        };
        let uv = self.uv_at(first, v);
        star.iter().any(|&t| self.uv_at(t, v) != uv)
    }

    /// Set the texture coordinates of slot `t` (appending when `t` is the next slot).
    pub(crate) fn store_corner_uvs(&mut self, t: TriangleId, uv: Option<[Point2<f64>; 3]>) {
        if let (Some(table), Some(uv)) = (&mut self.corner_uvs, uv) {
            if t.index() == table.len() {
                table.push(uv);
            } else {
                table[t.index()] = uv;
            }
        }
    }

    /// The triangle table.
    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles
    }

    /// One triangle.
    pub(crate) fn tri(&self, t: TriangleId) -> &Triangle {
        &self.triangles[t.index()]
    }

    /// The edge table.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// One edge.
    pub(crate) fn edge_row(&self, e: EdgeId) -> &Edge {
        &self.edges[e.index()]
    }

    /// Triangle vertex indices as a flat `u32` list, three per triangle (what a renderer
    /// uploads as an index buffer).
    pub fn indices(&self) -> Vec<u32> {
        self.triangles
            .iter()
            .flat_map(|t| t.vertices.map(|v| v.0))
            .collect()
    }

    /// Reserve room for this many more vertices and triangles, so the edits of a cut do
    /// not reallocate the tables inside a frame. An `Err` naming the count when the room
    /// cannot be had (too large to address, or out of memory); the mesh itself is
    /// unchanged either way (only spare capacity differs).
    pub fn reserve(&mut self, vertices: usize, triangles: usize) -> Result<()> {
        self.positions
            .try_reserve(vertices)
            .map_err(|_| Error::cannot_reserve("vertices", vertices))?;
        if let Some(uvs) = &mut self.corner_uvs {
            uvs.try_reserve(triangles)
                .map_err(|_| Error::cannot_reserve("triangles", triangles))?;
        }
        self.stars
            .try_reserve(vertices)
            .map_err(|_| Error::cannot_reserve("vertices", vertices))?;
        self.seams
            .try_reserve(vertices)
            .map_err(|_| Error::cannot_reserve("vertices", vertices))?;
        self.triangles
            .try_reserve(triangles)
            .map_err(|_| Error::cannot_reserve("triangles", triangles))?;
        self.edges
            .try_reserve(triangles.saturating_mul(3) / 2)
            .map_err(|_| Error::cannot_reserve("triangles", triangles))?;
        Ok(())
    }

    /// Which state of the tables this is (see the field): equal for a mesh and its
    /// clone until either is edited, new after every edit.
    pub(crate) fn revision(&self) -> u64 {
        self.revision
    }

    /// Mark the tables as changed (every edit calls it).
    fn revise(&mut self) {
        self.revision = new_revision();
    }

    /// Every copy of the material point at vertex `v` (the vertex itself included): the
    /// vertices split from one another along cracks. Empty for an id out of range.
    pub fn seam_copies(&self, v: VertexId) -> Vec<VertexId> {
        let mut out = Vec::new();
        if v.index() >= self.seams.len() {
            return out;
        }
        let mut w = v;
        loop {
            out.push(w);
            w = self.seams[w.index()];
            if w == v || out.len() > self.seams.len() {
                return out;
            }
        }
    }

    /// Rest area of the original element `origin` (the denominator of the area ratio).
    pub(crate) fn origin_area_of(&self, origin: OriginId) -> f64 {
        self.origin_areas[origin.index()]
    }

    /// The original elements' mean rest area; `None` for a mesh without triangles.
    pub(crate) fn mean_origin_area(&self) -> Option<f64> {
        (!self.origin_areas.is_empty())
            .then(|| self.origin_areas.iter().sum::<f64>() / self.origin_areas.len() as f64)
    }

    /// Rest (x, y) bounding box of a triangle.
    pub(crate) fn triangle_box(&self, t: TriangleId) -> (Point2<f64>, Point2<f64>) {
        let p = self.triangles[t.index()]
            .vertices
            .map(|v| self.positions[v.index()].xy());
        (p[0].inf(&p[1]).inf(&p[2]), p[0].sup(&p[1]).sup(&p[2]))
    }

    /// The first triangle whose rest shape, seen from +z, is clockwise or flat: none on a
    /// flat sheet or height field whose every triangle faces up (exact orientation).
    pub(crate) fn first_triangle_not_facing_up(&self) -> Option<TriangleId> {
        (0..self.triangles.len())
            .map(TriangleId::from_index)
            .find(|&t| {
                let p = self.triangles[t.index()]
                    .vertices
                    .map(|v| self.positions[v.index()].xy());
                !(crate::geometry::orient2d(&p[0], &p[1], &p[2]) > 0.0)
            })
    }

    /// Rest positions of a triangle's three corners.
    pub(crate) fn corners_of(&self, t: TriangleId) -> [Point3<f64>; 3] {
        self.triangles[t.index()]
            .vertices
            .map(|v| self.positions[v.index()])
    }

    /// Total rest area of the mesh.
    pub fn rest_area(&self) -> f64 {
        // Summed in index order: deterministic, and the same order a fresh mesh uses.
        (0..self.triangles.len())
            .map(|t| self.area_of(TriangleId::from_index(t)))
            .sum()
    }

    pub(crate) fn check_vertex(&self, v: VertexId) -> crate::Result<()> {
        if v.index() < self.positions.len() {
            Ok(())
        } else {
            Err(crate::Error::NoSuchItem {
                kind: "vertex",
                id: v.0,
                count: self.positions.len(),
            })
        }
    }

    pub(crate) fn check_triangle(&self, t: TriangleId) -> crate::Result<()> {
        if t.index() < self.triangles.len() {
            Ok(())
        } else {
            Err(crate::Error::NoSuchItem {
                kind: "triangle",
                id: t.0,
                count: self.triangles.len(),
            })
        }
    }

    pub(crate) fn check_edge(&self, e: EdgeId) -> crate::Result<()> {
        if e.index() < self.edges.len() {
            Ok(())
        } else {
            Err(crate::Error::NoSuchItem {
                kind: "edge",
                id: e.0,
                count: self.edges.len(),
            })
        }
    }
}

#[cfg(test)]
mod check_tests;
#[cfg(test)]
mod edit_tests;
#[cfg(test)]
mod validate_tests;
