//! The incision, the cut's first stage (docs/method.md §1-2, docs/architecture.md): locate
//! the path's crossings with the mesh, plan each crossed triangle's points and incision
//! segments, re-triangulate each by the conditional Delaunay triangulation, and separate
//! the two sides of the crack.
//!
//! Uses the mesh's edits; its own state beside the mesh (the broad phase and the pieces,
//! [`CutterState`]); the curve module for the path; the delaunay module per triangle. Knows nothing of the refinement, FEM or the
//! simulation (the pipeline in `crate::cut` runs the stages): what changed is reported
//! in a [`crate::mesh::MeshDelta`].

mod apply;
mod blade;
mod bounds;
mod broad_phase;
mod euler;
mod intersect;
mod joints;
mod locate;
mod pieces;
mod places;
mod plan;
mod polyline;
mod project;
mod report;
mod separate;
mod snap;
mod state;
mod surface;
mod surface_snap;
mod uv_path;
mod walk;

pub(crate) use polyline::polyline_pieces;
pub(crate) use project::Projector;
pub(crate) use report::Incised;
pub(crate) use state::CutterState;
pub(crate) use surface::Piece;
pub(crate) use surface_snap::PlaneSnap;
pub(crate) use walk::Cracks;

use std::time::Instant;

use nalgebra::Point2;

use crate::Result;
use crate::curve::CutPath;
use crate::mesh::{FlipScope, Mesh, VertexId};
use places::Place;

/// The incision's share of the cut's options (`crate::cut::CutOptions`).
#[derive(Copy, Clone, Debug)]
pub(crate) struct Incision {
    pub chordal_tolerance: Option<f64>,
    pub snap_fraction: f64,
    pub curvature_rule: CurvatureRule,
}

/// When the planner adds the path's point of largest curvature inside a crossed
/// triangle (thesis 3.1.2), besides the points the chordal subdivision adds.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum CurvatureRule {
    /// Never.
    Off,
    /// The crate's reading: where the subdivision added no point and the chord between
    /// the two crossings is longer than the triangle's shortest half-edge.
    AfterSubdivision,
    /// The thesis's rule as it states it: where the chord is longer than the segment
    /// between the midpoints of the two crossed edges, whatever the subdivision added.
    Thesis,
}

/// The last place along `path` (material space) where it crosses an edge of `mesh`
/// strictly between its ends, as the cut would find it, and whether it lies on the
/// outline (on an edge of one triangle, or at a vertex on the boundary); `None` when it
/// crosses none. A progressive cut ends each stretch there, on an edge, as a cut made at
/// once has a vertex at every crossing, rather than a hair inside a triangle beside one.
pub(crate) fn last_edge_crossing(
    mesh: &Mesh,
    state: &mut CutterState,
    path: &CutPath,
) -> Option<(Point2<f64>, bool)> {
    let crossings = locate::Crossings::find(mesh, state.grid(mesh), std::slice::from_ref(path));
    let end = crate::curve::PathParam {
        segment: path.segments().len() - 1,
        t: 1.0,
    };
    let (e, _, c) = crossings
        .list
        .iter()
        .filter(|(_, _, c)| {
            // Neither end: a stretch from a crack's tip on an edge crosses that edge at
            // its start.
            let apart = |p: Point2<f64>, q: Point2<f64>| {
                (p - q).norm() > places::ROUNDING * (1.0 + p.coords.norm())
            };
            c.at < end
                && path
                    .point(c.at)
                    .is_some_and(|p| apart(p, path.end()) && apart(p, path.start()))
        })
        .max_by(|a, b| {
            a.2.at
                .partial_cmp(&b.2.at)
                .unwrap_or(std::cmp::Ordering::Equal)
        })?;
    let edge = mesh.edge_row(*e);
    let on_outline = edge.triangles().1.is_none()
        || c.crossing
            .at_end
            .is_some_and(|k| mesh.is_on_boundary(edge.vertices[usize::from(k)]));
    Some((path.point(c.at)?, on_outline))
}

