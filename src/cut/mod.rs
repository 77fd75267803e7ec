//! The cut (METHOD.md §1-2, DESIGN.md's data flow): locate the path's crossings with the
//! mesh, plan each crossed triangle's points and incision segments, re-triangulate each by
//! the conditional Delaunay triangulation, and separate the two sides of the crack.
//!
//! Uses the mesh's public edits and crate-internal broad phase; the curve module for the
//! path; the delaunay module per triangle. Knows nothing of FEM or the simulation: what
//! changed is reported in a [`MeshDelta`].

mod apply;
mod intersect;
mod locate;
mod plan;
mod project;
mod report;
mod separate;
mod snap;

pub use report::{CutPhaseTimes, CutReport};

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::Result;
use crate::curve::CutPath;
use crate::mesh::{FlipScope, Mesh, VertexId};
use crate::refine::RefineOptions;

/// How a cut is made.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CutOptions {
    /// Largest distance, in material units, allowed between the path and the crack's
    /// straight edges inside a triangle; `None` takes 5% of the original elements' mean
    /// edge length (from their areas, which cuts never change, so the default is the
    /// same for every cut of a sheet and after a snapshot is reloaded).
    pub chordal_tolerance: Option<f64>,
    /// Node snapping: a crossing closer than this fraction of its edge's length to one
    /// end moves that (interior) vertex onto the path instead of making a sliver; 0 turns
    /// it off. See docs/method.md for the measured effect.
    pub snap_fraction: f64,
    /// The thesis's curvature-point rule (3.1.2): where the chord between a triangle's two
    /// crossings is longer than the segment between the crossed edges' midpoints, add the
    /// path's point of largest curvature inside the triangle.
    pub curvature_points: bool,
    /// The bisection optimisation run after the crack opens, on the triangles the cut
    /// changed (METHOD.md §3); `None` leaves the cut's triangles as they are.
    pub refine: Option<RefineOptions>,
}

impl Default for CutOptions {
    fn default() -> Self {
        CutOptions {
            chordal_tolerance: None,
            snap_fraction: 0.3,
            curvature_points: true,
            refine: Some(RefineOptions::default()),
        }
    }
}

impl CutOptions {
    fn validate(&self) -> Result<()> {
        if let Some(t) = self.chordal_tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return Err(crate::Error::field(
                "chordal_tolerance",
                format!("must be positive and finite, got {t}"),
            ));
        }
        if let Some(r) = &self.refine {
            r.validate().map_err(|e| e.within("refine"))?;
        }
        Ok(())
    }
}

impl Mesh {
    /// Cut the mesh along `path`, given in material coordinates (the rest (x, y)).
    ///
    /// Every triangle the path crosses is re-triangulated with the incision as constraint
    /// segments and the crack is opened: its vertices are duplicated, each side keeping its
    /// own copy. A path that misses the sheet changes nothing (`changed` is false). On
    /// error the mesh is left exactly as it was.
    pub fn cut(&mut self, path: &CutPath, options: &CutOptions) -> Result<CutReport> {
        self.cut_all(std::slice::from_ref(path), options)
    }

    /// Cut along several paths at once; where they cross, inside a triangle or on an edge,
    /// the crack branches there.
    pub fn cut_all(&mut self, paths: &[CutPath], options: &CutOptions) -> Result<CutReport> {
        self.cut_all_keeping(paths, options, &[])
    }

    /// [`Mesh::cut_all`] that never moves the vertices in `fixed` in rest space: node
    /// snapping and the refinement's smoothing leave them where they are (a simulation
    /// passes its pinned vertices, whose place the user set). Ids past the mesh are
    /// ignored.
    pub fn cut_all_keeping(
        &mut self,
        paths: &[CutPath],
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        let mut fixed = fixed.to_vec();
        fixed.sort_unstable();
        fixed.dedup();
        self.cut_all_fixed(paths, options, &fixed)
    }

