//! The crack's joints (docs/method.md §1): points of the crack between two pieces that
//! the cut's own tolerance lets it run straight past, and a screen stroke's tips beside
//! each other.
//!
//! Two chords of a stroke meet where the ray through their shared corner meets the
//! surface, and the crack bends there. Where snapping has moved the two ends of a
//! triangle's edge onto the chords' planes, one on each side of a joint, the crack runs
//! from one end to the joint and on to the other end, a hair beside the edge: the
//! triangle between the bend and the edge is a sliver whose two shorter sides are crack
//! edges, and no bisection mends it (its short sides stay). A vertex snapped beside a
//! joint, or a crossing a hair from a vertex the crack passes through, leaves a short
//! crack edge likewise; so does a texture-space path that passes through a snapped vertex
//! nearly along one of its edges and crosses that edge again a few hundredths along it.
//! Measured where the cut's tolerance is (through the camera, in texture space) the
//! straight line past such a point lies within what the chords leave of the tolerance,
//! so the crack takes it instead, and the report's deviation grows by that distance.
//! Where a chords' corner ray grazes a triangle seen nearly edge on, the two chords' ends
//! at the joint stand apart, two tips a fraction of a pixel apart on the screen: they are
//! joined first.

use nalgebra::{Point2, Point3};
use rustc_hash::FxHashMap;

use super::blade::position_in;
use super::places::{Place, PlaceKey, place_key};
use super::surface::{Piece, Within, bary_in, shared_edge};
use crate::geometry::segment_distance;
use crate::mesh::{Mesh, TriangleId};

/// How far the crack at a place already stands from the chords beyond their own
/// deviation (a tip joined onto it, an earlier straightening), where the cut's tolerance
/// is measured.
pub(crate) type Spent = FxHashMap<PlaceKey, f64>;

/// Where a place of the crack lies in the plane the cut's tolerance is measured in (the
/// screen, in pixels; texture space), seen in a triangle that holds it (texture
/// coordinates differ across a seam); `None` where it cannot be seen (behind the camera).
pub(crate) type Measure<'a> = &'a dyn Fn(Place, TriangleId) -> Option<Point2<f64>>;

/// Take off every point of the crack between exactly two pieces, inside a triangle or on
/// an edge (a chords' joint, or a crossing), whose two neighbours on the crack lie in one
/// triangle, where `measure` sees the straight line between them pass within `budget` of
/// it: the two pieces become one, along the edge the neighbours lie on or straight across
/// their triangle. Passes repeat until none takes a point off (a run of short chords
/// beside an edge goes point by point). What the crack at the three points has `spent`
/// already (their distance from the chords: a tip's join, an earlier pass's piece) counts
/// toward `budget`, and a new piece's ends take on what it spent. Returns the largest
/// distance so spent (zero when nothing moved): a bound on how much farther from the
/// chords the new pieces run.
pub(crate) fn straighten_past_points(
    mesh: &Mesh,
    pieces: &mut Vec<Piece>,
    budget: f64,
    mut spent: Spent,
    measure: Measure,
) -> f64 {
    let mut farthest = 0.0f64;
    // Each pass takes off at least one point, so there are fewer passes than pieces.
    for _ in 0..pieces.len() {
        let Some(spent_here) = straighten_once(mesh, pieces, budget, &mut spent, measure) else {
            break;
        };
        farthest = farthest.max(spent_here);
    }
    farthest
}

