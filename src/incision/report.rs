//! What the incision did: counts, pieces, the crack's deviation from the path, phase
//! times, and the [`MeshDelta`] that tells FEM what changed.

use std::time::Duration;

use super::apply::Applied;
use super::bounds::hull_deviation;
use super::plan::Plan;
use super::separate::Split;
use crate::curve::CutPath;
use crate::geometry::segment_distance;
use crate::mesh::{Mesh, MeshDelta, MovedVertex, NewVertex, TriangleId, VertexSource};

/// What the incision did: the pipeline makes its report from it (`crate::cut::CutReport`).
#[derive(Clone, Debug, Default)]
pub(crate) struct Incised {
    pub changed: bool,
    pub crossed_triangles: usize,
    pub new_triangles: usize,
    pub new_vertices: usize,
    /// The pieces after the cut: counted by the cutter's state, set by the stage once
    /// the report is built.
    pub pieces: usize,
    pub max_deviation: f64,
    pub crack_edges: usize,
    pub snapped_vertices: usize,
    /// Milliseconds: locate, triangulate, separate.
    pub time_ms: [f64; 3],
    pub delta: MeshDelta,
    /// The chordal tolerance the cut was made to (what the refinement's projection onto
    /// the path needs too); set by the stage once the report is built.
    pub tolerance: f64,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

pub(super) fn build(
    mesh: &Mesh,
    paths: &[CutPath],
    plan: &Plan,
    applied: Applied,
    splits: Vec<Split>,
    snapped: &[super::snap::Snapped],
    t: [Duration; 3],
) -> Incised {
    // The triangles the cut made are one run of ids above every older one: only the older
    // ones the splits and snaps touched need sorting (sorting the whole list was 1.6% of a punch's
    // instructions).
    let before = applied.triangles_before;
    let older = |t: &&TriangleId| t.index() < before;
    let crossed_triangles = applied.replaced.len();
    // Taken, not copied: the report owns what the replacement handed over.
    let mut changed: Vec<TriangleId> = applied.replaced;
    for s in &splits {
        changed.extend(s.triangles.iter().filter(older));
    }
    for m in snapped {
        changed.extend(mesh.triangles_around(m.vertex).iter().filter(older));
    }
    crate::sort::sort_by_whole_key(&mut changed, |t| t.0);
    changed.dedup();
    changed.extend((before..mesh.triangle_count()).map(|i| TriangleId(i as u32)));
    let mut new_vertices = applied.sources;
    for s in &splits {
        new_vertices.push(NewVertex {
            id: s.copy,
            source: VertexSource::SplitFrom { from: s.from },
        });
    }
    new_vertices.sort_by_key(|n| n.id);
    let max_deviation = max_deviation(plan, paths);
    Incised {
        changed: !changed.is_empty(),
        crossed_triangles,
        new_triangles: mesh.triangle_count() - applied.triangles_before,
        new_vertices: mesh.vertex_count() - applied.vertices_before,
        pieces: 0,
        max_deviation,
        crack_edges: applied.crack_edges,
        snapped_vertices: snapped.len(),
        time_ms: [ms(t[0]), ms(t[1] - t[0]), ms(t[2] - t[1])],
        tolerance: 0.0,
        delta: MeshDelta {
            changed_triangles: changed,
            triangles_before: applied.triangles_before,
            vertices_before: applied.vertices_before,
            new_vertices,
            moved_vertices: snapped
                .iter()
                .map(|m| MovedVertex {
                    id: m.vertex,
                    corners: m.corners,
                    bary: m.bary,
                    normal_offset: m.normal_offset,
                })
                .collect(),
            smoothed_vertices: Vec::new(),
        },
    }
}

/// The crack's largest distance from the path: over every chord, at seventeen samples of
/// its stretch of path and the polyline corners it passes ([`chord_straying`]), over
/// the stretches that collapsed to one point (`Plan::collapsed`), and over the tip stubs
/// dropped before planning (`Plan::stub_reach`). A chord whose bound is no more than the largest found so far
/// cannot raise it: taken from the largest bound down, the samples stop there (the
/// punch's report took a fifth less in a scratch harness). The result is the
/// largest sample of all, whatever the bounds, so long as each bounds its chord's
/// samples: a chord's control-point bound (`hull_deviation`), or the one the plan found
/// for its stretch between the path's own points there, widened by how far the chord's
/// ends lie from those (a point's distance from a segment moves by at most as much as
/// the segment's ends; the plan has it for 135 of the punch's 146 chords, and not
/// computing those again here was 1.3% of its instructions).
fn max_deviation(plan: &Plan, paths: &[CutPath]) -> f64 {
    let ends = |c: &super::plan::Chord| (plan_point(plan, c.from), plan_point(plan, c.to));
    let mut order: Vec<(f64, usize)> = plan
        .chords
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let (a, b) = ends(c);
            let bound = match c.bound {
                Some(known) => Some(
                    known.deviation + (a - known.ends[0]).norm().max((b - known.ends[1]).norm()),
                ),
                None => paths
                    .get(c.path)
                    .and_then(|path| hull_deviation(path, c.g0, c.g1, &a, &b)),
            };
            (bound.unwrap_or(f64::INFINITY), k)
        })
        .collect();
    order.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut worst = plan.collapsed.iter().fold(plan.stub_reach, |w, c| {
        let (a, b) = ends(c);
        w.max(chord_straying(&paths[c.path], c, &a, &b))
    });
    for (bound, k) in order {
        if bound <= worst {
            break;
        }
        let c = &plan.chords[k];
        let (a, b) = ends(c);
        worst = worst.max(chord_straying(&paths[c.path], c, &a, &b));
    }
    worst
}

