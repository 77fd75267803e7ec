//! Node snapping (beyond the thesis): a crossing within a small fraction of an edge's
//! length from one of its ends would make a sliver that no bisection can repair. Instead
//! the vertex at that end is moved onto the path (within its star, which keeps its area),
//! so the path passes through it and the crack stays exact.
//!
//! A path's end inside a triangle (a tip), or a polyline corner, a small fraction of an
//! edge from one of the triangle's corners is the same trouble in another place: it
//! becomes a crack vertex a hair from a mesh vertex (the kirigami's slits ending 0.4% of
//! an edge short of a grid line made caps of 0.15 degrees). That mesh vertex moves onto
//! the path's vertex, so the crack ends or turns at a mesh vertex. These snap first: a
//! vertex near a path's vertex is better on it than on the crossing beside it (a vertex
//! snapped onto the flower's crossing a twentieth of an edge from its closing corner made
//! an aspect ratio of 14).
//!
//! A snap is refused when it harms the moved vertex's star, and when it brings one of
//! the star's edges close to a point where paths cross (a branch point of the crack): the
//! other branch would cross that edge a hair from the branch point.

use nalgebra::{Point2, Point3};

use super::broad_phase::BroadPhase;
use super::places::{Events, ON_EDGE, PathPoint, Place};
use crate::curve::CutPath;
use crate::mesh::{Mesh, VertexId};

/// A vertex moved by snapping, with where it was and where it went: barycentric
/// coordinates over a triangle of its star before the move.
#[derive(Clone, Debug)]
pub(super) struct Snapped {
    pub vertex: VertexId,
    pub position: Point3<f64>,
    /// Its texture coordinates before the move, a corner each (see
    /// [`Mesh::vertex_texture`]).
    pub uv: Option<crate::mesh::VertexTexture>,
    pub corners: [VertexId; 3],
    pub bary: [f64; 3],
    /// Its lift off the corners' triangle (`crate::mesh::MovedVertex::normal_offset`).
    pub normal_offset: f64,
    /// Where on a path the vertex went, when it went to a point strictly inside one of
    /// its segments: (path, segment, parameter on the segment). The re-test of its edges
    /// knows that crossing beforehand.
    pub on_path: Option<PathPoint>,
}

/// The point of the path's segment holding `g` closest to `v`, by Newton's method on the
/// squared distance from `g`, with the segment and its parameter there.
fn closest_on_path(path: &CutPath, g: f64, v: Point2<f64>) -> (Point2<f64>, usize, f64) {
    let seg = path.segment_at(g);
    let s = &path.segments()[seg];
    let mut t = (g - seg as f64).clamp(0.0, 1.0);
    let derivatives = s.derivatives_fn();
    for _ in 0..8 {
        let (p, d1, d2) = derivatives(t);
        let r = p - v;
        let h1 = r.dot(&d1);
        let h2 = d1.dot(&d1) + r.dot(&d2);
        if !(h2 > 0.0) {
            break;
        }
        let next = (t - h1 / h2).clamp(0.0, 1.0);
        // A fixed point stays one: the remaining rounds would change nothing.
        if next == t {
            break;
        }
        t = next;
    }
    (s.point(t), seg, t)
}

/// How close, relative to an edge's length, a moved vertex's edge may pass a branch point
/// of the crack (where paths cross): closer, and the paths cross that edge a hair from
/// the branch point, two fixed crack vertices no refinement separates (a snap beside the
/// self-intersecting cubic's loop made an aspect ratio of 30, one beside two crossing
/// cuts, with a larger snap fraction, 190).
const BRANCH_CLEARANCE: f64 = 0.1;

pub(super) fn snap(
    mesh: &mut Mesh,
    grid: &mut BroadPhase,
    paths: &[CutPath],
    events: &Events,
    fraction: f64,
    branch_points: &[Point2<f64>],
    fixed: &[VertexId],
) -> Vec<Snapped> {
    let mut moved: Vec<Snapped> = Vec::new();
    let guard = Guard {
        branch_points,
        fixed,
    };
    snap_path_vertices(mesh, grid, paths, fraction, &guard, &mut moved);
    for (j, evs) in events.iter().enumerate() {
        for ev in evs {
            let Place::Edge { edge, s } = ev.place else {
                continue;
            };
            let [a, b] = mesh.edge_row(edge).vertices;
            let near = if s < fraction {
                a
            } else if s > 1.0 - fraction {
                b
            } else {
                continue;
            };
            if moved.iter().any(|m| m.vertex == near) {
                continue;
            }
            // A vertex of the sheet's outline may only slide along it: onto the point
            // where the path crosses the outline, when the crossed edge is part of the
            // outline (the point on the edge at the crossing's parameter: the path's own
            // point may lie a rounding error off the edge's line). The parameter was
            // found on the edge as it was: when the other end has slid since, the point
            // is taken between the ends as they were (both slid along the same line), or
            // the vertex would land off the crossing by the other end's slide.
            let (target, on_path) = if mesh.is_on_outline(near) {
                if mesh.edge_row(edge).triangles().1.is_some() {
                    continue;
                }
                let (pa, pb) = (
                    position_before(mesh, &moved, a),
                    position_before(mesh, &moved, b),
                );
                (pa + (pb - pa) * s, None)
            } else {
                let (point, seg, t) = closest_on_path(&paths[j], ev.g, mesh.pos(near).xy());
                (point, Some((j, seg, t)))
            };
            move_if_harmless(mesh, grid, near, target, on_path, &guard, &mut moved);
        }
    }
    moved
}

