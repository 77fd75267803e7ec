//! Giving back the rest area a flip across a bend changed (docs/method.md §1). A cap
//! beside the crack (a chords' joint a hair from an edge across a bend) is flipped away
//! across two triangles that do not lie in one plane, which changes the surface's area
//! by up to one and a half times the cap's height times the edge; once the refinement is
//! done, one corner of each such flip moves by the least lift that gives its star that
//! area back ([`Mesh::move_to_star_area`]), so the cut keeps the rest area as every other
//! cut does. A corner moves only where a smoothing move could (not fixed, not on the
//! outline, a crack or a UV seam, its star curved) and where its star's worst triangle
//! gets no worse than the aspect-ratio bound or than it was, nor a triangle above the
//! area floor newly ill-shaped.

use super::RefineOptions;
use super::smooth::{Shape, star_shapes};
use crate::mesh::{BentFlip, Keep, Mesh, MovedVertex, TriangleId, VertexId};

/// What giving back the area did.
pub(super) struct GivenBack {
    /// The moves, in the order made.
    pub moved: Vec<MovedVertex>,
    /// The triangles whose rest shape changed (the stars of the moved vertices).
    pub changed: Vec<TriangleId>,
}

/// Parts of what is left to give back that one vertex tries in turn, the whole first:
/// where its lift for the whole would leave its bend or spoil its star, a part may not.
const PARTS: [f64; 4] = [1.0, 0.5, 0.25, 0.125];

/// What is left to give back counts as nothing below this fraction of the flips' own
/// change: the rounding of the stars' area sums.
const LEFT_ROUNDING: f64 = 1e-12;

/// Give back the area the flips in `flips` changed: each flip's by its corners and then
/// their neighbours, in turn, what one cannot being left to the next (of this flip, then
/// of the next flip), and what is left at the end by the vertices of `region`. `fixed`
/// is sorted.
pub(super) fn give_back(
    mesh: &mut Mesh,
    flips: &[BentFlip],
    region: &[TriangleId],
    options: &RefineOptions,
    fixed: &[VertexId],
) -> GivenBack {
    let mut done = GivenBack {
        moved: Vec::new(),
        changed: Vec::new(),
    };
    let total: f64 = flips.iter().map(|f| f.area_change.abs()).sum();
    if !(total > 0.0) {
        return done;
    }
    // The area still to restore (the flips' change, less what moves gave back).
    let mut left = 0.0;
    let settled = |left: f64| left.abs() <= LEFT_ROUNDING * total;
    let mut give = |mesh: &mut Mesh, candidates: &[VertexId], left: &mut f64| {
        give_back_by(mesh, candidates, left, total, (options, fixed), &mut done);
    };
    for flip in flips {
        left += flip.area_change;
        if settled(left) {
            continue;
        }
        // The flip's corners first, then their neighbours (on a coarse surface every
        // corner may lie on the outline or the crack).
        let mut candidates: Vec<VertexId> = flip.corners.to_vec();
        for &v in &flip.corners {
            if v.index() < mesh.vertex_count() {
                candidates.extend(mesh.vertex_neighbours(v));
            }
        }
        give(mesh, &candidates, &mut left);
    }
    if !settled(left) {
        let candidates: Vec<VertexId> = region
            .iter()
            .filter(|t| t.index() < mesh.triangle_count())
            .flat_map(|&t| mesh.tri(t).vertices)
            .collect();
        give(mesh, &candidates, &mut left);
    }
    done.changed.sort_unstable();
    done.changed.dedup();
    done
}

/// Move vertices of `candidates` (each at most once, in order) until `left` (the area
/// still to restore) is settled against `total`, recording each move in `done`; the
/// refinement's options and the vertices it may not move (sorted) say which may.
fn give_back_by(
    mesh: &mut Mesh,
    candidates: &[VertexId],
    left: &mut f64,
    total: f64,
    (options, fixed): (&RefineOptions, &[VertexId]),
    done: &mut GivenBack,
) {
    let (mut now, mut moved) = (Vec::new(), Vec::new());
    let mut seen = rustc_hash::FxHashSet::default();
    for &v in candidates {
        if left.abs() <= LEFT_ROUNDING * total {
            return;
        }
        if !seen.insert(v)
            || v.index() >= mesh.vertex_count()
            || fixed.binary_search(&v).is_ok()
            || mesh.is_on_boundary(v)
            || mesh.star_is_flat(v)
        {
            continue;
        }
        let Some(&t) = mesh.triangles_around(v).first() else {
            continue;
        };
        let corners = mesh.tri(t).vertices;
        let bary = corners.map(|c| if c == v { 1.0 } else { 0.0 });
        // A vertex on a UV seam is lifted along a star triangle's normal alone, which
        // keeps its texture coordinates on every side.
        let keep = if mesh.is_on_uv_seam(v) {
            Keep::AlongNormal
        } else {
            Keep::Anywhere
        };
        let star_area = mesh.star_area(v);
        for part in PARTS {
            let wanted = *left * part;
            let Some(kept) = mesh.move_to_star_area(v, corners, bary, keep, star_area - wanted)
            else {
                continue;
            };
            star_shapes(mesh, v, mesh.pos(v), &mut now);
            star_shapes(mesh, v, kept.position, &mut moved);
            if !no_worse(&now, &moved, options) {
                continue;
            }
            // The mesh refuses a crack, seam or outline vertex, and a fold.
            if let Ok(kept) = mesh.move_vertex_on_curved_star(v, t, kept) {
                *left -= wanted;
                done.moved.push(MovedVertex {
                    id: v,
                    corners: kept.corners,
                    bary: kept.bary,
                    normal_offset: kept.normal_offset,
                });
                done.changed.extend_from_slice(mesh.triangles_around(v));
                break;
            }
        }
    }
}

/// Whether a star's triangles with its vertex moved (`moved`, in the order of `now`) are
/// no worse than the refinement may leave them: the worst aspect ratio within the bound
/// or no higher than it was, and no triangle above the area floor newly ill-shaped.
fn no_worse(now: &[Shape], moved: &[Shape], options: &RefineOptions) -> bool {
    let worst = |shapes: &[Shape]| shapes.iter().map(|s| s.aspect_ratio).fold(0.0, f64::max);
    let ill = |s: &Shape| {
        s.aspect_ratio > options.max_aspect_ratio && s.area_ratio > options.min_area_ratio
    };
    let newly_ill = now.iter().zip(moved).any(|(a, b)| ill(b) && !ill(a));
    !newly_ill && worst(moved) <= worst(now).max(options.max_aspect_ratio)
}
