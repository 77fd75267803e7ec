//! The mesh edits the cut and the refinement are built from. Each validates everything
//! first and only then touches the tables, so a refused edit leaves the mesh as it was.

use nalgebra::{Point2, Point3, Vector3};

use super::{EdgeId, Mesh, NO_TRIANGLE, TriangleId, VertexId};
use crate::{Error, Result};

/// Relative tolerance for "this point lies on that segment" when a split edge passes its
/// crack flag to its pieces. Pieces are made by interpolation, so they sit on the segment
/// to rounding; 1e-9 leaves room for that and nothing else.
const ON_SEGMENT_TOLERANCE: f64 = 1e-9;

/// A child corner within this fraction of a parent's edge length from that edge (and
/// along it) lies on it, for its texture coordinate: the edge points a cut and a
/// bisection make sit there to rounding.
const ON_EDGE_UV: f64 = 1e-9;

impl Mesh {
    /// Append an isolated vertex, to be used by a following [`Mesh::replace_triangles`]
    /// (its texture coordinates, if the mesh has them, are interpolated there in each
    /// triangle that uses it). An isolated vertex fails the conformity check until a
    /// triangle uses it.
    pub fn add_vertex(&mut self, position: Point3<f64>) -> Result<VertexId> {
        let index = self.positions.len();
        for (axis, value) in ["x", "y", "z"].into_iter().zip(position.iter()) {
            if !value.is_finite() {
                return Err(Error::NonFiniteCoordinate {
                    vertex: index,
                    axis,
                    value: *value,
                });
            }
        }
        if index >= (u32::MAX - 1) as usize {
            return Err(Error::edit(
                format!("vertex {index}"),
                "vertex table is full",
            ));
        }
        self.revise();
        self.positions.push(position);
        self.stars.push(super::Star::new());
        self.seams.push(VertexId::from_index(index));
        Ok(VertexId::from_index(index))
    }

    /// Replace each listed triangle by the children given for it (index replacement,
    /// thesis 3.4.2): the first child takes the parent's slot, the others are appended in
    /// order. Returns the ids of each parent's children.
    ///
    /// The children of a parent must tile it: each counter-clockwise about the parent's
    /// normal with positive area, their areas summing to the parent's. No edge may end up
    /// shared by more than two triangles, nor traversed twice in one direction. Vertices
    /// placed inside an edge of a neighbour leave a hanging node until that neighbour is
    /// replaced too; the conformity check reports it.
    pub fn replace_triangles(
        &mut self,
        replacements: &[(TriangleId, Vec<[VertexId; 3]>)],
    ) -> Result<Vec<Vec<TriangleId>>> {
        // The ids follow from the rule above; the cutter, which needs none, calls
        // `replace_triangles_in_place` (a list per parent: 146 allocations of a punch).
        let mut next = self.triangles.len();
        let ids = replacements
            .iter()
            .map(|(t, children)| {
                std::iter::once(*t)
                    .chain((1..children.len()).map(|_| {
                        next += 1;
                        TriangleId::from_index(next - 1)
                    }))
                    .collect()
            })
            .collect();
        self.replace_triangles_in_place(replacements)?;
        Ok(ids)
    }

