//! Smoothing (beyond the thesis): after bisection, each free vertex of the refined region
//! is moved to the centroid of its neighbours when that lowers the worst aspect ratio of
//! its star. Bisection cannot lengthen a short edge nor widen a small angle at a vertex
//! it does not split, so a straight cut crossing grid edges 0.36-0.43 of their length
//! from a vertex leaves pieces of aspect ratio 2.5-3 that d = 3 never touches; moving the
//! grid vertex beside them does (docs/method.md has the measured figures).
//!
//! Only moves that make the star's worst triangle strictly better are kept, so the worst
//! aspect ratio of the region never rises; and only moves that make no triangle newly
//! ill-shaped above the area floor, so every ill-shaped triangle left is one bisection
//! left (below the floor, or blocked by a crack), as the report says. Crack vertices, outline vertices, vertices with
//! seam copies, vertices the caller fixes (a simulation's pins) and vertices of a curved
//! rest surface stay where they are (a flat star in any orientation is smoothed in its
//! plane): the crack stays on its path, the outline, the rest
//! surface and the total area are unchanged.

use nalgebra::{Point2, Point3, Vector2, Vector3};

use super::RefineOptions;
use crate::mesh::MovedVertex;
use crate::mesh::{Mesh, TriangleId, VertexId};

/// A move is kept when it lowers the star's worst aspect ratio by more than this
/// fraction: below it, rounding would decide, and sweeps would shuffle vertices for
/// nothing.
const MIN_GAIN: f64 = 1e-6;

/// A star whose worst aspect ratio is at most this is left alone: the grid's own
/// triangles are 1.41, and moving a vertex whose star is already this good buys nothing
/// the refinement's aims measure (p95 2.5, max 3) while costing a move, a changed star
/// and its incremental update.
const LEAVE_AT_OR_BELOW: f64 = 2.0;

/// What smoothing did.
pub(super) struct Smoothed {
    /// The moves, in the order made.
    pub moved: Vec<MovedVertex>,
    /// The triangles whose rest shape changed (the stars of the moved vertices).
    pub changed: Vec<TriangleId>,
}

/// Sweep `options.smoothing_sweeps` times over the vertices of `region` in id order,
/// moving each free one to its neighbours' centroid where that helps. `fixed` is sorted.
pub(super) fn smooth(
    mesh: &mut Mesh,
    region: &[TriangleId],
    options: &RefineOptions,
    fixed: &[VertexId],
) -> Smoothed {
    let sweeps = options.smoothing_sweeps;
    let mut done = Smoothed {
        moved: Vec::new(),
        changed: Vec::new(),
    };
    if sweeps == 0 {
        return done;
    }
    let mut candidates: Vec<VertexId> = region
        .iter()
        .filter(|t| t.index() < mesh.triangle_count())
        .flat_map(|&t| mesh.tri(t).vertices)
        .filter(|v| fixed.binary_search(v).is_err())
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    let mut link: Vec<VertexId> = Vec::new();
    let (mut now_shapes, mut moved_shapes) = (Vec::new(), Vec::new());
    let worst = |shapes: &[Shape]| shapes.iter().map(|s| s.aspect_ratio).fold(0.0, f64::max);
    // A sweep after the first looks again only at the candidates a move of the last
    // sweep touched (the moved vertices and their neighbours): the others' stars are
    // as they were, and were left for a reason that still holds.
    let mut looking = candidates.clone();
    let mut touched: Vec<VertexId> = Vec::new();
    for _ in 0..sweeps {
        touched.clear();
        for &v in &looking {
            // Most stars are good: the cheap test first, the outline and flatness tests
            // (which read the star's edges and corners) only for the rest.
            if !(worst_squared_ratio(mesh, v) > LEAVE_AT_OR_BELOW * LEAVE_AT_OR_BELOW)
                || mesh.is_on_outline(v)
            {
                continue;
            }
            let Some(chart) = Chart::of(mesh, v) else {
                continue;
            };
            star_shapes(
                mesh,
                v,
                chart.to_plane(mesh.pos(v)),
                &chart,
                &mut now_shapes,
            );
            // A star with a triangle at or below the area floor is left, as refinement
            // leaves such triangles: smoothing among them reshaped the micro-geometry a
            // fuzzed cut had left at the sheet's corner (triangles 1e-4 of an element),
            // and a later cut there left a hanging node.
            if now_shapes
                .iter()
                .any(|s| !(s.area_ratio > options.min_area_ratio))
            {
                continue;
            }
            link.clear();
            link.extend(
                mesh.triangles_around(v)
                    .iter()
                    .flat_map(|&t| mesh.tri(t).vertices)
                    .filter(|&w| w != v),
            );
            link.sort_unstable();
            link.dedup();
            if link.is_empty() {
                continue;
            }
            let sum = link.iter().fold(Vector2::zeros(), |s, &w| {
                s + chart.to_plane(mesh.pos(w)).coords
            });
            let target = Point2::from(sum / link.len() as f64);
            star_shapes(mesh, v, target, &chart, &mut moved_shapes);
            let ill = |s: &Shape| {
                s.aspect_ratio > options.max_aspect_ratio && s.area_ratio > options.min_area_ratio
            };
            let newly_ill = now_shapes
                .iter()
                .zip(&moved_shapes)
                .any(|(a, b)| ill(b) && !ill(a));
            // The edge ratio alone cannot see a cap (three nearly collinear corners with
            // edges 1, 1, 2 have ratio 2 and no area: a random-sequence test made one,
            // with stiffness 1e28): the smallest angle may not shrink either.
            let smallest = |shapes: &[Shape]| {
                shapes
                    .iter()
                    .map(|s| s.min_angle_sine)
                    .fold(f64::INFINITY, f64::min)
            };
            if newly_ill
                || !(worst(&moved_shapes) < worst(&now_shapes) * (1.0 - MIN_GAIN))
                || smallest(&moved_shapes) < smallest(&now_shapes)
            {
                continue;
            }
            // The mesh refuses a crack vertex, a vertex with seam copies and a fold.
            let moved = match chart {
                Chart::Xy { .. } => mesh.move_vertex_in_star(v, target),
                Chart::Plane { .. } => mesh.move_vertex_in_flat_star(v, chart.to_space(target)),
            };
            if let Ok((corners, bary)) = moved {
                done.moved.push(MovedVertex {
                    id: v,
                    corners,
                    bary,
                });
                done.changed.extend_from_slice(mesh.triangles_around(v));
                touched.push(v);
                touched.extend_from_slice(&link);
            }
        }
        if touched.is_empty() {
            break;
        }
        touched.sort_unstable();
        touched.dedup();
        looking.clear();
        looking.extend(
            touched
                .iter()
                .filter(|v| candidates.binary_search(v).is_ok()),
        );
    }
    done.changed.sort_unstable();
    done.changed.dedup();
    done
}

