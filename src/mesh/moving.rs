//! Moving a vertex within its star: the edit the cut's node snapping makes (a vertex a
//! crossing passes very close to is moved onto the path, so no sliver is made) and the
//! refinement's smoothing; which vertex moves where is theirs to choose.

use nalgebra::{Point2, Point3};
use smallvec::SmallVec;

use super::{KeptMove, Mesh, TriangleId, VertexId};
use crate::geometry::orient2d;
use crate::{Error, Result};

/// A vertex's texture coordinates, one per corner in the order of its star.
pub(crate) type VertexTexture = smallvec::SmallVec<[Point2<f64>; 8]>;

/// Two texture coordinates of one material point (the copies on either side of a
/// crack, each interpolated on its own side) closer than this, relative to their size,
/// are one to rounding.
pub(super) const SAME_UV: f64 = 1e-9;

impl Mesh {
    /// Move vertex `v` to the material point `to` (rest x, y) inside its star. Its rest x
    /// and y become exactly `to`; z and the texture coordinate are interpolated from the
    /// star triangle holding `to`, so the surface and the texture do not change; the
    /// star's total area is kept. A boundary vertex may only slide along a straight, flat
    /// piece of the boundary (its two boundary neighbours and `to` exactly collinear with
    /// it), so the outline does not change. Refused, changing nothing: a crack vertex, a
    /// boundary vertex moved off its line, a vertex with seam copies, a point outside the
    /// star, or a move that would fold a star triangle or make it flat.
    pub fn move_vertex_within_star(&mut self, v: VertexId, to: Point2<f64>) -> Result<()> {
        self.move_vertex_in_star(v, to).map(|_| ())
    }

    /// [`Mesh::move_vertex_within_star`], returning the corners of the star triangle that
    /// held `to` and its barycentric coordinates there (before the move): what a
    /// simulation carries the move through its deformation by.
    pub(crate) fn move_vertex_in_star(
        &mut self,
        v: VertexId,
        to: Point2<f64>,
    ) -> Result<([VertexId; 3], [f64; 3])> {
        self.check_vertex(v)?;
        let item = || format!("vertex {v}");
        if !(to.x.is_finite() && to.y.is_finite()) {
            return Err(Error::edit(item(), "target is not finite"));
        }
        if self.seams[v.index()] != v {
            return Err(Error::edit(
                item(),
                "has seam copies: both sides would have to move",
            ));
        }
        if self.is_on_uv_seam(v) {
            return Err(Error::edit(
                item(),
                "lies on a UV seam: its texture coordinates differ between its triangles",
            ));
        }
        // Copied whole: an element-by-element clone took about 100 of a move's 3,700
        // instructions (callgrind, the punch's snaps).
        let star: smallvec::SmallVec<[TriangleId; 12]> =
            smallvec::SmallVec::from_slice(&self.stars[v.index()]);
        if star.is_empty() {
            return Err(Error::edit(item(), "is used by no triangle"));
        }
        let mut outline: smallvec::SmallVec<[VertexId; 4]> = smallvec::SmallVec::new();
        for &t in &star {
            for &e in &self.triangles[t.index()].edges {
                let edge = &self.edges[e.index()];
                if !edge.vertices.contains(&v) {
                    continue;
                }
                // Any crack edge, opened or not: a slit between two tips cannot open (no
                // vertex of it may be duplicated) and keeps both triangles, yet its ends
                // lie on its path (smoothing moved one off it, found by a test of 144
                // tiny slits).
                if edge.crack {
                    return Err(Error::edit(item(), "lies on a crack"));
                }
                if edge.triangles().1.is_none() {
                    outline.extend(edge.vertices.iter().copied().filter(|&w| w != v));
                }
            }
        }
        if !outline.is_empty() && !self.slides_along_boundary(v, &outline, to) {
            return Err(Error::edit(
                item(),
                "lies on the boundary and the target is not on its straight piece of it",
            ));
        }
        // The star triangle holding the target, and the target's barycentric coordinates.
        let mut holder = None;
        for &t in &star {
            let c = self.triangles[t.index()]
                .vertices
                .map(|w| self.positions[w.index()].xy());
            let o = [
                orient2d(&c[1], &c[2], &to),
                orient2d(&c[2], &c[0], &to),
                orient2d(&c[0], &c[1], &to),
            ];
            if o.iter().all(|&x| x >= 0.0) {
                let total = orient2d(&c[0], &c[1], &c[2]);
                holder = Some((t, [o[0] / total, o[1] / total, o[2] / total]));
                break;
            }
        }
        let Some((t, b)) = holder else {
            return Err(Error::edit(item(), "target lies outside its star"));
        };
        let corners = self.triangles[t.index()].vertices;
        let combine3 = |p: [Point3<f64>; 3]| {
            Point3::from(p[0].coords * b[0] + p[1].coords * b[1] + p[2].coords * b[2])
        };
        // x and y exactly the target (the cut relies on the vertex lying on its path);
        // z from the holder triangle, so a curved rest surface stays piecewise flat.
        let mut position = combine3(corners.map(|w| self.positions[w.index()]));
        position.x = to.x;
        position.y = to.y;
        let uv = self.uv_interpolated(t, &b);
        // No star triangle may fold over, nor become flat where the conformity check
        // measures it: an exact orientation is positive for a triangle 7e-304 high (a
        // vertex moved onto a hair above the outline, found by a hunt of the public
        // edits), which every edit refuses to make.
        for &s in &star {
            let c = self.triangles[s.index()].vertices.map(|w| {
                if w == v {
                    to
                } else {
                    self.positions[w.index()].xy()
                }
            });
            let moved = self.triangles[s.index()].vertices.map(|w| {
                if w == v {
                    position
                } else {
                    self.positions[w.index()]
                }
            });
            if !(orient2d(&c[0], &c[1], &c[2]) > 0.0) || self.is_flat_corners(moved) {
                return Err(Error::edit(
                    item(),
                    format!("moving it would fold or flatten triangle {s}"),
                ));
            }
        }
        self.restore_vertex(v, position, uv);
        Ok((corners, b))
    }

