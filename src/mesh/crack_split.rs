//! Splitting a crack edge on the cut's path rather than at its chord's midpoint, and
//! moving a crack vertex along it: the refinement's bisection of a crack edge moves the
//! new vertex (and its copies across the crack) onto the path, and its slide of a crack
//! vertex moves every copy to another point of the path, in the chart the path was drawn
//! in (the rest x, y of a flat sheet or height field; the texture coordinates of any
//! surface), so every crack vertex stays on the path. The point leaves the chord: one
//! side of the crack gains the sliver between chord and path and the other loses it,
//! which keeps the area only where both sides lie in one plane of the chart's map
//! (always, for a flat sheet's material chart; for texture space, where the crack edge
//! runs inside one original triangle, as a crossed triangle's re-triangulation makes it,
//! or the whole star is flat).

use nalgebra::{Point2, Point3};

use super::{EdgeId, Mesh, TriangleId, VertexId};
use crate::geometry::{opposite_signs, orient2d};

/// The two sides' maps from the chart to the rest shape agree at the split point to this
/// fraction of the crack edge's length, or the sides are not one plane with one map (a
/// crack edge along a bend, or across a texture's distortion) and the split would change
/// the area: measured in the rounding of a barycentric evaluation, far below any bend.
const SAME_MAP_OF_EDGE: f64 = 1e-9;

/// One side of an edge a split bisects ([`Mesh::split_sides`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct SplitSide {
    /// The side's edge, by its ends.
    pub ends: [VertexId; 2],
    /// For a split at a path point: the side's triangle's corners and the point's
    /// barycentric coordinates over them, in rest space.
    pub on_path_at: Option<([VertexId; 3], [f64; 3])>,
}

/// Where a cut's path was drawn: the chart a crack edge's split point is given in.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Chart {
    /// The rest (x, y): flat sheets and height fields.
    Material,
    /// The texture coordinates, per triangle corner.
    Texture,
}

impl Mesh {
    /// Vertex `w`'s point in `chart`, seen in triangle `t` (which holds it).
    pub(crate) fn chart_point(
        &self,
        chart: Chart,
        t: TriangleId,
        w: VertexId,
    ) -> Option<Point2<f64>> {
        match chart {
            Chart::Material => Some(self.positions[w.index()].xy()),
            Chart::Texture => self.uv_at(t, w),
        }
    }

    /// Triangle `t`'s corners in `chart`, in its turning order.
    fn chart_corners(&self, chart: Chart, t: TriangleId) -> Option<[Point2<f64>; 3]> {
        let [a, b, c] = self.triangles[t.index()].vertices;
        Some([
            self.chart_point(chart, t, a)?,
            self.chart_point(chart, t, b)?,
            self.chart_point(chart, t, c)?,
        ])
    }

    /// Where chart point `q` lies on the rest shape by triangle `t`'s map (extended past
    /// its edges), with its barycentric coordinates in `t`: a material point keeps its x
    /// and y exactly, z from the triangle's plane.
    fn rest_point_by(
        &self,
        chart: Chart,
        t: TriangleId,
        q: Point2<f64>,
    ) -> Option<(Point3<f64>, [f64; 3])> {
        let c = self.chart_corners(chart, t)?;
        let total = orient2d(&c[0], &c[1], &c[2]);
        if total == 0.0 {
            return None;
        }
        let b = [
            orient2d(&c[1], &c[2], &q) / total,
            orient2d(&c[2], &c[0], &q) / total,
            orient2d(&c[0], &c[1], &q) / total,
        ];
        let p = self.triangles[t.index()]
            .vertices
            .map(|w| self.positions[w.index()].coords);
        let mut position = Point3::from(p[0] * b[0] + p[1] * b[1] + p[2] * b[2]);
        if chart == Chart::Material {
            position.x = q.x;
            position.y = q.y;
        }
        Some((position, b))
    }

    /// The ends of edge `e` in `chart`, seen in its first triangle, in the order `ends`
    /// gives them (the edge's two vertices).
    pub(crate) fn chart_edge_ends(
        &self,
        chart: Chart,
        e: EdgeId,
        ends: [VertexId; 2],
    ) -> Option<[Point2<f64>; 2]> {
        let (t, _) = self.edges.get(e.index())?.triangles();
        Some([
            self.chart_point(chart, t, ends[0])?,
            self.chart_point(chart, t, ends[1])?,
        ])
    }