/// Samples a chord's stretch of path is measured at, between its ends.
const STRAYING_SAMPLES: usize = 16;

/// The farthest point of a chord's stretch is searched for until no piece of the stretch
/// can lie further than this fraction beyond the farthest found.
const STRAYING_ACCURACY: f64 = 1e-3;

/// A bound within this much of the farthest distance found, relative to the chord's
/// coordinates, is rounding: a straight stretch along its chord is not split.
const STRAYING_ROUNDING: f64 = 1e-12;

/// At most this many pieces a chord's stretch is split into by that search (a smooth
/// stretch needs a few; the bound keeps a pathological one cheap).
const STRAYING_SPLITS: usize = 64;

/// How far chord `c` from `a` to `b` strays from its stretch of `path`: the farthest
/// point of the stretch, to [`STRAYING_ACCURACY`]. Seventeen samples and every polyline
/// corner the chord passes (the plan drops the corners a freehand stroke's chord need
/// not keep, and the farthest of them is where such a chord strays most) start it; then
/// each piece between them whose control points ([`hull_deviation`]) could lie further
/// than the farthest found is halved and measured at its middle. The samples alone fell
/// up to 1.6% short of the crack's distance from the path at a cubic's sharp turn (a
/// proptest sampling the path 256 times a segment).
fn chord_straying(
    path: &CutPath,
    c: &super::plan::Chord,
    a: &nalgebra::Point2<f64>,
    b: &nalgebra::Point2<f64>,
) -> f64 {
    let at = |g: f64| segment_distance(a, b, &path.point_at(g));
    let (lo, hi) = (c.g0.min(c.g1), c.g0.max(c.g1));
    let mut marks: smallvec::SmallVec<[f64; 32]> = (0..=STRAYING_SAMPLES)
        .map(|i| lo + (hi - lo) * i as f64 / STRAYING_SAMPLES as f64)
        .collect();
    let mut corner = lo.floor() + 1.0;
    while corner < hi {
        marks.push(corner);
        corner += 1.0;
    }
    marks.sort_unstable_by(f64::total_cmp);
    let mut worst = marks.iter().map(|&g| at(g)).fold(0.0, f64::max);
    // Each piece lies on one segment: the corners are among the marks.
    let mut pieces: smallvec::SmallVec<[(f64, f64); 32]> = marks
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| (w[0], w[1]))
        .collect();
    // Rounding: a straight stretch's bound is a few ulps of its coordinates, not zero.
    let rounding = STRAYING_ROUNDING * (a.coords.amax() + b.coords.amax() + (b - a).norm());
    let mut splits = 0;
    while let Some((x0, x1)) = pieces.pop() {
        let Some(bound) = hull_deviation(path, x0, x1, a, b) else {
            continue;
        };
        let middle = 0.5 * (x0 + x1);
        if !(bound > worst * (1.0 + STRAYING_ACCURACY) + rounding)
            || splits == STRAYING_SPLITS
            || !(middle > x0 && middle < x1)
        {
            continue;
        }
        splits += 1;
        worst = worst.max(at(middle));
        pieces.push((x0, middle));
        pieces.push((middle, x1));
    }
    worst
}