    /// The cut, with `fixed` sorted.
    fn cut_all_fixed(
        &mut self,
        paths: &[CutPath],
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        options.validate()?;
        let start = Instant::now();
        // The broad phase's length scale is about twice the original elements' mean
        // edge: a cheap measure of the local edge length that no cut changes.
        let scale = self.broad_phase().length_scale();
        let tolerance = options.chordal_tolerance.unwrap_or(0.025 * scale);
        let mut crossings = locate::Crossings::find(self, paths);
        let mut events = locate::events(self, paths, &crossings, &[])?;
        // Where the paths cross themselves or each other: the crack branches there, so a
        // snap must keep its edges clear of these points, and the plan needs them.
        let crosses = intersect::path_crossings(paths, tolerance);
        let snapped = if options.snap_fraction > 0.0 {
            let branch_points: Vec<_> = crosses.iter().map(|c| c.point).collect();
            snap::snap(
                self,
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
            crossings.refresh_around(self, paths, &moved);
            events = match locate::events(self, paths, &crossings, &on_path) {
                Ok(e) => e,
                Err(e) => {
                    snap::unsnap(self, &snapped);
                    return Err(e);
                }
            };
        }
        locate::settle(self, paths, &mut events, tolerance);
        let located = start.elapsed();
        let applied = plan::plan(
            self,
            paths,
            &events,
            &crosses,
            tolerance,
            options.curvature_points,
        )
        .and_then(|plan| {
            apply::apply(self, &plan, paths, !snapped.is_empty()).map(|applied| (plan, applied))
        });
        let (plan, applied) = match applied {
            Ok(done) => done,
            Err(e) => {
                snap::unsnap(self, &snapped);
                if snapped.is_empty() {
                    return Err(e);
                }
                // Snapping is an improvement, never a condition: if the snapped geometry
                // cannot be triangulated, cut the mesh as it was.
                return self.cut_all_fixed(
                    paths,
                    &CutOptions {
                        snap_fraction: 0.0,
                        ..*options
                    },
                    fixed,
                );
            }
        };
        let triangulated = start.elapsed();
        // The piece labels must exist before the crack opens, to be updated by it.
        self.piece_labels();
        let splits = separate::separate(self, &applied.crack_vertices);
        let separated = start.elapsed();
        let mut report = report::build(
            self,
            paths,
            &plan,
            applied,
            splits,
            &snapped,
            [located, triangulated, separated],
        );
        // The conditional Delaunay property inside each original element (3.6): every
        // edge there that is not the crack is locally Delaunay. Snapping moved vertices
        // after the elements around them were triangulated, and a re-cut triangulates a
        // piece of an element on its own, so Lawson's flips restore it, never across the
        // crack or an element's own edges.
        let flipped = self.lawson_flips(&report.delta.changed_triangles, FlipScope::WithinElements);
        if !flipped.is_empty() {
            let changed = &mut report.delta.changed_triangles;
            changed.extend(flipped.iter().flatten());
            radsort::sort_by_key(changed, |t| t.0);
            changed.dedup();
        }
        if let Some(refine) = options.refine.as_ref().filter(|_| report.changed) {
            let projector = project::Projector::new(paths, tolerance);
            let crack_point = |a, b| projector.between(a, b);
            let refined = self.refine_with(
                &report.delta.changed_triangles,
                refine,
                Some(&crack_point),
                fixed,
            )?;
            report.absorb_refinement(self, refined);
        }
        report.time_ms.total = start.elapsed().as_secs_f64() * 1e3;
        Ok(report)
    }

    /// Build the cutter's broad-phase index now instead of on the first cut, so the
    /// first cut in a frame costs no more than the others. Edits keep it up to date.
    pub fn prepare_for_cutting(&mut self) {
        self.broad_phase();
        self.piece_labels();
    }

    /// Mean edge length in rest space (0 for a mesh without edges).
    pub fn mean_edge_length(&self) -> f64 {
        if self.edge_count() == 0 {
            return 0.0;
        }
        let p = self.positions();
        self.edges()
            .iter()
            .map(|e| (p[e.vertices[1].index()] - p[e.vertices[0].index()]).norm())
            .sum::<f64>()
            / self.edge_count() as f64
    }
}
