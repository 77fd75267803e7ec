//! Edge flips that restore the Delaunay property locally after a cut and after a
//! refinement split (docs/method.md §3). A flip is never made across a crack, only where the
//! two triangles form a strictly convex quadrilateral, and across two original elements
//! only where both lie in one plane (to a sine of 1e-12: a flat region of any surface,
//! in any orientation, where the flip keeps the rest surface; on a curved one it would
//! not), unless the caller lets a flip move the surface by a small fraction of the edge
//! (a cut that already lets snapping change the surface near the crack: a cap, a
//! triangle whose apex lies a hair from its long edge, is then flipped away across a
//! bend, which moves the surface by about the apex's height, and changes the area by up
//! to one and a half times that height times the edge: the flip reports it, and the
//! refinement gives it back). Two triangles of one element count as one plane unless a
//! curved star's lifted vertex took them out of it (the flip would change the area).
//! Each new triangle keeps the origin of
//! the slot it fills, so its area ratio still compares it with an element of about its
//! neighbourhood's size.

use nalgebra::{Point2, Point3};

use super::{EdgeId, Mesh, TriangleId, VertexId};
use crate::geometry::{clearly_incircle, orient2d};

impl Mesh {
    /// Flip interior edge `e` if the vertex across it lies clearly inside the
    /// circumcircle of the triangle on this side (rest space; a near-tie is no reason to
    /// flip, see [`clearly_incircle`]; the convexity that makes the flip valid is exact). Returns
    /// the two triangles (same slots) when it flipped. Across two original elements that
    /// do not lie in one plane, only when one is a cap whose apex lies within `bend`
    /// times the edge's length of it ([`bend_of_flip`]; 0: never), judged in the plane
    /// that fits both triangles; such a flip is added to `bent` with the rest area it
    /// changed.
    pub(crate) fn flip_if_not_delaunay(
        &mut self,
        e: EdgeId,
        bend: f64,
        bent: &mut Vec<BentFlip>,
    ) -> Option<[TriangleId; 2]> {
        let edge = *self.edges.get(e.index())?;
        // Never across a crack, nor across a UV seam (the flipped edge would join two
        // charts of the texture).
        if edge.crack || self.is_uv_seam(e) {
            return None;
        }
        let (t1, t2) = edge.triangles();
        let t2 = t2?;
        let (r1, r2) = (self.triangles[t1.index()], self.triangles[t2.index()]);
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
        let corners = [a, b, c, d].map(|v| self.positions[v.index()]);
        let area_change = flip_area_change(&corners);
        // Two triangles of one original element lie in its plane, unless a curved
        // star's move lifted a corner off it (area_keeping.rs): then the flip changes
        // the area as one across a bend does.
        let [pa, pb, pc, pd] = corners;
        let within_rounding = area_change.abs()
            <= FLAT_FLIP_AREA_ROUNDING * ((pb - pa).norm_squared() + (pd - pc).norm_squared());
        let flat = (r1.origin == r2.origin && within_rounding) || coplanar(&corners);
        if !flat && !(bend_of_flip(&corners) <= bend) {
            return None;
        }
        let [pa, pb, pc, pd] = if flat {
            plane_coords(corners)
        } else {
            fitted_plane_coords(corners)
        };
        if !clearly_incircle(&pa, &pb, &pc, &pd)
            || orient2d(&pc, &pa, &pd) <= 0.0
            || orient2d(&pd, &pb, &pc) <= 0.0
            // The new triangles must not be flat where the conformity check measures
            // them (an exact orientation can be positive where their areas underflow).
            || self.is_flat_corners([corners[2], corners[0], corners[3]])
            || self.is_flat_corners([corners[3], corners[1], corners[2]])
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
        // Not a seam: each of the four corners has one coordinate in both triangles.
        let uv = |v: VertexId| {
            self.uv_at(t1, v)
                .or_else(|| self.uv_at(t2, v))
                .unwrap_or_else(Point2::origin)
        };
        let uvs = self
            .corner_uvs
            .is_some()
            .then(|| ([c, a, d].map(uv), [d, b, c].map(uv)));
        if !flat {
            bent.push(BentFlip {
                corners: [a, b, c, d],
                area_change,
            });
        }
        self.detach(t1);
        self.detach(t2);
        self.attach(t1, [c, a, d], r1.origin, &hint);
        self.attach(t2, [d, b, c], r2.origin, &hint);
        self.store_corner_uvs(t1, uvs.map(|u| u.0));
        self.store_corner_uvs(t2, uvs.map(|u| u.1));
        Some([t1, t2])
    }
}

/// A flip across a bend: the four corners of its quadrilateral (the old diagonal's ends
/// first) and the rest area it changed (new less old), which the refinement gives back.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct BentFlip {
    pub corners: [VertexId; 4],
    pub area_change: f64,
}

/// A flip of two triangles of one original element changing the area by no more than
/// this fraction of its squared diagonals changes it by rounding alone (however thin the
/// triangles): they lie in the element's plane.
const FLAT_FLIP_AREA_ROUNDING: f64 = 1e-14;