    /// [`Mesh::replace_triangles`] without the list of ids.
    pub(crate) fn replace_triangles_in_place<C: AsRef<[[VertexId; 3]]>>(
        &mut self,
        replacements: &[(TriangleId, C)],
    ) -> Result<()> {
        self.validate_replacements(replacements)?;
        // Each child's texture coordinates, interpolated in its parent's own (each side
        // of a UV seam keeps its coordinates), before the parents' rows are overwritten.
        let child_uvs: Vec<smallvec::SmallVec<[[Point2<f64>; 3]; 8]>> = match &self.corner_uvs {
            None => Vec::new(),
            Some(_) => replacements
                .iter()
                .map(|(t, children)| {
                    children
                        .as_ref()
                        .iter()
                        .map(|c| c.map(|w| self.uv_in_parent(*t, w)))
                        .collect()
                })
                .collect(),
        };
        let parent_cracks: Vec<Vec<(Point3<f64>, Point3<f64>)>> = replacements
            .iter()
            .map(|(t, _)| self.crack_segments(*t))
            .collect();
        for (t, _) in replacements {
            self.detach(*t);
        }
        for (r, ((t, children), cracks)) in replacements.iter().zip(&parent_cracks).enumerate() {
            let origin = self.triangles[t.index()].origin;
            let positions = &self.positions;
            let hint = |a: VertexId, b: VertexId| {
                let (pa, pb) = (positions[a.index()], positions[b.index()]);
                cracks
                    .iter()
                    .any(|(p, q)| on_segment(&pa, p, q) && on_segment(&pb, p, q))
            };
            // `hint` borrows positions only; attach needs the whole mesh mutably, so
            // evaluate hints up front for the children's edges.
            // On the stack: a crossed triangle has a handful of children.
            let children = children.as_ref();
            // A parent with no crack edge (nearly every one) hints nothing.
            let hints: smallvec::SmallVec<[[bool; 3]; 8]> = if cracks.is_empty() {
                smallvec::smallvec![[false; 3]; children.len()]
            } else {
                children
                    .iter()
                    .map(|c| [0, 1, 2].map(|i| hint(c[i], c[(i + 1) % 3])))
                    .collect()
            };
            for (k, (child, child_hints)) in children.iter().zip(hints).enumerate() {
                let slot = if k == 0 {
                    *t
                } else {
                    TriangleId::from_index(self.triangles.len())
                };
                let lookup = |a: VertexId, b: VertexId| {
                    (0..3).any(|i| {
                        child_hints[i]
                            && ((child[i] == a && child[(i + 1) % 3] == b)
                                || (child[i] == b && child[(i + 1) % 3] == a))
                    })
                };
                self.attach(slot, *child, origin, &lookup);
                let uv = child_uvs.get(r).map(|c| c[k]);
                self.store_corner_uvs(slot, uv);
            }
        }
        Ok(())
    }

    /// Insert a vertex on edge `e` at parameter `s` in (0, 1) from its first to its second
    /// vertex, bisecting each triangle that shares the edge (so the mesh stays conformal).
    /// Position and texture coordinate are interpolated. On a crack edge the other side's
    /// coincident edge is split too, at a seam copy of the new vertex (an edge on the crack
    /// is split on both sides), and all the pieces stay crack edges. Returns the new vertex
    /// on `e`.
    pub fn insert_vertex_on_edge(&mut self, e: super::EdgeId, s: f64) -> Result<VertexId> {
        self.check_edge(e)?;
        if !(s > 0.0 && s < 1.0) {
            return Err(Error::field(
                "s",
                format!("must lie strictly inside (0, 1), got {s}"),
            ));
        }
        let edge = self.edges[e.index()];
        let [p, q] = edge.vertices;
        let position =
            self.positions[p.index()] + (self.positions[q.index()] - self.positions[p.index()]) * s;
        let mut split = vec![e];
        if edge.crack {
            split.extend(self.crack_twins(e));
        }
        let before = self.positions.len();
        let mut mids = Vec::with_capacity(split.len());
        for _ in &split {
            match self.add_vertex(position) {
                Ok(m) => mids.push(m),
                Err(err) => {
                    self.truncate_isolated_vertices(before);
                    return Err(err);
                }
            }
        }
        let mut replacements = Vec::new();
        for (&f, &m) in split.iter().zip(&mids) {
            let [a0, b0] = self.edges[f.index()].vertices;
            let (first, second) = self.edges[f.index()].triangles();
            for t in std::iter::once(first).chain(second) {
                let v = self.triangles[t.index()].vertices;
                let i = (0..3)
                    .find(|&i| {
                        let (a, b) = (v[i], v[(i + 1) % 3]);
                        (a == a0 && b == b0) || (a == b0 && b == a0)
                    })
                    .expect("edge table names a triangle that has the edge");
                let (a, b, c) = (v[i], v[(i + 1) % 3], v[(i + 2) % 3]);
                replacements.push((t, vec![[a, m, c], [m, b, c]]));
            }
        }
        match self.replace_triangles_in_place(&replacements) {
            Ok(()) => {
                // The copies made on the twins are one material point with `mids[0]`.
                for &m in &mids[1..] {
                    self.link_seam(mids[0], m);
                }
                Ok(mids[0])
            }
            Err(err) => {
                self.truncate_isolated_vertices(before);
                Err(err)
            }
        }
    }

