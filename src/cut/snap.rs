//! Node snapping (beyond the thesis): a crossing within a small fraction of an edge's
//! length from one of its ends would make a sliver that no bisection can repair. Instead
//! the vertex at that end is moved onto the path (within its star, which keeps its area),
//! so the path passes through it and the crack stays exact.

use nalgebra::{Point2, Point3};

use super::locate::{Events, Place};
use crate::curve::CutPath;
use crate::mesh::{Mesh, VertexId};

/// A vertex moved by snapping, with where it was.
#[derive(Copy, Clone, Debug)]
pub(super) struct Snapped {
    pub vertex: VertexId,
    pub position: Point3<f64>,
    pub uv: Option<Point2<f64>>,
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
    for (j, evs) in events.iter().enumerate() {
        for ev in evs {
            let Place::Edge { edge, s } = ev.place else {
                continue;
            };
            let [a, b] = mesh.edge(edge).vertices;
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
            let target = closest_on_path(&paths[j], ev.g, mesh.position(near).xy());
            // Snap only where it helps: the moved star may not get worse than twice its
            // worst aspect ratio (nor worse than 3 on a good mesh).
            let (before, after) = star_aspect(mesh, near, target);
            if after > (2.0 * before).max(3.0) {
                continue;
            }
            let before = Snapped {
                vertex: near,
                position: mesh.position(near),
                uv: mesh.uvs().map(|u| u[near.index()]),
            };
            if mesh.move_vertex_within_star(near, target).is_ok() {
                moved.push(before);
            }
        }
    }
    moved
}

/// The worst aspect ratio of `v`'s star now, and with `v` moved to `to` (material xy).
fn star_aspect(mesh: &Mesh, v: VertexId, to: Point2<f64>) -> (f64, f64) {
    let ar = |c: [Point2<f64>; 3]| {
        let l = [0, 1, 2].map(|i| (c[(i + 1) % 3] - c[i]).norm());
        l[0].max(l[1]).max(l[2]) / l[0].min(l[1]).min(l[2])
    };
    let mut worst = (0.0f64, 0.0f64);
    for &t in mesh.triangles_around(v) {
        let now = mesh.triangle(t).vertices.map(|w| mesh.position(w).xy());
        let moved = mesh
            .triangle(t)
            .vertices
            .map(|w| if w == v { to } else { mesh.position(w).xy() });
        worst = (worst.0.max(ar(now)), worst.1.max(ar(moved)));
    }
    worst
}

/// Undo snaps, last first.
pub(super) fn unsnap(mesh: &mut Mesh, moved: &[Snapped]) {
    for m in moved.iter().rev() {
        mesh.restore_vertex(m.vertex, m.position, m.uv);
    }
}