/// The plane coordinates a flat star is smoothed in: the rest (x, y) when the star lies
/// in one plane z = const (the vertex then moves in x and y exactly), or an orthonormal
/// frame of the star's plane (a flat region in any orientation).
#[derive(Copy, Clone)]
enum Chart {
    /// The rest (x, y) of a star in the plane z = `z`.
    Xy { z: f64 },
    /// An orthonormal frame of the star's plane.
    Plane {
        origin: Point3<f64>,
        u: Vector3<f64>,
        w: Vector3<f64>,
    },
}

impl Chart {
    /// The chart of `v`'s star, if the star is flat.
    fn of(mesh: &Mesh, v: VertexId) -> Option<Chart> {
        if flat_star(mesh, v) {
            return Some(Chart::Xy { z: mesh.pos(v).z });
        }
        if !mesh.star_is_flat(v) {
            return None;
        }
        let first = *mesh.triangles_around(v).first()?;
        let c = mesh.tri(first).vertices.map(|w| mesh.pos(w));
        let normal = (c[1] - c[0]).cross(&(c[2] - c[0])).try_normalize(0.0)?;
        let u = (c[1] - c[0]).try_normalize(0.0)?;
        Some(Chart::Plane {
            origin: mesh.pos(v),
            u,
            w: normal.cross(&u),
        })
    }

    fn to_plane(self, p: Point3<f64>) -> Point2<f64> {
        match self {
            Chart::Xy { .. } => p.xy(),
            Chart::Plane { origin, u, w } => {
                let d = p - origin;
                Point2::new(d.dot(&u), d.dot(&w))
            }
        }
    }

    fn to_space(self, q: Point2<f64>) -> Point3<f64> {
        match self {
            Chart::Xy { z } => Point3::new(q.x, q.y, z),
            Chart::Plane { origin, u, w } => origin + u * q.x + w * q.y,
        }
    }
}

/// Whether every vertex of `v`'s star has `v`'s rest z: moving `v` in (x, y) then keeps
/// the rest surface exactly.
fn flat_star(mesh: &Mesh, v: VertexId) -> bool {
    let z = mesh.pos(v).z;
    mesh.triangles_around(v)
        .iter()
        .all(|&t| mesh.tri(t).vertices.iter().all(|&w| mesh.pos(w).z == z))
}