    /// The crack edges lying on the same material segment as crack edge `e`: the other
    /// side of the incision.
    pub(super) fn crack_twins(&self, e: super::EdgeId) -> Vec<super::EdgeId> {
        let [p, q] = self.edges[e.index()].vertices;
        let mut twins = Vec::new();
        for pc in self.seam_copies(p) {
            for qc in self.seam_copies(q) {
                if let Some(f) = self.edge_between(pc, qc)
                    && f != e
                    && self.edges[f.index()].crack
                    && !twins.contains(&f)
                {
                    twins.push(f);
                }
            }
        }
        twins
    }

    /// Put `copy` (a ring of its own) into the seam ring of `v`.
    fn link_seam(&mut self, v: VertexId, copy: VertexId) {
        let next = self.seams[v.index()];
        self.seams[v.index()] = copy;
        self.seams[copy.index()] = next;
    }

    /// Split vertex `v` in two: the triangles in `moved` take a new copy of it (same rest
    /// position and texture coordinate: a seam), the rest keep `v`. Edges that were shared
    /// by a moved and a kept triangle become two crack edges. Returns the copy.
    pub fn split_vertex(&mut self, v: VertexId, moved: &[TriangleId]) -> Result<VertexId> {
        self.check_vertex(v)?;
        if moved.is_empty() {
            return Err(Error::edit(
                format!("vertex {v}"),
                "no triangle to move to the copy",
            ));
        }
        for (k, &t) in moved.iter().enumerate() {
            self.check_triangle(t)?;
            if !self.triangles[t.index()].vertices.contains(&v) {
                return Err(Error::edit(
                    format!("triangle {t}"),
                    format!("does not use vertex {v}"),
                ));
            }
            if moved[..k].contains(&t) {
                return Err(Error::edit(format!("triangle {t}"), "listed twice"));
            }
        }
        if moved.len() == self.stars[v.index()].len() {
            return Err(Error::edit(
                format!("vertex {v}"),
                "every triangle would move: nothing is split",
            ));
        }
        let position = self.positions[v.index()];
        let copy = self.add_vertex(position)?;
        self.link_seam(v, copy);
        // In place: the moved triangles keep their ids, their shape (the copy sits where
        // `v` is, so their boxes stay) and every edge away from `v`. Of
        // their edges at `v`, one whose triangles all move is renamed to the copy; one
        // shared with a kept triangle stays with that triangle and the moved one gets a
        // new edge from the copy, both crack edges. (Detaching and re-attaching the
        // moved triangles deleted and recreated all their edges: 6% of a punch.)
        for &t in moved {
            let tri = self.triangles[t.index()];
            for (i, &e) in tri.edges.iter().enumerate() {
                let edge = self.edges[e.index()];
                if !edge.vertices.contains(&v) {
                    continue;
                }
                let other = if edge.vertices[0] == v {
                    edge.vertices[1]
                } else {
                    edge.vertices[0]
                };
                let neighbour = edge.other_triangle(t);
                if neighbour.is_none_or(|n| moved.contains(&n)) {
                    // Every id is below the copy's, the newest.
                    self.edges[e.index()].vertices = [other, copy];
                    continue;
                }
                let slots = &mut self.edges[e.index()].triangles;
                if slots[0] == t.0 {
                    slots[0] = slots[1];
                }
                slots[1] = NO_TRIANGLE;
                self.edges[e.index()].crack = true;
                self.triangles[t.index()].edges[i] = EdgeId::from_index(self.edges.len());
                self.edges.push(super::Edge {
                    vertices: [other, copy],
                    triangles: [t.0, NO_TRIANGLE],
                    crack: true,
                });
            }
            for corner in &mut self.triangles[t.index()].vertices {
                if *corner == v {
                    *corner = copy;
                }
            }
            let star = &mut self.stars[v.index()];
            if let Some(pos) = star.iter().position(|&s| s == t) {
                star.swap_remove(pos);
            }
            self.stars[copy.index()].push(t);
        }
        Ok(copy)
    }