    /// Whether boundary vertex `v`, whose boundary neighbours are `outline`, may move to
    /// `to` without changing the sheet's outline: exactly two neighbours, both and `to`
    /// exactly on one line with `v` (robust orientation), `to` strictly between them, and
    /// the star flat (one rest z), so the outline is the same in 3D too.
    fn slides_along_boundary(&self, v: VertexId, outline: &[VertexId], to: Point2<f64>) -> bool {
        let &[u, w] = outline else {
            return false;
        };
        let (pu, pv, pw) = (
            self.positions[u.index()].xy(),
            self.positions[v.index()].xy(),
            self.positions[w.index()].xy(),
        );
        let z = self.positions[v.index()].z;
        let flat = self.stars[v.index()].iter().all(|&t| {
            self.triangles[t.index()]
                .vertices
                .iter()
                .all(|x| self.positions[x.index()].z == z)
        });
        let between = (to - pu).dot(&(pw - pu)) > 0.0 && (to - pw).dot(&(pu - pw)) > 0.0;
        flat && orient2d(&pu, &pv, &pw) == 0.0 && orient2d(&pu, &to, &pw) == 0.0 && between
    }

    /// Whether `v` lies on the sheet's boundary (not a crack).
    pub(crate) fn is_on_outline(&self, v: VertexId) -> bool {
        self.stars[v.index()].iter().any(|&t| {
            self.triangles[t.index()].edges.iter().any(|&e| {
                let edge = &self.edges[e.index()];
                edge.vertices.contains(&v) && edge.triangles().1.is_none() && !edge.crack
            })
        })
    }

    /// Whether `v` lies on any boundary, the outline or a side of a crack: an edge at `v`
    /// is held by one triangle. Such a vertex splits when a new crack reaches it; one
    /// inside the sheet does not (a crack's tip).
    pub(crate) fn is_on_boundary(&self, v: VertexId) -> bool {
        self.stars[v.index()].iter().any(|&t| {
            self.triangles[t.index()].edges.iter().any(|&e| {
                let edge = &self.edges[e.index()];
                edge.vertices.contains(&v) && edge.triangles().1.is_none()
            })
        })
    }

