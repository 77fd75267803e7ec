//! Bisection optimisation (ACDM, docs/method.md §3, thesis Algorithm 1): after a cut, every
//! triangle with aspect ratio above `d` whose area ratio is above a floor is refined by
//! longest-edge bisection, conformally (the neighbour across the split edge is split too),
//! with local Delaunay flips before the first split and after each, until no such
//! triangle remains.
//!
//! Built on the mesh's edits only (`insert_vertex_on_edge`, an in-element edge flip); knows
//! nothing of the cut except which triangles to start from, nor of FEM: what changed is
//! returned so the caller can extend its [`crate::MeshDelta`].

mod bent_flips;
mod crack_slide;
mod lepp;

pub(crate) use lepp::CrackPoint;

/// Where the surface may bend near the crack, a flip across two original elements that
/// do not lie in one plane may move it by this fraction of the flipped edge: a cap's
/// height, a small part of what a snapped vertex's slide moves it (docs/method.md §1);
/// the area it changes is given back.
const BEND_OF_FLIP: f64 = 1e-2;
mod smooth;

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::mesh::{Mesh, QualityReport, TriangleId, VertexId};
use crate::{Error, Result};

/// How refinement runs.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefineOptions {
    /// Triangles with aspect ratio l_max / l_min above this are refined (thesis: d = 3).
    pub max_aspect_ratio: f64,
    /// ... unless their area ratio (area over the original element's) is at or below this
    /// floor (thesis: 3%). It bounds the depth of refinement: each bisection halves an
    /// area. 0 removes the floor, leaving `max_splits_per_triangle` as the only bound.
    pub min_area_ratio: f64,
    /// Restore the Delaunay property by edge flips, never across a crack: first over the
    /// edges of the handed-in triangles (the cut triangulates each crossed triangle on
    /// its own, so edges between them may be far from Delaunay), then around each new
    /// vertex. Across two original elements only where both triangles lie in one plane
    /// (a flat sheet or a flat region of a surface), where a flip keeps the rest surface.
    pub delaunay_flips: bool,
    /// Bisect crack edges too (the thesis: "cut edges stay cut edges", split on both
    /// sides). The new crack vertex then lies on the crack's chord, within the chordal
    /// tolerance of the path but not on it; off by default, so every crack vertex stays
    /// exactly on the path (docs/method.md measures both).
    pub split_crack_edges: bool,
    /// Hard bound on the work: at most this many bisections per triangle handed in
    /// (at least 64 in all). Reaching it is reported, never silent.
    pub max_splits_per_triangle: usize,
    /// Sweeps of smoothing after the bisections (beyond the thesis): each free vertex of
    /// the refined region moves to its neighbours' centroid when that lowers its star's
    /// worst aspect ratio. Outline and fixed vertices stay; a crack vertex moves only
    /// along its path, when the cut knows it, where a short crack edge leaves a sliver
    /// (once, before the sweeps); 0 turns both off; at most [`MAX_SMOOTHING_SWEEPS`].
    pub smoothing_sweeps: usize,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            max_aspect_ratio: 3.0,
            min_area_ratio: 0.03,
            delaunay_flips: true,
            split_crack_edges: false,
            max_splits_per_triangle: 16,
            smoothing_sweeps: 3,
        }
    }
}

/// Most smoothing sweeps allowed: each sweep only looks where the last one moved, and in
/// the scenarios a third sweep rarely moves anything, so this is a bound on the work,
/// not a setting anyone needs.
pub const MAX_SMOOTHING_SWEEPS: usize = 64;

impl RefineOptions {
    pub(crate) fn validate(&self) -> Result<()> {
        if !(self.max_aspect_ratio.is_finite() && self.max_aspect_ratio >= 1.0) {
            return Err(Error::field(
                "max_aspect_ratio",
                format!(
                    "must be finite and at least 1, got {}",
                    self.max_aspect_ratio
                ),
            ));
        }
        if self.smoothing_sweeps > MAX_SMOOTHING_SWEEPS {
            return Err(Error::field(
                "smoothing_sweeps",
                format!(
                    "must be at most {MAX_SMOOTHING_SWEEPS}, got {}",
                    self.smoothing_sweeps
                ),
            ));
        }
        if !(self.min_area_ratio >= 0.0 && self.min_area_ratio < 1.0) {
            return Err(Error::field(
                "min_area_ratio",
                format!("must lie in [0, 1), got {}", self.min_area_ratio),
            ));
        }
        Ok(())
    }
}

/// Why refinement left an ill-shaped triangle in place.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RefineLimits {
    /// Ill-shaped triangles at or below the area-ratio floor (left as the thesis does).
    pub below_area_floor: usize,
    /// Other ill-shaped triangles left: their longest-edge path ends on a crack edge that
    /// cannot be split on its path (an earlier cut's crack, or a split that would fold a
    /// child) and `split_crack_edges` is off; or the budget ran out first.
    pub blocked_by_crack: usize,
    /// Whether the split budget (`max_splits_per_triangle`) ran out.
    pub budget_exhausted: bool,
    /// Whether an edit was refused (the mesh is valid: each edit is all or nothing).
    pub edit_refused: bool,
}

