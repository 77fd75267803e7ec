//! The change record: what an edit of the mesh changed, in terms a reader of the mesh
//! needs (FEM updates its matrices from it, a simulation carries its state through it).
//! The cut and the refinement produce it; the mesh knows nothing of either.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::{TriangleId, VertexId};

/// Where a new vertex came from.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum VertexSource {
    /// A crossing on the edge between `a` and `b`, at parameter `s` from `a`.
    OnEdge {
        /// First end.
        a: VertexId,
        /// Second end.
        b: VertexId,
        /// Parameter from `a`.
        s: f64,
    },
    /// A point inside the triangle with these corners, at these barycentric coordinates.
    Inside {
        /// The triangle's corners.
        corners: [VertexId; 3],
        /// Barycentric coordinates.
        bary: [f64; 3],
    },
    /// A copy of `from` made when the crack opened (same position and attributes).
    SplitFrom {
        /// The vertex it was split from.
        from: VertexId,
    },
}

/// A vertex an edit created.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NewVertex {
    /// Its id.
    pub id: VertexId,
    /// Where it came from.
    pub source: VertexSource,
}

/// An existing vertex an edit moved in rest space (the cut's node snapping, or the
/// refinement's smoothing).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MovedVertex {
    /// Its id.
    pub id: VertexId,
    /// Three corners of a triangle around it just before the move, in whose rest
    /// positions then (after the moves listed before this one) its new rest position
    /// has barycentric coordinates `bary`: a simulation carries the move through the
    /// sheet's deformation by them.
    pub corners: [VertexId; 3],
    /// Barycentric coordinates of the new rest position over `corners`.
    pub bary: [f64; 3],
    /// How far the new rest position lies off the corners' triangle, along its unit
    /// normal (in corner order): 0 for a move within the surface; a curved star's move
    /// is lifted off it to keep the star's area (docs/method.md §1).
    #[serde(default)]
    pub normal_offset: f64,
}

impl MovedVertex {
    /// Where the move puts the vertex in `positions` (the rest positions just before the
    /// move, or a simulation's deformed ones): the point with the move's barycentric
    /// coordinates over its corners there, lifted by its offset along their triangle's
    /// unit normal there. `None` for a corner outside `positions`, or an offset on
    /// corners whose triangle has no normal there.
    pub fn carried(&self, positions: &[Point3<f64>]) -> Option<Point3<f64>> {
        let c = self.corners.map(|u| positions.get(u.index()).copied());
        let [Some(a), Some(b), Some(c)] = c else {
            return None;
        };
        super::area_keeping::lifted([a, b, c], self.bary, self.normal_offset)
    }
}

/// What changed in the mesh: enough for FEM to update its matrices incrementally.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshDelta {
    /// Triangles whose rows changed (replaced slots and triangles that took a vertex copy)
    /// or were appended, in id order. Their old contributions must be removed and new ones
    /// added.
    pub changed_triangles: Vec<TriangleId>,
    /// The triangle count before the cut: ids at or above it are new.
    pub triangles_before: usize,
    /// The vertex count before the cut: ids at or above it are new.
    pub vertices_before: usize,
    /// The new vertices, in id order.
    pub new_vertices: Vec<NewVertex>,
    /// Existing vertices whose rest position moved (node snapping), in the order they
    /// were moved (the order in which to carry them), before any new vertex was made.
    pub moved_vertices: Vec<MovedVertex>,
    /// Vertices the refinement's smoothing moved in rest space, in the order moved, after
    /// every new vertex was made: carry them after placing the new vertices (their
    /// corners may be new vertices).
    #[serde(default)]
    pub smoothed_vertices: Vec<MovedVertex>,
}