/// The square of the largest aspect ratio in `v`'s star as it is (no square roots).
fn worst_squared_ratio(mesh: &Mesh, v: VertexId) -> f64 {
    mesh.triangles_around(v)
        .iter()
        .map(|&t| {
            let c = mesh.tri(t).vertices.map(|w| mesh.pos(w));
            let l = [
                (c[1] - c[0]).norm_squared(),
                (c[2] - c[1]).norm_squared(),
                (c[0] - c[2]).norm_squared(),
            ];
            l[0].max(l[1]).max(l[2]) / l[0].min(l[1]).min(l[2])
        })
        .fold(
            0.0,
            |worst, r| if r > worst || r.is_nan() { r } else { worst },
        )
}

/// A star triangle's shape with the star's vertex placed somewhere.
struct Shape {
    /// Longest over shortest edge (3.10); infinite for a degenerate triangle.
    aspect_ratio: f64,
    /// Area over the original element's.
    area_ratio: f64,
    /// Sine of the smallest interior angle (at most 60 degrees, where the sine rises
    /// with the angle: it orders angles without an arctangent).
    min_angle_sine: f64,
}

/// The shapes of `v`'s star triangles, in star order, with `v` at `at` (plane
/// coordinates of `chart`: the star is flat, so the plane area is the area).
fn star_shapes(mesh: &Mesh, v: VertexId, at: Point2<f64>, chart: &Chart, out: &mut Vec<Shape>) {
    out.clear();
    out.extend(mesh.triangles_around(v).iter().map(|&t| {
        let row = mesh.tri(t);
        let c = row.vertices.map(|w| {
            if w == v {
                at
            } else {
                chart.to_plane(mesh.pos(w))
            }
        });
        let lengths = [
            (c[1] - c[0]).norm(),
            (c[2] - c[1]).norm(),
            (c[0] - c[2]).norm(),
        ];
        let longest = lengths.iter().copied().fold(0.0, f64::max);
        let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
        let twice_area = (c[1] - c[0]).perp(&(c[2] - c[0])).abs();
        let area = 0.5 * twice_area;
        // The angle opposite the shortest edge is the smallest (the law of sines); at
        // corner k, between the edges to the two other corners.
        let k = (0..3)
            .min_by(|&a, &b| lengths[(a + 1) % 3].total_cmp(&lengths[(b + 1) % 3]))
            .unwrap_or(0);
        let (u, w) = (c[(k + 1) % 3] - c[k], c[(k + 2) % 3] - c[k]);
        let min_angle_sine = twice_area / (u.norm() * w.norm());
        Shape {
            aspect_ratio: if shortest > 0.0 {
                longest / shortest
            } else {
                f64::INFINITY
            },
            area_ratio: area / mesh.origin_area_of(row.origin),
            min_angle_sine: if min_angle_sine.is_finite() {
                min_angle_sine
            } else {
                0.0
            },
        }
    }));
}

/// The largest aspect ratio in `v`'s star with `v` at `at`.
#[cfg(test)]
fn worst_in_star(mesh: &Mesh, v: VertexId, at: Point2<f64>) -> f64 {
    let mut shapes = Vec::new();
    star_shapes(mesh, v, at, &Chart::Xy { z: mesh.pos(v).z }, &mut shapes);
    shapes.iter().map(|s| s.aspect_ratio).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vertex_pushed_aside_moves_back_and_its_star_improves() {
        let mut mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
        // The centre vertex (2, 2), pushed towards a neighbour: its star gets worse.
        let centre = VertexId(12);
        mesh.move_vertex_within_star(centre, Point2::new(0.6, 0.55))
            .unwrap();
        let worst = worst_in_star(&mesh, centre, mesh.pos(centre).xy());
        let region = mesh.triangles_around(centre).to_vec();
        let area = mesh.rest_area();
        let done = smooth(&mut mesh, &region, &RefineOptions::default(), &[]);
        assert!(done.moved.iter().any(|m| m.id == centre));
        assert!(worst_in_star(&mesh, centre, mesh.pos(centre).xy()) < worst);
        assert!((mesh.rest_area() - area).abs() <= 1e-12 * area);
        assert!(mesh.check_conformity().is_ok());
        // A fixed vertex stays.
        let mut pinned = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
        pinned
            .move_vertex_within_star(centre, Point2::new(0.6, 0.55))
            .unwrap();
        let before = pinned.pos(centre);
        let done = smooth(&mut pinned, &region, &RefineOptions::default(), &[centre]);
        assert!(done.moved.iter().all(|m| m.id != centre));
        assert_eq!(pinned.pos(centre), before);
    }
}
