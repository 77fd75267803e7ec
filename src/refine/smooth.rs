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
//! left (below the floor, or blocked by a crack), as the report says. Crack vertices,
//! outline vertices, vertices with seam copies and vertices the caller fixes (a
//! simulation's pins) stay where they are, and so do vertices of a curved rest surface
//! unless the caller lets the surface bend near the crack (a flat star in any
//! orientation is smoothed in its plane; a curved one, when it may, in its star unfolded
//! around it, lifted off the star to keep its area): the crack stays on its path and
//! the outline as it was; the total area too, and the rest surface but for the curved
//! stars' moves.

use nalgebra::{Point2, Point3, Vector2, Vector3};

use super::RefineOptions;
use crate::geometry::orient2d;
use crate::mesh::MovedVertex;
use crate::mesh::{Keep, KeptMove, Mesh, TriangleId, VertexId};

/// A move is kept when it lowers the star's worst aspect ratio by more than this
/// fraction: below it, rounding would decide, and sweeps would shuffle vertices for
/// nothing.
pub(super) const MIN_GAIN: f64 = 1e-6;

/// Where the cut lets the surface bend near the crack, a star holding a triangle at or
/// below this fraction of the refinement's area floor is left alone (the thesis's 3%
/// floor makes it 0.3% of the original element); elsewhere one at or below the floor
/// itself. Just below the floor lie the slivers bisection may not split and a move may
/// mend (a blade across the torus left one of aspect ratio 5.49 beside a crack vertex,
/// the star of its free corner holding triangles just below the floor), far below it the
/// microscopic triangles a fuzzed cut leaves at a corner. Elsewhere the narrower rule
/// stays: the wider one changed how a torn tube came apart (three pieces for two).
const BENT_SMOOTHING_FLOOR_OF_AREA_FLOOR: f64 = 0.1;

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
/// With `bends`, a vertex of a curved star moves too, within its star unfolded, lifted
/// off it to keep its area (the surface near it then changes).
pub(super) fn smooth(
    mesh: &mut Mesh,
    region: &[TriangleId],
    options: &RefineOptions,
    fixed: &[VertexId],
    bends: bool,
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
    let floor = if bends {
        BENT_SMOOTHING_FLOOR_OF_AREA_FLOOR * options.min_area_ratio
    } else {
        options.min_area_ratio
    };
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
            let Some(chart) = Chart::of(mesh, v, bends) else {
                continue;
            };
            star_shapes(mesh, v, mesh.pos(v), &mut now_shapes);
            // A star with a triangle at or below the area floor is left, as refinement
            // leaves such triangles: smoothing among them reshaped the micro-geometry a
            // fuzzed cut had left at the sheet's corner (triangles 1e-4 of an element),
            // and a later cut there left a hanging node. Where the cut lets the surface
            // bend near the crack, only a triangle far below the floor stops it: just
            // below, where bisection stops, lie slivers beside crack vertices that a
            // move mends.
            if now_shapes.iter().any(|s| !(s.area_ratio > floor)) {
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
            let Some(target) = chart.centroid_of_link(mesh, v, &link) else {
                continue;
            };
            star_shapes(mesh, v, target.position(), &mut moved_shapes);
            if !improves(&now_shapes, &moved_shapes, options) {
                continue;
            }
            // The mesh refuses a crack vertex, a vertex with seam copies and a fold.
            let moved = match target {
                Target::Xy(at, _) => mesh.move_vertex_in_star(v, at).map(|m| (m, 0.0)),
                Target::Plane(at) => mesh.move_vertex_in_flat_star(v, at).map(|m| (m, 0.0)),
                Target::Curved { triangle, kept } => mesh
                    .move_vertex_on_curved_star(v, triangle, kept)
                    .map(|kept| ((kept.corners, kept.bary), kept.normal_offset)),
            };
            if let Ok(((corners, bary), normal_offset)) = moved {
                done.moved.push(MovedVertex {
                    id: v,
                    corners,
                    bary,
                    normal_offset,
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

/// Whether a star's triangles with its vertex moved (`moved`, in the order of `now`) are
/// better than as they are: the worst aspect ratio lower by more than [`MIN_GAIN`], no
/// triangle above the area floor newly ill-shaped, and the smallest angle no smaller.
pub(super) fn improves(now: &[Shape], moved: &[Shape], options: &RefineOptions) -> bool {
    let worst = |shapes: &[Shape]| shapes.iter().map(|s| s.aspect_ratio).fold(0.0, f64::max);
    let ill = |s: &Shape| {
        s.aspect_ratio > options.max_aspect_ratio && s.area_ratio > options.min_area_ratio
    };
    let newly_ill = now.iter().zip(moved).any(|(a, b)| ill(b) && !ill(a));
    // The edge ratio alone cannot see a cap (three nearly collinear corners with edges
    // 1, 1, 2 have ratio 2 and no area: a random-sequence test made one, with stiffness
    // 1e28): the smallest angle may not shrink either.
    let smallest = |shapes: &[Shape]| {
        shapes
            .iter()
            .map(|s| s.min_angle_sine)
            .fold(f64::INFINITY, f64::min)
    };
    !newly_ill && worst(moved) < worst(now) * (1.0 - MIN_GAIN) && smallest(moved) >= smallest(now)
}

/// Where a star is smoothed: the rest (x, y) when the star lies in one plane z = const
/// (the vertex then moves in x and y exactly), an orthonormal frame of the star's plane
/// (a flat region in any orientation), or, when the cut lets the surface change near the
/// crack, a curved star unfolded into the plane around its vertex (each corner at its
/// distance from the vertex, the angles at the vertex scaled to a full turn).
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
    /// A curved star, unfolded.
    Unfolded,
}

/// Where smoothing would move a vertex, and how the mesh makes that move.
#[derive(Copy, Clone)]
enum Target {
    /// To rest (x, y) `.0` in a star in the plane z = const, at rest position `.1`.
    Xy(Point2<f64>, Point3<f64>),
    /// To a rest position in the plane of a flat star.
    Plane(Point3<f64>),
    /// To a point of star triangle `triangle`, lifted off it to keep the star's area.
    Curved {
        triangle: TriangleId,
        kept: KeptMove,
    },
}

impl Target {
    fn position(self) -> Point3<f64> {
        match self {
            Target::Xy(_, p) | Target::Plane(p) => p,
            Target::Curved { kept, .. } => kept.position,
        }
    }
}

impl Chart {
    /// The chart of `v`'s star: a flat star's plane, or (when the surface may bend)
    /// a curved star unfolded.
    fn of(mesh: &Mesh, v: VertexId, bends: bool) -> Option<Chart> {
        if flat_star(mesh, v) {
            return Some(Chart::Xy { z: mesh.pos(v).z });
        }
        if !mesh.star_is_flat(v) {
            return bends.then_some(Chart::Unfolded);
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

    /// The centroid of `v`'s `link` (its neighbours) in the chart, as a move of `v`;
    /// `None` where a curved star does not unfold (an open or pinched fan) or the
    /// centroid lies in none of its triangles.
    fn centroid_of_link(self, mesh: &Mesh, v: VertexId, link: &[VertexId]) -> Option<Target> {
        let in_plane = |origin: Point3<f64>, u: Vector3<f64>, w: Vector3<f64>, p: Point3<f64>| {
            let d = p - origin;
            Point2::new(d.dot(&u), d.dot(&w))
        };
        match self {
            Chart::Xy { z } => {
                let sum = link
                    .iter()
                    .fold(Vector2::zeros(), |s, &w| s + mesh.pos(w).xy().coords);
                let at = Point2::from(sum / link.len() as f64);
                Some(Target::Xy(at, Point3::new(at.x, at.y, z)))
            }
            Chart::Plane { origin, u, w } => {
                let sum = link.iter().fold(Vector2::zeros(), |s, &x| {
                    s + in_plane(origin, u, w, mesh.pos(x)).coords
                });
                let at = sum / link.len() as f64;
                Some(Target::Plane(origin + u * at.x + w * at.y))
            }
            Chart::Unfolded => unfolded_centroid(mesh, v),
        }
    }
}

/// The centroid of curved-star vertex `v`'s neighbours in its star unfolded around it,
/// as a point of the star triangle holding it.
fn unfolded_centroid(mesh: &Mesh, v: VertexId) -> Option<Target> {
    let star = mesh.triangles_around(v);
    let x = mesh.pos(v);
    // Each star triangle as (triangle, the corner after v, the corner after that).
    let fan: Vec<(TriangleId, VertexId, VertexId)> = star
        .iter()
        .map(|&t| {
            let c = mesh.tri(t).vertices;
            let k = c.iter().position(|&w| w == v).unwrap_or(0);
            (t, c[(k + 1) % 3], c[(k + 2) % 3])
        })
        .collect();
    // In turning order round v: each triangle's second corner is the next one's first.
    let mut order = Vec::with_capacity(fan.len());
    let mut at = fan.first()?.1;
    for _ in 0..fan.len() {
        let &next = fan.iter().find(|f| f.1 == at)?;
        order.push(next);
        at = next.2;
    }
    if at != fan[0].1 || {
        let mut seen: Vec<TriangleId> = order.iter().map(|f| f.0).collect();
        seen.sort_unstable();
        seen.dedup();
        seen.len() != fan.len()
    } {
        return None;
    }
    let angle = |a: VertexId, b: VertexId| {
        let (p, q) = (mesh.pos(a) - x, mesh.pos(b) - x);
        p.cross(&q).norm().atan2(p.dot(&q))
    };
    let turn: f64 = order.iter().map(|&(_, a, b)| angle(a, b)).sum();
    if !(turn > 0.0) {
        return None;
    }
    let scale = std::f64::consts::TAU / turn;
    // Each neighbour's place in the plane: its distance from v, at its scaled angle.
    let mut places: Vec<(VertexId, Point2<f64>)> = Vec::with_capacity(order.len());
    let mut heading = 0.0f64;
    for &(_, a, b) in &order {
        let r = (mesh.pos(a) - x).norm();
        places.push((a, Point2::new(r * heading.cos(), r * heading.sin())));
        heading += scale * angle(a, b);
    }
    let place = |w: VertexId| places.iter().find(|p| p.0 == w).map(|p| p.1);
    let sum = places
        .iter()
        .fold(Vector2::zeros(), |s, (_, p)| s + p.coords);
    let centroid = Point2::from(sum / places.len() as f64);
    let origin = Point2::origin();
    order.iter().find_map(|&(t, a, b)| {
        let (pa, pb) = (place(a)?, place(b)?);
        let total = orient2d(&origin, &pa, &pb);
        if !(total > 0.0) {
            return None;
        }
        let weights = [
            orient2d(&centroid, &pa, &pb) / total,
            orient2d(&origin, &centroid, &pb) / total,
            orient2d(&origin, &pa, &centroid) / total,
        ];
        if !weights.iter().all(|&w| w >= 0.0) {
            return None;
        }
        // In the triangle's own corner order.
        let corners = mesh.tri(t).vertices;
        let mut bary = [0.0; 3];
        for (k, &c) in corners.iter().enumerate() {
            bary[k] = if c == v {
                weights[0]
            } else if c == a {
                weights[1]
            } else {
                weights[2]
            };
        }
        // Lifted off the star to keep its area (the move is judged where it ends).
        let kept = mesh.area_keeping_move(v, corners, bary, Keep::Anywhere)?;
        Some(Target::Curved { triangle: t, kept })
    })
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
pub(super) fn worst_squared_ratio(mesh: &Mesh, v: VertexId) -> f64 {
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
pub(super) struct Shape {
    /// Longest over shortest edge (3.10); infinite for a degenerate triangle.
    pub aspect_ratio: f64,
    /// Area over the original element's.
    pub area_ratio: f64,
    /// Sine of the smallest interior angle (at most 60 degrees, where the sine rises
    /// with the angle: it orders angles without an arctangent).
    pub min_angle_sine: f64,
}

/// The shapes of `v`'s star triangles, in star order, with `v` at rest position `at`.
pub(super) fn star_shapes(mesh: &Mesh, v: VertexId, at: Point3<f64>, out: &mut Vec<Shape>) {
    out.clear();
    append_star_shapes(mesh, v, at, out);
}

/// [`star_shapes`] appended to `out`.
pub(super) fn append_star_shapes(mesh: &Mesh, v: VertexId, at: Point3<f64>, out: &mut Vec<Shape>) {
    out.extend(mesh.triangles_around(v).iter().map(|&t| {
        let row = mesh.tri(t);
        let c = row.vertices.map(|w| if w == v { at } else { mesh.pos(w) });
        let lengths = [
            (c[1] - c[0]).norm(),
            (c[2] - c[1]).norm(),
            (c[0] - c[2]).norm(),
        ];
        let longest = lengths.iter().copied().fold(0.0, f64::max);
        let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
        let twice_area = (c[1] - c[0]).cross(&(c[2] - c[0])).norm();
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
    star_shapes(mesh, v, Point3::new(at.x, at.y, mesh.pos(v).z), &mut shapes);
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
        let done = smooth(&mut mesh, &region, &RefineOptions::default(), &[], false);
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
        let done = smooth(
            &mut pinned,
            &region,
            &RefineOptions::default(),
            &[centre],
            false,
        );
        assert!(done.moved.iter().all(|m| m.id != centre));
        assert_eq!(pinned.pos(centre), before);
    }

    #[test]
    fn a_curved_star_s_vertex_moves_within_its_star_only_where_the_surface_may_bend() {
        // A vertex in the middle of a tube, slid along an edge: its curved star gets
        // worse, and only smoothing that may bend the surface moves it back.
        let mut mesh = Mesh::tube(0.2, 1.0, 12, 6).unwrap();
        let v = VertexId(2 * 12 + 5);
        let w = mesh
            .triangles_around(v)
            .iter()
            .flat_map(|&t| mesh.tri(t).vertices)
            .find(|&u| u != v)
            .unwrap();
        mesh.slide_vertex_along_edge(v, w, 0.35, Some(crate::mesh::Keep::Anywhere))
            .unwrap();
        let region = mesh.triangles_around(v).to_vec();
        let worst = |m: &Mesh| {
            m.triangles_around(v)
                .iter()
                .map(|&t| m.aspect_ratio_of(t))
                .fold(0.0, f64::max)
        };
        let before = worst(&mesh);
        let mut kept = mesh.clone();
        let done = smooth(&mut kept, &region, &RefineOptions::default(), &[], false);
        assert!(done.moved.is_empty());
        let done = smooth(&mut mesh, &region, &RefineOptions::default(), &[], true);
        assert!(done.moved.iter().any(|m| m.id == v));
        assert!(worst(&mesh) < before, "{} -> {}", before, worst(&mesh));
        assert!(mesh.check_conformity().is_ok());
        // On the surface: inside the star triangle the move names, by its coordinates.
        let m = done.moved.iter().find(|m| m.id == v).unwrap();
        assert!(m.bary.iter().all(|&b| (0.0..=1.0).contains(&b)));
    }
}
