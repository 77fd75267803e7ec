//! What the cutter keeps beside a mesh between cuts (as a physics pipeline keeps its broad
//! phase beside the collider set): the broad-phase grid and the piece count. The mesh
//! knows nothing of it; the state follows the mesh through the change record each cut
//! returns, and through the mesh's revision it knows whether anyone else edited the
//! mesh since (then it starts afresh, so it is never out of step).

use super::broad_phase::BroadPhase;
use super::pieces::PieceTracker;
use crate::Result;
use crate::mesh::{Mesh, MeshDelta};

/// The broad phase and the pieces of one mesh, and which state of it they describe.
#[derive(Clone, Default)]
pub(crate) struct CutterState {
    /// Built on first use.
    grid: Option<Box<BroadPhase>>,
    pub(crate) pieces: PieceTracker,
    /// Whether the rest shape is one-to-one over the xy-plane (`None`: not judged yet),
    /// or the first triangle that faces away from +z there. Every edit a cutter makes
    /// keeps it: a child tiles its parent in the parent's plane, turning its way.
    height_field: Option<std::result::Result<(), crate::mesh::TriangleId>>,
    /// The [`Mesh::revision`] the grid and the pieces describe; `None` before the first
    /// use and after a cut that failed part-way.
    revision: Option<u64>,
}

impl std::fmt::Debug for CutterState {
    /// A summary: the grid's and labels' tables are the mesh's size.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CutterState")
            .field("broad_phase_built", &self.grid.is_some())
            .field("pieces", &self.pieces.kept_count())
            .field("revision", &self.revision)
            .finish()
    }
}

impl CutterState {
    /// Start afresh unless the state describes `mesh` as it is: a mesh edited by
    /// someone else since, or another mesh, has a revision the state never saw.
    pub(crate) fn sync_with(&mut self, mesh: &Mesh) {
        if self.revision != Some(mesh.revision()) {
            self.grid = None;
            self.pieces.forget();
            self.height_field = None;
            self.revision = Some(mesh.revision());
        }
    }

    /// The broad phase of `mesh`, built now if it is not yet.
    pub(crate) fn grid(&mut self, mesh: &Mesh) -> &mut BroadPhase {
        let grid = self
            .grid
            .get_or_insert_with(|| Box::new(BroadPhase::build(mesh)));
        debug_assert!(grid.covers(mesh), "the broad phase lags the mesh");
        grid
    }

    /// The broad phase if it is built.
    #[cfg(test)]
    pub(crate) fn built_grid(&self) -> Option<&BroadPhase> {
        self.grid.as_deref()
    }

    /// Build the broad phase, count the pieces and judge whether material space can cut
    /// `mesh`, now: each looks at the whole mesh once, which a cut would pay otherwise.
    pub(crate) fn prepare(&mut self, mesh: &Mesh) {
        self.sync_with(mesh);
        self.grid(mesh);
        self.pieces.labels(mesh);
        // Judged and kept; a refusal is reported by the cut that asks.
        let _ = self.height_field(mesh);
    }

    /// Room for this many more vertices and triangles in the state's tables.
    pub(crate) fn reserve(&mut self, mesh: &Mesh, vertices: usize, triangles: usize) -> Result<()> {
        if let Some(grid) = self.grid.as_deref_mut() {
            grid.reserve(triangles)?;
        }
        self.pieces.reserve(mesh, vertices, triangles)
    }

    /// Follow a cut of `mesh` whose changes `delta` records: the grid re-lists the
    /// triangles whose rows or shapes changed (the stars of the vertices moved in rest
    /// space among them, as FEM needs too) and lists the appended ones, the pieces label
    /// the appended triangles, and the state is in step again.
    pub(crate) fn absorb(&mut self, mesh: &Mesh, delta: &MeshDelta) {
        if let Some(grid) = self.grid.as_deref_mut() {
            grid.update(mesh, delta.changed_triangles.iter().copied());
        }
        self.pieces.label_appended(mesh);
        self.revision = Some(mesh.revision());
    }

    /// Whether material space (the rest (x, y)) can cut `mesh`: `Err` names the first
    /// triangle whose rest shape faces away from +z or stands on edge over the xy-plane
    /// (a closed, rolled or folded surface), where a path in (x, y) would meet several
    /// layers or none. Judged once per state.
    pub(crate) fn height_field(
        &mut self,
        mesh: &Mesh,
    ) -> std::result::Result<(), crate::mesh::TriangleId> {
        *self
            .height_field
            .get_or_insert_with(|| match mesh.first_triangle_not_facing_up() {
                Some(t) => Err(t),
                None => Ok(()),
            })
    }

    /// Forget everything (after a cut that failed part-way, the next starts afresh).
    pub(crate) fn forget(&mut self) {
        self.height_field = None;
        self.grid = None;
        self.pieces.forget();
        self.revision = None;
    }
}