/// Cut `mesh` along `paths`, leaving the vertices in `fixed` (sorted) where they are, and
/// open the crack; on error the mesh is as it was. `state` is the cutter's state beside
/// `mesh`, in step with it (the caller syncs it); the incision keeps its broad phase in
/// step while it runs and its pieces counted, and leaves the rest of its update to the
/// caller's [`CutterState::absorb`] of the delta. The options are validated by the caller
/// (the pipeline, `crate::cut`).
pub(crate) fn incise(
    mesh: &mut Mesh,
    state: &mut CutterState,
    paths: &[CutPath],
    options: &Incision,
    fixed: &[VertexId],
) -> Result<Incised> {
    let start = Instant::now();
    // The broad phase's length scale is about twice the original elements' mean
    // edge: a cheap measure of the local edge length that no cut changes.
    let scale = state.grid(mesh).length_scale();
    let tolerance = options.chordal_tolerance.unwrap_or(0.025 * scale);
    let mut crossings = locate::Crossings::find(mesh, state.grid(mesh), paths);
    let mut events = locate::events(mesh, state.grid(mesh), paths, &crossings, &[])?;
    // Where the paths cross themselves or each other: the crack branches there, so a
    // snap must keep its edges clear of these points, and the plan needs them.
    let crosses = intersect::path_crossings(paths, tolerance);
    let snapped = if options.snap_fraction > 0.0 {
        let branch_points: Vec<_> = crosses.iter().map(|c| c.point).collect();
        snap::snap(
            mesh,
            state.grid(mesh),
            paths,
            &events,
            options.snap_fraction,
            &branch_points,
            fixed,
        )
    } else {
        Vec::new()
    };
    if !snapped.is_empty() {
        let on_path: Vec<_> = snapped.iter().map(|s| s.vertex).collect();
        let moved: Vec<_> = snapped.iter().map(|s| (s.vertex, s.on_path)).collect();
        crossings.refresh_around(mesh, paths, &moved);
        events = match locate::events(mesh, state.grid(mesh), paths, &crossings, &on_path) {
            Ok(e) => e,
            Err(e) => {
                snap::unsnap(mesh, state.grid(mesh), &snapped);
                return Err(e);
            }
        };
    }
    let stub_reach = locate::settle(mesh, paths, &mut events, tolerance);
    let located = start.elapsed();
    let applied = plan::plan(
        mesh,
        paths,
        &events,
        &crosses,
        tolerance,
        options.curvature_rule,
    )
    .map(|plan| plan::Plan { stub_reach, ..plan })
    .and_then(|plan| {
        apply::apply(mesh, &plan, paths, !snapped.is_empty()).map(|applied| (plan, applied))
    });
    let (plan, applied) = match applied {
        Ok(done) => done,
        Err(e) => {
            snap::unsnap(mesh, state.grid(mesh), &snapped);
            if snapped.is_empty() {
                return Err(e);
            }
            // Snapping is an improvement, never a condition: if the snapped geometry
            // cannot be triangulated, cut the mesh as it was.
            return incise(
                mesh,
                state,
                paths,
                &Incision {
                    snap_fraction: 0.0,
                    ..*options
                },
                fixed,
            );
        }
    };
    let triangulated = start.elapsed();
    let mut report = open_crack(
        mesh,
        state,
        paths,
        &plan,
        applied,
        &snapped,
        start,
        [located, triangulated],
    );
    report.tolerance = tolerance;
    Ok(report)
}

/// Cut `mesh` where its surface in positions `x` crosses `blade`: vertices that a
/// crossing passes within `snap.fraction` of an edge from slide onto the blade first
/// (those of flat stars, and of curved ones if `snap` allows; never those in `fixed`,
/// sorted), then the crossing is cut; on error the mesh is as it was.
pub(crate) fn incise_blade(
    mesh: &mut Mesh,
    state: &mut CutterState,
    x: &[nalgebra::Point3<f64>],
    blade: &crate::curve::Blade,
    snap: PlaneSnap,
    fixed: &[VertexId],
    since: Instant,
) -> Result<Incised> {
    let (pieces, deviation, snapped) = surface_snap::snap_and_cross(mesh, x, blade, snap, fixed);
    incise_snapped_else_unsnapped(mesh, state, &pieces, deviation, since, &snapped, &|m| {
        blade::pieces(m, x, blade, None)
    })
}

