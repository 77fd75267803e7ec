//! The cut, as a user makes it (docs/method.md §1-3, docs/architecture.md): one pipeline that
//! runs the stages in order and times them — the incision (`crate::incision`: locate the
//! path's crossings, plan and triangulate each crossed triangle by the conditional
//! Delaunay triangulation, open the crack), then the bisection optimisation
//! (`crate::refine`) on the triangles the incision changed. No stage calls another; this
//! module is the only one that knows both. A simulation adds the incremental assembly
//! (`Simulation::cut`).
//!
//! What changed is reported in a [`crate::mesh::MeshDelta`], the mesh's change record.

mod cutter;
mod report;
mod surface;

pub use cutter::Cutter;
pub use report::{CutPhaseTimes, CutReport};

use serde::{Deserialize, Serialize};

use crate::Result;
use crate::curve::CutPath;
use crate::incision::{CurvatureRule, Incision};
use crate::mesh::Mesh;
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
    /// it off; in [0, 0.5) (a cut with another is refused, naming `snap_fraction`). See
    /// docs/method.md for the measured effect.
    pub snap_fraction: f64,
    /// Let node snapping move a vertex whose star is curved (a vertex of a curved
    /// surface, not of a flat region) along its crossed edge onto the cut (a blade's
    /// plane, a stroke chord's, a texture-space path), as it moves a flat star's: the
    /// crack then keeps the flat sheet's element quality beside such vertices (a
    /// crossing a hundredth of an edge from one makes a sliver otherwise), at the price
    /// of the surface near each moved vertex: its star's other triangles turn, which on
    /// a curved star would change the rest area, so the vertex is lifted off its star
    /// by the least offset that keeps the star's area, within the cut's plane (a
    /// texture-space path's along a star triangle's normal), no further than the star
    /// bends; the rest area stays to rounding (docs/method.md §1 measures the quality,
    /// the area and the lifts); no star triangle's texture folds. The refinement of a
    /// plane's cut then also flips a cap (a triangle whose apex lies within a hundredth
    /// of its long edge) away across a bend, which moves the surface by no more than its
    /// height, giving the area it changes back by lifting a vertex near it, and smooths
    /// curved stars, lifted the same way. Off by default, so the vertices of a model's
    /// curved surface stay where its author put them (a scanned part's, a character's
    /// skinned ones); a curved star's crack then keeps its slivers. Blades, screen
    /// strokes and texture-space
    /// paths (`Mesh::cut_blade`, `Simulation::cut_blade`, `Simulation::cut_screen` on a
    /// surface that is not a height field, every cut made with a
    /// [`crate::curve::Blade`], and `Mesh::cut_uv`, `Simulation::cut_uv`).
    pub snap_curved_stars: bool,
    /// The thesis's curvature-point rule (3.1.2): where the chord between a triangle's two
    /// crossings is longer than the segment between the crossed edges' midpoints, add the
    /// path's point of largest curvature inside the triangle.
    pub curvature_points: bool,
    /// With `curvature_points`, apply the thesis's rule as it states it: the chord
    /// against the segment between the midpoints of the two edges it crosses, whether or
    /// not the chordal subdivision added points in the triangle. Off by default: the
    /// crate then compares the chord with the triangle's shortest half-edge and adds the
    /// point only where the subdivision added none (docs/method.md; the two are measured
    /// side by side in docs/thesis-comparison.md).
    pub thesis_curvature_rule: bool,
    /// The bisection optimisation run after the crack opens, on the triangles the cut
    /// changed (docs/method.md §3); `None` leaves the cut's triangles as they are.
    pub refine: Option<RefineOptions>,
}

impl Default for CutOptions {
    fn default() -> Self {
        CutOptions {
            chordal_tolerance: None,
            snap_fraction: 0.3,
            snap_curved_stars: false,
            curvature_points: true,
            thesis_curvature_rule: false,
            refine: Some(RefineOptions::default()),
        }
    }
}

impl CutOptions {
    pub(crate) fn validate(&self) -> Result<()> {
        if let Some(t) = self.chordal_tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return Err(crate::Error::field(
                "chordal_tolerance",
                format!("must be positive and finite, got {t}"),
            ));
        }
        if !(self.snap_fraction >= 0.0 && self.snap_fraction < 0.5) {
            return Err(crate::Error::field(
                "snap_fraction",
                format!(
                    "must lie in [0, 0.5) (a crossing nearer one end than the other), got {}",
                    self.snap_fraction
                ),
            ));
        }
        if let Some(r) = &self.refine {
            r.validate().map_err(|e| e.within("refine"))?;
        }
        Ok(())
    }

    /// The snapping a blade's or a stroke's planes take from the options.
    pub(crate) fn plane_snap(&self) -> crate::incision::PlaneSnap {
        crate::incision::PlaneSnap {
            fraction: self.snap_fraction,
            curved_stars: self.snap_curved_stars,
        }
    }

    /// The incision stage's share of the options.
    fn incision(&self) -> Incision {
        Incision {
            chordal_tolerance: self.chordal_tolerance,
            snap_fraction: self.snap_fraction,
            curvature_rule: match (self.curvature_points, self.thesis_curvature_rule) {
                (false, _) => CurvatureRule::Off,
                (true, false) => CurvatureRule::AfterSubdivision,
                (true, true) => CurvatureRule::Thesis,
            },
        }
    }
}

impl Mesh {
    /// Cut the mesh along `path`, given in material coordinates (the rest (x, y)).
    ///
    /// Every triangle the path crosses is re-triangulated with the incision as constraint
    /// segments and the crack is opened: its vertices are duplicated, each side keeping its
    /// own copy. A path that misses the sheet changes nothing (`changed` is false). On
    /// error the mesh is left exactly as it was.
    ///
    /// A call builds the cutter's broad phase and piece count for this one cut (a pass
    /// over the mesh); to cut a mesh again and again, keep a [`Cutter`] beside it, which
    /// keeps both up to date, so each cut costs what its path crosses.
    pub fn cut(&mut self, path: &CutPath, options: &CutOptions) -> Result<CutReport> {
        Cutter::new().cut(self, path, options)
    }

    /// Cut along several paths at once; where they cross, inside a triangle or on an edge,
    /// the crack branches there. See [`Mesh::cut`].
    pub fn cut_all(&mut self, paths: &[CutPath], options: &CutOptions) -> Result<CutReport> {
        Cutter::new().cut_all(self, paths, options)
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