/// One pass of [`straighten_past_points`]: each piece takes part in one straightening
/// at most. Returns the largest distance spent, or `None` when nothing moved.
fn straighten_once(
    mesh: &Mesh,
    pieces: &mut Vec<Piece>,
    budget: f64,
    spent: &mut Spent,
    measure: Measure,
) -> Option<f64> {
    let mut at: FxHashMap<PlaceKey, Vec<usize>> = FxHashMap::default();
    for (i, piece) in pieces.iter().enumerate() {
        for end in [piece.from, piece.to] {
            if !matches!(end, Place::Vertex(_)) {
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
    let mut straight = Vec::new();
    let mut farthest = 0.0f64;
    for (key, [i, k]) in joints {
        if gone[i] || gone[k] {
            continue;
        }
        let (p, q) = (pieces[i], pieces[k]);
        let other_end = |piece: Piece| {
            if place_key(&piece.from) == key {
                (piece.to, piece.from)
            } else {
                (piece.from, piece.to)
            }
        };
        let ((a, joint), (b, _)) = (other_end(p), other_end(q));
        if a == b {
            continue;
        }
        let Some(within) = straight_between(mesh, a, b, [p.within, q.within]) else {
            continue;
        };
        // The new piece's ends seen in its triangle, the joint in its first piece's.
        let (seen_from, joint_seen_from) =
            (a_triangle_of(mesh, within), a_triangle_of(mesh, p.within));
        let (Some(sa), Some(sb), Some(sj)) = (
            measure(a, seen_from),
            measure(b, seen_from),
            measure(joint, joint_seen_from),
        ) else {
            continue;
        };
        let already = [a, joint, b]
            .iter()
            .filter_map(|p| spent.get(&place_key(p)))
            .fold(0.0f64, |m, &d| m.max(d));
        let distance = already + segment_distance(&sa, &sb, &sj);
        if distance <= budget {
            gone[i] = true;
            gone[k] = true;
            farthest = farthest.max(distance);
            for end in [a, b] {
                let at = spent.entry(place_key(&end)).or_insert(0.0);
                *at = at.max(distance);
            }
            straight.push(Piece {
                from: a,
                to: b,
                within,
            });
        }
    }
    if straight.is_empty() {
        return None;
    }
    let mut index = 0;
    pieces.retain(|_| {
        index += 1;
        !gone[index - 1]
    });
    pieces.extend(straight);
    Some(farthest)
}

/// Join the crack's tips that lie in one triangle within `pixels` of each other on the
/// screen: where a chords' corner ray grazes the surface (a triangle seen nearly edge on)
/// the two chords' clips of it, one point in exact arithmetic, can stand apart by more
/// than the barycentric joint merge, and the crack would keep a gap there between two
/// tips. A tip moves onto the nearest other one that lies where its piece runs (or that
/// one onto it), in the order of their keys. Returns, for each place a tip moved onto,
/// how far it moved, in pixels: a bound on how much farther from the chords the crack
/// runs there.
pub(crate) fn join_tips_beside_each_other(
    mesh: &Mesh,
    x: &[Point3<f64>],
    pieces: &mut Vec<Piece>,
    pixels: f64,
    to_pixels: &dyn Fn(&Point3<f64>) -> Option<Point2<f64>>,
) -> Spent {
    // Each end's place, how many pieces end there, and what the first runs through (a
    // tip's only piece).
    let mut ends: FxHashMap<PlaceKey, (Place, usize, Within)> = FxHashMap::default();
    for piece in pieces.iter() {
        for end in [piece.from, piece.to] {
            let entry = ends
                .entry(place_key(&end))
                .or_insert((end, 0, piece.within));
            entry.1 += 1;
        }
    }
    let mut tips: Vec<(PlaceKey, Place, Within)> = ends
        .into_iter()
        .filter(|(_, (end, n, _))| *n == 1 && !matches!(end, Place::Vertex(_)))
        .map(|(key, (end, _, within))| (key, end, within))
        .collect();
    tips.sort_unstable_by_key(|t| t.0);
    let screen = |place: Place| to_pixels(&position_in(mesh, x, place));
    let mut becomes: FxHashMap<PlaceKey, Place> = FxHashMap::default();
    let mut spent = Spent::default();
    for (i, &(key, tip, within)) in tips.iter().enumerate() {
        if becomes.contains_key(&key) {
            continue;
        }
        let Some(at) = screen(tip) else {
            continue;
        };
        // The tip that moves must land where its piece runs: in its triangle, or on its
        // edge.
        let nearest = tips[i + 1..]
            .iter()
            .filter(|(other, _, _)| !becomes.contains_key(other))
            .filter_map(|&(other_key, other, other_within)| {
                let d = (screen(other)? - at).norm();
                let joined = if lies_in(mesh, other, within) {
                    Some((key, other))
                } else if lies_in(mesh, tip, other_within) {
                    Some((other_key, tip))
                } else {
                    None
                };
                joined.filter(|_| d <= pixels).map(|j| (j, other_key, d))
            })
            .min_by(|a, b| a.2.total_cmp(&b.2));
        if let Some(((moved, onto), other_key, d)) = nearest {
            becomes.insert(moved, onto);
            // Neither joins a third.
            becomes.insert(if moved == key { other_key } else { key }, onto);
            let at = spent.entry(place_key(&onto)).or_insert(0.0);
            *at = at.max(d);
        }
    }
    if becomes.is_empty() {
        return spent;
    }
    for piece in pieces.iter_mut() {
        for end in [&mut piece.from, &mut piece.to] {
            if let Some(&to) = becomes.get(&place_key(end)) {
                *end = to;
            }
        }
    }
    pieces.retain(|p| p.from != p.to);
    spent
}

/// A triangle a piece running through `within` lies in: its own, or its edge's first.
fn a_triangle_of(mesh: &Mesh, within: Within) -> TriangleId {
    match within {
        Within::Triangle(t) => t,
        Within::Edge(e) => mesh.edge_row(e).triangles().0,
    }
}

/// Whether `place` lies where a piece running through `within` may end.
fn lies_in(mesh: &Mesh, place: Place, within: Within) -> bool {
    match within {
        Within::Triangle(t) => bary_in(mesh, t, place).is_some(),
        Within::Edge(e) => match place {
            Place::Vertex(v) => mesh.edge_row(e).vertices.contains(&v),
            Place::Edge { edge, .. } => edge == e,
            Place::Inside { .. } => false,
        },
    }
}

/// What a straight piece from `a` to `b` would run through: the edge both lie on (never
/// a border edge, along which the crack would open nothing where the two pieces cut off
/// what lies between them and the border), or a triangle of the two pieces' that holds
/// both; `None` when there is neither.
fn straight_between(mesh: &Mesh, a: Place, b: Place, pieces: [Within; 2]) -> Option<Within> {
    if let Some(edge) = shared_edge(mesh, a, b) {
        return (mesh.edge_row(edge).triangles().1.is_some()).then_some(Within::Edge(edge));
    }
    let mut triangles: Vec<TriangleId> = Vec::with_capacity(4);
    for within in pieces {
        match within {
            Within::Triangle(t) => triangles.push(t),
            Within::Edge(e) => {
                let (s, t) = mesh.edge_row(e).triangles();
                triangles.extend(std::iter::once(s).chain(t));
            }
        }
    }
    triangles.sort_unstable();
    triangles
        .into_iter()
        .find(|&t| bary_in(mesh, t, a).is_some() && bary_in(mesh, t, b).is_some())
        .map(Within::Triangle)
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

    /// Where a place in positions `x` lies on the screen, in pixels.
    fn on_screen<'a>(
        mesh: &'a Mesh,
        x: &'a [Point3<f64>],
    ) -> impl Fn(Place, TriangleId) -> Option<Point2<f64>> + 'a {
        move |place, _| to_pixels(&position_in(mesh, x, place))
    }

    /// [`straighten_past_points`] within a tenth of a pixel, nothing spent yet.
    fn straighten(mesh: &Mesh, x: &[Point3<f64>], pieces: &mut Vec<Piece>) -> f64 {
        straighten_past_points(mesh, pieces, 0.1, Spent::default(), &on_screen(mesh, x))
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
        let moved = straighten(&mesh, &x, &mut pieces);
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
        straighten(&mesh, &x, &mut pieces);
        assert_eq!(pieces.len(), 1);
        assert_eq!((pieces[0].from, pieces[0].to), (a, b));
        assert_eq!(pieces[0].within, Within::Triangle(TriangleId(0)));
    }

    #[test]
    fn a_crossing_a_hair_from_the_vertex_the_crack_goes_on_to_is_taken_off() {
        let (mesh, x) = square();
        let diagonal = mesh.edge_between(VertexId(0), VertexId(2)).unwrap();
        let bottom = mesh.edge_between(VertexId(0), VertexId(1)).unwrap();
        // From the middle of the bottom edge across the lower triangle to the diagonal a
        // hair before corner 2, then along the diagonal to it: the crack runs straight
        // from the bottom edge to corner 2 instead, inside the lower triangle.
        let a = Place::Edge {
            edge: bottom,
            s: 0.5,
        };
        let near_two = Place::Edge {
            edge: diagonal,
            s: if mesh.edge_row(diagonal).vertices[0] == VertexId(0) {
                1.0 - 1e-5
            } else {
                1e-5
            },
        };
        let corner = Place::Vertex(VertexId(2));
        let mut pieces = vec![
            Piece {
                from: a,
                to: near_two,
                within: Within::Triangle(TriangleId(0)),
            },
            Piece {
                from: near_two,
                to: corner,
                within: Within::Edge(diagonal),
            },
        ];
        straighten(&mesh, &x, &mut pieces);
        assert_eq!(
            pieces,
            vec![Piece {
                from: a,
                to: corner,
                within: Within::Triangle(TriangleId(0)),
            }]
        );
    }

    #[test]
    fn two_tips_a_hair_apart_in_one_triangle_are_joined_and_tips_far_apart_stay() {
        let (mesh, x) = square();
        let (a, b) = (Place::Vertex(VertexId(0)), Place::Vertex(VertexId(2)));
        let first = inside_lower(&mesh, 0.6, 0.3);
        let second = inside_lower(&mesh, 0.6 + 1e-4, 0.3);
        let piece = |from, to| Piece {
            from,
            to,
            within: Within::Triangle(TriangleId(0)),
        };
        // A gap of 1e-4 (0.01 pixels) between the two chords' ends.
        let mut pieces = vec![piece(a, first), piece(second, b)];
        let joined = join_tips_beside_each_other(&mesh, &x, &mut pieces, 0.1, &to_pixels);
        let joined: Vec<f64> = joined.into_values().collect();
        assert!(
            joined.len() == 1 && (joined[0] - 1e-2).abs() < 1e-9,
            "joined {joined:?}"
        );
        assert_eq!(pieces[0].to, pieces[1].from, "one point");
        // A gap of 0.1 (10 pixels) is a gap.
        let far = inside_lower(&mesh, 0.7, 0.3);
        let mut pieces = vec![piece(a, first), piece(far, b)];
        let before = pieces.clone();
        assert!(join_tips_beside_each_other(&mesh, &x, &mut pieces, 0.1, &to_pixels).is_empty());
        assert_eq!(pieces, before);
    }

    #[test]
    fn a_real_bend_and_a_joint_beside_the_border_stay() {
        let (mesh, x) = square();
        let (a, b) = (Place::Vertex(VertexId(0)), Place::Vertex(VertexId(2)));
        let mut bend = bent(a, inside_lower(&mesh, 0.7, 0.2), b);
        let before = bend.clone();
        assert_eq!(straighten(&mesh, &x, &mut bend), 0.0);
        assert_eq!(bend, before);
        // Along the bottom edge, a border: the bend cuts off what lies below it.
        let (a, b) = (Place::Vertex(VertexId(0)), Place::Vertex(VertexId(1)));
        let mut grazing = bent(a, inside_lower(&mesh, 0.5, 1e-4), b);
        let before = grazing.clone();
        straighten(&mesh, &x, &mut grazing);
        assert_eq!(grazing, before);
    }
}
