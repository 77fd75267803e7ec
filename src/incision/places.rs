//! The vocabulary of the incision: where on the mesh a point of the crack lies (a vertex,
//! an edge and its parameter, or a triangle and barycentric coordinates), the events a
//! path makes there, and how near two places must be to be one.

use nalgebra::Point2;

use crate::mesh::{EdgeId, Mesh, TriangleId, VertexId};

/// Where on the mesh a point of the incision lies.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) enum Place {
    /// At an existing vertex.
    Vertex(VertexId),
    /// On an edge, at parameter `s` from its first vertex (strictly inside).
    Edge { edge: EdgeId, s: f64 },
    /// Strictly inside a triangle, with barycentric coordinates in its vertex order.
    Inside {
        triangle: TriangleId,
        bary: [f64; 3],
    },
}

/// One event along a path: the path meets the mesh at `place`.
#[derive(Copy, Clone, Debug)]
pub(super) struct Event {
    /// Global path parameter: segment index plus the parameter on it.
    pub g: f64,
    /// Where.
    pub place: Place,
    /// Its position in material space.
    pub point: Point2<f64>,
}

/// Events of each path, ordered along it.
pub(super) type Events = Vec<Vec<Event>>;

/// Material-space (rest x, y) position of a vertex.
pub(super) fn xy(mesh: &Mesh, v: VertexId) -> Point2<f64> {
    mesh.pos(v).xy()
}

/// A point of a path: (path, segment, parameter on the segment).
pub(super) type PathPoint = (usize, usize, f64);

/// A point within this fraction of an edge's length from the edge lies on it: the
/// conformity check's hanging-node tolerance, so what the incision puts on an edge the
/// check sees there. In barycentric terms (relative to the triangle) the same bound
/// decides "on the triangle's boundary".
pub(super) const ON_EDGE: f64 = 1e-9;

/// A path point (a polyline corner, a subdivision or curvature point) closer than this
/// fraction of its triangle's longest edge to one of the edges is on that edge (or
/// dropped): the sliver it would make is one no triangulation resolves, and the path
/// crosses that edge right beside it (an event of its own), so the chords past it move
/// by no more than that. A path that crosses an edge and comes back across it straying
/// no further than this from it runs along the edge there.
pub(super) const NEAR_EDGE_POINT: f64 = 1e-7;

/// Two events of one path closer than this in its global parameter are one passage (a
/// vertex every edge around it reports).
pub(super) const SAME_PARAMETER: f64 = 1e-9;

/// Two points closer than this, relative to `1 + |p|`, are one to rounding; a barycentric
/// coordinate within it of 0 or 1 puts a point on the boundary exactly.
pub(super) const ROUNDING: f64 = 1e-12;

/// A crossing that lies closer to an end of its edge than this fraction of the edge's
/// length, once snapping is done, is taken as that end. A point nearer a vertex than
/// this would stand beside it on the crack and make a triangle of less than about
/// `fraction²` of its neighbours' area, or one as flat as `fraction`, that no bisection
/// can mend: the vertex is one that snapping may not move (on an earlier crack, whose
/// own crossing lies a rounding error off the new path's; on the outline; pinned) or
/// was not allowed to (snapping off, or the move would harm its star).
const VERTEX_MERGE_OF_EDGE: f64 = 1e-3;

/// ... and never farther from the crossing than this fraction of the chordal tolerance:
/// the crack then passes through the vertex that far off the path, inside the margin
/// every chord keeps (a chord is subdivided down to nine tenths of the tolerance).
pub(super) const VERTEX_MERGE_OF_TOLERANCE: f64 = 0.05;

/// ... but on an edge much shorter than the sheet's own (one an earlier cut or its
/// refinement made), a crossing this near a vertex, as a fraction of the chordal
/// tolerance, is taken as the vertex too: the triangle it would make is near-zero beside
/// the sheet's elements, not just beside that edge (a cut through where an earlier one
/// crossed, 2e-6 off that crack's chord on an edge 3e-4 long, cut out a triangle of 4e-9
/// of the mean element: proptest). With the default tolerance (a twentieth of the mean
/// edge) this is three quarters of a thousandth of the mean edge: below the edge
/// fraction's reach on every edge of a grid sheet (its shortest, the legs, are 0.88 of
/// the mean), so an uncut sheet's cuts are as without it.
const VERTEX_MERGE_FLOOR_OF_TOLERANCE: f64 = 0.015;

/// ... and never more than this fraction of the edge, so a short edge keeps its length.
const VERTEX_MERGE_MAX_OF_EDGE: f64 = 0.1;

