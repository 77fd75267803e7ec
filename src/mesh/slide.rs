//! Sliding a vertex along one of its edges onto a surface cut (the node snapping of
//! blades, screen strokes, surface polylines and texture-space paths): the vertex stays
//! on the surface, and on the outline when it lies there.

use nalgebra::Point3;

use super::moving::FLAT_STAR_SINE;
use super::{Keep, KeptMove, Mesh, TriangleId, VertexId};
use crate::geometry::orient2d;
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

/// Two texture vectors of one edge this close, relative to the star's texture extent,
/// are one: the charts either side of a UV seam are then translations of each other.
const SEAM_TRANSLATION_ROUNDING: f64 = 1e-9;

impl Mesh {
    /// Slide vertex `v` the fraction `t` of the way along its edge to `w`, inside its
    /// star. When the star is flat (its triangles in one plane, in any orientation) the
    /// surface and its area stay as they were; a curved star is slid only when `curved`
    /// says how (`None`: not at all), and then the star's other triangles turn about
    /// their far edges, so the point on the edge is lifted off the star by the least
    /// offset `curved` allows that keeps the star's area ([`Mesh::area_keeping_move`]),
    /// within the star's bend. A vertex of the outline slides only along an outline
    /// edge: where the outline is straight (its two outline edges on one line, to the
    /// flat star's sine) the outline stays as it was; where it bends by less than
    /// [`OUTLINE_SLIDE_MAX_TURN_DEGREES`] (a tube's rim), only when `curved` says how,
    /// and the outline then changes near `v` as a curved star's surface does, the area
    /// kept the same way; a corner never moves. The texture coordinates follow the
    /// point's coordinates in the star; on a UV seam each side's corners move by the
    /// same step, which keeps each side's texture where the sides are translations of
    /// each other (a tube's or a sphere's wrap-around seam). Returns the move: the new
    /// position over a star triangle before the move (what a simulation carries it
    /// by). Refused, changing nothing: a vertex on a crack, with seam copies, on a UV
    /// seam whose sides are not translations of each other, an outline vertex off an
    /// outline edge or at a corner, a curved star or bent outline not allowed or whose
    /// area no lift within its bend keeps, or a move that would fold a star triangle or
    /// make its smallest angle less than half of what the star's was (at most ten
    /// degrees).
    pub(crate) fn slide_vertex_along_edge(
        &mut self,
        v: VertexId,
        w: VertexId,
        t: f64,
        curved: Option<Keep>,
    ) -> Result<KeptMove> {
        let allow_curved_star = curved.is_some();
        let item = || format!("vertex {v}");
        let e = self
            .edge_between(v, w)
            .ok_or_else(|| Error::edit(item(), format!("has no edge to vertex {w}")))?;
        if !(t > 0.0 && t < 1.0) {
            return Err(Error::edit(item(), "the slide must stay inside the edge"));
        }
        if self.seams[v.index()] != v {
            return Err(Error::edit(item(), "has seam copies"));
        }
        let on_seam = self.is_on_uv_seam(v);
        if on_seam && !self.uv_sides_are_translates(v) {
            return Err(Error::edit(
                item(),
                "lies on a UV seam whose sides are not translations of each other",
            ));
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
        let curved_star = !self.star_is_flat(v);
        if curved_star && !allow_curved_star {
            return Err(Error::edit(item(), "its star is not flat"));
        }
        if outline == Outline::Bent && !allow_curved_star {
            return Err(Error::edit(item(), "the outline bends there"));
        }
        let first = normal(star[0], None);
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
        let from = self.positions[v.index()];
        let along = KeptMove {
            corners,
            bary,
            normal_offset: 0.0,
            position: from + (self.positions[w.index()] - from) * t,
        };
        // A curved star (or a bent outline) keeps its area: the point on the edge is
        // lifted off the star by the least that gives it back (area_keeping.rs).
        let kept = match curved {
            Some(keep) if curved_star || outline == Outline::Bent => self
                .area_keeping_move(v, corners, bary, keep)
                .ok_or_else(|| {
                    Error::edit(
                        item(),
                        "no lift within its star's bend keeps the star's area there",
                    )
                })?,
            _ => along,
        };
        let to = kept.position;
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
            let facing = if curved_star { normal(s, None) } else { first };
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
        // The step in the holder's texture to the new coordinates, the same on every
        // side.
        let step = match (
            self.uv_at(holder, v),
            self.uv_interpolated(holder, &kept.bary),
        ) {
            (Some(a), Some(b)) => b - a,
            _ => nalgebra::Vector2::zeros(),
        };
        // A curved star's texture is not one map of its positions, so the rest-shape
        // checks above do not keep it unfolded: each star triangle keeps its texture's
        // turning (a flat star with one affine texture passes whenever the shape does).
        if let Some(s) = self.texture_folded_by(v, &star, step) {
            return Err(Error::edit(
                item(),
                format!("sliding would fold triangle {s}'s texture"),
            ));
        }
        if on_seam {
            let texture = self
                .vertex_texture(v)
                .map(|uvs| uvs.into_iter().map(|uv| uv + step).collect());
            self.restore_vertex_texture(v, to, texture.as_ref());
        } else {
            let uv = self.uv_interpolated(holder, &kept.bary);
            self.restore_vertex(v, to, uv);
        }
        Ok(kept)
    }

    /// The first triangle of `star` (around `v`) whose texture would fold, turn the other
    /// way or become flat if `v`'s texture coordinate in every triangle moved by `step`;
    /// `None` without texture coordinates or when none would (robust orientation).
    pub(super) fn texture_folded_by(
        &self,
        v: VertexId,
        star: &[TriangleId],
        step: nalgebra::Vector2<f64>,
    ) -> Option<TriangleId> {
        let uvs = self.corner_uvs.as_ref()?;
        star.iter().copied().find(|&s| {
            let before = uvs[s.index()];
            let corners = self.triangles[s.index()].vertices;
            let after: [nalgebra::Point2<f64>; 3] = std::array::from_fn(|k| {
                if corners[k] == v {
                    before[k] + step
                } else {
                    before[k]
                }
            });
            let turn = |c: &[nalgebra::Point2<f64>; 3]| orient2d(&c[0], &c[1], &c[2]);
            let (was, is) = (turn(&before), turn(&after));
            is == 0.0 || (is > 0.0) != (was > 0.0)
        })
    }

    /// Whether the texture charts meeting at UV-seam vertex `v` are translations of each
    /// other there: every edge at `v` held by two star triangles spans the same texture
    /// vector in both (to [`SEAM_TRANSLATION_ROUNDING`] of the star's texture extent).
    fn uv_sides_are_translates(&self, v: VertexId) -> bool {
        let star = &self.stars[v.index()];
        // (other end, its texture vector from v) of every edge at v, a row per triangle.
        let mut spans: smallvec::SmallVec<[(VertexId, nalgebra::Vector2<f64>); 16]> =
            smallvec::SmallVec::new();
        for &t in star.iter() {
            let (Some(at_v), tri) = (self.uv_at(t, v), &self.triangles[t.index()]) else {
                return false;
            };
            for &u in tri.vertices.iter().filter(|&&u| u != v) {
                let Some(at_u) = self.uv_at(t, u) else {
                    return false;
                };
                spans.push((u, at_u - at_v));
            }
        }
        let extent = spans.iter().map(|(_, d)| d.norm()).fold(0.0, f64::max);
        let tolerance = SEAM_TRANSLATION_ROUNDING * extent;
        spans.iter().enumerate().all(|(i, (u, d))| {
            spans[i + 1..]
                .iter()
                .filter(|(w, _)| w == u)
                .all(|(_, e)| (d - e).norm() <= tolerance)
        })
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
        slid.slide_vertex_along_edge(VertexId(1), VertexId(2), 0.2, None)
            .unwrap();
        let p = slid.positions()[1];
        assert_eq!(p.y, 0.0, "the outline stays on its line");
        assert!((p.x - 0.3).abs() < 1e-15);
        assert!(((slid.rest_area() - area) / area).abs() < 1e-15);
        // Into the sheet, it would move the outline; a corner never moves.
        for (v, w) in [(1, 1 + n as u32), (0, 1)] {
            let mut refused = mesh.clone();
            let error = refused
                .slide_vertex_along_edge(VertexId(v), VertexId(w), 0.2, Some(Keep::Anywhere))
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
        assert!(refused.slide_vertex_along_edge(v, w, 0.1, None).is_err());
        assert!(same(&refused, &mesh));
        let mut slid = mesh.clone();
        slid.slide_vertex_along_edge(v, w, 0.1, Some(Keep::Anywhere))
            .unwrap();
        let (a, b) = (mesh.positions()[4], mesh.positions()[5]);
        let expected = a + (b - a) * 0.1;
        // Beside the rim edge, lifted by less than the rim's bend, keeping the area.
        let bend = mesh.star_bend(v);
        let off = (slid.positions()[4] - expected).norm();
        assert!(off > 0.0 && off <= bend, "{off} against the bend {bend}");
        let (before, after) = (mesh.rest_area(), slid.rest_area());
        assert!(
            ((after - before) / before).abs() < 1e-14,
            "{before} -> {after}"
        );
    }

    #[test]
    fn a_vertex_on_a_wrap_around_seam_slides_and_each_side_keeps_its_texture() {
        // The tube's seam: vertex 16 (ring 1, first column) has texture u = 0 on one side
        // and u = 1 on the other, the two charts a translation apart.
        let mesh = Mesh::tube(0.2, 1.0, 16, 4).unwrap();
        let v = VertexId(16);
        assert!(mesh.is_on_uv_seam(v));
        let before = mesh.vertex_texture(v).unwrap();
        // Along its ring (an edge on one side of the seam) and up the seam (an edge on
        // both sides).
        for w in [VertexId(17), VertexId(32)] {
            // Lifted along the normal alone, as on a texture-space path: the texture
            // coordinates are the edge's.
            let mut slid = mesh.clone();
            slid.slide_vertex_along_edge(v, w, 0.2, Some(Keep::AlongNormal))
                .unwrap();
            let (a, b) = (mesh.positions()[16], mesh.positions()[w.index()]);
            let off = (slid.positions()[16] - (a + (b - a) * 0.2)).norm();
            assert!(off <= mesh.star_bend(v), "{off}");
            let (area, slid_area) = (mesh.rest_area(), slid.rest_area());
            assert!(
                ((slid_area - area) / area).abs() < 1e-14,
                "{area} -> {slid_area}"
            );
            let holder = *mesh
                .triangles_around(v)
                .iter()
                .find(|&&t| mesh.tri(t).vertices.contains(&w))
                .unwrap();
            let step = (mesh.uv_at(holder, w).unwrap() - mesh.uv_at(holder, v).unwrap()) * 0.2;
            let after = slid.vertex_texture(v).unwrap();
            for (old, new) in before.iter().zip(&after) {
                assert!((new - (old + step)).norm() < 1e-15, "{old} -> {new}");
            }
            assert!(slid.is_on_uv_seam(v), "still two sides");
        }
    }

    #[test]
    fn a_vertex_on_a_seam_whose_sides_are_not_translates_stays() {
        // Two triangles sharing the edge 0-1, the second's texture mirrored: vertex 0's
        // edge to 2 and to 3 span texture vectors no translation maps onto each other.
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [0.5, -1.0, 0.0],
        ];
        let triangles = [[0, 1, 2], [1, 0, 3]];
        let uvs = [
            [[0.0, 0.0], [1.0, 0.0], [0.5, 1.0]],
            [[1.0, 1.0], [2.0, 1.0], [1.5, 2.0]],
        ];
        let mesh = Mesh::from_indexed_with_corner_uvs(&positions, &triangles, &uvs).unwrap();
        assert!(mesh.is_on_uv_seam(VertexId(0)));
        let mut refused = mesh.clone();
        let error = refused
            .slide_vertex_along_edge(VertexId(0), VertexId(1), 0.2, Some(Keep::Anywhere))
            .unwrap_err();
        assert!(error.to_string().contains("vertex 0"), "{error}");
        assert!(error.to_string().contains("translations"), "{error}");
        assert!(same(&refused, &mesh));
    }

    #[test]
    fn a_texture_step_past_the_stars_link_folds_a_triangle_and_a_short_one_none() {
        // The 3 x 3 grid's middle vertex 4, its texture (0.5, 0.5) in the unit square:
        // its star's texture reaches half a unit each way.
        let mesh = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
        let v = VertexId(4);
        let star = mesh.triangles_around(v).to_vec();
        let step = |x: f64, y: f64| nalgebra::Vector2::new(x, y);
        assert_eq!(mesh.texture_folded_by(v, &star, step(0.2, 0.1)), None);
        let past = mesh.texture_folded_by(v, &star, step(0.7, 0.0));
        assert!(past.is_some_and(|t| star.contains(&t)), "{past:?}");
        // Onto the link (its right neighbour's texture): that triangle would be flat.
        assert!(mesh.texture_folded_by(v, &star, step(0.5, 0.0)).is_some());
        // No texture, no fold.
        let bare = Mesh::from_indexed(
            &mesh
                .positions()
                .iter()
                .map(|p| p.coords.into())
                .collect::<Vec<[f64; 3]>>(),
            &mesh
                .triangles()
                .iter()
                .map(|t| t.vertices.map(|u| u.0))
                .collect::<Vec<_>>(),
        )
        .unwrap();
        assert_eq!(bare.texture_folded_by(v, &star, step(0.7, 0.0)), None);
    }
}
