//! A path in texture space (docs/method.md §1): each triangle's texture coordinates map it
//! linearly onto its rest shape, so a crossing of the path with a triangle's edge in UV
//! space is found exactly as in material space (the path's crossings with a straight
//! edge) and its edge parameter is the rest shape's too. Between two consecutive meetings
//! with a triangle's boundary the path runs inside that triangle: its stretch there is
//! cut as chords within the chordal tolerance of it, their corners inside the triangle
//! by their barycentric coordinates. Each side of a UV seam crosses its own coordinates,
//! so a path that leaves a chart stops at the seam.

use nalgebra::Point2;

use super::places::{NEAR_EDGE_POINT, Place, boundary_place};
use super::surface::{Piece, Within};
use crate::curve::{CrossingKind, CutPath};
use crate::geometry::barycentric;
use crate::mesh::{Mesh, TriangleId};

/// A stretch whose middle lies this far outside a triangle (in its barycentric
/// coordinates) does not run through it.
const INSIDE_SLACK: f64 = 1e-12;

/// Samples per chord when measuring how far the crack strays from the path.
const DEVIATION_SAMPLES: usize = 8;

/// The texture coordinate of `place` seen in triangle `t`, which holds it (a vertex or an
/// edge of `t`, or a point inside it); `None` when `t` does not, or without texture
/// coordinates.
pub(super) fn place_uv(mesh: &Mesh, place: Place, t: TriangleId) -> Option<Point2<f64>> {
    match place {
        Place::Vertex(v) => mesh.uv_at(t, v),
        Place::Edge { edge, s } => {
            let [a, b] = mesh.edge_row(edge).vertices;
            let (ua, ub) = (mesh.uv_at(t, a)?, mesh.uv_at(t, b)?);
            Some(ua + (ub - ua) * s)
        }
        Place::Inside { triangle, bary } => (triangle == t)
            .then(|| mesh.uv_interpolated(t, &bary))
            .flatten(),
    }
}

/// The parameter along `edge` (in its own order) of texture point `q` on it, from the
/// edge's own texture coordinates: the same bits from either triangle of one chart.
/// Taken from each triangle's barycentric coordinates instead, a path ending on an inner
/// edge ended at two points an ulp apart there, which no triangulation resolves (a
/// texture-space slit along a ring of a tube, from inside one of its edges, was refused).
fn edge_parameter(
    mesh: &Mesh,
    t: TriangleId,
    edge: crate::mesh::EdgeId,
    q: &Point2<f64>,
) -> Option<f64> {
    let [v0, v1] = mesh.edge_row(edge).vertices;
    let (a, b) = (mesh.uv_at(t, v0)?, mesh.uv_at(t, v1)?);
    let d = b - a;
    let s = (q - a).dot(&d) / d.norm_squared();
    (s > 0.0 && s < 1.0).then_some(s)
}

/// One meeting of the path with a triangle's boundary (or the path's end inside it).
#[derive(Copy, Clone, Debug)]
struct Meeting {
    g: f64,
    place: Place,
}