/// A screen stroke to cut: every chord's wedge through the camera, the triangles each
/// wedge looks at, which pieces of the crossing to keep (by their middle, in the
/// positions cut in: the nearest layer), the chords' deviation from the stroke and the
/// crack's largest allowed one (in pixels), and where a point of those positions is on
/// the screen (in pixels).
pub(crate) struct Stroke<'a> {
    pub wedges: &'a [crate::curve::Wedge],
    pub candidates: &'a dyn Fn(usize) -> Vec<crate::mesh::TriangleId>,
    pub keep: &'a dyn Fn(nalgebra::Point3<f64>) -> bool,
    pub deviation: f64,
    pub tolerance: f64,
    pub to_pixels: &'a dyn Fn(&nalgebra::Point3<f64>) -> Option<nalgebra::Point2<f64>>,
}

/// Cut `mesh` where its surface in positions `x` crosses `stroke`'s wedges: vertices a
/// crossing passes near slide onto the wedge's plane first, as for a blade
/// ([`incise_blade`]; the triangles around a moved vertex are looked at again), then the
/// pieces kept are cut, within the stroke's tolerance (what the chords leave of it) two
/// tips beside each other joined and a point that the straight line between its
/// neighbours on the crack passes taken off ([`joints`]); on error the mesh is as
/// it was.
pub(crate) fn incise_stroke(
    mesh: &mut Mesh,
    state: &mut CutterState,
    x: &[nalgebra::Point3<f64>],
    stroke: &Stroke,
    snap: PlaneSnap,
    fixed: &[VertexId],
    since: Instant,
) -> Result<Incised> {
    let cross = |m: &Mesh, x: &[nalgebra::Point3<f64>], moved: &[VertexId]| {
        let around: Vec<crate::mesh::TriangleId> = moved
            .iter()
            .flat_map(|&v| m.triangles_around(v).iter().copied())
            .collect();
        let candidates = |k: usize| {
            let mut c = (stroke.candidates)(k);
            if !around.is_empty() {
                c.extend(&around);
                c.sort_unstable();
                c.dedup();
            }
            c
        };
        let (mut found, deviation) = blade::stroke_pieces(m, x, stroke.wedges, &candidates);
        found.retain(|p| (stroke.keep)(blade::midpoint(m, x, p)));
        (found, deviation)
    };
    // A vertex moves onto the plane of the chord whose part of space holds the crossing.
    let admits = |m: &Mesh,
                  x: &[nalgebra::Point3<f64>],
                  v: VertexId,
                  target: nalgebra::Point3<f64>,
                  moved: &dyn Fn(VertexId) -> bool| {
        stroke
            .wedges
            .iter()
            .find(|w| w.spans(&target))
            .is_some_and(|w| surface_snap::plane_admits(m, x, v, moved, w, snap))
    };
    let offset = |x: &[nalgebra::Point3<f64>], v: VertexId| {
        let p = x[v.index()];
        stroke
            .wedges
            .iter()
            .find(|w| w.spans(&p))
            .map(|w| w.signed_distance(&p))
    };
    // What the chords leave of the tolerance, spent at each place by the join there and
    // then the straightening, so the crack stays within the tolerance everywhere.
    let straightened = |m: &Mesh, mut pieces: Vec<Piece>| {
        let left = (stroke.tolerance - stroke.deviation).max(0.0);
        let spent = joints::join_tips_beside_each_other(m, x, &mut pieces, left, stroke.to_pixels);
        let joined = spent.values().fold(0.0f64, |m, &d| m.max(d));
        let on_screen = |place: Place, _| (stroke.to_pixels)(&blade::position_in(m, x, place));
        let beside = joints::straighten_past_points(m, &mut pieces, left, spent, &on_screen);
        (pieces, stroke.deviation + joined.max(beside))
    };
    let (pieces, _, snapped) = surface_snap::snap_and_cross_by(
        mesh,
        x,
        snap,
        fixed,
        surface_snap::CutBy {
            cross: &cross,
            admits: &admits,
            offset: &offset,
            normal: &|p| {
                stroke
                    .wedges
                    .iter()
                    .find(|w| w.spans(p))
                    .map(|w| w.normal())
            },
        },
    );
    let (pieces, deviation) = straightened(mesh, pieces);
    incise_snapped_else_unsnapped(mesh, state, &pieces, deviation, since, &snapped, &|m| {
        straightened(m, cross(m, x, &[]).0)
    })
}

