//! Edge flips that restore the Delaunay property locally after a refinement split
//! (METHOD.md §3). A flip is only made inside one original element (so every triangle
//! still descends from one element and its area ratio keeps its meaning), never across a
//! crack, and only where the two triangles form a strictly convex quadrilateral.

use nalgebra::{Point2, Point3};

use super::{EdgeId, Mesh, TriangleId, VertexId};
use crate::geometry::{incircle, orient2d};

impl Mesh {
    /// Flip interior edge `e` if the vertex across it lies strictly inside the
    /// circumcircle of the triangle on this side (rest space, exact predicates). Returns
    /// the two triangles (same slots) when it flipped.
    pub(crate) fn flip_if_not_delaunay(&mut self, e: EdgeId) -> Option<[TriangleId; 2]> {
        let edge = *self.edges.get(e.index())?;
        if edge.crack {
            return None;
        }
        let (t1, t2) = edge.triangles();
        let t2 = t2?;
        let (r1, r2) = (self.triangles[t1.index()], self.triangles[t2.index()]);
        if r1.origin != r2.origin {
            return None;
        }
        let [p, q] = edge.vertices;
        let i = (0..3).find(|&i| {
            let (x, y) = (r1.vertices[i], r1.vertices[(i + 1) % 3]);
            (x == p && y == q) || (x == q && y == p)
        })?;
        let (a, b, c) = (
            r1.vertices[i],
            r1.vertices[(i + 1) % 3],
            r1.vertices[(i + 2) % 3],
        );
        let d = *r2.vertices.iter().find(|&&v| v != a && v != b)?;
        if c == d || self.edge_between(c, d).is_some() {
            return None;
        }
        let [pa, pb, pc, pd] = plane_coords([a, b, c, d].map(|v| self.positions[v.index()]));
        if incircle(&pa, &pb, &pc, &pd) <= 0.0
            || orient2d(&pc, &pa, &pd) <= 0.0
            || orient2d(&pd, &pb, &pc) <= 0.0
        {
            return None;
        }
        // Outer edges that are cracks may be deleted and remade by detach/attach (when
        // only one of these two triangles holds them): they must come back as cracks.
        let outer: Vec<(VertexId, VertexId)> = r1
            .edges
            .iter()
            .chain(&r2.edges)
            .filter(|&&f| f != e && self.edges[f.index()].crack)
            .map(|&f| {
                let [x, y] = self.edges[f.index()].vertices;
                (x, y)
            })
            .collect();
        let hint = move |x: VertexId, y: VertexId| outer.contains(&(x.min(y), x.max(y)));
        self.detach(t1);
        self.detach(t2);
        self.attach(t1, [c, a, d], r1.origin, &hint);
        self.attach(t2, [d, b, c], r1.origin, &hint);
        Some([t1, t2])
    }
}

/// Coordinates of four coplanar rest points in their plane. A flat sheet (all z equal)
/// uses (x, y) exactly, so the predicates judge the very numbers the mesh stores;
/// otherwise an isometry of the plane of the first three.
fn plane_coords(p: [Point3<f64>; 4]) -> [Point2<f64>; 4] {
    if p.iter().all(|x| x.z == p[0].z) {
        return p.map(|x| Point2::new(x.x, x.y));
    }
    let u = (p[1] - p[0]).normalize();
    let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let w = n.cross(&u).normalize();
    p.map(|x| Point2::new((x - p[0]).dot(&u), (x - p[0]).dot(&w)))
}