/// The straight pieces of `path` (in texture space) on `mesh`, chords within `tolerance`
/// (texture units), each with its largest distance from the path, and the largest
/// distance of any chord from the path (one that makes no piece counted: a dip that
/// comes back to where it left).
pub(crate) fn pieces(mesh: &Mesh, path: &CutPath, tolerance: f64) -> (Vec<(Piece, f64)>, f64) {
    let Some(uvs) = mesh.corner_uvs() else {
        return (Vec::new(), 0.0);
    };
    let n = path.segments().len() as f64;
    let bounds = path.bounding_box();
    let mut found = Vec::new();
    let mut deviation = 0.0f64;
    for (i, tri) in mesh.triangles().iter().enumerate() {
        let t = TriangleId::from_index(i);
        let c = uvs[i];
        let (lo, hi) = (c[0].inf(&c[1]).inf(&c[2]), c[0].sup(&c[1]).sup(&c[2]));
        if hi.x < bounds.min.x || lo.x > bounds.max.x || hi.y < bounds.min.y || lo.y > bounds.max.y
        {
            continue;
        }
        if crate::geometry::orient2d(&c[0], &c[1], &c[2]) <= 0.0 {
            // A triangle flat or mirrored in texture space maps no stretch of path.
            continue;
        }
        let mut meetings: Vec<Meeting> = Vec::new();
        for k in 0..3 {
            let e = tri.edges[k];
            let [v0, v1] = mesh.edge_row(e).vertices;
            // In the edge's own order, so the triangle across it (on the same chart)
            // finds the same parameter bit for bit.
            let (Some(a), Some(b)) = (mesh.uv_at(t, v0), mesh.uv_at(t, v1)) else {
                continue;
            };
            for x in path.crossings(&a, &b) {
                // Across the edge, or through one of its ends (which the path may only
                // touch on this edge while crossing the triangle).
                let through_end = x.crossing.at_end.is_some();
                if x.crossing.kind != CrossingKind::Transversal
                    && !(through_end && x.crossing.kind == CrossingKind::Touch)
                {
                    continue;
                }
                let place = match x.crossing.at_end {
                    Some(0) => Place::Vertex(v0),
                    Some(_) => Place::Vertex(v1),
                    None => Place::Edge {
                        edge: e,
                        s: x.crossing.s,
                    },
                };
                meetings.push(Meeting {
                    g: x.at.segment as f64 + x.at.t,
                    place,
                });
            }
        }
        if !path.is_closed() {
            for (g, q) in [(0.0, path.start()), (n, path.end())] {
                let bary = barycentric(&c, &q);
                if bary.iter().all(|&b| b >= 0.0) {
                    let place = match boundary_place(mesh, t, &bary) {
                        Some(Place::Edge { edge, s }) => Place::Edge {
                            edge,
                            s: edge_parameter(mesh, t, edge, &q).unwrap_or(s),
                        },
                        Some(place) => place,
                        None => Place::Inside { triangle: t, bary },
                    };
                    meetings.push(Meeting { g, place });
                }
            }
        }
        if meetings.is_empty() {
            if path.is_closed() {
                // A loop wholly inside this triangle.
                let q = path.start();
                let bary = barycentric(&c, &q);
                if bary.iter().all(|&b| b > 0.0) {
                    let start = Meeting {
                        g: 0.0,
                        place: Place::Inside { triangle: t, bary },
                    };
                    let end = Meeting { g: n, ..start };
                    deviation = deviation.max(stretch(
                        mesh, t, &c, path, start, end, tolerance, &mut found,
                    ));
                }
            }
            continue;
        }
        meetings.sort_by(|x, y| x.g.total_cmp(&y.g));
        merge_dips(mesh, t, path, &mut meetings);
        let count = meetings.len();
        let pairs = if path.is_closed() { count } else { count - 1 };
        for k in 0..pairs {
            let from = meetings[k];
            let mut to = meetings[(k + 1) % count];
            if k + 1 == count {
                to.g += n; // the closing stretch of a loop wraps past its start
            }
            if to.g <= from.g {
                continue;
            }
            let middle = path.point_at(0.5 * (from.g + to.g));
            if barycentric(&c, &middle).iter().any(|&b| b < -INSIDE_SLACK) {
                continue;
            }
            deviation = deviation.max(stretch(mesh, t, &c, path, from, to, tolerance, &mut found));
        }
    }
    (found, deviation)
}

/// Two crossings of one edge this near each other (a fraction of the edge) around a
/// stretch of path that strays no further from the edge than [`NEAR_EDGE_POINT`] of it
/// are one point: the path dips a hair across the edge and back (touching it, to
/// rounding), and two crack vertices that close would leave a sliver between them.
const DIP_OF_EDGE: f64 = 1e-3;