/// Cut `mesh` along texture-space `paths` (chords within `tolerance`, texture units):
/// a vertex a crossing passes within `snap.fraction` of an edge from slides along it onto
/// the path first, in its rest position and its texture coordinates alike, when its star
/// is flat (the surface and its area stay; a texture that is not one affine map of the
/// star is interpolated anew inside it, as smoothing's moves interpolate it), or when its
/// star is curved and `snap` lets curved stars move (the vertex stays on the path in
/// texture space, lifted off its star along a star triangle's normal to keep its star's
/// area; the surface near it changes); no star triangle's
/// texture folds, and never those in `fixed`, sorted, move. On error the mesh is as it
/// was.
pub(crate) fn incise_uv(
    mesh: &mut Mesh,
    state: &mut CutterState,
    paths: &[CutPath],
    tolerance: f64,
    snap: PlaneSnap,
    fixed: &[VertexId],
    since: Instant,
) -> Result<Incised> {
    // A point of the crack that the straight line between its neighbours passes within
    // what its two chords leave of the tolerance is taken off ([`joints`]): each place
    // starts with its chords' distance from the path spent.
    let straightened = |m: &Mesh, (chords, deviation): (Vec<(Piece, f64)>, f64)| {
        let mut spent = joints::Spent::default();
        for (piece, d) in &chords {
            for end in [piece.from, piece.to] {
                let at = spent.entry(places::place_key(&end)).or_insert(0.0);
                *at = at.max(*d);
            }
        }
        let mut pieces: Vec<Piece> = chords.into_iter().map(|(p, _)| p).collect();
        let in_texture = |place: Place, t| uv_path::place_uv(m, place, t);
        let beside = joints::straighten_past_points(m, &mut pieces, tolerance, spent, &in_texture);
        (pieces, deviation.max(beside))
    };
    let (found, deviation) = uv_chords(mesh, paths, tolerance);
    if !surface_snap::reaches_a_vertex(found.iter().map(|(p, _)| p), snap.fraction) {
        // Nothing to snap: no copy of the positions, no second crossing.
        let (found, deviation) = straightened(mesh, (found, deviation));
        return incise_snapped_surface(mesh, state, &found, deviation, since, &[]);
    }
    let rest = mesh.positions().to_vec();
    // The chords of the crossing last found, which snapping hands back as its pieces.
    let last = std::cell::RefCell::new(Vec::new());
    let cross = |m: &Mesh, _: &[nalgebra::Point3<f64>], _: &[VertexId]| {
        let (chords, deviation) = uv_chords(m, paths, tolerance);
        let pieces = chords.iter().map(|(p, _)| *p).collect();
        *last.borrow_mut() = chords;
        (pieces, deviation)
    };
    let admits = |m: &Mesh,
                  _: &[nalgebra::Point3<f64>],
                  v: VertexId,
                  _: nalgebra::Point3<f64>,
                  _: &dyn Fn(VertexId) -> bool| {
        (m.star_is_flat(v) && !m.outline_bends_at(v)) || snap.curved_stars
    };
    let (found, mut deviation, mut snapped) = surface_snap::snap_and_cross_by(
        mesh,
        &rest,
        snap,
        fixed,
        surface_snap::CutBy {
            cross: &cross,
            admits: &admits,
            offset: &|_, _| None,
            normal: &|_| None,
        },
    );
    if surface_snap::undo_moves_recrossed_nearer(mesh, &mut snapped, &found) {
        deviation = cross(mesh, &rest, &[]).1;
    }
    let (pieces, deviation) = straightened(mesh, (last.take(), deviation));
    incise_snapped_else_unsnapped(mesh, state, &pieces, deviation, since, &snapped, &|m| {
        straightened(m, uv_chords(m, paths, tolerance))
    })
}

