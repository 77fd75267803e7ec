//! Sliding crack vertices along the path (beyond the thesis): a path that passes
//! through a vertex and crosses one of its edges a tenth of the way along leaves a crack
//! edge a tenth of an edge long, and bisection cannot lengthen it (a crack edge is split
//! only on the path, which shortens it further), so the triangles beside it stay
//! slivers. Sliding the crack vertex between the two crack edges along the path, towards
//! the point midway between its crack neighbours, evens them out; the crack stays on the
//! path (the vertex moves to a path point, and both new chords stay within the chordal
//! tolerance of it) and the area stays (every copy's star lies in one plane).
//!
//! A slide is kept on the same terms as a smoothing move (see smooth.rs): the worst
//! aspect ratio of the copies' stars strictly lower, no triangle newly ill-shaped above
//! the area floor, the smallest angle no smaller. Only crack vertices whose stars hold a
//! triangle above the aspect-ratio bound are tried, so a crack that refinement already
//! left well shaped is left exactly as it is.

use nalgebra::Point2;

use super::RefineOptions;
use super::lepp::CrackPoint;
use super::smooth::{Shape, Smoothed, append_star_shapes, improves, worst_squared_ratio};
use crate::mesh::{Mesh, TriangleId, VertexId};

/// Slide the crack vertices of `region` along the path where that mends a sliver beside
/// a short crack edge; `fixed` (sorted) stays. Each material point is tried once, its
/// candidates the midway point first.
pub(super) fn slide_crack_vertices(
    mesh: &mut Mesh,
    region: &[TriangleId],
    options: &RefineOptions,
    fixed: &[VertexId],
    crack: CrackPoint,
) -> Smoothed {
    let mut done = Smoothed {
        moved: Vec::new(),
        changed: Vec::new(),
    };
    if options.smoothing_sweeps == 0 {
        return done;
    }
    // One representative a material point: its smallest copy.
    let representative =
        |mesh: &Mesh, v: VertexId| mesh.seam_copies(v).into_iter().min().unwrap_or(v);
    let mut points: Vec<VertexId> = region
        .iter()
        .filter(|t| t.index() < mesh.triangle_count())
        .flat_map(|&t| mesh.tri(t).vertices)
        // The cheap test first: a material point is tried when the star of one of its
        // copies holds an ill-shaped triangle, and that copy is in the region too (the
        // cut changed both sides of its crack).
        .filter(|&v| {
            worst_squared_ratio(mesh, v) > options.max_aspect_ratio * options.max_aspect_ratio
                && mesh.has_crack_edge_at(v)
        })
        .map(|v| representative(mesh, v))
        .collect();
    points.sort_unstable();
    points.dedup();
    let (mut now, mut moved) = (Vec::new(), Vec::new());
    for p in points {
        let copies = mesh.seam_copies(p);
        if copies
            .iter()
            .any(|c| fixed.binary_search(c).is_ok() || mesh.is_on_outline(*c))
        {
            continue;
        }
        shapes_of(mesh, &copies, &mut now);
        let worst = now.iter().map(|s| s.aspect_ratio).fold(0.0, f64::max);
        if !(worst > options.max_aspect_ratio)
            || now.iter().any(|s| !(s.area_ratio > options.min_area_ratio))
            || !mesh.stars_are_flat(&copies)
        {
            continue;
        }
        let Some([a, b]) = crack_neighbours(mesh, &copies, representative) else {
            continue;
        };
        let (Some(pa), Some(pp), Some(pb)) = (
            chart_point(mesh, crack, a),
            chart_point(mesh, crack, p),
            chart_point(mesh, crack, b),
        ) else {
            continue;
        };
        for q in (crack.along)(pa, pp, pb) {
            let Some(records) = mesh.seam_move_records(&copies, q, crack.chart) else {
                break;
            };
            let before: Vec<_> = copies
                .iter()
                .map(|&c| (mesh.pos(c), mesh.vertex_texture(c)))
                .collect();
            if !mesh.move_seam_to(&copies, q, crack.chart) {
                continue;
            }
            shapes_of(mesh, &copies, &mut moved);
            if improves(&now, &moved, options) {
                done.moved.extend(records);
                for &c in &copies {
                    done.changed.extend_from_slice(mesh.triangles_around(c));
                }
                break;
            }
            for (&c, (position, texture)) in copies.iter().zip(&before) {
                mesh.restore_vertex_texture(c, *position, texture.as_ref());
            }
        }
    }
    done.changed.sort_unstable();
    done.changed.dedup();
    done
}

/// The shapes of the triangles around every copy in `copies`, in order.
fn shapes_of(mesh: &Mesh, copies: &[VertexId], out: &mut Vec<Shape>) {
    out.clear();
    for &c in copies {
        append_star_shapes(mesh, c, mesh.pos(c), out);
    }
}

/// The two material points (as their representatives) that the crack edges at the
/// copies of one material point lead to: `None` for a tip (one), a branch point (three
/// or more) or a point whose ends lie on a UV seam (their texture coordinate is not one).
fn crack_neighbours(
    mesh: &Mesh,
    copies: &[VertexId],
    representative: impl Fn(&Mesh, VertexId) -> VertexId,
) -> Option<[VertexId; 2]> {
    let mut ends: Vec<VertexId> = copies
        .iter()
        .flat_map(|&c| mesh.crack_ends_at(c))
        .map(|w| representative(mesh, w))
        .collect();
    ends.sort_unstable();
    ends.dedup();
    match ends.as_slice() {
        &[a, b] if !mesh.is_on_uv_seam(a) && !mesh.is_on_uv_seam(b) => Some([a, b]),
        _ => None,
    }
}

/// Vertex `v`'s point in the chart the path was drawn in, seen in its first triangle.
fn chart_point(mesh: &Mesh, crack: CrackPoint, v: VertexId) -> Option<Point2<f64>> {
    let t = *mesh.triangles_around(v).first()?;
    mesh.chart_point(crack.chart, t, v)
}