/// Merge each dip of the path across an edge of triangle `t` into one point (the first
/// crossing's), so the path only touches the edge there: consecutive meetings (in path
/// order) on one edge within [`DIP_OF_EDGE`] of each other whose stretch between stays
/// within [`NEAR_EDGE_POINT`] of the edge. The triangle across the edge sees the same two
/// crossings, bit for bit, and merges them the same way.
fn merge_dips(mesh: &Mesh, t: TriangleId, path: &CutPath, meetings: &mut [Meeting]) {
    let count = meetings.len();
    let n = path.segments().len() as f64;
    // A loop's last meeting and its first are consecutive too (a circle starts at its
    // rightmost point, where it may touch an edge).
    let pairs = if path.is_closed() && count > 1 {
        count
    } else {
        count.saturating_sub(1)
    };
    for k in 0..pairs {
        let next = (k + 1) % count;
        let (first, mut second) = (meetings[k], meetings[next]);
        if next == 0 {
            second.g += n;
        }
        let (Place::Edge { edge, s: s0 }, Place::Edge { edge: other, s: s1 }) =
            (first.place, second.place)
        else {
            continue;
        };
        if edge != other || (s1 - s0).abs() > DIP_OF_EDGE {
            continue;
        }
        let [v0, v1] = mesh.edge_row(edge).vertices;
        let (Some(a), Some(b)) = (mesh.uv_at(t, v0), mesh.uv_at(t, v1)) else {
            continue;
        };
        let halfway = 0.5 * (first.g + second.g);
        let middle = path.point_at(if halfway > n { halfway - n } else { halfway });
        let length = (b - a).norm();
        if crate::geometry::segment_distance(&a, &b, &middle) <= NEAR_EDGE_POINT * length {
            meetings[next].place = first.place;
        }
    }
}

/// Cut the stretch of path from `from` to `to` inside triangle `t` (texture corners
/// `c`) as chords within `tolerance`, each with its largest distance from the path;
/// returns the largest of those distances.
#[allow(clippy::too_many_arguments)]
fn stretch(
    mesh: &Mesh,
    t: TriangleId,
    c: &[Point2<f64>; 3],
    path: &CutPath,
    from: Meeting,
    to: Meeting,
    tolerance: f64,
    out: &mut Vec<(Piece, f64)>,
) -> f64 {
    // Split the stretch in halves until each chord stays within the tolerance.
    let mut corners: Vec<(f64, Place)> = vec![(from.g, from.place), (to.g, to.place)];
    let mut k = 0;
    while k + 1 < corners.len() && corners.len() < 4_096 {
        let (g0, g1) = (corners[k].0, corners[k + 1].0);
        let (a, b) = (path.point_at(g0), path.point_at(g1));
        let worst = (1..DEVIATION_SAMPLES)
            .map(|i| {
                let g = g0 + (g1 - g0) * i as f64 / DEVIATION_SAMPLES as f64;
                crate::geometry::segment_distance(&a, &b, &path.point_at(g))
            })
            .fold(0.0, f64::max);
        // A loop inside one triangle needs corners even where its chord is a point.
        let closed_on_itself = from.place == to.place && corners.len() == 2;
        if worst > tolerance || closed_on_itself {
            let gm = 0.5 * (g0 + g1);
            let bary = barycentric(c, &path.point_at(gm));
            if bary.iter().all(|&x| x > super::places::NEAR_EDGE_POINT) {
                corners.insert(k + 1, (gm, Place::Inside { triangle: t, bary }));
                continue;
            }
        }
        k += 1;
    }
    let mut farthest = 0.0f64;
    for w in corners.windows(2) {
        let (g0, g1) = (w[0].0, w[1].0);
        let (a, b) = (path.point_at(g0), path.point_at(g1));
        let worst = (1..DEVIATION_SAMPLES)
            .map(|i| {
                let g = g0 + (g1 - g0) * i as f64 / DEVIATION_SAMPLES as f64;
                crate::geometry::segment_distance(&a, &b, &path.point_at(g))
            })
            .fold(0.0f64, f64::max);
        farthest = farthest.max(worst);
        if w[0].1 != w[1].1 {
            // Both ends on one edge of the triangle: the cut runs along that edge.
            let within = super::surface::shared_edge(mesh, w[0].1, w[1].1)
                .map_or(Within::Triangle(t), Within::Edge);
            let piece = Piece {
                from: w[0].1,
                to: w[1].1,
                within,
            };
            out.push((piece, worst));
        }
    }
    farthest
}