    /// Undo [`Mesh::add_vertex`] calls back to `len` vertices (a failed edit's cleanup);
    /// the vertices removed are isolated and in no seam ring.
    pub(crate) fn truncate_isolated_vertices(&mut self, len: usize) {
        debug_assert!(self.stars[len..].iter().all(|s| s.is_empty()));
        self.revise();
        self.positions.truncate(len);
        self.stars.truncate(len);
        self.seams.truncate(len);
    }

    /// The texture coordinate at vertex `w` (a corner of triangle `t`, or a point on it)
    /// interpolated from `t`'s corners, by `w`'s barycentric coordinates in `t`'s plane.
    /// A point on an edge of `t` is interpolated along that edge alone, from its end with
    /// the smaller id: the triangle across the edge then computes the same coordinate bit
    /// for bit, so an edge that is no seam does not become one by rounding.
    fn uv_in_parent(&self, t: TriangleId, w: VertexId) -> Point2<f64> {
        let tri = &self.triangles[t.index()];
        let uvs = self
            .corner_uvs
            .as_ref()
            .expect("called with texture coordinates")[t.index()];
        if let Some(k) = tri.vertices.iter().position(|&c| c == w) {
            return uvs[k];
        }
        let p = tri.vertices.map(|v| self.positions[v.index()]);
        let x = self.positions[w.index()];
        // On an edge: the nearest of the three within ON_EDGE_UV of its length, measured
        // along and across the edge itself. A barycentric coordinate would not do on a
        // sliver, whose tiny area makes it inexact: a bisection's midpoint took a
        // coordinate 7e-8 off its other side's there, a crack in the texture.
        let on_edge = (0..3)
            .filter_map(|k| {
                // The edge opposite corner k: from corner i to corner j, i the smaller id,
                // so the triangle across the edge finds the same parameter.
                let (mut i, mut j) = ((k + 1) % 3, (k + 2) % 3);
                if tri.vertices[j] < tri.vertices[i] {
                    std::mem::swap(&mut i, &mut j);
                }
                let d = p[j] - p[i];
                let length2 = d.norm_squared();
                let s = (x - p[i]).dot(&d) / length2;
                let across2 = (x - (p[i] + d * s)).norm_squared() / length2;
                let along = (-ON_EDGE_UV..=1.0 + ON_EDGE_UV).contains(&s);
                (along && across2 <= ON_EDGE_UV * ON_EDGE_UV).then_some((across2, i, j, s))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, i, j, s)) = on_edge {
            return uvs[i] + (uvs[j] - uvs[i]) * s;
        }
        let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
        let area = |a: &Point3<f64>, b: &Point3<f64>| (a - x).cross(&(b - x)).dot(&n);
        let total = n.norm_squared();
        let b = [area(&p[1], &p[2]), area(&p[2], &p[0]), area(&p[0], &p[1])].map(|a| a / total);
        Point2::from(uvs[0].coords * b[0] + uvs[1].coords * b[1] + uvs[2].coords * b[2])
    }

    /// The rest-space segments of a triangle's crack edges.
    fn crack_segments(&self, t: TriangleId) -> Vec<(Point3<f64>, Point3<f64>)> {
        self.triangles[t.index()]
            .edges
            .iter()
            .map(|e| self.edges[e.index()])
            .filter(|e| e.crack)
            .map(|e| {
                (
                    self.positions[e.vertices[0].index()],
                    self.positions[e.vertices[1].index()],
                )
            })
            .collect()
    }

    /// Twice the area times the unit normal of a triangle with these corners.
    pub(crate) fn normal_vector(&self, p: [Point3<f64>; 3]) -> Vector3<f64> {
        (p[1] - p[0]).cross(&(p[2] - p[0]))
    }
}

/// Whether `x` lies on the closed segment `p`–`q` to [`ON_SEGMENT_TOLERANCE`].
fn on_segment(x: &Point3<f64>, p: &Point3<f64>, q: &Point3<f64>) -> bool {
    let d = q - p;
    let len2 = d.norm_squared();
    let r = x - p;
    let t = r.dot(&d);
    if t < -ON_SEGMENT_TOLERANCE * len2 || t > (1.0 + ON_SEGMENT_TOLERANCE) * len2 {
        return false;
    }
    d.cross(&r).norm() <= ON_SEGMENT_TOLERANCE * len2
}