    /// The other ends of the outline edges (one triangle, not a crack) at `v`: none for
    /// an interior vertex, two for a vertex on a simple stretch of the outline. Inline,
    /// not allocated: every cut asks it of each pinned vertex (a sheet's whole pinned
    /// edge), and the allocations were most of a short progressive stretch's asking.
    pub(crate) fn outline_neighbours(&self, v: VertexId) -> SmallVec<[VertexId; 4]> {
        self.edge_ends_at(v, |edge| edge.triangles().1.is_none() && !edge.crack)
    }

    /// The other ends of the edges at `v` that `keep` accepts, each once, sorted.
    fn edge_ends_at(
        &self,
        v: VertexId,
        keep: impl Fn(&super::Edge) -> bool,
    ) -> SmallVec<[VertexId; 4]> {
        let mut out: SmallVec<[VertexId; 4]> = SmallVec::new();
        // Pushed, not collected (SmallVec's `extend` from the chained iterator cost more
        // than the scan).
        for &t in &self.stars[v.index()] {
            for &e in &self.triangles[t.index()].edges {
                let edge = &self.edges[e.index()];
                let [a, b] = edge.vertices;
                if (a == v || b == v) && keep(edge) {
                    out.push(if a == v { b } else { a });
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Set a vertex's rest position and the texture coordinate of every corner it is (also
    /// how a snap of a cut that then failed is undone): for a vertex on no UV seam.
    pub(crate) fn restore_vertex(
        &mut self,
        v: VertexId,
        position: Point3<f64>,
        uv: Option<Point2<f64>>,
    ) {
        self.revise();
        self.positions[v.index()] = position;
        if let (Some(uvs), Some(uv)) = (&mut self.corner_uvs, uv) {
            for &t in &self.stars[v.index()] {
                let tri = &self.triangles[t.index()];
                if let Some(k) = tri.vertices.iter().position(|&w| w == v) {
                    uvs[t.index()][k] = uv;
                }
            }
        }
    }

    /// The texture coordinates of vertex `v`'s corners, in the order of its star (several
    /// on a UV seam): what [`Mesh::restore_vertex_texture`] puts back.
    pub(crate) fn vertex_texture(&self, v: VertexId) -> Option<VertexTexture> {
        self.stars[v.index()]
            .iter()
            .map(|&t| self.uv_at(t, v))
            .collect()
    }

    /// Set a vertex's rest position and the texture coordinates of its corners, in the
    /// order of its star, as [`Mesh::vertex_texture`] read them (undoing a slide, on a UV
    /// seam too).
    pub(crate) fn restore_vertex_texture(
        &mut self,
        v: VertexId,
        position: Point3<f64>,
        texture: Option<&VertexTexture>,
    ) {
        self.revise();
        self.positions[v.index()] = position;
        if let (Some(uvs), Some(texture)) = (&mut self.corner_uvs, texture) {
            for (&t, &uv) in self.stars[v.index()].iter().zip(texture) {
                let tri = &self.triangles[t.index()];
                if let Some(k) = tri.vertices.iter().position(|&w| w == v) {
                    uvs[t.index()][k] = uv;
                }
            }
        }
    }

    /// The texture coordinate of vertex `v` in its first triangle (the same in all of
    /// them off a UV seam).
    pub(crate) fn vertex_uv(&self, v: VertexId) -> Option<Point2<f64>> {
        self.uv_at(*self.stars[v.index()].first()?, v)
    }

    /// The texture coordinate at barycentric coordinates `b` of triangle `t`.
    pub(crate) fn uv_interpolated(&self, t: TriangleId, b: &[f64; 3]) -> Option<Point2<f64>> {
        let u = self.corner_uvs.as_ref()?[t.index()];
        Some(Point2::from(
            u[0].coords * b[0] + u[1].coords * b[1] + u[2].coords * b[2],
        ))
    }
}

/// Barycentric coordinates summing to 1 within this are a point's (a kept move's lift
/// shifts them by a few roundings).
const BARY_SUM_ROUNDING: f64 = 1e-9;

/// A star whose triangles' normals meet at an angle with a sine below this is flat: a
/// vertex may slide inside it without changing the surface (its area changes by about
/// the square of it).
pub(super) const FLAT_STAR_SINE: f64 = 1e-12;

impl Mesh {
    /// The other ends of the crack edges (opened or not) at `v`, each once.
    pub(crate) fn crack_ends_at(&self, v: VertexId) -> SmallVec<[VertexId; 4]> {
        self.edge_ends_at(v, |edge| edge.crack)
    }

    /// Whether an edge at `v` is a crack edge (opened or not).
    pub(crate) fn has_crack_edge_at(&self, v: VertexId) -> bool {
        self.stars[v.index()].iter().any(|&s| {
            self.triangles[s.index()].edges.iter().any(|&f| {
                let edge = &self.edges[f.index()];
                edge.crack && edge.vertices.contains(&v)
            })
        })
    }

    /// Whether the triangles around `v` lie in one plane, facing one way (to a sine of
    /// [`FLAT_STAR_SINE`]).
    pub(crate) fn star_is_flat(&self, v: VertexId) -> bool {
        self.stars_are_flat(&[v])
    }

    /// Whether the triangles around every vertex of `vertices` (the copies of one
    /// material point across a crack) lie in one plane, facing one way (to a sine of
    /// [`FLAT_STAR_SINE`]).
    pub(crate) fn stars_are_flat(&self, vertices: &[VertexId]) -> bool {
        let normal = |s: TriangleId| {
            let c = self.triangles[s.index()]
                .vertices
                .map(|u| self.positions[u.index()]);
            (c[1] - c[0]).cross(&(c[2] - c[0]))
        };
        let mut star = vertices.iter().flat_map(|v| &self.stars[v.index()]);
        let Some(&first) = star.next() else {
            return false;
        };
        let first = normal(first);
        star.all(|&s| {
            let n = normal(s);
            n.dot(&first) > 0.0
                && n.cross(&first).norm() <= FLAT_STAR_SINE * n.norm() * first.norm()
        })
    }

    /// Move vertex `v` to `to`, a point of its flat star's plane inside the star (the
    /// smoothing of a flat region in any orientation): the surface and its area stay,
    /// the texture coordinate is interpolated where `to` lies. Returns the corners and
    /// barycentric coordinates of `to` in the star triangle holding it before the move.
    /// Refused, changing nothing: a vertex on the boundary or a crack, with seam copies
    /// or on a UV seam, a star that is not flat, a point outside the star, or a fold.
    pub(crate) fn move_vertex_in_flat_star(
        &mut self,
        v: VertexId,
        to: Point3<f64>,
    ) -> Result<([VertexId; 3], [f64; 3])> {
        let item = || format!("vertex {v}");
        if !to.iter().all(|c| c.is_finite()) {
            return Err(Error::edit(item(), "target is not finite"));
        }
        if self.seams[v.index()] != v || self.is_on_boundary(v) || self.is_on_uv_seam(v) {
            return Err(Error::edit(
                item(),
                "lies on the boundary, a crack or a UV seam",
            ));
        }
        if !self.star_is_flat(v) {
            return Err(Error::edit(item(), "its star is not flat"));
        }
        let star: smallvec::SmallVec<[TriangleId; 12]> =
            smallvec::SmallVec::from_slice(&self.stars[v.index()]);
        if self.has_crack_edge_at(v) {
            return Err(Error::edit(item(), "lies on a crack"));
        }
        // The star triangle holding `to`, by barycentric coordinates in its plane.
        let mut holder = None;
        for &s in &star {
            let c = self.triangles[s.index()]
                .vertices
                .map(|u| self.positions[u.index()]);
            let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
            let area = |a: &Point3<f64>, b: &Point3<f64>| (a - to).cross(&(b - to)).dot(&n);
            let total = n.norm_squared();
            let b = [area(&c[1], &c[2]), area(&c[2], &c[0]), area(&c[0], &c[1])].map(|x| x / total);
            if b.iter().all(|&x| x >= 0.0) {
                holder = Some((s, b));
                break;
            }
        }
        let Some((t, b)) = holder else {
            return Err(Error::edit(item(), "target lies outside its star"));
        };
        if let Some(s) = self.folded_by_moving(v, &star, to) {
            return Err(Error::edit(
                item(),
                format!("moving it would fold triangle {s}"),
            ));
        }
        let corners = self.triangles[t.index()].vertices;
        let uv = self.uv_interpolated(t, &b);
        self.restore_vertex(v, to, uv);
        Ok((corners, b))
    }

    /// The first triangle of `star` (around `v`) that moving `v` to `to` would turn over
    /// (its normal against the one it has) or make flat.
    fn folded_by_moving(
        &self,
        v: VertexId,
        star: &[TriangleId],
        to: Point3<f64>,
    ) -> Option<TriangleId> {
        star.iter().copied().find(|&s| {
            let before = self.triangles[s.index()]
                .vertices
                .map(|u| self.positions[u.index()]);
            let after = self.triangles[s.index()].vertices.map(|u| {
                if u == v {
                    to
                } else {
                    self.positions[u.index()]
                }
            });
            let n0 = (before[1] - before[0]).cross(&(before[2] - before[0]));
            let n1 = (after[1] - after[0]).cross(&(after[2] - after[0]));
            !(n0.dot(&n1) > 0.0) || self.is_flat_corners(after)
        })
    }

    /// Move vertex `v` of a curved star by `kept` ([`Mesh::area_keeping_move`] over the
    /// corners of its star triangle `t`): to a point of `t` lifted off it so the star
    /// keeps its area, as the star's other triangles turn about their far edges (the
    /// smoothing of a cut that lets snapping change the surface). The texture coordinate
    /// follows from the point's coordinates in `t` (a lift alone, the point at `v`'s own
    /// corner, keeps it, and may move a vertex on a UV seam). Returns `kept`. Refused,
    /// changing nothing: a vertex on the boundary, a crack or (but for a lift alone) a UV
    /// seam, with seam copies, `t`
    /// not around `v` or not `kept`'s corners, coordinates that are not a point's, or a
    /// move that would fold or flatten a star triangle or fold its texture.
    pub(crate) fn move_vertex_on_curved_star(
        &mut self,
        v: VertexId,
        t: TriangleId,
        kept: KeptMove,
    ) -> Result<KeptMove> {
        let item = || format!("vertex {v}");
        // A lift alone (the point at `v`'s own corner) keeps every texture coordinate, so
        // it may move a vertex on a UV seam.
        let lift_alone = kept
            .corners
            .iter()
            .zip(kept.bary)
            .all(|(&c, b)| b == if c == v { 1.0 } else { 0.0 });
        if self.seams[v.index()] != v
            || self.is_on_boundary(v)
            || (self.is_on_uv_seam(v) && !lift_alone)
            || self.has_crack_edge_at(v)
        {
            return Err(Error::edit(
                item(),
                "lies on the boundary, a crack or a UV seam",
            ));
        }
        let star: smallvec::SmallVec<[TriangleId; 12]> =
            smallvec::SmallVec::from_slice(&self.stars[v.index()]);
        if !star.contains(&t) || self.triangles[t.index()].vertices != kept.corners {
            return Err(Error::edit(
                item(),
                format!("triangle {t} is not around it, or not the move's"),
            ));
        }
        // The lift may carry the point a little past `t`'s sides (its coordinates
        // then extrapolate `t`'s map, as a simulation carries them): the fold test
        // below is what bounds the move.
        let b = kept.bary;
        let sum: f64 = b.iter().sum();
        if !b.iter().all(|x| x.is_finite()) || !((sum - 1.0).abs() <= BARY_SUM_ROUNDING) {
            return Err(Error::edit(
                item(),
                "the move's coordinates are not a point",
            ));
        }
        let to = kept.position;
        if let Some(s) = self.folded_by_moving(v, &star, to) {
            return Err(Error::edit(
                item(),
                format!("moving it would fold triangle {s}"),
            ));
        }
        if lift_alone {
            let texture = self.vertex_texture(v);
            self.restore_vertex_texture(v, to, texture.as_ref());
            return Ok(kept);
        }
        let uv = self.uv_interpolated(t, &b);
        if let (Some(new), Some(old)) = (uv, self.vertex_uv(v)) {
            if let Some(s) = self.texture_folded_by(v, &star, new - old) {
                return Err(Error::edit(
                    item(),
                    format!("moving it would fold triangle {s}'s texture"),
                ));
            }
        }
        self.restore_vertex(v, to, uv);
        Ok(kept)
    }
}