/// How near a vertex the path's turn may take it beside a passage through that vertex,
/// for a crossing of an edge of length `len` there to be part of the passage: at most
/// [`VERTEX_MERGE_MAX_OF_EDGE`] of the edge and [`VERTEX_MERGE_OF_TOLERANCE`] of the
/// chordal tolerance (the crack then cuts that corner of the path inside the margin
/// every chord keeps).
pub(super) fn beside_passage_reach(len: f64, tol: f64) -> f64 {
    (VERTEX_MERGE_MAX_OF_EDGE * len).min(VERTEX_MERGE_OF_TOLERANCE * tol)
}

/// How near an outline vertex a crossing of an edge inside the sheet may come before the
/// path is taken to pass through that vertex, as a fraction of the edge: the crack would
/// touch the outline there, which the path does not, and cut off a piece (or reach the
/// border) where the path stays inside (a stroke running 3e-4 inside the border, a
/// thirtieth of the chordal tolerance, was taken through a border vertex beside it and
/// cut a sliver off: proptest). A merge for the triangle's shape is no reason to change
/// the pieces; within this the two places are one to the geometry's own precision.
const OUTLINE_VERTEX_MERGE_OF_EDGE: f64 = NEAR_EDGE_POINT;

/// The reach of [`merge_reach`] (or another merge's `reach`) for a crossing of `edge`, of
/// length `len`, to be taken as its end `v`: unchanged, except for an outline vertex
/// from an edge inside the sheet ([`OUTLINE_VERTEX_MERGE_OF_EDGE`]). A crossing of an
/// outline edge merges as before: the path reaches the outline there anyway.
pub(super) fn reach_into_vertex(
    mesh: &Mesh,
    edge: EdgeId,
    v: VertexId,
    len: f64,
    reach: f64,
) -> f64 {
    let inside = mesh.edge_row(edge).triangles().1.is_some();
    if inside && mesh.is_on_outline(v) {
        reach.min(OUTLINE_VERTEX_MERGE_OF_EDGE * len)
    } else {
        reach
    }
}

/// How near a vertex, or an edge, a point of the crack may come before it is taken to
/// be on it, for an edge of length `len` (see [`VERTEX_MERGE_OF_EDGE`],
/// [`VERTEX_MERGE_OF_TOLERANCE`], [`VERTEX_MERGE_FLOOR_OF_TOLERANCE`] and
/// [`VERTEX_MERGE_MAX_OF_EDGE`]).
pub(super) fn merge_reach(len: f64, tol: f64) -> f64 {
    (VERTEX_MERGE_OF_EDGE * len)
        .max((VERTEX_MERGE_FLOOR_OF_TOLERANCE * tol).min(VERTEX_MERGE_MAX_OF_EDGE * len))
        .min(VERTEX_MERGE_OF_TOLERANCE * tol)
}

/// The vertex or edge of triangle `t` that a point with these barycentric coordinates
/// lies on, if it lies on the boundary to rounding ([`ROUNDING`]).
pub(super) fn boundary_place(mesh: &Mesh, t: TriangleId, bary: &[f64; 3]) -> Option<Place> {
    let tri = mesh.tri(t);
    if let Some(k) = (0..3).find(|&k| bary[k] > 1.0 - ROUNDING) {
        return Some(Place::Vertex(tri.vertices[k]));
    }
    let zero: Vec<usize> = (0..3).filter(|&k| bary[k].abs() < ROUNDING).collect();
    if zero.len() != 1 {
        return None;
    }
    // Side k joins vertices k and k + 1 and is opposite vertex k + 2.
    let k = (zero[0] + 1) % 3;
    let local = bary[(k + 1) % 3] / (bary[k] + bary[(k + 1) % 3]);
    let edge = tri.edges[k];
    let s = if mesh.edge_row(edge).vertices[0] == tri.vertices[k] {
        local
    } else {
        1.0 - local
    };
    (s > 0.0 && s < 1.0).then_some(Place::Edge { edge, s })
}

/// A place as a key of exact equality (by its coordinates' bits), for maps of places.
pub(super) type PlaceKey = (u8, u32, [u64; 3]);

/// The key of a place.
pub(super) fn place_key(p: &Place) -> PlaceKey {
    match p {
        Place::Vertex(v) => (0, v.0, [0; 3]),
        Place::Edge { edge, s } => (1, edge.0, [s.to_bits(), 0, 0]),
        Place::Inside { triangle, bary } => (2, triangle.0, bary.map(f64::to_bits)),
    }
}
