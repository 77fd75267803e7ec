//! Node snapping (beyond the thesis): a crossing within a small fraction of an edge's
//! length from one of its ends would make a sliver that no bisection can repair. Instead
//! the vertex at that end is moved onto the path (within its star, which keeps its area),
//! so the path passes through it and the crack stays exact.
//!
//! A path's end inside a triangle (a tip) a small fraction of an edge from one of its
//! corners is the same trouble in another place: the triangles fanning from the tip
//! then have a corner a hair from the tip (the kirigami's slits ending 0.4% of an edge
//! short of a grid line made caps of 0.15 degrees). That corner moves onto the tip, so the
//! crack ends at a vertex. Tips snap first: a corner near a tip is better on the tip than
//! on the crossing beside it.

use nalgebra::{Point2, Point3};

use super::locate::{Events, Place};
use crate::curve::CutPath;
use crate::mesh::{Mesh, VertexId};

/// A vertex moved by snapping, with where it was and where it went: barycentric
/// coordinates over a triangle of its star before the move.
#[derive(Copy, Clone, Debug)]
pub(super) struct Snapped {
    pub vertex: VertexId,
    pub position: Point3<f64>,
    pub uv: Option<Point2<f64>>,
    pub corners: [VertexId; 3],
    pub bary: [f64; 3],
}

/// The point of the path's segment holding `g` closest to `v`, by Newton's method on the
/// squared distance from `g`.
fn closest_on_path(path: &CutPath, g: f64, v: Point2<f64>) -> Point2<f64> {
    let n = path.segments().len();
    let seg = (g.floor() as usize).min(n - 1);
    let s = &path.segments()[seg];
    let mut t = (g - seg as f64).clamp(0.0, 1.0);
    for _ in 0..8 {
        let (p, d1, d2) = s.derivatives(t);
        let r = p - v;
        let h1 = r.dot(&d1);
        let h2 = d1.dot(&d1) + r.dot(&d2);
        if !(h2 > 0.0) {
            break;
        }
        t = (t - h1 / h2).clamp(0.0, 1.0);
    }
    s.point(t)
}

pub(super) fn snap(
    mesh: &mut Mesh,
    paths: &[CutPath],
    events: &Events,
    fraction: f64,
) -> Vec<Snapped> {
    let mut moved: Vec<Snapped> = Vec::new();
    snap_tips(mesh, paths, events, fraction, &mut moved);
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
            // point may lie a rounding error off the edge's line).
            let target = if mesh.is_on_outline(near) {
                if mesh.edge_row(edge).triangles().1.is_some() {
                    continue;
                }
                let (pa, pb) = (mesh.pos(a).xy(), mesh.pos(b).xy());
                pa + (pb - pa) * s
            } else {
                closest_on_path(&paths[j], ev.g, mesh.pos(near).xy())
            };
            move_if_harmless(mesh, near, target, &mut moved);
        }
    }
    moved
}

/// Move the corner nearest each open path's end inside a triangle onto that end, when
/// it lies within `fraction` of the shorter of the triangle's two edges at that corner
/// and inside the sheet (an outline or crack vertex keeps its place).
fn snap_tips(
    mesh: &mut Mesh,
    paths: &[CutPath],
    events: &Events,
    fraction: f64,
    moved: &mut Vec<Snapped>,
) {
    for (path, evs) in paths.iter().zip(events) {
        if path.is_closed() {
            continue;
        }
        let last_g = path.segments().len() as f64;
        let ends = [evs.first(), evs.last()];
        for ev in ends.into_iter().flatten() {
            let Place::Inside { triangle, .. } = ev.place else {
                continue;
            };
            if ev.g != 0.0 && ev.g != last_g {
                continue;
            }
            let corners = mesh.tri(triangle).vertices;
            let c = corners.map(|v| mesh.pos(v).xy());
            let nearest = (0..3)
                .map(|k| {
                    let local = (c[(k + 1) % 3] - c[k])
                        .norm()
                        .min((c[(k + 2) % 3] - c[k]).norm());
                    ((c[k] - ev.point).norm() / local, k)
                })
                .min_by(|x, y| x.0.total_cmp(&y.0));
            let Some((relative, k)) = nearest else {
                continue;
            };
            let v = corners[k];
            if !(relative < fraction)
                || mesh.is_on_outline(v)
                || moved.iter().any(|m| m.vertex == v)
            {
                continue;
            }
            move_if_harmless(mesh, v, ev.point, moved);
        }
    }
}

/// Move `v` to `target` and record where it was, unless the move harms its star: the
/// star's smallest angle may fall to half of what it was (of 20 degrees at most), no
/// further. An angle, not the aspect ratio: three collinear points have a finite aspect
/// ratio. The mesh refuses moves that would fold the star (or move a crack vertex).
fn move_if_harmless(mesh: &mut Mesh, v: VertexId, target: Point2<f64>, moved: &mut Vec<Snapped>) {
    let (before, after) = star_min_angle(mesh, v, target);
    if after < 0.5 * before.min(20.0) {
        return;
    }
    let Some((corners, bary)) = locate_in_star(mesh, v, target) else {
        return;
    };
    let was = Snapped {
        vertex: v,
        position: mesh.pos(v),
        uv: mesh.uvs().map(|u| u[v.index()]),
        corners,
        bary,
    };
    if mesh.move_vertex_within_star(v, target).is_ok() {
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
            (corners, super::locate::barycentric(&c, &target))
        })
        .filter(|(_, b)| b.iter().all(|x| x.is_finite()))
        .max_by(|x, y| min3(&x.1).total_cmp(&min3(&y.1)))
        .filter(|(_, b)| min3(b) >= -1e-9)
}

fn min3(b: &[f64; 3]) -> f64 {
    b[0].min(b[1]).min(b[2])
}

/// The smallest angle (degrees) of `v`'s star now, and with `v` moved to `to`.
fn star_min_angle(mesh: &Mesh, v: VertexId, to: Point2<f64>) -> (f64, f64) {
    let min_angle = |c: [Point2<f64>; 3]| {
        (0..3)
            .map(|i| {
                let (u, w) = (c[(i + 1) % 3] - c[i], c[(i + 2) % 3] - c[i]);
                (u.x * w.y - u.y * w.x).abs().atan2(u.dot(&w)).to_degrees()
            })
            .fold(180.0f64, f64::min)
    };
    let mut worst = (180.0f64, 180.0f64);
    for &t in mesh.triangles_around(v) {
        let now = mesh.tri(t).vertices.map(|w| mesh.pos(w).xy());
        let moved = mesh
            .tri(t)
            .vertices
            .map(|w| if w == v { to } else { mesh.pos(w).xy() });
        worst = (worst.0.min(min_angle(now)), worst.1.min(min_angle(moved)));
    }
    worst
}

/// Undo snaps, last first.
pub(super) fn unsnap(mesh: &mut Mesh, moved: &[Snapped]) {
    for m in moved.iter().rev() {
        mesh.restore_vertex(m.vertex, m.position, m.uv);
    }
}
