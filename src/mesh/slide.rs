//! Sliding a vertex along one of its edges onto a surface cut (the node snapping of
//! blades, screen strokes, surface polylines and texture-space paths): the vertex stays
//! on the surface, and on the outline when it lies there.

use nalgebra::Point3;

use super::moving::FLAT_STAR_SINE;
use super::{Mesh, TriangleId, VertexId};
use crate::{Error, Result};

/// An outline vertex whose outline turns by less than this many degrees there (a
/// tube's rim of 40 vertices turns by 9) may slide along the outline when curved
/// stars may; a sharper turn is a corner, which keeps its place.
pub(crate) const OUTLINE_SLIDE_MAX_TURN_DEGREES: f64 = 30.0;

/// Where a vertex sliding along an edge lies relative to the outline.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Outline {
    /// Inside the surface: its star is closed.
    Inside,
    /// On the outline, sliding along a straight piece of it.
    Straight,
    /// On the outline, sliding along an outline edge where the outline bends gently.
    Bent,
}

/// The smallest angle of a triangle with these corners, in radians.
fn smallest_angle(c: [Point3<f64>; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let (u, w) = (c[(i + 1) % 3] - c[i], c[(i + 2) % 3] - c[i]);
            u.cross(&w).norm().atan2(u.dot(&w))
        })
        .fold(f64::INFINITY, f64::min)
}

impl Mesh {
    /// Slide vertex `v` the fraction `t` of the way along its edge to `w`, inside its
    /// star. When the star is flat (its triangles in one plane, in any orientation) the
    /// surface and its area stay as they were; a curved star is slid only when
    /// `allow_curved_star` says so, and then the new position lies on the surface (on the
    /// edge) but the star's other triangles turn about their far edges, so the surface
    /// and its area change near `v`. A vertex of the outline slides only along an outline
    /// edge: where the outline is straight (its two outline edges on one line, to the
    /// flat star's sine) the outline stays as it was; where it bends by less than
    /// [`OUTLINE_SLIDE_MAX_TURN_DEGREES`] (a tube's rim), only when `allow_curved_star`
    /// says so, and the outline then changes near `v` as a curved star's surface does;
    /// a corner never moves. The texture coordinates follow the edge. Returns the
    /// corners and barycentric coordinates of the new position in a star triangle before
    /// the move (what a simulation carries the move by). Refused, changing nothing: a
    /// vertex on a crack, with seam copies or on a UV seam, an outline vertex off an
    /// outline edge or at a corner, a curved star or bent outline not allowed, or a move
    /// that would fold a star triangle or make its smallest angle less than half of what
    /// the star's was (at most ten degrees).
    pub(crate) fn slide_vertex_along_edge(
        &mut self,
        v: VertexId,
        w: VertexId,
        t: f64,
        allow_curved_star: bool,
    ) -> Result<([VertexId; 3], [f64; 3])> {
        let item = || format!("vertex {v}");
        let e = self
            .edge_between(v, w)
            .ok_or_else(|| Error::edit(item(), format!("has no edge to vertex {w}")))?;
        if !(t > 0.0 && t < 1.0) {
            return Err(Error::edit(item(), "the slide must stay inside the edge"));
        }
        if self.seams[v.index()] != v || self.is_on_uv_seam(v) {
            return Err(Error::edit(item(), "has seam copies or lies on a UV seam"));
        }
        if self.has_crack_edge_at(v) {
            return Err(Error::edit(item(), "lies on a crack"));
        }
        let outline = if self.is_on_boundary(v) {
            match self.outline_at(v, w) {
                Some(outline) => outline,
                None => {
                    return Err(Error::edit(
                        item(),
                        format!(
                            "lies on the boundary, and its edge to vertex {w} is not a \
                             piece of the outline that bends less than \
                             {OUTLINE_SLIDE_MAX_TURN_DEGREES} degrees there"
                        ),
                    ));
                }
            }
        } else {
            Outline::Inside
        };
        let star: smallvec::SmallVec<[TriangleId; 12]> =
            smallvec::SmallVec::from_slice(&self.stars[v.index()]);
        let normal = |s: TriangleId, moved: Option<Point3<f64>>| {
            let c = self.triangles[s.index()].vertices.map(|u| match moved {
                Some(p) if u == v => p,
                _ => self.positions[u.index()],
            });
            (c[1] - c[0]).cross(&(c[2] - c[0]))
        };
        let curved = !self.star_is_flat(v);
        if curved && !allow_curved_star {
            return Err(Error::edit(item(), "its star is not flat"));
        }
        if outline == Outline::Bent && !allow_curved_star {
            return Err(Error::edit(item(), "the outline bends there"));
        }
        let first = normal(star[0], None);
        let from = self.positions[v.index()];
        let to = from + (self.positions[w.index()] - from) * t;
        let corners_of = |s: TriangleId, moved: Option<Point3<f64>>| {
            self.triangles[s.index()].vertices.map(|u| match moved {
                Some(p) if u == v => p,
                _ => self.positions[u.index()],
            })
        };
        let before = star
            .iter()
            .map(|&s| smallest_angle(corners_of(s, None)))
            .fold(f64::INFINITY, f64::min);
        for &s in &star {
            let n = normal(s, Some(to));
            // A curved star's triangles face their own ways: each keeps its own facing.
            let facing = if curved { normal(s, None) } else { first };
            if !(n.dot(&facing) > 0.0) || self.is_flat_corners(corners_of(s, Some(to))) {
                return Err(Error::edit(
                    item(),
                    format!("sliding would fold triangle {s}"),
                ));
            }
            if smallest_angle(corners_of(s, Some(to))) < 0.5 * before.min(10f64.to_radians()) {
                return Err(Error::edit(
                    item(),
                    format!("sliding would thin triangle {s}"),
                ));
            }
        }
        // A star triangle holding the edge, and the new position's coordinates in it.
        let (holder, _) = self.edges[e.index()].triangles();
        let corners = self.triangles[holder.index()].vertices;
        let mut bary = [0.0; 3];
        for (k, &c) in corners.iter().enumerate() {
            if c == v {
                bary[k] = 1.0 - t;
            } else if c == w {
                bary[k] = t;
            }
        }
        let uv = self.uv_interpolated(holder, &bary);
        self.restore_vertex(v, to, uv);
        Ok((corners, bary))
    }