/// What refinement did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefineReport {
    /// Edges bisected (a crack edge split on both sides counts once).
    pub splits: usize,
    /// Delaunay flips made.
    pub flips: usize,
    /// Quality of the handed-in triangles before refinement.
    pub before: QualityReport,
    /// Quality of the same region after: the handed-in triangles' slots and every
    /// triangle refinement created.
    pub after: QualityReport,
    /// Why ill-shaped triangles remain, if any do.
    pub limits: RefineLimits,
    /// Wall time, milliseconds.
    pub time_ms: f64,
    /// Triangle slots refinement rewrote (split or flipped) or whose rest shape smoothing
    /// changed, in id order; slots at or above the triangle count before refinement are
    /// new.
    pub changed_triangles: Vec<TriangleId>,
    /// Vertices refinement created, in id order: each the midpoint of an edge (of a crack
    /// edge: the path point between its ends), or a copy
    /// of such a midpoint on the other side of a crack.
    pub new_vertices: Vec<RefinedVertex>,
    /// Vertices smoothing moved in rest space, in the order moved (after every new
    /// vertex was made: their corners may be new vertices). Their stars are in
    /// `changed_triangles`.
    pub moved_vertices: Vec<crate::mesh::MovedVertex>,
}

/// A vertex made by bisection.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RefinedVertex {
    /// Its id.
    pub id: VertexId,
    /// The ends of the edge it bisects (for a copy across a crack: its own side's twin
    /// of the edge).
    pub ends: [VertexId; 2],
    /// The first copy when this vertex is the other side of a split crack edge.
    pub copy_of: Option<VertexId>,
    /// For a crack edge split at its path point rather than its midpoint: the corners of
    /// its own side's triangle before the split and the point's barycentric coordinates
    /// over them, in rest space. A simulation places the new vertex in the deformed sheet
    /// by these, not at the chord's midpoint, so it starts unstrained; each copy in its
    /// own side's deformation, as the sides of an open crack have moved apart.
    pub on_path_at: Option<([VertexId; 3], [f64; 3])>,
}

impl Mesh {
    /// Refine the listed triangles (and whatever conformity pulls in) by the bisection
    /// optimisation. The mesh stays conformal after every split; refinement never fails
    /// half-way: an edit it cannot make stops it and is reported in
    /// [`RefineLimits::edit_refused`].
    pub fn refine(
        &mut self,
        triangles: &[TriangleId],
        options: &RefineOptions,
    ) -> Result<RefineReport> {
        self.refine_with(triangles, options, None, &[], false)
    }

    /// As [`Mesh::refine`]; `crack_point` says where on its path a crack edge is to be
    /// split (the cut knows its paths), so crack edges are split on the path instead of
    /// being left whole. Smoothing never moves the vertices in `fixed` (sorted). With
    /// `bends` (a cut that lets snapping change the surface near the crack) the surface
    /// may change a little there: a cap is flipped away across two original elements
    /// that do not lie in one plane ([`BEND_OF_FLIP`]), and smoothing moves the vertices
    /// of curved stars within their stars; both keep the rest area (a moved vertex is
    /// lifted to keep its star's, and the area a flip changed is given back by lifting
    /// a vertex near it, src/refine/bent_flips.rs).
    pub(crate) fn refine_with(
        &mut self,
        triangles: &[TriangleId],
        options: &RefineOptions,
        crack_point: Option<CrackPoint>,
        fixed: &[VertexId],
        bends: bool,
    ) -> Result<RefineReport> {
        options.validate()?;
        if let Some(t) = triangles
            .iter()
            .find(|t| t.index() >= self.triangle_count())
        {
            return Err(Error::NoSuchItem {
                kind: "triangle",
                id: t.0,
                count: self.triangle_count(),
            });
        }
        let start = Instant::now();
        let before = self.quality_of(triangles);
        let triangles_before = self.triangle_count();
        let bend = if bends { BEND_OF_FLIP } else { 0.0 };
        let mut outcome = lepp::refine(self, triangles, options, crack_point, bend);
        let mut region: Vec<TriangleId> = triangles.to_vec();
        region.extend((triangles_before..self.triangle_count()).map(TriangleId::from_index));
        region.sort_unstable();
        region.dedup();
        // Crack vertices slide along the path first, so smoothing then sees the stars
        // round them as they will stay.
        let mut moved_vertices = Vec::new();
        if let Some(crack) = crack_point {
            let slid = crack_slide::slide_crack_vertices(self, &region, options, fixed, crack);
            outcome.changed.extend_from_slice(&slid.changed);
            moved_vertices = slid.moved;
        }
        let smoothed = smooth::smooth(self, &region, options, fixed, bends);
        moved_vertices.extend(smoothed.moved);
        outcome.changed.extend_from_slice(&smoothed.changed);
        // Last, so the stars it measures are the ones that stay.
        let given_back = bent_flips::give_back(self, &outcome.bent_flips, &region, options, fixed);
        moved_vertices.extend(given_back.moved);
        outcome.changed.extend_from_slice(&given_back.changed);
        outcome.changed.sort_unstable();
        outcome.changed.dedup();
        // Counted after smoothing, which may lift a triangle out of the list (it never
        // adds one above the floor: see smooth.rs).
        lepp::count_leftovers(
            self,
            options,
            triangles,
            &outcome.changed,
            &mut outcome.limits,
        );
        let after = self.quality_of(&region);
        Ok(RefineReport {
            splits: outcome.splits,
            flips: outcome.flips,
            before,
            after,
            limits: outcome.limits,
            time_ms: start.elapsed().as_secs_f64() * 1e3,
            changed_triangles: outcome.changed,
            new_vertices: outcome.new_vertices,
            moved_vertices,
        })
    }
}