    /// Whether bisecting crack edge `e` and its twins at chart point `q` (instead of at
    /// the midpoint) leaves every child counter-clockwise with positive area and keeps
    /// the area: exactly one triangle on each side, and (in texture space) both sides
    /// one plane with one texture map.
    pub(crate) fn crack_split_is_valid(&self, e: EdgeId, q: Point2<f64>, chart: Chart) -> bool {
        let Some(edge) = self.edges.get(e.index()) else {
            return false;
        };
        if !(edge.crack && q.x.is_finite() && q.y.is_finite()) {
            return false;
        }
        let mut split = vec![e];
        split.extend(self.crack_twins(e));
        // A crack edge with a side missing, along the sheet's outline, would lose or gain
        // the sliver between chord and path outright (fuzz).
        let sides: Vec<(EdgeId, TriangleId)> = split
            .iter()
            .flat_map(|&f| {
                let (first, second) = self.edges[f.index()].triangles();
                std::iter::once((f, first)).chain(second.map(|s| (f, s)))
            })
            .collect();
        let &[one, other] = sides.as_slice() else {
            return false;
        };
        // Each side as its edge's ends in its turning order and its apex.
        let side = |(f, t): (EdgeId, TriangleId)| -> Option<[VertexId; 3]> {
            let [a0, b0] = self.edges[f.index()].vertices;
            let v = self.triangles[t.index()].vertices;
            let i = (0..3).find(|&i| {
                let (a, b) = (v[i], v[(i + 1) % 3]);
                (a == a0 && b == b0) || (a == b0 && b == a0)
            })?;
            Some([v[i], v[(i + 1) % 3], v[(i + 2) % 3]])
        };
        let (Some(first), Some(second)) = (side(one), side(other)) else {
            return false;
        };
        let Some([a0, b0]) = self.chart_edge_ends(chart, e, self.edges[e.index()].vertices) else {
            return false;
        };
        let side_of = |t: TriangleId, apex: VertexId| {
            self.chart_point(chart, t, apex)
                .map_or(0.0, |p| orient2d(&a0, &b0, &p))
        };
        if !opposite_signs(side_of(one.1, first[2]), side_of(other.1, second[2])) {
            return false;
        }
        // Where q lies on the rest shape, by the first side's map; the other's must agree.
        let (Some((at, _)), Some((also, _))) = (
            self.rest_point_by(chart, one.1, q),
            self.rest_point_by(chart, other.1, q),
        ) else {
            return false;
        };
        let [p0, p1] = edge.vertices.map(|w| self.positions[w.index()]);
        if chart == Chart::Texture && !((at - also).norm() <= SAME_MAP_OF_EDGE * (p1 - p0).norm()) {
            return false;
        }
        for ((_, t), corners) in [(one, first), (other, second)] {
            let seen = |w: VertexId| self.chart_point(chart, t, w);
            let (Some(x), Some(y), Some(o)) =
                (seen(corners[0]), seen(corners[1]), seen(corners[2]))
            else {
                return false;
            };
            if !(orient2d(&x, &q, &o) > 0.0 && orient2d(&q, &y, &o) > 0.0) {
                return false;
            }
            // And of an area the conformity check can see: in the rest shape (a flat
            // sheet's children lie in its plane, z playing no part).
            let rest = |w: VertexId| match chart {
                Chart::Material => {
                    let p = self.positions[w.index()];
                    Point3::new(p.x, p.y, 0.0)
                }
                Chart::Texture => self.positions[w.index()],
            };
            let split_at = match chart {
                Chart::Material => Point3::new(q.x, q.y, 0.0),
                Chart::Texture => at,
            };
            let [x, y, o] = corners.map(rest);
            if self.is_flat_corners([x, split_at, o]) || self.is_flat_corners([split_at, y, o]) {
                return false;
            }
        }
        true
    }