    /// How outline vertex `v` may slide toward `w`: along a straight or a gently bent
    /// piece of the outline when `w` is one of its two outline neighbours; `None`
    /// otherwise (an interior edge, a corner, a vertex where the outline meets itself).
    fn outline_at(&self, v: VertexId, w: VertexId) -> Option<Outline> {
        let (shape, neighbours) = self.outline_shape(v)?;
        neighbours.contains(&w).then_some(shape)
    }

    /// Whether the outline bends gently at `v` (so sliding `v` along it changes it, and
    /// only a cut that lets curved stars move may): false inside the surface, on a
    /// straight piece of the outline and at a corner (which never moves).
    pub(crate) fn outline_bends_at(&self, v: VertexId) -> bool {
        matches!(self.outline_shape(v), Some((Outline::Bent, _)))
    }

    /// The outline's shape at `v` and its outline neighbours: inside (none), straight or
    /// gently bent (two); `None` at a corner or where the outline meets itself.
    fn outline_shape(&self, v: VertexId) -> Option<(Outline, [VertexId; 2])> {
        let outline = self.outline_neighbours(v);
        let &[u, w] = outline.as_slice() else {
            return outline.is_empty().then_some((Outline::Inside, [v, v]));
        };
        let p = |x: VertexId| self.positions[x.index()];
        // The turn from u-v to v-w (the same either way round).
        let (into, out) = (p(v) - p(u), p(w) - p(v));
        let (sine, cosine) = (into.cross(&out).norm(), into.dot(&out));
        if cosine > 0.0 && sine <= FLAT_STAR_SINE * into.norm() * out.norm() {
            Some((Outline::Straight, [u, w]))
        } else if sine.atan2(cosine) < OUTLINE_SLIDE_MAX_TURN_DEGREES.to_radians() {
            Some((Outline::Bent, [u, w]))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn same(a: &Mesh, b: &Mesh) -> bool {
        a.positions() == b.positions() && a.triangles() == b.triangles()
    }

    #[test]
    fn an_outline_vertex_slides_along_a_straight_outline_and_nowhere_else() {
        let n = 5;
        let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let area = mesh.rest_area();
        // Vertex 1 lies on the bottom border, between 0 (a corner) and 2.
        let mut slid = mesh.clone();
        slid.slide_vertex_along_edge(VertexId(1), VertexId(2), 0.2, false)
            .unwrap();
        let p = slid.positions()[1];
        assert_eq!(p.y, 0.0, "the outline stays on its line");
        assert!((p.x - 0.3).abs() < 1e-15);
        assert!(((slid.rest_area() - area) / area).abs() < 1e-15);
        // Into the sheet, it would move the outline; a corner never moves.
        for (v, w) in [(1, 1 + n as u32), (0, 1)] {
            let mut refused = mesh.clone();
            let error = refused
                .slide_vertex_along_edge(VertexId(v), VertexId(w), 0.2, true)
                .unwrap_err();
            assert!(
                error.to_string().contains(&format!("vertex {v}")),
                "{error}"
            );
            assert!(same(&refused, &mesh));
        }
    }

    #[test]
    fn a_rim_vertex_slides_along_its_bent_rim_only_when_curved_stars_may() {
        // Sixteen round: the rim turns by 22.5 degrees at each vertex.
        let mesh = Mesh::tube(0.2, 1.0, 16, 4).unwrap();
        // Vertex 0 lies on the texture seam; 4 and 5 do not.
        let (v, w) = (VertexId(4), VertexId(5));
        let mut refused = mesh.clone();
        assert!(refused.slide_vertex_along_edge(v, w, 0.1, false).is_err());
        assert!(same(&refused, &mesh));
        let mut slid = mesh.clone();
        slid.slide_vertex_along_edge(v, w, 0.1, true).unwrap();
        let (a, b) = (mesh.positions()[4], mesh.positions()[5]);
        let expected = a + (b - a) * 0.1;
        assert!(
            (slid.positions()[4] - expected).norm() < 1e-15,
            "on the rim edge"
        );
    }
}