/// The area of the triangle with corners `p`.
fn triangle_area(p: [Point3<f64>; 3]) -> f64 {
    0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm()
}

/// The rest area flipping the diagonal of quadrilateral `corners` (triangles `(a, b, c)`
/// and `(b, a, d)` made `(c, a, d)` and `(d, b, c)`) changes, new less old.
fn flip_area_change(corners: &[Point3<f64>; 4]) -> f64 {
    let [a, b, c, d] = *corners;
    triangle_area([c, a, d]) + triangle_area([d, b, c])
        - triangle_area([a, b, c])
        - triangle_area([b, a, d])
}

/// Two triangles whose normals' angle has a sine below this lie in one plane for a flip
/// across two original elements: the flip then changes the rest surface's area by about
/// the square of it, far below rounding.
const COPLANAR_SINE: f64 = 1e-12;

/// Whether triangles `(a, b, c)` and `(b, a, d)` (`corners` in that order) lie in one
/// plane, facing the same way, within [`COPLANAR_SINE`]. On a flat sheet in z = const both
/// normals are exactly along z.
fn coplanar(corners: &[Point3<f64>; 4]) -> bool {
    let [a, b, c, d] = corners;
    let n1 = (b - a).cross(&(c - a));
    let n2 = (a - b).cross(&(d - b));
    n1.dot(&n2) > 0.0 && n1.cross(&n2).norm() <= COPLANAR_SINE * n1.norm() * n2.norm()
}

/// How far flipping the diagonal of quadrilateral `corners` (triangles `(a, b, c)` and
/// `(b, a, d)`) can move the surface when one of the two is a cap (its apex a hair from
/// the diagonal), relative to the diagonal's length: the lower apex's height. The new
/// triangles then lie within that height of the other triangle split at the apex's foot,
/// so the surface moves by no more, and the area by at most one and a half times that
/// height times the diagonal, however sharp the bend.
fn bend_of_flip(corners: &[Point3<f64>; 4]) -> f64 {
    let [a, b, c, d] = corners;
    let length = (b - a).norm();
    let height = |apex: &Point3<f64>| (b - a).cross(&(apex - a)).norm() / length;
    height(c).min(height(d)) / length
}

/// Coordinates of four rest points that do not lie in one plane, in the plane through
/// the diagonal `a`-`b` facing the two triangles' summed normal (each weighted by its
/// area, so a cap's barely defined plane counts for nothing).
fn fitted_plane_coords(p: [Point3<f64>; 4]) -> [Point2<f64>; 4] {
    let [a, b, c, d] = p;
    let normal = (b - a).cross(&(c - a)) + (a - b).cross(&(d - b));
    let u = (b - a).normalize();
    let w = normal.cross(&u).normalize();
    p.map(|x| Point2::new((x - a).dot(&u), (x - a).dot(&w)))
}

/// Which interior edges Lawson's flips start from.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum FlipScope {
    /// Edges inside one original element (both triangles descend from it), and only
    /// those: the conditional Delaunay triangulation of the cut, which never flips an
    /// element's own edges (they are its constraints, as the crack is).
    WithinElements,
    /// Edges between two original elements first, then any edge a flip makes: the
    /// refinement's repair of edges the per-triangle triangulations never saw.
    BetweenElements,
}