    /// The sides a split of edge `e` bisects: `e`, then on a crack edge its twins across
    /// the crack, in the order [`Mesh::insert_vertex_on_edge`] makes their new vertices.
    /// For a split at chart point `on_path`, each side also places the point in its own
    /// triangle (a hair outside it where the point lies across that side's chord): the
    /// two sides of an open crack have moved apart, so a simulation places each side's
    /// new vertex in that side's deformation, never in the other's.
    pub(crate) fn split_sides(
        &self,
        e: EdgeId,
        on_path: Option<(Point2<f64>, Chart)>,
    ) -> Vec<SplitSide> {
        let mut edges = vec![e];
        if self.edges.get(e.index()).is_some_and(|edge| edge.crack) {
            edges.extend(self.crack_twins(e));
        }
        edges
            .into_iter()
            .filter_map(|f| {
                let edge = self.edges.get(f.index())?;
                let on_path_at = on_path.and_then(|(q, chart)| {
                    let t = edge.triangles().0;
                    let corners = self.triangles.get(t.index())?.vertices;
                    Some((corners, self.bary_in_chart(chart, t, q)?))
                });
                Some(SplitSide {
                    ends: edge.vertices,
                    on_path_at,
                })
            })
            .collect()
    }

    /// `q`'s barycentric coordinates over triangle `t`'s chart corners, inside it or not
    /// (`None` for a triangle flat in the chart).
    fn bary_in_chart(&self, chart: Chart, t: TriangleId, q: Point2<f64>) -> Option<[f64; 3]> {
        let c = self.chart_corners(chart, t)?;
        let total = orient2d(&c[0], &c[1], &c[2]);
        (total != 0.0).then(|| {
            [
                orient2d(&c[1], &c[2], &q),
                orient2d(&c[2], &c[0], &q),
                orient2d(&c[0], &c[1], &q),
            ]
            .map(|x| x / total)
        })
    }

    /// `q`'s barycentric coordinates in triangle `t`'s chart corners when `t` holds it
    /// (counter-clockwise, `q` inside or on its boundary).
    fn holds(&self, chart: Chart, t: TriangleId, q: Point2<f64>) -> Option<[f64; 3]> {
        let c = self.chart_corners(chart, t)?;
        let o = [
            orient2d(&c[1], &c[2], &q),
            orient2d(&c[2], &c[0], &q),
            orient2d(&c[0], &c[1], &q),
        ];
        let total = orient2d(&c[0], &c[1], &c[2]);
        (o.iter().all(|&x| x >= 0.0) && total > 0.0).then(|| o.map(|x| x / total))
    }

    /// Where chart point `q` lies for each copy in `copies` (one material point on both
    /// sides of a crack), seen in that copy's own star: the star triangle that holds it
    /// best (the largest smallest barycentric coordinate, a hair below zero where `q` lies
    /// just across the crack's chord on the other side) and its coordinates there. A
    /// simulation carries each copy's move through its own side's deformation by them
    /// (the two sides of an open crack have moved apart). In a flat star the chart's
    /// coordinates are the rest shape's.
    pub(crate) fn seam_move_records(
        &self,
        copies: &[VertexId],
        q: Point2<f64>,
        chart: Chart,
    ) -> Option<Vec<super::MovedVertex>> {
        copies
            .iter()
            .map(|&v| {
                let mut best: Option<(TriangleId, [f64; 3], f64)> = None;
                for &t in &self.stars[v.index()] {
                    let c = self.chart_corners(chart, t)?;
                    let total = orient2d(&c[0], &c[1], &c[2]);
                    if !(total > 0.0) {
                        return None;
                    }
                    let b = [
                        orient2d(&c[1], &c[2], &q) / total,
                        orient2d(&c[2], &c[0], &q) / total,
                        orient2d(&c[0], &c[1], &q) / total,
                    ];
                    let score = b[0].min(b[1]).min(b[2]);
                    if best.is_none_or(|(_, _, s)| score > s) {
                        best = Some((t, b, score));
                    }
                }
                let (t, bary, _) = best?;
                Some(super::MovedVertex {
                    id: v,
                    corners: self.triangles[t.index()].vertices,
                    bary,
                    normal_offset: 0.0,
                })
            })
            .collect()
    }