/// The straight pieces of texture-space paths on `mesh`, chords within `tolerance`
/// (texture units), each with its largest distance from its path, and the largest
/// distance of any chord from the paths.
fn uv_chords(mesh: &Mesh, paths: &[CutPath], tolerance: f64) -> (Vec<(Piece, f64)>, f64) {
    let mut all = Vec::new();
    let mut deviation = 0.0f64;
    for path in paths {
        let (found, d) = uv_path::pieces(mesh, path, tolerance);
        all.extend(found);
        deviation = deviation.max(d);
    }
    (all, deviation)
}

/// Cut `mesh` along a user's surface polylines ([`polyline_pieces`]): vertices a walk's
/// crossing passes near slide onto the step's plane first, as for a blade
/// ([`incise_blade`]), but never a corner of a triangle holding one of the user's points
/// (those points are given on their triangles) nor one in `fixed`, sorted. Where the
/// walks cannot be found again after the moves, the moves are undone and the polylines
/// cut as they were. On error the mesh is as it was.
pub(crate) fn incise_polylines(
    mesh: &mut Mesh,
    state: &mut CutterState,
    polylines: &[Vec<crate::mesh::SurfacePoint>],
    (snap, cracks): (PlaneSnap, Cracks),
    fixed: &[VertexId],
    since: Instant,
) -> Result<Incised> {
    use blade::Cutting as _;
    let pieces = polyline_pieces(mesh, polylines, cracks)?;
    let (planes, anchors) = polyline::walked_planes_and_anchors(mesh, polylines);
    if planes.is_empty() || !(snap.fraction > 0.0) {
        return incise_snapped_surface(mesh, state, &pieces, 0.0, since, &[]);
    }
    let mut kept: Vec<VertexId> = fixed.iter().chain(&anchors).copied().collect();
    kept.sort_unstable();
    kept.dedup();
    // A walk's piece lies on its step's plane, so the plane nearest a crossing (or a
    // vertex the crossing merged into) is that piece's.
    let plane_at = |p: &nalgebra::Point3<f64>| {
        planes.iter().min_by(|a, b| {
            a.signed_distance(p)
                .abs()
                .total_cmp(&b.signed_distance(p).abs())
        })
    };
    let lost = std::cell::Cell::new(false);
    let cross = |m: &Mesh, _: &[nalgebra::Point3<f64>], moved: &[VertexId]| {
        // Before any move the walks are the ones already found.
        if moved.is_empty() {
            return (pieces.clone(), 0.0);
        }
        polyline_pieces(m, polylines, cracks).map_or_else(
            |_| {
                lost.set(true);
                (Vec::new(), 0.0)
            },
            |found| (found, 0.0),
        )
    };
    let admits = |m: &Mesh,
                  x: &[nalgebra::Point3<f64>],
                  v: VertexId,
                  target: nalgebra::Point3<f64>,
                  moved: &dyn Fn(VertexId) -> bool| {
        plane_at(&target)
            .is_some_and(|plane| surface_snap::plane_admits(m, x, v, moved, plane, snap))
    };
    let offset = |x: &[nalgebra::Point3<f64>], v: VertexId| {
        plane_at(&x[v.index()]).map(|plane| plane.signed_distance(&x[v.index()]))
    };
    let rest = mesh.positions().to_vec();
    let (moved_pieces, _, snapped) = surface_snap::snap_and_cross_by(
        mesh,
        &rest,
        snap,
        &kept,
        surface_snap::CutBy {
            cross: &cross,
            admits: &admits,
            offset: &offset,
            normal: &|p| plane_at(p).map(|plane| plane.normal()),
        },
    );
    if lost.get() {
        for m in snapped.iter().rev() {
            mesh.restore_vertex_texture(m.vertex, m.position, m.uv.as_ref());
        }
        return incise_snapped_surface(mesh, state, &pieces, 0.0, since, &[]);
    }
    incise_snapped_else_unsnapped(mesh, state, &moved_pieces, 0.0, since, &snapped, &|_| {
        (pieces.clone(), 0.0)
    })
}

