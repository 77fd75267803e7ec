//! A user's surface polylines as the straight pieces of a surface cut: consecutive points
//! of one triangle (or one edge) joined directly, points apart by a walk along the
//! surface (`walk.rs`), across cracks or not as the caller says.

use super::places::Place;
use super::surface::{Piece, Within, shared_edge, triangles_of};
use super::walk::Cracks;
use crate::mesh::{Mesh, SurfacePoint};
use crate::{Error, Result};

/// A user's surface point as a place of the incision: an edge point by its edge's own
/// orientation, a point on a triangle's boundary as that vertex or edge point.
pub(crate) fn place_of(mesh: &Mesh, p: &SurfacePoint) -> Place {
    match *p {
        SurfacePoint::Vertex(v) => Place::Vertex(v),
        SurfacePoint::Edge { from, to, t } => {
            let edge = mesh.edge_between(from, to).expect("validated");
            let s = if mesh.edge_row(edge).vertices[0] == from {
                t
            } else {
                1.0 - t
            };
            Place::Edge { edge, s }
        }
        SurfacePoint::Face { triangle, bary } => {
            super::places::boundary_place(mesh, triangle, &bary)
                .unwrap_or(Place::Inside { triangle, bary })
        }
    }
}

/// What snapping must know of a user's surface polylines: the planes of the steps that
/// walk along the surface, and the vertices that may not move (the corners of every
/// triangle holding one of the user's points, which are given on those triangles and
/// whose normals set the steps' planes). The polylines are valid (their pieces found).
pub(crate) fn walked_planes_and_anchors(
    mesh: &Mesh,
    polylines: &[Vec<SurfacePoint>],
) -> (Vec<super::walk::StepPlane>, Vec<crate::mesh::VertexId>) {
    let (mut planes, mut anchors) = (Vec::new(), Vec::new());
    for line in polylines {
        let places: Vec<Place> = line.iter().map(|p| place_of(mesh, p)).collect();
        for p in &places {
            for t in triangles_of(mesh, *p) {
                anchors.extend(mesh.tri(t).vertices);
            }
        }
        for step in places.windows(2) {
            let (a, b) = (step[0], step[1]);
            let tb = triangles_of(mesh, b);
            let apart = a != b
                && shared_edge(mesh, a, b).is_none()
                && !triangles_of(mesh, a).iter().any(|t| tb.contains(t));
            if apart && let Some(plane) = super::walk::step_plane(mesh, a, b) {
                planes.push(plane);
            }
        }
    }
    anchors.sort_unstable();
    anchors.dedup();
    (planes, anchors)
}

/// The pieces of a user's surface polylines: consecutive points of one triangle (or one
/// edge) are joined by a straight piece, points apart by a walk along the surface in the
/// plane of the step; a polyline that closes on itself (last point the first) cuts a loop.
pub(crate) fn polyline_pieces(
    mesh: &Mesh,
    polylines: &[Vec<SurfacePoint>],
    cracks: Cracks,
) -> Result<Vec<Piece>> {
    let mut pieces = Vec::new();
    // The pieces of the mesh, found when a step first walks: a walk crosses any crack on
    // its way, but its two points must lie on one piece (on two, the step asks for a cut
    // from one body to another, which the world may have moved apart).
    let mut components: Option<crate::mesh::Components> = None;
    for (i, line) in polylines.iter().enumerate() {
        if line.len() < 2 {
            return Err(Error::field(
                format!("polylines[{i}]"),
                format!("needs at least two points, got {}", line.len()),
            ));
        }
        for (k, p) in line.iter().enumerate() {
            p.validate(mesh, &format!("polylines[{i}][{k}]"))?;
        }
        let places: Vec<Place> = line.iter().map(|p| place_of(mesh, p)).collect();
        for k in 0..places.len() - 1 {
            let (a, b) = (places[k], places[k + 1]);
            if a == b {
                continue;
            }
            let within = match shared_edge(mesh, a, b) {
                Some(e) => Within::Edge(e),
                None => {
                    let tb = triangles_of(mesh, b);
                    match triangles_of(mesh, a).into_iter().find(|t| tb.contains(t)) {
                        Some(t) => Within::Triangle(t),
                        None => {
                            // Points apart: walk along the surface in the step's plane.
                            let step = || format!("polylines[{i}][{k}..{}]", k + 2);
                            let of = &components
                                .get_or_insert_with(|| mesh.components())
                                .of_triangle;
                            let piece =
                                |p: Place| triangles_of(mesh, p).first().map(|t| of[t.index()]);
                            if piece(a) != piece(b) {
                                return Err(Error::field(
                                    step(),
                                    "the two points lie on different pieces",
                                ));
                            }
                            let walked =
                                super::walk::walk(mesh, a, b, cracks).ok_or_else(|| {
                                    Error::field(
                                        step(),
                                        "no walk along the surface joins the two points in the \
                                     plane through them that holds the surface's normal \
                                     (or the normals at them are opposite, and no such \
                                     plane is defined)",
                                    )
                                })?;
                            pieces.extend(walked);
                            continue;
                        }
                    }
                }
            };
            pieces.push(Piece {
                from: a,
                to: b,
                within,
            });
        }
    }
    Ok(pieces)
}