    /// Move every copy in `copies` (one material point on both sides of a crack) to
    /// chart point `q`: in the material chart x and y exactly, z and the texture
    /// coordinate from the star triangle (of any copy) holding `q`; in the texture chart
    /// the texture coordinate exactly and the position by that triangle's map (the caller
    /// has checked the star is one plane with one map: [`Mesh::crack_split_is_valid`]).
    /// False, changing nothing, when no star triangle holds it or a star triangle would
    /// fold in the chart.
    pub(crate) fn move_seam_to(
        &mut self,
        copies: &[VertexId],
        q: Point2<f64>,
        chart: Chart,
    ) -> bool {
        let Some((t, b)) = copies.iter().find_map(|&v| {
            self.stars[v.index()]
                .iter()
                .find_map(|&t| self.holds(chart, t, q).map(|b| (t, b)))
        }) else {
            return false;
        };
        // One texture coordinate for every copy: none may lie on a UV seam, and all must
        // agree but for rounding (each side interpolated its own; a crack along a seam
        // would have to keep both).
        let first = copies.first().and_then(|&v| self.vertex_uv(v));
        let agrees = |uv: Option<Point2<f64>>| match (uv, first) {
            (Some(a), Some(b)) => {
                (a - b).norm() <= super::moving::SAME_UV * (1.0 + b.coords.norm())
            }
            (a, b) => a == b,
        };
        if copies
            .iter()
            .any(|&v| self.is_on_uv_seam(v) || !agrees(self.vertex_uv(v)))
        {
            return false;
        }
        for &v in copies {
            for &s in &self.stars[v.index()] {
                let corners = self.triangles[s.index()].vertices;
                let mut c = [Point2::origin(); 3];
                for (k, &w) in corners.iter().enumerate() {
                    c[k] = if copies.contains(&w) {
                        q
                    } else {
                        match self.chart_point(chart, s, w) {
                            Some(p) => p,
                            None => return false,
                        }
                    };
                }
                if !(orient2d(&c[0], &c[1], &c[2]) > 0.0) {
                    return false;
                }
            }
        }
        let Some((position, _)) = self.rest_point_by(chart, t, q) else {
            return false;
        };
        let uv = match chart {
            Chart::Material => self.uv_interpolated(t, &b),
            Chart::Texture => Some(q),
        };
        for &v in copies {
            self.restore_vertex(v, position, uv);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::CutPath;
    use crate::cut::CutOptions;

    /// A strip of four triangles on each side of a ridge along the x axis from 0 to 2,
    /// its wings `drop` below the ridge at y = +-1, textured by its (x, y); cut along the
    /// ridge in texture space.
    fn ridge_cut_along(drop: f64) -> Mesh {
        let mut positions = Vec::new();
        for y in [-1.0, 0.0, 1.0] {
            for x in [0.0, 1.0, 2.0] {
                positions.push([x, y, if y == 0.0 { 0.0 } else { -drop }]);
            }
        }
        let uvs: Vec<[f64; 2]> = positions.iter().map(|p| [p[0], p[1]]).collect();
        let id = |i: u32, j: u32| j * 3 + i;
        let mut triangles = Vec::new();
        for j in 0..2 {
            for i in 0..2 {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let mut mesh = Mesh::from_indexed_with_uvs(&positions, &uvs, &triangles).unwrap();
        let ridge = CutPath::polyline(&[Point2::new(-0.5, 0.0), Point2::new(2.5, 0.0)]).unwrap();
        let options = CutOptions {
            refine: None,
            ..CutOptions::default()
        };
        let report = mesh.cut_uv(&[ridge], &options).unwrap();
        assert_eq!(report.pieces, 2);
        mesh
    }

    #[test]
    fn a_crack_edge_splits_off_its_chord_in_texture_space_only_where_its_sides_are_one_plane() {
        for (drop, valid) in [(0.0, true), (0.5, false)] {
            let mesh = ridge_cut_along(drop);
            let e = (0..mesh.edges().len())
                .map(|i| EdgeId(i as u32))
                .find(|&e| {
                    let edge = mesh.edge(e).unwrap();
                    let [a, b] = edge.vertices.map(|v| mesh.positions()[v.index()]);
                    edge.is_crack() && a.x.min(b.x) == 0.0 && a.x.max(b.x) == 1.0
                })
                .unwrap();
            // A hair off the chord, as a curved path's point between the ends would be.
            let q = Point2::new(0.5, 1e-3);
            assert_eq!(
                mesh.crack_split_is_valid(e, q, Chart::Texture),
                valid,
                "wings {drop} below the ridge"
            );
            // On the chord both sides agree however they bend.
            assert!(
                mesh.crack_split_is_valid(e, Point2::new(0.5, 0.0), Chart::Texture),
                "wings {drop} below the ridge, on the chord"
            );
        }
    }
}