/// [`incise_snapped_surface`]; where the snapped pieces cannot be cut, the moves are
/// undone and the pieces `unsnapped` finds on the mesh as it was are cut instead
/// (snapping is an improvement, never a condition, as for a material-space cut).
#[allow(clippy::too_many_arguments)]
fn incise_snapped_else_unsnapped(
    mesh: &mut Mesh,
    state: &mut CutterState,
    pieces: &[Piece],
    deviation: f64,
    since: Instant,
    snapped: &[snap::Snapped],
    unsnapped: &dyn Fn(&Mesh) -> (Vec<Piece>, f64),
) -> Result<Incised> {
    match incise_snapped_surface(mesh, state, pieces, deviation, since, snapped) {
        Err(_) if !snapped.is_empty() => {
            let (pieces, deviation) = unsnapped(mesh);
            incise_snapped_surface(mesh, state, &pieces, deviation, since, &[])
        }
        done => done,
    }
}

/// Cut `mesh` along straight pieces between surface points (a surface cut's pieces, after
/// the vertices in `snapped` were moved onto the cut) and open the crack; on error the
/// moved vertices are put back where they were, so the mesh is as it was before the
/// snapping too. `deviation` is the crack's distance from the cut in the source's own
/// space, `since` when the source began (its locate time is the incision's).
fn incise_snapped_surface(
    mesh: &mut Mesh,
    state: &mut CutterState,
    pieces: &[Piece],
    deviation: f64,
    since: Instant,
    snapped: &[snap::Snapped],
) -> Result<Incised> {
    let located = since.elapsed();
    let plan = surface::plan(mesh, pieces);
    let applied = apply::apply(mesh, &plan, &[], false).inspect_err(|_| {
        for m in snapped.iter().rev() {
            mesh.restore_vertex_texture(m.vertex, m.position, m.uv.as_ref());
        }
    })?;
    let triangulated = since.elapsed();
    let mut report = open_crack(
        mesh,
        state,
        &[],
        &plan,
        applied,
        snapped,
        since,
        [located, triangulated],
    );
    report.max_deviation = deviation;
    Ok(report)
}

/// The incision's last stages, once the crossed triangles are replaced: open the crack,
/// count the pieces, report, and restore the conditional Delaunay property.
#[allow(clippy::too_many_arguments)]
fn open_crack(
    mesh: &mut Mesh,
    state: &mut CutterState,
    paths: &[CutPath],
    plan: &plan::Plan,
    applied: apply::Applied,
    snapped: &[snap::Snapped],
    start: Instant,
    [located, triangulated]: [std::time::Duration; 2],
) -> Incised {
    // The piece labels must cover the new triangles before the crack opens, to be
    // updated by it (a replacement neither joins pieces nor splits them).
    state.pieces.label_appended(mesh);
    state.pieces.labels(mesh);
    let splits = separate::separate(mesh, &mut state.pieces, &applied.crack_vertices);
    let separated = start.elapsed();
    let mut report = report::build(
        mesh,
        paths,
        plan,
        applied,
        splits,
        snapped,
        [located, triangulated, separated],
    );
    report.pieces = state.pieces.count(mesh);
    // The conditional Delaunay property inside each original element (3.6): every
    // edge there that is not the crack is locally Delaunay. Snapping moved vertices
    // after the elements around them were triangulated, and a re-cut triangulates a
    // piece of an element on its own, so Lawson's flips restore it, never across the
    // crack or an element's own edges.
    let flips_started = Instant::now();
    // Within elements only, and across no bend (none is recorded).
    let flipped = mesh.lawson_flips(
        &report.delta.changed_triangles,
        FlipScope::WithinElements,
        0.0,
        &mut Vec::new(),
    );
    if !flipped.is_empty() {
        let changed = &mut report.delta.changed_triangles;
        changed.extend(flipped.iter().flatten());
        crate::sort::sort_by_whole_key(changed, |t| t.0);
        changed.dedup();
    }
    // The flips finish the conditional Delaunay triangulation: their time is the
    // triangulation's (it was counted in no phase, nor in the total).
    report.time_ms[1] += flips_started.elapsed().as_secs_f64() * 1e3;
    report
}
