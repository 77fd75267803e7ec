//! Node snapping for a blade (docs/method.md §1): a crossing within a fraction of its edge
//! from a vertex whose star is flat slides that vertex along the edge onto the blade, in
//! the rest shape and in the positions the cut is made in alike (the same edge parameter
//! in both), so no sliver is left beside it; a curved star never moves (it would change
//! the surface). The crossing is then found again with the vertex on the blade.

use nalgebra::Point3;

use super::blade::pieces;
use super::places::Place;
use super::snap::Snapped;
use super::surface::Piece;
use crate::curve::Blade;
use crate::mesh::{Mesh, VertexId};

/// Snap, then cross: the pieces, their distance from the plane, and the vertices moved.
pub(super) fn snap_and_cross(
    mesh: &mut Mesh,
    x: &[Point3<f64>],
    blade: &Blade,
    snap_fraction: f64,
    fixed: &[VertexId],
) -> (Vec<Piece>, f64, Vec<Snapped>) {
    let (found, deviation) = pieces(mesh, x, blade, None);
    if !(snap_fraction > 0.0) {
        return (found, deviation, Vec::new());
    }
    let mut moved_x: Vec<Point3<f64>> = Vec::new();
    let mut snapped: Vec<Snapped> = Vec::new();
    for piece in &found {
        for end in [piece.from, piece.to] {
            let Place::Edge { edge, s } = end else {
                continue;
            };
            let [a, b] = mesh.edge_row(edge).vertices;
            let (v, w, t) = if s < snap_fraction {
                (a, b, s)
            } else if s > 1.0 - snap_fraction {
                (b, a, 1.0 - s)
            } else {
                continue;
            };
            // Not twice, and not along an edge whose other end already moved onto the
            // blade (the edge's fraction was found before that move).
            if fixed.binary_search(&v).is_ok()
                || snapped.iter().any(|m| m.vertex == v || m.vertex == w)
            {
                continue;
            }
            let positions = if moved_x.is_empty() { x } else { &moved_x[..] };
            let target = positions[v.index()] + (positions[w.index()] - positions[v.index()]) * t;
            if folds_in(mesh, positions, v, target) {
                continue;
            }
            let (position, uv) = (mesh.positions()[v.index()], mesh.vertex_uv(v));
            if let Ok((corners, bary)) = mesh.slide_vertex_along_edge(v, w, t) {
                if moved_x.is_empty() {
                    moved_x = x.to_vec();
                }
                moved_x[v.index()] = target;
                snapped.push(Snapped {
                    vertex: v,
                    position,
                    uv,
                    corners,
                    bary,
                    on_path: None,
                });
            }
        }
    }
    if snapped.is_empty() {
        return (found, deviation, snapped);
    }
    let (found, deviation) = pieces(mesh, &moved_x, blade, None);
    (found, deviation, snapped)
}

/// Whether moving vertex `v` to `target` in positions `x` would turn a triangle of its
/// star over there (the cut's positions need not be flat where the rest star is).
fn folds_in(mesh: &Mesh, x: &[Point3<f64>], v: VertexId, target: Point3<f64>) -> bool {
    mesh.triangles_around(v).iter().any(|&t| {
        let c = mesh.tri(t).vertices.map(|u| x[u.index()]);
        let moved = mesh
            .tri(t)
            .vertices
            .map(|u| if u == v { target } else { x[u.index()] });
        let before = (c[1] - c[0]).cross(&(c[2] - c[0]));
        let after = (moved[1] - moved[0]).cross(&(moved[2] - moved[0]));
        !(before.dot(&after) > 0.0)
    })
}