fn plan_point(plan: &Plan, i: usize) -> nalgebra::Point2<f64> {
    plan.points
        .get(i)
        .map_or_else(nalgebra::Point2::origin, |p| p.point)
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use proptest::prelude::*;

    use super::{chord_straying, max_deviation, plan_point};
    use crate::curve::CutPath;
    use crate::incision::plan::Plan;
    use crate::incision::{intersect, locate, plan, snap};
    use crate::mesh::Mesh;

    /// The largest of every chord's seventeen samples, with no bound to stop early.
    fn every_sample(plan: &Plan, paths: &[CutPath]) -> f64 {
        plan.chords
            .iter()
            .map(|c| {
                let (a, b) = (plan_point(plan, c.from), plan_point(plan, c.to));
                chord_straying(&paths[c.path], c, &a, &b)
            })
            .chain(plan.collapsed.iter().map(|c| {
                let (a, b) = (plan_point(plan, c.from), plan_point(plan, c.to));
                chord_straying(&paths[c.path], c, &a, &b)
            }))
            .fold(plan.stub_reach, f64::max)
    }

    /// The plan of a cut as `Mesh::cut` makes it (snapped when `snap` is positive).
    fn plan_of(mesh: &mut Mesh, paths: &[CutPath], snap_fraction: f64) -> Option<Plan> {
        let mut grid = crate::incision::broad_phase::BroadPhase::build(mesh);
        let tolerance = 0.025 * grid.length_scale();
        let mut crossings = locate::Crossings::find(mesh, &grid, paths);
        let mut events = locate::events(mesh, &grid, paths, &crossings, &[]).ok()?;
        let crosses = intersect::path_crossings(paths, tolerance);
        if snap_fraction > 0.0 {
            let branch: Vec<_> = crosses.iter().map(|c| c.point).collect();
            let snapped = snap::snap(mesh, &mut grid, paths, &events, snap_fraction, &branch, &[]);
            if !snapped.is_empty() {
                let on_path: Vec<_> = snapped.iter().map(|s| s.vertex).collect();
                let moved: Vec<_> = snapped.iter().map(|s| (s.vertex, s.on_path)).collect();
                crossings.refresh_around(mesh, paths, &moved);
                events = locate::events(mesh, &grid, paths, &crossings, &on_path).ok()?;
            }
        }
        let stub_reach = locate::settle(mesh, paths, &mut events, tolerance);
        plan::plan(
            mesh,
            paths,
            &events,
            &crosses,
            tolerance,
            crate::incision::CurvatureRule::AfterSubdivision,
        )
        .ok()
        .map(|plan| Plan { stub_reach, ..plan })
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: ProptestConfig::default().cases.max(256),
            ..ProptestConfig::default()
        })]

        /// The report's deviation is the largest sample of all: the chords' bounds, the
        /// plan's widened ones among them, bound their samples, so stopping at them
        /// changes nothing.
        #[test]
        fn the_deviation_is_the_largest_sample_of_every_chord(
            n in 3usize..14,
            kind in 0usize..3,
            c in proptest::collection::vec(-0.2f64..1.2, 8),
            radius in 0.02f64..0.6,
            snap_fraction in prop_oneof![Just(0.0), Just(0.3)],
        ) {
            let p = |i: usize| Point2::new(c[2 * i], c[2 * i + 1]);
            let path = match kind {
                0 => CutPath::cubic(p(0), p(1), p(2), p(3)),
                1 => CutPath::circle(p(0), radius),
                _ => CutPath::polyline(&[p(0), p(1), p(2), p(3)]),
            };
            let Ok(path) = path else { return Ok(()) };
            let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
            let paths = [path];
            if let Some(plan) = plan_of(&mut mesh, &paths, snap_fraction) {
                prop_assert_eq!(
                    max_deviation(&plan, &paths).to_bits(),
                    every_sample(&plan, &paths).to_bits()
                );
            }
        }
    }
}
