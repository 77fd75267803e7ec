//! Cuts in a running simulation: the mesh is cut in material space, the new vertices get
//! their current position and velocity from where they came from, and the assembly takes
//! the cut's delta in incrementally.

use std::time::Instant;

use nalgebra::{Point3, Vector3};

use super::{SimEvent, Simulation};
use crate::Result;
use crate::curve::{Blade, CutPath};
use crate::cut::CutReport;
use crate::mesh::{MeshDelta, MovedVertex, VertexSource};
use crate::mesh::{SurfacePoint, VertexId};

impl Simulation {
    /// Cut along `path` in material coordinates (the rest (x, y)); see [`crate::Mesh::cut`].
    /// A refused cut leaves the simulation as it was.
    pub fn cut(&mut self, path: &CutPath) -> Result<CutReport> {
        self.cut_all(std::slice::from_ref(path))
    }

    /// Cut along several paths at once (see [`crate::Mesh::cut_all`]).
    pub fn cut_all(&mut self, paths: &[CutPath]) -> Result<CutReport> {
        let pieces_before = self.cutter.piece_count(&self.mesh);
        let fixed = self.fixed_in_rest_space();
        let report =
            self.cutter
                .cut_all_keeping(&mut self.mesh, paths, &self.config.cut, &fixed)?;
        self.take_in_cut(report, pieces_before)
    }

    /// Cut where the *current* (deformed) surface crosses `blade`, in world space: every
    /// layer a plane crosses, or the part a disc reaches. Each crossing's edge parameter,
    /// found in the current positions, is applied to the rest positions, so the crack
    /// lies on the blade in the world and the cut vertices start unstrained. See
    /// [`crate::Mesh::cut_blade`]; a refused cut leaves the simulation as it was.
    pub fn cut_blade(&mut self, blade: &Blade) -> Result<CutReport> {
        let pieces_before = self.cutter.piece_count(&self.mesh);
        let fixed = self.fixed_in_rest_space();
        let report = self.cutter.cut_blade_in(
            &mut self.mesh,
            &self.positions,
            blade,
            &self.config.cut,
            &fixed,
        )?;
        self.take_in_cut(report, pieces_before)
    }

    /// Cut along paths in texture space (see [`crate::Mesh::cut_uv`]).
    pub fn cut_uv(&mut self, paths: &[CutPath]) -> Result<CutReport> {
        let pieces_before = self.cutter.piece_count(&self.mesh);
        let fixed = self.fixed_in_rest_space();
        let report = self
            .cutter
            .cut_uv_keeping(&mut self.mesh, paths, &self.config.cut, &fixed)?;
        self.take_in_cut(report, pieces_before)
    }

    /// Cut along surface polylines (see [`crate::Mesh::cut_surface`]).
    pub fn cut_surface(&mut self, polylines: &[Vec<SurfacePoint>]) -> Result<CutReport> {
        let options = self.config.cut;
        self.cut_surface_with(polylines, &options)
    }

    /// [`Simulation::cut_surface`] with these options rather than the configured ones.
    pub(super) fn cut_surface_with(
        &mut self,
        polylines: &[Vec<SurfacePoint>],
        options: &crate::cut::CutOptions,
    ) -> Result<CutReport> {
        let pieces_before = self.cutter.piece_count(&self.mesh);
        let fixed = self.fixed_in_rest_space();
        let report = self.cutter.cut_surface_keeping(
            &mut self.mesh,
            polylines,
            options,
            (&fixed, crate::incision::Cracks::Crossed),
        )?;
        self.take_in_cut(report, pieces_before)
    }

    /// The vertices a cut may not move in rest space: the pinned ones, whose place the
    /// user set. One exception: a pin on the outline between two pinned outline
    /// neighbours (a sheet hung from a rod) may slide along the outline, as snapping
    /// slides outline vertices: carried through the deformation it lands between its
    /// two pinned neighbours, on the pinned line. Keeping it fixed would leave a sliver
    /// beside it (a screen cut through the pinned top edge of a folded sheet: aspect
    /// ratio 12.7 against 1.7).
    pub(super) fn fixed_in_rest_space(&mut self) -> Vec<VertexId> {
        self.pinned_ids();
        let ids = self.pinned_ids.as_deref().unwrap_or_default();
        ids.iter()
            .map(|&v| VertexId(v))
            .filter(|&v| {
                let rod = self.mesh.outline_neighbours(v);
                !(rod.len() == 2 && rod.iter().all(|w| self.pinned[w.index()]))
            })
            .collect()
    }

    /// After the mesh was cut: the new vertices' state, the incremental assembly, the
    /// render buffers and the events.
    pub(super) fn take_in_cut(
        &mut self,
        mut report: CutReport,
        pieces_before: usize,
    ) -> Result<CutReport> {
        if !report.changed {
            return Ok(report);
        }
        let start = Instant::now();
        self.take_in_new_vertices(&report.delta);
        self.assembly
            .apply_delta(&self.mesh, &report.delta, &self.positions)?;
        self.warm_start.clear();
        self.last_rhs.clear();
        self.topology_version += 1;
        self.buffers
            .take_in_cut(&self.mesh, &self.positions, &report.delta);
        report.time_ms.assemble = start.elapsed().as_secs_f64() * 1e3;
        report.time_ms.total += report.time_ms.assemble;
        self.events.push(SimEvent::TopologyChanged {
            version: self.topology_version,
        });
        if report.pieces != pieces_before {
            self.events.push(SimEvent::PiecesChanged {
                before: pieces_before,
                after: report.pieces,
            });
        }
        Ok(report)
    }

