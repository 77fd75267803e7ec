//! A screen stroke's joints beside an edge (docs/method.md §1). Two chords of a stroke
//! meet where the ray through their shared corner meets the surface, and the crack bends
//! there. Where snapping has moved the two ends of a triangle's edge onto the chords'
//! planes, one on each side of a joint, the crack runs from one end to the joint and on
//! to the other end, a hair beside the edge: the triangle between the bend and the edge
//! is a sliver whose two shorter sides are crack edges, and no bisection mends it (its
//! short sides stay). Seen through the camera the edge lies within a fraction of a pixel
//! of the two chords, so the crack takes the edge instead, and the report's deviation
//! grows by that distance.

use nalgebra::{Point2, Point3};
use rustc_hash::FxHashMap;

use super::blade::position_in;
use super::places::{Place, PlaceKey, place_key};
use super::surface::{Piece, Within, shared_edge};
use crate::mesh::Mesh;

/// Replace every joint inside a triangle whose two pieces end on one inner edge of it,
/// within `pixels` of that edge as `to_pixels` (points in positions `x` to the screen)
/// sees it, by the piece along the edge. Returns the largest such distance, in pixels
/// (zero when nothing moved): a bound on how much farther from the chords the crack now
/// runs.
pub(crate) fn straighten_joints_beside_edges(
    mesh: &Mesh,
    x: &[Point3<f64>],
    pieces: &mut Vec<Piece>,
    pixels: f64,
    to_pixels: &dyn Fn(&Point3<f64>) -> Option<Point2<f64>>,
) -> f64 {
    let mut at: FxHashMap<PlaceKey, Vec<usize>> = FxHashMap::default();
    for (i, piece) in pieces.iter().enumerate() {
        for end in [piece.from, piece.to] {
            if matches!(end, Place::Inside { .. }) {
                at.entry(place_key(&end)).or_default().push(i);
            }
        }
    }
    let mut joints: Vec<(PlaceKey, [usize; 2])> = at
        .into_iter()
        .filter_map(|(key, incident)| match incident[..] {
            [a, b] if a != b => Some((key, [a, b])),
            _ => None,
        })
        .collect();
    // In a fixed order, so the pieces come out the same on every run.
    joints.sort_unstable_by_key(|j| j.0);
    let mut gone = vec![false; pieces.len()];
    let mut along = Vec::new();
    let mut farthest = 0.0f64;
    for (key, [i, k]) in joints {
        if gone[i] || gone[k] {
            continue;
        }
        let (p, q) = (pieces[i], pieces[k]);
        let (Within::Triangle(t), Within::Triangle(u)) = (p.within, q.within) else {
            continue;
        };
        let other_end = |piece: Piece| {
            if place_key(&piece.from) == key {
                (piece.to, piece.from)
            } else {
                (piece.from, piece.to)
            }
        };
        let ((a, joint), (b, _)) = (other_end(p), other_end(q));
        let Place::Inside { triangle, .. } = joint else {
            continue;
        };
        if t != triangle || u != triangle || a == b {
            continue;
        }
        // Along an edge when both neighbours lie on one, else straight across the triangle.
        let within = match shared_edge(mesh, a, b) {
            // Along a border edge the crack would open nothing, where the joint's pieces
            // cut off what lies between them and the border.
            Some(edge) if mesh.edge_row(edge).triangles().1.is_none() => continue,
            Some(edge) => Within::Edge(edge),
            None => Within::Triangle(triangle),
        };
        let screen = |place: Place| to_pixels(&position_in(mesh, x, place));
        let (Some(sa), Some(sb), Some(sj)) = (screen(a), screen(b), screen(joint)) else {
            continue;
        };
        let distance = distance_to_segment(sj, sa, sb);
        if distance <= pixels {
            gone[i] = true;
            gone[k] = true;
            farthest = farthest.max(distance);
            along.push(Piece {
                from: a,
                to: b,
                within,
            });
        }
    }
    if along.is_empty() {
        return 0.0;
    }
    let mut index = 0;
    pieces.retain(|_| {
        index += 1;
        !gone[index - 1]
    });
    pieces.extend(along);
    farthest
}