impl Mesh {
    /// Lawson's flips over the edges of the triangles in `region` (see [`FlipScope`]),
    /// until every candidate is locally Delaunay; a flipped pair's edges become
    /// candidates. Only an edge of a triangle in `region` is flipped, which keeps the
    /// flips near the cut on a mesh that is not Delaunay elsewhere: between elements the
    /// region is the handed-in set, within elements it grows by each flipped pair (the
    /// elements bound it). `bend`: as for [`Mesh::flip_if_not_delaunay`]; each flip across
    /// a bend is added to `bent`. Returns each flipped pair.
    pub(crate) fn lawson_flips(
        &mut self,
        region: &[TriangleId],
        scope: FlipScope,
        bend: f64,
        bent: &mut Vec<BentFlip>,
    ) -> Vec<[TriangleId; 2]> {
        let mut region: Vec<TriangleId> = region.to_vec();
        region.sort_unstable();
        region.dedup();
        let same_origin = |mesh: &Mesh, e: EdgeId| match mesh.edges[e.index()].triangles() {
            (t1, Some(t2)) => mesh.tri(t1).origin == mesh.tri(t2).origin,
            _ => false,
        };
        let starts = |mesh: &Mesh, e: EdgeId| match scope {
            FlipScope::WithinElements => same_origin(mesh, e),
            FlipScope::BetweenElements => {
                mesh.edges[e.index()].triangles().1.is_some() && !same_origin(mesh, e)
            }
        };
        // Edges by their end vertices: a flip deletes and renumbers edges (the diagonal,
        // and edges held by one triangle, are deleted and made again).
        let mut pending: Vec<[VertexId; 2]> = region
            .iter()
            .flat_map(|&t| self.tri(t).edges)
            .filter(|&e| starts(self, e))
            .map(|e| self.edges[e.index()].vertices)
            .collect();
        pending.sort_unstable();
        pending.dedup();
        // Each flip strictly raises the triangulation's sorted angle vector, so this
        // bound only guards the time, never the result in practice.
        let bound = 4 * pending.len() + 64;
        let mut flipped = Vec::new();
        while let Some([a, b]) = pending.pop() {
            if flipped.len() >= bound {
                break;
            }
            let Some(e) = self.edge_between(a, b) else {
                continue;
            };
            if scope == FlipScope::WithinElements && !same_origin(self, e) {
                continue;
            }
            let (t1, t2) = self.edges[e.index()].triangles();
            let in_region = |t: TriangleId| region.binary_search(&t).is_ok();
            if !(in_region(t1) || t2.is_some_and(in_region)) {
                continue;
            }
            if let Some(pair) = self.flip_if_not_delaunay(e, bend, bent) {
                // Inside elements a flipped triangle joins the region, so the edges it
                // now has are flipped in turn (an element's triangles outside the cut's
                // region are one flip away from it; the element bounds the flips).
                if scope == FlipScope::WithinElements {
                    for t in pair {
                        if let Err(at) = region.binary_search(&t) {
                            region.insert(at, t);
                        }
                    }
                }
                flipped.push(pair);
                for t in pair {
                    let row = self.tri(t);
                    pending.extend(row.edges.map(|f| self.edges[f.index()].vertices));
                }
            }
        }
        flipped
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Two elements (two origins) over a thin quadrilateral whose diagonal is the long
    /// one: far from Delaunay. `lift` raises the vertex across the diagonal.
    fn thin_pair(lift: f64) -> (Mesh, EdgeId) {
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 0.1, 0.0],
            [0.5, -0.1, lift],
        ];
        let mesh = Mesh::from_indexed(&positions, &[[0, 1, 2], [1, 0, 3]]).unwrap();
        let e = mesh.edge_between(VertexId(0), VertexId(1)).unwrap();
        (mesh, e)
    }

    #[test]
    fn a_flat_pair_of_elements_flips_across_their_shared_edge() {
        let (mut mesh, e) = thin_pair(0.0);
        let area = mesh.rest_area();
        assert!(mesh.flip_if_not_delaunay(e, 0.0, &mut Vec::new()).is_some());
        assert!(mesh.edge_between(VertexId(2), VertexId(3)).is_some());
        assert!(mesh.is_conformal());
        assert!((mesh.rest_area() - area).abs() <= 1e-15);
        // Each slot keeps its origin.
        assert_eq!(mesh.triangle(TriangleId(0)).unwrap().origin.0, 0);
        assert_eq!(mesh.triangle(TriangleId(1)).unwrap().origin.0, 1);
    }

    #[test]
    fn elements_not_in_one_plane_are_never_flipped_across() {
        // Flipping would change the rest surface.
        let (mut mesh, e) = thin_pair(0.05);
        assert!(mesh.flip_if_not_delaunay(e, 0.0, &mut Vec::new()).is_none());
        // Neither is a cap, so no bend allowance lets them flip either.
        assert!(
            mesh.flip_if_not_delaunay(e, 1e-2, &mut Vec::new())
                .is_none()
        );
    }

    #[test]
    fn a_cap_across_a_bend_flips_only_when_the_caller_allows_its_height() {
        // Triangle (0, 1, 2) is a cap, its apex 1e-3 above the diagonal; the other
        // triangle is bent 30 degrees down from its plane.
        let drop = 0.5 * 30f64.to_radians().tan();
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1e-3, 0.0],
            [0.5, -0.5, -drop],
        ];
        let mesh = Mesh::from_indexed(&positions, &[[0, 1, 2], [1, 0, 3]]).unwrap();
        let e = mesh.edge_between(VertexId(0), VertexId(1)).unwrap();
        let mut kept = mesh.clone();
        assert!(kept.flip_if_not_delaunay(e, 0.0, &mut Vec::new()).is_none());
        assert!(
            kept.flip_if_not_delaunay(e, 5e-4, &mut Vec::new())
                .is_none(),
            "higher than allowed"
        );
        let mut flipped = mesh.clone();
        assert!(
            flipped
                .flip_if_not_delaunay(e, 1e-2, &mut Vec::new())
                .is_some()
        );
        assert!(flipped.edge_between(VertexId(2), VertexId(3)).is_some());
        assert!(flipped.is_conformal());
        // The area changes by at most one and a half times the height times the edge.
        let change = (flipped.rest_area() - mesh.rest_area()).abs();
        assert!(change <= 1.5 * 1e-3 * 1.0, "area change {change:e}");
    }

    #[test]
    fn a_near_tie_is_no_reason_to_flip() {
        // The fourth corner a hair inside the circle through the other three.
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0 - 1e-15, 0.0],
        ];
        let p = |i: usize| Point2::new(positions[i][0], positions[i][1]);
        assert!(crate::geometry::incircle(&p(0), &p(1), &p(2), &p(3)) > 0.0);
        let mut mesh = Mesh::from_indexed(&positions, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        let e = mesh.edge_between(VertexId(0), VertexId(2)).unwrap();
        assert!(mesh.flip_if_not_delaunay(e, 0.0, &mut Vec::new()).is_none());
    }
}
