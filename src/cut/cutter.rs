//! The cutter: the pipeline that runs the cut's stages in order, and the state it keeps
//! beside a mesh between cuts.

use std::time::Instant;

use super::{CutOptions, CutReport};
use crate::curve::CutPath;
use crate::incision::{self, CutterState};
use crate::mesh::{Mesh, VertexId};
use crate::{Error, Result};

/// Cuts a mesh, keeping beside it what makes the next cut cost what its path crosses and
/// not the size of the mesh: the broad phase over the triangles and the piece count (as
/// a physics pipeline keeps its broad phase beside the collider set). The mesh stays the
/// user's; a cutter follows it through the changes each of its cuts makes, and notices
/// when the mesh was edited another way (or is another mesh) and starts afresh, so a
/// cutter is never out of step, only slower for that one cut.
///
/// ```
/// use incise::{CutOptions, CutPath, Cutter, Mesh};
/// use nalgebra::Point2;
///
/// let mut sheet = Mesh::grid(20, 20, 1.0, 1.0)?;
/// let mut cutter = Cutter::new();
/// cutter.prepare(&sheet); // the broad phase and the pieces, now rather than in a cut
/// let slit = CutPath::polyline(&[Point2::new(0.2, 0.5), Point2::new(0.8, 0.5)])?;
/// let report = cutter.cut(&mut sheet, &slit, &CutOptions::default())?;
/// assert_eq!(report.pieces, 1);
/// # Ok::<(), incise::Error>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct Cutter {
    pub(super) state: CutterState,
}

impl Cutter {
    /// The state kept beside the mesh (for the state's own tests).
    #[cfg(test)]
    pub(crate) fn state_mut(&mut self) -> &mut CutterState {
        &mut self.state
    }

    /// A cutter that has seen no mesh yet.
    pub fn new() -> Cutter {
        Cutter::default()
    }

    /// Build the broad phase, count the pieces of `mesh` and judge whether its rest shape
    /// is a height field (which material-space cuts need) now instead of in the first
    /// cut, so the first cut in a frame costs no more than the others.
    pub fn prepare(&mut self, mesh: &Mesh) {
        self.state.prepare(mesh);
    }

    /// Reserve room in the cutter's own tables for this many more vertices and
    /// triangles of `mesh` (see [`Mesh::reserve`]), so a cut does not grow them. An
    /// `Err` naming the count when the room cannot be had.
    pub fn reserve(&mut self, mesh: &Mesh, vertices: usize, triangles: usize) -> Result<()> {
        self.state.sync_with(mesh);
        self.state.reserve(mesh, vertices, triangles)
    }

    /// Number of pieces of `mesh` (connected through shared vertices), from the count
    /// the cutter keeps.
    pub fn piece_count(&mut self, mesh: &Mesh) -> usize {
        self.state.sync_with(mesh);
        self.state.pieces.count(mesh)
    }

    /// Cut `mesh` along `path`; see [`Mesh::cut`].
    pub fn cut(
        &mut self,
        mesh: &mut Mesh,
        path: &CutPath,
        options: &CutOptions,
    ) -> Result<CutReport> {
        self.cut_all(mesh, std::slice::from_ref(path), options)
    }

    /// Cut `mesh` along several paths at once; see [`Mesh::cut_all`].
    pub fn cut_all(
        &mut self,
        mesh: &mut Mesh,
        paths: &[CutPath],
        options: &CutOptions,
    ) -> Result<CutReport> {
        self.cut_all_keeping(mesh, paths, options, &[])
    }

    /// [`Cutter::cut_all`] that never moves the vertices in `fixed` in rest space: node
    /// snapping and the refinement's smoothing leave them where they are (a simulation
    /// passes its pinned vertices, whose place the user set). Ids past the mesh are
    /// ignored.
    pub fn cut_all_keeping(
        &mut self,
        mesh: &mut Mesh,
        paths: &[CutPath],
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        // Every stage's options are checked before any stage runs: the incision is the
        // one stage that can fail afterwards, and it restores the mesh itself; the
        // refinement, handed valid options and the incision's own triangles, cannot.
        options.validate()?;
        let mut fixed = fixed.to_vec();
        fixed.sort_unstable();
        fixed.dedup();
        self.state.sync_with(mesh);
        if let Err(t) = self.state.height_field(mesh) {
            return Err(Error::field(
                "path",
                format!(
                    "a material-space (rest x, y) path cuts only a mesh whose rest shape is \
                     one-to-one over the xy-plane, and triangle {t} faces away from +z or \
                     stands on edge (a closed, rolled or folded surface): cut it with a \
                     blade, a screen stroke or a surface polyline"
                ),
            ));
        }
        let result = self.run(mesh, paths, options, &fixed);
        match &result {
            Ok(report) => self.state.absorb(mesh, &report.delta),
            // The mesh is as it was, but the state may have followed a snap it undid.
            Err(_) => self.state.forget(),
        }
        result
    }

    /// The last point where `path` crosses an edge of `mesh` before its end, found by the
    /// cut's own crossing search, and whether it is on the outline (see
    /// `crate::incision::last_edge_crossing`).
    pub(crate) fn last_edge_crossing(
        &mut self,
        mesh: &Mesh,
        path: &CutPath,
    ) -> Option<(nalgebra::Point2<f64>, bool)> {
        self.state.sync_with(mesh);
        crate::incision::last_edge_crossing(mesh, &mut self.state, path)
    }

    /// The stages in order: the incision, then the refinement of what it changed.
    fn run(
        &mut self,
        mesh: &mut Mesh,
        paths: &[CutPath],
        options: &CutOptions,
        fixed: &[VertexId],
    ) -> Result<CutReport> {
        let start = Instant::now();
        let incised = incision::incise(mesh, &mut self.state, paths, &options.incision(), fixed)?;
        let tolerance = incised.tolerance;
        let mut report = CutReport::from_incision(incised);
        if let Some(refine) = options.refine.as_ref().filter(|_| report.changed) {
            let projector = incision::Projector::new(paths, tolerance);
            let between = |a, b| projector.between(a, b);
            let along = |a, p, b| projector.along_between(a, p, b);
            let crack_point = crate::refine::CrackPoint {
                chart: crate::mesh::Chart::Material,
                between: &between,
                along: &along,
            };
            let refined = mesh.refine_with(
                &report.delta.changed_triangles,
                refine,
                Some(crack_point),
                fixed,
                false,
            )?;
            report.absorb_refinement(mesh, refined);
        }
        report.time_ms.total = start.elapsed().as_secs_f64() * 1e3;
        Ok(report)
    }
}