/// Distance from `p` to the segment from `a` to `b`.
fn distance_to_segment(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let length_squared = ab.norm_squared();
    let t = if length_squared > 0.0 {
        ((p - a).dot(&ab) / length_squared).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{TriangleId, VertexId};

    /// The unit square in two triangles, (0, 1, 2) below its diagonal from 0 to 2 and
    /// (0, 2, 3) above, seen from above at a hundred pixels a unit.
    fn square() -> (Mesh, Vec<Point3<f64>>) {
        let corners = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let mesh = Mesh::from_indexed(&corners, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        let x = mesh.positions().to_vec();
        (mesh, x)
    }

    fn to_pixels(p: &Point3<f64>) -> Option<Point2<f64>> {
        Some(Point2::new(p.x, p.y) * 100.0)
    }

    /// The place of point (x, y) in the lower triangle (0, 1, 2).
    fn inside_lower(mesh: &Mesh, x: f64, y: f64) -> Place {
        let t = TriangleId(0);
        let corners = mesh.tri(t).vertices.map(|v| mesh.positions()[v.index()]);
        // (x, y) = (b1 + b2, b2) in the corners (0, 0), (1, 0), (1, 1).
        assert_eq!(corners[1], Point3::new(1.0, 0.0, 0.0));
        let bary = [1.0 - x, x - y, y];
        Place::Inside { triangle: t, bary }
    }

    fn bent(from: Place, joint: Place, to: Place) -> Vec<Piece> {
        let within = Within::Triangle(TriangleId(0));
        vec![
            Piece {
                from,
                to: joint,
                within,
            },
            Piece {
                from: joint,
                to,
                within,
            },
        ]
    }

    #[test]
    fn a_joint_a_hair_beside_an_inner_edge_is_taken_onto_the_edge() {
        let (mesh, x) = square();
        let (a, b) = (Place::Vertex(VertexId(0)), Place::Vertex(VertexId(2)));
        // 1e-4 below the diagonal: 0.007 pixels from it.
        let mut pieces = bent(a, inside_lower(&mesh, 0.5, 0.5 - 1e-4), b);
        let moved = straighten_joints_beside_edges(&mesh, &x, &mut pieces, 0.1, &to_pixels);
        assert!((moved - 1e-2 / 2f64.sqrt()).abs() < 1e-9, "moved {moved}");
        let diagonal = mesh.edge_between(VertexId(0), VertexId(2)).unwrap();
        assert_eq!(
            pieces,
            vec![Piece {
                from: a,
                to: b,
                within: Within::Edge(diagonal)
            }]
        );
    }

    #[test]
    fn a_joint_beside_the_straight_line_across_its_triangle_is_taken_off() {
        let (mesh, x) = square();
        let diagonal = mesh.edge_between(VertexId(0), VertexId(2)).unwrap();
        let (a, b) = (
            Place::Vertex(VertexId(1)),
            Place::Edge {
                edge: diagonal,
                s: 0.5,
            },
        );
        // Beside the line from (1, 0) to (0.5, 0.5), 0.05 pixels off.
        let mut pieces = bent(a, inside_lower(&mesh, 0.75, 0.25 + 5e-4), b);
        straighten_joints_beside_edges(&mesh, &x, &mut pieces, 0.1, &to_pixels);
        assert_eq!(pieces.len(), 1);
        assert_eq!((pieces[0].from, pieces[0].to), (a, b));
        assert_eq!(pieces[0].within, Within::Triangle(TriangleId(0)));
    }

    #[test]
    fn a_real_bend_and_a_joint_beside_the_border_stay() {
        let (mesh, x) = square();
        let (a, b) = (Place::Vertex(VertexId(0)), Place::Vertex(VertexId(2)));
        let mut bend = bent(a, inside_lower(&mesh, 0.7, 0.2), b);
        let before = bend.clone();
        assert_eq!(
            straighten_joints_beside_edges(&mesh, &x, &mut bend, 0.1, &to_pixels),
            0.0
        );
        assert_eq!(bend, before);
        // Along the bottom edge, a border: the bend cuts off what lies below it.
        let (a, b) = (Place::Vertex(VertexId(0)), Place::Vertex(VertexId(1)));
        let mut grazing = bent(a, inside_lower(&mesh, 0.5, 1e-4), b);
        let before = grazing.clone();
        straighten_joints_beside_edges(&mesh, &x, &mut grazing, 0.1, &to_pixels);
        assert_eq!(grazing, before);
    }
}