    /// Current state of the vertices a cut made and moved.
    fn take_in_new_vertices(&mut self, delta: &MeshDelta) {
        let n = self.mesh.vertex_count();
        let old = self.positions.len();
        // Snapped vertices moved in rest space before the cut made any vertex.
        self.carry_moves(&delta.moved_vertices);
        for k in old..n {
            // The delta lists the new vertices in id order, one per id.
            let source = delta
                .new_vertices
                .get(k - old)
                .filter(|nv| nv.id.index() == k)
                .or_else(|| delta.new_vertices.iter().find(|nv| nv.id.index() == k))
                .map(|nv| nv.source);
            let at = |v: VertexId, x: &[Point3<f64>]| x.get(v.index()).copied();
            let (x, v, pinned) = match source {
                Some(VertexSource::OnEdge { a, b, s }) if a.index() < k && b.index() < k => {
                    let (xa, va) = (self.positions[a.index()], self.velocities[a.index()]);
                    (
                        finite_point_or(xa + (self.positions[b.index()] - xa) * s, xa),
                        finite_or(va * (1.0 - s) + self.velocities[b.index()] * s, va),
                        self.pinned[a.index()] && self.pinned[b.index()],
                    )
                }
                Some(VertexSource::Inside { corners, bary })
                    if corners.iter().all(|c| c.index() < k) =>
                {
                    let mut x = Vector3::zeros();
                    let mut v = Vector3::zeros();
                    for (c, w) in corners.iter().zip(bary) {
                        x += self.positions[c.index()].coords * w;
                        v += self.velocities[c.index()] * w;
                    }
                    let c = corners[0].index();
                    (
                        finite_point_or(Point3::from(x), self.positions[c]),
                        finite_or(v, self.velocities[c]),
                        false,
                    )
                }
                Some(VertexSource::SplitFrom { from }) if from.index() < k => (
                    self.positions[from.index()],
                    self.velocities[from.index()],
                    self.pinned[from.index()],
                ),
                // Not reachable for a delta the mesh made; a vertex without a usable
                // source starts at its rest position, at rest.
                _ => (
                    at(VertexId(k as u32), self.mesh.positions()).unwrap_or(Point3::origin()),
                    Vector3::zeros(),
                    false,
                ),
            };
            self.positions.push(x);
            self.velocities.push(v);
            self.pinned.push(pinned);
            if pinned && let Some(ids) = self.pinned_ids.as_mut() {
                // Ids grow: the list stays in order.
                ids.push(k as u32);
            }
            self.external.push(Vector3::zeros());
        }
        // Smoothed vertices moved after every new vertex was made.
        self.carry_moves(&delta.smoothed_vertices);
        self.pins_version += 1;
    }

    /// Carry rest-space moves through the deformation: each moved vertex takes the
    /// position and velocity interpolated by its barycentric coordinates over the
    /// triangle it moved within (the position lifted by its normal offset), in the order the moves were made (a later move's corners
    /// may include an earlier one), as a new vertex inside a triangle does.
    fn carry_moves(&mut self, moves: &[MovedVertex]) {
        let n = self.positions.len();
        for m in moves {
            if m.id.index() >= n || m.corners.iter().any(|c| c.index() >= n) {
                continue;
            }
            let mut v = Vector3::zeros();
            for (c, w) in m.corners.iter().zip(m.bary) {
                v += self.velocities[c.index()] * w;
            }
            // A lifted move (a curved star's, keeping its area) is lifted along the
            // corners' normal as they lie now; corners folded flat here carry it unlifted.
            let unlifted = MovedVertex {
                normal_offset: 0.0,
                ..*m
            };
            let Some(x) = m
                .carried(&self.positions)
                .or_else(|| unlifted.carried(&self.positions))
            else {
                continue;
            };
            if x.iter().chain(v.iter()).all(|c| c.is_finite()) {
                self.positions[m.id.index()] = x;
                self.velocities[m.id.index()] = v;
            }
        }
    }
}

/// `value`, or `fallback` (a source vertex's own, finite, state) when interpolating
/// overflowed: positions near the largest floats (a pin moved there) must not make a cut
/// fail after the mesh has been cut, so taking the new vertices in never fails.
fn finite_or(value: Vector3<f64>, fallback: Vector3<f64>) -> Vector3<f64> {
    if value.iter().all(|c| c.is_finite()) {
        value
    } else {
        fallback
    }
}

/// [`finite_or`] for a position.
fn finite_point_or(value: Point3<f64>, fallback: Point3<f64>) -> Point3<f64> {
    Point3::from(finite_or(value.coords, fallback.coords))
}