/// Where `v` was before snapping moved it (where it is, when it has not moved).
fn position_before(mesh: &Mesh, moved: &[Snapped], v: VertexId) -> Point2<f64> {
    moved
        .iter()
        .find(|m| m.vertex == v)
        .map_or_else(|| mesh.pos(v).xy(), |m| m.position.xy())
}

/// The points of a path that become crack vertices wherever they fall: an open path's
/// ends, and the corners of its polyline pieces (joints next to a straight segment).
fn path_vertices(path: &CutPath) -> Vec<Point2<f64>> {
    let segments = path.segments();
    let n = segments.len();
    let mut points = Vec::new();
    if !path.is_closed() {
        points.push(path.start());
        points.push(path.end());
    }
    let first = usize::from(!path.is_closed());
    for k in first..n {
        let before = &segments[(k + n - 1) % n];
        if before.degree() == 1 || segments[k].degree() == 1 {
            points.push(segments[k].start());
        }
    }
    points
}

/// Move the mesh vertex nearest each path vertex (an end or a polyline corner) inside a
/// triangle onto it, when that corner of the triangle lies within `fraction` of the
/// shorter of its two edges there and inside the sheet (an outline or crack vertex keeps
/// its place).
fn snap_path_vertices(
    mesh: &mut Mesh,
    grid: &mut BroadPhase,
    paths: &[CutPath],
    fraction: f64,
    guard: &Guard,
    moved: &mut Vec<Snapped>,
) {
    for point in paths.iter().flat_map(path_vertices) {
        let Some((triangle, bary)) = super::locate::locate_point(mesh, grid, point) else {
            continue;
        };
        if bary.iter().any(|&b| b <= 0.0) {
            continue;
        }
        let corners = mesh.tri(triangle).vertices;
        let c = corners.map(|v| mesh.pos(v).xy());
        let nearest = (0..3)
            .map(|k| {
                let local = (c[(k + 1) % 3] - c[k])
                    .norm()
                    .min((c[(k + 2) % 3] - c[k]).norm());
                ((c[k] - point).norm() / local, k)
            })
            .min_by(|x, y| x.0.total_cmp(&y.0));
        let Some((relative, k)) = nearest else {
            continue;
        };
        let v = corners[k];
        if !(relative < fraction) || mesh.is_on_outline(v) || moved.iter().any(|m| m.vertex == v) {
            continue;
        }
        move_if_harmless(mesh, grid, v, point, None, guard, moved);
    }
}

/// What a snap must respect besides its star's angles.
struct Guard<'a> {
    /// Where the paths cross (the crack's branch points).
    branch_points: &'a [Point2<f64>],
    /// Vertices the caller keeps in place (sorted).
    fixed: &'a [VertexId],
}

impl Guard<'_> {
    /// Whether the move keeps the edges from `v` to its neighbours clear of the branch
    /// points: no edge may end up closer to one than [`BRANCH_CLEARANCE`] of its length
    /// and closer than it was (an edge that already passed that close is the mesh's,
    /// not the snap's), unless the branch point is `target` itself (then the crack
    /// branches at the vertex, which is what snapping is for).
    fn clears_branch_points(&self, mesh: &Mesh, v: VertexId, target: Point2<f64>) -> bool {
        if self.branch_points.is_empty() {
            return true;
        }
        let from = mesh.pos(v).xy();
        mesh.triangles_around(v)
            .iter()
            .flat_map(|&t| mesh.tri(t).vertices)
            .filter(|&w| w != v)
            .all(|w| {
                let end = mesh.pos(w).xy();
                let length = (end - target).norm();
                self.branch_points.iter().all(|x| {
                    let after = crate::geometry::segment_distance(&target, &end, x);
                    *x == target
                        || after >= BRANCH_CLEARANCE * length
                        || after >= crate::geometry::segment_distance(&from, &end, x)
                })
            })
    }
}

/// Move `v` to `target` and record where it was, unless the move harms its star: the
/// star's smallest angle may fall to half of what it was (of 20 degrees at most), no
/// further, and its edges keep clear of the crack's branch points. An angle, not the
/// aspect ratio: three collinear points have a finite aspect ratio. The mesh refuses
/// moves that would fold the star (or move a crack vertex).
fn move_if_harmless(
    mesh: &mut Mesh,
    grid: &mut BroadPhase,
    v: VertexId,
    target: Point2<f64>,
    on_path: Option<PathPoint>,
    guard: &Guard,
    moved: &mut Vec<Snapped>,
) {
    if guard.fixed.binary_search(&v).is_ok() {
        return;
    }
    let (before, after) = star_min_angle(mesh, v, target);
    if after < 0.5 * before.min(20.0) || !guard.clears_branch_points(mesh, v, target) {
        return;
    }
    let Some((corners, bary)) = locate_in_star(mesh, v, target) else {
        return;
    };
    let was = Snapped {
        vertex: v,
        position: mesh.pos(v),
        uv: mesh.vertex_texture(v),
        corners,
        bary,
        normal_offset: 0.0,
        on_path,
    };
    if mesh.move_vertex_within_star(v, target).is_ok() {
        // Later snaps locate points through the grid: it follows each move.
        grid.follow_move(mesh, v, was.position.xy());
        moved.push(was);
    }
}

/// The triangle of `v`'s star holding `target` (the one it lies deepest inside) and the
/// target's barycentric coordinates over its corners.
fn locate_in_star(
    mesh: &Mesh,
    v: VertexId,
    target: Point2<f64>,
) -> Option<([VertexId; 3], [f64; 3])> {
    mesh.triangles_around(v)
        .iter()
        .map(|&t| {
            let corners = mesh.tri(t).vertices;
            let c = corners.map(|w| mesh.pos(w).xy());
            (corners, crate::geometry::barycentric(&c, &target))
        })
        .filter(|(_, b)| b.iter().all(|x| x.is_finite()))
        .max_by(|x, y| min3(&x.1).total_cmp(&min3(&y.1)))
        .filter(|(_, b)| min3(b) >= -ON_EDGE)
}

fn min3(b: &[f64; 3]) -> f64 {
    b[0].min(b[1]).min(b[2])
}

/// The smallest angle (degrees) of `v`'s star now, and with `v` moved to `to`.
fn star_min_angle(mesh: &Mesh, v: VertexId, to: Point2<f64>) -> (f64, f64) {
    // The angle opposite the shortest edge is the smallest (the law of sines), at most
    // 60 degrees, as (sine side, cosine side) with the cosine side never negative.
    let min_angle = |c: [Point2<f64>; 3]| {
        let opposite = |i: usize| (c[(i + 2) % 3] - c[(i + 1) % 3]).norm_squared();
        let i = (0..3)
            .min_by(|&a, &b| opposite(a).total_cmp(&opposite(b)))
            .unwrap_or(0);
        let (u, w) = (c[(i + 1) % 3] - c[i], c[(i + 2) % 3] - c[i]);
        let (sine, cosine) = ((u.x * w.y - u.y * w.x).abs(), u.dot(&w));
        // Two or three corners in one place: an empty angle.
        if sine == 0.0 && cosine == 0.0 {
            (0.0, 1.0)
        } else {
            (sine, cosine)
        }
    };
    // Compared by their tangents: one arc tangent per star, not one per triangle (they
    // were a sixth of the snapping's time).
    let narrower = |a: (f64, f64), b: Option<(f64, f64)>| match b {
        Some(b) if !(a.0 / a.1 < b.0 / b.1) => Some(b),
        _ => Some(a),
    };
    let (mut now_worst, mut moved_worst) = (None, None);
    for &t in mesh.triangles_around(v) {
        let now = mesh.tri(t).vertices.map(|w| mesh.pos(w).xy());
        let moved = mesh
            .tri(t)
            .vertices
            .map(|w| if w == v { to } else { mesh.pos(w).xy() });
        now_worst = narrower(min_angle(now), now_worst);
        moved_worst = narrower(min_angle(moved), moved_worst);
    }
    let degrees = |angle: Option<(f64, f64)>| {
        angle.map_or(180.0, |(sine, cosine): (f64, f64)| {
            sine.atan2(cosine).to_degrees()
        })
    };
    (degrees(now_worst), degrees(moved_worst))
}

/// Undo snaps, last first, the grid following.
pub(super) fn unsnap(mesh: &mut Mesh, grid: &mut BroadPhase, moved: &[Snapped]) {
    for m in moved.iter().rev() {
        let from = mesh.pos(m.vertex).xy();
        mesh.restore_vertex_texture(m.vertex, m.position, m.uv.as_ref());
        grid.follow_move(mesh, m.vertex, from);
    }
}
